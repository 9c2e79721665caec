#include "meanfield/dst_onset.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <limits>

#include "core/errors.hpp"
#include "meanfield/bracketed_root.hpp"
#include "meanfield/number_text.hpp"
#include "meanfield/rigid_volume_imposed.hpp"

namespace granrheo::meanfield {

SteepestPoint steepest_point(const VolumeImposedModel& model, double s_min, double s_max,
                             double step) {
  SteepestPoint best{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()};
  for (double s = s_min; s <= s_max; s += step) {
    const double d = model.log_rate_slope(s);
    if (std::isfinite(d) && d > best.log_rate_slope) best = {d, s};
  }
  if (!std::isfinite(best.log_force_ratio)) return best;
  auto minus_slope = [&](double s) {
    const double d = model.log_rate_slope(s);
    return std::isfinite(d) ? -d : std::numeric_limits<double>::max();
  };
  const auto [s, minus] = boost::math::tools::brent_find_minima(
      minus_slope, best.log_force_ratio - step, best.log_force_ratio + step, 40);
  if (-minus > best.log_rate_slope) best = {-minus, s};
  return best;
}

DstOnset dst_onset(const VolumeImposedFamily& family, double phi_low, double phi_high) {
  require(phi_low > 0.0 && phi_low < 1.0, "phi_low", phi_low, "in (0, 1)");
  require(phi_high > phi_low && phi_high < 1.0, "phi_high", phi_high,
          "in (phi_low = " + detail::number_text(phi_low) + ", 1)");
  auto steepest = [&](double phi) { return steepest_point(*family(phi)).log_rate_slope; };
  const double low = steepest(phi_low), high = steepest(phi_high);
  if (!(low < 0.0))
    throw InputError("DST onset: the flow curve already turns vertical at phi_low = " +
                     detail::number_text(phi_low) + " (choose a lower phi_low)");
  if (!(high > 0.0))
    throw InputError("DST onset: the flow curve is still monotone at phi_high = " +
                     detail::number_text(phi_high) + " (choose a higher phi_high, or no DST for this law)");
  const double phi = detail::bracketed_root(steepest, phi_low, phi_high, low, high, 40);
  const auto model = family(phi);
  const SteepestPoint at = steepest_point(*model);
  const auto state = model->state(at.log_force_ratio);
  if (!state) throw SimulationError("DST onset: no flowing state at the vertical point");
  return {phi, *state};
}

namespace {

DstOnset onset_with_default_bracket(const MeanFieldModel& model, const VolumeImposedFamily& family,
                                    const OnsetSearch& search) {
  const auto& laws = model.coulombian();
  const double phi_jam = laws.at(model.effective().high_force_limit()).phi_c;
  const double phi_floor = std::max(laws.at(model.effective().low_force_limit()).phi_m,
                                    laws.at(model.effective().high_force_limit()).phi_m) + 1e-3;
  const double high = search.phi_high.value_or(phi_jam - 1e-6);
  if (search.phi_low) return dst_onset(family, *search.phi_low, high);
  double low = high;
  for (double step = 0.002; low > phi_floor; step *= 1.5) {
    low = std::max(phi_floor, low - step);
    if (steepest_point(*family(low)).log_rate_slope < 0.0) return dst_onset(family, low, high);
  }
  throw InputError("DST onset: the flow curve turns vertical at every phi down to " +
                   detail::number_text(phi_floor) + "; give --phi-min");
}

}  // namespace

DstOnset dst_onset(const MeanFieldModel& model, const OnsetSearch& search) {
  const VolumeImposedFamily family = [&](double phi) -> std::unique_ptr<VolumeImposedModel> {
    return std::make_unique<RigidVolumeImposed>(model, phi);
  };
  return onset_with_default_bracket(model, family, search);
}

DstOnset soft_dst_onset(const MeanFieldModel& model, double force_over_modulus,
                        const SoftParticleLaw& law, const OnsetSearch& search) {
  const VolumeImposedFamily family = [&](double phi) -> std::unique_ptr<VolumeImposedModel> {
    return std::make_unique<SoftVolumeImposed>(model, phi, force_over_modulus, law);
  };
  return onset_with_default_bracket(model, family, search);
}

}  // namespace granrheo::meanfield
