// Copyright 2026 The spherecover Authors.
//
// The cost models that let every entry point refuse a request that would
// run for hours (issue 26, "Unbounded work"; README.md: a request whose
// estimate exceeds about an hour is refused at once):
// MinimalCoveringRadiusSeconds and FewerBallsSeconds (refine.h), the
// lattice covers' LatticeCoverSeconds (lib/src/cover/placement.cc),
// AdversarialSearchSeconds (covering_radius.h),
// MinimizeCoveringDensitySeconds (covering_optimization.h) and
// CertifyEmpiricalSeconds (certificate.h).
//
// Oracle: the measured time of the call itself. For a few small cases per
// operation, with the option that multiplies its work set to different
// values, the estimate must lie within a factor of 10 of the CPU time the
// call takes (CPU time, not wall time, so that other jobs on the machine do
// not count; every call is single-threaded). The models are fitted to
// Release builds: instrumented code runs up to 40 times slower, so the
// sanitizer and unoptimised builds skip the ratios (and run the rest). The
// whole file takes about 1.4 s in Release (commit 96556a2).
//
// Then each huge request of the issue is refused by the library within a
// second, with InvalidArgumentError naming the option and the estimate (the
// program's refusals, with its flags, are rows of tests/apps/bad_input_test.cc),
// and TryFewerBalls returns FewerBalls' refusal as data, checked against
// the covers it counts, built separately, and the text FewerBalls throws.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <functional>
#include <limits>
#include <memory>
#include <regex>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "cover/placement_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/fewest_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/covering_optimization.h"
#include "spherecover/lattice/covering_radius.h"

