// grainlab's half of the side-by-side benchmark (bench/side_by_side.sh runs
// it and the established codes on the same packing file and parameters).
//   bench_side_by_side write DIR   the 5792-disk packing as DIR/packing.data (a
//                                  LAMMPS data file) and the parameters as DIR/params.lmp
//   bench_side_by_side run DIR [threads=1] [rolling=0] [warmup=1000] [steps=20000] [adaptive=1]
//                                  reads DIR/packing.data, steps it, prints one line of key=value
//                                  (adaptive=0 pins the thread count; the stage times per particle-step)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/dense_packing.hpp"
#include "core/scene.hpp"

namespace {

using grainlab::Scene;

// The case of the comparison (per contact, as every code states it).
constexpr double kDensity = 2650.0;     // kg/m^3; disks of unit thickness
constexpr double kContactKn = 5e8;      // N/m
constexpr double kContactKs = 2.5e8;    // N/m
constexpr double kFriction = 0.5;
constexpr double kDampingRatio = 0.25;  // viscous normal damping, fraction of critical
constexpr double kRollingFriction = 0.14;
constexpr double kContactKr = 250.0;    // N m/rad (the paper's 500 per body, two bodies in series)
constexpr double kDt = 1e-7;            // s
// The Verlet skin: grainlab's default, 0.2 x the mean radius (0.875 mm), given to every code.
constexpr double kSkin = 0.175e-3;      // m

struct Box {
    double width = 0, height = 0;
};

struct Disk {
    double x, y, r;
};

std::string packing_path(const std::string& dir) { return dir + "/packing.data"; }

// The LAMMPS data file (atom_style sphere/granular: id type diameter density x y z). LAMMPS
// sets a sphere's mass to 4/3 pi r^3 density, so the density column is the one that gives
// a sphere the mass of grainlab's disk of unit thickness, pi r^2 density; side_by_side.sh
// checks that each code's total mass is grainlab's. The walls are the box [0, w] x [0, h];
// the data file's box is 1 mm larger on every side (LAMMPS drops atoms outside it).
void write_packing(const std::string& path, const Scene& s, const Box& box) {
    std::ofstream f(path);
    f.precision(12);   // 1e-14 m: far below any overlap; every code reads the same decimals
    const auto& kin = s.disks().kin;
    f << "grainlab side-by-side packing: walls " << box.width << " " << box.height << "\n\n";
    f << kin.size() << " atoms\n1 atom types\n\n";
    const double m = 1e-3;
    f << -m << " " << box.width + m << " xlo xhi\n";
    f << -m << " " << box.height + m << " ylo yhi\n";
    f << -0.5 * m << " " << 0.5 * m << " zlo zhi\n\nAtoms\n\n";
    for (std::size_t k = 0; k < kin.size(); ++k)
        f << k + 1 << " 1 " << 2.0 * kin[k].r << " " << 0.75 * kDensity / kin[k].r << " " << kin[k].x << " "
          << kin[k].y << " 0\n";
    if (!f) throw std::runtime_error("cannot write " + path);
}

std::vector<Disk> read_packing(const std::string& path, Box& box) {
    std::ifstream f(path);
    if (!f) throw std::runtime_error("cannot read " + path + " (run `bench_side_by_side write DIR` first)");
    std::string line;
    std::getline(f, line);
    const auto at = line.find("walls ");
    if (at == std::string::npos) throw std::runtime_error(path + ": first line names no walls");
    std::istringstream(line.substr(at + 6)) >> box.width >> box.height;
    while (std::getline(f, line) && line.rfind("Atoms", 0) != 0) {}
    std::vector<Disk> disks;
    long id, type;
    double diameter, density, x, y, z;
    while (f >> id >> type >> diameter >> density >> x >> y >> z) disks.push_back({x, y, 0.5 * diameter});
    if (disks.empty()) throw std::runtime_error(path + ": no atoms");
    return disks;
}

// Parameters the LAMMPS and LIGGGHTS inputs include, derived from the constants above.
void write_params(const std::string& path, const Scene& s, const Box& box) {
    double mass = 0.0;
    for (const auto& k : s.disks().kin) mass += k.m;
    const double mean_mass = mass / double(s.disks().size());
    // gran/hooke/history (and LIGGGHTS hooke/stiffness) damp with m_eff gamma_n v_n, one gamma_n
    // for every pair: z = 0.25 holds for the mean pair (m_eff = m/2) and the mean disk at a wall
    // (m_eff = m). grainlab's c = 2 z sqrt(m_eff kn) holds per pair, as pair granular's tsuji damping.
    const double gamman = 2.0 * kDampingRatio * std::sqrt(kContactKn / (0.5 * mean_mass));
    const double gamman_wall = 2.0 * kDampingRatio * std::sqrt(kContactKn / mean_mass);
    // Tsuji's damping: eta_n = alpha(e) sqrt(m_eff kn), alpha = 2 z; solve alpha(e) = 2 z for the
    // restitution coefficient e it takes (alpha falls monotonically from 1.27 at e = 0 to 0 at 1).
    auto alpha = [](double e) {
        return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
               18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
    };
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 60; ++k) (alpha(0.5 * (lo + hi)) > 2.0 * kDampingRatio ? lo : hi) = 0.5 * (lo + hi);
    // pair granular's rolling sds: torque R_eff^2 k_roll theta, capped at mu_roll R_eff F_n; k_roll
    // gives the per-contact 250 N m/rad at the mean R_eff (0.4375 mm; it is a per-pair value in grainlab).
    const double reff = 0.5 * 0.875e-3;
    std::ofstream f(path);
    f.precision(10);
    f << "# written by bench_side_by_side write: the side-by-side case's parameters (SI)\n";
    f << "variable w equal " << box.width << "\nvariable h equal " << box.height << "\n";
    f << "variable kn equal " << kContactKn << "\nvariable kt equal " << kContactKs << "\n";
    f << "variable mu equal " << kFriction << "\nvariable dt equal " << kDt << "\n";
    f << "variable skin equal " << kSkin << "\n";
    f << "variable gamman equal " << gamman << "\nvariable gamman_wall equal " << gamman_wall << "\n";
    f << "variable e_tsuji equal " << 0.5 * (lo + hi) << "\n";
    f << "variable mu_roll equal " << kRollingFriction << "\n";
    f << "variable k_roll equal " << kContactKr / (reff * reff) << "\n";
    f << "variable density equal " << kDensity << "\n";
    f << "variable mass equal " << mass << "\n";
    if (!f) throw std::runtime_error("cannot write " + path);
}

