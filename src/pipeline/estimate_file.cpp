// src/pipeline/estimate_file.cpp — the out-of-core run of include/vcm/pipeline/estimate_file.h:
// five passes over files in a temporary folder, each holding one chunk or one tile in memory;
// shared by several processes, each estimates its own tiles and process 0 merges them all.
#include "vcm/pipeline/estimate_file.h"

#include "common/coordinate_hash.h"
#include "pipeline/estimate_stages.h"
#include "pipeline/report.h"
#include "vcm/errors.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/io/read_point_chunks.h"
#include "vcm/pipeline/tiles.h"
#include "vcm/spatial/kd_tree.h"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

namespace vcm {
namespace {

// The tiles are planned on at most this many points (coordinate-hash sample): 12 MiB.
constexpr std::size_t kSampleCapacity = std::size_t{1} << 19;
// Bytes buffered per tile while the points are bucketed, and read per tile in the merge.
constexpr std::size_t kLeastTileBuffer = std::size_t{1} << 12, kMostTileBuffer = std::size_t{1} << 16;

std::size_t tile_buffer_bytes(std::size_t total, std::size_t tiles) {
  return std::clamp<std::size_t>(total / std::max<std::size_t>(tiles, 1), kLeastTileBuffer, kMostTileBuffer);
}
// The rows of the merge's blocks to the output.
constexpr Eigen::Index kOutputBlockRows = 1 << 15;

[[noreturn]] void fail_temporary(const std::string& path, int error_number) {
  throw OutputError(path + ": cannot write temporary file (" + std::strerror(error_number) + ")");
}

/// A folder "vcm-tmp-XXXXXX" made in a parent folder, removed with everything in it when this
/// object goes away (success, error, interruption).
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& parent) {
    std::string pattern = (parent.empty() ? std::string(".") : parent) + "/vcm-tmp-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr)
      throw OutputError(pattern.substr(0, pattern.size() - 15) + ": cannot make a temporary folder (--temp-dir): " +
                        std::strerror(errno));
    path_ = pattern;
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  [[nodiscard]] std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// A std::FILE that closes itself.
struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_file(const std::string& path, const char* mode) {
  File file(std::fopen(path.c_str(), mode));
  if (!file) fail_temporary(path, errno);
  return file;
}

void write_bytes(std::FILE* file, const void* bytes, std::size_t size, const std::string& path) {
  if (size > 0 && std::fwrite(bytes, 1, size, file) != size) fail_temporary(path, errno != 0 ? errno : EIO);
}

void close_file(File& file, const std::string& path) {
  if (std::fclose(file.release()) != 0) fail_temporary(path, errno);
}

/// Reads `size` bytes; false at the end of the file (an incomplete record is an error).
bool read_bytes(std::FILE* file, void* bytes, std::size_t size, const std::string& path) {
  const std::size_t got = std::fread(bytes, 1, size, file);
  if (got == size) return true;
  if (got == 0 && std::feof(file)) return false;
  throw std::runtime_error(path + ": temporary file cut short");
}

/// The points' x y z in input order, 24 bytes each, read back in chunks.
void for_each_chunk(const std::string& path, std::size_t chunk_points, const std::function<bool()>& interrupted,
                    const std::function<void(const Points&, std::uint64_t first_row)>& visit) {
  const File file = open_file(path, "rb");
  Points chunk(static_cast<Eigen::Index>(chunk_points), 3);
  std::uint64_t first_row = 0;
  for (;;) {
    const std::size_t got = std::fread(chunk.data(), 3 * sizeof(double), chunk_points, file.get());
    if (got == 0) break;
    if (interrupted && interrupted()) throw Interrupted("interrupted");
    if (got == chunk_points) {
      visit(chunk, first_row);
    } else {
      visit(chunk.topRows(static_cast<Eigen::Index>(got)).eval(), first_row);
    }
    first_row += got;
  }
  if (std::ferror(file.get())) throw std::runtime_error(path + ": cannot read temporary file");
}

/// What pass 1 learns about the cloud.
struct CloudSummary {
  std::uint64_t point_count = 0;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = Eigen::Vector3d::Constant(-INFINITY);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), compensation = Eigen::Vector3d::Zero();  // Neumaier
  std::vector<Eigen::Vector3d> sample;  //!< the points of hash below sample_limit
  std::uint64_t sample_limit = ~std::uint64_t{0};

  void add(const Eigen::Vector3d& p) {
    ++point_count;
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
    for (int k = 0; k < 3; ++k) {
      const double total = sum[k] + p[k];
      compensation[k] += std::abs(sum[k]) >= std::abs(p[k]) ? (sum[k] - total) + p[k] : (p[k] - total) + sum[k];
      sum[k] = total;
    }
    // A sample that depends on the points, not their order: the smallest hashes, by halving the
    // limit whenever the sample is full.
    if (detail::coordinate_hash(p.transpose()) >= sample_limit) return;
    sample.push_back(p);
    while (sample.size() > kSampleCapacity) {
      sample_limit /= 2;
      std::erase_if(sample, [&](const Eigen::Vector3d& q) { return detail::coordinate_hash(q.transpose()) >= sample_limit; });
    }
  }
  [[nodiscard]] Eigen::Vector3d centroid() const {
    return (sum + compensation) / static_cast<double>(point_count);
  }
  /// FNV-1a over the count, the box, the sums and the sample: equal clouds, equal fingerprints.
  [[nodiscard]] std::uint64_t fingerprint() const {
    std::uint64_t hash = 1469598103934665603ull;
    const auto mix = [&](const void* data, std::size_t count) {
      const auto* bytes = static_cast<const unsigned char*>(data);
      for (std::size_t k = 0; k < count; ++k) hash = (hash ^ bytes[k]) * 1099511628211ull;
    };
    mix(&point_count, sizeof point_count);
    for (const Eigen::Vector3d* v : {&low, &high, &sum, &compensation}) mix(v->data(), 3 * sizeof(double));
    mix(sample.data(), sample.size() * sizeof(Eigen::Vector3d));
    return hash;
  }
};

/// The tiles' regions: a k-d split of the sample by count. Node k splits at `split` along
/// `axis` (x < split goes to the first child) or, as a leaf, is tile `tile`.
class TilePlan {
 public:
  TilePlan(std::vector<Eigen::Vector3d> sample, std::size_t leaf_sample_count) {
    build(sample, 0, sample.size(), std::max<std::size_t>(leaf_sample_count, 1));
  }

