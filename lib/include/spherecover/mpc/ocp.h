// Copyright 2026 The spherecover Authors.
/// \file
/// The finite-horizon optimal control problem (3) of the paper, solved by
/// multiple shooting with Ceres, as a NominalPolicy (docs/mpc.md,
/// "Nominal policies").
///
/// The problem. From x(0) = x0 minimise, over the input u(.) on [0, T],
///   J_T(x0, u) = int_0^T q(x(t), u(t)) dt + V(x(T))                     (3)
/// subject to the nominal dynamics xdot = f(x, u) of (1) and the input
/// bounds of the System. V >= 0 approximates the tail of (2): a control
/// Lyapunov function compatible with q in the sense of (4), or the
/// navigation function phi of Sec. V (sphere_world.h), whose level sets
/// keep the nominal trajectory away from the obstacles.
///
/// The discretisation (what is actually minimised). The horizon is split
/// into K intervals of length h = T / K with knots t_i = i h. The input is
/// piecewise constant, u(t) = u_i on [t_i, t_{i+1}). The flow over one
/// interval, Phi(x_i, u_i), is `substeps` steps of classical RK4 of length
/// h / substeps with u_i held. The integral of q is the trapezoidal rule on
/// the knots, exact in u because u is constant on each interval:
///   J_h = sum_{i=0}^{K-1} (h/2) [ q(x_i, u_i) + q(x_{i+1}, u_i) ] + w V(x_K),
/// with q(x, u) = |x - x_ref|_Q^2 + |u|_R^2 (Q, R diagonal) or
/// q(x, u) = |r(x, u)|^2 for a user residual r. The variables are the knot
/// states x_1..x_K and the inputs u_0..u_{K-1} (x_0 = x0 is fixed); the
/// shooting defects d_i = x_{i+1} - Phi(x_i, u_i), i = 0..K-1, must vanish,
/// and lower <= u_i <= upper componentwise.
///
/// The solver. Ceres minimises sums of squares but has no equality
/// constraints, so the defects are enforced by an augmented-Lagrangian outer
/// loop. Each round minimises, with Levenberg-Marquardt,
///   J_h + sum_i lambda_i' d_i + (rho / 2) sum_i |d_i|^2
/// (the defects as residuals sqrt(rho) (d_i + lambda_i / rho)); then
/// lambda_i += rho d_i (Hestenes-Powell), and rho grows by `penalty_growth`
/// when the largest defect fell by less than a factor 4. The loop stops
/// when max_i |d_i|_inf <= defect_tolerance, the bounds' active set did not
/// change and the last round converged; the summary reports that final
/// defect. The first multipliers are the costate of the initial guess (the
/// backward recursion lambda_{K-1} = -dJ_h/dx_K, lambda_{i-1} = Phi_x(x_i,
/// u_i)' lambda_i - dJ_h/dx_i, which makes the Lagrangian stationary in the
/// states), so a good initial guess needs one or two rounds. The Jacobians
/// of Phi are exact: the chain rule through the RK4 stages and substeps
/// from the System's df/dx and df/du (the System is type-erased, so Jets of
/// the user functor are not available here; autodiff.h supplies f's
/// Jacobian exactly). The input bounds are handled by an active set around
/// the rounds (OcpBoundHandling::kActiveSet), not by Ceres' parameter
/// bounds, which stall on this problem (OcpBoundHandling says why).
///
/// The terminal cost as least squares. Ceres needs residuals r with
/// |r|^2 / 2 = w V, and Gauss-Newton models the Hessian of w V by J'J, so
/// the form of r matters:
///  - terminal_residual r_V with V = |r_V|^2: exact for a quadratic CLF
///    V = |x|_P^2 with r_V = P^(1/2) x.
///  - terminal_residual = RadialResidual(V, x*) for any V >= 0 with V(x*) =
///    0 (the recommended form for the navigation function): r = (x - x*)
///    sqrt(V / |x - x*|^2) has a full-rank Jacobian and is smooth at the
///    goal, where sqrt(V) has a cone.
///  - terminal_cost V: r = sqrt(2 w (V + offset)). Its square is 2 w V plus
///    a constant, so the minimiser is unchanged, and the small offset keeps
///    r differentiable where V = 0 (sqrt(V) has the 0/0 Jacobian
///    grad V / (2 sqrt V) there). Its Gauss-Newton Hessian
///    w grad V grad V' / (2 (V + offset)) is rank one: for V = |x|_P^2 it
///    equals the true Hessian 2 w P along grad V but misses the transverse
///    curvature, and near V's minimum sqrt(V) is a cone. It converges, but
///    slowly: 5 to 15 times the iterations of the full-rank forms on the
///    problems of tests/mpc/ocp_test.cc (70 against 5 for the double
///    integrator with the Cholesky form, 74 against 10 for the paper's
///    example with the radial form), which asserts the gap.
///
/// Warm start. With a previous plan, the inputs are the previous inputs
/// shifted by the elapsed time s (options.warm_shift, or, when that is
/// negative, the time at which the previous nominal trajectory passes
/// closest to x0, which is delta for the controller of robust_cover_mpc.h),
/// sampled at the new interval midpoints and padded with the last input
/// beyond the previous plan's end; the states are the rollout of those
/// inputs from x0 (so the guess has no defects), or the shifted previous
/// states if that rollout is not finite. Without a previous plan (a cold
/// start) the inputs are options.initial_input (default 0) clamped to the
/// bounds and the states are its rollout.
///
/// Thread safety: an OcpPolicy is immutable after construction; Plan() and
/// Solve() build their own Ceres problem and may be called from many threads
/// at once (each Ceres solve uses one thread). The System's maps must be
/// safe to call concurrently (system.h).
#ifndef SPHERECOVER_MPC_OCP_H_
#define SPHERECOVER_MPC_OCP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/system.h"