// The box of held walls, filled with the disks; per-contact stiffnesses from bodies in series.
Scene make_scene(const std::vector<Disk>& disks, const Box& box, unsigned threads, bool rolling) {
    grainlab::SceneSettings settings;
    settings.dt = kDt;
    settings.skin = kSkin;
    settings.threads = threads;
    Scene s(settings);
    grainlab::Material m;
    m.density = kDensity;
    m["kn"] = 2.0 * kContactKn;
    m["ks"] = 2.0 * kContactKs;
    m["friction"] = kFriction;
    m["damping_ratio"] = kDampingRatio;
    if (rolling) {
        m["rolling_friction"] = kRollingFriction;
        m["rolling_stiffness"] = 2.0 * kContactKr;
    }
    const auto mat = s.add_material(m);
    const grainlab::Vec2 corners[] = {{0, 0}, {box.width, 0}, {box.width, box.height}, {0, box.height}};
    for (int k = 0; k < 4; ++k) {
        grainlab::WallDef wall;
        wall.a = corners[k];
        wall.b = corners[(k + 1) % 4];
        wall.material = mat;
        s.add_wall(wall);
    }
    for (const Disk& d : disks) {
        grainlab::DiskDef def;
        def.x = d.x;
        def.y = d.y;
        def.radius = d.r;
        def.material = mat;
        s.add_disk(def);
    }
    return s;
}

