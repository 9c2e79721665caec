#pragma once
#include <CLI/CLI.hpp>

namespace granrheo::apps {
/// `granrheo figure figN --preset smoke|quick|paper [--out DIR] [--jobs N]`.
void add_figure_command(CLI::App& app);
}  // namespace granrheo::apps
