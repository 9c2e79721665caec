// Contact dynamics (SPEC §7b) against exact results: a grain and a column at rest under a body
// force (r_n = m g h k), a block on an incline (stuck below tan(alpha) = mu_p, then
// a = g (sin(alpha) - mu_p cos(alpha))), binary impacts against Walton's rule with beta0 = 0,
// momentum conservation, the same result on one and two threads. (Siconos: test_contact_dynamics_siconos.cpp.)
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "contact/nonsmooth_contact.hpp"
#include "contact/rough_collision.hpp"
#include "core/contact_dynamics_engine.hpp"
#include "support/random_cloud.hpp"

using namespace granrheo;
using core::Vec3;

namespace {

constexpr double d = 1e-3, rho = 2500.0, g = 9.81;

using Coulomb = contact::NonSmoothContact<contact::CoulombFriction>;

Coulomb coulomb(double mu, double e, double h) { return Coulomb(contact::CoulombFriction(mu), e, h); }

core::ContactDynamicsOptions options(double h, Vec3 gravity = {}) {
  core::ContactDynamicsOptions o;
  o.time_step = h;
  o.skin = 0.2 * d;
  o.detection_distance = 1e-3 * d;
  o.tolerance = 1e-13;
  o.body_acceleration = gravity;
  return o;
}

double mass() { return rho * std::numbers::pi * d * d * d / 6.0; }

// The engine re-sorts the grains along its cells: find them by id.
std::size_t slot(const core::Particles& p, std::uint32_t id) {
  for (std::size_t s = 0; s < p.size(); ++s)
    if (p.id[s] == id) return s;
  FAIL("no grain " << id);
  return 0;
}

}  // namespace

TEST_CASE("A grain resting on a plate grain and a column of n grains carry r_n = m g h k",
          "[core][contact_dynamics]") {
  const double h = 1e-4;
  for (int n : {1, 4, 10}) {
    core::Box box({-5 * d, -5 * d, -d}, {5 * d, 5 * d, (n + 2) * d}, {true, true, false});
    core::Particles p;
    p.freeze(p.add({0, 0, 0}, 0.5 * d, rho));
    for (int k = 1; k <= n; ++k) p.add({0, 0, k * d}, 0.5 * d, rho);
    core::ContactDynamicsEngine engine(p, box, coulomb(0.5, 0.2, h), options(h, {0, 0, -g}));
    for (int s = 0; s < 20; ++s) engine.step();
    engine.record_contacts_at_next_step();
    engine.step();
    const auto& contacts = engine.recorded_contacts();
    REQUIRE(contacts.size() == static_cast<std::size_t>(n));
    for (const core::ContactForce& c : contacts) {
      // Contact below grain k (counted from the bottom) carries the n - k + 1 grains above it.
      const double z = std::max(p.position[c.i].z, p.position[c.j].z);
      const int above = n - static_cast<int>(std::lround(z / d)) + 1;
      const double force = std::abs(c.force.z);  // r_n / h [N]
      INFO("column of " << n << ", contact below grain at z = " << z / d << " d");
      CHECK(force == Approx(above * mass() * g).epsilon(1e-9));
      CHECK(std::abs(c.force.x) + std::abs(c.force.y) < 1e-12 * force);
    }
    for (std::size_t i = 0; i < p.size(); ++i) CHECK(norm(p.velocity[i]) < 1e-12);
    // At rest: positions unchanged (the column neither sinks nor lifts).
    for (std::size_t i = 0; i < p.size(); ++i) CHECK(std::abs(p.position[i].z - std::round(p.position[i].z / d) * d) < 1e-15);
  }
}

