// Copyright 2026 The spherecover Authors.
// Closed-form nearest-point decoders for Z^n, D_n, D_n*, A_n, A_n* and E8,
// and MakeDecoder(), which wraps one of them (or the generic decoder) for a
// Lattice in its Cholesky frame.
//
// References:
//   [CS82] J. H. Conway and N. J. A. Sloane, "Fast quantizing and decoding
//          algorithms for lattice quantizers and codes", IEEE Trans. Inf.
//          Theory 28 (1982) 227-232; also SPLAG ch. 20 sec. 2-3.
//   [MCQ08] R. G. McKilliam, I. V. L. Clarkson and B. G. Quinn, "An
//          algorithm to compute the nearest point in the lattice A_n*", IEEE
//          Trans. Inf. Theory 54 (2008) 4378-4381.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "lattice/decoders_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"

namespace spherecover {
namespace internal {

void CheckQuery(const Eigen::VectorXd& x, int dim, const std::string& decoder) {
  if (x.size() != dim) {
    std::ostringstream os;
    os << "decoder '" << decoder << "': argument x has size " << x.size() << ", expected " << dim;
    throw InvalidArgumentError(os.str());
  }
  // The decoders round with RoundNearest (exact below 2^51); 2^46 leaves
  // room for the scalings they apply (sqrt 8 for Leech) and for the
  // integer coordinates of nearby lattice points.
  constexpr double kMaxMagnitude = 70368744177664.0;  // 2^46
  for (int i = 0; i < dim; ++i) {
    if (!std::isfinite(x[i]) || std::fabs(x[i]) >= kMaxMagnitude) {
      std::ostringstream os;
      os << "decoder '" << decoder << "': argument x[" << i << "] is " << x[i]
         << ", not a finite number of magnitude below 2^46";
      throw InvalidArgumentError(os.str());
    }
  }
}

}  // namespace internal

namespace {

using internal::DecoderBase;
using internal::RoundNearest;
using internal::ScratchArray;

void CheckDimension(const char* factory, int n, int min_n) {
  if (n < min_n) {
    std::ostringstream os;
    os << factory << ": argument n is " << n << ", must be >= " << min_n;
    throw InvalidArgumentError(os.str());
  }
}

// Nearest point of Z^n + shift*(1,...,1) to x, written to out (which may
// alias x); returns the squared distance.
inline double DecodeZnCoset(const double* x, double shift, int n, double* out) {
  double dist = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = x[i] - shift;
    const double r = RoundNearest(v);
    dist += (v - r) * (v - r);
    out[i] = r + shift;
  }
  return dist;
}

// Squared distance from x to Z^n + shift*(1,...,1), without writing it.
inline double DistanceZnCoset(const double* x, double shift, int n) {
  double dist = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = x[i] - shift;
    const double e = v - RoundNearest(v);
    dist += e * e;
  }
  return dist;
}

// Nearest point of D_n + shift*(1,...,1) to x ([CS82] sec. III, SPLAG ch. 20
// sec. 2, Algorithm 2): round every coordinate (f(x)); if the coordinate sum
// is odd, re-round the coordinate with the largest rounding error the other
// way (g(x)). Why this is exact: D_n = {z in Z^n : sum z even}; the nearest
// point of Z^n is f(x), and the cheapest change of parity moves one
// coordinate to its second-nearest integer, at extra cost
// (1 - |e_i|)^2 - e_i^2 = 1 - 2|e_i|, smallest for the largest |e_i|; moving
// more coordinates costs at least as much. out may alias x. Returns the
// squared distance.
inline double DecodeDnCoset(const double* x, double shift, int n, double* out) {
  ScratchArray<double> err(n);  // kept because out may alias x
  double dist = 0.0;
  std::int64_t parity = 0;
  for (int i = 0; i < n; ++i) {
    const double v = x[i] - shift;
    const double r = RoundNearest(v);
    const double e = v - r;
    err[i] = e;
    dist += e * e;
    parity ^= static_cast<std::int64_t>(r);
    out[i] = r;
  }
  if ((parity & 1) != 0) {
    // Argmax |e_i|, written with selects so that it compiles without
    // data-dependent branches (they mispredict on random input).
    int worst = 0;
    double worst_err = std::fabs(err[0]);
    for (int i = 1; i < n; ++i) {
      const double a = std::fabs(err[i]);
      const bool larger = a > worst_err;
      worst_err = larger ? a : worst_err;
      worst = larger ? i : worst;
    }
    out[worst] += err[worst] >= 0.0 ? 1.0 : -1.0;
    dist += 1.0 - 2.0 * worst_err;
  }
  if (shift != 0.0) {
    for (int i = 0; i < n; ++i) out[i] += shift;
  }
  return dist;
}

