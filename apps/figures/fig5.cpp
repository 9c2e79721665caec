// Seed paper Fig. 5 (Appendix): (a) the distribution of contact normal forces, rescaled by its
// mean F0, at several I (mu_p = 0.5); (b) <Fn>/(P d^2) against I for several P and mu_p with
// Eq. (8); (c) soft grains at imposed volume: P/E against the reduced rate
// gh = rho_p^(1/2) d gdot / (E^(1/2) [phi_c(mu_p) - phi]) for mu_p = 0.2, 0.5, 0.7 and several
// E, with Eq. (9).
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figures/figures.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "meanfield/force_statistics_set.hpp"
#include "meanfield/soft_particles.hpp"
#include "network/network_summary.hpp"

namespace granrheo::apps {
namespace {

struct Fig5Ranges {
  std::vector<double> mu_p, inertial, pressure_inertial, extra_pressures, moduli, reduced_rates;
  double snapshot_strain, global_phi;
};

Fig5Ranges fig5_ranges(FigurePreset p) {
  switch (p) {
    case FigurePreset::smoke:
      return {{0.5}, {0.1, 0.3}, {0.1}, {4000.0}, {1e6}, {0.05, 0.15}, 0.5, 0.55};
    case FigurePreset::quick:
      return {{0.2, 0.5, 0.7}, {0.02, 0.05, 0.1, 0.2, 0.4}, {0.05, 0.1, 0.2}, {250.0, 4000.0},
              {1e5, 1e6, 1e7}, {0.01, 0.03, 0.1, 0.3, 1.0}, 4.0, 0.54};
    case FigurePreset::paper:
      return {{0.2, 0.5, 0.7}, {0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4}, {0.02, 0.05, 0.1, 0.2}, {250.0, 4000.0},
              {1e5, 1e6, 1e7}, {0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0}, 5.0, 0.55};
  }
  return {};
}

std::string marker_of(double mu_p) { return mu_p < 0.35 ? "v" : mu_p < 0.6 ? "o" : "^"; }

}  // namespace

FigurePlan fig5_plan(FigurePreset p, FigureStages&) {
  const Fig5Ranges r = fig5_ranges(p);
  std::ostringstream s;
  s << std::setprecision(6)
    << "# Fig. 5: (a, b) contact forces under imposed pressure (snapshots with contacts);\n"
    << "# (c) soft grains at imposed volume, rates chosen so that gh spans the inertial and elastic regimes.\n"
    << "[[sweeps]]\nname = \"forces\"\nset = [\"output.snapshot_strain=" << r.snapshot_strain
    << "\", \"output.snapshot_contacts=true\"]\n"
    << "grid = { \"friction.mu\" = [" << toml_list(r.mu_p) << "], \"drive.inertial_number\" = [" << toml_list(r.inertial) << "] }\n"
    << "\n[[sweeps]]\nname = \"pressures\"\nset = [\"output.snapshot_strain=" << r.snapshot_strain
    << "\", \"output.snapshot_contacts=true\", \"friction.mu=0.5\"]\n"
    << "grid = { \"drive.pressure\" = [" << toml_list(r.extra_pressures) << "], \"drive.inertial_number\" = ["
    << toml_list(r.pressure_inertial) << "] }\n";
  // gh ~ sqrt(rho/E) d gdot / 0.03 at phi_c - phi ~ 0.03: the rates that give the wanted gh.
  for (double e : r.moduli) {
    std::vector<double> rates;
    for (double gh : r.reduced_rates) rates.push_back(std::round(gh * 0.03 / (1e-3 * std::sqrt(2500.0 / e)) * 10.0) / 10.0);
    s << "\n[[sweeps]]\nname = \"soft\"\n"
      << "set = [\"drive={mode=\\\"volume\\\", volume_fraction=" << r.global_phi << ", shear_rate=10.0}\", \"~cell.packing_fraction\"]\n"
      << "grid = { \"material.youngs_modulus\" = [" << e << "], \"friction.mu\" = [" << toml_list(r.mu_p)
      << "], \"drive.shear_rate\" = [" << toml_list(rates) << "] }\n"
      << "chain = { key = \"drive.shear_rate\", set = [\"run.strain=" << (p == FigurePreset::smoke ? 1.0 : 8.0) << "\"] }\n";
  }
  return {base_scene_toml(p), s.str()};
}

FigureData fig5_build(const SweepSpec& spec, FigurePreset preset, const FigureInputs&) {
  const Fig5Ranges ranges = fig5_ranges(preset);
  const auto points = finished_points(spec);
  FigureData f;
  f.name = "fig5";
  f.title = "Fig. 5 (" + preset_name(preset) + "): contact forces and the soft-grain pressure";
  f.question = "Is P(Fn) exponential with mean F0 = P d^2 (1.2 + 23 I^2) (Eqs. 7-8), whatever mu_p and P, and does "
               "Eq. (9) join the inertial and elastic regimes of soft grains?";
  f.cols = 3;
  f.width = 16.0;
  f.height = 5.8;
  const int pa = f.add_panel({.label = "(a)", .row = 0, .col = 0, .xlabel = "$F_n/F_0$", .ylabel = "$F_0\\,P(F_n)$",
                              .yscale = "log", .xlim = {0.0, 6.0}});
  const int pb = f.add_panel({.label = "(b)", .row = 0, .col = 1, .xlabel = "$I$", .ylabel = "$\\langle F_n\\rangle/(P d^2)$",
                              .xscale = "log"});
  const int pc = f.add_panel({.label = "(c)", .row = 0, .col = 2, .xlabel = "$\\hat\\gamma$", .ylabel = "$P/E$",
                              .xscale = "log", .yscale = "log"});

  // (a) and (b) from the stored contacts of the steady part of each pressure-imposed run.
  std::map<std::string, Series> by_mu;  // (b): one series per (mu_p, P)
  double rms_eq8 = 0.0;
  int n_eq8 = 0;
  double tail_rms = 0.0;
  int n_tail = 0;
  const double imax = ranges.inertial.back();
  std::vector<meanfield::MeasuredMeanForce> mean_forces;  // for forces.toml
  std::vector<double> normalised;                        // Fn/<Fn> of every run, pooled
  for (const auto& r : points) {
    const std::string group = sub_sweep_of(*r.point);
    if (group != "forces" && group != "pressures") continue;
    std::vector<const rheometer::Snapshot*> steady;
    const double transient = r.value("transient_strain");
    for (const auto& s : r.record.snapshots)
      if (s.has_contacts && s.strain > transient) steady.push_back(&s);
    if (steady.empty()) continue;
    network::NetworkOptions opt;
    opt.pressure = r.value("pressure");
    opt.diameter = r.scene.grains.diameter;
    opt.linear_bins = 30;
    const network::NetworkSummary sum = network::analyse_snapshots(steady, opt);
    const double inertial = r.value("inertial_number");
    const double f0 = sum.mean_normal_force.mean;
    if (group == "forces" && std::abs(r.scene.friction.mu - 0.5) < 1e-9) {
      std::ostringstream label;
      label << "I = " << std::setprecision(2) << inertial;
      std::ostringstream color;
      color << "viridis:" << std::log(inertial / ranges.inertial.front()) / std::log(imax / ranges.inertial.front() + 1e-300);
      Series s{.panel = pa, .label = label.str(), .marker = "o", .color = color.str()};
      const auto& h = sum.linear_histogram;
      for (std::size_t k = 0; k < h.centres.size(); ++k) {
        if (h.counts[k] == 0) continue;
        s.x.push_back(h.centres[k] / f0);
        s.y.push_back(h.density[k] * f0);
        s.yerr.push_back(h.density_error[k] * f0);
        // Distance from the exponential of Eq. (7) in the tail, in log.
        if (h.centres[k] / f0 > 1.0 && h.counts[k] >= 10) {
          const double d = std::log(h.density[k] * f0) + h.centres[k] / f0;
          tail_rms += d * d, ++n_tail;
        }
      }
      f.add(s);
    }
    std::ostringstream key;
    key << "mu_p=" << r.scene.friction.mu << ", P=" << r.scene.drive.pressure << " Pa";
    auto [it, added] = by_mu.try_emplace(key.str());
    Series& b = it->second;
    if (added) {
      b = {.panel = pb, .label = key.str(), .marker = marker_of(r.scene.friction.mu)};
      b.color = r.scene.drive.pressure < 500 ? "tab:green" : r.scene.drive.pressure > 2000 ? "tab:orange" : "tab:blue";
      b.open = r.scene.drive.pressure != 1000.0;
    }
    b.x.push_back(inertial);
    b.xerr.push_back(r.error("inertial_number"));
    b.y.push_back(sum.mean_normal_force_ratio.mean);
    b.yerr.push_back(sum.mean_normal_force_ratio.error);
    mean_forces.push_back({inertial, sum.mean_normal_force_ratio.mean, sum.mean_normal_force_ratio.error,
                           r.scene.friction.mu, r.scene.drive.pressure});
    for (double fn : sum.pooled_normal_forces) normalised.push_back(fn / f0);
    const double eq8 = 1.2 + 23.0 * inertial * inertial;
    rms_eq8 += std::pow(sum.mean_normal_force_ratio.mean / eq8 - 1.0, 2), ++n_eq8;
  }
  // The measured statistics, for the mean field of the other figures (--forces, or found
  // beside their data: docs/meanfield.md "Force statistics files").
  std::optional<meanfield::ForceStatisticsSet> measured;
  try {
    measured = meanfield::measure_force_statistics(mean_forces, normalised);
  } catch (const InputError& e) {
    f.findings.push_back(std::string("no force statistics file: ") + e.what());
  }
  if (measured) {
    measured->name = "fig5 " + preset_name(preset);
    std::ostringstream origin;
    const rheometer::Scene& sc = points.front().scene;
    origin << "granrheo figure fig5 --preset " << preset_name(preset) << ": cell " << sc.cell.lx_d << " x " << sc.cell.ly_d
           << " x " << sc.cell.height_d << " d, E = " << sc.material.youngs_modulus << " Pa, e = " << sc.material.restitution
           << ", pressure imposed, " << mean_forces.size() << " runs (constant mu_p " << toml_list(ranges.mu_p) << ")";
    measured->origin = origin.str();
    f.files.push_back({"forces.toml", meanfield::force_statistics_toml(*measured)});
    const auto& c = measured->mean_force_covariance;
    std::ostringstream line;
    line << std::setprecision(3) << "measured F0/(P d^2) = " << measured->mean_force.constant << "(" << std::setprecision(1)
         << std::sqrt(c(0, 0)) << ") + " << std::setprecision(3) << measured->mean_force.inertial << "("
         << std::setprecision(1) << std::sqrt(c(1, 1)) << ") I^2" << (measured->inertial_held ? " (the fit's I^2 term was negative: held at 0)" : "")
         << " (paper, Eq. 8: 1.2 + 23 I^2), shape pooled over "
         << measured->shape_contacts << " contacts: written to forces.toml (granrheo meanfield ... --forces DIR/forces.toml)";
    f.findings.push_back(line.str());
  }
  Series exp_line{.panel = pa, .label = "$e^{-F_n/F_0}$ (Eq. 7)", .kind = "line", .color = "k"};
  for (int k = 0; k <= 60; ++k) exp_line.x.push_back(0.1 * k), exp_line.y.push_back(std::exp(-0.1 * k));
  f.add(exp_line);
  for (auto& [key, s] : by_mu) f.add(s);
  Series eq8{.panel = pb, .label = "Eq. (8): $1.2 + 23 I^2$", .kind = "line", .color = "m"};
  for (double i : log_space(ranges.inertial.front() / 2, 0.6, 50)) eq8.x.push_back(i), eq8.y.push_back(1.2 + 23 * i * i);
  f.add(eq8);

  // (c): P/E against gh with phi_c(mu_p) of the paper's fit and the run's bulk phi.
  const auto paper = meanfield::CoulombianRheology::paper();
  const meanfield::SoftParticleLaw law;
  std::map<std::pair<double, double>, Series> soft;  // (mu_p, E)
  double rms9 = 0.0;
  int n9 = 0;
  for (const auto& r : points) {
    if (sub_sweep_of(*r.point) != "soft") continue;
    const double mu_p = r.scene.friction.mu, e = r.scene.material.youngs_modulus;
    const double phi = r.value("volume_fraction"), phi_c = paper.at(mu_p).phi_c;
    if (!(phi < phi_c)) continue;  // above the paper's jamming point: gh undefined
    const double gh = meanfield::reduced_shear_rate(r.value("shear_rate"), r.scene.grains.diameter, r.scene.grains.density,
                                                    e, phi_c, phi);
    auto [it, added] = soft.try_emplace({mu_p, e});
    Series& s = it->second;
    if (added) {
      std::ostringstream label;
      label << "mu_p=" << mu_p << ", E=" << std::setprecision(1) << std::scientific << e;
      s = {.panel = pc, .label = label.str(), .marker = marker_of(mu_p)};
      std::ostringstream color;
      color << "plasma:" << 0.1 + 0.35 * std::log10(e / 1e5);
      s.color = color.str();
    }
    const double pe = r.value("pressure") / e;
    s.x.push_back(gh), s.y.push_back(pe), s.yerr.push_back(r.error("pressure") / e);
    const double d = std::log(pe / law.pressure_over_modulus(gh));
    rms9 += d * d, ++n9;
  }
  for (auto& [key, s] : soft) f.add(s);
  Series eq9{.panel = pc, .label = "Eq. (9), a = 0.025, b = 0.029", .kind = "line", .color = "tab:red"};
  Series inertial_line{.panel = pc, .label = "$a\\hat\\gamma^2$", .kind = "line", .linestyle = ":", .color = "k"};
  Series elastic_line{.panel = pc, .label = "$a b \\hat\\gamma^{1/2}$", .kind = "line", .linestyle = "--", .color = "k"};
  for (double gh : log_space(1e-3, 10.0, 60)) {
    eq9.x.push_back(gh), eq9.y.push_back(law.pressure_over_modulus(gh));
    inertial_line.x.push_back(gh), inertial_line.y.push_back(law.a * gh * gh);
    elastic_line.x.push_back(gh), elastic_line.y.push_back(law.a * law.b * std::sqrt(gh));
  }
  f.add(eq9);
  f.add(inertial_line);
  f.add(elastic_line);

  std::ostringstream line;
  line << std::setprecision(2);
  if (n_tail) line << "(a) tail Fn > F0 against exp(-Fn/F0): rms of ln(F0 P) + Fn/F0 = " << std::sqrt(tail_rms / n_tail) << " over " << n_tail << " bins; ";
  if (n_eq8) line << "(b) <Fn>/(P d^2) against Eq. (8): rms relative difference " << 100 * std::sqrt(rms_eq8 / n_eq8) << "% over " << n_eq8 << " runs";
  f.findings.push_back(line.str());
  line.str("");
  if (n9) line << std::setprecision(2) << "(c) P/E against Eq. (9) (phi_c of the paper's fit, bulk phi of each run): rms of ln ratio = "
               << std::sqrt(rms9 / n9) << " (factor " << std::exp(std::sqrt(rms9 / n9)) << ") over " << n9 << " runs";
  f.findings.push_back(line.str());
  return f;
}

}  // namespace granrheo::apps
