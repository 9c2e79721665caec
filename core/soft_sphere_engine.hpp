#pragma once
// Soft-sphere DEM engine: velocity-Verlet for translation and rotation, Verlet half list
// with automatic rebuild, Newton's third law with per-thread row blocks (no data race,
// deterministic for a given thread count). Templated on the contact model so that the
// force loop is inlined and makes no virtual call.
#include <omp.h>

#include <algorithm>
#include <concepts>
#include <limits>
#include <sstream>
#include <vector>

#include "core/box.hpp"
#include "core/errors.hpp"
#include "core/neighbor_list.hpp"
#include "core/pair_input.hpp"
#include "core/particles.hpp"
#include "core/simd.hpp"

namespace granrheo::core {

template <class M>
concept SoftContactModel = requires(const M m, const PairInput& in, typename M::History& h,
                                    const BasicPairInput<simd::Pack>& pack,
                                    typename M::template HistoryT<simd::Pack>& hp) {
  { m.evaluate(pack, hp) } -> std::same_as<BasicPairForce<simd::Pack>>;
  { m.evaluate(in, h) } -> std::same_as<PairForce>;
  { M::needs_rotation } -> std::convertible_to<bool>;
  { m.elastic_energy(in) } -> std::convertible_to<double>;
};

struct EngineOptions {
  double time_step = 0.0;            ///< [s] dt
  double skin = 0.0;                 ///< [m] Verlet skin
  int resort_every_builds = 20;      ///< re-sort grains in memory every so many list builds (0: never)
  double max_overlap_fraction = 0.1; ///< limit on delta / min(d_i, d_j) before the run stops
  /// Limit on |v| dt / R: a grain moving farther than its radius in one step may tunnel.
  double max_step_fraction = 1.0;
};

struct StepStats {
  std::size_t contacts = 0;  ///< overlapping pairs at the last force evaluation
  double max_overlap_fraction = 0.0;  ///< max delta / min(d_i, d_j) at the last evaluation
};

template <SoftContactModel Model>
class SoftSphereEngine {
 public:
  using History = typename Model::History;

  SoftSphereEngine(Particles& particles, const Box& box, const Model& model, EngineOptions opt)
      : p_(particles), box_(box), model_(model), opt_(opt), list_(opt.skin) {
    require(opt.time_step > 0.0, "time step dt", opt.time_step, "> 0 s");
    require(opt.skin > 0.0, "neighbour skin", opt.skin, "> 0 m");
    require(opt.max_overlap_fraction > 0.0, "max_overlap_fraction", opt.max_overlap_fraction, "> 0");
    list_.rebuild(p_, box_, opt_.resort_every_builds > 0);
    compute_forces();
  }

  /// One velocity-Verlet step of dt.
  void step() {
    kick_and_drift();
    if (needs_rebuild()) {
      const bool resort = opt_.resort_every_builds > 0 &&
                          list_.builds() % static_cast<std::size_t>(opt_.resort_every_builds) == 0;
      list_.rebuild(p_, box_, resort);
    }
    compute_forces();
    kick(0.5 * opt_.time_step);
    ++steps_;
  }
  void run(std::size_t steps) {
    for (std::size_t s = 0; s < steps; ++s) step();
  }

  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  const Box& box() const { return box_; }
  const Model& model() const { return model_; }
  const EngineOptions& options() const { return opt_; }
  const NeighborList<History>& neighbor_list() const { return list_; }
  NeighborList<History>& neighbor_list() { return list_; }
  std::size_t steps() const { return steps_; }
  std::size_t list_builds() const { return list_.builds(); }
  /// Bytes held by the engine besides the particle arrays (lists, history, buffers).
  std::size_t bytes() const {
    std::size_t b = list_.bytes() + block_.capacity() * sizeof(std::size_t);
    for (const auto& f : foreign_) b += f.capacity() * sizeof(ForeignReaction);
    b += batch_.size() * sizeof(ContactBatch);
    return b;
  }
  const StepStats& stats() const { return stats_; }
  /// Forces a list rebuild (optionally with re-sort) and a fresh force evaluation.
  void rebuild(bool resort) {
    list_.rebuild(p_, box_, resort);
    compute_forces();
  }

