// apps/vcm/estimate_any_dimension.cpp — see estimate_any_dimension.h.
#include "estimate_any_dimension.h"

#include "output_paths.h"
#include "progress.h"
#include "vcm/covariance/convolve.h"
#include "vcm/errors.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/curvature.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/estimate/features.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/montecarlo/analyze_nd.h"
#include "vcm/montecarlo/convolve_nd.h"
#include "vcm/montecarlo/kd_tree_nd.h"
#include "vcm/montecarlo/monte_carlo_vcm.h"
#include "vcm/montecarlo/ray_vcm.h"
#include "vcm/planar/planar_estimate.h"
#include "vcm/planar/planar_vcm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace vcm::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A CSV with a header row, the columns named x0..x{D−1} (or x, y[, z] for D ≤ 3) in any order.
PointsNd read_csv_columns(const std::string& path, int dimension) {
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot be opened");
  std::string line;
  if (!std::getline(file, line)) throw InputError(path + ": empty file, a header row is needed");
  std::vector<std::string> header;
  {
    std::stringstream stream(line);
    std::string name;
    while (std::getline(stream, name, ',')) {
      name.erase(std::remove_if(name.begin(), name.end(), [](unsigned char c) { return std::isspace(c) || c == '"'; }), name.end());
      header.push_back(name);
    }
  }
  std::vector<int> source(static_cast<std::size_t>(dimension), -1);
  const char* letters[3] = {"x", "y", "z"};
  for (int k = 0; k < dimension; ++k)
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == "x" + std::to_string(k) || (dimension <= 3 && header[c] == letters[k])) source[static_cast<std::size_t>(k)] = static_cast<int>(c);
  for (int k = 0; k < dimension; ++k)
    if (source[static_cast<std::size_t>(k)] < 0)
      throw InputError(path + ":1: no column x" + std::to_string(k) + " (a CSV header with x0..x" + std::to_string(dimension - 1) + " is needed)");
  std::vector<double> values;
  Eigen::Index rows = 0;
  for (int line_number = 2; std::getline(file, line); ++line_number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    for (int k = 0; k < dimension; ++k) {
      const auto column = static_cast<std::size_t>(source[static_cast<std::size_t>(k)]);
      if (column >= fields.size()) throw InputError(path + ":" + std::to_string(line_number) + ": too few fields");
      char* end = nullptr;
      const double value = std::strtod(fields[column].c_str(), &end);
      const std::string rest(end);
      if (end == fields[column].c_str() || rest.find_first_not_of(" \t\r") != std::string::npos || !std::isfinite(value))
        throw InputError(path + ":" + std::to_string(line_number) + ": not a finite number: '" + fields[column] + "'");
      values.push_back(value);
    }
    ++rows;
  }
  PointsNd points(rows, dimension);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int k = 0; k < dimension; ++k) points(i, k) = values[static_cast<std::size_t>(i * dimension + k)];
  return points;
}

bool has_csv_extension(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
}

// The first D coordinates: CSV by column name; other formats (D ≤ 3) through read_point_cloud.
PointsNd read_points(const std::string& path, int dimension) {
  if (has_csv_extension(path)) return read_csv_columns(path, dimension);
  if (dimension > 3) throw std::invalid_argument("--dimension " + std::to_string(dimension) + " needs a .csv input with columns x0..x" + std::to_string(dimension - 1));
  const PointCloud cloud = read_point_cloud(path);
  return PointsNd(cloud.positions.leftCols(dimension));
}

// r: the median distance to the 50th nearest sample over up to 1000 evenly spaced points (as
// suggest_radii does in 3D), so that B(p,r) holds about 50 points.
double suggested_convolution_radius(const PointsNd& points) {
  const KdTreeNd tree(points);
  const Eigen::Index step = std::max<Eigen::Index>(1, points.rows() / 1000);
  std::vector<double> distances;
  std::vector<Neighbor> neighbors;
  for (Eigen::Index i = 0; i < points.rows(); i += step) {
    const Eigen::VectorXd query = points.row(i).transpose();
    tree.nearest(query.data(), 51, neighbors);  // the point itself and 50 others
    distances.push_back(std::sqrt(neighbors.back().squared_distance));
  }
  std::nth_element(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2), distances.end());
  return distances[distances.size() / 2];
}

