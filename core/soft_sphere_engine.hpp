#pragma once
// Soft-sphere DEM engine: velocity-Verlet for translation and rotation, Verlet half list
// with automatic rebuild, Newton's third law with per-thread row blocks (no data race,
// deterministic for a given thread count). Templated on the contact model so that the
// force loop is inlined and makes no virtual call.
#include <omp.h>

#include <algorithm>
#include <concepts>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include "core/box.hpp"
#include "core/contact_force.hpp"
#include "core/errors.hpp"
#include "core/neighbor_list.hpp"
#include "core/pair_input.hpp"
#include "core/particles.hpp"
#include "core/prefetch.hpp"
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
  /// m* of a contact with a frozen (plate) grain: false, m_free (SPEC §1, a wall of infinite
  /// mass); true, m_i m_j/(m_i + m_j) with the frozen grain's own mass (LAMMPS without
  /// fix rigid). Only the damping uses m*.
  bool frozen_grain_own_mass = false;
  /// The force loop's prefetches of the partners' lines (core/prefetch.hpp): `automatic`
  /// where the engine's state (particles, lists, histories) outgrows the shared cache (L3),
  /// where they hide the partners' loads from memory; below it they only cost instructions
  /// (docs/numerics.md). Results do not depend on it.
  Prefetch prefetch = Prefetch::automatic;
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
    for (double r : p_.radius) max_radius_ = std::max(max_radius_, r);
    list_.rebuild(p_, box_, opt_.resort_every_builds > 0);
    refresh_contact_masses();
    builds_seen_ = list_.builds();
    set_prefetch(opt_.prefetch);
    compute_forces();
  }

  /// Switches the force loop's partner prefetches (EngineOptions::prefetch) between steps:
  /// the run goes on bit for bit as it would have (`granrheo bench --prefetch-ab`).
  void set_prefetch(Prefetch prefetch) {
    opt_.prefetch = prefetch;
    prefetch_partners_ = prefetch_on(prefetch, p_.bytes() + bytes(), shared_cache_bytes());
  }
  bool prefetches_partners() const { return prefetch_partners_; }

  /// One velocity-Verlet step of dt: the opening half kick and the drift, the list rebuilt
  /// when an unlisted pair could touch, the forces with the closing half kick. A step without
  /// a rebuild runs in one parallel region (each thread drifts the grains of its own row
  /// block, then evaluates their forces); the arithmetic is the same either way.
  void step() {
    const double h = 0.5 * opt_.time_step;
    bool forces_done = false;
    if (blocks_current()) forces_done = drift_then_forces(h);
    else kick_and_drift();
    if (!forces_done) {
      if (needs_rebuild()) {
        const bool resort = opt_.resort_every_builds > 0 &&
                            list_.builds() % static_cast<std::size_t>(opt_.resort_every_builds) == 0;
        list_.rebuild(p_, box_, resort);
        refresh_contact_masses();
      }
      compute_forces(h);
    }
    ++steps_;
  }
  void run(std::size_t steps) {
    for (std::size_t s = 0; s < steps; ++s) step();
  }

  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  const Box& box() const { return box_; }
  /// Lees-Edwards images along z moving at velocity [m/s] along x, the +z image now at offset
  /// [m] (Box::set_lees_edwards); the images then move with every step, and a contact across
  /// the z faces sees the image's velocity. Rebuilds the list (the pairs across the faces change).
  void set_lees_edwards(double velocity, double offset) {
    box_.set_lees_edwards(velocity, offset);
    rebuild(false);
  }
  /// The Lees-Edwards images' velocity [m/s] from now on (the offset goes on from where it is).
  void set_shear_velocity(double velocity) { box_.set_lees_edwards(velocity, box_.shear_offset()); }
  /// Changes the box height to `height` [m], the grains' z scaled about the bottom face (an
  /// affine compression or dilation, for a pressure servo on a periodic box). The list stays
  /// valid: the rebuild test counts the scaling as displacement.
  void set_box_height(double height) {
    require(height > 0.0, "box height", height, "> 0 m");
    const Vec3 lo = box_.lo(), hi = box_.hi();
    const double scale = height / (hi.z - lo.z);
    const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p_.position[i].z = lo.z + (p_.position[i].z - lo.z) * scale;
    Box resized(lo, {hi.x, hi.y, lo.z + height}, {box_.periodic(0), box_.periodic(1), box_.periodic(2)});
    if (box_.sheared()) resized.set_lees_edwards(box_.shear_velocity(), box_.shear_offset());
    box_ = resized;
  }
  /// [N m] sum over contacts of F_z d_z at the last force evaluation (F on i, d = x_i - x_j,
  /// minimum image): the contact part of V sigma_zz, compression positive.
  double contact_virial_zz() const { return virial_zz_; }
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
    for (const auto& r : recorded_) b += r.capacity() * sizeof(ContactForce);
    b += batch_.size() * sizeof(ContactBatch);
    return b;
  }
  const StepStats& stats() const { return stats_; }

  /// Saves or loads the complete state (grains in their current order, list, histories,
  /// counters), so that a loaded engine steps exactly as the saved one would have; the
  /// Archive scopes names (rheometer/checkpoint_archive.hpp). The box (its height and
  /// Lees-Edwards images) is the caller's to save: a loading engine is built with it.
  template <class Archive>
  void serialize(Archive& ar) {
    ar.scopes.push("particles");
    p_.serialize(ar);
    ar.scopes.pop();
    ar.scopes.push("list");
    list_.serialize(ar, p_.size());
    ar.scopes.pop();
    ar("steps", steps_);
    ar("steps_since_build", steps_since_build_);
    ar("builds_seen", builds_seen_);
    ar("affine_rate", affine_rate_);
    ar("contact_virial_zz", virial_zz_);
    ar("affine_origin_z", affine_origin_z_);
    ar("max_displacement2", max_displacement2_);
    ar("record_next", record_next_);
    ar("stats", stats_);
    if constexpr (Archive::loading) {
      blocks_for_build_ = static_cast<std::size_t>(-1);  // re-split the rows
      refresh_contact_masses();                          // the loaded order of the grains
    }
  }

  /// The next force evaluation also records every contact (costs one store per contact,
  /// only on that evaluation); read them with recorded_contacts().
  void record_contacts_at_next_evaluation() { record_next_ = true; }
  /// Contacts of the last recording evaluation, one list per thread (empty if none).
  const std::vector<std::vector<ContactForce>>& recorded_contacts() const { return recorded_; }
  /// Declares the mean flow v_x = rate (z - origin_z) [1/s, m]: the rebuild test then measures
  /// displacements relative to it, so a sheared packing rebuilds when grains move relative to
  /// their neighbours, not when the flow carries them (any rate keeps the list exact; the
  /// closer to the real flow, the rarer the rebuilds).
  void set_affine_flow(double rate, double origin_z) {
    affine_rate_ = rate;
    affine_origin_z_ = origin_z;
  }
  /// Forces a list rebuild (optionally with re-sort) and a fresh force evaluation.
  void rebuild(bool resort) {
    list_.rebuild(p_, box_, resort);
    refresh_contact_masses();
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
    const Vec3 raw = p_.position[i] - p_.position[j];
    const Vec3 d = box_.minimum_image(raw);
    const double rsum = p_.radius[i] + p_.radius[j];
    const double r2 = norm2(d);
    if (r2 >= rsum * rsum) return false;
    fill_pair_input(i, j, d, r2, in, box_.sheared() ? box_.z_image(raw.z) : 0.0);
    return true;
  }

  /// PairInput of an overlapping pair with minimum-image separation d, r2 = |d|^2; z_image:
  /// which Lees-Edwards image of j (Box::z_image), whose velocity is v_j + z_image U e_x.
  void fill_pair_input(std::size_t i, std::size_t j, const Vec3& d, double r2, PairInput& in,
                       double z_image = 0.0) const {
    const double r = std::sqrt(r2);
    in.distance = r;
    in.normal = (1.0 / r) * d;
    in.radius_i = p_.radius[i];
    in.radius_j = p_.radius[j];
    in.overlap = in.radius_i + in.radius_j - r;
    const double* inv_m = contact_inv_mass();
    in.effective_mass = 1.0 / (inv_m[i] + inv_m[j]);
    in.relative_velocity = p_.velocity[i] - p_.velocity[j];
    in.relative_velocity.x -= z_image * box_.shear_velocity();
    if constexpr (rotation) {
      in.omega_i = p_.angular_velocity[i];
      in.omega_j = p_.angular_velocity[j];
    }
  }

  // [1/kg] the inverse masses of m* (EngineOptions::frozen_grain_own_mass), for the
  // particles' current order: after every list build (which may re-sort) and every load.
  void refresh_contact_masses() {
    if (!opt_.frozen_grain_own_mass) return;
    frozen_own_inv_mass_.resize(p_.size());
    for (std::size_t i = 0; i < p_.size(); ++i)
      frozen_own_inv_mass_[i] = p_.frozen[i] ? 1.0 / p_.mass[i] : p_.inv_mass[i];
  }
  const double* contact_inv_mass() const {
    return opt_.frozen_grain_own_mass ? frozen_own_inv_mass_.data() : p_.inv_mass.data();
  }

  // The list stays valid while no unlisted pair can touch. With the displacements since the
  // build split into the affine shear field u = gdot tau (z_ref - z0) e_x and residuals rho,
  // a pair's separation shrinks by at most 2 max|rho| + gdot tau |z_ij|, and an unlisted
  // pair had r_ij >= 2 R_max + skin at the build: rebuild when that eats the skin. Without
  // an affine field this is the usual test max displacement > skin/2. The reference positions
  // are floats: their rounding error is added to every displacement.
  bool needs_rebuild() const { return rebuild_due(max_displacement2_); }
  /// The same test for a largest residual displacement^2 disp2 [m^2].
  bool rebuild_due(double disp2) const {
    const double tau = static_cast<double>(steps_since_build_) * opt_.time_step;
    const double shear = std::abs(affine_rate_) * tau;
    const double margin = opt_.skin * (1.0 - shear) - shear * 2.0 * max_radius_;
    return margin <= 0.0 || 2.0 * (std::sqrt(disp2) + list_.reference_error()) > margin;
  }

  /// What the drift of any range of grains needs: the half step, the list's reference
  /// positions and the affine shear field since the build.
  struct DriftPlan {
    double h = 0.0, dt = 0.0, shift_per_z = 0.0, z0 = 0.0;  // [s], [s], [1], [m]
    Vec3 lo;                                                // [m] box corner of the references
    const std::array<float, 3>* ref = nullptr;
  };
  struct DriftResult {
    double disp2 = 0.0;  // [m^2] largest residual displacement since the build
    std::size_t fast = std::numeric_limits<std::size_t>::max();  // first grain that moved too far in one step (>= n: none)
  };

  // Counts the step against the list, then moves the Lees-Edwards images to where the
  // positions will be (the drift itself does not read them).
  DriftPlan begin_drift() {
    DriftPlan d;
    d.h = 0.5 * opt_.time_step, d.dt = opt_.time_step;
    d.ref = list_.reference_offset().data();
    d.lo = box_.lo();
    if (list_.builds() != builds_seen_) builds_seen_ = list_.builds(), steps_since_build_ = 0;
    ++steps_since_build_;
    // Affine displacement of a grain since the build: shift_per_z (z_ref - z0) along x.
    d.shift_per_z = affine_rate_ * static_cast<double>(steps_since_build_) * d.dt;
    d.z0 = affine_origin_z_;
    if (box_.sheared()) box_.advance_shear(d.dt);
    return d;
  }

  /// Opening half kick and drift of grains [first, last), folded into r.
  void drift_range(const DriftPlan& d, std::size_t first, std::size_t last, DriftResult& r) {
    for (std::size_t i = first; i < last; ++i) {
      Vec3& v = p_.velocity[i];
      v += (d.h * p_.inv_mass[i]) * p_.force[i];
      if constexpr (rotation) p_.angular_velocity[i] += (d.h * p_.inv_inertia[i]) * p_.torque[i];
      const double limit = opt_.max_step_fraction * p_.radius[i];
      if (!(norm2(v) * d.dt * d.dt < limit * limit)) r.fast = std::min(r.fast, i);  // also NaN
      p_.position[i] += d.dt * v;
      const Vec3 x_ref{d.lo.x + d.ref[i][0], d.lo.y + d.ref[i][1], d.lo.z + d.ref[i][2]};
      Vec3 rho = p_.position[i] - x_ref;
      rho.x -= d.shift_per_z * (x_ref.z - d.z0);
      r.disp2 = std::max(r.disp2, norm2(rho));
    }
  }

  void end_drift(const DriftResult& r) {
    max_displacement2_ = r.disp2;
    if (r.fast < p_.size()) report_fast_grain(r.fast);
  }

  void kick_and_drift() {
    const DriftPlan plan = begin_drift();
    const std::size_t n = p_.size();
    double disp2 = 0.0;
    std::size_t fast = n;
#pragma omp parallel reduction(max : disp2) reduction(min : fast)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
      DriftResult r{0.0, n};
      drift_range(plan, n * t / nt, n * (t + 1) / nt, r);
      disp2 = std::max(disp2, r.disp2);
      fast = std::min(fast, r.fast);
    }
    end_drift({disp2, fast});
  }

  bool blocks_current() const {
    const std::size_t nthreads = static_cast<std::size_t>(omp_get_max_threads());
    return block_.size() == nthreads + 1 && blocks_for_build_ == list_.builds();
  }

  // The step's drift and forces in one parallel region: after the drift of its own block
  // each thread folds all blocks' results in thread order (max and min: exact), so all agree
  // on the rebuild test; without a rebuild they go on to the forces. Returns whether the
  // forces were evaluated (if not, the list is due for a rebuild and the drift is done).
  bool drift_then_forces(double kick_h) {
    const int nthreads = static_cast<int>(block_.size()) - 1;
    const std::size_t n = p_.size();
    const DriftPlan plan = begin_drift();
    drift_results_.resize(static_cast<std::size_t>(nthreads));
    begin_forces(nthreads);
    DriftResult all{0.0, n};
    bool due = false;
#pragma omp parallel num_threads(nthreads)
    {
      const int t = omp_get_thread_num();
      DriftResult r{0.0, n};
      drift_range(plan, block_[static_cast<std::size_t>(t)], block_[static_cast<std::size_t>(t) + 1], r);
      drift_results_[static_cast<std::size_t>(t)] = r;
#pragma omp barrier
      DriftResult folded{0.0, n};
      for (const DriftResult& d : drift_results_)
        folded.disp2 = std::max(folded.disp2, d.disp2), folded.fast = std::min(folded.fast, d.fast);
      const bool rebuild = folded.fast < n || rebuild_due(folded.disp2);
      if (t == 0) all = folded, due = rebuild;
      if (!rebuild) force_block(t, nthreads, kick_h);
    }
    end_drift(all);
    if (due) {
      record_next_ = recording_;  // the recording goes to the evaluation after the rebuild
      return false;
    }
    end_forces();
    return true;
  }

  /// Half kick of h [s] for grains [first, last).
  void kick_range(double h, std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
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

  /// Scratch of one thread: up to `size` contacts between detection and scatter, as
  /// structure of arrays so that packs load and store whole.
  struct alignas(64) ContactBatch {
    static constexpr int size = 256;
    std::uint32_t i[size], j[size], k[size];
    double dx[size], dy[size], dz[size], distance2[size], overlap[size];
    double z_image[size];  ///< Lees-Edwards image of j (Box::z_image), only with sheared boxes
    double fx[size], fy[size], fz[size];
    double tix[size], tiy[size], tiz[size], tjx[size], tjy[size], tjz[size];
    Vec3 force(int c) const { return {fx[c], fy[c], fz[c]}; }
    Vec3 torque_i(int c) const { return {tix[c], tiy[c], tiz[c]}; }
    Vec3 torque_j(int c) const { return {tjx[c], tjy[c], tjz[c]}; }
  };

  // Full packs of contacts go through the SIMD instantiation of the model (gathers in,
  // scatters out); the remainder through the scalar one. Both are the same source.
  template <simd::Gather G>
  void evaluate_batch(ContactBatch& b, int nc, History* history) const {
    using simd::Pack;
    constexpr int W = simd::width;
    const auto aligned = std::experimental::element_aligned;
    const double* v = &p_.velocity[0].x;
    const double* w = &p_.angular_velocity[0].x;
    const double* inv_m = contact_inv_mass();
    int c = 0;
    for (; c + W <= nc; c += W) {
      const std::uint32_t* bi = b.i + c;
      const std::uint32_t* bj = b.j + c;
      BasicPairInput<Pack> in;
      const Pack r2(b.distance2 + c, aligned);
      // r correctly rounded, as in the scalar path: the overlap R_i + R_j - r cancels, so an
      // ulp of r is a relative 1e-12 of a small overlap.
      const Pack r = std::experimental::sqrt(r2);
      const Pack inv_r = 1.0 / r;
      in.distance = r;
      in.normal = {Pack(b.dx + c, aligned) * inv_r, Pack(b.dy + c, aligned) * inv_r,
                   Pack(b.dz + c, aligned) * inv_r};
      in.radius_i = simd::gather<G>(p_.radius.data(), bi, 1);
      in.radius_j = simd::gather<G>(p_.radius.data(), bj, 1);
      in.overlap = in.radius_i + in.radius_j - r;
      in.effective_mass = 1.0 / (simd::gather<G>(inv_m, bi, 1) + simd::gather<G>(inv_m, bj, 1));
      BasicVec3<Pack> vi, vj;
      simd::gather3<G>(v, bi, vi.x, vi.y, vi.z);
      simd::gather3<G>(v, bj, vj.x, vj.y, vj.z);
      in.relative_velocity = vi - vj;
      if (box_.sheared()) in.relative_velocity.x -= Pack(b.z_image + c, aligned) * box_.shear_velocity();
      if constexpr (rotation) {
        simd::gather3<G>(w, bi, in.omega_i.x, in.omega_i.y, in.omega_i.z);
        simd::gather3<G>(w, bj, in.omega_j.x, in.omega_j.y, in.omega_j.z);
      }
      typename Model::template HistoryT<Pack> h{};
      double* xi = nullptr;
      if constexpr (NeighborList<History>::has_history) {
        static_assert(sizeof(History) == 3 * sizeof(double));
        xi = &history[0].xi.x;
        simd::gather3<G>(xi, b.k + c, h.xi.x, h.xi.y, h.xi.z);
      }
      const BasicPairForce<Pack> pf = model_.evaluate(in, h);
      if constexpr (NeighborList<History>::has_history) {
        simd::scatter3(xi, b.k + c, h.xi.x, h.xi.y, h.xi.z);
      }
      pf.force.x.copy_to(b.fx + c, aligned);
      pf.force.y.copy_to(b.fy + c, aligned);
      pf.force.z.copy_to(b.fz + c, aligned);
      if constexpr (rotation) {
        pf.torque_i.x.copy_to(b.tix + c, aligned);
        pf.torque_i.y.copy_to(b.tiy + c, aligned);
        pf.torque_i.z.copy_to(b.tiz + c, aligned);
        pf.torque_j.x.copy_to(b.tjx + c, aligned);
        pf.torque_j.y.copy_to(b.tjy + c, aligned);
        pf.torque_j.z.copy_to(b.tjz + c, aligned);
      }
      in.overlap.copy_to(b.overlap + c, aligned);
    }
    for (; c < nc; ++c) {
      PairInput in;
      fill_pair_input(b.i[c], b.j[c], {b.dx[c], b.dy[c], b.dz[c]}, b.distance2[c], in,
                      box_.sheared() ? b.z_image[c] : 0.0);
      History no_history{};
      History& h = [&]() -> History& {
        if constexpr (NeighborList<History>::has_history) return history[b.k[c]];
        else return no_history;
      }();
      const PairForce pf = model_.evaluate(in, h);
      b.fx[c] = pf.force.x, b.fy[c] = pf.force.y, b.fz[c] = pf.force.z;
      b.tix[c] = pf.torque_i.x, b.tiy[c] = pf.torque_i.y, b.tiz[c] = pf.torque_i.z;
      b.tjx[c] = pf.torque_j.x, b.tjy[c] = pf.torque_j.y, b.tjz[c] = pf.torque_j.z;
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
    // Room for every reaction a block can send elsewhere (its entries with j beyond the
    // block), so that the force loop never allocates.
    foreign_.resize(static_cast<std::size_t>(nthreads));
    const auto& nbr = list_.pairs().neighbour();
#pragma omp parallel num_threads(nthreads)
    {
      const int t = omp_get_thread_num();
      std::size_t count = 0;
      if (nthreads > 1)
        for (std::uint32_t k = start[block_[t]]; k < start[block_[t + 1]]; ++k) count += nbr[k] >= block_[t + 1];
      foreign_[static_cast<std::size_t>(t)].reserve(count);
    }
    batch_.resize(static_cast<std::size_t>(nthreads));
  }

  // Newton's third law without races: thread t owns the rows of its block and the force and
  // torque slots of the same grains. A reaction on a grain of another block goes to the
  // thread's foreign list and is added after a barrier by the owner, scanning threads in
  // order, so the summation order (and the result) depends only on the thread count. With
  // kick_h > 0 each thread then gives its own grains the half kick of h = kick_h [s] (their
  // forces are final there), which saves a separate parallel loop.
  void compute_forces(double kick_h = 0.0) {
    const int nthreads = omp_get_max_threads();
    if (block_.size() != static_cast<std::size_t>(nthreads) + 1 || blocks_for_build_ != list_.builds())
      split_rows(nthreads);  // also sizes the per-thread foreign lists and batches
    begin_forces(nthreads);
#pragma omp parallel num_threads(nthreads)
    force_block(omp_get_thread_num(), nthreads, kick_h);
    end_forces();
  }

  // Per-thread state of one force evaluation (recording_: whether it records the contacts).
  void begin_forces(int nthreads) {
    worst_.assign(static_cast<std::size_t>(nthreads), OverlapRecord{});
    thread_sums_.assign(static_cast<std::size_t>(nthreads), ThreadSums{});
    recording_ = record_next_;
    record_next_ = false;
    if (recording_) recorded_.resize(static_cast<std::size_t>(nthreads));
  }

  // The forces of thread t's row block (called by every thread of the region, which contains
  // a barrier when nthreads > 1).
  void force_block(int t, int nthreads, double kick_h) {
    if (p_.size() >= hardware_gather_grains) force_block<simd::Gather::hardware>(t, nthreads, kick_h);
    else force_block<simd::Gather::loads>(t, nthreads, kick_h);
  }
  /// Starts loading the lines a pack of partners' contacts will read and write: position
  /// (the contact test), velocity and spin (the law), force and torque (the reaction).
  GRANRHEO_INLINE void prefetch_partners(const std::uint32_t* j) const {
    for (int l = 0; l < simd::width; ++l) {
      __builtin_prefetch(&p_.position[j[l]]);
      __builtin_prefetch(&p_.velocity[j[l]]);
      __builtin_prefetch(&p_.force[j[l]], 1);
      if constexpr (rotation) {
        __builtin_prefetch(&p_.angular_velocity[j[l]]);
        __builtin_prefetch(&p_.torque[j[l]], 1);
      }
    }
  }
  template <simd::Gather G>
  void force_block(int t, int nthreads, double kick_h) {
    const auto& start = list_.pairs().row_start();
    const auto& nbr = list_.pairs().neighbour();
    History* history = list_.history();
    std::uint8_t* touch = list_.touching();
    Vec3* f = p_.force.data();
    Vec3* tq = p_.torque.data();
    std::size_t contacts = 0;
    double virial = 0.0;
    const std::size_t first = block_[t], last = block_[t + 1];
    std::vector<ForeignReaction>& foreign = foreign_[static_cast<std::size_t>(t)];
    ContactBatch& batch = batch_[static_cast<std::size_t>(t)];
    std::vector<ContactForce>* recorded = recording_ ? &recorded_[static_cast<std::size_t>(t)] : nullptr;
    if (recorded) recorded->clear();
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
      evaluate_batch<G>(batch, nc, history);
      if (recorded)
        for (int c = 0; c < nc; ++c)
          recorded->push_back({batch.i[c], batch.j[c], {batch.dx[c], batch.dy[c], batch.dz[c]},
                               batch.force(c)});
      for (int c = 0; c < nc; ++c) {
        const std::size_t ci = batch.i[c], cj = batch.j[c];
        const Vec3 fc = batch.force(c);
        virial += fc.z * batch.dz[c];
        f[ci] += fc;
        if constexpr (rotation) tq[ci] += batch.torque_i(c);
        if (cj < last) {
          f[cj] -= fc;
          if constexpr (rotation) tq[cj] += batch.torque_j(c);
        } else {
          foreign.push_back({static_cast<std::uint32_t>(cj), fc, batch.torque_j(c)});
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
    const double* x = &p_.position[0].x;
    const bool sheared = box_.sheared();
    const std::uint32_t k_end = start[last];
    std::uint32_t k = start[first];
    // With prefetches on, each pack prefetches the partners of the entries prefetch_ahead on
    // (where the list has them).
    const std::uint32_t entries = start.back();
    const std::uint32_t prefetch_until =
        prefetch_partners_ && entries > prefetch_ahead + W ? entries - prefetch_ahead - W : 0;
    alignas(64) std::uint32_t lane_k[W];
    for (; k + W <= k_end; k += W) {
      if (nc > ContactBatch::size - W) flush();
      const std::uint32_t* oi = owner + k;
      const std::uint32_t* oj = j_of + k;
      if (k < prefetch_until) prefetch_partners(j_of + k + prefetch_ahead);
      BasicVec3<Pack> xi, xj;
      simd::gather3<G>(x, oi, xi.x, xi.y, xi.z);
      simd::gather3<G>(x, oj, xj.x, xj.y, xj.z);
      const BasicVec3<Pack> raw = xi - xj;
      const BasicVec3<Pack> d = box_.minimum_image(raw);
      const Pack r2 = norm2(d);
      const Pack rsum = simd::gather<G>(p_.radius.data(), oi, 1) + simd::gather<G>(p_.radius.data(), oj, 1);
      const unsigned touching = simd::less_bits(r2, rsum * rsum);
      for (int l = 0; l < W; ++l) lane_k[l] = k + static_cast<std::uint32_t>(l);
      simd::compress_store(batch.i + nc, touching, oi);
      simd::compress_store(batch.j + nc, touching, oj);
      simd::compress_store(batch.k + nc, touching, lane_k);
      simd::compress_store(batch.dx + nc, touching, d.x);
      simd::compress_store(batch.dy + nc, touching, d.y);
      simd::compress_store(batch.dz + nc, touching, d.z);
      if (sheared) simd::compress_store(batch.z_image + nc, touching, box_.z_image(raw.z));
      nc += simd::compress_store(batch.distance2 + nc, touching, r2);
      if constexpr (NeighborList<History>::has_history) {
        // Pairs that touched at the last evaluation and no longer do lose their history.
        static_assert(W <= 8, "one byte per lane in a 64-bit word");
        std::uint64_t was = 0;
        std::memcpy(&was, touch + k, W);
        const std::uint64_t now = simd::bits_to_bytes(touching);
        std::memcpy(touch + k, &now, W);
        for (unsigned apart = simd::bytes_to_bits(was & ~now); apart; apart &= apart - 1)
          history[k + static_cast<std::uint32_t>(__builtin_ctz(apart))].reset();
      }
    }
    for (; k < k_end; ++k) {
      if (nc == ContactBatch::size) flush();
      const Vec3 raw = p_.position[owner[k]] - p_.position[j_of[k]];
      const Vec3 d = box_.minimum_image(raw);
      const double rsum = p_.radius[owner[k]] + p_.radius[j_of[k]];
      const double r2 = norm2(d);
      if (r2 < rsum * rsum) {
        batch.i[nc] = owner[k];
        batch.j[nc] = j_of[k];
        batch.k[nc] = k;
        batch.dx[nc] = d.x, batch.dy[nc] = d.y, batch.dz[nc] = d.z;
        if (sheared) batch.z_image[nc] = box_.z_image(raw.z);
        batch.distance2[nc] = r2;
        ++nc;
        if constexpr (NeighborList<History>::has_history) touch[k] = 1;
      } else if constexpr (NeighborList<History>::has_history) {
        if (touch[k]) history[k].reset(), touch[k] = 0;
      }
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
    if (kick_h > 0.0) kick_range(kick_h, first, last);
    thread_sums_[static_cast<std::size_t>(t)] = {contacts, virial};
  }

  // Folds the threads' sums in thread order and checks the largest overlap.
  void end_forces() {
    OverlapRecord worst_all;
    for (const auto& w : worst_)
      if (w.fraction > worst_all.fraction) worst_all = w;
    std::size_t contacts = 0;
    double virial = 0.0;
    for (const ThreadSums& s : thread_sums_) contacts += s.contacts, virial += s.virial;
    stats_.contacts = contacts;
    virial_zz_ = virial;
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
  // From this many grains on, the force loop gathers with the hardware instruction (the state
  // is then beyond the caches; on Zen 5 1e6 grains ran 15-27% faster with it, 1e5 even, 1e4
  // 28% slower; simd::Gather). Both forms move the same data: results do not depend on it.
  static constexpr std::size_t hardware_gather_grains = 200000;
  // Partner prefetches (EngineOptions::prefetch), this many list entries ahead of the
  // contact test (4 packs of 8: some 100 ns of the loop at 1e6 grains, a memory latency).
  static constexpr std::uint32_t prefetch_ahead = 32;
  bool prefetch_partners_ = false;
  std::vector<std::vector<ForeignReaction>> foreign_;
  std::vector<ContactBatch> batch_;
  std::vector<OverlapRecord> worst_;
  struct ThreadSums {
    std::size_t contacts = 0;
    double virial = 0.0;  // [N m]
  };
  std::vector<ThreadSums> thread_sums_;
  std::vector<DriftResult> drift_results_;
  bool record_next_ = false, recording_ = false;
  std::vector<std::vector<ContactForce>> recorded_;
  double max_displacement2_ = 0.0;  // [m^2] largest residual displacement since the build
  double affine_rate_ = 0.0, affine_origin_z_ = 0.0;  // affine shear field of the rebuild test
  // [1/kg] with EngineOptions::frozen_grain_own_mass, the inverse masses that make m*: the
  // frozen grains' own masses in place of 0; refreshed after every list build, which may
  // re-sort the particles. Without it m* uses the particles' inverse masses.
  std::vector<double> frozen_own_inv_mass_;
  double max_radius_ = 0.0;
  double virial_zz_ = 0.0;  // [N m] sum of F_z d_z over the contacts of the last evaluation
  std::size_t builds_seen_ = 0, steps_since_build_ = 0;
  std::size_t steps_ = 0;
  StepStats stats_;
};

}  // namespace granrheo::core
