// src/estimate/features.cpp — §7.1.1, §7.2, §7.2.1 and the open-border rule of docs/method.md.
#include "vcm/estimate/features.h"

#include "estimate/validate_analysis.h"

#include "common/parallel.h"
#include "spatial/leaf_radius_search.h"
#include "vcm/spatial/kd_tree.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace vcm {

namespace {

constexpr double kPi = std::numbers::pi;

void check_angle(double external_angle) {
  if (!(external_angle > 0.0 && external_angle <= kPi))
    throw std::invalid_argument("external angle must be in (0, π] radians, got " + std::to_string(external_angle));
}

// The normal of the plane that fits the neighbours best (least eigenvector of their covariance
// about their centroid). Near a corner the VCM normal is that of the edge, and the third face,
// seen edge-on in that tangent plane, would leave a false empty half-plane; the fitted plane
// faces all of them.
Eigen::Vector3d fitted_normal(const std::vector<Eigen::Vector3d>& offsets, const Eigen::Vector3d& fallback) {
  if (offsets.size() < 3) return fallback;
  // One pass over the offsets q − p (small numbers, so Σ o oᵀ − n ō ōᵀ loses nothing that matters
  // to a normal): the covariance about the centroid without a second pass.
  // The six products written out: Eigen's rankUpdate is an out-of-line call per offset (a tenth
  // of the border test's time at 1M points); the sums are the same, term by term.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
  for (const Eigen::Vector3d& o : offsets) {
    sum += o;
    xx += o[0] * o[0];
    xy += o[1] * o[0];
    xz += o[2] * o[0];
    yy += o[1] * o[1];
    yz += o[2] * o[1];
    zz += o[2] * o[2];
  }
  Covariance scatter;
  scatter << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  const Covariance spread = scatter - sum * sum.transpose() / static_cast<double>(offsets.size());
  return Eigen::SelfAdjointEigenSolver<Covariance>(spread).eigenvectors().col(0);
}

// Nearest samples (within r) that decide whether p is on an open border.
constexpr int kBorderNeighbors = 64;

// Keeps, of `found` (every sample within some radius of x), the `count` nearest, in their order in
// `found`. Ties in distance (grids) go by position, x then y then z, so that the same samples are
// kept whatever the cloud's order or tiling; exact duplicates, which offer one direction, by row.
void keep_nearest(const Points& points, int count, std::vector<Neighbor>& found) {
  if (static_cast<int>(found.size()) <= count) return;
  // The count-th smallest distance: the squared distances are binned by a monotone map (a sample
  // in a lower bin is strictly nearer), the bin holding the count-th found from the counts, and
  // the selection runs on that bin alone (on a surface d² is about uniform: ~2 samples a bin,
  // against ~100 for a selection over all of them).
  constexpr int kBins = 64;
  double farthest = 0.0;
  for (const Neighbor& neighbor : found) farthest = std::max(farthest, neighbor.squared_distance);
  const double scale = farthest > 0.0 ? kBins / farthest : 0.0;
  const auto bin_of = [&](double squared_distance) {
    return std::min(kBins - 1, static_cast<int>(squared_distance * scale));
  };
  std::array<int, kBins> in_bin{};
  for (const Neighbor& neighbor : found) ++in_bin[static_cast<std::size_t>(bin_of(neighbor.squared_distance))];
  int bin = 0, nearer_bins = 0;  // samples in the bins below `bin`
  while (nearer_bins + in_bin[static_cast<std::size_t>(bin)] < count) nearer_bins += in_bin[static_cast<std::size_t>(bin++)];
  thread_local std::vector<double> distances;
  distances.clear();
  for (const Neighbor& neighbor : found)
    if (bin_of(neighbor.squared_distance) == bin) distances.push_back(neighbor.squared_distance);
  const int rank_in_bin = count - nearer_bins - 1;
  std::nth_element(distances.begin(), distances.begin() + rank_in_bin, distances.end());
  const double last = distances[static_cast<std::size_t>(rank_in_bin)];
  // Then a pass that keeps the samples closer than it and, of those exactly at it, the first ones
  // by position.
  const auto closer = nearer_bins + std::count_if(distances.begin(), distances.end(), [&](double d) { return d < last; });
  if (std::count(distances.begin(), distances.end(), last) <= count - closer) {  // every tie kept: the usual case
    std::erase_if(found, [&](const Neighbor& n) { return n.squared_distance > last; });
    return;
  }
  const auto before = [&](Eigen::Index a, Eigen::Index b) {
    for (int axis = 0; axis < 3; ++axis)
      if (points(a, axis) != points(b, axis)) return points(a, axis) < points(b, axis);
    return a < b;
  };
  thread_local std::vector<Eigen::Index> tied;
  tied.clear();
  for (const Neighbor& neighbor : found)
    if (neighbor.squared_distance == last) tied.push_back(neighbor.index);
  std::nth_element(tied.begin(), tied.begin() + (count - closer - 1), tied.end(), before);
  const Eigen::Index last_tied = tied[static_cast<std::size_t>(count - closer - 1)];
  std::erase_if(found, [&](const Neighbor& n) {
    return n.squared_distance > last || (n.squared_distance == last && before(last_tied, n.index));
  });
}

// For each point of a leaf of `search` (over `points`), the `count` samples nearest to it within
// `radius` (ties by position), in the search's order. The points within a guessed reach are collected for the whole leaf
// and the nearest kept, the reach growing until every point of the leaf has `count` samples or
// it is `radius`. `guess` carries a reach from one leaf to the next (neighbouring leaves have
// similar densities): just beyond the farthest kept sample, so one search usually suffices. It
// changes the work, not the result: the kept samples, and their order, do not depend on it.
void nearest_within(const Points& points, const detail::LeafRadiusSearch& search, std::size_t leaf, int count,
                    double radius, double& guess,
                    std::array<std::vector<Neighbor>, detail::kSearchLanes>& found) {
  const std::size_t queries = search.leaf_rows(leaf).size();
  double reach = std::min(radius, guess > 0.0 ? guess : radius);
  for (;;) {
    search.within_radius(leaf, reach, found);
    bool enough = true;
    for (std::size_t q = 0; q < queries; ++q) enough = enough && static_cast<int>(found[q].size()) >= count;
    if (enough || reach >= radius) break;
    reach = std::min(radius, 1.6 * reach);
  }
  double farthest = 0.0;
  for (std::size_t q = 0; q < queries; ++q) {
    keep_nearest(points, count, found[q]);
    for (const Neighbor& neighbor : found[q]) farthest = std::max(farthest, neighbor.squared_distance);
  }
  if (farthest > 0.0) guess = 1.12 * std::sqrt(farthest);
}

// Directions in the tangent plane are binned by their pseudo-angle t (common/pseudo_angle.h) taken
// in [0, 4): t increases with the angle from 0 to 2π, 1 per quadrant, without trigonometry.
// kAngleBins equal bins of t; bin k spans the angles [bin_start(k), bin_start(k + 1)).
constexpr int kAngleBins = 16;

// The bin of direction (a, b), int(4 t) for its pseudo-angle t in [0, 4), by comparisons instead
// of pseudo_angle's division: with s = |a| + |b|, t = 1 − a/s where b ≥ 0, so 4t ≥ k ⇔ 4a ≤ (4 − k) s,
// and t = 3 + a/s where b < 0, so 4t ≥ k ⇔ 4a ≥ (k − 12) s. Each bin boundary is then decided
// to within a rounding of the exact angle's, which empty_angle_bound's margin covers.
int angle_bin(double a, double b) {
  static_assert(kAngleBins == 16, "the comparisons below are those of 4 bins a quadrant");
  const double s = std::abs(a) + std::abs(b), a4 = 4.0 * a;
  if (b >= 0.0)
    return (a4 <= 3.0 * s) + (a4 <= 2.0 * s) + (a4 <= s) + (a4 <= 0.0) + (a4 <= -s) + (a4 <= -2.0 * s) +
           (a4 <= -3.0 * s) + (a4 <= -4.0 * s);
  return 8 + (a4 >= -3.0 * s) + (a4 >= -2.0 * s) + (a4 >= -s) + (a4 >= 0.0) + (a4 >= s) + (a4 >= 2.0 * s) +
         (a4 >= 3.0 * s);
}

// The angle (radians) where bin k starts: within a quadrant t = tan φ / (1 + tan φ).
double bin_start(int k) {
  const int quadrant = k / (kAngleBins / 4);
  const double t = static_cast<double>(k % (kAngleBins / 4)) / (kAngleBins / 4);
  return quadrant * 0.5 * kPi + std::atan2(t, 1.0 - t);
}

// An upper bound on the largest empty angle, from which bins hold a direction: the gap between
// two directions in consecutive occupied bins i, j cannot exceed the angle from the start of bin i
// to the end of bin j. 2π when fewer than two bins are occupied.
double empty_angle_bound(std::uint32_t occupied) {
  static const std::array<double, kAngleBins + 1> starts = [] {
    std::array<double, kAngleBins + 1> all{};
    for (int k = 0; k <= kAngleBins; ++k) all[k] = bin_start(k);
    return all;
  }();
  int first = -1, previous = -1;
  double bound = 0.0;
  for (int k = 0; k < kAngleBins; ++k) {
    if ((occupied >> k & 1u) == 0) continue;
    if (previous >= 0) bound = std::max(bound, starts[k + 1] - starts[previous]);
    if (first < 0) first = k;
    previous = k;
  }
  if (first < 0 || first == previous) return 2.0 * kPi;
  return std::max(bound, starts[first + 1] + 2.0 * kPi - starts[previous]);  // around through 2π
}

// Whether the directions to p's neighbours, projected on the plane orthogonal to `normal`, leave
// an empty angle of at least `gap` around p (always when fewer than 3 directions are left).
bool has_empty_angle(const std::vector<Eigen::Vector3d>& offsets, const Eigen::Vector3d& normal, double gap) {
  const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  // p itself, a duplicate, or a sample on the normal gives no direction.
  const auto has_direction = [](const Eigen::Vector3d& offset, double a, double b) {
    return a * a + b * b > 1e-24 * std::max(1.0, offset.squaredNorm());
  };
  std::uint32_t occupied = 0;  // bit k: bin k holds a direction
  int direction_count = 0;
  for (const Eigen::Vector3d& offset : offsets) {
    const double a = offset.dot(u), b = offset.dot(v);
    const bool counted = has_direction(offset, a, b);
    direction_count += counted;
    occupied |= static_cast<std::uint32_t>(counted) << angle_bin(a, b);
  }
  if (direction_count < 3) return true;
  // Most samples are surrounded: the bound settles them without sorting. The margin covers the
  // rounding of the bins' edges, so the bound decides only where the exact angles would agree.
  if (empty_angle_bound(occupied) < gap - 1e-9) return false;
  thread_local std::vector<double> angles;
  angles.clear();
  for (const Eigen::Vector3d& offset : offsets) {
    const double a = offset.dot(u), b = offset.dot(v);
    if (has_direction(offset, a, b)) angles.push_back(std::atan2(b, a));
  }
  std::sort(angles.begin(), angles.end());
  double largest = angles.front() + 2.0 * kPi - angles.back();
  for (std::size_t k = 1; k < angles.size(); ++k) largest = std::max(largest, angles[k] - angles[k - 1]);
  return largest >= gap;
}

}  // namespace

