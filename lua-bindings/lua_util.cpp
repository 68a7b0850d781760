#include "lua-bindings/lua_util.hpp"

#include <cmath>
#include <sstream>

namespace grainlab::lua {

void raise(lua_State* L, const std::string& msg) {
    luaL_error(L, "%s", msg.c_str());
    throw std::logic_error("unreachable: luaL_error returned");
}

void raise_unbalanced(lua_State* L, int excess, int results) {
    lua_Debug ar{};
    const char* name = lua_getstack(L, 0, &ar) && lua_getinfo(L, "n", &ar) && ar.name ? ar.name : "a binding";
    raise(L, std::string("internal error: ") + name + " left " + std::to_string(excess) +
                 " values on the stack beyond its " + std::to_string(results) + " results");
}

Options::Options(lua_State* L, int index, std::string where)
    : L_(L), index_(lua_absindex(L, index)), where_(std::move(where)) {
    if (!lua_istable(L, index_))
        raise(L, where_ + ": expected a table of options, got " + luaL_typename(L, index_));
}

bool Options::has(const char* key) {
    asked_.insert(key);
    lua_getfield(L_, index_, key);
    const bool present = !lua_isnil(L_, -1);
    lua_pop(L_, 1);
    return present;
}

int Options::push(const char* key) {
    read_.insert(key);
    return lua_getfield(L_, index_, key);
}

// A misspelt key (radisu = 1e-3) is why a required one is missing: name the
// keys given that no option has read so far.
void Options::missing(const char* key) {
    std::string unread;
    lua_pushnil(L_);
    while (lua_next(L_, index_) != 0) {
        lua_pop(L_, 1);
        if (lua_type(L_, -1) == LUA_TSTRING && read_.count(lua_tostring(L_, -1)) == 0)
            unread += (unread.empty() ? "" : ", ") + std::string("'") + lua_tostring(L_, -1) + "'";
    }
    raise(L_, where_ + ": missing required option '" + key + "'" +
                  (unread.empty() ? std::string() : " (keys given that no option read: " + unread + ")"));
}

void Options::wrong_type(const char* key, const char* expected) {
    const std::string got = luaL_typename(L_, -1);
    raise(L_, where_ + ": " + key + " must be " + expected + ", got " + got);
}

double Options::number(const char* key, double fallback) {
    if (push(key) == LUA_TNIL) {
        lua_pop(L_, 1);
        return fallback;
    }
    if (!lua_isnumber(L_, -1)) wrong_type(key, "a number");
    const double v = lua_tonumber(L_, -1);
    lua_pop(L_, 1);
    if (!std::isfinite(v)) raise(L_, where_ + ": " + key + " must be finite");
    return v;
}

double Options::number(const char* key) {
    if (!has(key)) missing(key);
    return number(key, 0.0);
}

std::int64_t Options::integer(const char* key, std::int64_t fallback) {
    if (push(key) == LUA_TNIL) {
        lua_pop(L_, 1);
        return fallback;
    }
    int ok = 0;
    const lua_Integer v = lua_tointegerx(L_, -1, &ok);
    if (!ok) wrong_type(key, "an integer");
    lua_pop(L_, 1);
    return v;
}

std::int64_t Options::integer(const char* key) {
    if (!has(key)) missing(key);
    return integer(key, 0);
}

bool Options::boolean(const char* key, bool fallback) {
    if (push(key) == LUA_TNIL) {
        lua_pop(L_, 1);
        return fallback;
    }
    if (!lua_isboolean(L_, -1)) wrong_type(key, "a boolean");
    const bool v = lua_toboolean(L_, -1);
    lua_pop(L_, 1);
    return v;
}

std::string Options::string(const char* key, const std::string& fallback) {
    if (push(key) == LUA_TNIL) {
        lua_pop(L_, 1);
        return fallback;
    }
    if (lua_type(L_, -1) != LUA_TSTRING) wrong_type(key, "a string");
    std::string v = lua_tostring(L_, -1);
    lua_pop(L_, 1);
    return v;
}

Vec2 Options::vec2(const char* key, Vec2 fallback) {
    if (push(key) == LUA_TNIL) {
        lua_pop(L_, 1);
        return fallback;
    }
    const Vec2 v = to_vec2(L_, -1, where_ + ": " + key);
    lua_pop(L_, 1);
    return v;
}

Vec2 Options::vec2(const char* key) {
    if (!has(key)) missing(key);
    return vec2(key, {});
}

void Options::done() {
    lua_pushnil(L_);
    while (lua_next(L_, index_) != 0) {
        lua_pop(L_, 1);
        std::string key = lua_type(L_, -1) == LUA_TSTRING ? lua_tostring(L_, -1) : std::string();
        if (key.empty() || read_.count(key) == 0) {
            std::set<std::string> all = read_;
            all.insert(asked_.begin(), asked_.end());
            std::ostringstream known;
            for (const auto& k : all) known << (known.tellp() > 0 ? ", " : "") << k;
            if (key.empty()) key = std::string("[") + luaL_typename(L_, -1) + " key]";
            lua_pop(L_, 1);
            raise(L_, where_ + ": unknown option '" + key + "' (known: " + known.str() + ")");
        }
    }
}

Vec2 to_vec2(lua_State* L, int index, const std::string& what) {
    index = lua_absindex(L, index);
    if (!lua_istable(L, index)) raise(L, what + " must be a table {x, y}, got " + luaL_typename(L, index));
    double c[2];
    for (int k = 0; k < 2; ++k) {
        if (lua_rawgeti(L, index, k + 1) == LUA_TNIL) {
            lua_pop(L, 1);
            lua_getfield(L, index, k == 0 ? "x" : "y");
        }
        if (!lua_isnumber(L, -1)) raise(L, what + " must be a table of two numbers {x, y}");
        c[k] = lua_tonumber(L, -1);
        lua_pop(L, 1);
        if (!std::isfinite(c[k])) raise(L, what + " must be finite");
    }
    return {c[0], c[1]};
}

void set_number(lua_State* L, const char* key, double value) {
    lua_pushnumber(L, value);
    lua_setfield(L, -2, key);
}

void push_vec2(lua_State* L, Vec2 v) {
    lua_createtable(L, 2, 0);
    lua_pushnumber(L, v.x);
    lua_rawseti(L, -2, 1);
    lua_pushnumber(L, v.y);
    lua_rawseti(L, -2, 2);
}

void* check_udata(lua_State* L, int index, const char* name, const char* what) {
    void* p = luaL_testudata(L, index, name);
    if (!p) raise(L, std::string(what) + ": expected " + name + ", got " + luaL_typename(L, index));
    return p;
}

void new_metatable(lua_State* L, const char* name, const luaL_Reg* methods, lua_CFunction gc) {
    luaL_newmetatable(L, name);
    lua_newtable(L);
    luaL_setfuncs(L, methods, 0);
    lua_setfield(L, -2, "__index");
    if (gc) {
        lua_pushcfunction(L, gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_pushstring(L, name);
    lua_setfield(L, -2, "__name");
    lua_pop(L, 1);
}

}  // namespace grainlab::lua
