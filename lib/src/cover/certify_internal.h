// Copyright 2026 The spherecover Authors.
// Private helpers shared by the cover checkers (certify_exact.cc,
// certify_empirical.cc). Not installed.
#ifndef SPHERECOVER_SRC_COVER_CERTIFY_INTERNAL_H_
#define SPHERECOVER_SRC_COVER_CERTIFY_INTERNAL_H_

#include <Eigen/Core>

#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/certificate.h"

namespace spherecover {
namespace internal {

// Throws InvalidArgumentError: invalid ball, eps not finite or <= 0, no
// centres, centres of the wrong dimension or non-finite.
void ValidateCoverForCheck(const BallCover& cover);

// The cover in coordinates relative to the ball's centre c, made Euclidean:
// y = L' (x - c) (P = L L'), or y = x - c when the ball is Euclidean. So
// `center` is always 0, and a certificate holds at any offset of the ball
// (no rounding of |c| enters the distances). ToOriginal maps a point back.
struct EuclideanCover {
  Eigen::VectorXd center;   // 0: the ball's centre in these coordinates
  Eigen::VectorXd origin;   // the ball's centre c in the original coordinates
  double radius = 0.0;
  Eigen::MatrixXd centers;  // dim x N
  Eigen::MatrixXd Lt;       // L' (upper triangular); empty when Euclidean
  Eigen::VectorXd ToOriginal(const Eigen::VectorXd& y) const;
};
EuclideanCover ToEuclidean(const BallCover& cover);

double NearestDistanceBruteForce(const Eigen::MatrixXd& centers, const Eigen::VectorXd& x);

// The exact candidate method with every pair, triple and quadruple of
// centres in place of the Delaunay ones (O(N^4) in 3-D): a superset of the
// candidates, so the same maximum. Used for tiny or degenerate inputs and by
// tests as a cross-check of the CGAL path. dim 2 or 3.
Certificate CertifyExactBruteForce(const BallCover& cover);

// covered = max_gap <= eps (1 + kCoverTolerance).
inline bool GapCovered(double max_gap, double eps) {
  return max_gap <= eps * (1.0 + kCoverTolerance);
}

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_SRC_COVER_CERTIFY_INTERNAL_H_
