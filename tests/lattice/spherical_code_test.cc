// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/spherical_code.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/spherical_design.h"

namespace spherecover {
namespace spherical_code_test {

// max_u w.u for a unit w: the cosine of w's angle to its nearest code point.
double Support(const SphericalCode& code, const Eigen::VectorXd& w) {
  return (code.points.transpose() * w).maxCoeff();
}

// An independent lower bound of the covering angle's cosine from above:
// min over random unit w of max_u w.u, each w improved by a descent of the
// support function (the minimum of a max of linear functions on the sphere).
// Sampling can only find directions at least as close as the deep holes, so
// the result is >= cos theta, and close to it after the descent.
double SampledCos(const SphericalCode& code, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const int n = code.dim();
  double best = 2.0;
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd w(n);
    for (int i = 0; i < n; ++i) w[i] = normal(rng);
    w.normalize();
    double step = 0.3;
    double f = Support(code, w);
    for (int it = 0; it < 400 && step > 1e-12; ++it) {
      // Step against the average of the (near-)active code points.
      const Eigen::VectorXd d = code.points.transpose() * w;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      for (int k = 0; k < code.size(); ++k) {
        if (d[k] >= f - 1e-9) g += code.points.col(k);
      }
      Eigen::VectorXd trial = (w - step * g).normalized();
      const double ft = Support(code, trial);
      if (ft < f) {
        w = trial;
        f = ft;
        step *= 1.2;
      } else {
        step *= 0.5;
      }
    }
    best = std::min(best, f);
  }
  return best;
}

// `deep_hole`: a direction whose nearest code point is at the claimed angle,
// from the proof in docs/theory.md (so the angle is at least that); the
// samples look for a direction farther from the code (there must be none).
void ExpectUnitAndCovering(const SphericalCode& code, double expected_cos,
                           const Eigen::VectorXd& deep_hole) {
  SCOPED_TRACE(code.name + " in " + std::to_string(code.dim()) + "-D");
  for (int k = 0; k < code.size(); ++k) EXPECT_NEAR(code.points.col(k).norm(), 1.0, 1e-14);
  EXPECT_NEAR(code.cos_angle, expected_cos, 1e-14);
  EXPECT_LE(code.cos_angle, expected_cos);
  EXPECT_NEAR(Support(code, deep_hole.normalized()), expected_cos, 1e-14);
  EXPECT_NEAR(code.deep_hole.norm(), 1.0, 1e-15);
  EXPECT_NEAR(Support(code, code.deep_hole), expected_cos, 1e-14);
#ifdef SPHERECOVER_INSTRUMENTED
  const int samples = 8;  // the descents are ~40 times slower instrumented
#else
  const int samples = 40;
#endif
  EXPECT_GE(SampledCos(code, samples, 3), code.cos_angle - 1e-12);
}

Eigen::VectorXd Ones(int n) { return Eigen::VectorXd::Ones(n); }
Eigen::VectorXd E1(int n) { return Eigen::VectorXd::Unit(n, 0); }

TEST(SphericalCodeTest, SimplexIsRegularWithCosineOneOverN) {
  for (int n = 2; n <= 24; n += (n < 8 ? 1 : 8)) {
    const SphericalCode code = MakeSimplexCode(n);
    ASSERT_EQ(code.size(), n + 1);
    const Eigen::MatrixXd g = code.points.transpose() * code.points;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) EXPECT_NEAR(g(i, j), i == j ? 1.0 : -1.0 / n, 1e-14);
    // The inradius of the regular simplex inscribed in the unit sphere is
    // 1/n (Coxeter, Regular Polytopes, Table I).
    ExpectUnitAndCovering(code, 1.0 / n, -code.points.col(0));
  }
}

TEST(SphericalCodeTest, CrossPolytopeAndDnRootsMatchTheirClosedForms) {
  for (int n : {2, 3, 4, 5, 9, 16, 24}) {
    ExpectUnitAndCovering(MakeCrossPolytopeCode(n), 1.0 / std::sqrt(n), Ones(n));
    if (n >= 3) {
      const SphericalCode d = MakeDnRootCode(n);
      EXPECT_EQ(d.size(), 2 * n * (n - 1));
      ExpectUnitAndCovering(d, std::min(1.0, 2.0 / std::sqrt(n)) / std::sqrt(2.0),
                            n <= 4 ? E1(n) : Ones(n));
    }
  }
}

