// Seed paper Fig. 3: at imposed volume, P/(rho_p d^2 gammadot^2) against the shear rate.
// (a) at bulk phi = 0.576 for several F*/(E d^2), constant mu_p = 0.2 and 0.7 beside (inset:
// phi = 0.587); (b) the same against Gamma = gammadot d^2 / sqrt(F*/rho_p), where the family
// collapses; (c) several phi at F*/(E d^2) = 1e-5 with up- and down-sweeps, beside the rigid
// (dotted) and soft (solid) mean-field curves with their unstable branches.
//
// phi means the bulk (central-region) volume fraction throughout, as in the mean field: a
// thin cell's global phi lies below its bulk phi, so each preset first calibrates the bulk
// phi against the imposed global one (stage "calibration") and imposes the global phi that
// gives each bulk target.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figures/figures.hpp"
#include "apps/figures/phi_calibration.hpp"
#include "contact/friction_laws.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/rigid_volume_imposed.hpp"
#include "meanfield/soft_particles.hpp"

namespace granrheo::apps {
namespace {

struct Fig3Ranges {
  std::vector<double> calibration_global, calibration_seeds;
  double family_phi, inset_phi;
  std::vector<double> family_ratios, inset_ratios, family_rates;
  std::vector<double> dst_phis, dst_rates;
  double fresh_strain, chained_strain;
  /// run.target_relative_error of the calibration, family and inset runs (0: their whole
  /// strain); the DST sweeps keep their fixed strains, which set the sweep's pace.
  double target_error;
};

Fig3Ranges fig3_ranges(FigurePreset p) {
  switch (p) {
    case FigurePreset::smoke:
      return {{0.55, 0.565}, {1}, 0.576, 0.587, {1e-5}, {1e-5}, {10.0, 40.0}, {0.576}, {10.0, 40.0}, 1.5, 1.0, 0.0};
    case FigurePreset::quick:
      return {{0.550, 0.560, 0.570}, {1, 2}, 0.576, 0.587, {1e-6, 5e-6, 1e-5, 2.5e-5}, {5e-6, 1e-5},
              {2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0}, {0.560, 0.565, 0.570, 0.578, 0.582, 0.585},
              {3.0, 4.5, 7.0, 10.0, 15.0, 22.0, 33.0, 50.0, 75.0}, 12.0, 6.0, 0.0};
    case FigurePreset::paper:
      return {{0.555, 0.560, 0.565, 0.570}, {1, 2, 3}, 0.576, 0.587, {5e-7, 1e-6, 2.5e-6, 5e-6, 1e-5, 2.5e-5},
              {2.5e-6, 5e-6, 1e-5}, {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0},
              {0.570, 0.576, 0.580, 0.583, 0.585, 0.587},
              // P/(rho d^2 gdot^2) to 2% (the flow curves span decades; the DST jump is x10 and
              // more), at least 10 strain units averaged (target_error_sets).
              {2.0, 3.0, 4.5, 7.0, 10.0, 15.0, 22.0, 33.0, 50.0, 75.0, 110.0}, 20.0, 8.0, 0.02};
  }
  return {};
}

struct CurvePoint {
  double rate, rescaled, rescaled_error, bulk_phi, gamma;
  std::string direction;
};

}  // namespace

FigurePlan fig3_plan(FigurePreset p, FigureStages& stages) {
  const Fig3Ranges r = fig3_ranges(p);
  const Calibration c =
      calibrate(stages.run("calibration", {volume_base_toml(p), calibration_sweep(r.calibration_global, r.calibration_seeds, r.target_error)}));

  std::ostringstream s;
  s << std::setprecision(6);
  s << "# Fig. 3, volume imposed. Bulk phi targets mapped to global phi by the calibration:\n"
    << "# bulk = " << c.a << " + " << c.b << " global (" << c.points << " runs, scatter " << c.scatter << ")\n"
    << "set = [\"drive={mode=\\\"volume\\\", volume_fraction=0.56, shear_rate=10.0}\", \"~cell.packing_fraction\", "
    << "\"run.strain=" << r.fresh_strain << "\"]\n";
  const auto family = [&](const std::string& name, double bulk, const std::vector<double>& ratios,
                          const std::vector<double>& rates, const std::string& direction, bool constants,
                          double target_error) {
    // The global phi is an axis (of one value) so that it names the points: a changed
    // calibration never reuses results made at another phi.
    s << "\n[[sweeps]]\nname = \"" << name << "\"\n";
    if (target_error > 0.0) s << "set = [" << target_error_sets(target_error) << "]\n";
    s << "grid = { \"drive.volume_fraction\" = [" << std::setprecision(5) << c.global_for(bulk) << std::setprecision(6)
      << "], \"friction\" = [";
    bool first = true;
    if (constants) {
      s << "{law = \"coulomb\", mu = 0.2}, {law = \"coulomb\", mu = 0.7}";
      first = false;
    }
    for (double x : ratios)
      s << (first ? "" : ", ") << "{law = \"tanh\", mu1 = 0.2, mu2 = 0.7, critical_force_ed2 = " << x << "}", first = false;
    s << "], \"drive.shear_rate\" = [" << toml_list(rates) << "] }\n"
      << "chain = { key = \"drive.shear_rate\", direction = \"" << direction << "\", set = [\"run.strain="
      << r.chained_strain << "\"] }\n";
  };
  family("family", r.family_phi, r.family_ratios, r.family_rates, "up", true, r.target_error);
  family("inset", r.inset_phi, r.inset_ratios, r.family_rates, "up", false, r.target_error);
  for (double phi : r.dst_phis) {
    std::ostringstream name;
    name << "dst" << std::setprecision(4) << phi;
    family(name.str(), phi, {1e-5}, r.dst_rates, "both", false, 0.0);
  }
  return {volume_base_toml(p), s.str()};
}

FigureData fig3_build(const SweepSpec& spec, FigurePreset preset, const FigureInputs& inputs) {
  using namespace meanfield;
  const Fig3Ranges ranges = fig3_ranges(preset);
  const auto points = finished_points(spec);
  FigureData f;
  f.name = "fig3";
  f.title = "Fig. 3 (" + preset_name(preset) + "): volume-imposed flow curves, phi = bulk (central-region) volume fraction";
  f.question = "Does P/(rho d^2 gdot^2) collapse against gdot d^2/sqrt(F*/rho), thicken continuously below phi_DST "
               "and jump (DST) above it, with the elastic regime at high rates?";
  f.cols = 3;
  f.width = 16.0;
  f.height = 8.0;
  const std::string ylabel = "$P/(\\rho_p d^2 \\dot\\gamma^2)$";
  const int pa = f.add_panel({.label = "(a)", .row = 0, .col = 0, .xlabel = "$\\dot\\gamma d \\sqrt{\\rho_p/E}$",
                              .ylabel = ylabel, .xscale = "log", .yscale = "log"});
  const int pb = f.add_panel({.label = "(b)", .row = 0, .col = 1, .xlabel = "$\\dot\\gamma d^2/\\sqrt{F^*/\\rho_p}$",
                              .ylabel = ylabel, .xscale = "log", .yscale = "log"});
  const int pc = f.add_panel({.label = "(c)", .row = 0, .col = 2, .xlabel = "$\\dot\\gamma d^2/\\sqrt{F^*/\\rho_p}$",
                              .ylabel = ylabel, .xscale = "log", .yscale = "log"});
  const int pi = f.add_panel({.label = "", .xlabel = "", .ylabel = "", .xscale = "log", .yscale = "log", .inset = true, .host = pa});

  // Curves: (group, friction label) -> points in run order.
  std::map<std::pair<std::string, std::string>, std::vector<CurvePoint>> curves;
  std::map<std::pair<std::string, std::string>, double> ratio_of;
  for (const auto& r : points) {
    const auto& sc = r.scene;
    const double d = sc.grains.diameter, rho = sc.grains.density, e = sc.material.youngs_modulus;
    const double rate = r.value("shear_rate");
    std::ostringstream label;
    double ratio = 0.0;
    if (sc.friction.law == "coulomb") {
      label << "mu_p=" << sc.friction.mu;
    } else {
      ratio = sc.friction.critical_force / (e * d * d);
      label << "F*/(Ed2)=" << std::setprecision(2) << ratio;
    }
    const double gamma = ratio > 0 ? rate * d * d / std::sqrt(sc.friction.critical_force / rho) : 0.0;
    const auto key = std::make_pair(sub_sweep_of(*r.point), label.str());
    ratio_of[key] = ratio;
    curves[key].push_back({rate, r.value("pressure_rescaled"), r.error("pressure_rescaled"), r.value("volume_fraction"),
                           gamma, r.point->direction});
  }
  const auto mean_phi = [](const std::vector<CurvePoint>& c) {
    double s = 0;
    for (const auto& q : c) s += q.bulk_phi;
    return c.empty() ? 0.0 : s / c.size();
  };
  const double xmin = ranges.family_ratios.front(), xmax = ranges.family_ratios.back();
  const auto purple = [&](double x) {
    std::ostringstream c;
    c << "Purples:" << (xmax > xmin ? 0.35 + 0.65 * std::log(x / xmin) / std::log(xmax / xmin) : 0.8);
    return c.str();
  };
  double d = 1e-3, rho = 2500, e = 1e7;
  if (!points.empty()) d = points.front().scene.grains.diameter, rho = points.front().scene.grains.density,
                       e = points.front().scene.material.youngs_modulus;
  const double elastic_x = d * std::sqrt(rho / e);

  for (const auto& [key, c] : curves) {
    const auto& [group, label] = key;
    const double ratio = ratio_of[key];
    const bool constant = ratio == 0.0;
    std::ostringstream phi_text;
    phi_text << std::setprecision(3) << ", phi=" << mean_phi(c);
    if (group == "family" || group == "inset") {
      const int panel = group == "family" ? pa : pi;
      Series s{.panel = panel, .label = group == "family" ? label + phi_text.str() : "", .marker = constant ? "s" : "o"};
      s.color = constant ? (label.find("0.2") != std::string::npos ? "tab:blue" : "tab:red")
                         : (group == "family" ? purple(ratio) : "Oranges:0.7");
      for (const auto& q : c) s.x.push_back(q.rate * elastic_x), s.y.push_back(q.rescaled), s.yerr.push_back(q.rescaled_error);
      f.add(s);
      if (group == "family" && !constant) {
        Series b = s;
        b.panel = pb;
        b.x.clear();
        for (const auto& q : c) b.x.push_back(q.gamma);
        f.add(b);
      }
    } else {
      for (const char* dir : {"up", "down"}) {
        Series s{.panel = pc, .label = std::string(dir) + "-sweep" + phi_text.str(), .marker = dir[0] == 'u' ? "^" : "v",
                 .open = dir[0] == 'd'};
        const double t = std::clamp((mean_phi(c) - 0.565) / 0.025, 0.0, 1.0);
        std::ostringstream col;
        col << "viridis:" << t;
        s.color = col.str();
        for (const auto& q : c)
          if (q.direction == dir) s.x.push_back(q.gamma), s.y.push_back(q.rescaled), s.yerr.push_back(q.rescaled_error);
        if (!s.x.empty()) f.add(s);
      }
    }
  }
  f.panels[static_cast<std::size_t>(pa)].note = "inset: phi = 0.587 (orange)";

  // Mean-field curves: (b) rigid at the family's phi, soft for each F*/(E d^2); (c) rigid and
  // soft at each curve's measured bulk phi, F*/(E d^2) = 1e-5.
  const MeanFieldModel model = paper_tanh_mean_field();
  const auto own = inputs.own_tanh_mean_field();  // the cell's own (fig4, fig5), when present
  FlowCurveOptions opt;
  opt.shear_rate_min = 1e-3;
  opt.shear_rate_max = 10.0;
  opt.points = 160;
  const auto add_curve = [&](const VolumeImposedModel& m, int panel, const std::string& style, const std::string& color,
                             const std::string& label) {
    const FlowCurve fc = trace_flow_curve(m, opt);
    Series s{.panel = panel, .label = label, .kind = "line", .linestyle = style, .color = color};
    for (const auto& q : fc.points) s.x.push_back(q.shear_rate), s.y.push_back(q.pressure);
    if (!s.x.empty()) f.add(s);
    return fc;
  };
  const auto family_it = std::find_if(curves.begin(), curves.end(), [](const auto& kv) { return kv.first.first == "family"; });
  double family_phi = ranges.family_phi;
  if (family_it != curves.end()) family_phi = mean_phi(family_it->second);
  add_curve(RigidVolumeImposed(model, family_phi), pb, ":", "k", "mean field, rigid");
  for (double x : ranges.family_ratios) add_curve(SoftVolumeImposed(model, family_phi, x), pb, "-", purple(x), "");
  std::vector<std::string> findings;
  for (const auto& [key, c] : curves) {
    if (key.first.rfind("dst", 0) != 0) continue;
    const double phi = mean_phi(c);
    const double t = std::clamp((phi - 0.565) / 0.025, 0.0, 1.0);
    std::ostringstream col;
    col << "viridis:" << t;
    try {
      add_curve(RigidVolumeImposed(model, phi), pc, ":", col.str(), "");
      const FlowCurve soft = add_curve(SoftVolumeImposed(model, phi, 1e-5), pc, "-", col.str(), "");
      if (own) {
        const FlowCurve mine = add_curve(SoftVolumeImposed(*own, phi, 1e-5), pc, "-.", col.str(), "");
        std::ostringstream o;
        o << std::setprecision(4) << "  " << inputs.own_label() << " (soft, F*/(Ed2)=1e-5) at phi=" << phi << ": "
          << mine.branches << " branch(es)" << (mine.folds.empty() ? " (monotone)" : " (S-shaped: DST)");
        findings.push_back(o.str());
      }
      // Largest jump between neighbouring rates of each sweep direction.
      for (const char* dir : {"up", "down"}) {
        std::vector<CurvePoint> q;
        for (const auto& p : c)
          if (p.direction == dir) q.push_back(p);
        std::sort(q.begin(), q.end(), [](auto& a, auto& b) { return a.rate < b.rate; });
        double best = 1.0, at_low = 0, at_high = 0;
        for (std::size_t k = 0; k + 1 < q.size(); ++k) {
          const double ratio = q[k + 1].rescaled / q[k].rescaled;
          if (ratio > best) best = ratio, at_low = q[k].rate, at_high = q[k + 1].rate;
        }
        std::ostringstream line;
        line << std::setprecision(4) << "phi_bulk=" << phi << " " << dir << "-sweep: largest rise of P/(rho d2 gdot2) between "
             << "neighbouring rates x" << std::setprecision(3) << best;
        if (best > 1.0) line << " from " << at_low << " to " << at_high << " 1/s";
        line << (best >= 3.0 ? "  (DST jump)" : best > 1.0 ? "  (continuous)" : "");
        if (best <= 1.0 && !q.empty())
          line << ": no jump within " << q.front().rate << " to " << q.back().rate << " 1/s"
               << (std::string(dir) == "down" ? " (it stays on the frictional branch: hysteresis)" : "");
        findings.push_back(line.str());
      }
      std::ostringstream mf;
      mf << std::setprecision(4) << "  mean field (soft, F*/(Ed2)=1e-5) at phi=" << phi << ": " << soft.branches << " branch(es)"
         << (soft.folds.empty() ? " (monotone: continuous thickening)" : " (S-shaped: DST)");
      findings.push_back(mf.str());
    } catch (const std::exception& ex) {
      findings.push_back(std::string("mean field at phi=") + std::to_string(phi) + ": " + ex.what());
    }
  }
  // The collapse: where each F*/(E d^2) curve of the family thickens (the largest rise of
  // P/(rho d^2 gdot^2) between neighbouring rates, at the geometric mean of the two rates), and
  // how much those onsets scatter in gdot (a) and in Gamma = gdot d^2/sqrt(F*/rho_p) (b).
  std::vector<double> log_rate, log_gamma;
  for (const auto& [key, c] : curves) {
    if (key.first != "family" || ratio_of[key] == 0.0) continue;
    std::vector<CurvePoint> q = c;
    std::sort(q.begin(), q.end(), [](auto& a, auto& b) { return a.rate < b.rate; });
    double best = 1.0;
    std::size_t at = q.size();
    for (std::size_t k = 0; k + 1 < q.size(); ++k)
      if (q[k + 1].rescaled / q[k].rescaled > best) best = q[k + 1].rescaled / q[k].rescaled, at = k;
    if (at == q.size()) continue;
    log_rate.push_back(0.5 * std::log10(q[at].rate * q[at + 1].rate));
    log_gamma.push_back(0.5 * std::log10(q[at].gamma * q[at + 1].gamma));
  }
  const auto stddev = [](const std::vector<double>& v) {
    double m = 0, m2 = 0;
    for (double x : v) m += x, m2 += x * x;
    m /= v.size();
    return std::sqrt(std::max(0.0, m2 / v.size() - m * m));
  };
  std::ostringstream line;
  line << std::setprecision(4) << "collapse at phi=" << family_phi << ": ";
  if (log_gamma.size() < 2) {
    line << "fewer than 2 F*/(E d^2) curves thicken within the rates run";
  } else {
    double mean_gamma = 0;
    for (double g : log_gamma) mean_gamma += g / log_gamma.size();
    line << std::setprecision(2) << "thickening onsets of the " << log_gamma.size() << " F*/(E d^2) curves scatter by "
         << stddev(log_rate) << " decades in gdot (a), " << stddev(log_gamma) << " in Gamma (b); Gamma_c = "
         << std::pow(10.0, mean_gamma) << " (paper: 0.06)";
  }
  f.findings.push_back(line.str());
  try {
    const DstOnset rigid = dst_onset(model);
    const DstOnset soft = soft_dst_onset(model, 1e-5);
    std::ostringstream o;
    o << std::setprecision(4) << "mean-field DST onset: rigid phi_DST = " << rigid.volume_fraction << " at Gamma_c = "
      << rigid.state.shear_rate << "; soft (F*/(Ed2)=1e-5) phi_DST = " << soft.volume_fraction
      << "   (paper: phi_DST = 0.583, Gamma_c = 0.06)";
    f.findings.push_back(o.str());
  } catch (const std::exception& ex) {
    f.findings.push_back(std::string("mean-field DST onset: ") + ex.what());
  }
  if (own) f.findings.push_back(own_onset_finding(inputs, 1e-5));
  try {
    const Calibration c = calibrate(load_sweep((std::filesystem::path(spec.output) / "calibration" / "sweep.toml").string(),
                                             (std::filesystem::path(spec.output) / "calibration").string()));
    std::ostringstream o;
    o << std::setprecision(4) << "calibration (" << c.points << " runs, mu_p = 0.2 and 0.7, seeds): bulk phi = " << c.a
      << " + " << c.b << " x imposed global phi, scatter " << std::setprecision(2) << c.scatter << ": a 0.002 step in bulk phi is "
      << (c.scatter <= 0.001 ? "resolved" : "NOT resolved (use a larger cell)");
    f.findings.insert(f.findings.begin(), o.str());
  } catch (const std::exception& ex) {
    f.findings.insert(f.findings.begin(), std::string("calibration: ") + ex.what());
  }
  f.findings.insert(f.findings.end(), findings.begin(), findings.end());
  return f;
}

}  // namespace granrheo::apps
