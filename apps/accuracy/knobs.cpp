#include "apps/accuracy/knobs.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/errors.hpp"

namespace granrheo::apps {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

void require_in(const std::string& knob, double v, double lo, double hi, const std::string& allowed) {
  if (!(v > lo && v <= hi))
    throw InputError("--values " + number(v) + " is invalid for --knob " + knob + ": allowed " + allowed);
}

}  // namespace

Knob parse_knob(const std::string& name) {
  if (name == "dt") return Knob::dt;
  if (name == "stiffness") return Knob::stiffness;
  if (name == "cell") return Knob::cell;
  if (name == "strain") return Knob::strain;
  if (name == "skin") return Knob::skin;
  if (name == "cd_step") return Knob::cd_step;
  throw InputError("--knob " + name + " is not a known knob: allowed dt, stiffness, cell, strain, skin, cd_step");
}

std::string knob_name(Knob k) {
  switch (k) {
    case Knob::dt: return "dt";
    case Knob::stiffness: return "stiffness";
    case Knob::cell: return "cell";
    case Knob::strain: return "strain";
    case Knob::skin: return "skin";
    case Knob::cd_step: return "cd_step";
  }
  return "";
}

std::vector<double> default_values(Knob k) {
  switch (k) {
    case Knob::dt: return {0.02, 0.05, 0.1, 0.2, 0.3};
    case Knob::stiffness: return {1e2, 1e3, 1e4, 1e5};
    case Knob::cell: return {8, 10, 15, 20, 30};
    case Knob::strain: return {2.5, 5, 10, 20, 40};
    case Knob::skin: return {0.05, 0.1, 0.2, 0.3, 0.5};
    case Knob::cd_step: return {3e-4, 1e-3, 3e-3, 1e-2, 3e-2};
  }
  return {};
}

KnobPlan plan_knob(Knob k, const rheometer::Scene& scene, std::vector<double> values) {
  using rheometer::DriveMode;
  if (values.empty()) values = default_values(k);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.size() < 2 && k != Knob::strain)
    throw InputError("--values: allowed at least two distinct values for --knob " + knob_name(k));
  KnobPlan plan;
  plan.knob = k;
  const bool volume = scene.drive.mode == DriveMode::volume;
  auto add = [&](double v, std::string name, std::vector<std::string> set, std::vector<std::string> unset = {}) {
    plan.points.push_back({v, std::move(name), std::move(set), std::move(unset), false});
  };
  switch (k) {
    case Knob::dt:
      plan.axis = "dt / t_R";
      plan.question = "how large may the time step be: the error of each observable against dt = " +
                      number(values.front()) + " t_R";
      for (double v : values) {
        require_in("dt", v, 0.0, 0.5, "0 < dt/t_R <= 0.5");
        add(v, "dt_fraction-" + number(v), {"time.dt_fraction=" + number(v)}, {"time.time_step"});
      }
      plan.reference = 0;
      break;
    case Knob::stiffness: {
      // E / P at imposed pressure; at imposed volume E / (rho d^2 gamma_dot^2), the inverse of
      // the rigidity number, and the event-driven engine as the E -> infinity point.
      const double d = scene.grains.diameter, rho = scene.grains.density;
      const double rate = volume && scene.drive.rate == rheometer::RateControl::shear_rate ? scene.drive.rate_value : 0.0;
      if (volume && rate <= 0.0)
        throw InputError("--knob stiffness at imposed volume: allowed only with drive.shear_rate (the values are "
                         "E / (rho d^2 gamma_dot^2))");
      const double unit = volume ? rho * d * d * rate * rate : scene.drive.pressure;  // [Pa]
      plan.axis = volume ? "E / (rho d^2 gamma_dot^2)" : "E / P";
      plan.question = "how far from the rigid limit: the error of each observable against the stiffest grains";
      // With the rigid point every run starts from the same hard-sphere packing (1e-8 d
      // overlaps, what the rigid engine needs), so that all share plates and bulk phi.
      const bool with_rigid = volume && !scene.cell.lees_edwards;
      const std::string packing = "cell.packing_overlap_d=" + number(with_rigid ? 1e-8 : scene.cell.packing_overlap_d);
      for (double v : values) {
        require_in("stiffness", v, 0.0, 1e300, "E/P > 0");
        std::vector<std::string> set = {"material.youngs_modulus=" + number(v * unit)};
        if (with_rigid) set.push_back(packing);
        add(v, "stiffness-" + number(v), set);
      }
      plan.reference = plan.points.size() - 1;
      if (with_rigid) {
        add(INFINITY, "stiffness-rigid", {"engine.kind=\"rigid\"", packing});
        plan.points.back().rigid = true;
      }
      break;
    }
    case Knob::cell:
      plan.axis = "L / d (lx = ly = height)";
      plan.question = "how small may the cell be: the finite-size error of each observable against the " +
                      number(values.back()) + " d cell";
      for (double v : values) {
        require_in("cell", v, 2.0 * scene.run.central_exclusion_d + 1.0, 200.0,
                   "2 central_exclusion_d + 1 < L/d <= 200");
        add(v, "cell-" + number(v), {"cell.lx_d=" + number(v), "cell.ly_d=" + number(v), "cell.height_d=" + number(v)});
      }
      plan.reference = plan.points.size() - 1;
      break;
    case Knob::strain: {
      plan.axis = "averaging strain";
      plan.question = "how long to average: the statistical error of each observable against the averaging strain";
      for (double v : values) require_in("strain", v, 0.0, 1e6, "averaging strain > 0");
      // A fixed transient, so that every prefix averages from the same sample.
      plan.transient_strain = scene.run.transient_strain >= 0.0 ? scene.run.transient_strain : 2.0;
      const double total = plan.transient_strain + values.back();
      add(values.back(), "strain-" + number(total),
          {"run.strain=" + number(total), "run.transient_strain=" + number(plan.transient_strain)});
      for (std::size_t j = 0; j + 1 < values.size(); ++j) plan.points.push_back({values[j], "", {}, {}, false});
      // The longest average is the reference; it is the one point that runs.
      std::rotate(plan.points.begin(), plan.points.begin() + 1, plan.points.end());
      plan.reference = plan.points.size() - 1;
      break;
    }
    case Knob::skin:
      plan.axis = "skin / d";
      plan.question = "which Verlet skin is cheapest (the answer must not change with it)";
      for (double v : values) {
        require_in("skin", v, 0.0, 1.0, "0 < skin/d <= 1");
        add(v, "skin-" + number(v), {"time.skin_d=" + number(v)});
      }
      plan.reference = static_cast<std::size_t>(
          std::min_element(values.begin(), values.end(),
                           [&](double a, double b) { return std::abs(a - scene.time.skin_d) < std::abs(b - scene.time.skin_d); }) -
          values.begin());
      break;
    case Knob::cd_step:
      // Contact dynamics' step h = value / gamma_dot (time.cd_strain_per_step): the relative
      // displacement of neighbours in a step, in d. The smallest is the reference.
      plan.axis = "gamma_dot h (contact dynamics)";
      plan.question = "how large may contact dynamics' step be: the error of each observable against gamma_dot h = " +
                      number(values.front());
      for (double v : values) {
        require_in("cd_step", v, 0.0, 0.05, "0 < gamma_dot h <= 0.05");
        add(v, "cd_step-" + number(v), {"engine.kind=\"contact_dynamics\"", "time.cd_strain_per_step=" + number(v)});
      }
      plan.reference = 0;
      break;
  }
  return plan;
}

}  // namespace granrheo::apps
