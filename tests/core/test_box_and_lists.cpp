// Periodic box, cell list and Verlet half list against brute force; contact history across
// rebuild and re-sort.
#include <catch2/catch.hpp>
#include <random>
#include <set>

#include "core/neighbor_list.hpp"
#include "support/dense_box.hpp"

using namespace granrheo;
using core::Vec3;

namespace {
std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const core::Particles& p,
                                                                    const core::Box& box,
                                                                    double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (p.frozen[i] && p.frozen[j]) continue;
      const double rc = p.radius[i] + p.radius[j] + skin;
      if (norm2(box.minimum_image_any(p.position[i] - p.position[j])) < rc * rc)
        out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return out;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> list_pairs(const core::Particles& p,
                                                             const core::PairList& l) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i + 1 < l.row_start().size(); ++i)
    for (std::uint32_t k = l.row_start()[i]; k < l.row_start()[i + 1]; ++k) {
      const std::uint32_t a = p.id[i], b = p.id[l.neighbour()[k]];
      out.insert({std::min(a, b), std::max(a, b)});
    }
  return out;
}
}  // namespace

TEST_CASE("Box wraps positions and counts images", "[core][box]") {
  const core::Box box({0, 0, 0}, {1, 2, 3}, {true, false, true});
  Vec3 x{2.5, 2.5, -0.5};
  std::array<int, 3> image{0, 0, 0};
  box.wrap(x, image);
  CHECK(x.x == Approx(0.5));
  CHECK(x.y == 2.5);  // not periodic: untouched
  CHECK(x.z == Approx(2.5));
  CHECK(image == std::array<int, 3>{2, 0, -1});
  const Vec3 d = box.minimum_image({0.9, 1.9, -2.0});
  CHECK(d.x == Approx(-0.1));
  CHECK(d.y == 1.9);
  CHECK(d.z == Approx(1.0));
  CHECK_THROWS_AS(core::Box({0, 0, 0}, {1, -1, 1}, {true, true, true}), InputError);
}

TEST_CASE("Neighbour list equals brute force after displacements and wrapping", "[core][list]") {
  // Block sizes: the default (one block, row-major) and blocks of a few rows (the order of
  // planes too large for the caches, core/cell_list.hpp).
  for (int block_cells : {core::CellList::default_block_cells, 8})
  for (std::array<bool, 3> periodic : {std::array<bool, 3>{true, true, true},
                                       std::array<bool, 3>{true, true, false},
                                       std::array<bool, 3>{false, false, false}}) {
    INFO("block of " << block_cells << " cells, periodic " << periodic[0] << periodic[1] << periodic[2]);
    for (bool sheared : {false, true}) {
    if (sheared && !periodic[2]) continue;
    INFO((sheared ? "Lees-Edwards images" : "no shear"));
    auto b = testing::make_dense_box(800, 0.5, 0.0, 0.0, 3, periodic);
    if (sheared) b.box.set_lees_edwards(1.0, 0.37 * b.box.length(0));
    // Polydisperse radii and a few frozen grains make the check less forgiving.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < b.particles.size(); ++i) b.particles.radius[i] *= 1.0 + 0.2 * u(rng);
    for (std::size_t i = 0; i < 50; ++i) b.particles.freeze(i);
    const double skin = 1e-4;
    core::NeighborList<core::NoHistory> list(skin);
    list.set_block_cells(block_cells);
    for (int round = 0; round < 4; ++round) {
      // Random displacements up to 3 d, so that many grains cross periodic faces.
      for (auto& x : b.particles.position) x += 3e-3 * Vec3{u(rng), u(rng), u(rng)};
      if (!periodic[2])
        for (auto& x : b.particles.position)
          x.z = std::clamp(x.z, b.box.lo().z, b.box.hi().z);
      if (!periodic[0])
        for (auto& x : b.particles.position) {
          x.x = std::clamp(x.x, b.box.lo().x, b.box.hi().x);
          x.y = std::clamp(x.y, b.box.lo().y, b.box.hi().y);
        }
      list.rebuild(b.particles, b.box, round % 2 == 1);
      const auto expected = brute_force_pairs(b.particles, b.box, skin);
      const auto got = list_pairs(b.particles, list.pairs());
      CHECK(expected.size() > 1000);
      std::size_t missing = 0, extra = 0;
      for (const auto& e : expected) missing += !got.count(e);
      for (const auto& e : got) extra += !expected.count(e);
      INFO("round " << round << ": missing " << missing << ", extra " << extra);
      CHECK(missing == 0);
      CHECK(extra == 0);
      if (block_cells == 8) CHECK(list.block_rows() < 4);  // blocked
      for (const auto& x : b.particles.position)
        for (int k = 0; k < 3; ++k)
          if (periodic[k]) {
            CHECK(x[k] >= b.box.lo()[k]);
            CHECK(x[k] < b.box.hi()[k]);
          }
    }
    }
  }
}

TEST_CASE("Re-sorting keeps grain identity and unwrapped positions", "[core][list]") {
  auto b = testing::make_dense_box(500, 0.4, 0.0, 0.0);
  std::vector<Vec3> unwrapped(b.particles.size());
  const double L = b.box.length(0);
  auto unwrap = [&](const core::Particles& p, std::size_t i) {
    return p.position[i] + L * Vec3{double(p.image[i][0]), double(p.image[i][1]), double(p.image[i][2])};
  };
  for (std::size_t i = 0; i < b.particles.size(); ++i) {
    b.particles.position[i].x += 2.3 * L;  // several box lengths
    unwrapped[b.particles.id[i]] = unwrap(b.particles, i);
  }
  core::NeighborList<core::NoHistory> list(1e-4);
  list.rebuild(b.particles, b.box, true);
  for (std::size_t i = 0; i < b.particles.size(); ++i) {
    const Vec3 u = unwrap(b.particles, i);
    CHECK(norm(u - unwrapped[b.particles.id[i]]) < 1e-15);
  }
}
