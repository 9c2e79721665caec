#include "core/event_driven_engine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>

#include "core/errors.hpp"

namespace granrheo::core {

double auto_list_shell(double phi) {
  // Through the measured optima (docs/rigid.md): in a gas, by instructions per collision,
  // about 1.0 d at phi 0.2, 0.8 at 0.3, 0.7 at 0.4, 0.6 at 0.5; in the dense shear cell (0.58
  // and 0.63 of its occupied volume at bulk 0.50 and 0.55), by CPU time, 0.55 against 0.4;
  // 1.2 d at most (a dilute gas lists a few partners either way).
  return std::clamp(1.36 - 1.6 * phi, 0.55, 1.2);
}

namespace {

/// Volume fraction of the grains in the part of the box they occupy: along a wall-bounded axis
/// (the shear cell's z) from the lowest to the highest grain surface, plates included.
double occupied_volume_fraction(const Particles& p, const Box& box) {
  double grains = 0.0, volume = 1.0;
  Vec3 lo = box.hi(), hi = box.lo();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    grains += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p.position[i][k] - r);
      hi[k] = std::max(hi[k], p.position[i][k] + r);
    }
  }
  for (int k = 0; k < 3; ++k)
    volume *= box.periodic(k) ? box.length(k) : std::clamp(hi[k] - lo[k], 0.0, box.length(k));
  return volume > 0.0 ? grains / volume : 0.0;
}

}  // namespace

EventDrivenEngine::EventDrivenEngine(Particles& p, const Box& box, const CollisionRule& rule,
                                     EventDrivenOptions options)
    : p_(p), box_(box), rule_(rule), options_(options), rotates_(rule.rotates()) {
  double largest = 0.0;
  for (double r : p_.radius) largest = std::max(largest, 2.0 * r);
  if (!(options_.shell >= 0.0) || !std::isfinite(options_.shell))
    throw InputError("event-driven engine: neighbour-list shell = " + std::to_string(options_.shell) +
                     " largest diameters; allowed a finite value > 0, or 0 for the choice from the volume fraction");
  if (options_.shell > 0.0) {
    list_shell_ = options_.shell;
  } else {
    list_shell_ = auto_list_shell(occupied_volume_fraction(p_, box_));
    // A narrow periodic box holds three cells of one diameter plus the shell only with a
    // thinner shell: the widest that fits (below 0.1 d the box is refused below).
    for (int k = 0; k < 3; ++k) {
      const double fits = box_.length(k) / (3.0 * largest) * (1.0 - 1e-9) - 1.0;
      if (box_.periodic(k) && fits >= 0.1) list_shell_ = std::min(list_shell_, fits);
    }
  }
  shell_ = list_shell_ * largest;
  const double width = std::max(options_.min_cell_width, largest + shell_);
  for (int k = 0; k < 3; ++k) {
    const double len = box_.length(k);
    cells_[k] = std::max(1, static_cast<int>(std::floor(len / width * (1.0 - 1e-12))));
    if (box_.periodic(k) && cells_[k] < 3) {
      std::ostringstream msg;
      msg << "event-driven engine: the periodic box is " << len / largest
          << " largest diameters wide along axis " << "xyz"[k] << "; allowed at least 3 cells of one "
          << "largest diameter plus the neighbour shell (" << 3.0 * (1.0 + list_shell_) << " d)";
      throw InputError(msg.str());
    }
    cell_width_[k] = len / cells_[k];
  }
  if (p_.size() >= max_grains)
    throw InputError("event-driven engine: " + std::to_string(p_.size()) + " grains; allowed fewer than " +
                     std::to_string(max_grains));
  le_ = options_.shear_velocity != 0.0;
  if (le_) {
    if (!box_.periodic(0) || !box_.periodic(2))
      throw InputError("event-driven engine: Lees-Edwards images (shear_velocity = " +
                       std::to_string(options_.shear_velocity) + ") need a box periodic along x and z");
    for (std::uint8_t f : p_.frozen)
      if (f) throw InputError("event-driven engine: frozen grains are not allowed with Lees-Edwards images");
  }
  for (int a = -2; a <= 2; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int m = -1; m <= 1; ++m)
        image_shift_[image_code(a, b, m)] = {a * box_.length(0), b * box_.length(1), m * box_.length(2)};
  restart();
}

double EventDrivenEngine::offset_at(double t) const {
  const double lx = box_.length(0);
  double d = std::fmod(options_.shear_offset + options_.shear_velocity * (origin_ + t), lx);
  if (d < 0.0) d += lx;
  return d;
}

void EventDrivenEngine::update_image_shifts() {
  const double d = sheared_offset();
  for (int a = -2; a <= 2; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int m : {-1, 1}) {
        const std::uint32_t code = image_code(a, b, m);
        image_shift_[code].x = a * box_.length(0) + m * d;
        image_velocity_[code].x = m * options_.shear_velocity;
      }
}

