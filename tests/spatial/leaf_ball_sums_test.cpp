// tests/spatial/leaf_ball_sums_test.cpp — the convolution's SIMD leaf kernel against a plain loop,
// bit for bit, for every vector width this CPU runs.
#include "spatial/leaf_ball_sums.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

namespace vcm::detail {
namespace {

constexpr std::size_t kLanes = kLeafLanes;

// One leaf pair: queries and sums as rows padded to kLanes (as the tree keeps them), sources.
struct LeafPair {
  std::array<std::vector<double>, 3> query_rows, source_rows;
  std::array<std::vector<double>, 6> sum_rows;
  std::vector<PackedSymmetric> matrices;
  std::uint32_t query_count = 0, source_count = 0;
};

// Coordinates on a grid of step 1/4 shifted by `shift`: squared distances to the queries are then
// exact, and many are exactly r² = 1, so the test also pins down that the ball is closed.
LeafPair random_leaf_pair(std::mt19937& generator, double shift) {
  std::uniform_int_distribution<int> count(1, static_cast<int>(kLanes)), cell(-6, 6);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  LeafPair pair;
  pair.query_count = static_cast<std::uint32_t>(count(generator));
  pair.source_count = static_cast<std::uint32_t>(count(generator));
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < kLanes; ++i) pair.query_rows[axis].push_back(shift + 0.25 * cell(generator));
    for (std::uint32_t p = 0; p < pair.source_count; ++p) pair.source_rows[axis].push_back(shift + 0.25 * cell(generator));
  }
  for (auto& row : pair.sum_rows)
    for (std::size_t i = 0; i < kLanes; ++i) row.push_back(entry(generator));
  pair.matrices.resize(pair.source_count);
  for (PackedSymmetric& m : pair.matrices)
    for (double& value : m) value = entry(generator);
  return pair;
}

// The loop per query that the lanes replace. (The tests are built for baseline x86-64, which has
// no fused multiply-add, so `weight * value` is rounded before it is added, as in the kernel.)
std::array<std::vector<double>, 6> loop_per_query(const LeafPair& pair, double squared_radius) {
  std::array<std::vector<double>, 6> sums = pair.sum_rows;
  for (std::uint32_t q = 0; q < pair.query_count; ++q) {
    for (std::uint32_t p = 0; p < pair.source_count; ++p) {
      const double dx = pair.source_rows[0][p] - pair.query_rows[0][q];
      const double dy = pair.source_rows[1][p] - pair.query_rows[1][q];
      const double dz = pair.source_rows[2][p] - pair.query_rows[2][q];
      const double weight = dx * dx + dy * dy + dz * dz <= squared_radius ? 1.0 : 0.0;
      for (int k = 0; k < 6; ++k) sums[k][q] += weight * pair.matrices[p][k];
    }
  }
  return sums;
}

std::array<std::vector<double>, 6> kernel(LeafPair pair, double squared_radius, SimdWidth width) {
  LeafQueries queries{};
  LeafSources sources{};
  for (int axis = 0; axis < 3; ++axis) {
    queries.coordinates[axis] = pair.query_rows[axis].data();
    sources.coordinates[axis] = pair.source_rows[axis].data();
  }
  for (int k = 0; k < 6; ++k) queries.sums[k] = pair.sum_rows[k].data();
  queries.count = pair.query_count;
  sources.matrices = pair.matrices.data();
  sources.count = pair.source_count;
  add_ball_sums(queries, sources, squared_radius, width);
  return pair.sum_rows;
}

TEST(LeafBallSums, EveryWidthEqualsTheLoopPerQueryBitForBit) {
  std::mt19937 generator(17);
  int on_sphere = 0;
  for (const SimdWidth width : supported_simd_widths()) {
    SCOPED_TRACE(static_cast<int>(width));
    for (const double shift : {0.0, 1e6}) {
      for (int trial = 0; trial < 300; ++trial) {
        const LeafPair pair = random_leaf_pair(generator, shift);
        const auto expected = loop_per_query(pair, 1.0);
        // Lanes past the leaf's queries keep their sums: the tree's rows hold other points there.
        ASSERT_EQ(kernel(pair, 1.0, width), expected) << "trial " << trial << ", shift " << shift;
        for (std::uint32_t q = 0; q < pair.query_count; ++q)
          for (std::uint32_t p = 0; p < pair.source_count; ++p) {
            double squared = 0.0;
            for (int axis = 0; axis < 3; ++axis) {
              const double d = pair.source_rows[axis][p] - pair.query_rows[axis][q];
              squared += d * d;
            }
            on_sphere += squared == 1.0;
          }
      }
    }
  }
  EXPECT_GT(on_sphere, 100);  // the closed ball's boundary was exercised
}

// Changing one bit of the test's own data must show: the comparison above is not vacuous.
TEST(LeafBallSums, ASourceMovedOffTheSphereChangesTheSums) {
  std::mt19937 generator(5);
  LeafPair pair = random_leaf_pair(generator, 0.0);
  pair.query_count = 1;
  pair.source_count = 1;
  pair.matrices.resize(1);
  for (int axis = 0; axis < 3; ++axis) {
    pair.query_rows[axis][0] = 0.0;
    pair.source_rows[axis].assign(1, axis == 0 ? 1.0 : 0.0);  // |p − x| = r: inside
  }
  const auto inside = kernel(pair, 1.0, widest_simd());
  EXPECT_EQ(inside[0][0], pair.sum_rows[0][0] + pair.matrices[0][0]);
  pair.source_rows[0][0] = std::nextafter(1.0, 2.0);  // just outside
  const auto outside = kernel(pair, 1.0, widest_simd());
  EXPECT_EQ(outside[0][0], pair.sum_rows[0][0]);
}

}  // namespace
}  // namespace vcm::detail
