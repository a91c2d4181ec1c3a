// apps/vcm/estimate_options.cpp — see estimate_options.h.
#include "estimate_options.h"

#include "interrupt_handler.h"

#include "vcm/estimate/features.h"

#include <unistd.h>

#include <chrono>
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

// "\r[vcm] <stage>  42%" at most 10 times a second, when stderr is a terminal (so that logs and
// pipes stay clean); a new line when a stage completes.
StageProgress terminal_progress() {
  if (!isatty(STDERR_FILENO)) return nullptr;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [last](std::string_view stage, std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - *last < std::chrono::milliseconds(100)) return;
    *last = now;
    std::fprintf(stderr, "\r[vcm] %-16.*s %3d%%%s", static_cast<int>(stage.size()), stage.data(),
                 total ? static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total)) : 100,
                 done >= total ? "\n" : "");
    std::fflush(stderr);
  };
}

}  // namespace

void add_input_output_options(CLI::App& command, std::string& input, std::string& output) {
  command.add_option("input", input, "Input cloud: .ply, .xyz/.txt, .csv (header), .off, .pcd, .las (uncompressed)")->required();
  command.add_option("-o,--output", output, "Output file: .ply (binary unless --ascii), .csv, .pcd or .las (1.4, estimates as Extra Bytes)")->required();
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
                     "against outliers (K >= 2, e.g. 30; measured 2-5.4x the plain run's time, docs/benchmarks.md \"Outliers\"; "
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

void add_any_dimension_options(CLI::App& command, EstimateSettings& settings) {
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

void add_tile_options(CLI::App& command, EstimateSettings& settings) {
  CLI::Option* tile_points =
      command.add_option("--tile-points", settings.tile_points,
                         "Process the cloud in tiles of at most N points, each with the halo its estimates need "
                         "(3.5r + max(2R, 1.5r) with R <= r): the same output in less memory (exact method in 3D; "
                         "default: one piece, or tiles when it would not fit, see --max-memory)")
          ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  command.add_option("--max-memory", settings.max_memory,
                     "Peak memory budget, e.g. 4G or 800M: tiles as small as it needs, and out of core (through "
                     "--temp-dir) when the cloud's coordinates and estimates (about 430 bytes a point) do not fit "
                     "either (default: 90% of the available memory; the choice is printed)")
      ->excludes(tile_points);
  command.add_flag("--out-of-core", settings.out_of_core,
                   "Stream the cloud through files in --temp-dir whatever its size: only a tile and a chunk in memory "
                   "(PLY, LAS, XYZ/TXT, CSV, binary PCD input; --max-memory or --tile-points sizes the tiles)");
  command.add_option("--temp-dir", settings.temp_dir,
                     "Folder for the temporary files of an out-of-core run (default: the output's folder); removed at "
                     "the end, on error and on Ctrl-C")
      ->check(CLI::ExistingDirectory);
  command.add_option("--tiles-at-once", settings.tiles_at_once,
                     "Out of core: estimate K tiles at the same time, sharing the threads (memory: K tiles'; "
                     "default: as the memory plan decides, printed)")
      ->check(CLI::Range(1, 64));
}

FileEstimateOptions file_estimate_options(const EstimateSettings& settings, const MemoryPlan& plan) {
  FileEstimateOptions file_options;
  file_options.temp_dir = settings.temp_dir;
  file_options.chunk_points = plan.chunk_points;
  file_options.buffer_bytes = plan.buffer_bytes;
  file_options.tiles_at_once = settings.tiles_at_once > 0 ? static_cast<std::size_t>(settings.tiles_at_once) : plan.tiles_at_once;
  file_options.write = {.ascii = settings.ascii};
  file_options.interrupted = [] { return InterruptHandler::interrupted(); };
  return file_options;
}

EstimateOptions library_options(const EstimateSettings& settings) {
  EstimateOptions options;
  if (settings.offset_radius > 0.0) options.offset_radius = settings.offset_radius;
  if (settings.convolution_radius > 0.0) options.convolution_radius = settings.convolution_radius;
  options.kernel = parse_kernel(settings.kernel);
  options.neighbor_count = settings.neighbor_count;
  if (settings.robust_neighbors > 0) options.robust_neighbors = settings.robust_neighbors;
  options.curvature = parse_curvature(settings.curvature);
  if (settings.threshold > 0.0) options.threshold = settings.threshold;
  options.min_angle = settings.min_angle;
  options.edges_only = settings.edges_only;
  options.normals_only = settings.normals_only;
  options.raw_vcm = settings.raw_vcm;
  options.method = parse_method(settings.method);
  if (settings.samples > 0) options.samples = settings.samples;
  options.seed = settings.seed;
  options.threads = settings.threads;
  if (settings.tile_points > 0) options.tile_points = static_cast<std::size_t>(settings.tile_points);
  options.progress = terminal_progress();
  options.log = [](std::string_view line) {
    std::fprintf(stderr, "[vcm] %.*s\n", static_cast<int>(line.size()), line.data());
  };
  return options;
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

}  // namespace vcm::cli
