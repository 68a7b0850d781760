// Writes with grainlab_io and reads back with VTK's and HDF5's own readers:
// what matters is that other tools see the data, not that we can parse it.
#include "io/hdf5_history.hpp"
#include "io/sha256.hpp"
#include "io/vtk_series.hpp"
#include "io/vtk_writer_thread.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <hdf5.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUtilities.h>

namespace fs = std::filesystem;
using namespace grainlab::io;

namespace {

// A fresh directory per test, removed afterwards.
class IoTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() / ("grainlab_io_" + std::to_string(::getpid()) + "_" +
                                           test->test_suite_name() + "_" + test->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override {
        std::error_code ignored;
        fs::remove_all(dir, ignored);
    }
    fs::path dir;
};

// ---- scene fixtures ------------------------------------------------------

double radius_of(std::size_t i) { return 0.1 * static_cast<double>(i + 1); }

DiskFrame make_disks(std::size_t n) {
    DiskFrame d;
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = static_cast<double>(i);
        d.x.push_back(k);
        d.y.push_back(2.0 * k);
        d.radius.push_back(radius_of(i));
        d.vx.push_back(1.0 + k);
        d.vy.push_back(-1.0 - k);
        d.omega.push_back(0.5 * k);
        d.angle.push_back(0.25 * k);
        d.ux.push_back(0.01 * k);
        d.uy.push_back(0.02 * k);
        d.id.push_back(static_cast<std::int64_t>(100 + i));
        d.clump.push_back(i % 2 == 0 ? -1 : 7);
    }
    return d;
}

WallFrame make_walls(std::size_t n) {
    WallFrame w;
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = static_cast<double>(i);
        w.x0.push_back(0.0);
        w.y0.push_back(k);
        w.x1.push_back(10.0);
        w.y1.push_back(k);
        w.fx.push_back(3.0 * k);
        w.fy.push_back(4.0 * k);
        w.moment.push_back(k);
        w.id.push_back(static_cast<std::int64_t>(i));
    }
    return w;
}

ContactFrame make_contacts(std::size_t n) {
    ContactFrame c;
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = static_cast<double>(i);
        c.x0.push_back(k);
        c.y0.push_back(0.0);
        c.x1.push_back(k + 1.0);
        c.y1.push_back(0.0);
        c.fn.push_back(10.0 + k);
        c.fs.push_back(1.0 + k);
        c.nx.push_back(1.0);
        c.ny.push_back(0.0);
        c.a.push_back(static_cast<std::int64_t>(i));
        c.b.push_back(static_cast<std::int64_t>(i + 1));
    }
    return c;
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& path) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(path.c_str());
    reader->Update();
    EXPECT_EQ(reader->GetErrorCode(), 0ul) << path;
    return reader->GetOutput();
}

