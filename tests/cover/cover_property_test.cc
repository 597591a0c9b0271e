// Copyright 2026 The spherecover Authors.
// Property test: every cover the library produces passes an independent
// verifier, over thousands of random (n, R, eps).
//
// The verifier is written here and shares nothing with the library's
// certifiers (certificate.h): it evaluates the definition of a cover,
//   every x in B(c, R) has min_i |x - x_i| <= eps,
// at sample points by a linear scan over the centres, and climbs from the
// worst samples by a projected ascent of x -> min_i |x - x_i|. Samples are
// uniform in the ball, uniform on its boundary sphere (where the clip is
// decided) and at the deep holes of the scaled lattice that lie in the ball
// (where the gap is largest), moved by up to 1e-9 eps.
//
// For a lattice cover it also checks the clip: the nearest point p of the
// scaled, placed lattice to a sample x (found by the generic decoder, which
// decoder_property_test.cc checks against brute force) must be as close to
// x as the nearest kept centre is, i.e. the clip never drops the lattice
// point that covers a point of the ball (distances compared, so ties on a
// cell boundary are allowed either way).
//
// Cases: n = 1..8 with R/eps in [1, 4] (the range shrinks with n so that N
// stays in the hundreds), a few n in {12, 16, 24} with R/eps in [1, 1.25],
// eps log-uniform in [1e-3, 1e2], a random ball centre, the lattice "best"
// or Z^n, A_n* or D_n, and the centred or (n <= 3) optimised placement. Refined
// covers (FewerBalls, Ceres) in 2-D: a few (each costs seconds). The counts
// are constants below; docs/reliability.md gives them with the run time.
// Seeds are fixed and printed (tests/property_seed.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "property_seed.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"

