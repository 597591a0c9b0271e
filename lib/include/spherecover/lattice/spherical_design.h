// Copyright 2026 The spherecover Authors.
/// \file
/// Spherical designs and the covering angle they certify.
///
/// A finite set X of unit vectors spanning R^n is a spherical t-design when
/// the average over X of every polynomial of degree <= t equals its average
/// over the sphere S^{n-1} (Delsarte, Goethals & Seidel, "Spherical codes
/// and designs", Geom. Dedicata 6, 1977). Then, for every unit vector y and
/// every polynomial f of degree <= t,
///
///   (1/|X|) sum_{x in X} f(x.y) = E[f(u_1)],   u uniform on S^{n-1},
///
/// and this gives an upper bound on the covering angle theta of X that
/// depends on n and t only (Fazekas & Levenshtein, "On upper bounds for code
/// distance and covering radius of designs in polynomial metric spaces",
/// J. Combin. Theory A 70, 1995). With k = floor((t + 1)/2) and any
/// polynomial g of degree k - 1, put
///
///   s(g) = E[u_1 g(u_1)^2] / E[g(u_1)^2].
///
/// If some y had max_x x.y = m < s(g), then f(t) = (t - m) g(t)^2 (degree
/// 2k - 1 <= t) would be <= 0 at every x.y <= m while its average is
/// E[f(u_1)] = (s(g) - m) E[g^2] > 0: impossible. So cos theta >= s(g)
/// for every g, and the best g is P_k(t)/(t - z_k), P_k the Gegenbauer
/// polynomial of weight (1 - t^2)^{(n-3)/2} and z_k its largest zero, which
/// gives s = z_k (Gauss quadrature). docs/theory.md ("Spherical designs")
/// has the proof.
///
/// DesignCoveringCos computes that g in floating point, then s(g) exactly
/// in rational arithmetic from the moments of u_1 (E[u_1^{2i}] = (2i - 1)!!
/// / (n (n + 2) ... (n + 2i - 2))), so the bound holds whatever the
/// rounding of g: it is then only a little below z_k.
///
/// SphericalDesignStrength computes the strength of an integer code
/// exactly, from the distribution of its inner products: X is a t-design iff
/// sum_{x, x'} C_j(x.x') = 0 for j = 1..t, C_j the Gegenbauer polynomial of
/// parameter (n - 2)/2 (the addition theorem makes the sum |X|^2 times a
/// positive multiple of the squared norm of X's j-th harmonic moments).
///
/// Thread safety: the functions are reentrant.
#ifndef SPHERECOVER_LATTICE_SPHERICAL_DESIGN_H_
#define SPHERECOVER_LATTICE_SPHERICAL_DESIGN_H_

#include <cstdint>
#include <string>
#include <vector>

namespace spherecover {

/// The Fazekas-Levenshtein bound of a t-design in S^{n-1}.
struct DesignCoveringBound {
  int dim = 0;       ///< n
  int strength = 0;  ///< t
  /// A lower bound on cos theta for every t-design of S^{n-1}, rounded
  /// down from `exact`: every unit vector lies within angle acos(cos_angle)
  /// of a point of the design.
  double cos_angle = 0.0;
  std::string exact;       ///< the bound s(g) as a fraction "p/q"
  std::string polynomial;  ///< g's coefficients, constant term first
};

/// The bound of the file comment for dim = n in 3..64 and strength t in
/// 1..31. For t = 1 or 2 (k = 1, g constant) it is 0: a 1- or 2-design
/// can leave a hemisphere empty except its boundary. Throws
/// InvalidArgumentError outside those ranges, naming the argument.
/// Cost: microseconds.
DesignCoveringBound DesignCoveringCos(int dim, int strength);

/// The largest t <= max_strength such that the integer vectors `points`
/// (all of one squared norm N > 0, spanning a subspace of dimension `dim`)
/// form a spherical t-design of that subspace's unit sphere after division
/// by sqrt(N); 0 when not even a 1-design. `sign_symmetries` are sign
/// changes (vectors of +-1, one entry per coordinate) that the caller
/// believes map the set onto itself: each is checked on every point (an
/// InvalidArgumentError if one does not), and the distribution of inner
/// products is then counted from one point per orbit of the group they
/// generate, which is exact because each generator preserves inner products
/// and the set.
/// Throws InvalidArgumentError for an empty set, vectors of different
/// lengths or norms, dim not the rank of the points (checked exactly),
/// dim < 3, max_strength outside 1..31, or coordinates large enough that
/// an inner product could lose precision (|x|^2 >= 2^50).
/// Cost: (orbits) x |X| x (length) multiply-adds in doubles, exact for
/// integers of that size: the 196560 minimal vectors of Leech with the 4096
/// sign changes of the Golay code have 1059 orbits (24 + 759 + 276: one per
/// position of the -3, per octad and per pair), some 5e9 multiply-adds.
int SphericalDesignStrength(const std::vector<std::vector<std::int64_t>>& points, int dim,
                            int max_strength,
                            const std::vector<std::vector<int>>& sign_symmetries = {});

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_SPHERICAL_DESIGN_H_
