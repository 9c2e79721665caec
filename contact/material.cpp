#include "contact/material.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace granrheo::contact {

void Material::validate() const {
  require(density > 0.0, "density", density, "> 0 kg/m^3");
  require(youngs_modulus > 0.0, "youngs_modulus", youngs_modulus, "> 0 Pa");
  require(poisson_ratio > -1.0 && poisson_ratio < 0.5, "poisson_ratio", poisson_ratio,
          "in (-1, 0.5)");
  require(restitution > 0.0 && restitution <= 1.0, "restitution", restitution, "in (0, 1]");
  require(tangential_damping_ratio >= 0.0, "tangential_damping_ratio", tangential_damping_ratio,
          ">= 0");
}

double Material::rayleigh_time(double radius) const {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus()) /
         (0.1631 * poisson_ratio + 0.8766);
}

double Material::time_step(double radius, double fraction) const {
  require(fraction > 0.0, "time_step_fraction", fraction, "> 0 (dt = fraction * Rayleigh time)");
  return fraction * rayleigh_time(radius);
}

double hertz_collision_time(double m, double r, double e_star, double v) {
  return 2.87 * std::pow(m * m / (r * e_star * e_star * v), 0.2);
}

}  // namespace granrheo::contact
