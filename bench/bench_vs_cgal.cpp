// bench/bench_vs_cgal.cpp — vcm against CGAL's VCM normal estimation, on the same clouds, in one
// process.
//
// For every size N (--sizes) the regular icosahedron of circumradius 1 is sampled with N points
// (vcm::sample_icosahedron, the paper's §7.3.1 shape), and for every pair (R, r) (--pairs) two
// pipelines that both end in one unoriented normal per point are run and timed (steady_clock):
//   (a) vcm:  compute_vcm(R) → convolve(r, Kernel::Ball) → analyze        (--threads threads)
//   (b) CGAL: CGAL::compute_vcm(points, covariances, R, r) — the Voronoi cell ∩ ball, the ball
//       discretised by 20 planes, then summed over the points within r, the same sum as
//       Kernel::Ball — followed by the largest eigenvector of each matrix with
//       CGAL::Default_diagonalize_traits. That is exactly what CGAL::vcm_estimate_normals runs
//       (vcm_estimate_normals_internal in <CGAL/vcm_estimate_normals.h>); calling its two steps
//       directly times them apart and needs no point-with-normal range. CGAL runs on one thread.
// It prints, per size and pair, a table of stages (wall seconds, resident memory before, peak
// resident memory, the peak's increase over the memory before), the ratio CGAL/vcm, and the mean
// and largest unoriented angle acos(|n1·n2|) between the vcm and CGAL normals and between each
// and the true face normal; then one summary line per (N, R, r).
//
// Memory: VmRSS and VmHWM from /proc/self/status. Before each stage the peak is reset by writing
// "5" to /proc/self/clear_refs (Linux ≥ 4.0), so a stage's peak is its own; where that is refused
// the peak is the process's so far, and a stage that stays below an earlier peak shows "n/a".
// Freed memory is handed back (malloc_trim) between stages. Separate processes measured with
// /usr/bin/time -v give cleaner peaks (no allocator state carried over from the other pipeline).
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"
#include "vcm/sample/sample_icosahedron.h"

#include <CGAL/Default_diagonalize_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/vcm_estimate_normals.h>
#include <CGAL/version.h>
#include <CLI/CLI.hpp>
#include <malloc.h>  // malloc_trim (glibc)

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalCovariance = std::array<double, 6>;  // xx, xy, xz, yy, yz, zz (CGAL's layout)
using CgalDiagonalize = CGAL::Default_diagonalize_traits<double, 3>;

constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();

// ----------------------------------------------------------------------------------------------
// Command line

/// One (offset radius R, convolution radius r) pair of --pairs.
struct RadiusPair {
  double offset_radius;
  double convolution_radius;
};

double parse_positive(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(what + ": '" + text + "' is not a positive number");
  return value;
}

/// "0.2:0.1,20:0.1" → {(0.2, 0.1), (20, 0.1)}.
std::vector<RadiusPair> parse_pairs(const std::string& text) {
  std::vector<RadiusPair> pairs;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos)
      throw std::invalid_argument("--pairs: '" + item + "' is not of the form R:r");
    pairs.push_back({parse_positive(item.substr(0, colon), "--pairs R"),
                     parse_positive(item.substr(colon + 1), "--pairs r")});
  }
  if (pairs.empty()) throw std::invalid_argument("--pairs: no pair given");
  return pairs;
}

// ----------------------------------------------------------------------------------------------
// Memory and time

/// A field of /proc/self/status ("VmRSS:", "VmHWM:") in MiB, NaN where it cannot be read.
double status_mib(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size())) / 1024.0;  // "… kB"
  return kNotAvailable;
}

/// Resets VmHWM to the current resident size; false where the kernel refuses.
bool reset_peak_rss() {
  std::ofstream clear_refs("/proc/self/clear_refs");
  clear_refs << "5";
  clear_refs.close();
  return !clear_refs.fail();
}

/// One measured stage of a pipeline.
struct StageResult {
  std::string name;
  double seconds = 0;
  double rss_before_mib = 0;
  double peak_mib = 0;           //!< VmHWM after the stage (its own peak when the reset works)
  double peak_increase_mib = 0;  //!< peak − rss_before; NaN when the peak is an earlier stage's
};

