#include "meanfield/force_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.hpp"

namespace granrheo::meanfield {

double MeanForceLaw::ratio(double inertial_number) const {
  return constant + inertial * inertial_number * inertial_number;
}

ForceShape ForceShape::exponential() { return {}; }

void require_valid_histogram(std::span<const double> edges, std::span<const double> weights) {
  require(!weights.empty(), "force histogram bins", weights.size(), ">= 1 (the histogram is empty)");
  require(edges.size() == weights.size() + 1, "force histogram edges", edges.size(),
          "one more than the bins (" + std::to_string(weights.size() + 1) + ")");
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const std::string key = "force histogram edge[" + std::to_string(k) + "]";
    require(std::isfinite(edges[k]) && edges[k] >= 0.0, key, edges[k],
            ">= 0 (normal forces are not negative)");
    if (k > 0) require(edges[k] > edges[k - 1], key, edges[k], "> the previous edge (strictly increasing)");
  }
  double total = 0.0;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    require(std::isfinite(weights[k]) && weights[k] >= 0.0,
            "force histogram weight[" + std::to_string(k) + "]", weights[k], ">= 0");
    total += weights[k];
  }
  require(total > 0.0, "force histogram total weight", total, "> 0 (the histogram is empty)");
}

ForceShape ForceShape::from_histogram(std::span<const double> edges,
                                      std::span<const double> weights) {
  require_valid_histogram(edges, weights);
  const std::size_t n = weights.size();
  std::vector<double> x, y;
  if (n == 1) {
    x = {edges[0], edges[1]};
    y = {1.0, 1.0};
  } else {
    std::vector<double> centre(n), density(n);
    for (std::size_t k = 0; k < n; ++k) {
      centre[k] = 0.5 * (edges[k] + edges[k + 1]);
      density[k] = weights[k] / (edges[k + 1] - edges[k]);
    }
    auto extrapolate = [&](std::size_t a, std::size_t b, double at) {
      return std::max(0.0, density[a] + (density[b] - density[a]) * (at - centre[a]) / (centre[b] - centre[a]));
    };
    x.push_back(edges[0]);
    y.push_back(extrapolate(0, 1, edges[0]));
    for (std::size_t k = 0; k < n; ++k) {
      x.push_back(centre[k]);
      y.push_back(density[k]);
    }
    x.push_back(edges[n]);
    y.push_back(extrapolate(n - 1, n - 2, edges[n]));
  }
  // Mass and first moment of the piecewise-linear density (exact for each trapezoid).
  double mass = 0.0, moment = 0.0;
  for (std::size_t j = 0; j + 1 < x.size(); ++j) {
    const double h = x[j + 1] - x[j];
    mass += 0.5 * h * (y[j] + y[j + 1]);
    moment += h * (y[j] * (2 * x[j] + x[j + 1]) + y[j + 1] * (x[j] + 2 * x[j + 1])) / 6.0;
  }
  require(mass > 0.0 && moment > 0.0, "force histogram mean force", moment / mass,
          "> 0 (all the weight sits at zero force)");
  const double mean = moment / mass;
  ForceShape shape;
  for (std::size_t j = 0; j < x.size(); ++j) {
    shape.nodes_.push_back(x[j] / mean);
    shape.densities_.push_back(y[j] * mean / mass);
  }
  return shape;
}

void require_valid_forces(std::span<const double> normal_forces) {
  require(!normal_forces.empty(), "normal force samples", normal_forces.size(),
          ">= 1 (no contacts given)");
  for (std::size_t k = 0; k < normal_forces.size(); ++k)
    require(std::isfinite(normal_forces[k]) && normal_forces[k] >= 0.0,
            "normal force sample[" + std::to_string(k) + "]", normal_forces[k],
            ">= 0 N (normal forces are not negative)");
}

ForceShape ForceShape::from_samples(std::span<const double> normal_forces, int bins) {
  require_valid_forces(normal_forces);
  require(bins >= 1, "force histogram bins", bins, ">= 1");
  const double largest = *std::max_element(normal_forces.begin(), normal_forces.end());
  require(largest > 0.0, "largest normal force sample", largest, "> 0 (all forces are zero)");
  std::vector<double> edges(bins + 1), weights(bins, 0.0);
  for (int k = 0; k <= bins; ++k) edges[k] = largest * k / bins;
  for (double f : normal_forces)
    weights[std::min(bins - 1, static_cast<int>(f / largest * bins))] += 1.0;
  return from_histogram(edges, weights);
}

}  // namespace granrheo::meanfield
