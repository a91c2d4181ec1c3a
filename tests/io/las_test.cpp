// tests/io/las_test.cpp — LAS (src/io/las_reader.cpp, las_writer.cpp): files built byte by byte
// here, by an encoder of the tests' own that follows the ASPRS LAS 1.4 R15 specification (not the
// writer under test), for versions 1.0 to 1.4 and point formats 0 to 10 with a VLR and extra
// bytes, read as the same points as the .xyz of their decoded coordinates; the 64-bit point
// count of 1.4; the refusal of LAZ; hostile headers, each answered by an InputError that names
// the file; the writer's LAS 1.4 / format 6 / Extra Bytes output parsed field by field here; and
// `vcm estimate` on .las input and output.
#include "support/file_test.h"
#include "support/run_cli.h"
#include "support/shapes.h"
#include "vcm/errors.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// ---- the tests' own LAS encoder (LAS 1.4 R15 §2.4 header, §2.5 VLR, §2.6 point records) ----

/// Bytes of the fields of Point Data Record Formats 0 to 10 (§2.6.1-2.6.11).
constexpr std::array<std::size_t, 11> format_bytes{20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

/// The standard header size of LAS 1.minor.
std::size_t standard_header_size(unsigned minor) {
  return minor == 4 ? 375 : minor == 3 ? 235 : 227;
}

template <class Scalar>
void put(std::string& bytes, std::size_t at, Scalar value) {
  std::array<char, sizeof(Scalar)> raw = std::bit_cast<std::array<char, sizeof(Scalar)>>(value);
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw.begin(), raw.end());
  bytes.replace(at, sizeof(Scalar), raw.data(), sizeof(Scalar));
}

template <class Scalar>
Scalar get(const std::string& bytes, std::size_t at) {
  std::array<char, sizeof(Scalar)> raw{};
  std::memcpy(raw.data(), bytes.data() + at, sizeof(Scalar));
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw.begin(), raw.end());
  return std::bit_cast<Scalar>(raw);
}

/// What a test LAS file holds.
struct TestLas {
  unsigned minor = 2;
  unsigned format = 0;
  std::size_t extra_record_bytes = 7;  //!< record length = the format's bytes + these
  std::size_t extra_header_bytes = 0;  //!< Header Size = the standard size + these
  bool with_vlr = true;                //!< one VLR of 10 bytes between header and points
  std::array<double, 3> scale{0.001, 0.001, 0.001};
  std::array<double, 3> offset{500000.0, 4000000.0, 0.0};
  std::vector<std::array<std::int32_t, 3>> records;
  std::optional<std::uint32_t> legacy_count;  //!< default: #records, 0 for formats 6-10
  std::optional<std::uint64_t> count_14;      //!< default (1.4 only): #records
};

/// The coordinate that record `point` holds on `axis`: value × scale + offset.
double coordinate(const TestLas& las, std::size_t point, std::size_t axis) {
  return static_cast<double>(las.records[point][axis]) * las.scale[axis] + las.offset[axis];
}

std::string encode(const TestLas& las) {
  const std::size_t header_size = standard_header_size(las.minor) + las.extra_header_bytes;
  const std::size_t record_length = format_bytes[las.format & 0x3F] + las.extra_record_bytes;
  std::string vlr;
  if (las.with_vlr) {
    vlr.assign(54 + 10, '\0');
    vlr.replace(2, 8, "vcm_test");                // User ID, char[16]
    put(vlr, 18, std::uint16_t{42});              // Record ID
    put(vlr, 20, std::uint16_t{10});              // Record Length After Header
    vlr.replace(22, 13, "a test record");         // Description, char[32]
    vlr.replace(54, 10, "VVVVVVVVVV");
  }
  std::string bytes(header_size, '\0');
  bytes.replace(0, 4, "LASF");
  bytes[24] = 1;
  bytes[25] = static_cast<char>(las.minor);
  bytes.replace(26, 12, "test encoder");
  put(bytes, 94, static_cast<std::uint16_t>(header_size));
  put(bytes, 96, static_cast<std::uint32_t>(header_size + vlr.size()));
  put(bytes, 100, static_cast<std::uint32_t>(las.with_vlr ? 1 : 0));
  bytes[104] = static_cast<char>(las.format);
  put(bytes, 105, static_cast<std::uint16_t>(record_length));
  const std::size_t count = las.records.size();
  const bool legacy = (las.format & 0x3F) < 6;
  put(bytes, 107, las.legacy_count.value_or(legacy ? static_cast<std::uint32_t>(count) : 0));
  for (std::size_t axis = 0; axis < 3; ++axis) {
    put(bytes, 131 + 8 * axis, las.scale[axis]);
    put(bytes, 155 + 8 * axis, las.offset[axis]);
    double low = 0.0;
    double high = 0.0;
    for (std::size_t point = 0; point < count; ++point) {
      const double value = coordinate(las, point, axis);
      low = point == 0 ? value : std::min(low, value);
      high = point == 0 ? value : std::max(high, value);
    }
    put(bytes, 179 + 16 * axis, high);
    put(bytes, 187 + 16 * axis, low);
  }
  if (las.minor >= 4) put(bytes, 247, las.count_14.value_or(count));
  bytes += vlr;
  for (std::size_t point = 0; point < count; ++point) {
    // Every byte after X Y Z is noise that the reader must skip.
    std::string record(record_length, static_cast<char>(0xA5 ^ point));
    for (std::size_t axis = 0; axis < 3; ++axis) put(record, 4 * axis, las.records[point][axis]);
    bytes += record;
  }
  return bytes + "EVLRs or anything else may follow";
}

