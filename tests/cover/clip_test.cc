// Copyright 2026 The spherecover Authors.
// The clip test above 12 dimensions (lib/src/cover/lattice_cover.cc), where
// the cell is only a superset cut out by the shortest vectors and the
// near-point bound does most of the dropping. Checked against oracles that do
// not use the clip: a closed-form cube test for Z^n at offsets that are not
// lattice points, the nearest lattice point of sampled points of the ball
// (exact decoders), and counts from the lattices' known shells.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "cover/lattice_cover_internal.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"

namespace spherecover {
namespace clip_test {

using internal::CellGeometry;
using internal::ClipProblem;
using internal::ClipStats;

const Lattice& Get(const std::string& name) { return Catalog::Default().Get(name); }

// B(c, ratio * rho) with c = B t, at the lattice's own scale.
ClipProblem Problem(const CellGeometry& cell, double ratio, const Eigen::VectorXd& t) {
  ClipProblem p;
  p.cell = &cell;
  p.radius = ratio * cell.rho;
  p.offset = t;
  p.want_slack = false;
  return p;
}

Eigen::VectorXd RandomOffset(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd t(n);
  for (int i = 0; i < n; ++i) t[i] = u(rng);
  return t;
}

// Independent count for Z^n (basis I): the cell of k is the unit cube about
// k, which meets B(c, R) iff sum_i max(|k_i - c_i| - 1/2, 0)^2 <= R^2.
// Depth-first over the coordinates with the partial sum as the prune.
long long CubeCount(const Eigen::VectorXd& c, double r2, int i = 0, double used = 0.0) {
  if (i == c.size()) return 1;
  long long total = 0;
  const double reach = std::sqrt(r2 - used) + 0.5;
  for (auto k = static_cast<long long>(std::ceil(c[i] - reach));
       k <= static_cast<long long>(std::floor(c[i] + reach)); ++k) {
    const double gap = std::max(std::abs(static_cast<double>(k) - c[i]) - 0.5, 0.0);
    if (used + gap * gap <= r2) total += CubeCount(c, r2, i + 1, used + gap * gap);
  }
  return total;
}

TEST(ClipTest, CubeCountsOfZnAtRandomOffsetsAbove12Dimensions) {
  // Z^n's shortest vectors are all its Voronoi-relevant vectors, so the
  // superset is the exact cube and the clip must equal the cube count: a
  // wrong drop by the near-point bound would show as a smaller count.
  std::mt19937_64 rng(20261215);
  for (const int n : {13, 14}) {
    const Lattice& lattice = Get("Z" + std::to_string(n));
    ASSERT_TRUE(lattice.basis().isApprox(Eigen::MatrixXd::Identity(n, n)));
    const CellGeometry cell = internal::MakeCellGeometry(lattice);
    EXPECT_FALSE(cell.exact_cell);
    std::int64_t near_drops = 0;
    for (int trial = 0; trial < 4; ++trial) {
      const double ratio = trial % 2 == 0 ? 0.2 : 0.3;
      const ClipProblem problem = Problem(cell, ratio, RandomOffset(n, rng));
      std::int64_t kept = 0;
      const ClipStats stats =
          internal::Clip(problem, 10'000'000, [&](const IntVector&) { ++kept; });
      ASSERT_FALSE(stats.over_budget);
      EXPECT_EQ(kept, CubeCount(problem.offset, problem.radius * problem.radius))
          << "n = " << n << ", R/eps = " << ratio << ", trial " << trial;
      near_drops += stats.near_drops;
    }
    EXPECT_GT(near_drops, 0) << "n = " << n << ": the near-point bound never fired";
  }
}

TEST(ClipTest, KeepsTheNearestLatticePointOfSampledPoints) {
  // Soundness where no closed form exists: every point x of the ball lies in
  // the cell of its nearest lattice point, which the clip must keep.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const std::string name : {"A16*", "Leech"}) {
    const Lattice& lattice = Get(name);
    const int n = lattice.dim();
    const CellGeometry cell = internal::MakeCellGeometry(lattice);
    const auto decoder = MakeDecoder(lattice);
    const ClipProblem problem = Problem(cell, name == "Leech" ? 0.3 : 0.5, RandomOffset(n, rng));
    std::set<std::vector<long long>> kept;
    const ClipStats stats = internal::Clip(problem, 10'000'000, [&](const IntVector& k) {
      kept.insert(std::vector<long long>(k.data(), k.data() + k.size()));
    });
    ASSERT_FALSE(stats.over_budget);
    EXPECT_GT(stats.cut_drops, 0) << name << ": the cutting planes never dropped";
    const Eigen::VectorXd c = cell.basis * problem.offset;
    for (int s = 0; s < 3000; ++s) {
      Eigen::VectorXd d(n);
      for (int i = 0; i < n; ++i) d[i] = g(rng);
      d.normalize();
      // Half on the sphere, where the neighbours' cells are met.
      const double r = problem.radius * (s % 2 == 0 ? 1.0 : std::pow(u(rng), 1.0 / n));
      const Eigen::VectorXd x = c + r * d;
      const Eigen::VectorXd k =
          cell.basis.triangularView<Eigen::Upper>().solve(decoder->Closest(x));
      std::vector<long long> key(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) key[static_cast<std::size_t>(i)] = std::llround(k[i]);
      ASSERT_TRUE(kept.count(key)) << name << ": sample " << s << " at distance " << r
                                   << " from the centre lies in a dropped cell";
    }
  }
}

TEST(ClipTest, SupersetWithCuttingPlanesEqualsTheExactCellUpTo8Dimensions) {
  // The same clip with the cell forced to the superset path (shortest
  // vectors, near-point bound, cutting planes with the decoder) must keep
  // exactly what the exact cell (all Voronoi-relevant vectors) keeps: the
  // cuts keep a point only with a witness of V(p) in the ball.
  std::mt19937_64 rng(1215);
#ifdef SPHERECOVER_INSTRUMENTED
  // Under the sanitizers A8*'s exact cell (9! vertices) and clips took most
  // of the test's 37 s (fresh-clone CI of 07093d4); E8 keeps the 8-D case.
  const std::vector<std::string> names = {"A4*", "D5", "E6*", "E7*", "E8"};
#else
  const std::vector<std::string> names = {"A4*", "D5", "E6*", "E7*", "E8", "A8*"};
#endif
  for (const std::string& name : names) {
    const Lattice& lattice = Get(name);
    const int n = lattice.dim();
    const CellGeometry exact = internal::MakeCellGeometry(lattice);
    const CellGeometry superset = internal::MakeCellGeometry(lattice, /*max_exact_dim=*/0);
    ASSERT_TRUE(exact.exact_cell);
    ASSERT_FALSE(superset.exact_cell);
    std::int64_t cut_drops = 0;
    for (int trial = 0; trial < 6; ++trial) {
      const double ratio = 0.3 + 0.4 * trial;
      const Eigen::VectorXd t = trial == 0 ? Eigen::VectorXd::Zero(n) : RandomOffset(n, rng);
      std::int64_t a = 0, b = 0;
      internal::Clip(Problem(exact, ratio, t), 10'000'000, [&](const IntVector&) { ++a; });
      const ClipStats s =
          internal::Clip(Problem(superset, ratio, t), 10'000'000, [&](const IntVector&) { ++b; });
      EXPECT_EQ(b, a) << name << ", R/eps = " << ratio << ", trial " << trial;
      cut_drops += s.cut_drops;
    }
    // (D5's and E8's shortest vectors are all their relevant vectors, so
    // there the superset is the cell and no cut is needed.)
    if (name[0] != 'D' && name != "E8") {
      EXPECT_GT(cut_drops, 0) << name;
    }
  }
}

// Literature oracles for centred covers (Conway & Sloane, SPLAG, ch. 4 §6.6
// and §11, Table 1.2). Below half the minimal distance the ball lies in its
// centre's own cell: one ball. Just above it, the cells of the minimal-vector
// neighbours are met and no other (their midpoints are on the facets, the
// next shell is more than 2R away).
TEST(ClipTest, CentredCountsFromTheShellsOfLeechAndAnStar) {
  Ball ball;
  // Leech at covering radius 1: minimal length 1 (norm 4 against covering
  // radius sqrt 2 at the standard scale), so r_in = 1/sqrt 2; the next shell
  // (norm 6) has length sqrt 3, and 196,560 minimal vectors.
  const Lattice& leech = Get("Leech");
  ball.center = Eigen::VectorXd::Zero(24);
  ball.radius = 0.7;
  EXPECT_EQ(MakeLatticeCover(ball, 1.0, leech).count(), 1);
  // A_n*: 2(n + 1) minimal vectors of norm n/(n+1), the next shell of norm
  // 2(n-1)/(n+1), covering radius^2 n(n+2)/(12(n+1)).
  for (const int n : {13, 16, 20}) {
    const double rho = std::sqrt(n * (n + 2.0) / (12.0 * (n + 1)));
    const double r_in = std::sqrt(n / (n + 1.0)) / 2 / rho;
    const double next = std::sqrt(2.0 * (n - 1) / (n + 1)) / 2 / rho;
    ASSERT_LT(r_in, next);
    ball.center = Eigen::VectorXd::Zero(n);
    ball.radius = (r_in + next) / 2;
    const Lattice& lattice = Get("A" + std::to_string(n) + "*");
    EXPECT_EQ(MakeLatticeCover(ball, 1.0, lattice).count(), 1 + 2 * (n + 1)) << "n = " << n;
    ball.radius = 0.99 * r_in;
    EXPECT_EQ(MakeLatticeCover(ball, 1.0, lattice).count(), 1) << "n = " << n;
  }
}

// The sampled descent of the enumeration tree against the enumeration itself,
// at the centre and at a random offset: both the kept count and the
// candidates lie within 4 standard errors, and the errors are a few percent.
// The large ratios have levels of many children, which are drawn from the
// continuous heuristic (lattice_cover.cc).
TEST(SampleClipTest, AgreesWithTheEnumerationWithinItsStandardError) {
  struct Case {
    const char* name;
    double ratio;
  };
  std::mt19937_64 rng(11);
#ifdef SPHERECOVER_INSTRUMENTED
  // Under the sanitizers (26 s for all eight cases in the fresh-clone CI of
  // 07093d4) one case of each kind: the enumerated descent, and levels of
  // more than 32 children drawn from the continuous heuristic.
  const std::vector<Case> cases = {Case{"E7*", 1.5}, Case{"Z3", 60.0}};
#else
  const std::vector<Case> cases = {Case{"A7*", 3.0}, Case{"SC8", 1.5}, Case{"A9*", 2.0},
                                   Case{"Z5", 4.0}, Case{"E7*", 1.5},
                                   // Levels of more than 32 children: the continuous draw.
                                   Case{"Z3", 60.0}, Case{"D4", 16.0}, Case{"hexagonal", 300.0}};
#endif
  for (const Case& c : cases) {
    const Lattice& l = Get(c.name);
    const CellGeometry cell = internal::MakeCellGeometry(l);
    for (bool centred : {true, false}) {
      SCOPED_TRACE(std::string(c.name) + (centred ? " centred" : " offset"));
      const Eigen::VectorXd t =
          centred ? Eigen::VectorXd::Zero(l.dim()) : RandomOffset(l.dim(), rng);
      const ClipProblem p = Problem(cell, c.ratio, t);
      std::int64_t kept = 0;
      const ClipStats stats = internal::Clip(p, 50'000'000, [&](const IntVector&) { ++kept; });
      ASSERT_FALSE(stats.over_budget);
      const internal::SampledClip s = internal::SampleClip(p, 10000, 1);
      EXPECT_EQ(s.paths, 10000);
      EXPECT_LT(s.kept_se, 0.03 * static_cast<double>(kept));
      EXPECT_LE(std::abs(s.kept - static_cast<double>(kept)), 4 * s.kept_se)
          << s.kept << " vs " << kept;
      EXPECT_LE(std::abs(s.candidates - static_cast<double>(stats.candidates)), 4 * s.candidates_se)
          << s.candidates << " vs " << stats.candidates;
      // Deterministic for the seed.
      EXPECT_EQ(internal::SampleClip(p, 10000, 1).kept, s.kept);
    }
  }
}

// In 24 dimensions, where nothing can be enumerated, the candidates of a
// centred clip are the Leech vectors of norm <= (R + rho)^2, whose numbers
// are the coefficients of its theta series (SPLAG ch. 4 sec. 11; OEIS
// A008408): 1, 196560, 16773120, 398034000, 4629381120, 34417656000 of
// norms 0, 4, ..., 12 (minimal norm 4, rho^2 = 2). At R/eps = 1.5,
// (R + rho)^2 = 12.5: 39,462,040,801 candidates.
TEST(SampleClipTest, LeechCandidatesMatchTheThetaSeries) {
  const Lattice& l = Get("Leech");
  ASSERT_DOUBLE_EQ(l.covering_radius()->squared, 2.0);
  const CellGeometry cell = internal::MakeCellGeometry(l);
  const ClipProblem p = Problem(cell, 1.5, Eigen::VectorXd::Zero(24));
  const internal::SampledClip s = internal::SampleClip(p, 500, 1);
  const double theta = 1.0 + 196560.0 + 16773120.0 + 398034000.0 + 4629381120.0 + 34417656000.0;
  EXPECT_LT(s.candidates_se, 0.04 * theta);
  EXPECT_LE(std::abs(s.candidates - theta), 4 * s.candidates_se) << s.candidates << " vs " << theta;
  // Every kept cell is a candidate's.
  EXPECT_LE(s.kept, s.candidates);
  EXPECT_GT(s.kept, 0.5 * theta);
}

// The kept cells themselves, where the theta series gives their number
// exactly: scaled so that rho = eps = sqrt 2, the cell of a vector v of norm
// 8 contains v/2 (|v/2|^2 = 2, and no lattice point is nearer: |w|^2 >= v.w
// for w != 0, since |v - w|^2 >= 4), which is at distance eps from the
// centre, so it meets every ball of radius R > eps; the cell of a vector of
// norm >= 10 stays at least sqrt 10 - sqrt 2 = (sqrt 5 - 1) eps away. For
// 1 < R/eps < sqrt 5 - 1 = 1.236 the centred cover therefore has exactly
// 1 + 196560 + 16773120 + 398034000 = 415,003,681 cells, and an estimate of
// the clip's count must find them (a conservative clip could only add to
// them, an exact one cannot).
TEST(SampleClipTest, LeechKeptCellsMatchTheThetaSeriesBelowSqrt5Minus1) {
  const Lattice& l = Get("Leech");
  const CellGeometry cell = internal::MakeCellGeometry(l);
  const double exact = 1.0 + 196560.0 + 16773120.0 + 398034000.0;
  for (double ratio : {1.05, 1.2}) {
    const ClipProblem p = Problem(cell, ratio, Eigen::VectorXd::Zero(24));
    const internal::SampledClip s = internal::SampleClip(p, 1000, 2);
    std::printf("R/eps = %.2f: %.6g +- %.3g (%.2f standard errors from %.0f)\n", ratio, s.kept,
                s.kept_se, (s.kept - exact) / s.kept_se, exact);
    EXPECT_LT(s.kept_se, 0.04 * exact) << ratio;
    EXPECT_LE(std::abs(s.kept - exact), 4 * s.kept_se)
        << "R/eps = " << ratio << ": " << s.kept << " +- " << s.kept_se << " vs " << exact;
  }
}

}  // namespace clip_test
}  // namespace spherecover
