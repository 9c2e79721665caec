// The one shear loop (docs/architecture.md): stages, sampling, snapshots, the target-error
// stop, checkpoints, interrupts, progress and cost, written once for every engine behind the
// ShearEngine interface (rheometer/shear_engine.hpp).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"
#include "rheometer/checkpoint_archive.hpp"
#include "rheometer/checkpoint_file.hpp"
#include "rheometer/engine_capabilities.hpp"
#include "rheometer/engine_choice.hpp"
#include "rheometer/observables.hpp"
#include "rheometer/restart.hpp"
#include "rheometer/run_clock.hpp"
#include "rheometer/sample_series.hpp"
#include "rheometer/scene_physics.hpp"
#include "rheometer/shear_engine.hpp"
#include "rheometer/shear_run.hpp"
#include "rheometer/steady_state.hpp"
#include "rheometer/target_error.hpp"

namespace granrheo::rheometer {

using core::Vec3;

namespace {

class ShearLoop {
 public:
  /// A fresh run: builds the cell (or takes the final state of run.start_from) and the engine.
  ShearLoop(const Scene& scene, EngineKind kind, CheckpointControl checkpoints, const RunHooks& hooks)
      : ShearLoop(scene, kind, std::move(checkpoints), hooks, nullptr) {}

  /// A run continued from a checkpoint (its header checked by the caller).
  ShearLoop(const Scene& scene, EngineKind kind, CheckpointControl checkpoints, const RunHooks& hooks,
            CheckpointReader* resume_from)
      : scene_(scene),
        kind_(kind),
        hooks_(hooks),
        checkpoints_(std::move(checkpoints)),
        clock_(checkpoints_.path, checkpoints_.interval_seconds, [this](bool required) { write_checkpoint(required); },
               [this] { return wall_seconds(); }) {
    std::optional<RestartState> restart;
    if (resume_from) {
      {
        Scope c(*resume_from, "cell");
        rheometer::serialize(*resume_from, cell_);
      }
      Scope e(*resume_from, "engine");
      Scope g(*resume_from, "particles");
      particles_.serialize(*resume_from);
    } else {
      cell_ = build_shear_cell(particles_, scene_);
      if (!scene_.run.start_from.empty()) restart = restore_final_state(particles_, cell_, scene_.run.start_from);
    }
    state_.top_plane = cell_.top_plane;
    if (kind == EngineKind::rigid) engine_ = make_rigid_shear_engine(scene_, cell_, particles_);
    else if (kind == EngineKind::contact_dynamics)
      engine_ = make_contact_dynamics_shear_engine(scene_, cell_, particles_, restart);
    else engine_ = make_soft_shear_engine(scene_, cell_, particles_, restart, state_);
    start_wall_ = std::chrono::steady_clock::now();
    start_cpu_ = process_cpu_seconds();
  }

  RunOutcome run() {
    return guarded([&] {
      prepare();
      shear();
    });
  }

  /// Goes on from the checkpoint the loop was built from.
  RunOutcome resume(CheckpointReader& in) {
    {
      Scope e(in, "engine");
      engine_->load(in);
    }
    serialize(in);
    return guarded([&] {
      if (stage_ == ShearStage::settling) {
        settle();
        start_shear();
      }
      shear();
    });
  }

  /// The settling stage (if the drive has one) and the start of the shear: the state at strain 0.
  ShearStart prepare() {
    settle();
    start_shear();
    return {particles_, cell_, state_.top_velocity, state_.top_plane, scene_time_step(scene_)};
  }

 private:
  // Runs the stages in `body` and makes the outcome: a numerical limit gets the cell's state
  // appended to its message, a signal gives the interrupted outcome.
  template <class Body>
  RunOutcome guarded(Body&& body) {
    try {
      body();
    } catch (const SimulationError& e) {
      throw SimulationError(std::string(e.what()) + context(e.what()));
    } catch (const RunClock::Interrupted&) {
      stop_reason_ = "interrupted";
      RunOutcome out = finish(true);
      out.interrupted_by = interrupt_signal();
      return out;
    }
    return finish();
  }

