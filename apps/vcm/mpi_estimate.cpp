// apps/vcm/mpi_estimate.cpp — see mpi_estimate.h. No MPI call here: the collectives are
// mpi_session.h's. Each step that can fail on one rank alone (an option, the output folder on
// rank 0, a file missing on one machine, memory) ends in MpiSession::agree, so that every rank
// leaves at the same step with the same code and no rank waits in a collective for one that left.
#include "mpi_estimate.h"

#include "interrupt_handler.h"
#include "memory_budget.h"
#include "output_paths.h"
#include "vcm/io/read_point_chunks.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/estimate.h"
#include "vcm/pipeline/estimate_file.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <stdexcept>

namespace vcm::cli {
namespace {

// Every array of Estimates with one row per point, in one fixed order. An array added to
// Estimates must be added here, or a shared run would leave its columns out (the byte comparison
// of tests/cli/mpi_estimate_test.sh would show it).
template <class AnyEstimates, class Visit>
void for_each_row_array(AnyEstimates& estimates, Visit&& visit) {
  visit(estimates.normals);
  visit(estimates.eigenvalues);
  visit(estimates.edge_scores);
  visit(estimates.principal_curvatures);
  visit(estimates.principal_directions);
  visit(estimates.mean_abs_curvature);
  visit(estimates.edge);
  visit(estimates.edge_directions);
  visit(estimates.corner);
  visit(estimates.boundary);
  visit(estimates.raw_vcm);
}

// The columns of each row array, 0 for an array without rows (not asked for, or no owned point).
std::vector<int> array_widths(const Estimates& estimates) {
  std::vector<int> widths;
  for_each_row_array(estimates, [&](const auto& array) { widths.push_back(array.rows() > 0 ? static_cast<int>(array.cols()) : 0); });
  return widths;
}

// The rows the tiles of `share` own, tile after tile: the order this rank sends them in.
std::vector<std::uint32_t> owned_rows(const std::vector<Tile>& tiles, const std::vector<std::size_t>& share) {
  std::vector<std::uint32_t> rows;
  for (const std::size_t index : share) rows.insert(rows.end(), tiles[index].owned.begin(), tiles[index].owned.end());
  return rows;
}

std::size_t owned_count(const std::vector<Tile>& tiles, const std::vector<std::size_t>& share) {
  std::size_t count = 0;
  for (const std::size_t index : share) count += tiles[index].owned.size();
  return count;
}

// The rows' values, row after row, the arrays in for_each_row_array's order at the agreed widths
// (the flags as doubles: 0 and 1, exact).
std::vector<double> pack_rows(const Estimates& estimates, const std::vector<std::uint32_t>& rows, const std::vector<int>& widths) {
  const int width = std::accumulate(widths.begin(), widths.end(), 0);
  std::vector<double> values;
  values.reserve(rows.size() * static_cast<std::size_t>(width));
  for (const std::uint32_t row : rows) {
    std::size_t array_index = 0;
    for_each_row_array(estimates, [&](const auto& array) {
      const int columns = widths[array_index++];
      if (columns > 0 && array.rows() <= static_cast<Eigen::Index>(row))
        throw std::logic_error("a shared run's tile gave no row " + std::to_string(row) + " of an estimate");
      for (int column = 0; column < columns; ++column) values.push_back(static_cast<double>(array(row, column)));
    });
  }
  return values;
}

// Rank 0's own share made the whole cloud's: each array the ranks agree on sized for every point.
void size_for_every_point(Estimates& estimates, const std::vector<int>& widths, Eigen::Index point_count) {
  std::size_t array_index = 0;
  for_each_row_array(estimates, [&](auto& array) {
    const int columns = widths[array_index++];
    if (columns > 0 && array.rows() == 0) array.setZero(point_count, columns);
  });
}

// Row k of `values` (pack_rows' layout) into row rows[k] of every array.
void unpack_rows(const double* values, const std::vector<std::uint32_t>& rows, const std::vector<int>& widths, Estimates& estimates) {
  for (const std::uint32_t row : rows) {
    std::size_t array_index = 0;
    for_each_row_array(estimates, [&](auto& array) {
      using Scalar = typename std::decay_t<decltype(array)>::Scalar;
      const int columns = widths[array_index++];
      for (int column = 0; column < columns; ++column) array(row, column) = static_cast<Scalar>(*values++);
    });
  }
}

// FNV-1a over the point count and the coordinates' bytes: equal clouds, equal fingerprints.
std::uint64_t cloud_fingerprint(const Points& points) {
  std::uint64_t hash = 1469598103934665603ull;
  const auto mix = [&](const unsigned char* bytes, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) hash = (hash ^ bytes[k]) * 1099511628211ull;
  };
  const std::uint64_t count = static_cast<std::uint64_t>(points.rows());
  mix(reinterpret_cast<const unsigned char*>(&count), sizeof count);
  mix(reinterpret_cast<const unsigned char*>(points.data()), static_cast<std::size_t>(points.size()) * sizeof(double));
  return hash;
}

// What the tiles need (tiles.h), said for a shared run, whose tiles the user did not ask for.
void check_tiles_apply(const EstimateOptions& options, int dimension) {
  if (dimension != 3 || options.method != VcmMethod::Exact || options.robust_neighbors)
    throw std::invalid_argument("mpirun: vcm estimate shares tiles among processes, which needs --method exact in 3D "
                                "without --robust: run this one without mpirun");
}

std::string load_text(std::size_t points) {
  char text[32];
  if (points >= 1'000'000) std::snprintf(text, sizeof text, "%.2fM", static_cast<double>(points) / 1e6);
  else std::snprintf(text, sizeof text, "%.0fk", static_cast<double>(points) / 1e3);
  return text;
}

// "[vcm] 2 processes: 4 tiles of at most 100000 points (...), 1.27 points processed per point
// owned, 254k to 255k per process".
void say_the_deal(const std::vector<Tile>& tiles, const std::vector<std::vector<std::size_t>>& shares, std::size_t tile_points,
                  bool tile_points_given, Eigen::Index point_count) {
  std::vector<std::size_t> loads;
  for (const auto& share : shares) {
    std::size_t load = 0;
    for (const std::size_t index : share) load += tile_load(tiles[index]);
    loads.push_back(load);
  }
  const std::size_t processed = std::accumulate(loads.begin(), loads.end(), std::size_t{0});
  const auto [least, most] = std::minmax_element(loads.begin(), loads.end());
  std::fprintf(stderr, "[vcm] %zu processes: %zu tiles of at most %zu points (%s), %.2f points processed per point owned, %s to %s per process\n",
               shares.size(), tiles.size(), tile_points,
               tile_points_given ? "--tile-points" : "the default for this count of processes, docs/scale.md; --tile-points sets it",
               static_cast<double>(processed) / static_cast<double>(point_count), load_text(*least).c_str(), load_text(*most).c_str());
}

// Prints the failure's line once (rank 0) and gives its exit code.
int finish(const MpiSession& session, const Outcome& outcome) {
  if (session.rank() == 0 && !outcome.message.empty()) std::fprintf(stderr, "vcm: %s\n", outcome.message.c_str());
  return outcome.exit_code;
}


// What a shared run holds from one step to the next.
struct SharedRun {
  EstimateOptions options;
  PointCloud cloud;
  std::vector<Tile> tiles;
  std::vector<std::vector<std::size_t>> shares;  //!< the tiles of each rank (deal_tiles)
  Estimates estimates;  //!< this rank's tiles' rows; on rank 0 at the end, every row
};

// Options, as one process checks them, then what a shared run adds; the output path on rank 0
// only, the one that writes (the other machines need not have its folder). Log and progress on
// rank 0 only.
Outcome check_options(const MpiSession& session, const EstimateSettings& settings, const std::string& output, SharedRun& run) {
  const Outcome outcome = session.agree(outcome_of([&] {
    run.options = library_options(settings);
    validate(run.options, settings.dimension);
    check_tiles_apply(run.options, settings.dimension);
    if (session.rank() == 0) check_cloud_output_path("--output", output);
  }));
  if (session.rank() != 0) run.options.log = nullptr, run.options.progress = nullptr;
  return outcome;
}

// Every rank reads the whole cloud, and all must have read the same one.
Outcome read_the_cloud(const MpiSession& session, const std::string& input, SharedRun& run) {
  const Outcome outcome = session.agree(outcome_of([&] {
    run.cloud = session.rank() == 0 ? read_input_cloud(input) : read_point_cloud(input);
  }));
  if (outcome.exit_code != 0) return outcome;
  if (!session.same_everywhere(cloud_fingerprint(run.cloud.positions)))
    return {2, input + ": the processes read different clouds (each process reads the whole file: every machine needs the same one)"};
  return {};
}

// A cloud of one tile: one process runs it in one piece (estimate() does not tile then), as rank 0 does here.
Outcome estimate_in_one_piece(const MpiSession& session, bool tile_points_given, SharedRun& run) {
  if (session.rank() == 0)
    std::fprintf(stderr, "[vcm] %d processes: the %lld points fit one tile of %zu (%s): process 0 runs it alone\n", session.size(),
                 static_cast<long long>(run.cloud.positions.rows()), *run.options.tile_points,
                 tile_points_given ? "--tile-points" : "the default, at least 20000");
  return session.agree(outcome_of([&] {
    if (session.rank() == 0) run.estimates = estimate(run.cloud.positions, run.options);
  }));
}

// The tiles planned alike on every rank and dealt; each rank runs its own and sends their rows
// to rank 0, which puts them in place. Rank 0's receive buffer is sized before the gather, so
// that a failed allocation is agreed on, not met inside a collective.
Outcome estimate_shared_tiles(const MpiSession& session, bool tile_points_given, SharedRun& run) {
  const Points& points = run.cloud.positions;
  const bool speaks = session.rank() == 0;
  Outcome outcome = session.agree(outcome_of([&] {
    run.tiles = plan_tiles(points, run.options);
    run.shares = deal_tiles(run.tiles, session.size());
    if (speaks) say_the_deal(run.tiles, run.shares, *run.options.tile_points, tile_points_given, points.rows());
  }));
  if (outcome.exit_code != 0) return outcome;
  const std::vector<std::size_t>& my_share = run.shares[static_cast<std::size_t>(session.rank())];
  outcome = session.agree(outcome_of([&] { run.estimates = estimate_tiles(points, run.tiles, run.options, my_share); }));
  if (outcome.exit_code != 0) return outcome;

  const std::vector<int> widths = session.maximum(array_widths(run.estimates));
  const int width = std::accumulate(widths.begin(), widths.end(), 0);
  std::vector<double> my_rows, all_rows;
  outcome = session.agree(outcome_of([&] {
    my_rows = pack_rows(run.estimates, owned_rows(run.tiles, my_share), widths);
    if (speaks) all_rows.resize(static_cast<std::size_t>(points.rows()) * static_cast<std::size_t>(width));
  }));
  if (outcome.exit_code != 0) return outcome;
  std::vector<std::size_t> counts;
  for (const auto& share : run.shares) counts.push_back(owned_count(run.tiles, share));
  session.gather_rows(my_rows, width, counts, all_rows);
  std::vector<double>().swap(my_rows);

  return session.agree(outcome_of([&] {
    if (!speaks) return;
    size_for_every_point(run.estimates, widths, points.rows());
    const double* next = all_rows.data();
    for (const auto& share : run.shares) {
      const std::vector<std::uint32_t> rows = owned_rows(run.tiles, share);
      unpack_rows(next, rows, widths, run.estimates);
      next += rows.size() * static_cast<std::size_t>(width);
    }
    add_share_warnings(run.estimates, run.options);  // the whole cloud's flags, as one process warns
  }));
}

// Rank 0 writes as one process writes (a temporary file renamed when complete).
Outcome write_output(const MpiSession& session, const std::string& output, bool ascii,
                     std::chrono::steady_clock::time_point start, const SharedRun& run) {
  return session.agree(outcome_of([&] {
    if (session.rank() != 0) return;
    write_point_cloud(output, estimate_columns(run.estimates), estimate_table(run.cloud.positions, run.estimates), {.ascii = ascii});
    std::fprintf(stderr, "[vcm] wrote %s (%.2f s total, %d processes)\n", output.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), session.size());
  }));
}

