// src/common/version.cpp — see include/vcm/version.h. VCM_VERSION comes from the CMake project
// (the library's compile definitions); the rest is read from the headers built against and from
// this CPU.
#include "vcm/version.h"

#include "common/simd.h"

#include <CGAL/version.h>
#include <Eigen/Core>
#include <oneapi/tbb/version.h>

#ifndef VCM_VERSION
#error "VCM_VERSION must be defined by the build (CMakeLists.txt: the project's VERSION)"
#endif

namespace vcm {
namespace {

const char* simd_name(detail::SimdWidth width) {
  switch (width) {
    case detail::SimdWidth::Avx512: return "AVX-512 (8 doubles per register)";
    case detail::SimdWidth::Avx2: return "AVX2 (4 doubles per register)";
    case detail::SimdWidth::Sse2: break;
  }
  return VCM_X86_SIMD ? "SSE2 (2 doubles per register)" : "portable two-lane vectors (not x86)";
}

}  // namespace

std::string version() { return VCM_VERSION; }

std::string build_description(std::string_view mpi) {
  std::string text = "vcm " + version() + "\n";
  text += "  SIMD kernels: " + std::string(simd_name(detail::widest_simd())) + " on this CPU\n";
  text += "  MPI: " + std::string(mpi) + "\n";
  text += "  Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
          std::to_string(EIGEN_MINOR_VERSION) + ", CGAL " + CGAL_VERSION_STR + ", oneTBB " + TBB_VERSION_STRING + "\n";
  text += "  licence: GPL-3.0-or-later (CGAL's Triangulation_3 is GPL); no warranty";
  return text;
}

}  // namespace vcm
