// apps/vcm/estimate_pipeline.cpp — see estimate_pipeline.h.
#include "estimate_pipeline.h"

#include "progress.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/robust_vcm.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/crease_normals.h"
#include "vcm/estimate/curvature.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/estimate/height_fit_curvature.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/spatial/spatial_order.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cassert>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace vcm::cli {
namespace {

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

Kernel kernel_named(const std::string& name) {
  return name == "hat" ? Kernel::Hat : name == "knn" ? Kernel::Knn : Kernel::Ball;
}

// V(p) of eq. 2.1, or the δ-VCM with --robust k.
CovarianceList voronoi_covariance(const EstimateSettings& settings, const Points& points, double offset_radius,
                                  double convolution_radius) {
  if (settings.robust_neighbors == 0)
    return compute_vcm(points, offset_radius, {.threads = settings.threads, .progress = progress_printer("voronoi cells")});
  // The quadrature lattice: r/4 puts ~(4/3)π·64 ≈ 270 nodes in each B(x, r) of the offset, which
  // the convolution sums; finer costs (r/h)³ more queries (docs/method.md, "δ-VCM"). Never finer
  // than R/100: an isolated sample's cell ∩ ball then holds at most (4π/3)·100³ ≈ 4e6 nodes.
  const RobustVcmOptions options{.neighbor_count = settings.robust_neighbors,
                                 .grid_spacing = std::max(convolution_radius / 4.0, offset_radius / 100.0),
                                 .threads = settings.threads,
                                 .progress = progress_printer("delta-VCM cells")};
  std::fprintf(stderr, "[vcm] delta-VCM: distance to the measure with k = %d, quadrature lattice spacing max(r/4, R/100) = %.6g\n",
               options.neighbor_count, options.grid_spacing);
  return compute_robust_vcm(points, offset_radius, options);
}

// The table of conventions.md: core fields, curvatures and features (unless `curvatures` is null:
// --normals-only), then the optional raw V(p). `points` and output.features are in input order;
// the stages' results are in spatial order, and input row i takes their entry rank[i].
void fill_table(const EstimateSettings& settings, const Points& points, const std::vector<std::uint32_t>& rank,
                const CovarianceList& vcm, const Analysis& analysis, const Points& normals, const Curvature* curvatures,
                EstimateOutput& output) {
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "l1", "l2", "l3", "edge_score"}) output.columns.push_back({name});
  if (curvatures != nullptr) {
    for (const char* name : {"k1", "k2", "d1x", "d1y", "d1z", "d2x", "d2y", "d2z", "mean_abs_curvature"})
      output.columns.push_back({name});
    output.columns.push_back({"edge", true});
    for (const char* name : {"ex", "ey", "ez"}) output.columns.push_back({name});
    output.columns.push_back({"corner", true});
    output.columns.push_back({"boundary", true});
  }
  const auto raw_column = static_cast<Eigen::Index>(output.columns.size());
  if (settings.raw_vcm)
    for (const char* name : {"vxx", "vxy", "vxz", "vyy", "vyz", "vzz"}) output.columns.push_back({name});

  const Features& flags = output.features;
  Eigen::MatrixXd& table = output.table;
  table.resize(points.rows(), static_cast<Eigen::Index>(output.columns.size()));
  // One source at a time, each in parallel: a gather through rank reads one array at random
  // (≤ 24 MB, mostly in cache) rather than ten at once (1M points: 0.40 s → 0.17 s). The sources
  // come in the order of the column names above; `spatial` ones are read through rank.
  Eigen::Index next_column = 0;
  const auto fill = [&](const auto& source, bool spatial) {
    const Eigen::Index first = next_column, width = source.cols();
    next_column += width;
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 16384), [&](const tbb::blocked_range<Eigen::Index>& rows) {
      for (Eigen::Index i = rows.begin(); i != rows.end(); ++i) {
        const Eigen::Index j = spatial ? rank[static_cast<std::size_t>(i)] : i;
        table.row(i).segment(first, width) = source.row(j).template cast<double>();
      }
    });
  };
  fill(points, false);
  fill(normals, true);
  fill(analysis.eigenvalues, true);
  fill(analysis.edge_scores, true);
  if (curvatures != nullptr) {
    fill(curvatures->k1, true);
    fill(curvatures->k2, true);
    fill(curvatures->d1, true);
    fill(curvatures->d2, true);
    fill(curvatures->mean_abs_curvature, true);
    fill(flags.edge, false);
    fill(flags.edge_directions, false);
    fill(flags.corner, false);
    fill(flags.boundary, false);
  }
  assert(next_column == raw_column);
  if (settings.raw_vcm)
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 16384), [&](const tbb::blocked_range<Eigen::Index>& rows) {
      for (Eigen::Index i = rows.begin(); i != rows.end(); ++i) {
        const Covariance& v = vcm[rank[static_cast<std::size_t>(i)]];
        table.row(i).segment(raw_column, 6) << v(0, 0), v(0, 1), v(0, 2), v(1, 1), v(1, 2), v(2, 2);
      }
    });
}

}  // namespace

