// Observers the Lua layer can attach to a scene: VTK frames and an HDF5 history.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/hdf5_history.hpp"
#include "io/output_claim.hpp"
#include "io/vtk_series.hpp"
#include "io/vtk_writer_thread.hpp"
#include "lua-bindings/provenance.hpp"
#include "lua-bindings/session.hpp"

namespace grainlab::lua {

class VtkObserver : public Observer {
public:
    // `phase_ref`: a registry reference to a function returning the frame's
    // phase label (a string), owned and released with `L`; LUA_NOREF for none.
    VtkObserver(std::uint64_t every, const std::string& dir, const std::string& name,
                io::VtkCompression compression, lua_State* L = nullptr, int phase_ref = LUA_NOREF);
    ~VtkObserver() override;
    // Takes the snapshots; a background thread writes them (io/vtk_writer_thread.hpp).
    void observe(lua_State* L, Session& s) override;
    void close() override;

private:
    io::OutputClaim claim_;   // before series_: a clash is refused before anything is written
    io::VtkWriterThread series_;
    lua_State* L_ = nullptr;
    int phase_ref_ = LUA_NOREF;
};

// What a built-in column reads; contact counts are computed once per row.
struct RowContext {
    const Scene& scene;
    std::size_t disk_disk, disk_wall;
};

// Writes a checkpoint every `every` steps, and on an interrupt.
class CheckpointObserver : public Observer {
public:
    CheckpointObserver(std::uint64_t every, std::string path)
        : Observer(every), path_(std::move(path)), claim_(path_, "autosave file") {}
    void observe(lua_State* L, Session& s) override;
    void close() override { claim_.release(); }

private:
    std::string path_;
    io::OutputClaim claim_;
};

// A column is either built in (a getter on the scene) or a Lua function
// returning a number, called when a row is recorded.
struct HistoryColumn {
    std::string name;
    std::function<double(const RowContext&)> get;
    int lua_ref = LUA_NOREF;
    std::string units;         // SI ("1": a pure number), written as the column's `units`
    std::string description;   // one line, the column's `description`
    bool integer = false;      // stored as int64 (the step)
};

class HistoryObserver : public Observer {
public:
    // Owns the registry references of the Lua columns (released with L, even
    // if no row was ever recorded).
    HistoryObserver(lua_State* L, std::uint64_t every, const std::string& path, std::vector<HistoryColumn> columns);
    ~HistoryObserver() override;
    void observe(lua_State* L, Session& s) override;
    void close() override;
    io::Hdf5History& file() { return file_; }

private:
    static std::vector<io::HistoryColumnSpec> specs(const std::vector<HistoryColumn>& columns);
    std::vector<HistoryColumn> columns_;
    std::vector<double> row_;
    io::OutputClaim claim_;   // before file_: a clash is refused before the file is truncated
    Provenance provenance_;   // root attributes: at creation, and with the end time at close
    io::Hdf5History file_;
    bool closed_ = false;
    lua_State* L_ = nullptr;
};

// The built-in columns for this scene, in order: step, time, dt, energies,
// contacts, then force and moment of every wall.
std::vector<HistoryColumn> builtin_columns(const Scene& scene);

}  // namespace grainlab::lua
