#pragma once
// Onset of discontinuous shear thickening (seed paper Sec. IV-V, Fig. 3c): the smallest phi
// at which the volume-imposed flow curve turns vertical, i.e. where the largest
// d ln Gamma / d ln(F*/(P d^2)) along the curve reaches 0; above it the curve is S-shaped.
#include <functional>
#include <memory>
#include <optional>

#include "meanfield/flow_curve.hpp"
#include "meanfield/mean_field_model.hpp"
#include "meanfield/soft_particles.hpp"

namespace granrheo::meanfield {

/// The steepest point of a flow curve.
struct SteepestPoint {
  double log_rate_slope = 0.0;   ///< [-] max of d ln Gamma/ds (> 0: S-shaped)
  double log_force_ratio = 0.0;  ///< [-] s = ln(F*/(P d^2)) where it is reached
};

/// Largest d ln Gamma/ds for s in [s_min, s_max]: scan with `step`, then Brent's method.
SteepestPoint steepest_point(const VolumeImposedModel& model, double s_min = -20.0,
                             double s_max = 20.0, double step = 0.1);

struct DstOnset {
  double volume_fraction = 0.0;  ///< [-] phi_DST
  FlowState state;               ///< the vertical point: Gamma_c, P/(rho_p d^2 gammadot^2), I, x
};

/// The flow-curve model at each phi.
using VolumeImposedFamily = std::function<std::unique_ptr<VolumeImposedModel>(double phi)>;

/// phi_DST in [phi_low, phi_high], which must bracket it (monotone flow curve at phi_low,
/// S-shaped at phi_high); located to ~1e-11 by a bracketed root of the largest slope.
DstOnset dst_onset(const VolumeImposedFamily& family, double phi_low, double phi_high);

/// Search range; by default phi_high just below phi_c(mu_p at high force), the jamming point
/// of the fully frictional state, and phi_low stepped down from there until the curve is
/// monotone.
struct OnsetSearch {
  std::optional<double> phi_low;
  std::optional<double> phi_high;
};

/// phi_DST of rigid grains (Eq. 3 inverted).
DstOnset dst_onset(const MeanFieldModel& model, const OnsetSearch& search = {});
/// phi_DST of soft grains (Eq. 9 with mu~_p) at F*/(E d^2) = force_over_modulus.
DstOnset soft_dst_onset(const MeanFieldModel& model, double force_over_modulus,
                        const SoftParticleLaw& law = {}, const OnsetSearch& search = {});

}  // namespace granrheo::meanfield
