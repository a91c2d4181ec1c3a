// tests/io/read_point_cloud_test.cpp — every input format, read back exactly, and every error
// message naming the file (and the line where one applies).
#include "vcm/io/read_point_cloud.h"

#include "support/file_test.h"
#include "vcm/errors.h"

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
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// Each test gets its own empty folder (support/file_test.h).
class ReadPointCloud : public vcm::testing::FileTest {
 protected:
  ReadPointCloud() : FileTest("read") {}
  /// Writes contents to name, reads it back, and expects one InputError line that holds the
  /// file's name followed by what_follows (":17: expected 3 or 6 numbers, got 2").
  void expect_error(const std::string& name, const std::string& contents, const std::string& what_follows) const {
    expect_error_in(name, contents, what_follows);
  }
};

std::string exact(double value) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.17g", value);
  return text.data();
}

/// Random points with a fixed seed; written with exact() they read back to the same bits.
vcm::Points random_points(Eigen::Index count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> coordinate(-100.0, 100.0);
  vcm::Points points(count, 3);
  for (Eigen::Index i = 0; i < points.size(); ++i) points.data()[i] = coordinate(generator);
  return points;
}

/// 0, 1, 2, ... times step, as a column.
Eigen::VectorXd ramp(Eigen::Index count, double step) {
  return Eigen::VectorXd::LinSpaced(count, 0.0, step * double(count - 1));
}

/// A binary PLY body in either byte order.
class BinaryBody {
 public:
  explicit BinaryBody(bool big_endian) : big_endian_(big_endian) {}
  template <class Scalar>
  BinaryBody& put(Scalar value) {
    std::array<char, sizeof(Scalar)> raw{};
    std::memcpy(raw.data(), &value, sizeof(Scalar));
    if (big_endian_ != (std::endian::native == std::endian::big)) {
      std::reverse(raw.begin(), raw.end());
    }
    bytes_.append(raw.data(), raw.size());
    return *this;
  }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }

 private:
  bool big_endian_;
  std::string bytes_;
};

TEST_F(ReadPointCloud, PlyBinaryLittleEndianFloatWithExtraAndFaces) {
  // Float coordinates: the expected doubles are the floats, widened.
  const vcm::Points points = random_points(6, 7).cast<float>().cast<double>();
  BinaryBody body(false);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    body.put(float(points(i, 0))).put(float(points(i, 1))).put(float(points(i, 2)));
    body.put(std::uint8_t(10 * i));
  }
  body.put(std::uint8_t{3}).put(0).put(1).put(2);
  body.put(std::uint8_t{4}).put(2).put(3).put(4).put(5);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment made by a test\nelement vertex 6\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar quality\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const auto cloud = vcm::read_point_cloud(write_file("cloud.ply", header + body.bytes()));
  EXPECT_EQ(cloud.positions, points);
  ASSERT_EQ(cloud.extra_names, std::vector<std::string>{"quality"});
  EXPECT_EQ(cloud.extra_values.col(0), ramp(6, 10.0));
}

TEST_F(ReadPointCloud, PlyBinaryBigEndianDoubleWithFacesBeforeVertices) {
  const vcm::Points points = random_points(5, 11);
  BinaryBody body(true);
  // A face element first, lists of lengths 3, 0 and 5, then the vertices, then edges.
  body.put(std::uint8_t{3}).put(0).put(1).put(2).put(std::uint8_t{0});
  body.put(std::uint8_t{5}).put(0).put(1).put(2).put(3).put(4);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    body.put(std::int16_t(-7 * i)).put(points(i, 0)).put(points(i, 1));
    body.put(std::uint16_t{2}).put(1.5F).put(2.5F);  // a list inside the vertex element: skipped
    body.put(points(i, 2));
  }
  body.put(0).put(1);
  const std::string header =
      "ply\r\nformat binary_big_endian 1.0\r\nelement face 3\r\n"
      "property list uchar int32 vertex_indices\r\nelement vertex 5\r\nproperty int16 label\r\n"
      "property float64 x\r\nproperty double y\r\nproperty list ushort float texcoord\r\n"
      "property double z\r\nelement edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
      "end_header\r\n";
  const auto cloud = vcm::read_point_cloud(write_file("cloud.ply", header + body.bytes()));
  EXPECT_EQ(cloud.positions, points);
  ASSERT_EQ(cloud.extra_names, std::vector<std::string>{"label"});
  EXPECT_EQ(cloud.extra_values.col(0), ramp(5, -7.0));
}

