#include "rheometer/shear_run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "contact/model_choice.hpp"
#include "core/errors.hpp"
#include "core/soft_sphere_engine.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "rheometer/checkpoint_archive.hpp"
#include "rheometer/checkpoint_file.hpp"
#include "rheometer/interrupt.hpp"
#include "rheometer/observables.hpp"
#include "rheometer/plates.hpp"
#include "rheometer/restart.hpp"
#include "rheometer/rigid_shear_run.hpp"
#include "rheometer/shear_cell.hpp"
#include "rheometer/statistics.hpp"
#include "rheometer/steady_state.hpp"
#include "rheometer/wall_servo.hpp"

#ifndef GRANRHEO_VERSION
#define GRANRHEO_VERSION "unknown"
#endif

namespace granrheo::rheometer {

using core::Vec3;

const SteadyValue& RunOutcome::result(const std::string& name) const {
  return find_value(record.results, name);
}

contact::FrictionSpec scene_friction(const Scene& s) {
  contact::FrictionSpec f;
  f.law = s.friction.law;
  f.mu = s.friction.mu;
  f.mu1 = s.friction.mu1;
  f.mu2 = s.friction.mu2;
  f.critical_force = s.friction.critical_force;
  f.transition_width = s.friction.transition_width_ratio * s.friction.critical_force;
  f.speed = s.friction.speed;
  f.table2d = s.friction.table2d;
  return f;
}

contact::Material scene_material(const Scene& s) {
  contact::Material m = s.material;
  m.density = s.grains.density;
  return m;
}

double scene_time_step(const Scene& s) {
  const contact::Material m = scene_material(s);
  const double r_min = 0.5 * s.grains.diameter * (1.0 - s.grains.polydispersity);
  return s.time.time_step > 0.0 ? s.time.time_step : m.time_step(r_min, s.time.dt_fraction);
}

double imposed_shear_rate(const Scene& s, double gap) {
  const DriveSpec& dr = s.drive;
  switch (dr.rate) {
    case RateControl::inertial_number:
      return dr.rate_value * std::sqrt(dr.pressure / s.grains.density) / s.grains.diameter;
    case RateControl::shear_rate: return dr.rate_value;
    case RateControl::top_velocity: return dr.rate_value / gap;
    case RateControl::shear_stress: return dr.initial_shear_rate;  // where the servoed plate starts
  }
  return 0.0;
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
}

namespace {

// The run of one scene with one contact model (the variant is visited once, outside).
template <class Model>
class ShearRun {
 public:
  ShearRun(const Scene& scene, ShearCell cell, core::Particles particles, const Model& model,
           const std::function<void(const RunProgress&)>& progress,
           std::optional<RestartState> restart = std::nullopt, CheckpointControl checkpoints = {})
      : scene_(scene),
        cell_(std::move(cell)),
        p_(std::move(particles)),
        dt_(scene_time_step(scene)),
        engine_(p_, cell_.box, model, engine_options()),
        plates_(cell_, scene_material(scene), Model::has_friction),
        progress_(progress),
        restart_(restart),
        checkpoints_(std::move(checkpoints)) {
    top_plane_ = cell_.top_plane;
    if (scene_.drive.stress_imposed()) make_shear_servo(0.0);  // restarted at the shear's start
    plates_.refresh(p_, engine_.neighbor_list().pairs(), engine_.list_builds());
    top_force_now_ = plates_.force(p_, Body::top_plate);
    start_wall_ = std::chrono::steady_clock::now();
    start_cpu_ = process_cpu_seconds();
  }

  RunOutcome run() {
    return guarded([&] {
      prepare();
      shear();
    });
  }

  /// Goes on from a checkpoint (cell and grains already taken from it by the caller).
  RunOutcome resume(CheckpointReader& in) {
    if (scene_.drive.mode == DriveMode::pressure) make_servo();
    serialize(in);
    plates_.invalidate();
    plates_.refresh(p_, engine_.neighbor_list().pairs(), engine_.list_builds());
    next_checkpoint_ = checkpoints_.interval_seconds;
    return guarded([&] {
      if (stage_ == Stage::compression) {
        compress();
        start_shear();
      }
      shear();
    });
  }

  // Runs the stages in `body` and makes the outcome: a numerical limit gets the cell's state
  // appended to its message, a signal gives the interrupted outcome.
  template <class Body>
  RunOutcome guarded(Body&& body) {
    try {
      body();
    } catch (const SimulationError& e) {
      throw SimulationError(std::string(e.what()) + context(e.what()));
    } catch (const Interrupted&) {
      return finish_interrupted();
    }
    return finish();
  }

