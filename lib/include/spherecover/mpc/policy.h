// Copyright 2026 The spherecover Authors.
/// \file
/// Nominal receding-horizon policies (Sec. II-A and III of the paper).
///
/// A policy turns a start state into a NominalPlan: the nominal trajectory
/// xhat(t; x0) of (1) over a prediction horizon, and the input that produces
/// it. The controller (robust_cover_mpc.h) asks for one plan from every cover
/// centre during a control horizon and applies one of them in the next.
///
/// Two kinds (docs/mpc.md, "Nominal policies"):
///  - FeedbackPolicy: a state feedback law u = k(x), such as the paper's
///    u = -K grad phi. The closed loop xdot = f(x, k(x)) is the "f" of
///    Theorem 1, so its Lipschitz constant is that of x -> f(x, k(x)).
///  - OcpPolicy (ocp.h): the finite-horizon optimal control problem (3),
///    solved by multiple shooting; the input is open loop, piecewise
///    constant, and Theorem 1 uses the Lipschitz constant of f in x,
///    uniformly in u (Assumption 1).
#ifndef SPHERECOVER_MPC_POLICY_H_
#define SPHERECOVER_MPC_POLICY_H_

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "spherecover/mpc/system.h"

namespace spherecover {
class ThreadPool;
}  // namespace spherecover

namespace spherecover::mpc {

/// A nominal trajectory over [0, horizon] (time measured from the plan's
/// start). states[i] is xhat(times[i]); inputs[i] is the input held on
/// [times[i], times[i+1]) (the last one is repeated at the end).
struct NominalPlan {
  Eigen::VectorXd start;                ///< xhat(0), the state the plan starts from
  double horizon = 0.0;                 ///< T (s), > 0
  std::vector<double> times;            ///< knots, increasing from 0 to horizon
  std::vector<Eigen::VectorXd> states;  ///< xhat at each knot (size n each)
  std::vector<Eigen::VectorXd> inputs;  ///< input held from each knot (size m each)
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< J_T of (3) where defined
  /// False when an iterative solver stopped without meeting its tolerances
  /// (termination says why); always true for a feedback law.
  bool converged = true;
  std::string termination;     ///< why the solver stopped ("feedback law" for FeedbackPolicy)
  double solve_seconds = 0.0;  ///< wall-clock time of Plan()

