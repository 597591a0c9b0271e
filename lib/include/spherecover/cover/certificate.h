// Copyright 2026 The spherecover Authors.
/// \file
/// Independent verification of a ball cover: the largest gap
///
///   g = max_{x in B(c, R)} min_i |x - x_i|
///
/// (docs/covers.md, "Certificates"). A cover at radius eps holds
/// iff g <= eps. Two checkers:
///
///  - CertifyExact (dim 2 and 3): g is computed exactly, up to floating
///    evaluation of a finite candidate set, from the Voronoi diagram of the
///    centres (CGAL Delaunay triangulation, exact predicates). In the Voronoi
///    cell V_i the function |x - x_i| is convex, so its maximum over the
///    convex set V_i n B is attained at an extreme point of V_i n B, which is
///    (a) a Voronoi vertex inside B, (b) a point where a Voronoi edge (2-D),
///    or an edge or a face (3-D), meets the sphere |x - c| = R, or (c) a point
///    of the sphere inside V_i. On the sphere |x - x_i|^2 = R^2 + |c - x_i|^2
///    - 2 (x - c).(x_i - c) decreases with the angle from the antipode
///    a_i = c - R (x_i - c)/|x_i - c|, so the maximum over a patch of the
///    sphere is at a_i if a_i is in the patch, else on its boundary: on an
///    arc (face n sphere, 3-D) at the arc's point nearest a_i, else at a
///    corner (edge n sphere). The checker evaluates the nearest-centre
///    distance at every such candidate (candidates off their cell are still
///    points of B, so they can only give lower values): the maximum is g.
///  - The exact n-D check of VerifyCover (dim >= 4, few centres): the same
///    extreme points in any dimension. A point of B maximising the gap, with
///    S its nearest centres, is a local maximum of |x - x_s| on the flat A_S
///    of points equidistant from S, cut by B; it is (a) a Voronoi vertex
///    (A_S a point) inside B, or (b) a critical point of the linear function
///    |x - x_s|^2 on the sub-sphere A_S n sphere, of which there are two
///    (docs/theory.md, section 7a).
///  - CertifyEmpirical (any dim): uniform samples in B plus adversarial local
///    ascent of the distance to the nearest centre, projected onto B. The
///    result is a LOWER bound on g; kEmpirical never proves a cover.
///
/// Ellipsoids (ball.P non-empty, P = L L') are first mapped by y = L' x, which
/// turns |x|_P into the Euclidean norm and the ellipsoid into B(L'c, R). The
/// witness is reported in the original coordinates.
///
/// All functions are pure (no caching) and safe to call concurrently.
/// Throws InvalidArgumentError for an invalid ball, eps <= 0 or non-finite,
/// centres of the wrong dimension or non-finite, an empty cover, a dimension
/// the checker does not support, or invalid options.
#ifndef SPHERECOVER_COVER_CERTIFICATE_H_
#define SPHERECOVER_COVER_CERTIFICATE_H_

#include <cstdint>
#include <string>

#include "spherecover/cover/ball_cover.h"

