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

  /// Lees-Edwards images along z (simple shear, flow along x; all axes periodic): the image
  /// of the box above (+z) is shifted by `offset` [m] along x and moves at `velocity` [m/s]
  /// = gamma_dot L_z along x relative to the box. Throws InputError unless all three axes are
  /// periodic.
  void set_lees_edwards(double velocity, double offset);
  bool sheared() const { return sheared_; }
  double shear_offset() const { return offset_; }      ///< [m] in [0, L_x)
  double shear_velocity() const { return velocity_; }  ///< [m/s]
  /// Moves the images by velocity dt [s] (the offset kept in [0, L_x)).
  void advance_shear(double dt) {
    offset_ = std::fmod(offset_ + velocity_ * dt, len_[0]);
    if (offset_ < 0.0) offset_ += len_[0];
  }
  /// Which z image minimum_image takes for a separation z component dz: +1 where the other
  /// grain's image above is nearer (dz > L_z/2; its velocity is then +velocity along x), -1
  /// for the image below, 0 in the box (always 0 without Lees-Edwards).
  template <class T>
  GRANRHEO_INLINE T z_image(const T& dz) const {
    return simd::select(dz > half_[2], T(1.0), simd::select(dz < -half_[2], T(-1.0), T(0.0)));
  }

  /// Minimum-image separation for a vector whose components lie within one box length
  /// of the nearest image (true for positions wrapped at the last neighbour-list build and
  /// moved less than the skin since).
  Vec3 minimum_image(const Vec3& d) const { return minimum_image<double>(d); }
  /// The same for a SIMD pack of separations (one pair per lane).
  template <class T>
  GRANRHEO_INLINE BasicVec3<T> minimum_image(BasicVec3<T> d) const {
    if (sheared_) {  // the z image first: it carries the x offset
      const T m = z_image(d.z);
      d.z -= m * len_[2];
      d.x -= m * offset_;
      // With the offset (< L_x) subtracted, |d_x| may reach 2 L_x: one wrap here, one below.
      d.x = simd::select(d.x > half_[0], d.x - len_[0], d.x);
      d.x = simd::select(d.x < -half_[0], d.x + len_[0], d.x);
    }
    for (int k = 0; k < 3; ++k) {
      d[k] = simd::select(d[k] > half_[k], d[k] - len_[k], d[k]);
      d[k] = simd::select(d[k] < -half_[k], d[k] + len_[k], d[k]);
    }
    return d;
  }

  /// Minimum-image separation for any vector (several box lengths allowed).
  Vec3 minimum_image_any(Vec3 d) const {
    if (sheared_) {
      const double m = std::round(d.z / len_[2]);
      d.z -= m * len_[2];
      d.x -= m * offset_;
    }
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
  /// With Lees-Edwards images, a grain leaving through a z face comes back shifted by -+offset
  /// along x with -+velocity added to v_x (`v` is then required).
  void wrap(Vec3& x, std::array<int, 3>& image, Vec3* v = nullptr) const {
    if (sheared_) {
      const double shift = std::floor((x.z - lo_.z) / len_[2]);
      if (shift != 0.0) {
        x.z -= shift * len_[2];
        x.x -= shift * offset_;
        if (v) v->x -= shift * velocity_;
        image[2] += static_cast<int>(shift);
        if (x.z >= hi_.z) x.z = lo_.z;
      }
    }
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
  bool sheared_ = false;                 // Lees-Edwards images along z
  double offset_ = 0.0, velocity_ = 0.0;  // [m], [m/s] of the +z image along x
};

}  // namespace granrheo::core