// The closed forms against the exact facet enumeration, an independent path.
TEST(SphericalCodeTest, ClosedFormsAgreeWithTheExactFacetEnumeration) {
  for (int n = 2; n <= 6; ++n) {
    std::vector<std::vector<std::int64_t>> cross, roots;
    for (int i = 0; i < n; ++i) {
      for (int s : {1, -1}) {
        std::vector<std::int64_t> e(n, 0);
        e[i] = s;
        cross.push_back(e);
      }
      for (int j = i + 1; j < n; ++j)
        for (int si : {1, -1})
          for (int sj : {1, -1}) {
            std::vector<std::int64_t> r(n, 0);
            r[i] = si;
            r[j] = sj;
            roots.push_back(r);
          }
    }
    const ExactCosSquared c = ExactCoveringCosSquared(cross);
    EXPECT_EQ(c.numerator, 1);
    EXPECT_EQ(c.denominator, n);
    EXPECT_EQ(c.facets, 1 << n);  // the cross-polytope has 2^n facets
    if (n >= 3) {
      const ExactCosSquared d = ExactCoveringCosSquared(roots);
      EXPECT_NEAR(std::sqrt(d.value()), MakeDnRootCode(n).cos_angle, 1e-14) << "n = " << n;
    }
  }
}

TEST(SphericalCodeTest, E8RootsHaveTheFacetsOfGossetsPolytope) {
  const SphericalCode code = MakeE8RootCode();
  ASSERT_EQ(code.size(), 240);
  // 4_21 has 17280 simplex and 2160 cross-polytope facets (Coxeter, Regular
  // Polytopes, sec. 11.8); the nearest are the cross-polytopes, at distance
  // 1/sqrt(2) of the circumradius (the deep holes of E8 at norm 1, SPLAG ch. 4
  // sec. 8.1).
  const ExactCosSquared exact = ExactCoveringCosSquared(E8RootsDoubled());
  EXPECT_EQ(exact.facets, 17280 + 2160);
  EXPECT_EQ(exact.numerator, 1);
  EXPECT_EQ(exact.denominator, 2);
  ExpectUnitAndCovering(code, 1.0 / std::sqrt(2.0), E1(8));
}

// The Gram matrix of a lattice built with an exact one, times `scale`,
// which must make it integer (the angles do not depend on the scale).
std::vector<std::vector<std::int64_t>> IntegerGram(const Lattice& lattice, std::int64_t scale = 1) {
  const RationalMatrix& g = *lattice.exact_gram();
  std::vector<std::vector<std::int64_t>> out(g.rows(), std::vector<std::int64_t>(g.cols()));
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) {
      EXPECT_EQ(g(i, j).num() * scale % g(i, j).den(), 0);
      out[i][j] = g(i, j).num() * scale / g(i, j).den();
    }
  return out;
}

// The minimal vectors (both signs) of a lattice as coefficient vectors.
std::vector<std::vector<std::int64_t>> MinimalCoefficients(const Lattice& lattice, double norm) {
  ShortVectorOptions all;
  all.modulo_sign = false;
  std::vector<std::vector<std::int64_t>> out;
  for (const IntVector& c : ShortVectors(lattice, norm, all))
    out.emplace_back(c.data(), c.data() + c.size());
  return out;
}

// The facet count a certificate states ("exact: the 54 facets ...").
std::int64_t StatedFacets(const std::string& certificate) {
  const std::size_t at = certificate.find("the ");
  return at == std::string::npos ? -1 : std::stoll(certificate.substr(at + 4));
}

TEST(SphericalCodeTest, GramOverloadAgreesWithIntegerCoordinates) {
  // The same codes twice: in integer coordinates of R^n, and as coefficient
  // vectors of a lattice basis with that basis's Gram matrix.
  const ExactCosSquared e8 =
      ExactCoveringCosSquared(MinimalCoefficients(MakeE8(), 2.0), IntegerGram(MakeE8()));
  const ExactCosSquared doubled = ExactCoveringCosSquared(E8RootsDoubled());
  EXPECT_EQ(e8.numerator, doubled.numerator);
  EXPECT_EQ(e8.denominator, doubled.denominator);
  EXPECT_EQ(e8.facets, doubled.facets);
  for (int n : {4, 5}) {
    const ExactCosSquared d =
        ExactCoveringCosSquared(MinimalCoefficients(MakeDn(n), 2.0), IntegerGram(MakeDn(n)));
    EXPECT_NEAR(std::sqrt(d.value()), MakeDnRootCode(n).cos_angle, 1e-14) << "n = " << n;
  }
}