namespace spherecover::mpc {

/// The linear solver of each Levenberg-Marquardt step. Both solve the
/// normal equations; the Jacobian of multiple shooting is block banded
/// (interval i couples x_i, u_i, x_{i+1}), so the sparse factorisation
/// costs O(K (n + m)^3) against O(K^3 (n + m)^3) dense.
enum class OcpLinearSolver {
  kAuto,    ///< kDense up to OcpOptions::dense_max_variables variables, else kSparse
  kDense,   ///< Ceres DENSE_NORMAL_CHOLESKY (Eigen)
  kSparse,  ///< Ceres SPARSE_NORMAL_CHOLESKY with SuiteSparse (CHOLMOD)
};
/// "auto", "dense" or "sparse"; "?" for an invalid value.
const char* ToString(OcpLinearSolver solver);

/// How the input bounds are enforced.
enum class OcpBoundHandling {
  /// A primal-dual active set (Hintermueller, Ito & Kunisch 2003) around
  /// the augmented-Lagrangian rounds: an input component is held at its
  /// bound (a Ceres SubsetManifold) while the Lagrangian gradient pushes it
  /// out of the box and released when it points inwards; a free component
  /// that leaves the box during a round is clamped and held. Every round is
  /// then a smooth unbounded problem. If a held set recurs (the set cycles,
  /// as it did on the paper's example with |u_j| <= 0.1, where the released
  /// inputs jump to the far unconstrained minimum), the released components
  /// get a quadratic penalty outside the box for the rest of the solve,
  /// which ends the cycle at the price of more iterations. The returned
  /// inputs are inside the box exactly; f may be evaluated outside the box
  /// during a round.
  kActiveSet,
  /// Ceres parameter bounds. Ceres then follows every step with a projected
  /// line search (its own source calls it "incorrect and not terribly
  /// effective", ceres-solver issue #187), which stalls when an input at a
  /// bound and the states it drives move together: on the bounded double
  /// integrator of tests/mpc/ocp_test.cc (|u| <= 0.4 from (1, 0.8)) it
  /// stopped after 1015 iterations at J_h = 18.2, against 11.57 in 13
  /// iterations with kActiveSet. Kept for comparison.
  kCeresParameterBounds,
};
/// "active set" or "Ceres parameter bounds"; "?" for an invalid value.
const char* ToString(OcpBoundHandling handling);

/// How OcpPolicy::PlanMany computes the N plans of one mouth (the
/// controller's plans from every cover centre, robust_cover_mpc.h).
enum class OcpMouthPlans {
  /// One full solve per centre, each warm-started from the previous plan.
  kFullSolves,
  /// One full solve at the hub (the predicted mouth centre), then, per
  /// centre, the Gauss-Newton tangential predictor of that solution (the
  /// neighbouring-extremal feedback of the linear-quadratic model around
  /// it, as in the real-time iteration of Diehl, Bock & Schloeder 2005;
  /// OcpPolicy::SolveMany says how it is checked), and a full solve for
  /// every centre whose prediction is refused.
  kSensitivity,
};
/// "full solves" or "sensitivity"; "?" for an invalid value.
const char* ToString(OcpMouthPlans plans);

/// The discretisation, cost and solver settings of the OCP (3) (header
/// comment). Validated against a system by OcpPolicy and OcpTranscription.
struct OcpOptions {
  /// T of (3), seconds, finite and > 0. With `intervals` it fixes the
  /// shooting step h = horizon / intervals. Plan(x0, horizon', warm) solves
  /// (3) over the horizon' it is given (the controller's prediction
  /// horizon), with K' = ceil(horizon' / h) intervals of length horizon' /
  /// K', so K' = intervals when horizon' = horizon. 1 s is ten of the
  /// paper's control horizons (delta = 0.1 s).
  double horizon = 1.0;
  /// K, the number of shooting intervals over `horizon`, >= 1. Ten intervals
  /// of 0.1 s put a knot at every control-horizon boundary of Sec. V, so a
  /// warm start shifted by delta is an exact shift by one interval.
  int intervals = 10;
  /// RK4 steps per interval, >= 1. One is exact for the paper's single
  /// integrator (and for any f linear in x with constant u up to 4th order).
  int substeps = 1;

