#include "meanfield/coulombian_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "meanfield/number_text.hpp"

namespace granrheo::meanfield {

namespace {

std::string at_mu_p(double mu_p) {
  std::ostringstream s;
  s << "mu_p = " << mu_p;
  return s.str();
}

/// Standard errors of one quantity: all > 0 (known) or all 0 (unknown, unit weights).
std::vector<double> weights_of(const std::vector<double>& errors, const std::string& what) {
  bool any_known = false, any_unknown = false;
  for (double e : errors) {
    require(std::isfinite(e) && e >= 0.0, what, e, ">= 0 (0: unknown)");
    (e > 0.0 ? any_known : any_unknown) = true;
  }
  require(!(any_known && any_unknown), what, "(some 0, some not)",
          "all > 0 or all 0 (unknown) within one fit");
  std::vector<double> sigma(errors.size(), 1.0);
  if (any_known) sigma = errors;
  return sigma;
}

/// Throws unless `values` holds at least `needed` different numbers.
void require_distinct(std::vector<double> values, int needed, const std::string& fit,
                      const std::string& what) {
  std::sort(values.begin(), values.end());
  const auto distinct = std::unique(values.begin(), values.end()) - values.begin();
  if (distinct < needed)
    throw InputError("fit of " + fit + ": needs at least " + std::to_string(needed) + " different " +
                     what + " values to constrain its parameters, got " + std::to_string(distinct));
}

double rms(const Eigen::VectorXd& r, const std::vector<double>& sigma) {
  double sum = 0.0;
  for (int k = 0; k < r.size(); ++k) sum += (r[k] * sigma[k]) * (r[k] * sigma[k]);
  return std::sqrt(sum / r.size());
}

/// Weighted linear least squares y ~ A c (rows already divided by sigma); returns c and |r|^2.
std::pair<Eigen::VectorXd, double> linear_fit(const Eigen::MatrixXd& a, const Eigen::VectorXd& y) {
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(y);
  return {c, (a * c - y).squaredNorm()};
}

}  // namespace

ConstantFrictionFit fit_constant_friction(double mu_p, std::span<const RheologyPoint> data,
                                          const ConstantFrictionFitOptions& options) {
  const std::string where = at_mu_p(mu_p);
  require(std::isfinite(mu_p) && mu_p >= 0.0, "mu_p", mu_p, ">= 0");
  require(!data.empty(), "fit data at " + where, "(no points)", "at least one (I, mu, phi) point");
  if (!options.free_inertial_scale)
    require(options.inertial_scale > 0.0, "inertial_scale I0", options.inertial_scale, "> 0");
  const int n = static_cast<int>(data.size());
  std::vector<double> mu_err, phi_err;
  for (int k = 0; k < n; ++k) {
    const auto& p = data[k];
    const std::string row = " (point " + std::to_string(k + 1) + " at " + where + ")";
    require(std::isfinite(p.inertial_number) && p.inertial_number >= 0.0, "I" + row,
            p.inertial_number, ">= 0");
    require(std::isfinite(p.friction), "mu" + row, p.friction, "finite");
    require(p.volume_fraction > 0.0 && p.volume_fraction < 1.0, "phi" + row, p.volume_fraction,
            "in (0, 1)");
    mu_err.push_back(p.friction_error);
    phi_err.push_back(p.volume_fraction_error);
  }
  std::vector<double> rates;
  for (const auto& p : data) rates.push_back(p.inertial_number);
  require_distinct(rates, options.free_inertial_scale ? 3 : 2, "the laws (Eqs. 4-5) at " + where, "I");
  const auto mu_sigma = weights_of(mu_err, "mu error at " + where);
  const auto phi_sigma = weights_of(phi_err, "phi error at " + where);
  const bool mu_known = mu_err.front() > 0.0, phi_known = phi_err.front() > 0.0;

  ConstantFrictionFit fit;
  fit.mu_p = mu_p;
  fit.points = data.size();

  // Eq. (4): mu = mu_c I0/(I0 + I) + mu_inf I/(I0 + I); linear in (mu_c, mu_inf) at fixed I0.
  auto design = [&](double i0, Eigen::MatrixXd& a, Eigen::VectorXd& y) {
    a.resize(n, 2);
    y.resize(n);
    for (int k = 0; k < n; ++k) {
      const double i = data[k].inertial_number;
      a(k, 0) = i0 / (i0 + i) / mu_sigma[k];
      a(k, 1) = i / (i0 + i) / mu_sigma[k];
      y[k] = data[k].friction / mu_sigma[k];
    }
  };
  double i0_start = options.inertial_scale;
  if (options.free_inertial_scale) {  // coarse scan of I0 for a safe start
    double best = std::numeric_limits<double>::infinity();
    for (int g = 0; g <= 60; ++g) {
      const double i0 = std::pow(10.0, -3.0 + 5.0 * g / 60.0);
      Eigen::MatrixXd a;
      Eigen::VectorXd y;
      design(i0, a, y);
      const double rss = linear_fit(a, y).second;
      if (rss < best) best = rss, i0_start = i0;
    }
  }
  Eigen::MatrixXd a;
  Eigen::VectorXd y;
  design(i0_start, a, y);
  const Eigen::VectorXd linear = linear_fit(a, y).first;

  const bool free = options.free_inertial_scale;
  const double i0_fixed = options.inertial_scale;
  LeastSquaresProblem friction;
  friction.name = "the friction law (Eq. 4) at " + where;
  friction.parameter_names = {"mu_c", "mu_inf"};
  if (free) friction.parameter_names.push_back("I0");
  friction.residual_count = n;
  friction.known_errors = mu_known;
  friction.residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    const double i0 = free ? p[2] : i0_fixed;
    r.resize(n);
    for (int k = 0; k < n; ++k) {
      const double i = data[k].inertial_number;
      r[k] = (data[k].friction - (p[0] + (p[1] - p[0]) * i / (i0 + i))) / mu_sigma[k];
    }
  };
  friction.jacobian = [&](const Eigen::VectorXd& p, Eigen::MatrixXd& j) {
    const double i0 = free ? p[2] : i0_fixed;
    j.resize(n, free ? 3 : 2);
    for (int k = 0; k < n; ++k) {
      const double i = data[k].inertial_number, s = mu_sigma[k];
      j(k, 0) = -i0 / (i0 + i) / s;
      j(k, 1) = -i / (i0 + i) / s;
      if (free) j(k, 2) = (p[1] - p[0]) * i / ((i0 + i) * (i0 + i)) / s;
    }
  };
  Eigen::VectorXd start(free ? 3 : 2);
  start << linear[0], linear[1];
  if (free) start[2] = i0_start;
  const LeastSquaresFit mu_fit = solve_least_squares(friction, start);
  fit.mu_c = mu_fit.parameters[0];
  fit.mu_inf = mu_fit.parameters[1];
  fit.inertial_scale = free ? mu_fit.parameters[2] : Estimate{i0_fixed, 0.0};
  fit.friction_covariance = mu_fit.covariance;
  if (free && !(fit.inertial_scale.value > 0.0))
    throw InputError("fit of " + friction.name + ": I0 = " + detail::number_text(fit.inertial_scale.value) +
                     " is not positive; the data cannot constrain I0 (hold it fixed)");
  {
    Eigen::VectorXd r;
    Eigen::VectorXd p(free ? 3 : 2);
    p << fit.mu_c.value, fit.mu_inf.value;
    if (free) p[2] = fit.inertial_scale.value;
    friction.residuals(p, r);
    fit.friction_rms = rms(r, mu_sigma);
  }

