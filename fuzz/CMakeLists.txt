# fuzz/CMakeLists.txt — libFuzzer targets for the point-cloud readers, one per format.
#
# A project of its own, so that the main build stays on g++ and never needs clang: configure it
# with clang (scripts/fuzz.sh does: CXX=clang++-14 cmake -S fuzz -B build-fuzz). It compiles the
# reader sources of src/io/ directly, with libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer
# (every UB report aborts, so the fuzzer sees it as a crash).
cmake_minimum_required(VERSION 3.22)
project(vcm_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/ needs clang for -fsanitize=fuzzer (e.g. CXX=clang++-14), got ${CMAKE_CXX_COMPILER_ID}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(VCM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(VCM_READER_SOURCES
    ${VCM_ROOT}/src/io/read_point_cloud.cpp
    ${VCM_ROOT}/src/io/read_point_chunks.cpp
    ${VCM_ROOT}/src/io/read_support.cpp
    ${VCM_ROOT}/src/io/text_rows.cpp
    ${VCM_ROOT}/src/io/ply_header.cpp
    ${VCM_ROOT}/src/io/ply_reader.cpp
    ${VCM_ROOT}/src/io/pcd_header.cpp
    ${VCM_ROOT}/src/io/pcd_reader.cpp
    ${VCM_ROOT}/src/io/lzf.cpp
    ${VCM_ROOT}/src/io/las_reader.cpp)
set(VCM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# The readers once, instrumented for coverage (fuzzer-no-link: libFuzzer's main comes with each target).
add_library(vcm_readers STATIC ${VCM_READER_SOURCES})
target_include_directories(vcm_readers PUBLIC ${VCM_ROOT}/include PRIVATE ${VCM_ROOT}/src)
target_link_libraries(vcm_readers PUBLIC Eigen3::Eigen)
target_compile_options(vcm_readers PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                                           -fno-omit-frame-pointer)

foreach(format ply xyz csv off pcd las)
  add_executable(fuzz_read_${format} fuzz_read_${format}.cpp)
  target_link_libraries(fuzz_read_${format} PRIVATE vcm_readers)
  target_compile_options(fuzz_read_${format} PRIVATE ${VCM_FUZZ_FLAGS})
  target_link_options(fuzz_read_${format} PRIVATE ${VCM_FUZZ_FLAGS})
endforeach()
