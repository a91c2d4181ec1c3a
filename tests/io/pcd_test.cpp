// tests/io/pcd_test.cpp — PCD (src/io/pcd_reader.cpp, pcd_writer.cpp) and its LZF decoder
// (src/io/lzf.cpp): round trips through write_point_cloud, every field type, size and count in
// every encoding, files written by Open3D 0.16 (tests/io/data/, made with
// o3d.io.write_point_cloud) against the same points in .xyz, NaN points of organized clouds, and
// hostile headers and bodies, each answered by an InputError that names the file.
#include "io/lzf.h"
#include "support/file_test.h"
#include "support/run_cli.h"
#include "vcm/errors.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path fixtures = fs::path(VCM_SOURCE_DIR) / "tests" / "io" / "data";

/// Each test gets its own empty folder (support/file_test.h).
class Pcd : public vcm::testing::FileTest {
 protected:
  Pcd() : FileTest("pcd") {}
  /// Writes contents to bad.pcd, reads it, and expects one InputError line holding the path
  /// followed by what_follows (":4: unknown TYPE 'D' ...").
  void expect_error(const std::string& contents, const std::string& what_follows) const {
    expect_error_in("bad.pcd", contents, what_follows);
  }
};

std::string read_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

template <class Scalar>
std::string little_endian(Scalar value) {
  std::array<char, sizeof(Scalar)> raw{};
  std::memcpy(raw.data(), &value, sizeof(Scalar));
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw.begin(), raw.end());
  return {raw.data(), raw.size()};
}

/// Valid LZF made of literal runs only (32 bytes at most each): what any decoder must accept.
std::string lzf_literals(const std::string& bytes) {
  std::string stream;
  for (std::size_t start = 0; start < bytes.size(); start += 32) {
    const std::size_t length = std::min<std::size_t>(32, bytes.size() - start);
    stream.push_back(static_cast<char>(length - 1));
    stream.append(bytes, start, length);
  }
  return stream;
}

/// A binary_compressed body: the two uint32 sizes, then the LZF data.
std::string compressed_body(const std::string& uncompressed) {
  const std::string lzf = lzf_literals(uncompressed);
  return little_endian(static_cast<std::uint32_t>(lzf.size())) +
         little_endian(static_cast<std::uint32_t>(uncompressed.size())) + lzf;
}

/// A PCD field for the tests' own writer: its header entries and every point's values.
struct TestField {
  std::string name;
  char type;
  int size;
  int count;
  std::vector<double> values;  //!< count values per point, point after point
};

std::string encode(char type, int size, double value) {
  if (type == 'F') {
    return size == 4 ? little_endian(static_cast<float>(value)) : little_endian(value);
  }
  switch (size * (type == 'I' ? 1 : -1)) {
    case 1:
      return little_endian(static_cast<std::int8_t>(value));
    case 2:
      return little_endian(static_cast<std::int16_t>(value));
    case 4:
      return little_endian(static_cast<std::int32_t>(value));
    case 8:
      return little_endian(static_cast<std::int64_t>(value));
    case -1:
      return little_endian(static_cast<std::uint8_t>(value));
    case -2:
      return little_endian(static_cast<std::uint16_t>(value));
    case -4:
      return little_endian(static_cast<std::uint32_t>(value));
    default:
      return little_endian(static_cast<std::uint64_t>(value));
  }
}

/// Exact text: integers without decimals, doubles with 17 significant digits, NaN as "nan".
std::string exact_text(double value) {
  if (std::isnan(value)) return "nan";
  std::array<char, 40> text{};
  std::snprintf(text.data(), text.size(), "%.17g", value);
  return text.data();
}