// The streamed run (estimate_file.h) shared among the processes: each keeps only its own tiles.

/// What every process of a streamed shared run throws once one of them failed: the agreed
/// outcome (not a std::exception, so that outcome_of() does not map it again).
struct AgreedFailure {
  Outcome outcome;
};

/// estimate_file()'s processes, over the session's MPI.
class MpiProcessGroup final : public ProcessGroup {
 public:
  explicit MpiProcessGroup(const MpiSession& session) : session_(session) {}
  [[nodiscard]] int rank() const override { return session_.rank(); }
  [[nodiscard]] int size() const override { return session_.size(); }
  void agree(std::exception_ptr failure) const override {
    const Outcome mine = failure ? outcome_of([&] { std::rethrow_exception(failure); }) : Outcome{};
    const Outcome common = session_.agree(mine);
    if (common.exit_code != 0) throw AgreedFailure{common};
  }
  [[nodiscard]] bool same_everywhere(std::uint64_t value) const override { return session_.same_everywhere(value); }
  void send(const std::vector<char>& message) const override { session_.send_to_first(message); }
  [[nodiscard]] std::vector<char> receive(int from) const override { return session_.receive_from(from); }

 private:
  const MpiSession& session_;
};

// The processes that share this machine (Open MPI's and MPICH's variables; 1 if unknown): a
// budget taken from the available memory is theirs together.
int processes_on_this_machine() {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"}) {
    const char* text = std::getenv(name);
    if (text != nullptr && std::atoi(text) > 0) return std::atoi(text);
  }
  return 1;
}

