// python/vcm_module.cpp — the Python module `vcm`: vcm.estimate, vcm.segment, vcm.read, vcm.write
// over the C++ library's pipeline (include/vcm/vcm.h), the same code the `vcm` program runs.
//
// In: NumPy arrays of shape (N, 3) (any real dtype, C or Fortran order; (N, D) for D = 2 or
// D > 3 with a Monte-Carlo method) and the CLI's options as keyword arguments. Out: a dict whose
// keys are the CLI's output column names (1-D arrays, bit for bit the values `vcm estimate`
// writes), plus the per-point matrices (normals, ...) and the radii used. The GIL is released
// while the pipeline runs; Ctrl-C stops it (KeyboardInterrupt) at the next progress report.
#include "vcm/vcm.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

/// Thrown from a progress or log callback when Python has an error pending (Ctrl-C, or an
/// exception raised by the user's progress callback); the error indicator stays set, and the
/// caller raises it once the pipeline has unwound.
struct PythonErrorPending {};

/// The cloud as the library's row-major doubles: one conversion, skipped by NumPy when the array
/// already is C-ordered float64 (then only the copy into the library's matrix remains).
vcm::PointsNd points_from(const py::handle& object) {
  const py::array array = py::array::ensure(object);
  if (!array) throw py::value_error("points: expected an (N, 3) array of real numbers");
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error("points: expected an (N, 3) array of real numbers, got dtype " +
                          py::str(array.dtype()).cast<std::string>());
  if (array.ndim() != 2 || array.shape(1) < 2)
    throw py::value_error("points: expected an (N, 3) array, got shape " +
                          py::str(py::tuple(py::cast(std::vector<py::ssize_t>(array.shape(), array.shape() + array.ndim()))))
                              .cast<std::string>());
  const auto doubles = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!doubles) throw py::error_already_set();
  return Eigen::Map<const vcm::PointsNd>(doubles.data(), doubles.shape(0), doubles.shape(1));
}

/// The library's options from the keyword arguments, with the Python hooks: signals checked at
/// every progress report and log line, `progress(stage, done, total)` called, log lines printed
/// to sys.stderr when verbose. The hooks hold borrowed handles (the caller's arguments outlive
/// the call) so that the library may copy them while the GIL is released.
struct PythonOptions {
  std::optional<double> offset_radius, convolution_radius;
  std::string kernel = "ball";
  int k = 50;
  std::optional<int> robust;
  std::string curvature = "auto";
  double min_angle = 30.0;
  std::optional<double> threshold;
  bool edges_only = false, normals_only = false, raw_vcm = false;
  std::string method = "exact";
  std::optional<std::int64_t> samples;
  std::uint64_t seed = 1;
  int threads = 0;
  py::handle progress;
  bool verbose = false;
  std::optional<std::size_t> tile_points;

  [[nodiscard]] vcm::EstimateOptions library_options() const {
    vcm::EstimateOptions options;
    options.offset_radius = offset_radius;
    options.convolution_radius = convolution_radius;
    options.kernel = vcm::parse_kernel(kernel);
    options.neighbor_count = k;
    options.robust_neighbors = robust;
    options.curvature = vcm::parse_curvature(curvature);
    options.min_angle = min_angle;
    options.threshold = threshold;
    options.edges_only = edges_only;
    options.normals_only = normals_only;
    options.raw_vcm = raw_vcm;
    options.method = vcm::parse_method(method);
    options.samples = samples;
    options.seed = seed;
    options.threads = threads;
    options.tile_points = tile_points;
    const py::handle callback = progress.is_none() ? py::handle() : progress;
    options.progress = [callback](std::string_view stage, std::size_t done, std::size_t total) {
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw PythonErrorPending{};
      if (!callback) return;
      try {
        callback(py::str(stage.data(), stage.size()), done, total);
      } catch (py::error_already_set& error) {
        error.restore();
        throw PythonErrorPending{};
      }
    };
    options.log = [verbose = verbose](std::string_view line) {
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw PythonErrorPending{};
      if (verbose) py::print("[vcm]", py::str(line.data(), line.size()), "file"_a = py::module_::import("sys").attr("stderr"));
    };
    return options;
  }
};

