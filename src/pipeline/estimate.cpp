// src/pipeline/estimate.cpp — estimate() on a 3D cloud with the exact VCM or the δ-VCM, option
// parsing and validation (see include/vcm/pipeline/estimate.h). The Monte-Carlo methods and the
// other dimensions are in estimate_any_dimension.cpp.
#include "vcm/pipeline/estimate.h"

#include "pipeline/estimate_stages.h"
#include "pipeline/report.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/robust_vcm.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/crease_normals.h"
#include "vcm/estimate/curvature.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/estimate/features.h"
#include "vcm/estimate/height_fit_curvature.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/spatial/spatial_order.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace vcm {
namespace {

void check_positive(const char* option, const std::optional<double>& value) {
  if (value && !(*value > 0.0 && std::isfinite(*value)))
    throw std::invalid_argument(std::string(option) + ": must be a positive number, got " + detail::number_text(*value));
}

template <class Integer>
void check_range(const char* option, Integer value, Integer low, Integer high) {
  if (value < low || value > high)
    throw std::invalid_argument(std::string(option) + ": Value " + std::to_string(value) + " not in range " +
                                std::to_string(low) + " to " + std::to_string(high));
}

// docs/method.md, "Warnings": below ~15 samples per ball the eigen-analysis and the fit average
// too little (a 3,000-point sphere with r = 0.1 holds ~7). Sampled, as suggest_radii does.
constexpr double kFewestMeanNeighbours = 15.0;

}  // namespace

void detail::warn_if_sparse(const std::vector<int>& probe_ball_counts, double convolution_radius, Kernel kernel,
                            const Report& report, std::vector<std::string>& warnings) {
  if (kernel == Kernel::Knn || probe_ball_counts.empty()) return;
  double total = 0.0;
  for (const int count : probe_ball_counts) total += count;
  const double mean = total / static_cast<double>(probe_ball_counts.size());
  if (mean < kFewestMeanNeighbours) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "B(p, r) holds %.1f points on average (r = %.6g), fewer than %.0f: normals, curvatures and edges "
                  "will be noisy; raise -r (the default r holds ~50)",
                  mean, convolution_radius, kFewestMeanNeighbours);
    report.warn(warnings, text);
  }
}

// Most of a cloud on a crease or a border means the radii do not fit it (noise above R/10, r
// below the spacing, or a cloud of scattered points), not that the surface is all edges.
void detail::warn_if_mostly_features(Estimates& estimates, const Report& report) {
  const auto count = static_cast<double>(estimates.edge.size());
  if (count == 0.0) return;
  warn_if_mostly_features(estimates.edge.cast<double>().sum() / count, estimates.boundary.cast<double>().sum() / count,
                          estimates.warnings, report);
}

void detail::warn_if_mostly_features(double edge_share, double boundary_share, std::vector<std::string>& warnings,
                                     const Report& report) {
  char text[320];
  if (edge_share > 0.5) {
    std::snprintf(text, sizeof text,
                  "%.0f%% of the points are flagged as sharp edges: r is probably too small for the spacing or the "
                  "noise (raise -r), or use --min-angle to ask for sharper creases only",
                  100.0 * edge_share);
    report.warn(warnings, text);
  }
  if (boundary_share > 0.5) {
    std::snprintf(text, sizeof text,
                  "%.0f%% of the points are flagged as open border: B(p, r) is too sparse to surround them (raise -r)",
                  100.0 * boundary_share);
    report.warn(warnings, text);
  }
}

