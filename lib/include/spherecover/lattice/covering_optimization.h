// Copyright 2026 The spherecover Authors.
/// \file
/// Local minimisation of the lattice covering density over Gram matrices.
///
/// Method (Schurmann & Vallentin, "Computational approaches to lattice packing
/// and covering problems", Discrete Comput. Geom. 35 (2006); Dutour Sikiric,
/// Schurmann & Vallentin, Duke Math. J. 142 (2008)):
///
///  * The Delaunay triangulation of a generic Gram matrix G is computed by
///    gift wrapping: starting from one empty sphere, every facet of a known
///    Delaunay simplex is crossed by moving the centre of its circumsphere
///    along the facet normal until the sphere meets a new lattice point.
///    Simplices are stored modulo translations and x -> -x.
///  * Within the L-type (iso-Delaunay) domain of that triangulation, a
///    simplex with vertices 0, v_1..v_n (rows of V) has circumcentre c with
///    V G c = d / 2, d_i = v_i' G v_i, and squared circumradius
///    R^2(G) = d' (V G V')^{-1} d / 4, a convex function of G (matrix
///    fractional function of data linear in G). The domain itself is the
///    polyhedral cone of the empty-sphere ("wall") inequalities: for each
///    facet, the opposite vertex w of the neighbouring simplex, w = V' l,
///    satisfies w' G w - sum_i l_i v_i' G v_i >= 0, linear in G.
///    Minimising the thickness in the closure of the domain is the convex
///    determinant-maximisation problem max log det G s.t. R_k^2(G) <= 1 for
///    every simplex k and all walls >= 0. It is solved by a log-barrier
///    method whose subproblems are minimised with Ceres (BFGS line search),
///    then polished: exactly on the identified active set (KKT system) when
///    it is small, else by Newton steps on the barrier in the Gram
///    parameters (CoveringOptimizationOptions::max_kkt_polish_constraints).
///  * If the optimum lies on walls with a positive Lagrange multiplier, the
///    search steps across such a wall into the neighbouring L-type (whose
///    closure also contains the optimum, so its optimum is no worse) and
///    repeats, until no crossing improves: a local optimum over the adjacent
///    L-types.
///  * Several starts, each a random symmetric perturbation of the given Gram
///    matrix (seeded, deterministic), keep the best result.
///
/// The result's thickness is the optimum of the convex problem at the final
/// L-type, Theta = V_n / sqrt(det G) with G scaled to covering radius 1; the
/// caller can confirm it with ComputeVoronoiCell (covering_radius.h).
#ifndef SPHERECOVER_LATTICE_COVERING_OPTIMIZATION_H_
#define SPHERECOVER_LATTICE_COVERING_OPTIMIZATION_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// The Delaunay triangulation of a lattice with a generic Gram matrix, one
/// simplex per class modulo translations and x -> -x.
struct DelaunayTriangulation {
  int dim = 0;  ///< n
  /// Each simplex as an (n + 1) x n integer matrix whose rows are the
  /// coefficient vectors of its vertices, the first row zero.
  std::vector<IntMatrix> simplices;
  /// Largest squared circumradius, i.e. the squared covering radius when the
  /// triangulation is Delaunay for the Gram matrix it was computed from.
  double max_circumradius_squared = 0.0;
};

/// Throws InvalidArgumentError unless gram is symmetric positive definite with
/// 1 <= n <= 10. For a degenerate Gram matrix (a Delaunay cell that is not a
/// simplex) the result is one of the triangulations compatible with it,
/// chosen by floating-point tie breaking. The lattice vectors that can close
/// a simplex are enumerated once, up to 4.2 times radius_squared_hint (an
/// estimate of the squared covering radius; with 0, 4 times the largest
/// diagonal entry of gram) and by 1.5 times more until every circumsphere
/// found lies within it, so the hint changes the cost, not the result's
/// validity: the candidates number about (4.2 hint)^(n/2) per unit volume,
/// ten times fewer than by the diagonal for A9^5, and their scan is most of
/// the time.
DelaunayTriangulation ComputeDelaunayTriangulation(const Eigen::MatrixXd& gram,
                                                   double radius_squared_hint = 0.0);

