// Copyright 2026 The spherecover Authors.
/// \file
/// Spherical codes with a certified covering angle: the shells of a shell
/// cover (cover/shell_cover.h).
///
/// A spherical code is a finite set U of unit vectors of R^n. Its covering
/// angle theta is the largest angle from a point of the unit sphere to its
/// nearest code point; equivalently (docs/theory.md, "Spherical codes")
///
///   cos theta = min_{|w| = 1} max_{u in U} w.u = inradius of conv(U),
///
/// the distance from the origin to the nearest facet plane of the code's
/// convex hull, when the origin lies inside the hull (else theta >= 90 deg
/// and the code covers no ball of radius below the shell's, so such codes
/// are refused). Every code here carries cos theta with how it is known:
///
///  - closed form, proved in docs/theory.md: the regular simplex (n + 1
///    points, cos theta = 1/n), the cross-polytope (2n, 1/sqrt(n)), the
///    root system of D_n (2n(n - 1), min(1, 2/sqrt(n))/sqrt(2)) and the 240
///    roots of E8 (1/sqrt(2));
///  - exact facet enumeration (ExactCoveringCosSquared): a code of integer
///    vectors of one norm (or of integer coefficient vectors in a basis of
///    integer Gram matrix) has the facets of its hull computed exactly, as
///    the vertices of the polar polytope {y : u.y <= 1} (lexicographic
///    pivoting for a code closed under negation, else cddlib; rational
///    arithmetic), so cos^2 theta is an exact rational. The tests check the
///    closed forms against it. For the 72 roots of E6 (cos^2 theta = 3/8)
///    and the 126 of E7 (1/3), and for the 54 and 56 minimal vectors of E6*
///    and E7* (the same angles), the library stores its result, and the
///    tests rerun the enumeration;
///  - the design bound (lattice/spherical_design.h): a spherical t-design of
///    S^{n-1} has cos theta >= a bound that depends on n and t only, proved
///    by a polynomial and computed in rational arithmetic. The codes taken
///    from the minimal vectors of the Leech lattice and of the Coxeter-Todd
///    lattice K12 (DesignCodeIntegerForm) carry it: their strengths are the
///    literature's, and the tests recompute them exactly. Here the angle is
///    an upper bound on the true covering angle, not its value
///    (angle_is_bound), and deep_hole is only the deepest point known.
///
/// Thread safety: the functions are reentrant; the exact enumeration holds
/// cddlib's global lock while it runs.
#ifndef SPHERECOVER_LATTICE_SPHERICAL_CODE_H_
#define SPHERECOVER_LATTICE_SPHERICAL_CODE_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace spherecover {

/// A finite set of unit vectors with a certified covering angle.
struct SphericalCode {
  std::string name;  ///< "simplex", "cross-polytope", "D8-roots", "E8-roots", ...
  /// dim x M, one unit vector per column (unit up to rounding, 1e-15).
  Eigen::MatrixXd points;
  /// cos theta of the covering angle theta, rounded down: every unit vector
  /// w has max_i w.points(:, i) >= cos_angle (up to the rounding of points).
  /// In (0, 1].
  double cos_angle = 0.0;
  /// How cos_angle is known, one line: "closed form (docs/theory.md,
  /// Spherical codes: the cross-polytope)" or "exact: 19440 facets of the
  /// hull enumerated (cddlib, rational arithmetic), cos^2 = 1/2".
  std::string certificate;
  /// True when cos_angle is a lower bound on cos theta and not its value
  /// (the design bound): the covering angle is then at most acos(cos_angle)
  /// and deep_hole is only the deepest point known.
  bool angle_is_bound = false;
  /// A unit vector at the covering angle from its nearest code point (a
  /// deep hole of the code on the sphere): where a shell cover's largest
  /// gap is attained. For a code certified by the design bound, whose
  /// covering angle is known only to be at most acos(cos_angle), the
  /// deepest point the construction knows, at an angle <= that.
  Eigen::VectorXd deep_hole;
  int dim() const { return static_cast<int>(points.rows()); }   ///< n
  int size() const { return static_cast<int>(points.cols()); }  ///< M
  /// The covering angle theta in radians.
  double angle() const;
};

