// File: core/dist.h
//
// Data-parallel processes over MPI (Open MPI from Debian; `mpirun -np N erd train ...`), and
// the same calls as a single process when erd is built without MPI or not started by
// mpirun. The training loop sums its flat gradient buffer with one allreduce per step; the
// evaluation sums per-window errors. Rank 0 alone writes files and prints.
//
//   dist::init(&argc, &argv);               // in main, before anything else
//   dist::allreduce_sum(grads);             // every rank gets the sum
//   if (dist::rank() == 0) save(...);
#pragma once

#include <span>

namespace erd::dist {

bool built_with_mpi();
// Joins MPI when built with it and started by a launcher (mpirun sets OMPI_COMM_WORLD_SIZE,
// PMIx launchers PMIX_RANK); otherwise the process is a world of one. Idempotent; MPI is
// finalized at exit.
void init(int* argc, char*** argv);
int rank();  // 0 without MPI
int size();  // 1 without MPI

// In-place element-wise sum over all ranks; a no-op for one rank.
void allreduce_sum(std::span<float> values);
void allreduce_sum(std::span<double> values);
// Seconds spent inside allreduce_sum since the start (for the per-step measurement).
double allreduce_seconds();

}  // namespace erd::dist
