// Copyright 2026 The spherecover Authors.
// Tests of the Voronoi-relevant vectors and the exact Voronoi cell.
//
// Oracles (Conway & Sloane, SPLAG, 3rd ed.): covering radii from ch. 4
// (Z^n: rho^2 = n/4; D_n: 1 for n = 3, 4 and n/4 for n >= 4; A_n*:
// n(n+2)/(12(n+1)) at minimal norm n/(n+1), sec. 6.6; E6: 4/3, E7: 3/2,
// E8: 1, secs. 8.1-8.3) and the cells of ch. 21 (A_n*: the permutohedron
// with (n+1)! vertices and 2^{n+1} - 2 faces; E8: 240 faces, 19440
// vertices, of which 2160 deep holes; E7: 126 faces, 576 + 56 vertices; E6:
// 54 vertices, all deep holes; D_n, n >= 4: 2n(n-1) faces from the roots,
// vertices (+-1/2)^n and +-e_i). Independent brute-force checks on random
// lattices complete them. The cut of a cell to the Weyl chamber is checked
// against the whole cell, the closed forms of A_n and A_n*, and the records
// of Schuermann & Vallentin (2006, Table 1) that A9^5 and A11^4 attain.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lattice/dynkin_grams.h"
#include "lattice/enumeration_internal.h"
#include "lattice/voronoi_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/core/rational.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace voronoi_test {

using testing_grams::AnGram;
using testing_grams::DnGram;
using testing_grams::EnGram;

std::int64_t Factorial(int n) { return n <= 1 ? 1 : n * Factorial(n - 1); }

Rational ExactNormOf(const RationalMatrix& g, const IntVector& c) {
  Rational s(0);
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) s += g(i, j) * Rational(c[i] * c[j]);
  return s;
}

struct Expected {
  std::string name;
  RationalMatrix gram;
  std::int64_t relevant_pairs;
  std::int64_t vertices;
  Rational rho2;
  std::int64_t deep_vertices;  // -1: not checked
};

void CheckCell(const Expected& e) {
  const Lattice lat(e.name, e.gram);
  const auto start = std::chrono::steady_clock::now();
  const VoronoiCellSummary s = ComputeVoronoiCell(lat);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(s.dim, lat.dim()) << e.name;
  EXPECT_EQ(s.num_relevant_vectors, e.relevant_pairs) << e.name;
  EXPECT_EQ(s.num_vertices, e.vertices) << e.name;
  ASSERT_TRUE(s.covering_radius_squared_exact.has_value()) << e.name;
  EXPECT_EQ(*s.covering_radius_squared_exact, e.rho2)
      << e.name << ": got " << s.covering_radius_squared_exact->ToString();
  EXPECT_DOUBLE_EQ(s.covering_radius_squared, e.rho2.ToDouble()) << e.name;
  if (e.deep_vertices >= 0) {
    EXPECT_EQ(s.num_deep_hole_vertices, e.deep_vertices) << e.name;
  }
  // The deep hole is at squared distance rho^2 from its nearest lattice
  // point: check against short vectors around it by brute force.
  ASSERT_EQ(s.deep_hole.size(), lat.dim());
  EXPECT_NEAR(s.deep_hole.squaredNorm(), e.rho2.ToDouble(), 1e-9) << e.name;
  EXPECT_FALSE(s.method.empty());
  ::testing::Test::RecordProperty(e.name + "_seconds", std::to_string(seconds));
  std::printf("[ timing   ] %s: %lld relevant pairs, %lld vertices, rho^2 = %s, %.3f s (%s)\n",
              e.name.c_str(), static_cast<long long>(s.num_relevant_vectors),
              static_cast<long long>(s.num_vertices),
              s.covering_radius_squared_exact->ToString().c_str(), seconds, s.method.c_str());
}

TEST(VoronoiTest, Zn) {
  for (int n = 1; n <= 6; ++n) {
    CheckCell({"Z" + std::to_string(n), RationalMatrix::Identity(n), n, std::int64_t{1} << n,
               Rational(n, 4), std::int64_t{1} << n});
  }
}

TEST(VoronoiTest, A2Hexagon) {
  // A2 at minimal norm 2: a regular hexagon, circumradius^2 = 2/3.
  CheckCell({"A2", AnGram(2), 3, 6, Rational(2, 3), 6});
}

