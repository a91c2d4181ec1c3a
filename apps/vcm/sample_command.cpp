// apps/vcm/sample_command.cpp — shape name or mesh file → seeded sample with ground truth →
// one output row per point (columns in docs/ground_truth.md), plus the dense sharp-edge set.
#include "sample_command.h"

#include "output_paths.h"

#include "vcm/errors.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/sample/sample_mesh.h"
#include "vcm/sample/sample_shapes.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace vcm::cli {
namespace {

struct SampleSettings {
  std::string shape, output, features;
  std::string noise_model = "ball";  // --noise-model, turned into options.noise_model
  std::size_t count = 0;
  SampleOptions options;
  bool band = false;
  double feature_spacing = 0.0;  // 0 = derive
  bool ascii = false;
};

bool is_mesh_path(const std::string& shape) {
  const std::string extension = lower_extension(shape);
  return extension == ".off" || extension == ".ply" || extension == ".stl";
}

std::string known_shapes() {
  std::string list;
  for (const std::string& name : shape_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

/// The ground-truth columns, in the order of docs/ground_truth.md.
void write_ground_truth(const std::string& path, const GroundTruthSample& sample, bool ascii) {
  std::vector<OutputColumn> columns;
  for (const char* name : {"x", "y", "z", "true_nx", "true_ny", "true_nz", "true_k1", "true_k2",
                           "true_d1x", "true_d1y", "true_d1z", "true_d2x", "true_d2y", "true_d2z",
                           "feature_distance", "true_ex", "true_ey", "true_ez", "boundary_distance"})
    columns.push_back({name});
  columns.push_back({"band", true});
  Eigen::MatrixXd table(sample.positions.rows(), static_cast<Eigen::Index>(columns.size()));
  table.leftCols(3) = sample.positions;
  table.middleCols(3, 3) = sample.normals;
  table.middleCols(6, 2) = sample.curvatures;
  table.middleCols(8, 3) = sample.first_directions;
  table.middleCols(11, 3) = sample.second_directions;
  table.col(14) = sample.feature_distances;
  table.middleCols(15, 3) = sample.feature_directions;
  table.col(18) = sample.boundary_distances;
  table.col(19) = sample.in_band.cast<double>();
  write_point_cloud(path, columns, table, {.ascii = ascii});
}

int run_sample(SampleSettings settings, bool angle_given, bool radius_given, bool torus_given,
               bool feature_angle_given, bool band_options_given) {
  check_cloud_output_path("--output", settings.output);
  if (!settings.features.empty()) check_cloud_output_path("--features", settings.features);
  const bool mesh = is_mesh_path(settings.shape);
  const std::optional<Shape> shape = mesh ? std::nullopt : shape_from_name(settings.shape);
  if (!mesh && !shape)
    throw std::invalid_argument("unknown shape '" + settings.shape + "' (known: " + known_shapes() +
                                ", or a mesh file .off .ply .stl)");
  const auto refuse = [&](bool given, const char* option, bool applies, const char* to) {
    if (given && !applies) throw std::invalid_argument(std::string(option) + " applies to " + to + " only");
  };
  refuse(angle_given, "--angle", shape == Shape::FoldedRectangle, "folded-rectangle");
  refuse(radius_given, "--radius", shape == Shape::Sphere, "sphere");
  refuse(torus_given, "--major-radius/--minor-radius", shape == Shape::Torus, "torus");
  refuse(feature_angle_given, "--feature-angle", mesh, "mesh files");
  refuse(settings.band, "--diagonal-band",
         shape == Shape::FoldedRectangle || shape == Shape::SinCosSurface || shape == Shape::ExpSurface ||
             shape == Shape::CylinderPlanes,
         "folded-rectangle, sincos, exp and cylinder-planes");
  if (band_options_given && !settings.band)
    throw std::invalid_argument("--band-count/--band-width need --diagonal-band");
  if (!settings.band) settings.options.band_count = 0;
  settings.options.noise_model = settings.noise_model == "gaussian" ? NoiseModel::Gaussian : NoiseModel::Ball;

  const GroundTruthSample sample = mesh ? sample_mesh(read_triangle_mesh(settings.shape), settings.count, settings.options)
                                        : sample_shape(*shape, settings.count, settings.options);
  write_ground_truth(settings.output, sample, settings.ascii);
  std::fprintf(stderr, "[vcm] wrote %lld points of %s (noise %g %s, seed %u%s) to %s\n",
               static_cast<long long>(sample.positions.rows()), settings.shape.c_str(), settings.options.noise,
               settings.noise_model.c_str(), settings.options.seed,
               settings.band ? (", with " + std::to_string(settings.options.band_count) + " band points").c_str() : "",
               settings.output.c_str());

  if (!settings.features.empty()) {
    double spacing = settings.feature_spacing;
    if (spacing <= 0.0) {
      const Eigen::RowVector3d low = sample.surface_points.colwise().minCoeff();
      const Eigen::RowVector3d high = sample.surface_points.colwise().maxCoeff();
      spacing = sample.surface_points.rows() > 0 ? (high - low).norm() / 2000.0 : 1.0;
      if (!(spacing > 0.0)) spacing = 1e-3;
      std::fprintf(stderr, "[vcm] feature spacing = %.6g (derived: bounding-box diagonal / 2000)\n", spacing);
    }
    const FeatureSampling features = sample_sharp_edges(sample.sharp_edges, spacing);
    Eigen::MatrixXd table(features.positions.rows(), 6);
    table << features.positions, features.directions;
    write_point_cloud(settings.features, {{"x"}, {"y"}, {"z"}, {"ex"}, {"ey"}, {"ez"}}, table,
                      {.ascii = settings.ascii});
    std::fprintf(stderr, "[vcm] wrote %lld feature points on %zu sharp edge segments to %s%s\n",
                 static_cast<long long>(features.positions.rows()), sample.sharp_edges.size(),
                 settings.features.c_str(), sample.sharp_edges.empty() ? " (the shape has no sharp edge)" : "");
  }
  return 0;
}

// CLI11's validators print the whole double range; say it plainly instead.
CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          const double value = std::stod(text);
          return value >= 0.0 && std::isfinite(value) ? "" : "must be a finite number >= 0, got " + text;
        } catch (const std::exception&) {
          return "must be a number, got '" + text + "'";
        }
      },
      "NUMBER>=0");
}

}  // namespace

