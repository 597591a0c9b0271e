// Copyright 2026 The spherecover Authors.
// The sphere world and the navigation function of the paper's Sec. V.
//
// Oracles: the paper's formula phi = (|x|^{2 kappa} / (|x|^{2 kappa} +
// beta_0 beta_1))^{1/kappa} written out directly; central finite
// differences of phi for the analytic gradient and of the gradient for the
// Jet Hessian; the closed form of the Hessian at the goal,
// 2 beta(goal)^{-1/kappa} I (from phi ~ gamma / beta^{1/kappa}).
#include "spherecover/mpc/sphere_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace sphere_world_test {

constexpr double kKappa = 2.3;

// A 6-D world: workspace radius 2 at c0, four obstacles, goal off-centre.
SphereWorld SixDWorld() {
  Eigen::VectorXd c0(6);
  c0 << 0.1, -0.2, 0.0, 0.3, 0.0, -0.1;
  std::vector<Sphere> obstacles;
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd c = c0;
    c[i] += (i % 2 ? -1.0 : 1.0) * 0.9;
    c[(i + 2) % 6] += 0.3;
    obstacles.push_back({c, 0.2 + 0.05 * i});
  }
  Eigen::VectorXd goal = c0;
  goal[5] += 0.4;
  return SphereWorld(c0, 2.0, obstacles, goal);
}

// The paper's formula, written out (not via the library's form).
double PaperPhi(const SphereWorld& w, double kappa, const Eigen::VectorXd& x) {
  const double gamma = (x - w.goal()).squaredNorm();
  double beta =
      w.workspace_radius() * w.workspace_radius() - (x - w.workspace_center()).squaredNorm();
  for (const Sphere& o : w.obstacles()) beta *= (x - o.center).squaredNorm() - o.radius * o.radius;
  const double gk = std::pow(gamma, kappa);
  return std::pow(gk / (gk + beta), 1.0 / kappa);
}

double Phi(const SphereWorld& w, const Eigen::VectorXd& x) {
  return NavigationFunction(w, kKappa, x.data());
}

Eigen::VectorXd Grad(const SphereWorld& w, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(w.dim());
  NavigationGradient(w, kKappa, x.data(), g.data());
  return g;
}

Eigen::VectorXd FdGradient(const std::function<double(const Eigen::VectorXd&)>& f,
                           const Eigen::VectorXd& x, double h) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Eigen::VectorXd p = x, m = x;
    p[k] += h;
    m[k] -= h;
    g[k] = (f(p) - f(m)) / (2 * h);
  }
  return g;
}

Eigen::MatrixXd FdJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                           const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Eigen::VectorXd p = x, m = x;
    p[k] += h;
    m[k] -= h;
    J.col(k) = (f(p) - f(m)) / (2 * h);
  }
  return J;
}

// ---------------------------------------------------------------------------
// The world.

TEST(SphereWorld, PaperExample) {
  const SphereWorld w = SphereWorld::PaperExample();
  EXPECT_EQ(w.dim(), 2);
  EXPECT_EQ(w.workspace_radius(), 1.0);
  ASSERT_EQ(w.obstacles().size(), 1u);
  EXPECT_EQ(w.obstacles()[0].center, Eigen::Vector2d(0.2, 0.3));
  EXPECT_EQ(w.obstacles()[0].radius, 0.1);
  EXPECT_EQ(w.goal(), Eigen::Vector2d(0, 0));
  EXPECT_NE(w.BriefReport().find("1 obstacle"), std::string::npos) << w.BriefReport();
}

TEST(SphereWorld, Clearance) {
  const SphereWorld w = SphereWorld::PaperExample();
  WorldClearance c = w.Clearance(Eigen::Vector2d(0, 0));
  EXPECT_NEAR(c.distance, std::hypot(0.2, 0.3) - 0.1, 1e-15);
  EXPECT_EQ(c.nearest, 0);
  c = w.Clearance(Eigen::Vector2d(-0.9, 0));
  EXPECT_NEAR(c.distance, 0.1, 1e-15);
  EXPECT_EQ(c.nearest, WorldClearance::kWorkspaceBoundary);
  c = w.Clearance(Eigen::Vector2d(0.2, 0.3));  // the obstacle's centre
  EXPECT_NEAR(c.distance, -0.1, 1e-15);
  EXPECT_EQ(c.nearest, 0);
  c = w.Clearance(Eigen::Vector2d(1.5, 0));  // outside the workspace
  EXPECT_NEAR(c.distance, -0.5, 1e-15);
  EXPECT_TRUE(w.IsAdmissible(Eigen::Vector2d(-0.5, 0.0), 0.4));
  EXPECT_FALSE(w.IsAdmissible(Eigen::Vector2d(-0.5, 0.0), 0.6));
  EXPECT_THROW(w.Clearance(Eigen::Vector3d(0, 0, 0)), InvalidArgumentError);
}

