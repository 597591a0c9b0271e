// Copyright 2026 The spherecover Authors.
// Asynchronous plans (RobustCoverMpcOptions::asynchronous_plans): the next
// horizon's N plans computed in the background give the same closed loop as
// computing them before Boundary returns.
//
// Oracles: the synchronous controller itself, run on the same inputs (every
// record field other than the timings, every plan, the true trajectory, the
// in-horizon records and the region exits must be equal bit for bit: the
// plans are the same function calls on the same arguments, only on another
// thread and at another time); a policy that blocks until the test releases
// it (Boundary must have returned while the plans of the next boundary were
// still unfinished); and a policy that throws on a chosen call (the error
// must reach the caller at the next Boundary and WaitForPlans, not be lost).
//
// The suite AsyncPlansConcurrency uses feedback laws and lattice covers
// only, no Ceres, and runs under ThreadSanitizer (bash tools/run.sh tsan);
// AsyncPlansOcp runs the OCP policy (Ceres) in the test stage only.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpc/test_maps.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/region.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"

namespace spherecover::mpc {
namespace async_plans_test {

template <int N>
using Linear = test_maps::ScalarLinear<N>;
template <int N>
using Gain = test_maps::ScalarGain<N>;

using test_maps::DoubleIntegrators;

RobustCoverMpcOptions Options(double L, double eps, double delta, bool asynchronous) {
  RobustCoverMpcOptions o;
  o.delta = delta;
  o.eps = eps;
  o.lipschitz = L;
  // No refinement: it runs Ceres, which TSan cannot see synchronised.
  o.cover = RobustCoverMpcOptions::CoverKind::kOptimized;
  o.threads = 2;
  o.asynchronous_plans = asynchronous;
  return o;
}

void ExpectSamePlan(const NominalPlan& a, const NominalPlan& b, const std::string& where) {
  EXPECT_EQ(a.start, b.start) << where;
  EXPECT_EQ(a.times, b.times) << where;
  ASSERT_EQ(a.states.size(), b.states.size()) << where;
  for (std::size_t i = 0; i < a.states.size(); ++i)
    EXPECT_EQ(a.states[i], b.states[i]) << where << " knot " << i;
  ASSERT_EQ(a.inputs.size(), b.inputs.size()) << where;
  for (std::size_t i = 0; i < a.inputs.size(); ++i)
    EXPECT_EQ(a.inputs[i], b.inputs[i]) << where << " knot " << i;
  EXPECT_EQ(a.converged, b.converged) << where;
  EXPECT_EQ(a.termination, b.termination) << where;
}

// Every field but the timings (cover, policy, compute and boundary
// seconds, wait, fits_in_delta) and the mode flag, bit for bit (a NaN cost
// equals a NaN cost).
void ExpectSameRecord(const BoundaryRecord& s, const BoundaryRecord& a) {
  const std::string at = "boundary " + std::to_string(s.k);
  EXPECT_EQ(s.k, a.k) << at;
  EXPECT_EQ(s.time, a.time) << at;
  EXPECT_EQ(s.predicted, a.predicted) << at;
  EXPECT_EQ(s.tube_radius, a.tube_radius) << at;
  EXPECT_EQ(s.measured, a.measured) << at;
  EXPECT_EQ(s.deviation, a.deviation) << at;
  EXPECT_EQ(s.violation, a.violation) << at;
  EXPECT_EQ(s.n_centers, a.n_centers) << at;
  EXPECT_EQ(s.cover_method, a.cover_method) << at;
  EXPECT_EQ(s.certificate, a.certificate) << at;
  EXPECT_EQ(s.chosen, a.chosen) << at;
  EXPECT_EQ(s.chosen_center, a.chosen_center) << at;
  EXPECT_EQ(s.chosen_distance, a.chosen_distance) << at;
  EXPECT_EQ(s.decoded, a.decoded) << at;
  EXPECT_EQ(s.plans_not_converged, a.plans_not_converged) << at;
  EXPECT_TRUE(s.plan_cost == a.plan_cost || (std::isnan(s.plan_cost) && std::isnan(a.plan_cost)))
      << at;
  EXPECT_EQ(s.integration_error, a.integration_error) << at;
  EXPECT_EQ(s.tolerance, a.tolerance) << at;
  EXPECT_EQ(s.region_excess, a.region_excess) << at;
  EXPECT_EQ(s.outside_region, a.outside_region) << at;
  EXPECT_EQ(s.next_mouth_outside_region, a.next_mouth_outside_region) << at;
  EXPECT_FALSE(s.asynchronous) << at;
  EXPECT_TRUE(a.asynchronous) << at;
  EXPECT_EQ(s.wait_seconds, 0.0) << at;
  EXPECT_GE(a.boundary_seconds, a.wait_seconds) << at;
}

void ExpectSameClosedLoop(const ClosedLoopResult& s, const ClosedLoopResult& a) {
  ASSERT_EQ(s.boundaries.size(), a.boundaries.size());
  for (std::size_t k = 0; k < s.boundaries.size(); ++k)
    ExpectSameRecord(s.boundaries[k], a.boundaries[k]);
  ASSERT_EQ(s.horizons.size(), a.horizons.size());
  for (std::size_t k = 0; k < s.horizons.size(); ++k) {
    EXPECT_EQ(s.horizons[k].times, a.horizons[k].times) << k;
    ASSERT_EQ(s.horizons[k].states.size(), a.horizons[k].states.size()) << k;
    for (std::size_t i = 0; i < s.horizons[k].states.size(); ++i)
      EXPECT_EQ(s.horizons[k].states[i], a.horizons[k].states[i]) << k;
    ASSERT_EQ(s.horizons[k].nominal.size(), a.horizons[k].nominal.size()) << k;
    for (std::size_t i = 0; i < s.horizons[k].nominal.size(); ++i)
      EXPECT_EQ(s.horizons[k].nominal[i], a.horizons[k].nominal[i]) << k;
    EXPECT_EQ(s.horizons[k].cover_centers, a.horizons[k].cover_centers) << k;
  }
  EXPECT_EQ(s.violations, a.violations);
  EXPECT_EQ(s.max_boundary_deviation, a.max_boundary_deviation);
  EXPECT_EQ(s.final_state, a.final_state);
  EXPECT_EQ(s.in_horizon_checks, a.in_horizon_checks);
  ASSERT_EQ(s.in_horizon_exceedances.size(), a.in_horizon_exceedances.size());
  for (std::size_t i = 0; i < s.in_horizon_exceedances.size(); ++i) {
    EXPECT_EQ(s.in_horizon_exceedances[i].time, a.in_horizon_exceedances[i].time);
    EXPECT_EQ(s.in_horizon_exceedances[i].nominal, a.in_horizon_exceedances[i].nominal);
    EXPECT_EQ(s.in_horizon_exceedances[i].deviation, a.in_horizon_exceedances[i].deviation);
  }
  ASSERT_EQ(s.region_exits.size(), a.region_exits.size());
  for (std::size_t i = 0; i < s.region_exits.size(); ++i) {
    EXPECT_EQ(s.region_exits[i].what, a.region_exits[i].what);
    EXPECT_EQ(s.region_exits[i].time, a.region_exits[i].time);
    EXPECT_EQ(s.region_exits[i].point, a.region_exits[i].point);
    EXPECT_EQ(s.region_exits[i].excess, a.region_exits[i].excess);
  }
}

// Runs the closed loop with synchronous and with asynchronous plans and
// compares them; returns the synchronous result for further checks.
ClosedLoopResult CompareModes(const NominalPolicy& policy, RobustCoverMpcOptions o,
                              const Perturbation& g, const Eigen::VectorXd& x0,
                              const ClosedLoopOptions& lo) {
  ClosedLoopResult r[2];
  for (int mode = 0; mode < 2; ++mode) {
    o.asynchronous_plans = mode == 1;
    RobustCoverMpc mpc(policy, o);
    r[mode] = RunClosedLoop(mpc, g, x0, lo);
  }
  ExpectSameClosedLoop(r[0], r[1]);
  return r[0];
}

TEST(AsyncPlansConcurrency, ClosedLoopMatchesSynchronousIn3D) {
  const double mu = 0.2;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear<3>{0.5}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain<3>{2.0}), 0.01);
  const Perturbation g = RandomAdmissiblePerturbation(3, mu, 1.0, 7, 2);
  ClosedLoopOptions lo;
  lo.horizons = 8;
  lo.monitor_points_per_horizon = 3;
  const ClosedLoopResult r =
      CompareModes(policy, Options(1.5, 0.05, 0.2, false), g, Eigen::Vector3d(1.0, -0.5, 0.25), lo);
  // The comparison is of covered boundaries with a choice to make.
  ASSERT_EQ(r.boundaries.size(), 8u);
  EXPECT_GT(r.boundaries.back().n_centers, 1);
  EXPECT_EQ(r.violations, 0);
}

