#include "rheometer/error_model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.hpp"

namespace granrheo::rheometer {

bool RelativeError::resolved() const { return std::abs(systematic) > 2.0 * systematic_error; }
double RelativeError::upper_bound() const { return std::abs(systematic) + 2.0 * systematic_error; }

RelativeError relative_error(const MeasuredValue& run, const MeasuredValue& reference, bool same) {
  RelativeError e;
  const double scale = std::abs(reference.mean);
  e.statistical = run.mean != 0.0 ? run.error / std::abs(run.mean) : 0.0;
  if (same || scale == 0.0) return e;
  e.systematic = (run.mean - reference.mean) / scale;
  e.systematic_error = std::hypot(run.error, reference.error) / scale;
  return e;
}

double PowerLaw::operator()(double x) const { return prefactor * std::pow(x, exponent); }
double PowerLaw::inverse(double y) const { return std::pow(y / prefactor, 1.0 / exponent); }

PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  std::vector<double> lx, ly, w;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (!(x[k] > 0.0) || !(y[k] > 0.0) || !std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    lx.push_back(std::log(x[k]));
    ly.push_back(std::log(y[k]));
    const double s = k < sigma.size() ? sigma[k] : 0.0;
    w.push_back(s > 0.0 ? (y[k] / s) * (y[k] / s) : 1.0);
  }
  if (lx.size() < 2) throw InputError("power-law fit: fewer than two points with positive values");
  const double sw = std::accumulate(w.begin(), w.end(), 0.0);
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < lx.size(); ++k) mx += w[k] * lx[k], my += w[k] * ly[k];
  mx /= sw, my /= sw;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < lx.size(); ++k) sxx += w[k] * (lx[k] - mx) * (lx[k] - mx), sxy += w[k] * (lx[k] - mx) * (ly[k] - my);
  if (!(sxx > 0.0)) throw InputError("power-law fit: all points at the same x");
  PowerLaw f;
  f.points = lx.size();
  f.exponent = sxy / sxx;
  f.prefactor = std::exp(my - f.exponent * mx);
  if (lx.size() > 2) {
    double chi2 = 0.0;
    for (std::size_t k = 0; k < lx.size(); ++k) {
      const double r = ly[k] - (my + f.exponent * (lx[k] - mx));
      chi2 += w[k] * r * r;
    }
    f.exponent_error = std::sqrt(chi2 / (static_cast<double>(lx.size()) - 2.0) / sxx);
  }
  return f;
}

std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error) {
  std::vector<std::size_t> order(std::min(cost.size(), error.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cost[a] != cost[b] ? cost[a] < cost[b] : error[a] < error[b];
  });
  std::vector<std::size_t> front;
  double best = INFINITY;
  for (std::size_t k : order)
    if (error[k] < best) {
      front.push_back(k);
      best = error[k];
    }
  return front;
}

}  // namespace granrheo::rheometer