std::map<std::string, std::string> options(int argc, char** argv, int first) {
    std::map<std::string, std::string> o;
    for (int k = first; k < argc; ++k) {
        const std::string a = argv[k];
        const auto eq = a.find('=');
        if (eq == std::string::npos) throw std::runtime_error("expected key=value, got " + a);
        o[a.substr(0, eq)] = a.substr(eq + 1);
    }
    return o;
}

long option(const std::map<std::string, std::string>& o, const std::string& key, long fallback) {
    const auto it = o.find(key);
    return it == o.end() ? fallback : std::stol(it->second);
}

int write(const std::string& dir) {
    // The benchmarks' 5792-disk packing (radius expansion without friction, bench/dense_packing.cpp).
    grainlab::bench::Packing p = grainlab::bench::make_dense_packing({});
    const Box box{p.width, p.height};
    write_packing(packing_path(dir), *p.scene, box);
    // Masses and contacts as the side-by-side scene sees them (the file's positions, its material).
    Box read_box;
    Scene s = make_scene(read_packing(packing_path(dir), read_box), read_box, 1, false);
    s.step_bound();   // builds the pair list
    write_params(dir + "/params.lmp", s, read_box);
    const auto n = s.contact_counts();
    std::printf("wrote %s/packing.data and params.lmp: %zu disks, %zu disk-disk + %zu wall contacts\n", dir.c_str(),
                s.disks().size(), n.disk_disk, n.disk_wall);
    return 0;
}

int run(const std::string& dir, const std::map<std::string, std::string>& o) {
    const auto threads = static_cast<unsigned>(option(o, "threads", 1));
    const bool rolling = option(o, "rolling", 0) != 0;
    const auto warmup = static_cast<std::uint64_t>(option(o, "warmup", 1000));
    const auto steps = static_cast<std::uint64_t>(option(o, "steps", 20000));
    Box box;
    Scene s = make_scene(read_packing(packing_path(dir), box), box, threads, rolling);
    s.set_adaptive_threads(option(o, "adaptive", 1) != 0);
    s.step_bound();
    const auto n0 = s.contact_counts();
    double mass = 0.0;
    for (const auto& k : s.disks().kin) mass += k.m;
    s.step(warmup);
    const grainlab::StageTimes before = s.stage_times();
    const auto t0 = std::chrono::steady_clock::now();
    s.step(steps);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto n1 = s.contact_counts();
    const std::size_t disks = s.disks().size();
    const grainlab::StageTimes after = s.stage_times();
    // Per stage, ns per particle-step.
    const double per = 1e9 / (double(steps) * double(disks));
    std::printf("disks=%zu threads=%u rolling=%d steps=%llu mass=%.10g disk_disk0=%zu wall0=%zu disk_disk=%zu wall=%zu "
                "rebuilds=%llu seconds=%.6f ns_per_particle_step=%.3f contacts_ns=%.3f integrate_ns=%.3f "
                "threads_used=%.2f\n",
                disks, threads, int(rolling), static_cast<unsigned long long>(steps), mass, n0.disk_disk,
                n0.disk_wall, n1.disk_disk, n1.disk_wall, static_cast<unsigned long long>(after.rebuilds - before.rebuilds),
                seconds, seconds * per, (after.contacts - before.contacts) * per,
                (after.integrate - before.integrate) * per,
                double(after.threads - before.threads) / double(steps));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (argc < 3 || (mode != "write" && mode != "run")) {
            std::fprintf(stderr, "usage: bench_side_by_side write DIR | run DIR [threads=1] [rolling=0] [warmup=1000] "
                                 "[steps=20000] [adaptive=1: the thread count adapts; 0 pins it]\n");
            return 2;
        }
        if (mode == "write") return write(argv[2]);
        return run(argv[2], options(argc, argv, 3));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_side_by_side: %s\n", e.what());
        return 1;
    }
}
