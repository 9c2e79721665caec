#pragma once
// The non-smooth contact law of contact dynamics (SPEC §7b): Signorini's condition on the
// normal velocity with Newton's impact law, and Coulomb's cone with mu_p from any force law
// of the registry, evaluated at the contact's mean force over the step, F_n = r_n / h.
//
// The local problem. At one contact, with every other impulse held, the relative velocity
// after the step is u = u_free + W r, where r [N s] is the impulse on grain i and W [1/kg]
// the contact's block of the Delassus operator. For two spheres (or a sphere and a body whose
// velocity is its own unknown of the Gauss-Seidel sweep, rheometer plates) W is diagonal in
// the contact frame (n, t1, t2) with one tangential value:
//   W_n = 1/m_i + 1/m_j,   W_t = W_n + R_i^2/I_i + R_j^2/I_j.
// The normal and tangential parts then decouple and the De Saxce/Alart-Curnier problem has a
// closed-form solution, exact in one pass (no inner iteration, no tolerance):
//   r_n = max(0, (w - u_free_n) / W_n)           (Signorini: u_n >= w, r_n >= 0, complementary)
//   mu  = mu_p(r_n / h)                           (the force law at the solved impulse)
//   r_t = -u_free_t / W_t  if |r_t| <= mu r_n    (sticking: u_t = 0)
//   r_t = -mu r_n u_free_t / |u_free_t|  else    (sliding: u_t = u_free_t (1 - mu r_n W_t / |u_free_t|),
//                                                 parallel to u_free_t, opposite to r_t)
// r_n does not depend on mu, so a force-dependent mu_p (tanh, table) is exactly consistent
// with the solved r_n: no fixed point between the force and the cone within one contact. The
// floor w is where the impact law and the gap enter (core/contact_dynamics_engine.hpp):
// w = -e u_n^- at an impact, 0 at a persisting contact, -g/h at a contact still open by g.
//
// A force-dependent law across contacts. Within one contact mu_p(r_n / h) is exact, but
// between contacts there is a fixed point: a contact just below a rise of mu_p slides at the
// lower value and passes load to its neighbours, which load it back up the rise, where it
// holds more and sheds the load again. Plain Gauss-Seidel cycles where d(mu_p F)/dF is large
// (the tanh law's transition at small S*/F*); at the step law's jump (S* = 0) the
// discontinuous problem may have no solution at all. Its rigid limit is the filled graph,
// mu_p in [mu_1, mu_2] at F_n = F* exactly (Filippov's convention: a soft contact whose force
// hovers at F* slides with the time average of the two values). The local solve reaches both
// by a bisection on each contact's mu within the step (FrictionBisection): mu moves to the
// law's value mu_p(r_n / h) by a gain that halves each time that value lies on the other side
// of mu than at the contact's last solve. A contact whose target never turns back uses the
// law's value exactly; one that keeps turning converges, bracketed, to the mu of the fixed
// point (for a continuous law mu = mu_p(r_n / h) there; at the jump an intermediate mu with
// r_n / h -> F*).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <type_traits>
#include <variant>

#include "contact/friction_registry.hpp"
#include "contact/material.hpp"
#include "core/vec3.hpp"

namespace granrheo::contact {

/// Frictionless grains: no tangential impulse, no spin.
struct NoSlipResistance {
  static constexpr std::string_view name = "none";
};

/// The force laws contact dynamics can use (derived from ForceLaw: none has no tangential
/// impulse, a law of Fn alone is itself; a law of the sliding speed too is left out, its speed
/// being a result of the same local solve: the capability row says so).
using NonSmoothFrictionLaw = ForEachForceLaw<NormalForceLaws<NoSlipResistance>::Of>;

/// The friction coefficient one contact uses over the sweeps of a step, for a force-dependent
/// law (header comment): the current mu [-], its gain [-] (0: not yet set this step) and the
/// side of the last target (+1 above mu, -1 below, 0 none yet).
struct FrictionBisection {
  double mu = 0.0;
  double gain = 0.0;
  std::int8_t side = 0;
};

/// No state over the sweeps: a constant mu_p, or none.
struct NoSweepState {};

/// One contact's impulse [N s] on grain i: normal part r_n >= 0 along n, tangential part r_t
/// in the tangent plane (global components).
struct LocalImpulse {
  double normal = 0.0;
  core::Vec3 tangential{};
  bool sliding = false;
};

/// The non-smooth law of one friction law L: restitution, the step, and the exact local solve.
template <class L>
class NonSmoothContact {
 public:
  static constexpr bool has_friction = !std::is_same_v<L, NoSlipResistance>;
  /// mu_p depends on F_n: the local solve bisects on each contact's mu (FrictionBisection).
  static constexpr bool force_dependent = has_friction && !std::is_same_v<L, CoulombFriction>;
  /// What one contact carries from sweep to sweep within a step (reset at each step).
  using SweepState = std::conditional_t<force_dependent, FrictionBisection, NoSweepState>;

