#pragma once
// Friction laws: small value types mapping the total normal force |Fn| [N] to the friction
// coefficient mu_p (SPEC §2). Each validates its parameters on construction; mu() takes a
// double or a SIMD pack of forces.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <string_view>
#include <vector>

#include "contact/monotone_cubic.hpp"
#include "core/errors.hpp"
#include "core/simd.hpp"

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
  template <class T>
  GRANRHEO_INLINE T mu(const T&) const { return T(coefficient); }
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
  template <class T>
  GRANRHEO_INLINE T mu(const T& fn) const {
    return 0.5 * (mu_high + mu_low) +
           0.5 * (mu_high - mu_low) * simd::tanh((fn - critical_force) * (1.0 / transition_width));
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
  template <class T>
  GRANRHEO_INLINE T mu(const T& fn) const { return simd::select(fn < critical_force, T(mu_low), T(mu_high)); }
};

/// mu_p tabulated against Fn [N] (SPEC §2 "table"), interpolated by a monotone cubic
/// (Fritsch-Carlson: no overshoot, monotone wherever the table is) and constant beyond the
/// first and last forces. Needs at least 2 points, strictly increasing forces >= 0 and mu >= 0.
struct TableFriction {
  static constexpr std::string_view name = "table";

  TableFriction(std::vector<double> normal_forces, std::vector<double> coefficients)
      : curve_(std::move(normal_forces), std::move(coefficients),
               {.table = "friction.table", .x = "force", .y = "mu", .x_unit = "N", .y_min = 0.0}) {}

  /// [-] mu_p at the normal force fn [N].
  double mu(double fn) const { return curve_(fn); }
  /// Lane by lane for a SIMD pack of forces.
  template <class Pack>
    requires requires { Pack::size(); }
  Pack mu(const Pack& fn) const {
    Pack out;
    for (std::size_t i = 0; i < Pack::size(); ++i) out[i] = mu(static_cast<double>(fn[i]));
    return out;
  }

  const std::vector<double>& forces() const { return curve_.x(); }        ///< [N] table abscissae
  const std::vector<double>& coefficients() const { return curve_.y(); }  ///< [-] mu_p there

 private:
  MonotoneCubic curve_;
};

}  // namespace granrheo::contact