/// A PCD file of these fields in the given encoding ("ascii", "binary", "binary_compressed"),
/// WIDTH points, HEIGHT 1 unless height says otherwise.
std::string pcd_file(const std::vector<TestField>& fields, std::size_t points,
                     const std::string& encoding, std::size_t height = 1) {
  std::string names = "FIELDS";
  std::string sizes = "SIZE";
  std::string types = "TYPE";
  std::string counts = "COUNT";
  for (const TestField& field : fields) {
    names += " " + field.name;
    sizes += " " + std::to_string(field.size);
    types += std::string(" ") + field.type;
    counts += " " + std::to_string(field.count);
  }
  std::string text = "# .PCD v0.7 - made by pcd_test\nVERSION 0.7\n" + names + "\n" + sizes + "\n" +
                     types + "\n" + counts + "\nWIDTH " + std::to_string(points / height) +
                     "\nHEIGHT " + std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                     std::to_string(points) + "\nDATA " + encoding + "\n";
  if (encoding == "ascii") {
    for (std::size_t point = 0; point < points; ++point) {
      std::string line;
      for (const TestField& field : fields) {
        for (int element = 0; element < field.count; ++element) {
          line +=
              (line.empty() ? "" : " ") + exact_text(field.values[point * field.count + element]);
        }
      }
      text += line + "\n";
    }
    return text;
  }
  std::string data;
  if (encoding == "binary") {
    for (std::size_t point = 0; point < points; ++point) {
      for (const TestField& field : fields) {
        for (int element = 0; element < field.count; ++element) {
          data += encode(field.type, field.size, field.values[point * field.count + element]);
        }
      }
    }
    return text + data;
  }
  // binary_compressed: field after field, without the "_" padding fields.
  for (const TestField& field : fields) {
    if (field.name == "_") continue;
    for (const double value : field.values) data += encode(field.type, field.size, value);
  }
  return text + compressed_body(data);
}

/// x y z as F 4 of four points, for the header tests.
const std::string xyz_header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
const std::string four_ascii_points = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

// ---- writing, then reading back -----------------------------------------------------------

/// x y z and normals on a float grid (exact as F 4), the other columns arbitrary doubles.
Eigen::MatrixXd estimate_like_values(Eigen::Index rows) {
  std::mt19937 generator(20);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  Eigen::MatrixXd values(rows, 8);
  for (Eigen::Index row = 0; row < rows; ++row) {
    for (int column = 0; column < 6; ++column) {
      values(row, column) = static_cast<double>(static_cast<float>(100.0 * uniform(generator)));
    }
    values(row, 6) = uniform(generator) * std::pow(10.0, exponent(generator));
    values(row, 7) = static_cast<double>(row % 2);
  }
  values(1, 6) = std::numeric_limits<double>::denorm_min();
  values(2, 6) = -std::numeric_limits<double>::max();
  return values;
}
const std::vector<vcm::OutputColumn> estimate_columns{{"x"},  {"y"},  {"z"},  {"nx"},
                                                      {"ny"}, {"nz"}, {"l1"}, {"edge", true}};

void expect_round_trip(const vcm::PointCloud& cloud, const Eigen::MatrixXd& values) {
  ASSERT_EQ(cloud.positions.rows(), values.rows());
  EXPECT_EQ(cloud.positions, values.leftCols(3));
  ASSERT_EQ(cloud.extra_names, (std::vector<std::string>{"nx", "ny", "nz", "l1", "edge"}));
  for (Eigen::Index row = 0; row < values.rows(); ++row) {
    for (Eigen::Index column = 0; column < 5; ++column) {
      EXPECT_TRUE(same_bits(cloud.extra_values(row, column), values(row, column + 3)))
          << "row " << row << " column " << cloud.extra_names[std::size_t(column)];
    }
  }
}

