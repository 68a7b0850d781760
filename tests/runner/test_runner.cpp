// A whole run without Lua: the runner (runner/) records a history, VTK frames
// and an autosave of a disk in free fall, with a caller's event and a stop
// check, and stops on the scene's stop flag. The numbers are checked against
// the leapfrog's exact free-fall positions and against the live scene.
#include <hdf5.h>

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "core/scene.hpp"
#include "core/state_hash.hpp"
#include "io/checkpoint_file.hpp"
#include "runner/outputs.hpp"
#include "runner/run_loop.hpp"

namespace grainlab::runner {
namespace {

namespace fs = std::filesystem;

constexpr double kG = 9.81, kDt = 5e-6, kY0 = 1.0;   // dt below the stability bound of the lone disk

// One disk falling freely (no contact in 200 steps), at a fixed step.
Scene falling_disk() {
    SceneSettings set;
    set.gravity = {0.0, -kG};
    set.dt = kDt;
    Scene s(set);
    s.add_material(Material{});
    DiskDef d;
    d.x = 0.0, d.y = kY0, d.radius = 1e-3;
    s.add_disk(d);
    return s;
}

// The central-difference position after n steps from rest under constant g:
// v(k + 1/2) = -(k + 1) g dt, y(n) = y0 - g dt^2 n (n + 1) / 2.
double leapfrog_y(double n) { return kY0 - kG * kDt * kDt * n * (n + 1.0) / 2.0; }

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("grainlab-test-runner-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

struct H5Id {
    hid_t id;
    herr_t (*closer)(hid_t);
    ~H5Id() {
        if (id >= 0) closer(id);
    }
};

std::vector<double> read_column(const fs::path& file, const std::string& name) {
    H5Id f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    if (f.id < 0) return {};
    H5Id dataset{H5Dopen2(f.id, ("history/" + name).c_str(), H5P_DEFAULT), H5Dclose};
    if (dataset.id < 0) return {};
    H5Id space{H5Dget_space(dataset.id), H5Sclose};
    hsize_t length = 0;
    H5Sget_simple_extent_dims(space.id, &length, nullptr);
    std::vector<double> values(length);
    if (length && H5Dread(dataset.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) return {};
    return values;
}

// A caller's event every 25 steps, and a stop once the disk is below `floor`.
struct Hooks : RunHooks {
    const Scene* scene = nullptr;
    std::uint64_t next = 25;
    std::vector<std::uint64_t> events;
    double floor = -1e9;
    std::uint64_t next_event() const override { return next; }
    void after_batch(std::uint64_t step) override {
        if (step < next) return;
        events.push_back(step);
        next = step + 25;
    }
    bool stop(std::uint64_t) override { return scene->disks().kin[0].y < floor; }
};

TEST(Runner, WholeRunRecordsHistoryFramesAndAutosave) {
    const fs::path dir = fresh_dir("whole");
    Scene scene = falling_disk();
    Runner runner;
    std::vector<HistoryColumn> columns = builtin_columns(scene);
    columns.push_back({"y", [](const RowContext& r) { return r.scene.disks().kin[0].y; }, "m", "the disk's height"});
    Provenance provenance;
    provenance.attributes.emplace_back("program", std::string("test_runner"));
    auto history = std::make_unique<HistoryObserver>(10, (dir / "history.h5").string(), std::move(columns), provenance);
    history->next = scene.steps();
    runner.add(std::move(history));
    auto frames = std::make_unique<VtkObserver>(50, dir.string(), "run", io::VtkCompression::lz4,
                                                [] { return std::string("fall"); });
    frames->next = scene.steps();
    runner.add(std::move(frames));
    auto autosave = std::make_unique<CheckpointObserver>(100, (dir / "autosave.h5").string());
    autosave->next = scene.steps() + 100;
    runner.add(std::move(autosave));

    Hooks hooks;
    hooks.scene = &scene;
    EXPECT_EQ(runner.run(scene, RunRequest{200, 0}, hooks), 200u);
    EXPECT_EQ(scene.steps(), 200u);
    EXPECT_EQ(hooks.events, (std::vector<std::uint64_t>{25, 50, 75, 100, 125, 150, 175, 200}));
    // The autosave holds the state at the end (the forced last observation):
    // restored, it is the same state, and it steps on to the same bits.
    std::unique_ptr<Scene> restored = load_scene(io::read_checkpoint((dir / "autosave.h5").string()));
    EXPECT_EQ(restored->steps(), 200u);
    EXPECT_EQ(state_hash(*restored), state_hash(scene));
    runner.close_all([](const std::exception& e) { ADD_FAILURE() << "closing: " << e.what(); });
    EXPECT_TRUE(runner.observers().empty());

    // History: a row every 10 steps, 0 to 200, with the exact leapfrog height.
    const std::vector<double> step = read_column(dir / "history.h5", "step");
    const std::vector<double> time = read_column(dir / "history.h5", "time");
    const std::vector<double> y = read_column(dir / "history.h5", "y");
    ASSERT_EQ(step.size(), 21u);
    ASSERT_EQ(y.size(), 21u);
    for (std::size_t k = 0; k < step.size(); ++k) {
        EXPECT_EQ(step[k], double(10 * k));
        // n additions of dt: round-off of n ulps at most.
        EXPECT_NEAR(time[k], double(10 * k) * kDt, 1e-12);
        // y0 - g dt^2 n(n+1)/2 from a sum of n increments: 1e-12 m is far above its round-off.
        EXPECT_NEAR(y[k], leapfrog_y(double(10 * k)), 1e-12) << "row " << k;
    }
    // Frames: steps 0, 50, ..., 200 in the collection, each with its phase.
    std::ifstream pvd(dir / "run.pvd");
    std::stringstream text;
    text << pvd.rdbuf();
    std::size_t datasets = 0, at = 0;
    while ((at = text.str().find("<DataSet", at)) != std::string::npos) ++datasets, ++at;
    EXPECT_EQ(datasets, 5u * 3u) << text.str();   // particles, walls and contacts per frame (no clumps)
    for (int frame = 0; frame < 5; ++frame) {
        char file[48];
        std::snprintf(file, sizeof file, "run_particles_%06d.vtp", frame);
        EXPECT_TRUE(fs::exists(dir / file)) << file;
    }
    restored->step(50);
    scene.step(50);
    EXPECT_EQ(state_hash(*restored), state_hash(scene));
    fs::remove_all(dir);
}

TEST(Runner, StopCheckEndsTheRunAndTheStopFlagInterruptsIt) {
    Scene scene = falling_disk();
    Runner runner;
    Hooks hooks;
    hooks.scene = &scene;
    hooks.floor = leapfrog_y(130.0);   // above it at the check of step 120, below at 140
    // No step limit: the stop check, every 20 steps, ends the run at step 140.
    EXPECT_EQ(runner.run(scene, RunRequest{0, 20}, hooks), 140u);
    volatile std::sig_atomic_t flag = 2;
    scene.set_stop_flag(&flag);
    try {
        runner.run(scene, RunRequest{100, 0});
        FAIL() << "expected a RunError";
    } catch (const RunError& e) {
        EXPECT_NE(std::string(e.what()).find("interrupted by signal 2 at step 140"), std::string::npos) << e.what();
    }
    EXPECT_EQ(scene.steps(), 140u);
    EXPECT_FALSE(runner.running());
}

}  // namespace
}  // namespace grainlab::runner
