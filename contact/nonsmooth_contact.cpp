#include "contact/nonsmooth_contact.hpp"

namespace granrheo::contact {

AnyNonSmoothContact make_nonsmooth_contact(const FrictionSpec& f, const Material& m, double time_step) {
  require(!f.speed.active(), "friction.speed_law", f.speed.law,
          "none with contact dynamics (it takes mu_p of the normal force alone)");
  if (!friction_law(f.law).engines.contact_dynamics) {
    std::string allowed;
    for (const auto& row : friction_laws())
      if (row.engines.contact_dynamics) allowed += (allowed.empty() ? "" : ", ") + std::string(row.name);
    require(false, "friction.law", f.law, allowed + " with contact dynamics");
  }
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
