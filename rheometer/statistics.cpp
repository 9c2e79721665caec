#include "rheometer/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granrheo::rheometer {

MeanWithError block_average(const std::vector<double>& x, std::size_t first, std::size_t min_blocks) {
  MeanWithError r;
  if (first >= x.size()) return r;
  std::vector<double> level(x.begin() + static_cast<std::ptrdiff_t>(first), x.end());
  r.samples = level.size();
  double sum = 0.0;
  for (double v : level) sum += v;
  r.mean = sum / static_cast<double>(level.size());
  double worst = 0.0;
  while (level.size() >= std::max<std::size_t>(min_blocks, 2)) {
    const double n = static_cast<double>(level.size());
    double mean = 0.0, var = 0.0;
    for (double v : level) mean += v;
    mean /= n;
    for (double v : level) var += (v - mean) * (v - mean);
    var /= n - 1.0;
    worst = std::max(worst, std::sqrt(var / n));
    std::vector<double> next(level.size() / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (level[2 * k] + level[2 * k + 1]);
    level.swap(next);
  }
  if (worst == 0.0 && r.samples > 1) {  // too few samples for blocking: plain estimate
    double var = 0.0;
    for (std::size_t k = first; k < x.size(); ++k) var += (x[k] - r.mean) * (x[k] - r.mean);
    worst = std::sqrt(var / (static_cast<double>(r.samples) - 1.0) / static_cast<double>(r.samples));
  }
  r.error = worst;
  return r;
}

std::size_t mser_truncation(const std::vector<double>& x) {
  constexpr std::size_t batch = 5;
  const std::size_t nb = x.size() / batch;
  if (nb < 4) return 0;
  std::vector<double> b(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    double s = 0.0;
    for (std::size_t q = 0; q < batch; ++q) s += x[k * batch + q];
    b[k] = s / batch;
  }
  // Suffix sums give each truncation's mean and variance in O(1).
  std::vector<double> s1(nb + 1, 0.0), s2(nb + 1, 0.0);
  for (std::size_t k = nb; k-- > 0;) {
    s1[k] = s1[k + 1] + b[k];
    s2[k] = s2[k + 1] + b[k] * b[k];
  }
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_d = 0;
  for (std::size_t d = 0; d <= nb / 2; ++d) {
    const double m = static_cast<double>(nb - d);
    const double mean = s1[d] / m;
    const double ss = std::max(0.0, s2[d] - m * mean * mean);
    const double mser = ss / (m * m);
    if (mser < best) best = mser, best_d = d;
  }
  return best_d * batch;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return f;
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < n; ++k) mx += x[k], my += y[k];
  mx /= static_cast<double>(n), my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
    syy += (y[k] - my) * (y[k] - my);
  }
  if (sxx <= 0.0) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  f.r2 = syy > 0.0 ? sxy * sxy / (sxx * syy) : 1.0;
  return f;
}

}  // namespace granrheo::rheometer
