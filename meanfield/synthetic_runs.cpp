#include "meanfield/synthetic_runs.hpp"

#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "meanfield/number_text.hpp"

namespace granrheo::meanfield {

void SyntheticCampaign::validate() const {
  require(!mu_p.empty(), "synthetic mu_p values", mu_p.size(), ">= 1");
  for (double m : mu_p) require(m >= 0.0, "synthetic mu_p", m, ">= 0");
  require(points_per_run >= 2, "synthetic points per run", points_per_run, ">= 2");
  require(inertial_number_min > 0.0, "synthetic I min", inertial_number_min, "> 0");
  require(inertial_number_max > inertial_number_min && inertial_number_max <= 1.0,
          "synthetic I max", inertial_number_max,
          "in (I min = " + detail::number_text(inertial_number_min) + ", 1]");
  require(friction_noise > 0.0, "synthetic mu noise", friction_noise, "> 0");
  require(volume_fraction_noise > 0.0, "synthetic phi noise", volume_fraction_noise, "> 0");
}

std::vector<RheologyRun> synthetic_campaign(const CoulombianRheology& truth,
                                            const SyntheticCampaign& c) {
  c.validate();
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double span = std::log(c.inertial_number_max / c.inertial_number_min);
  std::vector<RheologyRun> runs;
  for (double mu_p : c.mu_p) {
    RheologyRun run{mu_p, {}};
    for (int k = 0; k < c.points_per_run; ++k) {
      const double i = c.inertial_number_min * std::exp(span * k / (c.points_per_run - 1));
      const double mu = truth.friction(i, mu_p) + c.friction_noise * gauss(rng);
      const double phi = truth.volume_fraction(i, mu_p) + c.volume_fraction_noise * gauss(rng);
      run.points.push_back({i, mu, phi, c.friction_noise, c.volume_fraction_noise});
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

std::vector<ConstantFrictionFit> fit_runs(const std::vector<RheologyRun>& runs,
                                          const ConstantFrictionFitOptions& options) {
  require(!runs.empty(), "fit data", "(no runs)", "at least one run at constant mu_p");
  std::vector<ConstantFrictionFit> fits;
  for (const auto& r : runs) fits.push_back(fit_constant_friction(r.mu_p, r.points, options));
  return fits;
}

}  // namespace granrheo::meanfield
