#include "meanfield/rigid_volume_imposed.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "meanfield/bracketed_root.hpp"
#include "meanfield/number_text.hpp"

namespace granrheo::meanfield {

RigidVolumeImposed::RigidVolumeImposed(MeanFieldModel model, double volume_fraction)
    : model_(std::move(model)), volume_fraction_(volume_fraction) {
  require(volume_fraction > 0.0 && volume_fraction < 1.0, "phi", volume_fraction, "in (0, 1)");
  const auto& laws = model_.coulombian();
  const auto& mu = model_.effective();
  const double phi_m = std::max(laws.at(mu.low_force_limit()).phi_m, laws.at(mu.high_force_limit()).phi_m);
  require(volume_fraction > phi_m, "phi", volume_fraction,
          "> phi_m = " + detail::number_text(phi_m) + " (Eq. 5 is used for inertial numbers I <= 1)");
  mu.require_non_decreasing("the volume-imposed inversion");
}

std::optional<double> RigidVolumeImposed::inertial_number(double force_ratio) const {
  if (!(force_ratio > 0.0) || !std::isfinite(force_ratio)) return std::nullopt;
  // phi(I, x) decreases with I at fixed x: Eq. (5) directly, and mu~_p grows with F0 (Eq. 8)
  // for a non-decreasing law while phi_c falls with mu_p.
  auto excess = [&](double i) { return model_.volume_fraction(i, force_ratio) - volume_fraction_; };
  const double at_rest = excess(0.0);
  if (!(at_rest > 0.0)) return std::nullopt;
  const double at_one = excess(1.0);
  if (at_one >= 0.0) return std::nullopt;
  return detail::bracketed_root(excess, 0.0, 1.0, at_rest, at_one);
}

std::optional<FlowState> RigidVolumeImposed::state(double log_force_ratio) const {
  const double x = std::exp(log_force_ratio);
  const auto i = inertial_number(x);
  if (!i || !(*i > 0.0)) return std::nullopt;
  const PressureImposedState p = model_.state(*i, x);
  FlowState s;
  s.inertial_number = *i;
  s.force_ratio = x;
  s.shear_rate = *i / std::sqrt(x);
  s.pressure = 1.0 / (*i * *i);
  s.shear_stress = p.friction * s.pressure;
  s.effective_friction = p.effective_friction;
  return s;
}

}  // namespace granrheo::meanfield
