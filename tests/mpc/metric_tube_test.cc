// Copyright 2026 The spherecover Authors.
// Tubes in a weighted norm |x|_P = sqrt(x' P x) (RobustCoverMpcOptions::metric,
// LipschitzOptions::metric; docs/theory.md, "1b. Tubes in a weighted norm"):
// the estimators' mu_P and |.|_P of linear fields, the controller on a
// non-normal linear loop whose Euclidean rate is positive and whose rate in
// a Lyapunov metric is negative, its ellipsoid covers, and the refusal of bad
// metrics.
//
// Oracles, all closed forms or first-principles computations written here:
//  - mu_P(A) is the largest generalised eigenvalue of ((P A + A' P)/2, P),
//    and |A|_P the square root of the largest of (A' P A, P) (Soderlind,
//    "The logarithmic norm. History and modern theory", BIT 46 (2006)
//    631-652, on weighted norms), computed by Eigen's GeneralizedSelfAdjointEigenSolver,
//    not by the estimator's U A U^{-1};
//  - for A = [[-1, 10], [0, -1]]: mu_2(A) = lambda_max((A + A')/2) = -1 + 5
//    = 4, and P solving the Lyapunov equation A'P + PA = -I (solved here by
//    its Kronecker form) gives <A v, v>_P = -|v|^2 / 2, so
//    mu_P(A) = -1 / (2 lambda_max(P)) and, along any e,
//    <A e, e>_P / |e|_P^2 >= -1 / (2 lambda_min(P));
//  - the nominal loop x' = A x has xhat(s) = e^{-s} (I + s N) xhat(0), N =
//    A + I nilpotent; the disturbance g = mu e / |e|_P (e = x - xhat) has
//    |g|_P = mu and pushes |e|_P outward at the largest rate the field
//    allows along e;
//  - the ellipsoid cover is checked by VerifyCover (CGAL, exact in 2-D) and
//    by brute force: random points of {|x - p|_P <= R} are each within eps
//    in |.|_P (computed as sqrt(d' P d)) of a centre, and the chosen centre
//    is the P-nearest by a scan.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <string>

#include "mpc/sampling_internal.h"
#include "property_seed.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/feasibility.h"
#include "spherecover/mpc/lipschitz.h"
#include "spherecover/mpc/region.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace metric_tube_test {

// A = [[-1, 10], [0, -1]]: stable (both eigenvalues -1) and far from normal.
Eigen::Matrix2d NonNormalA() { return (Eigen::Matrix2d() << -1.0, 10.0, 0.0, -1.0).finished(); }

// The solution of A'P + P A = -Q, from its Kronecker form
// (I (x) A' + A' (x) I) vec(P) = -vec(Q).
Eigen::MatrixXd Lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // Column-major vec: vec(A' P) = (I (x) A') vec(P), block-diagonal with
  // blocks A'; vec(P A) = (A' (x) I) vec(P), whose block (i, j) is A(j, i) I.
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    K.block(i * n, i * n, n, n) += A.transpose();
    for (Eigen::Index j = 0; j < n; ++j) K.block(i * n, j * n, n, n) += A(j, i) * I;
  }
  const Eigen::VectorXd vec_q = Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd vec_p = K.fullPivLu().solve(-vec_q);
  const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(vec_p.data(), n, n);
  return 0.5 * (P + P.transpose());
}

double MaxGeneralisedEigenvalue(const Eigen::MatrixXd& S, const Eigen::MatrixXd& P) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> g(S, P, Eigen::EigenvaluesOnly);
  return g.eigenvalues().maxCoeff();
}

double PNorm(const Eigen::MatrixXd& P, const Eigen::VectorXd& v) { return std::sqrt(v.dot(P * v)); }

// F(x) = A x with its constant Jacobian (column-major, as DifferentiableMap).
DifferentiableMap LinearField(const Eigen::MatrixXd& A) {
  DifferentiableMap F;
  F.in_dim = F.out_dim = static_cast<int>(A.rows());
  F.eval = [A](const double* x, double* out, double* jac) {
    const Eigen::Index n = A.rows();
    Eigen::Map<Eigen::VectorXd>(out, n) = A * Eigen::Map<const Eigen::VectorXd>(x, n);
    if (jac) Eigen::Map<Eigen::MatrixXd>(jac, n, n) = A;
  };
  return F;
}