/// The n + 1 vertices of a regular simplex inscribed in the unit sphere
/// (pairwise inner products -1/n); cos theta = 1/n. n >= 1.
SphericalCode MakeSimplexCode(int dim);
/// The 2n points +-e_i; cos theta = 1/sqrt(n). n >= 1.
SphericalCode MakeCrossPolytopeCode(int dim);
/// The 2n(n-1) roots (+-e_i +- e_j)/sqrt(2) of D_n; cos theta =
/// min(1, 2/sqrt(n))/sqrt(2). n >= 2 (D_2 is a rotated square).
SphericalCode MakeDnRootCode(int dim);
/// The 240 roots of E8 (SPLAG ch. 4 sec. 8.1: (+-1, +-1, 0^6) permuted and
/// (+-1/2)^8 with an even number of minus signs), normalised; cos theta =
/// 1/sqrt(2): their hull is Gosset's polytope 4_21, whose nearest facets are
/// its 2160 cross-polytopes (docs/theory.md; the tests recompute it by exact
/// facet enumeration from E8RootsDoubled()).
SphericalCode MakeE8RootCode();
/// The 72 roots of E6 and the 126 roots of E7 (the minimal vectors of
/// MakeE6() and MakeE7(), lattice/constructions.h: the roots of E8
/// orthogonal to an A2 and to an A1, SPLAG ch. 4 sec. 8.2-8.3), normalised,
/// in the coordinates of that lattice's basis() (R^6, R^7). cos theta =
/// sqrt(3/8) and 1/sqrt(3), known exactly by facet enumeration
/// (ExactCoveringCosSquared with the lattice's Gram matrix; the tests rerun
/// it). The deep hole is the direction of a minimal vector of the dual
/// lattice (E6*, norm 4/3; E7*, norm 3/2), at inner product 1 with its
/// nearest roots.
///@{
SphericalCode MakeE6RootCode();
SphericalCode MakeE7RootCode();
///@}
/// The 54 minimal vectors of E6* and the 56 of E7* (MakeE6Star(),
/// MakeE7Star(): norms 4/3 and 3/2; the 27 and 28 lines of SPLAG ch. 4 sec.
/// 8.2-8.3), normalised, in the coordinates of that lattice's basis(). They
/// have the angles of the roots with fewer points: cos^2 theta = 3/8 and
/// 1/3, known exactly by facet enumeration (as above; the tests rerun it),
/// and equal to the design bound of a 5-design of S^5 and S^6
/// (spherical_design.h), which no code of their strength can beat. The
/// deep hole is the direction of a root of E6 or E7.
///@{
SphericalCode MakeE6StarCode();
SphericalCode MakeE7StarCode();
///@}
/// The codes taken from the 196560 minimal vectors of the Leech lattice
/// (MakeLeech(), lattice/constructions.h), whose covering angles are
/// certified by the design bound (DesignCoveringCos, spherical_design.h):
///
///  - "Leech-min" (24-D): all 196560, a tight spherical 11-design (Bannai &
///    Sloane, "Uniqueness of certain spherical codes", Canad. J. Math. 33,
///    1981);
///  - "Leech-4600" (23-D): the 4600 at inner product 1/2 with one minimal
///    vector v, projected onto v's orthogonal complement: the tight
///    7-design of R^23 (same source);
///  - "Leech-891" (22-D): the 891 at inner product 1/2 with two minimal
///    vectors v, w at 60 degrees, projected onto their orthogonal
///    complement: a 5-design (a derived design of the 4600, Delsarte,
///    Goethals & Seidel 1977, Thm 8.2, and checked exactly here);
///  - "Leech-552" (23-D): the 552 at inner product 3 with the norm-6
///    vector (5, 1^23)/sqrt 8 (minimal norm 4; each half of a decomposition of it into two
///    minimal vectors), projected onto its orthogonal complement: the 276
///    equiangular lines at arccos 1/5, the tight 5-design of R^23
///    (Bannai & Sloane, same source; Delsarte, Goethals & Seidel 1977);
///  - "BW16-min" (16-D): the 4320 that vanish on an octad, the minimal
///    vectors of the Barnes-Wall lattice BW16 = Lambda16 (SPLAG ch. 4 sec.
///    10), a 7-design (Venkov, "Reseaux et designs spheriques", 2001);
///  - "K12-min" (12-D): the 756 minimal vectors of the Coxeter-Todd lattice
///    K12, not taken from Leech but built in its Eisenstein form (SPLAG ch.
///    4 sec. 9): the vectors of E^6, E = Z[omega], with all coordinates
///    congruent modulo theta = omega - omega^2 and their sum divisible by 3,
///    of norm 6: the 270 of shape theta (u e_i - u' e_j), u' = u omega^k,
///    and the 486 of shape +-(omega^{a_1}, .., omega^{a_6}); a 5-design
///    (Venkov, same source).
///
/// The tests recompute each strength with SphericalDesignStrength.
struct IntegerDesignCode {
  std::string name;  ///< as in CertifiedCodeDescriptions
  int dim = 0;       ///< dimension of the subspace the points span
  int strength = 0;  ///< the design strength the library uses
  /// Integer vectors of one squared norm (in Z^24 = MakeLeech()'s
  /// coordinates times sqrt 8; for BW16-min the 16 coordinates off the
  /// octad; for K12-min 18 coordinates, each Eisenstein coordinate p + q
  /// omega written as the A2 vector (p, q - p, -q), which doubles the inner
  /// product Re(x conj(y))), in the order of the built code's columns; the
  /// built code is their directions in an orthonormal basis of their span.
  std::vector<std::vector<std::int64_t>> points;
  /// Sign changes that map the set onto itself (for Leech-min: twelve
  /// independent Golay codewords); empty for the others.
  std::vector<std::vector<int>> sign_symmetries;
};

