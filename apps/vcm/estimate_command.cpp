// apps/vcm/estimate_command.cpp — the main job: points → V(p) → convolution → eigen-analysis →
// one output row per input point (field names in conventions.md).
#include "estimate_command.h"

#include "progress.h"
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/errors.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"

#include <tbb/global_control.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace vcm::cli {
namespace {

struct EstimateSettings {
  std::string input, output;
  double offset_radius = 0.0;       // 0 = derive
  double convolution_radius = 0.0;  // 0 = derive
  std::string kernel = "ball";
  int neighbor_count = 50;
  int threads = 0;
  bool raw_vcm = false;
  bool ascii = false;
};

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

// Fail before the computation, not after it: the output must be .ply/.csv in a writable folder.
void check_output_path(const std::string& output) {
  const std::string extension = lower_extension(output);
  if (extension != ".ply" && extension != ".csv")
    throw std::invalid_argument("--output: '" + output + "' must end in .ply or .csv");
  std::filesystem::path folder = std::filesystem::path(output).parent_path();
  if (folder.empty()) folder = ".";
  if (!std::filesystem::is_directory(folder))
    throw OutputError(output + ": cannot write (folder '" + folder.string() + "' does not exist)");
  if (access(folder.c_str(), W_OK) != 0)
    throw OutputError(output + ": cannot write (folder '" + folder.string() + "' is not writable)");
}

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
  check_output_path(settings.output);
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

  std::vector<OutputColumn> columns;
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "l1", "l2", "l3", "edge_score"}) columns.push_back({name});
  if (settings.raw_vcm)
    for (const char* name : {"vxx", "vxy", "vxz", "vyy", "vyz", "vzz"}) columns.push_back({name});
  Eigen::MatrixXd table(points.rows(), static_cast<Eigen::Index>(columns.size()));
  table.leftCols(3) = points;
  table.middleCols(3, 3) = analysis.normals;
  table.middleCols(6, 3) = analysis.eigenvalues;
  table.col(9) = analysis.edge_scores;
  if (settings.raw_vcm) {
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Covariance& v = vcm[static_cast<std::size_t>(i)];
      table.row(i).segment(10, 6) << v(0, 0), v(0, 1), v(0, 2), v(1, 1), v(1, 2), v(2, 2);
    }
  }
  write_point_cloud(settings.output, columns, table, {.ascii = settings.ascii});
  std::fprintf(stderr, "[vcm] wrote %s (%.2f s total)\n", settings.output.c_str(), seconds_since(start));
  return 0;
}

}  // namespace

std::function<int()> add_estimate_command(CLI::App& app) {
  auto settings = std::make_shared<EstimateSettings>();
  CLI::App* command = app.add_subcommand("estimate", "Normals, eigenvalues and edge scores of every point (paper §2–§7)");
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
  command->add_flag("--raw-vcm", settings->raw_vcm, "Also write the unconvolved V(p) as vxx vxy vxz vyy vyz vzz");
  command->add_flag("--ascii", settings->ascii, "Write ASCII PLY instead of binary");
  return [settings] { return run_estimate(*settings); };
}

}  // namespace vcm::cli
