#pragma once
// Small 3-vector value type used throughout the engine (no allocation, inlined). The
// component type is double, or a SIMD pack of doubles in the batched contact kernel, where
// each lane holds one contact.
#include <cmath>
#include <type_traits>

namespace granrheo::core {

template <class T>
struct BasicVec3 {
  T x = T(0.0), y = T(0.0), z = T(0.0);

  constexpr BasicVec3() = default;
  constexpr BasicVec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}

  constexpr T& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
  constexpr const T& operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }

  constexpr BasicVec3& operator+=(const BasicVec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  constexpr BasicVec3& operator-=(const BasicVec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  constexpr BasicVec3& operator*=(const std::type_identity_t<T>& s) { x *= s; y *= s; z *= s; return *this; }
};

using Vec3 = BasicVec3<double>;

template <class T>
constexpr BasicVec3<T> operator+(BasicVec3<T> a, const BasicVec3<T>& b) { return a += b; }
template <class T>
constexpr BasicVec3<T> operator-(BasicVec3<T> a, const BasicVec3<T>& b) { return a -= b; }
template <class T>
constexpr BasicVec3<T> operator-(const BasicVec3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T>
constexpr BasicVec3<T> operator*(const std::type_identity_t<T>& s, BasicVec3<T> a) { return a *= s; }
template <class T>
constexpr BasicVec3<T> operator*(BasicVec3<T> a, const std::type_identity_t<T>& s) { return a *= s; }
template <class T>
constexpr T dot(const BasicVec3<T>& a, const BasicVec3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
constexpr BasicVec3<T> cross(const BasicVec3<T>& a, const BasicVec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
constexpr T norm2(const BasicVec3<T>& a) { return dot(a, a); }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

}  // namespace granrheo::core