CovarianceListNd monte_carlo_estimate(const PointsNd& points, double offset_radius, const EstimateSettings& settings,
                                      const AnyDimensionSettings& any) {
  if (any.method == "monte-carlo-paper") {
    const MonteCarloVcmOptions options{.sample_count = any.samples, .seed = any.seed, .threads = settings.threads,
                                       .progress = progress_printer("monte-carlo")};
    const MonteCarloVcm result = monte_carlo_vcm(points, offset_radius, options);
    std::fprintf(stderr, "[vcm] Fig. 3 Monte-Carlo: N = %lld steps, seed %llu, estimated offset volume %.6g\n",
                 static_cast<long long>(any.samples > 0 ? any.samples : 1000 * points.rows()),
                 static_cast<unsigned long long>(any.seed), result.offset_volume);
    return result.vcm;
  }
  const RayVcmOptions options{.direction_count = any.samples > 0 ? static_cast<int>(any.samples) : RayVcmOptions{}.direction_count,
                              .seed = any.seed, .threads = settings.threads, .progress = progress_printer("rays")};
  std::fprintf(stderr, "[vcm] ray Monte-Carlo: %d certified rays and %d control-variate rays per point, seed %llu\n",
               options.direction_count, 16 * options.direction_count, static_cast<unsigned long long>(any.seed));
  return ray_vcm(points, offset_radius, options);
}

Kernel kernel_named(const std::string& name) {
  return name == "hat" ? Kernel::Hat : name == "knn" ? Kernel::Knn : Kernel::Ball;
}

double corner_angle_degrees(const EstimateSettings& settings) {
  return settings.threshold > 0.0 ? angle_for_threshold(settings.threshold) * 180.0 / std::numbers::pi : settings.min_angle;
}

// D = 2: x y nx ny l1 l2 k edge_score corner.
void planar_table(const Points2& points, const CovarianceList2& vcm, double r, const EstimateSettings& settings,
                  std::vector<OutputColumn>& columns, Eigen::MatrixXd& table) {
  if (settings.kernel != "ball") throw std::invalid_argument("--kernel: only ball is available with --dimension 2");
  const PlanarEstimate estimate =
      planar_estimate(points, vcm, r, {.min_angle_degrees = corner_angle_degrees(settings), .threads = settings.threads});
  for (const char* name : {"x", "y", "nx", "ny", "l1", "l2", "k", "edge_score"}) columns.push_back({name});
  columns.push_back({"corner", true});
  table.resize(points.rows(), 9);
  table << points, estimate.normals, estimate.eigenvalues, estimate.curvatures, estimate.edge_scores,
      estimate.corners.cast<double>();
  std::fprintf(stderr, "[vcm] %lld corner points (smallest angle %.4g deg)\n", static_cast<long long>(estimate.corners.sum()),
               corner_angle_degrees(settings));
}

