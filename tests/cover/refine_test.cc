// Copyright 2026 The spherecover Authors.
// The refinement against the literature (CONTRIBUTING.md, "Tests").
//
// Oracle: best known radii r_N of N equal disks covering the unit disk, as
// published, NOT values produced by this code. Source: the table of the
// Wikipedia article "Disk covering problem"
// (https://en.wikipedia.org/wiki/Disk_covering_problem, also mirrored at
// https://en-academic.com/dic.nsf/enwiki/5018723), which collects the
// results of Zahn (1962), Bezdek (N = 5, 6; 1983/84), Fejes Toth (N = 8-10)
// and Nurmela & Ostergard ("Covering a disk with equal circles", 2000),
// and cites E. Friedman's "Circles Covering Circles" and S. R. Finch,
// "Mathematical Constants" (2003), sec. 2.2. The values are printed there
// truncated to six decimals ("0.609382..."), so the true value lies in
// [v, v + 1e-6). Exact cases: r_1 = r_2 = 1, r_3 = sqrt(3)/2,
// r_4 = sqrt(2)/2, r_7 = 1/2, r_9 = 0.414213... (= sqrt(2) - 1).
//
// N = 11 and 12 in that table are 1 / R for E. Friedman's truncated R
// (1 / 2.631 = 0.380083, 1 / 2.769 = 0.361141), so they are upper bounds on
// the records, not the records themselves; this code's radii lie inside the
// interval that Friedman's R allows (see kTan below).
//
// N = 13..25: E. Friedman, "Circles Covering Circles"
// (https://erich-friedman.github.io/packing/circovcir/), the records found
// by Jeremy Tan (2018), given as the radius R of the largest circle that N
// unit circles cover, truncated to three decimals ("2.884+"), so the record
// r_N = 1 / R_true lies in (1 / (R + 0.001), 1 / R]. Exact there: N = 19,
// R = sqrt(13), and N = 25, R = sqrt(6) + sqrt(3).
// N = 26..30: no published value was found with the tools available to this
// work, so those N are only checked for validity (slow sweep).
#include "spherecover/cover/refine.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/lattice/catalog.h"

