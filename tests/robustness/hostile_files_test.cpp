// tests/robustness/hostile_files_test.cpp — forged, cut, mislabelled and junk files given to the
// `vcm estimate` binary: each gives the documented exit code (conventions.md: 2 invalid input,
// 3 unwritable output), one line on stderr that names the file and says what is wrong (short,
// even when the file's lines are megabytes long), nothing on stdout, and no output file. Every run
// has 1 GiB of address space (cli_runner.h), so an allocation sized from a forged count fails
// the test instead of passing unnoticed, and a time limit, so a hang fails it too.
#include "robustness/cli_runner.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace vcm {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::lines_of;
using testing::run_vcm;

/// Binary PLY body bytes in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_endian_(big_endian) {}
  template <class T>
  Bytes& put(T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big_endian_ != (std::endian::native == std::endian::big))
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    text_.append(reinterpret_cast<const char*>(raw), sizeof(T));
    return *this;
  }
  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  bool big_endian_;
  std::string text_;
};

/// A LAS file (LAS 1.4 R15 §2.4) of four points of record format 0 (20 bytes) whose header
/// claims `legacy_count` points, and for LAS 1.4 `count_14` in the 64-bit field.
std::string las_file(unsigned minor, std::uint32_t legacy_count, std::uint64_t count_14) {
  const std::size_t header_size = minor == 4 ? 375 : 227;
  std::string bytes(header_size + 4 * 20, '\0');
  const auto put = [&bytes](std::size_t at, auto value) {
    const std::string raw = Bytes(false).put(value).text();
    bytes.replace(at, raw.size(), raw);
  };
  bytes.replace(0, 4, "LASF");
  bytes[24] = 1;
  bytes[25] = static_cast<char>(minor);
  put(94, static_cast<std::uint16_t>(header_size));
  put(96, static_cast<std::uint32_t>(header_size));
  put(105, std::uint16_t{20});
  put(107, legacy_count);
  for (std::size_t axis = 0; axis < 3; ++axis) put(131 + 8 * axis, 0.01);
  if (minor == 4) put(247, count_14);
  for (std::int32_t point = 0; point < 4; ++point) put(header_size + 20 * point + 4 * (point % 3), point * 100);
  return bytes;
}

const std::string kXyzProperties = "property float x\nproperty float y\nproperty float z\n";
const std::string kFourAsciiVertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

std::string ply_header(const std::string& format, const std::string& elements) {
  return "ply\nformat " + format + " 1.0\n" + elements + "end_header\n";
}

/// One hostile input: a file to write (or a special path), and what the CLI must answer.
struct HostileCase {
  std::string label;
  std::string file_name;  // written into the input folder with `content`
  std::string content;
  int exit_code;          // 2 unless said otherwise
  std::string message;    // must appear in the one stderr line
};

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("vcm-hostile-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "in");
    fs::create_directories(root_ / "out");
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(root_ / "out", fs::perms::owner_all, ignored);
    fs::remove_all(root_, ignored);
  }

  std::string input(const std::string& name) const { return (root_ / "in" / name).string(); }
  std::string write_input(const std::string& name, const std::string& content) const {
    std::ofstream(input(name), std::ios::binary) << content;
    return input(name);
  }

  /// Runs `vcm estimate INPUT -o out/result.ply` and checks the answer against the case.
  void expect_rejected(const std::string& input_path, int exit_code, const std::string& message,
                       const std::string& output = "", long address_space_kib = testing::kAddressSpaceKiB) {
    const std::string output_path = output.empty() ? (root_ / "out" / "result.ply").string() : output;
    const CliRun run = run_vcm({"estimate", input_path, "-o", output_path}, root_, 120, address_space_kib);
    EXPECT_EQ(run.exit_code, exit_code) << run.err;
    const std::vector<std::string> lines = lines_of(run.err);
    ASSERT_EQ(lines.size(), 1u) << "expected one line on stderr, got:\n" << run.err.substr(0, 2000);
    const std::string& line = lines.front();
    EXPECT_EQ(line.rfind("vcm: ", 0), 0u) << line;
    EXPECT_NE(line.find(message), std::string::npos) << "missing '" << message << "' in: " << line;
    // The file is named, and a megabyte of junk is not echoed back.
    const std::string named = exit_code == 3 ? output_path : fs::path(input_path).filename().string();
    EXPECT_NE(line.find(named), std::string::npos) << line;
    EXPECT_LT(line.size(), 200 + input_path.size() + output_path.size()) << line.substr(0, 300);
    EXPECT_TRUE(run.out.empty()) << run.out.substr(0, 300);
    EXPECT_FALSE(fs::exists(output_path));
    if (fs::is_directory(root_ / "out"))
      for (const auto& entry : fs::directory_iterator(root_ / "out")) ADD_FAILURE() << "left behind: " << entry.path();
  }

  void expect_all_rejected(const std::vector<HostileCase>& cases) {
    for (const HostileCase& hostile : cases) {
      SCOPED_TRACE(hostile.label);
      expect_rejected(write_input(hostile.file_name, hostile.content), hostile.exit_code, hostile.message);
      fs::remove(input(hostile.file_name));
    }
  }

  fs::path root_;
};

