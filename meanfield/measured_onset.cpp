#include "meanfield/measured_onset.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>

#include "core/errors.hpp"

namespace granrheo::meanfield {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct Pair {
  double slope = std::numeric_limits<double>::infinity(), error = 0.0, stress = 0.0, rate = 0.0;
};

/// The smallest slope over neighbours points[first], points[first + stride], ...
Pair smallest(const std::vector<FlowCurveSample>& p, std::size_t first, std::size_t stride) {
  Pair best;
  for (std::size_t k = first; k + stride < p.size(); k += stride) {
    const auto &a = p[k], &b = p[k + stride];
    const double dlr = std::log(b.rate / a.rate), dls = std::log(b.stress / a.stress);
    const double sr = std::hypot(a.rate_error / a.rate, b.rate_error / b.rate);
    const double ss = std::hypot(a.stress_error / a.stress, b.stress_error / b.stress);
    const double g = dlr / dls;
    if (g < best.slope) best = {g, std::hypot(sr, g * ss) / std::abs(dls), std::sqrt(a.stress * b.stress), std::sqrt(a.rate * b.rate)};
  }
  return best;
}

/// Weighted cubic fit of ln rate against u = ln stress - mean: the smallest derivative over
/// the measured u, its error (the gradient of the derivative in the parameters through the
/// covariance, scaled by chi^2/dof > 1), where, and chi^2/dof.
void cubic_slope(const std::vector<FlowCurveSample>& p, CurveSlope& s) {
  const int n = static_cast<int>(p.size());
  double mean = 0.0;
  for (const auto& q : p) mean += std::log(q.stress) / n;
  Eigen::MatrixXd a(n, 4);
  Eigen::VectorXd y(n);
  double slope_guess = 0.5;
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < n; ++k) {
      const double u = std::log(p[k].stress) - mean;
      const double var = std::pow(p[k].rate_error / p[k].rate, 2) + std::pow(slope_guess * p[k].stress_error / p[k].stress, 2);
      const double sigma = var > 0.0 ? std::sqrt(var) : 1.0;
      a.row(k) << 1.0 / sigma, u / sigma, u * u / sigma, u * u * u / sigma;
      y[k] = std::log(p[k].rate) / sigma;
    }
    const Eigen::Vector4d c = a.colPivHouseholderQr().solve(y);
    const Eigen::Matrix4d cov = (a.transpose() * a).inverse();
    const double chi2 = (a * c - y).squaredNorm();
    const double scale = n > 4 ? std::max(1.0, chi2 / (n - 4)) : 1.0;
    const double u_lo = std::log(p.front().stress) - mean, u_hi = std::log(p.back().stress) - mean;
    std::vector<double> candidates{u_lo, u_hi};
    if (c[3] != 0.0) {
      const double stationary = -c[2] / (3.0 * c[3]);
      if (stationary > u_lo && stationary < u_hi) candidates.push_back(stationary);
    }
    double best = std::numeric_limits<double>::infinity(), at = u_lo;
    for (double u : candidates) {
      const double d = c[1] + 2.0 * c[2] * u + 3.0 * c[3] * u * u;
      if (d < best) best = d, at = u;
    }
    const Eigen::Vector4d g(0.0, 1.0, 2.0 * at, 3.0 * at * at);
    s.fitted_slope = best;
    s.fitted_slope_error = std::sqrt(std::max(0.0, scale * g.dot(cov * g)));
    s.fitted_at_stress = std::exp(at + mean);
    s.fit_chi2_dof = n > 4 ? chi2 / (n - 4) : 0.0;
    slope_guess = std::max(0.0, c[1]);  // the stresses' errors enter through the curve's slope
  }
}

/// The weighted straight line g = intercept + slope phi through curves `use` (phi errors
/// folded in by the slope, two passes), its covariance scaled by chi^2/dof where above 1.
struct Line {
  double intercept = 0.0, slope = 0.0, caa = 0.0, cbb = 0.0, cab = 0.0;
};

