// Copyright 2026 The spherecover Authors.
// The MPI runner of spherecover-mpi (private to apps/; mpi_grid_runner.cc).
#ifndef SPHERECOVER_APPS_MPI_GRID_RUNNER_H_
#define SPHERECOVER_APPS_MPI_GRID_RUNNER_H_

#include <memory>

#include "grid_runner.h"

namespace spherecover::app {

// A runner over MPI_COMM_WORLD with `threads` compute threads per rank
// (<= 0 means 1: one rank per core is the MPI custom; --threads gives a
// hybrid run). MPI must have been initialised with at least
// MPI_THREAD_FUNNELED. Tasks should be short (well under Open MPI's eager
// limit, a few kB): the root's sends then never block.
std::unique_ptr<GridRunner> MakeMpiGridRunner(int threads);

}  // namespace spherecover::app

#endif  // SPHERECOVER_APPS_MPI_GRID_RUNNER_H_
