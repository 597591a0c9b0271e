// Copyright 2026 The spherecover Authors.
// Lattice clipping internals (private): the clip test of
// spherecover/cover/lattice_cover.h (clip.cc), its sampled estimate
// (clip_estimate.cc) and the placement's offset that the covers clip at
// (offset_search.cc), on the cell geometry of cell_geometry_internal.h;
// exposed for the tests.
#ifndef SPHERECOVER_COVER_LATTICE_COVER_INTERNAL_H_
#define SPHERECOVER_COVER_LATTICE_COVER_INTERNAL_H_

#include <gmpxx.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cover/cell_geometry_internal.h"
#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover::internal {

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

// What the covers' method lines say of the clip: the rule (exact cell or
// superset; lattice_cover.h states it) and, for a superset cell, what its
// cutting planes decided.
std::string ClipRule(const CellGeometry& cell);
std::string SupersetNote(const CellGeometry& cell, const ClipStats& stats);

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

// The offset search of Placement::kOptimized (lattice_cover.h): the centred,
// deep-hole and options.optimization_starts random starts (options.seed),
// each refined by a pattern search with halving steps, minimising the clip's
// count and, on a tie, its slack. problem is the clip at the lattice's scale
// (its offset is not read). Returns t in [0,1)^n; *evaluations is the number
// of clips (at most options.max_clips when that is > 0).
Eigen::VectorXd OptimizeOffset(const ClipProblem& problem, const Lattice& lattice,
                               const LatticeCoverOptions& options, std::int64_t* evaluations);

// The offset t in [0,1)^n of Placement::kAnchored, which puts a lattice
// point at the anchor (the origin when anchor is empty), for the cell scaled
// by `scale` (y = scale B (k - t)) and stored as x = ball.center + back y.
// Throws InvalidArgumentError when the anchor is more than 2^32 cells away.
Eigen::VectorXd AnchorOffset(const CellGeometry& cell, double scale, const Eigen::MatrixXd& back,
                             const Ball& ball, const Eigen::VectorXd& anchor);

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_LATTICE_COVER_INTERNAL_H_
