// src/common/parallel.h — the one parallel loop every stage uses (internal).
//
// for_each_index(count, threads, progress, body) runs body(i) for i in [0, count) on `threads`
// TBB workers (0 = all cores), in chunks of at least `grain` indices (default 256). Each index
// is processed exactly once by one thread and results go to slot i, so outputs do not depend on
// the thread count. Progress is reported from the calling thread only, at most ~200 times, by
// ProgressReporter, which loops of their own (the Delaunay star walk) use too.
#pragma once

#include "vcm/types.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>

namespace vcm::detail {

inline void check_threads(int threads) {
  if (threads < 0) throw std::invalid_argument("threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
}

/// The progress of a parallel loop over `count` items: every thread reports its finished chunks
/// with add(); progress(done, count) is called from the constructing thread only, at most ~200
/// times, and once more with (count, count) by finish().
class ProgressReporter {
 public:
  ProgressReporter(const ProgressCallback& progress, std::size_t count)
      : progress_(progress), count_(count), report_every_(std::max<std::size_t>(1, count / 200)), next_report_(report_every_) {}

  void add(std::size_t finished_items) {
    const std::size_t finished = done_ += finished_items;
    if (progress_ && std::this_thread::get_id() == caller_ && finished >= next_report_) {
      next_report_ = finished + report_every_;
      progress_(finished, count_);
    }
  }

  void finish() const {
    if (progress_) progress_(count_, count_);
  }

 private:
  const ProgressCallback& progress_;
  const std::size_t count_, report_every_;
  std::size_t next_report_;  // read and written by the constructing thread only
  std::atomic<std::size_t> done_{0};
  const std::thread::id caller_ = std::this_thread::get_id();
};

template <class Body>
void for_each_index(std::size_t count, int threads, const ProgressCallback& progress, Body&& body,
                    std::size_t grain = 256) {
  check_threads(threads);
  const int concurrency = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(concurrency);
  ProgressReporter reporter(progress, count);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                        reporter.add(range.size());
                      });
  });
  reporter.finish();
}

}  // namespace vcm::detail
