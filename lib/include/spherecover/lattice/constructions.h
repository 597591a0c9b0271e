// Copyright 2026 The spherecover Authors.
/// \file
/// The classical lattices, each built from its definition.
///
/// Every construction starts from generators in the coordinates the
/// literature uses (Conway & Sloane, SPLAG ch. 4 and ch. 6), takes a basis of
/// their integer span exactly (Hermite normal form over the rationals), and
/// returns a Lattice with an exact Gram matrix and that natural embedding.
/// No basis is pasted in: the tests check each result against independent
/// invariants (determinant, minimal norm, kissing number, covering radius).
///
/// Scales: Z^n unit; A_n, D_n, E6, E7, E8 with minimal norm 2; duals as the
/// exact dual of that; Leech and its sections with minimal norm 4.
/// All functions throw InvalidArgumentError for an unsupported n.
#ifndef SPHERECOVER_LATTICE_CONSTRUCTIONS_H_
#define SPHERECOVER_LATTICE_CONSTRUCTIONS_H_

#include <cstdint>
#include <vector>

#include "spherecover/lattice/lattice.h"

namespace spherecover {

Lattice MakeZn(int n);      ///< Z^n, n >= 1
Lattice MakeAn(int n);      ///< A_n = {x in Z^{n+1} : sum x = 0}, n >= 1
Lattice MakeAnStar(int n);  ///< A_n*, the dual of A_n, n >= 1
Lattice MakeDn(int n);      ///< D_n = {x in Z^n : sum x even}, n >= 2
Lattice MakeDnStar(int n);  ///< D_n* = Z^n u (Z^n + (1/2)^n), n >= 2
Lattice MakeE8();           ///< E8 = D8 u (D8 + (1/2)^8)
/// E7 and E6 as the sublattices of E8 orthogonal to an A1 and an A2 of
/// minimal vectors (SPLAG ch. 4 sec. 8.2-8.3); duals by exact inversion.
/// All four have exact Gram matrices and no fast decoder (kGeneric).
///@{
Lattice MakeE7();
Lattice MakeE7Star();
Lattice MakeE6();
Lattice MakeE6Star();
///@}
/// The Leech lattice, from the extended binary Golay code C24 (SPLAG ch. 4
/// sec. 11): the vectors (1/sqrt 8)(0 + 2c + 4x), c in C24, sum x even, and
/// (1/sqrt 8)(1 + 2c + 4y), sum y odd.
Lattice MakeLeech();
/// Lambda23 and Lambda22: the Leech vectors orthogonal to one minimal vector,
/// and to an A2 pair of minimal vectors (SPLAG ch. 6, Fig. 6.2), and their
/// exact duals. All four have exact Gram matrices and no fast decoder
/// (kGeneric).
///@{
Lattice MakeLambda23();
Lattice MakeLambda22();
Lattice MakeLambda23Star();
Lattice MakeLambda22Star();
///@}
/// Coxeter's lattice A_n^r = union over i = 0..r-1 of ([i s] + A_n), where
/// n + 1 = r s and [k] is the glue vector of A_n* (SPLAG ch. 4 sec. 6.6).
/// A_n^1 = A_n and A_n^{n+1} = A_n*. Requires r | n + 1.
Lattice MakeCoxeter(int n, int r);

/// The extended binary Golay code C24, as 4096 codewords in 24-bit masks (bit
/// i is coordinate i), sorted. Built from the MOG/hexacode description
/// (Conway & Sloane, SPLAG ch. 11 sec. 2; Conway, "The miracle octad
/// generator"): coordinate 4 * column + row of a 4 x 6 array; an array is a
/// codeword iff every column has the parity of the top row and the column
/// scores form a hexacode word. These are the coordinates of MakeLeech() and
/// of the fast Leech decoder.
const std::vector<std::uint32_t>& GolayCodewords();

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_CONSTRUCTIONS_H_
