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
// For an ellipsoid eps is first lowered to eps' with MetricGapBound(eps')
// = eps, the allowance for the P-norm's rounding (MetricAllowance in
// certify_internal.h), and a P too ill-conditioned for that is refused.
double PlacementEps(const Ball& ball, double eps, const Eigen::MatrixXd& lt, const char* who);

// The frame of a ball's norm: *lt = L' (P = L L'; the identity for a
// Euclidean ball), so that |x|_P = |L' x|, and *back = L'^{-1}, so that a
// centre is stored as x = c + back y.
void NormFrame(const Ball& ball, Eigen::MatrixXd* lt, Eigen::MatrixXd* back);

// The public cost model and limit (lattice_cover.h), under the names the
// library's own callers use.
using spherecover::kMaxLatticeCoverSeconds;
using spherecover::LatticeCoverSeconds;
using spherecover::RankLatticesSeconds;

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_PLACEMENT_INTERNAL_H_