/// count records spread over the int32 range, with its extremes in the first points.
std::vector<std::array<std::int32_t, 3>> some_records(std::size_t count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_int_distribution<std::int32_t> any(std::numeric_limits<std::int32_t>::min(),
                                                  std::numeric_limits<std::int32_t>::max());
  std::vector<std::array<std::int32_t, 3>> records(count);
  for (auto& record : records) record = {any(generator), any(generator), any(generator)};
  constexpr std::int32_t lowest = std::numeric_limits<std::int32_t>::min();
  constexpr std::int32_t highest = std::numeric_limits<std::int32_t>::max();
  records[0] = {lowest, 0, highest};
  records[1] = {highest, -1, 1};
  return records;
}

/// Each test gets its own empty folder (support/file_test.h).
class Las : public vcm::testing::FileTest {
 protected:
  Las() : FileTest("las") {}

  /// The decoded points of las as an .xyz file, 17 significant digits: the reference.
  std::string write_xyz(const std::string& name, const TestLas& las) const {
    std::string text;
    for (std::size_t point = 0; point < las.records.size(); ++point) {
      for (std::size_t axis = 0; axis < 3; ++axis) {
        char number[40];
        std::snprintf(number, sizeof(number), "%.17g", coordinate(las, point, axis));
        text += (axis == 0 ? "" : " ") + std::string(number);
      }
      text += "\n";
    }
    return write_file(name, text);
  }

  /// Writes contents to bad.las, reads it, and expects one InputError line holding the path
  /// followed by what_follows.
  void expect_error(const std::string& contents, const std::string& what_follows) const {
    expect_error_in("bad.las", contents, what_follows);
  }
};

void expect_same_points(const vcm::PointCloud& las, const vcm::PointCloud& xyz) {
  ASSERT_EQ(las.positions.rows(), xyz.positions.rows());
  EXPECT_TRUE(las.extra_names.empty());
  EXPECT_EQ(las.extra_values.cols(), 0);
  for (Eigen::Index row = 0; row < xyz.positions.rows(); ++row) {
    for (Eigen::Index axis = 0; axis < 3; ++axis) {
      const double expected = xyz.positions(row, axis);
      EXPECT_NEAR(las.positions(row, axis), expected, 1e-9 * std::fabs(expected))
          << "point " << row << " axis " << axis;
    }
  }
}

// ---- reading ----------------------------------------------------------------------------------

TEST_F(Las, EveryVersionAndPointFormatReadsAsTheSamePointsAsXyz) {
  struct Case {
    unsigned minor;
    unsigned format;
  };
  const std::vector<Case> cases{{0, 1}, {1, 0}, {2, 0}, {2, 1}, {2, 3}, {3, 3}, {3, 5},
                                {4, 0}, {4, 1}, {4, 3}, {4, 6}, {4, 7}, {4, 8}, {4, 10}};
  unsigned seed = 1;
  for (const Case& c : cases) {
    SCOPED_TRACE("LAS 1." + std::to_string(c.minor) + " format " + std::to_string(c.format));
    TestLas las;
    las.minor = c.minor;
    las.format = c.format;
    las.records = some_records(40, seed);
    if (seed % 2 == 0) {  // other scales and offsets, one per axis
      las.scale = {0.01, 0.0025, 1e-7};
      las.offset = {-123.5, 4e6, 1e3};
    }
    las.extra_record_bytes = seed % 3 == 0 ? 0 : 3 * seed;
    ++seed;
    write_file("cloud.las", encode(las));
    write_xyz("cloud.xyz", las);
    expect_same_points(vcm::read_point_cloud(path_of("cloud.las")),
                       vcm::read_point_cloud(path_of("cloud.xyz")));
  }
}

