// Copyright 2026 The spherecover Authors.
// The obstacle-aware OCP of the paper's example and Lemma 1 checked with
// it (Sec. IV): the clearance penalty, the stacked running residual, the
// polyline guess, the decrease check of V, and the plans from the paper's
// start (0.4, 0.6), checked against distances and values computed here
// independently of feasibility.h and CheckDecreaseAlong.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mpc/test_maps.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/feasibility.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/optimistic.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {
namespace ocp_obstacle_test {

constexpr double kKappa = 2.3;

// Central differences of a map's Jacobian at x.
Eigen::MatrixXd NumericJacobian(const DifferentiableMap& f, const Eigen::VectorXd& x,
                                double h = 1e-7) {
  Eigen::MatrixXd J(f.out_dim, f.in_dim);
  for (int j = 0; j < f.in_dim; ++j) {
    Eigen::VectorXd p = x, m = x;
    p[j] += h;
    m[j] -= h;
    J.col(j) = (f.Value(p) - f.Value(m)) / (2 * h);
  }
  return J;
}

template <typename F>
std::string ThrowMessage(F f) {
  try {
    f();
  } catch (const InvalidArgumentError& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(ClearancePenaltyResidual, ValuesAndJacobian) {
  const SphereWorld w = SphereWorld::PaperExample();  // obstacle radius 0.1 at (0.2, 0.3)
  const double ring = 0.1, weight = 4.0;              // sqrt(weight) = 2
  const DifferentiableMap r = ClearancePenaltyResidual(w, ring, weight);
  ASSERT_EQ(r.in_dim, 2);
  ASSERT_EQ(r.out_dim, 2);  // the workspace, then the obstacle
  // Far from every boundary: zero, with a zero Jacobian.
  Eigen::MatrixXd J;
  Eigen::VectorXd v = r.Linearize(Eigen::Vector2d(-0.3, -0.2), &J);
  EXPECT_EQ(v.norm(), 0.0);
  EXPECT_EQ(J.norm(), 0.0);
  // 0.05 from the obstacle's surface along +x: 2 (0.1 - 0.05) = 0.1, and
  // the Jacobian is -2 times the outward normal (1, 0).
  v = r.Linearize(Eigen::Vector2d(0.35, 0.3), &J);
  EXPECT_NEAR(v[1], 0.1, 1e-15);
  EXPECT_EQ(v[0], 0.0);
  EXPECT_NEAR(J(1, 0), -2.0, 1e-15);
  EXPECT_NEAR(J(1, 1), 0.0, 1e-15);
  // Inside the obstacle it keeps growing: 0.05 from the centre, clearance -0.05.
  v = r.Value(Eigen::Vector2d(0.2, 0.35));
  EXPECT_NEAR(v[1], 2.0 * 0.15, 1e-15);
  // 0.04 from the workspace boundary: 2 (0.1 - 0.04).
  v = r.Value(Eigen::Vector2d(0.0, -0.96));
  EXPECT_NEAR(v[0], 2.0 * 0.06, 1e-15);
  // The Jacobian against central differences inside the rings.
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.31, 0.36), Eigen::Vector2d(0.12, 0.25),
                                   Eigen::Vector2d(0.6, -0.75), Eigen::Vector2d(0.21, 0.29)}) {
    r.Linearize(x, &J);
    EXPECT_LT((J - NumericJacobian(r, x)).norm(), 1e-7) << x.transpose();
  }
  // At the centre exactly the direction is undefined: the Jacobian is 0.
  v = r.Linearize(Eigen::Vector2d(0.2, 0.3), &J);
  EXPECT_NEAR(v[1], 2.0 * 0.2, 1e-15);
  EXPECT_EQ(J.row(1).norm(), 0.0);
}

