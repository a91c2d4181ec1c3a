// include/vcm/sample/sample_shapes.h — seeded test clouds of the paper's shapes, with the exact
// ground truth of every point: normal, principal curvatures and directions, distance to the
// nearest sharp edge and that edge's direction, distance to the open border. Also seven implicit
// surfaces F = 0 (implicit_surface.h), normalised to the unit ball.
//
// In: a shape, a point count and SampleOptions. Out: a GroundTruthSample, one row per point, and
// the true sharp edges as line segments (sample_sharp_edges() turns them into the dense "real
// feature" set of §7.3.1). docs/ground_truth.md lists the file columns `vcm sample` writes.
//
// Curvature convention (paper §6 (ii)): the principal curvatures are the eigenvalues κ of the
// differential dn of the true normal field n, so a sphere of radius ρ with outward normals has
// κ1 = κ2 = +1/ρ. They are ordered by magnitude, |κ1| ≥ |κ2|, and d1, d2 are the unit principal
// directions (d1 for κ1). Where |κ1| = |κ2| (umbilics, planes) the directions are NaN.
#pragma once

#include "vcm/types.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace vcm {

/// The analytic shapes. Their sizes (all centred or anchored at the origin):
enum class Shape {
  Icosahedron,      //!< regular, circumradius 1 (sample_icosahedron.h); 30 sharp edges
  Cube,             //!< [−1, 1]³; 12 sharp edges
  Sphere,           //!< radius SampleOptions::sphere_radius
  Torus,            //!< around the z axis, radii torus_major_radius, torus_minor_radius
  FoldedRectangle,  //!< §7.3.2: two 1 × 2 faces meeting along the y axis, y ∈ [−1, 1]
  SinCosSurface,    //!< §6.1: z = sin(3x) + cos(y), (x, y) ∈ [0, 1]²
  ExpSurface,       //!< §6.1: z = exp(−x²) + exp(−y²), (x, y) ∈ [−½, ½]²
  CylinderPlanes,   //!< §6.2.2: half-cylinder of radius 0.1 joined to the planes y = ±0.1
  // Implicit surfaces (implicit_shape_surface() in implicit_surface.h), each normalised after
  // sampling: centred on the barycentre of its samples, farthest sample at distance 1.
  Ellipsoid,      //!< x²/1 + y²/0.7² + z²/0.45² = 1
  Tanglecube,     //!< x⁴ − 5x² + y⁴ − 5y² + z⁴ − 5z² + 11.8 = 0 (genus 5, saddle regions)
  ImplicitTorus,  //!< (|x|² + a² − b²)² = 4a²(x² + y²), a = 1, b = 0.4
  OpenCylinder,   //!< x² + y² = 1 with |z| <= 1.2 and x <= 0.6 (open: a 254° sector)
  Saddle,         //!< z = (x² − y²)/2 over |x|, |y| <= 1 (open)
  Paraboloid,     //!< z = (x² + y²)/2 over x² + y² <= 1 (open)
  Cassini,        //!< ((x − a)² + y² + z²)((x + a)² + y² + z²) = b⁴, a = 1, b = 1.1 (peanut, saddle waist)
};

/// Names as `vcm sample` spells them, in enum order: "icosahedron", "cube", "sphere", "torus",
/// "folded-rectangle", "sincos", "exp", "cylinder-planes", "ellipsoid", "tanglecube",
/// "implicit-torus", "open-cylinder", "saddle", "paraboloid", "cassini".
[[nodiscard]] const std::vector<std::string>& shape_names();

/// The shape called `name` (one of shape_names()), or nullopt.
[[nodiscard]] std::optional<Shape> shape_from_name(const std::string& name);

/// How the noise vector added to each surface point is drawn (SampleOptions::noise = σ).
enum class NoiseModel {
  Ball,      //!< uniform in the ball of radius σ (§7.3.1)
  Gaussian,  //!< i.i.d. normal coordinates with standard deviation σ each (mean 0)
};

