// What every run hands over at its end, whatever its engine: the steady-state analysis and
// the run record, the final state as a snapshot, the plates' bounds check, the cost attributes.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

#include "core/errors.hpp"
#include "rheometer/sample_series.hpp"
#include "rheometer/shear_run.hpp"
#include "rheometer/steady_state.hpp"
#include "granrheo_version.hpp"  // GRANRHEO_VERSION, generated at build time (cmake/version.cmake)

namespace granrheo::rheometer {

using core::Vec3;

const SteadyValue& RunOutcome::result(const std::string& name) const {
  return find_value(record.results, name);
}

double process_cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

Snapshot grain_snapshot(const core::Particles& p, const ShearCell& cell, double time, double strain,
                        bool with_spin) {
  Snapshot snap;
  snap.time = time;
  snap.strain = strain;
  const auto row = [](const Vec3& v) { return std::array<double, 3>{v.x, v.y, v.z}; };
  for (std::size_t i = 0; i < p.size(); ++i) {
    snap.position.push_back(row(p.position[i]));
    snap.velocity.push_back(row(p.velocity[i]));
    if (with_spin) snap.angular_velocity.push_back(row(p.angular_velocity[i]));
    snap.radius.push_back(p.radius[i]);
    snap.id.push_back(p.id[i]);
    snap.body.push_back(static_cast<std::uint8_t>(cell.body_of(p.id[i])));
  }
  return snap;
}

void check_grains_between_plates(const core::Particles& p, const ShearCell& cell, double top_plane) {
  const double margin = cell.plate_thickness + cell.diameter;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.frozen[i]) continue;
    const double z = p.position[i].z;
    if (z < cell.bottom_plane - margin || z > top_plane + margin) {
      std::ostringstream msg;
      msg << "grain " << p.id[i] << " escaped through a plate (z = " << z / cell.diameter
          << " d, plates' inner planes at " << cell.bottom_plane / cell.diameter << " d and "
          << top_plane / cell.diameter << " d); use thicker plates (cell.plate_thickness_d)";
      throw SimulationError(msg.str());
    }
  }
}

RunOutcome steady_outcome(SteadyInputsOfRun in) {
  const Scene& scene = in.scene;
  const ShearCell& cell = in.cell;
  const SampleSeries& series = in.series;
  RunOutcome out;
  const std::size_t first = series.size() > 0 ? steady_start(series, scene.run.transient_strain) : 0;
  const bool analysable = series.size() >= first + 16;
  if (!analysable && !in.partial) {
    std::ostringstream msg;
    msg << "only " << series.size() - std::min(first, series.size())
        << " steady samples after the transient; raise run.strain or lower run.sample_strain";
    throw InputError(scene.source + ": run.strain = " + std::to_string(scene.run.strain) + ": " + msg.str());
  }
  const SteadyInputs inputs{cell.diameter, scene.grains.density, scene.run.central_exclusion_d * cell.diameter};
  const SteadyState st = analysable ? analyse_steady_state(series, first, inputs) : SteadyState{};
  RunRecord& r = out.record;
  r.results = st.values;
  r.profile = st.profile;
  r.series = series.table();
  r.snapshots = std::move(in.snapshots);
  r.has_final_state = true;
  r.final_state = std::move(in.final_state);
  r.final_top_plane = in.top_plane;
  r.scene_toml = scene_to_toml(scene);
  r.code_version = GRANRHEO_VERSION;
  r.seed = scene.seed;
  r.box_lo = {cell.box.lo().x, cell.box.lo().y, cell.box.lo().z};
  r.box_hi = {cell.box.hi().x, cell.box.hi().y, cell.box.hi().z};
  r.text_attributes["friction_law"] = scene.friction.law;
  r.text_attributes["drive_mode"] = scene.drive.mode == DriveMode::pressure ? "pressure" : "volume";
  r.text_attributes["stop_reason"] = in.stop_reason;
  auto& a = r.numeric_attributes;
  a["lx"] = cell.box.length(0);
  a["ly"] = cell.box.length(1);
  a["top_velocity"] = in.top_velocity;
  a["grains_free"] = cell.free_count;
  a["grains_bottom_plate"] = cell.bottom_count;
  a["grains_top_plate"] = cell.top_count;
  a["diameter"] = cell.diameter;
  a["density"] = scene.grains.density;
  r.text_attributes["status"] = in.partial ? "interrupted" : "complete";
  out.stop_reason = in.stop_reason;
  if (!analysable) {
    out.warnings.push_back("only " + std::to_string(series.size() - std::min(first, series.size())) +
                           " steady samples so far: no steady values");
    return out;
  }
  // Momentum balance: in steady state the two plates carry the same shear stress.
  const SteadyValue& imbalance = find_value(st.values, "shear_stress_imbalance");
  const SteadyValue& tau = find_value(st.values, "shear_stress");
  if (std::abs(imbalance.mean) > 3.0 * imbalance.error + 0.02 * std::abs(tau.mean))
    out.warnings.push_back("the plates' shear stresses differ by " +
                           std::to_string(imbalance.mean / tau.mean * 100.0) +
                           "% (more than 3 standard errors): the run may not be steady");
  return out;
}

void add_cost_attributes(RunOutcome& out) {
  auto& a = out.record.numeric_attributes;
  const RunCost& c = out.cost;
  a["wall_seconds"] = c.wall_seconds;
  a["cpu_seconds"] = c.cpu_seconds;
  a["steps"] = static_cast<double>(c.steps);
  a["particle_steps_per_second"] = c.particle_steps_per_second;
  if (c.event_driven) a["collisions_per_second"] = c.events_per_second;
  if (c.contact_updates > 0) a["contact_updates_per_second"] = c.contact_updates_per_second;
}

}  // namespace granrheo::rheometer
