// src/voronoi/delaunay_threads.h — how many threads to give delaunay_neighbors() (internal).
#pragma once
#include <tbb/task_arena.h>

namespace vcm::detail {

// CGAL's parallel insertion locks cells of a spatial grid. On exactly degenerate-looking input
// (surface samples, where most predicates fell back to exact arithmetic while holding locks) two
// threads were slower than one (200k icosahedron points: 5.2 s against 8.3 s). Since the sites are
// perturbed (delaunay_neighbors.h) the filters succeed and two threads pay: compute_vcm on the same
// cloud, R = 0.2, 4.29 s with a sequential triangulation against 3.26 s with two threads (medians
// of 3, docs/benchmarks.md). The triangulation is the same for every count: only the time changes.
inline int delaunay_threads(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

}  // namespace vcm::detail