vtkSmartPointer<vtkXMLDataElement> read_xml(const fs::path& path) {
    return vtkSmartPointer<vtkXMLDataElement>::Take(
        vtkXMLUtilities::ReadElementFromFile(path.c_str()));
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

// ---- VtkSeries -------------------------------------------------------------

TEST_F(IoTest, VtkFramesReadBackWithVtk) {
    VtkSeries series(dir / "out", "run");
    const std::size_t disk_counts[] = {2, 3, 4};
    const std::size_t contact_counts[] = {0, 1, 2};  // frame 0 has no contacts
    for (std::size_t f = 0; f < 3; ++f)
        series.write(static_cast<std::int64_t>(10 * f), 0.5 * static_cast<double>(f),
                     make_disks(disk_counts[f]), make_walls(2), make_contacts(contact_counts[f]));
    EXPECT_EQ(series.frames(), 3u);

    for (std::size_t f = 0; f < 3; ++f) {
        const std::string index = "_00000" + std::to_string(f) + ".vtp";
        SCOPED_TRACE("frame " + std::to_string(f));

        auto particles = read_vtp(dir / "out" / ("run_particles" + index));
        const auto n = static_cast<vtkIdType>(disk_counts[f]);
        ASSERT_EQ(particles->GetNumberOfPoints(), n);
        EXPECT_EQ(particles->GetNumberOfVerts(), n);
        vtkDataArray* radius = particles->GetPointData()->GetArray("radius");
        ASSERT_NE(radius, nullptr);
        for (vtkIdType i = 0; i < n; ++i)
            EXPECT_DOUBLE_EQ(radius->GetTuple1(i), radius_of(static_cast<std::size_t>(i)));
        vtkDataArray* velocity = particles->GetPointData()->GetArray("velocity");
        ASSERT_NE(velocity, nullptr);
        EXPECT_EQ(velocity->GetNumberOfComponents(), 3);
        EXPECT_DOUBLE_EQ(velocity->GetComponent(1, 0), 2.0);
        EXPECT_DOUBLE_EQ(velocity->GetComponent(1, 1), -2.0);
        EXPECT_DOUBLE_EQ(velocity->GetComponent(1, 2), 0.0);
        for (const char* name : {"angular_velocity", "angle", "displacement", "id", "clump_id"})
            EXPECT_NE(particles->GetPointData()->GetArray(name), nullptr) << name;
        vtkDataArray* angle = particles->GetPointData()->GetArray("angle");
        vtkDataArray* orientation = particles->GetPointData()->GetArray("orientation");
        ASSERT_NE(orientation, nullptr);
        ASSERT_EQ(orientation->GetNumberOfComponents(), 3);
        for (vtkIdType i = 0; i < n; ++i) {
            EXPECT_DOUBLE_EQ(orientation->GetComponent(i, 0), std::cos(angle->GetTuple1(i)));
            EXPECT_DOUBLE_EQ(orientation->GetComponent(i, 1), std::sin(angle->GetTuple1(i)));
            EXPECT_EQ(orientation->GetComponent(i, 2), 0.0);
        }
        EXPECT_EQ(particles->GetPointData()->GetArray("id")->GetTuple1(1), 101.0);
        EXPECT_EQ(particles->GetPointData()->GetArray("clump_id")->GetTuple1(0), -1.0);
        vtkDataArray* time = particles->GetFieldData()->GetArray("TimeValue");
        ASSERT_NE(time, nullptr);
        EXPECT_DOUBLE_EQ(time->GetTuple1(0), 0.5 * static_cast<double>(f));

        auto walls = read_vtp(dir / "out" / ("run_walls" + index));
        EXPECT_EQ(walls->GetNumberOfPoints(), 4);
        ASSERT_EQ(walls->GetNumberOfLines(), 2);
        vtkDataArray* force = walls->GetCellData()->GetArray("force");
        ASSERT_NE(force, nullptr);
        EXPECT_EQ(force->GetNumberOfComponents(), 3);
        EXPECT_DOUBLE_EQ(force->GetComponent(1, 0), 3.0);
        EXPECT_DOUBLE_EQ(force->GetComponent(1, 1), 4.0);
        EXPECT_NE(walls->GetCellData()->GetArray("moment"), nullptr);
        EXPECT_NE(walls->GetCellData()->GetArray("id"), nullptr);
        double end[3];
        walls->GetPoint(3, end);  // second wall's end point
        EXPECT_DOUBLE_EQ(end[0], 10.0);
        EXPECT_DOUBLE_EQ(end[1], 1.0);

        auto contacts = read_vtp(dir / "out" / ("run_contacts" + index));
        const auto k = static_cast<vtkIdType>(contact_counts[f]);
        EXPECT_EQ(contacts->GetNumberOfLines(), k);
        EXPECT_EQ(contacts->GetNumberOfPoints(), 2 * k);
        vtkDataArray* normal_force = contacts->GetCellData()->GetArray("normal_force");
        ASSERT_NE(normal_force, nullptr);  // present even when empty
        EXPECT_EQ(normal_force->GetNumberOfTuples(), k);
        for (vtkIdType i = 0; i < k; ++i)
            EXPECT_DOUBLE_EQ(normal_force->GetTuple1(i), 10.0 + static_cast<double>(i));
        EXPECT_NE(contacts->GetCellData()->GetArray("shear_force"), nullptr);
        // The same forces on both ends of each line, as point data (for a Tube's radius).
        for (const char* name : {"normal_force", "shear_force"}) {
            vtkDataArray* on_points = contacts->GetPointData()->GetArray(name);
            vtkDataArray* on_cells = contacts->GetCellData()->GetArray(name);
            ASSERT_NE(on_points, nullptr) << name;
            ASSERT_EQ(on_points->GetNumberOfTuples(), 2 * k) << name;
            for (vtkIdType i = 0; i < 2 * k; ++i)
                EXPECT_EQ(on_points->GetTuple1(i), on_cells->GetTuple1(i / 2)) << name << " point " << i;
        }
        vtkDataArray* normal = contacts->GetCellData()->GetArray("normal");
        ASSERT_NE(normal, nullptr);
        EXPECT_EQ(normal->GetNumberOfComponents(), 3);
    }

    for (const auto& entry : fs::directory_iterator(dir / "out"))
        EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

TEST_F(IoTest, CollectionListsEveryFrameWithItsTime) {
    VtkSeries series(dir, "run");
    const double times[] = {0.0, 0.125, 1e-3};
    for (std::size_t f = 0; f < 3; ++f)
        series.write(static_cast<std::int64_t>(f), times[f], make_disks(3), make_walls(1),
                     make_contacts(1));

    auto root = read_xml(series.collection_path());
    ASSERT_NE(root, nullptr);
    EXPECT_STREQ(root->GetName(), "VTKFile");
    EXPECT_STREQ(root->GetAttribute("type"), "Collection");
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    ASSERT_NE(collection, nullptr);
    ASSERT_EQ(collection->GetNumberOfNestedElements(), 9);
    const char* parts[] = {"particles", "walls", "contacts"};
    for (int i = 0; i < 9; ++i) {
        vtkXMLDataElement* dataset = collection->GetNestedElement(i);
        const int f = i / 3, p = i % 3;
        EXPECT_STREQ(dataset->GetName(), "DataSet");
        EXPECT_EQ(std::stod(dataset->GetAttribute("timestep")), times[f]);
        EXPECT_EQ(std::stoi(dataset->GetAttribute("part")), p);
        EXPECT_STREQ(dataset->GetAttribute("name"), parts[p]);  // ParaView's block name
        const std::string file = dataset->GetAttribute("file");
        EXPECT_EQ(file, std::string("run_") + parts[p] + "_00000" + std::to_string(f) + ".vtp");
        EXPECT_TRUE(fs::exists(dir / file)) << file;
    }
}

TEST_F(IoTest, NewSeriesStartsWithAnEmptyCollection) {
    VtkSeries series(dir, "run");
    EXPECT_EQ(series.frames(), 0u);
    auto root = read_xml(series.collection_path());
    ASSERT_NE(root, nullptr);
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    ASSERT_NE(collection, nullptr);
    EXPECT_EQ(collection->GetNumberOfNestedElements(), 0);
}

TEST_F(IoTest, DirectoryUnderARegularFileThrowsNamingIt) {
    const fs::path file = dir / "plain_file";
    std::ofstream(file) << "not a directory";
    const fs::path target = file / "out";
    try {
        VtkSeries series(target, "run");
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), target.string())) << e.what();
    }
}

