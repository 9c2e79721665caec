#pragma once
// The friction-law registry (SPEC §2; docs/architecture.md, "Add a friction law"): one variant
// of every force law, and one row per law with its name, the scene keys it owns, their reader
// and TOML writer, and which engines can use it. The scene, the soft contact model, the rigid
// collision rule, the network's friction comparison and the cost model all take the
// registry's result (a FrictionChoice), a sliding-speed law included.
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "contact/friction_laws.hpp"
#include "contact/speed_friction.hpp"
#include "contact/speed_spec.hpp"
#include "core/toml_reader.hpp"

namespace granrheo::contact {

/// Smooth grains: no tangential force, no spin.
struct NoFriction {
  static constexpr std::string_view name = "none";
};

/// Every force law: mu_p(Fn), and the 2-D table's mu_p(Fn, v_t). Adding a law adds an
/// alternative here and a row in friction_registry.cpp.
using ForceLaw = std::variant<NoFriction, CoulombFriction, TanhFriction, StepFriction, TableFriction, Table2DFriction>;

/// One variant of what Trait<L>::type (itself a variant) gives for every alternative L of
/// ForceLaw, joined: how the engines' variants (the soft contact models, the rigid rule's laws)
/// follow the registry without a list of their own.
template <class... Variants>
struct JoinVariants;
template <class... A>
struct JoinVariants<std::variant<A...>> {
  using type = std::variant<A...>;
};
template <class... A, class... B, class... Rest>
struct JoinVariants<std::variant<A...>, std::variant<B...>, Rest...> {
  using type = typename JoinVariants<std::variant<A..., B...>, Rest...>::type;
};
template <template <class> class Trait, class Laws>
struct ForEachAlternative;
template <template <class> class Trait, class... L>
struct ForEachAlternative<Trait, std::variant<L...>> {
  using type = typename JoinVariants<typename Trait<L>::type...>::type;
};
template <template <class> class Trait>
using ForEachForceLaw = typename ForEachAlternative<Trait, ForceLaw>::type;

/// The laws of an engine that takes mu_p of the normal force alone: none becomes the engine's
/// own frictionless type, a law of Fn is itself, a law that has its sliding speeds is left out.
template <class Frictionless>
struct NormalForceLaws {
  template <class L>
  struct Of {
    using type = std::variant<L>;
  };
  template <class L>
    requires std::is_same_v<L, NoFriction>
  struct Of<L> {
    using type = std::variant<Frictionless>;
  };
  template <class L>
    requires requires { L::speed_dependent; }
  struct Of<L> {
    using type = std::variant<>;
  };
};

/// friction.law = "table": mu_p at table_forces [N], monotone cubic between them.
struct TableSpec {
  std::vector<double> forces = {}, mu = {};
};

/// A [friction] table as read: the law's name and the parameters of every law (each law reads
/// and writes its own). The critical force F* is resolved to newtons from whichever key gave it.
struct FrictionSpec {
  std::string law = "coulomb";          ///< a row of friction_laws()
  double mu = 0.5;                      ///< [-] coulomb
  double mu1 = 0.2;                     ///< [-] tanh/step, Fn << F*
  double mu2 = 0.7;                     ///< [-] tanh/step, Fn >> F*
  double critical_force = 1.0;          ///< [N] F*, resolved from whichever key the scene used
  double critical_force_pd2 = 0.0;      ///< [-] F*/(P d^2) as given (0 if not given)
  double critical_force_ed2 = 0.0;      ///< [-] F*/(E d^2) as given (0 if not given)
  double transition_width_ratio = 0.1;  ///< [-] S*/F* (tanh)
  TableSpec table = {};                 ///< table: keys friction.table_forces, table_mu
  Table2DSpec table2d = {};             ///< table2d: keys friction.table_forces, table_speeds, table_mu
  /// Sliding-speed dependence (any force law but none and table2d): mu_p = f(Fn) g(v_t) or
  /// f(Fn) + g(v_t), keys friction.speed_*.
  SpeedLawSpec speed = {};
};

/// What a reduced critical force is reduced by.
struct ForceScales {
  bool pressure_imposed = true;  ///< F*/(P d^2) needs an imposed pressure
  double pressure = 0.0;         ///< [Pa] P
  double youngs_modulus = 0.0;   ///< [Pa] E
  double diameter = 0.0;         ///< [m] d
};

/// The registry's result: the force law as a value, and its speed law.
struct FrictionChoice {
  ForceLaw force;
  SpeedLawSpec speed;  ///< law "none": the force law alone
};

/// Which engines can use a law.
struct FrictionEngines {
  bool soft = true;
  bool rigid = true;  ///< the event-driven engine takes mu_p of the normal force alone
  bool contact_dynamics = true;  ///< contact dynamics takes mu_p of the normal force alone
};

/// One law of the registry.
struct FrictionLawRow {
  std::string_view name;                ///< friction.law's value (the alternative's L::name)
  std::string_view summary;             ///< what it is, for docs and messages
  std::vector<std::string> keys;        ///< friction.<key> it owns, besides law and the speed keys
  std::string_view example;             ///< its keys with values of a valid scene (tests, calibration)
  bool takes_speed_law = true;          ///< friction.speed_* may modulate it
  FrictionEngines engines;
  std::string_view cost_like;           ///< the law it is priced as when the calibration lacks it
  /// Reads the law's keys of friction (`r`) into `f`, checking types, ranges and contradictions.
  void (*read)(const core::Reader& r, FrictionSpec& f, const ForceScales& scales);
  /// Writes the law's keys as TOML lines.
  void (*write)(std::ostream& o, const FrictionSpec& f);
  /// The law as a value (throws InputError for parameters out of range).
  ForceLaw (*make)(const FrictionSpec& f);
  /// [-] the largest mu_p the law reaches (the most jammed grains' friction).
  double (*largest_mu)(const FrictionSpec& f);
};

/// Every law, in the order docs/scene.md lists them.
std::span<const FrictionLawRow> friction_laws();
/// The row called `name`; InputError naming the key, the value and the laws otherwise.
const FrictionLawRow& friction_law(std::string_view name);
/// The names of every law, as a message lists them.
std::vector<std::string> friction_law_names();
/// Every key of [friction]: law, every law's keys and the speed keys (the scene's schema).
std::vector<std::string> friction_keys();

/// The names of the laws whose row names an engine (e.g. &FrictionEngines::rigid).
std::vector<std::string> friction_laws_for(bool FrictionEngines::*engine);
/// Throws InputError naming friction.law, the value and the laws the engine takes (`where`:
/// "in the rigid limit", "with contact dynamics") unless the scene's law and speed law suit it;
/// `speed_reason` says why a speed law does not.
void require_law_for(const FrictionSpec& f, bool FrictionEngines::*engine, const std::string& where,
                     const std::string& speed_reason);

/// Reads [friction]: the law, its keys, a speed law; a key of another law is refused naming
/// the law it belongs to.
void read_friction(const core::Reader& r, FrictionSpec& f, const ForceScales& scales);
/// Writes [friction]'s keys as the resolved scene holds them.
void write_friction(std::ostream& o, const FrictionSpec& f);
/// The law and its speed law as values (throws InputError for parameters out of range).
FrictionChoice make_friction(const FrictionSpec& f);

}  // namespace granrheo::contact
