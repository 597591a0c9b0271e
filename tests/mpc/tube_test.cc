// Copyright 2026 The spherecover Authors.
// Theorem 1, (8) and the Sec. III-C feasibility check.
//
// Oracles: the paper's Sec. V numbers recomputed by hand from (8)
// (mu = 0.1, L = 3, delta = 0.1: R1 = 0.1 (e^0.3 - 1) / 3 = 0.0116620,
// R2 = R1 e^0.3 + R1 = 0.0274040; the paper prints 0.0117 and 0.0275, the
// second 1e-4 above the formula it states), closed forms for straight and
// circular nominal trajectories, and dense sampling of the exact trajectory.
#include "spherecover/mpc/tube.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {
namespace tube_test {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// e^0.3 to 17 digits (hand value, not from this code).
constexpr double kE03 = 1.3498588075760032;
constexpr double kR1 = 0.1 * (kE03 - 1.0) / 3.0;  // 0.011661960252533...
constexpr double kR2 = kR1 * kE03 + kR1;          // 0.027403963...

TEST(TubeRadius, PaperSectionV) {
  const double r1 = TubeRadius(0.0, 0.1, 3.0, 0.1);
  EXPECT_NEAR(r1, 0.011662, 5e-7);
  EXPECT_NEAR(r1, kR1, 1e-15);
  const double r2 = TubeRadius(r1, 0.1, 3.0, 0.1);
  EXPECT_NEAR(r2, 0.027404, 5e-7);
  EXPECT_NEAR(r2, kR2, 1e-15);
  // The paper's printed values: 0.0117 (rounded) and 0.0275 (within 1e-4).
  EXPECT_NEAR(r1, 0.0117, 5e-5);
  EXPECT_NEAR(r2, 0.0275, 1e-4);
  EXPECT_DOUBLE_EQ(SteadyStateBound(r1, 0.1, 3.0, 0.1), r2);
  // Two horizons without covering from an exact start = one horizon with
  // eps = R1 (Theorem 1 is a semigroup in t).
  EXPECT_NEAR(UncoveredRadius(0.0, 0.1, 3.0, 0.1, 2), r2, 1e-16);
  EXPECT_EQ(UncoveredRadius(0.0, 0.1, 3.0, 0.1, 0), 0.0);
  EXPECT_NEAR(UncoveredRadius(0.0, 0.1, 3.0, 0.1, 1), r1, 1e-17);
}

TEST(TubeRadius, CoveringKeepsTheBoundConstant) {
  // With covering every boundary sees R(delta); without, R(k delta) grows
  // like e^{L k delta}.
  const double eps = kR1, mu = 0.1, L = 3.0, delta = 0.1;
  const double steady = SteadyStateBound(eps, mu, L, delta);
  double previous = 0.0;
  for (int k = 1; k <= 20; ++k) {
    const double uncovered = UncoveredRadius(eps, mu, L, delta, k);
    EXPECT_GT(uncovered, previous);
    previous = uncovered;
    if (k >= 2) {
      EXPECT_GT(uncovered, steady) << "k = " << k;
    }
  }
  EXPECT_NEAR(UncoveredRadius(eps, mu, L, delta, 20),
              eps * std::exp(6.0) + mu * (std::exp(6.0) - 1.0) / L, 1e-12);
}

TEST(TubeRadius, ZeroLipschitzLimit) {
  EXPECT_DOUBLE_EQ(TubeRadius(0.02, 0.1, 0.0, 0.5), 0.02 + 0.05);
  EXPECT_DOUBLE_EQ(TubeRadius(0.0, 0.0, 0.0, 3.0), 0.0);
  // Continuous at L = 0: relative error of L -> 0 against eps + mu t is
  // O(L t), with no cancellation (expm1).
  for (double L : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15, 1e-200, 4.9e-324}) {
    const double r = TubeRadius(0.02, 0.1, L, 0.5);
    EXPECT_NEAR(r, 0.07, 0.07 * (2.0 * L * 0.5 + 1e-15)) << "L = " << L;
  }
  // Small L t: compare with the series eps (1 + Lt) + mu t (1 + Lt/2).
  const double L = 1e-8, t = 0.3;
  EXPECT_NEAR(TubeRadius(0.01, 0.2, L, t), 0.01 * (1 + L * t) + 0.2 * t * (1 + L * t / 2), 3e-17);
}