TEST_F(HostileFiles, ForgedCountsAreCheckedBeforeAnythingIsAllocated) {
  Bytes four(false);
  for (int i = 0; i < 4; ++i) four.put(float(i)).put(1.0F).put(2.0F);
  const std::string billions = "element vertex 4000000000\n" + kXyzProperties;
  const std::string largest = "element vertex 18446744073709551615\n" + kXyzProperties;
  const std::string fifty_million = "element vertex 50000000\n" + kXyzProperties;
  const std::string faces = "element face 18446744073709551615\nproperty list uint int v\n";
  expect_all_rejected({
      {"binary, billions of vertices", "billions.ply", ply_header("binary_little_endian", billions) + four.text(), 2,
       "truncated binary body: expected 4000000000 vertices, file ends after 4"},
      {"ASCII, billions of vertices", "billions.ply", ply_header("ascii", billions) + kFourAsciiVertices, 2,
       "truncated ASCII body: expected 4000000000 vertices, file ends after 4"},
      {"binary, 2^64 - 1 vertices", "largest.ply", ply_header("binary_big_endian", largest) + four.text(), 2,
       "truncated binary body"},
      {"ASCII, 2^64 - 1 vertices", "largest.ply", ply_header("ascii", largest) + kFourAsciiVertices, 2,
       "truncated ASCII body"},
      {"binary, 5e7 vertices (1.2 GB if trusted)", "fifty.ply", ply_header("binary_little_endian", fifty_million) + four.text(), 2,
       "expected 50000000 vertices"},
      {"binary, 2^64 - 1 faces of lists before the vertices", "faces.ply",
       ply_header("binary_little_endian", faces + "element vertex 4\n" + kXyzProperties) + four.text(), 2,
       "truncated binary body: expected 18446744073709551615 'face' elements"},
      {"ASCII, a list claiming 4e9 entries", "list.ply",
       ply_header("ascii", "element face 1\nproperty list uint int v\nelement vertex 4\n" + kXyzProperties) +
           "4000000000 0 1 2\n" + kFourAsciiVertices, 2,
       "truncated ASCII body: expected 1 'face' elements, file ends after 0"},
      {"binary, a list claiming 4e9 entries", "list.ply",
       ply_header("binary_little_endian", "element face 1\nproperty list uint int v\nelement vertex 4\n" + kXyzProperties) +
           Bytes(false).put(std::uint32_t{4000000000u}).put(std::int32_t{0}).text() + four.text(), 2,
       "truncated binary body"},
      {"count beyond 64 bits", "overflow.ply", ply_header("ascii", "element vertex 99999999999999999999999\n" + kXyzProperties) + kFourAsciiVertices, 2,
       "invalid element count '99999999999999999999999'"},
      {"negative count", "negative.ply", ply_header("ascii", "element vertex -4\n" + kXyzProperties) + kFourAsciiVertices, 2,
       "invalid element count '-4'"},
      {"count in exponent notation", "exponent.ply", ply_header("ascii", "element vertex 4e9\n" + kXyzProperties) + kFourAsciiVertices, 2,
       "invalid element count '4e9'"},
      {"negative list length", "negative_list.ply",
       ply_header("ascii", "element face 1\nproperty list int int v\nelement vertex 4\n" + kXyzProperties) + "-3 0 1 2\n" + kFourAsciiVertices, 2,
       "invalid list length '-3'"},
      {"OFF, 1e11 vertices", "huge.off", "OFF\n99999999999 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n", 2,
       "expected 99999999999 vertices, file ends after 4"},
      {"OFF, negative count", "negative.off", "OFF\n-4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n", 2,
       "invalid vertex count '-4'"},
      {"LAS 1.2, 4e9 points", "billions.las", las_file(2, 4000000000U, 0), 2,
       "truncated point data: the header says 4000000000 points of 20 bytes from byte 227, the file holds 4"},
      {"LAS 1.4, 2^64 - 1 points", "largest.las", las_file(4, 0, ~std::uint64_t{0}), 2,
       "truncated point data: the header says 18446744073709551615 points"},
  });
}

