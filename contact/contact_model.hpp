#pragma once
// ContactModel<Normal, Damping, Tangential>: the soft-sphere contact strategy. Each policy is
// a small value type; absent physics (NoTangential) is skipped at compile time, so a
// frictionless model carries no history and asks for no rotation update.
#include <type_traits>

#include "contact/hertz_mindlin.hpp"
#include "core/pair_input.hpp"

namespace granrheo::contact {

using core::PairForce;
using core::PairInput;

template <class Normal, class Damping, class Tangential>
struct ContactModel {
  static constexpr bool has_friction = !std::is_same_v<Tangential, NoTangential>;
  static constexpr bool needs_rotation = Tangential::needs_rotation;
  using History = typename Tangential::History;

  Normal normal;
  Damping damping;
  Tangential tangential;

  static double effective_radius(const PairInput& in) {
    return in.radius_i * in.radius_j / (in.radius_i + in.radius_j);
  }

  PairForce evaluate(const PairInput& in, History& history) const {
    const Vec3& n = in.normal;
    const double delta = in.overlap;
    const double a = Normal::contact_radius(effective_radius(in), delta);
    const double k = normal.secant_stiffness(a);
    const double eta_n = damping.coefficient(in.effective_mass, k);
    PairForce out;
    if constexpr (!has_friction) {
      const double vn = core::dot(in.relative_velocity, n);
      out.normal_force = k * delta - eta_n * vn;
      out.force = out.normal_force * n;
    } else {
      // Lever arms to the contact point (mid-overlap): they add up to the centre distance, so
      // the torques conserve total angular momentum exactly (SPEC §1 writes R_i; see docs).
      const double arm_i = in.radius_i - 0.5 * delta, arm_j = in.radius_j - 0.5 * delta;
      const Vec3 vrel = in.relative_velocity - core::cross(arm_i * in.omega_i + arm_j * in.omega_j, n);
      const double vn = core::dot(vrel, n);
      const Vec3 vt = vrel - vn * n;
      out.normal_force = k * delta - eta_n * vn;
      const Vec3 ft = tangential.force(n, vt, a, eta_n, out.normal_force, history);
      out.force = out.normal_force * n + ft;
      const Vec3 nxft = core::cross(n, ft);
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