namespace spherecover {
namespace cost_model_test {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || \
    defined(SPHERECOVER_INSTRUMENTED) || !defined(NDEBUG)
constexpr bool kOptimisedBuild = false;
#else
constexpr bool kOptimisedBuild = true;
#endif

Ball UnitBall(int n, double radius = 1.0) {
  Ball b;
  b.center = Eigen::VectorXd::Zero(n);
  b.radius = radius;
  return b;
}

// CPU time of the process: the calls below run on one thread.
double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Case {
  std::string name;
  std::function<double()> estimate;
  std::function<void()> run;
};

// Runs every case, prints estimate, measured time and their ratio, and
// checks the ratio lies in [0.1, 10].
void CheckRatios(const std::vector<Case>& cases) {
  if (!kOptimisedBuild)
    GTEST_SKIP() << "the cost models are fitted to Release builds; instrumented code is slower";
  for (const Case& c : cases) {
    const double estimate = c.estimate();
    const double t0 = CpuSeconds();
    c.run();
    // A call shorter than the clock's resolution counts as 1 ms.
    const double measured = std::max(CpuSeconds() - t0, 1e-3);
    const double ratio = estimate / measured;
    std::printf("[cost model] %-52s estimate %8.4f s, measured %8.4f s, ratio %6.2f\n",
                c.name.c_str(), estimate, measured, ratio);
    EXPECT_GE(ratio, 0.1) << c.name;
    EXPECT_LE(ratio, 10.0) << c.name;
  }
}

RefineOptions Refine(int starts, int hops, int iterations = RefineOptions{}.max_iterations) {
  RefineOptions o;
  o.starts = starts;
  o.hops = hops;
  o.max_iterations = iterations;
  return o;
}

TEST(CostModel, MinimalCoveringRadiusIsWithinTenTimesOfItsTime) {
  std::vector<Case> cases;
  for (const auto& [dim, count, starts, hops, iterations] :
       std::vector<std::tuple<int, int, int, int, int>>{{2, 5, 8, 8, 300},
                                                        {2, 12, 4, 4, 300},
                                                        {2, 8, 4, 0, 30},
                                                        {3, 6, 6, 4, 300},
                                                        {3, 10, 2, 2, 300}}) {
    const RefineOptions o = Refine(starts, hops, iterations);
    cases.push_back({"refine n = " + std::to_string(dim) + ", N = " + std::to_string(count) +
                         ", starts " + std::to_string(starts) + ", hops " + std::to_string(hops) +
                         ", iterations " + std::to_string(iterations),
                     [=] { return MinimalCoveringRadiusSeconds(dim, count, o); },
                     [=] { MinimalCoveringRadius(dim, count, o); }});
  }
  CheckRatios(cases);
}

TEST(CostModel, FewerBallsIsWithinTenTimesOfItsTime) {
  std::vector<Case> cases;
  for (const auto& [dim, radius, starts, hops] : std::vector<std::tuple<int, double, int, int>>{
           {2, 1.6, 4, 8}, {2, 2.35, 4, 8}, {3, 0.9, 1, 0}, {3, 1.25, 4, 8}, {3, 1.5, 4, 8}}) {
    const Ball ball = UnitBall(dim, radius);
    const RefineOptions o = Refine(starts, hops);
    const Lattice& lattice = best_covering(dim);
    cases.push_back({"FewerBalls n = " + std::to_string(dim) +
                         ", R/eps = " + std::to_string(radius).substr(0, 4) + ", starts " +
                         std::to_string(starts) + ", hops " + std::to_string(hops),
                     [=, &lattice] { return FewerBallsSeconds(ball, 1.0, lattice, o); },
                     [=, &lattice] { FewerBalls(ball, 1.0, lattice, o); }});
  }
  CheckRatios(cases);
}

TEST(CostModel, LatticeCoverIsWithinTenTimesOfItsTime) {
  std::vector<Case> cases;
  using Placement = LatticeCoverOptions::Placement;
  for (const auto& [dim, radius, placement, starts] :
       std::vector<std::tuple<int, double, Placement, int>>{{2, 20.0, Placement::kOptimized, 24},
                                                            {3, 3.0, Placement::kOptimized, 24},
                                                            {4, 2.0, Placement::kOptimized, 4},
                                                            {4, 2.0, Placement::kOptimized, 0},
                                                            {3, 40.0, Placement::kCentered, 24},
                                                            {6, 4.0, Placement::kCentered, 24}}) {
    const Ball ball = UnitBall(dim, radius);
    const Lattice& lattice = best_covering(dim);
    LatticeCoverOptions o;
    o.placement = placement;
    o.optimization_starts = starts;
    // The cell geometry is cached per process: built here, outside the
    // measured call, as the model assumes.
    CountLatticeCover(UnitBall(dim, 0.5), 1.0, lattice);
    cases.push_back({"lattice cover n = " + std::to_string(dim) +
                         ", R/eps = " + std::to_string(radius).substr(0, 4) + ", " +
                         ToString(placement) + ", " + std::to_string(starts) + " starts",
                     [=, &lattice] { return LatticeCoverSeconds(ball, 1.0, lattice, o, true); },
                     [=, &lattice] { MakeLatticeCover(ball, 1.0, lattice, o); }});
  }
  CheckRatios(cases);
}

TEST(CostModel, AdversarialSearchIsWithinTenTimesOfItsTime) {
  std::vector<Case> cases;
  for (const auto& [name, starts] : std::vector<std::pair<std::string, std::int64_t>>{
           {"Z4", 400}, {"E8", 200}, {"A8^3", 100}, {"A13^2", 20}, {"Leech", 20}}) {
    const Lattice& lattice = Catalog::Default().Get(name);
    std::shared_ptr<const ClosestPointDecoder> decoder = MakeDecoder(lattice);
    AdversarialOptions o;
    o.random_starts = starts;
    cases.push_back({"adversarial search " + name + " (" + decoder->name() + "), " +
                         std::to_string(starts) + " starts",
                     [=, &lattice] { return AdversarialSearchSeconds(lattice, *decoder, o); },
                     [=, &lattice] { AdversarialCoveringSearch(lattice, *decoder, o); }});
  }
  CheckRatios(cases);
}

TEST(CostModel, MinimizeCoveringDensityIsWithinTenTimesOfItsTime) {
  std::vector<Case> cases;
  for (const auto& [name, starts, outer] : std::vector<std::tuple<std::string, int, int>>{
           {"Z2", 20, 60}, {"Z3", 20, 60}, {"A4*", 8, 60}, {"D4", 4, 60}, {"Z4", 8, 0}}) {
    const Lattice& start = Catalog::Default().Get(name);
    CoveringOptimizationOptions o;
    o.starts = starts;
    o.max_outer_iterations = outer;
    cases.push_back({"optimize-lattice " + name + ", " + std::to_string(starts) +
                         " starts, max outer " + std::to_string(outer),
                     [=, &start] { return MinimizeCoveringDensitySeconds(start, o); },
                     [=, &start] { MinimizeCoveringDensity(start, o); }});
  }
  CheckRatios(cases);
}

// Runs `call`, which must throw InvalidArgumentError matching `pattern`
// (the option and "would take about <estimate> s"), within a second (20 s
// instrumented, where building the estimate's inputs is slower).
void ExpectRefusedAtOnce(const std::string& what, const std::function<void()>& call,
                         const std::string& pattern) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    call();
    ADD_FAILURE() << what << ": not refused";
  } catch (const InvalidArgumentError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << what << ": " << e.what();
    std::printf("[cost model] %s: %s\n", what.c_str(), e.what());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, kOptimisedBuild ? 1.0 : 20.0) << what;
}

