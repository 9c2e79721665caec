#pragma once
// The frictional contact problem of one contact-dynamics step in the field's standard form
// (Jean and Moreau; Siconos' FrictionContactProblem, fclib): per contact k, in its frame
// (n, t1, t2),
//   u_k = sum_l W_kl r_l + q_k,   ||r_t|| <= mu r_n,   De Saxce's complementarity,
// with W = H M^-1 H^T over the free grains (3x3 blocks, one per pair of contacts sharing a
// free grain), q the velocities the step's free motion gives, minus the floor of the normal
// velocity (so that u_n >= 0 is the engine's u_n >= floor). Built from the grains' masses,
// the contacts' normals and arms and the velocities before the step alone, not from the
// engine's solve, so that another solver can be handed exactly the engine's problem: the
// Siconos oracle test and the solver benchmark (apps/bench/cd_siconos_bench.cpp).
// Rigid bodies with free axes (a pressure-imposed plate) are not part of this form.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/errors.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

namespace granrheo::core {

struct ContactProblem {
  /// W_kl [1/kg], 3x3, column-major: entry (a, b) at a + 3 b.
  struct Block {
    std::uint32_t row = 0, col = 0;
    std::array<double, 9> w{};
  };
  std::size_t contacts = 0;
  std::vector<Block> blocks;  ///< sorted by (row, col); every diagonal block present
  std::vector<double> q;      ///< [m/s] 3 per contact
  std::vector<double> mu;     ///< [-] per contact
  std::vector<double> r;      ///< [N s] 3 per contact: the engine's impulses
  std::vector<double> r_warm; ///< [N s] 3 per contact: the impulses the engine's sweeps started from
  std::vector<double> u;      ///< [m/s] 3 per contact: the engine's velocities after the step (minus the floor)

  std::size_t size() const { return 3 * contacts; }

  /// W r + q [m/s].
  std::vector<double> velocities(const std::vector<double>& impulses) const {
    std::vector<double> out = q;
    for (const Block& b : blocks)
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) out[3 * b.row + a] += b.w[a + 3 * c] * impulses[3 * b.col + c];
    return out;
  }

  /// W as a dense column-major matrix of size() x size().
  std::vector<double> dense() const {
    const std::size_t m = size();
    std::vector<double> w(m * m, 0.0);
    for (const Block& b : blocks)
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) w[(3 * b.row + a) + (3 * b.col + c) * m] = b.w[a + 3 * c];
    return w;
  }
};

/// The contact's frame: n, then t1 perpendicular to n and to whichever of x, y is farther
/// from n, and t2 = n x t1.
inline std::array<Vec3, 3> contact_frame(const Vec3& n) {
  Vec3 t1 = cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
  t1 = (1.0 / norm(t1)) * t1;
  return {n, t1, cross(n, t1)};
}

/// The last step's problem of a contact-dynamics engine (core/contact_dynamics_engine.hpp)
/// over particles p, with the body acceleration of the engine's options in q. mu_k is the
/// law's coefficient at the solved mean force r_n / h.
template <class Engine>
ContactProblem step_contact_problem(const Engine& engine, const Particles& p) {
  for (std::size_t b = 0; b < engine.bodies().size(); ++b)
    for (bool f : engine.bodies()[b].free)
      if (f)
        throw InputError("step_contact_problem: body " + std::to_string(b) +
                         " has a free axis, whose velocity is an unknown of the engine's problem and not of this "
                         "form (contacts only); use bodies of imposed velocity");
  const auto& c = engine.last_contacts();
  const std::vector<Vec3>& v_before = engine.velocity_before_step();
  const std::vector<Vec3>& w_before = engine.spin_before_step();
  const std::vector<double>& warm_rn = engine.warm_normal_impulses();
  const std::vector<Vec3>& warm_rt = engine.warm_tangential_impulses();
  const double h = engine.time_step();
  const Vec3 a = engine.options().body_acceleration;
  constexpr bool spins = Engine::friction;

  ContactProblem out;
  out.contacts = c.size();
  const std::size_t m = 3 * c.size();
  out.q.assign(m, 0.0);
  out.r.assign(m, 0.0);
  out.r_warm.assign(m, 0.0);
  out.u.assign(m, 0.0);
  out.mu.resize(c.size());
  // One row of H on one grain: u_row = dv . v + dw . w.
  struct Entry {
    std::uint32_t row;
    Vec3 dv, dw;
  };
  std::vector<std::vector<Entry>> by_grain(p.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    // u = v_i - v_j - shift x + n x (a_i w_i + a_j w_j): e.u has e on v_i, -e on v_j, a (e x n) on w.
    const std::array<Vec3, 3> frame = contact_frame(c.normal[k]);
    const Vec3 rk = c.rn[k] * c.normal[k] + c.rt[k];
    const Vec3 rw = warm_rn[k] * c.normal[k] + warm_rt[k];
    out.mu[k] = engine.law().friction_coefficient(c.rn[k] / h);
    for (int e = 0; e < 3; ++e) {
      const auto row = static_cast<std::uint32_t>(3 * k + static_cast<std::size_t>(e));
      const Vec3 en = spins ? cross(frame[e], c.normal[k]) : Vec3{};
      by_grain[c.i[k]].push_back({row, frame[e], c.arm_i[k] * en});
      by_grain[c.j[k]].push_back({row, -1.0 * frame[e], c.arm_j[k] * en});
      out.r[row] = dot(rk, frame[e]);
      out.r_warm[row] = dot(rw, frame[e]);
      const double shift = -c.shift[k] * frame[e].x;  // the Lees-Edwards image's velocity
      out.q[row] += shift;
      out.u[row] += shift;
    }
    out.q[3 * k] -= c.floor[k];
    out.u[3 * k] -= c.floor[k];
  }
  for (std::size_t g = 0; g < p.size(); ++g) {
    const Vec3 v_free = v_before[g] + (p.frozen[g] ? Vec3{} : h * a);
    const Vec3 w = spins ? w_before[g] : Vec3{};
    const Vec3 w_after = spins ? p.angular_velocity[g] : Vec3{};
    for (const Entry& x : by_grain[g]) {
      out.q[x.row] += dot(x.dv, v_free) + dot(x.dw, w);
      out.u[x.row] += dot(x.dv, p.velocity[g]) + dot(x.dw, w_after);
    }
  }
  // W_kl = sum over the free grains g of both contacts of H_kg M_g^-1 H_lg^T.
  std::unordered_map<std::uint64_t, std::size_t> index;
  auto block = [&](std::uint32_t k, std::uint32_t l) -> ContactProblem::Block& {
    const std::uint64_t key = std::uint64_t{k} * c.size() + l;
    auto [it, added] = index.try_emplace(key, out.blocks.size());
    if (added) out.blocks.push_back({k, l, {}});
    return out.blocks[it->second];
  };
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (p.frozen[g]) continue;
    const double im = p.inv_mass[g], ii = spins ? p.inv_inertia[g] : 0.0;
    for (const Entry& x : by_grain[g])
      for (const Entry& y : by_grain[g]) {
        ContactProblem::Block& b = block(x.row / 3, y.row / 3);
        b.w[x.row % 3 + 3 * (y.row % 3)] += im * dot(x.dv, y.dv) + ii * dot(x.dw, y.dw);
      }
  }
  std::sort(out.blocks.begin(), out.blocks.end(),
            [](const auto& x, const auto& y) { return x.row != y.row ? x.row < y.row : x.col < y.col; });
  return out;
}

}  // namespace granrheo::core
