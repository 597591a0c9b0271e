// Copyright 2026 The spherecover Authors.
// Tests of the local covering-density optimiser.
//
// Oracles: A3* (bcc) is the thinnest lattice covering of R^3 (Bambah 1954),
// Theta = 5 sqrt(5) pi / 24; A4* is the thinnest in R^4 (Delone & Ryshkov
// 1963), Theta = 1.765529 (Conway & Sloane, SPLAG ch. 2 Table 2.1). A_n* has
// n! / 2 Delaunay simplex classes modulo translation and sign once its
// Gram matrix is perturbed generically (its Delaunay cells are the Voronoi
// triangulation of the permutohedral arrangement; counted by brute force
// for n = 2, 3 by hand).
#include "spherecover/lattice/covering_optimization.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>

#include "spherecover/core/error.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace covering_optimization_test {

// Gram matrix of A_n* up to scale: the inverse of the Cartan matrix of A_n.
Eigen::MatrixXd AnStarGram(int n) {
  Eigen::MatrixXd c = 2.0 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) c(i, i + 1) = c(i + 1, i) = -1.0;
  return c.inverse();
}

Eigen::MatrixXd Perturbed(const Eigen::MatrixXd& g, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd e(g.rows(), g.cols());
  for (int i = 0; i < e.rows(); ++i)
    for (int j = 0; j < e.cols(); ++j) e(i, j) = normal(rng);
  return g + amplitude * 0.5 * (e + e.transpose());
}

TEST(DelaunayTriangulationTest, AnStarSimplexCount) {
  const int expected[] = {0, 0, 1, 3, 12, 60};
  for (int n = 2; n <= 5; ++n) {
    const DelaunayTriangulation t = ComputeDelaunayTriangulation(Perturbed(AnStarGram(n), 1e-6, 7));
    EXPECT_EQ(static_cast<int>(t.simplices.size()), expected[n]) << "n=" << n;
    // Each class has volume det / n!, so the classes (times 2 for the sign)
    // tile a fundamental domain: sum |det V| = n! / 2.
    double volume = 0;
    for (const IntMatrix& s : t.simplices) {
      volume += std::abs(s.bottomRows(n).cast<double>().determinant());
    }
    double factorial = 1;
    for (int k = 2; k <= n; ++k) factorial *= k;
    EXPECT_NEAR(volume, factorial / 2, 1e-9) << "n=" << n;
  }
}

TEST(DelaunayTriangulationTest, CircumradiusMatchesVoronoiCell) {
  const Eigen::MatrixXd g = Perturbed(AnStarGram(4), 0.05, 3);
  const DelaunayTriangulation t = ComputeDelaunayTriangulation(g);
  const VoronoiCellSummary cell = ComputeVoronoiCell(Lattice("p4", g));
  EXPECT_NEAR(t.max_circumradius_squared, cell.covering_radius_squared, 1e-10);
}

TEST(CoveringOptimizationTest, OptionsValidation) {
  CoveringOptimizationOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why));
  options.starts = 0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_FALSE(why.empty());
  EXPECT_THROW(MinimizeCoveringDensity(Lattice("a3", AnStarGram(3)), options),
               InvalidArgumentError);
}

TEST(CoveringOptimizationTest, PerturbedA3StarConvergesToBambahOptimum) {
  const double bambah = 5.0 * std::sqrt(5.0) * M_PI / 24.0;  // 1.4635030689
  CoveringOptimizationOptions options;
  options.perturbation = 0.1;
  options.seed = 11;
  const CoveringOptimizationSummary s =
      MinimizeCoveringDensity(Lattice("a3p", AnStarGram(3)), options);
  EXPECT_GT(s.start_thickness, bambah + 1e-3) << s.BriefReport();
  EXPECT_NEAR(s.thickness, bambah, 1e-6) << s.BriefReport();
  // The returned Gram matrix really has that thickness (exact Voronoi cell).
  const VoronoiCellSummary cell = ComputeVoronoiCell(Lattice("opt3", s.gram));
  EXPECT_NEAR(Thickness(3, cell.covering_radius_squared, s.gram.determinant()), bambah, 1e-6);
}

TEST(CoveringOptimizationTest, RandomFourDimensionalStartReachesA4Star) {
  const double a4star = 1.7655285081;  // SPLAG Table 2.1: 1.7655
  // A random start away from A4*, which the walk must reach across L-types.
  Eigen::MatrixXd g = Perturbed(Eigen::MatrixXd::Identity(4, 4), 0.3, 5);
  CoveringOptimizationOptions options;
  options.starts = 20;
  options.perturbation = 0.2;
  options.seed = 2;
  const CoveringOptimizationSummary s = MinimizeCoveringDensity(Lattice("r4", g), options);
  EXPECT_NEAR(s.thickness, a4star, 1e-6) << s.BriefReport();
  const VoronoiCellSummary cell = ComputeVoronoiCell(Lattice("opt4", s.gram));
  EXPECT_NEAR(Thickness(4, cell.covering_radius_squared, s.gram.determinant()), a4star, 1e-6);
}

