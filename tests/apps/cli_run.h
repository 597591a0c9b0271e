// Copyright 2026 The spherecover Authors.
// Running a program of the project from a CLI test (tests/apps/*): one
// helper instead of a popen loop per test file.
#ifndef SPHERECOVER_TESTS_APPS_CLI_RUN_H_
#define SPHERECOVER_TESTS_APPS_CLI_RUN_H_

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "file_util.h"

namespace spherecover::testing {

/// What a run gave: the exit code (-1 if it did not exit normally, e.g. it
/// was killed by a signal), stdout and, unless merged or discarded, stderr.
struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

/// Where a run's stderr goes.
enum class Stderr {
  kSeparate,   ///< into CliRun::err
  kMerged,     ///< into CliRun::out, interleaved with stdout (2>&1)
  kDiscarded,  ///< nowhere (2>/dev/null)
};

/// Runs `binary args` through /bin/sh (so `args` may hold quotes and
/// redirections of the test's own making) and waits for it.
inline CliRun RunProgram(const std::string& binary, const std::string& args,
                         Stderr mode = Stderr::kSeparate) {
  static std::atomic<int> serial{0};
  std::string err_file;
  std::string cmd = binary + " " + args;
  switch (mode) {
    case Stderr::kSeparate:
      err_file = ::testing::TempDir() + "/spherecover_cli_stderr_" + std::to_string(getpid()) +
                 "_" + std::to_string(serial++) + ".txt";
      cmd += " 2>" + err_file;
      break;
    case Stderr::kMerged:
      cmd += " 2>&1";
      break;
    case Stderr::kDiscarded:
      cmd += " 2>/dev/null";
      break;
  }
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    ADD_FAILURE() << "popen failed for: " << cmd;
    return r;
  }
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (!err_file.empty()) {
    r.err = Slurp(err_file);
    std::remove(err_file.c_str());
  }
  return r;
}

/// The spherecover program of this build (SPHERECOVER_BINARY).
inline CliRun Spherecover(const std::string& args, Stderr mode = Stderr::kSeparate) {
  return RunProgram(SPHERECOVER_BINARY, args, mode);
}

}  // namespace spherecover::testing

#endif  // SPHERECOVER_TESTS_APPS_CLI_RUN_H_
