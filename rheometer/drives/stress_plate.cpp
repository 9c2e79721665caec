// Imposed shear stress tau on the top plate (SPEC §3; docs/rheometer.md): the plate's speed
// follows M_w x'' = F_x + tau Lx Ly, the vertical servo's ODE with the load -tau A. The rebuild
// test follows the plate's speed, and a layer that stopped flowing (a stress at or below its
// yield stress) ends the run instead of running forever.
#include <sstream>

#include "core/errors.hpp"
#include "rheometer/drive.hpp"
#include "rheometer/shear_engine.hpp"

namespace granrheo::rheometer {

namespace {

class StressPlate final : public Drive {
 public:
  // Built at rest; the shear restarts it at the speed of the initial profile.
  void prepare(DriveHost& host, ShearState&) override { make_servo(host, 0.0); }

  void start_shear(DriveHost& host, ShearState& state) override {
    make_servo(host, state.top_velocity);
    watch_.start(host.scene());
  }

  // The held force with the contacts' damping only: the plate slides past the grains it
  // touches, and many of those contacts slide, so their Mindlin stiffness (8 G* a) does not
  // resist its steady motion. Taken as a stiffness it would drag the plate by k (V - v) dt/2
  // every step, a bias of the imposed stress (measured: 5 Pa of 14 in the quick cell).
  // The held force alone is stable while sqrt(M_w / k) >> dt, true for any plate heavier
  // than about one grain per contact it makes.
  void before_step(DriveHost& host, ShearState& state, ShearStage stage) override {
    if (stage != ShearStage::shear) return;
    const double fx = host.top_force_now().x;
    LayerResponse layer{fx, 0.0, 0.0};
    if (host.scene().servo.layer_stiffness) layer.damping = host.top_response(fx, 0).damping;
    const double x0 = servo_->position();
    servo_->advance(host.time_step(), layer);
    state.top_velocity = (servo_->position() - x0) / host.time_step();
    check_plate_step(host, state.top_velocity, "v_x");
  }

  void check(DriveHost& host, ShearState& state) override {
    host.set_affine_flow(state.top_velocity / host.cell().gap(state.top_plane));
    const double elapsed = static_cast<double>(host.steps() - host.shear_start_step()) * host.time_step();
    watch_.check(host.scene(), state, elapsed, host.cell().gap(state.top_plane));
  }

  void save(CheckpointWriter& out) override { serialize(out); }
  void load(CheckpointReader& in) override { serialize(in); }
  long servo_evaluations() const override { return servo_->rhs_evaluations(); }

  void add_attributes(RunRecord& r) const override {
    r.text_attributes["rate_control"] = "shear_stress";
    r.numeric_attributes["imposed_shear_stress"] = imposed_stress_;
  }

 private:
  template <class Archive>
  void serialize(Archive& ar) {
    servo_->serialize(ar);
    watch_.serialize(ar);
  }

  void make_servo(DriveHost& host, double v) {
    const Scene& scene = host.scene();
    const ServoSpec& s = scene.servo;
    imposed_stress_ = scene.drive.rate_value;
    servo_ = std::make_unique<WallServo>(s.integrator, s.mass_ratio * host.cell().top_mass,
                                         -imposed_stress_ * host.cell().area, 0.0, 0.0, v, s.relative_tolerance,
                                         host.cell().diameter, s.layer_stiffness);
  }

  std::unique_ptr<WallServo> servo_;
  double imposed_stress_ = 0.0;  // [Pa]
  StallWatch watch_;
};

}  // namespace

void StallWatch::start(const Scene& scene) {
  strain_at_check_ = 0.0;
  next_check_ = 1.0 / scene.drive.initial_shear_rate;
}

// Once per time of one strain unit at the initial rate the layer must have sheared by 0.01,
// and it must reach run.strain within 20 times the time the initial rate needs.
void StallWatch::check(const Scene& scene, const ShearState& state, double elapsed, double gap) {
  constexpr double stalled_time_factor = 20.0;
  const double unit = 1.0 / scene.drive.initial_shear_rate;  // [s] one strain unit at the initial rate
  const bool too_long = elapsed >= stalled_time_factor * scene.run.strain * unit;
  if (elapsed < next_check_ && !too_long) return;
  const bool stopped = state.strain - strain_at_check_ < 0.01;
  next_check_ = elapsed + unit;
  strain_at_check_ = state.strain;
  if (!stopped && !too_long) return;
  std::ostringstream msg;
  msg << "under drive.shear_stress = " << scene.drive.rate_value << " Pa the layer ";
  if (stopped)
    msg << "stopped flowing: it sheared by less than 0.01 in the last " << unit << " s (one strain unit at "
        << "drive.initial_shear_rate = " << scene.drive.initial_shear_rate << " 1/s)";
  else
    msg << "sheared to strain " << state.strain << " of run.strain = " << scene.run.strain << " in "
        << stalled_time_factor << " times the time drive.initial_shear_rate = " << scene.drive.initial_shear_rate
        << " 1/s needs";
  msg << "; the plate's shear rate V_top/h is now " << state.top_velocity / gap
      << " 1/s: the imposed stress is at or below the layer's yield stress (it jammed), or "
         "drive.initial_shear_rate is far above the rate this stress gives";
  throw SimulationError(msg.str());
}

std::unique_ptr<Drive> make_stress_plate_drive() { return std::make_unique<StressPlate>(); }

}  // namespace granrheo::rheometer
