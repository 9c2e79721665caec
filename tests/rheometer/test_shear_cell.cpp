// Integration tests of the plane-shear rheometer on the quick preset (10 d cube, ~1000 free
// grains, E = 1e7 Pa, e = 0.2): the paper's Coulombian rheology, the friction effect, stress
// and momentum balances, Bagnold scaling under imposed volume (hard cases of SPEC §8:
// tests/hard_cases/).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo::rheometer;

namespace {

Scene quick_scene(const std::string& body) {
  return parse_scene("preset = \"quick\"\n" + body, "test scene");
}

// One pressure-imposed run per friction setting, shared between test cases.
const RunOutcome& pressure_run(const std::string& friction) {
  static std::map<std::string, RunOutcome> cache;
  auto it = cache.find(friction);
  if (it == cache.end()) {
    Scene s = quick_scene("[friction]\n" + friction + "\n[drive]\nmode = \"pressure\"\n"
                          "pressure = 1000.0\ninertial_number = 0.1\n"
                          "[run]\nstrain = 30.0\nprogress_seconds = 0.0\n");
    it = cache.emplace(friction, run_shear_cell(s)).first;
  }
  return it->second;
}

const RunOutcome& coulomb_run(double mu) {
  return pressure_run("law = \"coulomb\"\nmu = " + std::to_string(mu));
}

}  // namespace

TEST_CASE("quick preset reproduces the paper's Coulombian rheology", "[rheometer][integration]") {
  const auto paper = granrheo::meanfield::CoulombianRheology::paper();
  for (double mu_p : {0.2, 0.7}) {
    const RunOutcome& r = coulomb_run(mu_p);
    const SteadyValue& mu = r.result("mu");
    const SteadyValue& phi = r.result("volume_fraction");
    const SteadyValue& inertial = r.result("inertial_number");
    INFO("mu_p = " << mu_p << ": mu = " << mu.mean << " +- " << mu.error << ", phi = " << phi.mean
                   << " +- " << phi.error << ", I = " << inertial.mean << " +- " << inertial.error);
    CHECK(inertial.mean == Approx(0.1).epsilon(0.25));
    // Paper fits (SPEC §6) at the measured I, widened by twice the statistical error; 6% on
    // mu and 0.012 on phi cover the scatter of the paper's own data about its fits and the
    // small-cell bias of a 10 d layer.
    const double mu_fit = paper.friction(inertial.mean, mu_p);
    const double phi_fit = paper.volume_fraction(inertial.mean, mu_p);
    CHECK(std::abs(mu.mean - mu_fit) <= 0.06 * mu_fit + 2.0 * mu.error);
    CHECK(std::abs(phi.mean - phi_fit) <= 0.012 + 2.0 * phi.error);
  }
}

TEST_CASE("friction raises mu and lowers phi", "[rheometer][integration]") {
  const RunOutcome& low = coulomb_run(0.2);
  const RunOutcome& high = coulomb_run(0.7);
  // The fits give 0.06 and 0.02: the DST of the paper lives in these gaps.
  CHECK(high.result("mu").mean - low.result("mu").mean >= 0.03);
  CHECK(low.result("volume_fraction").mean - high.result("volume_fraction").mean >= 0.01);
}

TEST_CASE("a tanh friction law lands between its two limits", "[rheometer][integration]") {
  const RunOutcome& r = pressure_run("law = \"tanh\"\nmu1 = 0.2\nmu2 = 0.7\ncritical_force_pd2 = 1.0");
  const double mu = r.result("mu").mean, phi = r.result("volume_fraction").mean;
  CHECK(mu > coulomb_run(0.2).result("mu").mean);
  CHECK(mu < coulomb_run(0.7).result("mu").mean);
  CHECK(phi < coulomb_run(0.2).result("volume_fraction").mean);
  CHECK(phi > coulomb_run(0.7).result("volume_fraction").mean);
}

TEST_CASE("stresses balance and the profile is linear", "[rheometer][integration]") {
  for (double mu_p : {0.2, 0.7}) {
    const RunOutcome& r = coulomb_run(mu_p);
    const double p = r.result("pressure").mean, tau = r.result("shear_stress").mean;
    INFO("mu_p = " << mu_p << ": P = " << p << ", P_bulk = " << r.result("pressure_bulk").mean
                   << ", tau = " << tau << ", tau_bulk = " << r.result("shear_stress_bulk").mean
                   << ", tau_bottom = " << r.result("shear_stress_bottom").mean
                   << ", R2 = " << r.result("profile_r2").mean);
    // The servo holds the imposed load: the time average of the plate force is P.
    CHECK(p == Approx(1000.0).epsilon(0.01));
    // Momentum balance (SPEC §4): plate and bulk stresses agree; tau on both plates agree.
    CHECK(r.result("pressure_bulk").mean == Approx(p).epsilon(0.03));
    CHECK(r.result("shear_stress_bulk").mean == Approx(tau).epsilon(0.03));
    CHECK(r.result("shear_stress_bottom").mean == Approx(tau).epsilon(0.03));
    CHECK(r.result("profile_r2").mean > 0.98);
    CHECK(r.warnings.empty());
  }
}