/// Options of sample_shape() and sample_mesh(); the defaults live here and nowhere else.
struct SampleOptions {
  double noise = 0.0;  //!< σ of noise_model, >= 0: the ball's radius or the per-coordinate deviation
  NoiseModel noise_model = NoiseModel::Ball;  //!< Ball: the §7.3.1 model (the default)
  unsigned seed = 1;     //!< same seed and options give the same points (same standard library)
  double fold_angle_degrees = 10.0;  //!< FoldedRectangle: angle between the two face normals
  double sphere_radius = 1.0;        //!< Sphere
  double torus_major_radius = 1.0;   //!< Torus: distance from the z axis to the tube's centre
  double torus_minor_radius = 0.3;   //!< Torus: tube radius, 0 < minor < major
  /// §6.2.1 sampling bias: this many extra points uniform in the band |u − v| ≤ band_width / 2
  /// along the diagonal of the unit parameter square (u, v) (see sample_shape()); 0 = none.
  /// Only for FoldedRectangle, SinCosSurface, ExpSurface and CylinderPlanes.
  std::size_t band_count = 0;
  double band_width = 0.05;            //!< full width of the band, in units of the unit square
  double feature_angle_degrees = 30.0;  //!< meshes: an edge is sharp above this dihedral angle
};

/// A straight piece of a true sharp edge (or of an open border), from start to end.
struct LineSegment {
  Eigen::Vector3d start;
  Eigen::Vector3d end;
};

/// A sampled cloud and its ground truth; row i of every array is point i. Rows [0, count) are
/// the regular sample, rows [count, count + band_count) the §6.2.1 band.
struct GroundTruthSample {
  Points positions;       //!< #P by 3: surface_points plus the noise vector
  Points surface_points;  //!< #P by 3: the point of the surface each row was drawn at
  Points normals;         //!< #P by 3: unit normal at surface_points (orientation per shape)
  Eigen::MatrixX2d curvatures;  //!< #P by 2: κ1, κ2 with |κ1| ≥ |κ2| (NaN for meshes)
  Points first_directions;      //!< #P by 3: d1 (NaN where undefined)
  Points second_directions;     //!< #P by 3: d2 (NaN where undefined)
  /// #P: Euclidean distance from positions (with noise) to the nearest point of sharp_edges;
  /// +inf when the shape has no sharp edge
  Eigen::VectorXd feature_distances;
  Points feature_directions;  //!< #P by 3: unit direction of that nearest segment (NaN if none)
  /// #P: distance from surface_points to the open border of the surface (+inf if closed):
  /// within the surface for FoldedRectangle and CylinderPlanes (they unroll onto a rectangle),
  /// in the (x, y) parameter domain for the two graphs, Euclidean for meshes and for the open
  /// implicit shapes (open-cylinder, saddle, paraboloid)
  Eigen::VectorXd boundary_distances;
  Eigen::VectorXi in_band;             //!< #P: 1 for the §6.2.1 band points, 0 otherwise
  std::vector<LineSegment> sharp_edges;  //!< the true sharp edges, as segments
  /// The implicit shapes are normalised: surface_points = (X − normalisation_centre) /
  /// normalisation_scale for the points X of the surface as its equation defines it. Centre 0 and
  /// scale 1 for every other shape and for meshes.
  Eigen::Vector3d normalisation_centre = Eigen::Vector3d::Zero();
  double normalisation_scale = 1.0;
};

