#include "rheometer/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rheometer/statistics.hpp"

namespace granrheo::rheometer {

namespace {

// Mean of prod_k <x_k>^{a_k} with its error: the product is linearised about the means and
// the linearised series block-averaged, so correlations between numerator and denominator
// (tau and P, gamma-dot and P) count.
MeanWithError power_product(const std::vector<std::pair<const std::vector<double>*, double>>& terms,
                            std::size_t first) {
  double value = 1.0;
  std::vector<double> means;
  for (const auto& [x, a] : terms) {
    const double m = block_average(*x, first).mean;
    means.push_back(m);
    value *= std::pow(m, a);
  }
  const std::size_t n = terms.front().first->size();
  std::vector<double> linear(n, value);
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const auto& [x, a] = terms[t];
    for (std::size_t k = first; k < n; ++k) linear[k] += value * a * ((*x)[k] - means[t]) / means[t];
  }
  MeanWithError r = block_average(linear, first);
  r.mean = value;
  return r;
}

// Mean and error of each bin over samples [first, end), skipping empty (NaN) entries.
void profile_mean(const std::vector<std::vector<double>>& per_sample, std::size_t first,
                  std::vector<double>& mean, std::vector<double>& error) {
  const std::size_t bins = per_sample.empty() ? 0 : per_sample.front().size();
  mean.assign(bins, 0.0);
  error.assign(bins, 0.0);
  for (std::size_t b = 0; b < bins; ++b) {
    std::vector<double> x;
    for (std::size_t k = first; k < per_sample.size(); ++k)
      if (std::isfinite(per_sample[k][b])) x.push_back(per_sample[k][b]);
    const MeanWithError m = block_average(x);
    mean[b] = x.empty() ? std::nan("") : m.mean;
    error[b] = m.error;
  }
}

}  // namespace

std::size_t steady_start(const SampleSeries& s, double transient_strain) {
  if (transient_strain >= 0.0) {
    const auto it = std::lower_bound(s.strain.begin(), s.strain.end(), transient_strain);
    return static_cast<std::size_t>(it - s.strain.begin());
  }
  std::vector<double> mu(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) mu[k] = s.p_top[k] != 0.0 ? s.tau_top[k] / s.p_top[k] : 0.0;
  return std::max({mser_truncation(mu), mser_truncation(s.volume_fraction),
                   mser_truncation(s.shear_rate), mser_truncation(s.p_bulk)});
}

SteadyState analyse_steady_state(const SampleSeries& s, std::size_t first, const SteadyInputs& in) {
  SteadyState out;
  out.first = first;
  auto& v = out.values;
  auto put = [&](const char* name, const MeanWithError& m, const char* unit) {
    v.push_back({name, m.mean, m.error, unit});
  };
  auto mean = [&](const std::vector<double>& x) { return block_average(x, first); };
  const double d = in.diameter, rho = in.density;

  put("shear_stress", mean(s.tau_top), "Pa");
  put("pressure", mean(s.p_top), "Pa");
  put("mu", power_product({{&s.tau_top, 1.0}, {&s.p_top, -1.0}}, first), "-");
  put("shear_stress_bottom", mean(s.tau_bottom), "Pa");
  put("pressure_bottom", mean(s.p_bottom), "Pa");
  put("shear_stress_bulk", mean(s.tau_bulk), "Pa");
  put("pressure_bulk", mean(s.p_bulk), "Pa");
  put("mu_bulk", power_product({{&s.tau_bulk, 1.0}, {&s.p_bulk, -1.0}}, first), "-");
  put("kinetic_pressure_bulk", mean(s.kinetic_pressure), "Pa");
  put("volume_fraction", mean(s.volume_fraction), "-");
  put("volume_fraction_global", mean(s.volume_fraction_global), "-");
  put("shear_rate", mean(s.shear_rate), "1/s");
  MeanWithError inertial = power_product({{&s.shear_rate, 1.0}, {&s.p_top, -0.5}}, first);
  inertial.mean *= d * std::sqrt(rho), inertial.error *= d * std::sqrt(rho);
  put("inertial_number", inertial, "-");
  for (auto [name, stress] : {std::pair{"pressure_rescaled", &s.p_top}, std::pair{"shear_stress_rescaled", &s.tau_top}}) {
    MeanWithError r = power_product({{stress, 1.0}, {&s.shear_rate, -2.0}}, first);
    r.mean /= rho * d * d, r.error /= rho * d * d;
    put(name, r, "-");
  }
  put("contacts_per_grain", mean(s.contacts_per_grain), "-");
  put("gap", mean(s.gap), "m");
  // Momentum balance: the plates' shear stresses agree in steady state.
  std::vector<double> imbalance(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) imbalance[k] = s.tau_top[k] - s.tau_bottom[k];
  put("shear_stress_imbalance", mean(imbalance), "Pa");

  profile_mean(s.velocity_profile, first, out.profile.velocity_x, out.profile.velocity_x_error);
  profile_mean(s.volume_fraction_profile, first, out.profile.volume_fraction,
               out.profile.volume_fraction_error);
  const double gap = find_value(v, "gap").mean;
  const std::size_t bins = out.profile.velocity_x.size();
  std::vector<double> zc, vc;
  for (std::size_t b = 0; b < bins; ++b) {
    const double z = (static_cast<double>(b) + 0.5) * gap / static_cast<double>(bins);
    out.profile.z.push_back(z);
    if (z > in.exclusion && z < gap - in.exclusion && std::isfinite(out.profile.velocity_x[b])) {
      zc.push_back(z);
      vc.push_back(out.profile.velocity_x[b]);
    }
  }
  out.profile_r2 = fit_line(zc, vc).r2;
  v.push_back({"profile_r2", out.profile_r2, 0.0, "-"});
  const double strain = s.size() > first ? s.strain.back() - (first > 0 ? s.strain[first - 1] : 0.0) : 0.0;
  v.push_back({"steady_strain", strain, 0.0, "-"});
  v.push_back({"transient_strain", first > 0 ? s.strain[first - 1] : 0.0, 0.0, "-"});
  return out;
}

double shear_uniformity(const Profile& profile, double central_shear_rate) {
  const auto& z = profile.z;
  const auto& v = profile.velocity_x;
  if (z.size() < 2 || v.size() != z.size()) return std::nan("");
  const double dv = v.back() - v.front();
  if (!(std::abs(dv) > 0.0)) return std::nan("");
  return central_shear_rate * (z.back() - z.front()) / dv;
}

const SteadyValue& find_value(const std::vector<SteadyValue>& values, const std::string& name) {
  for (const auto& x : values)
    if (x.name == name) return x;
  throw std::out_of_range("no steady value named " + name);
}

}  // namespace granrheo::rheometer
