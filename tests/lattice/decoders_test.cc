// Copyright 2026 The spherecover Authors.
// Tests of the closest-point decoders against brute force.
//
// Oracle. For a query x and a candidate answer q (a lattice point), a sphere
// enumeration (Fincke-Pohst, written here independently of the library, on a
// basis reduced by a textbook LLL also written here) lists EVERY lattice
// point within distance |x - q| (+ a rounding margin) of x. The true nearest
// point is in that ball, because q is a lattice point at that distance; so
// the minimum over the list is the exact answer, and the decoder passes iff
// q attains it. Membership of q is checked separately, from the lattice's
// definition (congruences), not from a basis. The LLL only affects speed:
// its transformation is integral and unimodular, so completeness does not
// depend on how well it reduces.
//
// Lattices are built here from their definitions (natural bases), and each
// basis is checked to generate exactly the defined lattice (every basis
// vector satisfies the definition, and the Gram determinant equals the
// lattice's, so the sublattice it spans has index 1).
//
// Leech is checked three ways: against the sphere oracle, against the coset
// oracle below (the minimum over all 8192 cosets m 1 + 2c + 4D of its exact
// D-type decode -- slow but a direct reading of the definition), and against
// the generic decoder. Seeds are fixed and printed by SCOPED_TRACE.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lattice/decoders_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace decoders_test {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kTol = 1e-9;

// ---------------------------------------------------------------------------
// Natural bases (columns) from the definitions.

MatrixXd ZnBasis(int n) { return MatrixXd::Identity(n, n); }

// D_n: simple roots e_i - e_{i+1} (i < n-1) and e_{n-1} + e_n.
MatrixXd DnBasis(int n) {
  MatrixXd b = MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) {
    b(i, i) = 1;
    b(i + 1, i) = -1;
  }
  b(n - 2, n - 1) = 1;
  b(n - 1, n - 1) = 1;
  return b;
}

// D_n*: e_1, ..., e_{n-1} and h = (1/2)^n (then e_n = 2h - sum e_i).
MatrixXd DnStarBasis(int n) {
  MatrixXd b = MatrixXd::Identity(n, n);
  b.col(n - 1).setConstant(0.5);
  return b;
}

// A_n: e_i - e_{i+1} in R^{n+1}.
MatrixXd AnBasis(int n) {
  MatrixXd b = MatrixXd::Zero(n + 1, n);
  for (int i = 0; i < n; ++i) {
    b(i, i) = 1;
    b(i + 1, i) = -1;
  }
  return b;
}

// A_n* = P Z^{n+1}: P e_1, ..., P e_n (P e_{n+1} = -sum P e_i).
MatrixXd AnStarBasis(int n) {
  MatrixXd b = MatrixXd::Constant(n + 1, n, -1.0 / (n + 1));
  for (int i = 0; i < n; ++i) b(i, i) += 1.0;
  return b;
}

// E8 (SPLAG ch. 4 Fig. 4.2 transposed): 2e_1, e_{i+1} - e_i, (1/2)^8.
MatrixXd E8Basis() {
  MatrixXd b = MatrixXd::Zero(8, 8);
  b(0, 0) = 2;
  for (int i = 1; i < 7; ++i) {
    b(i - 1, i) = -1;
    b(i, i) = 1;
  }
  b.col(7).setConstant(0.5);
  return b;
}

// ---------------------------------------------------------------------------
// Membership from the definitions.

bool IsInteger(double v) { return std::fabs(v - std::round(v)) < 1e-9; }

bool InZn(const VectorXd& x) {
  for (int i = 0; i < x.size(); ++i)
    if (!IsInteger(x[i])) return false;
  return true;
}

bool InDn(const VectorXd& x) {
  return InZn(x) && (static_cast<std::int64_t>(std::llround(x.sum())) % 2 == 0);
}

bool InDnStar(const VectorXd& x) { return InZn(x) || InZn((x.array() - 0.5).matrix()); }

bool InAn(const VectorXd& x) { return InZn(x) && std::fabs(x.sum()) < 1e-9; }

// A_n* = {x : sum x = 0, x_i - x_j in Z}: the dual of A_n (x . (e_i - e_j)
// integral for all i, j).
bool InAnStar(const VectorXd& x) {
  if (std::fabs(x.sum()) > 1e-9) return false;
  for (int i = 1; i < x.size(); ++i)
    if (!IsInteger(x[i] - x[0])) return false;
  return true;
}

bool InE8(const VectorXd& x) { return InDn(x) || InDn((x.array() - 0.5).matrix()); }

// Leech in Z^24 / sqrt 8, straight from SPLAG ch. 4 sec. 11 (independent of
// internal::IsLeechPointScaled).
bool InLeech(const VectorXd& x) {
  if (x.size() != 24) return false;
  const std::vector<std::uint32_t>& code = internal::GolayCodewords();
  std::int64_t v[24];
  for (int i = 0; i < 24; ++i) {
    const double s = x[i] * std::sqrt(8.0);
    if (!IsInteger(s)) return false;
    v[i] = std::llround(s);
  }
  const std::int64_t m = ((v[0] % 2) + 2) % 2;
  std::uint32_t c = 0;
  std::int64_t sum_y = 0;
  for (int i = 0; i < 24; ++i) {
    const std::int64_t r = v[i] - m;
    if (((r % 2) + 2) % 2 != 0) return false;
    const std::int64_t ci = (((r / 2) % 2) + 2) % 2;
    c |= static_cast<std::uint32_t>(ci) << i;
    sum_y += (r - 2 * ci) / 4;
  }
  if (!std::binary_search(code.begin(), code.end(), c)) return false;
  return ((sum_y % 2) + 2) % 2 == m;
}

