// Copyright 2026 The spherecover Authors.
// Tubes with a one-sided rate l (tube.h, "One-sided rate"): negative l,
// l -> 0 from both sides, the feasibility check with a shrinking tube, and a
// simulation of x' = A x + g with a contracting A and the adversarial
// g = mu (x - xhat)/|x - xhat|.
//
// Oracles, none of them TubeRadius itself:
//  - the closed form of e' = l e + mu, e(0) = eps, evaluated in long double:
//    e(t) = eps e^{lt} + mu (e^{lt} - 1)/l, with (e^{lt} - 1)/l summed as the
//    Taylor series t sum_k (lt)^{k-1}/k! where |lt| <= 1 (no cancellation)
//    and from expl where |lt| > 1 (there |e^{lt} - 1| >= 0.63);
//  - classical RK4 of the same scalar ODE;
//  - for the simulation, the exact radial equation: with A symmetric and
//    the deviation e along the eigenvector of the largest eigenvalue l, the
//    adversary keeps e on that line and |e|' = l |e| + mu exactly, so the
//    bound is attained.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace one_sided_tube_test {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

long double ClosedForm(long double eps, long double mu, long double l, long double t) {
  const long double lt = l * t;
  long double growth;  // (e^{lt} - 1) / l
  if (std::fabs(lt) <= 1.0L) {
    long double term = 1.0L, sum = 0.0L;  // term = (lt)^{k-1} / k!
    for (int k = 1; k <= 40; ++k) {
      term = k == 1 ? 1.0L : term * lt / k;
      sum += term;
    }
    growth = t * sum;
  } else {
    growth = (std::exp(lt) - 1.0L) / l;
  }
  return eps * std::exp(lt) + mu * growth;
}

