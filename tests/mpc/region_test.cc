// Copyright 2026 The spherecover Authors.
// Regions (region.h): the sets a Lipschitz estimate holds on, the
// estimators on balls, boxes and tubes against closed-form suprema, and the
// controller's report of states and tube mouths that leave the rate region
// (RobustCoverMpcOptions::rate_region), checked against the trajectory.
#include "spherecover/mpc/region.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mpc/test_maps.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/lipschitz.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"

namespace spherecover::mpc {
namespace region_test {

using Eigen::Vector3d;
using Eigen::VectorXd;

std::vector<Region> Regions3() {
  Eigen::MatrixXd polyline(3, 3);
  polyline << 0, 2, 2,  //
      0, 0, 2,          //
      0, 0, 0;
  return {Region::Ball(Vector3d(1, 0, 0), 0.5),
          Region::Box(Vector3d(-1, -3, 0), Vector3d(2, 1, 0.5)), Region::Tube(polyline, 0.25)};
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgumentError& e) {
    return e.what();
  }
  return "(no InvalidArgumentError)";
}

TEST(RegionTest, SamplesAreInsideAndProjectionIsTheNearestPoint) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 2.0);
  for (const Region& region : Regions3()) {
    SCOPED_TRACE(region.Describe());
    const std::vector<VectorXd> samples = region.Sample(2000, 3);
    ASSERT_EQ(samples.size(), 2000u);
    for (const VectorXd& x : samples) {
      EXPECT_TRUE(region.Contains(x)) << x.transpose();
      EXPECT_GE(region.Depth(x), -1e-12);
      EXPECT_EQ(region.Project(x), x);
    }
    EXPECT_EQ(region.Sample(10, 3)[7], samples[7]);  // deterministic per seed
    for (int i = 0; i < 500; ++i) {
      VectorXd x(3);
      for (int k = 0; k < 3; ++k) x[k] = gauss(rng);
      const VectorXd p = region.Project(x);
      EXPECT_LE(region.Excess(p), 1e-12);
      if (region.Contains(x)) continue;
      // The nearest point of the set is at distance Excess(x); no sample is
      // nearer.
      EXPECT_NEAR((x - p).norm(), region.Excess(x), 1e-12) << x.transpose();
      EXPECT_LE(region.Depth(x), 0.0);
      for (int j = 0; j < 200; ++j)
        EXPECT_GE((x - samples[static_cast<std::size_t>(j)]).norm(), region.Excess(x) - 1e-12);
    }
    // Depth: the ball B(x, Depth(x)) lies in the set.
    for (int i = 0; i < 200; ++i) {
      const VectorXd& x = samples[static_cast<std::size_t>(i)];
      const double d = region.Depth(x);
      VectorXd v(3);
      for (int k = 0; k < 3; ++k) v[k] = gauss(rng);
      EXPECT_TRUE(region.Contains(x + 0.999 * d * v.normalized()))
          << x.transpose() << ", depth " << d;
    }
  }
}

// F(x) = x.^2 / 2 has J = diag(x): |J|_2 = max |x_i| and mu_2(J) = max x_i.
DifferentiableMap HalfSquares() {
  DifferentiableMap F;
  F.in_dim = F.out_dim = 3;
  F.eval = [](const double* x, double* out, double* jac) {
    for (int i = 0; i < 3; ++i) out[i] = 0.5 * x[i] * x[i];
    if (jac) {
      for (int k = 0; k < 9; ++k) jac[k] = 0.0;
      for (int i = 0; i < 3; ++i) jac[i * 3 + i] = x[i];
    }
  };
  return F;
}

// F(x) = -x - x.^3 has J = diag(-1 - 3 x_i^2): contracting, mu_2(J) =
// max_i (-1 - 3 x_i^2) <= -1.
DifferentiableMap Contracting() {
  DifferentiableMap F;
  F.in_dim = F.out_dim = 3;
  F.eval = [](const double* x, double* out, double* jac) {
    for (int i = 0; i < 3; ++i) out[i] = -x[i] - x[i] * x[i] * x[i];
    if (jac) {
      for (int k = 0; k < 9; ++k) jac[k] = 0.0;
      for (int i = 0; i < 3; ++i) jac[i * 3 + i] = -1.0 - 3.0 * x[i] * x[i];
    }
  };
  return F;
}

