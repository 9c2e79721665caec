#include "apps/figures/figure_support.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "apps/sweep/point_files.hpp"
#include "contact/friction_laws.hpp"
#include "core/errors.hpp"

namespace granrheo::apps {

FigurePreset parse_preset(const std::string& name) {
  if (name == "smoke") return FigurePreset::smoke;
  if (name == "quick") return FigurePreset::quick;
  if (name == "paper") return FigurePreset::paper;
  throw InputError("--preset " + name + " is not a known preset: allowed smoke, quick, paper");
}

std::string preset_name(FigurePreset p) {
  switch (p) {
    case FigurePreset::smoke: return "smoke";
    case FigurePreset::quick: return "quick";
    case FigurePreset::paper: return "paper";
  }
  return "?";
}

std::string base_scene_toml(FigurePreset p) {
  std::ostringstream s;
  s << "# Base scene of a figure (granrheo figure): the paper's grains and material; every point\n"
       "# overrides what it varies.\n";
  switch (p) {
    case FigurePreset::smoke:
      s << "preset = \"quick\"\n[cell]\nlx_d = 6\nly_d = 6\nheight_d = 7\n"
           "[run]\nstrain = 1.5\ntransient_strain = 0.4\ncentral_exclusion_d = 2\n";
      break;
    case FigurePreset::quick:
      s << "preset = \"quick\"\n[run]\nstrain = 20\n";
      break;
    case FigurePreset::paper:
      s << "preset = \"paper\"\n[run]\nstrain = 45\n";
      break;
  }
  s << "progress_seconds = 0\n"
       "[grains]\ndiameter = 1e-3\ndensity = 2500.0\n"
       "[material]\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\nrestitution = 0.2\n"
       "[friction]\nlaw = \"coulomb\"\nmu = 0.5\n"
       "[drive]\nmode = \"pressure\"\npressure = 1000.0\ninertial_number = 0.1\n";
  return s.str();
}

meanfield::MeanFieldModel paper_tanh_mean_field() {
  const contact::TanhFriction law(0.2, 0.7, 1.0, 0.1);
  return {meanfield::CoulombianRheology::paper(), meanfield::EffectiveFriction(law)};
}

double PointResult::value(const std::string& name) const {
  for (const auto& v : record.results)
    if (v.name == name) return v.mean;
  return std::numeric_limits<double>::quiet_NaN();
}

double PointResult::error(const std::string& name) const {
  for (const auto& v : record.results)
    if (v.name == name) return v.error;
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<PointResult> finished_points(const SweepSpec& spec) {
  const PointFiles files(spec.output);
  std::vector<PointResult> out;
  for (const auto& p : spec.points) {
    if (files.status(p.name) != PointStatus::done) continue;
    PointResult r;
    r.point = &p;
    r.record = rheometer::read_run_file(files.result(p.name));
    r.scene = rheometer::parse_scene(r.record.scene_toml, files.result(p.name));
    out.push_back(std::move(r));
  }
  return out;
}

std::string sub_sweep_of(const SweepPoint& point) {
  for (const auto& [key, value] : point.coordinates)
    if (key == "sweep") return value.size() >= 2 ? value.substr(1, value.size() - 2) : value;  // unquote
  return "";
}

std::string toml_list(const std::vector<double>& values) {
  std::ostringstream s;
  s << std::setprecision(6);
  for (std::size_t k = 0; k < values.size(); ++k) s << (k ? ", " : "") << values[k];
  return s.str();
}

std::string with_error(double value, double error, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << value << " +- " << std::setprecision(2) << error;
  return s.str();
}

std::vector<double> log_space(double lo, double hi, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(lo * std::pow(hi / lo, n > 1 ? static_cast<double>(k) / (n - 1) : 0.0));
  return v;
}

}  // namespace granrheo::apps
