#pragma once
// `granrheo bench-rigid`: collisions per second of the event-driven engine on an elastic
// hard-sphere gas (the benchmark of Smallenburg, Eur. Phys. J. E 45, 22 (2022)).
#include <CLI/CLI.hpp>

namespace granrheo::apps {

/// Registers the `bench-rigid` subcommand on the CLI.
void add_rigid_bench_command(CLI::App& app);

}  // namespace granrheo::apps
