// Copyright 2026 The spherecover Authors.
// Tests of LLL, short-vector enumeration and the shortest vector.
//
// Oracles are independent of the code under test: Gram matrices written from
// Dynkin diagrams, kissing numbers and theta-series coefficients from Conway
// & Sloane, SPLAG (ch. 4, Table 4.?; ch. 1, Table 1.2), and brute-force
// enumeration over a coefficient box that provably contains every short
// vector.
#include "spherecover/lattice/enumeration.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lattice/dynkin_grams.h"
#include "spherecover/core/error.h"
#include "spherecover/core/rational.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace enumeration_test {

using testing_grams::AnGram;
using testing_grams::Cartan;
using testing_grams::DnGram;
using testing_grams::EnGram;

ShortVectorOptions Options(std::int64_t max_vectors, bool modulo_sign = true) {
  ShortVectorOptions o;
  o.max_vectors = max_vectors;
  o.modulo_sign = modulo_sign;
  return o;
}

Lattice Zn(int n) { return Lattice("Z" + std::to_string(n), RationalMatrix::Identity(n)); }

Rational ExactNormOf(const RationalMatrix& g, const IntVector& c) {
  Rational s(0);
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) s += g(i, j) * Rational(c[i] * c[j]);
  return s;
}

TEST(EnumerationTest, CartanDeterminantsMatchTheClassification) {
  // SPLAG ch. 4: det A_n = n + 1, det D_n = 4, det E6 = 3, E7 = 2, E8 = 1.
  EXPECT_EQ(Determinant(AnGram(5)), Rational(6));
  EXPECT_EQ(Determinant(DnGram(4)), Rational(4));
  EXPECT_EQ(Determinant(DnGram(7)), Rational(4));
  EXPECT_EQ(Determinant(EnGram(6)), Rational(3));
  EXPECT_EQ(Determinant(EnGram(7)), Rational(2));
  EXPECT_EQ(Determinant(EnGram(8)), Rational(1));
}

TEST(EnumerationTest, KissingNumbersOfRootLattices) {
  // Minimal vectors = roots: |A_n| = n(n+1), |D_n| = 2n(n-1), E6 72, E7 126,
  // E8 240 (SPLAG ch. 4, secs. 6.1, 7.1, 8.1; Table 1.2).
  struct Case {
    Lattice lattice;
    std::size_t pairs;
  };
  std::vector<Case> cases = {
      {Lattice("A2", AnGram(2)), 3},   {Lattice("A5", AnGram(5)), 15},
      {Lattice("D4", DnGram(4)), 12},  {Lattice("D5", DnGram(5)), 20},
      {Lattice("E6", EnGram(6)), 36},  {Lattice("E7", EnGram(7)), 63},
      {Lattice("E8", EnGram(8)), 120},
  };
  for (const Case& c : cases) {
    const auto v = ShortVectors(c.lattice, 2.0);
    EXPECT_EQ(v.size(), c.pairs) << c.lattice.name();
    for (const IntVector& x : v) {
      EXPECT_EQ(ExactNormOf(*c.lattice.exact_gram(), x), Rational(2)) << c.lattice.name();
    }
    const ShortestVector s = FindShortestVector(c.lattice);
    ASSERT_TRUE(s.exact_norm.has_value());
    EXPECT_EQ(*s.exact_norm, Rational(2)) << c.lattice.name();
    EXPECT_DOUBLE_EQ(s.norm, 2.0);
    EXPECT_EQ(ExactNormOf(*c.lattice.exact_gram(), s.coefficients), Rational(2));
  }
}

