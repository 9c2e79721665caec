// Scene files: TOML in, a validated Scene out (docs/scene.md is the reference of every key).
// Every mistake is an InputError with one line that names the file, the dotted key, the value
// and what is allowed.
#include "rheometer/scene.hpp"

#include "rheometer/engine_capabilities.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <toml++/toml.h>
#include <utility>

#include "contact/model_choice.hpp"
#include "core/errors.hpp"
#include "core/toml_reader.hpp"

namespace granrheo::rheometer {
namespace {

using core::Context;
using core::format_double;
using core::join;
using core::one_line;
using core::quote;
using core::Range;
using core::Reader;
using core::TableSchema;
using core::toml_double;

// ----------------------------------------------------------------------------------------
// The keys a scene may hold

const std::vector<TableSchema>& schema() {
  static const std::vector<TableSchema> tables = {
      {"", {"preset", "seed", "threads"},
       {"grains", "material", "friction", "cell", "drive", "time", "engine", "run", "output"}},
      {"grains", {"diameter", "polydispersity", "density"}, {}},
      {"material", {"youngs_modulus", "poisson_ratio", "restitution", "tangential_damping_ratio"}, {}},
      {"friction",
       {"law", "mu", "mu1", "mu2", "critical_force", "critical_force_pd2", "critical_force_ed2",
        "transition_width_ratio", "speed_law", "speed_combine", "speed_a", "speed_v0", "speed_table_v",
        "speed_table_value", "speed_max", "table_forces", "table_speeds", "table_mu"},
       {}},
      {"cell", {"lx_d", "ly_d", "height_d", "plate_thickness_d", "packing_fraction", "boundary", "packing_overlap_d"}, {}},
      {"drive", {"mode", "pressure", "volume_fraction", "top_velocity", "inertial_number", "shear_rate",
                 "shear_stress", "initial_shear_rate"},
       {"servo"}},
      {"drive.servo", {"integrator", "mass_ratio", "damping_ratio", "layer_stiffness", "relative_tolerance"}, {}},
      {"time", {"dt_fraction", "time_step", "skin_d"}, {}},
      {"engine", {"kind", "tangential_restitution", "tc_model", "tc_friction", "tc_smooth_below", "sliding_impulse", "auto_rigid_below"}, {}},
      {"run",
       {"strain", "transient_strain", "target_relative_error", "sample_strain", "central_exclusion_d",
        "profile_bin_d", "progress_seconds", "start_from"},
       {}},
      {"output", {"file", "snapshot_strain", "snapshot_contacts", "checkpoint_minutes"}, {}},
  };
  return tables;
}

const TableSchema* schema_of(std::string_view path) {
  for (const auto& t : schema())
    if (t.path == path) return &t;
  return nullptr;
}

/// Keys people reach for that live elsewhere.
std::optional<std::string> moved_key(std::string_view full) {
  if (full == "material.density") return "grains.density";
  if (full == "grains.youngs_modulus" || full == "grains.poisson_ratio" ||
      full == "grains.restitution")
    return "material." + std::string(full.substr(7));
  if (full == "friction.mu_p") return "friction.mu";
  return std::nullopt;
}

// ----------------------------------------------------------------------------------------
// The sections

void apply_preset(Scene& s) {
  if (s.preset == "paper") {
    s.cell.lx_d = s.cell.ly_d = s.cell.height_d = 20.0;
    s.run.strain = 45.0;
  }
  // quick: the defaults of the structs.
}

void read_top(const Reader& top, Scene& s) {
  s.preset = top.choice("preset", "preset", {"quick", "paper"}, "");
  apply_preset(s);
  if (auto seed = top.integer("seed")) {
    if (*seed < 0) top.out_of_range("seed", ">= 0");
    s.seed = static_cast<std::uint64_t>(*seed);
  }
  if (auto threads = top.integer("threads")) {
    if (*threads < 0) top.out_of_range("threads", ">= 0 (0: all cores)");
    if (*threads > std::numeric_limits<int>::max())
      top.out_of_range("threads", "in [0, " + std::to_string(std::numeric_limits<int>::max()) + "]");
    s.threads = static_cast<int>(*threads);
  }
}

void read_grains(const Reader& r, Scene& s) {
  auto& g = s.grains;
  g.diameter = r.number("diameter", g.diameter, Range::gt(0));
  g.polydispersity = r.number("polydispersity", g.polydispersity, Range::cc(0, 0.5));
  g.density = r.number("density", g.density, Range::gt(0));
}

void read_material(const Reader& r, Scene& s) {
  auto& m = s.material;
  m.youngs_modulus = r.number("youngs_modulus", m.youngs_modulus, Range::gt(0));
  m.poisson_ratio = r.number("poisson_ratio", m.poisson_ratio, Range::oo(-1, 0.5));
  m.restitution = r.number("restitution", m.restitution, Range::oc(0, 1));
  m.tangential_damping_ratio = r.number("tangential_damping_ratio", m.tangential_damping_ratio, Range::ge(0));
  m.density = s.grains.density;
}

/// drive.mode = "..." as a phrase for messages ("(the default)" when not written).
std::string mode_phrase(const Reader& r, const Scene& s) {
  const std::string mode = s.drive.mode == DriveMode::volume ? "volume" : "pressure";
  return "drive.mode = " + quote(mode) + (r.has("mode") ? "" : " (the default)");
}

void read_servo(const Reader& r, Scene& s) {
  auto& v = s.servo;
  const std::string integrator = r.choice("integrator", "servo integrator", {"bdf", "adams", "explicit"}, "bdf");
  v.integrator = integrator == "adams"      ? ServoIntegrator::adams
                 : integrator == "explicit" ? ServoIntegrator::explicit_verlet
                                            : ServoIntegrator::bdf;
  v.mass_ratio = r.number("mass_ratio", v.mass_ratio, Range::gt(0));
  v.damping_ratio = r.number("damping_ratio", v.damping_ratio, Range::ge(0));
  v.layer_stiffness = r.boolean("layer_stiffness", v.layer_stiffness);
  v.relative_tolerance = r.number("relative_tolerance", v.relative_tolerance, Range::oc(0, 1e-2));
}

void read_drive(const Reader& r, Scene& s) {
  auto& d = s.drive;
  const std::string mode = r.choice("mode", "drive mode", {"pressure", "volume"}, "pressure");
  d.mode = mode == "volume" ? DriveMode::volume : DriveMode::pressure;
  const bool volume = d.mode == DriveMode::volume;
  const std::string mode_text = mode_phrase(r, s);

  if (volume) {
    if (r.has("pressure"))
      r.fail({"pressure", "mode"}, r.assignment("pressure") + " contradicts " + mode_text +
                             ": the pressure is imposed only in pressure mode (in volume mode it is measured)");
    if (r.has("inertial_number"))
      r.fail({"inertial_number", "mode"}, r.assignment("inertial_number") + " contradicts " + mode_text +
                                    ": allowed in volume mode drive.top_velocity or drive.shear_rate");
    if (r.has("servo") && !r.has("shear_stress"))
      r.fail({"servo", "mode"}, "[drive.servo] contradicts " + mode_text +
                          ": the top plate does not move vertically in volume mode (pressure mode, or "
                          "drive.shear_stress for the plate's horizontal motion)");
    d.volume_fraction = r.number("volume_fraction", d.volume_fraction, Range::co(0.3, 0.63));
  } else {
    if (r.has("volume_fraction"))
      r.fail({"volume_fraction", "mode"}, r.assignment("volume_fraction") + " contradicts " + mode_text +
                                    ": the volume fraction is imposed only with drive.mode = \"volume\"");
    d.pressure = r.number("pressure", d.pressure, Range::gt(0));
  }

  const std::vector<std::pair<std::string, RateControl>> rates = {
      {"top_velocity", RateControl::top_velocity},
      {"inertial_number", RateControl::inertial_number},
      {"shear_rate", RateControl::shear_rate},
      {"shear_stress", RateControl::shear_stress}};
  std::vector<std::pair<std::string, RateControl>> given;
  for (const auto& rate : rates)
    if (r.has(rate.first)) given.push_back(rate);
  if (given.size() > 1) {
    const std::string a = r.key(given[0].first), b = r.key(given[1].first);
    r.fail({given[0].first, given[1].first}, a + " and " + b + " both set the shear rate: give only one");
  }
  if (given.empty()) {
    if (volume)
      r.fail("mode", mode_text + " needs a shear rate: give drive.top_velocity, drive.shear_rate or drive.shear_stress");
    d.rate = RateControl::inertial_number;
    d.rate_value = 0.1;
  } else {
    d.rate = given[0].second;
    const auto v = r.number(given[0].first);
    if (!Range::gt(0).contains(*v)) r.out_of_range(given[0].first, "> 0");
    d.rate_value = *v;
  }
  // Imposed shear stress: the plate's speed is servoed; it starts from a given shear rate.
  if (d.stress_imposed()) {
    if (!r.has("initial_shear_rate"))
      r.fail("shear_stress", r.assignment("shear_stress") + " needs drive.initial_shear_rate [1/s], the rate of the "
                             "starting linear profile (and of the sample interval); the plate's speed then follows its ODE");
    d.initial_shear_rate = r.number("initial_shear_rate", 0.0, Range::gt(0));
  } else if (r.has("initial_shear_rate")) {
    r.fail("initial_shear_rate", r.assignment("initial_shear_rate") + " is used only with drive.shear_stress "
                                 "(an imposed rate needs no starting rate)");
  }

  if (!volume || d.stress_imposed()) read_servo(r.table("servo"), s);
  if (volume && r.table("servo").has("damping_ratio"))
    r.fail("servo", "drive.servo.damping_ratio damps the plate's vertical motion, which is fixed with " + mode_text +
                    "; allowed under imposed volume: integrator, mass_ratio, layer_stiffness, relative_tolerance");
}

/// friction.law = "table2d": mu_p at table_forces [N] x table_speeds [m/s], one row per force.
void read_table2d(const Reader& r, Scene& s) {
  auto& f = s.friction;
  const auto forces = r.numbers("table_forces"), speeds = r.numbers("table_speeds");
  const auto rows = r.number_rows("table_mu");
  if (!forces || !speeds || !rows)
    r.fail("law", "friction.law = \"table2d\" needs friction.table_forces [N], friction.table_speeds [m/s] and "
                  "friction.table_mu (one row of mu_p per force, one entry per speed)");
  f.table2d = {*forces, *speeds, *rows};
  try {
    contact::Table2DFriction check(f.table2d.forces, f.table2d.speeds, f.table2d.mu);
  } catch (const InputError& e) {
    r.fail("law", std::string("friction.law = \"table2d\": ") + e.what());
  }
}

/// The sliding-speed dependence of the friction (contact/speed_friction.hpp), any force law.
void read_speed_law(const Reader& r, Scene& s) {
  auto& v = s.friction.speed;
  v.law = r.choice("speed_law", "friction speed law", {"none", "log", "table"}, "none");
  const std::string law_text = "friction.speed_law = " + quote(v.law) + (r.has("speed_law") ? "" : " (the default)");
  std::vector<std::string> allowed = {"speed_law"};
  if (v.active()) allowed.insert(allowed.end(), {"speed_combine", "speed_max"});
  if (v.law == "log") allowed.insert(allowed.end(), {"speed_a", "speed_v0"});
  if (v.law == "table") allowed.insert(allowed.end(), {"speed_table_v", "speed_table_value"});
  for (const char* k : {"speed_combine", "speed_a", "speed_v0", "speed_table_v", "speed_table_value", "speed_max"})
    if (r.has(k) && std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      r.fail({k, "speed_law"}, r.assignment(k) + " contradicts " + law_text + ": allowed with it only " + join(allowed));
  if (!v.active()) return;
  if (s.friction.law == "none")
    r.fail({"speed_law", "law"}, r.assignment("speed_law") + " contradicts friction.law = \"none\": there is no friction to modulate");
  const bool product = r.choice("speed_combine", "friction speed combination", {"product", "sum"}, "product") == "product";
  v.combination = product ? contact::SpeedCombination::product : contact::SpeedCombination::sum;
  v.max = r.number("speed_max", v.max, Range::gt(0));
  if (v.law == "log") {
    if (!r.has("speed_a") || !r.has("speed_v0"))
      r.fail("speed_law", law_text + " needs friction.speed_a [-] and friction.speed_v0 [m/s]: mu_p = f(Fn) (1 + a ln(1 + v/v0)) "
                                     "(speed_combine = \"product\") or f(Fn) + a ln(1 + v/v0) (\"sum\")");
    v.a = r.number("speed_a", 0.0, Range::finite());
    v.v0 = r.number("speed_v0", 0.0, Range::gt(0));
  } else {
    const auto speeds = r.numbers("speed_table_v"), values = r.numbers("speed_table_value");
    if (!speeds || !values)
      r.fail("speed_law", law_text + " needs friction.speed_table_v [m/s] and friction.speed_table_value [-] (arrays of "
                                     "equal length, speeds strictly increasing from >= 0)");
    v.table_v = *speeds;
    v.table_value = *values;
  }
  // Tabulated here as for the run, so that a bad table or a factor below 0 is refused now.
  contact::SpeedTable table;
  try {
    table = contact::make_speed_table(v);
  } catch (const InputError& e) {
    r.fail("speed_law", law_text + ": " + e.what());
  }
  if (product && table.min_value() < 0.0)
      r.fail({"speed_law", "speed_combine"}, law_text + " with speed_combine = \"product\" makes the speed factor " +
                                                 format_double(table.min_value()) + " somewhere up to friction.speed_max = " +
                                                 format_double(v.max) + " m/s: allowed a factor >= 0 (mu_p >= 0)");
}

void read_friction(const Reader& r, Scene& s) {
  auto& f = s.friction;
  f.law = r.choice("law", "friction law", {"none", "coulomb", "tanh", "step", "table2d"}, "coulomb");
  const std::string law_text = "friction.law = " + quote(f.law) + (r.has("law") ? "" : " (the default)");

  std::vector<std::string> allowed = {"law"};
  if (f.law == "coulomb") allowed.push_back("mu");
  if (f.law == "tanh" || f.law == "step")
    allowed.insert(allowed.end(), {"mu1", "mu2", "critical_force", "critical_force_pd2", "critical_force_ed2"});
  if (f.law == "tanh") allowed.push_back("transition_width_ratio");
  if (f.law == "table2d") allowed.insert(allowed.end(), {"table_forces", "table_speeds", "table_mu"});
  else if (f.law != "none")  // any force law times or plus a speed law (the table has its own speeds)
    allowed.insert(allowed.end(), {"speed_law", "speed_combine", "speed_a", "speed_v0", "speed_table_v",
                                   "speed_table_value", "speed_max"});
  else
    allowed.push_back("speed_law");  // read_speed_law names the contradiction
  for (const auto& k : schema_of("friction")->keys) {
    if (!r.has(k) || std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    r.fail({k, "law"}, r.assignment(k) + " contradicts " + law_text + ": allowed with " + f.law + " only " +
                  join(allowed));
  }

  if (f.law == "table2d") return read_table2d(r, s);
  read_speed_law(r, s);
  if (f.law == "coulomb") f.mu = r.number("mu", f.mu, Range::ge(0));
  if (f.law != "tanh" && f.law != "step") return;

  f.mu1 = r.number("mu1", f.mu1, Range::ge(0));
  f.mu2 = r.number("mu2", f.mu2, Range::ge(0));
  if (f.law == "tanh")
    f.transition_width_ratio = r.number("transition_width_ratio", f.transition_width_ratio, Range::gt(0));

  const std::vector<std::string> forces = {"critical_force", "critical_force_pd2", "critical_force_ed2"};
  std::vector<std::string> given;
  for (const auto& k : forces)
    if (r.has(k)) given.push_back(k);
  if (given.empty())
    r.fail("law", law_text + " needs the critical force F*: give exactly one of friction.critical_force [N], "
                             "friction.critical_force_pd2 (F*/(P d^2)) or friction.critical_force_ed2 (F*/(E d^2))");
  if (given.size() > 1)
    r.fail({given[0], given[1]}, r.key(given[0]) + " and " + r.key(given[1]) + " both set the critical force: give only one");
  const std::string& k = given[0];
  if (k == "critical_force_pd2" && s.drive.mode == DriveMode::volume)
    r.fail({k, "drive.mode"}, r.assignment(k) + " contradicts drive.mode = \"volume\": F*/(P d^2) needs an imposed pressure; "
                                "allowed in volume mode friction.critical_force or friction.critical_force_ed2");
  const double value = r.number(k, 0.0, Range::gt(0));
  if (value <= 0.0) r.out_of_range(k, "> 0");  // absent is impossible here
  const double d2 = s.grains.diameter * s.grains.diameter;
  f.critical_force_pd2 = f.critical_force_ed2 = 0.0;
  if (k == "critical_force") {
    f.critical_force = value;
  } else if (k == "critical_force_pd2") {
    f.critical_force_pd2 = value;
    f.critical_force = value * s.drive.pressure * d2;
  } else {
    f.critical_force_ed2 = value;
    f.critical_force = value * s.material.youngs_modulus * d2;
  }
}

void read_cell(const Reader& r, Scene& s) {
  auto& c = s.cell;
  c.lx_d = r.number("lx_d", c.lx_d, Range::ge(3));
  c.ly_d = r.number("ly_d", c.ly_d, Range::ge(3));
  c.height_d = r.number("height_d", c.height_d, Range::ge(4));
  c.plate_thickness_d = r.number("plate_thickness_d", c.plate_thickness_d, Range::cc(0.5, 5));
  if (s.drive.mode == DriveMode::volume && r.has("packing_fraction"))
    r.fail({"packing_fraction", "drive.mode"}, r.assignment("packing_fraction") +
                                   " contradicts drive.mode = \"volume\": the packing is made at "
                                   "drive.volume_fraction; allowed only in pressure mode");
  c.packing_fraction = r.number("packing_fraction", c.packing_fraction, Range::cc(0.3, 0.62));
  if (r.has("packing_overlap_d")) c.packing_overlap_d = r.number("packing_overlap_d", 0.0, Range::cc(1e-12, 0.1));
  c.lees_edwards = r.choice("boundary", "cell boundary", {"plates", "lees_edwards"}, "plates") == "lees_edwards";
}

void read_time(const Reader& r, Scene& s) {
  auto& t = s.time;
  if (r.has("dt_fraction") && r.has("time_step"))
    r.fail({"dt_fraction", "time_step"}, "time.dt_fraction and time.time_step both set the time step: give only one");
  t.dt_fraction = r.number("dt_fraction", t.dt_fraction, Range::oc(0, 0.5));
  t.time_step = r.number("time_step", t.time_step, Range::gt(0));
  t.skin_d = r.number("skin_d", t.skin_d, Range::oc(0, 1));
}

void read_run(const Reader& r, Scene& s) {
  auto& u = s.run;
  u.strain = r.number("strain", u.strain, Range::gt(0));

  if (const toml::node* n = r.node("transient_strain")) {
    if (const auto* str = n->as_string()) {
      if (str->get() != "auto")
        r.fail("transient_strain", r.assignment("transient_strain") +
                                       " is not allowed: allowed a number >= 0 and < run.strain, or \"auto\"");
      u.transient_strain = -1.0;
    } else if (n->is_number()) {
      const double v = *r.number("transient_strain");
      if (!(Range::ge(0).contains(v) && v < u.strain))
        r.out_of_range("transient_strain", ">= 0 and < run.strain = " + format_double(u.strain) + ", or \"auto\"");
      u.transient_strain = v;
    } else {
      r.wrong_type("transient_strain", "a number or \"auto\"");
    }
  }

  u.target_relative_error = r.number("target_relative_error", u.target_relative_error, Range::ge(0));
  const double max_sample = u.strain / 20.0;
  if (auto v = r.number("sample_strain")) {
    if (!(Range::gt(0).contains(*v) && *v <= max_sample))
      r.out_of_range("sample_strain", "> 0 and <= run.strain / 20 = " + format_double(max_sample));
    u.sample_strain = *v;
  } else if (u.sample_strain > max_sample) {
    r.context().fail({"run.sample_strain", "run.strain"},
                     "run.sample_strain = " + format_double(u.sample_strain) +
                         " (the default) is out of range for run.strain = " + format_double(u.strain) +
                         ": allowed > 0 and <= run.strain / 20 = " + format_double(max_sample) +
                         "; give run.sample_strain");
  }

  // Central region: what is left between the plates must be more than a grain thick.
  const double max_exclusion = (s.cell.height_d - 1.0) / 2.0;
  const std::string exclusion_text =
      ">= 0 and < (cell.height_d - 1) / 2 = " + format_double(max_exclusion);
  if (auto v = r.number("central_exclusion_d")) {
    if (!(Range::ge(0).contains(*v) && *v < max_exclusion)) r.out_of_range("central_exclusion_d", exclusion_text);
    u.central_exclusion_d = *v;
  } else if (!(u.central_exclusion_d < max_exclusion)) {
    r.context().fail({"run.central_exclusion_d", "cell.height_d"}, "run.central_exclusion_d = " + format_double(u.central_exclusion_d) +
                                      " (the default) is out of range for cell.height_d = " +
                                      format_double(s.cell.height_d) + ": allowed " + exclusion_text +
                                      "; give run.central_exclusion_d");
  }
  u.profile_bin_d = r.number("profile_bin_d", u.profile_bin_d, Range::gt(0));
  u.progress_seconds = r.number("progress_seconds", u.progress_seconds, Range::ge(0));
  if (auto from = r.string("start_from")) u.start_from = *from;
  if (!u.start_from.empty() && s.cell.lees_edwards)
    r.fail({"start_from", "cell.boundary"}, r.assignment("start_from") + " is not offered with cell.boundary = "
                                            "\"lees_edwards\": a restart carries the plates' state only");
}

void read_engine(const Reader& r, Scene& s) {
  auto& e = s.engine;
  const std::string kind = r.choice("kind", "engine", {"soft", "rigid", "auto"}, "soft");
  e.kind = kind == "rigid" ? EngineKind::rigid : kind == "auto" ? EngineKind::automatic : EngineKind::soft;
  contact::WaltonOptions& w = e.collision;
  w.tangential_restitution = r.number("tangential_restitution", w.tangential_restitution, Range::cc(-1, 1));
  w.tc_model = r.boolean("tc_model", w.tc_model);
  w.tc_keeps_friction = r.boolean("tc_friction", w.tc_keeps_friction);
  w.tc_smooth_fraction = r.number("tc_smooth_below", w.tc_smooth_fraction, Range::cc(0, 1));
  w.soft_coulomb_budget = r.choice("sliding_impulse", "engine sliding impulse", {"soft", "walton"}, "soft") == "soft";
  e.auto_rigid_below = r.number("auto_rigid_below", e.auto_rigid_below, Range::ge(0));
  // auto may pick the rigid engine, whose grains start apart (the packing is built before the choice).
  if (e.kind == EngineKind::automatic && s.cell.packing_overlap_d > 1e-8)
    r.fail({"kind", "cell.packing_overlap_d"},
           "cell.packing_overlap_d = " + format_double(s.cell.packing_overlap_d) +
               " is out of range with engine.kind = \"auto\": allowed <= 1e-8 (hard spheres must start apart)");
  if (s.drive.stress_imposed() && s.cell.lees_edwards)
    r.fail({"drive.shear_stress", "cell.boundary"}, "drive.shear_stress needs cell.boundary = \"plates\": the "
                                                   "stress is imposed on the top plate");
}

void read_output(const Reader& r, Scene& s) {
  auto& o = s.output;
  if (auto file = r.string("file")) {
    if (file->empty()) r.fail("file", "output.file = \"\" is out of range: allowed a non-empty file name");
    o.file = *file;
  }
  o.snapshot_strain = r.number("snapshot_strain", o.snapshot_strain, Range::ge(0));
  o.snapshot_contacts = r.boolean("snapshot_contacts", o.snapshot_contacts);
  o.checkpoint_minutes = r.number("checkpoint_minutes", o.checkpoint_minutes, Range::ge(0));
}

}  // namespace

Scene parse_scene(std::string_view text, std::string_view source, const std::vector<std::string>& overrides) {
  Context ctx{std::string(source)};
  toml::table root = core::parse_toml(text, source);
  for (const auto& o : overrides) core::apply_override(root, o, ctx);
  core::check_unknown_keys(root, schema(), ctx, moved_key);

  Scene s;
  s.source = std::string(source);
  const Reader top(ctx, &root, "");
  read_top(top, s);
  read_grains(top.table("grains"), s);
  read_material(top.table("material"), s);
  read_drive(top.table("drive"), s);
  read_friction(top.table("friction"), s);
  read_cell(top.table("cell"), s);
  read_time(top.table("time"), s);
  read_engine(top.table("engine"), s);
  read_run(top.table("run"), s);
  read_output(top.table("output"), s);
  // What the engine's capability row excludes is refused here, before anything runs.
  if (const auto refusal = engine_refusal(s, s.engine.kind)) {
    std::vector<std::string_view> keys(refusal->keys.begin(), refusal->keys.end());
    switch (keys.size()) {
      case 2: ctx.fail({keys[0], keys[1]}, refusal->message);
      default: ctx.fail({keys[0], keys[1], keys[2]}, refusal->message);
    }
  }
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scene(core::read_text_file(path), path, overrides);
}

std::string scene_to_toml(const Scene& s) {
  std::ostringstream o;
  const auto num = [](double v) { return toml_double(v); };
  const auto yes = [](bool b) { return b ? "true" : "false"; };

  o << "# granrheo scene, resolved: every key written out (docs/scene.md)\n";
  if (!s.source.empty()) o << "# read from " << one_line(s.source) << "\n";
  o << "# preset = " << (s.preset.empty() ? "(none)" : quote(s.preset)) << " (expanded below)\n";
  o << "seed = " << s.seed << "\n";
  o << "threads = " << s.threads << "\n";

  o << "\n[grains]\n";
  o << "diameter = " << num(s.grains.diameter) << "  # [m]\n";
  o << "polydispersity = " << num(s.grains.polydispersity) << "\n";
  o << "density = " << num(s.grains.density) << "  # [kg/m^3], also the material's\n";

  o << "\n[material]\n";
  o << "youngs_modulus = " << num(s.material.youngs_modulus) << "  # [Pa]\n";
  o << "poisson_ratio = " << num(s.material.poisson_ratio) << "\n";
  o << "restitution = " << num(s.material.restitution) << "\n";
  o << "tangential_damping_ratio = " << num(s.material.tangential_damping_ratio) << "\n";

  const auto& f = s.friction;
  o << "\n[friction]\n";
  o << "law = " << quote(f.law) << "\n";
  if (f.law == "coulomb") o << "mu = " << num(f.mu) << "\n";
  if (f.law == "tanh" || f.law == "step") {
    o << "mu1 = " << num(f.mu1) << "\n";
    o << "mu2 = " << num(f.mu2) << "\n";
    o << "critical_force = " << num(f.critical_force) << "  # [N]";
    if (f.critical_force_pd2 > 0.0) o << ", from critical_force_pd2 = " << num(f.critical_force_pd2) << " (F*/(P d^2))";
    if (f.critical_force_ed2 > 0.0) o << ", from critical_force_ed2 = " << num(f.critical_force_ed2) << " (F*/(E d^2))";
    o << "\n";
    if (f.law == "tanh") o << "transition_width_ratio = " << num(f.transition_width_ratio) << "\n";
  }
  const auto list = [&](const std::vector<double>& v) {
    std::string t = "[";
    for (std::size_t k = 0; k < v.size(); ++k) t += (k ? ", " : "") + num(v[k]);
    return t + "]";
  };
  if (f.law == "table2d") {
    o << "table_forces = " << list(f.table2d.forces) << "  # [N]\n";
    o << "table_speeds = " << list(f.table2d.speeds) << "  # [m/s]\n";
    o << "table_mu = [";
    for (std::size_t k = 0; k < f.table2d.mu.size(); ++k) o << (k ? ", " : "") << list(f.table2d.mu[k]);
    o << "]  # one row per force\n";
  }
  if (const auto& v = f.speed; v.active()) {
    o << "speed_law = " << quote(v.law) << "\n";
    o << "speed_combine = " << (v.combination == contact::SpeedCombination::product ? "\"product\"" : "\"sum\"") << "\n";
    if (v.law == "log") o << "speed_a = " << num(v.a) << "\nspeed_v0 = " << num(v.v0) << "  # [m/s]\n";
    if (v.law == "table") {
      o << "speed_table_v = " << list(v.table_v) << "  # [m/s]\n";
      o << "speed_table_value = " << list(v.table_value) << "\n";
    }
    o << "speed_max = " << num(v.max) << "  # [m/s] tabulated up to here, constant beyond\n";
  }

  const bool volume = s.drive.mode == DriveMode::volume;
  o << "\n[cell]\n";
  o << "lx_d = " << num(s.cell.lx_d) << "\n";
  o << "ly_d = " << num(s.cell.ly_d) << "\n";
  o << "height_d = " << num(s.cell.height_d) << "\n";
  o << "plate_thickness_d = " << num(s.cell.plate_thickness_d) << "\n";
  o << "boundary = " << (s.cell.lees_edwards ? "\"lees_edwards\"" : "\"plates\"") << "\n";
  if (s.cell.packing_overlap_d > 0.0) o << "packing_overlap_d = " << num(s.cell.packing_overlap_d) << "\n";
  else o << "# packing_overlap_d: by engine (1e-3 soft, 1e-8 rigid)\n";
  if (!volume)
    o << "packing_fraction = " << num(s.cell.packing_fraction) << "\n";
  else
    o << "# packing_fraction: the packing is made at drive.volume_fraction\n";

  o << "\n[drive]\n";
  o << "mode = " << (volume ? "\"volume\"" : "\"pressure\"") << "\n";
  if (volume)
    o << "volume_fraction = " << num(s.drive.volume_fraction) << "\n";
  else
    o << "pressure = " << num(s.drive.pressure) << "  # [Pa]\n";
  switch (s.drive.rate) {
    case RateControl::top_velocity: o << "top_velocity = " << num(s.drive.rate_value) << "  # [m/s]\n"; break;
    case RateControl::inertial_number: o << "inertial_number = " << num(s.drive.rate_value) << "\n"; break;
    case RateControl::shear_rate: o << "shear_rate = " << num(s.drive.rate_value) << "  # [1/s]\n"; break;
    case RateControl::shear_stress:
      o << "shear_stress = " << num(s.drive.rate_value) << "  # [Pa]\n";
      o << "initial_shear_rate = " << num(s.drive.initial_shear_rate) << "  # [1/s]\n";
      break;
  }
  if (!volume || s.drive.stress_imposed()) {
    o << "\n[drive.servo]\n";
    const char* integrator = s.servo.integrator == ServoIntegrator::adams             ? "adams"
                             : s.servo.integrator == ServoIntegrator::explicit_verlet ? "explicit"
                                                                                      : "bdf";
    o << "integrator = " << quote(integrator) << "\n";
    o << "mass_ratio = " << num(s.servo.mass_ratio) << "\n";
    if (!volume) o << "damping_ratio = " << num(s.servo.damping_ratio) << "\n";
    o << "layer_stiffness = " << yes(s.servo.layer_stiffness) << "\n";
    o << "relative_tolerance = " << num(s.servo.relative_tolerance) << "\n";
  }

  o << "\n[time]\n";
  if (s.time.time_step > 0.0)
    o << "time_step = " << num(s.time.time_step) << "  # [s]\n";
  else
    o << "dt_fraction = " << num(s.time.dt_fraction) << "  # of the Rayleigh time\n";
  o << "skin_d = " << num(s.time.skin_d) << "\n";

  o << "\n[engine]\n";
  o << "kind = "
    << (s.engine.kind == EngineKind::rigid ? "\"rigid\"" : s.engine.kind == EngineKind::automatic ? "\"auto\"" : "\"soft\"")
    << "\n";
  o << "tangential_restitution = " << num(s.engine.collision.tangential_restitution) << "  # beta0, rigid engine\n";
  o << "tc_model = " << yes(s.engine.collision.tc_model) << "\n";
  o << "tc_friction = " << yes(s.engine.collision.tc_keeps_friction) << "\n";
  o << "tc_smooth_below = " << num(s.engine.collision.tc_smooth_fraction) << "  # of t_c\n";
  o << "sliding_impulse = " << (s.engine.collision.soft_coulomb_budget ? "\"soft\"" : "\"walton\"")
    << "  # mu_p kappa(e) J_n as the soft bound, or mu_p J_n\n";
  o << "auto_rigid_below = " << num(s.engine.auto_rigid_below) << "  # rho d^2 gamma_dot^2 / E; 0: the measured crossover\n";

  o << "\n[run]\n";
  o << "strain = " << num(s.run.strain) << "\n";
  if (s.run.transient_strain < 0.0)
    o << "transient_strain = \"auto\"\n";
  else
    o << "transient_strain = " << num(s.run.transient_strain) << "\n";
  o << "target_relative_error = " << num(s.run.target_relative_error) << "\n";
  o << "sample_strain = " << num(s.run.sample_strain) << "\n";
  o << "central_exclusion_d = " << num(s.run.central_exclusion_d) << "\n";
  o << "profile_bin_d = " << num(s.run.profile_bin_d) << "\n";
  o << "progress_seconds = " << num(s.run.progress_seconds) << "  # [s]\n";
  if (!s.run.start_from.empty()) o << "start_from = " << quote(s.run.start_from) << "\n";

  o << "\n[output]\n";
  o << "file = " << quote(s.output.file) << "\n";
  o << "snapshot_strain = " << num(s.output.snapshot_strain) << "\n";
  o << "snapshot_contacts = " << yes(s.output.snapshot_contacts) << "\n";
  o << "checkpoint_minutes = " << num(s.output.checkpoint_minutes) << "\n";
  return o.str();
}

}  // namespace granrheo::rheometer