std::function<int()> add_sample_command(CLI::App& app) {
  auto settings = std::make_shared<SampleSettings>();
  CLI::App* command = app.add_subcommand(
      "sample", "Seeded test cloud with ground truth: a named shape or a mesh file (.off .ply .stl)");
  command->add_option("shape", settings->shape, "One of: " + known_shapes() + "; or a mesh file")->required();
  command->add_option("-n,--count", settings->count, "Number of points (the band comes on top)")
      ->required()->check(CLI::Range(std::size_t{1}, std::size_t{1} << 31));
  command->add_option("-o,--output", settings->output, "Output file: .ply (binary unless --ascii) or .csv")->required();
  SampleOptions& options = settings->options;
  command->add_option("--noise", options.noise,
                      "Noise level SIGMA: the radius of the ball (--noise-model ball) or the standard "
                      "deviation per coordinate (gaussian); implicit shapes: in units of the unit ball")
      ->check(non_negative())->capture_default_str();
  command->add_option("--noise-model", settings->noise_model,
                      "ball: uniform in the ball of radius SIGMA (§7.3.1); gaussian: i.i.d. normal, "
                      "standard deviation SIGMA per coordinate. Every shape and mesh")
      ->check(CLI::IsMember({"ball", "gaussian"}))
      ->type_name("ball|gaussian")
      ->capture_default_str();
  command->add_option("-s,--seed", options.seed, "Random seed")->capture_default_str();
  CLI::Option* angle = command->add_option("--angle", options.fold_angle_degrees,
                                           "folded-rectangle: angle between the face normals, degrees, [0, 180)")
                           ->capture_default_str();
  CLI::Option* radius = command->add_option("--radius", options.sphere_radius, "sphere: radius")->capture_default_str();
  CLI::Option* major = command->add_option("--major-radius", options.torus_major_radius, "torus: major radius")
                           ->capture_default_str();
  CLI::Option* minor = command->add_option("--minor-radius", options.torus_minor_radius, "torus: tube radius")
                           ->capture_default_str();
  CLI::Option* feature_angle =
      command->add_option("--feature-angle", options.feature_angle_degrees,
                          "Meshes: an edge is sharp when its dihedral angle exceeds this, degrees")
          ->capture_default_str();
  command->add_flag("--diagonal-band", settings->band,
                    "Add the oversampled band along the parameter diagonal (§6.2.1; "
                    "folded-rectangle, sincos, exp, cylinder-planes)");
  options.band_count = 50000;
  CLI::Option* band_count =
      command->add_option("--band-count", options.band_count, "Points in the band")->capture_default_str();
  CLI::Option* band_width =
      command->add_option("--band-width", options.band_width, "Width of the band in the unit parameter square")
          ->capture_default_str();
  command->add_option("--features", settings->features,
                      "Also write the dense sampling of the true sharp edges (x y z ex ey ez), .ply or .csv");
  command->add_option("--feature-spacing", settings->feature_spacing,
                      "Spacing of --features (default: bounding-box diagonal / 2000)")
      ->check(non_negative());
  command->add_flag("--ascii", settings->ascii, "Write ASCII PLY instead of binary");
  return [settings, angle, radius, major, minor, feature_angle, band_count, band_width] {
    return run_sample(*settings, angle->count() > 0, radius->count() > 0,
                      major->count() + minor->count() > 0, feature_angle->count() > 0,
                      band_count->count() + band_width->count() > 0);
  };
}

}  // namespace vcm::cli