namespace {

// V(p) of eq. 2.1, or the δ-VCM with robust_neighbors.
CovarianceList voronoi_covariance(const EstimateOptions& options, const Points& points, double offset_radius,
                                  double convolution_radius, const detail::Report& report) {
  if (!options.robust_neighbors)
    return compute_vcm(points, offset_radius, {.threads = options.threads, .progress = report.stage("voronoi cells")});
  // The quadrature lattice: r/4 puts ~(4/3)π·64 ≈ 270 nodes in each B(x, r) of the offset, which
  // the convolution sums; finer costs (r/h)³ more queries (docs/method.md, "δ-VCM"). Never finer
  // than R/100: an isolated sample's cell ∩ ball then holds at most (4π/3)·100³ ≈ 4e6 nodes.
  const RobustVcmOptions robust{.neighbor_count = *options.robust_neighbors,
                                .grid_spacing = std::max(convolution_radius / 4.0, offset_radius / 100.0),
                                .threads = options.threads,
                                .progress = report.stage("delta-VCM cells")};
  report.say("delta-VCM: distance to the measure with k = %d, quadrature lattice spacing max(r/4, R/100) = %.6g",
             robust.neighbor_count, robust.grid_spacing);
  return compute_robust_vcm(points, offset_radius, robust);
}

Curvature zero_curvature(Eigen::Index count) {
  return Curvature{Eigen::VectorXd::Zero(count), Eigen::VectorXd::Zero(count), Points::Zero(count, 3),
                   Points::Zero(count, 3), Eigen::VectorXd::Zero(count)};
}

// Row i of the result is row rank[i] of `sorted`: from spatial order back into input order.
template <class Matrix>
Estimates::Matrix gather(const Matrix& sorted, const std::vector<std::uint32_t>& rank) {
  Estimates::Matrix result(static_cast<Eigen::Index>(rank.size()), sorted.cols());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rank.size(), 16384), [&](const tbb::blocked_range<std::size_t>& rows) {
    for (std::size_t i = rows.begin(); i != rows.end(); ++i)
      result.row(static_cast<Eigen::Index>(i)) = sorted.row(rank[i]).template cast<double>();
  });
  return result;
}

Eigen::VectorXd gather_vector(const Eigen::VectorXd& sorted, const std::vector<std::uint32_t>& rank) {
  return gather(sorted, rank).col(0);
}

// The feature tests' thresholds, printed as the CLI prints them.
void report_thresholds(const EstimateOptions& options, double threshold, FeatureMeasure measure, const detail::Report& report) {
  const char* edges_only = options.edges_only ? ", edges only" : "";
  if (measure == FeatureMeasure::CellAxes) {
    const double angle = angle_for_threshold(threshold);
    report.say("sharp features from the cells' axes at r and r/2 (R <= r): creases of external angle >= %.4g deg "
               "(threshold %.4g on (l2-l3)/sum), corners %.4g on l3/sum%s",
               angle * 180.0 / std::numbers::pi, axis_threshold_for_angle(angle), axis_corner_threshold_for_angle(angle),
               edges_only);
    return;
  }
  const double corner_threshold = corner_threshold_for_angle(angle_for_threshold(threshold));
  if (options.threshold)
    report.say("threshold T = %.6g (creases of external angle >= %.4g deg), corner threshold %.6g%s", threshold,
               angle_for_threshold(threshold) * 180.0 / std::numbers::pi, corner_threshold, edges_only);
  else
    report.say("threshold T = %.6g (from --min-angle %.4g deg), corner threshold %.6g%s", threshold, options.min_angle,
               corner_threshold, edges_only);
}

}  // namespace

detail::CloudContext detail::cloud_context(const Radii& radii, const Eigen::Vector3d& centroid,
                                           const std::vector<int>& probe_ball_counts, const EstimateOptions& options,
                                           const Report& report) {
  CloudContext context;
  context.radii = radii;
  const double R = radii.offset_radius, r = radii.convolution_radius;
  report.say("R = %.6g, r = %.6g, kernel = %s%s", R, r, kernel_name(options.kernel),
             options.kernel == Kernel::Knn ? (", k = " + std::to_string(options.neighbor_count)).c_str() : "");
  context.orientation_centre = centroid;
  if (options.kernel != Kernel::Knn) context.typical_ball_count = median_ball_count(probe_ball_counts);
  detail::warn_if_sparse(probe_ball_counts, r, options.kernel, report, context.warnings);
  return context;
}

