#pragma once
// One run of the plane-shear rheometer (SPEC §3, §4): build the cell, compress it to the
// imposed pressure (or take the imposed gap), shear it from a linear velocity profile,
// sample the observables, detect the steady state and average with error bars.
#include <functional>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/scene_physics.hpp"
#include "rheometer/shear_cell.hpp"

namespace granrheo::rheometer {

/// What a progress line shows.
struct RunProgress {
  std::string stage;             ///< "compression" or "shear"
  double strain = 0.0;           ///< [-] reached
  double target_strain = 0.0;    ///< [-]
  double wall_seconds = 0.0;
  double eta_seconds = 0.0;      ///< estimated wall time left
  double pressure = 0.0;         ///< [Pa] top plate, running
  double mu = 0.0;               ///< running tau/P over the last fifth of the samples
  double volume_fraction = 0.0;  ///< running central phi
  double inertial_number = 0.0;  ///< running I
};

struct RunCost {
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;           ///< process CPU time (all threads)
  std::size_t steps = 0;              ///< time steps, compression included (0 for the event-driven engine)
  std::size_t events = 0;             ///< collisions of the event-driven engine
  bool event_driven = false;          ///< an event-driven engine: its work is `events`
  std::size_t grains = 0;             ///< all grains, plates included
  double particle_steps_per_second = 0.0;  ///< grains * steps / wall seconds
  double events_per_second = 0.0;          ///< events / wall seconds
  std::size_t contact_updates = 0;         ///< contact dynamics' local solves
  double contact_updates_per_second = 0.0; ///< those / wall seconds
  std::size_t list_builds = 0;
  long servo_evaluations = 0;         ///< right-hand sides of the plate ODE
  int threads = 1;
  std::size_t shear_steps = 0;        ///< steps of the shear stage alone
  double shear_wall_seconds = 0.0;    ///< wall time of the shear stage alone
};

struct RunOutcome {
  RunRecord record;                   ///< everything that goes into the HDF5 file
  RunCost cost;
  std::string stop_reason;            ///< "strain reached", "target error reached", "interrupted"
  std::vector<std::string> warnings;  ///< e.g. plates' shear stresses disagree (not steady)
  /// Signal that stopped the run early (SIGINT, SIGTERM), 0 if it ran to its end. An
  /// interrupted record holds what was measured so far (text attribute status = "interrupted";
  /// no steady values when fewer than 16 samples were steady).
  int interrupted_by = 0;
  /// The steady value called `name` (throws std::out_of_range if absent).
  const SteadyValue& result(const std::string& name) const;
};

/// Runs the scene with its engine (engine.kind, or the choice of "auto"). `progress` is called
/// every scene.run.progress_seconds of wall time. Throws InputError for an impossible scene and
/// SimulationError when a numerical limit is exceeded (overlap, unstable servo, grain escaping
/// through a plate).
RunOutcome run_shear_cell(const Scene& scene,
                          const std::function<void(const RunProgress&)>& progress = {});

/// The OpenMP threads a scene with threads = 0 runs on: those the process started with (all
/// cores, or OMP_NUM_THREADS), whatever an earlier run in the same process set.
int default_threads();

/// What the caller adds to a run: progress lines, and the jamming volume fraction phi_c(mu_p)
/// of rigid grains for the message of a volume-imposed run stopped at the overlap limit (the
/// rheometer has no jamming model; the apps pass the mean field's paper fit,
/// meanfield::paper_jamming_fraction).
struct RunHooks {
  std::function<void(const RunProgress&)> progress;
  std::function<double(double mu_p)> jamming_fraction;
};

/// Checkpoints of a run (docs/reliability.md): the complete state every
/// `interval_seconds` of wall time (0: only when interrupted) and when a SIGINT or SIGTERM
/// (rheometer/interrupt.hpp) stops the run, written atomically to `path`.
struct CheckpointControl {
  std::string path;              ///< "" : no checkpoints at all
  double interval_seconds = 0.0;
};

/// The same run with checkpoints (the last one is left for the caller to remove once the
/// result is safe); when `resume` is true it continues from the checkpoint at
/// control.path instead of starting (refused with InputError when that checkpoint was written
/// for another scene, by another version, or is damaged). The result of a resumed run equals
/// the uninterrupted one bit for bit (same thread count; the cost attributes aside).
RunOutcome run_shear_cell(const Scene& scene, const CheckpointControl& control, bool resume,
                          const RunHooks& hooks = {});

/// STEM.checkpoint.h5 beside the result file STEM.h5 (any extension).
std::string checkpoint_path_for(const std::string& result_file);
/// STEM.interrupted.h5: where an interrupted run leaves what it measured (never the result
/// file itself, so that a sweep never takes it for a finished point).
std::string interrupted_path_for(const std::string& result_file);

/// The state at strain 0: after compression (imposed pressure), with the linear profile.
struct ShearStart {
  const core::Particles& particles;
  const ShearCell& cell;
  double top_velocity;  ///< [m/s] V_top
  double top_plane;     ///< [m] inner plane of the top plate
  double time_step;     ///< [s]
};

/// [s] CPU time of the process (all threads).
double process_cpu_seconds();

/// The grains as a snapshot (positions, velocities, optionally spins, radii, ids, bodies).
Snapshot grain_snapshot(const core::Particles& p, const ShearCell& cell, double time, double strain,
                        bool with_spin);

struct SampleSeries;
/// What both engines hand over at the end of a run.
struct SteadyInputsOfRun {
  const Scene& scene;
  const ShearCell& cell;
  const SampleSeries& series;
  double top_plane;       ///< [m] at the end
  double top_velocity;    ///< [m/s]
  std::string stop_reason;
  std::vector<Snapshot> snapshots;
  Snapshot final_state;
  /// An interrupted run: too few samples for the steady analysis leave the results empty
  /// instead of being an error.
  bool partial = false;
};
/// The steady-state analysis and the run record common to both engines (results, profile,
/// series, final state, attributes, plate-imbalance warning); the cost is left to the engine.
/// Throws InputError when fewer than 16 samples remain after the transient.
RunOutcome steady_outcome(SteadyInputsOfRun in);
/// Throws SimulationError naming the first free grain found beyond a plate (leaked through).
void check_grains_between_plates(const core::Particles& p, const ShearCell& cell, double top_plane);
/// Copies out.cost into the record's numeric attributes.
void add_cost_attributes(RunOutcome& out);

/// Builds and compresses the cell of `scene` and hands the state at strain 0 to `use`
/// (e.g. to export it for LAMMPS); nothing is sheared.
void prepare_shear_cell(const Scene& scene, const std::function<void(const ShearStart&)>& use);

}  // namespace granrheo::rheometer