TEST(TubeRadius, Monotone) {
  const std::vector<double> values = {0.0, 1e-3, 0.05, 0.1, 1.0, 3.0};
  for (double eps : values) {
    for (double mu : values) {
      for (double L : values) {
        double previous = -1.0;
        for (double t : values) {
          const double r = TubeRadius(eps, mu, L, t);
          EXPECT_GE(r, previous);
          EXPECT_GE(r, eps);
          previous = r;
          EXPECT_LE(TubeRadius(eps, mu, L, t), TubeRadius(eps + 0.01, mu, L, t));
          EXPECT_LE(TubeRadius(eps, mu, L, t), TubeRadius(eps, mu + 0.01, L, t));
          EXPECT_LE(TubeRadius(eps, mu, L, t), TubeRadius(eps, mu, L + 0.01, t));
        }
      }
    }
  }
  EXPECT_EQ(TubeRadius(1.0, 1.0, 1000.0, 1000.0), kInf);  // overflow is +inf, not NaN
}

void ExpectThrowsNaming(const std::function<void()>& call, const std::string& name,
                        const std::string& value) {
  try {
    call();
    ADD_FAILURE() << "no exception for " << name << " = " << value;
  } catch (const InvalidArgumentError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(name + " = " + value), std::string::npos) << what;
  }
}

TEST(TubeRadius, BadArguments) {
  ExpectThrowsNaming([] { TubeRadius(kNaN, 0.1, 3, 0.1); }, "eps", "nan");
  ExpectThrowsNaming([] { TubeRadius(-0.5, 0.1, 3, 0.1); }, "eps", "-0.5");
  ExpectThrowsNaming([] { TubeRadius(0.0, -1, 3, 0.1); }, "mu", "-1");
  ExpectThrowsNaming([] { TubeRadius(0.0, kInf, 3, 0.1); }, "mu", "inf");
  // A negative rate is a one-sided Lipschitz constant (tube.h), not an
  // error; a non-finite one is.
  EXPECT_GT(TubeRadius(0.0, 0.1, -3, 0.1), 0.0);
  ExpectThrowsNaming([] { TubeRadius(0.0, 0.1, kInf, 0.1); }, "L", "inf");
  ExpectThrowsNaming([] { TubeRadius(0.0, 0.1, -kInf, 0.1); }, "L", "-inf");
  ExpectThrowsNaming([] { TubeRadius(0.0, 0.1, kNaN, 0.1); }, "L", "nan");
  ExpectThrowsNaming([] { TubeRadius(0.0, 0.1, 3, -0.25); }, "t", "-0.25");
  ExpectThrowsNaming([] { SteadyStateBound(0.01, 0.1, 3, 0.0); }, "delta", "0");
  ExpectThrowsNaming([] { SteadyStateBound(0.01, 0.1, 3, -1.0); }, "delta", "-1");
  ExpectThrowsNaming([] { UncoveredRadius(-1.0, 0.1, 3, 0.1, 2); }, "eps0", "-1");
  ExpectThrowsNaming([] { UncoveredRadius(0.01, 0.1, 3, 0.1, -2); }, "k", "-2");
  ExpectThrowsNaming([] { UncoveredRadius(0.01, 0.1, 3, kNaN, 2); }, "delta", "nan");
}

// ---------------------------------------------------------------------------
// Feasibility.

NominalPlan PlanFrom(const std::function<Eigen::VectorXd(double)>& xhat, double horizon,
                     int intervals) {
  NominalPlan plan;
  plan.horizon = horizon;
  for (int i = 0; i <= intervals; ++i) {
    const double t = horizon * i / intervals;
    plan.times.push_back(t);
    plan.states.push_back(xhat(t));
    plan.inputs.push_back(Eigen::VectorXd::Zero(2));
  }
  plan.start = plan.states.front();
  return plan;
}

// min over a dense grid of t in [0, delta] of Clearance(xhat(t)) - R(t): the
// exact tube margin up to the grid (an upper bound on the true minimum).
double DenseMargin(const std::function<Eigen::VectorXd(double)>& xhat, double delta, double eps,
                   double mu, double L, const SphereWorld& world) {
  double best = kInf;
  const int m = 20000;
  for (int k = 0; k <= m; ++k) {
    const double t = delta * k / m;
    best = std::min(best, world.Clearance(xhat(t)).distance - TubeRadius(eps, mu, L, t));
  }
  return best;
}

