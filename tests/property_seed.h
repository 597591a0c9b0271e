// Copyright 2026 The spherecover Authors.
// The seed of the property tests (docs/reliability.md).
//
// Every property test draws its random cases from one base seed, which is
// fixed (so that a run is reproducible) and printed (so that a failure can
// be replayed). Set SPHERECOVER_PROPERTY_SEED=<unsigned integer> to run the
// same tests on other cases; a value that is not an unsigned integer is
// ignored with a warning and the default is used.
#ifndef SPHERECOVER_TESTS_PROPERTY_SEED_H_
#define SPHERECOVER_TESTS_PROPERTY_SEED_H_

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace spherecover::testing_support {

inline constexpr std::uint64_t kDefaultPropertySeed = 20261214;

// The base seed, printed once per call with the test's name.
inline std::uint64_t PropertySeed(const char* test_name) {
  std::uint64_t seed = kDefaultPropertySeed;
  const char* env = std::getenv("SPHERECOVER_PROPERTY_SEED");
  if (env != nullptr && *env != '\0') {
    const std::string s(env);
    if (s.find_first_not_of("0123456789") == std::string::npos && s.size() <= 19) {
      seed = std::strtoull(env, nullptr, 10);
    } else {
      std::printf("[property] ignoring SPHERECOVER_PROPERTY_SEED='%s' (not an unsigned integer)\n",
                  env);
    }
  }
  std::printf("[property] %s: seed %llu (set SPHERECOVER_PROPERTY_SEED to change)\n", test_name,
              static_cast<unsigned long long>(seed));
  std::fflush(stdout);
  return seed;
}

// A well-mixed sub-seed for case `i` of a test (splitmix64), so that cases
// are independent of each other and of the order they run in.
inline std::uint64_t SubSeed(std::uint64_t base, std::uint64_t i) {
  std::uint64_t z = base + 0x9e3779b97f4a7c15ULL * (i + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace spherecover::testing_support

#endif  // SPHERECOVER_TESTS_PROPERTY_SEED_H_
