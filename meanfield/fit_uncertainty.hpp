#pragma once
// Errors of anything computed from a fitted Coulombian rheology (seed paper Eqs. 4-5), from
// the covariance of its laws' parameters: phi_DST and Gamma_c of the mean field (Eqs. 2-8),
// a curve, a single value. Linear propagation along the covariance's principal axes: for each
// law and each eigenvector v with eigenvalue lambda, the quantity is evaluated at the
// parameters p +- sqrt(lambda) v, and the half-differences add in quadrature. Exact for a
// quantity linear in the parameters; for a nonlinear one it is the one-sigma secant, which
// does not need derivatives. The four laws are fitted independently (each against mu_p), so
// their covariances are independent blocks; I_0, when fitted, is a fifth block.
#include <functional>
#include <vector>

#include "meanfield/rheology_set.hpp"

namespace granrheo::meanfield {

/// Quantities of a rheology (any number of them, the same number for every rheology).
using RheologyQuantities = std::function<std::vector<double>(const CoulombianRheology&)>;

struct PropagatedValues {
  std::vector<double> values;  ///< at the fitted parameters
  std::vector<double> errors;  ///< standard errors (0 for a set without covariance)
  int evaluations = 0;         ///< calls of the quantities, the central one included
  int shortened_steps = 0;     ///< directions where +- sigma failed and +- sigma/4 was used
};

/// The quantities and their standard errors. Where a quantity cannot be evaluated one sigma
/// away (an InputError or SimulationError: e.g. no DST left), the step is shortened to a
/// quarter sigma and the difference scaled back; if that fails too, the error is rethrown
/// with the law and direction named.
PropagatedValues propagate_rheology_errors(const RheologySet& set, const RheologyQuantities& quantities);

}  // namespace granrheo::meanfield
