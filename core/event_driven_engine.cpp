#include "core/event_driven_engine.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/errors.hpp"

namespace granrheo::core {

EventDrivenEngine::EventDrivenEngine(Particles& p, const Box& box, const CollisionRule& rule,
                                     EventDrivenOptions options)
    : p_(p), box_(box), rule_(rule), options_(options), rotates_(rule.rotates()) {
  double largest = 0.0;
  for (double r : p_.radius) largest = std::max(largest, 2.0 * r);
  const double width = std::max(options_.min_cell_width, largest);
  for (int k = 0; k < 3; ++k) {
    const double len = box_.length(k);
    cells_[k] = std::max(1, static_cast<int>(std::floor(len / width * (1.0 - 1e-12))));
    if (box_.periodic(k) && cells_[k] < 3) {
      std::ostringstream msg;
      msg << "event-driven engine: the periodic box is " << len / largest
          << " largest diameters wide along axis " << "xyz"[k]
          << "; allowed at least 3 cells of one largest diameter (3 d)";
      throw InputError(msg.str());
    }
    cell_width_[k] = len / cells_[k];
  }
  le_ = options_.shear_velocity != 0.0;
  if (le_) {
    if (!box_.periodic(0) || !box_.periodic(2))
      throw InputError("event-driven engine: Lees-Edwards images (shear_velocity = " +
                       std::to_string(options_.shear_velocity) + ") need a box periodic along x and z");
    for (std::uint8_t f : p_.frozen)
      if (f) throw InputError("event-driven engine: frozen grains are not allowed with Lees-Edwards images");
  }
  restart();
}

double EventDrivenEngine::offset_at(double t) const {
  const double lx = box_.length(0);
  double d = std::fmod(options_.shear_offset + options_.shear_velocity * (origin_ + t), lx);
  if (d < 0.0) d += lx;
  return d;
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
  return box_.minimum_image(d);
}

void EventDrivenEngine::sheared_row(int cx, int m, int& first, int& count) const {
  // The image m of a grain at x is at x + m D(t); D runs from D(now) to D(next tick).
  const double w = cell_width_[0], d0 = offset_at(now_);
  const double d1 = d0 + options_.shear_velocity * (next_tick_ - now_);  // next_tick_ is set whenever le_
  const double dmin = std::min(d0, d1), dmax = std::max(d0, d1);
  const double lo = (cx - 1) * w - (m > 0 ? dmax : -dmin);  // relative to box_.lo().x
  const double hi = (cx + 2) * w - (m > 0 ? dmin : -dmax);
  first = static_cast<int>(std::floor(lo / w));
  count = static_cast<int>(std::floor(hi / w)) - first + 1;
}

void EventDrivenEngine::schedule_tick() {
  if (!le_) return;
  const double w = cell_width_[0], u = options_.shear_velocity;
  const double r = std::fmod(offset_at(now_), w);
  double dt = u > 0.0 ? (w - r) / u : (r > 0.0 ? r : w) / -u;
  if (!(dt > 1e-9 * w / std::abs(u))) dt += w / std::abs(u);  // at a tick, by round-off
  next_tick_ = now_ + dt;
  queue_.update(tick_slot_, next_tick_);
}

void EventDrivenEngine::shear_tick() {
  schedule_tick();  // first: the rescans look ahead to the next tick
  for (int layer : {0, cells_[2] - 1})
    for (int cy = 0; cy < cells_[1]; ++cy)
      for (int cx = 0; cx < cells_[0]; ++cx)
        for (std::int32_t j = head_[cell_index({cx, cy, layer})]; j >= 0; j = next_[static_cast<std::size_t>(j)]) {
          const auto u = static_cast<std::uint32_t>(j);
          rescan(u);
          schedule(u);
        }
}

int EventDrivenEngine::cell_coordinate(double x, int axis) const {
  const int c = static_cast<int>(std::floor((x - box_.lo()[axis]) / cell_width_[axis]));
  return std::clamp(c, 0, cells_[axis] - 1);
}

void EventDrivenEngine::insert(std::uint32_t i) {
  const std::uint32_t c = cell_index(cell_of_[i]);
  next_[i] = head_[c];
  prev_[i] = -1;
  if (head_[c] >= 0) prev_[static_cast<std::size_t>(head_[c])] = static_cast<std::int32_t>(i);
  head_[c] = static_cast<std::int32_t>(i);
}

void EventDrivenEngine::remove(std::uint32_t i) {
  const std::uint32_t c = cell_index(cell_of_[i]);
  if (prev_[i] >= 0) next_[static_cast<std::size_t>(prev_[i])] = next_[i];
  else head_[c] = next_[i];
  if (next_[i] >= 0) prev_[static_cast<std::size_t>(next_[i])] = prev_[i];
}

void EventDrivenEngine::restart() {
  const std::size_t n = p_.size();
  head_.assign(static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2], -1);
  next_.assign(n, -1);
  prev_.assign(n, -1);
  cell_of_.resize(n);
  state_.resize(n);
  candidate_.assign(n, Candidate{});
  crossing_time_.assign(n, never);
  crossing_face_.assign(n, -1);
  count_.resize(n, 0);
  last_collision_.resize(n, -never);
  window_count_ = count_;
  window_start_ = stats_.collisions;
  window_time_ = elapsed();
  for (std::uint32_t i = 0; i < n; ++i) {
    box_.wrap(p_.position[i], p_.image[i]);
    state_[i] = {p_.position[i], now_, p_.velocity[i], p_.radius[i]};
    for (int k = 0; k < 3; ++k) cell_of_[i][k] = cell_coordinate(p_.position[i][k], k);
    insert(i);
  }
  queue_.reset(n + 1);  // slot n: the Lees-Edwards tick
  tick_slot_ = static_cast<std::uint32_t>(n);
  next_tick_ = never;
  schedule_tick();
  for (std::uint32_t i = 0; i < n; ++i) predict(i);
}

