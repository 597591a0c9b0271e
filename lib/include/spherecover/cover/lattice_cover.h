// Copyright 2026 The spherecover Authors.
/// \file
/// Lattice ball covers: scale a lattice, place it, clip it to the ball.
///
/// The construction of the paper's Sec. III-B (Fig. 2 and the example of
/// Sec. V, Fig. 4): a lattice L of covering radius rho is scaled by eps / rho,
/// so that every point of R^n lies within eps of a lattice point, and then
/// clipped to the ball B(c, R): a lattice point p is kept iff its Voronoi cell
/// V(p) = p + V(0) meets the OPEN ball, i.e. dist(c, V(p)) < R.
///
/// Why the open ball is enough (and is the tight rule). Let x be any point of
/// the closed ball. The finitely many cells containing x cover a
/// neighbourhood U of x; U meets the interior of the ball in a non-empty open
/// set, which the cell boundaries (measure zero) cannot fill, so the interior
/// of one of those cells V(q) meets int B, and q is kept. Then
/// |x - q| <= rho(scaled) = eps. Cells that touch the ball only on its
/// boundary sphere (the six outer cells of the paper's Fig. 2, tangent at deep
/// holes when R = 2 eps) are therefore redundant and dropped, giving N = 7.
///
/// The clip test (conservative and tight: docs/covers.md, "Lattice
/// covers and the clip rule"):
///   1. candidates: the lattice points with |p - c| <= R + eps (Fincke-Pohst
///      style enumeration around c in the lattice's triangular basis, with a
///      relative widening of 1e-9 so that rounding never loses one);
///   2. quick accept when |p - c| - r_in < R (r_in = half the minimal
///      distance: B(p, r_in) is inside V(p));
///   3. otherwise p is dropped only if a separating hyperplane PROVES
///      dist(c, V(p)) >= R: the projection of c onto V(p) is computed as a
///      least-distance problem (Lawson & Hanson, "Solving Least Squares
///      Problems", 1974, ch. 23, LDP via NNLS) whose multipliers lambda >= 0
///      aggregate the cell's inequalities a_v.x <= |a_v|^2 / 2 into one valid
///      inequality; its distance from c is a rigorous lower bound whatever the
///      solver's accuracy, and p is dropped only when that bound exceeds
///      R (1 + 1e-11) (a margin far above the rounding of the bound).
///      The solve stops as soon as its outcome is proved: the most violated
///      halfspace alone, then the multipliers u >= 0 of every NNLS iterate,
///      give such bounds; and each iterate's primal point (the first is c
///      itself), pulled towards p until it enters V(p), is a point of the
///      cell at a known distance from c, so p is kept once that distance is
///      below R (1 - 1e-9). Both exits give the decision of the full solve;
///      the keep exit is not used by the offset search, which tie-breaks on
///      the solver's distances;
///   4. in the narrow band where the bound and the projection both lie
///      within 1e-9 R of R (exact tangency), the decision is made in exact
///      GMP rational arithmetic when the data are exact (rational Gram
///      matrix, exact rho^2; R, eps and the offset are taken as the exact
///      rationals their doubles denote): the active set of the numerical
///      projection is re-solved exactly, its KKT conditions are verified, and
///      dist^2 is compared with R^2 exactly. When anything is not exact or the
///      verification fails, p is kept.
/// The cell V(0) is cut out by the Voronoi-relevant vectors
/// (VoronoiRelevantVectors) for n <= 12, so step 3 is the exact distance. For
/// n > 12, relevant vectors are out of reach; the test then uses the
/// halfspaces of the shortest vectors (at most 4096 pairs): V(0) lies in each
/// {x : x.v <= |v|^2/2} for ANY lattice vector v, so the polytope they cut is
/// a superset of V(0), the distance to it is a lower bound on dist(c, V(p)),
/// and dropping on it is still conservative. Two more bounds make it tight:
///   - the near-point bound: for a lattice point q near c (the nearest, and
///     those within r_in of its distance, at most 256), V(p) lies in the bisector
///     halfspace of p and q, at distance (|c-p|^2 - |c-q|^2) / (2|p-q|) from
///     c; with q = c (centred) it drops every p with |p - c| > 2R;
///   - cutting planes (Kelley's method with the lattice's exact decoder,
///     MakeDecoder): X is a point of the current rows' polytope within R of c
///     (the superset solve's nearest point or its early keep, then the
///     nearest point of the rows' LDP); if X's nearest lattice point is p, X
///     lies in V(p) within R of c and p is kept with that witness; otherwise
///     the bisector of p and X's nearest point cuts X off and is added. At
///     most 64 cuts per candidate; a candidate still undecided is kept.
/// With both, a kept point has a witness of V(p) in the ball, so the clip is
/// exact in practice above 12 dimensions too (tests/cover/clip_test.cc
/// checks it against the exact cell up to 8 dimensions and against closed
/// forms for Z^n, A_n* and Leech). The bound max(that, |p - c| - eps) is used.
///
/// Placement. kCentered puts a lattice point at c (paper Fig. 2). kOptimized
/// searches the offset of the lattice (in coefficient space, over the
/// fundamental cell [0,1)^n) for the smallest N: the centred and deep-hole
/// offsets plus random starts (std::mt19937_64 seeded with options.seed),
/// each followed by a pattern search with halving steps. With
/// options.max_clips > 0 the search stops at that many clips: every start is
/// evaluated first, then the pattern searches run from the best starts down
/// while clips remain (so a cap too small for one search still compares the
/// centred and deep-hole offsets). Rotations are not
/// searched: the ball is invariant under rotations about c, and every rigid
/// motion is a rotation about c followed by a translation, so the count N
/// depends on the offset alone (in every dimension). For an ellipsoid the
/// search is done after the reduction below, where the same holds.
/// kAnchored puts a lattice point at options.anchor (the origin when anchor
/// is empty): the covers of different balls at the same eps (and the same P)
/// then take their centres from one fixed lattice, which is what a controller
/// needs when it precomputes or caches its nominal policies on a fixed grid
/// (the paper's Sec. III-B covers every mouth separately; a fixed grid makes
/// the centres of successive horizons shared). The anchor enters only through
/// the offset t = frac(-B^-1 y_a / s) in coefficient space (y_a the anchor in
/// the reduced coordinates below, B the lattice basis, s the scale), so a
/// centre differs from the exact translate of the anchor by the rounding of
/// that reduction, about 1e-16 |anchor - c| / eps relative to eps. The
/// certificate is for the centres returned, whatever that rounding.
///
/// Ellipsoids. For P != empty the set is {x : (x-c)' P (x-c) <= R^2} and the
/// distance |x|_P. With P = L L' (Cholesky), y = L'(x - c) maps the set onto
/// the Euclidean ball B(0, R) and |.|_P onto |.|; the cover is built there and
/// its centres are mapped back by x = c + L'^{-1} y.
///
/// Thread safety: the functions are reentrant; they read the lattice only.
/// Each lattice's Voronoi cell (or superset cell above 12 dimensions) is
/// built on its first use and kept for the process, shared between threads
/// under a lock (at most 64 cells of a few MB; keyed by the lattice's name
/// and data): the relevant vectors of a 12-D lattice take up to a second,
/// and a budget search counts the same lattice dozens of times.
#ifndef SPHERECOVER_COVER_LATTICE_COVER_H_
#define SPHERECOVER_COVER_LATTICE_COVER_H_

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "spherecover/cover/ball_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// Placement, budget and seed of MakeLatticeCover and CountLatticeCover.
struct LatticeCoverOptions {
  /// Where the lattice sits relative to the ball's centre.
  enum class Placement {
    kCentered,   ///< a lattice point at the centre (paper Fig. 2)
    kOptimized,  ///< the offset minimising N (see the file comment)
    kAnchored,   ///< a lattice point at anchor: one fixed lattice for all balls
  };
  Placement placement = Placement::kCentered;  ///< paper Fig. 2 by default
  /// Budget of candidate lattice points (those within R + eps of the centre)
  /// per clip. 5e6 candidates of dimension <= 24 take ~1 GB at most and a few
  /// seconds; beyond it MakeLatticeCover throws and CountLatticeCover
  /// estimates. Must be >= 1.
  std::int64_t max_points = 5'000'000;
  /// Random starts of the offset search (kOptimized), in addition to the
  /// centred and deep-hole offsets. 24 starts find the best offset of the
  /// paper's example in a few milliseconds; each start costs about
  /// 4 n log2(64) clips. Must be >= 0.
  int optimization_starts = 24;
  /// Cap on the clips of the offset search (kOptimized; the file comment says
  /// what is searched first); 0 means no cap. A cap below the 2 +
  /// optimization_starts evaluations of the starts evaluates the first
  /// max_clips of them (centred, deep hole, random) and stops. Must be >= 0.
  std::int64_t max_clips = 0;
  /// Random descents of the enumeration tree behind an estimate of
  /// CountLatticeCover (beyond max_points): the estimate's standard error
  /// falls as 1/sqrt(estimate_paths); 4000 give 0.5-4 % in dimensions 7 to 24
  /// and cost one clip decision each (well under a second below 20
  /// dimensions, about 1-2 s for Leech). 0 selects the volume formula
  /// vol(B(R + t)) / vol(cell) instead (free, but 0.45-1.43 times the count
  /// where that is known, as little as 0.14 times the sampled estimate in 22
  /// dimensions, and without an error bar). Must be >= 0.
  std::int64_t estimate_paths = 4000;
  /// Seed of the offset search and of the estimate; results are identical
  /// for a seed.
  std::uint64_t seed = 1;
  /// kAnchored only: a point of the lattice's translate, in the ball's
  /// coordinates x (size n, finite); empty means the origin. Must be empty
  /// for the other placements, so that it is never silently ignored.
  Eigen::VectorXd anchor;
  /// The longest a call may be estimated to take, in seconds
  /// (LatticeCoverSeconds): beyond it MakeLatticeCover and
  /// CountLatticeCover throw InvalidArgumentError at once, naming the
  /// options and the estimate, instead of running for hours. An hour
  /// (kMaxLatticeCoverSeconds, the limit of the program, README.md);
  /// infinity turns the check off (the covering tables and the study, which
  /// budget their work themselves, do). Must be > 0.
  double max_seconds = 3600.0;
  /// False, with *why naming the field, value and rule, if a field is out of
  /// range.
  bool IsValid(std::string* why) const;
};