SphereWorld EmptyDisk() { return SphereWorld(Eigen::Vector2d(0, 0), 1.0, {}); }

TEST(TubeFeasibility, StraightLineExact) {
  // xhat(t) = x0 + v t, a trajectory of a constant field (Lipschitz 0, so
  // any L is valid); with speed_bound = |v| the between-knot deviation
  // bound is 0 and the margin is exact at the knots.
  const SphereWorld world = SphereWorld::PaperExample();
  const Eigen::Vector2d x0(-0.5, -0.2), v(0.0, -1.0);
  auto xhat = [&](double t) { return Eigen::VectorXd(x0 + v * t); };
  const NominalPlan plan = PlanFrom(xhat, 0.2, 20);
  TubeFeasibilityOptions options;
  options.speed_bound = 1.0;
  const TubeFeasibility f = CheckTubeFeasibility(plan, 0.2, 0.01, 0.1, 3.0, world, options);
  EXPECT_TRUE(f.feasible);
  // 0 up to the rounding of chord length against speed times spacing.
  EXPECT_LT(f.deviation_bound, 1e-9);
  EXPECT_EQ(f.nearest, WorldClearance::kWorkspaceBoundary);
  // The worst point is the end: 1 - |(-0.5, -0.4)| - R(0.2).
  const double expected = 1.0 - std::hypot(0.5, 0.4) - TubeRadius(0.01, 0.1, 3.0, 0.2);
  EXPECT_NEAR(f.margin, expected, 1e-9);
  EXPECT_LE(f.margin, expected);
  EXPECT_NEAR(f.time, 0.2, 1e-15);
  EXPECT_NEAR(f.max_radius, TubeRadius(0.01, 0.1, 3.0, 0.2), 1e-17);
  EXPECT_LE(f.margin, DenseMargin(xhat, 0.2, 0.01, 0.1, 3.0, world) + 1e-15);
  EXPECT_FALSE(f.BriefReport().empty());
}

TEST(TubeFeasibility, ObstacleOnThePathIsInfeasible) {
  const SphereWorld world = SphereWorld::PaperExample();
  // Straight through the obstacle at (0.2, 0.3).
  const Eigen::Vector2d x0(0.2, 0.6), v(0.0, -1.0);
  auto xhat = [&](double t) { return Eigen::VectorXd(x0 + v * t); };
  const NominalPlan plan = PlanFrom(xhat, 0.5, 10);
  const TubeFeasibility f = CheckTubeFeasibility(plan, 0.5, 0.0, 0.1, 1.0, world);
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.nearest, 0);
  EXPECT_LT(f.margin, -0.09);
  EXPECT_NEAR(f.time, 0.3, 0.05);
  // Over the first 0.1 the tube stays clear of it: 0.6 - 0.1 - 0.4 = 0.1 away.
  const TubeFeasibility early = CheckTubeFeasibility(plan, 0.1, 0.0, 0.1, 1.0, world);
  EXPECT_TRUE(early.feasible);
  EXPECT_LE(early.margin, DenseMargin(xhat, 0.1, 0.0, 0.1, 1.0, world) + 1e-12);
}

// Uniform circular motion around the origin with angular speed w: a
// trajectory of F(x) = w J x, which is w-Lipschitz. Between coarse knots the
// arc bulges outward past the chord, towards an obstacle outside the
// circle, so the chord alone would overestimate the margin.
struct Circle {
  double rho = 0.5;
  double w = 1.0;
  double phase = -0.2;
  Eigen::VectorXd operator()(double t) const {
    return Eigen::Vector2d(rho * std::cos(phase + w * t), rho * std::sin(phase + w * t));
  }
};

