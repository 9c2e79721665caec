#pragma once
// A table y(x) interpolated by a monotone cubic (Fritsch & Carlson 1980: no overshoot,
// monotone wherever the table is), constant beyond its first and last abscissae. The friction
// laws tabulated against the normal force or the sliding speed use it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"

namespace granrheo::contact {

class MonotoneCubic {
 public:
  /// How the table is named in messages, and the smallest value allowed.
  struct Names {
    std::string table;   ///< e.g. "friction.table"
    std::string x, y;    ///< e.g. "force", "mu"
    std::string x_unit;  ///< e.g. "N"
    double y_min = -std::numeric_limits<double>::infinity();
  };

  /// At least 2 points, x strictly increasing and >= 0, y >= names.y_min, all finite; throws
  /// InputError naming the entry otherwise.
  MonotoneCubic(std::vector<double> x, std::vector<double> y, const Names& n) : x_(std::move(x)), y_(std::move(y)) {
    require(x_.size() >= 2, n.table + ".points", x_.size(), ">= 2");
    require(y_.size() == x_.size(), n.table + "." + n.y + " values", y_.size(),
            "as many as " + n.x + " values (" + std::to_string(x_.size()) + ")");
    const bool floor = std::isfinite(n.y_min);
    for (std::size_t k = 0; k < x_.size(); ++k) {
      std::string at(1, '[');
      at += std::to_string(k);
      at += ']';
      require(std::isfinite(x_[k]) && x_[k] >= 0.0, n.table + "." + n.x + at, x_[k], ">= 0 " + n.x_unit + ", finite");
      require(std::isfinite(y_[k]) && (!floor || y_[k] >= n.y_min), n.table + "." + n.y + at, y_[k],
              floor ? ">= " + shortest(n.y_min) + ", finite" : std::string("finite"));
      if (k > 0)
        require(x_[k] > x_[k - 1], n.table + "." + n.x + at, x_[k],
                "> the previous " + n.x + " " + std::to_string(x_[k - 1]) + " " + n.x_unit + " (strictly increasing)");
    }
    slopes_ = fritsch_carlson_slopes(x_, y_);
  }

  double operator()(double x) const {
    if (!(x > x_.front())) return y_.front();
    if (x >= x_.back()) return y_.back();
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
    const double h = x_[k + 1] - x_[k];
    const double t = (x - x_[k]) / h;
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * y_[k] + (t3 - 2 * t2 + t) * h * slopes_[k] + (-2 * t3 + 3 * t2) * y_[k + 1] +
           (t3 - t2) * h * slopes_[k + 1];
  }

  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  static std::string shortest(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  /// Three-point tangents, zero at local extrema and on flat intervals, limited to
  /// alpha^2 + beta^2 <= 9 so that each cubic piece stays monotone.
  static std::vector<double> fritsch_carlson_slopes(const std::vector<double>& f, const std::vector<double>& m) {
    const std::size_t n = f.size();
    std::vector<double> secant(n - 1), slope(n);
    for (std::size_t k = 0; k + 1 < n; ++k) secant[k] = (m[k + 1] - m[k]) / (f[k + 1] - f[k]);
    slope.front() = secant.front();
    slope.back() = secant.back();
    for (std::size_t k = 1; k + 1 < n; ++k)
      slope[k] = secant[k - 1] * secant[k] > 0.0 ? 0.5 * (secant[k - 1] + secant[k]) : 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      if (secant[k] == 0.0) {
        slope[k] = slope[k + 1] = 0.0;
        continue;
      }
      const double alpha = slope[k] / secant[k], beta = slope[k + 1] / secant[k];
      const double r2 = alpha * alpha + beta * beta;
      if (r2 > 9.0) {
        const double tau = 3.0 / std::sqrt(r2);
        slope[k] = tau * alpha * secant[k];
        slope[k + 1] = tau * beta * secant[k];
      }
    }
    return slope;
  }

  std::vector<double> x_, y_;
  std::vector<double> slopes_;  ///< dy/dx at the nodes
};

}  // namespace granrheo::contact
