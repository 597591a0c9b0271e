// Copyright 2026 The spherecover Authors.
// Voronoi-relevant vectors and the exact Voronoi cell.
//
// Relevant vectors (Voronoi 1908; Conway & Sloane, SPLAG ch. 21 sec. 1,
// Theorem 10): a nonzero v is relevant iff +-v are the only shortest vectors
// of its class v + 2L. The shortest vectors of all 2^n - 1 nonzero classes
// are found by one enumeration to a bound that grows until every class has
// been reached; the bound never has to exceed 4 rho^2 <= sum_i |b*_i|^2 (the
// minimum of the class v + 2L is 4 dist(v/2, L)^2, and the nearest-plane
// bound on rho of an LLL basis). Norms are compared exactly.
//
// The cell in coefficient space c (x = B c) is
//   { c : 2 c' G v <= v' G v  for all relevant +-v },
// an integer H-representation after scaling G to G_int = D G. Its vertices
// are enumerated exactly, and rho^2 = max over vertices of c' G c.
//
// Vertex enumeration has two exact backends. The default walks all
// lexicographically feasible bases (Avis & Fukuda 1992; the lexicographic
// ratio test of Dantzig, Orden & Wolfe 1955), breadth first: cddlib's double
// description needed 8 s for E8 and minutes for A7*, lrs 12 s for A8*,
// while this walk, which also uses the cell's central symmetry (rows come
// in pairs +-a with the same right-hand side), takes a few seconds for A8*.
// Its floating-point work is on integers that are exact in double and every
// decision with a tie is made in integer arithmetic; when entries are too
// large for that, cddlib (GMP) is used.
#include <gmpxx.h>

// cddlib selects its number type at compile time; the GMP build (libcddgmp)
// needs GMPRATIONAL before its header, and cdd.h needs setoper.h first (so
// clang-format must not sort them).
// clang-format off
#define GMPRATIONAL
#include <cddlib/setoper.h>
#include <cddlib/cdd.h>
#undef GMPRATIONAL
// clang-format on

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>

#include "lattice/enumeration_internal.h"
#include "lattice/voronoi_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/covering_radius.h"

