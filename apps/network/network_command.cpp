#include "apps/network/network_command.hpp"

#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/common/python.hpp"
#include "apps/network/network_file.hpp"
#include "apps/network/run_analysis.hpp"
#include "core/errors.hpp"
#include "meanfield/force_statistics_set.hpp"

namespace granrheo::apps {

namespace {

struct NetworkCommandOptions {
  std::vector<std::string> runs;
  std::string snapshot = "all";
  std::string output = "network";
  std::string law;  // trial law: tanh | step
  TrialLaw trial;
  int rattler_threshold = kDefaultRattlerThreshold;
  bool no_plot = false;
  std::string write_forces;  // force statistics file for the mean field (--forces)
};

void print_run(const NetworkRunResult& r) {
  const auto& s = r.summary;
  std::cout << "\n# " << r.run.path << ": " << s.snapshots << " snapshots, " << s.contacts
            << " contacts; I = " << r.run.inertial_number << " +- " << r.run.inertial_number_error
            << ", P = " << r.run.pressure << " Pa\n";
  std::cout << std::left << std::setw(32) << "quantity" << std::right << std::setw(14) << "mean"
            << std::setw(12) << "error" << "  unit\n";
  for (const auto& v : named_values(s)) {
    if (!v.value.measured()) continue;
    std::cout << std::left << std::setw(32) << v.name << std::right << std::setw(14)
              << std::setprecision(6) << v.value.mean << std::setw(12) << std::setprecision(2)
              << v.value.error << "  " << v.unit << "\n";
  }
  std::cout << std::setprecision(4) << "  <Fn>/(P d^2) = " << s.mean_normal_force_ratio.mean
            << " +- " << s.mean_normal_force_ratio.error << " against Eq. (8), 1.2 + 23 I^2 = "
            << 1.2 + 23.0 * r.run.inertial_number * r.run.inertial_number << "\n";
  const auto& f = r.friction;
  std::cout << std::setprecision(4) << "  effective friction, law " << f.law << ":\n"
            << "    mu~_p over the stored contacts (empirical)      " << f.empirical << "\n";
  if (f.force_dependent)
    std::cout << "    mu~_p of the law over the measured forces        " << f.measured_forces << "\n"
              << "    mean field, F*/(P d^2) = " << f.force_ratio << ", F0 of Eq. (8) at the run's I:\n"
              << "      exponential P(F) (Eq. 7): mu~_p = " << f.exponential << ", mu = " << f.mu_exponential
              << ", phi = " << f.phi_exponential << "\n"
              << "      measured P(F) shape:      mu~_p = " << f.measured_shape << ", mu = "
              << f.mu_measured_shape << ", phi = " << f.phi_measured_shape << "\n"
              << "      the run measured:                          mu = " << f.mu_run << ", phi = " << f.phi_run << "\n";
}

// PNG through matplotlib (Debian python3-matplotlib, python3-h5py); skipped with a note if absent.
void plot(const std::string& h5, const std::string& png) {
  if (run_python_plot("plot_force_network.py", {h5, png}, 1, png) == 0) {
    std::cout << "wrote " << png << "\n";
    return;
  }
  std::cout << "no PNG: no Python with h5py and matplotlib, or the plot failed (see above; "
               "apt-get install python3-h5py python3-matplotlib)\n";
}

// The runs' <Fn>/(P d^2) at their I and their forces divided by their own mean, as the mean
// field's force statistics (meanfield/force_statistics_set.hpp): pressure-imposed runs only.
void write_forces_file(const std::string& path, const std::vector<NetworkRunResult>& results) {
  std::vector<meanfield::MeasuredMeanForce> points;
  std::vector<double> normalised;
  std::string runs;
  for (const auto& r : results) {
    const auto& s = r.summary;
    if (!s.mean_normal_force_ratio.measured() || !(s.mean_normal_force.mean > 0.0))
      throw InputError("--write-forces: run " + r.run.path +
                       " has no <Fn>/(P d^2) (a run under imposed pressure is needed, with contacts)");
    points.push_back({r.run.inertial_number, s.mean_normal_force_ratio.mean, s.mean_normal_force_ratio.error,
                      r.run.scene.friction.mu, r.run.pressure});
    for (double fn : s.pooled_normal_forces) normalised.push_back(fn / s.mean_normal_force.mean);
    runs += (runs.empty() ? "" : " ") + r.run.path;
  }
  meanfield::ForceStatisticsSet set = meanfield::measure_force_statistics(points, normalised);
  set.name = path;
  set.origin = "granrheo network --write-forces: " + runs;
  meanfield::write_force_statistics_file(path, set);
  std::cout << "\nwrote " << path << ": F0/(P d^2) = " << set.mean_force.constant << " + " << set.mean_force.inertial
            << " I^2" << (set.inertial_held ? " (the I^2 term came out negative: held at 0)" : "") << ", shape from "
            << set.shape_contacts << " contacts (granrheo meanfield ... --forces " << path << ")\n";
}

int run_network(const NetworkCommandOptions& o) {
  const std::optional<TrialLaw> trial = trial_law(o.law, o.trial);
  std::vector<NetworkRunResult> results;
  for (const auto& path : o.runs) results.push_back(analyse_run(path, o.snapshot, o.rattler_threshold, trial));
  for (const auto& r : results) print_run(r);
  if (!o.write_forces.empty()) write_forces_file(o.write_forces, results);
  write_network_h5(o.output + ".h5", results);
  write_network_csv(o.output + ".csv", results);
  std::cout << "\nwrote " << o.output << ".h5 and " << o.output << ".csv\n";
  if (!o.no_plot) plot(o.output + ".h5", o.output + ".png");
  return 0;
}

}  // namespace

void add_network_command(CLI::App& app) {
  auto opt = std::make_shared<NetworkCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "network", "Contact-network analysis of runs' contact snapshots (docs/network.md)");
  cmd->add_option("runs", opt->runs, "run files (HDF5) with contact snapshots")->required();
  cmd->add_option("--snapshot", opt->snapshot, "all (after the transient) or an index");
  cmd->add_option("--output", opt->output, "output stem: STEM.h5, STEM.csv, STEM.png");
  cmd->add_option("--law", opt->law, "force-dependent law to evaluate on the measured forces: tanh | step");
  cmd->add_option("--mu1", opt->trial.mu1, "[-] mu_1 of --law");
  cmd->add_option("--mu2", opt->trial.mu2, "[-] mu_2 of --law");
  cmd->add_option("--critical-force-pd2", opt->trial.critical_force_pd2, "[-] F*/(P d^2) of --law")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--transition-width-ratio", opt->trial.transition_width_ratio, "[-] S*/F* of --law (tanh)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rattler-threshold", opt->rattler_threshold, "a free grain with fewer contacts is a rattler")
      ->check(CLI::Range(1, 12));
  cmd->add_flag("--no-plot", opt->no_plot, "do not write the PNG");
  cmd->add_option("--write-forces", opt->write_forces,
                  "write the runs' F0(I) and P(Fn/F0) as a force statistics file for the mean field (3 runs or more)");
  cmd->callback([opt]() { throw CLI::RuntimeError(run_network(*opt)); });
}

}  // namespace granrheo::apps
