// apps/vcm/huge_pages.cpp — see huge_pages.h.
//
// Why the tunable and not a replacement operator new: Eigen's arrays come from malloc, not from
// operator new, so only malloc's own huge-page mode reaches them (`vcm estimate` on the 1M
// icosahedron cloud, R = 0.2, r = 0.1: 130k page faults, against 247k advising only the
// operator-new blocks of 4 MiB and more, and 440k with neither).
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
