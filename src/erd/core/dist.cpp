#include "erd/core/dist.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include "erd/core/error.h"

#ifdef ERD_HAVE_MPI
#include <mpi.h>
#endif

namespace erd::dist {
namespace {

double g_allreduce_seconds = 0.0;
int g_rank = 0;
int g_size = 1;

#ifdef ERD_HAVE_MPI
void finalize() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

// MPI counts are int: long buffers go in chunks.
template <typename T>
void allreduce_chunks(std::span<T> values, MPI_Datatype type) {
  constexpr std::size_t kChunk = std::numeric_limits<int>::max() / 2;
  for (std::size_t off = 0; off < values.size(); off += kChunk) {
    const auto n = static_cast<int>(std::min(kChunk, values.size() - off));
    const int rc =
        MPI_Allreduce(MPI_IN_PLACE, values.data() + off, n, type, MPI_SUM, MPI_COMM_WORLD);
    ERD_CHECK(rc == MPI_SUCCESS, ErrorKind::kIo, "MPI_Allreduce failed with code ", rc);
  }
}
#endif

template <typename T>
void timed_sum(std::span<T> values) {
  if (g_size == 1) return;
  const auto start = std::chrono::steady_clock::now();
#ifdef ERD_HAVE_MPI
  allreduce_chunks(values, std::is_same_v<T, float> ? MPI_FLOAT : MPI_DOUBLE);
#else
  (void)values;  // a world of one never gets here
#endif
  g_allreduce_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

bool built_with_mpi() {
#ifdef ERD_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void init(int* argc, char*** argv) {
#ifdef ERD_HAVE_MPI
  // Only a process started by a launcher joins MPI: a plain `erd` run stays a world of one
  // without MPI_Init (Open MPI's singleton start forks a daemon and takes ~0.1 s).
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                        std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_SIZE") != nullptr;
  if (!launched) return;
  int started = 0;
  MPI_Initialized(&started);
  if (!started) {
    MPI_Init(argc, argv);
    std::atexit(finalize);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
#else
  (void)argc;
  (void)argv;
#endif
}

int rank() { return g_rank; }
int size() { return g_size; }

void allreduce_sum(std::span<float> values) { timed_sum(values); }
void allreduce_sum(std::span<double> values) { timed_sum(values); }
double allreduce_seconds() { return g_allreduce_seconds; }

}  // namespace erd::dist