Line weighted_line(const std::vector<MeasuredCurve>& curves, const std::vector<double>& g, const std::vector<double>& ge,
                   const std::vector<std::size_t>& use) {
  Line l;
  const auto variance = [&](std::size_t k) {
    return ge[k] * ge[k] + std::pow(l.slope * curves[k].volume_fraction_error, 2);
  };
  for (int pass = 0; pass < 2; ++pass) {
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (auto k : use) {
      const double x = curves[k].volume_fraction, v = variance(k), w = v > 0.0 ? 1.0 / v : 1.0;
      sw += w, sx += w * x, sy += w * g[k], sxx += w * x * x, sxy += w * x * g[k];
    }
    const double det = sw * sxx - sx * sx;
    if (!(std::abs(det) > 0.0)) return {nan, nan, 0, 0, 0};
    const double b = (sw * sxy - sx * sy) / det, a = (sy * sxx - sx * sxy) / det;
    l = {a, b, sxx / det, sw / det, -sx / det};
  }
  double chi2 = 0.0;
  for (auto k : use) {
    const double r = g[k] - l.intercept - l.slope * curves[k].volume_fraction, v = variance(k);
    chi2 += v > 0.0 ? r * r / v : r * r;
  }
  const int dof = static_cast<int>(use.size()) - 2;
  const double scale = dof > 0 ? std::max(1.0, chi2 / dof) : 1.0;
  l.caa *= scale, l.cbb *= scale, l.cab *= scale;
  return l;
}

}  // namespace

CurveSlope curve_slope(const MeasuredCurve& curve) {
  std::vector<FlowCurveSample> p = curve.points;
  require(p.size() >= 3, "points of curve " + curve.label, p.size(), ">= 3 (the coarse slope needs 2 steps)");
  const bool by_stress = curve.imposed == ImposedQuantity::stress;
  const auto imposed = [&](const FlowCurveSample& s) { return by_stress ? s.stress : s.rate; };
  std::sort(p.begin(), p.end(), [&](const auto& a, const auto& b) { return imposed(a) < imposed(b); });
  for (std::size_t k = 0; k < p.size(); ++k) {
    require(p[k].rate > 0.0 && std::isfinite(p[k].rate), "rate of curve " + curve.label, p[k].rate, "> 0");
    require(p[k].stress > 0.0 && std::isfinite(p[k].stress), "stress of curve " + curve.label, p[k].stress, "> 0");
    if (k)
      require(imposed(p[k]) > imposed(p[k - 1]), std::string(by_stress ? "imposed stress" : "imposed rate") + " of curve " +
                  curve.label, imposed(p[k]), "different from every other point's");
  }
  CurveSlope s;
  s.step = std::log(imposed(p.back()) / imposed(p.front())) / static_cast<double>(p.size() - 1);
  const Pair fine = smallest(p, 0, 1);
  Pair coarse = smallest(p, 0, 2);
  if (p.size() >= 4) coarse = std::min(coarse, smallest(p, 1, 2), [](const Pair& a, const Pair& b) { return a.slope < b.slope; });
  s.slope = fine.slope, s.slope_error = fine.error, s.at_stress = fine.stress, s.at_rate = fine.rate;
  s.coarse_slope = coarse.slope;
  s.fitted_slope = s.fitted_slope_error = s.fitted_at_stress = s.fit_chi2_dof = nan;
  if (by_stress && p.size() >= 6) cubic_slope(p, s);
  return s;
}

