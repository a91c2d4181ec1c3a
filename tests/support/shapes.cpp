// tests/support/shapes.cpp — see shapes.h.
#include "support/shapes.h"

namespace vcm::testing {

Points sphere_points(int count, double radius, unsigned seed, const Eigen::Vector3d& center) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d direction(normal(generator), normal(generator), normal(generator));
    points.row(i) = (center + radius * direction.normalized()).transpose();
  }
  return points;
}

Points cube_volume_points(int count, double half, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-half, half);
  Points points(count, 3);
  for (int i = 0; i < count; ++i)
    points.row(i) << uniform(generator), uniform(generator), uniform(generator);
  return points;
}

Points integer_grid(int nx, int ny, int nz, double shift) {
  Points points(static_cast<Eigen::Index>(nx) * ny * nz, 3);
  Eigen::Index row = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) points.row(row++) << shift + i, shift + j, shift + k;
  return points;
}

Points cube_surface_points(int count, double half, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-half, half);
  std::uniform_int_distribution<int> face(0, 5);
  Points points(count, 3);
  for (int i = 0; i < count; ++i) {
    const int f = face(generator);
    Eigen::Vector3d point(uniform(generator), uniform(generator), uniform(generator));
    point[f / 2] = (f % 2 == 0) ? half : -half;
    points.row(i) = point.transpose();
  }
  return points;
}

Points planar_grid(int side, double spacing) {
  Points points(side * side, 3);
  const int half = side / 2;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) points.row(i * side + j) << (i - half) * spacing, (j - half) * spacing, 0.0;
  return points;
}

}  // namespace vcm::testing
