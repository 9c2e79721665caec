#include "apps/network/run_snapshots.hpp"

#include <charconv>

#include "core/errors.hpp"
#include "rheometer/steady_state.hpp"

namespace granrheo::apps {

RunSnapshots load_run_snapshots(const std::string& path, const std::string& which) {
  RunSnapshots r;
  r.path = path;
  r.record = rheometer::read_run_file(path);
  r.scene = rheometer::parse_scene(r.record.scene_toml, path + " (stored scene)");
  const auto& all = r.record.snapshots;
  std::size_t with_contacts = 0;
  for (const auto& s : all) with_contacts += s.has_contacts;
  if (with_contacts == 0)
    throw InputError(path + " has no contact snapshots (" + std::to_string(all.size()) +
                     " snapshots of positions only): run with output.snapshot_contacts = true "
                     "and output.snapshot_strain > 0");
  r.pressure = rheometer::find_value(r.record.results, "pressure").mean;
  const auto& inertial = rheometer::find_value(r.record.results, "inertial_number");
  r.inertial_number = inertial.mean;
  r.inertial_number_error = inertial.error;
  r.diameter = r.scene.grains.diameter;
  if (which == "all") {
    const double transient = rheometer::find_value(r.record.results, "transient_strain").mean;
    for (std::size_t k = 0; k < all.size(); ++k)
      if (all[k].has_contacts && all[k].strain >= transient) r.chosen.push_back(&all[k]), r.indices.push_back(k);
    if (r.chosen.empty())
      throw InputError(path + ": no contact snapshot after the transient (strain " +
                       std::to_string(transient) + "): choose one with --snapshot k");
    return r;
  }
  std::size_t k = 0;
  const auto [end, ec] = std::from_chars(which.data(), which.data() + which.size(), k);
  const std::string allowed = "allowed all or an index in 0.." + std::to_string(all.size() - 1) +
                              " (" + path + " has " + std::to_string(all.size()) + " snapshots)";
  if (ec != std::errc{} || end != which.data() + which.size() || k >= all.size())
    throw InputError("--snapshot = " + which + " is invalid: " + allowed);
  if (!all[k].has_contacts)
    throw InputError("--snapshot = " + which + ": snapshot " + which + " of " + path +
                     " has no contacts: run with output.snapshot_contacts = true");
  r.chosen.push_back(&all[k]);
  r.indices.push_back(k);
  return r;
}

}  // namespace granrheo::apps
