#pragma once
// Hard-sphere test states: random non-overlapping polydisperse grains, smooth collision rules.
#include <random>

#include "contact/rough_collision.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace granrheo::testing {

/// Smooth (frictionless) hard-sphere collisions at normal restitution e; with `tc`, the TC
/// model at the Hertz contact time of grains of this effective modulus [Pa].
inline contact::RoughCollision smooth(double e, bool tc = false, double effective_modulus = 0.0) {
  return contact::RoughCollision({.restitution = e, .tangential_restitution = -1.0,
                                  .effective_modulus = effective_modulus, .tc_model = tc},
                                 contact::SmoothSurface{});
}

/// `count` random non-overlapping grains (diameters 0.8 to 1.2, density 1000) in a periodic
/// box by random sequential addition, the first `frozen` of them frozen and moving at 0.3
/// along x (plate-like grains).
inline core::Particles random_grains(const core::Box& box, int count, std::uint64_t seed, int frozen) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  core::Particles p;
  while (static_cast<int>(p.size()) < count) {
    const core::Vec3 x{box.length(0) * u(rng), box.length(1) * u(rng), box.length(2) * u(rng)};
    const double r = 0.5 * (0.8 + 0.4 * u(rng));
    bool free = true;
    for (std::size_t k = 0; k < p.size() && free; ++k)
      free = norm(box.minimum_image_any(x - p.position[k])) > r + p.radius[k];
    if (free) p.add(x, r, 1000.0, {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}, {u(rng), u(rng), u(rng)});
  }
  for (int k = 0; k < frozen; ++k) {
    p.freeze(static_cast<std::size_t>(k));
    p.velocity[static_cast<std::size_t>(k)] = {0.3, 0.0, 0.0};
  }
  return p;
}

/// Largest overlap (sum of radii minus distance, minimum image) over all pairs, in units of
/// the pair's contact distance; 0 if none overlaps.
inline double worst_overlap(const core::Particles& p, const core::Box& box) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double sigma = p.radius[i] + p.radius[j];
      worst = std::max(worst, (sigma - norm(box.minimum_image_any(p.position[i] - p.position[j]))) / sigma);
    }
  return worst;
}

}  // namespace granrheo::testing
