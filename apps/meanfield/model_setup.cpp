#include "apps/meanfield/model_setup.hpp"

#include <iomanip>
#include <sstream>

#include "apps/meanfield/data_files.hpp"
#include "core/errors.hpp"
#include "meanfield/number_text.hpp"
#include "meanfield/force_statistics_set.hpp"
#include "meanfield/rigid_volume_imposed.hpp"
#include "meanfield/soft_particles.hpp"

namespace granrheo::apps {

namespace {

using mf::detail::number_text;  // six significant digits, as the messages and tables print numbers

}  // namespace

ModelInputs load_inputs(const ModelOptions& o) {
  ModelInputs in{mf::rheology_set(o.rheology), {o.mean_force_constant, o.mean_force_inertial}, {}, mf::ForceShape::exponential(), ""};
  std::ostringstream t;
  if (o.forces.empty()) {
    require(o.forces_use == "both", "forces_use", o.forces_use, "only with --forces");
    t << "exponential P(Fn) (Eq. 7), F0/(P d^2) = " << o.mean_force_constant << " + " << o.mean_force_inertial << " I^2";
    in.forces_text = t.str();
    return in;
  }
  require(o.forces_use == "both" || o.forces_use == "mean_force" || o.forces_use == "shape", "forces_use", o.forces_use,
          "mean_force, shape or both");
  const bool use_mean = o.forces_use != "shape", use_shape = o.forces_use != "mean_force";
  require(!(use_mean && !o.mean_force_given.empty()), o.mean_force_given, "(given)",
          "not with --forces (its F0(I) replaces Eq. 8; --forces-use shape keeps Eq. 8)");
  const mf::ForceStatisticsSet f = mf::read_force_statistics_file(o.forces);
  if (use_mean) {
    in.mean_force = f.mean_force;
    in.mean_force_covariance = f.mean_force_covariance;
  }
  if (use_shape) in.shape = f.shape();
  t << (use_shape && !f.shape_edges.empty() ? "measured P(Fn/F0)" : "exponential P(Fn) (Eq. 7)") << ", F0/(P d^2) = "
    << number_text(in.mean_force.constant) << " + " << number_text(in.mean_force.inertial) << " I^2"
    << (use_mean ? " (measured)" : " (Eq. 8)") << " from " << o.forces;
  in.forces_text = t.str();
  return in;
}

/// The model with the given Coulombian laws and force statistics.
mf::MeanFieldModel make_model(const ModelOptions& o, const mf::CoulombianRheology& laws, const mf::MeanForceLaw& mean_force,
                              const mf::ForceShape& shape) {
  require(std::isfinite(o.critical_force) && o.critical_force > 0.0, "critical_force", o.critical_force,
          "> 0 N (F* of Eq. 1; normal forces are not negative)");
  if (!o.friction_table.empty())
    return {laws, mf::EffectiveFriction(read_friction_table(o.friction_table), o.critical_force, shape, mean_force)};
  require(o.mu1 >= 0.0, "mu1", o.mu1, ">= 0");
  require(o.mu2 >= o.mu1, "mu1", o.mu1,
          "<= mu2 = " + number_text(o.mu2) + " (friction rises with the normal force, Eq. 1)");
  require(o.transition_width >= 0.0, "transition_width", o.transition_width,
          ">= 0 N (S* of Eq. 1; 0 is the sharp step)");
  if (o.transition_width == 0.0)
    return {laws, mf::EffectiveFriction(contact::StepFriction(o.mu1, o.mu2, o.critical_force), shape, mean_force)};
  return {laws, mf::EffectiveFriction(
                    contact::TanhFriction(o.mu1, o.mu2, o.critical_force, o.transition_width), shape, mean_force)};
}

mf::MeanFieldModel make_model(const ModelOptions& o, const ModelInputs& in) {
  return make_model(o, in.rheology.rheology(), in.mean_force, in.shape);
}

std::string describe(const ModelOptions& o, const ModelInputs& in) {
  std::ostringstream s;
  if (!o.friction_table.empty())
    s << "table law " << o.friction_table << ", F* = " << o.critical_force << " N";
  else if (o.transition_width == 0.0)
    s << "step law (sharp limit) mu1 = " << o.mu1 << ", mu2 = " << o.mu2 << ", F* = " << o.critical_force << " N";
  else
    s << "tanh law (Eq. 1) mu1 = " << o.mu1 << ", mu2 = " << o.mu2 << ", F* = " << o.critical_force
      << " N, S* = " << o.transition_width << " N";
  s << "; " << in.forces_text << "; Coulombian laws: ";
  if (o.rheology.empty() || o.rheology == "paper") s << "the paper's (Fig. 4 caption)";
  else s << o.rheology << " (" << in.rheology.name << ")";
  return s.str();
}

std::unique_ptr<mf::VolumeImposedModel> make_volume_model(const mf::MeanFieldModel& model, double phi,
                                                          const SoftOptions& soft) {
  require(soft.force_over_modulus >= 0.0, "soft F*/(E d^2)", soft.force_over_modulus, "> 0, or 0 for rigid grains");
  if (soft.force_over_modulus > 0.0)
    return std::make_unique<mf::SoftVolumeImposed>(model, phi, soft.force_over_modulus,
                                                   mf::SoftParticleLaw{soft.a, soft.b});
  return std::make_unique<mf::RigidVolumeImposed>(model, phi);
}

OnsetWithErrors onset_with_errors(const ModelOptions& o, const ModelInputs& inputs, const SoftOptions& soft,
                                  const mf::OnsetSearch& search) {
  require(soft.force_over_modulus >= 0.0, "soft F*/(E d^2)", soft.force_over_modulus, "> 0, or 0 for rigid grains");
  const auto onset_of = [&](const mf::CoulombianRheology& coulombian, const mf::MeanForceLaw& mean_force) {
    const auto model = make_model(o, coulombian, mean_force, inputs.shape);
    return soft.force_over_modulus > 0.0
               ? mf::soft_dst_onset(model, soft.force_over_modulus, {soft.a, soft.b}, search)
               : mf::dst_onset(model, search);
  };
  const mf::DstOnset onset = onset_of(inputs.rheology.rheology(), inputs.mean_force);
  const auto values = [](const mf::DstOnset& v) { return std::vector<double>{v.volume_fraction, v.state.shear_rate}; };
  const mf::PropagatedValues errors = mf::propagate_errors(
      values(onset), mf::mean_field_blocks(inputs.rheology, inputs.mean_force, inputs.mean_force_covariance,
                                           [&](const mf::CoulombianRheology& c, const mf::MeanForceLaw& f) {
                                             return values(onset_of(c, f));
                                           }));
  return {onset, errors};
}

}  // namespace granrheo::apps
