#pragma once
// What every checkpoint of a run starts with (format, version, code version, the scene and
// the part of it that fixes the physics, the thread count), its check on resume, and the
// atomic write (temporary name, then rename) shared by both engines' runs.
#include <functional>
#include <string>

#include "rheometer/checkpoint_archive.hpp"
#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

/// Writes the header and then `body(out)` to path + ".tmp", closes it and renames it onto
/// `path`; the temporary is removed when anything fails (and the error rethrown).
void write_checkpoint_file(const std::string& path, const Scene& scene,
                           const std::function<void(CheckpointWriter&)>& body);

/// Refuses (InputError naming `path`) a checkpoint of another format, format version, code
/// version or scene physics (the scene without [output], threads and progress_seconds);
/// returns the thread count it was written with.
int check_checkpoint_header(CheckpointReader& in, const Scene& scene, const std::string& path);

}  // namespace granrheo::rheometer
