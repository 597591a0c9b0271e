// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/enumeration.h"

#include <gmpxx.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "lattice/enumeration_internal.h"
#include "spherecover/core/error.h"

namespace spherecover {

bool ShortVectorOptions::IsValid(std::string* why) const {
  if (max_vectors >= 1) return true;
  if (why) *why = "options.max_vectors must be >= 1, got " + std::to_string(max_vectors);
  return false;
}
namespace internal {
namespace {

// -Wpedantic rejects the __int128 keyword; __extension__ marks its use as
// deliberate (as in core/rational.cc).

std::int64_t CheckedMulAdd(std::int64_t a, std::int64_t q, std::int64_t b) {
  // a - q * b, throwing instead of wrapping.
  std::int64_t prod = 0;
  std::int64_t out = 0;
  if (__builtin_mul_overflow(q, b, &prod) || __builtin_sub_overflow(a, prod, &out)) {
    throw OverflowError("LllReduce: a transformation entry does not fit in 64 bits");
  }
  return out;
}

int BitLength(std::int64_t v) {
  std::uint64_t m = v < 0 ? -static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  int bits = 0;
  while (m != 0) {
    ++bits;
    m >>= 1;
  }
  return bits;
}

void CheckGram(const Eigen::MatrixXd& gram, const char* who) {
  if (gram.rows() == 0 || gram.rows() != gram.cols()) {
    std::ostringstream os;
    os << who << ": gram must be square and non-empty, got " << gram.rows() << "x" << gram.cols();
    throw InvalidArgumentError(os.str());
  }
  if (!gram.allFinite()) {
    throw InvalidArgumentError(std::string(who) + ": gram has a NaN or infinite entry");
  }
}

// Recursive Fincke-Pohst over levels n-1 .. 0 (Fincke & Pohst, Math. Comp.
// 44 (1985), eq. (2.8)-(2.9)): with the Cholesky factor R of the Gram
// matrix, q_ii = R_ii^2 and q_ij = R_ij / R_ii, the norm is
//   sum_i q_ii (x_i + sum_{j>i} q_ij x_j)^2,
// so each coordinate ranges over an interval around its centre.
class FinckePohstWalker {
 public:
  FinckePohstWalker(const Eigen::MatrixXd& gram, double bound, bool modulo_sign,
                    const std::function<void(const IntVector&, double)>& visit)
      : n_(static_cast<int>(gram.rows())), modulo_sign_(modulo_sign), visit_(visit) {
    const Eigen::LLT<Eigen::MatrixXd> llt(gram);
    if (llt.info() != Eigen::Success) {
      throw InvalidArgumentError("FinckePohst: gram is not positive definite");
    }
    const Eigen::MatrixXd r = llt.matrixU();
    q_diag_.resize(n_);
    q_.resize(n_, n_);
    for (int i = 0; i < n_; ++i) {
      if (!(r(i, i) > 0)) throw InvalidArgumentError("FinckePohst: gram is not positive definite");
      q_diag_[i] = r(i, i) * r(i, i);
      for (int j = i + 1; j < n_; ++j) q_(i, j) = r(i, j) / r(i, i);
    }
    // Absolute slack relative to the lattice's scale as well, so that a
    // zero-ish bound still tolerates rounding.
    bound_ =
        bound * (1.0 + kEnumerationSlack) + kEnumerationSlack * 1e-3 * gram.diagonal().minCoeff();
    x_ = IntVector::Zero(n_);
  }

  void Run() { Level(n_ - 1, bound_, true); }