// An element without properties holds no bytes, whatever its count: it must be walked over in
// no time, not item by item (an ASCII file claiming 2^64 - 1 of them used to hang the reader).
TEST_F(HostileFiles, AnElementWithoutPropertiesAndAHugeCountDoesNotHang) {
  const std::string empty_elements = "element nothing 18446744073709551615\n";
  Bytes four(true);
  for (int i = 0; i < 4; ++i) four.put(float(i == 1)).put(float(i == 2)).put(float(i == 3));
  for (const auto& [format, body] : {std::pair<std::string, std::string>{"ascii", kFourAsciiVertices},
                                     {"binary_big_endian", four.text()}}) {
    SCOPED_TRACE(format);
    const std::string path =
        write_input("empty_elements.ply", ply_header(format, empty_elements + "element vertex 4\n" + kXyzProperties) + body);
    const std::string output = (root_ / "out" / "result.csv").string();
    const CliRun run = run_vcm({"estimate", path, "-o", output, "-r", "1", "-R", "2"}, root_, 30);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(fs::exists(output));
    fs::remove(output);
  }
}

TEST_F(HostileFiles, UnknownTypesKeywordsAndFormats) {
  expect_all_rejected({
      {"unknown scalar type", "type.ply", ply_header("ascii", "element vertex 4\nproperty float128 x\nproperty float y\nproperty float z\n") + kFourAsciiVertices, 2,
       ":4: unknown property type 'float128'"},
      {"unknown list item type", "list.ply", ply_header("ascii", "element vertex 4\n" + kXyzProperties + "property list uchar quad v\n") + kFourAsciiVertices, 2,
       ":7: unknown property type 'quad'"},
      {"unknown list length type", "list.ply", ply_header("ascii", "element vertex 4\n" + kXyzProperties + "property list int24 int v\n") + kFourAsciiVertices, 2,
       ":7: unknown property type 'int24'"},
      {"x as a list", "xlist.ply", ply_header("ascii", "element vertex 4\nproperty list uchar float x\nproperty float y\nproperty float z\n") + kFourAsciiVertices, 2,
       "'x' must be a scalar property"},
      {"unknown format", "format.ply", "ply\nformat binary_middle_endian 1.0\nelement vertex 4\n" + kXyzProperties + "end_header\n", 2,
       ":2: unknown format 'binary_middle_endian'"},
      {"no x property", "nox.ply", ply_header("ascii", "element vertex 4\nproperty float u\nproperty float y\nproperty float z\n") + kFourAsciiVertices, 2,
       "vertex element has no 'x' property"},
      {"duplicate property", "dup.ply", ply_header("ascii", "element vertex 4\n" + kXyzProperties + "property float x\n") + kFourAsciiVertices, 2,
       ":7: duplicate property 'x'"},
      {"no vertex element", "novertex.ply", ply_header("ascii", "element face 0\nproperty list uchar int v\n"), 2,
       "no vertex element"},
      {"unknown extension", "cloud.e57", "ASTM-E57", 2, "unknown file extension '.e57'"},
      {"LAZ (compressed LAS)", "cloud.laz", "LASF", 2, "LAZ is compressed LAS, which vcm does not read"},
      {"no extension", "cloud", kFourAsciiVertices, 2, "no file extension"},
  });
}