namespace spherecover {

bool VoronoiOptions::IsValid(std::string* why) const {
  if (max_dim >= 1) return true;
  if (why) *why = "options.max_dim must be >= 1, got " + std::to_string(max_dim);
  return false;
}
namespace internal {

namespace {

// Largest dimension for VoronoiRelevantVectors (covering_radius.h): 2^21 - 1
// classes, the Coxeter lattices' largest dimension in the catalog; 15 is the
// largest run to the end (A15^8, 32767 classes, minutes).
constexpr int kMaxRelevantDim = 21;

}  // namespace

std::vector<CosetMinimum> CosetMinima(const Lattice& lattice, mpz_class* denominator) {
  const int n = lattice.dim();
  if (n > kMaxRelevantDim) {
    std::ostringstream os;
    os << "VoronoiRelevantVectors: lattice '" << lattice.name() << "' has dimension " << n
       << ", more than the supported " << kMaxRelevantDim;
    throw InvalidArgumentError(os.str());
  }
  const ExactNorm exact(ExactGramOf(lattice));
  *denominator = exact.denominator();
  const ReducedBasis reduced = Reduce(lattice.gram());
  const Eigen::LLT<Eigen::MatrixXd> llt(reduced.gram);
  const Eigen::MatrixXd r = llt.matrixU();
  // sum |b*_i|^2 >= 4 rho^2 >= every class minimum (see the file comment);
  // the factor absorbs rounding of the Cholesky factor.
  const double babai = r.diagonal().squaredNorm() * (1.0 + 1e-6);
  const std::size_t num_classes = std::size_t{1} << n;

  double bound = std::min(babai, reduced.gram.diagonal().maxCoeff());
  while (true) {
    std::vector<CosetMinimum> minima(num_classes);
    std::vector<char> seen(num_classes, 0);
    std::vector<double> approx_min(num_classes, 0.0);
    FinckePohst(reduced.gram, bound, /*modulo_sign=*/true,
                [&](const IntVector& x, double approx_norm) {
                  std::size_t mask = 0;
                  for (int i = 0; i < n; ++i) mask |= static_cast<std::size_t>(x[i] & 1) << i;
                  CosetMinimum& m = minima[mask];
                  // A floating pre-filter; ties and near-ties are decided exactly.
                  if (seen[mask] && approx_norm > approx_min[mask] * (1.0 + 1e-7)) return;
                  IntVector c = Transform(reduced.u, x);
                  CanonicalizeSign(&c);
                  mpz_class s = exact.Scaled(c);
                  if (!seen[mask] || s < m.scaled_norm) {
                    m.scaled_norm = std::move(s);
                    m.pairs.clear();
                    m.pairs.push_back(std::move(c));
                    seen[mask] = 1;
                    approx_min[mask] = approx_norm;
                  } else if (s == m.scaled_norm) {
                    m.pairs.push_back(std::move(c));
                  }
                });
    // Every vector of exact norm <= bound was enumerated (the floating bound
    // is widened), so a class whose minimum is <= bound is complete.
    const mpq_class limit_q = ExactDouble(bound) * exact.denominator();
    mpz_class limit;
    mpz_fdiv_q(limit.get_mpz_t(), limit_q.get_num_mpz_t(), limit_q.get_den_mpz_t());
    bool complete = true;
    for (std::size_t k = 1; k < num_classes && complete; ++k) {
      complete = seen[k] && minima[k].scaled_norm <= limit;
    }
    if (complete) {
      for (CosetMinimum& m : minima) std::sort(m.pairs.begin(), m.pairs.end(), LexLess);
      return minima;
    }
    if (bound >= babai) {
      // Contradicts the covering-radius bound: an internal invariant.
      throw OverflowError(
          "VoronoiRelevantVectors: a class of L/2L was not reached (numerical failure)");
    }
    bound = std::min(2.0 * bound, babai);
  }
}

namespace {

// cddlib keeps global constants and statistics counters; it is initialised
// once and its calls are serialised.
std::mutex& CddMutex() {
  static std::mutex mutex;
  return mutex;
}

void EnsureCddInitialised() {
  static std::once_flag once;
  std::call_once(once, [] { dd_set_global_constants(); });
}

struct MatrixDeleter {
  void operator()(dd_MatrixType* m) const { dd_FreeMatrix(m); }
};
struct PolyDeleter {
  void operator()(dd_PolyhedraType* p) const { dd_FreePolyhedra(p); }
};

}  // namespace

std::vector<std::vector<mpq_class>> PolytopeVertices(const std::vector<std::vector<mpz_class>>& a,
                                                     const std::vector<mpz_class>& b) {
  if (a.empty() || a.size() != b.size()) {
    throw std::invalid_argument("PolytopeVertices: a and b must be non-empty and of equal size");
  }
  const int n = static_cast<int>(a[0].size());
  const std::lock_guard<std::mutex> lock(CddMutex());
  EnsureCddInitialised();
  // cdd's H-representation row [b, -a] means b - a x >= 0.
  std::unique_ptr<dd_MatrixType, MatrixDeleter> h(
      dd_CreateMatrix(static_cast<dd_rowrange>(a.size()), static_cast<dd_colrange>(n + 1)));
  h->representation = dd_Inequality;
  h->numbtype = dd_Rational;
  for (std::size_t i = 0; i < a.size(); ++i) {
    mpq_set_z(h->matrix[i][0], b[i].get_mpz_t());
    for (int j = 0; j < n; ++j) {
      mpq_set_z(h->matrix[i][j + 1], a[i][j].get_mpz_t());
      mpq_neg(h->matrix[i][j + 1], h->matrix[i][j + 1]);
    }
  }
  dd_ErrorType error = dd_NoError;
  std::unique_ptr<dd_PolyhedraType, PolyDeleter> poly(dd_DDMatrix2Poly(h.get(), &error));
  if (error != dd_NoError || !poly) {
    throw std::runtime_error("PolytopeVertices: cddlib error code " + std::to_string(error));
  }
  std::unique_ptr<dd_MatrixType, MatrixDeleter> gen(dd_CopyGenerators(poly.get()));
  std::vector<std::vector<mpq_class>> vertices;
  vertices.reserve(static_cast<std::size_t>(gen->rowsize));
  for (dd_rowrange i = 0; i < gen->rowsize; ++i) {
    // A generator row [t, x]: t = 1 for a vertex (up to scaling), t = 0 for
    // a ray; a Voronoi cell is bounded, so a ray is an internal error.
    if (mpq_sgn(gen->matrix[i][0]) == 0) {
      throw std::runtime_error("PolytopeVertices: the polytope is unbounded");
    }
    if (set_member(i + 1, gen->linset)) {
      throw std::runtime_error("PolytopeVertices: the polytope has a lineality space");
    }
    mpq_class t(gen->matrix[i][0]);
    std::vector<mpq_class> v(n);
    for (int j = 0; j < n; ++j) v[j] = mpq_class(gen->matrix[i][j + 1]) / t;
    vertices.push_back(std::move(v));
  }
  return vertices;
}

namespace {

// Signals that a quantity left the range in which the pivoting fast path is
// exact; the caller falls back to cddlib.
struct FastPathOverflow {};

int BitLength(Wide v) {
  UWide m = v < 0 ? -static_cast<UWide>(v) : static_cast<UWide>(v);
  int bits = 0;
  while (m != 0) {
    ++bits;
    m >>= 1;
  }
  return bits;
}

// Sign of p1 * q1 - p2 * q2, exactly.
int CompareProducts(Wide p1, Wide q1, Wide p2, Wide q2) {
  if (BitLength(p1) + BitLength(q1) <= 125 && BitLength(p2) + BitLength(q2) <= 125) {
    const Wide l = p1 * q1;
    const Wide r = p2 * q2;
    return (l > r) - (l < r);
  }
  const mpz_class l = WideToMpz(p1) * WideToMpz(q1);
  const mpz_class r = WideToMpz(p2) * WideToMpz(q2);
  return cmp(l, r) > 0 ? 1 : (cmp(l, r) < 0 ? -1 : 0);
}

Wide CheckedMul(Wide x, Wide y) {
  Wide out = 0;
  if (__builtin_mul_overflow(x, y, &out)) throw FastPathOverflow{};
  return out;
}
Wide CheckedSub(Wide x, Wide y) {
  Wide out = 0;
  if (__builtin_sub_overflow(x, y, &out)) throw FastPathOverflow{};
  return out;
}

// Integers whose products and sums of up to n terms stay exact in double.
constexpr int kExactDoubleBits = 53;

// One vertex found by a ray from the interior point 0 and then inside ever
// smaller faces (n exact steps), with its basis.
std::vector<int> InitialBasis(const std::vector<std::vector<mpq_class>>& a,
                              const std::vector<mpq_class>& b) {
  const int m = static_cast<int>(a.size());
  const int n = static_cast<int>(a[0].size());
  std::vector<int> tight;
  std::vector<mpq_class> x(n, 0);
  for (int step = 0; step < n; ++step) {
    // A nonzero d orthogonal to the rows in `tight`: reduced row echelon
    // form, then the first free column set to 1.
    std::vector<std::vector<mpq_class>> r;
    for (int t : tight) r.push_back(a[t]);
    std::vector<int> pivot_col;
    int row = 0;
    for (int col = 0; col < n && row < static_cast<int>(r.size()); ++col) {
      int p = row;
      while (p < static_cast<int>(r.size()) && r[p][col] == 0) ++p;
      if (p == static_cast<int>(r.size())) continue;
      std::swap(r[p], r[row]);
      const mpq_class inv = 1 / r[row][col];
      for (int j = 0; j < n; ++j) r[row][j] *= inv;
      for (int i = 0; i < static_cast<int>(r.size()); ++i) {
        if (i == row || r[i][col] == 0) continue;
        const mpq_class f = r[i][col];
        for (int j = 0; j < n; ++j) r[i][j] -= f * r[row][j];
      }
      pivot_col.push_back(col);
      ++row;
    }
    int free_col = 0;
    while (std::find(pivot_col.begin(), pivot_col.end(), free_col) != pivot_col.end()) ++free_col;
    std::vector<mpq_class> d(n, 0);
    d[free_col] = 1;
    for (std::size_t k = 0; k < pivot_col.size(); ++k) d[pivot_col[k]] = -r[k][free_col];
    // Ray x + t d: the first constraint it meets. Bounded, so one exists.
    int hit = -1;
    mpq_class best_t;
    for (int j = 0; j < m; ++j) {
      mpq_class ad = 0, ax = 0;
      for (int i = 0; i < n; ++i) {
        ad += a[j][i] * d[i];
        ax += a[j][i] * x[i];
      }
      if (ad <= 0) continue;
      const mpq_class t = (b[j] - ax) / ad;
      if (hit < 0 || t < best_t) {
        hit = j;
        best_t = t;
      }
    }
    if (hit < 0) throw std::runtime_error("PolytopeVerticesByPivoting: the polytope is unbounded");
    for (int i = 0; i < n; ++i) x[i] += best_t * d[i];
    tight.push_back(hit);
  }
  return tight;
}

// Bases are sets of at most kMaxPivotDim row indices below 2^16.
constexpr int kMaxPivotDim = 16;
using BasisKey = std::array<std::uint16_t, kMaxPivotDim>;

struct BasisKeyHash {
  std::size_t operator()(const BasisKey& k) const {
    std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
    for (std::uint16_t v : k) {
      h ^= v;
      h *= 1099511628211ULL;
    }
    return static_cast<std::size_t>(h);
  }
};

std::int64_t Gcd64(std::int64_t x, std::int64_t y) {
  x = x < 0 ? -x : x;
  y = y < 0 ? -y : y;
  while (y != 0) {
    const std::int64_t t = x % y;
    x = y;
    y = t;
  }
  return x;
}

class BasisTraversal {
 public:
  using SmallMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPivotDim, kMaxPivotDim>;

