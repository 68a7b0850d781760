#include "runner/outputs.hpp"

#include <optional>

#include "core/archive.hpp"
#include "core/measure.hpp"
#include "io/checkpoint_file.hpp"
#include "runner/frames.hpp"

namespace grainlab::runner {

void CheckpointObserver::observe(const Scene& scene) { io::write_checkpoint(path_, save_scene(scene)); }

VtkObserver::VtkObserver(std::uint64_t every, const std::string& dir, const std::string& name,
                         io::VtkCompression compression, std::function<std::string()> phase)
    : Observer(every),
      claim_(dir + "/" + name + ".pvd", "VTK series"),
      series_(dir, name, compression),
      phase_(std::move(phase)) {}

namespace {

// Closes an output and releases its claim, whether the closing succeeds or throws.
template <typename Close>
void close_and_release(io::OutputClaim& claim, Close&& close) {
    try {
        close();
    } catch (...) {
        claim.release();
        throw;
    }
    claim.release();
}

}  // namespace

void VtkObserver::close() {
    close_and_release(claim_, [this] { series_.finish(); });
}

void VtkObserver::observe(const Scene& scene) {
    std::string phase = phase_ ? phase_() : std::string();
    io::ClumpFrame clumps = clump_frame(scene);
    std::optional<io::ClumpFrame> maybe_clumps;
    if (clumps.size()) maybe_clumps = std::move(clumps);
    series_.write(static_cast<std::int64_t>(scene.steps()), scene.time(), disk_frame(scene), wall_frame(scene),
                  contact_frame(scene), std::move(maybe_clumps), std::move(phase));
}

std::vector<HistoryColumn> builtin_columns(const Scene& scene) {
    using Get = std::function<double(const RowContext&)>;
    std::vector<HistoryColumn> c;
    auto add = [&c](std::string name, const char* units, const char* description, Get get) {
        c.push_back({std::move(name), std::move(get), units, description, false});
    };
    add("step", "1", "steps taken since the scene was made", [](const RowContext& r) { return double(r.scene.steps()); });
    c.back().integer = true;
    add("time", "s", "simulated time", [](const RowContext& r) { return r.scene.time(); });
    add("dt", "s", "time step", [](const RowContext& r) { return r.scene.dt(); });
    add("kinetic", "J", "kinetic energy of the bodies (1 m thick), translation and rotation",
        [](const RowContext& r) { return kinetic_energy(r.scene); });
    add("contacts", "1", "contacts (disk-disk and disk-wall) with a positive overlap",
        [](const RowContext& r) { return double(r.disk_disk + r.disk_wall); });
    add("coordination", "1", "mean contacts per body: (2 disk-disk + disk-wall) / bodies",
        [](const RowContext& r) {
            const std::size_t n = r.scene.body_count();
            return n ? double(2 * r.disk_disk + r.disk_wall) / double(n) : 0.0;
        });
    if (scene.settings().track_energy) {
        using Field = double EnergyLedger::*;
        struct Entry {
            const char* name;
            Field field;
            const char* description;
        };
        const Entry fields[] = {
            {"elastic", &EnergyLedger::elastic, "energy stored in the contact springs"},
            {"gravity_potential", &EnergyLedger::gravity_potential, "potential energy in gravity, from the start"},
            {"friction", &EnergyLedger::friction, "dissipated by Coulomb slip, cumulative"},
            {"local_damping", &EnergyLedger::local_damping, "dissipated by local damping, cumulative"},
            {"viscous_damping", &EnergyLedger::viscous_damping, "dissipated by the contact dashpots, cumulative"},
            {"rolling", &EnergyLedger::rolling, "dissipated by rolling resistance at its limit, cumulative"},
            {"wall_work", &EnergyLedger::wall_work, "work done on the bodies by moving walls, cumulative"},
            {"boundary_work", &EnergyLedger::boundary_work,
             "work done by held degrees of freedom, applied loads and changes of gravity, cumulative"}};
        for (const auto& [name, field, description] : fields)
            add(name, "J", description, [f = field](const RowContext& r) { return r.scene.energy().*f; });
        add("energy_imbalance", "J", "supplied - stored - dissipated energy: the bookkeeping's error",
            [](const RowContext& r) { return r.scene.energy().imbalance(); });
    }
    for (const Wall& w : scene.walls()) {
        const std::uint32_t id = w.id;
        const std::string base = "wall" + std::to_string(id);
        auto wall = [id](const RowContext& r) -> const Wall& { return r.scene.walls()[r.scene.wall_index(id)]; };
        const std::string of = " on wall " + std::to_string(id) + " from the bodies";
        add(base + "_fx", "N", ("x force" + of).c_str(), [wall](const RowContext& r) { return wall(r).force.x; });
        add(base + "_fy", "N", ("y force" + of).c_str(), [wall](const RowContext& r) { return wall(r).force.y; });
        add(base + "_moment", "N m", ("moment about the pivot" + of).c_str(),
            [wall](const RowContext& r) { return wall(r).moment; });
    }
    return c;
}

std::vector<io::HistoryColumnSpec> HistoryObserver::specs(const std::vector<HistoryColumn>& columns) {
    std::vector<io::HistoryColumnSpec> out;
    for (const auto& c : columns) out.push_back({c.name, c.units, c.description, c.integer});
    return out;
}

HistoryObserver::HistoryObserver(std::uint64_t every, const std::string& path, std::vector<HistoryColumn> columns,
                                 Provenance provenance)
    : Observer(every),
      columns_(std::move(columns)),
      claim_(path, "history file"),
      provenance_(std::move(provenance)),
      file_(path, specs(columns_), provenance_.attributes) {}

void HistoryObserver::close() {
    close_and_release(claim_, [this] {
        // The end of the run (a second close() finds the file closed: nothing to add).
        if (!closed_) {
            closed_ = true;
            for (const auto& [name, value] : provenance_.ended()) {
                if (const double* number = std::get_if<double>(&value))
                    file_.set_attribute(name, *number);
                else
                    file_.set_attribute(name, std::get<std::string>(value));
            }
        }
        file_.close();
    });
}

void HistoryObserver::observe(const Scene& scene) {
    const ContactCounts counts = contact_counts(scene);
    const RowContext context{scene, counts.disk_disk, counts.disk_wall};
    row_.clear();
    for (const HistoryColumn& c : columns_) row_.push_back(c.get(context));
    file_.append(row_);
}

}  // namespace grainlab::runner
