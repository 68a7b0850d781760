// The complete state of a scene as named blobs, for checkpoints. Everything
// that the next step reads is in it (contact history, counters that schedule
// rebuilds and re-sorts, the time-step history, servo state), so a scene
// restored from an archive continues bit for bit like the original. The
// blobs are the bytes of plain arrays: exact, and checked on load against
// the element size and count. Storage (HDF5) is io/'s business.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace grainlab {

class Scene;

struct Archive {
    std::map<std::string, std::vector<unsigned char>> blobs;
    std::map<std::string, std::string> texts;
    // A protocol's own state (phase, reference lengths...), stored beside the scene's.
    std::map<std::string, double> user_numbers;
    std::map<std::string, std::string> user_texts;
};

// Layout version: bump whenever a field is added, removed or changes type.
inline constexpr int kArchiveVersion = 4;   // 4: Wall::moved_velocity, moved_omega

Archive save_scene(const Scene& scene);
// Throws InputError naming the field when a blob is missing or malformed.
std::unique_ptr<Scene> load_scene(const Archive& archive);

}  // namespace grainlab
