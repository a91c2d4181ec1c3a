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
//
// Shared by K processes (FileEstimateOptions::processes; the CLI's `mpirun`, docs/scale.md):
// every process makes passes 1 to 3 over the whole input (the count, the sample, the radii and
// the tile plan are then the same everywhere), but buckets and keeps only the points of its own
// tiles and their halos (the tiles dealt by sample count, deterministically); each estimates its
// tiles, sends their rows to process 0, which merges every tile's rows into the output. A
// process's memory is then one tile's, and its temporary disk the binary copy plus its tiles.
#pragma once

#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/estimate.h"

#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace vcm {

/// The processes that share one estimate_file() run, as it needs them (the CLI implements it over
/// MPI). Every process calls agree() and same_everywhere() at the same steps, in the same order;
/// send() is called by processes 1..size()-1 only, receive() by process 0 only.
class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int size() const = 0;
  /// Collective, at the end of each step: returns if no process failed (`failure` empty on
  /// every one); else throws, on every process, the lowest failing process's error.
  virtual void agree(std::exception_ptr failure) const = 0;
  /// Collective: whether every process passed the same value.
  [[nodiscard]] virtual bool same_everywhere(std::uint64_t value) const = 0;
  /// From this process to process 0, in order.
  virtual void send(const std::vector<char>& message) const = 0;
  /// On process 0: the next message that process `from` sent.
  [[nodiscard]] virtual std::vector<char> receive(int from) const = 0;
};

/// How estimate_file() runs.
struct FileEstimateOptions {
  std::string temp_dir;               //!< where the run's temporary folder goes; "" = the output's folder
  std::size_t chunk_points = 1 << 20;  //!< points per chunk of each pass (24 bytes each, plus a k-d tree)
  std::size_t buffer_bytes = 64 << 20;  //!< the tiles' write buffers together, and the merge's read buffers
  std::size_t tiles_at_once = 1;      //!< tiles estimated at the same time, sharing the threads (memory: that many tiles')
  WriteOptions write;                 //!< the output's encoding
  std::function<bool()> interrupted;  //!< polled between chunks, tiles and within stages; true stops the run
  /// Several processes share the run (nullptr: this one alone), which makes the tiles of one
  /// process: fewer tiles than processes leave some idle (tiles.h: shared_tile_count() says
  /// how many share well). Only process 0 writes the
  /// output; on the others `output` only names the format. A process other than 0 whose
  /// temp_dir is "" and whose machine lacks the output's folder uses the system's temporary folder.
  const ProcessGroup* processes = nullptr;
};

/// What estimate_file() did.
struct FileEstimateSummary {
  std::uint64_t point_count = 0;
  std::size_t tile_count = 0;         //!< all the processes' tiles
  double halo = 0.0;                  //!< the halo width
  double processed_per_owned = 0.0;   //!< points processed (owned + halo) per point owned, all the processes' tiles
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