TEST(ClearancePenaltyResidual, BadInput) {
  const SphereWorld w = SphereWorld::PaperExample();
  EXPECT_NE(ThrowMessage([&] { ClearancePenaltyResidual(w, 0.0, 1.0); }).find("ring = 0"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] { ClearancePenaltyResidual(w, 0.1, -2.0); }).find("weight = -2"),
            std::string::npos);
  EXPECT_THROW(ClearancePenaltyResidual(w, std::numeric_limits<double>::quiet_NaN(), 1.0),
               InvalidArgumentError);
  EXPECT_THROW(ClearancePenaltyResidual(w, 0.1, std::numeric_limits<double>::infinity()),
               InvalidArgumentError);
}

TEST(StackedRunningResidual, StacksStateResidualsAndTheInputWeight) {
  const SphereWorld w = SphereWorld::PaperExample();
  const DifferentiableMap a = ClearancePenaltyResidual(w, 0.1, 9.0);
  const DifferentiableMap b = RadialResidual(NavigationFunctionMap(w, kKappa), w.goal());
  const DifferentiableMap r = StackedRunningResidual({a, b}, 2, Eigen::Vector2d(0.25, 0.0));
  ASSERT_EQ(r.in_dim, 4);
  ASSERT_EQ(r.out_dim, 2 + 2 + 2);
  Eigen::VectorXd xu(4);
  xu << 0.33, 0.32, 0.7, -0.4;
  Eigen::MatrixXd J;
  const Eigen::VectorXd v = r.Linearize(xu, &J);
  EXPECT_LT((v.head(2) - a.Value(xu.head(2))).norm(), 1e-15);
  EXPECT_LT((v.segment(2, 2) - b.Value(xu.head(2))).norm(), 1e-15);
  EXPECT_NEAR(v[4], 0.5 * 0.7, 1e-15);
  EXPECT_EQ(v[5], 0.0);
  EXPECT_LT((J - NumericJacobian(r, xu)).norm(), 1e-6);
  // q = |r|^2: the obstacle term, phi and 0.25 u_0^2.
  const double phi = NavigationFunctionMap(w, kKappa).Value(xu.head(2))[0];
  EXPECT_NEAR(v.squaredNorm(), a.Value(xu.head(2)).squaredNorm() + phi + 0.25 * 0.49, 1e-12);
  // No input term.
  EXPECT_EQ(StackedRunningResidual({a}, 3).out_dim, 2);
  EXPECT_EQ(StackedRunningResidual({a}, 3).in_dim, 5);
}

TEST(StackedRunningResidual, BadInput) {
  const SphereWorld w = SphereWorld::PaperExample();
  const DifferentiableMap a = ClearancePenaltyResidual(w, 0.1, 1.0);
  EXPECT_NE(ThrowMessage([] { StackedRunningResidual({}, 2); }).find("state_residuals is empty"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] {
              StackedRunningResidual({a, DifferentiableMap{}}, 2);
            }).find("state_residuals[1] is not set"),
            std::string::npos);
  const DifferentiableMap three =
      ClearancePenaltyResidual(SphereWorld(Eigen::Vector3d::Zero(), 1.0, {}), 0.1, 1.0);
  EXPECT_NE(ThrowMessage([&] {
              StackedRunningResidual({a, three}, 2);
            }).find("state_residuals[1] maps R^3"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] {
              StackedRunningResidual({a}, 2, Eigen::Vector3d::Ones());
            }).find("input_weight has size 3"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] {
              StackedRunningResidual({a}, 2, Eigen::Vector2d(1.0, -1.0));
            }).find("input_weight[1] = -1"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] { StackedRunningResidual({a}, -1); }).find("input_dim = -1"),
            std::string::npos);
}

