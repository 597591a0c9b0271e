// Copyright 2026 The spherecover Authors.
// The simulation harness against closed forms (xdot = -x + c and a
// rotation), the paper's perturbation bound |0.1 sin(x0 - x)| <=
// 0.1 |x0 - x|, and the random admissible field's claims |g| <= mu and
// |g(x) - g(y)| <= L |x - y| checked on many samples.
#include "spherecover/mpc/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"

namespace spherecover::mpc {
namespace simulation_test {

// xdot = -x + u (single integrator with decay), n = m = 2.
System Decay() {
  return MakeFixedAutoDiffSystem<2, 2>(
      "decay",
      [](const auto* x, const auto* u, auto* xdot) {
        xdot[0] = -x[0] + u[0];
        xdot[1] = -x[1] + u[1];
      },
      0.1);
}

// xdot = u.
System Integrator(int n) {
  return MakeAutoDiffSystem(
      "integrator", n, n,
      [n](const auto* x, const auto* u, auto* xdot) {
        (void)x;
        for (int i = 0; i < n; ++i) xdot[i] = u[i];
      },
      0.1);
}

TEST(Simulate, DecayMatchesClosedForm) {
  // xdot = -x + c: x(t) = c + (x0 - c) e^{-t}.
  const System sys = Decay();
  const Eigen::Vector2d c(0.3, -0.7), x0(1.0, 2.0);
  SimulationOptions options;
  options.output_times = {0.5, 0.1, 2.0, 0.0, 1.0};  // any order, t0 included
  const SimulationResult r = Simulate(
      sys, [&](double, const Eigen::VectorXd&) { return Eigen::VectorXd(c); }, ZeroPerturbation(),
      x0, 0.0, 2.0, options);
  ASSERT_EQ(r.termination, SimulationResult::Termination::kCompleted) << r.BriefReport();
  ASSERT_EQ(r.times.size(), r.states.size());
  ASSERT_EQ(r.times.size(), r.inputs.size());
  EXPECT_EQ(r.times.front(), 0.0);
  EXPECT_EQ(r.times.back(), 2.0);
  for (std::size_t i = 1; i < r.times.size(); ++i) EXPECT_GT(r.times[i], r.times[i - 1]);
  double worst = 0.0;
  for (std::size_t i = 0; i < r.times.size(); ++i) {
    const Eigen::Vector2d exact = c + (x0 - c) * std::exp(-r.times[i]);
    worst = std::max(worst, (r.states[i] - exact).norm());
  }
  EXPECT_LT(worst, 1e-8);
  ASSERT_EQ(r.output_indices.size(), 5u);
  for (std::size_t j = 0; j < 5; ++j) {
    ASSERT_GE(r.output_indices[j], 0);
    EXPECT_EQ(r.times[static_cast<std::size_t>(r.output_indices[j])], options.output_times[j]);
  }
  EXPECT_EQ(r.max_perturbation, 0.0);
  EXPECT_FALSE(r.bound_exceeded);
  EXPECT_GT(r.steps, 5);
  EXPECT_LT(r.steps, 2000);
  EXPECT_GT(r.evaluations, r.steps);
  EXPECT_NE(r.BriefReport().find("completed"), std::string::npos);
}

TEST(Simulate, ToleranceControlsTheError) {
  // A rotation xdot = J x over 10 radians: the error follows the tolerance.
  const System sys = Integrator(2);
  const Eigen::Vector2d x0(1.0, 0.0);
  auto rotate = [](double, const Eigen::VectorXd& x) {
    return Eigen::VectorXd(Eigen::Vector2d(-x[1], x[0]));
  };
  double previous = INFINITY;
  for (double tol : {1e-5, 1e-8, 1e-11}) {
    SimulationOptions options;
    options.abs_tol = options.rel_tol = tol;
    const SimulationResult r = Simulate(sys, rotate, ZeroPerturbation(), x0, 0.0, 10.0, options);
    const double err = (r.states.back() - Eigen::Vector2d(std::cos(10.0), std::sin(10.0))).norm();
    EXPECT_LT(err, 1e4 * tol) << tol;
    EXPECT_LT(err, previous);
    previous = err;
  }
}

TEST(Simulate, SwitchingControlAtABreakpoint) {
  // u = +1 before t = 0.5 and -1 after: x(1) = 0 exactly for xdot = u, and
  // the breakpoint keeps the stepper from straddling the switch.
  const System sys = Integrator(1);
  SimulationOptions options;
  options.output_times = {0.5};
  const SimulationResult r = Simulate(
      sys,
      [](double t, const Eigen::VectorXd&) {
        return Eigen::VectorXd::Constant(1, t < 0.5 ? 1.0 : -1.0);
      },
      ZeroPerturbation(), Eigen::VectorXd::Zero(1), 0.0, 1.0, options);
  ASSERT_EQ(r.termination, SimulationResult::Termination::kCompleted);
  EXPECT_NEAR(r.states[static_cast<std::size_t>(r.output_indices[0])][0], 0.5, 1e-14);
  EXPECT_NEAR(r.states.back()[0], 0.0, 1e-14);
  EXPECT_EQ(r.rejected_steps, 0);
  // The recorded input at the breakpoint is the one applied from it on.
  EXPECT_EQ(r.inputs[static_cast<std::size_t>(r.output_indices[0])][0], -1.0);
}

TEST(Simulate, InputsAreClampedToTheBounds) {
  const System sys = MakeFixedAutoDiffSystem<1, 1>(
      "bounded", [](const auto*, const auto* u, auto* xdot) { xdot[0] = u[0]; }, 0.0,
      InputBounds{Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5)});
  const SimulationResult r = Simulate(
      sys, [](double, const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(1, 3.0); },
      ZeroPerturbation(), Eigen::VectorXd::Zero(1), 0.0, 2.0);
  EXPECT_NEAR(r.states.back()[0], 1.0, 1e-12);
  EXPECT_EQ(r.inputs.front()[0], 0.5);
}

TEST(Simulate, ReportsTheLargestPerturbationAndStops) {
  // xdot = g = 0.1 sin(x0 - x) from x0: the state stays at x0 (g = 0).
  // Start elsewhere instead: from x = x0 + (1.5, 0), g pulls back towards
  // x0 and |g| <= 0.1 |sin(1.5)| < 0.1.
  const System sys = Integrator(2);
  const Eigen::Vector2d x0(0.0, 0.0);
  const Perturbation p = PaperPerturbation(x0, 0.1);
  EXPECT_EQ(p.bound, 0.1);
  const Eigen::Vector2d start(1.5, 0.0);
  auto zero = [](double, const Eigen::VectorXd&) { return Eigen::VectorXd(Eigen::Vector2d(0, 0)); };
  const SimulationResult r = Simulate(sys, zero, p, start, 0.0, 1.0);
  EXPECT_NEAR(r.max_perturbation, 0.1 * std::sin(1.5), 1e-12);
  EXPECT_EQ(r.max_perturbation_time, 0.0);
  EXPECT_FALSE(r.bound_exceeded);
  // With a larger amplitude claim violated: amplitude 0.1, but the start at
  // (1.5, 1.5) gives |g| = 0.1 sqrt(2) sin(1.5) > 0.1.
  const SimulationResult v = Simulate(sys, zero, p, Eigen::Vector2d(1.5, 1.5), 0.0, 0.1);
  EXPECT_TRUE(v.bound_exceeded);
  EXPECT_NEAR(v.max_perturbation, 0.1 * std::sqrt(2.0) * std::sin(1.5), 1e-12);
  // A stop condition ends the run early.
  SimulationOptions options;
  options.stop = [](double t, const Eigen::VectorXd&) { return t > 0.3; };
  const SimulationResult s = Simulate(sys, zero, p, start, 0.0, 1.0, options);
  EXPECT_EQ(s.termination, SimulationResult::Termination::kStopped);
  EXPECT_GT(s.times.back(), 0.3);
  EXPECT_LT(s.times.back(), 1.0);
}

TEST(Simulate, ThePerturbationIsMeasuredInAMetric) {
  // A constant g = (0.03, 0.04): |g| = 0.05 and |g|_P = sqrt(g'Pg), here
  // sqrt(4 * 0.0009 + 2 * 0.5 * 0.0012 + 0.0016) = sqrt(0.0064).
  const System sys = Integrator(2);
  Perturbation g;
  g.name = "constant";
  g.bound = 0.05;
  g.g = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    return Eigen::VectorXd(Eigen::Vector2d(0.03, 0.04));
  };
  auto zero = [](double, const Eigen::VectorXd&) { return Eigen::VectorXd(Eigen::Vector2d(0, 0)); };
  const SimulationResult euclidean = Simulate(sys, zero, g, Eigen::Vector2d::Zero(), 0.0, 0.1);
  EXPECT_NEAR(euclidean.max_perturbation, 0.05, 1e-15);
  EXPECT_EQ(euclidean.max_perturbation_in_metric, euclidean.max_perturbation);
  SimulationOptions o;
  o.metric = (Eigen::Matrix2d() << 4.0, 0.5, 0.5, 1.0).finished();
  const SimulationResult r = Simulate(sys, zero, g, Eigen::Vector2d::Zero(), 0.0, 0.1, o);
  EXPECT_NEAR(r.max_perturbation, 0.05, 1e-15);
  EXPECT_NEAR(r.max_perturbation_in_metric, 0.08, 1e-15);
  EXPECT_FALSE(r.bound_exceeded);  // the claim is Euclidean
  // Not n x n, not symmetric, not positive definite: named.
  for (const Eigen::MatrixXd& bad :
       {Eigen::MatrixXd(Eigen::Matrix3d::Identity()),
        Eigen::MatrixXd((Eigen::Matrix2d() << 1.0, 0.5, 0.0, 1.0).finished()),
        Eigen::MatrixXd((Eigen::Matrix2d() << 1.0, 2.0, 2.0, 1.0).finished())}) {
    o.metric = bad;
    try {
      Simulate(sys, zero, g, Eigen::Vector2d::Zero(), 0.0, 0.1, o);
      ADD_FAILURE() << "metric accepted:\n" << bad;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("options.metric"), std::string::npos) << e.what();
    }
  }
}

