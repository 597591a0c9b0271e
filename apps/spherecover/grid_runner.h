// Copyright 2026 The spherecover Authors.
// Where the rows of a grid (`table`, `study`) are computed: the threads of
// this process, or the ranks of an MPI job (the `spherecover-mpi` program).
// Private to apps/.
//
// A grid is a list of tasks, each described by a string (for example a JSON
// object holding the dimension and the ratio), and a deterministic function
// from a task to its result (a string too, usually a JSON row). Strings make
// the MPI transport trivial and keep MPI out of every other file: the
// commands do not know where a task ran. Because a result depends only on
// its task and on options parsed identically on every rank, a distributed
// run gives the same rows as a single process (the `seconds` fields
// aside).
#ifndef SPHERECOVER_APPS_GRID_RUNNER_H_
#define SPHERECOVER_APPS_GRID_RUNNER_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace spherecover::app {

class GridRunner {
 public:
  using Compute = std::function<std::string(const std::string& task)>;
  using OnResult = std::function<void(std::size_t index, const std::string& result)>;

  virtual ~GridRunner() = default;

  // True on the process that owns the output: the only one that reads and
  // writes files and prints the report (always true for a local runner;
  // rank 0 under MPI). Commands must read a resume file and build the task
  // list only on the root, and return quietly elsewhere after Run.
  virtual bool is_root() const = 0;
  // The number of tasks that can run at once (threads, or ranks x threads).
  virtual int parallelism() const = 0;
  // For progress messages: "2 threads", "4 MPI ranks".
  virtual std::string Describe() const = 0;

  // Runs compute(tasks[i]) for every i, somewhere, and calls on_result(i,
  // result) on the root for each, one call at a time (never concurrently),
  // as results arrive, in no particular order; a command checkpoints its
  // output from on_result. `tasks` is read on the root only (other ranks may
  // pass an empty list) and compute is called on any rank, concurrently
  // from several threads, so it must be reentrant. If a compute call
  // throws, the remaining tasks still finish and are delivered, and then
  // Run throws (on the root) a std::runtime_error naming the task and the
  // message; other ranks return normally.
  virtual void Run(const std::vector<std::string>& tasks, const Compute& compute,
                   const OnResult& on_result) = 0;
};

// The runner of this process. `threads` <= 0 means the hardware's cores.
// In the `spherecover` program this is a thread pool; `spherecover-mpi`
// installs an MPI runner before the commands run (SetGridRunnerFactory).
std::unique_ptr<GridRunner> MakeGridRunner(int threads);

// A thread-pool runner, whatever the factory (used by the MPI runner for
// the threads inside a rank, and by tests).
std::unique_ptr<GridRunner> MakeLocalGridRunner(int threads);

using GridRunnerFactory = std::function<std::unique_ptr<GridRunner>(int threads)>;
void SetGridRunnerFactory(GridRunnerFactory factory);

}  // namespace spherecover::app

#endif  // SPHERECOVER_APPS_GRID_RUNNER_H_