 private:
  void Level(int i, double remaining, bool all_higher_zero) {
    double centre = 0.0;
    for (int j = i + 1; j < n_; ++j) centre -= q_(i, j) * static_cast<double>(x_[j]);
    const double half_width = std::sqrt(std::max(0.0, remaining / q_diag_[i]));
    const double lo_d = std::ceil(centre - half_width);
    const double hi_d = std::floor(centre + half_width);
    if (!(lo_d <= hi_d)) return;
    if (std::fabs(lo_d) > 4.0e18 || std::fabs(hi_d) > 4.0e18) {
      throw OverflowError("FinckePohst: coordinate range exceeds 64 bits (bound far too large)");
    }
    std::int64_t lo = static_cast<std::int64_t>(lo_d);
    const std::int64_t hi = static_cast<std::int64_t>(hi_d);
    // With all higher coordinates zero the centre is 0 and the interval is
    // symmetric: x_i > 0 picks one of each pair, x_i = 0 recurses.
    if (modulo_sign_ && all_higher_zero) lo = std::max<std::int64_t>(lo, 0);
    for (std::int64_t v = lo; v <= hi; ++v) {
      const double d = static_cast<double>(v) - centre;
      const double used = q_diag_[i] * d * d;
      if (used > remaining) continue;
      x_[i] = v;
      const bool zero_here = all_higher_zero && v == 0;
      if (i == 0) {
        if (!zero_here) visit_(x_, bound_ - (remaining - used));
      } else {
        Level(i - 1, remaining - used, zero_here);
      }
    }
    x_[i] = 0;
  }

  int n_;
  bool modulo_sign_;
  const std::function<void(const IntVector&, double)>& visit_;
  Eigen::VectorXd q_diag_;
  Eigen::MatrixXd q_;
  double bound_ = 0.0;
  IntVector x_;
};

}  // namespace

void FinckePohst(const Eigen::MatrixXd& gram, double bound, bool modulo_sign,
                 const std::function<void(const IntVector& x, double approx_norm)>& visit) {
  CheckGram(gram, "FinckePohst");
  if (!std::isfinite(bound) || bound < 0) {
    std::ostringstream os;
    os << "FinckePohst: bound must be finite and >= 0, got " << bound;
    throw InvalidArgumentError(os.str());
  }
  FinckePohstWalker walker(gram, bound, modulo_sign, visit);
  walker.Run();
}

ReducedBasis Reduce(const Eigen::MatrixXd& gram) {
  ReducedBasis out;
  out.u = LllReduce(gram);
  const Eigen::MatrixXd u = out.u.cast<double>();
  out.gram = u.transpose() * gram * u;
  out.gram = 0.5 * (out.gram + out.gram.transpose()).eval();
  return out;
}

mpq_class ToMpq(const Rational& r) {
  mpq_class q(mpz_class(static_cast<long>(r.num())), mpz_class(static_cast<long>(r.den())));
  q.canonicalize();
  return q;
}

Rational FromMpq(const mpq_class& q) {
  if (!q.get_num().fits_slong_p() || !q.get_den().fits_slong_p()) {
    throw OverflowError("exact value " + q.get_str() + " does not fit in a 64-bit Rational");
  }
  return Rational(q.get_num().get_si(), q.get_den().get_si());
}

mpq_class ExactDouble(double x) {
  // mpq_set_d is exact for finite doubles (GMP manual, "Rational
  // Conversions").
  mpq_class q;
  mpq_set_d(q.get_mpq_t(), x);
  return q;
}

namespace {

std::vector<std::vector<mpq_class>> ToMpqMatrix(const RationalMatrix& g) {
  std::vector<std::vector<mpq_class>> m(g.rows(), std::vector<mpq_class>(g.cols()));
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) m[i][j] = ToMpq(g(i, j));
  return m;
}

}  // namespace

std::vector<std::vector<mpq_class>> ExactGramOf(const Lattice& lattice) {
  if (lattice.exact_gram()) return ToMpqMatrix(*lattice.exact_gram());
  const int n = lattice.dim();
  std::vector<std::vector<mpq_class>> m(n, std::vector<mpq_class>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m[i][j] = ExactDouble(lattice.gram()(i, j));
  return m;
}

ExactNorm::ExactNorm(const RationalMatrix& gram) : ExactNorm(ToMpqMatrix(gram)) {}

ExactNorm::ExactNorm(const std::vector<std::vector<mpq_class>>& gram) {
  const int n = static_cast<int>(gram.size());
  denominator_ = 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      mpz_lcm(denominator_.get_mpz_t(), denominator_.get_mpz_t(), gram[i][j].get_den_mpz_t());
    }
  int_gram_mpz_.assign(n, std::vector<mpz_class>(n));
  int_gram_.assign(n, std::vector<std::int64_t>(n, 0));
  fits_int64_ = true;
  gram_bits_ = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const mpq_class g = gram[i][j] * denominator_;
      int_gram_mpz_[i][j] = g.get_num();  // the denominator divides: an integer
      if (int_gram_mpz_[i][j].fits_slong_p()) {
        int_gram_[i][j] = int_gram_mpz_[i][j].get_si();
        gram_bits_ = std::max(gram_bits_, BitLength(int_gram_[i][j]));
      } else {
        fits_int64_ = false;
      }
    }
}

