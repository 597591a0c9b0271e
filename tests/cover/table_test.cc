// Copyright 2026 The spherecover Authors.
// Covering tables and the Coxeter-Few-Rogers bound (CONTRIBUTING.md, "Tests").
//
// Oracles, none produced by this code:
//  - Rogers' packing bound as tabulated in Conway & Sloane, SPLAG (3rd ed.),
//    Table 1.2 (centre density sigma_n / V_n, five decimals: truncated in
//    most entries, rounded in some, so within 1e-5), transcribed
//    from octapps (src/lattices/RogersBoundNormalized.m, R. Prix, which
//    cites that table). Its n = 3 entry reads 0.18470, which contradicts
//    Rogers' own closed form for n = 3, sigma_3 = sqrt(18) (arccos(1/3) -
//    pi/3) = 0.779636 (centre density 0.186124): a transcription slip, so
//    n = 3 is checked against the closed form instead. The n = 4 value
//    0.13127 is also quoted by Cohn & Elkies, Ann. Math. 157 (2003), App. C.
//  - tau_n = (2n/(n+1))^(n/2) sigma_n: the CFR and Rogers simplices differ
//    only in the balls' radius (circumradius against half an edge), SPLAG
//    ch. 2 sec. 1.3; tau_2 = 2 pi / (3 sqrt 3) (Kershner 1939: the hexagonal
//    covering is the thinnest in the plane).
//  - The solid angle at a regular tetrahedron's vertex, arccos(23/27).
//  - The paper (Sec. V, Fig. 4): the centred hexagonal cover of the example
//    (R/eps = 0.0274 / 0.01166 ~ 2.35) has 13 balls.
//  - Best known radii r_N of N disks covering the unit disk (Zahn 1962,
//    Fejes Toth, Nurmela & Ostergard 2000; see tests/cover/refine_test.cc):
//    the fewest disks of radius eps covering a disk of radius R is the
//    least N with r_N <= eps / R.
//  - 1-D in closed form: ceil(R/eps) intervals are necessary and enough.
#include "spherecover/cover/table.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cover/table_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace table_test {

constexpr double kPi = 3.14159265358979323846;

// SPLAG Table 1.2, Rogers' bound on the centre density (see above); index n.
const double kRogersCentreDensity[25] = {
    0,       0.5,     0.28868, 0 /* n = 3: see the file comment */,
    0.13127, 0.09987, 0.08112, 0.06981,
    0.06326, 0.06007, 0.05953, 0.06136,
    0.06559, 0.07253, 0.08278, 0.09735,
    0.11774, 0.14624, 0.18629, 0.24308,
    0.32454, 0.44289, 0.61722, 0.87767,
    1.27241};

TEST(SimplexBoundTest, VertexAngleClosedForms) {
  EXPECT_DOUBLE_EQ(RegularSimplexVertexAngle(1), 0.5);
  EXPECT_NEAR(RegularSimplexVertexAngle(2), 1.0 / 6, 1e-15);
  EXPECT_NEAR(RegularSimplexVertexAngle(3), std::acos(23.0 / 27) / (4 * kPi), 1e-15);
}

TEST(SimplexBoundTest, RogersBoundMatchesSplagTable) {
  const double sigma3 = std::sqrt(18.0) * (std::acos(1.0 / 3) - kPi / 3);
  EXPECT_NEAR(RogersPackingBound(3), sigma3, 1e-13);
  for (int n = 1; n <= 24; ++n) {
    if (n == 3) continue;
    // Five decimals, truncated or rounded: within a unit of the last place.
    EXPECT_NEAR(RogersPackingBound(n) / UnitBallVolume(n), kRogersCentreDensity[n], 1e-5)
        << "n = " << n;
  }
}

TEST(SimplexBoundTest, CoxeterFewRogersThickness) {
  EXPECT_NEAR(CoxeterFewRogersThickness(1), 1.0, 1e-14);
  EXPECT_NEAR(CoxeterFewRogersThickness(2), 2 * kPi / (3 * std::sqrt(3.0)), 1e-13);  // 1.2092
  const double sigma3 = std::sqrt(18.0) * (std::acos(1.0 / 3) - kPi / 3);
  EXPECT_NEAR(CoxeterFewRogersThickness(3), std::pow(1.5, 1.5) * sigma3, 1e-13);  // 1.43228
  for (int n = 4; n <= 24; ++n) {
    const double published =
        std::pow(2.0 * n / (n + 1), n / 2.0) * UnitBallVolume(n) * kRogersCentreDensity[n];
    EXPECT_NEAR(CoxeterFewRogersThickness(n) / published, 1.0, 1e-5 / kRogersCentreDensity[n])
        << "n = " << n;
  }
  // A covering is at least as thick as the bound: the thinnest known lattice
  // coverings (A2*, A3*, A4*, A5*; SPLAG Table 2.1) sit above it.
  EXPECT_LT(CoxeterFewRogersThickness(3), 1.463503);
  EXPECT_LT(CoxeterFewRogersThickness(4), 1.765529);
  EXPECT_LT(CoxeterFewRogersThickness(5), 2.124286);
  // tau_n ~ n / (e sqrt e) (SPLAG ch. 2): the ratio falls towards 1.
  double last = std::numeric_limits<double>::infinity();
  for (int n = 8; n <= 32; n += 4) {
    const double q = CoxeterFewRogersThickness(n) / (n / std::exp(1.5));
    EXPECT_GT(q, 1.0) << n;
    EXPECT_LT(q, last) << n;
    last = q;
  }
}