void add_input_output_options(CLI::App& command, std::string& input, std::string& output) {
  command.add_option("input", input, "Input cloud: .ply, .xyz/.txt, .csv (header), .off")->required();
  command.add_option("-o,--output", output, "Output file: .ply (binary unless --ascii) or .csv")->required();
}

void add_estimate_options(CLI::App& command, EstimateSettings& settings) {
  command.add_option("-R,--offset-radius", settings.offset_radius, "Offset radius R of eq. 2.1 (default: min(r, radius holding ~50 samples))")
      ->check(kPositive);
  command.add_option("-r,--convolution-radius", settings.convolution_radius,
                     "Convolution radius r of eq. 2.2 (default: B(p,r) holds ~50 points)")->check(kPositive);
  command.add_option("--kernel", settings.kernel, "Convolution kernel: ball (eq. 2.2), hat (1-|x-p|/r), knn")
      ->check(CLI::IsMember({"ball", "hat", "knn"}))->capture_default_str();
  command.add_option("--curvature", settings.curvature,
                     "Estimator of k1 k2 d1 d2: fit (a quadric over B(p,r) in the VCM's frame), vcm (eq. 6.10's "
                     "eigenvalue ratios, robust where noise mixes close sheets), or auto: fit if R <= r, vcm if R > r")
      ->check(CLI::IsMember({"auto", "fit", "vcm"}))->capture_default_str();
  command.add_option("-k,--k", settings.neighbor_count, "Neighbours summed by --kernel knn")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  command.add_option("--robust", settings.robust_neighbors,
                     "delta-VCM: distance to the measure of the K nearest samples instead of the nearest one, "
                     "against outliers (K >= 2, e.g. 30; measured 1.5-5x the plain run's time, docs/benchmarks.md \"Outliers\"; "
                     "default: off)")
      ->check(CLI::Range(2, 1000));
  command.add_option("-j,--threads", settings.threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  char threshold_help[160];
  std::snprintf(threshold_help, sizeof threshold_help,
                "Edge threshold T on l2/(l1+l2+l3) (default: from --min-angle, %.4g at %g deg)",
                threshold_for_angle(settings.min_angle * std::numbers::pi / 180.0), settings.min_angle);
  CLI::Option* threshold = command.add_option("-T,--threshold", settings.threshold, threshold_help)->check(kPositive);
  command.add_option("--min-angle", settings.min_angle, "Smallest external crease angle to detect, degrees; T = (a - sin a)/(2a)")
      ->check(CLI::Range(1e-6, 180.0))->capture_default_str()->excludes(threshold);
  command.add_flag("--edges-only", settings.edges_only,
                   "Sharp edges only: also require l2/l3 >= " + std::to_string(static_cast<int>(FeatureOptions{}.edge_ratio)) +
                       ", leaving corners out (default: off)");
  command.add_flag("--raw-vcm", settings.raw_vcm, "Also write the unconvolved V(p) as vxx vxy vxz vyy vyz vzz");
  command.add_flag("--ascii", settings.ascii, "Write ASCII PLY instead of binary");
}

std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<std::size_t>(threads));
}

