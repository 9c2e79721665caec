#include "apps/bench/siconos_nsgs.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <siconos/numerics/CSparseMatrix.h>
#include <siconos/numerics/FrictionContactProblem.h>
#include <siconos/numerics/Friction_cst.h>
#include <siconos/numerics/NonSmoothDrivers.h>
#include <siconos/numerics/NumericsMatrix.h>
#include <siconos/numerics/SolverOptions.h>
#include <siconos/numerics/SparseBlockMatrix.h>
#include <siconos/numerics/fc3d_compute_error.h>

namespace granrheo::bench {

namespace {

// W as Siconos' dense or sparse-block (3x3) matrix.
NumericsMatrix* siconos_matrix(const core::ContactProblem& pr, SiconosStorage storage) {
  const int m = static_cast<int>(pr.size());
  if (storage == SiconosStorage::dense) {
    NumericsMatrix* w = NM_create(NM_DENSE, m, m);
    const std::vector<double> dense = pr.dense();
    std::memcpy(w->matrix0, dense.data(), sizeof(double) * dense.size());
    return w;
  }
  NumericsMatrix* triplet = NM_create(NM_SPARSE, m, m);
  NM_triplet_alloc(triplet, static_cast<CS_INT>(9 * pr.blocks.size()));
  for (const auto& b : pr.blocks)
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c)
        NM_entry(triplet, static_cast<int>(3 * b.row) + a, static_cast<int>(3 * b.col) + c, b.w[a + 3 * c]);
  SparseBlockStructuredMatrix* sbm = SBM_new();
  if (SBM_from_csparse(3, NM_triplet(triplet), sbm) != 0) throw std::runtime_error("Siconos: SBM_from_csparse failed");
  NM_clear(triplet);
  std::free(triplet);
  return NM_new_SBM(m, m, sbm);
}

FrictionContactProblem* siconos_problem(const core::ContactProblem& pr, SiconosStorage storage) {
  const std::size_t m = pr.size();
  auto* q = static_cast<double*>(std::malloc(sizeof(double) * m));
  auto* mu = static_cast<double*>(std::malloc(sizeof(double) * pr.contacts));
  std::memcpy(q, pr.q.data(), sizeof(double) * m);
  std::memcpy(mu, pr.mu.data(), sizeof(double) * pr.contacts);
  // The problem owns W, q and mu.
  return frictionContactProblem_new_with_data(3, static_cast<int>(pr.contacts), siconos_matrix(pr, storage), q, mu);
}

double norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

}  // namespace

SiconosSolution siconos_nsgs(const core::ContactProblem& pr, const SiconosNsgsOptions& o) {
  FrictionContactProblem* problem = siconos_problem(pr, o.storage);
  SolverOptions* opt = solver_options_create(SICONOS_FRICTION_3D_NSGS);
  opt->iparam[SICONOS_IPARAM_MAX_ITER] = o.max_iterations;
  opt->dparam[SICONOS_DPARAM_TOL] = o.tolerance;
  opt->iparam[SICONOS_FRICTION_3D_IPARAM_ERROR_EVALUATION] =
      o.full_error_every_sweep ? SICONOS_FRICTION_3D_NSGS_ERROR_EVALUATION_FULL
                               : SICONOS_FRICTION_3D_NSGS_ERROR_EVALUATION_LIGHT_WITH_FULL_FINAL;
  if (o.local_solver != 0) solver_options_update_internal(opt, 0, o.local_solver);
  SiconosSolution s;
  s.r = o.warm_start ? pr.r_warm : std::vector<double>(pr.size(), 0.0);
  s.u.assign(pr.size(), 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  s.info = fc3d_driver(problem, s.r.data(), s.u.data(), opt);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.iterations = opt->iparam[SICONOS_IPARAM_ITER_DONE];
  s.error = opt->dparam[SICONOS_DPARAM_RESIDU];
  solver_options_delete(opt);
  frictionContactProblem_free(problem);
  return s;
}

double siconos_error(const core::ContactProblem& pr, const std::vector<double>& r) {
  FrictionContactProblem* problem = siconos_problem(pr, SiconosStorage::sparse_block);
  std::vector<double> z = r, u(pr.size(), 0.0);
  double error = 0.0;
  fc3d_compute_error(problem, z.data(), u.data(), 1e-300, nullptr, norm(pr.q), &error);
  frictionContactProblem_free(problem);
  return error;
}

}  // namespace granrheo::bench
