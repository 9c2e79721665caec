#pragma once
// Soft-particle extension of the mean-field model (seed paper Eq. 9, Appendix Fig. 5c):
//   P/E = a ((gh^2)^-1 + (b gh^(1/2))^-1)^-1,  gh = rho_p^(1/2) d gammadot / (E^(1/2) [phi_c(mu_p) - phi]),
// the crossover from the rigid (Bagnold, P ~ gammadot^2) to the elastic regime
// (P ~ gammadot^(1/2)). With mu_p replaced by mu~_p(I, F*/(P d^2)) it gives the solid lines of
// Fig. 3b,c.
#include <optional>

#include "meanfield/flow_curve.hpp"
#include "meanfield/mean_field_model.hpp"

namespace granrheo::meanfield {

/// Eq. (9) with its fitted constants.
struct SoftParticleLaw {
  double a = 0.025;  ///< [-] prefactor of Eq. (9)
  double b = 0.029;  ///< [-] weight of the elastic branch in Eq. (9)

  /// Throws InputError unless a > 0 and b > 0.
  void validate() const;
  /// [-] P/E of Eq. (9) at the reduced shear rate gh >= 0.
  double pressure_over_modulus(double reduced_rate) const;
  /// [-] the reduced shear rate gh at which Eq. (9) gives P/E >= 0 (its inverse).
  double reduced_rate(double pressure_over_modulus) const;
};

/// [-] gh = rho_p^(1/2) d gammadot / (E^(1/2) (phi_c - phi)), from gammadot [1/s], d [m],
/// rho_p [kg/m^3], E [Pa]; requires phi < phi_c.
double reduced_shear_rate(double shear_rate, double diameter, double density,
                          double youngs_modulus, double phi_c, double phi);

/// [Pa] Eq. (9) for grains of constant friction mu_p (phi_c from the Coulombian laws).
double soft_particle_pressure(const SoftParticleLaw& law, const CoulombianRheology& coulombian,
                              double mu_p, double phi, double shear_rate, double diameter,
                              double density, double youngs_modulus);

/// Volume-imposed curves of soft grains with force-dependent friction: at fixed pressure
/// (x = F*/(P d^2)) Eq. (9) fixes gh, and Gamma solves
///   Gamma sqrt(F*/(E d^2)) = gh [phi_c(mu~_p(Gamma sqrt(x), x)) - phi],
/// a monotone root for a non-decreasing friction law. The shear stress uses Eq. (2).
class SoftVolumeImposed final : public VolumeImposedModel {
 public:
  /// force_over_modulus = F*/(E d^2) > 0 (Fig. 3c: 1e-5).
  SoftVolumeImposed(MeanFieldModel model, double volume_fraction, double force_over_modulus,
                    SoftParticleLaw law = {});

  double volume_fraction() const override { return volume_fraction_; }
  std::optional<FlowState> state(double log_force_ratio) const override;
  double force_over_modulus() const { return force_over_modulus_; }

 private:
  MeanFieldModel model_;
  double volume_fraction_;
  double force_over_modulus_;
  SoftParticleLaw law_;
};

}  // namespace granrheo::meanfield