class ZnDecoder final : public DecoderBase {
 public:
  explicit ZnDecoder(int n) : n_(n) {}
  int dim() const override { return n_; }
  std::string name() const override { return "Zn"; }
  void ClosestUnchecked(const double* x, double* out) const override {
    DecodeZnCoset(x, 0.0, n_, out);
  }

 private:
  int n_;
};

class DnDecoder final : public DecoderBase {
 public:
  explicit DnDecoder(int n) : n_(n) {}
  int dim() const override { return n_; }
  std::string name() const override { return "Dn"; }
  void ClosestUnchecked(const double* x, double* out) const override {
    DecodeDnCoset(x, 0.0, n_, out);
  }

 private:
  int n_;
};

// D_n* = Z^n u (Z^n + h), h = (1/2,...,1/2): the nearer of the two coset
// decodes ([CS82] sec. IV: a lattice that is a union of cosets of a
// decodable lattice is decoded by decoding every coset and keeping the best).
class DnStarDecoder final : public DecoderBase {
 public:
  explicit DnStarDecoder(int n) : n_(n) {}
  int dim() const override { return n_; }
  std::string name() const override { return "Dn*"; }
  void ClosestUnchecked(const double* x, double* out) const override {
    const double d0 = DistanceZnCoset(x, 0.0, n_);
    const double d1 = DistanceZnCoset(x, 0.5, n_);
    DecodeZnCoset(x, d1 < d0 ? 0.5 : 0.0, n_, out);
  }

 private:
  int n_;
};

// E8 = D8 u (D8 + h) in the even coordinate system ([CS82] sec. IV, SPLAG
// ch. 20 sec. 3): decode both cosets, keep the nearer.
class E8Decoder final : public DecoderBase {
 public:
  int dim() const override { return 8; }
  std::string name() const override { return "E8"; }
  void ClosestUnchecked(const double* x, double* out) const override {
    double a[8];
    double b[8];
    const double d0 = DecodeDnCoset(x, 0.0, 8, a);
    const double d1 = DecodeDnCoset(x, 0.5, 8, b);
    const double* best = d1 < d0 ? b : a;
    for (int i = 0; i < 8; ++i) out[i] = best[i];
  }
};

