// Copyright 2026 The spherecover Authors.
// The tube inside the horizon (RobustCoverMpc::Monitor, RunClosedLoop's dense
// check): Theorem 1 bounds |x(t) - xhat(t)| by R(t) for every t of the
// horizon, and Sec. III-C's feasibility rests on that, so an exceedance
// inside a horizon is reported with its time and size even when the
// boundary passes; with the correct rate none is reported, also where the
// bound is attained. And the closed loop records what it assumed (L, l,
// eps, eps0, delta, mu, cover, lattice, metric).
//
// Oracles, all closed forms written out here:
//  - the nominal loop x' = a x (the plant x' = u under u = a x, a = 0.5):
//    xhat(s) = c e^{a s} from the plan's start c;
//  - a disturbance of norm mu along e = x - xhat keeps e on its line and
//    |e|' = a |e| + sigma mu exactly (sigma = +1 outward, -1 inward;
//    docs/theory.md, 1a: the bound is attained for a symmetric A), so from
//    |e(0)| = d, outward up to tau and inward after,
//      r(s) = d e^{a s} + mu (e^{a s} - 1) / a                  (s <= tau),
//      r(s) = r(tau) e^{a (s - tau)} - mu (e^{a (s - tau)} - 1) / a;
//    tau = ln(2E / (E + 1 + a eps (E - 1) / mu)) / a, E = e^{a delta}, makes
//    r(delta) = eps from d = eps, so that in 1-D the state returns to a deep
//    hole of the cover (Z1 scaled to covering radius eps: centres 2 eps
//    apart) and every horizon starts at distance eps again;
//  - R(s) = eps e^{b s} + mu (e^{b s} - 1) / b for the rate b the controller
//    is told (b = 0.9 a: L 10 % too small, issue 24).
// The true states of the controller-level tests are these formulas, not an
// integration; the closed-loop tests integrate them (Dormand-Prince, 1e-9).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"