TEST(Simulate, NonFiniteStateIsReported) {
  const System sys = Integrator(1);
  const SimulationResult r = Simulate(
      sys,
      [](double t, const Eigen::VectorXd&) {
        return Eigen::VectorXd::Constant(1,
                                         t > 0.2 ? std::numeric_limits<double>::quiet_NaN() : 1.0);
      },
      ZeroPerturbation(), Eigen::VectorXd::Zero(1), 0.0, 1.0);
  EXPECT_TRUE(r.termination == SimulationResult::Termination::kNonFinite ||
              r.termination == SimulationResult::Termination::kStepSizeUnderflow)
      << r.BriefReport();
  EXPECT_LT(r.times.back(), 1.0);
}

TEST(PaperPerturbation, BoundedByAmplitudeTimesDistance) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  const Eigen::Vector2d x0(0.4, -0.3);
  const Perturbation p = PaperPerturbation(x0);
  EXPECT_EQ(p.bound, 0.1);
  EXPECT_EQ(p.lipschitz, 0.1);
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector2d x(uni(rng), uni(rng));
    const Eigen::VectorXd g = p.g(0.0, x, Eigen::VectorXd());
    EXPECT_LE(g.norm(), 0.1 * (x0 - x).norm() + 1e-17);
    EXPECT_LE(g.norm(), 0.1 * std::sqrt(2.0) + 1e-17);
    if ((x - x0).norm() <= 1.0) {
      EXPECT_LE(g.norm(), 0.1);
    }
    EXPECT_NEAR(g[0], 0.1 * std::sin(x0[0] - x[0]), 1e-17);
  }
  EXPECT_THROW(PaperPerturbation(Eigen::VectorXd()), InvalidArgumentError);
  EXPECT_THROW(PaperPerturbation(x0, -0.1), InvalidArgumentError);
}

