#pragma once
// The rigid-limit contact strategy as the event-driven engine sees it: given two touching
// spheres about to collide, the impulse of the instantaneous collision (SPEC §7). The laws
// live in contact/ (contact/rough_collision.hpp); one virtual call per collision.
#include "core/vec3.hpp"

namespace granrheo::core {

/// Two spheres at contact, i above j along `normal`.
struct ImpactInput {
  Vec3 normal;                      ///< [-] unit vector from the centre of j to that of i
  Vec3 contact_velocity;            ///< [m/s] g = v_i - v_j - (R_i w_i + R_j w_j) x n, g.n < 0
  double inv_mass_i = 0.0, inv_mass_j = 0.0;        ///< [1/kg], 0 for frozen grains
  double inv_inertia_i = 0.0, inv_inertia_j = 0.0;  ///< [1/(kg m^2)]
  double radius_i = 0.0, radius_j = 0.0;            ///< [m]
  /// [s] time since the previous collision of i and of j (infinite if none): the TC model
  /// makes a collision elastic when either is shorter than the contact duration.
  double since_last_i = 0.0, since_last_j = 0.0;
};

/// What the collision does: the impulse on i (minus it on j) at the contact point.
struct ImpactOutcome {
  Vec3 impulse;                 ///< [N s] J on grain i; J.n >= 0
  double normal_impulse = 0.0;  ///< [N s] J_n
  double contact_time = 0.0;    ///< [s] duration the soft model would take (Hertz), 0 if none
  double friction_coefficient = 0.0;  ///< [-] mu_p used (at the mean force J_n / t_c)
  bool sliding = false;         ///< the Coulomb limit bounded the tangential impulse
  bool elastic = false;         ///< made elastic by the TC model
};

class CollisionRule {
 public:
  virtual ~CollisionRule() = default;
  virtual ImpactOutcome resolve(const ImpactInput& in) const = 0;
  /// False for smooth spheres: the engine then skips spins and tangential velocities.
  virtual bool rotates() const = 0;
};

}  // namespace granrheo::core