TEST(EnumerationTest, E8ThetaSeries) {
  // Theta_E8 = 1 + 240 q^2 + 2160 q^4 + 6720 q^6 + ... (SPLAG ch. 4, eq. (112)).
  const Lattice e8("E8", EnGram(8));
  ShortVectorOptions both;
  both.modulo_sign = false;
  const auto v = ShortVectors(e8, 6.0, both);
  std::size_t n2 = 0, n4 = 0, n6 = 0;
  for (const IntVector& x : v) {
    const Rational r = ExactNormOf(*e8.exact_gram(), x);
    n2 += r == Rational(2);
    n4 += r == Rational(4);
    n6 += r == Rational(6);
  }
  EXPECT_EQ(n2, 240u);
  EXPECT_EQ(n4, 2160u);
  EXPECT_EQ(n6, 6720u);
  EXPECT_EQ(v.size(), 240u + 2160u + 6720u);
  // Sorted by norm, and c, -c adjacent with the canonical sign first.
  for (std::size_t i = 0; i + 1 < v.size(); i += 2) {
    EXPECT_EQ(v[i], IntVector(-v[i + 1]));
  }
  for (std::size_t i = 1; i < v.size(); ++i) {
    EXPECT_LE(ExactNormOf(*e8.exact_gram(), v[i - 1]), ExactNormOf(*e8.exact_gram(), v[i]));
  }
}

TEST(EnumerationTest, ZnShells) {
  // r_3(1) = 6, r_3(2) = 12, r_3(3) = 8 (sums of three squares).
  const auto v = ShortVectors(Zn(3), 3.0, Options(1000, false));
  EXPECT_EQ(v.size(), 26u);
  EXPECT_EQ(ShortVectors(Zn(3), 0.999).size(), 0u);
  EXPECT_EQ(ShortVectors(Zn(3), 0.0).size(), 0u);
}

TEST(EnumerationTest, AnStarMinimalNormIsExact) {
  // A_n* = dual of A_n (Gram = inverse Cartan matrix): minimal norm n/(n+1),
  // 2(n+1) minimal vectors (SPLAG ch. 4, sec. 6.6).
  for (int n = 2; n <= 8; ++n) {
    const Lattice lat("A" + std::to_string(n) + "*", Inverse(AnGram(n)));
    const ShortestVector s = FindShortestVector(lat);
    ASSERT_TRUE(s.exact_norm.has_value());
    EXPECT_EQ(*s.exact_norm, Rational(n, n + 1)) << "n = " << n;
    // The double nearest to n/(n+1) must admit the exact norm n/(n+1).
    const double bound = static_cast<double>(n) / (n + 1);
    EXPECT_EQ(ShortVectors(lat, bound).size(), static_cast<std::size_t>(n + 1)) << "n = " << n;
    EXPECT_EQ(ShortVectors(lat, Rational(n, n + 1)).size(), static_cast<std::size_t>(n + 1));
    // Just below, exactly: nothing.
    EXPECT_EQ(ShortVectors(lat, Rational(n, n + 1) - Rational(1, 1000000)).size(), 0u);
  }
}

TEST(EnumerationTest, DnStarMinimalVectors) {
  // D_n* = Z^n u (Z^n + (1/2)^n): minimal norm 1 for n >= 4 with 2n vectors
  // for n > 4 and 24 for n = 4 (the 8 +-e_i and 16 (+-1/2)^4).
  const Lattice d4s("D4*", Inverse(DnGram(4)));
  EXPECT_EQ(ShortVectors(d4s, Rational(1)).size(), 12u);
  const Lattice d6s("D6*", Inverse(DnGram(6)));
  EXPECT_EQ(ShortVectors(d6s, Rational(1)).size(), 6u);
  EXPECT_EQ(*FindShortestVector(d6s).exact_norm, Rational(1));
}

