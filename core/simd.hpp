#pragma once
// The few operations the contact kernels need on either a double or a SIMD pack of doubles
// (std::experimental::simd, one contact per lane), so that each law is written once.
#include <cmath>
#include <experimental/simd>

namespace granrheo::simd {

namespace stdx = std::experimental;
using Pack = stdx::native_simd<double>;   ///< the widest pack of doubles this CPU has
inline constexpr int width = static_cast<int>(Pack::size());

/// Kernels on packs must be inlined: an out-of-line call passes every pack through memory.
#define GRANRHEO_INLINE [[gnu::always_inline]] inline
#define GRANRHEO_LAMBDA_INLINE __attribute__((always_inline))

/// a where m holds, b elsewhere.
GRANRHEO_INLINE double select(bool m, double a, double b) { return m ? a : b; }
GRANRHEO_INLINE Pack select(const Pack::mask_type& m, const Pack& a, Pack b) {
  stdx::where(m, b) = a;
  return b;
}

/// 1/sqrt(x) for x > 0.
GRANRHEO_INLINE double rsqrt(double x) { return 1.0 / std::sqrt(x); }

/// tanh(x). The pack version runs in every lane at once, to within 3e-16 absolute of std::tanh
/// (tests/contact/test_laws.cpp): libstdc++ 12 evaluates stdx::tanh lane by lane through the
/// scalar function, which made the tanh law of Eq. (1) cost four times the Coulomb law.
GRANRHEO_INLINE double tanh(double x) { return std::tanh(x); }
GRANRHEO_INLINE Pack tanh(const Pack& x) {
  // tanh|x| = (1 - e) / (1 + e) with e = exp(-2|x|); beyond |x| = 20, tanh rounds to 1.
  const Pack y = -2.0 * stdx::min(stdx::abs(x), Pack(20.0));  // [-40, 0]
  // exp(y) = 2^n exp(r): n = round(y / ln 2) (adding 1.5 * 2^52 rounds to an integer), r by
  // Cody and Waite's two-part ln 2, |r| <= ln(2) / 2.
  constexpr double shifter = 6755399441055744.0, inv_ln2 = 1.4426950408889634;
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  const Pack n = (y * inv_ln2 + shifter) - shifter;  // in [-58, 0]
  const Pack r = (y - n * ln2_hi) - n * ln2_lo;
  // exp(r): Taylor series to r^12 (remainder below 2e-16 for |r| <= 0.347), Horner.
  constexpr double c[13] = {1.0, 1.0, 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720, 1.0 / 5040, 1.0 / 40320,
                            1.0 / 362880, 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600};
  Pack p(c[12]);
  for (int k = 11; k >= 0; --k) p = p * r + c[k];
  // 2^n for n = -m, m in [0, 58]: the product of 2^(-2^i) over the bits of m.
  constexpr double half_powers[6] = {0.5, 0.25, 0.0625, 0.00390625, 1.52587890625e-05, 2.3283064365386963e-10};
  Pack m = -n, scale(1.0);
  for (int i = 5; i >= 0; --i) {
    const double bit = static_cast<double>(1 << i);
    const auto on = m >= bit;
    stdx::where(on, m) -= bit;
    stdx::where(on, scale) *= half_powers[i];
  }
  const Pack e = p * scale;
  Pack t = (1.0 - e) / (1.0 + e);
  stdx::where(x < 0.0, t) = -t;
  return t;
}

}  // namespace granrheo::simd

#if defined(__AVX512F__) && defined(__AVX512VL__)
#define GRANRHEO_AVX512 1
#elif defined(__AVX2__)
#define GRANRHEO_AVX2 1  // 4-lane packs: shuffles and masked loads in place of lane loops
#endif
#if defined(GRANRHEO_AVX512) || defined(GRANRHEO_AVX2) || defined(__BMI2__)
#include <immintrin.h>
#endif

#include <array>
#include <cstdint>

