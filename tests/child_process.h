// Copyright 2026 The spherecover Authors.
// Waiting for a forked child with a deadline, shared by the tests that run
// a failure (a signal, a resource limit) in a child process so that it
// cannot touch the test runner.
#ifndef SPHERECOVER_TESTS_CHILD_PROCESS_H_
#define SPHERECOVER_TESTS_CHILD_PROCESS_H_

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

namespace spherecover::testing {

/// Waits for `child` and stores its wait status in *status; returns false
/// (after killing it with SIGKILL and reaping it) if it is still running
/// after `seconds`, which is how a hang shows.
inline bool WaitForChild(pid_t child, double seconds, int* status) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (waitpid(child, status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(child, SIGKILL);
      waitpid(child, status, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace spherecover::testing

#endif  // SPHERECOVER_TESTS_CHILD_PROCESS_H_
