#pragma once
// Exact volume of a sphere inside a slab z1 <= z <= z2 (SPEC §4: volume fractions of the
// central region and of profile bins use it instead of counting centres).
#include <algorithm>
#include <numbers>

namespace granrheo::rheometer {

/// [m^3] volume of the sphere of radius r [m] centred at height zc [m] between z1 < z2 [m]:
/// the integral of pi (r^2 - u^2) du over u = z - zc in [max(z1 - zc, -r), min(z2 - zc, r)].
inline double sphere_slab_volume(double zc, double r, double z1, double z2) {
  const double a = std::max(z1 - zc, -r), b = std::min(z2 - zc, r);
  if (b <= a) return 0.0;
  auto primitive = [r](double u) { return r * r * u - u * u * u / 3.0; };
  return std::numbers::pi * (primitive(b) - primitive(a));
}

}  // namespace granrheo::rheometer