namespace granrheo::simd {

#ifdef GRANRHEO_AVX2
namespace avx2 {
// Lookup tables for compress stores of 4 lanes: for each 4-bit mask, the lanes it selects in
// lane order, first, the rest filled with lane 0 (their values land beyond the count).
// Doubles as pairs of 32-bit words (vpermd indices); 32-bit indices as bytes (pshufb).
constexpr std::array<std::array<std::uint32_t, 8>, 16> double_lanes() {
  std::array<std::array<std::uint32_t, 8>, 16> t{};
  for (unsigned bits = 0; bits < 16; ++bits) {
    unsigned n = 0;
    for (unsigned l = 0; l < 4; ++l)
      if (bits >> l & 1u) t[bits][2 * n] = 2 * l, t[bits][2 * n + 1] = 2 * l + 1, ++n;
    for (; n < 4; ++n) t[bits][2 * n] = 0, t[bits][2 * n + 1] = 1;
  }
  return t;
}
constexpr std::array<std::array<std::uint8_t, 16>, 16> index_lanes() {
  std::array<std::array<std::uint8_t, 16>, 16> t{};
  for (unsigned bits = 0; bits < 16; ++bits) {
    unsigned n = 0;
    for (unsigned l = 0; l < 4; ++l)
      if (bits >> l & 1u) {
        for (unsigned b = 0; b < 4; ++b) t[bits][4 * n + b] = static_cast<std::uint8_t>(4 * l + b);
        ++n;
      }
    for (; n < 4; ++n)
      for (unsigned b = 0; b < 4; ++b) t[bits][4 * n + b] = static_cast<std::uint8_t>(b);
  }
  return t;
}
alignas(32) inline constexpr auto compress_doubles = double_lanes();
alignas(16) inline constexpr auto compress_indices = index_lanes();
}  // namespace avx2
#endif

#ifdef GRANRHEO_AVX512
namespace avx512 {
/// The 512-bit register lo | hi (lo in the lower half); a masked broadcast, since GCC 12's
/// _mm512_insertf64x4 warns of its own undefined operand.
GRANRHEO_INLINE __m512d join(__m256d lo, __m256d hi) {
  return _mm512_mask_broadcast_f64x4(_mm512_castpd256_pd512(lo), 0xF0, hi);
}
}  // namespace avx512
#endif
/// How packs are gathered with AVX-512 (other builds ignore it). `loads`: lane loads and
/// shuffles, 2/3 of the time of the hardware gather on AMD Zen 5 while the data sit in cache
/// (paper cell +19%, 1e4 grains +28%); `hardware`: vgatherdpd, 1.15-1.27 times faster once
/// the state is far beyond the caches (1e6 grains), where the loads' extra instructions leave
/// fewer misses in flight (docs/numerics.md).
enum class Gather { loads, hardware };

/// Pack of base[stride * idx[l]] for the lanes l of one pack. With AVX-512 and Gather::loads,
/// eight scalar loads into halves of 128-bit registers, then three inserts.
template <Gather G = Gather::loads>
GRANRHEO_INLINE Pack gather(const double* base, const std::uint32_t* idx, int stride) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8 && G == Gather::hardware) {
    __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
    if (stride != 1) vi = _mm256_mullo_epi32(vi, _mm256_set1_epi32(stride));
    return Pack(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, vi, base, 8));
  } else if constexpr (width == 8) {
    const auto at = [&](int l) { return base + static_cast<std::size_t>(stride) * idx[l]; };
    const __m128d l01 = _mm_loadh_pd(_mm_load_sd(at(0)), at(1));
    const __m128d l23 = _mm_loadh_pd(_mm_load_sd(at(2)), at(3));
    const __m128d l45 = _mm_loadh_pd(_mm_load_sd(at(4)), at(5));
    const __m128d l67 = _mm_loadh_pd(_mm_load_sd(at(6)), at(7));
    const __m256d lo = _mm256_insertf128_pd(_mm256_zextpd128_pd256(l01), l23, 1);
    const __m256d hi = _mm256_insertf128_pd(_mm256_zextpd128_pd256(l45), l67, 1);
    return Pack(avx512::join(lo, hi));
  }
#endif
  return Pack([&](auto l) { return base[static_cast<std::size_t>(stride) * idx[l]]; });
}

/// The three packs x, y, z of base[3 idx[l] + 0, 1, 2]: one pack-wide gather of 3-vectors
/// stored as consecutive triples (positions, velocities, spins, spring histories). Each triple
/// is one masked load (nothing read beyond it) and the packs are transposed (with AVX-512 and
/// Gather::hardware: three hardware gathers).
template <Gather G = Gather::loads>
GRANRHEO_INLINE void gather3(const double* base, const std::uint32_t* idx, Pack& x, Pack& y, Pack& z) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8 && G == Gather::loads) {
    const auto row = [&](int l) { return _mm256_maskz_loadu_pd(0x7, base + 3 * static_cast<std::size_t>(idx[l])); };
    const auto two = [&](int l) { return avx512::join(row(l), row(l + 1)); };
    const __m512d r01 = two(0), r23 = two(2), r45 = two(4), r67 = two(6);  // x y z . | x y z .
    const __m512d xz0123 = _mm512_unpacklo_pd(r01, r23), xz4567 = _mm512_unpacklo_pd(r45, r67);  // x0 x2 z0 z2 x1 x3 z1 z3
    const __m512d y0123 = _mm512_unpackhi_pd(r01, r23), y4567 = _mm512_unpackhi_pd(r45, r67);
    const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13), second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
    x = Pack(_mm512_permutex2var_pd(xz0123, first, xz4567));
    y = Pack(_mm512_permutex2var_pd(y0123, first, y4567));
    z = Pack(_mm512_permutex2var_pd(xz0123, second, xz4567));
    return;
  }
