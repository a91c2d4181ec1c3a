// tests/support/reference_vcm.cpp — see reference_vcm.h.
#include "support/reference_vcm.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace vcm::testing {
namespace {

using Moments = Eigen::Matrix<double, 6, 1>;

// Green's theorem: ∫∫ x^a y^b dA = ∮ x^(a+1) y^b / (a+1) dy, for (a,b) in the Moments order.
Moments green_integrand(double x, double y, double dy) {
  Moments m;
  m << x * dy, 0.5 * x * x * dy, x * y * dy, x * x * x / 3.0 * dy, 0.5 * x * x * y * dy, x * y * y * dy;
  return m;
}

Moments segment_moments(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  // The integrand is a polynomial of degree ≤ 3 in t: two Gauss points are exact.
  const double g = 0.5 / std::sqrt(3.0);
  Moments m = Moments::Zero();
  for (const double t : {0.5 - g, 0.5 + g}) {
    const Eigen::Vector2d p = a + t * (b - a);
    m += 0.5 * green_integrand(p.x(), p.y(), b.y() - a.y());
  }
  return m;
}

Moments arc_moments(double rho, double from, double to) {
  // Counter-clockwise arc; a trigonometric polynomial of degree ≤ 4: 12-point Gauss on pieces of
  // at most π/8 is exact to rounding.
  static const std::array<double, 6> x{0.1252334085114689, 0.3678314989981802, 0.5873179542866175,
                                       0.7699026741943047, 0.9041172563704749, 0.9815606342467192};
  static const std::array<double, 6> w{0.2491470458134028, 0.2334925365383548, 0.2031674267230659,
                                       0.1600783285433462, 0.1069393259953184, 0.0471753363865118};
  while (to < from) to += 2.0 * M_PI;
  const int pieces = std::max(1, static_cast<int>(std::ceil((to - from) / (M_PI / 8))));
  const double width = (to - from) / pieces;
  Moments m = Moments::Zero();
  for (int k = 0; k < pieces; ++k) {
    const double mid = from + (k + 0.5) * width;
    for (int i = 0; i < 6; ++i) {
      for (const double sign : {-1.0, 1.0}) {
        const double theta = mid + sign * x[i] * width / 2;
        m += (w[i] * width / 2) *
             green_integrand(rho * std::cos(theta), rho * std::sin(theta), rho * std::cos(theta));
      }
    }
  }
  return m;
}

}  // namespace

Moments polygon_disc_moments(const std::vector<Eigen::Vector2d>& polygon, double rho) {
  Moments total = Moments::Zero();
  if (polygon.size() < 3 || rho <= 0) return total;
  struct Crossing {
    double position;  // edge index + t, for ordering along the boundary
    double angle;
    bool entering;
  };
  std::vector<Crossing> crossings;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = polygon[i], b = polygon[(i + 1) % n], d = b - a;
    const double qa = d.squaredNorm(), qb = a.dot(d), qc = a.squaredNorm() - rho * rho;
    const double disc = qb * qb - qa * qc;
    if (disc <= 0) continue;  // the line misses the disc (or touches it)
    const double t1 = (-qb - std::sqrt(disc)) / qa, t2 = (-qb + std::sqrt(disc)) / qa;
    const double lo = std::max(t1, 0.0), hi = std::min(t2, 1.0);
    if (lo >= hi) continue;
    total += segment_moments(a + lo * d, a + hi * d);
    if (t1 > 0 && t1 < 1) {
      const Eigen::Vector2d p = a + t1 * d;
      crossings.push_back({i + t1, std::atan2(p.y(), p.x()), true});
    }
    if (t2 > 0 && t2 < 1) {
      const Eigen::Vector2d p = a + t2 * d;
      crossings.push_back({i + t2, std::atan2(p.y(), p.x()), false});
    }
  }
  if (crossings.empty()) {
    // Polygon inside the disc (segments done), disc inside the polygon, or disjoint.
    if (polygon[0].norm() < rho) return total;
    bool origin_inside = true;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d a = polygon[i], b = polygon[(i + 1) % n];
      if ((b - a).x() * (-a.y()) - (b - a).y() * (-a.x()) < 0) origin_inside = false;
    }
    if (origin_inside) total += arc_moments(rho, 0.0, 2.0 * M_PI);
    return total;
  }
  std::sort(crossings.begin(), crossings.end(),
            [](const Crossing& a, const Crossing& b) { return a.position < b.position; });
  // After each exit the boundary follows the circle counter-clockwise to the next entry.
  const std::size_t m = crossings.size();
  for (std::size_t k = 0; k < m; ++k) {
    if (crossings[k].entering) continue;
    for (std::size_t j = 1; j <= m; ++j) {
      const Crossing& next = crossings[(k + j) % m];
      if (next.entering) {
        total += arc_moments(rho, crossings[k].angle, next.angle);
        break;
      }
    }
  }
  return total;
}

