// Copyright 2026 The spherecover Authors.
// The examples beyond two dimensions (apps/examples/), run with their
// defaults (a Monte Carlo of at least 200 random admissible g each): the
// boundary deviation never exceeds the bound R* of (8), no boundary is a
// violation, no horizon whose Sec. III-C check passed has a collision, and
// the given Lipschitz constant agrees with a sampled check. A controller
// told a mu smaller than the true |g| must report violations, so that these
// checks can fail.
#include <gtest/gtest.h>

#include "apps/cli_run.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

using Result = spherecover::testing::CliRun;

// stdout only, or with stderr merged in.
Result RunExample(const std::string& binary, const std::string& args, bool merge = false) {
  return spherecover::testing::RunProgram(
      binary, args, merge ? spherecover::testing::Stderr::kMerged : spherecover::testing::Stderr::kDiscarded);
}

#if defined(SPHERECOVER_EXAMPLE_UNICYCLE) && defined(SPHERECOVER_EXAMPLE_DOUBLE_INTEGRATOR)
const char* kUnicycle = SPHERECOVER_EXAMPLE_UNICYCLE;
const char* kDoubleIntegrator = SPHERECOVER_EXAMPLE_DOUBLE_INTEGRATOR;
#else
const char* kUnicycle = "";
const char* kDoubleIntegrator = "";
#endif

#define SKIP_WITHOUT_EXAMPLES() \
  if (std::string(kUnicycle).empty()) GTEST_SKIP() << "examples not built"

// The claims every example makes about its default Monte Carlo.
void ExpectDefaultsHold(const nlohmann::json& j, int dim, const std::string& lattice) {
  const std::string seeds = j["seeds"].dump();
  EXPECT_GE(j["runs"].get<int>(), 200) << seeds;
  EXPECT_EQ(j["dim"], dim);
  EXPECT_EQ(j["lattice"], lattice);
  EXPECT_EQ(j["horizons_total"].get<int>(),
            j["runs"].get<int>() * j["horizons_per_run"].get<int>());
  EXPECT_EQ(j["incomplete_runs"], 0);
  // N moderate: tens to a few hundred plans per horizon.
  EXPECT_GE(j["n_centers"].get<int>(), 10);
  EXPECT_LE(j["n_centers"].get<int>(), 500);
  // The bound holds on every boundary of every run.
  EXPECT_EQ(j["violations"], 0) << seeds;
  EXPECT_GT(j["max_boundary_deviation"].get<double>(), 0.0);
  EXPECT_LE(j["max_boundary_deviation"].get<double>(), j["bound"].get<double>()) << seeds;
  EXPECT_TRUE(j["deviation_within_bound"].get<bool>());
  EXPECT_FALSE(j["perturbation_bound_exceeded"].get<bool>());
  EXPECT_LE(j["max_perturbation"].get<double>(), j["mu"].get<double>());
  // Sec. III-C: a horizon whose tube passed the check has no collision.
  EXPECT_EQ(j["collisions_in_feasible_horizons"], 0) << seeds;
  EXPECT_EQ(j["horizons_checked"], j["horizons_total"]);
  if (j["infeasible_horizons"].get<int>() == 0) {
    EXPECT_EQ(j["collisions"], 0);
    EXPECT_GT(j["min_feasibility_margin"].get<double>(), 0.0);
  }
  // Open-loop OCP: L of f in x uniformly in u, given with its derivation,
  // confirmed by the sampled estimate (a lower bound on the supremum,
  // within 1% of the exact value).
  EXPECT_EQ(j["L_kind"], "given");
  EXPECT_EQ(j["L_check"]["kind"], "estimated");
  EXPECT_LE(j["L_check"]["value"].get<double>(), j["L"].get<double>() * (1 + 1e-9));
  EXPECT_GE(j["L_check"]["value"].get<double>(), 0.99 * j["L"].get<double>());
  EXPECT_TRUE(j["L_check"]["agrees"].get<bool>());
  // Compute time is reported against delta (whether it fits is measured,
  // not asserted: it depends on the machine).
  EXPECT_GT(j["compute_seconds_per_horizon"]["mean"].get<double>(), 0.0);
  EXPECT_GE(j["compute_seconds_per_horizon"]["max"].get<double>(),
            j["compute_seconds_per_horizon"]["mean"].get<double>());
  EXPECT_TRUE(j["fits_in_delta"].is_boolean());
  EXPECT_EQ(j["fits_in_delta"].get<bool>(),
            j["compute_seconds_per_horizon"]["max"].get<double>() <= j["delta"].get<double>());
}