#endif
#ifdef GRANRHEO_AVX2
  if constexpr (width == 4) {
    const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
    const __m256d r0 = _mm256_maskload_pd(base + 3 * static_cast<std::size_t>(idx[0]), xyz);
    const __m256d r1 = _mm256_maskload_pd(base + 3 * static_cast<std::size_t>(idx[1]), xyz);
    const __m256d r2 = _mm256_maskload_pd(base + 3 * static_cast<std::size_t>(idx[2]), xyz);
    const __m256d r3 = _mm256_maskload_pd(base + 3 * static_cast<std::size_t>(idx[3]), xyz);
    const __m256d xz01 = _mm256_unpacklo_pd(r0, r1), y01 = _mm256_unpackhi_pd(r0, r1);  // x0 x1 z0 z1, y0 y1 . .
    const __m256d xz23 = _mm256_unpacklo_pd(r2, r3), y23 = _mm256_unpackhi_pd(r2, r3);
    x = Pack(_mm256_permute2f128_pd(xz01, xz23, 0x20));
    y = Pack(_mm256_permute2f128_pd(y01, y23, 0x20));
    z = Pack(_mm256_permute2f128_pd(xz01, xz23, 0x31));
    return;
  }
#endif
  x = gather<G>(base, idx, 3);
  y = gather<G>(base + 1, idx, 3);
  z = gather<G>(base + 2, idx, 3);
}

/// base[stride * idx[l]] = value[l] for every lane (indices distinct).
GRANRHEO_INLINE void scatter(double* base, const std::uint32_t* idx, int stride, const Pack& value) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8) {
    __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
    if (stride != 1) vi = _mm256_mullo_epi32(vi, _mm256_set1_epi32(stride));
    _mm512_i32scatter_pd(base, vi, static_cast<__m512d>(value), 8);
    return;
  }
#endif
  for (int l = 0; l < width; ++l) base[static_cast<std::size_t>(stride) * idx[l]] = value[l];
}

/// The converse of gather3: base[3 idx[l] + 0, 1, 2] = x[l], y[l], z[l] (indices distinct).
GRANRHEO_INLINE void scatter3(double* base, const std::uint32_t* idx, const Pack& x, const Pack& y, const Pack& z) {
#ifdef GRANRHEO_AVX2
  if constexpr (width == 4) {
    const __m256d vx = static_cast<__m256d>(x), vy = static_cast<__m256d>(y), vz = static_cast<__m256d>(z);
    const __m256d xy02 = _mm256_unpacklo_pd(vx, vy), xy13 = _mm256_unpackhi_pd(vx, vy);  // x0 y0 x2 y2, x1 y1 x3 y3
    const __m128d zlo = _mm256_castpd256_pd128(vz), zhi = _mm256_extractf128_pd(vz, 1);
    double* const out[4] = {base + 3 * static_cast<std::size_t>(idx[0]), base + 3 * static_cast<std::size_t>(idx[1]),
                            base + 3 * static_cast<std::size_t>(idx[2]), base + 3 * static_cast<std::size_t>(idx[3])};
    _mm_storeu_pd(out[0], _mm256_castpd256_pd128(xy02));
    _mm_storel_pd(out[0] + 2, zlo);
    _mm_storeu_pd(out[1], _mm256_castpd256_pd128(xy13));
    _mm_storeh_pd(out[1] + 2, zlo);
    _mm_storeu_pd(out[2], _mm256_extractf128_pd(xy02, 1));
    _mm_storel_pd(out[2] + 2, zhi);
    _mm_storeu_pd(out[3], _mm256_extractf128_pd(xy13, 1));
    _mm_storeh_pd(out[3] + 2, zhi);
    return;
  }
#endif
  scatter(base, idx, 3, x);
  scatter(base + 1, idx, 3, y);
  scatter(base + 2, idx, 3, z);
}

/// 1/sqrt(x) for x > 0, lane by lane: the hardware estimate (relative error < 2^-14) refined
/// by two Newton steps y <- y (3 - x y^2) / 2 (error ~ 3 eps^2 each: below 1e-15 after two),
/// instead of a square root and a division (several times the latency and throughput).
GRANRHEO_INLINE Pack rsqrt(const Pack& x) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8) {
    const __m512d v = static_cast<__m512d>(x);
    const __m512d half_v = _mm512_mul_pd(v, _mm512_set1_pd(0.5));
    const __m512d three_halves = _mm512_set1_pd(1.5);
    __m512d y = _mm512_rsqrt14_pd(v);
    for (int k = 0; k < 2; ++k)
      y = _mm512_mul_pd(y, _mm512_fnmadd_pd(half_v, _mm512_mul_pd(y, y), three_halves));
    return Pack(y);
  }