  /// Saves or loads the loop's own state; the cell (with the engine's box as it is now) is
  /// saved for the resume, which builds the run from it before loading the rest.
  template <class Archive>
  void serialize(Archive& ar) {
    if constexpr (!Archive::loading) {
      {
        Scope cell(ar, "cell");
        ShearCell now = cell_;
        now.box = engine_->box();
        rheometer::serialize(ar, now);
      }
      Scope engine(ar, "engine");
      engine_->save(ar);
    }
    Scope run(ar, "run");
    ar("stage", stage_);
    ar("bins", bins_);
    ar("strain", state_.strain);
    ar("time", state_.time);
    ar("top_plane", state_.top_plane);
    ar("top_velocity", state_.top_velocity);
    ar("plate_vz", state_.plate_vz);
    ar("next_snapshot", next_snapshot_);
    ar("next_check", next_check_);
    ar("warnings", warnings_);
    ar("stop_reason", stop_reason_);
    {
      Scope series(ar, "series");
      rheometer::serialize(ar, series_);
    }
    std::uint64_t snapshots = snapshots_.size();
    ar("snapshots", snapshots);
    if constexpr (Archive::loading) snapshots_.resize(static_cast<std::size_t>(snapshots));
    for (std::size_t k = 0; k < snapshots_.size(); ++k) {
      Scope one(ar, "snapshot" + std::to_string(k));
      rheometer::serialize(ar, snapshots_[k]);
    }
    // Wall and CPU time before this session, for the cost figures (not part of the physics).
    double wall = wall_before_ + wall_seconds(), cpu = cpu_before_ + process_cpu_seconds() - start_cpu_;
    double shear_wall = wall_before_ + shear_start_wall_;
    ar("wall_seconds", wall);
    ar("cpu_seconds", cpu);
    ar("shear_start_wall", shear_wall);
    if constexpr (Archive::loading) {
      wall_before_ = wall;
      cpu_before_ = cpu;
      shear_start_wall_ = shear_wall - wall;  // relative to this session's start
    }
  }

