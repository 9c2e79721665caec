// Effective friction Eqs. (6)-(8): the closed form of the sharp limit against adaptive
// quadrature, the S*^2 approach to it, any law of the contact module, and measured
// force distributions (samples, histograms).
#include <catch2/catch.hpp>

#include "support/error_message.hpp"
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/errors.hpp"
#include "meanfield/effective_friction.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;
using contact::StepFriction;
using contact::TanhFriction;

using granrheo::testing::message_of;

TEST_CASE("Mean force of Eq. (8) and the sharp closed form", "[meanfield][effective]") {
  const MeanForceLaw f0;
  CHECK(f0.ratio(0.0) == 1.2);
  CHECK(f0.ratio(0.1) == Approx(1.2 + 0.23).epsilon(1e-15));
  const EffectiveFriction step(StepFriction(0.2, 0.7, 1.0));
  CHECK(step.closed_form());
  for (double i : {0.0, 0.05, 0.3})
    for (double x : {0.01, 0.3, 1.0, 5.0})
      CHECK(step(i, x) == Approx(0.2 + 0.5 * std::exp(-x / (1.2 + 23 * i * i))).epsilon(1e-15));
  CHECK(step(0.1, 0.0) == 0.7);
  CHECK(step.at_mean_force(0.0) == 0.2);
}

TEST_CASE("Quadrature reproduces the closed form of the step law to 1e-12", "[meanfield][effective][quadrature]") {
  // The same step law behind a type-erased callable: no closed form, quadrature split at F*.
  const StepFriction law(0.2, 0.7, 1.0);
  const FrictionFunction opaque{[law](double f) { return law.mu(f); }, {1.0}};
  const EffectiveFriction quad(opaque, 1.0);
  const EffectiveFriction exact(law);
  REQUIRE(!quad.closed_form());
  for (double i : {0.0, 0.1, 0.4})
    for (double x : {1e-6, 0.01, 0.2, 1.0, 3.0, 30.0, 300.0})
      CHECK(std::abs(quad(i, x) - exact(i, x)) < 1e-12);
}

TEST_CASE("Finite S*: quadrature tends to the sharp limit as S*/F* -> 0", "[meanfield][effective][quadrature]") {
  // Expanding around F*: mu~_tanh - mu~_step = (mu2 - mu1) (pi^2/24) (S*/F0)^2 exp(-F*/F0) + O(S*^4)
  // (the first order cancels because tanh(z) - sign(z) is odd).
  const double mu1 = 0.2, mu2 = 0.7, f_star = 1.0;
  for (double f0 : {0.3, 1.0, 4.0}) {
    const double sharp = sharp_effective_friction(mu1, mu2, f_star, f0);
    for (double s : {1e-2, 1e-3, 1e-4, 1e-6}) {
      const EffectiveFriction smooth(TanhFriction(mu1, mu2, f_star, s));
      const double diff = smooth.at_mean_force(f0) - sharp;
      const double second_order = (mu2 - mu1) * std::numbers::pi * std::numbers::pi / 24.0 *
                                  (s / f0) * (s / f0) * std::exp(-f_star / f0);
      if (s <= 1e-3) CHECK(std::abs(diff) < 1e-6);
      // Relative agreement with the asymptote: O((S*/F0)^2) corrections, quadrature ~1e-13.
      CHECK(std::abs(diff - second_order) < 0.05 * second_order + 2e-13);
    }
  }
  // And over (I, x) as used by the model (S*/F* = 1e-4).
  const EffectiveFriction sharp_law(StepFriction(mu1, mu2, f_star));
  const EffectiveFriction smooth_law(TanhFriction(mu1, mu2, f_star, 1e-4));
  for (double i : {0.001, 0.05, 0.2, 0.5})
    for (double x : {0.01, 0.1, 1.0, 5.0, 20.0}) CHECK(std::abs(smooth_law(i, x) - sharp_law(i, x)) < 1e-6);
}

TEST_CASE("Any friction law of the contact module can be averaged", "[meanfield][effective]") {
  // Coulomb: the average of a constant.
  const EffectiveFriction coulomb(contact::CoulombFriction(0.4), 1.0);
  CHECK(coulomb(0.1, 0.7) == Approx(0.4).epsilon(1e-13));
  // A table sampling the tanh law finely gives the tanh result up to the interpolation error.
  const TanhFriction tanh_law(0.2, 0.7, 1.0, 0.1);
  std::vector<double> f, m;
  for (int k = 0; k <= 400; ++k) {
    f.push_back(4.0 * k / 400);
    m.push_back(tanh_law.mu(f.back()));
  }
  const EffectiveFriction table(contact::TableFriction(f, m), 1.0);
  const EffectiveFriction smooth(tanh_law);
  for (double x : {0.1, 1.0, 3.0}) CHECK(std::abs(table(0.1, x) - smooth(0.1, x)) < 1e-6);
  // A lambda with declared features.
  const EffectiveFriction lambda(FrictionFunction{[](double fn) { return fn < 2.0 ? 0.1 : 0.5; }, {2.0}}, 2.0);
  CHECK(lambda.at_mean_force(1.0) == Approx(0.1 + 0.4 * std::exp(-2.0)).epsilon(1e-12));
}

