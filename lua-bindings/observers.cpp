#include "lua-bindings/observers.hpp"

#include <cmath>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "io/checkpoint_file.hpp"
#include "core/measure.hpp"
#include "lua-bindings/lua_util.hpp"
#include "lua-bindings/scene_frames.hpp"

namespace grainlab::lua {

void CheckpointObserver::observe(lua_State*, Session& s) { io::write_checkpoint(path_, save_scene(s.scene)); }

VtkObserver::VtkObserver(std::uint64_t every, const std::string& dir, const std::string& name,
                         io::VtkCompression compression)
    : Observer(every), claim_(dir + "/" + name + ".pvd", "VTK series"), series_(dir, name, compression) {}

void VtkObserver::close() {
    try {
        series_.finish();
    } catch (...) {
        claim_.release();
        throw;
    }
    claim_.release();
}

void VtkObserver::observe(lua_State*, Session& s) {
    io::ClumpFrame clumps = clump_frame(s.scene);
    std::optional<io::ClumpFrame> maybe_clumps;
    if (clumps.size()) maybe_clumps = std::move(clumps);
    series_.write(static_cast<std::int64_t>(s.scene.steps()), s.scene.time(), disk_frame(s.scene),
                  wall_frame(s.scene), contact_frame(s.scene), std::move(maybe_clumps));
}

std::vector<HistoryColumn> builtin_columns(const Scene& scene) {
    using Get = std::function<double(const RowContext&)>;
    std::vector<HistoryColumn> c;
    auto add = [&c](std::string name, Get get) { c.push_back({std::move(name), std::move(get)}); };
    add("step", [](const RowContext& r) { return double(r.scene.steps()); });
    add("time", [](const RowContext& r) { return r.scene.time(); });
    add("dt", [](const RowContext& r) { return r.scene.dt(); });
    add("kinetic", [](const RowContext& r) { return kinetic_energy(r.scene); });
    add("contacts", [](const RowContext& r) { return double(r.disk_disk + r.disk_wall); });
    add("coordination", [](const RowContext& r) {
        const std::size_t n = r.scene.body_count();
        return n ? double(2 * r.disk_disk + r.disk_wall) / double(n) : 0.0;
    });
    if (scene.settings().track_energy) {
        using Field = double EnergyLedger::*;
        const std::pair<const char*, Field> fields[] = {{"elastic", &EnergyLedger::elastic},
                                                        {"gravity_potential", &EnergyLedger::gravity_potential},
                                                        {"friction", &EnergyLedger::friction},
                                                        {"local_damping", &EnergyLedger::local_damping},
                                                        {"viscous_damping", &EnergyLedger::viscous_damping},
                                                        {"rolling", &EnergyLedger::rolling},
                                                        {"wall_work", &EnergyLedger::wall_work},
                                                        {"boundary_work", &EnergyLedger::boundary_work}};
        for (const auto& [name, field] : fields)
            add(name, [f = field](const RowContext& r) { return r.scene.energy().*f; });
        add("energy_imbalance", [](const RowContext& r) { return r.scene.energy().imbalance(); });
    }
    for (const Wall& w : scene.walls()) {
        const std::uint32_t id = w.id;
        const std::string base = "wall" + std::to_string(id);
        auto wall = [id](const RowContext& r) -> const Wall& { return r.scene.walls()[r.scene.wall_index(id)]; };
        add(base + "_fx", [wall](const RowContext& r) { return wall(r).force.x; });
        add(base + "_fy", [wall](const RowContext& r) { return wall(r).force.y; });
        add(base + "_moment", [wall](const RowContext& r) { return wall(r).moment; });
    }
    return c;
}

std::vector<std::string> HistoryObserver::names(const std::vector<HistoryColumn>& columns) {
    std::vector<std::string> out;
    for (const auto& c : columns) out.push_back(c.name);
    return out;
}

HistoryObserver::HistoryObserver(lua_State* L, std::uint64_t every, const std::string& path,
                                 std::vector<HistoryColumn> columns, const Scene&)
    : Observer(every), columns_(std::move(columns)), claim_(path, "history file"), file_(path, names(columns_)), L_(L) {}

HistoryObserver::~HistoryObserver() {
    if (L_)
        for (const auto& c : columns_)
            if (c.lua_ref != LUA_NOREF) luaL_unref(L_, LUA_REGISTRYINDEX, c.lua_ref);
}

void HistoryObserver::close() {
    try {
        file_.close();
    } catch (...) {
        claim_.release();
        throw;
    }
    claim_.release();
}

void HistoryObserver::observe(lua_State* L, Session& s) {
    const ContactCounts counts = contact_counts(s.scene);
    const RowContext context{s.scene, counts.disk_disk, counts.disk_wall};
    row_.clear();
    for (const HistoryColumn& c : columns_) {
        if (c.lua_ref == LUA_NOREF) {
            row_.push_back(c.get(context));
            continue;
        }
        lua_rawgeti(L, LUA_REGISTRYINDEX, c.lua_ref);
        lua_call(L, 0, 1);
        if (!lua_isnumber(L, -1))
            raise(L, "history column '" + c.name + "': the function must return a number, got " +
                         luaL_typename(L, -1));
        const double v = lua_tonumber(L, -1);
        lua_pop(L, 1);
        // A NaN in a history is found only when it is plotted, far from its cause.
        if (std::isnan(v))
            raise(L, "history column '" + c.name + "': the function returned NaN at step " +
                         std::to_string(s.scene.steps()));
        row_.push_back(v);
    }
    file_.append(row_);
}

}  // namespace grainlab::lua
