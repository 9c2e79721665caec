// Seed paper Fig. 4 (Appendix): rigid grains of constant friction mu_p from 0.05 to 0.9. mu(I)
// and phi(I) with the fits of Eqs. (4)-(5) at each mu_p (I_0 = 0.5), and the fitted mu_c,
// mu_inf, phi_c, phi_m against mu_p with this project's exponential fits beside the paper's.
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figures/figures.hpp"
#include "core/errors.hpp"
#include "meanfield/coulombian_fit.hpp"
#include "meanfield/rheology_set.hpp"

namespace granrheo::apps {
namespace {

struct Fig4Ranges {
  std::vector<double> mu_p, inertial;
  double target_error;  ///< run.target_relative_error of every point (0: the whole run.strain)
};

Fig4Ranges fig4_ranges(FigurePreset p) {
  switch (p) {
    case FigurePreset::smoke: return {{0.1, 0.4, 0.6, 0.9}, {0.1, 0.2, 0.4}, 0.0};  // 4 mu_p: the laws against mu_p
    case FigurePreset::quick: return {{0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9}, {0.02, 0.05, 0.1, 0.2, 0.4}, 0.0};
    case FigurePreset::paper:
      // mu to 0.5%, at least 10 strain units averaged (target_error_sets), instead of 44: the
      // fitted mu_c, phi_c then carry 0.2-0.3% and 0.0002-0.0006 (measured, docs/figures.md).
      return {{0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9}, {0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4}, 0.005};
  }
  return {};
}

std::string colour_at(double t) {
  std::ostringstream c;
  c << "viridis:" << t;
  return c.str();
}

}  // namespace

FigurePlan fig4_plan(FigurePreset p, FigureStages&) {
  const Fig4Ranges r = fig4_ranges(p);
  std::ostringstream s;
  s << "# Fig. 4: constant mu_p, pressure imposed (P = 1000 Pa): mu(I), phi(I) and Eqs. (4)-(5) fits.\n"
    << (r.target_error > 0.0 ? "set = [" + target_error_sets(r.target_error) + "]\n" : "")
    << "[grid]\n\"friction.mu\" = [" << toml_list(r.mu_p) << "]\n\"drive.inertial_number\" = [" << toml_list(r.inertial) << "]\n";
  return {base_scene_toml(p), s.str()};
}

FigureData fig4_build(const SweepSpec& spec, FigurePreset preset, const FigureInputs&) {
  using namespace meanfield;
  const auto points = finished_points(spec);
  FigureData f;
  f.name = "fig4";
  f.title = "Fig. 4 (" + preset_name(preset) + "): rheology of grains with constant friction mu_p";
  f.question = "What are mu_c, mu_inf, phi_c, phi_m of Eqs. (4)-(5) as functions of mu_p, against the paper's fits?";
  f.rows = 2;
  f.cols = 3;
  f.width = 13.0;
  f.height = 9.0;
  const int pa = f.add_panel({.label = "(a)", .row = 0, .col = 0, .xlabel = "$I$", .ylabel = "$\\mu$", .xscale = "log"});
  const int pb = f.add_panel({.label = "(b)", .row = 0, .col = 1, .xlabel = "$I$", .ylabel = "$\\phi$ (central region)", .xscale = "log"});
  const char* names[] = {"mu_c", "mu_inf", "phi_c", "phi_m"};
  const char* labels[] = {"$\\mu_c$", "$\\mu_\\infty$", "$\\phi_c$", "$\\phi_m$"};
  int param_panel[4];
  for (int k = 0; k < 4; ++k)
    param_panel[k] = f.add_panel({.label = std::string("(") + static_cast<char>('c' + k) + ")", .row = k == 0 ? 0 : 1,
                                  .col = k == 0 ? 2 : k - 1, .xlabel = "$\\mu_p$", .ylabel = labels[k]});

  std::map<double, RheologyRun> runs;
  for (const auto& r : points) {
    if (r.scene.friction.law != "coulomb") continue;
    RheologyRun& run = runs[r.scene.friction.mu];
    run.mu_p = r.scene.friction.mu;
    run.points.push_back({r.value("inertial_number"), r.value("mu"), r.value("volume_fraction"), r.error("mu"),
                          r.error("volume_fraction")});
  }
  const Fig4Ranges ranges = fig4_ranges(preset);
  const double mu_max = ranges.mu_p.back();
  std::vector<ConstantFrictionFit> fits;
  const std::vector<double> grid = log_space(ranges.inertial.front() / 2, 0.6, 50);
  for (const auto& [mu_p, run] : runs) {
    std::ostringstream label;
    label << "$\\mu_p$ = " << mu_p;
    const std::string color = colour_at(mu_p / mu_max);
    Series m{.panel = pa, .label = label.str(), .marker = "o", .color = color};
    Series ph{.panel = pb, .marker = "o", .color = color};
    for (const auto& q : run.points) {
      m.x.push_back(q.inertial_number), m.y.push_back(q.friction), m.yerr.push_back(q.friction_error);
      ph.x.push_back(q.inertial_number), ph.y.push_back(q.volume_fraction), ph.yerr.push_back(q.volume_fraction_error);
    }
    f.add(m);
    f.add(ph);
    try {
      fits.push_back(fit_constant_friction(mu_p, run.points));
    } catch (const InputError& e) {
      f.findings.push_back("mu_p = " + std::to_string(mu_p) + ": no fit (" + e.what() + ")");
      continue;
    }
    const CoulombianParameters par = fits.back().parameters();
    Series fm{.panel = pa, .kind = "line", .color = color};
    Series fp{.panel = pb, .kind = "line", .color = color};
    for (double i : grid) {
      fm.x.push_back(i), fm.y.push_back(par.friction(i));
      fp.x.push_back(i), fp.y.push_back(par.volume_fraction(i));
    }
    f.add(fm);
    f.add(fp);
  }

  // (c)-(f): the fitted parameters with errors, this project's exponential fit, the paper's.
  const CoulombianRheology paper = CoulombianRheology::paper();
  const ExponentialLaw paper_laws[] = {paper.mu_c, paper.mu_inf, paper.phi_c, paper.phi_m};
  const auto estimate = [](const ConstantFrictionFit& fit, int k) {
    return k == 0 ? fit.mu_c : k == 1 ? fit.mu_inf : k == 2 ? fit.phi_c : fit.phi_m;
  };
  std::optional<CoulombianRheologyFit> law_fit;
  if (fits.size() >= 4) {
    try {
      law_fit = fit_coulombian_rheology_relaxed(fits, &f.findings);
    } catch (const InputError& e) {
      f.findings.push_back(std::string("no fit against mu_p: ") + e.what());
    }
  } else {
    f.findings.push_back("fewer than 4 values of mu_p were fitted: no exponential fit against mu_p");
  }
  const std::vector<double> mu_grid = [&] {
    std::vector<double> g;
    for (int k = 0; k <= 60; ++k) g.push_back(mu_max * k / 60.0);
    return g;
  }();
  for (int k = 0; k < 4; ++k) {
    Series s{.panel = param_panel[k], .label = "fits of Eqs. (4)-(5), this code", .marker = "o", .color = "k"};
    for (const auto& fit : fits) {
      s.x.push_back(fit.mu_p);
      s.y.push_back(estimate(fit, k).value);
      s.yerr.push_back(estimate(fit, k).standard_error);
    }
    f.add(s);
    Series paper_line{.panel = param_panel[k], .label = "paper (Fig. 4 caption)", .kind = "line", .linestyle = "--", .color = "tab:red"};
    for (double m : mu_grid) paper_line.x.push_back(m), paper_line.y.push_back(paper_laws[k](m));
    f.add(paper_line);
    if (law_fit) {
      const ParameterLawFit& p = k == 0 ? law_fit->mu_c : k == 1 ? law_fit->mu_inf : k == 2 ? law_fit->phi_c : law_fit->phi_m;
      Series own{.panel = param_panel[k], .label = "exponential fit, this code", .kind = "line", .color = "k"};
      for (double m : mu_grid) own.x.push_back(m), own.y.push_back(p.law()(m));
      f.add(own);
      std::ostringstream line;
      line << std::setprecision(3) << names[k] << " = " << p.asymptote.value << "(" << std::setprecision(1)
           << p.asymptote.standard_error << ")";
      if (p.form == LawForm::exponential)
        line << std::setprecision(3) << " + " << p.amplitude.value << "(" << std::setprecision(1) << p.amplitude.standard_error
             << ") exp(-" << std::setprecision(3) << p.rate.value << "(" << std::setprecision(1) << p.rate.standard_error << ") mu_p)";
      line << "   paper: " << std::setprecision(4) << paper_laws[k].asymptote;
      if (paper_laws[k].amplitude != 0.0)
        line << " + " << paper_laws[k].amplitude << " exp(-" << paper_laws[k].rate << " mu_p)";
      f.findings.push_back(line.str());
    }
  }
  // The cell's own rheology, for the mean field of the other figures (--rheology, or found
  // beside their data: docs/meanfield.md "Rheology files").
  if (law_fit && !points.empty()) {
    const rheometer::Scene& sc = points.front().scene;
    std::ostringstream origin;
    origin << "granrheo figure fig4 --preset " << preset_name(preset) << ": cell " << sc.cell.lx_d << " x " << sc.cell.ly_d
           << " x " << sc.cell.height_d << " d, polydispersity " << sc.grains.polydispersity << ", E = "
           << sc.material.youngs_modulus << " Pa, e = " << sc.material.restitution << ", pressure imposed, "
           << runs.size() << " mu_p x " << ranges.inertial.size() << " I";
    RheologySet own{.name = "fig4 " + preset_name(preset), .origin = origin.str(), .laws = *law_fit, .fits = fits};
    f.files.push_back({"rheology.toml", rheology_toml(own)});
    f.findings.push_back("fitted laws written to rheology.toml (granrheo meanfield onset --rheology DIR/rheology.toml)");
  }
  // Point by point against the paper at the fitted mu_p.
  for (const auto& fit : fits) {
    std::ostringstream line;
    const CoulombianParameters p = paper.at(fit.mu_p);
    line << std::setprecision(3) << "mu_p=" << fit.mu_p << ": mu_c " << with_error(fit.mu_c.value, fit.mu_c.standard_error)
         << " (paper " << p.mu_c << "), mu_inf " << with_error(fit.mu_inf.value, fit.mu_inf.standard_error) << " ("
         << p.mu_inf << "), phi_c " << with_error(fit.phi_c.value, fit.phi_c.standard_error, 4) << " (" << p.phi_c
         << "), phi_m " << with_error(fit.phi_m.value, fit.phi_m.standard_error, 3) << " (" << p.phi_m << ")";
    f.findings.push_back(line.str());
  }
  return f;
}

}  // namespace granrheo::apps
