// Imposed pressure on a Lees-Edwards box (no plates): the box height L_z is the servo's
// coordinate, M_b L_z'' = (P_zz - P) Lx Ly, with P_zz the whole box's virial and kinetic
// stress held from the last force evaluation. The grains are scaled with L_z and the images
// move at gamma_dot L_z. No settling stage: the box finds its height while shearing.
#include "rheometer/drive.hpp"
#include "rheometer/shear_engine.hpp"

namespace granrheo::rheometer {

namespace {

class PressureLeesEdwards final : public Drive {
 public:
  // M_b: mass_ratio times the grains of a 1.5 d slab (what a plate of the walled cell weighs).
  void prepare(DriveHost& host, ShearState& state) override {
    const ShearCell& cell = host.cell();
    const ServoSpec& s = host.scene().servo;
    const double gap = cell.gap(state.top_plane);
    const double slab_mass = cell.free_solid_volume * host.scene().grains.density * 1.5 * cell.diameter / gap;
    servo_ = std::make_unique<WallServo>(s.integrator, s.mass_ratio * slab_mass, host.scene().drive.pressure * cell.area,
                                         0.0, state.top_plane, 0.0, s.relative_tolerance, cell.diameter, false);
  }

  void before_step(DriveHost& host, ShearState& state, ShearStage) override {
    const ShearCell& cell = host.cell();
    const double dt = host.time_step();
    const double force = host.box_normal_stress() * cell.area;
    servo_->advance(dt, LayerResponse{force, 0.0, 0.0});
    const double height = servo_->position();
    check_plate_step(host, (height - state.top_plane) / dt);
    state.plate_vz = (height - state.top_plane) / dt;
    host.set_box_height(height);
    const double rate = state.top_velocity / cell.gap(state.top_plane);
    state.top_plane = height;
    state.top_velocity = rate * cell.gap(state.top_plane);
    host.set_shear_velocity(state.top_velocity);
  }

  void save(CheckpointWriter& out) override { servo_->serialize(out); }
  void load(CheckpointReader& in) override { servo_->serialize(in); }
  long servo_evaluations() const override { return servo_->rhs_evaluations(); }

 private:
  std::unique_ptr<WallServo> servo_;
};

}  // namespace

std::unique_ptr<Drive> make_pressure_lees_edwards_drive() { return std::make_unique<PressureLeesEdwards>(); }

}  // namespace granrheo::rheometer
