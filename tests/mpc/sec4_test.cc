// Copyright 2026 The spherecover Authors.
// Sec. IV of the paper: feasibility (Definition 2), the robust CLF
// condition (Assumption 2, (10)) and optimistic optimality (Definition 3,
// (11), Lemma 1).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "mpc/test_maps.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/clf.h"
#include "spherecover/mpc/feasibility.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/optimistic.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {
namespace sec4_test {

constexpr double kKappa = 2.3;

using test_maps::BoxedIntegrator;  // xdot = u, |u_j| <= 1, mu = 0.1
using test_maps::SingleIntegrator2;
using test_maps::SquaredNorm;

// q(x, u) = 0.1 |u|^2 as a map of (x, u).
DifferentiableMap InputCost() {
  DifferentiableMap q;
  q.in_dim = 4;
  q.out_dim = 1;
  q.eval = [](const double* in, double* out, double* jac) {
    out[0] = 0.1 * (in[2] * in[2] + in[3] * in[3]);
    if (jac) {
      jac[0] = jac[1] = 0.0;
      jac[2] = 0.2 * in[2];
      jac[3] = 0.2 * in[3];
    }
  };
  return q;
}

// ---------------------------------------------------------------------------
// Definition 2.

// Brute force: the clearance of the polyline, densely sampled.
double DenseClearance(const std::vector<Eigen::VectorXd>& xs, const SphereWorld& w,
                      int per_segment) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    for (int k = 0; k <= per_segment; ++k) {
      const double s = static_cast<double>(k) / per_segment;
      best = std::min(best, w.Clearance(Eigen::VectorXd(xs[i] + s * (xs[i + 1] - xs[i]))).distance);
    }
  return best;
}

TEST(TrajectoryFeasibility, AgreesWithDenseSampling) {
  const SphereWorld w = SphereWorld::PaperExample();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-0.9, 0.9);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::VectorXd> xs;
    std::vector<double> ts;
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector2d x(U(rng), U(rng));
      while (x.norm() > 0.99) x *= 0.9;
      xs.push_back(x);
      ts.push_back(0.1 * i);
    }
    const FeasibilityMargin m = CheckTrajectoryFeasibility(ts, xs, w);
    const double dense = DenseClearance(xs, w, 4000);
    // The exact margin is <= every sampled value and within the sampling
    // resolution (segment length / 4000) of the minimum.
    EXPECT_LE(m.margin, dense + 1e-12) << "seed 7, trial " << trial;
    EXPECT_GT(m.margin, dense - 2.0 / 4000) << "seed 7, trial " << trial;
    EXPECT_EQ(m.feasible, m.margin >= 0.0);
    EXPECT_NEAR(w.Clearance(m.where).distance, m.margin, 1e-12) << "trial " << trial;
    EXPECT_EQ(m.margin, std::min(m.obstacle_margin, m.boundary_margin));
    EXPECT_GE(m.time, 0.0);
    EXPECT_LE(m.time, ts.back());
  }
}

TEST(TrajectoryFeasibility, NamesTheBoundaryAndTheTime) {
  const SphereWorld w = SphereWorld::PaperExample();
  // A straight line through the obstacle's centre (0.2, 0.3) at t = 0.5.
  const std::vector<double> ts{0.0, 1.0};
  const std::vector<Eigen::VectorXd> xs{Eigen::Vector2d(0.0, 0.3), Eigen::Vector2d(0.4, 0.3)};
  const FeasibilityMargin m = CheckTrajectoryFeasibility(ts, xs, w);
  EXPECT_FALSE(m.feasible);
  EXPECT_NEAR(m.margin, -0.1, 1e-15);
  EXPECT_EQ(m.nearest, 0);
  EXPECT_NEAR(m.time, 0.5, 1e-15);
  EXPECT_NEAR(m.boundary_margin, 1.0 - 0.5, 1e-15);
  // Near the workspace boundary.
  const std::vector<Eigen::VectorXd> ys{Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(-0.6, -0.7)};
  const FeasibilityMargin b = CheckTrajectoryFeasibility(ts, ys, w);
  EXPECT_TRUE(b.feasible);
  EXPECT_EQ(b.nearest, WorldClearance::kWorkspaceBoundary);
  EXPECT_NEAR(b.margin, 1.0 - std::hypot(0.6, 0.7), 1e-15);
  EXPECT_EQ(b.time, 1.0);
  // The window [t0, t1] drops the second point.
  const FeasibilityMargin first = CheckTrajectoryFeasibility(ts, ys, w, 0.0, 0.5);
  EXPECT_EQ(first.points, 1);
  EXPECT_NEAR(first.margin, 1.0 - std::hypot(0.5, 0.5), 1e-15);
}