  // Where the run was when a numerical limit stopped it (appended to the engine's message),
  // and which of the two usual causes it is: an imposed volume above jamming (the rigid
  // grains cannot flow there, so the pressure is elastic, set by E), or a drive too strong
  // for grains this soft (the elastic regime, seed paper Fig. 3a: gdot d sqrt(rho_p/E)).
  std::string context(const std::string& what) const {
    std::ostringstream msg;
    msg << "; the " << engine_->name() << " shear cell was at strain " << (series_.size() ? series_.strain.back() : 0.0);
    const double modulus = scene_.material.youngs_modulus;
    const bool rigid_grains = kind_ == EngineKind::contact_dynamics;  // E plays no part
    if (series_.size()) {
      msg << " with P_top = " << series_.p_top.back() << " Pa";
      if (!rigid_grains) msg << " (P/E = " << series_.p_top.back() / modulus << ")";
    }
    msg << " and global phi " << global_phi();
    const double rate = imposed_shear_rate(scene_, gap());
    if (!rigid_grains) msg << ", gdot d sqrt(rho_p/E) = " << rate * cell_.diameter * std::sqrt(scene_.grains.density / modulus);
    msg << engine_->failure_hint();
    if (what.find("overlap limit exceeded") == std::string::npos) return msg.str();  // the cause is named already
    if (kind_ == EngineKind::contact_dynamics) {
      // Rigid grains: no elastic regime, the only cause is a packing the drive jams.
      msg << "; at global phi = " << global_phi();
      if (scene_.drive.mode == DriveMode::volume && hooks_.jamming_fraction) {
        const double mu_max = contact::friction_law(scene_.friction.law).largest_mu(scene_.friction);
        msg << " (rigid grains with mu_p = " << mu_max << " jam at phi_c = " << hooks_.jamming_fraction(mu_max)
            << "; the central phi is higher than the global)";
      }
      msg << ": above jamming rigid grains cannot flow at an imposed volume; lower drive.volume_fraction or impose "
             "the pressure (drive.mode = \"pressure\")";
      return msg.str();
    }
    if (scene_.drive.mode == DriveMode::volume && !hooks_.jamming_fraction) {
      msg << "; imposed volume at global phi = " << global_phi()
          << ": above jamming the pressure is elastic, set by E (lower drive.volume_fraction), or the drive "
             "deforms the grains beyond the limit (lower drive.shear_rate, or use stiffer grains)";
      return msg.str();
    }
    if (scene_.drive.mode == DriveMode::volume) {
      // The friction of the most jammed grains: phi_c is lowest for the highest mu_p.
      const double mu_max = contact::friction_law(scene_.friction.law).largest_mu(scene_.friction);
      const double phi_c = hooks_.jamming_fraction(mu_max);
      msg << "; imposed volume at global phi = " << global_phi() << " (rigid grains with mu_p = " << mu_max
          << " jam at phi_c = " << phi_c << "; the central phi is higher than the global)";
      if (global_phi() > phi_c) {
        msg << ": above jamming the pressure is elastic, set by E; lower drive.volume_fraction or "
               "the shear rate, or use stiffer grains";
        return msg.str();
      }
    }
    msg << ": the drive deforms the grains beyond the limit (the elastic regime); lower the "
        << (scene_.drive.mode == DriveMode::volume ? "drive.shear_rate" : "drive.inertial_number or drive.pressure")
        << " or use stiffer grains (material.youngs_modulus)";
    return msg.str();
  }

  double gap() const { return cell_.gap(state_.top_plane); }
  double global_phi() const { return cell_.global_volume_fraction(state_.top_plane); }

  // The layer settles under the drive before the shear (imposed pressure on plates).
  void settle() {
    if (stage_ != ShearStage::settling || !engine_->settles()) return;
    for (;;) {
      const SettlingWindow w = engine_->settle(state_, clock_);
      report("compression", 0.0, 0.0, w.pressure, 0.0, global_phi(), 0.0);
      if (w.settled) return;
      if (w.exhausted) {
        warnings_.push_back("compression did not settle within 200000 steps; shearing started anyway");
        return;
      }
    }
  }

  void start_shear() {
    engine_->start_shear(state_);
    shear_start_wall_ = wall_seconds();
    stage_ = ShearStage::shear;
    bins_ = std::max(4, static_cast<int>(std::lround(gap() / (scene_.run.profile_bin_d * cell_.diameter))));
    state_.strain = next_snapshot_ = next_check_ = 0.0;
    stop_reason_ = "strain reached";
  }

  void shear() {
    const RunSpec& run = scene_.run;
    // A window begun before a checkpoint is finished after the resume even if its strain has
    // passed run.strain already (as the uninterrupted run finishes it).
    while (state_.strain < run.strain || engine_->window_open()) {
      engine_->advance_window(state_, clock_);
      sample();
      check_bounds();
      engine_->after_sample(state_);
      if (scene_.output.snapshot_strain > 0.0 && state_.strain >= next_snapshot_) {
        snapshot();
        next_snapshot_ += scene_.output.snapshot_strain;
      }
      if (run.target_relative_error > 0.0 && state_.strain >= next_check_) {
        next_check_ = state_.strain + 1.0;
        if (target_error_reached()) {
          stop_reason_ = "target error reached";
          break;
        }
      }
      report_shear();
    }
  }

