#include "contact/nonsmooth_contact.hpp"

namespace granrheo::contact {

AnyNonSmoothContact make_nonsmooth_contact(const FrictionSpec& f, const Material& m, double time_step) {
  require_law_for(f, &FrictionEngines::contact_dynamics, "with contact dynamics", "it takes mu_p of the normal force alone");
  return std::visit(
      [&](const auto& l) -> AnyNonSmoothContact {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, NoFriction>)
          return NonSmoothContact<NoSlipResistance>(NoSlipResistance{}, m.restitution, time_step);
        else if constexpr (std::is_constructible_v<NonSmoothFrictionLaw, L>)
          return NonSmoothContact<L>(l, m.restitution, time_step);
        else
          throw InputError(std::string("friction.law = \"") + std::string(L::name) +
                           "\" is not offered with contact dynamics");
      },
      make_friction(f).force);
}

}  // namespace granrheo::contact
