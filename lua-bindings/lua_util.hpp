// The one error policy of the bindings, and the helpers every wrapper uses.
//
// We link Debian's C++ build of Lua (lua5.4-c++): a Lua error is a C++
// exception, so destructors of our frames run when luaL_error unwinds them.
// Our own exceptions (grainlab::InputError, RunError, std::exception) must
// not cross Lua's frames, which treat a foreign exception as an unnamed
// error: guarded<F> catches them and re-raises them as Lua errors carrying
// their message, with the caller's file:line in front.
#pragma once

#include <lua.hpp>

#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "core/vec2.hpp"

namespace grainlab::lua {

[[noreturn]] void raise(lua_State* L, const std::string& msg);

// Checks that a C function leaves the stack as it found it plus its results
// (anything else below them is a leak: a loop calling the binding grows the
// stack until Lua's limit).
class StackGuard {
public:
    explicit StackGuard(lua_State* L) : L_(L), base_(lua_gettop(L)) {}
    // Values beyond `results` the function left (negative: it removed some of its arguments).
    int excess(int results) const { return lua_gettop(L_) - base_ - results; }

private:
    lua_State* L_;
    int base_;
};

// Raises "<binding> left N values on the stack ...", naming the binding running.
[[noreturn]] void raise_unbalanced(lua_State* L, int excess, int results);

// Every binding is wrapped in guarded<F>. In debug and sanitizer builds
// (GRAINLAB_STACK_CHECK, lua-bindings/CMakeLists.txt) it also checks the
// stack's balance, so that tests/lua/stack_balance.lua, which calls every
// binding, fails on a leak.
template <lua_CFunction F>
int guarded(lua_State* L) {
    std::string error;
    try {
#ifdef GRAINLAB_STACK_CHECK
        const StackGuard guard(L);
        const int results = F(L);
        if (const int excess = guard.excess(results)) raise_unbalanced(L, excess, results);
        return results;
#else
        return F(L);
#endif
    } catch (const std::exception& e) {
        error = e.what();
    }
    raise(L, error);
}

// Reads a table of named options. Every read marks its key; done() raises
// on any key nobody read, so a typo is an error, not a silent default.
class Options {
public:
    Options(lua_State* L, int index, std::string where);
    bool has(const char* key);
    double number(const char* key, double fallback);
    double number(const char* key);   // required
    std::int64_t integer(const char* key, std::int64_t fallback);
    std::int64_t integer(const char* key);
    bool boolean(const char* key, bool fallback);
    std::string string(const char* key, const std::string& fallback);
    Vec2 vec2(const char* key, Vec2 fallback);
    Vec2 vec2(const char* key);
    // Pushes the value of `key` (nil when absent) and marks it read.
    int push(const char* key);
    void done();
    const std::string& where() const { return where_; }

private:
    void missing(const char* key);
    [[noreturn]] void wrong_type(const char* key, const char* expected);
    lua_State* L_;
    int index_;
    std::string where_;
    std::set<std::string> read_;
    std::set<std::string> asked_;   // keys looked for with has(): known, even if absent
};

// {x, y} or {x = .., y = ..} at `index` as a Vec2; `what` names it in errors.
Vec2 to_vec2(lua_State* L, int index, const std::string& what);
void push_vec2(lua_State* L, Vec2 v);
// t[key] = value for the table on top of the stack.
void set_number(lua_State* L, const char* key, double value);

// A userdata type with a metatable registered under `name`.
void* check_udata(lua_State* L, int index, const char* name, const char* what);
void new_metatable(lua_State* L, const char* name, const luaL_Reg* methods, lua_CFunction gc = nullptr);

}  // namespace grainlab::lua
