// Copyright 2026 The spherecover Authors.
// The robust cover MPC with a one-sided tube rate
// (RobustCoverMpcOptions::tube_rate): the closed loop xdot = (a - k) x with
// a - k < 0 has L = |a - k| and one-sided constant l = a - k < 0 exactly.
// With the rate l the mouths are smaller (fewer centres), the bound still
// holds under admissible perturbations, it is nearly attained by an outward
// adversary, and a rate below the true l is caught. Without tube_rate the
// controller is the paper's (rate L).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "mpc/test_maps.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace one_sided_mpc_test {

using Linear = test_maps::ScalarLinear<3>;  // xdot = a x + u
using Gain = test_maps::ScalarGain<3>;      // u = -k x

RobustCoverMpcOptions Options(double L, double eps, double delta) {
  RobustCoverMpcOptions o;
  o.delta = delta;
  o.eps = eps;
  o.lipschitz = L;
  o.cover = RobustCoverMpcOptions::CoverKind::kOptimized;
  o.threads = 2;
  return o;
}

TEST(OneSidedMpc, DefaultRateIsLAndTheOneSidedRateShrinksTheMouth) {
  const double mu = 0.2, eps = 0.05, delta = 0.2;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.5}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{2.0}), 0.01);
  const double L = 1.5, l = -1.5;  // closed loop -1.5 I
  RobustCoverMpc paper(policy, Options(L, eps, delta));
  EXPECT_FALSE(paper.options().tube_rate.has_value());
  EXPECT_EQ(paper.options().TubeRate(), L);
  EXPECT_EQ(paper.steady_bound(), SteadyStateBound(eps, mu, L, delta));
  EXPECT_EQ(paper.first_bound(), TubeRadius(0.0, mu, L, delta));

  RobustCoverMpcOptions o = Options(L, eps, delta);
  o.tube_rate = l;
  RobustCoverMpc one_sided(policy, o);
  EXPECT_EQ(one_sided.steady_bound(), SteadyStateBound(eps, mu, l, delta));
  EXPECT_LT(one_sided.steady_bound(), 0.65 * paper.steady_bound());

  int n_paper = 0, n_one_sided = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Perturbation g = RandomAdmissiblePerturbation(3, mu, 1.0, seed, 2);
    ClosedLoopOptions lo;
    lo.horizons = 8;
    const ClosedLoopResult a = RunClosedLoop(paper, g, Eigen::Vector3d(1.0, -0.5, 0.25), lo);
    const ClosedLoopResult b = RunClosedLoop(one_sided, g, Eigen::Vector3d(1.0, -0.5, 0.25), lo);
    EXPECT_EQ(a.violations, 0) << seed;
    EXPECT_EQ(b.violations, 0) << seed;
    for (const BoundaryRecord& r : b.boundaries) {
      EXPECT_LE(r.deviation, r.tube_radius) << "seed " << seed << " k " << r.k;
      if (r.k >= 2) {
        EXPECT_EQ(r.tube_radius, one_sided.steady_bound());
      }
    }
    EXPECT_EQ(b.boundaries[0].tube_radius, TubeRadius(0.0, mu, l, delta));
    // The result reports the bounds at the rate the tube used.
    EXPECT_EQ(b.first_bound, TubeRadius(0.0, mu, l, delta));
    EXPECT_EQ(b.steady_bound, one_sided.steady_bound());
    EXPECT_EQ(a.first_bound, TubeRadius(0.0, mu, L, delta));
    n_paper = a.boundaries.back().n_centers;
    n_one_sided = b.boundaries.back().n_centers;
  }
  std::printf("R*/eps: rate L %.4f -> %d centres, rate l %.4f -> %d centres\n",
              paper.steady_bound() / eps, n_paper, one_sided.steady_bound() / eps, n_one_sided);
  EXPECT_LT(n_one_sided, n_paper);
}

