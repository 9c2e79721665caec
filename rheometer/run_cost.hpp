#pragma once
// What a run will cost before it runs (docs/accuracy.md): the work a scene asks for
// (particle-steps of compression, transient and averaging; collisions for the rigid engine)
// and the wall and CPU time it takes on this machine, from a throughput model measured by
// `granrheo bench --calibrate` and stored per machine (ThroughputCalibration).
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

/// The work of one run, from its scene alone.
struct RunWork {
  bool rigid = false;              ///< event-driven engine (after engine.kind = "auto" is resolved)
  bool contact_dynamics = false;   ///< contact dynamics (its work: grains times strain, no DEM steps)
  double grains = 0.0;             ///< soft: all grains, plate grains included; rigid: free grains
  double free_grains = 0.0;        ///< the flowing layer
  double compression_steps = 0.0;  ///< DEM steps settling the plate (pressure mode, fresh start)
  double transient_steps = 0.0;    ///< shear steps before the steady state (an estimate when auto)
  double averaging_steps = 0.0;    ///< shear steps averaged
  double strain = 0.0;             ///< [-] run.strain, or where the target-error stop is expected
  double transient_strain = 0.0;   ///< [-] run.transient_strain, or the estimate used for "auto"
  double time_step = 0.0;          ///< [s]
  double shear_rate = 0.0;         ///< [1/s] imposed
  double steps() const { return compression_steps + transient_steps + averaging_steps; }  ///< 0 when rigid
  double particle_steps() const { return grains * steps(); }
};

/// `chained`: the run starts from an earlier state (run.start_from, a sweep's neighbour): no
/// compression. The transient of run.transient_strain = "auto" is taken as 1 strain unit (the
/// MSER transient measured 0.5 on the quick cell and 2.8 on the paper cell at I = 0.1), at most
/// half the strain.
RunWork run_work(const Scene& scene, bool chained = false);

/// The soft engine's wall time per particle-step on this machine, measured in the shear cell
/// itself at two sizes for each thread count; ns(N) = a + b / N between and beyond them (b: the
/// per-step costs of the servo, the plates and the sampling, spread over N grains).
struct ThroughputPoint {
  int threads = 1;
  double grains_small = 0.0, ns_small = 0.0;  ///< [-], [ns] quick cell (10 d), Coulomb
  double grains_large = 0.0, ns_large = 0.0;  ///< [-], [ns] paper cell (20 d), Coulomb
  double cpu_per_wall = 1.0;                  ///< [-] process CPU time / wall time
};

struct ThroughputCalibration {
  std::string machine;        ///< CPU model and core count it was measured on
  std::string date;           ///< ISO 8601, UTC
  std::string code_version;   ///< git describe of the build that measured it
  bool measured = false;      ///< false: the built-in figures of the development machine
  std::vector<ThroughputPoint> soft;         ///< by thread count, ascending
  std::map<std::string, double> law_factor;  ///< cost of a friction law / cost of "coulomb"
  double setup_ns_per_grain = 0.0;  ///< [ns] packing, plates and lists before the first step
  double rigid_factor = 1.0;  ///< measured rigid CPU / rigid_cost_model() of the development machine
  /// Measured contact-dynamics CPU / contact_dynamics_per_grain_strain() of the development
  /// machine, and its wall-time speedup on the calibration's threads (optional in the file).
  double cd_factor = 1.0, cd_speedup = 1.36;
  /// Imposed volume: cost per particle-step / that of the calibration's imposed pressure at the
  /// same rate (no servo ODE each step, a slightly looser layer).
  double volume_factor = 1.0;
  /// Relative change of the cost per particle-step per unit of the affine displacement number
  /// gamma_dot h dt / skin (list rebuilds: the top grains cross the skin in skin / (gamma_dot h dt)
  /// steps), measured between two rates at imposed volume.
  double rebuild_sensitivity = 0.0;
};

/// [-] gamma_dot h dt / skin: how far the top grains move per step, in skins; the list
/// rebuild rate grows with it.
double affine_displacement_number(const RunWork& w, const Scene& scene);
/// The same for the calibration's drive (P = 1000 Pa, I = 0.1, E = 1e7 Pa, skin 0.1 d) in a
/// cell of the scene's height (the calibration's two cells measured their own heights).
double calibration_displacement_number(const Scene& scene);

/// What the development machine measured (AMD EPYC VM, 2 cores, 2026-12-17), used when this
/// machine has no calibration file.
ThroughputCalibration default_calibration();

/// The calibration file: $GRANRHEO_CALIBRATION, else $XDG_CONFIG_HOME/granrheo/calibration.toml,
/// else $HOME/.config/granrheo/calibration.toml.
std::string calibration_path();
/// Reads it; returns default_calibration() when the file does not exist. Throws InputError
/// naming the file and the key when it exists but is not a valid calibration.
ThroughputCalibration load_calibration(const std::string& path);
ThroughputCalibration parse_calibration(std::string_view text, std::string_view source);
std::string calibration_to_toml(const ThroughputCalibration& c);

/// [ns] wall per particle-step of the soft engine at `grains` and `threads`, Coulomb friction.
double soft_ns_per_particle_step(const ThroughputCalibration& c, double grains, int threads);

struct CostEstimate {
  RunWork work;
  int threads = 1;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;
  double ns_per_particle_step = 0.0;  ///< [ns] wall (soft engine)
  std::string basis;                  ///< where the throughput came from, in words
  std::vector<std::string> notes;     ///< what the estimate assumed beyond the calibration
};

/// [-] the OpenMP threads a scene runs with (scene.threads, 0: all cores).
int scene_threads(const Scene& scene);
CostEstimate estimate_cost(const Scene& scene, const ThroughputCalibration& c, bool chained = false);

/// The one machine-readable line: "estimate: particle_steps=N wall_s=X cpu_s=Y".
std::string estimate_line(double particle_steps, double wall_seconds, double cpu_seconds);
/// The human-readable lines before it: the work by stage, the threads and the basis.
std::string describe_estimate(const CostEstimate& e);

}  // namespace granrheo::rheometer