  /// Saves or loads the run's complete state (Archive: rheometer/checkpoint_archive.hpp);
  /// the cell is saved for the caller of a resume, which builds the run from it.
  template <class Archive>
  void serialize(Archive& ar) {
    if constexpr (!Archive::loading) {
      // The cell with the engine's box as it is now (height and Lees-Edwards images moved by
      // the run), so that the resumed engine starts from a consistent box.
      Scope cell(ar, "cell");
      ShearCell now = cell_;
      now.box = engine_.box();
      rheometer::serialize(ar, now);
    }
    {
      Scope engine(ar, "engine");
      engine_.serialize(ar);
    }
    if (servo_) {
      Scope servo(ar, "servo");
      servo_->serialize(ar);
    }
    if (shear_servo_) {
      Scope servo(ar, "shear_servo");
      shear_servo_->serialize(ar);
    }
    Scope run(ar, "run");
    ar("stage", stage_);
    ar("window_start", window_start_);
    ar("window_step", window_step_);
    ar("sample_every", sample_every_);
    ar("bins", bins_);
    ar("strain", strain_);
    ar("next_snapshot", next_snapshot_);
    ar("next_check", next_check_);
    ar("top_plane", top_plane_);
    ar("top_velocity", top_velocity_);
    ar("next_stall_check", next_stall_check_);
    ar("strain_at_stall_check", strain_at_stall_check_);
    ar("plate_vz", plate_vz_);
    ar("time", time_);
    ar("top_force", top_force_);
    ar("bottom_force", bottom_force_);
    ar("top_force_now", top_force_now_);
    ar("force_samples", force_samples_);
    ar("steps", steps_);
    ar("compression_steps", compression_steps_);
    ar("shear_start_steps", shear_start_steps_);
    ar("warnings", warnings_);
    ar("stop_reason", stop_reason_);
    {
      Scope series(ar, "series");
      rheometer::serialize(ar, series_);
    }
    std::uint64_t snapshots = snapshots_.size();
    ar("snapshots", snapshots);
    if constexpr (Archive::loading) snapshots_.resize(static_cast<std::size_t>(snapshots));
    for (std::size_t k = 0; k < snapshots_.size(); ++k) {
      Scope one(ar, "snapshot" + std::to_string(k));
      rheometer::serialize(ar, snapshots_[k]);
    }
    // Wall and CPU time before this session, for the cost figures (not part of the physics).
    double wall = wall_before_ + wall_seconds(), cpu = cpu_before_ + process_cpu_seconds() - start_cpu_;
    double shear_wall = wall_before_ + shear_start_wall_;
    ar("wall_seconds", wall);
    ar("cpu_seconds", cpu);
    ar("shear_start_wall", shear_wall);
    if constexpr (Archive::loading) {
      wall_before_ = wall;
      cpu_before_ = cpu;
      shear_start_wall_ = shear_wall - wall;  // relative to this session's start
    }
  }

  // Where the run was when a numerical limit stopped it (appended to the engine's message),
  // and which of the two usual causes it is: an imposed volume above jamming (the rigid
  // grains cannot flow there, so the pressure is elastic, set by E), or a drive too strong
  // for grains this soft (the elastic regime, seed paper Fig. 3a: gdot d sqrt(rho_p/E)).
  std::string context(const std::string& what) const {
    std::ostringstream msg;
    msg << "; the shear cell was at strain " << (series_.size() ? series_.strain.back() : 0.0);
    const double modulus = scene_.material.youngs_modulus;
    if (series_.size()) msg << " with P_top = " << series_.p_top.back() << " Pa (P/E = " << series_.p_top.back() / modulus << ")";
    const double rate = target_shear_rate();
    const double elastic_rate = rate * cell_.diameter * std::sqrt(scene_.grains.density / modulus);
    msg << ", gdot d sqrt(rho_p/E) = " << elastic_rate;
    if (what.find("overlap limit exceeded") == std::string::npos) return msg.str();  // the cause is named already
    if (scene_.drive.mode == DriveMode::volume) {
      // The friction of the most jammed grains: phi_c is lowest for the highest mu_p.
      const double mu_max = scene_.friction.law == "none" ? 0.0
                            : scene_.friction.law == "coulomb" ? scene_.friction.mu
                                                               : std::max(scene_.friction.mu1, scene_.friction.mu2);
      const double phi_c = meanfield::CoulombianRheology::paper().at(mu_max).phi_c;  // paper's fit, SPEC §6
      const double phi = global_phi();
      msg << "; imposed volume at global phi = " << phi << " (rigid grains with mu_p = " << mu_max
          << " jam at phi_c = " << phi_c << "; the central phi is higher than the global)";
      if (phi > phi_c) {
        msg << ": above jamming the pressure is elastic, set by E; lower drive.volume_fraction or "
               "the shear rate, or use stiffer grains";
        return msg.str();
      }
    }
    msg << ": the drive deforms the grains beyond the limit (the elastic regime); lower the "
        << (scene_.drive.mode == DriveMode::volume ? "drive.shear_rate" : "drive.inertial_number or drive.pressure")
        << " or use stiffer grains (material.youngs_modulus)";
    return msg.str();
  }

  /// Compression (imposed pressure) and the linear velocity profile: the state at strain 0.
  ShearStart prepare() {
    next_checkpoint_ = checkpoints_.interval_seconds;
    if (scene_.drive.mode == DriveMode::pressure) {
      make_servo();
      // A restart's plate already carries the load; a Lees-Edwards box finds it while shearing.
      if (!restart_ && !cell_.lees_edwards) compress();
    }
    start_shear();
    return {p_, cell_, top_velocity_, top_plane_, dt_};
  }

