// examples/estimate_normals.cpp — the library without the CLI: read a cloud, run the whole
// pipeline of `vcm estimate` in one call (vcm::estimate, include/vcm/pipeline/estimate.h) and
// print the radii it derived and the first estimates. The same values as the CLI's, bit for bit.
//   build/example_estimate_normals examples/data/fandisk.xyz
#include <vcm/vcm.h>

#include <algorithm>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CLOUD\n", argv[0]);
    return 1;
  }
  try {
    const vcm::PointCloud cloud = vcm::read_point_cloud(argv[1]);
    const vcm::Estimates estimates = vcm::estimate(cloud.positions, {.threads = 0});
    std::printf("R = %g (%s), r = %g (%s)\n", estimates.offset_radius, estimates.offset_radius_origin.c_str(),
                estimates.convolution_radius, estimates.convolution_radius_origin.c_str());
    for (Eigen::Index i = 0; i < std::min<Eigen::Index>(5, cloud.positions.rows()); ++i)
      std::printf("point %lld: normal (%.4f, %.4f, %.4f), k1 %.3f, k2 %.3f, edge %d\n", static_cast<long long>(i),
                  estimates.normals(i, 0), estimates.normals(i, 1), estimates.normals(i, 2),
                  estimates.principal_curvatures(i, 0), estimates.principal_curvatures(i, 1), estimates.edge[i]);
    std::printf("%lld edge, %lld corner points of %lld\n", static_cast<long long>(estimates.edge.sum()),
                static_cast<long long>(estimates.corner.sum()), static_cast<long long>(cloud.positions.rows()));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 2;
  }
  return 0;
}
