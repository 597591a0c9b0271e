// Copyright 2026 The spherecover Authors.
//
// spherecover-mpi: the grid subcommands of spherecover (`table`, `study`)
// with their rows spread over the ranks of an MPI job:
//
//   mpirun -np 64 spherecover-mpi table --dims 1-24 --out data/tables
//
// Every rank parses the same command line (so every rank validates it and
// computes rows with the same options); rank 0 alone reads the resume file,
// builds the task list, writes the output and prints the report
// (grid_runner.h). The rows are the ones `spherecover` computes: a row
// depends only on its task and the options, never on where it ran.
//
// Errors: a usage error is found by every rank alike, so each returns the
// same exit code and only rank 0 prints it. An error that only rank 0 can
// see (an unreadable resume file, a failed row) would leave the other ranks
// waiting for tasks, so rank 0 then calls MPI_Abort with the exit code.
#include <mpi.h>

#include <iostream>
#include <string>

#include "commands.h"
#include "grid_runner.h"
#include "mpi_grid_runner.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"

namespace {

// Set when a command creates its grid runner, which it does after validating
// its flags: an error before that is found by every rank alike.
bool g_runner_created = false;

int RunCommands(int argc, char** argv, int rank) {
  using namespace spherecover;
  CLI::App app{"spherecover-mpi: the grid commands of spherecover over MPI ranks"};
  app.set_version_flag("--version", std::string("spherecover-mpi ") + Version());
  app.require_subcommand(1);
  // Help shows every option's default: the value its variable holds when
  // the option is added (subcommands inherit this from the app).
  app.option_defaults()->always_capture_default();
  std::vector<std::pair<CLI::App*, app::Runner>> runners;
  app::RegisterTableCommands(app, &runners);
  app::RegisterStudyCommands(app, &runners);
  // A required option has no default to show (its variable's initial value
  // is never used).
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* o : sub->get_options()) {
      if (o->get_required()) o->default_str("");
    }
  }
  std::ostream null_stream(nullptr);  // other ranks stay quiet
  std::ostream& err = rank == 0 ? std::cerr : null_stream;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return rank == 0 ? app.exit(e) : 0;
  } catch (const CLI::CallForVersion& e) {
    return rank == 0 ? app.exit(e) : 0;
  } catch (const CLI::ParseError& e) {
    err << "spherecover-mpi: " << e.what() << "\n";
    return app::kExitUsage;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return rank == 0 ? app::FlushStandardOutput(run()) : run();
  } catch (const InvalidArgumentError& e) {
    err << "spherecover-mpi: " << e.what() << "\n";
    return app::kExitUsage;
  } catch (const DataFileError& e) {
    err << "spherecover-mpi: " << e.what() << "\n";
    return app::kExitData;
  } catch (const std::exception& e) {
    err << "spherecover-mpi: error: " << e.what() << "\n";
    return app::kExitFailure;
  }
  return app::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::cerr << "spherecover-mpi: the MPI library does not support MPI_THREAD_FUNNELED\n";
    MPI_Abort(MPI_COMM_WORLD, spherecover::app::kExitFailure);
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  spherecover::app::SetGridRunnerFactory([](int threads) {
    g_runner_created = true;
    return spherecover::app::MakeMpiGridRunner(threads);
  });
  const int code = RunCommands(argc, argv, rank);
  // A usage error found while validating is found by every rank, and they
  // all return it; one found later on rank 0 alone must stop the others.
  if (code != 0 && rank == 0 && size > 1 && g_runner_created) MPI_Abort(MPI_COMM_WORLD, code);
  MPI_Finalize();
  return code;
}