  BasisTraversal(std::vector<std::vector<std::int64_t>> a, std::vector<std::int64_t> b)
      : m_(static_cast<int>(a.size())),
        n_(static_cast<int>(a[0].size())),
        a_(std::move(a)),
        b_(std::move(b)),
        a_double_(m_, n_),
        vertices_(1024, VertexHash{this}, VertexEqual{this}) {
    for (int j = 0; j < m_; ++j) {
      for (int i = 0; i < n_; ++i) {
        a_double_(j, i) = static_cast<double>(a_[j][i]);
        a_bits_ = std::max(a_bits_, BitLength(a_[j][i]));
      }
      b_bits_ = std::max(b_bits_, BitLength(b_[j]));
    }
    sigma_.resize(m_);
    sigma_double_.resize(m_);
    // Pair each row (a, b) with its partner (-a, b) where there is one (a
    // Voronoi cell is centrally symmetric): only one of a pair needs its
    // Lambda row, and only one of a pair can block a given edge.
    partner_.assign(m_, -1);
    rep_index_.assign(m_, -1);
    std::map<std::vector<std::int64_t>, int> row_of;
    for (int j = 0; j < m_; ++j) {
      std::vector<std::int64_t> key = a_[j];
      key.push_back(b_[j]);
      row_of.emplace(std::move(key), j);
    }
    for (int j = 0; j < m_; ++j) {
      if (rep_index_[j] >= 0) continue;
      std::vector<std::int64_t> key(n_ + 1);
      for (int i = 0; i < n_; ++i) key[i] = -a_[j][i];
      key[n_] = b_[j];
      const auto it = row_of.find(key);
      rep_index_[j] = static_cast<int>(reps_.size());
      if (it != row_of.end() && it->second != j && rep_index_[it->second] < 0) {
        partner_[j] = it->second;
        partner_[it->second] = j;
        rep_index_[it->second] = static_cast<int>(reps_.size());
      }
      reps_.push_back(j);
    }
    a_reps_.resize(static_cast<int>(reps_.size()), n_);
    for (std::size_t p = 0; p < reps_.size(); ++p)
      a_reps_.row(static_cast<int>(p)) = a_double_.row(reps_[p]);
    lambda_.resize(static_cast<int>(reps_.size()), n_);
  }

  // Breadth-first search over lexicographically feasible bases, starting
  // from `start` (which must be lex-feasible: see PolytopeVerticesByPivoting).
  IntegerPoints Run(const std::vector<int>& start) {
    AssignExponents(start);
    std::vector<int> sorted = start;
    std::sort(sorted.begin(), sorted.end());
    BasisKey key{};
    for (int i = 0; i < n_; ++i) key[i] = static_cast<std::uint16_t>(sorted[i]);
    // With the symmetric perturbation, B is lex-feasible iff its mirror B'
    // (every row replaced by its partner) is, with mirrored pivots and
    // vertex -x: only one of each pair {B, B'} is visited.
    key = Canonical(key);
    std::deque<BasisKey> queue = {key};
    seen_bases_.reserve(1 << 16);
    seen_bases_.insert(key);
    std::vector<int> basis(n_);
    while (!queue.empty()) {
      const BasisKey current = queue.front();
      queue.pop_front();
      for (int i = 0; i < n_; ++i) basis[i] = current[i];
      Visit(basis);
      for (int i = 0; i < n_; ++i) {
        // Pivot: position i leaves, next_row_[i] enters.
        BasisKey next{};
        int w = 0;
        bool placed = false;
        for (int k = 0; k < n_; ++k) {
          if (k == i) continue;
          if (!placed && next_row_[i] < basis[k]) {
            next[w++] = static_cast<std::uint16_t>(next_row_[i]);
            placed = true;
          }
          next[w++] = static_cast<std::uint16_t>(basis[k]);
        }
        if (!placed) next[w++] = static_cast<std::uint16_t>(next_row_[i]);
        next = Canonical(next);
        if (seen_bases_.insert(next).second) queue.push_back(next);
      }
    }
    IntegerPoints out;
    out.dim = n_;
    out.numerators = std::move(flat_);
    out.denominators = std::move(denominators_);
    return out;
  }

 private:
  struct VertexHash {
    const BasisTraversal* owner;
    std::size_t operator()(std::size_t index) const {
      const std::int64_t* p = owner->VertexData(index);
      std::uint64_t h = 1469598103934665603ULL;
      for (int i = 0; i <= owner->n_; ++i) {
        h ^= static_cast<std::uint64_t>(p[i]);
        h *= 1099511628211ULL;
      }
      return static_cast<std::size_t>(h);
    }
  };
  struct VertexEqual {
    const BasisTraversal* owner;
    bool operator()(std::size_t x, std::size_t y) const {
      return std::equal(owner->VertexData(x), owner->VertexData(x) + owner->n_ + 1,
                        owner->VertexData(y));
    }
  };
  // Vertex `index` as n numerators then the denominator; index ==
  // kPending is the candidate in pending_.
  static constexpr std::size_t kPending = static_cast<std::size_t>(-1);
  const std::int64_t* VertexData(std::size_t index) const {
    if (index == kPending) return pending_.data();
    return &store_[index * (n_ + 1)];
  }

  // det(A_B) > 0 and adj(A_B) = det A_B^-1 for the rows `basis`. First from
  // a floating LU, rounded and verified exactly (A_B adj == det I in integer
  // arithmetic determines adj uniquely); if that fails, by fraction-free
  // Gauss-Jordan elimination (Bareiss 1968), whose divisions are exact.
  void Adjugate(const std::vector<int>& basis) {
    const int n = n_;
    SmallMatrix ab(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) ab(r, c) = a_double_(basis[r], c);
    const Eigen::PartialPivLU<SmallMatrix> lu(ab);
    const double det_f = lu.determinant();
    if (std::fabs(det_f) < 0.5)
      throw std::runtime_error("PolytopeVerticesByPivoting: singular basis");
    if (std::fabs(det_f) < 1e15) {
      const std::int64_t det_signed = std::llround(det_f);
      const SmallMatrix inv = lu.inverse();
      adj_.resize(n, n);
      int bits = 0;
      bool ok = true;
      for (int r = 0; r < n && ok; ++r)
        for (int c = 0; c < n; ++c) {
          const double v = std::nearbyint(inv(r, c) * static_cast<double>(det_signed));
          if (!(std::fabs(v) < 1e15)) {
            ok = false;
            break;
          }
          adj_(r, c) = v;
          bits = std::max(bits, BitLength(static_cast<std::int64_t>(v)));
        }
      if (ok && a_bits_ + bits + BitLength(static_cast<std::int64_t>(n)) <= 62) {
        // Exact check of A_B adj = det I in int64 (no overflow by the bound).
        for (int r = 0; r < n && ok; ++r)
          for (int c = 0; c < n && ok; ++c) {
            std::int64_t s = 0;
            for (int k = 0; k < n; ++k)
              s += a_[basis[r]][k] * static_cast<std::int64_t>(adj_(k, c));
            ok = s == (r == c ? det_signed : 0);
          }
        if (ok) {
          det_ = det_signed < 0 ? -det_signed : det_signed;
          if (det_signed < 0) adj_ = -adj_;
          adj_bits_ = bits;
          return;
        }
      }
    }
    BareissAdjugate(basis);
  }

