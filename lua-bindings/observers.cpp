#include "lua-bindings/observers.hpp"

#include <cmath>
#include <memory>

#include "lua-bindings/lua_util.hpp"

namespace grainlab::lua {

namespace {

// A registry reference released with the last copy of the function holding it.
class LuaRef {
public:
    LuaRef(lua_State* owner, int ref) : owner_(owner), ref_(ref) {}
    ~LuaRef() {
        if (owner_ && ref_ != LUA_NOREF) luaL_unref(owner_, LUA_REGISTRYINDEX, ref_);
    }
    LuaRef(const LuaRef&) = delete;
    LuaRef& operator=(const LuaRef&) = delete;
    void push(lua_State* L) const { lua_rawgeti(L, LUA_REGISTRYINDEX, ref_); }

private:
    lua_State* owner_;
    int ref_;
};

}  // namespace

runner::HistoryColumn lua_column(Session& s, const std::string& name, int ref, std::string units,
                                 std::string description) {
    auto fn = std::make_shared<const LuaRef>(s.L, ref);
    Session* session = &s;
    auto get = [session, fn, name](const runner::RowContext& row) {
        lua_State* L = session->lua();
        fn->push(L);
        lua_call(L, 0, 1);
        if (!lua_isnumber(L, -1))
            raise(L, "history column '" + name + "': the function must return a number, got " + luaL_typename(L, -1));
        const double v = lua_tonumber(L, -1);
        lua_pop(L, 1);
        if (std::isnan(v))
            raise(L, "history column '" + name + "': the function returned NaN at step " +
                         std::to_string(row.scene.steps()));
        return v;
    };
    return {name, std::move(get), std::move(units), std::move(description), false};
}

std::function<std::string()> lua_phase(Session& s, int ref) {
    auto fn = std::make_shared<const LuaRef>(s.L, ref);
    Session* session = &s;
    return [session, fn]() {
        lua_State* L = session->lua();
        fn->push(L);
        lua_call(L, 0, 1);
        if (lua_type(L, -1) != LUA_TSTRING)
            raise(L, std::string("scene:vtk: the phase function must return a string, got ") + luaL_typename(L, -1));
        std::string phase = lua_tostring(L, -1);
        lua_pop(L, 1);
        return phase;
    };
}

}  // namespace grainlab::lua
