// Copyright 2026 The spherecover Authors.
/// \file
/// The simulation harness (docs/mpc.md, "The closed loop"): integrates the true
/// plant (5) of the paper,
///   xdot = f(x, u) + g(t, x, u),  u = control(t, x),
/// with an adaptive Dormand-Prince 5(4) stepper (Boost.Odeint
/// runge_kutta_dopri5 in a controlled stepper; Boost stays in the .cc), and
/// reports the largest |g| met, so that a caller can detect a violated
/// uncertainty assumption |g| <= mu (6) instead of trusting it.
///
/// Thread safety: Simulate is reentrant; it calls `control` and `g` from the
/// calling thread only. Perturbation fields returned by the factories below
/// are immutable and safe to call concurrently.
#ifndef SPHERECOVER_MPC_SIMULATION_H_
#define SPHERECOVER_MPC_SIMULATION_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "spherecover/mpc/system.h"

namespace spherecover::mpc {

/// An additive uncertainty g(t, x, u) of (5) with its claimed bound.
struct Perturbation {
  std::string name;  ///< for reports ("zero", "paper", "random", ...)
  /// The mu of (6) that the field is claimed to satisfy, |g| <= bound
  /// (Euclidean); each factory states where the claim holds.
  double bound = 0.0;
  /// A Lipschitz constant of g in x, where stated (NaN: not stated).
  double lipschitz = std::numeric_limits<double>::quiet_NaN();
  /// Must return a vector of the state dimension. Empty means g = 0.
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u)> g;
};

/// g = 0 (the nominal system (1)); bound 0.
Perturbation ZeroPerturbation();

/// The paper's Sec. V uncertainty, Delta = amplitude sin(x0 - x) componentwise
/// (amplitude 0.1 in the paper). Because |sin y| <= |y|,
/// |Delta| <= amplitude |x0 - x|, so bound = amplitude (the paper's
/// mu = 0.1) holds while |x - x0| <= 1; everywhere, |Delta| <= amplitude
/// sqrt(n). In the paper's world both points lie in the unit disk, so
/// |x - x0| can reach 2: Simulate's max_perturbation tells whether the
/// claim held on a run. Lipschitz constant in x: amplitude. Throws
/// InvalidArgumentError if x0 is empty or not finite, or amplitude is not
/// finite and >= 0.
Perturbation PaperPerturbation(const Eigen::VectorXd& x0, double amplitude = 0.1);

/// A random smooth field with |g| <= mu everywhere and Lipschitz constant in
/// x at most `lipschitz` (both provable, so the field is admissible for (6)):
///   g(t, x) = (mu / W) sum_k a_k v_k cos(w_k . x + nu_k t + phi_k),
///   W = sum_k a_k,
/// with `modes` terms, weights a_k uniform in [0.5, 1], directions v_k and
/// w_k / |w_k| uniform on the sphere, |w_k| = lipschitz / mu, time
/// frequencies nu_k uniform in [0, max(1, lipschitz / mu)] and phases phi_k
/// uniform in [0, 2 pi). Then |g| <= (mu / W) sum a_k = mu and
/// |dg/dx|_2 <= (mu / W) sum a_k |w_k| = lipschitz. The random directions
/// cancel partly, so |g| typically reaches a fraction of mu (about
/// 1 / sqrt(modes) on average, more at peaks); fewer modes give larger
/// excursions. g does not depend on u. Deterministic per seed
/// (std::mt19937_64, this library's own mappings). Throws
/// InvalidArgumentError if dim < 1, mu or lipschitz is not finite and >= 0,
/// or modes < 1.
Perturbation RandomAdmissiblePerturbation(int dim, double mu, double lipschitz, std::uint64_t seed,
                                          int modes = 6);

/// u(t, x). Called many times per step (every stage), so it must be a pure,
/// cheap function of its arguments. The result is clamped to the system's
/// input bounds before it enters f.
using ControlLaw = std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& x)>;

