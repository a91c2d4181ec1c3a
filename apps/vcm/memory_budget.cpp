// apps/vcm/memory_budget.cpp — see memory_budget.h.
#include "memory_budget.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

namespace vcm::cli {
namespace {

// bench/bench_tiles.sh at 1M points (docs/benchmarks.md, "Tiles"), rounded up: the whole cloud's
// part (x y z, every estimate, then the output table beside them while it is built) and a
// tile's working set per point processed (cells, convolved matrices, the stages' k-d trees).
constexpr double kWholeCloudBytesPerPoint = 430.0;
constexpr double kTileBytesPerPoint = 1100.0;
// Points processed per point owned at the smallest tiles worth running (docs/benchmarks.md:
// 1.42 at 100k points per tile on 1M): the plan assumes the worst of it.
constexpr double kHaloAllowance = 1.5;
// Below this many points a tile is mostly halo: a budget that leaves less is refused.
constexpr std::size_t kSmallestTile = 10000;
// Without --max-memory, what the run may take of the available memory.
constexpr double kAvailableShare = 0.9;

std::string lowercase(std::string_view text) {
  std::string result(text);
  std::transform(result.begin(), result.end(), result.begin(), [](unsigned char c) { return std::tolower(c); });
  return result;
}

}  // namespace

std::uint64_t parse_memory_size(std::string_view text) {
  const std::string spelled = lowercase(text);
  std::size_t used = 0;
  double number = 0.0;
  try {
    number = std::stod(spelled, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string suffix = spelled.substr(used);
  for (const char* unit : {"ib", "b"})
    if (suffix.size() > std::char_traits<char>::length(unit) && suffix.ends_with(unit))
      suffix.resize(suffix.size() - std::char_traits<char>::length(unit));
  if (suffix == "b") suffix.clear();
  double scale = 0.0;
  if (suffix.empty()) scale = 1.0;
  else if (suffix == "k") scale = 1024.0;
  else if (suffix == "m") scale = 1024.0 * 1024.0;
  else if (suffix == "g") scale = 1024.0 * 1024.0 * 1024.0;
  else if (suffix == "t") scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  const double bytes = number * scale;
  if (used == 0 || scale == 0.0 || !(bytes >= 1.0) || !(bytes < 1.8e19))
    throw std::invalid_argument("--max-memory: expected a size such as 96M, 4G or 1.5G, got " + std::string(text));
  return static_cast<std::uint64_t>(bytes);
}

std::string memory_text(double bytes) {
  char text[32];
  if (bytes >= 1024.0 * 1024.0 * 1024.0) std::snprintf(text, sizeof text, "%.2f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  else std::snprintf(text, sizeof text, "%.0f MiB", bytes / (1024.0 * 1024.0));
  return text;
}

std::optional<std::uint64_t> available_memory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::uint64_t kilobytes = 0;
  std::string unit;
  while (meminfo >> key >> kilobytes >> unit)
    if (key == "MemAvailable:") return kilobytes * 1024;
  return std::nullopt;
}

namespace {

// The out-of-core run's own buffers (estimate_file.h), besides the tile: the planning sample
// (12 MiB) and the output's block, the chunks of the passes with their k-d tree (~120 bytes a
// point), the bucket and merge buffers (buffer_bytes each).
constexpr double kOutOfCoreFixedBytes = 24.0 * 1024 * 1024;
constexpr double kChunkBytesPerPoint = 120.0;
// A tile's working set out of core, per point processed: its cells, convolved matrices, k-d
// trees, estimates and output rows, without the whole cloud's arrays beside them. Measured
// (docs/benchmarks.md, "Out of core"): ~550 B on a noisy icosahedron (surface points), ~850 to
// ~1,000 B on the LiDAR-like scene of bench/make_scene.py, whose tree crowns are volumes (3,249 MiB
// peak with tiles of 3.1M points at 100M points); the larger, rounded.
constexpr double kOutOfCoreTileBytesPerPoint = 1000.0;

MemoryPlan out_of_core_plan(std::size_t point_count, double limit, const std::string& budget_text, bool given,
                            bool asked) {
  MemoryPlan plan;
  plan.mode = MemoryPlan::Mode::OutOfCore;
  plan.chunk_points = static_cast<std::size_t>(std::clamp(limit / 1024.0, 16384.0, 1048576.0));
  plan.buffer_bytes = static_cast<std::size_t>(std::min(limit / 16.0, 64.0 * 1024 * 1024));
  const double fixed = kOutOfCoreFixedBytes + kChunkBytesPerPoint * static_cast<double>(plan.chunk_points) +
                       2.0 * static_cast<double>(plan.buffer_bytes);
  const double tile_points = (limit - fixed) / (kOutOfCoreTileBytesPerPoint * kHaloAllowance);
  if (!(tile_points >= static_cast<double>(kSmallestTile))) {
    const double least = fixed + kOutOfCoreTileBytesPerPoint * kHaloAllowance * static_cast<double>(kSmallestTile);
    const std::string message = "out of core, tiles of at least " + std::to_string(kSmallestTile) + " points need about " +
                                memory_text(least);
    if (given) throw std::invalid_argument("--max-memory " + memory_text(limit) + " is too small: " + message);
    plan.mode = MemoryPlan::Mode::InOnePiece;
    plan.report = "memory: " + message + ", more than " + budget_text + "; running in one piece anyway";
    return plan;
  }
  plan.tile_points = std::min(static_cast<std::size_t>(tile_points), std::max<std::size_t>(point_count, 1));
  const std::string why = asked ? "--out-of-core" : std::to_string(point_count) + " points need about " +
                                                        memory_text(kWholeCloudBytesPerPoint * static_cast<double>(point_count)) +
                                                        " for their coordinates and estimates alone, more than " + budget_text;
  plan.report = "memory: " + why + ": out of core within " + (asked ? budget_text : std::string("it")) +
                ", tiles of at most " + std::to_string(*plan.tile_points) + " points, chunks of " +
                std::to_string(plan.chunk_points);
  return plan;
}

}  // namespace

MemoryPlan plan_memory(std::size_t point_count, std::optional<std::uint64_t> budget, bool can_stream) {
  const bool given = budget.has_value();
  std::string source = "--max-memory";
  if (!given) {
    const std::optional<std::uint64_t> available = available_memory();
    if (!available) return {};
    budget = static_cast<std::uint64_t>(kAvailableShare * static_cast<double>(*available));
    source = "90% of the available memory";
  }
  const auto count = static_cast<double>(point_count);
  const auto limit = static_cast<double>(*budget);
  const double in_one_piece = (kWholeCloudBytesPerPoint + kTileBytesPerPoint) * count;
  const std::string budget_text = memory_text(limit) + " (" + source + ")";
  MemoryPlan plan;
  if (in_one_piece <= limit) {
    plan.report = "memory: about " + memory_text(in_one_piece) + " in one piece, within " + budget_text;
    return plan;
  }
  const double whole_cloud = kWholeCloudBytesPerPoint * count;
  const double tile_points = (limit - whole_cloud) / (kTileBytesPerPoint * kHaloAllowance);
  if (tile_points >= static_cast<double>(kSmallestTile)) {
    plan.mode = MemoryPlan::Mode::Tiles;
    plan.tile_points = static_cast<std::size_t>(tile_points);
    plan.report = "memory: about " + memory_text(in_one_piece) + " in one piece, more than " + budget_text +
                  ": tiles of at most " + std::to_string(*plan.tile_points) + " points";
    return plan;
  }
  if (can_stream) return out_of_core_plan(point_count, limit, budget_text, given, false);
  const double least = whole_cloud + kTileBytesPerPoint * kHaloAllowance * static_cast<double>(kSmallestTile);
  const std::string message = std::to_string(point_count) + " points need about " + memory_text(whole_cloud) +
                              " for their coordinates and estimates, which stay in memory with this input format "
                              "(out of core reads PLY without lists before the vertices, LAS, XYZ, CSV and binary PCD), plus tiles of at least " +
                              std::to_string(kSmallestTile) + " points: about " + memory_text(least) + " in all";
  if (given) throw std::invalid_argument("--max-memory " + memory_text(limit) + " is too small: " + message);
  plan.report = "memory: " + message + ", more than " + budget_text + "; running in one piece anyway";
  return plan;
}

MemoryPlan plan_out_of_core(std::size_t point_count, std::optional<std::uint64_t> budget, const std::string& budget_source) {
  const bool given = budget.has_value();
  std::string source = budget_source.empty() ? "--max-memory" : budget_source;
  if (!given) {
    budget = static_cast<std::uint64_t>(kAvailableShare * static_cast<double>(available_memory().value_or(std::uint64_t{4} << 30)));
    source = "90% of the available memory";
  }
  return out_of_core_plan(point_count, static_cast<double>(*budget), memory_text(static_cast<double>(*budget)) + " (" + source + ")",
                          given, true);
}

}  // namespace vcm::cli
