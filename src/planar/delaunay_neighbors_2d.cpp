// src/planar/delaunay_neighbors_2d.cpp — see delaunay_neighbors_2d.h.
//
// Steps: (1) group bit-identical rows (lexicographic sort); (2) triangulate the representatives
// (CGAL's range insertion sorts them spatially first); (3) one pass over the finite edges (valid
// in dimensions 1 and 2) collects both directions of every edge; (4) CSR, each list sorted, and
// copies receive their representative's list.
#include "delaunay_neighbors_2d.h"

#include "common/copy_groups.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace vcm::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<Eigen::Index, Kernel>;  // info = row
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

}  // namespace

DelaunayNeighbors2 delaunay_neighbors_2d(const Points2& points) {
  const auto row_count = static_cast<std::size_t>(points.rows());
  DelaunayNeighbors2 result;
  // (1)
  const std::vector<Eigen::Index> order = lexicographic_order(points);
  CopyGroups groups = copy_groups(points, order);
  result.site_of = std::move(groups.site_of);
  result.copy_count = std::move(groups.copy_count);
  std::vector<std::pair<Kernel::Point_2, Eigen::Index>> sites;  // the representatives, in lexicographic order
  for (const Eigen::Index row : order)
    if (result.site_of[static_cast<std::size_t>(row)] == row) sites.emplace_back(Kernel::Point_2(points(row, 0), points(row, 1)), row);
  // (2)
  Delaunay triangulation;
  const std::size_t site_count = sites.size();
  triangulation.insert(sites.begin(), sites.end());
  if (triangulation.number_of_vertices() != site_count)
    throw std::logic_error("delaunay_neighbors_2d: CGAL kept " + std::to_string(triangulation.number_of_vertices()) +
                           " of " + std::to_string(site_count) + " distinct sites");
  // (3)
  std::vector<std::pair<Eigen::Index, Eigen::Index>> directed;
  if (triangulation.dimension() >= 1) {
    directed.reserve(6 * site_count);
    for (auto edge = triangulation.finite_edges_begin(); edge != triangulation.finite_edges_end(); ++edge) {
      const auto face = edge->first;
      const int i = edge->second;
      const Eigen::Index a = face->vertex(Delaunay::cw(i))->info();
      const Eigen::Index b = face->vertex(Delaunay::ccw(i))->info();
      directed.emplace_back(a, b);
      directed.emplace_back(b, a);
    }
  }
  std::sort(directed.begin(), directed.end());
  // (4)
  std::vector<std::size_t> site_begin(row_count + 1, 0);
  for (const auto& [from, to] : directed) ++site_begin[static_cast<std::size_t>(from) + 1];
  std::partial_sum(site_begin.begin(), site_begin.end(), site_begin.begin());
  result.offsets.resize(row_count + 1);
  result.offsets[0] = 0;
  for (std::size_t i = 0; i < row_count; ++i) {
    const auto site = static_cast<std::size_t>(result.site_of[i]);
    result.offsets[i + 1] = result.offsets[i] + (site_begin[site + 1] - site_begin[site]);
  }
  result.indices.resize(result.offsets[row_count]);
  for (std::size_t i = 0; i < row_count; ++i) {
    const auto site = static_cast<std::size_t>(result.site_of[i]);
    for (std::size_t k = site_begin[site]; k < site_begin[site + 1]; ++k)
      result.indices[result.offsets[i] + (k - site_begin[site])] = directed[k].second;
  }
  return result;
}

}  // namespace vcm::detail
