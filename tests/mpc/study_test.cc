// Copyright 2026 The spherecover Authors.
// The dimension / overhead study (spherecover/mpc/study.h): the formulas
// against independent oracles (TubeRadius of Theorem 1, the algebra of (S2)
// by direct substitution), the rows against the covering table and its
// rigorous bound, n_centers against the table's rule (table.h) applied by
// hand to hand-made rows, and the budget search against direct counts. Measured
// times are never asserted as values.
#include "spherecover/mpc/study.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cover/table_internal.h"
#include "mpc/study_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/mpc/lipschitz.h"
#include "spherecover/mpc/region.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace study_test {

// Small budgets: every test here runs in well under a second per row.
StudyOptions Small() {
  StudyOptions o;
  o.table.work_budget = 2e6;
  o.table.optimization_starts = 2;
  o.table.refine_max_dim = 0;
  o.budget_max_points = 5000;
  o.budget_tolerance = 1e-3;
  o.timing_samples = 1;
  return o;
}

TEST(StudyTest, RatioIsTheTubeRadiusOfTheoremOneInUnitsOfEps) {
  // R*/eps = e^a + m (e^a - 1) for every (eps, L) with a = L delta and
  // m = mu / (L eps): the oracle is TubeRadius at t = delta.
  for (double eps : {0.0117, 0.5, 3.0}) {
    for (double L : {0.3, 1.0, 3.0}) {
      for (double a : {0.05, 0.3, 1.0}) {
        for (double m : {0.0, 0.5, 2.0}) {
          const double delta = a / L, mu = m * L * eps;
          EXPECT_NEAR(StudyRatio(a, m), TubeRadius(eps, mu, L, delta) / eps,
                      1e-13 * StudyRatio(a, m))
              << "eps " << eps << " L " << L << " a " << a << " m " << m;
        }
      }
    }
  }
  // The paper's example (Sec. V): eps = R1 = 0.011662, mu = 0.1, L = 3,
  // delta = 0.1 give R2 = 0.027404, R2/eps ~ 2.35.
  const double eps = 0.1 / 3.0 * std::expm1(0.3);
  EXPECT_NEAR(StudyRatio(0.3, 0.1 / (3.0 * eps)) * eps, 0.027404, 1e-6);
}

TEST(StudyTest, SteadyBoundOverMuLIsTheEliminationOfEps) {
  // Substitute eps = EpsOverMuL (mu = L = 1) into (8) directly.
  for (double a : {0.05, 0.3, 1.0}) {
    for (double r : {1.5, 2.35, 4.0, 10.0}) {
      const double bound = SteadyBoundOverMuL(a, r);
      if (r <= std::exp(a)) {
        EXPECT_TRUE(std::isinf(bound));
        continue;
      }
      const double eps = EpsOverMuL(a, r);
      EXPECT_NEAR(SteadyStateBound(eps, 1.0, 1.0, a), bound, 1e-12 * bound);
      EXPECT_NEAR(SteadyStateBound(eps, 1.0, 1.0, a) / eps, r, 1e-12 * r);  // R*/eps = r
      // Decreasing in r towards the floor e^a - 1.
      EXPECT_GT(bound, SteadyBoundOverMuL(a, 2 * r));
      EXPECT_GT(SteadyBoundOverMuL(a, 2 * r), std::expm1(a));
    }
  }
  EXPECT_THROW(SteadyBoundOverMuL(0.0, 2.0), InvalidArgumentError);
  EXPECT_THROW(EpsOverMuL(0.1, -1.0), InvalidArgumentError);
}

