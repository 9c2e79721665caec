#pragma once
// Hard-sphere gases for event-driven tests and benchmarks: an fcc lattice of n^3 unit cells (4 n^3 grains of
// diameter 1 m, mass from density 6/pi kg/m^3, i.e. m = 1 kg) at volume fraction phi in a
// periodic cube, Maxwellian velocities at temperature kT = 1 J with zero total momentum.
#include <cmath>
#include <numbers>
#include <random>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granrheo::core {

struct HardSphereGas {
  Particles particles;
  Box box;
  double number_density = 0.0;  ///< [1/m^3]
};

inline HardSphereGas make_hard_sphere_gas(int n, double phi, std::uint64_t seed = 7) {
  HardSphereGas g;
  const double sigma = 1.0, density = 6.0 / std::numbers::pi;  // m = 1
  const int count = 4 * n * n * n;
  const double volume = count * std::numbers::pi / 6.0 / phi;
  const double side = std::cbrt(volume), a = side / n;
  g.box = Box({0, 0, 0}, {side, side, side}, {true, true, true});
  g.number_density = count / volume;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        for (const auto& b : basis)
          g.particles.add({(x + b[0] + 0.25) * a, (y + b[1] + 0.25) * a, (z + b[2] + 0.25) * a},
                          0.5 * sigma, density, {gauss(rng), gauss(rng), gauss(rng)});
  Vec3 mean{};
  for (const auto& v : g.particles.velocity) mean += v;
  mean = (1.0 / count) * mean;
  double ke = 0.0;
  for (auto& v : g.particles.velocity) {
    v -= mean;
    ke += 0.5 * norm2(v);
  }
  const double scale = std::sqrt(1.5 * (count - 1) / ke);  // kT = 2 KE / (3 (N - 1)) = 1
  for (auto& v : g.particles.velocity) v *= scale;
  return g;
}

/// [J] kT = 2 KE_translation / (3 (N - 1)) (free grains, total momentum zero).
inline double temperature(const Particles& p) {
  double ke = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) ke += 0.5 * p.mass[i] * norm2(p.velocity[i]);
  return 2.0 * ke / (3.0 * (static_cast<double>(p.size()) - 1.0));
}

/// Carnahan-Starling contact value of the pair correlation, g(sigma) = (1 - phi/2)/(1 - phi)^3.
inline double carnahan_starling_contact(double phi) {
  return (1.0 - 0.5 * phi) / std::pow(1.0 - phi, 3);
}

}  // namespace granrheo::core
