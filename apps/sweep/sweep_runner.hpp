#pragma once
// Runs the points of a sweep: each point is a `granrheo run` child process (so a point that
// fails, however it fails, cannot take the others with it), several at a time on the local
// cores, one unit per shard or pulled by MPI ranks, skipping points already finished.
#include <ostream>
#include <string>

#include "apps/sweep/sweep_spec.hpp"

namespace granrheo::apps {

struct SweepOptions {
  int jobs = 0;          ///< points at once in this process (0: 1 under mpirun, else all cores)
  int threads = 0;       ///< OpenMP threads per point (0: cores / points at once on this node)
  int shard = 0;         ///< this shard, 1-based (0: no sharding)
  int shards = 1;        ///< number of shards
  bool retry_failed = false;  ///< rerun points that failed before
  bool estimate_only = false; ///< print the points and the estimate, run nothing
  /// The granrheo executable that runs each point ("" : this process's own, /proc/self/exe;
  /// the Python module names the build's).
  std::string executable;
};

/// Runs the sweep and writes DIR/index.csv and DIR/index.h5. Returns the exit status: 0 when
/// every point of this shard finished, 4 when some failed, 130/143 when interrupted.
/// Throws InputError, before anything runs or is written, for a bad point or folder.
int run_sweep(const SweepSpec& spec, const SweepOptions& options, std::ostream& out);

}  // namespace granrheo::apps
