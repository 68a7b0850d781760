// Scalar time histories (time, energy, wall loads, ...) in an HDF5 file
// that stays readable while the run is going and after it is killed.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace grainlab::io {

// Layout: one 1-D extendible dataset of doubles per column, /history/<name>,
// plus attributes on the root group. Read it with h5py as
//   f = h5py.File(path, "r");  f["history/time"][:]
// The file is in SWMR-write mode between construction and close(), so it
// can be read meanwhile with h5py.File(path, "r", swmr=True). A run that
// is killed leaves every flushed row readable, but the file still carries
// its "open for writing" mark: open it with swmr=True, or clear the mark
// with `h5clear -s path` before using tools without SWMR support.
//
// Attributes: HDF5 1.10 cannot create attributes in SWMR mode, so
// set_attribute() only records them; close() ends the SWMR session, reopens
// the file read-write and writes them. A killed run therefore keeps its
// rows but loses its attributes.
//
// Columns may carry a `units` and a `description` attribute (written with
// the dataset, so a killed run keeps them), and a column may be stored as
// 64-bit integers (the step number: exact, and an integer to every reader).
// Root attributes given at construction are written before SWMR starts, so
// a killed run keeps those too (the provenance of the file).
//
// Every HDF5 failure becomes a std::runtime_error naming the file. Not
// thread-safe (neither is the serial HDF5 library).
using AttributeValue = std::variant<double, std::string>;
using AttributeList = std::vector<std::pair<std::string, AttributeValue>>;

struct HistoryColumnSpec {
    std::string name;
    std::string units;        // SI, "1" for a pure number; "" writes no attribute
    std::string description;  // one line; "" writes no attribute
    bool integer = false;     // stored as int64 (values must be whole numbers)
};

class Hdf5History {
public:
    // Rows are kept in memory and written in blocks of this many.
    static constexpr std::size_t kBufferRows = 64;

    // Creates (truncates) the file. Column names must be unique, non-empty,
    // and not contain '/' or be "." (std::invalid_argument otherwise).
    Hdf5History(std::string path, std::vector<std::string> columns);
    Hdf5History(std::string path, std::vector<HistoryColumnSpec> columns, const AttributeList& root);
    ~Hdf5History();  // calls close(), swallowing any error
    // Movable (a moved-from history acts as closed). Not move-assignable:
    // that would have to close the target file and could not report errors.
    Hdf5History(Hdf5History&&) noexcept;
    Hdf5History& operator=(Hdf5History&&) = delete;
    Hdf5History(const Hdf5History&) = delete;
    Hdf5History& operator=(const Hdf5History&) = delete;

    // One value per column, in construction order; std::invalid_argument
    // when the size differs. Writes a block once kBufferRows are buffered.
    void append(const std::vector<double>& row);
    // Writes the buffered rows and flushes the file to disk. A failed flush
    // keeps the rows buffered, so calling it again retries.
    void flush();
    // Recorded now, written by close(). Last value per name wins; a name
    // may change from number to text. std::invalid_argument for "".
    void set_attribute(const std::string& name, double value);
    void set_attribute(const std::string& name, const std::string& text);
    // Flushes, ends the SWMR session, writes the attributes and closes.
    // Idempotent; after it append/flush/set_attribute throw std::logic_error.
    void close();

    std::size_t rows() const;  // rows appended so far, flushed or not

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Adds or replaces `attributes` on the root group of an HDF5 file that no
// one has open (e.g. a results table after the run), creating the file when
// the path does not exist. Each of `if_absent` is written only where the
// file has no attribute of that name: the provenance of a separate results
// file, while a history keeps the record of the run that made it. Throws
// std::runtime_error naming the file on failure.
void write_attributes(const std::string& path, const AttributeList& attributes,
                      const AttributeList& if_absent = {});

}  // namespace grainlab::io
