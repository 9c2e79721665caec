#include "rheometer/scene_physics.hpp"

#include <cmath>

namespace granrheo::rheometer {

contact::Material scene_material(const Scene& s) {
  contact::Material m = s.material;
  m.density = s.grains.density;
  return m;
}

double scene_time_step(const Scene& s) {
  const contact::Material m = scene_material(s);
  const double r_min = 0.5 * s.grains.diameter * (1.0 - s.grains.polydispersity);
  return s.time.time_step > 0.0 ? s.time.time_step : m.time_step(r_min, s.time.dt_fraction);
}

double imposed_shear_rate(const Scene& s, double gap) {
  const DriveSpec& dr = s.drive;
  switch (dr.rate) {
    case RateControl::inertial_number:
      return dr.rate_value * std::sqrt(dr.pressure / s.grains.density) / s.grains.diameter;
    case RateControl::shear_rate: return dr.rate_value;
    case RateControl::top_velocity: return dr.rate_value / gap;
    case RateControl::shear_stress: return dr.initial_shear_rate;  // where the servoed plate starts
  }
  return 0.0;
}

}  // namespace granrheo::rheometer
