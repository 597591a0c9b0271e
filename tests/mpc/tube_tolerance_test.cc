// Copyright 2026 The spherecover Authors.
// The boundary test of the robust cover MPC on tight tubes: the predicted
// mouth centre is the plan integrated to exactly delta (IntegratePlan,
// policy.h), its integration error is bounded and enters the test
// (BoundaryRecord::tolerance), so a tube whose bound is attained raises no
// false alarm, while a real exceedance, even one of 1e-4 of the tube, is
// still flagged (docs/theory.md, "5a. The integration error in the boundary
// test").
//
// Oracles, all closed forms written out here:
//  - the nominal closed loop x' = l x (l = 0.5; the plant x' = u under the
//    law u = l x, in R^4) from c: xhat(t) = c e^{l t};
//  - the true plant under the outward disturbance g = c_g e / |e|, e = x -
//    xhat (c_g = mu attains Theorem 1): e keeps its direction and |e|' =
//    l |e| + c_g, so |e(delta)| = |e(0)| e^{l delta} + c_g (e^{l delta} - 1)
//    / l exactly (docs/theory.md, 1a: the bound is attained for a
//    symmetric A). The true state is this formula, not an integration;
//  - an open-loop plan of held inputs on x' = u: a piecewise linear state.
// Parameters from issue 24: n = 4, mu = 0.05, delta = 0.2, eps = 0.02,
// eps0 = 0, plan steps 0.05 and 0.02; and a horizon of 0.5 with step 0.03,
// which does not divide delta.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace tube_tolerance_test {

constexpr int kDim = 4;
constexpr double kRate = 0.5;  // l = L of the closed loop x' = 0.5 x
constexpr double kMu = 0.05;
constexpr double kDelta = 0.2;
constexpr double kEps = 0.02;

struct Integrator {
  template <typename T>
  void operator()(const T* /*x*/, const T* u, T* xdot) const {
    for (int i = 0; i < kDim; ++i) xdot[i] = u[i];
  }
};

struct HalfGain {
  template <typename T>
  void operator()(const T* x, T* u) const {
    for (int i = 0; i < kDim; ++i) u[i] = kRate * x[i];
  }
};

System Plant() { return MakeFixedAutoDiffSystem<kDim, kDim>("x' = u", Integrator{}, kMu); }

FeedbackPolicy Policy(double step) {
  return FeedbackPolicy(Plant(), MakeFixedAutoDiffMap<kDim, kDim>(HalfGain{}), step, "u = 0.5 x");
}

RobustCoverMpcOptions Options(double lipschitz, double horizon) {
  RobustCoverMpcOptions o;
  o.delta = kDelta;
  o.horizon = horizon;
  o.eps = kEps;
  o.eps0 = 0.0;
  o.lipschitz = lipschitz;
  // The centred lattice cover needs no offset search, which keeps each test
  // short; the boundary test does not depend on the cover kind.
  o.cover = RobustCoverMpcOptions::CoverKind::kCentered;
  o.threads = 1;
  return o;
}

// Deterministic starts of various directions and sizes (|x0| from 0.5 to 3).
Eigen::VectorXd Start(int j) {
  Eigen::VectorXd x(kDim);
  for (int i = 0; i < kDim; ++i) x[i] = std::cos(1.7 * j + 2.3 * i + 0.4);
  return (0.5 + 0.25 * (j % 11)) * x.normalized();
}

struct Counts {
  int boundaries = 0, violations = 0, covered = 0;
  double worst_centre_error = 0.0;  // max |predicted - c e^{l delta}|
  double worst_error_bound = 0.0;   // max integration_error
  double worst_tolerance = 0.0;     // max tolerance
  double first_excess = 0.0;        // deviation - R at the first boundary of the last run
};