/// The default of LatticeCoverOptions::max_seconds and the program's limit
/// on a lattice cover's estimated time: an hour.
inline constexpr double kMaxLatticeCoverSeconds = 3600.0;
/// "centered", "optimized" or "anchored" (as in method strings); "?" if
/// invalid.
const char* ToString(LatticeCoverOptions::Placement placement);

/// The lattice cover of ball (Euclidean or ellipsoidal) at radius eps.
/// centers are the kept lattice points; certificate is kLattice with
/// covered = true, max_gap = eps (the covering radius of the scaled lattice),
/// witness a deep hole of the scaled lattice inside the ball (else the
/// centre), and a method line naming lattice, placement and clip rule.
/// method is "lattice:<name>:<placement>", lattice the lattice's name.
/// Throws InvalidArgumentError (naming the argument and value) if eps is not
/// finite and > 0, the ball is invalid (Ball::Validate), the dimensions
/// differ (ball, lattice and a non-empty options.anchor), the lattice has no
/// certified covering radius (kComputed,
/// kLiterature, or a proven kUpperBound, which is then what is scaled to
/// eps, so the true covering radius is at most eps; a kLowerBound entry is
/// refused), the options are invalid, or
/// the candidates exceed options.max_points (the message gives the estimated
/// count; use CountLatticeCover), or LatticeCoverSeconds exceeds
/// options.max_seconds (before any work).
BallCover MakeLatticeCover(const Ball& ball, double eps, const Lattice& lattice,
                           const LatticeCoverOptions& options = {});

