// src/render/render.cpp — vcm::render (include/vcm/render/render.h): the camera, the point size,
// the per-point colours, the supersampled z-buffer of sphere-capped discs, outlines, the
// hedgehog, the 2×2 average and the legend.
//
// The z-buffer stores which point owns each sample and colours it afterwards (deferred shading):
// every point's colour is computed once, however many samples its disc covers.
#include "vcm/render/render.h"

#include "render/depth_buffer.h"
#include "render/legend.h"
#include "vcm/render/color_map.h"
#include "vcm/spatial/kd_tree.h"

#include <Eigen/Geometry>  // cross

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace vcm {
namespace {

constexpr int kSupersampling = 2;            // samples per pixel along x and along y
constexpr double kFrameFraction = 0.9;       // the bounding sphere's diameter over the frame's smaller side
constexpr double kAmbient = 0.35;            // Lambert: ambient + (1 − ambient)·|n·l|
constexpr double kDepthCueDarkening = 0.3;   // flat shading: the far side of the bounding sphere this much darker
constexpr double kOutlineShade = 0.45;       // outline samples: the colour times this
constexpr double kOutlineDepthJump = 4.0;    // in disc radii: a larger depth step between neighbours is an edge
constexpr int kSpacingSamples = 2000;        // points whose neighbours set the default point size
// The default disc reaches a point's 5th nearest neighbour: on a uniform random sample (a Poisson
// process of density λ) the disc of radius ρ5 holds ~5 points, λπρ5² ≈ 5, and leaves exp(−5) < 1%
// of the surface uncovered, where the nearest-neighbour distance would leave half of it.
constexpr int kCoverageNeighbors = 5;
constexpr Rgb kHedgehogColor{170, 20, 20};  // dark red over the light blue-grey
constexpr int kMinimumSize = 16, kMaximumSize = 16384;

/// The camera resolved for one cloud: an orthonormal frame (right, up, back = towards the eye)
/// at the target and the projection onto the final image's pixels.
struct View {
  Eigen::Vector3d target, right, up, back;
  double sphere_radius = 1.0;
  bool perspective = false;
  double eye_distance = 0.0;     //!< perspective: from the eye to the target
  double pixels_per_unit = 1.0;  //!< orthographic: pixels per unit length; perspective: focal length in pixels
  double centre_x = 0.0, centre_y = 0.0;  //!< the target's pixel (continuous coordinates)

  /// Pixels per unit length at the target's depth.
  [[nodiscard]] double target_pixels_per_unit() const { return perspective ? pixels_per_unit / eye_distance : pixels_per_unit; }
  /// The depth of the target (orthographic: 0; depth grows away from the eye).
  [[nodiscard]] double target_depth() const { return perspective ? eye_distance : 0.0; }
};

struct Projection {
  double x = 0.0, y = 0.0;         //!< final-image pixels, continuous (pixel (i, j) covers [i, i+1) × [j, j+1))
  double depth = 0.0;              //!< along the view, away from the eye
  double pixels_per_unit = 0.0;    //!< at this depth
  bool in_front = false;           //!< perspective: in front of the eye
};

Projection project(const View& view, const Eigen::Vector3d& point) {
  const Eigen::Vector3d offset = point - view.target;
  const double x = offset.dot(view.right), y = offset.dot(view.up), z = offset.dot(view.back);
  if (!view.perspective) return {view.centre_x + x * view.pixels_per_unit, view.centre_y - y * view.pixels_per_unit, -z, view.pixels_per_unit, true};
  const double depth = view.eye_distance - z;
  if (!(depth > 1e-6 * view.eye_distance)) return {};
  const double scale = view.pixels_per_unit / depth;
  return {view.centre_x + x * scale, view.centre_y - y * scale, depth, scale, true};
}

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

void validate(const Points& points, const RenderOptions& options) {
  const Eigen::Index count = points.rows();
  require(count >= 1, "render: no points");
  require(points.allFinite(), "render: the points must be finite");
  require(options.width >= kMinimumSize && options.width <= kMaximumSize, "--width must be in [16, 16384], got " + std::to_string(options.width));
  require(options.height >= kMinimumSize && options.height <= kMaximumSize, "--height must be in [16, 16384], got " + std::to_string(options.height));
  const RenderCamera& camera = options.camera;
  require(camera.view_direction.allFinite() && camera.view_direction.norm() > 0.0, "--view must be a finite, non-zero direction");
  require(camera.up.allFinite() && camera.up.norm() > 0.0, "--up must be a finite, non-zero direction");
  require(camera.view_direction.normalized().cross(camera.up.normalized()).norm() > 1e-6, "--up must not be parallel to --view");
  require(camera.perspective_fov_degrees == 0.0 || (camera.perspective_fov_degrees > 0.0 && camera.perspective_fov_degrees < 179.0),
          "--perspective: the field of view must be in (0, 179) degrees");
  require(std::isfinite(camera.zoom) && camera.zoom > 0.0, "--zoom must be > 0");
  require(std::isfinite(options.point_size) && options.point_size >= 0.0, "--point-size must be > 0");
  require(options.normals.rows() == 0 || options.normals.rows() == count,
          "render: normals have " + std::to_string(options.normals.rows()) + " rows for " + std::to_string(count) + " points");
  require(!options.hedgehog || options.normals.rows() == count, "--normals hedgehog needs normals (nx ny nz)");
  if (options.coloring == Coloring::Scalar || options.coloring == Coloring::Label)
    require(options.values.size() == count,
            "render: '" + options.field_name + "' has " + std::to_string(options.values.size()) + " values for " + std::to_string(count) + " points");
  if (options.coloring == Coloring::Features) {
    require(options.edge.size() > 0 || options.corner.size() > 0, "render: features need edge or corner flags");
    require(options.edge.size() == 0 || options.edge.size() == count, "render: edge has the wrong length");
    require(options.corner.size() == 0 || options.corner.size() == count, "render: corner has the wrong length");
  }
  if (options.range)
    require(std::isfinite((*options.range)[0]) && std::isfinite((*options.range)[1]) && (*options.range)[0] < (*options.range)[1],
            "--range: LO must be less than HI, both finite");
}

void log_line(const RenderOptions& options, const char* format, auto... arguments) {
  if (!options.log) return;
  char line[256];
  std::snprintf(line, sizeof line, format, arguments...);
  options.log(line);
}

/// The camera for `points`; `frame_width` is the width left of the legend.
View make_view(const Points& points, const RenderOptions& options, int frame_width) {
  const RenderCamera& camera = options.camera;
  View view;
  const Eigen::Vector3d low = points.colwise().minCoeff().transpose(), high = points.colwise().maxCoeff().transpose();
  view.target = 0.5 * (low + high);
  view.sphere_radius = std::sqrt((points.rowwise() - view.target.transpose()).rowwise().squaredNorm().maxCoeff());
  if (!(view.sphere_radius > 0.0)) view.sphere_radius = 1.0;  // one point, or all at one place
  view.back = camera.view_direction.normalized();
  view.right = camera.up.cross(view.back).normalized();
  view.up = view.back.cross(view.right);
  const double sphere_pixels = 0.5 * kFrameFraction * std::min(frame_width, options.height) * camera.zoom;
  view.centre_x = 0.5 * frame_width;
  view.centre_y = 0.5 * options.height;
  view.perspective = camera.perspective_fov_degrees > 0.0;
  if (view.perspective) {
    // The sphere seen from distance D subtends asin(ρ/D) = θ/2; its outline then projects to radius f·tan(θ/2).
    const double half_angle = 0.5 * camera.perspective_fov_degrees * std::numbers::pi / 180.0;
    view.eye_distance = view.sphere_radius / std::sin(half_angle);
    view.pixels_per_unit = sphere_pixels / std::tan(half_angle);
  } else {
    view.pixels_per_unit = sphere_pixels / view.sphere_radius;
  }
  // Centre the points' projected extent in the frame (the scale stays the bounding sphere's, the
  // same from every direction): a cloud whose bounding-box centre is off its visual middle from
  // this side is not pushed against an edge.
  double low_x = std::numeric_limits<double>::infinity(), high_x = -low_x, low_y = low_x, high_y = -low_x;
  for (Eigen::Index row = 0; row < points.rows(); ++row) {
    const Projection projection = project(view, points.row(row).transpose());
    if (!projection.in_front) continue;
    low_x = std::min(low_x, projection.x);
    high_x = std::max(high_x, projection.x);
    low_y = std::min(low_y, projection.y);
    high_y = std::max(high_y, projection.y);
  }
  if (low_x <= high_x) {
    view.centre_x += 0.5 * frame_width - 0.5 * (low_x + high_x);
    view.centre_y += 0.5 * options.height - 0.5 * (low_y + high_y);
  }
  log_line(options, "camera: %s, looking at (%.4g, %.4g, %.4g) from direction (%.3g, %.3g, %.3g), bounding sphere radius %.4g",
           view.perspective ? "perspective" : "orthographic", view.target.x(), view.target.y(), view.target.z(), view.back.x(),
           view.back.y(), view.back.z(), view.sphere_radius);
  return view;
}

/// The median distance from a point to its kCoverageNeighbors-th nearest other point, over up to
/// kSpacingSamples evenly strided points (0 with too few points).
double median_coverage_radius(const Points& points) {
  const Eigen::Index count = points.rows();
  if (count <= kCoverageNeighbors) return 0.0;
  const KdTree tree(points);
  const Eigen::Index samples = std::min<Eigen::Index>(count, kSpacingSamples);
  std::vector<double> distances;
  distances.reserve(samples);
  std::vector<Neighbor> nearest;
  for (Eigen::Index k = 0; k < samples; ++k) {
    const Eigen::Index row = k * count / samples;
    tree.nearest(points.row(row).transpose(), kCoverageNeighbors + 1, nearest);  // the first is the point itself
    if (nearest.size() == kCoverageNeighbors + 1) distances.push_back(std::sqrt(nearest.back().squared_distance));
  }
  if (distances.empty()) return 0.0;
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return distances[distances.size() / 2];
}

double point_size_pixels(const Points& points, const RenderOptions& options, const View& view) {
  if (options.point_size > 0.0) return options.point_size;
  double radius = median_coverage_radius(points);
  if (!(radius > 0.0)) radius = 0.02 * view.sphere_radius;  // too few points, or duplicates: a size that shows something
  const double size = std::max(1.0, 2.0 * radius * view.target_pixels_per_unit());
  log_line(options, "point size %.3g px (a disc reaching the 5th nearest neighbour, median distance %.4g)", size, radius);
  return size;
}

/// The 2nd and 98th percentiles of the finite values (nearest rank); [0, 1] when none is finite,
/// widened by 0.5 either way when they are equal.
std::array<double, 2> percentile_range(const Eigen::VectorXd& values) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (const double value : values)
    if (std::isfinite(value)) finite.push_back(value);
  if (finite.empty()) return {0.0, 1.0};
  const auto rank = [&](double fraction) {
    const auto at = finite.begin() + static_cast<std::ptrdiff_t>(std::lround(fraction * (finite.size() - 1)));
    std::nth_element(finite.begin(), at, finite.end());
    return *at;
  };
  std::array<double, 2> range{rank(0.02), rank(0.98)};
  if (!(range[1] > range[0])) range = {range[0] - 0.5, range[0] + 0.5};
  return range;
}

bool flag_set(const Eigen::VectorXd& flags, Eigen::Index row) { return flags.size() > 0 && flags[row] > 0.5; }

/// Each point's colour before shading.
std::vector<Rgb> base_colors(const RenderOptions& options, Eigen::Index count, const std::array<double, 2>& range) {
  std::vector<Rgb> colors(static_cast<std::size_t>(count), kUniformColor);
  for (Eigen::Index row = 0; row < count; ++row) {
    Rgb& color = colors[static_cast<std::size_t>(row)];
    switch (options.coloring) {
      case Coloring::Uniform: break;
      case Coloring::Scalar: {
        const double value = options.values[row];
        color = std::isfinite(value) ? viridis((value - range[0]) / (range[1] - range[0])) : kMissingValueColor;
        break;
      }
      case Coloring::Label: {
        const double value = options.values[row];
        color = std::isfinite(value) && value > -0.5 ? categorical_color(std::llround(value)) : kMissingValueColor;
        break;
      }
      case Coloring::Features:
        color = flag_set(options.corner, row) ? kCornerColor : flag_set(options.edge, row) ? kEdgeColor : kOtherPointColor;
        break;
    }
  }
  return colors;
}

Rgb scaled(Rgb color, double factor) {
  for (std::uint8_t& channel : color) channel = static_cast<std::uint8_t>(std::clamp(std::lround(channel * factor), 0L, 255L));
  return color;
}

/// The disc radius in samples of a point projected as `projection`.
double disc_radius(const Projection& projection, const View& view, double point_size) {
  const double depth_ratio = view.perspective ? projection.pixels_per_unit / view.target_pixels_per_unit() : 1.0;
  return std::max(0.75, 0.5 * point_size * kSupersampling * depth_ratio);  // >= 0.75: covers its own sample
}

/// One normal per cell of a screen grid, each from the visible point nearest the cell's centre,
/// drawn as a dark segment hidden where the surface is in front of it.
void draw_hedgehog(std::vector<Rgb>& samples, const detail::DepthBuffer& buffer, const Points& points, const RenderOptions& options,
                   const View& view, double point_size) {
  const double cell = std::max(8.0, 1.5 * point_size);  // final pixels
  const int columns = static_cast<int>(std::ceil(options.width / cell)), rows = static_cast<int>(std::ceil(options.height / cell));
  std::vector<std::int64_t> chosen(static_cast<std::size_t>(columns) * rows, -1);
  std::vector<double> chosen_distance(chosen.size(), std::numeric_limits<double>::infinity());
  for (Eigen::Index row = 0; row < points.rows(); ++row) {
    const Projection projection = project(view, points.row(row).transpose());
    if (!projection.in_front || projection.x < 0.0 || projection.y < 0.0 || projection.x >= options.width || projection.y >= options.height) continue;
    const int sample_x = static_cast<int>(projection.x * kSupersampling), sample_y = static_cast<int>(projection.y * kSupersampling);
    if (buffer.owner[buffer.at(sample_x, sample_y)] != row) continue;  // hidden at its own centre
    const int column = static_cast<int>(projection.x / cell), grid_row = static_cast<int>(projection.y / cell);
    const double dx = projection.x - (column + 0.5) * cell, dy = projection.y - (grid_row + 0.5) * cell;
    const std::size_t slot = static_cast<std::size_t>(grid_row) * columns + column;
    if (dx * dx + dy * dy < chosen_distance[slot]) {  // strict: on a tie the earlier point stays
      chosen_distance[slot] = dx * dx + dy * dy;
      chosen[slot] = row;
    }
  }
  for (const std::int64_t row : chosen) {
    if (row < 0) continue;
    const Eigen::Vector3d start = points.row(row).transpose();
    const Projection from = project(view, start);
    const Eigen::Vector3d normal = options.normals.row(row).transpose();
    if (!normal.allFinite() || !(normal.norm() > 0.0)) continue;
    const Projection to = project(view, start + normal.normalized() * (1.2 * cell / from.pixels_per_unit));
    if (!to.in_front) continue;
    const double tolerance = 2.0 * disc_radius(from, view, point_size) / (kSupersampling * from.pixels_per_unit);
    const double x0 = from.x * kSupersampling, y0 = from.y * kSupersampling, x1 = to.x * kSupersampling, y1 = to.y * kSupersampling;
    const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
    for (int step = 0; step <= steps; ++step) {
      const double t = static_cast<double>(step) / steps;
      const int x = static_cast<int>(std::floor(x0 + (x1 - x0) * t)), y = static_cast<int>(std::floor(y0 + (y1 - y0) * t));
      const double depth = from.depth + (to.depth - from.depth) * t;
      for (int brush_y = y; brush_y < y + kSupersampling; ++brush_y)  // one final pixel wide
        for (int brush_x = x; brush_x < x + kSupersampling; ++brush_x) {
          if (brush_x < 0 || brush_y < 0 || brush_x >= buffer.width || brush_y >= buffer.height) continue;
          const std::size_t at = buffer.at(brush_x, brush_y);
          if (depth <= buffer.depth[at] + tolerance) samples[at] = kHedgehogColor;
        }
    }
  }
}

}  // namespace