mpz_class ExactNorm::Scaled(const IntVector& c) const { return ScaledInner(c, c); }

mpz_class ExactNorm::ScaledInner(const IntVector& c, const IntVector& d) const {
  const int n = dim();
  if (fits_int64_) {
    int c_bits = 0;
    int d_bits = 0;
    for (int i = 0; i < n; ++i) {
      c_bits = std::max(c_bits, BitLength(c[i]));
      d_bits = std::max(d_bits, BitLength(d[i]));
    }
    int n_bits = BitLength(static_cast<std::int64_t>(n) * n);
    // |sum| <= n^2 * max|G| * max|c| * max|d| < 2^(bits), safe below 2^126.
    if (gram_bits_ + c_bits + d_bits + n_bits <= 125) {
      Wide sum = 0;
      for (int i = 0; i < n; ++i) {
        if (c[i] == 0) continue;
        Wide row = 0;
        for (int j = 0; j < n; ++j) row += static_cast<Wide>(int_gram_[i][j]) * d[j];
        sum += row * c[i];
      }
      return WideToMpz(sum);
    }
  }
  mpz_class sum = 0;
  for (int i = 0; i < n; ++i) {
    if (c[i] == 0) continue;
    mpz_class row = 0;
    for (int j = 0; j < n; ++j) row += int_gram_mpz_[i][j] * mpz_class(static_cast<long>(d[j]));
    sum += row * mpz_class(static_cast<long>(c[i]));
  }
  return sum;
}

double NearestDouble(const mpq_class& q) {
  // mpq_get_d truncates towards zero; the neighbour away from zero may be
  // nearer.
  const double t = q.get_d();
  if (q == 0) return 0.0;
  const double away = std::nextafter(t, q > 0 ? std::numeric_limits<double>::infinity()
                                              : -std::numeric_limits<double>::infinity());
  if (!std::isfinite(away)) return t;
  const mpq_class dt = abs(q - ExactDouble(t));
  const mpq_class da = abs(q - ExactDouble(away));
  return da < dt ? away : t;
}

mpq_class ExactNorm::Norm(const IntVector& c) const {
  mpq_class q(Scaled(c), denominator_);
  q.canonicalize();
  return q;
}

IntVector Transform(const IntMatrix& u, const IntVector& x) {
  IntVector c = IntVector::Zero(u.rows());
  for (int i = 0; i < u.rows(); ++i) {
    Wide s = 0;
    for (int j = 0; j < u.cols(); ++j) s += static_cast<Wide>(u(i, j)) * x[j];
    if (s > std::numeric_limits<std::int64_t>::max() ||
        s < -std::numeric_limits<std::int64_t>::max()) {
      throw OverflowError("lattice coefficient does not fit in 64 bits");
    }
    c[i] = static_cast<std::int64_t>(s);
  }
  return c;
}

void CanonicalizeSign(IntVector* c) {
  for (int i = 0; i < c->size(); ++i) {
    if ((*c)[i] == 0) continue;
    if ((*c)[i] < 0) *c = -*c;
    return;
  }
}

bool LexLess(const IntVector& a, const IntVector& b) {
  return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(), b.data() + b.size());
}

