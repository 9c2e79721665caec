// Walton's rough-sphere rule (SPEC §7): momentum and angular momentum conserved to round-off,
// energy loss and post-collision spin equal to the closed form when sticking and when
// sliding, the TC model, and mu_p at the mean Hertz force.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "contact/restitution.hpp"
#include "contact/rough_collision.hpp"
#include "core/errors.hpp"

using namespace granrheo;
using namespace granrheo::contact;
using core::Vec3;

namespace {

struct Grain {
  Vec3 x, v, w;
  double r, m, inertia;
};

Grain grain(double r, double density, Vec3 x, Vec3 v, Vec3 w) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return {x, v, w, r, m, 0.4 * m * r * r};
}

core::ImpactInput input(const Grain& a, const Grain& b, bool wall = false) {
  core::ImpactInput in;
  in.normal = (1.0 / norm(a.x - b.x)) * (a.x - b.x);
  in.contact_velocity = a.v - b.v - cross(a.r * a.w + b.r * b.w, in.normal);
  in.inv_mass_i = 1.0 / a.m;
  in.inv_mass_j = wall ? 0.0 : 1.0 / b.m;
  in.inv_inertia_i = 1.0 / a.inertia;
  in.inv_inertia_j = wall ? 0.0 : 1.0 / b.inertia;
  in.radius_i = a.r;
  in.radius_j = b.r;
  in.since_last_i = in.since_last_j = 1e30;
  return in;
}

// Applies the impulse as the engine does.
void apply(Grain& a, Grain& b, const core::ImpactInput& in, const Vec3& J) {
  a.v += in.inv_mass_i * J;
  b.v -= in.inv_mass_j * J;
  const Vec3 nxj = cross(in.normal, J);
  a.w -= (a.r * in.inv_inertia_i) * nxj;
  b.w -= (b.r * in.inv_inertia_j) * nxj;
}

double energy(const Grain& g) { return 0.5 * g.m * norm2(g.v) + 0.5 * g.inertia * norm2(g.w); }
Vec3 angular_momentum(const Grain& g) { return g.m * cross(g.x, g.v) + g.inertia * g.w; }

}  // namespace

TEST_CASE("Walton's rule conserves momentum and angular momentum and loses the closed-form "
          "energy, sticking and sliding",
          "[contact][rigid][walton]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double e = 0.6, beta0 = 0.35, mu = 0.3;
  const RoughCollision rule({.restitution = e, .tangential_restitution = beta0}, CoulombFriction(mu));
  int sticking = 0, sliding = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double ra = 0.5e-3 * (1.0 + 0.3 * u(rng)), rb = 0.5e-3 * (1.0 + 0.3 * u(rng));
    Vec3 n{u(rng), u(rng), u(rng)};
    n = (1.0 / norm(n)) * n;
    const Vec3 xb{u(rng) * 1e-3, u(rng) * 1e-3, u(rng) * 1e-3};
    Grain b = grain(rb, 2500.0, xb, {u(rng), u(rng), u(rng)}, {1e3 * u(rng), 1e3 * u(rng), 1e3 * u(rng)});
    Grain a = grain(ra, 2500.0, xb + (ra + rb) * n, {u(rng), u(rng), u(rng)},
                    {1e3 * u(rng), 1e3 * u(rng), 1e3 * u(rng)});
    core::ImpactInput in = input(a, b);
    const double gn = dot(in.contact_velocity, n);
    if (gn >= 0.0) continue;  // separating: no collision
    const Vec3 gt = in.contact_velocity - gn * n;
    const Vec3 p0 = a.m * a.v + b.m * b.v, l0 = angular_momentum(a) + angular_momentum(b);
    const double e0 = energy(a) + energy(b);
    const core::ImpactOutcome out = rule.resolve(in);
    apply(a, b, in, out.impulse);
    const Vec3 g1 = a.v - b.v - cross(a.r * a.w + b.r * b.w, n);
    const double mstar = 1.0 / (in.inv_mass_i + in.inv_mass_j);
    const double mt = 1.0 / (1.0 / mstar + 2.5 / a.m + 2.5 / b.m);  // R^2/I = 5/(2m)
    const double jn = mstar * (1.0 + e) * (-gn);
    // Energy: dE = J_n g_n + J_n^2/(2 m*) + J_t . g_t + |J_t|^2/(2 m_t).
    const Vec3 jt = out.impulse - dot(out.impulse, n) * n;
    const double loss_closed = -(jn * gn + jn * jn / (2 * mstar) + dot(jt, gt) + norm2(jt) / (2 * mt));
    const double scale = e0;
    INFO("trial " << trial << ", sliding " << out.sliding);
    CHECK(norm(a.m * a.v + b.m * b.v - p0) < 1e-14 * (a.m + b.m));
    CHECK(norm(angular_momentum(a) + angular_momentum(b) - l0) < 1e-13 * (norm(l0) + 1e-3 * (a.m + b.m)));
    CHECK(e0 - energy(a) - energy(b) == Approx(loss_closed).margin(1e-12 * scale));
    CHECK(dot(g1, n) == Approx(-e * gn).margin(1e-12));
    CHECK(dot(out.impulse, n) == Approx(jn).epsilon(1e-12));
    if (!out.sliding) {
      ++sticking;
      // Sticking: g_t' = -beta0 g_t; loss (1-e^2) m* g_n^2/2 + (1-beta0^2) m_t |g_t|^2/2.
      const Vec3 g1t = g1 - dot(g1, n) * n;
      CHECK(norm(g1t + beta0 * gt) < 1e-10 * (norm(gt) + 1e-12));
      CHECK(loss_closed == Approx(0.5 * (1 - e * e) * mstar * gn * gn + 0.5 * (1 - beta0 * beta0) * mt * norm2(gt)).epsilon(1e-9));
      CHECK(norm(jt) <= mu * jn * (1 + 1e-12));
    } else {
      ++sliding;
      // Sliding: |J_t| = mu J_n against g_t; spin changes by -R (n x J_t) / I.
      CHECK(norm(jt) == Approx(mu * jn).epsilon(1e-12));
      CHECK(norm(cross(jt, gt)) < 1e-10 * norm(jt) * norm(gt));
      CHECK(dot(jt, gt) < 0.0);
      CHECK(mu * jn < (1.0 + beta0) * mt * norm(gt));
    }
  }
  CHECK(sticking > 100);
  CHECK(sliding > 100);
}