// Inlined into the cell walk: as a call it took half of the time (perf, 108000 grains).
[[gnu::always_inline]] inline double EventDrivenEngine::pair_time(const Vec3& xi, const Vec3& vi, double ri,
                                                                  std::uint32_t j, const Vec3& shift,
                                                                  const Vec3& vshift) const {
  const GrainState& g = state_[j];
  const Vec3 dv = vi - (g.v + vshift);
  const Vec3 dr = xi - (g.x + (now_ - g.t) * g.v + shift);
  const double b = dot(dr, dv);
  if (b >= 0.0) return never;
  const double sigma = ri + g.r;
  const double c = dot(dr, dr) - sigma * sigma;
  if (c <= 0.0) return now_;  // touching or overlapping by round-off, and approaching
  const double disc = b * b - dot(dv, dv) * c;
  if (disc <= 0.0) return never;
  return now_ + c / (-b + std::sqrt(disc));  // the smaller root, without cancellation
}

double EventDrivenEngine::pair_time(std::uint32_t i, std::uint32_t j) const {
  const Vec3 xi = position_at(i, now_);
  Vec3 vshift;
  const Vec3 shift = xi - position_at(j, now_) - nearest_image(xi - position_at(j, now_), vshift);
  return pair_time(xi, state_[i].v, state_[i].r, j, shift, vshift);
}

