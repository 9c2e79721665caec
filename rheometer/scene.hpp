#pragma once
// A shear-cell scene: everything a run needs, read from a TOML file (docs/scene.md is the
// reference of every key). Lengths of the cell are in grain diameters (keys ending in _d);
// everything else is SI.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "contact/friction_registry.hpp"
#include "contact/material.hpp"
#include "contact/speed_spec.hpp"
#include "contact/walton_options.hpp"

namespace granrheo::rheometer {

enum class DriveMode { pressure, volume };
/// How the top plate's horizontal speed is chosen: imposed (a velocity, an inertial number, a
/// shear rate) or servoed so that the layer's shear stress on the plate equals an imposed one.
enum class RateControl { top_velocity, inertial_number, shear_rate, shear_stress };
/// How the top plate's ODEs are integrated (vertical under imposed pressure, horizontal under
/// imposed shear stress).
enum class ServoIntegrator { bdf, adams, explicit_verlet };

struct GrainSpec {
  double diameter = 1e-3;      ///< [m] mean diameter d
  double polydispersity = 0.0; ///< [-] diameters uniform in d (1 +- polydispersity), in [0, 0.5]
  double density = 2500.0;     ///< [kg/m^3] rho_p
};

/// The [friction] table: a law of the registry (contact/friction_registry.hpp) and its keys.
/// The critical force F* may be given in newtons or reduced by P d^2 (pressure mode) or E d^2.
using FrictionSceneSpec = contact::FrictionSpec;

struct CellSpec {
  double lx_d = 10.0;               ///< [d] flow direction, periodic
  double ly_d = 10.0;               ///< [d] vorticity direction, periodic
  double height_d = 10.0;           ///< [d] gap between the plates' inner planes at insertion
  double plate_thickness_d = 1.5;   ///< [d] slab of the packing frozen into each plate
  double packing_fraction = 0.56;   ///< [-] volume fraction of the initial random packing (pressure mode)
  /// Wall-free shear (rigid engine, volume mode): Lees-Edwards images along z instead of
  /// plates; the box is lx x ly x height, periodic in all three directions.
  bool lees_edwards = false;
  /// [d] largest overlap the initial packing keeps; < 0: by engine (1e-3 soft, 1e-8 rigid,
  /// which needs hard spheres apart). Equal values give both engines the same plates.
  double packing_overlap_d = -1.0;
  /// m* of grain-plate contacts (their damping): false, "free_grain", m* = m_free (SPEC §1, a
  /// plate of infinite mass); true, "both_grains", m_i m_j/(m_i + m_j) with the plate grain's
  /// own mass, as LAMMPS without fix rigid (soft engine).
  bool plate_grain_own_mass = false;
};

struct DriveSpec {
  DriveMode mode = DriveMode::pressure;
  double pressure = 1000.0;        ///< [Pa] imposed normal stress (pressure mode)
  double volume_fraction = 0.55;   ///< [-] global phi of the layer (volume mode)
  RateControl rate = RateControl::inertial_number;
  double rate_value = 0.1;         ///< [m/s], [-], [1/s] or [Pa] (shear_stress) by `rate`
  /// [1/s] shear_stress only: the shear rate of the starting linear profile (and of the sample
  /// interval, run.sample_strain at this rate); the plate's speed then follows its ODE.
  double initial_shear_rate = 0.0;
  bool stress_imposed() const { return rate == RateControl::shear_stress; }
};

struct ServoSpec {
  ServoIntegrator integrator = ServoIntegrator::bdf;
  double mass_ratio = 1.0;          ///< [-] plate mass M_w / total mass of its grains
  double damping_ratio = 0.0;       ///< [-] plate damping c / (2 sqrt(k_layer M_w)) at the start
  bool layer_stiffness = true;      ///< linearise F_z(z) with the contacts' stiffness (and use it as Jacobian)
  double relative_tolerance = 1e-6; ///< [-] CVODE rtol on the plate's displacement and velocity within a step
};

struct TimeSpec {
  double dt_fraction = 0.1;  ///< [-] dt = fraction * Rayleigh time (used when time_step = 0)
  double time_step = 0.0;    ///< [s] explicit dt, 0: from dt_fraction
  double skin_d = 0.1;       ///< [d] Verlet skin
  /// [-] contact dynamics: the step h = this / gamma_dot, the strain of a step (the relative
  /// displacement of neighbours in it, in d)
  double cd_strain_per_step = 1e-3;
};

struct RunSpec {
  double strain = 45.0;                ///< [-] total shear strain V_top t / h
  double transient_strain = -1.0;      ///< [-] strain dropped before averaging; < 0: detected (MSER)
  double target_relative_error = 0.0;  ///< [-] stop once mu, phi (and P* at imposed volume) reach it (0: off)
  double target_min_steady_strain = 2.0;  ///< [-] and only after this much steady strain
  double sample_strain = 0.01;         ///< [-] strain between samples of the time series
  double central_exclusion_d = 3.0;    ///< [d] excluded next to each plate for bulk observables
  double profile_bin_d = 0.5;          ///< [d] bin width of the profiles v_x(z), phi(z)
  double progress_seconds = 2.0;       ///< [s] wall time between progress lines (0: none)
  /// Result file of an earlier run of the same cell (same grains, seed and gap) whose final
  /// state this run starts from, its affine flow set to this rate; "" : a fresh start.
  std::string start_from;
};

/// Which engine integrates the grains (SPEC §7, §7b): the soft Hertz-Mindlin engine, the
/// event-driven rigid limit, contact dynamics (the rigid limit with enduring contacts), or
/// the cheapest of those for the scene.
enum class EngineKind { soft, rigid, contact_dynamics, automatic };

/// The contact-dynamics solver (core/contact_dynamics_engine.hpp).
struct ContactDynamicsSpec {
  double tolerance = 1e-4;    ///< [-] momentum change of a Gauss-Seidel sweep over the impulses' sum
  int max_iterations = 5000;  ///< sweeps per step before the step fails
  double theta = 0.5;         ///< [-] q+ = q- + h (theta v+ + (1 - theta) v-), in [0.5, 1]
  double relaxation = 1.0;    ///< [-] fraction of the way to each local solution, in (0, 1]
};

struct EngineSpec {
  EngineKind kind = EngineKind::soft;
  contact::WaltonOptions collision;  ///< the rigid engine's collision rule
  ContactDynamicsSpec cd;            ///< the contact-dynamics solver
  /// [-] `auto` takes the rigid engine when rho d^2 gamma_dot^2 / E is below this; 0: below
  /// the measured cost crossover at the scene's phi (rigid_cost_model()).
  double auto_rigid_below = 0.0;
  /// [largest diameters] the rigid engine's neighbour-list shell; 0 ("auto"): chosen from the
  /// volume fraction (core::auto_list_shell).
  double list_shell = 0.0;
};

struct OutputSpec {
  std::string file = "run.h5";     ///< HDF5 result; an XDMF file of the same stem goes beside it
  double snapshot_strain = 0.0;    ///< [-] strain between snapshots (0: none)
  bool snapshot_contacts = false;  ///< snapshots also store every contact with its forces
  /// [min] wall time between checkpoints (the complete state, beside the result: see
  /// checkpoint_path_for); 0: none, except the one written when the run is interrupted.
  double checkpoint_minutes = 5.0;
};

struct Scene {
  std::string source;        ///< file name the scene came from (for messages)
  std::string preset;        ///< quick | paper | "" (none)
  std::uint64_t seed = 1;
  int threads = 0;           ///< OpenMP threads, 0: all cores
  GrainSpec grains;
  contact::Material material;  ///< density is grains.density
  FrictionSceneSpec friction;
  CellSpec cell;
  DriveSpec drive;
  ServoSpec servo;
  TimeSpec time;
  EngineSpec engine;
  RunSpec run;
  OutputSpec output;
};

/// Reads a scene file and applies `overrides` in order: "section.key=value" (value in TOML
/// syntax, a bare word taken as a string; an inline table replaces the whole table, e.g.
/// "friction={law=\"tanh\", critical_force_pd2=0.1}") or "~section.key" (removes the key or
/// table, as if the file did not have it; the CLI spells it --unset section.key). Throws InputError naming the file, the key, the value and
/// what is allowed for: a missing or unreadable file, a TOML syntax error, an unknown key
/// (with the closest known key as suggestion), a wrong type, a value out of range,
/// contradictory settings (e.g. two rate keys, a volume fraction in pressure mode).
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from TOML text; `source` names it in messages.
Scene parse_scene(std::string_view text, std::string_view source,
                  const std::vector<std::string>& overrides = {});

/// The scene as complete TOML (every key, presets expanded), parseable by parse_scene.
std::string scene_to_toml(const Scene& scene);

}  // namespace granrheo::rheometer