Image render(const Points& points, const RenderOptions& options) {
  validate(points, options);
  const Eigen::Index count = points.rows();
  const int text_scale = detail::legend_text_scale(options.width, options.height);

  std::array<double, 2> range{0.0, 1.0};
  if (options.coloring == Coloring::Scalar) {
    range = options.range ? *options.range : percentile_range(options.values);
    if (!options.range)
      log_line(options, "colour range [%.4g, %.4g]: the 2nd and 98th percentiles of %s", range[0], range[1], options.field_name.c_str());
  }
  const bool scalar_legend = options.legend && options.coloring == Coloring::Scalar;
  const int legend_width = scalar_legend ? detail::scalar_legend_width(options.field_name, range[0], range[1], text_scale) : 0;
  const int frame_width = std::max(kMinimumSize, options.width - legend_width);
  const View view = make_view(points, options, frame_width);
  const double point_size = point_size_pixels(points, options, view);

  // Per point: its colour, shaded by its normal (Lambert, two-sided) or by its depth.
  const Eigen::Vector3d light = (view.back + 0.5 * view.up - 0.2 * view.right).normalized();  // near the eye, above it
  std::vector<Rgb> colors = base_colors(options, count, range);
  std::vector<Projection> projections(static_cast<std::size_t>(count));
  for (Eigen::Index row = 0; row < count; ++row) {
    const Projection projection = project(view, points.row(row).transpose());
    projections[static_cast<std::size_t>(row)] = projection;
    double intensity = 1.0;
    if (options.normals.rows() == count) {
      const Eigen::Vector3d normal = options.normals.row(row).transpose();
      const double length = normal.norm();
      if (std::isfinite(length) && length > 0.0) intensity = kAmbient + (1.0 - kAmbient) * std::abs(normal.dot(light)) / length;
    } else {
      const double far_fraction = (projection.depth - (view.target_depth() - view.sphere_radius)) / (2.0 * view.sphere_radius);
      intensity = 1.0 - kDepthCueDarkening * std::clamp(far_fraction, 0.0, 1.0);
    }
    colors[static_cast<std::size_t>(row)] = scaled(colors[static_cast<std::size_t>(row)], intensity);
  }

  // The z-buffer, in input order.
  detail::DepthBuffer buffer(options.width * kSupersampling, options.height * kSupersampling);
  for (Eigen::Index row = 0; row < count; ++row) {
    const Projection& projection = projections[static_cast<std::size_t>(row)];
    if (!projection.in_front) continue;
    const double radius = disc_radius(projection, view, point_size);
    detail::splat(buffer, static_cast<std::int32_t>(row), projection.x * kSupersampling, projection.y * kSupersampling, projection.depth, radius,
          radius / (kSupersampling * projection.pixels_per_unit));
  }

  const double depth_jump = kOutlineDepthJump * 0.5 * point_size / view.target_pixels_per_unit();
  detail::fill_holes(buffer, point_size * kSupersampling, depth_jump);  // gaps up to two discs across

  // Colours of the samples; outlines where a neighbour one pixel away is background or much nearer.
  constexpr Rgb kBackground{255, 255, 255};
  std::vector<Rgb> samples(buffer.owner.size(), kBackground);
  for (int y = 0; y < buffer.height; ++y)
    for (int x = 0; x < buffer.width; ++x) {
      const std::size_t at = buffer.at(x, y);
      const std::int32_t owner = buffer.owner[at];
      if (owner < 0) continue;
      bool edge = false;
      for (const auto& [dx, dy] : {std::pair{kSupersampling, 0}, {-kSupersampling, 0}, {0, kSupersampling}, {0, -kSupersampling}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= buffer.width || ny >= buffer.height) continue;
        const std::size_t neighbour = buffer.at(nx, ny);
        if (buffer.owner[neighbour] < 0 || buffer.depth[at] - buffer.depth[neighbour] > depth_jump) edge = true;
      }
      const Rgb color = colors[static_cast<std::size_t>(owner)];
      samples[at] = edge ? scaled(color, kOutlineShade) : color;
    }
  if (options.hedgehog) draw_hedgehog(samples, buffer, points, options, view, point_size);

  // The 2×2 average.
  Image image(options.width, options.height, kBackground);
  constexpr int kSamplesPerPixel = kSupersampling * kSupersampling;
  for (int y = 0; y < options.height; ++y)
    for (int x = 0; x < options.width; ++x) {
      std::array<int, 3> sum{0, 0, 0};
      for (int sy = 0; sy < kSupersampling; ++sy)
        for (int sx = 0; sx < kSupersampling; ++sx) {
          const Rgb& sample = samples[buffer.at(x * kSupersampling + sx, y * kSupersampling + sy)];
          for (int channel = 0; channel < 3; ++channel) sum[channel] += sample[channel];
        }
      Rgb pixel;
      for (int channel = 0; channel < 3; ++channel) pixel[channel] = static_cast<std::uint8_t>((sum[channel] + kSamplesPerPixel / 2) / kSamplesPerPixel);
      image.set_pixel(x, y, pixel);
    }

  if (!options.legend) return image;
  if (options.coloring == Coloring::Scalar) {
    detail::draw_scalar_legend(image, options.field_name, range[0], range[1], text_scale);
  } else if (options.coloring == Coloring::Label) {
    std::vector<std::int64_t> labels;
    for (const double value : options.values)
      if (std::isfinite(value) && value > -0.5) labels.push_back(std::llround(value));
    std::sort(labels.begin(), labels.end());
    const auto distinct = std::unique(labels.begin(), labels.end()) - labels.begin();
    detail::draw_title(image, options.field_name + ": " + std::to_string(distinct) + " values", text_scale);
  } else if (options.coloring == Coloring::Features) {
    Eigen::Index edges = 0, corners = 0;
    for (Eigen::Index row = 0; row < count; ++row) {
      if (flag_set(options.corner, row)) ++corners;
      else if (flag_set(options.edge, row)) ++edges;
    }
    std::vector<detail::LegendEntry> entries;
    if (options.edge.size() > 0) entries.push_back({kEdgeColor, "edge: " + std::to_string(edges)});
    if (options.corner.size() > 0) entries.push_back({kCornerColor, "corner: " + std::to_string(corners)});
    entries.push_back({kOtherPointColor, "other: " + std::to_string(count - edges - corners)});
    detail::draw_swatch_legend(image, entries, text_scale);
  }
  return image;
}

}  // namespace vcm
