#pragma once
// The time step's error on one binary collision (docs/accuracy.md): restitution and contact
// time of a head-on collision of two grains of the scene's material, against the converged
// values (dt = t_R / 1000), for each dt / t_R; the cost is the number of steps in contact.
#include <string>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::apps {

struct CollisionError {
  double dt_fraction = 0.0;       ///< [-] dt / t_R
  double steps_in_contact = 0.0;  ///< the cost of resolving one collision
  double restitution = 0.0;       ///< [-] measured
  double restitution_error = 0.0; ///< [-] (measured - converged) / converged
  double contact_time_error = 0.0;  ///< [-] (measured - converged) / converged
  double cpu_seconds = 0.0;       ///< of this collision
};

/// [m/s] the impact speed of the scene's flow: gamma_dot d (at least 1e-3 m/s).
double collision_impact_speed(const rheometer::Scene& scene);

/// At collision_impact_speed(scene).
std::vector<CollisionError> collision_errors(const rheometer::Scene& scene, const std::vector<double>& dt_fractions);

void write_collision_csv(const std::string& path, const std::vector<CollisionError>& rows, double impact_speed);

}  // namespace granrheo::apps
