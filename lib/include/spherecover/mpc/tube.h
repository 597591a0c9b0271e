// Copyright 2026 The spherecover Authors.
/// \file
/// Lipschitz tubes around nominal trajectories (Theorem 1, (8) and Sec. III-C
/// of the paper).
///
/// Theorem 1 (the paper cites [17]; a Gronwall argument, cf. Khalil,
/// "Nonlinear Systems", Sec. 3.2, continuous dependence): if the
/// nominal field is L-Lipschitz in x on a set W containing both trajectories,
/// |g| <= mu (6) and |x(0) - xhat(0)| <= eps, then for t >= 0
///   |x(t) - xhat(t)| <= R(t) = eps e^{Lt} + mu (e^{Lt} - 1) / L.
/// With the cover of the tube mouth at every horizon boundary the tube
/// restarts from eps, so the deviation at the boundaries never exceeds
/// R(delta) (8); without it the k-th boundary sees R(k delta).
///
/// One-sided rate. The same bound holds with L replaced by any l with
///   <F(x) - F(y), x - y> <= l |x - y|^2   for x, y in W,
/// the one-sided Lipschitz constant. On a convex W it is
/// sup_W mu_2(dF/dx), the logarithmic norm mu_2(J) = lambda_max((J + J^T)/2)
/// (Dahlquist, "Stability and error bounds in the numerical integration of
/// ordinary differential equations", Trans. Roy. Inst. Tech. Stockholm 130,
/// 1958; Soderlind, "The logarithmic norm. History and modern theory", BIT
/// 46 (2006) 631-652). Proof: for e = x - xhat the upper Dini derivative
/// obeys D+|e| <= <e, F(x) - F(xhat)> / |e| + |g| <= l |e| + mu (and
/// D+|e| <= |g| <= mu where e = 0), so |e(t)| <= r(t) for r' = l r + mu,
/// r(0) = eps (comparison lemma, Gronwall); r is R with L -> l. Always
/// l <= L (mu_2(J) <= |J|_2), and l may be negative: for a contracting field
/// R(t) tends to mu / |l| instead of growing. docs/theory.md, "One-sided
/// tubes". lipschitz.h estimates both constants.
///
/// Which constant goes where: TubeRadius, SteadyStateBound and
/// UncoveredRadius take a rate (L, or the one-sided l), since they only
/// evaluate R. CheckTubeFeasibility and the searches take the true
/// Lipschitz constant L >= 0 (the between-knot motion bound needs
/// |F(x) - F(y)| <= L |x - y|, which no one-sided bound gives) and the rate
/// of R separately in TubeFeasibilityOptions::tube_rate.
///
/// TubeRadius, SteadyStateBound and UncoveredRadius hold in any
/// inner-product norm: Theorem 1 holds verbatim in |x|_P = sqrt(x' P x)
/// with eps, mu and the rate in that norm (docs/theory.md, "1b. Tubes in a
/// weighted norm"; RobustCoverMpcOptions::metric). Such a tube lies in the
/// Euclidean one of eps / s and mu / s at the same rate, s =
/// sqrt(lambda_min(P)), which is what CheckTubeFeasibility checks with
/// TubeFeasibilityOptions::metric; without it its norms are Euclidean. The
/// functions are pure and thread-safe.
#ifndef SPHERECOVER_MPC_TUBE_H_
#define SPHERECOVER_MPC_TUBE_H_

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {

/// R(t) of Theorem 1 with rate L: the Lipschitz constant, or the one-sided
/// constant l (any sign; header comment). For L = 0 it is the limit
/// eps + mu t. The term (e^{Lt} - 1)/L is computed as expm1(Lt)/L, and for
/// |L t| < 1e-5 by its series t (1 + Lt/2 + (Lt)^2/6 + (Lt)^3/24), so small
/// (even subnormal) |L| loses no digits and R is continuous in L at 0 from
/// both sides. R is increasing in eps, mu, L and (for L eps + mu >= 0) in t;
/// for L eps + mu < 0 it decreases from eps towards mu / |L|. Overflow gives
/// +inf.
/// Throws InvalidArgumentError (naming the argument and value) if any
/// argument is NaN or infinite, or eps, mu or t is negative.
double TubeRadius(double eps, double mu, double L, double t);

/// The constant worst-case deviation at the horizon boundaries with covering:
/// R of (8), = TubeRadius(eps, mu, L, delta), L a rate as in TubeRadius.
/// Throws as TubeRadius, and if delta <= 0. Paper Sec. V: eps = 0.011662,
/// mu = 0.1, L = 3, delta = 0.1 give 0.027404 (printed 0.0275 in the paper).
double SteadyStateBound(double eps, double mu, double L, double delta);

/// The tube after k horizons without covering, starting from eps0:
/// TubeRadius(eps0, mu, L, k delta) (Theorem 1 applied over [0, k delta];
/// equal to applying (8) k times), L a rate as in TubeRadius. Throws as
/// SteadyStateBound, and if k < 0.
double UncoveredRadius(double eps0, double mu, double L, double delta, int k);

/// ---------------------------------------------------------------------------
/// The feasibility check of Sec. III-C: does every tube ball
/// B(xhat(t), R(t)), t in [0, delta], lie inside the workspace and clear of
/// every obstacle?
///
/// Between knots the plan only gives xhat at times[i] and times[i+1], so the
/// check bounds the motion in between. On a knot interval of length h the
/// nominal trajectory obeys xhat' = F(xhat) with F L-Lipschitz (the
/// closed-loop field of a feedback policy, or f(., u_i) with the input held
/// on the interval, policy.h). With a = (x_{i+1} - x_i)/h the mean velocity
/// and V the largest speed on the interval,
///   |xhat'(t) - a| <= (1/h) int |F(xhat(t)) - F(xhat(s))| ds <= L V h / 2,
/// so V <= |a| / (1 - L h / 2) when L h < 2, and the deviation from the
/// chord, e(t) = xhat(t) - x_i - (t - t_i) a, with e = 0 at both knots,
/// satisfies |e(t)| <= (L V h / 2) min(t - t_i, t_{i+1} - t) <= L V h^2 / 4.
/// A speed bound V also confines xhat(t) to the ellipsoid with foci x_i,
/// x_{i+1} and major axis V h, which lies within b = sqrt((V h)^2 - c^2) / 2
/// of the chord (c = |x_{i+1} - x_i|); the smaller of the two bounds is
/// used. R is monotone in t (R' = e^{lt} (l eps + mu) for the rate l), so
/// the tube over the interval lies within b + R_i of the chord segment, with
/// R_i the larger of R at the ends of [t_i, min(t_{i+1}, delta)] (the end
/// for a growing tube, the start for a shrinking one), and the margin of the
/// interval is
///   min( r_0 - max_end |x_end - c_0|, min_j (dist(c_j, chord) - r_j) ) - b - R_i,
/// exact for the chord (the workspace ball is convex, so its farthest chord
/// point is an end). The reported margin is the minimum over the intervals
/// that meet [0, delta]: a lower bound on min_t Clearance(xhat(t)) - R(t).
///
/// Assumptions (not checkable from a plan): the knots are points of the
/// nominal trajectory (the integration error of the plan is neglected), and
/// L (and the rate of R, if given separately) is valid along it. The
/// Lipschitz constant of an estimate at margin m (lipschitz.h) covers the
/// points at clearance >= m only, so use it with tubes whose margin is >= m;
/// a feasible tube ball is convex and admissible, so the segment between
/// x(t) and xhat(t) stays where L (or l) holds, as Theorem 1 needs.
struct TubeFeasibilityOptions {
  /// A bound on the nominal speed |xhat'| on [0, delta], if known (for
  /// instance K max |grad phi|). +inf: derived from the chord and L as
  /// above, which needs L h < 2 on every interval. Must be >= 0 (not NaN).
  double speed_bound = std::numeric_limits<double>::infinity();
  /// The rate of the tube radius R(t) = TubeRadius(eps, mu, tube_rate, t):
  /// a one-sided Lipschitz constant l <= L of the same field on the same set
  /// (any sign; see the header comment). Unset: R uses L. The between-knot
  /// bound always uses L. Must be finite when set.
  std::optional<double> tube_rate;
  /// A metric P (n x n, symmetric positive definite): the tube is the one
  /// of a controller with RobustCoverMpcOptions::metric = P, whose eps, mu
  /// and tube_rate (then required: the rate in |.|_P, docs/theory.md, "1b.
  /// Tubes in a weighted norm") are in |.|_P. Its ball {|x - xhat(t)|_P <=
  /// R(t)} lies in the Euclidean ball of radius R(t) / sqrt(lambda_min(P)),
  /// which the check tests instead: sound, and exact when P is a multiple
  /// of the identity. L stays the Euclidean Lipschitz constant of the
  /// between-knot bound. Empty: Euclidean. Its size is checked against the
  /// world's dimension by CheckTubeFeasibility.
  Eigen::MatrixXd metric;
  /// True if speed_bound >= 0 (or +inf), tube_rate, if set, is finite, and
  /// a metric, if given, is square, finite, symmetric (to 1e-12 relative)
  /// and positive definite with tube_rate set; otherwise false, with the
  /// field, value and rule in *why (if not null).
  bool IsValid(std::string* why) const;
};

/// The result of CheckTubeFeasibility: Definition 2 for the tube of one
/// control horizon (Sec. III-C).
struct TubeFeasibility {
  /// margin > 0: every tube ball lies in the open free space (Definition 2).
  bool feasible = false;
  /// Lower bound on min over t in [0, delta] of Clearance(xhat(t)) - R(t)
  /// (the distance from the tube to the nearest boundary; negative when it
  /// crosses one), computed as described above.
  double margin = 0.0;
  /// Where it is attained: the time of the closest chord point on the worst
  /// interval, the boundary (WorldClearance::kWorkspaceBoundary or an
  /// obstacle index) and the interval index.
  ///@{
  double time = 0.0;
  int nearest = WorldClearance::kWorkspaceBoundary;
  int interval = 0;
  ///@}
  /// The largest R(t) over [0, delta] (R(delta), unless the tube shrinks,
  /// when it is R(0) = eps; with a metric the Euclidean radius R(t) /
  /// sqrt(lambda_min(P)) of the balls checked), and the largest
  /// between-knot deviation bound b used.
  ///@{
  double max_radius = 0.0;
  double deviation_bound = 0.0;
  ///@}
  /// "tube feasible: margin 0.0123 at t = 0.05 (obstacle 0), max R = 0.0117, between-knot
  /// deviation <= 1.2e-05".
  std::string BriefReport() const;
};

/// L is the Lipschitz constant of the nominal field (>= 0); the rate of R is
/// options.tube_rate if set, else L.
/// Throws InvalidArgumentError if eps, mu are invalid (as TubeRadius), L is
/// NaN, infinite or negative, delta is not finite and > 0, the options are
/// invalid, the plan has fewer than two knots, times are not increasing from
/// 0 (|times[0]| <= 1e-12) or end before delta (1e-9 relative slack), a
/// state has the wrong dimension or is not finite, or L h >= 2 on an
/// interval when no speed bound is given.
TubeFeasibility CheckTubeFeasibility(const NominalPlan& plan, double delta, double eps, double mu,
                                     double L, const SphereWorld& world,
                                     const TubeFeasibilityOptions& options = {});

/// Bisection for the largest delta or eps whose tube is feasible
/// (Sec. III-C: "either by adjusting the length of the control horizon delta
/// or the uncertainty bound eps").
struct TubeSearchOptions {
  /// Stop when the bracket is shorter than tolerance times its initial
  /// upper end. 1e-9 is far below any meaningful change of a tube.
  double tolerance = 1e-9;
  /// 100 halvings exceed double precision for any tolerance.
  int max_iterations = 100;
  /// The check run at each candidate; its tube_rate sets the rate of R.
  TubeFeasibilityOptions feasibility;
  /// True if tolerance is in (0, 1), max_iterations >= 1 and feasibility is
  /// valid; otherwise false, with the field, value and rule in *why (if
  /// not null).
  bool IsValid(std::string* why) const;
};

/// The result of a tube search: the largest feasible delta or eps found.
struct TubeSearchResult {
  /// False if even the smallest candidate (tolerance times the upper end for
  /// delta, 0 for eps) is infeasible; then value = 0.
  bool found = false;
  /// The largest feasible value found (the feasible end of the final
  /// bracket); the true supremum lies in [value, value + tolerance * upper].
  double value = 0.0;
  /// The margin of the tube at `value` (>= 0 when found).
  double margin = 0.0;
  /// The check at `value` (or at the smallest candidate when !found).
  TubeFeasibility at_value;
  int iterations = 0;  ///< bisection steps made
  /// "largest feasible delta = 0.137 (margin 1.2e-10, 34 iterations)".
  std::string BriefReport(const std::string& what) const;
};

/// The largest delta in (0, plan's last knot] whose tube from `plan` is
/// feasible. The plan is fixed: the control horizon [0, delta] is a prefix of
/// one nominal trajectory and R(t) does not depend on delta, so the margin is
/// non-increasing in delta (the check covers more of the same tube) and
/// bisection is exact up to the tolerance, for any sign of the rate.
TubeSearchResult LargestFeasibleDelta(const NominalPlan& plan, double eps, double mu, double L,
                                      const SphereWorld& world,
                                      const TubeSearchOptions& options = {});

/// As above with the plan from policy.Plan(x0, delta_max, nullptr), computed
/// once: the prediction horizon is delta_max and delta is the control horizon
/// (delta <= T, as in the paper). For a FeedbackPolicy the nominal trajectory
/// does not depend on the horizon at all.
TubeSearchResult LargestFeasibleDelta(const NominalPolicy& policy, const Eigen::VectorXd& x0,
                                      double delta_max, double eps, double mu, double L,
                                      const SphereWorld& world,
                                      const TubeSearchOptions& options = {});

/// As above with a plan recomputed for every candidate delta by
/// plan_for(delta), whose plan must reach at least delta (for instance an OCP
/// whose prediction horizon is tied to delta). Bisection then assumes that
/// feasibility is monotone in delta, which the callback must make true.
TubeSearchResult LargestFeasibleDelta(const std::function<NominalPlan(double delta)>& plan_for,
                                      double delta_max, double eps, double mu, double L,
                                      const SphereWorld& world,
                                      const TubeSearchOptions& options = {});

/// The largest eps in [0, Clearance(plan.states[0])) whose tube over
/// [0, delta] is feasible. The margin is decreasing in eps (R is, at every
/// t), so bisection is exact up to the tolerance.
TubeSearchResult LargestFeasibleEps(const NominalPlan& plan, double delta, double mu, double L,
                                    const SphereWorld& world,
                                    const TubeSearchOptions& options = {});

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_TUBE_H_