TEST(TubeFeasibility, ConservativeBetweenKnots) {
  const SphereWorld world(Eigen::Vector2d(0, 0), 1.0, {Sphere{Eigen::Vector2d(0.65, 0.0), 0.1}});
  const Circle arc;
  // Knots at angles -0.2 and +0.2: the arc passes angle 0, 0.05 from the
  // obstacle, while the chord's midpoint is 0.5 (1 - cos 0.2) ~ 0.01 further.
  const NominalPlan plan = PlanFrom(arc, 0.4, 1);
  const double eps = 0.001, mu = 0.0, L = arc.w;
  const double dense = DenseMargin(arc, 0.4, eps, mu, L, world);
  EXPECT_NEAR(dense, 0.05 - TubeRadius(eps, mu, L, 0.2), 1e-6);
  const TubeFeasibility f = CheckTubeFeasibility(plan, 0.4, eps, mu, L, world);
  EXPECT_EQ(f.nearest, 0);
  EXPECT_LE(f.margin, dense);
  // The slack: the deviation bound L V h^2 / 4 (vs. the true sagitta
  // rho (1 - cos(w h / 2))) plus R(h) - R(h / 2).
  EXPECT_GE(f.margin, dense - 0.03);
  // The chord's own clearance, without the deviation bound, overestimates.
  const double chord_only = 0.65 - 0.1 - 0.5 * std::cos(0.2) - TubeRadius(eps, mu, L, 0.4);
  EXPECT_GT(chord_only, dense);
  // A speed bound (here the exact speed rho w) tightens the bound through
  // the ellipse with foci at the knots, and stays conservative.
  TubeFeasibilityOptions options;
  options.speed_bound = arc.rho * arc.w;
  const TubeFeasibility g = CheckTubeFeasibility(plan, 0.4, eps, mu, L, world, options);
  EXPECT_LT(g.deviation_bound, f.deviation_bound);
  EXPECT_LE(g.margin, dense);
  EXPECT_GT(g.margin, f.margin);
  // Finer knots converge to the dense margin.
  for (int intervals : {4, 16, 64, 256}) {
    const TubeFeasibility fine =
        CheckTubeFeasibility(PlanFrom(arc, 0.4, intervals), 0.4, eps, mu, L, world);
    EXPECT_LE(fine.margin, dense) << intervals;
    EXPECT_GE(fine.margin, dense - 0.4 / intervals) << intervals;
  }
}

TEST(TubeFeasibility, ConservativeOnRandomArcs) {
  // Property: on many circular arcs through the paper's world, the margin
  // never exceeds the densely sampled one.
  const SphereWorld world = SphereWorld::PaperExample();
  int checked = 0;
  for (int i = 0; i < 60; ++i) {
    Circle arc;
    arc.rho = 0.25 + 0.01 * i;
    arc.w = 0.5 + 0.1 * (i % 13);
    arc.phase = 0.37 * i;
    const double horizon = 0.5;
    const NominalPlan plan = PlanFrom(arc, horizon, 3 + i % 5);
    const double eps = 0.002 * (i % 4), mu = 0.05;
    const TubeFeasibility f = CheckTubeFeasibility(plan, horizon, eps, mu, arc.w, world);
    const double dense = DenseMargin(arc, horizon, eps, mu, arc.w, world);
    EXPECT_LE(f.margin, dense + 1e-12) << "arc " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 60);
}

TEST(TubeFeasibility, DeltaInsideAnInterval) {
  // delta between knots: the last interval counts whole, with R(delta).
  const SphereWorld world = EmptyDisk();
  const Eigen::Vector2d v(1.0, 0.0);
  auto xhat = [&](double t) { return Eigen::VectorXd(v * t); };
  const NominalPlan plan = PlanFrom(xhat, 1.0, 10);
  TubeFeasibilityOptions options;
  options.speed_bound = 1.0;
  const TubeFeasibility f = CheckTubeFeasibility(plan, 0.25, 0.0, 0.1, 0.0, world, options);
  EXPECT_NEAR(f.margin, 1.0 - 0.3 - 0.1 * 0.25, 1e-14);
  EXPECT_NEAR(f.time, 0.25, 1e-15);
}

