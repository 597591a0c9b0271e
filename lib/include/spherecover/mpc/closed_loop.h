// Copyright 2026 The spherecover Authors.
/// \file
/// The closed loop: the true plant (5), xdot = f(x, u) + g, driven by
/// RobustCoverMpc over a number of control horizons, with everything the
/// paper's Figs. 3 and 4 show logged: the true trajectory, the nominal
/// trajectory of every horizon, the predicted tube mouths, their covers and
/// the chosen centres, and the compute time of every horizon; and the true
/// state against the tube R(t) inside every horizon (RobustCoverMpc::Monitor),
/// not only at its end.
#ifndef SPHERECOVER_MPC_CLOSED_LOOP_H_
#define SPHERECOVER_MPC_CLOSED_LOOP_H_

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {

/// Length, integrator and logging of RunClosedLoop.
struct ClosedLoopOptions {
  int horizons = 100;  ///< >= 1
  /// The true plant's integrator (simulation.h). Its metric is replaced by
  /// the controller's (RobustCoverMpcOptions::metric), in which
  /// ClosedLoopResult::max_perturbation_tube_norm is measured.
  SimulationOptions simulation;
  /// Keep the centres of every cover in the log (for figures); off for long
  /// Monte Carlo runs.
  bool log_covers = true;
  /// Optional: stop early when this returns true at a boundary (e.g. the
  /// state reached the goal's neighbourhood).
  std::function<bool(const Eigen::VectorXd& x)> stop;
  /// Check the true state against R(t) of Theorem 1 at every point the
  /// integrator outputs strictly inside each horizon (RobustCoverMpc::Monitor;
  /// the horizon's ends are the boundary test's). On by default: Sec.
  /// III-C's feasibility rests on R(t) for all t, and a boundary can pass
  /// while the tube broke inside. Each point costs one IntegratePlan.
  bool monitor = true;
  /// Output times added to each horizon for the monitor, equally spaced
  /// strictly inside it: t_k + j delta / (M + 1), j = 1..M. 0: only the
  /// integrator's own steps, which for a slow loop (the paper's needs 6 per
  /// unit time) may be none inside a horizon; each added time is a stop
  /// and restart of the integrator (SimulationOptions::output_times).
  /// Must be in [0, 1e6] (a million points per horizon is far beyond any
  /// use and keeps a mistyped value from exhausting memory).
  int monitor_points_per_horizon = 0;
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range (the simulation's options included).
  bool IsValid(std::string* why) const;
};

/// What happened in one horizon [t0, t0 + delta] of a closed loop.
struct HorizonLog {
  double t0 = 0.0;                      ///< absolute start time (s)
  std::vector<double> times;            ///< true trajectory over the horizon
  std::vector<Eigen::VectorXd> states;  ///< true states at those times
  /// The applied plan's xhat on its knots in [0, delta]; when delta is not
  /// a knot, then also the mouth's centre at t0 + delta (the plan integrated
  /// to delta, RobustCoverMpc::predicted()), so the last entry is at t0 +
  /// delta.
  std::vector<Eigen::VectorXd> nominal;
  std::vector<double> nominal_times;  ///< absolute times of those states
  Eigen::MatrixXd cover_centers;      ///< the cover of this horizon's mouth (dim x N)
};

/// The result of RunClosedLoop: the logs, the tube bounds of Theorem 1 and
/// what was observed against them (CONTRIBUTING.md, "Results and outcomes").
struct ClosedLoopResult {
  std::vector<HorizonLog> horizons;        ///< one per simulated horizon
  std::vector<BoundaryRecord> boundaries;  ///< one per completed horizon
  double max_boundary_deviation = 0.0;     ///< max over boundaries of |x - p_k| (tube's norm)
  double steady_bound = 0.0;               ///< R* of (8)
  double first_bound = 0.0;                ///< R1 (from eps0)
  int violations = 0;                      ///< boundaries outside the tube mouth
  /// The largest Euclidean |g| the integrator met (Simulate), and whether
  /// it exceeded the perturbation's bound (Perturbation::bound, also
  /// Euclidean). With a metric P the controller's mu bounds |g|_P instead:
  /// |g| <= mu / sqrt(lambda_max(P)) implies it, and it implies |g| <= mu /
  /// sqrt(lambda_min(P)), the bound to give the perturbation.
  ///@{
  double max_perturbation = 0.0;
  bool perturbation_bound_exceeded = false;
  ///@}
  /// The assumption of Theorem 1 as the controller uses it, in the tube's
  /// norm: the largest |g| the integrator met measured in that norm (|g|_P
  /// with a metric, SimulationOptions::metric; else max_perturbation), and
  /// whether it exceeded the mu the tube was built with (mu, the system's).
  /// A run with tube_mu_exceeded broke the premise of the guarantee, so its
  /// violations do not refute it.
  ///@{
  double max_perturbation_tube_norm = 0.0;
  bool tube_mu_exceeded = false;
  ///@}
  /// With a world: the smallest clearance of the true trajectory (negative
  /// means a collision) and the number of horizons that had one.
  ///@{
  double min_clearance = 0.0;
  int collisions = 0;
  ///@}
  double setup_seconds = 0.0;         ///< covers computed before the loop
  double max_compute_seconds = 0.0;   ///< over horizons
  double mean_compute_seconds = 0.0;  ///< over horizons
  int horizons_over_delta = 0;        ///< compute time > delta
  Eigen::VectorXd final_state;        ///< true state at the end of the run
  /// How the run ended. kSimulationFailed (a non-finite state, a step-size
  /// underflow, the step limit) means the horizons after the failure were
  /// never run, so violations and the bounds say nothing about them.
  enum class Ending { kCompleted, kStopped, kSimulationFailed };
  Ending ending = Ending::kCompleted;  ///< how the run ended (see Ending)
  std::string termination;  ///< "completed N horizons" / "stopped: ..." / simulation failure
  /// Inside the horizons (ClosedLoopOptions::monitor): the measurements
  /// checked against R(t), every one that exceeded it (time, deviation,
  /// R(t), excess; RobustCoverMpc::exceedances()), their count and the
  /// number of horizons with at least one. An exceedance inside a horizon is
  /// not a boundary violation and is not counted in `violations`.
  ///@{
  int in_horizon_checks = 0;
  std::vector<InHorizonRecord> in_horizon_exceedances;
  int in_horizon_exceedance_count = 0;
  int in_horizon_exceeded_horizons = 0;
  ///@}
  /// What the run assumed (the controller's RobustCoverMpcOptions and the
  /// system's mu), so that a result can be read without its set-up: the
  /// Lipschitz constant L and how it was obtained, the rate l of R
  /// (RobustCoverMpcOptions::TubeRate; L unless a one-sided rate was
  /// given), eps, eps0, delta, mu of (6), the cover kind ("centered",
  /// "optimized", "refined", "best"; each boundary's cover_method says which
  /// was used) and lattice (a catalog name or "best"), and the metric of the
  /// tube's norm: "euclidean" without RobustCoverMpcOptions::metric, "P" with
  /// one, whose matrix (as given) is metric_matrix (empty when Euclidean).
  ///@{
  double lipschitz = 0.0;
  std::string lipschitz_kind;
  double tube_rate = 0.0;
  double eps = 0.0;
  double eps0 = 0.0;
  double delta = 0.0;
  double mu = 0.0;
  std::string cover;
  std::string lattice;
  std::string metric = "euclidean";
  Eigen::MatrixXd metric_matrix;
  ///@}
  /// The rate region (RobustCoverMpcOptions::rate_region, Region::Describe;
  /// empty without one) and every state and predicted tube mouth that left
  /// it (RobustCoverMpc::region_exits()), with the counts of each kind. An
  /// exit is reported, not a violation: from its time on the bound rests on
  /// the rate outside the set it was shown or estimated on.
  ///@{
  std::string rate_region;
  std::vector<RegionExitRecord> region_exits;
  int region_state_exits = 0;
  int region_mouth_exits = 0;
  ///@}
};

/// "completed", "stopped" or "simulation_failed".
const char* ToString(ClosedLoopResult::Ending ending);

/// Runs `mpc` from x0 for options.horizons horizons against perturbation g.
/// world (may be null) is used only to measure clearance. With
/// options.monitor, every point of the simulated true trajectory strictly
/// inside a horizon goes to mpc.Monitor before the horizon's Boundary (also
/// in a horizon whose simulation failed, up to the failure). Throws
/// InvalidArgumentError if options.horizons < 1 or
/// options.monitor_points_per_horizon is outside [0, 1e6], and what
/// RobustCoverMpc and Simulate throw on bad arguments; a simulation failure
/// (non-finite state, step underflow) ends the run with its message in
/// termination.
ClosedLoopResult RunClosedLoop(RobustCoverMpc& mpc, const Perturbation& g,
                               const Eigen::VectorXd& x0, const ClosedLoopOptions& options,
                               const SphereWorld* world = nullptr);

/// The logs as CSV text, one table each, with columns x0..x{n-1} for
/// states (any dimension):
///  kTrajectory: horizon, t, x... (the true trajectory at the integrator's steps)
///  kNominal:    horizon, t, x... (the applied plan's nominal trajectory)
///  kBoundaries: k, t, predicted x..., tube_radius, measured x..., deviation,
///               n_centers, chosen x..., chosen_distance, violation,
///               cover_seconds, policy_seconds, compute_seconds,
///               integration_error, tolerance (BoundaryRecord)
///  kCovers:     horizon, x... (the centres of each horizon's mouth cover)
///  kExceedances: horizon, t, elapsed, deviation, tube_radius, excess,
///               integration_error, tolerance, measured x..., nominal x...
///               (the in-horizon exceedances, InHorizonRecord)
///@{
enum class ClosedLoopTable { kTrajectory, kNominal, kBoundaries, kCovers, kExceedances };
std::string ClosedLoopCsv(const ClosedLoopResult& result, ClosedLoopTable table);
///@}

/// A JSON summary (one object): the scalar fields of ClosedLoopResult (with
/// what the run assumed: lipschitz, lipschitz_kind, tube_rate, eps, eps0,
/// delta, mu, cover, lattice, metric, metric_matrix (the rows of P, null
/// when Euclidean, so a reader of files without the key reads them as
/// Euclidean), rate_region (null without one); and
/// in_horizon_checks, in_horizon_exceedance_count,
/// in_horizon_exceeded_horizons, region_state_exits, region_mouth_exits)
/// and, when with_boundaries, every BoundaryRecord ("boundaries"), every
/// InHorizonRecord ("in_horizon_exceedances") and every RegionExitRecord
/// ("region_exits"). Non-finite numbers are null.
std::string ClosedLoopJson(const ClosedLoopResult& result, bool with_boundaries);

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_CLOSED_LOOP_H_
