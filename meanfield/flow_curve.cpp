#include "meanfield/flow_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.hpp"
#include "meanfield/bracketed_root.hpp"
#include "meanfield/number_text.hpp"

namespace granrheo::meanfield {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double slope_step = 1e-4;  // central difference in s: truncation ~1e-8, noise ~1e-12
constexpr double s_limit = 200.0;    // |ln(F*/(P d^2))| never explored beyond

/// Boundary between s_in (a state exists) and s_out (none), by bisection.
double existence_boundary(const VolumeImposedModel& model, double s_in, double s_out) {
  for (int k = 0; k < 80 && std::abs(s_in - s_out) > 1e-13 * (1.0 + std::abs(s_in)); ++k) {
    const double mid = 0.5 * (s_in + s_out);
    (model.state(mid) ? s_in : s_out) = mid;
  }
  return s_in;
}

FlowPoint point_at(const VolumeImposedModel& model, double s, const FlowState& state) {
  FlowPoint p;
  static_cast<FlowState&>(p) = state;
  p.log_rate_slope = model.log_rate_slope(s);
  p.stable = !(p.log_rate_slope > 0.0);
  return p;
}

double log_force_ratio(const FlowState& s) { return std::log(s.force_ratio); }

}  // namespace

double VolumeImposedModel::log_rate_slope(double s) const {
  const auto up = state(s + slope_step), down = state(s - slope_step);
  if (!up || !down || !(up->shear_rate > 0.0) || !(down->shear_rate > 0.0)) return nan;
  return (std::log(up->shear_rate) - std::log(down->shear_rate)) / (2.0 * slope_step);
}

FlowCurve trace_flow_curve(const VolumeImposedModel& model, const FlowCurveOptions& o) {
  require(o.shear_rate_min > 0.0, "shear_rate_min", o.shear_rate_min, "> 0");
  require(o.shear_rate_max > o.shear_rate_min, "shear_rate_max", o.shear_rate_max,
          "> shear_rate_min (" + detail::number_text(o.shear_rate_min) + ")");
  require(o.points >= 2, "points", o.points, ">= 2");
  require(o.fold_resolution > 0.0 && o.fold_resolution <= 0.5, "fold_resolution",
          o.fold_resolution, "in (0, 0.5]");
  FlowCurve curve;
  curve.volume_fraction = model.volume_fraction();

  // Some pressure at which the material flows.
  std::optional<double> start;
  for (double step = 0.0; step <= 60.0 && !start; step += 0.5)
    for (double s : {step, -step})
      if (!start && model.state(s)) start = s;
  if (!start) {
    curve.note = "no flowing state at any pressure (F*/(P d^2) from 1e-26 to 1e26): phi = " +
                 detail::number_text(curve.volume_fraction) + " is jammed at every shear rate";
    return curve;
  }
  // March to low pressure (large s) until Gamma is below the scan range, and to high pressure
  // until it is above or the flowing states end (jamming). The scan range covers the output
  // range and at least 1e-4 <= Gamma <= 1e4, so folds outside the output range still count.
  const double scan_rate_min = std::min(o.shear_rate_min, 1e-4);
  const double scan_rate_max = std::max(o.shear_rate_max, 1e4);
  double s_max = *start, s_min = *start;
  while (s_max < s_limit) {
    const auto st = model.state(s_max + 2.0);
    if (!st) {
      s_max = existence_boundary(model, s_max, s_max + 2.0);
      break;
    }
    s_max += 2.0;
    if (st->shear_rate < scan_rate_min) break;
  }
  while (s_min > -s_limit) {
    const auto st = model.state(s_min - 2.0);
    if (!st) {
      s_min = existence_boundary(model, s_min, s_min - 2.0);
      curve.jamming_pressure = std::exp(-s_min);
      break;
    }
    s_min -= 2.0;
    if (st->shear_rate > scan_rate_max) break;
  }
  curve.log_force_ratio_min = s_min;
  curve.log_force_ratio_max = s_max;

  // Folds: sign changes of d ln Gamma/ds on a fine scan, refined by a bracketed root.
  const int scan = std::max(2, static_cast<int>(std::ceil((s_max - s_min) / o.fold_resolution)) + 1);
  const double ds = (s_max - s_min) / (scan - 1);
  std::vector<double> s_scan(scan), slope(scan);
  double s_out_min = s_max, s_out_max = s_min;  // s hull of the scan points in the output range
  for (int k = 0; k < scan; ++k) {
    s_scan[k] = s_max - ds * k;
    slope[k] = model.log_rate_slope(s_scan[k]);
    const auto st = model.state(s_scan[k]);
    if (st && st->shear_rate >= o.shear_rate_min && st->shear_rate <= o.shear_rate_max) {
      s_out_min = std::min(s_out_min, std::max(s_min, s_scan[k] - ds));
      s_out_max = std::max(s_out_max, std::min(s_max, s_scan[k] + ds));
    }
  }
  auto D = [&](double s) { return model.log_rate_slope(s); };
  for (int k = 0; k + 1 < scan; ++k) {
    if (!std::isfinite(slope[k]) || !std::isfinite(slope[k + 1])) continue;
    if ((slope[k] > 0.0) == (slope[k + 1] > 0.0)) continue;
    const double s = detail::bracketed_root(D, s_scan[k + 1], s_scan[k], slope[k + 1], slope[k], 40);
    if (const auto st = model.state(s)) {
      FlowPoint f = point_at(model, s, *st);
      f.fold = true;
      f.stable = false;
      curve.folds.push_back(f);
    }
  }

  if (s_out_max >= s_out_min) {
    for (int k = 0; k < o.points; ++k) {
      const double s = s_out_max - (s_out_max - s_out_min) * k / (o.points - 1);
      const auto st = model.state(s);
      if (!st || st->shear_rate < o.shear_rate_min || st->shear_rate > o.shear_rate_max) continue;
      curve.points.push_back(point_at(model, s, *st));
    }
  }
  for (const auto& f : curve.folds)
    if (f.shear_rate >= o.shear_rate_min && f.shear_rate <= o.shear_rate_max)
      curve.points.push_back(f);
  std::sort(curve.points.begin(), curve.points.end(),
            [](const FlowPoint& a, const FlowPoint& b) { return a.force_ratio > b.force_ratio; });
  for (std::size_t i = 0; i < curve.folds.size(); ++i) curve.folds[i].branch = static_cast<int>(i);
  for (auto& p : curve.points) {
    p.branch = 0;
    for (const auto& f : curve.folds)
      if (f.force_ratio > p.force_ratio) ++p.branch;  // fold i ends branch i
  }
  curve.branches = curve.points.empty() && curve.folds.empty() ? 0 : static_cast<int>(curve.folds.size()) + 1;
  if (curve.points.empty())
    curve.note = "no flowing state with Gamma in [" + detail::number_text(o.shear_rate_min) + ", " +
                 detail::number_text(o.shear_rate_max) + "]";
  return curve;
}

