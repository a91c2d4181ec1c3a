// apps/vcm/huge_pages.cpp — see huge_pages.h.
//
// `vcm estimate` on the 1M icosahedron cloud, R = 0.2, r = 0.1, three alternating runs: page
// faults 247k → 130k and wall 18.3/18.4/19.5 s → 17.8/17.8/19.2 s against the global operator
// new that advised only the blocks of 4 MiB and more (Eigen's arrays come from malloc, not from
// operator new); 440k faults without either.
#include "huge_pages.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace vcm::cli {

void run_with_huge_pages(char** argv) {
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, kTunable) != nullptr) return;
  // Tunables are colon-separated: keep the user's, add ours.
  std::string value = tunables != nullptr && *tunables != '\0' ? std::string(tunables) + ":" : std::string();
  value += std::string(kTunable) + "=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure: go on as we are
}

}  // namespace vcm::cli
