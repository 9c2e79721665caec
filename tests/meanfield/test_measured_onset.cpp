// The DST onset of measured flow curves (meanfield/measured_onset.hpp), checked on curves whose
// onset is known: the soft mean field's (tanh law, F*/(E d^2) = 1e-5), sampled at imposed
// stresses as a DEM stress sweep would be. The criterion must find the mean field's phi_DST
// whatever the stress step. Measured (parabola through the 6 curves): 0.58208 +- 0.00058 and
// 0.58221 +- 0.00034 from neighbour slopes at steps 1.1 and 1.2, 0.58220 and 0.58221 from
// cubic fits, against 0.58218; with 3% noise on the rates (16 curves), 0.5806 +- 0.0008.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "contact/friction_laws.hpp"
#include "core/errors.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/measured_onset.hpp"
#include "meanfield/soft_particles.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;

namespace {

MeanFieldModel tanh_model() {
  return {CoulombianRheology::paper(), EffectiveFriction(contact::TanhFriction(0.2, 0.7, 1.0, 0.1))};
}

/// The soft mean field at phi sampled at imposed stresses tau d^2/F*: Gamma interpolated in
/// ln tau along the curve (tau rises along it), with 0.3% "measurement" errors.
MeasuredCurve stress_sweep(double phi, const std::vector<double>& stresses) {
  const SoftVolumeImposed model(tanh_model(), phi, 1e-5);
  const FlowCurve c = trace_flow_curve(model, {.shear_rate_min = 1e-3, .shear_rate_max = 10.0, .points = 600});
  MeasuredCurve m{.label = "mean field", .volume_fraction = phi, .points = {}};
  for (double tau : stresses) {
    double rate = 0.0;
    for (std::size_t k = 0; k + 1 < c.points.size() && rate == 0.0; ++k) {
      const auto &a = c.points[k], &b = c.points[k + 1];
      const double ta = a.shear_stress * a.shear_rate * a.shear_rate, tb = b.shear_stress * b.shear_rate * b.shear_rate;
      if ((ta - tau) * (tb - tau) > 0.0) continue;
      const double w = std::log(tau / ta) / std::log(tb / ta);
      rate = std::exp((1.0 - w) * std::log(a.shear_rate) + w * std::log(b.shear_rate));
    }
    REQUIRE(rate > 0.0);
    m.points.push_back({rate, 3e-3 * rate, tau, 3e-3 * tau});
  }
  return m;
}

std::vector<double> stresses(double factor) {
  std::vector<double> r;
  for (double t = 0.15; t < 0.6; t *= factor) r.push_back(t);
  return r;
}

}  // namespace

TEST_CASE("The onset of sampled mean-field curves is the mean field's, whatever the stress step",
          "[meanfield][measured_onset]") {
  const double exact = soft_dst_onset(tanh_model(), 1e-5).volume_fraction;  // 0.58218
  for (double factor : {1.1, 1.2}) {
    std::vector<MeasuredCurve> curves;
    for (double phi : {0.576, 0.578, 0.580, 0.582, 0.584, 0.586}) curves.push_back(stress_sweep(phi, stresses(factor)));
    const MeasuredOnset o = measured_onset(curves);
    const MeasuredOnset cubic = measured_onset(curves, 2.0, 0.006, SlopeEstimate::cubic_fit);
    CHECK(cubic.volume_fraction == Approx(exact).margin(5e-4));
    INFO("cubic fit: " << cubic.volume_fraction << " +- " << cubic.error);
    INFO("stress factor " << factor << ": onset " << o.volume_fraction << " +- " << o.error << ", exact " << exact);
    CHECK(o.highest_monotone <= exact);
    CHECK(o.lowest_dst >= exact);
    CHECK(o.volume_fraction == Approx(exact).margin(5e-4));
  }
}

TEST_CASE("With noisy rates the cubic fit's slope finds the onset where the smallest pair slope is biased",
          "[meanfield][measured_onset]") {
  const double exact = soft_dst_onset(tanh_model(), 1e-5).volume_fraction;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double relative = 0.03;  // 3% on each rate, as the quick cell's stress-imposed runs
  std::vector<MeasuredCurve> curves;
  for (double phi : {0.574, 0.576, 0.578, 0.580, 0.582, 0.584, 0.586, 0.588})
    for (int seed = 0; seed < 2; ++seed) {
      MeasuredCurve c = stress_sweep(phi, stresses(1.2));
      for (auto& q : c.points) q.rate *= std::exp(relative * noise(rng)), q.rate_error = relative * q.rate, q.stress_error = 0.0;
      curves.push_back(c);
    }
  const MeasuredOnset pairs = measured_onset(curves, 2.0, 0.006, SlopeEstimate::neighbours);
  const MeasuredOnset fit = measured_onset(curves, 2.0, 0.006, SlopeEstimate::cubic_fit);
  INFO("exact " << exact << "; pairs " << pairs.volume_fraction << " +- " << pairs.error << "; cubic "
                << fit.volume_fraction << " +- " << fit.error);
  CHECK(std::abs(fit.volume_fraction - exact) < 3.0 * fit.error);
  CHECK(fit.error < 0.003);
}

TEST_CASE("A measured curve needs three distinct imposed values", "[meanfield][measured_onset]") {
  MeasuredCurve c{.label = "c", .volume_fraction = 0.57, .points = {{1.0, 0.0, 10.0, 0.1}, {2.0, 0.0, 30.0, 0.1}}};
  CHECK(granrheo::testing::message_of<InputError>([&] { (void)curve_slope(c); }).find(">= 3") != std::string::npos);
  c.points.push_back({2.5, 0.0, 30.0, 0.1});
  CHECK(granrheo::testing::message_of<InputError>([&] { (void)curve_slope(c); }).find("different from every other") !=
        std::string::npos);
}
