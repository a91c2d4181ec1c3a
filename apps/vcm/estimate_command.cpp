// apps/vcm/estimate_command.cpp — the main job: read a cloud, run the estimate pipeline
// (estimate_pipeline.h), write one output row per input point (field names in conventions.md).
#include "estimate_command.h"

#include "estimate_any_dimension.h"
#include "estimate_pipeline.h"
#include "output_paths.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"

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
  AnyDimensionSettings any;  //!< --method, --samples, --seed, --dimension (estimate_any_dimension.h)
};

int run_estimate(const EstimateCommand& command) {
  if (uses_any_dimension_path(command.any)) {
    if (command.settings.normals_only)
      throw std::invalid_argument("--normals-only applies to --method exact in 3D (the default), not to --method " +
                                  command.any.method + " --dimension " + std::to_string(command.any.dimension));
    return run_estimate_any_dimension(command.input, command.output, command.settings, command.any);
  }
  // Fail before the computation, not after it: the output must be .ply/.csv in a writable folder.
  check_cloud_output_path("--output", command.output);
  const auto start = std::chrono::steady_clock::now();
  const auto thread_limit = limit_threads(command.settings.threads);
  const PointCloud cloud = read_input_cloud(command.input);
  const EstimateOutput estimates = run_estimate_pipeline(command.settings, cloud.positions);
  write_point_cloud(command.output, estimates.columns, estimates.table, {.ascii = command.settings.ascii});
  std::fprintf(stderr, "[vcm] wrote %s (%.2f s total)\n", command.output.c_str(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

std::function<int()> add_estimate_command(CLI::App& app) {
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
  add_any_dimension_options(*estimate, command->any);
  return [command] { return run_estimate(*command); };
}

}  // namespace vcm::cli