std::optional<ShearThickeningJump> shear_thickening_jump(const VolumeImposedModel& model,
                                                         const FlowCurve& curve) {
  if (curve.folds.empty()) return std::nullopt;
  const FlowPoint& up = curve.folds.front();
  ShearThickeningJump jump;
  jump.shear_rate_up = up.shear_rate;
  jump.pressure_before = up.pressure;
  // ln Gamma(s) - ln Gamma_target on [s_a, s_b], where a root is bracketed.
  auto state_at_rate = [&](double target, double s_a, double s_b) -> std::optional<FlowState> {
    auto g = [&](double s) {
      const auto st = model.state(s);
      return st ? std::log(st->shear_rate / target) : nan;
    };
    const double ga = g(s_a), gb = g(s_b);
    if (!std::isfinite(ga) || !std::isfinite(gb) || (ga > 0.0) == (gb > 0.0)) return std::nullopt;
    return model.state(detail::bracketed_root(g, s_a, s_b, ga, gb, 45));
  };
  if (curve.folds.size() >= 2) {
    const FlowPoint& down = curve.folds[1];
    const double s_end = curve.folds.size() >= 3 ? log_force_ratio(curve.folds[2])
                                                 : curve.log_force_ratio_min;
    // The upper branch may not reach Gamma_c inside the scanned range: extend it.
    double s_far = s_end;
    if (curve.folds.size() < 3 && !curve.jamming_pressure) {
      for (int k = 0; k < 40; ++k) {
        const auto st = model.state(s_far);
        if (!st || st->shear_rate > up.shear_rate) break;
        s_far -= 2.0;
      }
    }
    if (const auto after = state_at_rate(up.shear_rate, s_far, log_force_ratio(down)))
      jump.pressure_after = after->pressure;
    jump.shear_rate_down = down.shear_rate;
    jump.pressure_down_before = down.pressure;
    double s_low = curve.log_force_ratio_max;
    for (int k = 0; k < 40; ++k) {
      const auto st = model.state(s_low);
      if (!st || st->shear_rate < down.shear_rate) break;
      s_low += 2.0;
    }
    if (const auto below = state_at_rate(down.shear_rate, log_force_ratio(up), s_low))
      jump.pressure_down_after = below->pressure;
  }
  return jump;
}

}  // namespace granrheo::meanfield