namespace spherecover {
namespace refine_test {

struct Published {
  int n;
  double r;  // truncated to 6 decimals unless exact
  bool exact;
};

const Published kPublished[] = {
    {1, 1.0, true},
    {2, 1.0, true},
    {3, 0.86602540378443865, true},  // sqrt(3)/2
    {4, 0.70710678118654752, true},  // sqrt(2)/2
    {5, 0.609382, false},
    {6, 0.555905, false},
    {7, 0.5, true},
    {8, 0.445041, false},
    {9, 0.414213, false},
    {10, 0.394930, false},
    {11, 0.380083, false},
    {12, 0.361141, false},
};

// Tan's records (Friedman's page): R truncated to 3 decimals unless exact.
struct TanRecord {
  int n;
  double big_r;
  bool exact;
};
const TanRecord kTan[] = {
    {13, 2.884, false},
    {14, 3.014, false},
    {15, 3.143, false},
    {16, 3.244, false},
    {17, 3.349, false},
    {18, 3.446, false},
    {19, 3.6055512754639893, true},  // sqrt(13)
    {20, 3.692, false},
    {21, 3.804, false},
    {22, 3.948, false},  //
    {23, 4.000, false},
    {24, 4.076, false},              //
    {25, 4.1815405503520555, true},  // sqrt(6) + sqrt(3)
};

// Largest nearest-centre distance over a (2m+1)^2 grid of the unit disk
// plus 8m points of the circle: a brute-force lower bound on the gap.
double SampledGap(const Eigen::MatrixXd& c, int m) {
  double g = 0.0;
  auto eval = [&](double x, double y) {
    double best = 1e300;
    for (int i = 0; i < c.cols(); ++i) {
      best = std::min(best, std::hypot(x - c(0, i), y - c(1, i)));
    }
    g = std::max(g, best);
  };
  for (int a = -m; a <= m; ++a) {
    for (int b = -m; b <= m; ++b) {
      const double x = static_cast<double>(a) / m, y = static_cast<double>(b) / m;
      if (x * x + y * y <= 1.0) eval(x, y);
    }
  }
  for (int t = 0; t < 8 * m; ++t) {
    const double th = 2.0 * 3.14159265358979323846 * t / (8 * m);
    eval(std::cos(th), std::sin(th));
  }
  return g;
}

// Reached within the table's precision: not worse than the published value
// (plus the truncation) and not (implausibly) better than it.
// Shared by both record tables: a radius below the record's range must
// survive an independent brute-force check (nearest centre on a fine grid),
// and the reported radius is the certified gap of the returned centres,
// which an independent re-certification agrees with.
void ExpectCertifiedCover(int n, double below, const char* what, const RefineSummary& s) {
  if (s.radius < below) {
    std::printf("  N = %d: %.9f is below %s\n", n, s.radius, what);
    EXPECT_LE(SampledGap(s.cover.centers, 1500), s.radius * (1 + 1e-12)) << "N = " << n;
  }
  EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
  EXPECT_EQ(s.cover.count(), n);
  EXPECT_DOUBLE_EQ(s.radius, s.cover.certificate.max_gap);
  const Certificate again = CertifyExact(s.cover);
  EXPECT_TRUE(again.covered) << BriefReport(again, s.cover.eps);
  EXPECT_NEAR(again.max_gap, s.radius, 1e-12);
}

void ExpectMatchesPublished(const Published& p, const RefineSummary& s) {
  const double hi = p.exact ? p.r * (1 + 1e-9) : p.r + 1e-6 + 1e-9;
  const double lo = p.exact ? p.r * (1 - 1e-9) : p.r - 1e-9;
  EXPECT_LE(s.radius, hi) << "N = " << p.n << ": " << s.BriefReport();
  if (p.exact) {
    EXPECT_GE(s.radius, lo) << "N = " << p.n << ": " << s.BriefReport();
  }
  // Below the tabulated value: for N = 11 and 12 the table's entry is an
  // upper bound (1 / Friedman's truncated R, see the file comment), so this
  // is not a failure, but it must survive the brute-force check.
  ExpectCertifiedCover(p.n, lo, "the tabulated value", s);
}

TEST(RefineDisk, ReachesPublishedRadiiUpTo12) {
  RefineOptions options;
  options.seed = 1;
  if (const char* e = std::getenv("REFINE_STARTS")) options.starts = std::atoi(e);
  for (const Published& p : kPublished) {
#ifdef SPHERECOVER_INSTRUMENTED
    // Under the sanitizers N <= 7: the multi-start, the Chebyshev iteration,
    // the polish and the hops all run (95 s instrumented for N <= 9 at
    // 11c7d71; N = 8 and 9 took half of it). The Release suite runs all.
    if (p.n > 7) break;
#endif
    const auto t0 = std::chrono::steady_clock::now();
    const RefineSummary s = MinimalCoveringRadius(2, p.n, options);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("N = %2d: r = %.9f (published %.6f%s), %.2f s\n", p.n, s.radius, p.r,
                p.exact ? " exact" : "...", t);
    ExpectMatchesPublished(p, s);
  }
}

// Reached: not above the largest r_N that Friedman's R allows (1 / R). Below
// the smallest (1 / (R + 0.001)) would beat the record; that must survive the
// independent grid check.
void ExpectMatchesTan(const TanRecord& t, const RefineSummary& s) {
  const double hi = 1.0 / t.big_r, lo = t.exact ? hi : 1.0 / (t.big_r + 0.001);
  EXPECT_LE(s.radius, hi * (1 + 1e-9)) << "N = " << t.n << ": " << s.BriefReport();
  if (t.exact) {
    EXPECT_GE(s.radius, lo * (1 - 1e-9)) << "N = " << t.n << ": " << s.BriefReport();
  }
  ExpectCertifiedCover(t.n, lo * (1 - 1e-9), "Tan's record range", s);
}

// Three of the thirteen, at the defaults (the rest: the slow sweep). Before
// the multi-ring starts and the hops (commit f1cbc58), 120 starts with seed 1
// ended 0.34 %, 1.9 % and 1.4 % above the records for N = 18, 22 and 25.
// Separate tests so that ctest runs them in parallel.
class RefineDiskTan : public ::testing::TestWithParam<int> {};

TEST_P(RefineDiskTan, ReachesTansRecord) {
  const TanRecord* t = nullptr;
  for (const TanRecord& r : kTan) {
    if (r.n == GetParam()) t = &r;
  }
  ASSERT_NE(t, nullptr);
  RefineOptions options;
  options.seed = 1;
  const RefineSummary s = MinimalCoveringRadius(2, t->n, options);
  std::printf("%s (Tan: %.7f)\n", s.BriefReport().c_str(), 1.0 / t->big_r);
  ExpectMatchesTan(*t, s);
}

#ifdef SPHERECOVER_INSTRUMENTED
// Under the sanitizers N = 18 alone: 22 and 25 took 185 s and 259 s under
// ASan, and run the same code (tests/CMakeLists.txt).
INSTANTIATE_TEST_SUITE_P(Hard, RefineDiskTan, ::testing::Values(18));
#else
INSTANTIATE_TEST_SUITE_P(Hard, RefineDiskTan, ::testing::Values(18, 22, 25));
#endif

// The hops, not luck of the starts: from the same 20 starts (seed 1), N = 18
// stays 0.34 % above Tan's record without them and reaches it with them.
TEST(RefineDisk, HopsReachWhatTwentyStartsMiss) {
#ifdef SPHERECOVER_INSTRUMENTED
  // 68 s under the sanitizers at commit 11c7d71; the hops run instrumented in
  // Hard/RefineDiskTan/18 (default options: 120 starts, 200 hops).
  GTEST_SKIP() << "sanitizer build; the Release suite runs it";
#endif
  RefineOptions options;
  options.seed = 1;
  options.starts = 20;
  options.hops = 0;
  const RefineSummary plain = MinimalCoveringRadius(2, 18, options);
  EXPECT_GT(plain.radius, 1.0 / 3.446) << plain.BriefReport();
  EXPECT_EQ(plain.hops_run, 0);
  options.hops = 200;
  const RefineSummary hopped = MinimalCoveringRadius(2, 18, options);
  std::printf("%s\n%s\n", plain.BriefReport().c_str(), hopped.BriefReport().c_str());
  EXPECT_EQ(hopped.hops_run, 200);
  ExpectMatchesTan(kTan[18 - 13], hopped);
}

TEST(RefineDisk, DeterministicForSeed) {
  RefineOptions options;
  options.starts = 5;
  options.seed = 42;
  const RefineSummary a = MinimalCoveringRadius(2, 6, options);
  const RefineSummary b = MinimalCoveringRadius(2, 6, options);
  EXPECT_EQ(a.radius, b.radius) << "seed 42";
  EXPECT_TRUE(a.cover.centers == b.cover.centers) << "seed 42";
}

// The paper's example (Sec. V): R = 0.027404, eps = 0.011662, ratio 2.3499.
// eps / R = 0.42556 lies between r_9 = 0.414213... and r_8 = 0.445041...
// (published table above), so 9 disks is the fewest any known covering
// allows, and 8 would beat the best known r_8.
TEST(RefineFewerBalls, PaperExampleReachesNine) {
  Ball ball;
  ball.center = Eigen::Vector2d(0.0, 0.0);
  ball.radius = 0.027404;
  const double eps = 0.011662;
  int expected = 0;
  for (const Published& p : kPublished) {
    if (p.r <= eps / ball.radius) {
      expected = p.n;
      break;
    }
  }
  ASSERT_EQ(expected, 9);
  const Lattice& lattice = Catalog::Default().Resolve("best", 2);
  RefineOptions options;
  options.seed = 1;
  const RefineSummary s = FewerBalls(ball, eps, lattice, options);
  std::printf("%s\n", s.BriefReport().c_str());
  EXPECT_EQ(s.initial_count, 12);
  EXPECT_EQ(s.cover.count(), expected) << s.BriefReport();
  EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
  EXPECT_TRUE(s.cover.certificate.covered);
  EXPECT_LE(s.radius, eps);
  const Certificate again = CertifyExact(s.cover);
  EXPECT_TRUE(again.covered) << BriefReport(again, eps);
  EXPECT_LE(again.max_gap, eps * (1 + kCoverTolerance));
  // The lower bound side: no refinement can beat the best known r_8.
  EXPECT_GT(0.445041, eps / ball.radius);
}

// The same example as a tube mouth in a weighted norm: the ellipsoid
// (x-c)' P (x-c) <= R^2 with gaps |.|_P is the paper's disk in y = L'(x - c),
// so the fewest known is again 9. The check is independent of the
// refinement's reduction: gaps are measured in x with |.|_P by brute force
// over samples of the ellipsoid and of its boundary.
TEST(RefineFewerBalls, EllipsoidPaperExampleReachesNine) {
  Ball ball;
  ball.center = Eigen::Vector2d(0.4, -0.3);
  ball.radius = 0.027404;
  ball.P = (Eigen::Matrix2d() << 4.0, 1.0, 1.0, 2.0).finished();
  const double eps = 0.011662;
  RefineOptions options;
  options.seed = 1;
  const RefineSummary s = FewerBalls(ball, eps, Catalog::Default().Resolve("best", 2), options);
  std::printf("%s\n", s.BriefReport().c_str());
  EXPECT_EQ(s.cover.count(), 9) << s.BriefReport();
  EXPECT_LT(s.cover.count(), s.initial_count);
  EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
  EXPECT_TRUE(s.cover.certificate.covered);
  EXPECT_LE(s.radius, eps);
  EXPECT_EQ(s.cover.ball.P, ball.P);
  const Eigen::Matrix2d l = Eigen::LLT<Eigen::Matrix2d>(Eigen::Matrix2d(ball.P)).matrixL();
  const Eigen::Matrix2d to_x = l.transpose().inverse();  // x = c + to_x * y
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int t = 0; t < 40000; ++t) {
    const double th = 2.0 * 3.14159265358979323846 * u(rng);
    const double r = t % 4 == 0 ? 1.0 : std::sqrt(u(rng));
    const Eigen::Vector2d x =
        ball.center + to_x * (ball.radius * r * Eigen::Vector2d(std::cos(th), std::sin(th)));
    double best = 1e300;
    for (int j = 0; j < s.cover.count(); ++j) {
      const Eigen::Vector2d d = x - s.cover.centers.col(j);
      best = std::min(best, std::sqrt(d.dot(ball.P * d)));
    }
    worst = std::max(worst, best);
  }
  EXPECT_LE(worst, eps * (1 + 1e-9));
  EXPECT_GT(worst, 0.9 * s.radius);  // the samples reach the gap: the check has teeth
}

TEST(RefineOtherDims, ThreeDimensionsIsExactlyCertified) {
  RefineOptions options;
  options.starts = 3;
  options.hops = 12;  // 3-D hops follow each new best start (refine.h)
  // 4, 5 and 6 balls: sqrt(8/9) = 0.942809 (the simplex), 2/sqrt(5) =
  // 0.894427 and sqrt(2/3) = 0.816497 (the octahedron), sin theta_N of the
  // optimal spherical coverings (tests/cover/refine3d_test.cc has the
  // oracle); the shell construction gives 4 and 6 too, and the simplex plus
  // a spare centre only sqrt(8/9) for 5.
  for (int count : {4, 5, 6}) {
    const RefineSummary s = MinimalCoveringRadius(3, count, options);
    SCOPED_TRACE(s.BriefReport());
    EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
    EXPECT_TRUE(s.cover.certificate.covered);
    EXPECT_EQ(s.cover.count(), count);
    EXPECT_LT(s.radius, 1.0);
    const Certificate again = CertifyExact(s.cover);
    EXPECT_NEAR(again.max_gap, s.radius, 1e-12);
    if (count == 4) {
      EXPECT_NEAR(s.radius, std::sqrt(8.0 / 9.0), 1e-12);
    }
    if (count == 5) {
      EXPECT_NEAR(s.radius, 2.0 / std::sqrt(5.0), 1e-9);
    }
    if (count == 6) {
      EXPECT_NEAR(s.radius, std::sqrt(2.0 / 3.0), 1e-12);
    }
  }
}

// Above 3-D the search's radius would be a sampled lower bound, so the
// certified construction is returned: N = n + 1 reaches sqrt(1 - 1/n^2)
// (optimal; the Euler inequality of the simplex) and N = 2n sqrt(1 - 1/n),
// in every dimension 4..24, and the independent sampled verifier finds no
// larger gap.
TEST(RefineOtherDims, AboveThreeDimensionsTheCertifiedConstructionIsReturned) {
  RefineOptions options;
  options.starts = 2;
  for (int n = 4; n <= 24; ++n) {
    for (int count : {n + 1, 2 * n, 2 * n + 3}) {
      const RefineSummary s = MinimalCoveringRadius(n, count, options);
      SCOPED_TRACE(std::to_string(n) + "-D: " + s.BriefReport());
      EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kShell);
      EXPECT_TRUE(s.cover.certificate.covered);
      EXPECT_EQ(s.termination, RefineSummary::Termination::kConstruction);
      EXPECT_EQ(s.cover.count(), count);
      const double known =
          count == n + 1 ? std::sqrt(1.0 - 1.0 / (n * n)) : std::sqrt(1.0 - 1.0 / n);
      EXPECT_NEAR(s.radius, known, 1e-12);
#ifdef SPHERECOVER_INSTRUMENTED
      const bool verify =
          n == 4 || n == 24;  // the sampled verifier is ~40 times slower instrumented
#else
      const bool verify = n % 5 == 4;
#endif
      if (verify) {
        BallCover check = s.cover;
        VerifyOptions vo;
        vo.empirical.samples = 5000;
        vo.empirical.ascent_starts = 50;
        EXPECT_LE(VerifyCover(check, vo).max_gap, s.radius * (1 + 1e-12));
      }
    }
  }
}

