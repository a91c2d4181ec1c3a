// bench/bench_monte_carlo.cpp — error against time of the two Monte-Carlo VCM estimators (the
// paper's Fig. 3, monte_carlo_vcm; the ray estimator with its control variate, ray_vcm) against
// the exact 3D compute_vcm on a cloud on the unit sphere (docs/experiments/monte_carlo.md).
//
// Prints one CSV row per run: estimator, parameter (steps per point N/#P, or certified rays per
// point M), seconds, relative error √(Σ‖V̂ − V‖²_F / Σ‖V‖²_F); then, on stderr, Fig. 3's
// constant c in error ≈ c/√(N/#P) and the time each estimator needs for 1% error.
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/montecarlo/monte_carlo_vcm.h"
#include "vcm/montecarlo/ray_vcm.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

double relative_error(const vcm::CovarianceListNd& estimate, const vcm::CovarianceList& exact) {
  double error = 0.0, size = 0.0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    error += (estimate[i] - exact[i]).squaredNorm();
    size += exact[i].squaredNorm();
  }
  return std::sqrt(error / size);
}

struct Run {
  double parameter, seconds, error;
};

// Time to reach `target` by log-log interpolation between the runs that bracket it; beyond the
// last run, extrapolated with the slope of the last two (marked).
double time_to_reach(const std::vector<Run>& runs, double target, bool& extrapolated) {
  extrapolated = false;
  for (std::size_t k = 1; k < runs.size(); ++k)
    if (runs[k].error <= target && runs[k - 1].error > target) {
      const double s = std::log(target / runs[k - 1].error) / std::log(runs[k].error / runs[k - 1].error);
      return std::exp(std::log(runs[k - 1].seconds) + s * std::log(runs[k].seconds / runs[k - 1].seconds));
    }
  if (!runs.empty() && runs.front().error <= target) return runs.front().seconds;
  extrapolated = true;
  const Run& a = runs[runs.size() - 2];
  const Run& b = runs.back();
  const double slope = std::log(b.error / a.error) / std::log(b.seconds / a.seconds);  // error ∝ time^slope
  return b.seconds * std::pow(target / b.error, 1.0 / slope);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Monte-Carlo VCM estimators against the exact VCM on the unit sphere"};
  int point_count = 5000, threads = 0;
  double offset_radius = 0.3;
  std::vector<int> steps_per_point = {10, 30, 100, 300, 1000};
  std::vector<int> rays_per_point = {8, 16, 32, 64, 128, 256, 512, 1024};
  app.add_option("--points", point_count, "Points on the unit sphere")->capture_default_str();
  app.add_option("--offset-radius,-R", offset_radius, "R")->capture_default_str();
  app.add_option("--threads", threads, "0 = all cores")->capture_default_str();
  app.add_option("--steps-per-point", steps_per_point, "Fig. 3: N/#P values")->capture_default_str();
  app.add_option("--rays-per-point", rays_per_point, "ray_vcm: M values (M_c = 16 M)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::mt19937 random(2011);
  std::normal_distribution<double> normal;
  vcm::Points sphere(point_count, 3);
  for (int i = 0; i < point_count; ++i) {
    for (int k = 0; k < 3; ++k) sphere(i, k) = normal(random);
    sphere.row(i).normalize();
  }
  const vcm::PointsNd points = sphere;
  const auto now = [] { return std::chrono::steady_clock::now(); };
  const auto seconds = [](auto start, auto end) { return std::chrono::duration<double>(end - start).count(); };

  auto start = now();
  const vcm::CovarianceList exact = vcm::compute_vcm(sphere, offset_radius, {.threads = threads});
  std::fprintf(stderr, "exact compute_vcm: %.3f s (%d points, R = %g)\n", seconds(start, now()), point_count, offset_radius);

  std::printf("estimator,parameter,seconds,relative_error\n");
  std::vector<Run> paper, rays;
  for (const int steps : steps_per_point) {
    start = now();
    const vcm::MonteCarloVcm result = vcm::monte_carlo_vcm(
        points, offset_radius, {.sample_count = static_cast<std::int64_t>(steps) * point_count, .seed = 7, .threads = threads});
    paper.push_back({static_cast<double>(steps), seconds(start, now()), relative_error(result.vcm, exact)});
    std::printf("fig3,%d,%.6f,%.6g\n", steps, paper.back().seconds, paper.back().error);
    std::fflush(stdout);
  }
  for (const int count : rays_per_point) {
    start = now();
    const vcm::CovarianceListNd result = vcm::ray_vcm(points, offset_radius, {.direction_count = count, .seed = 7, .threads = threads});
    rays.push_back({static_cast<double>(count), seconds(start, now()), relative_error(result, exact)});
    std::printf("rays,%d,%.6f,%.6g\n", count, rays.back().seconds, rays.back().error);
    std::fflush(stdout);
  }
  for (const Run& run : paper)
    std::fprintf(stderr, "Fig. 3: N/#P = %5.0f: error %.4f, c = error·sqrt(N/#P) = %.3f\n", run.parameter, run.error,
                 run.error * std::sqrt(run.parameter));
  bool paper_extrapolated = false, rays_extrapolated = false;
  const double paper_time = time_to_reach(paper, 0.01, paper_extrapolated);
  const double ray_time = time_to_reach(rays, 0.01, rays_extrapolated);
  std::fprintf(stderr, "time to 1%% error: Fig. 3 %.4g s%s, rays %.4g s%s, ratio %.1f\n", paper_time,
               paper_extrapolated ? " (extrapolated along its error-time line)" : "", ray_time,
               rays_extrapolated ? " (extrapolated)" : "", paper_time / ray_time);
  return 0;
}