/// The integer form of a design-bound code named above. Throws
/// InvalidArgumentError for another name. Cost: building the 196560 Leech
/// minimal vectors (about 30 ms) and filtering them.
IntegerDesignCode DesignCodeIntegerForm(const std::string& name);

/// The E8 roots doubled to integer vectors of squared norm 8, the input of
/// ExactCoveringCosSquared.
std::vector<std::vector<std::int64_t>> E8RootsDoubled();

/// cos^2 theta of an integer code, exactly, as a fraction in lowest terms.
struct ExactCosSquared {
  std::int64_t numerator = 0;    ///< of cos^2 theta
  std::int64_t denominator = 1;  ///< of cos^2 theta, > 0
  std::int64_t facets = 0;       ///< facets of the code's hull
  /// cos^2 theta as a double.
  double value() const { return static_cast<double>(numerator) / static_cast<double>(denominator); }
};

/// cos^2 theta of the code of the integer vectors `points` (all of the
/// same squared norm), exactly: the facets of conv(points) are the vertices
/// y of {y : u.y <= 1 for every u}, at distance 1/|y| from the origin.
/// Throws InvalidArgumentError for an empty set, vectors of different
/// lengths or norms, the zero vector, and when the origin is not inside the
/// hull (the polar is unbounded); OverflowError if cos^2 theta does not fit
/// 64-bit integers. Cost: that of the vertex enumeration, exponential in the
/// worst case (240 points in 8-D, the 19440 facets of 4_21: 1.1 s).
ExactCosSquared ExactCoveringCosSquared(const std::vector<std::vector<std::int64_t>>& points);

/// cos^2 theta of the code of lattice vectors given by their integer
/// coefficient vectors in a basis of Gram matrix `gram` (integer,
/// symmetric, positive definite), all of one norm c' G c, exactly: as
/// above, in the coefficients' space, with the distance of a facet plane
/// {c : y.c = 1} measured as 1 / sqrt(y' G^{-1} y). So a code that spans
/// its space only in a basis (the roots of E6 in 8 integer coordinates lie
/// in a 6-dimensional subspace) gets an exact angle. Throws as above, and
/// InvalidArgumentError for a Gram matrix of the wrong size (naming the
/// row) or not symmetric positive definite (IsPositiveDefinite,
/// core/rational.h, decides it exactly).
ExactCosSquared ExactCoveringCosSquared(const std::vector<std::vector<std::int64_t>>& coefficients,
                                        const std::vector<std::vector<std::int64_t>>& gram);

/// A certified code described without its points: everything a shell
/// cover's plan needs (its size and its certified covering angle), at a
/// cost independent of the size. The fields are those of the SphericalCode
/// that MakeCertifiedCode(dim, name) builds (size = its size()), bit for
/// bit: both take them from one closed form per family.
struct SphericalCodeDescription {
  std::string name;             ///< SphericalCode::name
  int dim = 0;                  ///< n
  std::int64_t size = 0;        ///< M, the points the code has when built
  double cos_angle = 0.0;       ///< SphericalCode::cos_angle (rounded down)
  std::string certificate;      ///< SphericalCode::certificate
  bool angle_is_bound = false;  ///< SphericalCode::angle_is_bound
  /// The covering angle theta in radians.
  double angle() const;
};

/// Every code above that exists in dimension `dim` and has at most
/// max_points points, described without building them, sorted by size (a
/// stable sort of the order simplex, cross-polytope, D_n roots, E6, E7 and
/// E8 roots, E6* and E7* minimal vectors, K12-min, BW16-min, Leech-891,
/// Leech-552, Leech-4600, Leech-min).
/// A code whose points repeat another's with a worse angle (D_2 = a rotated
/// cross-polytope in 2-D) is left out, and so is one that repeats another
/// (in 1-D the cross-polytope {+1, -1} is the simplex). Throws
/// InvalidArgumentError unless 1 <= dim <= 24. Cost: O(number of codes),
/// whatever their sizes.
std::vector<SphericalCodeDescription> CertifiedCodeDescriptions(int dim, std::int64_t max_points);

/// The code of CertifiedCodeDescriptions(dim, any budget) called `name`,
/// built: its points and deep hole, with name, cos_angle and certificate
/// equal to the description's. Throws InvalidArgumentError for dim outside
/// 1..24 or a name that is not a certified code of the dimension (the
/// message lists those that are).
SphericalCode MakeCertifiedCode(int dim, const std::string& name);

/// The codes of CertifiedCodeDescriptions(dim, max_points), in its order,
/// each built by MakeCertifiedCode. Throws as CertifiedCodeDescriptions.
std::vector<SphericalCode> CertifiedCodes(int dim, std::int64_t max_points);

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_SPHERICAL_CODE_H_
