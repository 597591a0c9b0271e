// Copyright 2026 The spherecover Authors.
// The 3-D refinement against the literature (independent oracles with their
// citations, never values produced by this code).
//
// Oracle. A ball of radius r < 1 meets the unit sphere in a cap of angular
// radius at most arcsin r, so N balls covering the unit ball B^3 cover S^2
// with N caps and r_N >= sin theta_N, theta_N the smallest covering angle of
// S^2 by N equal caps. When theta_N >= 45 degrees, the N balls of radius
// sin theta_N centred at cos theta_N times the optimal spherical code cover
// B^3 as well (each covers the cone over its cap), so r_N = sin theta_N.
// theta_N: the spherical covering tables of N. J. A. Sloane, R. H. Hardin
// and W. D. Smith (http://neilsloane.com/coverings/, "Spherical
// coverings"), NOT values produced by this code: N = 4: 70.5288 degrees
// (the regular tetrahedron, arccos(1/3)), 5: 63.4349 (arctan 2), 6: 54.7356
// (the octahedron, arccos(1/sqrt 3)), 7: 51.0265, printed to four decimals.
// N = 4, 5, 6 are closed forms and are checked to 1e-9; N = 7 lies in the
// interval the four printed decimals allow (about +-6e-7 in r).
//
// Lower bound for every N: L. Fejes Toth's inequality for N caps covering
// the sphere, cos theta_N <= cot(N pi / (6 (N - 2))) / sqrt(3) ("Lagerungen
// in der Ebene, auf der Kugel und im Raum", 1953; equality for N = 4, 6,
// 12), so r_N >= sin theta_N >= sqrt(1 - cot^2(N pi / (6 (N - 2))) / 3). A
// certified radius below it would be a broken certificate.
//
// FewerBalls in 3-D (the fewest balls of radius eps covering B(c, R)): the
// fewest N with r_N <= eps / R. R/eps = 2: E. Wynn (MathOverflow question
// 98007, 2012) shows that 21 balls of radius 1/2 are needed to cover the
// unit ball and that 21 suffice (20 centres of a spherical covering at
// radius 0.8595 and one at the origin), so exactly 21, and a count below 21
// would be a broken certificate. R/eps = 1.2: r_6 = sqrt(2/3) = 0.816497 <=
// 1/1.2 (the octahedron) and r_5 = 2/sqrt(5) = 0.894427 > 1/1.2 (the table
// above), so 6. R/eps = 1.06: r_4 = sqrt(8/9) = 0.942809 <= 1/1.06 = 0.943396
// (the simplex), and at most n = 3 balls of radius below 1 never cover (their
// centres lie in a plane; docs/theory.md), so 4.
//
// N = 8 and 9: the optimal covering angles are known (K. Schuette, Math.
// Ann. 129 (1955) 181-186, for N <= 8; L. Wimmer, "Covering the sphere with
// 8 or 9 equal circles", 2003), but their values were not available here,
// so for these N the test checks the proven lower bound, that one more ball
// gives a smaller radius (r_N < r_{N-1}), and that an independent sampled
// check of the sphere and the ball finds no point farther from the centres
// than the radius.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "spherecover/cover/certificate.h"
#include "spherecover/cover/refine.h"
#include "spherecover/lattice/catalog.h"

