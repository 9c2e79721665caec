#include "core/box.hpp"

#include <cmath>
#include <string>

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

void Box::set_lees_edwards(double velocity, double offset) {
  for (int k = 0; k < 3; ++k)
    require(periodic_[k], std::string("Lees-Edwards images: box axis ") + "xyz"[k] + " periodic", 0.0,
            "periodic along x, y and z");
  require(std::isfinite(velocity), "Lees-Edwards image velocity", velocity, "finite m/s");
  require(std::isfinite(offset), "Lees-Edwards image offset", offset, "finite m");
  sheared_ = true;
  velocity_ = velocity;
  offset_ = std::fmod(offset, len_[0]);
  if (offset_ < 0.0) offset_ += len_[0];
}

}  // namespace granrheo::core
