#pragma once
// LAMMPS data files (atom_style sphere) of a granrheo state, for the comparisons with LAMMPS.
#include <functional>
#include <iomanip>
#include <string>

#include "apps/common/output_file.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace granrheo::apps {

/// Writes `p` in `box` as a LAMMPS data file: atom ids are the grains' ids + 1, types from
/// type_of(index) in [1, types], density [kg/m^3]; velocities and spins in a Velocities section.
inline void write_lammps_data(const std::string& path, const std::string& title,
                              const core::Particles& p, const core::Box& box, double density,
                              int types, const std::function<int(std::size_t)>& type_of) {
  write_atomically(path, [&](std::ostream& out) {
    out << std::setprecision(17) << title << " (atom_style sphere)\n\n"
        << p.size() << " atoms\n" << types << " atom types\n\n";
    const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      out << box.lo()[k] << ' ' << box.hi()[k] << ' ' << axis[k] << "lo " << axis[k] << "hi\n";
    out << "\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      out << p.id[i] + 1 << ' ' << type_of(i) << ' ' << 2.0 * p.radius[i] << ' ' << density << ' '
          << p.position[i].x << ' ' << p.position[i].y << ' ' << p.position[i].z << "\n";
    out << "\nVelocities\n\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto& v = p.velocity[i];
      const auto& w = p.angular_velocity[i];
      out << p.id[i] + 1 << ' ' << v.x << ' ' << v.y << ' ' << v.z << ' ' << w.x << ' ' << w.y
          << ' ' << w.z << "\n";
    }
  });
}

}  // namespace granrheo::apps
