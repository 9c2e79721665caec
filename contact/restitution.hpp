#pragma once
// Normal damping factor alpha of the Tsuji form eta_n = alpha sqrt(m* F_ne/delta) that gives a
// head-on Hertz collision the true restitution e (SPEC §1). With that form the collision is
// self-similar in the impact speed, so alpha depends on e only.

namespace granrheo::contact {

/// alpha(e) solved exactly: the dimensionless collision x'' = -x^{3/2} - alpha x^{1/4} x',
/// x(0) = 0, x'(0) = 1, rebounds with -x'(t_end) = e. Accurate to ~1e-9 in e.
double damping_factor_from_restitution(double restitution);

/// The closed form alpha = -sqrt(5) ln e / sqrt(pi^2 + ln^2 e) quoted in SPEC §1.
double damping_factor_closed_form(double restitution);

/// Restitution of the dimensionless collision for a given alpha (the inverse map).
double restitution_from_damping_factor(double alpha);

/// Outcome of the dimensionless head-on Hertz-Tsuji collision.
struct HertzTsujiCollision {
  double restitution;        ///< [-] e = -x'(t_end)
  /// [-] integral of |F_ne + F_nd| dt over the normal impulse J_n = integral of F dt: above 1
  /// because the damped force turns attractive while the grains separate.
  double abs_impulse_ratio;
};
HertzTsujiCollision integrate_hertz_tsuji_collision(double alpha);

/// kappa(e) = integral |F_ne + F_nd| dt / J_n of a soft collision of true restitution e: the
/// soft Coulomb criterion bounds |F_t| by mu_p |F_n| (SPEC §1), so a contact sliding all
/// through its collision transfers the tangential impulse mu_p kappa(e) J_n, not mu_p J_n.
/// kappa(1) = 1, kappa(0.5) = 1.067, kappa(0.2) = 1.208.
double coulomb_budget_factor(double restitution);

}  // namespace granrheo::contact

namespace granrheo::contact {

/// The input e_in that LAMMPS' `damping tsuji` (version 29 Sep 2021, Debian 12) needs to give
/// the true restitution e: LAMMPS takes alpha = Marshall's polynomial of e_in
/// (1.2728 - 4.2783 e_in + ... + 4.8218 e_in^6), so e_in solves poly(e_in) = alpha(e).
/// Matches the two-grain LAMMPS calibration (apps/bench/lammps/calibrate_restitution.sh).
double lammps_tsuji_restitution_input(double restitution);

}  // namespace granrheo::contact
