// Copyright 2026 The spherecover Authors.
/// \file
/// Non-lattice cover refinement (docs/covers.md, "Refinement (Ceres)").
///
/// Two problems:
///
///  - MinimalCoveringRadius: the classical one (Zahn 1962; Nurmela &
///    Ostergard 2000 for disks): the smallest r_N such that N equal balls of
///    radius r_N cover the unit ball, i.e. the minimum over centres x_1..x_N
///    of the largest gap g(x) = max_{|y| <= 1} min_i |y - x_i|.
///  - FewerBalls: a cover of B(c, R) at radius eps with fewer centres than
///    the best lattice cover (paper Sec. V: 12 optimised lattice centres,
///    the refined cover reaches the disk-covering minimum).
///
/// Algorithm (2-D, the exact path). Multi-start from seeded random
/// configurations. Each start runs the Chebyshev-centre iteration: every
/// centre moves to the centre of the minimal enclosing circle (Welzl 1991) of
/// its Voronoi cell clipped to the disk (the cell is cut out by the N - 1
/// bisector half-planes; O(N^2) per sweep). This reaches the neighbourhood of
/// a local minimax configuration. It is then polished with Ceres (dense QR):
/// the critical points of g for the current Voronoi structure (Voronoi
/// vertices inside the disk = circumcentres of three centres; points of the
/// unit circle equidistant from two neighbouring centres; a centre's antipode
/// on the circle when it lies in its own cell) are smooth functions d_k(x)
/// of the centres, and the epigraph problem min r s.t. d_k(x) <= r is solved
/// by an exterior penalty, residuals w r and mu max(0, d_k(x) - r), with mu
/// raised over a few rounds and the structure recomputed between rounds.
/// Problems with more than 200 parameters use sparse normal Cholesky
/// (SuiteSparse) instead of dense QR.
///
/// Beyond N ~ 15 independent starts rarely land in the best basin, so in 2-D
/// MinimalCoveringRadius, and FewerBalls' fresh multi-starts (which stop
/// as soon as the cover holds at eps), then run an iterated local search (basin
/// hopping, as in Nurmela & Ostergard's repeated local optimisation): from
/// each of the `chains` best starts it makes `hops` / `chains` moves, each
/// either a Gaussian jitter of every centre (standard deviation a random
/// fraction, 5 % to 50 %, of the current radius) or the relocation of one
/// random centre to the point that attains the largest gap, followed by the
/// same Chebyshev iteration and polish. A move is kept only if it lowers the
/// exact gap. Starts are random, two-ring (the known optima for N = 7..12) or
/// concentric multi-ring (a centre or not, two to four rings with counts
/// proportional to their radii: the shape of Tan's N = 25 record). With the
/// defaults and seed 1 this reaches the published radii for N = 13..25
/// (tests/cover/refine_test.cc).
///
/// 3-D MinimalCoveringRadius (up to kRefine3DExactMaxCount = 40 centres;
/// refine3d.cc): the exact
/// structure of the gap. Its critical points are the Voronoi vertices inside
/// the ball (circumcentres of four centres), the points where Voronoi edges
/// (the lines equidistant from three centres) meet the sphere, the point of
/// each bisector-plane/sphere circle farthest from its two centres, and a
/// centre's antipodal sphere point, each kept when no centre is nearer to it
/// (all quadruples are enumerated, O(N^5): one start costs ~2 s at N = 30
/// and ~5 s at N = 40); the largest is the exact gap.
/// Each start (a spiral shell of centres at the radius where their caps
/// cover the sphere, around none, one or a few inner centres, or, every
/// fourth start, random centres) runs the Chebyshev-centre iteration (every
/// centre to the centre of the smallest ball, Welzl 1991, enclosing its
/// cell's critical points and the points of a fixed 600-point spiral of
/// the sphere nearest to it; at most max_iterations sweeps, stopped when the
/// gap stalls), then, unless its gap is 3 % above the best so far, the
/// epigraph polish on the four kinds of critical points. A start that lowers
/// the best gap is polished to convergence and followed at once by up to
/// hops / chains moves of the iterated local search (as in 2-D), until
/// `hops` moves are spent. What start s does depends only on the seed and
/// on the starts before it, so more starts never give a larger radius. With
/// the defaults and seed 1 this reaches sin theta_N for N = 4..7, theta_N
/// the published optimal covering angle of the sphere by N caps
/// (tests/cover/refine3d_test.cc; N = 8..30 in docs/covers.md, "Refinement
/// in 3-D").
///
/// 3-D FewerBalls runs every removal attempt with at most
/// kRefine3DExactMaxCount centres on the same machinery: warm starts (the
/// current centres less one, the removals whose holes are smallest first, at
/// most four, each through the Chebyshev iteration and the exact-gap polish),
/// then, if none holds at eps, the multi-start search above with its hops,
/// stopped as soon as the exact gap is <= eps / R. That search does not
/// depend on the current centres: up to the stop it is MinimalCoveringRadius's
/// with the same options, so FewerBalls reaches N centres whenever
/// MinimalCoveringRadius(3, N, options) finds a radius <= eps / R. With the
/// defaults it reaches 21 at R/eps = 2, the count E. Wynn (2012,
/// MathOverflow question 98007) proves necessary and sufficient
/// (tests/cover/refine3d_test.cc). A removal to n <= 3 centres is not tried
/// when eps < R (at most n balls of radius below 1 never cover; docs/theory.md).
///
/// More than 40 centres in 3-D (MinimalCoveringRadius, and FewerBalls'
/// removals above 40), and n >= 4 when no construction exists, use a
/// discretised minimax (sample points of the ball assigned to their nearest
/// centre, residuals max(0, |p - x_i| - r)), solved with Ceres, a heuristic
/// with no claim of reaching published values.
///
/// FewerBalls above 3-D tries, for each removal, the current centres less
/// one (each centre in turn, re-optimised), then up to `starts` fresh
/// random starts, and takes the first that VerifyCover certifies at eps.
/// Each attempt draws from a generator of its own (seeded by options.seed,
/// the count it tries and the attempt), so a run with more starts repeats
/// one with fewer up to the first removal the fewer starts miss: more
/// starts never end with more centres (tests/cover/certify_exact_nd_test.cc).
/// max_iterations and the seed have no such order (the local searches
/// end elsewhere).
///
/// Certification: the returned radius is ALWAYS the certified largest gap of
/// the returned centres, from VerifyCover (certificate.h): CertifyExact in
/// 2-D and 3-D (kExact); for n >= 4 the exact n-D check where it is
/// affordable (kExact, few centres) and otherwise CertifyEmpirical
/// (kEmpirical, a lower bound on the true gap; the summary says so). So a
/// kExact cover is genuinely valid at `radius`.
///
/// Determinism: results depend only on the arguments and options.seed
/// (std::mt19937_64, own uniform mapping); no threads are used.
/// Thread safety: the functions are reentrant.
#ifndef SPHERECOVER_COVER_REFINE_H_
#define SPHERECOVER_COVER_REFINE_H_