/// Runs `compute` without the GIL; a pending Python error (Ctrl-C) is raised once it has unwound.
template <class Compute>
auto without_gil(Compute&& compute) {
  try {
    const py::gil_scoped_release release;
    return compute();
  } catch (const PythonErrorPending&) {
    throw py::error_already_set();
  }
}

void warn(const std::vector<std::string>& warnings) {
  for (const std::string& text : warnings)
    if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

/// A NumPy view of column j of a Fortran-ordered table that `owner` keeps alive.
py::array column_view(const py::array_t<double, py::array::f_style>& table, py::ssize_t column) {
  const py::ssize_t rows = table.shape(0);
  return py::array_t<double>({rows}, {static_cast<py::ssize_t>(sizeof(double))}, table.data() + column * rows, table);
}

/// The CLI's columns (1-D arrays in column order; integer columns as int32), then the matrices.
py::dict result_dict(const std::vector<vcm::OutputColumn>& columns, Eigen::MatrixXd table, const vcm::Estimates& estimates) {
  auto owned = std::make_unique<Eigen::MatrixXd>(std::move(table));
  const py::ssize_t rows = owned->rows(), cols = owned->cols();
  const double* data = owned->data();
  const py::capsule free_table(owned.get(), [](void* pointer) { delete static_cast<Eigen::MatrixXd*>(pointer); });
  owned.release();  // the capsule owns it now
  const py::array_t<double, py::array::f_style> full(
      {rows, cols}, {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double)) * rows}, data, free_table);
  py::dict result;
  for (py::ssize_t j = 0; j < cols; ++j) {
    const vcm::OutputColumn& column = columns[static_cast<std::size_t>(j)];
    const py::array view = column_view(full, j);
    result[py::str(column.name)] = column.integer ? view.attr("astype")("int32") : py::object(view);
  }
  result["normals"] = estimates.normals;
  result["eigenvalues"] = estimates.eigenvalues;
  if (estimates.principal_curvatures.rows() > 0) result["principal_curvatures"] = estimates.principal_curvatures;
  if (estimates.principal_directions.rows() > 0)
    result["principal_directions"] = py::cast(estimates.principal_directions).attr("reshape")(rows, 2, 3);
  if (estimates.edge_directions.rows() > 0) result["edge_directions"] = estimates.edge_directions;
  if (estimates.raw_vcm.rows() > 0) result["raw_vcm"] = estimates.raw_vcm;
  result["offset_radius"] = estimates.offset_radius;
  result["convolution_radius"] = estimates.convolution_radius;
  result["offset_radius_origin"] = estimates.offset_radius_origin;
  result["convolution_radius_origin"] = estimates.convolution_radius_origin;
  result["warnings"] = estimates.warnings;
  return result;
}

py::dict estimate(const py::handle& points_object, const PythonOptions& arguments) {
  const vcm::PointsNd points = points_from(points_object);
  const vcm::EstimateOptions options = arguments.library_options();
  auto [estimates, table] = without_gil([&] {
    vcm::Estimates estimates = points.cols() == 3 ? vcm::estimate(vcm::Points(points), options) : vcm::estimate(points, options);
    Eigen::MatrixXd table = vcm::estimate_table(points, estimates);
    return std::pair{std::move(estimates), std::move(table)};
  });
  warn(estimates.warnings);
  return result_dict(vcm::estimate_columns(estimates), std::move(table), estimates);
}

struct PythonFileOptions {
  std::optional<std::string> temp_dir;
  std::size_t chunk_points = std::size_t{1} << 20;
  bool ascii = false;
};

// A tile size when none is given: about 1.8 GB of working set (docs/scale.md, "Out of core").
constexpr std::size_t kDefaultFileTilePoints = 2'000'000;