Vec3 EventDrivenEngine::nearest_image(Vec3 d, Vec3& vshift) const {
  vshift = {};
  if (le_) {
    const double m = std::round(d.z / box_.length(2));
    d.z -= m * box_.length(2);
    d.x -= m * offset_at(now_);
    d.x -= box_.length(0) * std::round(d.x / box_.length(0));  // the offset may add a box length
    vshift.x = m * options_.shear_velocity;
  }
  return box_.minimum_image_any(d);
}

void EventDrivenEngine::sheared_row(int cx, int m, double d0, double d1, int& first, int& count) const {
  // The image m of a centre at x is at x + m D(t); D runs from d0 = D(now) to d1 = D(next tick).
  const double w = cell_width_[0];
  const double dmin = std::min(d0, d1), dmax = std::max(d0, d1);
  const double lo = (cx - 1) * w - (m > 0 ? dmax : -dmin);  // relative to box_.lo().x
  const double hi = (cx + 2) * w - (m > 0 ? dmin : -dmax);
  first = static_cast<int>(std::floor(lo / w));
  count = static_cast<int>(std::floor(hi / w)) - first + 1;
}

void EventDrivenEngine::schedule_tick() {
  if (!le_) return;
  tick_time_ = now_;
  tick_offset_ = offset_at(now_);
  const double w = cell_width_[0], u = options_.shear_velocity;
  const double r = std::fmod(tick_offset_, w);
  double dt = u > 0.0 ? (w - r) / u : (r > 0.0 ? r : w) / -u;
  if (!(dt > 1e-9 * w / std::abs(u))) dt += w / std::abs(u);  // at a tick, by round-off
  next_tick_ = now_ + dt;
  queue_.update(tick_slot_, next_tick_);
}

void EventDrivenEngine::shear_tick() {
  schedule_tick();  // first: the lists look ahead to the next tick
  scratch_.clear();
  for (int layer : {0, cells_[2] - 1})
    for (int cy = 0; cy < cells_[1]; ++cy)
      for (int cx = 0; cx < cells_[0]; ++cx)
        for (std::uint32_t c = cell_index({cx, cy, layer}), k = 0; k < cell_size_[c]; ++k)
          scratch_.push_back(cell_slots_[c * cell_capacity_ + k].grain);
  for (std::uint32_t i : scratch_) {  // the centres stay: only the images across the face change
    relist(i);
    rescan(i);
    schedule(i);
  }
}

int EventDrivenEngine::cell_coordinate(double x, int axis) const {
  const int c = static_cast<int>(std::floor((x - box_.lo()[axis]) / cell_width_[axis]));
  return std::clamp(c, 0, cells_[axis] - 1);
}

void EventDrivenEngine::insert(std::uint32_t i) {
  const std::uint32_t c = cell_index(cell_of_[i]);
  if (cell_size_[c] == cell_capacity_) grow_cells();
  slot_of_[i] = cell_size_[c]++;
  cell_slots_[c * cell_capacity_ + slot_of_[i]] = {centre_[i], listed_radius_[i], i};
}

void EventDrivenEngine::remove(std::uint32_t i) {
  const std::uint32_t c = cell_index(cell_of_[i]), last = --cell_size_[c];
  if (slot_of_[i] == last) return;
  const CellSlot moved = cell_slots_[c * cell_capacity_ + last];
  cell_slots_[c * cell_capacity_ + slot_of_[i]] = moved;
  slot_of_[moved.grain] = slot_of_[i];
}

void EventDrivenEngine::grow_cells() {
  const std::size_t cells = cell_size_.size(), wider = std::max<std::size_t>(8, 2 * cell_capacity_);
  CacheAlignedVector<CellSlot> moved(cells * wider);
  for (std::size_t c = 0; c < cells; ++c)
    std::copy_n(cell_slots_.begin() + static_cast<std::ptrdiff_t>(c * cell_capacity_), cell_size_[c],
                moved.begin() + static_cast<std::ptrdiff_t>(c * wider));
  cell_slots_.swap(moved);
  cell_capacity_ = wider;
}

bool EventDrivenEngine::wrap_into_box(std::uint32_t i) {
  GrainState& g = state_[i];
  bool sheared = false;
  if (le_) {
    // Through a z face the grain comes back as the image of the box below (or above), offset
    // by -+D along x and moving -+U: a velocity change like a collision's.
    const double lz = box_.length(2);
    const double m = std::floor((g.x.z - box_.lo().z) / lz);
    if (m != 0.0) {
      g.x.z -= m * lz;
      if (g.x.z >= box_.hi().z) g.x.z = box_.lo().z;
      image_[i][2] += static_cast<int>(m);
      g.x.x -= m * offset_at(now_);
      g.v.x -= m * options_.shear_velocity;
      sheared = true;
    }
  }
  box_.wrap(g.x, image_[i]);
  return sheared;
}

