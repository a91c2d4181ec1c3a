// apps/vcm/estimate_any_dimension.h — `vcm estimate` for planar clouds, clouds in R^d (d > 3) and
// the Monte-Carlo VCM in 3D (paper §3.1, §2.1; docs/method.md "Monte-Carlo VCM", "Planar curves").
//
// In: the parsed estimate options plus --method, --samples, --seed, --dimension. Out: one row per
// input point written to the output file. D = 2: x y nx ny l1 l2 k edge_score corner (exact VCM by
// default). D = 3 with a Monte-Carlo method: the columns of the exact pipeline, with --raw-vcm also
// vxx vxy vxz vyy vyz vzz (the Monte-Carlo V(p), unconvolved). D > 3: x0.. n0.. l1..lD edge_score
// (Monte-Carlo only), read from a CSV with columns x0..x{D−1}. --raw-vcm and --edges-only with
// D ≠ 3: usage error (exit 1) naming the option.
#pragma once

#include "estimate_pipeline.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace vcm::cli {

/// The options that select the estimator and the dimension.
struct AnyDimensionSettings {
  std::string method = "exact";  //!< exact | monte-carlo (rays, ray_vcm.h) | monte-carlo-paper (Fig. 3)
  std::int64_t samples = 0;      //!< rays per point (monte-carlo; 0 = 256) or steps N (monte-carlo-paper; 0 = 1000 #P)
  std::uint64_t seed = 1;        //!< generator seed: the same seed gives the same output for any --threads
  int dimension = 3;             //!< D: read the first D coordinates
};

/// Registers --method, --samples, --seed and --dimension on `command`.
void add_any_dimension_options(CLI::App& command, AnyDimensionSettings& settings);

/// True when the exact 3D pipeline does not apply (D ≠ 3 or a Monte-Carlo method).
[[nodiscard]] bool uses_any_dimension_path(const AnyDimensionSettings& settings);

/// Reads `input`, estimates, writes `output`; returns the exit code (0). Throws like the exact
/// pipeline: std::invalid_argument (usage, 1), vcm::InputError (2), vcm::OutputError (3).
int run_estimate_any_dimension(const std::string& input, const std::string& output, const EstimateSettings& settings,
                               const AnyDimensionSettings& any);

}  // namespace vcm::cli
