// src/sample/implicit_surface.cpp — ground truth of an implicit surface at a point (normal and
// shape operator from ∇F and ∇²F), the shell-and-project area-uniform sampler, and distances to
// the border curves of an open patch.
#include "vcm/sample/implicit_surface.h"

#include "common/parallel.h"
#include "sample/sample_support.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

/// A unit vector orthogonal to the unit vector n: n crossed with the axis it is least aligned with
/// (so the cross product is never short).
Eigen::Vector3d orthogonal_unit(const Eigen::Vector3d& n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  return n.cross(Eigen::Vector3d::Unit(axis)).normalized();
}

void check_surface(const ImplicitSurface& surface) {
  if (!surface.value || !surface.gradient)
    throw std::invalid_argument("ImplicitSurface: value and gradient must be set");
  if (!surface.box_min.allFinite() || !surface.box_max.allFinite() ||
      !(surface.box_min.array() < surface.box_max.array()).all())
    throw std::invalid_argument("ImplicitSurface: the clipping box must be finite with box_min < box_max");
}

bool inside_box(const ImplicitSurface& surface, const Eigen::Vector3d& x) {
  return (x.array() >= surface.box_min.array()).all() && (x.array() <= surface.box_max.array()).all();
}

/// Newton steps along the gradient from x onto F = 0; false when it does not reach
/// |F| / |∇F| < tolerance in 30 steps (or meets a zero or non-finite gradient).
bool project_onto_surface(const ImplicitSurface& surface, double tolerance, Eigen::Vector3d& x) {
  for (int step = 0; step <= 30; ++step) {
    const double f = surface.value(x);
    const Eigen::Vector3d g = surface.gradient(x);
    const double g2 = g.squaredNorm();
    if (!std::isfinite(f) || !(g2 > 0.0) || !std::isfinite(g2)) return false;
    if (std::abs(f) < tolerance * std::sqrt(g2)) return true;
    if (step == 30) return false;
    x -= (f / g2) * g;
  }
  return false;
}

/// A chord of a border curve, between the parameters start and end.
struct BorderChord {
  const BorderCurve* curve;
  double start, end;
  Eigen::Vector3d from, to;
};

constexpr int kChordsPerCurve = 64;

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d along = b - a;
  const double length2 = along.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(along) / length2, 0.0, 1.0) : 0.0;
  return (p - a - t * along).norm();
}

/// min over t ∈ [start, end] of |curve(t) − p|, by golden section (the chord is short enough for
/// the distance to be unimodal on it), the end points included.
double distance_on_chord(const BorderChord& chord, const Eigen::Vector3d& p) {
  const auto distance = [&](double t) { return (chord.curve->at(t) - p).norm(); };
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double low = chord.start, high = chord.end;
  double a = high - golden * (high - low), b = low + golden * (high - low);
  double fa = distance(a), fb = distance(b);
  for (int step = 0; step < 80 && std::abs(high - low) > 1e-15 * (1.0 + std::abs(low)); ++step) {
    if (fa < fb) {
      high = b;
      b = a;
      fb = fa;
      a = high - golden * (high - low);
      fa = distance(a);
    } else {
      low = a;
      a = b;
      fa = fb;
      b = low + golden * (high - low);
      fb = distance(b);
    }
  }
  return std::min({fa, fb, distance(chord.start), distance(chord.end)});
}

}  // namespace