TEST_F(ReadPointCloud, PlyAsciiWithFacesBeforeAndAfter) {
  const vcm::Points points = random_points(4, 3);
  std::string text =
      "ply\nformat ascii 1.0\nobj_info scanner\nelement face 2\n"
      "property list uchar int vertex_indices\nelement vertex 4\nproperty double x\n"
      "property float nx\nproperty double y\nproperty double z\nelement face2 1\n"
      "property list int int vertex_indices\nend_header\n3 0 1 2\n4 0 1 2 3\n";
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    text += exact(points(i, 0)) + " " + std::to_string(i) + "\t" + exact(points(i, 1)) + "  " +
            exact(points(i, 2)) + " \n";
  }
  text += "3 0 1 2\n";
  const auto cloud = vcm::read_point_cloud(write_file("cloud.ply", text));
  EXPECT_EQ(cloud.positions, points);
  ASSERT_EQ(cloud.extra_names, std::vector<std::string>{"nx"});
  EXPECT_EQ(cloud.extra_values.col(0), ramp(4, 1.0));
}

/// A vertex property of one PLY type name, with a value at the edge of that type's range (floats:
/// values that a float holds exactly).
struct TypedValue {
  const char* type_name;
  double value;
  void (*put)(BinaryBody&, double);
};

template <class Scalar>
void put_as(BinaryBody& body, double value) {
  body.put(static_cast<Scalar>(value));
}

TEST_F(ReadPointCloud, PlyEveryScalarTypeInEveryFormat) {
  const std::vector<TypedValue> every_type{
      {"char", -128, put_as<std::int8_t>},
      {"int8", 127, put_as<std::int8_t>},
      {"uchar", 255, put_as<std::uint8_t>},
      {"uint8", 1, put_as<std::uint8_t>},
      {"short", -32768, put_as<std::int16_t>},
      {"int16", 32767, put_as<std::int16_t>},
      {"ushort", 65535, put_as<std::uint16_t>},
      {"uint16", 2, put_as<std::uint16_t>},
      {"int", -2147483648.0, put_as<std::int32_t>},
      {"int32", 2147483647, put_as<std::int32_t>},
      {"uint", 4294967295.0, put_as<std::uint32_t>},
      {"uint32", 3, put_as<std::uint32_t>},
      {"float", 0.25, put_as<float>},
      {"float32", -1048576.5, put_as<float>},
      {"double", 0.1, put_as<double>},
      {"float64", -1e300, put_as<double>},
  };
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    std::string header = "ply\nformat " + format + " 1.0\nelement vertex 4\n";
    for (const TypedValue& typed : every_type) {
      header += std::string("property ") + typed.type_name + " p_" + typed.type_name + "\n";
    }
    header += "property double x\nproperty float y\nproperty int z\nend_header\n";
    std::string ascii_body;
    BinaryBody binary_body(format == "binary_big_endian");
    for (int vertex = 0; vertex < 4; ++vertex) {
      for (const TypedValue& typed : every_type) {
        ascii_body += exact(typed.value) + " ";
        typed.put(binary_body, typed.value);
      }
      ascii_body += std::to_string(vertex) + " 0.5 -3\n";
      binary_body.put(double(vertex)).put(0.5F).put(std::int32_t{-3});
    }
    const auto cloud = vcm::read_point_cloud(
        write_file("cloud.ply", header + (format == "ascii" ? ascii_body : binary_body.bytes())));
    ASSERT_EQ(cloud.positions.rows(), 4);
    ASSERT_EQ(cloud.extra_names.size(), every_type.size());
    for (std::size_t column = 0; column < every_type.size(); ++column) {
      const TypedValue& typed = every_type[column];
      EXPECT_EQ(cloud.extra_names[column], std::string("p_") + typed.type_name);
      EXPECT_EQ(cloud.extra_values(3, Eigen::Index(column)), typed.value) << typed.type_name;
    }
    EXPECT_EQ(cloud.positions.row(3), Eigen::RowVector3d(3.0, 0.5, -3.0));
  }
}

