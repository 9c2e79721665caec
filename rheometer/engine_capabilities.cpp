#include "rheometer/engine_capabilities.hpp"

#include <algorithm>
#include <array>

#include "contact/friction_registry.hpp"
#include "core/toml_reader.hpp"

namespace granrheo::rheometer {

namespace {

const std::array<EngineCapabilities, 3>& rows() {
  static const std::array<EngineCapabilities, 3> table = {{
    {.kind = EngineKind::soft,
     .name = "soft",
     .drives = {DriveKind::pressure_plates, DriveKind::volume_plates, DriveKind::stress_plates,
                DriveKind::pressure_lees_edwards, DriveKind::volume_lees_edwards},
     .force_laws = contact::friction_laws_for(&contact::FrictionEngines::soft),
     .speed_laws = true,
     .contact_snapshots = true,
     .restart_from_run = true,
     .overlapping_packing = true,
     .plate_grain_mass = true},
    // Collisions are instantaneous (no lasting contacts, no plate of finite mass between
    // events) and take mu_p of the normal impulse's force alone (SPEC §7).
    {.kind = EngineKind::rigid,
     .name = "rigid",
     .drives = {DriveKind::volume_plates, DriveKind::volume_lees_edwards},
     .force_laws = contact::friction_laws_for(&contact::FrictionEngines::rigid),
     .speed_laws = false,
     .contact_snapshots = false,
     .restart_from_run = false,
     .overlapping_packing = false,
     .drive_note = "its pressure-imposed laws follow from a volume sweep by I = f1(phi)^(-1/2), mu = f2/f1 "
                   "(granrheo meanfield, docs/rigid.md)"},
    // Rigid grains with enduring contacts (SPEC §7b): the plates are bodies of the contact
    // problem, so pressure and shear stress on the top plate are its free axes; a Lees-Edwards
    // box's height is not a rigid body (every grain's position scales with it).
    {.kind = EngineKind::contact_dynamics,
     .name = "contact_dynamics",
     .drives = {DriveKind::pressure_plates, DriveKind::volume_plates, DriveKind::stress_plates,
                DriveKind::volume_lees_edwards},
     .force_laws = contact::friction_laws_for(&contact::FrictionEngines::contact_dynamics),
     .speed_laws = false,
     .contact_snapshots = true,
     .restart_from_run = true,     // from a run of any engine on the same cell
     .overlapping_packing = true,  // overlaps are held as they are, never pushed apart
     .drive_note = "a Lees-Edwards box under imposed pressure needs the soft engine"},
  }};
  return table;
}

template <class T>
std::string listed(const std::vector<T>& items, auto&& word) {
  std::string s;
  for (std::size_t k = 0; k < items.size(); ++k) s += (k ? ", " : "") + std::string(word(items[k]));
  return s;
}

}  // namespace

DriveKind drive_kind(const Scene& s) {
  if (s.drive.stress_imposed()) return DriveKind::stress_plates;
  const bool pressure = s.drive.mode == DriveMode::pressure;
  if (s.cell.lees_edwards) return pressure ? DriveKind::pressure_lees_edwards : DriveKind::volume_lees_edwards;
  return pressure ? DriveKind::pressure_plates : DriveKind::volume_plates;
}

const char* drive_description(DriveKind kind) {
  switch (kind) {
    case DriveKind::pressure_plates: return "imposed pressure on plates (drive.mode = \"pressure\")";
    case DriveKind::volume_plates: return "imposed volume between plates (drive.mode = \"volume\")";
    case DriveKind::stress_plates: return "imposed shear stress on the top plate (drive.shear_stress)";
    case DriveKind::pressure_lees_edwards:
      return "imposed pressure on a Lees-Edwards box (drive.mode = \"pressure\", cell.boundary = \"lees_edwards\")";
    case DriveKind::volume_lees_edwards:
      return "imposed volume of a Lees-Edwards box (drive.mode = \"volume\", cell.boundary = \"lees_edwards\")";
  }
  return "";
}

bool EngineCapabilities::supports(DriveKind d) const { return std::find(drives.begin(), drives.end(), d) != drives.end(); }

bool EngineCapabilities::supports_force_law(const std::string& law) const {
  return std::find(force_laws.begin(), force_laws.end(), law) != force_laws.end();
}

std::span<const EngineCapabilities> engine_rows() { return rows(); }

const EngineCapabilities& capabilities(EngineKind kind) {
  for (const auto& r : rows())
    if (r.kind == kind) return r;
  return rows().front();
}

std::optional<Refusal> engine_refusal(const Scene& s, EngineKind kind) {
  if (kind == EngineKind::automatic) return std::nullopt;
  const EngineCapabilities& row = capabilities(kind);
  const std::string engine = std::string("engine.kind = \"") + row.name + "\"";
  const auto others = [&](auto&& can) {
    std::string names;
    for (const auto& r : rows())
      if (r.kind != kind && can(r)) names += std::string(names.empty() ? "" : " or ") + "\"" + r.name + "\"";
    return names.empty() ? std::string() : "; engine.kind = " + names + " or \"auto\" does";
  };
  const DriveKind drive = drive_kind(s);
  if (!row.supports(drive)) {
    std::vector<std::string> keys = {"engine.kind", "drive.mode"};
    if (drive == DriveKind::stress_plates) keys[1] = "drive.shear_stress";
    if (s.cell.lees_edwards) keys.push_back("cell.boundary");
    return Refusal{keys, engine + " does not offer " + drive_description(drive) + ": it supports " +
                             listed(row.drives, drive_description) + others([&](const auto& r) { return r.supports(drive); }) +
                             (*row.drive_note ? std::string("; ") + row.drive_note : std::string())};
  }
  if (!row.supports_force_law(s.friction.law))
    return Refusal{{"engine.kind", "friction.law"},
                   engine + " does not offer friction.law = \"" + s.friction.law + "\": it supports " +
                       listed(row.force_laws, [](const std::string& l) { return "\"" + l + "\""; }) +
                       others([&](const auto& r) { return r.supports_force_law(s.friction.law); })};
  if (s.friction.speed.active() && !row.speed_laws)
    return Refusal{{"engine.kind", "friction.speed_law"},
                   engine + " takes mu_p of the normal force alone: friction.speed_law = \"" + s.friction.speed.law +
                       "\" is not offered (allowed \"none\")" + others([](const auto& r) { return r.speed_laws; })};
  if (s.output.snapshot_contacts && !row.contact_snapshots)
    return Refusal{{"engine.kind", "output.snapshot_contacts"},
                   engine + " has no lasting contacts: output.snapshot_contacts = true is not offered (allowed false)" +
                       others([](const auto& r) { return r.contact_snapshots; })};
  if (!s.run.start_from.empty() && !row.restart_from_run)
    return Refusal{{"engine.kind", "run.start_from"},
                   engine + " does not offer run.start_from = \"" + s.run.start_from + "\" (allowed \"\")" +
                       others([](const auto& r) { return r.restart_from_run; })};
  if (s.cell.plate_grain_own_mass && !row.plate_grain_mass)
    return Refusal{{"engine.kind", "cell.plate_contact_mass"},
                   engine + " takes the plates as bodies of their whole mass: cell.plate_contact_mass = \"both_grains\" is "
                            "not offered (allowed \"free_grain\")" + others([](const auto& r) { return r.plate_grain_mass; })};
  if (s.cell.packing_overlap_d > 1e-8 && !row.overlapping_packing)
    return Refusal{{"engine.kind", "cell.packing_overlap_d"},
                   "cell.packing_overlap_d = " + core::format_double(s.cell.packing_overlap_d) + " is out of range with " +
                       engine + ": allowed <= 1e-8 (hard spheres must start apart)"};
  return std::nullopt;
}

}  // namespace granrheo::rheometer