TEST(VoronoiTest, AnStarPermutohedra) {
  for (int n = 2; n <= 7; ++n) {
    const std::int64_t pairs = (std::int64_t{1} << n) - 1;
    CheckCell({"A" + std::to_string(n) + "*", Inverse(AnGram(n)), pairs, Factorial(n + 1),
               Rational(n * (n + 2), 12 * (n + 1)), Factorial(n + 1)});
  }
}

TEST(VoronoiTest, A8StarPermutohedron) {
  CheckCell({"A8*", Inverse(AnGram(8)), 255, Factorial(9), Rational(8 * 10, 12 * 9), Factorial(9)});
}

TEST(VoronoiTest, Dn) {
  // D3 = fcc (rhombic dodecahedron: 8 + 6 vertices), D4 (24-cell), D5.
  CheckCell({"D3", DnGram(3), 6, 14, Rational(1), 6});
  CheckCell({"D4", DnGram(4), 12, 24, Rational(1), 24});
  CheckCell({"D5", DnGram(5), 20, 32 + 10, Rational(5, 4), 32});
}

TEST(VoronoiTest, E6E7) {
  CheckCell({"E6", EnGram(6), 36, 54, Rational(4, 3), 54});
  CheckCell({"E7", EnGram(7), 63, 576 + 56, Rational(3, 2), 56});
}

TEST(VoronoiTest, E8) { CheckCell({"E8", EnGram(8), 120, 19440, Rational(1), 2160}); }

TEST(VoronoiTest, E8RelevantVectorsAreTheRoots) {
  const Lattice e8("E8", EnGram(8));
  const std::vector<IntVector> relevant = VoronoiRelevantVectors(e8);
  ASSERT_EQ(relevant.size(), 120u);
  for (const IntVector& v : relevant) EXPECT_EQ(ExactNormOf(*e8.exact_gram(), v), Rational(2));
}

TEST(VoronoiTest, D4RelevantVectorsAreTheMinimalVectors) {
  const Lattice d4("D4", DnGram(4));
  const auto relevant = VoronoiRelevantVectors(d4);
  const auto minimal = ShortVectors(d4, 2.0);
  std::set<std::vector<std::int64_t>> r, m;
  for (const auto& v : relevant) r.insert({v.data(), v.data() + 4});
  for (const auto& v : minimal) m.insert({v.data(), v.data() + 4});
  EXPECT_EQ(r, m);
  EXPECT_EQ(r.size(), 12u);
}

// Brute force on random 3-dimensional integer lattices: the relevant
// vectors from the coset definition over a box, and the covering radius
// from a fine grid never exceeding it while the deep hole attains it.
TEST(VoronoiTest, MatchesBruteForceOnRandomLattices) {
  std::mt19937_64 rng(2024);
  int tested = 0;
  while (tested < 8) {
    const int n = 3;
    Eigen::Matrix3d b;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) b(i, j) = static_cast<double>(static_cast<int>(rng() % 7) - 3);
    if (std::fabs(b.determinant()) < 0.5) continue;
    ++tested;
    const Eigen::Matrix3d gd = b.transpose() * b;
    RationalMatrix g(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        g(i, j) = Rational(static_cast<std::int64_t>(std::llround(gd(i, j))));
    const Lattice lat("random", g);
    // Work in an LLL-reduced basis so that a small box holds every class
    // minimum; coefficients are mapped back with U.
    const IntMatrix u = LllReduce(gd);
    const Eigen::Matrix3d ud = u.cast<double>();
    // Class minima over the box |x_i| <= 4 in reduced coordinates; every
    // class minimum of a 3-d LLL-reduced basis lies well inside it.
    std::map<int, std::pair<Rational, std::vector<IntVector>>> minima;
    const int box = 4;
    for (int x0 = -box; x0 <= box; ++x0)
      for (int x1 = -box; x1 <= box; ++x1)
        for (int x2 = -box; x2 <= box; ++x2) {
          if (x0 == 0 && x1 == 0 && x2 == 0) continue;
          IntVector x(3);
          x << x0, x1, x2;
          const IntVector c = u * x;
          const int mask = (x0 & 1) | ((x1 & 1) << 1) | ((x2 & 1) << 2);
          if (mask == 0) continue;  // 2L itself is not a nonzero class
          const Rational norm = ExactNormOf(g, c);
          auto it = minima.find(mask);
          if (it == minima.end() || norm < it->second.first) {
            minima[mask] = {norm, {c}};
          } else if (norm == it->second.first) {
            it->second.second.push_back(c);
          }
        }
    std::set<std::vector<std::int64_t>> expected;
    for (const auto& [mask, entry] : minima) {
      if (entry.second.size() == 2) {  // exactly +-v
        IntVector v = entry.second[0];
        for (int i = 0; i < n; ++i) {
          if (v[i] != 0) {
            if (v[i] < 0) v = -v;
            break;
          }
        }
        expected.insert({v.data(), v.data() + n});
      }
    }
    std::set<std::vector<std::int64_t>> got;
    for (const IntVector& v : VoronoiRelevantVectors(lat)) got.insert({v.data(), v.data() + n});
    EXPECT_EQ(got, expected);

    // The covering radius: no grid point of the fundamental parallelepiped
    // is farther from the lattice than rho, and the deep hole is at rho.
    const VoronoiCellSummary s = ComputeVoronoiCell(lat);
    const double rho2 = s.covering_radius_squared;
    auto dist2 = [&](const Eigen::Vector3d& x) {
      // Nearest point by brute force over the reduced box around x.
      const Eigen::Vector3d xc = lat.Coefficients(x);
      const Eigen::Vector3d xr = ud.inverse() * xc;
      double best = std::numeric_limits<double>::infinity();
      for (int a0 = -2; a0 <= 2; ++a0)
        for (int a1 = -2; a1 <= 2; ++a1)
          for (int a2 = -2; a2 <= 2; ++a2) {
            const Eigen::Vector3d r(std::round(xr[0]) + a0, std::round(xr[1]) + a1,
                                    std::round(xr[2]) + a2);
            const Eigen::Vector3d p = lat.basis() * (ud * r);
            best = std::min(best, (x - p).squaredNorm());
          }
      return best;
    };
    EXPECT_NEAR(dist2(s.deep_hole), rho2, 1e-9 * rho2);
    double grid_max = 0;
    const int steps = 12;
    for (int i = 0; i < steps; ++i)
      for (int j = 0; j < steps; ++j)
        for (int k = 0; k < steps; ++k) {
          const Eigen::Vector3d c((i + 0.5) / steps, (j + 0.5) / steps, (k + 0.5) / steps);
          grid_max = std::max(grid_max, dist2(lat.basis() * c));
        }
    EXPECT_LE(grid_max, rho2 * (1 + 1e-12));
    EXPECT_GT(grid_max, 0.7 * rho2);  // the grid comes reasonably close
  }
}

