// apps/vcm/estimate_command.h — `vcm estimate INPUT -o OUTPUT [options]` (conventions.md).
#pragma once

#include "mpi_session.h"

#include <CLI/CLI.hpp>

namespace vcm::cli {

/// Registers the `estimate` subcommand on `app`; the returned function runs it after parsing, in
/// one process or, when the session has several, as one of them (mpi_estimate.h), and returns the
/// exit code (throws vcm::InputError / OutputError / std::invalid_argument otherwise).
std::function<int(const MpiSession&)> add_estimate_command(CLI::App& app);

}  // namespace vcm::cli
