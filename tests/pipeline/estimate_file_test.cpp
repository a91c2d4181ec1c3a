// tests/pipeline/estimate_file_test.cpp — the out-of-core run (include/vcm/pipeline/estimate_file.h):
// its output file holds, row by row in input order, the in-core estimates (1e-9 of each column's
// scale, unit vectors up to sign where they are determined, 0/1 columns identical) for tiles of
// any size, streamed and whole-read inputs, every output format; an error or an interruption
// leaves no output and no temporary file. Shared by processes (here threads, ThreadGroup below),
// the output is the one process's, byte for byte, and a failure on one stops all.
#include "vcm/errors.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/estimate.h"
#include "vcm/pipeline/estimate_file.h"
#include "vcm/sample/sample_shapes.h"

#include "support/file_test.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <barrier>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using vcm::EstimateOptions;
using vcm::Points;

class EstimateFile : public vcm::testing::FileTest {
 protected:
  EstimateFile() : FileTest("estimate-file") {}

  // The input and output folders' entries other than the files the test made: temporary files
  // left behind.
  [[nodiscard]] std::vector<std::string> leftovers(const std::vector<std::string>& expected) const {
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(directory_)) {
      const std::string name = entry.path().filename().string();
      if (std::find(expected.begin(), expected.end(), name) == expected.end()) found.push_back(name);
    }
    return found;
  }
};

// Output column name → values, x y z included.
std::map<std::string, Eigen::VectorXd> columns_of(const vcm::PointCloud& cloud) {
  std::map<std::string, Eigen::VectorXd> columns;
  for (int axis = 0; axis < 3; ++axis) columns[std::string(1, "xyz"[axis])] = cloud.positions.col(axis);
  for (std::size_t k = 0; k < cloud.extra_names.size(); ++k)
    columns[cloud.extra_names[k]] = cloud.extra_values.col(static_cast<Eigen::Index>(k));
  return columns;
}

std::map<std::string, Eigen::VectorXd> columns_of(const std::vector<vcm::OutputColumn>& names, const Eigen::MatrixXd& table) {
  std::map<std::string, Eigen::VectorXd> columns;
  for (std::size_t k = 0; k < names.size(); ++k) columns[names[k].name] = table.col(static_cast<Eigen::Index>(k));
  return columns;
}

// The in-core table against the file's, as tiles_test.cpp compares them: the worst relative error
// per column group must be <= 1e-9, 0/1 columns equal.
void expect_same_columns(const std::map<std::string, Eigen::VectorXd>& in_core, const std::map<std::string, Eigen::VectorXd>& file,
                         const std::string& label) {
  ASSERT_EQ(in_core.size(), file.size()) << label;
  for (const auto& [name, values] : in_core) {
    ASSERT_TRUE(file.count(name)) << label << ": no column " << name;
    ASSERT_EQ(values.size(), file.at(name).size()) << label << ": " << name;
  }
  const Eigen::Index rows = in_core.at("x").size();
  const auto flag = [&](const char* name, Eigen::Index i) { return in_core.count(name) && in_core.at(name)[i] != 0.0; };
  const bool features = in_core.count("k1") > 0;
  const double k_scale = features ? in_core.at("k2").cwiseAbs().maxCoeff() : 0.0;
  // Triples compared up to sign where determined: a corner's normal is the face the plane fit
  // settles on (rounding can sway it, tiles_test.cpp), d1 d2 where k1 and k2 differ, e3 on edges.
  const std::vector<std::pair<std::string, std::function<bool(Eigen::Index)>>> triples{
      {"n", [&](Eigen::Index i) { return !flag("corner", i); }},
      {"d1", [&](Eigen::Index i) { return std::abs(in_core.at("k1")[i] - in_core.at("k2")[i]) > 1e-6 * k_scale; }},
      {"d2", [&](Eigen::Index i) { return std::abs(in_core.at("k1")[i] - in_core.at("k2")[i]) > 1e-6 * k_scale; }},
      {"e", [&](Eigen::Index i) { return flag("edge", i) && !flag("corner", i); }}};
  std::vector<std::string> done;
  for (const auto& [prefix, determined] : triples) {
    if (!in_core.count(prefix + "x")) continue;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < rows; ++i) {
      if (!determined(i)) continue;
      double plus = 0.0, minus = 0.0;
      for (const char axis : {'x', 'y', 'z'}) {
        const std::string name = prefix + axis;
        plus = std::max(plus, std::abs(in_core.at(name)[i] - file.at(name)[i]));
        minus = std::max(minus, std::abs(in_core.at(name)[i] + file.at(name)[i]));
      }
      worst = std::max(worst, std::min(plus, minus));
    }
    EXPECT_LE(worst, 1e-9) << label << ": " << prefix << "x " << prefix << "y " << prefix << "z";
    for (const char axis : {'x', 'y', 'z'}) done.push_back(prefix + axis);
  }
  for (const auto& [name, values] : in_core) {
    if (std::find(done.begin(), done.end(), name) != done.end()) continue;
    if (name == "edge" || name == "corner" || name == "boundary") {
      EXPECT_EQ((values - file.at(name)).cwiseAbs().sum(), 0.0) << label << ": " << name;
      continue;
    }
    const double scale = std::max(values.cwiseAbs().maxCoeff(), 1e-300);
    EXPECT_LE((values - file.at(name)).cwiseAbs().maxCoeff() / scale, 1e-9) << label << ": " << name;
  }
}

