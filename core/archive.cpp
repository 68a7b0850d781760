#include "core/archive.hpp"

#include <cstring>
#include <type_traits>

#include "core/error.hpp"
#include "core/scene.hpp"

namespace grainlab {

// One visit over every field of a Scene, saving or loading: the two
// directions cannot drift apart.
struct SceneArchiver {
    Archive* out = nullptr;        // saving
    const Archive* in = nullptr;   // loading

    template <typename T>
    void array(const std::string& name, std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>, "archived arrays hold plain data");
        if (out) {
            auto& blob = out->blobs[name];
            blob.resize(v.size() * sizeof(T));
            if (!v.empty()) std::memcpy(blob.data(), v.data(), blob.size());
            return;
        }
        const auto it = in->blobs.find(name);
        if (it == in->blobs.end()) throw InputError(message("checkpoint: missing field '", name, "'"));
        if (it->second.size() % sizeof(T) != 0)
            throw InputError(message("checkpoint: field '", name, "' has ", it->second.size(),
                                     " bytes, not a whole number of ", sizeof(T), "-byte elements"));
        v.resize(it->second.size() / sizeof(T));
        if (!v.empty()) std::memcpy(v.data(), it->second.data(), it->second.size());
    }

    template <typename T>
    void value(const std::string& name, T& x) {
        std::vector<T> v{x};
        array(name, v);
        if (v.size() != 1) throw InputError(message("checkpoint: field '", name, "' must hold one value"));
        x = v[0];
    }

    void value(const std::string& name, bool& x) {
        unsigned char b = x ? 1 : 0;
        value(name, b);
        x = b != 0;
    }

    void flags(const std::string& name, std::vector<bool>& v) {
        std::vector<unsigned char> bytes(v.begin(), v.end());
        array(name, bytes);
        v.assign(bytes.begin(), bytes.end());
    }

    void text(const std::string& name, std::string& s) {
        if (out) {
            out->texts[name] = s;
            return;
        }
        const auto it = in->texts.find(name);
        if (it == in->texts.end()) throw InputError(message("checkpoint: missing text '", name, "'"));
        s = it->second;
    }

    template <typename T>
    void optional(const std::string& name, std::optional<T>& o) {
        std::vector<T> v;
        if (o) v.push_back(*o);
        array(name, v);
        if (v.size() > 1) throw InputError(message("checkpoint: field '", name, "' holds more than one value"));
        o = v.empty() ? std::nullopt : std::optional<T>(v[0]);
    }

    // std::pair is not trivially copyable: stored as its two halves.
    template <typename T>
    void optional(const std::string& name, std::optional<std::pair<T, T>>& o) {
        std::vector<T> v;
        if (o) v = {o->first, o->second};
        array(name, v);
        if (v.size() != 0 && v.size() != 2) throw InputError(message("checkpoint: field '", name, "' must hold a pair"));
        o = v.empty() ? std::nullopt : std::optional<std::pair<T, T>>(std::make_pair(v[0], v[1]));
    }

    template <typename Pair>
    void pairs(const std::string& name, PairSet<Pair>& p) {
        array(name + ".pairs", p.pairs);
        array(name + ".shear", p.shear);
        array(name + ".dashpot", p.dashpot);
        array(name + ".rolling", p.rolling);
        // Checkpoints written before the per-pair normal force was stored lack
        // it: those load with it zero (the next step's contact stage sets it).
        if (in && !in->blobs.count(name + ".normal"))
            p.normal.assign(p.pairs.size(), 0.0);
        else
            array(name + ".normal", p.normal);
    }

