#include "apps/figures/phi_calibration.hpp"

#include <cmath>
#include <sstream>

#include "apps/figures/figure_support.hpp"

namespace granrheo::apps {

std::string volume_base_toml(FigurePreset p) {
  return base_scene_toml(p) + "# volume-imposed: the drive below replaces the pressure-imposed one\n";
}

std::string calibration_sweep(const std::vector<double>& global_phi, const std::vector<double>& seeds,
                              double target_error) {
  std::ostringstream cal;
  cal << "# Bulk (central) phi against the imposed global phi of this cell, constant mu_p, gammadot = 10/s.\n"
      << "set = [\"drive={mode=\\\"volume\\\", volume_fraction=0.56, shear_rate=10.0}\", \"~cell.packing_fraction\"";
  if (target_error > 0.0) cal << ", " << target_error_sets(target_error);
  cal << "]\n"
      << "[grid]\n\"drive.volume_fraction\" = [" << toml_list(global_phi) << "]\n"
      << "\"friction.mu\" = [0.2, 0.7]\n\"seed\" = [" << toml_list(seeds) << "]\n";
  return cal.str();
}

Calibration calibrate(const SweepSpec& spec) {
  Calibration c;
  const auto runs = finished_points(spec);
  std::vector<std::pair<double, double>> xy;
  // Against the imposed global phi (what the plan controls): the measured one differs from it
  // by up to 0.004 from seed to seed, as the cut between plates and layer falls.
  for (const auto& r : runs) xy.emplace_back(r.scene.drive.volume_fraction, r.value("volume_fraction"));
  c.points = static_cast<int>(xy.size());
  if (xy.size() < 2) return c;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (auto [x, y] : xy) sx += x, sy += y, sxx += x * x, sxy += x * y;
  const double n = static_cast<double>(xy.size());
  const double den = n * sxx - sx * sx;
  if (std::abs(den) < 1e-14) {
    c.a = sy / n - sx / n;
  } else {
    c.b = (n * sxy - sx * sy) / den;
    c.a = (sy - c.b * sx) / n;
  }
  double ss = 0;
  for (auto [x, y] : xy) ss += std::pow(y - c.a - c.b * x, 2);
  c.scatter = std::sqrt(ss / std::max(1.0, n - 2.0));
  return c;
}

}  // namespace granrheo::apps
