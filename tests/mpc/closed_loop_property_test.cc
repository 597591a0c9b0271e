// Copyright 2026 The spherecover Authors.
// Property test of the closed loop (paper Sec. III, Theorem 1 and (8)):
// Monte Carlo over many seeds and random perturbations.
//
//  1. Admissible perturbations (|g| <= mu): at every horizon boundary the
//     deviation of the true state from the predicted one, measured here
//     from the logged trajectory, never exceeds the constant bound
//     R* = eps e^{L delta} + mu (e^{L delta} - 1) / L of (8), evaluated by
//     the formula in this file (not by tube.h), and the controller reports
//     no violation.
//  2. Perturbations that violate the assumption (|g| up to 3 mu): the
//     boundaries where the measured state leaves the predicted ball are
//     counted independently from the logged trajectory and the tube radius
//     recomputed here (eps0 = 0 at the start and after a violation, eps
//     otherwise), and must equal the controller's own count, boundary by
//     boundary; |g| > mu must be flagged.
//
// Systems: xdot = a x + u with u = -k x in 2-D and 3-D (closed loop
// (a - k) x, L = |a - k| exactly; stable a = 0.5, k = 2) and the unstable
// xdot = x (u = 0, L = 1), where a constant push of mu makes Theorem 1 tight.
// Perturbations: random smooth admissible fields (simulation.h) and constant
// pushes of 0.999 mu in a random direction; violating: the same scaled by
// 3. Seeds are fixed and printed (tests/property_seed.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "mpc/test_maps.h"
#include "property_seed.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"