TEST(MetricTube, LogNormAndNormInAMetricAreTheGeneralisedEigenvalues) {
  std::mt19937_64 rng(testing_support::PropertySeed("MetricTube.LogNormAndNorm"));
  LipschitzOptions no_ascent;
  no_ascent.ascent_starts = 0;
  for (int n : {2, 4}) {
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::MatrixXd A(n, n), B(n, n);
      for (int i = 0; i < n * n; ++i) {
        A.data()[i] = internal::StandardNormal(rng);
        B.data()[i] = internal::StandardNormal(rng);
      }
      const Eigen::MatrixXd P = B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
      LipschitzOptions o = no_ascent;
      o.metric = P;
      const Region ball = Region::Ball(Eigen::VectorXd::Zero(n), 1.0);
      const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(LinearField(A), ball, 8, 1, o);
      const double mu_p = MaxGeneralisedEigenvalue(0.5 * (P * A + A.transpose() * P), P);
      EXPECT_NEAR(l.value, mu_p, 1e-9 * (1.0 + std::fabs(mu_p))) << "n " << n << " trial " << trial;
      EXPECT_EQ(l.norm, "P");
      EXPECT_EQ(l.metric, P);
      const LipschitzConstant L = EstimateLipschitz(LinearField(A), ball, 8, 1, o);
      const double norm_p = std::sqrt(MaxGeneralisedEigenvalue(A.transpose() * P * A, P));
      EXPECT_NEAR(L.value, norm_p, 1e-9 * norm_p) << "n " << n << " trial " << trial;
      EXPECT_EQ(L.norm, "P");
      EXPECT_NE(L.BriefReport().find(", P,"), std::string::npos) << L.BriefReport();
      // Without the metric the Euclidean constants, unchanged.
      const OneSidedLipschitzConstant l2 = EstimateOneSidedLipschitz(LinearField(A), ball, 8, 1);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> sym(0.5 * (A + A.transpose()));
      EXPECT_NEAR(l2.value, sym.eigenvalues().maxCoeff(), 1e-12 * (1.0 + l2.value));
      EXPECT_EQ(l2.norm, "euclidean");
      EXPECT_EQ(l2.metric.size(), 0);
    }
  }
  // The non-normal example: mu_2 = 4 > 0, mu_P = -1 / (2 lambda_max(P)) < 0.
  const Eigen::MatrixXd A = NonNormalA();
  const Eigen::MatrixXd P = Lyapunov(A, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_LT((A.transpose() * P + P * A + Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-12);
  const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues()(1);
  const Region ball = Region::Ball(Eigen::Vector2d(0.3, -0.2), 0.5);
  LipschitzOptions o;
  o.metric = P;
  EXPECT_NEAR(EstimateOneSidedLipschitz(LinearField(A), ball, 16, 2).value, 4.0, 1e-12);
  const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(LinearField(A), ball, 16, 2, o);
  EXPECT_NEAR(l.value, -0.5 / lambda_max, 1e-12);
  EXPECT_LT(l.value, 0.0);
}

// xdot = A x + u with the non-normal A; the law u = 0, so the closed loop is
// x' = A x.
struct NonNormalPlant {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    xdot[0] = -x[0] + 10.0 * x[1] + u[0];
    xdot[1] = -x[1] + u[1];
  }
};
struct ZeroLaw {
  template <typename T>
  void operator()(const T* x, T* u) const {
    u[0] = 0.0 * x[0];
    u[1] = 0.0 * x[1];
  }
};

// The set-up shared by the closed-loop tests: P from A'P + PA = -I, its
// extreme eigenvalues, and the rates mu_2(A) = 4 and mu_P(A).
struct Loop {
  Eigen::MatrixXd P = Lyapunov(NonNormalA(), Eigen::MatrixXd::Identity(2, 2));
  Eigen::Vector2d lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues();
  double rate_p = -0.5 / lambda(1);
  double rate_2 = 4.0;
};

