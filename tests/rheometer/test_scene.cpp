// Scene files: defaults and presets, every check with its one-line message, --set overrides,
// and the round trip through scene_to_toml.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rheometer/scene.hpp"
#include "support/error_message.hpp"

using granrheo::testing::message_of;
using namespace granrheo::rheometer;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

Scene parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_scene(text, "scene.toml", overrides);
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return message_of([&] { parse(text, overrides); });
}

/// Every field that the TOML text carries (not the source name, the preset, or the reduced
/// critical forces as given: scene_to_toml writes those as comments).
void require_same(const Scene& a, const Scene& b) {
  CHECK(a.seed == b.seed);
  CHECK(a.threads == b.threads);
  CHECK(a.grains.diameter == b.grains.diameter);
  CHECK(a.grains.polydispersity == b.grains.polydispersity);
  CHECK(a.grains.density == b.grains.density);
  CHECK(a.material.density == b.material.density);
  CHECK(a.material.youngs_modulus == b.material.youngs_modulus);
  CHECK(a.material.poisson_ratio == b.material.poisson_ratio);
  CHECK(a.material.restitution == b.material.restitution);
  CHECK(a.material.tangential_damping_ratio == b.material.tangential_damping_ratio);
  CHECK(a.friction.law == b.friction.law);
  CHECK(a.friction.mu == b.friction.mu);
  CHECK(a.friction.mu1 == b.friction.mu1);
  CHECK(a.friction.mu2 == b.friction.mu2);
  CHECK(a.friction.critical_force == b.friction.critical_force);
  CHECK(a.friction.transition_width_ratio == b.friction.transition_width_ratio);
  CHECK(a.cell.lx_d == b.cell.lx_d);
  CHECK(a.cell.ly_d == b.cell.ly_d);
  CHECK(a.cell.height_d == b.cell.height_d);
  CHECK(a.cell.plate_thickness_d == b.cell.plate_thickness_d);
  CHECK(a.cell.packing_fraction == b.cell.packing_fraction);
  CHECK(a.drive.mode == b.drive.mode);
  CHECK(a.drive.pressure == b.drive.pressure);
  CHECK(a.drive.volume_fraction == b.drive.volume_fraction);
  CHECK(a.drive.rate == b.drive.rate);
  CHECK(a.drive.rate_value == b.drive.rate_value);
  CHECK(a.servo.integrator == b.servo.integrator);
  CHECK(a.servo.mass_ratio == b.servo.mass_ratio);
  CHECK(a.servo.damping_ratio == b.servo.damping_ratio);
  CHECK(a.servo.layer_stiffness == b.servo.layer_stiffness);
  CHECK(a.servo.relative_tolerance == b.servo.relative_tolerance);
  CHECK(a.time.dt_fraction == b.time.dt_fraction);
  CHECK(a.time.time_step == b.time.time_step);
  CHECK(a.time.skin_d == b.time.skin_d);
  CHECK(a.run.strain == b.run.strain);
  CHECK(a.run.transient_strain == b.run.transient_strain);
  CHECK(a.run.target_relative_error == b.run.target_relative_error);
  CHECK(a.run.target_min_steady_strain == b.run.target_min_steady_strain);
  CHECK(a.run.sample_strain == b.run.sample_strain);
  CHECK(a.run.central_exclusion_d == b.run.central_exclusion_d);
  CHECK(a.run.profile_bin_d == b.run.profile_bin_d);
  CHECK(a.run.progress_seconds == b.run.progress_seconds);
  CHECK(a.output.file == b.output.file);
  CHECK(a.output.snapshot_strain == b.output.snapshot_strain);
  CHECK(a.output.snapshot_contacts == b.output.snapshot_contacts);
}

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / "granrheo_test_scene";
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("an empty scene is the quick defaults", "[scene]") {
  const Scene s = parse("");
  CHECK(s.source == "scene.toml");
  CHECK(s.preset.empty());
  CHECK(s.seed == 1);
  CHECK(s.threads == 0);
  CHECK(s.grains.diameter == 1e-3);
  CHECK(s.grains.polydispersity == 0.0);
  CHECK(s.grains.density == 2500.0);
  CHECK(s.material.density == 2500.0);
  CHECK(s.material.youngs_modulus == 1e7);
  CHECK(s.material.poisson_ratio == 0.3);
  CHECK(s.material.restitution == 0.2);
  CHECK(s.material.tangential_damping_ratio == 1.0);
  CHECK(s.friction.law == "coulomb");
  CHECK(s.friction.mu == 0.5);
  CHECK(s.cell.lx_d == 10.0);
  CHECK(s.cell.ly_d == 10.0);
  CHECK(s.cell.height_d == 10.0);
  CHECK(s.cell.plate_thickness_d == 1.5);
  CHECK(s.cell.packing_fraction == 0.56);
  CHECK(s.drive.mode == DriveMode::pressure);
  CHECK(s.drive.pressure == 1000.0);
  CHECK(s.drive.rate == RateControl::inertial_number);
  CHECK(s.drive.rate_value == 0.1);
  CHECK(s.servo.integrator == ServoIntegrator::bdf);
  CHECK(s.servo.mass_ratio == 1.0);
  CHECK(s.servo.damping_ratio == 0.0);
  CHECK(s.servo.layer_stiffness);
  CHECK(s.servo.relative_tolerance == 1e-6);
  CHECK(s.time.dt_fraction == 0.1);
  CHECK(s.time.time_step == 0.0);
  CHECK(s.time.skin_d == 0.1);
  CHECK(s.run.strain == 45.0);
  CHECK(s.run.transient_strain == -1.0);
  CHECK(s.run.target_relative_error == 0.0);
  CHECK(s.run.sample_strain == 0.01);
  CHECK(s.run.central_exclusion_d == 3.0);
  CHECK(s.run.profile_bin_d == 0.5);
  CHECK(s.run.progress_seconds == 2.0);
  CHECK(s.output.file == "run.h5");
  CHECK(s.output.snapshot_strain == 0.0);
  CHECK(!s.output.snapshot_contacts);
}

