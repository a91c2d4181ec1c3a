// apps/vcm/render_command.cpp — `vcm render`: read a cloud (any format vcm reads; the estimate
// and segment columns are kept by name), choose what colours it, render it (vcm::render) and write
// the PNG through a temporary file (vcm::write_png).
//
// --color none (default): one colour; FIELD: any column (x y z or an extra, e.g.
// mean_abs_curvature) through viridis with a legend; label: categorical colours; edge, corner,
// features: red edges and/or blue corners over grey. Errors (conventions.md): a field that the
// cloud lacks, an output that is not .png, bad option values: exit 1; unreadable input: 2; an
// output folder that is missing or read-only: 3.
#include "render_command.h"

#include "output_paths.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/render/png.h"
#include "vcm/render/render.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace vcm::cli {
namespace {

struct RenderSettings {
  std::string input, output;
  std::string color = "none";
  std::string range;       // "LO,HI"; empty = percentiles
  std::string view = "1,0.8,0.6";
  std::string up = "0,0,1";
  std::string normals = "shade";
  double perspective = 0.0;  // field of view in degrees; 0 = orthographic
  int width = 1024, height = 768;
  double point_size = 0.0;   // 0 = from the spacing
  double zoom = 1.0;
  bool no_legend = false;
};

/// "1,0.8,0.6" → its numbers; std::invalid_argument naming `option` unless there are `count`
/// finite numbers separated by commas.
std::vector<double> parse_numbers(const std::string& option, const std::string& text, int count) {
  const auto fail = [&] {
    throw std::invalid_argument(option + ": expected " + std::to_string(count) + " numbers separated by commas, got '" + text + "'");
  };
  std::vector<double> numbers;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !std::isfinite(value)) fail();
    numbers.push_back(value);
  }
  if (static_cast<int>(numbers.size()) != count || text.back() == ',') fail();
  return numbers;
}

Eigen::Vector3d parse_direction(const std::string& option, const std::string& text) {
  const std::vector<double> numbers = parse_numbers(option, text, 3);
  return {numbers[0], numbers[1], numbers[2]};
}

/// The column of `name` among x y z (0..2) and the extras (3 + k); -1 if absent.
int column_of(const PointCloud& cloud, const std::string& name) {
  if (name == "x") return 0;
  if (name == "y") return 1;
  if (name == "z") return 2;
  for (std::size_t k = 0; k < cloud.extra_names.size(); ++k)
    if (cloud.extra_names[k] == name) return 3 + static_cast<int>(k);
  return -1;
}

Eigen::VectorXd column_values(const PointCloud& cloud, int column) {
  if (column < 3) return cloud.positions.col(column);
  return cloud.extra_values.col(column - 3);
}

std::string available_fields(const PointCloud& cloud) {
  std::string list = "x y z";
  for (const std::string& name : cloud.extra_names) list += " " + name;
  return list;
}

[[noreturn]] void missing_field(const RenderSettings& settings, const PointCloud& cloud, const std::string& what) {
  throw std::invalid_argument("--color " + settings.color + ": " + settings.input + " has no " + what +
                              "; available fields: " + available_fields(cloud) + " (or none, label, edge, corner, features)");
}

/// Sets the colouring of `options` from --color.
void choose_coloring(const RenderSettings& settings, const PointCloud& cloud, RenderOptions& options) {
  const std::string& color = settings.color;
  options.field_name = color;
  if (color == "none") {
    options.coloring = Coloring::Uniform;
  } else if (color == "edge" || color == "corner" || color == "features") {
    options.coloring = Coloring::Features;
    const int edge = column_of(cloud, "edge"), corner = column_of(cloud, "corner");
    if (color != "corner") {
      if (edge >= 0) options.edge = column_values(cloud, edge);
      else if (color == "edge") missing_field(settings, cloud, "field 'edge'");
    }
    if (color != "edge") {
      if (corner >= 0) options.corner = column_values(cloud, corner);
      else if (color == "corner") missing_field(settings, cloud, "field 'corner'");
    }
    if (options.edge.size() == 0 && options.corner.size() == 0) missing_field(settings, cloud, "field 'edge' or 'corner'");
  } else {
    const int column = column_of(cloud, color);
    if (column < 0) missing_field(settings, cloud, "field '" + color + "'");
    options.coloring = color == "label" ? Coloring::Label : Coloring::Scalar;
    options.values = column_values(cloud, column);
  }
  if (!settings.range.empty()) {
    if (options.coloring != Coloring::Scalar)
      throw std::invalid_argument("--range: applies to a scalar field, not to --color " + color);
    const std::vector<double> range = parse_numbers("--range", settings.range, 2);
    if (!(range[0] < range[1])) throw std::invalid_argument("--range: LO must be less than HI, got '" + settings.range + "'");
    options.range = std::array<double, 2>{range[0], range[1]};
  }
}

