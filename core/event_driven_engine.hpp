#pragma once
// Event-driven molecular dynamics of hard spheres (SPEC §7): ballistic motion between
// instantaneous binary collisions whose times are found exactly (the root of a quadratic),
// one earliest event per grain in an indexed heap (EventQueue) with lazy invalidation by
// collision counters, and delayed states: a grain's position is stored at its own time and
// advanced only when it has an event. The collision law is a CollisionRule strategy.
//
// Neighbour lists with a shell s: each grain has a list centre (its position when the list
// was built) and lists the grains whose centres lie within r_i + r_j + s of it; while every
// grain stays within s/2 of its centre, only listed pairs can collide. Leaving that sphere is
// the grain's list event: it is re-centred and its list rebuilt from a cell list of centres
// (cells at least one largest diameter plus s wide). Lists are symmetric, and each entry
// keeps the periodic image of the partner, so the pair test needs no minimum image.
//
// Frozen grains (inv_mass 0, e.g. the shear cell's plates) move at their set velocity and
// never change it; they do not predict collisions themselves but hand the collisions they
// find on rebuilding their list to the free grain concerned.
//
// Lees-Edwards images (options.shear_velocity U): the box above is offset by D(t) = D0 + U t
// along x and moves at +U; a grain whose centre is in the top or bottom cell layer lists,
// across the face, the images its sphere can meet before the next tick (D passing a multiple
// of the cell width, when the lists of both layers are rebuilt), and a grain that has left
// through a z face comes back offset and at -+U when its list is rebuilt.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/cache_aligned.hpp"
#include "core/errors.hpp"
#include "core/collision_rule.hpp"
#include "core/event_queue.hpp"
#include "core/particles.hpp"
#include "core/prefetch.hpp"

namespace granrheo::core {

struct EventDrivenOptions {
  /// [m] smallest cell width; 0: the largest diameter plus the shell (the least allowed).
  double min_cell_width = 0.0;
  /// Neighbour-list shell s in largest diameters (> 0): a wider shell lists more partners
  /// per collision test, a thinner one rebuilds lists more often; 0: auto_list_shell() of
  /// the starting state's volume fraction.
  double shell = 0.0;
  /// Inelastic collapse: within a window of max(1000, 50 N) collisions, one grain taking
  /// more than this fraction of them (and 100 times its fair share), or the window lasting
  /// less than 1e-9 of the free-flight time d/v_rms per collision, stops the run.
  double collapse_fraction = 0.25;
  /// Largest overlap allowed in the state the engine starts from (construction, restart()),
  /// as a fraction of the pair's contact distance: hard spheres cannot overlap, so a deeper
  /// one (a soft packing handed over unrelaxed) stops with the pair named. Overlaps below it
  /// are round-off or packing tolerance and resolve at the first collision.
  double max_initial_overlap = 1e-3;
  /// Record every collision (grains, branch, impulse) for stress measurements.
  bool record_collisions = false;
  /// [m/s] Lees-Edwards images (x and z periodic): the image of the box above (+z) moves at
  /// +shear_velocity along x, so the box is sheared at gamma_dot = shear_velocity / L_z;
  /// 0: plain periodic images. No frozen grains with it.
  double shear_velocity = 0.0;
  double shear_offset = 0.0;  ///< [m] x offset of the +z image at time 0
  /// The prefetches for states beyond the core's own cache (every listed partner's state
  /// before a prediction, the heap top's children's lines an event ahead; the next event's
  /// own grain, partner, lists and cells are prefetched in any case): `automatic` where the
  /// grain states (64 B each) outgrow the L2 (core_cache_bytes()), where
  /// they hide the loads' latency (docs/rigid.md); `always` and `never` for measurements and
  /// tests (core/prefetch.hpp). Prefetches never change results.
  using Prefetch = core::Prefetch;
  Prefetch prefetch = Prefetch::automatic;
};

/// [largest diameters] the neighbour-list shell that costs least per collision at volume
/// fraction phi (all grains, frozen ones included, over the box volume), from the measured
/// instruction counts of docs/rigid.md ("Neighbour-list shell"): a dilute gas rebuilds lists
/// after long free flights and wants a wide shell, a dense flow rattles in cages and wants a
/// thin one.
double auto_list_shell(double phi);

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
  std::uint64_t list_rebuilds = 0;    ///< grains that left their list sphere and were listed again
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
  /// (of one largest diameter plus the shell) along a periodic axis.
  EventDrivenEngine(Particles& p, const Box& box, const CollisionRule& rule,
                    EventDrivenOptions options = {});

