// bench/make_icosahedron_cloud.cpp — writes vcm::sample_icosahedron(count, seed, noise) to a binary
// little-endian PLY file (one "vertex" element with double x y z), the input of
// bench/bench_estimate_1m.sh.
//
//   make_icosahedron_cloud OUT.ply [--count 1000000] [--seed 1] [--noise 0]
//
// The PLY is written here, byte by byte, rather than by the library's writer, so that the
// benchmark input does not depend on the code it measures.
#include "vcm/sample/sample_icosahedron.h"

#include <CLI/CLI.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

/// The 8 bytes of `value` in little-endian order, whatever the host's order.
std::array<char, 8> little_endian_bytes(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  std::array<char, 8> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((bits >> (8 * i)) & 0xffu);
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Write points sampled on the unit icosahedron to a binary little-endian PLY (x y z double)"};
  std::string output_path;
  std::size_t point_count = 1000000;
  unsigned seed = 1;
  double noise = 0.0;
  app.add_option("output", output_path, "PLY file to write")->required();
  app.add_option("--count", point_count, "number of points")->capture_default_str();
  app.add_option("--seed", seed, "seed of sample_icosahedron")->capture_default_str();
  app.add_option("--noise", noise, "radius of the ball noise (§7.3.1)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const vcm::Points points = vcm::sample_icosahedron(point_count, seed, noise);

  std::ofstream file(output_path, std::ios::binary);
  if (!file) {
    std::fprintf(stderr, "make_icosahedron_cloud: cannot open '%s' for writing\n", output_path.c_str());
    return 3;
  }
  file << "ply\nformat binary_little_endian 1.0\n"
       << "comment vcm::sample_icosahedron count " << point_count << " seed " << seed << " noise "
       << noise << "\nelement vertex " << point_count
       << "\nproperty double x\nproperty double y\nproperty double z\n"
       << "end_header\n";
  std::vector<char> body;
  body.reserve(points.size() * 8);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (Eigen::Index axis = 0; axis < 3; ++axis) {
      const std::array<char, 8> bytes = little_endian_bytes(points(i, axis));
      body.insert(body.end(), bytes.begin(), bytes.end());
    }
  file.write(body.data(), static_cast<std::streamsize>(body.size()));
  file.close();
  if (!file) {
    std::fprintf(stderr, "make_icosahedron_cloud: writing '%s' failed\n", output_path.c_str());
    return 3;
  }
  std::printf("%s: %zu points (seed %u, noise %g)\n", output_path.c_str(), point_count, seed, noise);
  return 0;
}