/// Runs `work` once and measures it. `peak_resettable`: whether reset_peak_rss() works here.
template <class Work>
StageResult measure_stage(const std::string& name, bool peak_resettable, Work&& work) {
  malloc_trim(0);  // hand back what earlier stages freed, so "before" is what is live
  StageResult stage;
  stage.name = name;
  stage.rss_before_mib = status_mib("VmRSS:");
  if (peak_resettable) reset_peak_rss();
  const double peak_before = status_mib("VmHWM:");
  const auto start = std::chrono::steady_clock::now();
  work();
  const auto stop = std::chrono::steady_clock::now();
  stage.seconds = std::chrono::duration<double>(stop - start).count();
  stage.peak_mib = status_mib("VmHWM:");
  const bool own_peak = peak_resettable || stage.peak_mib > peak_before;
  stage.peak_increase_mib = own_peak ? stage.peak_mib - stage.rss_before_mib : kNotAvailable;
  return stage;
}

/// The stages of one pipeline and their totals.
struct PipelineResult {
  std::string name;  //!< "vcm" or "CGAL"
  std::vector<StageResult> stages;
  double seconds() const {
    double total = 0;
    for (const StageResult& stage : stages) total += stage.seconds;
    return total;
  }
  double peak_mib() const {
    double peak = 0;
    for (const StageResult& stage : stages) peak = std::max(peak, stage.peak_mib);
    return peak;
  }
  /// Peak of the pipeline above the memory live before its first stage.
  double peak_increase_mib() const {
    double increase = kNotAvailable;
    for (const StageResult& stage : stages)
      if (!std::isnan(stage.peak_increase_mib))
        increase = std::isnan(increase)
                       ? stage.peak_mib - stages.front().rss_before_mib
                       : std::max(increase, stage.peak_mib - stages.front().rss_before_mib);
    return increase;
  }
};

// ----------------------------------------------------------------------------------------------
// The two pipelines

/// (a) vcm: compute_vcm → convolve (ball) → analyze. Returns the normals in `normals`.
PipelineResult run_vcm(const vcm::Points& points, const RadiusPair& radii, int threads,
                       vcm::CellMethod cell_method, bool peak_resettable, vcm::Points& normals) {
  PipelineResult pipeline{"vcm", {}};
  vcm::VoronoiCovarianceOptions covariance_options;
  covariance_options.threads = threads;
  covariance_options.cell_method = cell_method;
  vcm::ConvolveOptions convolve_options;
  convolve_options.kernel = vcm::Kernel::Ball;
  convolve_options.threads = threads;
  vcm::AnalyzeOptions analyze_options;
  analyze_options.threads = threads;

  vcm::CovarianceList covariances, convolved;
  pipeline.stages.push_back(measure_stage("vcm compute_vcm (exact cell and ball)", peak_resettable, [&] {
    covariances = vcm::compute_vcm(points, radii.offset_radius, covariance_options);
  }));
  pipeline.stages.push_back(measure_stage("vcm convolve (Kernel::Ball)", peak_resettable, [&] {
    convolved = vcm::convolve(points, covariances, radii.convolution_radius, convolve_options);
  }));
  vcm::CovarianceList().swap(covariances);  // freed outside the timed stages
  pipeline.stages.push_back(measure_stage("vcm analyze (eigenpairs)", peak_resettable, [&] {
    normals = vcm::analyze(points, convolved, analyze_options).normals;
  }));
  return pipeline;
}

/// (b) CGAL: CGAL::compute_vcm (VCM + ball convolution) → largest eigenvector, as
/// CGAL::vcm_estimate_normals does. `cgal_points` is the cloud already copied to Point_3.
PipelineResult run_cgal(const std::vector<CgalKernel::Point_3>& cgal_points, const RadiusPair& radii,
                        bool peak_resettable, vcm::Points& normals) {
  PipelineResult pipeline{"CGAL", {}};
  std::vector<CgalCovariance> covariances;
  pipeline.stages.push_back(
      measure_stage("CGAL compute_vcm (20-plane cell and ball, ball conv.)", peak_resettable, [&] {
        CGAL::compute_vcm(cgal_points, covariances, radii.offset_radius, radii.convolution_radius);
      }));
  pipeline.stages.push_back(measure_stage("CGAL largest eigenvector (normals)", peak_resettable, [&] {
    normals.resize(static_cast<Eigen::Index>(covariances.size()), 3);
    for (std::size_t i = 0; i < covariances.size(); ++i) {
      std::array<double, 3> normal = {0, 0, 0};
      CgalDiagonalize::extract_largest_eigenvector_of_covariance_matrix(covariances[i], normal);
      normals.row(static_cast<Eigen::Index>(i)) << normal[0], normal[1], normal[2];
    }
  }));
  return pipeline;
}