// Options and the plan: --max-memory is each process's budget; without it, the available memory
// shared by the processes of this machine.
Outcome plan_streamed_run(const MpiSession& session, const std::string& input, const std::string& output,
                          const EstimateSettings& settings, EstimateOptions& options, MemoryPlan& plan) {
  return session.agree(outcome_of([&] {
    options = library_options(settings);
    validate(options, settings.dimension);
    check_tiles_apply(options, settings.dimension);
    std::optional<std::uint64_t> budget;
    std::string source;
    if (!settings.max_memory.empty()) {
      budget = parse_memory_size(settings.max_memory);
      source = "--max-memory, each process";
    } else if (const std::optional<std::uint64_t> available = available_memory()) {
      const int sharing = processes_on_this_machine();
      budget = static_cast<std::uint64_t>(0.9 * static_cast<double>(*available) / sharing);
      source = "90% of the available memory over " + std::to_string(sharing) + " processes on this machine";
    }
    if (session.rank() == 0) check_cloud_output_path("--output", output);
    const std::optional<std::uint64_t> count = streamed_point_count(input);
    if (!count)
      throw std::invalid_argument("mpirun with --out-of-core or --max-memory streams the input: PLY (binary: without list "
                                  "properties before or in the vertices), LAS, XYZ/TXT, CSV and binary PCD; " + input + " is read whole: convert it first");
    plan = plan_out_of_core(*count, budget, source);
    // Enough tiles for every process (default_tile_points' rule), unless --tile-points is given.
    const std::size_t shared = shared_tile_count(session.size());
    if (plan.tile_points && *count > 0) {
      const std::size_t even = std::max<std::size_t>((*count + shared - 1) / shared, kSmallestDefaultTile);
      if (even < *plan.tile_points) {
        plan.tile_points = even;
        plan.report += "; tiles of at most " + std::to_string(even) + " points for " + std::to_string(session.size()) +
                       " processes (docs/scale.md; --tile-points sets it)";
      }
    }
    if (settings.tile_points > 0) {
      plan.tile_points = settings.tile_points;
      plan.report = "memory: out of core, tiles of at most " + std::to_string(settings.tile_points) +
                    " points (--tile-points), chunks of " + std::to_string(plan.chunk_points);
    }
  }));
}

