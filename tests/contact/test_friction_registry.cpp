// The friction-law registry (contact/friction_registry.hpp): one test over every alternative
// of the force-law variant, so that a new law (a struct, a row) is covered without a new test.
// For each: its row exists under the law's name; its example keys are read, written and read
// back to the same text; the registry makes that alternative; the soft contact model takes it;
// the rigid collision rule takes it exactly when the row says so; mu_p is finite and >= 0.
#include <catch2/catch.hpp>

#include <sstream>

#include "contact/friction_registry.hpp"
#include "contact/model_choice.hpp"
#include "contact/rough_collision.hpp"
#include "core/toml_reader.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::contact;

namespace {

const ForceScales scales{.pressure_imposed = true, .pressure = 1000.0, .youngs_modulus = 1e7, .diameter = 1e-3};

FrictionSpec read_text(const std::string& text) {
  const toml::table t = core::parse_toml(text, "friction.toml");
  const core::Context ctx("friction.toml");
  FrictionSpec f;
  read_friction(core::Reader(ctx, &t, "friction"), f, scales);
  return f;
}

std::string written(const FrictionSpec& f) {
  std::ostringstream o;
  write_friction(o, f);
  return o.str();
}

// mu_p of the law at a normal force [N] (the 2-D table at rest).
template <class L>
double mu_at(const L& law, double fn) {
  if constexpr (std::is_same_v<L, NoFriction>) return 0.0;
  else if constexpr (requires { L::speed_dependent; }) return law.mu(fn, 0.0);
  else return law.mu(fn);
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("Every force law of the registry reads, writes, builds and runs in each engine its row names",
                        "[contact][registry]", ForceLaw) {
  using L = TestType;
  const FrictionLawRow& row = friction_law(L::name);
  CHECK(row.name == L::name);
  INFO("friction.law = " << row.name);
  const std::string text = "law = \"" + std::string(row.name) + "\"\n" + std::string(row.example) + "\n";
  const FrictionSpec f = read_text(text);
  CHECK(f.law == row.name);
  // The resolved text reads back to itself (the scene's echo is a scene).
  CHECK(written(read_text(written(f))) == written(f));
  // Every key the example sets belongs to the row.
  const toml::table t = core::parse_toml(text, "example");
  for (const auto& [k, v] : t) {
    (void)v;
    const std::string key(k.str());
    CHECK((key == "law" || std::find(row.keys.begin(), row.keys.end(), key) != row.keys.end()));
  }
  const FrictionChoice choice = make_friction(f);
  REQUIRE(std::holds_alternative<L>(choice.force));
  const L& law = std::get<L>(choice.force);
  for (double fn : {0.0, 1e-5, 1e-4, 5e-4, 1e-3, 1e-2, 1.0}) {
    const double mu = mu_at(law, fn);
    CHECK(std::isfinite(mu));
    CHECK(mu >= 0.0);
    CHECK(mu <= row.largest_mu(f) + 1e-12);
  }
  // The soft engine's contact model takes every law; its name is the row's.
  const Material m{};
  CHECK(friction_law_name(make_contact_model(m, f, 1e-6)) == row.name);
  // The rigid rule takes the law exactly when the row says the rigid engine can.
  if (row.engines.rigid) CHECK_NOTHROW(make_rough_collision(m, f, {}));
  else CHECK_THROWS_AS(make_rough_collision(m, f, {}), InputError);
  // A speed law modulates it exactly when the row says so.
  FrictionSpec with_speed = f;
  with_speed.speed = {.law = "log", .a = 0.1, .v0 = 0.01};
  if (row.takes_speed_law) CHECK_NOTHROW(make_contact_model(m, with_speed, 1e-6));
  else CHECK_THROWS_AS(make_contact_model(m, with_speed, 1e-6), InputError);
}

TEST_CASE("The registry: one row per alternative, keys of other laws refused, unknown laws listed",
          "[contact][registry]") {
  CHECK(friction_laws().size() == std::variant_size_v<ForceLaw>);
  // The engines' variants are derived from ForceLaw: none is frictionless (soft) and smooth
  // (rigid); each law of Fn alone runs alone or with a speed law (soft) and in the rigid rule;
  // the 2-D table runs alone, on the soft engine only.
  STATIC_REQUIRE(std::variant_size_v<AnyContactModel> == 1 + 2 * 4 + 1);
  STATIC_REQUIRE(std::variant_size_v<RigidFrictionLaw> == 1 + 4);
  STATIC_REQUIRE(std::is_same_v<std::variant_alternative_t<0, RigidFrictionLaw>, SmoothSurface>);
  CHECK_THAT(testing::message_of([] { read_text("law = \"coulomb\"\nmu1 = 0.3\n"); }),
             Catch::Contains("friction.mu1 = 0.3 contradicts friction.law = \"coulomb\""));
  CHECK_THAT(testing::message_of([] { read_text("law = \"table\"\ntable_forces = [0, 1]\ntable_speeds = [0, 1]\n"
                                                "table_mu = [0.2, 0.3]\n"); }),
             Catch::Contains("friction.table_speeds = [0, 1] contradicts friction.law = \"table\""));
  CHECK_THAT(testing::message_of([] { read_text("law = \"table\"\ntable_forces = [0, 1]\n"); }),
             Catch::Contains("needs friction.table_forces [N] and friction.table_mu"));
  CHECK_THAT(testing::message_of([] { read_text("law = \"table\"\ntable_forces = [1, 0]\ntable_mu = [0.2, 0.3]\n"); }),
             Catch::Contains("friction.law = \"table\": "));
  CHECK_THAT(testing::message_of([] { read_text("law = \"glue\"\n"); }),
             Catch::Contains("none, coulomb, tanh, step, table, table2d"));
  CHECK_THAT(testing::message_of([] { friction_law("glue"); }), Catch::Contains("friction.law = \"glue\""));
}
