// tests/io/read_point_chunks_test.cpp — read_point_chunks() hands out the positions that
// read_point_cloud() reads, bit for bit, in file order, in chunks of at most the size asked, for
// the streamed formats (binary PLY, LAS, XYZ, CSV, binary PCD) and those read whole (ASCII PLY,
// ASCII PCD, OFF); errors are read_point_cloud()'s; streamed_point_count() bounds the count from
// the header or the lines. PointCloudWriter written in blocks gives write_point_cloud()'s bytes.
#include "vcm/errors.h"
#include "vcm/io/read_point_chunks.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"

#include "support/file_test.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace {

class ReadPointChunks : public vcm::testing::FileTest {
 protected:
  ReadPointChunks() : FileTest("chunks") {}

  // The chunks put back together; every chunk checked against the size asked.
  vcm::Points read_in_chunks(const std::string& path, std::size_t chunk_rows, std::uint64_t* count = nullptr) const {
    std::vector<vcm::Points> chunks;
    const std::uint64_t total = vcm::read_point_chunks(path, chunk_rows, [&](const vcm::Points& chunk) {
      EXPECT_GE(chunk.rows(), 1);
      EXPECT_LE(static_cast<std::size_t>(chunk.rows()), chunk_rows);
      chunks.push_back(chunk);
    });
    vcm::Points all(static_cast<Eigen::Index>(total), 3);
    Eigen::Index row = 0;
    for (const vcm::Points& chunk : chunks) {
      EXPECT_LE(row + chunk.rows(), all.rows());
      if (row + chunk.rows() > all.rows()) break;
      all.middleRows(row, chunk.rows()) = chunk;
      row += chunk.rows();
    }
    EXPECT_EQ(row, all.rows());
    if (count != nullptr) *count = total;
    return all;
  }

  // read_point_chunks() against read_point_cloud() for several chunk sizes.
  void expect_same_positions(const std::string& path) const {
    const vcm::Points whole = vcm::read_point_cloud(path).positions;
    for (const std::size_t chunk_rows : {std::size_t{1}, std::size_t{7}, std::size_t{1000}, std::size_t{1} << 20}) {
      const vcm::Points chunked = read_in_chunks(path, chunk_rows);
      ASSERT_EQ(chunked.rows(), whole.rows()) << path;
      EXPECT_EQ(std::memcmp(chunked.data(), whole.data(), sizeof(double) * static_cast<std::size_t>(whole.size())), 0)
          << path << ", chunks of " << chunk_rows;
    }
  }

  // The InputError message of a chunked read.
  [[nodiscard]] std::string chunk_error_of(const std::string& path) const {
    try {
      (void)read_in_chunks(path, 3);
    } catch (const vcm::InputError& error) {
      return error.what();
    }
    return "no InputError";
  }
};

vcm::Points random_points(Eigen::Index count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> coordinate(-1000.0, 1000.0);
  vcm::Points points(count, 3);
  for (Eigen::Index i = 0; i < points.size(); ++i) points.data()[i] = coordinate(generator);
  return points;
}