namespace spherecover::mpc {
namespace closed_loop_property_test {

using testing_support::PropertySeed;
using testing_support::SubSeed;

constexpr int kRunsPerSystem = 64;  // closed loops per system and property
constexpr int kHorizons = 8;        // horizons per closed loop

template <int N>
using Linear = test_maps::ScalarLinear<N>;
template <int N>
using Gain = test_maps::ScalarGain<N>;

// R(delta) of Theorem 1, written out here.
double Bound(double eps, double mu, double L, double delta) {
  return eps * std::exp(L * delta) + mu * std::expm1(L * delta) / L;
}

struct Setup {
  std::string name;
  double a, k, mu, eps, delta;
  double L() const { return std::fabs(a - k); }
};

Eigen::VectorXd RandomUnit(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = g(rng);
  return v.normalized();
}

// A perturbation of norm at most `scale` mu: random smooth, or a constant
// push (0.999 of the bound, so that rounding never decides).
Perturbation Draw(int n, double mu, double scale, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  if (seed % 2 == 0) {
    Perturbation p =
        RandomAdmissiblePerturbation(n, scale * mu, 2.0, seed, 1 + static_cast<int>(seed % 3));
    p.bound = mu;  // the claim the controller relies on
    return p;
  }
  const Eigen::VectorXd push = 0.999 * scale * mu * RandomUnit(n, rng);
  Perturbation p;
  p.name = "constant push";
  p.bound = mu;
  p.g = [push](double, const Eigen::VectorXd&, const Eigen::VectorXd&) { return push; };
  return p;
}

struct Counts {
  long long runs = 0, boundaries = 0, violations = 0, exceeded = 0;
  double worst = 0.0;  // max deviation / R*
};

template <int N>
void RunSystem(const Setup& s, std::uint64_t base, bool violate, Counts* counts) {
  const System sys = MakeFixedAutoDiffSystem<N, N>(s.name, Linear<N>{s.a}, s.mu);
  FeedbackPolicy policy(sys, MakeFixedAutoDiffMap<N, N>(Gain<N>{s.k}), 0.01);
  RobustCoverMpcOptions o;
  o.delta = s.delta;
  o.eps = s.eps;
  o.lipschitz = s.L();
  o.cover = RobustCoverMpcOptions::CoverKind::kOptimized;  // no Ceres
  o.threads = 1;
  o.cover_cache = std::make_shared<CoverCache>();
  RobustCoverMpc mpc(policy, o);
  const double steady = Bound(s.eps, s.mu, s.L(), s.delta);
  const double first = Bound(0.0, s.mu, s.L(), s.delta);
  for (int run = 0; run < kRunsPerSystem; ++run) {
    const std::uint64_t seed = SubSeed(base, static_cast<std::uint64_t>(run));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd x0(N);
    for (int i = 0; i < N; ++i) x0[i] = u(rng);
    const Perturbation g = Draw(N, s.mu, violate ? 3.0 : 1.0, seed);
    SCOPED_TRACE(s.name + (violate ? " (violating)" : "") + ", run seed " + std::to_string(seed) +
                 ", " + g.name);
    ClosedLoopOptions lo;
    lo.horizons = kHorizons;
    lo.log_covers = false;
    const ClosedLoopResult r = RunClosedLoop(mpc, g, x0, lo);
    ASSERT_EQ(r.boundaries.size(), static_cast<std::size_t>(kHorizons)) << r.termination;
    ASSERT_EQ(r.horizons.size(), r.boundaries.size());
    int mine = 0;
    bool previous_violated = true;  // the first horizon starts from eps0 = 0
    for (std::size_t k = 0; k < r.horizons.size(); ++k) {
      const HorizonLog& h = r.horizons[k];
      ASSERT_FALSE(h.nominal.empty());
      ASSERT_NEAR(h.nominal_times.back(), h.t0 + s.delta, 1e-9) << "the plan's knot at delta";
      const Eigen::VectorXd measured = h.states.back();
      const Eigen::VectorXd predicted = h.nominal.back();
      const double deviation = (measured - predicted).norm();
      const double radius = previous_violated ? first : steady;
      const BoundaryRecord& b = r.boundaries[k];
      EXPECT_NEAR(b.deviation, deviation, 1e-9) << "boundary " << b.k;
      // A deviation within 1e-9 of the radius could go either way.
      const bool ambiguous = std::fabs(deviation - radius) <= 1e-9 * radius;
      const bool outside = deviation > radius;
      if (!ambiguous) {
        EXPECT_EQ(b.violation, outside)
            << "boundary " << b.k << ": deviation " << deviation << ", radius " << radius;
      }
      mine += outside ? 1 : 0;
      previous_violated = b.violation;
      if (!violate) {
        EXPECT_LE(deviation, steady) << "boundary " << b.k << " exceeds the bound (8)";
        EXPECT_FALSE(b.violation);
        counts->worst = std::max(counts->worst, deviation / steady);
      }
      ++counts->boundaries;
    }
    EXPECT_EQ(mine, r.violations) << "violations counted from the trajectory";
    counts->violations += r.violations;
    if (!violate) {
      EXPECT_EQ(r.violations, 0);
      EXPECT_LE(r.max_boundary_deviation, steady);
      EXPECT_FALSE(r.perturbation_bound_exceeded) << "max |g| " << r.max_perturbation;
    } else {
      // The flag says exactly whether the run met |g| > mu.
      EXPECT_EQ(r.perturbation_bound_exceeded, r.max_perturbation > s.mu)
          << "max |g| " << r.max_perturbation;
      counts->exceeded += r.perturbation_bound_exceeded ? 1 : 0;
    }
    ++counts->runs;
    if (::testing::Test::HasFatalFailure()) return;
  }
}

const Setup kStable2{"stable 2-D", 0.5, 2.0, 0.2, 0.05, 0.2};
const Setup kStable3{"stable 3-D", 0.5, 2.0, 0.2, 0.05, 0.2};
const Setup kUnstable2{"unstable 2-D", 1.0, 0.0, 0.1, 0.02, 0.3};

TEST(ClosedLoopProperty, AdmissiblePerturbationsNeverExceedTheBound) {
  const std::uint64_t base =
      PropertySeed("ClosedLoopProperty.AdmissiblePerturbationsNeverExceedTheBound");
  const auto t0 = std::chrono::steady_clock::now();
  Counts c;
  RunSystem<2>(kStable2, SubSeed(base, 1), false, &c);
  RunSystem<3>(kStable3, SubSeed(base, 2), false, &c);
  RunSystem<2>(kUnstable2, SubSeed(base, 3), false, &c);
  std::printf(
      "[property] %lld closed loops, %lld boundaries, 0 violations expected (%lld); worst "
      "deviation / bound = %.6f; %.2f s\n",
      c.runs, c.boundaries, c.violations, c.worst,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  // The constant pushes on the unstable system come close to the bound, so
  // the check is not vacuous.
  EXPECT_GT(c.worst, 0.9);
}

TEST(ClosedLoopProperty, AViolatedAssumptionIsAlwaysReported) {
  const std::uint64_t base = PropertySeed("ClosedLoopProperty.AViolatedAssumptionIsAlwaysReported");
  const auto t0 = std::chrono::steady_clock::now();
  Counts c;
  RunSystem<2>(kStable2, SubSeed(base, 4), true, &c);
  RunSystem<3>(kStable3, SubSeed(base, 5), true, &c);
  RunSystem<2>(kUnstable2, SubSeed(base, 6), true, &c);
  std::printf(
      "[property] %lld closed loops with |g| up to 3 mu (%lld met |g| > mu), %lld boundaries, "
      "%lld violations reported and matched; %.2f s\n",
      c.runs, c.exceeded, c.boundaries, c.violations,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_GT(c.violations, 0) << "no violation was provoked: the check is vacuous";
}

}  // namespace closed_loop_property_test
}  // namespace spherecover::mpc
