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

/// Checks a histogram of normal forces: bin edges strictly increasing and >= 0, one weight
/// >= 0 per bin, a positive total; throws InputError naming the first fault.
void require_valid_histogram(std::span<const double> edges, std::span<const double> weights);

/// Checks measured normal forces: at least one, each finite and >= 0.
void require_valid_forces(std::span<const double> normal_forces);

/// Shape of the normal-force distribution P(Fn) scaled to unit mean: P(Fn) = p(Fn/F0)/F0.
/// Exponential (Eq. 7), or a continuous piecewise-linear density made from a measured
/// histogram. Continuity matters: with a density that jumps at the bin edges, d mu~_p/d F0 jumps
/// too, and the folds of the volume-imposed curves (zeros of a derivative) become spurious.
class ForceShape {
 public:
  /// Eq. (7): p(f) = exp(-f).
  static ForceShape exponential();
  /// A histogram of normal forces in any unit: bin edges and one weight per bin (counts or
  /// masses; see require_valid_histogram). The density is interpolated linearly between the
  /// bin centres (extrapolated to the outer edges, clipped at 0), then scaled to unit mass and
  /// unit mean; a single bin stays uniform.
  static ForceShape from_histogram(std::span<const double> edges, std::span<const double> weights);
  /// Measured normal forces (any unit, >= 0) binned into `bins` equal bins on [0, max].
  static ForceShape from_samples(std::span<const double> normal_forces, int bins = 64);

  bool is_exponential() const { return nodes_.empty(); }
  /// Abscissae f = Fn/F0 of the piecewise-linear density (empty for the exponential).
  const std::vector<double>& nodes() const { return nodes_; }
  /// p(f) at the nodes: continuous, piecewise linear, unit mass and unit mean.
  const std::vector<double>& densities() const { return densities_; }

 private:
  std::vector<double> nodes_;
  std::vector<double> densities_;
};

}  // namespace granrheo::meanfield