  void BareissAdjugate(const std::vector<int>& basis) {
    const int n = n_;
    std::vector<Wide> w(static_cast<std::size_t>(n) * 2 * n, 0);
    auto at = [&](int r, int c) -> Wide& { return w[static_cast<std::size_t>(r) * 2 * n + c]; };
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) at(r, c) = a_[basis[r]][c];
      at(r, n + r) = 1;
    }
    Wide prev = 1;
    for (int k = 0; k < n; ++k) {
      int p = k;
      while (p < n && at(p, k) == 0) ++p;
      if (p == n) throw std::runtime_error("PolytopeVerticesByPivoting: singular basis");
      if (p != k) {
        for (int c = 0; c < 2 * n; ++c) std::swap(at(p, c), at(k, c));
      }
      for (int r = 0; r < n; ++r) {
        if (r == k) continue;
        for (int c = 0; c < 2 * n; ++c) {
          if (c == k) continue;
          const Wide num =
              CheckedSub(CheckedMul(at(k, k), at(r, c)), CheckedMul(at(r, k), at(k, c)));
          if (num % prev != 0)
            throw std::runtime_error("PolytopeVerticesByPivoting: inexact Bareiss step");
          at(r, c) = num / prev;
        }
        at(r, k) = 0;
      }
      prev = at(k, k);
    }
    // Each earlier pivot row's diagonal entry is carried along to the next
    // pivot, so the left block is now prev * I and the right block is
    // prev * A_B^-1, with prev = +-det A_B (the sign records row swaps).
    if (BitLength(prev) > kExactDoubleBits) throw FastPathOverflow{};
    det_ = static_cast<std::int64_t>(prev < 0 ? -prev : prev);
    adj_.resize(n, n);
    adj_bits_ = 0;
    for (int r = 0; r < n; ++r) {
      if (at(r, r) != prev)
        throw std::runtime_error("PolytopeVerticesByPivoting: Bareiss invariant");
      for (int c = 0; c < n; ++c) {
        const Wide v = prev < 0 ? -at(r, n + c) : at(r, n + c);
        if (BitLength(v) > kExactDoubleBits) throw FastPathOverflow{};
        adj_(r, c) = static_cast<double>(v);
        adj_bits_ = std::max(adj_bits_, BitLength(v));
      }
    }
  }

  // Records the basis's vertex and sets next_row_[i], the row entering when
  // position i leaves (lexicographic ratio test).
  void Visit(const std::vector<int>& basis) {
    const int n = n_;
    Adjugate(basis);
    // Lambda = A adj must be exact in double: each product and partial sum
    // below 2^53.
    if (a_bits_ + adj_bits_ + BitLength(static_cast<std::int64_t>(n)) > kExactDoubleBits) {
      throw FastPathOverflow{};
    }
    // Vertex x = z / det with z = adj b_B.
    Wide z[kMaxPivotDim];
    int z_bits = 0;
    for (int r = 0; r < n; ++r) {
      Wide s = 0;
      for (int c = 0; c < n; ++c)
        s += static_cast<Wide>(static_cast<std::int64_t>(adj_(r, c))) * b_[basis[c]];
      z[r] = s;
      z_bits = std::max(z_bits, BitLength(s));
    }
    if (z_bits > 62) throw FastPathOverflow{};
    RecordVertex(z);
    if (symmetric_) {
      // The mirror basis (not visited) has the vertex -x.
      Wide minus_z[kMaxPivotDim];
      for (int r = 0; r < n; ++r) minus_z[r] = -z[r];
      RecordVertex(minus_z);
    }
    // Exact slacks sigma_j = b_j det - a_j . z (= det * slack); >= 0 for a
    // feasible basis, which every basis reached is. For a row pair
    // (a, b), (-a, b) the partner's slack is 2 b det - sigma.
    const bool narrow = a_bits_ + z_bits + BitLength(static_cast<std::int64_t>(n)) <= 61 &&
                        b_bits_ + BitLength(det_) <= 60;
    if (!narrow && (a_bits_ + z_bits + 4 > 124 || b_bits_ + BitLength(det_) > 123)) {
      throw FastPathOverflow{};
    }
    std::int64_t z64[kMaxPivotDim];
    for (int r = 0; r < n; ++r) z64[r] = static_cast<std::int64_t>(z[r]);
    for (std::size_t p = 0; p < reps_.size(); ++p) {
      const int j = reps_[p];
      Wide s;
      if (narrow) {
        std::int64_t t = b_[j] * det_;
        const std::int64_t* row = a_[j].data();
        for (int i = 0; i < n; ++i) t -= row[i] * z64[i];
        s = t;
      } else {
        s = static_cast<Wide>(b_[j]) * det_;
        for (int i = 0; i < n; ++i) s -= static_cast<Wide>(a_[j][i]) * z[i];
      }
      sigma_[j] = s;
      const int k = partner_[j];
      if (k >= 0) sigma_[k] = 2 * static_cast<Wide>(b_[j]) * det_ - s;
    }
    for (int j = 0; j < m_; ++j) {
      if (sigma_[j] < 0)
        throw std::runtime_error("PolytopeVerticesByPivoting: infeasible basis reached");
      // (int128 -> double is a slow library call; most slacks fit 64 bits.)
      sigma_double_[j] = narrow ? static_cast<double>(static_cast<std::int64_t>(sigma_[j]))
                                : static_cast<double>(sigma_[j]);
    }
    // Lambda = A adj for the representative rows (the partners' rows are
    // the negatives); exact in double (see above).
    lambda_.noalias() = a_reps_ * adj_;
    // The ratio test. sigma may be rounded to double (relative error
    // 2^-53); the relative slack 1e-12 keeps every exact minimiser among the
    // candidates, and ties are then decided exactly by LexLess.
    constexpr double kSlack = 1e-12;
    next_row_.assign(n, -1);
    const int num_reps = static_cast<int>(reps_.size());
    std::vector<int>& cand = candidates_;
    std::vector<double>& ratio = candidate_ratio_;
    for (int i = 0; i < n; ++i) {
      // Leaving row basis[i]: direction -adj e_i, along which row j's slack
      // falls at rate L_j = -Lambda(j, i) (blocking iff L_j > 0); of a pair
      // at most one row blocks.
      double r_min = std::numeric_limits<double>::infinity();
      cand.clear();
      ratio.clear();
      const double* col = lambda_.col(i).data();
      for (int p = 0; p < num_reps; ++p) {
        const double lam = col[p];
        int j;
        double l;
        if (lam < 0) {
          j = reps_[p];
          l = -lam;
        } else if (lam > 0 && partner_[reps_[p]] >= 0) {
          j = partner_[reps_[p]];
          l = lam;
        } else {
          continue;
        }
        const double sj = sigma_double_[j];
        if (sj > r_min * (1.0 + kSlack) * l) continue;
        const double r = sj / l;
        if (r > r_min * (1.0 + kSlack)) continue;
        if (r < r_min) {
          // Drop the candidates the new minimum rules out.
          const double cut = r * (1.0 + kSlack);
          std::size_t keep = 0;
          for (std::size_t k = 0; k < cand.size(); ++k) {
            if (ratio[k] <= cut) {
              cand[keep] = cand[k];
              ratio[keep] = ratio[k];
              ++keep;
            }
          }
          cand.resize(keep);
          ratio.resize(keep);
          r_min = r;
        }
        cand.push_back(j);
        ratio.push_back(r);
      }
      if (cand.empty()) throw std::runtime_error("PolytopeVerticesByPivoting: unbounded edge");
      int best = cand[0];
      for (std::size_t k = 1; k < cand.size(); ++k) {
        if (LexLess(cand[k], best, i, basis)) best = cand[k];
      }
      next_row_[i] = best;
    }
  }