TEST(SimplexBoundTest, SchlaefliRecursionConverges) {
  for (int n = 1; n <= 32; ++n) {
    const double coarse = internal::RegularSimplexVertexAngleAtOrder(n, 24, 24);
    const double fine = internal::RegularSimplexVertexAngleAtOrder(n, 80, 96);
    EXPECT_NEAR(RegularSimplexVertexAngle(n) / coarse, 1.0, 1e-11) << "n = " << n;
    EXPECT_NEAR(RegularSimplexVertexAngle(n) / fine, 1.0, 1e-11) << "n = " << n;
  }
  EXPECT_THROW(RegularSimplexVertexAngle(0), InvalidArgumentError);
  EXPECT_THROW(CoxeterFewRogersThickness(33), InvalidArgumentError);
}

// Fast options for the tests: few refinement starts (the paper's 9 is
// found with 10).
CoveringTableOptions Fast() {
  CoveringTableOptions o;
  o.refine_starts = 10;
  o.refine_max_count = 14;
  return o;
}
// ... and few offset-search starts, for dimensions 3 to 5.
CoveringTableOptions Faster() {
  CoveringTableOptions o = Fast();
  o.optimization_starts = 2;
  return o;
}

TEST(CoveringTableTest, PaperExample) {
  const CoveringTableRow r = ComputeCoveringTableRow(2, 2.35, Fast());
  EXPECT_EQ(r.lattice, "A2*");
  ASSERT_EQ(r.centered.kind, TableCount::Kind::kExact) << r.centered.method;
  EXPECT_EQ(r.centered.value, 13);  // the paper's Fig. 4
  ASSERT_EQ(r.optimized.kind, TableCount::Kind::kExact) << r.optimized.method;
  EXPECT_EQ(r.optimized.value, 12);
  ASSERT_EQ(r.refined.kind, TableCount::Kind::kExact) << r.refined.method;
  EXPECT_EQ(r.refined.value, 9);  // r_9 = 0.414214 <= 1/2.35 < r_8 = 0.445042
  EXPECT_NEAR(r.volume_bound, 2.35 * 2.35, 1e-12);
  EXPECT_EQ(r.lower_bound, 6);
  EXPECT_NEAR(r.cfr_thickness, 1.2092, 1e-4);
  EXPECT_NEAR(r.cfr_bound, 1.209199576 * 5.5225, 1e-6);  // the paper's (9)
  EXPECT_NE(r.BriefReport().find("centered 13, optimized 12, refined 9"), std::string::npos)
      << r.BriefReport();
}

TEST(CoveringTableTest, RefinedDiskCountsAreTheDiskCoveringOptimum) {
  // Least N with r_N <= 1/ratio from the published r_N (see the file
  // comment): 1/1.25 = 0.8 >= r_4 = 0.7071 (r_3 = 0.866); 1/1.5 = 0.667 >=
  // r_5 = 0.6094 (r_4 = 0.7071); 1/2 = r_7 = 0.5 (r_6 = 0.5559).
  const std::pair<double, int> cases[] = {{1.25, 4}, {1.5, 5}, {2.0, 7}};
  for (const auto& [ratio, n] : cases) {
    const CoveringTableRow r = ComputeCoveringTableRow(2, ratio, Fast());
    ASSERT_EQ(r.refined.kind, TableCount::Kind::kExact) << ratio << ": " << r.refined.method;
    EXPECT_EQ(r.refined.value, n) << "R/eps = " << ratio;
  }
}

// The same at R/eps = 3 and 4, with the default refinement (120 starts, 200
// hops): 1/3 >= r_14 = 0.331732 (r_13 = 0.346645; Tan 2018, via Friedman's
// "Circles Covering Circles": R_13 = 2.884+, R_14 = 3.014+), and 1/4 >=
// r_23 (R_23 = 4.000+) while r_22 > 1/4 (R_22 = 3.948+). Without the hops
// the refinement stopped at 24 for R/eps = 4.
TEST(CoveringTableTest, RefinedDiskCountsReachTansRecordsAtRatios3And4) {
  const std::pair<double, int> cases[] = {{3.0, 14}, {4.0, 23}};
  for (const auto& [ratio, n] : cases) {
#ifdef SPHERECOVER_INSTRUMENTED
    // Under the sanitizers the 14-disk row only (tests/CMakeLists.txt).
    if (ratio > 3.0) break;
#endif
    const CoveringTableRow r = ComputeCoveringTableRow(2, ratio, CoveringTableOptions{});
    ASSERT_EQ(r.refined.kind, TableCount::Kind::kExact) << ratio << ": " << r.refined.method;
    EXPECT_EQ(r.refined.value, n) << "R/eps = " << ratio << ": " << r.refined.method;
  }
}

