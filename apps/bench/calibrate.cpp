#include "apps/bench/calibrate.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/common/output_file.hpp"
#include "rheometer/engine_choice.hpp"
#include "rheometer/run_cost.hpp"
#include "contact/friction_registry.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {

namespace {

/// The shear cells the throughput is measured on: the quick and paper cells of Coulomb grains
/// at the presets' P and I, short runs written nowhere.
rheometer::Scene calibration_scene(const std::string& preset, double strain, int threads,
                                   const std::vector<std::string>& extra = {}) {
  std::vector<std::string> o = {"run.strain=" + std::to_string(strain), "run.sample_strain=" + std::to_string(strain / 40.0),
                                "run.progress_seconds=0", "threads=" + std::to_string(threads)};
  o.insert(o.end(), extra.begin(), extra.end());
  const std::string text = "preset = \"" + preset + "\"\n[friction]\nlaw = \"coulomb\"\nmu = 0.5\n";
  return rheometer::parse_scene(text, "calibration (" + preset + " cell)", o);
}

struct ShearTiming {
  double ns_per_particle_step = 0.0;  ///< [ns] wall, shear stage
  double grains = 0.0;
  double cpu_per_wall = 1.0;
  double setup_ns_per_grain = 0.0;
  std::string code_version;
};

ShearTiming time_soft_once(const rheometer::Scene& s) {
  const rheometer::RunOutcome out = rheometer::run_shear_cell(s);
  const auto& c = out.cost;
  ShearTiming t;
  t.grains = static_cast<double>(c.grains);
  t.code_version = out.record.code_version;
  t.ns_per_particle_step = 1e9 * c.shear_wall_seconds / (static_cast<double>(c.shear_steps) * t.grains);
  t.cpu_per_wall = c.cpu_seconds / c.wall_seconds;
  const double compression = 1e-9 * t.ns_per_particle_step * t.grains * static_cast<double>(c.steps - c.shear_steps);
  t.setup_ns_per_grain = std::max(0.0, 1e9 * (c.wall_seconds - c.shear_wall_seconds - compression) / t.grains);
  return t;
}

/// The median of three runs: this machine may be shared, and other loads come in bursts.
ShearTiming time_soft(const rheometer::Scene& s) {
  std::vector<ShearTiming> t = {time_soft_once(s), time_soft_once(s), time_soft_once(s)};
  std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.ns_per_particle_step < b.ns_per_particle_step; });
  return t[1];
}

std::string machine_name() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return std::string(host) + ": " + model + ", " + std::to_string(omp_get_num_procs()) + " cores";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

}  // namespace

