// The error model of `granrheo accuracy` (rheometer/error_model.hpp): power laws recovered from
// synthetic data, the split of an error into systematic and statistical parts, the Pareto front.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "rheometer/error_model.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;

TEST_CASE("The power-law fit recovers a known law from exact data", "[accuracy][error_model]") {
  // A dt-like systematic error 0.8 (dt/t_R)^2 and a strain-like statistical one 3% s^-1/2.
  for (auto [a, p] : {std::pair{0.8, 2.0}, std::pair{0.03, -0.5}, std::pair{1e-4, 1.0}}) {
    std::vector<double> x, y;
    for (double v : {0.02, 0.05, 0.1, 0.2, 0.3}) x.push_back(v), y.push_back(a * std::pow(v, p));
    const PowerLaw f = fit_power_law(x, y);
    CHECK(f.exponent == Approx(p).epsilon(1e-12));
    CHECK(f.prefactor == Approx(a).epsilon(1e-12));
    CHECK(f.exponent_error == Approx(0.0).margin(1e-10));
    CHECK(f.points == 5);
    CHECK(f.inverse(f(0.07)) == Approx(0.07).epsilon(1e-12));
  }
}

TEST_CASE("The power-law fit recovers a known law from noisy data within its error", "[accuracy][error_model]") {
  // y = 0.5 x^1.5 with 5% log-normal noise on 8 points over two decades; the exponent's standard
  // error is ~0.05 / (spread of ln x = 1.5) / sqrt(8) ~ 0.012: a 4 sigma band is 0.05. Weights
  // (y/sigma)^2 with sigma = 5% of y are equal, so the fit equals the unweighted one.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  int inside = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> x, y, s;
    for (int k = 0; k < 8; ++k) {
      const double v = 0.01 * std::pow(10.0, 2.0 * k / 7.0);
      const double exact = 0.5 * std::pow(v, 1.5);
      x.push_back(v), y.push_back(exact * std::exp(noise(rng))), s.push_back(0.05 * exact);
    }
    const PowerLaw f = fit_power_law(x, y, s);
    CHECK(std::abs(f.exponent - 1.5) < 0.05);
    inside += std::abs(f.exponent - 1.5) < 2.0 * f.exponent_error;
  }
  // The reported error is honest: about 95% of the fits lie within 2 of their sigmas.
  CHECK(inside >= 42);
}

TEST_CASE("The fit weighs precise points more and skips unusable ones", "[accuracy][error_model]") {
  // Two exact points of 2 x^-1 with tiny errors and one wild point with a huge error.
  const PowerLaw f = fit_power_law({1.0, 4.0, 2.0, 3.0, -1.0}, {2.0, 0.5, 10.0, 0.0, 5.0}, {1e-6, 1e-6, 100.0, 1.0, 1.0});
  CHECK(f.points == 3);  // y = 0 and x < 0 dropped
  CHECK(f.exponent == Approx(-1.0).epsilon(1e-6));
  CHECK(f.prefactor == Approx(2.0).epsilon(1e-6));
  CHECK_THROWS_AS(fit_power_law({1.0}, {1.0}), InputError);
  CHECK_THROWS_AS(fit_power_law({2.0, 2.0}, {1.0, 3.0}), InputError);
}

TEST_CASE("An error splits into a systematic part with its uncertainty and a statistical part", "[accuracy][error_model]") {
  const MeasuredValue ref{0.40, 0.003, 100.0}, run{0.42, 0.004, 10.0};
  const RelativeError e = relative_error(run, ref);
  CHECK(e.systematic == Approx(0.05));                   // (0.42 - 0.40) / 0.40
  CHECK(e.systematic_error == Approx(0.005 / 0.40));     // hypot(0.003, 0.004) / 0.40
  CHECK(e.statistical == Approx(0.004 / 0.42));
  CHECK(e.resolved());                                   // 0.05 > 2 * 0.0125
  CHECK(e.upper_bound() == Approx(0.05 + 2 * 0.0125));
  const RelativeError same = relative_error(ref, ref, true);
  CHECK(same.systematic == 0.0);
  CHECK(same.systematic_error == 0.0);
  CHECK_FALSE(relative_error({0.401, 0.003, 1.0}, ref).resolved());
}

TEST_CASE("The Pareto front keeps the points nothing beats in both cost and error", "[accuracy][error_model]") {
  //                 0     1     2     3     4
  const std::vector<double> cost = {1.0, 2.0, 3.0, 4.0, 2.5};
  const std::vector<double> err = {0.10, 0.05, 0.06, 0.01, 0.05};
  const auto front = pareto_front(cost, err);
  REQUIRE(front.size() == 3);
  CHECK(front[0] == 0);
  CHECK(front[1] == 1);
  CHECK(front[2] == 3);  // 2 is beaten by 1; 4 ties 1 in error at a higher cost
}