int run_render(const RenderSettings& settings) {
  // Fail before reading, not after it.
  if (lower_extension(settings.output) != ".png")
    throw std::invalid_argument("--output: '" + settings.output + "' must end in .png");
  check_output_folder(settings.output);
  RenderOptions options;
  options.width = settings.width;
  options.height = settings.height;
  options.camera.view_direction = parse_direction("--view", settings.view);
  options.camera.up = parse_direction("--up", settings.up);
  options.camera.perspective_fov_degrees = settings.perspective;
  options.camera.zoom = settings.zoom;
  options.point_size = settings.point_size;
  options.legend = !settings.no_legend;
  options.log = [](const std::string& line) { std::fprintf(stderr, "[vcm] %s\n", line.c_str()); };

  const PointCloud cloud = read_point_cloud(settings.input);
  std::fprintf(stderr, "[vcm] read %lld points from %s\n", static_cast<long long>(cloud.positions.rows()), settings.input.c_str());
  choose_coloring(settings, cloud, options);
  const int nx = column_of(cloud, "nx"), ny = column_of(cloud, "ny"), nz = column_of(cloud, "nz");
  const bool has_normals = nx >= 0 && ny >= 0 && nz >= 0;
  if (settings.normals == "hedgehog" && !has_normals)
    throw std::invalid_argument("--normals hedgehog: " + settings.input + " has no nx ny nz; available fields: " + available_fields(cloud));
  if (has_normals && settings.normals != "flat") {
    options.normals.resize(cloud.positions.rows(), 3);
    options.normals.col(0) = column_values(cloud, nx);
    options.normals.col(1) = column_values(cloud, ny);
    options.normals.col(2) = column_values(cloud, nz);
  }
  options.hedgehog = settings.normals == "hedgehog";

  const Image image = render(cloud.positions, options);
  write_png(settings.output, image);
  std::fprintf(stderr, "[vcm] wrote %s (%d x %d)\n", settings.output.c_str(), image.width(), image.height());
  return 0;
}

}  // namespace

std::function<int()> add_render_command(CLI::App& app) {
  auto settings = std::make_shared<RenderSettings>();
  CLI::App* command = app.add_subcommand("render", "A picture of a cloud coloured by a field, as a PNG (no GPU, no display; docs/render.md)");
  command->add_option("input", settings->input, "Cloud: .ply, .xyz/.txt, .csv, .off, .pcd (e.g. the output of vcm estimate)")->required();
  command->add_option("-o,--output", settings->output, "Output picture: .png")->required();
  command->add_option("--color", settings->color,
                      "What colours the points: none (one colour), a field of the cloud (viridis, with a legend; e.g. "
                      "mean_abs_curvature, edge_score, z), label (categorical), edge, corner or features (red edges, blue corners)")
      ->capture_default_str();
  command->add_option("--range", settings->range, "LO,HI: the field's values at the two ends of the colour map (default: its 2nd and 98th percentiles)");
  command->add_option("--view", settings->view, "X,Y,Z: direction from the cloud's bounding-box centre towards the eye")->capture_default_str();
  command->add_option("--up", settings->up, "X,Y,Z: the direction that points up in the picture")->capture_default_str();
  command->add_option("--perspective", settings->perspective,
                      "FOV: a perspective view under which the bounding sphere subtends FOV degrees (default: orthographic)")
      ->check(CLI::Range(1e-3, 179.0));
  command->add_option("--width", settings->width, "Picture width in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
  command->add_option("--height", settings->height, "Picture height in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
  command->add_option("--point-size", settings->point_size,
                      "Disc diameter in pixels (default: reaching the 5th nearest neighbour, twice its median distance)")
      ->check(CLI::Range(1e-3, 1e4));
  command->add_option("--zoom", settings->zoom, "Magnification about the centre (1: the bounding sphere fills 90% of the frame)")
      ->check(CLI::Range(1e-3, 1e3))->capture_default_str();
  command->add_option("--normals", settings->normals,
                      "shade: Lambert shading by nx ny nz when the cloud has them; flat: ignore them; hedgehog: shade and "
                      "draw short normal segments")
      ->check(CLI::IsMember({"shade", "flat", "hedgehog"}))->capture_default_str();
  command->add_flag("--no-legend", settings->no_legend, "Leave the legend out");
  return [settings] { return run_render(*settings); };
}

}  // namespace vcm::cli
