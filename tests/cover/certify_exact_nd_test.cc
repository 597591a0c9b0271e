// Copyright 2026 The spherecover Authors.
// The exact n-D certificate (CertifyExactNd, certify_exact_nd.cc) against
// independent oracles (CONTRIBUTING.md, "Tests"):
//  - in 2-D and 3-D, CGAL's Delaunay certificate CertifyExact (a different
//    enumeration of the same candidate set, with exact predicates);
//  - the closed forms of the simplex and cross-polytope shells, whose
//    centres are built here from first principles: n + 1 balls centred at
//    1/n times the vertices of a regular simplex cover the unit ball at
//    radius sqrt(1 - 1/n^2), 2n balls at 1/sqrt(n) times the cross-polytope's
//    vertices at sqrt(1 - 1/n) (docs/theory.md, section 4a: the deep holes
//    are the code's deep holes on the sphere, at angle arccos(1/n) and
//    arccos(1/sqrt(n)) from the nearest vertex; Euler's inequality R >= n r
//    makes the first optimal);
//  - the covering radius of a catalog lattice (computed from its Voronoi
//    cell by the lattice module): a clipped lattice cover's gap;
//  - the sampled certificate with ascents (a lower bound of the gap), also
//    for a cover that FewerBalls refined in 4-D;
//  - the same centres far from the origin at small scales, translated back
//    in exact rational arithmetic.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "cover/certify_internal.h"
#include "property_seed.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"