TEST(CoveringTableTest, LowerBoundIsTheExactCeiling) {
  CoveringTableOptions o = Fast();
  o.work_budget = 1;  // bounds only
  o.refine_max_dim = 0;
  EXPECT_EQ(ComputeCoveringTableRow(20, 4.0, o).lower_bound, 1099511627776);    // 4^20
  EXPECT_EQ(ComputeCoveringTableRow(24, 3.0, o).lower_bound, 282429536481);     // 3^24
  EXPECT_EQ(ComputeCoveringTableRow(24, 4.0, o).lower_bound, 281474976710656);  // 2^48
  EXPECT_EQ(ComputeCoveringTableRow(2, 1.5, o).lower_bound, 3);                 // ceil(2.25)
  EXPECT_EQ(ComputeCoveringTableRow(3, 2.35, o).lower_bound, 13);               // ceil(12.977875)
  EXPECT_EQ(ComputeCoveringTableRow(5, 0.5, o).lower_bound, 1);
}

// Above R/eps = 1 no n balls cover (their centres lie in a hyperplane, and
// one of the ball's two points on its normal through the centre is at least
// R from it), so lower_bound is at least n + 1 where the volume bound is
// smaller; the simplex's n + 1 balls attain it up to 1/sqrt(1 - 1/n^2)
// (shell_cover.h), an independent check that the bound is tight there.
TEST(CoveringTableTest, LowerBoundIsAtLeastNPlusOneAboveRatioOne) {
  // The rule itself, where rows of 24-D would cost a minute instrumented.
  struct Case {
    int n;
    double ratio;
    std::int64_t bound;
  };
  for (const Case& c : {Case{24, 1.02, 25}, Case{2, 1.02, 3}, Case{6, 1.05, 7}, Case{24, 1.0, 1},
                        Case{3, 1.5, 4}, Case{5, 1.0001, 6}, Case{24, 1.25, 212}}) {
    EXPECT_EQ(internal::CoveringLowerBound(c.ratio, c.n), c.bound)
        << c.n << "-D, ratio " << c.ratio;
    EXPECT_GE(static_cast<double>(internal::CoveringLowerBound(c.ratio, c.n)),
              std::pow(c.ratio, c.n));
  }
  for (int n : {2, 5, 12, 24}) {
    const double ratio = 1.0 / std::sqrt(1.0 - 1.0 / (n * n)) * (1 - 1e-9);
    const std::optional<ShellCoverDesign> simplex = PlanShellCover(n, ratio);
    ASSERT_TRUE(simplex);
    EXPECT_EQ(simplex->count(), internal::CoveringLowerBound(ratio, n)) << n;
  }
  // A computed row carries it; a row stored with the volume bound alone
  // (files written before the n + 1 rule) is read with today's bound; any
  // other value is refused by name.
  CoveringTableOptions o = Fast();
  o.work_budget = 1;  // bounds only
  o.refine_max_dim = 0;
  const CoveringTableRow row = ComputeCoveringTableRow(4, 1.02, o);
  EXPECT_EQ(row.lower_bound, 5);  // ceil(1.02^4) = 2
  auto j = nlohmann::json::parse(CoveringTableToJson({row}, {"test", "9.9.9"}));
  j["rows"][0]["lower_bound"] = 2;
  EXPECT_EQ(CoveringTableFromJson(j.dump(), "old.json").at(0).lower_bound, 5);
  j["rows"][0]["lower_bound"] = 4;
  try {
    CoveringTableFromJson(j.dump(), "bad.json");
    ADD_FAILURE() << "no throw";
  } catch (const DataFileError& e) {
    EXPECT_NE(std::string(e.what()).find("lower_bound"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is 5"), std::string::npos) << e.what();
  }
}

TEST(CoveringTableTest, OneDimensionInClosedForm) {
  for (double ratio : {0.5, 1.0, 1.25, 2.0, 2.35, 3.0, 4.0, 7.5}) {
    const CoveringTableRow r = ComputeCoveringTableRow(1, ratio, Fast());
    const auto fewest = static_cast<std::int64_t>(std::ceil(ratio));
    EXPECT_EQ(r.lower_bound, fewest) << ratio;
    // Centred Z: points 2k with |2k| - 1 < R, i.e. |k| < (R + 1) / 2.
    const auto centred = 2 * static_cast<std::int64_t>(std::ceil((ratio + 1) / 2)) - 1;
    EXPECT_EQ(r.centered.value, centred) << ratio;
    EXPECT_EQ(r.optimized.value, fewest) << ratio;
    EXPECT_EQ(r.refined.value, fewest) << ratio;
    EXPECT_EQ(r.refined.kind, TableCount::Kind::kExact) << ratio;
    EXPECT_NEAR(r.cfr_bound, ratio, 1e-12) << ratio;  // tau_1 = 1
  }
}

TEST(CoveringTableTest, CountsRespectTheBoundsAndEachOther) {
  for (int n = 2; n <= 5; ++n) {
    for (double ratio : {1.25, 2.0}) {
      if (n == 5 && ratio == 2.0) continue;  // slow
      CoveringTableOptions o = Faster();
      o.refine_max_dim = 2;
      const CoveringTableRow r = ComputeCoveringTableRow(n, ratio, o);
      SCOPED_TRACE(r.BriefReport());
      ASSERT_EQ(r.centered.kind, TableCount::Kind::kExact);
      ASSERT_EQ(r.optimized.kind, TableCount::Kind::kExact);
      EXPECT_NEAR(r.volume_bound, std::pow(ratio, n), 1e-12 * r.volume_bound);
      EXPECT_GE(r.centered.value, r.lower_bound);
      EXPECT_GE(r.optimized.value, r.lower_bound);
      EXPECT_LE(r.optimized.value, r.centered.value);  // the search starts centred
      EXPECT_NEAR(r.cfr_bound, CoxeterFewRogersThickness(n) * r.volume_bound, 1e-9 * r.cfr_bound);
      if (r.refined.computed()) {
        EXPECT_GE(r.refined.value, r.lower_bound);
        EXPECT_LE(r.refined.value, r.optimized.value);
      } else {
        EXPECT_NE(r.refined.method.find("refine_max_dim"), std::string::npos);
      }
      if (n >= 5) {
        EXPECT_NE(r.refined.method.find("above 4 dimensions"), std::string::npos)
            << r.refined.method;
      }
    }
  }
}

TEST(CoveringTableTest, BeyondTheBudgetCountsAreEstimatesOrMissingAndSaySo) {
  CoveringTableOptions o = Fast();
  o.work_budget = 1e4;  // a few candidates only
  const CoveringTableRow r = ComputeCoveringTableRow(8, 2.0, o);
  EXPECT_EQ(r.centered.kind, TableCount::Kind::kEstimate);
  EXPECT_NE(r.centered.method.find("estimate"), std::string::npos) << r.centered.method;
  EXPECT_GE(r.centered.value, r.lower_bound);
  EXPECT_EQ(r.optimized.kind, TableCount::Kind::kNotComputed);
  EXPECT_NE(r.optimized.method.find("budget"), std::string::npos) << r.optimized.method;
  EXPECT_EQ(r.refined.kind, TableCount::Kind::kNotComputed);
  EXPECT_FALSE(r.refined.method.empty());
  // Enough for the centred clip but not for the 3 clips of a capped search.
  o.work_budget = 2e4;
  const CoveringTableRow s = ComputeCoveringTableRow(4, 2.0, o);
  EXPECT_EQ(s.centered.kind, TableCount::Kind::kExact) << s.centered.method;
  EXPECT_EQ(s.optimized.kind, TableCount::Kind::kNotComputed);
  EXPECT_NE(s.optimized.method.find("allows fewer than 3"), std::string::npos)
      << s.optimized.method;
  // Enough for a capped search only: still exact, and no worse than centred.
  o.work_budget = 5e5;
  const CoveringTableRow u = ComputeCoveringTableRow(4, 2.0, o);
  ASSERT_EQ(u.optimized.kind, TableCount::Kind::kExact) << u.optimized.method;
  EXPECT_NE(u.optimized.method.find("offset search capped at"), std::string::npos)
      << u.optimized.method;
  EXPECT_LE(u.optimized.value, u.centered.value);
  EXPECT_GE(u.optimized.value, u.lower_bound);
  // The budget buys fewer random starts, and the method says how many.
  o.work_budget = 2e7;
  const CoveringTableRow t = ComputeCoveringTableRow(4, 2.0, o);
  ASSERT_EQ(t.optimized.kind, TableCount::Kind::kExact) << t.optimized.method;
  EXPECT_EQ(t.optimized.method.find(" 24 random starts"), std::string::npos) << t.optimized.method;
  EXPECT_NE(t.optimized.method.find("random starts"), std::string::npos) << t.optimized.method;
}

TEST(CoveringTableTest, AboveTwelveDimensionsTheCountSaysHowTheClipDecided) {
  CoveringTableOptions o = Faster();
  o.work_budget = 2e8;  // the centred clip and a capped offset search
  const CoveringTableRow r = ComputeCoveringTableRow(13, 0.5, o);
  ASSERT_EQ(r.centered.kind, TableCount::Kind::kExact) << r.centered.method;
  EXPECT_NE(r.centered.method.find("superset cell"), std::string::npos) << r.centered.method;
  ASSERT_EQ(r.optimized.kind, TableCount::Kind::kExact) << r.optimized.method;
  EXPECT_NE(r.optimized.method.find("superset cell"), std::string::npos) << r.optimized.method;
  EXPECT_NE(r.optimized.method.find("capped at"), std::string::npos) << r.optimized.method;
  EXPECT_LE(r.optimized.value, r.centered.value);
  const CoveringTableRow s = ComputeCoveringTableRow(7, 0.5, o);
  ASSERT_EQ(s.centered.kind, TableCount::Kind::kExact) << s.centered.method;
  EXPECT_EQ(s.centered.method.find("superset cell"), std::string::npos) << s.centered.method;
}

TEST(CoveringTableTest, RefinementLimits) {
  CoveringTableOptions o = Fast();
  o.refine_max_count = 5;
  const CoveringTableRow r = ComputeCoveringTableRow(2, 2.35, o);
  EXPECT_EQ(r.refined.kind, TableCount::Kind::kNotComputed);
  EXPECT_NE(r.refined.method.find("refine_max_count = 5"), std::string::npos) << r.refined.method;
}

// A refinement beyond RefineOptions::max_seconds is a count not computed,
// with its estimate as data, not an exception that ends the whole table:
// 3-D at R/eps = 6 starts from several hundred optimised centres. The
// oracle is FewerBallsSeconds, the cost model asked separately (the row
// asks TryFewerBalls, which estimates from the lattice cover it builds).
TEST(CoveringTableTest, RefinementBeyondItsTimeLimitIsNotComputed) {
  CoveringTableOptions o;
  o.refine_max_count = 1000;
  RefineOptions ro;
  ro.starts = o.refine_starts;
  ro.hops = o.refine_hops;
  ro.seed = o.seed;
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(3);
  ball.radius = 6.0;
  const double estimate = FewerBallsSeconds(ball, 1.0, best_covering(3), ro);
  ASSERT_GT(estimate, ro.max_seconds) << "the premise: a refinement beyond the limit";
  const CoveringTableRow r = ComputeCoveringTableRow(3, 6.0, o);
  ASSERT_EQ(r.optimized.kind, TableCount::Kind::kExact) << r.optimized.method;
  EXPECT_LE(r.optimized.value, o.refine_max_count);
  EXPECT_EQ(r.refined.kind, TableCount::Kind::kNotComputed);
  EXPECT_EQ(r.refined_reason, CoveringTableRow::RefinedReason::kOverTimeLimit)
      << ToString(r.refined_reason) << ": " << r.refined.method;
  ASSERT_TRUE(r.refined_over_budget.has_value()) << r.refined.method;
  const FewerBallsOverBudget& over = *r.refined_over_budget;
  EXPECT_EQ(over.stage, FewerBallsOverBudget::Stage::kRefinement);
  EXPECT_EQ(over.max_seconds, ro.max_seconds);
  EXPECT_GT(over.estimate_seconds, over.max_seconds);
  // The removals start from an optimised lattice cover: a cover, so not
  // below the row's lower bound, and no larger than the centred one, which
  // is among the offsets its search starts from.
  EXPECT_GE(over.centres, r.lower_bound);
  EXPECT_LE(over.centres, r.centered.value);
  // The cost model is the same one: the two estimates agree within the
  // factor by which the lattice cover's size may move them.
  EXPECT_LT(over.estimate_seconds, 10 * estimate);
  EXPECT_GT(over.estimate_seconds, estimate / 10);
  EXPECT_EQ(r.best.value, r.optimized.value) << r.best.method;
  // The throwing FewerBalls refuses the same call, with the message kept.
  try {
    FewerBalls(ball, 1.0, best_covering(3), ro);
    ADD_FAILURE() << "FewerBalls ran beyond its time limit";
  } catch (const InvalidArgumentError& e) {
    EXPECT_EQ(std::string(e.what()), over.message);
  }
}

// Every other reason a refined count is what it is, as data.
TEST(CoveringTableTest, RefinedReasons) {
  CoveringTableOptions o = Faster();
  using Reason = CoveringTableRow::RefinedReason;
  EXPECT_EQ(ComputeCoveringTableRow(5, 1.5, o).refined_reason, Reason::kAboveMaxDim);
  const CoveringTableRow refined = ComputeCoveringTableRow(2, 2.35, o);
  o.refine_max_count = 5;
  const CoveringTableRow capped = ComputeCoveringTableRow(2, 2.35, o);
  EXPECT_EQ(capped.refined_reason, Reason::kAboveMaxCount) << capped.refined.method;
  EXPECT_FALSE(capped.refined_over_budget.has_value());
  EXPECT_EQ(refined.refined_reason, Reason::kRefined) << refined.refined.method;
  EXPECT_EQ(refined.refined.kind, TableCount::Kind::kExact);
  // A row read back from its JSON keeps the prose only.
  const std::vector<CoveringTableRow> back =
      CoveringTableFromJson(CoveringTableToJson({capped}, {"test", "9.9.9"}), "t.json");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].refined_reason, Reason::kNotRecorded);
  EXPECT_EQ(back[0].refined.method, capped.refined.method);
  EXPECT_STREQ(ToString(Reason::kOverTimeLimit), "over_time_limit");
}

