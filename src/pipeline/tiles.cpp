// src/pipeline/tiles.cpp — tiles with exact halos and the tiled run (include/vcm/pipeline/tiles.h).
#include "vcm/pipeline/tiles.h"

#include "pipeline/estimate_stages.h"
#include "pipeline/report.h"
#include "spatial/median_split.h"
#include "vcm/spatial/kd_tree.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

// rows[begin, end) is a part of the cloud, `candidates` (increasing) every row within the halo
// of the part's parent: the part's tiles are appended to `tiles`.
void split_part(const Points& points, std::vector<std::uint32_t>& rows, std::uint32_t begin, std::uint32_t end,
                const std::vector<std::uint32_t>& candidates, std::size_t max_tile_points, double halo_squared,
                std::vector<Tile>& tiles) {
  const auto [lo, hi] = detail::bounding_box(points, rows, begin, end);
  std::vector<std::uint32_t> near;
  for (const std::uint32_t row : candidates) {
    const Eigen::Vector3d q = points.row(row).transpose();
    if (detail::squared_box_gap(q, q, lo, hi) <= halo_squared) near.push_back(row);
  }
  if (end - begin <= max_tile_points) {
    Tile tile;
    tile.owned.assign(rows.begin() + begin, rows.begin() + end);
    std::sort(tile.owned.begin(), tile.owned.end());
    std::set_difference(near.begin(), near.end(), tile.owned.begin(), tile.owned.end(), std::back_inserter(tile.halo));
    tiles.push_back(std::move(tile));
    return;
  }
  const std::uint32_t middle = detail::split_at_median(points, rows, begin, end, lo, hi);
  split_part(points, rows, begin, middle, near, max_tile_points, halo_squared, tiles);
  split_part(points, rows, middle, end, near, max_tile_points, halo_squared, tiles);
}

// Each input row owned by exactly one tile, every halo row a row of the cloud.
void check_partition(const std::vector<Tile>& tiles, Eigen::Index count) {
  std::vector<char> owned(static_cast<std::size_t>(count), 0);
  for (const Tile& tile : tiles) {
    for (const std::uint32_t row : tile.owned) {
      if (row >= owned.size()) throw std::invalid_argument("tiles: owned row " + std::to_string(row) + " is not a row of the cloud");
      if (owned[row]++ != 0) throw std::invalid_argument("tiles: row " + std::to_string(row) + " is owned by two tiles");
    }
    for (const std::uint32_t row : tile.halo)
      if (row >= owned.size()) throw std::invalid_argument("tiles: halo row " + std::to_string(row) + " is not a row of the cloud");
  }
  if (const auto missing = std::find(owned.begin(), owned.end(), 0); missing != owned.end())
    throw std::invalid_argument("tiles: row " + std::to_string(missing - owned.begin()) + " is owned by no tile");
}

// The tile's points, owned rows first.
Points tile_points(const Points& points, const Tile& tile, double halo) {
  const auto own_count = static_cast<Eigen::Index>(tile.owned.size() + tile.halo.size());
  Points result(own_count, 3);
  Eigen::Index k = 0;
  for (const std::uint32_t row : tile.owned) result.row(k++) = points.row(row);
  for (const std::uint32_t row : tile.halo) result.row(k++) = points.row(row);
  detail::pad_small_tile(result, own_count, halo);
  return result;
}

// Every Estimates array with rows, each row of `from` below `owned.size()` copied to row owned[k].
void copy_owned_rows(const Estimates& from, const std::vector<std::uint32_t>& owned, Eigen::Index count, Estimates& to) {
  const auto copy_matrix = [&](const Estimates::Matrix& source, Estimates::Matrix& target) {
    if (source.rows() == 0) return;
    if (target.rows() == 0) target.resize(count, source.cols());
    for (std::size_t k = 0; k < owned.size(); ++k) target.row(owned[k]) = source.row(static_cast<Eigen::Index>(k));
  };
  const auto copy_vector = [&](const auto& source, auto& target) {
    if (source.size() == 0) return;
    if (target.size() == 0) target.resize(count);
    for (std::size_t k = 0; k < owned.size(); ++k) target[owned[k]] = source[static_cast<Eigen::Index>(k)];
  };
  copy_matrix(from.normals, to.normals);
  copy_matrix(from.eigenvalues, to.eigenvalues);
  copy_vector(from.edge_scores, to.edge_scores);
  copy_matrix(from.principal_curvatures, to.principal_curvatures);
  copy_matrix(from.principal_directions, to.principal_directions);
  copy_vector(from.mean_abs_curvature, to.mean_abs_curvature);
  copy_vector(from.edge, to.edge);
  copy_matrix(from.edge_directions, to.edge_directions);
  copy_vector(from.corner, to.corner);
  copy_vector(from.boundary, to.boundary);
  copy_matrix(from.raw_vcm, to.raw_vcm);
}