  [[nodiscard]] std::size_t tile_count() const { return tile_count_; }
  /// The sample points in each tile's region: its share of the cloud, to deal the tiles by.
  [[nodiscard]] const std::vector<std::size_t>& sample_counts() const { return sample_counts_; }

  /// The tile that owns p.
  [[nodiscard]] std::size_t owner(const Eigen::Vector3d& p) const {
    std::size_t node = 0;
    while (nodes_[node].tile < 0) node = p[nodes_[node].axis] < nodes_[node].split ? nodes_[node].first : nodes_[node].second;
    return static_cast<std::size_t>(nodes_[node].tile);
  }

  /// Every tile other than `owner` whose region lies within sqrt(squared_width) of p.
  void near(const Eigen::Vector3d& p, double squared_width, std::size_t owner, std::vector<std::size_t>& tiles) const {
    tiles.clear();
    visit(0, p, Eigen::Vector3d::Zero(), squared_width, owner, tiles);
  }

 private:
  struct Node {
    int axis = 0;
    double split = 0.0;
    std::size_t first = 0, second = 0;
    std::ptrdiff_t tile = -1;
  };

  std::size_t build(std::vector<Eigen::Vector3d>& points, std::size_t begin, std::size_t end, std::size_t leaf_count) {
    const std::size_t index = nodes_.size();
    nodes_.emplace_back();
    if (end - begin > leaf_count) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
      for (std::size_t i = begin; i < end; ++i) {
        lo = lo.cwiseMin(points[i]);
        hi = hi.cwiseMax(points[i]);
      }
      int axis = 0;
      (hi - lo).maxCoeff(&axis);
      const auto middle = static_cast<std::ptrdiff_t>(begin + (end - begin) / 2);
      std::nth_element(points.begin() + static_cast<std::ptrdiff_t>(begin), points.begin() + middle,
                       points.begin() + static_cast<std::ptrdiff_t>(end),
                       [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
      const double split = points[static_cast<std::size_t>(middle)][axis];
      // The first child takes x < split: where duplicates fill the lower half it may be empty,
      // and the part stays one tile rather than splitting for ever.
      const auto cut = static_cast<std::size_t>(
          std::partition(points.begin() + static_cast<std::ptrdiff_t>(begin), points.begin() + static_cast<std::ptrdiff_t>(end),
                         [&](const Eigen::Vector3d& q) { return q[axis] < split; }) -
          points.begin());
      if (cut > begin) {
        const std::size_t first = build(points, begin, cut, leaf_count);
        const std::size_t second = build(points, cut, end, leaf_count);
        nodes_[index] = Node{axis, split, first, second, -1};
        return index;
      }
    }
    nodes_[index].tile = static_cast<std::ptrdiff_t>(tile_count_++);
    sample_counts_.push_back(end - begin);
    return index;
  }

  // gap: per axis, the distance from p to the node's region along it.
  void visit(std::size_t node_index, const Eigen::Vector3d& p, Eigen::Vector3d gap, double squared_width, std::size_t owner,
             std::vector<std::size_t>& tiles) const {
    const Node& node = nodes_[node_index];
    if (node.tile >= 0) {
      if (static_cast<std::size_t>(node.tile) != owner) tiles.push_back(static_cast<std::size_t>(node.tile));
      return;
    }
    const double offset = p[node.axis] - node.split;  // < 0: p lies on the first child's side
    const std::size_t near_child = offset < 0.0 ? node.first : node.second;
    const std::size_t far_child = offset < 0.0 ? node.second : node.first;
    visit(near_child, p, gap, squared_width, owner, tiles);
    gap[node.axis] = std::max(gap[node.axis], std::abs(offset));
    if (gap.squaredNorm() <= squared_width) visit(far_child, p, gap, squared_width, owner, tiles);
  }

  std::vector<Node> nodes_;
  std::size_t tile_count_ = 0;
  std::vector<std::size_t> sample_counts_;
};

/// A message between processes, written and read field by field (same machine layout on both
/// sides: the processes run the same program).
class Message {
 public:
  enum class Kind : char { Header, Rows, TileEnd, Failed };
  explicit Message(Kind kind) { put(kind); }
  explicit Message(std::vector<char> bytes) : bytes_(std::move(bytes)) {}