// Runs `boundaries` horizons from x0 against the outward disturbance of norm
// c_g, the true state from the closed form; checks every boundary against
// the oracles and counts. Returns false (with one failure naming the
// boundary) at the first boundary that fails a check.
bool Drive(RobustCoverMpc& mpc, const Eigen::VectorXd& x0, int boundaries, double c_g,
           Counts* counts) {
  const double grow = std::exp(kRate * kDelta);
  const double r1 = c_g * std::expm1(kRate * kDelta) / kRate;
  mpc.Reset(x0);
  Eigen::VectorXd x = x0;
  for (int k = 0; k < boundaries; ++k) {
    const Eigen::VectorXd c = mpc.current_plan().start;
    const Eigen::VectorXd exact_centre = c * grow;
    const Eigen::VectorXd e0 = x - c;
    const double d = e0.norm();
    // From an exact start the disturbance picks a direction; outward from
    // the origin, RK4's shortfall of e^{l delta} (its Taylor polynomial is
    // below it) adds to the measured deviation: the measured deviation
    // exceeds R although no assumption fails.
    const Eigen::VectorXd dir = d > 0 ? Eigen::VectorXd(e0 / d) : c.normalized();
    const double true_deviation = d * grow + r1;
    x = exact_centre + true_deviation * dir;
    const double centre_error = (mpc.predicted() - exact_centre).norm();
    const double bound = mpc.predicted_error();
    const BoundaryRecord& b = mpc.Boundary(x);
    if (k == 0) counts->first_excess = b.deviation - b.tube_radius;
    counts->worst_centre_error = std::max(counts->worst_centre_error, centre_error);
    counts->worst_error_bound = std::max(counts->worst_error_bound, b.integration_error);
    counts->worst_tolerance = std::max(counts->worst_tolerance, b.tolerance);
    counts->violations += b.violation ? 1 : 0;
    counts->covered += b.n_centers > 1 && b.chosen >= 0 ? 1 : 0;
    ++counts->boundaries;
    const bool ok = !b.violation && b.integration_error == bound &&
                    centre_error <= b.integration_error && b.tolerance >= b.integration_error &&
                    std::fabs(b.deviation - true_deviation) <= b.integration_error + 1e-14;
    if (!ok) {
      ADD_FAILURE() << "boundary " << b.k << " from x0 = " << x0.transpose() << ": violation "
                    << b.violation << ", deviation - R = " << b.deviation - b.tube_radius
                    << " (closed form " << true_deviation - b.tube_radius << "), tolerance "
                    << b.tolerance << ", integration_error " << b.integration_error
                    << " (predicted_error " << bound
                    << "), |predicted - c e^{l delta}| = " << centre_error;
      return false;
    }
  }
  return true;
}

TEST(TubeTolerance, IntegratePlanReachesDeltaWithinItsErrorBound) {
  // A horizon of 0.5 at step 0.03 has 17 knots 0.0294 apart, none at 0.2:
  // the chord through the knots misses xhat(0.2) by h^2 |xhat''| / 8 at most,
  // some 1e-5 here, while RK4 to 0.2 is within 1e-10.
  const FeedbackPolicy policy = Policy(0.03);
  for (int j = 0; j < 11; ++j) {
    const Eigen::VectorXd x0 = Start(j);
    const NominalPlan plan = policy.Plan(x0, 0.5, nullptr);
    const Eigen::VectorXd exact = x0 * std::exp(kRate * kDelta);
    const PlanState p = IntegratePlan(policy, plan, kDelta);
    EXPECT_EQ(p.time, kDelta);
    EXPECT_LE((p.state - exact).norm(), p.error_bound) << "start " << j;
    EXPECT_LT(p.error_bound, 1e-9 * x0.norm()) << "start " << j;
    EXPECT_GE(p.steps, 8);
    const double chord = (plan.StateAt(kDelta) - exact).norm();
    EXPECT_GT(chord, 1000 * p.error_bound) << "start " << j;
    if (j == 10)
      std::printf("|x0| = %.2f: chord error %.3g, RK4 error %.3g, bound %.3g\n", x0.norm(), chord,
                  (p.state - exact).norm(), p.error_bound);
  }
  // At the plan's own knots (step 0.05 divides 0.2) the bound still holds,
  // and it shrinks like h^4 with the step.
  const Eigen::VectorXd x0 = Start(3);
  const Eigen::VectorXd exact = x0 * std::exp(kRate * kDelta);
  const FeedbackPolicy coarse = Policy(0.05), fine = Policy(0.025);
  const PlanState a = IntegratePlan(coarse, coarse.Plan(x0, kDelta, nullptr), kDelta);
  const PlanState b = IntegratePlan(fine, fine.Plan(x0, kDelta, nullptr), kDelta);
  EXPECT_LE((a.state - exact).norm(), a.error_bound);
  EXPECT_LE((b.state - exact).norm(), b.error_bound);
  EXPECT_NEAR(a.error_bound / b.error_bound, 16.0, 1.0);
  // t = 0 is the start; t outside [0, horizon] and a start of the wrong
  // size are refused.
  EXPECT_EQ(IntegratePlan(coarse, coarse.Plan(x0, kDelta, nullptr), 0.0).state, x0);
  const NominalPlan plan = coarse.Plan(x0, kDelta, nullptr);
  for (double bad : {0.3, -0.1, std::nan("")})
    EXPECT_THROW(IntegratePlan(coarse, plan, bad), std::invalid_argument) << bad;
  NominalPlan short_start = plan;
  short_start.start = Eigen::VectorXd::Zero(kDim - 1);
  EXPECT_THROW(IntegratePlan(coarse, short_start, kDelta), std::invalid_argument);
}