#include <cstdint>
#include <string>
#include <variant>

#include "spherecover/cover/ball_cover.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// The most centres for which 3-D MinimalCoveringRadius, and each removal
/// attempt of 3-D FewerBalls, run the exact critical-point search
/// (refine3d.cc; its cost grows like N^5, about 5 s a start at N = 40);
/// beyond it 3-D uses the sampled minimax.
inline constexpr int kRefine3DExactMaxCount = 40;

/// Effort and seed of MinimalCoveringRadius and FewerBalls.
struct RefineOptions {
  /// Starts of MinimalCoveringRadius (half random, half ring-shaped) and of
  /// FewerBalls' fresh multi-starts. The disk records for N <= 9 are found
  /// from 40 starts, but N = 10 (9 disks around a central one) needed ~120
  /// with seed 1 in our tests; 120 costs ~2 s for N = 12 (Release, one
  /// core). Must be >= 1.
  int starts = 120;
  /// Moves of the iterated local search (2-D: after the starts; 3-D: after
  /// each start that lowers the best gap, hops / chains at a time, in
  /// MinimalCoveringRadius and in each multi-start of FewerBalls; not used
  /// above 3-D; 0 turns it off). Must be >= 0.
  int hops = 200;
  /// Best distinct starts the hops are shared among, hops / chains each.
  /// Must be >= 1.
  int chains = 4;
  /// Sweeps of the Chebyshev-centre iteration per start. It converges
  /// linearly; 300 sweeps bring the gap within ~1e-4 of the local optimum,
  /// which the Ceres polish then closes. Must be >= 1.
  int max_iterations = 300;
  /// Seed of std::mt19937_64; the same seed gives the same result.
  std::uint64_t seed = 1;
  /// The longest a call may be estimated to take, in seconds
  /// (MinimalCoveringRadiusSeconds, FewerBallsSeconds): beyond it the call
  /// throws InvalidArgumentError at once, naming the options and the
  /// estimate, instead of running for hours or exhausting memory. An hour,
  /// the limit of the program (README.md); infinity turns the check off.
  /// Must be > 0.
  double max_seconds = 3600.0;
  /// False, with *why naming the field, value and rule, if a field is out of
  /// range.
  bool IsValid(std::string* why) const;
};

