// Copyright 2026 The spherecover Authors.
// Wall-clock seconds for the reports and budgets of long computations
// (private): one steady clock, so that every `seconds` field measures alike.
#ifndef SPHERECOVER_CORE_CLOCK_INTERNAL_H_
#define SPHERECOVER_CORE_CLOCK_INTERNAL_H_

#include <chrono>

namespace spherecover::internal {

// Seconds elapsed on the steady clock since `start`.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace spherecover::internal

#endif  // SPHERECOVER_CORE_CLOCK_INTERNAL_H_
