// tests/consumer/main.cpp — the installed library from outside the tree, through the umbrella
// header: vcm::estimate on 2000 points sampled on the unit sphere (radii derived, as the CLI), and
// a check that the normals are radial. Exit 0 when every normal is within kMaxDegrees of its
// point's radius and the mean within kMeanDegrees, 1 otherwise.
#include <vcm/vcm.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <random>

int main() {
  constexpr int kPoints = 2000;
  constexpr double kMaxDegrees = 2.0, kMeanDegrees = 0.5;
  // Uniform on the sphere: normalised Gaussian vectors, a fixed seed.
  std::mt19937_64 random(20);
  std::normal_distribution<double> gaussian;
  vcm::Points points(kPoints, 3);
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector3d p(gaussian(random), gaussian(random), gaussian(random));
    points.row(i) = p.normalized().transpose();
  }

  vcm::Estimates estimates;
  try {
    estimates = vcm::estimate(points, {});
  } catch (const std::exception& error) {
    std::fprintf(stderr, "consumer: vcm::estimate: %s\n", error.what());
    return 1;
  }
  const auto& normals = estimates.normals;

  if (normals.rows() != kPoints || normals.cols() != 3) {
    std::fprintf(stderr, "consumer: %lld by %lld normals for %d points\n", static_cast<long long>(normals.rows()),
                 static_cast<long long>(normals.cols()), kPoints);
    return 1;
  }
  double worst = 0.0, sum = 0.0;
  for (int i = 0; i < kPoints; ++i) {
    const double cosine = std::abs(normals.row(i).dot(points.row(i))) / normals.row(i).norm();
    const double degrees = std::acos(std::min(1.0, cosine)) * 180.0 / std::numbers::pi;
    if (!(degrees <= 180.0)) worst = 180.0;  // NaN
    worst = std::max(worst, degrees);
    sum += degrees;
  }
  const double mean = sum / kPoints;
  std::printf("consumer: vcm::estimate on %d points of the unit sphere (R = %.4g, r = %.4g): normals within %.3f deg "
              "of radial (mean %.3f deg)\n",
              kPoints, estimates.offset_radius, estimates.convolution_radius, worst, mean);
  if (worst > kMaxDegrees || mean > kMeanDegrees) {
    std::fprintf(stderr, "consumer: FAILED (max %.1f deg, mean %.1f deg allowed)\n", kMaxDegrees, kMeanDegrees);
    return 1;
  }
  return 0;
}
