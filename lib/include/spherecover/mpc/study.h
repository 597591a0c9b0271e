// Copyright 2026 The spherecover Authors.
/// \file
/// The dimension / overhead study (issue 4, `spherecover study`): how the
/// number of precomputed trajectories per control horizon (the overhead of
/// Sec. III) trades against the shrinking of the uncertainty cones as the
/// state dimension n grows -- the question the paper's conclusion (Sec. VI)
/// leaves open.
///
/// Normalisation. By (8) the tube mouth has radius
///   R* = eps e^{L delta} + mu (e^{L delta} - 1) / L,
/// so with a = L delta and m = mu / (L eps) the ratio R*/eps is
///   r(a, m) = e^a + m (e^a - 1),                                       (S1)
/// and the number N of balls of radius eps covering the mouth depends on
/// (n, r) only. A StudyPoint is (n, a, m); rows are computed with eps = 1 and
/// L = 1 (lengths in units of eps, times in units of 1/L), so delta = a,
/// mu = m and steady_bound = R* = r. The tube without covering after k
/// horizons is then UncoveredRadius(1, m, 1, a, k) = e^{ka} + m (e^{ka} - 1)
/// (tube.h; Theorem 1 over [0, k delta]).
///
/// The budget question. Fix the plant (mu, L) and the horizon (a = L delta)
/// and let eps be the free design parameter. Eliminating eps from (S1),
/// eps = (mu/L)(e^a - 1) / (r - e^a), so in units of mu/L
///   R* / (mu/L) = e^a / m + (e^a - 1) = (e^a - 1) r / (r - e^a),     (S2)
/// defined for r > e^a and DECREASING in r, towards the floor e^a - 1 (the
/// mu-term of (8) alone, eps -> 0). With a budget of B policies a horizon
/// the admissible ratios are those whose cover has N(n, r) <= B, so the
/// smallest reachable R* is (S2) at the largest such ratio r_B(n)
/// (LargestRatioWithinBudget); if r_B <= e^a, no eps works at this a (the
/// budget cannot even cover the mouth of the mu-term: shorten delta).
///
/// The real coupling. Shortening delta is not free: the B policies of a
/// horizon must be computed within it. With t_n the time of one nominal
/// policy and c cores, a horizon's work takes ceil(B / c) t_n, so
/// delta >= ceil(B / c) t_n, i.e. a >= a_min = L ceil(B / c) t_n. (S2) is
/// increasing in a for fixed r, so the best horizon is the shortest one the
/// cores allow: R*_min(n, B) = (S2) at a = a_min, r = r_B(n)
/// (TimedMinSteadyBound), finite iff r_B > e^{a_min}. That value depends on
/// a measured time and is labelled as such everywhere.
///
/// Counts. A row's counts are a covering-table row (ComputeCoveringTableRow,
/// cover/table.h) for (n, r) with StudyOptions::table: the centred and the
/// optimised lattice cover of best_covering(n), where feasible (n <= 4,
/// small covers; in 4-D from the shell cover) the refined cover, the fewest centred count over all
/// certified catalog lattices of dimension n (n_fewest), and the shell
/// cover with the fewest centres (n_shell, shell_cover.h: a certified
/// spherical code on one shell, perhaps with a central ball; exact and
/// certified by construction, where a code reaches r), each exact,
/// estimated or not computed, with its method. n_centers is the table
/// row's n_best (CoveringTableRow::best and best_method, whose rule it
/// follows: the fewest centres among the certified counts, an exact count
/// before any estimate, the refined count only for n <= 4, ties in the
/// table's order), exact iff that count is. Only the shell toggle is the
/// study's: with StudyOptions::shell_covers off, n_centers is the best of
/// the row's counts other than the shell's, by the same rule.
///
/// The budget search has two parts. The lattice part counts the CENTRED
/// lattice cover (CountLatticeCover with budget_max_points), which is
/// monotone in r (a cell meets the open ball B(0, r) for every larger r
/// too) and achievable, so its r_B is a ratio that a cover of at most B
/// centres really reaches (exact) or an estimate of it; it runs for every
/// certified lattice of the dimension and keeps the largest r_B
/// (table.rank_lattices). The shell part needs no search: a design of c
/// centres covers exactly the ratios r <= 1 / gamma (shell_cover.h), so its
/// r_B is the largest 1 / gamma over the designs with c <= B, exact. The
/// refined part, in 2-D and 3-D for B <= table.refine_max_count, is
/// 1 / r_B(B^n), the radius that MinimalCoveringRadius (cover/refine.h)
/// finds and certifies exactly for B balls covering the unit ball. The
/// result is the largest of the three (lattice, shell, refined on a tie).
///
/// Timing. TimeRepresentativePolicy measures one nominal policy of the
/// representative system (MakeStudySystem: n/2 double integrators, L = 1
/// exactly) on this machine: the OCP (3) (OcpPolicy, the realistic policy)
/// and a saturated linear feedback (FeedbackPolicy, the cheap one), the
/// median of `timing_samples` single-threaded solves. Measurements are
/// measurements: they vary between runs and machines, and every field that
/// holds one is named *_seconds.
///
/// Determinism: everything except the *_seconds fields depends only on the
/// arguments (no timing, no threads). Thread safety: all functions are
/// reentrant and may be called concurrently (timings then disturb each other).
#ifndef SPHERECOVER_MPC_STUDY_H_
#define SPHERECOVER_MPC_STUDY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "spherecover/cover/table.h"
#include "spherecover/mpc/system.h"