namespace {

// Imposed volume: global phi = 0.55 (central phi ~ 0.566), mu_p = 0.5, at imposed shear rate
// [1/s] for `strain` units after a fixed transient of 2.
RunOutcome volume_run(double rate, double strain) {
  Scene s = quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\nmode = \"volume\"\n"
                        "volume_fraction = 0.55\nshear_rate = " + std::to_string(rate) +
                        "\n[run]\nstrain = " + std::to_string(strain) +
                        "\ntransient_strain = 2.0\nprogress_seconds = 0.0\n");
  return run_shear_cell(s);
}

struct BagnoldRatio {
  double ratio, error;        // P(2 gdot) / P(gdot) and its standard error
  double rescaled_pressure;   // P/(rho d^2 gdot^2) at 20 1/s
};
// Runs 10 and 20 1/s for `strain` units each; checks P/E <= 2e-5 on the way.
BagnoldRatio bagnold_ratio(double strain) {
  const RunOutcome low = volume_run(10.0, strain), high = volume_run(20.0, strain);
  const SteadyValue& p1 = low.result("pressure");
  const SteadyValue& p2 = high.result("pressure");
  const double r = p2.mean / p1.mean;
  const BagnoldRatio b{r, r * std::hypot(p1.error / p1.mean, p2.error / p2.mean),
                       high.result("pressure_rescaled").mean};
  INFO("P = " << p1.mean << ", " << p2.mean << " Pa, ratio " << b.ratio << " +- " << b.error);
  CHECK(p2.mean / 1e7 <= 2e-5);
  return b;
}

}  // namespace

// P/(rho d^2 gamma-dot^2) ~ 80 here, so P ~ 25 and 100 Pa at 10 and 20 1/s (P/E <= 1e-5).
// Eq. (9) puts the elastic correction to P ~ gamma-dot^2 at 2% and 5% there; at 45 and 88 1/s
// (P/E ~ 4e-5, 1e-4) the ratio falls to 2.9 (docs/rheometer.md). Volume-imposed pressure
// fluctuates by ~25% from one strain unit to the next in this cell, so 4 within 10% needs
// ~100 strain units per rate: that is the slow test; the default run checks the same ratio
// within its measured error.
TEST_CASE("volume-imposed pressure grows as the shear rate squared", "[rheometer][integration]") {
  const BagnoldRatio b = bagnold_ratio(15.0);
  INFO("P(20/s) / P(10/s) = " << b.ratio << " +- " << b.error);
  CHECK(std::abs(b.ratio - 4.0) <= 3.0 * b.error + 0.05 * 4.0);  // 5%: the elastic correction
}

TEST_CASE("Bagnold scaling within 10%, bent by softness at high rates", "[rheometer][slow]") {
  const BagnoldRatio b = bagnold_ratio(100.0);
  INFO("P(20/s) / P(10/s) = " << b.ratio << " +- " << b.error);
  CHECK(b.ratio == Approx(4.0).epsilon(0.10));
  // Elastic regime (seed paper Fig. 3a): at 320 1/s (P/E ~ 5e-4) the rescaled pressure has
  // fallen well below its rigid plateau.
  const RunOutcome fast = volume_run(320.0, 10.0);
  CHECK(fast.result("pressure_rescaled").mean < 0.5 * b.rescaled_pressure);
}

namespace {

// A quick-cell run of at most 40 strain units with a target error: it stops early, with every
// named steady value at the target.
void check_target_stop(const std::string& drive, double target, const std::vector<std::string>& values) {
  std::ostringstream run;
  run << "[run]\nstrain = 40.0\ntarget_relative_error = " << target << "\nprogress_seconds = 0.0\n";
  const RunOutcome r = run_shear_cell(quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n" + drive + run.str()));
  CHECK(r.stop_reason == "target error reached");
  CHECK(r.result("steady_strain").mean + r.result("transient_strain").mean < 40.0);
  for (const auto& v : values) {
    INFO(v << " = " << r.result(v).mean << " +- " << r.result(v).error);
    CHECK(r.result(v).error <= target * r.result(v).mean);
  }
}

}  // namespace

TEST_CASE("a run stops at the target relative error", "[rheometer][integration]") {
  check_target_stop("[drive]\nmode = \"pressure\"\npressure = 1000.0\ninertial_number = 0.1\n", 0.02,
                    {"mu", "volume_fraction"});
}

TEST_CASE("under imposed volume the target error also waits for P/(rho d^2 gdot^2)", "[rheometer][integration]") {
  // P*'s relative error is 3-5 times mu's here: a stop on mu and phi alone would leave it above.
  check_target_stop("[drive]\nmode = \"volume\"\nvolume_fraction = 0.55\nshear_rate = 30.0\n", 0.05,
                    {"pressure_rescaled", "mu", "volume_fraction"});
}

TEST_CASE("the Adams servo holds the pressure of a default plate", "[rheometer][integration]") {
  // Default plate mass: the servo is not stiff, and CVODE's non-stiff method suffices.
  const Scene s = quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\nmode = \"pressure\"\n"
                              "pressure = 1000.0\ninertial_number = 0.1\n[drive.servo]\nintegrator = \"adams\"\n"
                              "[run]\nstrain = 3.0\ntransient_strain = 1.0\nprogress_seconds = 0.0\n");
  const RunOutcome r = run_shear_cell(s);
  CHECK(r.result("pressure").mean == Approx(1000.0).epsilon(0.02));
  CHECK(r.cost.servo_evaluations > 0);
}

