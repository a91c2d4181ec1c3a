// src/sample/sample_support.h — internal: what the shape and mesh samplers share (not installed).
//
// Each sampler produces SurfacePoints (a point of the surface with its exact differential
// geometry); make_ground_truth() adds the noise (ball or Gaussian) and the sharp-edge distances
// and lays the rows out as a GroundTruthSample.
#pragma once

#include "vcm/sample/sample_shapes.h"

#include <limits>
#include <random>
#include <vector>

namespace vcm::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
inline constexpr double kPi = 3.14159265358979323846;

/// One point of a surface with its ground truth (conventions of sample_shapes.h).
struct SurfacePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double k1 = 0.0;  //!< eigenvalues of dn, |k1| >= |k2|
  double k2 = 0.0;
  Eigen::Vector3d d1 = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d d2 = Eigen::Vector3d::Constant(kNaN);
  double boundary_distance = kInfinity;
};

/// An independent random stream per purpose (surface, noise, band), so that changing the noise
/// or adding a band leaves the surface points unchanged.
[[nodiscard]] std::mt19937_64 random_stream(unsigned seed, unsigned stream);

/// A vector uniform in the ball of `radius` (rejection from the cube, as sample_icosahedron).
[[nodiscard]] Eigen::Vector3d ball_noise(std::mt19937_64& generator, double radius);

/// Sets k1, k2, d1, d2 of `point` from the derivatives of a parametrisation X(a, b) at it and the
/// unit normal point.normal. The second fundamental form B_ij = X_ij · n and the Jacobian J =
/// [X_a X_b] give the shape operator in the orthonormal tangent frame T = [t1, n × t1]:
///   S = (TᵀJ)⁻ᵀ B (TᵀJ)⁻¹;  κ = −eig(S)  (eigenvalues of dn, sample_shapes.h)
/// Directions are NaN when ||κ1| − |κ2|| <= 1e-12 (1 + |κ1|) (umbilic: any tangent is principal).
void set_principal_frame(const Eigen::Vector3d& x_a, const Eigen::Vector3d& x_b,
                         const Eigen::Vector3d& x_aa, const Eigen::Vector3d& x_ab,
                         const Eigen::Vector3d& x_bb, SurfacePoint& point);

/// A vector of three independent normal coordinates with standard deviation `sigma`.
[[nodiscard]] Eigen::Vector3d gaussian_noise(std::mt19937_64& generator, double sigma);

/// Throws std::invalid_argument naming `noise` unless it is finite and >= 0.
void check_noise(double noise);

/// Rows [0, regular_count) regular, the rest band points; noise of options.noise_model from
/// random_stream(seed, 1); feature distances to sharp_edges from the noisy positions.
[[nodiscard]] GroundTruthSample make_ground_truth(const std::vector<SurfacePoint>& surface,
                                                  std::size_t regular_count,
                                                  std::vector<LineSegment> sharp_edges,
                                                  const SampleOptions& options);

// parametric_surfaces.cpp: the shapes with a unit parameter square (see sample_shapes.h).

/// True for FoldedRectangle, SinCosSurface, ExpSurface, CylinderPlanes.
[[nodiscard]] bool has_parameter_square(Shape shape);

/// The point at (u, v) ∈ [0, 1]² of a shape with a parameter square.
[[nodiscard]] SurfacePoint parameter_square_point(Shape shape, double u, double v,
                                                  const SampleOptions& options);

/// The sharp edges of a shape with a parameter square (the fold; none for the others).
[[nodiscard]] std::vector<LineSegment> parameter_square_sharp_edges(Shape shape,
                                                                    const SampleOptions& options);

// implicit_shapes.cpp: the six implicit shapes (see sample_shapes.h, implicit_surface.h).

/// `count` area-uniform points of an implicit shape with ground truth, already normalised;
/// `centre` and `scale` receive the normalisation (surface point = (X − centre) / scale).
[[nodiscard]] std::vector<SurfacePoint> implicit_shape_points(Shape shape, std::size_t count,
                                                              unsigned seed, Eigen::Vector3d& centre,
                                                              double& scale);

}  // namespace vcm::detail
