// src/voronoi/delaunay_threads.h — how many threads to give delaunay_neighbors() (internal).
#pragma once
#include <tbb/task_arena.h>

namespace vcm::detail {

// CGAL's parallel insertion locks cells of a spatial grid; on two hardware threads its waits cost
// more than the second thread gives (measured: 200k icosahedron points 5.2 s with one thread,
// 8.3 s with two; docs/benchmarks.md). It pays from four threads on. The triangulation is the
// same for every count, so this only changes the time.
inline int delaunay_threads(int requested) {
  const int available = requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
  return available >= 4 ? available : 1;
}

}  // namespace vcm::detail