TEST(RegionTest, EstimatesReachTheClosedFormSupremumAndNeverExceedIt) {
  const std::vector<Region> regions = Regions3();
  // The suprema over each region of max |x_i| and of max x_i: the ball
  // B((1, 0, 0), 0.5) reaches x_1 = 1.5; the box [-1, 2] x [-3, 1] x [0, 0.5]
  // has |x_2| = 3 and x_1 = 2; the tube of radius 0.25 around (0,0,0) -
  // (2,0,0) - (2,2,0) reaches x_1 = 2.25 and x_2 = 2.25.
  const double sup_norm[] = {1.5, 3.0, 2.25};
  const double sup_log[] = {1.5, 2.0, 2.25};
  const DifferentiableMap F = HalfSquares();
  for (std::size_t r = 0; r < regions.size(); ++r) {
    SCOPED_TRACE(regions[r].Describe());
    const LipschitzConstant L = EstimateLipschitz(F, regions[r], 400, 1);
    EXPECT_LE(L.value, sup_norm[r] + 1e-9);
    EXPECT_GE(L.value, sup_norm[r] - 1e-4);
    EXPECT_TRUE(regions[r].Contains(L.argmax));
    EXPECT_EQ(L.region, regions[r].Describe());
    ASSERT_TRUE(L.domain.has_value());
    EXPECT_EQ(L.domain->Describe(), regions[r].Describe());
    EXPECT_NE(L.method.find("samples of the " + regions[r].Describe()), std::string::npos)
        << L.method;
    const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(F, regions[r], 400, 1);
    EXPECT_LE(l.value, sup_log[r] + 1e-9);
    EXPECT_GE(l.value, sup_log[r] - 1e-4);
    EXPECT_EQ(l.region, regions[r].Describe());
  }
  // Negative rates: on the box [1, 2]^3 the largest -1 - 3 x_i^2 is -4
  // (some x_i = 1); on B(0, 1) it is -1 (some x_i = 0).
  const DifferentiableMap G = Contracting();
  const OneSidedLipschitzConstant box =
      EstimateOneSidedLipschitz(G, Region::Box(Vector3d(1, 1, 1), Vector3d(2, 2, 2)), 400, 2);
  EXPECT_LE(box.value, -4.0 + 1e-9);
  EXPECT_GE(box.value, -4.0 - 1e-4);
  const OneSidedLipschitzConstant ball =
      EstimateOneSidedLipschitz(G, Region::Ball(Vector3d::Zero(), 1.0), 400, 2);
  EXPECT_LE(ball.value, -1.0 + 1e-9);
  EXPECT_GE(ball.value, -1.0 - 1e-4);
}

// xdot = x.^2 / 2 + u, u in [-1, 1]^3: df/dx = diag(x) as above.
struct SquaresPlusInput {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    for (int i = 0; i < 3; ++i) xdot[i] = T(0.5) * x[i] * x[i] + u[i];
  }
};

TEST(RegionTest, SystemEstimatesOnARegionAndTheWorldOverloadIsTheAdmissibleRegion) {
  InputBounds b;
  b.lower = Vector3d::Constant(-1);
  b.upper = Vector3d::Constant(1);
  const System sys = MakeFixedAutoDiffSystem<3, 3>("squares", SquaresPlusInput{}, 0.1, b);
  const Region box = Region::Box(Vector3d(-1, -3, 0), Vector3d(2, 1, 0.5));
  const LipschitzConstant L = EstimateLipschitz(sys, box, 300, 4);
  EXPECT_LE(L.value, 3.0 + 1e-9);
  EXPECT_GE(L.value, 3.0 - 1e-4);
  EXPECT_EQ(L.region, box.Describe() + ", u in the input bounds");
  // A world's region samples and ascends as the SphereWorld overload.
  const SphereWorld world(Vector3d::Zero(), 2.0, {Sphere{Vector3d(1, 0, 0), 0.3}});
  const LipschitzConstant a = EstimateLipschitz(HalfSquares(), world, 0.05, 300, 7);
  const LipschitzConstant c =
      EstimateLipschitz(HalfSquares(), Region::Admissible(world, 0.05), 300, 7);
  EXPECT_EQ(a.value, c.value);
  EXPECT_EQ(a.argmax, c.argmax);
  EXPECT_EQ(a.margin, 0.05);
  EXPECT_LE(a.value, 2.0 - 0.05 + 1e-9);  // max |x_i| on B(0, 1.95)
  EXPECT_GE(world.Clearance(a.argmax).distance, 0.05);
  EXPECT_EQ(a.region, Region::Admissible(world, 0.05).Describe());
}