namespace spherecover {
namespace cover_property_test {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing_support::PropertySeed;
using testing_support::SubSeed;

#ifdef SPHERECOVER_INSTRUMENTED
// The sanitizer build runs a prefix of the same draws (34 s for 150, 12 and
// 3 in the fresh-clone CI of a0dcce2).
constexpr int kLatticeCases = 100;  // random (n, R, eps, lattice, placement)
constexpr int kHighDimCases = 6;    // n in {12, 16, 24}, small R/eps
constexpr int kRefinedCases = 2;    // FewerBalls in 2-D (Ceres: seconds each)
#else
constexpr int kLatticeCases = 1000;  // random (n, R, eps, lattice, placement)
constexpr int kHighDimCases = 12;    // n in {12, 16, 24}, small R/eps
constexpr int kRefinedCases = 3;     // FewerBalls in 2-D (Ceres: seconds each)
#endif
constexpr int kInteriorSamples = 48;
constexpr int kBoundarySamples = 32;
constexpr int kHoleSamples = 16;
constexpr int kAscents = 3;
constexpr double kTol = 1e-9;               // relative to eps
constexpr std::int64_t kMaxCentres = 3000;  // larger covers are skipped

struct Gap {
  double value = 0.0;
  VectorXd where;
  long long evaluations = 0;
};

// min_i |x - x_i| by a linear scan.
double NearestCentreDistance(const MatrixXd& centers, const VectorXd& x, int* index = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < centers.cols(); ++i) {
    const double d = (centers.col(i) - x).squaredNorm();
    if (d < best) {
      best = d;
      if (index) *index = i;
    }
  }
  return std::sqrt(best);
}

VectorXd RandomUnit(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  VectorXd v(n);
  do {
    for (int i = 0; i < n; ++i) v[i] = g(rng);
  } while (v.norm() < 1e-12);
  return v / v.norm();
}

VectorXd ProjectToBall(const Ball& ball, const VectorXd& x) {
  const VectorXd d = x - ball.center;
  const double r = d.norm();
  return r <= ball.radius ? x : VectorXd(ball.center + d * (ball.radius / r));
}

// Projected ascent of the nearest-centre distance from x.
void Ascend(const BallCover& cover, VectorXd x, Gap* gap) {
  double h = 0.25 * cover.eps;
  int idx = 0;
  double f = NearestCentreDistance(cover.centers, x, &idx);
  for (int it = 0; it < 60 && h > 1e-7 * cover.eps; ++it) {
    const VectorXd dir = (x - cover.centers.col(idx)).normalized();
    const VectorXd y = ProjectToBall(cover.ball, x + h * dir);
    int j = 0;
    const double fy = NearestCentreDistance(cover.centers, y, &j);
    ++gap->evaluations;
    if (fy > f) {
      x = y;
      f = fy;
      idx = j;
    } else {
      h *= 0.5;
    }
  }
  if (f > gap->value) {
    gap->value = f;
    gap->where = x;
  }
}

// The independent verifier: the largest nearest-centre distance found over
// the samples and the ascents. `holes` are extra sample points (deep holes).
Gap SampledGap(const BallCover& cover, const std::vector<VectorXd>& holes, std::uint64_t seed) {
  const int n = cover.ball.dim();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, VectorXd>> samples;
  auto add = [&](const VectorXd& x) {
    samples.emplace_back(NearestCentreDistance(cover.centers, x), x);
  };
  // More interior samples for more centres (each cell gets a few).
  const int interior = std::clamp(8 * cover.count(), kInteriorSamples, 2000);
  for (int s = 0; s < interior; ++s)
    add(cover.ball.center + cover.ball.radius * std::pow(u(rng), 1.0 / n) * RandomUnit(n, rng));
  for (int s = 0; s < kBoundarySamples; ++s)
    add(cover.ball.center + cover.ball.radius * RandomUnit(n, rng));
  for (const VectorXd& h : holes) add(h);
  for (int i = 0; i < n; ++i) {  // the poles of the sphere along the axes
    VectorXd e = VectorXd::Zero(n);
    e[i] = cover.ball.radius;
    add(cover.ball.center + e);
    add(cover.ball.center - e);
  }
  Gap gap;
  gap.evaluations = static_cast<long long>(samples.size());
  std::sort(samples.begin(), samples.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  gap.value = samples.front().first;
  gap.where = samples.front().second;
  for (int a = 0; a < kAscents && a < static_cast<int>(samples.size()); ++a)
    Ascend(cover, samples[a].second, &gap);
  return gap;
}

// Deep holes of the scaled lattice in the ball (near the first centres and
// at random lattice translates), jittered by up to 1e-9 eps.
std::vector<VectorXd> DeepHoles(const BallCover& cover, const Lattice& lattice,
                                std::mt19937_64& rng) {
  std::vector<VectorXd> holes;
  const auto& cr = lattice.covering_radius();
  if (!cr || cr->deep_hole.size() != lattice.dim() || !cover.frame.valid()) return holes;
  std::uniform_int_distribution<int> pick(0, cover.count() - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 4 * kHoleSamples && static_cast<int>(holes.size()) < kHoleSamples; ++s) {
    const double sign = s % 2 == 0 ? 1.0 : -1.0;
    VectorXd h = cover.centers.col(pick(rng)) + sign * cover.frame.scale * cr->deep_hole;
    for (int i = 0; i < h.size(); ++i) h[i] += 1e-9 * cover.eps * u(rng);
    if ((h - cover.ball.center).norm() <= cover.ball.radius) holes.push_back(h);
  }
  return holes;
}

// The clip check: at x in the ball, the nearest lattice point of the placed
// lattice is no closer than the nearest centre (up to rounding).
::testing::AssertionResult ClipKeepsTheCoveringPoint(const BallCover& cover, const Lattice& lattice,
                                                     const ClosestPointDecoder& dec,
                                                     const VectorXd& x) {
  const double s = cover.frame.scale;
  const VectorXd shift = lattice.basis() * cover.frame.offset;
  const VectorXd z = (x - cover.ball.center) / s + shift;
  const VectorXd p = cover.ball.center + s * (dec.Closest(z) - shift);
  const double lattice_d = (x - p).norm();
  const double centre_d = NearestCentreDistance(cover.centers, x);
  if (centre_d <= lattice_d + kTol * cover.eps) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "the nearest lattice point " << p.transpose() << " (at " << lattice_d << ") of "
         << x.transpose() << " was clipped; nearest kept centre at " << centre_d;
}

struct RandomCase {
  int n = 0;
  double ratio = 0, eps = 0;
  std::string lattice;
  LatticeCoverOptions::Placement placement = LatticeCoverOptions::Placement::kCentered;
  VectorXd center;
};

double MaxRatio(int n) {
  switch (n) {
    case 1:
    case 2:
    case 3:
      return 4.0;
    case 4:
      return 3.0;
    case 5:
      return 2.2;
    case 6:
      return 1.9;
    case 7:
      return 1.6;
    default:
      return 1.45;
  }
}

RandomCase Draw(std::uint64_t seed, bool high_dim) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomCase c;
  if (high_dim) {
    const int dims[] = {12, 16, 24};
    c.n = dims[seed % 3];
    c.ratio = 1.0 + 0.25 * u(rng);
  } else {
    // n = 1..8, weighted towards the low dimensions used by MPC.
    const int dims[] = {1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 5, 5, 6, 6, 7, 8};
    c.n = dims[std::uniform_int_distribution<int>(0, 18)(rng)];
    c.ratio = 1.0 + (MaxRatio(c.n) - 1.0) * u(rng);
  }
  c.eps = std::pow(10.0, -3.0 + 5.0 * u(rng));
  const int which = std::uniform_int_distribution<int>(0, 3)(rng);
  const std::string ns = std::to_string(c.n);
  c.lattice = which == 0 ? "best" : which == 1 ? "Z" + ns : which == 2 ? "A" + ns + "*" : "D" + ns;
  if (c.lattice[0] == 'D' && c.n < 3) c.lattice = "best";
  // The offset search costs hundreds of clips (seconds from n = 5 on), so
  // the optimised placement is drawn for n <= 3 only.
  c.placement = (c.n <= 3 && u(rng) < 0.5) ? LatticeCoverOptions::Placement::kOptimized
                                           : LatticeCoverOptions::Placement::kCentered;
  c.center = VectorXd(c.n);
  for (int i = 0; i < c.n; ++i) c.center[i] = c.eps * 10.0 * (u(rng) - 0.5);
  return c;
}

std::string Describe(const RandomCase& c, std::uint64_t seed) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "case seed %llu: n = %d, R/eps = %.17g, eps = %.17g, lattice %s, %s",
                static_cast<unsigned long long>(seed), c.n, c.ratio, c.eps, c.lattice.c_str(),
                ToString(c.placement));
  return buf;
}