 private:
  core::EngineOptions engine_options() const {
    core::EngineOptions o;
    o.time_step = dt_;
    o.skin = scene_.time.skin_d * scene_.grains.diameter;
    return o;
  }
  double pressure() const { return scene_.drive.pressure; }
  double gap() const { return cell_.gap(top_plane_); }

  void make_servo() {
    const ServoSpec& s = scene_.servo;
    if (cell_.lees_edwards) {
      // Pressure-imposed Lees-Edwards: the box height L_z is the servo's coordinate,
      // M_b L_z'' = (P_zz - P) Lx Ly, with P_zz the whole box's virial and kinetic stress held
      // from the last force evaluation. M_b: mass_ratio times the grains of a 1.5 d slab (what a
      // plate of the walled cell weighs).
      const double slab_mass = cell_.free_solid_volume * scene_.grains.density * 1.5 * cell_.diameter / gap();
      servo_ = std::make_unique<WallServo>(s.integrator, s.mass_ratio * slab_mass, pressure() * cell_.area, 0.0, top_plane_,
                                           0.0, s.relative_tolerance, cell_.diameter, false);
      return;
    }
    const double mass = s.mass_ratio * cell_.top_mass;
    // Damping as a fraction of the critical damping of the plate on a layer of stiffness
    // ~ k_contact * (plate contacts): estimated from a Hertz contact at an overlap where one
    // grain carries P d^2.
    double c = 0.0;
    if (s.damping_ratio > 0.0) {
      const double d = cell_.diameter, estar = scene_material(scene_).effective_modulus();
      const double fn = pressure() * d * d;
      const double delta = std::cbrt(std::pow(3.0 * fn / (4.0 * estar * std::sqrt(0.25 * d)), 2.0));
      const double k = 2.0 * estar * std::sqrt(0.25 * d * delta) * cell_.area / (d * d);
      c = 2.0 * s.damping_ratio * std::sqrt(k * mass);
    }
    // Absolute tolerance floor rtol * d: 1e-9 m at the default rtol, 1e-4 of a typical overlap.
    servo_ = std::make_unique<WallServo>(s.integrator, mass, pressure() * cell_.area, c, top_plane_,
                                         0.0, s.relative_tolerance, cell_.diameter,
                                         s.layer_stiffness);
  }

  // Imposed shear stress tau: the plate's horizontal motion M_w x'' = F_x + tau Lx Ly, the same
  // ODE as the vertical servo's with the load -tau A (SPEC §3; docs/rheometer.md), starting at
  // the speed v [m/s].
  void make_shear_servo(double v) {
    const ServoSpec& s = scene_.servo;
    shear_servo_ = std::make_unique<WallServo>(s.integrator, s.mass_ratio * cell_.top_mass,
                                               -scene_.drive.rate_value * cell_.area, 0.0, 0.0, v,
                                               s.relative_tolerance, cell_.diameter, s.layer_stiffness);
  }

  // [Pa] sigma_zz of the whole periodic box at the last force evaluation: contact virial plus
  // the grains' m v_z^2 (the mean v_z is zero in simple shear along x).
  double box_normal_stress() const {
    double kinetic = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i) kinetic += p_.mass[i] * p_.velocity[i].z * p_.velocity[i].z;
    return (engine_.contact_virial_zz() + kinetic) / engine_.box().volume();
  }

  // Lees-Edwards under imposed pressure: the box height follows its ODE; the grains are scaled
  // with it and the images move at gamma_dot L_z.
  void servo_box_height() {
    const double force = box_normal_stress() * cell_.area;
    servo_->advance(dt_, LayerResponse{force, 0.0, 0.0});
    const double height = servo_->position();
    check_plate_step((height - top_plane_) / dt_);
    plate_vz_ = (height - top_plane_) / dt_;
    engine_.set_box_height(height);
    const double rate = top_velocity_ / gap();
    top_plane_ = height;
    top_velocity_ = rate * gap();
    engine_.set_shear_velocity(top_velocity_);
  }

  // One DEM step with the plates moved as rigid bodies (or the Lees-Edwards box resized);
  // accumulates the plates' forces.
  void step() {
    if (cell_.lees_edwards && servo_) {
      servo_box_height();
      engine_.step();
      ++steps_;
      return;
    }
    if (shear_servo_ && stage_ == Stage::shear) {
      // The held force with the contacts' damping only: the plate slides past the grains it
      // touches, and many of those contacts slide, so their Mindlin stiffness (8 G* a) does not
      // resist its steady motion. Taken as a stiffness it would drag the plate by k (V - v) dt/2
      // every step, a bias of the imposed stress (measured: 5 Pa of 14 in the quick cell).
      // The held force alone is stable while sqrt(M_w / k) >> dt, true for any plate heavier
      // than about one grain per contact it makes.
      const double fx = top_force_now_.x;
      LayerResponse layer{fx, 0.0, 0.0};
      if (scene_.servo.layer_stiffness) layer.damping = plates_.top_response(p_, engine_.box(), fx, 0).damping;
      const double x0 = shear_servo_->position();
      shear_servo_->advance(dt_, layer);
      top_velocity_ = (shear_servo_->position() - x0) / dt_;
      check_plate_step(top_velocity_, "v_x");
    }
    double vz = 0.0;
    if (servo_) {
      const double fz = top_force_now_.z;
      const LayerResponse layer = scene_.servo.layer_stiffness
                                      ? plates_.top_response(p_, engine_.box(), fz)
                                      : LayerResponse{fz, 0.0, 0.0};
      const double z0 = servo_->position();
      servo_->advance(dt_, layer);
      vz = (servo_->position() - z0) / dt_;
      top_plane_ = servo_->position();
      check_plate_step(vz);
    }
    plates_.set_velocity(p_, Body::top_plate, {top_velocity_, 0.0, vz});
    engine_.step();
    ++steps_;
    plates_.refresh(p_, engine_.neighbor_list().pairs(), engine_.list_builds());
    top_force_now_ = plates_.force(p_, Body::top_plate);
    top_force_ += top_force_now_;
    bottom_force_ += plates_.force(p_, Body::bottom_plate);
    ++force_samples_;
    plate_vz_ = vz;
  }