TEST(RegionTest, BadInputNamesTheFieldAndValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(Message([] { Region::Ball(Vector3d::Zero(), 0.0); }).find("radius = 0"),
            std::string::npos);
  EXPECT_NE(Message([&] { Region::Ball(Vector3d(0, nan, 0), 1.0); }).find("center[1] = nan"),
            std::string::npos);
  EXPECT_NE(Message([] { Region::Ball(VectorXd(), 1.0); }).find("center is empty"),
            std::string::npos);
  EXPECT_NE(Message([] {
              Region::Box(Vector3d(0, 1, 0), Vector3d(1, 1, 1));
            }).find("lower[1] = 1 must be < upper[1] = 1"),
            std::string::npos);
  EXPECT_NE(Message([] {
              Region::Box(Vector3d::Zero(), Eigen::Vector2d::Ones());
            }).find("lower has 3 entries but upper has 2"),
            std::string::npos);
  EXPECT_NE(Message([] { Region::Tube(Eigen::MatrixXd(3, 0), 1.0); }).find("points is 3 x 0"),
            std::string::npos);
  EXPECT_NE(Message([] { Region::Tube(Eigen::MatrixXd::Zero(2, 2), -1.0); }).find("radius = -1"),
            std::string::npos);
  const SphereWorld world(Vector3d::Zero(), 2.0, {});
  EXPECT_NE(Message([&] { Region::Admissible(world, 2.0); }).find("margin = 2"), std::string::npos);
  const Region ball = Region::Ball(Vector3d::Zero(), 1.0);
  EXPECT_NE(Message([&] {
              ball.Excess(Eigen::Vector2d::Zero());
            }).find("x has 2 entries, but the ball has dimension 3"),
            std::string::npos);
  EXPECT_NE(Message([&] { ball.Sample(-1, 1); }).find("count = -1"), std::string::npos);
  EXPECT_TRUE(std::isnan(ball.Excess(Vector3d(nan, 0, 0))));
  EXPECT_FALSE(ball.Contains(Vector3d(nan, 0, 0)));
  // The estimators check the region's dimension.
  EXPECT_NE(Message([&] {
              EstimateLipschitz(HalfSquares(), Region::Ball(Eigen::Vector2d::Zero(), 1.0), 10, 1);
            }).find("EstimateLipschitz: field maps R^3 -> R^3, expected R^2 -> R^2"),
            std::string::npos);
  EXPECT_NE(Message([&] {
              EstimateOneSidedLipschitz(HalfSquares(), ball, 0, 1);
            }).find("EstimateOneSidedLipschitz: samples = 0"),
            std::string::npos);
}

using Linear = test_maps::ScalarLinear<3>;  // xdot = a x + u
using Gain = test_maps::ScalarGain<3>;      // u = -k x

RobustCoverMpcOptions Options() {
  RobustCoverMpcOptions o;
  o.delta = 0.2;
  o.eps = 0.05;
  o.lipschitz = 1.5;
  o.cover = RobustCoverMpcOptions::CoverKind::kOptimized;
  o.threads = 2;
  return o;
}

