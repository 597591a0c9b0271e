// Copyright 2026 The spherecover Authors.
// The one-sided Lipschitz estimate (EstimateOneSidedLipschitz, lipschitz.h)
// against fields whose supremum of mu_2(J) = lambda_max((J + J^T)/2) is
// known: linear fields (constant J; mu_2, the spectral abscissa and |A|_2
// computed here with Eigen's SelfAdjointEigenSolver, EigenSolver and
// JacobiSVD), a contracting cubic field with its supremum in the interior
// and one with it on the margin boundary, a system uniform in its input, and
// the closed loop of a feedback policy. An estimate must never exceed the
// true supremum over its set, must approach it, and may be negative.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/lipschitz.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {
namespace one_sided_lipschitz_test {

SphereWorld Ball(int n) {
  Eigen::VectorXd c1 = Eigen::VectorXd::Zero(n);
  c1[0] = 0.5;
  return SphereWorld(Eigen::VectorXd::Zero(n), 1.0, {{c1, 0.2}});
}

double LogNorm2(const Eigen::MatrixXd& A) {
  const Eigen::MatrixXd S = 0.5 * (A + A.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().maxCoeff();
}
double SpectralAbscissa(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff();
}
double Norm2(const Eigen::MatrixXd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);
}

// Q diag(lambda) Q^T with a fixed orthogonal Q (from a QR factorisation).
Eigen::MatrixXd Symmetric(const std::vector<double>& lambda) {
  const int n = static_cast<int>(lambda.size());
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M(i, j) = std::sin(1.0 + 2 * i + 5 * j);
  }
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
  return Q * Eigen::Map<const Eigen::VectorXd>(lambda.data(), n).asDiagonal() * Q.transpose();
}

struct Linear {
  Eigen::MatrixXd A;
  template <typename T>
  void operator()(const T* x, T* out) const {
    for (int i = 0; i < A.rows(); ++i) {
      out[i] = T(0.0);
      for (int j = 0; j < A.cols(); ++j) out[i] += A(i, j) * x[j];
    }
  }
};

TEST(OneSidedLipschitz, LinearFieldsWithKnownLogarithmicNorm) {
  struct Case {
    const char* name;
    Eigen::MatrixXd A;
  };
  Eigen::MatrixXd non_normal(2, 2);
  non_normal << -1.0, 4.0, 0.0, -2.0;
  const std::vector<Case> cases = {{"symmetric", Symmetric({1.5, -4.0, 0.5})},
                                   {"negative definite", Symmetric({-0.5, -2.0, -3.0})},
                                   {"non-normal", non_normal}};
  for (const Case& c : cases) {
    const int n = static_cast<int>(c.A.rows());
    const SphereWorld w = Ball(n);
    const double l = LogNorm2(c.A), alpha = SpectralAbscissa(c.A), L = Norm2(c.A);
    const DifferentiableMap F = MakeDynamicAutoDiffMap(Linear{c.A}, n, n);
    const OneSidedLipschitzConstant est = EstimateOneSidedLipschitz(F, w, 0.02, 50, 1);
    std::printf("%s: spectral abscissa %.6g, mu_2 %.6g, |A|_2 %.6g; estimate %.15g\n", c.name,
                alpha, l, L, est.value);
    EXPECT_NEAR(est.value, l, 1e-12 * std::max(1.0, std::abs(l))) << c.name;
    EXPECT_LE(est.value, EstimateLipschitz(F, w, 0.02, 50, 1).value) << c.name;
    EXPECT_EQ(est.kind, LipschitzConstant::Kind::kEstimated);
    EXPECT_EQ(est.samples, 50);
    EXPECT_EQ(est.seed, 1u);
    EXPECT_EQ(est.margin, 0.02);
    EXPECT_GE(w.Clearance(est.argmax).distance, 0.02);
    EXPECT_NE(est.region.find("clearance >= 0.02"), std::string::npos) << est.region;
    EXPECT_NE(est.method.find("lambda_max((J + J^T)/2)"), std::string::npos) << est.method;
    EXPECT_NE(est.method.find("not certified"), std::string::npos);
    EXPECT_NE(est.BriefReport().find("one-sided, estimated"), std::string::npos)
        << est.BriefReport();
  }
  // The three quantities for the three cases, independently of the
  // estimator: symmetric -> mu_2 = abscissa = 1.5 < |A|_2 = 4; negative
  // definite -> mu_2 = -0.5 < 0; non-normal -> abscissa -1 < mu_2 < |A|_2.
  EXPECT_NEAR(LogNorm2(cases[0].A), 1.5, 1e-12);
  EXPECT_NEAR(SpectralAbscissa(cases[0].A), 1.5, 1e-12);
  EXPECT_NEAR(Norm2(cases[0].A), 4.0, 1e-12);
  EXPECT_NEAR(LogNorm2(cases[1].A), -0.5, 1e-12);
  const double l = LogNorm2(non_normal);
  EXPECT_NEAR(l, (-3.0 + std::sqrt(17.0)) / 2.0, 1e-12);  // eigenvalues of [[-1, 2], [2, -2]]
  EXPECT_GT(l, SpectralAbscissa(non_normal) + 1.0);
  EXPECT_LT(l, Norm2(non_normal) - 1.0);
}

