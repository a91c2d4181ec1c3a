// apps/vcm/segment_command.cpp — §8 in one call, vcm::segment() (include/vcm/pipeline/
// segment_cloud.h): the estimates, the Rips graph, the geodesic distance g to the feature points
// and persistence-based clustering of g; one output row per input point: the estimate fields,
// geodesic_distance and label.
#include "segment_command.h"

#include "diagram_png.h"
#include "estimate_options.h"
#include "output_paths.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/segment_cloud.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

namespace vcm::cli {
namespace {

struct SegmentCommand {
  std::string input, output, diagram, diagram_plot;
  EstimateSettings settings;
  double rips_radius = 0.0;  // 0 = r
  int knn_graph = 0;         // k > 0: the k-nearest-neighbour graph instead of Rips
  double persistence = -1.0;  // < 0: from the largest gap of the diagram
  double distance_cap = 0.0;  // 0 = 5r; inf = no cap
  int min_size = 0;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The diagram as CSV, one row per peak in order of birth: the peak's row in the input and
// position, birth and death of g (death -inf: the oldest of its connected component), prominence
// (inf for those) and the label of the segment the peak ended in.
void write_diagram(const std::string& path, const Points& points, const Segmentation& segmentation) {
  const PersistenceDiagram& diagram = segmentation.diagram;
  const std::vector<OutputColumn> columns{{"peak", true}, {"x"}, {"y"}, {"z"}, {"birth"}, {"death"}, {"prominence"}, {"label", true}};
  Eigen::MatrixXd table(diagram.peaks.size(), static_cast<Eigen::Index>(columns.size()));
  const Eigen::VectorXd prominences = diagram.prominences();
  for (Eigen::Index n = 0; n < diagram.peaks.size(); ++n) {
    const int peak = diagram.peaks[n];
    table.row(n) << peak, points(peak, 0), points(peak, 1), points(peak, 2), diagram.births[n], diagram.deaths[n],
        prominences[n], segmentation.labels[peak];
  }
  write_point_cloud(path, columns, table);
}

int run_segment(const SegmentCommand& command) {
  // Fail before the computation, not after it.
  check_cloud_output_path("--output", command.output);
  if (!command.diagram.empty()) {
    if (lower_extension(command.diagram) != ".csv")
      throw std::invalid_argument("--diagram: '" + command.diagram + "' must end in .csv");
    check_output_folder(command.diagram);
  }
  if (!command.diagram_plot.empty()) {
    if (lower_extension(command.diagram_plot) != ".png")
      throw std::invalid_argument("--diagram-plot: '" + command.diagram_plot + "' must end in .png");
    check_output_folder(command.diagram_plot);
  }
  const auto start = std::chrono::steady_clock::now();
  const auto thread_limit = limit_threads(command.settings.threads);
  const PointCloud cloud = read_input_cloud(command.input);
  const Points& points = cloud.positions;
  PatchOptions patch_options;
  patch_options.min_size = command.min_size;
  if (command.rips_radius > 0.0) patch_options.rips_radius = command.rips_radius;
  if (command.knn_graph > 0) patch_options.knn_graph = command.knn_graph;
  if (command.persistence >= 0.0) patch_options.persistence = command.persistence;
  if (command.distance_cap > 0.0) patch_options.distance_cap = command.distance_cap;
  const SegmentedCloud segmented = segment(points, library_options(command.settings), patch_options);
  const Segmentation& segmentation = segmented.segmentation;
  std::printf("segments K = %d, persistence threshold tau = %.6g (%s)\n", segmentation.cluster_count,
              segmentation.persistence_threshold, command.persistence >= 0.0 ? "given" : "largest gap of the diagram");
  std::fflush(stdout);

  // The estimate columns, then geodesic_distance and label (conventions.md).
  write_point_cloud(command.output, segment_columns(segmented), segment_table(points, segmented),
                    {.ascii = command.settings.ascii});
  if (!command.diagram.empty()) {
    write_diagram(command.diagram, points, segmentation);
    std::fprintf(stderr, "[vcm] wrote the persistence diagram to %s (plot: scripts/plot_persistence_diagram.py)\n",
                 command.diagram.c_str());
  }
  if (!command.diagram_plot.empty()) {
    write_diagram_png(command.diagram_plot, segmentation.diagram.births, segmentation.diagram.deaths,
                      segmentation.persistence_threshold);
    std::fprintf(stderr, "[vcm] wrote the diagram plot to %s (x: birth, y: death; blue: death = birth - tau)\n",
                 command.diagram_plot.c_str());
  }
  std::fprintf(stderr, "[vcm] wrote %s (%.2f s total)\n", command.output.c_str(), seconds_since(start));
  return 0;
}

}  // namespace

std::function<int()> add_segment_command(CLI::App& app) {
  auto command = std::make_shared<SegmentCommand>();
  CLI::App* segment = app.add_subcommand("segment", "Estimates plus a segmentation into smooth patches (paper §8)");
  add_input_output_options(*segment, command->input, command->output);
  add_estimate_options(*segment, command->settings);
  CLI::Option* rips = segment->add_option("--rips-radius", command->rips_radius,
                                          "Rips graph parameter mu: edges between points closer than mu (default: r, at most the radius holding ~50 points)")
                          ->check(CLI::PositiveNumber);
  segment->add_option("--knn-graph", command->knn_graph,
                      "Use the symmetric K-nearest-neighbour graph instead of the Rips graph")
      ->check(CLI::Range(1, 100000))->excludes(rips);
  segment->add_option("--persistence", command->persistence,
                      "Persistence threshold tau: a patch survives when its prominence in g exceeds tau "
                      "(default: from the largest gap of the diagram)")
      ->check(CLI::NonNegativeNumber);
  segment->add_option("--distance-cap", command->distance_cap,
                      "Cluster min(g, SIGMA): patches joined by a path farther than SIGMA from every feature merge "
                      "(default: 5 r; inf: plain g as in the paper)")
      ->check(CLI::Validator(
          [](std::string& text) {
            const double value = std::strtod(text.c_str(), nullptr);
            return value > 0.0 ? std::string() : "must be > 0 or inf, got " + text;
          },
          "POSITIVE or inf"));
  segment->add_option("--min-size", command->min_size,
                      "Merge segments of fewer points into the neighbour they share most edges with (default: 0, off)")
      ->check(CLI::NonNegativeNumber);
  segment->add_option("--diagram", command->diagram,
                      "Write the persistence diagram (peak x y z birth death prominence label) to this .csv");
  segment->add_option("--diagram-plot", command->diagram_plot,
                      "Draw the persistence diagram as a .png (x: birth, y: death, the line death = birth - tau)");
  return [command] { return run_segment(*command); };
}

}  // namespace vcm::cli
