#pragma once
// The rigid-limit collision rule (SPEC §7): Walton's rough-sphere rule with the TC model.
// Normal: J_n = m* (1 + e) |g_n|. Tangential: the sticking impulse that reverses the
// tangential contact velocity to -beta0 g_t, or Coulomb sliding mu_p J_n against g_t,
// whichever is smaller. mu_p is the scene's friction law at the mean force of the Hertz
// collision the soft model would make, F = J_n / t_c, so force-dependent laws (tanh, step)
// act in both engines alike. TC model (Luding & McNamara 1998): a collision within t_c of
// either grain's previous one is elastic (e = 1), which stops inelastic collapse at the time
// scale where the soft grains would be in contact; it is also smooth there unless
// tc_keeps_friction. Two options make the rule the rigid limit of the soft model
// (docs/rigid.md): TC collisions keep friction, as enduring soft contacts do, and Coulomb
// sliding transfers mu_p kappa(e) J_n, the impulse of the soft bound mu_p |F_ne + F_nd|.
#include <variant>

#include "contact/friction_laws.hpp"
#include "contact/material.hpp"
#include "contact/model_choice.hpp"
#include "contact/walton_options.hpp"
#include "core/collision_rule.hpp"

namespace granrheo::contact {

/// No tangential impulse at all (smooth spheres).
struct SmoothSurface {};

/// The force laws of the registry that take mu_p of the normal force alone (derived from
/// ForceLaw: none is SmoothSurface, a law with its sliding speeds is left out).
using RigidFrictionLaw = ForEachForceLaw<NormalForceLaws<SmoothSurface>::Of>;

struct RoughCollisionParams {
  double restitution = 0.2;             ///< [-] e, in (0, 1]
  double tangential_restitution = 0.0;  ///< [-] beta0 in [-1, 1]: -1 smooth, 1 perfectly rough
  /// [Pa] E* of the soft model whose Hertz contact time t_c the rule uses (TC model, mean
  /// force of non-Coulombian laws); 0: infinitely stiff (t_c = 0: no TC, Coulomb laws only).
  double effective_modulus = 0.0;
  bool tc_model = true;                 ///< collisions within t_c of the previous are elastic
  /// TC-elastic collisions keep Walton's tangential impulse (e = 1 in the normal only);
  /// false: elastic and smooth (Luding & McNamara).
  bool tc_keeps_friction = false;
  /// [-] with tc_keeps_friction: a TC collision within this fraction of t_c of the previous
  /// one stays smooth (rough grains can collapse in a wedge even at e = 1).
  double tc_smooth_fraction = 1e-3;
  /// [-] kappa: Coulomb sliding transfers mu_p kappa J_n. 1: Walton's rule; kappa(e) of
  /// coulomb_budget_factor(): the rigid limit of the soft model's bound mu_p |F_ne + F_nd|.
  double coulomb_budget = 1.0;
};

class RoughCollision final : public core::CollisionRule {
 public:
  /// Throws InputError for parameters out of range or a force-dependent law without t_c.
  RoughCollision(RoughCollisionParams params, RigidFrictionLaw law);

  core::ImpactOutcome resolve(const core::ImpactInput& in) const override;
  bool rotates() const override { return !std::holds_alternative<SmoothSurface>(law_); }

  const RoughCollisionParams& params() const { return params_; }
  /// [-] mu_p at a normal force [N] (0 for smooth grains).
  double friction_coefficient(double normal_force) const;

 private:
  RoughCollisionParams params_;
  RigidFrictionLaw law_;
};

/// The rule for a material (e, E*) and the scene's friction law (law "none" is smooth); throws
/// InputError for a law whose registry row the rigid engine cannot use, or a speed law.
RoughCollision make_rough_collision(const Material& material, const FrictionSpec& friction,
                                    const WaltonOptions& options);

}  // namespace granrheo::contact