  /// Processes every event up to time t [s] (engine time, see time()) and stops there;
  /// grains keep delayed states (call synchronize() before reading positions).
  void advance_to(double t);
  /// Processes the next `n` collisions (for tests and benchmarks).
  void run_collisions(std::uint64_t n);
  /// Processes the next event (collision, list rebuild or invalid prediction); false if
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
  /// Switches the prefetches (EventDrivenOptions::prefetch) between events: the run goes on
  /// as it would have (bench-rigid --prefetch-ab compares both inside one process).
  void set_prefetch(EventDrivenOptions::Prefetch prefetch);
  /// Saves or loads the engine's complete state (Archive: rheometer/checkpoint_archive.hpp),
  /// after synchronize(): loaded into an engine built for the same grains, box and options
  /// (with Lees-Edwards images, any shear_offset: the saved one is restored), the run goes on
  /// bit for bit as if never stopped. A load checks sizes and indices and
  /// throws InputError for a malformed state.
  template <class Archive>
  void serialize(Archive& ar);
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
  /// [largest diameters] the neighbour-list shell in use (the option, or its auto choice).
  double list_shell() const { return list_shell_; }

  /// Collisions recorded since the last take (record_collisions on).
  std::vector<CollisionRecord> take_collisions();

  /// The earliest event found by testing every pair over all image boxes and every grain's
  /// list sphere (for tests): {time, i, j} with j = -1 for a list rebuild of i.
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

  /// A listed partner and its image: periodic shifts a, b, m in {-2..2} x {-1..1} x {-1..1}
  /// box lengths along x, y, z (m also the Lees-Edwards offset m D).
  struct Neighbour {
    std::uint32_t packed = 0;  // j << 6 | image_code(a, b, m): a list is read whole at every prediction
    std::uint32_t j() const { return packed >> 6; }
    std::uint32_t image() const { return packed & 63u; }
    static Neighbour of(std::uint32_t j, std::uint8_t code) { return {j << 6 | code}; }
  };
  static constexpr std::size_t max_grains = std::size_t{1} << 26;
  /// A grain's list centre as its cell stores it: what the cell walk of a list rebuild
  /// reads, contiguous for each cell.
  struct CellSlot {
    Vec3 x;                    // [m] list centre
    float radius = 0.0f;       // [m] rounded up
    std::uint32_t grain = 0;
  };
  static constexpr int image_codes = 45;
  static std::uint8_t image_code(int a, int b, int m) {
    return static_cast<std::uint8_t>(((a + 2) * 3 + (b + 1)) * 3 + (m + 1));
  }
  static std::uint8_t mirror(std::uint8_t code) { return static_cast<std::uint8_t>(image_codes - 1 - code); }

