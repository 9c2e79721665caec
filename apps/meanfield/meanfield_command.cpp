#include "apps/meanfield/meanfield_command.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/common/output_file.hpp"
#include "apps/meanfield/data_files.hpp"
#include "apps/meanfield/model_setup.hpp"
#include "core/errors.hpp"
#include "meanfield/number_text.hpp"
#include "meanfield/coulombian_fit.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/fit_uncertainty.hpp"
#include "meanfield/force_statistics_set.hpp"
#include "meanfield/rheology_set.hpp"
#include "meanfield/rigid_volume_imposed.hpp"
#include "meanfield/soft_particles.hpp"
#include "meanfield/synthetic_runs.hpp"

namespace granrheo::apps {

namespace {

using mf::detail::number_text;  // six significant digits, as the messages and tables print numbers

// ---------------------------------------------------------------------------------------
// The model: Coulombian laws (the paper's or a rheology file), friction law Eq. (1) (step for
// S* = 0) or a table.

void add_model_options(CLI::App* cmd, ModelOptions& o) {
  cmd->add_option("--mu1", o.mu1, "[-] friction coefficient at low normal force (Eq. 1)")->capture_default_str();
  cmd->add_option("--mu2", o.mu2, "[-] friction coefficient at high normal force (Eq. 1)")->capture_default_str();
  cmd->add_option("--critical-force", o.critical_force,
                  "[N] F* of Eq. (1); also the force unit of F*/(P d^2) and Gamma")->capture_default_str();
  cmd->add_option("--transition-width", o.transition_width,
                  "[N] S* of Eq. (1); 0 is the sharp limit (closed form)")->capture_default_str();
  cmd->add_option("--friction-table", o.friction_table,
                  "file of rows 'Fn [N], mu_p' (monotone-cubic table law) instead of Eq. (1)");
  cmd->add_option("--mean-force-constant", o.mean_force_constant, "[-] F0/(P d^2) at I = 0 (Eq. 8)")
      ->capture_default_str()
      ->each([&o](const std::string&) { o.mean_force_given = "--mean-force-constant"; });
  cmd->add_option("--mean-force-inertial", o.mean_force_inertial, "[-] coefficient of I^2 in F0/(P d^2) (Eq. 8)")
      ->capture_default_str()
      ->each([&o](const std::string&) { o.mean_force_given = "--mean-force-inertial"; });
  cmd->add_option("--rheology", o.rheology,
                  "Coulombian laws (Eqs. 4-5): 'paper' (Fig. 4 caption) or a rheology file, e.g. fig4's DIR/rheology.toml")
      ->capture_default_str();
  cmd->add_option("--forces", o.forces,
                  "measured force statistics (fig5's DIR/forces.toml): F0(I) and the shape of P(Fn) instead of Eqs. (7)-(8)");
  cmd->add_option("--forces-use", o.forces_use, "what of --forces to use: mean_force (F0(I)), shape (P(Fn/F0)) or both")
      ->capture_default_str();
}

std::vector<double> log_spaced(double lo, double hi, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(lo * std::pow(hi / lo, n == 1 ? 0.0 : static_cast<double>(k) / (n - 1)));
  return v;
}

// ---------------------------------------------------------------------------------------
// pressure: mu(I, F*/(P d^2)) and phi(I, F*/(P d^2)), Eqs. (2)-(3).

struct PressureOptions {
  ModelOptions model;
  std::vector<double> force_ratios{0.01, 0.1, 0.5, 1.0, 2.0, 5.0};
  double i_min = 1e-3, i_max = 0.5;
  int points = 30;
  std::string csv;
};

int run_pressure(const PressureOptions& o) {
  require(o.i_min > 0.0, "i_min", o.i_min, "> 0");
  require(o.i_max > o.i_min, "i_max", o.i_max, "> i_min = " + number_text(o.i_min));
  require(o.points >= 1, "points", o.points, ">= 1");
  require(!o.force_ratios.empty(), "force_ratio", "(none)", "at least one F*/(P d^2)");
  for (double x : o.force_ratios) require(x > 0.0, "force_ratio F*/(P d^2)", x, "> 0");
  const ModelInputs inputs = load_inputs(o.model);
  const auto model = make_model(o.model, inputs);
  std::vector<mf::PressureImposedState> rows;
  for (double x : o.force_ratios)
    for (double i : log_spaced(o.i_min, o.i_max, o.points)) rows.push_back(model.state(i, x));
  std::cout << "granrheo meanfield pressure: " << describe(o.model, inputs) << "\n"
            << std::setw(12) << "F*/(Pd^2)" << std::setw(12) << "I" << std::setw(12) << "mu_eff"
            << std::setw(12) << "mu" << std::setw(12) << "phi" << "\n";
  for (const auto& r : rows)
    std::cout << std::setprecision(5) << std::setw(12) << r.force_ratio << std::setw(12) << r.inertial_number
              << std::setw(12) << r.effective_friction << std::setw(12) << r.friction << std::setw(12)
              << r.volume_fraction << "\n";
  if (!o.csv.empty())
    write_atomically(o.csv, [&](std::ostream& out) {
      out << "force_ratio,inertial_number,effective_friction,friction,volume_fraction\n" << std::setprecision(12);
      for (const auto& r : rows)
        out << r.force_ratio << ',' << r.inertial_number << ',' << r.effective_friction << ','
            << r.friction << ',' << r.volume_fraction << '\n';
    });
  return 0;
}

// ---------------------------------------------------------------------------------------
// volume: P/(rho_p d^2 gd^2) against Gamma at fixed phi, every branch (Fig. 3b,c).

void add_soft_options(CLI::App* cmd, SoftOptions& o) {
  cmd->add_option("--soft", o.force_over_modulus,
                  "F*/(E d^2) > 0: soft grains, Eq. (9) with mu_eff (Fig. 3c: 1e-5); default rigid");
  cmd->add_option("--soft-a", o.a, "[-] a of Eq. (9)")->capture_default_str();
  cmd->add_option("--soft-b", o.b, "[-] b of Eq. (9)")->capture_default_str();
}

struct VolumeOptions {
  ModelOptions model;
  SoftOptions soft;
  std::vector<double> phi{0.57, 0.585};
  double gamma_min = 1e-3, gamma_max = 10.0;
  int points = 200;
  std::string csv;
};

int run_volume(const VolumeOptions& o) {
  require(!o.phi.empty(), "phi", "(none)", "at least one volume fraction");
  const ModelInputs inputs = load_inputs(o.model);
  const auto model = make_model(o.model, inputs);
  std::cout << "granrheo meanfield volume: " << describe(o.model, inputs)
            << (o.soft.force_over_modulus > 0.0 ? "; soft grains, Eq. (9), F*/(E d^2) = " + number_text(o.soft.force_over_modulus)
                                                : std::string("; rigid grains"))
            << "\nGamma = gammadot d^2/sqrt(F*/rho_p); P and tau in units of rho_p d^2 gammadot^2\n";
  std::vector<mf::FlowCurve> curves;
  for (double phi : o.phi) {
    const auto v = make_volume_model(model, phi, o.soft);
    const auto curve = mf::trace_flow_curve(
        *v, {.shear_rate_min = o.gamma_min, .shear_rate_max = o.gamma_max, .points = o.points});
    std::cout << "\nphi = " << phi << ": ";
    if (curve.points.empty()) {
      std::cout << curve.note << "\n";
      curves.push_back(curve);
      continue;
    }
    std::cout << curve.branches << (curve.branches == 1 ? " branch" : " branches");
    if (curve.folds.empty()) std::cout << " (monotone: continuous shear thickening)";
    for (const auto& f : curve.folds)
      std::cout << "; fold at Gamma = " << number_text(f.shear_rate) << ", P = " << number_text(f.pressure);
    if (curve.jamming_pressure)
      std::cout << "; jams at P d^2/F* = " << number_text(*curve.jamming_pressure) << " as Gamma -> 0";
    std::cout << "\n";
    if (const auto jump = mf::shear_thickening_jump(*v, curve)) {
      std::cout << "rate-imposed up-sweep: jump at Gamma_c = " << number_text(jump->shear_rate_up) << " from P = "
                << number_text(jump->pressure_before);
      if (jump->pressure_after) std::cout << " to P = " << number_text(*jump->pressure_after);
      else std::cout << " to jamming (no flowing state above Gamma_c)";
      if (jump->shear_rate_down) {
        std::cout << "; down-sweep: jump at Gamma = " << number_text(*jump->shear_rate_down);
        if (jump->pressure_down_before && jump->pressure_down_after)
          std::cout << " from P = " << number_text(*jump->pressure_down_before) << " to P = " << number_text(*jump->pressure_down_after);
      }
      std::cout << "\n";
    }
    std::cout << std::setw(12) << "Gamma" << std::setw(12) << "P" << std::setw(12) << "tau" << std::setw(12)
              << "I" << std::setw(12) << "F*/(Pd^2)" << std::setw(10) << "mu_eff" << std::setw(8) << "branch"
              << std::setw(9) << "stable" << "\n";
    for (const auto& p : curve.points)
      std::cout << std::setprecision(5) << std::setw(12) << p.shear_rate << std::setw(12) << p.pressure
                << std::setw(12) << p.shear_stress << std::setw(12) << p.inertial_number << std::setw(12)
                << p.force_ratio << std::setw(10) << p.effective_friction << std::setw(8) << p.branch
                << std::setw(9) << (p.fold ? "fold" : p.stable ? "yes" : "no") << "\n";
    curves.push_back(curve);
  }
  if (!o.csv.empty())
    write_atomically(o.csv, [&](std::ostream& out) {
      out << "phi,branch,stable,fold,shear_rate,pressure,shear_stress,inertial_number,force_ratio,"
             "effective_friction\n"
          << std::setprecision(12);
      for (const auto& c : curves)
        for (const auto& p : c.points)
          out << c.volume_fraction << ',' << p.branch << ',' << (p.stable ? 1 : 0) << ',' << (p.fold ? 1 : 0)
              << ',' << p.shear_rate << ',' << p.pressure << ',' << p.shear_stress << ',' << p.inertial_number
              << ',' << p.force_ratio << ',' << p.effective_friction << '\n';
    });
  return 0;
}

// ---------------------------------------------------------------------------------------
// onset: phi_DST and Gamma_c.

struct OnsetOptions {
  ModelOptions model;
  SoftOptions soft;
  double phi_min = 0.0, phi_max = 0.0;  // 0: automatic
  std::string csv;
};

int run_onset(const OnsetOptions& o) {
  const ModelInputs inputs = load_inputs(o.model);
  const mf::RheologySet& laws = inputs.rheology;
  mf::OnsetSearch search;
  if (o.phi_min != 0.0) search.phi_low = o.phi_min;
  if (o.phi_max != 0.0) search.phi_high = o.phi_max;
  const auto [onset, errors] = onset_with_errors(o.model, inputs, o.soft, search);
  const bool with_errors = !errors.blocks.empty();
  const auto& s = onset.state;
  std::cout << "granrheo meanfield onset: " << describe(o.model, inputs)
            << (o.soft.force_over_modulus > 0.0 ? "; soft grains, F*/(E d^2) = " + number_text(o.soft.force_over_modulus)
                                                : std::string("; rigid grains"))
            << "\nphi_DST = " << std::setprecision(8) << onset.volume_fraction;
  if (with_errors) std::cout << " +- " << std::setprecision(2) << errors.errors[0];
  std::cout << "\nGamma_c = " << std::setprecision(6) << s.shear_rate;
  if (with_errors) std::cout << " +- " << std::setprecision(2) << errors.errors[1];
  std::cout << "  (gammadot_c d^2 / sqrt(F*/rho_p))\n"
            << std::setprecision(6) << "P/(rho_p d^2 gammadot^2) = " << s.pressure << ", I = " << s.inertial_number
            << ", F*/(P d^2) = " << s.force_ratio << ", mu_eff = " << s.effective_friction << "\n";
  if (with_errors)
    std::cout << "errors: from the covariance of " << errors.blocks.size() << " fitted blocks (" << [&] {
      std::string names;
      for (const auto& b : errors.blocks) names += (names.empty() ? "" : ", ") + b;
      return names;
    }() << "), " << errors.evaluations << " onsets (linear propagation along the principal axes, docs/meanfield.md)\n";
  // One machine-readable line (errors 0: the laws carry no covariance).
  std::cout << std::setprecision(10) << "onset: phi_dst=" << onset.volume_fraction << " phi_dst_error=" << errors.errors[0]
            << " gamma_c=" << s.shear_rate << " gamma_c_error=" << errors.errors[1]
            << " rheology=\"" << (laws.name.empty() ? o.model.rheology : laws.name) << "\"\n";
  if (!o.csv.empty())
    write_atomically(o.csv, [&](std::ostream& out) {
      out << "phi_dst,phi_dst_error,shear_rate,shear_rate_error,pressure,inertial_number,force_ratio,effective_friction\n"
          << std::setprecision(12) << onset.volume_fraction << ',' << errors.errors[0] << ',' << s.shear_rate << ','
          << errors.errors[1] << ',' << s.pressure << ',' << s.inertial_number << ',' << s.force_ratio << ','
          << s.effective_friction << '\n';
    });
  return 0;
}

// ---------------------------------------------------------------------------------------
// fit: Eqs. (4)-(5) per mu_p, then the exponential forms across mu_p (Fig. 4).

struct FitOptions {
  std::string data;
  bool synthetic = false;
  mf::SyntheticCampaign campaign;
  bool free_i0 = false;
  double i0 = 0.5;
  std::string write_data;
  std::string write_rheology;  // the fitted laws as a rheology file
  std::string name;            // its name
  std::string csv;
};

std::string with_error(const mf::Estimate& e) {
  std::ostringstream s;
  s << std::setprecision(5) << e.value << " +- " << std::setprecision(2) << e.standard_error;
  return s.str();
}

int run_fit(const FitOptions& o) {
  require(o.synthetic != !o.data.empty(), "fit input", o.data.empty() ? "(none)" : "--data and --synthetic",
          "exactly one of --data FILE or --synthetic");
  require(o.write_data.empty() || o.synthetic, "write_data", o.write_data, "only with --synthetic");
  const auto truth = mf::CoulombianRheology::paper();
  const auto runs = o.synthetic ? mf::synthetic_campaign(truth, o.campaign) : read_rheology_runs(o.data);
  if (!o.write_data.empty()) write_rheology_runs(o.write_data, runs);
  const auto fits = mf::fit_runs(runs, {.free_inertial_scale = o.free_i0, .inertial_scale = o.i0});
  std::cout << "granrheo meanfield fit: " << runs.size() << " runs from "
            << (o.synthetic ? "synthetic data of the paper's laws (seed " + std::to_string(o.campaign.seed) + ")"
                            : o.data)
            << (o.free_i0 ? ", I0 free" : ", I0 = " + number_text(o.i0)) << "\n\nEq. (4)-(5) at each mu_p:\n"
            << std::setw(7) << "mu_p" << std::setw(7) << "points" << std::setw(22) << "mu_c" << std::setw(22)
            << "mu_inf" << std::setw(22) << "I0" << std::setw(22) << "phi_c" << std::setw(22) << "phi_m"
            << std::setw(10) << "rms mu" << std::setw(10) << "rms phi" << "\n";
  for (const auto& f : fits)
    std::cout << std::setprecision(4) << std::setw(7) << f.mu_p << std::setw(7) << f.points << std::setw(22)
              << with_error(f.mu_c) << std::setw(22) << with_error(f.mu_inf) << std::setw(22)
              << with_error(f.inertial_scale) << std::setw(22) << with_error(f.phi_c) << std::setw(22)
              << with_error(f.phi_m) << std::setprecision(3) << std::setw(10) << f.friction_rms << std::setw(10)
              << f.volume_fraction_rms << "\n";
  std::cout << "\nAcross mu_p (asymptote + amplitude exp(-rate mu_p), Fig. 4 caption):\n";
  if (fits.size() < 4) {
    std::cout << "(the exponential forms need runs at 4 or more mu_p: 3 parameters and a spare point; got " << fits.size()
              << ")\n";
  }
  require(o.write_rheology.empty() || fits.size() >= 4, "write_rheology", o.write_rheology,
          "only with runs at 4 or more mu_p (the laws across mu_p need them)");
  std::vector<std::string> notes;
  const mf::CoulombianRheologyFit laws =
      fits.size() >= 4 ? mf::fit_coulombian_rheology_relaxed(fits, &notes) : mf::CoulombianRheologyFit{};
  for (const auto& n : notes) std::cout << n << "\n";
  if (!o.write_rheology.empty()) {
    const std::string origin = o.synthetic ? "granrheo meanfield fit --synthetic (the paper's laws with noise, seed " +
                                                 std::to_string(o.campaign.seed) + ")"
                                           : "granrheo meanfield fit --data " + o.data;
    mf::write_rheology_file(o.write_rheology,
                            {.name = o.name.empty() ? (o.synthetic ? "synthetic" : o.data) : o.name,
                             .origin = origin, .laws = laws, .fits = fits});
    std::cout << "wrote " << o.write_rheology << "\n";
  }
  const mf::CoulombianRheology paper = mf::CoulombianRheology::paper();
  struct Row {
    std::string name;
    mf::Estimate estimate;
    double truth;
  };
  std::vector<Row> rows;
  if (fits.size() >= 4) {
    auto add = [&](const mf::ParameterLawFit& f, const mf::ExponentialLaw& t) {
      rows.push_back({f.name + (f.form == mf::LawForm::constant ? "" : " asymptote"), f.asymptote, t.asymptote});
      if (f.form == mf::LawForm::exponential) {
        rows.push_back({f.name + " amplitude", f.amplitude, t.amplitude});
        rows.push_back({f.name + " rate", f.rate, t.rate});
      }
    };
    add(laws.mu_c, paper.mu_c);
    add(laws.mu_inf, paper.mu_inf);
    add(laws.phi_c, paper.phi_c);
    add(laws.phi_m, paper.phi_m);
    rows.push_back({"I0", laws.inertial_scale, paper.inertial_scale});
    for (const auto& r : rows) {
      std::cout << std::setw(20) << r.name << std::setw(24) << with_error(r.estimate);
      if (o.synthetic && r.truth != 0.0)
        std::cout << "   true " << std::setprecision(6) << std::setw(7) << r.truth << ", off by "
                  << std::setprecision(3) << 100.0 * (r.estimate.value / r.truth - 1.0) << "%";
      std::cout << "\n";
    }
  }
  if (!o.csv.empty())
    write_atomically(o.csv, [&](std::ostream& out) {
      out << "level,parameter,mu_p,value,standard_error\n" << std::setprecision(12);
      for (const auto& f : fits) {
        const std::pair<const char*, mf::Estimate> p[] = {{"mu_c", f.mu_c}, {"mu_inf", f.mu_inf}, {"I0", f.inertial_scale},
                                                          {"phi_c", f.phi_c}, {"phi_m", f.phi_m}};
        for (const auto& [name, e] : p)
          out << "run," << name << ',' << f.mu_p << ',' << e.value << ',' << e.standard_error << '\n';
      }
      for (const auto& r : rows)
        out << "law," << r.name << ",," << r.estimate.value << ',' << r.estimate.standard_error << '\n';
    });
  return 0;
}

}  // namespace

void add_meanfield_command(CLI::App& app) {
  CLI::App* mf_cmd = app.add_subcommand(
      "meanfield", "Mean-field model of the non-Coulombian rheology (seed paper Sec. V)");
  mf_cmd->require_subcommand(1);

  auto p = std::make_shared<PressureOptions>();
  CLI::App* pressure = mf_cmd->add_subcommand("pressure", "mu(I, F*/Pd^2) and phi(I, F*/Pd^2), Eqs. (2)-(3)");
  add_model_options(pressure, p->model);
  pressure->add_option("--force-ratio", p->force_ratios, "F*/(P d^2) values")->delimiter(',')->capture_default_str();
  pressure->add_option("--i-min", p->i_min, "[-] smallest inertial number")->capture_default_str();
  pressure->add_option("--i-max", p->i_max, "[-] largest inertial number")->capture_default_str();
  pressure->add_option("--points", p->points, "inertial numbers per F*/(P d^2), log-spaced")->capture_default_str();
  pressure->add_option("--csv", p->csv, "write the table as CSV");
  pressure->callback([p]() { throw CLI::RuntimeError(run_pressure(*p)); });

  auto v = std::make_shared<VolumeOptions>();
  CLI::App* volume = mf_cmd->add_subcommand(
      "volume", "P/(rho_p d^2 gd^2) against Gamma = gd d^2/sqrt(F*/rho_p) at fixed phi, every branch");
  add_model_options(volume, v->model);
  add_soft_options(volume, v->soft);
  volume->add_option("--phi", v->phi, "volume fractions")->delimiter(',')->capture_default_str();
  volume->add_option("--gamma-min", v->gamma_min, "[-] smallest Gamma printed")->capture_default_str();
  volume->add_option("--gamma-max", v->gamma_max, "[-] largest Gamma printed")->capture_default_str();
  volume->add_option("--points", v->points, "points per curve (uniform in ln P), besides the folds")->capture_default_str();
  volume->add_option("--csv", v->csv, "write all curves as CSV");
  volume->callback([v]() { throw CLI::RuntimeError(run_volume(*v)); });

  auto on = std::make_shared<OnsetOptions>();
  CLI::App* onset = mf_cmd->add_subcommand("onset", "phi_DST where the flow curve turns vertical, and Gamma_c");
  add_model_options(onset, on->model);
  add_soft_options(onset, on->soft);
  onset->add_option("--phi-min", on->phi_min, "lower end of the search (default: automatic)");
  onset->add_option("--phi-max", on->phi_max, "upper end of the search (default: just below phi_c(mu2))");
  onset->add_option("--csv", on->csv, "write the onset as CSV");
  onset->callback([on]() { throw CLI::RuntimeError(run_onset(*on)); });

  auto f = std::make_shared<FitOptions>();
  CLI::App* fit = mf_cmd->add_subcommand(
      "fit", "Fit Eqs. (4)-(5) per mu_p, then their parameters across mu_p (Fig. 4)");
  fit->add_option("--data", f->data, "file of rows 'mu_p, I, mu, phi[, mu_err, phi_err]'");
  fit->add_flag("--synthetic", f->synthetic, "fit synthetic noisy data drawn from the paper's laws");
  fit->add_option("--noise-mu", f->campaign.friction_noise, "synthetic: noise on mu")->capture_default_str();
  fit->add_option("--noise-phi", f->campaign.volume_fraction_noise, "synthetic: noise on phi")->capture_default_str();
  fit->add_option("--seed", f->campaign.seed, "synthetic: random seed")->capture_default_str();
  fit->add_option("--points-per-run", f->campaign.points_per_run, "synthetic: inertial numbers per run")->capture_default_str();
  fit->add_option("--synthetic-mu-p", f->campaign.mu_p, "synthetic: mu_p of the runs")->delimiter(',')->capture_default_str();
  fit->add_option("--write-data", f->write_data, "synthetic: also write the data (format of --data)");
  fit->add_flag("--free-i0", f->free_i0, "fit I0 of Eq. (4) too (otherwise held at --i0)");
  fit->add_option("--i0", f->i0, "[-] I0 when held fixed")->capture_default_str();
  fit->add_option("--csv", f->csv, "write the fitted parameters as CSV");
  fit->add_option("--write-rheology", f->write_rheology, "write the fitted laws as a rheology file (for --rheology)");
  fit->add_option("--name", f->name, "name of that rheology (default: the data file)");
  fit->callback([f]() { throw CLI::RuntimeError(run_fit(*f)); });
}

}  // namespace granrheo::apps
