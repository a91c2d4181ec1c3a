// bench/bench_outliers.cpp — normals on clouds with outliers uniform in the bounding box: plain
// VCM, δ-VCM (compute_robust_vcm, distance to the measure) and PCA on the k nearest samples.
// Prints a Markdown table (docs/benchmarks.md, "Outliers") of the unoriented normal error on the
// inlier points (mean and 95th percentile, degrees) and the time of each method.
//
//   bench_outliers [--count 20000] [--fractions 0.05,0.1,0.25] [--robust-k 30] [--pca-k 30]
//                  [--offset-factor 2] [--lattice 4]
//                  [--r-neighbors 50] [--mesh examples/data/meshes/fandisk.off]
//
// r is derived from the clean cloud (B(p,r) holds ~r-neighbors = 50 samples, as `vcm estimate`
// does) and kept
// for every outlier fraction; R = offset-factor · r; the δ-VCM lattice spacing is r/lattice
// (r/4, as `vcm estimate --robust`).
// Shapes: the paper's icosahedron (circumradius 1) and the mesh, sampled area-uniformly.
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/robust_vcm.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/crease_normals.h"
#include "vcm/estimate/features.h"
#include "vcm/estimate/height_fit_curvature.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/sample/read_triangle_mesh.h"
#include "vcm/sample/sample_mesh.h"
#include "vcm/sample/sample_shapes.h"
#include "vcm/spatial/kd_tree.h"

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using vcm::Points;

struct NormalErrors {
  double mean = 0.0, percentile_95 = 0.0, seconds = 0.0;
};

// Unoriented angle between estimated and true normals on the first #inliers rows, degrees.
NormalErrors normal_errors(const Points& estimated, const Points& truth, double seconds) {
  std::vector<double> angles;
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    const double cosine = std::abs(estimated.row(i).normalized().dot(truth.row(i).normalized()));
    angles.push_back(std::acos(std::min(1.0, cosine)) * 180.0 / std::numbers::pi);
  }
  NormalErrors errors{.seconds = seconds};
  for (const double angle : angles) errors.mean += angle / static_cast<double>(angles.size());
  std::sort(angles.begin(), angles.end());
  errors.percentile_95 = angles[static_cast<std::size_t>(0.95 * static_cast<double>(angles.size() - 1))];
  return errors;
}

double seconds_of(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// PCA normals: the eigenvector of the smallest eigenvalue of the covariance of the k nearest samples.
Points pca_normals(const Points& points, int neighbor_count) {
  const vcm::KdTree tree(points);
  Points normals(points.rows(), 3);
  std::vector<vcm::Neighbor> nearest;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    tree.nearest(points.row(i).transpose(), neighbor_count, nearest);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const vcm::Neighbor& n : nearest) mean += points.row(n.index).transpose();
    mean /= static_cast<double>(nearest.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const vcm::Neighbor& n : nearest) {
      const Eigen::Vector3d arm = points.row(n.index).transpose() - mean;
      covariance += arm * arm.transpose();
    }
    normals.row(i) = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(0).transpose();
  }
  return normals;
}

Points with_box_outliers(const Points& inliers, double fraction, unsigned seed) {
  const auto outliers = static_cast<Eigen::Index>(std::llround(fraction * static_cast<double>(inliers.rows())));
  Points cloud(inliers.rows() + outliers, 3);
  cloud.topRows(inliers.rows()) = inliers;
  const Eigen::RowVector3d low = inliers.colwise().minCoeff(), high = inliers.colwise().maxCoeff();
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Eigen::Index i = inliers.rows(); i < cloud.rows(); ++i)
    for (int axis = 0; axis < 3; ++axis) cloud(i, axis) = low[axis] + unit(generator) * (high[axis] - low[axis]);
  return cloud;
}

struct Settings {
  std::size_t count = 20000;
  std::vector<double> fractions{0.05, 0.10, 0.25};
  int robust_k = 30, pca_k = 30, r_neighbors = 50;
  double offset_factor = 2.0, lattice = 4.0;
  std::string mesh = "examples/data/meshes/fandisk.off";
};

