// Integration tests of the plane-shear rheometer on the quick preset (10 d cube, ~1000 free
// grains, E = 1e7 Pa, e = 0.2): the paper's Coulombian rheology, the friction effect, stress
// and momentum balances, Bagnold scaling under imposed volume, and the hard cases of SPEC §8.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>

#include "core/errors.hpp"
#include "meanfield/coulombian_rheology.hpp"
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

TEST_CASE("volume-imposed flow follows Bagnold scaling in the rigid limit", "[rheometer][integration]") {
  // Global phi = 0.55 (central phi ~ 0.575), mu_p = 0.5: P/(rho d^2 gamma-dot^2) ~ 70, so
  // P ~ 20 and 70 Pa at 10 and 20 1/s. Eq. (9) puts the elastic correction to the rigid
  // P ~ gamma-dot^2 at 3% and 10% there (gamma-hat = 0.01, 0.02): the ratio stays within
  // 10% of 4. At 45 and 88 1/s (P/E ~ 4e-5, 1e-4) it falls to 2.9 (docs/rheometer.md).
  std::map<double, RunOutcome> runs;
  for (double rate : {10.0, 20.0}) {
    Scene s = quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\nmode = \"volume\"\n"
                          "volume_fraction = 0.55\nshear_rate = " + std::to_string(rate) +
                          "\n[run]\nstrain = 15.0\nprogress_seconds = 0.0\n");
    runs.emplace(rate, run_shear_cell(s));
  }
  const double p1 = runs.at(10.0).result("pressure").mean, p2 = runs.at(20.0).result("pressure").mean;
  const double g1 = runs.at(10.0).result("shear_rate").mean, g2 = runs.at(20.0).result("shear_rate").mean;
  INFO("P = " << p1 << ", " << p2 << " Pa at shear rates " << g1 << ", " << g2 << " 1/s");
  CHECK(p2 / 1e7 <= 2e-5);
  // Doubling the imposed rate multiplies P by 4 (10%); with the measured rates, the rescaled
  // pressure P/(rho d^2 gamma-dot^2) is the same.
  CHECK(p2 / p1 == Approx(4.0).epsilon(0.10));
  CHECK(runs.at(20.0).result("pressure_rescaled").mean ==
        Approx(runs.at(10.0).result("pressure_rescaled").mean).epsilon(0.10));
}

TEST_CASE("volume-imposed above jamming stays bounded", "[rheometer][integration][hard]") {
  // phi = 0.60 > phi_c(0.7) = 0.588: the pressure is elastic (set by E), never NaN.
  Scene s = quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.7\n[drive]\nmode = \"volume\"\n"
                        "volume_fraction = 0.60\nshear_rate = 20.0\n"
                        "[run]\nstrain = 2.0\nsample_strain = 0.01\nprogress_seconds = 0.0\n");
  try {
    const RunOutcome r = run_shear_cell(s);
    const double p = r.result("pressure").mean;
    INFO("P = " << p << " Pa, max overlap " << r.result("pressure").error);
    CHECK(std::isfinite(p));
    CHECK(p > 0.0);
    CHECK(p < 1e7 * 0.05);  // overlaps stay below the engine's limit of 0.1 d: P << E
  } catch (const granrheo::SimulationError& e) {
    // Allowed outcome: a clear stop naming the contact.
    CHECK(std::string(e.what()).find("grains") != std::string::npos);
  }
}

TEST_CASE("a light plate: explicit servo blows up, BDF stays stable", "[rheometer][integration][hard]") {
  // Plate mass 1e-4 of its grains' mass: omega dt ~ 6 for the plate on the layer.
  auto scene = [](const char* integrator) {
    return quick_scene(std::string("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\nmode = \"pressure\"\n"
                                   "pressure = 1000.0\ninertial_number = 0.1\n[drive.servo]\nmass_ratio = 1e-4\n"
                                   "integrator = \"") + integrator + "\"\n[run]\nstrain = 3.0\ntransient_strain = 1.0\n"
                                   "progress_seconds = 0.0\n");
  };
  CHECK_THROWS_AS(run_shear_cell(scene("explicit")), granrheo::SimulationError);
  const RunOutcome r = run_shear_cell(scene("bdf"));
  CHECK(r.result("pressure").mean == Approx(1000.0).epsilon(0.02));
  CHECK(std::isfinite(r.result("mu").mean));
}

TEST_CASE("a run stops at the target relative error", "[rheometer][integration]") {
  Scene s = quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\nmode = \"pressure\"\n"
                        "pressure = 1000.0\ninertial_number = 0.1\n"
                        "[run]\nstrain = 40.0\ntarget_relative_error = 0.02\nprogress_seconds = 0.0\n");
  const RunOutcome r = run_shear_cell(s);
  CHECK(r.stop_reason == "target error reached");
  CHECK(r.result("steady_strain").mean + r.result("transient_strain").mean < 40.0);
  CHECK(r.result("mu").error <= 0.02 * r.result("mu").mean);
  CHECK(r.result("volume_fraction").error <= 0.02 * r.result("volume_fraction").mean);
}
