// The capability rows (rheometer/engine_capabilities.hpp): every combination a row excludes is
// refused when the scene is read, naming the key, the engine and what it supports; every
// combination it includes is read. The test walks the whole table, so a new row, drive or
// law is covered by adding it to the lists below.
#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <vector>

#include "contact/friction_registry.hpp"
#include "rheometer/engine_capabilities.hpp"
#include "rheometer/scene.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;

namespace {

// A scene of each drive, each as a TOML fragment with its [drive] and [cell] tables.
const std::vector<std::pair<DriveKind, std::string>> drive_scenes = {
    {DriveKind::pressure_plates, "[drive]\nmode = \"pressure\"\ninertial_number = 0.1\n[cell]\n"},
    {DriveKind::volume_plates, "[drive]\nmode = \"volume\"\nshear_rate = 10.0\n[cell]\n"},
    {DriveKind::stress_plates, "[drive]\nmode = \"volume\"\nshear_stress = 3.0\ninitial_shear_rate = 5.0\n[cell]\n"},
    {DriveKind::pressure_lees_edwards,
     "[drive]\nmode = \"pressure\"\ninertial_number = 0.1\n[cell]\nboundary = \"lees_edwards\"\n"},
    {DriveKind::volume_lees_edwards, "[drive]\nmode = \"volume\"\nshear_rate = 10.0\n[cell]\nboundary = \"lees_edwards\"\n"},
};

// A [friction] table of each force law of the registry, from its row's example.
std::vector<std::pair<std::string, std::string>> law_tables() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& row : contact::friction_laws())
    out.emplace_back(std::string(row.name), "law = \"" + std::string(row.name) + "\"\n" + std::string(row.example) + "\n");
  return out;
}
const std::vector<std::pair<std::string, std::string>> law_scenes = law_tables();

std::string with_engine(const EngineCapabilities& row, const std::string& rest) {
  return "preset = \"quick\"\n" + rest + "\n[engine]\nkind = \"" + row.name + "\"\n";
}

const std::string volume = drive_scenes[1].second;

void expect_refused(const std::string& text, const EngineCapabilities& row, const std::string& key) {
  const std::string what = testing::message_of([&] { parse_scene(text, "capabilities.toml"); });
  INFO(text << "\n-> " << what);
  CHECK(what.find("capabilities.toml") != std::string::npos);
  CHECK(what.find(std::string("engine.kind = \"") + row.name + "\"") != std::string::npos);
  CHECK(what.find(key) != std::string::npos);
  CHECK((what.find("it supports") != std::string::npos || what.find("allowed") != std::string::npos));
}

}  // namespace

TEST_CASE("Capability rows: every excluded drive, law and observable is refused when the scene is read",
          "[rheometer][capabilities]") {
  for (const EngineCapabilities& row : engine_rows()) {
    for (const auto& [drive, text] : drive_scenes) {
      const std::string scene = with_engine(row, text);
      if (row.supports(drive)) CHECK_NOTHROW(parse_scene(scene, "capabilities.toml"));
      else expect_refused(scene, row, drive == DriveKind::stress_plates ? "drive.shear_stress" : "drive.mode");
    }
    for (const auto& [law, text] : law_scenes) {
      const std::string scene = with_engine(row, volume + "[friction]\n" + text);
      if (row.supports_force_law(law)) CHECK_NOTHROW(parse_scene(scene, "capabilities.toml"));
      else expect_refused(scene, row, "friction.law = \"" + law + "\"");
    }
    const std::string speed = with_engine(row, volume + "[friction]\nlaw = \"coulomb\"\nspeed_law = \"log\"\nspeed_a = 0.1\nspeed_v0 = 0.01\n");
    if (row.speed_laws) CHECK_NOTHROW(parse_scene(speed, "capabilities.toml"));
    else expect_refused(speed, row, "friction.speed_law");
    const std::string contacts = with_engine(row, volume + "[output]\nsnapshot_strain = 1.0\nsnapshot_contacts = true\n");
    if (row.contact_snapshots) CHECK_NOTHROW(parse_scene(contacts, "capabilities.toml"));
    else expect_refused(contacts, row, "output.snapshot_contacts");
    const std::string overlap = with_engine(row, volume + "packing_overlap_d = 1e-3\n");
    if (row.overlapping_packing) CHECK_NOTHROW(parse_scene(overlap, "capabilities.toml"));
    else expect_refused(overlap, row, "cell.packing_overlap_d");
  }
}

TEST_CASE("Capability rows: every drive and law is run by some engine, so auto always has a choice",
          "[rheometer][capabilities]") {
  for (const auto& [drive, text] : drive_scenes) {
    bool someone = false;
    for (const EngineCapabilities& row : engine_rows()) someone = someone || row.supports(drive);
    CHECK(someone);
    CHECK_NOTHROW(parse_scene("preset = \"quick\"\n" + text + "\n[engine]\nkind = \"auto\"\n", "auto.toml"));
  }
  for (const auto& [law, text] : law_scenes) {
    bool someone = false;
    for (const EngineCapabilities& row : engine_rows()) someone = someone || row.supports_force_law(law);
    CHECK(someone);
  }
  // The rigid row's refusal of imposed pressure says what to do instead.
  const std::string what = testing::message_of([] { parse_scene("[engine]\nkind = \"rigid\"\n", "p.toml"); });
  CHECK(what.find("f1(phi)^(-1/2)") != std::string::npos);
  CHECK(what.find("engine.kind = \"soft\" or \"contact_dynamics\" or \"auto\" does") != std::string::npos);
}