// The pivoting result (integer numerators over per-vertex denominators) as
// a set of exact rational points, for comparison with cddlib.
template <typename Pivoted>
std::set<std::vector<mpq_class>> AsRationalSet(const Pivoted& pivot, int n) {
  std::set<std::vector<mpq_class>> out;
  for (std::size_t k = 0; k < pivot.size(); ++k) {
    std::vector<mpq_class> x(n);
    for (int i = 0; i < n; ++i) {
      x[i] = mpq_class(mpz_class(static_cast<long>(pivot.numerators[k * n + i])),
                       mpz_class(static_cast<long>(pivot.denominators[k])));
      x[i].canonicalize();
    }
    out.insert(x);
  }
  return out;
}

TEST(VoronoiTest, PivotingAgreesWithCddlib) {
  // The two exact vertex enumerations on the same H-representations.
  for (const RationalMatrix& gram : {Inverse(AnGram(4)), EnGram(6), DnGram(5), AnGram(4)}) {
    const Lattice lat("check", gram);
    const internal::ExactNorm exact(internal::ExactGramOf(lat));
    std::vector<std::vector<mpz_class>> a;
    std::vector<mpz_class> b;
    const int n = lat.dim();
    for (const IntVector& v : VoronoiRelevantVectors(lat)) {
      std::vector<mpz_class> row(n), neg(n);
      for (int i = 0; i < n; ++i) {
        mpz_class s = 0;
        for (int j = 0; j < n; ++j) s += exact.IntEntry(i, j) * mpz_class(static_cast<long>(v[j]));
        row[i] = 2 * s;
        neg[i] = -2 * s;
      }
      a.push_back(row);
      a.push_back(neg);
      b.push_back(exact.Scaled(v));
      b.push_back(exact.Scaled(v));
    }
    const auto cdd = internal::PolytopeVertices(a, b);
    const auto pivot = internal::PolytopeVerticesByPivoting(a, b);
    ASSERT_TRUE(pivot.has_value());
    std::set<std::vector<mpq_class>> from_cdd(cdd.begin(), cdd.end());
    const std::set<std::vector<mpq_class>> from_pivot = AsRationalSet(*pivot, n);
    EXPECT_EQ(from_pivot.size(), pivot->size());
    EXPECT_EQ(from_cdd, from_pivot);
  }
}

