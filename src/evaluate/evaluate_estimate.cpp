// src/evaluate/evaluate_estimate.cpp — row-by-row comparison of an estimate with the ground truth
// of `vcm sample`: normals, principal directions, curvatures, edges (§6.1, §7.3.1).
#include "vcm/evaluate/evaluate_estimate.h"

#include "vcm/errors.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

namespace vcm {
namespace {

/// Named columns of a PointCloud: x y z are its positions, the others its extras.
class Columns {
 public:
  Columns(const PointCloud& cloud, const char* role) : cloud_(cloud), role_(role) {}

  [[nodiscard]] std::optional<Eigen::Index> find(const std::string& name) const {
    const auto found = std::find(cloud_.extra_names.begin(), cloud_.extra_names.end(), name);
    if (found == cloud_.extra_names.end()) return std::nullopt;
    return static_cast<Eigen::Index>(found - cloud_.extra_names.begin());
  }
  [[nodiscard]] bool has(std::initializer_list<const char*> names) const {
    return std::all_of(names.begin(), names.end(), [&](const char* name) { return find(name).has_value(); });
  }
  /// The column called name; throws InputError naming it when it is missing.
  [[nodiscard]] Eigen::VectorXd column(const std::string& name) const {
    const std::optional<Eigen::Index> index = find(name);
    if (!index) throw InputError(std::string(role_) + ": no column '" + name + "'");
    return cloud_.extra_values.col(*index);
  }
  /// Three columns as #P by 3 (e.g. "nx", "ny", "nz").
  [[nodiscard]] Points vectors(const char* a, const char* b, const char* c) const {
    Points result(cloud_.positions.rows(), 3);
    result.col(0) = column(a);
    result.col(1) = column(b);
    result.col(2) = column(c);
    return result;
  }

 private:
  const PointCloud& cloud_;
  const char* role_;
};

double angle_between_lines(const Points& a, const Points& b, Eigen::Index i) {
  return line_angle_degrees(a.row(i).transpose(), b.row(i).transpose());
}

/// Unoriented angles on the kept rows where both rows are usable.
ErrorSummary direction_errors(const Points& estimate, const Points& truth,
                              const std::vector<Eigen::Index>& rows) {
  std::vector<double> angles;
  for (const Eigen::Index i : rows)
    if (truth.row(i).allFinite()) {
      const double angle = angle_between_lines(estimate, truth, i);
      if (!std::isnan(angle)) angles.push_back(angle);
    }
  return summarize_errors(std::move(angles));
}

/// |estimate − |truth|| / |truth| on the kept rows with a finite estimate and a finite, non-zero truth.
ErrorSummary relative_errors(const Eigen::VectorXd& estimate, const Eigen::VectorXd& truth,
                             const std::vector<Eigen::Index>& rows) {
  std::vector<double> errors;
  for (const Eigen::Index i : rows) {
    const double expected = std::abs(truth(i));
    if (std::isfinite(expected) && expected > 0.0 && std::isfinite(estimate(i)))
      errors.push_back(std::abs(estimate(i) - expected) / expected);
  }
  return summarize_errors(std::move(errors));
}

void check_same_cloud(const PointCloud& estimate, const PointCloud& ground_truth) {
  if (estimate.positions.rows() != ground_truth.positions.rows())
    throw InputError("estimate has " + std::to_string(estimate.positions.rows()) +
                     " rows but ground truth has " + std::to_string(ground_truth.positions.rows()) +
                     ": not the same cloud");
  for (Eigen::Index i = 0; i < estimate.positions.rows(); ++i) {
    const double scale = 1.0 + ground_truth.positions.row(i).norm();
    if ((estimate.positions.row(i) - ground_truth.positions.row(i)).norm() > 1e-6 * scale)
      throw InputError("row " + std::to_string(i + 1) +
                       ": x y z differ between estimate and ground truth (not the same cloud, "
                       "or not in the same order)");
  }
}

/// The rows kept by keep_fraction: the largest boundary distances, ties in row order.
std::vector<Eigen::Index> kept_rows(const Columns& truth, Eigen::Index rows, double keep_fraction) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(rows));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  if (keep_fraction >= 1.0 || !truth.find("boundary_distance")) return order;
  const Eigen::VectorXd distance = truth.column("boundary_distance");
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return distance(a) > distance(b); });
  order.resize(static_cast<std::size_t>(std::ceil(keep_fraction * static_cast<double>(rows))));
  std::sort(order.begin(), order.end());
  return order;
}

}  // namespace

ErrorSummary summarize_errors(std::vector<double> values) {
  ErrorSummary summary;
  summary.count = values.size();
  if (values.empty()) return summary;
  std::sort(values.begin(), values.end());
  double sum = 0.0, squares = 0.0;
  for (const double value : values) {
    sum += value;
    squares += value * value;
  }
  const auto n = static_cast<double>(values.size());
  summary.mean = sum / n;
  summary.rms = std::sqrt(squares / n);
  const double position = 0.95 * (n - 1.0);  // linear interpolation between order statistics
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  summary.p95 = values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
  summary.max = values.back();
  return summary;
}