void ExpectInvalid(const std::function<void()>& make, const std::string& needle) {
  try {
    make();
    ADD_FAILURE() << "no exception, expected one mentioning " << needle;
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SphereWorld, Validation) {
  const Eigen::Vector2d o(0, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalid([&] { SphereWorld(Eigen::VectorXd(), 1.0, {}); }, "dimension");
  ExpectInvalid([&] { SphereWorld(o, -1.0, {}); }, "workspace_radius = -1");
  ExpectInvalid([&] { SphereWorld(o, nan, {}); }, "workspace_radius = nan");
  ExpectInvalid([&] { SphereWorld(Eigen::Vector2d(nan, 0), 1.0, {}); }, "workspace_center");
  ExpectInvalid(
      [&] {
        SphereWorld(o, 1.0, {{Eigen::Vector3d(0.5, 0, 0), 0.1}});
      },
      "obstacles[0].center has size 3");
  ExpectInvalid(
      [&] {
        SphereWorld(o, 1.0, {{Eigen::Vector2d(0.5, 0), 0.0}});
      },
      "obstacles[0].radius = 0");
  ExpectInvalid(
      [&] {
        SphereWorld(o, 1.0, {{Eigen::Vector2d(0.5, 0), nan}});
      },
      "obstacles[0].radius = nan");
  ExpectInvalid(
      [&] {
        SphereWorld(o, 1.0, {{Eigen::Vector2d(0.9, 0), 0.1}});
      },
      "not inside the open workspace");
  ExpectInvalid(
      [&] {
        SphereWorld(o, 1.0, {{Eigen::Vector2d(0.5, 0), 0.1}, {Eigen::Vector2d(0.5, 0.15), 0.1}});
      },
      "obstacles[0] and obstacles[1] intersect");
  ExpectInvalid(
      [&] {
        SphereWorld(o, 1.0, {{Eigen::Vector2d(0.5, 0), 0.1}}, Eigen::Vector2d(0.5, 0.05));
      },
      "goal");
  ExpectInvalid([&] { SphereWorld(o, 1.0, {}, Eigen::Vector2d(1.0, 0)); }, "goal");
  ExpectInvalid([&] { SphereWorld(o, 1.0, {}, Eigen::Vector3d(0, 0, 0)); }, "goal has size 3");
  EXPECT_NO_THROW(SixDWorld());
}

TEST(SphereWorld, SampleAdmissible) {
  const SphereWorld w = SphereWorld::PaperExample();
  const auto a = w.SampleAdmissible(4000, 0.02, 7);
  ASSERT_EQ(a.size(), 4000u);
  int left = 0;
  for (const auto& x : a) {
    EXPECT_GE(w.Clearance(x).distance, 0.02);
    if (x[0] < 0) ++left;
  }
  // Uniform: the left half-disk of radius 0.98 holds half the area (the
  // obstacle is on the right): expect 4000 * (pi 0.98^2 / 2) / area.
  const double pi = 3.14159265358979323846;
  const double area = pi * 0.98 * 0.98 - pi * 0.12 * 0.12;
  const double expected = 4000 * (pi * 0.98 * 0.98 / 2) / area;
  EXPECT_NEAR(left, expected, 4 * std::sqrt(expected));  // 4 sigma
  // Deterministic per seed.
  const auto b = w.SampleAdmissible(4000, 0.02, 7);
  const auto c = w.SampleAdmissible(4000, 0.02, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_TRUE(w.SampleAdmissible(0, 0.0, 1).empty());
  // 6-D.
  const SphereWorld w6 = SixDWorld();
  for (const auto& x : w6.SampleAdmissible(500, 0.05, 3)) {
    ASSERT_EQ(x.size(), 6);
    EXPECT_GE(w6.Clearance(x).distance, 0.05);
  }
  EXPECT_THROW(w.SampleAdmissible(-1, 0.0, 1), InvalidArgumentError);
  EXPECT_THROW(w.SampleAdmissible(10, -0.1, 1), InvalidArgumentError);
  EXPECT_THROW(w.SampleAdmissible(10, 1.0, 1), InvalidArgumentError);
  EXPECT_THROW(w.SampleAdmissible(10, std::nan(""), 1), InvalidArgumentError);
  // An empty region: clearance >= 0.9 needs |x| <= 0.1, all of which lies
  // within 1.0 of the obstacle's centre (|c| = 0.36).
  ExpectInvalid([&] { w.SampleAdmissible(1, 0.9, 1); }, "too thin");
}

// ---------------------------------------------------------------------------
// The navigation function.

TEST(NavigationFunction, MatchesPaperFormulaAndBoundaryValues) {
  for (const SphereWorld& w : {SphereWorld::PaperExample(), SixDWorld()}) {
    EXPECT_EQ(Phi(w, w.goal()), 0.0);
    for (const auto& x : w.SampleAdmissible(300, 1e-3, 11)) {
      const double phi = Phi(w, x);
      EXPECT_GT(phi, 0.0);
      EXPECT_LT(phi, 1.0);
      EXPECT_NEAR(phi, PaperPhi(w, kKappa, x), 1e-13);
    }
    // phi = 1 on the boundary: the workspace sphere and each obstacle.
    Eigen::VectorXd e = Eigen::VectorXd::Unit(w.dim(), 1);
    EXPECT_NEAR(Phi(w, w.workspace_center() + w.workspace_radius() * e), 1.0, 1e-12);
    for (const Sphere& o : w.obstacles()) {
      EXPECT_NEAR(Phi(w, o.center + o.radius * e), 1.0, 1e-12);
    }
  }
}

TEST(NavigationGradient, MatchesFiniteDifferences) {
  for (const SphereWorld& w : {SphereWorld::PaperExample(), SixDWorld()}) {
    auto phi = [&](const Eigen::VectorXd& x) { return Phi(w, x); };
    double worst = 0.0;
    for (const auto& x : w.SampleAdmissible(400, 1e-3, 5)) {
      const Eigen::VectorXd g = Grad(w, x);
      const Eigen::VectorXd fd = FdGradient(phi, x, 1e-6);
      worst = std::max(worst, (g - fd).norm() / std::max(1.0, g.norm()));
    }
    EXPECT_LT(worst, 1e-7) << "dim " << w.dim();
  }
}

TEST(NavigationGradient, FiniteAndCorrectAtTheGoal) {
  for (const SphereWorld& w : {SphereWorld::PaperExample(), SixDWorld()}) {
    const Eigen::VectorXd g0 = Grad(w, w.goal());
    EXPECT_TRUE(g0.allFinite());
    EXPECT_EQ(g0.norm(), 0.0);
    // beta at the goal.
    double beta = w.workspace_radius() * w.workspace_radius() -
                  (w.goal() - w.workspace_center()).squaredNorm();
    for (const Sphere& o : w.obstacles()) {
      beta *= (w.goal() - o.center).squaredNorm() - o.radius * o.radius;
    }
    const double slope = 2.0 * std::pow(beta, -1.0 / kKappa);
    // Near the goal, grad phi ~ 2 beta^{-1/kappa} (x - goal).
    for (double r : {1e-4, 1e-8, 1e-12}) {
      const Eigen::VectorXd x = w.goal() + r * Eigen::VectorXd::Ones(w.dim()).normalized();
      const Eigen::VectorXd g = Grad(w, x);
      ASSERT_TRUE(g.allFinite());
      EXPECT_NEAR((g - slope * (x - w.goal())).norm() / (slope * r), 0.0, 100 * r + 1e-12)
          << "r = " << r;
    }
    // The Jet Hessian at the goal: exactly 2 beta^{-1/kappa} I.
    const DifferentiableMap grad = NavigationGradientMap(w, kKappa);
    Eigen::MatrixXd H;
    const Eigen::VectorXd value = grad.Linearize(w.goal(), &H);
    EXPECT_EQ(value.norm(), 0.0);
    ASSERT_TRUE(H.allFinite());
    EXPECT_LT((H - slope * Eigen::MatrixXd::Identity(w.dim(), w.dim())).norm(), 1e-12 * slope);
    // And phi's Jet gradient there.
    const DifferentiableMap phi = NavigationFunctionMap(w, kKappa);
    Eigen::MatrixXd J;
    phi.Linearize(w.goal(), &J);
    ASSERT_TRUE(J.allFinite());
    EXPECT_EQ(J.norm(), 0.0);
  }
}

TEST(NavigationMaps, JetGradientEqualsAnalyticGradient) {
  for (const SphereWorld& w : {SphereWorld::PaperExample(), SixDWorld()}) {
    const DifferentiableMap phi = NavigationFunctionMap(w, kKappa);
    EXPECT_EQ(phi.in_dim, w.dim());
    EXPECT_EQ(phi.out_dim, 1);
    for (const auto& x : w.SampleAdmissible(200, 1e-3, 17)) {
      Eigen::MatrixXd J;
      const Eigen::VectorXd v = phi.Linearize(x, &J);
      EXPECT_NEAR(v[0], Phi(w, x), 1e-15);
      const Eigen::VectorXd g = Grad(w, x);
      EXPECT_LT((J.transpose() - g).norm(), 1e-12 * std::max(1.0, g.norm()));
      EXPECT_NEAR(phi.Value(x)[0], v[0], 1e-15);
    }
  }
}

TEST(NavigationMaps, HessianMatchesFiniteDifferencesAndIsSymmetric) {
  for (const SphereWorld& w : {SphereWorld::PaperExample(), SixDWorld()}) {
    const DifferentiableMap grad = NavigationGradientMap(w, kKappa);
    const DifferentiableMap phi = NavigationFunctionMap(w, kKappa);
    auto analytic = [&](const Eigen::VectorXd& x) { return Grad(w, x); };
    // The Jet gradient of phi, an independent route to the same Hessian.
    auto jet_gradient = [&](const Eigen::VectorXd& x) {
      Eigen::MatrixXd J;
      phi.Linearize(x, &J);
      return Eigen::VectorXd(J.transpose());
    };
    double worst_fd = 0.0, worst_jet = 0.0, worst_sym = 0.0;
    for (const auto& x : w.SampleAdmissible(200, 1e-3, 23)) {
      Eigen::MatrixXd H;
      const Eigen::VectorXd g = grad.Linearize(x, &H);
      EXPECT_LT((g - Grad(w, x)).norm(), 1e-15 * std::max(1.0, g.norm()));
      const double scale = std::max(1.0, H.norm());
      worst_fd = std::max(worst_fd, (H - FdJacobian(analytic, x, 1e-6)).norm() / scale);
      worst_jet = std::max(worst_jet, (H - FdJacobian(jet_gradient, x, 1e-6)).norm() / scale);
      worst_sym = std::max(worst_sym, (H - H.transpose()).norm() / scale);
    }
    EXPECT_LT(worst_fd, 1e-6) << "dim " << w.dim();
    EXPECT_LT(worst_jet, 1e-6) << "dim " << w.dim();
    EXPECT_LT(worst_sym, 1e-12) << "dim " << w.dim();
  }
}

TEST(NavigationMaps, FeedbackLaw) {
  const SphereWorld w = SphereWorld::PaperExample();
  const DifferentiableMap law = NavigationFeedbackLaw(w, kKappa, 0.01);
  const DifferentiableMap grad = NavigationGradientMap(w, kKappa);
  for (const auto& x : w.SampleAdmissible(50, 0.0, 2)) {
    Eigen::MatrixXd Ju, H;
    const Eigen::VectorXd u = law.Linearize(x, &Ju);
    const Eigen::VectorXd g = grad.Linearize(x, &H);
    EXPECT_LT((u + 0.01 * g).norm(), 1e-17 + 1e-15 * g.norm());
    EXPECT_LT((Ju + 0.01 * H).norm(), 1e-15 * std::max(1.0, H.norm()));
  }
  // The law points downhill: phi decreases along u.
  const Eigen::Vector2d x(0.5, 0.6);
  const Eigen::VectorXd u = law.Value(x);
  EXPECT_LT(Phi(w, x + 1e-3 * u), Phi(w, x));
}

TEST(NavigationMaps, BadArguments) {
  const SphereWorld w = SphereWorld::PaperExample();
  ExpectInvalid([&] { NavigationFunctionMap(w, 0.5); }, "kappa = 0.5");
  ExpectInvalid([&] { NavigationGradientMap(w, std::nan("")); }, "kappa = nan");
  ExpectInvalid([&] { NavigationFeedbackLaw(w, 2.3, 0.0); }, "K = 0");
  ExpectInvalid([&] { NavigationFeedbackLaw(w, 2.3, -1.0); }, "K = -1");
  ExpectInvalid([&] { ValidateKappa(std::numeric_limits<double>::infinity()); }, "kappa = inf");
  EXPECT_NO_THROW(ValidateKappa(1.0));
  const DifferentiableMap phi = NavigationFunctionMap(w, kKappa);
  EXPECT_THROW(phi.Value(Eigen::Vector3d(0, 0, 0)), InvalidArgumentError);
}

}  // namespace sphere_world_test
}  // namespace spherecover::mpc