namespace spherecover {
namespace internal {
// refine3d.cc: the exact largest gap of centres (3 x N) from their
// critical points.
double Gap3D(const Eigen::Matrix3Xd& x);
}  // namespace internal

namespace refine3d_test {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct SphereCovering {
  int n;
  double theta_deg;  // as printed in the table; 0: no value (see above)
  double r_exact;    // closed form of sin theta_N, or 0
};

const SphereCovering kTable[] = {
    {4, 70.5288, 0.94280904158206337},  // sqrt(8/9)
    {5, 63.4349, 0.89442719099991588},  // 2/sqrt(5)
    {6, 54.7356, 0.81649658092772603},  // sqrt(2/3)
    {7, 51.0265, 0.0},
    {8, 0.0, 0.0},  // no value checked here (file comment)
    {9, 0.0, 0.0},
};

// Largest nearest-centre distance over random points of the sphere and the
// ball, the ten best sphere points then pushed uphill along the sphere
// (compass search in 26 directions, step halving): a brute-force lower
// bound on the gap, independent of the library.
double SampledGap(const Eigen::MatrixXd& c, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni;
  auto f = [&](const Eigen::Vector3d& p) {
    double best = 1e300;
    for (int i = 0; i < c.cols(); ++i) best = std::min(best, (p - c.col(i)).norm());
    return best;
  };
  double g = 0.0;
  std::vector<std::pair<double, Eigen::Vector3d>> top;
  for (int s = 0; s < samples; ++s) {
    Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
    v.normalize();
    const double fs = f(v);
    top.emplace_back(fs, v);
    g = std::max({g, fs, f(v * std::cbrt(uni(rng)))});
  }
  const std::size_t keep = std::min<std::size_t>(10, top.size());
  std::partial_sort(top.begin(), top.begin() + keep, top.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t t = 0; t < keep; ++t) {
    auto [ft, p] = top[t];
    for (double step = 0.02; step > 1e-11; step *= 0.5) {
      for (bool moved = true; moved;) {
        moved = false;
        for (int d = 0; d < 27; ++d) {
          if (d == 13) continue;  // (0, 0, 0)
          Eigen::Vector3d q = p + step * Eigen::Vector3d(d % 3 - 1, d / 3 % 3 - 1, d / 9 - 1);
          q.normalize();
          const double fq = f(q);
          if (fq > ft) {
            ft = fq;
            p = q;
            moved = true;
          }
        }
      }
    }
    g = std::max(g, ft);
  }
  return g;
}

double FejesTothLowerBound(int n) {
  const double c = 1.0 / std::tan(n * 3.14159265358979323846 / (6.0 * (n - 2))) / std::sqrt(3.0);
  return std::sqrt(1.0 - c * c);
}

void ExpectCertified(const RefineSummary& s, int n) {
  EXPECT_GE(s.radius, FejesTothLowerBound(n) * (1 - 1e-12)) << "N = " << n;
  EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
  EXPECT_TRUE(s.cover.certificate.covered);
  EXPECT_EQ(s.cover.count(), n);
  EXPECT_DOUBLE_EQ(s.radius, s.cover.certificate.max_gap);
  const Certificate again = CertifyExact(s.cover);
  EXPECT_NEAR(again.max_gap, s.radius, 1e-12);
}

// The exact gap of the search (its critical points) is CertifyExact's, on
// random configurations, shells and shells around a centre.
TEST(Refine3D, GapOfCriticalPointsIsTheCertifiedGap) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni;
#ifdef SPHERECOVER_INSTRUMENTED
  const int trials = 15;
#else
  const int trials = 60;
#endif
  for (int trial = 0; trial < trials; ++trial) {
    const int n = 2 + trial % 24;
    Eigen::Matrix3Xd x(3, n);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
      v.normalize();
      const double rho = trial % 3 == 0 ? std::cbrt(uni(rng)) : 0.5 + 0.3 * (trial % 3);
      x.col(i) = rho * v;
    }
    if (trial % 5 == 1) x.col(0).setZero();
    BallCover cover;
    cover.ball.center = Eigen::Vector3d::Zero();
    cover.ball.radius = 1.0;
    cover.centers = x;
    cover.eps = 2.0;
    const double exact = CertifyExact(cover).max_gap;
    EXPECT_NEAR(internal::Gap3D(x), exact, 1e-9 * exact) << "trial " << trial << ", N = " << n;
  }
}

