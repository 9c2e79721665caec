#pragma once
// The network analysis of one run file, as `granrheo network` does it and the Python API
// reuses: its contact snapshots, the graph observables with the run's P and d, and mu~_p of
// the run's law (or a trial law) against the mean field.
#include <optional>
#include <string>

#include "apps/network/network_file.hpp"

namespace granrheo::apps {

/// A free grain with fewer contacts is a rattler. 2, not d + 1 = 4: in a flowing frictional
/// packing Z ~ 3-4, and the threshold 4 removes nearly every grain.
inline constexpr int kDefaultRattlerThreshold = 2;

/// The trial law named `law` ("" : none, the run's own; tanh | step) with `trial`'s parameters.
/// Throws InputError for another name.
std::optional<TrialLaw> trial_law(const std::string& law, TrialLaw trial);

/// `snapshot`: "all" (after the transient) or an index. Throws InputError as load_run_snapshots
/// and network::analyse_snapshots do.
NetworkRunResult analyse_run(const std::string& path, const std::string& snapshot, int rattler_threshold,
                             const std::optional<TrialLaw>& trial);

}  // namespace granrheo::apps
