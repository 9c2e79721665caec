#pragma once
// Policies composed by ContactModel (SPEC §1): Hertz normal elasticity, Tsuji-form normal
// damping set from the true restitution, Mindlin tangential spring with a friction limit.
// Each kernel takes T = double or a SIMD pack of doubles (one contact per lane).
#include <cmath>

#include "contact/friction_laws.hpp"
#include "core/neighbor_list.hpp"
#include "core/simd.hpp"
#include "core/vec3.hpp"

namespace granrheo::contact {

using core::BasicVec3;
using core::Vec3;

/// Hertz: F_ne = (4/3) E* sqrt(R*) delta^{3/2}.
struct HertzNormal {
  double effective_modulus;  ///< [Pa] E*

  /// [m] contact radius a = sqrt(R* delta).
  template <class T>
  GRANRHEO_INLINE static T contact_radius(const T& r_eff, const T& delta) {
    using std::sqrt;
    return sqrt(r_eff * delta);
  }
  /// [N/m] secant stiffness F_ne / delta = (4/3) E* a.
  template <class T>
  GRANRHEO_INLINE T secant_stiffness(const T& a) const { return (4.0 / 3.0 * effective_modulus) * a; }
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
  template <class T>
  GRANRHEO_INLINE T coefficient(const T& m_eff, const T& secant_stiffness) const {
    using std::sqrt;
    return alpha * sqrt(m_eff * secant_stiffness);
  }
};

/// Frictionless contacts: no tangential force, no history, no rotation.
struct NoTangential {
  static constexpr bool needs_rotation = false;
  template <class T>
  using HistoryT = core::NoHistory;
};

/// Elastic tangential displacement xi [m] of a contact (the Mindlin spring), seen from the
/// lower-index grain i: it accumulates v_t of i relative to j.
template <class T>
struct BasicTangentialSpring {
  BasicVec3<T> xi;
  bool active() const { return xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0; }
  void reset() { xi = {}; }
  BasicTangentialSpring swapped() const { return {-xi}; }
};
using TangentialSpring = BasicTangentialSpring<double>;

/// Mindlin no-slip spring k_t = 8 G* a, dashpot eta_t = x_t eta_n, Coulomb limit
/// |F_t| <= mu_p(|Fn|) |Fn| with the friction law L.
template <FrictionLaw L>
struct MindlinTangential {
  static constexpr bool needs_rotation = true;
  template <class T>
  using HistoryT = BasicTangentialSpring<T>;

  double effective_shear_modulus;  ///< [Pa] G*
  double damping_ratio;            ///< [-] x_t
  double time_step;                ///< [s] dt
  L law;

  /// Tangential force [N] on i given the unit normal n, the tangential relative velocity
  /// v_t [m/s], the contact radius a [m], eta_n [kg/s] and the total normal force [N].
  /// Updates the spring: rotate into the tangent plane keeping its length, add v_t dt,
  /// slide if the trial force exceeds the Coulomb limit.
  /// inv_a: 1/a [1/m], for the slip reset (xi = -(F_t + eta_t v_t) / k_t).
  template <class T>
  GRANRHEO_INLINE BasicVec3<T> force(const BasicVec3<T>& n, const BasicVec3<T>& vt, const T& a,
                                     const T& inv_a, const T& eta_n, const T& fn,
                                     BasicTangentialSpring<T>& s) const {
    using std::abs;
    BasicVec3<T>& xi = s.xi;
    const T len2 = core::norm2(xi);
    xi -= core::dot(xi, n) * n;
    const T now2 = core::norm2(xi);
    // |xi| kept through the rotation: sqrt(len2 / now2) = len2 / sqrt(len2 now2).
    const auto rotated = now2 > 0.0;
    const T scale = simd::select(rotated, len2 * simd::rsqrt(simd::select(rotated, len2 * now2, T(1.0))), T(1.0));
    xi *= scale;
    xi += time_step * vt;
    const T kt = (8.0 * effective_shear_modulus) * a;
    const T eta_t = damping_ratio * eta_n;
    BasicVec3<T> ft = -kt * xi - eta_t * vt;
    const T fn_abs = abs(fn);
    T mu_p;
    if constexpr (requires { L::speed_dependent; }) {
      using std::sqrt;
      mu_p = law.mu(fn_abs, sqrt(core::norm2(vt)));  // the sliding speed |v_t| [m/s]
    } else {
      mu_p = law.mu(fn_abs);
    }
    const T limit = mu_p * fn_abs;
    const T ft2 = core::norm2(ft);
    const auto slides = ft2 > limit * limit;
    const T factor = simd::select(slides, limit * simd::rsqrt(simd::select(slides, ft2, T(1.0))), T(1.0));
    ft *= factor;
    const BasicVec3<T> xi_slip = ((-0.125 / effective_shear_modulus) * inv_a) * (ft + eta_t * vt);
    xi = {simd::select(slides, xi_slip.x, xi.x), simd::select(slides, xi_slip.y, xi.y),
          simd::select(slides, xi_slip.z, xi.z)};
    return ft;
  }
};

}  // namespace granrheo::contact
