// include/vcm/pipeline/estimate_file.h — estimate() from a file to a file, out of core: for clouds
// larger than memory (docs/scale.md, "Out of core").
//
// In: an input cloud file (read_point_chunks.h), an output path (write_point_cloud.h), the
// EstimateOptions with tile_points (the most points a tile owns), and a folder for temporary
// files. Out: the output file, one row per input point in input order, with the columns and the
// values that estimate_tiles() gives (tiles.h: the in-core estimates up to summation order); the
// memory in use is about one tile's, whatever the cloud's size.
//
// The passes, each over a file read in chunks:
//   1. the input is parsed once into a binary copy of its x y z; the count, the centroid, the
//      bounding box and a sample chosen by coordinate hash (order-independent) are kept;
//   2. if a radius is to be derived, the distances of the probes (default_radii.h: probe_rows)
//      to their 50th nearest sample, merged over the chunks: the radii, as estimate() derives
//      them from the whole cloud;
//   3. the tiles are planned on the sample (a k-d split by count), every point goes to the file
//      of the tile that owns it and to those of the tiles whose region lies within the halo
//      (halo_width()), and the probes' ball counts are summed over the chunks;
//   4. each tile is read, estimated alone with the whole cloud's context, and its owned rows
//      written with their input row;
//   5. the tiles' rows are merged by input row into the output, which is written through a
//      temporary name and renamed at the end (PointCloudWriter).
// The temporary folder is removed on success, on error and on interruption.
#pragma once

#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/estimate.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vcm {

/// How estimate_file() runs.
struct FileEstimateOptions {
  std::string temp_dir;               //!< where the run's temporary folder goes; "" = the output's folder
  std::size_t chunk_points = 1 << 20;  //!< points per chunk of each pass (24 bytes each, plus a k-d tree)
  std::size_t buffer_bytes = 64 << 20;  //!< the tiles' write buffers together, and the merge's read buffers
  WriteOptions write;                 //!< the output's encoding
  std::function<bool()> interrupted;  //!< polled between chunks, tiles and within stages; true stops the run
};

/// What estimate_file() did.
struct FileEstimateSummary {
  std::uint64_t point_count = 0;
  std::size_t tile_count = 0;
  double halo = 0.0;                  //!< the halo width
  double processed_per_owned = 0.0;   //!< points processed (owned + halo) per point owned
  double offset_radius = 0.0, convolution_radius = 0.0;
  std::vector<std::string> warnings;  //!< as estimate() gives them
};

/// Estimates a cloud file into an output file, out of core.
///
/// @param[in] input         cloud file (the formats of read_point_cloud.h)
/// @param[in] output        .ply, .csv, .pcd or .las
/// @param[in] options       as for estimate(), tile_points required; the exact method in 3D, no
///                          δ-VCM, no Kernel::Knn (its reach is the whole cloud's k-th neighbour
///                          distance, which a pass in chunks does not give)
/// @param[in] file_options  the temporary folder, chunk size, output encoding, interruption
/// @throws std::invalid_argument for options estimate() refuses or that are not available here;
///         vcm::InputError for the input (estimate() on its points throws nothing else: the
///         checks of check_points are made on the chunks); vcm::OutputError for the output or
///         the temporary folder ("cannot write ... (No space left on device)"); vcm::Interrupted.
///         The output is then not created or changed, and no temporary file is left.
FileEstimateSummary estimate_file(const std::string& input, const std::string& output, const EstimateOptions& options,
                                  const FileEstimateOptions& file_options = {});

}  // namespace vcm
