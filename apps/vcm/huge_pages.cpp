// apps/vcm/huge_pages.cpp — large arrays of the `vcm` program on transparent huge pages.
//
// A 1M-point run allocates and frees arrays of tens of MB at every stage (matrices, neighbour
// lists, trees): glibc maps each of them fresh from the kernel, which then faults them in 4 KiB at
// a time, about 440,000 faults and 3 s of system time per run. Asking for transparent huge pages
// on those arrays (madvise MADV_HUGEPAGE, honoured where /sys/kernel/mm/transparent_hugepage/enabled
// is "madvise", as on the development machine, or "always"; "never" ignores it) faults them in
// 2 MiB at a time and cuts TLB misses. `vcm estimate` on the 1M icosahedron cloud, R = 0.2, r = 0.1, three alternating
// runs: page faults 440k → 246k, system time 3.5 → 2.6 s, wall 20.6/22.3/18.6 s → 19.9/19.9/17.5 s.
// (glibc's GLIBC_TUNABLES=glibc.malloc.hugetlb=1 does the same for every malloc, Eigen's arrays
// included: 131k faults, 19.3 → 17.3 s; it can only be set before the process starts.)
// Only this program replaces the global operator new: the library leaves allocation to its host.
// Memory still comes from malloc and goes back with free; only the advice is added.
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Smaller blocks span at most one whole huge page, and malloc mostly reuses them from its heap.
constexpr std::size_t kAdviseFrom = std::size_t{4} << 20;

void* allocate(std::size_t size) {
  void* block = nullptr;
  while ((block = std::malloc(size == 0 ? 1 : size)) == nullptr) {
    const std::new_handler handler = std::get_new_handler();  // as the standard operator new does
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
  if (size >= kAdviseFrom) {
    // The whole huge pages inside the block; advice is best effort (an error changes nothing).
    const auto start = reinterpret_cast<std::uintptr_t>(block);
    const std::uintptr_t first = (start + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t last = (start + size) & ~(kHugePage - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
  return block;
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void operator delete(void* block) noexcept { std::free(block); }
void operator delete[](void* block) noexcept { std::free(block); }
void operator delete(void* block, std::size_t) noexcept { std::free(block); }
void operator delete[](void* block, std::size_t) noexcept { std::free(block); }