TEST(AsyncPlansConcurrency, ViolationsRegionExitsAndExceedancesMatchSynchronous) {
  // Told mu = 0.05 while g has norm 0.3: every boundary is a violation and
  // a re-plan from the measured state; the push drives x1 towards 0.3, out
  // of the box x1 >= 0.4, so states and mouths leave the rate region.
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear<3>{0.0}, 0.05);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<3, 3>(Gain<3>{1.0}), 0.01);
  Perturbation g;
  g.name = "constant push";
  g.bound = 0.05;
  g.g = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    return Eigen::Vector3d(0.3, 0.0, 0.0);
  };
  RobustCoverMpcOptions o = Options(1.0, 0.02, 0.2, false);
  o.rate_region = Region::Box(Eigen::Vector3d(0.4, -1.0, -1.0), Eigen::Vector3d::Constant(1.0));
  ClosedLoopOptions lo;
  lo.horizons = 5;
  lo.monitor_points_per_horizon = 2;
  const ClosedLoopResult r = CompareModes(policy, o, g, Eigen::Vector3d(0.5, 0.5, 0.5), lo);
  EXPECT_EQ(r.violations, 5);
  EXPECT_GT(r.in_horizon_exceedance_count, 0);
  EXPECT_GT(r.region_state_exits, 0);
  EXPECT_GT(r.region_mouth_exits, 0);
}

