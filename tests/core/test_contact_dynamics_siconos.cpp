// Siconos Numerics as the oracle of the contact-dynamics solver (SPEC §7b): the last step's
// frictional contact problem of a random packing, written as Siconos' FrictionContactProblem
// (u = W r + q per contact in (n, t1, t2), Coulomb cone, De Saxce's complementarity), solved
// by its fc3d NSGS, must give the impulses the engine found, and Siconos' own error measure of
// the engine's impulses must be below the tolerance both were solved to.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "apps/bench/siconos_nsgs.hpp"
#include "contact/nonsmooth_contact.hpp"
#include "core/contact_dynamics_engine.hpp"
#include "core/contact_problem.hpp"
#include "support/random_cloud.hpp"

using namespace granrheo;
using core::Vec3;

namespace {

constexpr double d = 1e-3;
using Coulomb = contact::NonSmoothContact<contact::CoulombFriction>;
using Engine = core::ContactDynamicsEngine<Coulomb>;

// [N s] H^T r on every free grain: the impulse and the moment of impulse over the radius
// (grain i gets R and -a_i n x R, grain j -R and -a_j n x R: contact_dynamics_engine.hpp's apply()).
std::vector<double> grain_impulses(const Engine& engine, const core::Particles& p, const std::vector<double>& r) {
  const auto& c = engine.last_contacts();
  std::vector<Vec3> j(p.size()), l(p.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::array<Vec3, 3> frame = core::contact_frame(c.normal[k]);
    const Vec3 rk = r[3 * k] * frame[0] + r[3 * k + 1] * frame[1] + r[3 * k + 2] * frame[2];
    const Vec3 moment = -1.0 * cross(c.normal[k], rk);
    j[c.i[k]] += rk, j[c.j[k]] -= rk;
    l[c.i[k]] += c.arm_i[k] * moment, l[c.j[k]] += c.arm_j[k] * moment;
  }
  std::vector<double> out;
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (p.frozen[g]) continue;
    for (int a = 0; a < 3; ++a) out.push_back(j[g][a]), out.push_back(l[g][a] / p.radius[g]);
  }
  return out;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

Engine make_engine(core::Particles& p, const core::Box& box, double h, const Vec3& gravity, double tolerance) {
  core::ContactDynamicsOptions o;
  o.time_step = h;
  o.skin = 0.2 * d;
  o.detection_distance = 1e-3 * d;
  o.tolerance = tolerance;
  o.max_iterations = 100000;
  o.body_acceleration = gravity;
  o.max_overlap_fraction = 0.5;  // the clouds start with 2% overlaps and 0.5 m/s impacts
  return Engine(p, box, Coulomb(contact::CoulombFriction(0.5), 0.3, h), o);
}

// The problem of the engine's last step and Siconos' NSGS solution of it.
struct Comparison {
  core::ContactProblem problem;
  bench::SiconosSolution siconos;
  double engine_error = 0.0;  // Siconos' relative error of the engine's impulses
  double bookkeeping = 0.0;   // max |u_engine - (W r + q)| / max |q|
};

Comparison solve_both(const Engine& engine, const core::Particles& p) {
  Comparison c;
  c.problem = core::step_contact_problem(engine, p);
  c.engine_error = bench::siconos_error(c.problem, c.problem.r);
  c.siconos = bench::siconos_nsgs(c.problem, {.tolerance = 1e-10});
  c.bookkeeping = max_difference(c.problem.velocities(c.problem.r), c.problem.u) / max_abs(c.problem.q);
  return c;
}

}  // namespace

TEST_CASE("Contact impulses of a step of impacts in a dense cloud equal Siconos' fc3d NSGS, contact by contact",
          "[core][contact_dynamics][siconos]") {
  // Grains at 0.5 m/s, 0.1 d per step: isolated collisions and short chains, each impulse unique.
  const core::Box box({0, 0, 0}, {8 * d, 8 * d, 8 * d}, {true, true, true});
  for (std::uint64_t seed : {1u, 2u}) {
    core::Particles p = testing::random_cloud(box, 400, seed, false);
    Engine engine = make_engine(p, box, 2e-4, {}, 1e-12);
    engine.step();
    const Comparison c = solve_both(engine, p);
    int active = 0;
    for (std::size_t k = 0; k < c.problem.r.size(); k += 3) active += c.problem.r[k] > 0.0;
    INFO("seed " << seed << ": " << c.problem.contacts << " contacts (" << active << " carrying), engine sweeps "
                 << engine.stats().last_sweeps << "; Siconos NSGS info " << c.siconos.info << " after "
                 << c.siconos.iterations << " iterations; Siconos' error of the engine's impulses " << c.engine_error);
    REQUIRE(active > 50);
    CHECK(c.siconos.info == 0);
    CHECK(c.bookkeeping < 1e-12);
    CHECK(c.engine_error < 1e-9);
    CHECK(max_difference(c.siconos.r, c.problem.r) < 1e-8 * max_abs(c.problem.r));
    // W as Siconos' sparse 3x3-block matrix (the benchmark's form): the same solution.
    const bench::SiconosSolution sparse =
        bench::siconos_nsgs(c.problem, {.tolerance = 1e-10, .storage = bench::SiconosStorage::sparse_block});
    CHECK(sparse.info == 0);
    CHECK(max_difference(sparse.r, c.problem.r) < 1e-8 * max_abs(c.problem.r));
  }
}

TEST_CASE("A settling packing: Siconos accepts the engine's impulses, and the impulses on every grain agree",
          "[core][contact_dynamics][siconos]") {
  // Grains resting on a square floor and on each other are hyperstatic: the contact impulses
  // are not unique (a null space of W, forces the rigid limit leaves undetermined), the
  // impulse on each grain, H^T r = M (v+ - v_free), is.
  const core::Box box({0, 0, 0}, {6 * d, 6 * d, 12 * d}, {true, true, false});
  const Vec3 gravity{0, 0, -9.81};
  core::Particles p = testing::random_cloud(box, 36 + 320, 11, true);
  const double tolerance = 1e-7;
  Engine engine = make_engine(p, box, 1e-4, gravity, tolerance);
  for (int s = 0; s < 200; ++s) engine.step();
  const Comparison c = solve_both(engine, p);
  const std::vector<double> mine = grain_impulses(engine, p, c.problem.r);
  const std::vector<double> theirs = grain_impulses(engine, p, c.siconos.r);
  INFO(c.problem.contacts << " contacts, engine sweeps " << engine.stats().last_sweeps << "; Siconos NSGS info "
                    << c.siconos.info << " after " << c.siconos.iterations << " iterations; Siconos' error of the engine's impulses "
                    << c.engine_error << "; grain impulses differ by " << max_difference(mine, theirs) / max_abs(mine)
                    << " of the largest; contact impulses by " << max_difference(c.siconos.r, c.problem.r) / max_abs(c.problem.r));
  REQUIRE(c.problem.contacts > 200);
  CHECK(c.siconos.info == 0);
  CHECK(c.bookkeeping < 1e-12);
  CHECK(c.engine_error < 10.0 * tolerance);
  CHECK(max_difference(mine, theirs) < 100.0 * tolerance * max_abs(mine));
}
