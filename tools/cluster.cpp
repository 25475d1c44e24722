#include "cluster.hpp"

#include <cstdlib>

#include "granfd/core/error.hpp"

#ifdef GRANFD_HAVE_MPI
#include <mpi.h>
#endif

namespace granfd::cli {

namespace {
const Cluster* the_world = nullptr;

[[maybe_unused]] bool launched_by_mpi() {  // used only when built with MPI
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}
}  // namespace

Cluster::Cluster([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
  the_world = this;
#ifdef GRANFD_HAVE_MPI
  if (!launched_by_mpi()) return;
  MPI_Init(&argc, &argv);
  m_initialised = true;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  m_rank = static_cast<std::size_t>(rank), m_size = static_cast<std::size_t>(size);
#else
  if (const char* ranks = std::getenv("OMPI_COMM_WORLD_SIZE"); ranks != nullptr && std::string(ranks) != "1")
    throw InputError("granfd was built without MPI (GRANFD_MPI=OFF): every rank would run the whole command");
#endif
}

Cluster::~Cluster() {
#ifdef GRANFD_HAVE_MPI
  if (m_initialised) MPI_Finalize();
#endif
  the_world = nullptr;
}

const Cluster& Cluster::world() {
  if (the_world == nullptr) throw StateError("granfd: no cluster set up (main)");
  return *the_world;
}

std::vector<std::string> Cluster::gather(const std::string& text) const {
  if (!distributed()) return {text};
#ifdef GRANFD_HAVE_MPI
  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(m_size), offsets(m_size);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<char> all;
  if (m_rank == 0) {
    int total = 0;
    for (std::size_t k = 0; k < m_size; ++k) offsets[k] = total, total += lengths[k];
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  if (m_rank != 0) return {};
  std::vector<std::string> out;
  for (std::size_t k = 0; k < m_size; ++k)
    out.emplace_back(all.data() + offsets[k], static_cast<std::size_t>(lengths[k]));
  return out;
#else
  return {text};
#endif
}

void Cluster::barrier() const {
#ifdef GRANFD_HAVE_MPI
  if (distributed()) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

std::string Cluster::broadcast(const std::string& text) const {
  if (!distributed()) return text;
#ifdef GRANFD_HAVE_MPI
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string out = m_rank == 0 ? text : std::string(static_cast<std::size_t>(length), '\0');
  MPI_Bcast(out.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
#else
  return text;
#endif
}

void Cluster::abort([[maybe_unused]] int code) const {
#ifdef GRANFD_HAVE_MPI
  if (m_initialised && distributed()) MPI_Abort(MPI_COMM_WORLD, code);
#endif
}

#ifdef GRANFD_HAVE_MPI
struct SharedCounter::Window {
  MPI_Win win = MPI_WIN_NULL;
  long* count = nullptr;  // on rank 0
};
#else
struct SharedCounter::Window {};
#endif

SharedCounter::SharedCounter([[maybe_unused]] const Cluster& world, std::size_t start) : m_local(start) {
#ifdef GRANFD_HAVE_MPI
  if (!world.distributed()) return;
  m_window = new Window;
  const MPI_Aint bytes = world.rank() == 0 ? static_cast<MPI_Aint>(sizeof(long)) : 0;
  MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &m_window->count, &m_window->win);
  if (world.rank() == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, m_window->win);
    *m_window->count = static_cast<long>(start);
    MPI_Win_unlock(0, m_window->win);
  }
  MPI_Barrier(MPI_COMM_WORLD);  // the count is set before anyone draws
  MPI_Win_lock_all(0, m_window->win);
#endif
}

SharedCounter::~SharedCounter() {
#ifdef GRANFD_HAVE_MPI
  if (m_window == nullptr) return;
  MPI_Win_unlock_all(m_window->win);
  MPI_Win_free(&m_window->win);
  delete m_window;
#endif
}

std::size_t SharedCounter::take(std::size_t n) {
#ifdef GRANFD_HAVE_MPI
  if (m_window != nullptr) {
    const long add = static_cast<long>(n);
    long before = 0;
    MPI_Fetch_and_op(&add, &before, MPI_LONG, 0, 0, MPI_SUM, m_window->win);
    MPI_Win_flush(0, m_window->win);
    return static_cast<std::size_t>(before);
  }
#endif
  const std::size_t before = m_local;
  m_local += n;
  return before;
}

}  // namespace granfd::cli
