#pragma once
// Siconos Numerics' fc3d solvers on a contact-dynamics step's problem (core/contact_problem.hpp):
// the oracle of the tests (tests/core/test_contact_dynamics_siconos.cpp) and the reference of
// the solver benchmark (cd_siconos_bench.cpp).
#include <vector>

#include "core/contact_problem.hpp"

namespace granrheo::bench {

enum class SiconosStorage { dense, sparse_block };

struct SiconosNsgsOptions {
  double tolerance = 1e-10;       ///< [-] Siconos' relative natural-map error
  int max_iterations = 200000;
  SiconosStorage storage = SiconosStorage::dense;
  int local_solver = 0;           ///< SICONOS_FRICTION_3D_ONECONTACT_*; 0: Siconos' default
  bool full_error_every_sweep = true;  ///< else Siconos' light criterion with a full final check
  bool warm_start = false;        ///< start from the engine's warm impulses (r_warm), else from 0
};

struct SiconosSolution {
  std::vector<double> r, u;  ///< impulses and velocities, 3 per contact
  int info = -1, iterations = 0;
  double error = 0.0;        ///< Siconos' error at the end
  double seconds = 0.0;      ///< wall time of fc3d_driver alone (the matrix built before)
};

/// The problem solved by fc3d NSGS.
SiconosSolution siconos_nsgs(const core::ContactProblem& problem, const SiconosNsgsOptions& options);

/// Siconos' relative natural-map error (fc3d_compute_error, normalised by |q|) of impulses r.
double siconos_error(const core::ContactProblem& problem, const std::vector<double>& r);

}  // namespace granrheo::bench
