// Copyright 2026 The spherecover Authors.
// The extended Golay code, the Leech lattice, and an exact (maximum-
// likelihood) Leech lattice decoder.
//
// Coordinates. With C24 the Golay code of GolayCodewords() (MOG order:
// coordinate 4 j + r is row r of column j), the Leech lattice is
//   sqrt 8 Lambda_24 = { m 1 + 2 c + 4 y : m in {0,1}, c in C24, y in Z^24,
//                        sum y = m (mod 2) }
// (SPLAG ch. 4 sec. 11, Fig. 4.12 and eq. (121)-(123): the vectors
// (0 + 2c + 4x), sum x even, and (1 + 2c + 4y), sum y odd, scaled by
// 1/sqrt 8). Checks in decoders_test.cc: minimal norm 4, 196560 minimal
// vectors, Gram determinant 1.
//
// The decoder (all coordinates below are the integer-scale ones, t = sqrt 8 x).
// Reduce every coordinate modulo 8: x_i = m + 2 c_i + 4 q_i (mod 8) with
// q_i = y_i mod 2, so
//   sqrt 8 Lambda_24 = { x in Z^24 : x = m + 2c + 4q (mod 8), c in C24,
//                        q in F2^24, |q| = m (mod 2) }.                 (1)
// For fixed classes (m, c, q) the coordinates x_i range independently over
// their classes m + 2c_i + 4q_i + 8Z, so
//   min |x - t|^2 = min over feasible (m, c, q) of sum_i e_i(m + 2c_i + 4q_i),
// e_i(rho) = squared distance from t_i to rho + 8Z.                     (2)
// The MOG parametrizes C24 bijectively: c <-> (h, p, u), h in the hexacode,
// p in F2, u in F2^6 with |u| = p (mod 2), column j of c being the unique
// 4-bit pattern of score h_j, parity p and top bit u_j (the two patterns of
// given score and parity are complements, so the top bit tells them apart).
// Grouping q by columns, with Q_j = parity of q on column j, (2) becomes
//   min_{m, p, h} min_{u, Q : |u| = p, |Q| = m} sum_j W_{m,p,j}(h_j; u_j, Q_j)  (3)
// with W_{m,p,j}(s; u, Q) = min over q on column j of parity Q of the column's
// sum of e_i. Everything here is an exact minimization:
//  * per coordinate, the two nearest points of rho + 4Z to t_i lie on both
//    sides of t_i, 4 apart, with opposite q; so the cost of class rho with q
//    and with 1 - q are d1 = (t_i - x1)^2 and d1 + dif, dif = 16 - 8|t_i - x1|;
//  * per column, the cheapest q of the wrong parity flips exactly one q_i,
//    the one of least dif (flipping more costs more: every dif >= 0);
//  * the inner min of (3) is the min-plus convolution over the group F2^2 of
//    the six column tables (indexed by (u_j, Q_j)), read at (p, m). The
//    convolution is associative, so it is computed as ((c0 * c1) * (c2 * c3))
//    * (c4 * c5), the pair tables shared by all hexacode words;
//  * the outer min runs over all 2 * 2 * 64 (m, p, h). A (m, p, h) is skipped
//    only when a lower bound on its cost (the sum of the minima of its three
//    pair tables) is not below the best cost found, which cannot lose the
//    optimum.
// So the result is a nearest lattice point at any distance (ties broken by
// the fixed search order). This is the hexacode/MOG organization of Conway
// and Sloane, "Soft decoding techniques for codes and lattices, including
// the Golay code and the Leech lattice", IEEE Trans. Inf. Theory 32 (1986)
// 41-50, and Vardy and Be'ery, "Maximum-likelihood decoding of the Leech
// lattice", IEEE Trans. Inf. Theory 39 (1993) 1435-1444, with the sum-parity
// handled by the F2^2 convolution instead of their "preference" bookkeeping.
// About 15k floating-point operations a query, no allocation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lattice/decoders_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"

