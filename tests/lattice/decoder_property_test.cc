// Copyright 2026 The spherecover Authors.
// Property test: every exact decoder agrees with brute force.
//
// For the catalog lattices of every family with a fast decoder (Z^n, D_n,
// D_n*, A_n, A_n*, E8, Leech), MakeDecoder must pick that family's decoder,
// and both it and the generic decoder (MakeGenericDecoder, also run on
// lattices without a fast decoder: E6, E7 and their duals, Coxeter lattices)
// must return a nearest lattice point for random queries.
//
// Oracle (written here, independent of the decoders). For a query x and the
// decoder's answer q, every lattice point p with |x - p| <= |x - q| is
// enumerated: p = M c with M an LLL-reduced basis (the library's LllReduce,
// which only changes the speed: it is checked below to be unimodular, so M
// generates the same lattice) and c in the box that a sphere enumeration
// (Fincke-Pohst on M = Q R) narrows level by level. The true nearest point
// lies in that ball, so q is correct iff no enumerated point is closer. The
// radius is capped by the certified covering radius rho (no lattice point
// is farther than rho from its query's nearest point), which bounds the work
// and is itself checked: |x - q| <= rho (1 + 1e-9). q must be a lattice
// point (integral coefficients). Ties are compared by distance, not by the
// point returned.
//
// Queries (kQueriesPerLattice per lattice, split evenly): uniform in a box
// of coefficients [-4, 4]^n; points within 1e-9 of a Voronoi facet (the
// midpoint of 0 and a short vector v, moved along the facet and by +-1e-9
// across it), where two nearest points tie; and deep holes of the lattice
// (the stored covering-radius witness, translated by a random lattice
// vector, moved by up to 1e-9), where the most points tie. Seeds are fixed
// and printed (tests/property_seed.h; SPHERECOVER_PROPERTY_SEED overrides).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "property_seed.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {
namespace decoder_property_test {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing_support::PropertySeed;
using testing_support::SubSeed;

// Queries per lattice and decoder; the test's size is set by this constant
// (docs/reliability.md gives the total and the time).
constexpr int kQueriesPerLattice = 300;
// Leech: each query's enumeration visits ~1e4-1e5 nodes.
constexpr int kLeechQueries = 60;

// Brute force: all lattice points within a radius of a query.
class BruteForce {
 public:
  explicit BruteForce(const Lattice& lattice) : n_(lattice.dim()) {
    const IntMatrix U = LllReduce(lattice.gram());
    const MatrixXd Ud = U.cast<double>();
    EXPECT_NEAR(std::fabs(Ud.determinant()), 1.0, 1e-9) << "LLL transform not unimodular";
    M_ = lattice.basis() * Ud;
    Eigen::HouseholderQR<MatrixXd> qr(M_);
    Q_ = qr.householderQ();
    R_ = qr.matrixQR().triangularView<Eigen::Upper>();
    Minv_ = M_.inverse();
  }
  // The smallest squared distance from x to a lattice point, among those
  // within sqrt(r2) (+inf if none).
  double MinDistance2(const VectorXd& x, double r2, long long* visited) const {
    const VectorXd y = Q_.transpose() * x;
    std::vector<double> c(static_cast<std::size_t>(n_), 0.0);
    double best = std::numeric_limits<double>::infinity();
    Recurse(y, n_ - 1, 0.0, r2, &c, &best, visited);
    return best;
  }
  // Is p a lattice point (integral coefficients in the reduced basis)?
  bool Member(const VectorXd& p) const {
    const VectorXd c = Minv_ * p;
    for (int i = 0; i < n_; ++i)
      if (std::fabs(c[i] - std::round(c[i])) > 1e-6) return false;
    return true;
  }
  const MatrixXd& basis() const { return M_; }

