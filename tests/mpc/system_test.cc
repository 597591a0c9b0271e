// Copyright 2026 The spherecover Authors.
// system.h and autodiff.h: Jet Jacobians of nonlinear systems against
// central finite differences, for fixed and run-time dimensions (including
// a dimension above the Jet stride of 8, so several chunks are stitched),
// and the argument checks of System and DifferentiableMap.
#include "spherecover/mpc/system.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"

namespace spherecover::mpc {
namespace system_test {

// A unicycle with a nonlinear drag: x = (p_x, p_y, theta), u = (v, w).
struct Unicycle {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    using std::cos;
    using std::exp;
    using std::sin;
    xdot[0] = u[0] * cos(x[2]) - T(0.1) * x[0] * x[0];
    xdot[1] = u[0] * sin(x[2]) * exp(-x[1] * x[1]);
    xdot[2] = u[1] + T(0.5) * sin(x[0] * x[1]);
  }
};

// A ring of n coupled nonlinear oscillators driven by m inputs, dimensions
// chosen at run time.
struct Ring {
  int n;
  int m;
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    using std::sin;
    using std::tanh;
    for (int i = 0; i < n; ++i) {
      const T& left = x[(i + n - 1) % n];
      const T& right = x[(i + 1) % n];
      xdot[i] = sin(left - x[i]) + T(0.3) * right * x[i] + tanh(u[i % m]) * T(1.0 + 0.1 * i);
    }
  }
};

Eigen::MatrixXd FdJacobian(const System& sys, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                           bool wrt_x) {
  const int n = sys.state_dim();
  const int cols = wrt_x ? n : sys.input_dim();
  Eigen::MatrixXd J(n, cols);
  const double h = 1e-6;
  for (int k = 0; k < cols; ++k) {
    Eigen::VectorXd xp = x, xm = x, up = u, um = u;
    if (wrt_x) {
      xp[k] += h;
      xm[k] -= h;
    } else {
      up[k] += h;
      um[k] -= h;
    }
    J.col(k) = (sys.Evaluate(xp, up) - sys.Evaluate(xm, um)) / (2 * h);
  }
  return J;
}

void ExpectJacobiansMatch(const System& sys, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  Eigen::MatrixXd A, B;
  const Eigen::VectorXd f = sys.Linearize(x, u, &A, &B);
  EXPECT_LT((f - sys.Evaluate(x, u)).norm(), 1e-15 * std::max(1.0, f.norm()));
  ASSERT_EQ(A.rows(), sys.state_dim());
  ASSERT_EQ(A.cols(), sys.state_dim());
  ASSERT_EQ(B.rows(), sys.state_dim());
  ASSERT_EQ(B.cols(), sys.input_dim());
  EXPECT_LT((A - FdJacobian(sys, x, u, true)).norm(), 1e-8 * std::max(1.0, A.norm()));
  EXPECT_LT((B - FdJacobian(sys, x, u, false)).norm(), 1e-8 * std::max(1.0, B.norm()));
}

TEST(AutoDiffSystem, FixedDimensionJacobians) {
  const System sys = MakeFixedAutoDiffSystem<3, 2>("unicycle", Unicycle{}, 0.05);
  EXPECT_EQ(sys.name(), "unicycle");
  EXPECT_EQ(sys.state_dim(), 3);
  EXPECT_EQ(sys.input_dim(), 2);
  EXPECT_EQ(sys.mu(), 0.05);
  EXPECT_FALSE(sys.bounds().bounded());
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d x(std::sin(i), std::cos(1.3 * i), 0.7 * i);
    const Eigen::Vector2d u(0.5 + 0.1 * i, -0.3 * i);
    ExpectJacobiansMatch(sys, x, u);
  }
  // A hand-computed entry: d xdot_0 / d theta = -v sin(theta).
  Eigen::MatrixXd A, B;
  sys.Linearize(Eigen::Vector3d(0.2, 0.1, 0.4), Eigen::Vector2d(2.0, 0.0), &A, &B);
  EXPECT_NEAR(A(0, 2), -2.0 * std::sin(0.4), 1e-15);
  EXPECT_NEAR(B(0, 0), std::cos(0.4), 1e-15);
  EXPECT_NEAR(B(2, 1), 1.0, 1e-15);
}

TEST(AutoDiffSystem, DynamicDimensionJacobiansAcrossStrideChunks) {
  for (int n : {1, 5, 8, 11, 19}) {
    const int m = 3;
    const System sys = MakeAutoDiffSystem("ring", n, m, Ring{n, m}, 0.1);
    EXPECT_EQ(sys.map().in_dim, n + m);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd x(n), u(m);
      for (int i = 0; i < n; ++i) x[i] = std::sin(1.7 * i + trial);
      for (int k = 0; k < m; ++k) u[k] = std::cos(0.9 * k - trial);
      ExpectJacobiansMatch(sys, x, u);
    }
  }
}

