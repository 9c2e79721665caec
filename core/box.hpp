#pragma once
// Orthorhombic simulation box, periodic in any subset of x, y, z.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/simd.hpp"
#include "core/vec3.hpp"

namespace granrheo::core {

class Box {
 public:
  Box() = default;
  /// lo, hi [m] corners; periodic[k] makes axis k periodic.
  Box(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic);

  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  double length(int k) const { return hi_[k] - lo_[k]; }
  bool periodic(int k) const { return periodic_[k]; }
  double volume() const { return length(0) * length(1) * length(2); }

  /// Minimum-image separation for a vector whose components lie within one box length
  /// of the nearest image (true for positions wrapped at the last neighbour-list build and
  /// moved less than the skin since).
  Vec3 minimum_image(const Vec3& d) const { return minimum_image<double>(d); }
  /// The same for a SIMD pack of separations (one pair per lane).
  template <class T>
  GRANRHEO_INLINE BasicVec3<T> minimum_image(BasicVec3<T> d) const {
    for (int k = 0; k < 3; ++k) {
      d[k] = simd::select(d[k] > half_[k], d[k] - len_[k], d[k]);
      d[k] = simd::select(d[k] < -half_[k], d[k] + len_[k], d[k]);
    }
    return d;
  }

  /// Minimum-image separation for any vector (several box lengths allowed).
  Vec3 minimum_image_any(Vec3 d) const {
    for (int k = 0; k < 3; ++k)
      if (periodic_[k]) d[k] -= len_[k] * std::round(d[k] / len_[k]);
    return d;
  }

  /// Keeps a sphere of radius r at x inside the hard faces of the non-periodic axes.
  void clamp_to_faces(Vec3& x, double r) const {
    for (int k = 0; k < 3; ++k)
      if (!periodic_[k]) x[k] = std::clamp(x[k], lo_[k] + r, hi_[k] - r);
  }

  /// Maps x into the primary cell along periodic axes; image[k] counts the box lengths
  /// removed, so that x + image * L is the unwrapped position.
  void wrap(Vec3& x, std::array<int, 3>& image) const {
    for (int k = 0; k < 3; ++k) {
      if (!periodic_[k]) continue;
      const double shift = std::floor((x[k] - lo_[k]) / len_[k]);
      if (shift != 0.0) {
        x[k] -= shift * len_[k];
        image[k] += static_cast<int>(shift);
        if (x[k] >= hi_[k]) x[k] = lo_[k];  // round-off at the upper face
      }
    }
  }

 private:
  Vec3 lo_{}, hi_{1.0, 1.0, 1.0};
  std::array<bool, 3> periodic_{true, true, true};
  Vec3 len_{}, half_{};  // len_ = L on periodic axes, 0 otherwise; half_ = L/2 or +inf
};

}  // namespace granrheo::core