// A_n = {z in Z^{n+1} : sum z = 0} ([CS82] sec. V, SPLAG ch. 20 sec. 2,
// Algorithm 3). The query is first projected onto the hyperplane sum x = 0
// (which does not change the nearest point, since A_n lies in it, and makes
// the deficiency below at most (n+1)/2 in magnitude). Round every coordinate
// to f(x) and let Delta = sum f(x). If Delta > 0, the Delta coordinates with
// the most negative rounding error x_i - f(x_i) are rounded down instead; if
// Delta < 0, the -Delta with the most positive error are rounded up. Exact
// because the problem min sum (x_i - z_i)^2 subject to sum z = 0 is separable
// and convex in each z_i, so the cheapest way to fix the sum moves |Delta|
// distinct coordinates by one step each, and each such move costs
// 1 - 2|e_i| (in the right direction), so the largest errors go first.
// A selection instead of the paper's sort: O(n |Delta|) for small |Delta|,
// std::nth_element (O(n)) otherwise.
class AnDecoder final : public DecoderBase {
 public:
  explicit AnDecoder(int n) : n_(n) {}
  int dim() const override { return n_ + 1; }
  std::string name() const override { return "An"; }
  void ClosestUnchecked(const double* x, double* out) const override {
    const int m = n_ + 1;
    double mean = 0.0;
    for (int i = 0; i < m; ++i) mean += x[i];
    mean /= m;
    ScratchArray<double> err(m);
    ScratchArray<int> index(m);
    std::int64_t deficiency = 0;
    for (int i = 0; i < m; ++i) {
      const double v = x[i] - mean;
      const double r = RoundNearest(v);
      err[i] = v - r;
      out[i] = r;
      index[i] = i;
      deficiency += static_cast<std::int64_t>(r);
    }
    if (deficiency == 0) return;
    // Rounding down coordinate i costs 1 + 2 e_i, rounding up 1 - 2 e_i:
    // with sign = +1 (Delta > 0, round down) pick the k smallest sign * e_i.
    const double sign = deficiency > 0 ? 1.0 : -1.0;
    const int k =
        static_cast<int>(std::min<std::int64_t>(deficiency > 0 ? deficiency : -deficiency, m));
    double* e = err.data();
    for (int i = 0; i < m; ++i) e[i] *= sign;
    if (k <= 8) {
      // Typical |Delta| is O(sqrt n): k passes of a minimum search beat a
      // selection. Chosen coordinates are retired with +infinity.
      for (int j = 0; j < k; ++j) {
        int arg = 0;
        for (int i = 1; i < m; ++i) {
          if (e[i] < e[arg]) arg = i;
        }
        out[arg] -= sign;
        e[arg] = std::numeric_limits<double>::infinity();
      }
    } else {
      int* first = index.data();
      std::nth_element(first, first + (k - 1), first + m,
                       [e](int a, int b) { return e[a] < e[b] || (e[a] == e[b] && a < b); });
      for (int j = 0; j < k; ++j) out[first[j]] -= sign;
    }
  }

 private:
  int n_;
};