TEST_F(HostileFiles, MegabyteLinesGiveShortMessages) {
  const std::string megabyte_word(2 << 20, 'a');
  std::string megabyte_numbers;
  for (int i = 0; i < (1 << 20); ++i) megabyte_numbers += "1 ";
  const std::string megabyte_digits(2 << 20, '7');
  expect_all_rejected({
      {"PLY header keyword of 2 MB", "long.ply", "ply\nformat ascii 1.0\n" + megabyte_word + "\nelement vertex 4\n" + kXyzProperties + "end_header\n" + kFourAsciiVertices, 2,
       ":3: unknown header keyword 'aaaa"},
      {"PLY property type of 2 MB", "long.ply", ply_header("ascii", "element vertex 4\nproperty " + megabyte_word + " x\n") + kFourAsciiVertices, 2,
       ":4: unknown property type 'aaaa"},
      {"XYZ line of a million numbers", "long.xyz", "0 0 0\n" + megabyte_numbers + "\n0 1 0\n0 0 1\n", 2,
       ":2: expected 3 or 6 numbers, got 1048576"},
      {"XYZ number of 2 million digits", "digits.xyz", "0 0 0\n1 0 0\n0 1 0\n" + megabyte_digits + " 0 0\n", 2,
       ":4: coordinate is not finite (inf)"},
      {"XYZ word of 2 MB", "word.xyz", "0 0 0\n1 0 0\n0 1 0\n" + megabyte_word + " 0 0\n", 2,
       ":4: non-numeric token 'aaaa"},
      {"CSV header of 2 MB", "long.csv", megabyte_word + "\n0\n", 2,
       ":1: header has no 'x' column"},
      {"CSV field of 2 MB", "field.csv", "x,y,z\n0,0,0\n1,0,0\n" + megabyte_word + ",0,0\n0,0,1\n", 2,
       ":4: non-numeric token 'aaaa"},
      {"OFF vertex of 2 MB", "long.off", "OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n" + megabyte_word + " 0 1\n", 2,
       ":6: non-numeric token 'aaaa"},
  });
}

TEST_F(HostileFiles, BinaryFilesCutShort) {
  const std::string header = ply_header("binary_little_endian", "element vertex 1000\n" + kXyzProperties);
  Bytes body(false);
  for (int i = 0; i < 1000; ++i) body.put(float(i)).put(float(i % 7)).put(float(i % 13));
  const std::string whole = header + body.text();
  expect_all_rejected({
      {"cut inside a vertex", "cut.ply", whole.substr(0, header.size() + 412 * 12 + 5), 2,
       "truncated binary body: expected 1000 vertices, file ends after 412"},
      {"cut after the header", "cut.ply", header, 2, "truncated binary body: expected 1000 vertices, file ends after 0"},
      {"cut inside the header", "cut.ply", header.substr(0, header.find("end_header")), 2, "header has no end_header line"},
      {"cut after one byte", "cut.ply", "p", 2, ":1: not a PLY file"},
      {"cut inside a list", "cutlist.ply",
       ply_header("binary_little_endian", "element face 1\nproperty list uchar int v\nelement vertex 4\n" + kXyzProperties) +
           Bytes(false).put(std::uint8_t{200}).put(std::int32_t{1}).put(std::int32_t{2}).text(), 2,
       "truncated binary body: expected 1 'face' elements, file ends after 0"},
  });
}

