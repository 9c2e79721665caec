#pragma once
// `granrheo bench`: throughput of the soft-sphere engine on a dense periodic packing.
#include <CLI/CLI.hpp>

namespace granrheo::apps {

/// Registers the `bench` subcommand on the CLI.
void add_bench_command(CLI::App& app);

}  // namespace granrheo::apps
