#pragma once
// Two-grain collisions through the real engine: grains in a large non-periodic box, run at a
// given time step until they separate (contact-law tests, and the binary-collision errors
// against dt of `granrheo accuracy --knob dt`).
#include <algorithm>
#include <cmath>

#include "core/soft_sphere_engine.hpp"

namespace granrheo::core {

struct CollisionResult {
  double duration = 0.0;        ///< [s] contact time, exit crossing interpolated linearly
  double max_overlap = 0.0;     ///< [m]
  Particles final_state;        ///< after separation
  double normal_impulse = 0.0;      ///< [N s] integral of |F_n| on grain 0
  double tangential_impulse = 0.0;  ///< [N s] integral of |F_t| on grain 0
  double angular_momentum_drift = 0.0;  ///< max |L(t) - L(0)| / |L(0)| during the collision
  std::size_t steps = 0;        ///< time steps in contact
};

/// Two grains of diameter d [m] and density rho [kg/m^3] touching at t = 0 (grain 0 at the
/// origin side), velocities v0, v1; grain 1 frozen if `wall`. Runs the model at time step dt
/// until separation.
template <class Model>
CollisionResult collide(const Model& model, double density, double d, Vec3 x0, Vec3 x1, Vec3 v0, Vec3 v1,
                        double dt, bool wall = false, Vec3 w0 = {}, Vec3 w1 = {}, bool wall_own_mass = false) {
  Particles p;
  p.add(x0, 0.5 * d, density, v0, w0);
  p.add(x1, 0.5 * d, density, v1, w1);
  if (wall) p.freeze(1);
  const Box box({-50 * d, -50 * d, -50 * d}, {50 * d, 50 * d, 50 * d}, {false, false, false});
  SoftSphereEngine engine(p, box, model,
                          {.time_step = dt, .skin = 0.5 * d, .resort_every_builds = 0,
                           .max_overlap_fraction = 0.5, .max_step_fraction = 1.0,
                           .frozen_grain_own_mass = wall_own_mass});
  auto& q = engine.particles();
  auto overlap = [&]() { return d - norm(q.position[0] - q.position[1]); };
  const Vec3 L0 = q.angular_momentum({0, 0, 0});
  CollisionResult r;
  double t = 0.0, previous = overlap();
  bool touched = previous > 0.0;
  for (int step = 0; step < 10'000'000; ++step) {
    engine.step();
    t += dt;
    const double now = overlap();
    r.max_overlap = std::max(r.max_overlap, now);
    if (now > 0.0) {
      // Impulses as the velocity-Verlet kicks apply them: dt times each step's force.
      const Vec3 f = q.force[0];
      const Vec3 n = (1.0 / norm(q.position[0] - q.position[1])) * (q.position[0] - q.position[1]);
      const double fn = dot(f, n);
      r.normal_impulse += dt * std::abs(fn);
      r.tangential_impulse += dt * norm(f - fn * n);
      if (!wall) {
        const double dl = norm(q.angular_momentum({0, 0, 0}) - L0) / std::max(norm(L0), 1e-300);
        r.angular_momentum_drift = std::max(r.angular_momentum_drift, dl);
      }
      touched = true;
      ++r.steps;
    } else if (touched) {
      r.duration = (t - dt) + dt * previous / (previous - now);
      break;
    }
    previous = now;
  }
  r.final_state = q;
  return r;
}

/// Exact undamped Hertz contact time for impact speed v [m/s]:
/// t_c = (delta_max / v) * 2 * int_0^1 (1 - x^{5/2})^{-1/2} dx,
/// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5}.
inline double hertz_contact_time_exact(double m_eff, double r_eff, double e_star, double v) {
  const double delta_max = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
  const double p = 2.5;
  const double integral = std::tgamma(1.0 / p) * std::tgamma(0.5) / std::tgamma(1.0 / p + 0.5) / p;
  return 2.0 * integral * delta_max / v;
}

}  // namespace granrheo::core
