// apps/vcm/estimate_pipeline.h — the `vcm estimate` pipeline, shared by every subcommand that
// starts from the per-point estimates (`estimate`, `segment`):
//   points → V(p) (eq. 2.1) → convolution (eq. 2.2) → eigen-analysis (§6, §7.2)
//          → curvatures (eq. 6.10) and features (§7) → one output row per input point
// (with normals_only, the rows end after the eigen-analysis's fields: x … edge_score).
// In: the parsed options and a cloud. Out: the output columns (conventions.md names, in order), a
// #P by C table, and the radii and feature flags the later stages build on. Messages on stderr.
#pragma once

#include "vcm/estimate/features.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/types.h"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <memory>
#include <string>
#include <vector>

namespace vcm::cli {

/// The options of `vcm estimate` beyond INPUT and -o (0 = derive from the data, printed).
struct EstimateSettings {
  double offset_radius = 0.0;       //!< R of eq. 2.1; 0 = 10 r
  double convolution_radius = 0.0;  //!< r of eq. 2.2; 0 = B(p,r) holds ~50 points
  std::string kernel = "ball";      //!< ball | hat | knn
  std::string curvature = "auto";   //!< auto (fit if R <= r, else vcm) | fit (height_fit_curvature) | vcm (eq. 6.10)
  int neighbor_count = 50;          //!< k of --kernel knn
  int robust_neighbors = 0;         //!< --robust k: δ-VCM with the distance to the measure (k ≥ 2); 0 = off
  int threads = 0;                  //!< 0 = all cores
  double threshold = 0.0;           //!< T; 0 = from min_angle
  double min_angle = 30.0;          //!< degrees; the default T = threshold_for_angle(30°)
  bool edges_only = false;
  bool raw_vcm = false;             //!< also write V(p) (vxx ... vzz)
  bool normals_only = false;        //!< stop after the eigen-analysis: the columns x ... edge_score only
  bool ascii = false;               //!< ASCII PLY
};

/// Registers the INPUT positional and -o,--output, as every cloud-to-cloud subcommand takes them.
void add_input_output_options(CLI::App& command, std::string& input, std::string& output);

/// Registers every estimate option (all but INPUT and -o) on `command`, writing into `settings`.
void add_estimate_options(CLI::App& command, EstimateSettings& settings);

/// Caps every TBB parallel stage at `threads` while the returned object lives (0: all cores, null).
[[nodiscard]] std::unique_ptr<tbb::global_control> limit_threads(int threads);

/// read_point_cloud(input), then "[vcm] read N points from INPUT" on stderr.
[[nodiscard]] PointCloud read_input_cloud(const std::string& input);

/// What the pipeline computed, ready to be written or extended with more columns.
struct EstimateOutput {
  double offset_radius = 0.0;        //!< R used (given or derived)
  double convolution_radius = 0.0;   //!< r used (given or derived)
  Features features;                 //!< the edge / corner / boundary flags (§7)
  std::vector<OutputColumn> columns; //!< conventions.md field names, in output order
  Eigen::MatrixXd table;             //!< #P by columns.size(), row i for points.row(i)
};

/// Runs the pipeline on `points` with `settings`, printing the derived radii, the thresholds and
/// the time of each stage on stderr (progress bars on a terminal).
/// @throws std::invalid_argument naming the parameter on a bad setting or too few points
[[nodiscard]] EstimateOutput run_estimate_pipeline(const EstimateSettings& settings, const Points& points);

}  // namespace vcm::cli
