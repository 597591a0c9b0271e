// Copyright 2026 The spherecover Authors.
// Tests of the Delaunay certificate of the covering radius.
//
// Oracles: the exact Voronoi cell (ComputeVoronoiCell, an independent
// method: relevant vectors and vertex enumeration, no triangulation), and
// for A_n* the closed form rho^2 / min = (n + 2) / 12 (Conway & Sloane,
// SPLAG, 3rd ed., ch. 4 sec. 6.6: rho^2 = n(n+2)/(12(n+1)) at minimal norm
// n/(n+1)), and for Z^n, D_n and the Coxeter lattices, whose Delaunay cells
// are not simplices, the closed forms of SPLAG ch. 4 and the Voronoi cell.
// The volume of a fundamental domain (n! in units of a unimodular simplex)
// tells a triangulation from an overlapping witness. The broken witnesses
// show that each condition of the proof can fail.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/core/rational.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/covering_optimization.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace delaunay_certificate_test {

IntMatrix Rows(int n, std::initializer_list<std::int64_t> v) {
  IntMatrix m(static_cast<Eigen::Index>(v.size()) / n, n);
  int k = 0;
  for (std::int64_t x : v) {
    m(k / n, k % n) = x;
    ++k;
  }
  return m;
}

// The Delaunay certificate and the Voronoi cell agree exactly.
void ExpectAgreesWithVoronoi(const Lattice& lattice, bool every_simplex) {
  DelaunayCertificateOptions options;
  options.check_every_simplex = every_simplex;
  const DelaunayCertificate d = CertifyCoveringRadiusByDelaunay(lattice, options);
  ASSERT_TRUE(d.certified) << lattice.name() << ": " << d.failure;
  const VoronoiCellSummary v = ComputeVoronoiCell(lattice);
  ASSERT_TRUE(v.covering_radius_squared_exact.has_value()) << lattice.name();
  ASSERT_TRUE(d.covering_radius_squared_exact.has_value()) << lattice.name() << ": " << d.method;
  EXPECT_EQ(*d.covering_radius_squared_exact, *v.covering_radius_squared_exact)
      << lattice.name() << ": Delaunay " << d.covering_radius_squared_text << ", Voronoi "
      << v.covering_radius_squared_exact->ToString();
  EXPECT_EQ(d.covering_radius_squared_text, v.covering_radius_squared_exact->ToString())
      << lattice.name();
  EXPECT_DOUBLE_EQ(d.covering_radius_squared, v.covering_radius_squared) << lattice.name();
  ASSERT_EQ(d.deep_hole.size(), lattice.dim());
  EXPECT_NEAR(d.deep_hole.squaredNorm(), d.covering_radius_squared,
              1e-9 * d.covering_radius_squared);
  EXPECT_GE(d.num_deep_hole_classes, 1);
  EXPECT_EQ(d.num_checked_empty, every_simplex ? d.num_simplex_classes : d.num_deep_hole_classes);
  std::printf(
      "[ delaunay ] %s: %lld simplex classes, %lld facet classes, rho^2 = %s, %.3f s (Voronoi %.3f "
      "s)\n",
      lattice.name().c_str(), static_cast<long long>(d.num_simplex_classes),
      static_cast<long long>(d.num_facet_classes), d.covering_radius_squared_text.c_str(),
      d.seconds, v.seconds);
}

TEST(DelaunayCertificateTest, AnStarMatchesTheClosedFormAndTheVoronoiCell) {
  for (int n = 2; n <= 7; ++n) {
    const Lattice l = MakeAnStar(n);
    DelaunayCertificateOptions options;
    options.check_every_simplex = true;
    const DelaunayCertificate d = CertifyCoveringRadiusByDelaunay(l, options);
    ASSERT_TRUE(d.certified) << l.name() << ": " << d.failure;
    const ShortestVector sv = FindShortestVector(l);
    ASSERT_TRUE(sv.exact_norm.has_value());
    ASSERT_TRUE(d.covering_radius_squared_exact.has_value());
    EXPECT_EQ(*d.covering_radius_squared_exact / *sv.exact_norm, Rational(n + 2, 12)) << l.name();
    // A_n*'s Delaunay cells are simplices, (n+1)!/2 classes mod +-x... all
    // of the same circumradius: every class is a deep hole.
    EXPECT_EQ(d.num_deep_hole_classes, d.num_simplex_classes) << l.name();
    if (n <= 6) ExpectAgreesWithVoronoi(l, true);
  }
}

