// Copyright 2026 The spherecover Authors.
#include "spherecover/core/rational.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "spherecover/core/error.h"

namespace spherecover {
namespace rational_test {

TEST(RationalTest, ParsesFractionsAndDecimalsExactly) {
  EXPECT_EQ(Rational::Parse("-1/3"), Rational(-1, 3));
  EXPECT_EQ(Rational::Parse("2/-4"), Rational(-1, 2));
  EXPECT_EQ(Rational::Parse("0.1"), Rational(1, 10));
  EXPECT_EQ(Rational::Parse("-2.5e-3"), Rational(-1, 400));
  EXPECT_EQ(Rational::Parse("7"), Rational(7));
  EXPECT_EQ(Rational::Parse(Rational(-22, 7).ToString()), Rational(-22, 7));
}

TEST(RationalTest, RejectsMalformedText) {
  for (const char* bad : {"", "abc", "1/0", "1/", "/2", "1.2.3", "nan", "inf", "1e", "--1"}) {
    EXPECT_THROW(Rational::Parse(bad), InvalidArgumentError) << "input: '" << bad << "'";
  }
}

TEST(RationalTest, ArithmeticAndOrder) {
  const Rational a(1, 3), b(1, 6);
  EXPECT_EQ(a + b, Rational(1, 2));
  EXPECT_EQ(a - b, Rational(1, 6));
  EXPECT_EQ(a * b, Rational(1, 18));
  EXPECT_EQ(a / b, Rational(2));
  EXPECT_LT(b, a);
  EXPECT_THROW(a / Rational(0), InvalidArgumentError);
}

TEST(RationalTest, OverflowIsDetectedNotWrapped) {
  const Rational big(std::int64_t{1} << 62);
  EXPECT_THROW(big * big, OverflowError);
}

// Found by the lattice-file fuzzer: an exponent near LONG_MIN overflowed the
// exponent sum and reached GMP as 10^(2^63), which aborts the process.
TEST(RationalTest, HugeExponentsAreAnErrorNotAnAbort) {
  EXPECT_THROW(Rational::Parse("1e-9223372036854775808"), OverflowError);
  EXPECT_THROW(Rational::Parse("1.5e-9223372036854775808"), OverflowError);
  EXPECT_THROW(Rational::Parse("1e9223372036854775807"), OverflowError);
  EXPECT_THROW(Rational::Parse("1e1000001"), OverflowError);
  EXPECT_EQ(Rational::Parse("25e-2"), Rational(1, 4));
}

TEST(RationalMatrixTest, DeterminantInverseDefiniteness) {
  // Gram matrix of A2 (min norm 2): det 3.
  RationalMatrix g(2, 2);
  g(0, 0) = 2;
  g(0, 1) = -1;
  g(1, 0) = -1;
  g(1, 1) = 2;
  EXPECT_EQ(Determinant(g), Rational(3));
  const RationalMatrix inv = Inverse(g);
  EXPECT_EQ(inv(0, 0), Rational(2, 3));
  EXPECT_EQ(inv(0, 1), Rational(1, 3));
  EXPECT_EQ(g * inv, RationalMatrix::Identity(2));
  EXPECT_TRUE(IsPositiveDefinite(g));
  g(0, 1) = g(1, 0) = 2;  // det 0 - 4 < 0
  EXPECT_FALSE(IsPositiveDefinite(g));
  g(0, 1) = 3;
  EXPECT_FALSE(IsPositiveDefinite(g));  // not symmetric
}

// The fraction-free determinant and definiteness test against independent
// oracles: the Leibniz sum over permutations (exact, in Rational) for random
// rational 4 x 4 matrices with zero leading entries (row swaps needed), and
// Sylvester's criterion evaluated by that sum for random symmetric ones.
Rational Leibniz(const RationalMatrix& a, int n) {
  std::vector<int> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = i;
  Rational det(0);
  do {
    int inversions = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        inversions += p[static_cast<std::size_t>(i)] > p[static_cast<std::size_t>(j)];
    Rational term(inversions % 2 == 0 ? 1 : -1);
    for (int i = 0; i < n; ++i) term = term * a(i, p[static_cast<std::size_t>(i)]);
    det = det + term;
  } while (std::next_permutation(p.begin(), p.end()));
  return det;
}

TEST(RationalMatrixTest, DeterminantAndDefinitenessMatchLeibniz) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> num(-6, 6), den(1, 5);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 4;
    RationalMatrix a(n, n), s(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = Rational(num(rng), den(rng));
    if (trial % 3 == 0) a(0, 0) = Rational(0);  // forces a row swap
    EXPECT_EQ(Determinant(a), Leibniz(a, n)) << "trial " << trial;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) s(i, j) = s(j, i) = Rational(num(rng), den(rng));
    if (trial % 2 == 0) {
      for (int i = 0; i < n; ++i) s(i, i) = s(i, i) + Rational(20);  // mostly definite
    }
    bool minors_positive = true;
    for (int k = 1; k <= n; ++k) {
      RationalMatrix lead(k, k);
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) lead(i, j) = s(i, j);
      minors_positive = minors_positive && Leibniz(lead, k) > Rational(0);
    }
    EXPECT_EQ(IsPositiveDefinite(s), minors_positive) << "trial " << trial;
  }
}

}  // namespace rational_test
}  // namespace spherecover
