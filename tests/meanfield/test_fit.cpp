// Fitting the Coulombian laws (Eqs. 4-5, Fig. 4) from synthetic noisy constant-mu_p data:
// recovery of the paper's parameters, honest standard errors, and refusal of data that cannot
// constrain a parameter.
#include <catch2/catch.hpp>

#include "support/error_message.hpp"
#include <cmath>
#include <random>
#include <vector>

#include "core/errors.hpp"
#include "meanfield/coulombian_fit.hpp"
#include "meanfield/synthetic_runs.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;

using granrheo::testing::message_of;

namespace {

/// Exact points of Eqs. (4)-(5) at mu_p: `count` inertial numbers log-spaced in [1e-3, 0.5].
std::vector<RheologyPoint> exact_run(const CoulombianRheology& truth, double mu_p, int count) {
  std::vector<RheologyPoint> points;
  for (int k = 0; k < count; ++k) {
    const double i = std::pow(10.0, -3.0 + (std::log10(0.5) + 3.0) * k / (count - 1));
    points.push_back({i, truth.friction(i, mu_p), truth.volume_fraction(i, mu_p)});
  }
  return points;
}

/// The default campaign (11 mu_p in [0.05, 0.9], 20 I in [1e-3, 0.5]) fitted on both levels.
CoulombianRheologyFit fit_campaign(std::uint64_t seed, double mu_noise, double phi_noise,
                                   bool free_i0 = false) {
  SyntheticCampaign c;
  c.friction_noise = mu_noise;
  c.volume_fraction_noise = phi_noise;
  c.seed = seed;
  const auto runs = synthetic_campaign(CoulombianRheology::paper(), c);
  return fit_coulombian_rheology(fit_runs(runs, {.free_inertial_scale = free_i0}));
}

struct Recovered {
  const char* name;
  Estimate estimate;
  double truth;
};

std::vector<Recovered> recovered(const CoulombianRheologyFit& f) {
  return {{"mu_c asymptote", f.mu_c.asymptote, 0.355},   {"mu_c amplitude", f.mu_c.amplitude, -0.207},
          {"mu_c rate", f.mu_c.rate, 6.956},             {"mu_inf asymptote", f.mu_inf.asymptote, 0.742},
          {"mu_inf amplitude", f.mu_inf.amplitude, -0.300}, {"mu_inf rate", f.mu_inf.rate, 3.869},
          {"phi_c asymptote", f.phi_c.asymptote, 0.584}, {"phi_c amplitude", f.phi_c.amplitude, 0.055},
          {"phi_c rate", f.phi_c.rate, 3.868},           {"phi_m", f.phi_m.asymptote, 0.454}};
}


}  // namespace

TEST_CASE("Fit of Eqs. (4)-(5) at one mu_p recovers the parameters exactly without noise",
          "[meanfield][fit]") {
  const auto truth = CoulombianRheology::paper();
  const auto unweighted = exact_run(truth, 0.3, 12);
  for (bool free : {false, true}) {
    const auto fit = fit_constant_friction(0.3, unweighted, {.free_inertial_scale = free});
    const auto p = truth.at(0.3);
    CHECK(fit.mu_c.value == Approx(p.mu_c).epsilon(1e-9));
    CHECK(fit.mu_inf.value == Approx(p.mu_inf).epsilon(1e-9));
    CHECK(fit.inertial_scale.value == Approx(0.5).epsilon(1e-8));
    CHECK(fit.phi_c.value == Approx(p.phi_c).epsilon(1e-12));
    CHECK(fit.phi_m.value == Approx(p.phi_m).epsilon(1e-12));
    CHECK(fit.friction_rms < 1e-12);
    CHECK(fit.inertial_scale.standard_error == (free ? Approx(0.0).margin(1e-8) : Approx(0.0)));
  }
}

TEST_CASE("Both fit levels recover the paper's parameters within 2% from noisy data", "[meanfield][fit]") {
  // Campaign: 11 values of mu_p in [0.05, 0.9], 20 inertial numbers each, noise 5e-4 on mu
  // (0.1-0.2%) and 1e-4 on phi. The hardest parameter is the rate of mu_inf (standard error
  // 0.9% here, 1.8% at twice the noise: mu_inf is an extrapolation to I -> infinity from I <= 0.5).
  const auto fit = fit_campaign(7, 5e-4, 1e-4);
  for (const auto& r : recovered(fit)) {
    INFO(r.name << " = " << r.estimate.value << " +- " << r.estimate.standard_error << ", true " << r.truth);
    CHECK(std::abs(r.estimate.value / r.truth - 1.0) < 0.02);
    CHECK(r.estimate.standard_error > 0.0);
    CHECK(std::abs(r.estimate.value - r.truth) < 4.0 * r.estimate.standard_error);
  }
  CHECK(fit.inertial_scale.value == 0.5);
  CHECK(fit.phi_m.form == LawForm::constant);
  // The fitted rheology is usable as the model's laws.
  const auto laws = fit.rheology();
  CHECK(laws.volume_fraction(0.1, 0.7) == Approx(CoulombianRheology::paper().volume_fraction(0.1, 0.7)).epsilon(1e-3));
  // I0 free: recovered too (each run fits it; the second level averages).
  const auto free = fit_campaign(8, 5e-4, 1e-4, true);
  CHECK(free.inertial_scale.value == Approx(0.5).epsilon(0.02));
  CHECK(free.inertial_scale.standard_error > 0.0);
}

