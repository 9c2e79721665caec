#pragma once
// Every contact-network observable of SPEC §5 for one snapshot, and their average over a set of
// snapshots (histograms pooled over all contacts). See docs/network.md.
#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "network/contact_graph.hpp"
#include "network/coordination.hpp"
#include "network/exponential_tail.hpp"
#include "network/fabric.hpp"
#include "network/force_histogram.hpp"
#include "network/force_statistics.hpp"
#include "network/friction_statistics.hpp"
#include "network/network_options.hpp"
#include "network/strong_network.hpp"

namespace granrheo::network {

/// The observables of one snapshot.
struct SnapshotNetwork {
  static constexpr double undefined = std::numeric_limits<double>::quiet_NaN();

  std::size_t snapshot_index = 0;  ///< as named in error messages
  double time = 0.0;               ///< [s]
  double strain = 0.0;             ///< [-]
  std::size_t graph_contacts = 0;  ///< edges of the graph (contacts kept)
  double diameter = 0.0;           ///< [m] d of the force ratios
  ForceStatistics forces;          ///< over the sampled contacts
  double mean_normal_force_ratio = undefined;  ///< [-] <Fn>/(P d^2); NaN without P
  double tail_decay_force_ratio = undefined;   ///< [-] F0/(P d^2); NaN without P or tail
  FrictionStatistics friction;     ///< over the sampled contacts
  Coordination coordination;       ///< over the free grains, all graph contacts
  StrongNetwork strong;            ///< contacts with Fn > <Fn> of the sample
  Fabric fabric;                   ///< over the sampled contacts
};

/// The observables of one snapshot; `snapshot_index` names it in error messages. Builds one
/// contact graph. InputError for invalid options, a snapshot without contacts (see
/// build_contact_graph), without free grains, or without a contact in the sample.
SnapshotNetwork analyse_snapshot(const rheometer::Snapshot& snapshot, const NetworkOptions& options,
                                 std::size_t snapshot_index = 0);

/// [N] Fn of the sampled contacts of a snapshot (e.g. for meanfield::ForceShape::from_samples).
std::vector<double> sampled_normal_forces(const rheometer::Snapshot& snapshot,
                                          const NetworkOptions& options,
                                          std::size_t snapshot_index = 0);

/// A value averaged over snapshots. Over K >= 2 snapshots (where it is defined): the mean and
/// the standard error across snapshots s/sqrt(K). From one snapshot: its value and its sampling
/// error over contacts where one is defined (NaN otherwise). Not measured: NaN, K = 0.
struct NetworkValue {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();
  std::size_t snapshots = 0;  ///< K, snapshots where the value is defined

  bool measured() const { return snapshots > 0; }
};

struct NetworkSummary {
  std::size_t snapshots = 0;     ///< snapshots analysed
  std::size_t contacts = 0;      ///< sampled contacts, all snapshots
  ContactSample sample = ContactSample::touching_free;
  int rattler_threshold = 4;     ///< of coordination_without_rattlers

  NetworkValue mean_normal_force;          ///< [N] <Fn>
  NetworkValue mean_normal_force_ratio;    ///< [-] <Fn>/(P d^2)
  NetworkValue tail_decay_force;           ///< [N] F0 of P(F) = A exp(-F/F0), F > <Fn> (MLE)
  NetworkValue tail_decay_force_ratio;     ///< [-] F0/(P d^2)
  NetworkValue fraction_above_critical;    ///< [-] share of contacts with Fn > F*
  NetworkValue fraction_high_friction;     ///< [-] share with mu_p > (mu1 + mu2)/2
  NetworkValue fraction_sliding;           ///< [-] share at the Coulomb limit
  NetworkValue effective_friction;         ///< [-] empirical mu~_p = <mu_p(Fn)>
  NetworkValue coordination;               ///< [-] Z with rattlers
  NetworkValue coordination_without_rattlers;  ///< [-] Z, rattlers (< rattler_threshold) removed
  NetworkValue rattler_fraction;           ///< [-] rattlers / free grains
  NetworkValue strong_contact_fraction;    ///< [-] strong / contacts touching a free grain
  NetworkValue strong_components;          ///< [-] connected components of the strong network
  NetworkValue largest_strong_component;   ///< [-] grains in the largest one
  NetworkValue percolating_fraction;       ///< [-] share of snapshots whose strong network bridges the plates
  NetworkValue fabric_anisotropy;          ///< [-] a_c = (5/2)(R_1 - R_3)
  NetworkValue fabric_angle_xz;            ///< [rad] major axis of R in the x-z plane, from +x to +z
  std::array<NetworkValue, 3> fabric_eigenvalues;  ///< [-] R_1 >= R_2 >= R_3
  std::array<std::array<double, 3>, 3> fabric_tensor{};  ///< [-] mean of the snapshots' R

  // Pooled over the sampled contacts of all snapshots.
  ForceHistogram linear_histogram;         ///< P(Fn) [1/N] on linear bins [N]
  ForceHistogram logarithmic_histogram;    ///< P(Fn) [1/N] on log bins [N] (Fn > 0)
  std::vector<double> pooled_normal_forces;  ///< [N] Fn of the sampled contacts, all snapshots
  ExponentialTail pooled_tail;             ///< tail fit of the pooled forces, F > pooled <Fn>
  ForceHistogram rescaled_linear_histogram;       ///< F0 P(F) against F/F0 (pooled F0) [-]
  ForceHistogram rescaled_logarithmic_histogram;  ///< the same on log bins [-]

  std::vector<SnapshotNetwork> per_snapshot;  ///< in the order given
};

/// Averages the observables over the snapshots (at least one, none null); `snapshot_indices`
/// (empty, or one per snapshot) name them in error messages, by default 0, 1, ... Builds one
/// contact graph per snapshot.
NetworkSummary analyse_snapshots(const std::vector<const rheometer::Snapshot*>& snapshots,
                                 const NetworkOptions& options,
                                 std::span<const std::size_t> snapshot_indices = {});

}  // namespace granrheo::network