  // Lambda(j, q) = a_j . adj e_q, exactly (an integer below 2^53).
  double Lambda(int j, int q) const {
    const int p = rep_index_[j];
    return reps_[p] == j ? lambda_(p, q) : -lambda_(p, q);
  }

  Wide L(int j, int i) const { return -static_cast<Wide>(static_cast<std::int64_t>(Lambda(j, i))); }

  // The perturbation b_j + eps^e(j). Without pairing e(j) = j (the rows
  // arrive with the start basis last). With pairing both rows of a pair share
  // an exponent, which keeps the perturbed polytope centrally symmetric; it
  // is still generic, since the two rows of a pair are never tight together
  // (a x = b = -a x would force b = 0), so the rows tight at any point carry
  // distinct exponents. The start basis's pairs get the largest exponents:
  // a row tight at the start vertex but outside the basis then has its own
  // eps^e(j) as the leading term, so the start basis is lex-feasible.
  void AssignExponents(const std::vector<int>& start) {
    exponent_.assign(m_, -1);
    symmetric_ = std::all_of(partner_.begin(), partner_.end(), [](int k) { return k >= 0; });
    if (!symmetric_) {
      for (int j = 0; j < m_; ++j) exponent_[j] = j;
      return;
    }
    std::vector<char> in_start(reps_.size(), 0);
    for (int t : start) in_start[rep_index_[t]] = 1;
    int next = 0;
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t p = 0; p < reps_.size(); ++p) {
        if (in_start[p] != pass) continue;
        exponent_[reps_[p]] = next;
        exponent_[partner_[reps_[p]]] = next;
        ++next;
      }
    }
  }

  BasisKey Canonical(const BasisKey& key) const {
    if (!symmetric_) return key;
    BasisKey mirror{};
    for (int i = 0; i < n_; ++i) mirror[i] = static_cast<std::uint16_t>(partner_[key[i]]);
    std::sort(mirror.begin(), mirror.begin() + n_);
    return std::lexicographical_compare(mirror.begin(), mirror.begin() + n_, key.begin(),
                                        key.begin() + n_)
               ? mirror
               : key;
  }

  // Is the (perturbed) step length of row j smaller than that of row k, for
  // the direction leaving position i? t_j(eps) = S_j(eps) / L_j with
  // S_j(eps) = sigma_j / det + eps^e(j) - sum_q lambda_{j,q} eps^e(basis[q])
  // (lambda = Lambda / det): the lexicographic ratio test of Dantzig, Orden
  // and Wolfe (1955), as in lrs. Rows j, k are outside the basis.
  bool LexLess(int j, int k, int i, const std::vector<int>& basis) const {
    const Wide lj = L(j, i);
    const Wide lk = L(k, i);
    const int c = CompareProducts(sigma_[j], lk, sigma_[k], lj);
    if (c != 0) return c < 0;
    // Exact tie: compare det * (eps-coefficient) / L in increasing exponent
    // order; the coefficient at exponent e is det [e == e(row)] minus
    // Lambda(row, q) for the basis position q with e(basis[q]) == e (at most
    // one: a basis never holds both rows of a pair).
    std::array<std::pair<int, int>, kMaxPivotDim + 2> order{};
    int count = 0;
    for (int q = 0; q < n_; ++q) order[count++] = {exponent_[basis[q]], q};
    order[count++] = {exponent_[j], -1};
    order[count++] = {exponent_[k], -1};
    std::sort(order.begin(), order.begin() + count);
    auto coefficient = [&](int row, int e) -> Wide {
      Wide v = exponent_[row] == e ? static_cast<Wide>(det_) : 0;
      for (int t = 0; t < count; ++t) {
        if (order[t].first == e && order[t].second >= 0) {
          v -= static_cast<Wide>(static_cast<std::int64_t>(Lambda(row, order[t].second)));
        }
      }
      return v;
    };
    for (int t = 0; t < count; ++t) {
      if (t > 0 && order[t].first == order[t - 1].first) continue;
      const int e = order[t].first;
      const int d = CompareProducts(coefficient(j, e), lk, coefficient(k, e), lj);
      if (d != 0) return d < 0;
    }
    throw std::runtime_error("PolytopeVerticesByPivoting: lexicographic tie (duplicate rows?)");
  }

  void RecordVertex(const Wide* z) {
    std::int64_t g = det_;
    for (int i = 0; i < n_; ++i) g = Gcd64(g, static_cast<std::int64_t>(z[i]));
    pending_.resize(n_ + 1);
    for (int i = 0; i < n_; ++i) pending_[i] = static_cast<std::int64_t>(z[i]) / g;
    pending_[n_] = det_ / g;
    if (vertices_.count(kPending) != 0) return;
    const std::size_t index = denominators_.size();
    store_.insert(store_.end(), pending_.begin(), pending_.end());
    flat_.insert(flat_.end(), pending_.begin(), pending_.begin() + n_);
    denominators_.push_back(pending_[n_]);
    vertices_.insert(index);
  }

  int m_;
  int n_;
  std::vector<std::vector<std::int64_t>> a_;
  std::vector<std::int64_t> b_;
  Eigen::MatrixXd a_double_;
  int a_bits_ = 0;
  int b_bits_ = 0;
  // Per-basis scratch.
  std::int64_t det_ = 0;
  SmallMatrix adj_;
  int adj_bits_ = 0;
  std::vector<Wide> sigma_;
  std::vector<double> sigma_double_;
  Eigen::MatrixXd lambda_;
  std::vector<int> next_row_;
  std::vector<int> exponent_;   // e(j) of the perturbation
  bool symmetric_ = false;      // every row has a partner
  std::vector<int> reps_;       // one row of each pair
  std::vector<int> partner_;    // the row (-a_j, b_j), or -1
  std::vector<int> rep_index_;  // position in reps_ of row j or its partner
  Eigen::MatrixXd a_reps_;
  std::vector<int> candidates_;
  std::vector<double> candidate_ratio_;
  std::unordered_set<BasisKey, BasisKeyHash> seen_bases_;
  // Distinct vertices: store_ holds n numerators and the denominator each.
  std::vector<std::int64_t> pending_;
  std::vector<std::int64_t> store_;
  std::unordered_set<std::size_t, VertexHash, VertexEqual> vertices_;
  std::vector<std::int64_t> flat_;
  std::vector<std::int64_t> denominators_;
};

}  // namespace

