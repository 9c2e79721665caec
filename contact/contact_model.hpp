#pragma once
// ContactModel<Normal, Damping, Tangential>: the soft-sphere contact strategy. Each policy is
// a small value type; absent physics (NoTangential) is skipped at compile time, so a
// frictionless model carries no history and asks for no rotation update. evaluate() takes
// one contact (T = double) or one contact per lane of a SIMD pack.
#include <limits>
#include <type_traits>

#include "contact/hertz_mindlin.hpp"
#include "core/pair_input.hpp"

namespace granrheo::contact {

using core::BasicPairForce;
using core::BasicPairInput;
using core::PairForce;
using core::PairInput;

template <class Normal, class Damping, class Tangential>
struct ContactModel {
  static constexpr bool has_friction = !std::is_same_v<Tangential, NoTangential>;
  static constexpr bool needs_rotation = Tangential::needs_rotation;
  template <class T>
  using HistoryT = typename Tangential::template HistoryT<T>;
  using History = HistoryT<double>;

  Normal normal;
  Damping damping;
  Tangential tangential;

  template <class T>
  GRANRHEO_INLINE static T effective_radius(const BasicPairInput<T>& in) {
    return in.radius_i * in.radius_j / (in.radius_i + in.radius_j);
  }

  template <class T>
  GRANRHEO_INLINE BasicPairForce<T> evaluate(const BasicPairInput<T>& in, HistoryT<T>& history) const {
    const auto& n = in.normal;
    const T& delta = in.overlap;
    // One reciprocal square root gives a = sqrt(R* delta) and 1/a; R* delta is kept above the
    // smallest normal double, since a pair at contact within round-off may have delta = 0.
    constexpr double tiny = std::numeric_limits<double>::min();
    const T r_delta_raw = effective_radius(in) * delta;
    const T r_delta = simd::select(r_delta_raw > tiny, r_delta_raw, T(tiny));
    const T inv_a = simd::rsqrt(r_delta);
    const T a = r_delta * inv_a;
    const T k = normal.secant_stiffness(a);
    const T eta_n = damping.coefficient(in.effective_mass, k);
    BasicPairForce<T> out;
    if constexpr (!has_friction) {
      const T vn = core::dot(in.relative_velocity, n);
      out.normal_force = k * delta - eta_n * vn;
      out.force = out.normal_force * n;
    } else {
      // Lever arms to the contact point (mid-overlap): they add up to the centre distance, so
      // the torques conserve total angular momentum exactly (SPEC §1 writes R_i; see docs).
      const T arm_i = in.radius_i - 0.5 * delta, arm_j = in.radius_j - 0.5 * delta;
      const auto vrel =
          in.relative_velocity - core::cross(arm_i * in.omega_i + arm_j * in.omega_j, n);
      const T vn = core::dot(vrel, n);
      const auto vt = vrel - vn * n;
      out.normal_force = k * delta - eta_n * vn;
      const auto ft = tangential.force(n, vt, a, inv_a, eta_n, out.normal_force, history);
      out.force = out.normal_force * n + ft;
      const auto nxft = core::cross(n, ft);
      out.torque_i = -arm_i * nxft;
      out.torque_j = -arm_j * nxft;
    }
    return out;
  }

  double elastic_energy(const PairInput& in) const {
    return normal.energy(effective_radius(in), in.overlap);
  }
};

using FrictionlessModel = ContactModel<HertzNormal, TsujiDamping, NoTangential>;
template <FrictionLaw L>
using FrictionalModel = ContactModel<HertzNormal, TsujiDamping, MindlinTangential<L>>;

}  // namespace granrheo::contact
