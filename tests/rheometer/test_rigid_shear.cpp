// The shear cell in the rigid limit (SPEC §7): the event-driven engine with Walton's rule
// between the same rough plates gives the same observables as a soft run, its plates carry
// equal shear stresses, no grains overlap, only the physics asked for is simulated, and the
// engine choice (`auto`) and its refusals are explained.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "rheometer/rigid_shear_run.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;

namespace {

Scene rigid_scene(const std::string& extra) {
  return parse_scene("preset = \"quick\"\n[engine]\nkind = \"rigid\"\n[material]\nyoungs_modulus = 1e9\n"
                     "[drive]\nmode = \"volume\"\nvolume_fraction = 0.50\nshear_rate = 10.0\n"
                     "[run]\nstrain = 6.0\nprogress_seconds = 0.0\n" + extra,
                     "rigid test scene");
}

}  // namespace

TEST_CASE("Rigid shear cell: Bagnold stresses with error bars, balanced plates, no overlap",
          "[rheometer][rigid]") {
  const Scene s = rigid_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n");
  const RunOutcome out = run_shear_cell(s);
  const auto& a = out.record.numeric_attributes;
  CHECK(out.record.text_attributes.at("engine") == "rigid");
  const SteadyValue& mu = out.result("mu");
  const SteadyValue& p = out.result("pressure_rescaled");
  const SteadyValue& imbalance = out.result("shear_stress_imbalance");
  const SteadyValue& tau = out.result("shear_stress");
  INFO("mu = " << mu.mean << " +- " << mu.error << ", P/(rho d^2 gdot^2) = " << p.mean << " +- "
               << p.error << ", collisions per grain and strain "
               << a.at("collisions_per_grain_per_strain"));
  // Dense frictional flow at bulk phi ~ 0.515: mu between mu_1-like and mu_inf-like values,
  // a Bagnold pressure of order 1-10 (measured 3.56 +- 0.05 over strain 100 at E = 1e9).
  CHECK(mu.mean > 0.4);
  CHECK(mu.mean < 0.8);
  CHECK(p.mean > 1.0);
  CHECK(p.mean < 5.0);
  CHECK(p.error < 0.15 * p.mean);
  // Momentum balance: both plates carry the same shear stress.
  CHECK(std::abs(imbalance.mean) < 3.0 * imbalance.error + 0.05 * tau.mean);
  // The bulk stress from collisional momentum transfer agrees with the plates'.
  CHECK(out.result("pressure_bulk").mean == Approx(out.result("pressure").mean).epsilon(0.1));
  // Hard spheres: no pair of grains overlaps at the end (beyond round-off).
  const Snapshot& f = out.record.final_state;
  const double lx = a.at("lx"), ly = a.at("ly");
  double worst = 0.0;
  for (std::size_t i = 0; i < f.position.size(); ++i)
    for (std::size_t j = i + 1; j < f.position.size(); ++j) {
      if (f.body[i] != 0 && f.body[j] != 0) continue;
      double dx = f.position[i][0] - f.position[j][0], dy = f.position[i][1] - f.position[j][1];
      const double dz = f.position[i][2] - f.position[j][2];
      dx -= lx * std::round(dx / lx);
      dy -= ly * std::round(dy / ly);
      worst = std::max(worst, f.radius[i] + f.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  CHECK(worst < 1e-9 * s.grains.diameter);
}

TEST_CASE("Rigid shear cell: frictionless grains do not spin; impossible requests are refused",
          "[rheometer][rigid]") {
  Scene s = rigid_scene("[friction]\nlaw = \"none\"\n");
  s.run.strain = 3.0;
  const RunOutcome out = run_shear_cell(s);
  for (const auto& w : out.record.final_state.angular_velocity)
    CHECK(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] == 0.0);
  // Pressure-imposed: refused with the reason and the alternative.
  const Scene pressure = parse_scene("preset = \"quick\"\n[engine]\nkind = \"rigid\"\n", "p");
  try {
    run_rigid_shear_cell(pressure);
    FAIL("pressure mode accepted");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("drive.mode = \"pressure\"") != std::string::npos);
    CHECK(msg.find("f1(phi)^(-1/2)") != std::string::npos);
  }
  CHECK_THROWS_AS(parse_scene("[engine]\nkind = \"hard\"\n", "bad"), InputError);
  CHECK_THROWS_AS(parse_scene("[engine]\ntangential_restitution = 2.0\n", "bad"), InputError);
  CHECK_THROWS_AS(parse_scene("[engine]\nsliding_impulse = \"mean\"\n", "bad"), InputError);
  CHECK_THROWS_AS(parse_scene("[engine]\ntc_smooth_below = 2\n", "bad"), InputError);
  CHECK_THROWS_AS(parse_scene("[engine]\ntc_friction = 1\n", "bad"), InputError);
}