std::optional<IntegerPoints> PolytopeVerticesByPivoting(
    const std::vector<std::vector<mpz_class>>& a, const std::vector<mpz_class>& b) {
  if (a.empty() || a.size() != b.size() || a.size() > 65535) {
    throw std::invalid_argument("PolytopeVerticesByPivoting: need 1..65535 rows in a and b");
  }
  const int m = static_cast<int>(a.size());
  const int n = static_cast<int>(a[0].size());
  if (n < 1 || n > kMaxPivotDim) return std::nullopt;
  for (int j = 0; j < m; ++j) {
    if (sgn(b[j]) <= 0) throw std::invalid_argument("PolytopeVerticesByPivoting: need b > 0");
  }
  // Exact data for the start, then the rows reordered so that the start
  // basis comes last: with perturbation b_j + eps^j, a row outside the basis
  // that is tight at the start vertex then has its own eps^j as the leading
  // term, so the start basis is lexicographically feasible.
  std::vector<std::vector<mpq_class>> aq(m, std::vector<mpq_class>(n));
  std::vector<mpq_class> bq(m);
  for (int j = 0; j < m; ++j) {
    bq[j] = b[j];
    for (int i = 0; i < n; ++i) aq[j][i] = a[j][i];
  }
  const std::vector<int> start = InitialBasis(aq, bq);
  std::vector<int> order;
  std::vector<char> in_start(m, 0);
  for (int t : start) in_start[t] = 1;
  for (int j = 0; j < m; ++j) {
    if (!in_start[j]) order.push_back(j);
  }
  for (int t : start) order.push_back(t);
  std::vector<std::vector<std::int64_t>> ai(m, std::vector<std::int64_t>(n));
  std::vector<std::int64_t> bi(m);
  for (int j = 0; j < m; ++j) {
    const int src = order[j];
    if (!b[src].fits_slong_p()) return std::nullopt;
    bi[j] = b[src].get_si();
    for (int i = 0; i < n; ++i) {
      if (!a[src][i].fits_slong_p()) return std::nullopt;
      ai[j][i] = a[src][i].get_si();
      if (BitLength(ai[j][i]) > 40) return std::nullopt;
    }
  }
  std::vector<int> start_positions;
  for (int k = 0; k < n; ++k) start_positions.push_back(m - n + k);
  try {
    BasisTraversal traversal(std::move(ai), std::move(bi));
    return traversal.Run(start_positions);
  } catch (const FastPathOverflow&) {
    return std::nullopt;
  }
}
}  // namespace internal

std::vector<IntVector> VoronoiRelevantVectors(const Lattice& lattice) {
  mpz_class denominator;
  std::vector<internal::CosetMinimum> minima = internal::CosetMinima(lattice, &denominator);
  std::vector<std::pair<mpz_class, IntVector>> relevant;
  for (std::size_t k = 1; k < minima.size(); ++k) {
    if (minima[k].pairs.size() == 1)
      relevant.emplace_back(minima[k].scaled_norm, minima[k].pairs[0]);
  }
  std::sort(relevant.begin(), relevant.end(), [](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first < y.first;
    return internal::LexLess(x.second, y.second);
  });
  std::vector<IntVector> out;
  out.reserve(relevant.size());
  for (auto& r : relevant) out.push_back(std::move(r.second));
  return out;
}

CoveringRadius CoveringRadiusFromCell(const VoronoiCellSummary& cell) {
  CoveringRadius rho;
  rho.squared = cell.covering_radius_squared;
  rho.squared_exact = cell.covering_radius_squared_exact;
  rho.deep_hole = cell.deep_hole;
  rho.certificate = RadiusCertificate::kComputed;
  std::ostringstream os;
  os << "computed: " << cell.method << " (" << cell.num_relevant_vectors
     << " relevant vector pairs, " << cell.num_vertices << " vertices)";
  rho.source = os.str();
  return rho;
}

