// SPEC §7b's hard cases of contact dynamics: the step law (S* = 0) exact in the local solve
// but refused in the cell (Gauss-Seidel cycles on the jump, said when the scene is read); a packing the imposed volume jams stops naming the contact and
// phi_c; an imposed shear stress below the yield stress stops ("no flow"), not a hang; a solver
// that does not converge names the contacts and the residual; a grain in a wedge of plate
// grains (more contacts than degrees of freedom) rests exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "contact/nonsmooth_contact.hpp"
#include "core/contact_dynamics_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo;
using core::Vec3;

namespace {

rheometer::Scene cd_scene(const std::string& body, const std::string& engine = "") {
  return testing::quick_scene("[engine]\nkind = \"contact_dynamics\"\n" + engine + "[time]\ncd_strain_per_step = 2e-3\n" + body);
}

}  // namespace

TEST_CASE("Contact dynamics, step law: mu_p jumps exactly at F* = r_n / h in the local solve, and the cell shears",
          "[hard_cases][contact_dynamics][step]") {
  const double h = 1e-4, fstar = 1e-3;  // [s], [N]
  using Step = contact::NonSmoothContact<contact::StepFriction>;
  const Step law(contact::StepFriction(0.2, 0.7, fstar), 0.0, h);
  const double inv_w = 1e-6;  // [kg]
  for (const double ratio : {0.999999, 1.000001}) {
    // u_free_n such that r_n = ratio F* h exactly; a tangential push far beyond the cone.
    const double rn = ratio * fstar * h;
    Step::SweepState first;  // the first solve of the step: the law's own value
    const contact::LocalImpulse r = law.solve(-rn / inv_w, {1.0, 0.0, 0.0}, inv_w, inv_w, 0.0, first);
    CHECK(r.normal == Approx(rn).epsilon(1e-12));
    CHECK(r.sliding);
    CHECK(norm(r.tangential) == Approx((ratio < 1.0 ? 0.2 : 0.7) * r.normal).epsilon(1e-12));
  }
  // The quick cell at F*/(P d^2) = 1, where many contacts carry about F*: contacts on the
  // jump end on the filled graph (mu in [mu1, mu2] at F*), the friction impulse off it is
  // measured and small (docs/contact_dynamics.md: 0.09% on average), every step converges.
  const rheometer::RunOutcome out = rheometer::run_shear_cell(
      cd_scene("[friction]\nlaw = \"step\"\nmu1 = 0.2\nmu2 = 0.7\ncritical_force_pd2 = 1.0\n[drive]\npressure = 100.0\n"
               "inertial_number = 0.1\n[run]\nstrain = 0.6\ntransient_strain = 0.2\nsample_strain = 0.01\n"
               "progress_seconds = 0.0\n"));
  const auto& a = out.record.numeric_attributes;
  const double mu = out.result("mu").mean;
  INFO("mu = " << mu << ", " << a.at("cd_sweeps_per_step") << " sweeps a step, " << a.at("cd_friction_resets")
               << " contacts set back onto the graph, " << a.at("cd_off_graph_contacts") << " left off it, friction defect mean "
               << a.at("cd_mean_friction_defect") << ", largest " << a.at("cd_largest_friction_defect"));
  CHECK(mu > 0.25);
  CHECK(mu < 0.7);
  CHECK(a.at("cd_friction_resets") > 0.0);  // the jump is exercised
  CHECK(a.at("cd_mean_friction_defect") < 5e-3);
}

TEST_CASE("Contact dynamics above jamming: an imposed volume the rigid grains cannot flow in stops, naming phi_c",
          "[hard_cases][contact_dynamics][jamming]") {
  const rheometer::RunHooks hooks{.progress = {}, .jamming_fraction = meanfield::paper_jamming_fraction};
  const std::string what = testing::diagnostic_of([&] {
    rheometer::run_shear_cell(cd_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.7\n[drive]\nmode = \"volume\"\n"
                                       "volume_fraction = 0.60\nshear_rate = 10.0\n[run]\nstrain = 2.0\n"
                                       "sample_strain = 0.01\nprogress_seconds = 0.0\n"),
                              {}, false, hooks);
  });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("overlap limit exceeded") && Catch::Contains("contact between grains") &&
                       Catch::Contains("jam at phi_c") && Catch::Contains("rigid grains cannot flow at an imposed volume") &&
                       Catch::Contains("lower drive.volume_fraction"));
  CHECK(what.find("P/E") == std::string::npos);  // no elastic regime to blame
}

