// SPEC §8, the last line of defence: a NaN entering the state (from a user's restart file, a
// bad velocity) is caught at the step where it appears instead of spreading through every
// grain it touches, and a time step that cannot advance is refused before the run.
#include <catch2/catch.hpp>

#include "contact/model_choice.hpp"
#include "core/soft_sphere_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "support/dense_box.hpp"

using namespace granrheo;
using namespace granrheo::contact;

TEST_CASE("Non-finite state: a NaN velocity stops the first step, naming the grain", "[hard_cases][nan]") {
  const double d = 1e-3;
  const Material mat{};
  const double dt = mat.time_step(0.5 * d);
  const core::Box box({0, 0, 0}, {8 * d, 8 * d, 8 * d}, {true, true, true});
  core::Particles p;
  p.add({d, d, d}, 0.5 * d, 2500, {std::nan(""), 0, 0});
  p.add({4 * d, 4 * d, 4 * d}, 0.5 * d, 2500);
  core::SoftSphereEngine engine(p, box, make_frictional_model(mat, CoulombFriction(0.5), dt),
                                {.time_step = dt, .skin = 1e-4});
  const std::string what = testing::diagnostic_of([&] { engine.step(); });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("grain 0"));
}

TEST_CASE("Non-finite state: a non-positive time step is refused", "[hard_cases][nan]") {
  auto b = testing::make_dense_box(100, 0.3, 0.0, 0.0);
  const Material mat{};
  CHECK_THROWS_WITH(core::SoftSphereEngine(b.particles, b.box, make_frictional_model(mat, CoulombFriction(0.5), b.dt),
                                           {.time_step = 0.0, .skin = 1e-4}),
                    Catch::Contains("time step dt = 0"));
}