// The sampled check: lattice covers of many centres in 5-D and 8-D (the
// kd-tree), a shell cover in 12-D and the cross-polytope in 24-D (brute
// force wins there), at two sample counts.
TEST(CostModel, CertifyEmpiricalIsWithinTenTimesOfItsTime) {
  std::vector<Case> cases;
  for (const auto& [dim, radius, samples] :
       std::vector<std::tuple<int, double, std::int64_t>>{{5, 4.0, 20000},
                                                          {5, 4.0, 200000},
                                                          {8, 1.5, 20000},
                                                          {12, 1.05, 200000},
                                                          {24, 1.02, 20000}}) {
    const Ball ball = UnitBall(dim, radius);
    auto cover = std::make_shared<BallCover>(
        dim <= 8 ? MakeLatticeCover(ball, 1.0, best_covering(dim)) : MakeShellCover(ball, 1.0));
    EmpiricalOptions o;
    o.samples = samples;
    cases.push_back(
        {"CertifyEmpirical n = " + std::to_string(dim) + ", N = " + std::to_string(cover->count()) +
             ", samples " + std::to_string(samples),
         [=] { return CertifyEmpiricalSeconds(*cover, o); }, [=] { CertifyEmpirical(*cover, o); }});
  }
  CheckRatios(cases);
}