TEST_CASE("a run started from another's final state continues its flow", "[rheometer][restart]") {
  // Volume-imposed 6 d cell at gdot = 20 1/s. Reference: one run of 3 strain units averaged
  // over its second half. Restart: 1.5 strain units from rest, then 1.5 from its final state,
  // averaged from its start. Both average the same stretch of the flow.
  const std::string tmp = std::filesystem::temp_directory_path() / ("granrheo_restart_" + std::to_string(::getpid()) + ".h5");
  const std::string base =
      "[cell]\nlx_d = 6\nly_d = 6\nheight_d = 7\n[drive]\nmode = \"volume\"\nvolume_fraction = 0.55\nshear_rate = 20.0\n"
      "[run]\nstrain = 1.5\ntransient_strain = 0.5\ncentral_exclusion_d = 2\nprogress_seconds = 0\n";
  const auto scene = [&](std::vector<std::string> overrides) {
    return parse_scene("preset = \"quick\"\n" + base, "restart scene", overrides);
  };
  const RunOutcome reference = run_shear_cell(scene({"run.strain=3.0", "run.transient_strain=1.5"}));
  const RunOutcome first = run_shear_cell(scene({}));
  REQUIRE(first.record.has_final_state);
  write_run_file(tmp, first.record);
  const auto restarted = [&](double rate, std::vector<std::string> extra = {}) {
    std::vector<std::string> o = {"run.start_from=\"" + tmp + "\"", "run.transient_strain=0",
                                  "drive.shear_rate=" + std::to_string(rate)};
    o.insert(o.end(), extra.begin(), extra.end());
    return run_shear_cell(scene(o));
  };
  const RunOutcome same = restarted(20.0);
  // Steady from its first step: the same averages as the uninterrupted run, within 3 combined
  // standard errors plus 5% (the tangential springs restart from zero; a 6 d cell's short
  // averages stay correlated).
  for (const char* name : {"pressure", "mu", "volume_fraction"}) {
    const SteadyValue& a = reference.result(name);
    const SteadyValue& b = same.result(name);
    INFO(name << ": uninterrupted " << a.mean << " +- " << a.error << ", restarted " << b.mean << " +- " << b.error);
    CHECK(std::abs(a.mean - b.mean) <= 3.0 * std::hypot(a.error, b.error) + 0.05 * std::abs(a.mean));
  }
  CHECK(same.record.numeric_attributes.at("compression_steps") == 0.0);
  // Twice the rate from the same state: the plate moves twice as fast, and the pressure rises
  // towards gdot^2 (Bagnold, 4) as the fluctuations, kept from the slower flow, heat up, on
  // top of a rate-independent elastic part of this dense soft cell. In a 6 d cell averaged
  // over 0.9 strain the rise is only ~2 standard errors (realizations gave ratios 1.24 to
  // above 1.5), so it is held to (1, 8); tests/rheometer's Bagnold tests measure the exponent.
  const RunOutcome fast = restarted(40.0, {"run.transient_strain=0.6"});
  CHECK(fast.record.numeric_attributes.at("top_velocity") ==
        Approx(2.0 * same.record.numeric_attributes.at("top_velocity")).epsilon(1e-12));
  const SteadyValue &p_fast = fast.result("pressure"), &p_same = same.result("pressure");
  const double ratio = p_fast.mean / p_same.mean;
  INFO("P(40/s) / P(20/s) = " << ratio << " (" << p_fast.mean << " +- " << p_fast.error << " Pa, "
                              << p_same.mean << " +- " << p_same.error << " Pa)");
  CHECK(ratio > 1.0);
  CHECK(ratio < 8.0);
  // Another cell (another seed) is refused, naming the file.
  CHECK_THROWS_WITH(restarted(20.0, {"seed=7"}), Catch::Contains("run.start_from = \"" + tmp) &&
                                                     Catch::Contains("allowed a run of the same cell"));
  std::filesystem::remove(tmp);
}
