#include "cluster.hpp"

#include <cstdlib>

#include "granfd/formats/error.hpp"

#ifdef GRANFD_HAVE_MPI
#include <mpi.h>
#endif

namespace granfd::cli {

namespace {
const Cluster* the_world = nullptr;

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}
}  // namespace

bool Cluster::built_with_mpi() {
#ifdef GRANFD_HAVE_MPI
  return true;
#else
  return false;
#endif
}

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
  if (launched_by_mpi() && std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr &&
      std::string(std::getenv("OMPI_COMM_WORLD_SIZE")) != "1")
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

}  // namespace granfd::cli
