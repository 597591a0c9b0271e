// Copyright 2026 The spherecover Authors.
/// \file
/// The covering radius: exactly from the Voronoi cell, or checked both ways.
///
/// The covering radius rho of a lattice is the circumradius of its Voronoi
/// cell V = {x : |x| <= |x - v| for all lattice v}, attained at a vertex of V
/// (a deep hole). V is cut out by the Voronoi-relevant vectors alone
/// (Voronoi 1908; Conway & Sloane, SPLAG ch. 21 and "On the Voronoi regions of
/// certain lattices", SIAM J. Alg. Disc. Meth. 5 (1984)): v is relevant iff
/// +-v are the only shortest vectors of the coset v + 2L.
#ifndef SPHERECOVER_LATTICE_COVERING_RADIUS_H_
#define SPHERECOVER_LATTICE_COVERING_RADIUS_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// The Voronoi-relevant vectors, one of each pair +-v, as coefficient vectors
/// (first nonzero entry positive), sorted by norm then lexicographically.
/// The shortest vectors of every nonzero class of L/2L are found by
/// Fincke-Pohst enumeration to a growing bound (never beyond 4 rho^2) and
/// compared exactly: on the exact Gram matrix, or, for a floating one, on the
/// exact rational values of its doubles (so a symmetry that rounding broke is
/// not restored). Cost grows as 2^n classes (A15^8: 32767 classes, about 5
/// minutes with its cell cut to the Weyl chamber); throws
/// InvalidArgumentError for n > 21.
std::vector<IntVector> VoronoiRelevantVectors(const Lattice& lattice);

/// Limits of ComputeVoronoiCell.
struct VoronoiOptions {
  /// The vertex enumeration is exact (rational) and its cost explodes with
  /// dimension (A8* has 9! = 362880 vertices, a few seconds; a generic
  /// 9-dimensional cell can have 10! = 3.6 million); refuse beyond this.
  /// Must be >= 1.
  int max_dim = 8;
  /// When the entries are too large for the fast exact pivoting, fall back
  /// to cddlib's GMP double description (exact, but minutes to hours on a
  /// generic 8-dimensional cell); if false, throw OverflowError instead.
  bool allow_cddlib = true;
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range.
  bool IsValid(std::string* why) const;
};

/// The result of ComputeVoronoiCell: the cell's size, the covering radius and
/// a deep hole.
struct VoronoiCellSummary {
  int dim = 0;                            ///< the lattice's dimension
  std::int64_t num_relevant_vectors = 0;  ///< counting +-v once each
  std::int64_t num_vertices = 0;          ///< vertices of the cell
  /// Squared covering radius: the largest vertex norm, exact (rational) when
  /// the Gram matrix is exact.
  ///@{
  double covering_radius_squared = 0.0;
  std::optional<Rational> covering_radius_squared_exact;
  ///@}
  /// A vertex of largest norm (a deep hole), in the Cholesky frame.
  Eigen::VectorXd deep_hole;
  /// Number of vertices of largest norm (deep holes in the cell).
  std::int64_t num_deep_hole_vertices = 0;
  double seconds = 0.0;  ///< wall-clock time of the whole computation
  /// How the cell was computed: the vertex backend, and for a floating Gram
  /// matrix the note that its doubles were taken as exact rationals.
  std::string method;
};

/// Exact Voronoi cell computation. The cell in coefficient space is
/// {c : 2 c' G v <= v' G v for all relevant +-v}, scaled to integers; its
/// vertices are enumerated exactly, by default with lexicographic pivoting
/// over all feasible bases (the rule of Avis & Fukuda's reverse search and of
/// lrs, "A pivoting algorithm for convex hulls and vertex enumeration of
/// arrangements and polyhedra", Discrete Comput. Geom. 8 (1992)) with every
/// pivot decision exact; when entries are too large for that fast path
/// (beyond 2^53 in its intermediate integers) with cddlib's exact GMP double
/// description instead. rho^2 is the largest vertex norm, compared exactly.
/// For a floating Gram matrix, covering_radius_squared_exact stays empty
/// (the value is exact for the rationals of the stored doubles, which are
/// not the lattice's intended entries); for an exact one it is empty only if
/// the value does not fit a 64-bit Rational (method then says so).
/// Throws InvalidArgumentError if options.max_dim < 1 or lattice.dim() >
/// options.max_dim, OverflowError if the fast path does not apply and
/// options.allow_cddlib is false. Safe to call concurrently (the cddlib fallback is
/// serialised internally).
VoronoiCellSummary ComputeVoronoiCell(const Lattice& lattice, const VoronoiOptions& options = {});