  template <class Value>
  void put(const Value& value) {
    const auto* first = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), first, first + sizeof value);
  }
  void put_bytes(const char* first, std::size_t count) { bytes_.insert(bytes_.end(), first, first + count); }
  template <class Value>
  Value get() {
    Value value{};
    if (read_ + sizeof value > bytes_.size()) throw std::runtime_error("estimate_file: a message between processes cut short");
    std::memcpy(&value, bytes_.data() + read_, sizeof value);
    read_ += sizeof value;
    return value;
  }
  [[nodiscard]] std::string get_string(std::size_t length) {
    if (read_ + length > bytes_.size()) throw std::runtime_error("estimate_file: a message between processes cut short");
    std::string text(bytes_.data() + read_, length);
    read_ += length;
    return text;
  }
  [[nodiscard]] Kind kind() { return bytes_.empty() ? Kind::Failed : get<Kind>(); }
  /// What follows what was read: the payload of a Rows message.
  [[nodiscard]] const char* rest() const { return bytes_.data() + read_; }
  [[nodiscard]] std::size_t rest_size() const { return bytes_.size() - read_; }
  [[nodiscard]] const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
  std::size_t read_ = 0;
};
// A tile's result file goes to process 0 in messages of at most this many bytes.
constexpr std::size_t kMessageBytes = std::size_t{16} << 20;

/// One bucketed point: its input row (the top bit set for a halo point) and x y z.
struct BucketRecord {
  std::uint64_t row;
  double x, y, z;
};
constexpr std::uint64_t kHaloBit = std::uint64_t{1} << 63;

/// Per tile, a buffer of records appended to its file when full.
class Buckets {
 public:
  Buckets(const TemporaryFolder& folder, std::size_t tile_count, std::size_t buffer_bytes)
      : buffers_(tile_count), buffer_records_(std::max<std::size_t>(1, buffer_bytes / sizeof(BucketRecord))) {
    for (std::size_t k = 0; k < tile_count; ++k) paths_.push_back(folder.file("tile-" + std::to_string(k)));
    for (const std::string& path : paths_) File(open_file(path, "wb"));  // an empty tile has an empty file
  }
  void add(std::size_t tile, const BucketRecord& record) {
    std::vector<BucketRecord>& buffer = buffers_[tile];
    buffer.push_back(record);
    if (buffer.size() >= buffer_records_) flush(tile);
  }
  void flush_all() {
    for (std::size_t tile = 0; tile < buffers_.size(); ++tile) flush(tile);
  }
  [[nodiscard]] const std::string& path(std::size_t tile) const { return paths_[tile]; }

 private:
  // Opened and closed at each flush: thousands of tiles need no more file descriptors than one.
  void flush(std::size_t tile) {
    std::vector<BucketRecord>& buffer = buffers_[tile];
    if (buffer.empty()) return;
    File file = open_file(paths_[tile], "ab");
    write_bytes(file.get(), buffer.data(), buffer.size() * sizeof(BucketRecord), paths_[tile]);
    close_file(file, paths_[tile]);
    buffer.clear();
  }
  std::vector<std::vector<BucketRecord>> buffers_;
  std::size_t buffer_records_;
  std::vector<std::string> paths_;
};

