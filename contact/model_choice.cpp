#include "contact/model_choice.hpp"

#include <limits>

#include "contact/monotone_cubic.hpp"
#include "core/errors.hpp"

namespace granrheo::contact {

AnyContactModel make_contact_model(const Material& material, const FrictionChoice& f, double time_step) {
  material.validate();
  require(time_step > 0.0, "time_step", time_step, "> 0 s");
  const bool speed = f.speed.active();
  const SpeedTable table = speed ? make_speed_table(f.speed) : SpeedTable{};
  return std::visit(
      [&](const auto& law) -> AnyContactModel {
        using L = std::decay_t<decltype(law)>;
        if constexpr (std::is_same_v<L, NoFriction>) {
          return make_frictionless_model(material);
        } else if constexpr (requires { L::speed_dependent; }) {
          return make_frictional_model(material, law, time_step);  // the table has its speeds
        } else {
          if (speed) return make_frictional_model(material, SpeedDependentFriction(law, table, f.speed.combination), time_step);
          return make_frictional_model(material, law, time_step);
        }
      },
      f.force);
}

AnyContactModel make_contact_model(const Material& material, const FrictionSpec& f, double time_step) {
  material.validate();
  require(time_step > 0.0, "time_step", time_step, "> 0 s");
  return make_contact_model(material, make_friction(f), time_step);
}

SpeedTable make_speed_table(const SpeedLawSpec& f) {
  const bool factor = f.combination == SpeedCombination::product;
  if (f.law == "log") {
    const LogSpeedLaw law(f.a, f.v0, factor);
    return SpeedTable([&](double v) { return law(v); }, f.max);
  }
  if (f.law == "table") {
    const MonotoneCubic curve(f.table_v, f.table_value,
                              {.table = "friction", .x = "speed_table_v", .y = "speed_table_value", .x_unit = "m/s",
                               .y_min = factor ? 0.0 : -std::numeric_limits<double>::infinity()});
    return SpeedTable([&](double v) { return curve(v); }, f.max);
  }
  throw InputError("friction.speed_law = \"" + f.law + "\" is invalid: allowed none, log, table");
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
