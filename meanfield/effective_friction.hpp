#pragma once
// Effective friction coefficient of a non-Coulombian material (seed paper Eqs. 6-8): the mean
// of mu_p(Fn) over the distribution of contact normal forces,
//   mu~_p = integral_0^inf mu_p(F) P(F) dF,  P(F) = exp(-F/F0)/F0,  F0 = P d^2 (1.2 + 23 I^2),
// for any friction law of the contact module (or any type with `double mu(double Fn)`), and
// from measured contact forces (samples or a histogram).
#include <concepts>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "contact/friction_laws.hpp"
#include "meanfield/force_distribution.hpp"

namespace granrheo::meanfield {

/// A friction law mapping the normal force Fn [N] to mu_p: every law of contact/friction_laws.hpp.
template <class L>
concept NormalForceFriction = requires(const L& law, double fn) {
  { law.mu(fn) } -> std::convertible_to<double>;
};

/// A friction law given as any function Fn [N] -> mu_p, with the forces [N] around which it
/// changes quickly (used as quadrature breakpoints; may be empty).
struct FrictionFunction {
  std::function<double(double)> coefficient;
  std::vector<double> features;  ///< [N]

  double mu(double fn) const { return coefficient(fn); }
};

/// Forces [N] where a law changes quickly: F* and F* +- (1, 3, 10, 30) S* for tanh, F* for the
/// step, the nodes of a table, the declared features of a FrictionFunction; none otherwise.
template <NormalForceFriction L>
std::vector<double> friction_features(const L& law) {
  std::vector<double> forces;
  if constexpr (requires { law.critical_force; law.transition_width; }) {
    for (double k : {-30.0, -10.0, -3.0, -1.0, 0.0, 1.0, 3.0, 10.0, 30.0})
      forces.push_back(law.critical_force + k * law.transition_width);
  } else if constexpr (requires { law.critical_force; }) {
    forces.push_back(law.critical_force);
  } else if constexpr (requires { law.forces(); }) {
    forces = law.forces();
  } else if constexpr (requires { law.features; }) {
    forces = law.features;
  }
  std::erase_if(forces, [](double f) { return !(f > 0.0); });
  return forces;
}

/// Type-erased copy of a law.
template <NormalForceFriction L>
FrictionFunction as_friction_function(const L& law) {
  if constexpr (std::is_same_v<L, FrictionFunction>) {
    return law;
  } else {
    return {[law](double fn) { return static_cast<double>(law.mu(fn)); }, friction_features(law)};
  }
}

/// Sharp limit S* -> 0 of Eqs. (6)-(7), closed form: mu_1 + (mu_2 - mu_1) exp(-F*/F0)
/// for the step law, F* [N] and the mean force F0 [N] (> 0).
double sharp_effective_friction(double mu_low, double mu_high, double critical_force,
                                double mean_force);

/// Eqs. (6)-(7) by adaptive Gauss-Kronrod quadrature (split at the law's features):
/// mean of mu_p over the exponential distribution of mean F0 [N].
double exponential_average(const FrictionFunction& law, double mean_force);
/// Mean of mu_p over a force distribution of the given shape and mean F0 [N].
double shape_average(const FrictionFunction& law, const ForceShape& shape, double mean_force);
/// Mean of mu_p over a histogram of forces: edges [N], weights per bin (any normalisation),
/// uniform density within each bin (the bin masses are kept exactly).
double histogram_average(const FrictionFunction& law, std::span<const double> edges,
                         std::span<const double> weights);

/// mu~_p(I, F*/(P d^2)): Eq. (6) with the force distribution of Eq. (7) (or a measured shape)
/// whose mean F0 follows Eq. (8). `reference_force` [N] is the F* that makes x = F*/(P d^2)
/// and Gamma = gammadot d^2 / sqrt(F*/rho_p) dimensionless (for tanh and step: their F*).
class EffectiveFriction {
 public:
  template <NormalForceFriction L>
  EffectiveFriction(const L& law, double reference_force, ForceShape shape = ForceShape::exponential(),
                    MeanForceLaw mean_force = {})
      : EffectiveFriction(as_friction_function(law), reference_force, std::move(shape), mean_force,
                          sharp_parameters(law)) {}

  /// With the law's own critical force F* as reference (tanh, step).
  template <NormalForceFriction L>
    requires requires(const L& l) { l.critical_force; }
  explicit EffectiveFriction(const L& law, ForceShape shape = ForceShape::exponential(),
                             MeanForceLaw mean_force = {})
      : EffectiveFriction(law, law.critical_force, std::move(shape), mean_force) {}

  /// [-] mu~_p at inertial number I >= 0 and force ratio x = F*/(P d^2) >= 0 (Eqs. 6-8).
  double operator()(double inertial_number, double force_ratio) const;
  /// [-] mu~_p for the mean normal force F0 [N] >= 0 (Eqs. 6-7; F0 = 0: mu_p(0)).
  double at_mean_force(double mean_force) const;

  /// [N] F* of x = F*/(P d^2).
  double reference_force() const { return reference_force_; }
  const MeanForceLaw& mean_force_law() const { return mean_force_; }
  const ForceShape& shape() const { return shape_; }
  const FrictionFunction& law() const { return law_; }
  /// True when the closed form of the sharp limit is used (step law, exponential shape).
  bool closed_form() const { return sharp_.has_value(); }
  /// [-] mu_p(0): the limit of mu~_p as F*/(P d^2) -> infinity.
  double low_force_limit() const;
  /// [-] mu_p at forces far above every feature: the limit as F*/(P d^2) -> 0.
  double high_force_limit() const;
  /// Throws InputError if mu_p(Fn) decreases anywhere between 1e-8 F* and 1e8 F* (checked on
  /// a fine logarithmic grid and around the features); `use` says what needs it.
  void require_non_decreasing(const std::string& use) const;

 private:
  struct Sharp {
    double mu_low, mu_high, critical_force;
  };
  template <class L>
  static std::optional<Sharp> sharp_parameters(const L& law) {
    if constexpr (std::is_same_v<L, contact::StepFriction>)
      return Sharp{law.mu_low, law.mu_high, law.critical_force};
    else
      return std::nullopt;
  }
  EffectiveFriction(FrictionFunction law, double reference_force, ForceShape shape,
                    MeanForceLaw mean_force, std::optional<Sharp> sharp);

  FrictionFunction law_;
  double reference_force_;
  ForceShape shape_;
  MeanForceLaw mean_force_;
  std::optional<Sharp> sharp_;  // set only with the exponential shape
};

/// Empirical mu~_p = <mu_p(Fn)> over measured contact normal forces [N] (SPEC §5).
template <NormalForceFriction L>
double effective_friction_of_samples(const L& law, std::span<const double> normal_forces) {
  require_valid_forces(normal_forces);
  double sum = 0.0;
  for (double f : normal_forces) sum += law.mu(f);
  return sum / static_cast<double>(normal_forces.size());
}

/// mu~_p of Eq. (6) for a measured histogram of normal forces: edges [N] and weights per bin
/// (any normalisation), the density uniform within each bin.
template <NormalForceFriction L>
double effective_friction_of_histogram(const L& law, std::span<const double> edges,
                                       std::span<const double> weights) {
  return histogram_average(as_friction_function(law), edges, weights);
}

}  // namespace granrheo::meanfield