TEST(CoveringTableTest, BadInput) {
  EXPECT_THROW(ComputeCoveringTableRow(0, 2.0), InvalidArgumentError);
  EXPECT_THROW(ComputeCoveringTableRow(25, 2.0), InvalidArgumentError);
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 2e6}) {
    EXPECT_THROW(ComputeCoveringTableRow(2, bad), InvalidArgumentError) << bad;
  }
  try {
    ComputeCoveringTableRow(2, -1.0);
    FAIL();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("ratio = -1"), std::string::npos) << e.what();
  }
  std::string why;
  CoveringTableOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  const std::pair<void (*)(CoveringTableOptions*), const char*> cases[] = {
      {[](CoveringTableOptions* p) { p->work_budget = 0; }, "work_budget"},
      {[](CoveringTableOptions* p) { p->work_budget = std::nan(""); }, "work_budget"},
      {[](CoveringTableOptions* p) { p->max_points = 0; }, "max_points"},
      {[](CoveringTableOptions* p) { p->optimization_starts = -1; }, "optimization_starts"},
      {[](CoveringTableOptions* p) { p->refine_max_dim = 5; }, "refine_max_dim"},
      {[](CoveringTableOptions* p) { p->refine_max_count = 0; }, "refine_max_count"},
      {[](CoveringTableOptions* p) { p->refine_starts = 0; }, "refine_starts"},
  };
  for (const auto& [mutate, field] : cases) {
    CoveringTableOptions bad;
    mutate(&bad);
    EXPECT_FALSE(bad.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_THROW(ComputeCoveringTableRow(2, 2.0, bad), InvalidArgumentError) << field;
  }
}

