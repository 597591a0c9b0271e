// Copyright 2026 The spherecover Authors.
// Tests of the adversarial covering-radius search.
//
// The search returns a distance to the nearest lattice point, so with an
// exact decoder it can never exceed the true covering radius (Conway &
// Sloane, SPLAG ch. 4: Z^n n/4, A2 2/3 at minimal norm 2, A3* 5/16 at
// minimal norm 3/4, E8 1), and on small lattices it should reach it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lattice/dynkin_grams.h"
#include "spherecover/core/error.h"
#include "spherecover/core/rational.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace adversarial_test {

using testing_grams::Cartan;
using testing_grams::Chain;
using testing_grams::E8Gram;

AdversarialOptions Options(std::int64_t starts, int iterations, std::uint64_t seed) {
  AdversarialOptions o;
  o.random_starts = starts;
  o.ascent_iterations = iterations;
  o.seed = seed;
  return o;
}

void ExpectReaches(const Lattice& lat, double rho2, std::int64_t starts, double rel_tol) {
  const auto decoder = MakeGenericDecoder(lat);
  const AdversarialResult r = AdversarialCoveringSearch(lat, *decoder, Options(starts, 300, 7));
  EXPECT_LE(r.max_distance_squared, rho2 * (1 + 1e-9)) << lat.name() << " seed " << r.seed;
  EXPECT_GE(r.max_distance_squared, rho2 * (1 - rel_tol)) << lat.name() << " seed " << r.seed;
  EXPECT_GE(r.samples, starts);
  // The reported point is at the reported distance.
  const Eigen::VectorXd p = decoder->Closest(r.point);
  EXPECT_NEAR((r.point - p).squaredNorm(), r.max_distance_squared, 1e-12 * rho2);
}

TEST(AdversarialTest, ReachesKnownCoveringRadii) {
  ExpectReaches(Lattice("Z3", RationalMatrix::Identity(3)), 0.75, 50, 1e-6);
  ExpectReaches(Lattice("A2", Cartan(2, Chain(2))), 2.0 / 3, 50, 1e-6);
  ExpectReaches(Lattice("A3*", Inverse(Cartan(3, Chain(3)))), 5.0 / 16, 50, 1e-6);
  ExpectReaches(Lattice("E8", E8Gram()), 1.0, 300, 1e-4);
}

TEST(AdversarialTest, NeverExceedsTheExactRadius) {
  // A skewed lattice with no symmetry: the exact value from the Voronoi
  // cell bounds every sample.
  RationalMatrix g(4, 4);
  const std::int64_t entries[4][4] = {{7, 2, -1, 3}, {2, 9, 4, -2}, {-1, 4, 8, 1}, {3, -2, 1, 10}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) g(i, j) = Rational(entries[i][j]);
  const Lattice lat("skew4", g);
  const double rho2 = ComputeVoronoiCell(lat).covering_radius_squared;
  const auto decoder = MakeGenericDecoder(lat);
  const AdversarialResult r = AdversarialCoveringSearch(lat, *decoder, Options(200, 300, 3));
  EXPECT_LE(r.max_distance_squared, rho2 * (1 + 1e-9));
  EXPECT_GE(r.max_distance_squared, rho2 * (1 - 1e-4)) << "seed " << r.seed;
}

TEST(AdversarialTest, DeterministicForASeed) {
  const Lattice lat("E8", E8Gram());
  const auto decoder = MakeGenericDecoder(lat);
  const AdversarialResult a = AdversarialCoveringSearch(lat, *decoder, Options(20, 50, 11));
  const AdversarialResult b = AdversarialCoveringSearch(lat, *decoder, Options(20, 50, 11));
  EXPECT_EQ(a.max_distance_squared, b.max_distance_squared);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.seed, 11u);
  const AdversarialResult c = AdversarialCoveringSearch(lat, *decoder, Options(20, 50, 12));
  EXPECT_NE(a.point, c.point);
}

TEST(AdversarialTest, ZeroIterationsIsPureSampling) {
  const Lattice lat("Z2", RationalMatrix::Identity(2));
  const auto decoder = MakeGenericDecoder(lat);
  const AdversarialResult r = AdversarialCoveringSearch(lat, *decoder, Options(100, 0, 5));
  EXPECT_EQ(r.samples, 100);
  EXPECT_LE(r.max_distance_squared, 0.5);
  EXPECT_GT(r.max_distance_squared, 0.3);
}

TEST(AdversarialTest, RejectsMisuse) {
  const Lattice z3("Z3", RationalMatrix::Identity(3));
  const Lattice z2("Z2", RationalMatrix::Identity(2));
  const auto decoder2 = MakeGenericDecoder(z2);
  EXPECT_THROW(AdversarialCoveringSearch(z3, *decoder2), InvalidArgumentError);
  const auto decoder3 = MakeGenericDecoder(z3);
  EXPECT_THROW(AdversarialCoveringSearch(z3, *decoder3, Options(0, 10, 1)), InvalidArgumentError);
  EXPECT_THROW(AdversarialCoveringSearch(z3, *decoder3, Options(10, -1, 1)), InvalidArgumentError);
}

TEST(AdversarialOptions, DefaultsAreValidAndABadFieldIsNamed) {
  std::string why;
  EXPECT_TRUE(AdversarialOptions{}.IsValid(&why)) << why;
  AdversarialOptions o;
  o.random_starts = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("random_starts must be >= 1, got 0"), std::string::npos) << why;
  o = AdversarialOptions{};
  o.ascent_iterations = -2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("ascent_iterations must be >= 0, got -2"), std::string::npos) << why;
  EXPECT_FALSE(o.IsValid(nullptr));
}

}  // namespace adversarial_test
}  // namespace spherecover