TEST_F(Las, LongerHeaderNoVlrAndAnyCaseExtension) {
  TestLas las;
  las.minor = 1;
  las.format = 2;
  las.extra_header_bytes = 13;  // application bytes after the standard header (LAS 1.0-1.3)
  las.extra_record_bytes = 0;
  las.with_vlr = false;
  las.records = some_records(5, 7);
  write_file("CLOUD.LAS", encode(las));
  write_xyz("cloud.xyz", las);
  expect_same_points(vcm::read_point_cloud(path_of("CLOUD.LAS")),
                     vcm::read_point_cloud(path_of("cloud.xyz")));
}

TEST_F(Las, Las14TakesThe64BitCountWhereItIsSet) {
  TestLas las;
  las.minor = 4;
  las.format = 6;
  las.records = some_records(30, 3);
  las.legacy_count = 0;  // format 6: no legacy count
  write_file("a.las", encode(las));
  EXPECT_EQ(vcm::read_point_cloud(path_of("a.las")).positions.rows(), 30);

  las.format = 1;  // a 1.4 writer that filled the legacy count only
  las.legacy_count = 30;
  las.count_14 = 0;
  write_file("b.las", encode(las));
  EXPECT_EQ(vcm::read_point_cloud(path_of("b.las")).positions.rows(), 30);

  las.legacy_count = 0;  // fewer points announced than stored: the first 25 are read
  las.count_14 = 25;
  write_file("c.las", encode(las));
  EXPECT_EQ(vcm::read_point_cloud(path_of("c.las")).positions.rows(), 25);

  // Before 1.4 the bytes at 247 belong to the application's header extension, not a count.
  TestLas old;
  old.minor = 2;
  old.records = some_records(12, 4);
  old.extra_header_bytes = 375 - 227;
  std::string bytes = encode(old);
  put(bytes, 247, std::uint64_t{1} << 40);
  write_file("d.las", bytes);
  EXPECT_EQ(vcm::read_point_cloud(path_of("d.las")).positions.rows(), 12);
}

TEST_F(Las, LazIsRefusedWithHowToDecompressIt) {
  TestLas las;
  las.records = some_records(10, 5);
  for (const std::string stem : {"scan", "SCAN", "missing"}) {
    const std::string name = stem == "SCAN" ? "SCAN.LAZ" : stem + ".laz";
    SCOPED_TRACE(name);
    if (stem != "missing") write_file(name, encode(las));
    const std::string message = error_of(name);
    EXPECT_EQ(message, path_of(name) + ": LAZ is compressed LAS, which vcm does not read: "
                                       "decompress it first, e.g. laszip -i " + name + " -o " +
                           stem + ".las or pdal translate " + name + " " + stem + ".las");
  }
  // A LAS whose point format byte carries LASzip's compression bit (7, or 6) is LAZ too.
  for (const unsigned format_byte : {0x80U | 3U, 0x40U | 6U, 0xFFU}) {
    SCOPED_TRACE(format_byte);
    std::string bytes = encode(las);
    bytes[104] = static_cast<char>(format_byte);
    char hex[8];
    std::snprintf(hex, sizeof(hex), "0x%02X", format_byte);
    expect_error(bytes, std::string(": point data record format ") + hex +
                            " has the LASzip compression bit set: LAZ is compressed LAS");
    EXPECT_NE(error_of("bad.las").find("laszip -i bad.las -o bad_decompressed.las or pdal "
                                       "translate bad.las bad_decompressed.las"),
              std::string::npos);
  }
}