void EventDrivenEngine::grow_lists() {
  const std::size_t n = p_.size(), wider = capacity_ + 16;  // rows of whole lines
  if (wider > std::numeric_limits<std::uint16_t>::max())
    throw SimulationError("event-driven engine: more than 65535 neighbours in one grain's list; "
                          "lower the neighbour shell or the size ratio");
  CacheAlignedVector<Neighbour> moved(n * wider);
  CacheAlignedVector<std::uint16_t> moved_back(n * wider);
  for (std::size_t i = 0; i < n; ++i) {
    const auto from = static_cast<std::ptrdiff_t>(i * capacity_), to = static_cast<std::ptrdiff_t>(i * wider);
    std::copy_n(neighbours_.begin() + from, neighbour_count_[i], moved.begin() + to);
    std::copy_n(back_.begin() + from, neighbour_count_[i], moved_back.begin() + to);
  }
  neighbours_.swap(moved);
  back_.swap(moved_back);
  capacity_ = wider;
  kept_.resize(capacity_);
}

void EventDrivenEngine::add_neighbour(std::uint32_t i, std::uint32_t j, std::uint8_t code) {
  if (neighbour_count_[i] == capacity_ || neighbour_count_[j] == capacity_) grow_lists();
  const std::uint32_t qi = neighbour_count_[i]++, qj = neighbour_count_[j]++;
  neighbours_[i * capacity_ + qi] = Neighbour::of(j, code);
  back_[i * capacity_ + qi] = static_cast<std::uint16_t>(qj);
  neighbours_[j * capacity_ + qj] = Neighbour::of(i, mirror(code));
  back_[j * capacity_ + qj] = static_cast<std::uint16_t>(qi);
}

template <class Visit>
void EventDrivenEngine::for_each_listable(std::uint32_t i, Visit&& visit) const {
  const std::array<int, 3>& c = cell_of_[i];
  const bool frozen_i = p_.frozen[i] != 0;
  const Vec3 ci = centre_[i];
  const double ri = listed_radius_[i];
  // A neighbour cell across a periodic face holds images shifted by one box length.
  int index[3][3], wrap[3][3];
  for (int k = 0; k < 3; ++k)
    for (int o = -1; o <= 1; ++o) {
      int cc = c[k] + o, w = 0;
      if (cc < 0 || cc >= cells_[k]) {
        if (!box_.periodic(k)) {
          cc = -1;
        } else {
          w = cc < 0 ? -1 : 1;
          cc = (cc + cells_[k]) % cells_[k];
        }
      }
      index[k][o + 1] = cc;
      wrap[k][o + 1] = w;
    }
  // Distance from the centre to the faces of its cell (the nearest point of a neighbour
  // cell along each axis): a cell farther than the largest reach holds no partner.
  double gap2[3][3];
  for (int k = 0; k < 3; ++k) {
    const double lo = box_.lo()[k] + c[k] * cell_width_[k];
    const double below = std::max(0.0, ci[k] - lo), above = std::max(0.0, lo + cell_width_[k] - ci[k]);
    gap2[k][0] = below * below;
    gap2[k][1] = 0.0;
    gap2[k][2] = above * above;
  }
  const double farthest2 = largest_reach_ * largest_reach_;
  auto visit_cell = [&](std::uint32_t cell, int a, int b, int m) {
    const std::uint8_t code = image_code(a, b, m);
    const Vec3 x = ci - Vec3{a * box_.length(0), b * box_.length(1), m * box_.length(2)};
    const CellSlot* slot = &cell_slots_[cell * cell_capacity_];
    const std::uint32_t count = cell_size_[cell];
    // The distance test first, without a branch (a few in ten of a cell's grains are within
    // reach, at random), then the visits in cell order.
    constexpr std::uint32_t chunk = 32;
    std::uint32_t within[chunk];
    for (std::uint32_t k0 = 0; k0 < count; k0 += chunk) {
      const std::uint32_t k1 = std::min(count, k0 + chunk);
      std::uint32_t m = 0;
      for (std::uint32_t k = k0; k < k1; ++k) {
        const CellSlot& cu = slot[k];
        const double reach = ri + cu.radius + shell_;
        within[m] = cu.grain;
        m += static_cast<std::uint32_t>((norm2(x - cu.x) < reach * reach) & (cu.grain != i));
      }
      for (std::uint32_t q = 0; q < m; ++q)
        if (!(frozen_i && p_.frozen[within[q]])) visit(within[q], code);
    }
  };
  // Across a Lees-Edwards face the image's x runs over m d0 .. m d1 before the next tick:
  // its closest approach over that sweep.
  auto visit_sheared_cell = [&](std::uint32_t cell, int a, int b, int m, double d0, double d1) {
    const std::uint8_t code = image_code(a, b, m);
    const Vec3 shift{a * box_.length(0), b * box_.length(1), m * box_.length(2)};
    const CellSlot* slot = &cell_slots_[cell * cell_capacity_];
    const std::uint32_t count = cell_size_[cell];
    for (std::uint32_t k = 0; k < count; ++k) {
      const CellSlot& cu = slot[k];
      if (cu.grain == i) continue;
      Vec3 d = ci - (cu.x + shift);
      const double x0 = d.x - m * d0, x1 = d.x - m * d1;
      d.x = (x0 > 0.0) == (x1 > 0.0) ? std::min(std::abs(x0), std::abs(x1)) : 0.0;
      const double reach = ri + cu.radius + shell_;
      if (norm2(d) < reach * reach) visit(cu.grain, code);
    }
  };
  for (int dz = -1; dz <= 1; ++dz) {
    const int cz = index[2][dz + 1];
    if (cz < 0) continue;
    const int m = le_ ? wrap[2][dz + 1] : 0;
    for (int dy = -1; dy <= 1; ++dy) {
      const int cy = index[1][dy + 1];
      if (cy < 0) continue;
      if (m != 0) {
        // A row across a Lees-Edwards face: the x cells whose images can come within reach
        // before the next tick.
        const double d0 = sheared_offset(), d1 = d0 + options_.shear_velocity * (next_tick_ - now_);
        int first = 0, count = 0;
        sheared_row(c[0], m, d0, d1, first, count);
        for (int k = first; k < first + count; ++k) {
          const int a = static_cast<int>(std::floor(static_cast<double>(k) / cells_[0]));
          visit_sheared_cell(cell_index({k - a * cells_[0], cy, cz}), a, wrap[1][dy + 1], m, d0, d1);
        }
        continue;
      }
      const double row2 = gap2[1][dy + 1] + gap2[2][dz + 1];
      if (!(row2 < farthest2)) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int cx = index[0][dx + 1];
        if (cx < 0 || !(row2 + gap2[0][dx + 1] < farthest2)) continue;
        visit_cell(cell_index({cx, cy, cz}), wrap[0][dx + 1], wrap[1][dy + 1], le_ ? 0 : wrap[2][dz + 1]);
      }
    }
  }
}

