#include "rheometer/rigid_shear_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "contact/rough_collision.hpp"
#include "core/errors.hpp"
#include "core/event_driven_engine.hpp"
#include "rheometer/checkpoint_archive.hpp"
#include "rheometer/checkpoint_file.hpp"
#include "rheometer/interrupt.hpp"
#include "rheometer/observables.hpp"
#include "rheometer/shear_cell.hpp"
#include "rheometer/steady_state.hpp"

namespace granrheo::rheometer {

using core::Vec3;

namespace {

class RigidRun {
 public:
  /// A fresh run (resume_from null: builds the cell) or one continued from a checkpoint,
  /// whose cell and grains are loaded here and the rest of the state in run().
  RigidRun(const Scene& scene, const std::function<void(const RunProgress&)>& progress,
           CheckpointControl checkpoints, CheckpointReader* resume_from)
      : scene_(scene), progress_(progress), checkpoints_(std::move(checkpoints)), resume_from_(resume_from) {
    if (resume_from_) {
      {
        Scope c(*resume_from_, "cell");
        serialize(*resume_from_, cell_);
      }
      Scope g(*resume_from_, "particles");
      p_.serialize(*resume_from_);
    } else {
      cell_ = build_shear_cell(p_, scene_);
    }
    rule_ = std::make_unique<contact::RoughCollision>(
        contact::make_rough_collision(scene_material(scene_), scene_friction(scene_), scene_.engine.collision));
    start_wall_ = std::chrono::steady_clock::now();
    start_cpu_ = process_cpu_seconds();
    next_checkpoint_ = checkpoints_.interval_seconds;
  }

  RunOutcome run() {
    const double gap = cell_.gap(cell_.top_plane);
    rate_ = imposed_shear_rate(scene_, gap);
    top_velocity_ = rate_ * gap;
    for (std::size_t i = 0; i < p_.size() && !resume_from_; ++i) {
      const Body b = cell_.body_of(p_.id[i]);
      if (b == Body::top_plate) p_.velocity[i] = {top_velocity_, 0.0, 0.0};
      else if (b == Body::free) p_.velocity[i] = {rate_ * (p_.position[i].z - cell_.bottom_plane), 0.0, 0.0};
      else p_.velocity[i] = {};
    }
    // Wall-free: the +z image slides at V_top = gamma_dot h; the flow is centred on zero momentum.
    if (cell_.lees_edwards && !resume_from_)
      for (Vec3& v : p_.velocity) v.x -= 0.5 * top_velocity_;
    // A resumed Lees-Edwards cell starts from the images' offset at the checkpoint (the
    // grains are mapped into the box with it); the rest of the engine's state is loaded below.
    double offset = 0.0;  // [m]
    if (resume_from_) {
      Scope r(*resume_from_, "run");
      (*resume_from_)("lees_edwards_offset", offset);
    }
    core::EventDrivenEngine engine(p_, cell_.box, *rule_,
                                   {.record_collisions = true,
                                    .shear_velocity = cell_.lees_edwards ? top_velocity_ : 0.0,
                                    .shear_offset = offset});
    const RunSpec& run = scene_.run;
    const double window = run.sample_strain / rate_;  // [s] between samples
    const int bins = std::max(4, static_cast<int>(std::lround(gap / (run.profile_bin_d * cell_.diameter))));
    if (resume_from_) {
      {
        Scope e(*resume_from_, "engine");
        engine.serialize(*resume_from_);
      }
      serialize_loop(*resume_from_);
    }
    double& strain = strain_;
    std::string stop_reason = "strain reached";
    try {
      while (strain < run.strain) {
        // Between samples the engine is synchronized: a checkpoint taken here continues bit
        // for bit. A SIGINT or SIGTERM stops the run here with what it measured.
        if (interrupt_signal() != 0) {
          if (!checkpoints_.path.empty()) write_checkpoint(engine, true);
          stop_reason = "interrupted";
          break;
        }
        if (!checkpoints_.path.empty() && checkpoints_.interval_seconds > 0.0 && wall_seconds() >= next_checkpoint_) {
          write_checkpoint(engine, false);
          next_checkpoint_ = wall_seconds() + checkpoints_.interval_seconds;
        }
        engine.advance_to(window);
        engine.synchronize();
        strain += run.sample_strain;
        time_ += window;
        sample(engine.take_collisions(), window, strain, bins);
        check_bounds();
        report(strain);
      }
    } catch (const SimulationError& e) {
      std::ostringstream msg;
      msg << e.what() << "; the rigid shear cell was at strain " << strain << " (global phi "
          << cell_.global_volume_fraction(cell_.top_plane) << ")";
      if (rule_->params().tc_keeps_friction)
        msg << "; TC-elastic collisions were frictional: raise engine.tc_smooth_below ("
            << scene_.engine.collision.tc_smooth_fraction << " of t_c) or set engine.tc_friction = false";
      throw SimulationError(msg.str());
    }
    const bool interrupted = stop_reason == "interrupted";
    RunOutcome out = steady_outcome({scene_, cell_, series_, cell_.top_plane, top_velocity_, stop_reason, {},
                                     grain_snapshot(p_, cell_, time_, strain, true), interrupted});
    if (interrupted) out.interrupted_by = interrupt_signal();
    const core::EventDrivenStats& st = engine.stats();
    RunRecord& r = out.record;
    r.text_attributes["engine"] = "rigid";
    auto& a = r.numeric_attributes;
    a["collisions"] = static_cast<double>(st.collisions);
    a["collisions_per_grain_per_strain"] = static_cast<double>(st.collisions) * 2.0 / cell_.free_count / std::max(strain, run.sample_strain);
    a["tc_elastic_fraction"] = st.collisions ? static_cast<double>(st.elastic_collisions) / st.collisions : 0.0;
    a["sliding_fraction"] = st.collisions ? static_cast<double>(st.sliding_collisions) / st.collisions : 0.0;
    a["list_rebuilds"] = static_cast<double>(st.list_rebuilds);
    if (cell_.lees_edwards) a["lees_edwards_offset"] = engine.shear_offset();  // [m] +z image along x, at the end
    if (checkpoints_written_ > 0) a["checkpoints_written"] = static_cast<double>(checkpoints_written_);
    RunCost& c = out.cost;
    c.wall_seconds = wall_before_ + wall_seconds();
    c.cpu_seconds = cpu_before_ + process_cpu_seconds() - start_cpu_;
    c.steps = st.collisions;  // events play the part of steps
    c.shear_steps = st.collisions;
    c.grains = p_.size();
    c.particle_steps_per_second = static_cast<double>(st.collisions) / c.wall_seconds;
    c.threads = 1;
    c.shear_wall_seconds = c.wall_seconds;
    add_cost_attributes(out);
    a["collisions_per_second"] = c.particle_steps_per_second;
    out.warnings.insert(out.warnings.begin(), warnings_.begin(), warnings_.end());
    return out;
  }