// F = -x - c |x|^2 x: J = -(1 + c|x|^2) I - 2c x x^T, so
// mu_2(J) = -(1 + c|x|^2) for n >= 2, largest (-1) at the origin, which is
// admissible (clearance 0.3 from the obstacle).
struct ContractingCubic {
  int n;
  double c;
  template <typename T>
  void operator()(const T* x, T* out) const {
    T r2(0.0);
    for (int i = 0; i < n; ++i) r2 += x[i] * x[i];
    for (int i = 0; i < n; ++i) out[i] = -x[i] - c * r2 * x[i];
  }
};

// F = |x|^2 x - 2x: J = (|x|^2 - 2) I + 2 x x^T, mu_2 = 3|x|^2 - 2, largest
// on the outer margin sphere |x| = 1 - margin: 3 (1 - margin)^2 - 2, which
// is negative for margin > 1 - sqrt(2/3) ~ 0.18.
struct ExpandingCubic {
  int n;
  template <typename T>
  void operator()(const T* x, T* out) const {
    T r2(0.0);
    for (int i = 0; i < n; ++i) r2 += x[i] * x[i];
    for (int i = 0; i < n; ++i) out[i] = r2 * x[i] - 2.0 * x[i];
  }
};

TEST(OneSidedLipschitz, NegativeSupremumInTheInteriorIsApproachedNotExceeded) {
  for (int n : {2, 4}) {
    const SphereWorld w = Ball(n);
    const DifferentiableMap F = MakeDynamicAutoDiffMap(ContractingCubic{n, 2.0}, n, n);
    LipschitzOptions no_ascent;
    no_ascent.ascent_starts = 0;
    const OneSidedLipschitzConstant sampled =
        EstimateOneSidedLipschitz(F, w, 0.05, 200, 3, no_ascent);
    const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(F, w, 0.05, 200, 3);
    EXPECT_LT(sampled.value, -1.0);
    EXPECT_GE(l.value, sampled.value);
    EXPECT_LE(l.value, -1.0 + 1e-12) << "n " << n;
    EXPECT_GT(l.value, -1.0 - 1e-6) << "n " << n << ": " << l.method;
    EXPECT_LT(l.argmax.norm(), 1e-3);
    // L of the same field is 1 + 3 c |x|^2 at its worst, > 1: the rate the
    // tube can use is negative while L is not.
    EXPECT_GT(EstimateLipschitz(F, w, 0.05, 200, 3).value, 1.0);
  }
  // Deterministic per seed.
  const DifferentiableMap F = MakeDynamicAutoDiffMap(ContractingCubic{2, 2.0}, 2, 2);
  const OneSidedLipschitzConstant a = EstimateOneSidedLipschitz(F, Ball(2), 0.05, 100, 9);
  const OneSidedLipschitzConstant b = EstimateOneSidedLipschitz(F, Ball(2), 0.05, 100, 9);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.argmax, b.argmax);
}

