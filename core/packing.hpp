#pragma once
// Random dense packings: grains inserted at random, then grown in stages while their
// overlaps are removed geometrically (Gauss-Seidel pushes along the line of centres), so the
// result has no overlap above a tolerance. Reaches any phi below random close packing.
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granrheo::core {

struct PackingOptions {
  std::size_t count = 0;          ///< number of grains to insert
  double diameter = 1e-3;         ///< [m] mean diameter d
  double polydispersity = 0.0;    ///< [-] diameters uniform in d (1 +- polydispersity)
  double density = 2500.0;        ///< [kg/m^3]
  double overlap_tolerance = 1e-3;  ///< [-] largest overlap left, as a fraction of d
  std::uint64_t seed = 1;
};

/// Appends opt.count grains to p inside box (hard faces on non-periodic axes). Throws
/// InputError when the requested volume fraction is out of reach and SimulationError when
/// the relaxation does not converge.
void add_random_packing(Particles& p, const Box& box, const PackingOptions& opt);

/// Solid volume fraction of free (non-frozen) grains in the box (grains fully inside).
double volume_fraction(const Particles& p, const Box& box);

}  // namespace granrheo::core
