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

ForceShape ForceShape::from_histogram(std::span<const double> edges,
                                      std::span<const double> weights) {
  require(!weights.empty(), "force histogram bins", weights.size(), ">= 1 (the histogram is empty)");
  require(edges.size() == weights.size() + 1, "force histogram edges", edges.size(),
          "one more than the bins (" + std::to_string(weights.size() + 1) + ")");
  double total = 0.0, first_moment = 0.0;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const std::string key = "force histogram edge[" + std::to_string(k) + "]";
    require(std::isfinite(edges[k]) && edges[k] >= 0.0, key, edges[k],
            ">= 0 (normal forces are not negative)");
    if (k > 0) require(edges[k] > edges[k - 1], key, edges[k], "> the previous edge (strictly increasing)");
  }
  for (std::size_t k = 0; k < weights.size(); ++k) {
    require(std::isfinite(weights[k]) && weights[k] >= 0.0,
            "force histogram weight[" + std::to_string(k) + "]", weights[k], ">= 0");
    total += weights[k];
    first_moment += weights[k] * 0.5 * (edges[k] + edges[k + 1]);
  }
  require(total > 0.0, "force histogram total weight", total, "> 0 (the histogram is empty)");
  require(first_moment > 0.0, "force histogram mean force", first_moment / total, "> 0");
  const double mean = first_moment / total;
  ForceShape shape;
  shape.source_mean_ = mean;
  shape.edges_.reserve(edges.size());
  for (double e : edges) shape.edges_.push_back(e / mean);
  for (double w : weights) shape.masses_.push_back(w / total);
  return shape;
}

ForceShape ForceShape::from_samples(std::span<const double> normal_forces, int bins) {
  require(!normal_forces.empty(), "normal force samples", normal_forces.size(),
          ">= 1 (no contacts given)");
  require(bins >= 1, "force histogram bins", bins, ">= 1");
  double largest = 0.0;
  for (std::size_t k = 0; k < normal_forces.size(); ++k) {
    require(std::isfinite(normal_forces[k]) && normal_forces[k] >= 0.0,
            "normal force sample[" + std::to_string(k) + "]", normal_forces[k],
            ">= 0 N (normal forces are not negative)");
    largest = std::max(largest, normal_forces[k]);
  }
  require(largest > 0.0, "largest normal force sample", largest, "> 0 (all forces are zero)");
  std::vector<double> edges(bins + 1), weights(bins, 0.0);
  for (int k = 0; k <= bins; ++k) edges[k] = largest * k / bins;
  for (double f : normal_forces)
    weights[std::min(bins - 1, static_cast<int>(f / largest * bins))] += 1.0;
  return from_histogram(edges, weights);
}

}  // namespace granrheo::meanfield
