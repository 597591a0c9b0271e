// Copyright 2026 The spherecover Authors.
// The robust cover MPC in closed loop: the boundary deviation never exceeds
// the constant bound of (8) for admissible perturbations, a violated bound
// |g| > mu is reported and recovered from, Theorem 1 is nearly tight for an
// unstable linear system (so the check can fail), and the result does not
// depend on the number of threads.
#include "spherecover/mpc/robust_cover_mpc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "mpc/test_maps.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace robust_cover_mpc_test {

using Linear = test_maps::ScalarLinear<3>;  // xdot = a x + u
using Gain = test_maps::ScalarGain<3>;      // u = -k x

struct Zero {
  template <typename T>
  void operator()(const T*, T* u) const {
    for (int i = 0; i < 3; ++i) u[i] = T(0.0);
  }
};

RobustCoverMpcOptions Options(double L, double eps, double delta) {
  RobustCoverMpcOptions o;
  o.delta = delta;
  o.eps = eps;
  o.lipschitz = L;
  o.cover = RobustCoverMpcOptions::CoverKind::kOptimized;
  o.threads = 2;
  return o;
}

// Closed loop xdot = (a - k) x: its Lipschitz constant is |a - k| exactly.
TEST(RobustCoverMpc, DeviationStaysWithinTheBoundForAdmissiblePerturbations) {
  const double mu = 0.2;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.5}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{2.0}), 0.01);
  const double L = 1.5;
  RobustCoverMpc mpc(policy, Options(L, 0.05, 0.2));
  int total_boundaries = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
    const Perturbation g = RandomAdmissiblePerturbation(3, mu, 1.0, seed, 2);
    ClosedLoopOptions lo;
    lo.horizons = 15;
    const ClosedLoopResult r = RunClosedLoop(mpc, g, Eigen::Vector3d(1.0, -0.5, 0.25), lo);
    EXPECT_EQ(r.violations, 0) << seed;
    EXPECT_FALSE(r.perturbation_bound_exceeded);
    EXPECT_LE(r.max_boundary_deviation, r.steady_bound) << seed;
    for (const BoundaryRecord& b : r.boundaries) {
      ++total_boundaries;
      ASSERT_GE(b.chosen, 0);
      EXPECT_LE(b.chosen_distance, 0.05 * (1 + 1e-12));
      EXPECT_LE(b.deviation, b.tube_radius);
      if (b.k == 1) {
        // R1 = 0.0467 <= eps: the first mouth is its own cover.
        EXPECT_EQ(b.n_centers, 1);
        continue;
      }
      EXPECT_EQ(b.n_centers, mpc.next_cover().count());
      EXPECT_GT(b.n_centers, 1);
      EXPECT_TRUE(b.decoded) << "a lattice cover is looked up by decoding";
    }
    // The first mouth comes from eps0 = 0, the later ones from eps.
    EXPECT_NEAR(r.boundaries[0].tube_radius, TubeRadius(0.0, mu, L, 0.2), 1e-15);
    EXPECT_NEAR(r.boundaries[1].tube_radius, SteadyStateBound(0.05, mu, L, 0.2), 1e-15);
    // Covers are computed in Reset, then reused by translation.
    EXPECT_EQ(r.boundaries.back().cover_seconds, 0.0);
  }
  EXPECT_EQ(total_boundaries, 90);
}

TEST(RobustCoverMpc, AViolatedBoundIsReportedAndRecoveredFrom) {
  // The controller is told mu = 0.05 but the true g has norm 0.3.
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.0}, 0.05);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{1.0}), 0.01);
  RobustCoverMpc mpc(policy, Options(1.0, 0.02, 0.2));
  Perturbation g;
  g.name = "constant push";
  g.bound = 0.05;
  g.g = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    return Eigen::Vector3d(0.3, 0.0, 0.0);
  };
  ClosedLoopOptions lo;
  lo.horizons = 5;
  const ClosedLoopResult r = RunClosedLoop(mpc, g, Eigen::Vector3d(0.5, 0.5, 0.5), lo);
  EXPECT_TRUE(r.perturbation_bound_exceeded);
  EXPECT_EQ(r.violations, 5);
  ASSERT_EQ(r.boundaries.size(), 5u);
  for (const BoundaryRecord& b : r.boundaries) {
    EXPECT_TRUE(b.violation);
    EXPECT_EQ(b.chosen, -1);
    EXPECT_GT(b.deviation, b.tube_radius);
  }
  // After a violation the controller re-plans from the measured state, so
  // the next prediction starts there: the next mouth comes from eps0 = 0.
  EXPECT_NEAR(r.boundaries[1].tube_radius, TubeRadius(0.0, 0.05, 1.0, 0.2), 1e-15);
}