TEST(EnumerationTest, SkewedBasisOfZ3) {
  // B = U0 with U0 unimodular and badly skewed: the lattice is Z^3.
  Eigen::Matrix3d u0;
  u0 << 1, 13, 95, 0, 1, 11, 0, 0, 1;
  Eigen::Matrix3d u1;
  u1 << 1, 0, 0, 8, 1, 0, 61, 7, 1;
  const Eigen::Matrix3d b = u0 * u1;
  // Badly skewed (condition number of the Gram matrix above 1e8), yet still
  // within what the double Cholesky of Lattice accepts.
  ASSERT_GT(b.jacobiSvd().singularValues()(0) / b.jacobiSvd().singularValues()(2), 1e4);
  RationalMatrix g(3, 3);
  const Eigen::Matrix3d gd = b.transpose() * b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g(i, j) = Rational(static_cast<std::int64_t>(gd(i, j)));
  const Lattice lat("skewed Z3", g);
  const ShortestVector s = FindShortestVector(lat);
  EXPECT_EQ(*s.exact_norm, Rational(1));
  EXPECT_EQ(ExactNormOf(g, s.coefficients), Rational(1));
  EXPECT_EQ(ShortVectors(lat, 1.0).size(), 3u);
  EXPECT_EQ(ShortVectors(lat, 2.0).size(), 9u);

  // The floating version of the same lattice.
  const Lattice latf("skewed Z3 (floating)", gd);
  const ShortestVector sf = FindShortestVector(latf);
  EXPECT_FALSE(sf.exact_norm.has_value());
  EXPECT_NEAR(sf.norm, 1.0, 1e-6);
  EXPECT_EQ(ShortVectors(latf, 2.0).size(), 9u);
}

// Independent check of LLL-reducedness from the reduced Gram matrix.
void ExpectLllReduced(const Eigen::MatrixXd& gram, const IntMatrix& u, double delta) {
  const int n = static_cast<int>(gram.rows());
  // Unimodular: exact determinant +-1.
  RationalMatrix ur(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) ur(i, j) = Rational(u(i, j));
  const Rational det = Determinant(ur);
  EXPECT_TRUE(det == Rational(1) || det == Rational(-1)) << det.ToString();
  const Eigen::MatrixXd ud = u.cast<double>();
  const Eigen::MatrixXd h = ud.transpose() * gram * ud;
  // Gram-Schmidt from the Cholesky factor: h = R'R, mu_ij = R_ji / R_jj.
  const Eigen::MatrixXd r = Eigen::LLT<Eigen::MatrixXd>(h).matrixU();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j) EXPECT_LE(std::fabs(r(j, i) / r(j, j)), 0.51) << i << "," << j;
  for (int k = 1; k < n; ++k) {
    const double m = r(k - 1, k) / r(k - 1, k - 1);
    EXPECT_GE(r(k, k) * r(k, k), (delta - m * m) * r(k - 1, k - 1) * r(k - 1, k - 1) * (1 - 1e-9));
  }
}

TEST(EnumerationTest, LllReducesRandomBases) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 7;
    Eigen::MatrixXd b(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        b(i, j) = static_cast<double>(static_cast<int>(rng() % 2001) - 1000);
    if (std::fabs(b.determinant()) < 1) continue;
    const Eigen::MatrixXd g = b.transpose() * b;
    const IntMatrix u = LllReduce(g);
    ExpectLllReduced(g, u, 0.99);
    const IntMatrix u2 = LllReduce(g, 0.75);
    ExpectLllReduced(g, u2, 0.75);
  }
}

