// apps/vcm/mpi_session.h — whether this process is one of an MPI job, and MPI's lifetime in it.
//
// In: the variables an MPI launcher sets in each process's environment (mpirun/mpiexec of Open
// MPI or MPICH, Slurm's srun with PMI or PMIx). Out: this process's rank and the job's size, the
// few collective steps that `mpirun -np K vcm estimate` needs (mpi_estimate.h: one outcome for
// all, the identity of the cloud each read, the gather of the rows), and the MPI line of
// `vcm --version`. A process that no launcher started never calls MPI: it is rank 0 of 1, and so
// is every process of a build without MPI (CMake's VCM_WITH_MPI), which knows its rank and the
// job's size from the environment only, to refuse a shared run (main.cpp).
#pragma once

#include "exit_codes.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vcm::cli {

/// Whether an MPI launcher started this process: OMPI_COMM_WORLD_SIZE (Open MPI), PMI_SIZE or
/// PMI_RANK (MPICH, Intel MPI, srun --mpi=pmi2) or PMIX_RANK (PMIx) is set.
[[nodiscard]] bool launched_by_mpi();

/// The MPI the program was built with ("Open MPI 4.1.4", "MPICH 4.0", "MPI 3.1"), or "no".
[[nodiscard]] std::string mpi_description();

/// MPI_Init_thread on construction and MPI_Finalize on destruction, in a process that a launcher
/// started and that has MPI compiled in; otherwise nothing. Construct one, in main(), before
/// anything else that could run under MPI, and keep it for the process's lifetime. Every
/// collective below must be entered by all ranks, in the same order.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  /// Whether MPI is initialised, so that the collectives below talk to the other ranks.
  [[nodiscard]] bool connected() const { return connected_; }

  /// Collective: the ranks' outcomes of one step made one. Success if every rank succeeded; else
  /// the exit code and message of the lowest failing rank, on every rank (its message prefixed
  /// with "process K: " when K is not 0), so that all ranks exit alike and rank 0 says why.
  [[nodiscard]] Outcome agree(const Outcome& mine) const;

  /// Collective: whether every rank passed the same value.
  [[nodiscard]] bool same_everywhere(std::uint64_t value) const;

  /// Collective: the element-wise maximum over the ranks.
  [[nodiscard]] std::vector<int> maximum(std::vector<int> values) const;

  /// Collective: rank 0 receives in `all` every rank's rows of `width` doubles (`mine`, row
  /// after row), rank k's after those of the ranks below it; counts[k] is rank k's row count, and
  /// `all` is sized for all of them before the call (on rank 0 only: an allocation that fails
  /// must fail before the collective, not inside it). Rows below 2^31 per rank.
  void gather_rows(const std::vector<double>& mine, int width, const std::vector<std::size_t>& counts,
                   std::vector<double>& all) const;

  /// Point to point, to rank 0: one message (below 2^31 bytes), received in order by
  /// receive_from(). Without MPI, std::logic_error.
  void send_to_first(const std::vector<char>& message) const;

  /// On rank 0: the next message that rank `from` sent with send_to_first(), whatever its size.
  [[nodiscard]] std::vector<char> receive_from(int from) const;

  /// The last resort, where the ranks may no longer be in step: MPI_Abort (mpirun ends every
  /// rank) with this exit code; std::exit without MPI.
  [[noreturn]] void abort(int exit_code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool connected_ = false;
};

}  // namespace vcm::cli