/// For each probe, its `count` smallest squared distances to the points seen so far.
class ProbeNeighbours {
 public:
  ProbeNeighbours(std::size_t probe_count, int count) : nearest_(probe_count), count_(count) {}

  void add_chunk(const Points& chunk, const std::vector<Eigen::Vector3d>& probes) {
    const KdTree tree(chunk);
    std::vector<Neighbor> found;
    std::vector<double> merged;
    for (std::size_t k = 0; k < probes.size(); ++k) {
      tree.nearest(probes[k], count_, found);
      std::vector<double>& best = nearest_[k];
      merged.clear();
      for (const Neighbor& neighbor : found) merged.push_back(neighbor.squared_distance);
      merged.insert(merged.end(), best.begin(), best.end());
      std::sort(merged.begin(), merged.end());
      merged.resize(std::min<std::size_t>(merged.size(), static_cast<std::size_t>(count_)));
      best = merged;
    }
  }

  /// The distance to the count-th nearest (or farthest seen, in a smaller cloud), per probe.
  [[nodiscard]] std::vector<double> distances() const {
    std::vector<double> result;
    for (const std::vector<double>& best : nearest_) result.push_back(std::sqrt(best.back()));
    return result;
  }

 private:
  std::vector<std::vector<double>> nearest_;
  int count_;
};

/// The probes' positions, read from the binary copy of the points.
std::vector<Eigen::Vector3d> read_probes(const std::string& path, std::uint64_t point_count) {
  const File file = open_file(path, "rb");
  std::vector<Eigen::Vector3d> probes;
  for (const Eigen::Index row : probe_rows(static_cast<Eigen::Index>(point_count))) {
    Eigen::Vector3d p;
    if (std::fseek(file.get(), static_cast<long>(row) * static_cast<long>(3 * sizeof(double)), SEEK_SET) != 0 ||
        !read_bytes(file.get(), p.data(), 3 * sizeof(double), path))
      throw std::runtime_error(path + ": cannot read temporary file");
    probes.push_back(p);
  }
  return probes;
}

void check_options(const EstimateOptions& options) {
  if (!options.tile_points) throw std::invalid_argument("estimate_file: options.tile_points is required");
  validate(options, 3);
  if (options.method != VcmMethod::Exact || options.robust_neighbors)
    throw std::invalid_argument("--temp-dir (out of core) is available with --method exact in 3D, without --robust");
  if (options.kernel == Kernel::Knn)
    throw std::invalid_argument("--kernel knn is not available out of core (its reach is the whole cloud's k-th "
                                "neighbour distance); use ball or hat, or give the memory to run in core");
}

/// Where a process puts its temporary folder: --temp-dir, else the output's folder; a process
/// other than 0 whose machine lacks that folder, the system's temporary folder.
std::string temporary_parent(const std::string& output, const FileEstimateOptions& file_options) {
  if (!file_options.temp_dir.empty()) return file_options.temp_dir;
  std::string parent = std::filesystem::path(output).parent_path().string();
  std::error_code unknown;
  if (file_options.processes != nullptr && file_options.processes->rank() != 0 &&
      !std::filesystem::is_directory(parent.empty() ? "." : parent, unknown))
    parent = std::filesystem::temp_directory_path(unknown).string();
  return parent;
}

/// The run's state from pass to pass.
class FileRun {
 public:
  FileRun(const std::string& input, const std::string& output, const EstimateOptions& options,
          const FileEstimateOptions& file_options)
      : input_(input),
        output_(output),
        options_(options),
        file_options_(file_options),
        group_(file_options.processes),
        rank_(group_ != nullptr ? group_->rank() : 0),
        process_count_(group_ != nullptr ? group_->size() : 1),
        report_(options) {}

