#include "meanfield/mean_field_model.hpp"

namespace granrheo::meanfield {

MeanFieldModel::MeanFieldModel(CoulombianRheology coulombian, EffectiveFriction effective_friction)
    : coulombian_(coulombian), effective_(std::move(effective_friction)) {}

double MeanFieldModel::effective_friction(double inertial_number, double force_ratio) const {
  return effective_(inertial_number, force_ratio);
}

double MeanFieldModel::friction(double inertial_number, double force_ratio) const {
  return coulombian_.friction(inertial_number, effective_(inertial_number, force_ratio));
}

double MeanFieldModel::volume_fraction(double inertial_number, double force_ratio) const {
  return coulombian_.volume_fraction(inertial_number, effective_(inertial_number, force_ratio));
}

PressureImposedState MeanFieldModel::state(double inertial_number, double force_ratio) const {
  const double mu_eff = effective_(inertial_number, force_ratio);
  const CoulombianParameters p = coulombian_.at(mu_eff);
  return {inertial_number, force_ratio, mu_eff, p.friction(inertial_number),
          p.volume_fraction(inertial_number)};
}

}  // namespace granrheo::meanfield
