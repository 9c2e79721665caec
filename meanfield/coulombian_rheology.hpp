#pragma once
// Rheology of rigid grains with a constant friction coefficient mu_p (seed paper Sec. V and
// Appendix): the friction law Eq. (4) and the dilatancy law Eq. (5), with their parameters as
// functions of mu_p (Fig. 4 c-f).

namespace granrheo::meanfield {

/// A parameter of Eqs. (4)-(5) as a function of mu_p: asymptote + amplitude exp(-rate mu_p)
/// (Fig. 4 caption); amplitude = 0 is a constant (phi_m).
struct ExponentialLaw {
  double asymptote = 0.0;  ///< [-] value at mu_p -> infinity
  double amplitude = 0.0;  ///< [-] value at mu_p = 0 minus the asymptote
  double rate = 0.0;       ///< [-] decay rate in mu_p

  double operator()(double mu_p) const;
};

/// The parameters of Eqs. (4)-(5) at one mu_p.
struct CoulombianParameters {
  double mu_c = 0.0;              ///< [-] quasi-static friction mu_c (Eq. 4)
  double mu_inf = 0.0;            ///< [-] high-I friction mu_infinity (Eq. 4)
  double inertial_scale = 0.5;    ///< [-] I_0 (Eq. 4)
  double phi_c = 0.0;             ///< [-] critical volume fraction phi_c (Eq. 5)
  double phi_m = 0.0;             ///< [-] phi_m, value of Eq. (5) extrapolated to I = 1

  /// [-] Eq. (4): mu = mu_c + (mu_inf - mu_c) / (I_0/I + 1), for I >= 0.
  double friction(double inertial_number) const;
  /// [-] Eq. (5): phi = phi_c - (phi_c - phi_m) I, for I >= 0.
  double volume_fraction(double inertial_number) const;
};

/// mu_Coul(I, mu_p) and phi_Coul(I, mu_p): Eqs. (4)-(5) with parameter functions of mu_p.
struct CoulombianRheology {
  ExponentialLaw mu_c;
  ExponentialLaw mu_inf;
  ExponentialLaw phi_c;
  ExponentialLaw phi_m;
  double inertial_scale = 0.5;  ///< [-] I_0 (Eq. 4; the paper fixes 0.5)

  /// The paper's fits (Fig. 4 caption): mu_c = 0.355 - 0.207 exp(-6.956 mu_p),
  /// mu_inf = 0.742 - 0.300 exp(-3.869 mu_p), phi_c = 0.584 + 0.055 exp(-3.868 mu_p),
  /// phi_m = 0.454, I_0 = 0.5.
  static CoulombianRheology paper();

  /// The parameters at mu_p; throws InputError for mu_p < 0.
  CoulombianParameters at(double mu_p) const;
  /// [-] Eq. (4) at inertial number I >= 0 and mu_p >= 0.
  double friction(double inertial_number, double mu_p) const;
  /// [-] Eq. (5) at inertial number I >= 0 and mu_p >= 0.
  double volume_fraction(double inertial_number, double mu_p) const;
};

/// [-] phi_c(mu_p) of the paper's fit: the jamming volume fraction of rigid grains of friction
/// mu_p, for the message of a run stopped above jamming (rheometer::RunHooks).
double paper_jamming_fraction(double mu_p);

}  // namespace granrheo::meanfield
