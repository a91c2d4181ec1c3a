// src/montecarlo/ray_vcm.cpp — see include/vcm/montecarlo/ray_vcm.h.
//
// Per point p (in parallel, one point per task): (1) the first samples q and their bisector
// data; (2) the exit of every ray through the first clips alone; (3) the control variate: that
// clipped cell integrated on the dense direction set; (4) the certified rays, exact ρ(ω), whose
// difference from the clipped cell corrects it. Copies share their site's V.
#include "vcm/montecarlo/ray_vcm.h"
#include "montecarlo/stratified_directions.h"

#include "common/parallel.h"
#include "common/validate.h"
#include "common/copy_groups.h"
#include "montecarlo/random_nd.h"
#include "vcm/montecarlo/kd_tree_nd.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>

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

// The unrotated direction sets, M by d unit rows: d = 2, M equally spaced angles; d = 3, the
// spherical Fibonacci lattice (z equally spaced in area, golden-angle turns); d >= 4, the Halton
// points (a low-discrepancy set of [0,1]^d, shifted by ½/M) through Φ⁻¹ on every coordinate and
// normalised (the direction of a standard Gaussian vector is uniform on S^{d−1}).
Eigen::MatrixXd base_directions(int dimension, int direction_count) {
  Eigen::MatrixXd directions(direction_count, dimension);
  const double count = static_cast<double>(direction_count);
  if (dimension == 2) {
    for (int j = 0; j < direction_count; ++j) {
      const double angle = 2.0 * std::numbers::pi * j / count;
      directions.row(j) << std::cos(angle), std::sin(angle);
    }
  } else if (dimension == 3) {
    const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int j = 0; j < direction_count; ++j) {
      const double z = 1.0 - (2.0 * j + 1.0) / count;
      const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
      directions.row(j) << ring * std::cos(golden_angle * j), ring * std::sin(golden_angle * j), z;
    }
  } else {
    for (int j = 0; j < direction_count; ++j) {
      for (int k = 0; k < dimension; ++k) {
        double u = radical_inverse(static_cast<std::uint64_t>(j), kPrimes[static_cast<std::size_t>(k)]) + 0.5 / count;
        u -= std::floor(u);
        directions(j, k) = inverse_normal_cdf(std::clamp(u, 0x1.0p-60, 1.0 - 0x1.0p-53));
      }
      directions.row(j).normalize();
    }
  }
  return directions;
}

// A uniformly random rotation of R^d (Haar measure): d = 2, a uniform angle; d = 3, Shoemake's
// uniform quaternion; d >= 4, the Q of a Gaussian matrix's QR with the signs of R's diagonal
// moved into Q (Mezzadri, "How to generate random matrices from the classical compact groups",
// Notices AMS 2007), then one column negated if needed so that det = +1.
Eigen::MatrixXd random_rotation(int dimension, detail::CounterRandom& random) {
  if (dimension == 2) {
    const double angle = 2.0 * std::numbers::pi * random.uniform();
    return (Eigen::Matrix2d() << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle)).finished();
  }
  if (dimension == 3) {
    const double u1 = random.uniform(), u2 = random.uniform(), u3 = random.uniform();
    const Eigen::Quaterniond rotation(std::sqrt(u1) * std::cos(2.0 * std::numbers::pi * u3),
                                      std::sqrt(1.0 - u1) * std::sin(2.0 * std::numbers::pi * u2),
                                      std::sqrt(1.0 - u1) * std::cos(2.0 * std::numbers::pi * u2),
                                      std::sqrt(u1) * std::sin(2.0 * std::numbers::pi * u3));
    return rotation.toRotationMatrix();
  }
  Eigen::MatrixXd gaussian(dimension, dimension);
  for (int a = 0; a < dimension; ++a)
    for (int b = 0; b < dimension; ++b) gaussian(a, b) = random.normal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(gaussian);
  Eigen::MatrixXd q = qr.householderQ();
  const Eigen::MatrixXd r = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int k = 0; k < dimension; ++k)
    if (r(k, k) < 0.0) q.col(k) *= -1.0;
  if (q.determinant() < 0.0) q.col(0) *= -1.0;
  return q;
}

}  // namespace

