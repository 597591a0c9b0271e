// Copyright 2026 The spherecover Authors.
#include "spherecover/core/rational.h"

#include <gmpxx.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/mpq_matrix_internal.h"
#include "spherecover/core/error.h"

namespace spherecover {

// -Wpedantic rejects the __int128 keyword; __extension__ marks its use as
// deliberate. 128 bits hold any product of two int64 values, so overflow is
// detected once, on narrowing back.
__extension__ typedef __int128 Wide;

struct RationalAccess {
  static Rational FromWide(Wide num, Wide den) {
    if (den == 0) throw InvalidArgumentError("Rational: zero denominator");
    if (den < 0) {
      num = -num;
      den = -den;
    }
    Wide a = num < 0 ? -num : num;
    Wide b = den;
    while (b != 0) {
      Wide t = a % b;
      a = b;
      b = t;
    }
    if (a > 1) {
      num /= a;
      den /= a;
    }
    constexpr Wide kMax = std::numeric_limits<std::int64_t>::max();
    if (num > kMax || num < -kMax || den > kMax) {
      throw OverflowError("Rational: result does not fit in 64 bits");
    }
    Rational r;
    r.num_ = static_cast<std::int64_t>(num);
    r.den_ = static_cast<std::int64_t>(den);
    return r;
  }
};

Rational::Rational(std::int64_t num, std::int64_t den) {
  *this = RationalAccess::FromWide(num, den);
}

Rational Rational::Parse(const std::string& text) {
  auto fail = [&text]() -> Rational {
    throw InvalidArgumentError("not a rational number: '" + text + "'");
  };
  std::string s;
  for (char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c))) s += c;
  }
  if (s.empty()) return fail();
  const auto slash = s.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t pos = 0;
      const long long p = std::stoll(s.substr(0, slash), &pos);
      if (pos != slash) return fail();
      const std::string d = s.substr(slash + 1);
      const long long q = std::stoll(d, &pos);
      if (pos != d.size() || q == 0) return fail();
      return Rational(p, q);
    }
    // Decimal: [sign] digits [. digits] [e[sign]digits], read exactly.
    std::size_t i = 0;
    bool neg = false;
    if (s[i] == '+' || s[i] == '-') neg = s[i++] == '-';
    mpz_class mant = 0;
    long exp10 = 0;
    bool any = false;
    for (; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i) {
      mant = mant * 10 + (s[i] - '0');
      any = true;
    }
    if (i < s.size() && s[i] == '.') {
      for (++i; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i) {
        mant = mant * 10 + (s[i] - '0');
        --exp10;
        any = true;
      }
    }
    if (!any) return fail();
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
      std::size_t pos = 0;
      const std::string e = s.substr(i + 1);
      const long ev = std::stol(e, &pos);
      if (pos != e.size()) return fail();
      // Refuse a huge exponent before adding it: exp10 + ev could overflow,
      // and std::abs(LONG_MIN) is undefined (the fuzzer's
      // "1e-9223372036854775808" reached GMP with 2^63 and aborted).
      if (ev > 1000000 || ev < -1000000) {
        throw OverflowError("Rational: exponent too large in '" + text + "'");
      }
      exp10 += ev;
      i = s.size();
    }
    if (i != s.size()) return fail();
    if (std::abs(exp10) > 36) throw OverflowError("Rational: exponent too large in '" + text + "'");
    mpq_class q(mant);
    mpz_class p10;
    mpz_ui_pow_ui(p10.get_mpz_t(), 10, static_cast<unsigned long>(std::abs(exp10)));
    if (exp10 >= 0) {
      q *= p10;
    } else {
      q /= p10;
    }
    q.canonicalize();
    if (neg) q = -q;
    if (!q.get_num().fits_slong_p() || !q.get_den().fits_slong_p()) {
      throw OverflowError("Rational: '" + text + "' does not fit in 64 bits");
    }
    return Rational(q.get_num().get_si(), q.get_den().get_si());
  } catch (const std::logic_error&) {  // stoll: invalid_argument / out_of_range
    return fail();
  }
}

double Rational::ToDouble() const { return static_cast<double>(num_) / static_cast<double>(den_); }

