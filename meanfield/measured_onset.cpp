#include "meanfield/measured_onset.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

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
  return s;
}

MeasuredOnset measured_onset(const std::vector<MeasuredCurve>& curves, double significance, int window) {
  MeasuredOnset o;
  o.highest_monotone = nan, o.lowest_dst = nan;
  for (const auto& c : curves) {
    o.curves.push_back(curve_slope(c));
    const auto& s = o.curves.back();
    const double phi = c.volume_fraction;
    if (s.slope > significance * s.slope_error) {
      ++o.monotone;
      if (!(phi <= o.highest_monotone)) o.highest_monotone = phi;
    } else if (s.slope < -significance * s.slope_error) {
      ++o.dst;
      if (!(phi >= o.lowest_dst)) o.lowest_dst = phi;
    } else {
      ++o.undecided;
    }
  }
  // The curves nearest the sign change: around the midpoint of the bracket, or of the phi
  // range's end where g keeps one sign.
  double centre = 0.0;
  if (!std::isnan(o.highest_monotone) && !std::isnan(o.lowest_dst)) centre = 0.5 * (o.highest_monotone + o.lowest_dst);
  else if (!std::isnan(o.highest_monotone)) centre = o.highest_monotone;
  else if (!std::isnan(o.lowest_dst)) centre = o.lowest_dst;
  else centre = curves.empty() ? 0.0 : curves.front().volume_fraction;
  std::vector<std::size_t> order(curves.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
    return std::abs(curves[a].volume_fraction - centre) < std::abs(curves[b].volume_fraction - centre);
  });
  order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(std::max(2, window))));
  std::vector<double> phis;
  for (auto k : order) phis.push_back(curves[k].volume_fraction);
  std::sort(phis.begin(), phis.end());
  require(std::unique(phis.begin(), phis.end()) - phis.begin() >= 2, "curves near the onset", order.size(),
          "at 2 or more different phi (the onset is the root of a line through their slopes)");
  // Weighted straight line g = a + b phi; the phi errors enter as b sigma_phi (two passes).
  double a = 0.0, b = 0.0, caa = 0.0, cbb = 0.0, cab = 0.0;
  const auto variance = [&](std::size_t k) {
    return std::pow(o.curves[k].slope_error, 2) + std::pow(b * curves[k].volume_fraction_error, 2);
  };
  for (int pass = 0; pass < 2; ++pass) {
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (auto k : order) {
      const double x = curves[k].volume_fraction, y = o.curves[k].slope, v = variance(k);
      const double w = v > 0.0 ? 1.0 / v : 1.0;
      sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
    }
    const double det = sw * sxx - sx * sx;
    b = (sw * sxy - sx * sy) / det;
    a = (sy * sxx - sx * sxy) / det;
    caa = sxx / det, cbb = sw / det, cab = -sx / det;
  }
  double chi2 = 0.0;
  for (auto k : order) {
    const double r = o.curves[k].slope - a - b * curves[k].volume_fraction, v = variance(k);
    chi2 += v > 0.0 ? r * r / v : r * r;
  }
  const int dof = static_cast<int>(order.size()) - 2;
  const double scale = dof > 0 ? std::max(1.0, chi2 / dof) : 1.0;
  o.intercept = a, o.slope = b, o.line_curves = static_cast<int>(order.size());
  if (!(b < 0.0)) {
    o.volume_fraction = nan;  // g does not fall with phi: no onset to locate
    return o;
  }
  o.volume_fraction = -a / b;
  const double da = -1.0 / b, db = a / (b * b);  // d phi*/da, d phi*/db of phi* = -a/b
  o.error = std::sqrt(std::max(0.0, scale * (da * da * caa + db * db * cbb + 2.0 * da * db * cab)));
  return o;
}

}  // namespace granrheo::meanfield
