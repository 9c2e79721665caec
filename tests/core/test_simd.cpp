// The pack helpers of core/simd.hpp against their lane-by-lane definitions: the vector paths
// (AVX-512, AVX2) only move data, so they must give exactly the lanes the definitions give.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "core/simd.hpp"

using granrheo::simd::Pack;
namespace simd = granrheo::simd;

namespace {
constexpr int W = simd::width;
Pack lanes(double first, double step) {
  return Pack([&](auto l) { return first + step * static_cast<double>(static_cast<int>(l)); });
}
}  // namespace

TEST_CASE("compress stores keep the selected lanes in lane order for every mask", "[simd]") {
  const Pack v = lanes(1.5, 2.25);
  std::uint32_t idx[W];
  for (int l = 0; l < W; ++l) idx[l] = 0xFFFFFFF0u - 7u * static_cast<std::uint32_t>(l);  // above 2^31 too
  for (unsigned bits = 0; bits < (1u << W); ++bits) {
    std::vector<double> out(2 * W, -1.0);
    std::vector<std::uint32_t> out_i(2 * W, 0);
    const int n = simd::compress_store(out.data() + 1, bits, v);
    const int ni = simd::compress_store(out_i.data() + 1, bits, idx);
    int expected = 0;
    for (int l = 0; l < W; ++l)
      if (bits >> l & 1u) {
        CHECK(out[1 + expected] == v[l]);
        CHECK(out_i[1 + expected] == idx[l]);
        ++expected;
      }
    CHECK(n == expected);
    CHECK(ni == expected);
    CHECK(out[0] == -1.0);  // nothing written before out
  }
}

TEST_CASE("lane comparisons give one bit per lane", "[simd]") {
  const Pack a = lanes(0.0, 1.0), b(1.5);
  unsigned expected = 0;
  for (int l = 0; l < W; ++l) expected |= static_cast<unsigned>(a[l] < b[l]) << l;
  CHECK(simd::less_bits(a, b) == expected);
  std::uint32_t idx[W];
  for (int l = 0; l < W; ++l) idx[l] = l % 2 ? 0x80000001u + static_cast<std::uint32_t>(l) : 5u * static_cast<std::uint32_t>(l);
  for (std::uint32_t i : {0u, 3u, 0x7FFFFFFFu, 0x80000002u, 0xFFFFFFFFu}) {
    unsigned g = 0;
    for (int l = 0; l < W; ++l) g |= static_cast<unsigned>(idx[l] > i) << l;
    CHECK(simd::greater_bits(idx, i) == g);  // unsigned order
  }
}

TEST_CASE("gather picks base[stride idx] in every lane, at the ends of the array too, in both forms", "[simd]") {
  const std::size_t n = 41;
  std::vector<double> a(n);
  for (std::size_t k = 0; k < n; ++k) a[k] = -3.0 + 0.75 * static_cast<double>(k);
  std::uint32_t idx[W];
  for (int stride : {1, 3}) {
    for (int l = 0; l < W; ++l)  // lane 0 the last element, then scattered ones down to 0
      idx[l] = static_cast<std::uint32_t>(l == W - 1 ? 0 : (n - 1 - 4 * static_cast<std::size_t>(l)) / static_cast<std::size_t>(stride));
    const Pack g = simd::gather(a.data(), idx, stride);
    const Pack h = simd::gather<simd::Gather::hardware>(a.data(), idx, stride);
    for (int l = 0; l < W; ++l) CHECK(g[l] == a[static_cast<std::size_t>(stride) * idx[l]]);
    for (int l = 0; l < W; ++l) CHECK(h[l] == g[l]);
  }
}

TEST_CASE("gather3 and scatter3 move 3-vector triples, the last one of an array included", "[simd]") {
  const std::size_t n = 37;
  std::vector<double> a(3 * n);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = 0.5 + 1.25 * static_cast<double>(k);
  std::uint32_t idx[W];
  for (int l = 0; l < W; ++l) idx[l] = static_cast<std::uint32_t>(n - 1 - 5 * static_cast<std::size_t>(l));
  Pack x, y, z;
  simd::gather3(a.data(), idx, x, y, z);
  Pack hx, hy, hz;
  simd::gather3<simd::Gather::hardware>(a.data(), idx, hx, hy, hz);
  for (int l = 0; l < W; ++l) {
    CHECK(x[l] == a[3 * idx[l]]);
    CHECK(y[l] == a[3 * idx[l] + 1]);
    CHECK(z[l] == a[3 * idx[l] + 2]);
    CHECK((hx[l] == x[l] && hy[l] == y[l] && hz[l] == z[l]));
  }
  std::vector<double> b(3 * n, -2.0);
  simd::scatter3(b.data(), idx, x + 1.0, y + 2.0, z + 3.0);
  for (std::size_t k = 0; k < n; ++k) {
    bool hit = false;
    for (int l = 0; l < W; ++l) hit = hit || idx[l] == k;
    for (int c = 0; c < 3; ++c) CHECK(b[3 * k + static_cast<std::size_t>(c)] == (hit ? a[3 * k + static_cast<std::size_t>(c)] + 1.0 + c : -2.0));
  }
}