  void sample() {
    // A Lees-Edwards cell has no plates: its stresses are those of the whole periodic box.
    const bool le = cell_.lees_edwards;
    const LayerSlab slab{cell_.bottom_plane, state_.top_plane, le ? 0.0 : scene_.run.central_exclusion_d * cell_.diameter};
    EngineSample m = engine_->measure(state_, slab, bins_);
    const BulkSample& b = m.bulk;
    const Vec3& ft = m.top_force;
    const Vec3& fb = m.bottom_force;
    const double area = cell_.area;
    Sample s;
    s.time = state_.time;
    s.strain = state_.strain;
    s.gap = gap();
    s.top_velocity = state_.top_velocity;
    s.tau_top = le ? -b.stress[xz] : -ft.x / area;  // the layer drags the plate back
    s.p_top = le ? b.stress[zz] : ft.z / area;
    s.tau_bottom = le ? -b.stress[xz] : fb.x / area;
    s.p_bottom = le ? b.stress[zz] : -fb.z / area;
    s.tau_bulk = -b.stress[xz];  // compression-positive sigma: tau = -sigma_xz
    s.p_bulk = b.stress[zz];
    s.sigma_xx = b.stress[xx];
    s.sigma_yy = b.stress[yy];
    s.kinetic_pressure = b.kinetic_stress[zz];
    s.volume_fraction = b.volume_fraction;
    s.volume_fraction_global = global_phi();
    s.shear_rate = b.shear_rate;
    s.contacts_per_grain = b.contacts_per_grain;
    s.kinetic_energy = m.kinetic_energy;
    s.plate_velocity_z = state_.plate_vz;
    s.max_overlap = m.max_overlap;
    s.solver_sweeps = m.solver_sweeps;
    s.solver_residual = m.solver_residual;
    s.mean_overlap = m.mean_overlap;
    s.velocity_profile = std::move(m.bulk.velocity_x);
    s.volume_fraction_profile = std::move(m.bulk.volume_fraction_bins);
    series_.push(std::move(s));
  }

  // A free grain beyond a plate has leaked through it; a top plate beyond the box has left.
  void check_bounds() const {
    if (cell_.lees_edwards) return;  // no plates to leak through
    check_grains_between_plates(particles_, cell_, state_.top_plane);
    if (state_.top_plane + cell_.plate_thickness + cell_.diameter > cell_.box.hi().z) {
      std::ostringstream msg;
      msg << "the top plate rose to a gap of " << gap() / cell_.diameter << " d, beyond the room left for dilation ("
          << (cell_.box.hi().z - cell_.plate_thickness - cell_.diameter - cell_.bottom_plane) / cell_.diameter
          << " d): the layer lost its confinement (pressure too low for the shear rate?)";
      throw SimulationError(msg.str());
    }
  }

  void snapshot() {
    Snapshot snap = grain_snapshot(particles_, cell_, state_.time, state_.strain, false);
    if (scene_.output.snapshot_contacts) {
      snap.has_contacts = true;
      snap.contacts = engine_->contact_rows();
    }
    snapshots_.push_back(std::move(snap));
  }

  SteadyInputs steady_inputs() const {
    return {cell_.diameter, scene_.grains.density, scene_.run.central_exclusion_d * cell_.diameter};
  }

  bool target_error_reached() const {
    const std::size_t first = steady_start(series_, scene_.run.transient_strain);
    if (series_.size() < first + target_error_min_samples) return false;
    if (series_.strain.back() - (first > 0 ? series_.strain[first - 1] : 0.0) < scene_.run.target_min_steady_strain)
      return false;
    const SteadyState st = analyse_steady_state(series_, first, steady_inputs());
    const double target = scene_.run.target_relative_error;
    for (std::string_view name : target_error_observables(scene_)) {
      const SteadyValue& v = find_value(st.values, std::string(name));
      if (!(v.error <= target * std::abs(v.mean))) return false;
    }
    return true;
  }