  FileEstimateSummary run() {
    step([&] {
      folder_.emplace(temporary_parent(output_, file_options_));
      points_path_ = folder_->file("points");
      read_input();
    });
    if (group_ != nullptr && !group_->same_everywhere(cloud_.fingerprint()))
      throw InputError(input_ + ": the processes read different clouds (each process reads the whole input: every machine "
                                "needs the same file)");
    detail::Radii radii;
    step([&] { radii = derive_radii(); });
    const double R = radii.offset_radius, r = radii.convolution_radius;
    summary_.offset_radius = R;
    summary_.convolution_radius = r;
    summary_.halo = halo_width(options_, R, r);
    std::optional<TilePlan> plan;
    std::vector<int> ball_counts;
    step([&] {
      plan.emplace(std::move(cloud_.sample), leaf_sample_count());
      summary_.tile_count = plan->tile_count();
      process_of_tile_ = deal_by_load(plan->sample_counts(), process_count_);
      ball_counts = bucket(*plan, r);
      std::error_code ignored;
      std::filesystem::remove(points_path_, ignored);
    });
    detail::CloudContext context;
    step([&] {
      context = detail::cloud_context(radii, cloud_.centroid(), ball_counts, options_, report_);
      say_the_tiles(R, r);
      summary_.warnings = context.warnings;
      estimate_tiles(context);
    });
    exchange();
    step([&] {
      if (rank_ != 0) return;
      summary_.processed_per_owned = static_cast<double>(processed_) / static_cast<double>(cloud_.point_count);
      const auto count = static_cast<double>(cloud_.point_count);
      if (!options_.normals_only)
        detail::warn_if_mostly_features(static_cast<double>(edges_) / count, static_cast<double>(borders_) / count,
                                        summary_.warnings, report_);
      merge();
    });
    return summary_;
  }

 private:
  void check_interrupted() const {
    if (file_options_.interrupted && file_options_.interrupted()) throw Interrupted("interrupted");
  }

  [[nodiscard]] bool mine(std::size_t tile) const { return process_of_tile_[tile] == rank_; }

  // One step of a shared run: whatever it throws on one process, every process throws (agree);
  // one process alone runs it as it is.
  template <class Step>
  void step(Step&& body) {
    if (group_ == nullptr) {
      body();
      return;
    }
    std::exception_ptr failure;
    try {
      body();
    } catch (...) {
      failure = std::current_exception();
    }
    group_->agree(failure);
  }

  void say_the_tiles(double R, double r) const {
    const double own = static_cast<double>(std::max<std::uint64_t>(owned_, 1));
    const std::string where = file_options_.temp_dir.empty() ? "the output's folder" : file_options_.temp_dir;
    if (process_count_ == 1) {
      report_.say("%zu tiles, halo %.6g (%s), %.2f points processed per point owned (out of core, in %s)", summary_.tile_count,
                  summary_.halo, detail::halo_formula(options_, R, r).c_str(), static_cast<double>(processed_) / own, where.c_str());
    } else {
      const auto my_tiles = static_cast<std::size_t>(std::count(process_of_tile_.begin(), process_of_tile_.end(), rank_));
      report_.say("%d processes: %zu tiles (%zu in process %d), halo %.6g (%s), %.2f points processed per point owned in "
                  "them (out of core, in %s)", process_count_, summary_.tile_count, my_tiles, rank_, summary_.halo,
                  detail::halo_formula(options_, R, r).c_str(), static_cast<double>(processed_) / own, where.c_str());
    }
  }

  // Pass 1: the binary copy of x y z, the summary, the sample.
  void read_input() {
    File points = open_file(points_path_, "wb");
    (void)read_point_chunks(input_, file_options_.chunk_points, [&](const Points& chunk) {
      check_interrupted();
      write_bytes(points.get(), chunk.data(), static_cast<std::size_t>(chunk.size()) * sizeof(double), points_path_);
      for (Eigen::Index i = 0; i < chunk.rows(); ++i) cloud_.add(chunk.row(i).transpose());
    });
    close_file(points, points_path_);
    summary_.point_count = cloud_.point_count;
    if (cloud_.point_count > (std::uint64_t{1} << 62))
      throw std::invalid_argument(input_ + ": too many points for an out-of-core run");
    report_.say("read %llu points into %s (out of core)", static_cast<unsigned long long>(cloud_.point_count), points_path_.c_str());
  }

  // Pass 2: the probes' neighbours, when a radius is to be derived.
  detail::Radii derive_radii() {
    probes_ = read_probes(points_path_, cloud_.point_count);
    return detail::exact_radii(options_, report_, [&] {
      ProbeNeighbours neighbours(probes_.size(), detail::kDefaultBallCount);
      for_each_chunk(points_path_, file_options_.chunk_points, file_options_.interrupted,
                     [&](const Points& chunk, std::uint64_t) { neighbours.add_chunk(chunk, probes_); });
      return radii_from_probe_distances(neighbours.distances());
    });
  }

  // The sample points per tile: tile_points of the cloud, scaled to the sample, less 10% for
  // the sample's spread (where the sample is the cloud, exactly tile_points).
  [[nodiscard]] std::size_t leaf_sample_count() const {
    const double fraction = static_cast<double>(cloud_.sample.size()) / static_cast<double>(cloud_.point_count);
    const double target = static_cast<double>(*options_.tile_points) * fraction * (fraction < 1.0 ? 0.9 : 1.0);
    return static_cast<std::size_t>(std::max(1.0, std::floor(target)));
  }