/// ComputeVoronoiCell for a lattice in the hyperplane sum x = 0 of R^(n+1)
/// that the permutations of the coordinates map to itself (A_n, A_n* and
/// the Coxeter lattices A_n^r, SPLAG ch. 4 sec. 6.6): the cell is cut to the
/// Weyl chamber x_1 >= ... >= x_(n+1), a fundamental domain of S_(n+1), so
/// that every vertex of the cell has an image of the same norm among the
/// vertices of the cut (num_vertices counts those), and rho^2 is their
/// largest norm. The symmetry of A_n^r has order 2 (n+1)! or more, so the
/// cut has about that many times fewer vertices than the cell. The
/// invariance is checked exactly (each adjacent transposition maps the
/// natural basis into the lattice), from the natural basis, whose
/// coordinates must lie in Z/(n+1) with M'M = G exactly. Throws
/// InvalidArgumentError if that fails, the Gram matrix is not exact, or the
/// dimension exceeds options.max_dim; OverflowError as ComputeVoronoiCell.
VoronoiCellSummary ComputeVoronoiCellInWeylChamber(const Lattice& lattice,
                                                   const VoronoiOptions& options = {});

/// The certified covering radius that a computed cell gives (certificate
/// kComputed, the cell's squared radius, exact value and deep hole, and a
/// source naming the method and the cell's size), as the catalog stores it.
CoveringRadius CoveringRadiusFromCell(const VoronoiCellSummary& cell);

/// Settings of CertifyCoveringRadius and CertifyCoveringRadiusByDelaunay.
struct DelaunayCertificateOptions {
  /// Refuse lattices of higher dimension (the triangulation has up to
  /// (n+1)!/2 simplex classes, 20160 for A8*, 1.8 million for A10*).
  /// Must be >= 1.
  int max_dim = 10;
  /// Also check that every simplex's circumball is empty, which proves the
  /// witness a Delaunay triangulation; the radius needs only the largest.
  bool check_every_simplex = false;
  /// CertifyCoveringRadiusByDelaunay computes its witness from the Gram
  /// matrix G + t (trace G / n) Q, t = witness_perturbation and Q a seeded
  /// random symmetric matrix with entries uniform in [-1, 1], instead of G
  /// itself (0). Where a Delaunay cell of G is not a simplex (Z^n, D_n, E8,
  /// the Coxeter lattices A_n^r), floating gift wrapping breaks its ties
  /// inconsistently and the witness can fail condition (a); a generic G + tQ
  /// has a true triangulation, and for small t it is a regular
  /// triangulation that refines the Delaunay subdivision of G (Lee, "Regular
  /// triangulations of convex polytopes", 1991: a lifting perturbed by less
  /// than its smallest non-tied gap refines the original subdivision). Every
  /// simplex inside one cell of G has that cell's circumsphere under G, so
  /// the largest circumradius under G is rho. The certificate is checked
  /// against G alone, so a t too large for that costs only success (a
  /// circumball that contains a lattice point fails (b)), never soundness.
  /// 1e-6 is far above the gift wrapping's floating tolerances (1e-9 and
  /// rounding near 1e-13) and far below the gaps of Gram matrices with
  /// small denominators (1e-2 relative for A9^5, entries in Z/5). Must be
  /// finite and in [0, 1e-2].
  double witness_perturbation = 0.0;
  /// Seed (std::mt19937_64) of the perturbation Q.
  std::uint64_t witness_seed = 1;
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range.
  bool IsValid(std::string* why) const;
};

/// The result of a Delaunay certificate. Only when `certified` are the
/// radius fields meaningful; `failure` then is empty, otherwise it says
/// which condition failed.
struct DelaunayCertificate {
  bool certified = false;                ///< both conditions of the proof hold
  std::string failure;                   ///< which condition failed, and where (empty if certified)
  int dim = 0;                           ///< the lattice's dimension
  std::int64_t num_simplex_classes = 0;  ///< witness simplices (mod translations, x -> -x)
  std::int64_t num_facet_classes = 0;    ///< their facets, likewise
  std::int64_t num_deep_hole_classes = 0;  ///< simplex classes of largest circumradius
  std::int64_t num_checked_empty = 0;      ///< simplex classes whose circumball was checked
  std::int64_t num_points_decided = 0;     ///< lattice points compared exactly with a circumsphere
  /// Squared covering radius: the largest squared circumradius, the nearest
  /// double to it, its exact value when it fits a 64-bit Rational (and the
  /// Gram matrix is exact), and always its exact value as text "p/q".
  ///@{
  double covering_radius_squared = 0.0;
  std::optional<Rational> covering_radius_squared_exact;
  std::string covering_radius_squared_text;
  ///@}
  /// The circumcentre of a largest simplex minus one of its vertices, in the
  /// Cholesky frame (so its norm is the covering radius).
  Eigen::VectorXd deep_hole;
  double seconds = 0.0;  ///< wall-clock time
  std::string method;    ///< what was proved, and the witness's origin
};

