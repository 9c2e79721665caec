// Rheology files (meanfield/rheology_set.hpp) and the onset's errors from the fits'
// covariance (meanfield/fit_uncertainty.hpp): the round trip is exact, the paper's set keeps
// phi_DST = 0.5827, and a synthetic rheology with a known onset is recovered with an error bar
// that matches the scatter over independent campaigns.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

#include "contact/friction_laws.hpp"
#include "core/errors.hpp"
#include "meanfield/dst_onset.hpp"
#include "meanfield/fit_uncertainty.hpp"
#include "meanfield/rheology_set.hpp"
#include "meanfield/synthetic_runs.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::meanfield;
using granrheo::testing::message_of;

namespace {

/// The quick cell's fig4 design (7 mu_p, 5 I) with errors of the size its runs have.
SyntheticCampaign quick_design(std::uint64_t seed) {
  SyntheticCampaign c;
  c.mu_p = {0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9};
  c.points_per_run = 5;
  c.inertial_number_min = 0.02;
  c.inertial_number_max = 0.4;
  c.friction_noise = 5e-3;
  c.volume_fraction_noise = 5e-4;
  c.seed = seed;
  return c;
}

RheologySet fitted_set(const CoulombianRheology& truth, const SyntheticCampaign& c) {
  const auto fits = fit_runs(synthetic_campaign(truth, c));
  return {.name = "synthetic", .origin = "test", .laws = fit_coulombian_rheology_relaxed(fits), .fits = fits};
}

/// phi_DST and Gamma_c of the step law mu1 0.2, mu2 0.7 (F* = 1 N) with Eq. (8).
std::vector<double> step_onset(const CoulombianRheology& c) {
  const MeanFieldModel model(c, EffectiveFriction(contact::StepFriction(0.2, 0.7, 1.0)));
  const DstOnset o = dst_onset(model);
  return {o.volume_fraction, o.state.shear_rate};
}

void require_same_law(const ParameterLawFit& a, const ParameterLawFit& b) {
  CHECK(a.form == b.form);
  CHECK(a.asymptote.value == b.asymptote.value);
  CHECK(a.asymptote.standard_error == b.asymptote.standard_error);
  if (a.form == LawForm::exponential) {
    CHECK(a.amplitude.value == b.amplitude.value);
    CHECK(a.rate.value == b.rate.value);
    CHECK(a.rate.standard_error == b.rate.standard_error);
  }
  REQUIRE(a.covariance.rows() == b.covariance.rows());
  CHECK(a.covariance == b.covariance);
  CHECK(a.chi_square == b.chi_square);
  CHECK(a.degrees_of_freedom == b.degrees_of_freedom);
}

}  // namespace

TEST_CASE("A rheology file reads back exactly what was written", "[meanfield][rheology_file]") {
  const RheologySet set = fitted_set(CoulombianRheology::paper(), quick_design(3));
  REQUIRE(set.has_covariance());
  const auto path = (std::filesystem::temp_directory_path() / "granrheo_test_rheology.toml").string();
  write_rheology_file(path, set);
  const RheologySet back = read_rheology_file(path);
  std::filesystem::remove(path);
  CHECK(back.name == set.name);
  CHECK(back.origin == set.origin);
  require_same_law(back.laws.mu_c, set.laws.mu_c);
  require_same_law(back.laws.mu_inf, set.laws.mu_inf);
  require_same_law(back.laws.phi_c, set.laws.phi_c);
  require_same_law(back.laws.phi_m, set.laws.phi_m);
  CHECK(back.laws.inertial_scale.value == set.laws.inertial_scale.value);
  REQUIRE(back.fits.size() == set.fits.size());
  for (std::size_t k = 0; k < set.fits.size(); ++k) {
    CHECK(back.fits[k].mu_p == set.fits[k].mu_p);
    CHECK(back.fits[k].phi_c.value == set.fits[k].phi_c.value);
    CHECK(back.fits[k].phi_c.standard_error == set.fits[k].phi_c.standard_error);
    CHECK(back.fits[k].friction_covariance == set.fits[k].friction_covariance);
    CHECK(back.fits[k].volume_fraction_covariance == set.fits[k].volume_fraction_covariance);
  }
  // Same laws, so the same onset, bit for bit.
  CHECK(step_onset(back.rheology()) == step_onset(set.rheology()));
}

