// src/sample/sample_icosahedron.cpp — uniform-by-area samples of the unit icosahedron, with the
// ball noise of the paper's §7.3.1.
#include "vcm/sample/sample_icosahedron.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

using Triangle = std::array<Eigen::Vector3d, 3>;

/// The 12 vertices (0, ±1, ±φ) and their cyclic permutations, scaled to the unit sphere.
std::array<Eigen::Vector3d, 12> icosahedron_vertices() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const double scale = 1.0 / std::sqrt(1.0 + phi * phi);
  std::array<Eigen::Vector3d, 12> vertices;
  std::size_t next = 0;
  for (const double one : {-1.0, 1.0}) {
    for (const double golden : {-phi, phi}) {
      vertices[next++] = scale * Eigen::Vector3d(0.0, one, golden);
      vertices[next++] = scale * Eigen::Vector3d(one, golden, 0.0);
      vertices[next++] = scale * Eigen::Vector3d(golden, 0.0, one);
    }
  }
  return vertices;
}

/// The 20 faces: the vertex triples whose three sides all have the edge length (the shortest
/// distance between two vertices; the next one is larger by a factor φ, so a loose tolerance is safe).
std::array<Triangle, 20> icosahedron_faces() {
  const std::array<Eigen::Vector3d, 12> vertices = icosahedron_vertices();
  double shortest = (vertices[0] - vertices[1]).norm();
  for (std::size_t a = 0; a < 12; ++a)
    for (std::size_t b = a + 1; b < 12; ++b)
      shortest = std::min(shortest, (vertices[a] - vertices[b]).norm());
  const auto adjacent = [&](std::size_t a, std::size_t b) {
    return std::abs((vertices[a] - vertices[b]).norm() - shortest) < 1e-9;
  };
  std::array<Triangle, 20> faces;
  std::size_t face_count = 0;
  for (std::size_t a = 0; a < 12; ++a)
    for (std::size_t b = a + 1; b < 12; ++b)
      for (std::size_t c = b + 1; c < 12; ++c)
        if (adjacent(a, b) && adjacent(b, c) && adjacent(a, c)) {
          if (face_count == faces.size())
            throw std::logic_error("sample_icosahedron: more than 20 faces");
          faces[face_count++] = {vertices[a], vertices[b], vertices[c]};
        }
  if (face_count != faces.size()) throw std::logic_error("sample_icosahedron: fewer than 20 faces");
  return faces;
}

}  // namespace

Points sample_icosahedron(std::size_t count, unsigned seed, double noise) {
  if (!(noise >= 0.0) || !std::isfinite(noise))
    throw std::invalid_argument("noise must be a finite number >= 0, got " + std::to_string(noise));
  static const std::array<Triangle, 20> faces = icosahedron_faces();

  std::mt19937_64 generator(seed);
  // The faces are congruent, so uniform by area = a uniform face, then uniform inside it.
  std::uniform_int_distribution<std::size_t> face_index(0, faces.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> symmetric(-1.0, 1.0);

  Points points(static_cast<Eigen::Index>(count), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Triangle& face = faces[face_index(generator)];
    double u = unit(generator);
    double v = unit(generator);
    if (u + v > 1.0) {  // fold the upper half of the unit square onto the lower one
      u = 1.0 - u;
      v = 1.0 - v;
    }
    Eigen::Vector3d point = face[0] + u * (face[1] - face[0]) + v * (face[2] - face[0]);
    if (noise > 0.0) {
      // §7.3.1: a vector uniform in the ball of radius `noise`, by rejection from the cube.
      Eigen::Vector3d offset;
      do {
        offset = {symmetric(generator), symmetric(generator), symmetric(generator)};
      } while (offset.squaredNorm() > 1.0);
      point += noise * offset;
    }
    points.row(i) = point.transpose();
  }
  return points;
}

}  // namespace vcm