  // Pass 3: each point to its tiles' files (this process's tiles only); the probes' ball counts.
  std::vector<int> bucket(const TilePlan& plan, double convolution_radius) {
    Buckets buckets(*folder_, plan.tile_count(), tile_buffer_bytes(file_options_.buffer_bytes, plan.tile_count()));
    const double halo = summary_.halo * (1.0 + detail::kHaloMargin);
    std::vector<int> ball_counts(probes_.size(), 0);
    std::vector<std::size_t> near;
    for_each_chunk(points_path_, file_options_.chunk_points, file_options_.interrupted, [&](const Points& chunk, std::uint64_t first_row) {
      for (Eigen::Index i = 0; i < chunk.rows(); ++i) {
        const Eigen::Vector3d p = chunk.row(i).transpose();
        const std::uint64_t row = first_row + static_cast<std::uint64_t>(i);
        const std::size_t owner = plan.owner(p);
        if (mine(owner)) {
          buckets.add(owner, {row, p.x(), p.y(), p.z()});
          ++owned_;
          ++processed_;
        }
        plan.near(p, halo * halo, owner, near);
        for (const std::size_t tile : near) {
          if (!mine(tile)) continue;
          buckets.add(tile, {row | kHaloBit, p.x(), p.y(), p.z()});
          ++processed_;
        }
      }
      const KdTree tree(chunk);
      std::vector<Neighbor> found;
      for (std::size_t k = 0; k < probes_.size(); ++k) {
        tree.within_radius(probes_[k], convolution_radius, found);
        ball_counts[k] += static_cast<int>(found.size());
      }
    });
    buckets.flush_all();
    for (std::size_t tile = 0; tile < plan.tile_count(); ++tile) {
      tile_paths_.push_back(buckets.path(tile));
      result_paths_.push_back(folder_->file("result-" + std::to_string(tile)));
    }
    summary_.processed_per_owned = static_cast<double>(processed_) / static_cast<double>(std::max<std::uint64_t>(owned_, 1));
    return ball_counts;
  }

  // Pass 4: each of this process's tiles alone; its owned rows, with their input row, to its
  // result file.
  void estimate_tiles(const detail::CloudContext& context) {
    EstimateOptions tile_options = options_;
    tile_options.tile_points.reset();
    tile_options.log = nullptr;
    // The stages' progress is where a long tile notices an interruption.
    tile_options.progress = [this](std::string_view, std::size_t, std::size_t) { check_interrupted(); };
    const detail::Report silent(tile_options);
    const ProgressCallback progress = report_.stage("tiles");
    std::vector<std::size_t> my_tiles;
    for (std::size_t tile = 0; tile < tile_paths_.size(); ++tile)
      if (mine(tile)) my_tiles.push_back(tile);
    // Several tiles at once share the threads (each tile's stages are parallel loops in the same
    // arena): what one tile leaves idle (its reading, its serial parts) another fills.
    std::atomic<std::size_t> next{0}, done{0};
    std::atomic<bool> failed{false};
    std::mutex mutex;  // columns_, edges_, borders_, the progress line
    const auto work = [&] {
      for (std::size_t k = next++; k < my_tiles.size() && !failed; k = next++) {
        estimate_tile(my_tiles[k], tile_options, context, silent, mutex);
        const std::lock_guard lock(mutex);
        if (progress) progress(++done, my_tiles.size());
      }
    };
    const std::size_t at_once = std::clamp<std::size_t>(file_options_.tiles_at_once, 1, std::max<std::size_t>(my_tiles.size(), 1));
    tbb::task_group others;
    for (std::size_t k = 1; k < at_once; ++k)
      others.run([&] {
        try {
          work();
        } catch (...) {
          failed = true;
          throw;
        }
      });
    try {
      work();
    } catch (...) {
      failed = true;
      try {
        others.wait();
      } catch (...) {  // the first failure is the one to report
      }
      throw;
    }
    others.wait();
  }

  // One tile: its points read, estimated alone, its owned rows written to its result file.
  void estimate_tile(std::size_t tile, const EstimateOptions& tile_options, const detail::CloudContext& context,
                     const detail::Report& silent, std::mutex& mutex) {
    check_interrupted();
    const std::string& path = tile_paths_[tile];
    std::vector<std::uint64_t> owned;
    const Points points = read_tile(path, owned);
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    if (owned.empty()) {
      File(open_file(result_paths_[tile], "wb"));
      return;
    }
    const detail::SpatialCopy sorted = detail::spatial_copy(points);
    Estimates part = detail::estimate_sorted(tile_options, context, sorted.points, sorted.rank, silent);
    const auto own = static_cast<Eigen::Index>(owned.size());
    {
      const std::lock_guard lock(mutex);
      if (part.edge.size() > 0) {
        edges_ += static_cast<std::uint64_t>(part.edge.head(own).sum());
        borders_ += static_cast<std::uint64_t>(part.boundary.head(own).sum());
      }
      if (columns_.empty()) columns_ = estimate_columns(part);
    }
    const Eigen::MatrixXd table = estimate_table(points, std::move(part));
    write_result(result_paths_[tile], owned, table);
  }