TEST(OneSidedMpc, ContractingEnoughNeedsOneCentre) {
  // l eps + mu = -1.5 * 0.05 + 0.05 < 0: the tube shrinks, R* < eps, and
  // the mouth is covered by its own centre at every boundary.
  const double mu = 0.05, eps = 0.05, delta = 0.2;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.5}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{2.0}), 0.01);
  RobustCoverMpcOptions o = Options(1.5, eps, delta);
  o.tube_rate = -1.5;
  RobustCoverMpc mpc(policy, o);
  EXPECT_LT(mpc.steady_bound(), eps);
  const Perturbation g = RandomAdmissiblePerturbation(3, mu, 1.0, 7, 2);
  ClosedLoopOptions lo;
  lo.horizons = 6;
  const ClosedLoopResult r = RunClosedLoop(mpc, g, Eigen::Vector3d(1.0, -0.5, 0.25), lo);
  EXPECT_EQ(r.violations, 0);
  for (const BoundaryRecord& b : r.boundaries) {
    EXPECT_EQ(b.n_centers, 1);
    EXPECT_LE(b.deviation, b.tube_radius);
  }
}

// g = c (x - xhat)/|x - xhat| with xhat the applied plan (e_1 while the two
// coincide): the deviation obeys |e|' = l |e| + c exactly, so from an exact
// start the first boundary sees c (1 - e^{l delta}) / |l|, which is R1 for
// c = mu. 0.99 mu: at exactly mu the deviation equals R and rounding decides.
Perturbation Outward(const RobustCoverMpc& mpc, double c) {
  Perturbation g;
  g.name = "outward";
  g.bound = c;
  g.g = [&mpc, c](double t, const Eigen::VectorXd& x, const Eigen::VectorXd&) {
    const Eigen::VectorXd e = x - mpc.current_plan().StateAt(t - mpc.horizon_start());
    const double norm = e.norm();
    if (norm < 1e-14) return Eigen::VectorXd(Eigen::Vector3d(c, 0.0, 0.0));
    return Eigen::VectorXd(c * e / norm);
  };
  return g;
}

TEST(OneSidedMpc, TheOneSidedBoundIsNearlyTightAndATooSmallRateIsCaught) {
  const double mu = 0.1, eps = 0.01, delta = 0.3;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.0}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{1.0}), 0.001);  // l = -1
  ClosedLoopOptions lo;
  lo.horizons = 1;
  {
    RobustCoverMpcOptions o = Options(1.0, eps, delta);
    o.tube_rate = -1.0;
    RobustCoverMpc mpc(policy, o);
    const ClosedLoopResult r =
        RunClosedLoop(mpc, Outward(mpc, 0.99 * mu), Eigen::Vector3d(0.2, 0, 0), lo);
    EXPECT_EQ(r.violations, 0);
    const double exact = 0.99 * mu * -std::expm1(-delta);
    EXPECT_NEAR(r.boundaries[0].deviation, exact, 1e-7);
    EXPECT_GT(r.boundaries[0].deviation / r.boundaries[0].tube_radius, 0.985);
    // The rate L would have allowed 1.35 times as much.
    EXPECT_GT(TubeRadius(0.0, mu, 1.0, delta) / r.boundaries[0].tube_radius, 1.3);
  }
  {
    RobustCoverMpcOptions o = Options(1.0, eps, delta);
    o.tube_rate = -1.2;  // below the true one-sided constant -1
    RobustCoverMpc mpc(policy, o);
    const ClosedLoopResult r =
        RunClosedLoop(mpc, Outward(mpc, 0.99 * mu), Eigen::Vector3d(0.2, 0, 0), lo);
    EXPECT_EQ(r.violations, 1);
  }
}

TEST(OneSidedMpc, RejectsANonFiniteRate) {
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear{0.5}, 0.1);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain{2.0}), 0.01);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    RobustCoverMpcOptions o = Options(1.5, 0.05, 0.2);
    o.tube_rate = bad;
    try {
      RobustCoverMpc mpc(policy, o);
      ADD_FAILURE() << "no exception for tube_rate = " << bad;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("tube_rate = "), std::string::npos) << e.what();
    }
  }
  RobustCoverMpcOptions o = Options(1.5, 0.05, 0.2);
  o.tube_rate = -3.0;
  EXPECT_NO_THROW(o.Validate());
  o.lipschitz = -1.0;  // L itself stays >= 0
  EXPECT_THROW(o.Validate(), InvalidArgumentError);
}

}  // namespace one_sided_mpc_test
}  // namespace spherecover::mpc