// The row JSON without the timings.
nlohmann::json Timeless(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  for (auto& row : j.is_array() ? j : j["rows"]) {
    for (const char* f : {"seconds", "n_centered_seconds", "n_optimized_seconds",
                          "n_refined_seconds", "n_fewest_seconds"}) {
      row.erase(f);
    }
  }
  return j;
}

// n_shell and n_best (table.h): the shell count is PlanShellCover's, best
// is the fewest certified count, and both are recomputed when a row is read
// (a row written before them gains them).
TEST(CoveringTableTest, ShellAndBestAreTheFewestCertifiedCounts) {
  CoveringTableOptions tiny = Faster();
  tiny.work_budget = 1e4;
  tiny.estimate_paths = 0;  // the volume formula: the estimates need no precision here
  // 24-D, R/eps = 1.02: the cross-polytope's 48 balls against lattice
  // estimates of about 1e8.
  const CoveringTableRow high = ComputeCoveringTableRow(24, 1.02, tiny);
  ASSERT_EQ(high.shell.kind, TableCount::Kind::kExact) << high.shell.method;
  EXPECT_EQ(high.shell.value, 48);
  EXPECT_EQ(high.shell_code, "cross-polytope");
  EXPECT_EQ(high.best.value, 48);
  EXPECT_EQ(high.best.kind, TableCount::Kind::kExact);
  EXPECT_EQ(high.best_method, "shell:cross-polytope");
  // 3-D, R/eps = 2: beyond every code (sqrt(2) at most); best is a lattice
  // or refined count, never above any exact count of the row.
  CoveringTableOptions no_refine = Faster();
  no_refine.refine_max_dim = 2;
  const CoveringTableRow low = ComputeCoveringTableRow(3, 2.0, no_refine);
  EXPECT_FALSE(low.shell.computed()) << low.shell.method;
  ASSERT_TRUE(low.best.computed());
  EXPECT_EQ(low.best.kind, TableCount::Kind::kExact);
  for (const TableCount* c : {&low.centered, &low.optimized, &low.refined, &low.fewest}) {
    if (c->kind == TableCount::Kind::kExact) {
      EXPECT_LE(low.best.value, c->value);
    }
  }
  // Read back, and from a row without the derived fields.
  const std::string text = CoveringTableToJson({high}, {"test", "9.9.9"});
  EXPECT_EQ(CoveringTableToJson(CoveringTableFromJson(text, "t.json"), {"test", "9.9.9"}), text);
  auto j = nlohmann::json::parse(text);
  for (const char* f :
       {"n_shell", "n_shell_exact", "n_shell_method", "n_shell_seconds", "shell_code", "n_best",
        "n_best_exact", "n_best_method", "n_best_seconds", "best_method"}) {
    ASSERT_TRUE(j["rows"][0].contains(f)) << f;
    j["rows"][0].erase(f);
  }
  const std::vector<CoveringTableRow> old = CoveringTableFromJson(j.dump(), "old.json");
  EXPECT_EQ(old.at(0).shell.value, 48);
  EXPECT_EQ(old.at(0).best_method, "shell:cross-polytope");
}