namespace detail {

Eigen::MatrixXd stratified_directions(int dimension, int direction_count, std::uint64_t seed, std::uint64_t stream) {
  if (dimension > static_cast<int>(kPrimes.size()))
    throw std::invalid_argument("ray_vcm: dimension above " + std::to_string(kPrimes.size()) + " is not supported");
  CounterRandom random(seed, stream);
  return base_directions(dimension, direction_count) * random_rotation(dimension, random).transpose();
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
  if (options.clip_direction_count < -1)
    throw std::invalid_argument("clip_direction_count must be >= -1, got " + std::to_string(options.clip_direction_count));
  if (options.neighbor_count < 0)
    throw std::invalid_argument("neighbor_count must be >= 0, got " + std::to_string(options.neighbor_count));
  const int dimension = static_cast<int>(points.cols());
  if (dimension > 3 && dimension > static_cast<int>(kPrimes.size()))
    throw std::invalid_argument("points: dimension above " + std::to_string(kPrimes.size()) + " is not supported");
  const auto point_count = static_cast<std::size_t>(points.rows());
  const int first_clips = options.neighbor_count > 0 ? options.neighbor_count : 8 * dimension;
  const double squared_radius = offset_radius * offset_radius;
  const int clip_directions = options.clip_direction_count >= 0 ? options.clip_direction_count : 16 * options.direction_count;
  const double weight = detail::unit_sphere_area(dimension) / (dimension + 2);

  const Eigen::MatrixXd certified_base = base_directions(dimension, options.direction_count);
  const Eigen::MatrixXd dense_base = clip_directions > 0 ? base_directions(dimension, clip_directions) : Eigen::MatrixXd();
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
    // (2) Clip by the first bisectors {x : (q−p)·x ≤ |q−p|²/2}: along ω the exit is
    // |q−p|²/(2ω·(q−p)) for ω·(q−p) > 0, i.e. 1/max(1/R, max_q ω·g_q) with g_q = 2(q−p)/|q−p|²:
    // one matrix product and a column-wise maximum for a whole direction set.
    Eigen::MatrixXd scaled(dimension, used);
    for (Eigen::Index k = 0; k < used; ++k) scaled.col(k) = offsets.col(k) * (2.0 / squared_lengths[k]);
    const auto first_clip_exits = [&](const Eigen::MatrixXd& directions) {
      Eigen::VectorXd inverse_exits = Eigen::VectorXd::Constant(directions.rows(), 1.0 / offset_radius);
      if (used > 0)
        inverse_exits = inverse_exits.cwiseMax((scaled.transpose() * directions.transpose()).colwise().maxCoeff().transpose());
      return Eigen::VectorXd(inverse_exits.cwiseInverse());
    };
    // eq. 2.1 along a ray: ∫_0^t s^{d+1} ds ωωᵀ = t^{d+2}/(d+2) ωωᵀ (1/(d+2) is in `weight`).
    const auto ray_moment = [&](double t) { return std::pow(std::min(t * t, squared_radius), 0.5 * (dimension + 2)); };
    // Point i's directions: the two base sets under two random rotations drawn from (seed, i).
    detail::CounterRandom random(options.seed, i);
    const Eigen::MatrixXd directions = certified_base * random_rotation(dimension, random).transpose();

    // (3) Control variate: the first-clip cell on the dense direction set, no queries:
    // Σ_j t_j^{d+2} ω_j ω_jᵀ = Dᵀ diag(t^{d+2}) D.
    Eigen::MatrixXd clipped_sum = Eigen::MatrixXd::Zero(dimension, dimension);
    if (clip_directions > 0) {
      const Eigen::MatrixXd dense = dense_base * random_rotation(dimension, random).transpose();
      const Eigen::VectorXd moments = first_clip_exits(dense).unaryExpr(ray_moment);
      clipped_sum = (dense.array().colwise() * moments.array()).matrix().transpose() * dense;
    }
    // (4) The certified rays: exact ρ(ω); with the control variate only the difference counts.
    const Eigen::VectorXd first_exits = first_clip_exits(directions);
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(dimension, dimension);
    Eigen::VectorXd y(dimension);
    // One column per direction, contiguous, so that the loop below allocates nothing.
    const Eigen::MatrixXd columns = directions.transpose();
    for (Eigen::Index j = 0; j < columns.cols(); ++j) {
      const auto omega = columns.col(j);
      double t = first_exits[j];
      // Certify: if no sample is closer to y = p + tω than p, [p, y] ⊂ Vor(p) and ρ(ω) ≥ t.
      for (int round = 0; round < kMaximumCertificateRounds; ++round) {
        y.noalias() = p + t * omega;
        const Neighbor nearest = tree.nearest(y.data());
        if (nearest.squared_distance >= t * t * (1.0 - 1e-12)) break;
        double along = 0.0, squared_length = 0.0;  // ω·(q − p) and |q − p|²
        for (int k = 0; k < dimension; ++k) {
          const double offset = points(nearest.index, k) - p[k];
          along += omega[k] * offset;
          squared_length += offset * offset;
        }
        const double exit = along > 0.0 ? squared_length / (2.0 * along) : t;
        if (!(exit < t)) break;  // rounding: y is on that bisector already
        t = exit;
      }
      const double difference = clip_directions > 0 ? ray_moment(t) - ray_moment(first_exits[j]) : ray_moment(t);
      if (difference != 0.0) sum.selfadjointView<Eigen::Lower>().rankUpdate(omega, difference);
    }
    const Eigen::MatrixXd lower = sum.selfadjointView<Eigen::Lower>();
    Eigen::MatrixXd full = lower / options.direction_count;
    if (clip_directions > 0) full += clipped_sum / clip_directions;
    result[i] = full * (weight / groups.copy_count[i]);
  });
  for (std::size_t i = 0; i < point_count; ++i) {
    const auto site = static_cast<std::size_t>(groups.site_of[i]);
    if (site != i) result[i] = result[site];
  }
  return result;
}

}  // namespace vcm