TEST(VelocityPolylineGuess, FollowsThePolylineAtConstantSpeed) {
  // x0 -> (1, 0) -> (1, 1), length 2, over 1 s in 4 intervals: the knots are
  // 0.5 apart along the path.
  const NominalPlan p = VelocityPolylineGuess(
      Eigen::Vector2d(0, 0), {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1)}, 1.0, 4);
  ASSERT_EQ(p.states.size(), 5u);
  ASSERT_EQ(p.inputs.size(), 4u);
  EXPECT_DOUBLE_EQ(p.times.back(), 1.0);
  EXPECT_LT((p.states[1] - Eigen::Vector2d(0.5, 0)).norm(), 1e-15);
  EXPECT_LT((p.states[2] - Eigen::Vector2d(1, 0)).norm(), 1e-15);
  EXPECT_LT((p.states[3] - Eigen::Vector2d(1, 0.5)).norm(), 1e-15);
  EXPECT_LT((p.states[4] - Eigen::Vector2d(1, 1)).norm(), 1e-15);
  EXPECT_LT((p.inputs[0] - Eigen::Vector2d(2, 0)).norm(), 1e-15);
  // The same path with |u_j| <= 1: the inputs are clamped and the rollout
  // falls short of the end.
  InputBounds b;
  b.lower = Eigen::Vector2d::Constant(-1.0);
  b.upper = Eigen::Vector2d::Constant(1.0);
  const NominalPlan c = VelocityPolylineGuess(
      Eigen::Vector2d(0, 0), {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1)}, 1.0, 4, b);
  for (const Eigen::VectorXd& u : c.inputs) EXPECT_LE(u.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((c.states[4] - Eigen::Vector2d(0.5, 0.5)).norm(), 1e-15);
  EXPECT_NE(ThrowMessage([] {
              VelocityPolylineGuess(Eigen::Vector2d(0, 0), {}, 1.0, 4);
            }).find("waypoints is empty"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([] {
              VelocityPolylineGuess(Eigen::Vector2d(0, 0), {Eigen::Vector3d::Ones()}, 1.0, 4);
            }).find("waypoints[0] has size 3"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([] {
              VelocityPolylineGuess(Eigen::Vector2d(0, 0), {Eigen::Vector2d(1, 0)}, -1.0, 4);
            }).find("horizon = -1"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([] {
              VelocityPolylineGuess(Eigen::Vector2d(0, 0), {Eigen::Vector2d(1, 0)}, 1.0, 0);
            }).find("intervals = 0"),
            std::string::npos);
}

// V(x) = |x|^2 along a plan of knots.
NominalPlan Knots(const std::vector<Eigen::Vector2d>& xs) {
  NominalPlan p;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    p.times.push_back(0.1 * static_cast<double>(i));
    p.states.push_back(xs[i]);
  }
  p.start = p.states.front();
  p.horizon = p.times.back();
  return p;
}

using test_maps::SquaredNorm;

TEST(CheckDecreaseAlong, FindsTheRiseBetweenKnots) {
  const DifferentiableMap V = SquaredNorm();
  // Towards the origin: decreasing at every point.
  DecreaseCheck c = CheckDecreaseAlong(Knots({{1, 0}, {0.5, 0}, {0.1, 0}}), V, 10);
  EXPECT_TRUE(c.decreasing) << c.BriefReport();
  EXPECT_EQ(c.points, 21);
  EXPECT_LE(c.max_above_start, 0.0);
  EXPECT_DOUBLE_EQ(c.start_value, 1.0);
  EXPECT_NEAR(c.end_value, 0.01, 1e-15);
  // The chord from (1, -1) to (1, 1) has V = 1 + y^2: it falls to 1 at the
  // midpoint and rises back to 2. The knots alone (V = 2 and 2) would show
  // no decrease and no rise.
  c = CheckDecreaseAlong(Knots({{1, -1}, {1, 1}}), V, 4);
  EXPECT_FALSE(c.decreasing);
  // Points y = -0.5, 0, 0.5, 1: the largest step 2 - 1.25 = 0.75 at the end.
  EXPECT_NEAR(c.max_increase, 0.75, 1e-15);
  EXPECT_NEAR(c.max_increase_time, 0.1, 1e-15);
  EXPECT_NEAR(c.max_above_start, 0.0, 1e-15);
  // A rise within the tolerance is accepted.
  EXPECT_TRUE(CheckDecreaseAlong(Knots({{1, 0}, {1.0 + 1e-10, 0}}), V, 1, 1e-9).decreasing);
  // A value that is not finite counts as an infinite rise.
  DifferentiableMap nan = V;
  nan.eval = [](const double* x, double* out, double*) {
    out[0] = x[0] < 0.5 ? std::numeric_limits<double>::quiet_NaN() : x[0];
  };
  c = CheckDecreaseAlong(Knots({{1, 0}, {0, 0}}), nan, 4);
  EXPECT_FALSE(c.decreasing);
  EXPECT_EQ(c.max_increase, std::numeric_limits<double>::infinity());
}

TEST(CheckDecreaseAlong, BadInput) {
  const DifferentiableMap V = SquaredNorm();
  EXPECT_NE(ThrowMessage([&] { CheckDecreaseAlong(NominalPlan{}, V); }).find("no states"),
            std::string::npos);
  NominalPlan p = Knots({{1, 0}, {0, 0}});
  EXPECT_NE(ThrowMessage([&] { CheckDecreaseAlong(p, V, 0); }).find("points_per_interval = 0"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] {
              CheckDecreaseAlong(p, NavigationGradientMap(SphereWorld::PaperExample(), kKappa));
            }).find("V maps R^2 -> R^2"),
            std::string::npos);
  p.times.pop_back();
  EXPECT_NE(ThrowMessage([&] { CheckDecreaseAlong(p, V); }).find("1 times for 2 states"),
            std::string::npos);
}

// ---------------------------------------------------------------------------
// The paper's example: xdot = u (+ g), |u_j| <= 1, mu = 0.1, T = 1 s in ten
// intervals, from (0.4, 0.6), which lies on the ray from the goal through
// the obstacle's centre (0.2, 0.3).

System PaperPlant() {
  InputBounds b;
  b.lower = Eigen::Vector2d::Constant(-1.0);
  b.upper = Eigen::Vector2d::Constant(1.0);
  return System("single integrator, |u_j| <= 1", 2, 2, SingleIntegrator(2, 0.1).map(), 0.1, b);
}

OcpOptions ObstacleAwareOcp(const SphereWorld& w, double ring = 0.1, double weight = 10.0) {
  OcpOptions o;
  o.horizon = 1.0;
  o.intervals = 10;
  o.running_residual = StackedRunningResidual({ClearancePenaltyResidual(w, ring, weight)}, 2,
                                              Eigen::Vector2d::Constant(0.1));
  o.terminal_residual = RadialResidual(NavigationFunctionMap(w, kKappa), w.goal());
  o.warm_shift = 0.0;
  // As paper-example: Ceres tolerances of 1e-10 instead of 1e-12 (still far
  // below Ceres' defaults) took the optimistic solves from 51 and 255
  // iterations (left and right detour) to 38 and 48, at the same costs.
  o.function_tolerance = o.gradient_tolerance = o.parameter_tolerance = 1e-10;
  return o;
}

// The smallest distance from the polyline through the knots to the
// obstacles' surfaces and to the workspace boundary, computed here: the
// closest point of each chord to each centre, and the knots' distance from
// the workspace centre (the workspace is convex). For the single integrator
// with inputs constant on each interval the chord is the trajectory.
double IndependentMargin(const std::vector<Eigen::VectorXd>& xs, const SphereWorld& w) {
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < xs.size(); ++i) {
    margin = std::min(margin, w.workspace_radius() - (xs[i] - w.workspace_center()).norm());
    if (i == 0) continue;
    const Eigen::VectorXd a = xs[i - 1], d = xs[i] - xs[i - 1];
    for (const Sphere& o : w.obstacles()) {
      const double t =
          d.squaredNorm() > 0 ? std::clamp((o.center - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      margin = std::min(margin, (a + t * d - o.center).norm() - o.radius);
    }
  }
  return margin;
}

// The largest rise of phi between consecutive points, 50 per chord,
// evaluated with the template NavigationFunction directly.
double LargestPhiRise(const std::vector<Eigen::VectorXd>& xs, const SphereWorld& w) {
  double rise = -std::numeric_limits<double>::infinity();
  double previous = NavigationFunction(w, kKappa, xs.front().data());
  for (std::size_t i = 1; i < xs.size(); ++i) {
    for (int k = 1; k <= 50; ++k) {
      const Eigen::VectorXd x = xs[i - 1] + (k / 50.0) * (xs[i] - xs[i - 1]);
      const double v = NavigationFunction(w, kKappa, x.data());
      rise =
          std::max(rise, std::isfinite(v) ? v - previous : std::numeric_limits<double>::infinity());
      previous = v;
    }
  }
  return rise;
}

// The detour waypoint beside the obstacle on either side of the straight
// path (side +1: to the left of the direction to the goal).
Eigen::VectorXd Detour(const SphereWorld& w, const Eigen::Vector2d& x0, double side,
                       double offset) {
  const Eigen::Vector2d d = (w.goal() - x0).normalized();
  const Sphere& o = w.obstacles()[0];
  return o.center + side * (o.radius + offset) * Eigen::VectorXd(Eigen::Vector2d(-d[1], d[0]));
}

TEST(ObstacleAwareOcp, PlansFromThePaperStartAreFeasibleAndVDecreases) {
  const SphereWorld w = SphereWorld::PaperExample();
  const System sys = PaperPlant();
  const Eigen::Vector2d x0(0.4, 0.6);
  const OcpOptions o = ObstacleAwareOcp(w);
  double cost[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    const NominalPlan guess =
        VelocityPolylineGuess(x0, {Detour(w, x0, side, 0.15), w.goal()}, 1.0, 10, sys.bounds());
    // The guess itself passes clear of the obstacle.
    ASSERT_GT(IndependentMargin(guess.states, w), 0.0);
    const OptimisticComparison c = CompareOptimisticCost(
        sys, o, x0, 1.0, PaperPerturbation(x0, 0.1), OptimisticSet::kInscribedBox, &w, &guess);
    SCOPED_TRACE(c.BriefReport());
    ASSERT_TRUE(c.nominal_plan.converged) << c.nominal_summary.BriefReport();
    ASSERT_TRUE(c.optimistic_plan.converged) << c.optimistic_summary.BriefReport();
    // Measured 19 (nominal) and 38 or 48 (optimistic) Levenberg-Marquardt
    // iterations; the caps leave room for other compilers and libraries
    // without letting a stalled solve (255 with tolerances of 1e-12) pass.
    EXPECT_LT(c.nominal_summary.iterations, 60) << c.nominal_summary.BriefReport();
    EXPECT_LT(c.optimistic_summary.iterations, 120) << c.optimistic_summary.BriefReport();
    // Definition 2 for both plans, by the distances computed here (measured
    // 0.068 each) and by feasibility.h.
    const double nominal_margin = IndependentMargin(c.nominal_plan.states, w);
    const double optimistic_margin = IndependentMargin(c.optimistic_plan.states, w);
    EXPECT_GT(nominal_margin, 0.05);
    EXPECT_GT(optimistic_margin, 0.05);
    EXPECT_NEAR(c.nominal_feasibility.margin, nominal_margin, 1e-12);
    EXPECT_NEAR(c.optimistic_feasibility.margin, optimistic_margin, 1e-12);
    EXPECT_TRUE(c.optimistic_feasibility.feasible);  // Lemma 1's conclusion
    // Lemma 1's premise: phi decreases along the optimistic (and nominal)
    // trajectory, here at 50 points per chord.
    EXPECT_LT(LargestPhiRise(c.optimistic_plan.states, w), 0.0);
    EXPECT_LT(LargestPhiRise(c.nominal_plan.states, w), 0.0);
    const DecreaseCheck dec =
        CheckDecreaseAlong(c.optimistic_plan, NavigationFunctionMap(w, kKappa));
    EXPECT_TRUE(dec.decreasing) << dec.BriefReport();
    // The plan reaches the goal's neighbourhood: phi(x_K) < 0.01 from 0.905.
    EXPECT_LT(dec.end_value, 0.01);
    EXPECT_GT(dec.start_value, 0.9);
    // Definition 3: the best case is not above the nominal cost.
    EXPECT_LE(c.optimistic_cost, c.nominal_cost + 1e-9);
    EXPECT_LE(c.max_uncertainty, 0.1 + 1e-12);
    cost[s] = c.nominal_cost;
  }
  // The world and the input box's active constraints are symmetric about
  // the ray through x0, so the two nominal detours cost the same. (The
  // optimistic costs differ, 0.05201 and 0.05189: the inscribed box of g is
  // axis-aligned, not symmetric about the ray.)
  EXPECT_NEAR(cost[0], cost[1], 1e-6 * cost[0]);
}

TEST(ObstacleAwareOcp, TheTerminalOnlyOcpRunsThroughTheObstacle) {
  // The contrast that motivates the penalty: with phi only at the terminal
  // knot the plans from (0.4, 0.6) cross the obstacle (margin about -0.1,
  // i.e. through its centre).
  const SphereWorld w = SphereWorld::PaperExample();
  const Eigen::Vector2d x0(0.4, 0.6);
  OcpOptions o;
  o.horizon = 1.0;
  o.intervals = 10;
  o.input_weight = Eigen::Vector2d::Constant(0.1);
  o.terminal_cost = NavigationFunctionMap(w, kKappa);
  const OptimisticComparison c = CompareOptimisticCost(
      PaperPlant(), o, x0, 1.0, PaperPerturbation(x0, 0.1), OptimisticSet::kInscribedBox, &w);
  EXPECT_LT(IndependentMargin(c.optimistic_plan.states, w), -0.05);
  EXPECT_LT(IndependentMargin(c.nominal_plan.states, w), -0.05);
  EXPECT_FALSE(c.optimistic_feasibility.feasible);
  EXPECT_FALSE(CheckDecreaseAlong(c.optimistic_plan, NavigationFunctionMap(w, kKappa)).decreasing);
}

TEST(ObstacleAwareOcp, OtherStartsStayFeasibleAndOptimisticIsNotAboveNominal) {
  // Starts with a clear straight path; cold starts (u = 0).
  const SphereWorld w = SphereWorld::PaperExample();
  const System sys = PaperPlant();
  const OcpOptions o = ObstacleAwareOcp(w);
  for (const Eigen::Vector2d& x0 :
       {Eigen::Vector2d(-0.5, 0.2), Eigen::Vector2d(0.6, -0.3), Eigen::Vector2d(0.05, 0.45)}) {
    const OptimisticComparison c = CompareOptimisticCost(
        sys, o, x0, 1.0, PaperPerturbation(x0, 0.1), OptimisticSet::kInscribedBox, &w);
    SCOPED_TRACE(c.BriefReport());
    EXPECT_TRUE(c.nominal_plan.converged) << x0.transpose();
    EXPECT_TRUE(c.optimistic_plan.converged) << x0.transpose();
    EXPECT_GT(IndependentMargin(c.nominal_plan.states, w), 0.0) << x0.transpose();
    EXPECT_GT(IndependentMargin(c.optimistic_plan.states, w), 0.0) << x0.transpose();
    EXPECT_LE(c.optimistic_cost, c.nominal_cost + 1e-9) << x0.transpose();
  }
}

}  // namespace ocp_obstacle_test
}  // namespace spherecover::mpc