TEST_F(IoTest, FailedWriteNamesTheFileAndDoesNotCountTheFrame) {
    VtkSeries series(dir / "out", "run");
    // The directory turns into a file behind the writer's back.
    fs::remove_all(dir / "out");
    std::ofstream(dir / "out") << "in the way";
    try {
        series.write(0, 0.0, make_disks(2), make_walls(1), make_contacts(1));
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), (dir / "out" / "run_particles_000000.vtp").string()))
            << e.what();
    }
    EXPECT_EQ(series.frames(), 0u);
}

// The background writer: frames land in order, and a failed frame is reported
// by the next hand-over (or by finish) with the file's name.
TEST_F(IoTest, WriterThreadWritesFramesAndReportsAFailureLater) {
    {
        VtkWriterThread writer(dir / "ok", "run", VtkCompression::lz4);
        for (int k = 0; k < 3; ++k) writer.write(k, 0.1 * k, make_disks(5), make_walls(1), make_contacts(2), {});
        writer.finish();
    }
    for (const char* f : {"run_particles_000002.vtp", "run_contacts_000002.vtp", "run.pvd"})
        EXPECT_TRUE(fs::exists(dir / "ok" / f)) << f;

    VtkWriterThread writer(dir / "out", "run", VtkCompression::none);
    fs::remove_all(dir / "out");
    std::ofstream(dir / "out") << "in the way";
    writer.write(0, 0.0, make_disks(2), make_walls(1), make_contacts(1), {});   // accepted, fails in the thread
    try {
        writer.finish();
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), (dir / "out" / "run_particles_000000.vtp").string())) << e.what();
    }
    writer.finish();   // reported once
}

