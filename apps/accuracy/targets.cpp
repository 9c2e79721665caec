#include "apps/accuracy/targets.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "rheometer/error_model.hpp"
#include "rheometer/run_cost.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {

namespace {

namespace fs = std::filesystem;

/// The observables a target applies to: mu and the central phi.
const std::vector<std::string>& target_observables() {
  static const std::vector<std::string> names = {"mu", "volume_fraction"};
  return names;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

std::optional<KnobTable> read_table(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  KnobTable t;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) {
      try {
        row[header[k]] = cells[k] == "inf" ? INFINITY : std::stod(cells[k]);
      } catch (const std::exception&) {
        throw InputError(path + ": " + header[k] + " = \"" + cells[k] + "\" is not a number (a damaged front; rerun granrheo accuracy)");
      }
    }
    auto need = [&](const std::string& key) {
      const auto it = row.find(key);
      if (it == row.end()) throw InputError(path + ": no column " + key + " (not a front of granrheo accuracy)");
      return it->second;
    };
    if (need("rigid") != 0.0) continue;  // another model, not a setting of the soft engine
    t.values.push_back(need("value"));
    t.cpu.push_back(need("cpu_seconds"));
    std::vector<double> up, st;
    for (const auto& o : target_observables()) {
      // The reference's own error is not measured: it is bounded by what its noise hides,
      // twice its statistical error (not zero, which would make it free of bias).
      up.push_back(need("reference") != 0.0 ? 2.0 * need(o + "_statistical") : need(o + "_upper"));
      st.push_back(need(o + "_statistical"));
    }
    t.upper.push_back(up);
    t.statistical.push_back(st);
  }
  if (t.values.size() < 2) throw InputError(path + ": fewer than two rows (not a complete front; rerun granrheo accuracy)");
  return t;
}

/// The 95% bound of the systematic error of observable `o` at `v`: linear in log v between
/// the measured values, the nearest measured value outside them.
double bound_at(const KnobTable& t, double v, std::size_t o) {
  std::vector<std::size_t> order(t.values.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return t.values[a] < t.values[b]; });
  if (v <= t.values[order.front()]) return t.upper[order.front()][o];
  if (v >= t.values[order.back()]) return t.upper[order.back()][o];
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const double a = t.values[order[k]], b = t.values[order[k + 1]];
    if (v <= b) {
      const double w = std::log(v / a) / std::log(b / a);
      return (1.0 - w) * t.upper[order[k]][o] + w * t.upper[order[k + 1]][o];
    }
  }
  return t.upper[order.back()][o];
}

/// [d] the side of the cube of the scene's cell volume.
double cell_size_d(const rheometer::Scene& s) { return std::cbrt(s.cell.lx_d * s.cell.ly_d * s.cell.height_d); }

double central_volume_d3(const rheometer::Scene& s) {
  return s.cell.lx_d * s.cell.ly_d * std::max(s.cell.height_d - 2.0 * s.run.central_exclusion_d, 1.0);
}

double scene_dt_fraction(const rheometer::Scene& s) {
  if (s.time.time_step <= 0.0) return s.time.dt_fraction;
  const contact::Material m = rheometer::scene_material(s);
  return s.time.time_step / m.rayleigh_time(0.5 * s.grains.diameter * (1.0 - s.grains.polydispersity));
}

double scene_transient(const rheometer::Scene& s, const Fronts& f) {
  return s.run.transient_strain >= 0.0 ? s.run.transient_strain : f.strain_transient;
}

struct StatisticalModel {
  std::vector<rheometer::PowerLaw> law;  ///< per target observable, on the fronts' cell
  double floor_strain = 0.0;             ///< shortest measured averaging strain
};

StatisticalModel statistical_model(const Fronts& f) {
  StatisticalModel m;
  const KnobTable& t = *f.strain;
  m.floor_strain = *std::min_element(t.values.begin(), t.values.end());
  // The error falls as strain^(-1/2); its prefactor from the averages over at least 1/8 of the
  // longest (shorter block averages underestimate their error), as `granrheo accuracy` fits it.
  const double longest = *std::max_element(t.values.begin(), t.values.end());
  for (std::size_t o = 0; o < target_observables().size(); ++o) {
    std::vector<double> a;
    for (std::size_t k = 0; k < t.values.size(); ++k)
      if (t.values[k] >= longest / 8.0 && t.statistical[k][o] > 0.0) a.push_back(t.statistical[k][o] * std::sqrt(t.values[k]));
    if (a.empty()) throw InputError(f.folder + "/accuracy_strain.csv: no statistical errors to fit");
    std::sort(a.begin(), a.end());
    m.law.push_back(rheometer::PowerLaw{a[a.size() / 2], -0.5, 0.0, a.size()});
  }
  return m;
}

