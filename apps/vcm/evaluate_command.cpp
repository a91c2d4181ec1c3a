// apps/vcm/evaluate_command.cpp — estimate + ground truth (+ real features) → a table of accuracy
// figures on stdout, and the same figures as JSON for scripts.
#include "evaluate_command.h"

#include "output_paths.h"

#include "vcm/errors.h"
#include "vcm/evaluate/evaluate_estimate.h"
#include "vcm/io/read_point_cloud.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

namespace vcm::cli {
namespace {

struct EvaluateSettings {
  std::string estimate, ground_truth, features, json;
  EvaluateOptions options;
};

std::string number(double value) {
  if (std::isnan(value)) return "nan";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

void print_summary_row(const char* label, const ErrorSummary& summary) {
  std::printf("%-24s %9zu %11s %11s %11s %11s\n", label, summary.count, number(summary.mean).c_str(),
              number(summary.rms).c_str(), number(summary.p95).c_str(), number(summary.max).c_str());
}

void print_table(const EvaluationReport& report) {
  std::printf("points: %zu (figures below use %zu)\n\n", report.point_count, report.kept_count);
  std::printf("%-24s %9s %11s %11s %11s %11s\n", "quantity", "count", "mean", "rms", "p95", "max");
  print_summary_row("normal angle (deg)", report.normal_angle_degrees);
  if (report.invalid_normals > 0) std::printf("  (%zu rows without a usable normal left out)\n", report.invalid_normals);
  if (report.first_direction_degrees) print_summary_row("direction d1 (deg)", *report.first_direction_degrees);
  if (report.second_direction_degrees) print_summary_row("direction d2 (deg)", *report.second_direction_degrees);
  if (report.k1_relative) print_summary_row("k1 relative error", *report.k1_relative);
  if (report.k2_relative) print_summary_row("k2 relative error", *report.k2_relative);
  if (report.mean_abs_curvature_relative)
    print_summary_row("k1+k2 relative error", *report.mean_abs_curvature_relative);
  if (report.edges) {
    const EdgeDetectionScores& edges = *report.edges;
    std::printf("\nedges at distance %s: detected %zu, real %zu, true positives %zu\n",
                number(edges.distance).c_str(), edges.detected, edges.real, edges.true_positives);
    std::printf("  precision %s  recall %s  F1 %s\n", number(edges.precision).c_str(),
                number(edges.recall).c_str(), number(edges.f1).c_str());
  }
  if (report.detected_to_real && report.real_to_detected) {
    const OrientedSetDistances& forward = *report.detected_to_real;
    const OrientedSetDistances& backward = *report.real_to_detected;
    std::printf("\noriented sets (paper §7.3.1): D = %zu detected points, R = %zu real feature points\n",
                forward.from_count, forward.to_count);
    std::printf("  D -> R: delta_inf %s  delta_1 %s  alpha_1 %s deg\n", number(forward.half_hausdorff).c_str(),
                number(forward.mean_distance).c_str(), number(forward.mean_angle_degrees).c_str());
    std::printf("  R -> D: delta'_inf %s  delta'_1 %s  alpha'_1 %s deg\n", number(backward.half_hausdorff).c_str(),
                number(backward.mean_distance).c_str(), number(backward.mean_angle_degrees).c_str());
  }
}

std::string json_summary(const ErrorSummary& summary) {
  return "{\"count\": " + std::to_string(summary.count) + ", \"mean\": " + json_number(summary.mean) +
         ", \"rms\": " + json_number(summary.rms) + ", \"p95\": " + json_number(summary.p95) +
         ", \"max\": " + json_number(summary.max) + "}";
}

std::string json_distances(const OrientedSetDistances& distances) {
  return "{\"from_count\": " + std::to_string(distances.from_count) +
         ", \"to_count\": " + std::to_string(distances.to_count) +
         ", \"half_hausdorff\": " + json_number(distances.half_hausdorff) +
         ", \"mean_distance\": " + json_number(distances.mean_distance) +
         ", \"mean_angle_degrees\": " + json_number(distances.mean_angle_degrees) + "}";
}

/// The report as one JSON object; sections missing from the report are null, NaN is null.
std::string report_json(const EvaluationReport& report) {
  std::ostringstream json;
  const auto optional_summary = [](const std::optional<ErrorSummary>& summary) {
    return summary ? json_summary(*summary) : std::string("null");
  };
  json << "{\n  \"points\": " << report.point_count << ",\n  \"kept\": " << report.kept_count
       << ",\n  \"normal_angle_degrees\": " << json_summary(report.normal_angle_degrees)
       << ",\n  \"invalid_normals\": " << report.invalid_normals
       << ",\n  \"first_direction_degrees\": " << optional_summary(report.first_direction_degrees)
       << ",\n  \"second_direction_degrees\": " << optional_summary(report.second_direction_degrees)
       << ",\n  \"k1_relative\": " << optional_summary(report.k1_relative)
       << ",\n  \"k2_relative\": " << optional_summary(report.k2_relative)
       << ",\n  \"mean_abs_curvature_relative\": " << optional_summary(report.mean_abs_curvature_relative)
       << ",\n  \"edges\": ";
  if (report.edges) {
    const EdgeDetectionScores& edges = *report.edges;
    json << "{\"distance\": " << json_number(edges.distance) << ", \"detected\": " << edges.detected
         << ", \"real\": " << edges.real << ", \"true_positives\": " << edges.true_positives
         << ", \"precision\": " << json_number(edges.precision) << ", \"recall\": " << json_number(edges.recall)
         << ", \"f1\": " << json_number(edges.f1) << "}";
  } else {
    json << "null";
  }
  json << ",\n  \"detected_to_real\": " << (report.detected_to_real ? json_distances(*report.detected_to_real) : "null")
       << ",\n  \"real_to_detected\": " << (report.real_to_detected ? json_distances(*report.real_to_detected) : "null")
       << "\n}\n";
  return json.str();
}

/// Written to "path.tmp-PID" and renamed when complete (conventions.md, "Files").
void write_text_file(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream file(temporary, std::ios::binary);
    file << text;
    file.close();
    if (!file) {
      std::filesystem::remove(temporary);
      throw OutputError(path + ": cannot write");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary);
    throw OutputError(path + ": cannot write (" + error.message() + ")");
  }
}

int run_evaluate(const EvaluateSettings& settings, bool distance_given) {
  if (!settings.json.empty()) check_output_folder(settings.json);
  const PointCloud estimate = read_point_cloud(settings.estimate);
  const PointCloud ground_truth = read_point_cloud(settings.ground_truth);
  std::optional<OrientedSet> features;
  if (!settings.features.empty()) {
    const PointCloud cloud = read_point_cloud(settings.features);
    OrientedSet set{cloud.positions, Points(cloud.positions.rows(), 3)};
    const char* names[] = {"ex", "ey", "ez"};
    for (int axis = 0; axis < 3; ++axis) {
      const auto found = std::find(cloud.extra_names.begin(), cloud.extra_names.end(), names[axis]);
      if (found == cloud.extra_names.end())
        throw InputError(settings.features + ": no column '" + names[axis] + "' (write it with vcm sample --features)");
      set.directions.col(axis) = cloud.extra_values.col(found - cloud.extra_names.begin());
    }
    features = std::move(set);
  }
  if (!distance_given)
    std::fprintf(stderr, "[vcm] edge distance D = %g (default; pass --distance, e.g. the r of the estimate)\n",
                 settings.options.edge_distance);
  const EvaluationReport report =
      evaluate_estimate(estimate, ground_truth, features ? &*features : nullptr, settings.options);
  if (report.edges && !report.detected_to_real)
    std::fprintf(stderr, "[vcm] no --features file (or no ex ey ez): the oriented-set distances are skipped\n");
  print_table(report);
  if (!settings.json.empty()) write_text_file(settings.json, report_json(report));
  return 0;
}

}  // namespace

std::function<int()> add_evaluate_command(CLI::App& app) {
  auto settings = std::make_shared<EvaluateSettings>();
  CLI::App* command = app.add_subcommand("evaluate", "Accuracy of an estimate against the ground truth of vcm sample");
  command->add_option("estimate", settings->estimate, "Output of vcm estimate (.ply, .csv, ...)")->required();
  command->add_option("ground_truth", settings->ground_truth, "Output of vcm sample, same rows")->required();
  command->add_option("--features", settings->features,
                      "Real sharp-edge sampling (vcm sample --features) for delta/alpha (§7.3.1)");
  CLI::Option* distance =
      command->add_option("-d,--distance", settings->options.edge_distance,
                          "Edge points are those within this distance of a true sharp edge")
          ->check(CLI::NonNegativeNumber)->capture_default_str();
  command->add_option("--keep-fraction", settings->options.keep_fraction,
                      "Use the fraction of points farthest from the open border (§6.1: 0.9)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  command->add_option("--json", settings->json, "Also write the figures as JSON to this file");
  return [settings, distance] { return run_evaluate(*settings, distance->count() > 0); };
}

}  // namespace vcm::cli
