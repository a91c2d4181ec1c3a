// src/render/depth_buffer.h — the z-buffer of vcm::render (src/render/render.cpp): which point
// owns each sample of the supersampled frame and at what depth, the discs drawn into it, and the
// closing of gaps between discs. In: projected discs (sample coordinates, depths along the view);
// out: per sample, the nearest point's row (−1: background) and its depth.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace vcm::detail {

/// A width × height frame of samples, row-major, top row first.
struct DepthBuffer {
  int width, height;
  std::vector<float> depth;         //!< along the view, away from the eye; +inf = background
  std::vector<std::int32_t> owner;  //!< the row of the point seen there, -1 = background
  DepthBuffer(int frame_width, int frame_height)
      : width(frame_width), height(frame_height),
        depth(static_cast<std::size_t>(frame_width) * frame_height, std::numeric_limits<float>::infinity()),
        owner(static_cast<std::size_t>(frame_width) * frame_height, -1) {}
  [[nodiscard]] std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
};

/// Draws point `row` as a disc of `radius` samples centred at (x, y) (continuous sample
/// coordinates: sample (i, j) covers [i, i+1) × [j, j+1)), whose depth at distance d from the
/// centre is depth − world_radius·sqrt(1 − d²/radius²), a sphere's cap: overlapping discs of one
/// surface meet along their bisector instead of the later one hiding the earlier. A sample keeps
/// the nearer depth; on a tie, the point drawn first.
void splat(DepthBuffer& buffer, std::int32_t row, double x, double y, double depth, double radius, double world_radius);

/// Closes the gaps between discs through which a farther surface, or the background, shows: a
/// sample whose probes at `radius` samples are nearer by more than `depth_jump` on both sides,
/// along at least three of the four axes (horizontal, vertical, the two diagonals), takes the
/// nearest probe's point. A real border has surface on one side only and stays as it is.
void fill_holes(DepthBuffer& buffer, double radius, double depth_jump);

}  // namespace vcm::detail