// In 24-D two balls cannot do better than one (any two centres leave a
// point of the sphere at distance >= 1 from both; the same holds for any
// N <= n): the trivial cover is returned, exactly 1, as the optimum.
TEST(RefineOtherDims, NeverWorseThanOneBall) {
  RefineOptions options;
  options.starts = 2;
  for (const auto& [n, count] : {std::pair{24, 2}, std::pair{5, 5}, std::pair{2, 2}}) {
    const RefineSummary s = MinimalCoveringRadius(n, count, options);
    SCOPED_TRACE(s.BriefReport());
    EXPECT_EQ(s.cover.count(), count);
    ASSERT_EQ(s.radius, 1.0);
    EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
    EXPECT_TRUE(s.cover.certificate.covered);
    EXPECT_EQ(s.termination, RefineSummary::Termination::kConverged);
    EXPECT_NE(s.cover.certificate.method.find("optimal"), std::string::npos)
        << s.cover.certificate.method;
    // Independently: no sampled point of the ball is farther than the radius.
    BallCover check = s.cover;
    check.eps = s.radius;
    EmpiricalOptions eo;
    eo.seed = 99;
    EXPECT_LE(CertifyEmpirical(check, eo).max_gap, s.radius * (1 + 1e-12));
  }
}

TEST(RefineOneDim, ClosedForm) {
  const RefineSummary s = MinimalCoveringRadius(1, 4);
  EXPECT_NEAR(s.radius, 0.25, 1e-15);
}

