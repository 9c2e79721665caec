#include "rheometer/target_error.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace granrheo::rheometer {

namespace {

/// sigma / mean = prefactor (L / 20 d)^(-side_exponent) / sqrt(strain), L the plate side.
struct ErrorLaw {
  std::string_view observable;
  double prefactor;      ///< [-] in the paper cell (docs/accuracy.md, `--knob strain`)
  double side_exponent;  ///< [-] -log2 of the prefactor's ratio from the 10 d to the 20 d cell
};

// Paper cell: mu 1.72%, phi 0.10%, P/(rho d^2 gdot^2) 4.3% per sqrt(strain); from the 10 d to
// the 20 d cell the prefactors fell by 0.54, 0.22 and 0.28 (docs/accuracy.md).
constexpr ErrorLaw error_laws[] = {
    {"mu", 0.0172, 0.889}, {"volume_fraction", 0.0010, 2.18}, {"pressure_rescaled", 0.043, 1.84}};

}  // namespace

std::vector<std::string_view> target_error_observables(const Scene& scene) {
  if (scene.drive.mode == DriveMode::volume) return {"mu", "volume_fraction", "pressure_rescaled"};
  return {"mu", "volume_fraction"};
}

double error_prefactor(std::string_view observable, const Scene& scene) {
  const double side = std::sqrt(scene.cell.lx_d * scene.cell.ly_d);  // [d]
  for (const ErrorLaw& law : error_laws)
    if (law.observable == observable) return law.prefactor * std::pow(side / 20.0, -law.side_exponent);
  throw InputError("no statistical error law for the steady value " + std::string(observable));
}

double expected_stop_strain(const Scene& scene, double transient_strain) {
  const RunSpec& run = scene.run;
  const double target = run.target_relative_error;
  if (!(target > 0.0)) return run.strain;
  double averaging = std::max(run.target_min_steady_strain, static_cast<double>(target_error_min_samples) * run.sample_strain);
  for (std::string_view v : target_error_observables(scene)) {
    const double a = error_prefactor(v, scene) / target;
    averaging = std::max(averaging, a * a);
  }
  // The stop is checked once a strain unit from the start of the shear stage.
  return std::min(run.strain, std::ceil(transient_strain + averaging));
}

}  // namespace granrheo::rheometer