// max_kkt_polish_constraints = 0 sends every L-type to the Newton polish
// (the path of 8-D L-types, whose active sets have thousands of constraints),
// so these small cases exercise it where the optimum is known. Its Gram
// matrix must really be at covering radius 1 (feasible: no simplex outside
// its circumradius bound, no wall crossed, which the exact Voronoi cell
// would expose).
TEST(CoveringOptimizationTest, NewtonPolishReachesBambahOptimumAccurately) {
  const double bambah = 5.0 * std::sqrt(5.0) * M_PI / 24.0;
  CoveringOptimizationOptions options;
  options.perturbation = 0.1;
  options.seed = 11;
  options.max_kkt_polish_constraints = 0;
  const CoveringOptimizationSummary s =
      MinimizeCoveringDensity(Lattice("a3p", AnStarGram(3)), options);
  EXPECT_NEAR(s.thickness, bambah, 1e-9) << s.BriefReport();
  const VoronoiCellSummary cell = ComputeVoronoiCell(Lattice("opt3", s.gram));
  EXPECT_NEAR(cell.covering_radius_squared, 1.0, 1e-9);
  EXPECT_NEAR(Thickness(3, cell.covering_radius_squared, s.gram.determinant()), s.thickness, 1e-9);
  // All 6 of A3*'s simplex classes (perturbed) are at the radius at the optimum.
  EXPECT_EQ(s.num_active_simplices, s.num_simplices) << s.BriefReport();
}

// The same search with the default polish (KKT on these small active sets)
// and with the Newton polish forced; checks that the Newton result is
// feasible: its Gram matrix is at covering radius 1 (exact Voronoi cell).
struct KktAndNewton {
  CoveringOptimizationSummary kkt, newton;
};
KktAndNewton RunBothPolishes(const Lattice& start, CoveringOptimizationOptions options) {
  KktAndNewton r;
  r.kkt = MinimizeCoveringDensity(start, options);
  options.max_kkt_polish_constraints = 0;
  r.newton = MinimizeCoveringDensity(start, options);
  const VoronoiCellSummary cell = ComputeVoronoiCell(Lattice("newton", r.newton.gram));
  EXPECT_NEAR(cell.covering_radius_squared, 1.0, 1e-9) << start.name();
  return r;
}

TEST(CoveringOptimizationTest, NewtonPolishIsNoWorseThanKktPolishInFourDimensions) {
  const double a4star = 1.7655285081;
  const Eigen::MatrixXd g = Perturbed(Eigen::MatrixXd::Identity(4, 4), 0.3, 5);
  CoveringOptimizationOptions options;
  options.starts = 20;
  options.perturbation = 0.2;
  options.seed = 2;
  const KktAndNewton r = RunBothPolishes(Lattice("r4", g), options);
  EXPECT_NEAR(r.newton.thickness, a4star, 1e-9) << r.newton.BriefReport();
  EXPECT_LE(r.newton.thickness, r.kkt.thickness + 1e-9) << r.newton.BriefReport() << "\n"
                                                        << r.kkt.BriefReport();
}

// One L-type (no wall crossing) next to a perturbed D5, where the BFGS
// barrier alone stops 2.4e-6 above the L-type's optimum (2.594035990 against
// 2.594033543, measured by disabling the Newton polish): the Newton polish
// must reach the optimum the exact KKT polish finds, to 1e-9, and not be
// worse than the barrier.
TEST(CoveringOptimizationTest, NewtonPolishMatchesKktPolishOnOneLType) {
  CoveringOptimizationOptions options;
  options.perturbation = 0.05;
  options.seed = 1;
  options.max_outer_iterations = 0;
  const KktAndNewton r = RunBothPolishes(MakeDn(5), options);
  EXPECT_NEAR(r.newton.thickness, r.kkt.thickness, 1e-9) << r.newton.BriefReport() << "\n"
                                                         << r.kkt.BriefReport();
  EXPECT_LT(r.newton.thickness, 2.594035) << r.newton.BriefReport();
}

// Next to a perturbed E6*, the KKT polish of the first L-type's 360-simplex
// active set does not converge and the barrier point (2.558189) stands; the
// Newton polish reaches 2.547263 in the same L-type (the exact Delaunay
// certificate of the rounded result: 2.547298).
TEST(CoveringOptimizationTest, NewtonPolishImprovesOnBarrierNextToE6Star) {
  CoveringOptimizationOptions options;
  options.perturbation = 0.01;
  options.seed = 1;
  options.max_outer_iterations = 0;
  options.max_kkt_polish_constraints = 0;
  const CoveringOptimizationSummary s = MinimizeCoveringDensity(MakeE6Star(), options);
  EXPECT_LT(s.thickness, 2.5475) << s.BriefReport();
  EXPECT_GT(s.thickness, 2.5472) << s.BriefReport();
  // Feasible: the Delaunay triangulation recomputed from the result (its
  // largest circumradius is the covering radius; the Voronoi cell takes 20 s).
  EXPECT_NEAR(ComputeDelaunayTriangulation(s.gram).max_circumradius_squared, 1.0, 1e-8);
}

TEST(CoveringOptimizationTest, MaxKktPolishConstraintsValidation) {
  CoveringOptimizationOptions options;
  options.max_kkt_polish_constraints = -1;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("max_kkt_polish_constraints"), std::string::npos) << why;
  options.max_kkt_polish_constraints = 0;
  EXPECT_TRUE(options.IsValid(&why));
}

}  // namespace covering_optimization_test
}  // namespace spherecover
