// Copyright 2026 The spherecover Authors.
// The N plans of one mouth from one OCP solve (OcpPolicy::SolveMany with
// OcpMouthPlans::kSensitivity, ocp.h), against the oracle of N independent
// full solves (kFullSolves, Ceres from each start):
//  - on a linear-quadratic problem the Gauss-Newton model is the problem, so
//    every prediction is accepted and equals its full solve;
//  - on a nonlinear cart-pole the predictions near the hub are accepted and
//    cost no more than their full solve plus a second-order term, while a
//    start far from the hub is refused by the model check and solved;
//  - a predicted input that crosses its bound is refused, and so is the
//    predictor when the hub solve did not converge;
//  - a closed loop on the predicted plans keeps the tube.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mpc/test_maps.h"
#include "spherecover/core/error.h"
#include "spherecover/core/thread_pool.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/robust_cover_mpc.h"

namespace spherecover::mpc {
namespace {

System Integrators(double bound = std::numeric_limits<double>::infinity()) {
  return test_maps::DoubleIntegratorsSystem(0.1, bound);
}

OcpOptions IntegratorOptions() {
  OcpOptions o;
  o.horizon = 0.5;
  o.intervals = 5;
  o.state_weight = Eigen::VectorXd::Ones(4);
  o.input_weight = Eigen::VectorXd::Constant(2, 0.1);
  o.defect_tolerance = 1e-10;
  return o;
}

OcpOptions CartPoleOptions() {
  OcpOptions o;
  o.horizon = 1.0;
  o.intervals = 10;
  o.substeps = 2;
  o.state_weight = Eigen::Vector4d(1.0, 10.0, 0.1, 0.1);
  o.input_weight = Eigen::VectorXd::Constant(1, 0.01);
  o.terminal_residual = test_maps::DiagonalRootResidual(Eigen::Vector4d(10.0, 100.0, 1.0, 1.0));
  o.defect_tolerance = 1e-10;
  return o;
}

// Columns hub + radius * (unit directions, fixed pseudo-random).
Eigen::MatrixXd StartsAround(const Eigen::VectorXd& hub, double radius, int count) {
  Eigen::MatrixXd starts(hub.size(), count);
  std::uint64_t state = 12345;
  for (int j = 0; j < count; ++j) {
    Eigen::VectorXd d(hub.size());
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      d[i] = static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
    }
    starts.col(j) = hub + radius * d.normalized();
  }
  return starts;
}

double MaxInputDifference(const NominalPlan& a, const NominalPlan& b, int intervals) {
  double worst = 0.0;
  for (int i = 0; i < intervals; ++i)
    worst = std::max(worst,
                     (a.inputs[static_cast<std::size_t>(i)] - b.inputs[static_cast<std::size_t>(i)])
                         .lpNorm<Eigen::Infinity>());
  return worst;
}

// The plans from `starts` both ways, on 2 threads: predicted
// (kSensitivity, with its summary) and the oracle, one full solve each
// (kFullSolves).
struct BothWays {
  std::vector<NominalPlan> predicted, solved;
  OcpMouthSummary summary, full_summary;
};
BothWays SolveBothWays(const OcpPolicy& policy, const Eigen::VectorXd& hub,
                       const Eigen::MatrixXd& starts, double horizon) {
  ThreadPool pool(2);
  BothWays out;
  out.predicted = policy.SolveMany(hub, starts, horizon, nullptr, pool, OcpMouthPlans::kSensitivity,
                                   &out.summary);
  out.solved = policy.SolveMany(hub, starts, horizon, nullptr, pool, OcpMouthPlans::kFullSolves,
                                &out.full_summary);
  return out;
}

TEST(OcpSensitivityTest, LinearQuadraticPredictionsAreTheSolutions) {
  const OcpPolicy policy(Integrators(), IntegratorOptions());
  const Eigen::Vector4d hub(0.4, -0.3, 0.2, 0.1);
  const Eigen::MatrixXd starts = StartsAround(hub, 0.05, 12);
  const BothWays both = SolveBothWays(policy, hub, starts, 0.5);
  const std::vector<NominalPlan>& predicted = both.predicted;
  const std::vector<NominalPlan>& solved = both.solved;
  const OcpMouthSummary& summary = both.summary;
  EXPECT_TRUE(summary.predictor_unavailable.empty()) << summary.predictor_unavailable;
  EXPECT_EQ(summary.predicted, 12);
  EXPECT_EQ(summary.full_solves, 0);
  EXPECT_EQ(both.full_summary.full_solves, 12);
  EXPECT_LT(summary.max_model_error, 1e-8);
  ASSERT_EQ(predicted.size(), 12u);
  for (int j = 0; j < 12; ++j) {
    const NominalPlan& p = predicted[static_cast<std::size_t>(j)];
    const NominalPlan& s = solved[static_cast<std::size_t>(j)];
    SCOPED_TRACE(j);
    EXPECT_TRUE(p.converged);
    EXPECT_NE(p.termination.find("tangential predictor"), std::string::npos) << p.termination;
    EXPECT_EQ(p.start, starts.col(j));
    EXPECT_EQ(p.states.front(), starts.col(j));
    EXPECT_LT(MaxInputDifference(p, s, 5), 1e-6);
    EXPECT_NEAR(p.cost, s.cost, 1e-8 * s.cost);
  }
}

TEST(OcpSensitivityTest, CartPolePredictionsNearTheHubAndAFullSolveFarFromIt) {
  const System system = test_maps::CartPoleSystem();
  const OcpPolicy policy(system, CartPoleOptions());
  const Eigen::Vector4d hub(0.2, 0.15, -0.1, 0.05);
  Eigen::MatrixXd starts(4, 9);
  starts.leftCols(8) = StartsAround(hub, 0.02, 8);
  starts.col(8) = hub + Eigen::Vector4d(0.0, 1.2, 0.0, 0.0);  // the pole far from the hub's
  const BothWays both = SolveBothWays(policy, hub, starts, 1.0);
  const std::vector<NominalPlan>& predicted = both.predicted;
  const std::vector<NominalPlan>& solved = both.solved;
  const OcpMouthSummary& summary = both.summary;
  EXPECT_TRUE(summary.predictor_unavailable.empty()) << summary.predictor_unavailable;
  EXPECT_EQ(summary.hub.termination, OcpSummary::Termination::kConverged);
  EXPECT_EQ(summary.predicted, 8);
  EXPECT_EQ(summary.full_solves, 1);
  EXPECT_EQ(summary.refused_model_error, 1);
  for (int j = 0; j < 8; ++j) {
    const NominalPlan& p = predicted[static_cast<std::size_t>(j)];
    const NominalPlan& s = solved[static_cast<std::size_t>(j)];
    SCOPED_TRACE(j);
    ASSERT_TRUE(s.converged) << s.termination;
    // A feasible plan costs at least the optimum (up to the solver's
    // tolerances), and the predictor's excess is of second order in its
    // first-order error: far below the cost for starts 0.02 from the hub.
    EXPECT_GE(p.cost, s.cost * (1.0 - 1e-9));
    EXPECT_LT(p.cost - s.cost, 1e-4 * s.cost);
    // The knots satisfy the true dynamics: a predicted plan has no defect.
    const OcpTranscription t(system, policy.options(), 1.0);
    std::vector<Eigen::VectorXd> u(p.inputs.begin(), p.inputs.begin() + 10);
    EXPECT_LT(t.MaxDefect(p.states, u), 1e-12);
  }
  const NominalPlan& far = predicted[8];
  EXPECT_NE(far.termination.find("the prediction was refused"), std::string::npos)
      << far.termination;
  EXPECT_TRUE(far.converged) << far.termination;
  EXPECT_LT(MaxInputDifference(far, solved[8], 10), 1e-9);
}

TEST(OcpSensitivityTest, AnInputCrossingItsBoundIsSolvedInFull) {
  // |u| <= 1.85: from the hub the first input is (-1.83, 1.22) unbounded,
  // just inside the bound, so starts 0.2 away push some predicted inputs
  // across it (the gain of the first input is about 0.6 per unit of x0).
  const OcpPolicy policy(Integrators(1.85), IntegratorOptions());
  const Eigen::Vector4d hub(3.0, 0.0, -2.0, 0.0);
  const Eigen::MatrixXd starts = StartsAround(hub, 0.2, 16);
  const BothWays both = SolveBothWays(policy, hub, starts, 0.5);
  const std::vector<NominalPlan>& predicted = both.predicted;
  const std::vector<NominalPlan>& solved = both.solved;
  const OcpMouthSummary& summary = both.summary;
  EXPECT_TRUE(summary.predictor_unavailable.empty()) << summary.predictor_unavailable;
  EXPECT_GT(summary.refused_bounds, 0);
  EXPECT_GT(summary.predicted, 0);
  EXPECT_EQ(summary.predicted + summary.full_solves, 16);
  for (int j = 0; j < 16; ++j) {
    const NominalPlan& p = predicted[static_cast<std::size_t>(j)];
    SCOPED_TRACE(j);
    for (int i = 0; i < 5; ++i)
      EXPECT_LE(p.inputs[static_cast<std::size_t>(i)].cwiseAbs().maxCoeff(), 1.85);
    if (p.termination.find("refused") != std::string::npos) {
      EXPECT_NE(p.termination.find("outside its bounds"), std::string::npos) << p.termination;
      EXPECT_LT(MaxInputDifference(p, solved[static_cast<std::size_t>(j)], 5), 1e-12);
    }
  }
}

TEST(OcpSensitivityTest, InputsHeldAtTheirBoundStayThereAndTheRestArePredicted) {
  // |u| <= 1.5: the hub's first inputs are held at the bound (-1.83 and 1.22
  // unbounded, so the first component is active); for starts 0.02 away the
  // active set does not change, and on this linear-quadratic problem the
  // prediction with that active set is the solution.
  const OcpPolicy policy(Integrators(1.5), IntegratorOptions());
  const Eigen::Vector4d hub(3.0, 0.0, -2.0, 0.0);
  const Eigen::MatrixXd starts = StartsAround(hub, 0.02, 8);
  const BothWays both = SolveBothWays(policy, hub, starts, 0.5);
  const std::vector<NominalPlan>& predicted = both.predicted;
  const std::vector<NominalPlan>& solved = both.solved;
  const OcpMouthSummary& summary = both.summary;
  EXPECT_GT(summary.hub.active_bounds, 0);
  EXPECT_EQ(summary.predicted, 8);
  for (int j = 0; j < 8; ++j) {
    SCOPED_TRACE(j);
    const NominalPlan& p = predicted[static_cast<std::size_t>(j)];
    EXPECT_EQ(p.inputs.front()[0], -1.5);
    EXPECT_LT(MaxInputDifference(p, solved[static_cast<std::size_t>(j)], 5), 1e-6);
  }
}

TEST(OcpSensitivityTest, AHubSolveThatDidNotConvergeMeansFullSolves) {
  OcpOptions o = IntegratorOptions();
  o.max_iterations = 1;
  o.max_outer_iterations = 1;
  const OcpPolicy policy(Integrators(), o);
  ThreadPool pool(1);
  const Eigen::Vector4d hub(0.4, -0.3, 0.2, 0.1);
  OcpMouthSummary summary;
  const std::vector<NominalPlan> plans = policy.SolveMany(
      hub, StartsAround(hub, 0.05, 3), 0.5, nullptr, pool, OcpMouthPlans::kSensitivity, &summary);
  EXPECT_NE(summary.predictor_unavailable.find("the solve at the hub did not converge"),
            std::string::npos)
      << summary.predictor_unavailable;
  EXPECT_EQ(summary.predicted, 0);
  EXPECT_EQ(summary.full_solves, 3);
}

TEST(OcpSensitivityTest, BadArgumentsAndOptionsAreNamed) {
  const OcpPolicy policy(Integrators(), IntegratorOptions());
  ThreadPool pool(1);
  EXPECT_THROW(policy.SolveMany(Eigen::Vector3d::Zero(), Eigen::MatrixXd::Zero(4, 2), 0.5, nullptr,
                                pool, OcpMouthPlans::kSensitivity, nullptr),
               InvalidArgumentError);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(4, 2);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(policy.SolveMany(Eigen::Vector4d::Zero(), nan, 0.5, nullptr, pool,
                                OcpMouthPlans::kSensitivity, nullptr),
               InvalidArgumentError);
  std::string why;
  OcpOptions o = IntegratorOptions();
  o.predictor_tolerance = 0.0;
  EXPECT_FALSE(o.IsValid(Integrators(), &why));
  EXPECT_NE(why.find("predictor_tolerance = 0"), std::string::npos) << why;
  o = IntegratorOptions();
  o.mouth_plans = static_cast<OcpMouthPlans>(7);
  EXPECT_FALSE(o.IsValid(Integrators(), &why));
  EXPECT_NE(why.find("mouth_plans = 7"), std::string::npos) << why;
}

TEST(OcpSensitivityTest, AClosedLoopOnPredictedPlansKeepsTheTube) {
  OcpOptions oo = IntegratorOptions();
  oo.mouth_plans = OcpMouthPlans::kSensitivity;
  const OcpPolicy policy(Integrators(2.0), oo);
  RobustCoverMpcOptions o;
  o.delta = 0.1;
  o.eps = 0.02;
  o.lipschitz = 1.0;
  o.horizon = 0.5;
  o.threads = 2;
  RobustCoverMpc controller(policy, o);
  controller.Reset(Eigen::Vector4d(0.4, -0.3, 0.2, 0.1));
  int predicted_applied = 0;
  int boundaries = 0;
  for (int k = 0; k < 20; ++k) {
    // The true state: the predicted mouth centre moved outwards, inside the
    // mouth (the worst case of Theorem 1 is a deviation of R).
    const Eigen::VectorXd p = controller.predicted();
    Eigen::VectorXd offset = Eigen::Vector4d(1.0, -0.5, 0.25, 0.75).normalized();
    offset *= 0.9 * controller.tube_radius();
    const BoundaryRecord& rec = controller.Boundary(p + offset);
    ++boundaries;
    EXPECT_FALSE(rec.violation) << "boundary " << rec.k;
    EXPECT_EQ(rec.plans_not_converged, 0);
    predicted_applied +=
        controller.current_plan().termination.find("tangential predictor") != std::string::npos;
  }
  EXPECT_EQ(boundaries, 20);
  EXPECT_GT(predicted_applied, 10);
}

}  // namespace
}  // namespace spherecover::mpc