  /// The running cost q(x, u) = |x - x_ref|_Q^2 + |u|_R^2 with diagonal
  /// Q = diag(state_weight) and R = diag(input_weight), entries finite and
  /// >= 0. An empty vector means a zero weight (no such term); x_ref empty
  /// means the origin (the paper's goal).
  ///@{
  Eigen::VectorXd state_weight;
  Eigen::VectorXd state_reference;
  Eigen::VectorXd input_weight;
  ///@}
  /// Alternatively q(x, u) = |r(x, u)|^2 for a map r: R^(n+m) -> R^p
  /// (p >= 1) of (x, u) concatenated. When set, state_weight, input_weight
  /// and state_reference must be empty.
  DifferentiableMap running_residual;

  /// V of (3): a map R^n -> R with V >= 0 (a CLF or the navigation function,
  /// e.g. NavigationFunctionMap of sphere_world.h), least-squares residual
  /// sqrt(2 w (V + terminal_offset)); see the header comment, which
  /// recommends terminal_residual = RadialResidual(V, goal) instead.
  DifferentiableMap terminal_cost;
  /// Or V = |r_V(x)|^2 for a map r_V: R^n -> R^p (p >= 1): exact
  /// Gauss-Newton for a quadratic V with r_V = P^(1/2) x, and full rank for
  /// RadialResidual. At most one of terminal_cost and terminal_residual may
  /// be set; with neither there is no terminal cost.
  DifferentiableMap terminal_residual;
  /// w, the weight of V, finite and >= 0.
  double terminal_weight = 1.0;
  /// The offset under the square root of the scalar terminal residual,
  /// finite and > 0. 1e-12 is far below any cost that matters (J_h changes
  /// by the constant w * offset only) yet keeps 1 / sqrt(V + offset) finite.
  double terminal_offset = 1e-12;