/// The result of CountLatticeCover.
struct LatticeCoverCount {
  /// Number of centres N (exact or estimated); an estimate beyond 2^63 - 1
  /// saturates there, with `saturated` set and the estimate in `value`.
  std::int64_t count = 0;
  /// True when count is the exact number of centres MakeLatticeCover gives
  /// (same placement and seed); false for an estimate.
  bool exact = false;
  /// "enumeration: <candidates> candidates" or "estimate: ..." with the rule.
  std::string method;
  /// The standard error of an estimate by sampling (0 when exact, and for
  /// the volume formula, which has none).
  double standard_error = 0.0;
  /// N as a double: the estimate itself (unrounded), or the exact count.
  double value = 0.0;
  /// True when the estimate exceeds what std::int64_t holds: count is then
  /// std::numeric_limits<std::int64_t>::max(), not the estimate.
  bool saturated() const { return count == std::numeric_limits<std::int64_t>::max(); }
};

/// The number of centres of MakeLatticeCover without listing them: exact by
/// enumeration when the candidates fit options.max_points, otherwise an
/// estimate (exact = false). The estimate is unbiased: options.estimate_paths
/// random descents of the clip's enumeration tree (D. E. Knuth, "Estimating
/// the efficiency of backtrack programs", Math. Comp. 29 (1975) 121-136),
/// each child drawn with probability proportional to the Gaussian-heuristic
/// size of its subtree and each leaf decided by the clip test itself,
/// weighted by the inverse of its path's probability; standard_error is the
/// sample's. Where both are known the tests require it within 4 standard
/// errors of the exact count (tests/cover/clip_test.cc, lattice_cover_test.cc). With
/// estimate_paths = 0 it is the volume formula vol(B(R + t)) / vol(cell),
/// t = (r_in + eps) / 2 the mean of the cell's in- and circumradius. For
/// kOptimized the offset search needs exact clips, so the estimate is of the
/// centred placement, and the method says so. Same argument checks as
/// MakeLatticeCover (options.max_seconds included) except the budget.
LatticeCoverCount CountLatticeCover(const Ball& ball, double eps, const Lattice& lattice,
                                    const LatticeCoverOptions& options = {});

