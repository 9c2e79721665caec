#pragma once
// The result file of one run: HDF5 (readable with h5py) plus an XDMF file beside it so that
// ParaView opens the snapshots. Both are written to temporary names and renamed when
// complete, so a killed run never leaves a file that looks whole.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace granrheo::rheometer {

/// Columns of equal length sampled along the run (one row per sample).
struct TimeSeries {
  std::vector<std::string> names;              ///< column names, e.g. "strain", "mu_top"
  std::vector<std::string> units;              ///< one per column, e.g. "-", "Pa", "1/s"
  std::vector<std::vector<double>> columns;    ///< columns[c][row]
};

/// Steady-state profile along z (bins between the plates' inner planes).
struct Profile {
  std::vector<double> z;              ///< [m] bin centres above the bottom plate's inner plane
  std::vector<double> velocity_x;     ///< [m/s] mean v_x of the free grains
  std::vector<double> velocity_x_error;
  std::vector<double> volume_fraction;  ///< [-] exact sphere-slab solid fraction (all grains)
  std::vector<double> volume_fraction_error;
};

/// One steady-state result: mean, block-averaged standard error, unit.
struct SteadyValue {
  std::string name;
  double mean = 0.0;
  double error = 0.0;
  std::string unit;
};

/// One contact of a snapshot (force on grain i from grain j).
struct ContactRow {
  std::uint32_t i = 0, j = 0;          ///< persistent grain ids
  double normal_force = 0.0;           ///< [N] Fn, total (elastic + damping)
  double tangential_force = 0.0;       ///< [N] |Ft|
  std::uint8_t sliding = 0;            ///< 1 if |Ft| is at the Coulomb limit
  double friction_coefficient = 0.0;   ///< [-] mu_p(Fn) of the law at this contact
  std::array<double, 3> branch{};      ///< [m] x_i - x_j (minimum image)
  std::array<double, 3> force{};       ///< [N] total force on i
};

struct Snapshot {
  double time = 0.0;    ///< [s]
  double strain = 0.0;  ///< [-]
  std::vector<std::array<double, 3>> position;  ///< [m] wrapped into the box
  std::vector<std::array<double, 3>> velocity;  ///< [m/s]
  std::vector<std::array<double, 3>> angular_velocity;  ///< [rad/s]; stored in the final state only
  std::vector<double> radius;                   ///< [m]
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> body;               ///< 0 free, 1 bottom plate, 2 top plate
  bool has_contacts = false;
  std::vector<ContactRow> contacts;
};

/// Saves or loads a snapshot (Archive: rheometer/checkpoint_archive.hpp).
template <class Archive>
void serialize(Archive& ar, Snapshot& s) {
  ar("time", s.time), ar("strain", s.strain);
  ar("position", s.position), ar("velocity", s.velocity), ar("angular_velocity", s.angular_velocity);
  ar("radius", s.radius), ar("id", s.id), ar("body", s.body);
  ar("has_contacts", s.has_contacts), ar("contacts", s.contacts);
}

struct RunRecord {
  std::string scene_toml;          ///< the scene as understood (complete TOML)
  std::string code_version;        ///< git describe of the build
  std::uint64_t seed = 0;
  std::map<std::string, std::string> text_attributes;   ///< e.g. "friction_law", "drive_mode"
  std::map<std::string, double> numeric_attributes;     ///< e.g. "lx" [m], "time_step" [s]
  TimeSeries series;
  Profile profile;
  std::vector<SteadyValue> results;
  std::vector<Snapshot> snapshots;
  /// The state at the end of the run (angular velocities included), from which another run
  /// of the same cell may start (scene key run.start_from); absent in files of older versions.
  bool has_final_state = false;
  Snapshot final_state;
  double final_top_plane = 0.0;  ///< [m] inner plane of the top plate at the end
  std::array<double, 3> box_lo{}, box_hi{};  ///< [m] simulation box (for the XDMF geometry)
};

/// Writes `path` (HDF5) and the XDMF file beside it (same stem, .xdmf; only when there are
/// snapshots). Layout (see docs/output.md):
///   /scene (string), attributes code_version, seed, text and numeric attributes
///   /series/<name> (1-d, attribute unit)
///   /profile/{z, velocity_x, velocity_x_error, volume_fraction, volume_fraction_error}
///   /results/<name> (attributes mean, error, unit; dataset [mean, error])
///   /snapshots/<k>/{position (N x 3), velocity, radius, id, body}, attributes time, strain;
///      with contacts: /snapshots/<k>/contacts/{i, j, normal_force, tangential_force, sliding,
///      friction_coefficient, branch (M x 3), force (M x 3)}
///   /final_state/{position, velocity, angular_velocity, radius, id, body}, attributes time,
///      strain, top_plane
/// Throws InputError when the file cannot be written (naming the path).
void write_run_file(const std::string& path, const RunRecord& record);

/// Reads a file written by write_run_file back (for tests and the analysis tools); without
/// `with_snapshots` the snapshots are left out (read them one at a time below).
/// Throws InputError naming the path when it is missing or not a run file.
RunRecord read_run_file(const std::string& path, bool with_snapshots = true);
/// The number of snapshots in a run file.
std::size_t run_file_snapshot_count(const std::string& path);
/// Snapshot k (0-based, in the order of the file's numbering) of a run file; InputError
/// naming the path beyond the last.
Snapshot read_run_file_snapshot(const std::string& path, std::size_t k);

}  // namespace granrheo::rheometer
