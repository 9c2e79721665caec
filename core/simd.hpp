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

/// a where m holds, b elsewhere.
GRANRHEO_INLINE double select(bool m, double a, double b) { return m ? a : b; }
GRANRHEO_INLINE Pack select(const Pack::mask_type& m, const Pack& a, Pack b) {
  stdx::where(m, b) = a;
  return b;
}

}  // namespace granrheo::simd