/// The result of MinimalCoveringRadius and FewerBalls (CONTRIBUTING.md,
/// "Results and outcomes").
struct RefineSummary {
  /// Why the refinement stopped.
  enum class Termination {
    kConverged,      ///< the best start was polished to a local optimum
    kNoImprovement,  ///< FewerBalls: no centre could be removed; the lattice
                     ///< cover is returned
    kReachedBudget,  ///< starts exhausted without a converged polish
    kConstruction,   ///< MinimalCoveringRadius: a certified shell
                     ///< construction (shell_cover.h) did better, or above
                     ///< 3-D exists; no local search decided the result
  };
  Termination termination = Termination::kReachedBudget;  ///< see Termination
  /// The best cover. For MinimalCoveringRadius the ball is B(0, 1) and eps is
  /// `radius`; for FewerBalls the ball and eps of the call.
  BallCover cover;
  /// The largest gap of cover.centers over cover.ball
  /// (cover.certificate.max_gap): exact in 1-3 D; above 3-D a sampled lower
  /// bound (kEmpirical), which certifies nothing.
  double radius = 0.0;
  int starts_run = 0;  ///< starts actually run, over all removal attempts
  int hops_run = 0;    ///< moves of the iterated local search made (all attempts)
  /// FewerBalls: centres of the optimised lattice cover it started from.
  int initial_count = 0;
  double seconds = 0.0;  ///< wall-clock time of the call
  std::string message;   ///< BriefReport of the final cover's certificate
  /// "refine: N = 9, radius = 0.414214 (exact), 40 starts, 200 hops, 0.3 s".
  std::string BriefReport() const;
};
/// "converged", "no-improvement", "reached-budget" or "construction"; "?"
/// if invalid.
const char* ToString(RefineSummary::Termination termination);

/// The estimated wall time, in seconds on one core of a Release build, of
/// MinimalCoveringRadius(dim, count, options): a cost model fitted to
/// measured runs (refine.cc lists the fit and its data), within a factor of
/// 10 of the measured time on the cases of tests/cover/cost_model_test.cc;
/// an estimate, not a bound. Every option that multiplies the work counts:
/// starts, hops and chains (the hops run in 2-D and in the exact 3-D
/// search), max_iterations, and the dimension and count. 0 where no search
/// runs (1-D, count <= dim, and above 3-D, where a construction is
/// returned). Throws InvalidArgumentError for the arguments
/// MinimalCoveringRadius refuses (other than the estimate itself).
double MinimalCoveringRadiusSeconds(int dim, int count, const RefineOptions& options = {});