std::map<std::string, Eigen::VectorXd> in_core_columns(const Points& points, const EstimateOptions& options) {
  vcm::Estimates estimates = vcm::estimate(points, options);
  const std::vector<vcm::OutputColumn> names = vcm::estimate_columns(estimates);
  return columns_of(names, vcm::estimate_table(points, std::move(estimates)));
}

std::string write_cloud(const std::string& path, const Points& points) {
  vcm::write_point_cloud(path, {{"x"}, {"y"}, {"z"}}, points);
  return path;
}

TEST_F(EstimateFile, GivesTheInCoreEstimatesForAnyTileSize) {
  const Points points = vcm::sample_shape(vcm::Shape::Cube, 6000, {.noise = 0.01, .seed = 5}).positions;
  const std::string input = write_cloud(path_of("cube.ply"), points);
  const EstimateOptions options;
  const auto in_core = in_core_columns(points, options);
  // One tile, tiles of 858 (the in-core tiles' test size), tiles smaller than their halo.
  for (const std::size_t tile_points : {6000u, 858u, 150u}) {
    EstimateOptions tiled = options;
    tiled.tile_points = tile_points;
    const std::string output = path_of("out-" + std::to_string(tile_points) + ".ply");
    const vcm::FileEstimateSummary summary = vcm::estimate_file(input, output, tiled, {.chunk_points = 1000});
    EXPECT_EQ(summary.point_count, 6000u);
    EXPECT_GE(summary.tile_count, 6000 / tile_points);
    EXPECT_GT(summary.processed_per_owned, 1.0 - 1e-12);
    expect_same_columns(in_core, columns_of(vcm::read_point_cloud(output)), "tiles of " + std::to_string(tile_points));
  }
  EXPECT_EQ(leftovers({"cube.ply", "out-6000.ply", "out-858.ply", "out-150.ply"}), std::vector<std::string>{});
}