// A_n* = P Z^{n+1}, P = I - 11'/(n+1) the projection onto sum x = 0
// (A_n* is the dual of A_n, SPLAG ch. 4 sec. 6.6). The nearest point to y is
// P k for the integer k minimizing F(k) = |P(y - k)|^2
//   = |y - k|^2 - (sum (y - k))^2 / m,   m = n + 1
// (y need not lie in the hyperplane: |Py - Pk| = |P(y - k)|). [MCQ08]
// Lemma 1 / Theorem 1: with z = floor(y) and alpha = y - z in [0, 1)^m, a
// minimizer is z + 1_S where S holds the i largest alpha, for some i in
// {0, ..., m-1} (i = m is i = 0 shifted by the all-ones vector, which P
// kills). With alpha_(1) >= alpha_(2) >= ... and A = sum alpha,
//   F_i = sum alpha^2 - 2 (alpha_(1) + ... + alpha_(i)) + i - (A - i)^2 / m,
//   F_i - F_{i-1} = 1 - 2 alpha_(i) + (2A - 2i + 1) / m.
// The linear-time variant (McKilliam, Clarkson and Quinn, "A linear-time
// nearest point algorithm for the lattice A_n*", ISITA 2008) avoids the
// sort: put alpha_j in bucket floor(m alpha_j). Inside a bucket consecutive
// alpha differ by less than 1/m, so the increments above strictly decrease
// there ((F_{i+1} - F_i) - (F_i - F_{i-1}) = 2 (alpha_(i) - alpha_(i+1)) - 2/m
// < 0): F is concave along each bucket's run of i and its minimum over the
// run is at one end, a bucket boundary. At a boundary F needs only the count
// and sum of alpha in the buckets above, so a scan over the m buckets finds
// the optimal i, and S is "every alpha in a bucket at or above the optimal
// boundary". O(n), no sort.
class AnStarDecoder final : public DecoderBase {
 public:
  explicit AnStarDecoder(int n) : n_(n) {}
  int dim() const override { return n_ + 1; }
  std::string name() const override { return "An*"; }
  void ClosestUnchecked(const double* x, double* out) const override {
    const int m = n_ + 1;
    ScratchArray<int> bucket_of(m);
    ScratchArray<int> count(m);
    ScratchArray<double> sum(m);
    for (int b = 0; b < m; ++b) {
      count[b] = 0;
      sum[b] = 0.0;
    }
    double sum_alpha = 0.0;
    double sum_alpha2 = 0.0;
    for (int i = 0; i < m; ++i) {
      // z = round(x - 1/2) is floor(x) except that an integer x may give
      // x - 1 (alpha = 1): branch-free, unlike a floor whose fix-up branch
      // mispredicts half the time. alpha = 1 is harmless: z + e_i with
      // alpha_i = 0 yields the same candidate set {z + 1_S} modulo the
      // all-ones vector, and bucket m-1 then spans exactly 1/m, which keeps
      // F concave (not strictly) along it.
      const double z = RoundNearest(x[i] - 0.5);
      const double a = x[i] - z;
      int b = static_cast<int>(a * m);
      if (b >= m) b = m - 1;  // alpha = 1, or a * m rounded up to m
      bucket_of[i] = b;
      ++count[b];
      sum[b] += a;
      out[i] = z;
      sum_alpha += a;
      sum_alpha2 += a * a;
    }
    const double inv_m = 1.0 / m;
    double best = sum_alpha2 - sum_alpha * sum_alpha * inv_m;  // i = 0
    int best_bucket = m;  // increment the coordinates in buckets >= this
    int i = 0;
    double top = 0.0;  // sum of the i largest alpha
    // Branch-free (selects): an empty bucket repeats the previous boundary's
    // F, which the strict < never prefers.
    for (int b = m - 1; b > 0; --b) {
      i += count[b];
      top += sum[b];
      const double s = sum_alpha - i;
      const double f = sum_alpha2 - 2.0 * top + i - s * s * inv_m;
      const bool better = f < best;
      best = better ? f : best;
      best_bucket = better ? b : best_bucket;
    }
    // (Bucket 0's far end is i = m, equivalent to i = 0.)
    double sum_k = 0.0;
    for (int j = 0; j < m; ++j) {
      out[j] += bucket_of[j] >= best_bucket ? 1.0 : 0.0;
      sum_k += out[j];
    }
    // P k = k - mean(k): the sum of k is an exact integer in a double.
    const double mean = sum_k * inv_m;
    for (int j = 0; j < m; ++j) out[j] -= mean;
  }

 private:
  int n_;
};

// A family decoder in natural coordinates seen from the Cholesky frame:
// x -> T x (natural), decode, -> F z (Cholesky frame), with T, F the linear
// maps Lattice::ToNatural and FromNatural as dense row-major matrices.
class NaturalFrameDecoder final : public DecoderBase {
 public:
  NaturalFrameDecoder(std::unique_ptr<ClosestPointDecoder> inner, int n, std::vector<double> to,
                      std::vector<double> from)
      : inner_(std::move(inner)),
        n_(n),
        m_(inner_->dim()),
        to_(std::move(to)),
        from_(std::move(from)) {}
  int dim() const override { return n_; }
  std::string name() const override { return inner_->name(); }
  void ClosestUnchecked(const double* x, double* out) const override {
    ScratchArray<double> y(m_);
    for (int i = 0; i < m_; ++i) {
      const double* row = &to_[static_cast<std::size_t>(i) * n_];
      double s = 0.0;
      for (int j = 0; j < n_; ++j) s += row[j] * x[j];
      y[i] = s;
    }
    inner_->ClosestUnchecked(y.data(), y.data());
    for (int i = 0; i < n_; ++i) {
      const double* row = &from_[static_cast<std::size_t>(i) * m_];
      double s = 0.0;
      for (int j = 0; j < m_; ++j) s += row[j] * y[j];
      out[i] = s;
    }
  }