TEST_CASE("presets set defaults that explicit keys override", "[scene]") {
  const Scene quick = parse("preset = \"quick\"");
  CHECK(quick.preset == "quick");
  require_same(quick, parse(""));

  const Scene paper = parse("preset = \"paper\"");
  CHECK(paper.preset == "paper");
  CHECK(paper.cell.lx_d == 20.0);
  CHECK(paper.cell.ly_d == 20.0);
  CHECK(paper.cell.height_d == 20.0);
  CHECK(paper.run.strain == 45.0);

  const Scene mixed = parse("preset = \"paper\"\n[cell]\nheight_d = 16\n[run]\nstrain = 30\n");
  CHECK(mixed.cell.lx_d == 20.0);
  CHECK(mixed.cell.height_d == 16.0);
  CHECK(mixed.run.strain == 30.0);

  const std::string m = error_of("preset = \"fast\"");
  CHECK_THAT(m, StartsWith("scene.toml: preset = \"fast\""));
  CHECK_THAT(m, Contains("allowed quick, paper"));
}

TEST_CASE("integers are read where a number is expected", "[scene]") {
  const Scene s = parse("[drive]\npressure = 500\ntop_velocity = 1\n[run]\nstrain = 30\n");
  CHECK(s.drive.pressure == 500.0);
  CHECK(s.drive.rate == RateControl::top_velocity);
  CHECK(s.drive.rate_value == 1.0);
  CHECK(s.run.strain == 30.0);
  CHECK(parse("seed = 42\nthreads = 3").seed == 42);
  CHECK(parse("seed = 42\nthreads = 3").threads == 3);
}