TEST_F(Pcd, BinaryRoundTripKeepsEveryColumnExactly) {
  const Eigen::MatrixXd values = estimate_like_values(2500);  // several write blocks
  vcm::write_point_cloud(path_of("out.pcd"), estimate_columns, values);
  const std::string text = read_text(path_of("out.pcd"));
  EXPECT_NE(text.find("\nFIELDS x y z normal_x normal_y normal_z l1 edge\nSIZE 4 4 4 4 4 4 8 4\n"
                      "TYPE F F F F F F F I\nCOUNT 1 1 1 1 1 1 1 1\nWIDTH 2500\nHEIGHT 1\n"
                      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2500\nDATA binary\n"),
            std::string::npos)
      << text.substr(0, 400);
  EXPECT_EQ(text.size(), text.find("DATA binary\n") + 12 + 2500 * (6 * 4 + 8 + 4));
  expect_round_trip(vcm::read_point_cloud(path_of("out.pcd")), values);
}

TEST_F(Pcd, AsciiRoundTripKeepsEveryColumnExactlyAndWritesNan) {
  Eigen::MatrixXd values = estimate_like_values(50);
  values(3, 6) = std::numeric_limits<double>::quiet_NaN();
  values(4, 3) = -std::numeric_limits<double>::quiet_NaN();  // a normal: F 4, still "nan"
  vcm::WriteOptions ascii;
  ascii.ascii = true;
  vcm::write_point_cloud(path_of("OUT.PCD"), estimate_columns, values, ascii);
  const std::string text = read_text(path_of("OUT.PCD"));
  EXPECT_NE(text.find("\nDATA ascii\n"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 11 + 50);
  EXPECT_EQ(text.find("-nan"), std::string::npos);
  const vcm::PointCloud cloud = vcm::read_point_cloud(path_of("OUT.PCD"));
  EXPECT_TRUE(std::isnan(cloud.extra_values(3, 3)));
  EXPECT_TRUE(std::isnan(cloud.extra_values(4, 0)));
  values(3, 6) = cloud.extra_values(3, 3);  // NaN compared by bits: take the one read
  values(4, 3) = cloud.extra_values(4, 0);
  expect_round_trip(cloud, values);
}

TEST_F(Pcd, PositionsAndNormalsAreRoundedToFloatOthersStayDouble) {
  Eigen::MatrixXd values(4, 8);
  for (Eigen::Index row = 0; row < 4; ++row) {
    values.row(row) << 0.1 * row, 1.0 / 3.0, 1e6 + 0.1, 0.6, 0.8, std::sqrt(0.5), 0.1 * row, 1;
  }
  for (const bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    vcm::WriteOptions options;
    options.ascii = ascii;
    vcm::write_point_cloud(path_of("out.pcd"), estimate_columns, values, options);
    const vcm::PointCloud cloud = vcm::read_point_cloud(path_of("out.pcd"));
    const Eigen::MatrixXd positions = values.leftCols(3).cast<float>().cast<double>();
    const Eigen::MatrixXd normals = values.middleCols(3, 3).cast<float>().cast<double>();
    const Eigen::MatrixXd normals_read = cloud.extra_values.leftCols(3);
    const Eigen::VectorXd l1 = values.col(6);
    const Eigen::VectorXd l1_read = cloud.extra_values.col(3);
    EXPECT_EQ(cloud.positions, positions);
    EXPECT_EQ(normals_read, normals);
    EXPECT_EQ(l1_read, l1);  // F 8, exact
  }
}

TEST_F(Pcd, ColumnsGivingTheSameFieldAreInvalidArgument) {
  const std::vector<vcm::OutputColumn> clash{{"x"}, {"y"}, {"z"}, {"nx"}, {"normal_x"}};
  EXPECT_THROW(vcm::write_point_cloud(path_of("out.pcd"), clash, Eigen::MatrixXd::Zero(4, 5)),
               std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(directory_));
}

TEST_F(Pcd, WriteToMissingFolderIsAnOutputError) {
  EXPECT_THROW(
      vcm::write_point_cloud(path_of("missing/out.pcd"), estimate_columns, estimate_like_values(4)),
      vcm::OutputError);
}

// ---- files written by Open3D ----------------------------------------------------------------

TEST_F(Pcd, Open3dFilesReadAsTheSamePointsAsXyz) {
  const vcm::PointCloud xyz = vcm::read_point_cloud((fixtures / "open3d_points.xyz").string());
  ASSERT_EQ(xyz.positions.rows(), 300);
  for (const char* name :
       {"open3d_ascii.pcd", "open3d_binary.pcd", "open3d_binary_compressed.pcd"}) {
    SCOPED_TRACE(name);
    const vcm::PointCloud pcd = vcm::read_point_cloud((fixtures / name).string());
    EXPECT_EQ(pcd.positions, xyz.positions);
    EXPECT_EQ(pcd.extra_names, xyz.extra_names);  // normal_x normal_y normal_z → nx ny nz
    EXPECT_EQ(pcd.extra_values, xyz.extra_values);
  }
}

TEST_F(Pcd, Open3dFilesGiveTheSameEstimatesAsXyz) {
  const auto estimate = [&](const std::string& input, const std::string& output) {
    const vcm::testing::RunResult run = vcm::testing::run_vcm(
        "estimate " + (fixtures / input).string() + " -o " + path_of(output) + " --threads 1");
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return read_text(path_of(output));
  };
  const std::string from_xyz = estimate("open3d_points.xyz", "xyz.csv");
  ASSERT_FALSE(from_xyz.empty());
  EXPECT_EQ(estimate("open3d_ascii.pcd", "ascii.csv"), from_xyz);
  EXPECT_EQ(estimate("open3d_binary.pcd", "binary.csv"), from_xyz);
  EXPECT_EQ(estimate("open3d_binary_compressed.pcd", "compressed.csv"), from_xyz);
}

// ---- every type, size and count --------------------------------------------------------------

std::vector<TestField> every_type_fields() {
  constexpr double two_63 = 9223372036854775808.0;
  std::vector<TestField> fields{
      {"x", 'F', 4, 1, {0.5, 1.5, -2.25, 3.0}},
      {"y", 'F', 8, 1, {0.1, -0.2, 1e300, 0.4}},
      {"z", 'I', 2, 1, {0, 1, -32768, 32767}},
      {"i8", 'I', 1, 1, {-128, -1, 0, 127}},
      {"u8", 'U', 1, 1, {0, 1, 128, 255}},
      {"i16", 'I', 2, 1, {-32768, -2, 2, 32767}},
      {"u16", 'U', 2, 1, {0, 3, 40000, 65535}},
      {"i32", 'I', 4, 1, {-2147483648.0, -4, 4, 2147483647.0}},
      {"u32", 'U', 4, 1, {0, 5, 3000000000.0, 4294967295.0}},
      {"i64", 'I', 8, 1, {-two_63, -6, 6, 9007199254740992.0}},
      {"u64", 'U', 8, 1, {0, 7, two_63, two_63 + 4096.0}},
      {"f32",
       'F',
       4,
       1,
       {double(std::numeric_limits<float>::denorm_min()), -0.0, 1.5,
        double(std::numeric_limits<float>::max())}},
      {"f64",
       'F',
       8,
       1,
       {std::numeric_limits<double>::denorm_min(), 0.1, -1e-300,
        std::numeric_limits<double>::max()}},
      {"hist", 'U', 2, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 65535}},
      {"_", 'U', 1, 2, {0, 0, 0, 0, 0, 0, 0, 0}},
      {"normal_y", 'F', 4, 1, {0.25, 0.5, 0.75, 1.0}},
  };
  return fields;
}

TEST_F(Pcd, EveryTypeSizeAndCountInEveryEncoding) {
  const std::vector<TestField> fields = every_type_fields();
  const std::vector<std::string> expected_names{"i8",     "u8",     "i16",    "u16", "i32",
                                                "u32",    "i64",    "u64",    "f32", "f64",
                                                "hist_0", "hist_1", "hist_2", "ny"};
  for (const char* encoding : {"ascii", "binary", "binary_compressed"}) {
    SCOPED_TRACE(encoding);
    const vcm::PointCloud cloud =
        vcm::read_point_cloud(write_file("types.pcd", pcd_file(fields, 4, encoding)));
    ASSERT_EQ(cloud.positions.rows(), 4);
    ASSERT_EQ(cloud.extra_names, expected_names);
    for (Eigen::Index row = 0; row < 4; ++row) {
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_TRUE(same_bits(cloud.positions(row, axis),
                              fields[std::size_t(axis)].values[std::size_t(row)]))
            << "row " << row << " axis " << axis;
      }
      Eigen::Index column = 0;
      for (const TestField& field : fields) {
        if (field.name == "x" || field.name == "y" || field.name == "z" || field.name == "_")
          continue;
        for (int element = 0; element < field.count; ++element, ++column) {
          EXPECT_TRUE(same_bits(cloud.extra_values(row, column),
                                field.values[std::size_t(row * field.count + element)]))
              << field.name << " row " << row << ": " << cloud.extra_values(row, column);
        }
      }
    }
  }
}