TEST(TubeFeasibility, InAMetricTheEllipsoidTubeIsInsideTheCheckedBalls) {
  // The straight line of StraightLineExact with the tube in |x|_P,
  // P = diag(4, 0.25): the ellipsoid {|x - xhat|_P <= R} has semi-axes R/2
  // and 2R, and the check tests the Euclidean ball of radius R /
  // sqrt(lambda_min) = 2R around it.
  const SphereWorld world = SphereWorld::PaperExample();
  const Eigen::Vector2d x0(-0.5, -0.2), v(0.0, -1.0);
  auto xhat = [&](double t) { return Eigen::VectorXd(x0 + v * t); };
  const NominalPlan plan = PlanFrom(xhat, 0.2, 20);
  const double eps = 0.01, mu = 0.1, rate = 3.0;
  TubeFeasibilityOptions options;
  options.speed_bound = 1.0;
  options.tube_rate = rate;
  options.metric = Eigen::Vector2d(4.0, 0.25).asDiagonal();
  const TubeFeasibility f = CheckTubeFeasibility(plan, 0.2, eps, mu, 3.0, world, options);
  EXPECT_TRUE(f.feasible);
  EXPECT_NEAR(f.max_radius, 2.0 * TubeRadius(eps, mu, rate, 0.2), 1e-15);
  EXPECT_NEAR(f.margin, 1.0 - std::hypot(0.5, 0.4) - 2.0 * TubeRadius(eps, mu, rate, 0.2), 1e-9);
  // Soundness against the ellipsoids themselves: every sampled boundary
  // point of every tube ellipsoid on a dense grid of t keeps at least the
  // reported margin of clearance.
  double worst = kInf;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.2 * k / 200;
    const double R = TubeRadius(eps, mu, rate, t);
    for (int j = 0; j < 360; ++j) {
      const double a = 2.0 * M_PI * j / 360;
      const Eigen::Vector2d point =
          xhat(t) + R * Eigen::Vector2d(std::cos(a) / 2.0, 2.0 * std::sin(a));
      worst = std::min(worst, world.Clearance(point).distance);
    }
  }
  EXPECT_GE(worst, f.margin - 1e-12);
  // A multiple of the identity, c^2 I, is the Euclidean check at eps / c
  // and mu / c exactly.
  options.metric = 9.0 * Eigen::Matrix2d::Identity();
  TubeFeasibilityOptions euclidean;
  euclidean.speed_bound = 1.0;
  euclidean.tube_rate = rate;
  EXPECT_NEAR(CheckTubeFeasibility(plan, 0.2, eps, mu, 3.0, world, options).margin,
              CheckTubeFeasibility(plan, 0.2, eps / 3.0, mu / 3.0, 3.0, world, euclidean).margin,
              1e-15);
  // Refused by name: no rate in the metric, not positive definite, the
  // wrong size.
  std::string why;
  TubeFeasibilityOptions bad = options;
  bad.tube_rate.reset();
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("tube_rate is not"), std::string::npos) << why;
  bad = options;
  bad.metric = Eigen::Vector2d(1.0, -1.0).asDiagonal();
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("not positive definite"), std::string::npos) << why;
  bad = options;
  bad.metric = Eigen::Matrix3d::Identity();
  EXPECT_THROW(CheckTubeFeasibility(plan, 0.2, eps, mu, 3.0, world, bad), InvalidArgumentError);
}

TEST(TubeFeasibility, BadArguments) {
  const SphereWorld world = SphereWorld::PaperExample();
  auto xhat = [](double t) { return Eigen::VectorXd(Eigen::Vector2d(-0.5, -0.5 * t)); };
  const NominalPlan plan = PlanFrom(xhat, 1.0, 4);
  EXPECT_THROW(CheckTubeFeasibility(plan, 0.0, 0.01, 0.1, 3, world), InvalidArgumentError);
  EXPECT_THROW(CheckTubeFeasibility(plan, 1.5, 0.01, 0.1, 3, world), InvalidArgumentError);
  EXPECT_THROW(CheckTubeFeasibility(plan, 0.5, -0.01, 0.1, 3, world), InvalidArgumentError);
  EXPECT_THROW(CheckTubeFeasibility(plan, 0.5, 0.01, kNaN, 3, world), InvalidArgumentError);
  // L h = 10 * 0.25 >= 2: the motion between knots cannot be bounded.
  try {
    CheckTubeFeasibility(plan, 0.5, 0.01, 0.1, 10.0, world);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("L h = 2.5"), std::string::npos) << e.what();
  }
  TubeFeasibilityOptions options;
  options.speed_bound = 0.5;  // the plan's speed: fine with any L
  EXPECT_NO_THROW(CheckTubeFeasibility(plan, 0.5, 0.01, 0.1, 10.0, world, options));
  options.speed_bound = 0.1;  // below the plan's own speed
  EXPECT_THROW(CheckTubeFeasibility(plan, 0.5, 0.01, 0.1, 1.0, world, options),
               InvalidArgumentError);
  options.speed_bound = kNaN;
  EXPECT_THROW(CheckTubeFeasibility(plan, 0.5, 0.01, 0.1, 1.0, world, options),
               InvalidArgumentError);
  NominalPlan bad = plan;
  bad.times[0] = 0.1;
  EXPECT_THROW(CheckTubeFeasibility(bad, 0.5, 0.01, 0.1, 1.0, world), InvalidArgumentError);
  bad = plan;
  bad.times[2] = bad.times[1];
  EXPECT_THROW(CheckTubeFeasibility(bad, 0.5, 0.01, 0.1, 1.0, world), InvalidArgumentError);
  bad = plan;
  bad.states[1] = Eigen::Vector3d(0, 0, 0);
  EXPECT_THROW(CheckTubeFeasibility(bad, 0.5, 0.01, 0.1, 1.0, world), InvalidArgumentError);
  bad = plan;
  bad.states.pop_back();
  EXPECT_THROW(CheckTubeFeasibility(bad, 0.5, 0.01, 0.1, 1.0, world), InvalidArgumentError);
}

