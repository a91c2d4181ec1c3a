// include/vcm/version.h — which vcm this is and how it was built (`vcm --version`).
#pragma once

#include <string>
#include <string_view>

namespace vcm {

/// The library's version, "MAJOR.MINOR.PATCH" (the CMake project's VERSION).
[[nodiscard]] std::string version();

/// A few lines for `vcm --version`: the version, then the build: the SIMD width the kernels run
/// at on this CPU, the MPI line ("  MPI: " + mpi), and the versions of Eigen, CGAL and TBB. The
/// library never uses MPI: "no" is its own answer, and the vcm program passes the MPI it is
/// linked with ("Open MPI 4.1.4", for `mpirun -np K vcm estimate`) or "no".
[[nodiscard]] std::string build_description(std::string_view mpi = "no");

}  // namespace vcm