/// The exact covering radius from a witness set of lattice simplices, each an
/// (n + 1) x n matrix whose rows are the coefficient vectors of its vertices,
/// standing for all its images under lattice translations and x -> -x.
/// Certified when, in exact (GMP rational) arithmetic,
///  (a) every simplex is non-degenerate, and every facet class has a simplex
///      on each side of it: the simplices then cover R^n (a generic segment
///      could leave their union only through a facet, where the simplex on
///      the other side continues it), and a point x of a simplex with
///      circumcentre c and radius r has a vertex within r, since
///      sum_i lambda_i |x - v_i|^2 = r^2 - |x - c|^2 for its barycentric
///      coordinates lambda; so rho <= max r;
///  (b) the circumballs of the simplices attaining max r contain no lattice
///      point in their interior: their centres are then at distance max r
///      from the lattice, so rho >= max r.
/// Then rho^2 = max r^2 exactly. Neither step assumes the witness is a
/// Delaunay triangulation (overlaps are harmless), so any source of
/// simplices may be used; (b) is the empty-sphere test of Delaunay (1934) at
/// the largest circumradius, the quantity that Schurmann & Vallentin (2006)
/// maximise over a triangulation. Lattice points near each circumsphere are
/// enumerated in floating point within a margin (Fincke-Pohst) and every
/// candidate is decided exactly. A floating Gram matrix is taken as the
/// exact rationals of its doubles. Throws InvalidArgumentError if the
/// dimension exceeds options.max_dim, or a witness matrix has the wrong shape
/// or an entry beyond 2^20 in magnitude; a witness that fails (a) or (b)
/// returns certified == false with the reason.
DelaunayCertificate CertifyCoveringRadius(const Lattice& lattice,
                                          const std::vector<IntMatrix>& simplices,
                                          const DelaunayCertificateOptions& options = {});

/// CertifyCoveringRadius with the witness computed by gift wrapping in
/// floating point (ComputeDelaunayTriangulation, covering_optimization.h).
/// For a lattice whose Delaunay cells are not all simplices (E8, Z^n, D_n)
/// the floating tie breaking can give a witness that fails (a); the result
/// then says so, and ComputeVoronoiCell is the way to certify it. Much
/// faster than ComputeVoronoiCell on a generic 7- or 8-dimensional lattice
/// with large integer entries, where the cell's vertex enumeration leaves the
/// fast integer pivoting.
DelaunayCertificate CertifyCoveringRadiusByDelaunay(const Lattice& lattice,
                                                    const DelaunayCertificateOptions& options = {});

/// The certified covering radius of a Delaunay certificate (kComputed, with a
/// source naming the method and the sizes), as the catalog stores it. Throws
/// InvalidArgumentError, with the reason, if the certificate failed.
CoveringRadius CoveringRadiusFromDelaunay(const DelaunayCertificate& certificate);

/// How ComputeCoveringRadiusExactly proceeds.
enum class ExactRadiusMethod {
  /// The Voronoi cell by the fast exact pivoting; when the entries are too
  /// large for it, the Delaunay certificate; if its witness fails, the cell
  /// by cddlib.
  kAuto,
  kVoronoi,   ///< the Voronoi cell only (ComputeVoronoiCell)
  kDelaunay,  ///< the Delaunay certificate only (CertifyCoveringRadiusByDelaunay)
};

/// The result of ComputeCoveringRadiusExactly: the certified radius when
/// `certified`, with the computation that gave it.
struct ExactRadiusResult {
  bool certified = false;                       ///< `radius` is proved
  CoveringRadius radius;                        ///< kComputed, when certified
  std::optional<VoronoiCellSummary> cell;       ///< when the cell gave the radius
  std::optional<DelaunayCertificate> delaunay;  ///< when a certificate was tried last
};

