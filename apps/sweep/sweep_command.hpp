#pragma once
#include <CLI/CLI.hpp>

namespace granrheo::apps {
/// `granrheo sweep SWEEP.toml [--jobs N] [--shard K/N] [--out DIR] [--estimate]`.
void add_sweep_command(CLI::App& app);
}  // namespace granrheo::apps