 private:
  std::unique_ptr<ClosestPointDecoder> inner_;
  int n_;
  int m_;
  std::vector<double> to_;    // m x n
  std::vector<double> from_;  // n x m
};

// Far from the origin a decoder loses the low bits of x in its own
// arithmetic (the frame change to natural coordinates, a scaling by sqrt 8,
// the Babai point of the generic decoder): Leech near 5e13 returned points
// 0.15 covering radii beyond the covering radius. This wrapper first moves
// x near the origin by a lattice point q = B k, k = round(B^-1 x), in long
// double (64-bit mantissa: B k is then within ~n |x| 2^-64 of the true
// lattice point, far below the ulp of x), decodes the small residual
// x - q, and adds q back. Below kTranslateAbove the inner decoder is exact
// as it is and runs unchanged (the covers query relative coordinates).
class TranslatingDecoder final : public DecoderBase {
 public:
  TranslatingDecoder(std::unique_ptr<ClosestPointDecoder> inner, const Eigen::MatrixXd& basis)
      : inner_(std::move(inner)), n_(static_cast<int>(basis.cols())), basis_(basis) {}
  int dim() const override { return n_; }
  std::string name() const override { return inner_->name(); }
  void ClosestUnchecked(const double* x, double* out) const override {
    constexpr double kTranslateAbove = 1048576.0;  // 2^20
    double big = 0.0;
    for (int i = 0; i < n_; ++i) big = std::max(big, std::fabs(x[i]));
    if (big < kTranslateAbove) {
      inner_->ClosestUnchecked(x, out);
      return;
    }
    ScratchArray<long double> k(n_), q(n_);
    ScratchArray<double> r(n_);
    // basis_ is the upper-triangular Cholesky basis: back substitution.
    for (int i = n_ - 1; i >= 0; --i) {
      long double s = x[i];
      for (int j = i + 1; j < n_; ++j) s -= static_cast<long double>(basis_(i, j)) * k[j];
      k[i] = std::nearbyint(s / static_cast<long double>(basis_(i, i)));
    }
    for (int i = 0; i < n_; ++i) {
      long double s = 0.0L;
      for (int j = i; j < n_; ++j) s += static_cast<long double>(basis_(i, j)) * k[j];
      q[i] = s;
      r[i] = static_cast<double>(static_cast<long double>(x[i]) - s);
    }
    inner_->ClosestUnchecked(r.data(), r.data());
    for (int i = 0; i < n_; ++i)
      out[i] = static_cast<double>(q[i] + static_cast<long double>(r[i]));
  }

 private:
  std::unique_ptr<ClosestPointDecoder> inner_;
  int n_;
  Eigen::MatrixXd basis_;
};

// The family decoder for the lattice's natural embedding and the Gram
// determinant the family has at the decoder's scale; nullptr if the family
// has none or the dimensions do not fit.
std::unique_ptr<ClosestPointDecoder> FamilyDecoder(const Lattice& lattice, double* det) {
  const int n = lattice.dim();
  const int m = static_cast<int>(lattice.natural_basis().rows());
  switch (lattice.family()) {
    case LatticeFamily::kGeneric:
      return nullptr;
    case LatticeFamily::kZn:
      if (m != n) return nullptr;
      *det = 1.0;
      return MakeZnDecoder(n);
    case LatticeFamily::kDn:
      if (m != n || n < 2) return nullptr;
      *det = 4.0;
      return MakeDnDecoder(n);
    case LatticeFamily::kDnStar:
      if (m != n || n < 2) return nullptr;
      *det = 0.25;
      return MakeDnStarDecoder(n);
    case LatticeFamily::kAn:
      if (m != n + 1) return nullptr;
      *det = n + 1.0;
      return MakeAnDecoder(n);
    case LatticeFamily::kAnStar:
      if (m != n + 1) return nullptr;
      *det = 1.0 / (n + 1.0);
      return MakeAnStarDecoder(n);
    case LatticeFamily::kE8:
      if (m != 8 || n != 8) return nullptr;
      *det = 1.0;
      return MakeE8Decoder();
    case LatticeFamily::kLeech:
      if (m != 24 || n != 24) return nullptr;
      *det = 1.0;
      return MakeLeechDecoder();
  }
  return nullptr;
}

}  // namespace

