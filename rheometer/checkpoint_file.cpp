#include "rheometer/checkpoint_file.hpp"

#include "core/atomic_file.hpp"

#include <omp.h>

#include <cstdint>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"
#include "granrheo_version.hpp"  // GRANRHEO_VERSION, generated at build time (cmake/version.cmake)

namespace granrheo::rheometer {

namespace {

constexpr const char* kCheckpointFormat = "granrheo-checkpoint";
// Version 2: the one shear loop's layout (cell, engine with its drives, run).
constexpr std::uint32_t kCheckpointVersion = 3;

// The scene as far as the physics goes: the scene text without comments, [output], threads
// and progress_seconds (a resumed run may write elsewhere, checkpoint at another interval or
// report less often; another thread count changes only the round-off, with a warning).
std::string physics_of_scene(const Scene& scene) {
  std::istringstream in(scene_to_toml(scene));
  std::ostringstream out;
  std::string line;
  bool output_table = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '[') output_table = line == "[output]";
    if (output_table || line.rfind("threads", 0) == 0 || line.rfind("progress_seconds", 0) == 0) continue;
    if (!line.empty() && line.front() == '#') continue;  // comments: where it was read from, presets
    out << line << "\n";
  }
  return out.str();
}

void write_header(CheckpointWriter& out, const Scene& scene) {
  out("format", std::string(kCheckpointFormat));
  out("format_version", kCheckpointVersion);
  out("code_version", std::string(GRANRHEO_VERSION));
  out("scene", scene_to_toml(scene));
  out("scene_physics", physics_of_scene(scene));
  out("threads", static_cast<std::int32_t>(omp_get_max_threads()));
}

}  // namespace

int check_checkpoint_header(CheckpointReader& in, const Scene& scene, const std::string& path) {
  const std::string prefix = "cannot resume from '" + path + "': ";
  std::string format, code, physics;
  if (!in.contains("format")) throw InputError(prefix + "not a granrheo checkpoint (no format)");
  in("format", format);
  if (format != kCheckpointFormat)
    throw InputError(prefix + "not a granrheo checkpoint (format '" + format + "')");
  std::uint32_t version = 0;
  in("format_version", version);
  if (version != kCheckpointVersion)
    throw InputError(prefix + "checkpoint format version " + std::to_string(version) +
                     ", this build reads version " + std::to_string(kCheckpointVersion));
  in("code_version", code);
  if (code != GRANRHEO_VERSION)
    throw InputError(prefix + "written by granrheo " + code + ", this is " + GRANRHEO_VERSION +
                     ": allowed a checkpoint of the same version (rerun the scene)");
  in("scene_physics", physics);
  const std::string mine = physics_of_scene(scene);
  if (physics != mine) {
    std::istringstream a(physics), b(mine);
    std::string la, lb;
    while (std::getline(a, la) && std::getline(b, lb) && la == lb) {}
    throw InputError(prefix + "it was written for another scene (it has '" + la + "' where this scene has '" +
                     lb + "'): allowed the checkpoint of this scene");
  }
  std::int32_t threads = 0;
  in("threads", threads);
  return threads;
}

void write_checkpoint_file(const std::string& path, const Scene& scene,
                           const std::function<void(CheckpointWriter&)>& body) {
  core::replace_atomically(
      path,
      [&](const std::string& tmp) {
        CheckpointWriter out(tmp);
        write_header(out, scene);
        body(out);
        out.close();
      },
      "checkpoint");
}

}  // namespace granrheo::rheometer
