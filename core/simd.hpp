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
#endif
#if defined(GRANRHEO_AVX512) || defined(__BMI2__)
#include <immintrin.h>
#endif

#include <cstdint>

namespace granrheo::simd {

/// Pack of base[stride * idx[l]] for the lanes l of one pack (hardware gather where present).
GRANRHEO_INLINE Pack gather(const double* base, const std::uint32_t* idx, int stride) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8) {
    __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
    if (stride != 1) vi = _mm256_mullo_epi32(vi, _mm256_set1_epi32(stride));
    return Pack(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, vi, base, 8));
  }
#endif
  return Pack([&](auto l) { return base[static_cast<std::size_t>(stride) * idx[l]]; });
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
GRANRHEO_INLINE int compress_store(double* out, unsigned bits, const Pack& v) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8) {
    _mm512_mask_compressstoreu_pd(out, static_cast<__mmask8>(bits), static_cast<__m512d>(v));
    return __builtin_popcount(bits);
  }
#endif
  int n = 0;
  for (int l = 0; l < width; ++l)
    if (bits >> l & 1u) out[n++] = v[l];
  return n;
}

/// The same for 32-bit indices idx[0..width) selected by `bits`.
GRANRHEO_INLINE int compress_store(std::uint32_t* out, unsigned bits, const std::uint32_t* idx) {
#ifdef GRANRHEO_AVX512
  if constexpr (width == 8) {
    const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
    _mm256_mask_compressstoreu_epi32(out, static_cast<__mmask8>(bits), vi);
    return __builtin_popcount(bits);
  }
#endif
  int n = 0;
  for (int l = 0; l < width; ++l)
    if (bits >> l & 1u) out[n++] = idx[l];
  return n;
}

}  // namespace granrheo::simd