mpz_class WideToMpz(Wide w) {
  const bool negative = w < 0;
  // Magnitude as unsigned so that the most negative value is handled too.
  const UWide mag = negative ? -static_cast<UWide>(w) : static_cast<UWide>(w);
  mpz_class hi(static_cast<unsigned long>(static_cast<std::uint64_t>(mag >> 64)));
  mpz_class lo(static_cast<unsigned long>(static_cast<std::uint64_t>(mag)));
  mpz_class out = (hi << 64) + lo;
  return negative ? mpz_class(-out) : out;
}

}  // namespace internal

// LLL in its Gram-matrix form (Cohen, "A Course in Computational Algebraic
// Number Theory", Algorithm 2.6.3, with the size reduction of 2.6.3 step 3
// applied to all j < k), in long double. The Gram-Schmidt row of b_k is
// recomputed from the current Gram matrix whenever k changes, which keeps
// floating drift from accumulating across swaps.
IntMatrix LllReduce(const Eigen::MatrixXd& gram, double delta) {
  internal::CheckGram(gram, "LllReduce");
  if (!(delta > 0.25 && delta <= 1.0)) {
    std::ostringstream os;
    os << "LllReduce: delta must be in (1/4, 1], got " << delta;
    throw InvalidArgumentError(os.str());
  }
  using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using LVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int n = static_cast<int>(gram.rows());
  IntMatrix u = IntMatrix::Identity(n, n);
  LMatrix h = gram.cast<long double>();
  h = (0.5L * (h + h.transpose())).eval();
  LMatrix mu = LMatrix::Zero(n, n);
  LMatrix r = LMatrix::Zero(n, n);  // r(i, j) = <b_i, b*_j>
  LVector b = LVector::Zero(n);     // |b*_i|^2

  auto compute_row = [&](int i) {
    for (int j = 0; j < i; ++j) {
      long double s = h(i, j);
      for (int l = 0; l < j; ++l) s -= mu(j, l) * r(i, l);
      r(i, j) = s;
      mu(i, j) = s / b(j);
    }
    long double s = h(i, i);
    for (int l = 0; l < i; ++l) s -= mu(i, l) * r(i, l);
    if (!(s > 0)) {
      throw InvalidArgumentError("LllReduce: gram is not positive definite (numerically)");
    }
    b(i) = s;
  };

  // Subtract q times basis vector j from basis vector k, in U and in H.
  auto subtract = [&](int k, int j, std::int64_t q) {
    for (int i = 0; i < n; ++i) u(i, k) = internal::CheckedMulAdd(u(i, k), q, u(i, j));
    const long double lq = static_cast<long double>(q);
    const long double hkk = h(k, k) - 2.0L * lq * h(k, j) + lq * lq * h(j, j);
    for (int i = 0; i < n; ++i) {
      if (i == k) continue;
      h(k, i) -= lq * h(j, i);
      h(i, k) = h(k, i);
    }
    h(k, k) = hkk;
  };

  auto swap = [&](int k) {
    u.col(k).swap(u.col(k - 1));
    h.col(k).swap(h.col(k - 1));
    h.row(k).swap(h.row(k - 1));
  };

  compute_row(0);
  // LLL makes O(n^2 log B) swaps; this cap only catches a floating-point
  // livelock on a hopelessly ill-conditioned input.
  const std::int64_t max_steps = 1'000'000 + 10'000LL * n * n;
  std::int64_t steps = 0;
  int k = 1;
  while (k < n) {
    if (++steps > max_steps) {
      throw OverflowError("LllReduce: no convergence (gram too ill-conditioned for long double)");
    }
    compute_row(k);
    // Size reduction; repeated because a reduction computed in floating
    // point may leave |mu| slightly above 1/2 when entries are large.
    for (int pass = 0; pass < 8; ++pass) {
      bool changed = false;
      for (int j = k - 1; j >= 0; --j) {
        if (std::fabs(mu(k, j)) <= 0.5L) continue;
        const long double qd = std::nearbyint(mu(k, j));
        if (std::fabs(qd) > 9.0e18L)
          throw OverflowError("LllReduce: size-reduction quotient overflows");
        const std::int64_t q = static_cast<std::int64_t>(qd);
        subtract(k, j, q);
        for (int l = 0; l < j; ++l) mu(k, l) -= qd * mu(j, l);
        mu(k, j) -= qd;
        changed = true;
      }
      if (!changed) break;
      compute_row(k);
      bool reduced = true;
      for (int j = 0; j < k; ++j) reduced = reduced && std::fabs(mu(k, j)) <= 0.51L;
      if (reduced) break;
    }
    // Lovasz condition |b*_k|^2 >= (delta - mu_{k,k-1}^2) |b*_{k-1}|^2.
    if (b(k) < (static_cast<long double>(delta) - mu(k, k - 1) * mu(k, k - 1)) * b(k - 1)) {
      swap(k);
      k = std::max(k - 1, 1);
      compute_row(k - 1);
    } else {
      ++k;
    }
  }
  return u;
}

