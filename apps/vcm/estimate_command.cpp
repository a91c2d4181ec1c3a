// apps/vcm/estimate_command.cpp — the main job: points → V(p) → convolution → eigen-analysis →
// curvatures and features → one output row per input point (field names in conventions.md).
#include "estimate_command.h"

#include "output_paths.h"
#include "progress.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/errors.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/curvature.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/estimate/features.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

namespace vcm::cli {
namespace {

struct EstimateSettings {
  std::string input, output;
  double offset_radius = 0.0;       // 0 = derive
  double convolution_radius = 0.0;  // 0 = derive
  std::string kernel = "ball";
  int neighbor_count = 50;
  int threads = 0;
  double threshold = 0.0;    // 0 = from min_angle
  double min_angle = 30.0;   // degrees; the default T = threshold_for_angle(30°)
  bool edges_only = false;
  bool raw_vcm = false;
  bool ascii = false;
};

// CLI11's PositiveNumber prints the whole double range; say it plainly instead.
const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      double value = 0.0;
      try {
        value = std::stod(text);
      } catch (const std::exception&) {
        return "must be a positive number, got '" + text + "'";
      }
      return value > 0.0 && std::isfinite(value) ? "" : "must be a positive number, got " + text;
    },
    "POSITIVE");

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_estimate(const EstimateSettings& settings) {
  // Fail before the computation, not after it: the output must be .ply/.csv in a writable folder.
  check_cloud_output_path("--output", settings.output);
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<tbb::global_control> thread_limit;
  if (settings.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(settings.threads));

  const PointCloud cloud = read_point_cloud(settings.input);
  const Points& points = cloud.positions;
  std::fprintf(stderr, "[vcm] read %lld points from %s (%.2f s)\n", static_cast<long long>(points.rows()),
               settings.input.c_str(), seconds_since(start));

  double r = settings.convolution_radius, R = settings.offset_radius;
  if (r <= 0.0 || R <= 0.0) {
    const SuggestedRadii suggested = suggest_radii(points);
    if (r <= 0.0) {
      r = suggested.convolution_radius;
      std::fprintf(stderr, "[vcm] convolution radius r = %.6g (derived: B(p,r) holds ~50 points)\n", r);
    }
    if (R <= 0.0) {
      R = 10.0 * r;
      std::fprintf(stderr, "[vcm] offset radius R = %.6g (derived: 10 r)\n", R);
    }
  }
  const Kernel kernel = settings.kernel == "hat" ? Kernel::Hat : settings.kernel == "knn" ? Kernel::Knn : Kernel::Ball;
  std::fprintf(stderr, "[vcm] R = %.6g, r = %.6g, kernel = %s%s\n", R, r, settings.kernel.c_str(),
               kernel == Kernel::Knn ? (", k = " + std::to_string(settings.neighbor_count)).c_str() : "");

  const CovarianceList vcm = compute_vcm(points, R, {.threads = settings.threads, .progress = progress_printer("voronoi cells")});
  std::fprintf(stderr, "[vcm] voronoi covariance done (%.2f s)\n", seconds_since(start));
  const CovarianceList convolved = convolve(points, vcm, r,
                                            {.kernel = kernel,
                                             .neighbor_count = settings.neighbor_count,
                                             .threads = settings.threads,
                                             .progress = progress_printer("convolution")});
  const Analysis analysis = analyze(points, convolved, {.threads = settings.threads});
  std::fprintf(stderr, "[vcm] convolution and eigen-analysis done (%.2f s)\n", seconds_since(start));

  // §7.2.1: T from the smallest external angle to detect, unless given.
  const double threshold =
      settings.threshold > 0.0 ? settings.threshold : threshold_for_angle(settings.min_angle * std::numbers::pi / 180.0);
  const FeatureOptions feature_options{.threshold = threshold,
                                       .edges_only = settings.edges_only,
                                       .kernel = kernel,
                                       .neighbor_count = settings.neighbor_count,
                                       .threads = settings.threads};
  const double corner_threshold = corner_threshold_for_angle(angle_for_threshold(threshold));
  if (settings.threshold > 0.0)
    std::fprintf(stderr, "[vcm] threshold T = %.6g (creases of external angle >= %.4g deg), corner threshold %.6g%s\n",
                 threshold, angle_for_threshold(threshold) * 180.0 / std::numbers::pi, corner_threshold,
                 settings.edges_only ? ", edges only" : "");
  else
    std::fprintf(stderr, "[vcm] threshold T = %.6g (from --min-angle %.4g deg), corner threshold %.6g%s\n", threshold,
                 settings.min_angle, corner_threshold, settings.edges_only ? ", edges only" : "");
  const Curvature curvatures =
      curvature(points, vcm, analysis, r, {.kernel = kernel, .neighbor_count = settings.neighbor_count, .threads = settings.threads});
  const Features feature_flags = features(points, vcm, analysis, r, feature_options);
  std::fprintf(stderr, "[vcm] curvatures and features done (%.2f s): %lld edge, %lld corner, %lld boundary points\n",
               seconds_since(start), static_cast<long long>(feature_flags.edge.sum()),
               static_cast<long long>(feature_flags.corner.sum()), static_cast<long long>(feature_flags.boundary.sum()));

  // Core fields, then curvatures and features (conventions.md), then the optional raw V(p).
  std::vector<OutputColumn> columns;
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "l1", "l2", "l3", "edge_score", "k1", "k2", "d1x", "d1y",
                           "d1z", "d2x", "d2y", "d2z", "mean_abs_curvature"})
    columns.push_back({name});
  columns.push_back({"edge", true});
  for (const char* name : {"ex", "ey", "ez"}) columns.push_back({name});
  columns.push_back({"corner", true});
  columns.push_back({"boundary", true});
  const Eigen::Index raw_column = static_cast<Eigen::Index>(columns.size());
  if (settings.raw_vcm)
    for (const char* name : {"vxx", "vxy", "vxz", "vyy", "vyz", "vzz"}) columns.push_back({name});
  Eigen::MatrixXd table(points.rows(), static_cast<Eigen::Index>(columns.size()));
  table.leftCols(3) = points;
  table.middleCols(3, 3) = analysis.normals;
  table.middleCols(6, 3) = analysis.eigenvalues;
  table.col(9) = analysis.edge_scores;
  table.col(10) = curvatures.k1;
  table.col(11) = curvatures.k2;
  table.middleCols(12, 3) = curvatures.d1;
  table.middleCols(15, 3) = curvatures.d2;
  table.col(18) = curvatures.mean_abs_curvature;
  table.col(19) = feature_flags.edge.cast<double>();
  table.middleCols(20, 3) = feature_flags.edge_directions;
  table.col(23) = feature_flags.corner.cast<double>();
  table.col(24) = feature_flags.boundary.cast<double>();
  if (settings.raw_vcm) {
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Covariance& v = vcm[static_cast<std::size_t>(i)];
      table.row(i).segment(raw_column, 6) << v(0, 0), v(0, 1), v(0, 2), v(1, 1), v(1, 2), v(2, 2);
    }
  }
  write_point_cloud(settings.output, columns, table, {.ascii = settings.ascii});
  std::fprintf(stderr, "[vcm] wrote %s (%.2f s total)\n", settings.output.c_str(), seconds_since(start));
  return 0;
}

}  // namespace

