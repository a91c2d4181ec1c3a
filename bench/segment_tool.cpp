// bench/segment_tool.cpp — the segmentation stages (include/vcm/segment/) on files, for the
// scripts that check them against other programs and against ground truth:
//
//   segment_tool cluster GRAPH DENSITY TAU LABELS
//       ToMATo (persistence_clustering) of the function in DENSITY (one value per line) on the
//       graph in GRAPH ("V E" then E lines "i j"; lengths unused), τ = TAU (or "auto"), ties
//       by vertex index; writes one label per line to LABELS and "K tau" on stdout.
//   segment_tool rips CLOUD MU COLUMN GRAPH DENSITY [CAP]
//       The Rips graph of parameter MU on the cloud (any format of read_point_cloud) and its
//       column COLUMN (e.g. geodesic_distance from `vcm segment`), capped at CAP if given
//       (min(COLUMN, CAP): what segment() clusters with SegmentOptions::distance_cap), ties broken as
//       segment() breaks them (by position) and turned into tiny strict decrements, so that
//       any program sees the same strict order; writes GRAPH and DENSITY in the formats above.
//   segment_tool patches MESH ANGLE CLOUD LABELS
//       Ground-truth smooth patches: mesh_patches(mesh, ANGLE) carried to each point of the
//       cloud (the triangle nearest to it); writes "patch border_distance" per line.
#include "vcm/io/read_point_cloud.h"
#include "vcm/sample/read_triangle_mesh.h"
#include "vcm/segment/mesh_patches.h"
#include "vcm/segment/neighborhood_graph.h"
#include "vcm/segment/persistence_clustering.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace vcm;

NeighborhoodGraph read_graph(const std::string& path) {
  std::ifstream file(path);
  long long vertices = 0, edges = 0;
  if (!(file >> vertices >> edges)) throw std::runtime_error(path + ": expected 'V E'");
  Eigen::MatrixX2i list(edges, 2);
  for (long long e = 0; e < edges; ++e)
    if (!(file >> list(e, 0) >> list(e, 1))) throw std::runtime_error(path + ": truncated edge list");
  return graph_from_edges(static_cast<std::int32_t>(vertices), list, Eigen::VectorXd::Ones(edges));
}

Eigen::VectorXd read_values(const std::string& path) {
  std::ifstream file(path);
  std::vector<double> values;
  for (std::string token; file >> token;) values.push_back(std::stod(token));
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

int cluster(const std::string& graph_path, const std::string& density_path, const std::string& tau, const std::string& labels_path) {
  const NeighborhoodGraph graph = read_graph(graph_path);
  const Eigen::VectorXd density = read_values(density_path);
  PersistenceClusteringOptions options;
  if (tau != "auto") options.persistence_threshold = std::stod(tau);
  const PersistenceClustering result = persistence_clustering(graph, density, decreasing_order(density), options);
  std::ofstream out(labels_path);
  for (Eigen::Index v = 0; v < result.labels.size(); ++v) out << result.labels[v] << '\n';
  std::printf("%d %.17g\n", result.cluster_count, result.persistence_threshold);
  return 0;
}

int rips(const std::string& cloud_path, double mu, const std::string& column, const std::string& graph_path,
         const std::string& density_path, double cap) {
  const PointCloud cloud = read_point_cloud(cloud_path);
  Eigen::Index index = -1;
  for (std::size_t c = 0; c < cloud.extra_names.size(); ++c)
    if (cloud.extra_names[c] == column) index = static_cast<Eigen::Index>(c);
  if (index < 0) throw std::runtime_error(cloud_path + ": no column '" + column + "'");
  const Eigen::VectorXd g = cloud.extra_values.col(index).cwiseMin(cap);
  const NeighborhoodGraph graph = rips_graph(cloud.positions, mu);
  // Strict values in the order of decreasing_order(g, &positions): within a run of equal values x
  // followed by y < x, the k-th gets x − k (x − y) / (2 n); the last run steps by 1e-9.
  const std::vector<std::int32_t> order = decreasing_order(g, &cloud.positions);
  Eigen::VectorXd strict = g;
  for (std::size_t start = 0; start < order.size();) {
    std::size_t end = start;
    while (end < order.size() && g[order[end]] == g[order[start]]) ++end;
    const double x = g[order[start]];
    if (!std::isfinite(x)) throw std::runtime_error("infinite values: a component without features");
    const double step = end < order.size() ? (x - g[order[end]]) / (2.0 * static_cast<double>(end - start)) : 1e-9;
    for (std::size_t k = start; k < end; ++k) strict[order[k]] = x - static_cast<double>(k - start) * step;
    start = end;
  }
  std::ofstream out(graph_path);
  out << graph.vertex_count() << ' ' << graph.half_edge_count() / 2 << '\n';
  for (std::int32_t v = 0; v < graph.vertex_count(); ++v)
    for (std::int64_t e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e)
      if (v < graph.neighbors[e]) out << v << ' ' << graph.neighbors[e] << '\n';
  std::ofstream values(density_path);
  values.precision(17);
  for (Eigen::Index v = 0; v < strict.size(); ++v) values << strict[v] << '\n';
  std::printf("%d vertices, %lld edges\n", graph.vertex_count(), static_cast<long long>(graph.half_edge_count() / 2));
  return 0;
}

int patches(const std::string& mesh_path, double angle, const std::string& cloud_path, const std::string& out_path) {
  const TriangleMesh mesh = read_triangle_mesh(mesh_path);
  const PointCloud cloud = read_point_cloud(cloud_path);
  const PointPatches result = point_patches(mesh, mesh_patches(mesh, angle), cloud.positions);
  std::ofstream out(out_path);
  out.precision(17);
  for (Eigen::Index i = 0; i < result.patches.size(); ++i) out << result.patches[i] << ' ' << result.border_distances[i] << '\n';
  std::printf("%d patches\n", result.patches.size() ? result.patches.maxCoeff() + 1 : 0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() == 5 && args[0] == "cluster") return cluster(args[1], args[2], args[3], args[4]);
    if ((args.size() == 6 || args.size() == 7) && args[0] == "rips")
      return rips(args[1], std::stod(args[2]), args[3], args[4], args[5],
                  args.size() == 7 ? std::stod(args[6]) : std::numeric_limits<double>::infinity());
    if (args.size() == 5 && args[0] == "patches") return patches(args[1], std::stod(args[2]), args[3], args[4]);
    std::fprintf(stderr, "usage: segment_tool cluster GRAPH DENSITY TAU|auto LABELS\n"
                         "       segment_tool rips CLOUD MU COLUMN GRAPH DENSITY\n"
                         "       segment_tool patches MESH ANGLE CLOUD LABELS\n");
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "segment_tool: %s\n", error.what());
    return 2;
  }
}
