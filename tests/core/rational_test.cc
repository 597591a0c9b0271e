// Copyright 2026 The spherecover Authors.
#include "spherecover/core/rational.h"

#include <gtest/gtest.h>

#include "spherecover/core/error.h"

namespace spherecover {
namespace {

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
  g(0, 0) = 2; g(0, 1) = -1; g(1, 0) = -1; g(1, 1) = 2;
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

}  // namespace
}  // namespace spherecover
