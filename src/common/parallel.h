// src/common/parallel.h — the one parallel loop every stage uses (internal).
//
// for_each_index(count, threads, progress, body) runs body(i) for i in [0, count) on `threads`
// TBB workers (0 = all cores), in chunks of at least `grain` indices (default 256). Each index
// is processed exactly once by one thread and results go to slot i, so outputs do not depend on
// the thread count. Progress is reported from the calling
// thread only, at most ~200 times.
#pragma once

#include "vcm/types.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>

namespace vcm::detail {

inline void check_threads(int threads) {
  if (threads < 0) throw std::invalid_argument("threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
}

template <class Body>
void for_each_index(std::size_t count, int threads, const ProgressCallback& progress, Body&& body,
                    std::size_t grain = 256) {
  check_threads(threads);
  const int concurrency = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(concurrency);
  std::atomic<std::size_t> done{0};
  const std::thread::id caller = std::this_thread::get_id();
  const std::size_t report_every = std::max<std::size_t>(1, count / 200);
  std::size_t next_report = report_every;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                        const std::size_t finished = done += range.size();
                        if (progress && std::this_thread::get_id() == caller && finished >= next_report) {
                          next_report = finished + report_every;
                          progress(finished, count);
                        }
                      });
  });
  if (progress) progress(count, count);
}

}  // namespace vcm::detail