// N = 4..9 against sin theta_N (file comment).
TEST(Refine3D, ReachesTheSphereCoveringRadii) {
  RefineOptions options;
#ifdef SPHERECOVER_INSTRUMENTED
  options.starts = 3;
  options.hops = 4;
  const int last = 5;  // ~40 times slower instrumented: the smallest cases
#else
  options.starts = 12;
  options.hops = 20;
  const int last = 9;
#endif
  double previous = 1.0;  // one ball
  for (const SphereCovering& t : kTable) {
    if (t.n > last) break;
    const RefineSummary s = MinimalCoveringRadius(3, t.n, options);
    SCOPED_TRACE(s.BriefReport());
    ExpectCertified(s, t.n);
    if (t.r_exact > 0) {
      EXPECT_NEAR(s.radius, t.r_exact, 1e-9 * t.r_exact) << "N = " << t.n;
      EXPECT_NEAR(s.radius, std::sin(t.theta_deg * kDeg), 1e-6) << "N = " << t.n;
    } else if (t.n == 7) {
      EXPECT_GE(s.radius, std::sin(t.theta_deg * kDeg) - 1e-9);
      EXPECT_LE(s.radius, std::sin((t.theta_deg + 1e-4) * kDeg));
    } else {
      EXPECT_LT(s.radius, previous) << "N = " << t.n;
    }
    previous = s.radius;
    const double sampled = SampledGap(s.cover.centers, 20000, 11 + t.n);
    EXPECT_LE(sampled, s.radius * (1 + 1e-9)) << "N = " << t.n;
    EXPECT_GE(sampled, s.radius * (1 - 1e-6)) << "N = " << t.n;  // the check has teeth
  }
}

// What start s does depends only on the seed and the starts before it, so
// more starts never give a larger radius; the same seed gives the same
// centres.
TEST(Refine3D, MoreStartsNeverWorseAndDeterministic) {
  RefineOptions options;
  options.hops = 6;
#ifdef SPHERECOVER_INSTRUMENTED
  const int n = 6, most = 3;
#else
  const int n = 11, most = 12;
#endif
  double previous = 2.0;
  for (int starts = 1; starts <= most; starts *= 2) {
    options.starts = starts;
    const RefineSummary s = MinimalCoveringRadius(3, n, options);
    SCOPED_TRACE(s.BriefReport());
    ExpectCertified(s, n);
    EXPECT_LE(s.radius, previous) << starts << " starts";
    previous = s.radius;
    const RefineSummary again = MinimalCoveringRadius(3, n, options);
    EXPECT_TRUE(again.cover.centers == s.cover.centers);
    EXPECT_EQ(again.radius, s.radius);
  }
}

// The largest |.|_P distance from the ball (x - c)' P (x - c) <= R^2 to the
// nearest centre, by brute force: the centres are mapped to the unit ball
// (y = L'(x - c) / R, P = L L', where |x - x'|_P = R |y - y'|) by the test
// itself and SampledGap's sphere and ball samples, pushed uphill, measure
// the gap there.
double SampledGapOfCover(const BallCover& cover, std::uint64_t seed) {
  const Ball& ball = cover.ball;
  Eigen::Matrix3d lt = Eigen::Matrix3d::Identity();
  if (!ball.euclidean())
    lt = Eigen::LLT<Eigen::Matrix3d>(Eigen::Matrix3d(ball.P)).matrixL().transpose();
  const Eigen::MatrixXd y = lt * (cover.centers.colwise() - ball.center) / ball.radius;
  return ball.radius * SampledGap(y, 20000, seed);
}

void ExpectFewest(const RefineSummary& s, double eps, int expected) {
  SCOPED_TRACE(s.BriefReport());
  std::printf("%s\n", s.BriefReport().c_str());
  EXPECT_EQ(s.cover.count(), expected);
  EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
  EXPECT_TRUE(s.cover.certificate.covered);
  EXPECT_LE(s.radius, eps);
  EXPECT_EQ(s.cover.eps, eps);
  const Certificate again = VerifyCover(s.cover);
  EXPECT_TRUE(again.covered) << BriefReport(again, eps);
  const double sampled = SampledGapOfCover(s.cover, 17);
  EXPECT_LE(sampled, eps * (1 + 1e-9));
  EXPECT_GE(sampled, 0.98 * s.radius);  // the samples reach the gap: the check has teeth
}

// R/eps = 2 with the default options: exactly Wynn's 21 (file comment), on
// the unit ball at eps = 1/2. About 17 s in Release, most of it the
// multi-start with 20 centres that fails (120 starts and their hops); the
// sanitize stage skips it and runs the same code in the tests below.
TEST(FewerBalls3D, RatioTwoGivesWynnsTwentyOne) {
  Ball ball;
  ball.center = Eigen::Vector3d::Zero();
  ball.radius = 1.0;
  const RefineSummary s = FewerBalls(ball, 0.5, best_covering(3));
  EXPECT_GT(s.initial_count, 21);
  ExpectFewest(s, 0.5, 21);
  EXPECT_EQ(s.termination, RefineSummary::Termination::kConverged);
}