  Vec3 position_at(std::uint32_t i, double t) const { return state_[i].x + (t - state_[i].t) * state_[i].v; }
  void bring_to_now(std::uint32_t i) {
    state_[i].x += (now_ - state_[i].t) * state_[i].v;
    state_[i].t = now_;
  }
  /// The terms of a pair's collision time, now: b = dr.dv [m^2/s], c = |dr|^2 - sigma^2 [m^2],
  /// dv2 = |dv|^2 [m^2/s^2], for a grain at xi (now) moving at vi with grain j, whose image is
  /// shifted by `shift` [m] and moves `vshift` [m/s] faster (Lees-Edwards).
  struct PairTerms {
    double b, c, dv2;
  };
  PairTerms pair_terms(const Vec3& xi, const Vec3& vi, double ri, std::uint32_t j, const Vec3& shift,
                       const Vec3& vshift) const;
  /// Absolute collision time [s] of a pair from its terms (the smaller root of
  /// dv2 t^2 + 2 b t + c = 0); never if none or not within `within` [s] from now (rejected
  /// without the square root).
  double collision_time(const PairTerms& p, double within) const;
  /// x_i - x_j to the nearest image of j now, and that image's extra velocity.
  Vec3 nearest_image(Vec3 d, Vec3& vshift) const;
  /// [m] Lees-Edwards offset at engine time t, in [0, L_x).
  double offset_at(double t) const;
  /// [m] the offset now, continued from its value at the last tick (not wrapped back into
  /// [0, L_x) before the next tick, so that the images listed since stay where they are).
  double sheared_offset() const { return tick_offset_ + options_.shear_velocity * (now_ - tick_time_); }
  /// The image shifts [m] and extra velocities [m/s] of every image code now.
  void update_image_shifts();
  /// Cells of a row across a Lees-Edwards face (image m = +-1) that can hold partners of a
  /// grain in x-cell cx while the offset sweeps d0..d1 [m] (now to the next tick): first cell
  /// (unwrapped) and count.
  void sheared_row(int cx, int m, double d0, double d1, int& first, int& count) const;
  /// Every time the offset passes a multiple of the x cell width the grains of the two
  /// boundary layers can meet new images across the face: list them again.
  void shear_tick();
  void schedule_tick();
  int cell_coordinate(double x, int axis) const;
  std::uint32_t cell_index(const std::array<int, 3>& c) const {
    return static_cast<std::uint32_t>((c[2] * cells_[1] + c[1]) * cells_[0] + c[0]);
  }
  void insert(std::uint32_t i);  // into the cell of its list centre
  void remove(std::uint32_t i);
  void grow_cells();
  /// Maps grain i (brought to now) into the box along periodic axes, with the Lees-Edwards
  /// offset and velocity across z; true if its velocity changed (Lees-Edwards).
  bool wrap_into_box(std::uint32_t i);
  void add_neighbour(std::uint32_t i, std::uint32_t j, std::uint8_t code);
  /// Removes entry q of grain j's list (the last entry takes its place).
  void drop_entry(std::uint32_t j, std::uint32_t q);
  void grow_lists();
  /// Calls visit(j, code) for every grain whose centre is within reach of i's (i's list).
  template <class Visit>
  void for_each_listable(std::uint32_t i, Visit&& visit) const;
  /// Lists grain i again about its centre (and updates its partners' lists).
  void relist(std::uint32_t i);
  /// Re-centres grain i at its position now and lists it again.
  void rebuild_list(std::uint32_t i);
  void build_all_lists();
  void check_initial_overlaps();
  /// [s] when grain i leaves the sphere of radius s/2 about its list centre.
  double exit_time(std::uint32_t i) const;
  void predict(std::uint32_t i);  // collisions over the list and the list exit
  void rescan(std::uint32_t i);   // collisions over the list
  /// The candidate's partner has not collided since the prediction.
  bool fresh(const Candidate& c) const { return count_[c.partner] == c.partner_count; }
  void schedule(std::uint32_t i) {
    queue_.update(i, std::min(candidate_[i].time, exit_time_[i]));
  }
  /// A frozen grain offers the collisions with its listed free grains to them.
  void offer_frozen_collisions(std::uint32_t f);
  bool process_next(double limit);
  void prefetch_next() const;
  /// With prefetches on (options_.prefetch): starts loading the states of grain i's listed
  /// partners (a prediction reads them all).
  void prefetch_partner_states(std::uint32_t i) const;
  /// With prefetches on: starts loading, an event ahead, the lines of
  /// the grains whose events come next (the heap top's children: one of them holds the next
  /// event unless this one schedules an earlier).
  void prefetch_upcoming() const;
  void prefetch_list(std::uint32_t i) const;  // the first two lines of grain i's list
  void list_event(std::uint32_t i);
  void collide(std::uint32_t i, std::uint32_t j);
  void check_collapse();
  /// Prefetches on where options_.prefetch says so for these N grains.
  bool prefetch_pays() const;

  Particles& p_;
  Box box_;
  const CollisionRule& rule_;
  EventDrivenOptions options_;
  bool rotates_ = false;
  bool prefetches_ = false;                        // options_.prefetch resolved for this N
  double list_shell_ = 0.0;                        // [largest diameters] s
  double shell_ = 0.0;                             // [m] s
  double largest_reach_ = 0.0;                     // [m] 2 r_max + s: the farthest listed centre
  std::array<int, 3> cells_{};
  Vec3 cell_width_{};
  std::size_t cell_capacity_ = 0;                  // slots per cell
  CacheAlignedVector<CellSlot> cell_slots_;        // cell c's grains at [c cell_capacity_, ...)
  std::vector<std::uint32_t> cell_size_;
  std::vector<std::uint32_t> slot_of_;             // each grain's place in its cell
  std::vector<std::array<int, 3>> cell_of_;        // cell of each list centre
  std::vector<GrainState> state_;
  std::vector<Vec3> centre_;                       // [m] list centres
  std::vector<float> listed_radius_;               // [m] radii rounded up (to list conservatively)
  std::vector<std::array<int, 3>> image_;          // periodic images crossed (Particles::image)
  std::size_t capacity_ = 0;                       // list entries per grain
  CacheAlignedVector<Neighbour> neighbours_;       // grain i's list at [i capacity_, ...), whole lines
  CacheAlignedVector<std::uint16_t> back_;         // for each entry, where its partner lists this grain
  std::vector<std::uint32_t> neighbour_count_;
  std::array<Vec3, image_codes> image_shift_{};    // [m] by image code, now
  std::array<Vec3, image_codes> image_velocity_{}; // [m/s] by image code (Lees-Edwards)
  std::vector<Candidate> candidate_;
  std::vector<double> exit_time_;                  // [s] list event of each grain
  std::vector<std::uint32_t> count_;               // collisions of each grain
  std::vector<double> last_collision_;             // [s] engine time of the previous collision
  std::vector<std::uint32_t> scratch_;             // grains listed again at a tick
  struct Kept {
    PairTerms terms;
    std::uint32_t j;
  };
  std::vector<Kept> kept_;                         // rescan(): the partners its first pass keeps
  EventQueue queue_;
  double now_ = 0.0, origin_ = 0.0;
  EventDrivenStats stats_;
  std::vector<CollisionRecord> log_;
  std::uint64_t window_start_ = 0;
  double window_time_ = 0.0;                       // [s] elapsed() at the window's start
  std::vector<std::uint32_t> window_count_;        // count_ at the window's start
  bool le_ = false;                                // Lees-Edwards images
  double next_tick_ = never;                       // [s] next shear_tick()
  double tick_time_ = 0.0, tick_offset_ = 0.0;     // [s], [m] the last tick and its offset
  std::uint32_t tick_slot_ = 0;                    // its slot in the queue (= N)
};

