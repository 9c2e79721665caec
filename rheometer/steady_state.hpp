#pragma once
// From the sampled time series of a run to steady-state results with error bars (SPEC §4):
// transient detection, means over strain with block-averaged errors, ratios (mu, I, the
// Bagnold-rescaled stresses) with errors by linearisation, the mean profiles and their fit.
#include <string>
#include <vector>

#include "core/errors.hpp"

#include "rheometer/run_file.hpp"

namespace granrheo::rheometer {

/// Samples of one run, one entry per sample (equal strain intervals).
struct SampleSeries {
  std::vector<double> time, strain, gap, top_velocity;
  std::vector<double> tau_top, p_top, tau_bottom, p_bottom;  ///< [Pa] plate stresses
  std::vector<double> tau_bulk, p_bulk, sigma_xx, sigma_yy;  ///< [Pa] central bulk stress
  std::vector<double> kinetic_pressure;                      ///< [Pa] kinetic part of sigma_zz
  std::vector<double> volume_fraction, volume_fraction_global, shear_rate, contacts_per_grain;
  std::vector<double> kinetic_energy, plate_velocity_z, max_overlap;
  std::vector<std::vector<double>> velocity_profile, volume_fraction_profile;  ///< per sample, per bin

  std::size_t size() const { return strain.size(); }
  /// The scalar columns as a TimeSeries for the run file.
  TimeSeries table() const;
  /// The inverse of table(): the scalar columns of a run file's series (no profiles). Throws
  /// InputError naming a missing column.
  static SampleSeries from_table(const TimeSeries& t);
  /// The first `n` samples.
  SampleSeries prefix(std::size_t n) const;
};

/// Saves or loads every column (Archive: rheometer/checkpoint_archive.hpp).
template <class Archive>
void serialize(Archive& ar, SampleSeries& s) {
  ar("time", s.time), ar("strain", s.strain), ar("gap", s.gap), ar("top_velocity", s.top_velocity);
  ar("tau_top", s.tau_top), ar("p_top", s.p_top), ar("tau_bottom", s.tau_bottom), ar("p_bottom", s.p_bottom);
  ar("tau_bulk", s.tau_bulk), ar("p_bulk", s.p_bulk), ar("sigma_xx", s.sigma_xx), ar("sigma_yy", s.sigma_yy);
  ar("kinetic_pressure", s.kinetic_pressure), ar("volume_fraction", s.volume_fraction);
  ar("volume_fraction_global", s.volume_fraction_global), ar("shear_rate", s.shear_rate);
  ar("contacts_per_grain", s.contacts_per_grain), ar("kinetic_energy", s.kinetic_energy);
  ar("plate_velocity_z", s.plate_velocity_z), ar("max_overlap", s.max_overlap);
  ar("velocity_profile", s.velocity_profile), ar("volume_fraction_profile", s.volume_fraction_profile);
  if constexpr (Archive::loading)
    for (std::size_t n : {s.time.size(), s.gap.size(), s.top_velocity.size(), s.tau_top.size(), s.p_top.size(),
                          s.tau_bottom.size(), s.p_bottom.size(), s.tau_bulk.size(), s.p_bulk.size(),
                          s.sigma_xx.size(), s.sigma_yy.size(), s.kinetic_pressure.size(),
                          s.volume_fraction.size(), s.volume_fraction_global.size(), s.shear_rate.size(),
                          s.contacts_per_grain.size(), s.kinetic_energy.size(), s.plate_velocity_z.size(),
                          s.max_overlap.size(), s.velocity_profile.size(), s.volume_fraction_profile.size()})
      if (n != s.strain.size()) throw InputError("checkpoint: the sample columns have different lengths (damaged file)");
}

struct SteadyInputs {
  double diameter = 0.0;         ///< [m] d
  double density = 0.0;          ///< [kg/m^3] rho_p
  double exclusion = 0.0;        ///< [m] central region margin next to each plate
};

struct SteadyState {
  std::size_t first = 0;          ///< first steady sample
  std::vector<SteadyValue> values;
  Profile profile;
  double profile_r2 = 0.0;        ///< linearity of the mean v_x(z) over the central region
};

/// First steady sample: the sample where strain >= transient_strain when that is >= 0;
/// otherwise the largest MSER-5 truncation of mu, phi and the shear rate.
std::size_t steady_start(const SampleSeries& s, double transient_strain);

/// Steady-state values of samples [first, end).
SteadyState analyse_steady_state(const SampleSeries& s, std::size_t first, const SteadyInputs& in);

/// The value called `name` in `values` (throws std::out_of_range if absent).
const SteadyValue& find_value(const std::vector<SteadyValue>& values, const std::string& name);

}  // namespace granrheo::rheometer