/// `count` points of `shape` with ground truth (paper §6.1, §6.2, §7.3).
///
/// Sampling: uniform by area on the icosahedron (through sample_icosahedron(count, seed), so the
/// surface points are the same as its noise-free ones), cube, sphere, torus, folded rectangle and
/// cylinder-planes; uniform in the (x, y) parameter domain for the two graphs, as §6.1 does (not
/// uniform by area); uniform by area up to O((ε κ)²) on the implicit shapes
/// (sample_implicit_surface() in implicit_surface.h). The noise (options.noise_model: a vector
/// uniform in the ball of radius options.noise, or normal with standard deviation options.noise
/// per coordinate) is drawn from a separate random stream, so the surface points do not depend on
/// the noise.
///
/// Implicit shapes (Ellipsoid … Paraboloid, Cassini; equations and boxes in docs/ground_truth.md): after
/// sampling, the surface points are translated so that their barycentre b is the origin and
/// scaled by 1/s, s = max |X − b| over the samples, so the farthest is at distance 1 (a single
/// point: s = 1); curvatures are multiplied by s, boundary distances divided by s, normals and
/// directions unchanged (GroundTruthSample::normalisation_centre, normalisation_scale). The noise
/// is added after normalisation, so σ is in units of the unit ball. Normals are ∇F / |∇F|:
/// outward on the closed ones and the open cylinder, +z on the saddle and paraboloid. The
/// boundary distance of the open ones is Euclidean, to the border curve where F = 0 meets the box
/// (border_distances() in implicit_surface.h).
///
/// Shapes with a parameter rectangle map it onto the unit square (u, v) ∈ [0, 1]²:
///   FoldedRectangle  s = 2u − 1 across the fold (signed distance to it within the surface),
///                    y = 2v − 1; the face s ≥ 0 is s (cos β, 0, −sin β) + y (0, 1, 0) with normal
///                    (sin β, 0, cos β), the other is its mirror image in x, β = angle / 2. The
///                    paper's text says the normals "differ by an angle of 2α" while Fig. 15 calls
///                    α the external angle; here `fold_angle_degrees` is the angle between the
///                    normals (α of Proposition 7.1), 0 ≤ angle < 180; 0 gives no sharp edge.
///   SinCosSurface    x = u, y = v;  ExpSurface  x = u − ½, y = v − ½; normal (−f_x, −f_y, 1)/W
///   CylinderPlanes   see docs/ground_truth.md: the profile (arc length σ = u·(2L + πρ)) runs
///                    along y = ρ from x = L to 0, around the half circle x² + y² = ρ², x ≤ 0,
///                    and back along y = −ρ; z = (2v − 1) h; ρ = 0.1, L = 0.5, h = 0.5; normals
///                    point away from the slab |y| < ρ. κ1 = 1/ρ = 10 on the cylinder, d1 along
///                    the circle, κ2 = 0, d2 = z; κ = 0 on the planes. At the seams x = 0 the
///                    curvature jumps (the joint is tangent-continuous, C¹): a point there gets
///                    the values of the piece it was drawn on.
/// Orientation: outward for the closed shapes, "up" (+z) for the folded rectangle and graphs.
///
/// @param[in] shape    which shape
/// @param[in] count    number of regular points (0 allowed)
/// @param[in] options  noise, noise model, seed, shape sizes, band
/// @return count + options.band_count rows
/// @throws std::invalid_argument naming the option: noise < 0 or not finite, a radius <= 0,
///         torus minor >= major, fold angle outside [0, 180), band_width outside (0, 1], or a
///         band requested for a shape without a parameter rectangle
[[nodiscard]] GroundTruthSample sample_shape(Shape shape, std::size_t count,
                                             const SampleOptions& options = {});

/// A dense oriented set on the sharp edges (the "real features" R of §7.3.1).
struct FeatureSampling {
  Points positions;   //!< #F by 3
  Points directions;  //!< #F by 3, unit direction of the segment each point lies on
};

/// Samples every segment at the midpoints of m = ⌈length / spacing⌉ equal pieces (so no point is
/// repeated at a shared corner, and every point of the edges is within spacing / 2 of a sample).
///
/// @param[in] segments  the edges; zero-length ones are skipped
/// @param[in] spacing   > 0, in the units of the points
/// @throws std::invalid_argument naming `spacing` if it is not positive and finite, or if the
///         sampling would exceed 50 million points
[[nodiscard]] FeatureSampling sample_sharp_edges(const std::vector<LineSegment>& segments,
                                                 double spacing);

/// Distances from each point to the nearest of `segments`, exact up to rounding, and the unit
/// direction of that segment (start → end). Uses a kd-tree over short pieces of the segments.
///
/// @param[in]  points      #P by 3
/// @param[in]  segments    any number; with none every distance is +inf and direction NaN
/// @param[out] distances   #P
/// @param[out] directions  #P by 3
void nearest_segments(const Points& points, const std::vector<LineSegment>& segments,
                      Eigen::VectorXd& distances, Points& directions);

}  // namespace vcm