TEST_CASE("values out of range name the key, the value and the range", "[scene]") {
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      // > 0
      {"[run]\nstrain = -3", "scene.toml: run.strain = -3 is out of range: allowed > 0"},
      {"[grains]\ndiameter = 0", "grains.diameter = 0 is out of range: allowed > 0"},
      {"[drive]\npressure = -1e3", "drive.pressure = -1000 is out of range: allowed > 0"},
      {"[drive]\nshear_rate = 0", "drive.shear_rate = 0 is out of range: allowed > 0"},
      {"[drive.servo]\nmass_ratio = 0", "drive.servo.mass_ratio = 0 is out of range: allowed > 0"},
      // >= 0
      {"seed = -1", "seed = -1 is out of range: allowed >= 0"},
      {"threads = -2", "threads = -2 is out of range: allowed >= 0"},
      {"[material]\ntangential_damping_ratio = -0.5",
       "material.tangential_damping_ratio = -0.5 is out of range: allowed >= 0"},
      {"[friction]\nmu = -0.1", "friction.mu = -0.1 is out of range: allowed >= 0"},
      {"[run]\nprogress_seconds = -1", "run.progress_seconds = -1 is out of range: allowed >= 0"},
      {"[output]\nsnapshot_strain = -1", "output.snapshot_strain = -1 is out of range: allowed >= 0"},
      // lower bounds other than 0
      {"[cell]\nlx_d = 2", "cell.lx_d = 2 is out of range: allowed >= 3"},
      {"[cell]\nheight_d = 3.5", "cell.height_d = 3.5 is out of range: allowed >= 4"},
      // closed, half-open and open intervals
      {"[grains]\npolydispersity = 0.6", "grains.polydispersity = 0.6 is out of range: allowed in [0, 0.5]"},
      {"[cell]\nplate_thickness_d = 0.4", "cell.plate_thickness_d = 0.4 is out of range: allowed in [0.5, 5]"},
      {"[cell]\npacking_fraction = 0.7", "cell.packing_fraction = 0.7 is out of range: allowed in [0.3, 0.62]"},
      {"[material]\nrestitution = 0", "material.restitution = 0 is out of range: allowed in (0, 1]"},
      {"[material]\nrestitution = 1.5", "material.restitution = 1.5 is out of range: allowed in (0, 1]"},
      {"[material]\npoisson_ratio = 0.5", "material.poisson_ratio = 0.5 is out of range: allowed in (-1, 0.5)"},
      {"[time]\ndt_fraction = 0.6", "time.dt_fraction = 0.6 is out of range: allowed in (0, 0.5]"},
      {"[time]\nskin_d = 0", "time.skin_d = 0 is out of range: allowed in (0, 1]"},
      {"[drive.servo]\nrelative_tolerance = 0.1",
       "drive.servo.relative_tolerance = 0.1 is out of range: allowed in (0, 0.01]"},
      {"[drive]\nmode = \"volume\"\nvolume_fraction = 0.63\nshear_rate = 1",
       "drive.volume_fraction = 0.63 is out of range: allowed in [0.3, 0.63)"},
      // bounds set by other keys
      {"[run]\nstrain = 10\nsample_strain = 1",
       "run.sample_strain = 1 is out of range: allowed > 0 and <= run.strain / 20 = 0.5"},
      {"[run]\nstrain = 10\ntransient_strain = 10",
       "run.transient_strain = 10 is out of range: allowed >= 0 and < run.strain = 10, or \"auto\""},
      {"[run]\ntransient_strain = -2", "run.transient_strain = -2 is out of range"},
      {"[run]\ncentral_exclusion_d = 4.5",
       "run.central_exclusion_d = 4.5 is out of range: allowed >= 0 and < (cell.height_d - 1) / 2 = 4.5"},
      {"[cell]\nheight_d = 6",
       "run.central_exclusion_d = 3 (the default) is out of range for cell.height_d = 6"},
      {"[run]\nstrain = 0.1", "run.sample_strain = 0.01 (the default) is out of range for run.strain = 0.1"},
      // non-finite numbers and empty strings
      {"[run]\nstrain = inf", "run.strain = inf is not a finite number: allowed > 0"},
      {"[grains]\ndensity = nan", "grains.density = nan is not a finite number: allowed > 0"},
      {"[output]\nfile = \"\"", "output.file = \"\" is out of range: allowed a non-empty file name"},
      // not one of the names
      {"[friction]\nlaw = \"glue\"", "friction.law = \"glue\" is not a known friction law: allowed none, coulomb, tanh, step"},
      {"[drive]\nmode = \"shear\"", "drive.mode = \"shear\" is not a known drive mode: allowed pressure, volume"},
      {"[drive.servo]\nintegrator = \"rk4\"",
       "drive.servo.integrator = \"rk4\" is not a known servo integrator: allowed bdf, adams, explicit"},
      {"[run]\ntransient_strain = \"later\"",
       "run.transient_strain = \"later\" is not allowed: allowed a number >= 0 and < run.strain, or \"auto\""},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    const std::string m = error_of(c.text);
    CHECK_THAT(m, StartsWith("scene.toml: "));
    CHECK_THAT(m, Contains(c.expected));
    CHECK(m.find('\n') == std::string::npos);
  }
  // The edges themselves are allowed.
  CHECK_NOTHROW(parse("[grains]\npolydispersity = 0.5\n[material]\nrestitution = 1\n[cell]\nlx_d = 3\n"
                      "height_d = 4\nplate_thickness_d = 5\npacking_fraction = 0.3\n[time]\ndt_fraction = 0.5\n"
                      "skin_d = 1\n[run]\ncentral_exclusion_d = 1.4\nsample_strain = 2.25\n"));
  CHECK(parse("[run]\ntransient_strain = 0").run.transient_strain == 0.0);
  CHECK(parse("[run]\ntransient_strain = 5.5").run.transient_strain == 5.5);
  CHECK(parse("[run]\ntransient_strain = \"auto\"").run.transient_strain == -1.0);
}

