#include "meanfield/least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unsupported/Eigen/NonLinearOptimization>

#include "core/errors.hpp"

namespace granrheo::meanfield {

namespace {

constexpr double rank_tolerance = 1e-9;  // smallest/largest singular value of the scaled Jacobian

/// The functor interface of Eigen's Levenberg-Marquardt.
struct Residuals {
  const LeastSquaresProblem& problem;
  int values() const { return problem.residual_count; }
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    problem.residuals(p, r);
    return r.allFinite() ? 0 : -1;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& jac) const {
    problem.jacobian(p, jac);
    return jac.allFinite() ? 0 : -1;
  }
};

std::string fit_error(const LeastSquaresProblem& problem, const std::string& what) {
  return "fit of " + problem.name + ": " + what;
}

}  // namespace

LeastSquaresFit solve_least_squares(const LeastSquaresProblem& problem, Eigen::VectorXd p) {
  const int n = static_cast<int>(p.size());
  const int m = problem.residual_count;
  if (m <= n) {
    std::ostringstream s;
    s << "needs more data points than its " << n << " parameters, got " << m;
    throw InputError(fit_error(problem, s.str()));
  }
  Residuals f{problem};
  Eigen::LevenbergMarquardt<Residuals> lm(f);
  lm.parameters.maxfev = 2000;
  lm.parameters.xtol = 1e-14;
  lm.parameters.ftol = 1e-14;
  const auto status = lm.minimize(p);
  using namespace Eigen::LevenbergMarquardtSpace;
  if (status == ImproperInputParameters || status == TooManyFunctionEvaluation ||
      status == UserAsked || !p.allFinite())
    throw InputError(fit_error(problem, "the iteration did not converge (Levenberg-Marquardt status " +
                                            std::to_string(static_cast<int>(status)) + ")"));

  Eigen::VectorXd r(m);
  Eigen::MatrixXd jac(m, n);
  problem.residuals(p, r);
  problem.jacobian(p, jac);
  // Identifiability: singular values of the Jacobian with unit columns.
  Eigen::VectorXd column(n);
  for (int j = 0; j < n; ++j) {
    column[j] = jac.col(j).norm();
    if (!(column[j] > 0.0))
      throw InputError(fit_error(problem, "the data cannot constrain " + problem.parameter_names[j] +
                                              " (it has no effect on them)"));
  }
  const Eigen::MatrixXd scaled = jac * column.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv[n - 1] < rank_tolerance * sv[0]) {
    const Eigen::VectorXd null = svd.matrixV().col(n - 1);
    std::string names;
    for (int j = 0; j < n; ++j)
      if (std::abs(null[j]) > 0.1) names += (names.empty() ? "" : " and ") + problem.parameter_names[j];
    throw InputError(fit_error(problem, "the data cannot constrain " + names +
                                            " separately (they change the model in the same way)"));
  }
  LeastSquaresFit fit;
  fit.chi_square = r.squaredNorm();
  fit.degrees_of_freedom = m - n;
  const double reduced = fit.chi_square / fit.degrees_of_freedom;
  const double scale = problem.known_errors ? std::max(1.0, reduced) : reduced;
  const Eigen::VectorXd inv_sv2 = sv.array().square().inverse();
  const Eigen::MatrixXd v = svd.matrixV();
  fit.covariance = scale * column.cwiseInverse().asDiagonal() * v * inv_sv2.asDiagonal() *
                   v.transpose() * column.cwiseInverse().asDiagonal();
  for (int j = 0; j < n; ++j) {
    const Estimate e{p[j], std::sqrt(std::max(0.0, fit.covariance(j, j)))};
    if (!(e.standard_error <= problem.max_relative_error * std::abs(e.value))) {
      std::ostringstream s;
      s.precision(4);
      s << "the data cannot constrain " << problem.parameter_names[j] << " (" << e.value
        << " +- " << e.standard_error << ")";
      throw InputError(fit_error(problem, s.str()));
    }
    fit.parameters.push_back(e);
  }
  return fit;
}

}  // namespace granrheo::meanfield
