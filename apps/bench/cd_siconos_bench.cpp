// Contact dynamics' Gauss-Seidel against Siconos Numerics' fc3d NSGS on the same problems
// (docs/contact_dynamics.md, "Solver speed"). A dense periodic packing of frictional grains is
// sheared at imposed volume (Lees-Edwards) with the engine; after a warm-up, each measured
// step's frictional contact problem (core/contact_problem.hpp) is handed to Siconos as it was
// handed to the engine: the same W, q, mu and the same warm-start impulses. Siconos then solves
// it to the accuracy the engine reached, measured in Siconos' own error (the relative natural
// map residual, fc3d_compute_error), with each of its local solvers. One thread for both.
//   bench_cd_siconos [--grains N] [--phi PHI] [--mu MU] [--restitution E] [--warmup-strain S]
//                    [--steps K] [--tolerance TOL] [--seed SEED]
// Prints one line per measured step and the medians: engine seconds per step (the whole step:
// detection, solve and update), Siconos' solve alone (its matrix built beforehand), their
// ratio, sweeps and contact updates per second.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <siconos/numerics/Friction_cst.h>

#include "apps/bench/siconos_nsgs.hpp"
#include "contact/nonsmooth_contact.hpp"
#include "core/contact_dynamics_engine.hpp"
#include "core/contact_problem.hpp"
#include "core/packing.hpp"

using namespace granrheo;