py::dict estimate_file(const std::string& input, const std::string& output, PythonOptions arguments, const PythonFileOptions& file) {
  if (!arguments.tile_points) arguments.tile_points = kDefaultFileTilePoints;
  const vcm::EstimateOptions options = arguments.library_options();
  vcm::FileEstimateOptions file_options;
  file_options.temp_dir = file.temp_dir.value_or("");
  file_options.chunk_points = file.chunk_points;
  file_options.write = {.ascii = file.ascii};
  // Ctrl-C between chunks and tiles too: the pending KeyboardInterrupt is raised once the run has
  // removed its temporary folder.
  file_options.interrupted = [] {
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw PythonErrorPending{};
    return false;
  };
  const vcm::FileEstimateSummary summary = without_gil([&] { return vcm::estimate_file(input, output, options, file_options); });
  warn(summary.warnings);
  py::dict result;
  result["point_count"] = summary.point_count;
  result["tile_count"] = summary.tile_count;
  result["halo"] = summary.halo;
  result["processed_per_owned"] = summary.processed_per_owned;
  result["offset_radius"] = summary.offset_radius;
  result["convolution_radius"] = summary.convolution_radius;
  result["warnings"] = summary.warnings;
  return result;
}

struct PythonPatchOptions {
  std::optional<double> rips_radius;
  std::optional<int> knn_graph;
  std::optional<double> persistence, distance_cap;
  int min_size = 0;
};

py::dict segment(const py::handle& points_object, const PythonOptions& arguments, const PythonPatchOptions& patch) {
  const vcm::PointsNd any_points = points_from(points_object);
  if (any_points.cols() != 3) throw py::value_error("points: vcm.segment needs an (N, 3) array");
  const vcm::Points points = any_points;
  const vcm::EstimateOptions options = arguments.library_options();
  const vcm::PatchOptions patch_options{.rips_radius = patch.rips_radius, .knn_graph = patch.knn_graph,
                                        .persistence = patch.persistence, .distance_cap = patch.distance_cap,
                                        .min_size = patch.min_size};
  auto [segmented, table] = without_gil([&] {
    vcm::SegmentedCloud segmented = vcm::segment(points, options, patch_options);
    Eigen::MatrixXd table = vcm::segment_table(points, segmented);
    return std::pair{std::move(segmented), std::move(table)};
  });
  warn(segmented.estimates.warnings);
  py::dict result = result_dict(vcm::segment_columns(segmented), std::move(table), segmented.estimates);
  result["segment_count"] = segmented.segmentation.cluster_count;
  result["persistence_threshold"] = segmented.segmentation.persistence_threshold;
  result["rips_radius"] = segmented.rips_radius;
  result["distance_cap"] = segmented.distance_cap;
  return result;
}

py::dict read_cloud(const std::string& path) {
  const vcm::PointCloud cloud = without_gil([&] { return vcm::read_point_cloud(path); });
  py::dict result;
  result["points"] = cloud.positions;
  for (std::size_t k = 0; k < cloud.extra_names.size(); ++k)
    result[py::str(cloud.extra_names[k])] = Eigen::VectorXd(cloud.extra_values.col(static_cast<Eigen::Index>(k)));
  return result;
}