namespace spherecover {

/// Relative slack for floating rounding in the covered test:
/// covered = max_gap <= eps * (1 + kCoverTolerance). A lattice scaled to
/// covering radius exactly eps has its deep holes at eps up to rounding.
inline constexpr double kCoverTolerance = 1e-12;

/// Exact largest gap for dim 1, 2 and 3 (Euclidean or ellipsoidal). Returns
/// kind kExact, max_gap, witness (a point of the ball attaining it), covered
/// and a method line naming the path taken: "voronoi-2d (CGAL
/// Delaunay_triangulation_2)", "voronoi-3d (...)" (also for collinear or
/// coplanar centres, through the lower-dimensional triangulation), or
/// "candidates-brute-force" (all pairs, triples, quadruples) for at most dim
/// centres, or for degenerate sets of at most 64; "interval-1d" in 1-D.
/// Candidates that lie clearly outside the Voronoi cell they were built
/// from are skipped (their Delaunay neighbours decide); the others are
/// evaluated with the triangulation's nearest_vertex. Cost O(N log N) for N
/// centres in general position: 10^4 centres take about 0.07 s in 2-D and
/// 0.7 s in 3-D (Release, one core).
Certificate CertifyExact(const BallCover& cover);

/// Effort and seed of CertifyEmpirical.
struct EmpiricalOptions {
  /// Uniform random points of the ball. 20000 finds the deep region of every
  /// Voronoi cell of a few-hundred-centre cover many times over.
  std::int64_t samples = 20000;
  /// Local ascents, started from the samples with the largest gaps. The
  /// ascent climbs to a local maximum (a Voronoi vertex or a boundary point),
  /// which sampling alone approaches only slowly in high dimension.
  int ascent_starts = 200;
  /// Seed for std::mt19937_64; the same seed gives the same certificate.
  std::uint64_t seed = 1;
  /// The longest the check may be estimated to take, in seconds
  /// (CertifyEmpiricalSeconds): beyond it CertifyEmpirical throws
  /// InvalidArgumentError with the estimate, before any work. An hour, the
  /// limit of the program (README.md); infinity turns the check off.
  double max_seconds = 3600.0;
  /// samples >= 1, ascent_starts >= 0, ascent_starts <= samples,
  /// max_seconds > 0.
  bool IsValid(std::string* why) const;
};

/// The estimated wall time of CertifyEmpirical(cover, options), in seconds
/// on one core of a Release build: (samples + 100 ascent_starts + N)
/// nearest-centre queries of min(2e-9 2.3^n log2(N + 2), 2e-9 N n) s each,
/// the kd-tree's cost growing about 2.3 times a dimension until it is no
/// better than brute force. Fitted to `verify --samples 1e6` runs (commit
/// 88a95bb): 1.9, 4.3 and 26 us a sample for some 2-4e4 centres in 5-D,
/// 6-D and 8-D, 1.2 us for 180 centres in 10-D and 48 in 24-D; within a
/// factor of 10 of the measured time on the cases of
/// tests/cover/cost_model_test.cc. An estimate, not a bound.
double CertifyEmpiricalSeconds(const BallCover& cover, const EmpiricalOptions& options = {});

/// Lower bound on the largest gap for any dim. kind kEmpirical, samples and
/// seed recorded; deterministic for a given seed (own 53-bit uniform mapping
/// of std::mt19937_64, Box-Muller normals). Besides the samples it evaluates
/// each centre's antipode on the sphere, then runs the ascents (projected
/// steepest ascent of the min of distances: the minimum-norm element of the
/// near-active gradients' convex hull, adaptive step). covered uses the same
/// tolerance as kExact and means only that no gap above eps was found.
/// Nearest centres by an exact kd-tree; cost O((samples + N) log N).
Certificate CertifyEmpirical(const BallCover& cover, const EmpiricalOptions& options = {});

/// Settings of VerifyCover.
struct VerifyOptions {
  /// Above 3-D: the work allowed the exact check, in units of m n^2 per
  /// face test (one least-distance solve of m rows in n dimensions, which
  /// costs about that). Measured in Release on a shared two-core machine,
  /// 1.5e8 units take about 1 s in every dimension 4-8; the default covers
  /// every shell of the simplex and the cross-polytope up to 8-D (the 16
  /// centres of 8-D: 3.1e7) and random covers of up to 30 centres in 4-6 D
  /// (6-D, 30 centres: 6.8e7), and stops where the face count explodes
  /// (8-D, 30 centres: 1.1e9, 7 s). docs/covers.md, "Certificates", has
  /// the table. 0 or less: never exact above 3-D. Must not be NaN.
  double exact_max_work = 1.5e8;
  /// Above 3-D: covers of more centres skip the exact check at once (at 200
  /// centres even 4-D needs several times the default budget, and each
  /// test costs O(N n) more). Must be >= 0.
  int exact_max_centres = 200;
  /// Used above 3-D when the exact check is not affordable.
  EmpiricalOptions empirical;
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range.
  bool IsValid(std::string* why) const;
};

/// The independent verifier used by `spherecover verify`: CertifyExact for
/// dim <= 3 (dim 1 is handled exactly too). Above 3-D, the exact n-D check
/// where it is affordable (at most exact_max_centres centres, and its
/// enumeration finished within exact_max_work): kind
/// kExact, method "voronoi-nd (...)" with the faces visited, the face tests
/// and the candidates evaluated; covered iff the gap plus the candidates'
/// rounding allowance is <= eps (1 + kCoverTolerance). Otherwise
/// CertifyEmpirical with options.empirical, whose method line then says why
/// the exact check was not used. The n-D check enumerates the faces of the
/// centres' Voronoi diagram that meet the ball, depth-first over subsets of
/// centres, pruned by a least-distance bound (a superset's face lies in the
/// subset's face), and evaluates the critical points of each face: a
/// Voronoi vertex inside the ball, or the two points of the face's flat cut
/// by the sphere where the distance to its centres is extremal
/// (docs/theory.md, section 7a). The cover's own certificate is ignored: a
/// lattice cover re-checked here gets the kind of the check, not kLattice.
/// For an ellipsoid the exact checks (here and in CertifyExact) report the
/// computed gap raised by the P-norm's rounding allowance alpha (about
/// 2 n (n + 1) 2^-53 cond(P); docs/theory.md, section 7b), an upper bound
/// of the true gap, and every check refuses, with InvalidArgumentError
/// naming P, a P whose alpha exceeds 1e-4.
Certificate VerifyCover(const BallCover& cover, const VerifyOptions& options = {});

/// "exact: covered, max_gap = 0.0123 (eps = 0.0125) at (..)" for logs and apps.
std::string BriefReport(const Certificate& certificate, double eps);

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_CERTIFICATE_H_