// ---------------------------------------------------------------------------
// Bisection for delta and eps.

// Straight out towards the workspace boundary at speed v: with
// speed_bound = v the margin at a knot delta is 1 - v delta - R(delta).
TEST(LargestFeasible, DeltaMatchesClosedForm) {
  const SphereWorld world = EmptyDisk();
  const double v = 5.0, eps = 0.01, mu = 0.1, L = 3.0;
  auto xhat = [&](double t) { return Eigen::VectorXd(Eigen::Vector2d(v * t, 0.0)); };
  const NominalPlan plan = PlanFrom(xhat, 0.3, 3000);  // h = 1e-4
  TubeSearchOptions options;
  options.feasibility.speed_bound = v;
  const TubeSearchResult r = LargestFeasibleDelta(plan, eps, mu, L, world, options);
  ASSERT_TRUE(r.found);
  // The root of 1 - v d - R(d), by bisection here on the closed form.
  double lo = 0.0, hi = 0.3;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (1.0 - v * mid - TubeRadius(eps, mu, L, mid) > 0.0 ? lo : hi) = mid;
  }
  // Between knots the check uses the interval's far end: conservative by at
  // most one knot spacing.
  EXPECT_LE(r.value, lo);
  EXPECT_GE(r.value, lo - 1.5e-4);
  EXPECT_GE(r.margin, 0.0);
  EXPECT_LT(r.margin, 6e-4);
  EXPECT_TRUE(r.at_value.feasible);
  EXPECT_FALSE(
      CheckTubeFeasibility(plan, r.value + 2e-4, eps, mu, L, world, options.feasibility).feasible);
  EXPECT_NE(r.BriefReport("delta").find("largest feasible delta"), std::string::npos);

  // The same through a callback and through a policy.
  const TubeSearchResult c =
      LargestFeasibleDelta([&](double) { return plan; }, 0.3, eps, mu, L, world, options);
  EXPECT_NEAR(c.value, r.value, 1e-9 * 0.3 + 1e-15);
}

// A policy whose plan is the straight line above (no solver involved).
class StraightPolicy : public NominalPolicy {
 public:
  explicit StraightPolicy(double v)
      : v_(v),
        system_(MakeFixedAutoDiffSystem<2, 2>(
            "single integrator",
            [](const auto* x, const auto* u, auto* xdot) {
              (void)x;
              xdot[0] = u[0];
              xdot[1] = u[1];
            },
            0.1)) {}
  std::string name() const override { return "straight"; }
  const System& system() const override { return system_; }
  NominalPlan Plan(const Eigen::VectorXd& x0, double horizon, const NominalPlan*) const override {
    NominalPlan plan;
    plan.start = x0;
    plan.horizon = horizon;
    const int m = 1000;
    for (int i = 0; i <= m; ++i) {
      const double t = horizon * i / m;
      plan.times.push_back(t);
      plan.states.push_back(x0 + Eigen::Vector2d(v_ * t, 0.0));
      plan.inputs.push_back(Eigen::Vector2d(v_, 0.0));
    }
    return plan;
  }
  Eigen::VectorXd Control(const NominalPlan&, double, const Eigen::VectorXd&) const override {
    return Eigen::Vector2d(v_, 0.0);
  }
  bool is_feedback() const override { return false; }

