#pragma once
// One-dimensional bracketed root (TOMS 748, Alefeld-Potra-Shi) shared by the inversions.
#include <boost/math/tools/toms748_solve.hpp>
#include <cstdint>

namespace granrheo::meanfield::detail {

/// Root of f on [a, b] given f(a) = fa and f(b) = fb of opposite signs (or one of them zero),
/// to about `bits` significant bits.
template <class F>
double bracketed_root(F f, double a, double b, double fa, double fb, int bits = 52) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  std::uintmax_t iterations = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(bits), iterations);
  return 0.5 * (r.first + r.second);
}

}  // namespace granrheo::meanfield::detail
