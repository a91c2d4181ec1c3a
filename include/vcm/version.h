// include/vcm/version.h — which vcm this is and how it was built (`vcm --version`).
#pragma once

#include <string>

namespace vcm {

/// The library's version, "MAJOR.MINOR.PATCH" (the CMake project's VERSION).
[[nodiscard]] std::string version();

/// A few lines for `vcm --version`: the version, then the build: the SIMD width the kernels run
/// at on this CPU, whether MPI is compiled in, and the versions of Eigen, CGAL and TBB.
[[nodiscard]] std::string build_description();

}  // namespace vcm
