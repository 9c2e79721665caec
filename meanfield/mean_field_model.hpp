#pragma once
// The mean-field model of seed paper Sec. V: the Coulombian laws (Eqs. 4-5) evaluated at the
// effective friction mu~_p(I, F*/(P d^2)) (Eqs. 6-8) give the pressure-imposed rheology of a
// non-Coulombian material, Eqs. (2)-(3).
#include "meanfield/coulombian_rheology.hpp"
#include "meanfield/effective_friction.hpp"

namespace granrheo::meanfield {

/// One pressure-imposed steady state (Eqs. 2-3).
struct PressureImposedState {
  double inertial_number = 0.0;     ///< [-] I = gammadot d / sqrt(P/rho_p)
  double force_ratio = 0.0;         ///< [-] x = F*/(P d^2)
  double effective_friction = 0.0;  ///< [-] mu~_p (Eqs. 6-8)
  double friction = 0.0;            ///< [-] mu = tau/P (Eq. 2)
  double volume_fraction = 0.0;     ///< [-] phi (Eq. 3)
};

class MeanFieldModel {
 public:
  MeanFieldModel(CoulombianRheology coulombian, EffectiveFriction effective_friction);

  /// [-] mu~_p(I, x), x = F*/(P d^2) (Eqs. 6-8).
  double effective_friction(double inertial_number, double force_ratio) const;
  /// [-] Eq. (2): mu(I, x) = mu_Coul(I, mu~_p(I, x)).
  double friction(double inertial_number, double force_ratio) const;
  /// [-] Eq. (3): phi(I, x) = phi_Coul(I, mu~_p(I, x)).
  double volume_fraction(double inertial_number, double force_ratio) const;
  /// Everything at (I, x) with one evaluation of mu~_p.
  PressureImposedState state(double inertial_number, double force_ratio) const;

  const CoulombianRheology& coulombian() const { return coulombian_; }
  const EffectiveFriction& effective() const { return effective_; }

 private:
  CoulombianRheology coulombian_;
  EffectiveFriction effective_;
};

}  // namespace granrheo::meanfield