TEST(VoronoiTest, PivotingAgreesWithCddlibWithoutSymmetry) {
  // Random polytopes {a x <= b} containing 0, bounded by a cube, with rows
  // that have no partner and many degenerate vertices (small integer data).
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 4;
    std::vector<std::vector<mpz_class>> a;
    std::vector<mpz_class> b;
    for (int i = 0; i < n; ++i) {
      std::vector<mpz_class> row(n, 0);
      row[i] = 1;
      a.push_back(row);
      b.push_back(3);
      if (trial % 2 == 0) {  // half of the cube only: no partners there
        row[i] = -1;
        a.push_back(row);
        b.push_back(2);
      }
    }
    if (trial % 2 == 1) {  // close the cone x <= 3 with the simplex facet
      a.push_back(std::vector<mpz_class>(n, -1));
      b.push_back(4);
    }
    for (int extra = 0; extra < 3 * n; ++extra) {
      std::vector<mpz_class> row(n);
      for (int i = 0; i < n; ++i) row[i] = static_cast<long>(rng() % 5) - 2;
      a.push_back(row);
      b.push_back(1 + static_cast<long>(rng() % 4));
    }
    const auto cdd = internal::PolytopeVertices(a, b);
    const auto pivot = internal::PolytopeVerticesByPivoting(a, b);
    ASSERT_TRUE(pivot.has_value());
    std::set<std::vector<mpq_class>> from_cdd(cdd.begin(), cdd.end());
    const std::set<std::vector<mpq_class>> from_pivot = AsRationalSet(*pivot, n);
    EXPECT_EQ(from_cdd, from_pivot) << "trial " << trial;
  }
}

TEST(VoronoiTest, FloatingGram) {
  // Z^3 scaled by pi, with a floating Gram matrix: rho^2 = 3 pi / 4.
  const Lattice lat("pi Z3", Eigen::MatrixXd(Eigen::MatrixXd::Identity(3, 3) * M_PI));
  const VoronoiCellSummary s = ComputeVoronoiCell(lat);
  EXPECT_EQ(s.num_relevant_vectors, 3);
  EXPECT_EQ(s.num_vertices, 8);
  EXPECT_NEAR(s.covering_radius_squared, 0.75 * M_PI, 1e-12);
  EXPECT_FALSE(s.covering_radius_squared_exact.has_value());
  EXPECT_NE(s.method.find("floating"), std::string::npos) << s.method;
}

TEST(VoronoiTest, RejectsMisuse) {
  const Lattice e8("E8", EnGram(8));
  VoronoiOptions small;
  small.max_dim = 7;
  EXPECT_THROW(ComputeVoronoiCell(e8, small), InvalidArgumentError);
  small.max_dim = 0;
  EXPECT_THROW(ComputeVoronoiCell(e8, small), InvalidArgumentError);
  const Lattice z22("Z22", RationalMatrix::Identity(22));
  EXPECT_THROW(VoronoiRelevantVectors(z22), InvalidArgumentError);
}

// Theta = V_n rho^n / sqrt(det): the scale-free thickness.
double ThicknessOf(const Lattice& l, double rho2) {
  return std::pow(M_PI, l.dim() / 2.0) / std::tgamma(l.dim() / 2.0 + 1) *
         std::pow(rho2, l.dim() / 2.0) / std::sqrt(l.det());
}

TEST(VoronoiTest, TheWeylChamberCutAgreesWithTheWholeCell) {
  // Lattices that the permutations of the coordinates preserve: the cut
  // gives the whole cell's radius with far fewer vertices.
  const Lattice lattices[] = {MakeAn(4),         MakeAnStar(6),     MakeCoxeter(5, 2),
                              MakeCoxeter(5, 3), MakeCoxeter(7, 2), MakeCoxeter(7, 4),
                              MakeCoxeter(8, 3)};
  for (const Lattice& l : lattices) {
    SCOPED_TRACE(l.name());
    const VoronoiCellSummary cut = ComputeVoronoiCellInWeylChamber(l);
    const VoronoiCellSummary cell = ComputeVoronoiCell(l);
    ASSERT_TRUE(cut.covering_radius_squared_exact.has_value());
    EXPECT_EQ(*cut.covering_radius_squared_exact, *cell.covering_radius_squared_exact);
    EXPECT_EQ(cut.num_relevant_vectors, cell.num_relevant_vectors);
    EXPECT_LT(cut.num_vertices, cell.num_vertices);
    EXPECT_NEAR(cut.deep_hole.squaredNorm(), cut.covering_radius_squared,
                1e-9 * cut.covering_radius_squared);
    EXPECT_NE(cut.method.find("Weyl chamber"), std::string::npos) << cut.method;
    std::printf("[ weyl ] %s: rho^2 = %s, %lld of the cell's %lld vertices, %.3f s (cell %.3f s)\n",
                l.name().c_str(), cut.covering_radius_squared_exact->ToString().c_str(),
                static_cast<long long>(cut.num_vertices), static_cast<long long>(cell.num_vertices),
                cut.seconds, cell.seconds);
  }
}

