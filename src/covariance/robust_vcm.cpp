// src/covariance/robust_vcm.cpp — the δ-VCM (distance to the empirical measure) by a lattice
// quadrature over the exact Voronoi cells; see include/vcm/covariance/robust_vcm.h.
#include "vcm/covariance/robust_vcm.h"

#include "common/parallel.h"
#include "covariance/validate_offset_radius.h"
#include "spatial/spatial_order.h"
#include "vcm/spatial/kd_tree.h"
#include "vcm/voronoi/convex_cell.h"
#include "vcm/voronoi/delaunay_neighbors.h"
#include "voronoi/clip_by_neighbors.h"
#include "voronoi/delaunay_threads.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace vcm {

namespace {

// One source cell's contributions, merged by target site.
struct Contributions {
  std::vector<std::pair<Eigen::Index, Covariance>> by_target;
  void add(Eigen::Index target, const Covariance& mass) {
    for (auto& [index, sum] : by_target)
      if (index == target) {
        sum += mass;
        return;
      }
    by_target.emplace_back(target, mass);
  }
};

// The lattice o + h·ℤ³ shared by every cell: o is the lowest corner of the cloud's bounding box,
// so the nodes move with the cloud (translation changes nothing but rounding) and do not depend
// on the points' order.
struct Lattice {
  Eigen::Vector3d origin;
  double spacing = 0.0;
};

// Lexicographic order of coordinates: decides which of two cells holds a node on their bisector,
// the same way from both sides.
bool lexicographically_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

struct CellGeometry {
  std::vector<Eigen::Vector3d> offsets;  // q − p for the Delaunay neighbours q
  std::vector<double> half_squared;      // |q − p|²/2: the bisector is {y : y·(q − p) = |q − p|²/2}
  std::vector<bool> site_wins_ties;      // p <lex q: a node on that bisector belongs to p
};

bool in_cell(const CellGeometry& cell, const Eigen::Vector3d& relative) {
  for (std::size_t n = 0; n < cell.offsets.size(); ++n) {
    const double side = relative.dot(cell.offsets[n]) - cell.half_squared[n];
    if (side > 0.0 || (side == 0.0 && !cell.site_wins_ties[n])) return false;
  }
  return true;
}

// Σ over the lattice nodes x of Vor(p) ∩ B(p,R) with δ(x) ≤ R of h³ (x − b(x))(x − b(x))ᵀ, each
// given to the sample nearest to b(x) among the k nearest samples of x.
void integrate_cell(const Points& points, Eigen::Index site, const DelaunayNeighbors& neighbors, const KdTree& tree,
                    double offset_radius, int neighbor_count, const Lattice& lattice, Contributions& out) {
  thread_local ConvexCell polytope;
  thread_local CellGeometry cell;
  thread_local std::vector<Neighbor> nearest;
  const Eigen::Vector3d p = points.row(site).transpose();
  const std::size_t row = static_cast<std::size_t>(site);
  const Eigen::Index* first = neighbors.indices.data() + neighbors.offsets[row];
  const Eigen::Index* last = neighbors.indices.data() + neighbors.offsets[row + 1];
  cell.offsets.clear();
  cell.half_squared.clear();
  cell.site_wins_ties.clear();
  for (const Eigen::Index* neighbor = first; neighbor != last; ++neighbor) {
    const Eigen::Vector3d q = points.row(*neighbor).transpose();
    cell.offsets.push_back(q - p);
    cell.half_squared.push_back(0.5 * (q - p).squaredNorm());
    cell.site_wins_ties.push_back(lexicographically_less(p, q));
  }
  out.by_target.clear();

  // The cell's bounding box (exact cell ∩ cube), then the lattice index range inside it.
  detail::clip_by_neighbors(points, site, first, last, offset_radius, polytope);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(offset_radius), high = Eigen::Vector3d::Constant(-offset_radius);
  for (const Eigen::Vector3d& vertex : polytope.vertices()) low = low.cwiseMin(vertex), high = high.cwiseMax(vertex);
  const double h = lattice.spacing;
  const Eigen::Vector3d start = lattice.origin - p;  // node (0,0,0) relative to p
  Eigen::Array3i first_index, last_index;
  for (int axis = 0; axis < 3; ++axis) {
    first_index[axis] = static_cast<int>(std::ceil((std::max(low[axis], -offset_radius) - start[axis]) / h));
    last_index[axis] = static_cast<int>(std::floor((std::min(high[axis], offset_radius) - start[axis]) / h));
  }
  const double squared_offset = offset_radius * offset_radius;
  const double node_volume = h * h * h;
  Eigen::Array3i index;
  for (index[0] = first_index[0]; index[0] <= last_index[0]; ++index[0])
    for (index[1] = first_index[1]; index[1] <= last_index[1]; ++index[1])
      for (index[2] = first_index[2]; index[2] <= last_index[2]; ++index[2]) {
        const Eigen::Vector3d relative = start + h * index.cast<double>().matrix();
        if (relative.squaredNorm() > squared_offset || !in_cell(cell, relative)) continue;
        tree.nearest(p + relative, neighbor_count, nearest);
        // b(x) and δ²(x), relative to p (the cloud may lie far from the origin).
        Eigen::Vector3d barycentre = Eigen::Vector3d::Zero();
        double squared_distance_sum = 0.0;
        for (const Neighbor& n : nearest) {
          barycentre += points.row(n.index).transpose() - p;
          squared_distance_sum += n.squared_distance;
        }
        const double count = static_cast<double>(nearest.size());
        if (squared_distance_sum > count * squared_offset) continue;  // δ(x) > R: outside {δ ≤ R}
        barycentre /= count;
        Eigen::Index target = nearest.front().index;
        double closest = std::numeric_limits<double>::infinity();
        for (const Neighbor& n : nearest) {
          const double squared = (points.row(n.index).transpose() - p - barycentre).squaredNorm();
          if (squared < closest) closest = squared, target = n.index;
        }
        const Eigen::Vector3d arm = relative - barycentre;
        out.add(neighbors.site_of[static_cast<std::size_t>(target)], node_volume * (arm * arm.transpose()));
      }
}

}  // namespace