namespace spherecover {
namespace internal {
namespace {

// F4 = {0, 1, w, w-bar} encoded 0, 1, 2, 3: addition is XOR, and w^2 = w-bar,
// w * w-bar = 1.
int F4Mul(int a, int b) {
  if (a == 0 || b == 0) return 0;
  static constexpr int kLog[4] = {0, 0, 1, 2};  // 1 = w^0, w = w^1, w-bar = w^2
  static constexpr int kExp[3] = {1, 2, 3};
  return kExp[(kLog[a] + kLog[b]) % 3];
}

// Score of a 4-bit column pattern: the F4-sum of the labels 0, 1, w, w-bar
// of its set rows (row r carries label r in this encoding).
int Score(int pattern) {
  int s = 0;
  for (int r = 0; r < 4; ++r) {
    if ((pattern >> r) & 1) s ^= r;
  }
  return s;
}

int Parity4(int pattern) {
  return (pattern ^ (pattern >> 1) ^ (pattern >> 2) ^ (pattern >> 3)) & 1;
}

// kPattern[s][p][u]: the column pattern of score s, parity p and top bit u.
struct PatternTable {
  int pattern[4][2][2];
  PatternTable() {
    for (int v = 0; v < 16; ++v) pattern[Score(v)][Parity4(v)][v & 1] = v;
  }
};

const PatternTable& Patterns() {
  static const PatternTable table;
  return table;
}

}  // namespace

const std::vector<std::uint16_t>& HexacodeWords() {
  static const std::vector<std::uint16_t> words = [] {
    std::vector<std::uint16_t> w;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        for (int c = 0; c < 4; ++c) {
          // (a, b, c, f(1), f(w), f(w-bar)), f(x) = a x^2 + b x + c.
          int symbols[6] = {a, b, c, 0, 0, 0};
          for (int k = 0; k < 3; ++k) {
            const int x = k + 1;  // 1, w, w-bar
            symbols[3 + k] = F4Mul(a, F4Mul(x, x)) ^ F4Mul(b, x) ^ c;
          }
          int packed = 0;
          for (int j = 0; j < 6; ++j) packed |= symbols[j] << (2 * j);
          w.push_back(static_cast<std::uint16_t>(packed));
        }
      }
    }
    return w;
  }();
  return words;
}

const std::vector<std::uint32_t>& GolayCodewords() {
  static const std::vector<std::uint32_t> words = [] {
    const PatternTable& pt = Patterns();
    std::vector<std::uint32_t> w;
    w.reserve(4096);
    for (std::uint16_t h : HexacodeWords()) {
      for (int p = 0; p < 2; ++p) {
        for (int u = 0; u < 64; ++u) {
          // The top row's parity is the parity of u; it must equal p.
          if (Parity4(u) ^ Parity4(u >> 4) ^ p) continue;
          std::uint32_t word = 0;
          for (int j = 0; j < 6; ++j) {
            const int s = (h >> (2 * j)) & 3;
            word |= static_cast<std::uint32_t>(pt.pattern[s][p][(u >> j) & 1]) << (4 * j);
          }
          w.push_back(word);
        }
      }
    }
    std::sort(w.begin(), w.end());
    return w;
  }();
  return words;
}

std::vector<std::uint32_t> GolayBasis() {
  std::vector<std::uint32_t> basis, echelon;
  for (std::uint32_t c : GolayCodewords()) {
    std::uint32_t r = c;
    for (std::uint32_t e : echelon) r = std::min(r, r ^ e);
    if (r == 0) continue;
    echelon.push_back(r);
    std::sort(echelon.rbegin(), echelon.rend());
    basis.push_back(c);
  }
  return basis;
}

bool IsLeechPointScaled(const std::int64_t* x) {
  const std::int64_t m = x[0] & 1;
  std::uint32_t c = 0;
  std::int64_t sum_y = 0;
  for (int i = 0; i < 24; ++i) {
    if ((x[i] & 1) != m) return false;
    const std::int64_t half = (x[i] - m) / 2;  // exact: x_i - m is even
    const std::int64_t ci = half & 1;
    c |= static_cast<std::uint32_t>(ci) << i;
    sum_y += (half - ci) / 2;  // y_i, exact
  }
  const std::vector<std::uint32_t>& code = GolayCodewords();
  if (!std::binary_search(code.begin(), code.end(), c)) return false;
  return (sum_y & 1) == m;
}