PointCloud read_input_cloud(const std::string& input) {
  PointCloud cloud = read_point_cloud(input);
  std::fprintf(stderr, "[vcm] read %lld points from %s\n", static_cast<long long>(cloud.positions.rows()), input.c_str());
  return cloud;
}

namespace {

// docs/method.md, "Warnings": below ~15 samples per ball the eigen-analysis and the fit average
// too little (a 3,000-point sphere with r = 0.1 holds ~7). Sampled, as suggest_radii does.
constexpr double kFewestMeanNeighbours = 15.0;

void warn_if_sparse(const Points& points, double convolution_radius, Kernel kernel) {
  if (kernel == Kernel::Knn || points.rows() == 0) return;
  const KdTree tree(points);
  const Eigen::Index samples = std::min<Eigen::Index>(1000, points.rows());
  std::vector<Neighbor> found;
  double total = 0.0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    tree.within_radius(points.row(k * points.rows() / samples).transpose(), convolution_radius, found);
    total += static_cast<double>(found.size());
  }
  const double mean = total / static_cast<double>(samples);
  if (mean < kFewestMeanNeighbours)
    std::fprintf(stderr,
                 "[vcm] warning: B(p, r) holds %.1f points on average (r = %.6g), fewer than %.0f: normals, curvatures "
                 "and edges will be noisy; raise -r (the default r holds ~50)\n",
                 mean, convolution_radius, kFewestMeanNeighbours);
}

// Most of a cloud on a crease or a border means the radii do not fit it (noise above R/10, r
// below the spacing, or a cloud of scattered points), not that the surface is all edges.
void warn_if_mostly_features(const Features& flags) {
  const auto count = static_cast<double>(flags.edge.size());
  if (count == 0.0) return;
  const double edge_share = flags.edge.cast<double>().sum() / count;
  const double boundary_share = flags.boundary.cast<double>().sum() / count;
  if (edge_share > 0.5)
    std::fprintf(stderr,
                 "[vcm] warning: %.0f%% of the points are flagged as sharp edges: r is probably too small for the "
                 "spacing or the noise (raise -r), or use --min-angle to ask for sharper creases only\n",
                 100.0 * edge_share);
  if (boundary_share > 0.5)
    std::fprintf(stderr,
                 "[vcm] warning: %.0f%% of the points are flagged as open border: B(p, r) is too sparse to surround "
                 "them (raise -r)\n",
                 100.0 * boundary_share);
}

Curvature zero_curvature(Eigen::Index count) {
  return Curvature{Eigen::VectorXd::Zero(count), Eigen::VectorXd::Zero(count), Points::Zero(count, 3),
                   Points::Zero(count, 3), Eigen::VectorXd::Zero(count)};
}

