#include "io/vtk_series.hpp"

#include "io/atomic_file.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

namespace grainlab::io {
namespace {

namespace fs = std::filesystem;
using Values = std::vector<double>;
using Ids = std::vector<std::int64_t>;

// File name parts, in the order of the .pvd "part" numbers.
constexpr std::array<const char*, 4> kParts = {"particles", "walls", "contacts", "clumps"};

// ---- input checks -------------------------------------------------------

template <typename Vector>
void require_length(const char* frame, const char* field, const Vector& v, std::size_t n) {
    if (v.size() != n)
        throw std::invalid_argument(std::string("VtkSeries::write: ") + frame + "." + field +
                                    " has " + std::to_string(v.size()) + " entries, expected " +
                                    std::to_string(n) + " (the length of x/x0)");
}

void validate(const DiskFrame& d) {
    const std::size_t n = d.size();
    const char* f = "DiskFrame";
    require_length(f, "y", d.y, n);
    require_length(f, "radius", d.radius, n);
    require_length(f, "vx", d.vx, n);
    require_length(f, "vy", d.vy, n);
    require_length(f, "omega", d.omega, n);
    require_length(f, "angle", d.angle, n);
    require_length(f, "ux", d.ux, n);
    require_length(f, "uy", d.uy, n);
    require_length(f, "id", d.id, n);
    require_length(f, "clump", d.clump, n);
}

void validate(const WallFrame& w) {
    const std::size_t n = w.size();
    const char* f = "WallFrame";
    require_length(f, "y0", w.y0, n);
    require_length(f, "x1", w.x1, n);
    require_length(f, "y1", w.y1, n);
    require_length(f, "fx", w.fx, n);
    require_length(f, "fy", w.fy, n);
    require_length(f, "moment", w.moment, n);
    require_length(f, "id", w.id, n);
}

void validate(const ContactFrame& c) {
    const std::size_t n = c.size();
    const char* f = "ContactFrame";
    require_length(f, "y0", c.y0, n);
    require_length(f, "x1", c.x1, n);
    require_length(f, "y1", c.y1, n);
    require_length(f, "fn", c.fn, n);
    require_length(f, "fs", c.fs, n);
    require_length(f, "nx", c.nx, n);
    require_length(f, "ny", c.ny, n);
    require_length(f, "a", c.a, n);
    require_length(f, "b", c.b, n);
}

// ---- atomic replacement -------------------------------------------------

[[noreturn]] void fail(const std::string& what, const fs::path& path, const std::string& why) {
    throw std::runtime_error("VtkSeries: " + what + " '" + path.string() + "': " + why);
}

void write_text_atomically(const fs::path& path, const std::string& text) {
    write_atomically(path.string(), text.data(), text.size(), "VtkSeries");
}

// ---- PVD text -----------------------------------------------------------

std::string xml_escape(const std::string& text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default: out += c;
        }
    }
    return out;
}

// Shortest text that reads back to the same double, independent of locale.
std::string exact(double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

// ---- VTK data -----------------------------------------------------------

vtkSmartPointer<vtkDoubleArray> scalars(const char* name, const Values& values) {
    auto array = vtkSmartPointer<vtkDoubleArray>::New();
    array->SetName(name);
    array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i)
        array->SetValue(static_cast<vtkIdType>(i), values[i]);
    return array;
}

// ParaView glyphs and colours by 3-vectors, so 2D vectors get z = 0.
vtkSmartPointer<vtkDoubleArray> vectors(const char* name, const Values& xs, const Values& ys) {
    auto array = vtkSmartPointer<vtkDoubleArray>::New();
    array->SetName(name);
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(static_cast<vtkIdType>(xs.size()));
    for (std::size_t i = 0; i < xs.size(); ++i) {
        const double tuple[3] = {xs[i], ys[i], 0.0};
        array->SetTypedTuple(static_cast<vtkIdType>(i), tuple);
    }
    return array;
}