int calibrate(const std::vector<int>& thread_counts, const std::string& path) {
  rheometer::ThroughputCalibration c;
  c.measured = true;
  c.machine = machine_name();
  c.date = utc_now();
  const int most = *std::max_element(thread_counts.begin(), thread_counts.end());
  std::cout << "calibrating the throughput model on " << c.machine << " (about a minute)\n" << std::setprecision(4);
  double setup = 0.0;
  for (int n : thread_counts) {
    const ShearTiming small = time_soft(calibration_scene("quick", 2.0, n));
    const ShearTiming large = time_soft(calibration_scene("paper", 0.4, n));
    c.soft.push_back({.threads = n, .grains_small = small.grains, .ns_small = small.ns_per_particle_step,
                      .grains_large = large.grains, .ns_large = large.ns_per_particle_step,
                      .cpu_per_wall = 0.5 * (small.cpu_per_wall + large.cpu_per_wall)});
    setup = std::max(setup, large.setup_ns_per_grain);
    c.code_version = small.code_version;
    std::cout << "soft engine, " << n << " thread(s): " << small.ns_per_particle_step << " ns per particle-step at "
              << small.grains << " grains, " << large.ns_per_particle_step << " ns at " << large.grains
              << " (CPU/wall " << c.soft.back().cpu_per_wall << ")\n";
  }
  std::sort(c.soft.begin(), c.soft.end(), [](const auto& a, const auto& b) { return a.threads < b.threads; });
  c.setup_ns_per_grain = std::max(setup, 1.0);
  // Friction laws other than Coulomb, on the quick cell at the most threads.
  // The reference: the quick cell of Coulomb grains at the most threads, measured above.
  const double coulomb = c.soft.back().ns_small;
  c.law_factor["coulomb"] = 1.0;
  // Every other law of the friction registry, with its row's example keys.
  for (const contact::FrictionLawRow& row : contact::friction_laws()) {
    if (row.name == "coulomb") continue;
    std::vector<std::string> law = {"friction={law=\"" + std::string(row.name) + "\"}"};
    std::string example(row.example);
    for (std::size_t start = 0; start < example.size();) {
      const std::size_t end = std::min(example.find('\n', start), example.size());
      law.push_back("friction." + example.substr(start, end - start));
      start = end + 1;
    }
    const std::string name(row.name);
    c.law_factor[name] = time_soft(calibration_scene("quick", 2.0, most, law)).ns_per_particle_step / coulomb;
    std::cout << "friction law " << name << ": " << c.law_factor[name] << " x the cost of coulomb\n";
  }
  // Imposed volume at the calibration's rate, then at a sixth of it: the servo's share and
  // the list rebuilds' sensitivity to gamma_dot h dt / skin.
  {
    const std::string fast = "drive={mode=\"volume\", volume_fraction=0.57, shear_rate=63.2}";
    const std::string slow = "drive={mode=\"volume\", volume_fraction=0.57, shear_rate=10.5}";
    const rheometer::Scene sf = calibration_scene("quick", 2.0, most, {fast});
    const rheometer::Scene ss = calibration_scene("quick", 0.4, most, {slow});
    const double ns_fast = time_soft(sf).ns_per_particle_step, ns_slow = time_soft(ss).ns_per_particle_step;
    c.volume_factor = ns_fast / coulomb;
    const double xf = rheometer::affine_displacement_number(rheometer::run_work(sf), sf);
    const double xs = rheometer::affine_displacement_number(rheometer::run_work(ss), ss);
    c.rebuild_sensitivity = (ns_fast - ns_slow) / ns_fast / (xf - xs);
    std::cout << "imposed volume: " << c.volume_factor << " x the cost of imposed pressure; "
              << c.rebuild_sensitivity << " relative change per unit of gamma_dot h dt / skin\n";
  }
  // The rigid engine against the development machine's model, on the volume-imposed quick cell.
  {
    rheometer::Scene s = calibration_scene("quick", 3.0, 1, {"engine.kind=\"rigid\"",
                                                             "drive={mode=\"volume\", volume_fraction=0.55, shear_rate=10.0}"});
    const rheometer::RunOutcome out = rheometer::run_shear_cell(s);
    const double model = rheometer::rigid_cost_model(s).rigid_per_grain_strain *
                         out.record.numeric_attributes.at("grains_free") * s.run.strain;
    c.rigid_factor = out.cost.cpu_seconds / model;
    std::cout << "rigid engine: CPU " << out.cost.cpu_seconds << " s for strain " << s.run.strain << ", "
              << c.rigid_factor << " x the development machine's model\n";
  }
  // Contact dynamics against the development machine's model on the same cell: CPU on one
  // thread, and the wall-time speedup on all of them.
  {
    const std::vector<std::string> cd = {"engine.kind=\"contact_dynamics\"",
                                         "drive={mode=\"volume\", volume_fraction=0.55, shear_rate=10.0}"};
    rheometer::Scene one = calibration_scene("quick", 0.5, 1, cd), all = calibration_scene("quick", 0.5, most, cd);
    const rheometer::RunOutcome a = rheometer::run_shear_cell(one), b = rheometer::run_shear_cell(all);
    const double model = rheometer::contact_dynamics_per_grain_strain(one) *
                         a.record.numeric_attributes.at("grains_free") * one.run.strain;
    c.cd_factor = a.cost.cpu_seconds / model;
    c.cd_speedup = a.cost.wall_seconds / b.cost.wall_seconds;
    std::cout << "contact dynamics: CPU " << a.cost.cpu_seconds << " s for strain " << one.run.strain << ", "
              << c.cd_factor << " x the development machine's model; " << c.cd_speedup << " x faster on " << most
              << " threads\n";
  }
  std::filesystem::create_directories(std::filesystem::absolute(path).parent_path());
  write_atomically(path, [&](std::ostream& out) { out << rheometer::calibration_to_toml(c); });
  std::cout << "wrote " << path << "\n";
  return 0;
}

}  // namespace granrheo::apps