// ----------------------------------------------------------------------------------------------
// Normal agreement

/// Unoriented angle in degrees between two directions of any length: acos(|a·b| / (|a||b|)).
double unoriented_angle_degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double cosine = std::abs(a.dot(b)) / (a.norm() * b.norm());
  return std::acos(std::min(1.0, cosine)) * 180.0 / M_PI;
}

/// The 20 outward face normals of sample_icosahedron's icosahedron (vertices (0, ±1, ±φ) and
/// cyclic): the directions of the dual dodecahedron's vertices, (±1, ±1, ±1) and the cyclic
/// permutations of (0, ±φ, ±1/φ).
std::vector<Eigen::Vector3d> icosahedron_face_normals() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> normals;
  for (const double x : {-1.0, 1.0})
    for (const double y : {-1.0, 1.0})
      for (const double z : {-1.0, 1.0}) normals.push_back(Eigen::Vector3d(x, y, z).normalized());
  for (const double a : {-phi, phi})
    for (const double b : {-1.0 / phi, 1.0 / phi}) {
      normals.push_back(Eigen::Vector3d(0, a, b).normalized());
      normals.push_back(Eigen::Vector3d(a, b, 0).normalized());
      normals.push_back(Eigen::Vector3d(b, 0, a).normalized());
    }
  return normals;
}

/// The normal of the face nearest to `point`: the largest n·p (the faces are equidistant from 0).
Eigen::Vector3d face_normal_of(const std::vector<Eigen::Vector3d>& face_normals,
                               const Eigen::Vector3d& point) {
  return *std::max_element(
      face_normals.begin(), face_normals.end(),
      [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.dot(point) < b.dot(point); });
}

/// Mean and largest angle between the rows of `first` and `second`.
struct AngleSummary {
  double mean_degrees = kNotAvailable;
  double max_degrees = kNotAvailable;
};

AngleSummary compare_normals(const vcm::Points& first, const vcm::Points& second) {
  AngleSummary summary;
  if (first.rows() == 0 || first.rows() != second.rows()) return summary;
  double sum = 0, largest = 0;
  for (Eigen::Index i = 0; i < first.rows(); ++i) {
    const double angle = unoriented_angle_degrees(first.row(i).transpose(), second.row(i).transpose());
    sum += angle;
    largest = std::max(largest, angle);
  }
  summary.mean_degrees = sum / static_cast<double>(first.rows());
  summary.max_degrees = largest;
  return summary;
}

// ----------------------------------------------------------------------------------------------
// Output

