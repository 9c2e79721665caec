// Beyond the paper: the unstable middle branch of the S-shaped flow curve. At imposed volume
// above phi_DST, rate-imposed sweeps jump between the low- and high-friction branches (with
// hysteresis), and the shear-weakening branch between them "is not accessible" (seed paper
// Sec. V). Imposing the shear stress instead (drive.shear_stress: the top plate's speed follows
// its own ODE) reaches it. Stage "rate": up- and down-sweeps of the shear rate (chained);
// from their jumps, the stresses of the two folds; then a sweep of the imposed stress across
// them, beside the soft mean-field S-curve (Eq. 9 with mu~_p, meanfield module) at the
// points' measured bulk phi.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "apps/figures/figures.hpp"
#include "apps/sweep/point_files.hpp"
#include "contact/friction_laws.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/soft_particles.hpp"

namespace granrheo::apps {
namespace {

struct SCurveRanges {
  double global_phi;                 ///< [-] imposed global phi (bulk phi is measured)
  std::vector<double> rates;         ///< [1/s] of the rate-imposed sweeps
  double fresh_strain, chained_strain, stress_strain;
  int below, middle, above;          ///< stress points below the lower fold, between, above the upper
  double default_tau_a, default_tau_b, default_rate_a;  ///< [Pa], [Pa], [1/s] before the rate stage exists
  /// [-] the mean field is also drawn at the bulk phi plus this: the paper's phi_c(mu_p = 0.7)
  /// (0.5877, Fig. 4 fit) minus the 10 d cell's (0.5791 +- 0.0009, fig4 quick), which moves this
  /// cell's whole S-curve window down in phi (fig3 quick); 0: not measured for the cell.
  double mean_field_phi_shift;
};

constexpr double force_over_modulus = 1e-5;  // F*/(E d^2), as Fig. 3c

SCurveRanges ranges_of(FigurePreset p) {
  switch (p) {
    case FigurePreset::smoke: return {0.50, {10.0, 40.0}, 1.5, 1.0, 1.5, 1, 1, 1, 1.0, 10.0, 10.0, 0.0086};
    // Global 0.560: bulk ~0.576 in the 10 d cell, above this cell's crossover to DST (~0.567,
    // fig3) and below where its mu_p = 0.7 grains jam (phi_c = 0.579, fig4), so the upper branch
    // still flows: at global 0.567 (bulk 0.583) every rate from 6 1/s up went to a jammed,
    // elastic upper branch (tau ~ 1500 Pa), and imposed stresses between the branches jam.
    case FigurePreset::quick:
      return {0.560, {4.0, 5.5, 7.0, 8.5, 10.0, 12.0, 14.5, 17.5, 21.0, 25.0}, 12.0, 6.0, 12.0, 2, 6, 2, 3.0, 480.0, 9.0, 0.0086};
    case FigurePreset::paper:  // the 20 d cell's bulk phi is closer to its global one
      return {0.570, {2.0, 3.0, 4.5, 6.0, 7.5, 9.0, 11.0, 13.5, 16.5, 20.0, 25.0, 33.0}, 20.0, 8.0, 20.0, 2, 8, 2, 1.0,
              60.0, 8.0, 0.0};
  }
  return {};
}

std::string base_of(FigurePreset p) {
  return base_scene_toml(p) + "# volume-imposed, tanh law: the points below replace drive and friction\n";
}

std::string tanh_friction() {
  std::ostringstream s;
  s << "{law = \"tanh\", mu1 = 0.2, mu2 = 0.7, critical_force_ed2 = " << force_over_modulus << "}";
  return s.str();
}

/// TOML text inside a TOML string: quotes escaped.
std::string escaped(const std::string& toml) {
  std::string out;
  for (char c : toml) out += c == '"' ? std::string("\\\"") : std::string(1, c);
  return out;
}

struct RatePoint {
  double rate, rate_error, tau, tau_error, rescaled, rescaled_error, bulk_phi;
  std::string direction;  ///< "up" | "down" | "" (stress-imposed)
  double imposed_tau = 0.0;
};

std::vector<RatePoint> read_points(const SweepSpec& spec) {
  std::vector<RatePoint> out;
  for (const auto& r : finished_points(spec)) {
    RatePoint q{r.value("shear_rate"), r.error("shear_rate"), r.value("shear_stress"), r.error("shear_stress"),
                r.value("pressure_rescaled"), r.error("pressure_rescaled"), r.value("volume_fraction"),
                r.point->direction};
    if (r.scene.drive.stress_imposed()) q.imposed_tau = r.scene.drive.rate_value;
    out.push_back(q);
  }
  return out;
}

/// The folds as the rate-imposed sweeps see them: the up-sweep leaves the lower branch after
/// (rate_a, tau_a), its largest rise of P/(rho d^2 gdot^2) between neighbouring rates; the
/// down-sweep leaves the upper branch after (rate_b, tau_b), its largest fall.
struct Folds {
  bool up_jump = false, down_jump = false;
  double rate_a = 0, tau_a = 0, rate_a_after = 0, up_ratio = 1;
  double rate_b = 0, tau_b = 0, rate_b_after = 0, down_ratio = 1;
  std::vector<RatePoint> lower, upper;  ///< branch points by rate
};

std::vector<RatePoint> by_rate(const std::vector<RatePoint>& all, const std::string& direction) {
  std::vector<RatePoint> q;
  for (const auto& p : all)
    if (p.direction == direction) q.push_back(p);
  std::sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.rate < b.rate; });
  return q;
}