void EventDrivenEngine::scan(std::uint32_t i, int entered, Candidate& best) const {
  const std::array<int, 3>& c = cell_of_[i];
  int from[3] = {-1, -1, -1}, to[3] = {1, 1, 1};
  if (entered >= 0) {
    const int axis = entered / 2, dir = (entered % 2) ? 1 : -1;
    from[axis] = to[axis] = dir;
  }
  const bool frozen_i = p_.frozen[i] != 0;
  const Vec3 xi = position_at(i, now_), vi = state_[i].v;
  const double ri = state_[i].r;
  // A neighbour cell across a periodic face holds images shifted by one box length.
  int index[3][3];
  double shift[3][3];
  for (int k = 0; k < 3; ++k)
    for (int o = from[k]; o <= to[k]; ++o) {
      int cc = c[k] + o;
      double sh = 0.0;
      if (cc < 0 || cc >= cells_[k]) {
        if (!box_.periodic(k)) {
          cc = -1;
        } else {
          sh = cc < 0 ? -box_.length(k) : box_.length(k);
          cc = (cc + cells_[k]) % cells_[k];
        }
      }
      index[k][o + 1] = cc;
      shift[k][o + 1] = sh;
    }
  auto scan_cell = [&](int cx, int cy, int cz, const Vec3& sh, const Vec3& vsh) {
    for (std::int32_t j = head_[cell_index({cx, cy, cz})]; j >= 0; j = next_[static_cast<std::size_t>(j)]) {
      const auto u = static_cast<std::uint32_t>(j);
      if (u == i || (frozen_i && p_.frozen[u])) continue;
      const double t = pair_time(xi, vi, ri, u, sh, vsh);
      if (t < best.time) best = {t, u, count_[u]};
    }
  };
  for (int dz = from[2]; dz <= to[2]; ++dz) {
    const int cz = index[2][dz + 1];
    if (cz < 0) continue;
    // A row across a Lees-Edwards face: its image m = +-1 is offset by m D along x and moves
    // at m U; the x cells that can meet grain i before the next tick (the caller scans all 27).
    const int m = le_ ? (c[2] + dz >= cells_[2] ? 1 : c[2] + dz < 0 ? -1 : 0) : 0;
    for (int dy = from[1]; dy <= to[1]; ++dy) {
      const int cy = index[1][dy + 1];
      if (cy < 0) continue;
      if (m != 0) {
        int first = 0, count = 0;
        sheared_row(c[0], m, first, count);
        const double d = offset_at(now_);
        for (int k = first; k < first + count; ++k) {
          const int wrap = static_cast<int>(std::floor(static_cast<double>(k) / cells_[0]));
          const int cx = k - wrap * cells_[0];
          scan_cell(cx, cy, cz, {wrap * box_.length(0) + m * d, shift[1][dy + 1], shift[2][dz + 1]},
                    {m * options_.shear_velocity, 0.0, 0.0});
        }
        continue;
      }
      for (int dx = from[0]; dx <= to[0]; ++dx) {
        const int cx = index[0][dx + 1];
        if (cx < 0) continue;
        scan_cell(cx, cy, cz, {shift[0][dx + 1], shift[1][dy + 1], shift[2][dz + 1]}, {});
      }
    }
  }
}

void EventDrivenEngine::predict_crossing(std::uint32_t i) {
  double best = never;
  int face = -1;
  for (int k = 0; k < 3; ++k) {
    const double v = state_[i].v[k];
    const int c = cell_of_[i][k];
    double boundary;
    if (v > 0.0) {
      if (!box_.periodic(k) && c == cells_[k] - 1) continue;
      boundary = box_.lo()[k] + (c + 1) * cell_width_[k];
    } else if (v < 0.0) {
      if (!box_.periodic(k) && c == 0) continue;
      boundary = box_.lo()[k] + c * cell_width_[k];
    } else {
      continue;
    }
    const double t = state_[i].t + std::max(0.0, (boundary - state_[i].x[k]) / v);
    if (t < best) {
      best = t;
      face = 2 * k + (v > 0.0 ? 1 : 0);
    }
  }
  crossing_time_[i] = std::max(best, now_);
  crossing_face_[i] = static_cast<std::int8_t>(face);
}

void EventDrivenEngine::rescan(std::uint32_t i) {
  candidate_[i] = Candidate{};
  scan(i, -1, candidate_[i]);
}

void EventDrivenEngine::predict(std::uint32_t i) {
  candidate_[i] = Candidate{};
  if (!p_.frozen[i]) scan(i, -1, candidate_[i]);
  predict_crossing(i);
  schedule(i);
}

void EventDrivenEngine::offer_frozen_collisions(std::uint32_t f, int entered) {
  // The same layer scan, but each collision goes to the free grain's own slot.
  const std::array<int, 3>& c = cell_of_[f];
  const int axis = entered / 2, dir = (entered % 2) ? 1 : -1;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b) {
      std::array<int, 3> o{};
      o[axis] = dir;
      o[(axis + 1) % 3] = a;
      o[(axis + 2) % 3] = b;
      std::array<int, 3> cc{};
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        cc[k] = c[k] + o[k];
        if (cc[k] < 0 || cc[k] >= cells_[k]) {
          if (!box_.periodic(k)) inside = false;
          cc[k] = (cc[k] + cells_[k]) % cells_[k];
        }
      }
      if (!inside) continue;
      for (std::int32_t j = head_[cell_index(cc)]; j >= 0; j = next_[static_cast<std::size_t>(j)]) {
        const auto u = static_cast<std::uint32_t>(j);
        if (p_.frozen[u]) continue;
        const double t = pair_time(f, u);
        if (t < candidate_[u].time) {
          candidate_[u] = {t, f, count_[f]};
          schedule(u);
        }
      }
    }
}