template <class Archive>
void EventDrivenEngine::serialize(Archive& ar) {
  const std::size_t n = p_.size();
  ar("cell_capacity", cell_capacity_);
  ar("cell_slots", cell_slots_);
  ar("cell_size", cell_size_);
  ar("slot_of", slot_of_);
  ar("cell_of", cell_of_);
  ar("state", state_);
  ar("centre", centre_);
  ar("listed_radius", listed_radius_);
  ar("image", image_);
  ar("capacity", capacity_);
  ar("neighbours", neighbours_);
  ar("back", back_);
  ar("neighbour_count", neighbour_count_);
  ar("image_shift", image_shift_);
  ar("image_velocity", image_velocity_);
  ar("candidate", candidate_);
  ar("exit_time", exit_time_);
  ar("count", count_);
  ar("last_collision", last_collision_);
  ar("now", now_);
  ar("origin", origin_);
  ar("stats", stats_);
  ar("log", log_);
  ar("window_start", window_start_);
  ar("window_time", window_time_);
  ar("window_count", window_count_);
  ar("next_tick", next_tick_);
  ar("tick_time", tick_time_);
  ar("tick_offset", tick_offset_);
  ar("largest_reach", largest_reach_);
  ar("initial_shear_offset", options_.shear_offset);  // offset_at() counts from it
  const auto bad = [] { throw InputError("checkpoint: the event-driven engine's state is malformed (damaged file)"); };
  queue_.serialize(ar, n + 1, bad);
  if constexpr (Archive::loading) {
    const std::size_t cells = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
    for (std::size_t s : {slot_of_.size(), cell_of_.size(), state_.size(), centre_.size(), listed_radius_.size(),
                          image_.size(), neighbour_count_.size(), candidate_.size(), exit_time_.size(), count_.size(),
                          last_collision_.size(), window_count_.size()})
      if (s != n) bad();
    if (cell_size_.size() != cells || cell_capacity_ == 0 || cell_slots_.size() != cells * cell_capacity_) bad();
    if (capacity_ == 0 || neighbours_.size() != n * capacity_ || back_.size() != n * capacity_) bad();
    for (std::size_t c = 0; c < cells; ++c) {
      if (cell_size_[c] > cell_capacity_) bad();
      for (std::size_t k = 0; k < cell_size_[c]; ++k)
        if (cell_slots_[c * cell_capacity_ + k].grain >= n) bad();
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (slot_of_[i] >= cell_capacity_ || neighbour_count_[i] > capacity_ || candidate_[i].partner >= n) bad();
      for (int k = 0; k < 3; ++k)
        if (cell_of_[i][k] < 0 || cell_of_[i][k] >= cells_[k]) bad();
      for (std::size_t q = 0; q < neighbour_count_[i]; ++q) {
        const Neighbour e = neighbours_[i * capacity_ + q];
        if (e.j() >= n || e.image() >= static_cast<std::uint32_t>(image_codes) || back_[i * capacity_ + q] >= capacity_) bad();
      }
    }
    for (const CollisionRecord& c : log_)
      if (c.i >= n || c.j >= n) bad();
    scratch_.clear();
    kept_.resize(capacity_);
  }
}

}  // namespace granrheo::core
