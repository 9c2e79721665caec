#pragma once
// The index of a sweep: one row per point (its overrides, status, steady-state results with
// errors, cost), as DIR/index.csv and DIR/index.h5, rebuilt from the point files each time.
#include <string>

#include "apps/sweep/sweep_spec.hpp"

namespace granrheo::apps {

struct IndexCounts {
  int done = 0, failed = 0, pending = 0;
};

/// Reads every point's result or failure and writes both index files atomically.
IndexCounts write_sweep_index(const SweepSpec& spec);

}  // namespace granrheo::apps