TEST_CASE("unknown keys are named with the closest known key", "[scene]") {
  // Top level: a key and a table.
  CHECK_THAT(error_of("sed = 3"), Contains("scene.toml: sed is not a known key (did you mean seed?)"));
  CHECK_THAT(error_of("[grain]\ndiameter = 1e-3"),
             Contains("scene.toml: grain is not a known table (did you mean grains?)"));
  CHECK_THAT(error_of("[outptu]\nfile = \"a.h5\""), Contains("outptu is not a known table (did you mean output?)"));
  // In a table.
  CHECK_THAT(error_of("[drive]\npressur = 1000"),
             Contains("scene.toml: drive.pressur is not a known key (did you mean drive.pressure?)"));
  CHECK_THAT(error_of("[run]\nStrain = 3"), Contains("run.Strain is not a known key (did you mean run.strain?)"));
  CHECK_THAT(error_of("[friction]\nlaw = \"tanh\"\ncritical_force_p2d = 0.5"),
             Contains("friction.critical_force_p2d is not a known key (did you mean friction.critical_force_pd2?)"));
  // Nested.
  CHECK_THAT(error_of("[drive.servo]\nintegrater = \"bdf\""),
             Contains("drive.servo.integrater is not a known key (did you mean drive.servo.integrator?)"));
  CHECK_THAT(error_of("[drive.serv]\nmass_ratio = 2"),
             Contains("drive.serv is not a known table (did you mean drive.servo?)"));
  CHECK_THAT(error_of("[grains.shape]\nsphere = true"), Contains("grains.shape is not a known table"));
  // Nothing close: the allowed keys are listed.
  const std::string m = error_of("[run]\nbananas = 3");
  CHECK_THAT(m, Contains("run.bananas is not a known key: allowed in [run] strain, transient_strain"));
  CHECK_THAT(error_of("zzzzzzzz = 1"), Contains("allowed top-level keys preset, seed, threads and tables grains"));
  // A key that lives in another table.
  CHECK_THAT(error_of("[material]\ndensity = 2600"),
             Contains("material.density is not a known key (did you mean grains.density?)"));
  // The first in file order is reported.
  CHECK_THAT(error_of("[time]\nzeta = 1\n[cell]\nalpha = 1\n"), Contains("time.zeta is not a known key"));
}

TEST_CASE("values of the wrong type are named with the type expected", "[scene]") {
  CHECK_THAT(error_of("[friction]\nmu = \"high\""),
             Contains("scene.toml: friction.mu = \"high\" has the wrong type: expected a number"));
  CHECK_THAT(error_of("seed = 1.5"), Contains("scene.toml: seed = 1.5 has the wrong type: expected an integer"));
  CHECK_THAT(error_of("threads = \"all\""), Contains("threads = \"all\" has the wrong type: expected an integer"));
  CHECK_THAT(error_of("preset = 2"), Contains("preset = 2 has the wrong type: expected a string"));
  CHECK_THAT(error_of("[drive]\nmode = true"), Contains("drive.mode = true has the wrong type: expected a string"));
  CHECK_THAT(error_of("[output]\nsnapshot_contacts = 1"),
             Contains("output.snapshot_contacts = 1 has the wrong type: expected a boolean"));
  CHECK_THAT(error_of("[drive.servo]\nlayer_stiffness = \"yes\""),
             Contains("drive.servo.layer_stiffness = \"yes\" has the wrong type: expected a boolean"));
  CHECK_THAT(error_of("[run]\nstrain = [1, 2]"), Contains("run.strain = [1, 2] has the wrong type: expected a number"));
  CHECK_THAT(error_of("[run]\ntransient_strain = false"),
             Contains("run.transient_strain = false has the wrong type: expected a number or \"auto\""));
  CHECK_THAT(error_of("[output]\nfile = 3"), Contains("output.file = 3 has the wrong type: expected a string"));
  CHECK_THAT(error_of("grains = 3"), Contains("grains = 3 has the wrong type: expected a table"));
  CHECK_THAT(error_of("[run.strain]\nx = 1"), Contains("run.strain = { x = 1 } has the wrong type: expected a number"));
  CHECK_THAT(error_of("[grains]\ndiameter = 1979-05-27"),
             Contains("grains.diameter = 1979-05-27 has the wrong type: expected a number"));
}

