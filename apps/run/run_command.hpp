#pragma once
// `granrheo run SCENE.toml [--set key=value ...]`: one shear-cell run, its summary and its
// HDF5 result file.
#include <CLI/CLI.hpp>

namespace granrheo::apps {

void add_run_command(CLI::App& app);

}  // namespace granrheo::apps
