#pragma once
// A dense periodic random packing with random velocities, shared by engine tests.
#include <random>

#include "contact/model_choice.hpp"
#include "core/packing.hpp"

namespace granrheo::testing {

struct DenseBox {
  core::Particles particles;
  core::Box box;
  double dt = 0.0;
};

/// n grains of d = 1 mm at volume fraction phi, rms speed v [m/s], random spins w [rad/s].
inline DenseBox make_dense_box(std::size_t n, double phi, double v, double w,
                               std::uint64_t seed = 7, std::array<bool, 3> periodic = {true, true, true}) {
  const double d = 1e-3;
  const double side = std::cbrt(n * M_PI / 6.0 * d * d * d / phi);
  DenseBox b;
  b.box = core::Box({0, 0, 0}, {side, side, side}, periodic);
  core::add_random_packing(b.particles, b.box, {.count = n, .diameter = d, .seed = seed});
  std::mt19937_64 rng(seed + 11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    b.particles.velocity[i] = (v / std::sqrt(3.0)) * core::Vec3{g(rng), g(rng), g(rng)};
    b.particles.angular_velocity[i] = (w / std::sqrt(3.0)) * core::Vec3{g(rng), g(rng), g(rng)};
  }
  b.dt = contact::Material{}.time_step(0.5 * d);
  return b;
}

}  // namespace granrheo::testing
