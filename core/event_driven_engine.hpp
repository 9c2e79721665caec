#pragma once
// Event-driven molecular dynamics of hard spheres (SPEC §7): ballistic motion between
// instantaneous binary collisions whose times are found exactly (the root of a quadratic),
// a cell list whose cells are at least one largest diameter wide with cell-crossing events,
// one earliest event per grain in an indexed heap (EventQueue) with lazy invalidation by
// collision counters, and delayed states: a grain's position is stored at its own time and
// advanced only when it has an event. The collision law is a CollisionRule strategy.
//
// Frozen grains (inv_mass 0, e.g. the shear cell's plates) move at their set velocity and
// never change it; they do not predict collisions themselves but hand the collisions they
// find on entering a cell to the free grain concerned.
//
// Lees-Edwards images (options.shear_velocity U): the box above is offset by D(t) = D0 + U t
// along x and moves at +U; a grain in the top or bottom cell layer scans, across the face,
// the x cells its images can reach before the next tick (D passing a multiple of the cell
// width), and a grain leaving through a z face comes back offset and at -+U.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/collision_rule.hpp"
#include "core/event_queue.hpp"
#include "core/particles.hpp"

namespace granrheo::core {

struct EventDrivenOptions {
  /// [m] smallest cell width; 0: the largest diameter (the least allowed).
  double min_cell_width = 0.0;
  /// Inelastic collapse: within a window of max(1000, 50 N) collisions, one grain taking
  /// more than this fraction of them (and 100 times its fair share), or the window lasting
  /// less than 1e-9 of the free-flight time d/v_rms per collision, stops the run.
  double collapse_fraction = 0.25;
  /// Record every collision (grains, branch, impulse) for stress measurements.
  bool record_collisions = false;
  /// [m/s] Lees-Edwards images (x and z periodic): the image of the box above (+z) moves at
  /// +shear_velocity along x, so the box is sheared at gamma_dot = shear_velocity / L_z;
  /// 0: plain periodic images. No frozen grains with it.
  double shear_velocity = 0.0;
  double shear_offset = 0.0;  ///< [m] x offset of the +z image at time 0
};

/// One recorded collision (force on i from j is impulse / time window).
struct CollisionRecord {
  std::uint32_t i = 0, j = 0;  ///< grain indices
  Vec3 branch;                 ///< [m] x_i - x_j at contact (minimum image)
  Vec3 impulse;                ///< [N s] on i
  double zi = 0.0, zj = 0.0;   ///< [m] heights of the centres at contact
  double time = 0.0;           ///< [s] engine time of the collision
};

struct EventDrivenStats {
  std::uint64_t collisions = 0;
  std::uint64_t cell_crossings = 0;
  std::uint64_t invalid_events = 0;   ///< popped events whose partner had collided since
  std::uint64_t elastic_collisions = 0;  ///< made elastic by the TC model
  std::uint64_t sliding_collisions = 0;
  double energy_lost = 0.0;           ///< [J] lab-frame kinetic energy lost in collisions (with Lees-Edwards images it includes their work)
};

class EventDrivenEngine {
 public:
  static constexpr double never = EventQueue::never;

  /// Grains must not overlap by more than round-off (an overlapping pair that approaches
  /// collides at once and separates). Throws InputError for a box narrower than 3 cells
  /// along a periodic axis.
  EventDrivenEngine(Particles& p, const Box& box, const CollisionRule& rule,
                    EventDrivenOptions options = {});

  /// Processes every event up to time t [s] (engine time, see time()) and stops there;
  /// grains keep delayed states (call synchronize() before reading positions).
  void advance_to(double t);
  /// Processes the next `n` collisions (for tests and benchmarks).
  void run_collisions(std::uint64_t n);
  /// Processes the next event (collision, cell crossing or invalid prediction); false if
  /// there is none.
  bool process_one() { return process_next(never); }
  /// Moves every grain to the current time, re-bases the clock (afterwards time() = 0 and
  /// elapsed() keeps counting) and writes positions and velocities back to Particles.
  /// Between synchronizations Particles' positions and velocities are stale: the engine
  /// keeps each grain's delayed state in its own compact array.
  void synchronize();
  /// Takes positions and velocities from Particles again and recomputes every prediction,
  /// after they were changed from outside (synchronize() first).
  void restart();
  /// [m] grain i's stored (delayed) position, at its own time stored_time(i).
  const Vec3& stored_position(std::uint32_t i) const { return state_[i].x; }
  const Vec3& stored_velocity(std::uint32_t i) const { return state_[i].v; }
  double stored_time(std::uint32_t i) const { return state_[i].t; }

  /// [m] x offset of the +z Lees-Edwards image now, in [0, L_x) (0 without Lees-Edwards).
  double shear_offset() const { return le_ ? offset_at(now_) : 0.0; }
  double time() const { return now_; }                     ///< [s] since the last re-basing
  double elapsed() const { return origin_ + now_; }        ///< [s] since construction
  const EventDrivenStats& stats() const { return stats_; }
  const Box& box() const { return box_; }
  const std::array<int, 3>& cells() const { return cells_; }

  /// Collisions recorded since the last take (record_collisions on).
  std::vector<CollisionRecord> take_collisions();