  /// [J] elastic energy stored in the normal springs of all overlapping pairs.
  double elastic_energy() const {
    double u = 0.0;
    for_each_overlap([&](std::size_t, std::size_t, std::size_t, const PairInput& in) {
      u += model_.elastic_energy(in);
    });
    return u;
  }

  /// Calls f(i, j, k, input) for every overlapping pair (k: its slot in the list).
  template <class F>
  void for_each_overlap(F&& f) const {
    const auto& start = list_.pairs().row_start();
    const auto& nbr = list_.pairs().neighbour();
    const std::size_t n = p_.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
        PairInput in;
        if (pair_input(i, nbr[k], in)) f(i, std::size_t{nbr[k]}, std::size_t{k}, in);
      }
  }

 private:
  static constexpr bool rotation = Model::needs_rotation;

  bool pair_input(std::size_t i, std::size_t j, PairInput& in) const {
    const Vec3 d = box_.minimum_image(p_.position[i] - p_.position[j]);
    const double rsum = p_.radius[i] + p_.radius[j];
    const double r2 = norm2(d);
    if (r2 >= rsum * rsum) return false;
    fill_pair_input(i, j, d, r2, in);
    return true;
  }

  /// PairInput of an overlapping pair with minimum-image separation d, r2 = |d|^2.
  void fill_pair_input(std::size_t i, std::size_t j, const Vec3& d, double r2, PairInput& in) const {
    const double r = std::sqrt(r2);
    in.distance = r;
    in.normal = (1.0 / r) * d;
    in.radius_i = p_.radius[i];
    in.radius_j = p_.radius[j];
    in.overlap = in.radius_i + in.radius_j - r;
    in.effective_mass = 1.0 / (p_.inv_mass[i] + p_.inv_mass[j]);
    in.relative_velocity = p_.velocity[i] - p_.velocity[j];
    if constexpr (rotation) {
      in.omega_i = p_.angular_velocity[i];
      in.omega_j = p_.angular_velocity[j];
    }
  }

  bool needs_rebuild() const {
    const double limit = 0.25 * opt_.skin * opt_.skin;  // (skin/2)^2
    return max_displacement2_ > limit;
  }

