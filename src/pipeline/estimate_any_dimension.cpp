// src/pipeline/estimate_any_dimension.cpp — estimate() for planar clouds, clouds in R^D (D > 3)
// and the Monte-Carlo VCM in 3D (paper §3.1, §2.1; docs/method.md "Monte-Carlo VCM", "Planar
// curves"). R defaults to the paper's 10 r here, and the 3D features are the paper's test on the
// VCM (§7.2), in input order (no spatial sort).
#include "pipeline/estimate_stages.h"
#include "vcm/covariance/convolve.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/curvature.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/estimate/features.h"
#include "vcm/montecarlo/analyze_nd.h"
#include "vcm/montecarlo/convolve_nd.h"
#include "vcm/montecarlo/kd_tree_nd.h"
#include "vcm/montecarlo/monte_carlo_vcm.h"
#include "vcm/montecarlo/ray_vcm.h"
#include "vcm/planar/planar_estimate.h"
#include "vcm/planar/planar_vcm.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace vcm {
namespace {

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

CovarianceListNd monte_carlo_vcm_of(const PointsNd& points, double offset_radius, const EstimateOptions& options,
                                    const detail::Report& report) {
  if (options.method == VcmMethod::MonteCarloPaper) {
    const MonteCarloVcmOptions monte_carlo{.sample_count = options.samples.value_or(0), .seed = options.seed,
                                           .threads = options.threads, .progress = report.stage("monte-carlo")};
    const MonteCarloVcm result = monte_carlo_vcm(points, offset_radius, monte_carlo);
    report.say("Fig. 3 Monte-Carlo: N = %lld steps, seed %llu, estimated offset volume %.6g",
               static_cast<long long>(options.samples ? *options.samples : 1000 * points.rows()),
               static_cast<unsigned long long>(options.seed), result.offset_volume);
    return result.vcm;
  }
  const RayVcmOptions rays{.direction_count = options.samples ? static_cast<int>(*options.samples) : RayVcmOptions{}.direction_count,
                           .seed = options.seed, .threads = options.threads, .progress = report.stage("rays")};
  report.say("ray Monte-Carlo: %d certified rays and %d control-variate rays per point, seed %llu", rays.direction_count,
             16 * rays.direction_count, static_cast<unsigned long long>(options.seed));
  return ray_vcm(points, offset_radius, rays);
}

double corner_angle_degrees(const EstimateOptions& options) {
  return options.threshold ? angle_for_threshold(*options.threshold) * 180.0 / std::numbers::pi : options.min_angle;
}

// D = 2: normals, l1 l2, k, edge_score, corner.
void planar_estimates(const Points2& points, const CovarianceList2& vcm, double r, const EstimateOptions& options,
                      const detail::Report& report, Estimates& result) {
  if (options.kernel != Kernel::Ball) throw std::invalid_argument("--kernel: only ball is available with --dimension 2");
  const PlanarEstimate estimate =
      planar_estimate(points, vcm, r, {.min_angle_degrees = corner_angle_degrees(options), .threads = options.threads});
  result.normals = estimate.normals;
  result.eigenvalues = estimate.eigenvalues;
  result.principal_curvatures = estimate.curvatures;
  result.edge_scores = estimate.edge_scores;
  result.corner = estimate.corners;
  report.say("%lld corner points (smallest angle %.4g deg)", static_cast<long long>(estimate.corners.sum()),
             corner_angle_degrees(options));
}

// D = 3 with a Monte-Carlo V(p): the fields of the exact pipeline, the paper's estimators.
void spatial_estimates(const Points& points, const CovarianceList& vcm, double r, const EstimateOptions& options,
                       const detail::Report& report, Estimates& result) {
  const Kernel kernel = options.kernel;
  const CovarianceList convolved =
      convolve(points, vcm, r, {.kernel = kernel, .neighbor_count = options.neighbor_count, .threads = options.threads});
  const Analysis analysis = analyze(points, convolved, {.threads = options.threads});
  const Curvature curvatures =
      curvature(points, vcm, analysis, r, {.kernel = kernel, .neighbor_count = options.neighbor_count, .threads = options.threads});
  const double threshold = options.threshold ? *options.threshold : threshold_for_angle(options.min_angle * std::numbers::pi / 180.0);
  const Features flags = features(points, vcm, analysis, r,
                                  {.threshold = threshold, .edges_only = options.edges_only, .kernel = kernel,
                                   .neighbor_count = options.neighbor_count, .threads = options.threads});
  result.normals = analysis.normals;
  result.eigenvalues = analysis.eigenvalues;
  result.edge_scores = analysis.edge_scores;
  result.principal_curvatures.resize(points.rows(), 2);
  result.principal_curvatures << curvatures.k1, curvatures.k2;
  result.principal_directions.resize(points.rows(), 6);
  result.principal_directions << curvatures.d1, curvatures.d2;
  result.mean_abs_curvature = curvatures.mean_abs_curvature;
  result.edge = flags.edge;
  result.edge_directions = flags.edge_directions;
  result.corner = flags.corner;
  result.boundary = flags.boundary;
  // raw_vcm: the Monte-Carlo V(p) itself (eq. 2.1, unconvolved), the upper triangle row by row.
  if (options.raw_vcm) {
    result.raw_vcm.resize(points.rows(), 6);
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Covariance& v = vcm[static_cast<std::size_t>(i)];
      result.raw_vcm.row(i) << v(0, 0), v(0, 1), v(0, 2), v(1, 1), v(1, 2), v(2, 2);
    }
  }
  report.say("%lld edge, %lld corner, %lld boundary points", static_cast<long long>(flags.edge.sum()),
             static_cast<long long>(flags.corner.sum()), static_cast<long long>(flags.boundary.sum()));
}

