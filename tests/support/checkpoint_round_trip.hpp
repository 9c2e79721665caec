#pragma once
// A run three ways: uninterrupted, with a checkpoint at every opportunity, and resumed from the
// last of those checkpoints (at `path`, removed afterwards). Equal series mean a bit-for-bit
// resume.
#include <filesystem>
#include <string>

#include "rheometer/run_file.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::testing {

struct CheckpointRoundTrip {
  rheometer::RunOutcome reference, with_checkpoints, resumed;
  /// Every sample of every column equal in the three runs.
  bool same_series() const {
    const auto &a = reference.record.series, &b = with_checkpoints.record.series, &c = resumed.record.series;
    return a.columns == b.columns && a.columns == c.columns;
  }
  double checkpoints() const { return with_checkpoints.record.numeric_attributes.at("checkpoints_written"); }
};

inline CheckpointRoundTrip checkpoint_round_trip(const rheometer::Scene& scene, const std::string& path) {
  CheckpointRoundTrip r{rheometer::run_shear_cell(scene), rheometer::run_shear_cell(scene, {path, 1e-12}, false),
                        rheometer::run_shear_cell(scene, {path, 0.0}, true)};
  std::filesystem::remove(path);
  return r;
}

}  // namespace granrheo::testing
