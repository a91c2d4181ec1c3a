// apps/vcm/memory_budget.h — `vcm estimate --max-memory SIZE`: the tile size that keeps a run's
// peak resident memory within SIZE (+ 64 MiB for the program itself), and without the option the
// same choice against the machine's available memory, so that a cloud too large for one piece
// tiles itself instead of failing (docs/scale.md, "Memory").
//
// In: the point count, the budget in bytes (or none: /proc/meminfo's MemAvailable less a
// margin). Out: in one piece, or tiles of at most N points; or an error naming --max-memory when
// the whole cloud's points and estimates alone exceed the budget (they stay in memory: streaming
// them to disk is not built).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vcm::cli {

/// "96M", "4G", "1.5G", "512K", "100000000" (bytes; K M G T are powers of 1024, case-insensitive,
/// an optional trailing "B" or "iB"). std::invalid_argument naming --max-memory otherwise.
[[nodiscard]] std::uint64_t parse_memory_size(std::string_view text);

/// "1.25 GiB", "96 MiB": a size as the messages print it.
[[nodiscard]] std::string memory_text(double bytes);

/// MemAvailable of /proc/meminfo in bytes; empty where it cannot be read.
[[nodiscard]] std::optional<std::uint64_t> available_memory();

/// How to run within a budget.
struct MemoryPlan {
  enum class Mode { InOnePiece, Tiles, OutOfCore };
  Mode mode = Mode::InOnePiece;
  std::optional<std::size_t> tile_points;  //!< Tiles, OutOfCore: the most points a tile owns
  std::size_t chunk_points = 0;            //!< OutOfCore: points per chunk of its passes
  std::size_t buffer_bytes = 0;            //!< OutOfCore: its bucket and merge buffers, each
  std::size_t tiles_at_once = 1;           //!< OutOfCore: tiles estimated at the same time
  std::string report;                      //!< the line the CLI prints: the choice and why
};

/// The plan for `point_count` points within `budget` bytes (given: --max-memory; empty: the
/// available memory less 10%, and in one piece when that cannot be read). The model, measured
/// on bench/bench_tiles.sh's runs: the whole cloud's points, estimates and output table take
/// about 430 B per point while the output is written; a tile's working set about 1,100 B per
/// point it processes, its halo adding up to half as many again. In one piece when it fits;
/// else tiles in memory when the whole cloud's part leaves room for tiles of 10,000 points; else,
/// where the input can be streamed (`can_stream`), out of core (estimate_file.h: only a tile,
/// a chunk and the buffers in memory). Throws std::invalid_argument naming --max-memory when a
/// given budget holds none of these.
[[nodiscard]] MemoryPlan plan_memory(std::size_t point_count, std::optional<std::uint64_t> budget, bool can_stream);

/// The out-of-core plan for the budget (--out-of-core asks for it whatever the cloud's size).
/// `budget_source` says where a given budget comes from in the report ("" : --max-memory).
[[nodiscard]] MemoryPlan plan_out_of_core(std::size_t point_count, std::optional<std::uint64_t> budget,
                                          const std::string& budget_source = "");

}  // namespace vcm::cli