// D = 3 with a Monte-Carlo V(p): the columns of the exact pipeline (conventions.md).
void spatial_table(const Points& points, const CovarianceList& vcm, double r, const EstimateSettings& settings,
                   std::vector<OutputColumn>& columns, Eigen::MatrixXd& table) {
  const Kernel kernel = kernel_named(settings.kernel);
  const CovarianceList convolved =
      convolve(points, vcm, r, {.kernel = kernel, .neighbor_count = settings.neighbor_count, .threads = settings.threads});
  const Analysis analysis = analyze(points, convolved, {.threads = settings.threads});
  const Curvature curvatures = curvature(points, vcm, analysis, r,
                                         {.kernel = kernel, .neighbor_count = settings.neighbor_count, .threads = settings.threads});
  const double threshold =
      settings.threshold > 0.0 ? settings.threshold : threshold_for_angle(settings.min_angle * std::numbers::pi / 180.0);
  const Features flags = features(points, vcm, analysis, r,
                                  {.threshold = threshold, .edges_only = settings.edges_only, .kernel = kernel,
                                   .neighbor_count = settings.neighbor_count, .threads = settings.threads});
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "l1", "l2", "l3", "edge_score", "k1", "k2", "d1x", "d1y",
                           "d1z", "d2x", "d2y", "d2z", "mean_abs_curvature"})
    columns.push_back({name});
  columns.push_back({"edge", true});
  for (const char* name : {"ex", "ey", "ez"}) columns.push_back({name});
  columns.push_back({"corner", true});
  columns.push_back({"boundary", true});
  // --raw-vcm: the Monte-Carlo V(p) itself (eq. 2.1, unconvolved), named and ordered as the exact
  // pipeline writes it (estimate_pipeline.cpp, fill_table): the upper triangle, row by row.
  if (settings.raw_vcm)
    for (const char* name : {"vxx", "vxy", "vxz", "vyy", "vyz", "vzz"}) columns.push_back({name});
  table.resize(points.rows(), static_cast<Eigen::Index>(columns.size()));
  table.leftCols(25) << points, analysis.normals, analysis.eigenvalues, analysis.edge_scores, curvatures.k1, curvatures.k2,
      curvatures.d1, curvatures.d2, curvatures.mean_abs_curvature, flags.edge.cast<double>(), flags.edge_directions,
      flags.corner.cast<double>(), flags.boundary.cast<double>();
  if (settings.raw_vcm)
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Covariance& v = vcm[static_cast<std::size_t>(i)];
      table.row(i).segment(25, 6) << v(0, 0), v(0, 1), v(0, 2), v(1, 1), v(1, 2), v(2, 2);
    }
  std::fprintf(stderr, "[vcm] %lld edge, %lld corner, %lld boundary points\n", static_cast<long long>(flags.edge.sum()),
               static_cast<long long>(flags.corner.sum()), static_cast<long long>(flags.boundary.sum()));
}

// D > 3: x0.. n0.. l1..lD edge_score.
void any_dimension_table(const PointsNd& points, const CovarianceListNd& vcm, double r, const EstimateSettings& settings,
                         std::vector<OutputColumn>& columns, Eigen::MatrixXd& table) {
  const Eigen::Index d = points.cols();
  const CovarianceListNd convolved = convolve_nd(
      points, vcm, r, {.kernel = kernel_named(settings.kernel), .neighbor_count = settings.neighbor_count, .threads = settings.threads});
  const AnalysisNd analysis = analyze_nd(points, convolved, {.threads = settings.threads});
  for (Eigen::Index k = 0; k < d; ++k) columns.push_back({"x" + std::to_string(k)});
  for (Eigen::Index k = 0; k < d; ++k) columns.push_back({"n" + std::to_string(k)});
  for (Eigen::Index k = 0; k < d; ++k) columns.push_back({"l" + std::to_string(k + 1)});
  columns.push_back({"edge_score"});
  table.resize(points.rows(), 3 * d + 1);
  table << points, analysis.normals, analysis.eigenvalues, analysis.edge_scores;
}

}  // namespace