TEST(CostModel, HugeRequestsAreRefusedAtOnceWithTheEstimate) {
  const std::string about = R"(would take about [0-9.]+e\+[0-9]+ s \(estimate)";
  ExpectRefusedAtOnce(
      "refine, 2-D, 50 balls, 10^5 starts",
      [] { MinimalCoveringRadius(2, 50, Refine(100000, 200)); },
      "starts = 100000.*" + about + ".*options.max_seconds");
  ExpectRefusedAtOnce(
      "refine, 3-D, 12 balls, 10^5 starts and hops",
      [] { MinimalCoveringRadius(3, 12, Refine(100000, 100000)); }, "hops = 100000.*" + about);
  ExpectRefusedAtOnce(
      "refine, 3-D, 10^5 balls", [] { MinimalCoveringRadius(3, 100000); },
      "count = 100000.*" + about);
  ExpectRefusedAtOnce(
      "FewerBalls, 2-D, R/eps = 3, 10^5 starts and hops",
      [] { FewerBalls(UnitBall(2, 3.0), 1.0, best_covering(2), Refine(100000, 100000)); },
      "FewerBalls from [0-9]+ lattice centres.*starts = 100000, hops = 100000.*" + about);
  ExpectRefusedAtOnce(
      "FewerBalls, 3-D, R/eps = 2, 10^5 starts (the exact search)",
      [] { FewerBalls(UnitBall(3, 2.0), 1.0, best_covering(3), Refine(100000, 200)); },
      "FewerBalls from [0-9]+ lattice centres in dimension 3 with starts = 100000, hops = 200.*" +
          about);
  ExpectRefusedAtOnce(
      "FewerBalls, 8-D, R/eps = 4 (the offset search)",
      [] { FewerBalls(UnitBall(8, 4.0), 1.0, best_covering(8)); }, "offset search.*" + about);
  ExpectRefusedAtOnce(
      "fewest cover, 2-D, 10^5 starts and hops",
      [] {
        FewestCoverOptions o;
        o.refine_options = Refine(100000, 100000);
        MakeFewestCover(UnitBall(2, 3.0), 1.0, Catalog::Default(), o);
      },
      "refine_options.starts = 100000.*" + about);
  ExpectRefusedAtOnce(
      "adversarial search, E8, 10^8 starts",
      [] {
        const Lattice& e8 = Catalog::Default().Get("E8");
        AdversarialOptions o;
        o.random_starts = 100000000;
        AdversarialCoveringSearch(e8, *MakeDecoder(e8), o);
      },
      "random_starts = 100000000.*" + about);
  ExpectRefusedAtOnce(
      "optimize-lattice, Z6, 10^4 starts",
      [] {
        CoveringOptimizationOptions o;
        o.starts = 10000;
        MinimizeCoveringDensity(Catalog::Default().Get("Z6"), o);
      },
      "starts = 10000.*" + about);
  // The offset search of an 8-D cover at R/eps = 4: beyond the limit, so
  // the library itself refuses it (and so the program and Python, which
  // also check first with messages of their own).
  LatticeCoverOptions optimized;
  optimized.placement = LatticeCoverOptions::Placement::kOptimized;
  EXPECT_GT(LatticeCoverSeconds(UnitBall(8, 4.0), 1.0, best_covering(8), optimized, false),
            kMaxLatticeCoverSeconds);
  ExpectRefusedAtOnce(
      "CountLatticeCover, 8-D, R/eps = 4, optimised",
      [&] { CountLatticeCover(UnitBall(8, 4.0), 1.0, best_covering(8), optimized); },
      "CountLatticeCover.*optimization_starts = 24.*" + about);
  ExpectRefusedAtOnce(
      "MakeLatticeCover, 8-D, R/eps = 4, optimised",
      [&] { MakeLatticeCover(UnitBall(8, 4.0), 1.0, best_covering(8), optimized); },
      "MakeLatticeCover.*" + about);
  // `verify --samples 1e9` of a 6-D cover of 36,979 centres: about 4,500 s.
  const BallCover six = MakeLatticeCover(UnitBall(6, 4.0), 1.0, best_covering(6));
  EmpiricalOptions many;
  many.samples = 1000000000;
  ExpectRefusedAtOnce(
      "CertifyEmpirical, 6-D, 10^9 samples", [&] { CertifyEmpirical(six, many); },
      "1000000000 samples.*" + about + ".*max_seconds");
}

