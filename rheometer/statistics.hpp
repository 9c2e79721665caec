#pragma once
// Statistics of correlated time series: means with block-averaged standard errors
// (Flyvbjerg & Petersen 1989) and detection of the initial transient (MSER-5, White 1997).
#include <cstddef>
#include <vector>

namespace granrheo::rheometer {

struct MeanWithError {
  double mean = 0.0;
  double error = 0.0;       ///< standard error of the mean, correlations included
  std::size_t samples = 0;
};

/// Mean of x[first, end) and its standard error from block averaging: the samples are
/// averaged in blocks of 1, 2, 4, ... and the error of the mean is estimated from each level
/// with at least `min_blocks` blocks; the largest estimate is returned (conservative: it is
/// the plateau once blocks are longer than the correlation time).
MeanWithError block_average(const std::vector<double>& x, std::size_t first = 0,
                            std::size_t min_blocks = 16);

/// Index of the first sample of the steady state by MSER-5: the series is averaged in
/// batches of 5 and truncated where the marginal standard error of the rest is smallest;
/// the truncation is searched in the first half only.
std::size_t mser_truncation(const std::vector<double>& x);

/// Least-squares line y = a + b x; r2 is the coefficient of determination.
struct LineFit {
  double intercept = 0.0, slope = 0.0, r2 = 0.0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace granrheo::rheometer
