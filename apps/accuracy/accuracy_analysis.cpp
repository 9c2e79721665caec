#include "apps/accuracy/accuracy_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>

#include "apps/common/output_file.hpp"
#include "core/errors.hpp"
#include "rheometer/steady_state.hpp"

namespace granrheo::apps {

const std::vector<Observable>& accuracy_observables() {
  static const std::vector<Observable> list = {
      {"mu", "mu"}, {"volume_fraction", "phi"}, {"pressure_rescaled", "P/(rho d^2 gdot^2)"}};
  return list;
}

namespace {

double attribute(const rheometer::RunRecord& r, const char* name) {
  const auto it = r.numeric_attributes.find(name);
  return it != r.numeric_attributes.end() ? it->second : NAN;
}

rheometer::MeasuredValue measured(const std::vector<rheometer::SteadyValue>& values, const char* name, double cpu) {
  for (const auto& v : values)
    if (v.name == name) return {v.mean, v.error, cpu};
  return {NAN, NAN, cpu};
}

/// The strain knob: the averages over the first `s` strain units after the transient, each
/// costing its share of the run (compression and setup, then shear steps in proportion).
std::vector<KnobRow> prefix_rows(const KnobPlan& plan, const rheometer::RunRecord& r, double est_cpu, double est_wall) {
  const rheometer::Scene scene = rheometer::parse_scene(r.scene_toml, "the strain knob's run");
  const rheometer::SampleSeries series = rheometer::SampleSeries::from_table(r.series);
  const rheometer::SteadyInputs in{scene.grains.diameter, scene.grains.density,
                                   scene.run.central_exclusion_d * scene.grains.diameter};
  const double total = scene.run.strain, steps = attribute(r, "steps");
  const double compression = attribute(r, "compression_steps");
  const double fixed = std::isfinite(compression) ? compression / steps : 0.0;  // share of the steps
  std::vector<KnobRow> rows;
  for (const auto& p : plan.points) {
    const double end_strain = plan.transient_strain + p.value;
    std::size_t n = 0;
    while (n < series.size() && series.strain[n] <= end_strain * (1.0 + 1e-9)) ++n;
    const rheometer::SampleSeries part = series.prefix(n);
    const std::size_t first = rheometer::steady_start(part, plan.transient_strain);
    if (n < first + 16) throw InputError("--knob strain: fewer than 16 samples in an averaging strain of " +
                                         std::to_string(p.value) + ": allowed larger --values or a smaller run.sample_strain");
    const auto steady = rheometer::analyse_steady_state(part, first, in);
    const double share = fixed + (1.0 - fixed) * end_strain / total;
    KnobRow row;
    row.value = p.value;
    row.cpu_seconds = share * attribute(r, "cpu_seconds");
    row.wall_seconds = share * attribute(r, "wall_seconds");
    row.estimated_cpu = share * est_cpu, row.estimated_wall = share * est_wall;
    for (const auto& o : accuracy_observables()) row.values.push_back(measured(steady.values, o.name, row.cpu_seconds));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

std::vector<KnobRow> knob_rows(const KnobPlan& plan, const std::vector<std::optional<rheometer::RunRecord>>& records,
                               const std::vector<double>& estimated_cpu, const std::vector<double>& estimated_wall) {
  std::vector<KnobRow> rows;
  std::size_t reference = 0;
  if (plan.knob == Knob::strain) {
    if (!records.back()) return rows;
    rows = prefix_rows(plan, *records.back(), estimated_cpu.back(), estimated_wall.back());
    reference = rows.size() - 1;
  } else {
    for (std::size_t k = 0; k < plan.points.size(); ++k) {
      if (!records[k]) continue;
      if (k == plan.reference) reference = rows.size();
      const auto& r = *records[k];
      KnobRow row;
      row.value = plan.points[k].value;
      row.rigid = plan.points[k].rigid;
      row.cpu_seconds = attribute(r, "cpu_seconds");
      row.wall_seconds = attribute(r, "wall_seconds");
      row.estimated_cpu = estimated_cpu[k], row.estimated_wall = estimated_wall[k];
      for (const auto& o : accuracy_observables()) row.values.push_back(measured(r.results, o.name, row.cpu_seconds));
      rows.push_back(row);
    }
    if (!records[plan.reference]) rows.clear();  // no reference, no errors
  }
  if (!rows.empty()) rows[reference].reference = true;
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t o = 0; o < accuracy_observables().size(); ++o)
      rows[k].errors.push_back(rheometer::relative_error(rows[k].values[o], rows[reference].values[o], k == reference));
  return rows;
}

double fit_variable(Knob k, double value) {
  switch (k) {
    case Knob::stiffness: return 1.0 / value;
    case Knob::cell: return 1.0 / value;
    default: return value;
  }
}

std::vector<ObservableFront> knob_fronts(const KnobPlan& plan, const std::vector<KnobRow>& rows) {
  std::vector<ObservableFront> fronts;
  for (std::size_t o = 0; o < accuracy_observables().size(); ++o) {
    ObservableFront f;
    f.observable = accuracy_observables()[o].name;
    std::vector<double> x, y, s, cost, total;
    for (const auto& r : rows) {
      const auto& e = r.errors[o];
      cost.push_back(r.cpu_seconds);
      if (plan.knob == Knob::strain) {
        x.push_back(r.value), y.push_back(e.statistical), s.push_back(0.0);
        total.push_back(e.statistical);
        continue;
      }
      total.push_back(std::hypot(e.upper_bound(), e.statistical));
      if (r.rigid) continue;  // the rigid engine is another model, not a point of the law
      if (e.systematic_error > 0.0) f.largest_upper_bound = std::max(f.largest_upper_bound, e.upper_bound());
      if (e.resolved()) {
        ++f.resolved;
        x.push_back(fit_variable(plan.knob, r.value)), y.push_back(std::abs(e.systematic)), s.push_back(e.systematic_error);
      }
    }
    if (plan.knob == Knob::strain && x.size() >= 2) {
      try {
        f.free_exponent = rheometer::fit_power_law(x, y).exponent;
      } catch (const InputError&) {
      }
      const double longest = *std::max_element(x.begin(), x.end());
      std::vector<double> a;
      for (std::size_t k = 0; k < x.size(); ++k)
        if (x[k] >= longest / 8.0 && y[k] > 0.0) a.push_back(y[k] * std::sqrt(x[k]));
      std::sort(a.begin(), a.end());
      if (!a.empty()) f.law = rheometer::PowerLaw{a[a.size() / 2], -0.5, 0.0, a.size()};
    } else if (x.size() >= 2 && plan.knob != Knob::skin) {
      try {
        // A law only where one describes the points: with three or more, an exponent known
        // to a quarter of its value (a breakdown at one end, e.g. dt = 0.3 t_R, is no law).
        const rheometer::PowerLaw law = rheometer::fit_power_law(x, y, s);
        if (law.points == 2 || law.exponent_error < 0.25 * std::abs(law.exponent)) f.law = law;
      } catch (const InputError&) {
      }
    }
    f.pareto = rheometer::pareto_front(cost, total);
    fronts.push_back(f);
  }
  return fronts;
}

void write_knob_csv(const std::string& path, const KnobPlan& plan, const std::vector<KnobRow>& rows) {
  write_atomically(path, [&](std::ostream& out) {
    out << "# granrheo accuracy --knob " << knob_name(plan.knob) << ": " << plan.question << "\n";
    out << "# value: " << plan.axis << "; errors relative to the reference row (reference=1);"
        << " systematic = (x - x_ref)/|x_ref| with its standard error; statistical = the run's own"
        << " standard error / |x|; upper = |systematic| + 2 systematic_error\n";
    out << "value,rigid,reference,cpu_seconds,wall_seconds,estimated_cpu_seconds,estimated_wall_seconds";
    for (const auto& o : accuracy_observables())
      for (const char* c : {"", "_error", "_systematic", "_systematic_error", "_statistical", "_upper"})
        out << "," << o.name << c;
    out << "\n" << std::setprecision(8);
    for (const auto& r : rows) {
      if (std::isinf(r.value)) out << "inf";
      else out << r.value;
      out << "," << r.rigid << "," << r.reference << "," << r.cpu_seconds << "," << r.wall_seconds << "," << r.estimated_cpu
          << "," << r.estimated_wall;
      for (std::size_t o = 0; o < r.values.size(); ++o) {
        const auto& v = r.values[o];
        const auto& e = r.errors[o];
        out << "," << v.mean << "," << v.error << "," << e.systematic << "," << e.systematic_error << ","
            << e.statistical << "," << e.upper_bound();
      }
      out << "\n";
    }
  });
}

}  // namespace granrheo::apps
