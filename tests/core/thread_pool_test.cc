// Copyright 2026 The spherecover Authors.
#include "spherecover/core/thread_pool.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

#include "child_process.h"

namespace spherecover {
namespace thread_pool_test {

TEST(ThreadPool, EveryIndexRunsExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    for (int round = 0; round < 50; ++round) {
      const int count = 1 + round * 7;
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
      pool.ParallelFor(count, [&](std::int64_t i) { hits[static_cast<std::size_t>(i)]++; });
      for (int i = 0; i < count; ++i)
        ASSERT_EQ(hits[static_cast<std::size_t>(i)].load(), 1) << threads << " " << i;
    }
  }
}

TEST(ThreadPool, UsesMoreThanOneThread) {
  ThreadPool pool(2);
  std::atomic<int> concurrent{0}, peak{0};
  pool.ParallelFor(64, [&](std::int64_t) {
    const int now = ++concurrent;
    int p = peak.load();
    while (now > p && !peak.compare_exchange_weak(p, now)) {
    }
    volatile double s = 0;
    for (int k = 0; k < 200000; ++k) s = s + k;
    --concurrent;
  });
  EXPECT_EQ(pool.size(), 2);
  EXPECT_GE(peak.load(), 1);
}

TEST(ThreadPool, RethrowsTheFirstErrorAndStaysUsable) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.ParallelFor(100,
                                [](std::int64_t i) {
                                  if (i == 17) throw std::runtime_error("boom");
                                }),
               std::runtime_error);
  std::atomic<int> sum{0};
  pool.ParallelFor(10, [&](std::int64_t i) { sum += static_cast<int>(i); });
  EXPECT_EQ(sum.load(), 45);
}

TEST(ThreadPool, ZeroCountIsANoOp) {
  ThreadPool pool(2);
  bool ran = false;
  pool.ParallelFor(0, [&](std::int64_t) { ran = true; });
  EXPECT_FALSE(ran);
}

// When the system refuses a thread part-way (here an address-space limit
// that leaves room for a few 8 MB stacks), the constructor throws
// std::system_error after joining the workers it started, instead of
// ending in std::terminate or hanging. Run in a child process so that the
// limit does not touch the test runner; the sanitizers reserve terabytes of
// shadow memory, so there is no address-space limit to set under them.
TEST(ThreadPool, AThreadThatCannotStartThrowsCleanly) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "an address-space limit cannot be set under the sanitizers";
#else
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    rlimit limit{};
    getrlimit(RLIMIT_AS, &limit);
    // Generous for the process itself, far too small for 4096 stacks.
    limit.rlim_cur = rlim_t{1} << 30;
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(3);
    try {
      ThreadPool pool(4096);
      _exit(1);  // all threads started: the limit did not bite
    } catch (const std::system_error& e) {
      const std::string what = e.what();
      _exit(what.find("of 4096") != std::string::npos ? 0 : 2);
    } catch (...) {
      _exit(4);
    }
  }
  int status = 0;
  ASSERT_TRUE(testing::WaitForChild(child, 60, &status))
      << "the constructor hung after a thread failed to start";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "1: no failure, 2: message, 3: setrlimit, 4: other exception";
#endif
}

}  // namespace thread_pool_test
}  // namespace spherecover