  void kick_and_drift() {
    const double h = 0.5 * opt_.time_step, dt = opt_.time_step;
    const std::size_t n = p_.size();
    const auto& ref = list_.reference_position();
    double disp2 = 0.0;
    std::size_t fast = n;  // first grain that moved too far in one step
#pragma omp parallel for schedule(static) reduction(max : disp2) reduction(min : fast)
    for (std::size_t i = 0; i < n; ++i) {
      Vec3& v = p_.velocity[i];
      v += (h * p_.inv_mass[i]) * p_.force[i];
      if constexpr (rotation) p_.angular_velocity[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
      const double limit = opt_.max_step_fraction * p_.radius[i];
      if (!(norm2(v) * dt * dt < limit * limit)) fast = std::min(fast, i);  // also NaN
      p_.position[i] += dt * v;
      disp2 = std::max(disp2, norm2(p_.position[i] - ref[i]));
    }
    max_displacement2_ = disp2;
    if (fast < n) report_fast_grain(fast);
  }

  void kick(double h) {
    const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      p_.velocity[i] += (h * p_.inv_mass[i]) * p_.force[i];
      if constexpr (rotation) p_.angular_velocity[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
    }
  }

  struct OverlapRecord {
    double fraction = 0.0;  ///< overlap / smaller diameter
    double overlap = 0.0;   ///< [m] of that contact: any larger fraction needs a larger overlap
    std::size_t i = 0, j = 0;
  };

  /// Reaction on a grain owned by another thread's block, applied after the loop.
  struct ForeignReaction {
    std::uint32_t j;
    Vec3 force, torque;
  };

  /// Scratch of one thread: up to `size` contacts between detection and scatter.
  struct ContactBatch {
    static constexpr int size = 128;
    std::uint32_t i[size], j[size], k[size];
    Vec3 separation[size];
    double distance2[size], overlap[size];
    Vec3 force[size], torque_i[size], torque_j[size];
  };

  // Full packs of contacts go through the SIMD instantiation of the model (gathers in,
  // scatters out); the remainder through the scalar one. Both are the same source.
  void evaluate_batch(ContactBatch& b, int nc, History* history) const {
    using simd::Pack;
    constexpr int W = simd::width;
    int c = 0;
    for (; c + W <= nc; c += W) {
      auto gather = [&](const auto& field) { return Pack([&](auto l) { return field(c + l); }); };
      auto gather3 = [&](const std::vector<Vec3>& v, const std::uint32_t* idx) {
        return BasicVec3<Pack>{gather([&](int q) { return v[idx[q]].x; }),
                               gather([&](int q) { return v[idx[q]].y; }),
                               gather([&](int q) { return v[idx[q]].z; })};
      };
      BasicPairInput<Pack> in;
      const Pack r2 = gather([&](int q) { return b.distance2[q]; });
      const Pack r = std::experimental::sqrt(r2);
      const Pack inv_r = 1.0 / r;
      in.distance = r;
      in.normal = {gather([&](int q) { return b.separation[q].x; }) * inv_r,
                   gather([&](int q) { return b.separation[q].y; }) * inv_r,
                   gather([&](int q) { return b.separation[q].z; }) * inv_r};
      in.radius_i = gather([&](int q) { return p_.radius[b.i[q]]; });
      in.radius_j = gather([&](int q) { return p_.radius[b.j[q]]; });
      in.overlap = in.radius_i + in.radius_j - r;
      in.effective_mass = 1.0 / (gather([&](int q) { return p_.inv_mass[b.i[q]]; }) +
                                 gather([&](int q) { return p_.inv_mass[b.j[q]]; }));
      in.relative_velocity = gather3(p_.velocity, b.i) - gather3(p_.velocity, b.j);
      if constexpr (rotation) {
        in.omega_i = gather3(p_.angular_velocity, b.i);
        in.omega_j = gather3(p_.angular_velocity, b.j);
      }
      typename Model::template HistoryT<Pack> h{};
      if constexpr (NeighborList<History>::has_history)
        h.xi = {gather([&](int q) { return history[b.k[q]].xi.x; }),
                gather([&](int q) { return history[b.k[q]].xi.y; }),
                gather([&](int q) { return history[b.k[q]].xi.z; })};
      const BasicPairForce<Pack> pf = model_.evaluate(in, h);
      for (int l = 0; l < W; ++l) {
        const int q = c + l;
        if constexpr (NeighborList<History>::has_history)
          history[b.k[q]].xi = {h.xi.x[l], h.xi.y[l], h.xi.z[l]};
        b.force[q] = {pf.force.x[l], pf.force.y[l], pf.force.z[l]};
        if constexpr (rotation) {
          b.torque_i[q] = {pf.torque_i.x[l], pf.torque_i.y[l], pf.torque_i.z[l]};
          b.torque_j[q] = {pf.torque_j.x[l], pf.torque_j.y[l], pf.torque_j.z[l]};
        }
        b.overlap[q] = in.overlap[l];
      }
    }
    for (; c < nc; ++c) {
      PairInput in;
      fill_pair_input(b.i[c], b.j[c], b.separation[c], b.distance2[c], in);
      History no_history{};
      History& h = [&]() -> History& {
        if constexpr (NeighborList<History>::has_history) return history[b.k[c]];
        else return no_history;
      }();
      const PairForce pf = model_.evaluate(in, h);
      b.force[c] = pf.force;
      b.torque_i[c] = pf.torque_i;
      b.torque_j[c] = pf.torque_j;
      b.overlap[c] = in.overlap;
    }
  }

  /// Splits rows into one contiguous block per thread with equal numbers of list entries.
  void split_rows(int nthreads) {
    const auto& start = list_.pairs().row_start();
    const std::size_t n = p_.size();
    block_.assign(static_cast<std::size_t>(nthreads) + 1, n);
    block_[0] = 0;
    const double per = static_cast<double>(start[n]) / nthreads;
    std::size_t i = 0;
    for (int t = 1; t < nthreads; ++t) {
      while (i < n && start[i] < per * t) ++i;
      block_[t] = i;
    }
    blocks_for_build_ = list_.builds();
    foreign_.resize(static_cast<std::size_t>(nthreads));
    for (auto& f : foreign_) f.reserve(n / static_cast<std::size_t>(nthreads) + 64);
    batch_.resize(static_cast<std::size_t>(nthreads));
  }

  // Newton's third law without races: thread t owns the rows of its block and the force and
  // torque slots of the same grains. A reaction on a grain of another block goes to the
  // thread's foreign list and is added after a barrier by the owner, scanning threads in
  // order, so the summation order (and the result) depends only on the thread count.
  void compute_forces() {
    const int nthreads = omp_get_max_threads();
    if (block_.size() != static_cast<std::size_t>(nthreads) + 1 || blocks_for_build_ != list_.builds())
      split_rows(nthreads);
    foreign_.resize(static_cast<std::size_t>(nthreads));
    worst_.assign(static_cast<std::size_t>(nthreads), OverlapRecord{});
    std::size_t contacts = 0;
    const auto& start = list_.pairs().row_start();
    const auto& nbr = list_.pairs().neighbour();
    History* history = list_.history();
    Vec3* f = p_.force.data();
    Vec3* tq = p_.torque.data();

#pragma omp parallel num_threads(nthreads) reduction(+ : contacts)
    {
      const int t = omp_get_thread_num();
      const std::size_t first = block_[t], last = block_[t + 1];
      std::vector<ForeignReaction>& foreign = foreign_[static_cast<std::size_t>(t)];
      ContactBatch& batch = batch_[static_cast<std::size_t>(t)];
      foreign.clear();
      std::fill(f + first, f + last, Vec3{});
      if constexpr (rotation) std::fill(tq + first, tq + last, Vec3{});
      OverlapRecord w;

      // Contacts are detected over the block's list entries a SIMD pack at a time, collected
      // into a batch, evaluated by the SIMD instantiation of the model, then scattered.
      using simd::Pack;
      constexpr int W = simd::width;
      const std::uint32_t* owner = list_.pairs().owner().data();
      const std::uint32_t* j_of = nbr.data();
      int nc = 0;
      auto flush = [&]() {
        evaluate_batch(batch, nc, history);
        for (int c = 0; c < nc; ++c) {
          const std::size_t ci = batch.i[c], cj = batch.j[c];
          f[ci] += batch.force[c];
          if constexpr (rotation) tq[ci] += batch.torque_i[c];
          if (cj < last) {
            f[cj] -= batch.force[c];
            if constexpr (rotation) tq[cj] += batch.torque_j[c];
          } else {
            foreign.push_back({static_cast<std::uint32_t>(cj), batch.force[c], batch.torque_j[c]});
          }
          if (batch.overlap[c] > w.overlap) {  // cheap pre-check; the fraction needs a division
            const double frac =
                batch.overlap[c] / (2.0 * std::min(p_.radius[ci], p_.radius[cj]));
            if (frac > w.fraction) w = {frac, batch.overlap[c], ci, cj};
          }
        }
        contacts += static_cast<std::size_t>(nc);
        nc = 0;
      };
      auto keep = [&](std::uint32_t k, const Vec3& d, double r2) {
        batch.i[nc] = owner[k];
        batch.j[nc] = j_of[k];
        batch.k[nc] = k;
        batch.separation[nc] = d;
        batch.distance2[nc] = r2;
        ++nc;
      };
      auto separated = [&](std::uint32_t k) {
        if constexpr (NeighborList<History>::has_history)
          if (history[k].active()) history[k].reset();  // a store only when it separates
      };
      const std::uint32_t k_end = start[last];
      std::uint32_t k = start[first];
      for (; k + W <= k_end; k += W) {
        if (nc > ContactBatch::size - W) flush();
        auto gather = [&](const std::vector<double>& v, const std::uint32_t* idx) {
          return Pack([&](auto l) { return v[idx[k + l]]; });
        };
        auto gather3 = [&](const std::vector<Vec3>& v, const std::uint32_t* idx) {
          return BasicVec3<Pack>{Pack([&](auto l) { return v[idx[k + l]].x; }),
                                 Pack([&](auto l) { return v[idx[k + l]].y; }),
                                 Pack([&](auto l) { return v[idx[k + l]].z; })};
        };
        const BasicVec3<Pack> d =
            box_.minimum_image(gather3(p_.position, owner) - gather3(p_.position, j_of));
        const Pack r2 = norm2(d);
        const Pack rsum = gather(p_.radius, owner) + gather(p_.radius, j_of);
        const auto touching = r2 < rsum * rsum;
        for (int l = 0; l < W; ++l) {
          if (touching[l]) keep(k + l, {d.x[l], d.y[l], d.z[l]}, r2[l]);
          else separated(k + l);
        }
      }
      for (; k < k_end; ++k) {
        if (nc == ContactBatch::size) flush();
        const Vec3 d = box_.minimum_image(p_.position[owner[k]] - p_.position[j_of[k]]);
        const double rsum = p_.radius[owner[k]] + p_.radius[j_of[k]];
        const double r2 = norm2(d);
        if (r2 < rsum * rsum) keep(k, d, r2);
        else separated(k);
      }
      flush();
      worst_[static_cast<std::size_t>(t)] = w;
      if (nthreads > 1) {
#pragma omp barrier
        for (int s = 0; s < nthreads; ++s)
          for (const ForeignReaction& r : foreign_[static_cast<std::size_t>(s)])
            if (r.j >= first && r.j < last) {
              f[r.j] -= r.force;
              if constexpr (rotation) tq[r.j] += r.torque;
            }
      }
    }
    OverlapRecord worst_all;
    for (const auto& w : worst_)
      if (w.fraction > worst_all.fraction) worst_all = w;
    stats_.contacts = contacts;
    stats_.max_overlap_fraction = worst_all.fraction;
    if (!(worst_all.fraction <= opt_.max_overlap_fraction)) report_overlap(worst_all);
  }

  [[noreturn]] void report_overlap(const OverlapRecord& w) const {
    std::ostringstream msg;
    msg << "overlap limit exceeded at step " << steps_ << ": contact between grains "
        << p_.id[w.i] << " and " << p_.id[w.j] << " has overlap " << w.fraction
        << " of the smaller diameter (limit max_overlap_fraction = " << opt_.max_overlap_fraction
        << "); the grains are too soft for the load, the time step too large, or the initial "
           "packing overlaps (relax it first)";
    throw SimulationError(msg.str());
  }

  [[noreturn]] void report_fast_grain(std::size_t i) const {
    std::ostringstream msg;
    const Vec3& v = p_.velocity[i];
    msg << "grain " << p_.id[i] << " moved " << norm(v) * opt_.time_step / p_.radius[i]
        << " radii in one step at step " << steps_ << " (|v| = " << norm(v)
        << " m/s, limit max_step_fraction = " << opt_.max_step_fraction
        << " radii); reduce the time step or the driving velocity";
    throw SimulationError(msg.str());
  }

  Particles& p_;
  Box box_;
  Model model_;
  EngineOptions opt_;
  NeighborList<History> list_;
  std::vector<std::size_t> block_;  // thread t owns rows [block_[t], block_[t+1])
  std::size_t blocks_for_build_ = 0;
  std::vector<std::vector<ForeignReaction>> foreign_;
  std::vector<ContactBatch> batch_;
  std::vector<OverlapRecord> worst_;
  double max_displacement2_ = 0.0;
  std::size_t steps_ = 0;
  StepStats stats_;
};

}  // namespace granrheo::core
