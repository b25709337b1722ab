#pragma once
// The `lao` commands: info, compute, render, presets, phantom, convert, compare, as CLI11 subcommands.
#include <CLI/CLI.hpp>

namespace lao::cli {
// Declares each command, its options and their checks on `app`; a parsed command runs from its callback and
// reports errors as lao::Error (main() prints them; lao::EnvironmentError exits 2).
void addCommands(CLI::App& app);
} // namespace lao::cli