// The tiles listed in `selected` (all when null), one after another.
Estimates run_tiles(const Points& points, const std::vector<Tile>& tiles, const EstimateOptions& options,
                    const detail::CloudContext& context, double halo, const detail::Report& report,
                    const std::vector<std::size_t>* selected = nullptr) {
  EstimateOptions tile_options = options;
  tile_options.tile_points.reset();
  tile_options.log = nullptr;
  tile_options.progress = nullptr;
  const detail::Report silent(tile_options);
  const ProgressCallback progress = report.stage("tiles");
  Estimates result;
  result.offset_radius = context.radii.offset_radius;
  result.convolution_radius = context.radii.convolution_radius;
  result.offset_radius_origin = context.radii.offset_origin;
  result.convolution_radius_origin = context.radii.convolution_origin;
  result.warnings = context.warnings;
  const std::size_t count = selected != nullptr ? selected->size() : tiles.size();
  for (std::size_t k = 0; k < count; ++k) {
    const Tile& tile = tiles[selected != nullptr ? (*selected)[k] : k];
    if (!tile.owned.empty()) {
      const detail::SpatialCopy sorted = detail::spatial_copy(tile_points(points, tile, halo));
      const Estimates part = detail::estimate_sorted(tile_options, context, sorted.points, sorted.rank, silent);
      copy_owned_rows(part, tile.owned, points.rows(), result);
    }
    if (progress) progress(k + 1, count);
  }
  if (selected == nullptr) detail::warn_if_mostly_features(result, report);  // a share of the whole cloud
  return result;
}

// The largest distance from a point to its count-th nearest sample (itself the first): how far
// Kernel::Knn's neighbourhoods reach.
double largest_neighbor_distance(const Points& points, int count) {
  const KdTree tree(points);
  return tbb::parallel_reduce(
      tbb::blocked_range<Eigen::Index>(0, points.rows(), 4096), 0.0,
      [&](const tbb::blocked_range<Eigen::Index>& rows, double farthest) {
        std::vector<Neighbor> nearest;
        for (Eigen::Index i = rows.begin(); i != rows.end(); ++i) {
          tree.nearest(points.row(i).transpose(), count, nearest);
          if (!nearest.empty()) farthest = std::max(farthest, nearest.back().squared_distance);
        }
        return farthest;
      },
      [](double a, double b) { return std::max(a, b); });
}

// halo_width() for the context's radii; with Kernel::Knn, r is the k-th neighbours' reach if larger.
double tile_halo(const Points& points, const EstimateOptions& options, const detail::CloudContext& context, double& reach) {
  reach = context.radii.convolution_radius;
  if (options.kernel == Kernel::Knn)
    reach = std::max(reach, std::sqrt(largest_neighbor_distance(points, std::max(options.neighbor_count, 6))));
  return halo_width(options, context.radii.offset_radius, reach);
}

}  // namespace

std::string detail::halo_formula(const EstimateOptions& options, double offset_radius, double convolution_radius) {
  if (options.normals_only) return "max(2 R + r, 2 r)";
  return offset_radius > convolution_radius ? "2 R + 5 r" : "3.5 r + max(2 R, 1.5 r)";
}

double halo_width(const EstimateOptions& options, double offset_radius, double convolution_radius) {
  const double R = offset_radius, r = convolution_radius;
  // docs/method.md, "Tiles": the reach of each stage, added along the chains that feed the output.
  if (options.normals_only) return std::max(2.0 * R + r, 2.0 * r);
  if (R > r) return 2.0 * R + 5.0 * r;
  return 3.5 * r + std::max(2.0 * R, 1.5 * r);
}

std::vector<Tile> split_into_tiles(const Points& points, std::size_t max_tile_points, double halo_width) {
  if (max_tile_points == 0) throw std::invalid_argument("max_tile_points must be >= 1, got 0");
  if (!(halo_width >= 0.0 && std::isfinite(halo_width)))
    throw std::invalid_argument("halo_width must be a finite number >= 0, got " + detail::number_text(halo_width));
  std::vector<Tile> tiles;
  if (points.rows() == 0) return tiles;
  std::vector<std::uint32_t> rows(static_cast<std::size_t>(points.rows()));
  std::iota(rows.begin(), rows.end(), 0u);
  const double halo = halo_width * (1.0 + detail::kHaloMargin);
  split_part(points, rows, 0, static_cast<std::uint32_t>(rows.size()), std::vector<std::uint32_t>(rows), max_tile_points,
             halo * halo, tiles);
  return tiles;
}