TEST_CASE("A block of grains on an incline sticks below tan(alpha) = mu_p and slides at g (sin - mu cos) above",
          "[core][contact_dynamics]") {
  // The incline is a plane (the top of a frozen sphere of radius 100 m, whose slope turns by
  // 1e-6 rad over the slide) with gravity tilted by alpha; the block is a column of three
  // grains whose spins are locked (infinite inertia), so that it slides rather than rolls.
  const double mu = 0.4, h = 1e-4, big = 100.0;
  const int steps = 100;
  for (double alpha_deg : {10.0, 20.0, 21.0, 25.0, 35.0}) {
    const double alpha = alpha_deg * std::numbers::pi / 180.0;
    core::Box box({-101.0, -101.0, -101.0}, {101.0, 101.0, 0.1}, {false, false, false});
    core::Particles p;
    p.freeze(p.add({0, 0, -big}, big, rho));
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = p.add({0, 0, (k + 0.5) * d}, 0.5 * d, rho);
      p.inv_inertia[i] = 0.0;
    }
    core::ContactDynamicsEngine engine(p, box, coulomb(mu, 0.0, h),
                                       options(h, {g * std::sin(alpha), 0, -g * std::cos(alpha)}));
    for (int s = 0; s < steps; ++s) engine.step();
    const double expected = std::max(0.0, g * (std::sin(alpha) - mu * std::cos(alpha))) * steps * h;
    INFO("alpha = " << alpha_deg << " deg, tan(alpha) = " << std::tan(alpha) << ", mu_p = " << mu);
    for (std::uint32_t id = 1; id < p.size(); ++id) {
      const std::size_t i = slot(p, id);
      if (expected == 0.0) CHECK(std::abs(p.velocity[i].x) < 1e-12);
      else CHECK(p.velocity[i].x == Approx(expected).epsilon(5e-5));  // the plane turns by x/R: 1e-6 rad, 1e-5 of a
      CHECK(std::abs(p.velocity[i].z) < 1e-5 * std::max(expected, 1e-3));
    }
  }
}

TEST_CASE("Binary impacts: restitution and the sticking or Coulomb outcome equal Walton's rule with beta0 = 0",
          "[core][contact_dynamics][walton]") {
  const double h = 1e-5, e = 0.6, mu = 0.3;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  contact::RoughCollision walton({.restitution = e, .tangential_restitution = 0.0, .tc_model = false},
                                 contact::CoulombFriction(mu));
  int sliding = 0, sticking = 0;
  for (int trial = 0; trial < 200; ++trial) {
    core::Box box({-4 * d, -4 * d, -4 * d}, {4 * d, 4 * d, 4 * d}, {true, true, true});
    core::Particles p;
    Vec3 n{u(rng), u(rng), u(rng)};
    n = (1.0 / norm(n)) * n;
    const double ri = 0.5 * d * (1.0 + 0.3 * u(rng)), rj = 0.5 * d * (1.0 + 0.3 * u(rng));
    const Vec3 vi{u(rng), u(rng), u(rng)}, wi{u(rng) * 2e3, u(rng) * 2e3, u(rng) * 2e3};
    Vec3 vj{u(rng), u(rng), u(rng)};
    const Vec3 wj{u(rng) * 2e3, u(rng) * 2e3, u(rng) * 2e3};
    // Make them approach along n (i above j): g.n < 0.
    const double gn = dot(vi - vj, n);
    if (gn > -0.05) vj += (gn + 0.05 + 0.5 * std::abs(u(rng))) * n;
    const bool frozen_j = trial % 4 == 3;  // grain against a plate grain
    p.add((ri + rj) * n, ri, rho, vi, wi);
    const std::size_t j = p.add({0, 0, 0}, rj, rho, vj, wj);
    if (frozen_j) p.freeze(j), p.velocity[j] = vj, p.angular_velocity[j] = {};

    core::ImpactInput in;
    in.normal = n;
    in.contact_velocity = p.velocity[0] - p.velocity[1] -
                          cross(ri * p.angular_velocity[0] + rj * p.angular_velocity[1], n);
    in.inv_mass_i = p.inv_mass[0];
    in.inv_mass_j = p.inv_mass[1];
    in.inv_inertia_i = p.inv_inertia[0];
    in.inv_inertia_j = p.inv_inertia[1];
    in.radius_i = ri;
    in.radius_j = rj;
    in.since_last_i = in.since_last_j = 1.0;
    const core::ImpactOutcome w = walton.resolve(in);
    const Vec3 vi_w = p.velocity[0] + p.inv_mass[0] * w.impulse;
    const Vec3 wi_w = p.angular_velocity[0] - (ri * p.inv_inertia[0]) * cross(n, w.impulse);
    const Vec3 vj_w = p.velocity[1] - p.inv_mass[1] * w.impulse;

    const std::uint32_t id_i = p.id[0], id_j = p.id[1];
    core::ContactDynamicsEngine engine(p, box, coulomb(mu, e, h), options(h));
    engine.step();
    const std::size_t si = slot(p, id_i), sj = slot(p, id_j);
    (w.sliding ? sliding : sticking)++;
    INFO("trial " << trial << (w.sliding ? " (sliding)" : " (sticking)"));
    const double scale = norm(in.contact_velocity);
    CHECK(norm(p.velocity[si] - vi_w) < 1e-10 * scale);
    CHECK(norm(p.velocity[sj] - vj_w) < 1e-10 * scale);
    CHECK(norm(p.angular_velocity[si] - wi_w) * ri < 1e-10 * scale);
  }
  CHECK(sliding > 20);
  CHECK(sticking > 20);
}