// (cos a, sin a, 0): the vector ParaView's Glyph filter orients by.
vtkSmartPointer<vtkDoubleArray> orientation(const Values& angles) {
    auto array = vtkSmartPointer<vtkDoubleArray>::New();
    array->SetName("orientation");
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(static_cast<vtkIdType>(angles.size()));
    for (std::size_t i = 0; i < angles.size(); ++i) {
        const double tuple[3] = {std::cos(angles[i]), std::sin(angles[i]), 0.0};
        array->SetTypedTuple(static_cast<vtkIdType>(i), tuple);
    }
    return array;
}

// Each segment owns its two points, so a per-segment value repeated on both
// ends is exact point data: filters that take point scalars (Tube's radius)
// use it without a Cell Data to Point Data step.
Values on_both_ends(const Values& per_segment) {
    Values out;
    out.reserve(2 * per_segment.size());
    for (const double v : per_segment) out.insert(out.end(), {v, v});
    return out;
}

vtkSmartPointer<vtkTypeInt64Array> integers(const char* name, const Ids& values) {
    auto array = vtkSmartPointer<vtkTypeInt64Array>::New();
    array->SetName(name);
    array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i)
        array->SetValue(static_cast<vtkIdType>(i), values[i]);
    return array;
}

vtkSmartPointer<vtkPoints> points(const Values& xs, const Values& ys) {
    auto result = vtkSmartPointer<vtkPoints>::New();
    result->SetData(vectors("points", xs, ys));
    return result;
}

// Segment i runs from point 2i to point 2i+1.
vtkSmartPointer<vtkPoints> segment_points(const Values& x0, const Values& y0, const Values& x1,
                                          const Values& y1) {
    Values xs, ys;
    xs.reserve(2 * x0.size());
    ys.reserve(2 * x0.size());
    for (std::size_t i = 0; i < x0.size(); ++i) {
        xs.insert(xs.end(), {x0[i], x1[i]});
        ys.insert(ys.end(), {y0[i], y1[i]});
    }
    return points(xs, ys);
}

// `count` cells of `size` consecutive points each (vertices or lines).
vtkSmartPointer<vtkCellArray> consecutive_cells(std::size_t count, vtkIdType size) {
    const auto n = static_cast<vtkIdType>(count);
    auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
    offsets->SetNumberOfTuples(n + 1);
    for (vtkIdType i = 0; i <= n; ++i) offsets->SetValue(i, i * size);
    auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
    connectivity->SetNumberOfTuples(n * size);
    for (vtkIdType i = 0; i < n * size; ++i) connectivity->SetValue(i, i);
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets, connectivity);
    return cells;
}

// "TimeValue" is the field ParaView reads as a file's time when the file is
// opened on its own, without the .pvd.
void stamp(vtkPolyData* data, std::int64_t step, double time, const std::string& phase) {
    data->GetFieldData()->AddArray(scalars("TimeValue", {time}));
    data->GetFieldData()->AddArray(integers("step", {step}));
    if (phase.empty()) return;
    auto label = vtkSmartPointer<vtkStringArray>::New();
    label->SetName("phase");
    label->InsertNextValue(phase);
    data->GetFieldData()->AddArray(label);
}

vtkSmartPointer<vtkPolyData> particles_data(const DiskFrame& d) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points(d.x, d.y));
    data->SetVerts(consecutive_cells(d.size(), 1));
    vtkPointData* p = data->GetPointData();
    p->AddArray(scalars("radius", d.radius));
    p->AddArray(vectors("velocity", d.vx, d.vy));
    p->AddArray(scalars("angular_velocity", d.omega));
    p->AddArray(scalars("angle", d.angle));
    p->AddArray(orientation(d.angle));
    p->AddArray(vectors("displacement", d.ux, d.uy));
    p->AddArray(integers("id", d.id));
    p->AddArray(integers("clump_id", d.clump));
    return data;
}

