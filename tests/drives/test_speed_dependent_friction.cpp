// Friction that strengthens with the sliding speed changes the flow the way the law says:
// rate strengthening (mu_p = 0.2 (1 + 0.5 ln(1 + v/v0)), v0 = 1 cm/s) raises mu above the
// constant mu_p = 0.2 at the same I, and (measured on the quick cell, docs/scene.md) more at
// high I, where contacts slide faster; this 6 d cell resolves the rise, not its growth.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo::rheometer;

namespace {

RunOutcome small_pressure_run(double inertial_number, const std::string& speed) {
  const std::string text = "preset = \"quick\"\n[friction]\nlaw = \"coulomb\"\nmu = 0.2\n" + speed +
                           "\n[cell]\nlx_d = 6\nly_d = 6\nheight_d = 7\n[drive]\nmode = \"pressure\"\n"
                           "pressure = 1000.0\ninertial_number = " + std::to_string(inertial_number) +
                           "\n[run]\nstrain = 10\ntransient_strain = 2\ncentral_exclusion_d = 2\nprogress_seconds = 0\n";
  return run_shear_cell(parse_scene(text, "speed-dependent friction scene"));
}

}  // namespace

TEST_CASE("rate-strengthening friction raises mu(I)", "[drives][speed][integration]") {
  const std::string strengthening = "speed_law = \"log\"\nspeed_a = 0.5\nspeed_v0 = 0.01\n";
  double gain_low = 0.0, error_low = 0.0;
  for (double i : {0.03, 0.2}) {
    const RunOutcome plain = small_pressure_run(i, ""), strong = small_pressure_run(i, strengthening);
    const SteadyValue &a = plain.result("mu"), &b = strong.result("mu");
    INFO("I = " << i << ": mu " << a.mean << " +- " << a.error << " -> " << b.mean << " +- " << b.error);
    CHECK(b.mean - a.mean > 3.0 * std::hypot(a.error, b.error));
    // Bounded by the law: below what mu_p = 0.2 x the factor at the plate speed V_top would give
    // at most (mu of a constant mu_p saturates near 0.4; the factor is < 3 here).
    CHECK(b.mean < 0.6);
    const double gain = b.mean - a.mean, error = std::sqrt(a.error * a.error + b.error * b.error);
    if (i == 0.03) gain_low = gain, error_low = error;
    else CHECK(gain > gain_low - 2.0 * std::hypot(error, error_low));  // not smaller beyond errors
  }
}