TEST_F(Las, HostileHeadersNameTheFile) {
  TestLas las;
  las.minor = 2;
  las.format = 1;
  las.records = some_records(40, 6);
  const std::string good = encode(las);
  las.minor = 4;
  las.format = 7;
  const std::string good_14 = encode(las);
  const auto with = [](std::string bytes, auto&&... pokes) {
    (pokes(bytes), ...);
    return bytes;
  };
  const auto set_u8 = [](std::size_t at, unsigned value) {
    return [=](std::string& bytes) { bytes[at] = static_cast<char>(value); };
  };
  const auto set_u16 = [](std::size_t at, unsigned value) {
    return [=](std::string& bytes) { put(bytes, at, static_cast<std::uint16_t>(value)); };
  };
  const auto set_u32 = [](std::size_t at, std::uint32_t value) {
    return [=](std::string& bytes) { put(bytes, at, value); };
  };
  const auto set_u64 = [](std::size_t at, std::uint64_t value) {
    return [=](std::string& bytes) { put(bytes, at, value); };
  };
  const auto set_double = [](std::size_t at, double value) {
    return [=](std::string& bytes) { put(bytes, at, value); };
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  expect_error("", ": truncated header: the file has 0 bytes, a LAS header at least 227");
  expect_error("LA", ": truncated header: the file has 2 bytes");
  expect_error(good.substr(0, 100), ": truncated header: the file has 100 bytes");
  expect_error(good_14.substr(0, 300),
               ": truncated header: the file has 300 bytes, the LAS 1.4 header 375");
  expect_error("LASG" + good.substr(4), ": not a LAS file: the signature is 'LASG', not 'LASF'");
  expect_error("ply\nformat ascii 1.0\n", ": not a LAS file: the signature is 'ply\\x0A'");
  expect_error(with(good, set_u8(24, 2), set_u8(25, 0)), ": unsupported LAS version 2.0");
  expect_error(with(good, set_u8(25, 5)), ": unsupported LAS version 1.5 (vcm reads 1.0 to 1.4)");
  expect_error(with(good, set_u16(94, 200)),
               ": header size 200 is smaller than the LAS 1.2 header (227 bytes)");
  expect_error(with(good_14, set_u16(94, 235)),
               ": header size 235 is smaller than the LAS 1.4 header (375 bytes)");
  expect_error(with(good, set_u16(94, 65535)),
               ": truncated header: header size 65535, the file has");
  expect_error(with(good, set_u32(96, 100)),
               ": offset to point data 100 lies inside the header (227 bytes)");
  expect_error(with(good, set_u32(96, 4000000000U)),
               ": offset to point data 4000000000 lies past the end of the file");
  expect_error(with(good, set_u8(104, 11)),
               ": unsupported point data record format 11 (LAS defines 0 to 10)");
  expect_error(with(good, set_u8(104, 63)), ": unsupported point data record format 63");
  expect_error(with(good, set_u16(105, 27)),
               ": point data record length 27 is smaller than the 28 bytes of point data record "
               "format 1");
  expect_error(with(good_14, set_u16(105, 30)),
               ": point data record length 30 is smaller than the 36 bytes of point data record "
               "format 7");
  expect_error(with(good, set_u16(105, 0)), ": point data record length 0 is smaller");
  expect_error(with(good, set_double(131, 0.0)), ": X scale factor is 0 (must be finite, not 0)");
  expect_error(with(good, set_double(139, nan)), ": Y scale factor is nan");
  expect_error(with(good, set_double(147, -inf)), ": Z scale factor is -inf");
  expect_error(with(good, set_double(171, nan)), ": Z offset is not finite");
  // More points than the file holds, up to counts no allocation could satisfy.
  expect_error(with(good, set_u32(107, 41)),
               ": truncated point data: the header says 41 points of 35 bytes from byte 291, "
               "the file holds 40");
  expect_error(with(good, set_u32(107, 0xFFFFFFFFU)),
               ": truncated point data: the header says 4294967295 points");
  expect_error(with(good_14, set_u64(247, std::uint64_t{1} << 63)),
               ": truncated point data: the header says 9223372036854775808 points");
  expect_error(with(good, set_u32(107, 0)), ": no points");
  expect_error(with(good, set_u32(107, 3)), ": 3 points, at least 4 are needed");
  expect_error(with(good_14, set_u32(107, 39)),
               ": the legacy point count 39 differs from the LAS 1.4 point count 40");
  // Finite scale and offset, but a coordinate beyond the double range.
  expect_error(with(good, set_double(131, 1e300)),
               ": point 1 of 40: coordinate is not finite (-inf)");
  EXPECT_EQ(error_of("bad.las").find("\n"), std::string::npos);
}

// ---- writing ------------------------------------------------------------------------------------

/// The tests' own reading of what the writer wrote.
struct ParsedLas {
  std::string bytes;
  std::array<double, 3> scale{};
  std::array<double, 3> offset{};
  std::size_t point_offset = 0;
  std::size_t record_length = 0;
  std::uint64_t count = 0;
};

ParsedLas parse_header(const std::string& bytes) {
  ParsedLas las;
  las.bytes = bytes;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    las.scale[axis] = get<double>(bytes, 131 + 8 * axis);
    las.offset[axis] = get<double>(bytes, 155 + 8 * axis);
  }
  las.point_offset = get<std::uint32_t>(bytes, 96);
  las.record_length = get<std::uint16_t>(bytes, 105);
  las.count = get<std::uint64_t>(bytes, 247);
  return las;
}

