#pragma once
// What a contact law sees of one overlapping pair, and what it returns. The engine fills
// PairInput only for pairs that overlap.
#include "core/vec3.hpp"

namespace granrheo::core {

struct PairInput {
  Vec3 normal;              ///< unit vector from j to i
  double distance;          ///< [m] centre distance |x_i - x_j|
  double overlap;           ///< [m] delta = R_i + R_j - distance > 0
  double radius_i, radius_j;  ///< [m]
  double effective_mass;    ///< [kg] m* (the free grain's mass against a frozen grain)
  Vec3 relative_velocity;   ///< [m/s] v_i - v_j (centre velocities at the half step)
  Vec3 omega_i, omega_j;    ///< [rad/s]
};

struct PairForce {
  Vec3 force;               ///< [N] on grain i (grain j gets -force)
  Vec3 torque_i, torque_j;  ///< [N m]
  double normal_force;      ///< [N] signed total normal force F_ne + F_nd
};

}  // namespace granrheo::core