TEST(DelaunayCertificateTest, AgreesWithTheVoronoiCellOnGenericLattices) {
  // Random integer Gram matrices B'B: generic, so the Delaunay cells are
  // simplices and the gift-wrapping witness is the Delaunay triangulation.
  std::mt19937_64 rng(7);
#ifdef SPHERECOVER_INSTRUMENTED
  // Under the sanitizers n <= 5: the 6-D lattices take most of the 72 s
  // this test took instrumented (11c7d71); the Release suite runs all.
  const int max_dim = 5;
#else
  const int max_dim = 6;
#endif
  for (int n = 2; n <= max_dim; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::MatrixXd b(n, n);
      do {
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j)
            b(i, j) = static_cast<double>(static_cast<int>(rng() % 9) - 4);
        b += 5.0 * Eigen::MatrixXd::Identity(n, n);
      } while (std::abs(b.determinant()) < 1.0);
      const Eigen::MatrixXd gd = b.transpose() * b;
      RationalMatrix g(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          g(i, j) = Rational(static_cast<std::int64_t>(std::llround(gd(i, j))));
      ExpectAgreesWithVoronoi(
          Lattice("random" + std::to_string(n) + "_" + std::to_string(trial), g), true);
    }
  }
}

TEST(DelaunayCertificateTest, DualRootLatticesAgreeWithTheVoronoiCell) {
  // E7* (60589 classes, 28 s) and E8 (97 s) also agree; they are left out
  // for time (docs/lattices.md).
  ExpectAgreesWithVoronoi(MakeE6Star(), false);
  ExpectAgreesWithVoronoi(MakeDnStar(5), true);
}

TEST(DelaunayCertificateTest, DegenerateLatticesAreCertifiedCorrectlyOrRefused) {
  // Z^n, D4 and E8 have Delaunay cells that are not simplices (cubes, cross
  // polytopes); whatever the tie breaking gives, a certified answer must be
  // the true one (SPLAG ch. 4: Z^n n/4, D4 1 at norm 2, E8 1 at norm 2).
  struct Case {
    Lattice lattice;
    Rational rho2;
  };
  const Case cases[] = {
      {MakeZn(3), Rational(3, 4)}, {MakeZn(4), Rational(1)}, {MakeDn(4), Rational(1)}};
  int certified = 0;
  for (const Case& c : cases) {
    const DelaunayCertificate d = CertifyCoveringRadiusByDelaunay(c.lattice);
    certified += d.certified ? 1 : 0;
    const ShortestVector sv = FindShortestVector(c.lattice);
    if (d.certified) {
      ASSERT_TRUE(d.covering_radius_squared_exact.has_value());
      // Scale-free: rho^2 / min over the SPLAG value at its minimal norm.
      const Rational splag_min = c.lattice.name().rfind("Z", 0) == 0 ? Rational(1) : Rational(2);
      EXPECT_EQ(*d.covering_radius_squared_exact / *sv.exact_norm, c.rho2 / splag_min)
          << c.lattice.name();
    } else {
      EXPECT_FALSE(d.failure.empty()) << c.lattice.name();
    }
    std::printf("[ delaunay ] %s: %s\n", c.lattice.name().c_str(),
                d.certified ? d.covering_radius_squared_text.c_str() : d.failure.c_str());
  }
  // The seeded gift wrapping is deterministic, and today every one of these
  // witnesses passes; a change that made them all fail would leave the
  // value checks above unexercised.
  EXPECT_EQ(certified, 3);
}

// Twice the sum of |det V| over the witness's classes (each stands for
// itself and its image under x -> -x), in coefficient coordinates where a
// fundamental domain has volume 1: n! exactly when the simplices tile space
// without overlap (each has volume |det V| / n!), more when they overlap.
double TwiceTheSummedVolumes(const std::vector<IntMatrix>& simplices) {
  double sum = 0;
  for (const IntMatrix& s : simplices) {
    const Eigen::Index n = s.cols();
    Eigen::MatrixXd v(n, n);
    for (Eigen::Index i = 0; i < n; ++i) v.row(i) = (s.row(i + 1) - s.row(0)).cast<double>();
    sum += 2 * std::abs(v.determinant());
  }
  return sum;
}

