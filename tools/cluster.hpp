#pragma once
// The ranks of an MPI job (`mpirun -n K granfd …`), or a world of one when granfd is not built
// with MPI (GRANFD_MPI) or not started by an MPI launcher: MPI is initialised only when the
// launcher's environment says so (Open MPI's OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK, PMI's
// PMI_SIZE), so that the serial command line never pays for it or depends on it.
//
// What granfd distributes: `simulate`'s realizations, to whichever rank is free (dynamic, the
// default: SharedCounter) or round robin (static: realization first + k on rank k mod K), each
// rank writing the files a serial run writes, rank 0 printing every summary in realization order; `analyze`'s files, in contiguous shares whose per-file products rank 0
// reduces (distributed_analysis.hpp); `measure`, both, round after round. A failure on one rank
// ends the job (MPI_Abort) with that rank's message.
#include <cstddef>
#include <string>
#include <vector>

namespace granfd::cli {

class Cluster;

/// A count shared by every rank of the job, kept on rank 0 and drawn from by one-sided atomic
/// fetch-and-add (MPI_Fetch_and_op): the next realization of a dynamic schedule, whichever rank
/// is free first. Creating and destroying it are collective; without MPI it counts locally.
class SharedCounter {
 public:
  SharedCounter(const Cluster& world, std::size_t start);
  ~SharedCounter();
  SharedCounter(const SharedCounter&) = delete;
  SharedCounter& operator=(const SharedCounter&) = delete;
  /// The count before adding `n`.
  std::size_t take(std::size_t n);

 private:
  struct Window;
  Window* m_window = nullptr;
  std::size_t m_local = 0;
};

class Cluster {
 public:
  /// Joins the MPI job if there is one (MPI_Init), else a world of one rank.
  Cluster(int& argc, char**& argv);
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  /// The cluster of this process (set up in main).
  static const Cluster& world();

  [[nodiscard]] std::size_t rank() const { return m_rank; }
  [[nodiscard]] std::size_t size() const { return m_size; }
  [[nodiscard]] bool distributed() const { return m_size > 1; }
  /// Every rank's `text`, in rank order, on rank 0 (the others get an empty list). Collective.
  [[nodiscard]] std::vector<std::string> gather(const std::string& text) const;
  /// Returns when every rank has called it (MPI_Barrier). A gather is no barrier: ranks other than
  /// 0 may leave it before rank 0 arrives.
  void barrier() const;
  /// Rank 0's `text` on every rank. Collective.
  [[nodiscard]] std::string broadcast(const std::string& text) const;
  /// Ends every rank of the job with `code` (MPI_Abort); returns only without MPI.
  void abort(int code) const;

 private:
  std::size_t m_rank = 0, m_size = 1;
  bool m_initialised = false;
};

}  // namespace granfd::cli