// D > 3: normals, eigenvalues, edge_score.
void any_dimension_estimates(const PointsNd& points, const CovarianceListNd& vcm, double r, const EstimateOptions& options,
                             Estimates& result) {
  const CovarianceListNd convolved =
      convolve_nd(points, vcm, r, {.kernel = options.kernel, .neighbor_count = options.neighbor_count, .threads = options.threads});
  const AnalysisNd analysis = analyze_nd(points, convolved, {.threads = options.threads});
  result.normals = analysis.normals;
  result.eigenvalues = analysis.eigenvalues;
  result.edge_scores = analysis.edge_scores;
}

}  // namespace

Estimates detail::estimate_monte_carlo(const PointsNd& points, const EstimateOptions& options) {
  const int dimension = static_cast<int>(points.cols());
  const detail::Report report(options);
  Estimates result;
  result.dimension = dimension;
  double r = options.convolution_radius.value_or(0.0), R = options.offset_radius.value_or(0.0);
  result.convolution_radius_origin = result.offset_radius_origin = "given";
  if (!options.convolution_radius) {
    r = suggested_convolution_radius(points);
    result.convolution_radius_origin = "B(p,r) holds ~50 points";
    report.say("convolution radius r = %.6g (derived: B(p,r) holds ~50 points)", r);
  }
  if (!options.offset_radius) {
    R = 10.0 * r;
    result.offset_radius_origin = "10 r";
    report.say("offset radius R = %.6g (derived: 10 r)", R);
  }
  result.offset_radius = R;
  result.convolution_radius = r;
  report.say("R = %.6g, r = %.6g, method = %s", R, r, detail::method_name(options.method));
  if (options.kernel != Kernel::Knn && points.rows() > 0) {  // the exact method's sparse-ball warning
    const KdTreeNd tree(points);
    std::vector<int> ball_counts;
    for (const Eigen::Index row : probe_rows(points.rows())) {
      const Eigen::VectorXd probe = points.row(row).transpose();
      ball_counts.push_back(static_cast<int>(tree.count_within_radius(probe.data(), r)));
    }
    detail::warn_if_sparse(ball_counts, r, options.kernel, report, result.warnings);
  }
  if (dimension == 2) {
    const Points2 planar = points;
    CovarianceList2 vcm;
    if (options.method == VcmMethod::Exact) {
      vcm = planar_vcm(planar, R, {.threads = options.threads, .progress = report.stage("voronoi cells")});
    } else {
      const CovarianceListNd estimate = monte_carlo_vcm_of(points, R, options, report);
      vcm.assign(estimate.begin(), estimate.end());
    }
    report.say("voronoi covariance done (%.2f s)", report.seconds());
    planar_estimates(planar, vcm, r, options, report, result);
  } else if (dimension == 3) {
    const CovarianceListNd estimate = monte_carlo_vcm_of(points, R, options, report);
    report.say("voronoi covariance done (%.2f s)", report.seconds());
    CovarianceList vcm(estimate.size());
    for (std::size_t i = 0; i < estimate.size(); ++i) vcm[i] = estimate[i];
    spatial_estimates(Points(points), vcm, r, options, report, result);
  } else {
    const CovarianceListNd vcm = monte_carlo_vcm_of(points, R, options, report);
    report.say("voronoi covariance done (%.2f s)", report.seconds());
    any_dimension_estimates(points, vcm, r, options, result);
  }
  detail::warn_if_mostly_features(result, report);  // D ≤ 3: the same warnings as the exact method
  return result;
}

Estimates estimate(const PointsNd& points, const EstimateOptions& options) {
  if (points.cols() < 2) throw std::invalid_argument("points: " + std::to_string(points.cols()) + " columns, at least 2 are needed");
  if (points.cols() == 3 && options.method == VcmMethod::Exact) return estimate(Points(points), options);
  validate(options, static_cast<int>(points.cols()));
  detail::check_points(points);
  return detail::estimate_monte_carlo(points, options);
}

}  // namespace vcm
