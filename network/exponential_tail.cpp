#include "network/exponential_tail.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace granrheo::network {

ExponentialTail fit_exponential_tail(std::span<const double> forces, double start) {
  require(std::isfinite(start), "network tail start Fmin", start, "finite [N]");
  ExponentialTail tail;
  tail.start = start;
  tail.samples = forces.size();
  double excess = 0.0;
  for (const double f : forces)
    if (f > start) {
      ++tail.count;
      excess += f - start;
    }
  if (tail.count == 0) return tail;
  const double n = static_cast<double>(tail.count);
  tail.decay_force = excess / n;
  if (!(tail.decay_force > 0.0)) return tail;
  tail.decay_force_error = tail.decay_force / std::sqrt(n);
  tail.amplitude = n / static_cast<double>(tail.samples) * std::exp(start / tail.decay_force) /
                   tail.decay_force;
  return tail;
}

}  // namespace granrheo::network
