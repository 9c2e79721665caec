#pragma once
// Policies composed by ContactModel (SPEC §1): Hertz normal elasticity, Tsuji-form normal
// damping set from the true restitution, Mindlin tangential spring with a friction limit.
#include <cmath>

#include "contact/friction_laws.hpp"
#include "core/neighbor_list.hpp"
#include "core/vec3.hpp"

namespace granrheo::contact {

using core::Vec3;

/// Hertz: F_ne = (4/3) E* sqrt(R*) delta^{3/2}.
struct HertzNormal {
  double effective_modulus;  ///< [Pa] E*

  /// [m] contact radius a = sqrt(R* delta).
  static double contact_radius(double r_eff, double delta) { return std::sqrt(r_eff * delta); }
  /// [N/m] secant stiffness F_ne / delta = (4/3) E* a.
  double secant_stiffness(double a) const { return 4.0 / 3.0 * effective_modulus * a; }
  /// [N/m] tangent stiffness dF_ne/ddelta = 2 E* a.
  double tangent_stiffness(double a) const { return 2.0 * effective_modulus * a; }
  /// [N] elastic normal force.
  double force(double r_eff, double delta) const {
    return secant_stiffness(contact_radius(r_eff, delta)) * delta;
  }
  /// [J] stored energy (8/15) E* sqrt(R*) delta^{5/2} = (2/5) F_ne delta.
  double energy(double r_eff, double delta) const { return 0.4 * force(r_eff, delta) * delta; }
};

/// eta_n = alpha(e) sqrt(m* F_ne/delta) (Tsuji form, SPEC §1).
struct TsujiDamping {
  double alpha;  ///< [-] damping factor from damping_factor_from_restitution(e)
  double coefficient(double m_eff, double secant_stiffness) const {
    return alpha * std::sqrt(m_eff * secant_stiffness);
  }
};

/// Frictionless contacts: no tangential force, no history, no rotation.
struct NoTangential {
  static constexpr bool needs_rotation = false;
  using History = core::NoHistory;
};

/// Elastic tangential displacement xi [m] of a contact (the Mindlin spring), seen from the
/// lower-index grain i: it accumulates v_t of i relative to j.
struct TangentialSpring {
  Vec3 xi;
  bool active() const { return xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0; }
  void reset() { xi = {}; }
  TangentialSpring swapped() const { return {-xi}; }
};

/// Mindlin no-slip spring k_t = 8 G* a, dashpot eta_t = x_t eta_n, Coulomb limit
/// |F_t| <= mu_p(|Fn|) |Fn| with the friction law L.
template <FrictionLaw L>
struct MindlinTangential {
  static constexpr bool needs_rotation = true;
  using History = TangentialSpring;

  double effective_shear_modulus;  ///< [Pa] G*
  double damping_ratio;            ///< [-] x_t
  double time_step;                ///< [s] dt
  L law;

  /// Tangential force [N] on i given the unit normal n, the tangential relative velocity
  /// v_t [m/s], the contact radius a [m], eta_n [kg/s] and the total normal force [N].
  /// Updates the spring: rotate into the tangent plane, add v_t dt, slide if needed.
  Vec3 force(const Vec3& n, const Vec3& vt, double a, double eta_n, double fn,
             TangentialSpring& s) const {
    Vec3& xi = s.xi;
    const double len2 = core::norm2(xi);
    if (len2 > 0.0) {
      xi -= core::dot(xi, n) * n;
      const double now2 = core::norm2(xi);
      if (now2 > 0.0) xi *= std::sqrt(len2 / now2);
    }
    xi += time_step * vt;
    const double kt = 8.0 * effective_shear_modulus * a;
    const double eta_t = damping_ratio * eta_n;
    Vec3 ft = -kt * xi - eta_t * vt;
    const double fn_abs = std::abs(fn);
    const double limit = law.mu(fn_abs) * fn_abs;
    const double ft2 = core::norm2(ft);
    if (ft2 > limit * limit) {
      ft *= limit / std::sqrt(ft2);
      xi = (-1.0 / kt) * (ft + eta_t * vt);
    }
    return ft;
  }
};

}  // namespace granrheo::contact
