#pragma once
// Error targets (docs/accuracy.md): given a relative error on mu and phi and a budget, which
// settings of the knobs reach the target most cheaply, from the fronts `granrheo accuracy`
// measured (systematic errors of dt and the cell size, the statistical error against the
// averaging strain, the cost of the skin) and this machine's cost model.
#include <optional>
#include <string>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::apps {

/// The measured fronts: the accuracy_KNOB.csv files of a folder.
struct KnobTable {
  std::vector<double> values;
  std::vector<double> cpu;                 ///< [s]
  std::vector<std::vector<double>> upper;  ///< per value, per target observable: 95% bound of |systematic|
  std::vector<std::vector<double>> statistical;  ///< per value, per target observable
};
struct Fronts {
  std::string folder;
  std::optional<KnobTable> dt, cell, strain, skin;
  /// strain front: the cell it was measured on, for scaling the statistical error to another
  /// cell: mu (plate stresses) as 1 / sqrt(plate area), phi (central region) as 1 / sqrt(central
  /// volume); measured 0.54 and 0.22 from the 10 d to the 20 d cell, against 0.50 and 0.27.
  double strain_cell_area_d2 = 0.0;
  double strain_cell_volume_d3 = 0.0;
  double strain_transient = 0.0;
};

/// Reads what exists of DIR/accuracy_{dt,cell,strain,skin}.csv; throws InputError naming a file
/// that exists but cannot be read as a front, or a folder with no strain front (the
/// statistical error cannot be predicted without it).
Fronts load_fronts(const std::string& folder);

/// The fronts shipped with granrheo (docs/accuracy/quick: the 10 d cell; docs/accuracy/paper:
/// the 20 d cell) closest in cell size to the scene.
std::string default_fronts_folder(const rheometer::Scene& scene);

/// One setting of the knobs and what it is expected to give.
struct Setting {
  double dt_fraction = 0.0, cell_d = 0.0, averaging_strain = 0.0, skin_d = 0.0;
  std::vector<double> systematic;   ///< predicted 95% bound of the systematic error of mu, phi (dt and cell)
  std::vector<double> statistical;  ///< predicted statistical error of mu, phi
  std::vector<double> error;        ///< predicted total: the two in quadrature
  double wall_seconds = 0.0, cpu_seconds = 0.0;
};

struct TargetAnswer {
  Setting as_given;                ///< the scene as it is
  std::optional<Setting> cheapest; ///< reaching the target (none: no measured setting does)
  std::vector<std::string> notes;
};

/// `target`: relative error on mu and on phi; the systematic errors (95% bounds) of dt and of the
/// cell add in quadrature to the statistical error of the averaging strain.
TargetAnswer plan_for_target(const rheometer::Scene& scene, const Fronts& fronts, double target);

/// The lines `run --estimate --target-error` prints, the last one machine-readable:
/// "target: reachable=0|1 within_budget=0|1 dt_fraction=.. cell_d=.. strain=.. skin_d=.. wall_s=.. cpu_s=..".
std::string describe_target(const TargetAnswer& a, double target, double budget_seconds);

}  // namespace granrheo::apps