/// The estimated wall time, in seconds (as MinimalCoveringRadiusSeconds), of
/// FewerBalls(ball, eps, lattice, options): the offset search of its
/// optimised lattice cover, and the refinement of that cover, whose size
/// is taken from the centred lattice cover (CountLatticeCover with a small
/// budget, sampled beyond it). Counts starts, hops (2-D and 3-D),
/// max_iterations, the dimension, the number of centres and, in 3-D, the
/// ratio R/eps (through L. Fejes Toth's lower bound on the radius of N balls,
/// which bounds the count the removals reach from below). Throws
/// InvalidArgumentError for the arguments FewerBalls refuses (other than the
/// estimate itself).
double FewerBallsSeconds(const Ball& ball, double eps, const Lattice& lattice,
                         const RefineOptions& options = {});

/// Smallest radius found for `count` equal balls covering the unit ball of
/// dimension `dim`. Throws InvalidArgumentError if dim < 1, count < 1, the
/// options are invalid, or MinimalCoveringRadiusSeconds exceeds
/// options.max_seconds (before any work). dim = 1 is solved in closed form
/// (r = 1 / count). count <= dim (dim >= 2) is solved exactly too: the radius is 1 (the
/// trivial cover below; no count <= n does better, docs/theory.md).
/// Otherwise the best certified shell construction with at most `count`
/// centres (shell_cover.h; padded with repeated centres) competes: the
/// simplex (count >= n + 1) gives sqrt(1 - 1/n^2), optimal for n + 1, and
/// the cross-polytope (count >= 2n) sqrt(1 - 1/n). In 2-D and 3-D the search
/// runs, the construction is checked exactly too (kExact), and it replaces
/// the search's result when smaller by more than 1e-12 relative
/// (termination kConstruction). Above 3-D, where the search's radius would be a sampled
/// lower bound only, the construction is returned whenever one exists
/// (certificate kShell, covered = true, termination kConstruction) and no
/// search runs; without one (count < n + 1 is handled above, so this does
/// not arise for the codes of lattice/spherical_code.h) the search's radius
/// is the largest gap found by a final sampled check of up to 1,000,000
/// samples and 2,000 ascents (kEmpirical, covered = false). In 1-3 D the
/// radius is the exact largest gap of the returned centres (kExact). The
/// radius is never above 1: a search that finds nothing below 1 returns the
/// trivial cover (every centre at the origin, gap exactly 1, kExact) with
/// termination kReachedBudget.
RefineSummary MinimalCoveringRadius(int dim, int count, const RefineOptions& options = {});

/// A cover of `ball` (a Euclidean ball or an ellipsoid) at radius eps with
/// as few centres as the refinement finds: starting from
/// MakeLatticeCover(kOptimized), it repeatedly removes one centre and
/// re-optimises the remaining ones (warm starts, then fresh multi-starts and,
/// in 2-D and in the exact 3-D search, the hops; see the file comment) while
/// the certified gap stays <= eps. An ellipsoid (x-c)' P (x-c) <= R^2,
/// with gaps in the norm |.|_P, is refined in y = L'(x - c) (P = L L'),
/// where it is the Euclidean ball B(0, R); the centres are mapped back and
/// certified in x with |.|_P. The returned cover has certificate.covered =
/// true and certificate.max_gap = radius <= eps: kExact in 2-D/3-D (or
/// kLattice when no centre could be removed). Above 3-D every removal is
/// decided by VerifyCover: exactly for covers of few centres (kExact, the
/// n-D check of certificate.h), else by a 20,000-sample check; the cover
/// returned is the fewest one that also passes the final check (the exact
/// one again, or up to 1,000,000 samples: kEmpirical, no gap above eps was
/// found, which is evidence, not a proof), else the lattice cover. Throws InvalidArgumentError for
/// an invalid ball, eps not finite and > 0, a lattice of another dimension, invalid options, or an
/// estimated time beyond options.max_seconds: the offset search's before it runs, and the
/// refinement's, from the lattice cover's actual size, before the refinement runs.
RefineSummary FewerBalls(const Ball& ball, double eps, const Lattice& lattice,
                         const RefineOptions& options = {});

