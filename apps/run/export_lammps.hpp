#pragma once
// `granrheo export-lammps SCENE.toml`: the same Coulombian shear cell as a LAMMPS input
// (Debian `lmp`), started from the same state as `granrheo run` at strain 0.
#include <CLI/CLI.hpp>

namespace granrheo::apps {

void add_export_lammps_command(CLI::App& app);

}  // namespace granrheo::apps
