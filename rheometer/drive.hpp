#pragma once
// A drive of the soft engine's shear cell (SPEC §3): what holds the top plate (or the box
// height) and sets its speed, one file each in rheometer/drives/. The engine calls a drive
// before every step; each has prepare / before step / check / serialize. Adding a drive means
// one file there, one line in make_drives() and a column of the capability rows
// (rheometer/engine_capabilities.hpp).
#include <memory>
#include <vector>

#include "core/box.hpp"
#include "core/vec3.hpp"
#include "rheometer/checkpoint_archive.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_cell.hpp"
#include "rheometer/shear_state.hpp"
#include "rheometer/wall_servo.hpp"

namespace granrheo::rheometer {

/// What a drive reads and moves in the engine between two steps.
class DriveHost {
 public:
  virtual ~DriveHost() = default;
  virtual const Scene& scene() const = 0;
  virtual const ShearCell& cell() const = 0;
  virtual double time_step() const = 0;                ///< [s]
  virtual std::size_t steps() const = 0;               ///< steps so far, settling included
  virtual std::size_t shear_start_step() const = 0;    ///< the step the shear began at
  virtual double max_step_fraction() const = 0;        ///< [radii] the farthest a grain may move in a step
  /// [N] the grains' force on the top plate at the last force evaluation.
  virtual core::Vec3 top_force_now() const = 0;
  /// The layer's stiffness and damping on the top plate along `axis` (2: z, 0: x), with `force` held.
  virtual LayerResponse top_response(double force, int axis) const = 0;
  /// [Pa] sigma_zz of the whole periodic box at the last force evaluation (virial + kinetic).
  virtual double box_normal_stress() const = 0;
  virtual void set_box_height(double height) = 0;        ///< [m] grains scaled with it
  virtual void set_shear_velocity(double velocity) = 0;  ///< [m/s] Lees-Edwards images
  virtual void set_affine_flow(double rate) = 0;         ///< [1/s] the rebuild test's shear field
};

class Drive {
 public:
  virtual ~Drive() = default;
  /// Before the first step, fresh or resumed (a resumed drive then loads its state).
  virtual void prepare(DriveHost&, ShearState&) {}
  /// Whether the layer settles under this drive before shearing, and when it has settled.
  virtual bool settles() const { return false; }
  virtual bool settled(double /*pressure*/, double /*kinetic_energy_per_grain*/) const { return true; }
  /// At the start of the shear (the top plate at its imposed speed).
  virtual void start_shear(DriveHost&, ShearState&) {}
  /// Before every step: moves what the drive holds.
  virtual void before_step(DriveHost&, ShearState&, ShearStage) {}
  /// After every sample: throws SimulationError when the drive cannot go on.
  virtual void check(DriveHost&, ShearState&) {}
  virtual void save(CheckpointWriter&) {}
  virtual void load(CheckpointReader&) {}
  virtual long servo_evaluations() const { return 0; }
  virtual void add_attributes(RunRecord&) const {}
};

/// Under imposed shear stress, a layer that stopped flowing (a stress at or below its yield
/// stress) or creeps far slower than the initial rate ends the run with SimulationError,
/// instead of running forever (the stress drive of the soft engine and contact dynamics).
class StallWatch {
 public:
  void start(const Scene& scene);
  /// After a sample: `elapsed` [s] of shear, `gap` [m].
  void check(const Scene& scene, const ShearState& state, double elapsed, double gap);
  template <class Archive>
  void serialize(Archive& ar) {
    ar("next_stall_check", next_check_);
    ar("strain_at_stall_check", strain_at_check_);
  }

 private:
  double next_check_ = 0.0, strain_at_check_ = 0.0;  // [s] of shear, [-]
};

/// The scene's drives in the order they act in a step: the horizontal one (imposed shear
/// stress) before the vertical one (imposed pressure on the plate or the box height). An
/// imposed volume and an imposed rate need none.
std::vector<std::unique_ptr<Drive>> make_drives(const Scene& scene, bool restarted);

/// The plate (or box) may move no farther in a step than a grain may (max_step_fraction
/// radii): one that does is an unstable servo, stopped before it crushes the layer.
void check_plate_step(const DriveHost& host, double velocity, const char* component = "v_z");

// One per file in rheometer/drives/.
std::unique_ptr<Drive> make_pressure_plate_drive(bool restarted);
std::unique_ptr<Drive> make_pressure_lees_edwards_drive();
std::unique_ptr<Drive> make_stress_plate_drive();

}  // namespace granrheo::rheometer