/// The estimated wall time, in seconds on one core of a Release build, of
/// MakeLatticeCover (`builds_cover`) or CountLatticeCover(ball, eps,
/// lattice, options): the clip of the candidates (capped by
/// options.max_points, beyond four times which no clip runs), times the
/// clips of the offset search for kOptimized (options.optimization_starts,
/// options.max_clips), with a cost per candidate that grows with the
/// dimension and the rows of the lattice's cell, and for MakeLatticeCover
/// the storing of the centres. A cost model fitted to measured runs
/// (placement.cc lists the fit and its data), within a factor of 10 of the
/// measured time on the cases of tests/cover/cost_model_test.cc; an
/// estimate, not a bound. 0 for arguments the entry points refuse (they say
/// why). Builds the lattice's cell geometry (cached; up to a second in
/// 12-D).
double LatticeCoverSeconds(const Ball& ball, double eps, const Lattice& lattice,
                           const LatticeCoverOptions& options = {}, bool builds_cover = true);

/// The result of EstimateMeanLatticeCoverCount.
struct MeanLatticeCoverCount {
  double mean = 0.0;            ///< the estimate of E_s N(s)
  double standard_error = 0.0;  ///< its standard error (one sigma)
  std::int64_t samples = 0;     ///< points drawn in the shell
  std::int64_t kept = 0;        ///< of which the clip test kept
  /// The estimator, the sample counts, the standard error and the seed.
  std::string method;
};

