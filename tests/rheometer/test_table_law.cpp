// friction.law = "table" in a run (SPEC §2): a table sampled from the tanh law of the quick
// tanh scene gives that run's mu and phi within their errors. 129 points uniform in Fn up to
// 20 F* hold the monotone cubic within 1e-3 of tanh (where its slope is largest, at F*), far
// below the runs' statistical errors (~0.005 in mu at strain 20); beyond the last point both
// laws are mu2. The two runs share the packing, so they part by chaos, not by law: the
// difference is bounded by 3 combined standard errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "contact/friction_laws.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;

TEST_CASE("The table law runs in the quick cell: a table of the tanh law gives the tanh run's mu and phi",
          "[rheometer][table_law]") {
  const double f_star = 5e-4, s_star = 5e-5;  // [N] F* = 0.5 P d^2, S* = 0.1 F*
  const contact::TanhFriction tanh(0.2, 0.7, f_star, s_star);
  std::ostringstream forces, mu;
  forces.precision(17), mu.precision(17);
  for (int k = 0; k <= 128; ++k) {
    const double fn = 20.0 * f_star * k / 128.0;
    forces << (k ? ", " : "") << fn;
    mu << (k ? ", " : "") << tanh.mu(fn);
  }
  const std::string common = "preset = \"quick\"\nseed = 2\n[drive]\npressure = 1000.0\ninertial_number = 0.1\n"
                             "[run]\nstrain = 20.0\ntransient_strain = 4.0\nprogress_seconds = 0.0\n";
  const RunOutcome with_tanh = run_shear_cell(parse_scene(
      common + "[friction]\nlaw = \"tanh\"\nmu1 = 0.2\nmu2 = 0.7\ncritical_force = 5e-4\ntransition_width_ratio = 0.1\n",
      "tanh"));
  const RunOutcome with_table = run_shear_cell(parse_scene(
      common + "[friction]\nlaw = \"table\"\ntable_forces = [" + forces.str() + "]\ntable_mu = [" + mu.str() + "]\n",
      "table"));
  CHECK(with_table.record.text_attributes.at("friction_law") == "table");
  for (const char* name : {"mu", "volume_fraction"}) {
    const SteadyValue &a = with_tanh.result(name), &b = with_table.result(name);
    const double sigma = std::hypot(a.error, b.error);
    INFO(name << ": tanh " << a.mean << " +- " << a.error << ", table " << b.mean << " +- " << b.error);
    CHECK(std::abs(a.mean - b.mean) <= 3.0 * sigma);
  }
}