TEST_CASE("Walton's rule against a frozen grain (a plate) and the TC model", "[contact][rigid][walton]") {
  const RoughCollision rule({.restitution = 0.2, .tangential_restitution = 0.0,
                             .effective_modulus = 1e7, .tc_model = true},
                            CoulombFriction(0.5));
  Grain wall = grain(0.5e-3, 2500, {0, 0, 0}, {}, {});
  Grain a = grain(0.5e-3, 2500, {0, 0, 1e-3}, {0.1, 0.0, -1.0}, {});
  core::ImpactInput in = input(a, wall, true);
  const core::ImpactOutcome out = rule.resolve(in);
  CHECK(out.impulse.z == Approx(1.2 * a.m).epsilon(1e-12));  // wall: m* = m
  CHECK(out.contact_time > 0.0);
  CHECK_FALSE(out.elastic);
  // Sticking (0.1 < mu (1+e) (7/2) 1.0): g_t' = 0 (beta0 = 0): v_x' = (5/7) v_x.
  apply(a, wall, in, out.impulse);
  CHECK(a.v.x - a.r * a.w.y == Approx(0.0).margin(1e-12));
  CHECK(a.v.x == Approx(0.1 * 5.0 / 7.0).epsilon(1e-12));
  CHECK(wall.v.x == 0.0);
  // Within t_c of the previous collision: elastic and smooth.
  in.since_last_i = 0.5 * out.contact_time;
  const core::ImpactOutcome tc = rule.resolve(in);
  CHECK(tc.elastic);
  CHECK(tc.normal_impulse == Approx(2.0 * a.m).epsilon(1e-12));
  CHECK(norm(tc.impulse - tc.normal_impulse * in.normal) < 1e-15);
}