namespace {

void CheckOptions(const ShortVectorOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InvalidArgumentError("ShortVectors: " + why);
}

// Shared body of the two ShortVectors overloads. exact_limit, when present,
// is the largest admissible scaled exact norm (c' G_int c); otherwise
// float_limit bounds the floating norm.
std::vector<IntVector> CollectShort(const Lattice& lattice, double enum_bound,
                                    const std::optional<mpz_class>& exact_limit, double float_limit,
                                    const ShortVectorOptions& options,
                                    const std::string& bound_text) {
  CheckOptions(options);
  const internal::ReducedBasis reduced = internal::Reduce(lattice.gram());
  std::optional<internal::ExactNorm> exact;
  if (lattice.exact_gram()) exact.emplace(*lattice.exact_gram());
  const Eigen::MatrixXd& g = lattice.gram();

  struct Entry {
    IntVector c;
    mpz_class scaled;
    double norm;
  };
  std::vector<Entry> entries;
  const std::int64_t per_hit = options.modulo_sign ? 1 : 2;
  std::int64_t count = 0;
  internal::FinckePohst(
      reduced.gram, enum_bound, /*modulo_sign=*/true, [&](const IntVector& x, double) {
        Entry e;
        e.c = internal::Transform(reduced.u, x);
        if (exact) {
          e.scaled = exact->Scaled(e.c);
          if (e.scaled > *exact_limit) return;
          e.norm = internal::NearestDouble(mpq_class(e.scaled, exact->denominator()));
        } else {
          const Eigen::VectorXd cd = e.c.cast<double>();
          e.norm = cd.dot(g * cd);
          if (e.norm > float_limit) return;
        }
        count += per_hit;
        if (count > options.max_vectors) {
          std::ostringstream os;
          os << "ShortVectors: lattice '" << lattice.name()
             << "' has more than max_vectors = " << options.max_vectors
             << " vectors of norm <= max_norm = " << bound_text;
          throw InvalidArgumentError(os.str());
        }
        internal::CanonicalizeSign(&e.c);
        entries.push_back(std::move(e));
      });

  std::sort(entries.begin(), entries.end(), [&](const Entry& a, const Entry& b) {
    if (exact) {
      if (a.scaled != b.scaled) return a.scaled < b.scaled;
    } else if (a.norm != b.norm) {
      return a.norm < b.norm;
    }
    return internal::LexLess(a.c, b.c);
  });
  std::vector<IntVector> out;
  out.reserve(entries.size() * per_hit);
  for (Entry& e : entries) {
    if (!options.modulo_sign) out.push_back(-e.c);
    out.push_back(std::move(e.c));
  }
  if (!options.modulo_sign) {
    // Keep the pairs adjacent but put the canonical sign first.
    for (std::size_t i = 0; i + 1 < out.size(); i += 2) std::swap(out[i], out[i + 1]);
  }
  return out;
}

}  // namespace

