// Copyright 2026 The spherecover Authors.
// Lattice clipping internals (private): the cell geometry and the clip test
// of spherecover/cover/lattice_cover.h, exposed for the tests.
#ifndef SPHERECOVER_COVER_LATTICE_COVER_INTERNAL_H_
#define SPHERECOVER_COVER_LATTICE_COVER_INTERNAL_H_

#include <gmpxx.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
class ClosestPointDecoder;
}  // namespace spherecover

namespace spherecover::internal {

// The Voronoi cell V(0) of a lattice at its stored scale, as (a superset
// cut out by) halfspaces n_j . x <= d_j with unit normals n_j = B v_j / |B v_j|
// and d_j = |B v_j| / 2, both signs of each vector.
struct CellGeometry {
  int n = 0;
  Eigen::MatrixXd basis;           // upper triangular (Lattice::basis())
  Eigen::MatrixXd normals;         // m x n, unit rows
  Eigen::VectorXd offsets;         // m
  std::vector<IntVector> vectors;  // m signed coefficient vectors
  bool exact_cell = false;         // the rows are all Voronoi-relevant vectors
  double rho = 0.0;                // covering radius (stored scale)
  double r_in = 0.0;               // half the minimal distance
  // Exact data for the tie-breaking check (empty if unavailable).
  bool has_exact = false;
  std::vector<std::vector<mpq_class>> gram;  // exact Gram matrix
  mpq_class rho_squared;
  // Exact decoder (Cholesky frame) for the cutting planes of a superset
  // cell (exact_cell false); null otherwise.
  std::shared_ptr<const ClosestPointDecoder> decoder;
};
// The exact cell from the Voronoi-relevant vectors up to max_exact_dim (the
// default is VoronoiRelevantVectors' limit, 12); above it, the superset from
// the shortest vectors with the decoder's cutting planes. Tests pass a
// smaller max_exact_dim to compare the two in the same dimension.
CellGeometry MakeCellGeometry(const Lattice& lattice, int max_exact_dim = 12);
// MakeCellGeometry(lattice) once per process for each lattice (keyed by its
// name and data, so a user's lattice that reuses a name is its own entry);
// thread-safe. The counts and covers of lattice_cover.h take their cells
// from it.
std::shared_ptr<const CellGeometry> CachedCellGeometry(const Lattice& lattice);

// Distance-to-cell evaluation of z (the ball centre relative to the lattice
// point) against V(0): a rigorous lower bound and the solver's estimate.
struct CellDistance {
  double lower_bound = 0.0;  // a valid lower bound on dist(z, V(0))
  double estimate = 0.0;     // |z - projection| from the LDP solution
  Eigen::VectorXd lambda;    // multipliers (size m) of the normalised rows; for
                             // infeasible rows, the NNLS multipliers u that
                             // prove it (u >= 0, u'h > 0 = |A'u| up to rounding)
};
CellDistance DistanceToCell(const CellGeometry& cell, const Eigen::VectorXd& z);

// The candidates' widening: |p - c| <= (R + rho)(1 + this). Named here for
// EstimateMeanLatticeCoverCount, whose shell must contain every candidate.
inline constexpr double kCandidateWidening = 1e-9;

enum class ClipDecision { kKeep, kDrop };

struct ClipProblem {
  const CellGeometry* cell = nullptr;
  double radius = 0.0;             // ball radius at the lattice's stored scale: R rho / eps
  mpq_class radius_squared_exact;  // (R / eps)^2 rho^2, when exact
  bool radius_exact = false;
  Eigen::VectorXd offset;  // t: lattice points are B (k - t), ball at 0
  // Whether ClipStats::slack is wanted (the offset search's tie-break). It
  // needs the solver's distance estimate of every kept point in the shell;
  // without it, points proved inside by a cheap feasible point skip the solve
  // (same decisions, slack left incomplete).
  bool want_slack = true;
};

struct ClipStats {
  std::int64_t candidates = 0;
  std::int64_t solves = 0;        // LDP (NNLS) solves
  std::int64_t exact_checks = 0;  // rational tie checks
  std::int64_t exact_drops = 0;   // of which proved the tie and dropped
  std::int64_t near_drops = 0;    // dropped by the near-point bound
  std::int64_t cut_drops = 0;     // dropped by the decoder's cutting planes
  std::int64_t cuts = 0;          // cutting planes added
  std::int64_t undecided = 0;     // kept after kMaxCuts cuts without a witness
  bool over_budget = false;
  double slack = 0.0;  // sum over kept points of (radius - distance estimate);
                       // only complete when ClipProblem::want_slack
};

// Decides one candidate k (coefficients). stats may be null.
ClipDecision Decide(const ClipProblem& problem, const IntVector& k, ClipStats* stats);

// Enumerates the candidates (|B (k - t)| <= radius + rho, widened by 1e-9)
// and calls keep(k) for each kept one. Stops with over_budget once more than
// max_candidates have been seen.
ClipStats Clip(const ClipProblem& problem, std::int64_t max_candidates,
               const std::function<void(const IntVector&)>& keep);

// An unbiased estimate of what Clip(problem, ...) would count, without the
// enumeration: `paths` random descents of its enumeration tree (Knuth,
// Math. Comp. 29 (1975) 121-136), each child drawn with probability
// proportional to the Gaussian-heuristic size of its subtree, the leaf
// weighted by the inverse of its path's probability. Deterministic for a seed.
struct SampledClip {
  double kept = 0.0, kept_se = 0.0;              // estimate of the kept count, standard error
  double candidates = 0.0, candidates_se = 0.0;  // the same for the candidates
  std::int64_t paths = 0;
};
SampledClip SampleClip(const ClipProblem& problem, std::int64_t paths, std::uint64_t seed);

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_LATTICE_COVER_INTERNAL_H_
