#include "meanfield/soft_particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/errors.hpp"
#include "meanfield/bracketed_root.hpp"
#include "meanfield/number_text.hpp"

namespace granrheo::meanfield {


void SoftParticleLaw::validate() const {
  require(a > 0.0 && std::isfinite(a), "soft.a", a, "> 0 (Eq. 9)");
  require(b > 0.0 && std::isfinite(b), "soft.b", b, "> 0 (Eq. 9)");
}

double SoftParticleLaw::pressure_over_modulus(double g) const {
  if (!(g >= 0.0)) require(false, "reduced shear rate", g, ">= 0");
  if (g == 0.0) return 0.0;
  return a / (1.0 / (g * g) + 1.0 / (b * std::sqrt(g)));
}

double SoftParticleLaw::reduced_rate(double pressure_over_modulus) const {
  if (!(pressure_over_modulus >= 0.0)) require(false, "P/E", pressure_over_modulus, ">= 0");
  if (pressure_over_modulus == 0.0) return 0.0;
  // h(g) = P/(E a) lies between min(g^2, b g^(1/2))/2 and min(g^2, b g^(1/2)); the bracket
  // is widened by 2 so that round-off cannot close it.
  const double h = pressure_over_modulus / a;
  const double lo = 0.5 * std::max(std::sqrt(h), (h / b) * (h / b));
  const double hi = 2.0 * std::max(std::sqrt(2.0 * h), (2.0 * h / b) * (2.0 * h / b));
  auto f = [&](double g) { return std::log(this->pressure_over_modulus(g) / pressure_over_modulus); };
  return detail::bracketed_root(f, lo, hi, f(lo), f(hi));
}

double reduced_shear_rate(double shear_rate, double diameter, double density,
                          double youngs_modulus, double phi_c, double phi) {
  require(shear_rate >= 0.0, "shear_rate", shear_rate, ">= 0 1/s");
  require(diameter > 0.0, "diameter", diameter, "> 0 m");
  require(density > 0.0, "density", density, "> 0 kg/m^3");
  require(youngs_modulus > 0.0, "youngs_modulus", youngs_modulus, "> 0 Pa");
  require(phi > 0.0 && phi < phi_c, "phi", phi,
          "in (0, phi_c = " + detail::number_text(phi_c) + ") (Eq. 9 holds below phi_c)");
  return std::sqrt(density) * diameter * shear_rate / (std::sqrt(youngs_modulus) * (phi_c - phi));
}

double soft_particle_pressure(const SoftParticleLaw& law, const CoulombianRheology& coulombian,
                              double mu_p, double phi, double shear_rate, double diameter,
                              double density, double youngs_modulus) {
  law.validate();
  const double g = reduced_shear_rate(shear_rate, diameter, density, youngs_modulus,
                                      coulombian.at(mu_p).phi_c, phi);
  return youngs_modulus * law.pressure_over_modulus(g);
}

SoftVolumeImposed::SoftVolumeImposed(MeanFieldModel model, double volume_fraction,
                                     double force_over_modulus, SoftParticleLaw law)
    : model_(std::move(model)),
      volume_fraction_(volume_fraction),
      force_over_modulus_(force_over_modulus),
      law_(law) {
  require(volume_fraction > 0.0 && volume_fraction < 1.0, "phi", volume_fraction, "in (0, 1)");
  require(force_over_modulus > 0.0 && std::isfinite(force_over_modulus), "F*/(E d^2)",
          force_over_modulus, "> 0");
  law_.validate();
  model_.effective().require_non_decreasing("the volume-imposed inversion");
}

std::optional<FlowState> SoftVolumeImposed::state(double log_force_ratio) const {
  const double x = std::exp(log_force_ratio);
  if (!(x > 0.0) || !std::isfinite(x)) return std::nullopt;
  const auto& laws = model_.coulombian();
  const double root_kappa = std::sqrt(force_over_modulus_);
  const double g = law_.reduced_rate(force_over_modulus_ / x);  // P/E = (F*/(E d^2)) / x
  auto gap = [&](double gamma) {
    return laws.at(model_.effective_friction(gamma * std::sqrt(x), x)).phi_c - volume_fraction_;
  };
  const double gap_at_rest = gap(0.0);
  if (!(gap_at_rest > 0.0)) return std::nullopt;  // phi >= phi_c(mu~_p): jammed at this pressure
  auto residual = [&](double gamma) { return gamma * root_kappa - g * gap(gamma); };
  // phi_c(mu~_p) only falls as Gamma grows, so the root lies below g phi_gap(0) / sqrt(kappa).
  double top = g * gap_at_rest / root_kappa;
  double at_top = residual(top);
  for (int k = 0; k < 8 && at_top < 0.0; ++k) at_top = residual(top *= 1.001);  // round-off
  if (at_top < 0.0) return std::nullopt;
  const double gamma = detail::bracketed_root(residual, 0.0, top, residual(0.0), at_top);
  if (!(gamma > 0.0)) return std::nullopt;
  FlowState s;
  s.shear_rate = gamma;
  s.force_ratio = x;
  s.inertial_number = gamma * std::sqrt(x);
  s.pressure = 1.0 / (s.inertial_number * s.inertial_number);
  const PressureImposedState p = model_.state(s.inertial_number, x);
  s.shear_stress = p.friction * s.pressure;
  s.effective_friction = p.effective_friction;
  return s;
}

}  // namespace granrheo::meanfield