/// The errors and cost of one setting, its averaging strain given.
Setting evaluate(const rheometer::Scene& scene, const Fronts& f, const StatisticalModel& stat, double dt, double cell,
                 double strain, double skin, const rheometer::ThroughputCalibration& cal) {
  Setting s{dt, cell, strain, skin, {}, {}, {}, 0.0, 0.0};
  rheometer::Scene x = scene;
  x.time.dt_fraction = dt, x.time.time_step = 0.0, x.time.skin_d = skin;
  const double scale = cell / cell_size_d(scene);
  x.cell.lx_d *= scale, x.cell.ly_d *= scale, x.cell.height_d *= scale;
  x.run.strain = scene_transient(scene, f) + strain;
  // mu from the plates' stresses, phi from the central region (Fronts).
  const std::vector<double> size_factor = {std::sqrt(f.strain_cell_area_d2 / (x.cell.lx_d * x.cell.ly_d)),
                                           std::sqrt(f.strain_cell_volume_d3 / central_volume_d3(x))};
  for (std::size_t o = 0; o < target_observables().size(); ++o) {
    const double volume_factor = size_factor[o];
    const double b_dt = f.dt ? bound_at(*f.dt, dt, o) : 0.0;
    const double b_cell = f.cell ? bound_at(*f.cell, cell, o) : 0.0;
    const double sigma = stat.law[o](strain) * volume_factor;
    s.systematic.push_back(std::hypot(b_dt, b_cell));
    s.statistical.push_back(sigma);
    s.error.push_back(std::hypot(s.systematic.back(), sigma));
  }
  const auto e = rheometer::estimate_cost(x, cal);
  s.wall_seconds = e.wall_seconds, s.cpu_seconds = e.cpu_seconds;
  return s;
}

std::string pct(double x) {
  std::ostringstream s;
  s << std::setprecision(2) << 100.0 * x << "%";
  return s.str();
}

std::string setting_text(const Setting& s) {
  std::ostringstream o;
  o << std::setprecision(3) << "dt/t_R " << s.dt_fraction << ", cell " << s.cell_d << " d, averaging strain "
    << s.averaging_strain << ", skin " << s.skin_d << " d: mu +-" << pct(s.error[0]) << ", phi +-" << pct(s.error[1])
    << "; wall " << s.wall_seconds << " s, CPU " << s.cpu_seconds << " s";
  return o.str();
}

}  // namespace

Fronts load_fronts(const std::string& folder) {
  Fronts f;
  f.folder = folder;
  auto file = [&](const char* knob) { return (fs::path(folder) / (std::string("accuracy_") + knob + ".csv")).string(); };
  f.dt = read_table(file("dt"));
  f.cell = read_table(file("cell"));
  f.skin = read_table(file("skin"));
  f.strain = read_table(file("strain"));
  if (!f.strain)
    throw InputError("--fronts " + folder + ": no accuracy_strain.csv there (run granrheo accuracy SCENE --knob strain "
                     "--out " + folder + "): the statistical error cannot be predicted without it");
  const std::string base = (fs::path(folder) / "strain_base.toml").string();
  const rheometer::Scene s = rheometer::load_scene(base);
  f.strain_cell_area_d2 = s.cell.lx_d * s.cell.ly_d;
  f.strain_cell_volume_d3 = central_volume_d3(s);
  f.strain_transient = s.run.transient_strain >= 0.0 ? s.run.transient_strain : 2.0;
  return f;
}

std::string default_fronts_folder(const rheometer::Scene& scene) {
  const double size = cell_size_d(scene);
  return std::string(GRANRHEO_SOURCE_DIR) + (size >= 15.0 ? "/docs/accuracy/paper" : "/docs/accuracy/quick");
}

