// Contact dynamics behind the shear loop (SPEC §7b): every drive its capability row offers
// runs the quick cell with balanced stresses (plates against bulk), the pressure-imposed plate
// carries the imposed load, a checkpoint resumes bit for bit, one and two threads give the
// same bits, and what the row refuses is refused when the scene is read.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"
#include "support/checkpoint_round_trip.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;

namespace {

// The quick cell at twice the default step (2e-3 of strain a step: the tests check mechanics,
// not the accuracy, which docs/contact_dynamics.md measures).
Scene cd_scene(const std::string& drive, double strain = 0.6, double transient = 0.2,
               const std::string& friction = "[friction]\nlaw = \"coulomb\"\nmu = 0.5\n") {
  return parse_scene("preset = \"quick\"\n[engine]\nkind = \"contact_dynamics\"\n[time]\ncd_strain_per_step = 2e-3\n" +
                         friction + drive + "\n[run]\nstrain = " + std::to_string(strain) +
                         "\ntransient_strain = " + std::to_string(transient) + "\nsample_strain = 0.01\nprogress_seconds = 0.0\n",
                     "contact-dynamics test scene");
}

const char* volume_drive = "[drive]\nmode = \"volume\"\nvolume_fraction = 0.55\nshear_rate = 10.0\n";
const char* pressure_drive = "[drive]\nmode = \"pressure\"\npressure = 100.0\ninertial_number = 0.1\n";

}  // namespace

TEST_CASE("Contact dynamics shears the quick cell under imposed volume and pressure, plates balanced by the bulk",
          "[rheometer][contact_dynamics]") {
  SECTION("imposed volume") {
    const RunOutcome out = run_shear_cell(cd_scene(volume_drive));
    CHECK(out.record.text_attributes.at("engine") == "contact_dynamics");
    const SteadyValue& p = out.result("pressure");
    const SteadyValue& bulk = out.result("pressure_bulk");
    const SteadyValue& mu = out.result("mu");
    INFO("P = " << p.mean << " +- " << p.error << " Pa, bulk " << bulk.mean << ", mu = " << mu.mean << " +- " << mu.error);
    CHECK(std::isfinite(p.mean));
    CHECK(p.mean > 0.0);
    CHECK(mu.mean > 0.2);
    CHECK(mu.mean < 0.8);
    // The bulk stress from the impulses r (x) l / h agrees with the plates' load (SPEC §4).
    CHECK(bulk.mean == Approx(p.mean).epsilon(0.1));
    CHECK(out.record.numeric_attributes.at("cd_sweeps_per_step") > 1.0);
  }
  SECTION("imposed pressure: the top plate is an unknown of the contact problem and carries P") {
    const RunOutcome out = run_shear_cell(cd_scene(pressure_drive));
    const SteadyValue& p = out.result("pressure");
    const SteadyValue& phi = out.result("volume_fraction");
    INFO("P_top = " << p.mean << " +- " << p.error << " Pa (imposed 100), phi = " << phi.mean);
    // The plate's mean acceleration vanishes in steady state: its load is the imposed one.
    CHECK(p.mean == Approx(100.0).epsilon(0.05));
    CHECK(phi.mean > 0.5);
    CHECK(phi.mean < 0.62);
    CHECK(out.record.numeric_attributes.at("compression_steps") > 0.0);
  }
}

TEST_CASE("Contact dynamics: a checkpoint resumes bit for bit, on one thread as on two",
          "[rheometer][contact_dynamics][checkpoint]") {
  const std::string path = "cd_round_trip.checkpoint.h5";
  Scene s = cd_scene(pressure_drive, 0.25, 0.0);
  const testing::CheckpointRoundTrip r = testing::checkpoint_round_trip(s, path);
  CHECK(r.checkpoints() > 1.0);
  CHECK(r.same_series());
  // Colours, order and sums are serial: the thread count changes nothing.
  s.threads = 1;
  const RunOutcome one = run_shear_cell(s);
  s.threads = 2;
  const RunOutcome two = run_shear_cell(s);
  omp_set_num_threads(omp_get_num_procs());
  CHECK(one.record.series.columns == two.record.series.columns);
  CHECK(one.record.series.columns == r.reference.record.series.columns);
}

TEST_CASE("Contact dynamics: Lees-Edwards and imposed shear stress run; what its row lacks is refused when read",
          "[rheometer][contact_dynamics][capabilities]") {
  SECTION("Lees-Edwards box of fixed height") {
    const RunOutcome out = run_shear_cell(cd_scene(std::string(volume_drive) + "[cell]\nboundary = \"lees_edwards\"\n", 0.4));
    const SteadyValue& p = out.result("pressure");
    INFO("P = " << p.mean << " +- " << p.error);
    CHECK(p.mean > 0.0);
    CHECK(out.record.numeric_attributes.count("lees_edwards_offset") == 1);
  }
  SECTION("imposed shear stress above the yield stress flows") {
    const RunOutcome out = run_shear_cell(
        cd_scene("[drive]\nmode = \"pressure\"\npressure = 100.0\nshear_stress = 60.0\ninitial_shear_rate = 20.0\n", 0.4));
    const SteadyValue& tau = out.result("shear_stress");
    INFO("tau_top = " << tau.mean << " +- " << tau.error << " (imposed 60)");
    CHECK(tau.mean == Approx(60.0).epsilon(0.1));
    CHECK(out.result("shear_rate").mean > 0.0);
  }
  SECTION("refusals") {
    CHECK_THAT(testing::message_of([] { cd_scene(std::string(pressure_drive) + "[cell]\nboundary = \"lees_edwards\"\n"); }),
               Catch::Contains("engine.kind = \"contact_dynamics\" does not offer imposed pressure on a Lees-Edwards box"));
    const std::string table2d = "[friction]\nlaw = \"table2d\"\ntable_forces = [0, 1]\ntable_speeds = [0, 1]\n"
                                "table_mu = [[0.2, 0.3], [0.4, 0.5]]\n";
    CHECK_THAT(testing::message_of([&] { cd_scene(volume_drive, 0.6, 0.2, table2d); }),
               Catch::Contains("engine.kind = \"contact_dynamics\" does not offer friction.law = \"table2d\""));
    const std::string speed = "[friction]\nlaw = \"coulomb\"\nmu = 0.5\nspeed_law = \"log\"\nspeed_a = 0.1\nspeed_v0 = 0.01\n";
    CHECK_THAT(testing::message_of([&] { cd_scene(volume_drive, 0.6, 0.2, speed); }),
               Catch::Contains("friction.speed_law = \"log\" is not offered"));
  }
}
