#pragma once
// Contact dynamics (Moreau-Jean), SPEC §7b: rigid grains with enduring contacts, one implicit
// step h that does not depend on any stiffness.
//
// One step:
//  1. Free velocities v_free = v^- + h a (a: a body acceleration, test-only gravity) and, for
//     the rigid bodies made of frozen grains (plates), V_free = V^- + h F_ext / M on their free axes.
//  2. Contacts predicted over the step: every listed pair whose gap g, closed at the free
//     normal velocity for a whole step, becomes negative (g + h min(u_n, 0) < 0).
//  3. Each contact gets the floor w of its normal velocity after the step: w = -e u_n^- at an
//     impact (a new contact approaching at u_n^- < 0; Newton's law), w = 0 where it persists
//     (e = 0), w = -g/h where a persisting or pushed contact is still open by g > 0 (it may
//     close within the step). Impulses start from the last step's (warm start).
//  4. Nonlinear Gauss-Seidel: each contact's exact local solve (contact/nonsmooth_contact.hpp)
//     with every other impulse held, its change applied to both grains' velocities and spins at
//     once; after every sweep the bodies' free velocity components take a step towards their
//     own equation M (V - V_free) = sum of the grains' impulses on them (the body's block of
//     the same problem, damped by its contacts' response: update_bodies()). Converged when a
//     sweep changed the grains' and bodies' momenta by less than `tolerance` times the sum of
//     the impulses (the impulses' own change is reported beside: in a hyperstatic packing they
//     drift along forces the rigid limit leaves undetermined).
//  5. Positions q^+ = q^- + h (theta v^+ + (1 - theta) v^-); spheres need no orientation.
//
// Two threads: the grains are kept sorted along the cells (re-sorted at every list build), so
// that the first and second halves of the arrays are two slabs of the cell. Each step's
// contacts fall in three groups: those whose free grains all lie in the first half, those in
// the second, and the interface between them. The two halves are swept in parallel (each in
// list order, sharing no free grain), then the interface on one thread: a Gauss-Seidel sweep
// in a fixed order, with two waits. The halves, the order and every sum do not depend on the
// thread count, so neither does the result: bit for bit. (Colouring the contacts instead, a
// wait after each colour, took 5.47 s on two threads for 4.88 s on one: quick cell, 500 steps.
// Four slabs swept in two parallel phases, the even pairs then the odd ones, with no contact on
// one thread: slower, each thread then touching three of the four slabs' grains, 1.53-1.66 times
// faster on two threads than on one against 1.83-1.97 for the halves, 10,464 grains.)
#include <omp.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

#include "core/box.hpp"
#include "core/errors.hpp"
#include "core/neighbor_list.hpp"
#include "core/particles.hpp"
#include "core/contact_force.hpp"
#include "core/vec3.hpp"

