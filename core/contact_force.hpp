#pragma once
// One contact's force and branch vector, as the engines record them for stress tensors and
// contact snapshots (rheometer/observables.hpp): the soft engine's force loop and contact
// dynamics' mean force over a step, r / h.
#include <cstdint>

#include "core/vec3.hpp"

namespace granrheo::core {

/// One contact: force on grain i from grain j and the branch vector x_i - x_j (minimum image).
struct ContactForce {
  std::uint32_t i = 0, j = 0;  ///< particle indices at the time of the evaluation
  Vec3 branch;                 ///< [m]
  Vec3 force;                  ///< [N] total (normal + tangential) force on i
};

}  // namespace granrheo::core
