// Copyright 2026 The spherecover Authors.
// Private building blocks of enumeration.cc, shared with voronoi.cc.
//
// The split of CONTRIBUTING.md, "Floating proposes, exact certifies": floating
// enumeration proposes candidates with a deliberately widened bound, and exact
// integer arithmetic (ExactNorm) decides. Nothing here is installed.
#ifndef SPHERECOVER_LATTICE_ENUMERATION_INTERNAL_H_
#define SPHERECOVER_LATTICE_ENUMERATION_INTERNAL_H_

#include <gmpxx.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "spherecover/core/rational.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {
namespace internal {

// Relative widening of every floating enumeration bound. Candidates found in
// the widened region are discarded by the exact re-check, so the only cost of
// a generous value is a few extra candidates; 1e-9 is far above the rounding
// error of a Cholesky factorisation of a well-conditioned (LLL-reduced) Gram
// matrix in dimension <= 64.
inline constexpr double kEnumerationSlack = 1e-9;

// Relative tolerance for "equal norms" when a lattice has only a floating
// Gram matrix (there is nothing exact to decide with).
inline constexpr double kFloatingNormTolerance = 1e-9;

// Calls visit(x, approx_norm) for every nonzero integer vector x with
// x' gram x <= bound * (1 + kEnumerationSlack) (Fincke & Pohst 1985: the
// norm as a sum of squares over the Cholesky factor, enumerated coordinate by
// coordinate from the last). With modulo_sign only one of each pair +-x is
// visited: the one whose last nonzero coordinate is positive. gram should be
// LLL-reduced for speed; correctness does not depend on it. x is valid only
// during the call.
void FinckePohst(const Eigen::MatrixXd& gram, double bound, bool modulo_sign,
                 const std::function<void(const IntVector& x, double approx_norm)>& visit);

// The Gram matrix of an LLL-reduced basis, together with the transformation.
struct ReducedBasis {
  IntMatrix u;           // lattice coefficients c = u * x for reduced x
  Eigen::MatrixXd gram;  // u' G u
};
ReducedBasis Reduce(const Eigen::MatrixXd& gram);

// Exact norms c' G c of integer coefficient vectors for a rational Gram
// matrix G = G_int / denominator. Norms are returned scaled by denominator
// (as integers), so that they compare without division.
class ExactNorm {
 public:
  explicit ExactNorm(const RationalMatrix& gram);
  // Any symmetric rational matrix (for instance the exact values of a
  // floating Gram matrix's doubles).
  explicit ExactNorm(const std::vector<std::vector<mpq_class>>& gram);
  int dim() const { return static_cast<int>(int_gram_.size()); }
  const mpz_class& denominator() const { return denominator_; }
  // c' G_int c. 128-bit arithmetic when it cannot overflow, else GMP.
  mpz_class Scaled(const IntVector& c) const;
  // c' G_int d (the scaled inner product).
  mpz_class ScaledInner(const IntVector& c, const IntVector& d) const;
  mpq_class Norm(const IntVector& c) const;
  // Entry (i, j) of G_int.
  const mpz_class& IntEntry(int i, int j) const { return int_gram_mpz_[i][j]; }

 private:
  mpz_class denominator_;
  std::vector<std::vector<mpz_class>> int_gram_mpz_;
  std::vector<std::vector<std::int64_t>> int_gram_;  // valid if fits_int64_
  bool fits_int64_ = false;
  int gram_bits_ = 0;  // bit length of max |G_int(i, j)|
};

// The lattice's Gram matrix as exact rationals: the exact Gram when there is
// one, otherwise the exact values of the stored doubles (so that exact
// algorithms decide for the Gram matrix as stored).
std::vector<std::vector<mpq_class>> ExactGramOf(const Lattice& lattice);

// 128-bit integers for exact products of 64-bit values (-Wpedantic rejects
// the keyword; __extension__ marks the use as deliberate).
__extension__ typedef __int128 Wide;
__extension__ typedef unsigned __int128 UWide;

// The exact value of a 128-bit integer (including the most negative one).
mpz_class WideToMpz(Wide w);

// mpq <-> Rational; FromMpq throws OverflowError if it does not fit.
mpq_class ToMpq(const Rational& r);
Rational FromMpq(const mpq_class& q);

// The exact rational value of a finite double.
mpq_class ExactDouble(double x);

// The double nearest to q (mpq_get_d truncates instead).
double NearestDouble(const mpq_class& q);

// c = u * x, with overflow checks (throws OverflowError).
IntVector Transform(const IntMatrix& u, const IntVector& x);

// Makes the first nonzero entry positive (the canonical one of +-c).
void CanonicalizeSign(IntVector* c);

// Lexicographic order of coefficient vectors, for deterministic ties.
bool LexLess(const IntVector& a, const IntVector& b);

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_ENUMERATION_INTERNAL_H_