detail::CloudContext detail::cloud_context(const Points& input_points, const EstimateOptions& options, const Report& report) {
  // One tree for the probes of the radii and of the ball counts (default_radii.h: probe_rows).
  const KdTree tree(input_points);
  const Radii radii = exact_radii(options, report, [&] {
    return radii_from_probe_distances(probe_neighbor_distances(tree, input_points, kDefaultBallCount));
  });
  const std::vector<int> counts =
      options.kernel == Kernel::Knn ? std::vector<int>{} : probe_ball_counts(tree, input_points, radii.convolution_radius);
  return cloud_context(radii, input_points.colwise().mean().transpose(), counts, options, report);
}

// The pipeline on `points` in spatial order (points.row(rank[i]) = input row i); the estimates
// are gathered back into input order. What depends on the whole cloud comes in `context`.
Estimates detail::estimate_sorted(const EstimateOptions& options, const CloudContext& context, const Points& points,
                                  const std::vector<std::uint32_t>& rank, const Report& report) {
  Estimates result;
  const double R = context.radii.offset_radius, r = context.radii.convolution_radius;
  result.offset_radius = R;
  result.convolution_radius = r;
  result.offset_radius_origin = context.radii.offset_origin;
  result.convolution_radius_origin = context.radii.convolution_origin;
  result.warnings = context.warnings;
  const Kernel kernel = options.kernel;

  const CovarianceList vcm = voronoi_covariance(options, points, R, r, report);
  report.say("voronoi covariance done (%.2f s)", report.seconds());
  // The convolved VCM is needed only by the eigen-analysis: released before the later stages,
  // whose peak memory it would add to.
  const Analysis analysis = [&] {
    const CovarianceList convolved = convolve(points, vcm, r,
                                              {.kernel = kernel,
                                               .neighbor_count = options.neighbor_count,
                                               .threads = options.threads,
                                               .progress = report.stage("convolution")});
    return analyze(points, convolved, {.threads = options.threads, .orientation_centre = context.orientation_centre});
  }();
  report.say("convolution and eigen-analysis done (%.2f s)", report.seconds());
  result.eigenvalues = gather(analysis.eigenvalues, rank);
  result.edge_scores = gather_vector(analysis.edge_scores, rank);
  if (options.raw_vcm) {
    Estimates::Matrix upper(points.rows(), 6);  // vxx vxy vxz vyy vyz vzz
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Covariance& v = vcm[static_cast<std::size_t>(i)];
      upper.row(i) << v(0, 0), v(0, 1), v(0, 2), v(1, 1), v(1, 2), v(2, 2);
    }
    result.raw_vcm = gather(upper, rank);
  }
  const HeightFitOptions fit_options{.kernel = kernel,
                                     .neighbor_count = std::max(options.neighbor_count, 6),
                                     .typical_ball_count = context.typical_ball_count,
                                     .threads = options.threads};
  if (options.normals_only) {
    // The fit's normals, as the full run writes them; its curvatures are dropped.
    const HeightFit fit = height_fit_curvature(points, analysis, r, zero_curvature(points.rows()), fit_options);
    result.normals = gather(fit.normals, rank);
    return result;
  }

  // §7.2.1: T from the smallest external angle to detect, unless given.
  const double threshold = options.threshold ? *options.threshold : threshold_for_angle(options.min_angle * std::numbers::pi / 180.0);
  // docs/method.md, "Sharp edges": Proposition 7.1 needs r well below R; with R <= r the faces'
  // cells dominate and the tests read their axes instead.
  const FeatureMeasure measure = R <= r ? FeatureMeasure::CellAxes : FeatureMeasure::VoronoiCovariance;
  report_thresholds(options, threshold, measure, report);
  // docs/method.md, "Principal curvatures": the fit where R <= r (the default regime); eq. 6.10
  // in the paper's regime R > r, whose directions stay right where noise mixes close sheets of
  // the surface (Fig. 11) and a fit of heights does not. With the fit, eq. 6.10 is computed only
  // where some fit failed, for those points.
  const bool use_fit = options.curvature == CurvatureEstimator::Fit || (options.curvature == CurvatureEstimator::Auto && R <= r);
  HeightFit fit = height_fit_curvature(points, analysis, r, zero_curvature(points.rows()), fit_options);
  const double fit_done = report.seconds();
  const bool fit_failed_somewhere = (fit.fitted.array() == 0).any();
  if (!use_fit || fit_failed_somewhere) {
    Curvature ratio_curvatures =
        curvature(points, vcm, analysis, r, {.kernel = kernel, .neighbor_count = options.neighbor_count, .threads = options.threads});
    if (!use_fit) {
      fit.curvature = std::move(ratio_curvatures);
    } else {
      for (Eigen::Index i = 0; i < points.rows(); ++i) {
        if (fit.fitted[i] != 0) continue;
        fit.curvature.k1[i] = ratio_curvatures.k1[i];
        fit.curvature.k2[i] = ratio_curvatures.k2[i];
        fit.curvature.d1.row(i) = ratio_curvatures.d1.row(i);
        fit.curvature.d2.row(i) = ratio_curvatures.d2.row(i);
        fit.curvature.mean_abs_curvature[i] = ratio_curvatures.mean_abs_curvature[i];
      }
    }
  }
  const double ratio_done = report.seconds();
  report.say("curvatures: %s", use_fit ? "quadric fit in the VCM's frame" : "eigenvalue ratios of the convolved VCM (eq. 6.10)");
  const Curvature& curvatures = fit.curvature;
  const Features flags = features(points, vcm, analysis, r,
                                  {.threshold = threshold,
                                   .edges_only = options.edges_only,
                                   .kernel = kernel,
                                   .neighbor_count = options.neighbor_count,
                                   .measure = measure,
                                   .min_angle = angle_for_threshold(threshold),
                                   .threads = options.threads});
  report.say("curvatures and features done (%.2f s; the fit to %.2f s, eq. 6.10 to %.2f s): %lld edge, %lld corner, "
             "%lld boundary points",
             report.seconds(), fit_done, ratio_done, static_cast<long long>(flags.edge.sum()),
             static_cast<long long>(flags.corner.sum()), static_cast<long long>(flags.boundary.sum()));
  // Edge points take the normal of the face they lie on (crease_normals.h).
  result.normals = gather(crease_normals(points, fit.normals, flags.edge, r, {.threads = options.threads}), rank);
  Estimates::Matrix sorted_curvatures(points.rows(), 2), sorted_directions(points.rows(), 6);
  sorted_curvatures << curvatures.k1, curvatures.k2;
  sorted_directions << curvatures.d1, curvatures.d2;
  result.principal_curvatures = gather(sorted_curvatures, rank);
  result.principal_directions = gather(sorted_directions, rank);
  result.mean_abs_curvature = gather_vector(curvatures.mean_abs_curvature, rank);
  result.edge = flags.edge(rank).eval();
  result.corner = flags.corner(rank).eval();
  result.boundary = flags.boundary(rank).eval();
  result.edge_directions = gather(flags.edge_directions, rank);
  return result;
}

