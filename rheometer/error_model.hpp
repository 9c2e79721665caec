#pragma once
// What accuracy costs (docs/accuracy.md): the error of a run against the most accurate one,
// split into its systematic part (a difference of means, with its statistical uncertainty)
// and its statistical part (the run's own standard error), power laws fitted to either, and
// the Pareto front of error against cost.
#include <cstddef>
#include <vector>

namespace granrheo::rheometer {

/// One run's steady value: mean and standard error, and what the run cost.
struct MeasuredValue {
  double mean = 0.0;
  double error = 0.0;        ///< standard error (block averaging)
  double cpu_seconds = 0.0;
};

/// The error of `run` against `reference`, relative to |reference.mean|.
struct RelativeError {
  double systematic = 0.0;        ///< (run - reference) / |reference|, signed
  double systematic_error = 0.0;  ///< its standard error: sqrt(err_run^2 + err_ref^2) / |reference|
  double statistical = 0.0;       ///< err_run / |run|
  /// The systematic error is resolved: |systematic| > 2 systematic_error.
  bool resolved() const;
  /// [-] 95% upper bound on |systematic|: |systematic| + 2 systematic_error.
  double upper_bound() const;
};
/// `same`: the run is the reference itself (systematic error 0 +- 0).
RelativeError relative_error(const MeasuredValue& run, const MeasuredValue& reference, bool same = false);

/// y = prefactor * x^exponent, fitted in log space.
struct PowerLaw {
  double prefactor = 0.0;
  double exponent = 0.0;
  double exponent_error = 0.0;  ///< standard error of the exponent (from the residuals; 0 for 2 points)
  std::size_t points = 0;
  double operator()(double x) const;
  /// x where the law reaches y (x = (y / prefactor)^(1 / exponent)).
  double inverse(double y) const;
};
/// Weighted least squares of ln y = ln A + p ln x over the points with x > 0 and y > 0, each
/// weighted by (y / sigma)^2 (sigma <= 0: weight 1), the inverse variance of ln y. Throws
/// InputError with fewer than two usable points or all x equal.
PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& sigma = {});

/// Indices, by increasing cost, of the points no other point beats in both cost and error
/// (lower or equal in both, lower in one).
std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error);

}  // namespace granrheo::rheometer