// An open-loop plan of held inputs, as OcpPolicy's: Control is the input of
// the knot interval, and ignores the state.
class HeldInputs : public NominalPolicy {
 public:
  std::string name() const override { return "held inputs"; }
  const System& system() const override { return system_; }
  NominalPlan Plan(const Eigen::VectorXd& x0, double, const NominalPlan*) const override {
    NominalPlan p;
    p.start = x0;
    p.horizon = 0.3;
    p.times = {0.0, 0.1, 0.2, 0.3};
    for (double u : {1.0, -2.0, 3.0, 3.0}) p.inputs.push_back(Eigen::VectorXd::Constant(kDim, u));
    p.states.assign(4, x0);  // unused by IntegratePlan
    return p;
  }
  Eigen::VectorXd Control(const NominalPlan& plan, double t,
                          const Eigen::VectorXd&) const override {
    return plan.InputAt(t);
  }
  bool is_feedback() const override { return false; }

 private:
  System system_ = Plant();
};

TEST(TubeTolerance, IntegratePlanHoldsEachInputUpToItsKnot) {
  // x' = u_i on [t_i, t_{i+1}): RK4 is exact, so any stage that saw the next
  // interval's input (at the knot itself) would show as an error of
  // h |u_{i+1} - u_i| / 6.
  const HeldInputs policy;
  const Eigen::VectorXd x0 = Start(2);
  const NominalPlan plan = policy.Plan(x0, 0.3, nullptr);
  for (double t : {0.1, 0.2, 0.25, 0.3}) {
    double rise = 0.0;
    for (int i = 0; i < 3; ++i)
      rise += plan.inputs[i][0] * std::max(0.0, std::min(t, plan.times[i + 1]) - plan.times[i]);
    const PlanState p = IntegratePlan(policy, plan, t);
    EXPECT_LE((p.state - (x0.array() + rise).matrix()).norm(), 1e-14) << "t = " << t;
    EXPECT_LE(p.error_bound, 1e-13) << "t = " << t;
  }
}