TEST(OneSidedLipschitz, SupremumOnTheMarginBoundary) {
  for (int n : {2, 3}) {
    const SphereWorld w = Ball(n);
    const DifferentiableMap F = MakeDynamicAutoDiffMap(ExpandingCubic{n}, n, n);
    for (double margin : {0.0, 0.1, 0.25}) {
      const double truth = 3.0 * (1.0 - margin) * (1.0 - margin) - 2.0;
      const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(F, w, margin, 200, 4);
      EXPECT_LE(l.value, truth + 1e-12) << "n " << n << " margin " << margin;
      EXPECT_GT(l.value, truth - 1e-6) << "n " << n << " margin " << margin << ": " << l.method;
      EXPECT_GE(w.Clearance(l.argmax).distance, margin);
    }
  }
}

// f(x, u) = u_0 A x + u_1 e_0: df/dx = u_0 A, mu_2(u_0 A) = u_0 lambda_max(S)
// for u_0 >= 0 and u_0 lambda_min(S) for u_0 < 0 (S = (A + A^T)/2): convex in
// u_0, so the supremum is at an input bound.
struct Scaled {
  Eigen::MatrixXd A;
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    for (int i = 0; i < A.rows(); ++i) {
      xdot[i] = T(0.0);
      for (int j = 0; j < A.cols(); ++j) xdot[i] += u[0] * A(i, j) * x[j];
    }
    xdot[0] += u[1];
  }
};

TEST(OneSidedLipschitz, SystemUniformInInput) {
  const SphereWorld w = Ball(2);
  {
    // lambda(S) = {1.5, -4}, u_0 in [-2, 1]: max(1.5, 8) = 8 at u_0 = -2.
    const Eigen::MatrixXd A = Symmetric({1.5, -4.0});
    InputBounds bounds{Eigen::Vector2d(-2.0, -1.0), Eigen::Vector2d(1.0, 1.0)};
    const System sys = MakeAutoDiffSystem("scaled", 2, 2, Scaled{A}, 0.1, bounds);
    const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(sys, w, 0.01, 200, 5);
    EXPECT_LE(l.value, 8.0 + 1e-12);
    EXPECT_GT(l.value, 8.0 - 1e-9) << l.method;
    ASSERT_EQ(l.argmax.size(), 4);
    EXPECT_EQ(l.argmax[2], -2.0);
    EXPECT_NE(l.region.find("input bounds"), std::string::npos) << l.region;
  }
  {
    // A negative definite (lambda = {-0.5, -3}), u_0 in [0.5, 1]:
    // sup = 0.5 * (-0.5) = -0.25 at u_0 = 0.5.
    const Eigen::MatrixXd A = Symmetric({-0.5, -3.0});
    InputBounds bounds{Eigen::Vector2d(0.5, -1.0), Eigen::Vector2d(1.0, 1.0)};
    const System sys = MakeAutoDiffSystem("scaled", 2, 2, Scaled{A}, 0.1, bounds);
    const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(sys, w, 0.01, 200, 5);
    EXPECT_LE(l.value, -0.25 + 1e-12);
    EXPECT_GT(l.value, -0.25 - 1e-9) << l.method;
    EXPECT_EQ(l.argmax[2], 0.5);
  }
  const System free = MakeAutoDiffSystem("scaled", 2, 2, Scaled{Symmetric({1.0, 2.0})}, 0.1);
  EXPECT_THROW(EstimateOneSidedLipschitz(free, w, 0.01, 100, 5), InvalidArgumentError);
}