// The same ratio at another centre and scale, with fewer starts and hops
// (the removals down to 21 are warm starts; the starts decide only the
// round of 20 that fails): 21 again, and the same seed gives the same
// centres.
TEST(FewerBalls3D, RatioTwoAtAnotherCentreAndScale) {
  Ball ball;
  ball.center = Eigen::Vector3d(3.0, -1.0, 2.0);
  ball.radius = 2.5;
  RefineOptions options;
  options.starts = 12;
  options.hops = 20;
  const RefineSummary s = FewerBalls(ball, 1.25, best_covering(3), options);
  ExpectFewest(s, 1.25, 21);
  const RefineSummary again = FewerBalls(ball, 1.25, best_covering(3), options);
  EXPECT_TRUE(again.cover.centers == s.cover.centers);
  EXPECT_EQ(again.radius, s.radius);
}

// The octahedron and the simplex (file comment): 6 at R/eps = 1.2 and 4 at
// 1.06, for a Euclidean ball and for an ellipsoid (x - c)' P (x - c) <= R^2
// with gaps in |.|_P, whose sampled check runs in x with |.|_P.
TEST(FewerBalls3D, OctahedronAndSimplexRatios) {
  RefineOptions options;
#ifdef SPHERECOVER_INSTRUMENTED
  options.starts = 3;
  options.hops = 4;
#endif
  for (const auto& [ratio, expected] : {std::pair{1.2, 6}, std::pair{1.06, 4}}) {
    for (bool ellipsoid : {false, true}) {
#ifdef SPHERECOVER_INSTRUMENTED
      // Half the cases (the ball at 1.2, the ellipsoid at 1.06): the same
      // code, in a few seconds instrumented.
      if (ellipsoid == (ratio > 1.1)) continue;
#endif
      Ball ball;
      ball.center = Eigen::Vector3d(-0.5, 0.25, 1.0);
      ball.radius = 0.8;
      if (ellipsoid) {
        ball.P = (Eigen::Matrix3d() << 4.0, 1.0, 0.5, 1.0, 2.0, 0.0, 0.5, 0.0, 1.0).finished();
      }
      const double eps = ball.radius / ratio;
      SCOPED_TRACE("R/eps = " + std::to_string(ratio) + (ellipsoid ? ", ellipsoid" : ""));
      const RefineSummary s = FewerBalls(ball, eps, best_covering(3), options);
      ExpectFewest(s, eps, expected);
      EXPECT_LT(s.cover.count(), s.initial_count);
      if (ellipsoid) {
        EXPECT_EQ(s.cover.ball.P, ball.P);
      }
    }
  }
}

// The table of docs/covers.md: N = 4..30 with the default options and seed 1
// (slow; run with --gtest_also_run_disabled_tests). N = 4..9 as above; N =
// 20 and 21 against E. Wynn's result (MathOverflow question 98007, 2012):
// 21 balls of radius 1/2 are needed to cover the unit ball, so r_20 > 1/2,
// and 21 suffice, with radius as low as 0.49439 (centres of a 20-point
// spherical covering at radius 0.8595 plus one at the origin), so r_21 <=
// 0.49439.
TEST(Refine3D, DISABLED_DefaultSweepTo30) {
  for (int n = 4; n <= 30; ++n) {
    const RefineSummary s = MinimalCoveringRadius(3, n);
    std::printf("N = %2d: r = %.9f, %.2f s, %d hops\n", n, s.radius, s.seconds, s.hops_run);
    std::fflush(stdout);
    ExpectCertified(s, n);
    if (n <= 9) {
      const SphereCovering& t = kTable[n - 4];
      EXPECT_LE(s.radius,
                t.r_exact > 0 ? t.r_exact * (1 + 1e-9) : std::sin((t.theta_deg + 1e-4) * kDeg));
    }
    if (n == 20) {
      EXPECT_GT(s.radius, 0.5);
    }
    if (n == 21) {
      EXPECT_LE(s.radius, 0.49439 + 1e-5);
    }
  }
}

}  // namespace refine3d_test
}  // namespace spherecover
