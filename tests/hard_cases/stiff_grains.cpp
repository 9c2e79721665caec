// SPEC §8, very stiff grains (P/E <= 1e-6): the Rayleigh time step shrinks as E^-1/2 and the
// overlaps as E^-2/3 (static) or E^-2/5 (impacts); nothing else may change (no loss of precision in the tiny
// overlaps, no drift of the servo against a plate that barely moves).
#include <catch2/catch.hpp>

#include "contact/model_choice.hpp"
#include "core/soft_sphere_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "rheometer/shear_run.hpp"
#include "support/dense_box.hpp"

using namespace granrheo;
using namespace granrheo::contact;

TEST_CASE("Very stiff grains: a dense box at E = 1e11 Pa runs at its own Rayleigh time step",
          "[hard_cases][stiff]") {
  Material stiff;
  stiff.youngs_modulus = 1e11;
  auto b = testing::make_dense_box(500, 0.6, 0.5, 0.0, 17);
  const double dt = stiff.time_step(0.5e-3);
  CHECK(dt == Approx(Material{}.time_step(0.5e-3) * 1e-2).epsilon(1e-6));  // dt ~ E^-1/2
  core::SoftSphereEngine engine(b.particles, b.box, make_frictional_model(stiff, CoulombFriction(0.5), dt),
                                {.time_step = dt, .skin = 1e-4});
  const double e0 = engine.particles().kinetic_energy() + engine.elastic_energy();
  engine.run(2000);
  const double e1 = engine.particles().kinetic_energy() + engine.elastic_energy();
  INFO("E1/E0 = " << e1 / e0 << ", max overlap " << engine.stats().max_overlap_fraction);
  CHECK(testing::state_is_finite(engine.particles()));
  CHECK(e1 < e0);  // dissipative contacts never create energy
  CHECK(engine.stats().max_overlap_fraction < 1e-3);
}

TEST_CASE("Very stiff grains: a shear cell at P/E = 1e-6 holds its pressure with tiny overlaps",
          "[hard_cases][stiff]") {
  // E = 1e9 Pa under P = 1000 Pa, a 6 d x 6 d x 7 d cell: 10 times the steps of the quick
  // preset per strain unit.
  const auto s = testing::quick_scene(
      "[material]\nyoungs_modulus = 1e9\n[cell]\nlx_d = 6\nly_d = 6\nheight_d = 7\n"
      "[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\nmode = \"pressure\"\npressure = 1000.0\n"
      "inertial_number = 0.1\n[run]\nstrain = 2.0\ntransient_strain = 0.5\ncentral_exclusion_d = 2\n"
      "progress_seconds = 0.0\n");
  const rheometer::RunOutcome r = rheometer::run_shear_cell(s);
  const double overlap = testing::largest_overlap(r);
  INFO("P = " << r.result("pressure").mean << " Pa, mu = " << r.result("mu").mean << ", max overlap " << overlap);
  CHECK(std::isfinite(r.result("mu").mean));
  CHECK(r.result("pressure").mean == Approx(1000.0).epsilon(0.05));
  // The static overlap (P/E)^(2/3) d = 1e-4 d is the floor; at I = 0.1 impacts at v ~ I
  // sqrt(P/rho) set the largest, (rho v^2 / E)^(2/5) = (I^2 P/E)^(2/5) ~ 6e-4 d for a binary
  // collision: the worst contact of all samples within 10 times that, far below the limit 0.1.
  CHECK(overlap > 1e-4);
  CHECK(overlap < 6e-3);
}