CovarianceList compute_robust_vcm(const Points& points, double offset_radius, const RobustVcmOptions& options) {
  if (options.neighbor_count < 1)
    throw std::invalid_argument("neighbor_count (k of the delta-VCM) must be >= 1, got " + std::to_string(options.neighbor_count));
  detail::validate_points(points, std::max<Eigen::Index>(4, options.neighbor_count));
  detail::validate_offset_radius(offset_radius);
  const double spacing = options.grid_spacing > 0.0 ? options.grid_spacing : offset_radius / 40.0;
  if (!(options.grid_spacing >= 0.0) || !std::isfinite(options.grid_spacing) || spacing < offset_radius / 1000.0)
    throw std::invalid_argument("grid_spacing must be 0 (R/40) or within [R/1000, inf), got " +
                                std::to_string(options.grid_spacing));
  detail::check_threads(options.threads);

  const DelaunayNeighbors neighbors = delaunay_neighbors(
      points, {.threads = detail::delaunay_threads(options.threads), .offset_radius = offset_radius});
  const KdTree tree(points);
  const Lattice lattice{.origin = points.colwise().minCoeff().transpose(), .spacing = spacing};

  // Sites (one per set of bit-identical copies) in a spatial order, in blocks of a fixed size:
  // the cells of a block are integrated in parallel, then their contributions are added in the
  // block's order. The order of the sums is thus the same for every thread count.
  std::vector<Eigen::Index> sites;
  for (const std::uint32_t i : detail::spatial_order(points))
    if (neighbors.site_of[i] == static_cast<Eigen::Index>(i)) sites.push_back(i);
  CovarianceList site_mass(static_cast<std::size_t>(points.rows()), Covariance::Zero());
  constexpr std::size_t kBlock = 8192;
  std::vector<Contributions> block(std::min(kBlock, sites.size()));
  for (std::size_t first = 0; first < sites.size(); first += kBlock) {
    const std::size_t count = std::min(kBlock, sites.size() - first);
    const ProgressCallback block_progress =
        options.progress ? ProgressCallback([&](std::size_t done, std::size_t) { options.progress(first + done, sites.size()); })
                         : nullptr;
    detail::for_each_index(count, options.threads, block_progress, [&](std::size_t k) {
      integrate_cell(points, sites[first + k], neighbors, tree, offset_radius, options.neighbor_count, lattice, block[k]);
    });
    for (std::size_t k = 0; k < count; ++k)
      for (const auto& [target, mass] : block[k].by_target) site_mass[static_cast<std::size_t>(target)] += mass;
  }
  CovarianceList result(static_cast<std::size_t>(points.rows()));
  for (std::size_t i = 0; i < result.size(); ++i)
    result[i] = site_mass[static_cast<std::size_t>(neighbors.site_of[i])] / neighbors.copy_count[i];
  return result;
}

}  // namespace vcm
