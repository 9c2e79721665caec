#pragma once
// Globally adaptive Gauss-Kronrod (7/15-point) quadrature: the piece with the largest error
// estimate |K15 - G7| is bisected until the total estimate is below the tolerance.
#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <queue>
#include <vector>

namespace granrheo::meanfield::detail {

/// Integral of f on [a, b] to an estimated absolute error <= abs_tol (at most max_pieces
/// pieces; the best estimate is returned if the tolerance is not reached).
template <class F>
double adaptive_gauss_kronrod(const F& f, double a, double b, double abs_tol, int max_pieces = 2000) {
  if (!(b > a)) return 0.0;
  struct Piece {
    double a, b, value, error;
    bool operator<(const Piece& o) const { return error < o.error; }
  };
  // One non-adaptive rule; Boost reports the error of the rule on [-1, 1], scaled here.
  auto rule = [&](double lo, double hi) {
    double error = 0.0;
    const double value =
        boost::math::quadrature::gauss_kronrod<double, 15>::integrate(f, lo, hi, 0, 0.0, &error);
    return Piece{lo, hi, value, error * 0.5 * (hi - lo)};
  };
  std::priority_queue<Piece> pieces;
  pieces.push(rule(a, b));
  double value = pieces.top().value, error = pieces.top().error;
  while (error > abs_tol && static_cast<int>(pieces.size()) < max_pieces) {
    const Piece worst = pieces.top();
    const double mid = 0.5 * (worst.a + worst.b);
    if (!(mid > worst.a && mid < worst.b)) break;  // cannot split further
    pieces.pop();
    const Piece left = rule(worst.a, mid), right = rule(mid, worst.b);
    value += left.value + right.value - worst.value;
    error += left.error + right.error - worst.error;
    pieces.push(left);
    pieces.push(right);
  }
  // Resum to avoid the drift of the running updates.
  double sum = 0.0;
  while (!pieces.empty()) {
    sum += pieces.top().value;
    pieces.pop();
  }
  return sum;
}

}  // namespace granrheo::meanfield::detail