// The byte order cannot be told from the bytes: a mislabelled body decodes to other, legal
// numbers. What vcm guarantees is that nothing non-finite gets through (exit 2, naming the
// vertex). The bodies here are chosen (and checked) so that their misread values hold a NaN or
// an infinity; a mislabelled body that misreads to finite garbage is computed on (README).
TEST_F(HostileFiles, WrongEndiannessIsCaughtWhereItGivesNonFiniteValues) {
  std::mt19937 generator(11);
  // In [1, 2) every mantissa bit is random (in (-1, 1) the low bits of small values are 0, and
  // they are the bytes that become the exponent when misread).
  std::uniform_real_distribution<double> uniform(1.0, 2.0);
  for (const bool doubles : {false, true}) {
    for (const bool body_is_big : {false, true}) {
      SCOPED_TRACE(std::string(doubles ? "double" : "float") + (body_is_big ? ", big-endian body labelled little" : ", little-endian body labelled big"));
      Bytes body(body_is_big);
      bool any_non_finite = false;
      // The reader assumes the other byte order, so it sees each value with its bytes reversed.
      const auto misread = [](auto value) {
        unsigned char raw[sizeof(value)];
        std::memcpy(raw, &value, sizeof(value));
        std::reverse(raw, raw + sizeof(value));
        std::memcpy(&value, raw, sizeof(value));
        return value;
      };
      for (int i = 0; i < 3 * 4000; ++i) {
        // The last coordinate misreads to a NaN for sure: 1 + (2^16 − 1)·2^-52 and 1.0039 have
        // low bytes 0xFF.. that become an all-ones exponent.
        const double value = i + 1 < 3 * 4000 ? uniform(generator)
                             : doubles      ? std::bit_cast<double>(std::uint64_t{0x3FF000000000FFFF})
                                            : static_cast<double>(std::bit_cast<float>(std::uint32_t{0x3F8080FF}));
        if (doubles) {
          body.put(value);
          any_non_finite |= !std::isfinite(misread(value));
        } else {
          body.put(static_cast<float>(value));
          any_non_finite |= !std::isfinite(misread(static_cast<float>(value)));
        }
      }
      ASSERT_TRUE(any_non_finite) << "the seeded body must misread to a non-finite value";
      const std::string type = doubles ? "double" : "float";
      const std::string header =
          ply_header(body_is_big ? "binary_little_endian" : "binary_big_endian",
                     "element vertex 4000\nproperty " + type + " x\nproperty " + type + " y\nproperty " + type + " z\n");
      expect_rejected(write_input("endian.ply", header + body.text()), 2, "of 4000: coordinate is not finite");
    }
  }
}

TEST_F(HostileFiles, Utf8AndBinaryJunk) {
  std::mt19937 generator(5);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(generator() & 0xFF);
  std::string noise_without_newlines = noise;
  for (char& c : noise_without_newlines) if (c == '\n') c = ' ';
  expect_all_rejected({
      {"UTF-8 words in XYZ", "words.xyz", "h\xC3\xA9llo w\xC3\xB6rld \xE2\x9C\x93 \xF0\x9F\x98\x80\n", 2, ":1: non-numeric token 'h\xC3\xA9llo'"},
      {"UTF-8 digits look-alikes", "digits.xyz", "\xEF\xBC\x91 \xEF\xBC\x92 \xEF\xBC\x93\n0 0 0\n1 1 1\n2 2 2\n", 2, ":1: non-numeric token"},
      {"byte-order mark before 'ply'", "bom.ply", "\xEF\xBB\xBFply\nformat ascii 1.0\nelement vertex 4\n" + kXyzProperties + "end_header\n" + kFourAsciiVertices, 2,
       ":1: not a PLY file"},
      {"UTF-8 keyword in a PLY header", "keyword.ply", "ply\nformat ascii 1.0\n\xC3\xA9l\xC3\xA9ment vertex 4\n" + kXyzProperties + "end_header\n", 2,
       ":3: unknown header keyword"},
      {"invalid UTF-8 in a PLY header", "invalid.ply", "ply\nformat ascii 1.0\n\xFF\xFE\xFD vertex 4\n" + kXyzProperties + "end_header\n", 2,
       ":3: unknown header keyword"},
      {"UTF-8 CSV header", "header.csv", "\xC3\xB1,\xC3\xBC,\xC3\xA9\n0,0,0\n", 2, ":1: header has no 'x' column"},
      {"UTF-8 OFF keyword", "mesh.off", "\xC3\x96" "FF\n4 0 0\n", 2, ":1: expected an 'OFF' header"},
      {"random bytes as XYZ", "noise.xyz", noise, 2, "noise.xyz:"},
      {"random bytes as PLY", "noise.ply", noise, 2, ":1: not a PLY file"},
      {"random bytes as CSV", "noise.csv", noise, 2, "noise.csv:"},
      {"random bytes as OFF", "noise.off", noise_without_newlines, 2, ":1: expected an 'OFF' header"},
      {"random bytes after a PLY header", "body.ply", ply_header("ascii", "element vertex 4\n" + kXyzProperties) + noise, 2, "body.ply:"},
      {"NUL bytes in XYZ", "nul.xyz", std::string("0 0 0\n1 0 0\n0 1 0\n0 \0 1\n", 24), 2, "nul.xyz:4: non-numeric token '\\x00'"},
  });
}