std::unique_ptr<ClosestPointDecoder> MakeZnDecoder(int n) {
  CheckDimension("MakeZnDecoder", n, 1);
  return std::make_unique<ZnDecoder>(n);
}

std::unique_ptr<ClosestPointDecoder> MakeDnDecoder(int n) {
  CheckDimension("MakeDnDecoder", n, 2);
  return std::make_unique<DnDecoder>(n);
}

std::unique_ptr<ClosestPointDecoder> MakeDnStarDecoder(int n) {
  CheckDimension("MakeDnStarDecoder", n, 2);
  return std::make_unique<DnStarDecoder>(n);
}

std::unique_ptr<ClosestPointDecoder> MakeAnDecoder(int n) {
  CheckDimension("MakeAnDecoder", n, 1);
  return std::make_unique<AnDecoder>(n);
}

std::unique_ptr<ClosestPointDecoder> MakeAnStarDecoder(int n) {
  CheckDimension("MakeAnStarDecoder", n, 1);
  return std::make_unique<AnStarDecoder>(n);
}

std::unique_ptr<ClosestPointDecoder> MakeE8Decoder() { return std::make_unique<E8Decoder>(); }

namespace {

// True iff the natural basis generates exactly the lattice `decoder`
// decodes: every basis vector is a lattice point of it (decodes to itself)
// and the covolumes agree (a sublattice of equal determinant is the whole
// lattice).
bool DecoderFits(const Lattice& lattice, const ClosestPointDecoder& decoder, double family_det) {
  const Eigen::MatrixXd& basis = lattice.natural_basis();
  const double scale = std::max(1.0, basis.cwiseAbs().maxCoeff());
  if (!(std::fabs(lattice.det() - family_det) <= 1e-9 * family_det)) return false;
  for (int j = 0; j < basis.cols(); ++j) {
    const Eigen::VectorXd column = basis.col(j);
    if (!((decoder.Closest(column) - column).cwiseAbs().maxCoeff() <= 1e-9 * scale)) {
      return false;
    }
  }
  return true;
}

// A Leech lattice in Z^24 / sqrt 8 built from some Golay code in some
// coordinate order (SPLAG ch. 4 sec. 11 with another C24, e.g. the cyclic
// one): read the code off the basis -- c = x/2 mod 2 over the even vectors x
// of sqrt 8 Lambda, which the even basis vectors, the sums of two odd ones
// and twice an odd one generate -- and map it onto the MOG code by a
// coordinate permutation. nullptr if the basis is not of that form.
std::unique_ptr<ClosestPointDecoder> PermutedLeechDecoder(const Lattice& lattice) {
  const Eigen::MatrixXd scaled = lattice.natural_basis() * std::sqrt(8.0);
  std::vector<std::array<std::int64_t, 24>> columns(24);
  for (int j = 0; j < 24; ++j) {
    for (int i = 0; i < 24; ++i) {
      const double v = std::round(scaled(i, j));
      if (std::fabs(scaled(i, j) - v) > 1e-6 || std::fabs(v) > 1e9) return nullptr;
      columns[j][i] = static_cast<std::int64_t>(v);
    }
  }
  auto half_mod2 = [](const std::array<std::int64_t, 24>& x) -> std::int64_t {
    std::uint32_t w = 0;
    for (int i = 0; i < 24; ++i) {
      if ((x[i] & 1) != 0) return -1;
      w |= static_cast<std::uint32_t>((x[i] / 2) & 1) << i;
    }
    return w;
  };
  std::vector<std::uint32_t> generators;
  int first_odd = -1;
  for (int j = 0; j < 24; ++j) {
    const std::int64_t parity = columns[j][0] & 1;
    for (int i = 1; i < 24; ++i) {
      if ((columns[j][i] & 1) != parity) return nullptr;
    }
    std::array<std::int64_t, 24> even = columns[j];
    if (parity != 0) {
      if (first_odd < 0) {
        first_odd = j;
        for (std::int64_t& v : even) v *= 2;
      } else {
        for (int i = 0; i < 24; ++i) even[i] += columns[first_odd][i];
      }
    }
    const std::int64_t w = half_mod2(even);
    if (w < 0) return nullptr;
    generators.push_back(static_cast<std::uint32_t>(w));
  }
  // F2-span of the generators.
  std::vector<std::uint32_t> basis;
  for (std::uint32_t g : generators) {
    for (std::uint32_t b : basis) g = std::min(g, g ^ b);
    if (g != 0) {
      basis.push_back(g);
      std::sort(basis.rbegin(), basis.rend());
    }
  }
  if (basis.size() != 12) return nullptr;
  std::vector<std::uint32_t> code(1, 0);
  for (std::uint32_t b : basis) {
    const std::size_t size = code.size();
    for (std::size_t k = 0; k < size; ++k) code.push_back(code[k] ^ b);
  }
  std::vector<int> perm = internal::GolayIsomorphism(code);
  if (perm.empty()) return nullptr;
  return internal::MakePermutedLeechDecoder(std::move(perm));
}

}  // namespace

