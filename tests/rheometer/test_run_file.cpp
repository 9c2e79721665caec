// Result file (HDF5 + XDMF): round trip, atomic write, errors, the h5py checker script.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

#include "rheometer/checkpoint_archive.hpp"
#include "core/atomic_file.hpp"
#include "rheometer/run_file.hpp"
#include "support/error_message.hpp"

using namespace granrheo::rheometer;
using granrheo::testing::message_of;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

/// A fresh directory under the system temp dir, removed with its content at scope exit.
struct TempDir {
  fs::path dir;
  TempDir() {
    static std::atomic<int> counter{0};
    dir = fs::temp_directory_path() /
          ("granrheo_run_file_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

Snapshot make_snapshot(std::size_t n, double time, bool with_contacts) {
  Snapshot s;
  s.time = time;
  s.strain = 0.25 * time + 1.0 / 3.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k);
    s.position.push_back({1e-3 * x + 1.0 / 7.0, -2e-3 * x, 3e-3 * x + 1e-300});
    s.velocity.push_back({0.1 * x, -0.2 / (x + 1.0), 5e-9});
    s.radius.push_back(5e-4 * (1.0 + 0.01 * x));
    s.id.push_back(static_cast<std::uint32_t>(4'000'000'000u - k));
    s.body.push_back(static_cast<std::uint8_t>(k % 3));
  }
  s.has_contacts = with_contacts;
  if (with_contacts) {
    for (std::uint32_t k = 0; k + 1 < n; ++k) {
      const double x = static_cast<double>(k);
      s.contacts.push_back(ContactRow{.i = s.id[k],
                                      .j = s.id[k + 1],
                                      .normal_force = 1e-2 * (x + 1.0),
                                      .tangential_force = 3e-3 / (x + 1.0),
                                      .sliding = static_cast<std::uint8_t>(k % 2),
                                      .friction_coefficient = 0.2 + 0.01 * x,
                                      .branch = {1e-3, -x * 1e-4, 2e-5},
                                      .force = {0.5 * x, -1.0 / 3.0, 7.0}});
    }
  }
  return s;
}

RunRecord make_record() {
  RunRecord r;
  r.scene_toml =
      "# shear cell, µ_p = tanh law, φ ≈ 0.58\n[grains]\ndiameter = 1e-3\n\n[drive]\nmode = \"pressure\"\n";
  r.code_version = "v0.1.0-12-gabcdef0-dirty";
  r.seed = std::numeric_limits<std::uint64_t>::max() - 12345;
  r.text_attributes = {{"friction_law", "tanh"}, {"drive_mode", "pressure"},
                       {"rate_control", "inertial_number"}, {"note", "ünïcode ✓"},
                       {"empty", ""}};
  r.numeric_attributes = {{"lx", 0.01},           {"ly", 0.012},        {"time_step", 4.327e-6},
                          {"pressure", 1000.0},   {"tiny", 1e-310},     {"negative", -2.5},
                          {"inertial_number", 1e-3}};
  r.series.names = {"time", "strain", "mu_top", "gap"};
  r.series.units = {"s", "-", "-", "m"};
  r.series.columns = {{0.0, 0.1, 0.2}, {0.0, 1.0 / 3.0, 2.0 / 3.0}, {0.41, 0.42, 0.43},
                      {1e-2, 1.01e-2, 0.99e-2}};
  r.profile.z = {0.5e-3, 1.5e-3, 2.5e-3};
  r.profile.velocity_x = {0.0, 0.05, 0.1};
  r.profile.velocity_x_error = {1e-4, 2e-4, 3e-4};
  r.profile.volume_fraction = {0.57, 0.58, 0.56};
  r.profile.volume_fraction_error = {1e-3, 2e-3, 1.5e-3};
  r.results = {{"mu", 0.4123, 0.0031, "-"},
               {"inertial_number", 1.02e-3, 4e-5, "-"},
               {"pressure", 1000.5, 2.5, "Pa"},
               {"apparent_viscosity", 12.5, 0.25, "Pa s"}};
  r.snapshots = {make_snapshot(5, 0.0, false), make_snapshot(4, 0.125, true)};
  r.box_lo = {0.0, 0.0, -1.5e-3};
  r.box_hi = {1e-2, 1.2e-2, 1.15e-2};
  r.has_final_state = true;
  r.final_state = make_snapshot(3, 12.5, false);
  r.final_state.angular_velocity = {{1.0, -2.0, 3.0}, {0.0, 0.5, -0.25}, {1e3, 0.0, 0.0}};
  r.final_top_plane = 1.0123e-2;
  return r;
}

void check_same_snapshot(const Snapshot& a, const Snapshot& b) {
  CHECK(a.time == b.time);
  CHECK(a.strain == b.strain);
  CHECK(a.position == b.position);
  CHECK(a.velocity == b.velocity);
  CHECK(a.angular_velocity == b.angular_velocity);
  CHECK(a.radius == b.radius);
  CHECK(a.id == b.id);
  CHECK(a.body == b.body);
  CHECK(a.has_contacts == b.has_contacts);
  REQUIRE(a.contacts.size() == b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const ContactRow& x = a.contacts[k];
    const ContactRow& y = b.contacts[k];
    CHECK(x.i == y.i);
    CHECK(x.j == y.j);
    CHECK(x.normal_force == y.normal_force);
    CHECK(x.tangential_force == y.tangential_force);
    CHECK(x.sliding == y.sliding);
    CHECK(x.friction_coefficient == y.friction_coefficient);
    CHECK(x.branch == y.branch);
    CHECK(x.force == y.force);
  }
}

void check_same_record(const RunRecord& a, const RunRecord& b) {
  CHECK(a.scene_toml == b.scene_toml);
  CHECK(a.code_version == b.code_version);
  CHECK(a.seed == b.seed);
  CHECK(a.text_attributes == b.text_attributes);
  CHECK(a.numeric_attributes == b.numeric_attributes);
  CHECK(a.series.names == b.series.names);
  CHECK(a.series.units == b.series.units);
  CHECK(a.series.columns == b.series.columns);
  CHECK(a.profile.z == b.profile.z);
  CHECK(a.profile.velocity_x == b.profile.velocity_x);
  CHECK(a.profile.velocity_x_error == b.profile.velocity_x_error);
  CHECK(a.profile.volume_fraction == b.profile.volume_fraction);
  CHECK(a.profile.volume_fraction_error == b.profile.volume_fraction_error);
  REQUIRE(a.results.size() == b.results.size());
  for (std::size_t k = 0; k < a.results.size(); ++k) {
    CHECK(a.results[k].name == b.results[k].name);
    CHECK(a.results[k].mean == b.results[k].mean);
    CHECK(a.results[k].error == b.results[k].error);
    CHECK(a.results[k].unit == b.results[k].unit);
  }
  REQUIRE(a.snapshots.size() == b.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k) check_same_snapshot(a.snapshots[k], b.snapshots[k]);
  CHECK(a.box_lo == b.box_lo);
  CHECK(a.box_hi == b.box_hi);
  CHECK(a.has_final_state == b.has_final_state);
  if (a.has_final_state && b.has_final_state) check_same_snapshot(a.final_state, b.final_state);
  CHECK(a.final_top_plane == b.final_top_plane);
}

/// The first python3 that imports h5py ("" if none).
std::string python_with_h5py() {
  for (const std::string py : {"python3", "/usr/bin/python3"})
    if (std::system((py + " -c 'import h5py' >/dev/null 2>&1").c_str()) == 0) return py;
  return {};
}

fs::path checker_script() {
  // tests/rheometer/test_run_file.cpp -> <source dir>/apps/scripts/check_run_file.py
  return fs::path(__FILE__).parent_path().parent_path().parent_path() / "apps" / "scripts" /
         "check_run_file.py";
}

/// Exit status of a shell command, its stdout+stderr in `output`.
int run_command(const std::string& command, const fs::path& log, std::string& output) {
  const int status = std::system((command + " >'" + log.string() + "' 2>&1").c_str());
  output = slurp(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("run file round trip keeps every field", "[run_file]") {
  const TempDir tmp;
  const RunRecord record = make_record();
  const std::string path = tmp / "run.h5";
  write_run_file(path, record);
  CHECK(names_in(tmp.dir) == std::vector<std::string>{"run.h5", "run.xdmf"});
  const RunRecord back = read_run_file(path);
  check_same_record(record, back);

  SECTION("writing again replaces the files") {
    RunRecord other = record;
    other.seed = 1;
    other.snapshots.pop_back();
    write_run_file(path, other);
    CHECK(names_in(tmp.dir) == std::vector<std::string>{"run.h5", "run.xdmf"});
    check_same_record(other, read_run_file(path));
  }
}

TEST_CASE("run file with empty parts and a snapshot without contacts rows", "[run_file]") {
  const TempDir tmp;
  RunRecord record;  // everything empty
  Snapshot s = make_snapshot(0, 1.5, true);  // no grains, contact group present but empty
  record.snapshots = {s, make_snapshot(3, 2.0, true)};
  record.series.names = {"time"};
  record.series.units = {"s"};
  record.series.columns = {{}};
  const std::string path = tmp / "empty.h5";
  write_run_file(path, record);
  check_same_record(record, read_run_file(path));
}

TEST_CASE("run file XDMF references the final HDF5 name and each snapshot", "[run_file]") {
  const TempDir tmp;
  const std::string path = tmp / "shear_run.h5";
  write_run_file(path, make_record());
  const fs::path xdmf = tmp.dir / "shear_run.xdmf";
  REQUIRE(fs::exists(xdmf));
  const std::string text = slurp(xdmf);
  CHECK_THAT(text, Contains("<Xdmf Version=\"3.0\">"));
  CHECK_THAT(text, Contains("GridType=\"Collection\" CollectionType=\"Temporal\""));
  CHECK_THAT(text, Contains("TopologyType=\"Polyvertex\" NumberOfElements=\"5\""));
  CHECK_THAT(text, Contains("TopologyType=\"Polyvertex\" NumberOfElements=\"4\""));
  CHECK_THAT(text, Contains("<Time Value=\"0\"/>"));
  CHECK_THAT(text, Contains("<Time Value=\"0.125\"/>"));
  for (const std::string k : {"000000", "000001"}) {
    CHECK_THAT(text, Contains(">shear_run.h5:/snapshots/" + k + "/position</DataItem>"));
    CHECK_THAT(text, Contains(">shear_run.h5:/snapshots/" + k + "/velocity</DataItem>"));
    CHECK_THAT(text, Contains(">shear_run.h5:/snapshots/" + k + "/radius</DataItem>"));
    CHECK_THAT(text, Contains(">shear_run.h5:/snapshots/" + k + "/id</DataItem>"));
    CHECK_THAT(text, Contains(">shear_run.h5:/snapshots/" + k + "/body</DataItem>"));
  }
  CHECK_THAT(text, Contains("AttributeType=\"Vector\""));
  // The contact network beside the grains: line cells, forces as cell data.
  CHECK_THAT(text, Contains("<Grid Name=\"contacts\" GridType=\"Collection\" CollectionType=\"Temporal\">"));
  CHECK_THAT(text, Contains("TopologyType=\"Polyline\" NumberOfElements=\"3\" NodesPerElement=\"2\""));
  CHECK_THAT(text, Contains(">shear_run.h5:/snapshots/000001/contacts/segment_ends</DataItem>"));
  CHECK_THAT(text, Contains("<Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">"));
  CHECK_THAT(text, Contains("<Attribute Name=\"tangential_force\" AttributeType=\"Scalar\" Center=\"Cell\">"));
  CHECK(text.find(".tmp") == std::string::npos);
  CHECK(text.find(tmp.dir.string()) == std::string::npos);  // relative reference
  CHECK(text.find("000002") == std::string::npos);
}

TEST_CASE("run file without snapshots writes no XDMF and removes a stale one", "[run_file]") {
  const TempDir tmp;
  RunRecord record = make_record();
  record.snapshots.clear();
  const std::string path = tmp / "run.h5";
  { std::ofstream(tmp / "run.xdmf") << "stale"; }
  write_run_file(path, record);
  CHECK(names_in(tmp.dir) == std::vector<std::string>{"run.h5"});
  CHECK(read_run_file(path).snapshots.empty());
}

TEST_CASE("run file write errors name the path and leave nothing", "[run_file]") {
  const TempDir tmp;
  const std::string path = tmp / "missing_dir/run.h5";
  const std::string msg = message_of([&] { write_run_file(path, make_record()); });
  CHECK_THAT(msg, Contains(path));
  CHECK_THAT(msg, Contains("does not exist"));
  CHECK(names_in(tmp.dir).empty());

  SECTION("an unwritable target: HDF5 fails, the temporaries are removed") {
    // The temporary's name is a directory, so HDF5 cannot create the file.
    const std::string target = tmp / "run.h5";
    fs::create_directory(granrheo::core::temporary_path_for(target));
    fs::create_directory(fs::path(granrheo::core::temporary_path_for(target)) / "keep");
    const std::string m = message_of([&] { write_run_file(target, make_record()); });
    CHECK_THAT(m, Contains("run file " + target + " cannot be written"));
    CHECK(!fs::exists(target));
    CHECK(!fs::exists(tmp.dir / "run.xdmf"));
    CHECK(!fs::exists(tmp.dir / "run.xdmf.tmp"));
  }
  SECTION("a record the layout cannot hold") {
    RunRecord r = make_record();
    r.series.names[1] = "a/b";
    const std::string m = message_of([&] { write_run_file(tmp / "bad.h5", r); });
    CHECK_THAT(m, Contains(tmp / "bad.h5"));
    CHECK_THAT(m, Contains("'a/b'"));
    r = make_record();
    r.text_attributes["format"] = "mine";
    CHECK_THAT(message_of([&] { write_run_file(tmp / "bad.h5", r); }), Contains("reserved"));
    r = make_record();
    r.snapshots[0].radius.pop_back();
    CHECK_THAT(message_of([&] { write_run_file(tmp / "bad.h5", r); }),
               Contains("different lengths"));
    CHECK(!fs::exists(tmp.dir / "bad.h5"));
  }
  std::vector<std::string> leftovers;
  for (const auto& name : names_in(tmp.dir))
    if (name.find(".tmp") != std::string::npos && !fs::is_directory(tmp.dir / name)) leftovers.push_back(name);
  CHECK(leftovers.empty());
}

TEST_CASE("reading something that is not a run file names the path", "[run_file]") {
  const TempDir tmp;
  SECTION("missing file") {
    const std::string path = tmp / "nothing.h5";
    const std::string msg = message_of([&] { read_run_file(path); });
    CHECK_THAT(msg, Contains(path));
    CHECK_THAT(msg, Contains("no such file"));
  }
  SECTION("a text file") {
    const std::string path = tmp / "notes.h5";
    { std::ofstream(path) << "this is not HDF5\n"; }
    const std::string msg = message_of([&] { read_run_file(path); });
    CHECK_THAT(msg, Contains(path));
    CHECK_THAT(msg, Contains("not an HDF5 file"));
    CHECK_THAT(msg, Contains("not a granrheo run file"));
  }
  SECTION("an HDF5 file without the format attribute") {
    // A valid HDF5 file of another kind: a checkpoint archive (no root attributes).
    const std::string path = tmp / "plain.h5";
    {
      CheckpointWriter w(path);
      w("x", 1.0);
      w.close();
    }
    const std::string msg = message_of([&] { read_run_file(path); });
    CHECK_THAT(msg, Contains(path));
    CHECK_THAT(msg, Contains("not a granrheo run file"));
    CHECK_THAT(msg, Contains("format is missing"));
  }
}

TEST_CASE("check_run_file.py summarises a run file", "[run_file]") {
  const std::string python = python_with_h5py();
  const fs::path script = checker_script();
  if (python.empty() || !fs::exists(script)) {
    WARN("skipped: no python3 with h5py, or " << script << " not found");
    return;
  }
  const TempDir tmp;
  const std::string path = tmp / "run.h5";
  write_run_file(path, make_record());
  std::string out;
  const std::string command = python + " '" + script.string() + "' '" + path + "'";
  REQUIRE(run_command(command, tmp.dir / "log.txt", out) == 0);
  CHECK_THAT(out, Contains("# shear cell, µ_p = tanh law, φ ≈ 0.58"));
  CHECK_THAT(out, Contains("apparent_viscosity"));
  CHECK_THAT(out, Contains("Pa s"));
  CHECK_THAT(out, Contains("series rows: 3"));
  CHECK_THAT(out, Contains("snapshots: 2"));

  const std::string text = tmp / "notes.txt";
  { std::ofstream(text) << "not a run file\n"; }
  const std::string bad = python + " '" + script.string() + "' '" + text + "'";
  CHECK(run_command(bad, tmp.dir / "log.txt", out) != 0);
  CHECK_THAT(out, Contains("not a granrheo run file"));
}
