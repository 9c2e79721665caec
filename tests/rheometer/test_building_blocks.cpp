// Building blocks of the rheometer against analytic results: sphere-slab volumes, block
// averaging of a correlated series, MSER transient detection, line fits, the shear's
// uniformity across the layer, the wall servo.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "rheometer/slab_volume.hpp"
#include "rheometer/statistics.hpp"
#include "rheometer/steady_state.hpp"
#include "rheometer/wall_servo.hpp"

using namespace granrheo::rheometer;

TEST_CASE("sphere-slab volume is exact", "[rheometer]") {
  const double r = 0.5e-3, v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  CHECK(sphere_slab_volume(0.0, r, -1.0, 1.0) == Approx(v).epsilon(1e-14));
  CHECK(sphere_slab_volume(0.0, r, 0.0, 1.0) == Approx(0.5 * v).epsilon(1e-14));
  CHECK(sphere_slab_volume(0.0, r, 2 * r, 3 * r) == 0.0);
  // Cap of height c: pi c^2 (3 r - c) / 3.
  const double c = 0.3 * r;
  CHECK(sphere_slab_volume(0.0, r, r - c, 1.0) == Approx(std::numbers::pi * c * c * (3 * r - c) / 3).epsilon(1e-12));
  // Slabs tiling space add up to the sphere.
  double sum = 0.0;
  for (int k = -10; k < 10; ++k) sum += sphere_slab_volume(0.123e-3, r, k * 0.07e-3, (k + 1) * 0.07e-3);
  CHECK(sum == Approx(v).epsilon(1e-12));
}

TEST_CASE("block averaging recovers the error of a correlated series", "[rheometer]") {
  // AR(1): x_k = a x_{k-1} + noise; the variance of the mean of n samples is
  // s^2/n (1 + a)/(1 - a) with s^2 = sigma^2/(1 - a^2), for n >> correlation time.
  const double a = 0.9, sigma = 1.0;
  const std::size_t n = 1 << 16;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> x(n);
  double prev = 0.0;
  for (auto& v : x) v = prev = a * prev + g(rng);
  const double s2 = sigma * sigma / (1 - a * a);
  const double expected = std::sqrt(s2 / n * (1 + a) / (1 - a));
  const MeanWithError m = block_average(x);
  // The plateau estimate from 16+ blocks has a relative scatter ~ 1/sqrt(2 * 16) = 18%; the
  // maximum over levels is biased up by about that much.
  CHECK(m.error > 0.8 * expected);
  CHECK(m.error < 1.5 * expected);
  CHECK(std::abs(m.mean) < 4 * expected);
  // The naive error ignores correlations and is sqrt((1-a)/(1+a)) = 0.23 times smaller.
  double var = 0.0;
  for (double v : x) var += (v - m.mean) * (v - m.mean);
  CHECK(std::sqrt(var / (n - 1) / n) < 0.4 * m.error);
}

TEST_CASE("MSER finds the end of a transient", "[rheometer]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.05);
  std::vector<double> x;
  for (int k = 0; k < 2000; ++k) x.push_back((k < 300 ? 1.0 + 2.0 * std::exp(-k / 60.0) : 1.0) + g(rng));
  const std::size_t cut = mser_truncation(x);
  CHECK(cut > 150);
  CHECK(cut < 600);
  std::vector<double> flat(2000);
  for (auto& v : flat) v = g(rng);
  CHECK(mser_truncation(flat) < 1000);  // never more than half
}

TEST_CASE("line fit", "[rheometer]") {
  const LineFit f = fit_line({0, 1, 2, 3}, {1, 3, 5, 7});
  CHECK(f.slope == Approx(2.0));
  CHECK(f.intercept == Approx(1.0));
  CHECK(f.r2 == Approx(1.0));
}

TEST_CASE("shear uniformity tells a uniform shear from a shear band at a plate", "[rheometer]") {
  // Gap 20 d in 40 bins (d = 1 mm), v_x(z) sampled at the bin centres.
  Profile uniform, banded;
  for (int b = 0; b < 40; ++b) {
    const double z = (b + 0.5) * 0.5e-3;
    uniform.z.push_back(z), banded.z.push_back(z);
    uniform.velocity_x.push_back(0.01 + 25.0 * z);  // 25/s, the bottom plate's grains slipping by 0.01 m/s
    // A plug sheared at 2/s below z = 16 d, a band carrying the rest up to 0.5 m/s.
    banded.velocity_x.push_back(z < 0.016 ? 2.0 * z : 0.032 + (0.5 - 0.032) * (z - 0.016) / (0.01975 - 0.016));
  }
  const double span = uniform.z.back() - uniform.z.front();  // 19.5 d
  CHECK(shear_uniformity(uniform, 25.0) == Approx(1.0).epsilon(1e-12));
  // Banded: the centre's 2/s carries 2 * 0.0195 / (0.5 - 0.0005) = 8% of the difference.
  CHECK(shear_uniformity(banded, 2.0) == Approx(2.0 * span / (0.5 - 2.0 * 0.25e-3)).epsilon(1e-12));
  CHECK(shear_uniformity(banded, 2.0) < localised_below);
  CHECK(std::isnan(shear_uniformity(Profile{}, 1.0)));
  Profile still = uniform;
  for (auto& v : still.velocity_x) v = 0.0;
  CHECK(std::isnan(shear_uniformity(still, 1.0)));
}

TEST_CASE("wall servo integrates the plate's ODE", "[rheometer]") {
  for (ServoIntegrator integrator : {ServoIntegrator::bdf, ServoIntegrator::adams}) {
    // Constant net force: z = z0 + v0 t + F t^2 / (2 M). CVODE restarts every step, so the
    // local tolerance 1e-10 adds up over the 100 steps.
    WallServo servo(integrator, 2.0, 1.0, 0.0, 0.5, 0.1, 1e-10, 1.0, true);
    for (int s = 0; s < 100; ++s) servo.advance(1e-3, {3.0, 0.0, 0.0});
    const double t = 0.1;
    CHECK(servo.position() == Approx(0.5 + 0.1 * t + 0.5 * t * t).epsilon(1e-7));
    CHECK(servo.velocity() == Approx(0.1 + 1.0 * t).epsilon(1e-7));
  }
  // Within one step, the layer response makes the plate follow the spring exactly: with k and
  // F held at z0, z(t) is the harmonic solution about z_eq.
  const double mass = 1.0, k = 100.0, dt = 0.01;
  WallServo servo(ServoIntegrator::bdf, mass, 0.0, 0.0, 1e-3, 0.0, 1e-10, 1e-3, true);
  servo.advance(dt, {-k * 1e-3, k, 0.0});
  CHECK(servo.position() == Approx(1e-3 * std::cos(std::sqrt(k / mass) * dt)).epsilon(1e-7));
}