std::string Rational::ToString() const {
  std::ostringstream os;
  os << num_;
  if (den_ != 1) os << '/' << den_;
  return os.str();
}

Rational Rational::operator-() const { return RationalAccess::FromWide(-Wide(num_), den_); }
Rational& Rational::operator+=(const Rational& o) {
  return *this = RationalAccess::FromWide(Wide(num_) * o.den_ + Wide(o.num_) * den_,
                                          Wide(den_) * o.den_);
}
Rational& Rational::operator-=(const Rational& o) { return *this += -o; }
Rational& Rational::operator*=(const Rational& o) {
  return *this = RationalAccess::FromWide(Wide(num_) * o.num_, Wide(den_) * o.den_);
}
Rational& Rational::operator/=(const Rational& o) {
  if (o.num_ == 0) throw InvalidArgumentError("Rational: division by zero");
  return *this = RationalAccess::FromWide(Wide(num_) * o.den_, Wide(den_) * o.num_);
}
bool operator<(const Rational& a, const Rational& b) {
  return Wide(a.num_) * b.den_ < Wide(b.num_) * a.den_;
}

RationalMatrix RationalMatrix::Identity(int n) {
  RationalMatrix m(n, n);
  for (int i = 0; i < n; ++i) m(i, i) = 1;
  return m;
}

bool RationalMatrix::IsSymmetric() const {
  if (rows_ != cols_) return false;
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < i; ++j)
      if ((*this)(i, j) != (*this)(j, i)) return false;
  return true;
}

RationalMatrix RationalMatrix::Transpose() const {
  RationalMatrix t(cols_, rows_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) t(j, i) = (*this)(i, j);
  return t;
}

namespace {

using internal::MpqMatrix;

MpqMatrix ToMpq(const RationalMatrix& a) {
  MpqMatrix m(a.rows(), std::vector<mpq_class>(a.cols()));
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) {
      m[i][j] = mpq_class(mpz_class(static_cast<long>(a(i, j).num())),
                          mpz_class(static_cast<long>(a(i, j).den())));
      m[i][j].canonicalize();
    }
  return m;
}

Rational FromMpq(const mpq_class& q) {
  if (!q.get_num().fits_slong_p() || !q.get_den().fits_slong_p()) {
    throw OverflowError("Rational: exact result does not fit in 64 bits");
  }
  return Rational(q.get_num().get_si(), q.get_den().get_si());
}

void RequireSquare(const RationalMatrix& a, const char* what) {
  if (a.rows() != a.cols() || a.rows() == 0) {
    std::ostringstream os;
    os << what << ": matrix must be square and non-empty, got " << a.rows() << "x" << a.cols();
    throw InvalidArgumentError(os.str());
  }
}

}  // namespace

RationalMatrix operator*(const RationalMatrix& a, const RationalMatrix& b) {
  if (a.cols() != b.rows()) throw InvalidArgumentError("RationalMatrix product: size mismatch");
  const MpqMatrix x = ToMpq(a), y = ToMpq(b);
  RationalMatrix c(a.rows(), b.cols());
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j) {
      mpq_class s = 0;
      for (int k = 0; k < a.cols(); ++k) s += x[i][k] * y[k][j];
      c(i, j) = FromMpq(s);
    }
  return c;
}

RationalMatrix operator*(const Rational& s, const RationalMatrix& a) {
  RationalMatrix c = a;
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) c(i, j) = s * a(i, j);
  return c;
}

namespace {

// The matrix scaled to integers by the least common multiple D of its
// denominators, for fraction-free (Bareiss) elimination: mpq arithmetic
// reduces every intermediate by a gcd, which made the catalog's 24 x 24
// determinants and definiteness tests most of its load time.
std::vector<std::vector<mpz_class>> ScaledToIntegers(const RationalMatrix& a, mpz_class* d) {
  *d = 1;
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j)
      mpz_lcm(d->get_mpz_t(), d->get_mpz_t(),
              mpz_class(static_cast<long>(a(i, j).den())).get_mpz_t());
  std::vector<std::vector<mpz_class>> m(a.rows(), std::vector<mpz_class>(a.cols()));
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) {
      m[i][j] =
          mpz_class(static_cast<long>(a(i, j).num())) * (*d / static_cast<long>(a(i, j).den()));
    }
  return m;
}