RobustCoverMpcOptions Options(double eps, double delta, double rate) {
  RobustCoverMpcOptions o;
  o.delta = delta;
  o.eps = eps;
  o.lipschitz = 10.1;  // >= |A|_2 = 10.0995; only the rate enters R
  o.tube_rate = rate;
  o.cover = RobustCoverMpcOptions::CoverKind::kOptimized;
  o.lattice = "A2*";
  o.threads = 1;
  return o;
}

// g = c w / |w|_P, w = e + r v: e = x - xhat with the exact nominal xhat(s)
// = e^{-s} (I + s N) xhat(0) of the applied plan (oracle list above), v the
// top unit eigenvector of P and r = 1e-6. So |g|_P = c, g points along e
// once |e| >> r, and along v from an exact start, where e then stays close
// to v and the bound of the first horizon, R1 = c (1 - e^{l_P delta}) /
// |l_P|, is attained to first order. Without the r v term g would jump
// with the direction of e at e = 0, so the integrator would follow its own
// stage errors there. The tests take c = 0.99 mu: at exactly mu the
// simulated plant's own integration error (Dormand-Prince, not in the
// controller's tolerance, docs/mpc.md) would decide the attained first
// horizon.
Perturbation OutwardInMetric(const RobustCoverMpc& mpc, const Eigen::MatrixXd& P, double c) {
  Perturbation g;
  g.name = "outward in P";
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(P);
  g.bound = c / std::sqrt(eig.eigenvalues()(0));  // the Euclidean bound of |g|
  const Eigen::VectorXd seed_direction = 1e-6 * eig.eigenvectors().col(1);
  g.g = [&mpc, P, c, seed_direction](double t, const Eigen::VectorXd& x, const Eigen::VectorXd&) {
    const double s = t - mpc.horizon_start();
    Eigen::Matrix2d flow;
    flow << 1.0, 10.0 * s, 0.0, 1.0;
    const Eigen::VectorXd w = x - std::exp(-s) * flow * mpc.current_plan().start + seed_direction;
    return Eigen::VectorXd(c * w / PNorm(P, w));
  };
  return g;
}

// The closed loop of the tests: the outward disturbance of P-norm
// factor * mu (OutwardInMetric; 0.99 keeps it within the tube's premise),
// one monitored point per horizon, no cover logs.
ClosedLoopResult RunOutward(RobustCoverMpc& mpc, const Eigen::MatrixXd& P, double mu,
                            const Eigen::Vector2d& x0, int horizons, double factor = 0.99) {
  ClosedLoopOptions lo;
  lo.horizons = horizons;
  lo.log_covers = false;
  lo.monitor_points_per_horizon = 1;
  return RunClosedLoop(mpc, OutwardInMetric(mpc, P, factor * mu), x0, lo);
}