double threshold_for_angle(double external_angle) {
  check_angle(external_angle);
  // §7.2.1 / Lemma 7.2: λ1,2 = R⁴/8 (α ± sin α) per unit length, so λ2/(λ1+λ2) = ½ (α − sin α)/α.
  return 0.5 * (external_angle - std::sin(external_angle)) / external_angle;
}

double angle_for_threshold(double threshold) {
  if (!(threshold > 0.0 && std::isfinite(threshold)))
    throw std::invalid_argument("threshold must be a positive number, got " + std::to_string(threshold));
  if (threshold >= 0.5) return kPi;
  double low = 0.0, high = kPi;  // r(α) increases from 0 to ½ on (0, π]
  for (int step = 0; step < 200 && high - low > 1e-15; ++step) {
    const double middle = 0.5 * (low + high);
    (middle > 0.0 && threshold_for_angle(middle) < threshold ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

double corner_threshold_for_angle(double external_angle) {
  check_angle(external_angle);
  // §7.1.1: the cone of half-angle β has ∫ωz² dω = 2π(1 − cos³β)/3 and ∫ωx² dω = π(2 − 3cosβ
  // + cos³β)/3 over its solid angle 2π(1 − cos β), so l3/Σ = (1 − cos β)(2 + cos β)/6.
  const double c = std::cos(0.5 * external_angle);
  return (1.0 - c) * (2.0 + c) / 6.0;
}

double axis_threshold_for_angle(double external_angle) {
  check_angle(external_angle);
  // (1 − f) u₋u₋ᵀ + f u₊u₊ᵀ has eigenvalues ½(1 ± √(1 − 4f(1 − f) sin²α)) (trace 1). The disc
  // beyond a chord at distance r/2 from the centre: θ = 2π/3, f = (θ − sin θ)/(2π).
  const double theta = 2.0 * kPi / 3.0;
  const double f = (theta - std::sin(theta)) / (2.0 * kPi);
  const double s = std::sin(external_angle);
  return 0.5 * (1.0 - std::sqrt(1.0 - 4.0 * f * (1.0 - f) * s * s));
}

double axis_corner_threshold_for_angle(double external_angle) {
  check_angle(external_angle);
  // Unit normals at angle β from the axis, spread evenly around it: the mean of ωωᵀ has
  // eigenvalues cos²β and ½ sin²β twice.
  const double s = std::sin(0.5 * external_angle);
  return 0.5 * s * s;
}

namespace {

// The rank-one part λ₁ m mᵀ of each cell's covariance (m its own axis): what the cell says of
// the normal direction, without its cross-section.
CovarianceList cell_axes(const CovarianceList& vcm, int threads) {
  CovarianceList axes(vcm.size());
  detail::for_each_index(vcm.size(), threads, nullptr, [&](std::size_t k) {
    const Eigen::SelfAdjointEigenSolver<Covariance> solver(vcm[k]);
    const Eigen::Vector3d m = solver.eigenvectors().col(2);
    axes[k] = std::max(0.0, solver.eigenvalues()[2]) * m * m.transpose();
  });
  return axes;
}

// The convolved cell axes A_r and A_{r/2} (features.h), without the border samples' cells (their
// cells open into the plane of the surface, and their axes lie in it).
struct AxisMeasures {
  CovarianceList at_r, at_half;
};

AxisMeasures axis_measures(const Points& points, const CovarianceList& vcm, double convolution_radius,
                           const FeatureOptions& options, const Eigen::VectorXi& border_samples) {
  CovarianceList axes = cell_axes(vcm, options.threads);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    if (border_samples[i] != 0) axes[static_cast<std::size_t>(i)].setZero();
  AxisMeasures measures;
  measures.at_r = convolve(points, axes, convolution_radius,
                           {.kernel = options.kernel, .neighbor_count = options.neighbor_count, .threads = options.threads});
  // Knn: half the radius holds a quarter of the samples.
  measures.at_half = convolve(points, axes, 0.5 * convolution_radius,
                              {.kernel = options.kernel,
                               .neighbor_count = std::max(1, options.neighbor_count / 4),
                               .threads = options.threads});
  return measures;
}

// (a, c) = ((l2 − l3)/Σ, l3/Σ) of m (l1 ≥ l2 ≥ l3), and its e3 if asked.
Eigen::Vector2d axis_shares(const Covariance& m, Eigen::Vector3d* e3) {
  const Eigen::SelfAdjointEigenSolver<Covariance> solver(m);
  const Eigen::Vector3d l = solver.eigenvalues().reverse();
  if (e3 != nullptr) *e3 = solver.eigenvectors().col(0);
  const double total = l.sum();
  return total > 0.0 ? Eigen::Vector2d((l[1] - l[2]) / total, l[2] / total) : Eigen::Vector2d::Zero();
}

// A share that holds at r/2: a crease or a corner, not a smooth bend (features.h).
bool scale_invariant(double at_r, double at_half, double threshold, double ratio) {
  return at_r >= threshold && at_half >= ratio * at_r;
}

// Where B(p, r) holds edge points of more than one crease (near a vertex), e3 follows none of
// them: the directions e3 e3ᵀ of the edge points of B(p, r) then no longer share one axis. An
// edge point whose sum has a largest-eigenvalue share below kOneCreaseShare sees several creases.
// Two creases meeting at 60° (the icosahedron) fall below it as soon as the second holds 21% of
// the ball's edge points (λ = ½(1 + √(1 − 4w(1 − w)sin²θ))). 0.85 was chosen on Table 2
// (docs/experiments.md): with 0.8, α1 is above the paper's at noise 0.05 and 0.1 (3.45°, 3.84°);
// with 0.9 the real edges' distances to the detected ones grow (δ′∞ 0.204 at noise 0.05).
constexpr double kOneCreaseShare = 0.85;

// Σ e3 e3ᵀ over the edge points of B(p, r) for which `summed` holds.
template <class Summed>
CovarianceList summed_edge_directions(const Points& points, const Points& directions, const Summed& summed,
                                      double radius, int neighbor_count, const FeatureOptions& options) {
  CovarianceList outer(static_cast<std::size_t>(points.rows()), Covariance::Zero());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!summed(i)) continue;
    const Eigen::Vector3d e3 = directions.row(i).transpose();
    outer[static_cast<std::size_t>(i)] = e3 * e3.transpose();
  }
  return convolve(points, outer, radius, {.kernel = options.kernel, .neighbor_count = neighbor_count, .threads = options.threads});
}

// The largest eigenvalue's share of a sum of e3 e3ᵀ (0 if empty).
double largest_share(const Covariance& sum) {
  const double total = sum.trace();
  if (!(total > 0.0)) return 0.0;
  return Eigen::SelfAdjointEigenSolver<Covariance>(sum, Eigen::EigenvaluesOnly).eigenvalues()[2] / total;
}

// Step 4 (features.h), first part: the edge points whose B(p, r) holds edge points of several
// creases (the e3 e3ᵀ of those edge points do not share one axis).
std::vector<char> several_creases(const Points& points, double convolution_radius, const FeatureOptions& options,
                                  const Features& result) {
  const auto count = static_cast<std::size_t>(points.rows());
  std::vector<char> several(count, 0);
  if (result.edge.sum() == 0) return several;
  const CovarianceList sums = summed_edge_directions(
      points, result.edge_directions, [&](Eigen::Index i) { return result.edge[i] != 0; }, convolution_radius,
      options.neighbor_count, options);
  detail::for_each_index(count, options.threads, nullptr, [&](std::size_t k) {
    // An empty sum (Knn may leave p out of its own ball) says nothing.
    const bool empty = !(sums[k].trace() > 0.0);
    several[k] = result.edge[static_cast<Eigen::Index>(k)] != 0 && !empty && largest_share(sums[k]) < kOneCreaseShare ? 1 : 0;
  });
  return several;
}

// Step 4, last part: the points that see several creases are corners, and no edges with edges_only.
void mark_several_creases(const std::vector<char>& several, const FeatureOptions& options, Features& result) {
  for (std::size_t k = 0; k < several.size(); ++k) {
    if (several[k] == 0) continue;
    result.corner[static_cast<Eigen::Index>(k)] = 1;
    if (options.edges_only) result.edge[static_cast<Eigen::Index>(k)] = 0;
  }
}

// Knn neighbours of the r/2 balls of the second look: a quarter of r's, as for A_{r/2}, but never
// so few that the agreement of their e3 would hold by itself (one neighbour: p alone).
int half_neighbor_count(const FeatureOptions& options) { return std::max(6, options.neighbor_count / 4); }

// Step 4 with R > r, between the two parts: a second look at r/2. A point that sees several
// creases at r, or a sharp point that edges_only left out (l2/l3 < edge_ratio: near a vertex the
// normal cone of B(p, r) is wide in both directions), is an edge if it sees one crease at r/2,
// with the e3 of `vcm_at_half` (the VCM convolved over B(p, r/2)): that matrix is sharp at p and
// no corner (`sharp_at_half` of its eigenvalues l1 ≥ l2 ≥ l3; else B(p, r/2) misses the crease, or
// holds the vertex, and its e3 means nothing), and the e3, read from it, of the points of
// B(p, r/2) that are sharp at r (edges, or left out by edges_only) and at r/2 share one axis. Such
// a point is no corner then; its edge score stays that of r. On a crease between about 0.58r and 1.15r from a
// 60° vertex, B(p, r/2) no longer reaches the other creases. Without it the detected edges stop
// about 1.15r from every vertex (δ′ of Table 2, the real edges' distance to them, grows by as
// much); without step 4 the points near vertices keep their blended e3 (α1 of Table 2).
// Not done with the cell axes (R ≤ r): near a vertex A_{r/2} keeps the vertex samples' cone axis,
// and on the cube the second look made edges of 30 of the 69 points within r/2 of a vertex.
template <class SharpAtHalf>
void second_look_at_half(const Points& points, double convolution_radius, const FeatureOptions& options,
                         const CovarianceList& vcm_at_half, const SharpAtHalf& sharp_at_half,
                         const std::vector<char>& near_miss, std::vector<char>& several, Features& result) {
  const auto count = static_cast<std::size_t>(points.rows());
  const auto looked_at = [&](std::size_t k) { return several[k] != 0 || near_miss[k] != 0; };
  Points half_directions = Points::Zero(points.rows(), 3);
  std::vector<char> sharp_half(count, 0);
  detail::for_each_index(count, options.threads, nullptr, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    if (result.edge[i] == 0 && near_miss[k] == 0) return;
    const Eigen::SelfAdjointEigenSolver<Covariance> solver(vcm_at_half[k]);
    sharp_half[k] = sharp_at_half(Eigen::Vector3d(solver.eigenvalues().reverse())) ? 1 : 0;
    Eigen::Vector3d e3 = solver.eigenvectors().col(0);
    if (e3.dot(result.edge_directions.row(i).transpose()) < 0.0) e3 = -e3;  // keep the sign convention
    half_directions.row(i) = e3.transpose();
  });
  const CovarianceList half_sums = summed_edge_directions(
      points, half_directions, [&](Eigen::Index i) { return sharp_half[static_cast<std::size_t>(i)] != 0; },
      0.5 * convolution_radius, half_neighbor_count(options), options);
  detail::for_each_index(count, options.threads, nullptr, [&](std::size_t k) {
    if (!looked_at(k) || sharp_half[k] == 0) return;
    if (largest_share(half_sums[k]) < kOneCreaseShare) return;
    const auto i = static_cast<Eigen::Index>(k);
    result.edge_directions.row(i) = half_directions.row(i);
    result.edge[i] = 1;
    result.corner[i] = 0;
    several[k] = 0;
  });
}

// Step 5 (features.h), with R > r: along the crease lines. A crease is straight at the scale of
// r, so its direction can be read from the edge points farther along it, whose B(p, r) holds no
// other crease: near a vertex, and under noise, their e3 is better than the blend of normals that
// the VCM of B(p, r) holds. An edge point is "on a straight crease" when the e3 e3ᵀ of the edge
// points of B(p, r) share one axis to kStraightShare. Every sharp point (an edge, or a point
// whose edge score passes T) that lies within kLineTolerance · r of the lines of at least
// kLineSupport such points within kLineReach · r, lines whose directions share one axis to
// kLineShare, is an edge with that axis as e3, and no corner. Chosen on Table 2
// (docs/experiments.md): α1 falls on every row (0.26 → 0.18° without noise, 3.08 → 2.87° at noise
// 0.1) and the real edges' distance to the detected ones with it (δ′1 0.0374 → 0.0290 at noise
// 0.1), where the second look at r/2 alone left the edges about 0.8r short of every vertex (B(p,
// r/2) holds too few samples against that noise). Near a vertex the lines of the other creases
// pass within the tolerance only within 0.2r / sin 60° ≈ 0.23r of it, and there the directions
// of the lines that pass disagree (below kLineShare).
constexpr double kStraightShare = 0.99;
constexpr double kLineTolerance = 0.2;
constexpr double kLineReach = 2.0;
constexpr int kLineSupport = 10;
constexpr double kLineShare = 0.95;

void along_crease_lines(const Points& points, double convolution_radius, const FeatureOptions& options,
                        Features& result) {
  const auto count = static_cast<std::size_t>(points.rows());
  if (result.edge.sum() == 0) return;
  const CovarianceList sums = summed_edge_directions(
      points, result.edge_directions, [&](Eigen::Index i) { return result.edge[i] != 0; }, convolution_radius,
      options.neighbor_count, options);
  std::vector<Eigen::Index> straight;
  for (std::size_t k = 0; k < count; ++k)
    if (result.edge[static_cast<Eigen::Index>(k)] != 0 && largest_share(sums[k]) >= kStraightShare)
      straight.push_back(static_cast<Eigen::Index>(k));
  if (straight.empty()) return;
  Points line_points(static_cast<Eigen::Index>(straight.size()), 3);
  Points line_directions(static_cast<Eigen::Index>(straight.size()), 3);
  for (std::size_t n = 0; n < straight.size(); ++n) {
    line_points.row(static_cast<Eigen::Index>(n)) = points.row(straight[n]);
    line_directions.row(static_cast<Eigen::Index>(n)) = result.edge_directions.row(straight[n]);
  }
  const KdTree lines(line_points);
  const double tolerance = kLineTolerance * convolution_radius;
  // Each point reads and writes only its own row of `result`; the lines are a copy.
  detail::for_each_index(count, options.threads, nullptr, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    if (result.edge[i] == 0 && !(result.edge_scores[i] >= options.threshold)) return;
    const Eigen::Vector3d p = points.row(i).transpose();
    thread_local std::vector<Neighbor> found;
    lines.within_radius(p, kLineReach * convolution_radius, found);
    Covariance sum = Covariance::Zero();
    int support = 0;
    for (const Neighbor& line : found) {
      const Eigen::Vector3d direction = line_directions.row(line.index).transpose();
      const Eigen::Vector3d offset = p - line_points.row(line.index).transpose();
      if (offset.cross(direction).norm() >= tolerance) continue;  // p is off this line
      sum += direction * direction.transpose();
      ++support;
    }
    if (support < kLineSupport) return;
    const Eigen::SelfAdjointEigenSolver<Covariance> solver(sum);
    if (solver.eigenvalues()[2] < kLineShare * sum.trace()) return;
    Eigen::Vector3d e3 = solver.eigenvectors().col(2);
    if (e3.dot(result.edge_directions.row(i).transpose()) < 0.0) e3 = -e3;  // keep the sign convention
    result.edge_directions.row(i) = e3.transpose();
    result.edge[i] = 1;
    result.corner[i] = 0;
  });
}