void write_cloud(const std::string& path, const py::handle& points_object, const py::dict& estimates, bool ascii) {
  const vcm::PointsNd points = points_from(points_object);
  const Eigen::Index rows = points.rows(), dimension = points.cols();
  std::vector<vcm::OutputColumn> columns;
  if (dimension <= 3) {
    for (const char* name : {"x", "y", "z"})
      if (static_cast<Eigen::Index>(columns.size()) < dimension) columns.push_back({name});
  } else {
    for (Eigen::Index k = 0; k < dimension; ++k) columns.push_back({"x" + std::to_string(k)});
  }
  std::vector<py::array_t<double, py::array::forcecast>> values;
  for (const auto& [key, value] : estimates) {
    const std::string name = py::str(key);
    if (std::any_of(columns.begin(), columns.begin() + dimension, [&](const vcm::OutputColumn& c) { return c.name == name; })) continue;
    if (!py::isinstance<py::array>(value)) continue;
    const py::array array = py::reinterpret_borrow<py::array>(value);
    if (array.ndim() != 1) continue;  // the matrices (normals, ...) repeat the columns
    if (array.shape(0) != rows)
      throw py::value_error("estimates['" + name + "']: " + std::to_string(array.shape(0)) + " values for " +
                            std::to_string(rows) + " points");
    const char kind = array.dtype().kind();
    columns.push_back({name, kind == 'i' || kind == 'u' || kind == 'b'});
    values.push_back(py::array_t<double, py::array::forcecast>::ensure(array));
  }
  Eigen::MatrixXd table(rows, static_cast<Eigen::Index>(columns.size()));
  table.leftCols(dimension) = points;
  for (std::size_t c = 0; c < values.size(); ++c)
    table.col(dimension + static_cast<Eigen::Index>(c)) = Eigen::Map<const Eigen::VectorXd>(values[c].data(), rows);
  without_gil([&] {
    vcm::write_point_cloud(path, columns, table, {.ascii = ascii});
    return 0;
  });
}

constexpr const char* kEstimateDoc = R"doc(Normals, principal curvatures, sharp edges, corners and open borders of a cloud.

The pipeline of `vcm estimate` (the same code): the Voronoi covariance measure V(p) (eq. 2.1,
exact), convolved over B(p, r) (eq. 2.2), diagonalised; normals and curvatures from a quadric
fitted in the VCM's frame (R <= r, the default) or eq. 6.10 (R > r); creases and corners (§7).

Parameters (named as the CLI's options; None = derived from the data, as the CLI does):
  points              (N, 3) array of real numbers, any dtype and order; (N, 2) for planar curves,
                      (N, D), D > 3, with method="monte-carlo"
  offset_radius       R of eq. 2.1 (-R); default min(r, radius of ~50 samples), 2 r with robust
  convolution_radius  r of eq. 2.2 (-r); default: B(p, r) holds ~50 points
  kernel              "ball" | "hat" | "knn"           k: samples summed by "knn" (50)
  robust              K: the delta-VCM (distance to the measure of K samples), against outliers
  curvature           "auto" | "fit" | "vcm"
  min_angle           smallest external crease angle to detect, degrees (30)
  threshold           T on l2/(l1+l2+l3) instead of min_angle
  edges_only          creases without the corners         normals_only: no curvatures, no features
  raw_vcm             also return V(p) (vxx ... vzz)
  method              "exact" | "monte-carlo" | "monte-carlo-paper"; samples, seed: theirs
  threads             worker threads, 0 = all cores (results do not depend on it)
  progress            callable(stage: str, done: int, total: int), called from this thread
  verbose             print the run's report (radii and why, stage times) on sys.stderr
  tile_points         N: in tiles of at most N points with exact halos (--tile-points), same results

Returns a dict: the CLI's output columns as 1-D arrays, in the CLI's order ("x", "y", "z", "nx",
..., "edge", ..., "boundary"; integer columns as int32), equal bit for bit to what `vcm estimate`
writes for the same cloud and options; then "normals" (N, 3), "eigenvalues" (N, 3),
"principal_curvatures" (N, 2: k1 >= k2 >= 0), "principal_directions" (N, 2, 3: d1, d2),
"edge_directions" (N, 3), "raw_vcm" (N, 6, with raw_vcm), "offset_radius", "convolution_radius"
(the radii used), their "*_origin" (why), and "warnings" (also issued as RuntimeWarning).

Raises ValueError with the CLI's message on a bad array (shape, NaN/Inf, fewer than 4 points) or
option (non-positive radius, unknown kernel, ...); KeyboardInterrupt on Ctrl-C.

>>> r = vcm.estimate(np.random.rand(1000, 3))
>>> r["nx"][:3], r["normals"].shape, r["convolution_radius"])doc";

}  // namespace