TEST_CASE("contradictory drive settings are errors naming both", "[scene]") {
  CHECK_THAT(error_of("[drive]\ninertial_number = 0.1\nshear_rate = 10"),
             Contains("scene.toml: drive.inertial_number and drive.shear_rate both set the shear rate: give only one"));
  CHECK_THAT(error_of("[drive]\ntop_velocity = 0.1\nshear_rate = 10"),
             Contains("drive.top_velocity and drive.shear_rate both set the shear rate"));
  CHECK_THAT(error_of("[drive]\nmode = \"volume\"\npressure = 500\nshear_rate = 1"),
             Contains("scene.toml: drive.pressure = 500 contradicts drive.mode = \"volume\""));
  CHECK_THAT(error_of("[drive]\nmode = \"volume\"\ninertial_number = 0.01"),
             Contains("drive.inertial_number = 0.01 contradicts drive.mode = \"volume\": allowed in volume mode "
                      "drive.top_velocity or drive.shear_rate"));
  CHECK_THAT(error_of("[drive]\nvolume_fraction = 0.58"),
             Contains("drive.volume_fraction = 0.58 contradicts drive.mode = \"pressure\" (the default)"));
  CHECK_THAT(error_of("[drive]\nmode = \"volume\"\nshear_rate = 1\n[drive.servo]\nmass_ratio = 2"),
             Contains("[drive.servo] contradicts drive.mode = \"volume\""));
  CHECK_THAT(error_of("[drive]\nmode = \"volume\"\nshear_rate = 1\n[cell]\npacking_fraction = 0.5"),
             Contains("cell.packing_fraction = 0.5 contradicts drive.mode = \"volume\""));
  CHECK_THAT(error_of("[drive]\nmode = \"volume\"\nvolume_fraction = 0.58"),
             Contains("drive.mode = \"volume\" needs a shear rate: give drive.top_velocity, drive.shear_rate or drive.shear_stress"));
  CHECK_THAT(error_of("[time]\ndt_fraction = 0.1\ntime_step = 1e-6"),
             Contains("time.dt_fraction and time.time_step both set the time step: give only one"));

  const Scene v = parse("[drive]\nmode = \"volume\"\nvolume_fraction = 0.58\nshear_rate = 5\n");
  CHECK(v.drive.mode == DriveMode::volume);
  CHECK(v.drive.volume_fraction == 0.58);
  CHECK(v.drive.rate == RateControl::shear_rate);
  CHECK(v.drive.rate_value == 5.0);
  const Scene t = parse("[drive]\nmode = \"volume\"\ntop_velocity = 0.2\n");
  CHECK(t.drive.volume_fraction == 0.55);
  CHECK(t.drive.rate == RateControl::top_velocity);
}

TEST_CASE("friction laws take only their own keys and resolve the critical force", "[scene]") {
  CHECK_THAT(error_of("[friction]\nlaw = \"tanh\"\nmu = 0.5\ncritical_force = 1e-3"),
             Contains("scene.toml: friction.mu = 0.5 contradicts friction.law = \"tanh\": allowed with tanh only law, "
                      "mu1, mu2"));
  CHECK_THAT(error_of("[friction]\nmu1 = 0.2"),
             Contains("friction.mu1 = 0.2 contradicts friction.law = \"coulomb\" (the default)"));
  CHECK_THAT(error_of("[friction]\nlaw = \"coulomb\"\ncritical_force = 1e-3"),
             Contains("friction.critical_force = 0.001 contradicts friction.law = \"coulomb\""));
  CHECK_THAT(error_of("[friction]\nlaw = \"none\"\nmu = 0.3"),
             Contains("friction.mu = 0.3 contradicts friction.law = \"none\": allowed with none only law"));
  CHECK_THAT(error_of("[friction]\nlaw = \"step\"\ncritical_force = 1e-3\ntransition_width_ratio = 0.2"),
             Contains("friction.transition_width_ratio = 0.2 contradicts friction.law = \"step\""));
  const std::string missing = error_of("[friction]\nlaw = \"tanh\"");
  CHECK_THAT(missing, Contains("friction.law = \"tanh\" needs the critical force F*"));
  CHECK_THAT(missing, Contains("friction.critical_force [N]"));
  CHECK_THAT(missing, Contains("friction.critical_force_pd2"));
  CHECK_THAT(missing, Contains("friction.critical_force_ed2"));
  CHECK_THAT(error_of("[friction]\nlaw = \"tanh\"\ncritical_force = 1e-3\ncritical_force_ed2 = 1e-5"),
             Contains("friction.critical_force and friction.critical_force_ed2 both set the critical force"));
  CHECK_THAT(error_of("[friction]\nlaw = \"step\"\ncritical_force_pd2 = 0\n"),
             Contains("friction.critical_force_pd2 = 0 is out of range: allowed > 0"));
  CHECK_THAT(error_of("[friction]\nlaw = \"tanh\"\ncritical_force_pd2 = 1\n"
                      "[drive]\nmode = \"volume\"\nshear_rate = 1"),
             Contains("friction.critical_force_pd2 = 1 contradicts drive.mode = \"volume\""));

  const Scene n = parse("[friction]\nlaw = \"step\"\ncritical_force = 2e-3\nmu1 = 0.1\nmu2 = 1");
  CHECK(n.friction.critical_force == 2e-3);
  CHECK(n.friction.critical_force_pd2 == 0.0);
  CHECK(n.friction.critical_force_ed2 == 0.0);
  CHECK(n.friction.mu1 == 0.1);
  CHECK(n.friction.mu2 == 1.0);

  const Scene p = parse("[grains]\ndiameter = 2e-3\n[drive]\npressure = 500\n"
                        "[friction]\nlaw = \"tanh\"\ncritical_force_pd2 = 0.5\ntransition_width_ratio = 0.05");
  CHECK(p.friction.critical_force == Approx(0.5 * 500 * 4e-6));
  CHECK(p.friction.critical_force_pd2 == 0.5);
  CHECK(p.friction.critical_force_ed2 == 0.0);
  CHECK(p.friction.transition_width_ratio == 0.05);

  const Scene e = parse("[material]\nyoungs_modulus = 1e5\n[friction]\nlaw = \"tanh\"\ncritical_force_ed2 = 1e-5\n"
                        "[drive]\nmode = \"volume\"\nshear_rate = 1");
  CHECK(e.friction.critical_force == Approx(1e-5 * 1e5 * 1e-6));
  CHECK(e.friction.critical_force_ed2 == 1e-5);

  CHECK(parse("[friction]\nlaw = \"none\"").friction.law == "none");
  CHECK(parse("[friction]\nmu = 0").friction.mu == 0.0);
}