std::unique_ptr<ClosestPointDecoder> MakeDecoder(const Lattice& lattice) {
  double family_det = 0.0;
  std::unique_ptr<ClosestPointDecoder> inner = FamilyDecoder(lattice, &family_det);
  auto translated = [&lattice](std::unique_ptr<ClosestPointDecoder> d) {
    return std::make_unique<TranslatingDecoder>(std::move(d), lattice.basis());
  };
  if (inner == nullptr) return translated(MakeGenericDecoder(lattice));

  // The family decoder applies only if the natural basis generates exactly
  // the family's lattice at the decoder's scale. Anything else (another
  // scale, another coordinate system) falls back to the generic decoder
  // rather than giving wrong answers; a Leech lattice from another Golay
  // code gets the hexacode decoder through a coordinate permutation.
  if (!DecoderFits(lattice, *inner, family_det)) {
    inner = lattice.family() == LatticeFamily::kLeech ? PermutedLeechDecoder(lattice) : nullptr;
    if (inner == nullptr || !DecoderFits(lattice, *inner, family_det)) {
      return translated(MakeGenericDecoder(lattice));
    }
  }
  const Eigen::MatrixXd& basis = lattice.natural_basis();

  const int n = lattice.dim();
  const int m = static_cast<int>(basis.rows());
  std::vector<double> to(static_cast<std::size_t>(m) * n);
  std::vector<double> from(static_cast<std::size_t>(n) * m);
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd col = lattice.ToNatural(Eigen::VectorXd::Unit(n, j));
    for (int i = 0; i < m; ++i) to[static_cast<std::size_t>(i) * n + j] = col[i];
  }
  for (int j = 0; j < m; ++j) {
    const Eigen::VectorXd col = lattice.FromNatural(Eigen::VectorXd::Unit(m, j));
    for (int i = 0; i < n; ++i) from[static_cast<std::size_t>(i) * m + j] = col[i];
  }
  return translated(
      std::make_unique<NaturalFrameDecoder>(std::move(inner), n, std::move(to), std::move(from)));
}

}  // namespace spherecover