TEST_CASE("Rigid-limit tanh law: mu_p at the mean force J_n / t_c of the Hertz collision",
          "[contact][rigid][friction]") {
  Material m;
  FrictionSpec f{.law = "tanh", .mu1 = 0.2, .mu2 = 0.7, .critical_force = 0.05, .transition_width_ratio = 0.1};
  const RoughCollision rule = make_rough_collision(m, f, {.tc_model = false});
  Grain b = grain(0.5e-3, 2500, {0, 0, 0}, {}, {});
  for (double v : {0.01, 0.1, 1.0, 10.0}) {
    Grain a = grain(0.5e-3, 2500, {1e-3, 0, 0}, {-v, 5 * v, 0}, {});
    const core::ImpactInput in = input(a, b);
    const core::ImpactOutcome out = rule.resolve(in);
    const double fn = out.normal_impulse / out.contact_time;
    INFO("v = " << v << ": mean force " << fn << " N");
    CHECK(out.friction_coefficient == Approx(TanhFriction(0.2, 0.7, 0.05, 0.005).mu(fn)).epsilon(1e-12));
    CHECK(out.sliding);
    // Sliding transfers mu_p kappa(e) J_n, the soft bound's impulse (engine.sliding_impulse = "soft").
    CHECK(norm(out.impulse - out.normal_impulse * in.normal) ==
          Approx(out.friction_coefficient * coulomb_budget_factor(m.restitution) * out.normal_impulse).epsilon(1e-12));
  }
  // Low speed: Coulomb mu1, high speed mu2.
  Grain slow = grain(0.5e-3, 2500, {1e-3, 0, 0}, {-1e-3, 5e-3, 0}, {});
  Grain fast = grain(0.5e-3, 2500, {1e-3, 0, 0}, {-30, 150, 0}, {});
  CHECK(rule.resolve(input(slow, b)).friction_coefficient == Approx(0.2).margin(1e-6));
  CHECK(rule.resolve(input(fast, b)).friction_coefficient == Approx(0.7).margin(1e-6));
  // A force-dependent law needs a stiffness.
  CHECK_THROWS_AS(RoughCollision({.effective_modulus = 0.0}, StepFriction(0.2, 0.7, 1.0)), InputError);
  CHECK_THROWS_AS(RoughCollision({.restitution = 1.5}, CoulombFriction(0.5)), InputError);
}

TEST_CASE("Soft Coulomb impulse kappa(e) and frictional TC collisions", "[contact][rigid]") {
  // kappa(e) = integral |F_ne + F_nd| dt / J_n of the head-on Hertz-Tsuji collision: 1 without
  // damping, above 1 as the damped force turns attractive at the end (an independent RK4
  // integration of x'' = -x^{3/2} - alpha x^{1/4} x' at step 1e-5 gives 1.20810 at e = 0.2,
  // 1.06704 at 0.5, 1.00213 at 0.9).
  CHECK(coulomb_budget_factor(1.0) == 1.0);
  CHECK(coulomb_budget_factor(0.2) == Approx(1.20810).epsilon(2e-5));
  CHECK(coulomb_budget_factor(0.5) == Approx(1.06704).epsilon(2e-5));
  CHECK(coulomb_budget_factor(0.9) == Approx(1.00213).epsilon(2e-5));
  // A TC-elastic collision (within t_c of the previous one) keeps Walton's tangential
  // impulse with kappa = 1 (e = 1), or none when smooth.
  Material m;
  const FrictionSpec f{.law = "coulomb", .mu = 0.5};
  Grain a = grain(0.5e-3, 2500, {1e-3, 0, 0}, {-0.1, 0.5, 0}, {}), b = grain(0.5e-3, 2500, {0, 0, 0}, {}, {});
  core::ImpactInput in = input(a, b);
  const double tc = make_rough_collision(m, f, {}).resolve(in).contact_time;
  REQUIRE(tc > 0.0);
  in.since_last_i = 0.5 * tc;
  const core::ImpactOutcome rough = make_rough_collision(m, f, {}).resolve(in);
  const core::ImpactOutcome smooth = make_rough_collision(m, f, {.tc_keeps_friction = false}).resolve(in);
  REQUIRE(rough.elastic);
  REQUIRE(rough.sliding);
  CHECK(rough.normal_impulse == Approx(smooth.normal_impulse).epsilon(1e-15));
  CHECK(norm(rough.impulse - rough.normal_impulse * in.normal) == Approx(0.5 * rough.normal_impulse).epsilon(1e-12));
  CHECK(norm(smooth.impulse - smooth.normal_impulse * in.normal) < 1e-15 * smooth.normal_impulse);
  // Deep inside t_c (below tc_smooth_fraction = 1e-3 of it) frictional TC collisions are smooth.
  in.since_last_i = 0.5e-3 * tc;
  const core::ImpactOutcome deep = make_rough_collision(m, f, {}).resolve(in);
  CHECK(deep.elastic);
  CHECK(norm(deep.impulse - deep.normal_impulse * in.normal) < 1e-15 * deep.normal_impulse);
  // Outside t_c the same collision is inelastic and slides with mu_p kappa(0.2) J_n, or
  // mu_p J_n with Walton's original bound.
  in.since_last_i = 1e30;
  const core::ImpactOutcome soft = make_rough_collision(m, f, {}).resolve(in);
  const core::ImpactOutcome walton = make_rough_collision(m, f, {.soft_coulomb_budget = false}).resolve(in);
  CHECK(norm(soft.impulse - soft.normal_impulse * in.normal) ==
        Approx(0.5 * 1.20810 * soft.normal_impulse).epsilon(2e-5));
  CHECK(norm(walton.impulse - walton.normal_impulse * in.normal) == Approx(0.5 * walton.normal_impulse).epsilon(1e-12));
}
