// Binary collisions run through the real engine: Hertz contact time, restitution over three
// decades of impact speed (grain-grain and grain-wall), oblique sliding impulse ratio,
// action-reaction and angular momentum balance.
#include <catch2/catch.hpp>
#include <cmath>

#include "contact/restitution.hpp"
#include "contact/rough_collision.hpp"
#include "support/two_grains.hpp"

using namespace granrheo;
using namespace granrheo::contact;
using core::Vec3;
using testing::collide;

namespace {
const double d = 1e-3;
const Material base{};
double spec_dt() { return base.time_step(0.5 * d); }
// Velocity-Verlet resolves the onset and end of a contact to first order in dt: at the SPEC
// step (t_c = 8-33 dt here) e comes out 0.6-1.5% low for e = 0.2 (0.2% for e = 0.9); at
// dt/8 (t_c >= 60 dt) the error is below 0.35%, which isolates the law from the integrator.
double fine_dt() { return spec_dt() / 8.0; }
double grain_mass() { return base.density * M_PI / 6.0 * d * d * d; }
}  // namespace

TEST_CASE("Undamped head-on collision lasts the Hertz contact time", "[contact][collision]") {
  Material m = base;
  m.restitution = 1.0;
  const auto model = std::get<FrictionlessModel>(make_contact_model(m, {.law = "none"}, spec_dt()));
  for (double v : {0.01, 0.1, 1.0}) {
    // Grains touching at t = 0, approaching at relative speed v.
    const auto r = collide(model, m, d, {0, 0, 0}, {d, 0, 0}, {0.5 * v, 0, 0}, {-0.5 * v, 0, 0},
                           spec_dt());
    const double exact = testing::hertz_contact_time_exact(0.5 * grain_mass(), 0.25 * d,
                                                           m.effective_modulus(), v);
    INFO("v = " << v << " m/s, measured " << r.duration << " s, Hertz " << exact << " s");
    CHECK(std::abs(r.duration / exact - 1.0) < 0.02);
    // SPEC's 2.87 prefactor agrees with the exact constant 2.868.
    CHECK(hertz_collision_time(0.5 * grain_mass(), 0.25 * d, m.effective_modulus(), v) ==
          Approx(exact).epsilon(2e-3));
    const double v_after = r.final_state.velocity[1].x - r.final_state.velocity[0].x;
    CHECK(v_after == Approx(v).epsilon(1e-3));  // elastic
  }
}

TEST_CASE("Restitution equals e at any impact speed, grain-grain and grain-wall",
          "[contact][collision][restitution]") {
  for (double e : {0.2, 0.5, 0.9}) {
    Material m = base;
    m.restitution = e;
    const auto model = std::get<FrictionlessModel>(make_contact_model(m, {.law = "none"}, fine_dt()));
    for (bool wall : {false, true}) {
      for (double v : {1e-3, 1e-2, 1e-1, 1.0}) {
        const Vec3 v0 = wall ? Vec3{v, 0, 0} : Vec3{0.5 * v, 0, 0};
        const Vec3 v1 = wall ? Vec3{} : Vec3{-0.5 * v, 0, 0};
        const auto r = collide(model, m, d, {0, 0, 0}, {d, 0, 0}, v0, v1, fine_dt(), wall);
        const double v_after = r.final_state.velocity[1].x - r.final_state.velocity[0].x;
        INFO("e = " << e << ", v = " << v << " m/s, wall = " << wall << ": measured "
                    << v_after / v);
        CHECK(std::abs(v_after / v / e - 1.0) < 0.005);
      }
    }
  }
}

TEST_CASE("With the plate grain's own mass in m*, a grain-wall collision rebounds with e(alpha(e)/sqrt 2)",
          "[contact][collision][restitution]") {
  // cell.plate_contact_mass = "both_grains" (LAMMPS without fix rigid): m* = m/2 against a
  // wall grain of the same mass, so eta_n and alpha(e) fall by sqrt 2 relative to the free
  // grain's mass; the head-on Tsuji collision then rebounds with the restitution of the
  // dimensionless collision at alpha(e)/sqrt 2 (contact/restitution.hpp).
  for (double e : {0.2, 0.5}) {
    Material m = base;
    m.restitution = e;
    const auto model = std::get<FrictionlessModel>(make_contact_model(m, {.law = "none"}, fine_dt()));
    const double expected = restitution_from_damping_factor(damping_factor_from_restitution(e) / std::sqrt(2.0));
    for (double v : {1e-2, 1.0}) {
      const auto r = collide(model, m, d, {0, 0, 0}, {d, 0, 0}, {v, 0, 0}, {}, fine_dt(), true, {}, {}, true);
      const double v_after = r.final_state.velocity[1].x - r.final_state.velocity[0].x;
      INFO("e = " << e << ", v = " << v << ": measured " << v_after / v << ", expected " << expected);
      CHECK(std::abs(v_after / v / expected - 1.0) < 0.005);
    }
  }
}

