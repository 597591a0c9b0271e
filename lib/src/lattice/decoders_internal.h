// Copyright 2026 The spherecover Authors.
// Private helpers shared by the closest-point decoders (decoders.cc,
// leech_decoder.cc, generic_decoder.cc), the constructions module and the
// tests. Not installed.
#ifndef SPHERECOVER_LATTICE_DECODERS_INTERNAL_H_
#define SPHERECOVER_LATTICE_DECODERS_INTERNAL_H_

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "spherecover/lattice/closest_point.h"

namespace spherecover::internal {

// ---------------------------------------------------------------------------
// The extended binary Golay code C24 and the Leech lattice.

// The 4096 codewords of the extended binary Golay code C24, as 24-bit masks
// (bit i is coordinate i), sorted increasingly (so [0] is the zero word).
// Built from the MOG/hexacode description (Conway & Sloane, SPLAG ch. 11
// sec. 2; Conway, "The miracle octad generator"): coordinate i = 4 * col +
// row of a 4 x 6 array whose rows are labelled 0, 1, w, w-bar in F4. An array
// is a codeword iff every column has the parity of the top row, and the
// "scores" (per column, the F4-sum of the labels of its set rows) form a word
// of the hexacode {(a, b, c, f(1), f(w), f(w-bar)) : f(x) = a x^2 + b x + c}.
// The result is a linear [24, 12, 8] code, hence the Golay code (it is the
// unique such code up to equivalence); decoders_test.cc checks the count and
// the weight enumerator 1 + 759 z^8 + 2576 z^12 + 759 z^16 + z^24.
// The Leech decoder depends on this exact coordinate order; constructions of
// the Leech lattice that are to be decoded by MakeLeechDecoder() must use it.
// Thread-safe (a function-local static).
const std::vector<std::uint32_t>& GolayCodewords();

// Twelve codewords of GolayCodewords() that form an F2-basis of the code,
// chosen greedily in the code's sorted order: a word joins the basis if it
// is not in the span so far.
std::vector<std::uint32_t> GolayBasis();

// The hexacode words as used above: word w has symbols (w >> 2*j) & 3 for
// columns j = 0..5, with F4 encoded as 0, 1, w = 2, w-bar = 3 (addition is
// XOR). 64 entries.
const std::vector<std::uint16_t>& HexacodeWords();

// A basis (columns) of the Leech lattice in natural coordinates Z^24 / sqrt 8:
//   Lambda_24 = (1/sqrt 8) { m 1 + 2 c + 4 y : m in {0, 1}, c in C24,
//                            y in Z^24, sum y = m (mod 2) }
// (SPLAG ch. 4 sec. 11, with C24 = GolayCodewords()). The Gram matrix is
// integral, even, with determinant 1 and minimal norm 4.
Eigen::MatrixXd LeechNaturalBasis();

// True iff x / sqrt 8 lies in the Leech lattice above (x integral).
bool IsLeechPointScaled(const std::int64_t* x);

// A coordinate permutation perm (coordinate i goes to perm[i]) mapping the
// code onto GolayCodewords(), or empty if `code` is not a Golay code (4096
// distinct words of length 24 whose octads match). Found by a backtracking
// search on octads (the Steiner system S(5, 8, 24)); milliseconds.
std::vector<int> GolayIsomorphism(const std::vector<std::uint32_t>& code);

// The Leech decoder for the lattice built as above from the code
// {c : perm(c) in GolayCodewords()}: coordinate i of a query is MOG
// coordinate perm[i]. An empty perm is the identity (MakeLeechDecoder()).
std::unique_ptr<ClosestPointDecoder> MakePermutedLeechDecoder(std::vector<int> perm);

// ---------------------------------------------------------------------------
// Decoder plumbing.

// Throws InvalidArgumentError unless x has `dim` finite entries; the message
// names the decoder and the argument.
void CheckQuery(const Eigen::VectorXd& x, int dim, const std::string& decoder);

// Implements Closest() on top of ClosestUnchecked() for every decoder.
class DecoderBase : public ClosestPointDecoder {
 public:
  Eigen::VectorXd Closest(const Eigen::VectorXd& x) const final {
    CheckQuery(x, dim(), name());
    Eigen::VectorXd out(dim());
    ClosestUnchecked(x.data(), out.data());
    return out;
  }
};

// Nearest integer to v, for |v| < 2^51 (callers guarantee it: CheckQuery
// bounds queries by 2^46). Adding and subtracting 1.5 * 2^52 rounds to an
// integer in the current (round-to-nearest-even) mode in two additions,
// without a libm call or an int conversion (the default x86-64 target has no
// SSE4.1 roundsd); the compiler may not fold it, as that needs
// -fassociative-math. Ties go to even, which is a nearest integer too.
inline double RoundNearest(double v) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
  return (v + kMagic) - kMagic;
}

// floor(v) for |v| < 2^51.
inline double FastFloor(double v) {
  const double r = RoundNearest(v);
  return r > v ? r - 1.0 : r;
}

// A scratch array on the stack for small sizes (every decoder up to this
// dimension runs without touching the heap), on the heap otherwise.
template <typename T, int kInline = 256>
class ScratchArray {
 public:
  explicit ScratchArray(int size) {
    if (size > kInline) {
      heap_.resize(static_cast<std::size_t>(size));
      data_ = heap_.data();
    } else {
      data_ = inline_;
    }
  }
  ScratchArray(const ScratchArray&) = delete;
  ScratchArray& operator=(const ScratchArray&) = delete;
  T* data() { return data_; }
  T& operator[](int i) { return data_[i]; }

 private:
  T inline_[kInline];
  std::vector<T> heap_;
  T* data_;
};

}  // namespace spherecover::internal

#endif  // SPHERECOVER_LATTICE_DECODERS_INTERNAL_H_
