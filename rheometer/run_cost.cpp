#include "rheometer/run_cost.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <toml++/toml.h>

#include "core/errors.hpp"
#include "core/toml_reader.hpp"
#include "rheometer/engine_choice.hpp"
#include "rheometer/shear_run.hpp"
#include "rheometer/target_error.hpp"

namespace granrheo::rheometer {

RunWork run_work(const Scene& s, bool chained) {
  RunWork w;
  const EngineKind kind = choose_engine(s).kind;
  w.rigid = kind == EngineKind::rigid;
  w.contact_dynamics = kind == EngineKind::contact_dynamics;
  const double d = s.grains.diameter;
  const bool volume = s.drive.mode == DriveMode::volume;
  const double phi = volume ? s.drive.volume_fraction : s.cell.packing_fraction;
  const double p = s.grains.polydispersity;
  const double grain_volume = M_PI / 6.0 * (1.0 + p * p);  // [d^3] <(1 + p u)^3>, u uniform in [-1, 1]
  const double area = s.cell.lx_d * s.cell.ly_d;            // [d^2]
  w.free_grains = phi * area * s.cell.height_d / grain_volume;
  // Plates: a slab of the packing each, and the square lattice closing its outer face.
  const double plate_grains =
      s.cell.lees_edwards ? 0.0 : 2.0 * (phi * area * s.cell.plate_thickness_d / grain_volume + area);
  w.grains = w.rigid ? w.free_grains : w.free_grains + plate_grains;
  w.time_step = w.contact_dynamics ? s.time.cd_strain_per_step / imposed_shear_rate(s, s.cell.height_d * d)
                                   : scene_time_step(s);
  w.shear_rate = imposed_shear_rate(s, s.cell.height_d * d);
  w.transient_strain = s.run.transient_strain >= 0.0 ? s.run.transient_strain : std::min(1.0, 0.5 * s.run.strain);
  w.strain = expected_stop_strain(s, w.transient_strain);
  // The rigid engine's work is counted in collisions, contact dynamics' in grains and strain
  // (estimate_cost).
  if (w.rigid || w.contact_dynamics) return w;
  const double shear_steps = w.strain / (w.shear_rate * w.time_step);
  w.transient_steps = shear_steps * w.transient_strain / w.strain;
  w.averaging_steps = shear_steps - w.transient_steps;
  if (!volume && !chained && s.run.start_from.empty()) {
    // The plate settles in (0.45 h/d + 2.5) d sqrt(rho/P) of simulated time (measured 2,500
    // steps on the quick cell and 3,500 on the paper cell at E = 1e7 Pa), in windows of 500.
    const double settle = (0.45 * s.cell.height_d + 2.5) * d * std::sqrt(s.grains.density / s.drive.pressure);
    w.compression_steps = 500.0 * std::ceil(settle / w.time_step / 500.0);
  }
  return w;
}

ThroughputCalibration default_calibration() {
  // `granrheo bench --calibrate` on the development machine (2026-12-17, 15:50 UTC).
  ThroughputCalibration c;
  c.machine = "built-in: the development machine (Intel Xeon VM, 2 cores)";
  c.date = "2026-12-17";
  c.code_version = "built-in";
  c.measured = false;
  c.soft = {{.threads = 1, .grains_small = 1590, .ns_small = 47.2, .grains_large = 10640, .ns_large = 57.9,
             .cpu_per_wall = 1.0},
            {.threads = 2, .grains_small = 1590, .ns_small = 37.7, .grains_large = 10640, .ns_large = 32.8,
             .cpu_per_wall = 1.99}};
  c.law_factor = {{"none", 0.88}, {"coulomb", 1.0}, {"tanh", 1.08}, {"step", 0.99}};
  c.setup_ns_per_grain = 1.0;
  c.rigid_factor = 0.97;
  c.volume_factor = 0.99;
  c.rebuild_sensitivity = 6.0;
  return c;
}

std::string calibration_path() {
  if (const char* f = std::getenv("GRANRHEO_CALIBRATION"); f && *f) return f;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return std::string(x) + "/granrheo/calibration.toml";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.config/granrheo/calibration.toml";
}

namespace {

// The file's values, read with the scene files' reader (core/toml_reader.hpp).
ThroughputCalibration read_calibration(const toml::table& t, const std::string& src) {
  const core::Context ctx(src);
  const core::Reader top(ctx, &t, "");
  const auto positive = [](const core::Reader& r, std::string_view key) {
    if (!r.has(key)) r.fail(key, r.key(key) + " is missing: allowed a number > 0");
    return r.number(key, 0.0, core::Range::gt(0));
  };
  ThroughputCalibration c;
  c.measured = true;
  c.machine = top.string("machine").value_or("");
  c.date = top.string("date").value_or("");
  c.code_version = top.string("code_version").value_or("");
  const auto* soft = t["soft"].as_array();
  if (!soft || soft->empty()) top.fail("soft", "soft is missing: allowed an array of tables, one per thread count");
  for (std::size_t k = 0; k < soft->size(); ++k) {
    const std::string where = "soft[" + std::to_string(k) + "]";
    const auto* row = (*soft)[k].as_table();
    if (!row) top.fail("soft", where + " is not a table: allowed a table of threads, grains_small, ns_small, "
                                       "grains_large, ns_large, cpu_per_wall");
    const core::Reader r(ctx, row, where);
    ThroughputPoint p;
    p.threads = static_cast<int>(positive(r, "threads"));
    p.grains_small = positive(r, "grains_small");
    p.ns_small = positive(r, "ns_small");
    p.grains_large = positive(r, "grains_large");
    p.ns_large = positive(r, "ns_large");
    p.cpu_per_wall = positive(r, "cpu_per_wall");
    if (p.grains_large <= p.grains_small)
      r.fail({"grains_large", "grains_small"}, r.key("grains_large") + " must exceed " + r.key("grains_small"));
    c.soft.push_back(p);
  }
  std::sort(c.soft.begin(), c.soft.end(), [](const auto& a, const auto& b) { return a.threads < b.threads; });
  const core::Reader laws = top.table("law_factor");
  if (const auto* table = t["law_factor"].as_table())
    for (const auto& [name, node] : *table) {
      (void)node;
      c.law_factor[std::string(name.str())] = positive(laws, name.str());
    }
  c.law_factor["coulomb"] = 1.0;
  c.setup_ns_per_grain = positive(top, "setup_ns_per_grain");
  c.rigid_factor = positive(top, "rigid_factor");
  if (top.has("cd_factor")) c.cd_factor = positive(top, "cd_factor");
  if (top.has("cd_speedup")) c.cd_speedup = positive(top, "cd_speedup");
  c.volume_factor = positive(top, "volume_factor");
  if (!top.has("rebuild_sensitivity")) top.fail("rebuild_sensitivity", "rebuild_sensitivity is missing: allowed a number");
  c.rebuild_sensitivity = top.number("rebuild_sensitivity", 0.0, core::Range::finite());
  return c;
}

}  // namespace

ThroughputCalibration parse_calibration(std::string_view text, std::string_view source) {
  const std::string src(source);
  toml::table t;
  try {
    t = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw InputError(src + ": not a calibration file (" + std::string(e.description()) +
                     "); rerun granrheo bench --calibrate");
  }
  try {
    return read_calibration(t, src);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (rerun granrheo bench --calibrate)");
  }
}

ThroughputCalibration load_calibration(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return default_calibration();
  std::ifstream in(path);
  if (!in) throw InputError(path + ": the calibration file cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parse_calibration(text.str(), path);
}

std::string calibration_to_toml(const ThroughputCalibration& c) {
  std::ostringstream o;
  o << std::setprecision(6);
  o << "# Throughput of granrheo on this machine, written by `granrheo bench --calibrate`;\n"
       "# `granrheo run SCENE --estimate` and every run and sweep read it (docs/accuracy.md).\n"
       "# Rerun the calibration after an upgrade of the machine or of granrheo.\n";
  o << "machine = " << toml::value<std::string>(c.machine) << "\n";
  o << "date = " << toml::value<std::string>(c.date) << "\n";
  o << "code_version = " << toml::value<std::string>(c.code_version) << "\n";
  o << "setup_ns_per_grain = " << c.setup_ns_per_grain << "  # [ns] packing, plates, lists\n";
  o << "rigid_factor = " << c.rigid_factor << "  # [-] rigid CPU / the development machine's model\n";
  o << "cd_factor = " << c.cd_factor << "  # [-] contact-dynamics CPU / the development machine's model\n";
  o << "cd_speedup = " << c.cd_speedup << "  # [-] contact dynamics' wall-time speedup on all threads\n";
  o << "volume_factor = " << c.volume_factor << "  # [-] imposed volume / imposed pressure, same rate\n";
  o << "rebuild_sensitivity = " << c.rebuild_sensitivity
    << "  # [-] relative cost per unit of gamma_dot h dt / skin (list rebuilds)\n\n";
  o << "# [ns] wall time per particle-step of the shear stage (Coulomb grains, I = 0.1)\n";
  for (const auto& p : c.soft)
    o << "[[soft]]\nthreads = " << p.threads << "\ngrains_small = " << p.grains_small
      << "\nns_small = " << p.ns_small << "\ngrains_large = " << p.grains_large << "\nns_large = " << p.ns_large
      << "\ncpu_per_wall = " << p.cpu_per_wall << "\n\n";
  o << "[law_factor]  # [-] cost of each friction law / cost of coulomb\n";
  for (const auto& [name, f] : c.law_factor) o << name << " = " << f << "\n";
  return o.str();
}

namespace {

/// The calibrated thread count closest from below (else the smallest).
const ThroughputPoint& calibrated_point(const ThroughputCalibration& c, int threads) {
  if (c.soft.empty()) throw InputError("calibration: no soft-engine throughput (rerun granrheo bench --calibrate)");
  const ThroughputPoint* p = &c.soft.front();
  for (const auto& q : c.soft)
    if (q.threads <= threads) p = &q;
  return *p;
}

}  // namespace

double soft_ns_per_particle_step(const ThroughputCalibration& c, double grains, int threads) {
  const ThroughputPoint& p = calibrated_point(c, threads);
  // Linear in 1/N between the two cells (per-step costs of the servo, plates and sampling are
  // spread over N grains, caches fill as N grows); beyond the large cell the cost per
  // particle-step stays flat (measured 50 ns from 1e4 to 1e5 grains, docs/numerics.md); below
  // the small one it grows as 1/N where it grew between the cells, else it stays flat.
  const double b = (p.ns_small - p.ns_large) / (1.0 / p.grains_small - 1.0 / p.grains_large);
  const double a = p.ns_large - b / p.grains_large;
  double ns = a + b / grains;
  if (grains >= p.grains_large) ns = p.ns_large;
  else if (grains < p.grains_small && b <= 0.0) ns = p.ns_small;
  // More threads than calibrated scale with that count's parallel efficiency.
  if (threads > p.threads) ns *= static_cast<double>(p.threads) / threads;
  return std::max(ns, 1e-3);
}

double affine_displacement_number(const RunWork& w, const Scene& s) {
  return w.shear_rate * s.cell.height_d * s.grains.diameter * w.time_step / (s.time.skin_d * s.grains.diameter);
}

double calibration_displacement_number(const Scene& scene) {
  static const double per_height = [] {  // [1/m] gamma_dot dt / skin of the calibration's drive
    const Scene s = parse_scene("preset = \"quick\"\n", "calibration");
    return affine_displacement_number(run_work(s), s) / (s.cell.height_d * s.grains.diameter);
  }();
  return per_height * scene.cell.height_d * scene.grains.diameter;
}

int scene_threads(const Scene& s) { return s.threads > 0 ? s.threads : omp_get_num_procs(); }

CostEstimate estimate_cost(const Scene& s, const ThroughputCalibration& c, bool chained) {
  CostEstimate e;
  e.work = run_work(s, chained);
  e.threads = e.work.rigid ? 1 : scene_threads(s);
  e.basis = c.measured ? "calibrated on " + c.machine + " (" + c.date + ")"
                       : "uncalibrated (" + c.machine + "; run granrheo bench --calibrate for this machine)";
  if (s.run.target_relative_error > 0.0) {
    std::ostringstream note;
    note << "run.target_relative_error = " << s.run.target_relative_error << ": priced to the expected stop at strain "
         << e.work.strain << " of run.strain = " << s.run.strain << " (error laws of the paper cell, docs/accuracy.md)";
    e.notes.push_back(note.str());
  }
  if (e.work.contact_dynamics) {
    // Its CPU per free grain and unit strain (the model auto uses), scaled by this machine's
    // factor; the wall time by its measured speedup.
    e.cpu_seconds = contact_dynamics_per_grain_strain(s) * c.cd_factor * e.work.free_grains * e.work.strain +
                    1e-9 * c.setup_ns_per_grain * e.work.free_grains;
    e.wall_seconds = e.threads > 1 ? e.cpu_seconds / c.cd_speedup : e.cpu_seconds;
    if (s.drive.mode == DriveMode::pressure) e.notes.push_back("contact dynamics' settling under the plate is not priced");
    return e;
  }
  if (e.work.rigid) {
    // The event-driven engine runs on one thread; its CPU per free grain and unit strain is
    // the measured model auto uses, scaled by this machine's factor.
    e.cpu_seconds = rigid_cost_model(s).rigid_per_grain_strain * c.rigid_factor * e.work.free_grains * e.work.strain +
                    1e-9 * c.setup_ns_per_grain * e.work.free_grains;
    e.wall_seconds = e.cpu_seconds;
    return e;
  }
  // The friction law's cost relative to Coulomb: calibrated, or that of the law its registry
  // row names (said in the estimate); a speed law's own cost (a sqrt and two gathers per
  // contact pack) is not calibrated.
  const contact::FrictionLawRow& row = contact::friction_law(s.friction.law);
  auto law = c.law_factor.find(s.friction.law);
  if (law == c.law_factor.end()) {
    law = c.law_factor.find(std::string(row.cost_like));
    e.notes.push_back("friction.law = \"" + s.friction.law + "\" priced as " + std::string(row.cost_like) +
                      " (not in the calibration)");
  }
  if (s.friction.speed.active())
    e.notes.push_back("the speed law's own cost is not calibrated (priced as its force law alone)");
  const double law_factor = law != c.law_factor.end() ? law->second : 1.0;
  // From the calibration's state (imposed P, I = 0.1) to the scene's: the drive, and the
  // list rebuilds as the top grains move faster or slower per step relative to the skin.
  // The sensitivity was measured at imposed volume, where a slower shear rebuilds less. Under
  // an imposed pressure a slower shear than the calibration's was measured to cost as much
  // per step (the paper fig4 preset, medians per rate: 41-55 ns per particle-step at
  // I = 0.005-0.05 against 43 at I = 0.1; docs/figures.md), the servoed plate and the grains'
  // elastic vibrations, not the shear, setting how often the lists are rebuilt there, presumably.
  const double drive = s.drive.mode == DriveMode::volume ? c.volume_factor : 1.0;
  const double faster = affine_displacement_number(e.work, s) - calibration_displacement_number(s);
  const double rebuilds = s.drive.mode == DriveMode::pressure && faster < 0.0
                              ? 1.0
                              : std::max(0.3, 1.0 + c.rebuild_sensitivity * faster);
  e.ns_per_particle_step = soft_ns_per_particle_step(c, e.work.grains, e.threads) * law_factor * drive * rebuilds;
  // The calibration's flow is dense (imposed P, I = 0.1); a volume-imposed flow may settle on
  // a sparse branch with far fewer contacts (two fig3 paper points at the same phi: 1.36 and
  // 4.0 per grain, 0.57 and 0.93 of their prices; docs/figures.md).
  if (s.drive.mode == DriveMode::volume)
    e.notes.push_back("imposed volume: priced at the calibration's contacts per grain; a flow that settles in a "
                      "sparse low-pressure state runs faster (0.57 of its price measured at 1.36 contacts per grain)");
  e.wall_seconds = 1e-9 * (e.ns_per_particle_step * e.work.particle_steps() + c.setup_ns_per_grain * e.work.grains);
  const ThroughputPoint& p = calibrated_point(c, e.threads);
  const double cpu_per_wall = p.cpu_per_wall * (e.threads > p.threads ? double(e.threads) / p.threads : 1.0);
  e.cpu_seconds = e.wall_seconds * cpu_per_wall;
  return e;
}

std::string estimate_line(double particle_steps, double wall_seconds, double cpu_seconds) {
  std::ostringstream o;
  o << std::setprecision(4) << "estimate: particle_steps=" << particle_steps << " wall_s=" << wall_seconds
    << " cpu_s=" << cpu_seconds;
  return o.str();
}

std::string describe_estimate(const CostEstimate& e) {
  std::ostringstream o;
  o << std::setprecision(3);
  const RunWork& w = e.work;
  if (w.rigid) {
    o << "cost estimate (rigid engine, one thread): " << w.free_grains << " grains over strain " << w.strain
      << ": CPU " << e.cpu_seconds << " s; " << e.basis << "\n";
    for (const auto& note : e.notes) o << "  (" << note << ")\n";
    return o.str();
  }
  if (w.contact_dynamics) {
    o << "cost estimate (contact dynamics, " << e.threads << " thread(s)): " << w.free_grains << " grains over strain "
      << w.strain << " in steps of " << w.time_step << " s: wall " << e.wall_seconds << " s, CPU " << e.cpu_seconds
      << " s; " << e.basis << "\n";
    for (const auto& note : e.notes) o << "  (" << note << ")\n";
    return o.str();
  }
  o << "cost estimate: " << w.grains << " grains x " << w.steps() << " steps = " << w.particle_steps()
    << " particle-steps (compression " << w.grains * w.compression_steps << ", transient "
    << w.grains * w.transient_steps << " to strain " << w.transient_strain << ", averaging "
    << w.grains * w.averaging_steps << "), dt = " << w.time_step << " s, " << e.threads << " thread(s) at "
    << e.ns_per_particle_step << " ns per particle-step: wall " << e.wall_seconds << " s, CPU " << e.cpu_seconds
    << " s; " << e.basis << "\n";
  for (const auto& note : e.notes) o << "  (" << note << ")\n";
  return o.str();
}

}  // namespace granrheo::rheometer
