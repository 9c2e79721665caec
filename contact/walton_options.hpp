#pragma once
// The scene's choices for the rigid-limit collision rule (SPEC §7, docs/rigid.md): what
// `[engine]` sets and make_rough_collision() turns into RoughCollisionParams.

namespace granrheo::contact {

struct WaltonOptions {
  /// [-] beta0 of Walton's rule: the tangential contact velocity of a sticking collision is
  /// reversed to -beta0 g_t; -1 smooth, 0 no tangential rebound, 1 perfectly rough.
  double tangential_restitution = 0.0;
  /// A collision within the Hertz contact time t_c of either grain's previous one is elastic
  /// (TC model), which prevents inelastic collapse.
  bool tc_model = true;
  /// TC-elastic collisions keep their tangential (Walton) impulse, as the soft grains'
  /// enduring contacts keep their friction.
  bool tc_keeps_friction = true;
  /// [-] with tc_keeps_friction: TC collisions within this fraction of t_c of either grain's
  /// previous one stay smooth (collapse of rough grains in wedges). Scene key tc_smooth_below.
  double tc_smooth_fraction = 1e-3;
  /// Coulomb sliding transfers mu_p kappa(e) J_n, the rigid limit of the soft bound
  /// mu_p |F_ne + F_nd| (true, `sliding_impulse = "soft"`), or mu_p J_n (`"walton"`).
  bool soft_coulomb_budget = true;
};

}  // namespace granrheo::contact
