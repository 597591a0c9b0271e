// Copyright 2026 The spherecover Authors.
/// \file
/// Optimistic optimality, Definition 3 and (11) of the paper (Sec. IV):
///   J~*_T(x) = inf over u(.) and g(.) with |g| <= mu of J_T(x, u(.)),
/// the finite-horizon cost (3) when the uncertainty g of (5) is treated as a
/// second input that helps. It is the best case, so for the same
/// discretisation J~*_T <= J*_T (the nominal optimum, g = 0) <= the cost of
/// any realised g; Lemma 1 claims that with a navigation function V
/// satisfying (10) the optimistic trajectory is feasible (Definition 2).
///
/// How it is computed. The augmented system
///   f~(x, (u, w)) = f(x, u) + g(w)
/// has the input (u, w) in R^(m+n) and is solved as an ordinary OCP (ocp.h,
/// multiple shooting with Ceres) with the same running cost (q does not see
/// g) and terminal cost. The Euclidean ball |g| <= mu is not a box, so one
/// of three sets is used (OptimisticSet):
///  - kInscribedBox: g = w, |w_i| <= mu / sqrt(n). The box lies inside the
///    ball, so this is an inner approximation: its optimum is >= J~*_T (an
///    upper bound on the optimistic cost, still <= J*_T).
///  - kCircumscribedBox: g = w, |w_i| <= mu. The box contains the ball, so
///    its optimum is <= J~*_T (a lower bound; the g it finds may have
///    |g| up to mu sqrt(n), outside (6)).
///  - kSmoothBall: g = mu w / sqrt(1 + |w|^2), w unbounded. This maps R^n
///    onto the open ball exactly and smoothly, so the infimum is J~*_T
///    itself; when the best g lies on the sphere |g| = mu, |w| grows without
///    bound and the solver stops near it (within its tolerances), so the
///    value approaches J~*_T from above.
/// The nominal problem (g = 0) is solved first and the optimistic problem is
/// warm-started from its solution with g = 0 (a feasible point of every
/// set). "The true cost" is the cost, on the same knots and trapezoidal
/// rule, of the trajectory of the true plant (5) under the nominal plan's
/// open-loop input with the given Perturbation (Simulate, simulation.h):
/// what the closed loop actually pays over the horizon when it does not
/// replan. So the report shows the spread J~*_T <= J*_T vs. the realised
/// cost.
///
/// What it does and does not guarantee. The values are local optima of the
/// discretised problems (Ceres is a local solver); J~ <= J* is expected from
/// the warm start but is not a theorem of the solver (the augmented-
/// Lagrangian rounds may end slightly above their start within the defect
/// tolerance). J~*_T is a best case and is no bound on what the true loop
/// pays; Lemma 1 is checked along the optimistic knots (feasibility.h), and
/// its premise, V decreasing along the plan, by CheckDecreaseAlong below; it
/// is not proved. With V only as terminal cost the optimistic plan of the
/// paper's example crosses the obstacle; a clearance penalty in the running
/// cost (ClearancePenaltyResidual, sphere_world.h) keeps it feasible
/// (docs/mpc.md, Sec. IV).
///
/// Thread safety: the functions are reentrant.
#ifndef SPHERECOVER_MPC_OPTIMISTIC_H_
#define SPHERECOVER_MPC_OPTIMISTIC_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "spherecover/mpc/feasibility.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/system.h"