TEST(DelaunayCertificateTest, APerturbedWitnessCertifiesLatticesWithTies) {
  // Delaunay cells that are not simplices: cubes (Z^4), cross polytopes (D4,
  // D5; SPLAG ch. 4 sec. 7), and the Coxeter lattices A_n^r (SPLAG ch. 4
  // sec. 6.6), whose symmetric group S_{n+1} ties many empty spheres. The
  // triangulation of a perturbed Gram matrix is a true triangulation (its
  // volumes sum to one fundamental domain), every circumball is empty under
  // the exact Gram matrix (so it refines the Delaunay subdivision), and the
  // radius is the Voronoi cell's.
  const Lattice lattices[] = {MakeZn(4),         MakeDn(4),         MakeDn(5),
                              MakeCoxeter(5, 2), MakeCoxeter(5, 3), MakeCoxeter(7, 4)};
  DelaunayCertificateOptions options;
  options.witness_perturbation = 1e-6;
  for (const Lattice& l : lattices) {
    SCOPED_TRACE(l.name());
    options.check_every_simplex = l.dim() <= 5;
    const DelaunayCertificate d = CertifyCoveringRadiusByDelaunay(l, options);
    ASSERT_TRUE(d.certified) << d.failure;
    EXPECT_NE(d.method.find("perturbed Gram matrix"), std::string::npos) << d.method;
    // The unperturbed witness, for contrast where it is cheap (A7^4's has
    // 67138 overlapping classes and takes 17 s).
    const DelaunayTriangulation t =
        l.dim() <= 5 ? ComputeDelaunayTriangulation(l.gram()) : DelaunayTriangulation{};
    const VoronoiCellSummary v = ComputeVoronoiCell(l);
    ASSERT_TRUE(v.covering_radius_squared_exact.has_value());
    ASSERT_TRUE(d.covering_radius_squared_exact.has_value());
    EXPECT_EQ(*d.covering_radius_squared_exact, *v.covering_radius_squared_exact)
        << "Delaunay " << d.covering_radius_squared_text << ", Voronoi "
        << v.covering_radius_squared_exact->ToString();
    EXPECT_NEAR(d.deep_hole.squaredNorm(), d.covering_radius_squared,
                1e-9 * d.covering_radius_squared);
    // Rebuild the perturbed witness as the certificate does, to count it.
    Eigen::MatrixXd q(l.dim(), l.dim());
    std::mt19937_64 rng(options.witness_seed);
    for (int i = 0; i < l.dim(); ++i)
      for (int j = i; j < l.dim(); ++j)
        q(i, j) = q(j, i) = 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0;
    const Eigen::MatrixXd perturbed =
        l.gram() + options.witness_perturbation * l.gram().trace() / l.dim() * q;
    const DelaunayTriangulation w = ComputeDelaunayTriangulation(perturbed);
    EXPECT_EQ(static_cast<std::int64_t>(w.simplices.size()), d.num_simplex_classes);
    double factorial = 1;
    for (int k = 2; k <= l.dim(); ++k) factorial *= k;
    EXPECT_NEAR(TwiceTheSummedVolumes(w.simplices), factorial, 1e-6 * factorial);
    std::printf(
        "[ delaunay ] %s: perturbed witness %lld classes (unperturbed %zu, volume %.0f of %.0f), "
        "rho^2 = %s, "
        "%.3f s (Voronoi %.3f s)\n",
        l.name().c_str(), static_cast<long long>(d.num_simplex_classes), t.simplices.size(),
        TwiceTheSummedVolumes(t.simplices), factorial, d.covering_radius_squared_text.c_str(),
        d.seconds, v.seconds);
  }
}