/// FewerBalls from `start`, any cover of start.ball at radius start.eps
/// (a shell cover, a lattice cover, an earlier refinement), in place of the
/// optimised lattice cover: the same removal search, the same certificates,
/// and `start` itself (with the certificate VerifyCover gives it, kept in
/// summary.cover; termination kNoImprovement) when no centre can be removed.
/// `start` must be proved to cover: VerifyCover(start) covered and not
/// kEmpirical (exact in 1-3 D and for few centres above, certificate.h).
/// Throws InvalidArgumentError for an invalid ball, eps not finite and > 0,
/// centres that are not a dim x N matrix of finite numbers (N >= 1), invalid
/// options, a start that is not so certified, or FewerBallsSeconds(start,
/// options) beyond options.max_seconds (before the removals).
RefineSummary FewerBalls(const BallCover& start, const RefineOptions& options = {});

/// The estimated wall time of FewerBalls(start, options), in seconds: the
/// refinement's cost model of FewerBallsSeconds for start.count() centres
/// (VerifyCover of the start is not included). Throws InvalidArgumentError
/// for an invalid ball or options.
double FewerBallsSeconds(const BallCover& start, const RefineOptions& options = {});

/// Why TryFewerBalls did not run: the estimated wall time of a stage of the
/// call exceeds options.max_seconds. The estimate is checked before the
/// stage runs, so nothing beyond the checks named under FewerBalls has been
/// done (the optimised lattice cover is built before its refinement's
/// estimate; a start cover is verified before it).
struct FewerBallsOverBudget {
  /// The stage whose estimate is beyond the limit.
  enum class Stage {
    kOffsetSearch,  ///< the offset search of the optimised lattice cover
    kRefinement,    ///< the removals from the start cover
  };
  Stage stage = Stage::kRefinement;  ///< see Stage
  double estimate_seconds = 0.0;     ///< the stage's estimate: > max_seconds
  double max_seconds = 0.0;          ///< options.max_seconds
  /// Centres of the cover the removals would start from (the optimised
  /// lattice cover, or `start`), whose number the estimate is taken from;
  /// 0 for kOffsetSearch, where that cover is not built.
  std::int64_t centres = 0;
  /// The InvalidArgumentError text FewerBalls throws instead: the call, the
  /// options that multiply the work, the estimate and the advice.
  std::string message;
};

/// TryFewerBalls' outcome: the summary FewerBalls returns, or the reason it
/// did not run. A caller for whom a call beyond the limit is a result to
/// record, not an error (the covering table's rows), asks once and gets the
/// estimate as data instead of estimating first and calling again.
using FewerBallsOutcome = std::variant<RefineSummary, FewerBallsOverBudget>;

/// FewerBalls(ball, eps, lattice, options) and FewerBalls(start, options),
/// with an estimate beyond options.max_seconds returned as a
/// FewerBallsOverBudget instead of thrown; the same checks in the same
/// order, the same estimates, and the same summary when the call runs.
/// Throws InvalidArgumentError for everything else FewerBalls refuses.
///@{
FewerBallsOutcome TryFewerBalls(const Ball& ball, double eps, const Lattice& lattice,
                                const RefineOptions& options = {});
FewerBallsOutcome TryFewerBalls(const BallCover& start, const RefineOptions& options = {});
///@}

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_REFINE_H_