TEST(RegionTest, TheControllerReportsStatesAndMouthsThatLeaveTheRateRegion) {
  const double mu = 0.2;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.5}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{2.0}), 0.01);
  const Vector3d x0(1.0, -0.5, 0.25);
  const Perturbation g = RandomAdmissiblePerturbation(3, mu, 1.0, 3, 2);
  ClosedLoopOptions lo;
  lo.horizons = 10;
  lo.monitor_points_per_horizon = 3;

  // A region the whole run stays in (the loop contracts towards 0 from
  // |x0| = 1.15): nothing is reported.
  RobustCoverMpcOptions inside = Options();
  inside.rate_region = Region::Ball(Vector3d::Zero(), 1.6);
  RobustCoverMpc quiet(policy, inside);
  const ClosedLoopResult a = RunClosedLoop(quiet, g, x0, lo);
  EXPECT_EQ(a.violations, 0);
  EXPECT_TRUE(a.region_exits.empty());
  EXPECT_EQ(a.region_state_exits + a.region_mouth_exits, 0);
  EXPECT_EQ(a.rate_region, "ball B((0, 0, 0), 1.6)");
  for (const BoundaryRecord& r : a.boundaries) {
    EXPECT_FALSE(r.outside_region);
    EXPECT_FALSE(r.next_mouth_outside_region);
    EXPECT_EQ(r.region_excess, 0.0);
  }

  // A region around the start that the run leaves: every report agrees with
  // the trajectory, computed here from the records' states.
  const Region near_start = Region::Ball(x0, 0.3);
  RobustCoverMpcOptions o = Options();
  o.rate_region = near_start;
  RobustCoverMpc mpc(policy, o);
  const ClosedLoopResult b = RunClosedLoop(mpc, g, x0, lo);
  EXPECT_EQ(b.violations, 0);
  ASSERT_GT(b.region_state_exits, 0);
  ASSERT_GT(b.region_mouth_exits, 0);
  EXPECT_EQ(b.region_state_exits + b.region_mouth_exits, static_cast<int>(b.region_exits.size()));
  int boundary_exits = 0;
  for (std::size_t i = 0; i < b.boundaries.size(); ++i) {
    const BoundaryRecord& r = b.boundaries[i];
    const double d = (r.measured - x0).norm();
    EXPECT_EQ(r.outside_region, d > 0.3) << "k " << r.k;
    EXPECT_NEAR(r.region_excess, std::max(0.0, d - 0.3), 1e-15);
    boundary_exits += r.outside_region ? 1 : 0;
    if (i + 1 < b.boundaries.size()) {
      // The mouth predicted at boundary k is the next record's.
      const BoundaryRecord& next = b.boundaries[i + 1];
      const bool inside_ball = (next.predicted - x0).norm() + next.tube_radius <= 0.3;
      EXPECT_EQ(r.next_mouth_outside_region, !inside_ball) << "k " << r.k;
    }
  }
  // In-horizon measurements add state exits beyond the boundaries'.
  EXPECT_GT(b.region_state_exits, boundary_exits);
  double last_time = -1.0;
  for (const RegionExitRecord& e : b.region_exits) {
    EXPECT_GE(e.time, last_time - 0.2 - 1e-12);  // a mouth is dated at the end of its horizon
    last_time = std::max(last_time, e.time);
    EXPECT_GT(e.excess, 0.0);
    if (e.what == RegionExitRecord::What::kState) {
      EXPECT_NEAR(e.excess, near_start.Excess(e.point), 1e-15);
      EXPECT_EQ(e.radius, 0.0);
    } else {
      EXPECT_NEAR(e.excess, e.radius - near_start.Depth(e.point), 1e-12);
    }
  }
  // The prediction warns first: the mouth leaves before any state does.
  EXPECT_EQ(b.region_exits.front().what, RegionExitRecord::What::kMouth);
  EXPECT_NE(ClosedLoopJson(b, true).find("\"region_exits\""), std::string::npos);
  EXPECT_NE(ClosedLoopJson(b, false).find("\"rate_region\": \"ball B((1, -0.5, 0.25), 0.3)\""),
            std::string::npos);

  // A region of the wrong dimension is refused by the constructor.
  RobustCoverMpcOptions bad = Options();
  bad.rate_region = Region::Ball(Eigen::Vector2d::Zero(), 1.0);
  EXPECT_NE(Message([&] { RobustCoverMpc m(policy, bad); }).find("rate_region has dimension 2"),
            std::string::npos);
}

}  // namespace region_test
}  // namespace spherecover::mpc