std::function<int()> add_estimate_command(CLI::App& app) {
  auto settings = std::make_shared<EstimateSettings>();
  CLI::App* command = app.add_subcommand("estimate", "Normals, curvatures, sharp edges and corners of every point (paper §2–§7)");
  command->add_option("input", settings->input, "Input cloud: .ply, .xyz/.txt, .csv (header), .off")->required();
  command->add_option("-o,--output", settings->output, "Output file: .ply (binary unless --ascii) or .csv")->required();
  command->add_option("-R,--offset-radius", settings->offset_radius,
                      "Offset radius R of eq. 2.1 (default: 10 r)")->check(kPositive);
  command->add_option("-r,--convolution-radius", settings->convolution_radius,
                      "Convolution radius r of eq. 2.2 (default: B(p,r) holds ~50 points)")->check(kPositive);
  command->add_option("--kernel", settings->kernel, "Convolution kernel: ball (eq. 2.2), hat (1-|x-p|/r), knn")
      ->check(CLI::IsMember({"ball", "hat", "knn"}))->capture_default_str();
  command->add_option("-k,--k", settings->neighbor_count, "Neighbours summed by --kernel knn")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  command->add_option("-j,--threads", settings->threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  char threshold_help[160];
  std::snprintf(threshold_help, sizeof threshold_help, "Edge threshold T on l2/(l1+l2+l3) (default: from --min-angle, %.4g at %g deg)",
                threshold_for_angle(settings->min_angle * std::numbers::pi / 180.0), settings->min_angle);
  CLI::Option* threshold = command->add_option("-T,--threshold", settings->threshold, threshold_help)->check(kPositive);
  command->add_option("--min-angle", settings->min_angle,
                      "Smallest external crease angle to detect, degrees; T = (a - sin a)/(2a)")
      ->check(CLI::Range(1e-6, 180.0))->capture_default_str()->excludes(threshold);
  command->add_flag("--edges-only", settings->edges_only,
                    "Sharp edges only: also require l2/l3 >= " + std::to_string(static_cast<int>(FeatureOptions{}.edge_ratio)) +
                        ", leaving corners out (default: off)");
  command->add_flag("--raw-vcm", settings->raw_vcm, "Also write the unconvolved V(p) as vxx vxy vxz vyy vyz vzz");
  command->add_flag("--ascii", settings->ascii, "Write ASCII PLY instead of binary");
  return [settings] { return run_estimate(*settings); };
}

}  // namespace vcm::cli
