#include "network/force_statistics.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace granrheo::network {

Fraction fraction_of(std::size_t hits, std::size_t trials) {
  if (trials == 0) return {ForceStatistics::undefined, ForceStatistics::undefined};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(hits) / n;
  return {p, std::sqrt(p * (1.0 - p) / n)};
}

ForceStatistics force_statistics(std::span<const double> forces, double tail_start_ratio,
                                 std::optional<double> critical_force) {
  require(!forces.empty(), "network normal forces", 0, "at least one contact in the sample");
  require(std::isfinite(tail_start_ratio) && tail_start_ratio >= 0.0, "network.tail_start_ratio",
          tail_start_ratio, ">= 0 (times <Fn>)");
  ForceStatistics s;
  s.contacts = forces.size();
  const double n = static_cast<double>(forces.size());
  double sum = 0.0;
  for (const double f : forces) {
    require(std::isfinite(f), "network normal force", f, "finite [N]");
    sum += f;
  }
  s.mean_normal_force = sum / n;
  double squares = 0.0;
  for (const double f : forces) squares += (f - s.mean_normal_force) * (f - s.mean_normal_force);
  s.mean_normal_force_error =
      forces.size() > 1 ? std::sqrt(squares / (n - 1.0) / n) : ForceStatistics::undefined;
  s.tail = fit_exponential_tail(forces, tail_start_ratio * s.mean_normal_force);
  if (critical_force) {
    std::size_t above = 0;
    for (const double f : forces) above += f > *critical_force;
    const Fraction p = fraction_of(above, forces.size());
    s.fraction_above_critical = p.value;
    s.fraction_above_critical_error = p.error;
  }
  return s;
}

double force_ratio(double force, double pressure, double diameter) {
  require(std::isfinite(pressure) && pressure > 0.0, "network.pressure", pressure, "> 0 Pa");
  require(std::isfinite(diameter) && diameter > 0.0, "network.diameter", diameter, "> 0 m");
  return force / (pressure * diameter * diameter);
}

}  // namespace granrheo::network
