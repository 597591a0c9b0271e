// Copyright 2026 The spherecover Authors.
// Lipschitz estimates against fields whose supremum of |J|_2 is known in
// closed form: linear maps (constant Jacobian, |A|_2 from Eigen's SVD),
// a separable sine field (sup in the interior) and a cubic field (sup on
// the margin boundary). An estimate must never exceed the true supremum
// over its set and must approach it.
#include "spherecover/mpc/lipschitz.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {
namespace lipschitz_test {

SphereWorld Ball6() {
  Eigen::VectorXd c0 = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd c1 = Eigen::VectorXd::Zero(6);
  c1[0] = 0.5;
  return SphereWorld(c0, 1.0, {{c1, 0.2}}, Eigen::VectorXd::Constant(6, -0.1));
}

Eigen::MatrixXd TestMatrix(int n) {
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = std::sin(1.0 + 3 * i + 7 * j) + (i == j ? 0.5 : 0.0);
  }
  return A;
}

double Norm2(const Eigen::MatrixXd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);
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

// F_i = a_i sin(x_i - s_i): J = diag(a_i cos(x_i - s_i)), sup |J|_2 =
// max_i a_i, attained where x_k = s_k for the largest a_k.
struct Sines {
  std::vector<double> a, s;
  template <typename T>
  void operator()(const T* x, T* out) const {
    using std::sin;
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] * sin(x[i] - s[i]);
  }
};

// F = |x|^2 x: J = |x|^2 I + 2 x x^T, |J|_2 = 3 |x|^2, largest on the
// outer margin sphere |x| = r_0 - margin.
struct Cubic {
  int n;
  template <typename T>
  void operator()(const T* x, T* out) const {
    T r2(0.0);
    for (int i = 0; i < n; ++i) r2 += x[i] * x[i];
    for (int i = 0; i < n; ++i) out[i] = r2 * x[i];
  }
};

TEST(LipschitzConstant, Given) {
  const LipschitzConstant L = LipschitzConstant::Given(3.0);
  EXPECT_EQ(L.value, 3.0);
  EXPECT_EQ(L.kind, LipschitzConstant::Kind::kGiven);
  EXPECT_EQ(L.norm, "euclidean");
  EXPECT_NE(L.BriefReport().find("given"), std::string::npos);
  EXPECT_EQ(LipschitzConstant::Given(0.0, "linf").norm, "linf");
  EXPECT_THROW(LipschitzConstant::Given(-1.0), InvalidArgumentError);
  EXPECT_THROW(LipschitzConstant::Given(std::nan("")), InvalidArgumentError);
  EXPECT_THROW(LipschitzConstant::Given(INFINITY), InvalidArgumentError);
  try {
    LipschitzConstant::Given(1.0, "l7");
    ADD_FAILURE();
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("norm = \"l7\""), std::string::npos) << e.what();
  }
}

TEST(EstimateLipschitz, LinearFieldIsExact) {
  for (const SphereWorld& w : {SphereWorld::PaperExample(), Ball6()}) {
    const int n = w.dim();
    const Eigen::MatrixXd A = TestMatrix(n);
    const DifferentiableMap F = MakeDynamicAutoDiffMap(Linear{A}, n, n);
    const LipschitzConstant L = EstimateLipschitz(F, w, 0.02, 200, 1);
    EXPECT_EQ(L.kind, LipschitzConstant::Kind::kEstimated);
    EXPECT_EQ(L.samples, 200);
    EXPECT_EQ(L.seed, 1u);
    EXPECT_EQ(L.margin, 0.02);
    EXPECT_NEAR(L.value, Norm2(A), 1e-12 * Norm2(A));
    EXPECT_GE(w.Clearance(L.argmax).distance, 0.02);
    EXPECT_NE(L.method.find("not certified"), std::string::npos);
    EXPECT_NE(L.BriefReport().find("estimated"), std::string::npos);
  }
}

TEST(EstimateLipschitz, InteriorSupremumNeverExceededAndApproached) {
  const SphereWorld w = Ball6();
  Sines f;
  f.a = {1.0, 2.0, 3.5, 0.5, 1.5, 2.5};
  f.s = {0.1, -0.2, 0.3, 0.0, 0.2, -0.1};
  const DifferentiableMap F = MakeDynamicAutoDiffMap(f, 6, 6);
  LipschitzOptions no_ascent;
  no_ascent.ascent_starts = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const LipschitzConstant sampled = EstimateLipschitz(F, w, 0.05, 300, seed, no_ascent);
    const LipschitzConstant L = EstimateLipschitz(F, w, 0.05, 300, seed);
    EXPECT_LE(sampled.value, 3.5);
    EXPECT_LE(L.value, 3.5 + 1e-12) << "seed " << seed;
    EXPECT_GE(L.value, sampled.value);
    EXPECT_GT(L.value, 3.5 * (1.0 - 1e-8)) << "seed " << seed << ": " << L.method;
    EXPECT_NEAR(L.argmax[2], 0.3, 1e-3);
  }
  // Deterministic per seed.
  const LipschitzConstant a = EstimateLipschitz(F, w, 0.05, 300, 9);
  const LipschitzConstant b = EstimateLipschitz(F, w, 0.05, 300, 9);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.argmax, b.argmax);
}