void EventDrivenEngine::cross_cell_face(std::uint32_t i) {
  ++stats_.cell_crossings;
  bring_to_now(i);
  const int face = crossing_face_[i], axis = face / 2;
  const bool up = face % 2;
  remove(i);
  int& c = cell_of_[i][axis];
  const double lo = box_.lo()[axis];
  double& x = state_[i].x[axis];
  int wrapped = 0;  // +1: left through the top face, -1: through the bottom
  if (up) {
    ++c;
    x = lo + c * cell_width_[axis];
    if (c == cells_[axis]) {  // periodic face: the image on the other side
      c = 0;
      x = lo;
      ++p_.image[i][axis];
      wrapped = 1;
    }
  } else {
    x = lo + c * cell_width_[axis];
    --c;
    if (c < 0) {
      c = cells_[axis] - 1;
      x = box_.hi()[axis];
      --p_.image[i][axis];
      wrapped = -1;
    }
  }
  const bool sheared = le_ && axis == 2 && wrapped != 0;
  if (sheared) {
    // Lees-Edwards: the grain comes back as the image of the box below (or above), offset by
    // -+D along x and moving -+U: a velocity change like a collision's.
    GrainState& g = state_[i];
    g.x.x -= wrapped * offset_at(now_);
    g.v.x -= wrapped * options_.shear_velocity;
    const double lx = box_.length(0);
    const double k = std::floor((g.x.x - box_.lo().x) / lx);
    g.x.x -= k * lx;
    p_.image[i][0] += static_cast<int>(k);
    cell_of_[i][0] = cell_coordinate(g.x.x, 0);
    ++count_[i];
  }
  insert(i);
  if (sheared || (le_ && in_boundary_layer(i))) {
    predict(i);
    return;
  }
  if (p_.frozen[i]) {
    offer_frozen_collisions(i, face);
  } else {
    if (candidate_[i].time < never && fresh(candidate_[i])) scan(i, face, candidate_[i]);
    else rescan(i);
  }
  predict_crossing(i);
  schedule(i);
}

void EventDrivenEngine::collide(std::uint32_t i, std::uint32_t j) {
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

bool EventDrivenEngine::process_next(double limit) {
  if (queue_.empty()) return false;
  const double t = queue_.top_key();
  if (!(t < never) || !(t <= limit)) return false;
  const std::uint32_t i = queue_.top();
  now_ = t;
  if (i == tick_slot_) {
    shear_tick();
    return true;
  }
  if (crossing_time_[i] <= candidate_[i].time) {
    cross_cell_face(i);
    return true;
  }
  const Candidate c = candidate_[i];
  if (fresh(c)) {
    collide(i, c.partner);
  } else {
    ++stats_.invalid_events;
    rescan(i);
    schedule(i);
  }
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
    p_.position[i] = state_[i].x;
    p_.velocity[i] = state_[i].v;
    if (candidate_[i].time < never) candidate_[i].time -= now_;
    if (crossing_time_[i] < never) crossing_time_[i] -= now_;
    last_collision_[i] -= now_;
  }
  queue_.shift(now_);
  if (next_tick_ < never) next_tick_ -= now_;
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
    // Crossing: recomputed from the position and the cell, independently of the queue.
    for (int k = 0; k < 3; ++k) {
      const double v = state_[i].v[k];
      const int c = cell_of_[i][k];
      if (v == 0.0 || (!box_.periodic(k) && ((v > 0.0 && c == cells_[k] - 1) || (v < 0.0 && c == 0)))) continue;
      const double boundary = box_.lo()[k] + (v > 0.0 ? c + 1 : c) * cell_width_[k];
      const double t = std::max(now_, state_[i].t + (boundary - state_[i].x[k]) / v);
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
            const double t = pair_time(xi, state_[i].v, state_[i].r, j, shift, vshift);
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
    if (crossing_time_[i] <= candidate_[i].time) return {t, i, -1};
    const Candidate c = candidate_[i];
    if (fresh(c)) return {t, std::min<std::int64_t>(i, c.partner), std::max<std::int64_t>(i, c.partner)};
    now_ = t;  // lazy invalidation: re-predict and look again
    ++stats_.invalid_events;
    rescan(i);
    schedule(i);
  }
}

}  // namespace granrheo::core