TEST_CASE("Effective friction from measured forces: samples and histograms", "[meanfield][effective][measured]") {
  const StepFriction law(0.2, 0.7, 1.0);
  // Exponential forces of mean 1.5 N, drawn as exact quantiles (no sampling noise but the
  // discreteness 1/N).
  const int n = 200000;
  std::vector<double> forces(n);
  for (int k = 0; k < n; ++k) forces[k] = -1.5 * std::log(1.0 - (k + 0.5) / n);
  const double exact = sharp_effective_friction(0.2, 0.7, 1.0, 1.5);
  CHECK(effective_friction_of_samples(law, forces) == Approx(exact).margin(2e-5));
  // Histogram of the same distribution, fine bins, counts computed exactly per bin.
  std::vector<double> edges, weights;
  for (int k = 0; k <= 2000; ++k) edges.push_back(30.0 * k / 2000);
  for (int k = 0; k < 2000; ++k) weights.push_back(std::exp(-edges[k] / 1.5) - std::exp(-edges[k + 1] / 1.5));
  // Piecewise-uniform density within bins of width 0.015 N: error O(width^2/F0^2) ~ 1e-5.
  CHECK(effective_friction_of_histogram(law, edges, weights) == Approx(exact).margin(1e-4));
  // A measured shape drives the model: the exponential samples reproduce Eq. (7).
  const EffectiveFriction measured(law, 1.0, ForceShape::from_samples(forces, 400));
  const EffectiveFriction model(law);
  for (double x : {0.3, 1.0, 3.0}) CHECK(std::abs(measured(0.1, x) - model(0.1, x)) < 2e-3);
  // A narrower (non-exponential) shape: all forces equal to the mean -> mu_p(F0) exactly.
  const EffectiveFriction delta(law, 1.0, ForceShape::from_histogram(std::vector<double>{0.999, 1.001}, std::vector<double>{1.0}));
  CHECK(delta.at_mean_force(0.9) == Approx(0.2));
  CHECK(delta.at_mean_force(1.1) == Approx(0.7));
}

TEST_CASE("Bad force data and parameters are rejected", "[meanfield][effective][input]") {
  const StepFriction law(0.2, 0.7, 1.0);
  CHECK_THAT(message_of([&] { effective_friction_of_samples(law, std::vector<double>{}); }),
             Catch::Contains("normal force samples = 0") && Catch::Contains("no contacts"));
  CHECK_THAT(message_of([&] { effective_friction_of_samples(law, std::vector<double>{1.0, -2.0}); }),
             Catch::Contains("normal force sample[1] = -2") && Catch::Contains("not negative"));
  CHECK_THAT(message_of([&] {
               effective_friction_of_histogram(law, std::vector<double>{0.0, 1.0}, std::vector<double>{});
             }),
             Catch::Contains("empty"));
  CHECK_THAT(message_of([&] {
               effective_friction_of_histogram(law, std::vector<double>{-1.0, 1.0}, std::vector<double>{1.0});
             }),
             Catch::Contains("edge[0] = -1"));
  CHECK_THAT(message_of([&] {
               effective_friction_of_histogram(law, std::vector<double>{0.0, 1.0}, std::vector<double>{0.0});
             }),
             Catch::Contains("total weight = 0"));
  CHECK_THAT(message_of([&] { EffectiveFriction(law, -1.0); }), Catch::Contains("critical_force = -1"));
  const EffectiveFriction mu(law);
  CHECK_THAT(message_of([&] { mu(0.1, -1.0); }), Catch::Contains("F*/(P d^2) = -1"));
  CHECK_THAT(message_of([&] { mu(-0.1, 1.0); }), Catch::Contains("inertial_number = -0.1"));
  // Decreasing laws are refused where the inversion needs monotonicity.
  const EffectiveFriction falling(StepFriction(0.7, 0.2, 1.0));
  CHECK_THAT(message_of([&] { falling.require_non_decreasing("the test"); }),
             Catch::Contains("mu_p falls from 0.7") && Catch::Contains("the test needs"));
  CHECK_NOTHROW(mu.require_non_decreasing("the test"));
}
