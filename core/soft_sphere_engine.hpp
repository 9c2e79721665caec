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

namespace granrheo::core {

template <class M>
concept SoftContactModel = requires(const M m, const PairInput& in, typename M::History& h) {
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
    const double r = std::sqrt(r2);
    in.distance = r;
    in.normal = (1.0 / r) * d;
    in.overlap = rsum - r;
    in.radius_i = p_.radius[i];
    in.radius_j = p_.radius[j];
    in.effective_mass = 1.0 / (p_.inv_mass[i] + p_.inv_mass[j]);
    in.relative_velocity = p_.velocity[i] - p_.velocity[j];
    if constexpr (rotation) {
      in.omega_i = p_.angular_velocity[i];
      in.omega_j = p_.angular_velocity[j];
    }
    return true;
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
      foreign.clear();
      std::fill(f + first, f + last, Vec3{});
      if constexpr (rotation) std::fill(tq + first, tq + last, Vec3{});
      OverlapRecord w;
      History no_history{};

      for (std::size_t i = first; i < last; ++i) {
        Vec3 fi{}, ti{};
        for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
          const std::size_t j = nbr[k];
          PairInput in;
          if (!pair_input(i, j, in)) {
            if constexpr (NeighborList<History>::has_history)
              if (history[k].active()) history[k].reset();  // a store only when it separates
            continue;
          }
          History& h = [&]() -> History& {
            if constexpr (NeighborList<History>::has_history) return history[k];
            else return no_history;
          }();
          const PairForce pf = model_.evaluate(in, h);
          fi += pf.force;
          if constexpr (rotation) ti += pf.torque_i;
          if (j < last) {
            f[j] -= pf.force;
            if constexpr (rotation) tq[j] += pf.torque_j;
          } else {
            foreign.push_back({static_cast<std::uint32_t>(j), pf.force, pf.torque_j});
          }
          ++contacts;
          if (in.overlap > w.overlap) {  // cheap pre-check; the fraction needs a division
            const double frac = in.overlap / (2.0 * std::min(in.radius_i, in.radius_j));
            if (frac > w.fraction) w = {frac, in.overlap, i, j};
          }
        }
        f[i] += fi;
        if constexpr (rotation) tq[i] += ti;
      }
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
  std::vector<OverlapRecord> worst_;
  double max_displacement2_ = 0.0;
  std::size_t steps_ = 0;
  StepStats stats_;
};

}  // namespace granrheo::core