TEST_F(IoTest, FullDiskIsReportedAndLeavesNoFile) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
    VtkSeries series(dir, "run");
    // The writer's temporary file leads to a device that is always full.
    const fs::path final_file = dir / "run_walls_000000.vtp";
    fs::create_symlink("/dev/full", dir / "run_walls_000000.vtp.tmp");
    try {
        series.write(0, 0.0, make_disks(200), make_walls(300), make_contacts(1));
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), final_file.string())) << e.what();
    }
    EXPECT_FALSE(fs::exists(final_file));
    EXPECT_EQ(series.frames(), 0u);

    // The failed frame's index is reused by the next write.
    series.write(0, 0.0, make_disks(2), make_walls(1), make_contacts(1));
    EXPECT_EQ(series.frames(), 1u);
    EXPECT_EQ(read_vtp(final_file)->GetNumberOfLines(), 1);
}

TEST_F(IoTest, MismatchedFrameArraysAreRejected) {
    VtkSeries series(dir, "run");
    DiskFrame disks = make_disks(3);
    disks.radius.pop_back();
    EXPECT_THROW(series.write(0, 0.0, disks, make_walls(1), make_contacts(0)),
                 std::invalid_argument);
    EXPECT_THROW(VtkSeries(dir, "a/b"), std::invalid_argument);
}

// ---- Hdf5History -----------------------------------------------------------

namespace {

// Minimal owner for the ids the tests open.
struct H5Id {
    hid_t id;
    herr_t (*closer)(hid_t);
    ~H5Id() {
        if (id >= 0) closer(id);
    }
};

std::vector<double> read_column(hid_t file, const std::string& name, hsize_t* max_length) {
    H5Id dataset{H5Dopen2(file, ("history/" + name).c_str(), H5P_DEFAULT), H5Dclose};
    if (dataset.id < 0) return {};
    H5Id space{H5Dget_space(dataset.id), H5Sclose};
    if (H5Sget_simple_extent_ndims(space.id) != 1) return {};
    hsize_t length = 0;
    H5Sget_simple_extent_dims(space.id, &length, max_length);
    std::vector<double> values(length);
    if (length > 0 &&
        H5Dread(dataset.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
        return {};
    return values;
}

double read_number(hid_t file, const char* name) {
    H5Id attribute{H5Aopen(file, name, H5P_DEFAULT), H5Aclose};
    double value = -1.0;
    if (attribute.id < 0 || H5Aread(attribute.id, H5T_NATIVE_DOUBLE, &value) < 0)
        ADD_FAILURE() << "cannot read number attribute " << name;
    return value;
}

std::string read_text(hid_t file, const char* name) {
    H5Id attribute{H5Aopen(file, name, H5P_DEFAULT), H5Aclose};
    if (attribute.id < 0) return "<missing>";
    H5Id type{H5Aget_type(attribute.id), H5Tclose};
    if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) <= 0)
        return "<not a variable-length string>";
    char* text = nullptr;
    if (H5Aread(attribute.id, type.id, &text) < 0) return "<unreadable>";
    std::string result = text;
    H5free_memory(text);
    return result;
}

double value_at(std::size_t column, std::size_t row) {
    return static_cast<double>(row) * 0.5 + static_cast<double>(column) * 1000.0;
}

void append_rows(Hdf5History& history, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i)
        history.append({value_at(0, i), value_at(1, i), value_at(2, i)});
}

void expect_rows(hid_t file, std::size_t count) {
    const char* names[] = {"time", "energy", "load"};
    for (std::size_t c = 0; c < 3; ++c) {
        hsize_t max_length = 0;
        const std::vector<double> values = read_column(file, names[c], &max_length);
        ASSERT_EQ(values.size(), count) << names[c];
        EXPECT_EQ(max_length, H5S_UNLIMITED) << names[c];
        for (std::size_t i = 0; i < count; ++i)
            ASSERT_EQ(values[i], value_at(c, i)) << names[c] << " row " << i;
    }
}

}  // namespace

TEST_F(IoTest, HistoryRowsReadBackWithTheHdf5Api) {
    const std::string path = (dir / "history.h5").string();
    {
        Hdf5History history(path, {"time", "energy", "load"});
        append_rows(history, 200);
        history.flush();
        EXPECT_EQ(history.rows(), 200u);
        history.close();
        history.close();  // idempotent
        EXPECT_EQ(history.rows(), 200u);
        EXPECT_THROW(history.append({1, 2, 3}), std::logic_error);
    }
    H5Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(file.id, 0);
    expect_rows(file.id, 200);
}

TEST_F(IoTest, DestructorWritesUnflushedRows) {
    const std::string path = (dir / "history.h5").string();
    {
        Hdf5History history(path, {"time", "energy", "load"});
        append_rows(history, 70);  // one full block and 6 rows still buffered
    }
    H5Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(file.id, 0);
    expect_rows(file.id, 70);
}

