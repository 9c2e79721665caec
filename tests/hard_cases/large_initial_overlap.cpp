// SPEC §8, large initial overlaps: a soft pair overlapping by 30% of a diameter would fly
// apart at a speed set by E (tens of m/s) and wreck the packing. The soft engine refuses such
// a state naming the pair and the overlap; the event-driven engine, whose spheres cannot
// overlap at all, refuses one beyond its tolerance (the packing's relaxation, which removes
// them, is tested in tests/core/test_packing.cpp).
#include <catch2/catch.hpp>

#include "contact/model_choice.hpp"
#include "core/event_driven_engine.hpp"
#include "core/soft_sphere_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "support/random_grains.hpp"

using namespace granrheo;
using namespace granrheo::contact;

TEST_CASE("Large initial overlap: the soft engine stops naming the grains and the overlap",
          "[hard_cases][overlap]") {
  const double d = 1e-3;
  const Material mat{};
  const double dt = mat.time_step(0.5 * d);
  core::Particles p;
  p.add({0, 0, 0}, 0.5 * d, 2500);
  p.add({0.7 * d, 0, 0}, 0.5 * d, 2500);
  const core::Box box({-10 * d, -10 * d, -10 * d}, {10 * d, 10 * d, 10 * d}, {false, false, false});
  const std::string what = testing::diagnostic_of([&] {
    core::SoftSphereEngine engine(p, box, make_frictional_model(mat, CoulombFriction(0.5), dt),
                                  {.time_step = dt, .skin = 1e-4});
  });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("grains 0 and 1") && Catch::Contains("overlap 0.3") &&
                       Catch::Contains("max_overlap_fraction"));
}

TEST_CASE("Large initial overlap: the event-driven engine refuses overlapping hard spheres",
          "[hard_cases][overlap]") {
  const core::Box box({0, 0, 0}, {10.0, 10.0, 10.0}, {true, true, true});
  const auto rule = testing::smooth(0.9);
  for (const auto& [overlap, printed] : {std::pair{0.3, "0.3"}, std::pair{0.01, "0.01"}}) {
    core::Particles p;
    p.add({5.0, 5.0, 5.0}, 0.5, 1000.0, {0.1, 0.0, 0.0});
    p.add({3.0, 3.0, 3.0}, 0.5, 1000.0);
    p.add({6.0 - overlap, 5.0, 5.0}, 0.5, 1000.0, {-0.1, 0.0, 0.0});
    const std::string what = testing::diagnostic_of([&] { core::EventDrivenEngine engine(p, box, rule); });
    INFO(what);
    CHECK_THAT(what, Catch::Contains("grains 0 and 2") && Catch::Contains(std::string("overlap by ") + printed) &&
                         Catch::Contains("relax the packing first"));
  }
  // Across a periodic face, too.
  core::Particles p;
  p.add({0.2, 5.0, 5.0}, 0.5, 1000.0);
  p.add({9.5, 5.0, 5.0}, 0.5, 1000.0);
  CHECK_THAT(testing::diagnostic_of([&] { core::EventDrivenEngine engine(p, box, rule); }),
             Catch::Contains("grains 0 and 1 overlap by 0.3"));
  // Round-off overlaps (packing tolerance) are accepted and resolve at the first collision.
  core::Particles q;
  q.add({5.0, 5.0, 5.0}, 0.5, 1000.0, {0.1, 0.0, 0.0});
  q.add({6.0 - 1e-9, 5.0, 5.0}, 0.5, 1000.0, {-0.1, 0.0, 0.0});
  core::EventDrivenEngine engine(q, box, rule);
  engine.advance_to(1.0);
  engine.synchronize();
  CHECK(engine.stats().collisions == 1);
  CHECK(testing::worst_overlap(q, box) <= 1e-9);
}