  /// The earliest event found by testing every pair and every cell face (for tests):
  /// {time, i, j} with j = -1 for a cell crossing of i.
  struct NextEvent {
    double time = never;
    std::int64_t i = -1, j = -1;
  };
  NextEvent brute_force_next_event() const;
  /// The event the queue will process next, validated ({never} if none).
  NextEvent queued_next_event();

 private:
  struct Candidate {
    double time = never;           // [s] collision time
    std::uint32_t partner = 0;
    std::uint32_t partner_count = 0;  // partner's collision counter at prediction
  };

  /// The hot part of a grain's state, one cache line: what a collision prediction reads.
  struct alignas(64) GrainState {
    Vec3 x;          // [m] position at time t
    double t = 0.0;  // [s]
    Vec3 v;          // [m/s]
    double r = 0.0;  // [m] radius
  };

  Vec3 position_at(std::uint32_t i, double t) const { return state_[i].x + (t - state_[i].t) * state_[i].v; }
  void bring_to_now(std::uint32_t i) {
    state_[i].x += (now_ - state_[i].t) * state_[i].v;
    state_[i].t = now_;
  }
  /// Absolute collision time [s] of a grain at xi (now) moving at vi with grain j, whose
  /// image is shifted by `shift` [m] and moves `vshift` [m/s] faster (Lees-Edwards); never if none.
  double pair_time(const Vec3& xi, const Vec3& vi, double ri, std::uint32_t j, const Vec3& shift,
                   const Vec3& vshift = {}) const;
  /// x_i - x_j to the nearest image of j now, and that image's extra velocity.
  Vec3 nearest_image(Vec3 d, Vec3& vshift) const;
  /// [m] Lees-Edwards offset at engine time t, in [0, L_x).
  double offset_at(double t) const;
  /// Cells of a row across a Lees-Edwards face (image m = +-1) that can hold partners of a
  /// grain in x-cell cx until the next tick: first cell (unwrapped) and count.
  void sheared_row(int cx, int m, int& first, int& count) const;
  bool in_boundary_layer(std::uint32_t i) const { return cell_of_[i][2] == 0 || cell_of_[i][2] == cells_[2] - 1; }
  /// Every time the offset passes a multiple of the x cell width the grains of the two
  /// boundary layers see new cells across the face: rescan them.
  void shear_tick();
  void schedule_tick();
  double pair_time(std::uint32_t i, std::uint32_t j) const;  // minimum image
  int cell_coordinate(double x, int axis) const;
  std::uint32_t cell_index(const std::array<int, 3>& c) const {
    return static_cast<std::uint32_t>((c[2] * cells_[1] + c[1]) * cells_[0] + c[0]);
  }
  void insert(std::uint32_t i);
  void remove(std::uint32_t i);
  /// Scans the cells of i's neighbourhood (all 27, or only the layer entered through face
  /// `entered`: axis*2 + (1 if upward)) for i's earliest collision.
  void scan(std::uint32_t i, int entered, Candidate& best) const;
  void predict_crossing(std::uint32_t i);
  void predict(std::uint32_t i);  // full: collisions and crossing
  void rescan(std::uint32_t i);   // collisions only, all 27 cells
  /// The candidate's partner has not collided since the prediction.
  bool fresh(const Candidate& c) const { return count_[c.partner] == c.partner_count; }
  void schedule(std::uint32_t i) {
    queue_.update(i, std::min(candidate_[i].time, crossing_time_[i]));
  }
  /// A frozen grain entering a cell offers its collisions to the free grains there.
  void offer_frozen_collisions(std::uint32_t f, int entered);
  bool process_next(double limit);
  void cross_cell_face(std::uint32_t i);
  void collide(std::uint32_t i, std::uint32_t j);
  void check_collapse();

  Particles& p_;
  Box box_;
  const CollisionRule& rule_;
  EventDrivenOptions options_;
  bool rotates_ = false;
  std::array<int, 3> cells_{};
  Vec3 cell_width_{};
  std::vector<std::int32_t> head_;                 // first grain of each cell, -1 empty
  std::vector<std::int32_t> next_, prev_;          // doubly linked cell lists
  std::vector<std::array<int, 3>> cell_of_;
  std::vector<GrainState> state_;
  std::vector<Candidate> candidate_;
  std::vector<double> crossing_time_;
  std::vector<std::int8_t> crossing_face_;         // axis*2 + (1 upward), -1 none
  std::vector<std::uint32_t> count_;               // collisions of each grain
  std::vector<double> last_collision_;             // [s] engine time of the previous collision
  EventQueue queue_;
  double now_ = 0.0, origin_ = 0.0;
  EventDrivenStats stats_;
  std::vector<CollisionRecord> log_;
  std::uint64_t window_start_ = 0;
  double window_time_ = 0.0;                       // [s] elapsed() at the window's start
  std::vector<std::uint32_t> window_count_;        // count_ at the window's start
  bool le_ = false;                                // Lees-Edwards images
  double next_tick_ = never;                       // [s] next shear_tick()
  std::uint32_t tick_slot_ = 0;                    // its slot in the queue (= N)
};

}  // namespace granrheo::core
