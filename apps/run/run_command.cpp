#include "apps/run/run_command.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/accuracy/targets.hpp"
#include "apps/common/scene_options.hpp"
#include "apps/run/run_and_write.hpp"
#include "core/errors.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "rheometer/checkpoint_archive.hpp"
#include "rheometer/interrupt.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/engine_choice.hpp"
#include "rheometer/run_cost.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {

namespace {

struct RunOptions {
  std::string scene;
  SceneOverrides overrides;
  bool quiet = false;
  bool resume = false;
  bool estimate_only = false;
  double target_error = 0.0;   ///< with --estimate: the cheapest settings for this relative error
  double budget_seconds = 0.0; ///< [s] wall, with --target-error
  std::string fronts;          ///< folder of accuracy_KNOB.csv fronts ("" : the shipped ones)
};

std::string clock_text(double seconds) {
  std::ostringstream s;
  const long t = std::lround(seconds);
  s << t / 3600 << ':' << std::setw(2) << std::setfill('0') << (t / 60) % 60 << ':' << std::setw(2)
    << t % 60;
  return s.str();
}

void print_progress(const rheometer::RunProgress& p) {
  std::ostringstream line;
  line << std::fixed;
  if (p.stage == "compression") {
    line << "[compression] " << clock_text(p.wall_seconds) << "  P_top = " << std::setprecision(1)
         << p.pressure << " Pa  phi_global = " << std::setprecision(4) << p.volume_fraction;
  } else {
    line << "[shear] strain " << std::setprecision(2) << p.strain << " / " << p.target_strain
         << "  elapsed " << clock_text(p.wall_seconds) << "  ETA " << clock_text(p.eta_seconds)
         << "  mu = " << std::setprecision(4) << p.mu << "  phi = " << p.volume_fraction
         << "  I = " << std::setprecision(4) << p.inertial_number << "  P = " << std::setprecision(1)
         << p.pressure << " Pa";
  }
  std::cout << line.str() << std::endl;
}

void print_summary(const rheometer::RunOutcome& out) {
  if (out.interrupted_by != 0)
    std::cout << "\nINTERRUPTED by signal " << out.interrupted_by << " at strain "
              << out.record.final_state.strain
              << ": the values below are those of the samples so far, not of the whole run\n";
  std::cout << "\nsteady state (" << out.stop_reason << ")\n";
  std::cout << std::left << std::setw(26) << "quantity" << std::right << std::setw(16) << "mean"
            << std::setw(14) << "std. error" << "  unit\n";
  for (const auto& v : out.record.results)
    std::cout << std::left << std::setw(26) << v.name << std::right << std::setw(16)
              << std::setprecision(6) << v.mean << std::setw(14) << std::setprecision(2) << v.error
              << "  " << v.unit << "\n";
  const auto& c = out.cost;
  if (c.event_driven) {
    const auto& a = out.record.numeric_attributes;
    std::cout << std::setprecision(4) << "\ncost (" << out.record.text_attributes.at("engine") << " engine): " << c.events
              << " collisions of " << c.grains << " grains, wall " << c.wall_seconds << " s, CPU " << c.cpu_seconds
              << " s, " << c.events_per_second << " collisions/s, "
              << a.at("collisions_per_grain_per_strain") << " collisions per free grain and unit strain, "
              << 100.0 * a.at("tc_elastic_fraction") << "% made elastic by TC\n";
    for (const auto& w : out.warnings) std::cout << "warning: " << w << "\n";
    return;
  }
  std::cout << std::setprecision(4) << "\ncost: " << c.steps << " steps of " << c.grains
            << " grains, wall " << c.wall_seconds << " s, CPU " << c.cpu_seconds << " s on "
            << c.threads << " threads, " << c.particle_steps_per_second
            << " particle-steps/s, " << c.list_builds << " list builds, "
            << c.servo_evaluations << " servo RHS evaluations\n";
  std::cout << "shear stage: shear_steps=" << c.shear_steps << " shear_particle_steps_per_s="
            << static_cast<double>(c.shear_steps) * c.grains / c.shear_wall_seconds << "\n";
  if (c.contact_updates > 0) {
    const auto& a = out.record.numeric_attributes;
    std::cout << "contact dynamics: " << c.contact_updates << " contact updates, " << c.contact_updates_per_second
              << " per second (" << c.contact_updates_per_second / c.threads << " per thread), "
              << a.at("cd_sweeps_per_step") << " Gauss-Seidel sweeps per step\n";
  }
  for (const auto& w : out.warnings) std::cout << "warning: " << w << "\n";
}

/// SIGINT and SIGTERM stop the run at its next step, after a checkpoint. A point of a sweep
/// dies with the sweep: when the sweep process that started it ends, however it ends, the
/// point gets SIGUSR1 and stops the same way (no result, so a restarted sweep reruns it, from
/// the checkpoint; SIGUSR1 rather than SIGTERM because the notice comes once per thread of
/// the sweep, and a second SIGTERM would kill the point while it writes its checkpoint). The
/// sweep starts a point with SIGINT and SIGTERM blocked; they are let through once caught here.
void catch_interrupts() {
  rheometer::install_interrupt_handlers();
  const char* parent = std::getenv("GRANRHEO_PARENT_PID");
  if (parent) {
    rheometer::catch_repeatable_stop(SIGUSR1);
    prctl(PR_SET_PDEATHSIG, SIGUSR1);
    if (std::to_string(getppid()) != parent) std::exit(143);  // the sweep ended before this line
  }
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &stop, nullptr);
}

