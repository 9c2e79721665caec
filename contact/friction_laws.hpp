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
      : forces_(std::move(normal_forces)), values_(std::move(coefficients)) {
    require(forces_.size() >= 2, "friction.table.points", forces_.size(), ">= 2");
    require(values_.size() == forces_.size(), "friction.table.mu values", values_.size(),
            "as many as forces (" + std::to_string(forces_.size()) + ")");
    for (std::size_t k = 0; k < forces_.size(); ++k) {
      require(std::isfinite(forces_[k]) && forces_[k] >= 0.0,
              "friction.table.force[" + std::to_string(k) + "]", forces_[k], ">= 0 N, finite");
      require(std::isfinite(values_[k]) && values_[k] >= 0.0,
              "friction.table.mu[" + std::to_string(k) + "]", values_[k], ">= 0, finite");
      if (k > 0)
        require(forces_[k] > forces_[k - 1], "friction.table.force[" + std::to_string(k) + "]",
                forces_[k], "> the previous force " + std::to_string(forces_[k - 1]) +
                                " N (strictly increasing)");
    }
    slopes_ = fritsch_carlson_slopes(forces_, values_);
  }

  /// [-] mu_p at the normal force fn [N].
  double mu(double fn) const {
    if (!(fn > forces_.front())) return values_.front();
    if (fn >= forces_.back()) return values_.back();
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(forces_.begin(), forces_.end(), fn) - forces_.begin()) - 1;
    const double h = forces_[k + 1] - forces_[k];
    const double t = (fn - forces_[k]) / h;
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * values_[k] + (t3 - 2 * t2 + t) * h * slopes_[k] +
           (-2 * t3 + 3 * t2) * values_[k + 1] + (t3 - t2) * h * slopes_[k + 1];
  }
  /// Lane by lane for a SIMD pack of forces.
  template <class Pack>
    requires requires { Pack::size(); }
  Pack mu(const Pack& fn) const {
    Pack out;
    for (std::size_t i = 0; i < Pack::size(); ++i) out[i] = mu(static_cast<double>(fn[i]));
    return out;
  }

  const std::vector<double>& forces() const { return forces_; }        ///< [N] table abscissae
  const std::vector<double>& coefficients() const { return values_; }  ///< [-] mu_p there

 private:
  /// Fritsch & Carlson (1980): three-point tangents, zero at local extrema and on flat
  /// intervals, limited to alpha^2 + beta^2 <= 9 so each cubic piece stays monotone.
  static std::vector<double> fritsch_carlson_slopes(const std::vector<double>& f,
                                                    const std::vector<double>& m) {
    const std::size_t n = f.size();
    std::vector<double> secant(n - 1), slope(n);
    for (std::size_t k = 0; k + 1 < n; ++k) secant[k] = (m[k + 1] - m[k]) / (f[k + 1] - f[k]);
    slope.front() = secant.front();
    slope.back() = secant.back();
    for (std::size_t k = 1; k + 1 < n; ++k)
      slope[k] = secant[k - 1] * secant[k] > 0.0 ? 0.5 * (secant[k - 1] + secant[k]) : 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      if (secant[k] == 0.0) {
        slope[k] = slope[k + 1] = 0.0;
        continue;
      }
      const double alpha = slope[k] / secant[k], beta = slope[k + 1] / secant[k];
      const double r2 = alpha * alpha + beta * beta;
      if (r2 > 9.0) {
        const double tau = 3.0 / std::sqrt(r2);
        slope[k] = tau * alpha * secant[k];
        slope[k + 1] = tau * beta * secant[k];
      }
    }
    return slope;
  }

  std::vector<double> forces_;  ///< [N] strictly increasing
  std::vector<double> values_;  ///< [-] mu_p at forces_
  std::vector<double> slopes_;  ///< [1/N] d mu_p / d Fn at forces_
};

}  // namespace granrheo::contact