// --out-of-core or --max-memory under mpirun: estimate_file() shared by the processes, each
// holding one tile at a time of its own tiles; process 0 merges and writes.
int estimate_streamed_across_processes(const MpiSession& session, const std::string& input, const std::string& output,
                                       const EstimateSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const auto thread_limit = limit_threads(settings.threads);
  const InterruptHandler interrupts;
  EstimateOptions options;
  MemoryPlan plan;
  Outcome outcome = plan_streamed_run(session, input, output, settings, options, plan);
  if (outcome.exit_code != 0) return finish(session, outcome);
  if (session.rank() == 0) std::fprintf(stderr, "[vcm] %s\n", plan.report.c_str());
  else options.log = nullptr, options.progress = nullptr;
  options.tile_points = plan.tile_points;
  const MpiProcessGroup group(session);
  FileEstimateOptions file_options = file_estimate_options(settings, plan);
  file_options.processes = &group;
  try {
    outcome = outcome_of([&] { (void)estimate_file(input, output, options, file_options); });
  } catch (const AgreedFailure& agreed) {
    outcome = agreed.outcome;
  }
  if (outcome.exit_code == 0 && session.rank() == 0)
    std::fprintf(stderr, "[vcm] wrote %s (%.2f s total, %d processes)\n", output.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), session.size());
  return finish(session, outcome);
}

}  // namespace