  // Between passes 4 and 5 of a shared run: every other process's tiles' result files, and what
  // the merge needs of them (the columns, the flags' counts), to process 0.
  void exchange() {
    if (process_count_ == 1) return;
    std::exception_ptr failure;
    if (rank_ == 0) {
      for (int from = 1; from < process_count_; ++from) receive_share(from, failure);
    } else {
      try {
        send_share();
      } catch (...) {
        failure = std::current_exception();
        group_->send(Message(Message::Kind::Failed).bytes());
      }
    }
    group_->agree(failure);
  }

  void send_share() const {
    Message header(Message::Kind::Header);
    for (const std::uint64_t count : {edges_, borders_, processed_, owned_}) header.put(count);
    header.put(static_cast<std::uint32_t>(columns_.size()));
    for (const OutputColumn& column : columns_) {
      header.put(static_cast<char>(column.integer));
      header.put(static_cast<std::uint32_t>(column.name.size()));
      header.put_bytes(column.name.data(), column.name.size());
    }
    group_->send(header.bytes());
    std::vector<char> block(kMessageBytes);
    for (std::size_t tile = 0; tile < result_paths_.size(); ++tile) {
      if (!mine(tile)) continue;
      const File file = open_file(result_paths_[tile], "rb");
      for (;;) {
        const std::size_t got = std::fread(block.data(), 1, block.size(), file.get());
        if (got == 0) break;
        Message rows(Message::Kind::Rows);
        rows.put_bytes(block.data(), got);
        group_->send(rows.bytes());
      }
      if (std::ferror(file.get())) throw std::runtime_error(result_paths_[tile] + ": cannot read temporary file");
      group_->send(Message(Message::Kind::TileEnd).bytes());
    }
  }

  // Everything process `from` sends, received to the end even after a failure here (its sends
  // would wait for ever otherwise); the first failure kept in `failure`.
  void receive_share(int from, std::exception_ptr& failure) {
    const auto keep = [&] {
      if (!failure) failure = std::current_exception();
    };
    Message header(group_->receive(from));
    if (header.kind() != Message::Kind::Header) return;  // it failed: its own error comes with agree()
    try {
      edges_ += header.get<std::uint64_t>();
      borders_ += header.get<std::uint64_t>();
      processed_ += header.get<std::uint64_t>();
      owned_ += header.get<std::uint64_t>();
      std::vector<OutputColumn> columns(header.get<std::uint32_t>());
      for (OutputColumn& column : columns) {
        column.integer = header.get<char>() != 0;
        column.name = header.get_string(header.get<std::uint32_t>());
      }
      if (columns_.empty()) columns_ = std::move(columns);
    } catch (...) {
      keep();
    }
    for (std::size_t tile = 0; tile < result_paths_.size(); ++tile) {
      if (process_of_tile_[tile] != from) continue;
      File file;
      try {
        file = open_file(result_paths_[tile], "wb");
      } catch (...) {
        keep();
      }
      for (;;) {
        Message message(group_->receive(from));
        const Message::Kind kind = message.kind();
        if (kind == Message::Kind::Failed) return;
        if (kind == Message::Kind::TileEnd) break;
        if (!file) continue;
        try {
          write_bytes(file.get(), message.rest(), message.rest_size(), result_paths_[tile]);
        } catch (...) {
          keep();
          file.reset();
        }
      }
      if (file) {
        try {
          close_file(file, result_paths_[tile]);
        } catch (...) {
          keep();
        }
      }
    }
  }

  // A tile's points, owned first (their input rows in `owned`, increasing), then its halo.
  Points read_tile(const std::string& path, std::vector<std::uint64_t>& owned) const {
    const File file = open_file(path, "rb");
    std::vector<BucketRecord> records;
    BucketRecord record{};
    while (read_bytes(file.get(), &record, sizeof record, path)) records.push_back(record);
    std::stable_partition(records.begin(), records.end(), [](const BucketRecord& r) { return (r.row & kHaloBit) == 0; });
    Points points(static_cast<Eigen::Index>(records.size()), 3);
    for (std::size_t k = 0; k < records.size(); ++k) {
      points.row(static_cast<Eigen::Index>(k)) << records[k].x, records[k].y, records[k].z;
      if ((records[k].row & kHaloBit) == 0) owned.push_back(records[k].row);
    }
    detail::pad_small_tile(points, static_cast<Eigen::Index>(records.size()), summary_.halo);
    return points;
  }