vtkSmartPointer<vtkPolyData> clumps_data(const ClumpFrame& c) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points(c.x, c.y));
    data->SetVerts(consecutive_cells(c.size(), 1));
    vtkPointData* p = data->GetPointData();
    p->AddArray(scalars("angle", c.angle));
    p->AddArray(orientation(c.angle));
    p->AddArray(scalars("radius", c.radius));
    p->AddArray(vectors("velocity", c.vx, c.vy));
    p->AddArray(scalars("angular_velocity", c.omega));
    p->AddArray(integers("id", c.id));
    return data;
}

vtkSmartPointer<vtkPolyData> walls_data(const WallFrame& w) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(segment_points(w.x0, w.y0, w.x1, w.y1));
    data->SetLines(consecutive_cells(w.size(), 2));
    vtkCellData* c = data->GetCellData();
    c->AddArray(vectors("force", w.fx, w.fy));
    c->AddArray(scalars("moment", w.moment));
    c->AddArray(integers("id", w.id));
    return data;
}

vtkSmartPointer<vtkPolyData> contacts_data(const ContactFrame& k) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(segment_points(k.x0, k.y0, k.x1, k.y1));
    data->SetLines(consecutive_cells(k.size(), 2));
    vtkCellData* c = data->GetCellData();
    c->AddArray(scalars("normal_force", k.fn));
    c->AddArray(scalars("shear_force", k.fs));
    c->AddArray(vectors("normal", k.nx, k.ny));
    c->AddArray(integers("body_a", k.a));
    c->AddArray(integers("body_b", k.b));
    vtkPointData* p = data->GetPointData();
    p->AddArray(scalars("normal_force", on_both_ends(k.fn)));
    p->AddArray(scalars("shear_force", on_both_ends(k.fs)));
    return data;
}

// VTK reports errors as text through ErrorEvent (and prints them when no one
// listens); keep the message, drop its "ERROR: In file, line" header and
// the object's class and address.
void collect_error(vtkObject*, unsigned long, void* client, void* call) {
    auto& messages = *static_cast<std::string*>(client);
    const std::string text = call ? static_cast<const char*>(call) : "";
    std::size_t start = text.find('\n');
    start = start == std::string::npos ? 0 : start + 1;
    const std::size_t prefix = text.find("): ", start);  // "vtkClassName (0x...): "
    if (prefix != std::string::npos) start = prefix + 3;
    std::string line = text.substr(start);
    while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
    if (line.empty()) return;
    if (!messages.empty()) messages += "; ";
    messages += line;
}

void write_polydata(vtkPolyData* data, const fs::path& path, VtkCompression compression) {
    std::string messages;
    auto listener = vtkSmartPointer<vtkCallbackCommand>::New();
    listener->SetCallback(collect_error);
    listener->SetClientData(&messages);

    // The pipeline executive adds a generic "returned failure" report with
    // nothing the writer's own message lacks; an observer without a
    // callback keeps it off stderr.
    auto silence = vtkSmartPointer<vtkCallbackCommand>::New();

    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->AddObserver(vtkCommand::ErrorEvent, listener);
    writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, silence);
    writer->SetInputData(data);
    // Into memory, then one write: writing the file itself, the writer made
    // thousands of small writes and seeks.
    writer->WriteToOutputStringOn();
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();  // raw bytes: no base64 inflation
    switch (compression) {
        case VtkCompression::none: writer->SetCompressorTypeToNone(); break;
        case VtkCompression::lz4: writer->SetCompressorTypeToLZ4(); break;
        case VtkCompression::zlib: writer->SetCompressorTypeToZLib(); break;
    }
    writer->SetHeaderTypeToUInt64();  // arrays may exceed 4 GiB

    const bool ok = writer->Write() == 1 && writer->GetErrorCode() == 0 && messages.empty();
    if (!ok) {
        const unsigned long code = writer->GetErrorCode();
        fail("cannot write", path,
             !messages.empty() ? messages
             : code != 0       ? vtkErrorCode::GetStringFromErrorCode(code)
                               : "the VTK writer failed");
    }
    const std::string text = writer->GetOutputString();
    if (text.empty()) fail("cannot write", path, "the VTK writer produced nothing");
    write_text_atomically(path, text);
}

}  // namespace

