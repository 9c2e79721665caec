// Soft-particle extension Eq. (9): Bagnold scaling P ~ gammadot^2 at small reduced rate, the
// elastic P ~ gammadot^(1/2) at large, its inverse, and its use with mu~_p (Fig. 3b,c).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/errors.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/rigid_volume_imposed.hpp"
#include "meanfield/soft_particles.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;

namespace {

/// d ln P / d ln gammadot of Eq. (9) for grains of constant mu_p, in SI units.
double pressure_exponent(double shear_rate) {
  const SoftParticleLaw law;
  const auto laws = CoulombianRheology::paper();
  auto p = [&](double g) { return soft_particle_pressure(law, laws, 0.5, 0.57, g, 1e-3, 2500.0, 1e7); };
  const double h = 1e-4;
  return (std::log(p(shear_rate * (1 + h))) - std::log(p(shear_rate * (1 - h)))) /
         (std::log1p(h) - std::log1p(-h));
}

}  // namespace

TEST_CASE("Eq. (9): Bagnold at small reduced rate, elastic at large", "[meanfield][soft]") {
  const SoftParticleLaw law;
  // gh = 1e-4: the elastic term corrects the exponent by (3/2) gh^(3/2)/b ~ 5e-5.
  for (double g : {1e-6, 1e-4}) {
    CHECK(law.pressure_over_modulus(g) == Approx(0.025 * g * g).epsilon(2e-4));
  }
  CHECK(law.pressure_over_modulus(1e6) == Approx(0.025 * 0.029 * 1e3).epsilon(1e-10));
  // The exponent in gammadot at fixed phi, E, d: 2 (rigid) -> 1/2 (elastic).
  // gh = sqrt(rho) d gd / (sqrt(E) (phi_c(0.5) - 0.57)) ~ 9e-4 gd [s].
  CHECK(pressure_exponent(1e-2) == Approx(2.0).margin(1e-4));
  CHECK(pressure_exponent(1e9) == Approx(0.5).margin(1e-4));
  const double middle = pressure_exponent(1e2);
  CHECK(middle > 0.5);
  CHECK(middle < 2.0);
  // Inverse.
  for (double g : {1e-8, 1e-3, 0.1, 1.0, 1e3, 1e8}) CHECK(law.reduced_rate(law.pressure_over_modulus(g)) == Approx(g).epsilon(1e-12));
  CHECK(law.reduced_rate(0.0) == 0.0);
  CHECK_THROWS_AS(reduced_shear_rate(1.0, 1e-3, 2500, 1e7, 0.58, 0.59), InputError);
  CHECK_THROWS_AS((SoftParticleLaw{.a = -1.0}.validate()), InputError);
}

TEST_CASE("Soft grains with mu~_p: rigid plateau at low rate, slope -3/2 at high rate (Fig. 3c)",
          "[meanfield][soft]") {
  const MeanFieldModel model(CoulombianRheology::paper(), EffectiveFriction(contact::StepFriction(0.2, 0.7, 1.0)));
  for (double phi : {0.57, 0.585}) {
    const SoftVolumeImposed soft(model, phi, 1e-5);
    const FlowCurve c = trace_flow_curve(soft, {.shear_rate_min = 1e-3, .shear_rate_max = 1e4, .points = 400});
    REQUIRE(c.points.size() > 100);
    const auto& lo = c.points.front();
    const auto& hi = c.points.back();
    // Low rate: Eq. (9) -> a / (phi_c(mu_1) - phi)^2 (Bagnold), mu~_p -> mu_1.
    const double gap = CoulombianRheology::paper().at(0.2).phi_c - phi;
    CHECK(lo.pressure == Approx(0.025 / (gap * gap)).epsilon(1e-3));
    // High rate: P/(rho d^2 gd^2) ~ Gamma^(-3/2).
    const auto& before = c.points[c.points.size() - 6];
    const double slope = std::log(hi.pressure / before.pressure) / std::log(hi.shear_rate / before.shear_rate);
    CHECK(slope == Approx(-1.5).margin(0.02));
    for (const auto& p : c.points) {  // state solves the soft relation exactly
      const double g = p.shear_rate * std::sqrt(1e-5) /
                       (CoulombianRheology::paper().at(p.effective_friction).phi_c - phi);
      CHECK(SoftParticleLaw{}.pressure_over_modulus(g) == Approx(1e-5 / p.force_ratio).epsilon(1e-10));
    }
  }
  // At 0.585 the soft curve is still S-shaped at F*/(E d^2) = 1e-5: the elastic regime starts
  // well above the jump.
  const FlowCurve s = trace_flow_curve(SoftVolumeImposed(model, 0.585, 1e-5));
  CHECK(s.folds.size() == 2);
  // Its onset (measured: 0.5821) lies below the rigid one (0.5827): a = 0.025 > (phi_c - phi_m)^2.
  const DstOnset onset = soft_dst_onset(model, 1e-5);
  CHECK(onset.volume_fraction > 0.580);
  CHECK(onset.volume_fraction < dst_onset(model).volume_fraction);
}
