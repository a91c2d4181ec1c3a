// apps/vcm/read_coordinates.cpp — read_input_coordinates() of estimate_options.h: the first D
// coordinates of a cloud, for `vcm estimate --dimension D`.
#include "estimate_options.h"

#include "vcm/errors.h"
#include "vcm/io/read_point_cloud.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vcm::cli {
namespace {

// A CSV with a header row, the columns named x0..x{D−1} (or x, y[, z] for D ≤ 3) in any order.
PointsNd read_csv_columns(const std::string& path, int dimension) {
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot be opened");
  std::string line;
  if (!std::getline(file, line)) throw InputError(path + ": empty file, a header row is needed");
  std::vector<std::string> header;
  {
    std::stringstream stream(line);
    std::string name;
    while (std::getline(stream, name, ',')) {
      name.erase(std::remove_if(name.begin(), name.end(), [](unsigned char c) { return std::isspace(c) || c == '"'; }), name.end());
      header.push_back(name);
    }
  }
  std::vector<int> source(static_cast<std::size_t>(dimension), -1);
  const char* letters[3] = {"x", "y", "z"};
  for (int k = 0; k < dimension; ++k)
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == "x" + std::to_string(k) || (dimension <= 3 && header[c] == letters[k])) source[static_cast<std::size_t>(k)] = static_cast<int>(c);
  for (int k = 0; k < dimension; ++k)
    if (source[static_cast<std::size_t>(k)] < 0)
      throw InputError(path + ":1: no column x" + std::to_string(k) + " (a CSV header with x0..x" + std::to_string(dimension - 1) + " is needed)");
  std::vector<double> values;
  Eigen::Index rows = 0;
  for (int line_number = 2; std::getline(file, line); ++line_number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    for (int k = 0; k < dimension; ++k) {
      const auto column = static_cast<std::size_t>(source[static_cast<std::size_t>(k)]);
      if (column >= fields.size()) throw InputError(path + ":" + std::to_string(line_number) + ": too few fields");
      char* end = nullptr;
      const double value = std::strtod(fields[column].c_str(), &end);
      const std::string rest(end);
      if (end == fields[column].c_str() || rest.find_first_not_of(" \t\r") != std::string::npos || !std::isfinite(value))
        throw InputError(path + ":" + std::to_string(line_number) + ": not a finite number: '" + fields[column] + "'");
      values.push_back(value);
    }
    ++rows;
  }
  PointsNd points(rows, dimension);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int k = 0; k < dimension; ++k) points(i, k) = values[static_cast<std::size_t>(i * dimension + k)];
  return points;
}

bool has_csv_extension(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
}

// The first D coordinates: CSV by column name; other formats (D ≤ 3) through read_point_cloud.
PointsNd read_points(const std::string& path, int dimension) {
  if (has_csv_extension(path)) return read_csv_columns(path, dimension);
  if (dimension > 3) throw std::invalid_argument("--dimension " + std::to_string(dimension) + " needs a .csv input with columns x0..x" + std::to_string(dimension - 1));
  const PointCloud cloud = read_point_cloud(path);
  return PointsNd(cloud.positions.leftCols(dimension));
}

}  // namespace

PointsNd read_input_coordinates(const std::string& input, int dimension) {
  const PointsNd points = read_points(input, dimension);
  std::fprintf(stderr, "[vcm] read %lld points in R^%d from %s\n", static_cast<long long>(points.rows()), dimension,
               input.c_str());
  if (points.rows() < 4) throw InputError(input + ": " + std::to_string(points.rows()) + " points, at least 4 are needed");
  return points;
}

}  // namespace vcm::cli
