// Copyright 2026 The spherecover Authors.
// Private helpers shared by the cover checkers (certify_exact.cc,
// certify_exact_nd.cc, certify_empirical.cc). Not installed.
#ifndef SPHERECOVER_SRC_COVER_CERTIFY_INTERNAL_H_
#define SPHERECOVER_SRC_COVER_CERTIFY_INTERNAL_H_

#include <Eigen/Core>
#include <cstdint>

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
  Eigen::VectorXd center;  // 0: the ball's centre in these coordinates
  Eigen::VectorXd origin;  // the ball's centre c in the original coordinates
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

// The exact largest gap in any dimension (certify_exact_nd.cc), from the
// faces of the Voronoi diagram of the centres that meet the ball: depth-first
// over subsets S of centres (increasing indices, affinely independent), a
// subset kept when a least-distance solve does not prove its face outside the
// ball (a superset's face lies in the subset's, so a dropped face drops all
// its supersets); each kept face gives the critical points of the distance on
// its flat cut by the sphere (and a Voronoi vertex for n + 1 centres), and
// the largest nearest-centre distance over them is the gap (docs/theory.md,
// 7a). Stops, with completed = false and no certificate, before the work of
// its least-distance solves (m n^2 for a face of m rows in n dimensions)
// would exceed max_work. When completed:
// kind kExact, max_gap and witness, covered iff the gap plus the candidates'
// rounding allowance (`upper`) is <= eps (1 + kCoverTolerance), and a method
// line with the faces visited and candidates evaluated. Validates like
// CertifyExact; any dimension >= 1.
struct ExactNdResult {
  bool completed = false;
  Certificate certificate;      // valid when completed
  std::int64_t faces = 0;       // faces visited (kept subsets)
  std::int64_t face_tests = 0;  // least-distance solves
  double work = 0.0;            // their sum of m n^2
  std::int64_t candidates = 0;  // points evaluated
  double upper = 0.0;           // largest gap + rounding allowance
  double seconds = 0.0;
};
ExactNdResult CertifyExactNd(const BallCover& cover, double max_work);

// The relative accuracy alpha of the P-norm as the checkers and the
// placements compute it for an ellipsoid ball (0 for a Euclidean one):
// they work in the coordinates y = L'x of the computed Cholesky factor,
// L L' = P + dP with |dP|_2 <= n (n + 1) u |P|_2 (Higham, Accuracy and
// Stability of Numerical Algorithms, 2nd ed., Theorem 10.3 and (10.11)), so
// |L'x|^2 is x'Px to a relative n (n + 1) u kappa, kappa = cond_2(P), and
// forming L'x adds a relative n u sqrt(kappa); alpha is twice their sum
// (docs/theory.md, section 7b). Throws InvalidArgumentError naming ball.P
// and its condition number when alpha > kMaxMetricAllowance: doubles then
// cannot certify a cover in that norm.
inline constexpr double kMaxMetricAllowance = 1e-4;
double MetricAllowance(const Ball& ball);

// The largest gap a check that computed `gap` in those coordinates proves
// for the ball: every distance, and the ball itself, is known to alpha
// relative, so the true gap is at most gap (1 + alpha) + alpha (R + 2 eps)
// (a point of the true ball lies within alpha R of the computed one, and
// centres within R + eps of it move by alpha (R + eps)).
double MetricGapBound(const Ball& ball, double gap, double eps, double alpha);

// Raises an exact certificate of an ellipsoid cover to MetricGapBound and
// recomputes covered from it; notes alpha and kappa in the method line.
// Returns alpha (0 for a Euclidean ball, which is left unchanged).
double ApplyMetricAllowance(const BallCover& cover, Certificate* certificate);

// covered = max_gap <= eps (1 + kCoverTolerance).
inline bool GapCovered(double max_gap, double eps) {
  return max_gap <= eps * (1.0 + kCoverTolerance);
}

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_SRC_COVER_CERTIFY_INTERNAL_H_