Covariance reference_vcm(const Points& points, Eigen::Index site, double R, double tolerance) {
  const Eigen::Vector3d p = points.row(site).transpose();
  std::vector<Eigen::Vector4d> planes;  // n·x ≤ h as (n, h)
  for (Eigen::Index j = 0; j < points.rows(); ++j) {
    const Eigen::Vector3d q = points.row(j).transpose() - p;
    if (q.isZero(0.0)) continue;
    planes.emplace_back(q.x(), q.y(), q.z(), 0.5 * q.squaredNorm());
  }
  using Slice = Eigen::Matrix<double, 9, 1>;
  const auto slice = [&](double z) -> Slice {
    std::vector<Eigen::Vector2d> polygon{{-R, -R}, {R, -R}, {R, R}, {-R, R}}, next;
    for (const Eigen::Vector4d& plane : planes) {
      const double nx = plane[0], ny = plane[1], c = plane[3] - plane[2] * z;
      next.clear();
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Eigen::Vector2d a = polygon[i], b = polygon[(i + 1) % polygon.size()];
        const double da = nx * a.x() + ny * a.y() - c, db = nx * b.x() + ny * b.y() - c;
        if (da <= 0) next.push_back(a);
        if ((da <= 0) != (db <= 0)) next.push_back(a + (da / (da - db)) * (b - a));
      }
      polygon.swap(next);
      if (polygon.size() < 3) return Slice::Zero();
    }
    const Moments m = polygon_disc_moments(polygon, std::sqrt(std::max(0.0, R * R - z * z)));
    Slice s;
    s << m[3], m[4], z * m[1], m[4], m[5], z * m[2], z * m[1], z * m[2], z * z * m[0];
    return s;
  };
  // Adaptive Gauss–Kronrod 7/15 on z ∈ [−R, R].
  static const std::array<double, 8> xk{0.991455371120813, 0.949107912342759, 0.864864423359769,
                                        0.741531185599394, 0.586087235467691, 0.405845151377397,
                                        0.207784955007898, 0.0};
  static const std::array<double, 8> wk{0.022935322010529, 0.063092092629979, 0.104790010322250,
                                        0.140653259715525, 0.169004726639267, 0.190350578064785,
                                        0.204432940075298, 0.209482141084728};
  static const std::array<double, 4> wg{0.129484966168870, 0.279705391489277, 0.381830050505119,
                                        0.417959183673469};
  double scale = 0.0;  // |V|, from a first coarse pass, so the tolerance is relative to V
  std::function<Slice(double, double, int)> integrate = [&](double a, double b, int depth) -> Slice {
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    Slice kronrod = wk[7] * slice(mid), gauss = wg[3] * slice(mid);
    for (int i = 0; i < 7; ++i) {
      const Slice sum = slice(mid - half * xk[i]) + slice(mid + half * xk[i]);
      kronrod += wk[i] * sum;
      if (i % 2 == 1) gauss += wg[i / 2] * sum;
    }
    kronrod *= half;
    gauss *= half;
    if (depth > 50 || (kronrod - gauss).norm() <= tolerance * scale * (b - a) / (2 * R)) return kronrod;
    return integrate(a, mid, depth + 1) + integrate(mid, b, depth + 1);
  };
  scale = std::numeric_limits<double>::infinity();
  Slice coarse = Slice::Zero();
  for (int k = 0; k < 32; ++k) coarse += integrate(-R + k * R / 16, -R + (k + 1) * R / 16, 99);
  scale = std::max(coarse.norm(), 1e-300);
  Slice total = Slice::Zero();
  for (int k = 0; k < 32; ++k) total += integrate(-R + k * R / 16, -R + (k + 1) * R / 16, 0);
  return Eigen::Map<const Eigen::Matrix3d>(total.data());
}

}  // namespace vcm::testing