TEST_CASE("A grain hitting a touching pair meets both as one mass: Newton's law at the new contact, the old one plastic",
          "[core][contact_dynamics][impacts]") {
  // Grain A at v onto B and C, touching along x, head-on. The step's problem holds both
  // contacts at once: A-B is an impact (floor -e u_n^-), B-C persists at u_n^- = 0 (floor 0),
  // so B and C leave together and A meets a mass 2m: v_A = (1 - 2e) v / 3, v_B = v_C = (1 + e) v / 3.
  // (A sequence of binary impacts, the soft grains' limit in a chain, would stop A and B and
  // send C off at v for e = 1, Newton's cradle; in the dense flows of docs/contact_dynamics.md
  // that choice changed nothing resolved.)
  const double h = 1e-6, v = 1.0;
  for (double e : {1.0, 0.5, 0.0}) {
    INFO("e = " << e);
    core::Box box({-4 * d, -4 * d, -4 * d}, {4 * d, 4 * d, 4 * d}, {true, true, true});
    core::Particles p;
    p.add({-d, 0, 0}, 0.5 * d, rho, {v, 0, 0});
    p.add({0, 0, 0}, 0.5 * d, rho);
    p.add({d, 0, 0}, 0.5 * d, rho);
    auto o = options(h);
    o.tolerance = 1e-12;
    core::ContactDynamicsEngine engine(p, box, coulomb(0.5, e, h), o);
    engine.step();
    const double a = p.velocity[slot(p, 0)].x, b = p.velocity[slot(p, 1)].x, c = p.velocity[slot(p, 2)].x;
    CHECK(a + b + c == Approx(v).epsilon(1e-12));
    CHECK(a == Approx((1.0 - 2.0 * e) * v / 3.0).margin(1e-10));
    CHECK(b == Approx((1.0 + e) * v / 3.0).margin(1e-10));
    CHECK(c == Approx((1.0 + e) * v / 3.0).margin(1e-10));
  }
}

TEST_CASE("Contact dynamics conserves momentum and angular momentum of colliding free grains",
          "[core][contact_dynamics]") {
  // A cloud contracting towards its centre in an open box: many collisions, no boundary.
  const core::Box box({-20 * d, -20 * d, -20 * d}, {20 * d, 20 * d, 20 * d}, {false, false, false});
  const core::Box seed_box({-3 * d, -3 * d, -3 * d}, {3 * d, 3 * d, 3 * d}, {false, false, false});
  core::Particles p = testing::random_cloud(seed_box, 100, 3, false);
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] -= 0.3 / d * p.position[i];
  // theta = 1: q+ = q- + h v+, so that each contact's impulse pair, at arms summing to the
  // centres' distance, changes sum x m v + I w by nothing (the midpoint rule adds h m v- x v+ / 2).
  const double h = 2e-5;
  auto o = options(h);
  o.theta = 1.0;
  o.tolerance = 1e-10;  // sliding contacts meet only at round-off (1e-13 stalls)
  core::ContactDynamicsEngine engine(p, box, coulomb(0.5, 0.3, h), o);
  const Vec3 l0 = p.linear_momentum();
  const Vec3 a0 = p.angular_momentum({0.0, 0.0, 0.0});
  const double e0 = p.kinetic_energy();
  std::size_t contacts = 0;
  for (int s = 0; s < 400; ++s) engine.step(), contacts += engine.stats().contacts;
  const double scale = mass() * 1.0 * 100;  // [kg m/s]
  CHECK(norm(p.linear_momentum() - l0) < 1e-13 * scale);
  CHECK(norm(p.angular_momentum({0.0, 0.0, 0.0}) - a0) < 1e-13 * scale * 3 * d);
  CHECK(p.kinetic_energy() < e0);  // inelastic, frictional: only dissipation
  CHECK(contacts > 1000);
}