// The pipeline on `points`, input_points in spatial order (points.row(rank[i]) = input_points.row(i));
// the output is in input order.
EstimateOutput estimate_sorted(const EstimateSettings& settings, const Points& input_points, const Points& points,
                               const std::vector<std::uint32_t>& rank) {
  const auto start = std::chrono::steady_clock::now();
  EstimateOutput output;
  double& r = output.convolution_radius;
  double& R = output.offset_radius;
  r = settings.convolution_radius;
  R = settings.offset_radius;
  if (r <= 0.0 || R <= 0.0) {
    // From the input order, as `vcm segment` derives its μ: suggest_radii samples rows by stride.
    const SuggestedRadii suggested = suggest_radii(input_points);
    if (r <= 0.0) {
      r = suggested.convolution_radius;
      std::fprintf(stderr, "[vcm] convolution radius r = %.6g (derived: B(p,r) holds ~50 points)\n", r);
    }
    if (R <= 0.0) {
      if (settings.robust_neighbors > 0) {
        // The δ-VCM integrates the distance to a measure over the offset: it needs R above the
        // outliers' reach into B(p, r), and R = 2r is the setting docs/benchmarks.md measures.
        R = 2.0 * r;
        std::fprintf(stderr, "[vcm] offset radius R = %.6g (derived: 2 r, for --robust)\n", R);
      } else {
        // docs/method.md, "Default radii": a few sample spacings, the radius of ~50 samples, never
        // above r: the cells see the samples around them, not across thin parts or borders.
        R = std::min(r, suggested.convolution_radius);
        std::fprintf(stderr, "[vcm] offset radius R = %.6g (derived: min(r, radius of ~50 samples); raise -R for "
                             "noise above ~R/10 or outliers, see docs/method.md)\n", R);
      }
    }
  }
  const Kernel kernel = kernel_named(settings.kernel);
  std::fprintf(stderr, "[vcm] R = %.6g, r = %.6g, kernel = %s%s\n", R, r, settings.kernel.c_str(),
               kernel == Kernel::Knn ? (", k = " + std::to_string(settings.neighbor_count)).c_str() : "");
  warn_if_sparse(points, r, kernel);

  const CovarianceList vcm = voronoi_covariance(settings, points, R, r);
  std::fprintf(stderr, "[vcm] voronoi covariance done (%.2f s)\n", seconds_since(start));
  const CovarianceList convolved = convolve(points, vcm, r,
                                            {.kernel = kernel,
                                             .neighbor_count = settings.neighbor_count,
                                             .threads = settings.threads,
                                             .progress = progress_printer("convolution")});
  const Analysis analysis = analyze(points, convolved, {.threads = settings.threads});
  std::fprintf(stderr, "[vcm] convolution and eigen-analysis done (%.2f s)\n", seconds_since(start));
  const HeightFitOptions fit_options{.kernel = kernel, .neighbor_count = std::max(settings.neighbor_count, 6),
                                     .threads = settings.threads};
  if (settings.normals_only) {
    // The fit's normals, as the full run writes them; its curvatures are dropped.
    const HeightFit fit = height_fit_curvature(points, analysis, r, zero_curvature(points.rows()), fit_options);
    fill_table(settings, input_points, rank, vcm, analysis, fit.normals, nullptr, output);
    return output;
  }

  // §7.2.1: T from the smallest external angle to detect, unless given.
  const double threshold =
      settings.threshold > 0.0 ? settings.threshold : threshold_for_angle(settings.min_angle * std::numbers::pi / 180.0);
  const double corner_threshold = corner_threshold_for_angle(angle_for_threshold(threshold));
  // docs/method.md, "Sharp edges": Proposition 7.1 needs r well below R; with R <= r the faces'
  // cells dominate and the tests read their axes instead.
  const FeatureMeasure measure = R <= r ? FeatureMeasure::CellAxes : FeatureMeasure::VoronoiCovariance;
  if (measure == FeatureMeasure::CellAxes) {
    const double angle = angle_for_threshold(threshold);
    std::fprintf(stderr,
                 "[vcm] sharp features from the cells' axes at r and r/2 (R <= r): creases of external angle >= %.4g deg "
                 "(threshold %.4g on (l2-l3)/sum), corners %.4g on l3/sum%s\n",
                 angle * 180.0 / std::numbers::pi, axis_threshold_for_angle(angle), axis_corner_threshold_for_angle(angle),
                 settings.edges_only ? ", edges only" : "");
  } else if (settings.threshold > 0.0)
    std::fprintf(stderr, "[vcm] threshold T = %.6g (creases of external angle >= %.4g deg), corner threshold %.6g%s\n",
                 threshold, angle_for_threshold(threshold) * 180.0 / std::numbers::pi, corner_threshold,
                 settings.edges_only ? ", edges only" : "");
  else
    std::fprintf(stderr, "[vcm] threshold T = %.6g (from --min-angle %.4g deg), corner threshold %.6g%s\n", threshold,
                 settings.min_angle, corner_threshold, settings.edges_only ? ", edges only" : "");
  const Curvature ratio_curvatures =
      curvature(points, vcm, analysis, r, {.kernel = kernel, .neighbor_count = settings.neighbor_count, .threads = settings.threads});
  HeightFit fit = height_fit_curvature(points, analysis, r, ratio_curvatures, fit_options);
  // docs/method.md, "Principal curvatures": the fit where R <= r (the default regime); eq. 6.10
  // in the paper's regime R > r, whose directions stay right where noise mixes close sheets of
  // the surface (Fig. 11) and a fit of heights does not.
  const bool use_fit = settings.curvature == "fit" || (settings.curvature == "auto" && R <= r);
  std::fprintf(stderr, "[vcm] curvatures: %s\n",
               use_fit ? "quadric fit in the VCM's frame" : "eigenvalue ratios of the convolved VCM (eq. 6.10)");
  if (!use_fit) fit.curvature = ratio_curvatures;
  const Curvature& curvatures = fit.curvature;
  output.features = features(points, vcm, analysis, r,
                             {.threshold = threshold,
                              .edges_only = settings.edges_only,
                              .kernel = kernel,
                              .neighbor_count = settings.neighbor_count,
                              .measure = measure,
                              .min_angle = angle_for_threshold(threshold),
                              .threads = settings.threads});
  std::fprintf(stderr, "[vcm] curvatures and features done (%.2f s): %lld edge, %lld corner, %lld boundary points\n",
               seconds_since(start), static_cast<long long>(output.features.edge.sum()),
               static_cast<long long>(output.features.corner.sum()), static_cast<long long>(output.features.boundary.sum()));
  warn_if_mostly_features(output.features);
  // Edge points take the normal of the face they lie on (crease_normals.h).
  fit.normals = crease_normals(points, fit.normals, output.features.edge, r, {.threads = settings.threads});
  Features& flags = output.features;  // into input order, as the table
  flags.edge = flags.edge(rank).eval();
  flags.corner = flags.corner(rank).eval();
  flags.boundary = flags.boundary(rank).eval();
  flags.edge_directions = flags.edge_directions(rank, Eigen::all).eval();
  flags.edge_scores = flags.edge_scores(rank).eval();
  flags.border_samples = flags.border_samples(rank).eval();
  fill_table(settings, input_points, rank, vcm, analysis, fit.normals, &curvatures, output);
  return output;
}

}  // namespace

EstimateOutput run_estimate_pipeline(const EstimateSettings& settings, const Points& points) {
  // Every stage reads the neighbours of each point: with the points in Morton order those reads
  // are close in memory (1M points: 27.1 s -> 22.2 s end to end). The table is gathered back
  // into input order. Results differ from an unsorted run by floating-point summation order and,
  // where neighbours tie exactly in distance (grids), by which tied neighbour a k-nearest rule
  // keeps: ties go by Morton position, which depends on the input order only for points closer
  // than 2^-21 of the bounding box (equal Morton codes, ordered by row).
  const std::vector<std::uint32_t> order = spatial_order(points);
  std::vector<std::uint32_t> rank(order.size());
  Points sorted(points.rows(), 3);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 16384), [&](const tbb::blocked_range<std::size_t>& ranks) {
    for (std::size_t k = ranks.begin(); k != ranks.end(); ++k) {
      sorted.row(static_cast<Eigen::Index>(k)) = points.row(order[k]);
      rank[order[k]] = static_cast<std::uint32_t>(k);
    }
  });
  return estimate_sorted(settings, points, sorted, rank);
}

}  // namespace vcm::cli
