#include "apps/figures/figure_support.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "apps/sweep/point_files.hpp"
#include "contact/friction_laws.hpp"
#include "core/errors.hpp"
#include "meanfield/dst_onset.hpp"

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

namespace {
/// The figures' tanh law (Eq. 1): mu_1 = 0.2, mu_2 = 0.7, S*/F* = 0.1, in units of F* (1 N).
contact::TanhFriction figures_tanh_law() { return {0.2, 0.7, 1.0, 0.1}; }
}  // namespace

meanfield::MeanFieldModel paper_tanh_mean_field() {
  const contact::TanhFriction law = figures_tanh_law();
  return {meanfield::CoulombianRheology::paper(), meanfield::EffectiveFriction(law)};
}

namespace {

/// The given path, else DIR/NAME, else DIR/../SOURCE_PRESET/NAME (the default folder of the
/// figure that writes it); "" when none exists.
std::string own_file(const std::string& given, const std::string& dir, const std::string& name, const std::string& source,
                     const std::string& preset) {
  namespace fs = std::filesystem;
  if (!given.empty()) return given;
  std::error_code ec;
  for (const fs::path& p : {fs::path(dir) / name, fs::absolute(dir, ec).parent_path() / (source + "_" + preset) / name})
    if (fs::exists(p, ec)) return p.string();
  return "";
}

}  // namespace

FigureInputs FigureInputs::find(const std::string& dir, const std::string& preset, const std::string& rheology_path,
                                const std::string& forces_path) {
  FigureInputs in;
  in.rheology_path = own_file(rheology_path, dir, "rheology.toml", "fig4", preset);
  if (!in.rheology_path.empty()) in.rheology = meanfield::read_rheology_file(in.rheology_path);
  in.forces_path = own_file(forces_path, dir, "forces.toml", "fig5", preset);
  if (!in.forces_path.empty()) in.forces = meanfield::read_force_statistics_file(in.forces_path);
  return in;
}

std::optional<meanfield::MeanFieldModel> FigureInputs::own_tanh_mean_field() const {
  if (!rheology) return std::nullopt;
  const contact::TanhFriction law = figures_tanh_law();
  if (!forces) return meanfield::MeanFieldModel(rheology->rheology(), meanfield::EffectiveFriction(law));
  return meanfield::MeanFieldModel(rheology->rheology(), meanfield::EffectiveFriction(law, forces->shape(), forces->mean_force));
}

std::string FigureInputs::own_label() const {
  std::string s = "own mean field (" + (rheology ? rheology->name + " laws" : std::string("paper's laws"));
  s += forces ? ", " + forces->name + " forces)" : ", Eqs. 7-8)";
  return s;
}

meanfield::PropagatedValues own_tanh_onsets(const FigureInputs& in, double force_over_modulus) {
  using namespace meanfield;
  require(in.rheology.has_value(), "own rheology", "(none)", "fig4's rheology.toml or --rheology FILE");
  const contact::TanhFriction law = figures_tanh_law();
  const ForceShape shape = in.forces ? in.forces->shape() : ForceShape::exponential();
  const MeanForceLaw mean_force = in.forces ? in.forces->mean_force : MeanForceLaw{};
  const auto onsets = [&](const CoulombianRheology& c, const MeanForceLaw& f) {
    const MeanFieldModel model(c, EffectiveFriction(law, shape, f));
    const DstOnset rigid = dst_onset(model), soft = soft_dst_onset(model, force_over_modulus);
    return std::vector<double>{rigid.volume_fraction, rigid.state.shear_rate, soft.volume_fraction, soft.state.shear_rate};
  };
  return propagate_errors(onsets(in.rheology->rheology(), mean_force),
                          mean_field_blocks(*in.rheology, mean_force,
                                            in.forces ? in.forces->mean_force_covariance : Eigen::MatrixXd{}, onsets));
}

std::string own_onset_finding(const FigureInputs& in, double force_over_modulus) {
  using namespace meanfield;
  std::ostringstream o;
  try {
    const PropagatedValues v = own_tanh_onsets(in, force_over_modulus);
    const MeanFieldModel paper = paper_tanh_mean_field();
    const double paper_rigid = dst_onset(paper).volume_fraction;
    const double paper_soft = soft_dst_onset(paper, force_over_modulus).volume_fraction;
    o << in.own_label() << ": phi_DST rigid " << with_error(v.values[0], v.errors[0], 4) << " (Gamma_c "
      << with_error(v.values[1], v.errors[1], 3) << "), soft at F*/(E d^2) = " << force_over_modulus << " "
      << with_error(v.values[2], v.errors[2], 4) << "; the paper's mean field: " << std::setprecision(4) << paper_rigid
      << " and " << paper_soft;
  } catch (const std::exception& e) {
    o << in.own_label() << ": no onset (" << e.what() << ")";
  }
  return o.str();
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

std::string target_error_sets(double target) {
  return "\"run.target_relative_error=" + toml_list({target}) + "\", \"run.target_min_steady_strain=10\"";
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