TEST(CoveringTableTest, JsonRoundTripAndDeterminism) {
  CoveringTableOptions no_refine = Faster();
  no_refine.refine_max_dim = 2;
  CoveringTableOptions tiny = Fast();
  tiny.work_budget = 1e3;
  // The 2-D row refines (twice: the determinism check below).
  CoveringTableOptions refined = Fast();
#ifdef SPHERECOVER_INSTRUMENTED
  refined.refine_hops = 20;  // the hops took most of this test's 55 s instrumented (11c7d71)
#endif
  const std::vector<CoveringTableRow> rows = {ComputeCoveringTableRow(3, 1.25, no_refine),
                                              ComputeCoveringTableRow(2, 2.35, refined),
                                              ComputeCoveringTableRow(9, 3.0, tiny)};
  const std::string text = CoveringTableToJson(rows, {"spherecover table --test", "9.9.9"});
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["format"], kTableFormat);
  ASSERT_EQ(j["rows"].size(), 3u);
  // Sorted by (dim, ratio); the documented fields (data/tables/README.md)
  // are all there.
  EXPECT_EQ(j["rows"][0]["dim"], 2);
  EXPECT_EQ(j["rows"][2]["dim"], 9);
  for (const auto& row : j["rows"]) {
    for (const char* f : {"dim", "ratio", "lattice", "n_centered", "n_optimized", "n_refined",
                          "lower_bound", "volume_bound", "cfr_bound", "n_centered_exact"}) {
      EXPECT_TRUE(row.contains(f)) << f;
    }
  }
  EXPECT_TRUE(j["rows"][2]["n_optimized"].is_null());
  EXPECT_TRUE(j["rows"][2]["n_optimized_exact"].is_null());
  EXPECT_EQ(j["rows"][2]["n_centered_exact"], false);
  EXPECT_TRUE(j["rows"][1]["n_refined"].is_null());  // n = 3 with refine_max_dim = 2
  TableProvenance prov;
  const std::vector<CoveringTableRow> back = CoveringTableFromJson(text, "t.json", &prov);
  EXPECT_EQ(prov.command, "spherecover table --test");
  EXPECT_EQ(prov.version, "9.9.9");
  EXPECT_EQ(CoveringTableToJson(back, prov), text);
  // The same row twice: identical apart from the timings.
  const CoveringTableRow again = ComputeCoveringTableRow(2, 2.35, refined);
  EXPECT_EQ(Timeless(CoveringTableRowsJson({again})), Timeless(CoveringTableRowsJson({rows[1]})));
}

