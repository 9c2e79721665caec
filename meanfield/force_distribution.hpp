#pragma once
// Distribution of contact normal forces assumed by the mean-field model (seed paper Eqs. 7-8,
// Appendix Fig. 5): its mean F0 as a function of I and P d^2, and its shape at unit mean, either
// the exponential of Eq. (7) or a measured histogram (e.g. from the contact network).
#include <span>
#include <vector>

namespace granrheo::meanfield {

/// Eq. (8): F0 / (P d^2) = constant + inertial I^2 (paper: 1.2 + 23 I^2).
struct MeanForceLaw {
  double constant = 1.2;   ///< [-] F0/(P d^2) at I -> 0
  double inertial = 23.0;  ///< [-] coefficient of I^2

  /// [-] F0 / (P d^2) at the inertial number I >= 0.
  double ratio(double inertial_number) const;
};

/// Shape of the normal-force distribution P(Fn) scaled to unit mean: P(Fn) = p(Fn/F0)/F0.
/// Exponential (Eq. 7) or piecewise uniform from a measured histogram.
class ForceShape {
 public:
  /// Eq. (7): p(f) = exp(-f).
  static ForceShape exponential();
  /// A histogram of normal forces in any unit: bin edges (strictly increasing, >= 0) and one
  /// non-negative weight per bin (counts or probability masses; normalised here). The shape is
  /// uniform within each bin and rescaled so that its mean is 1.
  static ForceShape from_histogram(std::span<const double> edges, std::span<const double> weights);
  /// Measured normal forces (any unit, >= 0) binned into `bins` equal bins on [0, max].
  static ForceShape from_samples(std::span<const double> normal_forces, int bins = 64);

  bool is_exponential() const { return edges_.empty(); }
  /// Bin edges in units of the mean force (empty for the exponential).
  const std::vector<double>& edges() const { return edges_; }
  /// Probability mass of each bin (sums to 1; empty for the exponential).
  const std::vector<double>& masses() const { return masses_; }
  /// Mean force of the histogram in its own unit (1 for the exponential).
  double source_mean() const { return source_mean_; }

 private:
  std::vector<double> edges_;
  std::vector<double> masses_;
  double source_mean_ = 1.0;
};

}  // namespace granrheo::meanfield
