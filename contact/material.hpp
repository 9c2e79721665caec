#pragma once
// Material of identical grains and the quantities derived from it (SPEC §1).
#include <numbers>

namespace granrheo::contact {

struct Material {
  double density = 2500.0;         ///< [kg/m^3] rho_p
  double youngs_modulus = 1e7;     ///< [Pa] E
  double poisson_ratio = 0.3;      ///< [-] nu, in (-1, 0.5)
  double restitution = 0.2;        ///< [-] e, true head-on restitution, in (0, 1]
  double tangential_damping_ratio = 1.0;  ///< [-] x_t = eta_t / eta_n, >= 0

  /// Throws InputError naming the first parameter out of range.
  void validate() const;

  /// [Pa] E* = E / (2 (1 - nu^2)) for two identical materials.
  double effective_modulus() const {
    return youngs_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
  }
  /// [Pa] G* = E / (4 (2 - nu)(1 + nu)) for two identical materials.
  double effective_shear_modulus() const {
    return youngs_modulus / (4.0 * (2.0 - poisson_ratio) * (1.0 + poisson_ratio));
  }
  /// [Pa] G = E / (2 (1 + nu)).
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
  /// [s] Rayleigh time pi R sqrt(rho/G) / (0.1631 nu + 0.8766) of a grain of radius R [m].
  double rayleigh_time(double radius) const;
  /// [s] dt = fraction * t_R (SPEC §1, default fraction 0.1).
  double time_step(double radius, double fraction = 0.1) const;
};

/// [s] Hertz collision time 2.87 (m*^2 / (R* E*^2 v))^(1/5) at impact speed v [m/s]
/// (SPEC §1; the exact undamped coefficient is 2.868).
double hertz_collision_time(double effective_mass, double effective_radius,
                            double effective_modulus, double impact_speed);

}  // namespace granrheo::contact