  /// Levenberg-Marquardt iterations per augmented-Lagrangian round, >= 1.
  /// The rounds of a converged solve take 1-10 each on the paper's example.
  int max_iterations = 100;
  /// Augmented-Lagrangian rounds, >= 1. With costate multipliers the tests
  /// converge in 1-3 rounds without active bounds and in up to 9 while the
  /// active set settles; 30 leaves room for rho to grow from 1e4 to
  /// max_penalty as well.
  int max_outer_iterations = 30;
  /// The solve has converged when max_i |d_i|_inf <= defect_tolerance (state
  /// units), finite and > 0. 1e-8 is far below the tube radii of interest
  /// (eps = 0.0117 in Sec. V) and reachable in double precision.
  double defect_tolerance = 1e-8;
  /// Ceres' stopping rules for each round (Solver::Options of the same
  /// names), finite and >= 0. Tighter than Ceres' defaults (1e-6, 1e-10,
  /// 1e-8) so that an inner solve is accurate to well below the defect
  /// tolerance.
  ///@{
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;
  ///@}
  /// rho of the first round, finite and > 0; the growth factor, finite and
  /// > 1; the cap, finite and >= initial_penalty. With costate multipliers
  /// and costs of order 1 (the tests, Sec. V), rho = 1e4 leaves first-round
  /// defects of ~1e-4 times the multiplier error, so 2-3 rounds reach 1e-8;
  /// 1e3 needed 3-5 rounds, and 1e5 made the rounds stiffer without saving
  /// one (measured on tests/mpc/ocp_test.cc's problems).
  ///@{
  double initial_penalty = 1e4;
  double penalty_growth = 10.0;
  double max_penalty = 1e10;
  ///@}
  /// Ceres' initial trust-region radius (Solver::Options), finite and > 0.
  /// Each round is nearly linear least squares for smooth f, so a radius
  /// far above Ceres' default 1e4 (Levenberg-Marquardt damping 1e-8) makes
  /// the first steps Gauss-Newton steps: the paper's cold solve took 77
  /// iterations at 1e4 and 10 at 1e8; a bad step is rejected and the radius
  /// shrinks geometrically.
  double initial_trust_region_radius = 1e8;

  /// See OcpBoundHandling.
  OcpBoundHandling bound_handling = OcpBoundHandling::kActiveSet;

  /// kAuto uses the dense solver up to dense_max_variables = K (n + m)
  /// variables (>= 0) and SuiteSparse above. 32 is the measured crossover
  /// (benchmark mpc/ocp_solver, docs/benchmarks.md section mpc): CPU time
  /// per Levenberg-Marquardt iteration, dense against sparse, 21 vs 26 us at
  /// 15 variables, 63 vs 46 us at 40 (the size of the paper's example), 134
  /// vs 70 us at 60 and 3.4 ms vs 0.14 ms at 120 (a profile of the last is
  /// dominated by page faults: the dense matrices are allocated afresh).
  /// Ceres' DENSE_QR was 2-3 times slower than the dense normal equations.
  ///@{
  OcpLinearSolver linear_solver = OcpLinearSolver::kAuto;
  int dense_max_variables = 32;
  ///@}

  /// The cold-start input (clamped to the bounds), size m, finite; empty
  /// means zero.
  Eigen::VectorXd initial_input;
  /// The shift of a warm start, seconds: the previous plan's time that the
  /// new plan's t = 0 corresponds to. Negative (the default) infers it as the
  /// time at which the previous trajectory passes closest to x0. Not NaN.
  double warm_shift = -1.0;

