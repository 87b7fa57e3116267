#pragma once
/// \file Parallel.hpp
/// The processes of a run (MPI_COMM_WORLD). dlmfd runs as one process, or as N processes under
/// `mpirun -n N build/dlmfd run SCENE` (issue 18, first stage): every process holds the whole
/// scene and advances it identically; a distributed backend (fluid.velocity_solver = "petsc",
/// fluid/PetscVelocityBlock.hpp) shares its linear algebra among them and hands every process
/// the same result, and only the root process (rank 0) writes files and messages.
///
/// MPI is started only where it is needed: under an MPI launcher (initialize() at start-up), or
/// by the first distributed backend of a single process (ensure_mpi(): a singleton MPI, about
/// 0.5 s of start-up that a run without one does not pay). It is finalised at exit.

namespace dlm::core::parallel {

/// Starts MPI if an MPI launcher started this process (mpirun's environment); else nothing.
/// Call once, first thing in main.
void initialize(int* argc, char*** argv);
/// Starts MPI now if it is not running (a single process: a singleton group of one).
void ensure_mpi();
/// This process's rank and the number of processes (0 and 1 without MPI).
int rank();
int size();
inline bool is_root() {
  return rank() == 0;
}
/// True on every process if `flag` is true on any (a collective call with several processes).
bool any_process(bool flag);
/// Ends every process of the run with exit code `code` (MPI_Abort) when there are several, so
/// that a failure on one process (an I/O error on the root) cannot leave the others waiting in a
/// collective call; returns (doing nothing) for a single process.
void abort_others(int code);

}  // namespace dlm::core::parallel