TEST(RobustCoverMpc, TheoremOneIsNearlyTightForAnUnstableSystem) {
  // xdot = x + u with u = 0 and g = c e1 pushing away: the deviation from
  // the nominal after one horizon is c (e^{delta} - 1) exactly, which is
  // R1 = mu (e^{L delta} - 1) / L for c = mu, eps0 = 0 and L = 1. A smaller L
  // is exceeded.
  const double mu = 0.1;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("unstable", Linear{1.0}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Zero{}), 0.001);
  Perturbation g;
  g.name = "worst case";
  g.bound = mu;
  // 0.999 mu: at exactly mu the deviation equals R and rounding decides.
  g.g = [mu](double, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    return Eigen::Vector3d(0.999 * mu, 0.0, 0.0);
  };
  ClosedLoopOptions lo;
  lo.horizons = 1;
  {
    RobustCoverMpc mpc(policy, Options(1.0, 0.01, 0.3));
    const ClosedLoopResult r = RunClosedLoop(mpc, g, Eigen::Vector3d(0.2, 0.0, 0.0), lo);
    EXPECT_EQ(r.violations, 0);
    EXPECT_NEAR(r.boundaries[0].deviation, 0.999 * mu * std::expm1(0.3), 1e-8);
    EXPECT_GT(r.boundaries[0].deviation / r.boundaries[0].tube_radius, 0.998);
  }
  {
    RobustCoverMpc mpc(policy, Options(0.8, 0.01, 0.3));  // L too small
    const ClosedLoopResult r = RunClosedLoop(mpc, g, Eigen::Vector3d(0.2, 0.0, 0.0), lo);
    EXPECT_EQ(r.violations, 1);
  }
}

TEST(RobustCoverMpc, ResultsDoNotDependOnTheThreadCount) {
  const double mu = 0.2;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.5}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{2.0}), 0.01);
  const Perturbation g = RandomAdmissiblePerturbation(3, mu, 1.0, 11, 2);
  ClosedLoopOptions lo;
  lo.horizons = 8;
  ClosedLoopResult r[2];
  for (int t = 1; t <= 2; ++t) {
    RobustCoverMpcOptions o = Options(1.5, 0.05, 0.2);
    o.threads = t;
    RobustCoverMpc mpc(policy, o);
    r[t - 1] = RunClosedLoop(mpc, g, Eigen::Vector3d(1.0, -0.5, 0.25), lo);
  }
  ASSERT_EQ(r[0].boundaries.size(), r[1].boundaries.size());
  for (std::size_t k = 0; k < r[0].boundaries.size(); ++k) {
    EXPECT_EQ(r[0].boundaries[k].chosen, r[1].boundaries[k].chosen);
    EXPECT_EQ(r[0].boundaries[k].measured, r[1].boundaries[k].measured);
  }
}

TEST(RobustCoverMpc, RejectsBadOptions) {
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.5}, 0.1);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{2.0}), 0.01);
  auto make = [&](auto edit) {
    RobustCoverMpcOptions o = Options(1.0, 0.05, 0.2);
    edit(o);
    RobustCoverMpc mpc(policy, o);
  };
  EXPECT_THROW(make([](RobustCoverMpcOptions& o) { o.eps = 0; }), InvalidArgumentError);
  EXPECT_THROW(make([](RobustCoverMpcOptions& o) { o.eps = std::nan(""); }), InvalidArgumentError);
  EXPECT_THROW(make([](RobustCoverMpcOptions& o) { o.delta = -1; }), InvalidArgumentError);
  EXPECT_THROW(make([](RobustCoverMpcOptions& o) { o.lipschitz = -1; }), InvalidArgumentError);
  EXPECT_THROW(make([](RobustCoverMpcOptions& o) { o.horizon = 0.1; }), InvalidArgumentError);
  EXPECT_THROW(make([](RobustCoverMpcOptions& o) { o.lipschitz_kind = "certified"; }),
               InvalidArgumentError);
  RobustCoverMpc mpc(policy, Options(1.0, 0.05, 0.2));
  EXPECT_THROW(mpc.Boundary(Eigen::Vector3d::Zero()), InvalidArgumentError);
  EXPECT_THROW(mpc.Reset(Eigen::Vector2d::Zero()), InvalidArgumentError);
}

// eps has no default (the user's measurement bound): the defaults name it,
// and with it set they are valid.
TEST(RobustCoverMpcOptions, DefaultsNeedOnlyEpsAndABadFieldIsNamed) {
  std::string why;
  EXPECT_FALSE(RobustCoverMpcOptions{}.IsValid(&why));
  EXPECT_EQ(why, "eps = 0 (must be finite and > 0)");
  RobustCoverMpcOptions o;
  o.eps = 0.01;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.eps = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "eps = -1 (must be finite and > 0)");
  try {
    o.Validate();
    ADD_FAILURE() << "Validate accepted eps = -1";
  } catch (const InvalidArgumentError& e) {
    EXPECT_EQ(std::string(e.what()), "robust cover MPC: " + why);
  }
  o = RobustCoverMpcOptions{};
  o.eps = 0.01;
  o.lipschitz_kind = "guessed";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("lipschitz_kind = 'guessed'"), std::string::npos) << why;
}

TEST(ClosedLoopOptions, DefaultsAreValidAndABadFieldIsNamed) {
  std::string why;
  EXPECT_TRUE(ClosedLoopOptions{}.IsValid(&why)) << why;
  ClosedLoopOptions o;
  o.horizons = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "horizons = 0 (must be >= 1)");
  o = ClosedLoopOptions{};
  o.monitor_points_per_horizon = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("monitor_points_per_horizon = -1"), std::string::npos) << why;
  o = ClosedLoopOptions{};
  o.simulation.rel_tol = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("simulation: "), std::string::npos) << why;
}

}  // namespace robust_cover_mpc_test
}  // namespace spherecover::mpc