void EventDrivenEngine::drop_entry(std::uint32_t j, std::uint32_t q) {
  const std::uint32_t last = --neighbour_count_[j];
  if (q == last) return;
  const Neighbour moved = neighbours_[j * capacity_ + last];
  const std::uint16_t moved_back = back_[j * capacity_ + last];
  neighbours_[j * capacity_ + q] = moved;
  back_[j * capacity_ + q] = moved_back;
  back_[moved.j() * capacity_ + moved_back] = static_cast<std::uint16_t>(q);
}

void EventDrivenEngine::relist(std::uint32_t i) {
  // Take i out of its partners' lists (back_ read afresh: dropping one entry may move
  // another that points back here), then list it again.
  for (std::uint32_t k = 0; k < neighbour_count_[i]; ++k)
    drop_entry(neighbours_[i * capacity_ + k].j(), back_[i * capacity_ + k]);
  neighbour_count_[i] = 0;
  for_each_listable(i, [&](std::uint32_t j, std::uint8_t code) {
    if (prefetches_) __builtin_prefetch(&state_[j]);  // for the prediction that follows
    add_neighbour(i, j, code);
  });
}

void EventDrivenEngine::rebuild_list(std::uint32_t i) {
  ++stats_.list_rebuilds;
  bring_to_now(i);
  if (wrap_into_box(i)) ++count_[i];  // predictions with i's old velocity are stale
  remove(i);
  centre_[i] = state_[i].x;
  for (int k = 0; k < 3; ++k) cell_of_[i][k] = cell_coordinate(centre_[i][k], k);
  insert(i);
  relist(i);
}

void EventDrivenEngine::build_all_lists() {
  std::fill(neighbour_count_.begin(), neighbour_count_.end(), 0u);
  for (std::uint32_t i = 0; i < p_.size(); ++i)
    for_each_listable(i, [&](std::uint32_t j, std::uint8_t code) {
      if (j > i) add_neighbour(i, j, code);
    });
}

void EventDrivenEngine::restart() {
  const std::size_t n = p_.size();
  cell_size_.assign(static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2], 0u);
  if (cell_capacity_ == 0) cell_capacity_ = 8;
  cell_slots_.resize(cell_size_.size() * cell_capacity_);
  slot_of_.resize(n);
  listed_radius_.resize(n);
  cell_of_.resize(n);
  state_.resize(n);
  prefetches_ = prefetch_pays();
  centre_.resize(n);
  image_ = p_.image;
  candidate_.assign(n, Candidate{});
  exit_time_.assign(n, never);
  count_.resize(n, 0);
  last_collision_.resize(n, -never);
  window_count_ = count_;
  window_start_ = stats_.collisions;
  window_time_ = elapsed();
  queue_.reset(n + 1);  // slot n: the Lees-Edwards tick
  tick_slot_ = static_cast<std::uint32_t>(n);
  next_tick_ = never;
  schedule_tick();
  for (std::uint32_t i = 0; i < n; ++i) {
    state_[i] = {p_.position[i], now_, p_.velocity[i], p_.radius[i]};
    wrap_into_box(i);
    centre_[i] = state_[i].x;
    listed_radius_[i] = std::nextafter(static_cast<float>(p_.radius[i]), std::numeric_limits<float>::infinity());
    for (int k = 0; k < 3; ++k) cell_of_[i][k] = cell_coordinate(centre_[i][k], k);
    insert(i);
  }
  float largest = 0.0f;
  for (float r : listed_radius_) largest = std::max(largest, r);
  largest_reach_ = 2.0 * largest + shell_;
  if (capacity_ == 0) capacity_ = 16;
  kept_.resize(capacity_);
  neighbours_.resize(n * capacity_);
  back_.resize(n * capacity_);
  neighbour_count_.assign(n, 0);
  build_all_lists();
  check_initial_overlaps();
  for (std::uint32_t i = 0; i < n; ++i) predict(i);  // free grains list their frozen partners
}

