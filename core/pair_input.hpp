#pragma once
// What a contact law sees of one overlapping pair, and what it returns. The engine fills
// PairInput only for pairs that overlap. T is double, or a SIMD pack (one pair per lane).
#include "core/vec3.hpp"

namespace granrheo::core {

template <class T>
struct BasicPairInput {
  BasicVec3<T> normal;              ///< unit vector from j to i
  T distance;                       ///< [m] centre distance |x_i - x_j|
  T overlap;                        ///< [m] delta = R_i + R_j - distance > 0
  T radius_i, radius_j;             ///< [m]
  T effective_mass;                 ///< [kg] m* (the free grain's mass against a frozen grain)
  BasicVec3<T> relative_velocity;   ///< [m/s] v_i - v_j (centre velocities at the half step)
  BasicVec3<T> omega_i, omega_j;    ///< [rad/s]
};

template <class T>
struct BasicPairForce {
  BasicVec3<T> force;               ///< [N] on grain i (grain j gets -force)
  BasicVec3<T> torque_i, torque_j;  ///< [N m]
  T normal_force;                   ///< [N] signed total normal force F_ne + F_nd
};

using PairInput = BasicPairInput<double>;
using PairForce = BasicPairForce<double>;

}  // namespace granrheo::core