/// The mean, over a uniformly random offset s of the lattice, of the number
/// N(s) of centres of MakeLatticeCover at that offset (the clip's count, so
/// conservative above 12 dimensions like the clip), by Monte Carlo.
///
/// Why it is worth having: N is integer valued, so some offset has
/// N(s) <= E_s N(s). The mean is therefore an upper bound on what the offset
/// search (kOptimized) looks for, and its estimate is available where the
/// search, or even one clip, is beyond any budget (dimension 24 needs 1e8 to
/// 1e17 centres).
///
/// The estimator. By Fubini, E_s N(s) = vol{y : the clip keeps a lattice
/// point at y} / vol(cell), in the reduced coordinates of lattice_cover.h
/// (ball B(0, R), cells y + V). A point at |y| <= R is always kept and one
/// beyond R + rho never, so E_s N(s) = (V_n / vol(cell)) (R^n + ((R + rho)^n
/// - R^n) p), with p the probability that the clip test keeps a lattice point
/// placed uniformly at random in the shell R < |y| <= R + rho. p is
/// estimated from `samples` such points (each costs one clip decision); the
/// standard error is that of a binomial proportion. For an exact Voronoi cell
/// the set is the Minkowski sum B + V, so by Steiner's formula the mean is
/// sum_k W_k R^k / vol(cell) (for Z^n, sum_k C(n, k) V_k R^k): the tests' oracle.
///
/// Deterministic for a seed. Same argument checks as CountLatticeCover (an
/// ellipsoid is reduced to B(0, R) the same way); throws InvalidArgumentError
/// unless samples >= 1.
MeanLatticeCoverCount EstimateMeanLatticeCoverCount(const Ball& ball, double eps,
                                                    const Lattice& lattice, std::int64_t samples,
                                                    std::uint64_t seed);

/// CertifiedLattices and PreferOnTie, which pick the lattices ranked here,
/// are declared in spherecover/lattice/catalog.h.

/// One lattice of RankLatticesByCount with its count.
struct LatticeCandidate {
  const Lattice* lattice = nullptr;  ///< a lattice of the catalog passed in
  LatticeCoverCount count;           ///< CountLatticeCover with the call's options
};

/// Every lattice of `catalog` with the ball's dimension whose covering
/// radius is certified (kComputed, kLiterature or kUpperBound; the ones
/// MakeLatticeCover accepts), with its CountLatticeCover under `options`,
/// fewest centres first: count ascending, then an exact count before an
/// estimate, then catalog.BestCovering(n), then the smaller thickness, then
/// the name. So the first is the
/// lattice whose cover of this ball is smallest, which best_covering(n),
/// the thinnest lattice, is not at every ratio (docs/covers.md: in 8-D
/// A8* beats SC8 at R/eps = 1.25 and 3). Where a count is an estimate
/// (beyond options.max_points) the order rests on it, and the estimate's
/// standard error can exceed the margin;
/// whatever is chosen, the cover MakeLatticeCover builds from it is
/// certified by construction. Costs one CountLatticeCover per candidate
/// (the offset search for each, with kOptimized). Same argument checks as
/// CountLatticeCover; throws InvalidArgumentError if the catalog has no
/// certified lattice of that dimension.
std::vector<LatticeCandidate> RankLatticesByCount(const Ball& ball, double eps,
                                                  const Catalog& catalog,
                                                  const LatticeCoverOptions& options = {});

/// The estimated wall time of RankLatticesByCount: the sum of
/// LatticeCoverSeconds (without storing centres) over the catalog's
/// certified lattices of the ball's dimension. Each CountLatticeCover it
/// makes checks options.max_seconds on its own; this is the whole.
double RankLatticesSeconds(const Ball& ball, double eps, const Catalog& catalog,
                           const LatticeCoverOptions& options = {});

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_LATTICE_COVER_H_