TEST(ExamplesCli, UnicycleMonteCarloStaysWithinItsBound) {
  SKIP_WITHOUT_EXAMPLES();
  const Result r = RunExample(kUnicycle, "--json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ExpectDefaultsHold(j, 3, "A3*");
  // L = v_max exactly (|df/dx|_2 = |v|).
  EXPECT_EQ(j["L"].get<double>(), j["v_max"].get<double>());
  EXPECT_EQ(j["position_dim"], 2);
}

TEST(ExamplesCli, DoubleIntegratorMonteCarloStaysWithinItsBound) {
  SKIP_WITHOUT_EXAMPLES();
  const Result r = RunExample(kDoubleIntegrator, "--json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ExpectDefaultsHold(j, 6, "best");
  EXPECT_EQ(j["position_dim"], 3);
  // The saturated PD closed loop: L = sigma_max([0 1; -k1 -k2]), here from
  // the closed form sigma^2 = (s + sqrt(s^2 - 4 k1^2)) / 2, s = 1 + k1^2 +
  // k2^2 (M'M has trace s and determinant k1^2).
  ASSERT_TRUE(j.contains("feedback")) << "the default policy is the PD feedback";
  const double k1 = j["feedback"]["k1"].get<double>(), k2 = j["feedback"]["k2"].get<double>();
  const double s = 1 + k1 * k1 + k2 * k2;
  EXPECT_NEAR(j["L"].get<double>(), std::sqrt((s + std::sqrt(s * s - 4 * k1 * k1)) / 2), 1e-12);
  // Every plan of every horizon was computed: N of the steady mouth per
  // horizon after the first (whose mouth R1 < eps is one ball).
  EXPECT_EQ(j["n_centers_first"], 1);
  EXPECT_EQ(j["plans_total"].get<int>(),
            j["runs"].get<int>() *
                (1 + (j["horizons_per_run"].get<int>() - 1) * j["n_centers"].get<int>()));
}

// The controller is told mu, the true g is ten times larger: the deviation
// leaves the tube mouth and each such boundary must be reported.
TEST(ExamplesCli, ATooSmallMuIsReportedAsViolations) {
  SKIP_WITHOUT_EXAMPLES();
  for (const char* binary : {kUnicycle, kDoubleIntegrator}) {
    const Result told = RunExample(binary, "--json --runs 1 --horizons 1");
    ASSERT_EQ(told.code, 0) << binary << ": " << told.out;
    const double mu = nlohmann::json::parse(told.out)["mu"].get<double>();
    const Result r =
        RunExample(binary, "--json --runs 4 --horizons 10 --true-mu " + std::to_string(10 * mu));
    EXPECT_EQ(r.code, 1) << binary << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["violations"].get<int>(), 0) << binary;
    EXPECT_FALSE(j["deviation_within_bound"].get<bool>()) << binary;
    // A violation leaves its tube mouth (after one, the controller re-plans
    // from the measured state, so the next mouth is the smaller R1).
    EXPECT_GT(j["max_deviation_ratio"].get<double>(), 1.0) << binary;
    EXPECT_TRUE(j["perturbation_bound_exceeded"].get<bool>()) << binary;
  }
}

TEST(ExamplesCli, BadFlagsAreUsageErrors) {
  SKIP_WITHOUT_EXAMPLES();
  for (const char* binary : {kUnicycle, kDoubleIntegrator}) {
    for (const char* args : {"--runs 0", "--horizons -1", "--mu -1", "--no-such-flag"}) {
      const Result r = RunExample(binary, args, true);
      EXPECT_EQ(r.code, 2) << binary << " " << args << ": " << r.out;
    }
  }
  const Result r = RunExample(kDoubleIntegrator, "--lattice A3*", true);
  EXPECT_EQ(r.code, 2) << r.out;  // a 3-D lattice for a 6-D mouth
}

}  // namespace
