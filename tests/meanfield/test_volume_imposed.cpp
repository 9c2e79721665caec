// Volume-imposed inversion of Eq. (3) (Fig. 3b,c): branch structure at the paper's volume
// fractions, round trip phi -> (I, x) -> phi on every branch, folds and stability, the DST
// onset and the jump of rate-imposed sweeps, and the jammed curves above phi_c(mu_2).
#include <catch2/catch.hpp>

#include "support/error_message.hpp"
#include <cmath>

#include "core/errors.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/rigid_volume_imposed.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;

using granrheo::testing::message_of;

namespace {

MeanFieldModel paper_model() {
  return {CoulombianRheology::paper(), EffectiveFriction(contact::StepFriction(0.2, 0.7, 1.0))};
}


}  // namespace

TEST_CASE("phi = 0.57: one monotone branch from the mu_1 to the mu_2 plateau", "[meanfield][volume]") {
  const RigidVolumeImposed v(paper_model(), 0.57);
  const FlowCurve c = trace_flow_curve(v, {.shear_rate_min = 1e-3, .shear_rate_max = 100.0, .points = 300});
  CHECK(c.branches == 1);
  CHECK(c.folds.empty());
  CHECK(!c.jamming_pressure);
  REQUIRE(c.points.size() > 250);
  for (std::size_t k = 1; k < c.points.size(); ++k) {
    CHECK(c.points[k].shear_rate > c.points[k - 1].shear_rate);
    CHECK(c.points[k].pressure >= c.points[k - 1].pressure);
    CHECK(c.points[k].stable);
  }
  // Plateaus: P/(rho d^2 gd^2) = 1/I^2 with I from Eq. (5) at mu_1 and mu_2.
  const auto laws = CoulombianRheology::paper();
  auto plateau = [&](double mu) {
    const auto p = laws.at(mu);
    const double i = (p.phi_c - 0.57) / (p.phi_c - p.phi_m);
    return 1.0 / (i * i);
  };
  CHECK(c.points.front().pressure == Approx(plateau(0.2)).epsilon(1e-9));
  CHECK(c.points.back().pressure == Approx(plateau(0.7)).epsilon(2e-3));  // x ~ 1e-4 there
  CHECK(!shear_thickening_jump(v, c));
}

TEST_CASE("phi = 0.585: an S-curve with three branches, the middle one unstable", "[meanfield][volume]") {
  const RigidVolumeImposed v(paper_model(), 0.585);
  const FlowCurve c = trace_flow_curve(v);
  REQUIRE(c.branches == 3);
  REQUIRE(c.folds.size() == 2);
  const auto& up = c.folds[0];
  const auto& down = c.folds[1];
  CHECK(up.shear_rate > down.shear_rate);  // S-shape: the rate turns back
  CHECK(up.pressure < down.pressure);
  CHECK(std::abs(up.log_rate_slope) < 1e-6);  // d ln Gamma/ds = 0 at a fold
  CHECK(std::abs(down.log_rate_slope) < 1e-6);
  int counts[3] = {0, 0, 0};
  for (const auto& p : c.points) {
    if (p.fold) continue;
    ++counts[p.branch];
    CHECK(p.stable == (p.branch != 1));
    // dP/dGamma along the curve has the sign the flag says (P ~ Gamma^2 / I^2 in F*/d^2 units).
    CHECK((p.log_rate_slope < 0.0) == p.stable);
  }
  CHECK(counts[0] > 10);
  CHECK(counts[1] > 3);
  CHECK(counts[2] > 10);
  // Jumps of a rate-imposed sweep: up at the first fold to the upper branch, down at the second.
  const auto jump = shear_thickening_jump(v, c);
  REQUIRE(jump);
  CHECK(jump->shear_rate_up == Approx(up.shear_rate));
  REQUIRE(jump->pressure_after);
  CHECK(*jump->pressure_after > 10.0 * jump->pressure_before);
  REQUIRE(jump->shear_rate_down);
  CHECK(*jump->shear_rate_down == Approx(down.shear_rate));
  REQUIRE(jump->pressure_down_after);
  CHECK(*jump->pressure_down_after < *jump->pressure_down_before);
  // The up-sweep jump of the paper's model at 0.585 (docs/meanfield.md): Gamma_c = 0.0715.
  CHECK(jump->shear_rate_up == Approx(0.0715).margin(5e-4));
}

