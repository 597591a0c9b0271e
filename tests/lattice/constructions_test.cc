// Copyright 2026 The spherecover Authors.
//
// Each construction is checked against invariants it does not compute
// itself: determinants and minimal norms from SPLAG (Conway & Sloane, 3rd
// ed.), kissing numbers by enumeration, the Golay weight enumerator
// (MacWilliams & Sloane ch. 2), and Gram matrices against the definitions.
#include "spherecover/lattice/constructions.h"

#include <gtest/gtest.h>

#include <bitset>
#include <map>

#include "spherecover/core/error.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {
namespace constructions_test {

struct Expect {
  const char* what;
  Lattice (*build)();
  Rational det;
  Rational min_norm;
  std::int64_t kissing;  // number of minimal vectors (both signs); 0: skip
};

Lattice E8() { return MakeE8(); }
Lattice E7() { return MakeE7(); }
Lattice E7s() { return MakeE7Star(); }
Lattice E6() { return MakeE6(); }
Lattice E6s() { return MakeE6Star(); }
Lattice A2s() { return MakeAnStar(2); }
Lattice A3s() { return MakeAnStar(3); }
Lattice D4() { return MakeDn(4); }
Lattice D5s() { return MakeDnStar(5); }
Lattice Z3() { return MakeZn(3); }
Lattice A5() { return MakeAn(5); }
Lattice Cox53() { return MakeCoxeter(5, 3); }

// SPLAG ch. 4: det and minimal norm; kissing numbers from SPLAG Table 1.2
// and ch. 4 (E6 72, E7 126, E8 240, E7* 56, E6* 54, D4 24, A_n n(n+1),
// A_n* 2(n+1), D5* 10, Z^n 2n).
const Expect kExpect[] = {
    {"E8", E8, Rational(1), Rational(2), 240},
    {"E7", E7, Rational(2), Rational(2), 126},
    {"E7*", E7s, Rational(1, 2), Rational(3, 2), 56},
    {"E6", E6, Rational(3), Rational(2), 72},
    {"E6*", E6s, Rational(1, 3), Rational(4, 3), 54},
    {"A2*", A2s, Rational(1, 3), Rational(2, 3), 6},
    {"A3*", A3s, Rational(1, 4), Rational(3, 4), 8},
    {"D4", D4, Rational(4), Rational(2), 24},
    {"D5*", D5s, Rational(1, 4), Rational(1), 10},
    {"Z3", Z3, Rational(1), Rational(1), 6},
    {"A5", A5, Rational(6), Rational(2), 30},
    // A_5^3 = A5 with glue [2]: three cosets, det 6 / 3^2 = 2/3 (SPLAG ch. 4
    // sec. 6.6: det A_n^r = (n+1)/r^2).
    {"A5^3", Cox53, Rational(2, 3), Rational(4, 3), 0},
};

TEST(ConstructionsTest, DeterminantMinimalNormAndKissingNumber) {
  for (const Expect& e : kExpect) {
    SCOPED_TRACE(e.what);
    const Lattice l = e.build();
    EXPECT_EQ(l.name(), e.what);
    ASSERT_TRUE(l.exact_det().has_value());
    EXPECT_EQ(*l.exact_det(), e.det);
    const ShortestVector sv = FindShortestVector(l);
    ASSERT_TRUE(sv.exact_norm.has_value());
    EXPECT_EQ(*sv.exact_norm, e.min_norm);
    if (e.kissing) {
      ShortVectorOptions o;
      o.modulo_sign = false;
      EXPECT_EQ(static_cast<std::int64_t>(ShortVectors(l, e.min_norm.ToDouble(), o).size()),
                e.kissing);
    }
  }
}

TEST(ConstructionsTest, NaturalEmbeddingReproducesTheGram) {
  for (const Lattice& l :
       {MakeAnStar(7), MakeDnStar(6), MakeE8(), MakeLeech(), MakeCoxeter(11, 4)}) {
    SCOPED_TRACE(l.name());
    const Eigen::MatrixXd m = l.natural_basis();
    EXPECT_LT((m.transpose() * m - l.gram()).cwiseAbs().maxCoeff(), 1e-12);
    // Round trip between the frames.
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(l.dim(), -1.0, 2.0);
    EXPECT_LT((l.FromNatural(l.ToNatural(x)) - x).norm(), 1e-12);
  }
}

TEST(ConstructionsTest, AnStarIsTheDualOfAn) {
  for (int n : {1, 2, 5, 12, 24}) {
    const Lattice a = MakeAn(n), d = MakeAnStar(n);
    // <a_i, d_j> must be integers for all basis vectors, and det(A_n*) =
    // 1 / det(A_n) = 1 / (n + 1).
    const Eigen::MatrixXd inner = a.natural_basis().transpose() * d.natural_basis();
    EXPECT_LT((inner - inner.array().round().matrix()).cwiseAbs().maxCoeff(), 1e-12) << n;
    EXPECT_EQ(*d.exact_det(), Rational(1, n + 1)) << n;
  }
}

TEST(ConstructionsTest, GolayCodeHasTheRightWeightEnumerator) {
  const auto& words = GolayCodewords();
  ASSERT_EQ(words.size(), 4096u);
  std::map<int, int> weights;
  for (std::uint32_t w : words) {
    ASSERT_LT(w, 1u << 24);
    ++weights[static_cast<int>(std::bitset<24>(w).count())];
  }
  // 1 + 759 z^8 + 2576 z^12 + 759 z^16 + z^24 (MacWilliams & Sloane ch. 2).
  const std::map<int, int> expected{{0, 1}, {8, 759}, {12, 2576}, {16, 759}, {24, 1}};
  EXPECT_EQ(weights, expected);
}

TEST(ConstructionsTest, LeechIsEvenUnimodularWithMinimalNorm4) {
  const Lattice leech = MakeLeech();
  EXPECT_EQ(leech.dim(), 24);
  EXPECT_EQ(*leech.exact_det(), Rational(1));
  const RationalMatrix& g = *leech.exact_gram();
  for (int i = 0; i < 24; ++i) {
    EXPECT_EQ(g(i, i).den(), 1);
    EXPECT_EQ(g(i, i).num() % 2, 0) << "not even";
    for (int j = 0; j < 24; ++j) EXPECT_EQ(g(i, j).den(), 1) << "not integral";
  }
  // No roots: even unimodular of rank 24 without norm-2 vectors is Leech
  // (Conway 1969).
  const ShortestVector sv = FindShortestVector(leech);
  EXPECT_EQ(*sv.exact_norm, Rational(4));
}

TEST(ConstructionsTest, LaminatedSectionsAndDuals) {
  // A primitive sublattice's orthogonal complement in a unimodular lattice
  // has the same determinant: det Lambda23 = 4 (one norm-4 vector), det
  // Lambda22 = det(A2 at norm 4) = 12 (SPLAG ch. 6 Table 6.1).
  const Lattice l23 = MakeLambda23(), l22 = MakeLambda22();
  EXPECT_EQ(l23.dim(), 23);
  EXPECT_EQ(l22.dim(), 22);
  EXPECT_EQ(*l23.exact_det(), Rational(4));
  EXPECT_EQ(*l22.exact_det(), Rational(12));
  EXPECT_EQ(*FindShortestVector(l23).exact_norm, Rational(4));
  EXPECT_EQ(*MakeLambda23Star().exact_det(), Rational(1, 4));
  EXPECT_EQ(*MakeLambda22Star().exact_det(), Rational(1, 12));
}

TEST(ConstructionsTest, CoxeterEndpointsAreAnAndAnStar) {
  EXPECT_EQ(*MakeCoxeter(6, 1).exact_det(), *MakeAn(6).exact_det());
  EXPECT_EQ(*MakeCoxeter(6, 7).exact_det(), *MakeAnStar(6).exact_det());
  EXPECT_EQ(*MakeCoxeter(11, 3).exact_det(), Rational(12, 9));
}

TEST(ConstructionsTest, UnsupportedArgumentsThrowNamingTheValue) {
  EXPECT_THROW(MakeZn(0), InvalidArgumentError);
  EXPECT_THROW(MakeDn(1), InvalidArgumentError);
  try {
    MakeCoxeter(6, 3);
    FAIL() << "expected a throw";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("r = 3"), std::string::npos) << e.what();
  }
}

}  // namespace constructions_test
}  // namespace spherecover
