// Lua code inside the runner's observers (runner/outputs.hpp): a history
// column that is a Lua function, a VTK series' phase function. Each owns its
// registry reference (released with the observer) and calls Lua on the
// thread of the binding running the scene (Session::lua()).
#pragma once

#include <functional>
#include <string>

#include "lua-bindings/session.hpp"
#include "runner/outputs.hpp"

namespace grainlab::lua {

// The function at registry reference `ref` as a column: it must return a
// number, not NaN (a NaN in a history is found only when it is plotted).
runner::HistoryColumn lua_column(Session& s, const std::string& name, int ref, std::string units,
                                 std::string description);

// The function at `ref` as a VTK series' phase label: it must return a string.
std::function<std::string()> lua_phase(Session& s, int ref);

}  // namespace grainlab::lua
