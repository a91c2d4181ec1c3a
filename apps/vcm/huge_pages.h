// apps/vcm/huge_pages.h — the `vcm` program's memory on transparent huge pages.
//
// A 1M-point run allocates and frees arrays of tens of MB at every stage (matrices, neighbour
// lists, trees, the output table): glibc maps each of them fresh from the kernel, which faults
// them in 4 KiB at a time. glibc's tunable glibc.malloc.hugetlb=1 makes malloc ask for
// transparent huge pages (madvise MADV_HUGEPAGE, honoured where
// /sys/kernel/mm/transparent_hugepage/enabled is "madvise" or "always"), so they fault in 2 MiB
// at a time, with fewer TLB misses. A tunable is read only when a process starts, hence the
// re-execution. Only this program does it: the library leaves memory to its host.
#pragma once

namespace vcm::cli {

/// Re-executes this program (/proc/self/exe, same arguments) with glibc.malloc.hugetlb=1 added
/// to GLIBC_TUNABLES, unless that variable already names the tunable: the re-executed run, or a
/// user who chose a value (glibc.malloc.hugetlb=0 runs in place, e.g. under valgrind, which does
/// not follow an exec unless --trace-children=yes). Returns only when the program goes on in
/// place: the tunable was already named, or the exec failed (no /proc), which changes nothing
/// but the speed.
void run_with_huge_pages(char** argv);

}  // namespace vcm::cli
