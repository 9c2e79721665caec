#pragma once
// One capability row per engine (docs/architecture.md): the drives, boundaries, friction laws
// and observables it supports. The scene check, engine.kind = "auto" (rheometer/engine_choice.cpp),
// the sweep's check before any point runs and the run itself all read these rows, so a
// combination an engine cannot run is refused once, when the scene is read.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

/// What holds the layer: the drive of the scene, boundary included.
enum class DriveKind {
  pressure_plates,        ///< imposed pressure on the top plate (drive.mode = "pressure")
  volume_plates,          ///< imposed gap between plates (drive.mode = "volume")
  stress_plates,          ///< imposed shear stress on the top plate (drive.shear_stress)
  pressure_lees_edwards,  ///< imposed pressure on a Lees-Edwards box's height
  volume_lees_edwards,    ///< a Lees-Edwards box of fixed height
};

/// The drive a scene asks for, and its words in messages.
DriveKind drive_kind(const Scene& scene);
const char* drive_description(DriveKind kind);

struct EngineCapabilities {
  EngineKind kind;
  const char* name;                        ///< engine.kind's value
  std::vector<DriveKind> drives;
  std::vector<std::string> force_laws;     ///< friction.law values (the registry's rows it can use)
  bool speed_laws = false;                 ///< friction.speed_law other than "none"
  bool contact_snapshots = false;          ///< output.snapshot_contacts (lasting contacts)
  bool restart_from_run = false;           ///< run.start_from
  bool overlapping_packing = false;        ///< cell.packing_overlap_d > 1e-8 (soft grains may overlap)
  bool plate_grain_mass = false;           ///< cell.plate_contact_mass = "both_grains" (m* with the plate grain's mass)
  const char* drive_note = "";             ///< what to do instead of a drive it lacks
  bool supports(DriveKind d) const;
  bool supports_force_law(const std::string& law) const;
};

/// The rows of every engine but auto.
std::span<const EngineCapabilities> engine_rows();
const EngineCapabilities& capabilities(EngineKind kind);

/// Why `kind` cannot run `scene`: the scene keys involved (for the message's override note)
/// and a sentence naming the key, the engine and what it supports; nothing if it can.
struct Refusal {
  std::vector<std::string> keys;
  std::string message;
};
std::optional<Refusal> engine_refusal(const Scene& scene, EngineKind kind);

}  // namespace granrheo::rheometer
