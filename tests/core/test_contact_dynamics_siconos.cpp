// Siconos Numerics as the oracle of the contact-dynamics solver (SPEC §7b): the last step's
// frictional contact problem of a random packing, written as Siconos' FrictionContactProblem
// (u = W r + q per contact in (n, t1, t2), Coulomb cone, De Saxce's complementarity), solved
// by its fc3d NSGS, must give the impulses the engine found, and Siconos' own error measure of
// the engine's impulses must be below the tolerance both were solved to.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <siconos/numerics/FrictionContactProblem.h>
#include <siconos/numerics/Friction_cst.h>
#include <siconos/numerics/NonSmoothDrivers.h>
#include <siconos/numerics/NumericsMatrix.h>
#include <siconos/numerics/SolverOptions.h>
#include <siconos/numerics/fc3d_compute_error.h>

#include "contact/nonsmooth_contact.hpp"
#include "core/contact_dynamics_engine.hpp"
#include "support/random_cloud.hpp"

using namespace granrheo;
using core::Vec3;

namespace {

constexpr double d = 1e-3;
using Coulomb = contact::NonSmoothContact<contact::CoulombFriction>;
using Engine = core::ContactDynamicsEngine<Coulomb>;

// The engine's last problem in Siconos' form: W dense column-major (3 nc)^2, q, mu, and the
// engine's solution r in the same frames; built from the grains' masses, the contacts' normals
// and arms and the free velocities alone (not from the engine's solve).
struct Entry {  // one row of H on one grain: u_row = dv . v + dw . w
  std::size_t row;
  Vec3 dv, dw;
};
struct Problem {
  int nc = 0;
  std::vector<double> w, q, mu, r, u_engine;
  std::vector<std::vector<Entry>> by_grain;
};

Problem last_problem(const Engine& engine, const core::Particles& p, const Vec3& gravity, double mu) {
  const auto& c = engine.last_contacts();
  const std::vector<Vec3>& v_before = engine.velocity_before_step();
  const std::vector<Vec3>& w_before = engine.spin_before_step();
  const double h = engine.time_step();
  Problem out;
  out.nc = static_cast<int>(c.size());
  const std::size_t m = 3 * c.size();
  out.by_grain.resize(p.size());
  out.q.assign(m, 0.0);
  out.r.assign(m, 0.0);
  out.u_engine.assign(m, 0.0);
  out.mu.assign(c.size(), mu);
  for (std::size_t k = 0; k < c.size(); ++k) {
    // u = v_i - v_j + n x (a_i w_i + a_j w_j): e.u has e on v_i, -e on v_j, a (e x n) on w.
    const Vec3 n = c.normal[k];
    Vec3 t1 = cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
    t1 = (1.0 / norm(t1)) * t1;
    const Vec3 frame[3] = {n, t1, cross(n, t1)};
    const Vec3 rk = c.rn[k] * n + c.rt[k];
    for (int e = 0; e < 3; ++e) {
      const std::size_t row = 3 * k + static_cast<std::size_t>(e);
      const Vec3 en = cross(frame[e], n);
      out.by_grain[c.i[k]].push_back({row, frame[e], c.arm_i[k] * en});
      out.by_grain[c.j[k]].push_back({row, -1.0 * frame[e], c.arm_j[k] * en});
      out.r[row] = dot(rk, frame[e]);
      if (e == 0) out.q[row] -= c.floor[k];  // Siconos' u_n >= 0 is the engine's u_n >= floor
    }
  }
  for (std::size_t g = 0; g < p.size(); ++g) {
    const Vec3 v_free = v_before[g] + (p.frozen[g] ? Vec3{} : h * gravity);
    for (const Entry& x : out.by_grain[g]) {
      out.q[x.row] += dot(x.dv, v_free) + dot(x.dw, w_before[g]);
      out.u_engine[x.row] += dot(x.dv, p.velocity[g]) + dot(x.dw, p.angular_velocity[g]);
    }
  }
  for (std::size_t a = 0; a < m; a += 3) out.u_engine[a] -= c.floor[a / 3];
  // W = H M^-1 H^T over the free grains.
  out.w.assign(m * m, 0.0);
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (p.frozen[g]) continue;
    for (const Entry& x : out.by_grain[g])
      for (const Entry& y : out.by_grain[g])
        out.w[x.row + y.row * m] += p.inv_mass[g] * dot(x.dv, y.dv) + p.inv_inertia[g] * dot(x.dw, y.dw);
  }
  return out;
}