// RK4 of e' = l e + mu from e(0) = eps over [0, t] in `steps` steps.
double Rk4Scalar(double eps, double mu, double l, double t, int steps) {
  const double h = t / steps;
  double e = eps;
  auto f = [&](double y) { return l * y + mu; };
  for (int i = 0; i < steps; ++i) {
    const double k1 = f(e), k2 = f(e + 0.5 * h * k1), k3 = f(e + 0.5 * h * k2), k4 = f(e + h * k3);
    e += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return e;
}

TEST(OneSidedTube, NegativeRateMatchesTheClosedForm) {
  // l t spans -1e-8 (series branch) through -0.5 and -50 (expm1 branch).
  struct Case {
    double eps, mu, l, t;
  };
  const std::vector<Case> cases = {
      {0.02, 0.1, -1e-8, 1.0},   {0.02, 0.1, -1e-6, 3.0},   {0.0, 0.3, -2e-6, 4.0},
      {0.02, 0.1, -0.5, 1.0},    {0.05, 0.0, -0.5, 1.0},    {0.0, 0.1, -1.0, 0.5},
      {0.02, 0.1, -3.0, 0.2},    {0.02, 0.1, -50.0, 1.0},   {1.0, 2.0, -25.0, 2.0},
      {0.01, 0.2, -1e-300, 7.0}, {0.3, 0.0, -4.9e-324, 1.0}};
  for (const Case& c : cases) {
    const double r = TubeRadius(c.eps, c.mu, c.l, c.t);
    const double truth = static_cast<double>(ClosedForm(c.eps, c.mu, c.l, c.t));
    EXPECT_NEAR(r, truth, 6e-16 * truth) << "l = " << c.l << ", t = " << c.t;
    EXPECT_EQ(SteadyStateBound(c.eps, c.mu, c.l, c.t), r);
    EXPECT_NEAR(UncoveredRadius(c.eps, c.mu, c.l, c.t / 4, 4), r, 1e-15 * truth);
  }
  // The ODE itself, independently of any formula (RK4 error ~ (l h)^4).
  for (double l : {-0.5, -3.0, -50.0}) {
    const double truth = Rk4Scalar(0.02, 0.1, l, 1.0, 20000);
    EXPECT_NEAR(TubeRadius(0.02, 0.1, l, 1.0), truth, 1e-12) << "l = " << l;
  }
  // The contracting tube tends to mu / |l| and never goes below it from
  // above (eps > mu/|l|) nor above it from below (eps < mu/|l|).
  EXPECT_NEAR(TubeRadius(0.5, 0.1, -2.0, 40.0), 0.05, 1e-17);
  EXPECT_NEAR(TubeRadius(0.0, 0.1, -2.0, 40.0), 0.05, 1e-17);
  EXPECT_EQ(TubeRadius(0.3, 0.0, -1e300, 1e300), 0.0);  // l t = -inf: e^{lt} = 0
}

TEST(OneSidedTube, ContinuousAtZeroFromBothSides) {
  const double eps = 0.02, mu = 0.1, t = 0.5;
  const double at_zero = TubeRadius(eps, mu, 0.0, t);
  EXPECT_DOUBLE_EQ(at_zero, eps + mu * t);
  for (double a : {1e-3, 1e-5, 1.99e-5, 2.01e-5, 1e-6, 1e-9, 1e-12, 1e-15, 1e-200, 4.9e-324}) {
    const double above = TubeRadius(eps, mu, a, t), below = TubeRadius(eps, mu, -a, t);
    // dR/dl at 0 is eps t + mu t^2 / 2 = 0.0225 and d2R/dl2 is
    // eps t^2 + mu t^3 / 3: R(+-a) - R(0) = +-0.0225 a + O(a^2), to rounding
    // (a few ulps of R = 0.07).
    const double slope = eps * t + mu * t * t / 2, curvature = eps * t * t + mu * t * t * t / 3;
    EXPECT_NEAR(above - at_zero, slope * a, curvature * a * a + 5e-17) << "a = " << a;
    EXPECT_NEAR(at_zero - below, slope * a, curvature * a * a + 5e-17) << "a = " << a;
    EXPECT_LE(below, at_zero);
    EXPECT_GE(above, at_zero);
  }
  // Across the switch between series and expm1 (|l t| = 1e-5) on both sides.
  for (double lt : {-1.0000001e-5, -0.9999999e-5, 0.9999999e-5, 1.0000001e-5}) {
    const double l = lt / t;
    const double truth = static_cast<double>(ClosedForm(eps, mu, l, t));
    EXPECT_NEAR(TubeRadius(eps, mu, l, t), truth, 2e-16 * truth) << "l t = " << lt;
  }
}

TEST(OneSidedTube, IncreasingInTheRateAndShrinkingWhenContracting) {
  const std::vector<double> rates = {-50, -3, -0.5, -1e-8, 0, 1e-8, 0.5, 3};
  for (double t : {0.0, 0.05, 0.2, 1.0}) {
    double previous = -1.0;
    for (double l : rates) {
      const double r = TubeRadius(0.02, 0.1, l, t);
      EXPECT_GE(r, previous) << "l = " << l << ", t = " << t;
      previous = r;
    }
  }
  // l eps + mu < 0: R decreases from eps; > 0: increases.
  double previous = kInf;
  for (double t = 0.0; t <= 2.0; t += 0.1) {
    const double r = TubeRadius(0.1, 0.05, -1.0, t);
    EXPECT_LE(r, previous);
    EXPECT_GE(r, 0.05);
    previous = r;
  }
  EXPECT_EQ(TubeRadius(0.0, 1.0, 1000.0, 1000.0), kInf);  // eps = 0: +inf, not NaN
  EXPECT_EQ(TubeRadius(1.0, 0.0, 1000.0, 1000.0), kInf);
}

void ExpectThrowsNaming(const std::function<void()>& call, const std::string& text) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected " << text;
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(OneSidedTube, BadRates) {
  ExpectThrowsNaming([] { TubeRadius(0.01, 0.1, kNaN, 1.0); }, "TubeRadius: L = nan");
  ExpectThrowsNaming([] { TubeRadius(0.01, 0.1, -kInf, 1.0); }, "L = -inf");
  ExpectThrowsNaming([] { SteadyStateBound(0.01, 0.1, kInf, 1.0); }, "L = inf");
  ExpectThrowsNaming([] { UncoveredRadius(0.01, 0.1, kNaN, 1.0, 2); }, "L = nan");
  ExpectThrowsNaming([] { UncoveredRadius(-0.01, 0.1, -1.0, 1.0, 2); }, "eps0 = -0.01");
  // The feasibility check takes the true L (>= 0) and the rate separately.
  const SphereWorld world(Eigen::Vector2d(0, 0), 1.0, {});
  NominalPlan plan;
  for (int i = 0; i <= 4; ++i) {
    plan.times.push_back(0.25 * i);
    plan.states.push_back(Eigen::Vector2d(0.1 * i, 0.0));
  }
  ExpectThrowsNaming([&] { CheckTubeFeasibility(plan, 1.0, 0.01, 0.1, -1.0, world); }, "L = -1");
  TubeFeasibilityOptions o;
  o.tube_rate = kNaN;
  ExpectThrowsNaming([&] { CheckTubeFeasibility(plan, 1.0, 0.01, 0.1, 1.0, world, o); },
                     "tube_rate = nan");
  o.tube_rate = -kInf;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("tube_rate = -inf"), std::string::npos) << why;
  TubeSearchOptions so;
  so.feasibility.tube_rate = kInf;
  EXPECT_FALSE(so.IsValid(&why));
  EXPECT_NE(why.find("feasibility.tube_rate = inf"), std::string::npos) << why;
}