TEST_CASE("Reported standard errors match the scatter of repeated fits", "[meanfield][fit]") {
  // Pull = (estimate - truth)/error over 30 independent campaigns: rms ~ 1 for honest errors
  // (30 samples: the rms of a unit normal lies in [0.75, 1.25] with ~95% probability).
  const auto truth_list = recovered(fit_campaign(100, 1e-3, 2e-4));
  std::vector<double> pull2(truth_list.size(), 0.0);
  const int campaigns = 30;
  for (int s = 0; s < campaigns; ++s) {
    const auto r = recovered(fit_campaign(100 + s, 1e-3, 2e-4));
    for (std::size_t j = 0; j < r.size(); ++j) {
      const double pull = (r[j].estimate.value - r[j].truth) / r[j].estimate.standard_error;
      pull2[j] += pull * pull;
    }
  }
  for (std::size_t j = 0; j < pull2.size(); ++j) {
    INFO(truth_list[j].name);
    const double rms = std::sqrt(pull2[j] / campaigns);
    CHECK(rms > 0.6);
    CHECK(rms < 1.4);
  }
}

TEST_CASE("Fits refuse data that cannot constrain a parameter", "[meanfield][fit][input]") {
  const auto truth = CoulombianRheology::paper();
  // All points at one I: mu_c and mu_inf enter only in one combination.
  std::vector<RheologyPoint> one_rate;
  for (int k = 0; k < 6; ++k) one_rate.push_back({0.05, truth.friction(0.05, 0.3) + 1e-3 * (k % 3), 0.58, 0.0, 0.0});
  CHECK_THAT(message_of([&] { fit_constant_friction(0.3, one_rate); }),
             Catch::Contains("needs at least 2 different I values") && Catch::Contains("mu_p = 0.3"));
  // Two values of I but I0 free: three parameters, two independent equations.
  one_rate[0].inertial_number = one_rate[1].inertial_number = 0.2;
  CHECK_THAT(message_of([&] { fit_constant_friction(0.3, one_rate, {.free_inertial_scale = true}); }),
             Catch::Contains("needs at least 3 different I values"));
  // A rank-deficient Jacobian: two parameters that enter only through their sum.
  LeastSquaresProblem twin;
  twin.name = "twin";
  twin.parameter_names = {"a", "b"};
  twin.residual_count = 4;
  const double x[4] = {1.0, 2.0, 3.0, 4.0}, y[4] = {1.0, 2.0, 3.0, 4.1};
  twin.residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    r.resize(4);
    for (int k = 0; k < 4; ++k) r[k] = y[k] - (p[0] + p[1]) * x[k];
  };
  twin.jacobian = [&](const Eigen::VectorXd&, Eigen::MatrixXd& j) {
    j.resize(4, 2);
    for (int k = 0; k < 4; ++k) j(k, 0) = j(k, 1) = -x[k];
  };
  CHECK_THAT(message_of([&] { solve_least_squares(twin, Eigen::VectorXd::Constant(2, 0.5)); }),
             Catch::Contains("cannot constrain a and b separately"));
  // I0 free but only I << I0: Eq. (4) is linear there and fixes (mu_inf - mu_c)/I0 only.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<RheologyPoint> quasi_static;
  for (int k = 0; k < 15; ++k) {
    const double i = 1e-4 * (1 + k);
    quasi_static.push_back({i, truth.friction(i, 0.3) + 1e-4 * gauss(rng), truth.volume_fraction(i, 0.3), 0.0, 0.0});
  }
  CHECK_THAT(message_of([&] { fit_constant_friction(0.3, quasi_static, {.free_inertial_scale = true}); }),
             Catch::Contains("cannot constrain"));
  CHECK_NOTHROW(fit_constant_friction(0.3, quasi_static));  // with I0 held it is fine
  // Too few points for the parameters.
  std::vector<RheologyPoint> two{{0.01, 0.3, 0.58}, {0.1, 0.4, 0.57}};
  CHECK_THAT(message_of([&] { fit_constant_friction(0.3, two); }),
             Catch::Contains("needs more data points than its 2 parameters, got 2"));
  // Empty data.
  CHECK_THAT(message_of([&] { fit_constant_friction(0.3, std::vector<RheologyPoint>{}); }),
             Catch::Contains("no points"));
  // Second level: one mu_p only, or an exponential for a constant quantity.
  const std::vector<double> same{0.3, 0.3, 0.3, 0.3, 0.3};
  const std::vector<Estimate> values{{0.30, 1e-3}, {0.301, 1e-3}, {0.299, 1e-3}, {0.3, 1e-3}, {0.302, 1e-3}};
  CHECK_THAT(message_of([&] { fit_parameter_law("mu_c", same, values, LawForm::exponential); }),
             Catch::Contains("needs at least 3 different mu_p values") && Catch::Contains("got 1"));
  const std::vector<double> spread{0.05, 0.2, 0.4, 0.6, 0.9};
  CHECK_THAT(message_of([&] { fit_parameter_law("phi_m", spread, values, LawForm::exponential); }),
             Catch::Contains("cannot constrain phi_m"));
  CHECK_NOTHROW(fit_parameter_law("phi_m", spread, values, LawForm::constant));
  // Bad values.
  std::vector<RheologyPoint> bad{{0.01, 0.3, 1.3}, {0.1, 0.4, 0.57}, {0.2, 0.45, 0.56}};
  CHECK_THAT(message_of([&] { fit_constant_friction(0.3, bad); }),
             Catch::Contains("phi (point 1 at mu_p = 0.3) = 1.3 is invalid: allowed in (0, 1)"));
  bad[0] = {-0.01, 0.3, 0.58};
  CHECK_THAT(message_of([&] { fit_constant_friction(0.3, bad); }), Catch::Contains("I (point 1"));
}
