#pragma once
// Errors of anything computed from fitted laws (the Coulombian rheology of Eqs. 4-5, the mean
// force of Eq. 8): phi_DST and Gamma_c of the mean field, a curve, a single value. Linear
// propagation along the covariance's principal axes: for each block of parameters and each
// eigenvector v with eigenvalue lambda of its covariance, the quantities are evaluated at the
// parameters p +- sqrt(lambda) v, and the half-differences add in quadrature. Exact for a
// quantity linear in the parameters; for a nonlinear one it is the one-sigma secant, which
// needs no derivatives. Blocks are independent fits: the four Coulombian laws (each against
// mu_p), I_0 when fitted, the mean-force law.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "meanfield/force_distribution.hpp"
#include "meanfield/rheology_set.hpp"

namespace granrheo::meanfield {

/// Quantities as functions of one block's parameters moved by `delta` from their fitted values.
struct ParameterBlock {
  std::string name;            ///< for messages: "mu_c", "mean force"
  Eigen::MatrixXd covariance;  ///< of the block's parameters
  std::function<std::vector<double>(const Eigen::VectorXd& delta)> quantities;
};

struct PropagatedValues {
  std::vector<double> values;  ///< at the fitted parameters
  std::vector<double> errors;  ///< standard errors (0 where no block has a covariance)
  std::vector<std::string> blocks;  ///< names of the blocks that carried a covariance
  int evaluations = 0;         ///< calls of the quantities, the central one included
  int shortened_steps = 0;     ///< directions where +- sigma failed and +- sigma/4 was used
};

/// The errors of `central` (the quantities at the fitted values) from independent blocks.
/// Where the quantities cannot be evaluated one sigma away (a runtime_error: e.g. no DST
/// left), the step is shortened to a quarter sigma and the difference scaled back; if that
/// fails too, a SimulationError names the block and the axis.
PropagatedValues propagate_errors(std::vector<double> central, const std::vector<ParameterBlock>& blocks);

/// Quantities of a Coulombian rheology (any number, the same for every rheology).
using RheologyQuantities = std::function<std::vector<double>(const CoulombianRheology&)>;

/// The blocks of a fitted rheology: its four laws and I_0 (those without covariance left out).
std::vector<ParameterBlock> rheology_blocks(const RheologySet& set, const RheologyQuantities& quantities);

/// The quantities of a rheology and their errors from its laws' covariance.
PropagatedValues propagate_rheology_errors(const RheologySet& set, const RheologyQuantities& quantities);

/// Quantities of the mean field's two fitted inputs: the Coulombian laws and F0(I) (Eq. 8's form).
using MeanFieldQuantities = std::function<std::vector<double>(const CoulombianRheology&, const MeanForceLaw&)>;

/// The blocks of the mean field's inputs: the rheology's and, where `mean_force_covariance` (of
/// constant, inertial) is not empty, the measured F0(I)'s ("the mean force F0(I)").
std::vector<ParameterBlock> mean_field_blocks(const RheologySet& set, const MeanForceLaw& mean_force,
                                              const Eigen::MatrixXd& mean_force_covariance,
                                              const MeanFieldQuantities& quantities);

}  // namespace granrheo::meanfield