// [N s] H^T r on every free grain: the impulse and the moment of impulse over the radius.
std::vector<double> grain_impulses(const Problem& pr, const core::Particles& p, const std::vector<double>& r) {
  std::vector<double> out;
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (p.frozen[g]) continue;
    Vec3 j{}, l{};
    for (const Entry& x : pr.by_grain[g]) j += r[x.row] * x.dv, l += r[x.row] * x.dw;
    for (int a = 0; a < 3; ++a) out.push_back(j[a]), out.push_back(l[a] / p.radius[g]);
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

FrictionContactProblem* siconos_problem(const Problem& pr) {
  const int m = 3 * pr.nc;
  NumericsMatrix* w = NM_create(NM_DENSE, m, m);
  std::memcpy(w->matrix0, pr.w.data(), sizeof(double) * pr.w.size());
  auto* q = static_cast<double*>(std::malloc(sizeof(double) * m));
  auto* mu = static_cast<double*>(std::malloc(sizeof(double) * pr.nc));
  std::memcpy(q, pr.q.data(), sizeof(double) * m);
  std::memcpy(mu, pr.mu.data(), sizeof(double) * pr.nc);
  return frictionContactProblem_new_with_data(3, pr.nc, w, q, mu);  // owns w, q, mu
}

struct Solved {
  std::vector<double> r, u;  // impulses and velocities
  int info = -1, iterations = 0;
  double error = 0.0;
};

Solved siconos_nsgs(const Problem& pr, double tolerance) {
  FrictionContactProblem* problem = siconos_problem(pr);
  SolverOptions* opt = solver_options_create(SICONOS_FRICTION_3D_NSGS);
  opt->iparam[SICONOS_IPARAM_MAX_ITER] = 200000;
  opt->dparam[SICONOS_DPARAM_TOL] = tolerance;
  opt->iparam[SICONOS_FRICTION_3D_IPARAM_ERROR_EVALUATION] = SICONOS_FRICTION_3D_NSGS_ERROR_EVALUATION_FULL;
  Solved s;
  s.r.assign(pr.r.size(), 0.0);
  s.u.assign(pr.r.size(), 0.0);
  s.info = fc3d_driver(problem, s.r.data(), s.u.data(), opt);
  s.iterations = opt->iparam[SICONOS_IPARAM_ITER_DONE];
  s.error = opt->dparam[SICONOS_DPARAM_RESIDU];
  solver_options_delete(opt);
  frictionContactProblem_free(problem);
  return s;
}

// Siconos' relative natural-map error of the engine's impulses.
double siconos_error_of(const Problem& pr) {
  FrictionContactProblem* problem = siconos_problem(pr);
  std::vector<double> r = pr.r, u(pr.r.size(), 0.0);
  double norm_q = 0.0;
  for (double x : pr.q) norm_q += x * x;
  double error = 0.0;
  fc3d_compute_error(problem, r.data(), u.data(), 1e-300, nullptr, std::sqrt(norm_q), &error);
  frictionContactProblem_free(problem);
  return error;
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
  Problem problem;
  Solved siconos;
  double engine_error = 0.0;  // Siconos' relative error of the engine's impulses
  double bookkeeping = 0.0;   // max |u_engine - (W r + q)| / max |q|
};

Comparison solve_both(const Engine& engine, const core::Particles& p, const Vec3& gravity) {
  Comparison c;
  c.problem = last_problem(engine, p, gravity, 0.5);
  c.engine_error = siconos_error_of(c.problem);
  c.siconos = siconos_nsgs(c.problem, 1e-10);
  const std::size_t m = c.problem.r.size();
  std::vector<double> wr(m, 0.0);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) wr[a] += c.problem.w[a + b * m] * c.problem.r[b];
  for (std::size_t a = 0; a < m; ++a) wr[a] += c.problem.q[a];
  c.bookkeeping = max_difference(wr, c.problem.u_engine) / max_abs(c.problem.q);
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
    const Comparison c = solve_both(engine, p, {});
    int active = 0;
    for (std::size_t k = 0; k < c.problem.r.size(); k += 3) active += c.problem.r[k] > 0.0;
    INFO("seed " << seed << ": " << c.problem.nc << " contacts (" << active << " carrying), engine sweeps "
                 << engine.stats().last_sweeps << "; Siconos NSGS info " << c.siconos.info << " after "
                 << c.siconos.iterations << " iterations; Siconos' error of the engine's impulses " << c.engine_error);
    REQUIRE(active > 50);
    CHECK(c.siconos.info == 0);
    CHECK(c.bookkeeping < 1e-12);
    CHECK(c.engine_error < 1e-9);
    CHECK(max_difference(c.siconos.r, c.problem.r) < 1e-8 * max_abs(c.problem.r));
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
  const Comparison c = solve_both(engine, p, gravity);
  const std::vector<double> mine = grain_impulses(c.problem, p, c.problem.r);
  const std::vector<double> theirs = grain_impulses(c.problem, p, c.siconos.r);
  INFO(c.problem.nc << " contacts, engine sweeps " << engine.stats().last_sweeps << "; Siconos NSGS info "
                    << c.siconos.info << " after " << c.siconos.iterations << " iterations; Siconos' error of the engine's impulses "
                    << c.engine_error << "; grain impulses differ by " << max_difference(mine, theirs) / max_abs(mine)
                    << " of the largest; contact impulses by " << max_difference(c.siconos.r, c.problem.r) / max_abs(c.problem.r));
  REQUIRE(c.problem.nc > 200);
  CHECK(c.siconos.info == 0);
  CHECK(c.bookkeeping < 1e-12);
  CHECK(c.engine_error < 10.0 * tolerance);
  CHECK(max_difference(mine, theirs) < 100.0 * tolerance * max_abs(mine));
}
