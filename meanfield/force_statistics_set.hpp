#pragma once
// Measured contact-force statistics for the mean field (seed paper Eqs. 7-8, Fig. 5), in place
// of the paper's exponential P(Fn) and F0 = P d^2 (1.2 + 23 I^2): the mean normal force
// <Fn>/(P d^2) measured at several I with its fit in the form of Eq. (8) (with covariance),
// and the shape of P(Fn/<Fn>) pooled over the runs. Read and written as a TOML file
// (docs/meanfield.md, "Force statistics files"); fig5 writes DIR/forces.toml.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "meanfield/force_distribution.hpp"

namespace granrheo::meanfield {

/// <Fn>/(P d^2) of one pressure-imposed run.
struct MeasuredMeanForce {
  double inertial_number = 0.0;  ///< [-] I
  double ratio = 0.0;            ///< [-] <Fn>/(P d^2)
  double ratio_error = 0.0;      ///< [-] its standard error (0: unknown)
  double mu_p = 0.0;             ///< [-] the run's friction coefficient (for the record)
  double pressure = 0.0;         ///< [Pa] the run's P (for the record)
};

struct ForceStatisticsSet {
  std::string name;    ///< e.g. "fig5 quick"
  std::string origin;  ///< where the data came from
  MeanForceLaw mean_force;                 ///< fitted constant + inertial I^2
  Eigen::MatrixXd mean_force_covariance;   ///< 2 x 2, of (constant, inertial)
  double chi_square = 0.0;
  int degrees_of_freedom = 0;
  bool inertial_held = false;  ///< the fit's I^2 term came out negative and was held at 0
  std::vector<MeasuredMeanForce> points;
  std::vector<double> shape_edges;    ///< [-] bin edges of f = Fn/<Fn>; empty: exponential shape
  std::vector<double> shape_weights;  ///< contacts per bin
  std::size_t shape_contacts = 0;     ///< contacts pooled
  std::size_t shape_beyond = 0;       ///< contacts beyond the last edge (left out)

  /// The measured shape (ForceShape::from_histogram), or the exponential when there is none.
  ForceShape shape() const;
};

/// The statistics of measured runs: Eq. (8)'s form fitted to `points` (weighted by their
/// errors when all are known; a negative I^2 term is held at 0, the bound of the form), and the shape pooled from each run's normal forces divided by
/// that run's mean (`normalised_forces`, f = Fn/<Fn>), binned on [0, f_max] in `bins` bins.
/// InputError for fewer than 3 points at 2 different I, or no forces.
ForceStatisticsSet measure_force_statistics(std::vector<MeasuredMeanForce> points,
                                            const std::vector<double>& normalised_forces, double f_max = 8.0,
                                            int bins = 64);

/// The file's text (TOML, format "granrheo-forces" version 1).
std::string force_statistics_toml(const ForceStatisticsSet& set);
void write_force_statistics_file(const std::string& path, const ForceStatisticsSet& set);
/// Reads such a file; an InputError naming the file and key for anything missing or invalid.
ForceStatisticsSet read_force_statistics_file(const std::string& path);
ForceStatisticsSet parse_force_statistics(const std::string& text, const std::string& source);

}  // namespace granrheo::meanfield