 private:
  double v_;
  System system_;
};

TEST(LargestFeasible, DeltaFromPolicy) {
  const SphereWorld world = EmptyDisk();
  const StraightPolicy policy(2.0);
  TubeSearchOptions options;
  options.feasibility.speed_bound = 2.0;
  const TubeSearchResult r =
      LargestFeasibleDelta(policy, Eigen::Vector2d(0.0, 0.0), 0.6, 0.0, 0.1, 3.0, world, options);
  ASSERT_TRUE(r.found);
  // 1 - 2 d - 0.1 (e^{3d} - 1) / 3 = 0 at d ~ 0.467.
  const double g = 1.0 - 2.0 * r.value - TubeRadius(0.0, 0.1, 3.0, r.value);
  EXPECT_GE(g, 0.0);
  EXPECT_LT(g, 2.0 * 0.6 / 1000 * 1.5);
  // The whole horizon when the tube never reaches the boundary.
  const TubeSearchResult all =
      LargestFeasibleDelta(policy, Eigen::Vector2d(0.0, 0.0), 0.1, 0.0, 0.1, 3.0, world, options);
  EXPECT_TRUE(all.found);
  EXPECT_EQ(all.value, 0.1);
  EXPECT_EQ(all.iterations, 0);
}

TEST(LargestFeasible, EpsMatchesClosedForm) {
  const SphereWorld world = EmptyDisk();
  const double v = 1.0, mu = 0.1, L = 3.0, delta = 0.5;
  auto xhat = [&](double t) { return Eigen::VectorXd(Eigen::Vector2d(v * t, 0.0)); };
  const NominalPlan plan = PlanFrom(xhat, 1.0, 100);  // delta is a knot
  TubeSearchOptions options;
  options.feasibility.speed_bound = v;
  const TubeSearchResult r = LargestFeasibleEps(plan, delta, mu, L, world, options);
  ASSERT_TRUE(r.found);
  // margin(eps) = 1 - v delta - eps e^{L delta} - mu (e^{L delta} - 1)/L.
  const double e = std::exp(L * delta);
  const double expected = (1.0 - v * delta - mu * (e - 1.0) / L) / e;
  EXPECT_LE(r.value, expected);
  EXPECT_NEAR(r.value, expected, 2e-9);
  EXPECT_GE(r.margin, 0.0);
  EXPECT_LT(r.margin, 1e-8);

  // No feasible eps at all when the nominal path itself leaves the disk.
  const TubeSearchResult none = LargestFeasibleEps(plan, 1.0, mu, L, world, options);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.value, 0.0);
  EXPECT_LT(none.margin, 0.0);
  EXPECT_NE(none.BriefReport("eps").find("no feasible eps"), std::string::npos);
}

TEST(LargestFeasible, BadOptions) {
  const SphereWorld world = EmptyDisk();
  auto xhat = [](double t) { return Eigen::VectorXd(Eigen::Vector2d(0.1 * t, 0.0)); };
  const NominalPlan plan = PlanFrom(xhat, 1.0, 10);
  TubeSearchOptions options;
  options.tolerance = 0.0;
  EXPECT_THROW(LargestFeasibleDelta(plan, 0.0, 0.1, 1.0, world, options), InvalidArgumentError);
  options = {};
  options.max_iterations = 0;
  EXPECT_THROW(LargestFeasibleEps(plan, 0.5, 0.1, 1.0, world, options), InvalidArgumentError);
  EXPECT_THROW(
      LargestFeasibleDelta([](double) { return NominalPlan(); }, -1.0, 0.0, 0.1, 1.0, world),
      InvalidArgumentError);
}