TEST_F(ReadPointChunks, StreamedAndWholeReadFormatsGiveTheReadersPositions) {
  const vcm::Points points = random_points(2500, 3);
  Eigen::MatrixXd table(points.rows(), 4);
  table << points, Eigen::VectorXd::LinSpaced(points.rows(), 0, 1);
  const std::vector<vcm::OutputColumn> columns{{"x"}, {"y"}, {"z"}, {"quality"}};
  for (const std::string name : {"binary.ply", "cloud.csv", "cloud.las", "cloud.pcd"})
    vcm::write_point_cloud(path_of(name), columns, table);
  vcm::write_point_cloud(path_of("ascii.ply"), columns, table, {.ascii = true});
  vcm::write_point_cloud(path_of("ascii.pcd"), columns, table, {.ascii = true});
  Eigen::MatrixXd with_nan = table;  // PCL's invalid points: skipped by both readers
  for (Eigen::Index i = 0; i < with_nan.rows(); i += 10) with_nan(i, 1) = std::nan("");
  vcm::write_point_cloud(path_of("nan.pcd"), columns, with_nan);
  std::ostringstream xyz;
  xyz.precision(17);
  xyz << "# a comment\n\n";
  for (Eigen::Index i = 0; i < points.rows(); ++i) xyz << points(i, 0) << ' ' << points(i, 1) << ' ' << points(i, 2) << " 0 0 1\r\n";
  write_file("normals.xyz", xyz.str());
  write_file("bom.csv", "\xEF\xBB\xBF" "id, Z ,y,X\n\n1,3,2,1\n2,6,5,4\n\n3,9,8,7\n4,1,1,1");  // no final newline
  write_file("cloud.off", "OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
  for (const std::string name : {"binary.ply", "cloud.csv", "cloud.las", "cloud.pcd", "nan.pcd", "ascii.pcd", "ascii.ply",
                                 "normals.xyz", "bom.csv", "cloud.off"})
    expect_same_positions(path_of(name));

  EXPECT_EQ(vcm::streamed_point_count(path_of("binary.ply")), 2500u);
  EXPECT_EQ(vcm::streamed_point_count(path_of("cloud.las")), 2500u);
  EXPECT_GE(vcm::streamed_point_count(path_of("normals.xyz")).value_or(0), 2500u);
  EXPECT_GE(vcm::streamed_point_count(path_of("cloud.csv")).value_or(0), 2500u);
  EXPECT_EQ(vcm::streamed_point_count(path_of("ascii.ply")), 2500u);
  EXPECT_EQ(vcm::streamed_point_count(path_of("cloud.pcd")), 2500u);
  EXPECT_EQ(read_in_chunks(path_of("nan.pcd"), 100).rows(), 2250);
  EXPECT_EQ(vcm::streamed_point_count(path_of("ascii.pcd")), std::nullopt);
  EXPECT_EQ(vcm::streamed_point_count(path_of("cloud.off")), std::nullopt);
}

TEST_F(ReadPointChunks, BinaryPlyWithFixedElementsBeforeTheVerticesAndBigEndianFloats) {
  std::string body;
  const auto put_big = [&](auto value) {
    char raw[sizeof value];
    std::memcpy(raw, &value, sizeof value);
    if constexpr (std::endian::native == std::endian::little) std::reverse(raw, raw + sizeof value);
    body.append(raw, sizeof value);
  };
  for (int k = 0; k < 2; ++k) put_big(static_cast<std::int16_t>(k));  // two "camera" items
  for (int i = 0; i < 5; ++i) {
    put_big(static_cast<std::uint8_t>(i));
    put_big(static_cast<float>(i) * 0.5f);
    put_big(static_cast<float>(-i));
    put_big(static_cast<float>(i * i));
  }
  write_file("big.ply", "ply\nformat binary_big_endian 1.0\nelement camera 2\nproperty short id\nelement vertex 5\n"
                        "property uchar flag\nproperty float z\nproperty float y\nproperty float x\nend_header\n" + body);
  expect_same_positions(path_of("big.ply"));
  EXPECT_EQ(vcm::streamed_point_count(path_of("big.ply")), 5u);
  // ASCII, a face element (lists) before the vertices, values spread across lines.
  write_file("faces_first.ply", "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int vertex_indices\n"
                                "element vertex 5\nproperty float x\nproperty uchar flag\nproperty float y\nproperty float z\n"
                                "end_header\n3 0 1 2\n3 1 2\n4\n0 1 2 3 4\n1.5 0 2 3\n2 1 -1\n 4\n5 0 6 7 9 0 10 11\n");
  expect_same_positions(path_of("faces_first.ply"));
  EXPECT_EQ(vcm::streamed_point_count(path_of("faces_first.ply")), 5u);
  EXPECT_EQ(read_in_chunks(path_of("faces_first.ply"), 2)(3, 2), 6.0);  // vertex 3: x 4, flag 5, y 0, z 6
  EXPECT_EQ(read_in_chunks(path_of("big.ply"), 2)(4, 0), 16.0);  // x of vertex 4 is its last float
}

TEST_F(ReadPointChunks, ErrorsAreTheReadersOwn) {
  std::string lines;
  for (int i = 0; i < 20; ++i) lines += std::to_string(i) + " 0 0\n";
  for (const auto& [name, contents] : std::vector<std::pair<std::string, std::string>>{
           {"late.xyz", lines + "1 2 abc\n"},
           {"columns.xyz", lines + "1 2 3 4 5 6\n"},
           {"few.xyz", "1 2 3\n4 5 6\n"},
           {"empty.xyz", "# nothing\n"},
           {"fields.csv", "x,y,z\n1,2,3\n4,5\n"},
           {"noz.csv", "x,y\n1,2\n"},
           {"short.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 9\nproperty double x\nproperty double y\n"
                         "property double z\nend_header\n" + std::string(100, '\0')},
           {"late.ply", "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\nproperty float z\n"
                        "end_header\n" + lines.substr(0, 36) + "1 2 q\n"},
           {"cut.ply", "ply\nformat ascii 1.0\nelement vertex 9\nproperty float x\nproperty float y\nproperty float z\n"
                       "end_header\n" + lines.substr(0, 36)},
           {"nan.ply", "ply\nformat ascii 1.0\nelement vertex 7\nproperty float x\nproperty float y\nproperty float z\n"
                       "end_header\n" + lines.substr(0, 36) + "1 nan 2\n"},
           {"cloud.laz", "LASF"}}) {
    write_file(name, contents);
    EXPECT_EQ(chunk_error_of(path_of(name)), error_of(name)) << name;
    EXPECT_NE(chunk_error_of(path_of(name)), "no InputError") << name;
  }
  EXPECT_NE(chunk_error_of(path_of("late.xyz")).find("late.xyz:21: non-numeric token 'abc'"), std::string::npos);
  EXPECT_THROW((void)vcm::read_point_chunks(path_of("late.xyz"), 0, [](const vcm::Points&) {}), std::invalid_argument);
  EXPECT_THROW((void)vcm::streamed_point_count(path_of("missing.ply")), vcm::InputError);
}

TEST_F(ReadPointChunks, WriterInBlocksGivesTheBytesOfOneWrite) {
  const vcm::Points points = random_points(3000, 8);
  Eigen::MatrixXd table(points.rows(), 5);
  table << points, Eigen::VectorXd::LinSpaced(points.rows(), -1, 1), (Eigen::VectorXd::LinSpaced(points.rows(), 0, 2999)).array().round().matrix();
  const std::vector<vcm::OutputColumn> columns{{"x"}, {"y"}, {"z"}, {"score"}, {"label", true}};
  const auto bytes_of = [](const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(file), {});
  };
  const vcm::XyzBounds bounds{points.colwise().minCoeff().transpose(), points.colwise().maxCoeff().transpose()};
  for (const std::string extension : {".ply", ".csv", ".pcd", ".las"}) {
    for (const bool ascii : {false, true}) {
      vcm::write_point_cloud(path_of("one" + extension), columns, table, {.ascii = ascii});
      vcm::PointCloudWriter writer(path_of("blocks" + extension), columns, 3000, {.ascii = ascii}, bounds);
      for (Eigen::Index first = 0; first < table.rows(); first += 1234)
        writer.write(table.middleRows(first, std::min<Eigen::Index>(1234, table.rows() - first)));
      writer.commit();
      std::string one = bytes_of(path_of("one" + extension)), blocks = bytes_of(path_of("blocks" + extension));
      if (extension == ".las") {  // the creation date is today's in both
        ASSERT_EQ(one.size(), blocks.size());
      }
      EXPECT_EQ(one, blocks) << extension << (ascii ? " ascii" : "");
    }
  }
  {
    vcm::PointCloudWriter unfinished(path_of("unfinished.ply"), columns, 3000);
    unfinished.write(table.topRows(10));
    EXPECT_THROW(unfinished.commit(), std::invalid_argument);  // 10 of 3000 rows
    EXPECT_THROW(unfinished.write(Eigen::MatrixXd::Zero(1, 4)), std::invalid_argument);  // 4 columns of 5
  }
  EXPECT_FALSE(std::filesystem::exists(path_of("unfinished.ply")));
  for (const auto& entry : std::filesystem::directory_iterator(directory_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  vcm::PointCloudWriter las(path_of("out.las"), columns, 1, {}, vcm::XyzBounds{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()});
  Eigen::MatrixXd outside = Eigen::MatrixXd::Zero(1, 5);
  outside(0, 0) = 2.0;
  EXPECT_THROW(las.write(outside), std::invalid_argument);
  EXPECT_THROW(vcm::PointCloudWriter(path_of("nobounds.las"), columns, 1), std::invalid_argument);
}

}  // namespace