  // The plate may move no farther in a step than a grain may (max_step_fraction radii): a
  // plate that does is an unstable servo, stopped here before it crushes the layer.
  void check_plate_step(double vz, const char* component = "v_z") const {
    const double limit = engine_options().max_step_fraction * 0.5 * cell_.diameter;  // [m]
    if (std::abs(vz) * dt_ <= limit) return;
    std::ostringstream msg;
    msg << "wall servo: the top plate moved " << std::abs(vz) * dt_ / (0.5 * cell_.diameter)
        << " radii in one step at step " << steps_ << " (" << component << " = " << vz << " m/s, limit max_step_fraction = "
        << engine_options().max_step_fraction << " radii); the servo is unstable for this plate mass and "
           "layer stiffness: use drive.servo.integrator = \"bdf\" or a larger drive.servo.mass_ratio";
    throw SimulationError(msg.str());
  }

  Vec3 take_mean_force(Vec3& sum) {
    const Vec3 m = (1.0 / std::max<std::size_t>(force_samples_, 1)) * sum;
    sum = {};
    return m;
  }

  // Imposed pressure: the plate settles on the layer at rest before shearing starts.
  void compress() {
    const std::size_t window = 500, max_steps = 200000;
    const double d = cell_.diameter;
    const double quiet = 1e-4 * pressure() * d * d * d;  // [J] per grain
    while (window_start_ < max_steps) {
      if (window_step_ == 0) {
        top_force_ = bottom_force_ = {};
        force_samples_ = 0;
      }
      for (; window_step_ < window; ++window_step_) {
        checkpoint_point();
        step();
      }
      window_step_ = 0;
      window_start_ += window;
      const double p_top = take_mean_force(top_force_).z / cell_.area;
      bottom_force_ = {};
      force_samples_ = 0;
      const double ke = p_.kinetic_energy() / cell_.free_count;
      report("compression", 0.0, 0.0, p_top, 0.0, global_phi(), 0.0);
      if (std::abs(p_top - pressure()) < 0.02 * pressure() && ke < quiet) {
        compression_steps_ = window_start_;
        return;
      }
    }
    compression_steps_ = max_steps;
    warnings_.push_back("compression did not settle within " + std::to_string(max_steps) +
                        " steps; shearing started anyway");
  }

  double global_phi() const { return cell_.global_volume_fraction(top_plane_); }

  double target_shear_rate() const { return imposed_shear_rate(scene_, gap()); }