namespace {

// The rows 2 c' G_int v <= v' G_int v for +-v of the relevant vectors: the
// Voronoi cell in coefficient space, scaled to integers.
void VoronoiRows(const internal::ExactNorm& exact, const std::vector<IntVector>& relevant,
                 std::vector<std::vector<mpz_class>>* a, std::vector<mpz_class>* b) {
  const int n = exact.dim();
  for (const IntVector& v : relevant) {
    std::vector<mpz_class> row(n);
    for (int i = 0; i < n; ++i) {
      mpz_class s = 0;
      for (int j = 0; j < n; ++j) s += exact.IntEntry(i, j) * mpz_class(static_cast<long>(v[j]));
      row[i] = 2 * s;
    }
    const mpz_class norm = exact.Scaled(v);
    std::vector<mpz_class> neg(n);
    for (int i = 0; i < n; ++i) neg[i] = -row[i];
    a->push_back(std::move(row));
    b->push_back(norm);
    a->push_back(std::move(neg));
    b->push_back(norm);
  }
}

// The vertex of largest norm c' G c of the polytope {y : a y <= b}, with
// c = y + shift / shift_denominator (the polytope of c translated so that the
// origin is interior, which the pivoting needs), exactly.
VoronoiCellSummary LargestVertex(const Lattice& lattice,
                                 const std::vector<std::vector<mpz_class>>& a,
                                 const std::vector<mpz_class>& b, const IntVector& shift,
                                 std::int64_t shift_denominator, const VoronoiOptions& options,
                                 std::int64_t num_relevant) {
  const int n = lattice.dim();
  const std::vector<std::vector<mpq_class>> gram = internal::ExactGramOf(lattice);
  const internal::ExactNorm exact(gram);
  // The pivoting indexes its rows in 16 bits; beyond, cddlib alone.
  std::optional<internal::IntegerPoints> pivoted;
  if (a.size() <= 65535) pivoted = internal::PolytopeVerticesByPivoting(a, b);
  const bool used_cdd = !pivoted.has_value();
  if (used_cdd && !options.allow_cddlib) {
    throw OverflowError(
        "ComputeVoronoiCell: the entries of lattice '" + lattice.name() +
        "' are too large for the exact pivoting, and options.allow_cddlib is false");
  }
  std::vector<std::vector<mpq_class>> cdd_vertices;
  if (used_cdd) cdd_vertices = internal::PolytopeVertices(a, b);
  const std::size_t num_vertices = used_cdd ? cdd_vertices.size() : pivoted->size();
  const mpq_class shift_scale(1, shift_denominator);

  // Vertex k as doubles, and its exact norm c' G c.
  auto approx_vertex = [&](std::size_t k) {
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) {
      c[i] = (used_cdd ? internal::NearestDouble(cdd_vertices[k][i])
                       : static_cast<double>(pivoted->numerators[k * n + i]) /
                             static_cast<double>(pivoted->denominators[k])) +
             static_cast<double>(shift[i]) / static_cast<double>(shift_denominator);
    }
    return c;
  };
  auto exact_norm = [&](std::size_t k) {
    if (used_cdd) {
      std::vector<mpq_class> c(n);
      for (int i = 0; i < n; ++i)
        c[i] = cdd_vertices[k][i] + shift_scale * static_cast<long>(shift[i]);
      mpq_class norm = 0;
      for (int i = 0; i < n; ++i) {
        mpq_class row = 0;
        for (int j = 0; j < n; ++j) row += gram[i][j] * c[j];
        norm += c[i] * row;
      }
      return norm;
    }
    // c = (K num + den shift) / (K den), K = shift_denominator.
    const IntVector num = Eigen::Map<const IntVector>(&pivoted->numerators[k * n], n);
    const std::int64_t den = pivoted->denominators[k];
    const IntVector z = shift_denominator * num + den * shift;
    const mpz_class d(static_cast<long>(den * shift_denominator));
    mpq_class norm(exact.Scaled(z), d * d * exact.denominator());
    norm.canonicalize();
    return norm;
  };

  // Floating norms locate the candidates for the maximum; the maximum and
  // its multiplicity are then decided exactly among them.
  const Eigen::MatrixXd& g = lattice.gram();
  std::vector<double> approx(num_vertices);
  double approx_max = 0.0;
  for (std::size_t k = 0; k < num_vertices; ++k) {
    const Eigen::VectorXd c = approx_vertex(k);
    approx[k] = c.dot(g * c);
    approx_max = std::max(approx_max, approx[k]);
  }
  mpq_class best = -1;
  std::size_t best_index = 0;
  std::int64_t best_count = 0;
  for (std::size_t k = 0; k < num_vertices; ++k) {
    if (approx[k] < approx_max * (1.0 - 1e-7)) continue;
    const mpq_class norm = exact_norm(k);
    if (norm > best) {
      best = norm;
      best_index = k;
      best_count = 1;
    } else if (norm == best) {
      ++best_count;
    }
  }

  VoronoiCellSummary summary;
  summary.dim = n;
  summary.num_relevant_vectors = num_relevant;
  summary.num_vertices = static_cast<std::int64_t>(num_vertices);
  summary.covering_radius_squared = internal::NearestDouble(best);
  summary.num_deep_hole_vertices = best_count;
  summary.deep_hole = lattice.basis() * approx_vertex(best_index);
  summary.method =
      used_cdd ? "Voronoi-relevant vectors (exact minima of the classes of L/2L) + cddlib exact "
                 "(GMP) double-description vertex enumeration"
               : "Voronoi-relevant vectors (exact minima of the classes of L/2L) + exact "
                 "lexicographic pivoting over all feasible bases (cddlib fallback not needed)";
  if (lattice.exact_gram()) {
    try {
      summary.covering_radius_squared_exact = internal::FromMpq(best);
    } catch (const OverflowError&) {
      summary.method +=
          "; exact covering radius " + best.get_str() + " does not fit a 64-bit Rational";
    }
  } else {
    summary.method += "; floating Gram matrix taken as the exact rationals of its double entries";
  }
  return summary;
}

// num / den in lowest terms (mpq_class's two-argument constructor leaves it
// uncanonical, and comparisons need canonical values).
mpq_class Fraction(const mpz_class& num, const mpz_class& den) {
  mpq_class f(num, den);
  f.canonicalize();
  return f;
}

void CheckDimension(const char* what, const Lattice& lattice, const VoronoiOptions& options) {
  if (std::string why; !options.IsValid(&why))
    throw InvalidArgumentError(std::string(what) + ": " + why);
  if (lattice.dim() > options.max_dim) {
    std::ostringstream os;
    os << what << ": lattice '" << lattice.name() << "' has dimension " << lattice.dim()
       << ", more than options.max_dim = " << options.max_dim;
    throw InvalidArgumentError(os.str());
  }
}

}  // namespace

