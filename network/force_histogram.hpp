#pragma once
// Histograms of contact normal forces normalised as probability densities P(Fn), with linear
// or logarithmic bins (SPEC §5), and their rescaling F0 P(F) against F/F0.
#include <cstddef>
#include <span>
#include <vector>

namespace granrheo::network {

/// P(Fn) on bins: density_k = n_k / (N w_k), error_k = sqrt(n_k) / (N w_k), N = samples.
/// With every sample inside the edges, sum_k density_k w_k = 1.
struct ForceHistogram {
  std::vector<double> edges;          ///< [N] bin edges, strictly increasing (bins + 1)
  std::vector<double> centres;        ///< [N] arithmetic (linear bins) or geometric (log bins)
  std::vector<std::size_t> counts;    ///< n_k, forces in [edge_k, edge_k+1) (last bin closed)
  std::vector<double> density;        ///< [1/N] n_k / (N w_k)
  std::vector<double> density_error;  ///< [1/N] counting error sqrt(n_k) / (N w_k)
  std::size_t samples = 0;            ///< N, forces given (inside the edges or not)
  std::size_t outside = 0;            ///< forces outside [edges.front(), edges.back()]
};

/// `bins` equal bins on [low, high] [N]; InputError unless bins >= 1 and low < high.
std::vector<double> linear_edges(double low, double high, int bins);
/// `bins` bins of equal width in log F on [low, high] [N]; InputError unless bins >= 1 and
/// 0 < low < high.
std::vector<double> logarithmic_edges(double low, double high, int bins);

/// The histogram of `forces` [N] on the given edges (strictly increasing); centres geometric
/// when `geometric_centres`, arithmetic otherwise.
ForceHistogram histogram_on(std::span<const double> forces, std::vector<double> edges,
                            bool geometric_centres);

/// `bins` linear bins on [min(0, Fmin), Fmax]: every force inside, so the density integrates
/// to 1. InputError without forces.
ForceHistogram linear_force_histogram(std::span<const double> forces, int bins);
/// `bins` logarithmic bins on [Fmin, Fmax] of the positive forces: the density of the positive
/// forces (those <= 0 are left out of N and of `samples`). InputError without positive forces.
ForceHistogram logarithmic_force_histogram(std::span<const double> forces, int bins);

/// [-] n_k / N per bin: weights for meanfield::ForceShape::from_histogram(edges, ...) and
/// meanfield::histogram_average.
std::vector<double> bin_masses(const ForceHistogram& histogram);

/// The same histogram in units of a force scale F0 [N] > 0: edges and centres F/F0 [-],
/// density and its error F0 P(F) [-], so that a pure exponential of mean F0 gives exp(-x).
ForceHistogram rescaled(const ForceHistogram& histogram, double force_scale);

}  // namespace granrheo::network
