#pragma once
// Friction that depends on the sliding speed as well as the normal force (coatings whose
// friction strengthens or weakens with the slip rate): mu_p(Fn, v_t) = f(Fn) g(v_t) (product)
// or f(Fn) + g(v_t) (sum, floored at 0), with f any force law of friction_laws.hpp and g a
// speed law tabulated once, when the scene is loaded, so that the force loop only
// interpolates a fixed table (no call through a pointer, no allocation, packs of contacts).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "contact/friction_laws.hpp"
#include "core/errors.hpp"
#include "core/simd.hpp"

namespace granrheo::contact {

/// g(v) [-] for v >= 0 [m/s] on nodes uniform in w = sqrt(v / v_max), v_k = v_max (k/(N-1))^2
/// (dense at low speeds, where the laws of interest bend), interpolated linearly in w and
/// constant beyond v_max. Interpolation error: h^2/8 max|d^2g/dw^2|, h = 1/(N-1) (tested).
class SpeedTable {
 public:
  SpeedTable() = default;
  /// Tabulates g on `nodes` points up to v_max [m/s]; throws InputError if v_max <= 0 or g is
  /// not finite at a node.
  SpeedTable(const std::function<double(double)>& g, double v_max, int nodes = 4097)
      : v_max_(v_max), steps_(static_cast<double>(nodes - 1)) {
    require(std::isfinite(v_max) && v_max > 0.0, "friction.speed_max", v_max, "> 0 m/s, finite");
    require(nodes >= 3, "speed table nodes", nodes, ">= 3");
    values_.resize(static_cast<std::size_t>(nodes) + 1);
    for (int k = 0; k < nodes; ++k) {
      const double w = k / steps_;
      const double v = v_max * w * w;
      values_[static_cast<std::size_t>(k)] = g(v);
      require(std::isfinite(values_[static_cast<std::size_t>(k)]), "friction speed law at " + std::to_string(v) + " m/s",
              values_[static_cast<std::size_t>(k)], "a finite value");
    }
    values_.back() = values_[values_.size() - 2];  // so that the last interval's upper node exists
  }

  double max_speed() const { return v_max_; }  ///< [m/s]
  std::size_t nodes() const { return values_.size() - 1; }
  double min_value() const { return *std::min_element(values_.begin(), values_.end()); }

  /// [-] g(v) at speed v [m/s].
  double operator()(double v) const {
    const double t = std::sqrt(std::min(std::max(v, 0.0) / v_max_, 1.0)) * steps_;
    const double k = std::min(std::floor(t), steps_ - 1.0);
    const std::size_t i = static_cast<std::size_t>(k);
    return values_[i] + (t - k) * (values_[i + 1] - values_[i]);
  }
  /// The same for a pack of speeds: square root and weights on the pack, the two nodes gathered.
  template <class Pack>
    requires requires { Pack::size(); }
  GRANRHEO_INLINE Pack operator()(const Pack& v) const {
    using std::sqrt;
    const Pack t = sqrt(simd::select(v > 0.0, simd::select(v < v_max_, v * (1.0 / v_max_), Pack(1.0)), Pack(0.0))) *
                   steps_;
    alignas(64) std::uint32_t index[simd::width];
    for (int l = 0; l < simd::width; ++l)
      index[l] = static_cast<std::uint32_t>(std::min(static_cast<double>(t[l]), steps_ - 1.0));
    const Pack k([&](auto l) { return static_cast<double>(index[l]); });
    const Pack lo = simd::gather(values_.data(), index, 1), hi = simd::gather(values_.data() + 1, index, 1);
    return lo + (t - k) * (hi - lo);
  }

 private:
  std::vector<double> values_;  // g at the nodes, the last repeated
  double v_max_ = 1.0, steps_ = 1.0;
};

/// How the speed law combines with the force law.
enum class SpeedCombination { product, sum };

/// mu_p(Fn, v_t): the force law L combined with a tabulated speed law.
template <FrictionLaw L>
struct SpeedDependentFriction {
  static constexpr std::string_view name = "speed-dependent";
  static constexpr bool speed_dependent = true;
  L force_law;
  SpeedTable speed;
  SpeedCombination combination = SpeedCombination::product;

  /// Throws InputError when the product could turn negative (a speed factor below 0).
  SpeedDependentFriction(L law, SpeedTable table, SpeedCombination c)
      : force_law(std::move(law)), speed(std::move(table)), combination(c) {
    if (c == SpeedCombination::product)
      require(speed.min_value() >= 0.0, "friction speed factor (its smallest value up to friction.speed_max)",
              speed.min_value(), ">= 0 (a negative factor would make mu_p negative)");
  }

  /// [-] mu_p at normal force fn [N] and sliding speed v [m/s].
  template <class T>
  GRANRHEO_INLINE T mu(const T& fn, const T& v) const {
    const T f = force_law.mu(fn);
    const T g = speed(v);
    if (combination == SpeedCombination::product) return f * g;
    const T s = f + g;
    return simd::select(s > 0.0, s, T(0.0));
  }
  /// [-] mu_p at rest (v = 0), for what has no sliding speed at hand.
  template <class T>
  GRANRHEO_INLINE T mu(const T& fn) const { return mu(fn, T(0.0)); }
};

/// Logarithmic rate strengthening (rate-and-state-like): a ln(1 + v/v0). As a product factor
/// 1 + a ln(1 + v/v0); as a sum term a ln(1 + v/v0). a < 0 weakens.
struct LogSpeedLaw {
  double a = 0.0;         ///< [-]
  double v0 = 1e-3;       ///< [m/s] crossover speed
  bool factor = true;     ///< product (1 + ...) or sum (...)
  LogSpeedLaw(double a_, double v0_, bool factor_) : a(a_), v0(v0_), factor(factor_) {
    require(std::isfinite(a_), "friction.speed_a", a_, "a finite number");
    require(std::isfinite(v0_) && v0_ > 0.0, "friction.speed_v0", v0_, "> 0 m/s");
  }
  double operator()(double v) const { return (factor ? 1.0 : 0.0) + a * std::log1p(v / v0); }
};

}  // namespace granrheo::contact