TEST_F(ReadPointCloud, XyzThreeColumnsWithCommentsBlankLinesAndCrlf) {
  const vcm::Points points = random_points(50, 5);
  std::string text = "# a comment\n\n";
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const std::string plus = points(i, 2) >= 0 ? " +" : " ";  // a leading '+' is accepted
    text += "  " + exact(points(i, 0)) + "\t" + exact(points(i, 1)) + plus + exact(points(i, 2)) +
            "\r\n";
  }
  text += "   # trailing comment\n\n";
  const auto cloud = vcm::read_point_cloud(write_file("cloud.xyz", text));
  EXPECT_EQ(cloud.positions, points);
  EXPECT_TRUE(cloud.extra_names.empty());
  EXPECT_EQ(cloud.extra_values.rows(), 50);
  EXPECT_EQ(cloud.extra_values.cols(), 0);
}

TEST_F(ReadPointCloud, OutOfRangeNumbersBecomeZeroOrInfinity) {
  // Too small for a double: ±0, accepted; too large: ±inf, an error for a coordinate.
  const auto cloud = vcm::read_point_cloud(
      write_file("tiny.xyz", "1e-400 -1e-999 0.5e-330\n1 2 3\n4 5 6\n7 8 9\n5e-324 0 0\n"));
  EXPECT_EQ(cloud.positions.row(0), Eigen::RowVector3d(0.0, 0.0, 0.0));
  EXPECT_TRUE(std::signbit(cloud.positions(0, 1)));
  EXPECT_EQ(cloud.positions(4, 0), 5e-324);  // the smallest subnormal is in range
  expect_error("huge.xyz", "1 2 3\n1e400 2 3\n", ":2: coordinate is not finite (inf)");
  expect_error("huge.csv", "x,y,z\n1,2,3\n1,-1e999,3\n", ":3: coordinate is not finite (-inf)");
}

TEST_F(ReadPointCloud, XyzSixColumnsKeepNormalsAsExtras) {
  const vcm::Points points = random_points(8, 9);
  const vcm::Points normals = random_points(8, 10);
  std::string text;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    text += exact(points(i, 0)) + " " + exact(points(i, 1)) + " " + exact(points(i, 2)) + " " +
            exact(normals(i, 0)) + " " + exact(normals(i, 1)) + " " + exact(normals(i, 2)) + "\n";
  }
  for (const std::string name : {"cloud.xyz", "cloud.TXT", "cloud.Xyz"}) {
    SCOPED_TRACE(name);
    const auto cloud = vcm::read_point_cloud(write_file(name, text));
    EXPECT_EQ(cloud.positions, points);
    ASSERT_EQ(cloud.extra_names, (std::vector<std::string>{"nx", "ny", "nz"}));
    EXPECT_EQ(cloud.extra_values, Eigen::MatrixXd(normals));
  }
}

TEST_F(ReadPointCloud, CsvHeaderAnyCaseAnyOrderWithSpaces) {
  const vcm::Points points = random_points(6, 21);
  std::string text = "intensity, Z ,x,Y,label\n";
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    text += exact(0.5 * double(i)) + " , " + exact(points(i, 2)) + "," + exact(points(i, 0)) +
            ",  " + exact(points(i, 1)) + "," + std::to_string(i) + "\r\n";
  }
  text += "\n";
  const auto cloud = vcm::read_point_cloud(write_file("cloud.CSV", text));
  EXPECT_EQ(cloud.positions, points);
  ASSERT_EQ(cloud.extra_names, (std::vector<std::string>{"intensity", "label"}));
  EXPECT_EQ(cloud.extra_values.col(0), ramp(6, 0.5));
  EXPECT_EQ(cloud.extra_values.col(1), ramp(6, 1.0));
}

TEST_F(ReadPointCloud, OffVerticesReadFacesIgnored) {
  const std::string vertices = "0 0 0\n1 0 0  # a comment\n0 1 0\n0 0 1\n";
  const std::string faces = "3 0 1 2\n3 0 1 3\n";
  const std::string plain = "OFF\n# comment\n\n4 2 0\n" + vertices + faces;
  const std::string counts_on_header = "OFF 4 2 6\n" + vertices + faces;
  const std::string colored =
      "COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
      "0 1 0 0 0 255 255\n0 0 1 9 9 9 255\n" +
      faces;
  for (const std::string& text : {plain, counts_on_header, colored}) {
    const auto cloud = vcm::read_point_cloud(write_file("mesh.off", text));
    ASSERT_EQ(cloud.positions.rows(), 4);
    EXPECT_TRUE(cloud.extra_names.empty());
    EXPECT_EQ(cloud.positions.row(1), Eigen::RowVector3d(1, 0, 0));
    EXPECT_EQ(cloud.positions.row(3), Eigen::RowVector3d(0, 0, 1));
  }
  const auto with_normals = vcm::read_point_cloud(write_file(
      "normals.OFF", "NOFF\n4 0 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 1 0 0\n"));
  ASSERT_EQ(with_normals.extra_names, (std::vector<std::string>{"nx", "ny", "nz"}));
  EXPECT_EQ(with_normals.extra_values.row(3), Eigen::RowVector3d(1, 0, 0));
}