struct Totals {
  long long cases = 0, skipped = 0, centres = 0, samples = 0, clip_checks = 0;
  double worst_ratio = 0.0;  // max gap / eps
};

// Builds and verifies one lattice cover; false after a failure.
bool VerifyLatticeCase(std::uint64_t seed, bool high_dim, Totals* totals) {
  const RandomCase c = Draw(seed, high_dim);
  SCOPED_TRACE(Describe(c, seed));
  const Lattice& lattice = Catalog::Default().Resolve(c.lattice, c.n);
  Ball ball;
  ball.center = c.center;
  ball.radius = c.ratio * c.eps;
  LatticeCoverOptions options;
  options.placement = c.placement;
  options.optimization_starts = 2;
  options.seed = seed;
  // Thick lattices (Z^n, D_n) need far more centres in higher n; a case
  // whose estimated count exceeds kMaxCentres is skipped (and counted).
  LatticeCoverOptions probe = options;
  probe.max_points = 1;
  if (CountLatticeCover(ball, c.eps, lattice, probe).count > kMaxCentres) {
    ++totals->skipped;
    return true;
  }
  const BallCover cover = MakeLatticeCover(ball, c.eps, lattice, options);
  EXPECT_GE(cover.count(), 1);
  EXPECT_TRUE(cover.frame.valid());
  std::mt19937_64 rng(seed ^ 0x5eed);
  const std::vector<VectorXd> holes = DeepHoles(cover, lattice, rng);
  const Gap gap = SampledGap(cover, holes, seed + 1);
  EXPECT_LE(gap.value, c.eps * (1 + kTol)) << "uncovered point " << gap.where.transpose();
  totals->worst_ratio = std::max(totals->worst_ratio, gap.value / c.eps);
  // The clip check at a subset of the samples (the decoder is the cost).
  const auto dec = MakeGenericDecoder(lattice);
  std::mt19937_64 r2(seed + 2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<VectorXd> points = holes;
  for (int s = 0; s < 24; ++s) {
    const double t = s % 2 == 0 ? 1.0 : std::pow(u(r2), 1.0 / c.n);
    points.push_back(ball.center + ball.radius * t * RandomUnit(c.n, r2));
  }
  for (const VectorXd& x : points) {
    EXPECT_TRUE(ClipKeepsTheCoveringPoint(cover, lattice, *dec, x));
    ++totals->clip_checks;
  }
  ++totals->cases;
  totals->centres += cover.count();
  totals->samples += gap.evaluations;
  return !::testing::Test::HasFailure();
}

TEST(CoverProperty, LatticeCoversPassAnIndependentVerifier) {
  const std::uint64_t base = PropertySeed("CoverProperty.LatticeCoversPassAnIndependentVerifier");
  const auto t0 = std::chrono::steady_clock::now();
  Totals totals;
  const char* env = std::getenv("SPHERECOVER_PROPERTY_CASES");  // more (or fewer) cases on demand
  const int cases = env != nullptr && std::atoi(env) > 0 ? std::atoi(env) : kLatticeCases;
  for (int i = 0; i < cases; ++i) {
    const auto c0 = std::chrono::steady_clock::now();
    const std::uint64_t seed = SubSeed(base, static_cast<std::uint64_t>(i));
    if (!VerifyLatticeCase(seed, false, &totals)) return;
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    if (dt > 0.5)
      std::printf("[property] slow case (%.2f s): %s\n", dt,
                  Describe(Draw(seed, false), seed).c_str());
  }
  for (int i = 0; i < kHighDimCases; ++i)
    if (!VerifyLatticeCase(SubSeed(base, 1'000'000 + static_cast<std::uint64_t>(i)), true, &totals))
      return;
  std::printf(
      "[property] %lld lattice covers (%lld centres; %lld cases skipped as too large), %lld "
      "verifier "
      "evaluations, %lld clip checks; worst gap / eps = %.15g; %.2f s\n",
      totals.cases, totals.centres, totals.skipped, totals.samples, totals.clip_checks,
      totals.worst_ratio,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

TEST(CoverProperty, RefinedCoversPassAnIndependentVerifier) {
  const std::uint64_t base = PropertySeed("CoverProperty.RefinedCoversPassAnIndependentVerifier");
  const auto t0 = std::chrono::steady_clock::now();
  long long samples = 0;
  for (int i = 0; i < kRefinedCases; ++i) {
    const std::uint64_t seed = SubSeed(base, 2'000'000 + static_cast<std::uint64_t>(i));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int n = 2;
    const double ratio = 1.5 + 0.7 * u(rng);
    const double eps = std::pow(10.0, -2.0 + 2.0 * u(rng));
    char trace[160];
    std::snprintf(trace, sizeof trace, "refined case seed %llu: n = %d, R/eps = %.17g, eps = %.17g",
                  static_cast<unsigned long long>(seed), n, ratio, eps);
    SCOPED_TRACE(trace);
    Ball ball;
    ball.center = VectorXd::Constant(n, eps * (u(rng) - 0.5));
    ball.radius = ratio * eps;
    RefineOptions ro;
    ro.seed = seed;
    ro.starts = 4;
    const RefineSummary s = FewerBalls(ball, eps, best_covering(n), ro);
    const Gap gap = SampledGap(s.cover, {}, seed + 1);
    samples += gap.evaluations;
    EXPECT_LE(gap.value, eps * (1 + kTol)) << "uncovered point " << gap.where.transpose();
    EXPECT_LE(gap.value, s.radius * (1 + 1e-7) + 1e-15) << "the gap exceeds the certified radius";
    if (::testing::Test::HasFailure()) return;
  }
  std::printf("[property] %d refined covers, %lld verifier evaluations; %.2f s\n", kRefinedCases,
              samples,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

// The verifier can fail: with one centre removed (the one nearest the ball's
// centre, whose whole cell lies in the ball), every cover is caught.
TEST(CoverProperty, TheVerifierCatchesAMissingCentre) {
  const std::uint64_t base = PropertySeed("CoverProperty.TheVerifierCatchesAMissingCentre");
  int caught = 0, tried = 0;
  for (int i = 0; i < 40; ++i) {
    const std::uint64_t seed = SubSeed(base, 3'000'000 + static_cast<std::uint64_t>(i));
    RandomCase c = Draw(seed, false);
    c.n = 1 + i % 3;
    c.ratio = 2.5 + (i % 5) * 0.3;
    // Thin lattices: Z^n's uncovered pocket (min distance 1.15 rho in 3-D)
    // is too small for a sampling verifier to be sure to hit.
    if (c.lattice[0] == 'D' || c.lattice[0] == 'Z') c.lattice = "best";
    c.lattice = c.lattice == "best" ? "best"
                                    : c.lattice.substr(0, 1) + std::to_string(c.n) +
                                          (c.lattice.back() == '*' ? "*" : "");
    c.center = VectorXd::Zero(c.n);
    SCOPED_TRACE(Describe(c, seed));
    Ball ball;
    ball.center = c.center;
    ball.radius = c.ratio * c.eps;
    LatticeCoverOptions options;
    options.placement = c.placement;
    options.seed = seed;
    BallCover cover =
        MakeLatticeCover(ball, c.eps, Catalog::Default().Resolve(c.lattice, c.n), options);
    int drop = 0;
    NearestCentreDistance(cover.centers, ball.center, &drop);
    MatrixXd fewer(c.n, cover.count() - 1);
    for (int j = 0, k = 0; j < cover.count(); ++j)
      if (j != drop) fewer.col(k++) = cover.centers.col(j);
    cover.centers = fewer;
    ++tried;
    const Gap gap = SampledGap(cover, {}, seed + 1);
    if (gap.value > c.eps * (1 + kTol)) ++caught;
    EXPECT_GT(gap.value, c.eps * (1 + kTol)) << "a cover missing a centre passed";
  }
  std::printf("[property] a missing centre caught in %d of %d covers\n", caught, tried);
}

}  // namespace cover_property_test
}  // namespace spherecover