  /// How PlanMany plans from the centres of one mouth (OcpMouthPlans). The
  /// default keeps one full solve per centre, whose plans do not depend on
  /// the other centres.
  OcpMouthPlans mouth_plans = OcpMouthPlans::kFullSolves;
  /// A predicted plan is refused, and the centre solved in full, when its
  /// cost J_h differs from the cost the linear-quadratic model predicts
  /// for that start by more than predictor_tolerance max(|J_h|, |J_model|)
  /// + 1e-12 (OcpPolicy::SolveMany); finite and > 0. The model error is of
  /// third order in the distance to the hub, so 1e-3 refuses a prediction
  /// only where the model has stopped describing the problem (a start far
  /// from the hub, strong curvature of f); it bounds a disagreement, not
  /// the suboptimality itself, which is of second order in that error.
  double predictor_tolerance = 1e-3;

  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range or a map or vector has the wrong
  /// dimensions for `system`.
  bool IsValid(const System& system, std::string* why) const;
};

/// V = |r(x)|^2 with the radial residual
///   r(x) = (x - goal) sigma(x),  sigma = sqrt(V(x) / |x - goal|^2),
/// for a map V: R^n -> R with V >= 0 and V(goal) = 0. Its Jacobian
/// sigma I + (x - goal) grad sigma', grad sigma = (grad V - 2 sigma^2
/// (x - goal)) / (2 sigma |x - goal|^2), needs only grad V and has full
/// rank. r is smooth wherever V / |x - goal|^2 is: for the navigation
/// function of sphere_world.h sigma^2 = (gamma^kappa + beta)^(-1/kappa),
/// smooth up to the goal, and for any V with a positive-definite Hessian at
/// the goal. The rounding error of grad sigma grows like eps / |x - goal|,
/// but (x - goal) grad sigma' stays accurate to O(eps). At x = goal exactly
/// (|x - goal|^2 < 1e-24) r = 0 and the Jacobian is sigma I with sigma
/// taken 1e-6 away along the first axis. Throws InvalidArgumentError if V
/// is not a map R^n -> R or goal is not finite of size n. The map holds a
/// copy of V and is as thread-safe as V. For an anisotropic quadratic V,
/// sigma depends on the direction of x - goal and is not smooth at the
/// goal; use the Cholesky factor as terminal_residual there (the double
/// integrator of tests/mpc/ocp_test.cc: 47 iterations radial, 5 Cholesky).
DifferentiableMap RadialResidual(DifferentiableMap V, Eigen::VectorXd goal);

/// The running residual r(x, u) = [r_1(x); ...; r_k(x); diag(input_weight)^(1/2) u]
/// of OcpOptions::running_residual, so that
///   q(x, u) = sum_j |r_j(x)|^2 + |u|_R^2,  R = diag(input_weight),
/// from state-only residuals r_j: R^n -> R^(p_j) (for instance sqrt(w)
/// RadialResidual(phi, goal), whose square is w phi, or
/// ClearancePenaltyResidual of sphere_world.h) and the diagonal input
/// weight of OcpOptions::input_weight. This is how the obstacle-aware OCP of
/// the paper's example (docs/mpc.md, Sec. IV) puts the obstacles into q.
/// The Jacobian is block diagonal: the r_j's Jacobians in the x columns and
/// sqrt(R) in the u columns. input_weight may be empty (no input term).
/// Throws InvalidArgumentError (naming the argument and value) if a state
/// residual is not set, the state residuals do not all map R^n -> R^p_j
/// with the same n >= 1 and p_j >= 1, input_dim < 0, input_weight is
/// neither empty nor of size input_dim with finite entries >= 0, or the
/// result would have no entries. Holds copies of the maps and is as
/// thread-safe as they are.
DifferentiableMap StackedRunningResidual(const std::vector<DifferentiableMap>& state_residuals,
                                         int input_dim,
                                         const Eigen::VectorXd& input_weight = Eigen::VectorXd());

/// An initial guess for the OCP of a system whose input is its velocity
/// (xdot = u, the paper's single integrator): the path x0 -> waypoints[0]
/// -> ... -> waypoints.back() traversed at constant speed over [0, horizon]
/// and sampled at `intervals` equal steps; input i is (p(t_{i+1}) - p(t_i))
/// / h clamped to `bounds` (so a path too long for the bounds is followed
/// more slowly and ends short of its last waypoint), and the states are the
/// rollout x_{i+1} = x_i + h u_i of those inputs. Pass it as the `warm` plan
/// of OcpPolicy::Solve with OcpOptions::warm_shift = 0: the solver then
/// rolls its inputs out through the true system, so for other systems it is
/// only a guess of the inputs. It serves a local solver that needs to be
/// told on which side of an obstacle to pass (the Jacobian of
/// ClearancePenaltyResidual vanishes on a path through an obstacle's
/// centre). Throws InvalidArgumentError if x0 is empty or not finite, a
/// waypoint has another size or is not finite, waypoints is empty, horizon
/// is not finite and > 0, intervals < 1, or bounds has the wrong size.
NominalPlan VelocityPolylineGuess(const Eigen::VectorXd& x0,
                                  const std::vector<Eigen::VectorXd>& waypoints, double horizon,
                                  int intervals, const InputBounds& bounds = InputBounds());

/// The outcome of one OCP solve (CONTRIBUTING.md, "Results and outcomes").
struct OcpSummary {
  /// Why the solve stopped.
  enum class Termination {
    kConverged,      ///< defects <= tolerance and the last round converged
    kNoConvergence,  ///< defects <= tolerance, but the last round hit max_iterations
    kDefectNotMet,   ///< max_outer_iterations rounds without reaching the defect tolerance
    kFailure,        ///< Ceres failed or the iterate became non-finite
    kNoInputs,       ///< input_dim = 0: the plan is the rollout, nothing to optimise
  };
  Termination termination = Termination::kFailure;  ///< see Termination
  double cost = 0.0;                                ///< J_h at the returned plan (no penalty terms)
  double initial_cost = 0.0;                        ///< J_h at the initial guess
  double max_defect = 0.0;                          ///< max_i |d_i|_inf at the returned plan
  double initial_defect = 0.0;                      ///< max_i |d_i|_inf at the initial guess
  int intervals = 0;                                ///< K of this solve
  int variables = 0;                                ///< K (n + m)
  int outer_iterations = 0;                         ///< augmented-Lagrangian rounds
  int iterations = 0;              ///< Levenberg-Marquardt iterations over all rounds
  double final_penalty = 0.0;      ///< rho of the last augmented-Lagrangian round
  int active_bounds = 0;           ///< input components at a bound at the solution
  bool active_set_cycled = false;  ///< the bound penalty of OcpBoundHandling::kActiveSet was needed
  bool warm_started = false;       ///< a previous plan was used as the initial guess
  double warm_shift = 0.0;         ///< the shift used (seconds), when warm started
  OcpLinearSolver linear_solver = OcpLinearSolver::kDense;  ///< the one used
  std::string ceres_termination;  ///< e.g. "CONVERGENCE: Function tolerance reached. ..."
  double solve_seconds = 0.0;     ///< wall-clock time of the solve
  /// "ocp: converged, J = 0.1234, max defect 3.1e-11, 3 rounds / 9 iterations,
  ///  dense, warm, 0.35 ms".
  std::string BriefReport() const;
};
/// "converged", "no convergence", "defect tolerance not met", "failure" or
/// "no inputs (rollout)"; "?" for an invalid value.
const char* ToString(OcpSummary::Termination termination);

/// The outcome of OcpPolicy::SolveMany: how the N plans of one mouth were
/// made.
struct OcpMouthSummary {
  OcpMouthPlans mouth_plans = OcpMouthPlans::kFullSolves;  ///< the mode used
  /// The solve at the hub (kSensitivity only).
  OcpSummary hub;
  /// Empty when the predictor was built; otherwise why every centre was
  /// solved in full ("the solve at the hub did not converge: ...", "the
  /// input Hessian of interval 3 is not positive definite on the free
  /// inputs").
  std::string predictor_unavailable;
  int predicted = 0;    ///< plans taken from the predictor
  int full_solves = 0;  ///< centres solved in full (refused predictions and kFullSolves)
  /// Of the full solves, those that followed a refused prediction, by
  /// reason: the model error exceeded the tolerance, a free input crossed
  /// its bound (the active set changed), or the rollout was not finite.
  ///@{
  int refused_model_error = 0;
  int refused_bounds = 0;
  int refused_not_finite = 0;
  ///@}
  /// The largest relative model error |J_h - J_model| / max(|J_h|,
  /// |J_model|) among the accepted predictions (0 if none).
  double max_model_error = 0.0;
  double hub_seconds = 0.0;  ///< wall-clock time of the hub solve and the predictor's build
  double seconds = 0.0;      ///< wall-clock time of the whole call
};

/// The discretised problem of the header comment for one horizon: the
/// flow Phi with its exact Jacobians, the cost J_h, the defects and the
/// initial guess. OcpPolicy solves it with Ceres; it is public so that
/// other solvers (the Ipopt comparison in apps/bench/mpc_bench.cc) and the
/// tests use exactly the same discretisation. Immutable; thread-safe.
/// Vectors of knots: states has K + 1 entries x_0..x_K, inputs K entries
/// u_0..u_{K-1} (a longer inputs vector is accepted and its tail ignored).
class OcpTranscription {
 public:
  /// Throws InvalidArgumentError if the options are invalid for the system
  /// (the message names the field) or horizon is not finite and > 0.
  OcpTranscription(System system, OcpOptions options, double horizon);