TEST(EstimateLipschitz, BoundarySupremumNeverExceededAndApproached) {
  for (const SphereWorld& w : {SphereWorld::PaperExample(), Ball6()}) {
    const int n = w.dim();
    const DifferentiableMap F = MakeDynamicAutoDiffMap(Cubic{n}, n, n);
    for (double margin : {0.0, 0.05, 0.2}) {
      const double truth = 3.0 * (1.0 - margin) * (1.0 - margin);
      const LipschitzConstant L = EstimateLipschitz(F, w, margin, 500, 4);
      EXPECT_LE(L.value, truth * (1.0 + 1e-12)) << "n " << n << " margin " << margin;
      EXPECT_GT(L.value, truth * (1.0 - 1e-6))
          << "n " << n << " margin " << margin << ": " << L.method;
      EXPECT_GE(w.Clearance(L.argmax).distance, margin);
    }
  }
}

// f(x, u) = u_0 A x + u_1 e_0: df/dx = u_0 A, so over u_0 in [-2, 1] the
// supremum is 2 |A|_2, at the lower input bound.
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

TEST(EstimateLipschitz, SystemUniformInInput) {
  const SphereWorld w = SphereWorld::PaperExample();
  const Eigen::MatrixXd A = TestMatrix(2);
  InputBounds bounds{Eigen::Vector2d(-2.0, -1.0), Eigen::Vector2d(1.0, 1.0)};
  const System sys = MakeAutoDiffSystem("scaled", 2, 2, Scaled{A}, 0.1, bounds);
  const LipschitzConstant L = EstimateLipschitz(sys, w, 0.01, 300, 5);
  EXPECT_LE(L.value, 2.0 * Norm2(A) * (1 + 1e-12));
  EXPECT_GT(L.value, 2.0 * Norm2(A) * (1 - 1e-9)) << L.method;
  ASSERT_EQ(L.argmax.size(), 4);
  EXPECT_EQ(L.argmax[2], -2.0);
  EXPECT_EQ(L.kind, LipschitzConstant::Kind::kEstimated);
  // Unbounded inputs cannot be sampled uniformly.
  const System free = MakeAutoDiffSystem("scaled", 2, 2, Scaled{A}, 0.1);
  EXPECT_THROW(EstimateLipschitz(free, w, 0.01, 300, 5), InvalidArgumentError);
  InputBounds infinite{Eigen::Vector2d(-INFINITY, -1.0), Eigen::Vector2d(1.0, 1.0)};
  EXPECT_THROW(EstimateLipschitz(MakeAutoDiffSystem("scaled", 2, 2, Scaled{A}, 0.1, infinite), w,
                                 0.01, 300, 5),
               InvalidArgumentError);
}

TEST(EstimateLipschitz, BadArguments) {
  const SphereWorld w = SphereWorld::PaperExample();
  const DifferentiableMap F = MakeDynamicAutoDiffMap(Linear{TestMatrix(2)}, 2, 2);
  const DifferentiableMap F3 = MakeDynamicAutoDiffMap(Linear{TestMatrix(3)}, 3, 3);
  EXPECT_THROW(EstimateLipschitz(F3, w, 0.0, 10, 1), InvalidArgumentError);
  EXPECT_THROW(EstimateLipschitz(F, w, -0.1, 10, 1), InvalidArgumentError);
  EXPECT_THROW(EstimateLipschitz(F, w, 1.0, 10, 1), InvalidArgumentError);
  EXPECT_THROW(EstimateLipschitz(F, w, std::nan(""), 10, 1), InvalidArgumentError);
  EXPECT_THROW(EstimateLipschitz(F, w, 0.0, 0, 1), InvalidArgumentError);
  LipschitzOptions bad;
  bad.ascent_iterations = -1;
  EXPECT_THROW(EstimateLipschitz(F, w, 0.0, 10, 1, bad), InvalidArgumentError);
  const System three = MakeAutoDiffSystem(
      "three", 3, 0,
      [](const auto* x, const auto*, auto* xdot) {
        for (int i = 0; i < 3; ++i) xdot[i] = x[i];
      },
      0.0);
  EXPECT_THROW(EstimateLipschitz(three, w, 0.0, 10, 1), InvalidArgumentError);
}

