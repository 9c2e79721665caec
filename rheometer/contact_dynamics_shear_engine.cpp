// Contact dynamics behind the shear loop (SPEC §7b): the same cell, rigid grains with enduring
// contacts (core/contact_dynamics_engine.hpp, a template on the non-smooth law, visited once),
// the plates as rigid bodies of frozen grains. Drives are the bodies' free axes, unknowns of
// the same contact problem:
//  - imposed pressure: the top plate's vertical velocity, of mass M_w, loaded by -P Lx Ly;
//  - imposed shear stress: its horizontal velocity, loaded by tau Lx Ly;
//  - imposed volume or rate: nothing free (the plate moves at V_top);
//  - Lees-Edwards: no plates, the images slide at gamma_dot L_z.
// The step is h = time.cd_strain_per_step / gamma_dot. The stress is sigma = (1/V) sum r (x) l / h
// over the central region plus the kinetic part, averaged over every step of a window; the
// plates' forces are the grains' impulses on them over h, averaged likewise.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "contact/nonsmooth_contact.hpp"
#include "core/contact_dynamics_engine.hpp"
#include "rheometer/drive.hpp"
#include "rheometer/scene_physics.hpp"
#include "rheometer/shear_engine.hpp"

namespace granrheo::rheometer {

using core::Vec3;

namespace {

constexpr std::size_t bottom_body = 0, top_body = 1;  // body indices of the plates

// [s] the step: a strain of time.cd_strain_per_step at the scene's (initial) shear rate.
double contact_dynamics_step(const Scene& scene, const ShearCell& cell) {
  return scene.time.cd_strain_per_step / imposed_shear_rate(scene, cell.gap(cell.top_plane));
}

core::ContactDynamicsOptions engine_options(const Scene& scene, const ShearCell& cell) {
  core::ContactDynamicsOptions o;
  o.time_step = contact_dynamics_step(scene, cell);
  o.theta = scene.engine.cd.theta;
  o.skin = scene.time.skin_d * scene.grains.diameter;
  o.detection_distance = 1e-3 * o.skin;
  o.tolerance = scene.engine.cd.tolerance;
  o.max_iterations = scene.engine.cd.max_iterations;
  o.relaxation = scene.engine.cd.relaxation;
  return o;
}

// The plates as bodies (bottom fixed, top at rest to start with) and which grains make them.
std::vector<core::ContactBody> plate_bodies(const Scene& scene, const ShearCell& cell) {
  if (cell.lees_edwards) return {};
  std::vector<core::ContactBody> b(2);
  b[top_body].mass = scene.servo.mass_ratio * cell.top_mass;
  return b;
}

std::vector<std::uint8_t> plate_membership(const ShearCell& cell, std::size_t n) {
  std::vector<std::uint8_t> body(n, 0);
  if (cell.lees_edwards) return body;
  for (std::uint32_t id = 0; id < n; ++id) {
    const Body b = cell.body_of(id);
    if (b == Body::bottom_plate) body[id] = bottom_body + 1;
    if (b == Body::top_plate) body[id] = top_body + 1;
  }
  return body;
}

template <class Law>
class ContactDynamicsShearEngine final : public ShearEngine {
 public:
  ContactDynamicsShearEngine(const Scene& scene, const ShearCell& cell, core::Particles& particles, const Law& law,
                             const std::optional<RestartState>& restart)
      : scene_(scene),
        cell_(cell),
        p_(particles),
        engine_(p_, cell_.box, law, engine_options(scene, cell), plate_bodies(scene, cell),
                plate_membership(cell, particles.size())),
        h_(engine_.time_step()),
        pressure_imposed_(scene.drive.mode == DriveMode::pressure),
        stress_imposed_(scene.drive.stress_imposed()),
        restart_(restart) {
    if (!cell_.lees_edwards && pressure_imposed_) {
      core::ContactBody& top = engine_.bodies()[top_body];
      top.free[2] = true;
      top.external_force.z = -scene.drive.pressure * cell_.area;
    }
  }