TEST(MetricTube, TheMetricRateFitsTheMouthInOneCentreAndATooSmallRateIsCaught) {
  // l_P eps + mu = -0.0194 * 0.05 + 0.0005 < 0: the tube in |.|_P shrinks
  // and every mouth is its own centre, while the Euclidean rate mu_2 = 4
  // gives R* / eps = 1.49 and several centres.
  const Loop loop;
  const double mu = 0.0005, eps = 0.05, delta = 0.1;
  ASSERT_LT(loop.rate_p * eps + mu, 0.0);
  const System sys = MakeFixedAutoDiffSystem<2, 2>("non-normal", NonNormalPlant{}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<2, 2>(ZeroLaw{}), 0.01);
  const Eigen::Vector2d x0(0.8, -0.4);
  {
    RobustCoverMpc euclidean(policy, Options(eps, delta, loop.rate_2));
    euclidean.Reset(x0);
    euclidean.Boundary(euclidean.predicted());
    EXPECT_GT(euclidean.next_cover().count(), 1);
  }
  RobustCoverMpcOptions o = Options(eps, delta, loop.rate_p);
  o.metric = loop.P;
  RobustCoverMpc mpc(policy, o);
  EXPECT_LE(mpc.steady_bound(), eps);
  const ClosedLoopResult r = RunOutward(mpc, loop.P, mu, x0, 300);
  EXPECT_EQ(r.violations, 0);
  EXPECT_EQ(r.in_horizon_exceedance_count, 0);
  EXPECT_GE(r.in_horizon_checks, 300);
  ASSERT_EQ(r.boundaries.size(), 300u);
  double worst = 0.0;
  for (const BoundaryRecord& b : r.boundaries) {
    EXPECT_EQ(b.n_centers, 1) << b.k;
    // The deviation in |.|_P, from the record's own states.
    EXPECT_NEAR(b.deviation, PNorm(loop.P, b.measured - b.predicted), 1e-15 + 1e-12 * b.deviation);
    worst = std::max(worst, b.deviation / b.tube_radius);
  }
  // The disturbance is felt: the deviation is far from 0.
  EXPECT_GT(worst, 0.5);
  // Within the premise in the tube's norm, |g|_P = 0.99 mu exactly, while
  // its Euclidean norm is another number.
  EXPECT_FALSE(r.tube_mu_exceeded);
  EXPECT_NEAR(r.max_perturbation_tube_norm, 0.99 * mu, 1e-12 * mu);
  EXPECT_GT(std::abs(r.max_perturbation - r.max_perturbation_tube_norm), 1e-3 * mu);
  EXPECT_EQ(r.metric, "P");
  // The loop's tubes checked for feasibility in its own metric and rate: the
  // tube shrinks, so its largest P-radius is eps, in the Euclidean ball of
  // radius eps / sqrt(lambda_min(P)) (TubeFeasibilityOptions::metric).
  const SphereWorld room(Eigen::Vector2d::Zero(), 10.0, {});
  const ClosedLoopFeasibility f =
      CheckClosedLoopFeasibility(r, room, delta, eps, eps, mu, loop.rate_2);
  EXPECT_TRUE(f.feasible()) << f.BriefReport();
  EXPECT_NEAR(f.tube.max_radius, eps / std::sqrt(loop.lambda(0)), 1e-12);
  const nlohmann::json j = nlohmann::json::parse(ClosedLoopJson(r, false));
  EXPECT_EQ(j["metric"].get<std::string>(), "P");
  ASSERT_EQ(j["metric_matrix"].size(), 2u);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(j["metric_matrix"][i][k].get<double>(), loop.P(i, k));

  // A rate below every contraction rate the field has along any direction,
  // -1 / (2 lambda_min(P)) = -1.98: the deviation outruns R in every horizon.
  RobustCoverMpcOptions bad = o;
  bad.tube_rate = -3.0;
  ASSERT_LT(*bad.tube_rate, -0.5 / loop.lambda(0));
  RobustCoverMpc caught(policy, bad);
  const ClosedLoopResult c = RunOutward(caught, loop.P, mu, x0, 20);
  EXPECT_EQ(c.violations, 20);
  EXPECT_GT(c.in_horizon_exceedance_count, 0);
  EXPECT_FALSE(c.tube_mu_exceeded);  // the rate was wrong, not mu

  // A disturbance of P-norm 1.2 mu breaks the premise, and the result says
  // so in the tube's norm (Simulate's metric is the controller's).
  RobustCoverMpc over(policy, o);
  const ClosedLoopResult e = RunOutward(over, loop.P, mu, x0, 5, 1.2);
  EXPECT_TRUE(e.tube_mu_exceeded);
  EXPECT_NEAR(e.max_perturbation_tube_norm, 1.2 * mu, 1e-12 * mu);
  const nlohmann::json je = nlohmann::json::parse(ClosedLoopJson(e, false));
  EXPECT_TRUE(je["tube_mu_exceeded"].get<bool>());
}