  // Eq. (5): phi = phi_c (1 - I) + phi_m I, linear.
  LeastSquaresProblem dilatancy;
  dilatancy.name = "the volume-fraction law (Eq. 5) at " + where;
  dilatancy.parameter_names = {"phi_c", "phi_m"};
  dilatancy.residual_count = n;
  dilatancy.known_errors = phi_known;
  dilatancy.residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    r.resize(n);
    for (int k = 0; k < n; ++k) {
      const double i = data[k].inertial_number;
      r[k] = (data[k].volume_fraction - (p[0] * (1.0 - i) + p[1] * i)) / phi_sigma[k];
    }
  };
  dilatancy.jacobian = [&](const Eigen::VectorXd&, Eigen::MatrixXd& j) {
    j.resize(n, 2);
    for (int k = 0; k < n; ++k) {
      const double i = data[k].inertial_number;
      j(k, 0) = -(1.0 - i) / phi_sigma[k];
      j(k, 1) = -i / phi_sigma[k];
    }
  };
  Eigen::MatrixXd b(n, 2);
  Eigen::VectorXd z(n);
  for (int k = 0; k < n; ++k) {
    const double i = data[k].inertial_number;
    b(k, 0) = (1.0 - i) / phi_sigma[k];
    b(k, 1) = i / phi_sigma[k];
    z[k] = data[k].volume_fraction / phi_sigma[k];
  }
  const LeastSquaresFit phi_fit = solve_least_squares(dilatancy, linear_fit(b, z).first);
  fit.phi_c = phi_fit.parameters[0];
  fit.phi_m = phi_fit.parameters[1];
  fit.volume_fraction_covariance = phi_fit.covariance;
  {
    Eigen::VectorXd r;
    Eigen::VectorXd p(2);
    p << fit.phi_c.value, fit.phi_m.value;
    dilatancy.residuals(p, r);
    fit.volume_fraction_rms = rms(r, phi_sigma);
  }
  return fit;
}