std::string read_bytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

/// Whether a and b differ by at most half a grid step, plus the rounding of the doubles involved.
bool within_half_step(double written, double read, double scale) {
  const double slack = 1e-12 * scale + 4 * std::numeric_limits<double>::epsilon() *
                                           std::max(std::fabs(written), std::fabs(read));
  return std::fabs(written - read) <= scale / 2 + slack;
}

/// Today (UTC) as LAS writes it: {day of the year, 1 = January 1; year}.
std::array<unsigned, 2> today_as_day_and_year() {
  using namespace std::chrono;
  const auto today = floor<days>(system_clock::now());
  const year_month_day date(today);
  const auto day = (today - sys_days(date.year() / January / 1)).count() + 1;
  return {static_cast<unsigned>(day), static_cast<unsigned>(static_cast<int>(date.year()))};
}

TEST_F(Las, WritesLas14Format6WithEveryOtherColumnAsExtraBytes) {
  const std::vector<vcm::OutputColumn> columns{
      {"x"},  {"y"},  {"z"},          {"nx"},  {"ny"},           {"nz"},   {"l1"},
      {"l2"}, {"l3"}, {"edge_score"}, {"k1"},  {"edge", true},   {"mean_abs_curvature"},
      {"corner", true}, {"boundary", true}};
  const Eigen::Index rows = 2500;  // several write blocks
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd values(rows, static_cast<Eigen::Index>(columns.size()));
  for (Eigen::Index row = 0; row < rows; ++row) {
    values(row, 0) = 500000.0 + 1000.0 * uniform(generator);  // UTM-like metres
    values(row, 1) = 4000000.0 + 800.0 * uniform(generator);
    values(row, 2) = 100.0 + 30.0 * uniform(generator);
    for (Eigen::Index column = 3; column < values.cols(); ++column) {
      values(row, column) = columns[static_cast<std::size_t>(column)].integer
                                ? static_cast<double>((row + column) % 2)
                                : uniform(generator) * std::pow(10.0, column - 8);
    }
  }
  values(0, 6) = std::numeric_limits<double>::quiet_NaN();
  values(1, 6) = -std::numeric_limits<double>::max();
  values(2, 6) = std::numeric_limits<double>::denorm_min();
  values(3, 11) = -2147483648.0;
  const auto before = today_as_day_and_year();
  vcm::write_point_cloud(path_of("out.las"), columns, values);
  const auto after = today_as_day_and_year();
  const ParsedLas las = parse_header(read_bytes(path_of("out.las")));
  const std::string& bytes = las.bytes;

  // Public Header Block (§2.4).
  ASSERT_GE(bytes.size(), 375U);
  EXPECT_EQ(bytes.substr(0, 4), "LASF");
  EXPECT_EQ(get<std::uint16_t>(bytes, 6), 1U << 4);  // WKT, as point formats 6-10 require
  EXPECT_EQ(bytes[24], 1);
  EXPECT_EQ(bytes[25], 4);
  EXPECT_EQ(std::string(bytes.c_str() + 58), "vcm " VCM_PROJECT_VERSION);
  const std::array<unsigned, 2> created{get<std::uint16_t>(bytes, 90),
                                        get<std::uint16_t>(bytes, 92)};
  EXPECT_TRUE(created == before || created == after) << created[0] << " " << created[1];
  EXPECT_EQ(get<std::uint16_t>(bytes, 94), 375U);
  const std::size_t extras = columns.size() - 3;
  EXPECT_EQ(las.point_offset, 375 + 54 + 192 * extras);
  EXPECT_EQ(get<std::uint32_t>(bytes, 100), 1U);
  EXPECT_EQ(bytes[104], 6);
  EXPECT_EQ(las.record_length, 30U + 8 * 9 + 4 * 3);
  EXPECT_EQ(get<std::uint32_t>(bytes, 107), 0U);  // legacy counts: 0 for format 6
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(get<std::uint32_t>(bytes, 111 + 4 * i), 0U);
  EXPECT_EQ(get<std::uint64_t>(bytes, 227), 0U);  // no waveform data
  EXPECT_EQ(get<std::uint64_t>(bytes, 235), 0U);  // no EVLR
  EXPECT_EQ(get<std::uint32_t>(bytes, 243), 0U);
  EXPECT_EQ(las.count, static_cast<std::uint64_t>(rows));
  EXPECT_EQ(get<std::uint64_t>(bytes, 255), static_cast<std::uint64_t>(rows));  // all return 1
  EXPECT_EQ(bytes.size(), las.point_offset + static_cast<std::size_t>(rows) * las.record_length);

  // Scale: one power of ten, fine enough for about 2^-31 of the extent; offsets round numbers.
  EXPECT_EQ(las.scale[0], las.scale[1]);
  EXPECT_EQ(las.scale[0], las.scale[2]);
  const double exponent = std::log10(las.scale[0]);
  EXPECT_NEAR(exponent, std::round(exponent), 1e-12);
  EXPECT_LE(las.scale[0], 2000.0 * 1.8e-9 * 2);
  EXPECT_EQ(las.scale[0], 1e-6);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(las.offset[axis], std::round(las.offset[axis] / 10.0) * 10.0) << las.offset[axis];
  }

  // The Extra Bytes VLR (§2.5, §4.3): one descriptor per column after x y z.
  const std::size_t vlr = 375;
  EXPECT_EQ(get<std::uint16_t>(bytes, vlr), 0U);
  EXPECT_EQ(std::string(bytes.c_str() + vlr + 2), "LASF_Spec");
  EXPECT_EQ(get<std::uint16_t>(bytes, vlr + 18), 4U);
  EXPECT_EQ(get<std::uint16_t>(bytes, vlr + 20), 192U * extras);
  std::vector<std::size_t> field_at;  // byte of each extra field within a record
  std::size_t at = 30;
  for (std::size_t field = 0; field < extras; ++field) {
    const std::size_t descriptor = vlr + 54 + 192 * field;
    const vcm::OutputColumn& column = columns[field + 3];
    SCOPED_TRACE(column.name);
    EXPECT_EQ(bytes[descriptor], 0);
    EXPECT_EQ(bytes[descriptor + 1], 0);
    EXPECT_EQ(static_cast<unsigned char>(bytes[descriptor + 2]), column.integer ? 6 : 10);
    EXPECT_EQ(bytes[descriptor + 3], 0);  // options: no no_data, min, max, scale, offset
    EXPECT_EQ(std::string(bytes.c_str() + descriptor + 4), column.name);
    const std::string rest = bytes.substr(descriptor + 36, 192 - 36);
    EXPECT_EQ(rest, std::string(rest.size(), '\0'));
    field_at.push_back(at);
    at += column.integer ? 4 : 8;
  }

  // The records: X Y Z on the grid, return 1 of 1, the rest of format 6 zero, then the values.
  const vcm::PointCloud cloud = vcm::read_point_cloud(path_of("out.las"));
  ASSERT_EQ(cloud.positions.rows(), rows);
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 3> low{inf, inf, inf};
  std::array<double, 3> high{-inf, -inf, -inf};
  for (Eigen::Index row = 0; row < rows; ++row) {
    const std::size_t record = las.point_offset + static_cast<std::size_t>(row) * las.record_length;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double decoded =
          get<std::int32_t>(bytes, record + 4 * axis) * las.scale[axis] + las.offset[axis];
      EXPECT_EQ(cloud.positions(row, axis), decoded);
      EXPECT_TRUE(within_half_step(values(row, axis), decoded, las.scale[axis]))
          << "row " << row << " axis " << axis << ": " << values(row, axis) << " read " << decoded;
      low[axis] = std::min(low[axis], decoded);
      high[axis] = std::max(high[axis], decoded);
    }
    EXPECT_EQ(bytes.substr(record + 12, 2), std::string(2, '\0'));
    EXPECT_EQ(bytes[record + 14], 0x11);
    EXPECT_EQ(bytes.substr(record + 15, 15), std::string(15, '\0'));
    for (std::size_t field = 0; field < extras; ++field) {
      const auto column = static_cast<Eigen::Index>(field + 3);
      const double stored = columns[field + 3].integer
                                ? get<std::int32_t>(bytes, record + field_at[field])
                                : get<double>(bytes, record + field_at[field]);
      EXPECT_TRUE(same_bits(stored, values(row, column)))
          << "row " << row << " " << columns[field + 3].name;
    }
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {  // Max X, Min X, Max Y, ...
    EXPECT_EQ(get<double>(bytes, 179 + 16 * axis), high[axis]);
    EXPECT_EQ(get<double>(bytes, 187 + 16 * axis), low[axis]);
  }
}