// ---- errors: one InputError line naming the file and, where one applies, the line ----

TEST_F(ReadPointCloud, MissingFileNamesFileAndReason) {
  EXPECT_NE(
      error_of("missing.ply").find("missing.ply: cannot open file (No such file or directory)"),
      std::string::npos);
}

TEST_F(ReadPointCloud, DirectoryIsAnError) {
  fs::create_directory(directory_ / "dir");
  const std::string message = error_of("dir");
  EXPECT_TRUE(message.ends_with("dir: is a directory")) << message;
}

TEST_F(ReadPointCloud, UnknownExtensionListsAcceptedOnes) {
  write_file("cloud.pts", "0 0 0\n");
  const std::string message = error_of("cloud.pts");
  EXPECT_NE(message.find("cloud.pts"), std::string::npos) << message;
  EXPECT_NE(message.find(".ply, .xyz, .txt, .csv, .off"), std::string::npos) << message;
  write_file("noextension", "0 0 0\n");
  EXPECT_NE(error_of("noextension").find(".ply"), std::string::npos);
}

TEST_F(ReadPointCloud, XyzErrorsNameTheLine) {
  std::string rows;
  for (int line = 1; line <= 16; ++line) rows += "1 2 3\n";
  expect_error("cloud.xyz", rows + "4 5\n", ":17: expected 3 or 6 numbers, got 2");
  expect_error("cloud.xyz", "# header\n1 2 3\n1 2 3 4 5 6\n",
               ":3: expected 3 numbers as on line 2, got 6");
  expect_error("cloud.xyz", rows.substr(0, 8 * 6) + "1 nan 3\n",
               ":9: coordinate is not finite (nan)");
  expect_error("cloud.xyz", "1 2 3\n1 2 -inf\n", ":2: coordinate is not finite (-inf)");
  expect_error("cloud.xyz", "1 2 3\n1 2 3x\n", ":2: non-numeric token '3x'");
}

TEST_F(ReadPointCloud, CsvErrorsNameTheLine) {
  const std::string rows = "x,y,z\n1,2,3\n4,5,6\n7,8,9\n";
  expect_error("cloud.csv", rows + "1,abc,3\n", ":5: non-numeric token 'abc'");
  expect_error("cloud.csv", rows + "1,2\n", ":5: expected 3 fields, got 2");
  expect_error("cloud.csv", rows + "1,,3\n", ":5: empty field in column 'y'");
  expect_error("cloud.csv", "x,y,w\n1,2,3\n", ":1: header has no 'z' column");
  expect_error("cloud.csv", "1,2,3\n4,5,6\n", ":1: header has no 'x' column");
  expect_error("cloud.csv", "x,y,z,X\n1,2,3,4\n", ":1: duplicate column 'X'");
}

TEST_F(ReadPointCloud, PlyHeaderErrorsNameTheLine) {
  expect_error("cloud.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
               ":3: property before any element");
  expect_error("cloud.ply", "ply\nelement vertex 4\nproperty float128 x\nformat ascii 1.0\n",
               ":3: unknown property type 'float128'");
  expect_error("cloud.ply",
               "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
               "end_header\n",
               ":3: vertex element has no 'z' property");
  expect_error("cloud.ply", "solid ascii stl\n", ":1: not a PLY file");
  expect_error("cloud.ply", "ply\nformat ascii 1.0\nelement vertex 4\n",
               ": header has no end_header line");
  expect_error("cloud.ply", "ply\nformat binary_middle_endian 1.0\n",
               ":2: unknown format 'binary_middle_endian'");
  expect_error("cloud.ply", "ply\nformat ascii 1.0\nelement vertex 1e30\n",
               ":3: invalid element count '1e30'");
  expect_error("cloud.ply", "ply\nformat ascii 1.0\nelement face 1\nend_header\n",
               ": no vertex element in the header");
}