  const char* name() const override { return "contact_dynamics"; }
  const core::Particles& particles() const override { return p_; }
  core::Box box() const override { return engine_.box(); }

  // A restart's plate already carries the load (run.start_from).
  bool settles() const override { return !cell_.lees_edwards && pressure_imposed_ && !restart_; }

  SettlingWindow settle(ShearState& state, RunClock& clock) override {
    if (window_step_ == 0) reset_window();
    for (; window_step_ < settling_window; ++window_step_) {
      clock.poll();
      step(state);
    }
    window_step_ = 0;
    settling_steps_ += settling_window;
    SettlingWindow w;
    w.pressure = mean(top_force_).z / cell_.area;
    w.kinetic_energy_per_grain = p_.kinetic_energy() / cell_.free_count;
    // The soft plate's criterion (rheometer/drives/pressure_plate.cpp): the load carried
    // within 2% and the grains quiet.
    const double d = cell_.diameter, pressure = scene_.drive.pressure;
    w.settled = std::abs(w.pressure - pressure) < 0.02 * pressure && w.kinetic_energy_per_grain < 1e-4 * pressure * d * d * d;
    w.exhausted = !w.settled && settling_steps_ >= max_settling_steps;
    if (w.settled || w.exhausted) compression_steps_ = settling_steps_;
    reset_window();
    return w;
  }

  void start_shear(ShearState& state) override {
    const double gap = cell_.gap(state.top_plane);
    const double rate = imposed_shear_rate(scene_, gap);
    state.top_velocity = rate * gap;
    set_initial_shear_profile(p_, cell_, state.top_velocity, gap, restart_);
    if (cell_.lees_edwards) {
      for (Vec3& v : p_.velocity) v.x -= 0.5 * state.top_velocity;  // centred on zero momentum
      engine_.set_lees_edwards(state.top_velocity, 0.0);
    } else {
      core::ContactBody& top = engine_.bodies()[top_body];
      top.velocity.x = state.top_velocity;
      if (stress_imposed_) {
        top.free[0] = true;
        top.external_force.x = scene_.drive.rate_value * cell_.area;  // the grains drag it back
      }
      for (std::size_t i = 0; i < p_.size(); ++i)
        if (cell_.body_of(p_.id[i]) == Body::top_plate) p_.velocity[i] = top.velocity;
    }
    engine_.set_affine_flow(rate, cell_.bottom_plane);
    if (stress_imposed_) watch_.start(scene_);
    shear_start_steps_ = steps_;
    sample_every_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(scene_.run.sample_strain / (rate * h_))));
    window_step_ = 0;
    reset_window();
  }

  bool window_open() const override { return window_step_ > 0; }

  void advance_window(ShearState& state, RunClock& clock) override {
    for (; window_step_ < sample_every_; ++window_step_) {
      clock.poll();
      const double gap = cell_.gap(state.top_plane);
      step(state);
      state.strain += state.top_velocity * h_ / gap;
      state.time += h_;
    }
    window_step_ = 0;
  }

  EngineSample measure(const ShearState&, const LayerSlab& slab, int bins) override {
    EngineSample m;
    m.top_force = mean(top_force_);
    m.bottom_force = mean(bottom_force_);
    m.bulk = measure_bulk(p_, cell_, slab, {}, bins);
    const double steps = static_cast<double>(std::max<std::size_t>(window_steps_, 1));
    for (std::size_t k = 0; k < m.bulk.stress.size(); ++k) m.bulk.stress[k] += stress_sum_[k] / steps;
    m.bulk.contacts_per_grain = contact_stress(p_, cell_, slab, engine_.recorded_contacts()).free_ends / cell_.free_count;
    m.kinetic_energy = p_.kinetic_energy();
    m.max_overlap = engine_.stats().max_overlap_fraction;
    m.mean_overlap = engine_.stats().mean_overlap;
    m.solver_sweeps = static_cast<double>(sweeps_sum_) / steps;
    m.solver_residual = residual_max_;
    reset_window();
    return m;
  }