bool EventDrivenEngine::prefetch_pays() const {
  // The grain states of a small system stay in the core's own cache (L2).
  return prefetch_on(options_.prefetch, p_.size() * sizeof(GrainState), core_cache_bytes());
}

void EventDrivenEngine::set_prefetch(EventDrivenOptions::Prefetch prefetch) {
  options_.prefetch = prefetch;
  prefetches_ = prefetch_pays();
}

void EventDrivenEngine::check_initial_overlaps() {
  if (le_) update_image_shifts();
  double worst = 0.0;
  std::uint32_t wi = 0, wj = 0;
  for (std::uint32_t i = 0; i < p_.size(); ++i) {
    const Neighbour* list = &neighbours_[i * capacity_];
    for (std::uint32_t k = 0; k < neighbour_count_[i]; ++k) {
      const std::uint32_t j = list[k].j();
      const double sigma = state_[i].r + state_[j].r;
      const double overlap = (sigma - norm(state_[i].x - (state_[j].x + image_shift_[list[k].image()]))) / sigma;
      if (overlap > worst) worst = overlap, wi = i, wj = j;
    }
  }
  if (!(worst <= options_.max_initial_overlap)) {
    std::ostringstream msg;
    msg << "event-driven engine: grains " << std::min(p_.id[wi], p_.id[wj]) << " and "
        << std::max(p_.id[wi], p_.id[wj]) << " overlap by " << worst
        << " of their contact distance in the starting state (limit max_initial_overlap = "
        << options_.max_initial_overlap << "); hard spheres cannot overlap: relax the packing first";
    throw SimulationError(msg.str());
  }
}

namespace {
// a.b with its fused multiply-adds spelled out, as GCC contracts a.x b.x + a.y b.y + a.z b.z
// where it has the choice (the y product rounded, x and z fused): left to the compiler, each
// inlined copy may fuse other terms, and the same pair's collision time then differs by
// round-off between two loops (or two builds).
[[gnu::always_inline]] inline double fused_dot(const Vec3& a, const Vec3& b) {
  return std::fma(a.z, b.z, std::fma(a.x, b.x, a.y * b.y));
}
}  // namespace

// Inlined into the list walk: as a call it took half of the time (perf, 108000 grains).
[[gnu::always_inline]] inline EventDrivenEngine::PairTerms EventDrivenEngine::pair_terms(
    const Vec3& xi, const Vec3& vi, double ri, std::uint32_t j, const Vec3& shift, const Vec3& vshift) const {
  const GrainState& g = state_[j];
  const Vec3 dv = vi - (g.v + vshift);
  const Vec3 dr = xi - (g.x + (now_ - g.t) * g.v + shift);
  const double sigma = ri + g.r;
  return {fused_dot(dr, dv), std::fma(-sigma, sigma, fused_dot(dr, dr)), fused_dot(dv, dv)};
}

[[gnu::always_inline]] inline double EventDrivenEngine::collision_time(const PairTerms& p, double within) const {
  if (p.b >= 0.0) return never;
  if (p.c <= 0.0) return now_;  // touching or overlapping by round-off, and approaching
  if (p.c >= -2.0 * p.b * within) return never;  // t >= c / (-2 b): not within `within`
  const double disc = std::fma(p.b, p.b, -(p.dv2 * p.c));
  if (disc <= 0.0) return never;
  return now_ + p.c / (-p.b + std::sqrt(disc));  // the smaller root, without cancellation
}

double EventDrivenEngine::exit_time(std::uint32_t i) const {
  const GrainState& g = state_[i];
  const Vec3 d = g.x - centre_[i];
  const double v2 = dot(g.v, g.v);
  if (!(v2 > 0.0)) return never;
  const double h = 0.5 * shell_, b = dot(d, g.v);
  const double c = std::min(0.0, dot(d, d) - h * h);  // inside (or on) the sphere
  return g.t + (-b + std::sqrt(b * b - v2 * c)) / v2;
}

