// SPEC §8, grains crossing periodic faces at high speed: a grain moving a good fraction of
// its radius per step wraps around the box many times, so the list is rebuilt almost every
// step and collisions across a face must still be found; one too fast for the time step
// must stop the run naming it; in the event-driven engine a grain 1e4 times faster than the
// rest keeps the event queue exact.
#include <catch2/catch.hpp>

#include "contact/model_choice.hpp"
#include "core/event_driven_engine.hpp"
#include "core/soft_sphere_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "support/random_grains.hpp"

using namespace granrheo;
using namespace granrheo::contact;
using core::Vec3;

namespace {

const double d = 1e-3;
const Material mat{};
const double dt = mat.time_step(0.5 * d);

auto frictional() { return make_frictional_model(mat, CoulombFriction(0.5), dt); }

}  // namespace

TEST_CASE("Fast periodic crossing: a grain at 0.43 radii per step collides across the face",
          "[hard_cases][periodic]") {
  // 50 m/s is 0.43 radii per step: the list is rebuilt nearly every step and the grain
  // wraps around x many times; it grazes a resting grain across the face (impact
  // parameter 0.95 d keeps the Hertz overlap within the limit).
  const double L = 8 * d;
  const core::Box box({0, 0, 0}, {L, L, L}, {true, true, true});
  core::Particles p;
  const double v = 50.0;
  p.add({0.6 * d, 4 * d, 4 * d}, 0.5 * d, 2500, {-v, 0, 0});
  p.add({L - 2.0 * d, 4.95 * d, 4 * d}, 0.5 * d, 2500, {});
  core::SoftSphereEngine engine(p, box, frictional(), {.time_step = dt, .skin = 1e-4});
  engine.run(400);
  const auto& q = engine.particles();
  const Vec3 momentum = q.linear_momentum();
  const double m0 = q.mass[0];
  CHECK(testing::state_is_finite(q));
  CHECK(std::abs(momentum.x / (m0 * -v) - 1.0) < 1e-12);
  CHECK(std::abs(momentum.y) < 1e-12 * m0 * v);
  const std::size_t struck = q.id[0] == 1 ? 0 : 1;
  CHECK(q.velocity[struck].x < -0.1);  // pushed along -x across the face
  CHECK(q.velocity[struck].y > 0.1);   // and away from the line of flight
  CHECK(engine.list_builds() > 100);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(q.position[i].x > -0.5 * d);  // wrapped, up to half a skin between rebuilds
    CHECK(q.position[i].x < L + 0.5 * d);
  }
  const std::size_t fast = 1 - struck;
  CHECK(q.image[fast][0] <= -2);  // crossed the x faces at least twice
}

TEST_CASE("Fast periodic crossing: a grain too fast for the time step stops the run, named",
          "[hard_cases][periodic]") {
  const core::Box box({0, 0, 0}, {8 * d, 8 * d, 8 * d}, {true, true, true});
  core::Particles p;
  p.add({d, d, d}, 0.5 * d, 2500, {200.0, 0, 0});
  p.add({4 * d, 4 * d, 4 * d}, 0.5 * d, 2500);
  core::SoftSphereEngine engine(p, box, frictional(), {.time_step = dt, .skin = 1e-4});
  const std::string what = testing::diagnostic_of([&] { engine.step(); });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("grain 0 moved") && Catch::Contains("radii in one step") &&
                       Catch::Contains("|v| = 200 m/s"));
}

TEST_CASE("Fast periodic crossing: a hard sphere 1e4 times faster than the rest keeps the queue exact",
          "[hard_cases][periodic]") {
  const core::Box box({0, 0, 0}, {10.0, 10.0, 10.0}, {true, true, true});
  const auto elastic = testing::smooth(1.0);
  core::Particles p = testing::random_grains(box, 300, 11, 0);
  p.velocity[0] = {7.3e3, -4.1e3, 2.9e3};
  core::EventDrivenEngine engine(p, box, elastic);
  auto energy = [&] {
    double e = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) e += 0.5 * p.mass[k] * norm2(p.velocity[k]);
    return e;
  };
  const double e0 = energy();
  for (int step = 0; step < 20000; ++step) {
    if (step % 2000 == 0) {
      const auto brute = engine.brute_force_next_event();
      const auto queued = engine.queued_next_event();
      REQUIRE(queued.time == Approx(brute.time).epsilon(1e-9));
    }
    REQUIRE(engine.process_one());
  }
  engine.synchronize();
  CHECK(testing::state_is_finite(p));
  for (std::size_t k = 0; k < p.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      CHECK(p.position[k][a] >= 0.0);
      CHECK(p.position[k][a] <= 10.0);
    }
  CHECK(engine.stats().list_rebuilds > 1000);
  CHECK(energy() == Approx(e0).epsilon(1e-10));
  CHECK(testing::worst_overlap(p, box) < 1e-12);
}
