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

}  // namespace granrheo::contact

namespace granrheo::contact {

/// The input e_in that LAMMPS' `damping tsuji` (version 29 Sep 2021, Debian 12) needs to give
/// the true restitution e: LAMMPS takes alpha = Marshall's polynomial of e_in
/// (1.2728 - 4.2783 e_in + ... + 4.8218 e_in^6), so e_in solves poly(e_in) = alpha(e).
/// Matches the two-grain LAMMPS calibration (apps/bench/lammps/calibrate_restitution.sh).
double lammps_tsuji_restitution_input(double restitution);

}  // namespace granrheo::contact