  void start_shear() {
    top_velocity_ = target_shear_rate() * gap();
    if (restart_ && restart_->top_velocity > 0.0) {
      // The earlier run's flow with the affine part of the velocity set to this rate; the
      // fluctuations are kept and relax to the new rate within a strain of ~1. (Scaling every
      // velocity with the rate, Bagnold-like, overshoots in the elastic regime, where the
      // fluctuations grow more slowly than the rate: a 3x step then overlapped soft grains by
      // 10% within 50 steps.)
      const double added = (top_velocity_ - restart_->top_velocity) / gap();  // [1/s]
      for (std::size_t i = 0; i < p_.size(); ++i)
        if (!p_.frozen[i]) p_.velocity[i].x += added * (p_.position[i].z - cell_.bottom_plane);
    } else {
      // Linear initial profile: a layer started from rest needs ~15 strain units to settle.
      for (std::size_t i = 0; i < p_.size(); ++i)
        if (!p_.frozen[i]) p_.velocity[i].x = top_velocity_ * (p_.position[i].z - cell_.bottom_plane) / gap();
    }
    plates_.set_velocity(p_, Body::top_plate, {top_velocity_, 0.0, 0.0});
    engine_.set_affine_flow(top_velocity_ / gap(), cell_.bottom_plane);
    // Wall-free shear: the images above move at V = gamma_dot h, as the plate would.
    if (cell_.lees_edwards) engine_.set_lees_edwards(top_velocity_, 0.0);
    if (shear_servo_) make_shear_servo(top_velocity_);
    shear_start_wall_ = wall_seconds();
    shear_start_steps_ = steps_;
    stage_ = Stage::shear;
    window_step_ = 0;
    const double rate = top_velocity_ / gap();
    sample_every_ = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::llround(scene_.run.sample_strain / (rate * dt_))));
    bins_ = std::max(4, static_cast<int>(std::lround(gap() / (scene_.run.profile_bin_d * cell_.diameter))));
    strain_ = next_snapshot_ = next_check_ = 0.0;
    strain_at_stall_check_ = 0.0;
    next_stall_check_ = scene_.drive.stress_imposed() ? 1.0 / scene_.drive.initial_shear_rate : 0.0;
    top_force_ = bottom_force_ = {};
    force_samples_ = 0;
    stop_reason_ = "strain reached";
  }

  // The loops keep their counters in members, so that a checkpoint taken before any step
  // holds where they were (checkpoint_point).
  void shear() {
    const RunSpec& run = scene_.run;
    // A window begun before a checkpoint is finished after the resume even if its strain has
    // passed run.strain already (as the uninterrupted run finishes it).
    while (strain_ < run.strain || window_step_ > 0) {
      for (; window_step_ < sample_every_; ++window_step_) {
        checkpoint_point();
        if (window_step_ + 1 == sample_every_) engine_.record_contacts_at_next_evaluation();
        step();
        strain_ += top_velocity_ * dt_ / gap();
        time_ += dt_;
      }
      window_step_ = 0;
      sample(strain_, bins_);
      check_bounds();
      if (shear_servo_) follow_servoed_rate();
      if (scene_.output.snapshot_strain > 0.0 && strain_ >= next_snapshot_) {
        snapshot(strain_);
        next_snapshot_ += scene_.output.snapshot_strain;
      }
      if (run.target_relative_error > 0.0 && strain_ >= next_check_) {
        next_check_ = strain_ + 1.0;
        if (target_error_reached()) {
          stop_reason_ = "target error reached";
          break;
        }
      }
      report_shear(strain_);
    }
  }

  // Imposed shear stress: the rebuild test follows the plate's current speed (any affine rate
  // keeps the list exact; the closer, the rarer the rebuilds), and a layer that stopped
  // flowing (a stress at or below its yield stress) ends the run instead of running forever:
  // once per time of one strain unit at the initial rate, it must have sheared by 0.01; and it
  // must reach run.strain within 20 times the time the initial rate needs.
  void follow_servoed_rate() {
    engine_.set_affine_flow(top_velocity_ / gap(), cell_.bottom_plane);
    const double unit = 1.0 / scene_.drive.initial_shear_rate;  // [s] one strain unit at the initial rate
    const double elapsed = static_cast<double>(steps_ - shear_start_steps_) * dt_;
    const bool too_long = elapsed >= stalled_time_factor * scene_.run.strain * unit;
    if (elapsed < next_stall_check_ && !too_long) return;
    const bool stopped = strain_ - strain_at_stall_check_ < 0.01;
    next_stall_check_ = elapsed + unit;
    strain_at_stall_check_ = strain_;
    if (!stopped && !too_long) return;
    std::ostringstream msg;
    msg << "under drive.shear_stress = " << scene_.drive.rate_value << " Pa the layer ";
    if (stopped)
      msg << "stopped flowing: it sheared by less than 0.01 in the last " << unit << " s (one strain unit at "
          << "drive.initial_shear_rate = " << scene_.drive.initial_shear_rate << " 1/s)";
    else
      msg << "sheared to strain " << strain_ << " of run.strain = " << scene_.run.strain << " in " << stalled_time_factor
          << " times the time drive.initial_shear_rate = " << scene_.drive.initial_shear_rate << " 1/s needs";
    msg << "; the plate's shear rate V_top/h is now " << top_velocity_ / gap()
        << " 1/s: the imposed stress is at or below the layer's yield stress (it jammed), or "
           "drive.initial_shear_rate is far above the rate this stress gives";
    throw SimulationError(msg.str());
  }
  static constexpr double stalled_time_factor = 20.0;

  struct Interrupted {};

  // Before every step: stop here when a signal asked for it (after saving the state), and
  // save the state when the checkpoint interval has passed (the clock is read every 32 steps).
  void checkpoint_point() {
    if (interrupt_signal() != 0) {
      if (!checkpoints_.path.empty()) write_checkpoint(true);
      throw Interrupted{};
    }
    if (checkpoints_.path.empty() || checkpoints_.interval_seconds <= 0.0 || ++steps_since_clock_ < 32) return;
    steps_since_clock_ = 0;
    if (wall_seconds() < next_checkpoint_) return;
    write_checkpoint(false);
    next_checkpoint_ = wall_seconds() + checkpoints_.interval_seconds;
  }

  // Written to a temporary name and renamed. A periodic checkpoint that fails (disk full) is
  // reported and the run goes on; the one of an interrupted run must succeed.
  void write_checkpoint(bool required) {
    try {
      write_checkpoint_file(checkpoints_.path, scene_, [&](CheckpointWriter& out) { serialize(out); });
      ++checkpoints_written_;
    } catch (const std::exception& e) {
      if (required) throw;
      warnings_.push_back(std::string("a checkpoint could not be written (the run went on): ") + e.what());
    }
  }

  // What was measured until the signal: the steady analysis of the samples so far (none when
  // fewer than 16 are steady), marked interrupted.
  RunOutcome finish_interrupted() {
    stop_reason_ = "interrupted";
    RunOutcome out = finish(true);
    out.interrupted_by = interrupt_signal();
    return out;
  }

  void sample(double strain, int bins) {
    const Vec3 ft = take_mean_force(top_force_);
    const Vec3 fb = take_mean_force(bottom_force_);
    force_samples_ = 0;
    // A Lees-Edwards cell has no plates: its stresses are those of the whole periodic box.
    const bool le = cell_.lees_edwards;
    const LayerSlab slab{cell_.bottom_plane, top_plane_, le ? 0.0 : scene_.run.central_exclusion_d * cell_.diameter};
    const BulkSample b = measure_bulk(p_, cell_, slab, engine_.recorded_contacts(), bins);
    SampleSeries& s = series_;
    const double area = cell_.area;
    s.time.push_back(time_);
    s.strain.push_back(strain);
    s.gap.push_back(gap());
    s.top_velocity.push_back(top_velocity_);
    s.tau_top.push_back(le ? -b.stress[xz] : -ft.x / area);  // the layer drags the plate back
    s.p_top.push_back(le ? b.stress[zz] : ft.z / area);
    s.tau_bottom.push_back(le ? -b.stress[xz] : fb.x / area);
    s.p_bottom.push_back(le ? b.stress[zz] : -fb.z / area);
    s.tau_bulk.push_back(-b.stress[xz]);  // compression-positive sigma: tau = -sigma_xz
    s.p_bulk.push_back(b.stress[zz]);
    s.sigma_xx.push_back(b.stress[xx]);
    s.sigma_yy.push_back(b.stress[yy]);
    s.kinetic_pressure.push_back(b.kinetic_stress[zz]);
    s.volume_fraction.push_back(b.volume_fraction);
    s.volume_fraction_global.push_back(global_phi());
    s.shear_rate.push_back(b.shear_rate);
    s.contacts_per_grain.push_back(b.contacts_per_grain);
    s.kinetic_energy.push_back(p_.kinetic_energy());
    s.plate_velocity_z.push_back(plate_vz_);
    s.max_overlap.push_back(engine_.stats().max_overlap_fraction);
    s.velocity_profile.push_back(b.velocity_x);
    s.volume_fraction_profile.push_back(b.volume_fraction_bins);
  }

  // A free grain beyond a plate has leaked through it; a top plate beyond the box has left.
  void check_bounds() const {
    if (cell_.lees_edwards) return;  // no plates to leak through
    check_grains_between_plates(p_, cell_, top_plane_);
    if (top_plane_ + cell_.plate_thickness + cell_.diameter > cell_.box.hi().z) {
      std::ostringstream msg;
      msg << "the top plate rose to a gap of " << gap() / cell_.diameter
          << " d, beyond the room left for dilation (" << (cell_.box.hi().z - cell_.plate_thickness - cell_.diameter - cell_.bottom_plane) / cell_.diameter
          << " d): the layer lost its confinement (pressure too low for the shear rate?)";
      throw SimulationError(msg.str());
    }
  }

  Snapshot state_snapshot(double strain, bool with_spin = true) const {
    return grain_snapshot(p_, cell_, time_, strain, with_spin);
  }

  void snapshot(double strain) {
    Snapshot snap = state_snapshot(strain, false);
    if (scene_.output.snapshot_contacts) {
      snap.has_contacts = true;
      for (const auto& list : engine_.recorded_contacts())
        for (const core::ContactForce& c : list) snap.contacts.push_back(contact_row(c));
    }
    snapshots_.push_back(std::move(snap));
  }

  ContactRow contact_row(const core::ContactForce& c) const {
    ContactRow r;
    r.i = p_.id[c.i];
    r.j = p_.id[c.j];
    const double dist = norm(c.branch);
    const Vec3 n = (1.0 / dist) * c.branch;
    const double fn = dot(c.force, n);
    const Vec3 ft = c.force - fn * n;
    r.normal_force = fn;
    r.tangential_force = norm(ft);
    if constexpr (Model::has_friction) {
      const auto& law = engine_.model().tangential.law;
      if constexpr (requires { law.speed; }) {
        // The sliding speed as the model saw it: relative velocity at the mid-overlap contact
        // point, its tangential part (contact/contact_model.hpp).
        const double delta = p_.radius[c.i] + p_.radius[c.j] - dist;
        const double arm_i = p_.radius[c.i] - 0.5 * delta, arm_j = p_.radius[c.j] - 0.5 * delta;
        const Vec3 vrel = p_.velocity[c.i] - p_.velocity[c.j] -
                          cross(arm_i * p_.angular_velocity[c.i] + arm_j * p_.angular_velocity[c.j], n);
        r.friction_coefficient = law.mu(std::abs(fn), norm(vrel - dot(vrel, n) * n));
      } else {
        r.friction_coefficient = law.mu(std::abs(fn));
      }
      r.sliding = r.tangential_force >= (1.0 - 1e-9) * r.friction_coefficient * std::abs(fn) &&
                  r.tangential_force > 0.0;
    }
    r.branch = {c.branch.x, c.branch.y, c.branch.z};
    r.force = {c.force.x, c.force.y, c.force.z};
    return r;
  }

  SteadyInputs steady_inputs() const {
    return {cell_.diameter, scene_.grains.density, scene_.run.central_exclusion_d * cell_.diameter};
  }

  bool target_error_reached() const {
    // Block averaging needs blocks longer than the correlation time (~0.1-1 strain): at least
    // 256 steady samples (16 blocks of 16) and 2 strain units before an error is trusted.
    const std::size_t first = steady_start(series_, scene_.run.transient_strain);
    if (series_.size() < first + 256) return false;
    if (series_.strain.back() - (first > 0 ? series_.strain[first - 1] : 0.0) < 2.0) return false;
    const SteadyState st = analyse_steady_state(series_, first, steady_inputs());
    const SteadyValue& mu = find_value(st.values, "mu");
    const SteadyValue& phi = find_value(st.values, "volume_fraction");
    const double target = scene_.run.target_relative_error;
    return mu.error <= target * std::abs(mu.mean) && phi.error <= target * phi.mean;
  }

  void report(const char* stage, double strain, double eta, double p, double mu, double phi,
              double inertial) {
    if (!progress_ || scene_.run.progress_seconds <= 0.0) return;
    const double wall = wall_seconds();
    if (wall < next_progress_) return;
    next_progress_ = wall + scene_.run.progress_seconds;
    progress_({stage, strain, scene_.run.strain, wall, eta, p, mu, phi, inertial});
  }

  void report_shear(double strain) {
    if (!progress_ || scene_.run.progress_seconds <= 0.0 || wall_seconds() < next_progress_) return;
    const std::size_t n = series_.size(), first = n - std::max<std::size_t>(1, n / 5);
    double tau = 0.0, p = 0.0, phi = 0.0, rate = 0.0;
    for (std::size_t k = first; k < n; ++k) {
      tau += series_.tau_top[k], p += series_.p_top[k];
      phi += series_.volume_fraction[k], rate += series_.shear_rate[k];
    }
    const double m = static_cast<double>(n - first);
    const double inertial = (rate / m) * cell_.diameter / std::sqrt(std::max(p / m, 1e-300) / scene_.grains.density);
    const double elapsed = wall_seconds() - shear_start_wall_;
    const double eta = strain > 0.0 ? elapsed * (scene_.run.strain - strain) / strain : 0.0;
    report("shear", strain, eta, p / m, tau / p, phi / m, inertial);
  }

  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_wall_).count();
  }

  RunOutcome finish(bool partial = false) {
    RunOutcome out = steady_outcome({scene_, cell_, series_, top_plane_, top_velocity_, stop_reason_,
                                     std::move(snapshots_), state_snapshot(strain_), partial});
    RunRecord& r = out.record;
    auto& a = r.numeric_attributes;
    r.text_attributes["engine"] = "soft";
    if (cell_.lees_edwards) a["lees_edwards_offset"] = engine_.box().shear_offset();  // [m] +z image along x, at the end
    if (scene_.drive.stress_imposed()) {
      r.text_attributes["rate_control"] = "shear_stress";
      a["imposed_shear_stress"] = scene_.drive.rate_value;
    }
    a["time_step"] = dt_;
    a["compression_steps"] = static_cast<double>(compression_steps_);

    RunCost& c = out.cost;
    c.wall_seconds = wall_before_ + wall_seconds();
    c.cpu_seconds = cpu_before_ + process_cpu_seconds() - start_cpu_;
    c.steps = steps_;
    c.grains = p_.size();
    c.particle_steps_per_second = static_cast<double>(steps_) * p_.size() / c.wall_seconds;
    c.list_builds = engine_.list_builds();
    c.servo_evaluations = (servo_ ? servo_->rhs_evaluations() : 0) + (shear_servo_ ? shear_servo_->rhs_evaluations() : 0);
    c.threads = omp_get_max_threads();
    c.shear_steps = stage_ == Stage::shear ? steps_ - shear_start_steps_ : 0;
    c.shear_wall_seconds = stage_ == Stage::shear ? wall_seconds() - shear_start_wall_ : 0.0;
    if (checkpoints_written_ > 0) r.numeric_attributes["checkpoints_written"] = static_cast<double>(checkpoints_written_);
    add_cost_attributes(out);

    out.warnings.insert(out.warnings.begin(), warnings_.begin(), warnings_.end());
    return out;
  }

  const Scene& scene_;
  ShearCell cell_;
  core::Particles p_;
  double dt_;
  core::SoftSphereEngine<Model> engine_;
  Plates plates_;
  std::function<void(const RunProgress&)> progress_;
  std::optional<RestartState> restart_;
  CheckpointControl checkpoints_;
  std::unique_ptr<WallServo> servo_;        // vertical, imposed pressure
  std::unique_ptr<WallServo> shear_servo_;  // horizontal, imposed shear stress
  // Where the run is: the stage, the compression's finished steps and the current window's,
  // the shear stage's steps per sample and profile bins, its strain and next events.
  enum class Stage : int { compression = 0, shear = 1 };
  Stage stage_ = Stage::compression;
  std::size_t window_start_ = 0, window_step_ = 0, sample_every_ = 1;
  int bins_ = 4;
  double strain_ = 0.0, next_snapshot_ = 0.0, next_check_ = 0.0;
  double next_checkpoint_ = 0.0;  // [s] wall time of the next periodic checkpoint
  std::size_t steps_since_clock_ = 0, checkpoints_written_ = 0;
  double wall_before_ = 0.0, cpu_before_ = 0.0;  // [s] spent before the last resume
  double top_plane_ = 0.0, top_velocity_ = 0.0, plate_vz_ = 0.0, time_ = 0.0;
  double next_stall_check_ = 0.0, strain_at_stall_check_ = 0.0;  // [s] of shear, [-]: imposed stress only
  Vec3 top_force_{}, bottom_force_{};  // [N] sums since the last sample
  Vec3 top_force_now_{};                // [N] the grains' force on the top plate, last evaluation
  std::size_t force_samples_ = 0, steps_ = 0, compression_steps_ = 0, shear_start_steps_ = 0;
  SampleSeries series_;
  std::vector<Snapshot> snapshots_;
  std::vector<std::string> warnings_;
  std::string stop_reason_;
  std::chrono::steady_clock::time_point start_wall_;
  double start_cpu_ = 0.0, next_progress_ = 0.0, shear_start_wall_ = 0.0;
};

}  // namespace

