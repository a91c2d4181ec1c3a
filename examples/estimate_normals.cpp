// examples/estimate_normals.cpp — the library without the CLI: read a cloud, compute V(p) (eq. 2.1),
// convolve it (eq. 2.2), diagonalise (§7.2) and print the first normals.
//   build/example_estimate_normals examples/data/kitten.xyz
#include "vcm/covariance/convolve.h"
#include "vcm/covariance/voronoi_covariance.h"
#include "vcm/estimate/analyze.h"
#include "vcm/estimate/default_radii.h"
#include "vcm/io/read_point_cloud.h"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CLOUD\n", argv[0]);
    return 1;
  }
  try {
    const vcm::PointCloud cloud = vcm::read_point_cloud(argv[1]);
    const vcm::SuggestedRadii radii = vcm::suggest_radii(cloud.positions);
    const vcm::CovarianceList vcm_per_point = vcm::compute_vcm(cloud.positions, radii.offset_radius);
    const vcm::CovarianceList convolved = vcm::convolve(cloud.positions, vcm_per_point, radii.convolution_radius);
    const vcm::Analysis analysis = vcm::analyze(cloud.positions, convolved);
    std::printf("R = %g, r = %g\n", radii.offset_radius, radii.convolution_radius);
    for (Eigen::Index i = 0; i < std::min<Eigen::Index>(5, cloud.positions.rows()); ++i)
      std::printf("point %lld: normal (%.4f, %.4f, %.4f), edge score %.4f\n", static_cast<long long>(i),
                  analysis.normals(i, 0), analysis.normals(i, 1), analysis.normals(i, 2), analysis.edge_scores[i]);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 2;
  }
  return 0;
}