VtkSeries::VtkSeries(const std::filesystem::path& directory, std::string base_name, VtkCompression compression)
    : directory_(directory), base_(std::move(base_name)), compression_(compression) {
    // The writer computes each array's range with VTK's thread pool: for
    // arrays of this size the pool's start-up and spinning cost more than the
    // work, and it competes with the stepping threads.
    // And VTK makes its registry of object factories at the first New(),
    // unguarded: two series whose writer threads made their first frames at
    // once each made one, and one leaked (LeakSanitizer, 80 bytes, in one
    // sanitizer run of lua_output_clash in about fifteen). Made here, on the
    // thread that declares the series, before any writer thread starts.
    static const bool sequential = [] {
        vtkObjectFactory::GetRegisteredFactories();
        return vtkSMPTools::SetBackend("Sequential");
    }();
    (void)sequential;
    if (base_.empty() || base_.find('/') != std::string::npos)
        throw std::invalid_argument("VtkSeries: base name must be a non-empty file name, got '" +
                                    base_ + "'");
    std::error_code ec;
    fs::create_directories(directory_, ec);
    // Also fails, with "Not a directory", when the path is an existing file.
    if (ec) fail("cannot create output directory", directory_, ec.message());
    write_collection();
}

std::filesystem::path VtkSeries::collection_path() const { return directory_ / (base_ + ".pvd"); }

std::string VtkSeries::frame_file(const char* part, std::size_t index) const {
    char digits[24];
    std::snprintf(digits, sizeof digits, "%06zu", index);
    return base_ + "_" + part + "_" + digits + ".vtp";
}

void VtkSeries::write(std::int64_t step, double time, const DiskFrame& disks,
                      const WallFrame& walls, const ContactFrame& contacts,
                      const ClumpFrame* clumps, const std::string& phase) {
    if (!std::isfinite(time))
        throw std::invalid_argument("VtkSeries::write: time must be finite, got " + exact(time));
    validate(disks);
    validate(walls);
    validate(contacts);

    const std::size_t index = times_.size();
    std::vector<vtkSmartPointer<vtkPolyData>> parts = {particles_data(disks), walls_data(walls),
                                                       contacts_data(contacts)};
    if (clumps) parts.push_back(clumps_data(*clumps));
    for (std::size_t p = 0; p < parts.size(); ++p) {
        stamp(parts[p], step, time, phase);
        write_polydata(parts[p], directory_ / frame_file(kParts[p], index), compression_);
    }

    times_.push_back(time);
    has_clumps_.push_back(clumps != nullptr);
    try {
        write_collection();
    } catch (...) {
        times_.pop_back();  // the frame is not listed, so it does not count
        has_clumps_.pop_back();
        throw;
    }
}

void VtkSeries::write_collection() const {
    std::string text =
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"Collection\" version=\"0.1\">\n"
        "  <Collection>\n";
    for (std::size_t i = 0; i < times_.size(); ++i) {
        for (std::size_t p = 0; p < (has_clumps_[i] ? 4u : 3u); ++p) {
            text += "    <DataSet timestep=\"" + exact(times_[i]) + "\" group=\"\" part=\"" +
                    std::to_string(p) + "\" name=\"" + kParts[p] + "\" file=\"" + xml_escape(frame_file(kParts[p], i)) +
                    "\"/>\n";
        }
    }
    text +=
        "  </Collection>\n"
        "</VTKFile>\n";
    write_text_atomically(collection_path(), text);
}

}  // namespace grainlab::io
