#include "apps/bench/bench_command.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "apps/bench/calibrate.hpp"
#include "apps/bench/prefetch_ab.hpp"
#include "apps/common/lammps_data.hpp"
#include "apps/common/memory.hpp"
#include "apps/common/output_file.hpp"
#include "contact/model_choice.hpp"
#include "core/packing.hpp"
#include "core/soft_sphere_engine.hpp"
#include "rheometer/run_cost.hpp"

namespace granrheo::apps {

namespace {

struct BenchOptions {
  std::size_t grains = 10000;
  double volume_fraction = 0.60;
  std::size_t steps = 2000;
  double speed = 0.5;               // [m/s] rms grain speed at start
  double diameter = 1e-3;           // [m]
  double skin_d = 0.1;              // [d]
  double dt_fraction = 0.1;         // dt = fraction * Rayleigh time
  contact::Material material{};
  contact::FrictionSpec friction{};
  std::vector<int> threads{1, 2};
  std::uint64_t seed = 1;
  std::string lammps_data;          // write the initial state as a LAMMPS data file
  bool calibrate = false;           // measure the cost model of this machine instead
  std::string calibration_file;     // where to write it ("" : rheometer::calibration_path())
  core::Prefetch prefetch = core::Prefetch::automatic;
  bool prefetch_ab = false;         // also: partner prefetches on against off, alternated in one process
};

double translational_energy(const core::Particles& p) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.mass[i] * norm2(p.velocity[i]);
  return e;
}

int run_bench(const BenchOptions& o) {
  if (o.calibrate) {
    std::vector<int> threads = o.threads;
    if (std::find(threads.begin(), threads.end(), omp_get_num_procs()) == threads.end())
      threads.push_back(omp_get_num_procs());
    return calibrate(threads, o.calibration_file.empty() ? rheometer::calibration_path() : o.calibration_file);
  }
  o.material.validate();
  const double d = o.diameter;
  const double grain_volume = M_PI / 6.0 * d * d * d;
  const double side = std::cbrt(o.grains * grain_volume / o.volume_fraction);
  const core::Box box({0, 0, 0}, {side, side, side}, {true, true, true});
  const double dt = o.material.time_step(0.5 * d, o.dt_fraction);
  const auto model = contact::make_contact_model(o.material, o.friction, dt);

  core::Particles initial;
  const auto t0 = std::chrono::steady_clock::now();
  core::add_random_packing(initial, box,
                           {.count = o.grains, .diameter = d, .polydispersity = 0.0,
                            .density = o.material.density, .overlap_tolerance = 1e-3,
                            .seed = o.seed});
  std::mt19937_64 rng(o.seed + 1);
  std::normal_distribution<double> gauss(0.0, o.speed / std::sqrt(3.0));
  core::Vec3 mean{};
  for (auto& v : initial.velocity) {
    v = {gauss(rng), gauss(rng), gauss(rng)};
    mean += v;
  }
  mean *= 1.0 / initial.size();
  for (auto& v : initial.velocity) v -= mean;
  const double t_pack =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.lammps_data.empty())
    write_lammps_data(o.lammps_data, "granrheo bench initial state", initial, box, o.material.density, 1,
                      [](std::size_t) { return 1; });

  std::cout << "granrheo bench: " << o.grains << " grains, phi = " << o.volume_fraction
            << ", box " << side / d << " d periodic, friction " << contact::friction_law_name(model)
            << ", E = " << o.material.youngs_modulus << " Pa, e = " << o.material.restitution
            << ", dt = " << dt << " s, skin = " << o.skin_d << " d, " << o.steps << " steps\n"
            << "packing built in " << std::fixed << std::setprecision(2) << t_pack << " s, peak_rss_bytes_per_grain="
            << std::setprecision(0) << static_cast<double>(peak_rss_bytes()) / o.grains << "\n";