  void report(const std::string& stage, double strain, double eta, double p, double mu, double phi, double inertial) {
    if (!hooks_.progress || scene_.run.progress_seconds <= 0.0) return;
    const double wall = wall_seconds();
    if (wall < next_progress_) return;
    next_progress_ = wall + scene_.run.progress_seconds;
    hooks_.progress({stage, strain, scene_.run.strain, wall, eta, p, mu, phi, inertial});
  }

  void report_shear() {
    if (!hooks_.progress || scene_.run.progress_seconds <= 0.0 || wall_seconds() < next_progress_) return;
    const std::size_t n = series_.size(), first = n - std::max<std::size_t>(1, n / 5);
    double tau = 0.0, p = 0.0, phi = 0.0, rate = 0.0;
    for (std::size_t k = first; k < n; ++k) {
      tau += series_.tau_top[k], p += series_.p_top[k];
      phi += series_.volume_fraction[k], rate += series_.shear_rate[k];
    }
    const double m = static_cast<double>(n - first);
    const double inertial = (rate / m) * cell_.diameter / std::sqrt(std::max(p / m, 1e-300) / scene_.grains.density);
    const double strain = state_.strain;
    const double elapsed = wall_seconds() - shear_start_wall_;
    const double eta = strain > 0.0 ? elapsed * (scene_.run.strain - strain) / strain : 0.0;
    const std::string stage = kind_ == EngineKind::soft ? "shear" : std::string("shear (") + engine_->name() + ")";
    report(stage, strain, eta, p / m, p != 0.0 ? tau / p : 0.0, phi / m, inertial);
  }

  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_wall_).count();
  }

  // Written to a temporary name and renamed. A periodic checkpoint that fails (disk full) is
  // reported and the run goes on; the one of an interrupted run must succeed.
  void write_checkpoint(bool required) {
    try {
      write_checkpoint_file(checkpoints_.path, scene_, [&](CheckpointWriter& out) { serialize(out); });
      ++checkpoints_written_;
    } catch (const std::exception& e) {
      if (required) throw;
      warnings_.push_back(std::string("a checkpoint could not be written (the run went on): ") + e.what());
    }
  }

  RunOutcome finish(bool partial = false) {
    RunOutcome out = steady_outcome({scene_, cell_, series_, state_.top_plane, state_.top_velocity, stop_reason_,
                                     std::move(snapshots_),
                                     grain_snapshot(particles_, cell_, state_.time, state_.strain, true), partial});
    RunRecord& r = out.record;
    r.text_attributes["engine"] = engine_->name();
    engine_->add_attributes(r, state_);
    if (checkpoints_written_ > 0) r.numeric_attributes["checkpoints_written"] = static_cast<double>(checkpoints_written_);

    const EngineCost e = engine_->cost();
    RunCost& c = out.cost;
    c.wall_seconds = wall_before_ + wall_seconds();
    c.cpu_seconds = cpu_before_ + process_cpu_seconds() - start_cpu_;
    c.steps = e.steps;
    c.events = e.events;
    c.event_driven = e.event_driven;
    c.grains = particles_.size();
    c.particle_steps_per_second = static_cast<double>(e.steps) * particles_.size() / c.wall_seconds;
    c.events_per_second = static_cast<double>(e.events) / c.wall_seconds;
    c.contact_updates = e.contact_updates;
    c.contact_updates_per_second = static_cast<double>(e.contact_updates) / c.wall_seconds;
    c.list_builds = e.list_builds;
    c.servo_evaluations = e.servo_evaluations;
    c.threads = e.threads;
    const bool sheared = stage_ == ShearStage::shear;
    c.shear_steps = sheared ? e.shear_steps : 0;
    c.shear_wall_seconds = sheared ? (e.event_driven ? c.wall_seconds : wall_seconds() - shear_start_wall_) : 0.0;
    add_cost_attributes(out);

    out.warnings.insert(out.warnings.begin(), warnings_.begin(), warnings_.end());
    return out;
  }