// ---------------------------------------------------------------------------
// Sphere-enumeration oracle.

// Textbook LLL (delta = 0.99) on the columns of b, by integer column
// operations only, so the columns stay a basis of the same lattice.
MatrixXd LllColumns(MatrixXd b) {
  const int n = static_cast<int>(b.cols());
  auto gso = [&](MatrixXd* bstar, MatrixXd* mu) {
    *bstar = b;
    *mu = MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < i; ++j) {
        (*mu)(i, j) = b.col(i).dot(bstar->col(j)) / bstar->col(j).squaredNorm();
        bstar->col(i) -= (*mu)(i, j) * bstar->col(j);
      }
    }
  };
  MatrixXd bstar, mu;
  gso(&bstar, &mu);
  int k = 1;
  int guard = 0;
  while (k < n && ++guard < 1000000) {
    for (int j = k - 1; j >= 0; --j) {
      const double q = std::round(mu(k, j));
      if (q != 0) {
        b.col(k) -= q * b.col(j);
        gso(&bstar, &mu);
      }
    }
    if (bstar.col(k).squaredNorm() >=
        (0.99 - mu(k, k - 1) * mu(k, k - 1)) * bstar.col(k - 1).squaredNorm()) {
      ++k;
    } else {
      b.col(k).swap(b.col(k - 1));
      gso(&bstar, &mu);
      k = std::max(k - 1, 1);
    }
  }
  return b;
}

class SphereOracle {
 public:
  explicit SphereOracle(const MatrixXd& natural_basis)
      : basis_(LllColumns(natural_basis)), n_(static_cast<int>(natural_basis.cols())) {
    const MatrixXd gram = basis_.transpose() * basis_;
    r_ = Eigen::LLT<MatrixXd>(gram).matrixU();
    pinv_ = gram.ldlt().solve(basis_.transpose());
  }

  // Calls visit(point, squared distance) for every lattice point within
  // squared distance radius2 of x.
  void ForEachWithin(const VectorXd& x, double radius2,
                     const std::function<void(const VectorXd&, double)>& visit) const {
    const VectorXd coeff = pinv_ * x;
    const double residual = (x - basis_ * coeff).squaredNorm();
    std::vector<double> u(n_, 0.0);
    Recurse(n_ - 1, coeff, radius2 - residual, 0.0, residual, &u, visit);
  }

  // The squared distance to the nearest lattice point, searching within
  // radius2 (which must be at least that distance); +inf if the ball is empty.
  double MinDistance2(const VectorXd& x, double radius2, VectorXd* nearest = nullptr,
                      std::int64_t* count = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    std::int64_t num = 0;
    ForEachWithin(x, radius2, [&](const VectorXd& p, double d2) {
      ++num;
      if (d2 < best) {
        best = d2;
        if (nearest) *nearest = p;
      }
    });
    if (count) *count = num;
    return best;
  }

  const MatrixXd& basis() const { return basis_; }

 private:
  void Recurse(int k, const VectorXd& coeff, double budget, double partial, double residual,
               std::vector<double>* u,
               const std::function<void(const VectorXd&, double)>& visit) const {
    if (budget < 0) return;
    // Level k: (R (u - coeff))_k = R_kk (u_k - c_k) with c_k shifted by the
    // already fixed u_j, j > k.
    double c = coeff[k];
    for (int j = k + 1; j < n_; ++j) c -= r_(k, j) / r_(k, k) * ((*u)[j] - coeff[j]);
    const double half_width = std::sqrt(budget) / r_(k, k);
    const double lo = std::ceil(c - half_width - 1e-12);
    const double hi = std::floor(c + half_width + 1e-12);
    for (double v = lo; v <= hi; v += 1.0) {
      const double d = r_(k, k) * (v - c);
      const double rest = budget - d * d;
      if (rest < -1e-12) continue;
      (*u)[k] = v;
      if (k == 0) {
        VectorXd uu(n_);
        for (int j = 0; j < n_; ++j) uu[j] = (*u)[j];
        const VectorXd p = basis_ * uu;
        visit(p, partial + d * d + residual);
      } else {
        Recurse(k - 1, coeff, rest, partial + d * d, residual, u, visit);
      }
    }
    (*u)[k] = 0.0;
  }

  MatrixXd basis_;
  int n_;
  MatrixXd r_;
  MatrixXd pinv_;
};

// Checks that the decoder's answer q for x is a lattice point and no lattice
// point is closer (beyond rounding).
void ExpectNearest(const SphereOracle& oracle, const std::function<bool(const VectorXd&)>& member,
                   const VectorXd& x, const VectorXd& q, const std::string& what) {
  ASSERT_TRUE(member(q)) << what
                         << ": decoder output is not a lattice point\n x = " << x.transpose()
                         << "\n q = " << q.transpose();
  const double dq = (x - q).squaredNorm();
  const double radius2 = dq * (1 + 1e-9) + 1e-9;
  const double best = oracle.MinDistance2(x, radius2);
  // Rounding: distances are computed from coordinates of size |x|, so allow
  // an absolute error of a few ulps of |x|^2 besides the relative kTol.
  ASSERT_LE(dq, best + kTol * std::max(1.0, best) + 1e-12 * x.squaredNorm())
      << what << ": a closer lattice point exists\n x = " << x.transpose()
      << "\n decoder distance^2 = " << dq << ", oracle = " << best;
}

