// Imposed pressure on the top plate (SPEC §3): its height follows
//   M_w z'' = F_z - P Lx Ly - c z'
// (CVODE, rheometer/wall_servo.hpp), the grains' force held from the last evaluation and
// linearised with the layer's stiffness and damping. Before the shear the plate settles on
// the layer at rest.
#include <cmath>

#include "rheometer/drive.hpp"
#include "rheometer/scene_physics.hpp"
#include "rheometer/shear_engine.hpp"

namespace granrheo::rheometer {

namespace {

class PressurePlate final : public Drive {
 public:
  explicit PressurePlate(bool restarted) : restarted_(restarted) {}

  void prepare(DriveHost& host, ShearState& state) override {
    const Scene& scene = host.scene();
    const ShearCell& cell = host.cell();
    const ServoSpec& s = scene.servo;
    const double mass = s.mass_ratio * cell.top_mass;
    pressure_ = scene.drive.pressure;
    // Damping as a fraction of the critical damping of the plate on a layer of stiffness
    // ~ k_contact * (plate contacts): estimated from a Hertz contact at an overlap where one
    // grain carries P d^2.
    double c = 0.0;
    if (s.damping_ratio > 0.0) {
      const double d = cell.diameter, estar = scene_material(scene).effective_modulus();
      const double fn = pressure_ * d * d;
      const double delta = std::cbrt(std::pow(3.0 * fn / (4.0 * estar * std::sqrt(0.25 * d)), 2.0));
      const double k = 2.0 * estar * std::sqrt(0.25 * d * delta) * cell.area / (d * d);
      c = 2.0 * s.damping_ratio * std::sqrt(k * mass);
    }
    // Absolute tolerance floor rtol * d: 1e-9 m at the default rtol, 1e-4 of a typical overlap.
    servo_ = std::make_unique<WallServo>(s.integrator, mass, pressure_ * cell.area, c, state.top_plane, 0.0,
                                         s.relative_tolerance, cell.diameter, s.layer_stiffness);
    layer_stiffness_ = s.layer_stiffness;
    diameter_ = cell.diameter;
  }

  // A restart's plate already carries the load.
  bool settles() const override { return !restarted_; }
  bool settled(double pressure, double kinetic_energy_per_grain) const override {
    const double quiet = 1e-4 * pressure_ * diameter_ * diameter_ * diameter_;  // [J] per grain
    return std::abs(pressure - pressure_) < 0.02 * pressure_ && kinetic_energy_per_grain < quiet;
  }

  void before_step(DriveHost& host, ShearState& state, ShearStage) override {
    const double fz = host.top_force_now().z;
    const LayerResponse layer = layer_stiffness_ ? host.top_response(fz, 2) : LayerResponse{fz, 0.0, 0.0};
    const double z0 = servo_->position();
    servo_->advance(host.time_step(), layer);
    const double vz = (servo_->position() - z0) / host.time_step();
    state.top_plane = servo_->position();
    check_plate_step(host, vz);
    state.plate_vz = vz;
  }

  void save(CheckpointWriter& out) override { servo_->serialize(out); }
  void load(CheckpointReader& in) override { servo_->serialize(in); }
  long servo_evaluations() const override { return servo_->rhs_evaluations(); }

 private:
  bool restarted_;
  double pressure_ = 0.0, diameter_ = 0.0;  // [Pa], [m]
  bool layer_stiffness_ = true;
  std::unique_ptr<WallServo> servo_;
};

}  // namespace

std::unique_ptr<Drive> make_pressure_plate_drive(bool restarted) { return std::make_unique<PressurePlate>(restarted); }

}  // namespace granrheo::rheometer
