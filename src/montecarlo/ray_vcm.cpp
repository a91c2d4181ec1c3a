// src/montecarlo/ray_vcm.cpp — see include/vcm/montecarlo/ray_vcm.h.
//
// Per point p (in parallel, one point per task): (1) the first samples q and their bisector
// data; (2) the M stratified directions; (3) for each direction, ρ(ω) by clipping then
// certifying; (4) V(p) = (|S^{d−1}|/M) Σ ωωᵀ min(ρ,R)^{d+2}/(d+2). Copies share their site's V.
#include "vcm/montecarlo/ray_vcm.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "montecarlo/copy_groups.h"
#include "montecarlo/random_nd.h"
#include "vcm/montecarlo/kd_tree_nd.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

constexpr int kMaximumCertificateRounds = 1000;  // each round moves t strictly down; never reached

// Φ⁻¹: Acklam's rational approximation (relative error 1.15e-9) and one Halley step on erfc,
// which brings it to about 1e-15.
double inverse_normal_cdf(double u) {
  static constexpr std::array<double, 6> a = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                              1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr std::array<double, 5> b = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                              6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr std::array<double, 6> c = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                              -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr std::array<double, 4> d = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                              3.754408661907416e+00};
  constexpr double low = 0.02425;
  double x = 0.0;
  if (u < low) {
    const double q = std::sqrt(-2.0 * std::log(u));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (u <= 1.0 - low) {
    const double q = u - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - u));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double error = 0.5 * std::erfc(-x / std::numbers::sqrt2) - u;
  const double step = error * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - step / (1.0 + 0.5 * x * step);
}

// The radical inverse of `index` in `base` (van der Corput), the Halton coordinate.
double radical_inverse(std::uint64_t index, std::uint64_t base) {
  double result = 0.0, scale = 1.0 / static_cast<double>(base);
  for (; index > 0; index /= base, scale /= static_cast<double>(base))
    result += static_cast<double>(index % base) * scale;
  return result;
}

constexpr std::array<std::uint64_t, 16> kPrimes = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};

}  // namespace

namespace detail {

Eigen::MatrixXd stratified_directions(int dimension, int direction_count, std::uint64_t seed, std::uint64_t stream) {
  CounterRandom random(seed, stream);
  Eigen::MatrixXd directions(direction_count, dimension);
  const double count = static_cast<double>(direction_count);
  if (dimension == 2) {
    // M equally spaced angles, one uniform offset: each angle is uniform, the set is stratified.
    const double offset = random.uniform();
    for (int j = 0; j < direction_count; ++j) {
      const double angle = 2.0 * std::numbers::pi * (j + offset) / count;
      directions.row(j) << std::cos(angle), std::sin(angle);
    }
  } else if (dimension == 3) {
    // Spherical Fibonacci lattice (z equally spaced in area, golden-angle turns) under a uniform
    // random rotation (Shoemake's quaternion), so each direction is uniform on S².
    const double u1 = random.uniform(), u2 = random.uniform(), u3 = random.uniform();
    const Eigen::Quaterniond rotation(std::sqrt(u1) * std::cos(2.0 * std::numbers::pi * u3),
                                      std::sqrt(1.0 - u1) * std::sin(2.0 * std::numbers::pi * u2),
                                      std::sqrt(1.0 - u1) * std::cos(2.0 * std::numbers::pi * u2),
                                      std::sqrt(u1) * std::sin(2.0 * std::numbers::pi * u3));
    const Eigen::Matrix3d turn = rotation.toRotationMatrix();
    const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int j = 0; j < direction_count; ++j) {
      const double z = 1.0 - (2.0 * j + 1.0) / count;
      const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
      const Eigen::Vector3d omega(ring * std::cos(golden_angle * j), ring * std::sin(golden_angle * j), z);
      directions.row(j) = (turn * omega).transpose();
    }
  } else {
    // Halton points (a low-discrepancy set in [0,1]^d) with a uniform random shift modulo 1
    // (Cranley–Patterson: each point is uniform in the cube), through Φ⁻¹ on every coordinate:
    // a standard Gaussian vector, whose direction is uniform on S^{d−1}.
    if (dimension > static_cast<int>(kPrimes.size()))
      throw std::invalid_argument("ray_vcm: dimension above " + std::to_string(kPrimes.size()) + " is not supported");
    Eigen::VectorXd shift(dimension);
    for (int k = 0; k < dimension; ++k) shift[k] = random.uniform();
    for (int j = 0; j < direction_count; ++j) {
      double squared_norm = 0.0;
      for (int k = 0; k < dimension; ++k) {
        double u = radical_inverse(static_cast<std::uint64_t>(j) + 1, kPrimes[static_cast<std::size_t>(k)]) + shift[k];
        u -= std::floor(u);
        u = std::clamp(u, 0x1.0p-60, 1.0 - 0x1.0p-53);
        directions(j, k) = inverse_normal_cdf(u);
        squared_norm += directions(j, k) * directions(j, k);
      }
      directions.row(j) /= std::sqrt(squared_norm);
    }
  }
  return directions;
}

}  // namespace detail