// Query sets: uniform points, Voronoi-boundary points (midpoints of two
// lattice points plus tiny noise) and given holes, each translated by a
// random lattice vector.
std::vector<VectorXd> Queries(const MatrixXd& basis, std::uint64_t seed, int num_random,
                              int num_boundary, const std::vector<VectorXd>& holes) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-6.0, 6.0);
  std::uniform_int_distribution<int> coef(-3, 3);
  std::normal_distribution<double> noise(0.0, 1e-9);
  const int m = static_cast<int>(basis.rows());
  const int n = static_cast<int>(basis.cols());
  auto random_point = [&] {
    VectorXd c(n);
    for (int j = 0; j < n; ++j) c[j] = coef(rng);
    return VectorXd(basis * c);
  };
  std::vector<VectorXd> out;
  for (int i = 0; i < num_random; ++i) {
    VectorXd x(m);
    for (int j = 0; j < m; ++j) x[j] = uni(rng);
    out.push_back(x);
  }
  const MatrixXd reduced = LllColumns(basis);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_int_distribution<int> small(-1, 1);
  for (int i = 0; i < num_boundary; ++i) {
    // A short vector: a basis vector of the reduced basis, sometimes plus or
    // minus another one.
    VectorXd v = reduced.col(pick(rng));
    if (i % 2 == 1) v += small(rng) * reduced.col(pick(rng));
    if (v.squaredNorm() < 1e-12) v = reduced.col(0);
    VectorXd x = random_point() + 0.5 * v;
    for (int j = 0; j < m; ++j) x[j] += noise(rng);
    out.push_back(x);
  }
  for (const VectorXd& h : holes) {
    out.push_back(h);
    out.push_back(h + random_point());
  }
  return out;
}

std::string SeedTrace(const std::string& what, std::uint64_t seed) {
  std::ostringstream os;
  os << what << " seed=" << seed;
  return os.str();
}

struct Family {
  std::string name;
  int min_n;
  int max_n;
  std::function<MatrixXd(int)> basis;
  std::function<std::unique_ptr<ClosestPointDecoder>(int)> make;
  std::function<bool(const VectorXd&)> member;
  std::function<double(int)> det;
  std::function<std::vector<VectorXd>(int)> holes;
};

VectorXd Constant(int m, double v) { return VectorXd::Constant(m, v); }

std::vector<Family> Families() {
  std::vector<Family> f;
  f.push_back({"Zn", 1, 24, ZnBasis, MakeZnDecoder, InZn, [](int) { return 1.0; },
               [](int n) {
                 // (1/2)^n: a deep hole with 2^n nearest points; keep it cheap.
                 std::vector<VectorXd> h;
                 if (n <= 12) h.push_back(Constant(n, 0.5));
                 VectorXd e = VectorXd::Zero(n);
                 e[0] = 0.5;
                 h.push_back(e);
                 return h;
               }});
  f.push_back({"Dn", 2, 24, DnBasis, MakeDnDecoder, InDn, [](int) { return 4.0; },
               [](int n) {
                 // (1, 0^{n-1}) (a deep hole for n <= 4) and (1/2)^n (deep
                 // for n >= 4, 2^{n-1} nearest points).
                 std::vector<VectorXd> h;
                 VectorXd e = VectorXd::Zero(n);
                 e[0] = 1;
                 h.push_back(e);
                 if (n <= 12) h.push_back(Constant(n, 0.5));
                 return h;
               }});
  f.push_back({"Dn*", 2, 24, DnStarBasis, MakeDnStarDecoder, InDnStar, [](int) { return 0.25; },
               [](int n) {
                 std::vector<VectorXd> h;
                 VectorXd e = VectorXd::Zero(n);
                 e[0] = 0.5;
                 h.push_back(e);
                 VectorXd q = Constant(n, 0.25);
                 h.push_back(q);
                 return h;
               }});
  f.push_back({"An", 1, 24, AnBasis, MakeAnDecoder, InAn, [](int n) { return n + 1.0; },
               [](int n) {
                 // The deep hole [a], a = floor((n+1)/2): a coordinates
                 // (n+1-a)/(n+1) and n+1-a coordinates -a/(n+1) (SPLAG ch. 4
                 // sec. 6.1), with C(n+1, a) nearest points.
                 std::vector<VectorXd> h;
                 const int a = (n + 1) / 2;
                 for (int glue : {1, a}) {
                   if (glue == a && n > 14) continue;
                   VectorXd g(n + 1);
                   for (int i = 0; i <= n; ++i)
                     g[i] = i < glue ? (n + 1.0 - glue) / (n + 1) : -glue / (n + 1.0);
                   h.push_back(g);
                 }
                 return h;
               }});
  f.push_back({"An*", 1, 24, AnStarBasis, MakeAnStarDecoder, InAnStar,
               [](int n) { return 1.0 / (n + 1); },
               [](int n) {
                 // A vertex of the Voronoi cell (a permutohedron): the deep
                 // hole (-n, -n+2, ..., n) / (2(n+1)), squared distance
                 // n(n+2) / (12(n+1)), with n+1 nearest points.
                 VectorXd g(n + 1);
                 for (int i = 0; i <= n; ++i) g[i] = (2.0 * i - n) / (2.0 * (n + 1));
                 return std::vector<VectorXd>{g};
               }});
  return f;
}

double Det(const MatrixXd& basis) { return (basis.transpose() * basis).determinant(); }

