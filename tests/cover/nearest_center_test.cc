// Copyright 2026 The spherecover Authors.
// The nearest-centre lookup: the decoder path agrees with a brute-force scan
// over the cover's centres, for lattice covers in several dimensions and
// placements, and for an ellipsoid.
#include "spherecover/cover/nearest_center.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>
#include <string>

#include "spherecover/core/error.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/lattice/catalog.h"

namespace spherecover {
namespace nearest_center_test {

Eigen::VectorXd RandomInBall(int n, double r, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = g(rng);
  return x.normalized() * r * std::pow(u(rng), 1.0 / n);
}

struct Case {
  std::string lattice;
  int dim;
  double ratio;
  LatticeCoverOptions::Placement placement;
};

TEST(NearestCenter, DecoderAgreesWithBruteForce) {
  const Case cases[] = {{"A2*", 2, 2.35, LatticeCoverOptions::Placement::kCentered},
                        {"A2*", 2, 2.35, LatticeCoverOptions::Placement::kOptimized},
                        {"A3*", 3, 3.0, LatticeCoverOptions::Placement::kOptimized},
                        {"E8", 8, 1.2, LatticeCoverOptions::Placement::kCentered},
                        {"Z5", 5, 2.0, LatticeCoverOptions::Placement::kCentered},
                        {"A2*", 2, 2.35, LatticeCoverOptions::Placement::kAnchored},
                        {"E8", 8, 1.2, LatticeCoverOptions::Placement::kAnchored}};
  std::mt19937_64 rng(20261214);
  std::printf("seed 20261214\n");
  for (const Case& c : cases) {
    const Lattice& lattice = Catalog::Default().Get(c.lattice);
    Ball ball;
    ball.center = Eigen::VectorXd::LinSpaced(c.dim, 0.1, 0.7);
    ball.radius = 0.03 * c.ratio;
    LatticeCoverOptions opt;
    opt.placement = c.placement;
    // Anchored at a point far from the ball, so that the frame's offset is a
    // generic one.
    if (c.placement == LatticeCoverOptions::Placement::kAnchored) {
      opt.anchor = Eigen::VectorXd::LinSpaced(c.dim, -3.3, 2.9);
    }
    const BallCover cover = MakeLatticeCover(ball, 0.03, lattice, opt);
    NearestCenterIndex index(cover, &lattice);
    ASSERT_TRUE(index.uses_decoder()) << c.lattice;
    NearestCenterIndex scan(cover, nullptr);
    ASSERT_FALSE(scan.uses_decoder());
    for (int t = 0; t < 2000; ++t) {
      const Eigen::VectorXd x = ball.center + RandomInBall(c.dim, ball.radius, rng);
      const NearestCenterResult a = index.Nearest(x);
      const NearestCenterResult b = scan.Nearest(x);
      ASSERT_TRUE(a.decoded) << c.lattice << ": a point of the ball decoded outside the cover";
      ASSERT_NEAR(a.distance, b.distance, 1e-12) << c.lattice;
      ASSERT_LE(a.distance, 0.03 * (1 + 1e-9)) << c.lattice;
    }
  }
}

TEST(NearestCenter, EllipsoidUsesTheWeightedNorm) {
  const Lattice& lattice = Catalog::Default().Get("A2*");
  Ball ball;
  ball.center = Eigen::Vector2d(0.2, -0.1);
  ball.radius = 0.1;
  ball.P = (Eigen::Matrix2d() << 4.0, 1.0, 1.0, 2.0).finished();
  const BallCover cover = MakeLatticeCover(ball, 0.04, lattice);
  NearestCenterIndex index(cover, &lattice);
  NearestCenterIndex scan(cover, nullptr);
  const Eigen::LLT<Eigen::Matrix2d> llt(Eigen::Matrix2d(ball.P));
  const Eigen::Matrix2d back_inv = Eigen::Matrix2d(llt.matrixL().transpose()).inverse();
  std::mt19937_64 rng(7);
  for (int t = 0; t < 2000; ++t) {
    const Eigen::VectorXd y = RandomInBall(2, ball.radius, rng);
    const Eigen::VectorXd x = ball.center + back_inv * y;
    const NearestCenterResult a = index.Nearest(x);
    ASSERT_TRUE(a.decoded);
    ASSERT_NEAR(a.distance, scan.Nearest(x).distance, 1e-12);
  }
}

TEST(NearestCenter, OutsideTheBallFallsBackToTheScan) {
  const Lattice& lattice = Catalog::Default().Get("A2*");
  Ball ball;
  ball.center = Eigen::Vector2d::Zero();
  ball.radius = 0.05;
  const BallCover cover = MakeLatticeCover(ball, 0.02, lattice);
  NearestCenterIndex index(cover, &lattice);
  const NearestCenterResult r = index.Nearest(Eigen::Vector2d(1.0, 1.0));
  EXPECT_FALSE(r.decoded);
  EXPECT_GT(r.distance, 1.0);
  EXPECT_THROW(index.Nearest(Eigen::Vector3d::Zero()), InvalidArgumentError);
  EXPECT_THROW(index.Nearest(Eigen::Vector2d(std::nan(""), 0)), InvalidArgumentError);
}

}  // namespace nearest_center_test
}  // namespace spherecover
