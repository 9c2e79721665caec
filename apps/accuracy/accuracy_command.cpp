#include "apps/accuracy/accuracy_command.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "apps/accuracy/accuracy_analysis.hpp"
#include "apps/accuracy/collision_errors.hpp"
#include "apps/common/output_file.hpp"
#include "apps/common/python.hpp"
#include "apps/common/scene_options.hpp"
#include "apps/sweep/point_files.hpp"
#include "apps/sweep/sweep_runner.hpp"
#include "core/errors.hpp"
#include "rheometer/run_cost.hpp"
#include "rheometer/run_file.hpp"

namespace granrheo::apps {

namespace {

namespace fs = std::filesystem;

struct AccuracyOptions {
  std::string scene;
  SceneOverrides overrides;
  std::string knob;
  std::vector<double> values;
  std::string out;
  bool no_plot = false;
  SweepOptions sweep;
};

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

/// The sweep of the knob's runs, in TOML: one explicit point per value that runs.
std::string sweep_text(const KnobPlan& plan) {
  std::ostringstream s;
  s << "# granrheo accuracy --knob " << knob_name(plan.knob) << "\nscene = \"" << knob_name(plan.knob)
    << "_base.toml\"\noutput = \".\"\n";
  for (const auto& p : plan.points) {
    if (p.name.empty()) continue;
    s << "\n[[points]]\nname = " << quoted(p.name) << "\nset = [";
    for (std::size_t k = 0; k < p.set.size(); ++k) s << (k ? ", " : "") << quoted(p.set[k]);
    s << "]\nunset = [";
    for (std::size_t k = 0; k < p.unset.size(); ++k) s << (k ? ", " : "") << quoted(p.unset[k]);
    s << "]\n";
  }
  return s.str();
}

std::string percent(double x, int digits = 2) {
  std::ostringstream s;
  s << std::setprecision(digits) << 100.0 * x << "%";
  return s.str();
}

std::string value_text(const KnobRow& r) {
  if (r.rigid) return "rigid";
  std::ostringstream s;
  s << std::setprecision(4) << r.value;
  return s.str();
}

void print_table(const KnobPlan& plan, const std::vector<KnobRow>& rows, std::ostream& out) {
  out << "\n" << plan.axis << "; per observable: systematic +- its error, statistical (relative)\n"
      << std::left << std::setw(12) << "value" << std::right << std::setw(9) << "CPU s" << std::setw(9) << "est.";
  for (const auto& o : accuracy_observables()) out << std::setw(32) << o.label;
  out << "\n";
  for (const auto& r : rows) {
    out << std::left << std::setw(12) << (value_text(r) + (r.reference ? " (ref)" : "")) << std::right << std::fixed
        << std::setprecision(1) << std::setw(9) << r.cpu_seconds << std::setw(9) << r.estimated_cpu << std::defaultfloat;
    for (const auto& e : r.errors) {
      std::ostringstream cell;
      cell << std::showpos << std::setprecision(2) << 100.0 * e.systematic << std::noshowpos << " +- "
           << 100.0 * e.systematic_error << "%, " << 100.0 * e.statistical << "%";
      out << std::setw(32) << cell.str();
    }
    out << "\n";
  }
}

/// What the front shows, one line per finding.
std::vector<std::string> findings(const KnobPlan& plan, const std::vector<KnobRow>& rows,
                                  const std::vector<ObservableFront>& fronts) {
  std::vector<std::string> f;
  const auto& obs = accuracy_observables();
  auto line = [&](std::ostringstream& s) { f.push_back(s.str()); };
  for (std::size_t o = 0; o < obs.size(); ++o) {
    const ObservableFront& fr = fronts[o];
    std::ostringstream s;
    s << std::setprecision(3) << obs[o].label << ": ";
    if (plan.knob == Knob::strain) {
      if (fr.law) {
        const auto& law = *fr.law;
        s << "statistical error = " << percent(law.prefactor, 3) << " / sqrt(strain) (from the averages over at least "
          << "1/8 of the longest; free fit over all: exponent " << fr.free_exponent
          << ", shallower where short averages underestimate their error); averaging strain for 1% / 3% / 10%: "
          << law.inverse(0.01) << " / " << law.inverse(0.03) << " / " << law.inverse(0.10);
      } else {
        s << "too few points to fit the statistical error";
      }
      line(s);
      continue;
    }
    if (plan.knob == Knob::skin) {
      double worst = 0.0;
      for (const auto& r : rows)
        if (r.errors[o].systematic_error > 0.0) worst = std::max(worst, std::abs(r.errors[o].systematic) / r.errors[o].systematic_error);
      s << "unchanged by the skin: largest |difference| " << worst << " sigma (";
      s << (worst < 3.0 ? "within" : "NOT within") << " 3 sigma)";
      line(s);
      continue;
    }
    s << fr.resolved << " of " << rows.size() - 1 << " values differ from the reference by more than 2 sigma";
    if (fr.law) {
      const auto& law = *fr.law;
      s << "; |systematic| = " << percent(law.prefactor, 3) << " x ("
        << (plan.knob == Knob::stiffness ? "P/E" : plan.knob == Knob::cell ? "d/L" : plan.knob == Knob::cd_step ? "gamma_dot h" : "dt/t_R")
        << ")^" << law.exponent << " (+-" << law.exponent_error << ")";
      const double at = law.inverse(0.005);
      if (plan.knob == Knob::dt) s << "; exceeds 0.5% at dt/t_R = " << at;
      if (plan.knob == Knob::cd_step) s << "; exceeds 0.5% at gamma_dot h = " << at;
      if (plan.knob == Knob::stiffness) s << "; exceeds 0.5% below E/P = " << 1.0 / at;
      if (plan.knob == Knob::cell) s << "; exceeds 0.5% below L = " << 1.0 / at << " d";
    } else if (fr.resolved == 0) {
      s << "; none resolved: |systematic| below " << percent(fr.largest_upper_bound) << " (95% bound) at every value";
    }
    for (const auto& r : rows)
      if (!r.reference && !r.rigid && r.errors[o].resolved())
        s << "; " << percent(r.errors[o].systematic) << " +- " << percent(r.errors[o].systematic_error) << " at "
          << r.value;
    line(s);
  }
  // Cost, and the estimate made before each run.
  std::vector<double> ratio;
  for (const auto& r : rows)
    if (r.estimated_wall > 0.0 && r.wall_seconds > 0.0) ratio.push_back(r.wall_seconds / r.estimated_wall);
  if (!ratio.empty()) {
    std::sort(ratio.begin(), ratio.end());
    std::ostringstream s;
    double lo = INFINITY, hi = 0.0;
    for (const auto& r : rows) lo = std::min(lo, r.cpu_seconds), hi = std::max(hi, r.cpu_seconds);
    s << std::setprecision(3) << "cost: CPU " << lo << " s to " << hi << " s; measured / estimated wall " << ratio.front() << " to " << ratio.back() << " (median "
      << ratio[ratio.size() / 2] << ")";
    line(s);
  }
  for (const auto& r : rows)
    if (r.rigid) {
      std::ostringstream s;
      s << std::setprecision(3) << "rigid engine (E -> infinity): mu " << percent(r.errors[0].systematic) << " +- "
        << percent(r.errors[0].systematic_error) << ", P/(rho d^2 gdot^2) " << percent(r.errors[2].systematic) << " +- "
        << percent(r.errors[2].systematic_error) << " from the stiffest soft grains, for " << r.cpu_seconds << " CPU s";
      line(s);
    }
  return f;
}

int accuracy(const AccuracyOptions& o) {
  const rheometer::Scene scene = rheometer::load_scene(o.scene, o.overrides.list());
  const Knob knob = parse_knob(o.knob);
  const KnobPlan plan = plan_knob(knob, scene, o.values);
  const std::string dir = o.out.empty() ? "accuracy_" + knob_name(knob) : o.out;
  std::cout << "granrheo accuracy --knob " << knob_name(knob) << " (" << scene.source << "): " << plan.question << "\n";
  // One folder may hold every knob: each writes its own base scene and sweep file, and its
  // points' names start with the knob. --estimate writes nothing there: its files go to a
  // temporary folder, removed at the end.
  const std::string files_dir =
      o.sweep.estimate_only
          ? (fs::temp_directory_path() / ("granrheo-accuracy-" + std::to_string(::getpid()))).string()
          : dir;
  std::error_code ec;
  fs::create_directories(files_dir, ec);
  if (ec || !fs::is_directory(files_dir))
    throw InputError("--out " + files_dir + " cannot be created: allowed a folder this user can create and write");
  struct Cleanup {
    std::string path;
    ~Cleanup() {
      std::error_code ignored;
      if (!path.empty()) fs::remove_all(path, ignored);
    }
  } cleanup{o.sweep.estimate_only ? files_dir : ""};
  const std::string base = rheometer::scene_to_toml(scene);
  write_atomically((fs::path(files_dir) / (knob_name(knob) + "_base.toml")).string(), [&](std::ostream& s) { s << base; });
  const std::string text = sweep_text(plan);
  const std::string sweep_file = (fs::path(files_dir) / (knob_name(knob) + "_sweep.toml")).string();
  write_atomically(sweep_file, [&](std::ostream& s) { s << text; });
  const SweepSpec spec = parse_sweep(text, sweep_file, files_dir, dir);

  // What each run is expected to cost, with the threads the sweep will give it.
  const int cores = omp_get_num_procs();
  const int jobs = o.sweep.jobs > 0 ? o.sweep.jobs : cores;
  const int threads = o.sweep.threads > 0 ? o.sweep.threads : std::max(1, cores / jobs);
  const auto calibration = rheometer::load_calibration(rheometer::calibration_path());
  std::vector<double> est_cpu(plan.points.size()), est_wall(plan.points.size());
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    if (plan.points[k].name.empty()) continue;
    std::vector<std::string> over;
    for (const auto& u : plan.points[k].unset) over.push_back("~" + u);
    over.insert(over.end(), plan.points[k].set.begin(), plan.points[k].set.end());
    over.push_back("threads=" + std::to_string(threads));
    const auto e = rheometer::estimate_cost(rheometer::parse_scene(base, scene.source, over), calibration);
    est_cpu[k] = e.cpu_seconds, est_wall[k] = e.wall_seconds;
  }
  const int status = run_sweep(spec, o.sweep, std::cout);
  if (o.sweep.estimate_only) return 0;
  if (status != 0 && status != 4) return status;  // interrupted

