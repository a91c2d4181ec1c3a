// tests/io/write_point_cloud_test.cpp — write then read back bit-identical doubles in every
// output format, and no partial or temporary file left behind on failure or success.
#include "vcm/io/write_point_cloud.h"

#include "support/file_test.h"
#include "vcm/errors.h"
#include "vcm/io/read_point_cloud.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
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

/// Each test gets its own empty folder (support/file_test.h).
class WritePointCloud : public vcm::testing::FileTest {
 protected:
  WritePointCloud() : FileTest("write") {}

  /// Names of the files in the test folder.
  std::vector<std::string> folder_contents() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(directory_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }
};

std::string read_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

const std::vector<vcm::OutputColumn> columns{{"x"},          {"y"},  {"z"},          {"nx"},
                                             {"edge", true}, {"l1"}, {"label", true}};

/// Seeded random values that exercise every digit, plus awkward doubles in the extra columns.
Eigen::MatrixXd test_values(Eigen::Index rows) {
  std::mt19937 generator(1234);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  std::uniform_int_distribution<int> label(-5, 1000000);
  Eigen::MatrixXd values(rows, static_cast<Eigen::Index>(columns.size()));
  for (Eigen::Index row = 0; row < rows; ++row) {
    for (int axis = 0; axis < 3; ++axis) values(row, axis) = 1e3 * uniform(generator);
    values(row, 3) = std::ldexp(uniform(generator), exponent(generator));
    values(row, 4) = row % 2;
    values(row, 5) = uniform(generator);
    values(row, 6) = label(generator);
  }
  const std::vector<double> awkward{0.1,
                                    -0.0,
                                    5e-324,
                                    std::numeric_limits<double>::max(),
                                    -std::numeric_limits<double>::min(),
                                    1.0 / 3.0,
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(),
                                    123456789012345678.0};
  for (std::size_t i = 0; i < awkward.size() && Eigen::Index(i) < rows; ++i) {
    values(Eigen::Index(i), 5) = awkward[i];
  }
  values(0, 6) = std::numeric_limits<std::int32_t>::min();
  values(1, 6) = std::numeric_limits<std::int32_t>::max();
  return values;
}

void expect_round_trip(const std::string& path, const Eigen::MatrixXd& values) {
  const vcm::PointCloud cloud = vcm::read_point_cloud(path);
  ASSERT_EQ(cloud.positions.rows(), values.rows());
  ASSERT_EQ(cloud.extra_names, (std::vector<std::string>{"nx", "edge", "l1", "label"}));
  for (Eigen::Index row = 0; row < values.rows(); ++row) {
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_TRUE(same_bits(cloud.positions(row, axis), values(row, axis))) << row;
    }
    for (int extra = 0; extra < 4; ++extra) {
      const double written = values(row, 3 + extra);
      const double read = cloud.extra_values(row, extra);
      ASSERT_TRUE(same_bits(read, written) || (std::isnan(read) && std::isnan(written)))
          << "row " << row << " extra " << extra << ": " << read << " vs " << written;
    }
  }
}

TEST_F(WritePointCloud, PlyBinaryRoundTripIsBitIdentical) {
  const Eigen::MatrixXd values = test_values(500);
  vcm::write_point_cloud(path_of("out.ply"), columns, values);
  expect_round_trip(path_of("out.ply"), values);
  const std::string text = read_text(path_of("out.ply"));
  EXPECT_TRUE(text.starts_with("ply\nformat binary_little_endian 1.0\n"));
  EXPECT_NE(text.find("element vertex 500\nproperty double x\n"), std::string::npos);
  EXPECT_NE(text.find("property int edge\nproperty double l1\nproperty int label\nend_header\n"),
            std::string::npos);
  // 5 doubles and 2 int32 per row after the header.
  EXPECT_EQ(text.size() - (text.find("end_header\n") + 11), 500u * (5 * 8 + 2 * 4));
}

TEST_F(WritePointCloud, PlyAsciiRoundTripIsBitIdentical) {
  const Eigen::MatrixXd values = test_values(500);
  vcm::write_point_cloud(path_of("out.PLY"), columns, values, {.ascii = true});
  expect_round_trip(path_of("out.PLY"), values);
  const std::string text = read_text(path_of("out.PLY"));
  EXPECT_TRUE(text.starts_with("ply\nformat ascii 1.0\n"));
  EXPECT_NE(text.find(" -2147483648\n"), std::string::npos);  // integer column: no decimals
}

TEST_F(WritePointCloud, CsvRoundTripIsBitIdenticalAndWritesNan) {
  Eigen::MatrixXd values = test_values(300);
  values(9, 3) = std::numeric_limits<double>::quiet_NaN();
  values(10, 3) = -std::numeric_limits<double>::quiet_NaN();
  vcm::write_point_cloud(path_of("out.csv"), columns, values);
  expect_round_trip(path_of("out.csv"), values);
  const std::string text = read_text(path_of("out.csv"));
  EXPECT_TRUE(text.starts_with("x,y,z,nx,edge,l1,label\n"));
  EXPECT_EQ(text.find("-nan"), std::string::npos);
  std::istringstream lines(text);
  std::string line;
  for (int skip = 0; skip <= 10; ++skip) std::getline(lines, line);
  EXPECT_NE(line.find(",nan,1,"), std::string::npos) << line;     // row 9, header + 10 lines
  EXPECT_EQ(line.find('.', line.rfind(',')), std::string::npos);  // label without decimals
}

