#pragma once
// The bulk (central-region) volume fraction of a thin volume-imposed cell against the global
// phi the plan imposes: a thin cell's global phi lies below its bulk phi, and the mean field's
// phi is the bulk one, so figures at imposed volume first calibrate one against the other
// (a stage of runs at constant mu_p) and impose the global phi that gives each bulk target.
#include <string>
#include <vector>

#include "apps/figures/figure_support.hpp"
#include "apps/sweep/sweep_spec.hpp"

namespace granrheo::apps {

/// bulk phi = a + b imposed global phi, with the rms scatter about it.
struct Calibration {
  double a = 0.0195, b = 1.0;  ///< default: the quick cell's offset (global 0.562 -> bulk 0.5815)
  double scatter = 0.0;
  int points = 0;
  double global_for(double bulk) const { return (bulk - a) / b; }
};

/// The figures' base scene turned volume-imposed (the packing is made at the imposed phi).
std::string volume_base_toml(FigurePreset p);

/// The sweep of a calibration stage: constant mu_p 0.2 and 0.7 at 10/s, the given global phi
/// and seeds; target_error > 0 stops each run at that relative error (run.target_relative_error).
std::string calibration_sweep(const std::vector<double>& global_phi, const std::vector<double>& seeds,
                              double target_error = 0.0);

/// The straight line through the finished calibration runs (the default with fewer than 2).
Calibration calibrate(const SweepSpec& spec);

}  // namespace granrheo::apps