 private:
  void Recurse(const VectorXd& y, int i, double partial, double r2, std::vector<double>* c,
               double* best, long long* visited) const {
    ++*visited;
    double s = y[i];
    for (int j = i + 1; j < n_; ++j) s -= R_(i, j) * (*c)[static_cast<std::size_t>(j)];
    const double rii = R_(i, i);
    const double center = s / rii;
    const double room = r2 - partial;
    if (room < 0) return;
    const double half = std::sqrt(room) / std::fabs(rii);
    const double lo = std::ceil(center - half - 1e-9), hi = std::floor(center + half + 1e-9);
    for (double k = lo; k <= hi; k += 1.0) {
      const double d = s - rii * k;
      const double p = partial + d * d;
      if (p > r2 * (1 + 1e-12) + 1e-300) continue;
      (*c)[static_cast<std::size_t>(i)] = k;
      if (i == 0) {
        if (p < *best) *best = p;
      } else {
        Recurse(y, i - 1, p, r2, c, best, visited);
      }
    }
    (*c)[static_cast<std::size_t>(i)] = 0.0;
  }

  int n_;
  MatrixXd M_, Q_, R_, Minv_;
};

// The queries of one lattice, in its Cholesky frame.
std::vector<VectorXd> Queries(const Lattice& lattice, const BruteForce& bf, int count,
                              std::uint64_t seed) {
  const int n = lattice.dim();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unif(-4.0, 4.0), unit(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const MatrixXd& M = bf.basis();
  auto lattice_vector = [&]() {
    VectorXd c(n);
    for (int i = 0; i < n; ++i) c[i] = std::round(unif(rng));
    return VectorXd(M * c);
  };
  std::vector<VectorXd> out;
  const int third = count / 3;
  for (int q = 0; q < third; ++q) {
    VectorXd c(n);
    for (int i = 0; i < n; ++i) c[i] = unif(rng);
    out.push_back(M * c);
  }
  // Facets: v a short vector of the reduced basis or a sum of two.
  for (int q = 0; q < third; ++q) {
    std::uniform_int_distribution<int> pick(0, n - 1);
    VectorXd v = M.col(pick(rng));
    if (n > 1 && q % 2 == 1) v += (q % 4 == 1 ? 1.0 : -1.0) * M.col(pick(rng));
    if (v.norm() == 0) v = M.col(0);
    VectorXd t(n);
    for (int i = 0; i < n; ++i) t[i] = normal(rng);
    t -= (t.dot(v) / v.squaredNorm()) * v;  // along the facet
    const double across = (q % 3 == 0 ? 0.0 : q % 3 == 1 ? 1e-9 : -1e-9);
    const double along = 0.3 * v.norm() * unit(rng) / std::max(1e-300, t.norm());
    out.push_back(lattice_vector() + 0.5 * v + along * t + across * v / v.norm());
  }
  const Eigen::VectorXd hole =
      lattice.covering_radius() ? lattice.covering_radius()->deep_hole : Eigen::VectorXd();
  while (static_cast<int>(out.size()) < count) {
    if (hole.size() != n) {
      VectorXd c(n);
      for (int i = 0; i < n; ++i) c[i] = unif(rng);
      out.push_back(M * c);
      continue;
    }
    VectorXd jitter(n);
    for (int i = 0; i < n; ++i) jitter[i] = 1e-9 * unit(rng);
    const double sign = (out.size() % 2 == 0) ? 1.0 : -1.0;
    out.push_back(lattice_vector() + sign * hole +
                  (out.size() % 3 == 0 ? VectorXd::Zero(n) : jitter));
  }
  return out;
}

struct Tally {
  long long queries = 0;
  long long visited = 0;
};

// Checks one decoder on one lattice; returns false after the first failure.
bool CheckDecoder(const Lattice& lattice, const ClosestPointDecoder& dec, const BruteForce& bf,
                  int count, std::uint64_t seed, Tally* tally) {
  SCOPED_TRACE(dec.name() + " on " + lattice.name() + ", seed " + std::to_string(seed));
  const double rho = std::sqrt(lattice.covering_radius()->squared);
  for (const VectorXd& x : Queries(lattice, bf, count, seed)) {
    const VectorXd q = dec.Closest(x);
    VectorXd u = x;
    dec.ClosestUnchecked(u.data(), u.data());
    EXPECT_EQ(u, q) << "ClosestUnchecked differs at " << x.transpose();
    EXPECT_TRUE(bf.Member(q)) << "not a lattice point: " << q.transpose();
    const double d2 = (x - q).squaredNorm();
    EXPECT_LE(std::sqrt(d2), rho * (1 + 1e-9)) << "beyond the covering radius at " << x.transpose();
    // Every lattice point at most as far as q (or rho) from x.
    const double r2 = std::min(d2, rho * rho) * (1 + 1e-9) + 1e-18;
    const double best = bf.MinDistance2(x, r2, &tally->visited);
    const double tol = 1e-9 * (1 + x.squaredNorm());
    EXPECT_LE(d2, best + tol) << "a closer lattice point exists: |x - q|^2 = " << d2
                              << ", brute force " << best << " at " << x.transpose();
    ++tally->queries;
    if (::testing::Test::HasFailure()) return false;
  }
  return true;
}

struct Case {
  std::string lattice;
  std::string fast;  // expected MakeDecoder name ("generic" for none)
  int queries;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 12})
    cases.push_back({"Z" + std::to_string(n), "Zn", kQueriesPerLattice});
  for (int n : {3, 4, 5, 6, 7, 8, 12}) {
    cases.push_back({"D" + std::to_string(n), "Dn", kQueriesPerLattice});
    cases.push_back({"D" + std::to_string(n) + "*", "Dn*", kQueriesPerLattice});
  }
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 12, 16}) {
    cases.push_back({"A" + std::to_string(n), "An", kQueriesPerLattice});
    cases.push_back({"A" + std::to_string(n) + "*", "An*", kQueriesPerLattice});
  }
  cases.push_back({"E8", "E8", kQueriesPerLattice});
  cases.push_back({"Leech", "Leech-hexacode", kLeechQueries});
  for (const char* name : {"E6", "E6*", "E7", "E7*", "A5^2", "A7^2", "A8^3"})
    cases.push_back({name, "generic", kQueriesPerLattice});
  return cases;
}

