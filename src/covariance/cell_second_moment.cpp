// src/covariance/cell_second_moment.cpp — exact integration of a convex cell ∩ ball, face by face.
// The derivation is in the header and in docs/method.md ("Exact integration").
#include "vcm/covariance/cell_second_moment.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vcm {
namespace {

struct GaussRule {
  std::vector<double> nodes;    // on [0, 1]
  std::vector<double> weights;  // sum to 1
};

// Gauss–Legendre nodes by Newton iteration on P_n (Golub–Welsch is overkill for n ≤ 32).
GaussRule make_gauss_rule(int count) {
  GaussRule rule;
  rule.nodes.resize(count);
  rule.weights.resize(count);
  for (int i = 0; i < count; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (count + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= count; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = count * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    rule.nodes[i] = 0.5 * (1.0 - x);
    rule.weights[i] = 1.0 / ((1.0 - x * x) * derivative * derivative);  // (2/…)/2 on [0,1]
  }
  return rule;
}

const GaussRule& gauss_rule(int count) {
  static const std::array<GaussRule, 9> rules = [] {
    std::array<GaussRule, 9> all;
    for (int n = 1; n <= 8; ++n) all[n] = make_gauss_rule(n);
    return all;
  }();
  return rules[count];
}

// Accumulates one face's ∮ W dθ as  S_nn nnᵀ + (n S_neᵀ + S_ne nᵀ) + S_ee  (W's three parts).
struct FaceSums {
  double nn = 0.0;
  Eigen::Vector3d ne = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ee = Eigen::Matrix3d::Zero();
};

// Constants of one face: plane n·x = h, disc radius a = √(R² − h²) (0 when the plane misses the
// ball), and W evaluated at s = a (the terms subtracted beyond the sphere).
struct FaceConstants {
  double h, radius, disc_radius;
  double cos_at_disc, sin_at_disc;  // c and σ at s = a
  double disc_distance;             // √(h² + a²): R, or h when the plane misses the ball
  double inside_nn, inside_ne, inside_ee;  // W_in(a) coefficients
  double sphere_scale;                     // R⁵/15
};

FaceConstants face_constants(double h, double radius) {
  FaceConstants k{};
  k.h = h;
  k.radius = radius;
  k.sphere_scale = radius * radius * radius * radius * radius / 15.0;
  if (h < radius) {
    const double a = std::sqrt((radius - h) * (radius + h));
    k.disc_radius = a;
    k.cos_at_disc = h / radius;
    k.sin_at_disc = a / radius;
    k.inside_nn = h * h * h * a * a / 10.0;
    k.inside_ne = h * h * a * a * a / 15.0;
    k.inside_ee = h * a * a * a * a / 20.0;
    k.disc_distance = radius;
  } else {
    k.disc_radius = 0.0;  // the whole face lies outside the ball: W(0) = 0
    k.cos_at_disc = 1.0;
    k.sin_at_disc = 0.0;
    k.disc_distance = h;
  }
  return k;
}

// Edge piece inside the ball: W_in κ/s² = (hκ/5)[h²/2 nnᵀ + h/3 (n yᵀ + y nᵀ) + ¼ y yᵀ], y linear
// in t, so the integral is exact from the midpoint and the length.
void add_inside_piece(const FaceConstants& k, const Eigen::Vector3d& y0, const Eigen::Vector3d& d,
                      double kappa, double t0, double t1, FaceSums& sums) {
  const double length = t1 - t0;
  const Eigen::Vector3d y_mid = y0 + 0.5 * (t0 + t1) * d;
  const double scale = k.h * kappa / 5.0 * length;
  sums.nn += scale * k.h * k.h / 2.0;
  sums.ne += (scale * k.h / 3.0) * y_mid;
  sums.ee += (scale / 4.0) * (y_mid * y_mid.transpose() + (length * length / 12.0) * d * d.transpose());
}

// Edge piece outside the ball (s ≥ a): W(s) − W(a) scaled by R⁵/5, plus W_in(a), times κ/s².
// e eᵀ = y yᵀ/s² and e = y/s, so the node loop needs no unit vector; the 6 distinct entries of
// the symmetric part are summed and expanded once per panel.
// W(s) − W(a) subtracts nearly equal terms where c is close to c_a. On a face beyond the ball
// (a = 0, c_a = 1) that is all of its part around the foot, and a thin cell ending on such a face
// around its foot — R = 20, a cell along a coordinate axis — lost 7 digits there (1.5e-7 relative
// against a quadrature of the prism ∩ ball, the cube faces' share summed over a whole turn). `factored` computes the
// differences without subtraction:
//   c_a − c = h (s² − a²)/(u_a u (u + u_a)),   σ − σ_a = h² (s² − a²)/(u_a u (s u_a + a u)),
// u = √(h² + s²), u_a = √(h² + a²), and 3 − (c_a² + c_a c + c²) = 2σ_a² + σ² + c_a (c_a − c).
// It costs 13% more per node, so faces that cut the ball (whose pieces near the circle are short
// and contribute little) keep the direct form: on the icosahedron clouds the two agree to 1e-11.
// The nodes are Eigen arrays of a compile-time length, so each step runs on two nodes per SSE2
// instruction (square roots and divisions included; a scalar loop over std::sqrt is not
// vectorized, because of errno): integration at R = 0.2 on the 1M icosahedron cloud, 5.9 µs per
// cell against 7.9 µs with the scalar loop, one thread, side by side.
template <bool factored, int node_count>
void add_outside_panel(const FaceConstants& k, const Eigen::Vector3d& y0, const Eigen::Vector3d& d,
                       double kappa, double t0, double t1, const GaussRule& rule, FaceSums& sums) {
  const double length = t1 - t0;
  const double ca = k.cos_at_disc, sa = k.sin_at_disc, ua = k.disc_distance;
  const double a = k.disc_radius, a2 = a * a, inv_ua = 1.0 / ua;
  const double h2 = k.h * k.h;
  using Nodes = Eigen::Array<double, node_count, 1>;
  const Nodes t = t0 + Eigen::Map<const Nodes>(rule.nodes.data()) * length;
  const Nodes y[3] = {y0[0] + t * d[0], y0[1] + t * d[1], y0[2] + t * d[2]};
  const Nodes s2 = y[0].square() + y[1].square() + y[2].square();
  const Nodes s = s2.sqrt();
  const Nodes u = (h2 + s2).sqrt();
  const Nodes inv_root_u = u.inverse();
  const Nodes inv_s2 = s2.inverse();
  const Nodes c = k.h * inv_root_u;
  const Nodes sigma = s * inv_root_u;
  Nodes alpha_nn, alpha_ne, alpha_ee;
  if constexpr (factored) {
    const Nodes beyond = (s2 - a2).max(0.0) * inv_root_u * inv_ua;  // (s² − a²)/(u_a u)
    const Nodes sum_u = u + ua, sum_su = s * ua + a * u;
    const Nodes shared = beyond / (sum_u * sum_su);  // one division for both denominators
    const Nodes ca_minus_c = k.h * shared * sum_su;
    const Nodes sigma_minus_sa = h2 * shared * sum_u;
    alpha_nn = k.sphere_scale * ca_minus_c * (ca * ca + ca * c + c * c) + k.inside_nn;
    alpha_ne = k.sphere_scale * sigma_minus_sa * (sigma * sigma + sigma * sa + sa * sa) + k.inside_ne;
    alpha_ee = k.sphere_scale * ca_minus_c * (2.0 * sa * sa + sigma * sigma + ca * ca_minus_c) + k.inside_ee;
  } else {
    const Nodes c3 = c * c * c;
    const double ca3 = ca * ca * ca;
    alpha_nn = k.sphere_scale * (ca3 - c3) + k.inside_nn;
    alpha_ne = k.sphere_scale * (sigma * sigma * sigma - sa * sa * sa) + k.inside_ne;
    alpha_ee = k.sphere_scale * (3.0 * (ca - c) + c3 - ca3) + k.inside_ee;
  }
  const Nodes w = Eigen::Map<const Nodes>(rule.weights.data()) * inv_s2;  // × length κ, once per panel
  const Nodes w_nn = w * alpha_nn;
  const Nodes w_ne = w * alpha_ne * (s * inv_s2);  // / s
  const Nodes w_ee = w * alpha_ee * inv_s2;
  const double nn = w_nn.sum();
  const Eigen::Vector3d ne((w_ne * y[0]).sum(), (w_ne * y[1]).sum(), (w_ne * y[2]).sum());
  const Nodes ee_x = w_ee * y[0], ee_y = w_ee * y[1];
  const double ee[6] = {(ee_x * y[0]).sum(), (ee_x * y[1]).sum(), (ee_x * y[2]).sum(),
                        (ee_y * y[1]).sum(), (ee_y * y[2]).sum(), (w_ee * y[2] * y[2]).sum()};
  const double scale = length * kappa;
  sums.nn += scale * nn;
  sums.ne += scale * ne;
  Eigen::Matrix3d ee_full;
  ee_full << ee[0], ee[1], ee[2], ee[1], ee[3], ee[4], ee[2], ee[4], ee[5];
  sums.ee += scale * ee_full;
}

template <bool factored>
void add_outside_panel(const FaceConstants& k, const Eigen::Vector3d& y0, const Eigen::Vector3d& d,
                       double kappa, double t0, double t1, int node_count, FaceSums& sums) {
  const GaussRule& rule = gauss_rule(node_count);
  switch (node_count) {
    case 2: return add_outside_panel<factored, 2>(k, y0, d, kappa, t0, t1, rule, sums);
    case 3: return add_outside_panel<factored, 3>(k, y0, d, kappa, t0, t1, rule, sums);
    case 4: return add_outside_panel<factored, 4>(k, y0, d, kappa, t0, t1, rule, sums);
    case 6: return add_outside_panel<factored, 6>(k, y0, d, kappa, t0, t1, rule, sums);
    default: return add_outside_panel<factored, 8>(k, y0, d, kappa, t0, t1, rule, sums);
  }
}

// Gauss–Legendre nodes for a panel of length `length` whose nearest complex singularity is at
// least `distance` away: the error decays like ρ^(−2n) with ρ the Bernstein ellipse parameter of
// x0 = 1 + 2·distance/length; these choices keep it below ~1e-12 of the panel's value (ratio
// 0.003: ρ ≈ 1333, ρ^−4 ≈ 3e-13; 0.02: ρ ≈ 200, ρ^−6 ≈ 2e-14; 0.1: ρ ≈ 42, ρ^−8 ≈ 1e-13). Short
// panels far from the foot — the ends of the long cells of surface samples — are the most common.
// The ratio is compared as products: the march is a chain of dependent steps, and a division
// there costs its latency on every panel.
int nodes_for(double length, double distance) {
  return length <= 0.003 * distance  ? 2
         : length <= 0.02 * distance ? 3
         : length <= 0.1 * distance  ? 4
         : length <= 0.35 * distance ? 6
                                     : 8;
}

// Splits an outside piece into panels graded away from t_near, the point of the piece closest to
// the foot: each panel is at most as long as its distance to the foot (≥ the distance to the
// integrand's complex singularities), so Gauss–Legendre converges geometrically on every panel.
void add_outside_piece(const FaceConstants& k, const Eigen::Vector3d& y0, const Eigen::Vector3d& d,
                       double kappa, double t0, double t1, FaceSums& sums) {
  const double d_norm = d.norm(), inverse_d_norm = 1.0 / d_norm;
  const double t_closest = std::clamp(-y0.dot(d) / d.squaredNorm(), t0, t1);
  const auto march = [&](double from, double to) {
    const double direction = to > from ? 1.0 : -1.0;
    double start = from;
    while ((to - start) * direction > 0.0) {
      const double s_start = std::max((y0 + start * d).norm(), 1e-3 * k.radius);
      const double step = s_start * inverse_d_norm;
      const double end = (to - start) * direction <= 1.5 * step ? to : start + direction * step;
      const double length = std::abs(end - start) * d_norm;
      const int node_count = nodes_for(length, s_start);
      if (k.disc_radius > 0.0)
        add_outside_panel<false>(k, y0, d, kappa, std::min(start, end), std::max(start, end), node_count, sums);
      else
        add_outside_panel<true>(k, y0, d, kappa, std::min(start, end), std::max(start, end), node_count, sums);
      start = end;
    }
  };
  march(t_closest, t1);
  march(t_closest, t0);
}

// The parameters 0 ≤ t ≤ 1 of the edge y0 + t d, in order, with where it crosses the circle
// |y| = a inside (0, 1) (numerically stable pair of roots), padded with 1s: four breaks, three
// pieces, empty ones of length 0. No circle when a² = 0.
std::array<double, 4> circle_breaks(const Eigen::Vector3d& y0, const Eigen::Vector3d& d, double disc_radius_squared) {
  std::array<double, 4> breaks{0.0, 1.0, 1.0, 1.0};
  int break_count = 1;
  if (disc_radius_squared > 0.0) {
    const double qa = d.squaredNorm(), qb = y0.dot(d), qc = y0.squaredNorm() - disc_radius_squared;
    const double discriminant = qb * qb - qa * qc;
    if (discriminant > 0.0) {
      const double root = std::sqrt(discriminant);
      const double q = -(qb + std::copysign(root, qb));
      double r1 = q / qa, r2 = q != 0.0 ? qc / q : r1;
      if (r1 > r2) std::swap(r1, r2);
      if (r1 > 0.0 && r1 < 1.0) breaks[break_count++] = r1;
      if (r2 > 0.0 && r2 < 1.0) breaks[break_count++] = r2;
    }
  }
  return breaks;
}

// Whether the piece [t0, t1] of the edge y0 + t d (between its circle_breaks) lies in the disc
// |y|² ≤ a². Its midpoint decides, except on an edge that does not cross the circle: there the
// midpoint can be where the edge touches the circle (bisectors that meet symmetrically, as around
// the corners of a tetrahedron with R = 1, leave edges tangent to a face's circle), and rounding
// then put the whole edge inside the disc, V off by 1%; the end farther from the circle decides.
bool piece_inside_disc(const Eigen::Vector3d& y0, const Eigen::Vector3d& d, double disc_radius_squared, double t0, double t1) {
  if (t0 == 0.0 && t1 == 1.0) {
    const double from_circle = y0.squaredNorm() - disc_radius_squared;
    const double to_circle = (y0 + d).squaredNorm() - disc_radius_squared;
    return (std::abs(from_circle) >= std::abs(to_circle) ? from_circle : to_circle) <= 0.0;
  }
  return (y0 + 0.5 * (t0 + t1) * d).squaredNorm() <= disc_radius_squared;
}

void add_edge(const FaceConstants& k, const Eigen::Vector3d& normal, const Eigen::Vector3d& from,
              const Eigen::Vector3d& to, FaceSums& sums) {
  const double kappa = normal.dot(from.cross(to));  // dθ/dt · s²
  if (kappa == 0.0) return;                          // edge line through the foot point
  const Eigen::Vector3d y0 = from - k.h * normal;
  const Eigen::Vector3d d = to - from;
  const std::array<double, 4> breaks = circle_breaks(y0, d, k.disc_radius * k.disc_radius);
  for (int i = 0; i + 1 < 4; ++i) {
    const double t0 = breaks[i], t1 = breaks[i + 1];
    if (t1 <= t0) continue;
    if (k.disc_radius > 0.0 && piece_inside_disc(y0, d, k.disc_radius * k.disc_radius, t0, t1))
      add_inside_piece(k, y0, d, kappa, t0, t1, sums);
    else
      add_outside_piece(k, y0, d, kappa, t0, t1, sums);
  }
}

// The face-by-face quadrature above, summed over the cell.
Covariance quadrature_moment(const ConvexCell& cell, double radius) {
  Covariance total = Covariance::Zero();
  for (const CellFace& face : cell.faces()) {
    if (face.offset <= 0.0) continue;  // the site lies on this face: its cone has no volume
    const FaceConstants constants = face_constants(face.offset, radius);
    FaceSums sums;
    const std::span<const std::uint32_t> loop = cell.loop(face);
    const std::vector<Eigen::Vector3d>& vertices = cell.vertices();
    for (std::size_t i = 0; i < loop.size(); ++i)
      add_edge(constants, face.normal, vertices[loop[i]], vertices[loop[i + 1 == loop.size() ? 0 : i + 1]], sums);
    const Eigen::Vector3d& n = face.normal;
    total += sums.nn * (n * n.transpose()) + n * sums.ne.transpose() + sums.ne * n.transpose() + sums.ee;
  }
  return 0.5 * (total + total.transpose());
}

// One end of a disc sector: its point y in the face's plane (from the foot), s = |y| and
// u = √(h² + s²), the distance from the site.
struct SectorEnd {
  Eigen::Vector3d y;
  double s, u;
};

// A product of complex numbers whose argument is a sum of angles: one atan2 per face instead of
// one per edge piece. Each factor's argument is half a fan triangle's angle (in (−π/2, π/2)), and
// every sum taken here is known to lie in [0, π): a result below −π/2 is that sum past ±π.
class AngleSum {
 public:
  void add(double real, double imaginary) {
    const double next_real = real_ * real - imaginary_ * imaginary;
    imaginary_ = real_ * imaginary + imaginary_ * real;
    real_ = next_real;
    const double size = std::abs(real_) + std::abs(imaginary_);
    if (size > 1e150 || (size < 1e-150 && size > 0.0)) {  // keep the product in range (rare)
      real_ /= size;
      imaginary_ /= size;
    }
  }
  [[nodiscard]] double sum() const {
    const double angle = std::atan2(imaginary_, real_);
    return angle < -0.5 * M_PI ? angle + 2.0 * M_PI : angle;
  }

 private:
  double real_ = 1.0, imaginary_ = 0.0;
};

// The closed form (docs/method.md, "Exact integration"): the cone over each face, cut by the
// sphere, is the face's part in the disc (polynomial moments: fan triangles and disc sectors) plus
// R⁵/5 ∫ ωωᵀ dω over the directions Ω_out where the cell reaches beyond R. On the sphere,
// ∫_A ωωᵀ dω = |A|/3 I − ⅙ ∮_∂A (m ωᵀ + ω mᵀ) ds (ωωᵀ − I/3 is a degree-2 harmonic), and ∂Ω_out
// is only where the faces cross the sphere, the circles s = a: along a cell edge beyond the ball
// the two faces' parts meet and cancel. |Ω_out| is summed face by face from the fan triangles
// beyond the disc (Van Oosterom–Strackee) minus their sectors. `cancellation` receives the size
// of the arc terms over the size of the result: the digits lost when they cancel.
Covariance closed_form_moment(const ConvexCell& cell, double radius, double& cancellation) {
  const double R = radius, R5 = R * R * R * R * R;
  const std::vector<Eigen::Vector3d>& vertices = cell.vertices();
  Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
  double outside_solid_angle = 0.0, arc_size = 0.0;
  for (const CellFace& face : cell.faces()) {
    const double h = face.offset;
    if (h <= 0.0) continue;  // the site lies on this face: its cone has no volume
    const Eigen::Vector3d& n = face.normal;
    const std::span<const std::uint32_t> loop = cell.loop(face);
    const std::size_t size = loop.size();
    // Half the solid angle of the fan triangles (foot, A, B) beyond the disc: tan(Ω/2) = N/D.
    AngleSum fan;
    if (h >= R) {  // the whole face is beyond the ball: only its solid angle counts
      for (std::size_t i = 0; i < size; ++i) {
        const Eigen::Vector3d& A = vertices[loop[i]];
        const Eigen::Vector3d& B = vertices[loop[i + 1 == size ? 0 : i + 1]];
        const double length_a = A.norm(), length_b = B.norm();
        fan.add(h * (length_a * length_b + A.dot(B) + h * (length_a + length_b)), h * n.dot(A.cross(B)));
      }
      outside_solid_angle += 2.0 * fan.sum();
      continue;
    }
    const double h2 = h * h, a2 = (R - h) * (R + h), a = std::sqrt(a2);
    AngleSum sectors;                                   // half the disc sectors' angle
    Eigen::Vector3d e_sum = Eigen::Vector3d::Zero();    // ∫ e dθ over the sectors
    Eigen::Matrix3d ee_ends = Eigen::Matrix3d::Zero();  // ∫ eeᵀ dθ less its (Δθ/2)(I − nnᵀ)
    FaceSums inside;
    const FaceConstants constants = face_constants(h, radius);
    // ∫ e dθ = n × (e₀ − e₁) and ∫ eeᵀ dθ = (Δθ/2)(I − nnᵀ) − ¼[e tᵀ + t eᵀ] from e₀ to e₁
    // (t = n × e) depend only on the sectors' ends: added with weight +1 at a start, −1 at an end.
    // A vertex beyond the disc ends one sector and starts the next, so its weights cancel and it is
    // skipped; what remains are the circle crossings (and the ends of edges skipped below).
    const auto add_end = [&](const SectorEnd& end, double weight) {
      const Eigen::Vector3d e = end.y / end.s, t = n.cross(e);
      e_sum += weight * t;
      ee_ends += (0.25 * weight) * (e * t.transpose() + t * e.transpose());
    };
    const auto vertex_end = [&](const Eigen::Vector3d& vertex) {
      const Eigen::Vector3d y = vertex - h * n;
      return SectorEnd{y, y.norm(), vertex.norm()};
    };
    const auto crossing_end = [&](const Eigen::Vector3d& y) {
      const double s = y.norm();
      return SectorEnd{y, s, std::sqrt(h2 + s * s)};
    };
    const SectorEnd first_vertex = vertex_end(vertices[loop[0]]);
    SectorEnd from_vertex = first_vertex;
    double first_weight = 0.0, from_weight = 0.0;  // the ends' weights still owed at loop[0], loop[i]
    for (std::size_t i = 0; i < size; ++i) {
      const bool last = i + 1 == size;
      const Eigen::Vector3d& from = vertices[loop[i]];
      const Eigen::Vector3d& to = vertices[loop[last ? 0 : i + 1]];
      const SectorEnd to_vertex = last ? first_vertex : vertex_end(to);
      double to_weight = 0.0;
      const double kappa = n.dot(from.cross(to));  // dθ/dt · s²
      if (kappa != 0.0) {                          // else the edge line runs through the foot point
        const Eigen::Vector3d y0 = from - h * n, d = to - from;
        const std::array<double, 4> breaks = circle_breaks(y0, d, a2);
        for (int k = 0; k + 1 < 4; ++k) {
          const double t0 = breaks[k], t1 = breaks[k + 1];
          if (t1 <= t0) continue;
          if (piece_inside_disc(y0, d, a2, t0, t1)) {
            add_inside_piece(constants, y0, d, kappa, t0, t1, inside);
            continue;
          }
          const SectorEnd start = t0 == 0.0 ? from_vertex : crossing_end(y0 + t0 * d);
          const SectorEnd end = t1 == 1.0 ? to_vertex : crossing_end(y0 + t1 * d);  // s ≥ a > 0
          const double twice_area = (t1 - t0) * kappa, dot = start.y.dot(end.y);
          sectors.add(start.s * end.s + dot, twice_area);
          fan.add(h * (start.u * end.u + h2 + dot + h * (start.u + end.u)), h * twice_area);
          if (t0 == 0.0)
            from_weight += 1.0;
          else
            add_end(start, 1.0);
          if (t1 == 1.0)
            to_weight -= 1.0;
          else
            add_end(end, -1.0);
        }
      }
      if (i == 0)
        first_weight = from_weight;
      else if (from_weight != 0.0)
        add_end(from_vertex, from_weight);
      from_vertex = to_vertex;
      from_weight = to_weight;
    }
    if (first_weight + from_weight != 0.0) add_end(first_vertex, first_weight + from_weight);
    const double sector_angle = 2.0 * sectors.sum();
    outside_solid_angle += 2.0 * fan.sum() - (1.0 - h / R) * sector_angle;
    const Eigen::Matrix3d nn = n * n.transpose();
    const Eigen::Matrix3d ee = ee_ends + (0.5 * sector_angle) * (Eigen::Matrix3d::Identity() - nn);
    const Eigen::Matrix3d ne = n * e_sum.transpose() + e_sum * n.transpose();
    // The sectors: W_in(a) over their angles. The arcs: m = (a n − h e)/R, ω = (h n + a e)/R,
    // ds = (a/R) dθ on the unit sphere.
    const Eigen::Matrix3d sector_part =
        (h / 5.0) * ((h2 * a2 / 2.0) * sector_angle * nn + (h * a2 * a / 3.0) * ne + (a2 * a2 / 4.0) * ee);
    const Eigen::Matrix3d arc_part =
        (R5 / 30.0) * (a / (R * R * R)) * ((2.0 * a * h * sector_angle) * nn + (a2 - h2) * ne - (2.0 * h * a) * ee);
    arc_size += arc_part.cwiseAbs().maxCoeff();
    total += inside.nn * nn + n * inside.ne.transpose() + inside.ne * n.transpose() + inside.ee + sector_part - arc_part;
  }
  total += (R5 / 15.0 * outside_solid_angle) * Eigen::Matrix3d::Identity();
  // A result that is not finite (no input here gives one) counts as cancelled: the quadrature decides.
  const double result_size = total.cwiseAbs().maxCoeff();
  cancellation = !std::isfinite(result_size) || !std::isfinite(arc_size) ? std::numeric_limits<double>::infinity()
                 : result_size > 0.0                                     ? arc_size / result_size
                                                                         : 0.0;
  return 0.5 * (total + total.transpose());
}

}  // namespace

// The closed form is exact up to rounding, but at a large R a needle-shaped cell's caps beyond
// the ball are small regions described by their long boundaries, and the arc terms cancel: the
// digits lost grow like R over the cell's width (icosahedron, 1M points: arc terms up to 413
// times the result at R = 0.2, 4,000 typical at R = 20, where the closed form was off by up to
// 8e-8). A cell with a face nearer than R/kClosedFormReach to its site, or whose arc terms exceed
// kClosedFormCancellation times the result, takes the graded quadrature (≈1e-11 there). Below
// 100 the closed form stays within 4e-12 of itself in long double (100k cells at R = 0.2, where
// the quadrature is off by up to 1.2e-10); at R = 0.2 it sends 2.6% of the 1M cloud's cells to
// the quadrature.
constexpr double kClosedFormReach = 5000.0;
constexpr double kClosedFormCancellation = 100.0;

Covariance cell_second_moment(const ConvexCell& cell, double radius) {
  double nearest_face = radius;
  for (const CellFace& face : cell.faces())
    if (face.offset > 0.0) nearest_face = std::min(nearest_face, face.offset);
  if (radius <= kClosedFormReach * nearest_face) {
    double cancellation = 0.0;
    const Covariance moment = closed_form_moment(cell, radius, cancellation);
    if (cancellation <= kClosedFormCancellation) return moment;
  }
  return quadrature_moment(cell, radius);
}

}  // namespace vcm