Eigen::VectorXd border_distances(const ImplicitSurface& surface, const Points& points) {
  Eigen::VectorXd distances = Eigen::VectorXd::Constant(points.rows(), std::numeric_limits<double>::infinity());
  std::vector<BorderChord> chords;
  for (const BorderCurve& curve : surface.border) {
    if (!curve.at) throw std::invalid_argument("border_distances: a border curve has no function");
    for (int k = 0; k < kChordsPerCurve; ++k) {
      const double start = curve.start + (curve.end - curve.start) * k / kChordsPerCurve;
      const double end = curve.start + (curve.end - curve.start) * (k + 1) / kChordsPerCurve;
      chords.push_back({&curve, start, end, curve.at(start), curve.at(end)});
    }
  }
  if (chords.empty()) return distances;
  // An arc strays from its chord by its sagitta, so the chord nearest to p may be closer than the
  // border by one sagitta and the chord over the true nearest point farther by another: every chord
  // within twice the largest sagitta of the nearest one is searched. Half the longest chord bounds
  // that while no arc bends by more than ~90°.
  double margin = 0.0;
  for (const BorderChord& chord : chords) margin = std::max(margin, 0.5 * (chord.to - chord.from).norm());
  detail::for_each_index(static_cast<std::size_t>(points.rows()), 0, nullptr, [&](std::size_t i) {
    const Eigen::Vector3d p = points.row(static_cast<Eigen::Index>(i)).transpose();
    thread_local std::vector<double> chord_distances;
    chord_distances.resize(chords.size());
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < chords.size(); ++c) {
      chord_distances[c] = point_segment_distance(p, chords[c].from, chords[c].to);
      nearest = std::min(nearest, chord_distances[c]);
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < chords.size(); ++c)
      if (chord_distances[c] <= nearest + margin)
        best = std::min(best, distance_on_chord(chords[c], p));
    distances(static_cast<Eigen::Index>(i)) = best;
  });
  return distances;
}

ImplicitGroundTruth implicit_ground_truth(const ImplicitSurface& surface, const Eigen::Vector3d& point) {
  if (!surface.gradient || !surface.hessian)
    throw std::invalid_argument("implicit_ground_truth: gradient and hessian must be set");
  const Eigen::Vector3d gradient = surface.gradient(point);
  const double length = gradient.norm();
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("implicit_ground_truth: the gradient of F is zero or not finite at the point");
  ImplicitGroundTruth truth;
  truth.normal = gradient / length;
  Eigen::Matrix<double, 3, 2> frame;  // orthonormal tangent frame [t1, n × t1]
  frame.col(0) = orthogonal_unit(truth.normal);
  frame.col(1) = truth.normal.cross(frame.col(0));
  // d(∇F/|∇F|) = (I − n nᵀ) H dx / |∇F|; on tangent vectors the projection is absorbed by Tᵀ.
  Eigen::Matrix2d shape = frame.transpose() * surface.hessian(point) * frame / length;
  shape = 0.5 * (shape + shape.transpose()).eval();  // H is symmetric; remove rounding asymmetry
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(shape);
  const int first = std::abs(solver.eigenvalues()(0)) >= std::abs(solver.eigenvalues()(1)) ? 0 : 1;
  truth.k1 = solver.eigenvalues()(first);
  truth.k2 = solver.eigenvalues()(1 - first);
  if (std::abs(std::abs(truth.k1) - std::abs(truth.k2)) <= 1e-9 * std::abs(truth.k1)) {
    truth.d1 = truth.d2 = Eigen::Vector3d::Constant(detail::kNaN);
  } else {
    truth.d1 = (frame * solver.eigenvectors().col(first)).normalized();
    truth.d2 = truth.normal.cross(truth.d1);
  }
  return truth;
}

Points sample_implicit_surface(const ImplicitSurface& surface, std::size_t count, unsigned seed) {
  check_surface(surface);
  const double diagonal = (surface.box_max - surface.box_min).norm();
  const double shell = kImplicitShellHalfWidth * diagonal;
  const double tolerance = 1e-13 * diagonal;
  const Eigen::Vector3d low = surface.box_min.array() - 2.0 * shell;
  const Eigen::Vector3d extent = (surface.box_max - surface.box_min).array() + 4.0 * shell;
  std::mt19937_64 generator = detail::random_stream(seed, 0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Points points(static_cast<Eigen::Index>(count), 3);
  const double budget = 1000.0 * static_cast<double>(count) + 1e7;
  double draws = 0.0;
  for (Eigen::Index kept = 0; kept < points.rows();) {
    if (++draws > budget)
      throw std::runtime_error("sample_implicit_surface: only " + std::to_string(kept) + " of " +
                               std::to_string(count) + " points after " + std::to_string(budget) +
                               " draws (does the box hold enough of F = 0?)");
    Eigen::Vector3d x;
    for (int axis = 0; axis < 3; ++axis) x[axis] = low[axis] + extent[axis] * unit(generator);
    const double f = surface.value(x);
    if (!(std::abs(f) < shell * surface.gradient(x).norm())) continue;  // outside the shell (or NaN)
    if (!project_onto_surface(surface, tolerance, x) || !inside_box(surface, x)) continue;
    points.row(kept++) = x.transpose();
  }
  return points;
}

}  // namespace vcm
