// SPEC §8, inelastic collapse in the event-driven engine: infinitely many collisions in a
// finite time. A column of ten grains hitting a wall at e = 0.2 (Bernu & Mazighi 1990: a 1-d
// column of N grains collapses for e below about 1 - pi/N) must stop with a diagnostic naming
// the grain, or run on finitely with the TC model (elastic collisions within a contact time).
#include <catch2/catch.hpp>

#include "core/event_driven_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "support/random_grains.hpp"

using namespace granrheo;

namespace {

core::Particles column() {
  core::Particles p;
  for (int k = 0; k < 10; ++k) p.add({2.0 + 1.001 * k, 5.0, 5.0}, 0.5, 1000.0, {k == 0 ? 1.0 : 0.0, 0, 0});
  p.add({2.0 + 1.001 * 10, 5.0, 5.0}, 0.5, 1000.0);
  p.freeze(10);
  return p;
}

const core::Box column_box({0, 0, 0}, {15.0, 10.0, 10.0}, {false, false, false});

}  // namespace

TEST_CASE("Inelastic collapse: a column at e = 0.2 stops naming the grain", "[hard_cases][collapse]") {
  core::Particles p = column();
  const auto rule = testing::smooth(0.2);
  core::EventDrivenEngine engine(p, column_box, rule);
  const std::string what = testing::diagnostic_of([&] { engine.advance_to(100.0); });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("inelastic collapse") && Catch::Contains("grain "));
}

TEST_CASE("Inelastic collapse: the TC model keeps the column finite, energy bounded", "[hard_cases][collapse]") {
  // TC with the Hertz contact time of E = 1e7 Pa grains.
  core::Particles p = column();
  const auto rule = testing::smooth(0.2, true, 1e7 / (2.0 * (1.0 - 0.09)));
  core::EventDrivenEngine engine(p, column_box, rule);
  REQUIRE_NOTHROW(engine.advance_to(100.0));
  engine.synchronize();
  CHECK(testing::state_is_finite(p));
  CHECK(p.kinetic_energy() <= 0.5 * p.mass[0] * 1.0);
  CHECK(engine.stats().elastic_collisions > 0);
}
