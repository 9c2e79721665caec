#include "contact/restitution.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace granrheo::contact {

namespace {
// Right-hand side of x'' = -x^{3/2} - alpha x^{1/4} x' (x clamped at 0 inside a stage).
struct Rhs {
  double alpha;
  void operator()(double x, double v, double& dx, double& dv) const {
    const double xp = x > 0.0 ? x : 0.0;
    const double q = std::sqrt(std::sqrt(xp));  // x^{1/4}
    dx = v;
    dv = -xp * std::sqrt(xp) - alpha * q * v;
  }
};
}  // namespace

HertzTsujiCollision integrate_hertz_tsuji_collision(double alpha) {
  const Rhs f{alpha};
  const double h = 1e-4;  // undamped collision lasts 2.94 time units
  double x = 0.0, v = 1.0;
  double abs_impulse = 0.0;  // integral of |x''| (trapezoid per step)
  for (int step = 0; step < 10'000'000; ++step) {
    double k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
    f(x, v, k1x, k1v);
    f(x + 0.5 * h * k1x, v + 0.5 * h * k1v, k2x, k2v);
    f(x + 0.5 * h * k2x, v + 0.5 * h * k2v, k3x, k3v);
    f(x + h * k3x, v + h * k3v, k4x, k4v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    double dx1, a1;
    f(xn, vn, dx1, a1);
    if (step > 0 && xn <= 0.0) {
      // Cubic Hermite interpolation of x(s) on the step, root by bisection, then v there.
      double lo = 0.0, hi = 1.0;
      auto xs = [&](double s) {
        const double s2 = s * s, s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * x + (s3 - 2 * s2 + s) * h * v + (-2 * s3 + 3 * s2) * xn +
               (s3 - s2) * h * vn;
      };
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (xs(mid) > 0.0 ? lo : hi) = mid;
      }
      const double s = 0.5 * (lo + hi);
      const double s2 = s * s;
      const double vs = ((6 * s2 - 6 * s) * x + (3 * s2 - 4 * s + 1) * h * v +
                         (-6 * s2 + 6 * s) * xn + (3 * s2 - 2 * s) * h * vn) / h;
      // The last partial step: the force there is the damping part only (x -> 0), small.
      abs_impulse += 0.5 * s * h * (std::abs(k1v) + std::abs(a1));
      return {-vs, abs_impulse / (1.0 - vs)};
    }
    abs_impulse += 0.5 * h * (std::abs(k1v) + std::abs(a1));
    x = xn;
    v = vn;
  }
  return {0.0, 1.0};  // never separates (over-damped beyond any practical alpha)
}

double restitution_from_damping_factor(double alpha) {
  return integrate_hertz_tsuji_collision(alpha).restitution;
}

double coulomb_budget_factor(double e) {
  if (e == 1.0) return 1.0;
  return integrate_hertz_tsuji_collision(damping_factor_from_restitution(e)).abs_impulse_ratio;
}

double damping_factor_from_restitution(double e) {
  require(e > 0.0 && e <= 1.0, "restitution", e, "in (0, 1]");
  if (e == 1.0) return 0.0;
  // e(alpha) decreases monotonically; bracket then bisect.
  double lo = 0.0, hi = 1.0;
  while (restitution_from_damping_factor(hi) > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e3) throw InputError("restitution = " + std::to_string(e) +
                                   " is too small to be reached by viscous damping: allowed >= 1e-4");
  }
  for (int it = 0; it < 50 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_from_damping_factor(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double damping_factor_closed_form(double e) {
  require(e > 0.0 && e <= 1.0, "restitution", e, "in (0, 1]");
  const double l = std::log(e);
  return -std::sqrt(5.0) * l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

}  // namespace granrheo::contact

namespace granrheo::contact {

double lammps_tsuji_restitution_input(double restitution) {
  const double alpha = damping_factor_from_restitution(restitution);
  auto marshall = [](double e) {
    return 1.2728 + e * (-4.2783 + e * (11.087 + e * (-22.348 + e * (27.467 + e * (-18.022 + e * 4.8218)))));
  };
  // The polynomial falls monotonically from 1.2728 at 0 to ~0 at 1: bisect.
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (marshall(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace granrheo::contact