  const PointFiles files(spec.output);
  std::vector<std::optional<rheometer::RunRecord>> records(plan.points.size());
  for (std::size_t k = 0; k < plan.points.size(); ++k)
    if (!plan.points[k].name.empty() && files.status(plan.points[k].name) == PointStatus::done)
      records[k] = rheometer::read_run_file(files.result(plan.points[k].name));
  const std::vector<KnobRow> rows = knob_rows(plan, records, est_cpu, est_wall);
  if (rows.empty())
    throw SimulationError("granrheo accuracy: the reference run (" + plan.points[plan.reference].name +
                          ") did not finish, so no error can be measured; see " + dir + "/points/*.log");
  const std::string stem = (fs::path(dir) / ("accuracy_" + knob_name(knob))).string();
  write_knob_csv(stem + ".csv", plan, rows);
  std::string collisions;
  if (knob == Knob::dt) {
    std::vector<double> fractions;
    for (const auto& p : plan.points) fractions.push_back(p.value);
    const auto c = collision_errors(scene, fractions);
    collisions = (fs::path(dir) / "collisions_dt.csv").string();
    write_collision_csv(collisions, c, collision_impact_speed(scene));
    std::cout << "\nbinary collision (head-on at " << collision_impact_speed(scene)
              << " m/s): dt/t_R, steps in contact, error of e, error of t_c\n";
    for (const auto& r : c)
      std::cout << "  " << r.dt_fraction << "  " << r.steps_in_contact << "  " << percent(r.restitution_error, 3)
                << "  " << percent(r.contact_time_error, 3) << "\n";
  }
  const auto fronts = knob_fronts(plan, rows);
  print_table(plan, rows, std::cout);
  auto found = findings(plan, rows, fronts);
  for (const auto& p : plan.points)
    if (!p.name.empty() && files.status(p.name) == PointStatus::failed) {
      std::string why = files.failure_message(p.name);
      if (why.size() > 160) why = why.substr(0, 157) + "...";
      std::ostringstream v;
      v << std::setprecision(4) << p.value;
      found.push_back("value " + (p.rigid ? std::string("rigid") : v.str()) + " did not finish: " + why);
    }
  write_atomically(stem + ".txt", [&](std::ostream& s) {
    s << plan.question << "\n";
    for (const auto& l : found) s << "  " << l << "\n";
  });
  std::cout << "\n" << plan.question << "\n";
  for (const auto& l : found) std::cout << "  " << l << "\n";
  std::cout << "wrote " << stem << ".csv and " << stem << ".txt" << (collisions.empty() ? "" : " and " + collisions) << "\n";
  if (!o.no_plot) {
    std::vector<std::string> args = {stem + ".csv", stem + ".png", knob_name(knob)};
    if (!collisions.empty()) args.push_back(collisions);
    if (run_python_plot("plot_accuracy.py", args, 1, stem + ".png") == 0) {
      std::cout << "wrote " << stem << ".png\n";
    } else {
      std::cout << "no PNG: the plot failed (see above)\n";
      return 5;
    }
  }
  return status;
}

}  // namespace