// The 4-D case of the benchmark (apps/bench/mpc_bench.cc,
// mpc/horizon/feedback_4d): R*/eps = 1.63 in 4-D, 51 centres.
TEST(AsyncPlansConcurrency, ClosedLoopMatchesSynchronousIn4D) {
  const double mu = 0.1, eps = 0.02, delta = 0.1, L = 1.0;
  const System sys = MakeFixedAutoDiffSystem<4, 4>("linear", Linear<4>{0.5}, mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<4, 4>(Gain<4>{1.5}), 0.01);
  const Perturbation g = RandomAdmissiblePerturbation(4, mu, 1.0, 3, 2);
  ClosedLoopOptions lo;
  lo.horizons = 6;
  lo.log_covers = false;  // nothing read during the horizon but Control and Monitor
  const ClosedLoopResult r = CompareModes(policy, Options(L, eps, delta, false), g,
                                          Eigen::Vector4d(0.4, -0.3, 0.2, 0.1), lo);
  ASSERT_EQ(r.boundaries.size(), 6u);
  std::printf("4-D: N = %d, R*/eps = %.4f\n", r.boundaries.back().n_centers, r.steady_bound / eps);
  EXPECT_GT(r.boundaries.back().n_centers, 20);
}

// A feedback policy whose Plan waits, while `closed`, until the test opens
// the gate (at most 10 s, so that a controller that does not return early
// fails the test instead of hanging it), and that throws on the call
// numbered throw_at (from 1; 0: never).
class GatedPolicy : public NominalPolicy {
 public:
  explicit GatedPolicy(const NominalPolicy& inner) : inner_(inner) {}
  std::string name() const override { return "gated"; }
  const System& system() const override { return inner_.system(); }
  NominalPlan Plan(const Eigen::VectorXd& x0, double horizon,
                   const NominalPlan* warm) const override {
    const int call = ++calls_;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ++waiting_;
      opened_.wait_for(lock, std::chrono::seconds(10), [this] { return !closed_; });
      --waiting_;
    }
    if (call == throw_at_.load())
      throw std::runtime_error("planned failure at call " + std::to_string(call));
    NominalPlan p = inner_.Plan(x0, horizon, warm);
    ++finished_;
    return p;
  }
  Eigen::VectorXd Control(const NominalPlan& plan, double t,
                          const Eigen::VectorXd& x) const override {
    return inner_.Control(plan, t, x);
  }
  bool is_feedback() const override { return inner_.is_feedback(); }

  void Close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  void Open() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = false;
    }
    opened_.notify_all();
  }
  int waiting() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return waiting_;
  }
  int calls() const { return calls_.load(); }
  int finished() const { return finished_.load(); }
  void ThrowAt(int call) { throw_at_ = call; }

 private:
  const NominalPolicy& inner_;
  mutable std::mutex mutex_;
  mutable std::condition_variable opened_;
  mutable bool closed_ = false;
  mutable int waiting_ = 0;
  mutable std::atomic<int> calls_{0};
  mutable std::atomic<int> finished_{0};
  std::atomic<int> throw_at_{0};
};