Eigen::MatrixXd LeechNaturalBasis() {
  // Echelon form of a generating set, by integer row operations (Euclid on
  // each column), so the result is a basis of exactly the lattice spanned.
  // Generators of sqrt 8 Lambda_24: 2c for an F2-basis c of C24; 4(e_i +
  // e_{i+1}) and 8 e_0 (these and the 2c span the even half m = 0, because
  // 2(c + c') = 2c + 2c' - 4(c AND c') and |c AND c'| is even); and
  // (-3, 1, ..., 1) = 1 - 4 e_0 for the odd half (y = -e_0, |y| odd).
  using Row = std::array<std::int64_t, 24>;
  std::vector<Row> rows;
  std::vector<bool> pristine;  // the rows 8 e_j, used for reduction mod 8
  std::vector<std::uint32_t> f2_basis;
  {
    std::vector<std::uint32_t> reduced;  // echelon copies of f2_basis
    for (std::uint32_t c : GolayCodewords()) {
      std::uint32_t r = c;
      for (std::uint32_t b : reduced) r = std::min(r, r ^ b);
      if (r != 0) {
        reduced.push_back(r);
        std::sort(reduced.rbegin(), reduced.rend());
        f2_basis.push_back(c);
      }
    }
  }
  for (std::uint32_t c : f2_basis) {
    Row r{};
    for (int i = 0; i < 24; ++i) r[i] = 2 * ((c >> i) & 1);
    rows.push_back(r);
    pristine.push_back(false);
  }
  for (int i = 0; i + 1 < 24; ++i) {
    Row r{};
    r[i] = 4;
    r[i + 1] = 4;
    rows.push_back(r);
    pristine.push_back(false);
  }
  {
    Row r;
    r.fill(1);
    r[0] = -3;
    rows.push_back(r);
    pristine.push_back(false);
  }
  // 8 e_j for every j: in the lattice, and kept untouched until column j so
  // that the other rows may be reduced modulo 8 in columns > j without
  // changing the span.
  for (int j = 0; j < 24; ++j) {
    Row r{};
    r[j] = 8;
    rows.push_back(r);
    pristine.push_back(true);
  }
  std::vector<Row> basis;
  for (int col = 0; col < 24; ++col) {
    int pivot = -1;
    for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
      if (rows[k][col] == 0) continue;
      if (pivot < 0) {
        pivot = k;
        continue;
      }
      // Euclid between rows[pivot] and rows[k] on this column.
      while (rows[k][col] != 0) {
        const std::int64_t q = rows[pivot][col] / rows[k][col];
        for (int i = 0; i < 24; ++i) rows[pivot][i] -= q * rows[k][i];
        std::swap(rows[pivot], rows[k]);
      }
      pristine[k] = false;
      pristine[pivot] = false;
    }
    if (pivot < 0) throw std::logic_error("LeechNaturalBasis: generators are not of full rank");
    Row p = rows[pivot];
    if (p[col] < 0) {
      for (std::int64_t& v : p) v = -v;
    }
    basis.push_back(p);
    rows.erase(rows.begin() + pivot);
    pristine.erase(pristine.begin() + pivot);
    for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
      if (pristine[k]) continue;
      for (int i = col + 1; i < 24; ++i) {
        std::int64_t v = rows[k][i] % 8;
        if (v > 4) v -= 8;
        if (v <= -4) v += 8;
        rows[k][i] = v;
      }
    }
  }
  // Reduce each pivot row's later entries modulo the later pivots, to keep
  // the entries small (row operations, so still a basis).
  for (int a = 23; a >= 0; --a) {
    for (int b = a + 1; b < 24; ++b) {
      const std::int64_t d = basis[b][b];
      std::int64_t q = basis[a][b] / d;
      if (basis[a][b] - q * d > d / 2) ++q;
      if (basis[a][b] - q * d < -d / 2) --q;
      if (q != 0) {
        for (int i = 0; i < 24; ++i) basis[a][i] -= q * basis[b][i];
      }
    }
  }
  Eigen::MatrixXd m(24, 24);
  const double inv_sqrt8 = 1.0 / std::sqrt(8.0);
  for (int j = 0; j < 24; ++j) {
    for (int i = 0; i < 24; ++i) m(i, j) = static_cast<double>(basis[j][i]) * inv_sqrt8;
  }
  return m;
}