TEST_CASE("servo integrators and other names map to their enums", "[scene]") {
  CHECK(parse("[drive.servo]\nintegrator = \"bdf\"").servo.integrator == ServoIntegrator::bdf);
  CHECK(parse("[drive.servo]\nintegrator = \"adams\"").servo.integrator == ServoIntegrator::adams);
  CHECK(parse("[drive.servo]\nintegrator = \"explicit\"").servo.integrator == ServoIntegrator::explicit_verlet);
  const Scene s = parse("[drive.servo]\nlayer_stiffness = false\ndamping_ratio = 0.5\n[time]\ntime_step = 1e-6");
  CHECK(!s.servo.layer_stiffness);
  CHECK(s.servo.damping_ratio == 0.5);
  CHECK(s.time.time_step == 1e-6);
}

TEST_CASE("files that cannot be read or parsed are named", "[scene]") {
  const auto dir = temp_dir();
  const std::string missing = (dir / "missing.toml").string();
  std::filesystem::remove(missing);
  CHECK(message_of([&] { load_scene(missing); }) == missing + ": cannot read the file (No such file or directory)");
  CHECK_THAT(message_of([&] { load_scene(dir.string()); }), Contains(dir.string() + ": cannot read the file"));

  const std::string path = (dir / "scene.toml").string();
  {
    std::ofstream f(path);
    f << "seed = 7\n[run]\nstrain = 12\n";
  }
  const Scene s = load_scene(path, {"run.strain=20"});
  CHECK(s.source == path);
  CHECK(s.seed == 7);
  CHECK(s.run.strain == 20.0);
  {
    std::ofstream f(path);
    f << "seed = 7\n[run]\nstrain = -12\n";
  }
  CHECK_THAT(message_of([&] { load_scene(path); }), StartsWith(path + ": run.strain = -12 is out of range"));
  std::filesystem::remove(path);

  const std::string syntax = error_of("seed = 1\n[run]\nstrain = = 3\n");
  CHECK_THAT(syntax, StartsWith("scene.toml:3:"));
  CHECK_THAT(syntax, Contains("TOML syntax error"));
  CHECK(syntax.find('\n') == std::string::npos);
  CHECK_THAT(error_of("[run]\nstrain = 1\nstrain = 2\n"), StartsWith("scene.toml:3:"));
}

