#pragma once
// The sample record of the shear stage (SPEC §4): one Sample per sampling window, and the
// series of them. Its columns are declared once, in sample_columns, and that declaration
// serves the series, the run file's table, the reading of a run file and the checkpoint.
#include <cstddef>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "rheometer/run_file.hpp"

namespace granrheo::rheometer {

/// Every observable of one sample (units in sample_columns).
struct Sample {
  double time = 0.0, strain = 0.0, gap = 0.0, top_velocity = 0.0;
  double tau_top = 0.0, p_top = 0.0, tau_bottom = 0.0, p_bottom = 0.0;  ///< [Pa] plate stresses
  double tau_bulk = 0.0, p_bulk = 0.0, sigma_xx = 0.0, sigma_yy = 0.0;  ///< [Pa] central bulk stress
  double kinetic_pressure = 0.0;                                       ///< [Pa] kinetic part of sigma_zz
  double volume_fraction = 0.0, volume_fraction_global = 0.0, shear_rate = 0.0, contacts_per_grain = 0.0;
  double kinetic_energy = 0.0, plate_velocity_z = 0.0, max_overlap = 0.0;
  /// Contact dynamics' solver over the window: mean Gauss-Seidel sweeps per step, the largest
  /// convergence measure a step ended at, the mean interpenetration (0 for other engines).
  double solver_sweeps = 0.0, solver_residual = 0.0, mean_overlap = 0.0;
  std::vector<double> velocity_profile, volume_fraction_profile;  ///< per bin
};

/// The samples of a run, one column per observable.
struct SampleSeries {
  std::vector<double> time, strain, gap, top_velocity;
  std::vector<double> tau_top, p_top, tau_bottom, p_bottom;  ///< [Pa] plate stresses
  std::vector<double> tau_bulk, p_bulk, sigma_xx, sigma_yy;  ///< [Pa] central bulk stress
  std::vector<double> kinetic_pressure;                      ///< [Pa] kinetic part of sigma_zz
  std::vector<double> volume_fraction, volume_fraction_global, shear_rate, contacts_per_grain;
  std::vector<double> kinetic_energy, plate_velocity_z, max_overlap;
  std::vector<double> solver_sweeps, solver_residual, mean_overlap;
  std::vector<std::vector<double>> velocity_profile, volume_fraction_profile;  ///< per sample, per bin

  std::size_t size() const { return strain.size(); }
  /// Appends one sample to every column.
  void push(Sample s);
  /// The scalar columns as a TimeSeries for the run file.
  TimeSeries table() const;
  /// The inverse of table(): the scalar columns of a run file's series (no profiles). Throws
  /// InputError naming a missing column.
  static SampleSeries from_table(const TimeSeries& t);
  /// The first `n` samples.
  SampleSeries prefix(std::size_t n) const;
};

/// One scalar column: its name in the run file (and the checkpoint), its unit, and where it
/// lives in a Sample and in the series.
struct SampleColumn {
  const char* name;
  const char* unit;
  double Sample::*value;
  std::vector<double> SampleSeries::*column;
  /// Absent from run files of earlier versions (read as zeros there).
  bool optional = false;
};

/// The scalar columns, in the run file's order.
inline constexpr SampleColumn sample_columns[] = {
    {"time", "s", &Sample::time, &SampleSeries::time},
    {"strain", "-", &Sample::strain, &SampleSeries::strain},
    {"gap", "m", &Sample::gap, &SampleSeries::gap},
    {"top_velocity", "m/s", &Sample::top_velocity, &SampleSeries::top_velocity},
    {"shear_stress_top", "Pa", &Sample::tau_top, &SampleSeries::tau_top},
    {"pressure_top", "Pa", &Sample::p_top, &SampleSeries::p_top},
    {"shear_stress_bottom", "Pa", &Sample::tau_bottom, &SampleSeries::tau_bottom},
    {"pressure_bottom", "Pa", &Sample::p_bottom, &SampleSeries::p_bottom},
    {"shear_stress_bulk", "Pa", &Sample::tau_bulk, &SampleSeries::tau_bulk},
    {"pressure_bulk", "Pa", &Sample::p_bulk, &SampleSeries::p_bulk},
    {"sigma_xx_bulk", "Pa", &Sample::sigma_xx, &SampleSeries::sigma_xx},
    {"sigma_yy_bulk", "Pa", &Sample::sigma_yy, &SampleSeries::sigma_yy},
    {"kinetic_pressure_bulk", "Pa", &Sample::kinetic_pressure, &SampleSeries::kinetic_pressure},
    {"volume_fraction", "-", &Sample::volume_fraction, &SampleSeries::volume_fraction},
    {"volume_fraction_global", "-", &Sample::volume_fraction_global, &SampleSeries::volume_fraction_global},
    {"shear_rate", "1/s", &Sample::shear_rate, &SampleSeries::shear_rate},
    {"contacts_per_grain", "-", &Sample::contacts_per_grain, &SampleSeries::contacts_per_grain},
    {"kinetic_energy", "J", &Sample::kinetic_energy, &SampleSeries::kinetic_energy},
    {"plate_velocity_z", "m/s", &Sample::plate_velocity_z, &SampleSeries::plate_velocity_z},
    {"max_overlap_fraction", "-", &Sample::max_overlap, &SampleSeries::max_overlap},
    {"solver_sweeps", "-", &Sample::solver_sweeps, &SampleSeries::solver_sweeps, true},
    {"solver_residual", "-", &Sample::solver_residual, &SampleSeries::solver_residual, true},
    {"mean_overlap_fraction", "-", &Sample::mean_overlap, &SampleSeries::mean_overlap, true},
};

/// Saves or loads every column (Archive: rheometer/checkpoint_archive.hpp), checking on load
/// that they have one length.
template <class Archive>
void serialize(Archive& ar, SampleSeries& s) {
  for (const SampleColumn& c : sample_columns) ar(c.name, s.*c.column);
  ar("velocity_profile", s.velocity_profile), ar("volume_fraction_profile", s.volume_fraction_profile);
  if constexpr (Archive::loading) {
    bool equal = s.velocity_profile.size() == s.size() && s.volume_fraction_profile.size() == s.size();
    for (const SampleColumn& c : sample_columns) equal = equal && (s.*c.column).size() == s.size();
    if (!equal) throw InputError("checkpoint: the sample columns have different lengths (damaged file)");
  }
}

}  // namespace granrheo::rheometer