EdgeDetectionScores edge_detection_scores(const std::vector<bool>& detected,
                                          const Eigen::VectorXd& feature_distances, double distance) {
  if (detected.size() != static_cast<std::size_t>(feature_distances.size()))
    throw std::invalid_argument("edge_detection_scores: detected and feature_distances differ in size");
  EdgeDetectionScores scores;
  scores.distance = distance;
  for (std::size_t i = 0; i < detected.size(); ++i) {
    const bool real = feature_distances(static_cast<Eigen::Index>(i)) <= distance;
    scores.detected += detected[i] ? 1 : 0;
    scores.real += real ? 1 : 0;
    scores.true_positives += detected[i] && real ? 1 : 0;
  }
  const auto tp = static_cast<double>(scores.true_positives);
  if (scores.detected > 0) scores.precision = tp / static_cast<double>(scores.detected);
  if (scores.real > 0) scores.recall = tp / static_cast<double>(scores.real);
  const double sum = scores.precision + scores.recall;  // NaN when either is
  if (sum > 0.0) scores.f1 = 2.0 * scores.precision * scores.recall / sum;
  if (sum == 0.0) scores.f1 = 0.0;
  return scores;
}

EvaluationReport evaluate_estimate(const PointCloud& estimate, const PointCloud& ground_truth,
                                   const OrientedSet* real_features, const EvaluateOptions& options) {
  if (!(options.edge_distance >= 0.0) || !std::isfinite(options.edge_distance))
    throw std::invalid_argument("edge_distance must be a finite number >= 0");
  if (!(options.keep_fraction > 0.0 && options.keep_fraction <= 1.0))
    throw std::invalid_argument("keep_fraction must be in (0, 1]");
  const Columns mine(estimate, "estimate"), truth(ground_truth, "ground truth");
  const Points true_normals = truth.vectors("true_nx", "true_ny", "true_nz");
  const Points normals = mine.vectors("nx", "ny", "nz");
  check_same_cloud(estimate, ground_truth);

  EvaluationReport report;
  const Eigen::Index rows = estimate.positions.rows();
  report.point_count = static_cast<std::size_t>(rows);
  const std::vector<Eigen::Index> kept = kept_rows(truth, rows, options.keep_fraction);
  report.kept_count = kept.size();

  std::vector<double> angles;
  for (const Eigen::Index i : kept) {
    const double angle = angle_between_lines(normals, true_normals, i);
    if (std::isnan(angle)) ++report.invalid_normals;
    else angles.push_back(angle);
  }
  report.normal_angle_degrees = summarize_errors(std::move(angles));

  if (mine.has({"d1x", "d1y", "d1z"}))
    report.first_direction_degrees = direction_errors(
        mine.vectors("d1x", "d1y", "d1z"), truth.vectors("true_d1x", "true_d1y", "true_d1z"), kept);
  if (mine.has({"d2x", "d2y", "d2z"}))
    report.second_direction_degrees = direction_errors(
        mine.vectors("d2x", "d2y", "d2z"), truth.vectors("true_d2x", "true_d2y", "true_d2z"), kept);
  if (mine.has({"k1", "k2"})) {
    const Eigen::VectorXd k1 = mine.column("k1"), k2 = mine.column("k2");
    const Eigen::VectorXd t1 = truth.column("true_k1"), t2 = truth.column("true_k2");
    report.k1_relative = relative_errors(k1, t1, kept);
    report.k2_relative = relative_errors(k2, t2, kept);
    report.mean_abs_curvature_relative =
        relative_errors(k1 + k2, (t1.array().abs() + t2.array().abs()).matrix(), kept);
  }

  if (mine.has({"edge"})) {
    const Eigen::VectorXd flags = mine.column("edge");
    std::vector<bool> detected(static_cast<std::size_t>(rows));
    for (Eigen::Index i = 0; i < rows; ++i) detected[static_cast<std::size_t>(i)] = flags(i) >= 0.5;
    report.edges = edge_detection_scores(detected, truth.column("feature_distance"), options.edge_distance);
    if (real_features != nullptr && mine.has({"ex", "ey", "ez"})) {
      const Points directions = mine.vectors("ex", "ey", "ez");
      OrientedSet found;  // D: the detected points with their estimated edge directions
      found.positions.resize(static_cast<Eigen::Index>(report.edges->detected), 3);
      found.directions.resize(found.positions.rows(), 3);
      Eigen::Index next = 0;
      for (Eigen::Index i = 0; i < rows; ++i)
        if (detected[static_cast<std::size_t>(i)]) {
          found.positions.row(next) = estimate.positions.row(i);
          found.directions.row(next++) = directions.row(i);
        }
      report.detected_to_real = oriented_set_distances(found, *real_features);
      report.real_to_detected = oriented_set_distances(*real_features, found);
    }
  }
  return report;
}

}  // namespace vcm
