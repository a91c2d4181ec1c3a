// apps/vcm/estimate_command.h — `vcm estimate INPUT -o OUTPUT [options]` (conventions.md).
#pragma once

#include <CLI/CLI.hpp>

namespace vcm::cli {

/// Registers the `estimate` subcommand on `app`; the returned function runs it after parsing and
/// returns the exit code (throws vcm::InputError / OutputError / std::invalid_argument otherwise).
std::function<int()> add_estimate_command(CLI::App& app);

}  // namespace vcm::cli
