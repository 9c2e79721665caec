#include "apps/figures/figure_command.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/common/output_file.hpp"
#include "apps/common/python.hpp"
#include "apps/figures/figures.hpp"
#include "apps/sweep/sweep_runner.hpp"
#include "apps/sweep/work_queue.hpp"
#include "core/errors.hpp"

namespace granrheo::apps {

const std::vector<FigureApp>& figure_apps() {
  static const std::vector<FigureApp> apps = {
      {"fig1", "the friction law of Eq. (1) and a section of the shear cell", fig1_plan, fig1_build},
      {"fig2", "pressure-imposed mu(I), phi(I): constant mu_p and the tanh law at several F*/(P d^2)", fig2_plan, fig2_build, true},
      {"fig3", "volume-imposed P/(rho d^2 gdot^2): F*/(E d^2) family, collapse, S-curves and DST with up/down sweeps",
       fig3_plan, fig3_build, true},
      {"fig4", "constant mu_p from 0.05 to 0.9: mu(I), phi(I), fitted mu_c, mu_inf, phi_c, phi_m", fig4_plan, fig4_build},
      {"fig5", "P(Fn) and <Fn>/(P d^2) against I with Eq. (8); P/E against the reduced rate with Eq. (9)", fig5_plan,
       fig5_build},
      {"s-curve", "beyond the paper: imposed shear stress on the unstable middle branch of the S-curve, beside "
                  "rate-imposed up/down sweeps and the mean field", s_curve_plan, s_curve_build, true},
      {"dst-onset", "beyond the paper: phi_DST of this cell at imposed stress, 0.002 apart in bulk phi, beside the "
                    "paper's and the cell's own mean field", dst_onset_plan, dst_onset_build, true},
  };
  return apps;
}

namespace {

namespace fs = std::filesystem;

struct FigureOptions {
  std::string name;
  std::string preset = "quick";
  std::string out;
  bool no_plot = false;
  bool draw_only = false;  // draw from the finished points, run and write no sweep
  std::string rheology, forces;  // the cell's own fits (default: found in DIR)
  SweepOptions sweep;
};

const FigureApp& find_app(const std::string& name) {
  std::string names;
  for (const auto& a : figure_apps()) {
    if (a.name == name) return a;
    names += (names.empty() ? "" : ", ") + a.name;
  }
  throw InputError("figure " + name + " is not a known figure: allowed " + names);
}

/// Writes a sweep's base scene and sweep file into `dir` and runs it there; with `draw_only`
/// the sweep of an earlier invocation in `dir` is read as it stands (it may still be running).
SweepSpec run_in(const std::string& dir, const FigurePlan& plan, const SweepOptions& options, bool draw_only, int& status) {
  status = 0;
  if (draw_only) {
    const std::string sweep_file = (fs::path(dir) / "sweep.toml").string();
    if (!fs::exists(sweep_file))
      throw InputError("--draw-only with --out " + dir + " is invalid: " + sweep_file +
                       " is missing: allowed the folder of an earlier invocation of this figure");
    return load_sweep(sweep_file, dir);
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError("--out " + dir + " cannot be created: allowed a folder this user can create and write");
  write_atomically((fs::path(dir) / "base.toml").string(), [&](std::ostream& s) { s << plan.base_scene; });
  const std::string sweep_text = "scene = \"base.toml\"\noutput = \".\"\n" + plan.sweep;
  const std::string sweep_file = (fs::path(dir) / "sweep.toml").string();
  write_atomically(sweep_file, [&](std::ostream& s) { s << sweep_text; });
  SweepSpec spec = parse_sweep(sweep_text, sweep_file, dir, dir);
  status = run_sweep(spec, options, std::cout);
  return spec;
}

class Stages final : public FigureStages {
 public:
  Stages(std::string dir, const SweepOptions& options, bool draw_only)
      : dir_(std::move(dir)), options_(options), draw_only_(draw_only) {}
  SweepSpec run(const std::string& name, const FigurePlan& plan) override {
    if (launched_rank() == 0) std::cout << "stage " << name << ":\n";
    int status = 0;
    SweepSpec spec = run_in((fs::path(dir_) / name).string(), plan, options_, draw_only_, status);
    if (status != 0 && status != 4) throw CLI::RuntimeError(status);  // interrupted
    specs_.push_back(spec);
    return spec;
  }
  const std::vector<SweepSpec>& specs() const { return specs_; }

 private:
  std::string dir_;
  const SweepOptions& options_;
  bool draw_only_;
  std::vector<SweepSpec> specs_;
};

/// [s] CPU time of the finished points of the sweeps.
double points_cpu_seconds(const std::vector<SweepSpec>& sweeps) {
  double cpu = 0.0;
  for (const auto& spec : sweeps)
    for (const auto& r : finished_points(spec)) {
      const auto it = r.record.numeric_attributes.find("cpu_seconds");
      if (it != r.record.numeric_attributes.end()) cpu += it->second;
    }
  return cpu;
}

int figure(const FigureOptions& o) {
  const FigureApp& app = find_app(o.name);
  const FigurePreset preset = parse_preset(o.preset);
  const std::string dir = o.out.empty() ? app.name + "_" + o.preset : o.out;
  const auto start = std::chrono::steady_clock::now();
  const bool root = launched_rank() == 0;  // under mpirun, rank 0 draws the figure
  if (root) std::cout << "granrheo figure " << app.name << " (" << o.preset << "): " << app.summary << "\n";
  Stages stages(dir, o.sweep, o.draw_only);
  const FigurePlan plan = app.plan(preset, stages);
  int status = 0;
  const SweepSpec spec = run_in(dir, plan, o.sweep, o.draw_only, status);
  if (o.sweep.estimate_only || !root) return o.sweep.estimate_only ? 0 : status;
  if (status != 0 && status != 4) return status;  // interrupted

  require(app.own_mean_field || (o.rheology.empty() && o.forces.empty()), "--rheology/--forces",
          o.rheology.empty() ? o.forces : o.rheology, "only for fig2, fig3, s-curve and dst-onset (the figures with a mean field)");
  const FigureInputs inputs = app.own_mean_field ? FigureInputs::find(dir, o.preset, o.rheology, o.forces) : FigureInputs{};
  const FigureData data = app.build(spec, preset, inputs);
  write_figure_data(data, dir);
  const std::string stem = (fs::path(dir) / app.name).string();
  std::cout << "wrote " << stem << ".h5 and " << stem << ".csv" << std::endl;
  int plot = 0;
  if (!o.no_plot) {
    plot = run_python_script("plot_figure.py", {stem + ".h5", stem});
    if (plot != 0) std::cout << "no PNG/PDF: the plot failed (see above)\n";
  }
  std::cout << "\n" << data.title << "\n" << data.question << "\n";
  for (const auto& line : data.findings) std::cout << "  " << line << "\n";
  std::vector<SweepSpec> all = stages.specs();
  all.push_back(spec);
  const double cpu = points_cpu_seconds(all);
  std::size_t count = 0;
  for (const auto& sw : all) count += sw.points.size();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << std::setprecision(3) << "cost: " << count << " points, CPU " << cpu
            << " s over all points (this and earlier invocations), wall " << wall << " s this invocation\n";
  if (plot != 0) return 5;
  return status;
}

}  // namespace

void add_figure_command(CLI::App& app) {
  auto opt = std::make_shared<FigureOptions>();
  std::string names;
  for (const auto& a : figure_apps()) names += (names.empty() ? "" : ", ") + a.name + " (" + a.summary + ")";
  CLI::App* cmd = app.add_subcommand("figure", "Reproduce a figure of the seed paper: runs its sweep (reusing "
                                               "finished points), writes CSV + HDF5, renders PNG + PDF");
  cmd->add_option("name", opt->name, "figure: " + names)->required();
  cmd->add_option("--preset", opt->preset, "smoke (seconds), quick (10 d cell), paper (20 d cell, a cluster)");
  cmd->add_option("--out", opt->out, "output folder (default NAME_PRESET)");
  cmd->add_option("--jobs", opt->sweep.jobs, "points at once (default: all cores)")->check(CLI::Range(1, 4096));
  cmd->add_option("--threads", opt->sweep.threads, "threads per point (default: cores / jobs)")->check(CLI::Range(1, 4096));
  cmd->add_flag("--estimate", opt->sweep.estimate_only, "print the points and the estimated cost, run nothing");
  cmd->add_flag("--retry-failed", opt->sweep.retry_failed, "rerun the points that failed before");
  cmd->add_flag("--no-plot", opt->no_plot, "write the data only");
  cmd->add_flag("--draw-only", opt->draw_only,
                "draw from the points finished so far in --out, run nothing (the sweep may be running elsewhere)")
      ->excludes(cmd->get_option("--estimate"))
      ->excludes(cmd->get_option("--retry-failed"));
  cmd->add_option("--rheology", opt->rheology,
                  "the cell's own Coulombian laws for the second mean field (default: DIR/rheology.toml of fig4, if present)");
  cmd->add_option("--forces", opt->forces,
                  "the cell's own force statistics for it (default: DIR/forces.toml of fig5, if present)");
  cmd->callback([opt]() { throw CLI::RuntimeError(figure(*opt)); });
}

}  // namespace granrheo::apps
