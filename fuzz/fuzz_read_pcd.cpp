// fuzz/fuzz_read_pcd.cpp — libFuzzer target: arbitrary bytes as a .pcd file (fuzz_read_file.h),
// which reaches the PCD header parser, the ASCII and binary bodies and the LZF decoder of
// binary_compressed.
#include "fuzz_read_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vcm::fuzz::read_as_file(data, size, ".pcd");
}