namespace {

struct Options {
  std::size_t grains = 2000;
  double phi = 0.56;           // below phi_c(mu_p = 0.5) ~ 0.584: a dense flow, not a jammed packing
  double mu = 0.5;
  double restitution = 0.2;
  double warmup_strain = 0.5;
  int steps = 10;
  double tolerance = 1e-4;     // the engine's criterion (engine.cd_tolerance's default)
  std::uint64_t seed = 1;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct LocalSolver {
  const char* name;
  int id;
};

int run(const Options& o) {
  using Law = contact::NonSmoothContact<contact::CoulombFriction>;
  const double d = 1e-3, density = 2500.0, rate = 10.0;  // [m], [kg/m^3], [1/s]
  const double side = std::cbrt(static_cast<double>(o.grains) * M_PI / 6.0 * d * d * d / o.phi);
  const core::Box box({0, 0, 0}, {side, side, side}, {true, true, true});
  const double h = 1e-3 / rate;  // time.cd_strain_per_step's default: gamma_dot h = 1e-3
  core::Particles p;
  core::add_random_packing(p, box, {.count = o.grains, .diameter = d, .density = density,
                                    .overlap_tolerance = 1e-6, .seed = o.seed});
  std::mt19937_64 rng(o.seed + 1);
  std::normal_distribution<double> noise(0.0, 0.05 * rate * d);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.velocity[i] = {rate * p.position[i].z + noise(rng), noise(rng), noise(rng)};
  core::ContactDynamicsOptions opt;
  opt.time_step = h;
  opt.skin = 0.1 * d;
  opt.detection_distance = 1e-3 * opt.skin;
  opt.tolerance = o.tolerance;
  opt.max_iterations = 100000;
  omp_set_num_threads(1);
  core::ContactDynamicsEngine<Law> engine(p, box, Law(contact::CoulombFriction(o.mu), o.restitution, h), opt);
  engine.set_lees_edwards(rate * side, 0.0);
  engine.set_affine_flow(rate, 0.0);
  const auto warmup = static_cast<std::size_t>(std::llround(o.warmup_strain / (rate * h)));
  for (std::size_t s = 0; s < warmup; ++s) engine.step();

  const std::vector<LocalSolver> local = {
      {"NSN_GP_HYBRID (default)", SICONOS_FRICTION_3D_ONECONTACT_NSN_GP_HYBRID},
      {"NSN_GP", SICONOS_FRICTION_3D_ONECONTACT_NSN_GP},
      {"ProjectionOnConeWithLocalIteration", SICONOS_FRICTION_3D_ONECONTACT_ProjectionOnConeWithLocalIteration}};
  // (ProjectionOnCone and NSN, without local iterations or globalisation, did not converge in
  // 200,000 sweeps on these problems: left out.)
  std::cout << "bench_cd_siconos: " << o.grains << " grains, phi " << o.phi << ", mu_p " << o.mu << ", e "
            << o.restitution << ", Lees-Edwards shear, gamma_dot h = 1e-3, warm-up strain " << o.warmup_strain
            << ", engine tolerance " << o.tolerance << ", 1 thread\n";
  std::vector<double> t_engine, updates_rate;
  std::vector<std::vector<double>> t_siconos(local.size()), ratio(local.size());
  for (int s = 0; s < o.steps; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    engine.step();
    const double te = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const core::ContactProblem problem = core::step_contact_problem(engine, p);
    const double error = bench::siconos_error(problem, problem.r);
    const int sweeps = engine.stats().last_sweeps;
    if (s == 0) {  // the problem is the engine's: its velocities after the step are W r + q
      const std::vector<double> wr = problem.velocities(problem.r);
      double diff = 0.0, scale = 0.0;
      for (std::size_t a = 0; a < wr.size(); ++a)
        diff = std::max(diff, std::abs(wr[a] - problem.u[a])), scale = std::max(scale, std::abs(problem.q[a]));
      std::cout << "check: max |W r + q - u| / max |q| = " << diff / scale << "\n";
    }
    t_engine.push_back(te);
    updates_rate.push_back(static_cast<double>(sweeps) * static_cast<double>(problem.contacts) / te);
    std::cout << "step " << s << ": " << problem.contacts << " contacts, engine " << std::scientific
              << std::setprecision(3) << te << " s, " << sweeps << " sweeps, Siconos error of its impulses " << error;
    for (std::size_t l = 0; l < local.size(); ++l) {
      const bench::SiconosSolution sol = bench::siconos_nsgs(
          problem, {.tolerance = error, .storage = bench::SiconosStorage::sparse_block, .local_solver = local[l].id,
                    .full_error_every_sweep = false, .warm_start = true});
      const bool reached = sol.info == 0 && sol.error <= 1.0001 * error;
      std::cout << "; " << local[l].name << " " << sol.seconds << " s, " << sol.iterations << " it"
                << (reached ? "" : " (did not reach it: error " + std::to_string(sol.error) + ")");
      if (reached) t_siconos[l].push_back(sol.seconds), ratio[l].push_back(sol.seconds / te);
    }
    std::cout << "\n";
  }
  std::cout << std::scientific << std::setprecision(3) << "median engine step " << median(t_engine)
            << " s, contact updates per second (one core) " << median(updates_rate) << "\n";
  for (std::size_t l = 0; l < local.size(); ++l)
    std::cout << "Siconos NSGS, " << local[l].name << ": median " << median(t_siconos[l]) << " s over "
              << t_siconos[l].size() << " steps that reached the engine's error; Siconos / engine median "
              << std::fixed << std::setprecision(2) << median(ratio[l]) << std::scientific << std::setprecision(3)
              << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Contact dynamics' solver against Siconos Numerics' fc3d NSGS on the same problems"};
  app.add_option("--grains", o.grains, "grains (>= 100)")->check(CLI::Range(std::size_t{100}, std::size_t{1000000}));
  app.add_option("--phi", o.phi, "volume fraction (0.3 to 0.62)")->check(CLI::Range(0.3, 0.62));
  app.add_option("--mu", o.mu, "friction coefficient mu_p (0 to 2)")->check(CLI::Range(0.0, 2.0));
  app.add_option("--restitution", o.restitution, "e (0 to 1)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--warmup-strain", o.warmup_strain, "strain sheared before measuring (0 to 100)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--steps", o.steps, "measured steps (1 to 10000)")->check(CLI::Range(1, 10000));
  app.add_option("--tolerance", o.tolerance, "the engine's tolerance (1e-12 to 0.1)")->check(CLI::Range(1e-12, 0.1));
  app.add_option("--seed", o.seed, "packing seed");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "bench_cd_siconos: " << e.what() << "\n";
    return 1;
  }
}