namespace spherecover::mpc {
namespace in_horizon_test {

constexpr double kA = 0.5;  // the true rate: L = l = a for x' = a x
constexpr double kMu = 0.05;
constexpr double kDelta = 0.2;
constexpr double kEps = 0.02;

template <int N>
struct Integrator {
  template <typename T>
  void operator()(const T* /*x*/, const T* u, T* xdot) const {
    for (int i = 0; i < N; ++i) xdot[i] = u[i];
  }
};

template <int N>
struct Gain {
  template <typename T>
  void operator()(const T* x, T* u) const {
    for (int i = 0; i < N; ++i) u[i] = kA * x[i];
  }
};

template <int N>
FeedbackPolicy Policy() {
  return FeedbackPolicy(MakeFixedAutoDiffSystem<N, N>("x' = u", Integrator<N>{}, kMu),
                        MakeFixedAutoDiffMap<N, N>(Gain<N>{}), 0.05, "u = 0.5 x");
}

RobustCoverMpcOptions Options(double lipschitz, double eps0) {
  RobustCoverMpcOptions o;
  o.delta = kDelta;
  o.eps = kEps;
  o.eps0 = eps0;
  o.lipschitz = lipschitz;
  // The centred cover needs no offset search; the in-horizon check does not
  // depend on the cover kind.
  o.cover = RobustCoverMpcOptions::CoverKind::kCentered;
  o.threads = 1;
  return o;
}

// R(s) of Theorem 1 at rate b from start uncertainty e0 (b != 0 here).
double Tube(double e0, double b, double s) {
  return e0 * std::exp(b * s) + kMu * std::expm1(b * s) / b;
}

// |e(s)| from |e(0)| = d under the disturbance outward up to tau, inward after.
double Deviation(double d, double tau, double s) {
  const double up = std::min(s, tau);
  const double r = d * std::exp(kA * up) + kMu * std::expm1(kA * up) / kA;
  if (s <= tau) return r;
  return r * std::exp(kA * (s - tau)) - kMu * std::expm1(kA * (s - tau)) / kA;
}

// The switch that brings |e| from eps back to eps at delta (file header).
double SwitchTime() {
  const double big_e = std::exp(kA * kDelta);
  return std::log(2 * big_e / (big_e + 1 + kA * kEps * (big_e - 1) / kMu)) / kA;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

struct Tally {
  int checks = 0, exceeded = 0, exceeded_horizons = 0, violations = 0;
  double max_excess = -std::numeric_limits<double>::infinity();  // over every check
  double max_tolerance = 0.0;
  double first_in = 1.0, last_in = 0.0;  // range of s of the exceedances
  bool ok = true;
};

// Drives the 1-D loop from x0 with the true state at distance eps over
// `horizons` horizons, monitoring at s = j delta / points (j = 1..points-1),
// the true state from the closed form; checks every record against it, with the
// controller told the rate `told`. Stops at the first failed check.
void DriveSwitching(RobustCoverMpc& mpc, double told, double start, int horizons, int points,
                    Tally* out) {
  const double tau = SwitchTime();
  Tally& tally = *out;
  Eigen::VectorXd x0(1);
  x0 << start;
  mpc.Reset(x0);
  Eigen::VectorXd x = x0.array() + kEps;  // |x(0) - x0| = eps0 = eps
  for (int k = 0; k < horizons && tally.ok; ++k) {
    const double c = mpc.current_plan().start[0];
    const double t0 = mpc.horizon_start();
    const double d = std::fabs(x[0] - c);
    const double dir = x[0] >= c ? 1.0 : -1.0;
    // Every horizon starts at a deep hole of the cover, so the start
    // uncertainty of R is attained (up to the prediction's error, some
    // 3e-10 |c| at the plan's step 0.05).
    if (!(std::fabs(d - kEps) < 1e-9)) {
      ADD_FAILURE() << "horizon " << k << ": start at " << d << " from the plan, expected eps";
      tally.ok = false;
      break;
    }
    bool any = false;
    for (int j = 1; j < points; ++j) {
      const double s = kDelta * j / points;
      const double r = Deviation(d, tau, s);
      Eigen::VectorXd truth(1);
      truth << c * std::exp(kA * s) + dir * r;
      const InHorizonRecord rec = mpc.Monitor(t0 + s, truth);
      const double tube = Tube(kEps, told, s);
      ++tally.checks;
      tally.max_excess = std::max(tally.max_excess, rec.excess);
      tally.max_tolerance = std::max(tally.max_tolerance, rec.tolerance);
      // The measured deviation is the closed form up to the nominal state's
      // integration error; R(s) is the closed form up to rounding.
      const bool sizes = rec.horizon == k && rec.time == t0 + s &&
                         std::fabs(rec.elapsed - s) <= 1e-15 &&
                         std::fabs(rec.deviation - r) <= rec.integration_error + 1e-15 &&
                         std::fabs(rec.tube_radius - tube) <= 1e-15 &&
                         std::fabs(rec.excess - (r - tube)) <= rec.integration_error + 2e-15 &&
                         rec.tolerance >= rec.integration_error && rec.tolerance < 1e-8;
      // Exceeded exactly where the closed form says, away from a crossing
      // closer than the tolerance.
      const bool decided = std::fabs(r - tube) < 1e-8 || rec.exceeded == (r > tube);
      if (!sizes || !decided) {
        ADD_FAILURE() << "horizon " << k << ", s = " << s << ": deviation " << rec.deviation
                      << " (closed form " << r << "), R " << rec.tube_radius << " (closed form "
                      << tube << "), excess " << rec.excess << ", tolerance " << rec.tolerance
                      << ", exceeded " << rec.exceeded;
        tally.ok = false;
        break;
      }
      if (rec.exceeded) {
        ++tally.exceeded;
        any = true;
        tally.first_in = std::min(tally.first_in, s);
        tally.last_in = std::max(tally.last_in, s);
      }
    }
    tally.exceeded_horizons += any ? 1 : 0;
    Eigen::VectorXd end(1);
    end << c * std::exp(kA * kDelta) + dir * Deviation(d, tau, kDelta);
    const BoundaryRecord& b = mpc.Boundary(end);
    tally.violations += b.violation ? 1 : 0;
    x = end;
  }
}

TEST(InHorizon, ATooSmallLBreaksTheTubeInsideWhileTheBoundariesPass) {
  // Issue 24: L 10 % too small. The disturbance pushes out until tau and
  // back in after, so the deviation rises above the told R(s) inside every
  // horizon and is back below R(delta) at its end: the boundary test sees
  // nothing, the monitor sees every exceedance.
  const auto start = std::chrono::steady_clock::now();
  const FeedbackPolicy policy = Policy<1>();
  const double told = 0.9 * kA;
  RobustCoverMpc mpc(policy, Options(told, kEps));
  constexpr int kHorizons = 20;
  Tally t;
  DriveSwitching(mpc, told, 0.1, kHorizons, 20, &t);
  ASSERT_TRUE(t.ok);
  // Where the closed forms cross after the switch: r(s) = R(s), by bisection.
  const double tau = SwitchTime();
  double lo = tau, hi = kDelta;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (Deviation(kEps, tau, mid) > Tube(kEps, told, mid) ? lo : hi) = mid;
  }
  std::printf(
      "L = 0.9 a: %d of %d checks exceeded in %d of %d horizons, s in [%.3f, %.3f] (closed form "
      "(0, %.5f)), "
      "largest excess %.3g (tolerance <= %.3g), %d boundary violations; %.3f s\n",
      t.exceeded, t.checks, t.exceeded_horizons, kHorizons, t.first_in, t.last_in, lo, t.max_excess,
      t.max_tolerance, t.violations, Seconds(start));
  EXPECT_EQ(t.violations, 0);
  EXPECT_EQ(mpc.violations(), 0);
  EXPECT_EQ(t.exceeded_horizons, kHorizons);
  // s = 0.01 .. 0.07 of each horizon lie in (0, 0.0785).
  EXPECT_EQ(t.exceeded, 7 * kHorizons);
  EXPECT_GT(lo, 0.07);
  EXPECT_LT(lo, 0.08);
  EXPECT_GT(t.max_excess, 1e4 * t.max_tolerance);
  EXPECT_EQ(mpc.monitored(), t.checks);
  ASSERT_EQ(static_cast<int>(mpc.exceedances().size()), t.exceeded);
  for (const InHorizonRecord& e : mpc.exceedances()) {
    EXPECT_TRUE(e.exceeded);
    EXPECT_GT(e.excess, e.tolerance);
    EXPECT_GT(e.elapsed, 0.0);
    EXPECT_LT(e.elapsed, lo);
    EXPECT_DOUBLE_EQ(e.time, e.horizon * kDelta + e.elapsed);
  }
}

TEST(InHorizon, TheCorrectLRaisesNoAlarmWhereTheBoundIsAttained) {
  // The same loop told the true rate: from d = eps the outward phase attains
  // R(s) exactly at every check up to tau, which a slack of rounding alone
  // would flag (docs/theory.md, 5a). Dense checks (19 per horizon) make the
  // nominal's steps short; sparse ones (s = 0.05, 0.1, 0.15) leave the
  // plan's own step of 0.05 and a larger integration error.
  const auto start = std::chrono::steady_clock::now();
  const FeedbackPolicy policy = Policy<1>();
  RobustCoverMpc mpc(policy, Options(kA, kEps));
  // Three starts of 20 horizons each (|c| stays below 0.1 e^2 = 0.74).
  constexpr int kHorizons = 60;
  for (int points : {20, 4}) {
    Tally t;
    for (double x0 : {0.1, -0.08, 0.05}) {
      DriveSwitching(mpc, kA, x0, kHorizons / 3, points, &t);
      ASSERT_TRUE(t.ok);
      EXPECT_TRUE(mpc.exceedances().empty());
    }
    std::printf(
        "L = a, %d points per horizon: %d checks over %d horizons, %d exceeded, largest excess "
        "%.3g (tolerance "
        "<= %.3g); %.3f s\n",
        points - 1, t.checks, kHorizons, t.exceeded, t.max_excess, t.max_tolerance, Seconds(start));
    EXPECT_EQ(t.exceeded, 0);
    EXPECT_EQ(t.violations, 0);
    // Attained: the largest excess is the integration error, not a margin.
    EXPECT_GT(t.max_excess, -1e-9);
    EXPECT_LE(t.max_excess, t.max_tolerance);
  }
}

// g = c_g (x - xhat) / |x - xhat| with xhat(t) = c e^{a (t - t_k)} the exact
// nominal state of the applied plan (c / |c| while the two coincide).
template <int N>
Perturbation Outward(const RobustCoverMpc& mpc, double c_g) {
  Perturbation g;
  g.name = "outward";
  g.bound = c_g;
  g.g = [&mpc, c_g](double t, const Eigen::VectorXd& x, const Eigen::VectorXd&) {
    const Eigen::VectorXd c = mpc.current_plan().start;
    const Eigen::VectorXd e = x - c * std::exp(kA * (t - mpc.horizon_start()));
    const double norm = e.norm();
    if (norm < 1e-14) return Eigen::VectorXd(c_g * c.normalized());
    return Eigen::VectorXd(c_g * e / norm);
  };
  return g;
}

TEST(InHorizon, TheClosedLoopReportsEveryExceedanceAtItsTime) {
  // L 10 % too small under an outward disturbance of norm mu in 2-D: every
  // boundary is a violation (the deviation rises monotonically above the
  // told R), each re-plans from the measured state, so every horizon starts
  // exactly and its excess at s is the closed form
  //   mu ((e^{a s} - 1) / a - (e^{b s} - 1) / b),
  // at every point the integrator returns inside it.
  const auto start = std::chrono::steady_clock::now();
  const FeedbackPolicy policy = Policy<2>();
  const double told = 0.9 * kA;
  RobustCoverMpc mpc(policy, Options(told, 0.0));
  ClosedLoopOptions lo;
  lo.horizons = 8;
  lo.monitor_points_per_horizon = 9;
  lo.log_covers = false;
  const ClosedLoopResult r =
      RunClosedLoop(mpc, Outward<2>(mpc, kMu), Eigen::Vector2d(0.8, -0.6), lo);
  ASSERT_EQ(r.boundaries.size(), 8u);
  int interior = 0;
  for (const HorizonLog& h : r.horizons) {
    for (double t : h.times) interior += t > h.t0 && t < h.t0 + kDelta ? 1 : 0;
    // The monitor's own points are output times of the integrator.
    for (int j = 1; j <= 9; ++j) {
      const double want = h.t0 + kDelta * j / 10;
      EXPECT_TRUE(std::find(h.times.begin(), h.times.end(), want) != h.times.end()) << want;
    }
  }
  std::printf(
      "closed loop, L = 0.9 a: %d checks, %d exceeded in %d horizons, %d violations; %.3f s\n",
      r.in_horizon_checks, r.in_horizon_exceedance_count, r.in_horizon_exceeded_horizons,
      r.violations, Seconds(start));
  EXPECT_EQ(r.violations, 8);
  EXPECT_GE(interior, 8 * 9);
  EXPECT_EQ(r.in_horizon_checks, interior);
  EXPECT_EQ(r.in_horizon_exceedance_count, interior);
  ASSERT_EQ(static_cast<int>(r.in_horizon_exceedances.size()), interior);
  EXPECT_EQ(r.in_horizon_exceeded_horizons, 8);
  for (const InHorizonRecord& e : r.in_horizon_exceedances) {
    ASSERT_GE(e.horizon, 0);
    ASSERT_LT(e.horizon, 8);
    const HorizonLog& h = r.horizons[static_cast<std::size_t>(e.horizon)];
    EXPECT_GT(e.time, h.t0);
    EXPECT_LT(e.time, h.t0 + kDelta);
    EXPECT_NEAR(e.elapsed, e.time - h.t0, 1e-15);
    const double s = e.elapsed;
    const double excess = kMu * (std::expm1(kA * s) / kA - std::expm1(told * s) / told);
    // The simulated state carries the integrator's error (tolerances 1e-9).
    EXPECT_NEAR(e.excess, excess, 1e-9) << "t = " << e.time;
    EXPECT_NEAR(e.tube_radius, Tube(0.0, told, s), 1e-15);
  }
  // The JSON lists the same exceedances.
  const nlohmann::json j = nlohmann::json::parse(ClosedLoopJson(r, true));
  EXPECT_EQ(j["in_horizon_checks"].get<int>(), interior);
  EXPECT_EQ(j["in_horizon_exceedance_count"].get<int>(), interior);
  EXPECT_EQ(j["in_horizon_exceeded_horizons"].get<int>(), 8);
  ASSERT_EQ(j["in_horizon_exceedances"].size(), r.in_horizon_exceedances.size());
  const InHorizonRecord& last = r.in_horizon_exceedances.back();
  const nlohmann::json& jl = j["in_horizon_exceedances"].back();
  EXPECT_EQ(jl["time"].get<double>(), last.time);
  EXPECT_EQ(jl["excess"].get<double>(), last.excess);
  EXPECT_EQ(jl["tube_radius"].get<double>(), last.tube_radius);
  EXPECT_EQ(jl["deviation"].get<double>(), last.deviation);
  EXPECT_EQ(jl["measured"][1].get<double>(), last.measured[1]);
  // Its CSV table: a header and one row per exceedance.
  const std::string csv = ClosedLoopCsv(r, ClosedLoopTable::kExceedances);
  EXPECT_EQ(csv.rfind("horizon,t,elapsed,deviation,tube_radius,excess,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), interior + 1);

  // With the correct L and 0.99 mu (at exactly mu the deviation would equal
  // R and the simulator's own error would decide), no alarm over many
  // horizons, each starting anywhere in its centre's ball.
  RobustCoverMpc right(policy, Options(kA, 0.0));
  lo.horizons = 30;
  const ClosedLoopResult ok =
      RunClosedLoop(right, Outward<2>(right, 0.99 * kMu), Eigen::Vector2d(0.8, -0.6), lo);
  std::printf("closed loop, L = a: %d checks, %d exceeded, %d violations; %.3f s in all\n",
              ok.in_horizon_checks, ok.in_horizon_exceedance_count, ok.violations, Seconds(start));
  EXPECT_EQ(ok.violations, 0);
  EXPECT_GE(ok.in_horizon_checks, 30 * 9);
  EXPECT_EQ(ok.in_horizon_exceedance_count, 0);
  EXPECT_EQ(ok.in_horizon_exceeded_horizons, 0);
  // Without the monitor nothing is checked.
  lo.horizons = 2;
  lo.monitor = false;
  const ClosedLoopResult off =
      RunClosedLoop(mpc, Outward<2>(mpc, kMu), Eigen::Vector2d(0.8, -0.6), lo);
  EXPECT_EQ(off.in_horizon_checks, 0);
  EXPECT_EQ(off.in_horizon_exceedance_count, 0);
  EXPECT_EQ(off.violations, 2);
}

TEST(InHorizon, AtTheEndOfTheHorizonTheCheckIsTheBoundaryTest) {
  // Monitor at s = delta integrates the plan exactly as the mouth's centre is
  // integrated and uses the same radius and slack.
  const FeedbackPolicy policy = Policy<2>();
  RobustCoverMpc mpc(policy, Options(kA, 0.0));
  mpc.Reset(Eigen::Vector2d(0.3, 0.4), 2.0);
  for (int k = 0; k < 3; ++k) {
    const double t_end = mpc.horizon_start() + kDelta;
    const Eigen::VectorXd x =
        mpc.predicted() + Eigen::Vector2d(0.6, -0.8) * (0.5 * mpc.tube_radius());
    const InHorizonRecord rec = mpc.Monitor(t_end, x);
    EXPECT_EQ(rec.nominal, mpc.predicted());
    EXPECT_EQ(rec.integration_error, mpc.predicted_error());
    EXPECT_DOUBLE_EQ(rec.tube_radius, mpc.tube_radius());
    const BoundaryRecord& b = mpc.Boundary(x);
    EXPECT_EQ(rec.deviation, b.deviation);
    EXPECT_DOUBLE_EQ(rec.tolerance, b.tolerance);
    EXPECT_EQ(rec.exceeded, b.violation);
    // At the start of the next horizon R(0) is the start uncertainty, eps.
    const InHorizonRecord first = mpc.Monitor(mpc.horizon_start(), x);
    EXPECT_EQ(first.elapsed, 0.0);
    EXPECT_EQ(first.nominal, mpc.current_plan().start);
    EXPECT_DOUBLE_EQ(first.tube_radius, kEps);
    EXPECT_NEAR(first.deviation, b.chosen_distance, 1e-15);
    EXPECT_FALSE(first.exceeded);
  }
}

TEST(InHorizon, TheNominalStateIsWithinItsBoundInAnyOrder) {
  // Measurements in increasing time continue the nominal's integration; an
  // earlier one restarts it from the plan's start. Either way the nominal is
  // the closed form c e^{a s} within its stated error.
  const FeedbackPolicy policy = Policy<2>();
  RobustCoverMpc mpc(policy, Options(kA, 0.0));
  const Eigen::Vector2d c(0.9, -1.2);
  mpc.Reset(c);
  for (double s : {0.03, 0.15, 0.05, 0.1, 0.1, 0.0, 0.19}) {
    const InHorizonRecord rec = mpc.Monitor(s, c);
    const double error = (rec.nominal - c * std::exp(kA * s)).norm();
    EXPECT_LE(error, rec.integration_error) << "s = " << s;
    EXPECT_LT(rec.integration_error, 1e-9) << "s = " << s;
    EXPECT_EQ(rec.elapsed, s);
  }
}

// The message of the InvalidArgumentError that f throws ("" if none).
template <typename F>
std::string Refusal(F f) {
  try {
    f();
  } catch (const InvalidArgumentError& e) {
    return e.what();
  }
  return "";
}

TEST(InHorizon, RefusesAMeasurementOutsideTheHorizonOrNotAState) {
  const FeedbackPolicy policy = Policy<2>();
  RobustCoverMpc mpc(policy, Options(kA, 0.0));
  const Eigen::Vector2d x(0.3, 0.4);
  EXPECT_NE(Refusal([&] { mpc.Monitor(0.0, x); }).find("Reset"), std::string::npos);
  mpc.Reset(x, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double t : {1.0 - 1e-3, 1.0 + kDelta + 1e-3, nan, std::numeric_limits<double>::infinity()}) {
    const std::string what = Refusal([&] { mpc.Monitor(t, x); });
    EXPECT_NE(what.find("t = "), std::string::npos) << t << ": '" << what << "'";
    EXPECT_NE(what.find("current horizon"), std::string::npos) << what;
  }
  for (const Eigen::VectorXd& bad :
       {Eigen::VectorXd(Eigen::Vector2d(0.3, nan)), Eigen::VectorXd(Eigen::Vector3d(0.3, 0.4, 0.0)),
        Eigen::VectorXd()}) {
    const std::string what = Refusal([&] { mpc.Monitor(1.1, bad); });
    EXPECT_NE(what.find("measured"), std::string::npos) << "'" << what << "'";
  }
  EXPECT_EQ(mpc.monitored(), 0) << "a refused measurement is not counted";
  // The ends of the horizon are inside it, rounding included.
  EXPECT_NO_THROW(mpc.Monitor(1.0, x));
  EXPECT_NO_THROW(mpc.Monitor(std::nextafter(1.0 + kDelta, 2.0), mpc.predicted()));
  mpc.Boundary(mpc.predicted());
  // The previous horizon is over.
  EXPECT_NE(Refusal([&] { mpc.Monitor(1.0 + 0.5 * kDelta, x); }).find("t = "), std::string::npos);
  EXPECT_EQ(mpc.monitored(), 2);
  ClosedLoopOptions lo;
  lo.horizons = 1;
  lo.monitor_points_per_horizon = -1;
  EXPECT_NE(Refusal([&] {
              RunClosedLoop(mpc, ZeroPerturbation(), x, lo);
            }).find("monitor_points_per_horizon"),
            std::string::npos);
}

TEST(InHorizon, TheResultRecordsWhatTheRunAssumed) {
  const FeedbackPolicy policy = Policy<2>();
  RobustCoverMpcOptions o = Options(0.6, 0.004);
  o.tube_rate = 0.55;
  o.lipschitz_kind = "estimated";
  o.lattice = "A2*";
  RobustCoverMpc mpc(policy, o);
  ClosedLoopOptions lo;
  lo.horizons = 2;
  const ClosedLoopResult r = RunClosedLoop(mpc, ZeroPerturbation(), Eigen::Vector2d(0.3, 0.4), lo);
  EXPECT_EQ(r.lipschitz, 0.6);
  EXPECT_EQ(r.lipschitz_kind, "estimated");
  EXPECT_EQ(r.tube_rate, 0.55);
  EXPECT_EQ(r.eps, kEps);
  EXPECT_EQ(r.eps0, 0.004);
  EXPECT_EQ(r.delta, kDelta);
  EXPECT_EQ(r.mu, kMu);
  EXPECT_EQ(r.cover, "centered");
  EXPECT_EQ(r.lattice, "A2*");
  EXPECT_EQ(r.metric, "euclidean");
  const nlohmann::json j = nlohmann::json::parse(ClosedLoopJson(r, false));
  EXPECT_EQ(j["lipschitz"].get<double>(), 0.6);
  EXPECT_EQ(j["lipschitz_kind"].get<std::string>(), "estimated");
  EXPECT_EQ(j["tube_rate"].get<double>(), 0.55);
  EXPECT_EQ(j["eps"].get<double>(), kEps);
  EXPECT_EQ(j["eps0"].get<double>(), 0.004);
  EXPECT_EQ(j["delta"].get<double>(), kDelta);
  EXPECT_EQ(j["mu"].get<double>(), kMu);
  EXPECT_EQ(j["cover"].get<std::string>(), "centered");
  EXPECT_EQ(j["lattice"].get<std::string>(), "A2*");
  EXPECT_EQ(j["metric"].get<std::string>(), "euclidean");
  EXPECT_FALSE(j.contains("in_horizon_exceedances")) << "the list comes with the boundaries";
  // Without a one-sided rate the rate of R is L.
  RobustCoverMpc plain(policy, Options(0.6, 0.0));
  lo.horizons = 1;
  EXPECT_EQ(RunClosedLoop(plain, ZeroPerturbation(), Eigen::Vector2d(0.3, 0.4), lo).tube_rate, 0.6);
}

}  // namespace in_horizon_test
}  // namespace spherecover::mpc