TEST(SphericalCodeTest, E6AndE7RootsAndDualMinimaHaveExactAnglesAndDualDeepHoles) {
  // 72 and 126 roots: the kissing numbers of E6 and E7 (SPLAG Table 1.2).
  // Their hulls are Gosset's 1_22, whose 54 facets are all 1_21, and 2_31,
  // with 576 simplex and 56 2_21 facets (Coxeter, Regular Polytopes, sec.
  // 11.8); the nearest facets of 2_31 are its 2_21, normal to the 56
  // minimal vectors of E7*.
  //
  // The 54 minimal vectors of E6* (norm 4/3) and the 56 of E7* (3/2): the
  // 27 lines and the 28 lines (SPLAG ch. 4 sec. 8.2-8.3), at inner products
  // +-1/4 and +-1/2, and +-1/3; the 56 are the vertices of Gosset's 3_21,
  // whose 702 facets are 576 simplices and 126 cross-polytopes (Coxeter,
  // same section); the 72 facets of the 54's hull are the enumeration's own
  // count, without a literature oracle. Their angles equal the design bound of a 5-design, 3/(n
  // + 2) (Delsarte, Goethals & Seidel 1977; docs/theory.md).
  struct Case {
    SphericalCode code;
    Lattice lattice;
    double norm;              // of the minimal vectors
    std::int64_t gram_scale;  // makes the Gram matrix integer
    double multiple;          // every normalised inner product is a multiple of 1/multiple
    std::int64_t size, facets;
    std::int64_t num, den;  // cos^2 theta, from the enumeration below
  };
  for (const Case& c : {Case{MakeE6RootCode(), MakeE6(), 2.0, 1, 2.0, 72, 54, 3, 8},
                        Case{MakeE7RootCode(), MakeE7(), 2.0, 1, 2.0, 126, 576 + 56, 1, 3},
                        Case{MakeE6StarCode(), MakeE6Star(), 4.0 / 3.0, 3, 4.0, 54, 72, 3, 8},
                        Case{MakeE7StarCode(), MakeE7Star(), 1.5, 2, 3.0, 56, 576 + 126, 1, 3}}) {
    SCOPED_TRACE(c.code.name);
    ASSERT_EQ(c.code.size(), c.size);
    EXPECT_FALSE(c.code.angle_is_bound);
    // Normalised inner products in {0, +-1/2, +-1} for the roots, in
    // multiples of 1/4 and 1/3 for the duals' minimal vectors.
    const Eigen::MatrixXd g = c.code.points.transpose() * c.code.points;
    for (int i = 0; i < g.rows(); ++i)
      for (int j = 0; j < g.cols(); ++j) {
        const double scaled = c.multiple * g(i, j);
        EXPECT_NEAR(scaled, std::round(scaled), 1e-13);
      }
    // The oracle: the exact facet enumeration of the code's hull.
    const ExactCosSquared exact = ExactCoveringCosSquared(MinimalCoefficients(c.lattice, c.norm),
                                                          IntegerGram(c.lattice, c.gram_scale));
    EXPECT_DOUBLE_EQ(std::sqrt(exact.value()),
                     DesignCoveringCos(static_cast<int>(c.code.dim()), 5).cos_angle);
    EXPECT_EQ(exact.numerator, c.num);
    EXPECT_EQ(exact.denominator, c.den);
    EXPECT_EQ(exact.facets, c.facets);
    EXPECT_EQ(exact.facets, StatedFacets(c.code.certificate)) << c.code.certificate;
    ExpectUnitAndCovering(c.code, std::sqrt(exact.value()), c.code.deep_hole);
  }
  const std::vector<SphericalCodeDescription> six = CertifiedCodeDescriptions(6, 1000);
  ASSERT_EQ(six.back().name, "E6-roots");
  EXPECT_EQ(six.back().size, 72);
  EXPECT_EQ(six[2].name, "E6*-min");  // 7, 12, then 54 before D6's 60
  const std::vector<SphericalCodeDescription> seven = CertifiedCodeDescriptions(7, 1000);
  EXPECT_EQ(seven.back().name, "E7-roots");
  EXPECT_EQ(seven[2].name, "E7*-min");  // 8, 14, then 56 before D7's 84
}