  /// The system, the options and the horizon given to the constructor; the
  /// number of intervals K' = ceil(horizon / h) and the step horizon / K'
  /// (h = options.horizon / options.intervals, see OcpOptions::horizon); and
  /// the number of optimisation variables K' (n + m).
  ///@{
  const System& system() const { return system_; }
  const OcpOptions& options() const { return options_; }
  double horizon() const { return horizon_; }
  int intervals() const { return intervals_; }
  double step() const { return step_; }
  int num_variables() const { return intervals_ * (system_.state_dim() + system_.input_dim()); }
  ///@}
  /// p, the dimension of the running residual r(x, u) (0 if q = 0).
  int running_residual_dim() const;

  /// Phi(x, u): the state after one interval; J_x_out = dPhi/dx (n x n) and
  /// J_u_out = dPhi/du (n x m) when not null.
  Eigen::VectorXd Step(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       Eigen::MatrixXd* J_x_out = nullptr,
                       Eigen::MatrixXd* J_u_out = nullptr) const;
  /// r(x, u) with q = |r|^2, and its Jacobians (p x n, p x m).
  Eigen::VectorXd RunningResidual(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                  Eigen::MatrixXd* J_x_out = nullptr,
                                  Eigen::MatrixXd* J_u_out = nullptr) const;
  /// w V(x) (0 without a terminal cost) and its gradient.
  double TerminalCost(const Eigen::VectorXd& x, Eigen::VectorXd* gradient = nullptr) const;
  /// (h/2) [q(x_i, u_i) + q(x_next, u_i)], one term of J_h, with gradients.
  double StageCost(const Eigen::VectorXd& x_i, const Eigen::VectorXd& u_i,
                   const Eigen::VectorXd& x_next, Eigen::VectorXd* grad_x_i = nullptr,
                   Eigen::VectorXd* grad_u_i = nullptr,
                   Eigen::VectorXd* grad_x_next = nullptr) const;
  /// J_h of the header comment.
  double Cost(const std::vector<Eigen::VectorXd>& states,
              const std::vector<Eigen::VectorXd>& inputs) const;
  /// d_i = x_{i+1} - Phi(x_i, u_i), i = 0..K-1.
  std::vector<Eigen::VectorXd> Defects(const std::vector<Eigen::VectorXd>& states,
                                       const std::vector<Eigen::VectorXd>& inputs) const;
  /// max_i |d_i|_inf, the convergence measure of OcpOptions::defect_tolerance.
  double MaxDefect(const std::vector<Eigen::VectorXd>& states,
                   const std::vector<Eigen::VectorXd>& inputs) const;
  /// Everything a first-order NLP solver needs at (states, inputs), in one
  /// pass: J_h, its gradient in every knot state (grad_states[0] belongs to
  /// the fixed x_0) and input, the defects d_i and their Jacobians
  /// A_i = dPhi/dx (x_i, u_i), B_i = dPhi/du (x_i, u_i) (so dd_i/dx_i = -A_i,
  /// dd_i/du_i = -B_i, dd_i/dx_{i+1} = I). Reuses the storage of *out.
  struct Linearization {
    double cost = 0.0;                         ///< J_h
    std::vector<Eigen::VectorXd> grad_states;  ///< K + 1
    std::vector<Eigen::VectorXd> grad_inputs;  ///< K
    std::vector<Eigen::VectorXd> defects;      ///< K
    /// A_i = dPhi/dx and B_i = dPhi/du at (x_i, u_i), K each.
    ///@{
    std::vector<Eigen::MatrixXd> A, B;  ///< K each
    ///@}
  };
  /// Fills *out (not null) at (states, inputs); see Linearization.
  void Linearize(const std::vector<Eigen::VectorXd>& states,
                 const std::vector<Eigen::VectorXd>& inputs, Linearization* out) const;
  /// The initial guess of the header comment (warm if `warm` is not null).
  /// Returns the warm shift used (0 for a cold start). Throws
  /// InvalidArgumentError if x0 has the wrong size or is not finite, or warm
  /// has no states or states/inputs of the wrong sizes.
  double InitialGuess(const Eigen::VectorXd& x0, const NominalPlan* warm,
                      std::vector<Eigen::VectorXd>* states,
                      std::vector<Eigen::VectorXd>* inputs) const;
  /// The NominalPlan of knots (times t_i, inputs padded with u_{K-1}).
  NominalPlan MakePlan(const std::vector<Eigen::VectorXd>& states,
                       const std::vector<Eigen::VectorXd>& inputs) const;

