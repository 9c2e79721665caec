// Lees-Edwards images for the soft engine (core/box.hpp, core/soft_sphere_engine.hpp): every
// touching pair is in the list while the images slide, a contact across the sliding faces
// keeps its spring when its grain is wrapped to the other side, and the relative velocity
// across the faces includes the images' velocity; under imposed pressure the box height holds
// the load and the wall-free mu(I), phi(I) are the walled cell's; checkpoints carry it all.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/soft_sphere_engine.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"
#include "support/checkpoint_round_trip.hpp"
#include "support/dense_box.hpp"

using namespace granrheo;
using namespace granrheo::contact;
using core::Vec3;

namespace {

// Touching pairs by brute force with the Lees-Edwards minimum image.
std::size_t touching_pairs(const core::Particles& p, const core::Box& box) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Vec3 d = box.minimum_image_any(p.position[i] - p.position[j]);
      n += norm(d) < p.radius[i] + p.radius[j];
    }
  return n;
}

}  // namespace

TEST_CASE("Lees-Edwards: the list holds every touching pair while the images slide", "[drives][lees-edwards]") {
  auto b = testing::make_dense_box(600, 0.55, 0.05, 10.0);
  const double lz = b.box.length(2), rate = 200.0;  // [1/s]: the images sweep a box length in few steps
  for (std::size_t i = 0; i < b.particles.size(); ++i) b.particles.velocity[i].x += rate * b.particles.position[i].z;
  const Material m;
  core::SoftSphereEngine engine(b.particles, b.box, make_frictional_model(m, CoulombFriction(0.5), b.dt),
                                {.time_step = b.dt, .skin = 1e-4});
  engine.set_affine_flow(rate, 0.0);
  engine.set_lees_edwards(rate * lz, 0.0);  // the packing was made periodic: offset 0 first
  std::size_t worst_missing = 0, checked = 0;
  const int steps = static_cast<int>(std::ceil(1.5 * b.box.length(0) / (rate * lz * b.dt)));  // the images slide 1.5 L_x
  for (int s = 0; s < steps; ++s) {
    engine.step();
    if (s % 20 != 0) continue;
    const std::size_t all = touching_pairs(engine.particles(), engine.box());
    worst_missing = std::max(worst_missing, all > engine.stats().contacts ? all - engine.stats().contacts : 0);
    ++checked;
  }
  INFO(steps << " steps, " << checked << " checks, offset now " << engine.box().shear_offset() << " m, builds " << engine.list_builds());
  CHECK(worst_missing == 0);
  CHECK(engine.list_builds() > 10);
  CHECK(engine.stats().max_overlap_fraction < 0.05);
}

TEST_CASE("Lees-Edwards: a contact across the sliding faces is an interior contact, its wrap included",
          "[drives][lees-edwards]") {
  // A near the top face of a sheared box, B near the bottom touching the image of A below
  // (shifted by -offset along x, moving at v_A - u). The same pair placed inside a plain
  // periodic box (A at its image, with the image's velocity) must evolve identically: same
  // spring, same forces; halfway, both pairs are moved up so that A crosses the top face and
  // is wrapped to the bottom (a rebuild), and its spring must carry over.
  const double d = 1e-3, l = 6e-3, a = 0.45 * d, offset = 2.2e-3, u = 0.05;
  const double xa = 4.0e-3, xb = xa - offset + 0.42 * d, zb = 0.45 * d, y = 3e-3;
  const Material m;
  const double dt = m.time_step(0.5 * d);
  const auto model = make_frictional_model(m, CoulombFriction(0.5), dt);
  const core::Box box({0, 0, 0}, {l, l, l}, {true, true, true});
  core::Particles sheared, plain;
  sheared.add({xa, y, l - a}, 0.5 * d, 2500.0);
  sheared.add({xb, y, zb}, 0.5 * d, 2500.0);
  sheared.velocity[0] = {0.0, 0.0, 0.01};  // pressed together (A up, B down) while B slides
  sheared.velocity[1] = {0.02, 0.0, -0.01};
  // The plain pair: A at its image below, raised with B by l/2 into the interior.
  plain.add({xa - offset, y, -a + 0.5 * l}, 0.5 * d, 2500.0);
  plain.add({xb, y, zb + 0.5 * l}, 0.5 * d, 2500.0);
  plain.velocity[0] = {-u, 0.0, 0.01};
  plain.velocity[1] = sheared.velocity[1];
  core::SoftSphereEngine le(sheared, box, model, {.time_step = dt, .skin = 1e-4, .resort_every_builds = 0});  // grains keep their index
  le.set_lees_edwards(u, offset);
  core::SoftSphereEngine ref(plain, box, model, {.time_step = dt, .skin = 1e-4, .resort_every_builds = 0});  // grains keep their index
  REQUIRE(le.stats().contacts == 1);
  REQUIRE(ref.stats().contacts == 1);
  const auto spring = [](const auto& engine) {
    for (const auto& s : engine.neighbor_list().history_values())
      if (s.active()) return s.xi;
    return Vec3{};
  };
  const auto compare = [&](const char* when) {
    const Vec3 s1 = spring(le), s2 = spring(ref);
    const Vec3 f1 = le.particles().force[1], f2 = ref.particles().force[1];
    INFO(when << ": spring " << norm(s1) << " m, difference " << norm(s1 - s2) << "; force on B " << norm(f1)
              << " N, difference " << norm(f1 - f2));
    CHECK(norm(s1) > 0.0);
    CHECK(norm(s1 - s2) <= 1e-9 * norm(s1));
    CHECK(norm(f1 - f2) <= 1e-9 * norm(f1));
  };
  le.run(8), ref.run(8);
  compare("across the faces");
  for (auto* p : {&le.particles(), &ref.particles()})
    for (std::size_t i = 0; i < 2; ++i) p->position[i].z += 0.6 * d;
  const Vec3 v_before = le.particles().velocity[0];
  le.rebuild(false), ref.rebuild(false);
  CHECK(le.particles().position[0].z < 0.5 * d);  // A wrapped to the bottom
  CHECK(le.particles().velocity[0].x == Approx(v_before.x - u));
  le.run(8), ref.run(8);
  compare("after the wrap");
  CHECK(le.stats().contacts == 1);
}

