// SPEC §8, grazing collisions: an impact parameter within round-off of the contact distance.
// The event-driven engine must decide hit or miss consistently (a miss by 1e-12 of sigma is a
// miss, a hit by as little a hit), touching or round-off-overlapping pairs collide at once if
// they approach and never if they recede; the soft engine's Mindlin spring on a contact of
// nearly zero area (k_t ~ sqrt(delta) -> 0) must stay finite.
#include <catch2/catch.hpp>

#include "contact/model_choice.hpp"
#include "core/event_driven_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "support/random_grains.hpp"
#include "support/two_grains.hpp"

using namespace granrheo;

TEST_CASE("Grazing: a miss by 1e-12 of the contact distance, and a hit by as little", "[hard_cases][grazing]") {
  const core::Box box({0, 0, 0}, {10.0, 10.0, 10.0}, {true, true, true});
  const auto elastic = testing::smooth(1.0);
  for (double offset : {1.0 - 1e-12, 1.0 + 1e-12}) {
    core::Particles p;
    p.add({2.0, 5.0, 5.0}, 0.5, 1000.0, {1.0, 0.0, 0.0});
    p.add({5.0, 5.0 + offset, 5.0}, 0.5, 1000.0, {});
    core::EventDrivenEngine engine(p, box, elastic);
    engine.advance_to(5.0);
    engine.synchronize();
    INFO("impact parameter / sigma = " << offset);
    CHECK(engine.stats().collisions == (offset < 1.0 ? 1u : 0u));
    // A grazing hit changes the velocities by ~sqrt(1 - b^2) ~ 1.4e-6: finite, energy kept.
    CHECK(std::abs(p.velocity[0].x + p.velocity[1].x - 1.0) < 1e-15);
    CHECK(p.kinetic_energy() == Approx(0.5 * p.mass[0]).epsilon(1e-14));
    CHECK(testing::worst_overlap(p, box) < 1e-12);
  }
}

TEST_CASE("Grazing: exact contact and round-off overlaps collide at once if approaching, never if receding",
          "[hard_cases][grazing]") {
  const core::Box box({0, 0, 0}, {10.0, 10.0, 10.0}, {true, true, true});
  const auto elastic = testing::smooth(1.0);
  for (double gap : {0.0, -1e-13, -1e-10}) {  // [sigma] distance - sigma
    for (double approach : {1.0, -1.0}) {
      core::Particles p;
      p.add({5.0, 5.0, 5.0}, 0.5, 1000.0, {0.5 * approach, 0.0, 0.0});
      p.add({6.0 + gap, 5.0, 5.0}, 0.5, 1000.0, {-0.5 * approach, 0.0, 0.0});
      core::EventDrivenEngine engine(p, box, elastic);
      engine.advance_to(1.0);
      engine.synchronize();
      INFO("gap " << gap << ", approaching " << (approach > 0));
      CHECK(engine.stats().collisions == (approach > 0 ? 1u : 0u));
      CHECK(p.velocity[0].x < 0.0);  // moving apart afterwards in both cases
      CHECK(p.velocity[1].x > 0.0);
      CHECK(testing::worst_overlap(p, box) <= 0.0);
    }
  }
}

TEST_CASE("Grazing: soft grains touching by 1e-9 of a diameter keep a finite Mindlin spring",
          "[hard_cases][grazing]") {
  // Grain 0, spinning at 500 rad/s, passes grain 1 at 1 mm/s with an impact parameter of
  // d (1 - 1e-9): the peak overlap is 1e-9 d, the contact radius a ~ sqrt(R delta) ~ 2e-8 m,
  // k_t = 8 G* a tiny, and the surfaces slide at 0.25 m/s. Slow enough (5 nm a step) that
  // the ~0.1 um of travel in contact spans ~18 steps.
  const double d = 1e-3, v = 1e-3, w = 500.0;
  const contact::Material mat{};
  const double dt = mat.time_step(0.5 * d);
  const auto model = contact::make_frictional_model(mat, contact::CoulombFriction(0.5), dt);
  const double b = d * (1.0 - 1e-9);
  const auto r = testing::collide(model, mat, d, {-5e-6, b, 0.0}, {0.0, 0.0, 0.0}, {v, 0.0, 0.0}, {0.0, 0.0, 0.0},
                                  dt, false, {0.0, 0.0, w});
  const double m = mat.density * M_PI / 6.0 * d * d * d, inertia = 0.1 * m * d * d;
  const double e0 = 0.5 * m * v * v + 0.5 * inertia * w * w;
  const auto& q = r.final_state;
  INFO("max overlap " << r.max_overlap / d << " d, contact time " << r.duration << " s, tangential impulse "
                      << r.tangential_impulse << " N s");
  CHECK(testing::state_is_finite(q));
  CHECK(r.duration > 5.0 * dt);  // the contact was resolved, not stepped over
  CHECK(r.max_overlap > 0.5e-9 * d);
  CHECK(r.max_overlap <= 1.0001e-9 * d);
  CHECK(q.velocity[0].x == Approx(v).epsilon(1e-3));  // barely deflected
  CHECK(q.kinetic_energy() <= e0 * (1.0 + 1e-12));   // nothing created
}