  // Peak memory of the runs alone: what is resident before this point (the packing's freed
  // temporaries kept by the allocator, the saved initial state) is not counted. The last run
  // takes the initial state over, so with one thread count the process holds one state.
  const bool peak_reset = reset_peak_rss();
  const long rss_start = current_rss_bytes();
  for (std::size_t r = 0; r < o.threads.size(); ++r) {
    const int nt = o.threads[r];
    omp_set_num_threads(nt);
    core::Particles p;
    if (r + 1 < o.threads.size()) p = initial;
    else p = std::move(initial);
    std::visit(
        [&](const auto& m) {
          core::SoftSphereEngine engine(p, box, m,
                                        {.time_step = dt, .skin = o.skin_d * d, .prefetch = o.prefetch});
          if (o.prefetch_ab) {
            // Before the measured run: 20 pairs of 20 steps each way on the evolving state.
            const PrefetchComparison c = compare_prefetch([&](core::Prefetch f) { engine.set_prefetch(f); },
                                                          [&] { engine.run(20); });
            engine.set_prefetch(o.prefetch);
            std::cout << std::defaultfloat << std::setprecision(4) << "threads=" << nt << " prefetch"
                      << describe(c) << " (20 pairs of 20 steps each, alternated in one process)\n";
          }
          const std::size_t builds0 = engine.list_builds();
          const auto t1 = std::chrono::steady_clock::now();
          engine.run(o.steps);
          const double wall =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
          const double rate = static_cast<double>(o.grains) * o.steps / wall;
          const std::size_t held = p.bytes() + engine.bytes();
          std::cout << std::defaultfloat << std::setprecision(4) << "threads=" << nt
                    << " particle_steps_per_s=" << rate << " wall_s=" << wall
                    << " contacts_per_grain=" << 2.0 * engine.stats().contacts / o.grains
                    << " list_builds=" << engine.list_builds() - builds0
                    << " list_entries_per_grain="
                    << static_cast<double>(engine.neighbor_list().pairs().pairs()) / o.grains
                    << " bytes_per_grain_held=" << static_cast<double>(held) / o.grains
                    << " translational_ke_J=" << translational_energy(p)
                    << " prefetch=" << (engine.prefetches_partners() ? "on" : "off") << "\n";
        },
        model);
  }
  const long rss_peak = peak_rss_bytes();
  std::cout << "peak_rss_growth_bytes_per_grain="
            << static_cast<double>(rss_peak - rss_start) / o.grains
            << (peak_reset ? " (runs only: state, lists, history, buffers)"
                           : " (whole process: peak reset unsupported here)")
            << " run_peak_rss_bytes_per_grain=" << static_cast<double>(rss_peak) / o.grains << "\n";
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Throughput of the soft-sphere engine on a dense periodic random packing");
  cmd->add_option("--grains", opt->grains, "number of grains")->check(CLI::Range(2, 100000000));
  cmd->add_option("--phi", opt->volume_fraction, "volume fraction of the packing")
      ->check(CLI::Range(0.01, 0.63));
  cmd->add_option("--steps", opt->steps, "time steps per measurement")->check(CLI::PositiveNumber);
  cmd->add_option("--speed", opt->speed, "[m/s] rms initial grain speed")->check(CLI::NonNegativeNumber);
  cmd->add_option("--youngs-modulus", opt->material.youngs_modulus, "[Pa] E");
  cmd->add_option("--poisson-ratio", opt->material.poisson_ratio, "[-] nu");
  cmd->add_option("--restitution", opt->material.restitution, "[-] true restitution e");
  cmd->add_option("--friction", opt->friction.law, "none | coulomb | tanh | step");
  cmd->add_option("--mu", opt->friction.mu, "[-] Coulomb friction coefficient");
  cmd->add_option("--skin", opt->skin_d, "[d] Verlet skin")->check(CLI::PositiveNumber);
  cmd->add_option("--dt-fraction", opt->dt_fraction, "dt as a fraction of the Rayleigh time");
  cmd->add_option("--threads", opt->threads, "thread counts to measure")->delimiter(',');
  cmd->add_option("--seed", opt->seed, "random seed");
  cmd->add_option("--write-lammps", opt->lammps_data, "write the initial state as a LAMMPS data file");
  cmd->add_flag("--calibrate", opt->calibrate,
                "measure this machine's throughput in the shear cell (each of --threads and all cores) "
                "and store it for the cost estimates of runs and sweeps (docs/accuracy.md)");
  add_prefetch_option(cmd, opt->prefetch, "where the engine's state outgrows the L3");
  cmd->add_flag("--prefetch-ab", opt->prefetch_ab,
                "also compare the partner prefetches on and off inside one process (20 alternated pairs "
                "of 20 steps before each measurement)");
  cmd->add_option("--calibration-file", opt->calibration_file,
                  "where --calibrate writes (default: $GRANRHEO_CALIBRATION, else ~/.config/granrheo/calibration.toml)");
  cmd->callback([opt]() { throw CLI::RuntimeError(run_bench(*opt)); });
}

}  // namespace granrheo::apps