TEST_F(EstimateFile, OpenBordersGivenRadiiRawVcmAndNormalsOnly) {
  const Points points = vcm::sample_shape(vcm::Shape::Saddle, 5000, {.noise = 0.005, .seed = 2}).positions;
  const std::string input = write_cloud(path_of("saddle.csv"), points);
  std::vector<EstimateOptions> cases(3);
  cases[1].offset_radius = 0.3;
  cases[1].convolution_radius = 0.1;
  cases[1].raw_vcm = true;
  cases[2].normals_only = true;
  cases[2].kernel = vcm::Kernel::Hat;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    EstimateOptions tiled = cases[k];
    tiled.tile_points = 700;
    const std::string output = path_of("out.ply");
    (void)vcm::estimate_file(input, output, tiled, {.chunk_points = 777});
    expect_same_columns(in_core_columns(points, cases[k]), columns_of(vcm::read_point_cloud(output)), "case " + std::to_string(k));
  }
}

TEST_F(EstimateFile, DuplicatesLatticeCutsAndIsolatedPoints) {
  // x on a lattice (points exactly on the planned cuts), 300 duplicates, 3 isolated points.
  Points points = vcm::sample_shape(vcm::Shape::Cube, 3000, {.noise = 0.01, .seed = 9}).positions;
  points.col(0) = (points.col(0) / 0.05).array().round() * 0.05;
  Points cloud(points.rows() + 303, 3);
  cloud.topRows(points.rows()) = points;
  cloud.middleRows(points.rows(), 300) = points.topRows(300);
  cloud.bottomRows(3) << 9, 9, 9, -9, 9, 9, 9, -9, 9;
  const std::string input = write_cloud(path_of("cloud.ply"), cloud);
  EstimateOptions options;  // the default radii: ~50 samples a ball, as the tiles' test
  const auto in_core = in_core_columns(cloud, options);
  options.tile_points = 333;
  (void)vcm::estimate_file(input, path_of("out.csv"), options, {.chunk_points = 500});
  expect_same_columns(in_core, columns_of(vcm::read_point_cloud(path_of("out.csv"))), "lattice and duplicates");
}

TEST_F(EstimateFile, EveryOutputFormatHoldsTheRowsOfWritePointCloud) {
  const Points points = vcm::sample_shape(vcm::Shape::Sphere, 2000, {.seed = 4}).positions;
  const std::string input = write_cloud(path_of("sphere.ply"), points);
  EstimateOptions options;
  options.normals_only = true;
  options.tile_points = 2000;  // one tile: the in-core arithmetic, so the bytes can be compared
  vcm::Estimates estimates = vcm::estimate(points, EstimateOptions{.normals_only = true});
  const std::vector<vcm::OutputColumn> names = vcm::estimate_columns(estimates);
  const Eigen::MatrixXd table = vcm::estimate_table(points, std::move(estimates));
  for (const std::string extension : {".ply", ".csv", ".pcd", ".las"}) {
    vcm::write_point_cloud(path_of("whole" + extension), names, table);
    (void)vcm::estimate_file(input, path_of("file" + extension), options, {.chunk_points = 300});
    const vcm::PointCloud whole = vcm::read_point_cloud(path_of("whole" + extension));
    const vcm::PointCloud file = vcm::read_point_cloud(path_of("file" + extension));
    ASSERT_EQ(whole.positions.rows(), file.positions.rows()) << extension;
    EXPECT_LE((whole.positions - file.positions).cwiseAbs().maxCoeff(), 1e-12) << extension;
    ASSERT_EQ(whole.extra_names, file.extra_names) << extension;
    ASSERT_EQ(whole.extra_values.rows(), file.extra_values.rows()) << extension;
    if (whole.extra_values.size() > 0)  // LAS is read without its extra bytes
      EXPECT_LE((whole.extra_values - file.extra_values).cwiseAbs().maxCoeff(), 1e-9) << extension;
  }
}

