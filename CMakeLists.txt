cmake_minimum_required(VERSION 3.22)  # PROJECT_IS_TOP_LEVEL: 3.21
project(vcm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Tests, benchmarks and examples only when vcm is the project being built, not when another
# project pulls it in with add_subdirectory or FetchContent. scripts/build.sh turns tests and
# benchmarks off (the library, the program and the Python module only); scripts/test.sh turns the
# tests on in the same build/.
option(VCM_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(VCM_BUILD_BENCH "Build bench/ (the CGAL comparison needs libcgal-dev)" ${PROJECT_IS_TOP_LEVEL})
option(VCM_BUILD_EXAMPLES "Build examples/*.cpp" ${PROJECT_IS_TOP_LEVEL})
option(VCM_INSTALL "Generate the install rules (headers, library, vcm program, CMake package, pkg-config file, Python module)" ON)
option(VCM_SANITIZE "Build every target with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
# BUILD_SHARED_LIBS (CMake's own variable, default OFF): libvcm.a, or libvcm.so with ON.
if(VCM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann CONFIG REQUIRED)  # header-only; Debian 12: /usr/share/nanoflann/cmake
find_package(CGAL REQUIRED)  # header-only (Debian 12: libcgal-dev 5.5); delaunay_neighbors
include(CGAL_TBB_support)    # CGAL::TBB_support: CGAL_LINKED_WITH_TBB, parallel triangulation

# The library: one folder per stage under src/, public headers under include/vcm/.
file(GLOB VCM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
add_library(vcm ${VCM_SOURCES})
add_library(vcm::vcm ALIAS vcm)  # the installed name, for projects that add_subdirectory(vcm)
target_compile_features(vcm PUBLIC cxx_std_20)
target_include_directories(vcm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Eigen is in the public headers. The rest is private: nanoflann is header-only and used in src/
# only, so it stays out of the exported link interface altogether (BUILD_INTERFACE); TBB and CGAL
# (with GMP) end up in a static library's interface as $<LINK_ONLY:...>, which the
# installed vcmConfig.cmake resolves with find_dependency (cmake/vcmConfig.cmake.in).
target_link_libraries(vcm PUBLIC Eigen3::Eigen
                          PRIVATE $<BUILD_INTERFACE:nanoflann::nanoflann> TBB::tbb CGAL::CGAL CGAL::TBB_support)
# No fused multiply-add: the baseline x86-64 build has none, and the kernels that are also compiled
# for AVX2 and AVX-512 (one function per instruction set with __attribute__((target)), picked at
# run time by widest_simd(), src/common/simd.h) must round every product as it does, so that
# outputs do not depend on the CPU.
target_compile_options(vcm PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
target_compile_definitions(vcm PRIVATE VCM_VERSION="${PROJECT_VERSION}")  # vcm::version(), `vcm --version`
set_target_properties(vcm PROPERTIES POSITION_INDEPENDENT_CODE ON
                                     VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# Installed programs and the Python module find an installed libvcm.so (BUILD_SHARED_LIBS=ON)
# relative to themselves, wherever the prefix is.
function(vcm_install_rpath target destination)
  get_target_property(type vcm TYPE)
  if(type STREQUAL "SHARED_LIBRARY" AND NOT IS_ABSOLUTE "${destination}")
    file(RELATIVE_PATH to_lib /${destination} /${CMAKE_INSTALL_LIBDIR})
    string(REGEX REPLACE "/$" "" to_lib "${to_lib}")
    if(to_lib STREQUAL "")
      set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN")
    else()
      set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/${to_lib}")
    endif()
  endif()
endfunction()

# The command-line program: one file per subcommand.
file(GLOB VCM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/vcm/*.cpp)
add_executable(vcm_cli ${VCM_APP_SOURCES})
set_target_properties(vcm_cli PROPERTIES OUTPUT_NAME vcm)
target_link_libraries(vcm_cli PRIVATE vcm CLI11::CLI11 TBB::tbb)
target_compile_options(vcm_cli PRIVATE -Wall -Wextra)
vcm_install_rpath(vcm_cli ${CMAKE_INSTALL_BINDIR})

# MPI (Debian: libopenmpi-dev, openmpi-bin), for `mpirun -np K vcm estimate` (docs/scale.md):
# the program only, never the library or the Python module. On by default when found; a build
# without it is the same program in one process (`vcm --version` says "MPI: no"). A process that
# mpirun did not start never calls MPI (apps/vcm/mpi_session.h). Its C interface only: the
# MPI-2 C++ bindings (libmpi_cxx) are deprecated and unused.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(VCM_WITH_MPI "Link the vcm program with MPI, for mpirun -np K vcm estimate" ${MPI_CXX_FOUND})
if(VCM_WITH_MPI)
  find_package(MPI COMPONENTS CXX REQUIRED)
  target_link_libraries(vcm_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vcm_cli PRIVATE VCM_WITH_MPI=1)
endif()

if(VCM_BUILD_EXAMPLES)
  file(GLOB VCM_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp)
  foreach(example ${VCM_EXAMPLES})
    get_filename_component(name ${example} NAME_WE)
    add_executable(example_${name} ${example})
    target_link_libraries(example_${name} PRIVATE vcm)
  endforeach()
endif()

# The Python module (python/CMakeLists.txt: target vcm_python, module `vcm` in build/python).
# On by default when vcm is the top-level project and pybind11 (Debian: pybind11-dev) and the
# Python headers (python3-dev) are found. The interpreter is /usr/bin/python3 where it exists,
# the one Debian's python3-numpy and python3-pytest belong to, not whichever python3 comes first
# on PATH (pyenv, a virtualenv); pass -DPython3_EXECUTABLE=... for another. Off by default with
# VCM_SANITIZE: a module built with ASan cannot be loaded into an uninstrumented interpreter.
set(vcm_python_default OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT VCM_SANITIZE)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the vcm module")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)  # uses the Python3 found above (FindPython mode)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(vcm_python_default ON)
  endif()
endif()
option(VCM_BUILD_PYTHON "Build the Python module (pybind11, python3-dev)" ${vcm_python_default})
if(VCM_BUILD_PYTHON AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  if(NOT pybind11_FOUND)
    find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
    find_package(pybind11 CONFIG REQUIRED)
  endif()
  # Where `cmake --install` puts the module, relative to the prefix (or absolute): the directory of
  # the prefix that the interpreter searches, lib/python3.X/dist-packages on Debian (whose
  # /usr/bin/python3 reads /usr/local/lib/python3.X/dist-packages, and
  # /usr/lib/python3.X/dist-packages for the prefix /usr), lib/python3.X/site-packages elsewhere.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(int(any(p.endswith('dist-packages') for p in sys.path)))"
                  OUTPUT_VARIABLE vcm_python_debian OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(vcm_python_debian STREQUAL "1")
    set(vcm_python_packages dist-packages)
  else()
    set(vcm_python_packages site-packages)
  endif()
  set(VCM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${vcm_python_packages}"
      CACHE STRING "Install directory of the Python module vcm, relative to CMAKE_INSTALL_PREFIX or absolute")
  add_subdirectory(python)
  if(TARGET vcm_python)
    vcm_install_rpath(vcm_python ${VCM_PYTHON_INSTALL_DIR})
  endif()
endif()

if(VCM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VCM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# Installation: `cmake --install build --prefix P` gives
#   P/include/vcm/**                        the public headers
#   P/lib/libvcm.a (or libvcm.so.*)         the library
#   P/bin/vcm                               the program
#   P/lib/cmake/vcm/vcmConfig.cmake, vcmConfigVersion.cmake, vcmTargets*.cmake: find_package(vcm),
#                                           target vcm::vcm
#   P/lib/pkgconfig/vcm.pc                  pkg-config --cflags --libs vcm
#   P/${VCM_PYTHON_INSTALL_DIR}/vcm*.so     the Python module (python/CMakeLists.txt's rule)
if(VCM_INSTALL)
  set(vcm_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/vcm)
  get_target_property(vcm_type vcm TYPE)
  if(vcm_type STREQUAL "STATIC_LIBRARY")
    set(VCM_CONFIG_STATIC ON)
  else()
    set(VCM_CONFIG_STATIC OFF)
  endif()
  install(TARGETS vcm EXPORT vcmTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS vcm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/vcm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  install(EXPORT vcmTargets NAMESPACE vcm:: DESTINATION ${vcm_cmake_dir})
  configure_package_config_file(cmake/vcmConfig.cmake.in ${PROJECT_BINARY_DIR}/vcmConfig.cmake
                                INSTALL_DESTINATION ${vcm_cmake_dir})
  # SameMinorVersion: before 1.0 a minor release may change the API (0.2 need not build what 0.1
  # built), so find_package(vcm 0.1) accepts 0.1.x only; at 1.0 this becomes SameMajorVersion.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/vcmConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/vcmConfig.cmake ${PROJECT_BINARY_DIR}/vcmConfigVersion.cmake
          DESTINATION ${vcm_cmake_dir})

  # pkg-config: relocatable (paths from the .pc file's own place, so `--prefix P` at install time
  # is honoured). A static libvcm.a lists what it needs itself in Libs, so that a plain
  # `pkg-config --libs vcm` links: TBB (tbb, and tbbmalloc through CGAL::TBB_support) and GMP
  # (CGAL's exact predicates), the libraries that `nm -u libvcm.a` names (no MPFR). A shared
  # libvcm.so carries them as its own DT_NEEDED, so they go to Libs.private. -std=c++20: the
  # public headers need it (std::span, <numbers>), and g++ 12 defaults to C++17.
  file(RELATIVE_PATH vcm_pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" vcm_pc_to_prefix "${vcm_pc_to_prefix}")
  set(vcm_pc_private_libs "-ltbb -ltbbmalloc -lgmp -pthread")
  if(VCM_CONFIG_STATIC)
    set(VCM_PC_LIBS "-lvcm ${vcm_pc_private_libs}")
    set(VCM_PC_LIBS_PRIVATE "")
  else()
    set(VCM_PC_LIBS "-lvcm")
    set(VCM_PC_LIBS_PRIVATE "${vcm_pc_private_libs}")
  endif()
  configure_file(cmake/vcm.pc.in ${PROJECT_BINARY_DIR}/vcm.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/vcm.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
