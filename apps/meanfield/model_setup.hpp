#pragma once
// The mean-field model as `granrheo meanfield` builds it from its options, and the Python API
// reuses: the Coulombian laws (the paper's or a rheology file), the friction law (Eq. 1, its
// sharp step, or a table), the force statistics (Eqs. 7-8 or a force statistics file), soft
// or rigid grains, and the DST onset with errors propagated from the fits' covariance.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "meanfield/dst_onset.hpp"
#include "meanfield/fit_uncertainty.hpp"
#include "meanfield/flow_curve.hpp"
#include "meanfield/mean_field_model.hpp"
#include "meanfield/rheology_set.hpp"

namespace granrheo::apps {

namespace mf = granrheo::meanfield;

/// What the model is built from (the CLI options of every meanfield command).
struct ModelOptions {
  double mu1 = 0.2;               // [-]
  double mu2 = 0.7;               // [-]
  double critical_force = 1.0;    // [N] F*
  double transition_width = 0.0;  // [N] S*; 0: the sharp step
  std::string friction_table;     // file of Fn [N], mu_p rows
  double mean_force_constant = 1.2;  // Eq. (8)
  double mean_force_inertial = 23.0;
  std::string rheology = "paper";  // "paper" or a rheology file (fig4's rheology.toml)
  std::string forces;              // a force statistics file (fig5's forces.toml), or none
  std::string forces_use = "both";  // what of it: mean_force | shape | both
  std::string mean_force_given;    // an option of Eq. (8) given explicitly ("" : none), for messages
};

/// The measured inputs of the model, read once: the Coulombian laws and the force statistics.
struct ModelInputs {
  mf::RheologySet rheology;
  mf::MeanForceLaw mean_force;
  Eigen::MatrixXd mean_force_covariance;  // empty: exact (Eq. 8 as given)
  mf::ForceShape shape = mf::ForceShape::exponential();
  std::string forces_text;                // for describe()
};

/// Reads the rheology and force statistics files the options name; InputError for bad options.
ModelInputs load_inputs(const ModelOptions& o);
/// The model with the given Coulombian laws and force statistics.
mf::MeanFieldModel make_model(const ModelOptions& o, const mf::CoulombianRheology& laws, const mf::MeanForceLaw& mean_force,
                              const mf::ForceShape& shape);
mf::MeanFieldModel make_model(const ModelOptions& o, const ModelInputs& in);
/// One line naming the law, the force statistics and the Coulombian laws.
std::string describe(const ModelOptions& o, const ModelInputs& in);

struct SoftOptions {
  double force_over_modulus = 0.0;  // F*/(E d^2); 0: rigid grains
  double a = 0.025, b = 0.029;
};

/// The volume-imposed model at `phi`: Eq. (9) for soft grains, Eq. (3) inverted for rigid ones.
std::unique_ptr<mf::VolumeImposedModel> make_volume_model(const mf::MeanFieldModel& model, double phi,
                                                          const SoftOptions& soft);

struct OnsetWithErrors {
  mf::DstOnset onset;
  mf::PropagatedValues errors;  ///< of (phi_DST, Gamma_c); no blocks when nothing carries a covariance
};
/// phi_DST and Gamma_c, errors from the laws' covariance (none for the paper's set) and the
/// measured F0(I)'s. A search range given by hand is held; the automatic one follows each
/// varied model.
OnsetWithErrors onset_with_errors(const ModelOptions& o, const ModelInputs& inputs, const SoftOptions& soft,
                                  const mf::OnsetSearch& search);

}  // namespace granrheo::apps