namespace granrheo::core {

/// A contact's impulse [N s] on grain i at the last step, global components: the warm start.
struct ImpulseHistory {
  Vec3 impulse{};
  bool active() const { return impulse.x != 0.0 || impulse.y != 0.0 || impulse.z != 0.0; }
  ImpulseHistory swapped() const { return {-1.0 * impulse}; }
};

/// A rigid body of frozen grains (a rheometer plate) translating at `velocity`; each axis
/// flagged free is an unknown of the contact problem, of mass `mass` loaded by `external_force`.
struct ContactBody {
  Vec3 velocity{};                  ///< [m/s]
  std::array<bool, 3> free{};       ///< axes whose velocity the contact problem solves
  double mass = 0.0;                ///< [kg], used on free axes
  Vec3 external_force{};            ///< [N] on free axes
  Vec3 impulse_from_grains{};       ///< [N s] the grains' impulse on the body over the last step (output)
};

struct ContactDynamicsOptions {
  double time_step = 0.0;          ///< [s] h
  double theta = 0.5;              ///< [-] in [0.5, 1]
  double skin = 0.0;               ///< [m] Verlet skin
  double tolerance = 1e-6;         ///< [-] relative change of the impulses in a sweep
  int max_iterations = 10000;      ///< sweeps per step before the step fails
  Vec3 body_acceleration{};        ///< [m/s^2] on free grains (test-only gravity)
  double max_step_fraction = 0.5;  ///< [radii] the farthest a grain may move in one step
  /// [-] in (0, 1]: each local solve moves the impulse this fraction of the way to its exact
  /// solution (1: plain Gauss-Seidel; below 1 damps the cycles friction can make)
  double relaxation = 1.0;
  /// [-] the largest interpenetration (of the smaller diameter) a step may start from: rigid
  /// grains interpenetrate by O(h u) at impacts and persist there while they flow; beyond this
  /// the drive is forcing more than the contacts can hold (a jammed packing) and the run stops.
  double max_overlap_fraction = 0.05;
  /// [m] pairs whose gap, closed at their normal velocity for a step, stays below this are
  /// contacts of the step. An open contact's floor -g/h lets it close: a larger distance
  /// costs contacts, not accuracy. Touching grains (g = 0 to round-off) need it > 0.
  double detection_distance = 0.0;
};

struct ContactDynamicsStats {
  std::size_t steps = 0;
  std::size_t sweeps = 0;            ///< Gauss-Seidel sweeps, all steps
  std::size_t contact_updates = 0;   ///< local solves, all steps
  std::size_t list_builds = 0;
  std::size_t contacts = 0;          ///< contacts of the last step
  std::size_t interface_contacts = 0;  ///< contacts of the last step between the two halves
  std::size_t relaxed_steps = 0;       ///< retries of steps that did not converge (solve_step())
  int last_sweeps = 0;               ///< sweeps of the last step (its retries and rounds included)
  /// [-] the convergence measure of the last sweep of the last step: the grains' (and bodies')
  /// momentum changed by the sweep, sum m |dv| + I |dw| / R, over the sum of the impulses |r|
  double last_change = 0.0;
  /// [-] the impulses' change in that sweep, sum |dr| / sum |r|: in a hyperstatic packing the
  /// impulses drift along the null space of the Delassus operator (forces the rigid limit leaves
  /// undetermined) while no grain's velocity changes, so this is reported, not the criterion
  double last_impulse_change = 0.0;
  /// A force-dependent law: contacts set back onto mu_p's graph after a converged solve, and
  /// those still off it after the last round (accepted as they are), all steps
  std::size_t friction_resets = 0;
  std::size_t off_graph_contacts = 0;
  /// [-] the sliding contacts' friction impulse off the graph, sum |mu - graph| r_n over
  /// sum mu r_n: the last step's, and the largest of all steps
  double friction_defect = 0.0;
  double largest_friction_defect = 0.0;
  double friction_defect_sum = 0.0;  ///< [-] the steps' friction_defect summed (mean: / steps)
  double mean_overlap = 0.0;         ///< [-] mean max(0, -g) / d over the last step's contacts
  double max_overlap_fraction = 0.0; ///< [-] largest -g / min(d_i, d_j) there
};

template <class Law>
class ContactDynamicsEngine {
 public:
  static constexpr bool friction = Law::has_friction;

  /// body_by_id[id] is 0 for a grain of no body, k for body k - 1 (frozen grains only).
  ContactDynamicsEngine(Particles& particles, const Box& box, const Law& law, const ContactDynamicsOptions& opt,
                        std::vector<ContactBody> bodies = {}, std::vector<std::uint8_t> body_by_id = {})
      : p_(particles), box_(box), law_(law), opt_(opt), list_(opt.skin), bodies_(std::move(bodies)),
        body_by_id_(std::move(body_by_id)) {
    require(opt.time_step > 0.0, "contact-dynamics time step", opt.time_step, "> 0 s");
    require(opt.theta >= 0.5 && opt.theta <= 1.0, "engine.cd_theta", opt.theta, "in [0.5, 1]");
    require(opt.skin > 0.0, "neighbour skin", opt.skin, "> 0 m");
    require(opt.tolerance > 0.0, "engine.cd_tolerance", opt.tolerance, "> 0");
    require(opt.max_iterations >= 1, "engine.cd_max_iterations", opt.max_iterations, ">= 1");
    require(opt.relaxation > 0.0 && opt.relaxation <= 1.0, "engine.cd_relaxation", opt.relaxation, "in (0, 1]");
    require(opt.detection_distance > 0.0 && opt.detection_distance < opt.skin, "contact detection distance",
            opt.detection_distance, "in (0, skin) m");
    if (body_by_id_.empty()) body_by_id_.assign(p_.size(), 0);
    for (double r : p_.radius) max_radius_ = std::max(max_radius_, r);
    rebuild(true);
  }

  const Box& box() const { return box_; }
  const ContactDynamicsOptions& options() const { return opt_; }
  const Law& law() const { return law_; }
  const ContactDynamicsStats& stats() const { return stats_; }
  std::vector<ContactBody>& bodies() { return bodies_; }
  const std::vector<ContactBody>& bodies() const { return bodies_; }
  double time_step() const { return opt_.time_step; }

  /// Lees-Edwards images (Box::set_lees_edwards), the rebuild test's mean flow, as in the soft engine.
  void set_lees_edwards(double velocity, double offset) { box_.set_lees_edwards(velocity, offset); }
  void set_affine_flow(double rate, double origin_z) {
    affine_rate_ = rate;
    affine_origin_z_ = origin_z;
  }
  /// The next step also records every contact with its mean force r / h (recorded_contacts()).
  void record_contacts_at_next_step() { record_next_ = true; }
  const std::vector<ContactForce>& recorded_contacts() const { return recorded_; }
  /// [-] mu_p and sliding flag of recorded contact k (same order as recorded_contacts()).
  const std::vector<std::uint8_t>& recorded_sliding() const { return recorded_sliding_; }