TEST(AsyncPlansConcurrency, BoundaryReturnsBeforeThePlansAndControlAndMonitorRunBesideThem) {
  const double mu = 0.2;
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear<3>{0.5}, mu);
  FeedbackPolicy inner(sys, MakeFixedAutoDiffMap<3, 3>(Gain<3>{2.0}), 0.01);
  GatedPolicy policy(inner);
  const Eigen::Vector3d x0(1.0, -0.5, 0.25);
  RobustCoverMpc sync(inner, Options(1.5, 0.05, 0.2, false));
  RobustCoverMpc mpc(policy, Options(1.5, 0.05, 0.2, true));
  sync.Reset(x0);
  mpc.Reset(x0);
  mpc.WaitForPlans();  // the first mouth's plans, before the gate closes
  ExpectSamePlan(sync.current_plan(), mpc.current_plan(), "reset");
  // The states the plant would reach: the synchronous controller's own
  // predictions, moved off the centre so that the choice matters.
  const Eigen::Vector3d offset(0.011, -0.007, 0.004);
  for (int k = 1; k <= 4; ++k) {
    const Eigen::VectorXd measured = sync.predicted() + offset;
    const BoundaryRecord& s = sync.Boundary(measured);
    policy.Close();
    const int before = policy.finished();
    const BoundaryRecord& a = mpc.Boundary(measured);
    // Returned with the plans of the next boundary started and none done.
    const int n_next = mpc.next_cover().count();
    EXPECT_EQ(policy.finished(), before) << k;
    ExpectSameRecord(s, a);
    ExpectSamePlan(sync.current_plan(), mpc.current_plan(), "boundary " + std::to_string(k));
    EXPECT_EQ(sync.predicted(), mpc.predicted()) << k;
    EXPECT_EQ(sync.next_cover().centers, mpc.next_cover().centers) << k;
    // The horizon runs while the plans wait at the gate: Control and
    // Monitor (which integrates the applied plan through the policy).
    const double t0 = mpc.horizon_start();
    for (int j = 1; j <= 4; ++j) {
      const double t = t0 + 0.2 * j / 5;
      EXPECT_EQ(mpc.Control(t, measured), sync.Control(t, measured)) << k;
      const InHorizonRecord ma = mpc.Monitor(t, measured);
      const InHorizonRecord ms = sync.Monitor(t, measured);
      EXPECT_EQ(ma.nominal, ms.nominal) << k;
      EXPECT_EQ(ma.tolerance, ms.tolerance) << k;
    }
    EXPECT_EQ(policy.finished(), before) << k;
    policy.Open();
    EXPECT_GE(mpc.WaitForPlans(), 0.0);
    EXPECT_EQ(policy.finished(), before + n_next) << k;
  }
  EXPECT_EQ(sync.exceedances().size(), mpc.exceedances().size());
  EXPECT_EQ(sync.monitored(), mpc.monitored());
}

