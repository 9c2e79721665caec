#pragma once
// The contact snapshots of one run file chosen for a network analysis, with what the
// analysis needs from the run: pressure, diameter, inertial number, friction law.
#include <string>
#include <vector>

#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"

namespace granrheo::apps {

struct RunSnapshots {
  std::string path;
  rheometer::RunRecord record;
  rheometer::Scene scene;                          ///< the run's scene, parsed back
  std::vector<const rheometer::Snapshot*> chosen;  ///< into record.snapshots
  std::vector<std::size_t> indices;                ///< their indices in the file
  double pressure = 0.0;         ///< [Pa] steady mean on the top plate
  double inertial_number = 0.0;  ///< [-] steady mean
  double inertial_number_error = 0.0;
  double diameter = 0.0;         ///< [m]
};

/// Reads `path` and chooses its snapshots with contacts: `which` = "all" (those after the
/// run's transient) or an index. Throws InputError for a file that is not a run file, a run
/// without contact snapshots, or an index out of range, naming the file and what is allowed.
RunSnapshots load_run_snapshots(const std::string& path, const std::string& which);

}  // namespace granrheo::apps