void EventDrivenEngine::rescan(std::uint32_t i) {
  // Only collisions before the list event count (a later one is found again after it).
  double best = exit_time_[i];
  std::uint32_t partner = 0;
  bring_to_now(i);
  const Vec3 xi = state_[i].x, vi = state_[i].v;
  const double ri = state_[i].r;
  const Neighbour* list = &neighbours_[i * capacity_];
  const std::uint32_t n = neighbour_count_[i];
  if (le_) update_image_shifts();  // (without Lees-Edwards the shifts are fixed, the image velocities 0)
  // Two passes. The first keeps, without a branch, the partners approaching (b < 0) that can
  // meet i before its list event (c < -2 b within, a bound on the root): about half the pairs
  // approach, at random, so a branch per pair is mispredicted half the time. The second
  // solves the few kept from the same terms in list order, as one pass would: the first
  // pass's bound, from the list event, admits every partner that a bound shrinking with the
  // best time so far admits.
  const double within = best - now_;
  Kept* kept = kept_.data();
  std::uint32_t m = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const Neighbour e = list[k];
    const PairTerms p = pair_terms(xi, vi, ri, e.j(), image_shift_[e.image()], image_velocity_[e.image()]);
    kept[m] = {p, e.j()};
    m += static_cast<std::uint32_t>((p.b < 0.0) & (p.c < -2.0 * p.b * within));
  }
  for (std::uint32_t q = 0; q < m; ++q) {
    const double t = collision_time(kept[q].terms, best - now_);
    if (t < best) best = t, partner = kept[q].j;
  }
  candidate_[i] = best < exit_time_[i] ? Candidate{best, partner, count_[partner]} : Candidate{};
}

void EventDrivenEngine::predict(std::uint32_t i) {
  exit_time_[i] = std::max(exit_time(i), now_);
  if (p_.frozen[i]) candidate_[i] = Candidate{};
  else rescan(i);
  schedule(i);
}

void EventDrivenEngine::offer_frozen_collisions(std::uint32_t f) {
  bring_to_now(f);  // (no frozen grains with Lees-Edwards: the image shifts are fixed)
  const Neighbour* list = &neighbours_[f * capacity_];
  for (std::uint32_t k = 0; k < neighbour_count_[f]; ++k) {
    const std::uint32_t j = list[k].j();
    if (p_.frozen[j]) continue;
    // The free grain's view: f's image as seen from j is the mirror image.
    const std::uint8_t back = mirror(static_cast<std::uint8_t>(list[k].image()));
    const double t = collision_time(
        pair_terms(position_at(j, now_), state_[j].v, state_[j].r, f, image_shift_[back], image_velocity_[back]), never);
    if (t < candidate_[j].time) {
      candidate_[j] = {t, f, count_[f]};
      schedule(j);
    }
  }
}

void EventDrivenEngine::list_event(std::uint32_t i) {
  rebuild_list(i);
  predict(i);
  if (p_.frozen[i]) offer_frozen_collisions(i);
}

void EventDrivenEngine::collide(std::uint32_t i, std::uint32_t j) {
  prefetch_partner_states(i);
  prefetch_partner_states(j);
  bring_to_now(i);
  bring_to_now(j);
  GrainState &a = state_[i], &b = state_[j];
  Vec3 image_velocity;
  const Vec3 dr = nearest_image(a.x - b.x, image_velocity);
  const double dist = norm(dr);
  const Vec3 n = (1.0 / dist) * dr;
  ImpactInput in;
  in.normal = n;
  in.contact_velocity = a.v - (b.v + image_velocity);
  in.radius_i = a.r;
  in.radius_j = b.r;
  if (rotates_)
    in.contact_velocity -= cross(in.radius_i * p_.angular_velocity[i] + in.radius_j * p_.angular_velocity[j], n);
  in.inv_mass_i = p_.inv_mass[i];
  in.inv_mass_j = p_.inv_mass[j];
  in.inv_inertia_i = p_.inv_inertia[i];
  in.inv_inertia_j = p_.inv_inertia[j];
  in.since_last_i = p_.frozen[i] ? never : now_ - last_collision_[i];
  in.since_last_j = p_.frozen[j] ? never : now_ - last_collision_[j];
  if (dot(in.contact_velocity, n) < 0.0) {
    const auto energy = [&](std::uint32_t k) {
      double e = p_.frozen[k] ? 0.0 : 0.5 * p_.mass[k] * norm2(state_[k].v);
      if (rotates_ && p_.inv_inertia[k] > 0.0) e += 0.5 * norm2(p_.angular_velocity[k]) / p_.inv_inertia[k];
      return e;
    };
    const double before = energy(i) + energy(j);
    const ImpactOutcome out = rule_.resolve(in);
    const Vec3& J = out.impulse;
    a.v += in.inv_mass_i * J;
    b.v -= in.inv_mass_j * J;
    if (rotates_) {
      const Vec3 nxj = cross(n, J);  // the normal part of J gives no torque
      p_.angular_velocity[i] -= (in.radius_i * in.inv_inertia_i) * nxj;
      p_.angular_velocity[j] -= (in.radius_j * in.inv_inertia_j) * nxj;
    }
    stats_.energy_lost += before - energy(i) - energy(j);
    stats_.elastic_collisions += out.elastic;
    stats_.sliding_collisions += out.sliding;
    if (options_.record_collisions)
      log_.push_back({i, j, dr, J, a.x.z, b.x.z, origin_ + now_});
  }
  ++stats_.collisions;
  for (std::uint32_t k : {i, j}) {
    if (p_.frozen[k]) continue;
    ++count_[k];
    last_collision_[k] = now_;
  }
  for (std::uint32_t k : {i, j})
    if (!p_.frozen[k]) predict(k);
  if (stats_.collisions - window_start_ >= std::max<std::uint64_t>(1000, 50 * p_.size())) check_collapse();
}

