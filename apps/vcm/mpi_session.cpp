// apps/vcm/mpi_session.cpp — see mpi_session.h. The only file of the program that calls MPI;
// VCM_WITH_MPI (CMakeLists.txt, with MPI::MPI_CXX linked to the program only) compiles it in.
#include "mpi_session.h"

#include <algorithm>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <stdexcept>

#if VCM_WITH_MPI
#include <mpi.h>
#endif

namespace vcm::cli {
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

#if VCM_WITH_MPI

std::string mpi_description() {
#if defined(OMPI_MAJOR_VERSION)
  return "Open MPI " + std::to_string(OMPI_MAJOR_VERSION) + "." + std::to_string(OMPI_MINOR_VERSION) + "." +
         std::to_string(OMPI_RELEASE_VERSION);
#elif defined(MPICH_VERSION)
  return std::string("MPICH ") + MPICH_VERSION;
#else
  return "MPI " + std::to_string(MPI_VERSION) + "." + std::to_string(MPI_SUBVERSION);
#endif
}

MpiSession::MpiSession() {
  if (!launched_by_mpi()) return;
  // FUNNELED: only the main thread calls MPI; TBB's workers compute between the calls.
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  connected_ = true;
}

MpiSession::~MpiSession() {
  if (connected_) MPI_Finalize();
}

Outcome MpiSession::agree(const Outcome& mine) const {
  if (!connected_) return mine;
  const int failing = mine.exit_code != 0 ? rank_ : size_;
  int first = size_;
  MPI_Allreduce(&failing, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == size_) return {};
  Outcome common = mine;
  MPI_Bcast(&common.exit_code, 1, MPI_INT, first, MPI_COMM_WORLD);
  unsigned long long length = common.message.size();
  MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, first, MPI_COMM_WORLD);
  common.message.resize(length);
  MPI_Bcast(common.message.data(), static_cast<int>(length), MPI_CHAR, first, MPI_COMM_WORLD);
  if (first != 0) common.message = "process " + std::to_string(first) + ": " + common.message;
  return common;
}

bool MpiSession::same_everywhere(std::uint64_t value) const {
  if (!connected_) return true;
  std::uint64_t lowest = value, highest = value;
  MPI_Allreduce(&value, &lowest, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&value, &highest, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  return lowest == highest;
}

std::vector<int> MpiSession::maximum(std::vector<int> values) const {
  if (connected_)
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return values;
}

void MpiSession::gather_rows(const std::vector<double>& mine, int width, const std::vector<std::size_t>& counts,
                             std::vector<double>& all) const {
  if (!connected_) {
    all = mine;
    return;
  }
  // Counts in rows of one derived type, not in doubles: 2^31 rows, not 2^31 values.
  MPI_Datatype row;
  MPI_Type_contiguous(width, MPI_DOUBLE, &row);
  MPI_Type_commit(&row);
  std::vector<int> row_counts, first_rows;
  if (rank_ == 0) {
    row_counts.assign(counts.begin(), counts.end());
    first_rows.resize(counts.size());
    std::exclusive_scan(row_counts.begin(), row_counts.end(), first_rows.begin(), 0);
  }
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size() / static_cast<std::size_t>(width)), row, all.data(),
              row_counts.data(), first_rows.data(), row, 0, MPI_COMM_WORLD);
  MPI_Type_free(&row);
}

// The tag of send_to_first's messages: the collectives above use none.
constexpr int kToFirstTag = 7;

void MpiSession::send_to_first(const std::vector<char>& message) const {
  if (!connected_) throw std::logic_error("send_to_first: this process is not one of an MPI job");
  if (message.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::logic_error("send_to_first: a message of 2^31 bytes or more");
  MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kToFirstTag, MPI_COMM_WORLD);
}

std::vector<char> MpiSession::receive_from(int from) const {
  if (!connected_) throw std::logic_error("receive_from: this process is not one of an MPI job");
  MPI_Status status;
  MPI_Probe(from, kToFirstTag, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::vector<char> message(static_cast<std::size_t>(size));
  MPI_Recv(message.data(), size, MPI_CHAR, from, kToFirstTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return message;
}

void MpiSession::abort(int exit_code) const {
  if (connected_) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);
}

#else  // built without MPI: one process, whatever launched it

namespace {

// The first of these variables that is set and holds a number, else `fallback`.
int environment_number(std::initializer_list<const char*> names, int fallback) {
  for (const char* name : names) {
    const char* text = std::getenv(name);
    if (text == nullptr || *text == '\0') continue;
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (*end == '\0' && value >= 0 && value < (1L << 30)) return static_cast<int>(value);
  }
  return fallback;
}

}  // namespace


std::string mpi_description() { return "no"; }

MpiSession::MpiSession() {
  // No MPI to ask: the launcher's variables, so that main() can refuse a shared run once.
  if (!launched_by_mpi()) return;
  rank_ = environment_number({"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}, 0);
  size_ = std::max(1, environment_number({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}, 1));
}

MpiSession::~MpiSession() = default;

Outcome MpiSession::agree(const Outcome& mine) const { return mine; }

bool MpiSession::same_everywhere(std::uint64_t) const { return true; }

std::vector<int> MpiSession::maximum(std::vector<int> values) const { return values; }

void MpiSession::gather_rows(const std::vector<double>& mine, int, const std::vector<std::size_t>&,
                             std::vector<double>& all) const {
  all = mine;
}

void MpiSession::send_to_first(const std::vector<char>&) const {
  throw std::logic_error("send_to_first: built without MPI");
}

std::vector<char> MpiSession::receive_from(int) const { throw std::logic_error("receive_from: built without MPI"); }

void MpiSession::abort(int exit_code) const { std::exit(exit_code); }

#endif

}  // namespace vcm::cli