TEST_CASE("Oblique sliding collision: tangential impulse is mu times the normal impulse",
          "[contact][collision][friction]") {
  for (double mu : {0.2, 0.5}) {
    const auto model = std::get<FrictionalModel<CoulombFriction>>(
        make_contact_model(base, {.law = "coulomb", .mu = mu}, spec_dt()));
    // Approach at 0.1 m/s with a tangential speed 20x larger. Gross sliding needs
    // v_t > (7/2) mu (1 + e) v_n (spin-up) and, while the normal load rises, a spring that
    // keeps up with mu dFn/ddelta ~ 1.2 mu k_t: at smaller ratios the contact sticks now and
    // then during loading and J_t falls below mu J_n, as Mindlin's theory says it should.
    const double v = 0.1, vt = 2.0;
    const auto r = collide(model, base, d, {0, 0, 0}, {d, 0, 0}, {0.5 * v, 0.5 * vt, 0},
                           {-0.5 * v, -0.5 * vt, 0}, spec_dt());
    const auto& q = r.final_state;
    const double m0 = grain_mass();
    INFO("mu = " << mu << ": J_t / J_n = " << r.tangential_impulse / r.normal_impulse);
    CHECK(std::abs(r.tangential_impulse / (mu * r.normal_impulse) - 1.0) < 0.01);
    // Action and reaction: the pair's total momentum is unchanged.
    const Vec3 p_total = m0 * (q.velocity[0] + q.velocity[1]);
    CHECK(norm(p_total) < 1e-15 * m0);
    // Both grains spin the same way (torques of equal sign), opposing the sliding.
    CHECK(q.angular_velocity[0].z < 0.0);
    CHECK(q.angular_velocity[1].z < 0.0);
    CHECK(q.angular_velocity[0].z == Approx(q.angular_velocity[1].z).epsilon(1e-12));
    // Total angular momentum (orbital + spin) is conserved through the contact.
    CHECK(r.angular_momentum_drift < 1e-12);
  }
}

TEST_CASE("Sticking oblique collision conserves angular momentum and reverses spin",
          "[contact][collision][friction]") {
  const auto model = std::get<FrictionalModel<CoulombFriction>>(
      make_contact_model(base, {.law = "coulomb", .mu = 10.0}, spec_dt()));
  const auto r = collide(model, base, d, {0, 0, 0}, {d, 0, 0}, {0.05, 0.01, 0}, {-0.05, -0.01, 0},
                         spec_dt());
  CHECK(r.angular_momentum_drift < 1e-12);
  // Large mu: the tangential spring stores and returns energy, so the grains leave spinning.
  CHECK(std::abs(r.final_state.angular_velocity[0].z) > 0.0);
}

TEST_CASE("LAMMPS tsuji input reproduces the two-grain calibration", "[contact]") {
  // Bisected with two-grain LAMMPS runs (apps/bench/lammps/calibrate_restitution.sh).
  CHECK(granrheo::contact::lammps_tsuji_restitution_input(0.2) == Approx(0.07036).margin(2e-4));
  CHECK(granrheo::contact::lammps_tsuji_restitution_input(0.5) == Approx(0.3667).margin(2e-3));
  CHECK(granrheo::contact::lammps_tsuji_restitution_input(0.9) == Approx(0.8621).margin(2e-3));
}

