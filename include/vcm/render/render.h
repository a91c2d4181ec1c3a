// include/vcm/render/render.h — vcm::render: a headless splat renderer for point clouds, on the
// CPU, with no display and no image library (`vcm render`, docs/render.md).
//
// In: #P points, optionally their unit normals, what colours them (a scalar field through
// viridis with a legend bar, integer labels through a fixed palette, edge/corner flags over
// grey, or one colour), a camera and an image size. Out: an Image (8-bit RGB, top row first),
// which vcm::write_png (vcm/render/png.h) writes. Same input, same pixels: the points are drawn
// one after the other in input order on one thread, and ties in depth keep the earlier point.
//
// Camera. The target is the centre of the points' bounding box; the bounding sphere is the
// sphere about it through the farthest point (radius ρ). The eye looks at the target from
// `view_direction` (default (1, 0.8, 0.6), normalised: from +x, a little less from +y, above),
// with `up` (default +z) projected to point up the image; x goes right, y up, and the eye looks
// down −view_direction (a right-handed frame). Orthographic by default: the bounding sphere's
// outline is a circle whose diameter is 90% of the smaller of the image's height and the width
// left of the legend, times `zoom`. With perspective_fov_degrees = θ > 0 the eye is at distance
// ρ / sin(θ/2) from the target, so that the bounding sphere's outline is that same circle. The
// picture is then shifted so that the points' projected extent (its bounding rectangle) is
// centred in that frame: the scale does not depend on the direction, the cloud is never pushed
// to one side.
//
// Points. Each point is a disc facing the eye, `point_size` pixels across (perspective: at the
// target's depth, scaled by depth ratio elsewhere), drawn into a z-buffer at twice the image's
// resolution and averaged down 2×2 (anti-aliased edges). Within a disc the depth is that of a
// sphere of the disc's radius, so overlapping discs of one surface meet along even seams. The
// default point size is twice the median distance from a point to its 5th nearest neighbour
// (over up to 2,000 evenly strided points), in pixels, at least 1: on a uniform random sample
// such discs leave under 1% of the surface uncovered (the nearest neighbour's would leave half).
// Shading: with normals, Lambert's law, two-sided (|n·l|: the sign of an estimated normal is a
// convention), ambient 0.35, the light from just above the eye; without normals, flat, with a
// depth cue (the far side of the bounding sphere 30% darker). Gaps between discs (up to two
// discs across) through which a farther surface or the background would show are closed from
// the nearer surface around them. A dark outline follows the silhouette and every depth jump
// larger than four disc radii, so that a part in front of another stands out.
#pragma once

#include "vcm/render/image.h"
#include "vcm/types.h"

#include <Eigen/Core>

#include <array>
#include <functional>
#include <optional>
#include <string>

namespace vcm {

/// What gives each point its colour.
enum class Coloring {
  Uniform,   //!< one light blue-grey (kUniformColor), no legend
  Scalar,    //!< `values` through viridis over `range`; a legend bar with `field_name`, min and max
  Label,     //!< `values` rounded to integers: categorical_color(label); NaN or negative: grey
  Features,  //!< `edge` red, `corner` blue (corner wins), other points light grey; a legend
};

/// Where the eye is (see the file comment for the convention).
struct RenderCamera {
  Eigen::Vector3d view_direction{1.0, 0.8, 0.6};  //!< from the target towards the eye; any length > 0
  Eigen::Vector3d up{0.0, 0.0, 1.0};               //!< not parallel to view_direction
  double perspective_fov_degrees = 0.0;            //!< 0 = orthographic; else in (0, 179)
  double zoom = 1.0;                               //!< > 0; 2 = the bounding sphere twice as large
};

/// Options of render(); the defaults live here and nowhere else.
struct RenderOptions {
  int width = 1024;   //!< pixels, 16 to 16384
  int height = 768;   //!< pixels, 16 to 16384
  RenderCamera camera;
  double point_size = 0.0;  //!< disc diameter in pixels; 0 = from the spacing (file comment)
  Points normals;           //!< #P by 3 unit normals, or no rows: flat shading
  bool hedgehog = false;    //!< also draw normals as dark red segments (needs normals): at the visible
                            //!< point nearest the centre of each cell of a screen grid 1.5 discs (at
                            //!< least 8 pixels) wide, 1.2 cells long, hidden behind the surface
  Coloring coloring = Coloring::Uniform;
  std::string field_name;   //!< the legend's title (Scalar, Label)
  Eigen::VectorXd values;   //!< #P: the scalar field (Scalar) or the labels (Label)
  std::optional<std::array<double, 2>> range;  //!< Scalar: values mapped to viridis 0 and 1 (lo < hi,
                                               //!< others clamped); default: the 2nd and 98th
                                               //!< percentiles of the finite values
  Eigen::VectorXd edge;     //!< Features: #P, > 0.5 = on an edge; or empty
  Eigen::VectorXd corner;   //!< Features: #P, > 0.5 = a corner; or empty (not both empty)
  bool legend = true;       //!< draw the legend of Scalar, Label and Features
  std::function<void(const std::string&)> log = nullptr;  //!< one line per derived value (point size, range)
};

/// Renders `points` as shaded discs (the file comment gives the camera and the drawing).
///
/// @param[in] points   #P by 3, #P >= 1, finite
/// @param[in] options  camera, size, colouring; per-point arrays have #P rows
/// @return an options.width × options.height image on a white background. Scalar with the legend:
///         a bar of viridis at the right, the field's name above it and the range's ends (printf
///         %.3g) beside it; Label: "NAME: K values" at the top left; Features: a swatch and a
///         point count per class at the top left.
/// @throws std::invalid_argument naming the option: a size out of range, a zero or non-finite
///         direction, `up` parallel to the view, fov outside (0, 179), zoom or point_size not
///         positive, a per-point array of the wrong length, a range with lo >= hi, hedgehog
///         without normals, Features with neither edge nor corner, no points
[[nodiscard]] Image render(const Points& points, const RenderOptions& options = {});

}  // namespace vcm