 private:
  System system_;
  OcpOptions options_;
  double horizon_ = 0.0;
  int intervals_ = 0;
  double step_ = 0.0;
};

/// The OCP (3) as a nominal policy. The plan's input is open loop and
/// piecewise constant; Control() returns it and ignores the measured state.
class OcpPolicy : public NominalPolicy {
 public:
  /// Throws InvalidArgumentError (naming the field and value) if the options
  /// are invalid for the system.
  OcpPolicy(System system, OcpOptions options, std::string name = "ocp");

  std::string name() const override { return name_; }
  const System& system() const override { return system_; }
  /// The options given to the constructor.
  const OcpOptions& options() const { return options_; }

  /// The plan of Solve(). cost = J_h; converged and termination from the
  /// summary (Ceres' termination reason and the final defect).
  NominalPlan Plan(const Eigen::VectorXd& x0, double horizon,
                   const NominalPlan* warm) const override;
  /// Solves (3) from x0 over [0, horizon] (warm-started from `warm` if not
  /// null) and fills *summary if not null. An OCP that does not converge is
  /// an outcome (summary and plan.converged), not an exception. Throws
  /// InvalidArgumentError if x0 has the wrong size or is not finite, horizon
  /// is not finite and > 0, or warm is malformed.
  NominalPlan Solve(const Eigen::VectorXd& x0, double horizon, const NominalPlan* warm,
                    OcpSummary* summary) const;
  /// plan.InputAt(t): the open-loop piecewise-constant input; x is ignored.
  Eigen::VectorXd Control(const NominalPlan& plan, double t,
                          const Eigen::VectorXd& x) const override;
  bool is_feedback() const override { return false; }

