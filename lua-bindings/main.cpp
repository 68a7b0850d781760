// grainlab script.lua [key=value ...]: run an experiment written in Lua.
#include <lua.hpp>

#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "lua-bindings/lua_module.hpp"
#include "lua-bindings/provenance.hpp"
#include "lua-bindings/run_loop.hpp"

#ifndef GRAINLAB_SCRIPTS_DIR
#define GRAINLAB_SCRIPTS_DIR "scripts"
#endif

namespace {

const char* const kUsage =
    "usage: grainlab script.lua [key=value ...]\n"
    "  Runs an experiment script. key=value arguments override the parameters the\n"
    "  script declares with grainlab.params{...}.\n"
    "  --help      this text\n"
    "  --version   the version\n";

// Message handler for lua_pcall: the error with a traceback.
int traceback(lua_State* L) {
    const char* msg = lua_tostring(L, 1);
    if (!msg) msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
    luaL_traceback(L, L, msg, 1);
    return 1;
}

int open_grainlab(lua_State* L) { return grainlab::lua::open_module(L); }

// os.exit(code [, close]): Lua's own closes the state only when asked to, and
// exit() without that lost every buffered output (history rows, the frames
// still in the VTK writer thread, whose VTK objects exit's static destructors
// then freed under it). This one always closes the state first, so every
// scene's finalizer flushes and closes its outputs; the stack frames below
// are never returned to.
int exit_closing(lua_State* L) {
    int status = EXIT_SUCCESS;
    if (lua_isboolean(L, 1))
        status = lua_toboolean(L, 1) ? EXIT_SUCCESS : EXIT_FAILURE;
    else
        status = static_cast<int>(luaL_optinteger(L, 1, EXIT_SUCCESS));
    grainlab::lua::forget_state();
    lua_close(L);
    std::exit(status);
}

void replace_os_exit(lua_State* L) {
    lua_getglobal(L, "os");
    lua_pushcfunction(L, exit_closing);
    lua_setfield(L, -2, "exit");
    lua_pop(L, 1);
}

// The protocol library: <prefix>/share/grainlab/scripts when the executable
// is installed in <prefix>/bin (found from the executable's own path, so the
// install can be moved), else the source tree's scripts/ it was built from.
std::string scripts_directory() {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed = exe.parent_path().parent_path() / "share" / "grainlab" / "scripts";
        if (fs::is_directory(installed / "grainlab", ec)) return installed.lexically_normal().string();
    }
    return GRAINLAB_SCRIPTS_DIR;
}

// GRAINLAB_PATH: the user's own protocol folders, separated by ':', searched
// after the script's folder and before the library.
std::string user_path() {
    const char* value = std::getenv("GRAINLAB_PATH");
    std::string out, folder;
    for (const char* c = value ? value : "";; ++c) {
        if (*c == ':' || *c == '\0') {
            if (!folder.empty()) out += folder + "/?.lua;" + folder + "/?/init.lua;";
            folder.clear();
            if (*c == '\0') break;
        } else {
            folder += *c;
        }
    }
    return out;
}

void add_to_path(lua_State* L, const std::string& dirs) {
    lua_getglobal(L, "package");
    lua_getfield(L, -1, "path");
    const std::string path = dirs + lua_tostring(L, -1);
    lua_pop(L, 1);
    lua_pushstring(L, path.c_str());
    lua_setfield(L, -2, "path");
    lua_pop(L, 1);
}

// Loads and runs the script, then checks the command line was used.
int run_script(lua_State* L) {
    const char* script = lua_tostring(L, 1);
    if (luaL_loadfile(L, script) != LUA_OK) return lua_error(L);
    lua_call(L, 0, 0);
    grainlab::lua::check_cli_params_used(L);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    // Output frames allocate and free megabytes each; by default glibc maps
    // such blocks fresh and unmaps them on free, so every frame paid its
    // page faults again (a sizeable part of its cost). Keep them in the heap.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    std::string script;
    std::map<std::string, std::string> params;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        }
        if (a == "--version") {
            std::printf("grainlab %s\n", GRAINLAB_VERSION);
            return 0;
        }
        const auto eq = a.find('=');
        if (script.empty() && eq == std::string::npos) {
            script = a;
        } else if (eq != std::string::npos && eq > 0 && !script.empty()) {
            params[a.substr(0, eq)] = a.substr(eq + 1);
        } else {
            std::fprintf(stderr, "grainlab: unexpected argument '%s'\n%s", a.c_str(), kUsage);
            return 2;
        }
    }
    if (script.empty()) {
        std::fputs(kUsage, stderr);
        return 2;
    }

    lua_State* L = luaL_newstate();
    if (!L) {
        std::fputs("grainlab: cannot create a Lua state (out of memory)\n", stderr);
        return 1;
    }
    luaL_openlibs(L);
    replace_os_exit(L);
    const std::string scripts = scripts_directory();
    luaL_requiref(L, "grainlab", open_grainlab, 1);
    lua_pushstring(L, scripts.c_str());
    lua_setfield(L, -2, "scripts_dir");
    lua_pop(L, 1);
    const std::string script_dir = std::filesystem::path(script).parent_path().string();
    add_to_path(L, (script_dir.empty() ? std::string(".") : script_dir) + "/?.lua;" + user_path() + scripts +
                       "/?.lua;");
    lua_createtable(L, argc, 0);
    lua_pushstring(L, script.c_str());
    lua_rawseti(L, -2, 0);
    lua_setglobal(L, "arg");
    grainlab::lua::set_cli_params(L, params);
    grainlab::lua::begin_run_record(L, script);
    grainlab::lua::make_globals_strict(L);
    grainlab::lua::install_signal_handlers(L);

    lua_pushcfunction(L, traceback);
    lua_pushcfunction(L, run_script);
    lua_pushstring(L, script.c_str());
    const int status = lua_pcall(L, 1, 0, -3);
    int code = 0;
    if (status != LUA_OK) {
        std::fprintf(stderr, "grainlab: %s\n", lua_tostring(L, -1));
        lua_pop(L, 1);
        code = 1;
    }
    if (grainlab::lua::interrupted()) {
        grainlab::lua::finish_interrupted(L);
        code = 128 + grainlab::lua::interrupt_signal();
    }
    // Closing the state runs the finalizers that flush and close every output file.
    grainlab::lua::forget_state();
    lua_close(L);
    return code;
}