TEST(DelaunayCertificateTest, ATooLargePerturbationCertifiesNothingFalse) {
  // The certificate is checked against the exact Gram matrix alone: a
  // perturbation too large to refine the Delaunay subdivision can only fail
  // (b), never certify a wrong radius. Z^3 (rho^2 = 3/4 at min norm 1,
  // SPLAG ch. 4 sec. 5) and A5^2 (the Voronoi cell) with t up to 1e-2.
  struct Case {
    Lattice lattice;
    Rational rho2;
  };
  const Case cases[] = {
      {MakeZn(3), Rational(3, 4)},
      {MakeCoxeter(5, 2), *ComputeVoronoiCell(MakeCoxeter(5, 2)).covering_radius_squared_exact}};
  for (const Case& c : cases) {
    for (double t : {1e-4, 1e-3, 1e-2}) {
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        DelaunayCertificateOptions options;
        options.witness_perturbation = t;
        options.witness_seed = seed;
        const DelaunayCertificate d = CertifyCoveringRadiusByDelaunay(c.lattice, options);
        if (d.certified) {
          EXPECT_EQ(*d.covering_radius_squared_exact, c.rho2)
              << c.lattice.name() << " t " << t << " seed " << seed;
        } else {
          EXPECT_FALSE(d.failure.empty());
        }
      }
    }
  }
  DelaunayCertificateOptions bad;
  for (double t : {-1e-6, 0.02, std::nan("")}) {
    bad.witness_perturbation = t;
    EXPECT_THROW(CertifyCoveringRadiusByDelaunay(MakeZn(2), bad), InvalidArgumentError) << t;
  }
  EXPECT_THROW(ComputeDelaunayTriangulation(MakeZn(2).gram(), -1.0), InvalidArgumentError);
}

TEST(DelaunayCertificateTest, FloatingGramIsTakenAsItsDoubles) {
  Eigen::MatrixXd g(3, 3);
  g << 2.0, 0.7, -0.3, 0.7, 1.9, 0.45, -0.3, 0.45, 2.2;
  const Lattice l("floating", g);
  const DelaunayCertificate d = CertifyCoveringRadiusByDelaunay(l);
  ASSERT_TRUE(d.certified) << d.failure;
  EXPECT_FALSE(d.covering_radius_squared_exact.has_value());
  EXPECT_NE(d.method.find("floating Gram"), std::string::npos) << d.method;
  const VoronoiCellSummary v = ComputeVoronoiCell(l);
  EXPECT_DOUBLE_EQ(d.covering_radius_squared, v.covering_radius_squared);
}

TEST(DelaunayCertificateTest, AWitnessWithAMissingSimplexIsRefused) {
  const Lattice l = MakeAnStar(3);
  DelaunayTriangulation t = ComputeDelaunayTriangulation(l.gram());
  ASSERT_GE(t.simplices.size(), 2u);
  ASSERT_TRUE(CertifyCoveringRadius(l, t.simplices).certified);
  t.simplices.pop_back();
  const DelaunayCertificate d = CertifyCoveringRadius(l, t.simplices);
  EXPECT_FALSE(d.certified);
  EXPECT_NE(d.failure.find("one side only"), std::string::npos) << d.failure;
  EXPECT_FALSE(CertifyCoveringRadius(l, {}).certified);
}

TEST(DelaunayCertificateTest, ACoveringButNonEmptyWitnessIsRefused) {
  // The triangle 0, 2e1, 2e2 and its images under x -> -x and translations
  // by Z^2 cover the plane (its hypotenuse is closed by the point reflection,
  // its legs by translates of that), so (a) holds and only the upper bound
  // rho^2 <= 2 follows; its circumcentre (1,1) is a lattice point, so (b)
  // must fail: Z^2's rho^2 is 1/2.
  const Lattice z2 = MakeZn(2);
  const DelaunayCertificate d = CertifyCoveringRadius(z2, {Rows(2, {0, 0, 2, 0, 0, 2})});
  EXPECT_FALSE(d.certified);
  EXPECT_NE(d.failure.find("contains the lattice point"), std::string::npos) << d.failure;
  // The true triangulation: one class, rho^2 = 1/2.
  const DelaunayCertificate ok = CertifyCoveringRadius(z2, {Rows(2, {0, 0, 1, 0, 0, 1})});
  ASSERT_TRUE(ok.certified) << ok.failure;
  EXPECT_EQ(ok.covering_radius_squared_text, "1/2");
}

