// Copyright 2026 The spherecover Authors.
// The RK4 rollouts of a plan's own control law (private): IntegratePlan
// (policy.h) runs them from the plan's start to a time, and
// RobustCoverMpc::Monitor advances them from one measurement to the next.
// One set of rules, so that both bound the integration error alike
// (docs/theory.md, 5a).
#ifndef SPHERECOVER_MPC_PLAN_RK4_INTERNAL_H_
#define SPHERECOVER_MPC_PLAN_RK4_INTERNAL_H_

#include <Eigen/Core>
#include <vector>

#include "spherecover/mpc/policy.h"

namespace spherecover::mpc::internal {

// A rollout over [0, t] has pieces of at most t / this many (the coarse
// steps): with one or two steps the step-doubling difference says little
// about the error (the step may not resolve the field at all).
inline constexpr int kMinIntegrationSteps = 4;

// Rounding of one RK4 step, in units of DBL_EPSILON (|x| + h |xhat'|): the
// update x + h/6 (k1 + 2 k2 + 2 k3 + k4) rounds each component about six
// times, and f itself is rounded; 8 units per step, summed over the steps
// without cancellation, bound that with room to spare. It matters only where
// the truncation error is below rounding (very small steps), where
// |x_h - x_{h/2}| is rounding noise and can undershoot the error.
inline constexpr double kRoundingUlpsPerStep = 8.0;

// Knots closer than this (relative to the span) to a piece's ends are those
// ends: a knot at t (1 - 1e-16) is t itself, rounded.
inline constexpr double kMergeRelative = 1e-12;

// from, the plan's knots inside (from, to) at least `merge` from the last
// breakpoint and from `to`, then to.
std::vector<double> PlanBreakpoints(const NominalPlan& plan, double from, double to, double merge);

// Advances *x over the pieces of `grid` with the plan's control law (an
// open-loop input held up to its knot: stage times stay below each piece's
// end), each piece in `split` times ceil(length / longest) equal RK4 steps.
// Adds the steps to *steps and raises *scale to the largest |x| + h |xhat'|
// (either may be null). Returns false, at once, when the state stops being
// finite.
bool AdvanceRk4(const NominalPolicy& policy, const NominalPlan& plan,
                const std::vector<double>& grid, double longest, int split, Eigen::VectorXd* x,
                double* scale, int* steps);

}  // namespace spherecover::mpc::internal

#endif  // SPHERECOVER_MPC_PLAN_RK4_INTERNAL_H_