TEST_F(Pcd, HeaderDefaultsCommentsCrlfAndOldNames) {
  // No VERSION, COUNT, HEIGHT or VIEWPOINT; COLUMNS (PCD 0.5) for FIELDS; CRLF; comments
  // anywhere in the header and after values; lower-case keywords; blank data lines.
  const std::string text =
      "# a comment\r\ncolumns x y z\r\nsize 4 4 4 # bytes\r\n\r\ntype F F F\r\nWIDTH 4\r\n"
      "# another\r\nDATA ASCII\r\n0 0 0\r\n\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n\r\n";
  const vcm::PointCloud cloud = vcm::read_point_cloud(write_file("cloud.pcd", text));
  Eigen::MatrixXd expected(4, 3);
  expected << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  EXPECT_EQ(cloud.positions, expected);
  EXPECT_TRUE(cloud.extra_names.empty());
  // POINTS without WIDTH.
  const vcm::PointCloud counted = vcm::read_point_cloud(
      write_file("points.pcd", xyz_header + "POINTS 4\nDATA ascii\n" + four_ascii_points));
  EXPECT_EQ(counted.positions, expected);
}

TEST_F(Pcd, PackedRgbIsReadAsItsInteger) {
  const std::uint32_t colour = 0xFFC08040;  // alpha 255: as a float these bits are a NaN
  float as_float = 0.0F;
  std::memcpy(&as_float, &colour, sizeof(colour));
  std::string body;
  for (int point = 0; point < 4; ++point) {
    body += little_endian(float(point)) + little_endian(1.0F) + little_endian(2.0F) +
            little_endian(as_float);
  }
  const vcm::PointCloud cloud = vcm::read_point_cloud(write_file(
      "rgb.pcd", "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 4\nDATA binary\n" + body));
  ASSERT_EQ(cloud.extra_names, std::vector<std::string>{"rgb"});
  EXPECT_EQ(cloud.extra_values(3, 0), double(colour));
}