TEST_F(HostileFiles, EmptyFilesOfEveryFormat) {
  expect_all_rejected({
      {"empty PLY", "empty.ply", "", 2, ":1: not a PLY file"},
      {"empty XYZ", "empty.xyz", "", 2, "empty.xyz: no points"},
      {"empty TXT", "empty.txt", "", 2, "empty.txt: no points"},
      {"empty CSV", "empty.csv", "", 2, "empty.csv: no points"},
      {"empty OFF", "empty.off", "", 2, "empty.off: no points"},
      {"only blanks", "blank.xyz", "\n \n\t\n\r\n", 2, "blank.xyz: no points"},
  });
}

TEST_F(HostileFiles, DirectoriesDevicesAndMissingFilesAsInput) {
  fs::create_directories(input("folder.ply"));
  expect_rejected(input("folder.ply"), 2, "folder.ply: is a directory");
  fs::create_directories(input("folder"));
  expect_rejected(input("folder"), 2, "folder: is a directory");
  expect_rejected(input("absent.xyz"), 2, "absent.xyz: cannot open file (No such file or directory)");
#if !defined(__SANITIZE_ADDRESS__)
  // An endless input (a link to /dev/zero): the reader's buffer doubles until the address-space
  // limit stops it, and that is an input error, not a crash. 256 MiB here, so that the doubling
  // stops after a few copies. (Under AddressSanitizer a failed allocation aborts the process by
  // design, so this case runs in the plain build only.)
  fs::create_symlink("/dev/zero", input("endless.xyz"));
  expect_rejected(input("endless.xyz"), 2, "endless.xyz: too large to read into memory", "", 256L << 10);
#endif
}

TEST_F(HostileFiles, UnwritableOutputPaths) {
  const std::string cloud = write_input("cloud.xyz", kFourAsciiVertices + "1 1 1\n");
  expect_rejected(cloud, 3, "cannot write", (root_ / "out" / "missing" / "result.ply").string());
  write_input("plain_file", "not a folder");
  expect_rejected(cloud, 3, "cannot write", (root_ / "in" / "plain_file" / "result.ply").string());
  // An existing folder where the output file should go.
  fs::create_directories(root_ / "out" / "taken.ply");
  {
    const std::string output = (root_ / "out" / "taken.ply").string();
    const CliRun run = run_vcm({"estimate", cloud, "-o", output}, root_);
    EXPECT_EQ(run.exit_code, 3) << run.err;
    const std::vector<std::string> lines = lines_of(run.err);
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines.back().rfind("vcm: " + output + ": cannot write", 0), 0u) << run.err;
    EXPECT_TRUE(fs::is_directory(output) && fs::is_empty(output));
    fs::remove(output);
    EXPECT_TRUE(fs::is_empty(root_ / "out")) << "a temporary file was left behind";
  }
  if (::geteuid() == 0) {
    // root writes through permission bits, but not into /proc.
    const std::string output = "/proc/vcm-robustness-test.ply";
    const CliRun run = run_vcm({"estimate", cloud, "-o", output}, root_);
    EXPECT_EQ(run.exit_code, 3) << run.err;
    const std::vector<std::string> lines = lines_of(run.err);
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines.back().rfind("vcm: " + output + ": cannot write", 0), 0u) << run.err;
    for (const std::string& line : lines) EXPECT_TRUE(line.rfind("[vcm] ", 0) == 0 || &line == &lines.back()) << line;
    EXPECT_FALSE(fs::exists(output));
  } else {
    fs::permissions(root_ / "out", fs::perms::owner_read | fs::perms::owner_exec);
    expect_rejected(cloud, 3, "cannot write");
  }
}

}  // namespace
}  // namespace vcm