TEST_CASE("Contact dynamics gives the same grains bit for bit on one and two threads",
          "[core][contact_dynamics][threads]") {
  const core::Box box({0, 0, 0}, {6 * d, 6 * d, 12 * d}, {true, true, false});
  const core::Particles start = testing::random_cloud(box, 36 + 250, 5, true);
  std::vector<core::Particles> out;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    core::Particles p = start;
    const double h = 1e-4;
    auto o = options(h, {0, 0, -g});
    o.tolerance = 1e-6;
    o.max_overlap_fraction = 0.5;  // the cloud starts with 2% overlaps and 0.5 m/s impacts
    core::ContactDynamicsEngine engine(p, box, coulomb(0.5, 0.2, h), o);
    for (int s = 0; s < 300; ++s) engine.step();
    CHECK(engine.stats().interface_contacts > 0);
    CHECK(engine.stats().interface_contacts < engine.stats().contacts / 2);
    out.push_back(p);
  }
  omp_set_num_threads(omp_get_num_procs());
  REQUIRE(out[0].size() == out[1].size());
  for (std::size_t i = 0; i < out[0].size(); ++i) {
    CHECK(out[0].id[i] == out[1].id[i]);
    CHECK(out[0].position[i].x == out[1].position[i].x);
    CHECK(out[0].position[i].z == out[1].position[i].z);
    CHECK(out[0].angular_velocity[i].y == out[1].angular_velocity[i].y);
  }
}

TEST_CASE("The step law's jump is filled: a contact whose force keeps crossing F* bisects onto an intermediate mu",
          "[core][contact_dynamics][step]") {
  // The local solve of one contact, called as Gauss-Seidel calls it: its free velocity (so
  // its r_n) set by the other contacts. A force that crosses F* once keeps the law's value; a
  // force that keeps crossing halves the gain at each turn and mu converges inside [mu1, mu2].
  const double h = 1e-4, f_star = 1e-3, mu1 = 0.2, mu2 = 0.8, inv_w = 1e-6;  // [s], [N], [-], [kg]
  using Step = contact::NonSmoothContact<contact::StepFriction>;
  const Step law(contact::StepFriction(mu1, mu2, f_star), 0.0, h);
  const auto solve = [&](double force, Step::SweepState& s) {
    return law.solve(-force * h / inv_w, {1.0, 0.0, 0.0}, inv_w, inv_w, 0.0, s);  // sliding far beyond the cone
  };
  Step::SweepState once;
  for (const double force : {0.5 * f_star, 0.9 * f_star, 1.5 * f_star, 2.0 * f_star, 3.0 * f_star}) {
    const contact::LocalImpulse r = solve(force, once);
    CHECK(r.sliding);
    CHECK(norm(r.tangential) / r.normal == Approx(force < f_star ? mu1 : mu2).epsilon(1e-14));
  }
  CHECK(law.graph_distance(3.0 * f_star * h, once) == 0.0);
  Step::SweepState turning;
  double mu = 0.0;
  for (int sweep = 0; sweep < 60; ++sweep) {
    const double force = (sweep % 2 ? 1.0 + 1e-4 : 1.0 - 1e-4) * f_star;
    const contact::LocalImpulse r = solve(force, turning);
    mu = norm(r.tangential) / r.normal;
    CHECK(mu >= mu1);
    CHECK(mu <= mu2);
  }
  CHECK(turning.gain < 1e-15);
  CHECK(mu > mu1 + 0.1 * (mu2 - mu1));
  CHECK(mu < mu2 - 0.1 * (mu2 - mu1));
  // On the filled graph while the force sits at F* (within 1%), off it once the force leaves.
  CHECK(law.graph_distance(f_star * h, turning) == 0.0);
  CHECK(law.graph_distance(1.5 * f_star * h, turning) == Approx(mu2 - mu));
  CHECK(law.graph_distance(0.5 * f_star * h, turning) == Approx(mu - mu1));
  Step::reset(turning);
  CHECK(norm(solve(0.5 * f_star, turning).tangential) / (0.5 * f_star * h) == Approx(mu1).epsilon(1e-14));
}
