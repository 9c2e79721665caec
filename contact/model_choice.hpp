#pragma once
// Run-time choice of the contact model: a std::variant over the combinations offered. Visit
// once per run; everything inside is inlined.
#include <string>
#include <variant>

#include "contact/contact_model.hpp"
#include "contact/material.hpp"
#include "contact/restitution.hpp"
#include "contact/speed_friction.hpp"

namespace granrheo::contact {

using AnyContactModel =
    std::variant<FrictionlessModel, FrictionalModel<CoulombFriction>,
                 FrictionalModel<TanhFriction>, FrictionalModel<StepFriction>,
                 FrictionalModel<SpeedDependentFriction<CoulombFriction>>,
                 FrictionalModel<SpeedDependentFriction<TanhFriction>>,
                 FrictionalModel<SpeedDependentFriction<StepFriction>>, FrictionalModel<Table2DFriction>>;

/// Friction law chosen by name with its parameters (SPEC §2).
struct FrictionSpec {
  std::string law = "coulomb";  ///< none | coulomb | tanh | step | table2d
  double mu = 0.5;              ///< [-] coulomb
  double mu1 = 0.2;             ///< [-] tanh/step low-force limit
  double mu2 = 0.7;             ///< [-] tanh/step high-force limit
  double critical_force = 1.0;  ///< [N] F*
  double transition_width = 0.1;  ///< [N] S* (tanh)
  SpeedLawSpec speed = {};    ///< sliding-speed dependence (speed_friction.hpp)
  Table2DSpec table2d = {};   ///< law table2d
};

/// A speed law, tabulated; throws InputError for bad parameters.
SpeedTable make_speed_table(const SpeedLawSpec& speed);

/// Hertz-Mindlin model with friction law `law` for a material and time step dt [s].
template <FrictionLaw L>
FrictionalModel<L> make_frictional_model(const Material& m, const L& law, double dt) {
  return {HertzNormal{m.effective_modulus()},
          TsujiDamping{damping_factor_from_restitution(m.restitution)},
          MindlinTangential<L>{m.effective_shear_modulus(), m.tangential_damping_ratio, dt, law}};
}

/// Hertz model without friction for a material.
inline FrictionlessModel make_frictionless_model(const Material& m) {
  return {HertzNormal{m.effective_modulus()},
          TsujiDamping{damping_factor_from_restitution(m.restitution)}, NoTangential{}};
}

/// Builds the model for a material, a friction choice and a time step [s]; throws
/// InputError for an unknown law or a parameter out of range.
AnyContactModel make_contact_model(const Material& material, const FrictionSpec& friction,
                                   double time_step);

/// Name of the friction law inside a model ("none", "coulomb", ...).
std::string friction_law_name(const AnyContactModel& model);

}  // namespace granrheo::contact