TEST(StudyTest, RowsAgreeWithTheTableAndTheBounds) {
  const StudyOptions o = Small();
  // The paper's Fig. 4 again: n = 2, R/eps just below 2.35 -- 13 centred.
  const double eps = 0.1 / 3.0 * std::expm1(0.3);
  const StudyRow paper = ComputeStudyRow({2, 0.3, 0.1 / (3.0 * eps)}, o);
  EXPECT_EQ(paper.lattice, "A2*");
  EXPECT_EQ(paper.centered.value, 13);
  EXPECT_EQ(paper.centered.kind, TableCount::Kind::kExact);
  EXPECT_LE(paper.n_centers, 13);

  std::int64_t previous = 0;
  for (double m : {0.25, 0.5, 1.0, 2.0}) {
    const StudyRow row = ComputeStudyRow({3, 0.3, m}, o);
    EXPECT_DOUBLE_EQ(row.steady_bound, row.ratio);
    EXPECT_DOUBLE_EQ(row.ratio, StudyRatio(0.3, m));
    // The tube without covering: Theorem 1 over k horizons.
    EXPECT_NEAR(row.uncovered_bound_after_k, TubeRadius(1.0, m, 1.0, 0.3 * o.horizons),
                1e-12 * row.uncovered_bound_after_k);
    EXPECT_GT(row.uncovered_bound_after_k, row.steady_bound);
    // The rigorous volume bound, and the centred count is monotone in r.
    ASSERT_EQ(row.n_centers_kind, TableCount::Kind::kExact) << row.BriefReport();
    EXPECT_GE(row.n_centers, static_cast<std::int64_t>(std::ceil(std::pow(row.ratio, 3))));
    EXPECT_GE(row.n_centers, row.lower_bound);
    EXPECT_GE(row.centered.value, previous);
    previous = row.centered.value;
    // n_centers is the fewest of the computed counts.
    EXPECT_LE(row.n_centers, row.centered.value);
    if (row.optimized.computed()) {
      EXPECT_LE(row.n_centers, row.optimized.value);
    }
    EXPECT_NEAR(row.cfr_excess, row.n_centers / row.cfr_bound, 1e-12);
  }
  // 8-D at R/eps = 1.25 (m = 0, e^a = 1.25), lattices only: the thinnest
  // lattice's covers are not the smallest, so n_centers comes from the
  // lattice ranking, and names its lattice.
  StudyOptions lattice_only = o;
  lattice_only.shell_covers = false;
  const StudyRow eight = ComputeStudyRow({8, std::log(1.25), 0.0}, lattice_only);
  ASSERT_EQ(eight.fewest.kind, TableCount::Kind::kExact) << eight.fewest.method;
  ASSERT_EQ(eight.n_centers_kind, TableCount::Kind::kExact) << eight.BriefReport();
  std::int64_t fewest = eight.fewest.value;
  for (const TableCount* c : {&eight.centered, &eight.optimized, &eight.refined}) {
    if (c->kind == TableCount::Kind::kExact) fewest = std::min(fewest, c->value);
  }
  EXPECT_EQ(eight.n_centers, fewest);
  EXPECT_LT(eight.n_centers, eight.centered.value) << eight.BriefReport();
  EXPECT_EQ(eight.n_centers_lattice,
            eight.n_centers_from == "fewest" ? eight.fewest_lattice : eight.lattice);
  EXPECT_NE(eight.n_centers_lattice, eight.lattice) << eight.BriefReport();
  EXPECT_TRUE(eight.shell.computed()) << "n_shell is reported with shell_covers off too";
  // With the shell covers: the 240 roots of E8 on one shell. Independently
  // of the code's covering angle: 240 centres cannot cover r = 1.25 unless
  // r^8 = 5.96 <= 240, and every lattice count of the row is larger.
  const StudyRow shells = ComputeStudyRow({8, std::log(1.25), 0.0}, o);
  ASSERT_EQ(shells.n_centers_kind, TableCount::Kind::kExact) << shells.BriefReport();
  EXPECT_EQ(shells.n_centers_from, "shell") << shells.BriefReport();
  EXPECT_EQ(shells.n_centers, shells.shell.value);
  EXPECT_EQ(shells.n_centers_lattice, shells.shell_code);
  EXPECT_EQ(shells.shell_code, "E8-roots") << shells.BriefReport();
  EXPECT_EQ(shells.n_centers, 240);
  EXPECT_LT(shells.n_centers, eight.n_centers);
  EXPECT_EQ(shells.fewest.value, eight.fewest.value);
  // High dimensions: an estimate, and said so.
  const StudyRow high = ComputeStudyRow({24, 1.0, 2.0}, o);
  EXPECT_EQ(high.n_centers_kind, TableCount::Kind::kEstimate);
  EXPECT_NE(high.centered.method.find("estimate"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(StudyRowJson(high));
  EXPECT_EQ(j["exact"], false);
  for (const char* f : {"dim", "lattice", "ratio", "n_centers", "exact", "steady_bound",
                        "uncovered_bound_after_k", "lower_bound", "cfr_bound", "options"}) {
    EXPECT_TRUE(j.contains(f)) << f;
  }
}

// n_centers is the covering-table row's best with the shell covers, and the
// best of the row's other counts without them (study.h). Hand-made table
// rows, their shell and best derived as ComputeCoveringTableRow derives
// them; the oracle is the rule of table.h applied by hand to each row: the
// smallest exact count, else the smallest estimate, the refined count only
// for n <= 3, ties to the first of centred, optimised, fewest, shell,
// refined. The shell counts are closed forms (shell_cover.h): in 3-D at
// R/eps = 1.1 the octahedron's 6 centres (reach 1/sqrt(2/3) = 1.22), in
// 24-D at 1.02 the cross-polytope's 48 (reach 1/sqrt(23/24) = 1.0215); in
// 2-D at R/eps = 2, 5-D at 1.3 and 24-D at 1.05 no certified code reaches
// (the square and the D5 and D24 roots reach sqrt(2), 1/sin(50.8 deg) = 1.29
// and 1.0445).
TEST(StudyTest, CenterCountIsTheTablesBestWithTheShellToggle) {
  auto count = [](std::int64_t value, bool exact) {
    TableCount c;
    c.kind = exact ? TableCount::Kind::kExact : TableCount::Kind::kEstimate;
    c.value = value;
    return c;
  };
  TableCount none;
  none.kind = TableCount::Kind::kNotComputed;
  struct Case {
    int dim;
    double ratio;
    TableCount centered, optimized, fewest, refined;
    const char* fewest_lattice;
    // Expected with the shell covers and without: count, exact, from, lattice.
    std::int64_t on;
    bool on_exact;
    const char* on_from;
    const char* on_lattice;
    std::int64_t off;
    bool off_exact;
    const char* off_from;
    const char* off_lattice;
  };
  const Case cases[] = {
      // The shell wins; without it the optimised count.
      {3, 1.1, count(11, true), count(8, true), count(11, true), none, "L", 6, true, "shell",
       "cross-polytope", 8, true, "optimized", "L"},
      // A tie with the shell goes to the lattice count before it.
      {3, 1.1, count(6, true), count(6, true), count(6, true), none, "L", 6, true, "centered", "L",
       6, true, "centered", "L"},
      // The fewest count of the row's own lattice is its centred count.
      {5, 1.3, count(90, true), none, count(90, true), none, "L", 90, true, "centered", "L", 90,
       true, "centered", "L"},
      // Another lattice's exact count beats a smaller estimate.
      {5, 1.3, count(50, false), none, count(83, true), none, "M", 83, true, "fewest", "M", 83,
       true, "fewest", "M"},
      // The refined count competes in 2-D ...
      {2, 2.0, count(13, true), count(12, true), count(13, true), count(9, true), "L", 9, true,
       "refined", "L", 9, true, "refined", "L"},
      // ... and not above 3-D, where its certificate is sampled.
      {5, 1.3, count(90, true), count(88, true), count(90, true), count(9, true), "L", 88, true,
       "optimized", "L", 88, true, "optimized", "L"},
      // Estimates only: the exact shell, or without it the smallest estimate.
      {24, 1.02, count(100'000'000, false), none, count(60'000'000, false), none, "M", 48, true,
       "shell", "cross-polytope", 60'000'000, false, "fewest", "M"},
      // Nothing computed, beyond every shell code's reach (Leech's 1.2245).
      {24, 1.3, none, none, none, none, "", 0, false, "", "", 0, false, "", ""},
  };
  for (const Case& c : cases) {
    CoveringTableRow t;
    t.dim = c.dim;
    t.ratio = c.ratio;
    t.lattice = "L";
    t.centered = c.centered;
    t.optimized = c.optimized;
    t.fewest = c.fewest;
    t.fewest_lattice = c.fewest_lattice;
    t.refined = c.refined;
    spherecover::internal::DeriveCertifiedCounts(&t);
    for (bool shell_covers : {true, false}) {
      SCOPED_TRACE(std::to_string(c.dim) + "-D at " + std::to_string(c.ratio) + ", best_method " +
                   t.best_method + (shell_covers ? ", with" : ", without") + " the shell covers");
      StudyRow row;
      internal::SetCenterCount(t, shell_covers, &row);
      const bool computed = shell_covers ? c.on_from[0] != '\0' : c.off_from[0] != '\0';
      EXPECT_EQ(row.n_centers, shell_covers ? c.on : c.off);
      EXPECT_EQ(row.n_centers_kind, !computed ? TableCount::Kind::kNotComputed
                                    : (shell_covers ? c.on_exact : c.off_exact)
                                        ? TableCount::Kind::kExact
                                        : TableCount::Kind::kEstimate);
      EXPECT_EQ(row.n_centers_from, shell_covers ? c.on_from : c.off_from);
      EXPECT_EQ(row.n_centers_lattice, shell_covers ? c.on_lattice : c.off_lattice);
    }
  }
  // A best_method that names none of the row's counts is an internal error.
  CoveringTableRow t;
  t.dim = 3;
  t.ratio = 2.0;
  t.lattice = "L";
  t.centered = count(20, true);
  spherecover::internal::DeriveCertifiedCounts(&t);
  t.best_method = "lattice:M:centered";
  StudyRow row;
  EXPECT_THROW(internal::SetCenterCount(t, true, &row), std::logic_error);
}

TEST(StudyTest, RowsAreDeterministicApartFromSeconds) {
  auto strip = [](const std::string& s) {
    nlohmann::json j = nlohmann::json::parse(s);
    for (auto it = j.begin(); it != j.end();) {
      const std::string key = it.key();
      if (key.size() >= 8 && key.compare(key.size() - 8, 8, "_seconds") == 0)
        it = j.erase(it);
      else
        ++it;
    }
    return j.dump();
  };
  const StudyRow a = ComputeStudyRow({5, 0.3, 0.5}, Small());
  const StudyRow b = ComputeStudyRow({5, 0.3, 0.5}, Small());
  EXPECT_EQ(strip(StudyRowJson(a)), strip(StudyRowJson(b)));
  EXPECT_EQ(strip(BudgetResultJson(LargestRatioWithinBudget(4, 50, Small()))),
            strip(BudgetResultJson(LargestRatioWithinBudget(4, 50, Small()))));
}

// The refined part: in 2-D and 3-D, B balls of the refinement's radius r
// cover the unit ball, so r_B = 1/r, beyond the lattice and shell parts at
// small B. Oracles: the proven disk-covering optimum r_5 = 0.609382
// (Bezdek 1983; Nurmela and Ostergard 2000) bounds 1/r from above in 2-D; in
// 3-D the octahedron and the cube reach sqrt(3/2), and r_B^n <= B (volume).
// The cover is rebuilt and its centres, scaled by r_B, checked independently
// of the certifier: no sampled point of B(0, r_B) is farther than eps = 1
// from its nearest centre. Small B and few starts: the 3-D search runs some
// 40 times slower under the sanitizers.
TEST(StudyTest, BudgetRowsInTwoAndThreeDimensionsUseTheRefinedCover) {
  struct Case {
    int n;
    std::int64_t budget;
  };
  for (const Case& c : {Case{2, 5}, Case{3, 8}}) {
    StudyOptions o = Small();
    o.table.refine_max_dim = 3;
    o.table.refine_max_count = static_cast<int>(c.budget);
    o.table.refine_starts = c.n == 2 ? 10 : 5;
    o.table.refine_hops = c.n == 2 ? 20 : 10;
    const BudgetResult r = LargestRatioWithinBudget(c.n, c.budget, o);
    ASSERT_EQ(r.from, "refined") << r.method;
    EXPECT_TRUE(r.exact) << r.method;
    EXPECT_EQ(r.max_ratio, r.refined_max_ratio);
    EXPECT_EQ(r.count_at_max_ratio, c.budget);
    EXPECT_GT(r.max_ratio, std::max(r.lattice_max_ratio, r.shell_max_ratio));
    EXPECT_GT(r.count_above, c.budget) << r.method;
    EXPECT_LE(std::pow(r.max_ratio, c.n), static_cast<double>(c.budget));
    if (c.n == 2) {
      EXPECT_LE(r.max_ratio, 1.0 / 0.609382 + 1e-5);
    } else {
      EXPECT_GT(r.max_ratio, std::sqrt(1.5) + 0.1);
    }
    RefineOptions ro;
    ro.starts = o.table.refine_starts;
    ro.hops = o.table.refine_hops;
    ro.seed = o.table.seed;
    const RefineSummary s = MinimalCoveringRadius(c.n, static_cast<int>(c.budget), ro);
    const Eigen::MatrixXd centres = s.cover.centers * r.max_ratio;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> unit;
    double worst = 0.0;
    for (int k = 0; k < 100000; ++k) {
      Eigen::VectorXd y(c.n);
      for (int i = 0; i < c.n; ++i) y[i] = gauss(rng);
      // Uniform in the ball, with every tenth point on its sphere.
      y *= r.max_ratio * (k % 10 == 0 ? 1.0 : std::pow(unit(rng), 1.0 / c.n)) / y.norm();
      worst = std::max(worst, (centres.colwise() - y).colwise().norm().minCoeff());
    }
    EXPECT_LE(worst, 1.0 + 1e-9) << "n = " << c.n;
    // Above the count limit the refined part does not run.
    StudyOptions fewer = o;
    fewer.table.refine_max_count = static_cast<int>(c.budget) - 1;
    const BudgetResult off = LargestRatioWithinBudget(c.n, c.budget, fewer);
    EXPECT_NE(off.from, "refined");
    EXPECT_EQ(off.refined_max_ratio, 0.0);
  }
}

// BudgetRefinedPartRuns is the rule LargestRatioWithinBudget applies (and
// the program's reuse of stored budget rows): where it says so the refined
// part runs and, for these small budgets, gives a certified cover of B
// centres (refined_count = B); elsewhere none, whatever the refinement's
// settings.
TEST(StudyTest, BudgetRefinedPartRunsWhereTheSearchRunsIt) {
  struct Case {
    int n;
    std::int64_t budget;
    int refine_max_dim;
    int refine_max_count;
    bool runs;
  };
  for (const Case& c : {Case{2, 5, 3, 5, true}, Case{3, 8, 3, 8, true}, Case{3, 8, 4, 30, true},
                        Case{4, 8, 4, 30, false}, Case{1, 2, 4, 30, false}, Case{3, 9, 3, 8, false},
                        Case{3, 8, 2, 8, false}, Case{2, 5, 1, 5, false}}) {
    StudyOptions o = Small();
    o.table.refine_max_dim = c.refine_max_dim;
    o.table.refine_max_count = c.refine_max_count;
    o.table.refine_starts = c.n == 2 ? 10 : 5;
    o.table.refine_hops = c.n == 2 ? 20 : 10;
    const std::string what = "n = " + std::to_string(c.n) + ", B = " + std::to_string(c.budget) +
                             ", refine_max_dim = " + std::to_string(c.refine_max_dim) +
                             ", refine_max_count = " + std::to_string(c.refine_max_count);
    EXPECT_EQ(BudgetRefinedPartRuns(c.n, c.budget, o), c.runs) << what;
    const BudgetResult r = LargestRatioWithinBudget(c.n, c.budget, o);
    EXPECT_EQ(r.refined_count, c.runs ? c.budget : 0) << what << ": " << r.method;
    EXPECT_EQ(r.refined_max_ratio > 0.0, c.runs) << what << ": " << r.method;
  }
}

TEST(StudyTest, BudgetSearchBracketsTheLargestAdmissibleRatio) {
  const StudyOptions o = Small();
  for (int n : {2, 3, 4}) {
    for (std::int64_t B : {10, 100}) {
      const BudgetResult r = LargestRatioWithinBudget(n, B, o);
      ASSERT_TRUE(r.exact) << r.BriefReport();
      // The result is the larger of the lattice and the shell part.
      EXPECT_EQ(r.max_ratio, std::max(r.lattice_max_ratio, r.shell_max_ratio)) << r.BriefReport();
      EXPECT_EQ(r.from, r.shell_max_ratio > r.lattice_max_ratio ? "shell" : "lattice");
      EXPECT_LE(r.count_at_max_ratio, B);
      EXPECT_GT(r.count_above, B) << r.BriefReport();
      EXPECT_LE(r.ratio_above - r.max_ratio, o.budget_tolerance * r.ratio_above);
      // The rigorous bound: r_B^n <= N(r_B) <= B.
      EXPECT_LE(std::pow(r.max_ratio, n), static_cast<double>(B));
      // The lattice part. r_B = 1 (one ball) when the lattice cover just
      // above R = eps already exceeds B (n = 3, B = 10: 15 centres); else
      // the bracket is inside. Independent recount with CountLatticeCover at
      // both ends: the chosen lattice fits the budget at its r_B, and just
      // above it NO certified lattice of the dimension does (the search
      // keeps the largest r_B).
      Ball ball;
      ball.center = Eigen::VectorXd::Zero(n);
      LatticeCoverOptions lo;
      ball.radius = r.lattice_max_ratio;
      if (r.lattice_max_ratio > 1.0) {
        EXPECT_LE(CountLatticeCover(ball, 1.0, Catalog::Default().Get(r.lattice), lo).count, B);
      }
      ball.radius = r.lattice_max_ratio * (1 + 2 * o.budget_tolerance);
      for (const LatticeCandidate& c : RankLatticesByCount(ball, 1.0, Catalog::Default(), lo)) {
        EXPECT_GT(c.count.count, B) << c.lattice->name() << ", " << r.BriefReport();
      }
      EXPECT_NE(r.method.find("certified catalog lattices of dimension"), std::string::npos);
      // The shell part: the design really covers its ratio (built, and in
      // 2-D and 3-D checked exactly by the independent certifier), and no
      // design of at most B centres reaches beyond it.
      EXPECT_LE(r.shell_count, B);
      ball.radius = r.shell_max_ratio;
      const BallCover cover = MakeShellCover(ball, 1.0);
      EXPECT_LE(cover.count(), B);
      if (r.from == "shell") {
        EXPECT_EQ(cover.count(), r.count_at_max_ratio);
      }
      if (n <= 3) {
        const Certificate exact = CertifyExact(cover);
        EXPECT_TRUE(exact.covered) << exact.max_gap;
        EXPECT_LE(exact.max_gap, 1.0 + 1e-9);
      }
      const auto beyond = PlanShellCover(n, r.shell_max_ratio * (1 + 2 * o.budget_tolerance));
      if (beyond) {
        EXPECT_GT(beyond->count(), B) << beyond->name();
      }
    }
  }
  // More budget, larger ratio.
  EXPECT_LT(LargestRatioWithinBudget(3, 10, o).max_ratio,
            LargestRatioWithinBudget(3, 100, o).max_ratio);
  // 3-D, B = 10: the octahedron (6 centres) covers R/eps up to
  // 1/sin(arccos(1/sqrt 3)) = sqrt(3/2) (its deep holes are the cube's
  // vertex directions, at cos = 1/sqrt 3 from the nearest vertex), while the
  // lattice cover just above R = eps already has 15 centres.
  const BudgetResult three = LargestRatioWithinBudget(3, 10, o);
  EXPECT_EQ(three.from, "shell");
  EXPECT_NEAR(three.max_ratio, std::sqrt(1.5), 1e-9);
  EXPECT_EQ(three.lattice_max_ratio, 1.0);
  // High dimensions: the lattice part is estimated, and marked; the
  // estimate Theta (R + t)^n is >= R^n (thickness >= 1, t > 0). The shells
  // reach further. Independent bracket: the cross-polytope (40 <= 1000
  // centres, deep hole (1, ..., 1)/sqrt n at cos 1/sqrt n) reaches
  // 1/sqrt(1 - 1/n), and the roots of D20 (760) cannot reach beyond
  // 1/sqrt(1 - 2/n): the direction (1, ..., 1)/sqrt n is at cos sqrt(2/n)
  // from each of them.
  const BudgetResult high = LargestRatioWithinBudget(20, 1000, o);
  EXPECT_FALSE(high.exact);
  EXPECT_LE(std::pow(high.lattice_max_ratio, 20), 1000.0);
  EXPECT_EQ(high.from, "shell") << high.BriefReport();
  EXPECT_GE(high.max_ratio, 1.0 / std::sqrt(1.0 - 1.0 / 20) - 1e-12);
  EXPECT_LE(high.max_ratio, 1.0 / std::sqrt(1.0 - 2.0 / 20) + 1e-12);
  EXPECT_EQ(high.count_at_max_ratio, high.shell_count);
  // Off, the shells do not compete.
  StudyOptions lattice_only = o;
  lattice_only.shell_covers = false;
  const BudgetResult off = LargestRatioWithinBudget(3, 10, lattice_only);
  EXPECT_EQ(off.from, "lattice");
  EXPECT_EQ(off.shell_code, "");
  EXPECT_EQ(off.max_ratio, three.lattice_max_ratio);
}

TEST(StudyTest, ScreeningDecidesOnlyClearStepsAndKeepsTheBracket) {
  StudyOptions o = Small();
  o.budget_max_points = 300;  // estimates from a few hundred candidates on
  o.table.rank_lattices = false;
  for (const auto& [n, B] : {std::pair<int, std::int64_t>{7, 1000}, {9, 100000}}) {
    StudyOptions plain = o;
    plain.budget_screen_paths = 0;
    const BudgetResult a = LargestRatioWithinBudget(n, B, o);
    const BudgetResult b = LargestRatioWithinBudget(n, B, plain);
    ASSERT_FALSE(a.exact) << a.BriefReport();
    EXPECT_EQ(a.max_ratio, b.max_ratio) << a.BriefReport() << " vs " << b.BriefReport();
    EXPECT_EQ(a.ratio_above, b.ratio_above);
    EXPECT_EQ(a.count_at_max_ratio, b.count_at_max_ratio);
    EXPECT_EQ(a.count_above, b.count_above);
    EXPECT_LE(a.count_at_max_ratio, B);
    EXPECT_GT(a.count_above, B);
    EXPECT_NE(a.method.find("decided by a 200-descent screening estimate"), std::string::npos)
        << a.method;
    // ... and it did decide some steps.
    EXPECT_EQ(a.method.find(", 0 of its steps"), std::string::npos) << a.method;
    EXPECT_EQ(b.method.find("screening"), std::string::npos) << b.method;
    EXPECT_EQ(a.method.find("disagree"), std::string::npos) << a.method;
  }
}

TEST(StudyTest, TimedBoundIsTheSteadyBoundAtTheShortestHorizon) {
  // t = 1 ms, B = 100 on 10 cores: delta >= 10 ms, a = L delta.
  double a = 0.0;
  const double s = TimedMinSteadyBound(3.0, 100, 1e-3, 10, 2.0, &a);
  EXPECT_NEAR(a, 2.0 * 10 * 1e-3, 1e-15);
  EXPECT_DOUBLE_EQ(s, SteadyBoundOverMuL(a, 3.0));
  // Too slow: the horizon is so long that r_B <= e^a.
  EXPECT_TRUE(std::isinf(TimedMinSteadyBound(1.5, 100, 1.0, 1, 1.0)));
  EXPECT_DOUBLE_EQ(HorizonSeconds(130, 0.5, 64), 3 * 0.5);
  EXPECT_DOUBLE_EQ(HorizonSeconds(0, 0.5, 64), 0.0);
  EXPECT_THROW(HorizonSeconds(10, 0.5, 0), InvalidArgumentError);
  EXPECT_THROW(HorizonSeconds(10, -1.0, 2), InvalidArgumentError);
}

TEST(StudyTest, TheOneSidedRatioAndBoundAreTheTubeAtRateL) {
  // (S1') and (S2') against TubeRadius and SteadyStateBound at the rate
  // l = rho L in physical units, eps chosen by substitution; any sign of l.
  for (double rho : {1.0, 0.5, 0.25, 1e-9, 0.0, -0.5}) {
    for (double a : {0.05, 0.3, 1.0}) {
      for (double m : {0.0, 0.5, 2.0}) {
        const double L = 2.0, eps = 0.3, delta = a / L, mu = m * L * eps, l = rho * L;
        SCOPED_TRACE(testing::Message() << "rho " << rho << " a " << a << " m " << m);
        EXPECT_NEAR(StudyRatio(a, m, rho), TubeRadius(eps, mu, l, delta) / eps,
                    1e-12 * StudyRatio(a, m, rho));
      }
      for (double r : {1.01, 1.5, 4.0}) {
        const double bound = SteadyBoundOverMuL(a, r, rho);
        if (r <= std::exp(rho * a)) {
          EXPECT_TRUE(std::isinf(bound));
          continue;
        }
        // eps with R*/eps = r at rate l, mu = L = 1: r = e^x + expm1(x) / (l eps).
        const double l = rho, x = rho * a;
        const double eps = (l == 0.0 ? a : std::expm1(x) / l) / (r - std::exp(x));
        EXPECT_NEAR(SteadyStateBound(eps, 1.0, l, a) / eps, r, 1e-9 * r);
        EXPECT_NEAR(SteadyStateBound(eps, 1.0, l, a), bound, 1e-9 * bound);
      }
    }
  }
  // rho = 1 is (S1) and (S2).
  EXPECT_DOUBLE_EQ(StudyRatio(0.3, 0.5, 1.0), StudyRatio(0.3, 0.5));
  EXPECT_NEAR(SteadyBoundOverMuL(0.3, 2.0, 1.0), SteadyBoundOverMuL(0.3, 2.0), 1e-15);
  // The one-sided point: the same ratio at (rho a, m / rho), exactly for
  // rho = 1/2 (halving and doubling are exact).
  const StudyPoint p{5, 0.1, 0.25};
  const StudyPoint q = OneSidedStudyPoint(p, kStudySystemRateRatio);
  EXPECT_EQ(q.dim, 5);
  EXPECT_EQ(q.l_delta, 0.05);
  EXPECT_EQ(q.mu_ratio, 0.5);
  EXPECT_NEAR(StudyRatio(q.l_delta, q.mu_ratio), StudyRatio(0.1, 0.25, 0.5), 1e-15);
  EXPECT_THROW(OneSidedStudyPoint(p, 0.0), InvalidArgumentError);
  EXPECT_THROW(OneSidedStudyPoint(p, 1.5), InvalidArgumentError);
  EXPECT_THROW(OneSidedStudyPoint(StudyPoint{5, 0.1, 900.0}, 0.5), InvalidArgumentError);
  EXPECT_THROW(StudyRatio(0.1, 0.5, std::nan("")), InvalidArgumentError);
}

TEST(StudyTest, RepresentativeSystemHasTheOneSidedRateOneHalf) {
  // The logarithmic norm of the Jacobian, lambda_max((A + A') / 2), from
  // Eigen, and the sampling estimator of lipschitz.h on a box: both 1/2.
  for (int n : {2, 3, 6, 11}) {
    const System s = MakeStudySystem(n);
    Eigen::MatrixXd A, B;
    s.Linearize(Eigen::VectorXd::Constant(n, -0.4), Eigen::VectorXd::Constant(s.input_dim(), 0.7),
                &A, &B);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
    EXPECT_NEAR(eig.eigenvalues().maxCoeff(), kStudySystemRateRatio, 1e-12) << n;
    const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(
        s, Region::Box(Eigen::VectorXd::Constant(n, -1.0), Eigen::VectorXd::Constant(n, 1.0)), 64,
        3);
    EXPECT_NEAR(l.value, kStudySystemRateRatio, 1e-9) << n;
  }
}

TEST(StudyTest, RepresentativeSystemHasLipschitzOneAndTimesRun) {
  for (int n : {1, 2, 5, 24}) {
    const System s = MakeStudySystem(n);
    EXPECT_EQ(s.state_dim(), n);
    EXPECT_EQ(s.input_dim(), (n + 1) / 2);
    Eigen::MatrixXd A, B;
    s.Linearize(Eigen::VectorXd::Constant(n, 0.3), Eigen::VectorXd::Constant(s.input_dim(), 0.2),
                &A, &B);
    EXPECT_NEAR(A.norm() > 0 ? A.jacobiSvd().singularValues()[0] : 0.0, n > 1 ? 1.0 : 0.0, 1e-12);
  }
  StudyOptions o = Small();
  o.timing_samples = 2;
  const PolicyTiming t = TimeRepresentativePolicy(6, o);
  EXPECT_EQ(t.dim, 6);
  EXPECT_EQ(t.samples, 2);
  EXPECT_EQ(t.ocp_converged, 2) << t.ocp_report;
  EXPECT_GT(t.ocp_seconds, 0.0);  // a measurement: only its sign is asserted
  EXPECT_GE(t.ocp_max_seconds, t.ocp_min_seconds);
  EXPECT_EQ(t.ocp_variables, 10 * (6 + 3));
}

TEST(StudyTest, ArgumentsAreValidatedNamingTheField) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message([] { ComputeStudyRow({25, 0.1, 0.5}); }).find("dim = 25"), std::string::npos);
  EXPECT_NE(message([] { ComputeStudyRow({2, 0.0, 0.5}); }).find("l_delta = 0"), std::string::npos);
  EXPECT_NE(message([] {
              ComputeStudyRow({2, 0.1, -1.0});
            }).find("mu_ratio = -1"),
            std::string::npos);
  EXPECT_NE(message([] {
              ComputeStudyRow({2, 0.1, std::numeric_limits<double>::quiet_NaN()});
            }).find("mu_ratio = nan"),
            std::string::npos);
  EXPECT_NE(message([] { LargestRatioWithinBudget(2, 0); }).find("budget = 0"), std::string::npos);
  StudyOptions bad;
  bad.horizons = 0;
  EXPECT_NE(message([&] {
              ComputeStudyRow({2, 0.1, 0.5}, bad);
            }).find("horizons = 0"),
            std::string::npos);
  bad = StudyOptions{};
  bad.table.work_budget = -1;
  EXPECT_NE(message([&] {
              ComputeStudyRow({2, 0.1, 0.5}, bad);
            }).find("table.work_budget"),
            std::string::npos);
  bad = StudyOptions{};
  bad.budget_tolerance = 0.5;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("budget_tolerance = 0.5"), std::string::npos);
  bad = StudyOptions{};
  bad.budget_screen_paths = -1;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("budget_screen_paths = -1"), std::string::npos);
  EXPECT_THROW(MakeStudySystem(0), InvalidArgumentError);
}

}  // namespace study_test
}  // namespace spherecover::mpc