// Bareiss elimination of the integer matrix m in place (Bareiss 1968): after
// step k, m[k][k] is the (k + 1)-th leading principal minor of the matrix
// (with rows swapped when `pivot` allows it). Returns false, without
// finishing, if a zero pivot is met and cannot (or may not) be swapped;
// *sign is -1 after an odd number of swaps.
bool Bareiss(std::vector<std::vector<mpz_class>>* mp, bool pivot, bool stop_at_nonpositive,
             int* sign) {
  auto& m = *mp;
  const int n = static_cast<int>(m.size());
  *sign = 1;
  mpz_class prev = 1;
  for (int k = 0; k < n; ++k) {
    if (m[k][k] == 0 && pivot) {
      int p = k + 1;
      while (p < n && m[p][k] == 0) ++p;
      if (p == n) return false;
      std::swap(m[p], m[k]);
      *sign = -*sign;
    }
    if (m[k][k] == 0 || (stop_at_nonpositive && m[k][k] < 0)) return false;
    for (int i = k + 1; i < n; ++i) {
      for (int j = k + 1; j < n; ++j) {
        m[i][j] = m[i][j] * m[k][k] - m[i][k] * m[k][j];
        mpz_divexact(m[i][j].get_mpz_t(), m[i][j].get_mpz_t(), prev.get_mpz_t());
      }
    }
    prev = m[k][k];
  }
  return true;
}

}  // namespace

Rational Determinant(const RationalMatrix& a) {
  RequireSquare(a, "Determinant");
  const int n = a.rows();
  if (n == 0) return Rational(1);
  mpz_class d;
  auto m = ScaledToIntegers(a, &d);
  int sign = 1;
  if (!Bareiss(&m, /*pivot=*/true, /*stop_at_nonpositive=*/false, &sign)) return Rational(0);
  // det(D a) = D^n det(a).
  mpz_class dn;
  mpz_pow_ui(dn.get_mpz_t(), d.get_mpz_t(), static_cast<unsigned long>(n));
  mpq_class det(sign * m[n - 1][n - 1], dn);
  det.canonicalize();
  return FromMpq(det);
}

namespace internal {

MpqMatrix InverseMpq(MpqMatrix m) {
  const int n = static_cast<int>(m.size());
  MpqMatrix inv(n, std::vector<mpq_class>(n, 0));
  for (int i = 0; i < n; ++i) inv[i][i] = 1;
  for (int c = 0; c < n; ++c) {
    int p = c;
    while (p < n && m[p][c] == 0) ++p;
    if (p == n) throw InvalidArgumentError("Inverse: matrix is singular");
    std::swap(m[p], m[c]);
    std::swap(inv[p], inv[c]);
    const mpq_class d = m[c][c];
    for (int k = 0; k < n; ++k) {
      m[c][k] /= d;
      inv[c][k] /= d;
    }
    for (int r = 0; r < n; ++r) {
      if (r == c || m[r][c] == 0) continue;
      const mpq_class f = m[r][c];
      for (int k = 0; k < n; ++k) {
        m[r][k] -= f * m[c][k];
        inv[r][k] -= f * inv[c][k];
      }
    }
  }
  return inv;
}

}  // namespace internal

RationalMatrix Inverse(const RationalMatrix& a) {
  RequireSquare(a, "Inverse");
  const int n = a.rows();
  const MpqMatrix inv = internal::InverseMpq(ToMpq(a));
  RationalMatrix out(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out(i, j) = FromMpq(inv[i][j]);
  return out;
}

bool IsPositiveDefinite(const RationalMatrix& a) {
  RequireSquare(a, "IsPositiveDefinite");
  if (!a.IsSymmetric()) return false;
  // Sylvester's criterion: a symmetric matrix is positive definite iff every
  // leading principal minor is positive; Bareiss without row swaps yields
  // them in turn (scaled by D^k > 0, which keeps their signs).
  mpz_class d;
  auto m = ScaledToIntegers(a, &d);
  int sign = 1;
  return Bareiss(&m, /*pivot=*/false, /*stop_at_nonpositive=*/true, &sign);
}

}  // namespace spherecover