// Hysteresis of the CellAxes tests (features.h): the core points that have at least
// kCoreSupport other core points within `support_radius`.
constexpr int kCoreSupport = 3;

std::vector<char> supported(const Points& points, const KdTree& tree, const std::vector<char>& core, double support_radius) {
  std::vector<char> kept(core.size(), 0);
  std::vector<Neighbor> found;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (core[static_cast<std::size_t>(i)] == 0) continue;
    tree.within_radius(points.row(i).transpose(), support_radius, found);
    const auto support = std::count_if(found.begin(), found.end(), [&](const Neighbor& n) {
      return n.index != i && core[static_cast<std::size_t>(n.index)] != 0;
    });
    kept[static_cast<std::size_t>(i)] = support >= kCoreSupport ? 1 : 0;
  }
  return kept;
}

// The points within `reach` of a flagged point.
std::vector<char> within_reach(const Points& points, const KdTree& tree, const std::vector<char>& flagged, double reach) {
  std::vector<char> near(flagged.size(), 0);
  std::vector<Neighbor> found;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {  // sequential: no two threads write one flag
    if (flagged[static_cast<std::size_t>(i)] == 0) continue;
    tree.within_radius(points.row(i).transpose(), reach, found);
    for (const Neighbor& n : found) near[static_cast<std::size_t>(n.index)] = 1;
  }
  return near;
}