TEST_F(Las, CoordinatesColumnsAreFoundByName) {
  const std::vector<vcm::OutputColumn> columns{
      {"edge_score"}, {"y"}, {"label", true}, {"z"}, {"x"}};
  Eigen::MatrixXd values(4, 5);
  values << 0.5, 2, 7, 3, 1,   //
      0.25, 20, 8, 30, 10,     //
      0.125, 200, 9, 300, 100,  //
      0.0625, 0.5, 10, -3, -1;
  vcm::write_point_cloud(path_of("out.las"), columns, values);
  const ParsedLas las = parse_header(read_bytes(path_of("out.las")));
  EXPECT_EQ(std::string(las.bytes.c_str() + 375 + 54 + 4), "edge_score");
  EXPECT_EQ(std::string(las.bytes.c_str() + 375 + 54 + 192 + 4), "label");
  EXPECT_EQ(las.record_length, 30U + 8 + 4);
  const vcm::PointCloud cloud = vcm::read_point_cloud(path_of("out.las"));
  for (Eigen::Index row = 0; row < 4; ++row) {
    EXPECT_TRUE(within_half_step(values(row, 4), cloud.positions(row, 0), las.scale[0]));
    EXPECT_TRUE(within_half_step(values(row, 1), cloud.positions(row, 1), las.scale[1]));
    EXPECT_TRUE(within_half_step(values(row, 3), cloud.positions(row, 2), las.scale[2]));
  }
}

