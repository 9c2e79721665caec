#include "apps/sweep/sweep_estimate.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <random>

#include "contact/model_choice.hpp"
#include "core/packing.hpp"
#include "core/soft_sphere_engine.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {

PointEstimate estimate_point(const rheometer::Scene& s, bool chained) {
  using rheometer::DriveMode;
  using rheometer::RateControl;
  const double d = s.grains.diameter;
  const bool volume = s.drive.mode == DriveMode::volume;
  const double phi = volume ? s.drive.volume_fraction : s.cell.packing_fraction;
  const double grain_volume = M_PI / 6.0;  // [d^3]
  const double area = s.cell.lx_d * s.cell.ly_d;  // [d^2]
  // Layer and two plates cut from the packing, plus the square lattice behind each plate.
  const double grains = phi * area * (s.cell.height_d + 2.0 * s.cell.plate_thickness_d) / grain_volume + 2.0 * area;
  double rate = 0.0;  // [1/s]
  switch (s.drive.rate) {
    case RateControl::inertial_number:
      rate = s.drive.rate_value * std::sqrt(s.drive.pressure / s.grains.density) / d;
      break;
    case RateControl::shear_rate: rate = s.drive.rate_value; break;
    case RateControl::top_velocity: rate = s.drive.rate_value / (s.cell.height_d * d); break;
  }
  const double dt = rheometer::scene_time_step(s);
  // Compression under imposed pressure: measured 4,000-12,000 steps on the quick cell.
  const double compression = (volume || chained) ? 0.0 : 10000.0;
  return {grains, s.run.strain / (rate * dt) + compression};
}

double measure_throughput(const rheometer::Scene& scene) {
  const double d = scene.grains.diameter;
  const std::size_t n = 2000;
  const double phi = 0.58;
  const double side = std::cbrt(n * M_PI / 6.0 * d * d * d / phi);
  const core::Box box({0, 0, 0}, {side, side, side}, {true, true, true});
  const contact::Material material = rheometer::scene_material(scene);
  const double dt = rheometer::scene_time_step(scene);
  core::Particles p;
  core::add_random_packing(p, box, {.count = n, .diameter = d, .polydispersity = 0.0,
                                    .density = material.density, .overlap_tolerance = 1e-3, .seed = 7});
  // Grains moving as in a flow at the scene's pressure scale: v ~ sqrt(P / rho) / 10.
  std::mt19937_64 rng(8);
  const double speed = 0.1 * std::sqrt(std::max(scene.drive.pressure, 1.0) / material.density);
  std::normal_distribution<double> gauss(0.0, speed);
  for (auto& v : p.velocity) v = {gauss(rng), gauss(rng), gauss(rng)};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto model = contact::make_contact_model(material, rheometer::scene_friction(scene), dt);
  double rate = 0.0;
  std::visit(
      [&](const auto& m) {
        core::SoftSphereEngine engine(p, box, m, {.time_step = dt, .skin = scene.time.skin_d * d});
        engine.run(50);  // warm the lists and caches
        const std::size_t steps = 600;
        const auto t0 = std::chrono::steady_clock::now();
        engine.run(steps);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rate = static_cast<double>(n) * steps / wall;
      },
      model);
  omp_set_num_threads(threads);
  return rate;
}

}  // namespace granrheo::apps