TEST_CASE("Rigid versus soft: binary collisions converge to Walton's rule as E/(rho v^2) grows",
          "[contact][collision][rigid]") {
  // The same collision (equal grains, relative speed v = 1 m/s at impact angles from head-on
  // to grazing, mu_p = 0.5, e = 0.2) through the soft engine at E/(rho v^2) = 1e4, 1e6, 1e8
  // and through Walton's rule (beta0 = 0: the Mindlin spring with x_t = 1 hardly rebounds in
  // sticking collisions). The error of the soft outcome (post-collision velocities and
  // spins, relative to v) comes from the finite contact duration: the line of centres turns
  // and the contact point moves while the grains overlap, by ~ delta/d ∝ (rho v^2/E)^(2/5).
  const double v = 1.0, mu = 0.5;
  const FrictionSpec friction{.law = "coulomb", .mu = mu};
  for (double tangential : {0.0, 0.2, 1.0, 5.0}) {  // v_t / v_n: head-on, sticking, mixed, sliding
    double previous = 1e30;
    for (double stiffness : {1e4, 1e6, 1e8}) {
      Material m = base;
      m.youngs_modulus = stiffness * m.density * v * v;
      // Gross sliding without the tangential dashpot: with x_t = 1 the dashpot force
      // eta_t v_t exceeds the Coulomb limit early in the contact and the spring reset
      // xi = -(F_t + eta_t v_t)/k_t stores a stretch against the slip, which the loading
      // contact then releases: the net tangential impulse is 0.66 mu_p J_n at 1e8 (measured,
      // docs/rigid.md), a property of that soft model, not a stiffness effect.
      if (tangential == 5.0) m.tangential_damping_ratio = 0.0;
      const double dt = m.time_step(0.5 * d) / 8.0;
      const auto model = std::get<FrictionalModel<CoulombFriction>>(make_contact_model(m, friction, dt));
      const Vec3 v0{0.5 * v, 0.5 * tangential * v, 0}, v1{-0.5 * v, -0.5 * tangential * v, 0};
      const auto r = collide(model, m, d, {0, 0, 0}, {d, 0, 0}, v0, v1, dt);
      // Walton: grain i = 1 (above along n = +x), j = 0.
      // Walton's rule as the rigid limit of this soft model: sliding transfers mu_p kappa(e) J_n.
      const RoughCollision rule = make_rough_collision(m, friction, {.tc_model = false});
      core::ImpactInput in;
      in.normal = {1, 0, 0};
      in.contact_velocity = v1 - v0;
      const double mass = grain_mass(), inertia = 0.1 * mass * d * d;
      in.inv_mass_i = in.inv_mass_j = 1.0 / mass;
      in.inv_inertia_i = in.inv_inertia_j = 1.0 / inertia;
      in.radius_i = in.radius_j = 0.5 * d;
      in.since_last_i = in.since_last_j = 1e30;
      const core::ImpactOutcome out = rule.resolve(in);
      const Vec3 w1 = v1 + (1.0 / mass) * out.impulse, w0 = v0 - (1.0 / mass) * out.impulse;
      const Vec3 spin = -(0.5 * d / inertia) * cross(in.normal, out.impulse);  // same on both
      const auto& q = r.final_state;
      const double error = std::max({norm(q.velocity[1] - w1), norm(q.velocity[0] - w0),
                                     0.5 * d * norm(q.angular_velocity[1] - spin),
                                     0.5 * d * norm(q.angular_velocity[0] - spin)}) / v;
      WARN("v_t/v_n = " << tangential << ", E/(rho v^2) = " << stiffness << ": max delta/d = "
                        << r.max_overlap / d << ", soft - Walton = " << error << " v"
                        << (out.sliding ? " (Walton slides)" : " (Walton sticks)"));
      if (tangential == 0.0) {
        // Head-on: the soft model is Walton's rule plus geometry; the error falls with the overlap.
        CHECK(error < previous);
        previous = error;
        if (stiffness == 1e8) CHECK(error < 0.001);
      } else if (tangential == 5.0) {
        // Gross sliding (x_t = 0): the soft bound mu_p |F_n| counts the attractive end of the
        // damped collision, so the tangential impulse tends to mu_p kappa(e) J_n (kappa(0.2) =
        // 1.208); the rest of the error is the turn of the line of centres while the grains
        // slide across each other, ~ v_t t_c / d.
        CHECK(error < previous);
        previous = error;
        if (stiffness == 1e8) CHECK(error < 0.06);
      } else {
        // Partial slip: Mindlin's tangential spring is not a constant beta0; bounded only.
        CHECK(error < 0.15);
      }
    }
  }
}
