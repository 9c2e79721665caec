#include "apps/run/run_and_write.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "core/errors.hpp"
#include "rheometer/run_file.hpp"

namespace granrheo::apps {

namespace {

/// Writes the record to `path`; when that fails (disk full, directory gone) to the temporary
/// directory instead, saying where, and returns that path. If both fail the message says that
/// the checkpoint is kept.
std::string write_result_safely(const std::string& path, const rheometer::RunRecord& record,
                                const std::string& checkpoint) {
  try {
    rheometer::write_run_file(path, record);
    return path;
  } catch (const InputError& e) {
    const std::string fallback =
        (std::filesystem::temp_directory_path() /
         ("granrheo-" + std::to_string(getpid()) + "-" + std::filesystem::path(path).filename().string()))
            .string();
    try {
      rheometer::write_run_file(fallback, record);
    } catch (const InputError&) {
      throw InputError(std::string(e.what()) + "; writing it to " + fallback + " failed too; the checkpoint " +
                       checkpoint + " is kept if its directory is (resume once there is room)");
    }
    std::cerr << "granrheo: " << e.what() << "; the result was written to " << fallback << " instead\n";
    return fallback;
  }
}

}  // namespace

void require_output_folder(const rheometer::Scene& scene) {
  const auto parent = std::filesystem::absolute(scene.output.file).parent_path();
  if (!std::filesystem::is_directory(parent))
    throw InputError(scene.source + ": output.file = \"" + scene.output.file +
                         "\" is invalid: allowed a path in an existing directory",
                     "output.file", scene.output.file, "a path in an existing directory");
}

void require_checkpoint(const rheometer::Scene& scene, const std::string& checkpoint) {
  std::error_code ec;
  if (!std::filesystem::exists(checkpoint, ec))
    throw InputError(scene.source + ": --resume: no checkpoint '" + checkpoint +
                     "' (one is written every output.checkpoint_minutes and when a run is "
                     "interrupted); run without --resume to start afresh");
}

WrittenRun run_and_write(const rheometer::Scene& scene, bool resume, const rheometer::RunHooks& hooks,
                         std::string checkpoint, const std::string& stored_scene) {
  require_output_folder(scene);
  if (checkpoint.empty()) checkpoint = rheometer::checkpoint_path_for(scene.output.file);
  if (resume) require_checkpoint(scene, checkpoint);
  const rheometer::CheckpointControl control{checkpoint, 60.0 * scene.output.checkpoint_minutes};
  WrittenRun w{rheometer::run_shear_cell(scene, control, resume, hooks), {}, checkpoint, 0};
  if (!stored_scene.empty()) w.outcome.record.scene_toml = stored_scene;
  if (w.outcome.interrupted_by != 0) {
    w.written = write_result_safely(rheometer::interrupted_path_for(scene.output.file), w.outcome.record, checkpoint);
    w.status = 128 + w.outcome.interrupted_by;
    return w;
  }
  w.written = write_result_safely(scene.output.file, w.outcome.record, checkpoint);
  if (w.written != scene.output.file) {
    w.status = kResultElsewhere;
    return w;
  }
  std::error_code ignored;
  std::filesystem::remove(rheometer::interrupted_path_for(scene.output.file), ignored);
  std::filesystem::remove(checkpoint, ignored);
  return w;
}

}  // namespace granrheo::apps