TEST_F(EstimateFile, ErrorsAndInterruptionLeaveNoOutputAndNoTemporaryFiles) {
  const Points points = vcm::sample_shape(vcm::Shape::Sphere, 3000, {.seed = 1}).positions;
  // A bad line past the first chunks: the error comes after the streaming began.
  std::ofstream text(path_of("bad.xyz"));
  for (Eigen::Index i = 0; i < points.rows(); ++i) text << points(i, 0) << ' ' << points(i, 1) << ' ' << points(i, 2) << '\n';
  text << "1 2 oops\n";
  text.close();
  EstimateOptions options;
  options.tile_points = 1000;
  try {
    (void)vcm::estimate_file(path_of("bad.xyz"), path_of("out.ply"), options, {.chunk_points = 100});
    ADD_FAILURE() << "no InputError";
  } catch (const vcm::InputError& error) {
    EXPECT_EQ(std::string(error.what()), path_of("bad.xyz") + ":3001: non-numeric token 'oops'");
  }
  EXPECT_EQ(leftovers({"bad.xyz"}), std::vector<std::string>{});

  const std::string input = write_cloud(path_of("sphere.ply"), points);
  int polls = 0;
  const vcm::FileEstimateOptions interrupted_later{.chunk_points = 500, .interrupted = [&] { return ++polls > 12; }};
  EXPECT_THROW((void)vcm::estimate_file(input, path_of("out.ply"), options, interrupted_later), vcm::Interrupted);
  EXPECT_GT(polls, 12);
  EXPECT_EQ(leftovers({"bad.xyz", "sphere.ply"}), std::vector<std::string>{});

  EstimateOptions knn = options;
  knn.kernel = vcm::Kernel::Knn;
  EXPECT_THROW((void)vcm::estimate_file(input, path_of("out.ply"), knn), std::invalid_argument);
  EXPECT_THROW((void)vcm::estimate_file(input, path_of("out.ply"), EstimateOptions{}), std::invalid_argument);  // no tile size
  EXPECT_THROW((void)vcm::estimate_file(input, path_of("out.xyz"), options), vcm::OutputError);
  EXPECT_EQ(leftovers({"bad.xyz", "sphere.ply"}), std::vector<std::string>{});
}

// The processes of a shared run played by threads of this process: the collectives meet at a
// barrier, the messages go through one queue per sender.
class ThreadGroup {
 public:
  explicit ThreadGroup(int size) : size_(size), barrier_(size), failures_(static_cast<std::size_t>(size)),
                                   values_(static_cast<std::size_t>(size)), queues_(static_cast<std::size_t>(size)) {}

  class Member final : public vcm::ProcessGroup {
   public:
    Member(ThreadGroup& group, int rank) : group_(group), rank_(rank) {}
    [[nodiscard]] int rank() const override { return rank_; }
    [[nodiscard]] int size() const override { return group_.size_; }
    void agree(std::exception_ptr failure) const override {
      group_.failures_[static_cast<std::size_t>(rank_)] = failure;
      group_.barrier_.arrive_and_wait();
      std::exception_ptr first;
      for (const std::exception_ptr& any : group_.failures_)
        if (any && !first) first = any;
      group_.barrier_.arrive_and_wait();  // all have read before the next step writes
      if (first) std::rethrow_exception(first);
    }
    [[nodiscard]] bool same_everywhere(std::uint64_t value) const override {
      group_.values_[static_cast<std::size_t>(rank_)] = value;
      group_.barrier_.arrive_and_wait();
      const bool same = std::all_of(group_.values_.begin(), group_.values_.end(), [&](std::uint64_t v) { return v == value; });
      group_.barrier_.arrive_and_wait();
      return same;
    }
    void send(const std::vector<char>& message) const override {
      const std::lock_guard lock(group_.mutex_);
      group_.queues_[static_cast<std::size_t>(rank_)].push_back(message);
      group_.arrived_.notify_all();
    }
    [[nodiscard]] std::vector<char> receive(int from) const override {
      std::unique_lock lock(group_.mutex_);
      auto& queue = group_.queues_[static_cast<std::size_t>(from)];
      group_.arrived_.wait(lock, [&] { return !queue.empty(); });
      std::vector<char> message = std::move(queue.front());
      queue.pop_front();
      return message;
    }