// LargestFeasibleDelta with the paper's feedback policy (policy.h, RK4
// plans), from behind the obstacle: the robot barely moves (|u| ~ 0.01
// |grad phi|), so the largest delta is close to where R(delta) alone
// reaches the start's clearance, eps e^{3d} + (0.1/3)(e^{3d} - 1) = 0.1121.
TEST(LargestFeasible, PaperFeedbackPolicy) {
  const SphereWorld world = SphereWorld::PaperExample();
  const System plant = MakeFixedAutoDiffSystem<2, 2>(
      "single integrator",
      [](const auto* x, const auto* u, auto* xdot) {
        (void)x;
        xdot[0] = u[0];
        xdot[1] = u[1];
      },
      0.1);
  const FeedbackPolicy policy(plant, NavigationFeedbackLaw(world, 2.3, 0.01), 0.01, "nav");
  const Eigen::Vector2d x0(0.35, 0.45);
  const TubeSearchResult r = LargestFeasibleDelta(policy, x0, 1.0, kR1, 0.1, 3.0, world);
  ASSERT_TRUE(r.found) << r.BriefReport("delta");
  EXPECT_EQ(r.at_value.nearest, 0);
  const double clearance = world.Clearance(x0).distance;
  double lo = 0.0, hi = 1.0;  // the static root
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (TubeRadius(kR1, 0.1, 3.0, mid) < clearance ? lo : hi) = mid;
  }
  EXPECT_NEAR(r.value, lo, 0.05);
  EXPECT_GE(r.margin, 0.0);
  // The same plan, checked directly: feasible at the value, not just above,
  // and the margin is below the densely sampled one of the knot polyline.
  const NominalPlan plan = policy.Plan(x0, 1.0, nullptr);
  TubeFeasibilityOptions options;
  EXPECT_TRUE(CheckTubeFeasibility(plan, r.value, kR1, 0.1, 3.0, world, options).feasible);
  EXPECT_FALSE(CheckTubeFeasibility(plan, r.value + 1e-3, kR1, 0.1, 3.0, world, options).feasible);
  const double dense =
      DenseMargin([&](double t) { return plan.StateAt(t); }, r.value, kR1, 0.1, 3.0, world);
  EXPECT_LE(r.margin, dense);
  EXPECT_GT(r.margin, dense - 1e-3);
}

// The paper's Sec. V set-up end to end: the nominal closed loop
// xdot = -0.01 grad phi integrated (Simulate, g = 0) into a plan with knots
// every 0.01, and the tube of (8) with eps = R1, L = 3 over delta = 0.1.
TEST(TubeFeasibility, PaperExampleNominalTube) {
  const SphereWorld world = SphereWorld::PaperExample();
  const DifferentiableMap law = NavigationFeedbackLaw(world, 2.3, 0.01);
  const System plant = MakeAutoDiffSystem(
      "single integrator", 2, 2,
      [](const auto* x, const auto* u, auto* xdot) {
        (void)x;
        xdot[0] = u[0];
        xdot[1] = u[1];
      },
      0.1);
  const Eigen::Vector2d x0(0.5, 0.6);
  SimulationOptions sim;
  for (int i = 1; i <= 20; ++i) sim.output_times.push_back(0.01 * i);
  const SimulationResult run = Simulate(
      plant, [&](double, const Eigen::VectorXd& x) { return law.Value(x); }, ZeroPerturbation(), x0,
      0.0, 0.2, sim);
  ASSERT_EQ(run.termination, SimulationResult::Termination::kCompleted);
  NominalPlan plan;
  plan.horizon = 0.2;
  plan.times.push_back(0.0);
  plan.states.push_back(x0);
  for (int idx : run.output_indices) {
    plan.times.push_back(run.times[static_cast<std::size_t>(idx)]);
    plan.states.push_back(run.states[static_cast<std::size_t>(idx)]);
  }
  const TubeFeasibility f = CheckTubeFeasibility(plan, 0.1, kR1, 0.1, 3.0, world);
  EXPECT_TRUE(f.feasible) << f.BriefReport();
  EXPECT_NEAR(f.max_radius, kR2, 1e-15);
  // The robot moves slowly (|u| ~ 0.01 |grad phi|), so the tube hardly
  // leaves its start: the margin is about Clearance(x0) - R(delta).
  EXPECT_NEAR(f.margin, world.Clearance(x0).distance - kR2, 0.01);
  // And the largest eps whose tube over delta = 0.1 stays feasible.
  const TubeSearchResult eps = LargestFeasibleEps(plan, 0.1, 0.1, 3.0, world);
  ASSERT_TRUE(eps.found);
  EXPECT_GT(eps.value, kR1);
}

}  // namespace tube_test
}  // namespace spherecover::mpc