  /// The contacts of a step, structure of arrays (the problem and its solution, for tests
  /// and diagnostics).
  struct StepContacts {
    std::vector<std::uint32_t> i, j, entry;
    std::vector<Vec3> normal;       // unit, from j to i
    std::vector<Vec3> branch;       // [m] x_i - x_j (minimum image)
    std::vector<double> shift;      // [m/s] Lees-Edwards: v_rel.x -= shift
    std::vector<double> arm_i, arm_j;  // [m] centre to contact point, R + g/2: they sum to |x_i - x_j|
    std::vector<double> wn, wt;     // [1/kg] Delassus diagonal
    std::vector<double> inv_wn, inv_wt;  // [kg] their inverses
    std::vector<double> floor;      // [m/s]
    std::vector<double> rn;         // [N s]
    std::vector<Vec3> rt;           // [N s]
    std::vector<double> change;     // [N s] |delta r| of the last sweep
    std::vector<std::uint8_t> sliding;
    std::vector<std::int16_t> body_i, body_j;  // body index of a grain, -1 none
    std::vector<typename Law::SweepState> state;  // the law's own state over the sweeps (a filled jump)
    void clear() {
      for (auto* v : {&i, &j, &entry}) v->clear();
      for (auto* v : {&normal, &branch, &rt}) v->clear();
      for (auto* v : {&shift, &arm_i, &arm_j, &wn, &wt, &inv_wn, &inv_wt, &floor, &rn, &change}) v->clear();
      sliding.clear(), body_i.clear(), body_j.clear(), state.clear();
    }
    std::size_t size() const { return i.size(); }
  };

  /// The last step's contacts and the velocities it started from (before the body force).
  const StepContacts& last_contacts() const { return c_; }
  const std::vector<Vec3>& velocity_before_step() const { return old_velocity_; }
  const std::vector<Vec3>& spin_before_step() const { return old_spin_; }
  /// The impulses the last step's sweeps started from (the warm start), per contact of last_contacts().
  const std::vector<double>& warm_normal_impulses() const { return warm_rn_; }
  const std::vector<Vec3>& warm_tangential_impulses() const { return warm_rt_; }

  /// One Moreau-Jean step. Throws SimulationError when the solver does not converge within
  /// max_iterations sweeps (naming the contacts that changed most) or a grain moves too far.
  void step() {
    if (needs_rebuild()) rebuild(true);  // re-sorted: the halves stay two slabs
    const double h = opt_.time_step;
    const std::size_t n = p_.size();
    old_velocity_ = p_.velocity;
    if constexpr (friction) old_spin_ = p_.angular_velocity;
    for (std::size_t i = 0; i < n; ++i)
      if (!p_.frozen[i]) p_.velocity[i] += h * opt_.body_acceleration;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      ContactBody& body = bodies_[b];
      body_old_velocity_[b] = body.velocity;
      for (int a = 0; a < 3; ++a)
        if (body.free[a]) body.velocity[a] += h * body.external_force[a] / body.mass;
      body_free_velocity_[b] = body.velocity;
      set_body_velocity(b);
    }
    gather_contacts();
    partition_contacts();
    solve_step();
    finish_step();
  }

  /// Saves or loads the state between steps (Archive: rheometer/checkpoint_archive.hpp).
  template <class Archive>
  void serialize(Archive& ar) {
    list_.serialize(ar, p_.size());
    ar("build_position", build_position_);
    ar("steps_since_build", steps_since_build_);
    double offset = box_.shear_offset(), velocity = box_.shear_velocity();
    ar("shear_offset", offset);
    ar("shear_velocity", velocity);
    if constexpr (Archive::loading)
      if (box_.sheared()) box_.set_lees_edwards(velocity, offset);
    std::vector<Vec3> bv, bi;
    for (const ContactBody& b : bodies_) bv.push_back(b.velocity), bi.push_back(b.impulse_from_grains);
    ar("body_velocity", bv);
    ar("body_impulse", bi);
    if constexpr (Archive::loading) {
      if (bv.size() != bodies_.size() || bi.size() != bodies_.size())
        throw InputError("checkpoint: the contact-dynamics bodies do not match the scene (damaged file)");
      for (std::size_t b = 0; b < bodies_.size(); ++b) bodies_[b].velocity = bv[b], bodies_[b].impulse_from_grains = bi[b];
      refresh_bodies();
    }
    ar("record_next", record_next_);
    ar("affine_rate", affine_rate_);
    ar("affine_origin_z", affine_origin_z_);
    ar("cd_stats", stats_);
  }

 private:
  void rebuild(bool resort) {
    list_.rebuild(p_, box_, resort);
    build_position_ = p_.position;
    steps_since_build_ = 0;
    refresh_bodies();
    ++stats_.list_builds;
  }