CovarianceListNd ray_vcm(const PointsNd& points, double offset_radius, const RayVcmOptions& options) {
  if (points.rows() < 1) throw std::invalid_argument("points: 0 given, at least 1 is needed");
  if (points.cols() < 2)
    throw std::invalid_argument("points: dimension " + std::to_string(points.cols()) + ", at least 2 is needed");
  if (!points.allFinite()) throw std::invalid_argument("points: a coordinate is not finite");
  detail::validate_positive(offset_radius, "offset_radius");
  if (options.direction_count < 1)
    throw std::invalid_argument("direction_count must be >= 1, got " + std::to_string(options.direction_count));
  if (options.neighbor_count < 0)
    throw std::invalid_argument("neighbor_count must be >= 0, got " + std::to_string(options.neighbor_count));
  const int dimension = static_cast<int>(points.cols());
  if (dimension > 3 && dimension > static_cast<int>(kPrimes.size()))
    throw std::invalid_argument("points: dimension above " + std::to_string(kPrimes.size()) + " is not supported");
  const auto point_count = static_cast<std::size_t>(points.rows());
  const int first_clips = options.neighbor_count > 0 ? options.neighbor_count : 8 * dimension;
  const double squared_radius = offset_radius * offset_radius;
  const double weight = detail::unit_sphere_area(dimension) / options.direction_count / (dimension + 2);

  const KdTreeNd tree(points);
  const detail::CopyGroups groups = detail::copy_groups(points);
  CovarianceListNd result(point_count);

  detail::for_each_index(point_count, options.threads, options.progress, [&](std::size_t i) {
    if (groups.site_of[i] != static_cast<Eigen::Index>(i)) return;  // copies: filled below
    const Eigen::VectorXd p = points.row(static_cast<Eigen::Index>(i)).transpose();
    // (1) The first samples: offsets q − p and |q − p|² (p and its copies left out).
    thread_local std::vector<Neighbor> neighbors;
    tree.nearest(p.data(), first_clips + groups.copy_count[i], neighbors);
    Eigen::MatrixXd offsets(dimension, static_cast<Eigen::Index>(neighbors.size()));
    Eigen::VectorXd squared_lengths(static_cast<Eigen::Index>(neighbors.size()));
    Eigen::Index used = 0;
    for (const Neighbor& neighbor : neighbors) {
      if (neighbor.squared_distance == 0.0 && points.row(neighbor.index) == p.transpose()) continue;
      offsets.col(used) = points.row(neighbor.index).transpose() - p;
      squared_lengths[used] = offsets.col(used).squaredNorm();
      ++used;
    }
    // (2)
    const Eigen::MatrixXd directions =
        detail::stratified_directions(dimension, options.direction_count, options.seed, i);
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(dimension, dimension);
    Eigen::VectorXd y(dimension);
    for (Eigen::Index j = 0; j < directions.rows(); ++j) {
      const Eigen::VectorXd omega = directions.row(j).transpose();
      // (3) Clip by the first bisectors {x : (q−p)·x ≤ |q−p|²/2}: exit at |q−p|²/(2ω·(q−p)).
      double t = offset_radius;
      for (Eigen::Index k = 0; k < used; ++k) {
        const double along = omega.dot(offsets.col(k));
        if (along > 0.0 && squared_lengths[k] < 2.0 * t * along) t = squared_lengths[k] / (2.0 * along);
      }
      // Certify: if no sample is closer to y = p + tω than p, [p, y] ⊂ Vor(p) and ρ(ω) ≥ t.
      for (int round = 0; round < kMaximumCertificateRounds; ++round) {
        y = p + t * omega;
        const Neighbor nearest = tree.nearest(y.data());
        if (nearest.squared_distance >= t * t * (1.0 - 1e-12)) break;
        const Eigen::VectorXd offset = points.row(nearest.index).transpose() - p;
        const double along = omega.dot(offset);
        const double exit = along > 0.0 ? offset.squaredNorm() / (2.0 * along) : t;
        if (!(exit < t)) break;  // rounding: y is on that bisector already
        t = exit;
      }
      // (4) eq. 2.1 along the ray: ∫_0^t s^{d+1} ds ωωᵀ = t^{d+2}/(d+2) ωωᵀ (1/(d+2) is in weight).
      const double moment = std::pow(std::min(t * t, squared_radius), 0.5 * (dimension + 2));
      sum.selfadjointView<Eigen::Lower>().rankUpdate(omega, moment);
    }
    const Eigen::MatrixXd full = sum.selfadjointView<Eigen::Lower>();
    result[i] = full * (weight / groups.copy_count[i]);
  });
  for (std::size_t i = 0; i < point_count; ++i) {
    const auto site = static_cast<std::size_t>(groups.site_of[i]);
    if (site != i) result[i] = result[site];
  }
  return result;
}

}  // namespace vcm