TEST(EnumerationTest, MatchesBruteForceOnRandomLattices) {
  // Brute force over the box |c_i| <= sqrt(bound (G^-1)_ii), which contains
  // every c with c'Gc <= bound (Cauchy-Schwarz in the G inner product).
  std::mt19937_64 rng(777);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 2 + trial % 3;
    Eigen::MatrixXd b(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) b(i, j) = static_cast<double>(static_cast<int>(rng() % 11) - 5);
    if (std::fabs(b.determinant()) < 0.5) continue;
    const Eigen::MatrixXd gd = b.transpose() * b;
    RationalMatrix g(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        g(i, j) = Rational(static_cast<std::int64_t>(std::llround(gd(i, j))));
    const Lattice lat("random", g);
    const double bound = 2.0 * gd.diagonal().minCoeff();
    const Eigen::MatrixXd ginv = gd.inverse();
    std::vector<std::int64_t> box(n);
    for (int i = 0; i < n; ++i)
      box[i] = static_cast<std::int64_t>(std::floor(std::sqrt(bound * ginv(i, i)) + 1e-9));
    std::set<std::vector<std::int64_t>> expected;
    IntVector c = IntVector::Zero(n);
    for (int i = 0; i < n; ++i) c[i] = -box[i];
    while (true) {
      if (!c.isZero()) {
        const Rational norm = ExactNormOf(g, c);
        if (norm <= Rational(static_cast<std::int64_t>(bound)))
          expected.insert({c.data(), c.data() + n});
      }
      int i = 0;
      while (i < n && c[i] == box[i]) {
        c[i] = -box[i];
        ++i;
      }
      if (i == n) break;
      ++c[i];
    }
    std::set<std::vector<std::int64_t>> got;
    for (const IntVector& v : ShortVectors(lat, bound, Options(100000, false))) {
      got.insert({v.data(), v.data() + n});
    }
    EXPECT_EQ(got, expected) << "trial " << trial;
    // The shortest vector agrees with the brute-force minimum.
    Rational min_norm(1000000000);
    for (const auto& e : expected) {
      min_norm = std::min(min_norm, ExactNormOf(g, Eigen::Map<const IntVector>(e.data(), n)));
    }
    if (!expected.empty()) {
      EXPECT_EQ(*FindShortestVector(lat).exact_norm, min_norm);
    }
  }
}

TEST(EnumerationTest, FloatingE8) {
  Eigen::MatrixXd g(8, 8);
  const RationalMatrix e8 = EnGram(8);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) g(i, j) = e8(i, j).ToDouble();
  // Scale by an irrational-ish factor so that nothing is an exact integer.
  const Lattice lat("E8 (floating, scaled)", g * M_PI);
  EXPECT_EQ(ShortVectors(lat, 2.0 * M_PI).size(), 120u);
  EXPECT_NEAR(FindShortestVector(lat).norm, 2 * M_PI, 1e-9);
}

TEST(EnumerationTest, RejectsMisuse) {
  const Lattice e8("E8", EnGram(8));
  EXPECT_THROW(ShortVectors(e8, -1.0), InvalidArgumentError);
  EXPECT_THROW(ShortVectors(e8, std::nan("")), InvalidArgumentError);
  EXPECT_THROW(ShortVectors(e8, Rational(-1)), InvalidArgumentError);
  EXPECT_THROW(ShortVectors(e8, 4.0, Options(100)), InvalidArgumentError);
  EXPECT_THROW(ShortVectors(e8, 4.0, Options(0)), InvalidArgumentError);
  EXPECT_THROW(LllReduce(Eigen::MatrixXd::Identity(3, 3), 0.25), InvalidArgumentError);
  EXPECT_THROW(LllReduce(Eigen::MatrixXd::Identity(3, 3), 1.01), InvalidArgumentError);
  EXPECT_THROW(LllReduce(Eigen::MatrixXd::Identity(3, 2)), InvalidArgumentError);
  EXPECT_THROW(LllReduce(-Eigen::MatrixXd::Identity(3, 3)), InvalidArgumentError);
  try {
    ShortVectors(e8, 4.0, Options(100));
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("max_vectors = 100"), std::string::npos) << e.what();
  }
}

TEST(ShortVectorOptions, DefaultsAreValidAndABadFieldIsNamed) {
  std::string why;
  EXPECT_TRUE(ShortVectorOptions{}.IsValid(&why)) << why;
  ShortVectorOptions o;
  o.max_vectors = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_vectors must be >= 1, got 0"), std::string::npos) << why;
}

}  // namespace enumeration_test
}  // namespace spherecover
