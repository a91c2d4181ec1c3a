// src/pipeline/report.h — how the pipeline reports (internal): printf-style lines to
// EstimateOptions::log, per-stage progress to EstimateOptions::progress, stage times.
#pragma once

#include "vcm/pipeline/estimate.h"

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace vcm::detail {

class Report {
 public:
  explicit Report(const EstimateOptions& options) : log_(options.log), progress_(options.progress) {}

  /// One line to the log, formatted as std::printf formats it.
  [[gnu::format(printf, 2, 3)]] void say(const char* format, ...) const {
    if (!log_) return;
    va_list arguments;
    va_start(arguments, format);
    char buffer[1024];
    std::vsnprintf(buffer, sizeof buffer, format, arguments);
    va_end(arguments);
    log_(buffer);
  }

  /// A warning: kept in `warnings` and sent to the log as "warning: <text>".
  void warn(std::vector<std::string>& warnings, const std::string& text) const {
    warnings.push_back(text);
    say("warning: %s", text.c_str());
  }

  /// The ProgressCallback of one stage (null when nobody listens).
  [[nodiscard]] ProgressCallback stage(const char* name) const {
    if (!progress_) return nullptr;
    return [progress = progress_, name](std::size_t done, std::size_t total) { progress(name, done, total); };
  }

  /// Seconds since this report was made (the stage times of the log).
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  LogCallback log_;
  StageProgress progress_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace vcm::detail
