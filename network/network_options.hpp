#pragma once
// What the network analysis measures and how (SPEC §5).
#include <optional>

#include "network/contact_sample.hpp"

namespace granrheo::network {

struct NetworkOptions {
  /// Keep contacts with Fn <= 0 in the graph (default: only Fn > 0).
  bool keep_non_compressive = false;
  /// Contacts of the force statistics, friction statistics, fabric and the strong threshold <Fn>.
  ContactSample sample = ContactSample::touching_free;
  int linear_bins = 50;        ///< bins of P(Fn) on [min(0, Fmin), Fmax]
  int logarithmic_bins = 30;   ///< bins of P(Fn) equal in log Fn on [Fmin, Fmax] (Fn > 0)
  double tail_start_ratio = 1.0;  ///< [-] the exponential tail is Fn > tail_start_ratio <Fn>
  std::optional<double> pressure;        ///< [Pa] P of <Fn>/(P d^2); none: ratio not measured
  std::optional<double> diameter;        ///< [m] d; none: mean diameter of the free grains
  std::optional<double> critical_force;  ///< [N] F* of the fraction of contacts with Fn > F*
  std::optional<double> mu_low;          ///< [-] mu_1; with mu_2: high friction is mu_p > (mu1+mu2)/2
  std::optional<double> mu_high;         ///< [-] mu_2
  /// A free grain with fewer contacts is a rattler (removed iteratively); 4 = d + 1 in 3D.
  int rattler_threshold = 4;
};

/// Throws InputError naming the first invalid option (keys "network.<field>").
void require_valid(const NetworkOptions& options);

}  // namespace granrheo::network