/// The covering radius, exactly, for n <= max_dim (8 by default, the limit of
/// ComputeVoronoiCell). Not certified only when kDelaunay was asked for and
/// its witness failed (`delaunay->failure` says why). Throws
/// InvalidArgumentError if n > max_dim or max_dim < 1.
ExactRadiusResult ComputeCoveringRadiusExactly(const Lattice& lattice,
                                               ExactRadiusMethod method = ExactRadiusMethod::kAuto,
                                               int max_dim = 8);

/// Effort and seed of AdversarialCoveringSearch.
struct AdversarialOptions {
  /// Random starting points; each costs one decoder call plus its ascent
  /// (typically some tens of calls). In the tests, 300 starts already reach
  /// E8's deep holes (2160 of the cell's 19440 vertices) to 1e-4; the
  /// default leaves a wide margin for less symmetric lattices. Must be >= 1.
  std::int64_t random_starts = 2000;
  /// Trial steps per start (each one decoder call). An ascent ends at a
  /// hole once the step has halved below 1e-9 det^(1/n), usually within
  /// ~100 trials; 0 gives plain random sampling. Must be >= 0.
  int ascent_iterations = 200;
  /// Seed of std::mt19937_64; results are identical for a seed on every
  /// platform with the same floating-point arithmetic.
  std::uint64_t seed = 1;
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range.
  bool IsValid(std::string* why) const;
};

/// The result of AdversarialCoveringSearch: a lower bound on rho^2 and where
/// it is attained.
struct AdversarialResult {
  /// Largest squared distance to the nearest lattice point that was found.
  double max_distance_squared = 0.0;
  Eigen::VectorXd point;     ///< where, in the Cholesky frame
  std::int64_t samples = 0;  ///< decoder calls made
  std::uint64_t seed = 0;    ///< options.seed, to reproduce the search
};

/// The longest an AdversarialCoveringSearch may be estimated to take, in
/// seconds (AdversarialSearchSeconds): an hour, the limit of the program
/// (README.md). A longer search is refused; several searches with other
/// seeds do the same work in parts.
inline constexpr double kMaxAdversarialSeconds = 3600.0;

/// The estimated wall time, in seconds on one core of a Release build, of
/// AdversarialCoveringSearch(lattice, decoder, options): random_starts
/// times the decoder calls of one ascent (at most 1 + ascent_iterations,
/// fewer in low dimensions) times the cost of a call, the ascent's own work
/// plus, for the generic decoder (decoder.name() == "generic"), the nodes
/// its enumeration visits by the Gaussian heuristic at the covering radius
/// (when the lattice has none, at the geometric mean of a lower and an
/// upper bound on it, which errs by up to some tens). A cost model
/// fitted to measured searches (adversarial.cc lists the fit and its data),
/// within a factor of 10 of the measured time on the cases of
/// tests/cover/cost_model_test.cc; an estimate, not a bound. Throws
/// InvalidArgumentError as AdversarialCoveringSearch does for invalid
/// arguments.
double AdversarialSearchSeconds(const Lattice& lattice, const ClosestPointDecoder& decoder,
                                const AdversarialOptions& options = {});

/// A lower bound on the covering radius: random starts in the fundamental
/// parallelepiped plus local ascent of the distance to the nearest lattice
/// point. The ascent direction at x is x - Closest(x) when one lattice point
/// is nearest; where several are nearly equidistant it is the minimum-norm
/// element of the convex hull of their unit directions (the steepest ascent
/// of a pointwise minimum, Demyanov & Malozemov, "Introduction to Minimax",
/// 1974), those points being learnt from the decoder's answers at rejected
/// trial points. A trial step is accepted only if the nearest distance
/// grows; the step grows by 1.5 on success and halves on failure. Every
/// decoder call is counted in samples. Deterministic for a given seed.
/// With an exact decoder the result never exceeds the covering radius.
/// Throws InvalidArgumentError if decoder.dim() != lattice.dim() (the decoder
/// must take Cholesky-frame queries, as MakeDecoder's do), an option is out
/// of range, or AdversarialSearchSeconds exceeds kMaxAdversarialSeconds
/// (before any work).
AdversarialResult AdversarialCoveringSearch(const Lattice& lattice,
                                            const ClosestPointDecoder& decoder,
                                            const AdversarialOptions& options = {});

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_COVERING_RADIUS_H_
