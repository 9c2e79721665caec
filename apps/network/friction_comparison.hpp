#pragma once
// The effective friction mu~_p of a run's contacts against the mean-field model (seed paper
// Eqs. 2-3, 6-8): with the measured force distribution and with the exponential of Eq. (7),
// side by side, so the cost of the exponential assumption shows at each I.
#include <optional>
#include <string>
#include <vector>

#include "apps/network/run_snapshots.hpp"

namespace granrheo::apps {

/// A force-dependent law to evaluate on the measured forces (tanh or step); F* given as
/// F*/(P d^2). Without one, the run's own law is used.
struct TrialLaw {
  std::string law;             ///< tanh | step
  double mu1 = 0.2, mu2 = 0.7;
  double critical_force_pd2 = 1.0;      ///< [-] F*/(P d^2)
  double transition_width_ratio = 0.1;  ///< [-] S*/F* (tanh)
};

struct FrictionComparison {
  std::string law;                ///< the law evaluated, with its parameters
  bool force_dependent = false;   ///< false: Coulomb run without a trial law (mu~_p = mu_p)
  double force_ratio = 0.0;       ///< [-] x = F*/(P d^2)
  double empirical = 0.0;         ///< [-] <mu_p> over contacts as stored by the run
  double measured_forces = 0.0;   ///< [-] <mu_p(Fn)> of the law over the measured forces
  double exponential = 0.0;       ///< [-] Eqs. (6)-(8): exponential P(F), F0 from Eq. (8) at the run's I
  double measured_shape = 0.0;    ///< [-] Eq. (6) with the measured shape, F0 from Eq. (8)
  double mu_exponential = 0.0, phi_exponential = 0.0;        ///< Eqs. (2)-(3) with `exponential`
  double mu_measured_shape = 0.0, phi_measured_shape = 0.0;  ///< Eqs. (2)-(3) with `measured_shape`
  double mu_run = 0.0, phi_run = 0.0;                        ///< measured by the run
};

/// `forces` [N]: the sampled normal forces of the run's snapshots; `empirical`: <mu_p> over
/// the same contacts as stored by the run (network::NetworkSummary::effective_friction).
FrictionComparison compare_effective_friction(const RunSnapshots& run, const std::vector<double>& forces,
                                              double empirical, const std::optional<TrialLaw>& trial);

}  // namespace granrheo::apps