TEST(RandomAdmissiblePerturbation, BoundAndLipschitzHoldOnSamples) {
  for (int dim : {2, 6}) {
    const double mu = 0.1, lipschitz = 0.5;
    const Perturbation p = RandomAdmissiblePerturbation(dim, mu, lipschitz, 11);
    EXPECT_EQ(p.bound, mu);
    EXPECT_EQ(p.lipschitz, lipschitz);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> uni(-5.0, 5.0);
    double largest = 0.0, worst_ratio = 0.0;
    for (int i = 0; i < 20000; ++i) {
      Eigen::VectorXd x(dim), y(dim);
      for (int k = 0; k < dim; ++k) {
        x[k] = uni(rng);
        y[k] = x[k] + 1e-3 * uni(rng);  // nearby, where the ratio is steepest
      }
      const double t = 0.1 * uni(rng);
      const Eigen::VectorXd gx = p.g(t, x, Eigen::VectorXd());
      const Eigen::VectorXd gy = p.g(t, y, Eigen::VectorXd());
      ASSERT_EQ(gx.size(), dim);
      EXPECT_LE(gx.norm(), mu * (1 + 1e-14));
      largest = std::max(largest, gx.norm());
      worst_ratio = std::max(worst_ratio, (gx - gy).norm() / (x - y).norm());
      // Far pairs too.
      Eigen::VectorXd z(dim);
      for (int k = 0; k < dim; ++k) z[k] = uni(rng);
      EXPECT_LE((gx - p.g(t, z, Eigen::VectorXd())).norm(), lipschitz * (x - z).norm() + 1e-15);
    }
    EXPECT_LE(worst_ratio, lipschitz * (1 + 1e-6)) << "dim " << dim;
    EXPECT_GT(worst_ratio, 0.1 * lipschitz) << "dim " << dim;  // not trivially small
    EXPECT_GT(largest, 0.2 * mu) << "dim " << dim;             // reaches a fair part of mu
    // Deterministic per seed, different across seeds.
    const Perturbation q = RandomAdmissiblePerturbation(dim, mu, lipschitz, 11);
    const Perturbation o = RandomAdmissiblePerturbation(dim, mu, lipschitz, 12);
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(dim, 0.3);
    EXPECT_EQ(p.g(0.2, x, {}), q.g(0.2, x, {}));
    EXPECT_NE(p.g(0.2, x, {}), o.g(0.2, x, {}));
  }
  // Lipschitz 0: constant in x.
  const Perturbation flat = RandomAdmissiblePerturbation(3, 0.2, 0.0, 1);
  EXPECT_EQ(flat.g(0.5, Eigen::Vector3d(1, 2, 3), {}), flat.g(0.5, Eigen::Vector3d(-1, 0, 4), {}));
  EXPECT_THROW(RandomAdmissiblePerturbation(0, 0.1, 1.0, 1), InvalidArgumentError);
  EXPECT_THROW(RandomAdmissiblePerturbation(2, -0.1, 1.0, 1), InvalidArgumentError);
  EXPECT_THROW(RandomAdmissiblePerturbation(2, 0.1, std::nan(""), 1), InvalidArgumentError);
  EXPECT_THROW(RandomAdmissiblePerturbation(2, 0.1, 1.0, 1, 0), InvalidArgumentError);
}

