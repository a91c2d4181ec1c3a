// src/render/depth_buffer.cpp — discs into the z-buffer and gaps closed (render/depth_buffer.h).
#include "render/depth_buffer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace vcm::detail {

void splat(DepthBuffer& buffer, std::int32_t row, double x, double y, double depth, double radius, double world_radius) {
  if (x + radius < 0.0 || y + radius < 0.0 || x - radius > buffer.width || y - radius > buffer.height) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(x - radius))), x1 = std::min(buffer.width - 1, static_cast<int>(std::ceil(x + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(y - radius))), y1 = std::min(buffer.height - 1, static_cast<int>(std::ceil(y + radius)));
  const double squared_radius = radius * radius;
  for (int sample_y = y0; sample_y <= y1; ++sample_y) {
    const double dy = sample_y + 0.5 - y;
    for (int sample_x = x0; sample_x <= x1; ++sample_x) {
      const double dx = sample_x + 0.5 - x;
      const double squared_distance = dx * dx + dy * dy;
      if (squared_distance > squared_radius) continue;
      const auto sample_depth = static_cast<float>(depth - world_radius * std::sqrt(1.0 - squared_distance / squared_radius));
      const std::size_t at = buffer.at(sample_x, sample_y);
      if (sample_depth < buffer.depth[at]) {  // strict: on a tie the earlier point stays
        buffer.depth[at] = sample_depth;
        buffer.owner[at] = row;
      }
    }
  }
}

void fill_holes(DepthBuffer& buffer, double radius, double depth_jump) {
  const int straight = std::max(1, static_cast<int>(std::lround(radius)));
  const int diagonal = std::max(1, static_cast<int>(std::lround(radius / std::numbers::sqrt2)));
  const std::array<std::array<int, 2>, 4> axes{{{straight, 0}, {0, straight}, {diagonal, diagonal}, {diagonal, -diagonal}}};
  const DepthBuffer original = buffer;
  for (int y = 0; y < buffer.height; ++y)
    for (int x = 0; x < buffer.width; ++x) {
      const std::size_t at = buffer.at(x, y);
      const float depth = original.depth[at];
      int closed_axes = 0;
      std::size_t nearest = at;
      for (const auto& [dx, dy] : axes) {
        bool both_nearer = true;
        for (const int side : {1, -1}) {
          const int px = x + side * dx, py = y + side * dy;
          if (px < 0 || py < 0 || px >= buffer.width || py >= buffer.height) {
            both_nearer = false;
            continue;
          }
          const std::size_t probe = original.at(px, py);
          // background is infinitely far: never nearer
          if (!(original.owner[probe] >= 0 && depth - original.depth[probe] > depth_jump)) both_nearer = false;
          else if (original.depth[probe] < original.depth[nearest]) nearest = probe;
        }
        closed_axes += both_nearer ? 1 : 0;
      }
      if (closed_axes >= 3) {
        buffer.depth[at] = original.depth[nearest];
        buffer.owner[at] = original.owner[nearest];
      }
    }
}

}  // namespace vcm::detail
