#include "io/checkpoint_file.hpp"

#include <cstdio>
#include <filesystem>

#include "io/atomic_file.hpp"
#include "io/hdf5_util.hpp"

namespace grainlab::io {

namespace {

using hdf5::check;
using hdf5::Id;
using hdf5::QuietErrors;

constexpr const char* kFormat = "grainlab-checkpoint";

Id string_type(const std::string& path) {
    Id type(check(H5Tcopy(H5T_C_S1), path, "make a string type"), H5Tclose);
    check(H5Tset_size(type.get(), H5T_VARIABLE), path, "make a string type");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), path, "make a string type");
    return type;
}

void put_text(hid_t object, const std::string& name, const std::string& text, const std::string& path) {
    const std::string action = "write '" + name + "'";
    Id space(check(H5Screate(H5S_SCALAR), path, action), H5Sclose);
    Id type = string_type(path);
    Id attr(check(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), path, action),
            H5Aclose);
    const char* c = text.c_str();
    check(H5Awrite(attr.get(), type.get(), &c), path, action);
}

void put_number(hid_t object, const std::string& name, double value, const std::string& path) {
    const std::string action = "write '" + name + "'";
    Id space(check(H5Screate(H5S_SCALAR), path, action), H5Sclose);
    Id attr(check(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), path,
                  action),
            H5Aclose);
    check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), path, action);
}

Id make_group(hid_t file, const char* name, const std::string& path) {
    return Id(check(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                    std::string("create group ") + name),
              H5Gclose);
}

struct ReadContext {
    Archive* archive;
    const std::string* path;
    int section;   // 0: text, 1: user
};

herr_t read_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
    auto& ctx = *static_cast<ReadContext*>(data);
    const std::string& path = *ctx.path;
    const std::string action = std::string("read '") + name + "'";
    Id attr(check(H5Aopen(object, name, H5P_DEFAULT), path, action), H5Aclose);
    Id type(check(H5Aget_type(attr.get()), path, action), H5Tclose);
    if (H5Tget_class(type.get()) == H5T_STRING) {
        Id mem = string_type(path);
        char* text = nullptr;
        check(H5Aread(attr.get(), mem.get(), &text), path, action);
        (ctx.section == 0 ? ctx.archive->texts : ctx.archive->user_texts)[name] = text ? text : "";
        Id space(check(H5Aget_space(attr.get()), path, action), H5Sclose);
        H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, &text);
    } else {
        double v = 0;
        check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), path, action);
        ctx.archive->user_numbers[name] = v;
    }
    return 0;
}

struct BlobContext {
    Archive* archive;
    const std::string* path;
};

herr_t read_blob(hid_t group, const char* name, const H5L_info_t*, void* data) {
    auto& ctx = *static_cast<BlobContext*>(data);
    const std::string& path = *ctx.path;
    const std::string action = std::string("read state '") + name + "'";
    Id set(check(H5Dopen2(group, name, H5P_DEFAULT), path, action), H5Dclose);
    Id space(check(H5Dget_space(set.get()), path, action), H5Sclose);
    const hssize_t n = check(H5Sget_simple_extent_npoints(space.get()), path, action);
    auto& blob = ctx.archive->blobs[name];
    blob.resize(static_cast<std::size_t>(n));
    if (n > 0) check(H5Dread(set.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, blob.data()), path, action);
    return 0;
}