// A chain of three integrators under the feedback u = -6 x1 - 11 x2 - 6 x3
// (poles -1, -2, -3): the closed loop is linear, so its one-sided constant
// is mu_2 of the companion matrix, far below its |.|_2.
struct Chain3 {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = x[2];
    xdot[2] = u[0];
  }
};
struct PolePlacement {
  template <typename T>
  void operator()(const T* x, T* u) const {
    u[0] = -6.0 * x[0] - 11.0 * x[1] - 6.0 * x[2];
  }
};

TEST(OneSidedLipschitz, ClosedLoopOfAFeedbackPolicy) {
  const System plant = MakeFixedAutoDiffSystem<3, 1>("chain of 3 integrators", Chain3{}, 0.1);
  const FeedbackPolicy policy(plant, MakeFixedAutoDiffMap<3, 1>(PolePlacement{}), 0.01, "poles");
  Eigen::Matrix3d A;
  A << 0, 1, 0, 0, 0, 1, -6, -11, -6;
  const SphereWorld w = Ball(3);
  const OneSidedLipschitzConstant l = EstimateOneSidedLipschitz(policy.ClosedLoop(), w, 0.0, 50, 2);
  const LipschitzConstant L = EstimateLipschitz(policy.ClosedLoop(), w, 0.0, 50, 2);
  std::printf("chain of 3 under poles (-1, -2, -3): l = %.6g (mu_2 %.6g), L = %.6g (|A|_2 %.6g)\n",
              l.value, LogNorm2(A), L.value, Norm2(A));
  EXPECT_NEAR(l.value, LogNorm2(A), 1e-12 * Norm2(A));
  EXPECT_NEAR(L.value, Norm2(A), 1e-12 * Norm2(A));
  EXPECT_LT(l.value, 0.5 * L.value);
}

TEST(OneSidedLipschitz, GivenAndBadArguments) {
  const OneSidedLipschitzConstant g = OneSidedLipschitzConstant::Given(-2.5);
  EXPECT_EQ(g.value, -2.5);
  EXPECT_EQ(g.kind, LipschitzConstant::Kind::kGiven);
  EXPECT_NE(g.BriefReport().find("l = -2.5 (one-sided, given"), std::string::npos)
      << g.BriefReport();
  auto expect_message = [](auto call, const std::string& text) {
    try {
      call();
      ADD_FAILURE() << "no exception; expected " << text;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expect_message([] { OneSidedLipschitzConstant::Given(std::nan("")); }, "value = nan");
  expect_message([] { OneSidedLipschitzConstant::Given(-INFINITY); }, "value = -inf");
  const SphereWorld w = Ball(2);
  const DifferentiableMap F = MakeDynamicAutoDiffMap(Linear{Symmetric({1.0, -1.0})}, 2, 2);
  const DifferentiableMap F3 = MakeDynamicAutoDiffMap(Linear{Symmetric({1.0, -1.0, 2.0})}, 3, 3);
  expect_message([&] { EstimateOneSidedLipschitz(F3, w, 0.0, 10, 1); },
                 "EstimateOneSidedLipschitz: field maps R^3 -> R^3, expected R^2 -> R^2");
  expect_message([&] { EstimateOneSidedLipschitz(F, w, -0.1, 10, 1); }, "margin = -0.1");
  expect_message([&] { EstimateOneSidedLipschitz(F, w, std::nan(""), 10, 1); }, "margin = nan");
  expect_message([&] { EstimateOneSidedLipschitz(F, w, 0.0, 0, 1); }, "samples = 0");
  LipschitzOptions bad;
  bad.ascent_starts = -1;
  expect_message([&] { EstimateOneSidedLipschitz(F, w, 0.0, 10, 1, bad); }, "ascent_starts = -1");
  // The L estimator keeps its own name in its messages.
  expect_message([&] { EstimateLipschitz(F, w, 0.0, 0, 1); }, "EstimateLipschitz: samples = 0");
}

}  // namespace one_sided_lipschitz_test
}  // namespace spherecover::mpc
