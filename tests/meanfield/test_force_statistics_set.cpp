// Force statistics files (meanfield/force_statistics_set.hpp): measured F0(I) and P(Fn/F0)
// for the mean field in place of Eqs. (7)-(8). Built from data drawn from Eqs. (7)-(8), they
// give back the paper's mean field; the file round trip is exact.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "contact/friction_laws.hpp"
#include "core/errors.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/force_statistics_set.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;
using granrheo::testing::message_of;

namespace {

/// Runs at I in [0.02, 0.4] whose <Fn>/(P d^2) follows Eq. (8) with relative noise 2%, and
/// exponential forces (Eq. 7) at unit mean.
ForceStatisticsSet eq8_statistics(std::uint64_t seed, int contacts = 200000) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::exponential_distribution<double> force(1.0);
  std::vector<MeasuredMeanForce> points;
  for (double i : {0.02, 0.05, 0.1, 0.2, 0.3, 0.4}) {
    const double truth = 1.2 + 23.0 * i * i, error = 0.02 * truth;
    points.push_back({i, truth + error * noise(rng), error, 0.5, 1000.0});
  }
  std::vector<double> f(static_cast<std::size_t>(contacts));
  for (double& x : f) x = force(rng);
  return measure_force_statistics(points, f);
}

double step_onset(const ForceStatisticsSet& s) {
  const MeanFieldModel model(CoulombianRheology::paper(),
                             EffectiveFriction(contact::StepFriction(0.2, 0.7, 1.0), s.shape(), s.mean_force));
  return dst_onset(model).volume_fraction;
}

}  // namespace

TEST_CASE("Force statistics drawn from Eqs. (7)-(8) give back the paper's mean field", "[meanfield][force_file]") {
  const ForceStatisticsSet s = eq8_statistics(1);
  // Eq. (8)'s coefficients within 3 standard errors.
  CHECK(std::abs(s.mean_force.constant - 1.2) < 3.0 * std::sqrt(s.mean_force_covariance(0, 0)));
  CHECK(std::abs(s.mean_force.inertial - 23.0) < 3.0 * std::sqrt(s.mean_force_covariance(1, 1)));
  CHECK_FALSE(s.inertial_held);
  CHECK(s.shape_contacts + s.shape_beyond == 200000);
  // The measured shape (64 bins of 1/8 on [0, 8]) against the exponential, at Eq. (8) itself:
  // phi_DST within 2e-4 of 0.582704 (50 to 200 bins of exponential samples: docs/meanfield.md).
  ForceStatisticsSet shape_only = s;
  shape_only.mean_force = {};
  CHECK(step_onset(shape_only) == Approx(0.582704).margin(2e-4));
  // And with the fitted F0(I): within what its errors allow (about 1e-3 here).
  CHECK(step_onset(s) == Approx(0.582704).margin(1.5e-3));
}

TEST_CASE("A force statistics file reads back exactly what was written", "[meanfield][force_file]") {
  const ForceStatisticsSet s = eq8_statistics(2, 5000);
  const ForceStatisticsSet back = parse_force_statistics(force_statistics_toml(s), "forces.toml");
  CHECK(back.mean_force.constant == s.mean_force.constant);
  CHECK(back.mean_force.inertial == s.mean_force.inertial);
  CHECK(back.mean_force_covariance == s.mean_force_covariance);
  CHECK(back.shape_edges == s.shape_edges);
  CHECK(back.shape_weights == s.shape_weights);
  REQUIRE(back.points.size() == s.points.size());
  CHECK(back.points[3].ratio == s.points[3].ratio);
  CHECK(step_onset(back) == step_onset(s));
}

TEST_CASE("A mean force falling with I is held at the bound of Eq. (8)'s form", "[meanfield][force_file]") {
  std::vector<MeasuredMeanForce> points{{0.1, 1.9, 0.05}, {0.2, 1.8, 0.05}, {0.3, 1.7, 0.05}};
  const ForceStatisticsSet s = measure_force_statistics(points, {0.5, 1.0, 1.5});
  CHECK(s.inertial_held);
  CHECK(s.mean_force.inertial == 0.0);
  CHECK(s.mean_force.constant == Approx(1.8).epsilon(1e-9));
  CHECK(force_statistics_toml(s).find("inertial_held = true") != std::string::npos);
}

TEST_CASE("Bad force statistics are refused naming what is wrong", "[meanfield][force_file]") {
  const std::vector<MeasuredMeanForce> two{{0.1, 1.4, 0.1}, {0.2, 2.1, 0.1}};
  CHECK(message_of<InputError>([&] { (void)measure_force_statistics(two, {1.0}); }).find(">= 3 runs") != std::string::npos);
  const std::vector<MeasuredMeanForce> one_rate{{0.1, 1.4, 0.1}, {0.1, 1.5, 0.1}, {0.1, 1.3, 0.1}};
  CHECK(message_of<InputError>([&] { (void)measure_force_statistics(one_rate, {1.0}); }).find("2 or more different I") !=
        std::string::npos);
  const std::string good = force_statistics_toml(eq8_statistics(3, 100));
  const auto refuse = [](const std::string& text, const std::string& expected) {
    const std::string m = message_of<InputError>([&] { (void)parse_force_statistics(text, "bad.toml"); });
    INFO(m);
    CHECK(m.find("bad.toml") != std::string::npos);
    CHECK(m.find(expected) != std::string::npos);
  };
  std::string t = good;
  refuse(t.replace(t.find("[shape]"), 7, "[shapes]"), "shapes is not a key of a force statistics file");
  t = good;
  refuse(t.replace(t.find("ratio = ["), 9, "ratio = [1.0, "), "values: allowed 6 (one per point)");
  t = good;
  refuse(t.replace(t.find("format = \"granrheo-forces\""), 26, "format = \"granrheo-rheology\""), "format");
}