TEST_CASE("one base scene serves a whole figure: tables replaced, keys removed", "[scene]") {
  const std::string coulomb = "[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[cell]\npacking_fraction = 0.57\n";
  // A file's key that contradicts an override is still refused, naming the override ...
  CHECK_THAT(error_of(coulomb, {"friction.law=tanh", "friction.critical_force_pd2=0.1"}),
             Contains("friction.mu = 0.5 contradicts friction.law = \"tanh\""));
  // ... the override replaces the whole table instead ...
  const Scene t = parse(coulomb, {"friction={law=\"tanh\", critical_force_pd2=0.1}"});
  CHECK(t.friction.law == "tanh");
  CHECK(t.friction.critical_force == Approx(0.1 * 1000 * 1e-6));
  // ... or removes the contradicting key.
  const Scene r = parse(coulomb, {"~friction.mu", "friction.law=step", "friction.critical_force=0.01"});
  CHECK(r.friction.law == "step");
  CHECK(r.friction.critical_force == 0.01);
  // The drive and the packing, for a volume-imposed figure from a pressure-imposed scene.
  const Scene v = parse(coulomb, {"drive={mode=\"volume\", volume_fraction=0.576, shear_rate=10}",
                                  "~cell.packing_fraction"});
  CHECK(v.drive.mode == DriveMode::volume);
  CHECK(v.drive.volume_fraction == 0.576);
  CHECK_THAT(error_of(coulomb, {"drive={mode=\"volume\", volume_fraction=0.576, shear_rate=10}"}),
             Contains("cell.packing_fraction = 0.57 contradicts drive.mode = \"volume\""));
  // Removing what is absent is harmless; a removed key that something needs is named.
  CHECK(error_of("", {"~run.strain", "~grains"}) == "no error");
  CHECK_THAT(error_of("[drive]\nmode = \"volume\"\nshear_rate = 5\n", {"~drive.shear_rate"}),
             Contains("drive.mode = \"volume\" needs a shear rate"));
  CHECK_THAT(error_of("", {"~run.strain=3"}), Contains("--unset \"run.strain=3\" is malformed"));
  CHECK_THAT(error_of("", {"~"}), Contains("--unset \"\" is malformed"));
}

TEST_CASE("--set overrides go through the same checks", "[scene]") {
  const std::string text = "[run]\nstrain = 12\n";
  const Scene s = parse(text, {"run.strain=30", "friction.law=tanh", "friction.critical_force_pd2 = 0.5",
                               "output.file=out/a.h5", "drive.servo.layer_stiffness=false", "seed=9"});
  CHECK(s.run.strain == 30.0);
  CHECK(s.friction.law == "tanh");
  CHECK(s.friction.critical_force == Approx(0.5 * 1000 * 1e-6));
  CHECK(s.output.file == "out/a.h5");
  CHECK(!s.servo.layer_stiffness);
  CHECK(s.seed == 9);
  CHECK(parse("", {"preset=paper"}).cell.lx_d == 20.0);
  CHECK(parse("", {"output.file=\"quoted name.h5\""}).output.file == "quoted name.h5");
  CHECK(parse("", {"run.strain=1", "run.strain=2"}).run.strain == 2.0);

  CHECK_THAT(error_of(text, {"run.strain=abc"}),
             Contains("scene.toml (--set run.strain=abc): run.strain = \"abc\" has the wrong type: expected a number"));
  CHECK_THAT(error_of(text, {"run.strain=-1"}),
             Contains("scene.toml (--set run.strain=-1): run.strain = -1 is out of range: allowed > 0"));
  CHECK_THAT(error_of(text, {"run.strian=3"}),
             Contains("scene.toml (--set run.strian=3): run.strian is not a known key (did you mean run.strain?)"));
  CHECK_THAT(error_of(text, {"drive.mode=volume"}),
             Contains("scene.toml (--set drive.mode=volume): drive.mode = \"volume\" needs a shear rate"));
  CHECK(error_of(text, {"drive.shear_rate=5"}) == "no error");  // replaces the default rate
  CHECK_THAT(error_of("[drive]\nshear_rate = 5\n", {"drive.top_velocity=1"}),
             Contains("scene.toml (--set drive.top_velocity=1): drive.top_velocity and drive.shear_rate both set"));
  CHECK_THAT(error_of(text, {"run.strain.x=1"}),
             Contains("scene.toml (--set run.strain.x=1): run.strain = 12 is not a table: cannot set run.strain.x"));
  // Malformed overrides.
  CHECK_THAT(error_of(text, {"run.strain"}),
             Contains("scene.toml: --set \"run.strain\" is malformed (no '='): expected section.key=value"));
  CHECK_THAT(error_of(text, {"=3"}), Contains("--set \"=3\" is malformed (no key before '=')"));
  CHECK_THAT(error_of(text, {"run..strain=3"}), Contains("--set \"run..strain=3\" is malformed (empty part"));
  // A file value that is wrong is still named with the file alone.
  CHECK_THAT(error_of("[run]\nstrain = -4\n", {"seed=3"}), StartsWith("scene.toml: run.strain = -4"));
}