  // Which slots hold each body's grains (after a build's re-sort or a load).
  void refresh_bodies() {
    body_slot_.assign(p_.size(), -1);
    body_grains_.assign(bodies_.size(), {});
    for (std::size_t s = 0; s < p_.size(); ++s) {
      const std::uint32_t id = p_.id[s];
      const int b = id < body_by_id_.size() ? body_by_id_[id] : 0;
      if (b > 0 && p_.frozen[s] && static_cast<std::size_t>(b) <= bodies_.size()) {
        body_slot_[s] = static_cast<std::int16_t>(b - 1);
        body_grains_[static_cast<std::size_t>(b - 1)].push_back(static_cast<std::uint32_t>(s));
      }
    }
    body_old_velocity_.resize(bodies_.size());
    body_free_velocity_.resize(bodies_.size());
  }

  void set_body_velocity(std::size_t b) {
    for (std::uint32_t s : body_grains_[b]) p_.velocity[s] = bodies_[b].velocity;
  }

  // The list holds every pair that can touch while no grain has moved, relative to the mean
  // flow, farther than the skin allows (as the soft engine's test).
  bool needs_rebuild() const {
    const double tau = static_cast<double>(steps_since_build_) * opt_.time_step;
    const double shear = std::abs(affine_rate_) * tau;
    const double margin = opt_.skin * (1.0 - shear) - shear * 2.0 * max_radius_;
    if (margin <= 0.0) return true;
    const double shift_per_z = affine_rate_ * tau;
    double disp2 = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      Vec3 rho = p_.position[i] - build_position_[i];
      rho.x -= shift_per_z * (build_position_[i].z - affine_origin_z_);
      disp2 = std::max(disp2, norm2(rho));
    }
    return 2.0 * std::sqrt(disp2) > margin;
  }

  Vec3 relative_velocity(std::size_t k) const {
    const std::uint32_t i = c_.i[k], j = c_.j[k];
    Vec3 u = p_.velocity[i] - p_.velocity[j];
    u.x -= c_.shift[k];
    if constexpr (friction)
      u -= cross(c_.arm_i[k] * p_.angular_velocity[i] + c_.arm_j[k] * p_.angular_velocity[j], c_.normal[k]);
    return u;
  }

  // Impulse dr on i (and -dr on j) at the contact: velocities and spins of both grains.
  void apply(std::size_t k, const Vec3& dr) {
    const std::uint32_t i = c_.i[k], j = c_.j[k];
    p_.velocity[i] += p_.inv_mass[i] * dr;
    p_.velocity[j] -= p_.inv_mass[j] * dr;
    if constexpr (friction) {
      // Both spins turn by -a I^-1 (n x dr): the arms sum to the centres' distance, so that
      // the pair of impulses changes no angular momentum.
      const Vec3 arm = cross(c_.normal[k], dr);
      p_.angular_velocity[i] -= (c_.arm_i[k] * p_.inv_inertia[i]) * arm;
      p_.angular_velocity[j] -= (c_.arm_j[k] * p_.inv_inertia[j]) * arm;
    }
  }

  void gather_contacts() {
    const double h = opt_.time_step, e = law_.restitution();
    c_.clear();
    const auto& start = list_.pairs().row_start();
    const auto& nbr = list_.pairs().neighbour();
    ImpulseHistory* hist = list_.history();
    std::uint8_t* touching = list_.touching();
    double overlap_sum = 0.0, overlap_max = 0.0;
    std::uint32_t worst_i = 0, worst_j = 0;
    for (std::uint32_t i = 0; i < p_.size(); ++i)
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        const Vec3 raw = p_.position[i] - p_.position[j];
        const Vec3 d = box_.minimum_image(raw);
        const double dist = norm(d);
        const double gap = dist - p_.radius[i] - p_.radius[j];
        const Vec3 normal = (1.0 / dist) * d;
        const double shift = box_.sheared() ? box_.z_image(raw.z) * box_.shear_velocity() : 0.0;
        // Normal velocity before the step and with the body forces of the step.
        const double un_before = dot(old_velocity_[i] - old_velocity_[j], normal) - shift * normal.x;
        const double un_free = dot(p_.velocity[i] - p_.velocity[j], normal) - shift * normal.x;
        const bool persists = touching[k] != 0;
        if (gap + h * std::min(un_free, 0.0) >= opt_.detection_distance) {
          touching[k] = 0;
          hist[k] = {};
          continue;
        }
        c_.i.push_back(i);
        c_.j.push_back(j);
        c_.entry.push_back(k);
        c_.normal.push_back(normal);
        c_.branch.push_back(d);
        c_.shift.push_back(shift);
        const double ai = p_.radius[i] + 0.5 * gap, aj = p_.radius[j] + 0.5 * gap;
        c_.arm_i.push_back(ai);
        c_.arm_j.push_back(aj);
        const double wn = p_.inv_mass[i] + p_.inv_mass[j];
        const double wt = friction ? wn + ai * ai * p_.inv_inertia[i] + aj * aj * p_.inv_inertia[j] : wn;
        c_.wn.push_back(wn);
        c_.wt.push_back(wt);
        c_.inv_wn.push_back(1.0 / wn);
        c_.inv_wt.push_back(1.0 / wt);
        double floor = gap > 0.0 ? -gap / h : 0.0;
        if (!persists && un_before < 0.0 && gap + h * un_before <= 0.0) floor = -e * un_before;  // an impact: Newton's law
        c_.floor.push_back(floor);
        const Vec3 r0 = persists ? hist[k].impulse : Vec3{};
        const double rn = std::max(0.0, dot(r0, normal));
        c_.rn.push_back(rn);
        c_.rt.push_back(friction ? r0 - dot(r0, normal) * normal : Vec3{});
        c_.change.push_back(0.0);
        c_.sliding.push_back(0);
        c_.body_i.push_back(body_slot_[i]);
        c_.body_j.push_back(body_slot_[j]);
        c_.state.emplace_back();
        const double overlap = std::max(0.0, -gap);
        overlap_sum += overlap / (p_.radius[i] + p_.radius[j]);
        const double fraction = overlap / (2.0 * std::min(p_.radius[i], p_.radius[j]));
        if (fraction > overlap_max) overlap_max = fraction, worst_i = i, worst_j = j;
      }
    stats_.contacts = c_.size();
    stats_.mean_overlap = c_.size() ? overlap_sum / static_cast<double>(c_.size()) : 0.0;
    stats_.max_overlap_fraction = overlap_max;
    if (overlap_max > opt_.max_overlap_fraction) {
      std::ostringstream msg;
      msg << "overlap limit exceeded at contact-dynamics step " << stats_.steps << ": contact between grains "
          << p_.id[worst_i] << " and " << p_.id[worst_j] << " has overlap " << overlap_max
          << " of the smaller diameter (limit " << opt_.max_overlap_fraction
          << "): rigid grains interpenetrate this far only where the drive forces the packing beyond what its "
             "contacts can hold, a jammed packing";
      throw SimulationError(msg.str());
    }
  }

  // The contacts in the order of the sweep: the first half's, the second half's, the
  // interface's (each group in list order). A frozen grain belongs to no half: plate grains
  // move only between sweeps.
  void partition_contacts() {
    const std::size_t split = p_.size() / 2;
    std::array<std::uint32_t, 4> count{};
    part_.resize(c_.size());
    for (std::size_t k = 0; k < c_.size(); ++k) {
      const std::uint32_t i = c_.i[k], j = c_.j[k];
      const int side_i = p_.frozen[i] ? -1 : (i < split ? 0 : 1), side_j = p_.frozen[j] ? -1 : (j < split ? 0 : 1);
      const int part = side_i < 0 ? side_j : side_j < 0 ? side_i : side_i == side_j ? side_i : 2;
      part_[k] = static_cast<std::uint8_t>(part);
      ++count[static_cast<std::size_t>(part) + 1];
    }
    for (std::size_t g = 1; g < count.size(); ++g) count[g] += count[g - 1];
    part_start_ = count;
    order_.resize(c_.size());
    for (std::size_t k = 0; k < c_.size(); ++k) order_[count[part_[k]]++] = static_cast<std::uint32_t>(k);
    stats_.interface_contacts = part_start_[3] - part_start_[2];
  }

  // The step's solve, warm-started. A force-dependent friction law (d(mu_p F)/dF up to ~3 at
  // the tanh law's transition) can make plain Gauss-Seidel cycle: a step that does not
  // converge is solved again from the same start with each local solve moving 0.7 times as
  // far (down to 0.7^3 of engine.cd_relaxation) before it fails.
  void solve_step() {
    relaxation_ = opt_.relaxation;
    stats_.last_sweeps = 0;
    constexpr int retries = 3;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0) {  // back to the free velocities and the warm impulses
        p_.velocity = free_velocity_;
        if constexpr (friction) p_.angular_velocity = old_spin_;  // the body force does not turn grains
        c_.rn = warm_rn_;
        c_.rt = warm_rt_;
        c_.state.assign(c_.size(), {});
        for (std::size_t b = 0; b < bodies_.size(); ++b) bodies_[b].velocity = body_free_velocity_[b], set_body_velocity(b);
        relaxation_ *= 0.7;
        ++stats_.relaxed_steps;
      } else {
        free_velocity_ = p_.velocity;
        warm_rn_ = c_.rn;
        warm_rt_ = c_.rt;
      }
      warm_start();
      if (solve(attempt == retries) && settle_friction(attempt == retries)) return;
    }
  }

  // A force-dependent law: contacts whose mu the sweeps left off the law's filled graph
  // (contact/nonsmooth_contact.hpp: a gain spent in the sweeps' transient, far from where the
  // contact ends) are set back to the law's value and the sweeps go on, three rounds at most;
  // what remains is measured (stats). Quick cell, step law at F*/(P d^2) = 1, I = 0.1: the
  // friction impulse off the graph was 0.52% of the sliding contacts' on average with no
  // round, 0.09% with three, at 244 and 305 sweeps a step. Returns whether the solve converges.
  bool settle_friction(bool last) {
    if constexpr (Law::force_dependent) {
      constexpr int friction_rounds = 3;
      for (int round = 0;; ++round) {
        std::size_t off = 0;
        double defect = 0.0, friction = 0.0;
        const bool another_round = round < friction_rounds;
        for (std::size_t k = 0; k < c_.size(); ++k) {
          const double distance = law_.graph_distance(c_.rn[k], c_.state[k]);
          if (c_.sliding[k]) defect += distance * c_.rn[k], friction += c_.state[k].mu * c_.rn[k];
          if (distance > 0.0) {
            ++off;
            if (another_round) Law::reset(c_.state[k]);  // swept again below
          }
        }
        if (off == 0 || !another_round) {
          stats_.off_graph_contacts += off;
          stats_.friction_defect = friction > 0.0 ? defect / friction : 0.0;
          stats_.largest_friction_defect = std::max(stats_.largest_friction_defect, stats_.friction_defect);
          stats_.friction_defect_sum += stats_.friction_defect;
          return true;
        }
        stats_.friction_resets += off;
        if (!solve(last)) return false;
      }
    }
    return true;
  }

  void warm_start() {
    for (std::size_t k = 0; k < c_.size(); ++k) {
      const Vec3 r = c_.rn[k] * c_.normal[k] + c_.rt[k];
      if (r.x != 0.0 || r.y != 0.0 || r.z != 0.0) apply(k, r);
    }
    update_bodies();
  }

  // One contact's local solve and the change of its impulse applied; returns |delta r|.
  GRANRHEO_INLINE double relax(std::size_t k) {
    const Vec3 n = c_.normal[k];
    const Vec3 u = relative_velocity(k);
    const double un = dot(u, n);
    const double un_free = un - c_.wn[k] * c_.rn[k];
    Vec3 ut_free{};
    if constexpr (friction) ut_free = (u - un * n) - c_.wt[k] * c_.rt[k];
    auto r = law_.solve(un_free, ut_free, c_.inv_wn[k], c_.inv_wt[k], c_.floor[k], c_.state[k]);
    const double w = relaxation_;
    if (w != 1.0) {  // a convex combination of two impulses of the cone stays in it
      r.normal = w * r.normal + (1.0 - w) * c_.rn[k];
      r.tangential = w * r.tangential + (1.0 - w) * c_.rt[k];
    }
    const Vec3 dr = (r.normal - c_.rn[k]) * n + (r.tangential - c_.rt[k]);
    c_.rn[k] = r.normal;
    c_.rt[k] = r.tangential;
    c_.sliding[k] = r.sliding;
    apply(k, dr);
    return norm(dr);
  }

  // The bodies' free velocity components from the grains' impulses on them (contacts in
  // their fixed order: the sums do not depend on the threads); returns sum M |delta V|.
  // The exact block would set V = V_free + S / M at once, with the contacts' impulses S held;
  // but the contacts answer a change of V with impulses that undo it, and a body lighter than
  // the grains it touches would then overshoot from sweep to sweep (measured: a plate of 0.1
  // times its grains' mass diverged). The step is therefore taken with the contacts' response
  // included, M_eff = M + sum over carrying contacts of n_a^2 / W_n + (1 - n_a^2) / W_t: the
  // same fixed point, reached without overshoot.
  double update_bodies() {
    if (bodies_.empty()) return 0.0;
    body_sum_.assign(bodies_.size(), Vec3{});
    body_response_.assign(bodies_.size(), Vec3{});
    for (std::size_t k = 0; k < c_.size(); ++k) {
      if (c_.body_i[k] < 0 && c_.body_j[k] < 0) continue;
      const Vec3 n = c_.normal[k];
      const Vec3 r = c_.rn[k] * n + c_.rt[k];
      Vec3 response{};
      if (c_.rn[k] > 0.0)
        for (int a = 0; a < 3; ++a) response[a] = n[a] * n[a] / c_.wn[k] + (friction ? (1.0 - n[a] * n[a]) / c_.wt[k] : 0.0);
      for (const auto& [body, sign] : {std::pair{c_.body_i[k], 1.0}, std::pair{c_.body_j[k], -1.0}}) {
        if (body < 0) continue;
        body_sum_[static_cast<std::size_t>(body)] += sign * r;
        body_response_[static_cast<std::size_t>(body)] += response;
      }
    }
    double moved = 0.0;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      ContactBody& body = bodies_[b];
      body.impulse_from_grains = body_sum_[b];
      bool changed = false;
      for (int a = 0; a < 3; ++a) {
        if (!body.free[a]) continue;
        const double target = body_free_velocity_[b][a] + body_sum_[b][a] / body.mass;
        const double v = body.velocity[a] + (target - body.velocity[a]) * body.mass / (body.mass + body_response_[b][a]);
        moved += body.mass * std::abs(target - body.velocity[a]);  // the residual, not the damped step
        changed |= v != body.velocity[a];
        body.velocity[a] = v;
      }
      if (changed) set_body_velocity(b);
    }
    return moved;
  }

  // The sweeps in one parallel region: the halves' and the interface's ends are the only waits. The
  // convergence sums are taken in fixed blocks, each summed in order and the blocks summed in
  // order by one thread, so that they do not depend on the thread count either.
  // Returns whether it converged; `last`: the last attempt, which reports a failure.
  bool solve(bool last) {
    constexpr std::size_t block = 256;
    constexpr int check_every = 4;
    const std::size_t n = p_.size(), nc = c_.size();
    const std::size_t grain_blocks = (n + block - 1) / block, contact_blocks = (nc + block - 1) / block;
    sweep_velocity_.resize(n);
    if constexpr (friction) sweep_spin_.resize(n);
    grain_partial_.assign(grain_blocks, 0.0);
    contact_partial_.assign(2 * contact_blocks, 0.0);
    int sweeps = 0;
    double relative = 0.0, impulse_relative = 0.0;
    bool converged = nc == 0, stop = converged;
    const int threads = omp_get_max_threads();
#pragma omp parallel num_threads(threads)
    while (!stop) {
      // The criterion is measured on every fourth sweep (it costs a third of a sweep).
      const bool measured = sweeps % check_every == check_every - 1 || sweeps + 1 >= opt_.max_iterations;
      if (measured) {
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
          sweep_velocity_[i] = p_.velocity[i];
          if constexpr (friction) sweep_spin_[i] = p_.angular_velocity[i];
        }
      }
      // The same loops for any thread count (each copy of relax() is compiled once, so that
      // contracted multiply-adds cannot differ between one and two threads).
#pragma omp for schedule(static, 1)
      for (int half = 0; half < 2; ++half)
        for (std::uint32_t q = part_start_[half]; q < part_start_[half + 1]; ++q) c_.change[order_[q]] = relax(order_[q]);
#pragma omp single
      for (std::uint32_t q = part_start_[2]; q < part_start_[3]; ++q) c_.change[order_[q]] = relax(order_[q]);
      if (!measured) {
#pragma omp single
        {
          ++sweeps;
          update_bodies();
        }
        continue;
      }
#pragma omp for schedule(static) nowait
      for (std::size_t b = 0; b < grain_blocks; ++b) {
        double m = 0.0;
        for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i) {
          if (p_.frozen[i]) continue;
          m += norm(p_.velocity[i] - sweep_velocity_[i]) * p_.mass[i];
          if constexpr (friction)
            if (p_.inv_inertia[i] > 0.0)  // a locked spin does not change
              m += norm(p_.angular_velocity[i] - sweep_spin_[i]) / (p_.inv_inertia[i] * p_.radius[i]);
        }
        grain_partial_[b] = m;
      }
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < contact_blocks; ++b) {
        double change = 0.0, total = 0.0;
        for (std::size_t k = b * block; k < std::min(nc, (b + 1) * block); ++k) {
          change += c_.change[k];
          total += std::abs(c_.rn[k]) + norm(c_.rt[k]);
        }
        contact_partial_[2 * b] = change;
        contact_partial_[2 * b + 1] = total;
      }
