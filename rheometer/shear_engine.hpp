#pragma once
// The engine interface of the shear loop (docs/architecture.md): what the one loop of
// rheometer/shear_loop.cpp asks of an engine, once per sampling window. The soft-sphere
// engine (rheometer/soft_shear_engine.cpp, a template on the contact model) and the
// event-driven engine (rheometer/rigid_shear_engine.cpp) implement it; what each can do is
// its row in rheometer/engine_capabilities.hpp; contact dynamics is
// rheometer/contact_dynamics_shear_engine.cpp. One virtual call per window costs nothing.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "core/vec3.hpp"
#include "rheometer/checkpoint_archive.hpp"
#include "rheometer/observables.hpp"
#include "rheometer/restart.hpp"
#include "rheometer/run_clock.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_cell.hpp"
#include "rheometer/shear_state.hpp"

namespace granrheo::rheometer {

/// What the engine measured over the last sampling window.
struct EngineSample {
  core::Vec3 top_force{}, bottom_force{};  ///< [N] grains on each plate, mean over the window
  BulkSample bulk;                         ///< central-region stress, phi, profiles
  double kinetic_energy = 0.0;             ///< [J] all grains, at the window's end
  double max_overlap = 0.0;                ///< [-] largest delta / min(d_i, d_j), last evaluation
  /// Contact dynamics: mean sweeps per step, the largest convergence measure a step ended at,
  /// the mean interpenetration (0 for other engines).
  double solver_sweeps = 0.0, solver_residual = 0.0, mean_overlap = 0.0;
};

/// One window of the settling stage (imposed pressure on plates, before the shear).
struct SettlingWindow {
  double pressure = 0.0;                  ///< [Pa] mean load of the grains on the top plate
  double kinetic_energy_per_grain = 0.0;  ///< [J] at the window's end
  bool settled = false;                   ///< the drive's criterion is met
  bool exhausted = false;                 ///< the stage's step budget is spent
};

/// What an engine cost (steps for engines that step, events for those that do not).
struct EngineCost {
  std::size_t steps = 0;          ///< time steps, settling included
  std::size_t shear_steps = 0;    ///< time steps of the shear stage
  std::size_t events = 0;         ///< collisions of an event-driven engine
  bool event_driven = false;      ///< the work is counted in events, not steps
  std::size_t list_builds = 0;
  std::size_t contact_updates = 0;  ///< local solves of contact dynamics
  long servo_evaluations = 0;     ///< right-hand sides of the drives' ODEs
  int threads = 1;
};

class ShearEngine {
 public:
  virtual ~ShearEngine() = default;

  /// "soft", "rigid" or "contact_dynamics": the result file's engine attribute.
  virtual const char* name() const = 0;
  /// The grains as they are between windows.
  virtual const core::Particles& particles() const = 0;
  /// The box as the run has moved it (height, Lees-Edwards images).
  virtual core::Box box() const = 0;

  /// Whether the drive settles the layer before shearing (imposed pressure on plates).
  virtual bool settles() const = 0;
  /// One settling window; polls `clock` before every step.
  virtual SettlingWindow settle(ShearState& state, RunClock& clock) = 0;
  /// Starts the shear at the scene's rate: the initial velocity profile, the drives' shear
  /// stage, the sampling window.
  virtual void start_shear(ShearState& state) = 0;
  /// A window begun before a checkpoint, to be finished after the resume.
  virtual bool window_open() const = 0;
  /// Advances one sampling window (strain and time in `state` advanced with it).
  virtual void advance_window(ShearState& state, RunClock& clock) = 0;
  /// The window's plate forces and the bulk sample over `slab` in `bins` bins.
  virtual EngineSample measure(const ShearState& state, const LayerSlab& slab, int bins) = 0;
  /// The drives' checks after a sample (e.g. a stress-imposed layer that stopped flowing).
  virtual void after_sample(ShearState& state) = 0;
  /// Every contact of the last sample, for snapshots (engines whose row has contact_snapshots).
  virtual std::vector<ContactRow> contact_rows() const = 0;

  virtual void save(CheckpointWriter& out) = 0;
  /// Loads what save() wrote (the grains and cell the engine was built from came from it too).
  virtual void load(CheckpointReader& in) = 0;

  /// The engine's and its drives' attributes of the result file.
  virtual void add_attributes(RunRecord& record, const ShearState& state) const = 0;
  virtual EngineCost cost() const = 0;
  /// Words appended to the message of a numerical limit, naming what of this engine to change.
  virtual std::string failure_hint() const = 0;
};

/// The engines, one per file: built on the cell and grains of a run (which outlive them), its
/// drives prepared at `state` (the plate where the cell has it); `restart` is the state a run
/// takes from an earlier run (run.start_from, engines whose row has restart_from_run).
std::unique_ptr<ShearEngine> make_soft_shear_engine(const Scene& scene, const ShearCell& cell,
                                                    core::Particles& particles,
                                                    const std::optional<RestartState>& restart, ShearState& state);
std::unique_ptr<ShearEngine> make_rigid_shear_engine(const Scene& scene, const ShearCell& cell,
                                                     core::Particles& particles);
std::unique_ptr<ShearEngine> make_contact_dynamics_shear_engine(const Scene& scene, const ShearCell& cell,
                                                                core::Particles& particles,
                                                                const std::optional<RestartState>& restart);

}  // namespace granrheo::rheometer