void EventDrivenEngine::check_collapse() {
  const std::uint64_t window = stats_.collisions - window_start_;
  const std::size_t n = p_.size();
  std::uint32_t worst = 0, worst_count = 0;
  double diameter = 0.0, v2 = 0.0, free = 0.0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t c = count_[k] - window_count_[k];
    if (c > worst_count) worst_count = c, worst = k;
    if (p_.frozen[k]) continue;
    diameter += 2.0 * p_.radius[k];
    v2 += norm2(state_[k].v);
    free += 1.0;
  }
  // Two signs: one grain takes a large share of all collisions (large systems), or the
  // window lasted a vanishing fraction of the free-flight time d/v_rms per collision.
  const double fair = 2.0 * static_cast<double>(window) / static_cast<double>(n);
  const bool hog = worst_count > options_.collapse_fraction * window && worst_count > 100.0 * fair;
  const double span = elapsed() - window_time_;
  const double flight = free > 0.0 && v2 > 0.0 ? (diameter / free) / std::sqrt(v2 / free) : 0.0;
  const bool stalled = flight > 0.0 && span < 1e-9 * flight * static_cast<double>(window) / free;
  if (hog || stalled) {
    std::ostringstream msg;
    msg << "inelastic collapse: grain " << p_.id[worst] << " took " << worst_count << " of the last "
        << window << " collisions (a fair share is " << fair << ") within " << span
        << " s, at t = " << elapsed() << " s, at (" << state_[worst].x.x << ", "
        << state_[worst].x.y << ", " << state_[worst].x.z << ") m; its next partner is grain "
        << (candidate_[worst].time < never ? std::to_string(p_.id[candidate_[worst].partner]) : "-")
        << "; raise the restitution or enable the TC model (engine.tc_model = true)";
    throw SimulationError(msg.str());
  }
  window_start_ = stats_.collisions;
  window_time_ = elapsed();
  window_count_ = count_;
}

void EventDrivenEngine::prefetch_partner_states(std::uint32_t i) const {
  if (!prefetches_) return;
  const Neighbour* list = &neighbours_[i * capacity_];
  for (std::uint32_t k = 0, n = neighbour_count_[i]; k < n; ++k) __builtin_prefetch(&state_[list[k].j()]);
}

void EventDrivenEngine::prefetch_list(std::uint32_t i) const {
  const Neighbour* row = &neighbours_[i * capacity_];  // a row of whole lines (grow_lists)
  __builtin_prefetch(row);
  if (capacity_ > 16) __builtin_prefetch(row + 16);
}

void EventDrivenEngine::prefetch_upcoming() const {
  if (!prefetches_) return;
  // Only addresses known without loading anything of the grain (its candidate and list are
  // read by prefetch_next, once they are here).
  const std::size_t last = std::min<std::size_t>(4, queue_.size() - 1);
  for (std::size_t c = 1; c <= last; ++c) {
    const std::uint32_t r = queue_.at(c);
    if (r == tick_slot_) continue;
    __builtin_prefetch(&state_[r]);
    __builtin_prefetch(&candidate_[r]);
    __builtin_prefetch(&exit_time_[r]);
    __builtin_prefetch(&count_[r]);
    prefetch_list(r);
  }
}

void EventDrivenEngine::prefetch_next() const {
  // The next event's grain is known now: start loading what its event will read.
  const std::uint32_t i = queue_.top();
  if (i == tick_slot_) return;
  __builtin_prefetch(&state_[i]);
  __builtin_prefetch(&candidate_[i]);
  __builtin_prefetch(&exit_time_[i]);
  prefetch_list(i);
  if (exit_time_[i] <= candidate_[i].time) {
    // A list event: the cells about the new centre and the partners' entries it leaves.
    const Vec3 x = position_at(i, exit_time_[i]);
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = cell_coordinate(x[k], k);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::array<int, 3> o{c[0] + dx, c[1] + dy, c[2] + dz};
          if (o[0] >= 0 && o[0] < cells_[0] && o[1] >= 0 && o[1] < cells_[1] && o[2] >= 0 && o[2] < cells_[2])
            __builtin_prefetch(&cell_slots_[cell_index(o) * cell_capacity_]);
        }
    for (std::uint32_t k = 0; k < neighbour_count_[i]; ++k)
      __builtin_prefetch(&neighbours_[neighbours_[i * capacity_ + k].j() * capacity_ + back_[i * capacity_ + k]]);
    return;
  }
  const std::uint32_t j = candidate_[i].partner;
  __builtin_prefetch(&state_[j]);
  __builtin_prefetch(&count_[j]);
  prefetch_list(j);
}

