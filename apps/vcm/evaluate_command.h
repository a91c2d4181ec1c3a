// apps/vcm/evaluate_command.h — `vcm evaluate ESTIMATE GROUNDTRUTH [--features FILE]
// [--distance D] [--keep-fraction F] [--json FILE]` (conventions.md): accuracy figures.
#pragma once

#include <CLI/CLI.hpp>

namespace vcm::cli {

/// Registers the `evaluate` subcommand on `app`; the returned function runs it after parsing and
/// returns the exit code (throws vcm::InputError / OutputError / std::invalid_argument otherwise).
std::function<int()> add_evaluate_command(CLI::App& app);

}  // namespace vcm::cli
