#include "meanfield/force_statistics_set.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/toml_reader.hpp"
#include "meanfield/input_file.hpp"
#include "meanfield/least_squares.hpp"

namespace granrheo::meanfield {

namespace {

using core::Reader;
using core::toml_array;
using core::toml_double;

constexpr const char* format_name = "granrheo-forces";
constexpr std::int64_t format_version = 1;
const std::string kind = "a force statistics file";

std::vector<double> required_numbers(const Reader& r, std::string_view name, std::size_t size) {
  const auto v = r.numbers(name);
  if (!v) r.fail(name, r.key(name) + " is missing: a force statistics file gives it");
  if (size != 0 && v->size() != size)
    r.fail(name, r.key(name) + " has " + std::to_string(v->size()) + " values: allowed " + std::to_string(size) +
                     " (one per point)");
  for (double x : *v)
    if (!std::isfinite(x)) r.fail(name, r.assignment(name) + " has a value that is not finite");
  return *v;
}

}  // namespace

ForceShape ForceStatisticsSet::shape() const {
  if (shape_edges.empty()) return ForceShape::exponential();
  return ForceShape::from_histogram(shape_edges, shape_weights);
}

ForceStatisticsSet measure_force_statistics(std::vector<MeasuredMeanForce> points,
                                            const std::vector<double>& normalised_forces, double f_max, int bins) {
  require(points.size() >= 3, "mean-force points", points.size(), ">= 3 runs (Eq. 8 has 2 parameters)");
  require(f_max > 0.0 && bins >= 2, "force shape bins", bins, ">= 2 on (0, f_max]");
  require(!normalised_forces.empty(), "normal forces", "(none)", "at least one contact");
  std::vector<double> rates;
  bool known = true;
  for (const auto& p : points) {
    require(std::isfinite(p.inertial_number) && p.inertial_number >= 0.0, "I of a mean-force point", p.inertial_number,
            ">= 0");
    require(std::isfinite(p.ratio) && p.ratio > 0.0, "<Fn>/(P d^2) of a mean-force point", p.ratio, "> 0");
    known = known && p.ratio_error > 0.0;
    rates.push_back(p.inertial_number);
  }
  std::sort(rates.begin(), rates.end());
  require(std::unique(rates.begin(), rates.end()) - rates.begin() >= 2, "mean-force points", "(one I)",
          "runs at 2 or more different I");
  const int n = static_cast<int>(points.size());
  LeastSquaresProblem fit;
  fit.name = "<Fn>/(P d^2) = constant + inertial I^2 (Eq. 8's form)";
  fit.parameter_names = {"constant", "inertial"};
  fit.residual_count = n;
  fit.known_errors = known;
  fit.max_relative_error = 1e3;  // an unconstrained I^2 term is reported with its error, not refused
  fit.residuals = [&](const Eigen::VectorXd& c, Eigen::VectorXd& r) {
    r.resize(n);
    for (int k = 0; k < n; ++k) {
      const auto& p = points[k];
      r[k] = (p.ratio - c[0] - c[1] * p.inertial_number * p.inertial_number) / (known ? p.ratio_error : 1.0);
    }
  };
  fit.jacobian = [&](const Eigen::VectorXd&, Eigen::MatrixXd& j) {
    j.resize(n, 2);
    for (int k = 0; k < n; ++k) {
      const double s = known ? points[k].ratio_error : 1.0;
      j(k, 0) = -1.0 / s;
      j(k, 1) = -points[k].inertial_number * points[k].inertial_number / s;
    }
  };
  LeastSquaresFit result = solve_least_squares(fit, Eigen::Vector2d(1.2, 23.0));
  ForceStatisticsSet set;
  if (result.parameters[1].value < 0.0) {
    // F0 does not fall with I (Eq. 8's form has a nonnegative I^2 term): the constrained
    // optimum lies on the bound, a constant with the I^2 term held at 0.
    LeastSquaresProblem constant = fit;
    constant.name = "<Fn>/(P d^2) = constant (the I^2 term of Eq. 8's form held at 0)";
    constant.parameter_names = {"constant"};
    const auto two = fit.residuals;
    constant.residuals = [two](const Eigen::VectorXd& c, Eigen::VectorXd& r) { two(Eigen::Vector2d(c[0], 0.0), r); };
    constant.jacobian = [&](const Eigen::VectorXd& c, Eigen::MatrixXd& j) {
      Eigen::MatrixXd full;
      fit.jacobian(Eigen::Vector2d(c[0], 0.0), full);
      j = full.leftCols(1);
    };
    const LeastSquaresFit one = solve_least_squares(constant, Eigen::VectorXd::Constant(1, 1.2));
    result.parameters = {one.parameters[0], Estimate{0.0, 0.0}};
    result.covariance = Eigen::MatrixXd::Zero(2, 2);
    result.covariance(0, 0) = one.covariance(0, 0);
    result.chi_square = one.chi_square;
    result.degrees_of_freedom = one.degrees_of_freedom;
    set.inertial_held = true;
  }
  set.mean_force = {result.parameters[0].value, result.parameters[1].value};
  set.mean_force_covariance = result.covariance;
  set.chi_square = result.chi_square;
  set.degrees_of_freedom = result.degrees_of_freedom;
  set.points = std::move(points);
  set.shape_weights.assign(static_cast<std::size_t>(bins), 0.0);
  for (int b = 0; b <= bins; ++b) set.shape_edges.push_back(f_max * b / bins);
  for (double f : normalised_forces) {
    require(std::isfinite(f) && f >= 0.0, "normalised normal force Fn/<Fn>", f, ">= 0");
    if (f >= f_max) {
      ++set.shape_beyond;
      continue;
    }
    set.shape_weights[std::min<std::size_t>(static_cast<std::size_t>(f / f_max * bins), bins - 1)] += 1.0;
    ++set.shape_contacts;
  }
  return set;
}

std::string force_statistics_toml(const ForceStatisticsSet& set) {
  std::ostringstream s;
  const auto& c = set.mean_force_covariance;
  s << "# Contact-force statistics for the mean field (seed paper Eqs. 7-8): <Fn>/(P d^2) = constant +\n"
    << "# inertial I^2 fitted to measured runs, and the shape of P(Fn/<Fn>) pooled over them.\n"
    << "# Read by `granrheo meanfield ... --forces FILE` (docs/meanfield.md).\n"
    << "format = " << core::quote(format_name) << "\nversion = " << format_version << "\nname = " << core::quote(set.name)
    << "\norigin = " << core::quote(set.origin) << "\n\n[mean_force]  # Eq. (8)'s form\nconstant = "
    << toml_double(set.mean_force.constant) << "\ninertial = " << toml_double(set.mean_force.inertial) << "\n";
  if (c.size() == 4)
    s << "covariance = [[" << toml_double(c(0, 0)) << ", " << toml_double(c(0, 1)) << "], [" << toml_double(c(1, 0))
      << ", " << toml_double(c(1, 1)) << "]]  # of (constant, inertial)\n";
  s << "chi_square = " << toml_double(set.chi_square) << "\ndegrees_of_freedom = " << set.degrees_of_freedom
    << "\ninertial_held = " << (set.inertial_held ? "true  # the fit gave a negative I^2 term: held at 0" : "false") << "\n";
  std::vector<double> i, ratio, error, mu_p, pressure;
  for (const auto& p : set.points) {
    i.push_back(p.inertial_number), ratio.push_back(p.ratio), error.push_back(p.ratio_error);
    mu_p.push_back(p.mu_p), pressure.push_back(p.pressure);
  }
  s << "\n[points]  # one per run\ninertial_number = " << toml_array(i) << "\nratio = " << toml_array(ratio)
    << "  # <Fn>/(P d^2)\nratio_error = " << toml_array(error) << "\nmu_p = " << toml_array(mu_p)
    << "\npressure = " << toml_array(pressure) << "  # [Pa]\n";
  if (!set.shape_edges.empty())
    s << "\n[shape]  # P(f), f = Fn/<Fn> of each run, pooled\nedges = " << toml_array(set.shape_edges)
      << "\nweights = " << toml_array(set.shape_weights) << "  # contacts per bin\ncontacts = " << set.shape_contacts
      << "\nbeyond = " << set.shape_beyond << "  # contacts beyond the last edge, left out\n";
  return s.str();
}

void write_force_statistics_file(const std::string& path, const ForceStatisticsSet& set) {
  core::write_text_atomically(path, [&](std::ostream& out) { out << force_statistics_toml(set); },
                              "force statistics file");
}

ForceStatisticsSet parse_force_statistics(const std::string& text, const std::string& source) {
  const toml::table root = core::parse_toml(text, source);
  const core::Context ctx(source);
  detail::require_known_keys(root, "", {"format", "version", "name", "origin", "mean_force", "points", "shape"}, ctx, kind);
  const Reader top(ctx, &root, "");
  detail::require_format(top, ctx, format_name, format_version, kind);
  ForceStatisticsSet set;
  set.name = top.string("name").value_or("");
  set.origin = top.string("origin").value_or("");
  const Reader mf = top.table("mean_force");
  if (const auto* t = root.get_as<toml::table>("mean_force"))
    detail::require_known_keys(*t, "mean_force", {"constant", "inertial", "covariance", "chi_square", "degrees_of_freedom", "inertial_held"}, ctx, kind);
  set.mean_force.constant = detail::required_number(mf, "constant", core::Range::gt(0.0), kind);
  set.mean_force.inertial = detail::required_number(mf, "inertial", core::Range::ge(0.0), kind);
  set.inertial_held = mf.boolean("inertial_held", false);
  set.mean_force_covariance = detail::read_covariance(mf, "covariance", 2);
  set.chi_square = mf.number("chi_square", 0.0, core::Range::ge(0.0));
  set.degrees_of_freedom = static_cast<int>(mf.number("degrees_of_freedom", 0.0, core::Range::ge(0.0)));
  if (const auto* t = root.get_as<toml::table>("points")) {
    detail::require_known_keys(*t, "points", {"inertial_number", "ratio", "ratio_error", "mu_p", "pressure"}, ctx, kind);
    const Reader p = top.table("points");
    const auto i = required_numbers(p, "inertial_number", 0);
    const auto ratio = required_numbers(p, "ratio", i.size()), error = required_numbers(p, "ratio_error", i.size());
    const auto mu_p = required_numbers(p, "mu_p", i.size()), pressure = required_numbers(p, "pressure", i.size());
    for (std::size_t k = 0; k < i.size(); ++k) set.points.push_back({i[k], ratio[k], error[k], mu_p[k], pressure[k]});
  }
  if (const auto* t = root.get_as<toml::table>("shape")) {
    detail::require_known_keys(*t, "shape", {"edges", "weights", "contacts", "beyond"}, ctx, kind);
    const Reader sh = top.table("shape");
    set.shape_edges = required_numbers(sh, "edges", 0);
    set.shape_weights = required_numbers(sh, "weights", set.shape_edges.empty() ? 0 : set.shape_edges.size() - 1);
    set.shape_contacts = static_cast<std::size_t>(sh.number("contacts", 0.0, core::Range::ge(0.0)));
    set.shape_beyond = static_cast<std::size_t>(sh.number("beyond", 0.0, core::Range::ge(0.0)));
    try {
      require_valid_histogram(set.shape_edges, set.shape_weights);
    } catch (const InputError& e) {
      sh.fail("edges", std::string("shape.edges and shape.weights: ") + e.what());
    }
  }
  return set;
}

ForceStatisticsSet read_force_statistics_file(const std::string& path) {
  return parse_force_statistics(core::read_text_file(path), path);
}

}  // namespace granrheo::meanfield
