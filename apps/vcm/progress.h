// apps/vcm/progress.h — a one-line progress indicator on stderr, shown only when stderr is a
// terminal (so logs and pipes stay clean).
#pragma once

#include "vcm/types.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace vcm::cli {

/// A ProgressCallback that prints "\r[vcm] <stage>  42%" at most 10 times a second.
inline ProgressCallback progress_printer(const std::string& stage) {
  if (!isatty(STDERR_FILENO)) return nullptr;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [stage, last](std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - *last < std::chrono::milliseconds(100)) return;
    *last = now;
    std::fprintf(stderr, "\r[vcm] %-16s %3d%%%s", stage.c_str(),
                 total ? static_cast<int>(100.0 * done / total) : 100, done >= total ? "\n" : "");
    std::fflush(stderr);
  };
}

}  // namespace vcm::cli
