// Copyright 2026 The spherecover Authors.
/// \file
/// Exact rationals for Gram matrices.
///
/// Catalog Gram matrices have small rational entries (A_n*: i(n+1-j)/(n+1);
/// Leech: k/8) or published decimals, which are stored as the exact rational
/// they denote. Rational keeps numerator and denominator in 64 bits and throws
/// OverflowError instead of wrapping; computations that can grow beyond that
/// (Gram inverses in dimension 24, vertex enumeration) use GMP privately and
/// convert back. Invariant: den_ > 0 and gcd(|num_|, den_) == 1.
#ifndef SPHERECOVER_CORE_RATIONAL_H_
#define SPHERECOVER_CORE_RATIONAL_H_

#include <cstdint>
#include <string>
#include <vector>

namespace spherecover {

/// An exact rational number p/q with 64-bit numerator and denominator.
///
/// A value type, always in lowest terms with q > 0 (so == compares the
/// representation). Arithmetic is exact: every operation that would leave 64
/// bits throws OverflowError rather than wrapping or rounding. Safe to copy
/// and to use from many threads (no shared state).
class Rational {
 public:
  /// Zero.
  Rational() = default;
  /// The integer num (num/1); implicit, so integers mix with rationals.
  Rational(std::int64_t num) : num_(num) {}  // NOLINT: implicit from integer.
  /// Throws InvalidArgumentError if den == 0.
  Rational(std::int64_t num, std::int64_t den);

  /// Parses "3", "-1/3", "0.125", "-2.5e-3". A decimal denotes the exact
  /// rational it spells (0.1 is 1/10, not the nearest double). Throws
  /// InvalidArgumentError naming the text on anything else, and
  /// OverflowError when the value does not fit (a decimal exponent beyond
  /// +-36 after normalisation, or a numerator or denominator beyond int64).
  static Rational Parse(const std::string& text);

  /// Numerator p (any sign) and denominator q (> 0) of p/q in lowest terms.
  ///@{
  std::int64_t num() const { return num_; }
  std::int64_t den() const { return den_; }
  ///@}
  /// The nearest double to p/q (correctly rounded for |p|, q < 2^53).
  double ToDouble() const;
  /// "p/q", or "p" when q == 1. Parse(ToString()) == *this.
  std::string ToString() const;

  /// Exact arithmetic. Every operation throws OverflowError if the reduced
  /// result (or an intermediate product, computed in 128 bits) does not fit
  /// in 64 bits; / and /= throw InvalidArgumentError on division by zero.
  ///@{
  Rational operator-() const;
  Rational& operator+=(const Rational& o);
  Rational& operator-=(const Rational& o);
  Rational& operator*=(const Rational& o);
  Rational& operator/=(const Rational& o);  ///< Throws on division by zero.
  friend Rational operator+(Rational a, const Rational& b) { return a += b; }
  friend Rational operator-(Rational a, const Rational& b) { return a -= b; }
  friend Rational operator*(Rational a, const Rational& b) { return a *= b; }
  friend Rational operator/(Rational a, const Rational& b) { return a /= b; }
  ///@}
  /// Exact comparisons. Equality compares the reduced representation; the
  /// order compares p1 q2 with p2 q1 in 128 bits, so it never overflows.
  ///@{
  friend bool operator==(const Rational& a, const Rational& b) {
    return a.num_ == b.num_ && a.den_ == b.den_;
  }
  friend bool operator!=(const Rational& a, const Rational& b) { return !(a == b); }
  friend bool operator<(const Rational& a, const Rational& b);
  friend bool operator>(const Rational& a, const Rational& b) { return b < a; }
  friend bool operator<=(const Rational& a, const Rational& b) { return !(b < a); }
  friend bool operator>=(const Rational& a, const Rational& b) { return !(a < b); }
  ///@}

 private:
  friend struct RationalAccess;
  std::int64_t num_ = 0;
  std::int64_t den_ = 1;
};

/// A dense row-major matrix of rationals. Only what lattice work needs: the
/// exact Gram matrix, its symmetry and definiteness, determinant and inverse.
class RationalMatrix {
 public:
  /// The empty 0 x 0 matrix.
  RationalMatrix() = default;
  /// A rows x cols matrix of zeros (rows, cols >= 0; not checked).
  RationalMatrix(int rows, int cols) : rows_(rows), cols_(cols), data_(rows * cols) {}
  /// The n x n identity matrix.
  static RationalMatrix Identity(int n);

  /// Number of rows and columns.
  ///@{
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  ///@}
  /// Entry (i, j), 0-based, row-major storage. Indices are not checked:
  /// 0 <= i < rows(), 0 <= j < cols() is the caller's precondition.
  ///@{
  Rational& operator()(int i, int j) { return data_[i * cols_ + j]; }
  const Rational& operator()(int i, int j) const { return data_[i * cols_ + j]; }
  ///@}
  /// True iff the matrix is square and equal to its transpose (exactly).
  bool IsSymmetric() const;
  /// The transpose (cols() x rows()).
  RationalMatrix Transpose() const;
  /// Exact matrix product a b; throws InvalidArgumentError unless
  /// a.cols() == b.rows(), and OverflowError as Rational arithmetic does.
  friend RationalMatrix operator*(const RationalMatrix& a, const RationalMatrix& b);
  /// Exact scalar multiple s a (OverflowError as Rational arithmetic).
  friend RationalMatrix operator*(const Rational& s, const RationalMatrix& a);
  /// Same shape and exactly equal entries.
  friend bool operator==(const RationalMatrix& a, const RationalMatrix& b) {
    return a.rows_ == b.rows_ && a.cols_ == b.cols_ && a.data_ == b.data_;
  }

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<Rational> data_;
};

/// Exact determinant, by fraction-free elimination in GMP.
/// Throws OverflowError if the result does not fit in a Rational.
Rational Determinant(const RationalMatrix& a);
/// Exact inverse; throws InvalidArgumentError if a is singular.
RationalMatrix Inverse(const RationalMatrix& a);
/// True iff the symmetric matrix a is positive definite (exact: all leading
/// principal minors > 0, by Sylvester's criterion via exact LDL^T).
bool IsPositiveDefinite(const RationalMatrix& a);

}  // namespace spherecover

#endif  // SPHERECOVER_CORE_RATIONAL_H_