VoronoiCellSummary ComputeVoronoiCell(const Lattice& lattice, const VoronoiOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckDimension("ComputeVoronoiCell", lattice, options);
  const int n = lattice.dim();
  const internal::ExactNorm exact(internal::ExactGramOf(lattice));
  const std::vector<IntVector> relevant = VoronoiRelevantVectors(lattice);
  std::vector<std::vector<mpz_class>> a;
  std::vector<mpz_class> b;
  VoronoiRows(exact, relevant, &a, &b);
  VoronoiCellSummary summary = LargestVertex(lattice, a, b, IntVector::Zero(n), 1, options,
                                             static_cast<std::int64_t>(relevant.size()));
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

VoronoiCellSummary ComputeVoronoiCellInWeylChamber(const Lattice& lattice,
                                                   const VoronoiOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckDimension("ComputeVoronoiCellInWeylChamber", lattice, options);
  const int n = lattice.dim();
  const Eigen::MatrixXd& m_double = lattice.natural_basis();
  if (m_double.rows() != n + 1 || m_double.cols() != n || !lattice.exact_gram()) {
    throw InvalidArgumentError("ComputeVoronoiCellInWeylChamber: lattice '" + lattice.name() +
                               "' needs an exact Gram matrix and a natural basis in R^(n+1)");
  }
  // The natural basis exactly: its coordinates lie in Z / (n+1) (the
  // lattice must lie in A_n*, SPLAG ch. 4 sec. 6.6), checked by M' M = G
  // exactly and by the coordinate sums 0.
  const long q = n + 1;
  std::vector<std::vector<mpz_class>> m(n + 1, std::vector<mpz_class>(n));  // (n+1) M
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j < n; ++j)
      m[i][j] = static_cast<long>(std::llround(m_double(i, j) * static_cast<double>(q)));
  }
  const std::vector<std::vector<mpq_class>> gram = internal::ExactGramOf(lattice);
  for (int j = 0; j < n; ++j) {
    mpz_class sum = 0;
    for (int i = 0; i <= n; ++i) sum += m[i][j];
    bool ok = sum == 0;
    for (int k = 0; k < n && ok; ++k) {
      mpz_class dot = 0;
      for (int i = 0; i <= n; ++i) dot += m[i][j] * m[i][k];
      ok = Fraction(dot, q * q) == gram[j][k];
    }
    if (!ok) {
      throw InvalidArgumentError("ComputeVoronoiCellInWeylChamber: the natural basis of lattice '" +
                                 lattice.name() +
                                 "' is not in A_n* (coordinates in Z/(n+1), sum 0) with M'M = G");
    }
  }
  // Invariance under S_{n+1}: every adjacent transposition maps each basis
  // vector to a lattice vector, i.e. G^{-1} M' (tau M) is integral.
  {
    std::vector<std::vector<mpq_class>> ginv(n, std::vector<mpq_class>(n));
    // G^{-1} by Gauss-Jordan.
    std::vector<std::vector<mpq_class>> aug(n, std::vector<mpq_class>(2 * n, mpq_class(0)));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) aug[i][j] = gram[i][j];
      aug[i][n + i] = 1;
    }
    for (int k = 0; k < n; ++k) {
      int p = k;
      while (sgn(aug[p][k]) == 0) ++p;
      std::swap(aug[p], aug[k]);
      const mpq_class inv = 1 / aug[k][k];
      for (int c = 0; c < 2 * n; ++c) aug[k][c] *= inv;
      for (int r = 0; r < n; ++r) {
        if (r == k || sgn(aug[r][k]) == 0) continue;
        const mpq_class f = aug[r][k];
        for (int c = 0; c < 2 * n; ++c) aug[r][c] -= f * aug[k][c];
      }
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) ginv[i][j] = aug[i][n + j];
    for (int t = 0; t < n; ++t) {  // swap coordinates t, t+1
      for (int j = 0; j < n; ++j) {
        std::vector<mpq_class> mt(n);  // M' (tau M e_j) / 1
        for (int k = 0; k < n; ++k) {
          mpz_class dot = 0;
          for (int i = 0; i <= n; ++i) {
            const int ti = i == t ? t + 1 : i == t + 1 ? t : i;
            dot += m[i][k] * m[ti][j];
          }
          mt[k] = Fraction(dot, q * q);
        }
        for (int i = 0; i < n; ++i) {
          mpq_class coeff = 0;
          for (int k = 0; k < n; ++k) coeff += ginv[i][k] * mt[k];
          if (coeff.get_den() != 1) {
            throw InvalidArgumentError(
                "ComputeVoronoiCellInWeylChamber: lattice '" + lattice.name() +
                "' is not invariant under the permutations of the coordinates");
          }
        }
      }
    }
  }
  const internal::ExactNorm exact(gram);
  const std::vector<IntVector> relevant = VoronoiRelevantVectors(lattice);
  std::vector<std::vector<mpz_class>> a;
  std::vector<mpz_class> b;
  VoronoiRows(exact, relevant, &a, &b);
  // The chamber x_t >= x_{t+1}: -(n+1) (e_t - e_{t+1})' M c <= 0.
  for (int t = 0; t < n; ++t) {
    std::vector<mpz_class> row(n);
    for (int j = 0; j < n; ++j) row[j] = m[t + 1][j] - m[t][j];
    a.push_back(std::move(row));
    b.push_back(0);
  }
  // Translate by u / K, u the coefficients of the Weyl vector w = (n, n-2,
  // ..., -n) (a vector of A_n, so of the lattice; strictly inside the
  // chamber), K so large that u / K is strictly inside the cell: then the
  // origin is interior, as the pivoting needs. |w| / K below half the
  // shortest relevant vector is enough.
  IntVector u(n);
  {
    std::vector<mpq_class> mw(n);
    for (int k = 0; k < n; ++k) {
      mpz_class dot = 0;
      for (int i = 0; i <= n; ++i) dot += m[i][k] * (n - 2 * i);
      mw[k] = Fraction(dot, q);
    }
    std::vector<std::vector<mpq_class>> aug(n, std::vector<mpq_class>(n + 1));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) aug[i][j] = gram[i][j];
      aug[i][n] = mw[i];
    }
    for (int k = 0; k < n; ++k) {
      int p = k;
      while (sgn(aug[p][k]) == 0) ++p;
      std::swap(aug[p], aug[k]);
      for (int r = 0; r < n; ++r) {
        if (r == k || sgn(aug[r][k]) == 0) continue;
        const mpq_class f = aug[r][k] / aug[k][k];
        for (int c = k; c <= n; ++c) aug[r][c] -= f * aug[k][c];
      }
    }
    for (int k = 0; k < n; ++k) {
      const mpq_class x = aug[k][n] / aug[k][k];
      if (x.get_den() != 1)
        throw std::logic_error(
            "ComputeVoronoiCellInWeylChamber: the Weyl vector is not a lattice vector");
      u[k] = x.get_num().get_si();
    }
  }
  double w2 = 0;
  for (int i = 0; i <= n; ++i) w2 += static_cast<double>(n - 2 * i) * (n - 2 * i);
  double min_relevant = std::numeric_limits<double>::infinity();  // shortest |v|^2
  for (const mpz_class& norm : b) {
    if (sgn(norm) > 0)
      min_relevant =
          std::min(min_relevant, internal::NearestDouble(Fraction(norm, exact.denominator())));
  }
  const std::int64_t k_shift =
      static_cast<std::int64_t>(std::ceil(4.0 * std::sqrt(w2 / std::max(min_relevant, 1e-12)))) + 1;
  for (std::size_t r = 0; r < a.size(); ++r) {
    mpz_class au = 0;
    for (int j = 0; j < n; ++j) au += a[r][j] * static_cast<long>(u[j]);
    for (int j = 0; j < n; ++j) a[r][j] *= static_cast<long>(k_shift);
    b[r] = b[r] * static_cast<long>(k_shift) - au;
    if (sgn(b[r]) <= 0)
      throw std::logic_error("ComputeVoronoiCellInWeylChamber: the shift is not interior");
  }
  VoronoiCellSummary summary =
      LargestVertex(lattice, a, b, u, k_shift, options, static_cast<std::int64_t>(relevant.size()));
  summary.method +=
      "; the cell cut to the Weyl chamber x_1 >= ... >= x_{n+1} (the lattice is invariant "
      "under the permutations of the coordinates, checked exactly; every point of the cell "
      "has an image of the same norm in the chamber)";
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace spherecover
