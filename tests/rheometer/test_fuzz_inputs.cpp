// Fuzzed inputs: the scene parser with --set overrides, and the result-file reader, fed
// mutated versions of valid inputs. Every input must be accepted or refused with an
// InputError whose message is one non-empty line; anything else (another exception, a crash
// under the sanitizer build, a hang) fails. The default run tries a few thousand inputs; the
// [slow] run 1e5 scenes and 1e4 files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"

using namespace granrheo;
using namespace granrheo::rheometer;
namespace fs = std::filesystem;

namespace {

fs::path source_dir() { return fs::path(__FILE__).parent_path().parent_path().parent_path(); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Tokens a mutation may insert: the scene's keys and tables, TOML syntax, awkward numbers.
const std::vector<std::string> kTokens = {
    "preset", "seed", "threads", "[grains]", "diameter", "density", "polydispersity", "[material]",
    "youngs_modulus", "poisson_ratio", "restitution", "[friction]", "law", "mu", "mu1", "mu2",
    "critical_force_pd2", "\"tanh\"", "\"step\"", "\"coulomb\"", "[cell]", "lx_d", "height_d",
    "boundary", "[drive]", "mode", "\"volume\"", "\"pressure\"", "pressure", "inertial_number",
    "shear_rate", "volume_fraction", "[servo]", "mass_ratio", "[time]", "dt_fraction", "skin_d",
    "[engine]", "kind", "\"rigid\"", "[run]", "strain", "sample_strain", "start_from",
    "[output]", "file", "checkpoint_minutes", "=", "\"", "'", "[", "]", "{", "}", ",", ".", "\n",
    "#", "0", "-1", "1e308", "1e400", "-0.0", "nan", "inf", "-inf", "0x10", "1_000", "true",
    "\"\"", "[[a]]", "\\u0000", "\xff", "=1\n", "=[1,2]\n", "={}\n"};

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  std::string mutate(std::string s) {
    const int edits = 1 + static_cast<int>(below(4));
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = below(s.size() + 1);
      switch (below(6)) {
        case 0:  // flip a bit
          if (!s.empty()) s[std::min(at, s.size() - 1)] ^= static_cast<char>(1u << below(8));
          break;
        case 1:  // insert a token
          s.insert(at, kTokens[below(kTokens.size())]);
          break;
        case 2:  // delete a range
          s.erase(at, below(16));
          break;
        case 3:  // replace a byte
          if (!s.empty()) s[std::min(at, s.size() - 1)] = static_cast<char>(below(256));
          break;
        case 4:  // duplicate a range elsewhere
          if (!s.empty()) s.insert(below(s.size()), s.substr(at, below(40)));
          break;
        default:  // cut
          s.resize(at);
      }
    }
    return s;
  }

  std::vector<std::string> overrides() {
    std::vector<std::string> out;
    const int n = static_cast<int>(below(3));
    for (int k = 0; k < n; ++k)
      out.push_back(mutate(below(2) ? "friction.mu=0.3" : kTokens[below(kTokens.size())] + "=" +
                                                            kTokens[below(kTokens.size())]));
    return out;
  }

 private:
  std::mt19937_64 rng_;
};

std::string printable(const std::string& s) {
  std::string out;
  for (const unsigned char c : s) {
    if (c == '\n') out += "\\n";
    else if (c < 32 || c > 126) {
      char b[5];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    } else out += static_cast<char>(c);
  }
  return out;
}

// One input: parse it; true if accepted, false if refused with a one-line message.
bool accepted(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    parse_scene(text, "fuzz.toml", overrides);
    return true;
  } catch (const InputError& e) {
    const std::string m = e.what();
    INFO("input: " << printable(text) << "\nmessage: " << printable(m));
    REQUIRE(!m.empty());
    REQUIRE(m.find('\n') == std::string::npos);
    return false;
  } catch (const std::exception& e) {
    FAIL("not an InputError: " << e.what() << "\ninput: " << printable(text));
  }
  return false;
}

void fuzz_scenes(std::size_t count) {
  std::vector<std::string> seeds;
  for (const auto& entry : fs::directory_iterator(source_dir() / "apps" / "scenes"))
    if (entry.path().extension() == ".toml") seeds.push_back(slurp(entry.path()));
  seeds.push_back(scene_to_toml(parse_scene("preset = \"quick\"\n", "seed")));
  REQUIRE(seeds.size() > 3);
  Mutator m(12345);
  std::size_t ok = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const std::string text = m.mutate(seeds[m.below(seeds.size())]);
    ok += accepted(text, m.overrides());
  }
  WARN(count << " fuzzed scenes: " << ok << " accepted, " << count - ok << " refused with a message");
}

RunRecord small_record() {
  RunRecord r;
  r.scene_toml = "preset = \"quick\"\n";
  r.code_version = "fuzz";
  r.text_attributes["friction_law"] = "coulomb";
  r.numeric_attributes["lx"] = 0.01;
  r.series = {{"strain", "mu"}, {"-", "-"}, {{0.1, 0.2, 0.3}, {0.4, 0.41, 0.42}}};
  r.results = {{"mu", 0.41, 0.01, "-"}};
  Snapshot s;
  s.strain = 0.2;
  s.position = {{0, 0, 0}, {1e-3, 0, 0}};
  s.velocity = {{0, 0, 0}, {0, 0, 0}};
  s.radius = {5e-4, 5e-4};
  s.id = {0, 1};
  s.body = {0, 0};
  s.has_contacts = true;
  s.contacts = {ContactRow{0, 1, 1e-3, 1e-4, 0, 0.5, {1e-3, 0, 0}, {1e-3, 0, 0}}};
  r.snapshots = {s};
  r.has_final_state = true;
  r.final_state = s;
  return r;
}

void fuzz_run_files(std::size_t count) {
  const fs::path dir = fs::temp_directory_path() / ("granrheo_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string good = (dir / "good.h5").string(), bad = (dir / "bad.h5").string();
  write_run_file(good, small_record());
  const std::string bytes = slurp(good);
  Mutator m(777);
  std::size_t read = 0;
  for (std::size_t k = 0; k < count; ++k) {
    std::string damaged = bytes;
    const int hits = 1 + static_cast<int>(m.below(20));
    for (int h = 0; h < hits; ++h) damaged[m.below(damaged.size())] = static_cast<char>(m.below(256));
    if (m.below(8) == 0) damaged.resize(m.below(damaged.size()));
    { std::ofstream(bad, std::ios::binary | std::ios::trunc) << damaged; }
    try {
      read_run_file(bad);
      ++read;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      INFO("copy " << k << ": " << msg);
      REQUIRE(msg.find(bad) != std::string::npos);
      REQUIRE(msg.find('\n') == std::string::npos);
    } catch (const std::exception& e) {
      FAIL("copy " << k << ": not an InputError: " << e.what());
    }
  }
  fs::remove_all(dir);
  WARN(count << " damaged run files: " << read << " read (damage in unread bytes), " << count - read
             << " refused with a message");
}

}  // namespace

TEST_CASE("Fuzzed scenes and overrides are accepted or refused with a one-line message", "[fuzz]") {
  fuzz_scenes(3000);
}

TEST_CASE("Damaged result files are read or refused with a one-line message", "[fuzz]") {
  fuzz_run_files(300);
}

TEST_CASE("Fuzz, long: 1e5 scenes and 1e4 damaged result files", "[fuzz][slow]") {
  fuzz_scenes(100000);
  fuzz_run_files(10000);
}