// FeatureMeasure::CellAxes, steps 2 and 3 (features.h).
void cell_axis_features(const Points& points, const CovarianceList& vcm, double convolution_radius,
                        const FeatureOptions& options, const Eigen::VectorXi& near_border, Features& result) {
  // Not only the border samples' cells are left out but those of every sample within r/2 of one:
  // with noise the second row's cells open partly past the border too, and their axes tilt
  // towards it like a crease's (measured: every false crease of the noisy open patches lay within
  // 0.04 of the border).
  const double crease_threshold = axis_threshold_for_angle(options.min_angle);
  const double corner_threshold = axis_corner_threshold_for_angle(options.min_angle);
  const auto count = static_cast<std::size_t>(points.rows());
  std::vector<char> core(count, 0), above(count, 0), corner_core(count, 0), cone_above(count, 0);
  {  // the two convolved axis measures are released before the later steps, which need memory too
    const AxisMeasures axes = axis_measures(points, vcm, convolution_radius, options, near_border);
    detail::for_each_index(count, options.threads, nullptr, [&](std::size_t k) {
      const auto i = static_cast<Eigen::Index>(k);
      Eigen::Vector3d e3;
      const Eigen::Vector2d full = axis_shares(axes.at_r[k], &e3);
      const Eigen::Vector2d half = axis_shares(axes.at_half[k], nullptr);
      if (e3.dot(result.edge_directions.row(i).transpose()) < 0.0) e3 = -e3;  // keep the sign convention
      result.edge_directions.row(i) = e3.transpose();
      result.edge_scores[i] = full[0];
      above[k] = full[0] >= crease_threshold ? 1 : 0;
      core[k] = scale_invariant(full[0], half[0], crease_threshold, options.scale_ratio) ? 1 : 0;
      cone_above[k] = full[1] >= corner_threshold ? 1 : 0;
      corner_core[k] = scale_invariant(full[1], half[1], corner_threshold, options.scale_ratio) ? 1 : 0;
    });
  }
  // The two-scale core is the band within ≈ r/4 of the crease line; the points of B(p, 3r/4) of a
  // core point that pass the r test alone complete the band to ≈ r, where B(p, r) meets the
  // crease (the band of the paper's test). Isolated core points (noise) do not spread.
  const KdTree tree(points);
  const std::vector<char> crease_support = supported(points, tree, core, 0.5 * convolution_radius);
  const std::vector<char> near = within_reach(points, tree, crease_support, 0.75 * convolution_radius);
  // Corners likewise: B(p, r/2) of a point near a vertex may miss the vertex. And a corner is
  // where creases meet: within r of a supported crease core. The axes' isotropic spread under
  // noise is as scale-invariant as a corner's cone, and the crease test cancels it, the cone test
  // cannot.
  const std::vector<char> near_corner =
      within_reach(points, tree, supported(points, tree, corner_core, 0.5 * convolution_radius), 0.75 * convolution_radius);
  const std::vector<char> near_crease = within_reach(points, tree, crease_support, convolution_radius);
  for (std::size_t k = 0; k < count; ++k) {
    const bool crease = core[k] != 0 || (near[k] != 0 && above[k] != 0);
    const bool corner = near_crease[k] != 0 && (corner_core[k] != 0 || (near_corner[k] != 0 && cone_above[k] != 0));
    result.corner[static_cast<Eigen::Index>(k)] = corner ? 1 : 0;
    result.edge[static_cast<Eigen::Index>(k)] = crease || (corner && !options.edges_only) ? 1 : 0;
  }
  mark_several_creases(several_creases(points, convolution_radius, options, result), options, result);
}

}  // namespace

