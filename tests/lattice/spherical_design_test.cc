// Copyright 2026 The spherecover Authors.
// The design bound on the covering angle and the exact design strength,
// against closed forms (zeros of the Legendre and Chebyshev polynomials,
// the known strengths and sizes of the Leech-derived codes), and the
// bound checked on the built codes by sampling.
#include "spherecover/lattice/spherical_design.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/lattice.h"
#include "spherecover/lattice/spherical_code.h"

namespace spherecover {
namespace {

const double kPiHere = std::acos(-1.0);

// The bound is the largest zero z_k of the degree-k Gegenbauer polynomial,
// up to the rounding of g: never above it, and within 1e-12 below.
void ExpectNearZero(int dim, int strength, double zero) {
  const DesignCoveringBound b = DesignCoveringCos(dim, strength);
  EXPECT_LE(b.cos_angle, zero + 1e-15) << "n = " << dim << ", t = " << strength;
  EXPECT_GT(b.cos_angle, zero - 1e-12) << "n = " << dim << ", t = " << strength;
}

TEST(DesignBound, IsTheLargestZeroOfTheLegendreAndChebyshevPolynomials) {
  // 3-D: the weight is 1 (Legendre). P_2: 1/sqrt 3; P_3: sqrt(3/5); P_4:
  // sqrt((3 + 2 sqrt(6/5))/7) (Abramowitz & Stegun, Table 25.4).
  ExpectNearZero(3, 3, 1.0 / std::sqrt(3.0));
  ExpectNearZero(3, 5, std::sqrt(3.0 / 5.0));
  ExpectNearZero(3, 7, std::sqrt((3.0 + 2.0 * std::sqrt(6.0 / 5.0)) / 7.0));
  // 4-D: the weight is sqrt(1 - t^2) (Chebyshev U_k, zeros cos(j pi/(k+1))).
  for (int k = 1; k <= 7; ++k) ExpectNearZero(4, 2 * k - 1, std::cos(kPiHere / (k + 1)));
  // A 3-design (k = 2) in any dimension: C_2 has its zero at 1/sqrt n, the
  // cross-polytope's exact angle, so the bound is tight there.
  for (int n = 3; n <= 24; ++n) ExpectNearZero(n, 3, 1.0 / std::sqrt(static_cast<double>(n)));
  // Even strengths use the odd degree below them.
  EXPECT_EQ(DesignCoveringCos(7, 6).cos_angle, DesignCoveringCos(7, 5).cos_angle);
  EXPECT_EQ(DesignCoveringCos(10, 1).cos_angle, 0.0);
  EXPECT_EQ(DesignCoveringCos(10, 2).cos_angle, 0.0);
}

TEST(DesignBound, NeverExceedsTheExactAngleOfAKnownDesign) {
  // The 24-cell (roots of D4) is a 5-design with cos theta = 1/sqrt 2; the
  // roots of E8 a 7-design with 1/sqrt 2; the icosahedron a 5-design with
  // cos theta = sqrt((5 + 2 sqrt 5)/15) (vertex to face centre).
  EXPECT_LE(DesignCoveringCos(4, 5).cos_angle, 1.0 / std::sqrt(2.0) + 1e-15);
  EXPECT_LE(DesignCoveringCos(8, 7).cos_angle, 1.0 / std::sqrt(2.0));
  // For n = 8, t = 7 the bound is the larger root y = x^2 of
  // (2/3)(lambda + 2)(lambda + 3) y^2 - 2 (lambda + 2) y + 1/2 = 0 with
  // lambda = 3 (C_4^3): y = (10 + sqrt(60))/40, x = 0.6661 (docs/theory.md).
  EXPECT_NEAR(DesignCoveringCos(8, 7).cos_angle, std::sqrt((10.0 + std::sqrt(60.0)) / 40.0), 1e-12);
  EXPECT_LE(DesignCoveringCos(3, 5).cos_angle, std::sqrt((5.0 + 2.0 * std::sqrt(5.0)) / 15.0));
  // The exact bound is a fraction, and cos_angle does not exceed it.
  const DesignCoveringBound b = DesignCoveringCos(24, 11);
  mpq_class exact(b.exact);
  EXPECT_LE(mpq_class(b.cos_angle), exact);
  EXPECT_GT(b.cos_angle, 0.577);
}

TEST(DesignBound, BadArgumentsAreNamed) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { DesignCoveringCos(2, 5); }).find("dim = 2"), std::string::npos);
  EXPECT_NE(message([] { DesignCoveringCos(5, 0); }).find("strength = 0"), std::string::npos);
  const std::vector<std::vector<std::int64_t>> mixed{{1, 0, 0}, {0, 2, 0}};
  EXPECT_NE(message([&] { SphericalDesignStrength(mixed, 3, 3); }).find("squared norm"),
            std::string::npos);
  const std::vector<std::vector<std::int64_t>> flat{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  EXPECT_NE(message([&] { SphericalDesignStrength(flat, 3, 3); }).find("dimension 2"),
            std::string::npos);
  const std::vector<std::vector<std::int64_t>> cross{{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                     {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  EXPECT_EQ(SphericalDesignStrength(cross, 3, 9, {{-1, 1, 1}, {1, 1, -1}}), 3);
  std::vector<std::vector<std::int64_t>> half = cross;
  half.pop_back();
  EXPECT_NE(message([&] {
              SphericalDesignStrength(half, 3, 9, {{1, 1, -1}});
            }).find("out of the set"),
            std::string::npos);
}

TEST(DesignStrength, KnownDesignsHaveTheirStrength) {
  // The cross-polytope is a 3-design, the regular simplex a 2-design, the
  // roots of D4 a 5-design, the roots of E8 a 7-design (Delsarte, Goethals
  // & Seidel 1977, Examples 5.13-5.15), in any coordinates spanning them.
  for (int n = 3; n <= 6; ++n) {
    std::vector<std::vector<std::int64_t>> cross, simplex;
    for (int i = 0; i < n; ++i) {
      std::vector<std::int64_t> e(static_cast<std::size_t>(n), 0);
      e[static_cast<std::size_t>(i)] = 1;
      cross.push_back(e);
      e[static_cast<std::size_t>(i)] = -1;
      cross.push_back(e);
    }
    for (int i = 0; i <= n; ++i) {  // (n + 1) e_i - (1, ..., 1) in R^{n+1}
      std::vector<std::int64_t> v(static_cast<std::size_t>(n + 1), -1);
      v[static_cast<std::size_t>(i)] = n;
      simplex.push_back(v);
    }
    EXPECT_EQ(SphericalDesignStrength(cross, n, 9), 3) << n;
    EXPECT_EQ(SphericalDesignStrength(simplex, n, 9), 2) << n;
  }
  std::vector<std::vector<std::int64_t>> d4;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int si : {1, -1})
        for (int sj : {1, -1}) {
          std::vector<std::int64_t> r(4, 0);
          r[static_cast<std::size_t>(i)] = si;
          r[static_cast<std::size_t>(j)] = sj;
          d4.push_back(r);
        }
  EXPECT_EQ(SphericalDesignStrength(d4, 4, 9), 5);
  EXPECT_EQ(SphericalDesignStrength(E8RootsDoubled(), 8, 9), 7);
}

// Sizes and strengths from the literature: Leech's kissing number 196560
// and its tight 11-design, the tight 7-design of 4600 points in R^23
// (Bannai & Sloane 1981), the 4320 minimal vectors of BW16 and their
// 7-design (SPLAG ch. 4 sec. 10; Venkov 2001); the 891 are counted here.
struct Expected {
  const char* name;
  int dim;
  int size;
  int strength;
};

// Whether x in Z^24 with squared norm `squares` is a vector of MakeLeech()
// times sqrt 8, by the lattice's definition (SPLAG ch. 4 sec. 11): either
// every x_i is even, x/2 mod 2 is a Golay codeword and sum x = 0 mod 8, or
// every x_i is odd, (x - 1)/2 mod 2 is a codeword and sum x = 4 mod 8.
bool IsLeechVector(const std::vector<std::int64_t>& x, std::int64_t squares) {
  const std::vector<std::uint32_t>& golay = GolayCodewords();
  const bool even = x[0] % 2 == 0;
  std::uint32_t word = 0;
  std::int64_t sum = 0, sq = 0;
  bool same_parity = true;
  for (int i = 0; i < 24; ++i) {
    const std::int64_t v = x[static_cast<std::size_t>(i)];
    same_parity = same_parity && ((v % 2 == 0) == even);
    const std::int64_t half = even ? v / 2 : (v - 1) / 2;
    if (((half % 2) + 2) % 2 == 1) word |= 1U << i;
    sum += v;
    sq += v * v;
  }
  const bool codeword = std::binary_search(golay.begin(), golay.end(), word);
  const std::int64_t residue = ((sum % 8) + 8) % 8;
  return same_parity && codeword && residue == (even ? 0 : 4) && sq == squares;
}

TEST(LeechCodes, StrengthsAndSizesAreTheLiteratures) {
  for (const Expected& e :
       {Expected{"Leech-min", 24, 196560, 11}, Expected{"Leech-4600", 23, 4600, 7},
        Expected{"Leech-891", 22, 891, 5}, Expected{"BW16-min", 16, 4320, 7},
        Expected{"Leech-552", 23, 552, 5}, Expected{"K12-min", 12, 756, 5}}) {
    SCOPED_TRACE(e.name);
    const IntegerDesignCode code = DesignCodeIntegerForm(e.name);
    EXPECT_EQ(code.dim, e.dim);
    EXPECT_EQ(static_cast<int>(code.points.size()), e.size);
    EXPECT_EQ(SphericalDesignStrength(code.points, code.dim, 13, code.sign_symmetries), e.strength);
    EXPECT_EQ(code.strength, e.strength);
    // The built code is the same point set: its Gram matrix is the integer
    // one over the common norm (every pair for the small codes, a sample
    // of rows for Leech-min).
    const SphericalCode built = MakeCertifiedCode(e.dim, e.name);
    ASSERT_EQ(built.size(), e.size);
    ASSERT_EQ(built.dim(), e.dim);
    double norm = 0;
    for (std::int64_t x : code.points[0]) norm += static_cast<double>(x * x);
    const int step = e.size > 1000 ? e.size / 97 : 1;
    double worst = 0;
    for (int i = 0; i < e.size; i += step) {
      for (int j = 0; j < e.size; ++j) {
        double ip = 0;
        for (std::size_t c = 0; c < code.points[0].size(); ++c)
          ip += static_cast<double>(code.points[static_cast<std::size_t>(i)][c] *
                                    code.points[static_cast<std::size_t>(j)][c]);
        worst = std::max(worst, std::abs(ip / norm - built.points.col(i).dot(built.points.col(j))));
      }
    }
    EXPECT_LT(worst, 1e-14);
  }
  // Leech-min lies in MakeLeech()'s lattice, and so do the halves x and
  // v - x behind each point 2x - v of Leech-552 (v = (5, 1^23)).
  int outside = 0;
  for (const std::vector<std::int64_t>& x : DesignCodeIntegerForm("Leech-min").points)
    if (!IsLeechVector(x, 32)) ++outside;
  EXPECT_EQ(outside, 0);
  std::vector<std::int64_t> v(24, 1);
  v[0] = 5;
  EXPECT_TRUE(IsLeechVector(v, 48));
  const IntegerDesignCode l552 = DesignCodeIntegerForm("Leech-552");
  for (const std::vector<std::int64_t>& y : l552.points) {
    std::vector<std::int64_t> x(24), rest(24);
    for (std::size_t i = 0; i < 24; ++i) {
      ASSERT_EQ((y[i] + v[i]) % 2, 0);
      x[i] = (y[i] + v[i]) / 2;
      rest[i] = v[i] - x[i];
    }
    if (!IsLeechVector(x, 32) || !IsLeechVector(rest, 32)) ++outside;
  }
  EXPECT_EQ(outside, 0);
  // The 552 are the 276 equiangular lines of R^23 at arccos 1/5 (Lemmens &
  // Seidel, J. Algebra 24, 1973), and the 756 of K12 are minimal vectors of
  // a lattice of minimal norm 6 (SPLAG Table 1.2, kissing number 756): two
  // of them make an angle of at least 60 degrees. Normalised inner products
  // of the integer forms:
  for (const char* name : {"Leech-552", "K12-min"}) {
    SCOPED_TRACE(name);
    const IntegerDesignCode code = DesignCodeIntegerForm(name);
    const bool k12 = std::string(name) == "K12-min";
    std::int64_t norm = 0;
    for (std::int64_t e : code.points[0]) norm += e * e;
    EXPECT_EQ(norm, k12 ? 12 : 80);
    int wrong = 0;
    for (const auto& a : code.points) {
      for (const auto& b : code.points) {
        std::int64_t ip = 0;
        for (std::size_t c = 0; c < a.size(); ++c) ip += a[c] * b[c];
        const std::int64_t m = std::abs(ip);
        if (k12 ? (m != norm && 2 * m > norm) : (m != norm && 5 * m != norm)) ++wrong;
      }
      if (k12) {  // each A2 triple sums to zero
        for (std::size_t i = 0; i < 18; i += 3)
          if (a[i] + a[i + 1] + a[i + 2] != 0) ++wrong;
      }
    }
    EXPECT_EQ(wrong, 0);
  }
}

TEST(LeechCodes, EverySampledDirectionIsWithinTheBound) {
  // The bound says max_u u.w >= cos_angle for every unit w. Random
  // directions, and the deep hole (for Leech-min the dodecad direction, at
  // 3/(2 sqrt 6)), must all obey it.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (const char* name :
       {"BW16-min", "Leech-891", "Leech-4600", "Leech-min", "Leech-552", "K12-min"}) {
    SCOPED_TRACE(name);
    const IntegerDesignCode form = DesignCodeIntegerForm(name);
    const SphericalCode code = MakeCertifiedCode(form.dim, name);
#ifdef SPHERECOVER_INSTRUMENTED
    const int samples = code.size() > 10000 ? 20 : 200;  // the same checks, fewer directions
#else
    const int samples = code.size() > 10000 ? 200 : 2000;
#endif
    Eigen::MatrixXd w(code.dim(), samples);
    for (Eigen::Index j = 0; j < w.cols(); ++j) {
      for (Eigen::Index i = 0; i < w.rows(); ++i) w(i, j) = normal(rng);
      w.col(j).normalize();
    }
    Eigen::VectorXd nearest(samples);
    for (Eigen::Index j = 0; j < w.cols(); ++j)
      nearest[j] = (code.points.transpose() * w.col(j)).maxCoeff();
    EXPECT_GE(nearest.minCoeff(), code.cos_angle);
    const double hole = (code.points.transpose() * code.deep_hole).maxCoeff();
    EXPECT_GE(hole, code.cos_angle);
    EXPECT_LT(hole, nearest.minCoeff());  // deeper than every random direction
    if (std::string(name) == "Leech-min") {
      EXPECT_NEAR(hole, 3.0 / (2.0 * std::sqrt(6.0)), 1e-14);
    }
  }
}

}  // namespace
}  // namespace spherecover