#pragma omp single
      {
        ++sweeps;
        double momentum = update_bodies(), impulse_change = 0.0, total = 0.0;
        for (double m : grain_partial_) momentum += m;
        for (std::size_t b = 0; b < contact_blocks; ++b) {
          impulse_change += contact_partial_[2 * b];
          total += contact_partial_[2 * b + 1];
        }
        for (const ContactBody& body : bodies_) total += norm(body.impulse_from_grains);
        relative = total > 0.0 ? momentum / total : 0.0;
        impulse_relative = total > 0.0 ? impulse_change / total : 0.0;
        converged = relative <= opt_.tolerance;
        stop = converged || sweeps >= opt_.max_iterations;
      }
    }
    stats_.sweeps += static_cast<std::size_t>(sweeps);
    stats_.contact_updates += static_cast<std::size_t>(sweeps) * nc;
    stats_.last_sweeps += sweeps;
    stats_.last_change = relative;
    stats_.last_impulse_change = impulse_relative;
    if (!converged && last) report_divergence(sweeps, relative);
    return converged;
  }

  [[noreturn]] void report_divergence(int sweeps, double relative) const {
    std::vector<std::size_t> worst(c_.size());
    for (std::size_t k = 0; k < worst.size(); ++k) worst[k] = k;
    const std::size_t shown = std::min<std::size_t>(3, worst.size());
    std::partial_sort(worst.begin(), worst.begin() + static_cast<std::ptrdiff_t>(shown), worst.end(),
                      [&](std::size_t a, std::size_t b) { return c_.change[a] > c_.change[b]; });
    std::ostringstream msg;
    msg.precision(4);
    msg << "contact dynamics did not converge in " << sweeps << " Gauss-Seidel sweeps (engine.cd_max_iterations): "
        << "the last sweep changed the grains' momenta by " << relative << " of the impulses' sum > tolerance "
        << opt_.tolerance << " (engine.cd_tolerance) over "
        << c_.size() << " contacts, each local solve moving " << relaxation_
        << " of the way (after damped retries); the contacts that changed most:";
    for (std::size_t q = 0; q < shown; ++q) {
      const std::size_t k = worst[q];
      msg << " grains " << p_.id[c_.i[k]] << "-" << p_.id[c_.j[k]] << " (r_n " << c_.rn[k] << " N s, change "
          << c_.change[k] << " N s" << (c_.sliding[k] ? ", sliding" : "") << ")" << (q + 1 < shown ? "," : "");
    }
    msg << "; a packing jammed by the drive has no rigid solution (lower the volume fraction or impose the "
           "pressure), otherwise raise engine.cd_max_iterations or shorten the step (time.cd_strain_per_step)";
    throw SimulationError(msg.str());
  }

  void finish_step() {
    const double h = opt_.time_step, theta = opt_.theta;
    const std::size_t n = p_.size();
    std::size_t fast = n;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 v = theta * p_.velocity[i] + (1.0 - theta) * old_velocity_[i];
      const double limit = opt_.max_step_fraction * p_.radius[i];
      if (!(norm2(v) * h * h < limit * limit)) fast = std::min(fast, i);  // also NaN
      p_.position[i] += h * v;
    }
    if (box_.sheared()) box_.advance_shear(h);
    ImpulseHistory* hist = list_.history();
    std::uint8_t* touching = list_.touching();
    if (record_next_) recorded_.clear(), recorded_sliding_.clear();
    for (std::size_t k = 0; k < c_.size(); ++k) {
      const Vec3 r = c_.rn[k] * c_.normal[k] + c_.rt[k];
      hist[c_.entry[k]] = {r};
      touching[c_.entry[k]] = c_.rn[k] > 0.0;
      if (record_next_ && c_.rn[k] > 0.0) {
        recorded_.push_back({c_.i[k], c_.j[k], c_.branch[k], (1.0 / h) * r});
        recorded_sliding_.push_back(c_.sliding[k]);
      }
    }
    record_next_ = false;
    ++steps_since_build_;
    ++stats_.steps;
    if (fast < n) {
      std::ostringstream msg;
      msg << "grain " << p_.id[fast] << " moved " << norm(p_.velocity[fast]) * h / p_.radius[fast]
          << " radii in one contact-dynamics step (limit " << opt_.max_step_fraction
          << "): shorten the step (time.cd_strain_per_step)";
      throw SimulationError(msg.str());
    }
  }

  Particles& p_;
  Box box_;
  Law law_;
  ContactDynamicsOptions opt_;
  NeighborList<ImpulseHistory> list_;
  std::vector<ContactBody> bodies_;
  std::vector<std::uint8_t> body_by_id_;
  std::vector<std::int16_t> body_slot_;
  std::vector<std::vector<std::uint32_t>> body_grains_;
  std::vector<Vec3> body_old_velocity_, body_free_velocity_, body_sum_, body_response_;
  std::vector<Vec3> old_velocity_, old_spin_, build_position_, sweep_velocity_, sweep_spin_;
  std::vector<double> grain_partial_, contact_partial_;
  std::vector<Vec3> free_velocity_, warm_rt_;  // the step's start, for a damped retry
  std::vector<double> warm_rn_;
  double relaxation_ = 1.0;
  std::size_t steps_since_build_ = 0;
  double max_radius_ = 0.0;
  double affine_rate_ = 0.0, affine_origin_z_ = 0.0;
  StepContacts c_;
  std::vector<std::uint8_t> part_;             // 0, 1: a half; 2: the interface
  std::array<std::uint32_t, 4> part_start_{};  // the groups' ranges in order_
  std::vector<std::uint32_t> order_;
  bool record_next_ = false;
  std::vector<ContactForce> recorded_;
  std::vector<std::uint8_t> recorded_sliding_;
  ContactDynamicsStats stats_;
};

}  // namespace granrheo::core