TEST(Simulate, RandomPerturbationStaysInsideTheTheorem1Tube) {
  // Theorem 1 with eps = 0: |x(t) - xhat(t)| <= mu (e^{Lt} - 1) / L for
  // the decay system (L = 1 for f(x, u) = -x + u in x), any admissible g.
  const System sys = Decay();
  const Eigen::Vector2d x0(0.2, -0.1);
  auto hold = [](double, const Eigen::VectorXd&) {
    return Eigen::VectorXd(Eigen::Vector2d(0.5, 0.0));
  };
  SimulationOptions options;
  for (int i = 1; i <= 10; ++i) options.output_times.push_back(0.1 * i);
  const SimulationResult nominal = Simulate(sys, hold, ZeroPerturbation(), x0, 0.0, 1.0, options);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Perturbation g = RandomAdmissiblePerturbation(2, 0.1, 2.0, seed, 2);
    const SimulationResult run = Simulate(sys, hold, g, x0, 0.0, 1.0, options);
    EXPECT_FALSE(run.bound_exceeded);
    for (std::size_t j = 0; j < options.output_times.size(); ++j) {
      const double t = options.output_times[j];
      const auto a = static_cast<std::size_t>(run.output_indices[j]);
      const auto b = static_cast<std::size_t>(nominal.output_indices[j]);
      EXPECT_LE((run.states[a] - nominal.states[b]).norm(), 0.1 * std::expm1(t) + 1e-8);
    }
  }
}

