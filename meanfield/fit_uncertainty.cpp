#include "meanfield/fit_uncertainty.hpp"

#include <cmath>
#include <stdexcept>

#include "core/errors.hpp"

namespace granrheo::meanfield {

namespace {

/// The rheology with one law's parameters moved by `delta` (asymptote[, amplitude, rate]);
/// law 4 is I_0.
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

bool carries(const Eigen::MatrixXd& c) { return c.size() > 0 && c.cwiseAbs().maxCoeff() > 0.0; }

}  // namespace

PropagatedValues propagate_errors(std::vector<double> central, const std::vector<ParameterBlock>& blocks) {
  PropagatedValues out;
  out.values = std::move(central);
  out.evaluations = 1;
  std::vector<double> variance(out.values.size(), 0.0);
  for (const auto& block : blocks) {
    if (!carries(block.covariance)) continue;
    out.blocks.push_back(block.name);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (block.covariance + block.covariance.transpose()));
    for (int axis = 0; axis < block.covariance.rows(); ++axis) {
      const double lambda = eig.eigenvalues()[axis];
      if (!(lambda > 0.0)) continue;
      const Eigen::VectorXd sigma_step = std::sqrt(lambda) * eig.eigenvectors().col(axis);
      std::vector<double> plus, minus;
      double scale = 1.0;
      for (double fraction : {1.0, 0.25}) {
        out.evaluations += 2;
        try {
          plus = block.quantities(fraction * sigma_step);
          minus = block.quantities(-fraction * sigma_step);
          scale = 1.0 / fraction;
          if (fraction != 1.0) ++out.shortened_steps;
          break;
        } catch (const std::runtime_error& e) {
          if (fraction != 1.0)
            throw SimulationError("error propagation: the quantities cannot be evaluated a quarter sigma along "
                                  "principal axis " + std::to_string(axis + 1) + " of " + block.name + ": " + e.what());
        }
      }
      require(plus.size() == out.values.size() && minus.size() == out.values.size(), "quantities of " + block.name,
              plus.size(), "as many as at the fitted values (" + std::to_string(out.values.size()) + ")");
      for (std::size_t q = 0; q < variance.size(); ++q) {
        const double half = 0.5 * (plus[q] - minus[q]) * scale;
        variance[q] += half * half;
      }
    }
  }
  for (double v : variance) out.errors.push_back(std::sqrt(v));
  return out;
}

std::vector<ParameterBlock> rheology_blocks(const RheologySet& set, const RheologyQuantities& quantities) {
  const CoulombianRheology base = set.rheology();
  const ParameterLawFit* laws[] = {&set.laws.mu_c, &set.laws.mu_inf, &set.laws.phi_c, &set.laws.phi_m};
  std::vector<ParameterBlock> blocks;
  for (int law = 0; law < 5; ++law) {
    const double i0_error = set.laws.inertial_scale.standard_error;
    Eigen::MatrixXd c = law < 4 ? laws[law]->covariance : Eigen::MatrixXd::Constant(1, 1, i0_error * i0_error);
    if (!carries(c)) continue;
    blocks.push_back({law < 4 ? laws[law]->name : std::string("I_0"), std::move(c),
                      [base, law, quantities](const Eigen::VectorXd& delta) { return quantities(moved(base, law, delta)); }});
  }
  return blocks;
}

PropagatedValues propagate_rheology_errors(const RheologySet& set, const RheologyQuantities& quantities) {
  return propagate_errors(quantities(set.rheology()), rheology_blocks(set, quantities));
}

std::vector<ParameterBlock> mean_field_blocks(const RheologySet& set, const MeanForceLaw& mean_force,
                                              const Eigen::MatrixXd& mean_force_covariance,
                                              const MeanFieldQuantities& quantities) {
  auto blocks = rheology_blocks(set, [=](const CoulombianRheology& c) { return quantities(c, mean_force); });
  if (mean_force_covariance.size())
    blocks.push_back({"the mean force F0(I)", mean_force_covariance, [=, laws = set.rheology()](const Eigen::VectorXd& d) {
                        return quantities(laws, {mean_force.constant + d[0], mean_force.inertial + d[1]});
                      }});
  return blocks;
}

}  // namespace granrheo::meanfield
