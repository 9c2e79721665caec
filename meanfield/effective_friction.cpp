#include "meanfield/effective_friction.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "meanfield/adaptive_quadrature.hpp"

namespace granrheo::meanfield {

namespace {

constexpr double absolute_tolerance = 1e-14;  // per segment; mu_p is O(0.1-1)
constexpr double negligible_tail = 745.0;      // exp(-745) underflows to 0

template <class F>
double integrate(F f, double a, double b) {
  return detail::adaptive_gauss_kronrod(f, a, b, absolute_tolerance);
}

/// Sorted breakpoints of [a, b] made of a, b and the points of `inner` strictly inside.
std::vector<double> breakpoints(double a, double b, const std::vector<double>& inner) {
  std::vector<double> points{a};
  for (double p : inner)
    if (p > a && p < b) points.push_back(p);
  points.push_back(b);
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

/// (1/(b - a)) integral_a^b mu_p(F) dF, split at the law's features.
double interval_average(const FrictionFunction& law, double a, double b) {
  if (!(b > a)) return law.mu(a);
  const auto points = breakpoints(a, b, law.features);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    sum += integrate([&](double f) { return law.mu(f); }, points[k], points[k + 1]);
  return sum / (b - a);
}

}  // namespace

double sharp_effective_friction(double mu_low, double mu_high, double critical_force,
                                double mean_force) {
  if (!(mean_force >= 0.0)) require(false, "mean normal force F0", mean_force, ">= 0 N");
  if (mean_force == 0.0) return critical_force > 0.0 ? mu_low : mu_high;
  return mu_low + (mu_high - mu_low) * std::exp(-critical_force / mean_force);
}

double exponential_average(const FrictionFunction& law, double mean_force) {
  if (!(mean_force >= 0.0)) require(false, "mean normal force F0", mean_force, ">= 0 N");
  if (mean_force == 0.0) return law.mu(0.0);
  // In u = F/F0 the weight is exp(-u). Pieces below u = 1 are integrated in u; above, in
  // t = exp(-u) (weight 1, finite range even for the tail), which keeps F = -F0 ln t accurate.
  std::vector<double> inner{1.0};
  for (double f : law.features) inner.push_back(f / mean_force);
  const auto u = breakpoints(0.0, negligible_tail, inner);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < u.size(); ++k) {
    if (u[k + 1] <= 1.0) {
      sum += integrate([&](double v) { return law.mu(mean_force * v) * std::exp(-v); }, u[k], u[k + 1]);
    } else {
      const double t_low = k + 2 == u.size() ? 0.0 : std::exp(-u[k + 1]);
      sum += integrate([&](double t) { return law.mu(-mean_force * std::log(t)); }, t_low,
                       std::exp(-u[k]));
    }
  }
  return sum;
}

double shape_average(const FrictionFunction& law, const ForceShape& shape, double mean_force) {
  if (shape.is_exponential()) return exponential_average(law, mean_force);
  if (!(mean_force >= 0.0)) require(false, "mean normal force F0", mean_force, ">= 0 N");
  if (mean_force == 0.0) return law.mu(0.0);
  // integral of mu_p(F0 f) p(f) df with p linear on each piece, split at the features / F0.
  const auto& x = shape.nodes();
  const auto& y = shape.densities();
  std::vector<double> inner;
  for (double f : law.features) inner.push_back(f / mean_force);
  double sum = 0.0;
  for (std::size_t j = 0; j + 1 < x.size(); ++j) {
    const double slope = (y[j + 1] - y[j]) / (x[j + 1] - x[j]);
    auto weighted = [&](double f) { return law.mu(mean_force * f) * (y[j] + slope * (f - x[j])); };
    const auto points = breakpoints(x[j], x[j + 1], inner);
    for (std::size_t k = 0; k + 1 < points.size(); ++k) sum += integrate(weighted, points[k], points[k + 1]);
  }
  return sum;
}

double histogram_average(const FrictionFunction& law, std::span<const double> edges,
                         std::span<const double> weights) {
  require_valid_histogram(edges, weights);
  double total = 0.0, sum = 0.0;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    total += weights[k];
    if (weights[k] > 0.0) sum += weights[k] * interval_average(law, edges[k], edges[k + 1]);
  }
  return sum / total;
}

EffectiveFriction::EffectiveFriction(FrictionFunction law, double reference_force,
                                     ForceShape shape, MeanForceLaw mean_force,
                                     std::optional<Sharp> sharp)
    : law_(std::move(law)),
      reference_force_(reference_force),
      shape_(std::move(shape)),
      mean_force_(mean_force),
      sharp_(shape_.is_exponential() ? sharp : std::nullopt) {
  require(std::isfinite(reference_force) && reference_force > 0.0, "critical_force",
          reference_force, "> 0 N (the force scale F* of F*/(P d^2))");
  require(mean_force.constant > 0.0, "mean_force.constant", mean_force.constant,
          "> 0 (F0/(P d^2) at I = 0, Eq. 8)");
  require(mean_force.inertial >= 0.0, "mean_force.inertial", mean_force.inertial, ">= 0 (Eq. 8)");
  require(static_cast<bool>(law_.coefficient), "friction law", "(empty function)", "a callable");
}

double EffectiveFriction::operator()(double inertial_number, double force_ratio) const {
  if (!(inertial_number >= 0.0)) require(false, "inertial_number", inertial_number, ">= 0");
  if (!(force_ratio >= 0.0)) require(false, "F*/(P d^2)", force_ratio, ">= 0");
  if (force_ratio == 0.0) return high_force_limit();
  return at_mean_force(reference_force_ * mean_force_.ratio(inertial_number) / force_ratio);
}

double EffectiveFriction::at_mean_force(double mean_force) const {
  if (sharp_) return sharp_effective_friction(sharp_->mu_low, sharp_->mu_high, sharp_->critical_force, mean_force);
  if (std::isinf(mean_force)) return high_force_limit();
  return shape_average(law_, shape_, mean_force);
}

double EffectiveFriction::low_force_limit() const { return law_.mu(0.0); }

double EffectiveFriction::high_force_limit() const {
  double top = reference_force_;
  for (double f : law_.features) top = std::max(top, f);
  return law_.mu(1e12 * top);
}

void EffectiveFriction::require_non_decreasing(const std::string& use) const {
  std::vector<double> forces{0.0};
  const int per_decade = 100;
  for (int k = -8 * per_decade; k <= 8 * per_decade; ++k)
    forces.push_back(reference_force_ * std::pow(10.0, static_cast<double>(k) / per_decade));
  for (double f : law_.features)
    for (double r : {1.0 - 1e-9, 1.0, 1.0 + 1e-9}) forces.push_back(f * r);
  std::sort(forces.begin(), forces.end());
  for (std::size_t k = 1; k < forces.size(); ++k) {
    const double before = law_.mu(forces[k - 1]), after = law_.mu(forces[k]);
    if (after < before - 1e-12) {
      std::ostringstream where;
      where.precision(6);
      where << "friction law: mu_p falls from " << before << " at Fn = " << forces[k - 1]
            << " N to " << after << " at Fn = " << forces[k] << " N; " << use
            << " needs mu_p(Fn) that does not decrease with Fn";
      throw InputError(where.str());
    }
  }
}

}  // namespace granrheo::meanfield