TEST(AsyncPlansConcurrency, APolicyErrorSurfacesAtTheNextBoundaryUntilReset) {
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear<3>{0.5}, 0.2);
  FeedbackPolicy inner(sys, MakeFixedAutoDiffMap<3, 3>(Gain<3>{2.0}), 0.01);
  GatedPolicy policy(inner);
  RobustCoverMpc mpc(policy, Options(1.5, 0.05, 0.2, true));
  const Eigen::Vector3d x0(1.0, -0.5, 0.25);
  mpc.Reset(x0);
  mpc.WaitForPlans();
  // Reset made 1 + N1 calls (the plan from x0, then the first mouth's); the
  // next Boundary starts N plans, and the second of those throws.
  policy.ThrowAt(policy.calls() + 2);
  const BoundaryRecord first = mpc.Boundary(mpc.predicted());
  ASSERT_FALSE(first.violation);
  const NominalPlan applied = mpc.current_plan();
  const double t0 = mpc.horizon_start();
  EXPECT_THROW(mpc.WaitForPlans(), std::runtime_error);
  // Kept: every Boundary throws it and changes nothing.
  for (int i = 0; i < 2; ++i) {
    try {
      mpc.Boundary(mpc.predicted());
      ADD_FAILURE() << "the background error was lost";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("planned failure"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(mpc.records().size(), 1u);
  EXPECT_EQ(mpc.horizon_start(), t0);
  ExpectSamePlan(applied, mpc.current_plan(), "after the error");
  EXPECT_EQ(mpc.Control(t0, x0), inner.Control(applied, 0.0, x0));
  // Reset starts afresh.
  policy.ThrowAt(0);
  mpc.Reset(x0);
  EXPECT_EQ(mpc.Boundary(mpc.predicted()).k, 1);
  // Synchronous plans: the same failure leaves the Boundary that computes them.
  RobustCoverMpc sync(policy, Options(1.5, 0.05, 0.2, false));
  sync.Reset(x0);
  policy.ThrowAt(policy.calls() + 2);
  EXPECT_THROW(sync.Boundary(sync.predicted()), std::runtime_error);
}

TEST(AsyncPlansConcurrency, ResetAndDestructionJoinUnfinishedPlans) {
  const System sys = MakeFixedAutoDiffSystem<3, 3>("linear", Linear<3>{0.5}, 0.2);
  FeedbackPolicy inner(sys, MakeFixedAutoDiffMap<3, 3>(Gain<3>{2.0}), 0.001);
  const Eigen::Vector3d x0(1.0, -0.5, 0.25);
  std::vector<BoundaryRecord> reference;
  {
    RobustCoverMpc sync(inner, Options(1.5, 0.05, 0.2, false));
    sync.Reset(x0);
    for (int k = 0; k < 3; ++k) reference.push_back(sync.Boundary(sync.predicted()));
  }
  for (int trial = 0; trial < 3; ++trial) {
    RobustCoverMpc mpc(inner, Options(1.5, 0.05, 0.2, true));
    mpc.Reset(x0);
    mpc.Boundary(mpc.predicted());
    mpc.Reset(x0);  // while the second boundary's plans may still run
    for (int k = 0; k < 3; ++k)
      ExpectSameRecord(reference[static_cast<std::size_t>(k)], mpc.Boundary(mpc.predicted()));
  }  // each destroyed with its plans possibly unfinished
}

TEST(AsyncPlansOcp, ClosedLoopMatchesSynchronousFor4DDoubleIntegrators) {
  InputBounds b;
  b.lower = Eigen::VectorXd::Constant(2, -2.0);
  b.upper = Eigen::VectorXd::Constant(2, 2.0);
  const System sys =
      MakeFixedAutoDiffSystem<4, 2>("double integrators", DoubleIntegrators{}, 0.05, b);
  OcpOptions oo;
  oo.horizon = 0.5;
  oo.intervals = 5;
  oo.state_weight = Eigen::VectorXd::Ones(4);
  oo.input_weight = Eigen::VectorXd::Constant(2, 0.1);
  OcpPolicy policy(sys, oo);
  const Perturbation g = RandomAdmissiblePerturbation(4, 0.05, 1.0, 5, 2);
  RobustCoverMpcOptions o = Options(1.0, 0.02, 0.1, false);
  o.horizon = 0.5;
  ClosedLoopOptions lo;
  lo.horizons = 4;
  const ClosedLoopResult r = CompareModes(policy, o, g, Eigen::Vector4d(0.5, 0.0, -0.3, 0.1), lo);
  ASSERT_EQ(r.boundaries.size(), 4u);
  EXPECT_GT(r.boundaries.back().n_centers, 1);
  EXPECT_EQ(r.violations, 0);
}

}  // namespace async_plans_test
}  // namespace spherecover::mpc