// The whole file, built in memory: HDF5 never writes to the disk itself, so a
// full disk fails in write_file() below, where every handle is already closed
// (a file HDF5 could not flush stayed open in the library, and its shutdown
// at exit crashed on it).
std::vector<char> checkpoint_image(const std::string& path, const Archive& archive) {
    Id access(check(H5Pcreate(H5P_FILE_ACCESS), path, "create the checkpoint"), H5Pclose);
    check(H5Pset_fapl_core(access.get(), std::size_t{1} << 20, false), path, "create the checkpoint");
    Id file(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()), path, "create the checkpoint"),
            H5Fclose);
    put_text(file.get(), "format", kFormat, path);
    {
        Id state = make_group(file.get(), "state", path);
        for (const auto& [name, blob] : archive.blobs) {
            const hsize_t n = blob.size();
            Id space(check(H5Screate_simple(1, &n, nullptr), path, "write state '" + name + "'"), H5Sclose);
            Id set(check(H5Dcreate2(state.get(), name.c_str(), H5T_NATIVE_UCHAR, space.get(), H5P_DEFAULT,
                                    H5P_DEFAULT, H5P_DEFAULT),
                         path, "write state '" + name + "'"),
                   H5Dclose);
            if (n > 0)
                check(H5Dwrite(set.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, blob.data()), path,
                      "write state '" + name + "'");
        }
        Id text = make_group(file.get(), "text", path);
        for (const auto& [name, value] : archive.texts) put_text(text.get(), name, value, path);
        Id user = make_group(file.get(), "user", path);
        for (const auto& [name, value] : archive.user_numbers) put_number(user.get(), name, value, path);
        for (const auto& [name, value] : archive.user_texts) put_text(user.get(), name, value, path);
    }
    check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), path, "flush the checkpoint");
    const ssize_t size = check(H5Fget_file_image(file.get(), nullptr, 0), path, "take the checkpoint's image");
    std::vector<char> image(static_cast<std::size_t>(size));
    check(H5Fget_file_image(file.get(), image.data(), image.size()), path, "take the checkpoint's image");
    if (file.reset() < 0) throw hdf5::hdf5_error(path, "close the checkpoint");
    return image;
}

}  // namespace

void write_checkpoint(const std::string& path, const Archive& archive) {
    QuietErrors quiet;
    const std::vector<char> image = checkpoint_image(path, archive);
    write_atomically(path, image.data(), image.size(), "checkpoint");
}

Archive read_checkpoint(const std::string& path) {
    QuietErrors quiet;
    if (!std::filesystem::exists(path)) throw std::runtime_error("checkpoint '" + path + "': no such file");
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size == 0) throw std::runtime_error("checkpoint '" + path + "': truncated (the file is empty)");
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw std::runtime_error("checkpoint '" + path + "': not an HDF5 file (truncated or foreign)");
    // A file cut short (a copy interrupted, the .tmp of a full disk) still has
    // HDF5's signature; opening it is what fails, with HDF5's own words.
    const hid_t opened = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (opened < 0)
        throw std::runtime_error("checkpoint '" + path + "': truncated or damaged (" + std::to_string(size) +
                                 " bytes; HDF5: " + hdf5::error_stack() + ")");
    Id file(opened, H5Fclose);
    Archive a;
    if (H5Aexists(file.get(), "format") <= 0)
        throw std::runtime_error("checkpoint '" + path + "': not a grainlab checkpoint (no format attribute)");
    {
        ReadContext ctx{&a, &path, 0};
        hsize_t at = 0;
        check(H5Aiterate2(file.get(), H5_INDEX_NAME, H5_ITER_NATIVE, &at, read_attribute, &ctx), path,
              "read the format");
        if (a.texts["format"] != kFormat)
            throw std::runtime_error("checkpoint '" + path + "': not a grainlab checkpoint (format '" +
                                     a.texts["format"] + "')");
        a.texts.erase("format");
    }
    for (const char* group_name : {"state", "text", "user"})
        if (H5Lexists(file.get(), group_name, H5P_DEFAULT) <= 0)
            throw std::runtime_error("checkpoint '" + path + "': group /" + group_name + " is missing (truncated?)");
    Id state(check(H5Gopen2(file.get(), "state", H5P_DEFAULT), path, "open /state"), H5Gclose);
    BlobContext blobs{&a, &path};
    hsize_t at = 0;
    check(H5Literate(state.get(), H5_INDEX_NAME, H5_ITER_NATIVE, &at, read_blob, &blobs), path, "read /state");
    for (int section = 0; section < 2; ++section) {
        Id group(check(H5Gopen2(file.get(), section == 0 ? "text" : "user", H5P_DEFAULT), path, "open a group"),
                 H5Gclose);
        ReadContext ctx{&a, &path, section};
        hsize_t pos = 0;
        check(H5Aiterate2(group.get(), H5_INDEX_NAME, H5_ITER_NATIVE, &pos, read_attribute, &ctx), path,
              "read attributes");
    }
    return a;
}

}  // namespace grainlab::io