MeasuredOnset measured_onset(const std::vector<MeasuredCurve>& curves, double significance, double half_width,
                             SlopeEstimate estimate) {
  MeasuredOnset o;
  o.highest_monotone = nan, o.lowest_dst = nan;
  o.estimate = estimate;
  for (const auto& c : curves) {
    o.curves.push_back(curve_slope(c));
    const auto& s = o.curves.back();
    const bool fitted = estimate == SlopeEstimate::cubic_fit;
    if (fitted && std::isnan(s.fitted_slope))
      require(false, "points of curve " + c.label, c.points.size(), ">= 6 at imposed stress for the cubic fit's slope");
    o.g.push_back(fitted ? s.fitted_slope : s.slope);
    o.g_error.push_back(fitted ? s.fitted_slope_error : s.slope_error);
    const double g = o.g.back(), ge = o.g_error.back();
    const double phi = c.volume_fraction;
    if (g > significance * ge) {
      ++o.monotone;
      if (!(phi <= o.highest_monotone)) o.highest_monotone = phi;
    } else if (g < -significance * ge) {
      ++o.dst;
      if (!(phi >= o.lowest_dst)) o.lowest_dst = phi;
    } else {
      ++o.undecided;
    }
  }
  // The curves near the sign change: within `half_width` in phi of the bracket's midpoint,
  // or, without a bracket, of the root of the line through all curves.
  std::vector<std::size_t> all(curves.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  double centre = nan;
  if (!std::isnan(o.highest_monotone) && !std::isnan(o.lowest_dst)) {
    centre = 0.5 * (o.highest_monotone + o.lowest_dst);
  } else {
    const Line l = weighted_line(curves, o.g, o.g_error, all);
    if (l.slope < 0.0) centre = -l.intercept / l.slope;
  }
  std::vector<std::size_t> order;
  if (!std::isnan(centre))
    for (auto k : all)
      if (std::abs(curves[k].volume_fraction - centre) <= half_width) order.push_back(k);
  std::vector<double> phis;
  for (auto k : order) phis.push_back(curves[k].volume_fraction);
  std::sort(phis.begin(), phis.end());
  if (std::unique(phis.begin(), phis.end()) - phis.begin() < 2) order = all;
  phis.clear();
  for (auto k : order) phis.push_back(curves[k].volume_fraction);
  std::sort(phis.begin(), phis.end());
  require(std::unique(phis.begin(), phis.end()) - phis.begin() >= 2, "curves", order.size(),
          "at 2 or more different phi (the onset is the root of a line through their slopes)");
  const Line l = weighted_line(curves, o.g, o.g_error, order);
  o.intercept = l.intercept, o.slope = l.slope, o.line_curves = static_cast<int>(order.size());
  if (!(l.slope < 0.0)) {
    o.volume_fraction = nan;  // g does not fall with phi: no onset to locate
    return o;
  }
  o.volume_fraction = -l.intercept / l.slope;
  const double da = -1.0 / l.slope, db = l.intercept / (l.slope * l.slope);  // of phi* = -a/b
  o.error = std::sqrt(std::max(0.0, da * da * l.caa + db * db * l.cbb + 2.0 * da * db * l.cab));
  // g(phi) bends (steeper above the onset than below): with 5 or more different phi a
  // weighted parabola follows it, and its root nearest the line's is the onset.
  if (std::unique(phis.begin(), phis.end()) - phis.begin() >= 5) {
    const double x0 = o.volume_fraction;
    Eigen::MatrixXd a(order.size(), 3);
    Eigen::VectorXd y(order.size());
    for (std::size_t r = 0; r < order.size(); ++r) {
      const std::size_t k = order[r];
      const double x = curves[k].volume_fraction - x0;
      const double v = o.g_error[k] * o.g_error[k] + std::pow(l.slope * curves[k].volume_fraction_error, 2);
      const double sigma = v > 0.0 ? std::sqrt(v) : 1.0;
      a.row(static_cast<Eigen::Index>(r)) << 1.0 / sigma, x / sigma, x * x / sigma;
      y[static_cast<Eigen::Index>(r)] = o.g[k] / sigma;
    }
    const Eigen::Vector3d c = a.colPivHouseholderQr().solve(y);
    const Eigen::Matrix3d cov = (a.transpose() * a).inverse();
    const int dof = static_cast<int>(order.size()) - 3;
    const double scale = dof > 0 ? std::max(1.0, (a * c - y).squaredNorm() / dof) : 1.0;
    // Roots of c0 + c1 x + c2 x^2, the one nearest x = 0 (the line's root) where g falls.
    double root = nan;
    if (std::abs(c[2]) < 1e-12 * std::abs(c[1])) {
      root = -c[0] / c[1];
    } else {
      const double disc = c[1] * c[1] - 4.0 * c[2] * c[0];
      if (disc >= 0.0) {
        const double r1 = (-c[1] + std::sqrt(disc)) / (2.0 * c[2]), r2 = (-c[1] - std::sqrt(disc)) / (2.0 * c[2]);
        root = std::abs(r1) < std::abs(r2) ? r1 : r2;
      }
    }
    const double derivative = c[1] + 2.0 * c[2] * root;
    if (std::isfinite(root) && derivative < 0.0 && std::abs(root) <= half_width) {
      const Eigen::Vector3d grad = -Eigen::Vector3d(1.0, root, root * root) / derivative;
      o.volume_fraction = x0 + root;
      o.error = std::sqrt(std::max(0.0, scale * grad.dot(cov * grad)));
      o.parabola = true;
    }
  }
  return o;
}

}  // namespace granrheo::meanfield