ParameterLawFit fit_parameter_law(const std::string& name, std::span<const double> mu_p,
                                  std::span<const Estimate> values, LawForm form) {
  require(!values.empty(), name + " against mu_p", "(no runs)", "at least one value");
  require(mu_p.size() == values.size(), name + " against mu_p: mu_p values", mu_p.size(),
          "one per value (" + std::to_string(values.size()) + ")");
  const int n = static_cast<int>(values.size());
  std::vector<double> errors;
  for (int k = 0; k < n; ++k) {
    require(std::isfinite(mu_p[k]) && mu_p[k] >= 0.0, name + " against mu_p: mu_p", mu_p[k], ">= 0");
    require(std::isfinite(values[k].value), name + " at mu_p = " + detail::number_text(mu_p[k]),
            values[k].value, "finite");
    errors.push_back(values[k].standard_error);
  }
  require_distinct(std::vector<double>(mu_p.begin(), mu_p.end()), form == LawForm::constant ? 1 : 3,
                   name + " against mu_p", "mu_p");
  bool known = true;
  for (double e : errors) known = known && e > 0.0;
  std::vector<double> sigma(n, 1.0);
  if (known) sigma = errors;

  ParameterLawFit fit;
  fit.name = name;
  fit.form = form;
  LeastSquaresProblem problem;
  problem.name = name + " against mu_p";
  problem.residual_count = n;
  problem.known_errors = known;
  Eigen::VectorXd start;
  if (form == LawForm::constant) {
    problem.parameter_names = {name};
    problem.residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
      r.resize(n);
      for (int k = 0; k < n; ++k) r[k] = (values[k].value - p[0]) / sigma[k];
    };
    problem.jacobian = [&](const Eigen::VectorXd&, Eigen::MatrixXd& j) {
      j.resize(n, 1);
      for (int k = 0; k < n; ++k) j(k, 0) = -1.0 / sigma[k];
    };
    start = Eigen::VectorXd::Constant(1, values[0].value);
  } else {
    problem.parameter_names = {name + " asymptote", name + " amplitude", name + " rate"};
    problem.residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
      r.resize(n);
      for (int k = 0; k < n; ++k)
        r[k] = (values[k].value - (p[0] + p[1] * std::exp(-p[2] * mu_p[k]))) / sigma[k];
    };
    problem.jacobian = [&](const Eigen::VectorXd& p, Eigen::MatrixXd& j) {
      j.resize(n, 3);
      for (int k = 0; k < n; ++k) {
        const double e = std::exp(-p[2] * mu_p[k]);
        j(k, 0) = -1.0 / sigma[k];
        j(k, 1) = -e / sigma[k];
        j(k, 2) = p[1] * mu_p[k] * e / sigma[k];
      }
    };
    // Start: scan the rate, with the best linear (asymptote, amplitude) for each.
    double best = std::numeric_limits<double>::infinity();
    start = Eigen::VectorXd::Zero(3);
    for (int g = 0; g <= 80; ++g) {
      const double rate = std::pow(10.0, -1.5 + 3.8 * g / 80.0);
      Eigen::MatrixXd a(n, 2);
      Eigen::VectorXd y(n);
      for (int k = 0; k < n; ++k) {
        a(k, 0) = 1.0 / sigma[k];
        a(k, 1) = std::exp(-rate * mu_p[k]) / sigma[k];
        y[k] = values[k].value / sigma[k];
      }
      const auto [c, rss] = linear_fit(a, y);
      if (rss < best && c.allFinite()) best = rss, start << c[0], c[1], rate;
    }
  }
  const LeastSquaresFit result = solve_least_squares(problem, start);
  fit.asymptote = result.parameters[0];
  if (form == LawForm::exponential) {
    fit.amplitude = result.parameters[1];
    fit.rate = result.parameters[2];
  }
  fit.covariance = result.covariance;
  fit.chi_square = result.chi_square;
  fit.degrees_of_freedom = result.degrees_of_freedom;
  return fit;
}

