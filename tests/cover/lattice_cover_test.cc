// Copyright 2026 The spherecover Authors.
// Lattice ball covers: the paper's counts, agreement with an independent
// exact clip (brute-force halfspaces + Dykstra projection), coverage by
// sampling, ellipsoids, counting and bad input.
#include "spherecover/cover/lattice_cover.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/lattice/catalog.h"

namespace spherecover {
namespace lattice_cover_test {

using Placement = LatticeCoverOptions::Placement;

Ball MakeBall(Eigen::VectorXd c, double r) {
  Ball b;
  b.center = std::move(c);
  b.radius = r;
  return b;
}

const Lattice& Get(const std::string& name) { return Catalog::Default().Get(name); }

// call() must throw InvalidArgumentError whose message contains every needle.
void ExpectInvalidArgument(const std::function<void()>& call,
                           const std::vector<std::string>& needles) {
  try {
    call();
    ADD_FAILURE() << "expected InvalidArgumentError";
  } catch (const InvalidArgumentError& e) {
    for (const std::string& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

// Uniform point of the unit ball (or its sphere when surface).
Eigen::VectorXd RandomInBall(int n, std::mt19937_64& rng, bool surface) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = g(rng);
  x.normalize();
  return surface ? x : Eigen::VectorXd(x * std::pow(u(rng), 1.0 / n));
}

// Largest sampled distance from the set (ball, P-norm if given) to the
// nearest centre, by brute force over the centres.
double SampledGap(const BallCover& cover, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int n = cover.ball.dim();
  Eigen::MatrixXd lt = Eigen::MatrixXd::Identity(n, n);  // y = lt (x - c)
  if (!cover.ball.euclidean()) lt = cover.ball.P.llt().matrixL().transpose();
  const Eigen::MatrixXd back = lt.inverse();
  double worst = 0;
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd x =
        cover.ball.center + back * (cover.ball.radius * RandomInBall(n, rng, s % 3 == 0));
    double best = 1e300;
    for (int j = 0; j < cover.count(); ++j) {
      best = std::min(best, (lt * (x - cover.centers.col(j))).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

// Independent reference: the lattice point set p0 + s B Z^n (Euclidean
// balls), its cells cut by the halfspaces of all lattice vectors with
// coefficients in [-3, 3]^n (a superset of the relevant vectors in dims 2-3
// for the catalog's reduced bases), and the projection onto a cell by
// Dykstra's alternating projections (Boyle & Dykstra 1986).
struct Reference {
  Eigen::MatrixXd basis;                         // scaled
  std::vector<Eigen::VectorXd> normals;          // lattice vectors v (scaled)
  double Dist(const Eigen::VectorXd& z) const {  // dist(z, V(0))
    const int m = static_cast<int>(normals.size());
    Eigen::VectorXd x = z;
    std::vector<Eigen::VectorXd> inc(m, Eigen::VectorXd::Zero(z.size()));
    for (int sweep = 0; sweep < 4000; ++sweep) {
      double change = 0;
      for (int j = 0; j < m; ++j) {
        const Eigen::VectorXd& v = normals[j];
        const Eigen::VectorXd y = x + inc[j];
        const double viol = y.dot(v) - v.squaredNorm() / 2;
        const Eigen::VectorXd px = viol > 0 ? Eigen::VectorXd(y - viol / v.squaredNorm() * v) : y;
        inc[j] = y - px;
        change += (px - x).squaredNorm();
        x = px;
      }
      if (change < 1e-30) break;
    }
    return (z - x).norm();
  }
};

Reference MakeReference(const Lattice& lattice, double scale) {
  Reference ref;
  ref.basis = scale * lattice.basis();
  const int n = lattice.dim();
  std::vector<int> c(n, -3);
  while (true) {
    bool zero = true;
    for (int v : c) zero = zero && v == 0;
    if (!zero) {
      Eigen::VectorXd k(n);
      for (int i = 0; i < n; ++i) k[i] = c[i];
      ref.normals.push_back(ref.basis * k);
    }
    int i = 0;
    while (i < n && ++c[i] > 3) c[i++] = -3;
    if (i == n) break;
  }
  return ref;
}

// Checks a Euclidean cover against the reference clip: every lattice point
// whose cell is clearly inside (dist < R - tol) is kept, every clearly
// outside one (dist > R + tol) is not; every sampled point's nearest lattice
// point is kept; the cover covers.
void CheckAgainstReference(const BallCover& cover, const Lattice& lattice, const std::string& tag) {
  SCOPED_TRACE(tag);
  ASSERT_GT(cover.count(), 0);
  const int n = lattice.dim();
  const double scale = cover.eps / std::sqrt(lattice.covering_radius()->squared);
  const Reference ref = MakeReference(lattice, scale);
  const Eigen::VectorXd p0 = cover.centers.col(0);
  const Eigen::VectorXd& c = cover.ball.center;
  const double r = cover.ball.radius;
  auto is_kept = [&](const Eigen::VectorXd& p) {
    for (int j = 0; j < cover.count(); ++j) {
      if ((cover.centers.col(j) - p).norm() < 1e-9 * cover.eps) return true;
    }
    return false;
  };
  // Lattice points around c: coefficients of c - p0 plus a box.
  const Eigen::VectorXd kc = ref.basis.inverse() * (c - p0);
  const int span = static_cast<int>(std::ceil((r + cover.eps) / (scale * 0.3))) + 2;
  std::vector<Eigen::VectorXd> points;
  std::vector<int> idx(n, -span);
  int kept_ref = 0, tol_band = 0;
  while (true) {
    Eigen::VectorXd k(n);
    for (int i = 0; i < n; ++i) k[i] = std::round(kc[i]) + idx[i];
    const Eigen::VectorXd p = p0 + ref.basis * k;
    if ((p - c).norm() <= r + 1.01 * cover.eps) {
      points.push_back(p);
      const double d = ref.Dist(c - p);
      const bool kept = is_kept(p);
      if (d < r - 1e-7 * r) {
        EXPECT_TRUE(kept) << "cell at " << p.transpose() << " meets the ball (dist " << d
                          << " < R = " << r << ") but was dropped";
        ++kept_ref;
      } else if (d > r + 1e-7 * r) {
        EXPECT_FALSE(kept) << "cell at " << p.transpose() << " misses the ball (dist " << d
                           << " > R = " << r << ") but was kept";
      } else {
        ++tol_band;
      }
    }
    int i = 0;
    while (i < n && ++idx[i] > span) idx[i++] = -span;
    if (i == n) break;
  }
  EXPECT_GE(cover.count(), kept_ref);
  EXPECT_LE(cover.count(), kept_ref + tol_band);
  // Conservativeness by sampling: each sampled point's nearest lattice
  // point is kept.
  std::mt19937_64 rng(7);
  for (int s = 0; s < 3000; ++s) {
    const Eigen::VectorXd x = c + r * RandomInBall(n, rng, s % 2 == 0);
    int best = -1;
    double bd = 1e300;
    for (std::size_t j = 0; j < points.size(); ++j) {
      const double d = (points[j] - x).norm();
      if (d < bd) {
        bd = d;
        best = static_cast<int>(j);
      }
    }
    ASSERT_GE(best, 0);
    EXPECT_TRUE(is_kept(points[best])) << "sample " << x.transpose() << " (seed 7)";
    EXPECT_LE(bd, cover.eps * (1 + 1e-9));
  }
  EXPECT_LE(SampledGap(cover, 3000, 11), cover.eps * (1 + 1e-9));
}

TEST(LatticeCoverTest, PaperExampleCenteredGives13) {
  const Lattice& hex = Get("hexagonal");
  const BallCover cover =
      MakeLatticeCover(MakeBall(Eigen::Vector2d(0.3, -0.2), 0.027404), 0.011662, hex);
  EXPECT_EQ(cover.count(), 13);  // paper Fig. 4
  EXPECT_EQ(cover.method, "lattice:A2*:centered");
  EXPECT_EQ(cover.lattice, "A2*");
  EXPECT_EQ(cover.certificate.kind, CertificateKind::kLattice);
  EXPECT_TRUE(cover.certificate.covered);
  EXPECT_DOUBLE_EQ(cover.certificate.max_gap, 0.011662);
  EXPECT_LE((cover.certificate.witness - cover.ball.center).norm(), 0.027404);
  EXPECT_NE(cover.certificate.method.find("deep hole"), std::string::npos)
      << cover.certificate.method;
  // A centre at c.
  double dmin = 1e9;
  for (int j = 0; j < cover.count(); ++j)
    dmin = std::min(dmin, (cover.centers.col(j) - cover.ball.center).norm());
  EXPECT_LT(dmin, 1e-12);
  CheckAgainstReference(cover, hex, "paper centred");
}

TEST(LatticeCoverTest, PaperExampleOptimizedGivesFewer) {
  const Lattice& hex = Get("hexagonal");
  LatticeCoverOptions opt;
  opt.placement = Placement::kOptimized;
  const BallCover cover =
      MakeLatticeCover(MakeBall(Eigen::Vector2d(0.3, -0.2), 0.027404), 0.011662, hex, opt);
  std::cout << "paper example, optimised placement: N = " << cover.count() << "\n";
  EXPECT_LT(cover.count(), 13);
  EXPECT_EQ(cover.method, "lattice:A2*:optimized");
  // Deterministic for a seed.
  EXPECT_EQ(MakeLatticeCover(cover.ball, cover.eps, hex, opt).centers, cover.centers);
  CheckAgainstReference(cover, hex, "paper optimised");
  const LatticeCoverCount count = CountLatticeCover(cover.ball, cover.eps, hex, opt);
  EXPECT_TRUE(count.exact);
  EXPECT_EQ(count.count, cover.count());
}

TEST(LatticeCoverTest, PaperFig2HalfRadiusGives7) {
  const Lattice& hex = Get("hexagonal");
  for (double r : {1.0, 0.027404, 3.0}) {
    const BallCover cover = MakeLatticeCover(MakeBall(Eigen::Vector2d(1.0, 2.0), r), r / 2, hex);
    EXPECT_EQ(cover.count(), 7) << "R = " << r;  // paper Fig. 2: r = R/2
    EXPECT_LE(SampledGap(cover, 4000, 3), cover.eps * (1 + 1e-9));
  }
  // Slightly larger R: the six tangent cells now meet the ball.
  EXPECT_EQ(MakeLatticeCover(MakeBall(Eigen::Vector2d(0, 0), 1.0 + 1e-6), 0.5, hex).count(), 13);
}

TEST(LatticeCoverTest, AgreesWithIndependentClipIn2DAnd3D) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::string name : {"hexagonal", "Z2", "A2", "bcc", "fcc", "Z3"}) {
    const Lattice& lat = Get(name);
    const int n = lat.dim();
    for (double ratio : {1.3, 2.0, 2.7, 4.1}) {
      for (Placement placement : {Placement::kCentered, Placement::kOptimized}) {
        Eigen::VectorXd c(n);
        for (int i = 0; i < n; ++i) c[i] = u(rng);
        LatticeCoverOptions opt;
        opt.placement = placement;
        opt.optimization_starts = 4;
        const double eps = 0.1;
        const BallCover cover = MakeLatticeCover(MakeBall(c, ratio * eps), eps, lat, opt);
        CheckAgainstReference(cover, lat,
                              name + " R/eps=" + std::to_string(ratio) + " " + ToString(placement));
        if (placement == Placement::kOptimized) {
          EXPECT_LE(cover.count(), MakeLatticeCover(MakeBall(c, ratio * eps), eps, lat).count());
        }
      }
    }
  }
}

TEST(LatticeCoverTest, TighterThanRPlusEps) {
  // Summed over many radii, the clip keeps clearly fewer points than the
  // wasteful rule "all points within R + eps".
  // (Round cells such as A2*'s are close to the R + eps rule; the cube of
  // Z3, with inradius rho / sqrt 3, shows the difference clearly.)
  for (const std::string name : {"hexagonal", "bcc", "Z3"}) {
    const Lattice& lat = Get(name);
    const int n = lat.dim();
    const Eigen::MatrixXd b = lat.basis() / std::sqrt(lat.covering_radius()->squared);
    std::int64_t kept = 0, within = 0;
    for (double r = 3.0; r < 8.0; r += 0.37) {
      kept += MakeLatticeCover(MakeBall(Eigen::VectorXd::Zero(n), r), 1.0, lat).count();
      std::vector<int> idx(n, -20);
      while (true) {
        Eigen::VectorXd k(n);
        for (int i = 0; i < n; ++i) k[i] = idx[i];
        if ((b * k).norm() <= r + 1.0) ++within;
        int i = 0;
        while (i < n && ++idx[i] > 20) idx[i++] = -20;
        if (i == n) break;
      }
    }
    EXPECT_LT(kept, within) << name;
    if (name == "Z3") {
      EXPECT_LT(static_cast<double>(kept), 0.96 * static_cast<double>(within));
    }
    std::cout << name << ": kept " << kept << " of " << within << " within R + eps\n";
  }
}

TEST(LatticeCoverTest, Ellipsoid) {
  const Lattice& hex = Get("hexagonal");
  Ball ball = MakeBall(Eigen::Vector2d(0.5, 0.5), 0.3);
  ball.P = (Eigen::Matrix2d() << 4.0, 1.0, 1.0, 2.0).finished();
  const BallCover cover = MakeLatticeCover(ball, 0.05, hex);
  EXPECT_EQ(cover.count(),
            MakeLatticeCover(MakeBall(Eigen::Vector2d(0, 0), 0.3), 0.05, hex).count());
  EXPECT_LE(SampledGap(cover, 5000, 9), 0.05 * (1 + 1e-9));
  // Centres are in the original coordinates: one at c.
  double dmin = 1e9;
  for (int j = 0; j < cover.count(); ++j)
    dmin = std::min(dmin, (cover.centers.col(j) - ball.center).norm());
  EXPECT_LT(dmin, 1e-12);
  const Eigen::VectorXd w = cover.certificate.witness - ball.center;
  EXPECT_LE(std::sqrt(w.dot(ball.P * w)), 0.3 * (1 + 1e-12));
  LatticeCoverOptions opt;
  opt.placement = Placement::kOptimized;
  const BallCover opt_cover = MakeLatticeCover(ball, 0.05, hex, opt);
  EXPECT_LE(opt_cover.count(), cover.count());
  EXPECT_LE(SampledGap(opt_cover, 5000, 10), 0.05 * (1 + 1e-9));
}

TEST(LatticeCoverTest, HigherDimensionsCover) {
  for (const std::string name : {"D4", "E8"}) {
    const Lattice& lat = Get(name);
    const int n = lat.dim();
    const BallCover cover = MakeLatticeCover(MakeBall(Eigen::VectorXd::Zero(n), 1.6), 1.0, lat);
    EXPECT_LE(SampledGap(cover, 2000, 4), 1.0 * (1 + 1e-9)) << name;
    EXPECT_EQ(CountLatticeCover(cover.ball, 1.0, lat).count, cover.count()) << name;
  }
}

TEST(LatticeCoverTest, CountingExactAndEstimate) {
  const Lattice& hex = Get("hexagonal");
  const Ball ball = MakeBall(Eigen::Vector2d(0, 0), 20.0);
  const BallCover cover = MakeLatticeCover(ball, 1.0, hex);
  LatticeCoverCount exact = CountLatticeCover(ball, 1.0, hex);
  EXPECT_TRUE(exact.exact);
  EXPECT_EQ(exact.count, cover.count());
  EXPECT_NE(exact.method.find("enumeration"), std::string::npos);
  LatticeCoverOptions small;
  small.max_points = 100;
  const LatticeCoverCount est = CountLatticeCover(ball, 1.0, hex, small);
  EXPECT_FALSE(est.exact);
  EXPECT_NE(est.method.find("estimate"), std::string::npos) << est.method;
  EXPECT_NEAR(static_cast<double>(est.count), static_cast<double>(cover.count()),
              0.1 * cover.count());
  ExpectInvalidArgument([&] { MakeLatticeCover(ball, 1.0, hex, small); },
                        {"max_points", "estimated"});
  // A huge cover is estimated without enumeration.
  const Lattice& leech = Get("Leech");
  LatticeCoverOptions few_paths;
  few_paths.estimate_paths = 200;  // the error bar is not what this checks
  const LatticeCoverCount big =
      CountLatticeCover(MakeBall(Eigen::VectorXd::Zero(24), 10.0), 1.0, leech, few_paths);
  EXPECT_FALSE(big.exact);
  EXPECT_GT(big.count, 1000000);
  EXPECT_GT(big.standard_error, 0.0);
}

// The sampled estimate beyond the budget against the enumeration of the same
// cover (an independent count: every candidate, not a sample of paths), for
// each placement, and the volume formula with estimate_paths = 0.
TEST(LatticeCoverTest, EstimateBeyondTheBudgetIsWithinItsStandardError) {
  struct Case {
    const char* name;
    double ratio;
    Placement placement;
  };
  for (const Case& c :
       {Case{"SC8", 2.0, Placement::kCentered}, Case{"A7*", 2.0, Placement::kCentered},
        Case{"D5*", 3.0, Placement::kAnchored}, Case{"E6*", 2.0, Placement::kOptimized}}) {
    SCOPED_TRACE(c.name);
    const Lattice& l = Get(c.name);
    const int n = l.dim();
    const Ball ball = MakeBall(Eigen::VectorXd::Zero(n), c.ratio);
    LatticeCoverOptions exact_options;
    exact_options.placement =
        c.placement == Placement::kOptimized ? Placement::kCentered : c.placement;
    if (c.placement == Placement::kAnchored)
      exact_options.anchor = Eigen::VectorXd::Constant(n, 0.3);
    const LatticeCoverCount exact = CountLatticeCover(ball, 1.0, l, exact_options);
    ASSERT_TRUE(exact.exact);
    LatticeCoverOptions small = exact_options;
    small.placement = c.placement;
    small.max_points = 100;
    small.estimate_paths = 10000;
    const LatticeCoverCount est = CountLatticeCover(ball, 1.0, l, small);
    EXPECT_FALSE(est.exact);
    EXPECT_NE(est.method.find("random descents of the enumeration tree"), std::string::npos)
        << est.method;
    EXPECT_GT(est.standard_error, 0.0);
    // The error bar is small enough to mean something ...
    EXPECT_LT(est.standard_error, 0.03 * static_cast<double>(exact.count));
    // ... and the estimate lies within it (4 sigma: a false alarm 1 in 15000).
    EXPECT_LE(std::abs(static_cast<double>(est.count - exact.count)), 4 * est.standard_error)
        << est.count << " vs " << exact.count;
    if (c.placement == Placement::kOptimized) {
      EXPECT_NE(est.method.find("centred placement (the offset search needs exact clips)"),
                std::string::npos)
          << est.method;
    }
    // Deterministic for the seed; another seed gives another sample.
    EXPECT_EQ(CountLatticeCover(ball, 1.0, l, small).count, est.count);
    small.seed = 2;
    EXPECT_NE(CountLatticeCover(ball, 1.0, l, small).standard_error, est.standard_error);
    small.estimate_paths = 0;
    const LatticeCoverCount volume = CountLatticeCover(ball, 1.0, l, small);
    EXPECT_FALSE(volume.exact);
    EXPECT_EQ(volume.standard_error, 0.0);
    EXPECT_NE(volume.method.find("vol(B(R + t)) / vol(cell)"), std::string::npos) << volume.method;
  }
  LatticeCoverOptions bad;
  bad.estimate_paths = -1;
  ExpectInvalidArgument(
      [&] { CountLatticeCover(MakeBall(Eigen::Vector2d(0, 0), 2.0), 1.0, Get("hexagonal"), bad); },
      {"estimate_paths = -1"});
}

// Steiner's formula: the cell of Z^n is the unit cube C, so the offset mean
// is vol(C + B(0, r)) = sum_k C(n, k) V_k r^k; the hexagonal cell of
// circumradius rho has area (3 sqrt 3 / 2) rho^2 and perimeter 6 rho, so
// vol(H + B(0, r)) / vol(H) = 1 + (6 rho r + pi r^2) / area. r = (R / eps) rho
// at the lattice's own scale.
TEST(MeanLatticeCoverCountTest, MatchesSteinersFormula) {
  for (int n : {2, 3, 5}) {
    SCOPED_TRACE(n);
    const Lattice& z = Get("Z" + std::to_string(n));
    for (double ratio : {1.25, 3.0}) {
      const double r = ratio * std::sqrt(n) / 2;
      double oracle = 0;
      for (int k = 0; k <= n; ++k) {
        oracle += std::tgamma(n + 1.0) / (std::tgamma(k + 1.0) * std::tgamma(n - k + 1.0)) *
                  std::pow(M_PI, k / 2.0) / std::tgamma(k / 2.0 + 1) * std::pow(r, k);
      }
      const MeanLatticeCoverCount m = EstimateMeanLatticeCoverCount(
          MakeBall(Eigen::VectorXd::Zero(n), ratio), 1.0, z, 20000, 1);
      EXPECT_LT(m.standard_error, 0.01 * oracle);
      EXPECT_LE(std::abs(m.mean - oracle), 4 * m.standard_error) << m.mean << " vs " << oracle;
      EXPECT_EQ(m.samples, 20000);
    }
  }
  const double ratio = 2.0;
  const double area = 1.5 * std::sqrt(3.0);  // rho = 1
  const double oracle = 1 + (6 * ratio + M_PI * ratio * ratio) / area;
  const MeanLatticeCoverCount m = EstimateMeanLatticeCoverCount(
      MakeBall(Eigen::Vector2d(0.4, -1.0), 2.0 * 0.7), 0.7, Get("hexagonal"), 20000, 3);
  EXPECT_LE(std::abs(m.mean - oracle), 4 * m.standard_error) << m.mean << " vs " << oracle;
  EXPECT_NE(m.method.find("some offset has N <= E N"), std::string::npos) << m.method;
}

// The mean over offsets, against exact clips at random offsets (anchored
// placement); no offset can be worse than every other, so the optimised
// count is at most the mean.
TEST(MeanLatticeCoverCountTest, IsTheAverageOfExactCountsAtRandomOffsets) {
  const Lattice& l = Get("D5*");
  const Ball ball = MakeBall(Eigen::VectorXd::Zero(5), 2.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double sum = 0, sum2 = 0;
  const int trials = 300;
  for (int i = 0; i < trials; ++i) {
    LatticeCoverOptions o;
    o.placement = Placement::kAnchored;
    o.anchor = Eigen::VectorXd(5);
    for (int j = 0; j < 5; ++j) o.anchor[j] = u(rng);
    const double c = static_cast<double>(CountLatticeCover(ball, 1.0, l, o).count);
    sum += c;
    sum2 += c * c;
  }
  const double avg = sum / trials;
  const double avg_se = std::sqrt((sum2 / trials - avg * avg) / trials);
  const MeanLatticeCoverCount m = EstimateMeanLatticeCoverCount(ball, 1.0, l, 20000, 1);
  EXPECT_LE(std::abs(m.mean - avg), 4 * std::hypot(m.standard_error, avg_se))
      << m.mean << " +- " << m.standard_error << " vs " << avg << " +- " << avg_se;
#ifndef SPHERECOVER_INSTRUMENTED
  // The offset search was 84 % of this test under the sanitizers (29 s in
  // the fresh-clone CI of 07093d4); it runs instrumented in the optimised
  // placement tests (LatticeCoverTest.*, CoveringTableTest.*).
  LatticeCoverOptions opt;
  opt.placement = Placement::kOptimized;
  EXPECT_LE(static_cast<double>(CountLatticeCover(ball, 1.0, l, opt).count),
            m.mean + 4 * m.standard_error);
#endif
}

TEST(MeanLatticeCoverCountTest, RejectsBadArguments) {
  const Lattice& hex = Get("hexagonal");
  EXPECT_THROW(EstimateMeanLatticeCoverCount(MakeBall(Eigen::Vector2d(0, 0), 1.0), 0.0, hex, 10, 1),
               InvalidArgumentError);
  EXPECT_THROW(
      EstimateMeanLatticeCoverCount(MakeBall(Eigen::Vector3d(0, 0, 0), 1.0), 1.0, hex, 10, 1),
      InvalidArgumentError);
  ExpectInvalidArgument(
      [&] { EstimateMeanLatticeCoverCount(MakeBall(Eigen::Vector2d(0, 0), 1.0), 1.0, hex, 0, 1); },
      {"samples = 0"});
}

// The lattice coefficients of (x - anchor) / scale, in the reduced
// coordinates y = L'(x - c) of an ellipsoid (identity for a Euclidean ball),
// must be integers: every centre is a point of one fixed lattice through the
// anchor. The check uses only the lattice's basis, not the cover's frame.
double MaxFractionalCoefficient(const BallCover& cover, const Lattice& lattice,
                                const Eigen::VectorXd& anchor) {
  const int n = lattice.dim();
  Eigen::MatrixXd lt = Eigen::MatrixXd::Identity(n, n);
  if (!cover.ball.euclidean()) lt = cover.ball.P.llt().matrixL().transpose();
  const double scale = cover.eps / std::sqrt(lattice.covering_radius()->squared);
  const Eigen::MatrixXd inv = (scale * lattice.basis()).inverse();
  double worst = 0;
  for (int j = 0; j < cover.count(); ++j) {
    const Eigen::VectorXd k = inv * (lt * (cover.centers.col(j) - anchor));
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(k[i] - std::round(k[i])));
  }
  return worst;
}

// A capped offset search evaluates the starts first: with 2 clips it is the
// better of the centred offset and a deep hole at the centre (the anchored
// cover through c - eps/rho * hole, an independent placement of the same
// offset), and more clips never make it worse.
TEST(LatticeCoverTest, CappedOffsetSearchComparesTheStartsFirst) {
  for (const char* name : {"A5*", "E6*", "A3*"}) {
    SCOPED_TRACE(name);
    const Lattice& l = Get(name);
    const int n = l.dim();
    const Ball ball = MakeBall(Eigen::VectorXd::Zero(n), 2.0);
    const double scale = 1.0 / std::sqrt(l.covering_radius()->squared);
    LatticeCoverOptions hole;
    hole.placement = Placement::kAnchored;
    hole.anchor = -scale * l.covering_radius()->deep_hole;
    const std::int64_t centred = CountLatticeCover(ball, 1.0, l).count;
    const std::int64_t at_hole = CountLatticeCover(ball, 1.0, l, hole).count;
    LatticeCoverOptions capped;
    capped.placement = Placement::kOptimized;
    capped.max_clips = 2;
    const LatticeCoverCount two = CountLatticeCover(ball, 1.0, l, capped);
    ASSERT_TRUE(two.exact);
    EXPECT_EQ(two.count, std::min(centred, at_hole)) << centred << " " << at_hole;
    capped.max_clips = 60;
    const std::int64_t sixty = CountLatticeCover(ball, 1.0, l, capped).count;
    EXPECT_LE(sixty, two.count);
    const BallCover cover = MakeLatticeCover(ball, 1.0, l, capped);
    EXPECT_EQ(cover.count(), sixty);
    EXPECT_NE(cover.certificate.method.find("clips of at most 60"), std::string::npos)
        << cover.certificate.method;
  }
  LatticeCoverOptions bad;
  bad.max_clips = -1;
  ExpectInvalidArgument(
      [&] { CountLatticeCover(MakeBall(Eigen::Vector2d(0, 0), 2.0), 1.0, Get("hexagonal"), bad); },
      {"max_clips = -1"});
}

TEST(LatticeCoverTest, AnchoredPlacementUsesOneFixedLattice) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::string name : {"hexagonal", "bcc", "Z3", "E8", "Z13"}) {
    const Lattice& lat = Get(name);
    const int n = lat.dim();
    const double eps = 0.1;
    Eigen::VectorXd anchor(n), c1(n);
    for (int i = 0; i < n; ++i) {
      anchor[i] = 3.0 * u(rng);
      c1[i] = u(rng);
    }
    LatticeCoverOptions opt;
    opt.placement = Placement::kAnchored;
    opt.anchor = anchor;
    const double ratio = n <= 3 ? 2.7 : n <= 8 ? 1.3 : 0.5;
    // Two overlapping balls: their centres come from the same lattice, so
    // the centres near the overlap coincide.
    const Eigen::VectorXd c2 = c1 + Eigen::VectorXd::Constant(n, 0.6 * ratio * eps / std::sqrt(n));
    const BallCover a = MakeLatticeCover(MakeBall(c1, ratio * eps), eps, lat, opt);
    const BallCover b = MakeLatticeCover(MakeBall(c2, ratio * eps), eps, lat, opt);
    SCOPED_TRACE(name);
    EXPECT_EQ(a.method, "lattice:" + lat.name() + ":anchored");
    EXPECT_NE(a.certificate.method.find("anchored placement (a lattice point at the anchor ("),
              std::string::npos)
        << a.certificate.method;
    EXPECT_LT(MaxFractionalCoefficient(a, lat, anchor), 1e-9);
    EXPECT_LT(MaxFractionalCoefficient(b, lat, anchor), 1e-9);
    int shared = 0;
    for (int i = 0; i < a.count(); ++i) {
      for (int j = 0; j < b.count(); ++j) {
        if ((a.centers.col(i) - b.centers.col(j)).norm() < 1e-9 * eps) ++shared;
      }
    }
    EXPECT_GT(shared, 0);
    EXPECT_LE(SampledGap(a, 2000, 21), eps * (1 + 1e-9));
    if (n <= 3) CheckAgainstReference(a, lat, name + " anchored");
    const LatticeCoverCount count = CountLatticeCover(a.ball, eps, lat, opt);
    EXPECT_TRUE(count.exact);
    EXPECT_EQ(count.count, a.count());
  }
}

TEST(LatticeCoverTest, AnchoredAtTheCentreIsCentred) {
  const Lattice& hex = Get("hexagonal");
  const Ball ball = MakeBall(Eigen::Vector2d(0.3, -0.2), 0.027404);
  LatticeCoverOptions opt;
  opt.placement = Placement::kAnchored;
  opt.anchor = ball.center;
  const BallCover anchored = MakeLatticeCover(ball, 0.011662, hex, opt);
  const BallCover centred = MakeLatticeCover(ball, 0.011662, hex);
  ASSERT_EQ(anchored.count(), 13);  // paper Fig. 4
  ASSERT_EQ(centred.count(), 13);
  for (int i = 0; i < centred.count(); ++i) {
    double best = 1e300;
    for (int j = 0; j < anchored.count(); ++j) {
      best = std::min(best, (centred.centers.col(i) - anchored.centers.col(j)).norm());
    }
    EXPECT_LT(best, 1e-15) << "centre " << i;
  }
  // No anchor: the origin.
  LatticeCoverOptions origin;
  origin.placement = Placement::kAnchored;
  const BallCover o = MakeLatticeCover(ball, 0.011662, hex, origin);
  EXPECT_LT(MaxFractionalCoefficient(o, hex, Eigen::Vector2d::Zero()), 1e-9);
  EXPECT_NE(o.certificate.method.find("at the anchor 0)"), std::string::npos)
      << o.certificate.method;
}

TEST(LatticeCoverTest, AnchoredEllipsoid) {
  const Lattice& lat = Get("A3*");
  Ball ball = MakeBall(Eigen::Vector3d(0.5, -0.25, 1.0), 0.3);
  ball.P = (Eigen::Matrix3d() << 4.0, 1.0, 0.0, 1.0, 2.0, 0.5, 0.0, 0.5, 1.0).finished();
  LatticeCoverOptions opt;
  opt.placement = Placement::kAnchored;
  opt.anchor = Eigen::Vector3d(-2.0, 0.7, 0.1);
  const BallCover cover = MakeLatticeCover(ball, 0.05, lat, opt);
  EXPECT_LT(MaxFractionalCoefficient(cover, lat, opt.anchor), 1e-9);
  EXPECT_LE(SampledGap(cover, 5000, 23), 0.05 * (1 + 1e-9));
}

TEST(LatticeCoverTest, AnchoredBadInput) {
  const Lattice& hex = Get("hexagonal");
  const Ball ball = MakeBall(Eigen::Vector2d(0, 0), 1.0);
  auto expect_throw = [&](const LatticeCoverOptions& o, const std::string& word) {
    try {
      MakeLatticeCover(ball, 0.1, hex, o);
      ADD_FAILURE() << "expected InvalidArgumentError mentioning " << word;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
    EXPECT_THROW(CountLatticeCover(ball, 0.1, hex, o), InvalidArgumentError);
  };
  LatticeCoverOptions o;
  o.anchor = Eigen::Vector2d(1, 2);  // placement centred: the anchor would be ignored
  expect_throw(o, "placement = centered does not use it");
  o.placement = Placement::kOptimized;
  expect_throw(o, "placement = optimized does not use it");
  o.placement = Placement::kAnchored;
  o.anchor = Eigen::Vector2d(1, std::nan(""));
  expect_throw(o, "anchor[1] = nan is not finite");
  o.anchor = Eigen::Vector3d(1, 2, 3);
  expect_throw(o, "options.anchor has 3 entries, but the ball has dimension 2");
  o.anchor = Eigen::Vector2d(1e300, 0);
  expect_throw(o, "too far");
}

TEST(LatticeCoverTest, BadInput) {
  const Lattice& hex = Get("hexagonal");
  const Ball ball = MakeBall(Eigen::Vector2d(0, 0), 1.0);
  auto expect_throw = [&](const Ball& b, double eps, const Lattice& lat,
                          const LatticeCoverOptions& o, const std::string& word) {
    try {
      MakeLatticeCover(b, eps, lat, o);
      ADD_FAILURE() << "expected InvalidArgumentError mentioning " << word;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
    EXPECT_THROW(CountLatticeCover(b, eps, lat, o), InvalidArgumentError);
  };
  expect_throw(ball, 0.0, hex, {}, "eps");
  expect_throw(ball, -1.0, hex, {}, "eps");
  expect_throw(ball, std::nan(""), hex, {}, "eps");
  expect_throw(MakeBall(Eigen::Vector2d(0, 0), 0.0), 0.1, hex, {}, "radius");
  expect_throw(MakeBall(Eigen::Vector2d(0, std::nan("")), 1.0), 0.1, hex, {}, "center");
  expect_throw(MakeBall(Eigen::Vector3d(0, 0, 0), 1.0), 0.1, hex, {}, "dimension");
  LatticeCoverOptions bad;
  bad.max_points = 0;
  expect_throw(ball, 0.1, hex, bad, "max_points");
  bad = {};
  bad.optimization_starts = -1;
  expect_throw(ball, 0.1, hex, bad, "optimization_starts");
  for (const Lattice& lat : Catalog::Default().lattices()) {
    if (lat.covering_radius() &&
        lat.covering_radius()->certificate == RadiusCertificate::kLowerBound) {
      expect_throw(MakeBall(Eigen::VectorXd::Zero(lat.dim()), 1.0), 0.5, lat, {}, "certified");
      break;
    }
  }
  Lattice bare("bare", Eigen::Matrix2d::Identity());
  expect_throw(ball, 0.1, bare, {}, "certified");
}

}  // namespace lattice_cover_test
}  // namespace spherecover

namespace spherecover {
namespace lattice_cover_test {

TEST(LatticeCoverTest, AboveTwelveDimensionsConservativeClip) {
  // n > 12: the cell superset from the shortest vectors (see the header).
  const Lattice& lat = Get("Z13");
  const BallCover cover = MakeLatticeCover(MakeBall(Eigen::VectorXd::Zero(13), 0.5), 1.0, lat);
  EXPECT_NE(cover.certificate.method.find("conservative"), std::string::npos);
  EXPECT_LE(SampledGap(cover, 1000, 6), 1.0 * (1 + 1e-9));
  // Z^13 centred, at its own scale (rho = sqrt(13)/2, so R = 0.5 becomes
  // R^2 = 13/16): the cell of k is the unit cube around k and meets the ball
  // iff sum_i max(|k_i| - 1/2, 0)^2 < 13/16, i.e. |k_i| <= 1 with at most 3
  // nonzero: 1 + 13*2 + 78*4 + 286*8 = 2627. The shortest vectors cut out
  // exactly the cube, so the conservative clip is exact here (R + eps would
  // keep far more).
  EXPECT_EQ(cover.count(), 2627);
}

// RankLatticesByCount: its first lattice's cover, built and listed by
// MakeLatticeCover (not counted), is no larger than that of any certified
// catalog lattice of the dimension, and the order is by those covers' sizes.
void ExpectRankedByListedCovers(const Ball& ball, double eps, const LatticeCoverOptions& o) {
  const std::vector<LatticeCandidate> ranked =
      RankLatticesByCount(ball, eps, Catalog::Default(), o);
  ASSERT_FALSE(ranked.empty());
  int certified = 0;
  for (const Lattice& l : Catalog::Default().lattices()) {
    if (l.dim() != ball.dim() || !l.covering_radius()) continue;
    const RadiusCertificate c = l.covering_radius()->certificate;
    if (c == RadiusCertificate::kComputed || c == RadiusCertificate::kLiterature ||
        c == RadiusCertificate::kUpperBound) {
      ++certified;
    }
  }
  EXPECT_EQ(static_cast<int>(ranked.size()), certified);
  std::int64_t previous = 0;
  for (const LatticeCandidate& c : ranked) {
    ASSERT_TRUE(c.count.exact) << c.lattice->name() << ": " << c.count.method;
    const BallCover cover = MakeLatticeCover(ball, eps, *c.lattice, o);
    EXPECT_EQ(cover.count(), c.count.count) << c.lattice->name();
    EXPECT_GE(cover.count(), previous) << c.lattice->name();
    EXPECT_TRUE(cover.certificate.covered);
    previous = cover.count();
  }
}

// CertifiedLattices: exactly the catalog entries of the dimension whose
// covering radius is certified; in 13-D the Coxeter lattices A13^r carry
// only the adversarial search's lower bound and are left out.
TEST(RankLatticesByCountTest, CertifiedLatticesLeaveOutLowerBoundEntries) {
  const Catalog& catalog = Catalog::Default();
  for (int n : {8, 13}) {
    int expected = 0;
    for (const Lattice& l : catalog.lattices()) {
      if (l.dim() != n || !l.covering_radius()) continue;
      const RadiusCertificate c = l.covering_radius()->certificate;
      if (c != RadiusCertificate::kLowerBound && c != RadiusCertificate::kUnknown) ++expected;
    }
    const std::vector<const Lattice*> got = CertifiedLattices(catalog, n);
    EXPECT_EQ(static_cast<int>(got.size()), expected) << n;
    for (const Lattice* l : got) {
      EXPECT_EQ(l->dim(), n);
      EXPECT_NE(l->covering_radius()->certificate, RadiusCertificate::kLowerBound) << l->name();
    }
  }
  // The catalog still has entries with only a lower bound (Coxeter
  // lattices whose radius is not certified): none of them is a candidate.
  int lower_bound_entries = 0;
  for (const Lattice& l : catalog.lattices()) {
    if (!l.covering_radius() || l.covering_radius()->certificate != RadiusCertificate::kLowerBound)
      continue;
    ++lower_bound_entries;
    for (const Lattice* c : CertifiedLattices(catalog, l.dim())) EXPECT_NE(c->name(), l.name());
  }
  EXPECT_GT(lower_bound_entries, 0);
  EXPECT_TRUE(CertifiedLattices(catalog, 30).empty());
}

TEST(RankLatticesByCountTest, PaperExampleTakesTheHexagonalLattice) {
  const Ball ball = MakeBall(Eigen::Vector2d(0.0, 0.0), 0.027404);
  const std::vector<LatticeCandidate> ranked =
      RankLatticesByCount(ball, 0.011662, Catalog::Default());
  ASSERT_FALSE(ranked.empty());
  EXPECT_EQ(ranked.front().lattice->name(), "A2*");
  EXPECT_EQ(ranked.front().count.count, 13);  // paper Fig. 4
  ExpectRankedByListedCovers(ball, 0.011662, {});
}

// In 8-D the thinnest lattice is not the one with the fewest centres at every
// ratio (docs/covers.md): at R/eps = 1.25 the ranking must not take
// best_covering(8) when another certified lattice needs fewer balls, and
// whatever it takes is no worse than best_covering(8).
TEST(RankLatticesByCountTest, EightDimensionsBeatsTheThinnestAtSmallRatio) {
  const Ball ball = MakeBall(Eigen::VectorXd::Zero(8), 1.25);
  const std::vector<LatticeCandidate> ranked = RankLatticesByCount(ball, 1.0, Catalog::Default());
  const BallCover thinnest = MakeLatticeCover(ball, 1.0, best_covering(8));
  ASSERT_FALSE(ranked.empty());
  EXPECT_LE(ranked.front().count.count, thinnest.count());
  std::printf("R/eps = 1.25 in 8-D: %s %lld balls, %s %d\n", ranked.front().lattice->name().c_str(),
              static_cast<long long>(ranked.front().count.count), best_covering(8).name().c_str(),
              thinnest.count());
  EXPECT_LT(ranked.front().count.count, thinnest.count())
      << "best_covering(8) = " << best_covering(8).name() << " is also the fewest here";
  ExpectRankedByListedCovers(ball, 1.0, {});
}

TEST(RankLatticesByCountTest, RejectsBadArguments) {
  EXPECT_THROW(
      RankLatticesByCount(MakeBall(Eigen::Vector2d(0.0, 0.0), 1.0), 0.0, Catalog::Default()),
      InvalidArgumentError);
  EXPECT_THROW(
      RankLatticesByCount(MakeBall(Eigen::Vector2d(0.0, 0.0), -1.0), 1.0, Catalog::Default()),
      InvalidArgumentError);
}

// A cover of a ball far from the origin holds as stored: the centres, rounded
// to doubles near c, cover the ball at eps (the lattice is placed at eps
// less that rounding), checked on the centres taken relative to c exactly
// (GMP) and certified at the origin; or, where doubles near c cannot resolve
// eps, the request is refused with the reason.
TEST(LatticeCoverTest, FarFromTheOriginTheStoredCentresCoverOrTheRequestIsRefused) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int covered = 0, refused = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int dim = 2 + trial % 2;
    const double R = std::pow(10.0, -12.0 + 24.0 * u(rng));
    const double eps = R / (1.2 + 1.5 * u(rng));
    Ball ball;
    ball.center = Eigen::VectorXd::Zero(dim);
    for (int k = 0; k < dim; ++k)
      ball.center[k] = (u(rng) < 0.5 ? -1 : 1) * R * std::pow(10.0, 15.0 * u(rng));
    ball.radius = R;
    SCOPED_TRACE("trial " + std::to_string(trial) + ": R = " + std::to_string(R) +
                 ", max |c_k| / R = " + std::to_string(ball.center.cwiseAbs().maxCoeff() / R));
    BallCover cover;
    try {
      cover = MakeLatticeCover(ball, eps, Get(dim == 2 ? "A2" : "A3*"));
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("too far from the origin"), std::string::npos)
          << e.what();
      // Refused only where a double near c is coarser than 1e-6 eps / sqrt(n).
      const double M = ball.center.cwiseAbs().maxCoeff();
      EXPECT_GT(std::nextafter(M, 2 * M) - M, 1e-6 * eps / std::sqrt(dim)) << e.what();
      ++refused;
      continue;
    }
    BallCover relative = cover;
    relative.ball.center.setZero();
    for (int i = 0; i < cover.count(); ++i) {
      for (int k = 0; k < dim; ++k) {
        relative.centers(k, i) =
            mpq_class(mpq_class(cover.centers(k, i)) - mpq_class(ball.center[k])).get_d();
      }
    }
    const Certificate c = CertifyExact(relative);
    EXPECT_TRUE(c.covered) << BriefReport(c, eps);
    covered += c.covered;
  }
  EXPECT_GE(covered, 10);
  EXPECT_GE(refused, 5);
}

// A count beyond 2^63 - 1 says so instead of passing int64's maximum off as
// the count: 24-D at R/eps = 1e4 is about vol(B(1e4)) / vol(Leech cell), some
// 1e96 (the unit 24-ball's volume, pi^12 / 12!, is 1.93e-3; the Leech cell's
// is 1 at covering radius sqrt 2, so at eps = 1 it is 2^-12).
TEST(LatticeCoverTest, CountBeyondInt64IsFlaggedWithTheEstimate) {
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(24);
  ball.radius = 1e4;
  LatticeCoverOptions options;
  options.estimate_paths = 50;
  const LatticeCoverCount c = CountLatticeCover(ball, 1.0, Get("Leech"), options);
  EXPECT_FALSE(c.exact);
  EXPECT_TRUE(c.saturated());
  EXPECT_EQ(c.count, std::numeric_limits<std::int64_t>::max());
  const double volume = std::pow(3.14159265358979323846, 12) / 479001600.0 * 1e96 * 4096.0;
  EXPECT_GT(c.value, 0.5 * volume);
  EXPECT_LT(c.value, 2.0 * volume);
  EXPECT_NE(c.method.find("exceeds 2^63 - 1"), std::string::npos) << c.method;
  ball.radius = 3.0;  // a small count is not flagged, and value is the count
  const LatticeCoverCount small = CountLatticeCover(ball, 1.0, Get("Leech"), options);
  EXPECT_FALSE(small.saturated());
  EXPECT_NEAR(small.value / static_cast<double>(small.count), 1.0, 1e-12);
}

// A 1-D ball so wide that the enumeration's integer coordinates pass 2^63
// (R/eps = 1e19, 1e30): the count is the volume formula's R / eps (Z1's
// cells have length 2 eps, so about R / eps of them meet the ball), not a
// sample of wrapped coordinates (1e30 once gave "about 1"; 1e19 ran out of
// memory).
TEST(LatticeCoverTest, CoordinatesBeyondInt64FallBackToTheVolumeFormula) {
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(1);
  for (double ratio : {1e19, 1e30}) {
    ball.radius = ratio;
    const LatticeCoverCount c = CountLatticeCover(ball, 1.0, Get("Z1"), LatticeCoverOptions{});
    EXPECT_FALSE(c.exact);
    EXPECT_TRUE(c.saturated());
    EXPECT_NEAR(c.value / ratio, 1.0, 1e-6) << c.method;
    EXPECT_NE(c.method.find("too wide to sample"), std::string::npos) << c.method;
  }
}

}  // namespace lattice_cover_test
}  // namespace spherecover
