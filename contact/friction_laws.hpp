#pragma once
// Friction laws: small value types mapping the total normal force |Fn| [N] to the friction
// coefficient mu_p (SPEC §2). Each validates its parameters on construction.
#include <cmath>
#include <concepts>
#include <string_view>

#include "core/errors.hpp"

namespace granrheo::contact {

template <class L>
concept FrictionLaw = requires(const L law, double fn) {
  { law.mu(fn) } -> std::convertible_to<double>;
  { L::name } -> std::convertible_to<std::string_view>;
};

/// Constant mu_p (Coulomb).
struct CoulombFriction {
  static constexpr std::string_view name = "coulomb";
  double coefficient = 0.5;  ///< [-] mu_p

  explicit CoulombFriction(double mu_p = 0.5) : coefficient(mu_p) {
    require(mu_p >= 0.0, "friction.mu", mu_p, ">= 0");
  }
  double mu(double) const { return coefficient; }
};

/// Seed paper Eq. (1): mu_p(Fn) = (mu2+mu1)/2 + (mu2-mu1)/2 tanh((Fn - F*)/S*).
struct TanhFriction {
  static constexpr std::string_view name = "tanh";
  double mu_low = 0.2;             ///< [-] mu_1, limit at Fn << F*
  double mu_high = 0.7;            ///< [-] mu_2, limit at Fn >> F*
  double critical_force = 1.0;     ///< [N] F* (seed paper Eq. 1)
  double transition_width = 0.1;   ///< [N] S* (seed paper Eq. 1)

  TanhFriction(double mu1, double mu2, double f_star, double s_star)
      : mu_low(mu1), mu_high(mu2), critical_force(f_star), transition_width(s_star) {
    require(mu1 >= 0.0, "friction.mu1", mu1, ">= 0");
    require(mu2 >= 0.0, "friction.mu2", mu2, ">= 0");
    require(f_star >= 0.0, "friction.critical_force", f_star, ">= 0 N");
    require(s_star > 0.0, "friction.transition_width", s_star, "> 0 N (use the step law for S* = 0)");
  }
  double mu(double fn) const {
    return 0.5 * (mu_high + mu_low) +
           0.5 * (mu_high - mu_low) * std::tanh((fn - critical_force) / transition_width);
  }
};

/// The sharp limit S* -> 0 of Eq. (1): mu_1 below F*, mu_2 at and above.
struct StepFriction {
  static constexpr std::string_view name = "step";
  double mu_low = 0.2;          ///< [-] mu_1
  double mu_high = 0.7;         ///< [-] mu_2
  double critical_force = 1.0;  ///< [N] F*

  StepFriction(double mu1, double mu2, double f_star)
      : mu_low(mu1), mu_high(mu2), critical_force(f_star) {
    require(mu1 >= 0.0, "friction.mu1", mu1, ">= 0");
    require(mu2 >= 0.0, "friction.mu2", mu2, ">= 0");
    require(f_star >= 0.0, "friction.critical_force", f_star, ">= 0 N");
  }
  double mu(double fn) const { return fn < critical_force ? mu_low : mu_high; }
};

}  // namespace granrheo::contact
