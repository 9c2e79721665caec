#pragma once
// A sweep: one base scene and the points that vary it (a grid of --set overrides, several
// grids as sub-sweeps, explicit points, or all of these), with optional chaining along one axis (each point starts from the final
// state of its neighbour, up- or down-sweep). docs/sweep.md is the reference of the file.
#include <string>
#include <string_view>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::apps {

struct SweepPoint {
  std::string name;                    ///< file stem of its result, derived from its overrides
  std::vector<std::string> overrides;  ///< the point's own (after the sweep's base overrides)
  /// (key, value as TOML text) of each grid axis and explicit override, for the index.
  std::vector<std::pair<std::string, std::string>> coordinates;
  std::vector<std::string> chained_overrides;  ///< added when it starts from a neighbour
  std::string direction;               ///< "", "up" or "down" (chained sweeps)
  int previous = -1;                   ///< point whose final state it starts from (-1: fresh)
};

struct SweepSpec {
  std::string source;                        ///< the sweep file (for messages)
  std::string scene;                         ///< base scene file (resolved path)
  std::vector<std::string> base_overrides;   ///< removals ("~key") first, then sets
  std::vector<SweepPoint> points;
  /// Work units: chains of point indices run in order by one worker (a lone point is a chain
  /// of one). Shards and MPI ranks take whole units.
  std::vector<std::vector<int>> units;
  std::string output;                        ///< output folder
};

/// Reads a sweep file; `output` (if not empty) replaces its output folder. Relative scene
/// paths are relative to the sweep file's folder, the output folder to the current directory.
/// Throws InputError naming the file, the key, the value and what is allowed.
SweepSpec load_sweep(const std::string& path, const std::string& output = "");

/// The same from TOML text; `source` names it in messages, `base_dir` resolves the scene.
SweepSpec parse_sweep(std::string_view text, std::string_view source, const std::string& base_dir,
                      const std::string& output = "");

/// Every override of point `k` in order, with output.file set to `result` and, for a chained
/// point whose predecessor finished, run.start_from.
std::vector<std::string> point_overrides(const SweepSpec& spec, int k, const std::string& result,
                                         const std::string& start_from);

/// Parses the scene of every point (as it would run, chained or not) so that a bad key in
/// any point fails before the first runs. Returns the scenes in point order.
std::vector<rheometer::Scene> check_points(const SweepSpec& spec);

}  // namespace granrheo::apps
