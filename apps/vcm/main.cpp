// apps/vcm/main.cpp — the `vcm` command line: subcommand dispatch and exit codes
// (conventions.md: 0 success · 1 usage error · 2 unreadable or invalid input · 3 output cannot be
// written · 4 internal error; one line on stderr says what and where). Under `mpirun -np K`
// (docs/scale.md) only `estimate` runs, shared among the processes; the others are refused.
#include "estimate_command.h"
#include "evaluate_command.h"
#include "exit_codes.h"
#include "huge_pages.h"
#include "mpi_session.h"
#include "render_command.h"
#include "sample_command.h"
#include "segment_command.h"
#include "vcm/version.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

namespace {

// Under mpirun with K > 1 processes, what does not run shared: everything in a build without
// MPI (each process would run the whole command on the same files), and every command but
// estimate. Empty when the command may run.
std::string shared_run_refusal(const vcm::cli::MpiSession& session, const CLI::App& app) {
  if (session.size() <= 1) return {};
  const std::string command = app.get_subcommands().empty() ? "" : app.get_subcommands().front()->get_name();
  if (!session.connected())
    return "this vcm is built without MPI (vcm --version: MPI: no), so each of the " + std::to_string(session.size()) +
           " processes would run the whole command: run it without mpirun, or build vcm with libopenmpi-dev "
           "(docs/scale.md)";
  if (command != "estimate")
    return "under mpirun only vcm estimate runs across processes: run vcm " + command + " without mpirun (docs/scale.md)";
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  vcm::cli::run_with_huge_pages(argv);  // first: a re-execution starts the process over
  // MPI_Init only under an MPI launcher (mpi_session.h), MPI_Finalize when main returns. One
  // process of the job, rank 0, prints the messages.
  const vcm::cli::MpiSession session;
  const bool speaks = session.rank() == 0;
  CLI::App app{"vcm: normals, curvature and sharp features of point clouds with the Voronoi covariance measure"};
  app.set_version_flag("--version", vcm::build_description(vcm::cli::mpi_description()),
                       "Print the version and the build (SIMD width, MPI, libraries) and exit");
  app.require_subcommand(1);
  const auto run_estimate = vcm::cli::add_estimate_command(app);
  const auto run_sample = vcm::cli::add_sample_command(app);
  const auto run_evaluate = vcm::cli::add_evaluate_command(app);
  const auto run_segment = vcm::cli::add_segment_command(app);
  const auto run_render = vcm::cli::add_render_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return speaks ? app.exit(error) : 0;  // --help, --version
    if (speaks) {
      std::fprintf(stderr, "vcm: %s\n", error.what());
      std::fprintf(stderr, "Run 'vcm --help' or 'vcm <command> --help'.\n");
    }
    return 1;
  }
  if (const std::string refusal = shared_run_refusal(session, app); !refusal.empty()) {
    if (speaks) std::fprintf(stderr, "vcm: %s\n", refusal.c_str());
    return 1;
  }
  const vcm::cli::Outcome outcome = vcm::cli::outcome_of([&] {
    if (app.got_subcommand("estimate")) return run_estimate(session);
    if (app.got_subcommand("sample")) return run_sample();
    if (app.got_subcommand("evaluate")) return run_evaluate();
    if (app.got_subcommand("segment")) return run_segment();
    if (app.got_subcommand("render")) return run_render();
    return 1;
  });
  if (!outcome.message.empty()) std::fprintf(stderr, "vcm: %s\n", outcome.message.c_str());
  // A shared run reports its failures itself, every rank with the same code; an exception that
  // reaches here left the ranks out of step, where only MPI_Abort ends them all.
  if (session.size() > 1 && !outcome.message.empty()) session.abort(outcome.exit_code);
  return outcome.exit_code;
}