namespace spherecover::mpc {

/// The format tag of a study file (apps: `spherecover study --out DIR`).
inline constexpr const char* kStudyFormat = "spherecover-study/1";

/// What a study computes and how hard it tries (CONTRIBUTING.md, "Options").
struct StudyOptions {
  /// The counts of each row (cover/table.h). The defaults are the table's;
  /// `spherecover study` uses smaller budgets for its quick grid.
  CoveringTableOptions table;
  /// k, the number of horizons of the uncovered tube the steady bound is
  /// compared with. 10 horizons of the paper's delta = 0.1 s is one second
  /// of the paper's example. Must be in 1..1000.
  int horizons = 10;
  /// Cap on the candidates of each centred clip of the budget search
  /// (LatticeCoverOptions::max_points); beyond it the count is the sampled
  /// estimate of CountLatticeCover and the result is marked estimated. A
  /// candidate costs about (facet pairs + 100) x 0.1 us, so 2e5 candidates
  /// take up to a second in 24 dimensions. Must be >= 1.
  std::int64_t budget_max_points = 200'000;
  /// Random descents of the budget search's screening estimate. Beyond the
  /// budget each count of the bisection is first estimated with this many
  /// descents; where that estimate is outside [B/2, 2B] and more than 4 of
  /// its standard errors from B, it decides the step alone, and otherwise
  /// the count is estimated again with table.estimate_paths. The counts
  /// reported at r_B and above it are always the full estimates. Far from B
  /// the comparison needs no precision: in 11-12 dimensions the full
  /// estimates of counts that were 10-1000 times the budget made the quick
  /// grid 20 times slower. 0 (or >= table.estimate_paths): no screening.
  /// Must be >= 0.
  std::int64_t budget_screen_paths = 200;
  /// The budget search stops when its bracket [r_lo, r_hi] has
  /// r_hi - r_lo <= budget_tolerance r_lo. 1e-4 resolves the steps of N(r)
  /// for the budgets of interest (10..1e4); finite and in [1e-12, 0.1].
  double budget_tolerance = 1e-4;
  /// Solves per timing (median taken); >= 1. Odd numbers give a true median.
  int timing_samples = 5;
  /// The OCP of the timing: prediction horizon T (s) and shooting intervals
  /// K, as in ocp.h (T = 1 s, K = 10 is the paper's ten horizons of 0.1 s).
  /// T finite and > 0; K >= 1.
  double timing_horizon = 1.0;
  int timing_intervals = 10;  ///< K of the timing OCP (see timing_horizon)
  /// Whether the shell covers (shell_cover.h) compete in n_centers and in
  /// the budget search. False gives the lattice-only study (rows still
  /// report n_shell); true is the fewest certified count the library knows.
  bool shell_covers = true;
  /// False, with *why naming the field, the value and the rule, if a field
  /// (including one of `table`) is out of range.
  bool IsValid(std::string* why) const;
};

/// (S1): e^a + m (e^a - 1), with e^a - 1 as expm1(a). Throws
/// InvalidArgumentError (naming the argument) unless a is finite and > 0 and
/// m is finite and >= 0.
double StudyRatio(double l_delta, double mu_ratio);

/// (S2): (e^a - 1) r / (r - e^a), the steady bound in units of mu/L when eps
/// is chosen so that R*/eps = r; +infinity when r <= e^a (no such eps).
/// Throws InvalidArgumentError unless a is finite and > 0 and r finite > 0.
double SteadyBoundOverMuL(double l_delta, double ratio);
/// The eps of (S2), in units of mu/L: (e^a - 1) / (r - e^a); +inf as above.
double EpsOverMuL(double l_delta, double ratio);

/// One point of the grid.
struct StudyPoint {
  int dim = 2;            ///< n, 1..24 (the catalog)
  double l_delta = 0.1;   ///< a = L delta, finite, in (0, 10]
  double mu_ratio = 0.5;  ///< m = mu / (L eps), finite, in [0, 1000]
};

/// The tube at a one-sided rate (docs/theory.md, "1a. One-sided tubes";
/// docs/study.md, "Both rates"). Theorem 1 holds with the one-sided
/// Lipschitz constant l <= L in place of L, so a plant with rate l = rho L
/// has, in the study's units (eps = 1, L = 1, a = L delta, m = mu / (L eps)),
///   R*/eps = e^(rho a) + m expm1(rho a) / rho                          (S1')
/// (= 1 + m a at rho = 0; any finite rho, negative for a contracting loop),
/// and with eps chosen so that R*/eps = r,
///   R* / (mu/L) = r (expm1(rho a) / rho) / (r - e^(rho a))             (S2')
/// (+infinity when r <= e^(rho a)). At rho = 1 they are (S1) and (S2).
/// Throws InvalidArgumentError unless a is finite and > 0, m finite and
/// >= 0 (r finite and > 0), and rho finite.
///@{
double StudyRatio(double l_delta, double mu_ratio, double rate_ratio);
double SteadyBoundOverMuL(double l_delta, double ratio, double rate_ratio);
///@}

/// l / L of the representative system (MakeStudySystem): the Jacobian of
/// f is the same 0/1 shift for every x and u, with blocks [[0, 1], [0, 0]]
/// (and a trailing 0 for odd n), whose logarithmic norm lambda_max((J +
/// J') / 2) is 1/2 while |J|_2 = 1. tests/mpc/study_test.cc checks both
/// against the sampling estimators of lipschitz.h.
inline constexpr double kStudySystemRateRatio = 0.5;

/// The grid point whose rate-L row is the row of `point` at the one-sided
/// rate l = rho L, 0 < rho <= 1: (S1') at (a, m) is (S1) at (rho a, m /
/// rho), and so are the uncovered tube after k horizons and N, which
/// depends on (n, R*/eps) alone. So the study's rows at l are ordinary rows
/// at that point. Throws InvalidArgumentError unless rho is in (0, 1] and
/// the point is valid with m / rho <= 1000.
StudyPoint OneSidedStudyPoint(const StudyPoint& point, double rate_ratio);

/// One row of the grid: the counts and bounds at a StudyPoint.
struct StudyRow {
  StudyPoint point;      ///< the grid point
  double ratio = 0.0;    ///< (S1) = steady_bound (eps = 1, L = 1)
  std::string lattice;   ///< best_covering(dim).name()
  TableCount centered;   ///< the centred lattice cover (table.h)
  TableCount optimized;  ///< the optimised offset (table.h)
  TableCount refined;    ///< FewerBalls where feasible (table.h)
  /// The fewest centred count over the certified lattices (table.h,
  /// CoveringTableRow::fewest) and its lattice.
  TableCount fewest;
  std::string fewest_lattice;  ///< "" when `fewest` is not computed
  /// The shell cover with the fewest centres (table.h, CoveringTableRow::shell)
  /// and its design ("cross-polytope", "D5-roots+centre"); "" when no
  /// certified code reaches the ratio.
  ///@{
  TableCount shell;
  std::string shell_code;
  ///@}
  /// The fewest centres among the certified counts (an exact count before
  /// any estimate; see the header comment), its kind, which count it is
  /// ("centered", "optimized", "fewest", "shell" or "refined") and what it
  /// comes from: the lattice (`lattice`, or `fewest_lattice` for "fewest"),
  /// for "shell" the design (`shell_code`), and for "refined" what the
  /// refinement started from (`lattice`, or in 4-D the shell code,
  /// CoveringTableRow::refined_shell_start). These name the table's
  /// best_method ("lattice:A8*:centered" is "centered" when A8* is
  /// `lattice` and "fewest" otherwise: the fewest count of `lattice` itself
  /// is its centred count, which comes first); not computed, 0 and "" when
  /// no count is.
  std::int64_t n_centers = 0;                                        ///< the fewest
  TableCount::Kind n_centers_kind = TableCount::Kind::kNotComputed;  ///< its kind
  std::string n_centers_from;                                        ///< which count
  std::string n_centers_lattice;                                     ///< whose count
  /// True when n_centers is an estimate beyond int64 (it then holds the
  /// largest int64); volume_bound still gives the order of magnitude.
  bool n_centers_saturated = false;
  std::int64_t lower_bound = 0;          ///< ceil(r^n), rigorous (table.h; saturates)
  double volume_bound = 0.0;             ///< r^n, rigorous
  double cfr_bound = 0.0;                ///< tau_n r^n, heuristic (table.h)
  double cfr_excess = 0.0;               ///< n_centers / cfr_bound
  double steady_bound = 0.0;             ///< R* of (8) at eps = 1, L = 1: = ratio
  int horizons = 0;                      ///< k
  double uncovered_bound_after_k = 0.0;  ///< UncoveredRadius(1, m, 1, a, k)
  StudyOptions options;                  ///< what the row was computed with
  double seconds = 0.0;                  ///< wall time of the row (timing-dependent)
  /// "n = 4, L delta = 0.3, mu/(L eps) = 0.5: R*/eps = 1.525, N = 24 (D4*,
  ///  optimized, exact), uncovered after 10 horizons 25.4 (1.2 s)".
  std::string BriefReport() const;
};

/// Computes one row. Throws InvalidArgumentError (naming the field and
/// value) if the point or the options are invalid, or the ratio exceeds 1e6.
StudyRow ComputeStudyRow(const StudyPoint& point, const StudyOptions& options = {});

/// The budget question for one (n, B).
struct BudgetResult {
  int dim = 0;              ///< n
  std::int64_t budget = 0;  ///< B
  /// Which cover reaches r_B: "lattice" (the centred cover of `lattice`),
  /// "shell" (the design `shell_code`) or "refined" (the refined part).
  std::string from = "lattice";
  /// The lattice part's r_B and the lattice whose centred cover reaches it: with
  /// options.table.rank_lattices (the default), the one with the largest r_B
  /// among the certified catalog lattices of the dimension (an exact result
  /// before an estimate; ties to best_covering(dim)); without,
  /// best_covering(dim).
  std::string lattice;
  double lattice_max_ratio = 0.0;  ///< the lattice part's r_B
  /// The shell part: the design with the largest ratio among those of at
  /// most B centres ("centre" when only the central ball fits: r = 1), its
  /// ratio 1 / gamma and its centres. Empty, 0 and 0 with shell_covers off.
  ///@{
  std::string shell_code;
  double shell_max_ratio = 0.0;
  std::int64_t shell_count = 0;
  ///@}
  /// The refined part (2-D and 3-D, for B <= options.table.refine_max_count
  /// and n <= options.table.refine_max_dim): 1 / r with r the radius of
  /// MinimalCoveringRadius(n, B) (cover/refine.h, the table's refine_starts,
  /// refine_hops and seed), certified exactly, and its centres. 0 and 0 when
  /// it does not run, its certificate is not exact, or a shell construction
  /// decided it (that is the shell part's).
  ///@{
  double refined_max_ratio = 0.0;
  std::int64_t refined_count = 0;
  ///@}
  /// r_B: the largest ratio found with a count <= budget (the largest of the
  /// three parts), and that count; the bracket's other end, whose count
  /// exceeds the budget (for a shell or refined r_B: r_B (1 +
  /// budget_tolerance), where no design of at most B centres and no refined
  /// cover found reaches, with the fewest count known there: a larger shell
  /// design, or the centred count of `lattice`).
  double max_ratio = 0.0;               ///< r_B
  std::int64_t count_at_max_ratio = 0;  ///< N(r_B) <= budget
  double ratio_above = 0.0;             ///< the bracket's upper end
  std::int64_t count_above = 0;         ///< N(ratio_above) > budget
  /// True when both counts are exact enumerations: then r_B is exact to
  /// budget_tolerance. False when either is an estimate.
  bool exact = false;
  std::string method;    ///< how both counts were obtained
  int evaluations = 0;   ///< counts computed
  StudyOptions options;  ///< what the search used
  double seconds = 0.0;  ///< wall time of the search (timing-dependent)
  /// "n = 3, budget 100 (A3*): r_B = 3 (N = 89; N(3.003) = 113), 14 counts (0.01 s)".
  std::string BriefReport() const;
};

/// Bisection for r_B(n) (see the header comment). For r <= 1 one ball at the
/// centre covers B(0, r), so N(1) = 1 <= B and the search starts from r = 1
/// (with a lattice the count is larger there: in 24 dimensions every
/// minimal vector's cell meets the ball once r > 1/sqrt 2). For r > 1, N(r)
/// is the centred lattice count; the search doubles r from 2 until the
/// count exceeds the budget, then halves the bracket to budget_tolerance.
/// N(r) is a step function: the result is the largest ratio of the final
/// bracket whose count is <= B. Then the shell part (with shell_covers):
/// the largest 1 / gamma of the designs of at most B centres, which
/// replaces the lattice r_B if larger; then the refined part (2-D and 3-D,
/// B <= table.refine_max_count, n <= table.refine_max_dim:
/// BudgetRefinedPartRuns), which replaces
/// r_B if larger still; it is skipped, and the method says so, when
/// MinimalCoveringRadiusSeconds exceeds an hour. r_B = 1 means that no certified cover
/// of a mouth larger than eps fits the budget. Throws InvalidArgumentError if dim
/// is outside 1..24, budget is outside 1..1e15 or the options are invalid.
BudgetResult LargestRatioWithinBudget(int dim, std::int64_t budget,
                                      const StudyOptions& options = {});

/// Whether LargestRatioWithinBudget(dim, budget, options) tries its refined
/// part: 2 <= dim <= 3 (where MinimalCoveringRadius certifies its radius
/// exactly), dim <= options.table.refine_max_dim and budget <=
/// options.table.refine_max_count. Only then can table.refine_starts and
/// refine_hops change the result (also when the part is then skipped by its
/// time estimate, which they set); elsewhere it is the same whatever they
/// are, which is how stored budget rows are matched for reuse. A pure
/// function of the three fields: the options are not validated.
bool BudgetRefinedPartRuns(int dim, std::int64_t budget, const StudyOptions& options);

/// The representative n-dimensional system of the timing: ceil(n/2) point
/// masses on a line, x_{2i}' = x_{2i+1}, x_{2i+1}' = u_i (the last state a
/// single integrator x' = u when n is odd), |u_i| <= 1, mu = 0.01. df/dx is a
/// 0/1 shift (each row and column holds at most one 1), so |df/dx|_2 = 1 for
/// every u: L = 1 exactly, uniformly in u (Assumption 1). Throws unless
/// 1 <= dim <= 24.
System MakeStudySystem(int dim);

/// One measured policy time per dimension.
struct PolicyTiming {
  int dim = 0;             ///< n
  std::string system;      ///< MakeStudySystem(dim).name()
  double lipschitz = 1.0;  ///< exact for MakeStudySystem
  int samples = 0;         ///< solves measured
  /// Median wall time of one OCP solve (warm-started from the plan of the
  /// nominal start, from a start 0.01 away, as the controller's solves from
  /// the cover centres are) and of one feedback plan (RK4 of the closed loop
  /// over the same horizon), single-threaded.
  double ocp_seconds = 0.0;
  double ocp_min_seconds = 0.0;   ///< the fastest OCP solve
  double ocp_max_seconds = 0.0;   ///< the slowest OCP solve
  double feedback_seconds = 0.0;  ///< median feedback plan
  int ocp_converged = 0;          ///< of `samples` solves
  int ocp_variables = 0;          ///< K (n + m)
  std::string ocp_report;         ///< BriefReport() of the last solve, timing removed
  StudyOptions options;           ///< what the timing used
  double seconds = 0.0;           ///< the whole measurement
};

/// Measures the policies of MakeStudySystem(dim) (deterministic starts, so
/// only the *_seconds fields vary). Throws as MakeStudySystem and for
/// invalid options.
PolicyTiming TimeRepresentativePolicy(int dim, const StudyOptions& options = {});

/// ceil(n_policies / cores) policy_seconds: the wall time of a horizon's
/// precomputation with the policies spread over `cores` (no overhead
/// modelled). n_policies is a double so that estimated counts far beyond
/// 2^63 still give a (huge) time. Throws unless n_policies >= 0,
/// cores >= 1 and policy_seconds is finite and >= 0.
double HorizonSeconds(double n_policies, double policy_seconds, int cores);

/// R*_min(n, B) of the header comment in units of mu/L: (S2) at
/// a = L ceil(B / cores) policy_seconds and r = max_ratio; +inf when
/// max_ratio <= e^a. Also sets *l_delta_out to that a (if not null).
double TimedMinSteadyBound(double max_ratio, std::int64_t budget, double policy_seconds, int cores,
                           double lipschitz, double* l_delta_out = nullptr);

/// The row as one JSON object (one line, round-trip precision). Fields
/// ending in "_seconds" are timing-dependent; the rest is deterministic.
std::string StudyRowJson(const StudyRow& row);
/// The budget result as one JSON object (same conventions).
std::string BudgetResultJson(const BudgetResult& result);
/// The timing as one JSON object (measured: varies between runs).
std::string PolicyTimingJson(const PolicyTiming& timing);
/// The options that a row depends on, as a JSON object: a stored row is
/// reused only when this object is equal.
std::string StudyRowOptionsJson(const StudyOptions& options);
/// The options that a budget search depends on (as above).
std::string BudgetOptionsJson(const StudyOptions& options);
/// The options that a timing depends on (as above).
std::string TimingOptionsJson(const StudyOptions& options);

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_STUDY_H_