  /// xhat(t) by linear interpolation between knots; t is clamped to
  /// [0, horizon]. Between knots the chord errs by h^2 |xhat''| / 8 (h the
  /// knot spacing), far more than RK4 on the same knots: where the state at
  /// a time that need not be a knot must be accurate, as for the centre of
  /// a tube mouth, use IntegratePlan.
  Eigen::VectorXd StateAt(double t) const;
  /// The input held at time t.
  Eigen::VectorXd InputAt(double t) const;
};

/// The nominal policy of the paper (Sec. II-A): plans the nominal
/// trajectory from a state and gives the input to apply along it. The
/// robust controller (robust_cover_mpc.h) runs one plan per cover centre.
/// Implementations: FeedbackPolicy (below) and OcpPolicy (ocp.h).
class NominalPolicy {
 public:
  virtual ~NominalPolicy() = default;
  /// A short name for reports and logs.
  virtual std::string name() const = 0;
  /// The nominal system the policy plans for.
  virtual const System& system() const = 0;
  /// The nominal plan from x0 over [0, horizon]. `warm` (may be null) is the
  /// previous plan, which an iterative solver shifts to start from.
  /// Thread-safe: the controller calls it from several threads at once.
  virtual NominalPlan Plan(const Eigen::VectorXd& x0, double horizon,
                           const NominalPlan* warm) const = 0;
  /// The input to apply at time t of a plan when the true state is x. A
  /// feedback law uses x; an open-loop plan ignores it.
  virtual Eigen::VectorXd Control(const NominalPlan& plan, double t,
                                  const Eigen::VectorXd& x) const = 0;
  /// True for a state-feedback law (Control depends on x), false for an
  /// open-loop plan; decides which Lipschitz constant Theorem 1 needs.
  virtual bool is_feedback() const = 0;
  /// The plans from every column of `starts` (n x N), the centres of one
  /// mouth cover around `hub` (the predicted mouth centre, Sec. III-B):
  /// element j is the plan from starts.col(j) over [0, horizon]. The
  /// controller calls this once per horizon, from one thread, for the N
  /// plans of the next boundary. The default calls Plan(starts.col(j),
  /// horizon, warm) for every j on `pool`; a policy whose plans from nearby
  /// starts share work overrides it (OcpPolicy with
  /// OcpMouthPlans::kSensitivity, ocp.h). Every plan must start at its
  /// column and cover [0, horizon], as Plan's do. Throws what Plan throws;
  /// InvalidArgumentError if hub or starts have the wrong number of rows.
  virtual std::vector<NominalPlan> PlanMany(const Eigen::VectorXd& hub,
                                            const Eigen::MatrixXd& starts, double horizon,
                                            const NominalPlan* warm, ThreadPool& pool) const;
};

/// The nominal state of a plan at one time, integrated to that time, with an
/// estimate of its integration error (IntegratePlan).
struct PlanState {
  double time = 0.0;      ///< t, in [0, plan.horizon]
  Eigen::VectorXd state;  ///< xhat(t), from the finer of the two integrations
  /// Estimated bound on |state - x(t)| (Euclidean), where x is the exact
  /// solution from plan.start: the step-doubling difference |x_h - x_{h/2}|
  /// plus a rounding term (docs/theory.md, "5a. The integration error in
  /// the boundary test"). An estimate, not a certificate: it holds when
  /// halving the step at least halves the error, which RK4 gives (by a
  /// factor 16) on a smooth field once the step resolves it. +infinity
  /// when the integration left the domain (state not finite).
  double error_bound = 0.0;
  int steps = 0;  ///< RK4 steps of the finer integration
};

/// The nominal state of `plan` at time t: the solution of
///   xhat' = f(xhat, u),  u = ClampInput(policy.Control(plan, s, xhat)),
///   xhat(0) = plan.start,
/// integrated with classical RK4 exactly to t, never interpolated between
/// knots. This is the nominal trajectory of Theorem 1 for the input the
/// true plant receives (a feedback law's closed loop, or an open-loop
/// plan's held inputs), so it is the right centre of the tube mouth at t.
///
/// The steps never cross a knot of the plan (where an open-loop input
/// switches; each stage on [t_i, t_{i+1}) asks Control for a time below
/// t_{i+1}) and are at most t / 4 long, so the estimate has at least four
/// steps to work with. The integration runs twice, on that grid (h) and
/// with every step halved (h/2); the result is the finer one, and its
/// error bound is |x_h - x_{h/2}| plus rounding (PlanState::error_bound).
/// Costs three times a plan's integration over [0, t].
///
/// Thread-safe if the policy's Control and the system are (policy.h,
/// system.h). Throws InvalidArgumentError if plan.start does not have the
/// system's dimension or is not finite, or t is not finite, negative or
/// beyond plan.horizon (by more than 1e-12 relative). Knot times outside
/// (0, t) or out of order are not breakpoints and are ignored.
PlanState IntegratePlan(const NominalPolicy& policy, const NominalPlan& plan, double t);

/// u = k(x): `law` maps R^n -> R^m (with its Jacobian, for the Lipschitz
/// constant of the closed loop). The input is clamped to the system's bounds.
/// Plans integrate the nominal closed loop with classical RK4 at `step`.
class FeedbackPolicy : public NominalPolicy {
 public:
  /// Throws InvalidArgumentError when the law's dimensions do not match the
  /// system or step is not finite and > 0.
  FeedbackPolicy(System system, DifferentiableMap law, double step, std::string name = "feedback");
  std::string name() const override { return name_; }
  const System& system() const override { return system_; }
  NominalPlan Plan(const Eigen::VectorXd& x0, double horizon,
                   const NominalPlan* warm) const override;
  Eigen::VectorXd Control(const NominalPlan& plan, double t,
                          const Eigen::VectorXd& x) const override;
  bool is_feedback() const override { return true; }

  /// The law k: R^n -> R^m given to the constructor (before clamping).
  const DifferentiableMap& law() const { return law_; }
  /// The closed-loop vector field x -> f(x, k(x)) with its Jacobian
  /// A + B dk/dx, the map whose Lipschitz constant Theorem 1 needs.
  DifferentiableMap ClosedLoop() const;

 private:
  System system_;
  DifferentiableMap law_;
  double step_;
  std::string name_;
};

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_POLICY_H_
