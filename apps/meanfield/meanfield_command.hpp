#pragma once
// `granrheo meanfield pressure|volume|onset|fit`: the mean-field model of seed paper Sec. V.
#include <CLI/CLI.hpp>

namespace granrheo::apps {

/// Registers the `meanfield` subcommand and its four subcommands on the CLI.
void add_meanfield_command(CLI::App& app);

}  // namespace granrheo::apps