    void visit(Scene& s) {
        // Settings.
        value("settings.gravity", s.settings_.gravity);
        value("settings.local_damping", s.settings_.local_damping);
        value("settings.dt", s.settings_.dt);
        value("settings.dt_safety", s.settings_.dt_safety);
        value("settings.skin", s.settings_.skin);
        value("settings.track_energy", s.settings_.track_energy);
        optional("settings.domain", s.settings_.domain);
        // Materials (the pair table is derived).
        std::size_t materials = s.materials_.materials.size();
        value("materials.count", materials);
        s.materials_.materials.resize(materials);
        for (std::size_t k = 0; k < materials; ++k) {
            Material& m = s.materials_.materials[k];
            const std::string p = "materials." + std::to_string(k) + ".";
            // The model's name, then the density and its declared parameters in
            // their order. Checkpoints from before the models have no name:
            // theirs is the linear model, whose parameters are their 6 values.
            if (in && !in->texts.count(p + "model"))
                m.model = "linear";
            else
                text(p + "model", m.model);
            const ContactModel& model = contact_model(m.model, "checkpoint");
            std::vector<double> f{m.density};
            f.insert(f.end(), m.values.begin(), m.values.end());
            array(p + "values", f);
            if (f.size() != 1 + model.params.size())
                throw InputError(message("checkpoint: a material of model '", model.name, "' must hold ",
                                         1 + model.params.size(), " values (density and its parameters), not ",
                                         f.size()));
            m.density = f[0];
            m.values.assign(f.begin() + 1, f.end());
            text(p + "name", m.name);
        }
        // Disks.
        DiskStore& d = s.disks_;
        array("disks.kin", d.kin);
        array("disks.load", d.load);
        array("disks.inv_mass", d.inv_mass);
        array("disks.inv_inertia", d.inv_inertia);
        array("disks.angle", d.angle);
        array("disks.origin", d.origin);
        array("disks.ref", d.ref);
        array("disks.id", d.id);
        array("disks.applied", d.applied);
        array("disks.clump", d.clump);
        // Walls: plain structs.
        array("walls", s.walls_);
        value("walls.next_id", s.next_wall_id_);
        // Ids.
        array("ids.row", s.row_of_id_);
        flags("ids.is_clump", s.id_is_clump_);
        // Clump templates, flattened.
        std::size_t templates = s.templates_.size();
        value("templates.count", templates);
        s.templates_.resize(templates);
        for (std::size_t k = 0; k < templates; ++k) {
            ClumpTemplate& t = s.templates_[k];
            const std::string p = "templates." + std::to_string(k) + ".";
            array(p + "members", t.members);
            value(p + "area", t.area);
            value(p + "polar_moment", t.polar_moment);
            value(p + "equal_area_radius", t.equal_area_radius);
            text(p + "name", t.name);
        }
        ClumpStore& c = s.clumps_;
        array("clumps.id", c.id);
        array("clumps.tmpl", c.tmpl);
        array("clumps.fixity", c.fixity);
        array("clumps.scale", c.scale);
        array("clumps.pos", c.pos);
        array("clumps.vel", c.vel);
        array("clumps.angle", c.angle);
        array("clumps.w", c.w);
        array("clumps.rot", c.rot);
        array("clumps.mass", c.mass);
        array("clumps.inertia", c.inertia);
        array("clumps.inv_mass", c.inv_mass);
        array("clumps.inv_inertia", c.inv_inertia);
        array("clumps.applied", c.applied);
        array("clumps.first", c.first);
        array("clumps.member_row", c.member_row);
        array("clumps.member_offset", c.member_offset);
        // Servos.
        std::size_t servos = s.servos_.size();
        value("servos.count", servos);
        s.servos_.resize(servos);
        for (std::size_t k = 0; k < servos; ++k) {
            Servo& v = s.servos_[k];
            const std::string p = "servos." + std::to_string(k) + ".";
            array(p + "walls", v.def.walls);
            value(p + "target", v.def.target);
            value(p + "alpha", v.def.alpha);
            value(p + "max_speed", v.def.max_speed);
            optional(p + "span", v.def.span);
            value(p + "tolerance", v.def.tolerance);
            value(p + "hold", v.def.hold);
            value(p + "mean", v.def.mean);
            array(p + "wall_index", v.wall_index);
            optional(p + "span_index", v.span_index);
            value(p + "stress", v.stress);
            array(p + "wall_stress", v.wall_stress);
            value(p + "steps_within", v.steps_within);
            value(p + "max_error", v.max_error);
            value(p + "enabled", v.enabled);
        }
        // Shear cells: plain structs.
        array("shear_cells", s.shear_cells_);
        // Candidate pairs with their contact state.
        pairs("disk_pairs", s.disk_pairs_);
        pairs("wall_pairs", s.wall_pairs_);
        // Step state: what schedules the next rebuild, re-sort and time step.
        value("state.free_disks", s.free_disks_);
        value("state.partitioned", s.partitioned_);
        value("state.dirty", s.dirty_);
        value("state.energy_started", s.energy_started_);
        value("state.any_fixed", s.any_fixed_);
        value("state.skin", s.skin_);
        value("state.dt", s.dt_);
        value("state.dt_prev", s.dt_prev_);
        value("state.steps", s.step_count_);
        value("state.time", s.time_);
        value("state.energy", s.energy_);
        value("state.rebuilds", s.times_.rebuilds);
    }

    // After loading: derived data.
    static void finish(Scene& s) {
        MaterialTable rebuilt;
        for (const Material& m : s.materials_.materials) rebuilt.add(m);
        s.materials_ = rebuilt;
        validate(s.settings_, "checkpoint settings");
    }
};

Archive save_scene(const Scene& scene) {
    Archive a;
    SceneArchiver ar;
    ar.out = &a;
    ar.visit(const_cast<Scene&>(scene));   // saving only reads
    a.texts["format"] = "grainlab-checkpoint";
    a.texts["version"] = std::to_string(kArchiveVersion);
    return a;
}

std::unique_ptr<Scene> load_scene(const Archive& archive) {
    const auto format = archive.texts.find("format");
    if (format == archive.texts.end() || format->second != "grainlab-checkpoint")
        throw InputError("checkpoint: not a grainlab checkpoint (no format marker)");
    const auto version = archive.texts.find("version");
    if (version == archive.texts.end() || version->second != std::to_string(kArchiveVersion))
        throw InputError(message("checkpoint: layout version ",
                                 version == archive.texts.end() ? std::string("?") : version->second,
                                 ", this grainlab reads version ", kArchiveVersion));
    auto scene = std::make_unique<Scene>();
    SceneArchiver ar;
    ar.in = &archive;
    ar.visit(*scene);
    SceneArchiver::finish(*scene);
    return scene;
}

}  // namespace grainlab
