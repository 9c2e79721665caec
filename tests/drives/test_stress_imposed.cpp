// Imposed shear stress (docs/rheometer.md): the top plate's speed follows
// M_w x'' = F_x + tau Lx Ly. In steady state the plate's mean shear stress is the imposed one
// (force balance), and the flow it reaches is the one a rate-imposed run at that stress has.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/errors.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"
#include "support/checkpoint_round_trip.hpp"

using namespace granrheo::rheometer;

namespace {

// A 6 d cell (about 300 free grains) of Coulomb grains, mu_p = 0.5.
Scene small_cell(const std::string& drive, const std::string& run) {
  const std::string text = "preset = \"quick\"\n[friction]\nlaw = \"coulomb\"\nmu = 0.5\n"
                           "[cell]\nlx_d = 6\nly_d = 6\nheight_d = 7\n[drive]\n" + drive +
                           "\n[run]\ncentral_exclusion_d = 2\nprogress_seconds = 0\n" + run;
  return parse_scene(text, "stress-imposed test scene");
}

double combined(const SteadyValue& a, const SteadyValue& b) { return std::hypot(a.error, b.error); }

}  // namespace

TEST_CASE("imposed volume: the imposed stress gives back the rate that made it", "[drives][integration]") {
  // Rate imposed at 20 1/s: tau and the bulk shear rate. Then tau imposed, starting from half
  // that rate: the plate's mean stress equals tau and the same flow comes back.
  const RunOutcome rate = run_shear_cell(
      small_cell("mode = \"volume\"\nvolume_fraction = 0.50\nshear_rate = 20.0", "strain = 12\ntransient_strain = 2\n"));
  const double tau = rate.result("shear_stress").mean;
  const RunOutcome stress = run_shear_cell(small_cell(
      "mode = \"volume\"\nvolume_fraction = 0.50\nshear_stress = " + std::to_string(tau) + "\ninitial_shear_rate = 10.0",
      "strain = 12\ntransient_strain = 3\n"));
  const SteadyValue& tau_top = stress.result("shear_stress");
  INFO("imposed tau = " << tau << " Pa, measured " << tau_top.mean << " +- " << tau_top.error);
  // Force balance on the plate: exact on average; 3 standard errors plus 2% for the plate's
  // remaining acceleration over a finite window.
  CHECK(std::abs(tau_top.mean - tau) <= 3.0 * tau_top.error + 0.02 * tau);
  const SteadyValue& g1 = rate.result("shear_rate");
  const SteadyValue& g2 = stress.result("shear_rate");
  INFO("shear rate: rate-imposed " << g1.mean << " +- " << g1.error << ", stress-imposed " << g2.mean << " +- " << g2.error);
  // Bagnold: gdot ~ sqrt(tau), so tau's own error (rate run) adds half its relative error.
  const double tau_rel = rate.result("shear_stress").error / tau;
  CHECK(std::abs(g2.mean - g1.mean) <= 3.0 * std::hypot(combined(g1, g2), 0.5 * tau_rel * g1.mean) + 0.05 * g1.mean);
  const SteadyValue& p1 = rate.result("pressure");
  const SteadyValue& p2 = stress.result("pressure");
  CHECK(std::abs(p2.mean - p1.mean) <= 3.0 * combined(p1, p2) + 0.05 * p1.mean);
  CHECK(stress.record.text_attributes.at("rate_control") == "shear_stress");
  CHECK(stress.record.numeric_attributes.at("imposed_shear_stress") == Approx(tau).epsilon(1e-6));
}

TEST_CASE("imposed pressure and shear stress: mu is imposed and I follows mu(I)", "[drives][integration]") {
  // tau/P = 0.45 lies on the mu(I) branch of mu_p = 0.5 grains (mu_c ~ 0.38): the layer flows at
  // the I a rate-imposed run with that mu has; mu itself is imposed.
  const RunOutcome r = run_shear_cell(small_cell("mode = \"pressure\"\npressure = 1000.0\nshear_stress = 450.0\n"
                                                 "initial_shear_rate = 60.0",
                                                 "strain = 12\ntransient_strain = 3\n"));
  const SteadyValue& mu = r.result("mu");
  INFO("mu = " << mu.mean << " +- " << mu.error << ", I = " << r.result("inertial_number").mean);
  CHECK(std::abs(mu.mean - 0.45) <= 3.0 * mu.error + 0.01);
  CHECK(r.result("pressure").mean == Approx(1000.0).epsilon(0.02));
  CHECK(r.result("inertial_number").mean > 0.02);
  CHECK(r.result("inertial_number").mean < 0.5);
}

TEST_CASE("a stress below the yield stress stops the run with a message", "[drives][integration]") {
  // tau/P = 0.15, well below mu_c: the layer stops flowing, and the run says so rather than
  // running forever.
  const Scene s = small_cell("mode = \"pressure\"\npressure = 1000.0\nshear_stress = 150.0\ninitial_shear_rate = 60.0",
                             "strain = 1\n");
  try {
    run_shear_cell(s);
    FAIL("the run should have stopped");
  } catch (const granrheo::SimulationError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("stopped flowing") != std::string::npos);
    CHECK(what.find("at or below the layer's yield stress") != std::string::npos);
    CHECK(what.find("drive.shear_stress = 150") != std::string::npos);
  }
}

TEST_CASE("a stress-imposed run resumes from its checkpoint bit for bit", "[drives][checkpoint]") {
  // The plate's horizontal ODE and the stall check are part of the saved state: a checkpoint
  // every 32 steps, then a resume from the last one ends exactly as the uninterrupted run. The
  // last checkpoint falls in the last sample window, after the strain passed run.strain: the
  // resume must still finish that window (it once stopped there, a sample short), which the
  // rate-imposed run checks too.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("granrheo_stress_ckpt_" + std::to_string(::getpid()) + ".h5")).string();
  for (const char* drive : {"shear_stress = 5.0\ninitial_shear_rate = 20.0", "shear_rate = 20.0"}) {
    const Scene scene = small_cell(std::string("mode = \"volume\"\nvolume_fraction = 0.50\n") + drive,
                                   "strain = 1.0\ntransient_strain = 0.3\nsample_strain = 0.02\n");
    const auto trip = granrheo::testing::checkpoint_round_trip(scene, path);
    INFO(drive);
    CHECK(trip.checkpoints() > 100);
    CHECK(trip.same_series());
    CHECK(trip.reference.result("shear_rate").mean == trip.resumed.result("shear_rate").mean);
  }
}
