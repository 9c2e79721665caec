// Every key of a scene, declared once (docs/scene.md is the reference of each): its type, range
// and field, the contradictions it can make with the keys read before it, and how the resolved
// scene writes it back.
#include <algorithm>
#include <cmath>
#include <limits>

#include "contact/friction_registry.hpp"
#include "core/errors.hpp"
#include "rheometer/scene_keys.hpp"

namespace granrheo::rheometer {

namespace {

using core::format_double;
using core::quote;
using core::Range;
using core::Reader;
using core::toml_double;

/// drive.mode = "..." as a phrase for messages ("(the default)" when not written).
std::string mode_phrase(const Reader& r, const Scene& s) {
  const std::string mode = s.drive.mode == DriveMode::volume ? "volume" : "pressure";
  return "drive.mode = " + quote(mode) + (r.has("mode") ? "" : " (the default)");
}

bool volume_mode(const Scene& s) { return s.drive.mode == DriveMode::volume; }

// ---- the top level ------------------------------------------------------------------------

void apply_preset(Scene& s) {
  if (s.preset == "paper") {
    s.cell.lx_d = s.cell.ly_d = s.cell.height_d = 20.0;
    s.run.strain = 45.0;
  }
  // quick: the defaults of the structs.
}

SceneSection top_section() {
  return {
      .path = "",
      .echo_rank = 0,
      .keys = {{"preset",
                [](const Reader& r, Scene& s) {
                  s.preset = r.choice("preset", "preset", {"quick", "paper"}, "");
                  apply_preset(s);
                },
                [](std::ostream& o, const Scene& s) {
                  o << "# preset = " << (s.preset.empty() ? "(none)" : quote(s.preset)) << " (expanded below)\n";
                }},
               {"seed",
                [](const Reader& r, Scene& s) {
                  if (auto seed = r.integer("seed")) {
                    if (*seed < 0) r.out_of_range("seed", ">= 0");
                    s.seed = static_cast<std::uint64_t>(*seed);
                  }
                },
                [](std::ostream& o, const Scene& s) { o << "seed = " << s.seed << "\n"; }},
               {"threads",
                [](const Reader& r, Scene& s) {
                  if (auto threads = r.integer("threads")) {
                    if (*threads < 0) r.out_of_range("threads", ">= 0 (0: all cores)");
                    if (*threads > std::numeric_limits<int>::max())
                      r.out_of_range("threads", "in [0, " + std::to_string(std::numeric_limits<int>::max()) + "]");
                    s.threads = static_cast<int>(*threads);
                  }
                },
                [](std::ostream& o, const Scene& s) { o << "threads = " << s.threads << "\n"; }}},
      .tables = {"grains", "material", "friction", "cell", "drive", "time", "engine", "run", "output"}};
}

// ---- grains and material ------------------------------------------------------------------

SceneSection grains_section() {
  return {.path = "grains",
          .echo_rank = 1,
          .keys = {number_key("diameter", [](auto& s) -> auto& { return s.grains.diameter; }, Range::gt(0), "  # [m]"),
                   number_key("polydispersity", [](auto& s) -> auto& { return s.grains.polydispersity; }, Range::cc(0, 0.5)),
                   number_key("density", [](auto& s) -> auto& { return s.grains.density; }, Range::gt(0),
                              "  # [kg/m^3], also the material's")}};
}

SceneSection material_section() {
  return {.path = "material",
          .echo_rank = 2,
          .keys = {number_key("youngs_modulus", [](auto& s) -> auto& { return s.material.youngs_modulus; }, Range::gt(0),
                              "  # [Pa]"),
                   number_key("poisson_ratio", [](auto& s) -> auto& { return s.material.poisson_ratio; }, Range::oo(-1, 0.5)),
                   number_key("restitution", [](auto& s) -> auto& { return s.material.restitution; }, Range::oc(0, 1)),
                   number_key("tangential_damping_ratio",
                              [](auto& s) -> auto& { return s.material.tangential_damping_ratio; }, Range::ge(0))},
          .after = [](const Reader&, Scene& s) { s.material.density = s.grains.density; }};
}

// ---- drive --------------------------------------------------------------------------------

const std::vector<std::pair<std::string, RateControl>>& rate_keys() {
  static const std::vector<std::pair<std::string, RateControl>> keys = {{"top_velocity", RateControl::top_velocity},
                                                                        {"inertial_number", RateControl::inertial_number},
                                                                        {"shear_rate", RateControl::shear_rate},
                                                                        {"shear_stress", RateControl::shear_stress}};
  return keys;
}

/// One of the keys that set the top plate's horizontal drive (only one may be given).
SceneKey rate_key(const std::string& name, RateControl rate, const char* comment) {
  return {name,
          [=](const Reader& r, Scene& s) {
            if (!r.has(name)) return;
            s.drive.rate = rate;
            const auto v = r.number(name);
            if (!Range::gt(0).contains(*v)) r.out_of_range(name, "> 0");
            s.drive.rate_value = *v;
          },
          [=](std::ostream& o, const Scene& s) {
            if (s.drive.rate == rate) o << name << " = " << toml_double(s.drive.rate_value) << comment << "\n";
          }};
}

SceneSection drive_section() {
  return {
      .path = "drive",
      .echo_rank = 5,
      .keys = {choice_key("mode", "drive mode",
                          std::vector<std::pair<std::string, DriveMode>>{{"pressure", DriveMode::pressure},
                                                                         {"volume", DriveMode::volume}},
                          [](auto& s) -> auto& { return s.drive.mode; }),
               {"volume_fraction",
                [](const Reader& r, Scene& s) {
                  if (!volume_mode(s) && r.has("volume_fraction"))
                    r.fail({"volume_fraction", "mode"}, r.assignment("volume_fraction") + " contradicts " + mode_phrase(r, s) +
                                                            ": the volume fraction is imposed only with drive.mode = \"volume\"");
                  if (volume_mode(s)) s.drive.volume_fraction = r.number("volume_fraction", s.drive.volume_fraction, Range::co(0.3, 0.63));
                },
                [](std::ostream& o, const Scene& s) {
                  if (volume_mode(s)) o << "volume_fraction = " << toml_double(s.drive.volume_fraction) << "\n";
                }},
               {"pressure",
                [](const Reader& r, Scene& s) {
                  if (volume_mode(s) && r.has("pressure"))
                    r.fail({"pressure", "mode"}, r.assignment("pressure") + " contradicts " + mode_phrase(r, s) +
                                                     ": the pressure is imposed only in pressure mode (in volume mode it is measured)");
                  if (!volume_mode(s)) s.drive.pressure = r.number("pressure", s.drive.pressure, Range::gt(0));
                },
                [](std::ostream& o, const Scene& s) {
                  if (!volume_mode(s)) o << "pressure = " << toml_double(s.drive.pressure) << "  # [Pa]\n";
                }},
               rate_key("top_velocity", RateControl::top_velocity, "  # [m/s]"),
               rate_key("inertial_number", RateControl::inertial_number, ""),
               rate_key("shear_rate", RateControl::shear_rate, "  # [1/s]"),
               rate_key("shear_stress", RateControl::shear_stress, "  # [Pa]"),
               // Imposed shear stress: the plate's speed is servoed; it starts from a given shear rate.
               {"initial_shear_rate",
                [](const Reader& r, Scene& s) {
                  if (s.drive.stress_imposed()) {
                    if (!r.has("initial_shear_rate"))
                      r.fail("shear_stress", r.assignment("shear_stress") +
                                                 " needs drive.initial_shear_rate [1/s], the rate of the starting linear "
                                                 "profile (and of the sample interval); the plate's speed then follows its ODE");
                    s.drive.initial_shear_rate = r.number("initial_shear_rate", 0.0, Range::gt(0));
                  } else if (r.has("initial_shear_rate")) {
                    r.fail("initial_shear_rate", r.assignment("initial_shear_rate") +
                                                     " is used only with drive.shear_stress (an imposed rate needs no starting rate)");
                  }
                },
                [](std::ostream& o, const Scene& s) {
                  if (s.drive.stress_imposed())
                    o << "initial_shear_rate = " << toml_double(s.drive.initial_shear_rate) << "  # [1/s]\n";
                }}},
      .tables = {"servo"},
      // Contradictions of the mode, and the one rate key, before any value is read.
      .before =
          [](const Reader& r, const Scene&) {
            const bool volume = r.string("mode").value_or("pressure") == "volume";
            Scene moded;
            moded.drive.mode = volume ? DriveMode::volume : DriveMode::pressure;
            const std::string mode_text = mode_phrase(r, moded);
            if (volume && r.has("inertial_number"))
              r.fail({"inertial_number", "mode"}, r.assignment("inertial_number") + " contradicts " + mode_text +
                                                      ": allowed in volume mode drive.top_velocity or drive.shear_rate");
            if (volume && r.has("servo") && !r.has("shear_stress"))
              r.fail({"servo", "mode"}, "[drive.servo] contradicts " + mode_text +
                                            ": the top plate does not move vertically in volume mode (pressure mode, or "
                                            "drive.shear_stress for the plate's horizontal motion)");
            std::vector<std::string> given;
            for (const auto& [key, rate] : rate_keys())
              if (r.has(key)) given.push_back(key);
            if (given.size() > 1)
              r.fail({given[0], given[1]}, r.key(given[0]) + " and " + r.key(given[1]) + " both set the shear rate: give only one");
            if (given.empty() && volume)
              r.fail("mode", mode_text + " needs a shear rate: give drive.top_velocity, drive.shear_rate or drive.shear_stress");
          }};
}

SceneSection servo_section() {
  return {.path = "drive.servo",
          .echo_rank = 6,
          .keys = {choice_key("integrator", "servo integrator",
                              std::vector<std::pair<std::string, ServoIntegrator>>{{"bdf", ServoIntegrator::bdf},
                                                                                   {"adams", ServoIntegrator::adams},
                                                                                   {"explicit", ServoIntegrator::explicit_verlet}},
                              [](auto& s) -> auto& { return s.servo.integrator; }),
                   number_key("mass_ratio", [](auto& s) -> auto& { return s.servo.mass_ratio; }, Range::gt(0)),
                   {"damping_ratio",
                    [](const Reader& r, Scene& s) {
                      if (volume_mode(s) && r.has("damping_ratio")) {
                        r.fail("damping_ratio", "drive.servo.damping_ratio damps the plate's vertical motion, which is fixed "
                                                "with drive.mode = \"volume\"; allowed under imposed volume: integrator, "
                                                "mass_ratio, layer_stiffness, relative_tolerance");
                      }
                      s.servo.damping_ratio = r.number("damping_ratio", s.servo.damping_ratio, Range::ge(0));
                    },
                    [](std::ostream& o, const Scene& s) {
                      if (!volume_mode(s)) o << "damping_ratio = " << toml_double(s.servo.damping_ratio) << "\n";
                    }},
                   boolean_key("layer_stiffness", [](auto& s) -> auto& { return s.servo.layer_stiffness; }),
                   number_key("relative_tolerance", [](auto& s) -> auto& { return s.servo.relative_tolerance; },
                              Range::oc(0, 1e-2))},
          // The plate moves vertically (imposed pressure) or horizontally (imposed shear stress).
          .in_force = [](const Scene& s) { return !volume_mode(s) || s.drive.stress_imposed(); }};
}

// ---- friction: the registry's laws own their keys -------------------------------------------

SceneSection friction_section() {
  SceneSection f{.path = "friction",
                 .echo_rank = 3,
                 .read =
                     [](const Reader& r, Scene& s) {
                       const contact::ForceScales scales{.pressure_imposed = !volume_mode(s),
                                                         .pressure = s.drive.pressure,
                                                         .youngs_modulus = s.material.youngs_modulus,
                                                         .diameter = s.grains.diameter};
                       contact::read_friction(r, s.friction, scales);
                     },
                 .write = [](std::ostream& o, const Scene& s) { contact::write_friction(o, s.friction); }};
  for (const auto& k : contact::friction_keys()) f.keys.push_back({k});
  return f;
}

// ---- cell, time, engine, run, output ------------------------------------------------------

SceneSection cell_section() {
  return {
      .path = "cell",
      .echo_rank = 4,
      .keys = {number_key("lx_d", [](auto& s) -> auto& { return s.cell.lx_d; }, Range::ge(3)),
               number_key("ly_d", [](auto& s) -> auto& { return s.cell.ly_d; }, Range::ge(3)),
               number_key("height_d", [](auto& s) -> auto& { return s.cell.height_d; }, Range::ge(4)),
               number_key("plate_thickness_d", [](auto& s) -> auto& { return s.cell.plate_thickness_d; }, Range::cc(0.5, 5)),
               // The boundary first in the echo, before what depends on the engine and the drive.
               choice_key("boundary", "cell boundary",
                          std::vector<std::pair<std::string, bool>>{{"plates", false}, {"lees_edwards", true}},
                          [](auto& s) -> auto& { return s.cell.lees_edwards; }),
               choice_key("plate_contact_mass", "plate contact mass",
                          std::vector<std::pair<std::string, bool>>{{"free_grain", false}, {"both_grains", true}},
                          [](auto& s) -> auto& { return s.cell.plate_grain_own_mass; }),
               {"packing_overlap_d",
                [](const Reader& r, Scene& s) {
                  if (r.has("packing_overlap_d"))
                    s.cell.packing_overlap_d = r.number("packing_overlap_d", 0.0, Range::cc(1e-12, 0.1));
                },
                [](std::ostream& o, const Scene& s) {
                  if (s.cell.packing_overlap_d > 0.0) o << "packing_overlap_d = " << toml_double(s.cell.packing_overlap_d) << "\n";
                  else o << "# packing_overlap_d: by engine (1e-3 soft, 1e-8 rigid)\n";
                }},
               {"packing_fraction",
                [](const Reader& r, Scene& s) {
                  if (volume_mode(s) && r.has("packing_fraction"))
                    r.fail({"packing_fraction", "drive.mode"}, r.assignment("packing_fraction") +
                                                                   " contradicts drive.mode = \"volume\": the packing is made at "
                                                                   "drive.volume_fraction; allowed only in pressure mode");
                  s.cell.packing_fraction = r.number("packing_fraction", s.cell.packing_fraction, Range::cc(0.3, 0.62));
                },
                [](std::ostream& o, const Scene& s) {
                  if (!volume_mode(s)) o << "packing_fraction = " << toml_double(s.cell.packing_fraction) << "\n";
                  else o << "# packing_fraction: the packing is made at drive.volume_fraction\n";
                }}}};
}

SceneSection time_section() {
  return {.path = "time",
          .echo_rank = 7,
          .keys = {{"dt_fraction",
                    [](const Reader& r, Scene& s) {
                      s.time.dt_fraction = r.number("dt_fraction", s.time.dt_fraction, Range::oc(0, 0.5));
                    },
                    [](std::ostream& o, const Scene& s) {
                      if (s.time.time_step > 0.0) o << "time_step = " << toml_double(s.time.time_step) << "  # [s]\n";
                      else o << "dt_fraction = " << toml_double(s.time.dt_fraction) << "  # of the Rayleigh time\n";
                    }},
                   {"time_step",
                    [](const Reader& r, Scene& s) {
                      s.time.time_step = r.number("time_step", s.time.time_step, Range::gt(0));
                    },
                    [](std::ostream&, const Scene&) {}},  // written with dt_fraction: one of the two
                   number_key("skin_d", [](auto& s) -> auto& { return s.time.skin_d; }, Range::oc(0, 1)),
                   number_key("cd_strain_per_step", [](auto& s) -> auto& { return s.time.cd_strain_per_step; },
                              Range::oc(0, 0.05), "  # contact dynamics: h = this / gamma_dot")},
          .before =
              [](const Reader& r, const Scene&) {
                if (r.has("dt_fraction") && r.has("time_step"))
                  r.fail({"dt_fraction", "time_step"}, "time.dt_fraction and time.time_step both set the time step: give only one");
              }};
}

SceneSection engine_section() {
  return {
      .path = "engine",
      .echo_rank = 8,
      .keys = {choice_key("kind", "engine",
                          std::vector<std::pair<std::string, EngineKind>>{
                              {"soft", EngineKind::soft}, {"rigid", EngineKind::rigid},
                              {"contact_dynamics", EngineKind::contact_dynamics}, {"auto", EngineKind::automatic}},
                          [](auto& s) -> auto& { return s.engine.kind; }),
               number_key("tangential_restitution", [](auto& s) -> auto& { return s.engine.collision.tangential_restitution; },
                          Range::cc(-1, 1), "  # beta0, rigid engine"),
               boolean_key("tc_model", [](auto& s) -> auto& { return s.engine.collision.tc_model; }),
               boolean_key("tc_friction", [](auto& s) -> auto& { return s.engine.collision.tc_keeps_friction; }),
               number_key("tc_smooth_below", [](auto& s) -> auto& { return s.engine.collision.tc_smooth_fraction; },
                          Range::cc(0, 1), "  # of t_c"),
               choice_key("sliding_impulse", "engine sliding impulse",
                          std::vector<std::pair<std::string, bool>>{{"soft", true}, {"walton", false}},
                          [](auto& s) -> auto& { return s.engine.collision.soft_coulomb_budget; },
                          "  # mu_p kappa(e) J_n as the soft bound, or mu_p J_n"),
               number_or_auto_key("list_shell", [](auto& s) -> auto& { return s.engine.list_shell; }, Range::oc(0, 2), 0.0,
                                  "  # [largest diameters] rigid engine's neighbour-list shell"),
               number_key("auto_rigid_below", [](auto& s) -> auto& { return s.engine.auto_rigid_below; }, Range::ge(0),
                          "  # rho d^2 gamma_dot^2 / E; 0: the measured crossover"),
               number_key("cd_tolerance", [](auto& s) -> auto& { return s.engine.cd.tolerance; }, Range::oo(0, 1),
                          "  # contact dynamics: momentum change of a sweep / impulses"),
               {"cd_max_iterations",
                [](const Reader& r, Scene& s) {
                  if (auto n = r.integer("cd_max_iterations")) {
                    if (*n < 1 || *n > 100000000) r.out_of_range("cd_max_iterations", "in [1, 100000000]");
                    s.engine.cd.max_iterations = static_cast<int>(*n);
                  }
                },
                [](std::ostream& o, const Scene& s) {
                  o << "cd_max_iterations = " << s.engine.cd.max_iterations << "  # Gauss-Seidel sweeps per step\n";
                }},
               number_key("cd_theta", [](auto& s) -> auto& { return s.engine.cd.theta; }, Range::cc(0.5, 1)),
               number_key("cd_relaxation", [](auto& s) -> auto& { return s.engine.cd.relaxation; }, Range::oc(0, 1))},
      .after =
          [](const Reader& r, Scene& s) {
            // auto may pick the rigid engine, whose grains start apart (the packing is built before the choice).
            if (s.engine.kind == EngineKind::automatic && s.cell.packing_overlap_d > 1e-8)
              r.fail({"kind", "cell.packing_overlap_d"},
                     "cell.packing_overlap_d = " + format_double(s.cell.packing_overlap_d) +
                         " is out of range with engine.kind = \"auto\": allowed <= 1e-8 (hard spheres must start apart)");
            if (s.drive.stress_imposed() && s.cell.lees_edwards)
              r.fail({"drive.shear_stress", "cell.boundary"},
                     "drive.shear_stress needs cell.boundary = \"plates\": the stress is imposed on the top plate");
          }};
}

SceneSection run_section() {
  return {
      .path = "run",
      .echo_rank = 9,
      .keys =
          {number_key("strain", [](auto& s) -> auto& { return s.run.strain; }, Range::gt(0)),
           {"transient_strain",
            [](const Reader& r, Scene& s) {
              const toml::node* n = r.node("transient_strain");
              if (!n) return;
              if (const auto* str = n->as_string()) {
                if (str->get() != "auto")
                  r.fail("transient_strain", r.assignment("transient_strain") +
                                                 " is not allowed: allowed a number >= 0 and < run.strain, or \"auto\"");
                s.run.transient_strain = -1.0;
              } else if (n->is_number()) {
                const double v = *r.number("transient_strain");
                if (!(Range::ge(0).contains(v) && v < s.run.strain))
                  r.out_of_range("transient_strain", ">= 0 and < run.strain = " + format_double(s.run.strain) + ", or \"auto\"");
                s.run.transient_strain = v;
              } else {
                r.wrong_type("transient_strain", "a number or \"auto\"");
              }
            },
            [](std::ostream& o, const Scene& s) {
              if (s.run.transient_strain < 0.0) o << "transient_strain = \"auto\"\n";
              else o << "transient_strain = " << toml_double(s.run.transient_strain) << "\n";
            }},
           number_key("target_relative_error", [](auto& s) -> auto& { return s.run.target_relative_error; }, Range::ge(0)),
           number_key("target_min_steady_strain", [](auto& s) -> auto& { return s.run.target_min_steady_strain; }, Range::ge(0)),
           {"sample_strain",
            [](const Reader& r, Scene& s) {
              auto& u = s.run;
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
            },
            [](std::ostream& o, const Scene& s) { o << "sample_strain = " << toml_double(s.run.sample_strain) << "\n"; }},
           // Central region: what is left between the plates must be more than a grain thick.
           {"central_exclusion_d",
            [](const Reader& r, Scene& s) {
              auto& u = s.run;
              const double max_exclusion = (s.cell.height_d - 1.0) / 2.0;
              const std::string text = ">= 0 and < (cell.height_d - 1) / 2 = " + format_double(max_exclusion);
              if (auto v = r.number("central_exclusion_d")) {
                if (!(Range::ge(0).contains(*v) && *v < max_exclusion)) r.out_of_range("central_exclusion_d", text);
                u.central_exclusion_d = *v;
              } else if (!(u.central_exclusion_d < max_exclusion)) {
                r.context().fail({"run.central_exclusion_d", "cell.height_d"},
                                 "run.central_exclusion_d = " + format_double(u.central_exclusion_d) +
                                     " (the default) is out of range for cell.height_d = " + format_double(s.cell.height_d) +
                                     ": allowed " + text + "; give run.central_exclusion_d");
              }
            },
            [](std::ostream& o, const Scene& s) {
              o << "central_exclusion_d = " << toml_double(s.run.central_exclusion_d) << "\n";
            }},
           number_key("profile_bin_d", [](auto& s) -> auto& { return s.run.profile_bin_d; }, Range::gt(0)),
           number_key("progress_seconds", [](auto& s) -> auto& { return s.run.progress_seconds; }, Range::ge(0), "  # [s]"),
           {"start_from",
            [](const Reader& r, Scene& s) {
              if (auto from = r.string("start_from")) s.run.start_from = *from;
              if (!s.run.start_from.empty() && s.cell.lees_edwards)
                r.fail({"start_from", "cell.boundary"}, r.assignment("start_from") + " is not offered with cell.boundary = "
                                                                                     "\"lees_edwards\": a restart carries the plates' state only");
            },
            [](std::ostream& o, const Scene& s) {
              if (!s.run.start_from.empty()) o << "start_from = " << quote(s.run.start_from) << "\n";
            }}}};
}

SceneSection output_section() {
  return {.path = "output",
          .echo_rank = 10,
          .keys = {{"file",
                    [](const Reader& r, Scene& s) {
                      if (auto file = r.string("file")) {
                        if (file->empty()) r.fail("file", "output.file = \"\" is out of range: allowed a non-empty file name");
                        s.output.file = *file;
                      }
                    },
                    [](std::ostream& o, const Scene& s) { o << "file = " << quote(s.output.file) << "\n"; }},
                   number_key("snapshot_strain", [](auto& s) -> auto& { return s.output.snapshot_strain; }, Range::ge(0)),
                   boolean_key("snapshot_contacts", [](auto& s) -> auto& { return s.output.snapshot_contacts; }),
                   number_key("checkpoint_minutes", [](auto& s) -> auto& { return s.output.checkpoint_minutes; }, Range::ge(0))}};
}

}  // namespace

const std::vector<SceneSection>& scene_sections() {
  static const std::vector<SceneSection> sections = {top_section(),    grains_section(), material_section(),
                                                     drive_section(),  servo_section(),  friction_section(),
                                                     cell_section(),   time_section(),   engine_section(),
                                                     run_section(),    output_section()};
  return sections;
}

}  // namespace granrheo::rheometer