TEST(AutoDiffMap, FixedAndDynamicAgreeAndValueOnlyPath) {
  auto functor = [](const auto* in, auto* out) {
    using std::exp;
    out[0] = in[0] * in[1];
    out[1] = exp(in[0]) - in[1] * in[1] * in[1];
  };
  const DifferentiableMap fixed = MakeFixedAutoDiffMap<2, 2>(functor);
  const DifferentiableMap dynamic = MakeDynamicAutoDiffMap(functor, 2, 2);
  const Eigen::Vector2d p(0.3, -1.2);
  Eigen::MatrixXd Jf, Jd;
  const Eigen::VectorXd vf = fixed.Linearize(p, &Jf);
  const Eigen::VectorXd vd = dynamic.Linearize(p, &Jd);
  EXPECT_EQ(vf, vd);
  EXPECT_LT((Jf - Jd).norm(), 1e-15);
  EXPECT_EQ(fixed.Value(p), vf);
  Eigen::Matrix2d expected;
  expected << -1.2, 0.3, std::exp(0.3), -3 * 1.44;
  EXPECT_LT((Jf - expected).norm(), 1e-14);
}

TEST(System, ClampInput) {
  InputBounds bounds{Eigen::Vector2d(-1.0, -std::numeric_limits<double>::infinity()),
                     Eigen::Vector2d(1.0, 0.5)};
  const System sys = MakeFixedAutoDiffSystem<3, 2>("unicycle", Unicycle{}, 0.0, bounds);
  EXPECT_TRUE(sys.bounds().bounded());
  EXPECT_EQ(sys.ClampInput(Eigen::Vector2d(3.0, -1e300)), Eigen::Vector2d(1.0, -1e300));
  EXPECT_EQ(sys.ClampInput(Eigen::Vector2d(-3.0, 2.0)), Eigen::Vector2d(-1.0, 0.5));
  const System unbounded = MakeFixedAutoDiffSystem<3, 2>("unicycle", Unicycle{}, 0.0);
  EXPECT_EQ(unbounded.ClampInput(Eigen::Vector2d(3.0, -4.0)), Eigen::Vector2d(3.0, -4.0));
}

void ExpectInvalid(const std::function<void()>& make, const std::string& needle) {
  try {
    make();
    ADD_FAILURE() << "no exception, expected one mentioning " << needle;
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(System, BadArguments) {
  const DifferentiableMap f = MakeFixedAutoDiffMap<5, 3>([](const auto* xu, auto* xdot) {
    for (int i = 0; i < 3; ++i) xdot[i] = xu[i] * xu[3 + i % 2];
  });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(System("ok", 3, 2, f, 0.1));
  ExpectInvalid([&] { System("s", 0, 2, f, 0.1); }, "state_dim = 0");
  ExpectInvalid([&] { System("s", 3, -1, f, 0.1); }, "input_dim = -1");
  ExpectInvalid([&] { System("s", 3, 1, f, 0.1); }, "f maps R^5 -> R^3, expected R^4 -> R^3");
  ExpectInvalid([&] { System("s", 3, 2, DifferentiableMap{}, 0.1); }, "f is empty");
  ExpectInvalid([&] { System("s", 3, 2, f, nan); }, "mu = nan");
  ExpectInvalid([&] { System("s", 3, 2, f, -0.1); }, "mu = -0.1");
  ExpectInvalid(
      [&] {
        System("s", 3, 2, f, 0.1, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)});
      },
      "input bounds have sizes 3 and 3, expected 2");
  ExpectInvalid(
      [&] {
        System("s", 3, 2, f, 0.1, {Eigen::Vector2d(0, 0), Eigen::VectorXd()});
      },
      "input bounds have sizes 2 and 0");
  ExpectInvalid(
      [&] {
        System("s", 3, 2, f, 0.1, {Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1)});
      },
      "input bound 1: lower = 2, upper = 1");
  ExpectInvalid(
      [&] {
        System("s", 3, 2, f, 0.1, {Eigen::Vector2d(0, nan), Eigen::Vector2d(1, 1)});
      },
      "input bound 1");
  const System sys("ok", 3, 2, f, 0.1);
  Eigen::MatrixXd A, B;
  ExpectInvalid([&] { sys.Evaluate(Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0)); },
                "x has size 2 and u 2, expected 3 and 2");
  ExpectInvalid([&] { sys.Linearize(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0), &A, &B); },
                "x has size 3 and u 3");
  ExpectInvalid([&] { f.Value(Eigen::Vector2d(0, 0)); }, "input has size 2, expected 5");
  Eigen::MatrixXd J;
  ExpectInvalid([&] { f.Linearize(Eigen::VectorXd(7), &J); }, "input has size 7, expected 5");
}

}  // namespace system_test
}  // namespace spherecover::mpc