TEST(DelaunayCertificateTest, RejectsBadWitnessesAndDimensions) {
  const Lattice z2 = MakeZn(2);
  EXPECT_THROW(CertifyCoveringRadius(z2, {Rows(2, {0, 0, 1, 0})}), InvalidArgumentError);
  EXPECT_THROW(CertifyCoveringRadius(z2, {Rows(3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1})}),
               InvalidArgumentError);
  EXPECT_THROW(CertifyCoveringRadius(z2, {Rows(2, {0, 0, 1, 0, 0, std::int64_t{1} << 40})}),
               InvalidArgumentError);
  // A flat simplex.
  const DelaunayCertificate flat = CertifyCoveringRadius(z2, {Rows(2, {0, 0, 1, 0, 2, 0})});
  EXPECT_FALSE(flat.certified);
  EXPECT_NE(flat.failure.find("degenerate"), std::string::npos) << flat.failure;
  DelaunayCertificateOptions small;
  small.max_dim = 1;
  EXPECT_THROW(CertifyCoveringRadius(z2, {Rows(2, {0, 0, 1, 0, 0, 1})}, small),
               InvalidArgumentError);
  EXPECT_THROW(CertifyCoveringRadiusByDelaunay(z2, small), InvalidArgumentError);
  small.max_dim = 0;
  EXPECT_THROW(CertifyCoveringRadiusByDelaunay(z2, small), InvalidArgumentError);
  DelaunayCertificate failed;
  failed.failure = "test";
  EXPECT_THROW(CoveringRadiusFromDelaunay(failed), InvalidArgumentError);
}

TEST(DelaunayCertificateTest, ExactRadiusTakesTheCertificateWhereThePivotingOverflows) {
  // A generic 6-D lattice with entries of 2e5 (SC6, scaled by 1e5 and
  // rounded): too large for the fast pivoting, so kAuto certifies it with a
  // Delaunay certificate; the cddlib cell (kVoronoi) is the oracle.
  const Lattice& sc6 = Catalog::Default().Get("SC6");
  Lattice bare("SC6-bare", *sc6.exact_gram());
  const ExactRadiusResult automatic = ComputeCoveringRadiusExactly(bare);
  ASSERT_TRUE(automatic.certified);
  ASSERT_FALSE(automatic.cell.has_value());
  ASSERT_TRUE(automatic.delaunay.has_value());
  EXPECT_EQ(automatic.radius.certificate, RadiusCertificate::kComputed);
  const ExactRadiusResult voronoi = ComputeCoveringRadiusExactly(bare, ExactRadiusMethod::kVoronoi);
  ASSERT_TRUE(voronoi.cell.has_value());
  EXPECT_NE(voronoi.cell->method.find("cddlib exact"), std::string::npos) << voronoi.cell->method;
  EXPECT_EQ(automatic.radius.squared, voronoi.radius.squared);
  // Both rationals exceed 64 bits; the cell's method spells it.
  EXPECT_NE(voronoi.cell->method.find(automatic.delaunay->covering_radius_squared_text),
            std::string::npos)
      << automatic.delaunay->covering_radius_squared_text << " vs " << voronoi.cell->method;
  // A lattice within the pivoting's reach keeps the cell.
  const ExactRadiusResult e6 = ComputeCoveringRadiusExactly(MakeE6Star());
  ASSERT_TRUE(e6.cell.has_value());
  EXPECT_FALSE(e6.delaunay.has_value());
  // kDelaunay on a lattice whose witness passes, and misuse.
  EXPECT_TRUE(ComputeCoveringRadiusExactly(MakeAnStar(4), ExactRadiusMethod::kDelaunay)
                  .delaunay->certified);
  EXPECT_THROW(ComputeCoveringRadiusExactly(MakeAnStar(4), ExactRadiusMethod::kAuto, 3),
               InvalidArgumentError);
  VoronoiOptions no_cdd;
  no_cdd.allow_cddlib = false;
  EXPECT_THROW(ComputeVoronoiCell(bare, no_cdd), OverflowError);
}

TEST(DelaunayCertificateOptions, DefaultsAreValidAndABadFieldIsNamed) {
  std::string why;
  EXPECT_TRUE(DelaunayCertificateOptions{}.IsValid(&why)) << why;
  DelaunayCertificateOptions o;
  o.max_dim = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_dim must be >= 1, got -1"), std::string::npos) << why;
  for (double t : {-1e-9, 0.02, std::nan("")}) {
    o = DelaunayCertificateOptions{};
    o.witness_perturbation = t;
    EXPECT_FALSE(o.IsValid(&why)) << t;
    EXPECT_NE(why.find("witness_perturbation"), std::string::npos) << why;
  }
  o.witness_perturbation = 1e-2;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

}  // namespace delaunay_certificate_test
}  // namespace spherecover
