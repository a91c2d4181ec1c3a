// apps/vcm/estimate_command.cpp — the main job: read a cloud, vcm::estimate() it
// (include/vcm/pipeline/estimate.h), write one output row per input point (field names in
// docs/conventions.md). Under `mpirun -np K` (K > 1) the tiles are shared among the processes
// instead (mpi_estimate.h), with the same output.
#include "estimate_command.h"

#include "estimate_options.h"
#include "memory_budget.h"
#include "mpi_estimate.h"
#include "output_paths.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/estimate.h"

#include <chrono>
#include <cstdio>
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

// --tile-points as --max-memory (or the available memory) decides, once the point count is known.
void fit_memory(const EstimateSettings& settings, std::size_t point_count, EstimateOptions& options) {
  if (options.tile_points || !can_tile(options, settings.dimension)) return;
  const std::optional<std::uint64_t> budget =
      settings.max_memory.empty() ? std::nullopt : std::optional(parse_memory_size(settings.max_memory));
  const MemoryPlan plan = plan_memory(point_count, budget);
  if (!plan.report.empty()) std::fprintf(stderr, "[vcm] %s\n", plan.report.c_str());
  options.tile_points = plan.tile_points;
}

int run_estimate(const EstimateCommand& command, const MpiSession& session) {
  const EstimateSettings& settings = command.settings;
  if (session.size() > 1) return estimate_across_processes(session, command.input, command.output, settings);
  EstimateOptions options = library_options(settings);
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
