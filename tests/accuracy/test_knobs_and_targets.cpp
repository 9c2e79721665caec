// The knobs of `granrheo accuracy` and the error targets of `run --estimate --target-error`
// (apps/accuracy): the points each knob runs, bad values refused, and the cheapest setting for
// a target from synthetic fronts, against the analytic inversion of their laws.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "apps/accuracy/knobs.hpp"
#include "apps/accuracy/targets.hpp"
#include "core/errors.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::apps;

namespace {
rheometer::Scene quick() { return rheometer::parse_scene("preset = \"quick\"\n", "test"); }
}  // namespace

TEST_CASE("Each knob runs its values with the most accurate one as reference", "[accuracy][knobs]") {
  const KnobPlan dt = plan_knob(Knob::dt, quick(), {});
  REQUIRE(dt.points.size() == 5);
  CHECK(dt.points[dt.reference].value == 0.02);  // the smallest step
  CHECK(dt.points[1].set.front() == "time.dt_fraction=0.05");
  const KnobPlan stiff = plan_knob(Knob::stiffness, quick(), {1e3, 1e2});
  CHECK(stiff.points[stiff.reference].value == 1e3);  // the stiffest grains, values sorted
  CHECK(stiff.points[1].set.front() == "material.youngs_modulus=1e+06");  // E/P = 1e3 at P = 1000 Pa
  const KnobPlan cell = plan_knob(Knob::cell, quick(), {});
  CHECK(cell.points[cell.reference].value == 30);
  const KnobPlan strain = plan_knob(Knob::strain, quick(), {5, 10, 20});
  // One run to the transient plus the longest average, the shorter ones its prefixes.
  CHECK(strain.points.back().name == "strain-22");
  CHECK(strain.points.front().name.empty());
  CHECK(strain.reference == 2);
  const KnobPlan skin = plan_knob(Knob::skin, quick(), {});
  CHECK(skin.points[skin.reference].value == 0.1);  // the scene's own skin
  // The rigid engine is the E -> infinity point at imposed volume.
  const auto volume = rheometer::parse_scene("preset = \"quick\"\n[drive]\nmode = \"volume\"\nshear_rate = 10.0\n", "test");
  const KnobPlan rigid = plan_knob(Knob::stiffness, volume, {1e7, 1e8});
  CHECK(rigid.points.back().rigid);
  CHECK(rigid.points[rigid.reference].value == 1e8);
}

TEST_CASE("Bad knobs and values are refused naming them", "[accuracy][knobs]") {
  CHECK_THAT(testing::message_of([] { parse_knob("dtt"); }),
             Catch::Contains("--knob dtt is not a known knob: allowed dt, stiffness, cell, strain, skin"));
  CHECK_THAT(testing::message_of([] { plan_knob(Knob::dt, quick(), {0.1, 0.7}); }),
             Catch::Contains("--values 0.7 is invalid for --knob dt: allowed 0 < dt/t_R <= 0.5"));
  CHECK_THAT(testing::message_of([] { plan_knob(Knob::cell, quick(), {5, 10}); }),
             Catch::Contains("--values 5 is invalid for --knob cell"));
  CHECK_THAT(testing::message_of([] { plan_knob(Knob::skin, quick(), {0.1}); }),
             Catch::Contains("at least two distinct values"));
}

TEST_CASE("The cheapest setting for a target inverts the measured laws", "[accuracy][targets]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("granrheo-fronts-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string header = "value,rigid,reference,cpu_seconds,mu_upper,mu_statistical,volume_fraction_upper,volume_fraction_statistical\n";
  // dt: the bound on mu grows as 0.1 (dt/t_R)^1 (phi's is ten times smaller); the cost as 1/dt.
  {
    std::ofstream f(dir / "accuracy_dt.csv");
    f << "# synthetic\n" << header;
    for (double dt : {0.02, 0.05, 0.1, 0.2})
      f << dt << ",0," << (dt == 0.02) << "," << 1.0 / dt << "," << 0.1 * dt << ",0.005," << 0.01 * dt << ",0.0005\n";
  }
  // strain: 3% / sqrt(s) on mu, 0.3% / sqrt(s) on phi.
  {
    std::ofstream f(dir / "accuracy_strain.csv");
    f << header;
    for (double s : {2.5, 5.0, 10.0, 20.0, 40.0})
      f << s << ",0," << (s == 40.0) << "," << s << ",0," << 0.03 / std::sqrt(s) << ",0," << 0.003 / std::sqrt(s) << "\n";
  }
  {
    std::ofstream f(dir / "strain_base.toml");
    f << "preset = \"quick\"\n[run]\ntransient_strain = 2.0\n";
  }
  const Fronts fronts = load_fronts(dir.string());
  CHECK(fronts.dt);
  CHECK_FALSE(fronts.cell);
  const TargetAnswer a = plan_for_target(quick(), fronts, 0.01);
  REQUIRE(a.cheapest);
  const Setting& s = *a.cheapest;
  // At the chosen dt the bias b = 0.1 dt uses part of the 1% and the averaging strain pays the
  // rest: 0.03 / sqrt(s) = sqrt(0.01^2 - b^2) on mu (the limiting observable); the reference
  // dt = 0.02 is bounded by twice its statistical error, 2 x 0.5%.
  const double b = s.dt_fraction == 0.02 ? 0.01 : 0.1 * s.dt_fraction;
  CHECK(s.averaging_strain == Approx(std::pow(0.03 / std::sqrt(1e-4 - b * b), 2.0)).epsilon(1e-6));
  CHECK(s.error[0] == Approx(0.01).epsilon(1e-6));
  CHECK(s.error[1] < 0.01);
  CHECK(s.dt_fraction < 0.1);  // dt = 0.1 would leave no room: b = 0.01
  // The scene as given (dt 0.1, strain 45 - 2): the bias alone is 1%, so it misses.
  CHECK(a.as_given.error[0] > 0.01);
  CHECK(a.notes.size() == 1);  // no cell front
  const std::string text = describe_target(a, 0.01, 1.0);
  CHECK_THAT(text, Catch::Contains("target: reachable=1 within_budget="));
  // No strain front, no prediction.
  fs::remove(dir / "accuracy_strain.csv");
  CHECK_THAT(testing::message_of([&] { load_fronts(dir.string()); }), Catch::Contains("no accuracy_strain.csv"));
  fs::remove_all(dir);
}
