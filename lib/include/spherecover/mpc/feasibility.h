// Copyright 2026 The spherecover Authors.
/// \file
/// Trajectory feasibility, Definition 2 of the paper (Sec. IV): a trajectory
/// x(t) is feasible on [t0, t1] if x(t) is in W \ O for every t in [t0, t1].
///
/// In a SphereWorld (sphere_world.h) W is the closed workspace ball and O the
/// union of the open obstacle balls, so x is in W \ O iff
/// Clearance(x).distance >= 0. A trajectory is known here only at recorded
/// points (the knots of a NominalPlan, the steps of a SimulationResult); the
/// check measures the piecewise-linear curve through them exactly:
///   - obstacle i: min over segments of dist(c_i, segment) - r_i,
///   - workspace boundary: min over points of r_0 - |x - c_0| (the ball is
///     convex, so a segment's farthest point from c_0 is an end point).
/// The margin of the trajectory is the smallest of these: a positive margin
/// means the polyline stays at least that far inside W \ O. Between the
/// recorded points the true curve may differ from the chord; for the tube
/// around a nominal plan, where that motion is bounded, use
/// CheckTubeFeasibility (tube.h), which this file reuses for every horizon
/// of a closed loop (CheckClosedLoopFeasibility).
///
/// What this does not guarantee: feasibility of the curve between recorded
/// points (only of the chords), and feasibility of any perturbed trajectory
/// other than the ones checked. The paper notes (after Lemma 1) that the
/// perturbed closed loop cannot be guaranteed feasible unless the policy
/// plans for the worst case; the tube check is where the worst case enters.
///
/// Thread safety: the functions are pure and reentrant.
#ifndef SPHERECOVER_MPC_FEASIBILITY_H_
#define SPHERECOVER_MPC_FEASIBILITY_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {

/// The margin of one trajectory (Definition 2).
struct FeasibilityMargin {
  /// margin >= 0: every point of the polyline lies in the closed free space
  /// W \ O (Definition 2 on [t0, t1]).
  bool feasible = false;
  /// min(obstacle_margin, boundary_margin): the signed distance from the
  /// polyline to the nearest boundary of the free space (negative: it
  /// crosses one, by that much).
  double margin = std::numeric_limits<double>::infinity();
  /// Which boundary attains it (WorldClearance::kWorkspaceBoundary or an
  /// obstacle index), where (the closest point of the polyline) and when
  /// (its time, interpolated linearly on the segment), and the segment index
  /// (the point index when the trajectory has one point).
  ///@{
  int nearest = WorldClearance::kWorkspaceBoundary;
  Eigen::VectorXd where;
  double time = 0.0;
  int segment = 0;
  ///@}
  /// The smallest distance to any obstacle, min_i min_t |x(t) - c_i| - r_i
  /// (+inf without obstacles), with the obstacle index and the time; and the
  /// smallest distance to the workspace boundary, min_t r_0 - |x(t) - c_0|,
  /// with its time.
  ///@{
  double obstacle_margin = std::numeric_limits<double>::infinity();
  int obstacle = -1;
  double obstacle_time = 0.0;
  double boundary_margin = std::numeric_limits<double>::infinity();
  double boundary_time = 0.0;
  ///@}
  /// The recorded points that were checked (those with t in [t0, t1]).
  int points = 0;
  /// "feasible: margin 0.2533 (obstacle 0) at t = 0.1, x = (0.39, 0.59);
  ///  workspace boundary 0.279 at t = 0; 21 points".
  std::string BriefReport() const;
};

/// The margin of the polyline through (times[i], states[i]) restricted to
/// [t0, t1] (points with t0 <= times[i] <= t1; the polyline is not cut at
/// t0 or t1). Throws InvalidArgumentError if times and states differ in
/// size, a state has the wrong dimension or is not finite, times are not
/// non-decreasing or not finite, t0 > t1 or either is NaN, or no point lies
/// in [t0, t1].
FeasibilityMargin CheckTrajectoryFeasibility(const std::vector<double>& times,
                                             const std::vector<Eigen::VectorXd>& states,
                                             const SphereWorld& world,
                                             double t0 = -std::numeric_limits<double>::infinity(),
                                             double t1 = std::numeric_limits<double>::infinity());
/// The nominal trajectory of a plan (its knots; time from the plan's start).
FeasibilityMargin CheckTrajectoryFeasibility(const NominalPlan& plan, const SphereWorld& world);
/// A simulated true trajectory (the integrator's accepted steps).
FeasibilityMargin CheckTrajectoryFeasibility(const SimulationResult& run, const SphereWorld& world);

/// Definition 2 for everything a closed loop produced (closed_loop.h):
/// the applied nominal trajectories, the true trajectory, and the tube of
/// every horizon (CheckTubeFeasibility of tube.h, Sec. III-C, for the
/// applied plan over [0, delta] with the tube starting at eps0 in the first
/// horizon and after a violation, at eps otherwise).
struct ClosedLoopFeasibility {
  /// The applied plans over [0, delta] of every horizon, each checked on its
  /// own (consecutive plans are not joined by a chord); absolute times, and
  /// `segment` counts within the worst horizon.
  FeasibilityMargin nominal;
  FeasibilityMargin true_trajectory;  ///< the simulated plant
  /// The worst horizon's tube check (smallest margin) and its index;
  /// tube.time is relative to that horizon's start.
  ///@{
  TubeFeasibility tube;
  int tube_horizon = -1;
  ///@}
  int infeasible_tubes = 0;  ///< horizons whose tube check failed
  int horizons = 0;          ///< horizons checked
  /// Definition 2 holds for all three: nominal, true trajectory and every
  /// tube.
  bool feasible() const {
    return nominal.feasible && true_trajectory.feasible && infeasible_tubes == 0;
  }
  /// Three lines: nominal, true, tubes.
  std::string BriefReport() const;
};

/// A result whose tubes were in a metric (ClosedLoopResult::metric_matrix)
/// has its tubes checked in it: options.metric defaults to that matrix and
/// options.tube_rate to the result's tube_rate (TubeFeasibilityOptions::metric).
/// Throws InvalidArgumentError if the result has no horizons, a horizon has
/// fewer than two nominal knots or its nominal knots do not reach delta, or
/// the tube arguments are invalid (as CheckTubeFeasibility).
ClosedLoopFeasibility CheckClosedLoopFeasibility(const ClosedLoopResult& result,
                                                 const SphereWorld& world, double delta, double eps,
                                                 double eps0, double mu, double L,
                                                 const TubeFeasibilityOptions& options = {});

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_FEASIBILITY_H_
