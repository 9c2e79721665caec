#pragma once
// What a sweep will cost before it runs: particle-steps per point from its scene (grains in
// the cell, shear steps for its strain at its rate and time step, compression), and CPU time
// from a throughput measured on this machine.
#include <cstddef>

#include "rheometer/scene.hpp"

namespace granrheo::apps {

struct PointEstimate {
  double grains = 0.0;         ///< free and plate grains
  double steps = 0.0;          ///< DEM steps, compression included
  double particle_steps() const { return grains * steps; }
};

/// `chained`: the point starts from a neighbour's state (no compression).
PointEstimate estimate_point(const rheometer::Scene& scene, bool chained);

/// [particle-steps per CPU second] of the soft engine on one thread, measured on a periodic
/// packing of 2,000 grains with the scene's material and friction law (about 0.3 s). A shear
/// cell runs at about this rate per thread (its plates and sampling cost little).
double measure_throughput(const rheometer::Scene& scene);

}  // namespace granrheo::apps
