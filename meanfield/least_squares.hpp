#pragma once
// Nonlinear least squares (Levenberg-Marquardt, Eigen) with standard errors from the
// Jacobian at the optimum, and a refusal when the data cannot constrain a parameter.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace granrheo::meanfield {

/// A fitted value and its standard error (0 when held fixed).
struct Estimate {
  double value = 0.0;
  double standard_error = 0.0;
};

/// Weighted residuals r_k = (y_k - f(x_k; p)) / sigma_k of a model with parameters p.
struct LeastSquaresProblem {
  std::string name;                          ///< for messages: "friction law (Eq. 4) at mu_p = 0.3"
  std::vector<std::string> parameter_names;  ///< one per parameter
  int residual_count = 0;
  std::function<void(const Eigen::VectorXd& p, Eigen::VectorXd& r)> residuals;
  std::function<void(const Eigen::VectorXd& p, Eigen::MatrixXd& jacobian)> jacobian;  ///< dr/dp
  /// True when sigma_k are the data's standard errors: the covariance is (J^T J)^-1, scaled by
  /// chi^2/dof when that exceeds 1 (model misfit). False (unit sigma): scaled by chi^2/dof.
  bool known_errors = false;
  /// A parameter whose standard error exceeds this fraction of its magnitude is refused.
  double max_relative_error = 1.0;
};

struct LeastSquaresFit {
  std::vector<Estimate> parameters;
  Eigen::MatrixXd covariance;
  double chi_square = 0.0;     ///< sum of r_k^2 at the optimum
  int degrees_of_freedom = 0;  ///< residuals - parameters
};

/// Minimises |r|^2 from `start`. Throws InputError naming the problem and the parameter when
/// there are not more residuals than parameters, when the Jacobian is rank deficient (a
/// parameter, or a combination, has no effect on the data), when a standard error exceeds
/// max_relative_error times the value, or when the iteration does not converge.
LeastSquaresFit solve_least_squares(const LeastSquaresProblem& problem, Eigen::VectorXd start);

}  // namespace granrheo::meanfield