TEST(CoveringTableTest, InvalidFilesNameTheField) {
  const std::string good = CoveringTableToJson({ComputeCoveringTableRow(2, 2.0, Fast())}, {});
  auto expect_error = [&](const std::string& text, const std::string& field) {
    try {
      CoveringTableFromJson(text, "t.json");
      ADD_FAILURE() << "accepted: " << field;
    } catch (const DataFileError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.file(), "t.json");
    }
  };
  auto edit = [&](const std::function<void(nlohmann::json&)>& f) {
    nlohmann::json j = nlohmann::json::parse(good);
    f(j);
    return j.dump();
  };
  expect_error("{", "");
  expect_error(edit([](auto& j) { j["format"] = "spherecover-table/0"; }), "format");
  expect_error(edit([](auto& j) { j["rows"][0].erase("lower_bound"); }), "rows[0].lower_bound");
  expect_error(edit([](auto& j) { j["rows"][0]["dim"] = 25; }), "rows[0].dim");
  expect_error(edit([](auto& j) { j["rows"][0]["ratio"] = -2; }), "rows[0].ratio");
  expect_error(edit([](auto& j) { j["rows"][0]["n_centered"] = "7"; }), "rows[0].n_centered");
  expect_error(edit([](auto& j) { j["rows"][0]["n_refined"] = nullptr; }),
               "rows[0].n_refined_exact");
  expect_error(edit([](auto& j) { j["rows"][0]["options"]["refine_starts"] = 0; }),
               "rows[0].options");
  expect_error(edit([](auto& j) { j["rows"].push_back(j["rows"][0]); }), "rows[1].ratio");
  expect_error(edit([](auto& j) { j["rows"][0]["options"]["rank_lattices"] = 1; }),
               "rows[0].options.rank_lattices");
  expect_error(edit([](auto& j) { j["rows"][0]["options"]["estimate_paths"] = "many"; }),
               "rows[0].options.estimate_paths");
  expect_error(edit([](auto& j) { j["rows"][0]["options"]["estimate_paths"] = -5; }),
               "rows[0].options");
  expect_error(edit([](auto& j) { j["rows"][0]["fewest_lattice"] = ""; }),
               "rows[0].fewest_lattice");
  expect_error(edit([](auto& j) { j["rows"][0].erase("n_fewest"); }), "rows[0].n_fewest");
  // 2^32 + 1 used to wrap to a valid 1 (found with the fuzzing work, tests/fuzz).
  expect_error(edit([](auto& j) { j["rows"][0]["options"]["refine_starts"] = 4294967297LL; }),
               "rows[0].options.refine_starts");
  // R/eps = 2 in 2-D: ceil(2^2) = 4 balls at least. A row that says less,
  // or a count below its bound, is no table of covers.
  expect_error(edit([](auto& j) { j["rows"][0]["lower_bound"] = 3; }), "rows[0].lower_bound");
  expect_error(edit([](auto& j) {
                 j["rows"][0]["n_centered"] = 3;
                 j["rows"][0]["n_centered_exact"] = true;
               }),
               "rows[0].n_centered");
  EXPECT_THROW(ReadCoveringTableFile("/nonexistent/t.json"), DataFileError);
}

TEST(CoveringTableTest, SameOptionsNamesTheDifference) {
  CoveringTableOptions a, b;
  std::string why;
  EXPECT_TRUE(SameTableOptions(a, b, &why));
  b.seed = 7;
  EXPECT_FALSE(SameTableOptions(a, b, &why));
  EXPECT_NE(why.find("seed 1 != 7"), std::string::npos) << why;
  // The hops run only in 2-D and 3-D: elsewhere they cannot change a row.
  CoveringTableOptions c;
  c.refine_hops = 0;
  EXPECT_FALSE(SameTableOptions(a, c, &why));
  EXPECT_FALSE(SameTableOptions(a, c, &why, 2));
  EXPECT_NE(why.find("refine_hops 200 != 0"), std::string::npos) << why;
  EXPECT_FALSE(SameTableOptions(a, c, &why, 3));
  EXPECT_TRUE(SameTableOptions(a, c, &why, 4));
  c.rank_lattices = false;
  EXPECT_FALSE(SameTableOptions(a, c, &why, 4));
  EXPECT_NE(why.find("rank_lattices true != false"), std::string::npos) << why;
  // The refinement's own settings cannot change a row that neither refines
  // (refine_max_dim = 4 by default).
  CoveringTableOptions e;
  e.refine_max_count = 10;
  e.refine_starts = 5;
  EXPECT_FALSE(SameTableOptions(a, e, &why));
  EXPECT_NE(why.find("refine_max_count 30 != 10"), std::string::npos) << why;
  EXPECT_FALSE(SameTableOptions(a, e, &why, 3));
  EXPECT_TRUE(SameTableOptions(a, e, &why, 5));
  e.refine_max_count = a.refine_max_count;
  EXPECT_FALSE(SameTableOptions(a, e, &why, 4));
  EXPECT_NE(why.find("refine_starts"), std::string::npos) << why;
  EXPECT_TRUE(SameTableOptions(a, e, &why, 12));
  CoveringTableOptions d;
  d.estimate_paths = 0;
  EXPECT_FALSE(SameTableOptions(a, d, &why, 3));
  EXPECT_NE(why.find("estimate_paths 4000 != 0"), std::string::npos) << why;
  d.estimate_paths = -1;
  EXPECT_FALSE(d.IsValid(&why));
  EXPECT_NE(why.find("estimate_paths = -1"), std::string::npos) << why;
}