TEST(DecoderProperty, EveryDecoderAgreesWithBruteForce) {
  const std::uint64_t base = PropertySeed("DecoderProperty.EveryDecoderAgreesWithBruteForce");
  const auto t0 = std::chrono::steady_clock::now();
  Tally fast, generic;
  int lattices = 0;
  std::uint64_t i = 0;
  for (const Case& c : Cases()) {
    const Lattice* lattice = Catalog::Default().Find(c.lattice);
    ASSERT_NE(lattice, nullptr) << c.lattice;
    ASSERT_TRUE(lattice->covering_radius().has_value()) << c.lattice;
    ++lattices;
    const BruteForce bf(*lattice);
    const auto dec = MakeDecoder(*lattice);
    EXPECT_EQ(dec->name(), c.fast) << c.lattice;
    if (!CheckDecoder(*lattice, *dec, bf, c.queries, SubSeed(base, i++), &fast)) return;
    if (c.fast != "generic") {
      // The generic decoder on the same lattice and queries (Leech: fewer,
      // it costs ~0.4 ms a query).
      const auto gen = MakeGenericDecoder(*lattice);
      const int count = c.lattice == "Leech" ? kLeechQueries / 2 : c.queries;
      if (!CheckDecoder(*lattice, *gen, bf, count, SubSeed(base, i++), &generic)) return;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[property] %d lattices; %lld fast-decoder and %lld generic-decoder queries; "
      "%lld enumeration nodes; %.2f s\n",
      lattices, fast.queries, generic.queries, fast.visited + generic.visited, seconds);
}

// The oracle can fail: a decoder that answers the second-nearest point
// (here: the nearest point plus a shortest vector) is caught.
TEST(DecoderProperty, TheOracleCatchesAWrongAnswer) {
  const Lattice& lattice = Catalog::Default().Get("E8");
  const BruteForce bf(lattice);
  const auto dec = MakeDecoder(lattice);
  const VectorXd x = VectorXd::Constant(8, 0.1);
  const VectorXd wrong = dec->Closest(x) + bf.basis().col(0);
  long long visited = 0;
  const double d2 = (x - wrong).squaredNorm();
  EXPECT_LT(bf.MinDistance2(x, d2 * (1 + 1e-9), &visited), d2 - 1e-6);
}

}  // namespace decoder_property_test
}  // namespace spherecover
