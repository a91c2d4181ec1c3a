# bench/CMakeLists.txt — the CGAL comparison (bench_vs_cgal) and the end-to-end CLI benchmark's
# helper (make_icosahedron_cloud, used by bench_estimate_1m.sh).
#
# Optional: without CGAL (Debian: libcgal-dev) nothing here is built and configure says so.
# make_icosahedron_cloud needs only the library, but it is skipped with the rest so that the bench
# folder is one unit.

find_package(CGAL QUIET)
if(NOT CGAL_FOUND)
  message(STATUS "vcm bench: CGAL not found (install libcgal-dev); bench/ is not built")
  return()
endif()
message(STATUS "vcm bench: CGAL ${CGAL_VERSION} found; building bench_vs_cgal and make_icosahedron_cloud")

# CGAL's diagonalisation uses Eigen when CGAL_EIGEN3_ENABLED is defined (as CGAL's own examples
# do); otherwise it falls back to its internal Jacobi solver. The program prints which one.
include(CGAL_Eigen3_support)

add_executable(bench_vs_cgal bench_vs_cgal.cpp)
target_link_libraries(bench_vs_cgal PRIVATE vcm CGAL::CGAL CLI11::CLI11)
if(TARGET CGAL::Eigen3_support)
  target_link_libraries(bench_vs_cgal PRIVATE CGAL::Eigen3_support)
endif()
target_compile_options(bench_vs_cgal PRIVATE -Wall -Wextra -Wpedantic)

add_executable(make_icosahedron_cloud make_icosahedron_cloud.cpp)
target_link_libraries(make_icosahedron_cloud PRIVATE vcm CLI11::CLI11)
target_compile_options(make_icosahedron_cloud PRIVATE -Wall -Wextra -Wpedantic)

# The segmentation stages on files, for scripts/compare_tomato_gudhi.py and
# scripts/experiments/segment_fandisk.sh (ToMATo on a given graph, Rips graph export, mesh patches).
add_executable(segment_tool segment_tool.cpp)
target_link_libraries(segment_tool PRIVATE vcm)
target_compile_options(segment_tool PRIVATE -Wall -Wextra -Wpedantic)

# Normals with outliers: plain VCM, δ-VCM, PCA (docs/benchmarks.md, "Outliers").
add_executable(bench_outliers bench_outliers.cpp)
target_link_libraries(bench_outliers PRIVATE vcm CLI11::CLI11)
target_compile_options(bench_outliers PRIVATE -Wall -Wextra -Wpedantic)

# Monte-Carlo VCM: Fig. 3 and the ray estimator against compute_vcm (docs/experiments/monte_carlo.md).
add_executable(bench_monte_carlo bench_monte_carlo.cpp)
target_link_libraries(bench_monte_carlo PRIVATE vcm CLI11::CLI11)
target_compile_options(bench_monte_carlo PRIVATE -Wall -Wextra -Wpedantic)

# Principal directions by CGAL's Monge jet fitting against vcm sample's ground truth, for the §6.2
# comparisons of scripts/experiments/paper_jet.sh (Fig. 10, Fig. 11).
add_executable(bench_jet_fitting bench_jet_fitting.cpp)
target_link_libraries(bench_jet_fitting PRIVATE vcm CLI11::CLI11 CGAL::CGAL)
if(TARGET CGAL::Eigen3_support)
  target_link_libraries(bench_jet_fitting PRIVATE CGAL::Eigen3_support)
endif()
target_compile_options(bench_jet_fitting PRIVATE -Wall -Wextra -Wpedantic)