// The fewest centres over the certified lattices of the dimension: in 8-D
// at R/eps = 1.25 the thinnest lattice (SC8) is not the one with the
// smallest centred cover. The oracle is an independent count of every
// catalog lattice of dimension 8 through RankLatticesByCount (another code
// path than the table's per-lattice budget), and the fewest must be the
// smallest exact one of them, strictly below best_covering(8)'s.
TEST(CoveringTableTest, FewestIsTheSmallestCentredCoverOfAnyCertifiedLattice) {
  CoveringTableOptions o = Fast();
  o.optimization_starts = 0;
  o.refine_max_dim = 0;
  // Enough for every centred clip (about 2e3 candidates), too little for
  // the whole offset search (640 clips of SC8), which this test does not
  // need and which took most of its time under the sanitizers: the search is
  // capped at 24 clips.
  o.work_budget = 2e7;
  const CoveringTableRow r = ComputeCoveringTableRow(8, 1.25, o);
  EXPECT_NE(r.optimized.method.find("capped at"), std::string::npos) << r.optimized.method;
  ASSERT_EQ(r.fewest.kind, TableCount::Kind::kExact) << r.fewest.method;
  ASSERT_EQ(r.centered.kind, TableCount::Kind::kExact) << r.centered.method;
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(8);
  ball.radius = 1.25;
  LatticeCoverOptions lo;
  lo.placement = LatticeCoverOptions::Placement::kCentered;
  const std::vector<LatticeCandidate> ranked =
      RankLatticesByCount(ball, 1.0, Catalog::Default(), lo);
  ASSERT_GE(ranked.size(), 2u);
  ASSERT_TRUE(ranked.front().count.exact);
  EXPECT_EQ(r.fewest_lattice, ranked.front().lattice->name());
  EXPECT_EQ(r.fewest.value, ranked.front().count.count);
  EXPECT_LT(r.fewest.value, r.centered.value) << r.fewest.method;
  EXPECT_NE(r.fewest_lattice, r.lattice);
  // Every candidate's count is in the method, the winner's first.
  EXPECT_NE(r.fewest.method.find(": " + r.fewest_lattice + " " + std::to_string(r.fewest.value)),
            std::string::npos)
      << r.fewest.method;
  for (const LatticeCandidate& c : ranked) {
    EXPECT_NE(r.fewest.method.find(c.lattice->name() + " "), std::string::npos)
        << c.lattice->name() << ": " << r.fewest.method;
  }
  // Switched off, it is not computed and says so.
  o.rank_lattices = false;
  const CoveringTableRow off = ComputeCoveringTableRow(8, 1.25, o);
  EXPECT_FALSE(off.fewest.computed());
  EXPECT_EQ(off.fewest_lattice, "");
  EXPECT_NE(off.fewest.method.find("rank_lattices = false"), std::string::npos);
}

// Where only estimates exist (beyond the budget), the fewest is the smallest
// estimate and says so. (That an exact count beats a smaller estimate is not
// exercised by a row here: no stored row has both kinds below each other.)
TEST(CoveringTableTest, FewestWithOnlyEstimatesIsAnEstimateAndSaysSo) {
  CoveringTableOptions tiny = Fast();
  tiny.work_budget = 1e3;
  const CoveringTableRow r = ComputeCoveringTableRow(9, 3.0, tiny);
  ASSERT_EQ(r.fewest.kind, TableCount::Kind::kEstimate) << r.fewest.method;
  EXPECT_LE(r.fewest.value, r.centered.value);
  EXPECT_NE(r.fewest.method.find("no exact count: smallest estimate"), std::string::npos)
      << r.fewest.method;
}

// A file written before the ranking existed (no rank_lattices, no n_fewest)
// still reads: its rows ran without the ranking, and say so.
TEST(CoveringTableTest, FilesFromBeforeTheRankingStillRead) {
  CoveringTableOptions o = Fast();
  const std::string good = CoveringTableToJson({ComputeCoveringTableRow(2, 2.0, o)}, {});
  nlohmann::json j = nlohmann::json::parse(good);
  for (const char* f :
       {"fewest_lattice", "n_fewest", "n_fewest_exact", "n_fewest_method", "n_fewest_seconds"}) {
    j["rows"][0].erase(f);
  }
  j["rows"][0]["options"].erase("rank_lattices");
  j["rows"][0]["options"].erase("estimate_paths");
  const std::vector<CoveringTableRow> rows = CoveringTableFromJson(j.dump(), "old.json");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(rows[0].options.rank_lattices);
  // Written before the sampled estimate: the volume formula, estimate_paths 0.
  EXPECT_EQ(rows[0].options.estimate_paths, 0);
  EXPECT_EQ(nlohmann::json::parse(good)["rows"][0]["options"]["estimate_paths"], 4000);
  EXPECT_FALSE(rows[0].fewest.computed());
  EXPECT_NE(rows[0].fewest.method.find("before the lattice ranking"), std::string::npos);
  std::string why;
  EXPECT_FALSE(SameTableOptions(rows[0].options, o, &why, 2));
}

}  // namespace table_test
}  // namespace spherecover