TEST_CASE("Contact dynamics below the yield stress: the layer stops and the run says so", "[hard_cases][contact_dynamics][yield]") {
  // mu = tau / P = 0.1, far below mu_c(0.5) = 0.35: the plate stops within a strain.
  const std::string what = testing::diagnostic_of([] {
    rheometer::run_shear_cell(cd_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.5\n[drive]\npressure = 100.0\n"
                                       "shear_stress = 10.0\ninitial_shear_rate = 20.0\n[run]\nstrain = 5.0\n"
                                       "sample_strain = 0.01\nprogress_seconds = 0.0\n"));
  });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("under drive.shear_stress = 10 Pa the layer stopped flowing") &&
                       Catch::Contains("at or below the layer's yield stress"));
}

TEST_CASE("Contact dynamics that does not converge names the contacts, the residual and the keys",
          "[hard_cases][contact_dynamics][convergence]") {
  const std::string what = testing::diagnostic_of([] {
    rheometer::run_shear_cell(cd_scene("[drive]\nmode = \"volume\"\nvolume_fraction = 0.55\nshear_rate = 10.0\n"
                                       "[run]\nstrain = 1.0\nsample_strain = 0.01\nprogress_seconds = 0.0\n",
                                       "cd_max_iterations = 2\n"));
  });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("did not converge in 2 Gauss-Seidel sweeps (engine.cd_max_iterations)") &&
                       Catch::Contains("(engine.cd_tolerance)") && Catch::Contains("the contacts that changed most: grains"));
}

TEST_CASE("Contact dynamics: a grain in a wedge of four plate grains rests exactly (four contacts, three freedoms)",
          "[hard_cases][contact_dynamics][wedge]") {
  constexpr double d = 1e-3, rho = 2500.0, g = 9.81, h = 1e-4;
  const core::Box box({-3 * d, -3 * d, -d}, {3 * d, 3 * d, 3 * d}, {true, true, false});
  core::Particles p;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) p.freeze(p.add({(a - 0.5) * d, (b - 0.5) * d, 0.0}, 0.5 * d, rho));
  // In the hollow, touching all four: the centre at height sqrt(d^2 - d^2/2) above them.
  p.add({0.0, 0.0, d * std::sqrt(0.5)}, 0.5 * d, rho);
  core::ContactDynamicsOptions o;
  o.time_step = h;
  o.skin = 0.2 * d;
  o.detection_distance = 1e-3 * d;
  o.tolerance = 1e-12;
  o.body_acceleration = {0, 0, -g};
  core::ContactDynamicsEngine engine(p, box, contact::NonSmoothContact<contact::CoulombFriction>(contact::CoulombFriction(0.5), 0.2, h), o);
  const double weight = rho * std::numbers::pi * d * d * d / 6.0 * g;  // [N]
  for (int s = 0; s < 200; ++s) {
    engine.record_contacts_at_next_step();
    engine.step();
    Vec3 total{};
    for (const core::ContactForce& c : engine.recorded_contacts()) total += p.frozen[c.i] ? -1.0 * c.force : c.force;
    INFO("step " << s);
    REQUIRE(engine.recorded_contacts().size() == 4);
    CHECK(total.z == Approx(weight).epsilon(1e-9));
    CHECK(std::abs(total.x) + std::abs(total.y) < 1e-9 * weight);
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.frozen[i]) {
      CHECK(norm(p.velocity[i]) < 1e-12);
      CHECK(std::abs(p.position[i].z - d * std::sqrt(0.5)) < 1e-15);
    }
}