TEST(MetricTube, FewerCentresInTheMetricAndItsEllipsoidCoverIsCertified) {
  // l_P eps + mu > 0: R* / eps = 1.038 in the metric against 1.541 with the
  // Euclidean rate.
  const Loop loop;
  const double mu = 0.02, eps = 0.05, delta = 0.1;
  const System sys = MakeFixedAutoDiffSystem<2, 2>("non-normal", NonNormalPlant{}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<2, 2>(ZeroLaw{}), 0.01);
  const Eigen::Vector2d x0(0.8, -0.4);
  RobustCoverMpcOptions o = Options(eps, delta, loop.rate_p);
  o.metric = loop.P;
  RobustCoverMpc mpc(policy, o);
  const ClosedLoopResult r = RunOutward(mpc, loop.P, mu, x0, 100);
  EXPECT_EQ(r.violations, 0);
  EXPECT_EQ(r.in_horizon_exceedance_count, 0);
  const int n_metric = r.boundaries.back().n_centers;
  RobustCoverMpc euclidean(policy, Options(eps, delta, loop.rate_2));
  euclidean.Reset(x0);
  euclidean.Boundary(euclidean.predicted());
  const int n_euclidean = euclidean.next_cover().count();
  EXPECT_GT(n_metric, 1);
  EXPECT_LT(n_metric, n_euclidean);

  // The exposed cover of the steady mouth: an ellipsoid cover in P.
  const BallCover& cover = mpc.next_cover();
  ASSERT_EQ(cover.count(), n_metric);
  EXPECT_EQ(cover.ball.P, loop.P);
  EXPECT_EQ(cover.eps, eps);
  EXPECT_GE(cover.ball.radius, mpc.tube_radius());
  EXPECT_EQ(mpc.tube_radius(), mpc.steady_bound());
  EXPECT_TRUE(cover.certificate.covered);
  const Certificate exact = VerifyCover(cover);
  EXPECT_EQ(exact.kind, CertificateKind::kExact);
  EXPECT_TRUE(exact.covered) << BriefReport(exact, eps);
  EXPECT_LE(exact.max_gap, eps * (1 + kCoverTolerance));
  // The same with the refined cover of kBest (FewerBalls, exact-certified
  // in 2-D), mapped to P.
  {
    RobustCoverMpcOptions best = o;
    best.cover = RobustCoverMpcOptions::CoverKind::kBest;
    RobustCoverMpc refined(policy, best);
    refined.Reset(x0);
    refined.Boundary(refined.predicted());
    const BallCover& rc = refined.next_cover();
    const Certificate rcert = VerifyCover(rc);
    EXPECT_EQ(rcert.kind, CertificateKind::kExact);
    EXPECT_TRUE(rcert.covered) << BriefReport(rcert, eps);
    EXPECT_LE(rc.count(), n_metric);
  }
  // N is that of the Euclidean ball of the same R / eps: the controller
  // without the metric at the same rate.
  RobustCoverMpc same_ratio(policy, Options(eps, delta, loop.rate_p));
  same_ratio.Reset(x0);
  same_ratio.Boundary(same_ratio.predicted());
  EXPECT_EQ(same_ratio.next_cover().count(), n_metric);
  // Brute force: points of the ellipsoid {|x - p|_P <= R} are within eps in
  // |.|_P of a centre, and no centre is farther than R + eps from p.
  const Eigen::MatrixXd U = Eigen::LLT<Eigen::MatrixXd>(loop.P).matrixU();
  std::mt19937_64 rng(5);
  const double R = mpc.tube_radius();
  double worst_gap = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::VectorXd y = internal::UniformInUnitBall(2, rng);
    const Eigen::VectorXd x = cover.ball.center + U.triangularView<Eigen::Upper>().solve(R * y);
    ASSERT_LE(PNorm(loop.P, x - cover.ball.center), R * (1 + 1e-12));
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < cover.count(); ++k)
      nearest = std::min(nearest, PNorm(loop.P, x - cover.centers.col(k)));
    worst_gap = std::max(worst_gap, nearest);
  }
  EXPECT_LE(worst_gap, eps);
  for (int k = 0; k < cover.count(); ++k)
    EXPECT_LE(PNorm(loop.P, cover.centers.col(k) - cover.ball.center), R + eps);
  // The chosen centre at every boundary is the P-nearest by a scan.
  for (const BoundaryRecord& b : r.boundaries) {
    if (b.n_centers < 2) continue;
    ASSERT_GE(b.chosen, 0);
    EXPECT_NEAR(b.chosen_distance, PNorm(loop.P, b.measured - b.chosen_center),
                1e-12 * (1 + b.chosen_distance));
    EXPECT_LE(b.chosen_distance, eps + b.tolerance);
  }
  // One boundary with a scan over the current cover: a measured state in the
  // mouth, away from the centre.
  const Eigen::VectorXd p = mpc.predicted();
  const Eigen::VectorXd measured =
      p + U.triangularView<Eigen::Upper>().solve(Eigen::Vector2d(0.6 * R, -0.5 * R));
  const BallCover before = mpc.next_cover();
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < before.count(); ++k) {
    const double d = PNorm(loop.P, measured - before.centers.col(k));
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  const BoundaryRecord& b = mpc.Boundary(measured);
  EXPECT_FALSE(b.violation);
  EXPECT_EQ(b.chosen, best);
  EXPECT_NEAR(b.chosen_distance, best_distance, 1e-12);
}