  const Scene& scene_;
  EngineKind kind_;
  RunHooks hooks_;
  CheckpointControl checkpoints_;
  RunClock clock_;
  ShearCell cell_;
  core::Particles particles_;
  std::unique_ptr<ShearEngine> engine_;
  ShearState state_;
  ShearStage stage_ = ShearStage::settling;
  int bins_ = 4;
  double next_snapshot_ = 0.0, next_check_ = 0.0;  // [-] strains
  std::size_t checkpoints_written_ = 0;
  double wall_before_ = 0.0, cpu_before_ = 0.0;  // [s] spent before the last resume
  SampleSeries series_;
  std::vector<Snapshot> snapshots_;
  std::vector<std::string> warnings_;
  std::string stop_reason_;
  std::chrono::steady_clock::time_point start_wall_;
  double start_cpu_ = 0.0, next_progress_ = 0.0, shear_start_wall_ = 0.0;
};

// The engine of the scene, checked against its capability row once more: a scene changed
// after it was read (a program's, a test's) is refused as a read one would be.
EngineChoice checked_choice(const Scene& scene) {
  const EngineChoice choice = choose_engine(scene);
  if (const auto refusal = engine_refusal(scene, choice.kind)) throw InputError(scene.source + ": " + refusal->message);
  return choice;
}

const int process_threads = omp_get_max_threads();  // before any run set another count

void use_threads(const Scene& scene, EngineKind kind) {
  if (kind == EngineKind::rigid) return;  // one thread always
  omp_set_num_threads(scene.threads > 0 ? scene.threads : default_threads());
}

}  // namespace

int default_threads() { return process_threads; }

RunOutcome run_shear_cell(const Scene& scene, const std::function<void(const RunProgress&)>& progress) {
  return run_shear_cell(scene, CheckpointControl{}, false, RunHooks{progress, {}});
}

RunOutcome run_shear_cell(const Scene& scene, const CheckpointControl& control, bool resume, const RunHooks& hooks) {
  const EngineChoice choice = checked_choice(scene);
  use_threads(scene, choice.kind);
  RunOutcome out;
  if (!resume) {
    out = ShearLoop(scene, choice.kind, control, hooks).run();
  } else {
    CheckpointReader in(control.path);
    const int threads = check_checkpoint_header(in, scene, control.path);
    ShearLoop loop(scene, choice.kind, control, hooks, &in);
    out = loop.resume(in);
    // The rigid engine runs on one thread; contact dynamics gives the same bits on any count.
    if (choice.kind == EngineKind::soft && threads != omp_get_max_threads())
      out.warnings.push_back("resumed on " + std::to_string(omp_get_max_threads()) + " threads from a checkpoint of " +
                             std::to_string(threads) + ": the result is not bit-identical to an uninterrupted run");
  }
  if (scene.engine.kind == EngineKind::automatic) out.record.text_attributes["engine_choice"] = choice.reason;
  return out;
}

void prepare_shear_cell(const Scene& scene, const std::function<void(const ShearStart&)>& use) {
  // The soft engine's state at strain 0, whatever engine the scene runs with: the cell as a
  // soft-sphere code (LAMMPS) takes it; the soft row runs every scene another row accepts.
  if (const auto refusal = engine_refusal(scene, EngineKind::soft)) throw InputError(scene.source + ": " + refusal->message);
  use_threads(scene, EngineKind::soft);
  const RunHooks hooks;
  ShearLoop loop(scene, EngineKind::soft, CheckpointControl{}, hooks);
  use(loop.prepare());
}

namespace {

std::string sibling_with_suffix(const std::string& result_file, const std::string& suffix) {
  const std::filesystem::path p(result_file);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

}  // namespace

std::string checkpoint_path_for(const std::string& result_file) {
  return sibling_with_suffix(result_file, ".checkpoint.h5");
}

std::string interrupted_path_for(const std::string& result_file) {
  return sibling_with_suffix(result_file, ".interrupted.h5");
}

}  // namespace granrheo::rheometer
