// The cost model (rheometer/run_cost.hpp): the work a scene asks for, the calibration file, and
// the estimate of a small run against what it measures (a loose sanity check within a factor
// of 2, not a timing test: the machine may be shared).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/errors.hpp"
#include "rheometer/run_cost.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"
#include "rheometer/target_error.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;

namespace {
Scene scene(const std::vector<std::string>& o = {}) { return parse_scene("preset = \"quick\"\n", "test", o); }
}  // namespace

TEST_CASE("The work of a scene follows from its cell, rate, time step and strain", "[accuracy][cost]") {
  const Scene s = scene({"run.strain=10", "run.transient_strain=2"});
  const RunWork w = run_work(s);
  // 10 x 10 x 10 d at the packing's phi 0.56, two 1.5 d plates and their lattices: 1,590 grains.
  CHECK(w.grains == Approx(1590).epsilon(0.01));
  // gamma_dot = I sqrt(P/rho)/d = 0.1 * sqrt(1000/2500) / 1e-3 = 63.2 1/s.
  CHECK(w.shear_rate == Approx(63.246).epsilon(1e-4));
  CHECK(w.transient_steps + w.averaging_steps == Approx(10.0 / (w.shear_rate * w.time_step)).epsilon(1e-12));
  CHECK(w.transient_steps / w.averaging_steps == Approx(2.0 / 8.0));
  CHECK(w.compression_steps > 0.0);
  CHECK(run_work(s, true).compression_steps == 0.0);  // chained: no compression
  // Halving dt doubles the shear steps; the rigid engine counts no steps.
  const RunWork half = run_work(scene({"run.strain=10", "time.dt_fraction=0.05"}));
  CHECK(half.averaging_steps + half.transient_steps == Approx(2.0 * (w.averaging_steps + w.transient_steps)).epsilon(1e-9));
  const RunWork rigid = run_work(scene({"engine.kind=\"rigid\"", "drive={mode=\"volume\", volume_fraction=0.55, shear_rate=10.0}"}));
  CHECK(rigid.rigid);
  CHECK(rigid.steps() == 0.0);
}

TEST_CASE("A target error is priced to where the run is expected to stop", "[accuracy][cost]") {
  // Paper cell (20 d): mu's law 1.72% / sqrt(strain) binds; 0.5% needs (1.72 / 0.5)^2 = 11.8
  // strain units after the transient of 1 (auto), checked each unit: the stop at strain 13.
  const Scene paper = parse_scene("preset = \"paper\"\n", "test", {"run.strain=45", "run.target_relative_error=0.005"});
  CHECK(error_prefactor("mu", paper) == Approx(0.0172));
  CHECK(expected_stop_strain(paper, 1.0) == 13.0);
  const RunWork w = run_work(paper);
  CHECK(w.strain == 13.0);
  CHECK(w.transient_steps + w.averaging_steps == Approx(13.0 / (w.shear_rate * w.time_step)).epsilon(1e-12));
  // Never beyond run.strain; at least the smallest steady part the stop trusts (2.56 strain
  // units of 256 samples at 0.01); off without a target.
  CHECK(expected_stop_strain(parse_scene("preset = \"paper\"\n", "test", {"run.strain=10", "run.target_relative_error=0.001"}), 1.0) == 10.0);
  CHECK(expected_stop_strain(parse_scene("preset = \"paper\"\n", "test", {"run.strain=45", "run.target_relative_error=0.5"}), 1.0) == 4.0);
  CHECK(expected_stop_strain(parse_scene("preset = \"paper\"\n", "test", {"run.strain=45"}), 1.0) == 45.0);
  // run.target_min_steady_strain raises the smallest steady part: 10 units, the stop at 11.
  CHECK(expected_stop_strain(parse_scene("preset = \"paper\"\n", "test",
                                         {"run.strain=45", "run.target_relative_error=0.5", "run.target_min_steady_strain=10"}),
                             1.0) == 11.0);
  // The quick cell (10 d) has the prefactors the strain knob measured there: mu 3.2%, phi 0.48%.
  const Scene quick = scene({"run.target_relative_error=0.01"});
  CHECK(error_prefactor("mu", quick) == Approx(0.0316).epsilon(0.02));
  CHECK(error_prefactor("volume_fraction", quick) == Approx(0.0048).epsilon(0.07));
  // Under imposed volume the stop also waits for P/(rho d^2 gdot^2), whose law (4.3% in the
  // paper cell) binds: 2% needs 4.6 strain units.
  const Scene volume = parse_scene("preset = \"paper\"\n", "test",
                                   {"drive={mode=\"volume\", volume_fraction=0.56, shear_rate=10.0}", "~cell.packing_fraction",
                                    "run.strain=20", "run.target_relative_error=0.02"});
  CHECK(target_error_observables(volume).size() == 3);
  CHECK(target_error_observables(paper).size() == 2);
  CHECK(expected_stop_strain(volume, 1.0) == 6.0);
  REQUIRE_THROWS_AS(error_prefactor("gap", paper), InputError);
}

