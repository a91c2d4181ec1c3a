cmake_minimum_required(VERSION 3.22)
project(vcm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VCM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VCM_BUILD_BENCH "Build bench/ (the CGAL comparison needs libcgal-dev)" ON)
option(VCM_SANITIZE "Build every target with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
if(VCM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_package(CGAL REQUIRED)  # header-only (Debian 12: libcgal-dev 5.5); delaunay_neighbors
include(CGAL_TBB_support)    # CGAL::TBB_support: CGAL_LINKED_WITH_TBB, parallel triangulation

# The library: one folder per stage under src/, public headers under include/vcm/.
file(GLOB VCM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
add_library(vcm ${VCM_SOURCES})
target_include_directories(vcm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(vcm PUBLIC Eigen3::Eigen PRIVATE TBB::tbb CGAL::CGAL CGAL::TBB_support)
# No fused multiply-add: the baseline x86-64 build has none, and the kernels that are also compiled
# for AVX2 and AVX-512 (target_clones, picked at load time) must round every product as it does,
# so that outputs do not depend on the CPU.
target_compile_options(vcm PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
set_target_properties(vcm PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The command-line program: one file per subcommand.
file(GLOB VCM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/vcm/*.cpp)
add_executable(vcm_cli ${VCM_APP_SOURCES})
set_target_properties(vcm_cli PROPERTIES OUTPUT_NAME vcm)
target_link_libraries(vcm_cli PRIVATE vcm CLI11::CLI11 TBB::tbb)
target_compile_options(vcm_cli PRIVATE -Wall -Wextra)

file(GLOB VCM_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp)
foreach(example ${VCM_EXAMPLES})
  get_filename_component(name ${example} NAME_WE)
  add_executable(example_${name} ${example})
  target_link_libraries(example_${name} PRIVATE vcm)
endforeach()

if(VCM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VCM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
