#include "apps/run/export_lammps.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/common/lammps_data.hpp"
#include "apps/common/output_file.hpp"
#include "contact/restitution.hpp"
#include "apps/common/scene_options.hpp"
#include "core/errors.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {

namespace {

using rheometer::Body;
using rheometer::DriveMode;

struct ExportOptions {
  std::string scene;
  SceneOverrides overrides;
  std::string directory = ".";
};

// Atom types: 1 free, 2 bottom plate, 3 top plate.
int atom_type(Body b) { return b == Body::free ? 1 : (b == Body::bottom_plate ? 2 : 3); }

void write_data(const std::string& path, const rheometer::ShearStart& s, const rheometer::Scene& scene) {
  const core::Particles& p = s.particles;
  write_lammps_data(path,
                    "granrheo shear cell at strain 0 (" + scene.source + ", seed " + std::to_string(scene.seed) + ")",
                    p, s.cell.box, scene.grains.density, 3,
                    [&](std::size_t i) { return atom_type(s.cell.body_of(p.id[i])); });
}

void write_input(const std::string& path, const rheometer::ShearStart& s, const rheometer::Scene& scene) {
  const auto& cell = s.cell;
  const double area = cell.area, gap = s.top_plane - cell.bottom_plane;
  const double rate = s.top_velocity / gap;
  const auto steps = static_cast<long>(std::ceil(scene.run.strain / (rate * s.time_step)));
  const auto sample = std::max<long>(1, std::lround(scene.run.sample_strain / (rate * s.time_step)));
  const double mu = scene.friction.law == "none" ? 0.0 : scene.friction.mu;
  const double e_input = contact::lammps_tsuji_restitution_input(scene.material.restitution);
  write_atomically(path, [&](std::ostream& out) {
    out << std::setprecision(10);
    out << "# LAMMPS input written by granrheo export-lammps from " << scene.source << " (seed "
        << scene.seed << ")\n"
        << "# Plane shear between rough plates of frozen grains (SPEC §3), "
        << (scene.drive.mode == DriveMode::pressure ? "imposed pressure" : "imposed volume")
        << ", Coulomb friction mu_p = " << mu << ".\n"
        << "# Run: lmp -in shear.in   (optional: -var steps N -var skin X)\n"
        << "# Output: shear_series.txt, time averages of the plate stresses over each sample:\n"
        << "#   tau_top = -F_x/A and P_top = F_z/A of the grains' force on the top plate,\n"
        << "#   tau_bottom = F_x/A, P_bottom = -F_z/A on the bottom plate, z of the top plate.\n"
        << "# Differences from granrheo: contacts with plate grains use m* of the two grains\n"
        << "# (granrheo: the free grain's mass); LAMMPS takes the damping input through\n"
        << "# Marshall's polynomial, so e_input = " << e_input << " gives the true e = "
        << scene.material.restitution << ".\n\n";
    out << "variable        steps index " << steps << "\n"
        << "units           si\natom_style      sphere\nboundary        p p f\n"
        << "comm_modify     vel yes\nread_data       shear.data\n\n"
        << "group           flow type 1\ngroup           bottom type 2\ngroup           top type 3\n"
        << "group           plates type 2 3\n\n";
    out << "pair_style      granular\n";
    if (scene.friction.law == "none")
      out << "pair_coeff      * * hertz/material " << scene.material.youngs_modulus << ' ' << e_input
          << ' ' << scene.material.poisson_ratio << " tangential linear_nohistory 0.0 0.0 damping tsuji\n";
    else
      out << "pair_coeff      * * hertz/material " << scene.material.youngs_modulus << ' ' << e_input
          << ' ' << scene.material.poisson_ratio << " tangential mindlin NULL "
          << scene.material.tangential_damping_ratio << ' ' << mu << " damping tsuji\n";
    out << "variable        skin index " << scene.time.skin_d * scene.grains.diameter
        << "    # [m] Verlet skin (-var skin X to change)\n"
        << "newton          on\n"
        << "neighbor        ${skin} bin\n"
        << "neigh_modify    delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3\n\n"
        << "fix             move_flow flow nve/sphere\n"
        << "fix             move_plates plates nve\n"
        << "fix             force_top top store/force\n"
        << "fix             force_bottom bottom store/force\n"
        << "fix             hold_bottom bottom setforce 0.0 0.0 0.0\n";
    if (scene.drive.mode == DriveMode::pressure) {
      out << "fix             hold_top top setforce 0.0 0.0 NULL\n"
          << "# every top grain gets the plate's mean z force plus its share of -P A: one rigid plate\n"
          << "fix             load_top top aveforce NULL NULL " << -scene.drive.pressure * area / cell.top_count << "\n";
    } else {
      out << "fix             hold_top top setforce 0.0 0.0 0.0\n";
    }
    out << "\ncompute         f_top top reduce sum f_force_top[1] f_force_top[3]\n"
        << "compute         f_bottom bottom reduce sum f_force_bottom[1] f_force_bottom[3]\n"
        << "compute         z_top top reduce max z\n"
        << "variable        tau_top equal -c_f_top[1]/" << area << "\n"
        << "variable        p_top equal c_f_top[2]/" << area << "\n"
        << "variable        tau_bottom equal c_f_bottom[1]/" << area << "\n"
        << "variable        p_bottom equal -c_f_bottom[2]/" << area << "\n"
        << "fix             series all ave/time 1 " << sample << ' ' << sample
        << " v_tau_top v_p_top v_tau_bottom v_p_bottom c_z_top file shear_series.txt\n\n"
        << "timestep        " << std::setprecision(17) << s.time_step << std::setprecision(10) << "\n"
        << "thermo_style    custom step atoms ke v_tau_top v_p_top cpu\n"
        << "thermo_modify   lost error norm no\nthermo          1000\n"
        << "run             ${steps}\n";
  });
}

int export_lammps(const ExportOptions& o) {
  const rheometer::Scene scene = rheometer::load_scene(o.scene, o.overrides.list());
  if (scene.friction.law != "coulomb" && scene.friction.law != "none")
    throw InputError(scene.source + ": friction.law = \"" + scene.friction.law +
                     "\" is invalid for export-lammps: allowed coulomb, none (LAMMPS has no "
                     "force-dependent friction)");
  if (!std::filesystem::is_directory(o.directory))
    throw InputError("--dir = \"" + o.directory + "\" is invalid: allowed an existing directory");
  rheometer::prepare_shear_cell(scene, [&](const rheometer::ShearStart& s) {
    const std::string data = o.directory + "/shear.data", input = o.directory + "/shear.in";
    write_data(data, s, scene);
    write_input(input, s, scene);
    std::cout << std::setprecision(6) << "wrote " << input << " and " << data << ": "
              << s.particles.size() << " grains, d = " << s.cell.diameter << " m, gap " << (s.top_plane - s.cell.bottom_plane) / s.cell.diameter
              << " d, V_top = " << s.top_velocity << " m/s, dt = " << s.time_step << " s\n";
  });
  return 0;
}

}  // namespace

void add_export_lammps_command(CLI::App& app) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export-lammps", "Write a LAMMPS input (shear.in, shear.data) for a Coulombian scene");
  cmd->add_option("scene", opt->scene, "scene file")->required();
  add_scene_overrides(cmd, opt->overrides);
  cmd->add_option("--dir", opt->directory, "directory for shear.in and shear.data");
  cmd->callback([opt]() { throw CLI::RuntimeError(export_lammps(*opt)); });
}

}  // namespace granrheo::apps
