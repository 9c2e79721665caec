// Seed paper Fig. 1: (a) the friction law of Eq. (1) with the paper's values (mu_1 = 0.2,
// mu_2 = 0.7, F* = 30 N, S* = 3 N); (b) a section of the sheared cell from a run's final state,
// plates' grains blue, flowing grains red.
#include <cmath>
#include <iomanip>
#include <sstream>

#include "apps/figures/figures.hpp"
#include "contact/friction_laws.hpp"

namespace granrheo::apps {

FigurePlan fig1_plan(FigurePreset p, FigureStages&) {
  std::string sweep =
      "# Fig. 1b: one run of the cell (tanh law at F*/(P d^2) = 1, I = 0.1) whose final state is drawn.\n"
      "[[points]]\nname = \"cell\"\n"
      "set = [\"friction={law=\\\"tanh\\\", mu1=0.2, mu2=0.7, critical_force_pd2=1.0}\"";
  if (p != FigurePreset::smoke) sweep += ", \"run.strain=5\"";
  sweep += "]\n";
  return {base_scene_toml(p), sweep};
}

FigureData fig1_build(const SweepSpec& spec, FigurePreset preset, const FigureInputs&) {
  FigureData f;
  f.name = "fig1";
  f.title = "Fig. 1 (" + preset_name(preset) + "): the friction law and the shear cell";
  f.question = "Eq. (1): friction switches from mu_1 to mu_2 over S* around F*; the cell: rough plates, periodic x and y";
  f.cols = 2;
  f.width = 11.0;
  f.height = 5.0;
  const int pa = f.add_panel({.label = "(a)", .row = 0, .col = 0, .xlabel = "$F_n$ (N)", .ylabel = "$\\mu_p$",
                              .ylim = {0.0, 0.8}});
  const int pb = f.add_panel({.label = "(b)", .row = 0, .col = 1, .xlabel = "$x/d$ (flow)", .ylabel = "$z/d$",
                              .equal_aspect = true});

  const contact::TanhFriction law(0.2, 0.7, 30.0, 3.0);
  Series curve{.panel = pa, .label = "Eq. (1): $\\mu_1$=0.2, $\\mu_2$=0.7, $F^*$=30 N, $S^*$=3 N", .kind = "line",
               .color = "k"};
  for (int k = 0; k <= 300; ++k) {
    const double fn = 60.0 * k / 300.0;
    curve.x.push_back(fn);
    curve.y.push_back(law.mu(fn));
  }
  f.add(curve);
  for (double mu : {0.2, 0.7})
    f.add({.panel = pa, .kind = "line", .linestyle = ":", .color = mu < 0.45 ? "tab:blue" : "tab:red", .x = {0.0, 60.0}, .y = {mu, mu}});
  std::ostringstream line;
  line << std::setprecision(3) << "Eq. (1): mu_p(F* - 3S*) = " << law.mu(21.0) << ", mu_p(F*) = " << law.mu(30.0)
       << ", mu_p(F* + 3S*) = " << law.mu(39.0) << " (limits 0.2 and 0.7)";
  f.findings.push_back(line.str());

  const auto points = finished_points(spec);
  if (points.empty() || !points.front().record.has_final_state) {
    f.findings.push_back("no finished run with a final state: panel (b) is empty");
    return f;
  }
  const PointResult& r = points.front();
  const rheometer::Snapshot& s = r.record.final_state;
  const double d = r.scene.grains.diameter;
  const double ly = r.record.box_hi[1] - r.record.box_lo[1];
  const double y_mid = r.record.box_lo[1] + 0.5 * ly;
  // A section one diameter thick at mid-depth: each grain cut by the plane y = y_mid shows
  // its chord diameter.
  Series walls{.panel = pb, .label = "plates (frozen grains)", .kind = "spheres", .color = "tab:blue"};
  Series flowing{.panel = pb, .label = "flowing grains", .kind = "spheres", .color = "tab:red"};
  std::size_t free = 0, plate = 0;
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    (s.body[i] == 0 ? free : plate) += 1;
    const double dy = s.position[i][1] - y_mid;
    const double rad = s.radius[i];
    if (std::abs(dy) >= rad) continue;
    Series& target = s.body[i] == 0 ? flowing : walls;
    target.x.push_back(s.position[i][0] / d);
    target.y.push_back(s.position[i][2] / d);
    target.size.push_back(2.0 * std::sqrt(rad * rad - dy * dy) / d);
  }
  f.add(walls);
  f.add(flowing);
  std::ostringstream note;
  note << "section y = L_y/2; " << free << " flowing + " << plate << " plate grains; gap "
       << std::setprecision(3) << r.value("gap") / d << " d";
  f.panels[static_cast<std::size_t>(pb)].note = note.str();
  line.str("");
  line << std::setprecision(3) << "cell: " << free << " flowing grains, " << plate << " plate grains, gap " << r.value("gap") / d
       << " d; steady mu = " << with_error(r.value("mu"), r.error("mu")) << ", phi = "
       << with_error(r.value("volume_fraction"), r.error("volume_fraction"), 4) << ", I = "
       << with_error(r.value("inertial_number"), r.error("inertial_number")) << "; velocity profile linear to r^2 = "
       << r.value("profile_r2");
  f.findings.push_back(line.str());
  return f;
}

}  // namespace granrheo::apps
