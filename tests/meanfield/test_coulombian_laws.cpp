// Coulombian laws Eqs. (4)-(5) with the paper's parameter functions (Fig. 4 caption), and the
// pressure-imposed predictions Eqs. (2)-(3) in their limits F*/(P d^2) -> 0 and -> infinity.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/errors.hpp"
#include "meanfield/mean_field_model.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;

TEST_CASE("The paper's Coulombian laws: parameters and limits of Eqs. (4)-(5)", "[meanfield][coulomb]") {
  const auto laws = CoulombianRheology::paper();
  const auto p = laws.at(0.2);
  CHECK(p.mu_c == Approx(0.355 - 0.207 * std::exp(-6.956 * 0.2)).epsilon(1e-15));
  CHECK(p.mu_inf == Approx(0.742 - 0.300 * std::exp(-3.869 * 0.2)).epsilon(1e-15));
  CHECK(p.phi_c == Approx(0.584 + 0.055 * std::exp(-3.868 * 0.2)).epsilon(1e-15));
  CHECK(p.phi_m == 0.454);
  CHECK(p.inertial_scale == 0.5);
  // Eq. (4): mu_c at I = 0, halfway at I = I0, mu_inf as I -> infinity.
  CHECK(p.friction(0.0) == p.mu_c);
  CHECK(p.friction(0.5) == Approx(0.5 * (p.mu_c + p.mu_inf)).epsilon(1e-15));
  CHECK(p.friction(1e12) == Approx(p.mu_inf).epsilon(1e-11));
  // Eq. (5): phi_c at I = 0, phi_m at I = 1, linear in between.
  CHECK(p.volume_fraction(0.0) == p.phi_c);
  CHECK(p.volume_fraction(1.0) == Approx(p.phi_m).epsilon(1e-15));
  CHECK(p.volume_fraction(0.1) == Approx(0.9 * p.phi_c + 0.1 * p.phi_m).epsilon(1e-15));
  // Friction raises mu and lowers phi_c: phi_c(mu_2 = 0.7) = 0.5877 is the frictional jamming point.
  CHECK(laws.at(0.7).phi_c == Approx(0.58767).margin(1e-5));
  CHECK(laws.at(0.2).phi_c > laws.at(0.7).phi_c);
  CHECK(laws.friction(0.1, 0.7) > laws.friction(0.1, 0.2));
  CHECK_THROWS_AS(laws.at(-0.1), InputError);
  CHECK_THROWS_AS(p.friction(-1e-3), InputError);
}

TEST_CASE("Eqs. (2)-(3) tend to the mu_2 laws as F*/(P d^2) -> 0 and to the mu_1 laws as it -> infinity",
          "[meanfield][pressure]") {
  const auto laws = CoulombianRheology::paper();
  const MeanFieldModel sharp(laws, EffectiveFriction(contact::StepFriction(0.2, 0.7, 1.0)));
  const MeanFieldModel smooth(laws, EffectiveFriction(contact::TanhFriction(0.2, 0.7, 1.0, 0.1)));
  for (const MeanFieldModel* m : {&sharp, &smooth}) {
    for (double i : {1e-3, 0.01, 0.1, 0.3}) {
      // x = 1e-8: mu~_p = mu_2 - O(x/1.2); x = 1e3: exp(-1e3/F0) and tanh(-10) tails < 1e-8.
      CHECK(std::abs(m->friction(i, 1e-8) - laws.friction(i, 0.7)) < 1e-6);
      CHECK(std::abs(m->volume_fraction(i, 1e-8) - laws.volume_fraction(i, 0.7)) < 1e-6);
      CHECK(std::abs(m->friction(i, 1e3) - laws.friction(i, 0.2)) < 1e-6);
      CHECK(std::abs(m->volume_fraction(i, 1e3) - laws.volume_fraction(i, 0.2)) < 1e-6);
      // In between: monotone from the mu_2 to the mu_1 curve as x grows (Fig. 2).
      double last = m->friction(i, 1e-3);
      for (double x : {0.01, 0.1, 0.5, 1.0, 2.0, 5.0, 50.0}) {
        const double now = m->friction(i, x);
        CHECK(now <= last + 1e-15);
        last = now;
      }
    }
    // At fixed x the system moves towards the frictional curve as I grows (F0 grows, Eq. 8).
    CHECK(m->effective_friction(0.3, 1.0) > m->effective_friction(0.01, 1.0));
  }
  const auto st = sharp.state(0.05, 1.0);
  CHECK(st.friction == Approx(laws.friction(0.05, st.effective_friction)).epsilon(1e-15));
  CHECK(st.volume_fraction == Approx(laws.volume_fraction(0.05, st.effective_friction)).epsilon(1e-15));
}