TEST_F(ReadPointCloud, PlyBodyErrors) {
  const std::string vertex_header =
      "element vertex 5\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const std::string ascii = "ply\nformat ascii 1.0\n" + vertex_header;
  expect_error("cloud.ply", ascii + "0 0 0\n1 0 0\n0 1 0\n0 abc 1\n1 1 1\n",
               ":11: non-numeric token 'abc'");
  expect_error("cloud.ply", ascii + "0 0 0\n1 0 0\n0 1 0\n0 0 nan\n1 1 1\n",
               ":11: coordinate is not finite (nan)");
  BinaryBody body(false);
  for (int i = 0; i < 5; ++i) body.put(1.0F).put(i == 2 ? INFINITY : 0.0F).put(2.0F);
  expect_error("cloud.ply", "ply\nformat binary_little_endian 1.0\n" + vertex_header + body.bytes(),
               ": vertex 3 of 5: coordinate is not finite (inf)");
}

TEST_F(ReadPointCloud, PlyTruncatedBinaryBodySaysHowFarItGot) {
  BinaryBody body(false);
  for (int i = 0; i < 412; ++i) body.put(float(i)).put(1.0F).put(2.0F);
  body.put(1.0F).put(2.0F);  // a partial 413th vertex
  expect_error("cloud.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\n"
               "property float y\nproperty float z\nend_header\n" +
                   body.bytes(),
               ": truncated binary body: expected 1000 vertices, file ends after 412");
}

TEST_F(ReadPointCloud, PlyHugeClaimedCountsFailCleanly) {
  BinaryBody body(true);
  for (int i = 0; i < 4; ++i) body.put(double(i)).put(1.0).put(2.0);
  const std::string xyz = "property double x\nproperty double y\nproperty double z\n";
  const std::string huge = "element vertex 4000000000\n";
  const std::string big_endian = "ply\nformat binary_big_endian 1.0\n";
  expect_error("cloud.ply", big_endian + huge + xyz + "end_header\n" + body.bytes(),
               ": truncated binary body: expected 4000000000 vertices, file ends after 4");
  // A list in the vertex element: the size per vertex is not fixed, the walk still stops.
  BinaryBody with_lists(true);
  for (int i = 0; i < 4; ++i) with_lists.put(double(i)).put(1.0).put(2.0).put(std::uint8_t{0});
  expect_error(
      "cloud.ply",
      big_endian + huge + xyz + "property list uchar int extra\nend_header\n" + with_lists.bytes(),
      ": truncated binary body: expected 4000000000 vertices, file ends after 4");
  expect_error("cloud.ply",
               "ply\nformat ascii 1.0\n" + huge + xyz + "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n",
               ": truncated ASCII body: expected 4000000000 vertices, file ends after 4");
  const std::string faces = "element face 18446744073709551615\nproperty list uchar int v\n";
  expect_error("cloud.ply", big_endian + faces + "element vertex 4\n" + xyz + "end_header\n",
               ": truncated binary body: expected 18446744073709551615 'face' elements");
  expect_error(
      "cloud.ply",
      "ply\nformat ascii 1.0\n" + faces + "element vertex 4\n" + xyz + "end_header\n3 0 1 2\n",
      ": truncated ASCII body: expected 18446744073709551615 'face' elements, file "
      "ends after 1");
  expect_error("cloud.ply",
               "ply\nformat ascii 1.0\nelement face 1\nproperty list uint int v\n"
               "element vertex 4\n" +
                   xyz + "end_header\n4000000000 0 1 2\n",
               ": truncated ASCII body: expected 1 'face' elements, file ends after 0");
}

TEST_F(ReadPointCloud, TooFewPointsAndNoPoints) {
  expect_error("cloud.xyz", "0 0 0\n1 0 0\n0 1 0\n", ": 3 points, at least 4 are needed");
  expect_error("empty.xyz", "# nothing here\n\n", ": no points");
  expect_error("empty.csv", "x,y,z\n", ": no points");
  expect_error("blank.csv", "", ": no points");
  expect_error("empty.ply",
               "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
               "property float z\nend_header\n",
               ": no points");
}

TEST_F(ReadPointCloud, OffErrors) {
  expect_error("mesh.off", "OFF\n10 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n",
               ": expected 10 vertices, file ends after 4");
  expect_error("mesh.off", "OFF\n99999999999 0 0\n0 0 0\n",
               ": expected 99999999999 vertices, file ends after 1");
  expect_error("mesh.off", "PLY\n4 0 0\n", ":1: expected an 'OFF' header");
  expect_error("mesh.off", "OFF\n4 0 0\n0 0 0\n1 0\n", ":4: expected 3 numbers per vertex, got 2");
}

}  // namespace
