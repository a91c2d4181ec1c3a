// src/voronoi/delaunay_threads.h — how many threads to give delaunay_neighbors() (internal).
#pragma once
#include <tbb/task_arena.h>

namespace vcm::detail {

// Every thread the caller allows: CGAL's parallel insertion locks cells of a spatial grid, and on
// the perturbed sites (delaunay_neighbors.h) its filtered predicates succeed, so the locks are
// held briefly and two threads pay (compute_vcm on 200k icosahedron points, R = 0.2: 3.26 s with
// two threads against 4.29 s sequential, medians of 3). The triangulation is the same for every
// count: only the time changes.
inline int delaunay_threads(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

}  // namespace vcm::detail
