#include "io/hdf5_history.hpp"

#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <variant>

#include <hdf5.h>

#include "io/hdf5_util.hpp"

namespace grainlab::io {
namespace {

using hdf5::check;
using hdf5::hdf5_error;
using hdf5::Id;
using hdf5::QuietErrors;

// Chunk length of every column. Rows arrive in blocks of kBufferRows, so a
// chunk is rewritten up to 16 times before it is full; 8 KiB chunks keep the
// chunk index small for long runs without making short files large.
constexpr hsize_t kChunkRows = 1024;

using Value = AttributeValue;
using Attributes = AttributeList;

void validate_columns(const std::vector<HistoryColumnSpec>& columns) {
    if (columns.empty()) throw std::invalid_argument("Hdf5History: at least one column is needed");
    std::set<std::string> seen;
    for (const auto& column : columns) {
        const std::string& name = column.name;
        if (name.empty() || name == "." || name.find('/') != std::string::npos)
            throw std::invalid_argument("Hdf5History: column name '" + name +
                                        "' is not a valid HDF5 name (empty, '.' or has '/')");
        if (!seen.insert(name).second)
            throw std::invalid_argument("Hdf5History: column '" + name + "' appears twice");
    }
}

void write_attribute(hid_t object, const std::string& name, const Value& value,
                     const std::string& path) {
    const std::string action = "write attribute '" + name + "'";
    // Replace rather than update: the new value may have another type.
    if (check(H5Aexists(object, name.c_str()), path, action) > 0)
        check(H5Adelete(object, name.c_str()), path, action);
    Id space(check(H5Screate(H5S_SCALAR), path, action), H5Sclose);
    if (const double* number = std::get_if<double>(&value)) {
        Id attribute(check(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space.get(),
                                      H5P_DEFAULT, H5P_DEFAULT),
                           path, action),
                     H5Aclose);
        check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, number), path, action);
        return;
    }
    // Variable-length UTF-8, which h5py hands back as a Python str.
    Id type(check(H5Tcopy(H5T_C_S1), path, action), H5Tclose);
    check(H5Tset_size(type.get(), H5T_VARIABLE), path, action);
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), path, action);
    Id attribute(check(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                                  H5P_DEFAULT),
                       path, action),
                 H5Aclose);
    const char* text = std::get<std::string>(value).c_str();
    check(H5Awrite(attribute.get(), type.get(), &text), path, action);
}

void store_attributes(const std::string& path, const Attributes& attributes) {
    Id file(check(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), path, "open the file"),
            H5Fclose);
    Id root(check(H5Gopen2(file.get(), "/", H5P_DEFAULT), path, "open the root group"),
            H5Gclose);
    for (const auto& [name, value] : attributes) write_attribute(root.get(), name, value, path);
    root.reset();
    check(file.reset(), path, "close the file");
}

std::vector<HistoryColumnSpec> plain_columns(std::vector<std::string> names) {
    std::vector<HistoryColumnSpec> out;
    for (auto& name : names) out.push_back({std::move(name), "", "", false});
    return out;
}

}  // namespace

struct Hdf5History::Impl {
    std::string path;
    std::vector<HistoryColumnSpec> columns;
    Id file;
    std::vector<Id> datasets;                  // one per column
    std::vector<std::vector<double>> pending;  // unwritten rows, one vector per column
    hsize_t written = 0;                       // rows on disk
    std::map<std::string, Value> attributes;   // written by close()
    bool open = true;

    void require_open(const char* operation) const {
        if (!open)
            throw std::logic_error(std::string("Hdf5History::") + operation + ": '" + path +
                                   "' is already closed");
    }

    void write_pending() {
        const hsize_t count = pending.front().size();
        if (count == 0) return;
        const hsize_t total = written + count;
        for (std::size_t c = 0; c < columns.size(); ++c) {
            const std::string action = "append to column '" + columns[c].name + "'";
            const hid_t dataset = datasets[c].get();
            check(H5Dset_extent(dataset, &total), path, action);
            Id file_space(check(H5Dget_space(dataset), path, action), H5Sclose);
            check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &written, nullptr, &count,
                                      nullptr),
                  path, action);
            Id memory_space(check(H5Screate_simple(1, &count, nullptr), path, action), H5Sclose);
            check(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(),
                           H5P_DEFAULT, pending[c].data()),
                  path, action);
        }
        check(H5Fflush(file.get(), H5F_SCOPE_LOCAL), path, "flush the file");
        // Only now: if a column failed above, the retry rewrites the same rows.
        written = total;
        for (auto& column : pending) column.clear();
    }
};

Hdf5History::Hdf5History(std::string path, std::vector<std::string> columns)
    : Hdf5History(std::move(path), plain_columns(std::move(columns)), {}) {}