namespace spherecover {
namespace certify_exact_nd_test {

using internal::CertifyExactNd;
using internal::ExactNdResult;

constexpr double kBudget = 1e10;

BallCover UnitCover(const Eigen::MatrixXd& centers, double eps) {
  BallCover cover;
  cover.ball.center = Eigen::VectorXd::Zero(centers.rows());
  cover.ball.radius = 1.0;
  cover.eps = eps;
  cover.centers = centers;
  return cover;
}

// The n + 1 vertices of a regular simplex on the unit sphere: the centred
// unit vectors e_i - (1/(n+1)) 1 of R^{n+1}, written in an orthonormal basis
// of the hyperplane they span, and scaled to length 1.
Eigen::MatrixXd Simplex(int n) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Identity(n + 1, n + 1) -
                            Eigen::MatrixXd::Constant(n + 1, n + 1, 1.0 / (n + 1));
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(c);
  const Eigen::MatrixXd basis = Eigen::MatrixXd(qr.householderQ()).leftCols(n);  // spans 1-perp
  Eigen::MatrixXd v = basis.transpose() * c;                                     // n x (n + 1)
  for (int i = 0; i <= n; ++i) v.col(i).normalize();
  return v;
}

Eigen::MatrixXd CrossPolytope(int n) {
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(n, 2 * n);
  for (int i = 0; i < n; ++i) {
    v(i, 2 * i) = 1.0;
    v(i, 2 * i + 1) = -1.0;
  }
  return v;
}

// N centres uniform in the ball of radius 0.9 (so that every point of the
// unit ball is near some centre), Euclidean ball at the origin.
BallCover RandomUnitCover(int n, int N, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd x(n, N);
  for (int i = 0; i < N; ++i) {
    Eigen::VectorXd v(n);
    for (int k = 0; k < n; ++k) v[k] = g(rng);
    x.col(i) = v.normalized() * 0.9 * std::pow(u(rng), 1.0 / n);
  }
  return UnitCover(x, 1.0);
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(CertifyExactNd, AgreesWithCgalIn2DAnd3D) {
  const std::uint64_t seed = testing_support::PropertySeed("CertifyExactNd.AgreesWithCgal");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int trials = 0;
  for (int dim = 2; dim <= 3; ++dim) {
    for (int t = 0; t < 60; ++t) {
      const int N = 1 + static_cast<int>(rng() % (dim == 2 ? 30 : 20));
      BallCover cover;
      cover.ball.center = Eigen::VectorXd::Zero(dim);
      for (int k = 0; k < dim; ++k) cover.ball.center[k] = 0.3 * u(rng);
      cover.ball.radius = 0.5 + u(rng) * 0.25;
      if (t % 4 == 3) {  // an ellipsoid
        Eigen::MatrixXd a = Eigen::MatrixXd::Random(dim, dim);
        cover.ball.P = a * a.transpose() + 0.5 * Eigen::MatrixXd::Identity(dim, dim);
      }
      cover.eps = 0.3;
      cover.centers.resize(dim, N);
      for (int i = 0; i < N; ++i) {
        for (int k = 0; k < dim; ++k) cover.centers(k, i) = cover.ball.center[k] + 1.3 * u(rng);
      }
      if (t % 10 == 5 && N >= 2) cover.centers.col(1) = cover.centers.col(0);  // a duplicate
      SCOPED_TRACE("dim " + std::to_string(dim) + ", N " + std::to_string(N) + ", trial " +
                   std::to_string(t) + ", seed " + std::to_string(seed));
      const Certificate cgal = CertifyExact(cover);
      const ExactNdResult nd = CertifyExactNd(cover, kBudget);
      ASSERT_TRUE(nd.completed);
      EXPECT_EQ(nd.certificate.kind, CertificateKind::kExact);
      EXPECT_NEAR(nd.certificate.max_gap, cgal.max_gap, 1e-10 * cgal.max_gap)
          << nd.certificate.method << "\n"
          << cgal.method;
      EXPECT_EQ(nd.certificate.covered, cgal.covered);
      EXPECT_LE(nd.upper, nd.certificate.max_gap * (1 + 1e-11));
      ++trials;
    }
  }
  EXPECT_EQ(trials, 120);
}

TEST(CertifyExactNd, SimplexAndCrossPolytopeShellsGiveTheirClosedForms) {
  for (int n = 4; n <= 8; ++n) {
    const double simplex_gap = std::sqrt(1.0 - 1.0 / (n * n));
    const double cross_gap = std::sqrt(1.0 - 1.0 / n);
    for (int which = 0; which < 2; ++which) {
      const Eigen::MatrixXd x = which == 0 ? Eigen::MatrixXd(Simplex(n) / n)
                                           : Eigen::MatrixXd(CrossPolytope(n) / std::sqrt(n));
      const double want = which == 0 ? simplex_gap : cross_gap;
      const auto t0 = std::chrono::steady_clock::now();
      const ExactNdResult r = CertifyExactNd(UnitCover(x, want), kBudget);
      const double s = Seconds(t0);
      SCOPED_TRACE(std::to_string(n) + "-D " + (which == 0 ? "simplex" : "cross-polytope"));
      ASSERT_TRUE(r.completed);
      std::printf("%d-D %s, N = %d: %lld faces, %lld face tests, %lld candidates, %.3f s\n", n,
                  which == 0 ? "simplex" : "cross-polytope", static_cast<int>(x.cols()),
                  static_cast<long long>(r.faces), static_cast<long long>(r.face_tests),
                  static_cast<long long>(r.candidates), s);
      EXPECT_NEAR(r.certificate.max_gap, want, 1e-13);
      EXPECT_NEAR(r.certificate.witness.norm(), 1.0, 1e-13);
      EXPECT_TRUE(r.certificate.covered) << r.certificate.method;
    }
  }
}

TEST(CertifyExactNd, AtLeastTheSampledGapAndClose) {
  const std::uint64_t seed = testing_support::PropertySeed("CertifyExactNd.AtLeastTheSampledGap");
#ifdef SPHERECOVER_INSTRUMENTED
  const int trials = 2;  // the sampled check is the slow part, ~30 times slower instrumented
#else
  const int trials = 6;
#endif
  for (int t = 0; t < trials; ++t) {
    const int n = 4 + t % 3;
    const int N = 10 + 4 * t;
    const BallCover cover = RandomUnitCover(n, N, seed + t);
    const ExactNdResult r = CertifyExactNd(cover, kBudget);
    ASSERT_TRUE(r.completed);
    EmpiricalOptions eo;
    eo.samples = 30000;
    eo.ascent_starts = 600;
    eo.seed = seed + t;
    const Certificate sampled = CertifyEmpirical(cover, eo);
    SCOPED_TRACE(std::to_string(n) + "-D, N = " + std::to_string(N) + ", seed " +
                 std::to_string(seed + t));
    EXPECT_GE(r.certificate.max_gap, sampled.max_gap * (1 - 1e-12));
    // The sampled gap climbs to within a percent of the exact one (ascents
    // end at local maxima, but not always at the largest).
    EXPECT_LE(r.certificate.max_gap, sampled.max_gap * (1 + 1e-2)) << r.certificate.method << "\n"
                                                                   << sampled.method;
    // The exact gap is attained: its witness is a point of the ball at that
    // distance from its nearest centre.
    EXPECT_LE(r.certificate.witness.norm(), 1.0 + 1e-12);
    EXPECT_NEAR((cover.centers.colwise() - r.certificate.witness).colwise().norm().minCoeff(),
                r.certificate.max_gap, 1e-12);
    std::printf("%d-D, N = %d: exact %.9f, sampled %.9f (%.2e below)\n", n, N,
                r.certificate.max_gap, sampled.max_gap,
                1 - sampled.max_gap / r.certificate.max_gap);
  }
}

TEST(CertifyExactNd, RefusesACoverWithAMovedCentre) {
  for (int n = 4; n <= 6; ++n) {
    const double gap = std::sqrt(1.0 - 1.0 / n);
    Eigen::MatrixXd x = CrossPolytope(n) / std::sqrt(n);
    const ExactNdResult ok = CertifyExactNd(UnitCover(x, gap), kBudget);
    ASSERT_TRUE(ok.completed);
    EXPECT_TRUE(ok.certificate.covered);
    // The centre at e_1/sqrt(n) moved to the origin: the sphere's point e_1
    // is then at distance 1 from it and sqrt(1 + 1/n) from the others.
    x.col(0).setZero();
    const ExactNdResult bad = CertifyExactNd(UnitCover(x, gap), kBudget);
    ASSERT_TRUE(bad.completed);
    EXPECT_FALSE(bad.certificate.covered) << bad.certificate.method;
    EXPECT_GE(bad.certificate.max_gap, 1.0 - 1e-12);
    // The witness is a point of the ball at that distance from every centre.
    const Eigen::VectorXd& w = bad.certificate.witness;
    EXPECT_LE(w.norm(), 1.0 + 1e-12);
    EXPECT_NEAR((x.colwise() - w).colwise().norm().minCoeff(), bad.certificate.max_gap, 1e-12);
  }
}

TEST(CertifyExactNd, FarOffsetAndSmallScaleGiveTheCertificateAtTheOrigin) {
  const std::uint64_t seed = testing_support::PropertySeed("CertifyExactNd.FarOffset");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int t = 0; t < 6; ++t) {
    const int n = 4 + t % 2;
    const BallCover unit = RandomUnitCover(n, 12 + t, seed + t);
    const double R = 1e-3;
    Eigen::VectorXd c(n);
    for (int k = 0; k < n; ++k) c[k] = g(rng);
    c *= 1e7 / c.norm();
    BallCover moved = unit;
    moved.ball.center = c;
    moved.ball.radius = R;
    moved.eps = R;
    moved.centers = (R * unit.centers).colwise() + c;
    // The stored centres relative to c, exactly (rationals), at the origin.
    BallCover oracle = moved;
    oracle.ball.center.setZero();
    for (int i = 0; i < moved.count(); ++i) {
      for (int k = 0; k < n; ++k) {
        const mpq_class exact = mpq_class(moved.centers(k, i)) - mpq_class(c[k]);
        oracle.centers(k, i) = exact.get_d();
      }
    }
    SCOPED_TRACE("trial " + std::to_string(t) + ", seed " + std::to_string(seed));
    const ExactNdResult got = CertifyExactNd(moved, kBudget),
                        want = CertifyExactNd(oracle, kBudget);
    ASSERT_TRUE(got.completed && want.completed);
    std::printf("%d-D, N = %d: %lld faces, %.3f s and %.3f s\n", n, moved.count(),
                static_cast<long long>(got.faces), got.seconds, want.seconds);
    EXPECT_NEAR(got.certificate.max_gap, want.certificate.max_gap,
                1e-12 * want.certificate.max_gap);
    EXPECT_EQ(got.certificate.covered, want.certificate.covered);
    EXPECT_EQ(got.faces, want.faces);
    // The witness in the original coordinates is rounded to the doubles near
    // |c| = 1e7 (2^-29 apart).
    EXPECT_LE((got.certificate.witness - c - want.certificate.witness).norm(),
              4.0 * n * 1e7 * 0x1p-52);
  }
}

// A lattice scaled to covering radius eps and clipped to the ball has its
// deep holes at exactly eps: those inside the ball make the largest gap eps
// (the covering radius comes from the lattice's Voronoi cell, lattice.md).
TEST(CertifyExactNd, LatticeCoversHaveTheCoveringRadiusAsTheirGap) {
  for (const char* name : {"A4*", "D4*"}) {
    Ball ball;
    ball.center = Eigen::VectorXd::Constant(4, 0.1);
    ball.radius = 1.25;
    const BallCover cover = MakeLatticeCover(ball, 1.0, Catalog::Default().Get(name));
    const ExactNdResult r = CertifyExactNd(cover, kBudget);
    SCOPED_TRACE(std::string(name) + ", N = " + std::to_string(cover.count()));
    ASSERT_TRUE(r.completed);
    EXPECT_NEAR(r.certificate.max_gap, 1.0, 1e-12);
    EXPECT_TRUE(r.certificate.covered) << r.certificate.method;
  }
}

TEST(CertifyExactNd, VerifyCoverUsesItWhereAffordable) {
  const BallCover few = UnitCover(Simplex(5) / 5, std::sqrt(1.0 - 1.0 / 25) * (1 + 1e-9));
  const Certificate c = VerifyCover(few);
  EXPECT_EQ(c.kind, CertificateKind::kExact);
  EXPECT_TRUE(c.covered);
  EXPECT_NE(c.method.find("voronoi-nd"), std::string::npos) << c.method;
  VerifyOptions tight;
  tight.exact_max_work = 1000;  // over budget: the sampled certificate, saying why
  tight.empirical.samples = 2000;
  tight.empirical.ascent_starts = 20;
  const Certificate s = VerifyCover(few, tight);
  EXPECT_EQ(s.kind, CertificateKind::kEmpirical);
  EXPECT_NE(s.method.find("not affordable"), std::string::npos) << s.method;
}

// FewerBalls above 3-D certifies through VerifyCover: a cover of few centres
// comes back exact, and the sampled check (an independent lower bound) never
// finds a larger gap.
// FewerBalls in 4-D with a short search (starts = 1, max_iterations = 60),
// from `start` when given, else from the best lattice's optimised cover.
// Its cover must be certified exactly at eps = 1, and the sampled check with
// ascents (an oracle sharing none of the exact check's code) must find no
// larger gap.
RefineSummary ShortRefinementIn4D(const Ball& ball, const BallCover* start, std::uint64_t seed,
                                  const char* from) {
  RefineOptions ro;
  ro.starts = 1;
  ro.max_iterations = 60;
  ro.seed = seed;
  const auto t0 = std::chrono::steady_clock::now();
  const RefineSummary s = start != nullptr
                              ? FewerBalls(*start, ro)
                              : FewerBalls(ball, 1.0, Catalog::Default().Resolve("best", 4), ro);
  std::printf("FewerBalls 4-D from %s, R/eps = %g: %d centres from %d, %.2f s: %s\n", from,
              ball.radius, s.cover.count(), s.initial_count, Seconds(t0),
              s.cover.certificate.method.c_str());
  EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
  EXPECT_TRUE(s.cover.certificate.covered);
  EXPECT_LE(s.cover.certificate.max_gap, 1.0 * (1 + 1e-12));
  EmpiricalOptions eo;
  eo.samples = 100000;
  eo.ascent_starts = 1000;
  const Certificate sampled = CertifyEmpirical(s.cover, eo);
  EXPECT_LE(sampled.max_gap, s.cover.certificate.max_gap * (1 + 1e-12));
  return s;
}

TEST(CertifyExactNd, FewerBallsInFourDimensionsIsCertifiedExactly) {
  Ball ball;
  ball.center = Eigen::VectorXd::Constant(4, 0.25);
  ball.radius = 1.05;
  const RefineSummary s = ShortRefinementIn4D(ball, nullptr, 3, "the lattice");
  EXPECT_LT(s.cover.count(), s.initial_count);
}

// FewerBalls from a shell cover, the start of `--method fewest` in 4-D: the
// cross-polytope's 8 balls cover R/eps up to 1/sqrt(1 - 1/4) = 1.1547, and
// at 1.05 two of them can go.
TEST(CertifyExactNd, FewerBallsFromTheCrossPolytopeShellIn4D) {
  Ball ball;
  ball.center = Eigen::VectorXd::Constant(4, -0.5);
  ball.radius = 1.05;
  const BallCover start = MakeShellCover(ball, 1.0);
  ASSERT_EQ(start.count(), 8);
  const RefineSummary s = ShortRefinementIn4D(ball, &start, 3, "the cross-polytope");
  EXPECT_EQ(s.initial_count, 8);
  EXPECT_EQ(s.cover.count(), 6);
}

// From the 24 roots of D4, which cover R/eps up to sqrt(2): at 1.158 (just
// beyond the cross-polytope's 1.1547) 10 balls remain, at 1.25 14
// (docs/covers.md, "Shell covers and the fewest cover", quotes both counts).
TEST(CertifyExactNd, FewerBallsFromTheD4RootsShell) {
  for (const auto& [ratio, want] : std::vector<std::pair<double, int>>{{1.158, 10}, {1.25, 14}}) {
    Ball ball;
    ball.center = Eigen::VectorXd::Zero(4);
    ball.radius = ratio;
    const BallCover start = MakeShellCover(ball, 1.0);
    ASSERT_EQ(start.count(), 24);
    EXPECT_EQ(ShortRefinementIn4D(ball, &start, 1, "the D4 roots").cover.count(), want)
        << "R/eps = " << ratio;
  }
}

// More starts never end with more centres (issue rule, refine.h): above
// 3-D each removal attempt draws from its own generator and the fresh starts
// stop at the first that holds, so the run with more starts repeats the one
// with fewer up to the first removal the fewer starts miss. So it ends with
// no more centres, and with the same centres when it ends with as many.
TEST(CertifyExactNd, FewerBallsWithMoreStartsNeverEndsWithMoreCentres) {
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(4);
  ball.radius = 1.05;
  const BallCover start = MakeShellCover(ball, 1.0);
  std::vector<BallCover> ends;
  for (const int starts : {1, 4}) {
    RefineOptions ro;
    ro.starts = starts;
    ro.max_iterations = 60;
    ro.seed = 3;
    const RefineSummary s = FewerBalls(start, ro);
    std::printf(
        "FewerBalls 4-D from the cross-polytope, R/eps = 1.05, %d starts: %d centres, %d starts "
        "run\n",
        starts, s.cover.count(), s.starts_run);
    EXPECT_TRUE(s.cover.certificate.covered);
    EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
    ends.push_back(s.cover);
  }
  EXPECT_LT(ends[0].count(), start.count());
  EXPECT_LE(ends[1].count(), ends[0].count());
  if (ends[1].count() == ends[0].count()) {
    EXPECT_EQ(ends[1].centers, ends[0].centers);
  }
}

// A start that is not proved to cover is refused before any search: one
// that does not cover, one with a NaN centre, one of the wrong shape. The
// simplex's 5 balls (n + 1, the fewest possible) come back unchanged.
TEST(CertifyExactNd, FewerBallsRefusesAStartThatIsNotCertified) {
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(4);
  ball.radius = 1.05;
  BallCover start = MakeShellCover(ball, 1.0);
  BallCover short_eps = start;
  short_eps.eps = 0.9;  // the cross-polytope's gap at 1.05 is about 0.91
  try {
    FewerBalls(short_eps);
    ADD_FAILURE() << "an uncovering start was accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("not certified"), std::string::npos) << e.what();
  }
  BallCover nan = start;
  nan.centers(2, 3) = std::nan("");
  EXPECT_THROW(FewerBalls(nan), InvalidArgumentError);
  BallCover shape = start;
  shape.centers.conservativeResize(3, Eigen::NoChange);
  EXPECT_THROW(FewerBalls(shape), InvalidArgumentError);

  ball.radius = 1.02;
  const BallCover simplex = MakeShellCover(ball, 1.0);
  ASSERT_EQ(simplex.count(), 5);
  const RefineSummary s = FewerBalls(simplex);
  EXPECT_EQ(s.cover.count(), 5);
  EXPECT_EQ(s.termination, RefineSummary::Termination::kNoImprovement);
  EXPECT_TRUE(s.cover.certificate.covered);
  EXPECT_EQ(s.cover.certificate.kind, CertificateKind::kExact);
}

// The cost table of docs/covers.md ("Certificates"); prints faces, face
// tests and seconds for the shells in n = 4..8 and random covers.
TEST(CertifyExactNd, DISABLED_CostTable) {
  for (int n = 4; n <= 8; ++n) {
    for (int which = 0; which < 2; ++which) {
      const Eigen::MatrixXd x = which == 0 ? Eigen::MatrixXd(Simplex(n) / n)
                                           : Eigen::MatrixXd(CrossPolytope(n) / std::sqrt(n));
      const auto t0 = std::chrono::steady_clock::now();
      const ExactNdResult r = CertifyExactNd(UnitCover(x, 1.0), 1e12);
      std::printf("%d-D %s N=%d faces=%lld tests=%lld cand=%lld work=%.3g %.3f s\n", n,
                  which ? "cross" : "simplex", static_cast<int>(x.cols()),
                  static_cast<long long>(r.faces), static_cast<long long>(r.face_tests),
                  static_cast<long long>(r.candidates), r.work, Seconds(t0));
    }
  }
  const std::vector<std::pair<int, std::vector<int>>> cases = {
      {4, {10, 15, 20, 25, 30, 40, 60, 100, 150}},
      {5, {10, 15, 20, 25, 30, 40, 60}},
      {6, {10, 15, 20, 25, 30, 40}},
      {7, {10, 15, 20, 30}},
      {8, {10, 15, 20, 30}}};
  for (const auto& [n, counts] : cases) {
    for (int N : counts) {
      const auto t0 = std::chrono::steady_clock::now();
      const ExactNdResult r = CertifyExactNd(RandomUnitCover(n, N, 7 * N + n), 1e12);
      std::printf("%d-D random N=%d faces=%lld tests=%lld cand=%lld work=%.3g %.3f s\n", n, N,
                  static_cast<long long>(r.faces), static_cast<long long>(r.face_tests),
                  static_cast<long long>(r.candidates), r.work, Seconds(t0));
      std::fflush(stdout);
    }
  }
}

}  // namespace certify_exact_nd_test
}  // namespace spherecover