namespace {

// Calls f(run) on the ShearRun of the scene's contact model, for the given cell and grains.
template <class F>
auto with_shear_run(const Scene& scene, ShearCell cell, core::Particles particles,
                    std::optional<RestartState> restart, const CheckpointControl& control,
                    const std::function<void(const RunProgress&)>& progress, F&& f) {
  const contact::AnyContactModel model =
      contact::make_contact_model(scene_material(scene), scene_friction(scene), scene_time_step(scene));
  return std::visit(
      [&](const auto& mdl) {
        using M = std::decay_t<decltype(mdl)>;
        ShearRun<M> run(scene, std::move(cell), std::move(particles), mdl, progress, restart, control);
        return f(run);
      },
      model);
}

// Builds the cell of the scene and calls f(run).
template <class F>
auto with_shear_run(const Scene& scene, const CheckpointControl& control,
                    const std::function<void(const RunProgress&)>& progress, F&& f) {
  if (scene.threads > 0) omp_set_num_threads(scene.threads);
  core::Particles particles;
  ShearCell cell = build_shear_cell(particles, scene);
  std::optional<RestartState> restart;
  if (!scene.run.start_from.empty()) restart = restore_final_state(particles, cell, scene.run.start_from);
  return with_shear_run(scene, std::move(cell), std::move(particles), restart, control, progress, f);
}

RunOutcome resume_soft_run(const Scene& scene, const CheckpointControl& control,
                           const std::function<void(const RunProgress&)>& progress) {
  if (scene.threads > 0) omp_set_num_threads(scene.threads);
  CheckpointReader in(control.path);
  const int threads = check_checkpoint_header(in, scene, control.path);
  ShearCell cell;
  core::Particles particles;
  {
    Scope c(in, "cell");
    serialize(in, cell);
  }
  {
    Scope e(in, "engine");
    Scope g(in, "particles");
    particles.serialize(in);
  }
  RunOutcome out = with_shear_run(scene, std::move(cell), std::move(particles), std::nullopt, control, progress,
                                  [&](auto& run) { return run.resume(in); });
  if (threads != omp_get_max_threads())
    out.warnings.push_back("resumed on " + std::to_string(omp_get_max_threads()) + " threads from a checkpoint of " +
                           std::to_string(threads) + ": the result is not bit-identical to an uninterrupted run");
  return out;
}

}  // namespace

