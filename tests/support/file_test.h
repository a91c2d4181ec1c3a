// tests/support/file_test.h — a GoogleTest fixture whose every test gets its own empty folder
// under the system's temporary directory (removed afterwards, even when a test made it
// read-only), with the helpers the readers' and writers' tests share: paths in it, files written
// into it, and the one-line InputError a bad file must give.
#pragma once

#include "vcm/errors.h"
#include "vcm/io/read_point_cloud.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace vcm::testing {

class FileTest : public ::testing::Test {
 protected:
  /// `prefix` names the folder: vcm-<prefix>-test-<test name>-<pid>.
  explicit FileTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    const std::string test_name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    directory_ = std::filesystem::temp_directory_path() /
                 ("vcm-" + prefix_ + "-test-" + test_name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::permissions(directory_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ignored);
    std::filesystem::remove_all(directory_, ignored);
  }

  [[nodiscard]] std::string path_of(const std::string& name) const { return (directory_ / name).string(); }

  /// Writes `contents` to the file `name` in the folder; its path.
  std::string write_file(const std::string& name, const std::string& contents) const {
    const std::string path = path_of(name);
    std::ofstream(path, std::ios::binary) << contents;
    return path;
  }

  /// The InputError message of reading `name`, or a failure when there is none.
  [[nodiscard]] std::string error_of(const std::string& name) const {
    try {
      (void)read_point_cloud(path_of(name));
    } catch (const InputError& error) {
      return error.what();
    }
    ADD_FAILURE() << "no InputError for " << name;
    return {};
  }

  /// Writes `contents` to `name`, reads it, and expects one InputError line that holds the file's
  /// path followed by `what_follows` (":17: expected 3 or 6 numbers, got 2").
  void expect_error_in(const std::string& name, const std::string& contents, const std::string& what_follows) const {
    write_file(name, contents);
    const std::string message = error_of(name);
    EXPECT_NE(message.find(path_of(name) + what_follows), std::string::npos)
        << "expected: " << what_follows << "\n     got: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }

  std::filesystem::path directory_;

 private:
  std::string prefix_;
};

}  // namespace vcm::testing
