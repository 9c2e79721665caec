// The soft-sphere engine behind the shear loop: Hertz-Mindlin grains (core/soft_sphere_engine.hpp,
// a template on the contact model, visited once when the run is built), the plates as rigid
// bodies of frozen grains, and the scene's drives acting before every step.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "contact/model_choice.hpp"
#include "core/soft_sphere_engine.hpp"
#include "rheometer/drive.hpp"
#include "rheometer/plates.hpp"
#include "rheometer/scene_physics.hpp"
#include "rheometer/shear_engine.hpp"

namespace granrheo::rheometer {

using core::Vec3;

namespace {

template <class Model>
class SoftShearEngine final : public ShearEngine, public DriveHost {
 public:
  SoftShearEngine(const Scene& scene, const ShearCell& cell, core::Particles& particles, const Model& model,
                  const std::optional<RestartState>& restart)
      : scene_(scene),
        cell_(cell),
        p_(particles),
        dt_(scene_time_step(scene)),
        engine_(p_, cell_.box, model, engine_options()),
        plates_(cell_, scene_material(scene), Model::has_friction),
        restart_(restart),
        drives_(make_drives(scene, restart.has_value())) {
    plates_.refresh(p_, engine_.neighbor_list().pairs(), engine_.list_builds());
    top_force_now_ = plates_.force(p_, Body::top_plate);
  }

  // The drives are prepared when the loop's state exists (the plate's height).
  void prepare(ShearState& state) {
    for (auto& d : drives_) d->prepare(*this, state);
  }

  const char* name() const override { return "soft"; }
  const core::Particles& particles() const override { return p_; }
  core::Box box() const override { return engine_.box(); }

  bool settles() const override {
    return std::any_of(drives_.begin(), drives_.end(), [](const auto& d) { return d->settles(); });
  }

  SettlingWindow settle(ShearState& state, RunClock& clock) override {
    if (window_step_ == 0) {
      top_force_ = bottom_force_ = {};
      force_samples_ = 0;
    }
    for (; window_step_ < settling_window; ++window_step_) {
      clock.poll();
      step(state, ShearStage::settling);
    }
    window_step_ = 0;
    settling_steps_ += settling_window;
    SettlingWindow w;
    w.pressure = take_mean_force(top_force_).z / cell_.area;
    bottom_force_ = {};
    force_samples_ = 0;
    w.kinetic_energy_per_grain = p_.kinetic_energy() / cell_.free_count;
    w.settled = std::all_of(drives_.begin(), drives_.end(),
                            [&](const auto& d) { return d->settled(w.pressure, w.kinetic_energy_per_grain); });
    w.exhausted = !w.settled && settling_steps_ >= max_settling_steps;
    if (w.settled || w.exhausted) compression_steps_ = settling_steps_;
    return w;
  }

  void start_shear(ShearState& state) override {
    const double gap = cell_.gap(state.top_plane);
    state.top_velocity = imposed_shear_rate(scene_, gap) * gap;
    set_initial_shear_profile(p_, cell_, state.top_velocity, gap, restart_);
    plates_.set_velocity(p_, Body::top_plate, {state.top_velocity, 0.0, 0.0});
    engine_.set_affine_flow(state.top_velocity / gap, cell_.bottom_plane);
    // Wall-free shear: the images above move at V = gamma_dot h, as the plate would.
    if (cell_.lees_edwards) engine_.set_lees_edwards(state.top_velocity, 0.0);
    for (auto& d : drives_) d->start_shear(*this, state);
    shear_start_steps_ = steps_;
    window_step_ = 0;
    const double rate = state.top_velocity / gap;
    sample_every_ = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::llround(scene_.run.sample_strain / (rate * dt_))));
    top_force_ = bottom_force_ = {};
    force_samples_ = 0;
  }

  bool window_open() const override { return window_step_ > 0; }

  void advance_window(ShearState& state, RunClock& clock) override {
    for (; window_step_ < sample_every_; ++window_step_) {
      clock.poll();
      if (window_step_ + 1 == sample_every_) engine_.record_contacts_at_next_evaluation();
      step(state, ShearStage::shear);
      state.strain += state.top_velocity * dt_ / cell_.gap(state.top_plane);
      state.time += dt_;
    }
    window_step_ = 0;
  }

  EngineSample measure(const ShearState&, const LayerSlab& slab, int bins) override {
    EngineSample m;
    m.top_force = take_mean_force(top_force_);
    m.bottom_force = take_mean_force(bottom_force_);
    force_samples_ = 0;
    m.bulk = measure_bulk(p_, cell_, slab, engine_.recorded_contacts(), bins);
    m.kinetic_energy = p_.kinetic_energy();
    m.max_overlap = engine_.stats().max_overlap_fraction;
    return m;
  }

  void after_sample(ShearState& state) override {
    for (auto& d : drives_) d->check(*this, state);
  }

  std::vector<ContactRow> contact_rows() const override {
    std::vector<ContactRow> rows;
    for (const auto& list : engine_.recorded_contacts())
      for (const core::ContactForce& c : list) rows.push_back(contact_row(c));
    return rows;
  }

  void save(CheckpointWriter& out) override { serialize(out); }
  void load(CheckpointReader& in) override {
    serialize(in);
    plates_.invalidate();
    plates_.refresh(p_, engine_.neighbor_list().pairs(), engine_.list_builds());
  }

