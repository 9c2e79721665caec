#pragma once
// Friction state of the contacts of one snapshot (SPEC §5): the empirical effective friction
// mu~_p = <mu_p(Fn)> over contacts (seed paper Eq. 6 without the exponential assumption of
// Eq. 7), the share of sliding contacts and of contacts in the high-friction state.
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "network/contact_graph.hpp"

namespace granrheo::network {

struct FrictionStatistics {
  std::size_t contacts = 0;              ///< n, contacts in the sample
  double effective_friction = 0.0;       ///< [-] mu~_p = <mu_p> (the stored mu_p per contact)
  double effective_friction_error = 0.0; ///< [-] s / sqrt(n) (contacts taken independent)
  double fraction_sliding = 0.0;         ///< [-] share with |Ft| at the Coulomb limit
  double fraction_sliding_error = 0.0;   ///< [-] sqrt(p (1 - p) / n)
  /// [-] share with mu_p > (mu1 + mu2)/2; NaN without mu1, mu2
  double fraction_high_friction = std::numeric_limits<double>::quiet_NaN();
  /// [-] sqrt(p (1 - p) / n)
  double fraction_high_friction_error = std::numeric_limits<double>::quiet_NaN();
};

/// Statistics over the given contacts (at least one). `high_friction_threshold` is
/// (mu1 + mu2)/2 of the law when known.
FrictionStatistics friction_statistics(const ContactGraph& graph,
                                       const std::vector<ContactEdge>& contacts,
                                       std::optional<double> high_friction_threshold);

}  // namespace granrheo::network
