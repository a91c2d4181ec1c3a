// include/vcm/covariance/voronoi_covariance.h — the Voronoi covariance measure of each point.
#pragma once

#include "vcm/types.h"

namespace vcm {

/// How each Voronoi cell is found; both give the exact cell (they are compared in the tests).
enum class CellMethod {
  Delaunay,   //!< read from one global Delaunay triangulation (CGAL, parallel): the cell from the
              //!< star of p where that is accurate, else the cube clipped by p's neighbours' bisectors
  Certified,  //!< clip by nearest samples, then certify every vertex with nearest-neighbour
              //!< queries (docs/method.md, "The Voronoi cell, exact for any R"): no global structure, but each certificate query
              //!< costs more the larger the empty ball: slow for large R
};

/// The range of offset radii compute_vcm() accepts: V(p) ~ R⁵ and its sums stay finite and
/// normal in double precision (1e±275) inside it.
inline constexpr double kSmallestOffsetRadius = 1e-55;
inline constexpr double kLargestOffsetRadius = 1e55;

/// Options of compute_vcm(); the defaults live here and nowhere else.
struct VoronoiCovarianceOptions {
  CellMethod cell_method = CellMethod::Delaunay;  //!< chosen by bench/ (docs/benchmarks.md)
  int threads = 0;                      //!< 0 = all cores; results are identical for any count
  ProgressCallback progress = nullptr;  //!< called from the calling thread only
};

/// Voronoi covariance measure of every point (paper §2.2, eq. 2.1), C = points, R = offset_radius:
///   V(p) = ∫ over Vor_C(p) ∩ B(p,R) of (x − p)(x − p)ᵀ dx
/// Exact: the cell of p read from its Delaunay star, or the cube [−R,R]³ around p clipped by the
/// bisectors of p's Delaunay neighbours (for_each_voronoi_cell), or by nearest samples with a
/// certificate (CellMethod::Certified), so it is the true cell whatever R is; the ball is integrated in closed form along radii (docs/method.md, "Exact integration").
/// Cost per point follows the number of faces of the cell, not the number of samples within 2R. Work is centred at p in double precision, so
/// translating the cloud by 1e6 leaves every V(p) unchanged up to the rounding of the input.
///
/// @param[in] points         #P by 3, one row per point, any order, #P >= 4
/// @param[in] offset_radius  R > 0, in the units of points (not squared)
/// @param[in] options        threads, progress
/// @return #P symmetric positive semi-definite 3×3 matrices, entry i for points.row(i). A point
///         given k times (bit-identical coordinates) is one Voronoi site: each copy receives 1/k
///         of that site's V, so sums over the cloud (the convolution) are as with one copy.
/// @throws std::invalid_argument naming the parameter if #P < 4, R <= 0, R is outside
///         [kSmallestOffsetRadius, kLargestOffsetRadius] or a coordinate is not finite
/// \see convolve (eq. 2.2), analyze (§6, §7.2)
[[nodiscard]] CovarianceList compute_vcm(const Points& points, double offset_radius,
                                         const VoronoiCovarianceOptions& options = {});

}  // namespace vcm
