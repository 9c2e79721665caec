#pragma once
// `granrheo accuracy SCENE --knob dt|stiffness|cell|strain|skin|cd_step [--values ...]`: what
// accuracy costs, one knob at a time (docs/accuracy.md).
#include <CLI/CLI.hpp>

namespace granrheo::apps {
void add_accuracy_command(CLI::App& app);
}  // namespace granrheo::apps