TEST(MetricTube, BadMetricsAreRefusedNamingMetric) {
  const System sys = MakeFixedAutoDiffSystem<2, 2>("non-normal", NonNormalPlant{}, 0.01);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<2, 2>(ZeroLaw{}), 0.01);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    Eigen::MatrixXd metric;
    const char* message;
    bool estimator_refuses;  // LipschitzOptions::IsValid is false (not the size, conditioning)
  };
  const Case cases[] = {
      {Eigen::MatrixXd::Identity(2, 3), "metric = .*2x3.*square", true},
      {Eigen::MatrixXd::Identity(3, 3), "metric is 3x3, but the system's state has dimension 2",
       false},
      {(Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.0, nan).finished(), "metric = .*finite", true},
      {(Eigen::MatrixXd(2, 2) << 2.0, 0.5, 0.4, 1.0).finished(), "metric = .*symmetric", true},
      {(Eigen::MatrixXd(2, 2) << 1.0, 2.0, 2.0, 1.0).finished(), "metric = .*positive definite",
       true},
      {(Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.0, 0.0).finished(), "metric = .*positive definite",
       true},
      {(Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.0, 1e-14).finished(), "metric = .*ill-conditioned",
       false},
  };
  for (const Case& c : cases) {
    RobustCoverMpcOptions o = Options(0.05, 0.1, 1.0);
    o.metric = c.metric;
    try {
      RobustCoverMpc mpc(policy, o);
      ADD_FAILURE() << "accepted " << c.message;
    } catch (const InvalidArgumentError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(c.message))) << e.what();
    }
    if (c.estimator_refuses) {
      LipschitzOptions lo;
      lo.metric = c.metric;
      std::string why;
      EXPECT_FALSE(lo.IsValid(&why));
      EXPECT_NE(why.find("metric = "), std::string::npos) << why;
      EXPECT_THROW(EstimateOneSidedLipschitz(LinearField(NonNormalA()),
                                             Region::Ball(Eigen::Vector2d::Zero(), 1.0), 4, 1, lo),
                   InvalidArgumentError);
    }
  }
  // A symmetric part within the tolerance is accepted.
  RobustCoverMpcOptions o = Options(0.05, 0.1, 1.0);
  o.metric = (Eigen::MatrixXd(2, 2) << 2.0, 0.5, 0.5 + 1e-15, 1.0).finished();
  EXPECT_NO_THROW(RobustCoverMpc(policy, o));
  // The estimators check the size against the region.
  LipschitzOptions lo;
  lo.metric = Eigen::MatrixXd::Identity(3, 3);
  try {
    EstimateLipschitz(LinearField(NonNormalA()), Region::Ball(Eigen::Vector2d::Zero(), 1.0), 4, 1,
                      lo);
    ADD_FAILURE() << "a 3x3 metric accepted in 2-D";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("options.metric is 3x3"), std::string::npos) << e.what();
  }
}

}  // namespace metric_tube_test
}  // namespace spherecover::mpc