// A plan at rest near the workspace boundary: the chord is a point, so the
// between-knot bound is 0 and the margin is clearance - max_t R(t). A
// shrinking tube is widest at t = 0, where it is eps, not at the knot ends.
TEST(OneSidedTube, FeasibilityTakesTheWidestPointOfAShrinkingTube) {
  const SphereWorld world(Eigen::Vector2d(0, 0), 1.0, {});
  NominalPlan plan;
  for (int i = 0; i <= 10; ++i) {
    plan.times.push_back(0.05 * i);
    plan.states.push_back(Eigen::Vector2d(0.9, 0.0));
  }
  const double eps = 0.05, mu = 0.02, L = 2.0, delta = 0.5;
  TubeFeasibilityOptions o;
  o.tube_rate = -1.0;  // l eps + mu = -0.03 < 0: shrinking
  const TubeFeasibility shrinking = CheckTubeFeasibility(plan, delta, eps, mu, L, world, o);
  EXPECT_DOUBLE_EQ(shrinking.margin, 0.1 - eps);
  EXPECT_EQ(shrinking.interval, 0);
  EXPECT_EQ(shrinking.max_radius, eps);
  // With the rate L the tube grows and is widest at delta.
  const TubeFeasibility growing = CheckTubeFeasibility(plan, delta, eps, mu, L, world);
  EXPECT_DOUBLE_EQ(growing.margin, 0.1 - TubeRadius(eps, mu, L, delta));
  EXPECT_DOUBLE_EQ(growing.max_radius, TubeRadius(eps, mu, L, delta));
  // An unset rate is the rate L.
  o.tube_rate = L;
  EXPECT_EQ(CheckTubeFeasibility(plan, delta, eps, mu, L, world, o).margin, growing.margin);
}

// The between-knot bound uses L whatever the rate: on a circular arc the
// deviation bound is the same with and without a rate, and the margin moves
// by the change of R alone.
TEST(OneSidedTube, BetweenKnotBoundKeepsTheTrueLipschitzConstant) {
  const SphereWorld world(Eigen::Vector2d(0, 0), 1.0, {});
  // xhat' = W xhat with W the rotation generator at angular speed w: L = w,
  // l = 0 (a rotation is an isometry).
  const double w = 2.0, r0 = 0.5;
  NominalPlan plan;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.025 * i;
    plan.times.push_back(t);
    plan.states.push_back(Eigen::Vector2d(r0 * std::cos(w * t), r0 * std::sin(w * t)));
  }
  const double eps = 0.01, mu = 0.1, delta = 0.5;
  const TubeFeasibility with_l = CheckTubeFeasibility(plan, delta, eps, mu, w, world);
  TubeFeasibilityOptions o;
  o.tube_rate = 0.0;
  const TubeFeasibility with_zero = CheckTubeFeasibility(plan, delta, eps, mu, w, world, o);
  EXPECT_EQ(with_zero.deviation_bound, with_l.deviation_bound);
  EXPECT_GT(with_l.deviation_bound, 0.0);
  // The workspace margin is the same on every interval (the chord ends are
  // all at radius r0), so the worst interval is the last one for both.
  EXPECT_NEAR(with_zero.margin - with_l.margin,
              TubeRadius(eps, mu, w, delta) - TubeRadius(eps, mu, 0.0, delta), 1e-15);
  // The searches pass the rate through their feasibility options.
  TubeSearchOptions so;
  so.feasibility.tube_rate = 0.0;
  const TubeSearchResult a = LargestFeasibleEps(plan, delta, mu, w, world, so);
  const TubeSearchResult b = LargestFeasibleEps(plan, delta, mu, w, world);
  EXPECT_GT(a.value, b.value);
}

// x' = A x + g(t) against the nominal xhat' = A xhat, with the adversary
// g = mu (x - xhat)/|x - xhat| pushing the deviation outwards. RK4 of both
// states with step h; returns the largest deviation / R(t) and the ratio at
// the end, over t in (0, T].
struct Ratios {
  double max_ratio = 0.0;  // max_t |e(t)| / R(t)
  double end_ratio = 0.0;  // |e(T)| / R(T)
  double end_deviation = 0.0;
};