 private:
  // The loop's own state (the cell, grains and engine are saved beside it).
  template <class Archive>
  void serialize_loop(Archive& ar) {
    Scope r(ar, "run");
    {
      Scope s(ar, "series");
      serialize(ar, series_);
    }
    ar("strain", strain_);
    ar("time", time_);
    double wall = wall_before_ + wall_seconds(), cpu = cpu_before_ + process_cpu_seconds() - start_cpu_;
    ar("wall_seconds", wall);
    ar("cpu_seconds", cpu);
    if constexpr (Archive::loading) {
      wall_before_ = wall, cpu_before_ = cpu;
      if (!(strain_ >= 0.0) || series_.size() != static_cast<std::size_t>(std::llround(strain_ / scene_.run.sample_strain)))
        throw InputError("checkpoint: the rigid run's samples do not match its strain (damaged file)");
    }
  }

  // Written to a temporary name and renamed. A periodic checkpoint that fails (disk full) is
  // reported and the run goes on; the one of an interrupted run must succeed.
  void write_checkpoint(core::EventDrivenEngine& engine, bool required) {
    try {
      write_checkpoint_file(checkpoints_.path, scene_, [&](CheckpointWriter& out) {
        {
          Scope c(out, "cell");
          serialize(out, cell_);
        }
        {
          Scope g(out, "particles");
          p_.serialize(out);
        }
        {
          Scope e(out, "engine");
          engine.serialize(out);
        }
        serialize_loop(out);
        Scope r(out, "run");
        out("lees_edwards_offset", engine.shear_offset());
      });
      ++checkpoints_written_;
    } catch (const std::exception& e) {
      if (required) throw;
      warnings_.push_back(std::string("a checkpoint could not be written (the run went on): ") + e.what());
    }
  }