  /// e in [0, 1]: Newton's restitution at an impact; h [s] the time step (F_n = r_n / h).
  NonSmoothContact(const L& law, double restitution, double time_step)
      : law_(law), restitution_(restitution), inv_h_(1.0 / time_step) {
    require(restitution >= 0.0 && restitution <= 1.0, "material.restitution", restitution,
            "in [0, 1] for contact dynamics");
    require(time_step > 0.0, "contact-dynamics time step", time_step, "> 0 s");
  }

  double restitution() const { return restitution_; }
  const L& law() const { return law_; }
  /// [-] mu_p at a mean normal force [N] over the step (0 for frictionless grains).
  double friction_coefficient(double normal_force) const {
    if constexpr (has_friction) return law_.mu(normal_force);
    else return 0.0;
  }

  /// The exact local solve (header comment). un_free [m/s], ut_free [m/s] (in the tangent
  /// plane): the contact's velocity with its own impulse removed; inv_wn = 1/W_n, inv_wt =
  /// 1/W_t [kg]; floor [m/s]: the lowest admissible normal velocity after the step.
  /// state: the contact's over the step's sweeps (a force-dependent law's mu).
  GRANRHEO_INLINE LocalImpulse solve(double un_free, const core::Vec3& ut_free, double inv_wn, double inv_wt,
                                     double floor, SweepState& state) const {
    LocalImpulse r;
    r.normal = std::max(0.0, (floor - un_free) * inv_wn);
    if constexpr (has_friction) {
      if (r.normal <= 0.0) return r;
      double mu = friction_coefficient(r.normal * inv_h_);  // mu_p(F_n)
      if constexpr (force_dependent) mu = bisect(state, mu);
      const double bound = mu * r.normal;
      const core::Vec3 stick = (-inv_wt) * ut_free;
      const double s2 = norm2(stick);
      if (s2 <= bound * bound) {
        r.tangential = stick;
      } else {
        r.tangential = (bound / std::sqrt(s2)) * stick;
        r.sliding = true;
      }
    }
    return r;
  }

  /// [-] How far a contact's mu lies from the law's graph, filled over its jumps, at the
  /// solved normal impulse [N s]: the distance to the law's values over F_n (1 +- jump_resolution)
  /// (0 on the graph, for a constant mu_p, or a contact not carrying).
  double graph_distance(double normal_impulse, const SweepState& s) const {
    if constexpr (force_dependent) {
      if (s.gain == 0.0 || normal_impulse <= 0.0) return 0.0;
      const double f = normal_impulse * inv_h_;
      const double a = law_.mu(f * (1.0 - jump_resolution)), b = law_.mu(f), c = law_.mu(f * (1.0 + jump_resolution));
      const double lo = std::min({a, b, c}), hi = std::max({a, b, c});
      return s.mu < lo ? lo - s.mu : s.mu > hi ? s.mu - hi : 0.0;
    } else {
      return 0.0;
    }
  }
  static void reset(SweepState& s) { s = {}; }
  /// [-] the force resolution of a jump: a contact within F* (1 +- 1e-2) counts as at F*.
  static constexpr double jump_resolution = 1e-2;

 private:
  // mu moves towards the law's value by the gain, which halves whenever that value lies on the
  // other side of mu than at the last solve (header comment).
  GRANRHEO_INLINE static double bisect(FrictionBisection& s, double target) {
    if (s.gain == 0.0) {
      s = {target, 1.0, 0};
      return target;
    }
    const double d = target - s.mu;
    const std::int8_t side = d > 0.0 ? 1 : d < 0.0 ? -1 : 0;
    if (side != 0) {
      if (side == -s.side) s.gain *= 0.5;
      s.side = side;
      s.mu += s.gain * d;
    }
    return s.mu;
  }

  L law_;
  double restitution_;
  double inv_h_;  // [1/s]
};

/// The law of every alternative of NonSmoothFrictionLaw, as one variant for the engines' visit.
template <class L>
struct NonSmoothContactOf;
template <class... L>
struct NonSmoothContactOf<std::variant<L...>> {
  using type = std::variant<NonSmoothContact<L>...>;
};
using AnyNonSmoothContact = typename NonSmoothContactOf<NonSmoothFrictionLaw>::type;

/// The non-smooth law of the scene's friction law (none, coulomb, tanh, table: the registry's
/// rows for contact dynamics) for a material's restitution and the step h [s]; InputError for
/// a law it cannot take.
AnyNonSmoothContact make_nonsmooth_contact(const FrictionSpec& friction, const Material& material, double time_step);

}  // namespace granrheo::contact