  void write_result(const std::string& path, const std::vector<std::uint64_t>& owned, const Eigen::MatrixXd& table) const {
    File file = open_file(path, "wb");
    std::vector<double> row(static_cast<std::size_t>(table.cols()));
    for (std::size_t k = 0; k < owned.size(); ++k) {
      for (Eigen::Index c = 0; c < table.cols(); ++c) row[static_cast<std::size_t>(c)] = table(static_cast<Eigen::Index>(k), c);
      write_bytes(file.get(), &owned[k], sizeof owned[k], path);
      write_bytes(file.get(), row.data(), row.size() * sizeof(double), path);
    }
    close_file(file, path);
  }

  // Pass 5: the tiles' rows merged by input row into the output.
  void merge() {
    const std::size_t width = columns_.size();
    struct Source {
      File file;
      std::uint64_t row = 0;
      std::vector<double> values;
    };
    std::vector<Source> sources;
    // Per tile a read buffer, all of them together within buffer_bytes.
    const std::size_t buffer_bytes = tile_buffer_bytes(file_options_.buffer_bytes, result_paths_.size());
    for (const std::string& path : result_paths_) {
      Source source{open_file(path, "rb"), 0, std::vector<double>(width)};
      std::setvbuf(source.file.get(), nullptr, _IOFBF, buffer_bytes);
      sources.push_back(std::move(source));
    }
    const auto advance = [&](std::size_t k) {
      Source& source = sources[k];
      if (!read_bytes(source.file.get(), &source.row, sizeof source.row, result_paths_[k])) return false;
      if (!read_bytes(source.file.get(), source.values.data(), width * sizeof(double), result_paths_[k]))
        throw std::runtime_error(result_paths_[k] + ": temporary file cut short");
      return true;
    };
    using Entry = std::pair<std::uint64_t, std::size_t>;  // (input row, source)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> next;
    for (std::size_t k = 0; k < sources.size(); ++k)
      if (advance(k)) next.emplace(sources[k].row, k);

    PointCloudWriter writer(output_, columns_, cloud_.point_count, file_options_.write, XyzBounds{cloud_.low, cloud_.high});
    Eigen::MatrixXd block(kOutputBlockRows, static_cast<Eigen::Index>(width));
    Eigen::Index filled = 0;
    std::uint64_t expected = 0;
    const ProgressCallback progress = report_.stage("writing");
    while (!next.empty()) {
      const auto [row, k] = next.top();
      next.pop();
      if (row != expected) throw std::logic_error("estimate_file: row " + std::to_string(expected) + " missing from the tiles");
      ++expected;
      block.row(filled++) = Eigen::Map<const Eigen::RowVectorXd>(sources[k].values.data(), static_cast<Eigen::Index>(width));
      if (advance(k)) next.emplace(sources[k].row, k);
      if (filled == kOutputBlockRows) {
        check_interrupted();
        writer.write(block);
        filled = 0;
        if (progress) progress(expected, cloud_.point_count);
      }
    }
    writer.write(block.topRows(filled));
    writer.commit();
  }

  const std::string& input_;
  const std::string& output_;
  const EstimateOptions& options_;
  const FileEstimateOptions& file_options_;
  const ProcessGroup* const group_;
  const int rank_, process_count_;
  const detail::Report report_;
  std::optional<TemporaryFolder> folder_;
  std::string points_path_;
  std::vector<int> process_of_tile_;  //!< the process that estimates each tile
  // This process's tiles' figures; on process 0, after exchange(), every process's.
  std::uint64_t owned_ = 0, processed_ = 0, edges_ = 0, borders_ = 0;
  CloudSummary cloud_;
  std::vector<Eigen::Vector3d> probes_;
  std::vector<std::string> tile_paths_, result_paths_;
  std::vector<OutputColumn> columns_;
  FileEstimateSummary summary_;
};

}  // namespace

FileEstimateSummary estimate_file(const std::string& input, const std::string& output, const EstimateOptions& options,
                                  const FileEstimateOptions& file_options) {
  check_options(options);
  check_output_format(output);
  if (file_options.chunk_points == 0) throw std::invalid_argument("estimate_file: chunk_points must be >= 1, got 0");
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  return arena.execute([&] { return FileRun(input, output, options, file_options).run(); });
}

}  // namespace vcm
