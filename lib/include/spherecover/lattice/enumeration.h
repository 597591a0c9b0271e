// Copyright 2026 The spherecover Authors.
/// \file
/// Basis reduction and short-vector enumeration.
///
/// These work on the Gram matrix alone, so they serve any Lattice. Results are
/// integer coefficient vectors c (the lattice vector is basis() * c), exact
/// whatever the floating error of the enumeration itself: every candidate's
/// norm is re-evaluated exactly (in rationals) when the lattice has an exact
/// Gram matrix.
#ifndef SPHERECOVER_LATTICE_ENUMERATION_H_
#define SPHERECOVER_LATTICE_ENUMERATION_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// An integer (coefficient) vector: lattice point B c is given by c.
using IntVector = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>;
/// An integer matrix (unimodular transforms, simplices of coefficient rows).
using IntMatrix = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic>;

/// LLL reduction (Lenstra, Lenstra, Lovasz, "Factoring polynomials with
/// rational coefficients", Math. Ann. 261 (1982)) of the basis with Gram
/// matrix `gram`, with parameter delta in (1/4, 1]. Returns the unimodular U
/// such that basis * U is LLL-reduced (its Gram matrix is U' gram U). Works in
/// long double on the Gram matrix (Cohen, "A Course in Computational Algebraic
/// Number Theory", Alg. 2.6.3), so it is deterministic and needs no basis.
/// Size reduction is to |mu| <= 1/2 up to rounding (<= 0.51 guaranteed).
/// Throws InvalidArgumentError if gram is empty, not square, has a NaN or inf
/// entry, or is not (numerically) positive definite, or if delta is outside
/// (1/4, 1]; OverflowError if an entry of U would leave 64 bits.
IntMatrix LllReduce(const Eigen::MatrixXd& gram, double delta = 0.99);

/// Limits and output form of ShortVectors.
struct ShortVectorOptions {
  /// Throw InvalidArgumentError if more than this many vectors would be
  /// returned; guards against a radius that is far too large (E8 has 240
  /// minimal vectors, Leech 196560; 5e6 vectors of dimension 24 are ~1 GB).
  /// Must be >= 1.
  std::int64_t max_vectors = 5'000'000;
  /// Return only one of each pair {c, -c}.
  bool modulo_sign = true;
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range.
  bool IsValid(std::string* why) const;
};

/// All nonzero lattice vectors with norm (squared length) <= max_norm, as
/// coefficient vectors in the lattice's own basis, sorted by norm (ties in
/// lexicographic order of the coefficients). Fincke-Pohst enumeration (Fincke
/// & Pohst, "Improved methods for calculating vectors of short length in a
/// lattice", Math. Comp. 44 (1985)) on an LLL-reduced basis, with a slightly
/// widened floating bound so that no candidate is lost to rounding.
///
/// With an exact Gram matrix, "<=" is decided exactly: the double overload
/// admits the vectors whose exact norm, rounded to the nearest double, is <=
/// max_norm (so ShortVectors(L, 2.0 / 3) admits norm 2/3 although the double
/// 2.0/3 is below 2/3); the Rational overload compares with max_norm itself.
/// With a floating Gram matrix, norms are computed in double and admitted up
/// to max_norm * (1 + 1e-9).
///
/// With options.modulo_sign, each returned c has its first nonzero entry
/// positive; otherwise c and -c follow each other, the positive one first.
/// Throws InvalidArgumentError if max_norm is negative, NaN or infinite, if
/// options.max_vectors < 1, or if more than options.max_vectors vectors
/// qualify (counting c and -c separately unless modulo_sign).
///@{
std::vector<IntVector> ShortVectors(const Lattice& lattice, double max_norm,
                                    const ShortVectorOptions& options = {});
std::vector<IntVector> ShortVectors(const Lattice& lattice, const Rational& max_norm,
                                    const ShortVectorOptions& options = {});
///@}

/// Norm of a shortest nonzero vector, and one such vector's coefficients
/// (first nonzero entry positive; among several shortest, the
/// lexicographically smallest). Exact with an exact Gram matrix.
struct ShortestVector {
  double norm = 0.0;                   ///< squared length (nearest double to exact_norm if exact)
  std::optional<Rational> exact_norm;  ///< when the Gram matrix is exact
  IntVector coefficients;              ///< in the lattice's basis, first nonzero entry > 0
};
/// A shortest nonzero vector of the lattice, by Fincke-Pohst enumeration
/// below the shortest LLL-reduced basis vector (see ShortVectors). Throws
/// OverflowError if the exact norm does not fit in a Rational or the
/// enumeration fails numerically.
ShortestVector FindShortestVector(const Lattice& lattice);

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_ENUMERATION_H_