std::vector<IntVector> ShortVectors(const Lattice& lattice, double max_norm,
                                    const ShortVectorOptions& options) {
  if (!std::isfinite(max_norm) || max_norm < 0) {
    std::ostringstream os;
    os << "ShortVectors: max_norm must be finite and >= 0, got " << max_norm;
    throw InvalidArgumentError(os.str());
  }
  std::ostringstream bound_text;
  bound_text.precision(17);
  bound_text << max_norm;
  std::optional<mpz_class> exact_limit;
  if (lattice.exact_gram()) {
    // Half an ulp above max_norm: the exact norms admitted are those whose
    // nearest double is <= max_norm, so ShortVectors(L, (2.0 / 3)) admits
    // norm 2/3 although the double 2.0/3 is slightly below 2/3.
    const double up = std::nextafter(max_norm, std::numeric_limits<double>::infinity());
    const mpq_class threshold = (internal::ExactDouble(max_norm) + internal::ExactDouble(up)) / 2;
    const internal::ExactNorm norm(*lattice.exact_gram());
    const mpq_class scaled = threshold * norm.denominator();
    mpz_class limit;
    mpz_fdiv_q(limit.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
    exact_limit = limit;
  }
  const double float_limit = max_norm * (1.0 + internal::kFloatingNormTolerance);
  return CollectShort(lattice, max_norm, exact_limit, float_limit, options, bound_text.str());
}

std::vector<IntVector> ShortVectors(const Lattice& lattice, const Rational& max_norm,
                                    const ShortVectorOptions& options) {
  if (max_norm < Rational(0)) {
    throw InvalidArgumentError("ShortVectors: max_norm must be >= 0, got " + max_norm.ToString());
  }
  std::optional<mpz_class> exact_limit;
  if (lattice.exact_gram()) {
    const internal::ExactNorm norm(*lattice.exact_gram());
    const mpq_class scaled = internal::ToMpq(max_norm) * norm.denominator();
    mpz_class limit;
    mpz_fdiv_q(limit.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
    exact_limit = limit;
  }
  const double bound = max_norm.ToDouble();
  return CollectShort(lattice, bound, exact_limit, bound * (1.0 + internal::kFloatingNormTolerance),
                      options, max_norm.ToString());
}

ShortestVector FindShortestVector(const Lattice& lattice) {
  const internal::ReducedBasis reduced = internal::Reduce(lattice.gram());
  std::optional<internal::ExactNorm> exact;
  if (lattice.exact_gram()) exact.emplace(*lattice.exact_gram());
  const Eigen::MatrixXd& g = lattice.gram();
  // The shortest reduced basis vector bounds lambda_1^2 from above, so the
  // enumeration below it is never empty (that vector itself is found).
  const double bound = reduced.gram.diagonal().minCoeff();

  bool have = false;
  ShortestVector best;
  mpz_class best_scaled;
  internal::FinckePohst(reduced.gram, bound, /*modulo_sign=*/true, [&](const IntVector& x, double) {
    IntVector c = internal::Transform(reduced.u, x);
    internal::CanonicalizeSign(&c);
    if (exact) {
      const mpz_class s = exact->Scaled(c);
      if (have &&
          (s > best_scaled || (s == best_scaled && !internal::LexLess(c, best.coefficients)))) {
        return;
      }
      best_scaled = s;
    } else {
      const Eigen::VectorXd cd = c.cast<double>();
      const double norm = cd.dot(g * cd);
      if (have &&
          (norm > best.norm || (norm == best.norm && !internal::LexLess(c, best.coefficients)))) {
        return;
      }
      best.norm = norm;
    }
    best.coefficients = std::move(c);
    have = true;
  });
  if (!have) {
    // Cannot happen for a positive definite Gram matrix; an internal check.
    throw OverflowError("FindShortestVector: enumeration found no vector (numerical failure)");
  }
  if (exact) {
    mpq_class q(best_scaled, exact->denominator());
    q.canonicalize();
    best.exact_norm = internal::FromMpq(q);
    best.norm = internal::NearestDouble(q);
  }
  return best;
}

}  // namespace spherecover