TEST(Simulate, BadArguments) {
  const System sys = Decay();
  auto zero = [](double, const Eigen::VectorXd&) { return Eigen::VectorXd(Eigen::Vector2d(0, 0)); };
  const Eigen::Vector2d x0(0, 0);
  EXPECT_THROW(Simulate(sys, zero, ZeroPerturbation(), Eigen::Vector3d(0, 0, 0), 0, 1),
               InvalidArgumentError);
  EXPECT_THROW(Simulate(sys, zero, ZeroPerturbation(), x0, 1, 0), InvalidArgumentError);
  EXPECT_THROW(Simulate(sys, zero, ZeroPerturbation(), x0, 0, INFINITY), InvalidArgumentError);
  EXPECT_THROW(Simulate(sys, ControlLaw(), ZeroPerturbation(), x0, 0, 1), InvalidArgumentError);
  SimulationOptions options;
  options.output_times = {2.0};
  EXPECT_THROW(Simulate(sys, zero, ZeroPerturbation(), x0, 0, 1, options), InvalidArgumentError);
  options = {};
  options.initial_step = 0.0;
  EXPECT_THROW(Simulate(sys, zero, ZeroPerturbation(), x0, 0, 1, options), InvalidArgumentError);
  options = {};
  options.abs_tol = options.rel_tol = 0.0;
  EXPECT_THROW(Simulate(sys, zero, ZeroPerturbation(), x0, 0, 1, options), InvalidArgumentError);
  auto wrong = [](double, const Eigen::VectorXd&) {
    return Eigen::VectorXd(Eigen::Vector3d(0, 0, 0));
  };
  EXPECT_THROW(Simulate(sys, wrong, ZeroPerturbation(), x0, 0, 1), InvalidArgumentError);
  Perturbation bad;
  bad.name = "bad";
  bad.g = [](double, const Eigen::VectorXd&, const Eigen::VectorXd&) { return Eigen::VectorXd(1); };
  EXPECT_THROW(Simulate(sys, zero, bad, x0, 0, 1), InvalidArgumentError);
  // A claimed bound of NaN compares false with every |g|, so it would never
  // be exceeded: refused, as are negative and infinite bounds.
  for (double mu : {std::nan(""), -1.0, static_cast<double>(INFINITY)}) {
    Perturbation claim = ZeroPerturbation();
    claim.bound = mu;
    try {
      Simulate(sys, zero, claim, x0, 0, 1);
      ADD_FAILURE() << "bound " << mu << " accepted";
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("bound must be a finite number >= 0"), std::string::npos)
          << e.what();
    }
  }
  Perturbation negative_lipschitz = ZeroPerturbation();
  negative_lipschitz.lipschitz = -1.0;
  EXPECT_THROW(Simulate(sys, zero, negative_lipschitz, x0, 0, 1), InvalidArgumentError);
  // t1 == t0: just the start.
  const SimulationResult r = Simulate(sys, zero, ZeroPerturbation(), x0, 0.5, 0.5);
  EXPECT_EQ(r.times.size(), 1u);
  EXPECT_EQ(r.termination, SimulationResult::Termination::kCompleted);
}

}  // namespace simulation_test
}  // namespace spherecover::mpc