Hdf5History::Hdf5History(std::string path, std::vector<HistoryColumnSpec> columns, const AttributeList& root)
    : impl_(std::make_unique<Impl>()) {
    validate_columns(columns);
    QuietErrors quiet;
    Impl& s = *impl_;
    s.path = std::move(path);
    s.columns = std::move(columns);
    s.pending.resize(s.columns.size());
    for (auto& column : s.pending) column.reserve(kBufferRows);

    // SWMR needs the newest file format.
    Id access(check(H5Pcreate(H5P_FILE_ACCESS), s.path, "create the file"), H5Pclose);
    check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), s.path,
          "create the file");
    s.file = Id(check(H5Fcreate(s.path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()), s.path,
                      "create the file"),
                H5Fclose);
    {
        const std::string action = "create the history datasets";
        Id group(check(H5Gcreate2(s.file.get(), "history", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       s.path, action),
                 H5Gclose);
        const hsize_t empty = 0, unlimited = H5S_UNLIMITED;
        Id space(check(H5Screate_simple(1, &empty, &unlimited), s.path, action), H5Sclose);
        Id layout(check(H5Pcreate(H5P_DATASET_CREATE), s.path, action), H5Pclose);
        check(H5Pset_chunk(layout.get(), 1, &kChunkRows), s.path, action);
        for (const auto& column : s.columns) {
            // Rows arrive as doubles; HDF5 converts them to the file's type on write.
            const hid_t type = column.integer ? H5T_STD_I64LE : H5T_IEEE_F64LE;
            s.datasets.emplace_back(
                check(H5Dcreate2(group.get(), column.name.c_str(), type, space.get(),
                                 H5P_DEFAULT, layout.get(), H5P_DEFAULT),
                      s.path, action),
                H5Dclose);
            // Attributes cannot be created in SWMR mode: now or never.
            if (!column.units.empty())
                write_attribute(s.datasets.back().get(), "units", column.units, s.path);
            if (!column.description.empty())
                write_attribute(s.datasets.back().get(), "description", column.description, s.path);
        }
        Id top(check(H5Gopen2(s.file.get(), "/", H5P_DEFAULT), s.path, "open the root group"), H5Gclose);
        for (const auto& [name, value] : root) write_attribute(top.get(), name, value, s.path);
    }  // only datasets may stay open across H5Fstart_swmr_write
    check(H5Fstart_swmr_write(s.file.get()), s.path, "start SWMR writing");
}

Hdf5History::~Hdf5History() {
    try {
        close();
    } catch (...) {
        // A destructor cannot report; call close() to see errors.
    }
}

Hdf5History::Hdf5History(Hdf5History&&) noexcept = default;

void Hdf5History::append(const std::vector<double>& row) {
    if (!impl_) throw std::logic_error("Hdf5History::append: moved-from history");
    Impl& s = *impl_;
    s.require_open("append");
    if (row.size() != s.columns.size())
        throw std::invalid_argument("Hdf5History::append: row has " + std::to_string(row.size()) +
                                    " values but '" + s.path + "' has " +
                                    std::to_string(s.columns.size()) + " columns");
    for (std::size_t c = 0; c < row.size(); ++c)
        if (s.columns[c].integer && row[c] != std::trunc(row[c]))
            throw std::invalid_argument("Hdf5History::append: column '" + s.columns[c].name +
                                        "' holds integers, got " + std::to_string(row[c]));
    for (std::size_t c = 0; c < row.size(); ++c) s.pending[c].push_back(row[c]);
    if (s.pending.front().size() >= kBufferRows) flush();
}

void Hdf5History::flush() {
    if (!impl_) throw std::logic_error("Hdf5History::flush: moved-from history");
    impl_->require_open("flush");
    QuietErrors quiet;
    impl_->write_pending();
}

void Hdf5History::set_attribute(const std::string& name, double value) {
    if (!impl_) throw std::logic_error("Hdf5History::set_attribute: moved-from history");
    impl_->require_open("set_attribute");
    if (name.empty()) throw std::invalid_argument("Hdf5History::set_attribute: empty name");
    impl_->attributes[name] = value;
}

void Hdf5History::set_attribute(const std::string& name, const std::string& text) {
    if (!impl_) throw std::logic_error("Hdf5History::set_attribute: moved-from history");
    impl_->require_open("set_attribute");
    if (name.empty()) throw std::invalid_argument("Hdf5History::set_attribute: empty name");
    impl_->attributes[name] = text;
}

void Hdf5History::close() {
    if (!impl_ || !impl_->open) return;
    Impl& s = *impl_;
    s.open = false;  // whatever fails below, a second close() is a no-op
    QuietErrors quiet;
    // Release every handle even when writing fails, then report the first error.
    std::exception_ptr error;
    try {
        s.write_pending();
    } catch (...) {
        error = std::current_exception();
    }
    s.datasets.clear();
    if (s.file.reset() < 0 && !error)
        error = std::make_exception_ptr(hdf5_error(s.path, "close the file"));
    if (error) std::rethrow_exception(error);
    if (!s.attributes.empty())
        store_attributes(s.path, Attributes(s.attributes.begin(), s.attributes.end()));
}

std::size_t Hdf5History::rows() const {
    if (!impl_) return 0;
    return static_cast<std::size_t>(impl_->written) + impl_->pending.front().size();
}

void write_attributes(const std::string& path, const AttributeList& attributes,
                      const AttributeList& if_absent) {
    QuietErrors quiet;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec) && !ec) {
        Id created(check(H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), path,
                         "create the file"),
                   H5Fclose);
        check(created.reset(), path, "close the file");
    }
    Attributes all = attributes;
    if (!if_absent.empty()) {
        Id file(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path, "open the file"),
                H5Fclose);
        for (const auto& [name, value] : if_absent) {
            const htri_t there = check(H5Aexists_by_name(file.get(), "/", name.c_str(), H5P_DEFAULT),
                                       path, "read attribute '" + name + "'");
            if (there == 0) all.emplace_back(name, value);
        }
        check(file.reset(), path, "close the file");
    }
    store_attributes(path, all);
}

}  // namespace grainlab::io