void run_shape(const std::string& name, const vcm::GroundTruthSample& sample, const Settings& settings) {
  const Points& clean = sample.positions;
  const double r = vcm::suggest_radii(clean, settings.r_neighbors).convolution_radius, R = settings.offset_factor * r;
  std::printf("\n### %s, %lld points, R = %.4g, r = %.4g, delta-VCM k = %d (lattice r/%g), PCA k = %d\n\n", name.c_str(),
              static_cast<long long>(clean.rows()), R, r, settings.robust_k, settings.lattice, settings.pca_k);
  std::printf("| outliers | plain VCM e1 mean / 95th (deg) | delta-VCM e1 mean / 95th | plain VCM + fit "
              "mean / 95th | delta-VCM + fit mean / 95th | PCA mean / 95th | time plain / delta / fit / PCA (s) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::vector<double> fractions{0.0};
  fractions.insert(fractions.end(), settings.fractions.begin(), settings.fractions.end());
  for (const double fraction : fractions) {
    const Points cloud = with_box_outliers(clean, fraction, 7);
    auto inlier_rows = [&](const Points& normals) -> Points { return normals.topRows(clean.rows()); };
    Points plain, robust, pca, plain_fit, robust_fit;
    vcm::Analysis plain_analysis, robust_analysis;
    vcm::CovarianceList plain_cells, robust_cells;
    const double plain_seconds = seconds_of([&] {
      plain_cells = vcm::compute_vcm(cloud, R);
      plain_analysis = vcm::analyze(cloud, vcm::convolve(cloud, plain_cells, r));
      plain = plain_analysis.normals;
    });
    const double robust_seconds = seconds_of([&] {
      robust_cells =
          vcm::compute_robust_vcm(cloud, R, {.neighbor_count = settings.robust_k, .grid_spacing = r / settings.lattice});
      robust_analysis = vcm::analyze(cloud, vcm::convolve(cloud, robust_cells, r));
      robust = robust_analysis.normals;
    });
    // The normals `vcm estimate` writes: the reweighted quadric fit in each VCM's frame
    // (height_fit_curvature.h), then the edge points' refit on their own face (crease_normals.h),
    // with the feature test the CLI picks for this R and r.
    const auto n = cloud.rows();
    const vcm::Curvature unused{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Points::Zero(n, 3), Points::Zero(n, 3),
                                Eigen::VectorXd::Zero(n)};
    const vcm::FeatureMeasure measure = R <= r ? vcm::FeatureMeasure::CellAxes : vcm::FeatureMeasure::VoronoiCovariance;
    const auto cli_normals = [&](const vcm::CovarianceList& cells, const vcm::Analysis& analysis) {
      const Points fitted = vcm::height_fit_curvature(cloud, analysis, r, unused).normals;
      const vcm::Features flags = vcm::features(cloud, cells, analysis, r, {.measure = measure});
      return vcm::crease_normals(cloud, fitted, flags.edge, r);
    };
    const double fit_seconds = seconds_of([&] { plain_fit = cli_normals(plain_cells, plain_analysis); });
    robust_fit = cli_normals(robust_cells, robust_analysis);
    const double pca_seconds = seconds_of([&] { pca = pca_normals(cloud, settings.pca_k); });
    const NormalErrors p = normal_errors(inlier_rows(plain), sample.normals, plain_seconds);
    const NormalErrors d = normal_errors(inlier_rows(robust), sample.normals, robust_seconds);
    const NormalErrors c = normal_errors(inlier_rows(pca), sample.normals, pca_seconds);
    const NormalErrors pf = normal_errors(inlier_rows(plain_fit), sample.normals, fit_seconds);
    const NormalErrors df = normal_errors(inlier_rows(robust_fit), sample.normals, fit_seconds);
    std::printf("| %g%% | %.2f / %.2f | %.2f / %.2f | %.2f / %.2f | %.2f / %.2f | %.2f / %.2f | %.1f / %.1f / %.1f / %.1f |\n",
                100.0 * fraction, p.mean, p.percentile_95, d.mean, d.percentile_95, pf.mean, pf.percentile_95, df.mean,
                df.percentile_95, c.mean, c.percentile_95, p.seconds, d.seconds, pf.seconds, c.seconds);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Normal error with outliers uniform in the bounding box: plain VCM, delta-VCM, PCA"};
  Settings settings;
  app.add_option("--count", settings.count, "Inlier samples per shape")->capture_default_str();
  app.add_option("--fractions", settings.fractions, "Outliers, as fractions of the inliers")->delimiter(',');
  app.add_option("--robust-k", settings.robust_k, "k of the delta-VCM")->capture_default_str();
  app.add_option("--pca-k", settings.pca_k, "k of PCA")->capture_default_str();
  app.add_option("--r-neighbors", settings.r_neighbors, "r: B(p,r) holds about this many clean samples")->capture_default_str();
  app.add_option("--offset-factor", settings.offset_factor, "R = factor * r")->capture_default_str();
  app.add_option("--lattice", settings.lattice, "delta-VCM lattice spacing = r / this")->capture_default_str();
  app.add_option("--mesh", settings.mesh, "Second shape: a triangle mesh (OFF/PLY/STL); empty to skip")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::printf("## Normals with outliers uniform in the bounding box (bench/bench_outliers)\n");
  run_shape("icosahedron", vcm::sample_shape(vcm::Shape::Icosahedron, settings.count, {.seed = 3}), settings);
  if (!settings.mesh.empty())
    run_shape(settings.mesh, vcm::sample_mesh(vcm::read_triangle_mesh(settings.mesh), settings.count, {.seed = 3}), settings);
  return 0;
}
