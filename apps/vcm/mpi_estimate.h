// apps/vcm/mpi_estimate.h — `mpirun -np K vcm estimate INPUT -o OUTPUT [options]`: the tiles of
// `vcm estimate --tile-points N` (include/vcm/pipeline/tiles.h) shared among K processes.
//
// In: the session (mpi_session.h, K > 1 ranks), the parsed command. Every rank reads the whole
// INPUT, plans the same tiles (plan_tiles is deterministic), deals them with deal_tiles() and runs
// its own (estimate_tiles for a selection); rank 0 gathers the rows each rank owns and writes
// OUTPUT with the writer of one process. Out: OUTPUT, equal byte for byte to `vcm estimate` in one
// process with the same --tile-points, and the exit code, the same on every rank. Only rank 0
// prints; docs/scale.md is the user's side of it.
#pragma once

#include "estimate_options.h"
#include "mpi_session.h"
#include "vcm/pipeline/tiles.h"

#include <cstddef>
#include <string>
#include <vector>

namespace vcm::cli {

/// The smallest tile a shared run makes by default: smaller tiles cost more halo than they gain
/// (400k points of a noisy surface, default radii: 1.13 points processed per point owned with 2
/// tiles, 1.27 with 4, 1.41 with 8).
inline constexpr std::size_t kSmallestDefaultTile = 20000;

/// The tile size of a shared run without --tile-points: ceil(N / P), at least
/// kSmallestDefaultTile, P the fewest tiles (a power of two, as the k-d split makes them) that
/// K processes share within 25% of an even share: P = K for K a power of two, 8 for K = 3, at
/// most 8K. Fewer tiles, less halo.
[[nodiscard]] std::size_t default_tile_points(std::size_t point_count, int processes);

/// What a tile costs: the points it processes (owned and halo), none for a tile that owns none.
[[nodiscard]] std::size_t tile_load(const Tile& tile);

/// The tiles of each of `processes` ranks, each list increasing: largest load first, each onto
/// the rank with the least load so far (the lowest rank among equals; equal loads by tile
/// index), so that every rank computes the same deal.
[[nodiscard]] std::vector<std::vector<std::size_t>> deal_tiles(const std::vector<Tile>& tiles, int processes);

/// Runs `vcm estimate` as this rank of session.size() processes (collective: every rank calls
/// it with the same arguments). Returns the exit code (conventions.md), the same on every rank;
/// rank 0 prints the failure's line. Throws only where the ranks may be out of step (the
/// caller aborts the job then).
[[nodiscard]] int estimate_across_processes(const MpiSession& session, const std::string& input,
                                            const std::string& output, const EstimateSettings& settings);

}  // namespace vcm::cli
