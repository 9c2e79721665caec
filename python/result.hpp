#pragma once
// granrheo.Result: one run's record (steady values, series, profile, final state, scene,
// cost) from a run just made or from any run file, with its snapshots read only when asked.
#include <memory>
#include <string>
#include <vector>

#include "rheometer/run_file.hpp"

namespace granrheo::python {

struct PyResult {
  std::shared_ptr<const rheometer::RunRecord> record;  ///< without the snapshots
  std::string path;                                    ///< the file it was written to or read from
  std::string stop_reason;                             ///< a run's; "" for a file read
  std::vector<std::string> warnings;                   ///< a run's
  /// A run just made keeps its snapshots in memory; a file read leaves them in the file.
  std::shared_ptr<const std::vector<rheometer::Snapshot>> snapshots;
  std::size_t snapshot_count = 0;

  /// The snapshot k, from memory or from the file.
  rheometer::Snapshot snapshot(std::size_t k) const;
};

/// A Result of the record `r` (its snapshots moved out to memory) written to `path`.
PyResult result_of_run(rheometer::RunRecord r, std::string path, std::string stop_reason,
                       std::vector<std::string> warnings);
/// A Result of the run file at `path`.
PyResult read_result(const std::string& path);

}  // namespace granrheo::python