TEST_CASE("Round trip phi -> (I, x) -> phi to 1e-10 on every branch", "[meanfield][volume]") {
  const MeanFieldModel model = paper_model();
  const MeanFieldModel smooth(CoulombianRheology::paper(),
                              EffectiveFriction(contact::TanhFriction(0.2, 0.7, 1.0, 0.1)));
  for (const MeanFieldModel* m : {&model, &smooth}) {
    for (double phi : {0.57, 0.585, 0.5875, 0.59}) {
      const RigidVolumeImposed v(*m, phi);
      const FlowCurve c = trace_flow_curve(v, {.points = 120});
      REQUIRE(!c.points.empty());
      for (const auto& p : c.points) {
        CHECK(std::abs(m->volume_fraction(p.inertial_number, p.force_ratio) - phi) < 1e-10);
        CHECK(p.shear_rate == Approx(p.inertial_number / std::sqrt(p.force_ratio)).epsilon(1e-14));
        CHECK(p.pressure == Approx(1.0 / (p.inertial_number * p.inertial_number)).epsilon(1e-14));
      }
    }
  }
  // The other way: a pressure-imposed state (I, x) on each branch of the 0.585 curve is found
  // again from its phi.
  const RigidVolumeImposed v(model, 0.585);
  const FlowCurve c = trace_flow_curve(v);
  for (int branch = 0; branch < 3; ++branch) {
    for (const auto& p : c.points) {
      if (p.branch != branch || p.fold) continue;
      const double phi = model.volume_fraction(p.inertial_number, p.force_ratio);
      const auto i = RigidVolumeImposed(model, phi).inertial_number(p.force_ratio);
      REQUIRE(i);
      CHECK(std::abs(*i - p.inertial_number) < 1e-10);
      break;
    }
  }
}

TEST_CASE("DST onset of the paper's model between 0.580 and 0.585 with Gamma_c in [0.04, 0.10]",
          "[meanfield][volume][onset]") {
  const MeanFieldModel model = paper_model();
  const DstOnset onset = dst_onset(model);
  // Measured (docs/meanfield.md): phi_DST = 0.582704, Gamma_c = 0.0812 (paper: 0.583, ~0.06).
  CHECK(onset.volume_fraction > 0.580);
  CHECK(onset.volume_fraction < 0.585);
  CHECK(onset.state.shear_rate > 0.04);
  CHECK(onset.state.shear_rate < 0.10);
  CHECK(onset.volume_fraction == Approx(0.582704).margin(2e-6));
  CHECK(onset.state.shear_rate == Approx(0.0812).margin(5e-4));
  // Just below: monotone; just above: two folds close to Gamma_c.
  const FlowCurve below = trace_flow_curve(RigidVolumeImposed(model, onset.volume_fraction - 1e-4));
  CHECK(below.folds.empty());
  const FlowCurve above = trace_flow_curve(RigidVolumeImposed(model, onset.volume_fraction + 1e-4));
  REQUIRE(above.folds.size() == 2);
  CHECK(above.folds[0].shear_rate == Approx(onset.state.shear_rate).epsilon(0.01));
  // A finite transition width S* = 0.1 F* barely moves it (the correction is O(S*^2)).
  const MeanFieldModel smooth(CoulombianRheology::paper(),
                              EffectiveFriction(contact::TanhFriction(0.2, 0.7, 1.0, 0.1)));
  const DstOnset smooth_onset = dst_onset(smooth, {.phi_low = 0.58, .phi_high = 0.585});
  CHECK(smooth_onset.volume_fraction == Approx(onset.volume_fraction).margin(1e-4));
  CHECK(smooth_onset.state.shear_rate == Approx(onset.state.shear_rate).epsilon(0.01));
}

