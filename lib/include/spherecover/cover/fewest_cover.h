// Copyright 2026 The spherecover Authors.
/// \file
/// The fewest certified cover of a ball over every method: lattice clips
/// (every certified catalog lattice, lattice_cover.h), shell covers
/// (shell_cover.h) and, in 2-D and 3-D where its certificate is exact, the
/// refinement of the fewest lattice cover (refine.h).
///
/// Only certified covers compete: a lattice clip (kLattice), a shell cover
/// (kShell) or an exactly checked refined cover (kExact). Above 3-D the
/// refinement's covers carry a sampled certificate only, so they are not
/// candidates here (`spherecover cover --refine` still computes them).
///
/// Thread safety: the functions are reentrant.
#ifndef SPHERECOVER_COVER_FEWEST_COVER_H_
#define SPHERECOVER_COVER_FEWEST_COVER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"

namespace spherecover {

/// Which methods compete, and their settings.
struct FewestCoverOptions {
  /// Placement, seed and budget of the lattice clips (every certified
  /// lattice of the catalog is counted with these).
  LatticeCoverOptions lattice;
  ShellCoverOptions shell;  ///< the codes of the shell covers
  /// Refine the fewest lattice cover in 2-D and 3-D when it has at most
  /// MaxRefineCentres(n) centres (that refinement takes seconds to a
  /// minute), and in 4-D the shell cover (FewerBalls from it) when it has
  /// more than n + 1 and at most MaxRefineCentres(n) centres. A refined
  /// cover competes only when its certificate is exact (kExact).
  bool refine = true;
  RefineOptions refine_options;  ///< starts, hops and seed of the refinement
  /// The longest the whole call may be estimated to take, in seconds
  /// (FewestCoverSeconds): beyond it the call throws InvalidArgumentError
  /// before any work. An hour, the limit of the program (README.md);
  /// infinity turns the check off. Must be > 0. (The refinement also obeys
  /// refine_options.max_seconds.)
  double max_seconds = 3600.0;
  /// False, with *why naming the field and value, if a setting is invalid.
  bool IsValid(std::string* why) const;
};

/// The largest cover FewestCover and `spherecover cover --refine` refine in
/// dimension n: 10000 (1-D), 150 (2-D), 60 (3-D), 30 above (in 4-D the
/// shell cover, FewestCoverOptions::refine).
std::int64_t MaxRefineCentres(int dim);

/// One method's count for the ball.
struct CoverCandidate {
  /// The method: a lattice clip, a shell cover or a refined cover.
  enum class Kind { kLattice, kShell, kRefined };
  Kind kind = Kind::kLattice;  ///< which method
  /// "lattice:A3*:centered", "shell:cross-polytope", "refined" (the
  /// BallCover::method of the cover it gives).
  std::string method;
  const Lattice* lattice = nullptr;  ///< kLattice: the lattice (of the catalog)
  std::int64_t count = 0;            ///< its number of centres
  /// False for a lattice count beyond the budget (an estimate: the cover is
  /// not built, and an estimate never wins over an exact count it exceeds).
  bool exact = true;
};

/// The candidates of FewestCoverCount, fewest first, and the winner.
struct FewestCoverRanking {
  /// Every method that produced a count, sorted by count; on a tie an
  /// exact count first, then lattice before shell before refined (a
  /// lattice cover finds its nearest centre by one decode).
  std::vector<CoverCandidate> candidates;
  /// candidates.front(): the fewest.
  const CoverCandidate& best() const { return candidates.front(); }
};

/// The estimated wall time, in seconds on one core of a Release build, of
/// CountFewestCover or MakeFewestCover: the count of every certified
/// lattice with options.lattice (its placement, offset search and budget;
/// the cost model of the lattice covers, lib/src/cover/placement.cc) and,
/// in 2-D and 3-D, the refinement (FewerBallsSeconds) of best_covering(n)'s
/// cover when it has at most MaxRefineCentres(n) centres, and in 4-D that
/// of the shell cover (as FewestCoverOptions::refine says). An estimate, not
/// a bound. Throws InvalidArgumentError as CountFewestCover does for
/// invalid arguments.
double FewestCoverSeconds(const Ball& ball, double eps, const Catalog& catalog,
                          const FewestCoverOptions& options = {});

/// The counts of every method without building the covers, except the
/// refinement, which is run (it has no count without its cover). Throws
/// InvalidArgumentError for an invalid ball, eps not finite and > 0,
/// invalid options, or a FewestCoverSeconds estimate beyond
/// options.max_seconds (before any work).
FewestCoverRanking CountFewestCover(const Ball& ball, double eps, const Catalog& catalog,
                                    const FewestCoverOptions& options = {});

/// The cover of the first candidate of CountFewestCover (its centres and
/// certificate; method names the winner). *ranking, if given, receives the
/// ranking. Throws InvalidArgumentError as CountFewestCover does, and when
/// the fewest is a lattice cover beyond options.lattice.max_points.
BallCover MakeFewestCover(const Ball& ball, double eps, const Catalog& catalog,
                          const FewestCoverOptions& options = {},
                          FewestCoverRanking* ranking = nullptr);

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_FEWEST_COVER_H_