TEST(TrajectoryFeasibility, RejectsBadArguments) {
  const SphereWorld w = SphereWorld::PaperExample();
  const std::vector<Eigen::VectorXd> xs{Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(0.6, 0.0)};
  try {
    CheckTrajectoryFeasibility({0.0}, xs, w);
    FAIL();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("times.size() = 1"), std::string::npos) << e.what();
  }
  try {
    CheckTrajectoryFeasibility({0.1, 0.0}, xs, w);
    FAIL();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("times[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckTrajectoryFeasibility({0.0, 1.0}, xs, w, 2.0, 3.0), InvalidArgumentError);
  EXPECT_THROW(
      CheckTrajectoryFeasibility({0.0, 1.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, w),
      InvalidArgumentError);
}

TEST(TrajectoryFeasibility, SimulatedTrajectory) {
  const SphereWorld w = SphereWorld::PaperExample();
  const System sys = BoxedIntegrator();
  const Eigen::Vector2d x0(-0.5, 0.0);
  // Straight towards the workspace boundary at speed 0.5 for 0.8 s: ends
  // at (-0.9, 0) with margin 0.1 at t = 0.8.
  const SimulationResult run = Simulate(
      sys, [](double, const Eigen::VectorXd&) { return Eigen::Vector2d(-0.5, 0.0); },
      ZeroPerturbation(), x0, 0.0, 0.8);
  const FeasibilityMargin m = CheckTrajectoryFeasibility(run, w);
  EXPECT_TRUE(m.feasible);
  EXPECT_EQ(m.nearest, WorldClearance::kWorkspaceBoundary);
  EXPECT_NEAR(m.margin, 0.1, 1e-8);
  EXPECT_NEAR(m.time, 0.8, 1e-12);
}

// ---------------------------------------------------------------------------
// Assumption 2, (10).

TEST(RobustClf, ValueMatchesTheClosedFormForTheSingleIntegrator) {
  // f = u, |u_j| <= 1, q = 0.5 phi(x): c = -|grad phi|_1 + mu |grad phi| + q.
  const SphereWorld w = SphereWorld::PaperExample();
  const System sys = BoxedIntegrator();
  const DifferentiableMap V = NavigationFunctionMap(w, kKappa);
  const DifferentiableMap q = StateOnlyCost(V, 2, 0.5);
  for (const Eigen::VectorXd& x : w.SampleAdmissible(200, 0.0, 3)) {
    Eigen::Vector2d grad;
    NavigationGradient(w, kKappa, x.data(), grad.data());
    const double expected =
        -grad.lpNorm<1>() + 0.1 * grad.norm() + 0.5 * NavigationFunction(w, kKappa, x.data());
    Eigen::VectorXd u;
    EXPECT_NEAR(RobustClfValue(sys, V, q, x, &u), expected, 1e-12 * (1 + grad.norm()))
        << x.transpose();
    for (int j = 0; j < 2; ++j)
      if (std::abs(grad[j]) > 0) {
        EXPECT_EQ(u[j], grad[j] > 0 ? -1.0 : 1.0);
      }
  }
  // With q = 0.1 |u|^2 the minimiser is interior where |dphi/dx_j| < 0.2:
  // u_j = -clamp(dphi/dx_j / 0.2, -1, 1).
  const DifferentiableMap qu = InputCost();
  for (const Eigen::VectorXd& x : w.SampleAdmissible(200, 0.0, 4)) {
    Eigen::Vector2d grad;
    NavigationGradient(w, kKappa, x.data(), grad.data());
    double expected = 0.1 * grad.norm();
    for (int j = 0; j < 2; ++j) {
      const double u = -std::clamp(grad[j] / 0.2, -1.0, 1.0);
      expected += grad[j] * u + 0.1 * u * u;
    }
    EXPECT_NEAR(RobustClfValue(sys, V, qu, x), expected, 1e-10 * (1 + grad.norm()))
        << x.transpose();
  }
  // Unbounded inputs: -inf wherever grad V != 0.
  const System free = MakeFixedAutoDiffSystem<2, 2>("free", SingleIntegrator2{}, 0.1);
  EXPECT_EQ(RobustClfValue(free, V, q, Eigen::Vector2d(0.5, -0.2)),
            -std::numeric_limits<double>::infinity());
}

TEST(RobustClf, FindsTheSaddleBehindTheObstacle) {
  const SphereWorld w = SphereWorld::PaperExample();
  const std::vector<CriticalPoint> cps =
      FindCriticalPoints(NavigationFunctionMap(w, kKappa), NavigationGradientMap(w, kKappa), w);
  ASSERT_EQ(cps.size(), 1u);
  const CriticalPoint& s = cps[0];
  EXPECT_EQ(s.negative_eigenvalues, 1);  // a saddle
  EXPECT_LT(s.gradient_norm, 1e-10);
  // Behind the obstacle as seen from the goal: on the ray through (0.2, 0.3),
  // beyond the obstacle.
  const Eigen::Vector2d c(0.2, 0.3);
  EXPECT_LT(std::abs(s.x[0] * c[1] - s.x[1] * c[0]), 1e-8) << s.x.transpose();
  EXPECT_GT(s.x.norm(), c.norm() + 0.1);
  EXPECT_NEAR(s.x[0], 0.339181, 1e-5);
  EXPECT_NEAR(s.x[1], 0.508771, 1e-5);
}

TEST(RobustClf, FailsNearTheSaddleUnlessItIsExcluded) {
  const SphereWorld w = SphereWorld::PaperExample();
  const System sys = BoxedIntegrator();
  const DifferentiableMap V = NavigationFunctionMap(w, kKappa);
  const DifferentiableMap q = StateOnlyCost(V, 2, 0.1);
  const std::vector<CriticalPoint> cps = FindCriticalPoints(V, NavigationGradientMap(w, kKappa), w);
  ASSERT_FALSE(cps.empty());
  const Eigen::VectorXd saddle = cps[0].x;

  ClfCheckOptions o;
  o.samples = 4000;
  o.seed = 1;
  const ClfCheck all = CheckRobustClf(sys, V, q, w, o);
  EXPECT_EQ(all.kind, "empirical");
  EXPECT_FALSE(all.holds) << all.BriefReport();
  // At the saddle grad phi = 0, so c = q = 0.1 phi(saddle); the ascent
  // climbs to it.
  EXPECT_NEAR(all.worst, 0.1 * cps[0].value, 1e-6) << all.BriefReport();
  EXPECT_LT((all.worst_state - saddle).norm(), 1e-3) << all.BriefReport();
  EXPECT_EQ(all.samples, 4000);
  ASSERT_GT(all.failing, 0);
  // Every failing sample lies near the saddle.
  EXPECT_LT((all.failing_centroid - saddle).norm() + all.failing_radius, 0.05) << all.BriefReport();

  // Excluding a ball of radius 0.05 around it, (10) holds (empirically).
  o.excluded.push_back(Sphere{saddle, 0.05});
  const ClfCheck excluded = CheckRobustClf(sys, V, q, w, o);
  EXPECT_TRUE(excluded.holds) << excluded.BriefReport();
  EXPECT_EQ(excluded.failing, 0);
  EXPECT_EQ(excluded.samples, 4000);
  EXPECT_GT(excluded.rejected_excluded, 0);
  EXPECT_LE(excluded.worst, 1e-9);
}

TEST(RobustClf, HoldsStrictlyForAQuadraticClfWithoutObstacles) {
  // No obstacles: V = |x|^2, q = 0.1 |x|^2, |u_j| <= 1, mu = 0.1:
  // c = -2 |x|_1 + 0.2 |x| + 0.1 |x|^2 < 0 for x != 0 in the unit disk.
  const SphereWorld w(Eigen::Vector2d::Zero(), 1.0, {});
  const System sys = BoxedIntegrator();
  const DifferentiableMap V = SquaredNorm();
  const ClfCheck r = CheckRobustClf(sys, V, StateOnlyCost(V, 2, 0.1), w);
  EXPECT_TRUE(r.holds) << r.BriefReport();
  EXPECT_LT(r.worst, 0.0);
  EXPECT_EQ(r.failing, 0);
}

TEST(RobustClf, RejectsBadArguments) {
  const SphereWorld w = SphereWorld::PaperExample();
  const System sys = BoxedIntegrator();
  const DifferentiableMap V = NavigationFunctionMap(w, kKappa);
  ClfCheckOptions o;
  o.samples = 0;
  try {
    CheckRobustClf(sys, V, DifferentiableMap{}, w, o);
    FAIL();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("samples = 0"), std::string::npos) << e.what();
  }
  o = ClfCheckOptions{};
  o.excluded.push_back(Sphere{Eigen::Vector3d::Zero(), 0.1});
  EXPECT_THROW(CheckRobustClf(sys, V, DifferentiableMap{}, w, o), InvalidArgumentError);
  try {
    RobustClfValue(sys, NavigationGradientMap(w, kKappa), DifferentiableMap{},
                   Eigen::Vector2d(0.5, 0));
    FAIL();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("V is a map R^2 -> R^2"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// Definition 3, (11), Lemma 1.

// The paper's OCP of tests/mpc/ocp_test.cc: T = 1 s in ten intervals,
// q = 0.1 |u|^2, V = phi.
OcpOptions PaperOcp() {
  OcpOptions o;
  o.horizon = 1.0;
  o.intervals = 10;
  o.input_weight = Eigen::Vector2d::Constant(0.1);
  o.terminal_cost = NavigationFunctionMap(SphereWorld::PaperExample(), kKappa);
  return o;
}

TEST(OptimisticCost, NeverAboveTheNominalCost) {
  const SphereWorld w = SphereWorld::PaperExample();
  const System sys = BoxedIntegrator();
  for (const Eigen::Vector2d& x0 :
       {Eigen::Vector2d(0.4, 0.6), Eigen::Vector2d(-0.5, 0.2), Eigen::Vector2d(0.6, -0.3)}) {
    double inscribed = 0.0, circumscribed = 0.0;
    for (OptimisticSet set : {OptimisticSet::kInscribedBox, OptimisticSet::kCircumscribedBox,
                              OptimisticSet::kSmoothBall}) {
      const OptimisticComparison c =
          CompareOptimisticCost(sys, PaperOcp(), x0, 1.0, PaperPerturbation(x0), set, &w);
      EXPECT_LE(c.optimistic_cost, c.nominal_cost + 1e-9)
          << ToString(set) << " " << c.BriefReport();
      EXPECT_TRUE(std::isfinite(c.true_cost)) << c.BriefReport();
      if (set == OptimisticSet::kInscribedBox) {
        inscribed = c.optimistic_cost;
        EXPECT_LE(c.max_uncertainty, 0.1 + 1e-12);
      }
      if (set == OptimisticSet::kCircumscribedBox) {
        circumscribed = c.optimistic_cost;
        EXPECT_LE(c.max_uncertainty, 0.1 * std::sqrt(2.0) + 1e-12);
      }
      if (set == OptimisticSet::kSmoothBall) {
        EXPECT_LE(c.max_uncertainty, 0.1);
      }
    }
    // The outer box relaxes the inner one.
    EXPECT_LE(circumscribed, inscribed + 1e-9) << x0.transpose();
  }
}

TEST(OptimisticCost, OptimisticSystemAddsTheUncertainty) {
  const System sys = BoxedIntegrator();
  const System aug = OptimisticSystem(sys, OptimisticSet::kSmoothBall);
  EXPECT_EQ(aug.input_dim(), 4);
  EXPECT_EQ(aug.mu(), 0.0);
  Eigen::VectorXd u(4);
  u << 0.3, -0.2, 2.0, 0.0;
  Eigen::MatrixXd A, B;
  const Eigen::VectorXd f = aug.Linearize(Eigen::Vector2d(0.1, 0.1), u, &A, &B);
  const double g = 0.1 * 2.0 / std::sqrt(5.0);
  EXPECT_NEAR(f[0], 0.3 + g, 1e-15);
  EXPECT_NEAR(f[1], -0.2, 1e-15);
  // Central differences of the input Jacobian.
  for (int j = 0; j < 4; ++j) {
    Eigen::VectorXd up = u, um = u;
    up[j] += 1e-6;
    um[j] -= 1e-6;
    const Eigen::VectorXd d = (aug.Evaluate(Eigen::Vector2d(0.1, 0.1), up) -
                               aug.Evaluate(Eigen::Vector2d(0.1, 0.1), um)) /
                              2e-6;
    EXPECT_LT((d - B.col(j)).norm(), 1e-8) << j;
  }
  const System box = OptimisticSystem(sys, OptimisticSet::kInscribedBox);
  EXPECT_NEAR(box.bounds().upper[3], 0.1 / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(box.bounds().upper[0], 1.0);
  const System zero = MakeFixedAutoDiffSystem<2, 2>("no g", SingleIntegrator2{}, 0.0);
  EXPECT_THROW(OptimisticSystem(zero, OptimisticSet::kInscribedBox), InvalidArgumentError);
}

}  // namespace sec4_test
}  // namespace spherecover::mpc