Folds find_folds(const std::vector<RatePoint>& rate_points) {
  Folds f;
  const auto up = by_rate(rate_points, "up"), down = by_rate(rate_points, "down");
  std::size_t at = up.size();
  for (std::size_t k = 0; k + 1 < up.size(); ++k)
    if (up[k + 1].rescaled / up[k].rescaled > f.up_ratio) f.up_ratio = up[k + 1].rescaled / up[k].rescaled, at = k;
  f.up_jump = f.up_ratio >= 3.0;
  if (f.up_jump) {
    f.rate_a = up[at].rate, f.tau_a = up[at].tau, f.rate_a_after = up[at + 1].rate;
    f.lower.assign(up.begin(), up.begin() + static_cast<long>(at) + 1);
    f.upper.assign(up.begin() + static_cast<long>(at) + 1, up.end());
  }
  std::size_t fall = down.size();
  for (std::size_t k = 0; k + 1 < down.size(); ++k)
    if (down[k + 1].rescaled / down[k].rescaled > f.down_ratio) f.down_ratio = down[k + 1].rescaled / down[k].rescaled, fall = k;
  f.down_jump = f.down_ratio >= 3.0;
  // The upper branch's lowest-stress point of the down-sweep: after its fall, or its lowest
  // rate when it never falls within the rates run.
  const std::size_t first_upper = f.down_jump ? fall + 1 : 0;
  if (first_upper < down.size() && f.up_jump) {
    f.rate_b = down[first_upper].rate, f.tau_b = down[first_upper].tau;
    f.rate_b_after = f.down_jump ? down[fall].rate : 0.0;
    for (std::size_t k = first_upper; k < down.size(); ++k) f.upper.push_back(down[k]);
    for (std::size_t k = 0; k < first_upper; ++k) f.lower.push_back(down[k]);
  }
  const auto rate_order = [](const auto& a, const auto& b) { return a.rate < b.rate; };
  std::sort(f.lower.begin(), f.lower.end(), rate_order);
  std::sort(f.upper.begin(), f.upper.end(), rate_order);
  return f;
}

/// The stress range of the middle branch: between the folds' stresses when the S is resolved
/// (tau_a < tau_b), else between tau_a and the up-sweep's first upper-branch stress.
std::pair<double, double> middle_range(const Folds& f, const SCurveRanges& r) {
  if (!f.up_jump || f.tau_b <= 0.0) return {r.default_tau_a, r.default_tau_b};
  if (f.tau_a < f.tau_b) return {f.tau_a, f.tau_b};
  double next = f.tau_a * 3.0;
  for (const auto& p : f.upper)
    if (p.direction == "up" && p.rate == f.rate_a_after) next = p.tau;
  return {f.tau_a, std::max(next, 1.5 * f.tau_a)};
}