  /// SolveMany with options().mouth_plans, without the summary.
  std::vector<NominalPlan> PlanMany(const Eigen::VectorXd& hub, const Eigen::MatrixXd& starts,
                                    double horizon, const NominalPlan* warm,
                                    ThreadPool& pool) const override;
  /// The plans from every column of `starts` around `hub`
  /// (NominalPolicy::PlanMany), made as `how` says, with *summary (if not
  /// null) saying how.
  ///
  /// kSensitivity. Solve(hub, horizon, warm) gives the hub solution
  /// (xbar_i, ubar_i). Around it the problem is replaced by its
  /// Gauss-Newton linear-quadratic model: the defects linearised (A_i, B_i
  /// of Linearization), every least-squares residual of J_h linearised, the
  /// input components at a bound at the hub held there. A backward Riccati
  /// recursion of that model gives the feedback gains K_i, k_i of the
  /// neighbouring optimal inputs and the model's optimal cost
  /// J_model(x0) = J_hub + dV + p_0'(x0 - hub) + (x0 - hub)' P_0 (x0 -
  /// hub) / 2. For linear f and quadratic q and V the model is the problem
  /// itself, and the prediction is its solution. The plan from a start s is
  /// the rollout through the true flow Phi of
  ///   u_i = ubar_i + K_i (x_i - xbar_i) + k_i,  x_0 = s,
  /// so its knots satisfy the dynamics exactly (no defect), its inputs are
  /// those the plant receives, and the tube of Theorem 1 holds around it as
  /// around any nominal plan: a predicted plan can cost more than the
  /// solve, never the guarantee. The prediction is refused, and s solved
  /// in full (as kFullSolves would solve it), when a free input leaves
  /// its bound, the rollout is not finite, or |J_h - J_model(s)| >
  /// options().predictor_tolerance max(|J_h|, |J_model|) + 1e-12. Where the
  /// hub solve does not converge or a reduced input Hessian is not
  /// positive definite (q without an input term and a singular B'PB),
  /// every start is solved in full and the summary says why. A start equal
  /// to the hub gets the hub's plan. The predictions and full solves run on
  /// `pool`; the hub solve on the calling thread. Cost: one solve, one
  /// O(K (n + m)^3) recursion, and per start one rollout with Jacobians of
  /// f, against N solves.
  ///
  /// kFullSolves: Solve(starts.col(j), horizon, warm) for every j, on pool.
  ///
  /// A predicted plan has converged = true and a termination naming the
  /// predictor and its model error; a full solve after a refused
  /// prediction says why in its termination. Throws what Solve throws, and
  /// InvalidArgumentError if hub or starts do not have n rows or are not
  /// finite.
  std::vector<NominalPlan> SolveMany(const Eigen::VectorXd& hub, const Eigen::MatrixXd& starts,
                                     double horizon, const NominalPlan* warm, ThreadPool& pool,
                                     OcpMouthPlans how, OcpMouthSummary* summary) const;

 private:
  System system_;
  OcpOptions options_;
  std::string name_;
};

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_OCP_H_
