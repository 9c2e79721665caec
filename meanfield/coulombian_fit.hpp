#pragma once
// Fitting the Coulombian laws (seed paper Sec. V and Appendix, Fig. 4) on two levels:
// Eq. (4) and Eq. (5) to the (I, mu, phi) points of runs at one constant mu_p (I_0 fixed or
// free), then each parameter against mu_p with the exponential form of the Fig. 4 caption (or
// a constant, as for phi_m). Every parameter comes with its standard error; a fit the data
// cannot constrain is refused with an InputError that says which parameter.
#include <span>
#include <string>
#include <vector>

#include "meanfield/coulombian_rheology.hpp"
#include "meanfield/least_squares.hpp"

namespace granrheo::meanfield {

/// One steady state of a constant-mu_p run. Errors are standard errors; 0 means unknown (the
/// fit then weighs the points equally and estimates the scatter from the residuals).
struct RheologyPoint {
  double inertial_number = 0.0;        ///< [-] I
  double friction = 0.0;               ///< [-] mu = tau/P
  double volume_fraction = 0.0;        ///< [-] phi
  double friction_error = 0.0;         ///< [-] standard error of mu, or 0
  double volume_fraction_error = 0.0;  ///< [-] standard error of phi, or 0
};

struct ConstantFrictionFitOptions {
  bool free_inertial_scale = false;  ///< fit I_0 too (otherwise held at inertial_scale)
  double inertial_scale = 0.5;       ///< [-] I_0 when held fixed (paper: 0.5)
};

/// Eqs. (4)-(5) fitted at one mu_p.
struct ConstantFrictionFit {
  double mu_p = 0.0;
  Estimate mu_c, mu_inf, inertial_scale, phi_c, phi_m;
  Eigen::MatrixXd friction_covariance;         ///< of (mu_c, mu_inf[, I_0 when free])
  Eigen::MatrixXd volume_fraction_covariance;  ///< of (phi_c, phi_m)
  double friction_rms = 0.0;         ///< [-] rms of mu - Eq. (4)
  double volume_fraction_rms = 0.0;  ///< [-] rms of phi - Eq. (5)
  std::size_t points = 0;

  CoulombianParameters parameters() const {
    return {mu_c.value, mu_inf.value, inertial_scale.value, phi_c.value, phi_m.value};
  }
};

/// Fits Eq. (4) (mu_c, mu_inf, and I_0 if free) and Eq. (5) (phi_c, phi_m) to `data`.
ConstantFrictionFit fit_constant_friction(double mu_p, std::span<const RheologyPoint> data,
                                          const ConstantFrictionFitOptions& options = {});

/// The steady states of the runs at one constant mu_p.
struct RheologyRun {
  double mu_p = 0.0;
  std::vector<RheologyPoint> points;
};

enum class LawForm { exponential, constant };

/// One parameter of Eqs. (4)-(5) as a function of mu_p.
struct ParameterLawFit {
  std::string name;
  LawForm form = LawForm::exponential;
  Estimate asymptote, amplitude, rate;  ///< asymptote + amplitude exp(-rate mu_p); constant: asymptote only
  /// Of (asymptote, amplitude, rate), 3 x 3; of the asymptote alone (1 x 1) for a constant.
  Eigen::MatrixXd covariance;
  double chi_square = 0.0;
  int degrees_of_freedom = 0;

  ExponentialLaw law() const { return {asymptote.value, amplitude.value, rate.value}; }
};

/// Fits values[k] (with their standard errors as weights when all are > 0) at mu_p[k].
ParameterLawFit fit_parameter_law(const std::string& name, std::span<const double> mu_p,
                                  std::span<const Estimate> values, LawForm form);

struct RheologyFitOptions {
  LawForm mu_c = LawForm::exponential;
  LawForm mu_inf = LawForm::exponential;
  LawForm phi_c = LawForm::exponential;
  LawForm phi_m = LawForm::constant;  ///< the paper finds phi_m independent of mu_p
};

/// The second level: the parameter functions of mu_p from fits at several mu_p.
struct CoulombianRheologyFit {
  ParameterLawFit mu_c, mu_inf, phi_c, phi_m;
  Estimate inertial_scale;  ///< I_0: the common fixed value, or the weighted mean of free fits

  CoulombianRheology rheology() const {
    return {mu_c.law(), mu_inf.law(), phi_c.law(), phi_m.law(), inertial_scale.value};
  }
};

CoulombianRheologyFit fit_coulombian_rheology(std::span<const ConstantFrictionFit> runs,
                                              const RheologyFitOptions& options = {});

/// The same with the paper's forms first; a law the data cannot constrain as an exponential
/// of mu_p (typically mu_inf, which I <= 0.4 barely reaches) is fitted as a constant instead,
/// and `notes` (when given) says which and why. Throws when even the constant forms fail.
CoulombianRheologyFit fit_coulombian_rheology_relaxed(std::span<const ConstantFrictionFit> runs,
                                                      std::vector<std::string>* notes = nullptr);

}  // namespace granrheo::meanfield