Features features(const Points& points, const CovarianceList& vcm, const Analysis& analysis,
                  double convolution_radius, const FeatureOptions& options) {
  const Eigen::Index count = points.rows();
  detail::validate_size("vcm", vcm.size(), count);
  detail::validate_analysis(analysis, count);
  detail::validate_positive(convolution_radius, "convolution_radius");
  detail::validate_positive(options.threshold, "threshold");
  if (!(options.edge_ratio >= 1.0)) throw std::invalid_argument("edge_ratio must be >= 1, got " + std::to_string(options.edge_ratio));
  if (!(options.corner_threshold >= 0.0))
    throw std::invalid_argument("corner_threshold must be >= 0, got " + std::to_string(options.corner_threshold));
  if (!(options.border_gap > 0.0 && options.border_gap <= 2.0 * kPi))
    throw std::invalid_argument("border_gap must be in (0, 2π], got " + std::to_string(options.border_gap));
  if (!(options.scale_ratio >= 0.0 && options.scale_ratio <= 1.0))
    throw std::invalid_argument("scale_ratio must be in [0, 1], got " + std::to_string(options.scale_ratio));
  if (options.measure == FeatureMeasure::CellAxes) check_angle(options.min_angle);
  detail::check_threads(options.threads);
  const double corner_threshold = options.corner_threshold > 0.0
                                      ? options.corner_threshold
                                      : corner_threshold_for_angle(angle_for_threshold(options.threshold));

  Features result;
  result.edge = Eigen::VectorXi::Zero(count);
  result.corner = Eigen::VectorXi::Zero(count);
  result.boundary = Eigen::VectorXi::Zero(count);
  result.border_samples = Eigen::VectorXi::Zero(count);
  result.edge_directions = analysis.edge_directions;
  result.edge_scores = analysis.edge_scores;
  if (count == 0) return result;

  // Step 1: border samples (empty angle ≥ border_gap in the tangent plane), then the band.
  // The empty angle is read off the kBorderNeighbors nearest samples within r, not all of
  // B(p, r): the ring nearest to p already shows an open half-plane, and the cost stays flat
  // when B(p, r) holds thousands of points (1M-point clouds with r = 0.1 hold ~3,500).
  const detail::LeafRadiusSearch search(points);  // queries a leaf of nearby points at a time
  detail::for_each_index(
      search.leaf_count(), options.threads, nullptr,
      [&](std::size_t leaf) {
        thread_local std::array<std::vector<Neighbor>, detail::kSearchLanes> found;
        thread_local std::vector<Eigen::Vector3d> offsets;  // q − p for the neighbours q (p included)
        thread_local double reach_guess = 0.0;
        nearest_within(points, search, leaf, kBorderNeighbors, convolution_radius, reach_guess, found);
        const std::span<const std::uint32_t> rows = search.leaf_rows(leaf);
        for (std::size_t q = 0; q < rows.size(); ++q) {
          const Eigen::Index i = rows[q];
          offsets.clear();
          const Eigen::Vector3d p = points.row(i).transpose();
          for (const Neighbor& neighbor : found[q]) offsets.push_back(points.row(neighbor.index).transpose() - p);
          const Eigen::Vector3d normal = fitted_normal(offsets, analysis.normals.row(i).transpose());
          result.border_samples[i] = has_empty_angle(offsets, normal, options.border_gap) ? 1 : 0;
        }
      },
      16);
  bool any_border = false;
  // CellAxes: the samples within r/2 of a border sample, whose cells open partly past the border.
  Eigen::VectorXi near_border = result.border_samples;
  {
    // The band: every point within r of a border sample. Marked from the border samples, which
    // are few, so closed surfaces pay nothing; sequential, so no two threads write one flag.
    std::vector<Neighbor> neighbors;
    std::unique_ptr<const KdTree> tree;  // built only if there is a border
    const double half_squared = 0.25 * convolution_radius * convolution_radius;
    for (Eigen::Index i = 0; i < count; ++i) {
      if (result.border_samples[i] == 0) continue;
      any_border = true;
      if (!tree) tree = std::make_unique<const KdTree>(points);
      tree->within_radius(points.row(i).transpose(), convolution_radius, neighbors);
      for (const Neighbor& neighbor : neighbors) {
        result.boundary[neighbor.index] = 1;
        if (neighbor.squared_distance <= half_squared) near_border[neighbor.index] = 1;
      }
    }
  }

  if (options.measure == FeatureMeasure::CellAxes) {
    cell_axis_features(points, vcm, convolution_radius, options, near_border, result);
    return result;
  }

  // Step 2: in the band, the convolved VCM without the border samples' cells.
  CovarianceList without_border_cells;
  if (any_border) {
    without_border_cells = vcm;
    for (Eigen::Index i = 0; i < count; ++i)
      if (result.border_samples[i] != 0) without_border_cells[static_cast<std::size_t>(i)].setZero();
  }
  const CovarianceList& banded_vcm = any_border ? without_border_cells : vcm;
  CovarianceList border_free;
  if (any_border)
    border_free = convolve(points, banded_vcm, convolution_radius,
                           {.kernel = options.kernel, .neighbor_count = options.neighbor_count, .threads = options.threads});

  // Step 3: §7.2 step 2c, §7.2.1 and §7.1.1 on l1 ≥ l2 ≥ l3 (the second look of step 4 reads
  // the VCM at r/2 with the same tests).
  struct VcmFlags {
    double score;
    bool corner, edge;
  };
  const auto vcm_flags = [&](const Eigen::Vector3d& l) {
    const double total = l.sum();
    const double score = total > 0.0 ? l[1] / total : 0.0;  // §7.2 step 2c
    const bool sharp = score >= options.threshold;
    // §7.1.1: a corner is a sharp point whose normal cone is wide across too (l3 large). The cone
    // test alone is weaker than the edge test (corner_threshold_for_angle(α) ≈ α²/16 < α²/12), and
    // on smooth parts l2 ≈ l3 both carry the curvature and the cells' cross-sections.
    const bool corner = sharp && l[2] / total >= corner_threshold;
    // §7.2.1 edges-only: the normal cone is one-dimensional, l2/l3 large.
    const bool edge = sharp && (!options.edges_only || l[1] >= options.edge_ratio * std::max(0.0, l[2]));
    return VcmFlags{score, corner, edge};
  };
  detail::for_each_index(static_cast<std::size_t>(count), options.threads, nullptr, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    Eigen::Vector3d l = analysis.eigenvalues.row(i).transpose();
    if (result.boundary[i] != 0) {
      const Eigen::SelfAdjointEigenSolver<Covariance> solver(border_free[k]);
      l = solver.eigenvalues().reverse();
      Eigen::Vector3d e3 = solver.eigenvectors().col(0);
      if (e3.dot(analysis.edge_directions.row(i).transpose()) < 0.0) e3 = -e3;  // keep the sign convention
      result.edge_directions.row(i) = e3.transpose();
    }
    const VcmFlags flags = vcm_flags(l);
    result.edge_scores[i] = flags.score;
    result.corner[i] = flags.corner ? 1 : 0;
    result.edge[i] = flags.edge ? 1 : 0;
  });
  // Step 4, with the second look at r/2 for the points near vertices.
  std::vector<char> several = several_creases(points, convolution_radius, options, result);
  std::vector<char> near_miss(static_cast<std::size_t>(count), 0);  // sharp points that edges_only left out
  if (options.edges_only)
    for (Eigen::Index i = 0; i < count; ++i)
      near_miss[static_cast<std::size_t>(i)] = result.edge[i] == 0 && result.edge_scores[i] >= options.threshold ? 1 : 0;
  const bool any_looked_at = std::any_of(several.begin(), several.end(), [](char c) { return c != 0; }) ||
                             std::any_of(near_miss.begin(), near_miss.end(), [](char c) { return c != 0; });
  if (any_looked_at) {
    // Without the border samples' cells, as in step 2.
    const CovarianceList vcm_at_half = convolve(points, banded_vcm, 0.5 * convolution_radius,
                                                {.kernel = options.kernel,
                                                 .neighbor_count = half_neighbor_count(options),
                                                 .threads = options.threads});
    const auto sharp_at_half = [&](const Eigen::Vector3d& l) {  // an edge of step 3, and no corner
      const VcmFlags flags = vcm_flags(l);
      return flags.edge && !flags.corner;
    };
    second_look_at_half(points, convolution_radius, options, vcm_at_half, sharp_at_half, near_miss, several, result);
  }
  mark_several_creases(several, options, result);
  // Step 5: along the crease lines.
  along_crease_lines(points, convolution_radius, options, result);
  return result;
}

}  // namespace vcm
