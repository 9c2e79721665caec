#pragma once
// From the sampled time series of a run to steady-state results with error bars (SPEC §4):
// transient detection, means over strain with block-averaged errors, ratios (mu, I, the
// Bagnold-rescaled stresses) with errors by linearisation, the mean profiles and their fit.
#include <string>
#include <vector>

#include "core/errors.hpp"

#include "rheometer/run_file.hpp"
#include "rheometer/sample_series.hpp"

namespace granrheo::rheometer {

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

/// [-] The share of the velocity difference across the layer that the central region's shear
/// rate [1/s] accounts for: gamma_dot (z_last - z_first) / (v_x(z_last) - v_x(z_first)) over
/// the profile's outer bins (SPEC §4: the profiles are stored so that uniformity can be
/// checked). About 1 in a uniform shear (a little above where grains slip at the plates), well
/// below 1 where a shear band next to a plate carries the motion past a slowly sheared plug.
/// NaN without bins or without a velocity difference.
double shear_uniformity(const Profile& profile, double central_shear_rate);

/// Below this share the flow is localised (a shear band), not a uniform shear: the central
/// region carries less than three quarters of the layer's mean shear.
inline constexpr double localised_below = 0.75;

/// The value called `name` in `values` (throws std::out_of_range if absent).
const SteadyValue& find_value(const std::vector<SteadyValue>& values, const std::string& name);

}  // namespace granrheo::rheometer