std::string format_number(double value, int decimals) {
  if (std::isnan(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void print_stage_table(const std::vector<const PipelineResult*>& pipelines) {
  std::printf("  %-54s %10s %12s %10s %14s\n", "stage", "wall s", "RSS before", "peak", "peak increase");
  std::printf("  %-54s %10s %12s %10s %14s\n", "", "", "MiB", "MiB", "MiB");
  for (const PipelineResult* pipeline : pipelines) {
    for (const StageResult& stage : pipeline->stages)
      std::printf(
          "  %-54s %10s %12s %10s %14s\n", stage.name.c_str(), format_number(stage.seconds, 3).c_str(),
          format_number(stage.rss_before_mib, 1).c_str(), format_number(stage.peak_mib, 1).c_str(),
          format_number(stage.peak_increase_mib, 1).c_str());
    const std::string total_name = pipeline->name + " total";
    std::printf("  %-54s %10s %12s %10s %14s\n", total_name.c_str(),
                format_number(pipeline->seconds(), 3).c_str(),
                format_number(pipeline->stages.front().rss_before_mib, 1).c_str(),
                format_number(pipeline->peak_mib(), 1).c_str(),
                format_number(pipeline->peak_increase_mib(), 1).c_str());
  }
}

/// One line of the closing summary.
struct SummaryRow {
  std::size_t point_count;
  RadiusPair radii;
  double vcm_seconds, cgal_seconds, vcm_peak_mib, cgal_peak_mib;
  AngleSummary vcm_vs_cgal, vcm_vs_face, cgal_vs_face;
};

void print_summary(const std::vector<SummaryRow>& rows) {
  std::printf(
      "\n== Summary (wall s; peak MiB = VmHWM of the stage with the highest peak; angles: mean "
      "unoriented, degrees) ==\n");
  std::printf("%9s %7s %7s %10s %10s %9s %10s %10s %11s %11s %11s\n", "N", "R", "r", "vcm s", "CGAL s",
              "CGAL/vcm", "vcm MiB", "CGAL MiB", "vcm~CGAL", "vcm~face", "CGAL~face");
  for (const SummaryRow& row : rows)
    std::printf("%9zu %7g %7g %10s %10s %9s %10s %10s %11s %11s %11s\n", row.point_count,
                row.radii.offset_radius, row.radii.convolution_radius,
                format_number(row.vcm_seconds, 3).c_str(), format_number(row.cgal_seconds, 3).c_str(),
                format_number(row.cgal_seconds / row.vcm_seconds, 2).c_str(),
                format_number(row.vcm_peak_mib, 1).c_str(), format_number(row.cgal_peak_mib, 1).c_str(),
                format_number(row.vcm_vs_cgal.mean_degrees, 3).c_str(),
                format_number(row.vcm_vs_face.mean_degrees, 3).c_str(),
                format_number(row.cgal_vs_face.mean_degrees, 3).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vcm vs CGAL::compute_vcm + eigen-analysis (= CGAL::vcm_estimate_normals) on the "
      "sampled unit icosahedron"};
  std::vector<std::size_t> sizes = {100000, 200000, 1000000};
  std::string pairs_text = "0.2:0.1,20:0.1";
  std::size_t skip_cgal_above = std::numeric_limits<std::size_t>::max();
  int threads = 0;
  unsigned seed = 1;
  double noise = 0.0;
  app.add_option("--sizes", sizes, "point counts N, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--pairs", pairs_text, "R:r pairs (offset:convolution radius), comma-separated")
      ->capture_default_str();
  app.add_option("--skip-cgal-above", skip_cgal_above,
                 "run CGAL only for N <= this (CGAL takes ~300 s at 1M points); default: always");
  app.add_option("--threads", threads, "vcm threads, 0 = all cores (CGAL is sequential)")
      ->capture_default_str();
  std::string cell_method_name = "delaunay";
  app.add_option("--cell-method", cell_method_name,
                 "how vcm finds each cell: delaunay (global CGAL triangulation) or certified "
                 "(nearest-neighbour certificate)")
      ->check(CLI::IsMember({"delaunay", "certified"}))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of sample_icosahedron")->capture_default_str();
  app.add_option("--noise", noise, "radius of the ball noise added to each point (§7.3.1)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const vcm::CellMethod cell_method =
      cell_method_name == "certified" ? vcm::CellMethod::Certified : vcm::CellMethod::Delaunay;
  std::printf("vcm cell method: %s\n", cell_method_name.c_str());
  std::vector<RadiusPair> pairs;
  try {
    pairs = parse_pairs(pairs_text);
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }

  const bool peak_resettable = reset_peak_rss();
  std::printf("bench_vs_cgal: unit icosahedron (circumradius 1), seed %u, noise %g\n", seed, noise);
  std::printf(
      "vcm: compute_vcm + convolve(Kernel::Ball) + analyze, threads %d (%s; %u hardware threads)\n",
      threads, threads == 0 ? "all cores" : "as given", std::thread::hardware_concurrency());
  std::printf(
      "CGAL %s: CGAL::compute_vcm(points, cov, R, r) + Default_diagonalize_traits::"
      "extract_largest_eigenvector_of_covariance_matrix,\n"
      "  i.e. the pipeline of CGAL::vcm_estimate_normals; 1 thread; diagonalisation by %s; "
      "input copied to Point_3 beforehand (not timed)\n",
      CGAL_VERSION_STR,
#ifdef CGAL_EIGEN3_ENABLED
      "Eigen"
#else
      "CGAL's internal Jacobi solver (no CGAL_EIGEN3_ENABLED)"
#endif
  );
#ifndef NDEBUG
  std::printf("WARNING: built without NDEBUG (assertions on): timings are not representative\n");
#endif
  std::printf(
      "memory: /proc/self/status, %s; one process runs both pipelines, so separate runs under "
      "/usr/bin/time -v give cleaner peaks\n",
      peak_resettable ? "peak (VmHWM) reset before each stage via /proc/self/clear_refs"
                      : "peak (VmHWM) cannot be reset here: it is the process's peak so far");
  std::printf(
      "angles: acos(|n1·n2|) in degrees; 'face' = the normal of the nearest icosahedron face "
      "(points near an edge get a blend of two normals from either method)\n");
  std::fflush(stdout);

  const std::vector<Eigen::Vector3d> face_normals = icosahedron_face_normals();
  std::vector<SummaryRow> summary;
  for (const std::size_t point_count : sizes) {
    const vcm::Points points = vcm::sample_icosahedron(point_count, seed, noise);
    vcm::Points true_normals(points.rows(), 3);
    for (Eigen::Index i = 0; i < points.rows(); ++i)
      true_normals.row(i) = face_normal_of(face_normals, points.row(i).transpose()).transpose();
    const bool run_cgal_here = point_count <= skip_cgal_above;
    std::vector<CgalKernel::Point_3> cgal_points;
    if (run_cgal_here) {
      cgal_points.reserve(point_count);
      for (Eigen::Index i = 0; i < points.rows(); ++i)
        cgal_points.emplace_back(points(i, 0), points(i, 1), points(i, 2));
    }

    for (const RadiusPair& radii : pairs) {
      std::printf("\n== N = %zu points, R = %g, r = %g ==\n", point_count, radii.offset_radius,
                  radii.convolution_radius);
      vcm::Points vcm_normals, cgal_normals;
      PipelineResult vcm_run = run_vcm(points, radii, threads, cell_method, peak_resettable, vcm_normals);
      std::optional<PipelineResult> cgal_run;
      if (run_cgal_here) cgal_run = run_cgal(cgal_points, radii, peak_resettable, cgal_normals);

      std::vector<const PipelineResult*> tables = {&vcm_run};
      if (cgal_run) tables.push_back(&*cgal_run);
      print_stage_table(tables);

      SummaryRow row{point_count,
                     radii,
                     vcm_run.seconds(),
                     kNotAvailable,
                     vcm_run.peak_mib(),
                     kNotAvailable,
                     {},
                     compare_normals(vcm_normals, true_normals),
                     {}};
      if (cgal_run) {
        row.cgal_seconds = cgal_run->seconds();
        row.cgal_peak_mib = cgal_run->peak_mib();
        row.vcm_vs_cgal = compare_normals(vcm_normals, cgal_normals);
        row.cgal_vs_face = compare_normals(cgal_normals, true_normals);
        std::printf("  ratio CGAL/vcm wall: %s\n",
                    format_number(row.cgal_seconds / row.vcm_seconds, 2).c_str());
      } else {
        std::printf("  CGAL skipped (N > --skip-cgal-above %zu)\n", skip_cgal_above);
      }
      std::printf(
          "  normals, unoriented angle (deg): vcm~CGAL mean %s max %s | vcm~face mean %s max %s | "
          "CGAL~face mean %s max %s\n",
          format_number(row.vcm_vs_cgal.mean_degrees, 3).c_str(),
          format_number(row.vcm_vs_cgal.max_degrees, 2).c_str(),
          format_number(row.vcm_vs_face.mean_degrees, 3).c_str(),
          format_number(row.vcm_vs_face.max_degrees, 2).c_str(),
          format_number(row.cgal_vs_face.mean_degrees, 3).c_str(),
          format_number(row.cgal_vs_face.max_degrees, 2).c_str());
      std::fflush(stdout);
      summary.push_back(row);
    }
  }
  print_summary(summary);
  return 0;
}