#endif
  return 1.0 / stdx::sqrt(x);
}

/// Bit l set where a[l] < b[l].
GRANRHEO_INLINE unsigned less_bits(const Pack& a, const Pack& b) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8)
    return _mm512_cmp_pd_mask(static_cast<__m512d>(a), static_cast<__m512d>(b), _CMP_LT_OQ);
#endif
#ifdef GRANRHEO_AVX2
  if constexpr (width == 4)
    return static_cast<unsigned>(
        _mm256_movemask_pd(_mm256_cmp_pd(static_cast<__m256d>(a), static_cast<__m256d>(b), _CMP_LT_OQ)));
#endif
  unsigned m = 0;
  for (int l = 0; l < width; ++l) m |= static_cast<unsigned>(a[l] < b[l]) << l;
  return m;
}

/// Bit l set where idx[l] > i (32-bit unsigned indices idx[0..width)).
GRANRHEO_INLINE unsigned greater_bits(const std::uint32_t* idx, std::uint32_t i) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8)
    return _mm256_cmpgt_epu32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)),
                                   _mm256_set1_epi32(static_cast<int>(i)));
#endif
#ifdef GRANRHEO_AVX2
  if constexpr (width == 4) {  // unsigned order as signed order after flipping the top bit
    const __m128i flip = _mm_set1_epi32(static_cast<int>(0x80000000u));
    const __m128i a = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(idx)), flip);
    const __m128i b = _mm_xor_si128(_mm_set1_epi32(static_cast<int>(i)), flip);
    return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(a, b))));
  }
#endif
  unsigned m = 0;
  for (int l = 0; l < width; ++l) m |= static_cast<unsigned>(idx[l] > i) << l;
  return m;
}

/// Lane flags as bytes: byte l of the result is bit l of `bits` (width <= 8 lanes).
GRANRHEO_INLINE std::uint64_t bits_to_bytes(unsigned bits) {
#ifdef __BMI2__
  return _pdep_u64(bits, 0x0101010101010101ull);
#else
  std::uint64_t out = 0;
  for (int l = 0; l < width; ++l) out |= static_cast<std::uint64_t>(bits >> l & 1u) << (8 * l);
  return out;
#endif
}

/// The converse: bit l set where byte l of `bytes` is non-zero (bytes are 0 or 1).
GRANRHEO_INLINE unsigned bytes_to_bits(std::uint64_t bytes) {
#ifdef __BMI2__
  return static_cast<unsigned>(_pext_u64(bytes, 0x0101010101010101ull));
#else
  unsigned out = 0;
  for (int l = 0; l < width; ++l) out |= static_cast<unsigned>(bytes >> (8 * l) & 1u) << l;
  return out;
#endif
}

/// Appends the lanes of v selected by `bits` to out (in lane order); returns their count.
/// out must have room for `width` values: with AVX2 a whole pack is stored, the lanes beyond
/// the count holding copies that the next append overwrites.
GRANRHEO_INLINE int compress_store(double* out, unsigned bits, const Pack& v) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8) {
    _mm512_mask_compressstoreu_pd(out, static_cast<__mmask8>(bits), static_cast<__m512d>(v));
    return __builtin_popcount(bits);
  }
#endif
#ifdef GRANRHEO_AVX2
  if constexpr (width == 4) {
    const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(avx2::compress_doubles[bits & 15u].data()));
    _mm256_storeu_pd(out, _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(
                              _mm256_castpd_si256(static_cast<__m256d>(v)), lanes)));
    return __builtin_popcount(bits & 15u);
  }
#endif
  int n = 0;
  for (int l = 0; l < width; ++l)
    if (bits >> l & 1u) out[n++] = v[l];
  return n;
}

/// The same for 32-bit indices idx[0..width) selected by `bits` (out: room for `width`).
GRANRHEO_INLINE int compress_store(std::uint32_t* out, unsigned bits, const std::uint32_t* idx) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8) {
    const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
    _mm256_mask_compressstoreu_epi32(out, static_cast<__mmask8>(bits), vi);
    return __builtin_popcount(bits);
  }
#endif
#ifdef GRANRHEO_AVX2
  if constexpr (width == 4) {
    const __m128i vi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx));
    const __m128i bytes = _mm_load_si128(reinterpret_cast<const __m128i*>(avx2::compress_indices[bits & 15u].data()));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_shuffle_epi8(vi, bytes));
    return __builtin_popcount(bits & 15u);
  }
#endif
  int n = 0;
  for (int l = 0; l < width; ++l)
    if (bits >> l & 1u) out[n++] = idx[l];
  return n;
}

}  // namespace granrheo::simd