TEST_F(IoTest, HistoryRejectsBadRowsAndColumns) {
    const std::string path = (dir / "history.h5").string();
    Hdf5History history(path, {"time", "energy", "load"});
    try {
        history.append({1.0, 2.0});
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_TRUE(contains(e.what(), "2 values")) << e.what();
        EXPECT_TRUE(contains(e.what(), "3 columns")) << e.what();
    }
    EXPECT_EQ(history.rows(), 0u);
    EXPECT_THROW(Hdf5History((dir / "b.h5").string(), {"a", "a"}), std::invalid_argument);
    EXPECT_THROW(Hdf5History((dir / "c.h5").string(), {"a/b"}), std::invalid_argument);
    EXPECT_THROW(Hdf5History((dir / "d.h5").string(), {}), std::invalid_argument);
}

TEST_F(IoTest, HistoryErrorsNameThePathAndPrintNothing) {
    const std::string path = (dir / "missing" / "history.h5").string();
    ::testing::internal::CaptureStderr();
    try {
        Hdf5History history(path, {"time"});
        ADD_FAILURE() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), path)) << e.what();
    }
    try {
        write_attributes(path, {{"x", 1.0}});
        ADD_FAILURE() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_TRUE(contains(e.what(), path)) << e.what();
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(IoTest, AttributesRoundTripAndCanBeReplacedLater) {
    const std::string path = (dir / "history.h5").string();
    {
        Hdf5History history(path, {"time", "energy", "load"});
        history.set_attribute("dt", 1e-6);
        history.set_attribute("scene", "biaxial");
        history.set_attribute("scene", "biaxial test, 1000 disks");  // last one wins
        append_rows(history, 5);
        history.close();
    }
    {
        H5Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
        ASSERT_GE(file.id, 0);
        EXPECT_EQ(read_number(file.id, "dt"), 1e-6);
        EXPECT_EQ(read_text(file.id, "scene"), "biaxial test, 1000 disks");
        expect_rows(file.id, 5);
    }

    // After the run: add a number, turn a number into text.
    write_attributes(path, {{"porosity", 0.18}, {"dt", std::string("adaptive")}});
    H5Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(file.id, 0);
    EXPECT_EQ(read_number(file.id, "porosity"), 0.18);
    EXPECT_EQ(read_text(file.id, "dt"), "adaptive");
    EXPECT_EQ(read_text(file.id, "scene"), "biaxial test, 1000 disks");
    expect_rows(file.id, 5);
}

// A results file of its own is created and gets the provenance; a file that
// has an attribute keeps it (a history keeps the record of the run that made it).
TEST_F(IoTest, WriteAttributesCreatesAFileAndAddsOnlyAbsentProvenance) {
    const std::string results = (dir / "results.h5").string();
    const AttributeList provenance = {{"grainlab_commit", std::string("abc")}, {"wall_seconds", 2.5}};
    write_attributes(results, {{"q_max", 2.5e6}}, provenance);
    {
        H5Id file{H5Fopen(results.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
        ASSERT_GE(file.id, 0);
        EXPECT_EQ(read_number(file.id, "q_max"), 2.5e6);
        EXPECT_EQ(read_text(file.id, "grainlab_commit"), "abc");
        EXPECT_EQ(read_number(file.id, "wall_seconds"), 2.5);
    }
    write_attributes(results, {{"q_res", 1.5e6}}, {{"grainlab_commit", std::string("later")}});
    H5Id file{H5Fopen(results.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(file.id, 0);
    EXPECT_EQ(read_text(file.id, "grainlab_commit"), "abc");
    EXPECT_EQ(read_number(file.id, "q_res"), 1.5e6);
    EXPECT_EQ(read_number(file.id, "q_max"), 2.5e6);
}

namespace {

// Runs `write` in a child process, which must end by raising SIGKILL while
// its files are open (before their destructors close them).
void in_killed_child(const std::function<void()>& write) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        // No gtest macros here: the child only writes, then dies.
        try {
            write();
        } catch (...) {
        }
        ::_exit(2);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
}

}  // namespace

TEST_F(IoTest, KilledWriterLeavesFlushedRowsReadable) {
    const std::string path = (dir / "history.h5").string();
    in_killed_child([&] {
        Hdf5History history(path, {"time", "energy", "load"});
        append_rows(history, 100);
        history.flush();
        append_rows(history, 10);  // buffered only: lost with the process
        std::raise(SIGKILL);
    });

    // The file still carries the writer's mark, so it opens as a SWMR reader.
    H5Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(file.id, 0);
    expect_rows(file.id, 100);
}

namespace {

// Reads a text attribute of the dataset /history/<column>.
std::string column_text(hid_t file, const std::string& column, const char* name) {
    H5Id dataset{H5Dopen2(file, ("history/" + column).c_str(), H5P_DEFAULT), H5Dclose};
    if (dataset.id < 0) return "<no column>";
    return read_text(dataset.id, name);
}

}  // namespace

// Units and descriptions on the columns and the provenance on the root are
// written before SWMR starts, so even a killed run keeps them; an integer
// column is stored as int64.
TEST_F(IoTest, ColumnMetadataAndRootAttributesSurviveAKill) {
    const std::string path = (dir / "history.h5").string();
    in_killed_child([&] {
        Hdf5History history(path,
                            {{"step", "1", "steps taken", true},
                             {"time", "s", "simulated time", false},
                             {"load", "", "", false}},
                            {{"script", std::string("/tmp/run.lua")}, {"param.seed", 7.0}});
        for (int i = 0; i < 70; ++i) history.append({double(10 * i), 0.5 * i, 1.0});
        history.flush();
        std::raise(SIGKILL);
    });

    H5Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(file.id, 0);
    EXPECT_EQ(read_text(file.id, "script"), "/tmp/run.lua");
    EXPECT_EQ(read_number(file.id, "param.seed"), 7.0);
    EXPECT_EQ(column_text(file.id, "step", "units"), "1");
    EXPECT_EQ(column_text(file.id, "time", "units"), "s");
    EXPECT_EQ(column_text(file.id, "time", "description"), "simulated time");
    EXPECT_EQ(column_text(file.id, "load", "units"), "<missing>");   // none given, none written

    H5Id step{H5Dopen2(file.id, "history/step", H5P_DEFAULT), H5Dclose};
    H5Id type{H5Dget_type(step.id), H5Tclose};
    EXPECT_EQ(H5Tget_class(type.id), H5T_INTEGER);
    EXPECT_EQ(H5Tget_size(type.id), 8u);
    std::vector<long long> steps(70);
    ASSERT_GE(H5Dread(step.id, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, steps.data()), 0);
    for (int i = 0; i < 70; ++i) ASSERT_EQ(steps[std::size_t(i)], 10 * i);
}

TEST_F(IoTest, IntegerColumnRefusesAFraction) {
    Hdf5History history((dir / "history.h5").string(), {{"step", "1", "", true}}, {});
    history.append({3.0});
    EXPECT_THROW(history.append({3.5}), std::invalid_argument);
}

// FIPS 180-4's examples, and a file against the bytes read back.
TEST(Sha256, KnownDigests) {
    using grainlab::io::sha256_hex;
    EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_F(IoTest, Sha256OfAFileIsThatOfItsBytes) {
    const std::string path = (dir / "bytes.bin").string();
    std::string bytes;
    for (int i = 0; i < 200000; ++i) bytes += char(i * 7919 % 256);   // spans several read blocks
    std::ofstream(path, std::ios::binary) << bytes;
    EXPECT_EQ(grainlab::io::sha256_file_hex(path), grainlab::io::sha256_hex(bytes));
    EXPECT_THROW(grainlab::io::sha256_file_hex((dir / "missing").string()), std::runtime_error);
}

TEST_F(IoTest, PhaseLabelsEveryPartOfAFrame) {
    VtkSeries series(dir, "run");
    series.write(0, 0.0, make_disks(2), make_walls(1), make_contacts(1), nullptr, "consolidation");
    series.write(1, 0.5, make_disks(2), make_walls(1), make_contacts(1));   // no label
    for (const char* part : {"particles", "walls", "contacts"}) {
        auto labelled = read_vtp(dir / (std::string("run_") + part + "_000000.vtp"));
        auto* phase = vtkStringArray::SafeDownCast(labelled->GetFieldData()->GetAbstractArray("phase"));
        ASSERT_NE(phase, nullptr) << part;
        ASSERT_EQ(phase->GetNumberOfValues(), 1) << part;
        EXPECT_EQ(phase->GetValue(0), "consolidation") << part;
        auto plain = read_vtp(dir / (std::string("run_") + part + "_000001.vtp"));
        EXPECT_EQ(plain->GetFieldData()->GetAbstractArray("phase"), nullptr) << part;
    }
}