/// The cost the run is expected to take, from this machine's calibration (docs/accuracy.md),
/// ending with the machine-readable line.
void print_estimate(const rheometer::Scene& scene) {
  const auto calibration = rheometer::load_calibration(rheometer::calibration_path());
  const auto e = rheometer::estimate_cost(scene, calibration, !scene.run.start_from.empty());
  std::cout << rheometer::describe_estimate(e)
            << rheometer::estimate_line(e.work.particle_steps(), e.wall_seconds, e.cpu_seconds)
            << std::endl;
}

/// Runs `scene` (resuming from its checkpoint when asked) and writes its result; an
/// interrupted run writes what it measured beside the result and returns 128 + the signal.
/// `stored_scene`: the scene text of the checkpoint resumed by `granrheo resume`, which the
/// result keeps as the uninterrupted run's file has it (where it was read from, the preset).
int run_scene(const rheometer::Scene& scene, bool resume, bool quiet, std::string checkpoint = {},
              const std::string& stored_scene = {}) {
  require_output_folder(scene);  // fail before the run, not after it, if the result cannot be written
  std::cout << "# scene as understood (" << scene.source << ")\n" << rheometer::scene_to_toml(scene) << "\n";
  if (scene.engine.kind != rheometer::EngineKind::soft)
    std::cout << rheometer::choose_engine(scene).reason << "\n";
  print_estimate(scene);
  if (checkpoint.empty()) checkpoint = rheometer::checkpoint_path_for(scene.output.file);
  if (resume) {
    require_checkpoint(scene, checkpoint);
    std::cout << "resuming from " << checkpoint << "\n";
  }
  rheometer::RunHooks hooks{.progress = {}, .jamming_fraction = meanfield::paper_jamming_fraction};
  if (!quiet) hooks.progress = print_progress;
  const WrittenRun w = run_and_write(scene, resume, hooks, checkpoint, stored_scene);
  print_summary(w.outcome);
  if (w.outcome.interrupted_by != 0) {
    std::cout << "wrote " << w.written << " (status interrupted) and the checkpoint " << w.checkpoint
              << "; continue with: granrheo resume " << w.checkpoint << "\n";
    return w.status;
  }
  std::cout << "wrote " << w.written << "\n";
  return w.status;
}

int run(const RunOptions& o) {
  catch_interrupts();
  const rheometer::Scene scene = rheometer::load_scene(o.scene, o.overrides.list());
  if (!o.estimate_only && (o.target_error > 0.0 || o.budget_seconds > 0.0 || !o.fronts.empty()))
    throw InputError("--target-error, --budget and --fronts are allowed only with --estimate");
  if (o.estimate_only) {
    if (o.target_error > 0.0) {
      const std::string folder = o.fronts.empty() ? default_fronts_folder(scene) : o.fronts;
      const TargetAnswer a = plan_for_target(scene, load_fronts(folder), o.target_error);
      std::cout << "fronts: " << folder << "\n" << describe_target(a, o.target_error, o.budget_seconds);
    } else if (o.budget_seconds > 0.0 || !o.fronts.empty()) {
      throw InputError("--budget and --fronts need --target-error (a relative error, e.g. 0.01)");
    }
    print_estimate(scene);
    return 0;
  }
  return run_scene(scene, o.resume, o.quiet);
}

}  // namespace

/// `granrheo resume CHECKPOINT`: the scene stored in the checkpoint, continued.
int resume(const std::string& checkpoint, bool quiet) {
  catch_interrupts();
  std::string text;
  {
    rheometer::CheckpointReader in(checkpoint);
    if (!in.contains("scene")) throw InputError("cannot resume from '" + checkpoint + "': not a granrheo checkpoint");
    in("scene", text);
  }
  const rheometer::Scene scene = rheometer::parse_scene(text, checkpoint);
  return run_scene(scene, true, quiet, checkpoint, text);
}

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a plane-shear scene (TOML, see docs/scene.md)");
  cmd->add_option("scene", opt->scene, "scene file")->required();
  add_scene_overrides(cmd, opt->overrides);
  cmd->add_flag("--quiet", opt->quiet, "no progress lines");
  cmd->add_flag("--resume", opt->resume,
                "continue from the scene's checkpoint (STEM.checkpoint.h5 beside output.file)");
  cmd->add_flag("--estimate", opt->estimate_only,
                "print the particle-steps and the expected wall and CPU time, run nothing "
                "(docs/accuracy.md)");
  cmd->add_option("--target-error", opt->target_error,
                  "with --estimate: the cheapest dt, cell, averaging strain and skin that reach this relative "
                  "error on mu and phi, from measured fronts (docs/accuracy.md)")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--budget", opt->budget_seconds, "with --target-error: [s] wall time available; says whether it suffices")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--fronts", opt->fronts,
                  "with --target-error: folder of `granrheo accuracy` fronts (default: the shipped ones of the "
                  "quick or paper cell, whichever is closer in size)");
  cmd->callback([opt]() { throw CLI::RuntimeError(run(*opt)); });

  auto checkpoint = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* res = app.add_subcommand("resume", "Continue an interrupted run from its checkpoint (STEM.checkpoint.h5)");
  res->add_option("checkpoint", *checkpoint, "checkpoint file")->required();
  res->add_flag("--quiet", *quiet, "no progress lines");
  res->callback([checkpoint, quiet]() { throw CLI::RuntimeError(resume(*checkpoint, *quiet)); });
}

}  // namespace granrheo::apps