TEST_CASE("Above phi_c(mu_2) the curve ends jammed: Gamma -> 0 at a finite pressure", "[meanfield][volume]") {
  const RigidVolumeImposed v(paper_model(), 0.588);
  const FlowCurve c = trace_flow_curve(v);
  REQUIRE(c.jamming_pressure);
  CHECK(c.folds.size() == 1);
  CHECK(c.branches == 2);
  const auto jump = shear_thickening_jump(v, c);
  REQUIRE(jump);
  CHECK(!jump->pressure_after);  // nothing flows beyond the fold: it jams
  // Closest state to the jamming end: I -> 0 and phi_c(mu~_p(0, x_j)) = phi.
  const double x_jam = 1.0 / *c.jamming_pressure;
  CHECK(CoulombianRheology::paper().at(v.model().effective_friction(0.0, x_jam)).phi_c ==
        Approx(0.588).epsilon(1e-9));
}

TEST_CASE("Volume-imposed input errors", "[meanfield][volume][input]") {
  const MeanFieldModel model = paper_model();
  CHECK_THAT(message_of([&] { RigidVolumeImposed(model, 1.2); }),
             Catch::Contains("phi = 1.2 is invalid: allowed in (0, 1)"));
  CHECK_THAT(message_of([&] { RigidVolumeImposed(model, 0.0); }), Catch::Contains("phi = 0 is invalid"));
  CHECK_THAT(message_of([&] { RigidVolumeImposed(model, 0.4); }), Catch::Contains("> phi_m = 0.454"));
  const MeanFieldModel falling(CoulombianRheology::paper(), EffectiveFriction(contact::StepFriction(0.7, 0.2, 1.0)));
  CHECK_THAT(message_of([&] { RigidVolumeImposed(falling, 0.57); }), Catch::Contains("does not decrease"));
  const RigidVolumeImposed v(model, 0.57);
  CHECK_THAT(message_of([&] { trace_flow_curve(v, {.shear_rate_min = 1.0, .shear_rate_max = 0.1}); }),
             Catch::Contains("shear_rate_max = 0.1"));
  // Jammed at every rate: an empty curve that says why.
  const FlowCurve jammed = trace_flow_curve(RigidVolumeImposed(model, 0.62));
  CHECK(jammed.points.empty());
  CHECK(jammed.branches == 0);
  CHECK_THAT(jammed.note, Catch::Contains("jammed"));
}

TEST_CASE("A measured force distribution drives the whole volume-imposed pipeline",
          "[meanfield][volume][measured]") {
  // Exponential forces given as samples (exact quantiles) and binned into a histogram: the
  // piecewise-linear density made from it must give the onset of Eq. (7) up to the binning
  // (measured: 50 bins 0.582675, 100 bins 0.582698, 200 bins 0.582704 = Eq. 7).
  std::vector<double> forces(20000);
  for (std::size_t k = 0; k < forces.size(); ++k) forces[k] = -std::log(1.0 - (k + 0.5) / forces.size());
  const contact::StepFriction law(0.2, 0.7, 1.0);
  const MeanFieldModel measured(CoulombianRheology::paper(),
                                EffectiveFriction(law, 1.0, ForceShape::from_samples(forces, 100)));
  const DstOnset reference = dst_onset(paper_model());
  const DstOnset onset = dst_onset(measured, {.phi_low = 0.58, .phi_high = 0.585});
  CHECK(onset.volume_fraction == Approx(reference.volume_fraction).margin(2e-5));
  CHECK(onset.state.shear_rate == Approx(reference.state.shear_rate).epsilon(3e-3));
  const FlowCurve c = trace_flow_curve(RigidVolumeImposed(measured, 0.585), {.points = 60});
  CHECK(c.branches == 3);
}
