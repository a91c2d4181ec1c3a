// fuzz/fuzz_read_ply.cpp — libFuzzer target: arbitrary bytes as a .ply file (fuzz_read_file.h).
#include "fuzz_read_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vcm::fuzz::read_as_file(data, size, ".ply");
}
