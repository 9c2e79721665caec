#include "apps/network/friction_comparison.hpp"

#include <sstream>

#include "contact/friction_registry.hpp"
#include "core/errors.hpp"
#include "meanfield/mean_field_model.hpp"
#include "rheometer/steady_state.hpp"

namespace granrheo::apps {

namespace {

template <class Law>
void fill(FrictionComparison& c, const Law& law, const RunSnapshots& run, const std::vector<double>& forces) {
  using namespace meanfield;
  const double pd2 = run.pressure * run.diameter * run.diameter;
  c.force_dependent = true;
  c.force_ratio = law.critical_force / pd2;
  c.measured_forces = effective_friction_of_samples(law, forces);
  const MeanFieldModel exponential(CoulombianRheology::paper(), EffectiveFriction(law));
  const MeanFieldModel measured(CoulombianRheology::paper(),
                                EffectiveFriction(law, ForceShape::from_samples(forces)));
  const auto e = exponential.state(run.inertial_number, c.force_ratio);
  const auto m = measured.state(run.inertial_number, c.force_ratio);
  c.exponential = e.effective_friction;
  c.mu_exponential = e.friction, c.phi_exponential = e.volume_fraction;
  c.measured_shape = m.effective_friction;
  c.mu_measured_shape = m.friction, c.phi_measured_shape = m.volume_fraction;
}

}  // namespace

FrictionComparison compare_effective_friction(const RunSnapshots& run, const std::vector<double>& forces,
                                              double empirical, const std::optional<TrialLaw>& trial) {
  FrictionComparison c;
  c.mu_run = rheometer::find_value(run.record.results, "mu").mean;
  c.phi_run = rheometer::find_value(run.record.results, "volume_fraction").mean;
  c.empirical = empirical;
  if (forces.empty()) throw InputError(run.path + ": no contact with a positive normal force in the chosen snapshots");

  const double pd2 = run.pressure * run.diameter * run.diameter;
  const auto& f = run.scene.friction;
  std::ostringstream name;
  if (trial) {
    const double fstar = trial->critical_force_pd2 * pd2;
    name << trial->law << " mu1 = " << trial->mu1 << " mu2 = " << trial->mu2
         << " F*/(P d^2) = " << trial->critical_force_pd2;
    if (trial->law == "tanh")
      fill(c, contact::TanhFriction(trial->mu1, trial->mu2, fstar, trial->transition_width_ratio * fstar), run, forces);
    else if (trial->law == "step")
      fill(c, contact::StepFriction(trial->mu1, trial->mu2, fstar), run, forces);
    else
      throw InputError("--law = " + trial->law + " is invalid: allowed tanh, step");
  } else {
    // The run's own law, from the friction registry: the mean field takes a law of
    // x = F*/(P d^2) (a critical force); any other is compared as stored.
    const contact::FrictionChoice choice = contact::make_friction(f);
    std::visit(
        [&](const auto& law) {
          if constexpr (requires { law.critical_force; }) {
            name << f.law << " (the run's) mu1 = " << f.mu1 << " mu2 = " << f.mu2 << " F* = " << f.critical_force << " N";
            fill(c, law, run, forces);
          } else {
            name << f.law << " (the run's; give --law tanh|step to test a force-dependent law on these forces)";
            c.measured_forces = c.empirical;
          }
        },
        choice.force);
    // A speed law: the stored mu_p is at each contact's sliding speed, the mean field's of Fn alone.
    if (choice.speed.active())
      name << (choice.speed.combination == contact::SpeedCombination::product ? " times" : " plus")
           << " the speed law friction.speed_law = \"" << choice.speed.law
           << "\" (the stored <mu_p> includes it at each contact's sliding speed; the mean field takes the force law alone)";
  }
  c.law = name.str();
  return c;
}

}  // namespace granrheo::apps