/// [1/s] a starting rate for an imposed stress: log-linear along lower branch, the middle
/// (fold to fold) and upper branch; Bagnold (gdot ~ tau^1/2) beyond the measured stresses.
double starting_rate(double tau, const Folds& f, const SCurveRanges& r) {
  std::vector<std::pair<double, double>> path;  // (ln tau, ln rate) by stress
  for (const auto& p : f.lower)
    if (p.tau <= f.tau_a && p.tau > 0) path.emplace_back(std::log(p.tau), std::log(p.rate));
  for (const auto& p : f.upper)
    if (p.tau >= f.tau_b && p.tau > 0) path.emplace_back(std::log(p.tau), std::log(p.rate));
  std::sort(path.begin(), path.end());
  if (path.size() < 2) return r.default_rate_a * std::sqrt(tau / r.default_tau_a);
  const double lt = std::log(tau);
  if (lt <= path.front().first) return std::exp(path.front().second + 0.5 * (lt - path.front().first));
  if (lt >= path.back().first) return std::exp(path.back().second + 0.5 * (lt - path.back().first));
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    if (lt <= path[k + 1].first) {
      const double w = (lt - path[k].first) / (path[k + 1].first - path[k].first);
      return std::exp(path[k].second + w * (path[k + 1].second - path[k].second));
    }
  return std::exp(path.back().second);
}

std::vector<double> stress_values(const std::pair<double, double>& mid, const SCurveRanges& r) {
  std::vector<double> taus;
  const double lo = std::log(mid.first), hi = std::log(mid.second);
  for (int k = r.below; k >= 1; --k) taus.push_back(mid.first * std::pow(0.5, k));
  for (int k = 0; k < r.middle; ++k) taus.push_back(std::exp(lo + (hi - lo) * (k + 0.5) / r.middle));
  for (int k = 1; k <= r.above; ++k) taus.push_back(mid.second * std::pow(2.0, k));
  return taus;
}


