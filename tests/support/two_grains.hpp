#pragma once
// Two-grain collisions for contact-law tests: core/binary_collision.hpp with the material's
// density.
#include "contact/model_choice.hpp"
#include "core/binary_collision.hpp"

namespace granrheo::testing {

using core::CollisionResult;
using core::hertz_contact_time_exact;
using core::Vec3;

template <class Model>
CollisionResult collide(const Model& model, const contact::Material& mat, double d, Vec3 x0, Vec3 x1, Vec3 v0,
                        Vec3 v1, double dt, bool wall = false, Vec3 w0 = {}, Vec3 w1 = {}, bool wall_own_mass = false) {
  return core::collide(model, mat.density, d, x0, x1, v0, v1, dt, wall, w0, w1, wall_own_mass);
}

}  // namespace granrheo::testing