/// Settings of MinimizeCoveringDensity; check them with IsValid.
struct CoveringOptimizationOptions {
  /// L-type moves (wall crossings) per start.
  int max_outer_iterations = 60;
  /// Number of starts; start s perturbs the given Gram matrix (normalised to
  /// trace n) by `perturbation` times a seeded random symmetric matrix.
  int starts = 1;
  /// Seed of the perturbations: start s draws from std::mt19937_64 seeded
  /// with seed + s * 0x9E3779B97F4A7C15, so results are reproducible.
  std::uint64_t seed = 1;
  /// Size of the random symmetric perturbation, relative to a Gram matrix
  /// of trace n; >= 0 and finite (0: every start is the given lattice).
  double perturbation = 1e-3;
  /// Relative size of the step across a wall.
  double wall_step = 1e-4;
  /// Blocking walls tried (largest multiplier first) before declaring a local
  /// optimum.
  int max_wall_trials = 8;
  /// Final barrier parameter (duality gap per constraint) of the BFGS
  /// barrier, in (0, 1e-3]. The active set it identifies is then polished:
  /// see max_kkt_polish_constraints.
  double barrier_final = 1e-7;
  /// An active set of at most this many constraints is solved exactly (KKT
  /// system of constraints + parameters, Ceres Levenberg-Marquardt with a
  /// dense QR, cost (constraints + n(n+1)/2)^3 per iteration). A larger one
  /// (8-D L-types have thousands) is polished by Newton's method on the log
  /// barrier of every simplex and wall of the L-type, in the n(n+1)/2 Gram
  /// parameters alone, from barrier_final down to 1e-13 (the rounding of
  /// the active slacks stops its progress near 1e-9 in 8-D, far below the
  /// BFGS barrier's stall near 1e-6). Either polish
  /// keeps the barrier solution if it does not improve on it. The Newton
  /// polish's points are strictly inside every constraint; the KKT polish's
  /// satisfy the walls to 1e-10 (the circumradii exactly, after the scaling
  /// to covering radius 1). >= 0 (0: the Newton polish always).
  int max_kkt_polish_constraints = 1000;
  /// Print progress to stderr.
  bool verbose = false;
  /// The longest a call may be estimated to take, in seconds
  /// (MinimizeCoveringDensitySeconds): beyond it the call throws
  /// InvalidArgumentError at once, naming the options and the estimate. An
  /// hour, the limit of the program (README.md); infinity turns the check
  /// off. Must be > 0.
  double max_seconds = 3600.0;

  /// True if every field is in range: max_outer_iterations >= 0, starts >= 1,
  /// perturbation finite and >= 0, wall_step in (0, 0.1), max_wall_trials >=
  /// 0, barrier_final in (0, 1e-3], max_kkt_polish_constraints >= 0,
  /// max_seconds > 0.
  /// Otherwise false, with the field and the
  /// rule in *why (if why is not null).
  bool IsValid(std::string* why) const;
};

/// The result of MinimizeCoveringDensity
/// (CONTRIBUTING.md, "Results and outcomes").
struct CoveringOptimizationSummary {
  /// Why the search stopped (of the best start).
  enum class Termination {
    kLocalOptimum,   ///< no wall crossing improves (or interior optimum)
    kMaxIterations,  ///< max_outer_iterations reached while still improving
  };
  Termination termination = Termination::kLocalOptimum;  ///< of the best start
  /// Best Gram matrix found, scaled to covering radius 1 (LLL-reduced basis).
  Eigen::MatrixXd gram;
  /// Best thickness found, Theta = V_n / sqrt(det gram) (covering radius
  /// 1); infinity if no start had a positive definite perturbed Gram matrix.
  double thickness = 0.0;
  double start_thickness = 0.0;       ///< of the first (perturbed) start
  int outer_iterations = 0;           ///< of the best start
  int best_start = 0;                 ///< index (0-based) of the start that won
  int num_simplices = 0;              ///< classes in the final triangulation
  int num_active_simplices = 0;       ///< with circumradius 1 (to 1e-7)
  int num_active_walls = 0;           ///< walls at 0 (to 1e-7)
  std::vector<double> start_results;  ///< final thickness of each start
  double seconds = 0.0;               ///< wall-clock time of all starts

  /// One line for logs: "MinimizeCoveringDensity: n=... thickness ...
  /// (start ...), local optimum, best start s of k, ...".
  std::string BriefReport() const;
};
/// "local optimum" or "max outer iterations".
const char* ToString(CoveringOptimizationSummary::Termination termination);

/// The estimated wall time, in seconds on one core of a Release build, of
/// MinimizeCoveringDensity(start, options): starts times the cost of a
/// start in the dimension (its first L-type, and up to max_wall_trials
/// neighbouring L-types for each wall crossing when max_outer_iterations
/// > 0), the cost of an L-type growing with its (n+1)!/2 simplex classes.
/// A cost model fitted to measured runs (covering_optimization.cc lists the
/// fit and its data), within a factor of 10 of the measured time on the
/// cases of tests/cover/cost_model_test.cc. Starts of one dimension differ
/// by up to 40 times (from A6*, 0.6 s; from Z6, 48 s), so other starts can
/// be that far from it. Throws InvalidArgumentError as
/// MinimizeCoveringDensity does for invalid arguments.
double MinimizeCoveringDensitySeconds(const Lattice& start,
                                      const CoveringOptimizationOptions& options = {});

/// Throws InvalidArgumentError if !options.IsValid(), start.dim() is not in
/// [1, 10], or MinimizeCoveringDensitySeconds exceeds options.max_seconds
/// (before any work).
CoveringOptimizationSummary MinimizeCoveringDensity(
    const Lattice& start, const CoveringOptimizationOptions& options = {});

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_COVERING_OPTIMIZATION_H_