TEST(SphericalCodeTest, BadInputIsNamed) {
  EXPECT_THROW(MakeSimplexCode(0), InvalidArgumentError);
  EXPECT_THROW(MakeDnRootCode(1), InvalidArgumentError);
  EXPECT_THROW(MakeCrossPolytopeCode(25), InvalidArgumentError);
  EXPECT_THROW(ExactCoveringCosSquared({}), InvalidArgumentError);
  EXPECT_THROW(ExactCoveringCosSquared({{1, 0}, {0, 2}}), InvalidArgumentError);  // two norms
  EXPECT_THROW(ExactCoveringCosSquared({{1, 0}, {0, 1}, {0, 0}}), InvalidArgumentError);  // zero
  const std::vector<std::vector<std::int64_t>> square = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  EXPECT_THROW(ExactCoveringCosSquared(square, {{1, 0}}), InvalidArgumentError);          // size
  EXPECT_THROW(ExactCoveringCosSquared(square, {{1, 1}, {0, 1}}), InvalidArgumentError);  // asym.
  EXPECT_THROW(ExactCoveringCosSquared(square, {{1, 2}, {2, 1}}), InvalidArgumentError);  // not PD
  EXPECT_THROW(ExactCoveringCosSquared(square, {{1, 0}, {0, 2}}), InvalidArgumentError);  // norms
  try {
    ExactCoveringCosSquared({{1, 0}, {0, 1}, {-1, 0}});  // the half-plane y < 0 is empty
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("origin is not inside the hull"), std::string::npos)
        << e.what();
  }
}

TEST(SphericalCodeTest, CertifiedCodesAreSortedAndWithinTheBudget) {
  const std::vector<SphericalCode> codes = CertifiedCodes(8, 1000);
  ASSERT_EQ(codes.size(), 4u);  // simplex 9, cross 16, D8 112, E8 240
  for (std::size_t k = 1; k < codes.size(); ++k) EXPECT_LE(codes[k - 1].size(), codes[k].size());
  EXPECT_EQ(CertifiedCodes(8, 100).size(), 2u);
  // No code twice: in 1-D the simplex and the cross-polytope are both the
  // two points +-1.
  const std::vector<SphericalCode> one = CertifiedCodes(1, 1000);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].size(), 2);
}

