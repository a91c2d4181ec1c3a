// apps/vcm/sample_command.h — `vcm sample SHAPE -n N [--noise SIGMA] [--seed S] -o OUTPUT`
// (conventions.md): test clouds with per-point ground truth (docs/ground_truth.md).
#pragma once

#include <CLI/CLI.hpp>

namespace vcm::cli {

/// Registers the `sample` subcommand on `app`; the returned function runs it after parsing and
/// returns the exit code (throws vcm::InputError / OutputError / std::invalid_argument otherwise).
std::function<int()> add_sample_command(CLI::App& app);

}  // namespace vcm::cli
