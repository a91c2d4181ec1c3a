// fuzz/fuzz_read_csv.cpp — libFuzzer target: arbitrary bytes as a .csv file (fuzz_read_file.h).
#include "fuzz_read_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vcm::fuzz::read_as_file(data, size, ".csv");
}