bool EventDrivenEngine::process_next(double limit) {
  if (queue_.empty()) return false;
  const double t = queue_.top_key();
  if (!(t < never) || !(t <= limit)) return false;
  const std::uint32_t i = queue_.top();
  now_ = t;
  prefetch_upcoming();
  if (i == tick_slot_) {
    shear_tick();
  } else if (exit_time_[i] <= candidate_[i].time) {
    list_event(i);
  } else if (const Candidate c = candidate_[i]; fresh(c)) {
    collide(i, c.partner);
  } else {
    ++stats_.invalid_events;
    prefetch_partner_states(i);
    rescan(i);
    schedule(i);
  }
  prefetch_next();
  return true;
}

void EventDrivenEngine::advance_to(double t) {
  while (process_next(t)) {
  }
  now_ = std::max(now_, t);
}

void EventDrivenEngine::run_collisions(std::uint64_t n) {
  const std::uint64_t target = stats_.collisions + n;
  while (stats_.collisions < target && process_next(never)) {
  }
}

void EventDrivenEngine::synchronize() {
  const std::size_t n = p_.size();
  for (std::uint32_t i = 0; i < n; ++i) {
    bring_to_now(i);
    state_[i].t = 0.0;
    // Particles gets the grain mapped into the box; the engine keeps it in its list's frame.
    const GrainState kept = state_[i];
    const std::array<int, 3> kept_image = image_[i];
    wrap_into_box(i);
    p_.position[i] = state_[i].x;
    p_.velocity[i] = state_[i].v;
    p_.image[i] = image_[i];
    state_[i] = kept;
    image_[i] = kept_image;
    if (candidate_[i].time < never) candidate_[i].time -= now_;
    if (exit_time_[i] < never) exit_time_[i] -= now_;
    last_collision_[i] -= now_;
  }
  queue_.shift(now_);
  if (next_tick_ < never) next_tick_ -= now_;
  tick_time_ -= now_;
  origin_ += now_;
  now_ = 0.0;
}

std::vector<CollisionRecord> EventDrivenEngine::take_collisions() {
  std::vector<CollisionRecord> out;
  out.swap(log_);
  return out;
}

EventDrivenEngine::NextEvent EventDrivenEngine::brute_force_next_event() const {
  NextEvent best;
  const std::size_t n = p_.size();
  for (std::uint32_t i = 0; i < n; ++i) {
    // List event: leaving the sphere of radius s/2 about the list centre, solved here from
    // the grain's position now.
    const Vec3 d = position_at(i, now_) - centre_[i], v = state_[i].v;
    const double v2 = dot(v, v), h = 0.5 * shell_;
    if (v2 > 0.0) {
      const double b = dot(d, v), c = std::min(0.0, dot(d, d) - h * h);
      const double t = now_ + (-b + std::sqrt(b * b - v2 * c)) / v2;
      if (t < best.time) best = {t, i, -1};
    }
    const Vec3 xi = position_at(i, now_);
    for (std::uint32_t j = i + 1; j < n; ++j) {
      if (p_.frozen[i] && p_.frozen[j]) continue;
      // Every image of j in the 27 neighbouring boxes (Lees-Edwards offsets included).
      for (int m = -1; m <= 1; ++m) {
        if (m != 0 && !box_.periodic(2)) continue;
        for (int b = -1; b <= 1; ++b) {
          if (b != 0 && !box_.periodic(1)) continue;
          for (int a = -1; a <= 1; ++a) {
            if (a != 0 && !box_.periodic(0)) continue;
            const double ox = a * box_.length(0) + (le_ ? m * offset_at(now_) : 0.0);
            const Vec3 shift{ox, b * box_.length(1), m * box_.length(2)};
            const Vec3 vshift{le_ ? m * options_.shear_velocity : 0.0, 0.0, 0.0};
            const double t = collision_time(pair_terms(xi, state_[i].v, state_[i].r, j, shift, vshift), never);
            if (t < best.time) best = {t, i, j};
          }
        }
      }
    }
  }
  return best;
}

EventDrivenEngine::NextEvent EventDrivenEngine::queued_next_event() {
  for (;;) {
    if (queue_.empty() || !(queue_.top_key() < never)) return {};
    const std::uint32_t i = queue_.top();
    const double t = queue_.top_key();
    if (i == tick_slot_) {  // not a physical event: process it and look again
      now_ = t;
      shear_tick();
      continue;
    }
    if (exit_time_[i] <= candidate_[i].time) return {t, i, -1};
    const Candidate c = candidate_[i];
    if (fresh(c)) return {t, std::min<std::int64_t>(i, c.partner), std::max<std::int64_t>(i, c.partner)};
    now_ = t;  // lazy invalidation: re-predict and look again
    ++stats_.invalid_events;
    rescan(i);
    schedule(i);
  }
}

}  // namespace granrheo::core
