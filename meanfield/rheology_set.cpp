#include "meanfield/rheology_set.hpp"

#include <cmath>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/toml_reader.hpp"
#include "meanfield/input_file.hpp"

namespace granrheo::meanfield {

namespace {

using core::format_double;
using core::Reader;
using core::toml_double;

constexpr const char* format_name = "granrheo-rheology";
constexpr std::int64_t format_version = 1;
const std::string kind = "a rheology file";
const char* const law_names[] = {"mu_c", "mu_inf", "phi_c", "phi_m"};

ParameterLawFit& law_of(CoulombianRheologyFit& f, int k) {
  return k == 0 ? f.mu_c : k == 1 ? f.mu_inf : k == 2 ? f.phi_c : f.phi_m;
}
const ParameterLawFit& law_of(const CoulombianRheologyFit& f, int k) {
  return law_of(const_cast<CoulombianRheologyFit&>(f), k);
}

std::string matrix_toml(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (int r = 0; r < m.rows(); ++r) {
    s += r ? ", [" : "[";
    for (int c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + toml_double(m(r, c));
    s += "]";
  }
  return s + "]";
}

Estimate estimate_of(double value, const Eigen::MatrixXd& c, int k) {
  return {value, std::sqrt(std::max(0.0, c(k, k)))};
}

ParameterLawFit read_law(const Reader& laws, int k, const core::Context& ctx) {
  const std::string name = law_names[k];
  const Reader r = laws.table(name);
  const toml::node* n = laws.node(name);
  const auto* t = n ? n->as_table() : nullptr;
  if (!t) laws.fail(name, "laws." + name + " is missing: a rheology file gives all four laws (mu_c, mu_inf, phi_c, phi_m)");
  detail::require_known_keys(*t, "laws." + name,
                             {"form", "asymptote", "amplitude", "rate", "covariance", "chi_square", "degrees_of_freedom"}, ctx,
                             kind);
  ParameterLawFit law;
  law.name = name;
  const std::string form = r.choice("form", "law form", {"exponential", "constant"}, "");
  if (form.empty()) r.fail("form", r.key("form") + " is missing: allowed exponential, constant");
  law.form = form == "constant" ? LawForm::constant : LawForm::exponential;
  const double a = detail::required_number(r, "asymptote", core::Range::finite(), kind);
  if (law.form == LawForm::constant) {
    if (r.has("amplitude") || r.has("rate"))
      r.fail({"amplitude", "rate"}, r.key("form") + " = \"constant\" takes no amplitude or rate");
    law.covariance = detail::read_covariance(r, "covariance", 1);
    law.asymptote = estimate_of(a, law.covariance, 0);
  } else {
    law.covariance = detail::read_covariance(r, "covariance", 3);
    law.asymptote = estimate_of(a, law.covariance, 0);
    law.amplitude = estimate_of(detail::required_number(r, "amplitude", core::Range::finite(), kind), law.covariance, 1);
    law.rate = estimate_of(detail::required_number(r, "rate", core::Range::finite(), kind), law.covariance, 2);
  }
  law.chi_square = r.number("chi_square", 0.0, core::Range::ge(0.0));
  law.degrees_of_freedom = static_cast<int>(r.number("degrees_of_freedom", 0.0, core::Range::ge(0.0)));
  for (double mu_p = 0.0; mu_p <= 1.0; mu_p += 0.125)
    if (!std::isfinite(law.law()(mu_p)))
      r.fail("rate", "laws." + name + " is not finite at mu_p = " + format_double(mu_p));
  return law;
}

ConstantFrictionFit read_fit(const toml::table& t, std::size_t index, const core::Context& ctx) {
  const std::string path = "fit[" + std::to_string(index) + "]";
  detail::require_known_keys(t, path,
                             {"mu_p", "points", "mu_c", "mu_inf", "inertial_scale", "phi_c", "phi_m", "friction_covariance",
                              "volume_fraction_covariance", "friction_rms", "volume_fraction_rms"},
                             ctx, kind);
  const Reader r(ctx, &t, path);
  ConstantFrictionFit f;
  f.mu_p = detail::required_number(r, "mu_p", core::Range::ge(0.0), kind);
  f.points = static_cast<std::size_t>(r.number("points", 0.0, core::Range::ge(0.0)));
  const double i0 = detail::required_number(r, "inertial_scale", core::Range::gt(0.0), kind);
  const bool free_i0 = r.has("friction_covariance") && r.number_rows("friction_covariance")->size() == 3;
  f.friction_covariance = detail::read_covariance(r, "friction_covariance", free_i0 ? 3 : 2);
  f.volume_fraction_covariance = detail::read_covariance(r, "volume_fraction_covariance", 2);
  f.mu_c = estimate_of(detail::required_number(r, "mu_c", core::Range::finite(), kind), f.friction_covariance, 0);
  f.mu_inf = estimate_of(detail::required_number(r, "mu_inf", core::Range::finite(), kind), f.friction_covariance, 1);
  f.inertial_scale = free_i0 ? estimate_of(i0, f.friction_covariance, 2) : Estimate{i0, 0.0};
  f.phi_c = estimate_of(detail::required_number(r, "phi_c", core::Range::oo(0.0, 1.0), kind), f.volume_fraction_covariance, 0);
  f.phi_m = estimate_of(detail::required_number(r, "phi_m", core::Range::finite(), kind), f.volume_fraction_covariance, 1);
  f.friction_rms = r.number("friction_rms", 0.0, core::Range::ge(0.0));
  f.volume_fraction_rms = r.number("volume_fraction_rms", 0.0, core::Range::ge(0.0));
  return f;
}

}  // namespace

bool RheologySet::has_covariance() const {
  for (int k = 0; k < 4; ++k) {
    const auto& c = law_of(laws, k).covariance;
    if (c.size() && c.cwiseAbs().maxCoeff() > 0.0) return true;
  }
  return false;
}

RheologySet paper_rheology_set() {
  const CoulombianRheology p = CoulombianRheology::paper();
  RheologySet s;
  s.name = "paper";
  s.origin = "seed paper, Fig. 4 caption (20 d cell); the paper gives no errors";
  const ExponentialLaw laws[] = {p.mu_c, p.mu_inf, p.phi_c, p.phi_m};
  for (int k = 0; k < 4; ++k) {
    ParameterLawFit& l = law_of(s.laws, k);
    l.name = law_names[k];
    l.form = laws[k].amplitude == 0.0 ? LawForm::constant : LawForm::exponential;
    l.asymptote = {laws[k].asymptote, 0.0};
    l.amplitude = {laws[k].amplitude, 0.0};
    l.rate = {laws[k].rate, 0.0};
    const int n = l.form == LawForm::constant ? 1 : 3;
    l.covariance = Eigen::MatrixXd::Zero(n, n);
  }
  s.laws.inertial_scale = {p.inertial_scale, 0.0};
  return s;
}

std::string rheology_toml(const RheologySet& set) {
  std::ostringstream s;
  s << "# Coulombian rheology of rigid grains with constant friction mu_p (seed paper Eqs. 4-5):\n"
    << "#   mu(I) = mu_c + (mu_inf - mu_c) / (I_0/I + 1),  phi(I) = phi_c - (phi_c - phi_m) I,\n"
    << "# each parameter asymptote + amplitude exp(-rate mu_p) (Fig. 4 caption) or a constant, with the\n"
    << "# covariance of its parameters. Read by `granrheo meanfield ... --rheology FILE` (docs/meanfield.md).\n"
    << "format = " << core::quote(format_name) << "\nversion = " << format_version << "\nname = " << core::quote(set.name)
    << "\norigin = " << core::quote(set.origin) << "\ninertial_scale = " << toml_double(set.laws.inertial_scale.value)
    << "  # I_0 of Eq. (4)\ninertial_scale_error = " << toml_double(set.laws.inertial_scale.standard_error) << "\n";
  for (int k = 0; k < 4; ++k) {
    const ParameterLawFit& l = law_of(set.laws, k);
    s << "\n[laws." << law_names[k] << "]\nform = \"" << (l.form == LawForm::constant ? "constant" : "exponential")
      << "\"\nasymptote = " << toml_double(l.asymptote.value) << "\n";
    if (l.form == LawForm::exponential)
      s << "amplitude = " << toml_double(l.amplitude.value) << "\nrate = " << toml_double(l.rate.value) << "\n";
    if (l.covariance.size())
      s << "covariance = " << matrix_toml(l.covariance) << "  # of (asymptote"
        << (l.form == LawForm::exponential ? ", amplitude, rate" : "") << ")\n";
    s << "chi_square = " << toml_double(l.chi_square) << "\ndegrees_of_freedom = " << l.degrees_of_freedom << "\n";
  }
  for (const auto& f : set.fits) {
    s << "\n[[fit]]  # Eqs. (4)-(5) at one mu_p\nmu_p = " << toml_double(f.mu_p) << "\npoints = " << f.points
      << "\nmu_c = " << toml_double(f.mu_c.value) << "\nmu_inf = " << toml_double(f.mu_inf.value)
      << "\ninertial_scale = " << toml_double(f.inertial_scale.value) << "\nphi_c = " << toml_double(f.phi_c.value)
      << "\nphi_m = " << toml_double(f.phi_m.value) << "\n";
    if (f.friction_covariance.size())
      s << "friction_covariance = " << matrix_toml(f.friction_covariance) << "  # of (mu_c, mu_inf"
        << (f.friction_covariance.rows() == 3 ? ", I_0" : "") << ")\n";
    if (f.volume_fraction_covariance.size())
      s << "volume_fraction_covariance = " << matrix_toml(f.volume_fraction_covariance) << "  # of (phi_c, phi_m)\n";
    s << "friction_rms = " << toml_double(f.friction_rms) << "\nvolume_fraction_rms = " << toml_double(f.volume_fraction_rms)
      << "\n";
  }
  return s.str();
}

void write_rheology_file(const std::string& path, const RheologySet& set) {
  core::write_text_atomically(path, [&](std::ostream& out) { out << rheology_toml(set); }, "rheology file");
}

RheologySet parse_rheology(const std::string& text, const std::string& source) {
  const toml::table root = core::parse_toml(text, source);
  const core::Context ctx(source);
  detail::require_known_keys(root, "", {"format", "version", "name", "origin", "inertial_scale", "inertial_scale_error", "laws", "fit"},
                             ctx, kind);
  const Reader top(ctx, &root, "");
  detail::require_format(top, ctx, format_name, format_version, kind);
  RheologySet set;
  set.name = top.string("name").value_or("");
  set.origin = top.string("origin").value_or("");
  set.laws.inertial_scale = {detail::required_number(top, "inertial_scale", core::Range::gt(0.0), kind),
                             top.number("inertial_scale_error", 0.0, core::Range::ge(0.0))};
  const Reader laws = top.table("laws");
  if (const auto* t = root.get_as<toml::table>("laws")) detail::require_known_keys(*t, "laws", {"mu_c", "mu_inf", "phi_c", "phi_m"}, ctx, kind);
  for (int k = 0; k < 4; ++k) law_of(set.laws, k) = read_law(laws, k, ctx);
  if (const toml::node* fits = root.get("fit")) {
    const auto* array = fits->as_array();
    if (!array || !array->is_array_of_tables()) top.wrong_type("fit", "an array of tables ([[fit]])");
    for (std::size_t i = 0; i < array->size(); ++i) set.fits.push_back(read_fit(*array->get(i)->as_table(), i, ctx));
  }
  return set;
}

RheologySet read_rheology_file(const std::string& path) { return parse_rheology(core::read_text_file(path), path); }

RheologySet rheology_set(const std::string& name_or_path) {
  if (name_or_path.empty() || name_or_path == "paper") return paper_rheology_set();
  return read_rheology_file(name_or_path);
}

}  // namespace granrheo::meanfield