TEST_F(Las, AwkwardCloudsKeepTheirPositionsToHalfAStep) {
  struct Case {
    const char* what;
    double centre;
    double extent;
    bool flat_z;
  };
  const std::vector<Case> cases{{"unit cube", 0.0, 1.0, false},
                                {"flat, z constant", 3.0, 10.0, true},
                                {"1e-9 wide at 1e-3", 1e-3, 1e-9, false},
                                {"around 1e7", 1e7, 1.0, false},
                                {"negative, 1e300 wide", -1e300, 1e300, false},
                                {"tiny, 1e-300 wide", 0.0, 1e-300, false},
                                {"one point repeated", 42.125, 0.0, false}};
  std::mt19937 generator(12);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  const std::vector<vcm::OutputColumn> columns{{"x"}, {"y"}, {"z"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Eigen::MatrixXd values(50, 3);
    for (Eigen::Index row = 0; row < values.rows(); ++row) {
      for (Eigen::Index axis = 0; axis < 3; ++axis) {
        values(row, axis) = c.centre + c.extent * uniform(generator);
      }
      if (c.flat_z) values(row, 2) = 12.5;
    }
    vcm::write_point_cloud(path_of("out.las"), columns, values);
    const ParsedLas las = parse_header(read_bytes(path_of("out.las")));
    const vcm::PointCloud cloud = vcm::read_point_cloud(path_of("out.las"));
    ASSERT_EQ(cloud.positions.rows(), values.rows());
    if (c.extent > 1e-290) {
      EXPECT_LE(las.scale[0] / 2, 1.8e-9 * c.extent) << las.scale[0];  // las_writer.h's bound
    }
    for (Eigen::Index row = 0; row < values.rows(); ++row) {
      for (Eigen::Index axis = 0; axis < 3; ++axis) {
        const double written = values(row, axis);
        const double read = cloud.positions(row, axis);
        EXPECT_TRUE(within_half_step(written, read, las.scale[0]))
            << written << " read " << read << " scale " << las.scale[0];
        if (c.extent == 0.0 || (c.flat_z && axis == 2)) EXPECT_EQ(read, written);
      }
    }
  }
}

TEST_F(Las, WhatLasCannotHoldIsInvalidArgument) {
  const Eigen::MatrixXd values = Eigen::MatrixXd::Ones(4, 4);
  const auto expect_invalid = [&](const std::vector<vcm::OutputColumn>& columns,
                                  const Eigen::MatrixXd& data, const std::string& text) {
    try {
      vcm::write_point_cloud(path_of("out.las"), columns, data);
      ADD_FAILURE() << "no std::invalid_argument for " << text;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(text), std::string::npos) << error.what();
    }
    EXPECT_TRUE(fs::is_empty(directory_));
  };
  expect_invalid({{"x"}, {"y"}, {"nx"}, {"ny"}}, values, "needs the columns x, y and z");
  expect_invalid({{"x"}, {"y"}, {"z"}, {std::string(33, 'a')}}, values, "longer than the 32 bytes");
  Eigen::MatrixXd not_finite = values;
  not_finite(2, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid({{"x"}, {"y"}, {"z"}, {"l1"}}, not_finite, "column 'y' holds NaN or infinity");
  std::vector<vcm::OutputColumn> many{{"x"}, {"y"}, {"z"}};
  for (int i = 0; i < 342; ++i) many.push_back({"f" + std::to_string(i)});
  expect_invalid(many, Eigen::MatrixXd::Zero(4, 345), "describes at most 341");
  // 32 bytes is the name field's size: allowed, without a terminating zero.
  vcm::write_point_cloud(path_of("out.las"), {{"x"}, {"y"}, {"z"}, {std::string(32, 'n')}}, values);
  EXPECT_EQ(read_bytes(path_of("out.las")).substr(375 + 54 + 4, 33), std::string(32, 'n') + '\0');
}

TEST_F(Las, WriteToMissingFolderIsAnOutputError) {
  EXPECT_THROW(vcm::write_point_cloud(path_of("missing/out.las"), {{"x"}, {"y"}, {"z"}},
                                      Eigen::MatrixXd::Ones(4, 3)),
               vcm::OutputError);
}

// ---- the command line ---------------------------------------------------------------------------

TEST_F(Las, CliEstimatesFromLasEqualThoseFromXyzAndWritesLas) {
  // A sphere of radius 20 m in UTM-like coordinates, on a 0.1 mm grid.
  const vcm::Points sphere = vcm::testing::sphere_points(600, 20.0, 3);
  TestLas las;
  las.minor = 4;
  las.format = 6;
  las.scale = {1e-4, 1e-4, 1e-4};
  las.offset = {500000.0, 4000000.0, 100.0};
  for (Eigen::Index row = 0; row < sphere.rows(); ++row) {
    std::array<std::int32_t, 3> record{};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      record[axis] = static_cast<std::int32_t>(std::lround(sphere(row, axis) / las.scale[axis]));
    }
    las.records.push_back(record);
  }
  write_file("in.las", encode(las));
  write_xyz("in.xyz", las);
  const auto estimate = [&](const std::string& input, const std::string& output) {
    const vcm::testing::RunResult run = vcm::testing::run_vcm(
        "estimate " + path_of(input) + " -o " + path_of(output) + " --threads 1");
    EXPECT_EQ(run.exit_code, 0) << run.output;
  };
  estimate("in.las", "from_las.csv");
  estimate("in.xyz", "from_xyz.csv");
  const std::string from_xyz = read_bytes(path_of("from_xyz.csv"));
  ASSERT_FALSE(from_xyz.empty());
  EXPECT_EQ(read_bytes(path_of("from_las.csv")), from_xyz);

  estimate("in.las", "out.las");
  const vcm::PointCloud out = vcm::read_point_cloud(path_of("out.las"));
  const vcm::PointCloud in = vcm::read_point_cloud(path_of("in.las"));
  ASSERT_EQ(out.positions.rows(), in.positions.rows());
  const ParsedLas parsed = parse_header(read_bytes(path_of("out.las")));
  EXPECT_LE(parsed.scale[0], 1e-6);
  EXPECT_LE((out.positions - in.positions).cwiseAbs().maxCoeff(), parsed.scale[0]);
  EXPECT_EQ(std::string(parsed.bytes.c_str() + 375 + 54 + 4), "nx");  // the first estimate

  const vcm::testing::RunResult laz =
      vcm::testing::run_vcm("estimate " + path_of("x.laz") + " -o " + path_of("out.ply"));
  EXPECT_EQ(laz.exit_code, 2) << laz.output;
  EXPECT_NE(laz.output.find(path_of("x.laz") + ": LAZ is compressed LAS"), std::string::npos)
      << laz.output;
  EXPECT_NE(laz.output.find("laszip -i"), std::string::npos) << laz.output;
  EXPECT_FALSE(fs::exists(path_of("out.ply")));
}

}  // namespace
