// Copyright 2026 The spherecover Authors.
/// \file
/// Closest-point (nearest lattice point) decoders.
///
/// Covering work needs the true nearest lattice point out to the covering
/// radius, so every decoder here is exact: for any query x it returns a
/// lattice point p with |x - p| <= |x - q| for all lattice points q (ties
/// broken arbitrarily but deterministically). Bounded-distance decoders are
/// not offered.
///
/// Contract: a decoder is immutable after construction; Closest() is safe to
/// call from many threads at once. It holds its own copy of what it needs, so
/// it may outlive the Lattice it was built from.
#ifndef SPHERECOVER_LATTICE_CLOSEST_POINT_H_
#define SPHERECOVER_LATTICE_CLOSEST_POINT_H_

#include <Eigen/Core>
#include <memory>
#include <string>

#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// Solves the closest vector problem for one lattice: x -> the nearest
/// lattice point (ties broken by the decoder, deterministically).
///
/// Decoders come from the factories below and are owned by the caller
/// (std::unique_ptr). A decoder is immutable after construction, and
/// Closest() and ClosestUnchecked() are safe to call from many threads.
class ClosestPointDecoder {
 public:
  virtual ~ClosestPointDecoder() = default;
  /// Dimension of the space the decoder works in (the query size).
  virtual int dim() const = 0;
  /// The nearest lattice point to x. x.size() must equal dim(); throws
  /// InvalidArgumentError (naming the decoder, the entry and its value)
  /// otherwise, on NaN or inf entries, and on entries of magnitude >= 2^46
  /// (the decoders round in doubles, exactly below 2^51).
  virtual Eigen::VectorXd Closest(const Eigen::VectorXd& x) const = 0;
  /// Same, without checks and (for dim() <= 256) without heap allocation:
  /// x and out point to dim() doubles (they may alias), with the
  /// preconditions of Closest(). For hot loops and benchmarks.
  virtual void ClosestUnchecked(const double* x, double* out) const = 0;
  /// A short name: "generic", "Zn", "Dn", "Dn*", "An", "An*", "E8",
  /// "Leech-hexacode".
  virtual std::string name() const = 0;
};

/// Generic exact decoder for any lattice: Schnorr-Euchner enumeration on an
/// LLL-reduced basis (Agrell, Eriksson, Vardy and Zeger, "Closest point search
/// in lattices", IEEE Trans. Inf. Theory 48 (2002), Sec. III-B and Fig. 2 of
/// Sec. IV, algorithm DECODE), started from the Babai point with an infinite
/// radius, so exact at any distance. Queries are in the lattice's Cholesky
/// frame. The cost grows exponentially with the dimension: about 0.6 us a
/// query for E8, 40 us for A_24*, 0.4 ms for Leech (apps/bench). Throws
/// whatever LllReduce throws for a degenerate Gram matrix.
std::unique_ptr<ClosestPointDecoder> MakeGenericDecoder(const Lattice& lattice);

/// The fastest exact decoder for the lattice, working in the Cholesky frame:
/// a closed-form decoder of its family (via the natural embedding) when the
/// lattice has one, otherwise the generic decoder. The family decoder is used
/// only after checking that the natural basis generates exactly the lattice
/// that decoder decodes (each basis vector decodes to itself and the Gram
/// determinants agree); a family tag at another scale or in other coordinates
/// falls back to the generic decoder. A Leech lattice built from a Golay code
/// in another coordinate order (e.g. the cyclic code) is matched to the
/// decoder's code by a coordinate permutation (an octad search, milliseconds).
/// A query with an entry of magnitude 2^20 or more is first moved near the
/// origin by a lattice point computed in long double, so that the answer is
/// exact up to the rounding of x and of the returned point at any magnitude
/// below 2^46 (a frame change in doubles alone loses the low bits of x).
std::unique_ptr<ClosestPointDecoder> MakeDecoder(const Lattice& lattice);

/// Fast decoders in natural coordinates (Conway & Sloane, SPLAG ch. 20, and
/// "Fast quantizing and decoding algorithms for lattice quantizers and codes",
/// IEEE Trans. Inf. Theory 28 (1982)). Queries and results are in the
/// coordinates of LatticeFamily: A_n and A_n* take points of R^{n+1} (the
/// query is first projected onto the hyperplane sum x = 0), the others R^n.
/// Scale: Z^n, D_n, D_n*, E8 as integers/half-integers (E8 min norm 2), A_n
/// with min norm 2, A_n* as the dual of that A_n, Leech as Z^24 / sqrt(8) (min
/// norm 4). Each factory throws InvalidArgumentError naming n if n is below
/// the stated minimum. Costs (apps/bench, n = 24): Z^n, D_n, D_n* and E8
/// tens of ns, A_n ~0.1 us, A_n* ~0.25 us (O(n) bucket algorithm of
/// McKilliam, Clarkson and Quinn), Leech ~2 us.
std::unique_ptr<ClosestPointDecoder> MakeZnDecoder(int n);      ///< n >= 1
std::unique_ptr<ClosestPointDecoder> MakeDnDecoder(int n);      ///< n >= 2
std::unique_ptr<ClosestPointDecoder> MakeDnStarDecoder(int n);  ///< n >= 2
std::unique_ptr<ClosestPointDecoder> MakeAnDecoder(int n);      ///< n >= 1, dim() == n+1
std::unique_ptr<ClosestPointDecoder> MakeAnStarDecoder(int n);  ///< n >= 1, dim() == n+1
std::unique_ptr<ClosestPointDecoder> MakeE8Decoder();           ///< dim() == 8, no argument
/// Exact maximum-likelihood Leech decoder ("Leech-hexacode"): Leech is
/// reduced modulo 8 to classes m 1 + 2c + 4q (m in {0,1}, c in the Golay code,
/// q a parity pattern with |q| = m mod 2); the Golay code is parametrized by
/// the MOG and the hexacode, and the sum-parity and top-row-parity
/// constraints by a min-plus convolution over F2^2, so the minimum over all
/// 8192 cosets is computed exactly in ~15k operations (after Conway & Sloane,
/// "Soft decoding techniques for codes and lattices, including the Golay code
/// and the Leech lattice", IEEE Trans. Inf. Theory 32 (1986), and Vardy &
/// Be'ery, "Maximum-likelihood decoding of the Leech lattice", IEEE Trans.
/// Inf. Theory 39 (1993)). The Leech lattice is the one of SPLAG ch. 4
/// sec. 11 built on the library's Golay code in MOG coordinate order
/// (spherecover::internal::GolayCodewords()); MakeDecoder adapts other orders.
std::unique_ptr<ClosestPointDecoder> MakeLeechDecoder();

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_CLOSEST_POINT_H_
