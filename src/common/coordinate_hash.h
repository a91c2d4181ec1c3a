// src/common/coordinate_hash.h — choices that depend on a sample's coordinates, not its row
// (internal).
//
// A rule that picks samples by row, or in a k-d tree's order, picks different samples when the
// same cloud comes in another order or in parts (tiles, pipeline/tiles.h): which samples enter a
// fit must be a function of the samples themselves. In: coordinates. Out: a 64-bit hash of their
// bits (SplitMix64's finaliser as the mixer), and a subset of a neighbour list chosen by it.
#pragma once

#include "vcm/spatial/kd_tree.h"
#include "vcm/types.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace vcm::detail {

/// SplitMix64's finaliser: a bijection of 64-bit words that mixes every input bit into every output bit.
constexpr std::uint64_t mix_bits(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A hash of the bits of (x, y, z) and `salt`; -0.0 and 0.0 hash alike (one position).
inline std::uint64_t coordinate_hash(const Eigen::RowVector3d& point, std::uint64_t salt = 0) {
  std::uint64_t hash = mix_bits(salt + 0x9e3779b97f4a7c15ULL);
  for (int k = 0; k < 3; ++k) {
    const double coordinate = point[k] == 0.0 ? 0.0 : point[k];
    std::uint64_t bits = 0;
    std::memcpy(&bits, &coordinate, sizeof bits);
    hash = mix_bits(hash ^ bits);
  }
  return hash;
}

/// Keeps `count` of `samples` (rows of `points`): those of smallest coordinate hash, a uniform
/// random subset that depends only on the samples' positions (equal hashes are equal positions,
/// up to 2^-64, so which of them is kept changes nothing). No-op when count ≥ samples.size().
inline void keep_hashed_subset(const Points& points, std::size_t count, std::vector<Neighbor>& samples) {
  if (samples.size() <= count) return;
  thread_local std::vector<std::pair<std::uint64_t, Neighbor>> keyed;
  keyed.clear();
  for (const Neighbor& sample : samples) keyed.emplace_back(coordinate_hash(points.row(sample.index)), sample);
  std::nth_element(keyed.begin(), keyed.begin() + static_cast<std::ptrdiff_t>(count), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  samples.resize(count);
  for (std::size_t k = 0; k < count; ++k) samples[k] = keyed[k].second;
}

}  // namespace vcm::detail