void add_any_dimension_options(CLI::App& command, AnyDimensionSettings& settings) {
  command.add_option("--method", settings.method,
                     "V(p) of eq. 2.1: exact (D = 2, 3), monte-carlo (rays with a control variate, any D), "
                     "monte-carlo-paper (the paper's Fig. 3, any D); in 3D each writes --raw-vcm's vxx .. vzz")
      ->check(CLI::IsMember({"exact", "monte-carlo", "monte-carlo-paper"}))->capture_default_str();
  command.add_option("--samples", settings.samples,
                     "monte-carlo: certified rays per point (default 256); monte-carlo-paper: steps N (default 1000 x #points)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 50));
  command.add_option("--seed", settings.seed, "Seed of the Monte-Carlo methods (same output for any --threads)")
      ->capture_default_str();
  command.add_option("--dimension", settings.dimension,
                     "D: read the first D coordinates (2: x y; > 3: a .csv with columns x0..x{D-1}); "
                     "--raw-vcm and --edges-only need D = 3 (usage error otherwise)")
      ->check(CLI::Range(2, 16))->capture_default_str();
}

bool uses_any_dimension_path(const AnyDimensionSettings& settings) {
  return settings.dimension != 3 || settings.method != "exact";
}

int run_estimate_any_dimension(const std::string& input, const std::string& output, const EstimateSettings& settings,
                               const AnyDimensionSettings& any) {
  check_cloud_output_path("--output", output);
  if (any.dimension > 3 && any.method == "exact")
    throw std::invalid_argument("--method exact is available for --dimension 2 and 3; use monte-carlo or monte-carlo-paper");
  if (settings.robust_neighbors > 0) throw std::invalid_argument("--robust is available with --method exact --dimension 3 only");
  // The six columns vxx .. vzz are 3D names (conventions.md); no D-dimensional naming is defined.
  if (any.dimension != 3 && settings.raw_vcm)
    throw std::invalid_argument("--raw-vcm (vxx vxy vxz vyy vyz vzz) is available with --dimension 3 only, not --dimension " +
                                std::to_string(any.dimension));
  if (any.dimension != 3 && settings.edges_only)
    throw std::invalid_argument("--edges-only is available with --dimension 3 only, not --dimension " + std::to_string(any.dimension));
  const auto start = std::chrono::steady_clock::now();
  const auto thread_limit = limit_threads(settings.threads);
  const PointsNd points = read_points(input, any.dimension);
  std::fprintf(stderr, "[vcm] read %lld points in R^%d from %s\n", static_cast<long long>(points.rows()), any.dimension,
               input.c_str());
  if (points.rows() < 4) throw InputError(input + ": " + std::to_string(points.rows()) + " points, at least 4 are needed");
  double r = settings.convolution_radius, R = settings.offset_radius;
  if (r <= 0.0) {
    r = suggested_convolution_radius(points);
    std::fprintf(stderr, "[vcm] convolution radius r = %.6g (derived: B(p,r) holds ~50 points)\n", r);
  }
  if (R <= 0.0) {
    R = 10.0 * r;
    std::fprintf(stderr, "[vcm] offset radius R = %.6g (derived: 10 r)\n", R);
  }
  std::fprintf(stderr, "[vcm] R = %.6g, r = %.6g, method = %s\n", R, r, any.method.c_str());

  std::vector<OutputColumn> columns;
  Eigen::MatrixXd table;
  if (any.dimension == 2) {
    const Points2 planar = points;
    CovarianceList2 vcm;
    if (any.method == "exact") {
      vcm = planar_vcm(planar, R, {.threads = settings.threads, .progress = progress_printer("voronoi cells")});
    } else {
      const CovarianceListNd estimate = monte_carlo_estimate(points, R, settings, any);
      vcm.assign(estimate.begin(), estimate.end());
    }
    std::fprintf(stderr, "[vcm] voronoi covariance done (%.2f s)\n", seconds_since(start));
    planar_table(planar, vcm, r, settings, columns, table);
  } else if (any.dimension == 3) {
    const CovarianceListNd estimate = monte_carlo_estimate(points, R, settings, any);
    std::fprintf(stderr, "[vcm] voronoi covariance done (%.2f s)\n", seconds_since(start));
    CovarianceList vcm(estimate.size());
    for (std::size_t i = 0; i < estimate.size(); ++i) vcm[i] = estimate[i];
    spatial_table(Points(points), vcm, r, settings, columns, table);
  } else {
    const CovarianceListNd vcm = monte_carlo_estimate(points, R, settings, any);
    std::fprintf(stderr, "[vcm] voronoi covariance done (%.2f s)\n", seconds_since(start));
    any_dimension_table(points, vcm, r, settings, columns, table);
  }
  write_point_cloud(output, columns, table, {.ascii = settings.ascii});
  std::fprintf(stderr, "[vcm] wrote %s (%.2f s total)\n", output.c_str(), seconds_since(start));
  return 0;
}

}  // namespace vcm::cli
