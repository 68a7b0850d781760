// The observers a run records with: VTK frames, an HDF5 history, the
// autosave checkpoint. Each claims its file for the process (io/output_claim.hpp)
// before writing anything, so two outputs of one run cannot clash.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/hdf5_history.hpp"
#include "io/output_claim.hpp"
#include "io/vtk_series.hpp"
#include "io/vtk_writer_thread.hpp"
#include "runner/observer.hpp"
#include "runner/provenance.hpp"

namespace grainlab::runner {

class VtkObserver : public Observer {
public:
    // `phase`, if given, labels each frame (a string in the .pvd).
    VtkObserver(std::uint64_t every, const std::string& dir, const std::string& name, io::VtkCompression compression,
                std::function<std::string()> phase = {});
    // Takes the snapshots; a background thread writes them (io/vtk_writer_thread.hpp).
    void observe(const Scene& scene) override;
    void close() override;

private:
    io::OutputClaim claim_;   // before series_: a clash is refused before anything is written
    io::VtkWriterThread series_;
    std::function<std::string()> phase_;
};

// Writes a checkpoint every `every` steps (and, called by the interrupt
// handling, on an interrupt).
class CheckpointObserver : public Observer {
public:
    CheckpointObserver(std::uint64_t every, std::string path)
        : Observer(every), path_(std::move(path)), claim_(path_, "autosave file") {}
    void observe(const Scene& scene) override;
    void close() override { claim_.release(); }

private:
    std::string path_;
    io::OutputClaim claim_;
};

// What a column reads; contact counts are computed once per row.
struct RowContext {
    const Scene& scene;
    std::size_t disk_disk, disk_wall;
};

struct HistoryColumn {
    std::string name;
    std::function<double(const RowContext&)> get;
    std::string units;         // SI ("1": a pure number), written as the column's `units`
    std::string description;   // one line, the column's `description`
    bool integer = false;      // stored as int64 (the step)
};

// The built-in columns for this scene, in order: step, time, dt, energies,
// contacts, then force and moment of every wall.
std::vector<HistoryColumn> builtin_columns(const Scene& scene);

class HistoryObserver : public Observer {
public:
    HistoryObserver(std::uint64_t every, const std::string& path, std::vector<HistoryColumn> columns,
                    Provenance provenance);
    void observe(const Scene& scene) override;
    // Adds the end of the run to the root attributes and closes the file.
    void close() override;

private:
    static std::vector<io::HistoryColumnSpec> specs(const std::vector<HistoryColumn>& columns);
    std::vector<HistoryColumn> columns_;
    std::vector<double> row_;
    io::OutputClaim claim_;   // before file_: a clash is refused before the file is truncated
    Provenance provenance_;   // root attributes: at creation, and with the end time at close
    io::Hdf5History file_;
    bool closed_ = false;
};

}  // namespace grainlab::runner