  void sample(const std::vector<core::CollisionRecord>& collisions, double window, double strain, int bins) {
    Vec3 top{}, bottom{};  // [N s] momentum the grains gave each plate
    for (const core::CollisionRecord& c : collisions) {
      const Body bi = cell_.body_of(p_.id[c.i]), bj = cell_.body_of(p_.id[c.j]);
      if (bi == Body::top_plate) top += c.impulse;
      if (bj == Body::top_plate) top -= c.impulse;
      if (bi == Body::bottom_plate) bottom += c.impulse;
      if (bj == Body::bottom_plate) bottom -= c.impulse;
    }
    const Vec3 ft = (1.0 / window) * top, fb = (1.0 / window) * bottom;
    // A Lees-Edwards cell has no plates: its stresses are those of the whole periodic box.
    const LayerSlab slab{cell_.bottom_plane, cell_.top_plane,
                         cell_.lees_edwards ? 0.0 : scene_.run.central_exclusion_d * cell_.diameter};
    BulkSample b = measure_bulk(p_, cell_, slab, {}, bins);
    add_collision_stress(b, cell_, slab, collisions, window);
    SampleSeries& s = series_;
    const double area = cell_.area;
    s.time.push_back(time_);
    s.strain.push_back(strain);
    s.gap.push_back(cell_.gap(cell_.top_plane));
    s.top_velocity.push_back(top_velocity_);
    const bool le = cell_.lees_edwards;
    s.tau_top.push_back(le ? -b.stress[xz] : -ft.x / area);
    s.p_top.push_back(le ? b.stress[zz] : ft.z / area);
    s.tau_bottom.push_back(le ? -b.stress[xz] : fb.x / area);
    s.p_bottom.push_back(le ? b.stress[zz] : -fb.z / area);
    s.tau_bulk.push_back(-b.stress[xz]);
    s.p_bulk.push_back(b.stress[zz]);
    s.sigma_xx.push_back(b.stress[xx]);
    s.sigma_yy.push_back(b.stress[yy]);
    s.kinetic_pressure.push_back(b.kinetic_stress[zz]);
    s.volume_fraction.push_back(b.volume_fraction);
    s.volume_fraction_global.push_back(cell_.global_volume_fraction(cell_.top_plane));
    s.shear_rate.push_back(b.shear_rate);
    s.contacts_per_grain.push_back(0.0);  // contacts are instantaneous in the rigid limit
    s.kinetic_energy.push_back(p_.kinetic_energy());
    s.plate_velocity_z.push_back(0.0);
    s.max_overlap.push_back(0.0);
    s.velocity_profile.push_back(b.velocity_x);
    s.volume_fraction_profile.push_back(b.volume_fraction_bins);
  }

  void check_bounds() const {
    if (!cell_.lees_edwards) check_grains_between_plates(p_, cell_, cell_.top_plane);
  }

  void report(double strain) {
    if (!progress_ || scene_.run.progress_seconds <= 0.0) return;
    const double wall = wall_seconds();
    if (wall < next_progress_) return;
    next_progress_ = wall + scene_.run.progress_seconds;
    const std::size_t n = series_.size(), first = n - std::max<std::size_t>(1, n / 5);
    double tau = 0.0, p = 0.0, phi = 0.0;
    for (std::size_t k = first; k < n; ++k) tau += series_.tau_top[k], p += series_.p_top[k], phi += series_.volume_fraction[k];
    const double m = static_cast<double>(n - first);
    const double inertial = rate_ * cell_.diameter / std::sqrt(std::max(p / m, 1e-300) / scene_.grains.density);
    progress_({"shear (rigid)", strain, scene_.run.strain, wall, strain > 0 ? wall * (scene_.run.strain - strain) / strain : 0.0,
               p / m, p != 0.0 ? tau / p : 0.0, phi / m, inertial});
  }

  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_wall_).count();
  }

  const Scene& scene_;
  std::function<void(const RunProgress&)> progress_;
  core::Particles p_;
  ShearCell cell_;
  std::unique_ptr<contact::RoughCollision> rule_;
  SampleSeries series_;
  CheckpointControl checkpoints_;
  CheckpointReader* resume_from_ = nullptr;
  double rate_ = 0.0, top_velocity_ = 0.0, time_ = 0.0, strain_ = 0.0, next_progress_ = 0.0, start_cpu_ = 0.0;
  double wall_before_ = 0.0, cpu_before_ = 0.0;  // [s] spent before the last resume
  double next_checkpoint_ = 0.0;                 // [s] of this session's wall time
  std::size_t checkpoints_written_ = 0;
  std::vector<std::string> warnings_;
  std::chrono::steady_clock::time_point start_wall_;
};

}  // namespace

double rigidity_number(const Scene& s) {
  const double gap = s.cell.height_d * s.grains.diameter;
  const double rate = imposed_shear_rate(s, gap);
  return s.grains.density * s.grains.diameter * s.grains.diameter * rate * rate / s.material.youngs_modulus;
}