namespace {

void check_any_dimension_options(const EstimateOptions& options, int dimension) {
  if (options.normals_only)
    throw std::invalid_argument(std::string("--normals-only applies to --method exact in 3D (the default), not to --method ") +
                                detail::method_name(options.method) + " --dimension " + std::to_string(dimension));
  if (dimension > 3 && options.method == VcmMethod::Exact)
    throw std::invalid_argument("--method exact is available for --dimension 2 and 3; use monte-carlo or monte-carlo-paper");
  if (options.robust_neighbors) throw std::invalid_argument("--robust is available with --method exact --dimension 3 only");
  // The six columns vxx .. vzz are 3D names (conventions.md); no D-dimensional naming is defined.
  if (dimension != 3 && options.raw_vcm)
    throw std::invalid_argument("--raw-vcm (vxx vxy vxz vyy vyz vzz) is available with --dimension 3 only, not --dimension " +
                                std::to_string(dimension));
  if (dimension != 3 && options.edges_only)
    throw std::invalid_argument("--edges-only is available with --dimension 3 only, not --dimension " + std::to_string(dimension));
}

}  // namespace

std::string detail::number_text(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

const char* detail::method_name(VcmMethod method) {
  return method == VcmMethod::Exact ? "exact" : method == VcmMethod::MonteCarlo ? "monte-carlo" : "monte-carlo-paper";
}

const char* detail::kernel_name(Kernel kernel) {
  return kernel == Kernel::Hat ? "hat" : kernel == Kernel::Knn ? "knn" : "ball";
}

Kernel parse_kernel(std::string_view name) {
  if (name == "ball") return Kernel::Ball;
  if (name == "hat") return Kernel::Hat;
  if (name == "knn") return Kernel::Knn;
  throw std::invalid_argument("--kernel: " + std::string(name) + " not in {ball,hat,knn}");
}

VcmMethod parse_method(std::string_view name) {
  if (name == "exact") return VcmMethod::Exact;
  if (name == "monte-carlo") return VcmMethod::MonteCarlo;
  if (name == "monte-carlo-paper") return VcmMethod::MonteCarloPaper;
  throw std::invalid_argument("--method: " + std::string(name) + " not in {exact,monte-carlo,monte-carlo-paper}");
}

CurvatureEstimator parse_curvature(std::string_view name) {
  if (name == "auto") return CurvatureEstimator::Auto;
  if (name == "fit") return CurvatureEstimator::Fit;
  if (name == "vcm") return CurvatureEstimator::EigenvalueRatios;
  throw std::invalid_argument("--curvature: " + std::string(name) + " not in {auto,fit,vcm}");
}

void validate(const EstimateOptions& options, int dimension) {
  check_positive("--offset-radius", options.offset_radius);
  check_positive("--convolution-radius", options.convolution_radius);
  check_positive("--threshold", options.threshold);
  check_range("--k", options.neighbor_count, 1, 1000000);
  if (options.robust_neighbors) check_range("--robust", *options.robust_neighbors, 2, 1000);
  if (!(options.min_angle >= 1e-6 && options.min_angle <= 180.0))
    throw std::invalid_argument("--min-angle: Value " + detail::number_text(options.min_angle) + " not in range 0.000001 to 180.000000");
  if (options.threshold && options.min_angle != EstimateOptions{}.min_angle)
    throw std::invalid_argument("--min-angle excludes --threshold");
  if (options.threads < 0)
    throw std::invalid_argument("--threads: must be >= 0 (0 = all cores), got " + std::to_string(options.threads));
  if (options.samples) check_range<std::int64_t>("--samples", *options.samples, 1, std::int64_t{1} << 50);
  if (options.tile_points) {
    check_range<std::size_t>("--tile-points", *options.tile_points, 1, std::size_t{1} << 40);
    if (dimension != 3 || options.method != VcmMethod::Exact || options.robust_neighbors)
      throw std::invalid_argument("--tile-points is available with --method exact in 3D, without --robust");
  }
  if (options.normals_only) {
    if (options.threshold) throw std::invalid_argument("--normals-only excludes --threshold");
    if (options.edges_only) throw std::invalid_argument("--normals-only excludes --edges-only");
    if (options.min_angle != EstimateOptions{}.min_angle) throw std::invalid_argument("--normals-only excludes --min-angle");
  }
  if (dimension < 2 || dimension > 16)
    throw std::invalid_argument("--dimension: Value " + std::to_string(dimension) + " not in range 2 to 16");
  if (dimension != 3 || options.method != VcmMethod::Exact) check_any_dimension_options(options, dimension);
}

void detail::check_points(const Eigen::Ref<const PointsNd>& points) {
  if (points.rows() < 4)
    throw std::invalid_argument("points: " + std::to_string(points.rows()) + " points, at least 4 are needed");
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (Eigen::Index k = 0; k < points.cols(); ++k)
      if (!std::isfinite(points(i, k)))
        throw std::invalid_argument("points: row " + std::to_string(i) + ": coordinate is not finite (" +
                                    detail::number_text(points(i, k)) + ")");
}

detail::Radii detail::exact_radii(const EstimateOptions& options, const Report& report,
                                 const std::function<SuggestedRadii()>& suggest) {
  Radii radii;
  radii.convolution_radius = options.convolution_radius.value_or(0.0);
  radii.offset_radius = options.offset_radius.value_or(0.0);
  if (options.convolution_radius && options.offset_radius) return radii;
  // From the input order, as `vcm segment` derives its μ: the probes are rows by stride.
  const SuggestedRadii suggested = suggest();
  if (!options.convolution_radius) {
    radii.convolution_radius = suggested.convolution_radius;
    radii.convolution_origin = "B(p,r) holds ~50 points";
    report.say("convolution radius r = %.6g (derived: B(p,r) holds ~50 points)", radii.convolution_radius);
  }
  if (!options.offset_radius) {
    if (options.robust_neighbors) {
      // The δ-VCM integrates the distance to a measure over the offset: it needs R above the
      // outliers' reach into B(p, r), and R = 2r is the setting docs/benchmarks.md measures.
      radii.offset_radius = 2.0 * radii.convolution_radius;
      radii.offset_origin = "2 r, for --robust";
      report.say("offset radius R = %.6g (derived: 2 r, for --robust)", radii.offset_radius);
    } else {
      // docs/method.md, "Default radii": a few sample spacings, the radius of ~50 samples, never
      // above r: the cells see the samples around them, not across thin parts or borders.
      radii.offset_radius = std::min(radii.convolution_radius, suggested.convolution_radius);
      radii.offset_origin = "min(r, radius of ~50 samples)";
      report.say("offset radius R = %.6g (derived: min(r, radius of ~50 samples); raise -R for "
                 "noise above ~R/10 or outliers, see docs/method.md)", radii.offset_radius);
    }
  }
  return radii;
}

Estimates estimate(const Points& points, const EstimateOptions& options) {
  validate(options, 3);
  detail::check_points(points);
  if (options.method != VcmMethod::Exact) return detail::estimate_monte_carlo(PointsNd(points), options);
  // Every stage reads the neighbours of each point: with the points in Morton order those reads
  // are close in memory (1M points: 22.2 s end to end, 27.1 s in input order). The estimates are gathered back
  // into input order. Results differ from an unsorted run by floating-point summation order and,
  // where neighbours tie exactly in distance (grids), by which tied neighbour a k-nearest rule
  // keeps: ties go by Morton position, which depends on the input order only for points closer
  // than 2^-21 of the bounding box (equal Morton codes, ordered by row).
  // Every loop of the run, the stages' own and the gathers, on at most options.threads workers.
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  return arena.execute([&] {
    if (options.tile_points && static_cast<std::size_t>(points.rows()) > *options.tile_points)
      return detail::estimate_tiled(points, options);
    const detail::SpatialCopy sorted = detail::spatial_copy(points);
    const detail::Report report(options);
    const detail::CloudContext context = detail::cloud_context(points, options, report);
    Estimates result = detail::estimate_sorted(options, context, sorted.points, sorted.rank, report);
    detail::warn_if_mostly_features(result, report);
    return result;
  });
}

detail::SpatialCopy detail::spatial_copy(const Points& points) {
  const std::vector<std::uint32_t> order = spatial_order(points);
  SpatialCopy copy{Points(points.rows(), 3), std::vector<std::uint32_t>(order.size())};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 16384), [&](const tbb::blocked_range<std::size_t>& ranks) {
    for (std::size_t k = ranks.begin(); k != ranks.end(); ++k) {
      copy.points.row(static_cast<Eigen::Index>(k)) = points.row(order[k]);
      copy.rank[order[k]] = static_cast<std::uint32_t>(k);
    }
  });
  return copy;
}

}  // namespace vcm