TEST_F(WritePointCloud, MissingFolderThrowsAndLeavesNoFile) {
  const std::string path = path_of("no/such/folder/out.ply");
  try {
    vcm::write_point_cloud(path, columns, test_values(10));
    FAIL() << "no OutputError";
  } catch (const vcm::OutputError& error) {
    EXPECT_EQ(std::string(error.what()), path + ": cannot write (No such file or directory)");
  }
  EXPECT_TRUE(folder_contents().empty());
}

TEST_F(WritePointCloud, UnwritableFolderThrowsAndLeavesNoFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
  fs::create_directory(directory_ / "locked");
  fs::permissions(directory_ / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  const std::string path = path_of("locked/out.csv");
  try {
    vcm::write_point_cloud(path, columns, test_values(10));
    FAIL() << "no OutputError";
  } catch (const vcm::OutputError& error) {
    EXPECT_EQ(std::string(error.what()), path + ": cannot write (Permission denied)");
  }
  fs::permissions(directory_ / "locked", fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(directory_ / "locked"));
}

// A write that fails partway (here the file-size limit, EFBIG; a full disk gives ENOSPC the same
// way) is reported from the writer's in-order stage, after blocks were formatted in parallel, and
// the temporary file goes with it.
TEST_F(WritePointCloud, FailureMidwayThrowsAndLeavesNoFile) {
  struct rlimit original {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &original), 0);
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
  struct rlimit limited = original;
  limited.rlim_cur = std::min<rlim_t>(original.rlim_max, rlim_t{1} << 20);  // 1 MiB
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  for (const char* name : {"big.ply", "big.csv"}) {
    const std::string path = path_of(name);
    try {
      vcm::write_point_cloud(path, columns, test_values(200000));  // several MB
      ADD_FAILURE() << "no OutputError for " << name;
    } catch (const vcm::OutputError& error) {
      EXPECT_EQ(std::string(error.what()), path + ": cannot write (File too large)");
    }
  }
  ::setrlimit(RLIMIT_FSIZE, &original);
  std::signal(SIGXFSZ, previous_handler);
  EXPECT_TRUE(folder_contents().empty());
}

TEST_F(WritePointCloud, RenameFailureRemovesTheTemporaryFile) {
  fs::create_directory(directory_ / "taken.ply");  // a folder where the output should go
  EXPECT_THROW(vcm::write_point_cloud(path_of("taken.ply"), columns, test_values(10)),
               vcm::OutputError);
  EXPECT_EQ(folder_contents(), std::vector<std::string>{"taken.ply"});
}

TEST_F(WritePointCloud, SuccessLeavesNoTemporaryFileAndReplacesOldOutput) {
  std::ofstream(path_of("out.ply")) << "old contents";
  vcm::write_point_cloud(path_of("out.ply"), columns, test_values(20));
  vcm::write_point_cloud(path_of("out.csv"), columns, test_values(20));
  vcm::write_point_cloud(path_of("ascii.ply"), columns, test_values(20), {.ascii = true});
  std::vector<std::string> names = folder_contents();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"ascii.ply", "out.csv", "out.ply"}));
  EXPECT_TRUE(read_text(path_of("out.ply")).starts_with("ply\n"));
  // The umask decides the mode, as for any new file (not mkstemp's 0600).
  struct stat status {};
  ASSERT_EQ(::stat(path_of("out.csv").c_str(), &status), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(status.st_mode & 0777, 0666 & ~mask);
}

TEST_F(WritePointCloud, UnknownExtensionIsAnOutputError) {
  for (const std::string name : {"out.xyz", "out"}) {
    try {
      vcm::write_point_cloud(path_of(name), columns, test_values(4));
      FAIL() << "no OutputError for " << name;
    } catch (const vcm::OutputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(path_of(name)), std::string::npos) << message;
      EXPECT_NE(message.find(".ply, .csv"), std::string::npos) << message;
    }
  }
  EXPECT_TRUE(folder_contents().empty());
}

TEST_F(WritePointCloud, BadArgumentsAreInvalidArgument) {
  const Eigen::MatrixXd values = test_values(4);
  EXPECT_THROW(vcm::write_point_cloud(path_of("a.ply"), {{"x"}, {"y"}}, values),
               std::invalid_argument);
  auto renamed = columns;
  renamed[1].name = "two words";
  EXPECT_THROW(vcm::write_point_cloud(path_of("a.ply"), renamed, values), std::invalid_argument);
  renamed[1].name = "x";
  EXPECT_THROW(vcm::write_point_cloud(path_of("a.ply"), renamed, values), std::invalid_argument);
  for (const double bad : {2.5, std::nan(""), 3e9}) {
    Eigen::MatrixXd with_bad_label = values;
    with_bad_label(2, 6) = bad;
    EXPECT_THROW(vcm::write_point_cloud(path_of("a.csv"), columns, with_bad_label),
                 std::invalid_argument);
  }
  EXPECT_TRUE(folder_contents().empty());
}

TEST_F(WritePointCloud, AcceptsABlockOfALargerMatrix) {
  const Eigen::MatrixXd all = test_values(40);
  const Eigen::MatrixXd expected = all.topRows(10);
  vcm::write_point_cloud(path_of("block.ply"), columns, all.topRows(10));
  expect_round_trip(path_of("block.ply"), expected);
}

}  // namespace
