#include "meanfield/fit_uncertainty.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace granrheo::meanfield {

namespace {

/// The rheology with one law's parameters moved by `delta` (asymptote[, amplitude, rate]).
CoulombianRheology moved(const CoulombianRheology& base, int law, const Eigen::VectorXd& delta) {
  CoulombianRheology r = base;
  if (law == 4) {
    r.inertial_scale += delta[0];
    return r;
  }
  ExponentialLaw& l = law == 0 ? r.mu_c : law == 1 ? r.mu_inf : law == 2 ? r.phi_c : r.phi_m;
  l.asymptote += delta[0];
  if (delta.size() == 3) {
    l.amplitude += delta[1];
    l.rate += delta[2];
  }
  return r;
}

const char* const block_names[] = {"mu_c", "mu_inf", "phi_c", "phi_m", "I_0"};

}  // namespace

PropagatedValues propagate_rheology_errors(const RheologySet& set, const RheologyQuantities& quantities) {
  const CoulombianRheology base = set.rheology();
  PropagatedValues out;
  out.values = quantities(base);
  out.evaluations = 1;
  std::vector<double> variance(out.values.size(), 0.0);
  const ParameterLawFit* laws[] = {&set.laws.mu_c, &set.laws.mu_inf, &set.laws.phi_c, &set.laws.phi_m};
  for (int block = 0; block < 5; ++block) {
    Eigen::MatrixXd c;
    if (block < 4) c = laws[block]->covariance;
    else c = Eigen::MatrixXd::Constant(1, 1, set.laws.inertial_scale.standard_error * set.laws.inertial_scale.standard_error);
    if (c.size() == 0 || c.cwiseAbs().maxCoeff() == 0.0) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (c + c.transpose()));
    for (int axis = 0; axis < c.rows(); ++axis) {
      const double lambda = eig.eigenvalues()[axis];
      if (!(lambda > 0.0)) continue;
      const Eigen::VectorXd sigma_step = std::sqrt(lambda) * eig.eigenvectors().col(axis);
      std::vector<double> plus, minus;
      double scale = 1.0;
      for (double fraction : {1.0, 0.25}) {
        try {
          plus = quantities(moved(base, block, fraction * sigma_step));
          minus = quantities(moved(base, block, -fraction * sigma_step));
          out.evaluations += 2;
          scale = 1.0 / fraction;
          if (fraction != 1.0) ++out.shortened_steps;
          break;
        } catch (const std::runtime_error& e) {
          out.evaluations += 2;
          if (fraction != 1.0)
            throw SimulationError(std::string("error propagation: the quantity cannot be evaluated a quarter sigma "
                                              "along principal axis ") +
                                  std::to_string(axis + 1) + " of " + block_names[block] + ": " + e.what());
        }
      }
      require(plus.size() == out.values.size() && minus.size() == out.values.size(), "quantities", plus.size(),
              "the same number for every rheology (" + std::to_string(out.values.size()) + ")");
      for (std::size_t q = 0; q < variance.size(); ++q) {
        const double half = 0.5 * (plus[q] - minus[q]) * scale;
        variance[q] += half * half;
      }
    }
  }
  for (double v : variance) out.errors.push_back(std::sqrt(v));
  return out;
}

}  // namespace granrheo::meanfield