   private:
    ThreadGroup& group_;
    int rank_;
  };

  // Runs run(member) on `size` threads at once; the exceptions each thread's call threw.
  std::vector<std::exception_ptr> run(const std::function<void(const Member&)>& body) {
    std::vector<std::exception_ptr> thrown(static_cast<std::size_t>(size_));
    std::vector<std::thread> threads;
    for (int rank = 0; rank < size_; ++rank)
      threads.emplace_back([&, rank] {
        const Member member(*this, rank);
        try {
          body(member);
        } catch (...) {
          thrown[static_cast<std::size_t>(rank)] = std::current_exception();
        }
      });
    for (std::thread& thread : threads) thread.join();
    return thrown;
  }

 private:
  int size_;
  std::barrier<> barrier_;
  std::vector<std::exception_ptr> failures_;
  std::vector<std::uint64_t> values_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<std::deque<std::vector<char>>> queues_;
};

std::string file_bytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

TEST_F(EstimateFile, SharedByProcessesOrTilesAtOnceGiveTheOneProcessBytes) {
  const Points points = vcm::sample_shape(vcm::Shape::Cube, 6000, {.noise = 0.01, .seed = 5}).positions;
  const std::string input = write_cloud(path_of("cube.ply"), points);
  EstimateOptions options;
  options.tile_points = 800;
  options.threads = 1;
  (void)vcm::estimate_file(input, path_of("one.ply"), options, {.chunk_points = 1000});
  // Several tiles at once in one process: the same tiles, the same bytes.
  (void)vcm::estimate_file(input, path_of("at_once.ply"), options, {.chunk_points = 1000, .tiles_at_once = 3});
  EXPECT_EQ(file_bytes(path_of("one.ply")), file_bytes(path_of("at_once.ply")));
  for (const int processes : {2, 3}) {
    ThreadGroup group(processes);
    const std::string output = path_of("shared" + std::to_string(processes) + ".ply");
    const auto thrown = group.run([&](const ThreadGroup::Member& member) {
      vcm::FileEstimateOptions file_options{.chunk_points = 1000};
      file_options.processes = &member;
      const vcm::FileEstimateSummary summary = vcm::estimate_file(input, output, options, file_options);
      if (member.rank() == 0) EXPECT_EQ(summary.point_count, 6000u);
    });
    for (const std::exception_ptr& any : thrown) EXPECT_FALSE(any) << processes << " processes";
    EXPECT_EQ(file_bytes(path_of("one.ply")), file_bytes(output)) << processes << " processes";
  }
  EXPECT_EQ(leftovers({"cube.ply", "one.ply", "at_once.ply", "shared2.ply", "shared3.ply"}), std::vector<std::string>{});
}

TEST_F(EstimateFile, SharedByProcessesAFailureOnOneStopsAll) {
  const Points points = vcm::sample_shape(vcm::Shape::Sphere, 4000, {.seed = 3}).positions;
  const std::string input = write_cloud(path_of("sphere.ply"), points);
  EstimateOptions options;
  options.tile_points = 500;
  options.threads = 1;
  ThreadGroup group(2);
  const auto thrown = group.run([&](const ThreadGroup::Member& member) {
    int polls = 0;
    vcm::FileEstimateOptions file_options{.chunk_points = 500};
    // Past the three passes over the 8 chunks: within its tiles, while process 0 estimates its own.
    if (member.rank() == 1) file_options.interrupted = [&] { return ++polls > 30; };
    file_options.processes = &member;
    (void)vcm::estimate_file(input, path_of("out.ply"), options, file_options);
  });
  for (const std::exception_ptr& any : thrown) {
    ASSERT_TRUE(any);
    EXPECT_THROW(std::rethrow_exception(any), vcm::Interrupted);
  }
  EXPECT_EQ(leftovers({"sphere.ply"}), std::vector<std::string>{});
}

}  // namespace