// The paper's Sec. V: u = -0.01 grad phi, kappa = 2.3, and the single
// integrator, so the closed loop is the law itself. The paper says L = 3 on
// the free space. Oracle for the search: a scan of 20000 angles of the
// inflated obstacle circle |x - (0.2, 0.3)| = 0.1 + margin, where the
// maximum lies (on the side facing the goal, angle ~4.124 rad); the
// estimate must reach the scan's maximum and the scan must not beat it.
// Values (recorded; 200000-angle scans agree to 6 digits):
//   margin 0     -> 32.96,  0.005 -> 17.43,  0.01 -> 10.62,
//   margin 0.02  -> 5.039,  0.03  -> 2.889,  0.05 -> 1.280,  0.1 -> 0.3788,
// and L = 3 is reached at margin ~0.0292: the paper's L = 3 is the
// Lipschitz constant of the closed loop on the points at least ~0.029 from
// the obstacle, not on the whole free space (there it is ~33).
double CircleScan(const DifferentiableMap& F, double margin) {
  double best = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / 20000;
    const double r = 0.1 + margin;
    Eigen::MatrixXd J;
    F.Linearize(Eigen::Vector2d(0.2 + r * std::cos(a), 0.3 + r * std::sin(a)), &J);
    best = std::max(best, Norm2(J));
  }
  return best;
}

TEST(EstimateLipschitz, PaperExample) {
  const SphereWorld w = SphereWorld::PaperExample();
  const DifferentiableMap closed_loop = NavigationFeedbackLaw(w, 2.3, 0.01);
  struct Row {
    double margin, value;
  };
  const Row rows[] = {{0.0, 32.9617},  {0.005, 17.4253}, {0.01, 10.6208}, {0.02, 5.03864},
                      {0.03, 2.88940}, {0.05, 1.27967},  {0.1, 0.378837}};
  double previous = INFINITY;
  for (const Row& row : rows) {
    const LipschitzConstant L = EstimateLipschitz(closed_loop, w, row.margin, 4000, 1);
    std::printf("paper example: margin %.3f  L = %.6g at (%.4f, %.4f), %lld samples\n", row.margin,
                L.value, L.argmax[0], L.argmax[1], static_cast<long long>(L.samples));
    EXPECT_NEAR(L.value, row.value, 1e-5 * row.value) << "margin " << row.margin;
    const double scan = CircleScan(closed_loop, row.margin);
    EXPECT_GE(L.value, scan * (1 - 1e-9)) << "margin " << row.margin;
    EXPECT_LE(L.value, previous);
    EXPECT_GE(w.Clearance(L.argmax).distance, row.margin);
    previous = L.value;
  }
  // Where the paper's L = 3 holds.
  EXPECT_NEAR(EstimateLipschitz(closed_loop, w, 0.0292, 4000, 1).value, 3.0, 0.01);
  EXPECT_GT(EstimateLipschitz(closed_loop, w, 0.028, 4000, 1).value, 3.0);
  EXPECT_LT(EstimateLipschitz(closed_loop, w, 0.030, 4000, 1).value, 3.0);
}

// The same through FeedbackPolicy::ClosedLoop() (policy.h), the map the
// controller hands to the estimator: for the single integrator it is the
// law itself.
TEST(EstimateLipschitz, PaperExampleThroughFeedbackPolicy) {
  const SphereWorld w = SphereWorld::PaperExample();
  const System plant = MakeFixedAutoDiffSystem<2, 2>(
      "single integrator",
      [](const auto* x, const auto* u, auto* xdot) {
        (void)x;
        xdot[0] = u[0];
        xdot[1] = u[1];
      },
      0.1);
  const FeedbackPolicy policy(plant, NavigationFeedbackLaw(w, 2.3, 0.01), 0.01, "nav");
  const LipschitzConstant a = EstimateLipschitz(policy.ClosedLoop(), w, 0.02, 2000, 3);
  const LipschitzConstant b =
      EstimateLipschitz(NavigationFeedbackLaw(w, 2.3, 0.01), w, 0.02, 2000, 3);
  EXPECT_NEAR(a.value, b.value, 1e-12 * b.value);
  EXPECT_NEAR(a.value, 5.03864, 1e-5);
}

}  // namespace lipschitz_test
}  // namespace spherecover::mpc
