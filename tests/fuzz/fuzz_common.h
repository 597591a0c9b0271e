// Copyright 2026 The spherecover Authors.
// Shared by the libFuzzer targets in tests/fuzz (tools/run.sh fuzz).
//
// A parser may reject its input only with one of the library's documented
// exceptions (spherecover/core/error.h): DataFileError for a bad file,
// InvalidArgumentError for a value outside a contract. RunParser returns
// normally for those. Any other exception is a failure: it is printed and the
// process aborts, so libFuzzer records the input as a crash artifact.
// Crashes, sanitizer reports, leaks, timeouts and out-of-memory are caught by
// libFuzzer and the sanitizers themselves.
#ifndef SPHERECOVER_TESTS_FUZZ_FUZZ_COMMON_H_
#define SPHERECOVER_TESTS_FUZZ_FUZZ_COMMON_H_

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "spherecover/core/error.h"

namespace spherecover::fuzz {

[[noreturn]] inline void Fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz target failure: %s: %s\n", what, detail.c_str());
  std::abort();
}

// Runs body(); returns true if it completed, false on a documented rejection.
template <typename Body>
bool RunParser(const char* stage, Body&& body) {
  try {
    body();
    return true;
  } catch (const DataFileError&) {
    return false;
  } catch (const InvalidArgumentError&) {
    return false;
  } catch (const std::exception& e) {
    Fail(stage, std::string("undocumented exception: ") + e.what());
  } catch (...) {
    Fail(stage, "undocumented non-std exception");
  }
}

// What a written file must satisfy: it is read back without any exception.
template <typename Body>
void MustReadBack(const char* stage, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    Fail(stage, std::string("the library rejected its own output: ") + e.what());
  }
}

}  // namespace spherecover::fuzz

#endif  // SPHERECOVER_TESTS_FUZZ_FUZZ_COMMON_H_
