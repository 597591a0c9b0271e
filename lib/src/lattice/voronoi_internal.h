// Copyright 2026 The spherecover Authors.
// Private pieces of voronoi.cc: the coset-minimum search and the exact
// vertex enumeration backend (cddlib, GMP rationals).
#ifndef SPHERECOVER_LATTICE_VORONOI_INTERNAL_H_
#define SPHERECOVER_LATTICE_VORONOI_INTERNAL_H_

#include <gmpxx.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace internal {

// The shortest vectors of one nonzero coset v + 2L, one of each pair +-c.
struct CosetMinimum {
  mpz_class scaled_norm;         // c' G_int c (see ExactNorm)
  std::vector<IntVector> pairs;  // coefficients, first nonzero entry > 0
};

// For each of the 2^n - 1 nonzero classes of L / 2L, all its shortest
// vectors, decided exactly on ExactGramOf(lattice). Index: the bit mask of
// the class in LLL-reduced coordinates (an arbitrary but fixed labelling).
// denominator receives the scale of the scaled norms.
std::vector<CosetMinimum> CosetMinima(const Lattice& lattice, mpz_class* denominator);

// Vertices of the bounded, full-dimensional polytope {x : a x <= b}, exactly,
// by the double description method of cddlib in GMP rational arithmetic
// (Fukuda & Prodon, "Double description method revisited", 1996). Throws
// std::runtime_error if cddlib reports an error or the polytope is unbounded.
std::vector<std::vector<mpq_class>> PolytopeVertices(const std::vector<std::vector<mpz_class>>& a,
                                                     const std::vector<mpz_class>& b);

// The same vertices by a traversal of the lexicographically feasible bases
// (the lexicographic pivoting rule of Avis & Fukuda's reverse search and of
// lrs: a symbolic perturbation b_j + eps^j makes the polytope simple, so a
// breadth-first search over pivots reaches every basis), for a polytope that
// contains the origin in its interior (b > 0). Pivot choices are made in
// floating point on data that is exactly integral in double, and every tie
// is decided exactly, so the result is exact. Returns std::nullopt when the
// data is too large for that exact-in-double fast path (the caller then uses
// PolytopeVertices); throws std::runtime_error on a violated precondition.
// Points x = numerator / denominator in lowest terms, 64-bit.
struct IntegerPoints {
  int dim = 0;
  std::vector<std::int64_t> numerators;    // dim entries per point
  std::vector<std::int64_t> denominators;  // one per point, > 0
  std::size_t size() const { return denominators.size(); }
};

std::optional<IntegerPoints> PolytopeVerticesByPivoting(
    const std::vector<std::vector<mpz_class>>& a, const std::vector<mpz_class>& b);

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_VORONOI_INTERNAL_H_
