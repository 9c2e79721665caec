#include "contact/model_choice.hpp"

#include "core/errors.hpp"

namespace granrheo::contact {

AnyContactModel make_contact_model(const Material& material, const FrictionSpec& f,
                                   double time_step) {
  material.validate();
  require(time_step > 0.0, "time_step", time_step, "> 0 s");
  auto frictional = [&](const auto& law) -> AnyContactModel {
    return make_frictional_model(material, law, time_step);
  };
  if (f.law == "none") return make_frictionless_model(material);
  if (f.law == "coulomb") return frictional(CoulombFriction(f.mu));
  if (f.law == "tanh")
    return frictional(TanhFriction(f.mu1, f.mu2, f.critical_force, f.transition_width));
  if (f.law == "step") return frictional(StepFriction(f.mu1, f.mu2, f.critical_force));
  throw InputError("friction.law = \"" + f.law +
                   "\" is invalid: allowed none, coulomb, tanh, step");
}

std::string friction_law_name(const AnyContactModel& model) {
  return std::visit(
      [](const auto& m) -> std::string {
        using M = std::decay_t<decltype(m)>;
        if constexpr (!M::has_friction) return "none";
        else return std::string(decltype(m.tangential.law)::name);
      },
      model);
}

}  // namespace granrheo::contact