TEST_CASE("Rigid versus soft, shear: the event-driven Bagnold pressure is the soft one's stiff limit",
          "[rheometer][rigid][soft]") {
  // Volume-imposed shear at global phi 0.50 (bulk ~0.515), mu_p = 0.5, e = 0.2, through both
  // engines from the same scene. rho d^2 gdot^2 / E = 2.5e-9: the soft P/(rho d^2 gdot^2) has
  // converged in stiffness there (3.72(14) at E = 1e8, 3.73(15) at 1e9, docs/rigid.md).
  // The rigid rule is the soft model's limit only with frictional TC collisions and the
  // soft Coulomb impulse mu_p kappa(e) J_n: smooth TC collisions give 2.0, Walton's mu_p J_n 3.3.
  // Both runs are seeded and single-threaded (deterministic); the tolerance is the 5% target
  // or 2.5 combined standard errors of these strain-15 runs, whichever is larger.
  const std::string common =
      "preset = \"quick\"\nthreads = 1\n[material]\nyoungs_modulus = 1e8\n[friction]\nlaw = \"coulomb\"\nmu = 0.5\n"
      "[drive]\nmode = \"volume\"\nvolume_fraction = 0.50\nshear_rate = 10.0\n"
      "[run]\nstrain = 15.0\nprogress_seconds = 0.0\n";
  const RunOutcome rigid = run_shear_cell(parse_scene(common + "[engine]\nkind = \"rigid\"\n", "rigid"));
  const RunOutcome soft = run_shear_cell(parse_scene(common + "[engine]\nkind = \"soft\"\n", "soft"));
  REQUIRE(rigid.record.text_attributes.at("engine") == "rigid");
  const SteadyValue &pr = rigid.result("pressure_rescaled"), &ps = soft.result("pressure_rescaled");
  const SteadyValue &mr = rigid.result("mu"), &ms = soft.result("mu");
  const double p_sigma = std::hypot(pr.error, ps.error), m_sigma = std::hypot(mr.error, ms.error);
  WARN("P/(rho d^2 gdot^2): rigid " << pr.mean << " +- " << pr.error << ", soft " << ps.mean << " +- "
       << ps.error << " (ratio " << pr.mean / ps.mean << "); mu: rigid " << mr.mean << " +- " << mr.error
       << ", soft " << ms.mean << " +- " << ms.error);
  CHECK(std::abs(pr.mean - ps.mean) < std::max(0.05 * ps.mean, 2.5 * p_sigma));
  CHECK(std::abs(mr.mean - ms.mean) < std::max(0.05 * ms.mean, 2.5 * m_sigma));
}

TEST_CASE("engine auto: rigid where rho d^2 gamma_dot^2 / E is small, soft otherwise, and says why",
          "[rheometer][rigid]") {
  Scene s = rigid_scene("");
  s.engine.kind = EngineKind::automatic;
  const EngineChoice stiff = choose_engine(s);  // 2500 * 1e-6 * 100 / 1e9 = 2.5e-10
  CHECK(stiff.kind == EngineKind::rigid);
  CHECK(stiff.reason.find("2.5e-10") != std::string::npos);
  s.material.youngs_modulus = 1e5;  // 2.5e-6
  CHECK(choose_engine(s).kind == EngineKind::soft);
  // The measured crossover: 4.7e-7 at global phi 0.50, 7e-9 at 0.55, where the rigid engine
  // pays ~2500 collisions per grain and strain; soft cost ∝ k^(-1/2).
  const RigidCostModel at50 = rigid_cost_model(s);
  CHECK(at50.crossover == Approx(4.7e-7).epsilon(0.02));
  s.drive.volume_fraction = 0.55;
  CHECK(rigid_cost_model(s).crossover == Approx(7.0e-9).epsilon(0.02));
  s.material.youngs_modulus = 1e7;  // k = 2.5e-8: rigid at 0.50, soft at 0.55
  CHECK(choose_engine(s).kind == EngineKind::soft);
  s.drive.volume_fraction = 0.50;
  CHECK(choose_engine(s).kind == EngineKind::rigid);
  CHECK(rigid_cost_model(s).soft_per_grain_strain == Approx(1.1e-7 / std::sqrt(2.5e-8)).epsilon(1e-9));
  s.engine.auto_rigid_below = 1e-8;  // a given threshold wins, and is named
  const EngineChoice given = choose_engine(s);
  CHECK(given.kind == EngineKind::soft);
  CHECK(given.reason.find("engine.auto_rigid_below") != std::string::npos);
  s.drive.mode = DriveMode::pressure;
  s.material.youngs_modulus = 1e12;
  const EngineChoice pressure = choose_engine(s);
  CHECK(pressure.kind == EngineKind::soft);
  CHECK(pressure.reason.find("volume only") != std::string::npos);
  CHECK(rigidity_number(rigid_scene("")) == Approx(2.5e-10).epsilon(1e-9));
}
