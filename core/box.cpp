#include "core/box.hpp"

#include "core/errors.hpp"

namespace granrheo::core {

Box::Box(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic)
    : lo_(lo), hi_(hi), periodic_(periodic) {
  static const char* axis[3] = {"box.x", "box.y", "box.z"};
  for (int k = 0; k < 3; ++k) {
    require(hi[k] - lo[k] > 0.0, std::string(axis[k]) + " length", hi[k] - lo[k], "> 0 m");
    len_[k] = periodic[k] ? hi[k] - lo[k] : 0.0;
    half_[k] = periodic[k] ? 0.5 * (hi[k] - lo[k]) : std::numeric_limits<double>::infinity();
  }
}

}  // namespace granrheo::core
