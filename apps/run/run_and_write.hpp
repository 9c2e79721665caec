#pragma once
// One run and its result file, as `granrheo run` does it and the Python API reuses: the
// output folder checked before anything runs, checkpoints, and the result written atomically
// (STEM.interrupted.h5 for an interrupted run, never the result file itself).
#include <string>

#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {

/// Exit status of a run whose result could not go to output.file (EX_IOERR).
inline constexpr int kResultElsewhere = 74;

struct WrittenRun {
  rheometer::RunOutcome outcome;
  std::string written;     ///< the file the record went to (output.file, its interrupted name, or a fallback)
  std::string checkpoint;  ///< kept when interrupted, removed once the result is safe
  int status = 0;          ///< 0; 128 + signal when interrupted; kResultElsewhere
};

/// Throws InputError naming output.file unless its directory exists.
void require_output_folder(const rheometer::Scene& scene);
/// Throws InputError unless the checkpoint to resume from exists.
void require_checkpoint(const rheometer::Scene& scene, const std::string& checkpoint);

/// Runs `scene` (from its checkpoint when `resume`), writes its result and returns it.
/// `checkpoint` "" : beside output.file. `stored_scene`: the scene text the record keeps
/// instead of the parsed scene's (a resumed checkpoint's, as the uninterrupted run has it).
WrittenRun run_and_write(const rheometer::Scene& scene, bool resume, const rheometer::RunHooks& hooks,
                         std::string checkpoint = {}, const std::string& stored_scene = {});

}  // namespace granrheo::apps
