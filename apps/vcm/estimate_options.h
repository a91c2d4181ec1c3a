// apps/vcm/estimate_options.h — the options of `vcm estimate` and `vcm segment` on the command
// line, and their translation into vcm::EstimateOptions (include/vcm/pipeline/estimate.h), which
// runs the pipeline: the CLI is parsing, I/O and one call.
#pragma once

#include "memory_budget.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/pipeline/estimate.h"
#include "vcm/pipeline/estimate_file.h"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <cstdint>
#include <memory>
#include <string>

namespace vcm::cli {

/// The options of `vcm estimate` beyond INPUT and -o, as parsed (0 = derive from the data).
struct EstimateSettings {
  double offset_radius = 0.0;       //!< -R; 0 = derived
  double convolution_radius = 0.0;  //!< -r; 0 = derived
  std::string kernel = "ball";      //!< ball | hat | knn
  std::string curvature = "auto";   //!< auto | fit | vcm
  int neighbor_count = 50;          //!< -k of --kernel knn
  int robust_neighbors = 0;         //!< --robust K; 0 = off
  int threads = 0;                  //!< 0 = all cores
  double threshold = 0.0;           //!< -T; 0 = from min_angle
  double min_angle = 30.0;          //!< degrees
  bool edges_only = false;
  bool raw_vcm = false;
  bool normals_only = false;
  bool ascii = false;               //!< ASCII PLY
  std::string method = "exact";     //!< exact | monte-carlo | monte-carlo-paper
  std::int64_t samples = 0;         //!< --samples; 0 = the method's default
  std::uint64_t seed = 1;           //!< --seed
  int dimension = 3;                //!< --dimension D: read the first D coordinates
  std::uint64_t tile_points = 0;    //!< --tile-points N; 0 = in one piece (or as --max-memory decides)
  std::string max_memory;           //!< --max-memory SIZE; empty = against the available memory
  bool out_of_core = false;         //!< --out-of-core: stream through --temp-dir whatever the size
  std::string temp_dir;             //!< --temp-dir DIR; empty = the output's folder
  int tiles_at_once = 0;            //!< --tiles-at-once K (out of core); 0 = as the memory plan decides
};

/// Registers the INPUT positional and -o,--output, as every cloud-to-cloud subcommand takes them.
void add_input_output_options(CLI::App& command, std::string& input, std::string& output);

/// Registers every option shared by `estimate` and `segment` (all but INPUT, -o and the
/// estimate-only ones), writing into `settings`.
void add_estimate_options(CLI::App& command, EstimateSettings& settings);

/// Registers --method, --samples, --seed and --dimension (`vcm estimate` only).
void add_any_dimension_options(CLI::App& command, EstimateSettings& settings);

/// Registers --tile-points, --max-memory, --out-of-core and --temp-dir (`vcm estimate` only).
void add_tile_options(CLI::App& command, EstimateSettings& settings);

/// The library's options for `settings`, reporting on stderr: each log line as "[vcm] <line>",
/// progress bars when stderr is a terminal.
[[nodiscard]] EstimateOptions library_options(const EstimateSettings& settings);

/// What estimate_file() is given for an out-of-core plan (one process or under mpirun): the
/// temporary folder, the chunks and buffers of the plan, --tiles-at-once (else the plan's), the
/// output's encoding, and the interruption check of interrupt_handler.h.
[[nodiscard]] FileEstimateOptions file_estimate_options(const EstimateSettings& settings, const MemoryPlan& plan);

/// Caps every TBB parallel stage at `threads` while the returned object lives (0: all cores, null).
[[nodiscard]] std::unique_ptr<tbb::global_control> limit_threads(int threads);

/// read_point_cloud(input), then "[vcm] read N points from INPUT" on stderr.
[[nodiscard]] PointCloud read_input_cloud(const std::string& input);

/// The first D coordinates of `input`: a .csv by column names (x0..x{D−1}, or x y [z] for D ≤ 3),
/// other formats (D ≤ 3) through read_point_cloud. vcm::InputError naming the file and line, or
/// with fewer than 4 points; std::invalid_argument for D > 3 without a .csv.
[[nodiscard]] PointsNd read_input_coordinates(const std::string& input, int dimension);

}  // namespace vcm::cli
