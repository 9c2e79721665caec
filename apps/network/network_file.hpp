#pragma once
// The result of `granrheo network`: HDF5 (for apps/scripts/plot_force_network.py and h5py)
// and CSV, both written to temporary names and renamed when complete. Layout in docs/network.md.
#include <string>
#include <vector>

#include "apps/network/friction_comparison.hpp"
#include "network/network_summary.hpp"

namespace granrheo::apps {

struct NetworkRunResult {
  RunSnapshots run;
  network::NetworkSummary summary;
  FrictionComparison friction;
};

/// Named values of a summary (name, mean, error, unit), in print order.
struct NamedNetworkValue {
  std::string name;
  network::NetworkValue value;
  std::string unit;
};
std::vector<NamedNetworkValue> named_values(const network::NetworkSummary& s);

void write_network_h5(const std::string& path, const std::vector<NetworkRunResult>& results);
void write_network_csv(const std::string& path, const std::vector<NetworkRunResult>& results);

}  // namespace granrheo::apps