std::size_t default_tile_points(std::size_t point_count, int processes) {
  // The k-d split halves parts, so ceil(N / P) makes P tiles for P a power of two.
  const std::size_t tile_count = shared_tile_count(processes);
  return std::max((point_count + tile_count - 1) / tile_count, kSmallestDefaultTile);
}

std::size_t tile_load(const Tile& tile) { return tile.owned.empty() ? 0 : tile.owned.size() + tile.halo.size(); }

std::vector<std::vector<std::size_t>> deal_tiles(const std::vector<Tile>& tiles, int processes) {
  std::vector<std::size_t> loads;
  for (const Tile& tile : tiles) loads.push_back(tile_load(tile));
  std::vector<std::vector<std::size_t>> shares(static_cast<std::size_t>(std::max(processes, 1)));
  const std::vector<int> process_of = deal_by_load(loads, processes);
  for (std::size_t index = 0; index < tiles.size(); ++index) shares[static_cast<std::size_t>(process_of[index])].push_back(index);
  return shares;
}

int estimate_across_processes(const MpiSession& session, const std::string& input, const std::string& output,
                              const EstimateSettings& settings) {
  if (settings.out_of_core || !settings.max_memory.empty())
    return estimate_streamed_across_processes(session, input, output, settings);
  const auto start = std::chrono::steady_clock::now();
  const auto thread_limit = limit_threads(settings.threads);  // per process
  SharedRun run;
  Outcome outcome = check_options(session, settings, output, run);
  if (outcome.exit_code == 0) outcome = read_the_cloud(session, input, run);
  if (outcome.exit_code == 0) {
    const auto point_count = static_cast<std::size_t>(run.cloud.positions.rows());
    const bool tile_points_given = settings.tile_points > 0;
    run.options.tile_points = tile_points_given ? static_cast<std::size_t>(settings.tile_points)
                                                : default_tile_points(point_count, session.size());
    outcome = point_count <= *run.options.tile_points ? estimate_in_one_piece(session, tile_points_given, run)
                                                      : estimate_shared_tiles(session, tile_points_given, run);
  }
  if (outcome.exit_code == 0) outcome = write_output(session, output, settings.ascii, start, run);
  return finish(session, outcome);
}

}  // namespace vcm::cli
