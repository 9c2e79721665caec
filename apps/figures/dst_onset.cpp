// Beyond the paper: where DST sets in, in this cell, measured at the resolution the comparison
// with the mean field needs. At bulk phi 0.002 apart, the shear stress is imposed at fixed
// volume (tanh law, F*/(E d^2) = 1e-5 as Fig. 3c) over a grid of stresses 1.2 apart, chained
// up in tau for seed 1 and down for seed 2. The criterion does not depend on the step
// (meanfield/measured_onset.hpp): the smallest d ln gammadot / d ln tau between neighbouring
// stresses, > 0 for a monotone curve at any step, < 0 on the middle branch of an S-curve, and
// linear in phi through the onset; phi_DST is the root of that line, with its error. Beside
// it, the mean field's phi_DST: the paper's, and the cell's own (fig4's laws, fig5's forces)
// with errors from their fits.
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figures/figures.hpp"
#include "apps/figures/phi_calibration.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/measured_onset.hpp"
#include "rheometer/steady_state.hpp"

namespace granrheo::apps {
namespace {

constexpr double force_over_modulus = 1e-5;  // F*/(E d^2), as Fig. 3c

struct OnsetRanges {
  std::vector<double> calibration_global, calibration_seeds;
  std::vector<double> bulk_phi;  ///< [-] targets
  std::vector<double> stresses;  ///< [-] tau d^2 / F*
  double fresh_strain, chained_strain;
  double dt_fraction = 0.0;  ///< [-] time.dt_fraction of the flow curves (0: the base scene's)
};

std::vector<double> geometric(double lo, double hi, double factor) {
  std::vector<double> v;
  for (double x = lo; x <= hi * (1.0 + 1e-9); x *= factor) v.push_back(std::round(x * 1e4) / 1e4);
  return v;
}

OnsetRanges ranges_of(FigurePreset p) {
  switch (p) {
    case FigurePreset::smoke: return {{0.55, 0.565}, {1}, {0.56, 0.57}, {0.2, 0.3, 0.45}, 1.5, 1.0};
    // Around the quick cell's own mean-field onset (0.5678 +- 0.0008 with fig5's forces;
    // 0.5726 with Eq. 8), where fig3's rate sweeps cross over (0.564 - 0.567).
    case FigurePreset::quick:
      return {{0.550, 0.560, 0.570},
              {1, 2},
              {0.558, 0.560, 0.562, 0.564, 0.566, 0.568, 0.570, 0.572, 0.574, 0.576},
              geometric(0.12, 0.62, 1.2),
              12.0,
              6.0};
    // The paper's cell at the quick cell's onset (0.567) and 0.004 on either side; one seed
    // calibrates (6 runs: CPU 1.9 h measured, 0.8 h estimated). The flow curves at the accuracy
    // fronts' settings (docs/accuracy.md, paper cell: dt = 0.2 t_R gives the phi of 0.1 t_R and
    // mu within 0.64 +- 0.46%) and two thirds of the quick preset's strains (8 fresh, 4 chained:
    // the 20 d cell's rate fluctuates 2.8 times less per strain): a DST jump does not need 1%
    // errors.
    case FigurePreset::paper:
      return {{0.555, 0.565, 0.575}, {1}, {0.564, 0.568, 0.572}, geometric(0.12, 0.62, 1.2), 8.0, 4.0, 0.2};
  }
  return {};
}

/// Sub-sweep names: "phi0.566-up" (seed 1, up in tau) and "phi0.566-down" (seed 2).
std::string curve_name(double bulk, bool up) {
  std::ostringstream s;
  s << "phi" << std::setprecision(4) << bulk << (up ? "-up" : "-down");
  return s.str();
}

}  // namespace

FigurePlan dst_onset_plan(FigurePreset p, FigureStages& stages) {
  const OnsetRanges r = ranges_of(p);
  const Calibration c =
      calibrate(stages.run("calibration", {volume_base_toml(p), calibration_sweep(r.calibration_global, r.calibration_seeds)}));
  // F*/d^2 = 1e-5 E [Pa]: the unit of the stresses; a Bagnold guess of the starting rate,
  // tau ~ 40 rho d^2 gdot^2 (the quick cell near the onset).
  const double unit = force_over_modulus * 1e7, rho_d2 = 2500.0 * 1e-6;
  std::ostringstream s;
  s << std::setprecision(6) << "# DST onset at imposed shear stress and volume. Bulk phi targets mapped to global phi by the\n"
    << "# calibration: bulk = " << c.a << " + " << c.b << " global (" << c.points << " runs, scatter " << c.scatter << ")\n"
    << "set = [\"friction={law=\\\"tanh\\\", mu1=0.2, mu2=0.7, critical_force_ed2=" << force_over_modulus << "}\", "
    << "\"~cell.packing_fraction\", \"run.strain=" << r.fresh_strain << "\""
    << (r.dt_fraction > 0.0 ? ", \"time.dt_fraction=" : "");
  if (r.dt_fraction > 0.0) s << r.dt_fraction << "\"";
  s << "]\n";
  for (double bulk : r.bulk_phi)
    for (bool up : {true, false}) {
      const double first_tau = (up ? r.stresses.front() : r.stresses.back()) * unit;
      s << "\n[[sweeps]]\nname = \"" << curve_name(bulk, up) << "\"\n"
        << "set = [\"drive={mode=\\\"volume\\\", volume_fraction=" << std::setprecision(5) << c.global_for(bulk)
        << std::setprecision(6) << ", shear_stress=1.0, initial_shear_rate=" << std::sqrt(first_tau / (40.0 * rho_d2))
        << "}\", \"seed=" << (up ? 1 : 2) << "\"]\n"
        << "grid = { \"drive.shear_stress\" = [";
      for (std::size_t k = 0; k < r.stresses.size(); ++k) s << (k ? ", " : "") << r.stresses[k] * unit;
      s << "] }\nchain = { key = \"drive.shear_stress\", direction = \"" << (up ? "up" : "down") << "\", set = [\"run.strain="
        << r.chained_strain << "\"] }\n";
    }
  return {volume_base_toml(p), s.str()};
}

FigureData dst_onset_build(const SweepSpec& spec, FigurePreset preset, const FigureInputs& inputs) {
  using namespace meanfield;
  const OnsetRanges ranges = ranges_of(preset);
  FigureData f;
  f.name = "dst-onset";
  f.title = "DST onset (" + preset_name(preset) + "): imposed shear stress at fixed volume, tanh law F*/(E d^2) = 1e-5";
  f.question = "At which bulk phi does the flow curve gammadot(tau) first turn vertical in this cell, and does the "
               "mean field built from the cell's own rheology and forces predict it?";
  f.cols = 3;
  f.width = 20.0;
  f.height = 6.0;
  const int pa = f.add_panel({.label = "(a)", .row = 0, .col = 0, .xlabel = "$\\tau d^2/F^*$",
                              .ylabel = "$\\dot\\gamma d^2/\\sqrt{F^*/\\rho_p}$", .xscale = "log", .yscale = "log"});
  const int pb = f.add_panel({.label = "(b)", .row = 0, .col = 1, .xlabel = "bulk $\\phi$",
                              .ylabel = "smallest $d\\ln\\dot\\gamma/d\\ln\\tau$ of each curve"});
  const int pc = f.add_panel({.label = "(c)", .row = 0, .col = 2, .xlabel = "imposed $\\tau d^2/F^*$",
                              .ylabel = "uniformity $\\dot\\gamma\\,\\Delta z/\\Delta v_x$ of the shear", .xscale = "log"});
  // The curves: one per sub-sweep, the stresses measured on the layer and the rates. A point
  // whose central shear carries less than localised_below of the layer's (a shear band at a
  // plate, the centre a plug) is no point of a uniform flow curve: drawn, left out.
  std::map<std::string, MeasuredCurve> curves;
  std::map<std::string, std::vector<double>> phis;
  std::map<std::string, std::vector<std::array<double, 2>>> uniformity;  // (imposed tau d^2/F*, share)
  Series localised{.panel = pa, .label = "localised: shear band at a plate (left out)", .marker = "x", .color = "tab:red"};
  std::size_t point_count = 0;
  std::map<std::string, std::size_t> localised_per_curve;
  double stress_unit = 0.0, rate_unit = 0.0;
  for (const auto& r : finished_points(spec)) {
    const std::string name = sub_sweep_of(*r.point);
    const double e = r.scene.material.youngs_modulus, d = r.scene.grains.diameter;
    const double fstar = force_over_modulus * e * d * d;
    stress_unit = fstar / (d * d);                             // [Pa]
    rate_unit = std::sqrt(fstar / r.scene.grains.density) / (d * d);  // [1/s]
    const double share = rheometer::shear_uniformity(r.record.profile, r.value("shear_rate"));
    uniformity[name].push_back({r.scene.drive.rate_value / stress_unit, share});  // rate_value: the imposed tau [Pa]
    ++point_count;
    if (!(share >= rheometer::localised_below)) {
      localised.x.push_back(r.value("shear_stress") / stress_unit), localised.y.push_back(r.value("shear_rate") / rate_unit);
      ++localised_per_curve[name];
      continue;
    }
    MeasuredCurve& c = curves[name];
    c.label = name;
    c.points.push_back({r.value("shear_rate"), r.error("shear_rate"), r.value("shear_stress"), r.error("shear_stress")});
    phis[name].push_back(r.value("volume_fraction"));
  }
  std::vector<MeasuredCurve> all;
  for (auto& [name, c] : curves) {
    const auto& v = phis[name];
    double m = 0.0, m2 = 0.0;
    for (double x : v) m += x / v.size(), m2 += x * x / v.size();
    c.volume_fraction = m;
    c.volume_fraction_error = v.size() > 1 ? std::sqrt(std::max(0.0, m2 - m * m) / (v.size() - 1)) : 0.0;
    if (c.points.size() >= 3) all.push_back(c);
  }
  const double phi_lo = ranges.bulk_phi.front() - 0.003, phi_hi = ranges.bulk_phi.back() + 0.003;
  // Colour by the target bulk phi of the sub-sweep ("phi0.566-up"), so that an up- and a
  // down-sweep of one target share it; one legend line per target with both measured phi.
  const auto target_of = [](const std::string& name) { return name.substr(0, name.find('-')); };
  const auto colour_of = [&](const std::string& name) {
    std::ostringstream colour;
    colour << "viridis:" << std::clamp((std::stod(name.substr(3, name.find('-') - 3)) - phi_lo) / (phi_hi - phi_lo), 0.0, 1.0);
    return colour.str();
  };
  for (const auto& c : all) {
    const bool up = c.label.ends_with("-up");
    const std::string target = target_of(c.label);
    const auto twin = std::find_if(all.begin(), all.end(),
                                   [&](const auto& o) { return o.label == target + (up ? "-down" : "-up"); });
    std::ostringstream label;
    label << std::fixed << std::setprecision(4);
    if (up) {
      label << "bulk " << c.volume_fraction << " up (filled)";
      if (twin != all.end()) label << ", " << twin->volume_fraction << " down (open)";
    } else if (twin == all.end()) {
      label << "bulk " << c.volume_fraction << " down (open)";
    }
    Series s{.panel = pa, .label = label.str(), .marker = up ? "o" : "s", .color = colour_of(c.label), .open = !up};
    std::vector<FlowCurveSample> q = c.points;
    std::sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.stress < b.stress; });
    for (const auto& p : q)
      s.x.push_back(p.stress / stress_unit), s.y.push_back(p.rate / rate_unit), s.yerr.push_back(p.rate_error / rate_unit);
    f.add(s);
  }
  if (!localised.x.empty()) f.add(localised);
  for (auto& [name, u] : uniformity) {
    std::sort(u.begin(), u.end());
    const bool up = name.ends_with("-up");
    Series s{.panel = pc, .label = "", .marker = up ? "o" : "s", .color = colour_of(name), .open = !up};
    for (const auto& [tau, share] : u) s.x.push_back(tau), s.y.push_back(share);
    f.add(s);
  }
  if (!uniformity.empty()) {
    Series limit{.panel = pc, .label = "localised below", .kind = "line", .linestyle = "--", .color = "tab:red"};
    limit.x = {ranges.stresses.front(), ranges.stresses.back()}, limit.y = {rheometer::localised_below, rheometer::localised_below};
    f.add(limit);
  }
  if (!localised_per_curve.empty()) {
    std::ostringstream m;
    std::size_t total = 0;
    for (const auto& [name, k] : localised_per_curve) total += k;
    m << "localised (central shear below " << rheometer::localised_below << " of the layer's: a shear band at a plate): "
      << total << " of " << point_count << " points, left out of the criterion:";
    for (const auto& [name, k] : localised_per_curve) m << " " << name << " " << k << ",";
    std::string text = m.str();
    text.back() = ';';
    f.findings.push_back(text + " the others are uniform shears");
  }
  if (all.empty()) {
    f.findings.push_back("no finished curve with 3 or more uniform stresses");
    return f;
  }
  std::ostringstream line;
  try {
    // The cubic fit's slope where every curve has 6 stresses or more (noise-robust), else the
    // smallest neighbour slope; the other is drawn too when it exists.
    bool fit_all = true;
    for (const auto& c : all) fit_all = fit_all && c.points.size() >= 6;
    const SlopeEstimate estimate = fit_all ? SlopeEstimate::cubic_fit : SlopeEstimate::neighbours;
    const MeasuredOnset o = measured_onset(all, 2.0, 0.006, estimate);
    Series g{.panel = pb, .label = fit_all ? "DEM, smallest slope of a cubic fit of each curve (up: seed 1, down: seed 2)"
                                           : "DEM, smallest slope between neighbours (up: seed 1, down: seed 2)",
             .marker = "o", .color = "k"};
    Series pairs{.panel = pb, .label = "DEM, smallest slope between neighbours", .marker = "x", .color = "tab:gray"};
    for (std::size_t k = 0; k < all.size(); ++k) {
      g.x.push_back(all[k].volume_fraction), g.xerr.push_back(all[k].volume_fraction_error);
      g.y.push_back(o.g[k]), g.yerr.push_back(o.g_error[k]);
      pairs.x.push_back(all[k].volume_fraction), pairs.y.push_back(o.curves[k].slope);
    }
    f.add(g);
    if (fit_all) f.add(pairs);
    Series fit{.panel = pb, .label = "line through the curves nearest the sign change", .kind = "line", .color = "k"};
    for (double x : {phi_lo, phi_hi}) fit.x.push_back(x), fit.y.push_back(o.intercept + o.slope * x);
    f.add(fit);
    Series onset{.panel = pb, .label = o.parabola ? "onset: root of a parabola through them" : "onset", .marker = "*",
                 .color = "tab:green"};
    onset.x = {o.volume_fraction}, onset.xerr = {o.error}, onset.y = {0.0};
    if (std::isfinite(o.volume_fraction)) f.add(onset);
    Series zero{.panel = pb, .kind = "line", .linestyle = ":", .color = "gray"};
    zero.x = {phi_lo, phi_hi}, zero.y = {0.0, 0.0};
    f.add(zero);
    line << std::setprecision(4) << "DEM onset: phi_DST = " << o.volume_fraction << " +- " << std::setprecision(2) << o.error
         << std::setprecision(4) << " (root of the " << (o.parabola ? "parabola" : "line") << " through the " << o.line_curves
         << " curves nearest the sign change; slopes "
         << (fit_all ? "of cubic fits" : "between neighbours") << "); " << o.monotone
         << " monotone curves (largest phi " << o.highest_monotone << "), " << o.dst << " with a middle branch (smallest phi "
         << o.lowest_dst << "), " << o.undecided << " undecided";
    f.findings.push_back(line.str());
    // The mean field: the paper's, and the cell's own with errors.
    double g_lo = 0.0, g_hi = 0.0;  // the data's range, for the vertical lines
    for (std::size_t k = 0; k < o.g.size(); ++k)
      g_lo = std::min(g_lo, o.g[k] - o.g_error[k]), g_hi = std::max(g_hi, o.g[k] + o.g_error[k]);
    const auto vertical = [&](double phi, const std::string& label, const std::string& colour, const std::string& style) {
      Series v{.panel = pb, .label = label, .kind = "line", .linestyle = style, .color = colour};
      v.x = {phi, phi}, v.y = {g_lo, g_hi};
      f.add(v);
    };
    const double paper = soft_dst_onset(paper_tanh_mean_field(), force_over_modulus).volume_fraction;
    vertical(paper, "mean field, paper's fits", "tab:red", "--");
    if (inputs.rheology) {
      const PropagatedValues own = own_tanh_onsets(inputs, force_over_modulus);
      vertical(own.values[2], inputs.own_label(), "tab:purple", "-.");
      std::ostringstream m;
      const double sigma = std::hypot(own.errors[2], o.error);
      m << std::setprecision(4) << inputs.own_label() << ": phi_DST = " << own.values[2] << " +- " << std::setprecision(2)
        << own.errors[2] << std::setprecision(3) << "; DEM - own mean field = " << o.volume_fraction - own.values[2] << " ("
        << std::abs(o.volume_fraction - own.values[2]) / sigma << " sigma); paper's mean field " << std::setprecision(4) << paper;
      f.findings.push_back(m.str());
    } else {
      f.findings.push_back("mean field, paper's fits: phi_DST = " + std::to_string(paper) +
                           " (no own rheology: run fig4 and fig5 of this preset first, or give --rheology/--forces)");
    }
  } catch (const std::exception& e) {
    f.findings.push_back(std::string("no onset: ") + e.what());
  }
  return f;
}

}  // namespace granrheo::apps