// ---------------------------------------------------------------------------

TEST(DecodersTest, NaturalBasesGenerateTheDefinedLattices) {
  for (const Family& fam : Families()) {
    for (int n = fam.min_n; n <= fam.max_n; ++n) {
      const MatrixXd b = fam.basis(n);
      for (int j = 0; j < b.cols(); ++j) {
        EXPECT_TRUE(fam.member(b.col(j))) << fam.name << " n=" << n << " column " << j;
      }
      EXPECT_NEAR(Det(b), fam.det(n), 1e-9 * fam.det(n)) << fam.name << " n=" << n;
    }
  }
  const MatrixXd e8 = E8Basis();
  for (int j = 0; j < 8; ++j) EXPECT_TRUE(InE8(e8.col(j)));
  EXPECT_NEAR(Det(e8), 1.0, 1e-12);
}

TEST(DecodersTest, ClassicalFamiliesMatchBruteForce) {
  std::uint64_t seed = 1000;
  for (const Family& fam : Families()) {
    for (int n = fam.min_n; n <= fam.max_n; ++n) {
      ++seed;
      SCOPED_TRACE(SeedTrace(fam.name + " n=" + std::to_string(n), seed));
      const MatrixXd b = fam.basis(n);
      const SphereOracle oracle(b);
      const std::unique_ptr<ClosestPointDecoder> dec = fam.make(n);
      ASSERT_EQ(dec->dim(), b.rows());
      const int num_random = n <= 8 ? 1000 : 200;
      for (const VectorXd& x : Queries(b, seed, num_random, num_random, fam.holes(n))) {
        const VectorXd q = dec->Closest(x);
        ExpectNearest(oracle, fam.member, x, q, fam.name);
        if (::testing::Test::HasFatalFailure()) return;
        // ClosestUnchecked agrees, also in place.
        VectorXd y = x;
        dec->ClosestUnchecked(y.data(), y.data());
        ASSERT_EQ(y, q);
      }
    }
  }
}

TEST(DecodersTest, DeepHolesAreAtTheCoveringRadius) {
  // A_n*: rho^2 = n(n+2)/(12(n+1)) (SPLAG ch. 4 sec. 6.6).
  for (int n = 1; n <= 24; ++n) {
    const Family fam = Families()[4];
    const VectorXd h = fam.holes(n)[0];
    const VectorXd q = MakeAnStarDecoder(n)->Closest(h);
    EXPECT_NEAR((h - q).squaredNorm(), n * (n + 2.0) / (12.0 * (n + 1)), 1e-12) << "n=" << n;
  }
  // E8: (1, 0^7) at squared distance 1 = rho^2 (SPLAG ch. 4 sec. 8.1).
  VectorXd e = VectorXd::Zero(8);
  e[0] = 1;
  EXPECT_NEAR((MakeE8Decoder()->Closest(e) - e).squaredNorm(), 1.0, 1e-12);
}

