// SPEC §8, high shear rates in the elastic regime: at gdot d sqrt(rho_p/E) ~ 5e-3 soft grains
// deform (P/E ~ 1e-3) yet the flow stays bounded; three times faster the overlaps pass the
// engine's limit, and the run must stop saying so (which contact, what overlap, the rate in
// the paper's units, and that the grains are too soft for the drive, not that the cell jammed).
#include <catch2/catch.hpp>

#include "hard_cases/hard_case_support.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo;

namespace {

rheometer::Scene fast_scene(double rate, double strain) {
  return testing::quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.7\n[drive]\nmode = \"volume\"\n"
                              "volume_fraction = 0.55\nshear_rate = " + std::to_string(rate) + "\n"
                              "[run]\nsample_strain = 0.02\ntransient_strain = 1.0\nprogress_seconds = 0.0\n"
                              "strain = " + std::to_string(strain) + "\n");
}

}  // namespace

TEST_CASE("Elastic regime: gdot d sqrt(rho_p/E) = 5e-3 deforms the grains and stays bounded",
          "[hard_cases][elastic]") {
  const rheometer::RunOutcome r = rheometer::run_shear_cell(fast_scene(320.0, 3.0));
  const double p = r.result("pressure").mean, overlap = testing::largest_overlap(r);
  INFO("P/E = " << p / 1e7 << ", P/(rho d^2 gdot^2) = " << r.result("pressure_rescaled").mean << ", max overlap "
                << overlap);
  CHECK(std::isfinite(p));
  CHECK(p / 1e7 > 1e-4);  // well into the elastic regime
  CHECK(overlap > 0.01);
  CHECK(overlap < 0.1);
  CHECK(std::isfinite(r.result("mu").mean));
}

TEST_CASE("Elastic regime: a rate too high for the grains stops with a diagnostic, not garbage",
          "[hard_cases][elastic]") {
  // With the jamming estimate the apps pass in (the paper's phi_c), the cause is told apart.
  const rheometer::RunHooks hooks{.progress = {}, .jamming_fraction = meanfield::paper_jamming_fraction};
  const std::string what =
      testing::diagnostic_of([&] { rheometer::run_shear_cell(fast_scene(1000.0, 2.0), {}, false, hooks); });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("overlap limit exceeded") && Catch::Contains("contact between grains") &&
                       Catch::Contains("gdot d sqrt(rho_p/E) = 0.0158") && Catch::Contains("elastic regime") &&
                       Catch::Contains("lower the drive.shear_rate"));
  CHECK_THAT(what, !Catch::Contains("above jamming"));  // phi = 0.55 < phi_c: the cause is the rate
}
