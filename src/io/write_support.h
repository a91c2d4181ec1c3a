// src/io/write_support.h — the byte and text encodings the writers share (internal): little-endian
// binary fields (PLY binary_little_endian, PCD binary) and the shortest round-trip text (ASCII PLY,
// CSV, PCD ascii).
#pragma once

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

namespace vcm::detail {

/// Stores value's bytes at destination in little-endian order; returns the byte after them.
template <class Scalar>
char* store_little_endian(char* destination, Scalar value) {
  std::memcpy(destination, &value, sizeof(Scalar));
  if constexpr (std::endian::native == std::endian::big) {
    std::reverse(destination, destination + sizeof(Scalar));
  }
  return destination + sizeof(Scalar);
}

/// The shortest text that reads back to value; NaN as "nan" whatever its sign bit.
template <class Scalar>
char* format_number(char* destination, char* end, Scalar value) {
  if (std::isnan(value)) return std::copy_n("nan", 3, destination);
  return std::to_chars(destination, end, value).ptr;
}

}  // namespace vcm::detail
