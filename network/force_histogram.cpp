#include "network/force_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.hpp"

namespace granrheo::network {

std::vector<double> linear_edges(double low, double high, int bins) {
  require(bins >= 1, "network histogram bins", bins, ">= 1");
  require(std::isfinite(low) && std::isfinite(high) && low < high, "network histogram range",
          std::to_string(low) + " .. " + std::to_string(high) + " N", "low < high, finite");
  std::vector<double> edges(static_cast<std::size_t>(bins) + 1);
  for (int k = 0; k <= bins; ++k) edges[k] = low + (high - low) * k / bins;
  edges.back() = high;
  return edges;
}

std::vector<double> logarithmic_edges(double low, double high, int bins) {
  require(bins >= 1, "network histogram bins", bins, ">= 1");
  require(std::isfinite(low) && std::isfinite(high) && low > 0.0 && low < high,
          "network logarithmic histogram range",
          std::to_string(low) + " .. " + std::to_string(high) + " N", "0 < low < high, finite");
  std::vector<double> edges(static_cast<std::size_t>(bins) + 1);
  const double ratio = std::log(high / low);
  for (int k = 0; k <= bins; ++k) edges[k] = low * std::exp(ratio * k / bins);
  edges.front() = low;
  edges.back() = high;
  return edges;
}

ForceHistogram histogram_on(std::span<const double> forces, std::vector<double> edges,
                            bool geometric_centres) {
  require(edges.size() >= 2, "network histogram edges", edges.size(), ">= 2");
  for (std::size_t k = 1; k < edges.size(); ++k)
    require(edges[k] > edges[k - 1], "network histogram edge[" + std::to_string(k) + "]",
            edges[k], "> the previous edge (strictly increasing)");
  if (geometric_centres)
    require(edges.front() > 0.0, "network histogram edge[0]", edges.front(),
            "> 0 N for geometric centres");
  ForceHistogram h;
  const std::size_t bins = edges.size() - 1;
  h.edges = std::move(edges);
  h.counts.assign(bins, 0);
  h.samples = forces.size();
  for (const double f : forces) {
    if (!(f >= h.edges.front() && f <= h.edges.back())) {
      ++h.outside;
      continue;
    }
    const auto upper = std::upper_bound(h.edges.begin(), h.edges.end(), f);
    const auto k = std::min(static_cast<std::size_t>(upper - h.edges.begin()) - 1, bins - 1);
    ++h.counts[k];
  }
  const double n = static_cast<double>(h.samples);
  for (std::size_t k = 0; k < bins; ++k) {
    const double lo = h.edges[k], hi = h.edges[k + 1], width = hi - lo;
    h.centres.push_back(geometric_centres ? std::sqrt(lo * hi) : 0.5 * (lo + hi));
    const double c = static_cast<double>(h.counts[k]);
    h.density.push_back(n > 0.0 ? c / (n * width) : 0.0);
    h.density_error.push_back(n > 0.0 ? std::sqrt(c) / (n * width) : 0.0);
  }
  return h;
}

ForceHistogram linear_force_histogram(std::span<const double> forces, int bins) {
  require(!forces.empty(), "network linear histogram forces", 0, "at least one force");
  const auto [lo_it, hi_it] = std::minmax_element(forces.begin(), forces.end());
  const double low = std::min(0.0, *lo_it);
  double high = *hi_it;
  // All forces equal to the lower edge (e.g. all zero): one bin must still have a width.
  if (!(high > low)) high = low + (low != 0.0 ? 1e-6 * std::abs(low) : 1.0);
  return histogram_on(forces, linear_edges(low, high, bins), false);
}

ForceHistogram logarithmic_force_histogram(std::span<const double> forces, int bins) {
  std::vector<double> positive;
  positive.reserve(forces.size());
  for (const double f : forces)
    if (f > 0.0) positive.push_back(f);
  require(!positive.empty(), "network logarithmic histogram forces", 0, "at least one force > 0 N");
  const auto [lo_it, hi_it] = std::minmax_element(positive.begin(), positive.end());
  double low = *lo_it, high = *hi_it;
  if (!(high > low)) low *= 1.0 - 1e-6, high *= 1.0 + 1e-6;
  return histogram_on(positive, logarithmic_edges(low, high, bins), true);
}

std::vector<double> bin_masses(const ForceHistogram& histogram) {
  std::vector<double> masses;
  masses.reserve(histogram.counts.size());
  const double n = static_cast<double>(histogram.samples);
  for (const std::size_t c : histogram.counts) masses.push_back(n > 0.0 ? static_cast<double>(c) / n : 0.0);
  return masses;
}

ForceHistogram rescaled(const ForceHistogram& histogram, double force_scale) {
  require(std::isfinite(force_scale) && force_scale > 0.0, "network rescaling force F0",
          force_scale, "> 0 N, finite");
  ForceHistogram h = histogram;
  for (double& e : h.edges) e /= force_scale;
  for (double& c : h.centres) c /= force_scale;
  for (double& d : h.density) d *= force_scale;
  for (double& d : h.density_error) d *= force_scale;
  return h;
}

}  // namespace granrheo::network
