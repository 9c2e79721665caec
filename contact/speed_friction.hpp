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
#include <type_traits>
#include <vector>

#include "contact/friction_laws.hpp"
#include "contact/speed_spec.hpp"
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
    values_.resize(static_cast<std::size_t>(nodes));
    for (int k = 0; k < nodes; ++k) {
      const double w = k / steps_;
      const double v = v_max * w * w;
      values_[static_cast<std::size_t>(k)] = g(v);
      require(std::isfinite(values_[static_cast<std::size_t>(k)]), "friction speed law at " + std::to_string(v) + " m/s",
              values_[static_cast<std::size_t>(k)], "a finite value");
    }
  }

  double max_speed() const { return v_max_; }  ///< [m/s]
  std::size_t nodes() const { return values_.size(); }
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
  std::vector<double> values_;  // g at the nodes (the interval index stops one short of the last)
  double v_max_ = 1.0, steps_ = 1.0;
};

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

/// mu_p(Fn, v_t) from a 2-D table: the scene's mu at forces F_i [N] and speeds v_j [m/s],
/// bilinear between them and constant beyond the last force and speed. Resampled once, at
/// load, on a grid uniform in sqrt(Fn / F_last) and sqrt(v / v_last) (257 x 257 nodes, dense
/// where both are small), which the force loop interpolates bilinearly with gathers.
struct Table2DFriction {
  static constexpr std::string_view name = "table2d";
  static constexpr bool speed_dependent = true;
  static constexpr int nodes = 257;

  /// mu[i][j] at forces[i], speeds[j]: >= 2 of each, strictly increasing from >= 0, mu >= 0
  /// finite; throws InputError naming the entry otherwise.
  Table2DFriction(std::vector<double> forces, std::vector<double> speeds, std::vector<std::vector<double>> mu)
      : forces_(std::move(forces)), speeds_(std::move(speeds)), mu_(std::move(mu)) {
    check_axis(forces_, "friction.table_forces", "N");
    check_axis(speeds_, "friction.table_speeds", "m/s");
    require(mu_.size() == forces_.size(), "friction.table_mu rows", mu_.size(),
            "one per force (" + std::to_string(forces_.size()) + ")");
    for (std::size_t i = 0; i < mu_.size(); ++i) {
      require(mu_[i].size() == speeds_.size(), "friction.table_mu[" + std::to_string(i) + "] entries", mu_[i].size(),
              "one per speed (" + std::to_string(speeds_.size()) + ")");
      for (std::size_t j = 0; j < mu_[i].size(); ++j)
        require(std::isfinite(mu_[i][j]) && mu_[i][j] >= 0.0,
                "friction.table_mu[" + std::to_string(i) + "][" + std::to_string(j) + "]", mu_[i][j], ">= 0, finite");
    }
    f_max_ = forces_.back(), v_max_ = speeds_.back();
    grid_.resize(static_cast<std::size_t>(nodes) * nodes);
    const double steps = nodes - 1;
    for (int a = 0; a < nodes; ++a)
      for (int b = 0; b < nodes; ++b)
        grid_[static_cast<std::size_t>(a) * nodes + b] =
            exact(f_max_ * (a / steps) * (a / steps), v_max_ * (b / steps) * (b / steps));
  }

  /// [-] bilinear on the scene's table itself (what the resampled grid approximates).
  double exact(double fn, double v) const {
    const auto locate = [](const std::vector<double>& x, double q, std::size_t& k, double& t) {
      if (!(q > x.front())) { k = 0, t = 0.0; return; }
      if (q >= x.back()) { k = x.size() - 2, t = 1.0; return; }
      k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin()) - 1;
      t = (q - x[k]) / (x[k + 1] - x[k]);
    };
    std::size_t i, j;
    double s, t;
    locate(forces_, fn, i, s);
    locate(speeds_, v, j, t);
    return (1 - s) * ((1 - t) * mu_[i][j] + t * mu_[i][j + 1]) + s * ((1 - t) * mu_[i + 1][j] + t * mu_[i + 1][j + 1]);
  }

  /// [-] mu_p at normal force fn [N] and sliding speed v [m/s] (scalar or pack).
  template <class T>
  GRANRHEO_INLINE T mu(const T& fn, const T& v) const {
    using std::sqrt;
    constexpr double steps = nodes - 1;
    const auto unit = [](const T& q, double top) {
      return simd::select(q > 0.0, simd::select(q < top, q * (1.0 / top), T(1.0)), T(0.0));
    };
    const T x = sqrt(unit(fn, f_max_)) * steps, y = sqrt(unit(v, v_max_)) * steps;
    if constexpr (std::is_same_v<T, double>) {
      const double a = std::min(std::floor(x), steps - 1), b = std::min(std::floor(y), steps - 1);
      const std::size_t k = static_cast<std::size_t>(a) * nodes + static_cast<std::size_t>(b);
      const double s = x - a, t = y - b;
      return (1 - s) * ((1 - t) * grid_[k] + t * grid_[k + 1]) + s * ((1 - t) * grid_[k + nodes] + t * grid_[k + nodes + 1]);
    } else {
      alignas(64) std::uint32_t k[simd::width];
      alignas(64) double a[simd::width], b[simd::width];
      for (int l = 0; l < simd::width; ++l) {
        a[l] = std::min(std::floor(static_cast<double>(x[l])), steps - 1);
        b[l] = std::min(std::floor(static_cast<double>(y[l])), steps - 1);
        k[l] = static_cast<std::uint32_t>(a[l]) * nodes + static_cast<std::uint32_t>(b[l]);
      }
      const T s = x - T(a, std::experimental::vector_aligned), t = y - T(b, std::experimental::vector_aligned);
      const double* g = grid_.data();
      const T g00 = simd::gather(g, k, 1), g01 = simd::gather(g + 1, k, 1);
      const T g10 = simd::gather(g + nodes, k, 1), g11 = simd::gather(g + nodes + 1, k, 1);
      return (1.0 - s) * ((1.0 - t) * g00 + t * g01) + s * ((1.0 - t) * g10 + t * g11);
    }
  }
  /// [-] mu_p at rest.
  template <class T>
  GRANRHEO_INLINE T mu(const T& fn) const { return mu(fn, T(0.0)); }

  const std::vector<double>& forces() const { return forces_; }  ///< [N]
  const std::vector<double>& speeds() const { return speeds_; }  ///< [m/s]

 private:
  static void check_axis(const std::vector<double>& x, const std::string& key, const std::string& unit) {
    require(x.size() >= 2, key + " entries", x.size(), ">= 2");
    for (std::size_t k = 0; k < x.size(); ++k) {
      require(std::isfinite(x[k]) && x[k] >= 0.0, key + "[" + std::to_string(k) + "]", x[k], ">= 0 " + unit + ", finite");
      if (k > 0) require(x[k] > x[k - 1], key + "[" + std::to_string(k) + "]", x[k], "strictly increasing");
    }
  }

  std::vector<double> forces_, speeds_;
  std::vector<std::vector<double>> mu_;
  std::vector<double> grid_;  // nodes x nodes, row-major in force (cell indices stop one short of the last node)
  double f_max_ = 1.0, v_max_ = 1.0;
};

}  // namespace granrheo::contact
