// src/spatial/leaf_radius_search.cpp — see leaf_radius_search.h.
//
// Why: the open-border test asks, for every point, for its 64 nearest samples within r. One
// nanoflann search per point tested each candidate with a branch and pushed it into a result set
// (a third of the test's time at 1M points). Here the 16 queries of a leaf share one walk of the
// tree: every leaf of points whose box comes within the radius of the queries' box is tested
// against all 16 queries in SIMD lanes, and each hit is appended without a branch.
#include "spatial/leaf_radius_search.h"

#include "spatial/median_split.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cstring>
#include <tuple>
#include <unordered_map>

namespace vcm::detail {
namespace {

// The found points of each lane, appended without a branch: every candidate is written at its
// lane's next slot, which advances only for a hit (the slots are sized for every candidate).
struct LaneHits {
  Neighbor* slots[kSearchLanes];
  std::uint32_t count[kSearchLanes];
};

// One source leaf against the kSearchLanes queries: d² = Σ (x − p)² over x, y, z in order, as
// nanoflann's L2 adaptor computes it, kept when d² ≤ r².
template <typename Lanes, typename LaneMask>
[[gnu::always_inline]] inline void test_source_leaf(const double (&query)[3][kSearchLanes], const double* const (&rows)[3],
                                                    const std::uint32_t* input_row, std::uint32_t begin, std::uint32_t end,
                                                    double squared_radius, LaneHits& hits) {
  constexpr int width = sizeof(Lanes) / sizeof(double);
  static_assert(sizeof(LaneMask) == sizeof(Lanes) && width > 1 && kSearchLanes % width == 0);
  constexpr int blocks = kSearchLanes / width;
  Lanes x[3][blocks];
  std::memcpy(x, query, sizeof x);
  for (std::uint32_t p = begin; p < end; ++p) {
    double squared[kSearchLanes];
    for (int block = 0; block < blocks; ++block) {
      const Lanes dx = x[0][block] - rows[0][p], dy = x[1][block] - rows[1][p], dz = x[2][block] - rows[2][p];
      const Lanes distance = dx * dx + dy * dy + dz * dz;
      std::memcpy(squared + block * width, &distance, sizeof distance);
    }
    const Eigen::Index row = input_row[p];
    for (std::uint32_t lane = 0; lane < kSearchLanes; ++lane) {
      hits.slots[lane][hits.count[lane]] = Neighbor{row, squared[lane]};
      hits.count[lane] += squared[lane] <= squared_radius ? 1u : 0u;
    }
  }
}

struct SourceLeaves {
  const double* const* rows;
  const std::uint32_t* input_row;
  const std::uint32_t* ranges;  // begin, end pairs
  std::size_t count;
};

template <typename Lanes, typename LaneMask>
[[gnu::always_inline]] inline void test_source_leaves(const double (&query)[3][kSearchLanes], const SourceLeaves& sources,
                                                      double squared_radius, LaneHits& hits) {
  const double* const rows[3] = {sources.rows[0], sources.rows[1], sources.rows[2]};
  for (std::size_t s = 0; s < sources.count; ++s)
    test_source_leaf<Lanes, LaneMask>(query, rows, sources.input_row, sources.ranges[2 * s], sources.ranges[2 * s + 1],
                                      squared_radius, hits);
}

#if VCM_X86_SIMD
__attribute__((target("avx512f"))) void test_source_leaves_avx512(const double (&query)[3][kSearchLanes],
                                                                  const SourceLeaves& sources, double squared_radius,
                                                                  LaneHits& hits) {
  test_source_leaves<Lanes8, LaneMask8>(query, sources, squared_radius, hits);
}
__attribute__((target("avx2"))) void test_source_leaves_avx2(const double (&query)[3][kSearchLanes],
                                                             const SourceLeaves& sources, double squared_radius,
                                                             LaneHits& hits) {
  test_source_leaves<Lanes4, LaneMask4>(query, sources, squared_radius, hits);
}
#endif
void test_source_leaves_sse2(const double (&query)[3][kSearchLanes], const SourceLeaves& sources, double squared_radius,
                             LaneHits& hits) {
  test_source_leaves<Lanes2, LaneMask2>(query, sources, squared_radius, hits);
}

}  // namespace

LeafRadiusSearch::LeafRadiusSearch(const Points& points) {
  const auto count = static_cast<std::uint32_t>(points.rows());
  input_row_.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) input_row_[i] = i;
  coordinates_ = CoordinateRows(count, kSearchLanes);  // a leaf's lanes are read from its first point
  if (count == 0) return;
  std::unordered_map<std::uint32_t, std::uint32_t> memo;
  nodes_.resize(subtree_nodes(count, kSearchLanes, memo));
  // Preorder: a node, its left subtree, its right subtree (median_split.h), halves built at once.
  const auto node_count = [&](std::uint32_t n) { return n <= kSearchLanes ? 1u : memo.at(n); };
  const auto build_at = [&](const auto& self, std::int32_t index, std::uint32_t begin, std::uint32_t end) -> void {
    Node& node = nodes_[index];
    node.begin = begin;
    node.end = end;
    const std::uint32_t size = end - begin;
    std::tie(node.box_min, node.box_max) = bounding_box(points, input_row_, begin, end);
    if (size <= kSearchLanes) {
      for (std::uint32_t i = begin; i < end; ++i)
        coordinates_.set(i, points, input_row_[i]);
      return;
    }
    const std::uint32_t middle = split_at_median(points, input_row_, begin, end, node.box_min, node.box_max);
    node.left = index + 1;
    node.right = node.left + static_cast<std::int32_t>(node_count(size / 2));
    const std::int32_t left = node.left, right = node.right;
    if (size > kParallelBuildPoints)
      tbb::parallel_invoke([&] { self(self, left, begin, middle); }, [&] { self(self, right, middle, end); });
    else {
      self(self, left, begin, middle);
      self(self, right, middle, end);
    }
  };
  build_at(build_at, 0, 0, count);
  for (std::int32_t index = 0; index < static_cast<std::int32_t>(nodes_.size()); ++index)
    if (nodes_[index].left < 0) leaves_.push_back(index);
}