namespace {

granrheo::rheometer::Scene le_scene(const std::string& body, const std::vector<std::string>& overrides = {}) {
  return granrheo::rheometer::parse_scene("preset = \"quick\"\n[friction]\nlaw = \"coulomb\"\nmu = 0.5\n" + body,
                                          "Lees-Edwards test scene", overrides);
}

}  // namespace

TEST_CASE("Lees-Edwards under imposed pressure: the box height holds P and mu(I) is the walled cell's",
          "[drives][lees-edwards][integration]") {
  using namespace granrheo::rheometer;
  const std::string body = "[drive]\nmode = \"pressure\"\npressure = 1000.0\ninertial_number = 0.1\n"
                           "[run]\nstrain = 20\nprogress_seconds = 0\n";
  const RunOutcome le = run_shear_cell(le_scene(body, {"cell.boundary=\"lees_edwards\""}));
  const RunOutcome walled = run_shear_cell(le_scene(body));
  const SteadyValue &p = le.result("pressure"), &mu_le = le.result("mu"), &mu_w = walled.result("mu");
  INFO("P = " << p.mean << " +- " << p.error << "; mu " << mu_le.mean << " +- " << mu_le.error << " (walled bulk "
              << walled.result("mu_bulk").mean << ", plates " << mu_w.mean << "); phi " << le.result("volume_fraction").mean
              << " (walled " << walled.result("volume_fraction").mean << ")");
  CHECK(std::abs(p.mean - 1000.0) <= 3.0 * p.error + 10.0);
  // The walled cell's plates and bulk agree with the wall-free box within 3% (the closing note
  // of the Lees-Edwards work gives the measured differences at I = 0.03, 0.1, 0.3).
  CHECK(std::abs(mu_le.mean - mu_w.mean) <= 0.03 * mu_w.mean);
  CHECK(std::abs(le.result("volume_fraction").mean - walled.result("volume_fraction").mean) <= 0.006);
  CHECK(std::abs(le.result("inertial_number").mean - 0.1) <= 0.01);
}

TEST_CASE("Lees-Edwards runs resume from their checkpoint bit for bit", "[drives][lees-edwards][checkpoint]") {
  // The images' offset and velocity, the box height and its servo are part of the state.
  using namespace granrheo::rheometer;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("granrheo_le_ckpt_" + std::to_string(::getpid()) + ".h5")).string();
  for (const char* drive : {"mode = \"volume\"\nvolume_fraction = 0.55\nshear_rate = 20.0",
                            "mode = \"pressure\"\npressure = 1000.0\ninertial_number = 0.1"}) {
    const Scene scene = le_scene(std::string("[cell]\nlx_d = 6\nly_d = 6\nheight_d = 7\nboundary = \"lees_edwards\"\n[drive]\n") +
                                 drive + "\n[run]\nstrain = 1.0\ntransient_strain = 0.3\nsample_strain = 0.02\ncentral_exclusion_d = 2\nprogress_seconds = 0\n");
    const auto trip = granrheo::testing::checkpoint_round_trip(scene, path);
    INFO(drive);
    CHECK(trip.checkpoints() > 20);
    CHECK(trip.same_series());
    CHECK(trip.reference.record.numeric_attributes.at("lees_edwards_offset") ==
          trip.resumed.record.numeric_attributes.at("lees_edwards_offset"));
  }
}
