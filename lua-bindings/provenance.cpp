#include "lua-bindings/provenance.hpp"

#include <filesystem>
#include <map>
#include <new>

#include "io/sha256.hpp"

#ifndef GRAINLAB_VERSION
#define GRAINLAB_VERSION "unknown"
#endif
// The commit of the source tree at the build, "-dirty" when it had
// uncommitted changes: written at every build (lua-bindings/write_commit.cmake).
#include "grainlab_commit.inc"

namespace grainlab::lua {
namespace {

char kRecordKey = 0;   // registry key: its address is unique

struct RunRecord {
    std::string script, sha256, started_at;
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
    std::map<std::string, io::AttributeValue> params;   // sorted by name
};

int destroy_record(lua_State* L) {
    static_cast<RunRecord*>(lua_touserdata(L, 1))->~RunRecord();
    return 0;
}

RunRecord* find_record(lua_State* L) {
    lua_rawgetp(L, LUA_REGISTRYINDEX, &kRecordKey);
    auto* record = static_cast<RunRecord*>(lua_touserdata(L, -1));
    lua_pop(L, 1);
    return record;
}

}  // namespace

void begin_run_record(lua_State* L, const std::string& script_path) {
    void* memory = lua_newuserdatauv(L, sizeof(RunRecord), 0);
    auto* record = new (memory) RunRecord();
    lua_newtable(L);
    lua_pushcfunction(L, destroy_record);
    lua_setfield(L, -2, "__gc");
    lua_setmetatable(L, -2);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &kRecordKey);
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(script_path, ec);
    record->script = ec ? script_path : absolute.lexically_normal().string();
    record->started_at = runner::utc_now();
    try {
        record->sha256 = io::sha256_file_hex(script_path);
    } catch (const std::exception&) {
        record->sha256 = "unreadable";   // the script's own load reports why
    }
}

void record_params(lua_State* L, int index) {
    RunRecord* record = find_record(L);
    if (!record) return;
    index = lua_absindex(L, index);
    lua_pushnil(L);
    while (lua_next(L, index) != 0) {
        if (lua_type(L, -2) == LUA_TSTRING) {
            const std::string name = lua_tostring(L, -2);
            if (lua_type(L, -1) == LUA_TNUMBER)
                record->params[name] = lua_tonumber(L, -1);
            else if (lua_type(L, -1) == LUA_TBOOLEAN)
                record->params[name] = std::string(lua_toboolean(L, -1) ? "true" : "false");
            else if (lua_type(L, -1) == LUA_TSTRING)
                record->params[name] = std::string(lua_tostring(L, -1));
        }
        lua_pop(L, 1);
    }
}

runner::Provenance provenance(lua_State* L) {
    runner::Provenance p;
    p.started = std::chrono::steady_clock::now();
    p.attributes = {{"grainlab_version", std::string(GRAINLAB_VERSION)},
                    {"grainlab_commit", std::string(GRAINLAB_GIT_COMMIT)}};
    const RunRecord* record = find_record(L);
    if (!record) return p;
    p.started = record->started;
    p.attributes.emplace_back("script", record->script);
    p.attributes.emplace_back("script_sha256", record->sha256);
    for (const auto& [name, value] : record->params) p.attributes.emplace_back("param." + name, value);
    p.attributes.emplace_back("started_at", record->started_at);
    return p;
}

}  // namespace grainlab::lua