RigidCostModel rigid_cost_model(const Scene& s) {
  // Measured on the quick cell (1441 and 1566 grains, mu_p = 0.5, e = 0.2, one core,
  // docs/rigid.md): soft CPU per grain and strain A k^(-1/2), A = 1.1e-7 s at global phi 0.50
  // and 1.55e-7 s at 0.55 (dt ∝ E^(-1/2)); rigid 8.7e-5 s at 0.50 and 7.4e-4 s at 0.55
  // (250 and 2500 collisions per grain and strain, E-independent to within a factor 2; the
  // neighbour-list engine, 0.55 and 0.40 of the cell-crossing engine's 1.6e-4 and 1.85e-3).
  // Both interpolated log-linearly in phi and extrapolated within [0.40, 0.60]; the
  // statistical error per unit strain was the same for both engines to within 20%.
  const double phi = std::clamp(s.drive.volume_fraction, 0.40, 0.60);
  const double w = (phi - 0.50) / 0.05;
  RigidCostModel m;
  m.rigidity = rigidity_number(s);
  m.soft_per_grain_strain = 1.1e-7 * std::pow(1.55e-7 / 1.1e-7, w) / std::sqrt(m.rigidity);
  m.rigid_per_grain_strain = 8.7e-5 * std::pow(7.4e-4 / 8.7e-5, w);
  m.crossover = std::pow(1.1e-7 * std::pow(1.55e-7 / 1.1e-7, w) / m.rigid_per_grain_strain, 2.0);
  return m;
}

EngineChoice choose_engine(const Scene& s) {
  if (s.engine.kind != EngineKind::automatic) return {s.engine.kind, "engine.kind = " + std::string(s.engine.kind == EngineKind::rigid ? "\"rigid\"" : "\"soft\"")};
  std::ostringstream why;
  if (s.drive.mode == DriveMode::pressure) {
    why << "engine auto: soft, because the rigid engine imposes the volume only (drive.mode = \"pressure\")";
    return {EngineKind::soft, why.str()};
  }
  if (s.friction.speed.active() || s.friction.law == "table2d") {
    why << "engine auto: soft, because the rigid engine takes mu_p of the normal force alone (speed-dependent friction)";
    return {EngineKind::soft, why.str()};
  }
  if (s.drive.stress_imposed()) {
    why << "engine auto: soft, because the rigid engine imposes the shear rate only (drive.shear_stress)";
    return {EngineKind::soft, why.str()};
  }
  const RigidCostModel m = rigid_cost_model(s);
  const bool given = s.engine.auto_rigid_below > 0.0;
  const double below = given ? s.engine.auto_rigid_below : m.crossover;
  const bool rigid = m.rigidity < below;
  why << "engine auto: " << (rigid ? "rigid" : "soft") << ", because rho d^2 gamma_dot^2 / E = " << m.rigidity
      << (rigid ? " < " : " >= ") << below
      << (given ? " (engine.auto_rigid_below)" : " (the measured crossover at this phi, docs/rigid.md)")
      << "; expected CPU per grain and unit strain: soft ~" << m.soft_per_grain_strain << " s, rigid ~"
      << m.rigid_per_grain_strain << " s";
  // The price of the cheaper engine, measured with identical packings (docs/rigid.md).
  if (rigid)
    why << "; mind that the rigid P/(rho d^2 gamma_dot^2) was measured 9% (global phi 0.50) and 33% (0.55) "
           "below the soft engine's at the same E, mu within 3% (the TC model's elastic recollisions)";
  return {rigid ? EngineKind::rigid : EngineKind::soft, why.str()};
}

RunOutcome run_rigid_shear_cell(const Scene& scene, const std::function<void(const RunProgress&)>& progress,
                                const CheckpointControl& control, bool resume) {
  if (scene.drive.mode != DriveMode::volume)
    throw InputError(scene.source +
                     ": engine.kind = \"rigid\" with drive.mode = \"pressure\" is not offered: the rigid "
                     "engine imposes the volume (drive.mode = \"volume\" with drive.volume_fraction); "
                     "the pressure-imposed laws follow from a volume sweep by I = f1(phi)^(-1/2), "
                     "mu = f2/f1 (granrheo meanfield, docs/rigid.md)");
  if (!scene.run.start_from.empty())
    throw InputError(scene.source + ": run.start_from = \"" + scene.run.start_from +
                     "\" is not offered with engine.kind = \"rigid\": allowed only with the soft engine");
  if (!resume) {
    RigidRun run(scene, progress, control, nullptr);
    return run.run();
  }
  CheckpointReader in(control.path);
  check_checkpoint_header(in, scene, control.path);  // one thread always: the count is not checked
  RigidRun run(scene, progress, control, &in);
  return run.run();
}

}  // namespace granrheo::rheometer
