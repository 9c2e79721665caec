#pragma once
// Volume-imposed rheology of rigid grains from the mean-field model (seed paper Sec. V):
// Eq. (3) phi(I, F*/(P d^2)) = phi inverted at fixed pressure for I, then
// Gamma = I / sqrt(x) and P/(rho_p d^2 gammadot^2) = 1/I^2 (the dotted lines of Fig. 3b,c).
#include <optional>

#include "meanfield/flow_curve.hpp"
#include "meanfield/mean_field_model.hpp"

namespace granrheo::meanfield {

class RigidVolumeImposed final : public VolumeImposedModel {
 public:
  /// Throws InputError unless 0 < phi < 1 and phi > phi_m (Eq. 5 is used for 0 <= I <= 1),
  /// or if the friction law decreases with Fn (the inversion needs phi monotone in I).
  RigidVolumeImposed(MeanFieldModel model, double volume_fraction);

  double volume_fraction() const override { return volume_fraction_; }
  std::optional<FlowState> state(double log_force_ratio) const override;
  /// [-] I with phi(I, x) = phi at x = F*/(P d^2) > 0; nothing where phi(0, x) <= phi
  /// (jammed at this pressure).
  std::optional<double> inertial_number(double force_ratio) const;

  const MeanFieldModel& model() const { return model_; }

 private:
  MeanFieldModel model_;
  double volume_fraction_;
};

}  // namespace granrheo::meanfield