namespace {

// estimate_tiles() for all tiles or the selected ones: checks, then the whole cloud's context.
Estimates checked_tiles(const Points& points, const std::vector<Tile>& tiles, const EstimateOptions& options,
                        const std::vector<std::size_t>* selected) {
  EstimateOptions checked = options;
  checked.tile_points = 1;  // the options a tiled run accepts
  validate(checked, 3);
  detail::check_points(points);
  check_partition(tiles, points.rows());
  if (selected != nullptr)
    for (const std::size_t index : *selected)
      if (index >= tiles.size())
        throw std::invalid_argument("tiles: selected tile " + std::to_string(index) + " of " + std::to_string(tiles.size()));
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  return arena.execute([&] {
    const detail::Report report(options);
    const detail::CloudContext context =
        detail::cloud_context(points, options, report);
    double reach = 0.0;
    return run_tiles(points, tiles, options, context, tile_halo(points, options, context, reach), report, selected);
  });
}

}  // namespace

Estimates estimate_tiles(const Points& points, const std::vector<Tile>& tiles, const EstimateOptions& options) {
  return checked_tiles(points, tiles, options, nullptr);
}

Estimates estimate_tiles(const Points& points, const std::vector<Tile>& tiles, const EstimateOptions& options,
                         const std::vector<std::size_t>& selected) {
  return checked_tiles(points, tiles, options, &selected);
}

std::vector<Tile> plan_tiles(const Points& points, const EstimateOptions& options) {
  if (!options.tile_points) throw std::invalid_argument("--tile-points: plan_tiles needs a tile size");
  validate(options, 3);
  detail::check_points(points);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  return arena.execute([&] {
    EstimateOptions silent_options = options;
    silent_options.log = nullptr;
    silent_options.progress = nullptr;
    const detail::Report silent(silent_options);
    const detail::CloudContext context = detail::cloud_context(points, options, silent);
    double reach = 0.0;
    return split_into_tiles(points, *options.tile_points, tile_halo(points, options, context, reach));
  });
}

void detail::pad_small_tile(Points& points, Eigen::Index own_count, double halo) {
  if (own_count >= 4) return;
  points.conservativeResize(4, 3);
  const Eigen::RowVector3d lo = points.topRows(own_count).colwise().minCoeff(), hi = points.topRows(own_count).colwise().maxCoeff();
  const double away = 4.0 * ((hi - lo).norm() + halo) + 1.0;
  for (Eigen::Index k = own_count, axis = 0; k < 4; ++k, ++axis) {
    points.row(k) = hi;
    points(k, axis % 3) += away * static_cast<double>(1 + axis / 3);
  }
}

std::size_t shared_tile_count(int processes) {
  const auto process_count = static_cast<std::size_t>(std::max(processes, 1));
  std::size_t tile_count = 1;
  while (tile_count < process_count || 4 * ((tile_count + process_count - 1) / process_count) * process_count > 5 * tile_count)
    tile_count *= 2;
  return tile_count;
}

std::vector<int> deal_by_load(const std::vector<std::size_t>& loads, int processes) {
  std::vector<std::size_t> largest_first(loads.size());
  std::iota(largest_first.begin(), largest_first.end(), std::size_t{0});
  std::stable_sort(largest_first.begin(), largest_first.end(), [&](std::size_t a, std::size_t b) { return loads[a] > loads[b]; });
  std::vector<std::size_t> process_loads(static_cast<std::size_t>(std::max(processes, 1)), 0);
  std::vector<int> process_of(loads.size(), 0);
  for (const std::size_t tile : largest_first) {
    const auto least = std::min_element(process_loads.begin(), process_loads.end()) - process_loads.begin();
    process_of[tile] = static_cast<int>(least);
    process_loads[static_cast<std::size_t>(least)] += loads[tile];
  }
  return process_of;
}

void add_share_warnings(Estimates& estimates, const EstimateOptions& options) {
  detail::warn_if_mostly_features(estimates, detail::Report(options));
}

Estimates detail::estimate_tiled(const Points& points, const EstimateOptions& options) {
  const Report report(options);
  const CloudContext context = cloud_context(points, options, report);
  double reach = 0.0;
  const double halo = tile_halo(points, options, context, reach);
  const std::vector<Tile> tiles = split_into_tiles(points, *options.tile_points, halo);
  std::size_t processed = 0;
  for (const Tile& tile : tiles) processed += tile.owned.size() + tile.halo.size();
  report.say("%zu tiles, halo %.6g (%s%s), %.2f points processed per point owned", tiles.size(), halo,
             detail::halo_formula(options, context.radii.offset_radius, reach).c_str(), options.kernel == Kernel::Knn ? ", r the k-th neighbour's reach" : "",
             static_cast<double>(processed) / static_cast<double>(points.rows()));
  return run_tiles(points, tiles, options, context, halo, report);
}

}  // namespace vcm
