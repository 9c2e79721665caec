#include "meanfield/coulombian_rheology.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace granrheo::meanfield {

double ExponentialLaw::operator()(double mu_p) const {
  return amplitude == 0.0 ? asymptote : asymptote + amplitude * std::exp(-rate * mu_p);
}

double CoulombianParameters::friction(double inertial_number) const {
  if (!(inertial_number >= 0.0)) require(false, "inertial_number", inertial_number, ">= 0");
  return mu_c + (mu_inf - mu_c) * inertial_number / (inertial_scale + inertial_number);
}

double CoulombianParameters::volume_fraction(double inertial_number) const {
  if (!(inertial_number >= 0.0)) require(false, "inertial_number", inertial_number, ">= 0");
  return phi_c - (phi_c - phi_m) * inertial_number;
}

CoulombianRheology CoulombianRheology::paper() {
  return {.mu_c = {0.355, -0.207, 6.956},
          .mu_inf = {0.742, -0.300, 3.869},
          .phi_c = {0.584, 0.055, 3.868},
          .phi_m = {0.454, 0.0, 0.0},
          .inertial_scale = 0.5};
}

CoulombianParameters CoulombianRheology::at(double mu_p) const {
  if (!(mu_p >= 0.0)) require(false, "mu_p", mu_p, ">= 0");
  return {mu_c(mu_p), mu_inf(mu_p), inertial_scale, phi_c(mu_p), phi_m(mu_p)};
}

double CoulombianRheology::friction(double inertial_number, double mu_p) const {
  return at(mu_p).friction(inertial_number);
}

double CoulombianRheology::volume_fraction(double inertial_number, double mu_p) const {
  return at(mu_p).volume_fraction(inertial_number);
}

double paper_jamming_fraction(double mu_p) { return CoulombianRheology::paper().at(mu_p).phi_c; }

}  // namespace granrheo::meanfield