TEST(RefineOptionsTest, Validation) {
  std::string why;
  RefineOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.starts = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("starts = 0"), std::string::npos) << why;
  EXPECT_THROW(MinimalCoveringRadius(2, 3, o), InvalidArgumentError);
  o = RefineOptions{};
  o.hops = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("hops = -1"), std::string::npos) << why;
  EXPECT_THROW(MinimalCoveringRadius(2, 3, o), InvalidArgumentError);
  o = RefineOptions{};
  o.chains = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("chains = 0"), std::string::npos) << why;
  EXPECT_THROW(MinimalCoveringRadius(2, 3, o), InvalidArgumentError);
  EXPECT_THROW(MinimalCoveringRadius(0, 3), InvalidArgumentError);
  EXPECT_THROW(MinimalCoveringRadius(2, 0), InvalidArgumentError);
  Ball ball;
  ball.center = Eigen::Vector2d::Zero();
  ball.radius = 1.0;
  EXPECT_THROW(FewerBalls(ball, -1.0, Catalog::Default().Resolve("best", 2)), InvalidArgumentError);
}

// The full sweep N = 1..30 (labelled slow: run with
// --gtest_also_run_disabled_tests). N <= 12 against the table, N = 13..25
// against Tan's records; above, the result is only checked for validity (no
// published value was sourced).
TEST(RefineDisk, DISABLED_SlowSweepTo30) {
  RefineOptions options;
  options.starts = 120;
  for (int n = 1; n <= 30; ++n) {
    const auto t0 = std::chrono::steady_clock::now();
    const RefineSummary s = MinimalCoveringRadius(2, n, options);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("N = %2d: r = %.9f, %.2f s\n", n, s.radius, t);
    std::fflush(stdout);
    if (n <= 12) ExpectMatchesPublished(kPublished[n - 1], s);
    if (n >= 13 && n <= 25) ExpectMatchesTan(kTan[n - 13], s);
    EXPECT_TRUE(CertifyExact(s.cover).covered);
  }
}

}  // namespace refine_test
}  // namespace spherecover