void add_accuracy_command(CLI::App& app) {
  auto opt = std::make_shared<AccuracyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "accuracy", "What accuracy costs: run a scene at several values of one knob and plot the error of mu, phi "
                  "and P/(rho d^2 gdot^2) against CPU seconds (docs/accuracy.md)");
  cmd->add_option("scene", opt->scene, "scene file")->required();
  add_scene_overrides(cmd, opt->overrides);
  cmd->add_option("--knob", opt->knob, "dt | stiffness | cell | strain | skin | cd_step (contact dynamics' gamma_dot h)")->required();
  cmd->add_option("--values", opt->values,
                  "the knob's values (dt/t_R, E/P, L/d, averaging strain, skin/d); default: the issue's ranges")
      ->delimiter(',');
  cmd->add_option("--out", opt->out, "folder (default accuracy_KNOB); finished runs in it are not rerun");
  cmd->add_flag("--no-plot", opt->no_plot, "write the CSV and the findings only");
  cmd->add_option("--jobs", opt->sweep.jobs, "runs at once (default: all cores)");
  cmd->add_option("--threads", opt->sweep.threads, "OpenMP threads per run (default: cores / jobs)");
  cmd->add_flag("--estimate", opt->sweep.estimate_only, "print the runs and their estimated cost, run nothing");
  cmd->callback([opt]() { throw CLI::RuntimeError(accuracy(*opt)); });
}

}  // namespace granrheo::apps