/// Tolerances, steps and output times of Simulate (Boost.Odeint
/// Runge-Kutta-Dormand-Prince 5(4) controlled stepper).
struct SimulationOptions {
  /// Error tolerances of the controlled stepper (odeint's default error
  /// checker: err_i <= abs_tol + rel_tol (|x_i| + dt |xdot_i|)). 1e-9 keeps
  /// the integration error far below the tube radii of interest (~1e-2)
  /// and is cheap: the paper's slow closed loop (|u| ~ 0.01 |grad phi|)
  /// needs 6 steps per unit time, so ask for output_times where a dense
  /// trajectory is wanted.
  ///@{
  double abs_tol = 1e-9;
  double rel_tol = 1e-9;
  ///@}
  /// First trial step; the stepper adapts it at once. Must be > 0.
  double initial_step = 1e-3;
  /// Largest step (+inf: no limit). A finite value keeps a control that
  /// changes quickly in t from being stepped over.
  double max_step = std::numeric_limits<double>::infinity();
  /// Times in [t0, t1] at which the state is wanted exactly: the
  /// integration stops at each (they are step ends, not interpolated) and
  /// restarts there, so they also serve as breakpoints of a control that
  /// switches in time. On each piece [a, b] the control and g see time in
  /// [a, b) (b is replaced by the next double below it), so a law such as
  /// `t < t_b ? old(x) : new(x)` is integrated without stepping across its
  /// switch at t_b.
  std::vector<double> output_times;
  /// Accepted steps before giving up.
  std::int64_t max_steps = 10000000;
  /// Optional: stop after the first accepted step where stop(t, x) is true
  /// (for instance, the state left the free space).
  std::function<bool(double t, const Eigen::VectorXd& x)> stop;
  /// Optional: a metric P (n x n, symmetric positive definite, finite) in
  /// which Simulate also measures the perturbation, |g|_P = sqrt(g' P g)
  /// (SimulationResult::max_perturbation_in_metric): the norm of a tube in
  /// a weighted norm (RobustCoverMpcOptions::metric), whose mu bounds
  /// |g|_P. Empty: Euclidean. Checked by Simulate against the system's n.
  Eigen::MatrixXd metric;
  /// True if abs_tol and rel_tol are finite, >= 0 and not both 0,
  /// initial_step is finite and > 0, max_step > 0 (or +inf), max_steps >= 1
  /// and every output time is finite; otherwise false, with the field,
  /// value and rule in *why (if not null).
  bool IsValid(std::string* why) const;
};

/// The trajectory of Simulate and how the run ended
/// (CONTRIBUTING.md, "Results and outcomes").
struct SimulationResult {
  /// Why the integration stopped.
  enum class Termination {
    kCompleted,          ///< reached t1
    kStopped,            ///< options.stop returned true
    kNonFinite,          ///< the state became NaN or infinite
    kStepSizeUnderflow,  ///< the step shrank below 1e-14 |t| without success
    kMaxSteps,           ///< options.max_steps accepted steps
  };
  Termination termination = Termination::kCompleted;  ///< see Termination
  std::string message;                                ///< one line on how the run ended
  /// The trajectory at t0, at every accepted step and at every output time
  /// (increasing; each output time appears once). inputs[i] is the clamped
  /// control applied from times[i] on.
  ///@{
  std::vector<double> times;
  std::vector<Eigen::VectorXd> states;
  std::vector<Eigen::VectorXd> inputs;
  ///@}
  /// For each options.output_times[j] (in the given order) the index into
  /// times, or -1 if the run ended before it.
  std::vector<int> output_indices;
  /// The largest |g| over every evaluation of the right-hand side (all
  /// stages, including rejected trial steps, which lie within one step of
  /// the trajectory), and where it occurred.
  ///@{
  double max_perturbation = 0.0;
  double max_perturbation_time = 0.0;
  Eigen::VectorXd max_perturbation_state;
  ///@}
  /// max_perturbation > perturbation.bound: the run violated (6).
  bool bound_exceeded = false;
  /// The largest |g|_P over the same evaluations, with options.metric = P
  /// (docs/theory.md, "1b. Tubes in a weighted norm"); without a metric
  /// equal to max_perturbation.
  double max_perturbation_in_metric = 0.0;
  std::int64_t steps = 0;           ///< accepted steps
  std::int64_t rejected_steps = 0;  ///< trial steps rejected by the error check
  std::int64_t evaluations = 0;     ///< of the right-hand side
  double seconds = 0.0;             ///< wall-clock time of the run
  /// "simulate: completed to t = 0.2, 183 steps (2 rejected), max |g| = 0.0031 <= 0.1".
  std::string BriefReport() const;
};
/// "completed", "stopped", "non-finite state", "step size underflow" or
/// "max steps" ("unknown" for an invalid value).
const char* ToString(SimulationResult::Termination termination);

/// Integrates xdot = f(x, u) + g(t, x, u) from x(t0) = x0 over [t0, t1].
/// Throws InvalidArgumentError if x0 has the wrong size or is not finite,
/// t0 or t1 is not finite or t1 < t0, the perturbation's bound is not a
/// finite number >= 0 (or its lipschitz is neither NaN nor one), the
/// options are invalid or an output
/// time lies outside [t0, t1], `control` is empty while the system has
/// inputs, or control/g return vectors of the wrong size. An unfinished run
/// is a termination value, not an exception.
SimulationResult Simulate(const System& system, const ControlLaw& control,
                          const Perturbation& perturbation, const Eigen::VectorXd& x0, double t0,
                          double t1, const SimulationOptions& options = {});

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_SIMULATION_H_