namespace {

// Keeps the 5 lowest set bits of a mask.
std::uint32_t LowestFive(std::uint32_t mask) {
  std::uint32_t out = 0;
  for (int k = 0; k < 5 && mask != 0; ++k) {
    const std::uint32_t bit = mask & (~mask + 1);
    out |= bit;
    mask ^= bit;
  }
  return out;
}

// Depth-first search for a coordinate permutation mapping the octads of one
// Golay code onto those of another. Octads (weight-8 words) form a Steiner
// system S(5, 8, 24): every 5 points lie in exactly one octad. So once 5
// points of a source octad O are placed, the image of O is the target octad
// T through their images, and every other placed point must map into T iff
// it lies in O. These checks prune the search to a few hundred nodes: M24 is
// 5-transitive, so the first five points always succeed, and a base of 7
// points determines the rest.
class OctadMatcher {
 public:
  OctadMatcher(std::vector<std::uint32_t> source_octads,
               const std::vector<std::uint32_t>& target_octads)
      : source_(std::move(source_octads)) {
    for (std::uint32_t t : target_octads) {
      // All 56 five-subsets of t point to t.
      for (std::uint32_t sub = t; sub != 0; sub = (sub - 1) & t) {
        if (__builtin_popcount(sub) == 5) five_to_octad_.emplace_back(sub, t);
      }
    }
    std::sort(five_to_octad_.begin(), five_to_octad_.end());
  }

  bool Search(int k) {
    if (k == 24) return true;
    for (int t = 0; t < 24; ++t) {
      if ((used_ >> t) & 1) continue;
      perm_[k] = t;
      used_ |= 1u << t;
      if (Consistent(k) && Search(k + 1)) return true;
      used_ &= ~(1u << t);
    }
    return false;
  }

  const std::array<int, 24>& perm() const { return perm_; }

 private:
  std::uint32_t Image(std::uint32_t mask) const {
    std::uint32_t out = 0;
    for (int i = 0; i < 24; ++i) {
      if ((mask >> i) & 1) out |= 1u << perm_[i];
    }
    return out;
  }

  // Source points 0..k are placed.
  bool Consistent(int k) const {
    const std::uint32_t placed = (k == 23) ? 0xFFFFFFu : ((1u << (k + 1)) - 1);
    for (std::uint32_t o : source_) {
      const std::uint32_t inside = o & placed;
      if (__builtin_popcount(inside) < 5) continue;
      const std::uint32_t image = Image(inside);
      const auto it = std::lower_bound(five_to_octad_.begin(), five_to_octad_.end(),
                                       std::make_pair(LowestFive(image), 0u));
      if (it == five_to_octad_.end() || it->first != LowestFive(image)) return false;
      const std::uint32_t target = it->second;
      if ((image & ~target) != 0) return false;
      if ((Image(placed & ~o) & target) != 0) return false;
    }
    return true;
  }

  std::vector<std::uint32_t> source_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> five_to_octad_;
  std::array<int, 24> perm_{};
  std::uint32_t used_ = 0;
};

}  // namespace

