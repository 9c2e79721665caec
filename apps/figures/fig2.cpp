// Seed paper Fig. 2: under imposed pressure, mu(I) and phi(I) move from the high-friction
// (mu_p = mu_2) to the low-friction (mu_p = mu_1) branch as F*/(P d^2) grows, and only that
// ratio matters (runs at the same ratio but different P and F* collapse).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figures/figures.hpp"
#include "contact/friction_laws.hpp"
#include "meanfield/mean_field_model.hpp"

namespace granrheo::apps {
namespace {

struct Fig2Ranges {
  std::vector<double> inertial, ratios, pressures;
  double target_error;  ///< run.target_relative_error of every point (0: the whole run.strain)
};

Fig2Ranges fig2_ranges(FigurePreset p) {
  switch (p) {
    // Pressures not in ratios of powers of 2: at fixed P/E, P and 4P would be the same run
    // scaled exactly in floating point (bit-identical, measured), not an independent check.
    case FigurePreset::smoke: return {{0.1, 0.3}, {0.03, 3.0}, {1000.0, 3000.0}, 0.0};
    case FigurePreset::quick: return {{0.02, 0.05, 0.1, 0.2, 0.4}, {0.01, 0.1, 0.3, 1.0, 5.0}, {1000.0, 3000.0}, 0.0};
    case FigurePreset::paper:
      // mu to 0.5% (the branches of neighbouring F*/(P d^2) lie ~4% apart in mu), at least 10
      // strain units averaged (target_error_sets): about 12 in the paper cell instead of 44.
      return {{0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4}, {0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 5.0}, {300.0, 1000.0, 3000.0}, 0.005};
  }
  return {};
}

/// F*/(P d^2) of a point's scene (0 for constant friction).
double force_ratio(const rheometer::Scene& s) {
  if (s.friction.law != "tanh") return 0.0;
  return s.friction.critical_force / (s.drive.pressure * s.grains.diameter * s.grains.diameter);
}

double rounded(double x) { return std::round(std::log10(x) * 1000.0) / 1000.0; }  // group key


}  // namespace

FigurePlan fig2_plan(FigurePreset p, FigureStages&) {
  const Fig2Ranges r = fig2_ranges(p);
  std::ostringstream s;
  s << "# Fig. 2: pressure-imposed mu(I), phi(I): constant mu_p = 0.2, 0.7 and the tanh law (Eq. 1)\n"
       "# at several F*/(P d^2), each at several P (so several F*), P/E = 1e-4; the constant-mu_p\n"
       "# branches at the lowest P only (at a fixed P/E they are one dimensionless run).\n";
  if (r.target_error > 0.0) s << "set = [" << target_error_sets(r.target_error) << "]\n";
  // Each P with E = 1e4 P: P/E = 1e-4 throughout, so that runs at the same F*/(P d^2) differ
  // in P and F* only and dimensional analysis says they must agree (and each costs the same
  // steps per strain: dt ~ E^(-1/2), gdot ~ P^(1/2)).
  for (double pressure : r.pressures) {
    s << "\n[[sweeps]]\nname = \"P" << pressure << "\"\n"
      << "set = [\"drive.pressure=" << pressure << "\", \"material.youngs_modulus=" << 1e4 * pressure << "\"]\n"
      << "grid = { \"drive.inertial_number\" = [" << toml_list(r.inertial) << "], \"friction\" = [";
    const char* sep = "";
    if (pressure == r.pressures.front()) s << "{law = \"coulomb\", mu = 0.2}, {law = \"coulomb\", mu = 0.7}", sep = ", ";
    for (double x : r.ratios) s << sep << "{law = \"tanh\", mu1 = 0.2, mu2 = 0.7, critical_force_pd2 = " << x << "}", sep = ", ";
    s << "] }\n";
  }
  return {base_scene_toml(p), s.str()};
}

FigureData fig2_build(const SweepSpec& spec, FigurePreset preset, const FigureInputs& inputs) {
  const auto points = finished_points(spec);
  FigureData f;
  f.name = "fig2";
  f.title = "Fig. 2 (" + preset_name(preset) + "): pressure-imposed rheology with force-dependent friction";
  f.question = "Does mu(I), phi(I) move from the mu_p = 0.7 to the mu_p = 0.2 branch as F*/(P d^2) grows, "
               "and does only F*/(P d^2) matter?";
  f.cols = 2;
  f.width = 11.0;
  f.height = 5.2;
  const int pa = f.add_panel({.label = "(a)", .row = 0, .col = 0, .xlabel = "$I$", .ylabel = "$\\mu$", .xscale = "log"});
  const int pb = f.add_panel({.label = "(b)", .row = 0, .col = 1, .xlabel = "$I$", .ylabel = "$\\phi$ (central region)", .xscale = "log"});

  // Constant mu_p: squares (blue mu_1, red mu_2); the tanh law: circles coloured by F*/(P d^2).
  std::map<double, std::vector<const PointResult*>> constant;  // by mu_p (run at the lowest P only)
  Series tanh_mu{.panel = pa, .label = "tanh law, Eq. (1)", .color_label = "$F^*/(P d^2)$", .log_color = true};
  tanh_mu.colormap = "plasma";
  Series tanh_phi = tanh_mu;
  tanh_phi.panel = pb;
  std::map<std::pair<double, double>, std::vector<const PointResult*>> same_ratio;  // (log x, I target)
  for (const auto& r : points) {
    const double x = force_ratio(r.scene);
    if (x == 0.0) {
      constant[r.scene.friction.mu].push_back(&r);
      continue;
    }
    same_ratio[{rounded(x), rounded(r.scene.drive.rate_value)}].push_back(&r);
    for (Series* s : {&tanh_mu, &tanh_phi}) {
      s->x.push_back(r.value("inertial_number"));
      s->xerr.push_back(r.error("inertial_number"));
      s->c.push_back(x);
    }
    tanh_mu.y.push_back(r.value("mu"));
    tanh_mu.yerr.push_back(r.error("mu"));
    tanh_phi.y.push_back(r.value("volume_fraction"));
    tanh_phi.yerr.push_back(r.error("volume_fraction"));
  }
  for (const auto& [mu_p, runs] : constant) {
    const std::string color = mu_p < 0.45 ? "tab:blue" : "tab:red";
    std::ostringstream label;
    label << "$\\mu_p$ = " << mu_p;
    Series m{.panel = pa, .label = label.str(), .marker = "s", .color = color};
    Series ph{.panel = pb, .label = label.str(), .marker = "s", .color = color};
    for (const auto* r : runs) {
      m.x.push_back(r->value("inertial_number"));
      m.xerr.push_back(r->error("inertial_number"));
      m.y.push_back(r->value("mu"));
      m.yerr.push_back(r->error("mu"));
      ph.x = m.x;
      ph.xerr = m.xerr;
      ph.y.push_back(r->value("volume_fraction"));
      ph.yerr.push_back(r->error("volume_fraction"));
    }
    f.add(m);
    f.add(ph);
  }
  if (!tanh_mu.x.empty()) {
    f.add(tanh_mu);
    f.add(tanh_phi);
  }

  // Eqs. (4)-(5) with the paper's fits, dashed; the mean field Eqs. (2)-(3), solid.
  const auto paper = meanfield::CoulombianRheology::paper();
  const std::vector<double> grid = log_space(fig2_ranges(preset).inertial.front() / 2.0, 0.6, 60);
  for (double mu_p : {0.2, 0.7}) {
    Series m{.panel = pa, .kind = "line", .linestyle = "--", .color = mu_p < 0.45 ? "tab:blue" : "tab:red"};
    Series ph = m;
    ph.panel = pb;
    for (double i : grid) {
      m.x.push_back(i), m.y.push_back(paper.friction(i, mu_p));
      ph.x.push_back(i), ph.y.push_back(paper.volume_fraction(i, mu_p));
    }
    m.label = mu_p < 0.45 ? "Eqs. (4)-(5), paper's fits" : "";
    f.add(m);
    f.add(ph);
  }
  const auto model = paper_tanh_mean_field();
  const Fig2Ranges ranges = fig2_ranges(preset);
  const double xmin = ranges.ratios.front(), xmax = ranges.ratios.back();
  for (double x : ranges.ratios) {
    // Colour of the line: the plasma map at the ratio, as the points (log scale).
    const double t = xmax > xmin ? std::log(x / xmin) / std::log(xmax / xmin) : 0.0;
    std::ostringstream color;
    color << "plasma:" << t;
    Series m{.panel = pa, .kind = "line", .color = color.str()};
    Series ph = m;
    ph.panel = pb;
    for (double i : grid) {
      const auto st = model.state(i, x);
      m.x.push_back(i), m.y.push_back(st.friction);
      ph.x.push_back(i), ph.y.push_back(st.volume_fraction);
    }
    if (x == xmin) m.label = "mean field, Eqs. (2)-(3)";
    f.add(m);
    f.add(ph);
  }
  // The cell's own mean field (fig4's laws, fig5's forces when present), dotted.
  const auto own = inputs.own_tanh_mean_field();
  if (own) {
    for (double mu_p : {0.2, 0.7}) {
      Series m{.panel = pa, .kind = "line", .linestyle = "-.", .color = mu_p < 0.45 ? "tab:blue" : "tab:red"};
      Series ph = m;
      ph.panel = pb;
      for (double i : grid) {
        m.x.push_back(i), m.y.push_back(own->coulombian().friction(i, mu_p));
        ph.x.push_back(i), ph.y.push_back(own->coulombian().volume_fraction(i, mu_p));
      }
      m.label = mu_p < 0.45 ? "Eqs. (4)-(5), " + inputs.rheology->name + " fits" : "";
      f.add(m);
      f.add(ph);
    }
    for (double x : ranges.ratios) {
      const double t = xmax > xmin ? std::log(x / xmin) / std::log(xmax / xmin) : 0.0;
      std::ostringstream color;
      color << "plasma:" << t;
      Series m{.panel = pa, .kind = "line", .linestyle = ":", .color = color.str()};
      Series ph = m;
      ph.panel = pb;
      for (double i : grid) {
        const auto st = own->state(i, x);
        m.x.push_back(i), m.y.push_back(st.friction);
        ph.x.push_back(i), ph.y.push_back(st.volume_fraction);
      }
      if (x == xmin) m.label = inputs.own_label();
      f.add(m);
      f.add(ph);
    }
  }

  // Findings. Where each ratio sits between the constant-mu_p branches at the same target I:
  // f = (mu - mu(0.2)) / (mu(0.7) - mu(0.2)), 1 on the high-friction branch, 0 on the low.
  std::map<double, std::map<double, double>> branch_mu;  // mu_p -> (log I target -> mu)
  for (const auto& [mu_p, runs] : constant)
    for (const auto* r : runs)
      if (r->scene.drive.pressure == ranges.pressures.front()) branch_mu[mu_p][rounded(r->scene.drive.rate_value)] = r->value("mu");
  std::map<double, std::pair<double, int>> position;  // log x -> (sum f, count)
  double worst_sigma = 0.0, worst_phi = 0.0;
  int pairs = 0, within = 0, within_phi = 0;
  double rms_mf = 0.0, rms_own = 0.0, rms_own_phi = 0.0, rms_paper_phi = 0.0;
  int n_mf = 0;
  for (const auto& [key, runs] : same_ratio) {
    const auto low = branch_mu[0.2].find(key.second), high = branch_mu[0.7].find(key.second);
    for (const auto* r : runs) {
      if (low != branch_mu[0.2].end() && high != branch_mu[0.7].end() && high->second != low->second) {
        auto& acc = position[key.first];
        acc.first += (r->value("mu") - low->second) / (high->second - low->second);
        ++acc.second;
      }
      const double d = r->value("mu") - model.friction(r->value("inertial_number"), force_ratio(r->scene));
      rms_mf += d * d, ++n_mf;
      if (own) {
        const double i = r->value("inertial_number"), x = force_ratio(r->scene);
        const double dm = r->value("mu") - own->friction(i, x), dp = r->value("volume_fraction") - own->volume_fraction(i, x);
        const double dq = r->value("volume_fraction") - model.volume_fraction(i, x);
        rms_own += dm * dm, rms_own_phi += dp * dp, rms_paper_phi += dq * dq;
      }
    }
    for (std::size_t a = 0; a < runs.size(); ++a)
      for (std::size_t b = a + 1; b < runs.size(); ++b) {
        const auto z_of = [&](const char* name) {
          const double sigma = std::hypot(runs[a]->error(name), runs[b]->error(name));
          return std::abs(runs[a]->value(name) - runs[b]->value(name)) / sigma;
        };
        const double z = z_of("mu"), zp = z_of("volume_fraction");
        worst_sigma = std::max(worst_sigma, z);
        worst_phi = std::max(worst_phi, zp);
        ++pairs;
        within += z <= 2.0;
        within_phi += zp <= 2.0;
      }
  }
  std::ostringstream line;
  line << "branch position f = (mu - mu[0.2]) / (mu[0.7] - mu[0.2]) at equal target I (1: high-friction branch):";
  f.findings.push_back(line.str());
  line.str("");
  line << "  ";
  for (const auto& [lx, acc] : position)
    line << "F*/(Pd2)=" << std::setprecision(2) << std::pow(10.0, lx) << ": f=" << std::setprecision(2)
         << acc.first / acc.second << "   ";
  f.findings.push_back(line.str());
  line.str("");
  line << "same F*/(P d^2), I and P/E at different P (so different F*): " << within << " of " << pairs
       << " pairs agree within 2 sigma in mu (largest difference " << std::setprecision(2) << worst_sigma << " sigma), "
       << within_phi << " in phi (largest " << worst_phi << " sigma)";
  f.findings.push_back(line.str());
  line.str("");
  if (n_mf)
    line << "distance from the mean field (paper's Coulombian fits, exponential P(F), Eq. 8): rms(mu - mu_MF) = "
         << std::setprecision(2) << std::sqrt(rms_mf / n_mf) << " over " << n_mf << " tanh points";
  f.findings.push_back(line.str());
  if (own && n_mf) {
    line.str("");
    line << std::setprecision(2) << "distance from the " << inputs.own_label() << ": rms(mu - mu_MF) = "
         << std::sqrt(rms_own / n_mf) << ", rms(phi - phi_MF) = " << std::setprecision(2) << std::sqrt(rms_own_phi / n_mf)
         << " (paper's mean field: " << std::sqrt(rms_paper_phi / n_mf) << ")";
    f.findings.push_back(line.str());
  }
  return f;
}

}  // namespace granrheo::apps