TEST_CASE("scene_to_toml round-trips every key", "[scene]") {
  const std::vector<std::string> scenes = {
      "",
      "preset = \"paper\"",
      // tanh with F* reduced by the pressure
      "seed = 123456789\nthreads = 4\n[grains]\ndiameter = 1.3e-3\npolydispersity = 0.2\ndensity = 2600\n"
      "[material]\nyoungs_modulus = 1e5\npoisson_ratio = 0.25\nrestitution = 0.9\ntangential_damping_ratio = 0\n"
      "[friction]\nlaw = \"tanh\"\nmu1 = 0.1\nmu2 = 0.9\ncritical_force_pd2 = 0.37\ntransition_width_ratio = 0.03\n"
      "[cell]\nlx_d = 12.5\nly_d = 7\nheight_d = 14\nplate_thickness_d = 1\npacking_fraction = 0.5\n"
      "[drive]\npressure = 123.456\ninertial_number = 0.0123\n"
      "[drive.servo]\nintegrator = \"adams\"\nmass_ratio = 3\ndamping_ratio = 0.7\nlayer_stiffness = false\n"
      "relative_tolerance = 1e-6\n"
      "[time]\ntime_step = 3.3e-7\nskin_d = 0.25\n"
      "[run]\nstrain = 20\ntransient_strain = 2.5\ntarget_relative_error = 0.02\nsample_strain = 0.05\n"
      "central_exclusion_d = 2\nprofile_bin_d = 0.25\nprogress_seconds = 0\n"
      "[output]\nfile = \"dir/with \\\"quotes\\\".h5\"\nsnapshot_strain = 1\nsnapshot_contacts = true\n",
      // volume-imposed step law with F* reduced by E
      "[drive]\nmode = \"volume\"\nvolume_fraction = 0.587\nshear_rate = 12.5\n"
      "[friction]\nlaw = \"step\"\ncritical_force_ed2 = 1e-5\n",
      "[drive]\nmode = \"volume\"\ntop_velocity = 0.3\n[friction]\nlaw = \"none\"\n[time]\ndt_fraction = 0.05\n",
      "[friction]\nlaw = \"tanh\"\ncritical_force = 0.0042\n[drive]\ntop_velocity = 1\n",
  };
  for (const auto& text : scenes) {
    INFO(text);
    Scene a;
    REQUIRE_NOTHROW(a = parse(text));
    const std::string written = scene_to_toml(a);
    INFO(written);
    Scene b;
    REQUIRE_NOTHROW(b = parse_scene(written, "written.toml"));
    require_same(a, b);
    // Written again, the text stays the same (but for the comments on where F* came from).
    const std::string again = scene_to_toml(b);
    const std::string third = scene_to_toml(parse_scene(again, "written.toml"));
    CHECK(third == again);
  }
}

TEST_CASE("scene_to_toml writes F* in newtons and the preset as comments", "[scene]") {
  const Scene tanh = parse("preset = \"paper\"\n[friction]\nlaw = \"tanh\"\ncritical_force_pd2 = 0.5\n");
  const std::string t = scene_to_toml(tanh);
  CHECK_THAT(t, Contains("# preset = \"paper\""));
  CHECK_THAT(t, Contains("critical_force = 5e-4  # [N], from critical_force_pd2 = 0.5"));
  CHECK_THAT(t, Contains("lx_d = 20.0"));
  CHECK_THAT(t, Contains("transient_strain = \"auto\""));
  const Scene back = parse_scene(t, "written.toml");
  CHECK(back.preset.empty());
  CHECK(back.friction.critical_force == tanh.friction.critical_force);

  const Scene volume = parse("[drive]\nmode = \"volume\"\nshear_rate = 2\n");
  const std::string v = scene_to_toml(volume);
  CHECK_THAT(v, Contains("volume_fraction = 0.55"));
  CHECK(v.find("[drive.servo]") == std::string::npos);
  CHECK(v.find("\npressure") == std::string::npos);
}

TEST_CASE("the example scenes are valid", "[scene]") {
  const auto dir = std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "apps" / "scenes";
  for (const char* name : {"quick_coulomb.toml", "paper_coulomb.toml", "quick_tanh.toml", "volume_bagnold.toml"}) {
    INFO(name);
    const auto path = (dir / name).string();
    REQUIRE(std::filesystem::exists(path));
    REQUIRE_NOTHROW(load_scene(path));
  }
  const Scene quick = load_scene((dir / "quick_coulomb.toml").string());
  CHECK(quick.preset == "quick");
  const Scene paper = load_scene((dir / "paper_coulomb.toml").string());
  CHECK(paper.cell.lx_d == 20.0);
  const Scene tanh = load_scene((dir / "quick_tanh.toml").string());
  CHECK(tanh.friction.law == "tanh");
  CHECK(tanh.friction.critical_force > 0.0);
  const Scene bagnold = load_scene((dir / "volume_bagnold.toml").string());
  CHECK(bagnold.drive.mode == DriveMode::volume);
}
