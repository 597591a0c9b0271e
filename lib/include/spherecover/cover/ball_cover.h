// Copyright 2026 The spherecover Authors.
/// \file
/// A cover of a ball (or ellipsoid) by equal balls, with its certificate.
///
/// The object of the paper's Sec. III-A: centres x_1..x_N such that every
/// point x of the ball B(c, R) has min_i |x - x_i| <= eps. For an ellipsoidal
/// tube the set is {x : (x-c)' P (x-c) <= R^2} and distances are in the
/// weighted norm |x|_P = sqrt(x' P x) (docs/covers.md).
#ifndef SPHERECOVER_COVER_BALL_COVER_H_
#define SPHERECOVER_COVER_BALL_COVER_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace spherecover {

/// The set to cover. Invariants (checked by Validate): center finite, radius
/// finite and > 0, and P empty (Euclidean) or symmetric positive definite of
/// size dim x dim.
///
/// The ball is {x : |x - center| <= radius} in the Euclidean norm, or in the
/// norm |y|_P = sqrt(y' P y) when P is given (an ellipsoid; the tube metric
/// of a robust controller).
struct Ball {
  Eigen::VectorXd center;  ///< centre c, of size dim()
  double radius = 0.0;     ///< R > 0, in the ball's norm
  Eigen::MatrixXd P;       ///< empty: Euclidean norm
  /// Dimension n (the size of center).
  int dim() const { return static_cast<int>(center.size()); }
  /// True when the norm is Euclidean (P empty).
  bool euclidean() const { return P.size() == 0; }
  /// Throws InvalidArgumentError naming the field and value.
  void Validate() const;
};

/// How strongly a cover's claim "every point of the ball is within eps of a
/// centre" is established (certificate.h).
enum class CertificateKind {
  kNone,       ///< not certified
  kLattice,    ///< by construction: a lattice of certified covering radius
               ///< <= eps, clipped conservatively
  kExact,      ///< the largest gap found exactly from the Voronoi diagram
               ///< of the centres: CGAL in 2-D and 3-D, the faces that meet
               ///< the ball above (few centres; certificate.h, VerifyCover)
  kEmpirical,  ///< n >= 4, not a lattice, too many centres for kExact:
               ///< samples plus adversarial ascent
  kShell,      ///< by construction: centres on a spherical code of certified
               ///< covering angle, the gap bound in closed form
               ///< (shell_cover.h), any dimension
};
/// "none", "lattice", "exact", "empirical" or "shell" (the cover file's
/// certificate.kind); "?" for an invalid value.
const char* ToString(CertificateKind kind);

/// The result of checking a cover: how it was checked, whether it holds,
/// and the largest gap found with where (certificate.h).
struct Certificate {
  CertificateKind kind = CertificateKind::kNone;  ///< how the check was done
  /// Whether the check found the cover to hold: max_gap <= eps.
  bool covered = false;
  /// The largest distance from a point of the ball to its nearest centre
  /// that the check found (exact for kExact; a bound from the covering radius
  /// for kLattice and from the code's covering angle for kShell; a lower
  /// bound on the true gap for kEmpirical).
  double max_gap = 0.0;
  /// A point of the ball attaining max_gap; for a kShell cover on a code
  /// whose covering angle is only bounded (the design bound,
  /// lattice/spherical_design.h), the deepest point known, whose gap is
  /// smaller (witness_attains_gap is false, and the method says so).
  Eigen::VectorXd witness;
  /// False when witness is only the deepest point known and max_gap a bound
  /// above its gap.
  bool witness_attains_gap = true;
  /// For kEmpirical: random samples and ascent starts used, and the seed.
  ///@{
  std::int64_t samples = 0;
  std::uint64_t seed = 0;
  ///@}
  std::string method;  ///< one line: how the certificate was obtained
};

/// Where the centres of a lattice cover sit: centre_j = ball.center + back *
/// scale * basis * (k_j - offset) for integer k_j, with basis the Cholesky
/// frame of the lattice (Lattice::basis(), the frame of MakeDecoder), scale =
/// eps / covering radius, offset the placement's translation in lattice
/// coordinates and back the identity (Euclidean) or L'^{-1} (ellipsoid,
/// P = L L'). It lets the nearest centre be found with one decode
/// (nearest_center.h). scale == 0 for a cover that is not a lattice cover.
struct LatticeFrame {
  double scale = 0.0;      ///< eps / covering radius; 0 for no lattice frame
  Eigen::VectorXd offset;  ///< placement offset, in lattice coordinates
  Eigen::MatrixXd back;    ///< identity (Euclidean) or L'^{-1} (P = L L')
  /// True for the frame of a lattice cover (scale > 0).
  bool valid() const { return scale > 0.0; }
};

/// A finite set of centres whose eps-balls cover a Ball, with its
/// certificate and, for a lattice cover, the frame that locates the nearest
/// centre by one decode. A plain value: the centres are not re-checked when
/// fields are modified (VerifyCover, certificate.h, does that).
struct BallCover {
  Ball ball;                ///< the set covered
  double eps = 0.0;         ///< radius of the covering balls (> 0), in ball's norm
  Eigen::MatrixXd centers;  ///< dim x N, one centre per column
  Certificate certificate;  ///< how the cover is known to hold
  std::string method;       ///< "lattice:A2*:centered", "refined", "file", ...
  std::string lattice;      ///< catalog name when lattice-based, else empty
  LatticeFrame frame;       ///< valid() for a lattice cover
  /// Number of centres N (columns of centers).
  int count() const { return static_cast<int>(centers.cols()); }
};

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_BALL_COVER_H_
