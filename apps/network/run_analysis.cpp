#include "apps/network/run_analysis.hpp"

#include <variant>

#include "contact/friction_registry.hpp"
#include "core/errors.hpp"

namespace granrheo::apps {

std::optional<TrialLaw> trial_law(const std::string& law, TrialLaw trial) {
  if (law.empty()) return std::nullopt;
  if (law != "tanh" && law != "step")
    throw InputError("--law = " + law + " is invalid: allowed tanh, step", "law", law, "tanh, step");
  trial.law = law;
  return trial;
}

NetworkRunResult analyse_run(const std::string& path, const std::string& snapshot, int rattler_threshold,
                             const std::optional<TrialLaw>& trial) {
  NetworkRunResult r{load_run_snapshots(path, snapshot), {}, {}};
  network::NetworkOptions opt;
  opt.pressure = r.run.pressure;
  opt.diameter = r.run.diameter;
  opt.rattler_threshold = rattler_threshold;
  const auto& f = r.run.scene.friction;
  if (trial) {  // the stored mu_p is the run's: only the force threshold applies
    opt.critical_force = trial->critical_force_pd2 * r.run.pressure * r.run.diameter * r.run.diameter;
  } else {  // a law with a critical force F* (the registry's tanh, step): its strong network
    std::visit(
        [&](const auto& law) {
          if constexpr (requires { law.critical_force; }) {
            opt.critical_force = law.critical_force;
            opt.mu_low = f.mu1, opt.mu_high = f.mu2;
          }
        },
        contact::make_friction(f).force);
  }
  r.summary = network::analyse_snapshots(r.run.chosen, opt, r.run.indices);
  r.friction = compare_effective_friction(r.run, r.summary.pooled_normal_forces, r.summary.effective_friction.mean, trial);
  return r;
}

}  // namespace granrheo::apps