RunOutcome run_shear_cell(const Scene& scene, const std::function<void(const RunProgress&)>& progress) {
  return run_shear_cell(scene, CheckpointControl{}, false, progress);
}

RunOutcome run_shear_cell(const Scene& scene, const CheckpointControl& control, bool resume,
                          const std::function<void(const RunProgress&)>& progress) {
  const EngineChoice choice = choose_engine(scene);
  RunOutcome out = choice.kind == EngineKind::rigid ? run_rigid_shear_cell(scene, progress, control, resume)
                   : resume ? resume_soft_run(scene, control, progress)
                            : with_shear_run(scene, control, progress, [](auto& run) { return run.run(); });
  if (scene.engine.kind == EngineKind::automatic) out.record.text_attributes["engine_choice"] = choice.reason;
  return out;
}

namespace {

std::string sibling_with_suffix(const std::string& result_file, const std::string& suffix) {
  const std::filesystem::path p(result_file);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

}  // namespace

std::string checkpoint_path_for(const std::string& result_file) {
  return sibling_with_suffix(result_file, ".checkpoint.h5");
}

std::string interrupted_path_for(const std::string& result_file) {
  return sibling_with_suffix(result_file, ".interrupted.h5");
}

void prepare_shear_cell(const Scene& scene, const std::function<void(const ShearStart&)>& use) {
  with_shear_run(scene, CheckpointControl{}, {}, [&](auto& run) {
    use(run.prepare());
    return 0;
  });
}

}  // namespace granrheo::rheometer