TargetAnswer plan_for_target(const rheometer::Scene& scene, const Fronts& f, double target) {
  TargetAnswer a;
  const auto cal = rheometer::load_calibration(rheometer::calibration_path());
  const StatisticalModel stat = statistical_model(f);
  const double own_cell = cell_size_d(scene);
  a.as_given = evaluate(scene, f, stat, scene_dt_fraction(scene), own_cell,
                        std::max(scene.run.strain - scene_transient(scene, f), 1e-3), scene.time.skin_d, cal);
  std::vector<double> dts = f.dt ? f.dt->values : std::vector<double>{scene_dt_fraction(scene)};
  std::vector<double> cells = f.cell ? f.cell->values : std::vector<double>{own_cell};
  if (f.cell && std::find(cells.begin(), cells.end(), own_cell) == cells.end()) cells.push_back(own_cell);
  double skin = scene.time.skin_d;
  if (f.skin) skin = f.skin->values[static_cast<std::size_t>(std::min_element(f.skin->cpu.begin(), f.skin->cpu.end()) - f.skin->cpu.begin())];
  if (!f.dt) a.notes.push_back("no dt front in " + f.folder + ": the time step's error is not counted");
  if (!f.cell) a.notes.push_back("no cell front in " + f.folder + ": the finite-size error is not counted, the cell is kept");
  for (double dt : dts)
    for (double cell : cells) {
      // The averaging strain that brings the total error of both observables to the target:
      // sigma(s) = sigma(1) s^p.
      const Setting unit = evaluate(scene, f, stat, dt, cell, 1.0, skin, cal);
      double strain = stat.floor_strain;
      bool feasible = true;
      for (std::size_t o = 0; o < unit.error.size(); ++o) {
        const double b = unit.systematic[o];
        if (b >= target) {
          feasible = false;
          break;
        }
        const double allowed = std::sqrt(target * target - b * b);
        strain = std::max(strain, std::pow(allowed / unit.statistical[o], 1.0 / stat.law[o].exponent));
      }
      if (!feasible) continue;
      const Setting s = evaluate(scene, f, stat, dt, cell, strain, skin, cal);
      if (!a.cheapest || s.wall_seconds < a.cheapest->wall_seconds) a.cheapest = s;
    }
  if (a.cheapest && a.cheapest->averaging_strain > 2.0 * *std::max_element(f.strain->values.begin(), f.strain->values.end()))
    a.notes.push_back("the averaging strain is beyond twice the longest measured one: its statistical error is extrapolated");
  return a;
}

std::string describe_target(const TargetAnswer& a, double target, double budget) {
  std::ostringstream o;
  o << std::setprecision(3);
  o << "target " << pct(target) << " (relative, on mu and on phi: systematic 95% bounds of dt and of the cell size and the "
       "statistical error, in quadrature):\n";
  o << "  as given: " << setting_text(a.as_given)
    << (a.as_given.error[0] <= target && a.as_given.error[1] <= target ? " (reaches the target)" : " (misses the target)")
    << "\n";
  for (const auto& n : a.notes) o << "  note: " << n << "\n";
  const bool within = a.cheapest && (budget <= 0.0 || a.cheapest->wall_seconds <= budget);
  if (!a.cheapest) {
    o << "  no measured setting reaches it: the systematic errors alone exceed the target\n";
  } else {
    o << "  cheapest: " << setting_text(*a.cheapest) << "\n";
    o << "  set with: --set time.dt_fraction=" << a.cheapest->dt_fraction << " --set time.skin_d=" << a.cheapest->skin_d
      << " --set run.strain=<transient + " << a.cheapest->averaging_strain << ">";
    o << " and a cell of " << a.cheapest->cell_d << " d\n";
    if (budget > 0.0)
      o << "  budget " << budget << " s wall: " << (within ? "enough" : "not enough") << " (needs "
        << a.cheapest->wall_seconds << " s)\n";
  }
  const Setting none{};
  const Setting& s = a.cheapest ? *a.cheapest : none;
  o << "target: reachable=" << (a.cheapest ? 1 : 0) << " within_budget=" << (within ? 1 : 0)
    << " dt_fraction=" << s.dt_fraction << " cell_d=" << s.cell_d << " strain=" << s.averaging_strain
    << " skin_d=" << s.skin_d << " wall_s=" << s.wall_seconds << " cpu_s=" << s.cpu_seconds << "\n";
  return o.str();
}

}  // namespace granrheo::apps
