// SPEC §8, a light or stiffly servoed top plate: a plate of 1e-4 of its grains' mass on a
// layer of stiffness k oscillates at omega = sqrt(k/M), with omega dt far beyond the explicit
// limit of 2. The explicit update must stop with a diagnostic (not run on with a plate at
// infinity); CVODE's BDF, with the layer's response inside the step, stays stable.
#include <catch2/catch.hpp>

#include "hard_cases/hard_case_support.hpp"
#include "rheometer/shear_run.hpp"
#include "rheometer/wall_servo.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;

namespace {

// The plate on a linear layer of stiffness k around equilibrium z_eq: the force held over
// each step is F = load + k (z_eq - z); returns the largest |z - z_eq| over the last half.
double oscillate(ServoIntegrator integrator, double mass, double k, double dt, int steps, bool layer_response) {
  const double load = 1.0, z_eq = 0.0;
  WallServo servo(integrator, mass, load, 0.0, 1e-6, 0.0, 1e-6, 1e-6, layer_response);
  double worst = 0.0;
  for (int s = 0; s < steps; ++s) {
    const double f = load + k * (z_eq - servo.position());
    servo.advance(dt, {f, k, 0.0});
    if (s > steps / 2) worst = std::max(worst, std::abs(servo.position() - z_eq));
  }
  return worst;
}

}  // namespace

TEST_CASE("Stiff servo: omega dt = 10 blows up the explicit update, with a diagnostic; BDF is stable",
          "[hard_cases][servo]") {
  const double mass = 1e-4, k = 1e6, dt = 1e-4;  // omega dt = sqrt(k/M) dt = 10
  const std::string what = testing::diagnostic_of(
      [&] { oscillate(ServoIntegrator::explicit_verlet, mass, k, dt, 2000, false); });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("no longer finite") && Catch::Contains("drive.servo.integrator = \"bdf\""));
  // The within-step ODE is then the exact spring: the amplitude (1e-6) is kept, not amplified.
  CHECK(oscillate(ServoIntegrator::bdf, mass, k, dt, 2000, true) < 1.2e-6);
  // Near the limit the explicit update still works.
  CHECK(oscillate(ServoIntegrator::explicit_verlet, 1.0, 1.0, 1.0, 2000, false) < 1.5e-6);
}

TEST_CASE("Light plate: a shear cell with a plate of 1e-4 of its grains' mass", "[hard_cases][servo]") {
  // omega dt ~ 6 for the plate on the layer.
  auto scene = [](const char* integrator) {
    return testing::quick_scene(std::string("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\nmode = \"pressure\"\n"
                                            "pressure = 1000.0\ninertial_number = 0.1\n[drive.servo]\nmass_ratio = 1e-4\n"
                                            "integrator = \"") +
                                integrator + "\"\n[run]\nstrain = 3.0\ntransient_strain = 1.0\nprogress_seconds = 0.0\n");
  };
  const std::string what = testing::diagnostic_of([&] { run_shear_cell(scene("explicit")); });
  INFO(what);
  // The plate runs away within the first steps: stopped before it crushes the layer.
  CHECK_THAT(what, Catch::Contains("wall servo: the top plate moved") && Catch::Contains("radii in one step") &&
                       Catch::Contains("drive.servo.integrator = \"bdf\""));
  const RunOutcome r = run_shear_cell(scene("bdf"));
  CHECK(r.result("pressure").mean == Approx(1000.0).epsilon(0.02));
  CHECK(std::isfinite(r.result("mu").mean));
  CHECK(testing::largest_overlap(r) < 0.05);
}