TEST(TubeTolerance, AnAttainedBoundRaisesNoFalseAlarm) {
  // Issue 24: a test with rounding slack only (1e-12 (1 + R)) flags every
  // boundary here, the first by RK4's error and each later one because the
  // re-plan from the measured state starts an attained tube again. Ten
  // starts of 15 boundaries per step: each first boundary attains R1
  // exactly, later ones are R(d) for the chosen centre's distance d <= eps,
  // all in closed form.
  for (double step : {0.05, 0.02}) {
    SCOPED_TRACE("plan step " + std::to_string(step));
    const FeedbackPolicy policy = Policy(step);
    RobustCoverMpc mpc(policy, Options(kRate, 0.0));
    Counts c;
    for (int j = 0; j < 10 && Drive(mpc, Start(j), 15, kMu, &c); ++j) {
    }
    std::printf(
        "step %.2f: %d boundaries, %d violations, %d covered; centre error <= %.3g, bound <= %.3g, "
        "tolerance <= %.3g; first deviation - R = %.3g\n",
        step, c.boundaries, c.violations, c.covered, c.worst_centre_error, c.worst_error_bound,
        c.worst_tolerance, c.first_excess);
    EXPECT_EQ(c.violations, 0);
    EXPECT_EQ(c.covered, c.boundaries - 10) << "every boundary after the first uses the cover";
    EXPECT_LT(c.worst_tolerance, 1e-8) << "the tolerance is far below the tube";
    // RK4's shortfall puts the centre inside, so the attained bound is
    // measured above R: the case a rounding-only slack flags.
    if (step == 0.05) {
      EXPECT_GT(c.first_excess, 0.0);
    }
  }
  {
    // A prediction horizon longer than delta with a step that does not
    // divide it: the centre is the state at delta, not the chord between
    // knots (which errs by some 1e-5, both ways).
    SCOPED_TRACE("horizon 0.5, step 0.03");
    const FeedbackPolicy policy = Policy(0.03);
    RobustCoverMpc mpc(policy, Options(kRate, 0.5));
    Counts c;
    for (int j = 0; j < 3 && Drive(mpc, Start(j + 4), 15, kMu, &c); ++j) {
    }
    EXPECT_EQ(c.violations, 0);
    EXPECT_LT(c.worst_centre_error, 1e-9);
    // The closed loop's log of each horizon ends at the mouth's centre at
    // t0 + delta, and its JSON reports the slack.
    ClosedLoopOptions lo;
    lo.horizons = 2;
    const ClosedLoopResult r = RunClosedLoop(mpc, ZeroPerturbation(), Start(1), lo);
    ASSERT_EQ(r.boundaries.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const HorizonLog& h = r.horizons[k];
      EXPECT_DOUBLE_EQ(h.nominal_times.back(), h.t0 + kDelta);
      EXPECT_EQ(h.nominal.back(), r.boundaries[k].predicted);
      EXPECT_LT(h.nominal_times[h.nominal_times.size() - 2], h.t0 + kDelta);
    }
    const nlohmann::json j = nlohmann::json::parse(ClosedLoopJson(r, true));
    EXPECT_EQ(j["boundaries"][1]["tolerance"].get<double>(), r.boundaries[1].tolerance);
    EXPECT_EQ(j["boundaries"][1]["integration_error"].get<double>(),
              r.boundaries[1].integration_error);
  }
}

TEST(TubeTolerance, ARealExceedanceIsStillFlagged) {
  // The smallest exceedance here is 1e-4 R1 = 1.05e-6, a thousand times the
  // tolerance. Each violation re-plans from the measured state, so every
  // boundary starts an exact tube and exceeds it again.
  const FeedbackPolicy policy = Policy(0.05);
  struct Case {
    const char* name;
    double lipschitz, c_g;
  };
  for (const Case& k : {Case{"|g| = 1.05 mu", kRate, 1.05 * kMu},
                        Case{"|g| = (1 + 1e-4) mu", kRate, (1 + 1e-4) * kMu},
                        Case{"L = 0.49 below the true 0.5", 0.49, kMu}}) {
    SCOPED_TRACE(k.name);
    RobustCoverMpc mpc(policy, Options(k.lipschitz, 0.0));
    const double r1 = k.c_g * std::expm1(kRate * kDelta) / kRate;
    mpc.Reset(Start(5));
    Eigen::VectorXd x = Start(5);
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXd c = mpc.current_plan().start;
      ASSERT_EQ(c, x) << "re-planned from the measured state";
      x = c * std::exp(kRate * kDelta) + r1 * c.normalized();
      const BoundaryRecord& b = mpc.Boundary(x);
      EXPECT_TRUE(b.violation) << "boundary " << b.k
                               << ": deviation - R = " << b.deviation - b.tube_radius
                               << ", tolerance " << b.tolerance;
      EXPECT_EQ(b.chosen, -1);
      EXPECT_GT(b.deviation - b.tube_radius, 100 * b.tolerance);
    }
    EXPECT_EQ(mpc.violations(), 20);
  }
}

}  // namespace tube_tolerance_test
}  // namespace spherecover::mpc
