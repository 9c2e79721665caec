// The event-driven engine behind the shear loop (SPEC §7): the same cell and plates, made of
// the same frozen grains, at imposed volume, with Walton's collision rule. The stress is the
// collisional momentum transfer plus the kinetic part. Between windows the engine is
// synchronized, so the loop polls, samples and checkpoints there.
//
// Imposed pressure is not offered (its capability row): a plate under a constant load between
// events would need its own parabolic trajectory in every collision prediction with its grains
// and a collision rule for a body of finite mass made of many grains (each plate-grain
// collision changes the velocity of the whole plate, invalidating every prediction of every
// grain near it). The rigid limit's pressure-imposed laws follow exactly from a volume sweep
// instead (SPEC §7): P = rho d^2 gamma_dot^2 f1(phi), tau = rho d^2 gamma_dot^2 f2(phi), so that
// I = f1(phi)^(-1/2) and mu = f2/f1 (meanfield/rigid_volume_imposed.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "contact/rough_collision.hpp"
#include "core/event_driven_engine.hpp"
#include "rheometer/scene_physics.hpp"
#include "rheometer/shear_engine.hpp"

namespace granrheo::rheometer {

using core::Vec3;

namespace {

class RigidShearEngine final : public ShearEngine {
 public:
  RigidShearEngine(const Scene& scene, const ShearCell& cell, core::Particles& particles)
      : scene_(scene),
        cell_(cell),
        p_(particles),
        rule_(contact::make_rough_collision(scene_material(scene), scene.friction, scene.engine.collision)) {
    const double gap = cell_.gap(cell_.top_plane);
    rate_ = imposed_shear_rate(scene_, gap);
    window_ = scene_.run.sample_strain / rate_;
  }

  const char* name() const override { return "rigid"; }
  const core::Particles& particles() const override { return p_; }
  core::Box box() const override { return cell_.box; }
  bool settles() const override { return false; }
  SettlingWindow settle(ShearState&, RunClock&) override { return {.settled = true}; }

  void start_shear(ShearState& state) override {
    state.top_velocity = rate_ * cell_.gap(cell_.top_plane);
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const Body b = cell_.body_of(p_.id[i]);
      if (b == Body::top_plate) p_.velocity[i] = {state.top_velocity, 0.0, 0.0};
      else if (b == Body::free) p_.velocity[i] = {rate_ * (p_.position[i].z - cell_.bottom_plane), 0.0, 0.0};
      else p_.velocity[i] = {};
    }
    // Wall-free: the +z image slides at V_top = gamma_dot h; the flow is centred on zero momentum.
    if (cell_.lees_edwards)
      for (Vec3& v : p_.velocity) v.x -= 0.5 * state.top_velocity;
    make_engine(state.top_velocity, 0.0, scene_.engine.list_shell);
  }

  bool window_open() const override { return false; }

  void advance_window(ShearState& state, RunClock& clock) override {
    clock.poll_window();
    engine_->advance_to(window_);
    engine_->synchronize();
    state.strain += scene_.run.sample_strain;
    state.time += window_;
  }

  EngineSample measure(const ShearState&, const LayerSlab& slab, int bins) override {
    const std::vector<core::CollisionRecord> collisions = engine_->take_collisions();
    Vec3 top{}, bottom{};  // [N s] momentum the grains gave each plate
    for (const core::CollisionRecord& c : collisions) {
      const Body bi = cell_.body_of(p_.id[c.i]), bj = cell_.body_of(p_.id[c.j]);
      if (bi == Body::top_plate) top += c.impulse;
      if (bj == Body::top_plate) top -= c.impulse;
      if (bi == Body::bottom_plate) bottom += c.impulse;
      if (bj == Body::bottom_plate) bottom -= c.impulse;
    }
    EngineSample m;
    m.top_force = (1.0 / window_) * top;
    m.bottom_force = (1.0 / window_) * bottom;
    m.bulk = measure_bulk(p_, cell_, slab, {}, bins);
    add_collision_stress(m.bulk, cell_, slab, collisions, window_);
    m.kinetic_energy = p_.kinetic_energy();
    return m;  // contacts are instantaneous in the rigid limit: no overlap, no contact number
  }

