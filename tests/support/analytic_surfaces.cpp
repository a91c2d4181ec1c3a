// tests/support/analytic_surfaces.cpp — see analytic_surfaces.h.
#include "support/analytic_surfaces.h"

#include <cmath>
#include <numbers>
#include <random>

namespace vcm::testing {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

SurfaceSample cylinder_sample(int count, double radius, double half_length, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi), height(-half_length, half_length);
  SurfaceSample s;
  s.positions.resize(count, 3);
  s.normals.resize(count, 3);
  s.d1.resize(count, 3);
  s.d2.resize(count, 3);
  s.k1 = Eigen::VectorXd::Constant(count, 1.0 / radius);
  s.k2 = Eigen::VectorXd::Zero(count);
  for (int i = 0; i < count; ++i) {
    const double t = angle(generator), z = height(generator);
    s.positions.row(i) << radius * std::cos(t), radius * std::sin(t), z;
    s.normals.row(i) << std::cos(t), std::sin(t), 0.0;
    s.d1.row(i) << -std::sin(t), std::cos(t), 0.0;
    s.d2.row(i) << 0.0, 0.0, 1.0;
  }
  return s;
}

SurfaceSample torus_sample(int count, double major_radius, double minor_radius, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi), unit(0.0, 1.0);
  const double a = major_radius, b = minor_radius;
  SurfaceSample s;
  s.positions.resize(count, 3);
  s.normals.resize(count, 3);
  s.d1.resize(count, 3);
  s.d2.resize(count, 3);
  s.k1.resize(count);
  s.k2.resize(count);
  for (int i = 0; i < count; ++i) {
    // The area element is b (a + b cos v) du dv: accept v with probability (a + b cos v)/(a + b).
    double v = 0.0;
    do v = angle(generator);
    while (unit(generator) * (a + b) > a + b * std::cos(v));
    const double u = angle(generator);
    const double parallel = std::cos(v) / (a + b * std::cos(v));
    s.positions.row(i) << (a + b * std::cos(v)) * std::cos(u), (a + b * std::cos(v)) * std::sin(u), b * std::sin(v);
    s.normals.row(i) << std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v);
    const Eigen::RowVector3d meridian(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v));
    const Eigen::RowVector3d along_parallel(-std::sin(u), std::cos(u), 0.0);
    if (1.0 / b >= std::abs(parallel)) {
      s.k1[i] = 1.0 / b, s.k2[i] = std::abs(parallel);
      s.d1.row(i) = meridian, s.d2.row(i) = along_parallel;
    } else {
      s.k1[i] = std::abs(parallel), s.k2[i] = 1.0 / b;
      s.d1.row(i) = along_parallel, s.d2.row(i) = meridian;
    }
  }
  return s;
}

FoldedRectangle folded_rectangle(int count, double external_angle, double width, double length, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> across(0.0, width), along(-0.5 * length, 0.5 * length);
  std::bernoulli_distribution side(0.5);
  const double c = std::cos(0.5 * external_angle), s = std::sin(0.5 * external_angle);
  FoldedRectangle f;
  f.positions.resize(count, 3);
  f.crease_distance.resize(count);
  f.border_distance.resize(count);
  for (int i = 0; i < count; ++i) {
    const double t = across(generator), y = along(generator);
    const double sign = side(generator) ? 1.0 : -1.0;
    f.positions.row(i) << sign * t * c, y, -t * s;
    f.crease_distance[i] = t;
    f.border_distance[i] = std::min(width - t, 0.5 * length - std::abs(y));
  }
  return f;
}

}  // namespace vcm::testing
