// apps/vcm/segment_command.h — `vcm segment INPUT -o OUTPUT [options]` (conventions.md, paper §8).
#pragma once

#include <CLI/CLI.hpp>

namespace vcm::cli {

/// Registers the `segment` subcommand on `app` (every `estimate` option plus --rips-radius,
/// --knn-graph, --persistence, --min-size, --diagram); the returned function runs it after
/// parsing and returns the exit code (throws vcm::InputError / OutputError / std::invalid_argument).
std::function<int()> add_segment_command(CLI::App& app);

}  // namespace vcm::cli
