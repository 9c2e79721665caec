#pragma once
// Grains of diameters d (1 +- 0.1), d = 1 mm, placed at random without large overlaps (at most
// 2% of the radii's sum) with random velocities of order 0.5 m/s; optionally above a floor of
// 6 x 6 frozen grains (the box then 6 d wide).
#include <cstdint>
#include <random>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granrheo::testing {

inline core::Particles random_cloud(const core::Box& box, int n, std::uint64_t seed, bool with_floor) {
  constexpr double d = 1e-3, rho = 2500.0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  core::Particles p;
  if (with_floor)
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) p.freeze(p.add({(a + 0.5) * d, (b + 0.5) * d, 0.5 * d}, 0.5 * d, rho));
  const double z0 = with_floor ? 1.2 * d : box.lo().z, dz = box.length(2) - (with_floor ? 2.0 * d : 0.0);
  while (static_cast<int>(p.size()) < n) {
    const core::Vec3 x{box.lo().x + u(rng) * box.length(0), box.lo().y + u(rng) * box.length(1), z0 + u(rng) * dz};
    const double r = 0.5 * d * (0.9 + 0.2 * u(rng));
    bool free_place = true;
    for (std::size_t k = 0; k < p.size() && free_place; ++k)
      free_place = norm(box.minimum_image_any(x - p.position[k])) >= 0.98 * (r + p.radius[k]);
    if (free_place) p.add(x, r, rho, {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}, {});
  }
  return p;
}

}  // namespace granrheo::testing