std::string text(double v, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

FigurePlan s_curve_plan(FigurePreset p, FigureStages& stages) {
  const SCurveRanges r = ranges_of(p);
  std::ostringstream rate;
  rate << std::setprecision(6)
       << "# Rate-imposed up- and down-sweeps at global phi " << r.global_phi << ", tanh law F*/(E d^2) = "
       << force_over_modulus << ".\n"
       << "set = [\"drive={mode=\\\"volume\\\", volume_fraction=" << r.global_phi << ", shear_rate=10.0}\", "
       << "\"friction=" << escaped(tanh_friction())
       << "\", \"run.strain=" << r.fresh_strain << "\"]\n"
       << "[grid]\n\"drive.shear_rate\" = [" << toml_list(r.rates) << "]\n"
       << "[chain]\nkey = \"drive.shear_rate\"\ndirection = \"both\"\nset = [\"run.strain=" << r.chained_strain << "\"]\n";
  const SweepSpec rate_spec = stages.run("rate", {base_of(p), rate.str()});
  const Folds f = find_folds(read_points(rate_spec));
  const auto mid = middle_range(f, r);

  std::ostringstream s;
  s << std::setprecision(6);
  s << "# Imposed shear stress across the folds of the rate-imposed sweeps (stage rate):\n"
    << "# middle branch between tau = " << mid.first << " and " << mid.second << " Pa"
    << (f.up_jump ? "" : " (defaults: the rate stage found no jump)") << "\n"
    << "set = [\"friction=" << escaped(tanh_friction())
    << "\", \"run.strain=" << r.stress_strain << "\"]\n[grid]\ndrive = [";
  bool first = true;
  for (double tau : stress_values(mid, r)) {
    s << (first ? "" : ", ") << "{mode = \"volume\", volume_fraction = " << r.global_phi << ", shear_stress = " << tau
      << ", initial_shear_rate = " << starting_rate(tau, f, r) << "}";
    first = false;
  }
  s << "]\n";
  return {base_of(p), s.str()};
}

FigureData s_curve_build(const SweepSpec& spec, FigurePreset preset, const FigureInputs& inputs) {
  using namespace meanfield;
  const SCurveRanges ranges = ranges_of(preset);
  const std::vector<RatePoint> stress = read_points(spec);
  const SweepSpec rate_spec = load_sweep((std::filesystem::path(spec.output) / "rate" / "sweep.toml").string(),
                                         (std::filesystem::path(spec.output) / "rate").string());
  const std::vector<RatePoint> rate = read_points(rate_spec);
  const Folds f = find_folds(rate);
  const auto mid = middle_range(f, ranges);

  double d = 1e-3, rho = 2500, e = 1e7;
  if (const auto any = finished_points(spec); !any.empty())
    d = any.front().scene.grains.diameter, rho = any.front().scene.grains.density, e = any.front().scene.material.youngs_modulus;
  const double f_star = force_over_modulus * e * d * d;               // [N]
  const double gamma_per_rate = d * d / std::sqrt(f_star / rho);      // Gamma = gdot * this
  const double tau_unit = f_star / (d * d);                           // [Pa] tau d^2/F* = tau / this

  FigureData fig;
  fig.name = "s-curve";
  fig.title = "The unstable branch of the S-curve (" + preset_name(preset) +
              "): imposed volume, tanh law F*/(E d^2) = 1e-5, rate- and stress-imposed";
  fig.question = "Does imposing the shear stress reach the shear-weakening middle branch that rate-imposed sweeps jump "
                 "across, and where does it lie against the mean-field S-curve?";
  fig.cols = 2;
  fig.width = 12.0;
  fig.height = 5.0;
  const int pa = fig.add_panel({.label = "(a)", .row = 0, .col = 0, .xlabel = "$\\dot\\gamma d^2/\\sqrt{F^*/\\rho_p}$",
                                .ylabel = "$P/(\\rho_p d^2 \\dot\\gamma^2)$", .xscale = "log", .yscale = "log"});
  const int pb = fig.add_panel({.label = "(b)", .row = 0, .col = 1, .xlabel = "$\\dot\\gamma d^2/\\sqrt{F^*/\\rho_p}$",
                                .ylabel = "$\\tau d^2/F^*$", .xscale = "log", .yscale = "log"});

  const auto add_points = [&](const std::vector<RatePoint>& q, const std::string& label, const std::string& marker,
                              const std::string& color, bool open) {
    for (int panel : {pa, pb}) {
      Series s{.panel = panel, .label = panel == pa ? label : "", .marker = marker, .color = color, .open = open};
      for (const auto& p : q) {
        s.x.push_back(p.rate * gamma_per_rate);
        s.xerr.push_back(p.rate_error * gamma_per_rate);
        s.y.push_back(panel == pa ? p.rescaled : p.tau / tau_unit);
        s.yerr.push_back(panel == pa ? p.rescaled_error : p.tau_error / tau_unit);
      }
      if (!s.x.empty()) fig.add(s);
    }
  };
  add_points(by_rate(rate, "up"), "rate imposed, up-sweep", "^", "tab:blue", false);
  add_points(by_rate(rate, "down"), "rate imposed, down-sweep", "v", "tab:blue", true);
  std::vector<RatePoint> by_stress = stress;
  std::sort(by_stress.begin(), by_stress.end(), [](const auto& a, const auto& b) { return a.imposed_tau < b.imposed_tau; });
  add_points(by_stress, "stress imposed", "o", "tab:red", false);

  // Bulk phi of the flowing points: the mean field is evaluated there.
  double phi = 0.0;
  int n_phi = 0;
  for (const auto* set : {&rate, &stress})
    for (const auto& p : *set) phi += p.bulk_phi, ++n_phi;
  phi = n_phi ? phi / n_phi : 0.585;
  double phi_lo = 1, phi_hi = 0;
  for (const auto* set : {&rate, &stress})
    for (const auto& p : *set) phi_lo = std::min(phi_lo, p.bulk_phi), phi_hi = std::max(phi_hi, p.bulk_phi);

  std::vector<std::string>& out = fig.findings;
  {
    std::ostringstream o;
    o << std::setprecision(4) << "bulk phi of the " << n_phi << " runs: " << phi << " (" << phi_lo << " to " << phi_hi
      << "), imposed global phi " << ranges.global_phi;
    out.push_back(o.str());
  }
  {
    std::ostringstream o;
    o << std::setprecision(3);
    if (!f.up_jump) {
      o << "rate-imposed: no jump (x3) between neighbouring rates: no fold to cross (phi below phi_DST here?)";
    } else {
      o << "rate-imposed up-sweep: P/(rho d2 gdot2) jumps x" << f.up_ratio << " from " << f.rate_a << " to "
        << f.rate_a_after << " 1/s (lower fold tau_a = " << f.tau_a << " Pa); down-sweep: ";
      if (f.down_jump)
        o << "falls x" << f.down_ratio << " from " << f.rate_b << " to " << f.rate_b_after << " 1/s (upper fold tau_b = "
          << f.tau_b << " Pa)";
      else
        o << "stays on the upper branch down to " << f.rate_b << " 1/s (tau = " << f.tau_b << " Pa; the upper fold is lower)";
      o << ": hysteresis, the middle branch is skipped";
    }
    out.push_back(o.str());
  }
  // Stress-imposed points that stopped flowing (jammed under their stress): named by the run.
  std::vector<double> jammed;
  {
    const PointFiles files(spec.output);
    const std::string key = "drive.shear_stress = ";
    for (const auto& p : spec.points) {
      if (files.status(p.name) != PointStatus::failed) continue;
      const std::string why = files.failure_message(p.name);
      const auto at = why.find(key);
      if (why.find("stopped flowing") != std::string::npos && at != std::string::npos)
        jammed.push_back(std::stod(why.substr(at + key.size())));
    }
    std::sort(jammed.begin(), jammed.end());
  }
  // Stress-imposed points between the folds' stresses: the middle branch.
  std::vector<RatePoint> middle;
  double worst_balance = 0.0, worst_relative = 0.0;
  for (const auto& p : by_stress) {
    worst_balance = std::max(worst_balance, std::abs(p.tau - p.imposed_tau) / std::max(p.tau_error, 1e-300));
    worst_relative = std::max(worst_relative, std::abs(p.tau - p.imposed_tau) / p.imposed_tau);
    if (p.imposed_tau > mid.first && p.imposed_tau < mid.second) middle.push_back(p);
  }
  {
    std::ostringstream o;
    o << std::setprecision(3) << "stress-imposed: " << by_stress.size() << " points, " << middle.size()
      << " on the middle branch (imposed tau between " << mid.first << " and " << mid.second << " Pa):";
    for (const auto& p : middle)
      o << " tau=" << p.imposed_tau << ": gdot=" << with_error(p.rate, p.rate_error, 3)
        << ", P/(rho d2 gdot2)=" << with_error(p.rescaled, p.rescaled_error, 3) << ";";
    out.push_back(o.str());
    if (!jammed.empty()) {
      std::ostringstream j;
      j << std::setprecision(3) << "  stopped flowing (jammed) under tau =";
      for (double t : jammed) j << " " << t;
      j << " Pa";
      out.push_back(j.str());
    }
    // The slope of ln gdot against ln tau along the middle points (least squares weighted by
    // the rates' errors): zero is a vertical flow curve, negative the shear-weakening branch;
    // and every pair of neighbouring middle points whose rate falls as the stress rises by
    // more than twice their combined error.
    if (middle.size() >= 2) {
      double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, rate_lo = 1e300, rate_hi = 0;
      for (const auto& p : middle) {
        const double x = std::log(p.imposed_tau), y = std::log(p.rate);
        const double w = std::pow(p.rate / std::max(p.rate_error, 1e-12 * p.rate), 2);
        sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
        rate_lo = std::min(rate_lo, p.rate), rate_hi = std::max(rate_hi, p.rate);
      }
      const double den = sw * sxx - sx * sx;
      const double slope = (sw * sxy - sx * sy) / den, slope_error = std::sqrt(sw / den);
      std::ostringstream s2;
      s2 << std::setprecision(3) << "  over the middle points gdot stays within " << rate_lo << " to " << rate_hi
         << " 1/s while tau rises x" << middle.back().imposed_tau / middle.front().imposed_tau
         << "; d ln gdot / d ln tau = " << with_error(slope, slope_error, 2)
         << (std::abs(slope) < 2.0 * slope_error ? " (vertical within errors: the DST jump, resolved)"
             : slope < 0                          ? " (negative: shear weakening)"
                                                  : " (positive)");
      out.push_back(s2.str());
      std::ostringstream s4;
      int weakening = 0;
      for (std::size_t k = 0; k + 1 < middle.size(); ++k) {
        const auto &a = middle[k], &b = middle[k + 1];
        const double drop = a.rate - b.rate, err = std::hypot(a.rate_error, b.rate_error);
        if (drop > 2.0 * err) {
          s4 << std::setprecision(3) << " tau " << a.imposed_tau << " -> " << b.imposed_tau << " Pa: gdot " << with_error(a.rate, a.rate_error, 3)
             << " -> " << with_error(b.rate, b.rate_error, 3) << " (" << drop / err << " sigma);";
          ++weakening;
        }
      }
      out.push_back("  shear weakening (gdot falls as tau rises, > 2 sigma) between " + std::to_string(weakening) +
                    " neighbouring pair(s)" + (weakening ? ":" + s4.str() : std::string()));
    }
    std::ostringstream s3;
    s3 << std::setprecision(3) << "  force balance: the plate's mean shear stress is the imposed one within " << worst_balance
       << " standard errors and " << 100.0 * worst_relative << "% (worst points)";
    out.push_back(s3.str());
  }

  // The soft mean field at volume fraction phi_mf: stable branches solid, the unstable dashed;
  // the curve, its folds and the measured rate against its rate at each measured stress.
  const auto mean_field = [&](const MeanFieldModel& rigid_model, double phi_mf, const std::string& color,
                              const std::string& label, const std::string& which) {
  try {
    const SoftVolumeImposed model(rigid_model, phi_mf, force_over_modulus);
    FlowCurveOptions opt;
    opt.shear_rate_min = 1e-3;
    opt.shear_rate_max = 10.0;
    opt.points = 200;
    const FlowCurve curve = trace_flow_curve(model, opt);
    Series seg;
    const auto flush = [&] {
      if (seg.x.size() >= 2) {
        fig.add(seg);
        Series b = seg;
        b.panel = pb;
        b.label = "";
        b.y = seg.c;  // the stresses, kept aside
        b.c.clear();
        fig.add(b);
      }
      seg = {};
    };
    bool stable = true;
    for (const auto& q : curve.points) {
      if (seg.x.empty() || q.stable != stable) {
        // A new branch starts where the last one ended, so that the curve stays connected.
        const bool joined = !seg.x.empty();
        const double x0 = joined ? seg.x.back() : 0, y0 = joined ? seg.y.back() : 0, c0 = joined ? seg.c.back() : 0;
        flush();
        stable = q.stable;
        seg = Series{.panel = pa, .label = "", .kind = "line", .linestyle = stable ? "-" : "--", .color = color};
        if (joined) seg.x.push_back(x0), seg.y.push_back(y0), seg.c.push_back(c0);
      }
      seg.x.push_back(q.shear_rate);
      seg.y.push_back(q.pressure);
      seg.c.push_back(q.shear_stress * q.shear_rate * q.shear_rate);  // tau d^2/F*
    }
    flush();
    for (auto& s : fig.series)
      if (s.kind == "line" && s.panel == pa && s.color == color && s.label.empty()) {
        s.label = label;
        break;
      }
    std::ostringstream o;
    o << std::setprecision(4) << "mean field (soft, F*/(E d2) = 1e-5) at phi = " << phi_mf << " (" << which << "): " << curve.branches
      << " branch(es)";
    if (curve.folds.size() >= 2)
      o << ", unstable between Gamma = " << curve.folds[1].shear_rate << " and " << curve.folds[0].shear_rate
        << " (tau d2/F* = " << curve.folds[0].shear_stress * std::pow(curve.folds[0].shear_rate, 2) << " to "
        << curve.folds[1].shear_stress * std::pow(curve.folds[1].shear_rate, 2) << ")";
    out.push_back(o.str());
    // Point by point: the mean field's rate at each measured stress (its curve parametrised by
    // tau, monotone along it), against the measured rate.
    std::vector<std::pair<double, double>> tau_gamma;  // (ln tau d^2/F*, ln Gamma) along the curve
    for (const auto& q : curve.points)
      if (q.shear_stress > 0) tau_gamma.emplace_back(std::log(q.shear_stress * q.shear_rate * q.shear_rate), std::log(q.shear_rate));
    bool monotone = tau_gamma.size() >= 2;
    for (std::size_t k = 1; k < tau_gamma.size(); ++k) monotone = monotone && tau_gamma[k].first > tau_gamma[k - 1].first;
    std::ostringstream pp;
    pp << std::setprecision(3) << "  measured / mean-field Gamma at the same tau:";
    double ss = 0;
    int n = 0;
    if (monotone)
      for (const auto& p : by_stress) {
        const double lt = std::log(p.tau / tau_unit);
        if (lt < tau_gamma.front().first || lt > tau_gamma.back().first) continue;
        const auto it = std::lower_bound(tau_gamma.begin(), tau_gamma.end(), std::make_pair(lt, -1e300));
        const auto lo = it == tau_gamma.begin() ? it : it - 1, hi = lo + 1;
        const double w = (lt - lo->first) / (hi->first - lo->first);
        const double gamma_mf = std::exp(lo->second + w * (hi->second - lo->second));
        const double ratio = p.rate * gamma_per_rate / gamma_mf;
        pp << " " << ratio;
        ss += std::pow(std::log10(ratio), 2), ++n;
      }
    if (n > 0)
      pp << " (rms " << std::sqrt(ss / n) << " decades over " << n << " points)";
    else
      pp << (monotone ? " no point within the curve's stresses" : " the curve's stress is not monotone");
    out.push_back(pp.str());
  } catch (const std::exception& ex) {
    out.push_back(std::string("mean field at phi = ") + text(phi_mf, 4) + ": " + ex.what());
  }
  };
  const MeanFieldModel paper = paper_tanh_mean_field();
  mean_field(paper, phi, "k", "mean field at the bulk phi (paper's fits); dashed: unstable", "the measured bulk phi");
  const auto own = inputs.own_tanh_mean_field();  // the cell's own (fig4, fig5): replaces the phi shift
  if (own)
    mean_field(*own, phi, "tab:purple", inputs.own_label() + " at the bulk phi", "the measured bulk phi, " + inputs.own_label());
  else if (ranges.mean_field_phi_shift > 0.0)
    mean_field(paper, phi + ranges.mean_field_phi_shift, "tab:gray",
               "mean field at phi + " + text(ranges.mean_field_phi_shift, 2) + " (the cell's phi_c offset)",
               "the bulk phi + " + text(ranges.mean_field_phi_shift, 2) +
                   ", this cell's phi_c(mu_p = 0.7) below the paper's fit (fig4: 0.5791 against 0.5877)");
  try {
    const DstOnset soft = soft_dst_onset(paper_tanh_mean_field(), force_over_modulus);
    out.push_back("mean-field phi_DST (soft) = " + text(soft.volume_fraction, 4) +
                  "; the paper's DEM: 0.583 (this 10 d cell crosses over lower, fig3: ~0.567)");
  } catch (const std::exception& ex) {
    out.push_back(std::string("mean-field phi_DST: ") + ex.what());
  }
  if (own) out.push_back(own_onset_finding(inputs, force_over_modulus));
  fig.panels[static_cast<std::size_t>(pa)].note = "bulk phi = " + text(phi, 4);
  return fig;
}

}  // namespace granrheo::apps