TEST(DecodersTest, E8MatchesBruteForce) {
  const std::uint64_t seed = 8;
  SCOPED_TRACE(SeedTrace("E8", seed));
  const MatrixXd b = E8Basis();
  const SphereOracle oracle(b);
  const auto dec = MakeE8Decoder();
  std::vector<VectorXd> holes;
  VectorXd e = VectorXd::Zero(8);
  e[0] = 1;
  holes.push_back(e);
  // Points with several nearest lattice points: (1/2, 1/2, 0^6) (0 and
  // (1, 1, 0^6)) and (1/4)^8 (0 and (1/2)^8).
  VectorXd s = VectorXd::Zero(8);
  s[0] = s[1] = 0.5;
  holes.push_back(s);
  holes.push_back(VectorXd::Constant(8, 0.25));
  for (const VectorXd& x : Queries(b, seed, 3000, 3000, holes)) {
    ExpectNearest(oracle, InE8, x, dec->Closest(x), "E8");
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// ---------------------------------------------------------------------------
// Golay code and Leech lattice.

TEST(DecodersTest, GolayCodeIsTheGolayCode) {
  const std::vector<std::uint32_t>& code = internal::GolayCodewords();
  ASSERT_EQ(code.size(), 4096u);
  std::map<int, int> weights;
  for (std::uint32_t c : code) {
    ASSERT_LT(c, 1u << 24);
    ++weights[__builtin_popcount(c)];
  }
  const std::map<int, int> expected = {{0, 1}, {8, 759}, {12, 2576}, {16, 759}, {24, 1}};
  EXPECT_EQ(weights, expected);
  EXPECT_TRUE(std::is_sorted(code.begin(), code.end()));
  EXPECT_EQ(std::adjacent_find(code.begin(), code.end()), code.end());
  // Linear: closed under XOR (so with 4096 words and minimum weight 8 it is
  // a [24, 12, 8] code, unique up to equivalence).
  std::mt19937_64 rng(24);
  for (int t = 0; t < 20000; ++t) {
    const std::uint32_t a = code[rng() % 4096];
    const std::uint32_t b = code[rng() % 4096];
    ASSERT_TRUE(std::binary_search(code.begin(), code.end(), a ^ b));
  }
  const auto& hexacode = internal::HexacodeWords();
  ASSERT_EQ(hexacode.size(), 64u);
  for (std::uint16_t h : hexacode) {
    int weight = 0;
    for (int j = 0; j < 6; ++j) weight += ((h >> (2 * j)) & 3) != 0;
    if (h != 0) {
      EXPECT_GE(weight, 4);  // the hexacode is a [6, 3, 4] code
    }
  }
}

TEST(DecodersTest, LeechBasisIsTheLeechLattice) {
  const MatrixXd b = internal::LeechNaturalBasis();
  for (int j = 0; j < 24; ++j) EXPECT_TRUE(InLeech(b.col(j))) << "column " << j;
  const MatrixXd g = b.transpose() * b;
  for (int i = 0; i < 24; ++i) {
    for (int j = 0; j < 24; ++j) ASSERT_TRUE(IsInteger(g(i, j))) << g(i, j);
    EXPECT_EQ(std::llround(g(i, i)) % 2, 0);  // even
  }
  EXPECT_NEAR(g.determinant(), 1.0, 1e-6);
  // Minimal norm 4 with 196560 minimal vectors (SPLAG ch. 4 sec. 11).
  const SphereOracle oracle(b);
  std::int64_t count = 0;
  std::int64_t below4 = 0;
  oracle.ForEachWithin(VectorXd::Zero(24), 4.0 + 1e-6, [&](const VectorXd& p, double d2) {
    if (d2 < 1e-9) return;
    ++count;
    if (d2 < 4.0 - 1e-6) ++below4;
    if (count % 997 == 0) {
      EXPECT_TRUE(InLeech(p));
    }
  });
  EXPECT_EQ(below4, 0);
  EXPECT_EQ(count, 196560);
}

Lattice LatticeFromNatural(const std::string& name, const MatrixXd& natural, LatticeFamily family);
void ExpectDecoderMatchesOracle(const Lattice& lattice, const MatrixXd& natural,
                                const ClosestPointDecoder& dec, std::uint64_t seed, int num_random,
                                int num_boundary, const std::vector<VectorXd>& natural_holes);

// The cyclic Golay code: generator polynomial 1 + x^2 + x^4 + x^5 + x^6 +
// x^10 + x^11 of length 23, extended by a parity bit (MacWilliams & Sloane
// ch. 2 sec. 6) -- another coordinate order of the same code.
std::vector<std::uint32_t> CyclicGolayCode() {
  const std::uint32_t g = 0b110001110101;  // bits 0, 2, 4, 5, 6, 10, 11
  std::vector<std::uint32_t> rows;
  for (int shift = 0; shift < 12; ++shift) rows.push_back(g << shift);
  std::vector<std::uint32_t> code;
  for (std::uint32_t mask = 0; mask < 4096; ++mask) {
    std::uint32_t w = 0;
    for (int k = 0; k < 12; ++k)
      if ((mask >> k) & 1) w ^= rows[k];
    if (__builtin_popcount(w) % 2 == 1) w |= 1u << 23;
    code.push_back(w);
  }
  return code;
}

std::uint32_t Permute(std::uint32_t c, const std::vector<int>& perm) {
  std::uint32_t out = 0;
  for (int i = 0; i < 24; ++i)
    if ((c >> i) & 1) out |= 1u << perm[i];
  return out;
}

TEST(DecodersTest, GolayIsomorphismFindsCoordinatePermutations) {
  const std::vector<std::uint32_t>& mog = internal::GolayCodewords();
  std::vector<std::vector<std::uint32_t>> codes = {CyclicGolayCode()};
  std::mt19937_64 rng(123);
  for (int t = 0; t < 3; ++t) {
    std::vector<int> shuffle(24);
    for (int i = 0; i < 24; ++i) shuffle[i] = i;
    std::shuffle(shuffle.begin(), shuffle.end(), rng);
    std::vector<std::uint32_t> c;
    for (std::uint32_t w : mog) c.push_back(Permute(w, shuffle));
    codes.push_back(c);
  }
  for (const auto& code : codes) {
    const std::vector<int> perm = internal::GolayIsomorphism(code);
    ASSERT_EQ(perm.size(), 24u);
    for (std::uint32_t w : code)
      ASSERT_TRUE(std::binary_search(mog.begin(), mog.end(), Permute(w, perm)));
  }
  // Not a Golay code: a [24, 12] code with words of weight 2.
  std::vector<std::uint32_t> bad;
  for (std::uint32_t mask = 0; mask < 4096; ++mask) {
    std::uint32_t w = 0;
    for (int k = 0; k < 12; ++k)
      if ((mask >> k) & 1) w |= 3u << (2 * k);
    bad.push_back(w);
  }
  EXPECT_TRUE(internal::GolayIsomorphism(bad).empty());
  EXPECT_TRUE(internal::GolayIsomorphism({0, 1, 2}).empty());
}

TEST(DecodersTest, MakeDecoderHandlesLeechInOtherCoordinates) {
  // The MOG Leech basis with its coordinates shuffled is the Leech lattice
  // of a permuted Golay code: MakeDecoder must still use the fast decoder.
  std::mt19937_64 rng(4242);
  std::vector<int> shuffle(24);
  for (int i = 0; i < 24; ++i) shuffle[i] = i;
  std::shuffle(shuffle.begin(), shuffle.end(), rng);
  const MatrixXd b = internal::LeechNaturalBasis();
  MatrixXd permuted(24, 24);
  for (int i = 0; i < 24; ++i) permuted.row(shuffle[i]) = b.row(i);
  const Lattice lattice = LatticeFromNatural("Leech-shuffled", permuted, LatticeFamily::kLeech);
  const auto dec = MakeDecoder(lattice);
  EXPECT_EQ(dec->name(), "Leech-hexacode");
  ExpectDecoderMatchesOracle(lattice, permuted, *dec, 4242, 30, 30, {});
}

// Coset oracle: the minimum over all (m, c) of the exact nearest point of
// m 1 + 2c + 4{y : sum y = m mod 2}, i.e. a D-type decode per coset.
VectorXd LeechCosetOracle(const VectorXd& x) {
  const double sqrt8 = std::sqrt(8.0);
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_point(24);
  for (int m = 0; m < 2; ++m) {
    for (std::uint32_t c : internal::GolayCodewords()) {
      double cost = 0.0;
      int parity = 0;
      double flip_cost = std::numeric_limits<double>::infinity();
      int flip = 0;
      double pt[24];
      for (int i = 0; i < 24; ++i) {
        const double t = x[i] * sqrt8;
        const double r = m + 2.0 * ((c >> i) & 1);
        const double k = std::round((t - r) / 4);
        pt[i] = r + 4 * k;
        const double e = t - pt[i];
        cost += e * e;
        parity ^= static_cast<int>(std::llabs(std::llround(k)) & 1);
        const double other = t >= pt[i] ? pt[i] + 4 : pt[i] - 4;
        const double extra = (t - other) * (t - other) - e * e;
        if (extra < flip_cost) {
          flip_cost = extra;
          flip = i;
        }
      }
      if (parity != m) {
        cost += flip_cost;
        const double t = x[flip] * sqrt8;
        pt[flip] += t >= pt[flip] ? 4 : -4;
      }
      if (cost < best) {
        best = cost;
        for (int i = 0; i < 24; ++i) best_point[i] = pt[i] / sqrt8;
      }
    }
  }
  return best_point;
}

std::vector<VectorXd> LeechHoles() {
  const double s = 1.0 / std::sqrt(8.0);
  std::vector<VectorXd> holes;
  // v/2 for v = (8, 0^23)/sqrt8 of norm 8: a deep hole (squared distance 2 =
  // rho^2; SPLAG ch. 23) -- no lattice point w has w.v > |w|^2 since inner
  // products are integers, |w.v| <= |w| |v| and min norm is 4.
  VectorXd h = VectorXd::Zero(24);
  h[0] = 4 * s;
  holes.push_back(h);
  // Half of the norm-8 vector (2^16, 0^8)/sqrt8 (a 16-set of the code)...
  const std::vector<std::uint32_t>& code = internal::GolayCodewords();
  for (std::uint32_t c : code) {
    if (__builtin_popcount(c) == 16) {
      VectorXd g(24);
      for (int i = 0; i < 24; ++i) g[i] = ((c >> i) & 1) * s;
      holes.push_back(g);
      break;
    }
  }
  // ... and of the norm-8 vector (-3, 1^23)/sqrt8 + (0, 4, -4, 0^21)/sqrt8
  // (two orthogonal minimal vectors).
  VectorXd o = VectorXd::Constant(24, 0.5 * s);
  o[0] = -1.5 * s;
  o[1] = 2.5 * s;
  o[2] = -1.5 * s;
  holes.push_back(o);
  // Midpoint of a minimal vector (4, 4, 0^22)/sqrt8 and 0: a boundary point.
  VectorXd mid = VectorXd::Zero(24);
  mid[0] = mid[1] = 2 * s;
  holes.push_back(mid);
  return holes;
}

TEST(DecodersTest, LeechDeepHoles) {
  const auto dec = MakeLeechDecoder();
  for (const VectorXd& h : LeechHoles()) {
    const VectorXd q = dec->Closest(h);
    EXPECT_TRUE(InLeech(q));
    EXPECT_NEAR((h - q).squaredNorm(), (h - LeechCosetOracle(h)).squaredNorm(), 1e-9);
  }
  for (int k = 0; k < 3; ++k) {
    const VectorXd h = LeechHoles()[k];
    EXPECT_NEAR((h - dec->Closest(h)).squaredNorm(), 2.0, 1e-12) << "hole " << k;
  }
}

TEST(DecodersTest, LeechMatchesCosetOracle) {
  const std::uint64_t seed = 24;
  SCOPED_TRACE(SeedTrace("Leech", seed));
  const MatrixXd b = internal::LeechNaturalBasis();
  const auto dec = MakeLeechDecoder();
  for (const VectorXd& x : Queries(b, seed, 400, 400, LeechHoles())) {
    const VectorXd q = dec->Closest(x);
    ASSERT_TRUE(InLeech(q)) << x.transpose();
    const VectorXd r = LeechCosetOracle(x);
    ASSERT_TRUE(InLeech(r));
    ASSERT_LE((x - q).squaredNorm(), (x - r).squaredNorm() + 1e-9) << x.transpose();
  }
}

TEST(DecodersTest, LeechMatchesSphereOracle) {
  const std::uint64_t seed = 2424;
  SCOPED_TRACE(SeedTrace("Leech", seed));
  const MatrixXd b = internal::LeechNaturalBasis();
  const SphereOracle oracle(b);
  const auto dec = MakeLeechDecoder();
  for (const VectorXd& x : Queries(b, seed, 40, 40, LeechHoles())) {
    ExpectNearest(oracle, InLeech, x, dec->Closest(x), "Leech");
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// ---------------------------------------------------------------------------
// Generic decoder and MakeDecoder.

Lattice LatticeFromNatural(const std::string& name, const MatrixXd& natural, LatticeFamily family) {
  Lattice lattice(name, MatrixXd(natural.transpose() * natural));
  lattice.set_natural_embedding(family, natural);
  return lattice;
}

// Queries in the Cholesky frame of `lattice` via its natural embedding.
void ExpectDecoderMatchesOracle(const Lattice& lattice, const MatrixXd& natural,
                                const ClosestPointDecoder& dec, std::uint64_t seed, int num_random,
                                int num_boundary, const std::vector<VectorXd>& natural_holes) {
  const SphereOracle oracle(natural);
  // Membership: coefficients in the (well-conditioned) LLL-reduced basis of
  // the oracle are integers, up to rounding; a non-lattice point is off by a
  // sizeable fraction.
  const MatrixXd& reduced = oracle.basis();
  const MatrixXd pinv = (reduced.transpose() * reduced).ldlt().solve(reduced.transpose());
  auto member = [&](const VectorXd& y) {
    const VectorXd c = pinv * y;
    for (int i = 0; i < c.size(); ++i)
      if (std::fabs(c[i] - std::round(c[i])) > 1e-6) return false;
    return (reduced * c - y).norm() < 1e-8 * std::max(1.0, y.norm());
  };
  for (const VectorXd& y : Queries(natural, seed, num_random, num_boundary, natural_holes)) {
    const VectorXd x = lattice.FromNatural(y);
    const VectorXd q = lattice.ToNatural(dec.Closest(x));
    // Distances are frame-independent; compare in natural coordinates
    // (the query projected onto the lattice's span).
    const VectorXd yp = lattice.ToNatural(x);
    ExpectNearest(oracle, member, yp, q, dec.name() + " on " + lattice.name());
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(DecodersTest, GenericMatchesBruteForceOnRandomLattices) {
  for (int n = 1; n <= 8; ++n) {
    for (int trial = 0; trial < 4; ++trial) {
      const std::uint64_t seed = 100 * n + trial;
      SCOPED_TRACE(SeedTrace("random lattice n=" + std::to_string(n), seed));
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> g(0.0, 1.0);
      MatrixXd b(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) b(i, j) = g(rng);
      // Skew the basis (a unimodular mix) so LLL has work to do.
      for (int j = 1; j < n; ++j) b.col(j) += 3.0 * b.col(j - 1);
      const Lattice lattice = LatticeFromNatural("random", b, LatticeFamily::kGeneric);
      const auto dec = MakeGenericDecoder(lattice);
      EXPECT_EQ(dec->name(), "generic");
      ExpectDecoderMatchesOracle(lattice, b, *dec, seed, 200, 100, {});
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(DecodersTest, GenericMatchesFastDecoders) {
  const std::uint64_t seed = 77;
  SCOPED_TRACE(SeedTrace("generic vs fast", seed));
  struct Case {
    Lattice lattice;
    std::unique_ptr<ClosestPointDecoder> fast;
    int queries;
  };
  std::vector<Case> cases;
  cases.push_back(
      {LatticeFromNatural("E8", E8Basis(), LatticeFamily::kGeneric), MakeE8Decoder(), 500});
  for (int n : {2, 5, 12, 24}) {
    cases.push_back({LatticeFromNatural("An*", AnStarBasis(n), LatticeFamily::kGeneric),
                     MakeAnStarDecoder(n), 200});
    cases.push_back(
        {LatticeFromNatural("Dn", DnBasis(n), LatticeFamily::kGeneric), MakeDnDecoder(n), 100});
  }
  cases.push_back(
      {LatticeFromNatural("Leech", internal::LeechNaturalBasis(), LatticeFamily::kGeneric),
       MakeLeechDecoder(), 200});
  std::mt19937_64 rng(seed);
  for (const Case& c : cases) {
    const auto generic = MakeGenericDecoder(c.lattice);
    const int m = c.fast->dim();
    std::uniform_real_distribution<double> uni(-5.0, 5.0);
    for (int t = 0; t < c.queries; ++t) {
      VectorXd y(m);
      for (int i = 0; i < m; ++i) y[i] = uni(rng);
      const VectorXd yp = c.lattice.ToNatural(c.lattice.FromNatural(y));
      const VectorXd a = c.lattice.ToNatural(generic->Closest(c.lattice.FromNatural(y)));
      const VectorXd f = c.fast->Closest(y);
      ASSERT_NEAR((yp - a).squaredNorm(), (yp - f).squaredNorm(), 1e-9)
          << c.lattice.name() << " dim " << m << " y = " << y.transpose();
    }
  }
}

TEST(DecodersTest, MakeDecoderPicksTheFamilyDecoder) {
  const std::uint64_t seed = 5;
  struct Case {
    Lattice lattice;
    MatrixXd natural;
    std::string expected_name;
  };
  std::vector<Case> cases;
  cases.push_back({LatticeFromNatural("Z7", ZnBasis(7), LatticeFamily::kZn), ZnBasis(7), "Zn"});
  cases.push_back({LatticeFromNatural("D6", DnBasis(6), LatticeFamily::kDn), DnBasis(6), "Dn"});
  cases.push_back(
      {LatticeFromNatural("D5*", DnStarBasis(5), LatticeFamily::kDnStar), DnStarBasis(5), "Dn*"});
  cases.push_back({LatticeFromNatural("A6", AnBasis(6), LatticeFamily::kAn), AnBasis(6), "An"});
  cases.push_back(
      {LatticeFromNatural("A9*", AnStarBasis(9), LatticeFamily::kAnStar), AnStarBasis(9), "An*"});
  cases.push_back({LatticeFromNatural("E8", E8Basis(), LatticeFamily::kE8), E8Basis(), "E8"});
  cases.push_back(
      {LatticeFromNatural("Leech", internal::LeechNaturalBasis(), LatticeFamily::kLeech),
       internal::LeechNaturalBasis(), "Leech-hexacode"});
  // A family tag that does not fit the basis (Z^4 scaled by 2 claiming to be
  // Z^4) must fall back to the generic decoder, not give wrong answers.
  cases.push_back({LatticeFromNatural("2Z4", 2.0 * ZnBasis(4), LatticeFamily::kZn),
                   2.0 * ZnBasis(4), "generic"});
  for (const Case& c : cases) {
    SCOPED_TRACE(SeedTrace(c.lattice.name(), seed));
    const auto dec = MakeDecoder(c.lattice);
    EXPECT_EQ(dec->name(), c.expected_name);
    EXPECT_EQ(dec->dim(), c.lattice.dim());
    ExpectDecoderMatchesOracle(c.lattice, c.natural, *dec, seed, 100, 100, {});
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(DecodersTest, MakeDecoderOnConstructions) {
  // The constructions module's lattices (built independently, with its own
  // Golay code for Leech) get their fast decoders and agree with generic.
  std::vector<std::pair<Lattice, std::string>> cases;
  cases.emplace_back(MakeE8(), "E8");
  cases.emplace_back(MakeAnStar(24), "An*");
  cases.emplace_back(MakeAn(7), "An");
  cases.emplace_back(MakeDn(9), "Dn");
  cases.emplace_back(MakeDnStar(9), "Dn*");
  cases.emplace_back(MakeZn(3), "Zn");
  cases.emplace_back(MakeLeech(), "Leech-hexacode");
  std::mt19937_64 rng(31);
  for (const auto& [lattice, expected] : cases) {
    const auto dec = MakeDecoder(lattice);
    EXPECT_EQ(dec->name(), expected) << lattice.name();
    const auto generic = MakeGenericDecoder(lattice);
    std::normal_distribution<double> g(0.0, 3.0);
    for (int t = 0; t < 100; ++t) {
      VectorXd x(lattice.dim());
      for (int i = 0; i < x.size(); ++i) x[i] = g(rng);
      const VectorXd a = dec->Closest(x);
      const VectorXd b = generic->Closest(x);
      ASSERT_NEAR((x - a).squaredNorm(), (x - b).squaredNorm(), 1e-9) << lattice.name();
      // a is a lattice point: integral coefficients.
      ASSERT_TRUE(InZn(lattice.Coefficients(a))) << lattice.name();
    }
  }
}

// Far from the origin (|x| ~ 5e13, near the 2^46 limit) the decoders stay
// exact up to the rounding of x itself: the nearest point to B k + y is
// B k + (the nearest point to y), so the distances agree. The Leech decoder
// once returned points 0.15 covering radii too far there (its frame change
// and scaling by sqrt 8 lost the low bits of x); the generic decoder of
// Lambda23* 0.7.
TEST(DecodersTest, FarFromTheOriginTheDistanceIsTranslationInvariant) {
  std::vector<Lattice> cases;
  cases.push_back(MakeLeech());
  cases.push_back(MakeLambda23Star());
  cases.push_back(MakeE8());
  cases.push_back(MakeAnStar(24));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 2.0);
  for (const Lattice& lattice : cases) {
    const auto dec = MakeDecoder(lattice);
    const int n = lattice.dim();
    // Coefficients that put B k about 5e13 out, B's diagonal being O(1).
    const VectorXd k = (lattice.basis().triangularView<Eigen::Upper>().solve(
                            VectorXd::Constant(n, 5e13 / std::sqrt(n))))
                           .array()
                           .round()
                           .matrix();
    for (int t = 0; t < 40; ++t) {
      VectorXd y(n);
      for (int i = 0; i < n; ++i) y[i] = g(rng);
      const VectorXd x = lattice.basis() * k + y;
      const double far = (x - dec->Closest(x)).norm();
      const double near = (y - dec->Closest(y)).norm();
      // x is y moved by B k up to the rounding of x (ulp 2^-8 at 5e13, over
      // n coordinates): well below the old errors of 0.2 and more.
      ASSERT_NEAR(far, near, 0.05) << lattice.name() << " at |x| = " << x.norm();
    }
  }
}

TEST(DecodersTest, MisuseThrows) {
  EXPECT_THROW(MakeZnDecoder(0), InvalidArgumentError);
  EXPECT_THROW(MakeDnDecoder(1), InvalidArgumentError);
  EXPECT_THROW(MakeDnStarDecoder(1), InvalidArgumentError);
  EXPECT_THROW(MakeAnDecoder(0), InvalidArgumentError);
  EXPECT_THROW(MakeAnStarDecoder(-3), InvalidArgumentError);
  const auto e8 = MakeE8Decoder();
  EXPECT_THROW(e8->Closest(VectorXd::Zero(7)), InvalidArgumentError);
  VectorXd nan = VectorXd::Zero(8);
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(e8->Closest(nan), InvalidArgumentError);
  VectorXd inf = VectorXd::Zero(8);
  inf[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(e8->Closest(inf), InvalidArgumentError);
  try {
    MakeLeechDecoder()->Closest(VectorXd::Zero(23));
    FAIL() << "no throw";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("23"), std::string::npos) << e.what();
  }
  const Lattice z2("Z2", MatrixXd(MatrixXd::Identity(2, 2)));
  EXPECT_THROW(MakeGenericDecoder(z2)->Closest(VectorXd::Zero(3)), InvalidArgumentError);
}

}  // namespace decoders_test
}  // namespace spherecover
