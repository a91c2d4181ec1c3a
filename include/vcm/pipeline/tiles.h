// include/vcm/pipeline/tiles.h — a cloud cut into tiles with exact halos (docs/method.md, "Tiles").
//
// The VCM is local: V(p) depends only on the samples within 2R of p (eq. 2.1: the bisector of p
// and a sample farther than 2R lies outside B(p, R)), the convolution (eq. 2.2) adds r, and each
// later stage (the fit, the open-border test, the feature tests, the crease normals) adds its own
// neighbourhood. A tile is the points it owns and a halo: every other point within halo_width()
// of the owned points' bounding box. The pipeline run on a tile alone then gives each point it
// owns the whole cloud's estimates, up to floating-point summation order (and to which sample
// a k-nearest rule keeps among samples tied exactly in distance, in the Knn kernel only).
//
// In: the cloud, EstimateOptions (options.tile_points asks estimate() for this), the radii.
// Out: the tiles (input rows), and the estimates in input order as estimate() returns them.
//
//   const double halo = vcm::halo_width(options, R, r);
//   for (const vcm::Tile& tile : vcm::split_into_tiles(points, 1'000'000, halo)) ...
#pragma once

#include "vcm/pipeline/estimate.h"

#include <cstdint>
#include <vector>

namespace vcm {

/// One tile: the input rows whose estimates it gives, and those it only reads.
struct Tile {
  std::vector<std::uint32_t> owned;  //!< increasing
  std::vector<std::uint32_t> halo;   //!< increasing, disjoint from owned
};

/// The width of the halo that makes a tile's estimates of its own points exact, for the exact 3D
/// pipeline with these options and radii R (offset) and r (convolution): 3.5r + max(2R, 1.5r)
/// with R ≤ r (the cell-axis feature tests), 2R + 5r with R > r, max(2R + r, 2r) with
/// normals_only (the derivation, stage by stage, is in docs/method.md, "Tiles"). A worst case:
/// the feature tests' chains of neighbourhoods rarely all point the same way. For Kernel::Knn pass as r the larger of r and
/// the largest distance from a point to its max(k, 6)-th nearest sample.
[[nodiscard]] double halo_width(const EstimateOptions& options, double offset_radius, double convolution_radius);

/// Cuts the cloud by point count: the longest axis of the points' bounding box is split at the
/// median (ties by row) until a part holds at most max_tile_points points, so dense and sparse
/// regions get tiles of equal counts; each part's halo is every other point whose distance to
/// the part's bounding box is at most halo_width. Depends only on the points and their order.
///
/// @throws std::invalid_argument if max_tile_points is 0 or halo_width is negative or not finite
[[nodiscard]] std::vector<Tile> split_into_tiles(const Points& points, std::size_t max_tile_points, double halo_width);

/// estimate(points, options) tile by tile: the radii, the normals' orientation centre and the
/// other whole-cloud figures are derived once from the whole cloud, each tile runs alone (owned
/// rows then halo rows) and gives the rows it owns. Tiles may be empty; a tile whose halo is too
/// thin gives its owned points the estimates of a cloud cut at its halo (the tests use this).
///
/// @throws std::invalid_argument as estimate() does, or if the tiles' owned rows are not each
///         input row exactly once
[[nodiscard]] Estimates estimate_tiles(const Points& points, const std::vector<Tile>& tiles,
                                       const EstimateOptions& options = {});

/// The tiles estimate() makes with options.tile_points (required): the radii derived from the
/// whole cloud as estimate() derives them, halo_width() for them, split_into_tiles().
///
/// @throws std::invalid_argument as estimate() does, or if options.tile_points is empty
[[nodiscard]] std::vector<Tile> plan_tiles(const Points& points, const EstimateOptions& options);

/// estimate_tiles() for the tiles whose indices are in `selected` only, as one of several
/// processes that share the tiles (MPI): the rows those tiles own hold their estimates, the other
/// rows zeros (every array empty if no selected tile owns a point; no warning on the share of
/// edge points, which is the whole cloud's). The union over the processes of their owned rows is estimate_tiles(points, tiles,
/// options), bit for bit.
///
/// @throws std::invalid_argument as estimate_tiles() does, or for an index not below tiles.size()
[[nodiscard]] Estimates estimate_tiles(const Points& points, const std::vector<Tile>& tiles, const EstimateOptions& options,
                                       const std::vector<std::size_t>& selected);

/// The fewest tiles that `processes` processes share within 25% of an even share each, when the
/// tiles are of about equal load: a power of two, as splits into halves make them; `processes`
/// for a power of two, 8 for 3, at most 8 × processes (ceil(P / K) K <= P + K <= 1.25 P once
/// P >= 4K). 1 for one process.
[[nodiscard]] std::size_t shared_tile_count(int processes);

/// The process of each tile, for `processes` processes sharing tiles of these loads: largest
/// load first (equal loads by index), each onto the process with the least so far (the lowest
/// among equals), so that every process computes the same deal.
[[nodiscard]] std::vector<int> deal_by_load(const std::vector<std::size_t>& loads, int processes);

/// The warnings estimate() gives on the whole cloud's flags (most points edges, or most on an open
/// border: radii that do not fit the cloud), for estimates put together from the shares of the
/// tiles, which estimate_tiles(..., selected) leaves out: added to estimates.warnings, each sent
/// to options.log as estimate() sends it.
void add_share_warnings(Estimates& estimates, const EstimateOptions& options);

}  // namespace vcm