TEST_CASE("A calibration file round-trips, and a damaged one is refused naming the key", "[accuracy][cost]") {
  ThroughputCalibration c = default_calibration();
  c.measured = true;
  c.machine = "test machine";
  const ThroughputCalibration back = parse_calibration(calibration_to_toml(c), "cal.toml");
  CHECK(back.measured);
  CHECK(back.machine == "test machine");
  REQUIRE(back.soft.size() == c.soft.size());
  CHECK(back.soft[1].ns_large == Approx(c.soft[1].ns_large));
  CHECK(back.law_factor.at("tanh") == Approx(c.law_factor.at("tanh")));
  std::string text = calibration_to_toml(c);
  const auto at = text.find("\nns_small = ") + 1;
  text.replace(at, text.find('\n', at) - at, "ns_small = -3");
  const std::string m = testing::message_of<InputError>([&] { parse_calibration(text, "cal.toml"); });
  CHECK_THAT(m, Catch::Contains("cal.toml: soft[0].ns_small = -3 is out of range: allowed > 0"));
  CHECK_THAT(testing::message_of<InputError>([&] { parse_calibration("soft = 3", "cal.toml"); }),
             Catch::Contains("cal.toml: soft is missing"));
  CHECK_THAT(testing::message_of<InputError>([&] { parse_calibration("[[soft", "cal.toml"); }),
             Catch::Contains("not a calibration file"));
  // A missing file means the built-in figures, said as such.
  CHECK_FALSE(load_calibration("/nonexistent/granrheo-calibration.toml").measured);
}

TEST_CASE("The cost per particle-step follows the two calibrated cells and the thread count", "[accuracy][cost]") {
  ThroughputCalibration c;
  c.soft = {{.threads = 1, .grains_small = 1000, .ns_small = 100, .grains_large = 10000, .ns_large = 60, .cpu_per_wall = 1},
            {.threads = 2, .grains_small = 1000, .ns_small = 60, .grains_large = 10000, .ns_large = 32, .cpu_per_wall = 2}};
  CHECK(soft_ns_per_particle_step(c, 1000, 1) == Approx(100));
  CHECK(soft_ns_per_particle_step(c, 10000, 1) == Approx(60));
  // Linear in 1/N between: a + b/N with b = 40 / (1/1000 - 1/10000) = 44444, a = 55.56.
  CHECK(soft_ns_per_particle_step(c, 2000, 1) == Approx(55.556 + 44444.4 / 2000).epsilon(1e-4));
  CHECK(soft_ns_per_particle_step(c, 1e6, 2) == Approx(32));  // flat beyond the large cell
  CHECK(soft_ns_per_particle_step(c, 10000, 4) == Approx(16));  // 4 threads: 2 calibrated x 2
}

TEST_CASE("The estimate of a small run is within a factor 2 of what it costs", "[accuracy][cost]") {
  // Calibrate on the quick cell as `granrheo bench --calibrate` does (its shear stage), then
  // estimate another scene: an 8 d cell at imposed volume and another rate.
  const Scene quick = scene({"run.strain=1.5", "run.sample_strain=0.03", "run.progress_seconds=0", "threads=2"});
  const RunOutcome q = run_shear_cell(quick);
  const double ns = 1e9 * q.cost.shear_wall_seconds / (double(q.cost.shear_steps) * double(q.cost.grains));
  ThroughputCalibration c;
  c.measured = true;
  c.soft = {{.threads = 2, .grains_small = double(q.cost.grains), .ns_small = ns, .grains_large = 10.0 * q.cost.grains,
             .ns_large = ns, .cpu_per_wall = q.cost.cpu_seconds / q.cost.wall_seconds}};
  c.law_factor = {{"coulomb", 1.0}};
  c.setup_ns_per_grain = 1.0;
  const Scene other = parse_scene("preset = \"quick\"\n", "test",
                                  {"cell={lx_d=8, ly_d=8, height_d=8}", "drive={mode=\"volume\", volume_fraction=0.57, shear_rate=30.0}",
                                   "run.strain=3", "run.sample_strain=0.05", "run.progress_seconds=0", "threads=2"});
  const CostEstimate e = estimate_cost(other, c);
  const RunOutcome r = run_shear_cell(other);
  INFO("estimated wall " << e.wall_seconds << " s, CPU " << e.cpu_seconds << " s; measured wall " << r.cost.wall_seconds
                         << " s, CPU " << r.cost.cpu_seconds << " s; steps " << e.work.steps() << " estimated, "
                         << r.cost.steps << " run; grains " << e.work.grains << " estimated, " << r.cost.grains);
  CHECK(e.work.steps() == Approx(double(r.cost.steps)).epsilon(0.02));
  CHECK(e.work.grains == Approx(double(r.cost.grains)).epsilon(0.05));
  CHECK(r.cost.wall_seconds / e.wall_seconds > 0.5);
  CHECK(r.cost.wall_seconds / e.wall_seconds < 2.0);
  CHECK(r.cost.cpu_seconds / e.cpu_seconds > 0.5);
  CHECK(r.cost.cpu_seconds / e.cpu_seconds < 2.0);
}

TEST_CASE("A slower shear rebuilds less at imposed volume, not under an imposed pressure", "[accuracy][cost]") {
  ThroughputCalibration c = default_calibration();
  c.volume_factor = 1.0;
  c.rebuild_sensitivity = 5.0;
  const auto ns = [&](const std::vector<std::string>& o) { return estimate_cost(scene(o), c).ns_per_particle_step; };
  // Imposed pressure: I = 0.1 is the calibration's state; a tenth of it costs as much per step
  // (measured on the paper fig4 preset), four times more costs more.
  const double at = ns({"threads=1"});
  CHECK(ns({"threads=1", "drive.inertial_number=0.01"}) == Approx(at));
  CHECK(ns({"threads=1", "drive.inertial_number=0.4"}) > 1.1 * at);
  // Imposed volume: the measured sensitivity below the calibration's rate as well.
  const std::string slow = "drive={mode=\"volume\", volume_fraction=0.56, shear_rate=6.3}";
  const std::string same = "drive={mode=\"volume\", volume_fraction=0.56, shear_rate=63.2}";
  CHECK(ns({"threads=1", slow, "~cell.packing_fraction"}) < 0.95 * ns({"threads=1", same, "~cell.packing_fraction"}));
}
