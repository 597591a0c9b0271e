// Copyright 2026 The spherecover Authors.
// Exact integer linear algebra for lattice constructions (private).
#ifndef SPHERECOVER_LATTICE_EXACT_BASIS_INTERNAL_H_
#define SPHERECOVER_LATTICE_EXACT_BASIS_INTERNAL_H_

#include <gmpxx.h>

#include <string>
#include <vector>

#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace internal {

using MpqMat = std::vector<std::vector<mpq_class>>;  // row-major, rows x cols
using MpzMat = std::vector<std::vector<mpz_class>>;

// Lattice vectors in natural coordinates: the actual vectors are
// sqrt(scale) * columns of `columns` (m x k, rational). Keeping the square
// root symbolic lets Leech (1/sqrt 8) stay exact.
struct NaturalGenerators {
  MpqMat columns;
  mpq_class scale = 1;
};

// A basis (m x n, n = rank) of the Z-span of the columns: column Hermite
// normal form of the integer matrix D * columns (D a common denominator),
// divided by D again. Exact.
MpqMat BasisOfSpan(const MpqMat& columns);

// Integer basis (n x (n - k)) of {c in Z^n : forms * c = 0} for an integer
// k x n matrix of linear forms of full row rank.
MpzMat IntegerKernel(const MpzMat& forms);

// Builds the Lattice: exact Gram scale * B'B, LLL-reduced by an exact
// unimodular change of basis, with the natural embedding attached.
Lattice MakeLatticeFromBasis(const std::string& name, const MpqMat& basis, const mpq_class& scale,
                             LatticeFamily family, bool reduce = true);

// The lattice's natural basis as an exact rational matrix, recovered for
// constructions that build on another lattice (sections, duals).
struct NaturalBasis {
  MpqMat basis;  // m x n
  mpq_class scale = 1;
};

// Basis of the sublattice of vectors orthogonal (in natural coordinates) to
// each of `w`: the integer kernel of the forms c -> <B c, w_j>.
NaturalBasis SectionBasis(const NaturalBasis& lattice,
                          const std::vector<std::vector<mpq_class>>& w);

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_EXACT_BASIS_INTERNAL_H_