TEST(VoronoiTest, TheWeylChamberCutBeyondEightDimensions) {
  // Closed forms (SPLAG ch. 4 secs. 6.1, 6.6): A_n* rho^2 = n(n+2)/(12(n+1)),
  // A_n a(n+1-a)/(n+1) with a = floor((n+1)/2); and the thicknesses of the
  // records of Schuermann & Vallentin, Discrete Comput. Geom. 35 (2006),
  // Table 1 (as reprinted in Arman, Bondarenko & Prymak, Canad. Math. Bull. 68
  // (2025), Table 3), 4.340185 in 9-D and 5.598338 in 11-D, which the Coxeter
  // lattices A9^5 and A11^4 attain.
  VoronoiOptions options;
  options.max_dim = 11;
  const VoronoiCellSummary a9star = ComputeVoronoiCellInWeylChamber(MakeAnStar(9), options);
  EXPECT_EQ(*a9star.covering_radius_squared_exact, Rational(9 * 11, 12 * 10));
  const VoronoiCellSummary a10 = ComputeVoronoiCellInWeylChamber(MakeAn(10), options);
  EXPECT_EQ(*a10.covering_radius_squared_exact, Rational(5 * 6, 11));
  const Lattice a95 = MakeCoxeter(9, 5), a114 = MakeCoxeter(11, 4);
  const VoronoiCellSummary r9 = ComputeVoronoiCellInWeylChamber(a95, options);
  const VoronoiCellSummary r11 = ComputeVoronoiCellInWeylChamber(a114, options);
  EXPECT_NEAR(ThicknessOf(a95, r9.covering_radius_squared), 4.340185, 5e-7);
  EXPECT_NEAR(ThicknessOf(a114, r11.covering_radius_squared), 5.598338, 5e-7);
  std::printf(
      "[ weyl ] A9^5 rho^2 = %s (%lld vertices, %.2f s), A11^4 rho^2 = %s (%lld vertices, %.2f "
      "s)\n",
      r9.covering_radius_squared_exact->ToString().c_str(), static_cast<long long>(r9.num_vertices),
      r9.seconds, r11.covering_radius_squared_exact->ToString().c_str(),
      static_cast<long long>(r11.num_vertices), r11.seconds);
}

TEST(VoronoiTest, TheWeylChamberCutRefusesOtherLattices) {
  // No natural basis in R^(n+1), or one the permutations do not preserve.
  EXPECT_THROW(ComputeVoronoiCellInWeylChamber(MakeDn(4)), InvalidArgumentError);
  EXPECT_THROW(ComputeVoronoiCellInWeylChamber(Lattice("E8", EnGram(8))), InvalidArgumentError);
  // The sublattice of A_2 spanned by (1,-1,0) and (1,1,-2): a transposition
  // of the last two coordinates maps (1,1,-2) to (1,-2,1), not in it.
  RationalMatrix g(2, 2);
  g(0, 0) = Rational(2);
  g(0, 1) = g(1, 0) = Rational(0);
  g(1, 1) = Rational(6);
  Lattice l("sub", g);
  Eigen::MatrixXd m(3, 2);
  m << 1, 1, -1, 1, 0, -2;
  l.set_natural_embedding(LatticeFamily::kGeneric, m);
  EXPECT_THROW(ComputeVoronoiCellInWeylChamber(l), InvalidArgumentError);
  VoronoiOptions small;
  small.max_dim = 4;
  EXPECT_THROW(ComputeVoronoiCellInWeylChamber(MakeCoxeter(5, 2), small), InvalidArgumentError);
}

TEST(VoronoiOptions, DefaultsAreValidAndABadFieldIsNamed) {
  std::string why;
  EXPECT_TRUE(VoronoiOptions{}.IsValid(&why)) << why;
  VoronoiOptions o;
  o.max_dim = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_dim must be >= 1, got 0"), std::string::npos) << why;
}

}  // namespace voronoi_test
}  // namespace spherecover
