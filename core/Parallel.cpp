#include "core/Parallel.hpp"

#include <cstdlib>
#include <initializer_list>

#include <mpi.h>

namespace dlm::core::parallel {

namespace {

void finalize_at_exit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void start(int* argc, char*** argv) {
  int running = 0;
  MPI_Initialized(&running);
  if (running) return;
  int provided = 0;
  // OpenMP threads run inside a process, MPI is called from the main thread only.
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  std::atexit(finalize_at_exit);
}

/// True if an MPI launcher started this process (its environment says so).
bool launched_by_mpi() {
  // Open MPI's mpirun, and PMI/PMIx launchers (MPICH's Hydra, Slurm's srun).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

/// True once MPI runs (and until it is finalised).
bool mpi_running() {
  int running = 0, finalized = 0;
  MPI_Initialized(&running);
  MPI_Finalized(&finalized);
  return running && !finalized;
}

}  // namespace

void initialize(int* argc, char*** argv) {
  if (launched_by_mpi()) start(argc, argv);
}

void ensure_mpi() {
  start(nullptr, nullptr);
}

int rank() {
  if (!mpi_running()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  if (!mpi_running()) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

bool any_process(bool flag) {
  if (size() == 1) return flag;
  int local = flag ? 1 : 0, any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return any != 0;
}

void abort_others(int code) {
  if (size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

}  // namespace dlm::core::parallel
