#include "rheometer/restart.hpp"

#include <cmath>
#include <vector>

#include "core/errors.hpp"
#include "rheometer/run_file.hpp"

namespace granrheo::rheometer {

RestartState restore_final_state(core::Particles& p, ShearCell& cell, const std::string& path) {
  const RunRecord r = read_run_file(path);
  const std::string prefix = "run.start_from = \"" + path + "\": ";
  if (!r.has_final_state)
    throw InputError(prefix + "the file has no final state (written by an older granrheo?): allowed "
                              "a result file of this version");
  const Snapshot& s = r.final_state;
  if (s.id.size() != p.size())
    throw InputError(prefix + "it holds " + std::to_string(s.id.size()) + " grains, this cell " +
                     std::to_string(p.size()) + ": allowed a run of the same cell (same seed, cell and " +
                     "packing keys)");
  std::vector<std::size_t> index_of(p.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] < p.size()) index_of[p.id[i]] = i;
  for (std::size_t k = 0; k < s.id.size(); ++k) {
    const std::uint32_t id = s.id[k];
    const std::size_t i = id < p.size() ? index_of[id] : p.size();
    if (i == p.size() || std::abs(p.radius[i] - s.radius[k]) > 1e-9 * p.radius[i] ||
        static_cast<std::uint8_t>(cell.body_of(id)) != s.body[k])
      throw InputError(prefix + "grain " + std::to_string(id) +
                       " differs from this cell's (radius or plate): allowed a run of the same cell "
                       "(same seed, cell and packing keys)");
    p.position[i] = {s.position[k][0], s.position[k][1], s.position[k][2]};
    p.velocity[i] = {s.velocity[k][0], s.velocity[k][1], s.velocity[k][2]};
    p.angular_velocity[i] = s.angular_velocity.empty()
                                ? core::Vec3{}
                                : core::Vec3{s.angular_velocity[k][0], s.angular_velocity[k][1],
                                             s.angular_velocity[k][2]};
  }
  cell.top_plane = r.final_top_plane;
  const auto v = r.numeric_attributes.find("top_velocity");
  return {v == r.numeric_attributes.end() ? 0.0 : v->second, s.strain};
}

void set_initial_shear_profile(core::Particles& p, const ShearCell& cell, double top_velocity, double gap,
                               const std::optional<RestartState>& restart) {
  const bool restarted = restart && restart->top_velocity > 0.0;
  const double added = restarted ? (top_velocity - restart->top_velocity) / gap : 0.0;  // [1/s]
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.frozen[i]) continue;
    const double height = p.position[i].z - cell.bottom_plane;  // [m]
    if (restarted) p.velocity[i].x += added * height;
    else p.velocity[i].x = top_velocity * height / gap;
  }
}

}  // namespace granrheo::rheometer
