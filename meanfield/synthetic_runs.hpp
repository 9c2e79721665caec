#pragma once
// Synthetic constant-mu_p campaigns drawn from known Coulombian laws with Gaussian noise: to
// check that a planned set of runs (which mu_p, which I, what precision) constrains the fits.
#include <cstdint>
#include <vector>

#include "meanfield/coulombian_fit.hpp"

namespace granrheo::meanfield {

struct SyntheticCampaign {
  std::vector<double> mu_p{0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  int points_per_run = 20;               ///< inertial numbers per run, log-spaced
  double inertial_number_min = 1e-3;     ///< [-] (paper, Fig. 4a,b)
  double inertial_number_max = 0.5;      ///< [-]
  double friction_noise = 5e-4;          ///< [-] standard deviation added to mu
  double volume_fraction_noise = 1e-4;   ///< [-] standard deviation added to phi
  std::uint64_t seed = 1;

  /// Throws InputError for an empty or out-of-range design.
  void validate() const;
};

/// One run per mu_p with points from Eqs. (4)-(5) of `truth` plus noise; each point carries
/// the noise level as its standard error.
std::vector<RheologyRun> synthetic_campaign(const CoulombianRheology& truth,
                                            const SyntheticCampaign& campaign);

/// Fits every run at its own mu_p (first level).
std::vector<ConstantFrictionFit> fit_runs(const std::vector<RheologyRun>& runs,
                                          const ConstantFrictionFitOptions& options = {});

}  // namespace granrheo::meanfield
