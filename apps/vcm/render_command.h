// apps/vcm/render_command.h — `vcm render CLOUD -o OUT.png [--color FIELD] [options]`: a headless
// picture of a cloud (vcm::render, include/vcm/render/render.h; docs/render.md).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace vcm::cli {

/// Registers the `render` subcommand on `app`; the returned function runs it after parsing and
/// returns the exit code (throws vcm::InputError / OutputError / std::invalid_argument).
std::function<int()> add_render_command(CLI::App& app);

}  // namespace vcm::cli
