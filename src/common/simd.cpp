// src/common/simd.cpp — see simd.h.
#include "common/simd.h"

namespace vcm::detail {
namespace {

SimdWidth detect_widest_simd() {
#if VCM_X86_SIMD
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return SimdWidth::Avx512;
  if (__builtin_cpu_supports("avx2")) return SimdWidth::Avx2;
#endif
  return SimdWidth::Sse2;  // off x86: the portable two-lane version (simd.h)
}

}  // namespace

SimdWidth widest_simd() {
  static const SimdWidth widest = detect_widest_simd();
  return widest;
}

std::vector<SimdWidth> supported_simd_widths() {
  std::vector<SimdWidth> widths{SimdWidth::Sse2};
  if (widest_simd() != SimdWidth::Sse2) widths.push_back(SimdWidth::Avx2);
  if (widest_simd() == SimdWidth::Avx512) widths.push_back(SimdWidth::Avx512);
  return widths;
}

}  // namespace vcm::detail