std::span<const std::uint32_t> LeafRadiusSearch::leaf_rows(std::size_t leaf) const {
  const Node& node = nodes_[leaves_[leaf]];
  return {input_row_.data() + node.begin, node.end - node.begin};
}

double LeafRadiusSearch::leaf_diagonal(std::size_t leaf) const {
  const Node& node = nodes_[leaves_[leaf]];
  return (node.box_max - node.box_min).norm();
}

void LeafRadiusSearch::collect(std::int32_t index, const Node& query, double squared_radius,
                               std::vector<std::uint32_t>& sources) const {
  const Node& node = nodes_[index];
  if (squared_box_gap(query.box_min, query.box_max, node.box_min, node.box_max) > squared_radius) return;
  if (node.left < 0) {
    sources.push_back(node.begin);
    sources.push_back(node.end);
    return;
  }
  collect(node.left, query, squared_radius, sources);
  collect(node.right, query, squared_radius, sources);
}

void LeafRadiusSearch::within_radius(std::size_t leaf, double radius, std::array<std::vector<Neighbor>, kSearchLanes>& found,
                                     SimdWidth width) const {
  const Node& query = nodes_[leaves_[leaf]];
  const double squared_radius = radius * radius;
  thread_local std::vector<std::uint32_t> ranges;
  ranges.clear();
  // The box gap is a lower bound on every pair's distance (each coordinate difference is at
  // least the gap, and rounding is monotone), so no leaf with a hit is left out.
  collect(0, query, squared_radius, ranges);
  std::uint32_t candidates = 0;
  for (std::size_t s = 0; s < ranges.size(); s += 2) candidates += ranges[s + 1] - ranges[s];
  double query_x[3][kSearchLanes];
  for (int axis = 0; axis < 3; ++axis) std::memcpy(query_x[axis], coordinates_.row(axis) + query.begin, sizeof query_x[axis]);
  // Each lane's slots: one per candidate (scratch, not initialised), copied out at the end.
  thread_local std::vector<Neighbor> slots;
  if (slots.size() < kSearchLanes * std::size_t{candidates}) slots.resize(2 * kSearchLanes * std::size_t{candidates});
  LaneHits hits{};
  for (std::uint32_t lane = 0; lane < kSearchLanes; ++lane) hits.slots[lane] = slots.data() + lane * std::size_t{candidates};
  const double* const rows[3] = {coordinates_.row(0), coordinates_.row(1), coordinates_.row(2)};
  const SourceLeaves sources{rows, input_row_.data(), ranges.data(), ranges.size() / 2};
  switch (width) {
#if VCM_X86_SIMD
    case SimdWidth::Avx512: test_source_leaves_avx512(query_x, sources, squared_radius, hits); break;
    case SimdWidth::Avx2: test_source_leaves_avx2(query_x, sources, squared_radius, hits); break;
#else
    case SimdWidth::Avx512:
    case SimdWidth::Avx2:  // not compiled off x86: the two-lane version finds the same points
#endif
    case SimdWidth::Sse2: test_source_leaves_sse2(query_x, sources, squared_radius, hits); break;
  }
  const std::uint32_t used = query.end - query.begin;
  for (std::uint32_t lane = 0; lane < kSearchLanes; ++lane)
    found[lane].assign(hits.slots[lane], hits.slots[lane] + (lane < used ? hits.count[lane] : 0));
}

}  // namespace vcm::detail