// ---- NaN points ---------------------------------------------------------------------------

TEST_F(Pcd, NanPointsOfAnOrganizedCloudAreSkippedAndCounted) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // 3 x 2 organized cloud: points 1 and 4 (0-based) are invalid, as PCL writes them.
  const std::vector<TestField> fields{
      {"x", 'F', 4, 1, {0, nan, 2, 3, nan, 5}},
      {"y", 'F', 4, 1, {0, nan, 1, 1, 7, 2}},
      {"z", 'F', 4, 1, {0, nan, 0, 1, nan, 1}},
      {"intensity", 'F', 4, 1, {10, nan, 12, 13, 14, 15}},
  };
  for (const char* encoding : {"ascii", "binary", "binary_compressed"}) {
    SCOPED_TRACE(encoding);
    const std::string path = write_file("organized.pcd", pcd_file(fields, 6, encoding, 2));
    ::testing::internal::CaptureStderr();
    const vcm::PointCloud cloud = vcm::read_point_cloud(path);
    const std::string stderr_text = ::testing::internal::GetCapturedStderr();
    Eigen::MatrixXd expected(4, 3);
    expected << 0, 0, 0, 2, 1, 0, 3, 1, 1, 5, 2, 1;
    EXPECT_EQ(cloud.positions, expected);
    EXPECT_EQ(cloud.extra_values.col(0), Eigen::Vector4d(10, 12, 13, 15));
    EXPECT_EQ(stderr_text, "[vcm] " + path + ": skipped 2 of 6 points whose x, y or z is NaN\n");
  }
}

TEST_F(Pcd, TooFewFinitePointsAndInfinitePoints) {
  expect_error(xyz_header + "WIDTH 5\nDATA ascii\n0 0 0\nnan 0 0\n1 nan 0\n0 1 0\n0 0 nan\n",
               ": 2 points with finite x y z (3 with a NaN coordinate skipped), at least 4 are "
               "needed");
  expect_error(xyz_header + "WIDTH 4\nDATA ascii\n0 0 0\n1 0 0\n0 inf 0\n0 0 1\n",
               ":9: coordinate is not finite (inf)");
  std::string body;
  for (int point = 0; point < 4; ++point) {
    body +=
        little_endian(1.0F) + little_endian(point == 2 ? -INFINITY : 0.0F) + little_endian(2.0F);
  }
  expect_error(xyz_header + "WIDTH 4\nDATA binary\n" + body,
               ": point 3 of 4: coordinate is not finite (-inf)");
  expect_error(xyz_header + "WIDTH 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n",
               ": 3 points, at least 4 are needed");
  expect_error(xyz_header + "WIDTH 0\nDATA binary\n", ": no points");
  expect_error("", ": no points");
}

// ---- hostile headers -------------------------------------------------------------------------