Ratios Simulate(const Eigen::MatrixXd& A, const Eigen::VectorXd& e0, double mu, double rate,
                double T, int steps) {
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXd z(2 * n);  // (x, xhat)
  z.head(n) = Eigen::VectorXd::Constant(n, 0.3) + e0;
  z.tail(n) = Eigen::VectorXd::Constant(n, 0.3);
  auto f = [&](const Eigen::VectorXd& s) {
    Eigen::VectorXd d(2 * n);
    const Eigen::VectorXd e = s.head(n) - s.tail(n);
    const double norm = e.norm();
    d.head(n) =
        A * s.head(n) + (norm > 0 ? Eigen::VectorXd(mu * e / norm) : Eigen::VectorXd::Zero(n));
    d.tail(n) = A * s.tail(n);
    return d;
  };
  const double eps = e0.norm(), h = T / steps;
  Ratios out;
  for (int i = 1; i <= steps; ++i) {
    const Eigen::VectorXd k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2),
                          k4 = f(z + h * k3);
    z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double dev = (z.head(n) - z.tail(n)).norm();
    const double ratio = dev / TubeRadius(eps, mu, rate, i * h);
    out.max_ratio = std::max(out.max_ratio, ratio);
    if (i == steps) {
      out.end_ratio = ratio;
      out.end_deviation = dev;
    }
  }
  return out;
}

TEST(OneSidedTube, ContractingLinearSystemUnderTheOutwardAdversary) {
  // A = Q diag(-1, -3, -4) Q^T: l = -1, |A|_2 = 4.
  const double theta = 0.7;
  Eigen::Matrix3d Q =
      Eigen::AngleAxisd(theta, Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  const Eigen::Matrix3d A = Q * Eigen::Vector3d(-1.0, -3.0, -4.0).asDiagonal() * Q.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  const double l = eig.eigenvalues().maxCoeff();
  const double L = Eigen::JacobiSVD<Eigen::Matrix3d>(A).singularValues()(0);
  ASSERT_NEAR(l, -1.0, 1e-12);
  ASSERT_NEAR(L, 4.0, 1e-12);
  const double eps = 0.02, mu = 0.1, T = 1.0;
  const int steps = 400;  // h = 2.5e-3: RK4 error far below the tolerances
  // Along the top eigenvector the bound is attained.
  const Eigen::Vector3d top = eig.eigenvectors().col(2);
  const Ratios attained = Simulate(A, eps * top, mu, l, T, steps);
  EXPECT_LE(attained.max_ratio, 1.0 + 1e-9);
  EXPECT_GT(attained.end_ratio, 1.0 - 1e-9);
  // From other directions it holds, and the deviation still approaches
  // the attracting radius mu / |l| from below.
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -1, 0.5), Eigen::Vector3d(-1, -1, 1)}) {
    const Ratios r = Simulate(A, eps * d.normalized(), mu, l, T, steps);
    EXPECT_LE(r.max_ratio, 1.0 + 1e-9) << d.transpose();
  }
  // The tube with L is far looser: R_L(1) / R_l(1) > 20.
  const double r_l = TubeRadius(eps, mu, l, T), r_big = TubeRadius(eps, mu, L, T);
  std::printf("contracting A: l = %.6g, L = %.6g, R_l(1) = %.6g, R_L(1) = %.6g, |e(1)| = %.6g\n", l,
              L, r_l, r_big, attained.end_deviation);
  EXPECT_GT(r_big / r_l, 20.0);
  EXPECT_LT(attained.end_deviation / r_big, 0.05);
}

TEST(OneSidedTube, NonNormalContractingSystemStaysInsideTheOneSidedTube) {
  // A = [[-1, 1.5], [0, -2]]: spectral abscissa -1, l = mu_2(A) ~ -0.599,
  // |A|_2 ~ 2.58. The adversary cannot keep e on the worst direction, so
  // the bound holds strictly, but it is still within a factor of the
  // deviation while the L-tube is an order of magnitude wider.
  Eigen::Matrix2d A;
  A << -1.0, 1.5, 0.0, -2.0;
  const double l =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(0.5 * (A + A.transpose())).eigenvalues()(1);
  const double L = Eigen::JacobiSVD<Eigen::Matrix2d>(A).singularValues()(0);
  ASSERT_LT(l, 0.0);
  const double eps = 0.02, mu = 0.1, T = 2.0;
  double worst = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double a = 3.14159265358979323846 * k / 8;
    const Ratios r =
        Simulate(A, Eigen::Vector2d(eps * std::cos(a), eps * std::sin(a)), mu, l, T, 400);
    EXPECT_LE(r.max_ratio, 1.0 + 1e-9) << "angle " << a;
    worst = std::max(worst, r.end_ratio);
  }
  std::printf("non-normal A: l = %.6g, L = %.6g, max_angle |e(T)| / R_l(T) = %.4f\n", l, L, worst);
  EXPECT_GT(worst, 0.5);  // |e(T)| against R_l(T): the one-sided bound is not loose
  EXPECT_GT(TubeRadius(eps, mu, L, T) / TubeRadius(eps, mu, l, T), 10.0);
}

}  // namespace one_sided_tube_test
}  // namespace spherecover::mpc