  void after_sample(ShearState&) override {}
  std::vector<ContactRow> contact_rows() const override { return {}; }

  void save(CheckpointWriter& out) override {
    {
      Scope g(out, "particles");
      p_.serialize(out);
    }
    out("lees_edwards_offset", engine_->shear_offset());
    out("list_shell_d", engine_->list_shell());
    Scope e(out, "event_driven");
    engine_->serialize(out);
  }

  // A resumed Lees-Edwards cell starts from the images' offset at the checkpoint (the grains,
  // loaded by the loop, are mapped into the box with it), and the engine with the shell it
  // had (an auto shell chosen again from the resumed state could differ).
  void load(CheckpointReader& in) override {
    double offset = 0.0, shell = 0.0;  // [m], [largest diameters]
    in("lees_edwards_offset", offset);
    in("list_shell_d", shell);
    make_engine(rate_ * cell_.gap(cell_.top_plane), offset, shell);
    Scope e(in, "event_driven");
    engine_->serialize(in);
  }

  void add_attributes(RunRecord& r, const ShearState& state) const override {
    const core::EventDrivenStats& st = engine_->stats();
    auto& a = r.numeric_attributes;
    a["collisions"] = static_cast<double>(st.collisions);
    a["collisions_per_grain_per_strain"] =
        static_cast<double>(st.collisions) * 2.0 / cell_.free_count / std::max(state.strain, scene_.run.sample_strain);
    a["tc_elastic_fraction"] = st.collisions ? static_cast<double>(st.elastic_collisions) / st.collisions : 0.0;
    a["sliding_fraction"] = st.collisions ? static_cast<double>(st.sliding_collisions) / st.collisions : 0.0;
    a["list_rebuilds"] = static_cast<double>(st.list_rebuilds);
    a["list_shell_d"] = engine_->list_shell();  // [largest diameters] the shell in use
    if (cell_.lees_edwards) a["lees_edwards_offset"] = engine_->shear_offset();  // [m] +z image along x, at the end
  }

  EngineCost cost() const override {
    EngineCost c;
    c.event_driven = true;
    c.events = engine_ ? engine_->stats().collisions : 0;
    c.list_builds = engine_ ? engine_->stats().list_rebuilds : 0;
    return c;
  }

  std::string failure_hint() const override {
    if (!rule_.params().tc_keeps_friction) return {};
    std::ostringstream msg;
    msg << "; TC-elastic collisions were frictional: raise engine.tc_smooth_below ("
        << scene_.engine.collision.tc_smooth_fraction << " of t_c) or set engine.tc_friction = false";
    return msg.str();
  }

 private:
  void make_engine(double top_velocity, double offset, double shell) {
    engine_ = std::make_unique<core::EventDrivenEngine>(
        p_, cell_.box, rule_,
        core::EventDrivenOptions{.shell = shell,
                                 .record_collisions = true,
                                 .shear_velocity = cell_.lees_edwards ? top_velocity : 0.0,
                                 .shear_offset = offset});
  }

  const Scene& scene_;
  const ShearCell& cell_;
  core::Particles& p_;
  contact::RoughCollision rule_;
  double rate_ = 0.0, window_ = 0.0;  // [1/s], [s] between samples
  std::unique_ptr<core::EventDrivenEngine> engine_;
};

}  // namespace

std::unique_ptr<ShearEngine> make_rigid_shear_engine(const Scene& scene, const ShearCell& cell,
                                                     core::Particles& particles) {
  return std::make_unique<RigidShearEngine>(scene, cell, particles);
}

}  // namespace granrheo::rheometer