TEST_F(Pcd, HeaderErrorsNameFileAndLine) {
  const std::string tail = "WIDTH 4\nDATA ascii\n" + four_ascii_points;
  struct Case {
    std::string contents;
    std::string what_follows;
  };
  const std::vector<Case> cases{
      {"FIELDS x y z\nSIZE 4 4\nTYPE F F F\n" + tail,
       ":2: SIZE has 2 entries but FIELDS (line 1) names 3 fields"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F F\n" + tail,
       ":3: TYPE has 4 entries but FIELDS (line 1) names 3 fields"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\n" + tail,
       ":4: COUNT has 2 entries but FIELDS (line 1) names 3 fields"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F D\n" + tail,
       ":3: unknown TYPE 'D' of field 'z' (expected I, U or F)"},
      {"FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\n" + tail,
       ":2: field 'z' has TYPE F and SIZE 2 (F takes 4 or 8 bytes, I and U 1, 2, 4 or 8)"},
      {"FIELDS x y z\nSIZE 4 4 3\nTYPE F F U\n" + tail, ":2: field 'z' has TYPE U and SIZE 3"},
      {"FIELDS x y z\nSIZE 4 4 -4\nTYPE F F F\n" + tail,
       ":2: invalid SIZE value '-4' (expected a whole number >= 0)"},
      {"FIELDS x y nz\nSIZE 4 4 4\nTYPE F F F\n" + tail,
       ":1: FIELDS has no 'z' field (x, y and z are needed)"},
      {"FIELDS x y z x\nSIZE 4 4 4 4\nTYPE F F F F\n" + tail, ":1: two fields give the column 'x'"},
      {"FIELDS x y z nx normal_x\nSIZE 4 4 4 4 4\nTYPE F F F F F\n" + tail,
       ":1: two fields give the column 'nx' (from 'normal_x')"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 2 1\n" + tail,
       ":1: field 'y' must have COUNT 1, not 2"},
      {"FIELDS x y z i\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 0\n" + tail,
       ":4: field 'i' has COUNT 0 (at least 1)"},
      {"FIELDS x y z h\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 18446744073709551615\n" + tail,
       ":4: COUNT claims more values per point than the file's"},
      {"FIELDS x y z h\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 18446744073709551616\n" + tail,
       ":4: invalid COUNT value '18446744073709551616'"},
      {xyz_header + "WIDTH 2\nHEIGHT 3\nPOINTS 4\nDATA ascii\n" + four_ascii_points,
       ":7: POINTS 4 differs from WIDTH 2 x HEIGHT 3 = 6"},
      {xyz_header + "WIDTH 4294967296\nHEIGHT 4294967296\nDATA ascii\n" + four_ascii_points,
       ":5: WIDTH 4294967296 x HEIGHT 4294967296 overflows"},
      {xyz_header + "WIDTH abc\nDATA ascii\n", ":5: invalid WIDTH value 'abc'"},
      {xyz_header + "WIDTH 4 4\nDATA ascii\n", ":5: WIDTH takes one number, got 2"},
      {xyz_header + "DATA ascii\n" + four_ascii_points,
       ":5: the header has no WIDTH or POINTS line before DATA"},
      {"FIELDS x y z\nSIZE 4 4 4\n" + tail, ":4: the header has no TYPE line before DATA"},
      {xyz_header + "WIDTH 4\nWIDTH 4\nDATA ascii\n",
       ":6: second WIDTH line (the first is line 5)"},
      {xyz_header + "WIDHT 4\nDATA ascii\n", ":5: unknown PCD header line starting with 'WIDHT'"},
      {xyz_header + "WIDTH 4\nDATA binary_zstd\n",
       ":6: unknown DATA encoding 'binary_zstd' (expected ascii, binary or binary_compressed)"},
      {xyz_header + "WIDTH 4\nDATA\n", ":6: DATA takes one of ascii, binary, binary_compressed"},
      {xyz_header + "WIDTH 4\nVIEWPOINT 0 0 0\nDATA ascii\n" + four_ascii_points,
       ":6: VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz)"},
      {xyz_header + "WIDTH 4\n", ": no DATA line: the header ends at line 5"},
      {"FIELDS\nSIZE\nTYPE\n" + tail, ":1: FIELDS names no field"},
      {"\x89PNG\r\n\x1a\n", ":1: unknown PCD header line starting with '\x89PNG'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.contents.substr(0, 80));
    expect_error(c.contents, c.what_follows);
  }
}

// ---- hostile bodies --------------------------------------------------------------------------

TEST_F(Pcd, AsciiBodyErrorsNameTheLine) {
  const std::string header = xyz_header + "WIDTH 4\nDATA ascii\n";  // data from line 7
  expect_error(header + "0 0 0\n1 0\n0 1 0\n0 0 1\n",
               ":8: expected 3 values per point (FIELDS x COUNT), got 2");
  expect_error(header + "0 0 0\n1 0 0 5\n", ":8: expected 3 values per point");
  expect_error(header + "0 0 0\n1 0 0\n0 abc 0\n0 0 1\n", ":9: non-numeric token 'abc'");
  expect_error(header + four_ascii_points + "\n1 1 1\n", ":12: more data lines than POINTS (4)");
  expect_error(header + "0 0 0\n1 0 0\n0 1 0\n",
               ": truncated ascii data: expected 4 points, the file ends after 3");
  expect_error(xyz_header + "WIDTH 4000000000\nDATA ascii\n" + four_ascii_points,
               ": truncated ascii data: expected 4000000000 points, the file ends after 4");
}

TEST_F(Pcd, TruncatedAndHugeBinaryBodiesFailCleanly) {
  std::string body;
  for (int point = 0; point < 412; ++point) {
    body += little_endian(float(point)) + little_endian(1.0F) + little_endian(2.0F);
  }
  expect_error(
      xyz_header + "WIDTH 1000\nDATA binary\n" + body + "abc",
      ": truncated binary data: expected 1000 points of 12 bytes, the file ends after 412");
  expect_error(xyz_header + "WIDTH 4294967295\nHEIGHT 4294967295\nDATA binary\n" + body,
               ": truncated binary data: expected 18446744065119617025 points of 12 bytes");
  expect_error(xyz_header + "WIDTH 4\nDATA binary\n", ": truncated binary data");
}

TEST_F(Pcd, CompressedBodiesThatLieFailCleanly) {
  const std::string header = xyz_header + "WIDTH 4\nDATA binary_compressed\n";
  std::string data;  // 4 points, field after field
  for (int value = 0; value < 12; ++value) data += little_endian(float(value));
  const std::string lzf = lzf_literals(data);
  const auto sizes = [](std::uint32_t compressed, std::uint32_t uncompressed) {
    return little_endian(compressed) + little_endian(uncompressed);
  };
  // The valid file first.
  const vcm::PointCloud cloud =
      vcm::read_point_cloud(write_file("good.pcd", header + compressed_body(data)));
  EXPECT_EQ(cloud.positions(1, 0), 1.0);
  EXPECT_EQ(cloud.positions(1, 1), 5.0);
  EXPECT_EQ(cloud.positions(1, 2), 9.0);

  expect_error(header + "1234",
               ": truncated binary_compressed data: the file ends before the "
               "compressed and uncompressed sizes");
  expect_error(header + sizes(std::uint32_t(lzf.size() + 1), 48) + lzf,
               ": truncated binary_compressed data: compressed size 51 bytes, the file has 50 "
               "after the sizes");
  expect_error(header + sizes(std::uint32_t(lzf.size()), 47) + lzf,
               ": binary_compressed uncompressed size 47 bytes differs from POINTS 4 x 12 bytes "
               "per point");
  expect_error(xyz_header + "WIDTH 400000000\nDATA binary_compressed\n" +
                   sizes(std::uint32_t(lzf.size()), 48) + lzf,
               ": binary_compressed uncompressed size 48 bytes differs from POINTS 400000000 x "
               "12 bytes per point");
  // 4 GB from 50 bytes: refused before anything is allocated.
  expect_error(xyz_header + "WIDTH 357913941\nDATA binary_compressed\n" +
                   sizes(std::uint32_t(lzf.size()), 4294967292U) + lzf,
               ": binary_compressed uncompressed size 4294967292 bytes cannot come from 50 bytes "
               "of LZF data (at most 88 bytes per byte)");
  // The LZF data itself is corrupt: short, long, a reference before the start.
  expect_error(header + sizes(std::uint32_t(lzf.size() - 10), 48) + lzf,
               ": corrupt binary_compressed data at byte 33 of 40: literal run of 16 bytes runs "
               "past the end of the compressed data");
  std::string overlong = lzf;
  overlong += std::string("\x00\x07", 2);  // one more literal byte than announced
  expect_error(header + sizes(std::uint32_t(overlong.size()), 48) + overlong,
               ": corrupt binary_compressed data at byte 50 of 52: literal run writes past the 48 "
               "bytes announced");
  const std::string backwards = std::string("\x00\x07\x20\x05", 4) + lzf;
  expect_error(header + sizes(std::uint32_t(backwards.size()), 48) + backwards,
               ": corrupt binary_compressed data at byte 2 of 54: back-reference 6 bytes back, "
               "but only 1 bytes are decoded");
}

// ---- the LZF decoder -------------------------------------------------------------------------

std::vector<unsigned char> bytes_of(std::initializer_list<int> values) {
  std::vector<unsigned char> bytes;
  for (const int value : values) bytes.push_back(static_cast<unsigned char>(value));
  return bytes;
}

std::string expand(const std::vector<unsigned char>& compressed, std::size_t size,
                   vcm::detail::LzfResult& result) {
  std::vector<unsigned char> output(size, 0xEE);
  result = vcm::detail::lzf_decompress(compressed, output);
  return {output.begin(), output.end()};
}

TEST(PcdLzf, LiteralsAndBackReferences) {
  vcm::detail::LzfResult result;
  // "abc", then 3 + 2 = 5 bytes from 3 back: "abcab", then a run of one byte: 'b' x 9.
  EXPECT_EQ(expand(bytes_of({2, 'a', 'b', 'c', 3 << 5, 2, 7 << 5, 0, 0}), 3 + 5 + 9, result),
            "abcabcab" + std::string(9, 'b'));
  EXPECT_TRUE(result.ok) << result.problem;
  // The longest back-reference: 7 + 255 + 2 = 264 bytes; the largest distance, 8192.
  std::vector<unsigned char> far = bytes_of({31});
  std::string expected;
  for (int i = 0; i < 8192; ++i) {
    if (i > 0 && i % 32 == 0) far.push_back(31);
    far.push_back(static_cast<unsigned char>(i * 7));
    expected.push_back(static_cast<char>(i * 7));
  }
  far.insert(far.end(), {0xFF, 0xFF, 0xFF});  // length 7 + 255 + 2, distance 0x1fff + 1
  expected += expected.substr(0, 264);
  EXPECT_EQ(expand(far, expected.size(), result), expected);
  EXPECT_TRUE(result.ok) << result.problem;
  EXPECT_EQ(expand({}, 0, result), "");
  EXPECT_TRUE(result.ok);
}

TEST(PcdLzf, CorruptStreamsAreReportedNeverOverrun) {
  struct Case {
    std::vector<unsigned char> compressed;
    std::size_t size;
    std::size_t offset;
    std::string problem;
  };
  const std::vector<Case> cases{
      {bytes_of({3, 'a', 'b'}), 4, 0, "literal run of 4 bytes runs past the end"},
      {bytes_of({1, 'a', 'b'}), 1, 0, "literal run writes past the 1 bytes announced"},
      {bytes_of({0, 'a', 0x20}), 4, 2, "back-reference cut off by the end"},
      {bytes_of({0, 'a', 0xE0}), 20, 2, "back-reference cut off by the end"},
      {bytes_of({0, 'a', 0xE0, 1}), 20, 2, "back-reference cut off by the end"},
      {bytes_of({0, 'a', 0x20, 1}), 4, 2, "back-reference 2 bytes back, but only 1 bytes"},
      {bytes_of({0, 'a', 0x20, 0}), 3, 2, "back-reference writes past the 3 bytes announced"},
      {bytes_of({0, 'a'}), 2, 2, "expands to 1 bytes, not the 2 announced"},
      {bytes_of({0x20, 0}), 3, 0, "back-reference 1 bytes back, but only 0 bytes"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.problem);
    vcm::detail::LzfResult result;
    (void)expand(c.compressed, c.size, result);
    EXPECT_FALSE(result.ok);
    EXPECT_EQ(result.input_offset, c.offset);
    EXPECT_NE(result.problem.find(c.problem), std::string::npos) << result.problem;
  }
}

}  // namespace