// The descriptions that plans are made from against the codes built from
// their points. Oracles: the sizes and angles of the four families in
// closed form (n + 1 and 1/n for the regular simplex, 2n and 1/sqrt(n) for
// the cross-polytope, Coxeter, Regular Polytopes, Table I; 2n(n - 1) and
// min(1, 2/sqrt(n))/sqrt(2) for the D_n roots and 240 and 1/sqrt(2) for E8,
// SPLAG ch. 4 secs. 7.1 and 8.1, with the angles proved in docs/theory.md,
// "Spherical codes"), and the built point sets themselves, the path that
// does not use the descriptions' sizes: their column counts, and every
// field bit for bit.
TEST(SphericalCodeTest, DescriptionsAreTheBuiltCodesWithoutTheirPoints) {
  for (int n = 1; n <= 24; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<SphericalCodeDescription> all = CertifiedCodeDescriptions(n, 1'000'000);
    const std::vector<SphericalCode> built = CertifiedCodes(n, 1'000'000);
    ASSERT_EQ(all.size(), built.size());
    // K12-min, BW16-min, Leech-891, Leech-552 and Leech-4600, Leech-min.
    const bool design = n == 12 || n == 16 || n >= 22;
    const std::size_t extra = n == 6 || n == 7 || n == 23 ? 2u : n == 8 || design ? 1u : 0u;
    ASSERT_EQ(all.size(), n == 1 ? 1u : n == 2 ? 2u : 3u + extra);
    for (std::size_t k = 0; k < all.size(); ++k) {
      const SphericalCodeDescription& d = all[k];
      const SphericalCode& c = built[k];
      SCOPED_TRACE(d.name);
      EXPECT_EQ(d.name, c.name);
      EXPECT_EQ(d.dim, n);
      EXPECT_EQ(c.dim(), n);
      EXPECT_EQ(d.size, c.size());
      EXPECT_EQ(d.cos_angle, c.cos_angle);  // bit for bit
      EXPECT_EQ(d.angle(), c.angle());
      EXPECT_EQ(d.certificate, c.certificate);
      if (k > 0) {
        EXPECT_LE(all[k - 1].size, d.size);
      }
      std::int64_t size = 0;
      double cos_angle = 0.0;
      if (d.name == "simplex") {
        size = n + 1;
        cos_angle = 1.0 / n;
      } else if (d.name == "cross-polytope") {
        size = 2 * n;
        cos_angle = 1.0 / std::sqrt(n);
      } else if (d.name == "E8-roots") {
        size = 240;
        cos_angle = 1.0 / std::sqrt(2.0);
      } else if (d.name == "E7-roots") {
        size = 126;
        cos_angle = 1.0 / std::sqrt(3.0);
      } else if (d.name == "E6-roots") {
        size = 72;
        cos_angle = std::sqrt(3.0 / 8.0);
      } else if (d.name == "E6*-min") {
        size = 54;
        cos_angle = std::sqrt(3.0 / 8.0);
      } else if (d.name == "E7*-min") {
        size = 56;
        cos_angle = 1.0 / std::sqrt(3.0);
      } else if (design && d.name.find("-roots") == std::string::npos) {
        // The design bound of the code's strength (lattice/spherical_design.h)
        // is the largest zero of the Gegenbauer polynomial C_k^lambda,
        // lambda = (n - 2)/2, from its closed form: for a 5-design (k = 3)
        // x^2 = 3/(n + 2); for a 7-design (k = 4) the larger root y = x^2 of
        // (2/3)(lambda + 2)(lambda + 3) y^2 - 2 (lambda + 2) y + 1/2 = 0; for
        // Leech's 11-design (k = 6) 0.5770852, the largest eigenvalue of the
        // 6 x 6 Jacobi matrix computed independently (numpy's eigvalsh).
        // Sizes: Leech's kissing number, the tight 7-design and the tight
        // 5-design of R^23, BW16's and K12's kissing numbers, and the 891 of
        // the 22-D derived design.
        const bool five = n == 22 || n == 12 || d.name == "Leech-552";
        size = n == 24   ? 196560
               : n == 23 ? (five ? 552 : 4600)
               : n == 22 ? 891
               : n == 12 ? 756
                         : 4320;
        EXPECT_TRUE(d.angle_is_bound);
        EXPECT_TRUE(c.angle_is_bound);
        const double lambda = (n - 2) / 2.0;
        const double qa = 2.0 / 3.0 * (lambda + 2) * (lambda + 3), qb = -2.0 * (lambda + 2);
        const double y7 = (-qb + std::sqrt(qb * qb - 4 * qa * 0.5)) / (2 * qa);
        cos_angle = n == 24 ? 0.5770852 : five ? std::sqrt(3.0 / (n + 2)) : std::sqrt(y7);
        if (n == 24) {
          EXPECT_NEAR(d.cos_angle, cos_angle, 1e-7);
          cos_angle = d.cos_angle;  // the tighter checks below use the closed forms
        }
      } else {
        EXPECT_EQ(d.name, "D" + std::to_string(n) + "-roots");
        size = 2 * n * (n - 1);
        cos_angle = std::min(1.0, 2.0 / std::sqrt(n)) / std::sqrt(2.0);
      }
      EXPECT_EQ(d.size, size);
      EXPECT_NEAR(d.cos_angle, cos_angle, 1e-14);
      EXPECT_LE(d.cos_angle, cos_angle);  // rounded down
      // MakeCertifiedCode builds this code alone, the same points.
      const SphericalCode one = MakeCertifiedCode(n, d.name);
      EXPECT_EQ(one.name, c.name);
      EXPECT_EQ(one.cos_angle, c.cos_angle);
      EXPECT_TRUE(one.points == c.points);
      EXPECT_TRUE(one.deep_hole == c.deep_hole);
    }
    // A budget leaves out exactly the larger codes.
    for (std::int64_t budget : {std::int64_t{1}, std::int64_t{2 * n}, std::int64_t{239}}) {
      const std::vector<SphericalCodeDescription> within = CertifiedCodeDescriptions(n, budget);
      const std::vector<SphericalCode> built_within = CertifiedCodes(n, budget);
      ASSERT_EQ(within.size(), built_within.size());
      std::size_t expected = 0;
      for (const SphericalCodeDescription& d : all) expected += d.size <= budget ? 1 : 0;
      EXPECT_EQ(within.size(), expected) << "budget " << budget;
      for (std::size_t k = 0; k < within.size(); ++k)
        EXPECT_EQ(within[k].name, built_within[k].name);
    }
  }
  EXPECT_THROW(CertifiedCodeDescriptions(0, 10), InvalidArgumentError);
  EXPECT_THROW(MakeCertifiedCode(25, "simplex"), InvalidArgumentError);
  // D_2 and the 1-D cross-polytope exist but are not listed (they repeat
  // the cross-polytope and the simplex), so they are not certified codes.
  try {
    MakeCertifiedCode(2, "D2-roots");
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("those are: simplex, cross-polytope"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(MakeCertifiedCode(1, "cross-polytope"), InvalidArgumentError);
  EXPECT_THROW(MakeCertifiedCode(9, "E8-roots"), InvalidArgumentError);
}

}  // namespace spherical_code_test
}  // namespace spherecover