CoulombianRheologyFit fit_coulombian_rheology(std::span<const ConstantFrictionFit> runs,
                                              const RheologyFitOptions& options) {
  require(!runs.empty(), "constant-friction fits", "(none)", "at least one run");
  std::vector<double> mu_p;
  std::vector<Estimate> mu_c, mu_inf, phi_c, phi_m, i0;
  bool all_fixed = true;
  for (const auto& r : runs) {
    mu_p.push_back(r.mu_p);
    mu_c.push_back(r.mu_c);
    mu_inf.push_back(r.mu_inf);
    phi_c.push_back(r.phi_c);
    phi_m.push_back(r.phi_m);
    i0.push_back(r.inertial_scale);
    all_fixed = all_fixed && r.inertial_scale.standard_error == 0.0;
  }
  CoulombianRheologyFit fit;
  fit.mu_c = fit_parameter_law("mu_c", mu_p, mu_c, options.mu_c);
  fit.mu_inf = fit_parameter_law("mu_inf", mu_p, mu_inf, options.mu_inf);
  fit.phi_c = fit_parameter_law("phi_c", mu_p, phi_c, options.phi_c);
  fit.phi_m = fit_parameter_law("phi_m", mu_p, phi_m, options.phi_m);
  if (all_fixed) {
    for (const auto& e : i0)
      require(e.value == i0.front().value, "I0", e.value,
              "the same fixed value in every run (" + detail::number_text(i0.front().value) + ")");
    fit.inertial_scale = i0.front();
  } else {
    fit.inertial_scale = fit_parameter_law("I0", mu_p, i0, LawForm::constant).asymptote;
  }
  return fit;
}

CoulombianRheologyFit fit_coulombian_rheology_relaxed(std::span<const ConstantFrictionFit> runs,
                                                      std::vector<std::string>* notes) {
  RheologyFitOptions forms;
  for (;;) {
    try {
      return fit_coulombian_rheology(runs, forms);
    } catch (const InputError& e) {
      const std::string why = e.what();
      LawForm* form = why.find("mu_inf") != std::string::npos  ? &forms.mu_inf
                      : why.find("mu_c") != std::string::npos  ? &forms.mu_c
                      : why.find("phi_c") != std::string::npos ? &forms.phi_c
                                                               : nullptr;
      if (!form || *form == LawForm::constant) throw;
      *form = LawForm::constant;
      if (notes) notes->push_back("held constant in mu_p (" + why + ")");
    }
  }
}

}  // namespace granrheo::meanfield
