// Copyright 2026 The spherecover Authors.
// WriteFileAtomically (core/atomic_file.h): the file holds the old or the
// whole new text, never part of one, and no temporary file is left behind.
#include "spherecover/core/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "child_process.h"
#include "file_util.h"

namespace spherecover {
namespace atomic_file_test {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) { return testing::Slurp(p.string()); }

// A fresh directory per test, so leftover temporaries can be counted.
fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) /
                     ("spherecover_atomic_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::size_t Entries(const fs::path& d) {
  std::size_t k = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++k;
  return k;
}

TEST(AtomicFile, WritesReplacesAndRefuses) {
  const fs::path d = FreshDir("basic");
  const std::string p = (d / "out.json").string();
  EXPECT_EQ(WriteFileAtomically(p, "first", /*replace=*/false), AtomicWriteResult::kWritten);
  EXPECT_EQ(Read(p), "first");
  // Without replace an existing file stays as it was.
  EXPECT_EQ(WriteFileAtomically(p, "second", /*replace=*/false), AtomicWriteResult::kExists);
  EXPECT_EQ(Read(p), "first");
  EXPECT_EQ(WriteFileAtomically(p, "third", /*replace=*/true), AtomicWriteResult::kWritten);
  EXPECT_EQ(Read(p), "third");
  EXPECT_EQ(WriteFileAtomically(p, "", /*replace=*/true), AtomicWriteResult::kWritten);
  EXPECT_EQ(Read(p), "");
  EXPECT_EQ(Entries(d), 1u) << "a temporary file was left behind";
  fs::remove_all(d);
}

TEST(AtomicFile, FailuresThrowWithErrnoAndLeaveNothing) {
  const fs::path d = FreshDir("fail");
  try {
    WriteFileAtomically((d / "missing" / "out.json").string(), "x", true);
    ADD_FAILURE() << "no error for a missing directory";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENOENT) << e.what();
  }
  // A directory cannot be replaced by a file.
  fs::create_directories(d / "sub");
  EXPECT_THROW(WriteFileAtomically((d / "sub").string(), "x", true), std::system_error);
  EXPECT_EQ(Entries(d), 1u);  // just "sub"
  fs::remove_all(d);
}

TEST(AtomicFile, StaleTemporariesOfDeadWritersAreRemoved) {
  const fs::path d = FreshDir("stale");
  // pid 999999999 does not exist (above any pid_max).
  const fs::path stale = d / ".out.json.tmp.999999999.abc";
  std::ofstream(stale) << "partial";
  // One of a live process (this one) is left alone.
  const fs::path live = d / (".out.json.tmp." + std::to_string(getpid()) + ".def");
  std::ofstream(live) << "in progress";
  WriteFileAtomically((d / "out.json").string(), "done", true);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  fs::remove_all(d);
}

// Many writers at once: the file always ends up as one writer's whole text.
TEST(AtomicFile, ConcurrentWritersNeverInterleave) {
  const fs::path d = FreshDir("race");
  const std::string p = (d / "out.txt").string();
  std::vector<std::string> texts;
  for (int t = 0; t < 8; ++t) texts.push_back(std::string(200000 + t, static_cast<char>('a' + t)));
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) WriteFileAtomically(p, texts[static_cast<std::size_t>(t)], true);
    });
  }
  for (auto& th : threads) th.join();
  const std::string got = Read(p);
  bool whole = false;
  for (const auto& t : texts) whole = whole || got == t;
  EXPECT_TRUE(whole) << "the file holds " << got.size() << " bytes that are no writer's text";
  EXPECT_EQ(Entries(d), 1u);
  fs::remove_all(d);
}

// The entries of d whose name marks a temporary file of WriteFileAtomically.
int Temporaries(const fs::path& d) {
  int k = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    k += e.path().filename().string().find(".tmp.") != std::string::npos;
  }
  return k;
}

// Waits for the child; the signal that ended it, or -1 (after killing it)
// when it is still running after a minute.
int SignalOfChild(pid_t child) {
  int status = 0;
  if (!testing::WaitForChild(child, 60, &status)) return -1;
  return WIFSIGNALED(status) ? WTERMSIG(status) : 0;
}

// A signal that ends the process mid-write removes the temporary file and
// still ends the process by that signal. Deterministic: a file-size limit
// below the text's size makes the write itself raise SIGXFSZ.
TEST(AtomicFile, ASignalDuringTheWriteRemovesTheTemporaryFile) {
  const fs::path d = FreshDir("sigxfsz");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    rlimit limit{};
    limit.rlim_cur = limit.rlim_max = rlim_t{1} << 20;
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(3);
    try {
      WriteFileAtomically((d / "out.json").string(), std::string(4 << 20, 'x'), true);
    } catch (...) {
      _exit(2);  // the write failed without the signal ending the process
    }
    _exit(1);
  }
  EXPECT_EQ(SignalOfChild(child), SIGXFSZ);
  EXPECT_EQ(Entries(d), 0u) << "a temporary file was left behind";
  fs::remove_all(d);
}

// SIGTERM sent while a temporary file exists (a child rewrites a 16 MiB file
// in a loop): the child dies of SIGTERM and leaves no temporary file.
TEST(AtomicFile, SigtermDuringAWriteLeavesNoTemporaryFile) {
  const fs::path d = FreshDir("sigterm");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string text(16 << 20, 'y');
    for (;;) WriteFileAtomically((d / "out.json").string(), text, true);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (Temporaries(d) == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  kill(child, SIGTERM);
  EXPECT_EQ(SignalOfChild(child), SIGTERM);
  EXPECT_EQ(Temporaries(d), 0) << "a temporary file was left behind";
  fs::remove_all(d);
}

}  // namespace atomic_file_test
}  // namespace spherecover
