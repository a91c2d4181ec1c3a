// apps/vcm/estimate_command.cpp — the main job: read a cloud, vcm::estimate() it
// (include/vcm/pipeline/estimate.h), write one output row per input point (field names in
// docs/conventions.md). Under `mpirun -np K` (K > 1) the tiles are shared among the processes
// instead (mpi_estimate.h), with the same output.
#include "estimate_command.h"

#include "estimate_options.h"
#include "interrupt_handler.h"
#include "memory_budget.h"
#include "mpi_estimate.h"
#include "output_paths.h"
#include "vcm/errors.h"
#include "vcm/io/read_point_chunks.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/estimate.h"
#include "vcm/pipeline/estimate_file.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace vcm::cli {
namespace {

struct EstimateCommand {
  std::string input, output;
  EstimateSettings settings;
};

// Whether the options let the pipeline run in tiles (tiles.h: the exact method in 3D, no δ-VCM).
bool can_tile(const EstimateOptions& options, int dimension) {
  return dimension == 3 && options.method == VcmMethod::Exact && !options.robust_neighbors;
}

std::optional<std::uint64_t> memory_budget(const EstimateSettings& settings) {
  return settings.max_memory.empty() ? std::nullopt : std::optional(parse_memory_size(settings.max_memory));
}

// --tile-points as --max-memory (or the available memory) decides, once the point count is known.
void fit_memory(const EstimateSettings& settings, std::size_t point_count, EstimateOptions& options) {
  if (options.tile_points || !can_tile(options, settings.dimension)) return;
  const MemoryPlan plan = plan_memory(point_count, memory_budget(settings), false);
  if (!plan.report.empty()) std::fprintf(stderr, "[vcm] %s\n", plan.report.c_str());
  options.tile_points = plan.tile_points;
}

// The worst bytes a run in memory takes per byte of input: 1,530 per point (memory_budget.h) over
// the smallest record that holds one, a 6-byte XYZ line ("0 0 0\n").
constexpr double kMostMemoryPerInputByte = 1530.0 / 6.0;

// The out-of-core plan, when the cloud is streamed: --out-of-core, or a budget that neither the
// whole cloud nor tiles in memory fit. Empty: in memory (fit_memory decides the tiles). A file
// whose worst case fits is not even counted.
std::optional<MemoryPlan> streaming_plan(const EstimateSettings& settings, const std::string& input,
                                         const EstimateOptions& options) {
  if (settings.dimension != 3 || !can_tile(options, settings.dimension)) return std::nullopt;
  const std::optional<std::uint64_t> budget = memory_budget(settings);
  if (!settings.out_of_core) {
    if (settings.tile_points > 0) return std::nullopt;
    std::error_code unknown;
    const auto bytes = std::filesystem::file_size(input, unknown);
    const std::optional<std::uint64_t> limit = budget ? budget : available_memory();
    if (unknown || !limit || static_cast<double>(bytes) * kMostMemoryPerInputByte <= 0.9 * static_cast<double>(*limit))
      return std::nullopt;
  }
  const std::optional<std::uint64_t> count = streamed_point_count(input);
  if (!count) {
    if (settings.out_of_core)
      throw std::invalid_argument("--out-of-core reads PLY (binary: without list properties before or in the vertices), LAS, XYZ/TXT, CSV and binary PCD; " +
                                  input + " is read whole: convert it first, e.g. vcm estimate on a .ply copy");
    return std::nullopt;
  }
  MemoryPlan plan = settings.out_of_core ? plan_out_of_core(*count, budget) : plan_memory(*count, budget, true);
  if (plan.mode != MemoryPlan::Mode::OutOfCore) return std::nullopt;
  if (settings.tile_points > 0) {
    plan.tile_points = settings.tile_points;
    plan.report = "memory: out of core (--out-of-core), tiles of at most " + std::to_string(settings.tile_points) +
                  " points (--tile-points), chunks of " + std::to_string(plan.chunk_points);
  }
  return plan;
}

int run_out_of_core(const EstimateCommand& command, const MemoryPlan& plan, EstimateOptions options,
                    std::chrono::steady_clock::time_point start) {
  const EstimateSettings& settings = command.settings;
  std::fprintf(stderr, "[vcm] %s\n", plan.report.c_str());
  options.tile_points = plan.tile_points;
  (void)estimate_file(command.input, command.output, options, file_estimate_options(settings, plan));
  std::fprintf(stderr, "[vcm] wrote %s (%.2f s total)\n", command.output.c_str(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

int run_estimate(const EstimateCommand& command, const MpiSession& session) {
  const EstimateSettings& settings = command.settings;
  if (session.size() > 1) {
    if (!settings.temp_dir.empty() && !settings.out_of_core && settings.max_memory.empty())
      throw std::invalid_argument("--temp-dir under mpirun needs --out-of-core or --max-memory (without them each process "
                                  "holds the whole cloud in memory, docs/scale.md)");
    return estimate_across_processes(session, command.input, command.output, settings);
  }
  EstimateOptions options = library_options(settings);
  const InterruptHandler interrupts;  // Ctrl-C: exit 130, nothing left behind (interrupt_handler.h)
  options.progress = stop_when_interrupted(std::move(options.progress));
  if (settings.out_of_core && !can_tile(options, settings.dimension))
    throw std::invalid_argument("--out-of-core is available with --method exact in 3D, without --robust");
  if (!settings.max_memory.empty()) {
    (void)parse_memory_size(settings.max_memory);  // a bad size is a usage error before the reading
    if (!can_tile(options, settings.dimension))
      throw std::invalid_argument("--max-memory is available with --method exact in 3D, without --robust");
  }
  // Fail before the computation, not after it: options that do not apply (usage, as CLI11's own
  // checks), then an output that is not .ply/.csv/.pcd in a writable folder.
  validate(options, settings.dimension);
  check_cloud_output_path("--output", command.output);
  const auto start = std::chrono::steady_clock::now();
  const auto thread_limit = limit_threads(settings.threads);
  if (const std::optional<MemoryPlan> plan = streaming_plan(settings, command.input, options))
    return run_out_of_core(command, *plan, options, start);
  Eigen::MatrixXd table;
  std::vector<OutputColumn> columns;
  if (settings.dimension == 3) {
    const PointCloud cloud = read_input_cloud(command.input);
    fit_memory(settings, static_cast<std::size_t>(cloud.positions.rows()), options);
    Estimates estimates = estimate(cloud.positions, options);
    columns = estimate_columns(estimates);
    table = estimate_table(cloud.positions, std::move(estimates));
  } else {
    const PointsNd points = read_input_coordinates(command.input, settings.dimension);
    const Estimates estimates = estimate(points, options);
    columns = estimate_columns(estimates);
    table = estimate_table(points, estimates);
  }
  write_point_cloud(command.output, columns, table, {.ascii = settings.ascii});
  std::fprintf(stderr, "[vcm] wrote %s (%.2f s total)\n", command.output.c_str(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

std::function<int(const MpiSession&)> add_estimate_command(CLI::App& app) {
  auto command = std::make_shared<EstimateCommand>();
  CLI::App* estimate = app.add_subcommand("estimate", "Normals, curvatures, sharp edges and corners of every point (paper §2–§7)");
  add_input_output_options(*estimate, command->input, command->output);
  add_estimate_options(*estimate, command->settings);
  // Only here: `vcm segment` needs the features. The feature options have nothing to set then.
  CLI::Option* normals_only = estimate->add_flag(
      "--normals-only", command->settings.normals_only,
      "Stop after the eigen-analysis and the normals' fit: write x y z nx ny nz l1 l2 l3 edge_score only (no curvatures, "
      "edges, corners, borders; edge points keep the fit's normal)");
  for (const char* feature_option : {"--threshold", "--min-angle", "--edges-only"})
    normals_only->excludes(estimate->get_option(feature_option));
  add_any_dimension_options(*estimate, command->settings);
  add_tile_options(*estimate, command->settings);
  return [command](const MpiSession& session) { return run_estimate(*command, session); };
}

}  // namespace vcm::cli
