#include "contact/friction_registry.hpp"

#include <algorithm>
#include <array>

#include "contact/model_choice.hpp"

namespace granrheo::contact {

namespace {

using core::format_double;
using core::quote;
using core::Range;
using core::Reader;
using core::toml_array;
using core::toml_double;

const std::vector<std::string> speed_keys = {"speed_law", "speed_combine", "speed_a", "speed_v0",
                                             "speed_table_v", "speed_table_value", "speed_max"};

std::string law_text(const Reader& r, const FrictionSpec& f) {
  return "friction.law = " + quote(f.law) + (r.has("law") ? "" : " (the default)");
}

// ----------------------------------------------------------------------------------------
// The laws' keys

void read_nothing(const Reader&, FrictionSpec&, const ForceScales&) {}
void write_nothing(std::ostream&, const FrictionSpec&) {}

void read_coulomb(const Reader& r, FrictionSpec& f, const ForceScales&) { f.mu = r.number("mu", f.mu, Range::ge(0)); }
void write_coulomb(std::ostream& o, const FrictionSpec& f) { o << "mu = " << toml_double(f.mu) << "\n"; }

/// The critical force F*: exactly one of critical_force [N], critical_force_pd2 (F*/(P d^2)),
/// critical_force_ed2 (F*/(E d^2)).
void read_critical_force(const Reader& r, FrictionSpec& f, const ForceScales& scales) {
  const std::vector<std::string> forces = {"critical_force", "critical_force_pd2", "critical_force_ed2"};
  std::vector<std::string> given;
  for (const auto& k : forces)
    if (r.has(k)) given.push_back(k);
  if (given.empty())
    r.fail("law", law_text(r, f) + " needs the critical force F*: give exactly one of friction.critical_force [N], "
                                   "friction.critical_force_pd2 (F*/(P d^2)) or friction.critical_force_ed2 (F*/(E d^2))");
  if (given.size() > 1)
    r.fail({given[0], given[1]}, r.key(given[0]) + " and " + r.key(given[1]) + " both set the critical force: give only one");
  const std::string& k = given[0];
  if (k == "critical_force_pd2" && !scales.pressure_imposed)
    r.fail({k, "drive.mode"}, r.assignment(k) + " contradicts drive.mode = \"volume\": F*/(P d^2) needs an imposed pressure; "
                              "allowed in volume mode friction.critical_force or friction.critical_force_ed2");
  const double value = r.number(k, 0.0, Range::gt(0));
  if (value <= 0.0) r.out_of_range(k, "> 0");  // absent is impossible here
  const double d2 = scales.diameter * scales.diameter;
  f.critical_force_pd2 = f.critical_force_ed2 = 0.0;
  if (k == "critical_force") {
    f.critical_force = value;
  } else if (k == "critical_force_pd2") {
    f.critical_force_pd2 = value;
    f.critical_force = value * scales.pressure * d2;
  } else {
    f.critical_force_ed2 = value;
    f.critical_force = value * scales.youngs_modulus * d2;
  }
}

void write_critical_force(std::ostream& o, const FrictionSpec& f) {
  o << "critical_force = " << toml_double(f.critical_force) << "  # [N]";
  if (f.critical_force_pd2 > 0.0) o << ", from critical_force_pd2 = " << toml_double(f.critical_force_pd2) << " (F*/(P d^2))";
  if (f.critical_force_ed2 > 0.0) o << ", from critical_force_ed2 = " << toml_double(f.critical_force_ed2) << " (F*/(E d^2))";
  o << "\n";
}

void read_step(const Reader& r, FrictionSpec& f, const ForceScales& scales) {
  f.mu1 = r.number("mu1", f.mu1, Range::ge(0));
  f.mu2 = r.number("mu2", f.mu2, Range::ge(0));
  read_critical_force(r, f, scales);
}
void write_step(std::ostream& o, const FrictionSpec& f) {
  o << "mu1 = " << toml_double(f.mu1) << "\nmu2 = " << toml_double(f.mu2) << "\n";
  write_critical_force(o, f);
}

void read_tanh(const Reader& r, FrictionSpec& f, const ForceScales& scales) {
  f.mu1 = r.number("mu1", f.mu1, Range::ge(0));
  f.mu2 = r.number("mu2", f.mu2, Range::ge(0));
  f.transition_width_ratio = r.number("transition_width_ratio", f.transition_width_ratio, Range::gt(0));
  read_critical_force(r, f, scales);
}
void write_tanh(std::ostream& o, const FrictionSpec& f) {
  write_step(o, f);
  o << "transition_width_ratio = " << toml_double(f.transition_width_ratio) << "\n";
}

/// A law's table checked now, so that a bad one is refused when the scene is read.
template <class Make>
void check_table(const Reader& r, const FrictionSpec& f, Make&& make) {
  try {
    make();
  } catch (const InputError& e) {
    r.fail("law", "friction.law = " + quote(f.law) + ": " + e.what());
  }
}

void read_table(const Reader& r, FrictionSpec& f, const ForceScales&) {
  const auto forces = r.numbers("table_forces"), mu = r.numbers("table_mu");
  if (!forces || !mu)
    r.fail("law", "friction.law = \"table\" needs friction.table_forces [N] and friction.table_mu [-] (arrays of equal "
                  "length, forces strictly increasing from >= 0)");
  f.table = {*forces, *mu};
  check_table(r, f, [&] { TableFriction(f.table.forces, f.table.mu); });
}
void write_table(std::ostream& o, const FrictionSpec& f) {
  o << "table_forces = " << toml_array(f.table.forces) << "  # [N]\n";
  o << "table_mu = " << toml_array(f.table.mu) << "\n";
}

void read_table2d(const Reader& r, FrictionSpec& f, const ForceScales&) {
  const auto forces = r.numbers("table_forces"), speeds = r.numbers("table_speeds");
  const auto rows = r.number_rows("table_mu");
  if (!forces || !speeds || !rows)
    r.fail("law", "friction.law = \"table2d\" needs friction.table_forces [N], friction.table_speeds [m/s] and "
                  "friction.table_mu (one row of mu_p per force, one entry per speed)");
  f.table2d = {*forces, *speeds, *rows};
  check_table(r, f, [&] { Table2DFriction(f.table2d.forces, f.table2d.speeds, f.table2d.mu); });
}
void write_table2d(std::ostream& o, const FrictionSpec& f) {
  o << "table_forces = " << toml_array(f.table2d.forces) << "  # [N]\n";
  o << "table_speeds = " << toml_array(f.table2d.speeds) << "  # [m/s]\n";
  o << "table_mu = [";
  for (std::size_t k = 0; k < f.table2d.mu.size(); ++k) o << (k ? ", " : "") << toml_array(f.table2d.mu[k]);
  o << "]  # one row per force\n";
}

double largest(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

// Built at first use: other files' static tables (the engines' capability rows) read it.
const std::array<FrictionLawRow, 6>& rows() {
  static const std::array<FrictionLawRow, 6> table = {{
    {.name = "none",
     .summary = "frictionless grains: no tangential force, no spin",
     .keys = {},
     .example = "",
     .takes_speed_law = false,
     .engines = {},
     .cost_like = "none",
     .read = read_nothing,
     .write = write_nothing,
     .make = [](const FrictionSpec&) -> ForceLaw { return NoFriction{}; },
     .largest_mu = [](const FrictionSpec&) { return 0.0; }},
    {.name = "coulomb",
     .summary = "a constant mu_p",
     .keys = {"mu"},
     .example = "mu = 0.4",
     .engines = {},
     .cost_like = "coulomb",
     .read = read_coulomb,
     .write = write_coulomb,
     .make = [](const FrictionSpec& f) -> ForceLaw { return CoulombFriction(f.mu); },
     .largest_mu = [](const FrictionSpec& f) { return f.mu; }},
    {.name = "tanh",
     .summary = "mu_p from mu1 to mu2 around F* over S* (seed paper Eq. 1)",
     .keys = {"mu1", "mu2", "critical_force", "critical_force_pd2", "critical_force_ed2", "transition_width_ratio"},
     .example = "mu1 = 0.2\nmu2 = 0.7\ncritical_force = 5e-4",
     .engines = {},
     .cost_like = "tanh",
     .read = read_tanh,
     .write = write_tanh,
     .make = [](const FrictionSpec& f) -> ForceLaw {
       return TanhFriction(f.mu1, f.mu2, f.critical_force, f.transition_width_ratio * f.critical_force);
     },
     .largest_mu = [](const FrictionSpec& f) { return std::max(f.mu1, f.mu2); }},
    {.name = "step",
     .summary = "mu1 below F*, mu2 above (the sharp limit of tanh)",
     .keys = {"mu1", "mu2", "critical_force", "critical_force_pd2", "critical_force_ed2"},
     .example = "mu1 = 0.2\nmu2 = 0.7\ncritical_force = 5e-4",
     // Contact dynamics fills the jump (mu_p in [mu_1, mu_2] at F* exactly: contact/nonsmooth_contact.hpp).
     .engines = {.soft = true, .rigid = true, .contact_dynamics = true},
     .cost_like = "step",
     .read = read_step,
     .write = write_step,
     .make = [](const FrictionSpec& f) -> ForceLaw { return StepFriction(f.mu1, f.mu2, f.critical_force); },
     .largest_mu = [](const FrictionSpec& f) { return std::max(f.mu1, f.mu2); }},
    {.name = "table",
     .summary = "mu_p tabulated against Fn, monotone cubic between the forces, constant beyond",
     .keys = {"table_forces", "table_mu"},
     .example = "table_forces = [0.0, 2e-4, 1e-3, 5e-3]\ntable_mu = [0.2, 0.25, 0.6, 0.7]",
     .engines = {},
     .cost_like = "tanh",
     .read = read_table,
     .write = write_table,
     .make = [](const FrictionSpec& f) -> ForceLaw { return TableFriction(f.table.forces, f.table.mu); },
     .largest_mu = [](const FrictionSpec& f) { return largest(f.table.mu); }},
    {.name = "table2d",
     .summary = "mu_p tabulated against Fn and the sliding speed v_t, bilinear on a sqrt grid",
     .keys = {"table_forces", "table_speeds", "table_mu"},
     .example = "table_forces = [0.0, 1e-3]\ntable_speeds = [0.0, 0.1]\ntable_mu = [[0.2, 0.3], [0.4, 0.5]]",
     .takes_speed_law = false,
     .engines = {.soft = true, .rigid = false, .contact_dynamics = false},
     .cost_like = "coulomb",
     .read = read_table2d,
     .write = write_table2d,
     .make = [](const FrictionSpec& f) -> ForceLaw {
       return Table2DFriction(f.table2d.forces, f.table2d.speeds, f.table2d.mu);
     },
     .largest_mu = [](const FrictionSpec& f) {
       double m = 0.0;
       for (const auto& row : f.table2d.mu) m = std::max(m, largest(row));
       return m;
     }},
  }};
  return table;
}

// ----------------------------------------------------------------------------------------
// The speed law (any law that takes one)

void read_speed_law(const Reader& r, FrictionSpec& f) {
  auto& v = f.speed;
  v.law = r.choice("speed_law", "friction speed law", {"none", "log", "table"}, "none");
  const std::string text = "friction.speed_law = " + quote(v.law) + (r.has("speed_law") ? "" : " (the default)");
  std::vector<std::string> allowed = {"speed_law"};
  if (v.active()) allowed.insert(allowed.end(), {"speed_combine", "speed_max"});
  if (v.law == "log") allowed.insert(allowed.end(), {"speed_a", "speed_v0"});
  if (v.law == "table") allowed.insert(allowed.end(), {"speed_table_v", "speed_table_value"});
  for (const char* k : {"speed_combine", "speed_a", "speed_v0", "speed_table_v", "speed_table_value", "speed_max"})
    if (r.has(k) && std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      r.fail({k, "speed_law"}, r.assignment(k) + " contradicts " + text + ": allowed with it only " + core::join(allowed));
  if (!v.active()) return;
  if (f.law == "none")
    r.fail({"speed_law", "law"}, r.assignment("speed_law") + " contradicts friction.law = \"none\": there is no friction to modulate");
  const bool product = r.choice("speed_combine", "friction speed combination", {"product", "sum"}, "product") == "product";
  v.combination = product ? SpeedCombination::product : SpeedCombination::sum;
  v.max = r.number("speed_max", v.max, Range::gt(0));
  if (v.law == "log") {
    if (!r.has("speed_a") || !r.has("speed_v0"))
      r.fail("speed_law", text + " needs friction.speed_a [-] and friction.speed_v0 [m/s]: mu_p = f(Fn) (1 + a ln(1 + v/v0)) "
                                 "(speed_combine = \"product\") or f(Fn) + a ln(1 + v/v0) (\"sum\")");
    v.a = r.number("speed_a", 0.0, Range::finite());
    v.v0 = r.number("speed_v0", 0.0, Range::gt(0));
  } else {
    const auto speeds = r.numbers("speed_table_v"), values = r.numbers("speed_table_value");
    if (!speeds || !values)
      r.fail("speed_law", text + " needs friction.speed_table_v [m/s] and friction.speed_table_value [-] (arrays of "
                                 "equal length, speeds strictly increasing from >= 0)");
    v.table_v = *speeds;
    v.table_value = *values;
  }
  // Tabulated here as for the run, so that a bad table or a factor below 0 is refused now.
  SpeedTable table;
  try {
    table = make_speed_table(v);
  } catch (const InputError& e) {
    r.fail("speed_law", text + ": " + e.what());
  }
  if (product && table.min_value() < 0.0)
    r.fail({"speed_law", "speed_combine"}, text + " with speed_combine = \"product\" makes the speed factor " +
                                               format_double(table.min_value()) + " somewhere up to friction.speed_max = " +
                                               format_double(v.max) + " m/s: allowed a factor >= 0 (mu_p >= 0)");
}

void write_speed_law(std::ostream& o, const SpeedLawSpec& v) {
  if (!v.active()) return;
  o << "speed_law = " << quote(v.law) << "\n";
  o << "speed_combine = " << (v.combination == SpeedCombination::product ? "\"product\"" : "\"sum\"") << "\n";
  if (v.law == "log") o << "speed_a = " << toml_double(v.a) << "\nspeed_v0 = " << toml_double(v.v0) << "  # [m/s]\n";
  if (v.law == "table") {
    o << "speed_table_v = " << toml_array(v.table_v) << "  # [m/s]\n";
    o << "speed_table_value = " << toml_array(v.table_value) << "\n";
  }
  o << "speed_max = " << toml_double(v.max) << "  # [m/s] tabulated up to here, constant beyond\n";
}

}  // namespace

std::span<const FrictionLawRow> friction_laws() { return rows(); }

std::vector<std::string> friction_law_names() {
  std::vector<std::string> names;
  for (const auto& row : rows()) names.emplace_back(row.name);
  return names;
}

const FrictionLawRow& friction_law(std::string_view name) {
  for (const auto& row : rows())
    if (row.name == name) return row;
  throw InputError("friction.law = " + quote(name) + " is not a known friction law: allowed " +
                   core::join(friction_law_names()));
}

std::vector<std::string> friction_keys() {
  std::vector<std::string> keys = {"law"};
  for (const auto& row : rows())
    for (const auto& k : row.keys)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  keys.insert(keys.end(), speed_keys.begin(), speed_keys.end());
  return keys;
}

void read_friction(const Reader& r, FrictionSpec& f, const ForceScales& scales) {
  f.law = r.choice("law", "friction law", friction_law_names(), "coulomb");
  const FrictionLawRow& row = friction_law(f.law);
  std::vector<std::string> allowed = {"law"};
  allowed.insert(allowed.end(), row.keys.begin(), row.keys.end());
  // Any force law times or plus a speed law; read_speed_law names the contradiction of "none".
  if (row.takes_speed_law) allowed.insert(allowed.end(), speed_keys.begin(), speed_keys.end());
  else if (row.name == "none") allowed.push_back("speed_law");
  for (const auto& k : friction_keys()) {
    if (!r.has(k) || std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    r.fail({k, "law"}, r.assignment(k) + " contradicts " + law_text(r, f) + ": allowed with " + f.law + " only " +
                           core::join(allowed));
  }
  if (row.takes_speed_law || row.name == "none") read_speed_law(r, f);
  row.read(r, f, scales);
}

void write_friction(std::ostream& o, const FrictionSpec& f) {
  o << "law = " << quote(f.law) << "\n";
  const FrictionLawRow& row = friction_law(f.law);
  row.write(o, f);
  write_speed_law(o, f.speed);
}

FrictionChoice make_friction(const FrictionSpec& f) {
  const FrictionLawRow& row = friction_law(f.law);
  if (f.speed.active() && !row.takes_speed_law)
    throw InputError("friction.speed_law = " + quote(f.speed.law) + " contradicts friction.law = " + quote(f.law) +
                     ": allowed friction.speed_law = \"none\"" +
                     (row.name == "none" ? " (no friction to modulate)" : " (the table has its speeds)"));
  return {row.make(f), f.speed};
}

std::vector<std::string> friction_laws_for(bool FrictionEngines::*engine) {
  std::vector<std::string> names;
  for (const auto& law : friction_laws())
    if (law.engines.*engine) names.emplace_back(law.name);
  return names;
}

void require_law_for(const FrictionSpec& f, bool FrictionEngines::*engine, const std::string& where,
                     const std::string& speed_reason) {
  require(!f.speed.active(), "friction.speed_law", f.speed.law, "none " + where + " (" + speed_reason + ")");
  if (friction_law(f.law).engines.*engine) return;
  std::string allowed;
  for (const std::string& name : friction_laws_for(engine)) allowed += (allowed.empty() ? "" : ", ") + name;
  require(false, "friction.law", f.law, allowed + " " + where);
}

}  // namespace granrheo::contact
