// src/common/simd.h — SIMD lanes for the hot kernels, one version per x86-64 instruction set
// (internal).
//
// The baseline x86-64 build has only SSE2. A kernel is written once over GCC vector extensions
// (`Lanes`: a whole register of doubles), compiled in one function per instruction set
// (__attribute__((target(...)))), and picked at run time by widest_simd(). Lanes never mix: a
// kernel keeps a fixed number of logical lanes (`kLogicalLanes` of its own) and sums them in a
// fixed order, so its results do not depend on the width. The library is built with
// -ffp-contract=off, so every product and sum is rounded as in the baseline build.
//
// Off x86 (VCM_X86_SIMD is 0) there is no run-time dispatch: only the portable two-lane version
// is compiled (plain GCC/Clang vector extensions, which any target lowers to its own registers or
// to scalar code), widest_simd() reports SimdWidth::Sse2 for it, and a kernel asked for a wider
// set runs that version (the same sums: the lanes never mix).
#pragma once

#if defined(__x86_64__) || defined(__i386__)
#define VCM_X86_SIMD 1
#else
#define VCM_X86_SIMD 0
#endif

#include <cstdint>
#include <vector>

namespace vcm::detail {

/// Doubles per SIMD register of the instruction set a kernel is compiled for (Sse2: also the
/// portable two-lane version off x86).
enum class SimdWidth { Sse2 = 2, Avx2 = 4, Avx512 = 8 };

/// The widest set this CPU runs (detected once).
SimdWidth widest_simd();

/// Every width this CPU runs, narrowest first (for tests).
std::vector<SimdWidth> supported_simd_widths();

// GCC ignores vector_size on a type that depends on a template parameter: one type per width.
using Lanes2 = double __attribute__((vector_size(16)));
using Lanes4 = double __attribute__((vector_size(32)));
using Lanes8 = double __attribute__((vector_size(64)));
using LaneMask2 = std::int64_t __attribute__((vector_size(16)));
using LaneMask4 = std::int64_t __attribute__((vector_size(32)));
using LaneMask8 = std::int64_t __attribute__((vector_size(64)));

}  // namespace vcm::detail
