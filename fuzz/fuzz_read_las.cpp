// fuzz/fuzz_read_las.cpp — libFuzzer target: arbitrary bytes as a .las file (fuzz_read_file.h),
// which reaches the LAS header checks (signature, version, header size, offset to point data,
// point format and record length, scales, the legacy and 64-bit point counts) and the point
// records.
#include "fuzz_read_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vcm::fuzz::read_as_file(data, size, ".las");
}