// TryFewerBalls returns FewerBalls' refusal as data: the stage, the
// estimate beyond the limit, the centres it is taken from (counted here by
// building the same covers separately) and the very text FewerBalls throws;
// below the limit, FewerBalls' summary.
TEST(CostModel, TryFewerBallsReturnsTheRefusalAsData) {
  const RefineOptions defaults;
  const auto refusal = [](const FewerBallsOutcome& outcome) {
    const auto* over = std::get_if<FewerBallsOverBudget>(&outcome);
    EXPECT_NE(over, nullptr) << "ran below the limit";
    return over ? *over : FewerBallsOverBudget{};
  };
  const auto thrown = [](const std::function<void()>& call) {
    try {
      call();
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("(not thrown)");
  };

  const FewerBallsOverBudget search =
      refusal(TryFewerBalls(UnitBall(8, 4.0), 1.0, best_covering(8)));
  EXPECT_EQ(search.stage, FewerBallsOverBudget::Stage::kOffsetSearch);
  EXPECT_GT(search.estimate_seconds, defaults.max_seconds);
  EXPECT_EQ(search.max_seconds, defaults.max_seconds);
  EXPECT_EQ(search.centres, 0);
  EXPECT_EQ(search.message, thrown([] { FewerBalls(UnitBall(8, 4.0), 1.0, best_covering(8)); }));

  const RefineOptions many = Refine(100000, 200);
  const FewerBallsOverBudget removals =
      refusal(TryFewerBalls(UnitBall(3, 2.0), 1.0, best_covering(3), many));
  LatticeCoverOptions optimized;
  optimized.placement = LatticeCoverOptions::Placement::kOptimized;
  optimized.seed = many.seed;
  EXPECT_EQ(removals.stage, FewerBallsOverBudget::Stage::kRefinement);
  EXPECT_GT(removals.estimate_seconds, removals.max_seconds);
  EXPECT_EQ(removals.centres,
            MakeLatticeCover(UnitBall(3, 2.0), 1.0, best_covering(3), optimized).count());
  EXPECT_EQ(removals.message,
            thrown([&] { FewerBalls(UnitBall(3, 2.0), 1.0, best_covering(3), many); }));

  // From a start (a shell cover of 12 centres), under a limit of 1 ns.
  const BallCover shell = MakeShellCover(UnitBall(3, 1.4), 1.0);
  RefineOptions tight = Refine(10, 20);
  tight.max_seconds = 1e-9;
  const FewerBallsOverBudget from_start = refusal(TryFewerBalls(shell, tight));
  EXPECT_EQ(from_start.stage, FewerBallsOverBudget::Stage::kRefinement);
  EXPECT_GT(from_start.estimate_seconds, from_start.max_seconds);
  EXPECT_EQ(from_start.max_seconds, tight.max_seconds);
  EXPECT_EQ(from_start.centres, shell.count());
  EXPECT_EQ(from_start.message, thrown([&] { FewerBalls(shell, tight); }));

  const RefineOptions few = Refine(10, 20);
  const FewerBallsOutcome ran = TryFewerBalls(UnitBall(2, 2.0), 1.0, best_covering(2), few);
  const auto* summary = std::get_if<RefineSummary>(&ran);
  ASSERT_NE(summary, nullptr) << std::get<FewerBallsOverBudget>(ran).message;
  const RefineSummary direct = FewerBalls(UnitBall(2, 2.0), 1.0, best_covering(2), few);
  EXPECT_EQ(summary->cover.count(), direct.cover.count());
  EXPECT_EQ(summary->radius, direct.radius);
  EXPECT_EQ(summary->cover.centers, direct.cover.centers);
}

TEST(CostModel, TheLimitIsAnOptionThatMustBePositive) {
  std::string why;
  RefineOptions r;
  r.max_seconds = 0.0;
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_NE(why.find("max_seconds"), std::string::npos) << why;
  r.max_seconds = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(r.IsValid(&why));
  r.max_seconds = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(r.IsValid(&why));
  CoveringOptimizationOptions c;
  c.max_seconds = -1.0;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("max_seconds"), std::string::npos) << why;
  LatticeCoverOptions l;
  l.max_seconds = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(l.IsValid(&why));
  EXPECT_NE(why.find("max_seconds = nan"), std::string::npos) << why;
  FewestCoverOptions f;
  f.max_seconds = 0.0;
  EXPECT_FALSE(f.IsValid(&why));
  EXPECT_NE(why.find("max_seconds"), std::string::npos) << why;
  // A larger limit lets the same request through the check: a 2-D search
  // whose estimate is above a tiny limit is refused, and runs under the
  // default one.
  RefineOptions small = Refine(2, 0);
  small.max_seconds = 1e-9;
  EXPECT_THROW(MinimalCoveringRadius(2, 5, small), InvalidArgumentError);
  small.max_seconds = RefineOptions{}.max_seconds;
  EXPECT_NO_THROW(MinimalCoveringRadius(2, 5, small));
  // The same for a lattice cover: a tiny limit refuses a 2-D count that
  // runs under the default one.
  LatticeCoverOptions tiny;
  tiny.max_seconds = 1e-12;
  EXPECT_THROW(CountLatticeCover(UnitBall(2, 5.0), 1.0, best_covering(2), tiny),
               InvalidArgumentError);
  EXPECT_EQ(CountLatticeCover(UnitBall(2, 5.0), 1.0, best_covering(2)).count,
            MakeLatticeCover(UnitBall(2, 5.0), 1.0, best_covering(2)).count());
}

}  // namespace cost_model_test
}  // namespace spherecover
