// Copyright 2026 The spherecover Authors.
// The rounding of stored centres, shared by the lattice and shell covers,
// and the cost model of the lattice covers' clips and offset search.
#ifndef SPHERECOVER_COVER_PLACEMENT_INTERNAL_H_
#define SPHERECOVER_COVER_PLACEMENT_INTERNAL_H_

#include <Eigen/Core>

#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover::internal {

// The covering radius at which a cover is built, so that the centres as
// stored (doubles near the ball's centre c) still cover the ball at eps.
// Storing x = c + back y rounds each coordinate by up to half an ulp of its
// magnitude, which moves a centre by at most
//   delta = |L'|_2 sqrt(n) ulp(M) / 2,  M = max_k |c_k| + |back|_2 (R + 2 eps)
// in the ball's norm (the centres lie within R + eps of c); a point within
// eps - delta of the intended centre is within eps of the stored one.
// Below 1e-13 eps the shift is left to the certificates' relative tolerance
// (kCoverTolerance = 1e-12), which already absorbs the rounding of y itself:
// so a ball at the origin, and every table and study row, is unchanged.
// Above 1e-6 eps the coordinates cannot resolve eps (a centre near 1e7 with
// eps = 1e-8): refused, with an InvalidArgumentError that starts with `who`,
// rather than certified. `lt` is L' (the identity for a Euclidean ball).
double PlacementEps(const Ball& ball, double eps, const Eigen::MatrixXd& lt, const char* who);

// The frame of a ball's norm: *lt = L' (P = L L'; the identity for a
// Euclidean ball), so that |x|_P = |L' x|, and *back = L'^{-1}, so that a
// centre is stored as x = c + back y.
void NormFrame(const Ball& ball, Eigen::MatrixXd* lt, Eigen::MatrixXd* back);

// The estimated wall time, in seconds on one core of a Release build, of
// MakeLatticeCover (`builds_cover`) or CountLatticeCover(ball, eps,
// lattice, options): the clip of the candidates (capped by
// options.max_points, beyond four times which no clip runs), times the
// clips of the offset search for kOptimized (options.optimization_starts,
// options.max_clips), with a cost per candidate that grows with the
// dimension and the rows of the lattice's cell, and for MakeLatticeCover
// the storing of the centres. A cost model fitted to measured runs (placement.cc lists the fit
// and its data), within a factor of 10 of the measured time on the cases of
// tests/cover/cost_model_test.cc. 0 for arguments the entry points refuse
// (they say why). Builds the lattice's cell geometry (cached; up to a
// second in 12-D).
double LatticeCoverSeconds(const Ball& ball, double eps, const Lattice& lattice,
                           const LatticeCoverOptions& options, bool builds_cover);

// The same for RankLatticesByCount (CountLatticeCover of every certified
// lattice of the ball's dimension).
double RankLatticesSeconds(const Ball& ball, double eps, const Catalog& catalog,
                           const LatticeCoverOptions& options);

// The longest an offset search or clip of the program and of the
// refinement's starting cover may be estimated to take: an hour (README.md).
inline constexpr double kMaxLatticeCoverSeconds = 3600.0;

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_PLACEMENT_INTERNAL_H_
