// apps/vcm/main.cpp — the `vcm` command line: subcommand dispatch and exit codes
// (conventions.md: 0 success · 1 usage error · 2 unreadable or invalid input · 3 output cannot be
// written · 4 internal error; one line on stderr says what and where).
#include "estimate_command.h"
#include "evaluate_command.h"
#include "huge_pages.h"
#include "render_command.h"
#include "sample_command.h"
#include "segment_command.h"
#include "vcm/errors.h"
#include "vcm/version.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <stdexcept>

int main(int argc, char** argv) {
  vcm::cli::run_with_huge_pages(argv);  // first: a re-execution starts the process over
  CLI::App app{"vcm: normals, curvature and sharp features of point clouds with the Voronoi covariance measure"};
  app.set_version_flag("--version", vcm::build_description(), "Print the version and the build (SIMD width, MPI, libraries) and exit");
  app.require_subcommand(1);
  const auto run_estimate = vcm::cli::add_estimate_command(app);
  const auto run_sample = vcm::cli::add_sample_command(app);
  const auto run_evaluate = vcm::cli::add_evaluate_command(app);
  const auto run_segment = vcm::cli::add_segment_command(app);
  const auto run_render = vcm::cli::add_render_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help
    std::fprintf(stderr, "vcm: %s\n", error.what());
    std::fprintf(stderr, "Run 'vcm --help' or 'vcm <command> --help'.\n");
    return 1;
  }
  try {
    if (app.got_subcommand("estimate")) return run_estimate();
    if (app.got_subcommand("sample")) return run_sample();
    if (app.got_subcommand("evaluate")) return run_evaluate();
    if (app.got_subcommand("segment")) return run_segment();
    if (app.got_subcommand("render")) return run_render();
    return 1;
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "vcm: %s\n", error.what());
    return 1;
  } catch (const vcm::InputError& error) {
    std::fprintf(stderr, "vcm: %s\n", error.what());
    return 2;
  } catch (const vcm::OutputError& error) {
    std::fprintf(stderr, "vcm: %s\n", error.what());
    return 3;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "vcm: internal error: %s\n", error.what());
    return 4;
  }
}