std::vector<int> GolayIsomorphism(const std::vector<std::uint32_t>& code) {
  std::vector<std::uint32_t> sorted_code = code;
  std::sort(sorted_code.begin(), sorted_code.end());
  sorted_code.erase(std::unique(sorted_code.begin(), sorted_code.end()), sorted_code.end());
  if (sorted_code.size() != 4096) return {};
  std::vector<std::uint32_t> source_octads;
  std::vector<std::uint32_t> target_octads;
  for (std::uint32_t c : sorted_code) {
    if (c >> 24) return {};
    if (__builtin_popcount(c) == 8) source_octads.push_back(c);
  }
  for (std::uint32_t c : GolayCodewords()) {
    if (__builtin_popcount(c) == 8) target_octads.push_back(c);
  }
  if (source_octads.size() != target_octads.size()) return {};
  OctadMatcher matcher(source_octads, target_octads);
  if (!matcher.Search(0)) return {};
  // The octads span the code, so mapping octads onto octads maps the code
  // onto the code; check it outright anyway.
  const std::vector<std::uint32_t>& target = GolayCodewords();
  for (std::uint32_t c : sorted_code) {
    std::uint32_t image = 0;
    for (int i = 0; i < 24; ++i) {
      if ((c >> i) & 1) image |= 1u << matcher.perm()[i];
    }
    if (!std::binary_search(target.begin(), target.end(), image)) return {};
  }
  return std::vector<int>(matcher.perm().begin(), matcher.perm().end());
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Min-plus convolution over F2^2 of two tables indexed by (u + 2 Q):
// c[s] = min_t a[t] + b[s ^ t].
inline void Convolve(const double* a, const double* b, double* c) {
  for (int s = 0; s < 4; ++s) {
    const double v0 = a[0] + b[s];
    const double v1 = a[1] + b[s ^ 1];
    const double v2 = a[2] + b[s ^ 2];
    const double v3 = a[3] + b[s ^ 3];
    c[s] = std::min(std::min(v0, v1), std::min(v2, v3));
  }
}

inline double Min4(const double* a) { return std::min(std::min(a[0], a[1]), std::min(a[2], a[3])); }

class LeechDecoder final : public DecoderBase {
 public:
  // perm[i] is the MOG coordinate of query coordinate i (identity if empty).
  explicit LeechDecoder(std::vector<int> perm) {
    for (int i = 0; i < 24; ++i) perm_[i] = perm.empty() ? i : perm[i];
    const std::vector<std::uint16_t>& words = HexacodeWords();
    for (int w = 0; w < 64; ++w) {
      const int h = words[w];
      for (int k = 0; k < 3; ++k) {
        pair_index_[w][k] =
            static_cast<std::uint8_t>(((h >> (4 * k)) & 3) * 4 + ((h >> (4 * k + 2)) & 3));
      }
    }
  }
  int dim() const override { return 24; }
  std::string name() const override { return "Leech-hexacode"; }
  void ClosestUnchecked(const double* x, double* out) const override;

 private:
  int perm_[24];
  // pair_index_[w][k] = 4 h_{2k} + h_{2k+1} for hexacode word w.
  std::uint8_t pair_index_[64][3];
};

void LeechDecoder::ClosestUnchecked(const double* x, double* out) const {
  const double sqrt8 = std::sqrt(8.0);
  double t[24];
  for (int i = 0; i < 24; ++i) t[perm_[i]] = x[i] * sqrt8;

  // Step 1: for every coordinate i and residue rho = 0..3 (mod 4), the
  // nearest point of rho + 4Z: its cost, the cost to switch to the next one
  // (the other class mod 8), and its q = k mod 2.
  double lo[4][24];
  double dif[4][24];
  int par[4][24];
  for (int rho = 0; rho < 4; ++rho) {
    for (int i = 0; i < 24; ++i) {
      const double k = RoundNearest((t[i] - rho) * 0.25);
      const double e = t[i] - (rho + 4.0 * k);
      lo[rho][i] = e * e;
      dif[rho][i] = 16.0 - 8.0 * std::fabs(e);
      par[rho][i] = static_cast<int>(static_cast<std::int64_t>(k) & 1);
    }
  }

  // Step 2: column tables W[m][p][j][s][u + 2Q] (eq. (3)).
  const PatternTable& pt = Patterns();
  double w_table[2][2][6][4][4];
  for (int m = 0; m < 2; ++m) {
    for (int j = 0; j < 6; ++j) {
      // Per pattern v: A = sum of the four lo, P = XOR of the par, D = min dif.
      double pa[16];
      int pp[16];
      double pd[16];
      double a01[4], a23[4], d01[4], d23[4];
      int p01[4], p23[4];
      for (int b = 0; b < 4; ++b) {
        const int r0 = m + 2 * (b & 1);
        const int r1 = m + (b & 2);
        const int i0 = 4 * j;
        a01[b] = lo[r0][i0] + lo[r1][i0 + 1];
        p01[b] = par[r0][i0] ^ par[r1][i0 + 1];
        d01[b] = std::min(dif[r0][i0], dif[r1][i0 + 1]);
        a23[b] = lo[r0][i0 + 2] + lo[r1][i0 + 3];
        p23[b] = par[r0][i0 + 2] ^ par[r1][i0 + 3];
        d23[b] = std::min(dif[r0][i0 + 2], dif[r1][i0 + 3]);
      }
      for (int v = 0; v < 16; ++v) {
        pa[v] = a01[v & 3] + a23[v >> 2];
        pp[v] = p01[v & 3] ^ p23[v >> 2];
        pd[v] = std::min(d01[v & 3], d23[v >> 2]);
      }
      for (int p = 0; p < 2; ++p) {
        for (int s = 0; s < 4; ++s) {
          double* cell = w_table[m][p][j][s];
          for (int u = 0; u < 2; ++u) {
            const int v = pt.pattern[s][p][u];
            cell[u + 2 * pp[v]] = pa[v];
            cell[u + 2 * (pp[v] ^ 1)] = pa[v] + pd[v];
          }
        }
      }
    }
  }

  // Step 3: the outer minimum over (m, p, h).
  double best = kInf;
  int best_m = 0, best_p = 0, best_w = 0;
  for (int m = 0; m < 2; ++m) {
    for (int p = 0; p < 2; ++p) {
      const int target = p + 2 * m;
      double pair[3][16][4];
      double pair_min[3][16];
      for (int k = 0; k < 3; ++k) {
        for (int s0 = 0; s0 < 4; ++s0) {
          for (int s1 = 0; s1 < 4; ++s1) {
            double* c = pair[k][4 * s0 + s1];
            Convolve(w_table[m][p][2 * k][s0], w_table[m][p][2 * k + 1][s1], c);
            pair_min[k][4 * s0 + s1] = Min4(c);
          }
        }
      }
      for (int w = 0; w < 64; ++w) {
        const int i0 = pair_index_[w][0];
        const int i1 = pair_index_[w][1];
        const int i2 = pair_index_[w][2];
        if (pair_min[0][i0] + pair_min[1][i1] + pair_min[2][i2] >= best) continue;
        double c[4];
        Convolve(pair[0][i0], pair[1][i1], c);
        const double* l = pair[2][i2];
        const double total = std::min(std::min(c[0] + l[target], c[1] + l[target ^ 1]),
                                      std::min(c[2] + l[target ^ 2], c[3] + l[target ^ 3]));
        if (total < best) {
          best = total;
          best_m = m;
          best_p = p;
          best_w = w;
        }
      }
    }
  }

  // Step 4: recover the minimizer. Forward min-plus pass over the six
  // columns of the winning (m, p, h) with back-pointers, then backtrack from
  // the state (p, m).
  const int h = HexacodeWords()[best_w];
  double state[4];
  int back[6][4];
  {
    const double* w0 = w_table[best_m][best_p][0][h & 3];
    for (int s = 0; s < 4; ++s) state[s] = w0[s];
  }
  for (int j = 1; j < 6; ++j) {
    const double* wj = w_table[best_m][best_p][j][(h >> (2 * j)) & 3];
    double next[4];
    for (int s = 0; s < 4; ++s) {
      double v = kInf;
      int arg = 0;
      for (int tau = 0; tau < 4; ++tau) {
        const double c = state[s ^ tau] + wj[tau];
        if (c < v) {
          v = c;
          arg = tau;
        }
      }
      next[s] = v;
      back[j][s] = arg;
    }
    for (int s = 0; s < 4; ++s) state[s] = next[s];
  }
  int choice[6];
  int sigma = best_p + 2 * best_m;
  for (int j = 5; j >= 1; --j) {
    choice[j] = back[j][sigma];
    sigma ^= choice[j];
  }
  choice[0] = sigma;

  for (int j = 0; j < 6; ++j) {
    const int u = choice[j] & 1;
    const int q_col = choice[j] >> 1;
    const int v = pt.pattern[(h >> (2 * j)) & 3][best_p][u];
    int parity = 0;
    int flip = 0;
    double flip_cost = kInf;
    double xi[4];
    for (int r = 0; r < 4; ++r) {
      const int i = 4 * j + r;
      const int rho = best_m + 2 * ((v >> r) & 1);
      parity ^= par[rho][i];
      if (dif[rho][i] < flip_cost) {
        flip_cost = dif[rho][i];
        flip = r;
      }
      xi[r] = rho + 4.0 * RoundNearest((t[i] - rho) * 0.25);
    }
    if (parity != q_col) {
      const int i = 4 * j + flip;
      xi[flip] += t[i] >= xi[flip] ? 4.0 : -4.0;
    }
    for (int r = 0; r < 4; ++r) t[4 * j + r] = xi[r];  // t[i] no longer needed
  }
  for (int i = 0; i < 24; ++i) out[i] = t[perm_[i]] / sqrt8;
}

}  // namespace

std::unique_ptr<ClosestPointDecoder> MakePermutedLeechDecoder(std::vector<int> perm) {
  return std::make_unique<LeechDecoder>(std::move(perm));
}

}  // namespace internal

std::unique_ptr<ClosestPointDecoder> MakeLeechDecoder() {
  return internal::MakePermutedLeechDecoder({});
}

}  // namespace spherecover
