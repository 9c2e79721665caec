#pragma once
// `granrheo bench --calibrate`: measures this machine's throughput in the shear cell itself
// (quick and paper cells, each thread count, each friction law, the rigid engine) and stores
// it where every run's cost estimate reads it (rheometer/run_cost.hpp, docs/accuracy.md).
#include <string>
#include <vector>

namespace granrheo::apps {

/// Measures and writes the calibration file `path` (atomically); about 20 s on 2 cores.
int calibrate(const std::vector<int>& thread_counts, const std::string& path);

}  // namespace granrheo::apps