  void add_attributes(RunRecord& r, const ShearState&) const override {
    auto& a = r.numeric_attributes;
    if (cell_.lees_edwards) a["lees_edwards_offset"] = engine_.box().shear_offset();  // [m] +z image along x, at the end
    for (const auto& d : drives_) d->add_attributes(r);
    a["time_step"] = dt_;
    a["compression_steps"] = static_cast<double>(compression_steps_);
  }

  EngineCost cost() const override {
    EngineCost c;
    c.steps = steps_;
    c.shear_steps = shear_started() ? steps_ - shear_start_steps_ : 0;
    c.list_builds = engine_.list_builds();
    for (const auto& d : drives_) c.servo_evaluations += d->servo_evaluations();
    c.threads = omp_get_max_threads();
    return c;
  }

  std::string failure_hint() const override { return {}; }

  // DriveHost
  const Scene& scene() const override { return scene_; }
  const ShearCell& cell() const override { return cell_; }
  double time_step() const override { return dt_; }
  std::size_t steps() const override { return steps_; }
  std::size_t shear_start_step() const override { return shear_start_steps_; }
  double max_step_fraction() const override { return engine_.options().max_step_fraction; }
  Vec3 top_force_now() const override { return top_force_now_; }
  LayerResponse top_response(double force, int axis) const override {
    const auto& list = std::as_const(engine_).neighbor_list();
    return plates_.top_response(p_, engine_.box(), force, axis, list.touching());
  }
  double box_normal_stress() const override {
    double kinetic = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i) kinetic += p_.mass[i] * p_.velocity[i].z * p_.velocity[i].z;
    return (engine_.contact_virial_zz() + kinetic) / engine_.box().volume();
  }
  void set_box_height(double height) override { engine_.set_box_height(height); }
  void set_shear_velocity(double velocity) override { engine_.set_shear_velocity(velocity); }
  void set_affine_flow(double rate) override { engine_.set_affine_flow(rate, cell_.bottom_plane); }

 private:
  static constexpr std::size_t settling_window = 500, max_settling_steps = 200000;

  core::EngineOptions engine_options() const {
    core::EngineOptions o;
    o.time_step = dt_;
    o.skin = scene_.time.skin_d * scene_.grains.diameter;
    o.frozen_grain_own_mass = scene_.cell.plate_grain_own_mass;
    return o;
  }

  bool shear_started() const { return sample_every_ > 0; }

  // One DEM step: the drives move the plate (or the box), the plates move as rigid bodies,
  // and their forces are summed for the window's mean. A Lees-Edwards box has no plates.
  void step(ShearState& state, ShearStage stage) {
    for (auto& d : drives_) d->before_step(*this, state, stage);
    if (cell_.lees_edwards) {
      engine_.step();
      ++steps_;
      return;
    }
    plates_.set_velocity(p_, Body::top_plate, {state.top_velocity, 0.0, state.plate_vz});
    engine_.step();
    ++steps_;
    plates_.refresh(p_, engine_.neighbor_list().pairs(), engine_.list_builds());
    top_force_now_ = plates_.force(p_, Body::top_plate);
    top_force_ += top_force_now_;
    bottom_force_ += plates_.force(p_, Body::bottom_plate);
    ++force_samples_;
  }

  Vec3 take_mean_force(Vec3& sum) {
    const Vec3 m = (1.0 / std::max<std::size_t>(force_samples_, 1)) * sum;
    sum = {};
    return m;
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

  template <class Archive>
  void serialize(Archive& ar) {
    engine_.serialize(ar);
    for (std::size_t k = 0; k < drives_.size(); ++k) {
      Scope drive(ar, "drive" + std::to_string(k));
      if constexpr (Archive::loading) drives_[k]->load(ar);
      else drives_[k]->save(ar);
    }
    Scope run(ar, "stepping");
    ar("window_step", window_step_);
    ar("sample_every", sample_every_);
    ar("settling_steps", settling_steps_);
    ar("compression_steps", compression_steps_);
    ar("steps", steps_);
    ar("shear_start_steps", shear_start_steps_);
    ar("top_force", top_force_);
    ar("bottom_force", bottom_force_);
    ar("top_force_now", top_force_now_);
    ar("force_samples", force_samples_);
  }

  const Scene& scene_;
  const ShearCell& cell_;
  core::Particles& p_;
  double dt_;
  core::SoftSphereEngine<Model> engine_;
  Plates plates_;
  std::optional<RestartState> restart_;
  std::vector<std::unique_ptr<Drive>> drives_;
  // Where the stepping is: the current window's finished steps, the shear's steps per sample
  // (0 before the shear), the settling stage's steps.
  std::size_t window_step_ = 0, sample_every_ = 0, settling_steps_ = 0, compression_steps_ = 0;
  std::size_t steps_ = 0, shear_start_steps_ = 0;
  Vec3 top_force_{}, bottom_force_{};  // [N] sums since the last sample
  Vec3 top_force_now_{};               // [N] the grains' force on the top plate, last evaluation
  std::size_t force_samples_ = 0;
};

}  // namespace

std::unique_ptr<ShearEngine> make_soft_shear_engine(const Scene& scene, const ShearCell& cell, core::Particles& particles,
                                                    const std::optional<RestartState>& restart, ShearState& state) {
  const contact::AnyContactModel model =
      contact::make_contact_model(scene_material(scene), scene.friction, scene_time_step(scene));
  return std::visit(
      [&](const auto& mdl) -> std::unique_ptr<ShearEngine> {
        using M = std::decay_t<decltype(mdl)>;
        auto engine = std::make_unique<SoftShearEngine<M>>(scene, cell, particles, mdl, restart);
        engine->prepare(state);
        return engine;
      },
      model);
}

}  // namespace granrheo::rheometer
