// Damaged checkpoints: copies of a real checkpoint of a small run, with random bytes
// overwritten (and some cut short), resumed in-process. Each must resume (the damage hit
// bytes nothing reads, and then it finishes the run) or be refused with an InputError whose
// message is one line naming the file; any other exception, a crash under the sanitizer
// build or a hang fails. The checkpoint is taken near the end (32 steps, or one sample of the
// rigid engine), so that a resume that succeeds costs little. The default run tries 100
// copies of each engine's checkpoint; [slow] 2000.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <unistd.h>

#include "core/errors.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;
namespace fs = std::filesystem;

namespace {

void fuzz_checkpoints(std::size_t copies, const std::string& engine) {
  const fs::path dir = fs::temp_directory_path() / ("granrheo_fuzz_ckpt_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Scene scene = parse_scene(
      "preset = \"quick\"\n[engine]\nkind = \"" + engine + "\"\n[cell]\nlx_d = 6\nly_d = 6\nheight_d = 7\n"
      "[drive]\nmode = \"volume\"\nvolume_fraction = 0.55\nshear_rate = 20.0\n[run]\nstrain = 0.3\n"
      "transient_strain = 0.1\ncentral_exclusion_d = 2\nsample_strain = 0.01\nprogress_seconds = 0\n",
      "checkpoint fuzz scene");
  const std::string good = (dir / "good.checkpoint.h5").string(), bad = (dir / "bad.checkpoint.h5").string();
  // A checkpoint every 32 steps or every sample (any positive interval is due at every clock
  // reading): the last one is close to the end.
  run_shear_cell(scene, {good, 1e-12}, false);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    bytes = s.str();
  }
  REQUIRE(bytes.size() > 10000);
  // The undamaged copy resumes (so that the refusals below are the damage's doing).
  { std::ofstream(bad, std::ios::binary | std::ios::trunc) << bytes; }
  REQUIRE(std::isfinite(run_shear_cell(scene, {bad, 0.0}, true).result("mu").mean));
  std::map<std::string, int> reasons;  // refusals by the start of their message after the path
  std::mt19937_64 rng(2024);
  auto below = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  std::size_t resumed = 0;
  for (std::size_t k = 0; k < copies; ++k) {
    std::string damaged = bytes;
    const std::size_t hits = 1 + below(20);
    for (std::size_t h = 0; h < hits; ++h) damaged[below(damaged.size())] = static_cast<char>(below(256));
    if (below(8) == 0) damaged.resize(below(damaged.size()));
    { std::ofstream(bad, std::ios::binary | std::ios::trunc) << damaged; }
    try {
      const RunOutcome r = run_shear_cell(scene, {bad, 0.0}, true);
      REQUIRE(std::isfinite(r.result("mu").mean));
      ++resumed;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      INFO("copy " << k << ": " << msg);
      REQUIRE(msg.find(bad) != std::string::npos);
      REQUIRE(msg.find('\n') == std::string::npos);
      const std::size_t after = msg.find(bad) + bad.size();
      ++reasons[msg.substr(after, 40)];
    } catch (const std::exception& e) {
      FAIL("copy " << k << ": not an InputError: " << e.what());
    }
  }
  for (const auto& [reason, count] : reasons) WARN(count << " x ..." << reason << "...");
  fs::remove_all(dir);
  WARN(copies << " damaged checkpoints of the " << engine << " engine: " << resumed << " resumed (damage in unread bytes), " << copies - resumed
              << " refused with a message");
}

}  // namespace

TEST_CASE("Damaged checkpoints resume or are refused with a one-line message", "[fuzz]") {
  fuzz_checkpoints(100, "soft");
  fuzz_checkpoints(100, "rigid");
}

TEST_CASE("Damaged checkpoints, long: 2000 copies of each engine's", "[fuzz][slow]") {
  fuzz_checkpoints(2000, "soft");
  fuzz_checkpoints(2000, "rigid");
}