namespace spherecover::mpc {

/// How the uncertainty ball |g| <= mu of (6) is represented in the
/// optimistic OCP (header comment): the box inside it (an upper bound on
/// J~*_T), the box around it (a lower bound), or the smooth map of R^n onto
/// the open ball (J~*_T itself, approached from above).
enum class OptimisticSet { kInscribedBox, kCircumscribedBox, kSmoothBall };
/// "inscribed box", "circumscribed box" or "smooth ball" ("unknown" if
/// invalid).
const char* ToString(OptimisticSet set);

/// f~(x, (u, w)) = f(x, u) + g(w) with g(w) of the chosen set and bounds
/// (lower_u, -b) <= (u, w) <= (upper_u, b) for the boxes (b = mu / sqrt(n)
/// or mu; unbounded u gets +-inf), w unbounded for kSmoothBall. mu of the
/// result is 0 (g is now an input). Throws InvalidArgumentError if
/// system.mu() is 0 for a box set (the box would be empty of interior; use
/// the nominal system).
System OptimisticSystem(const System& system, OptimisticSet set);
/// g(w) for the set (w itself for the boxes).
Eigen::VectorXd OptimisticUncertainty(const Eigen::VectorXd& w, double mu, OptimisticSet set);

/// The nominal OCP options lifted to the augmented input: input_weight and
/// initial_input padded with zeros, a running_residual r(x, u) extended to
/// ignore w. Throws InvalidArgumentError if the options are invalid for
/// `system`.
OcpOptions OptimisticOcpOptions(const System& system, const OcpOptions& options);

/// The result of CompareOptimisticCost: the nominal, optimistic and true
/// costs of one horizon, the plans behind them and, with a world, their
/// feasibility (Lemma 1).
struct OptimisticComparison {
  OptimisticSet set = OptimisticSet::kInscribedBox;  ///< the set used
  /// J*_T (nominal, g = 0), J~*_T (optimistic), and the true cost (see the
  /// header comment); all J_h of ocp.h on the same knots.
  ///@{
  double nominal_cost = std::numeric_limits<double>::quiet_NaN();
  double optimistic_cost = std::numeric_limits<double>::quiet_NaN();
  double true_cost = std::numeric_limits<double>::quiet_NaN();
  ///@}
  /// The OCP summaries of the nominal and the optimistic solve.
  ///@{
  OcpSummary nominal_summary;
  OcpSummary optimistic_summary;
  ///@}
  NominalPlan nominal_plan;  ///< the nominal OCP's plan (g = 0)
  /// The optimistic plan on the augmented input (u, w); its states are the
  /// optimistic trajectory.
  NominalPlan optimistic_plan;
  /// g on each interval and the largest |g| (<= mu for the inscribed box and
  /// the ball, up to mu sqrt(n) for the circumscribed box).
  ///@{
  std::vector<Eigen::VectorXd> uncertainty;
  double max_uncertainty = 0.0;
  ///@}
  /// The true trajectory at the knots (under the nominal plan's input).
  std::vector<Eigen::VectorXd> true_states;
  SimulationResult true_run;  ///< the whole simulation of the true plant
  /// With a world: Definition 2 along each trajectory (Lemma 1 is the claim
  /// that optimistic_feasibility.feasible holds).
  ///@{
  bool has_world = false;
  FeasibilityMargin nominal_feasibility;
  FeasibilityMargin optimistic_feasibility;
  FeasibilityMargin true_feasibility;
  ///@}
  /// "J~* = 0.41 (inscribed box) <= J* = 0.47; true 0.49; optimistic feasible, margin 0.2".
  std::string BriefReport() const;
};

/// Solves the nominal OCP and the optimistic OCP from x0 over [0, horizon]
/// and simulates the true plant under the nominal input with `g`. world
/// (may be null) adds the feasibility checks. nominal_warm (may be null) is
/// the initial guess of the nominal solve (OcpPolicy::Solve's `warm`, shifted
/// by options.warm_shift), for instance VelocityPolylineGuess (ocp.h) to
/// choose the side on which the plan passes an obstacle; the optimistic
/// solve always starts from the nominal solution with g = 0. Throws
/// InvalidArgumentError as OcpPolicy and Simulate do, or if world's
/// dimension differs from the system's.
OptimisticComparison CompareOptimisticCost(const System& system, const OcpOptions& options,
                                           const Eigen::VectorXd& x0, double horizon,
                                           const Perturbation& g,
                                           OptimisticSet set = OptimisticSet::kInscribedBox,
                                           const SphereWorld* world = nullptr,
                                           const NominalPlan* nominal_warm = nullptr);

/// Lemma 1's premise, checked numerically: does V decrease along a plan's
/// trajectory? The proof of Lemma 1 (Sec. IV) argues that the optimal u*
/// of (11) makes V decrease along the optimal trajectory, so V(x(t)) never
/// exceeds V(x0) and the trajectory cannot reach the obstacles, where a
/// navigation function takes its maximum 1. Nothing in a solver enforces
/// that, so this measures it.
///
/// V is evaluated at the knots of `plan` and at points_per_interval - 1
/// equally spaced points on each chord between consecutive knots (the
/// polyline of CheckTrajectoryFeasibility, feasibility.h). For a system
/// whose flow under a constant input is a straight line (the single
/// integrator xdot = u + g of the paper's example, whose optimistic plan
/// holds u and g constant on each interval) that polyline is the trajectory
/// itself; otherwise it is the knots' interpolation. A value that is not
/// finite (V evaluated outside its domain, e.g. phi inside an obstacle)
/// counts as an increase to +infinity.
struct DecreaseCheck {
  /// Every step V(p_{k+1}) - V(p_k) between consecutive points is <=
  /// tolerance (and every value is finite).
  bool decreasing = false;
  /// The largest step V(p_{k+1}) - V(p_k) (+inf if a value is not finite),
  /// its time (the later point's) and the largest value of V along the
  /// polyline minus V at the start (<= 0 is what the proof's contradiction
  /// needs: V never exceeds V(x0)).
  ///@{
  double max_increase = -std::numeric_limits<double>::infinity();
  double max_increase_time = 0.0;
  double max_above_start = -std::numeric_limits<double>::infinity();
  ///@}
  double start_value = std::numeric_limits<double>::quiet_NaN();  ///< V(x(0))
  double end_value = std::numeric_limits<double>::quiet_NaN();    ///< V(x(T))
  int points = 0;                                                 ///< the points evaluated
  /// "V decreasing along 101 points: yes, largest step -1.2e-3 at t = 0.9 s,
  /// V from 0.93 to 0.002".
  std::string BriefReport() const;
};

/// See DecreaseCheck. Throws InvalidArgumentError if V is not a map R^n -> R
/// for the plan's state dimension n, the plan has no states or its times do
/// not match its states, points_per_interval < 1, or tolerance is NaN.
DecreaseCheck CheckDecreaseAlong(const NominalPlan& plan, const DifferentiableMap& V,
                                 int points_per_interval = 20, double tolerance = 0.0);

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_OPTIMISTIC_H_
