#pragma once
// From the runs of one knob to its fronts (docs/accuracy.md): each run's error against the
// most accurate one for mu, phi and P/(rho d^2 gamma_dot^2), split into systematic and
// statistical parts, against the CPU it cost; power laws fitted to them; the CSV table.
#include <optional>
#include <string>
#include <vector>

#include "apps/accuracy/knobs.hpp"
#include "rheometer/error_model.hpp"
#include "rheometer/run_file.hpp"

namespace granrheo::apps {

/// The observables whose accuracy is measured (SPEC §4): mu, the central phi, and
/// P/(rho d^2 gamma_dot^2).
struct Observable {
  const char* name;   ///< steady value in the run file
  const char* label;  ///< for tables and plots
};
const std::vector<Observable>& accuracy_observables();

/// One value of the knob: what it measured and what it cost.
struct KnobRow {
  double value = 0.0;
  bool rigid = false;
  bool reference = false;                                  ///< the most accurate row
  double cpu_seconds = 0.0, wall_seconds = 0.0;            ///< measured (the strain knob: the prefix's share)
  double estimated_cpu = 0.0, estimated_wall = 0.0;        ///< cost model, before the run
  std::vector<rheometer::MeasuredValue> values;            ///< per observable
  std::vector<rheometer::RelativeError> errors;            ///< per observable, against the reference
};

/// The rows of a knob. `records[k]` is the run of plan.points[k] (nullopt: it did not finish);
/// for the strain knob the one run is analysed on prefixes of its averaging window.
std::vector<KnobRow> knob_rows(const KnobPlan& plan, const std::vector<std::optional<rheometer::RunRecord>>& records,
                               const std::vector<double>& estimated_cpu, const std::vector<double>& estimated_wall);

/// The error model of one observable along a knob.
struct ObservableFront {
  std::string observable;
  /// systematic: |error| = A value^p over the resolved points (dt, stiffness as P/E, cell);
  /// strain: the statistical error = A strain^(-1/2), A the median of error x sqrt(strain) over
  /// the averages of at least 1/8 of the longest (shorter block averages underestimate their
  /// error). Empty when fewer than two points resolve it.
  std::optional<rheometer::PowerLaw> law;
  double free_exponent = 0.0;            ///< strain: the exponent fitted freely over all points
  std::size_t resolved = 0;              ///< points whose systematic error exceeds 2 sigma
  double largest_upper_bound = 0.0;      ///< [-] max of |sys| + 2 sigma over the non-reference points
  std::vector<std::size_t> pareto;       ///< rows on the front of total error against CPU
};
std::vector<ObservableFront> knob_fronts(const KnobPlan& plan, const std::vector<KnobRow>& rows);

/// The variable the systematic error is fitted against: the value itself, except the
/// stiffness (P / E: the error vanishes as E -> infinity) and the cell (d / L).
double fit_variable(Knob k, double value);

/// Writes DIR/accuracy_KNOB.csv (atomically): one row per value.
void write_knob_csv(const std::string& path, const KnobPlan& plan, const std::vector<KnobRow>& rows);

}  // namespace granrheo::apps
