#pragma once
// Scalar statistics of the contact normal forces of one snapshot (SPEC §5): the mean <Fn>,
// the exponential tail above it, and the fraction of contacts above F*.
#include <cstddef>
#include <optional>
#include <span>

#include "network/exponential_tail.hpp"

namespace granrheo::network {

struct ForceStatistics {
  static constexpr double undefined = ExponentialTail::undefined;

  std::size_t contacts = 0;                  ///< n, forces in the sample
  double mean_normal_force = 0.0;            ///< [N] <Fn>
  double mean_normal_force_error = 0.0;      ///< [N] s / sqrt(n) (contacts taken independent)
  ExponentialTail tail;                      ///< fit of F > tail_start_ratio <Fn>
  double fraction_above_critical = undefined;        ///< [-] share of contacts with Fn > F*
  double fraction_above_critical_error = undefined;  ///< [-] sqrt(p (1 - p) / n)
};

/// Statistics of the normal forces [N] (at least one, finite): <Fn>, the exponential tail
/// F > tail_start_ratio <Fn> (tail_start_ratio >= 0; 1 in SPEC §5) and, when F* [N] is given,
/// the share of forces above it.
ForceStatistics force_statistics(std::span<const double> normal_forces, double tail_start_ratio,
                                 std::optional<double> critical_force);

/// [-] F / (P d^2) for a force F [N], pressure P [Pa] > 0 and diameter d [m] > 0.
double force_ratio(double force, double pressure, double diameter);

/// [-] a share p of n trials and its binomial standard error sqrt(p (1 - p) / n) (n >= 1).
struct Fraction {
  double value = 0.0;
  double error = 0.0;
};
Fraction fraction_of(std::size_t hits, std::size_t trials);

}  // namespace granrheo::network