PYBIND11_MODULE(vcm, module) {
  module.doc() = "vcm: normals, curvatures, sharp edges and corners of point clouds with the Voronoi covariance "
                 "measure (Merigot, Ovsjanikov, Guibas 2011). vcm.estimate, vcm.estimate_file, vcm.segment, vcm.read, "
                 "vcm.write.";
  module.attr("__version__") = VCM_VERSION;
  py::register_exception<vcm::InputError>(module, "InputError", PyExc_ValueError);
  py::register_exception<vcm::OutputError>(module, "OutputError", PyExc_OSError);

  module.def(
      "estimate",
      [](const py::object& points, std::optional<double> offset_radius, std::optional<double> convolution_radius,
         std::string kernel, int k, std::optional<int> robust, std::string curvature, double min_angle,
         std::optional<double> threshold, bool edges_only, bool normals_only, bool raw_vcm, std::string method,
         std::optional<std::int64_t> samples, std::uint64_t seed, int threads, const py::object& progress, bool verbose,
         std::optional<std::size_t> tile_points) {
        return estimate(points, {offset_radius, convolution_radius, kernel, k, robust, curvature, min_angle, threshold,
                                 edges_only, normals_only, raw_vcm, method, samples, seed, threads, progress, verbose,
                                 tile_points});
      },
      kEstimateDoc, "points"_a, "offset_radius"_a = py::none(), "convolution_radius"_a = py::none(), py::kw_only(),
      "kernel"_a = "ball", "k"_a = 50, "robust"_a = py::none(), "curvature"_a = "auto", "min_angle"_a = 30.0,
      "threshold"_a = py::none(), "edges_only"_a = false, "normals_only"_a = false, "raw_vcm"_a = false,
      "method"_a = "exact", "samples"_a = py::none(), "seed"_a = 1, "threads"_a = 0, "progress"_a = py::none(),
      "verbose"_a = false, "tile_points"_a = py::none());

  module.def(
      "estimate_file",
      [](const std::string& input, const std::string& output, std::optional<double> offset_radius,
         std::optional<double> convolution_radius, std::string kernel, std::string curvature, double min_angle,
         std::optional<double> threshold, bool edges_only, bool normals_only, bool raw_vcm, int threads,
         const py::object& progress, bool verbose, std::optional<std::size_t> tile_points, std::optional<std::string> temp_dir,
         std::size_t chunk_points, bool ascii) {
        PythonOptions options;
        options.offset_radius = offset_radius;
        options.convolution_radius = convolution_radius;
        options.kernel = kernel;
        options.curvature = curvature;
        options.min_angle = min_angle;
        options.threshold = threshold;
        options.edges_only = edges_only;
        options.normals_only = normals_only;
        options.raw_vcm = raw_vcm;
        options.threads = threads;
        options.progress = progress;
        options.verbose = verbose;
        options.tile_points = tile_points;
        return estimate_file(input, output, options, {temp_dir, chunk_points, ascii});
      },
      R"doc(vcm.estimate from a file to a file, out of core, as `vcm estimate --out-of-core`.

The input (PLY, LAS, XYZ/TXT, CSV, binary PCD are streamed; the others read whole) is
parsed into a temporary folder (temp_dir, default the output's folder), cut into tiles of at most
tile_points points (default 2,000,000: about 1.8 GB of working set) with exact halos, each tile
estimated alone, and the rows merged in input order into output (.ply, .csv, .pcd or .las), which
is written whole or not at all; the temporary folder is removed in every case, Ctrl-C included.
The estimates are vcm.estimate's up to summation order. kernel "knn" is not available here.

Returns a dict: "point_count", "tile_count", "halo" (its width), "processed_per_owned" (points
processed per point owned), "offset_radius", "convolution_radius", "warnings".)doc",
      "input"_a, "output"_a, "offset_radius"_a = py::none(), "convolution_radius"_a = py::none(), py::kw_only(),
      "kernel"_a = "ball", "curvature"_a = "auto", "min_angle"_a = 30.0, "threshold"_a = py::none(), "edges_only"_a = false,
      "normals_only"_a = false, "raw_vcm"_a = false, "threads"_a = 0, "progress"_a = py::none(), "verbose"_a = false,
      "tile_points"_a = py::none(), "temp_dir"_a = py::none(), "chunk_points"_a = std::size_t{1} << 20, "ascii"_a = false);

  module.def(
      "segment",
      [](const py::object& points, std::optional<double> offset_radius, std::optional<double> convolution_radius,
         std::string kernel, int k, std::optional<int> robust, std::string curvature, double min_angle,
         std::optional<double> threshold, bool edges_only, std::optional<double> rips_radius,
         std::optional<int> knn_graph, std::optional<double> persistence, std::optional<double> distance_cap,
         int min_size, int threads, const py::object& progress, bool verbose) {
        PythonOptions options;
        options.offset_radius = offset_radius;
        options.convolution_radius = convolution_radius;
        options.kernel = kernel;
        options.k = k;
        options.robust = robust;
        options.curvature = curvature;
        options.min_angle = min_angle;
        options.threshold = threshold;
        options.edges_only = edges_only;
        options.threads = threads;
        options.progress = progress;
        options.verbose = verbose;
        return segment(points, options, {rips_radius, knn_graph, persistence, distance_cap, min_size});
      },
      R"doc(vcm.estimate, then a segmentation into smooth patches (paper §8), as `vcm segment`.

The Rips graph of radius rips_radius (default: r, at most the radius of ~50 points; or the
symmetric knn_graph-nearest graph), the geodesic distance g to the edge and corner points, and
persistence-based clustering of min(g, distance_cap) (default 5 r; float("inf"): plain g) with
threshold persistence (default: the largest gap of the diagram); segments of fewer than min_size
points merge into a neighbour. The estimate parameters are vcm.estimate's.

Returns vcm.estimate's dict plus the columns "geodesic_distance" and "label" (int32, 0..K-1) after
the CLI's estimate columns, "segment_count" (K), "persistence_threshold", "rips_radius" and
"distance_cap" (the values used).)doc",
      "points"_a, "offset_radius"_a = py::none(), "convolution_radius"_a = py::none(), py::kw_only(), "kernel"_a = "ball",
      "k"_a = 50, "robust"_a = py::none(), "curvature"_a = "auto", "min_angle"_a = 30.0, "threshold"_a = py::none(),
      "edges_only"_a = false, "rips_radius"_a = py::none(), "knn_graph"_a = py::none(), "persistence"_a = py::none(),
      "distance_cap"_a = py::none(), "min_size"_a = 0, "threads"_a = 0, "progress"_a = py::none(), "verbose"_a = false);

  module.def("read", &read_cloud, R"doc(Reads a cloud with vcm's readers (.ply, .xyz/.txt, .csv, .off, .pcd, .las).

Returns a dict: "points" (N, 3) float64, then every other per-point property of the file by name
(e.g. "nx", "red") as a 1-D float64 array. Raises vcm.InputError (a ValueError) naming the file and
line on a bad file.)doc",
             "path"_a);

  module.def("write", &write_cloud, R"doc(Writes points and estimates as `vcm estimate` does (.ply, .csv, .pcd, .las).

Columns: the positions (x y z), then every 1-D array of `estimates` of length N in the dict's order
(integer arrays as int32 columns), so that the dict of vcm.estimate is written with exactly the
CLI's columns and bytes; add your own 1-D arrays to write them too. Matrices and scalars are
skipped. The file is written to a temporary name and renamed when complete. ascii: ASCII PLY.)doc",
             "path"_a, "points"_a, "estimates"_a, py::kw_only(), "ascii"_a = false);
}