TEST_CASE("The paper's set has a name and keeps phi_DST = 0.5827", "[meanfield][rheology_file]") {
  const RheologySet paper = rheology_set("paper");
  CHECK(paper.name == "paper");
  CHECK_FALSE(paper.has_covariance());
  const CoulombianRheology a = paper.rheology(), b = CoulombianRheology::paper();
  for (double mu_p : {0.0, 0.2, 0.7})
    for (double i : {0.0, 0.1, 0.4}) {
      CHECK(a.friction(i, mu_p) == b.friction(i, mu_p));
      CHECK(a.volume_fraction(i, mu_p) == b.volume_fraction(i, mu_p));
    }
  const PropagatedValues v = propagate_rheology_errors(paper, step_onset);
  CHECK(v.values[0] == Approx(0.5827).margin(5e-5));
  CHECK(v.errors[0] == 0.0);
  CHECK(v.evaluations == 1);
  // Through the file too.
  const RheologySet back = parse_rheology(rheology_toml(paper), "paper.toml");
  CHECK(step_onset(back.rheology()) == step_onset(b));
}

TEST_CASE("A synthetic rheology's onset is recovered within its propagated error", "[meanfield][rheology_file]") {
  // A rheology unlike the paper's: phi_c lower by 0.01 at every mu_p, mu_c higher by 0.02.
  CoulombianRheology truth = CoulombianRheology::paper();
  truth.phi_c.asymptote -= 0.01;
  truth.mu_c.asymptote += 0.02;
  const std::vector<double> exact = step_onset(truth);
  REQUIRE(exact[0] < 0.5827 - 0.008);  // the onset moved with phi_c
  // Independent campaigns: each estimate within 4 sigma, and the propagated error the size of
  // the scatter (the sample deviation of 16 values is known to ~18%: bounds at 3 of those).
  const int campaigns = 16;
  double sum = 0.0, sum2 = 0.0, error_sum = 0.0;
  for (int seed = 1; seed <= campaigns; ++seed) {
    const RheologySet set = fitted_set(truth, quick_design(static_cast<std::uint64_t>(seed)));
    const PropagatedValues v = propagate_rheology_errors(set, step_onset);
    REQUIRE(v.errors[0] > 0.0);
    CHECK(std::abs(v.values[0] - exact[0]) < 4.0 * v.errors[0]);
    CHECK(std::abs(v.values[1] - exact[1]) < 4.0 * v.errors[1]);
    sum += v.values[0];
    sum2 += v.values[0] * v.values[0];
    error_sum += v.errors[0];
  }
  const double mean = sum / campaigns;
  const double scatter = std::sqrt((sum2 - campaigns * mean * mean) / (campaigns - 1));
  const double mean_error = error_sum / campaigns;
  INFO("phi_DST exact " << exact[0] << ", mean " << mean << ", scatter " << scatter << ", mean propagated error "
                        << mean_error);
  CHECK(std::abs(mean - exact[0]) < 4.0 * scatter / std::sqrt(campaigns));
  CHECK(mean_error > 0.45 * scatter);
  CHECK(mean_error < 1.55 * scatter);
}

TEST_CASE("A malformed rheology file is refused naming the key", "[meanfield][rheology_file]") {
  const std::string good = rheology_toml(paper_rheology_set());
  auto refuse = [](const std::string& text, const std::string& expected) {
    const std::string m = message_of<InputError>([&] { (void)parse_rheology(text, "bad.toml"); });
    INFO(m);
    CHECK(m.find("bad.toml") != std::string::npos);
    CHECK(m.find(expected) != std::string::npos);
  };
  refuse("format = \"x\"\n", "format");
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    return t.replace(at, from.size(), to);
  };
  refuse(replace("version = 1", "version = 7"), "version");
  refuse(replace("[laws.phi_m]", "[laws.phi_q]"), "laws.phi_q");
  refuse(replace("covariance = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
                 "covariance = [[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"),
         "not symmetric");
  refuse(replace("covariance = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
                 "covariance = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"),
         "negative eigenvalue");
  refuse(replace("inertial_scale = 0.5", "inertial_scale = -1.0"), "inertial_scale");
  const std::string missing = message_of<InputError>([] { (void)rheology_set("/nonexistent/rheology.toml"); });
  CHECK(missing.find("/nonexistent/rheology.toml") != std::string::npos);
}