  void after_sample(ShearState& state) override {
    if (!stress_imposed_) return;
    const double gap = cell_.gap(state.top_plane);
    engine_.set_affine_flow(state.top_velocity / gap, cell_.bottom_plane);
    watch_.check(scene_, state, static_cast<double>(steps_ - shear_start_steps_) * h_, gap);
  }

  std::vector<ContactRow> contact_rows() const override {
    std::vector<ContactRow> rows;
    const auto& contacts = engine_.recorded_contacts();
    const auto& sliding = engine_.recorded_sliding();
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const core::ContactForce& c = contacts[k];
      ContactRow r;
      r.i = p_.id[c.i];
      r.j = p_.id[c.j];
      const Vec3 n = (1.0 / norm(c.branch)) * c.branch;
      r.normal_force = dot(c.force, n);
      r.tangential_force = norm(c.force - r.normal_force * n);
      r.friction_coefficient = engine_.law().friction_coefficient(r.normal_force);
      r.sliding = sliding[k];
      r.branch = {c.branch.x, c.branch.y, c.branch.z};
      r.force = {c.force.x, c.force.y, c.force.z};
      rows.push_back(r);
    }
    return rows;
  }

  void save(CheckpointWriter& out) override { serialize(out); }
  void load(CheckpointReader& in) override { serialize(in); }

  void add_attributes(RunRecord& r, const ShearState&) const override {
    auto& a = r.numeric_attributes;
    const core::ContactDynamicsStats& st = engine_.stats();
    a["time_step"] = h_;
    a["cd_strain_per_step"] = scene_.time.cd_strain_per_step;
    a["cd_tolerance"] = scene_.engine.cd.tolerance;
    a["cd_theta"] = scene_.engine.cd.theta;
    a["cd_sweeps_per_step"] = st.steps ? static_cast<double>(st.sweeps) / static_cast<double>(st.steps) : 0.0;
    a["cd_contact_updates"] = static_cast<double>(st.contact_updates);
    a["cd_friction_resets"] = static_cast<double>(st.friction_resets);
    a["cd_off_graph_contacts"] = static_cast<double>(st.off_graph_contacts);
    a["cd_largest_friction_defect"] = st.largest_friction_defect;
    a["cd_mean_friction_defect"] = st.steps ? st.friction_defect_sum / static_cast<double>(st.steps) : 0.0;
    a["compression_steps"] = static_cast<double>(compression_steps_);
    if (cell_.lees_edwards) a["lees_edwards_offset"] = engine_.box().shear_offset();  // [m] +z image along x, at the end
    if (stress_imposed_) {
      r.text_attributes["rate_control"] = "shear_stress";
      a["imposed_shear_stress"] = scene_.drive.rate_value;
    }
  }

  EngineCost cost() const override {
    EngineCost c;
    c.steps = steps_;
    c.shear_steps = sample_every_ > 0 ? steps_ - shear_start_steps_ : 0;
    c.list_builds = engine_.stats().list_builds;
    c.contact_updates = engine_.stats().contact_updates;
    c.threads = omp_get_max_threads();
    return c;
  }

  std::string failure_hint() const override {
    std::ostringstream msg;
    msg << "; contact dynamics at h = " << h_ << " s (time.cd_strain_per_step = " << scene_.time.cd_strain_per_step
        << "), " << engine_.stats().last_sweeps << " sweeps in the last step";
    return msg.str();
  }

 private:
  static constexpr std::size_t settling_window = 100, max_settling_steps = 50000;

  // One step: the drives' bodies are solved with the grains; the plate's inner plane follows
  // the top body as the grains' positions do, q+ = q- + h (theta V+ + (1 - theta) V-).
  void step(ShearState& state) {
    const bool plates = !cell_.lees_edwards;
    const Vec3 before = plates ? engine_.bodies()[top_body].velocity : Vec3{};
    engine_.record_contacts_at_next_step();
    engine_.step();
    ++steps_;
    ++window_steps_;
    const core::ContactDynamicsStats& st = engine_.stats();
    sweeps_sum_ += static_cast<std::size_t>(st.last_sweeps);
    residual_max_ = std::max(residual_max_, st.last_change);
    if (sample_every_ > 0) {  // the window's stress, every step (the settling stage needs none)
      const LayerSlab slab{cell_.bottom_plane, state.top_plane,
                           plates ? scene_.run.central_exclusion_d * cell_.diameter : 0.0};
      const ContactStress c = contact_stress(p_, cell_, slab, engine_.recorded_contacts());
      for (std::size_t k = 0; k < stress_sum_.size(); ++k) stress_sum_[k] += c.stress[k];
    }
    if (!plates) return;
    const core::ContactBody& top = engine_.bodies()[top_body];
    const double theta = scene_.engine.cd.theta;
    state.top_plane += h_ * (theta * top.velocity.z + (1.0 - theta) * before.z);
    state.plate_vz = top.velocity.z;
    if (stress_imposed_ && sample_every_ > 0) state.top_velocity = top.velocity.x;
    top_force_ += (1.0 / h_) * top.impulse_from_grains;
    bottom_force_ += (1.0 / h_) * engine_.bodies()[bottom_body].impulse_from_grains;
  }

  void reset_window() {
    top_force_ = bottom_force_ = {};
    stress_sum_ = {};
    window_steps_ = sweeps_sum_ = 0;
    residual_max_ = 0.0;
  }

  Vec3 mean(const Vec3& sum) const { return (1.0 / static_cast<double>(std::max<std::size_t>(window_steps_, 1))) * sum; }

  template <class Archive>
  void serialize(Archive& ar) {
    {
      Scope g(ar, "particles");
      p_.serialize(ar);
    }
    {
      Scope e(ar, "contact_dynamics");
      engine_.serialize(ar);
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
    ar("stress_sum", stress_sum_);
    ar("window_steps", window_steps_);
    ar("sweeps_sum", sweeps_sum_);
    ar("residual_max", residual_max_);
    if (stress_imposed_) watch_.serialize(ar);
    if constexpr (Archive::loading) {
      // The free axes the shear stage set (the bodies' velocities came with the engine).
      if (!cell_.lees_edwards && stress_imposed_ && sample_every_ > 0) {
        core::ContactBody& top = engine_.bodies()[top_body];
        top.free[0] = true;
        top.external_force.x = scene_.drive.rate_value * cell_.area;
      }
    }
  }

  const Scene& scene_;
  const ShearCell& cell_;
  core::Particles& p_;
  core::ContactDynamicsEngine<Law> engine_;
  double h_;
  bool pressure_imposed_, stress_imposed_;
  std::optional<RestartState> restart_;  // run.start_from
  StallWatch watch_;
  std::size_t window_step_ = 0, sample_every_ = 0, settling_steps_ = 0, compression_steps_ = 0;
  std::size_t steps_ = 0, shear_start_steps_ = 0;
  Vec3 top_force_{}, bottom_force_{};  // [N] sums over the window's steps
  std::array<double, 6> stress_sum_{};  // [Pa] contact stress summed over the window's steps
  std::size_t window_steps_ = 0, sweeps_sum_ = 0;
  double residual_max_ = 0.0;
};

}  // namespace

std::unique_ptr<ShearEngine> make_contact_dynamics_shear_engine(const Scene& scene, const ShearCell& cell,
                                                                core::Particles& particles,
                                                                const std::optional<RestartState>& restart) {
  const double h = contact_dynamics_step(scene, cell);
  const contact::AnyNonSmoothContact law = contact::make_nonsmooth_contact(scene.friction, scene_material(scene), h);
  return std::visit(
      [&](const auto& l) -> std::unique_ptr<ShearEngine> {
        using L = std::decay_t<decltype(l)>;
        return std::make_unique<ContactDynamicsShearEngine<L>>(scene, cell, particles, l, restart);
      },
      law);
}

}  // namespace granrheo::rheometer
