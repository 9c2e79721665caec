#pragma once
// Run-time choice of the contact model: a std::variant over the combinations offered. Visit
// once per run; everything inside is inlined.
#include <string>
#include <variant>

#include "contact/contact_model.hpp"
#include "contact/friction_registry.hpp"
#include "contact/material.hpp"
#include "contact/restitution.hpp"
#include "contact/speed_friction.hpp"

namespace granrheo::contact {

/// The contact models of one force law: the frictionless model for none; the law alone, and
/// times or plus a speed law, for a law of Fn; the law alone for one that has its speeds.
template <class L>
struct ContactModelsOf {
  using type = std::variant<FrictionalModel<L>, FrictionalModel<SpeedDependentFriction<L>>>;
};
template <>
struct ContactModelsOf<NoFriction> {
  using type = std::variant<FrictionlessModel>;
};
template <class L>
  requires requires { L::speed_dependent; }
struct ContactModelsOf<L> {
  using type = std::variant<FrictionalModel<L>>;
};

/// Every contact model the registry's force laws (contact/friction_registry.hpp) give: derived
/// from ForceLaw, so that a new law needs no line here.
using AnyContactModel = ForEachForceLaw<ContactModelsOf>;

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

/// Builds the model for a material, the registry's friction and a time step [s]; throws
/// InputError for a parameter out of range.
AnyContactModel make_contact_model(const Material& material, const FrictionChoice& friction, double time_step);
/// The same from a friction law's parameters (make_friction of the registry).
AnyContactModel make_contact_model(const Material& material, const FrictionSpec& friction, double time_step);

/// Name of the friction law inside a model ("none", "coulomb", ...).
std::string friction_law_name(const AnyContactModel& model);

}  // namespace granrheo::contact
