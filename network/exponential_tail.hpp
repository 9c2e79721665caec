#pragma once
// The exponential tail of P(Fn): P(F) = A exp(-F/F0) for F > Fmin, fitted by maximum
// likelihood of the truncated exponential (SPEC §5).
#include <cstddef>
#include <limits>
#include <span>

namespace granrheo::network {

struct ExponentialTail {
  static constexpr double undefined = std::numeric_limits<double>::quiet_NaN();

  double start = 0.0;                   ///< [N] Fmin, the tail is F > Fmin
  std::size_t count = 0;                ///< n, forces above Fmin
  std::size_t samples = 0;              ///< N, all forces given
  double decay_force = undefined;       ///< [N] F0 = mean(F - Fmin) over the tail (MLE)
  double decay_force_error = undefined; ///< [N] F0 / sqrt(n)
  /// [1/N] A, so that integral_Fmin^inf A exp(-F/F0) dF = n/N: A = (n/N) exp(Fmin/F0) / F0.
  double amplitude = undefined;
};

/// Maximum-likelihood fit of the tail F > start [N] of the forces [N]. For an exponential
/// truncated at Fmin, F - Fmin is again exponential of mean F0 (memorylessness), so the MLE is
/// F0 = mean(F - Fmin), unbiased, with standard error F0/sqrt(n). Without a force above start
/// (n = 0) F0, its error and A stay NaN; with n = 1 the error is F0.
ExponentialTail fit_exponential_tail(std::span<const double> forces, double start);

}  // namespace granrheo::network
