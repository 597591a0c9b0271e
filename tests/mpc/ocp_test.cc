// Copyright 2026 The spherecover Authors.
// The multiple-shooting OCP (ocp.h) against independent oracles
// (CONTRIBUTING.md, "Tests"):
//  - the exact zero-order-hold discretisation of the double integrator
//    (RK4 is exact for it, A^2 = 0), written out here, and the discrete
//    Riccati recursion of the same discretised problem (trapezoidal state
//    cost, piecewise-constant input), computed here with Eigen;
//  - with active input bounds, the KKT conditions of the box-constrained
//    condensed QP, whose gradient is built here from the oracle's Ad, Bd;
//  - the RK4 Jacobians against central finite differences of the flow;
//  - the paper's Sec. V example (single integrator, terminal cost the
//    navigation function phi of sphere_world.h) from (0.4, 0.6).
// Each backend (dense QR, sparse normal Cholesky) and each least-squares
// form of V (scalar, residual) runs the same oracle checks.
#include "spherecover/mpc/ocp.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {
namespace ocp_test {

struct DoubleIntegrator {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

// A damped pendulum with torque input: nonlinear in x.
struct Pendulum {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    using std::sin;
    xdot[0] = x[1];
    xdot[1] = -sin(x[0]) - 0.1 * x[1] + u[0] + 0.3 * u[1] * x[0];
  }
};

struct SingleIntegrator2 {
  template <typename T>
  void operator()(const T* /*x*/, const T* u, T* xdot) const {
    xdot[0] = u[0];
    xdot[1] = u[1];
  }
};

System MakeDoubleIntegrator(double bound = std::numeric_limits<double>::infinity()) {
  InputBounds b;
  if (std::isfinite(bound)) {
    b.lower = Eigen::VectorXd::Constant(1, -bound);
    b.upper = Eigen::VectorXd::Constant(1, bound);
  }
  return MakeFixedAutoDiffSystem<2, 1>("double integrator", DoubleIntegrator{}, 0.0, b);
}

Eigen::Matrix2d TerminalP() {
  Eigen::Matrix2d P;
  P << 2.0, 0.5, 0.5, 1.0;
  return P;
}

// V(x) = x' P x as a scalar map and as a residual L' x (P = L L').
struct QuadraticV {
  template <typename T>
  void operator()(const T* x, T* out) const {
    const Eigen::Matrix2d P = TerminalP();
    out[0] = P(0, 0) * x[0] * x[0] + 2.0 * P(0, 1) * x[0] * x[1] + P(1, 1) * x[1] * x[1];
  }
};

DifferentiableMap QuadraticResidual() {
  const Eigen::Matrix2d Lt = TerminalP().llt().matrixL().transpose();
  DifferentiableMap map;
  map.in_dim = 2;
  map.out_dim = 2;
  map.eval = [Lt](const double* x, double* out, double* jac) {
    Eigen::Map<Eigen::Vector2d> value(out);
    value = Lt * Eigen::Map<const Eigen::Vector2d>(x);
    if (jac) Eigen::Map<Eigen::Matrix2d>{jac} = Lt;
  };
  return map;
}

// The three least-squares forms of V (ocp.h).
enum class VForm { kScalar, kCholesky, kRadial };
const char* Name(VForm f) {
  return f == VForm::kScalar ? "scalar_V" : (f == VForm::kCholesky ? "cholesky_V" : "radial_V");
}

// The LQ problem of the tests: Q = diag(1, 0.5), R = 0.2, V = x' P x. The
// defect tolerance is tighter than the default so that the cost matches
// the oracle to 1e-8 (a defect d shifts J_h by about lambda' d).
OcpOptions LqOptions(VForm form, OcpLinearSolver solver) {
  OcpOptions o;
  o.horizon = 2.0;
  o.intervals = 20;
  o.substeps = 2;
  o.state_weight = Eigen::Vector2d(1.0, 0.5);
  o.input_weight = Eigen::VectorXd::Constant(1, 0.2);
  const DifferentiableMap V = MakeFixedAutoDiffMap<2, 1>(QuadraticV{});
  if (form == VForm::kScalar) o.terminal_cost = V;
  if (form == VForm::kCholesky) o.terminal_residual = QuadraticResidual();
  if (form == VForm::kRadial) o.terminal_residual = RadialResidual(V, Eigen::Vector2d::Zero());
  o.linear_solver = solver;
  o.defect_tolerance = 1e-10;
  return o;
}
OcpOptions LqOptions(bool residual_form, OcpLinearSolver solver) {
  return LqOptions(residual_form ? VForm::kCholesky : VForm::kScalar, solver);
}

// The oracle's exact discretisation of the double integrator over h.
void ExactZoh(double h, Eigen::Matrix2d* Ad, Eigen::Vector2d* Bd) {
  *Ad << 1.0, h, 0.0, 1.0;
  *Bd << 0.5 * h * h, h;
}

struct RiccatiSolution {
  std::vector<Eigen::Vector2d> x;
  std::vector<double> u;
  double cost = 0.0;
};

// Minimises sum_i (h/2)(x_i'Q x_i + x_{i+1}'Q x_{i+1}) + h R u_i^2 + x_K'P x_K
// with x_{i+1} = Ad x_i + Bd u_i: the stage cost in (x_i, u_i) is
// x'Qs x + 2 x'Ns u + u'Rs u, Qs = h/2 (Q + Ad'Q Ad), Ns = h/2 Ad'Q Bd,
// Rs = h R + h/2 Bd'Q Bd, and the Riccati recursion runs backwards from P.
RiccatiSolution Riccati(const Eigen::Vector2d& x0, double h, int K, const Eigen::Matrix2d& Q,
                        double R, const Eigen::Matrix2d& P) {
  Eigen::Matrix2d Ad;
  Eigen::Vector2d Bd;
  ExactZoh(h, &Ad, &Bd);
  const Eigen::Matrix2d Qs = 0.5 * h * (Q + Ad.transpose() * Q * Ad);
  const Eigen::Vector2d Ns = 0.5 * h * Ad.transpose() * Q * Bd;
  const double Rs = h * R + 0.5 * h * Bd.dot(Q * Bd);
  std::vector<Eigen::Matrix2d> Pk(static_cast<std::size_t>(K) + 1);
  std::vector<Eigen::RowVector2d> gain(static_cast<std::size_t>(K));
  Pk[static_cast<std::size_t>(K)] = P;
  for (int i = K - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const Eigen::Matrix2d& Pn = Pk[ui + 1];
    const double s = Rs + Bd.dot(Pn * Bd);
    const Eigen::RowVector2d g = (Bd.transpose() * Pn * Ad + Ns.transpose()) / s;
    gain[ui] = g;
    Pk[ui] = Qs + Ad.transpose() * Pn * Ad - (Ad.transpose() * Pn * Bd + Ns) * g;
  }
  RiccatiSolution sol;
  sol.x.push_back(x0);
  for (int i = 0; i < K; ++i) {
    const double u = -gain[static_cast<std::size_t>(i)] * sol.x.back();
    sol.u.push_back(u);
    sol.x.push_back(Ad * sol.x.back() + Bd * u);
  }
  sol.cost = x0.dot(Pk[0] * x0);
  return sol;
}

// Independent check of the defects with the oracle's exact discretisation.
double OracleMaxDefect(const NominalPlan& plan, double h) {
  Eigen::Matrix2d Ad;
  Eigen::Vector2d Bd;
  ExactZoh(h, &Ad, &Bd);
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < plan.states.size(); ++i)
    worst = std::max(worst, (plan.states[i + 1] - Ad * plan.states[i] - Bd * plan.inputs[i][0])
                                .lpNorm<Eigen::Infinity>());
  return worst;
}

// ---------------------------------------------------------------------------

TEST(OcpOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(OcpOptions{}.IsValid(MakeDoubleIntegrator(), &why)) << why;
}

TEST(OcpOptions, EveryInvalidFieldIsNamedWithItsValue) {
  const System sys = MakeDoubleIntegrator();
  struct Case {
    const char* field;
    const char* value;
    void (*mutate)(OcpOptions*);
  };
  const Case cases[] = {
      {"horizon", "-1", [](OcpOptions* o) { o->horizon = -1.0; }},
      {"horizon", "inf",
       [](OcpOptions* o) { o->horizon = std::numeric_limits<double>::infinity(); }},
      {"intervals", "0", [](OcpOptions* o) { o->intervals = 0; }},
      {"substeps", "0", [](OcpOptions* o) { o->substeps = 0; }},
      {"state_weight", "size 3", [](OcpOptions* o) { o->state_weight = Eigen::Vector3d::Ones(); }},
      {"state_weight[1]", "-2",
       [](OcpOptions* o) { o->state_weight = Eigen::Vector2d(1.0, -2.0); }},
      {"input_weight[0]", "nan",
       [](OcpOptions* o) { o->input_weight = Eigen::VectorXd::Constant(1, std::nan("")); }},
      {"state_reference", "size 1",
       [](OcpOptions* o) { o->state_reference = Eigen::VectorXd::Zero(1); }},
      {"terminal_cost", "R^2 -> R^2",
       [](OcpOptions* o) { o->terminal_cost = QuadraticResidual(); }},
      {"both set", "terminal_residual",
       [](OcpOptions* o) {
         o->terminal_cost = MakeFixedAutoDiffMap<2, 1>(QuadraticV{});
         o->terminal_residual = QuadraticResidual();
       }},
      {"running_residual", "R^2 -> R^2",
       [](OcpOptions* o) { o->running_residual = QuadraticResidual(); }},
      {"terminal_weight", "-1", [](OcpOptions* o) { o->terminal_weight = -1.0; }},
      {"terminal_offset", "0", [](OcpOptions* o) { o->terminal_offset = 0.0; }},
      {"max_iterations", "0", [](OcpOptions* o) { o->max_iterations = 0; }},
      {"max_outer_iterations", "-3", [](OcpOptions* o) { o->max_outer_iterations = -3; }},
      {"defect_tolerance", "0", [](OcpOptions* o) { o->defect_tolerance = 0.0; }},
      {"function_tolerance", "-1", [](OcpOptions* o) { o->function_tolerance = -1.0; }},
      {"initial_penalty", "0", [](OcpOptions* o) { o->initial_penalty = 0.0; }},
      {"penalty_growth", "1", [](OcpOptions* o) { o->penalty_growth = 1.0; }},
      {"max_penalty", "10", [](OcpOptions* o) { o->max_penalty = 10.0; }},
      {"dense_max_variables", "-1", [](OcpOptions* o) { o->dense_max_variables = -1; }},
      {"initial_input", "size 2",
       [](OcpOptions* o) { o->initial_input = Eigen::Vector2d::Zero(); }},
      {"warm_shift", "nan", [](OcpOptions* o) { o->warm_shift = std::nan(""); }},
      {"initial_trust_region_radius", "0",
       [](OcpOptions* o) { o->initial_trust_region_radius = 0.0; }},
      {"bound_handling", "7",
       [](OcpOptions* o) { o->bound_handling = static_cast<OcpBoundHandling>(7); }},
      {"linear_solver", "9",
       [](OcpOptions* o) { o->linear_solver = static_cast<OcpLinearSolver>(9); }},
  };
  for (const Case& c : cases) {
    OcpOptions o;
    c.mutate(&o);
    std::string why;
    EXPECT_FALSE(o.IsValid(sys, &why)) << c.field;
    EXPECT_NE(why.find(c.field), std::string::npos) << why;
    EXPECT_NE(why.find(c.value), std::string::npos) << why;
    try {
      OcpPolicy policy(sys, o);
      ADD_FAILURE() << "no exception for " << c.field;
    } catch (const InvalidArgumentError& e) {
      EXPECT_EQ(std::string(e.what()), why);
    }
  }
}

TEST(OcpPolicy, BadArgumentsThrow) {
  const OcpPolicy policy(MakeDoubleIntegrator(), LqOptions(false, OcpLinearSolver::kAuto));
  EXPECT_THROW(policy.Plan(Eigen::Vector3d::Zero(), 1.0, nullptr), InvalidArgumentError);
  EXPECT_THROW(policy.Plan(Eigen::Vector2d(std::nan(""), 0.0), 1.0, nullptr), InvalidArgumentError);
  EXPECT_THROW(policy.Plan(Eigen::Vector2d::Zero(), 0.0, nullptr), InvalidArgumentError);
  NominalPlan empty;
  EXPECT_THROW(policy.Plan(Eigen::Vector2d::Zero(), 1.0, &empty), InvalidArgumentError);
}

// ---------------------------------------------------------------------------
// The transcription.

TEST(OcpTranscription, Rk4IsTheExactDiscretisationOfTheDoubleIntegrator) {
  OcpOptions o = LqOptions(false, OcpLinearSolver::kAuto);
  const OcpTranscription t(MakeDoubleIntegrator(), o, o.horizon);
  EXPECT_EQ(t.intervals(), 20);
  EXPECT_DOUBLE_EQ(t.step(), 0.1);
  Eigen::Matrix2d Ad;
  Eigen::Vector2d Bd;
  ExactZoh(t.step(), &Ad, &Bd);
  Eigen::MatrixXd Jx, Ju;
  const Eigen::Vector2d x(0.3, -1.2);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.7);
  const Eigen::VectorXd next = t.Step(x, u, &Jx, &Ju);
  EXPECT_LT((next - (Ad * x + Bd * u[0])).norm(), 1e-14);
  EXPECT_LT((Jx - Ad).norm(), 1e-14);
  EXPECT_LT((Ju - Bd).norm(), 1e-14);
}

TEST(OcpTranscription, Rk4JacobiansMatchFiniteDifferences) {
  for (int substeps : {1, 3}) {
    OcpOptions o;
    o.horizon = 0.9;
    o.intervals = 3;
    o.substeps = substeps;
    const OcpTranscription t(MakeFixedAutoDiffSystem<2, 2>("pendulum", Pendulum{}, 0.0), o,
                             o.horizon);
    const Eigen::Vector2d x(0.8, -0.4);
    const Eigen::Vector2d u(0.5, -1.1);
    Eigen::MatrixXd Jx, Ju;
    t.Step(x, u, &Jx, &Ju);
    const double e = 1e-6;
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector2d dj = e * Eigen::Vector2d::Unit(j);
      const Eigen::VectorXd fdx = (t.Step(x + dj, u) - t.Step(x - dj, u)) / (2 * e);
      const Eigen::VectorXd fdu = (t.Step(x, u + dj) - t.Step(x, u - dj)) / (2 * e);
      EXPECT_LT((Jx.col(j) - fdx).norm(), 1e-8) << "substeps " << substeps << " x column " << j;
      EXPECT_LT((Ju.col(j) - fdu).norm(), 1e-8) << "substeps " << substeps << " u column " << j;
    }
  }
}

TEST(OcpTranscription, StageAndTerminalGradientsMatchFiniteDifferences) {
  OcpOptions o;
  o.state_weight = Eigen::Vector2d(1.0, 3.0);
  o.state_reference = Eigen::Vector2d(0.2, -0.1);
  o.input_weight = Eigen::Vector2d(0.5, 0.25);
  o.terminal_cost = MakeFixedAutoDiffMap<2, 1>(QuadraticV{});
  o.terminal_weight = 2.0;
  const OcpTranscription t(MakeFixedAutoDiffSystem<2, 2>("pendulum", Pendulum{}, 0.0), o,
                           o.horizon);
  const Eigen::Vector2d xi(0.3, 0.1), ui(-0.2, 0.4), xn(0.5, -0.6);
  Eigen::VectorXd gxi, gui, gxn, gv;
  t.StageCost(xi, ui, xn, &gxi, &gui, &gxn);
  t.TerminalCost(xn, &gv);
  const double e = 1e-6;
  for (int j = 0; j < 2; ++j) {
    const Eigen::Vector2d dj = e * Eigen::Vector2d::Unit(j);
    EXPECT_NEAR(gxi[j], (t.StageCost(xi + dj, ui, xn) - t.StageCost(xi - dj, ui, xn)) / (2 * e),
                1e-7);
    EXPECT_NEAR(gui[j], (t.StageCost(xi, ui + dj, xn) - t.StageCost(xi, ui - dj, xn)) / (2 * e),
                1e-7);
    EXPECT_NEAR(gxn[j], (t.StageCost(xi, ui, xn + dj) - t.StageCost(xi, ui, xn - dj)) / (2 * e),
                1e-7);
    EXPECT_NEAR(gv[j], (t.TerminalCost(xn + dj) - t.TerminalCost(xn - dj)) / (2 * e), 1e-7);
  }
  // The stage cost is the trapezoid of q = |x - x_ref|_Q^2 + |u|_R^2.
  auto q = [&](const Eigen::Vector2d& x, const Eigen::Vector2d& u) {
    const Eigen::Vector2d d = x - Eigen::Vector2d(0.2, -0.1);
    return d[0] * d[0] + 3 * d[1] * d[1] + 0.5 * u[0] * u[0] + 0.25 * u[1] * u[1];
  };
  EXPECT_NEAR(t.StageCost(xi, ui, xn), 0.5 * t.step() * (q(xi, ui) + q(xn, ui)), 1e-15);
  EXPECT_NEAR(t.TerminalCost(xn), 2.0 * xn.dot(TerminalP() * xn), 1e-14);
}

TEST(OcpTranscription, LinearizeAgreesWithCostDefectsAndStep) {
  OcpOptions o;
  o.horizon = 0.6;
  o.intervals = 3;
  o.substeps = 2;
  o.state_weight = Eigen::Vector2d(1.0, 2.0);
  o.input_weight = Eigen::Vector2d(0.3, 0.1);
  o.terminal_residual = QuadraticResidual();
  const OcpTranscription t(MakeFixedAutoDiffSystem<2, 2>("pendulum", Pendulum{}, 0.0), o,
                           o.horizon);
  std::vector<Eigen::VectorXd> xs = {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.3, -0.1),
                                     Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(0.2, 0.4)};
  std::vector<Eigen::VectorXd> us = {Eigen::Vector2d(0.2, -0.3), Eigen::Vector2d(-0.1, 0.5),
                                     Eigen::Vector2d(0.7, 0.1)};
  OcpTranscription::Linearization lin;
  t.Linearize(xs, us, &lin);
  EXPECT_NEAR(lin.cost, t.Cost(xs, us), 1e-14);
  const std::vector<Eigen::VectorXd> d = t.Defects(xs, us);
  const double e = 1e-6;
  for (std::size_t i = 0; i < us.size(); ++i) {
    EXPECT_LT((lin.defects[i] - d[i]).norm(), 1e-15);
    Eigen::MatrixXd A, B;
    t.Step(xs[i], us[i], &A, &B);
    EXPECT_EQ(lin.A[i], A);
    EXPECT_EQ(lin.B[i], B);
    for (int j = 0; j < 2; ++j) {
      auto u2 = us;
      u2[i][j] += e;
      const double up = t.Cost(xs, u2);
      u2[i][j] -= 2 * e;
      EXPECT_NEAR(lin.grad_inputs[i][j], (up - t.Cost(xs, u2)) / (2 * e), 1e-7);
    }
  }
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      auto x2 = xs;
      x2[i][j] += e;
      const double up = t.Cost(x2, us);
      x2[i][j] -= 2 * e;
      EXPECT_NEAR(lin.grad_states[i][j], (up - t.Cost(x2, us)) / (2 * e), 1e-7);
    }
}

TEST(OcpTranscription, OtherHorizonsKeepTheStep) {
  OcpOptions o = LqOptions(false, OcpLinearSolver::kAuto);  // T = 2, K = 20
  const System sys = MakeDoubleIntegrator();
  EXPECT_EQ(OcpTranscription(sys, o, 1.0).intervals(), 10);
  EXPECT_EQ(OcpTranscription(sys, o, 0.25).intervals(), 3);
  EXPECT_DOUBLE_EQ(OcpTranscription(sys, o, 0.25).step(), 0.25 / 3);
  EXPECT_EQ(OcpTranscription(sys, o, 0.01).intervals(), 1);
  const OcpPolicy policy(sys, o);
  const NominalPlan plan = policy.Plan(Eigen::Vector2d(1.0, 0.0), 0.25, nullptr);
  ASSERT_EQ(plan.times.size(), 4u);
  EXPECT_EQ(plan.times.back(), 0.25);
  EXPECT_EQ(plan.horizon, 0.25);
  EXPECT_EQ(plan.states.size(), 4u);
  EXPECT_EQ(plan.inputs.size(), 4u);  // the last input repeated
  EXPECT_EQ(plan.inputs[3], plan.inputs[2]);
}

// ---------------------------------------------------------------------------
// The double integrator against the Riccati oracle, for every backend and
// both forms of V.

class OcpLqTest : public ::testing::TestWithParam<std::tuple<OcpLinearSolver, VForm>> {};

TEST_P(OcpLqTest, MatchesTheDiscreteRiccatiSolution) {
  const auto [solver, form] = GetParam();
  const OcpOptions o = LqOptions(form, solver);
  const OcpPolicy policy(MakeDoubleIntegrator(), o);
  const Eigen::Vector2d x0(1.0, -0.5);
  OcpSummary s;
  const NominalPlan plan = policy.Solve(x0, o.horizon, nullptr, &s);
  ASSERT_TRUE(plan.converged) << s.BriefReport() << "\n" << plan.termination;
  EXPECT_EQ(s.termination, OcpSummary::Termination::kConverged);
  EXPECT_EQ(s.linear_solver, solver);

  const double h = o.horizon / o.intervals;
  const RiccatiSolution oracle = Riccati(
      x0, h, o.intervals, Eigen::Vector2d(1.0, 0.5).asDiagonal().toDenseMatrix(), 0.2, TerminalP());
  ASSERT_EQ(plan.states.size(), oracle.x.size());
  double du = 0.0, dx = 0.0;
  for (std::size_t i = 0; i < oracle.u.size(); ++i)
    du = std::max(du, std::abs(plan.inputs[i][0] - oracle.u[i]));
  for (std::size_t i = 0; i < oracle.x.size(); ++i)
    dx = std::max(dx, (plan.states[i] - oracle.x[i]).norm());
  // Gauss-Newton is exact for the Cholesky form; the rank-one scalar form
  // and the radial form of an anisotropic quadratic converge linearly and
  // stop (function tolerance) with the inputs within a few 1e-6.
  const double tol = form == VForm::kCholesky ? 1e-7 : 5e-6;
  EXPECT_LT(du, tol) << s.BriefReport();
  EXPECT_LT(dx, tol) << s.BriefReport();
  EXPECT_NEAR(plan.cost, oracle.cost, 1e-8 * oracle.cost) << s.BriefReport();
  // The defects, reported and recomputed with the oracle's discretisation.
  EXPECT_LE(s.max_defect, o.defect_tolerance);
  EXPECT_LE(OracleMaxDefect(plan, h), 2 * o.defect_tolerance);
  EXPECT_NE(plan.termination.find("max defect"), std::string::npos) << plan.termination;
  EXPECT_NE(plan.termination.find("CONVERGENCE"), std::string::npos) << plan.termination;
  EXPECT_GT(s.iterations, 0);
  EXPECT_GT(plan.solve_seconds, 0.0);
  // Control() is the open-loop piecewise-constant input.
  EXPECT_EQ(policy.Control(plan, 0.35, Eigen::Vector2d(9.0, 9.0)), plan.inputs[3]);
  EXPECT_FALSE(policy.is_feedback());
}

INSTANTIATE_TEST_SUITE_P(
    Backends, OcpLqTest,
    ::testing::Combine(::testing::Values(OcpLinearSolver::kDense, OcpLinearSolver::kSparse),
                       ::testing::Values(VForm::kScalar, VForm::kCholesky, VForm::kRadial)),
    [](const auto& test_info) {
      return std::string(ToString(std::get<0>(test_info.param))) + "_" +
             Name(std::get<1>(test_info.param));
    });

// The claim of ocp.h: the scalar form sqrt(2 w V) converges, but with many
// more Levenberg-Marquardt iterations than a full-rank residual: the
// Cholesky factor for a quadratic V, the radial residual for phi.
TEST(OcpPolicy, FullRankTerminalResidualsNeedFewerIterationsThanTheScalarForm) {
  int iterations[3] = {0, 0, 0};
  for (VForm form : {VForm::kScalar, VForm::kCholesky}) {
    const OcpOptions o = LqOptions(form, OcpLinearSolver::kAuto);
    OcpSummary s;
    OcpPolicy(MakeDoubleIntegrator(), o).Solve(Eigen::Vector2d(1.0, -0.5), o.horizon, nullptr, &s);
    ASSERT_EQ(s.termination, OcpSummary::Termination::kConverged)
        << Name(form) << ": " << s.BriefReport();
    iterations[static_cast<int>(form)] = s.iterations;
  }
  EXPECT_LT(5 * iterations[1], iterations[0])
      << "cholesky " << iterations[1] << " vs scalar " << iterations[0];
}

TEST(RadialResidual, SquaresToVAndHasTheFiniteDifferenceJacobian) {
  const DifferentiableMap V = NavigationFunctionMap(SphereWorld::PaperExample(), 2.3);
  const DifferentiableMap r = RadialResidual(V, Eigen::Vector2d::Zero());
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.4, 0.6), Eigen::Vector2d(-0.3, 0.1),
                                   Eigen::Vector2d(1e-4, -2e-4), Eigen::Vector2d(1e-9, 0.0)}) {
    Eigen::MatrixXd J;
    const Eigen::VectorXd rx = r.Linearize(x, &J);
    EXPECT_NEAR(rx.squaredNorm(), V.Value(x)[0], 1e-14 + 1e-12 * V.Value(x)[0]) << x.transpose();
    const double e = 1e-7 * std::max(1.0, x.norm());
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector2d dj = std::min(e, 0.1 * x.norm()) * Eigen::Vector2d::Unit(j);
      const Eigen::VectorXd fd = (r.Value(x + dj) - r.Value(x - dj)) / (2 * dj[j]);
      EXPECT_LT((J.col(j) - fd).norm(), 1e-6) << x.transpose() << " column " << j;
    }
  }
  // At the goal: r = 0 and J = sigma I with sigma^2 the limit of V / |x|^2.
  Eigen::MatrixXd J0;
  EXPECT_EQ(r.Linearize(Eigen::Vector2d::Zero(), &J0).norm(), 0.0);
  EXPECT_NEAR(J0(0, 0), J0(1, 1), 1e-12);
  EXPECT_EQ(J0(0, 1), 0.0);
  EXPECT_NEAR(J0(0, 0) * J0(0, 0), V.Value(Eigen::Vector2d(1e-5, 0.0))[0] / 1e-10, 1e-4);
  EXPECT_THROW(RadialResidual(QuadraticResidual(), Eigen::Vector2d::Zero()), InvalidArgumentError);
  EXPECT_THROW(RadialResidual(V, Eigen::Vector3d::Zero()), InvalidArgumentError);
}

TEST(OcpPolicy, AutoPicksTheBackendByTheThreshold) {
  OcpOptions o = LqOptions(true, OcpLinearSolver::kAuto);  // 20 intervals x 3 = 60 variables
  OcpSummary s;
  OcpPolicy(MakeDoubleIntegrator(), o).Solve(Eigen::Vector2d(1, 0), o.horizon, nullptr, &s);
  EXPECT_EQ(s.variables, 60);
  EXPECT_EQ(s.linear_solver, OcpLinearSolver::kSparse);  // above the default 32
  o.dense_max_variables = 60;
  OcpPolicy(MakeDoubleIntegrator(), o).Solve(Eigen::Vector2d(1, 0), o.horizon, nullptr, &s);
  EXPECT_EQ(s.linear_solver, OcpLinearSolver::kDense);
}

// Active bounds: the solution is the minimiser of the strictly convex
// condensed QP over the box iff the KKT conditions hold: the gradient
// vanishes at free inputs, is <= 0 at the upper and >= 0 at the lower
// bound. The gradient is built here from the oracle's Ad, Bd.
TEST(OcpPolicy, ActiveInputBoundsSatisfyTheKktConditionsOfTheBoxQp) {
  const double bound = 0.4;
  // (1, 0.8): every input at the bound; (1, -0.5): the first few.
  const Eigen::Vector2d starts[] = {{1.0, 0.8}, {1.0, -0.5}};
  for (OcpLinearSolver solver : {OcpLinearSolver::kDense, OcpLinearSolver::kSparse}) {
    for (VForm form : {VForm::kScalar, VForm::kCholesky}) {
      for (const Eigen::Vector2d& x0 : starts) {
        SCOPED_TRACE(std::string(ToString(solver)) + " " + Name(form) + " x0 = (" +
                     std::to_string(x0[0]) + ", " + std::to_string(x0[1]) + ")");
        OcpOptions o = LqOptions(form, solver);
        o.dense_max_variables = 1000;  // kDense really is dense here
        const OcpPolicy policy(MakeDoubleIntegrator(bound), o);
        OcpSummary s;
        const NominalPlan plan = policy.Solve(x0, o.horizon, nullptr, &s);
        ASSERT_TRUE(plan.converged) << s.BriefReport();
        const int K = o.intervals;
        const double h = o.horizon / K;
        EXPECT_LE(OracleMaxDefect(plan, h), 2 * o.defect_tolerance);

        Eigen::Matrix2d Ad;
        Eigen::Vector2d Bd;
        ExactZoh(h, &Ad, &Bd);
        // x_i = Ad^i x0 + sum_{j<i} Ad^(i-1-j) Bd u_j, stacked as S x0 + G u.
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2 * K, K);
        Eigen::VectorXd Sx0(2 * K);
        Eigen::Vector2d xi = x0;
        for (int i = 1; i <= K; ++i) {
          xi = Ad * xi;
          Sx0.segment<2>(2 * (i - 1)) = xi;
          Eigen::Matrix2d Ap = Eigen::Matrix2d::Identity();
          for (int j = i - 1; j >= 0; --j) {
            G.block(2 * (i - 1), j, 2, 1) = Ap * Bd;
            Ap = Ap * Ad;
          }
        }
        // J = sum_{i=1..K} x_i' W_i x_i + h R |u|^2 + const, W_i = h Q
        // (i < K), W_K = h/2 Q + P.
        const Eigen::Matrix2d Q = Eigen::Vector2d(1.0, 0.5).asDiagonal();
        Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2 * K, 2 * K);
        for (int i = 1; i <= K; ++i)
          W.block<2, 2>(2 * (i - 1), 2 * (i - 1)) =
              i < K ? Eigen::Matrix2d(h * Q) : Eigen::Matrix2d(0.5 * h * Q + TerminalP());
        Eigen::VectorXd u(K);
        for (int i = 0; i < K; ++i) u[i] = plan.inputs[static_cast<std::size_t>(i)][0];
        const Eigen::VectorXd grad = 2.0 * G.transpose() * W * (Sx0 + G * u) + 2.0 * h * 0.2 * u;
        const double kkt =
            form == VForm::kCholesky ? 1e-7 : 2e-6;  // as in MatchesTheDiscreteRiccatiSolution
        int active = 0;
        for (int i = 0; i < K; ++i) {
          ASSERT_LE(std::abs(u[i]), bound) << "input " << i;
          if (u[i] >= bound) {
            ++active;
            EXPECT_LE(grad[i], kkt) << "input " << i << " at the upper bound";
          } else if (u[i] <= -bound) {
            ++active;
            EXPECT_GE(grad[i], -kkt) << "input " << i << " at the lower bound";
          } else {
            EXPECT_NEAR(grad[i], 0.0, kkt) << "free input " << i;
          }
        }
        EXPECT_EQ(active, s.active_bounds);
        EXPECT_GE(active, 3) << "the bound should be active at the start";
      }
    }
  }
}

// Ceres' own parameter bounds (kept for comparison): the bounds hold, but
// the projected line search stalls well above the optimum.
TEST(OcpPolicy, CeresParameterBoundsHoldTheBoundsButStall) {
  OcpOptions o = LqOptions(VForm::kCholesky, OcpLinearSolver::kAuto);
  const OcpPolicy active(MakeDoubleIntegrator(0.4), o);
  o.bound_handling = OcpBoundHandling::kCeresParameterBounds;
  const OcpPolicy ceres_bounds(MakeDoubleIntegrator(0.4), o);
  OcpSummary sa, sc;
  active.Solve(Eigen::Vector2d(1.0, 0.8), o.horizon, nullptr, &sa);
  const NominalPlan pc = ceres_bounds.Solve(Eigen::Vector2d(1.0, 0.8), o.horizon, nullptr, &sc);
  for (const auto& u : pc.inputs) EXPECT_LE(std::abs(u[0]), 0.4);
  EXPECT_EQ(sa.termination, OcpSummary::Termination::kConverged) << sa.BriefReport();
  EXPECT_GE(sc.cost, sa.cost - 1e-9) << sc.BriefReport();
  EXPECT_GT(sc.iterations, 10 * sa.iterations) << sc.BriefReport() << "\n" << sa.BriefReport();
}

// ---------------------------------------------------------------------------
// Warm starts and the paper's example.

SphereWorld PaperWorld() { return SphereWorld::PaperExample(); }
constexpr double kKappa = 2.3;

// The paper's single integrator xdot = u with |u_j| <= bound, q = 0.1
// |u|^2, V = phi as the radial residual (or the scalar form): a horizon of
// T = 1 s in ten intervals of delta = 0.1 s.
OcpPolicy PaperPolicy(double bound = 1.0, bool radial = true) {
  InputBounds b;
  b.lower = Eigen::Vector2d::Constant(-bound);
  b.upper = Eigen::Vector2d::Constant(bound);
  const System sys =
      MakeFixedAutoDiffSystem<2, 2>("single integrator", SingleIntegrator2{}, 0.1, b);
  OcpOptions o;
  o.horizon = 1.0;
  o.intervals = 10;
  o.input_weight = Eigen::Vector2d::Constant(0.1);
  const DifferentiableMap phi = NavigationFunctionMap(PaperWorld(), kKappa);
  if (radial)
    o.terminal_residual = RadialResidual(phi, PaperWorld().goal());
  else
    o.terminal_cost = phi;
  return OcpPolicy(sys, o, "paper ocp");
}

double Phi(const Eigen::VectorXd& x) { return NavigationFunction(PaperWorld(), kKappa, x.data()); }

TEST(OcpPolicy, PaperExampleDecreasesTheNavigationFunction) {
  const Eigen::Vector2d x0(0.4, 0.6);
  int iterations[2] = {0, 0};  // scalar, radial
  for (bool radial : {true, false}) {
    SCOPED_TRACE(radial ? "radial V" : "scalar V");
    const OcpPolicy policy = PaperPolicy(1.0, radial);
    OcpSummary s;
    const NominalPlan plan = policy.Solve(x0, 1.0, nullptr, &s);
    ASSERT_TRUE(plan.converged) << s.BriefReport() << "\n" << plan.termination;
    iterations[radial ? 1 : 0] = s.iterations;
    EXPECT_LE(s.max_defect, policy.options().defect_tolerance);
    EXPECT_LT(Phi(plan.states.back()), 0.1 * Phi(x0)) << s.BriefReport();
    EXPECT_LT(s.cost, s.initial_cost);
    // Single integrator: x_{i+1} = x_i + h u_i exactly.
    for (std::size_t i = 0; i + 1 < plan.states.size(); ++i) {
      EXPECT_LT((plan.states[i + 1] - plan.states[i] - 0.1 * plan.inputs[i]).norm(), 2e-8);
      EXPECT_LE(plan.inputs[i].cwiseAbs().maxCoeff(), 1.0);
    }
    // The end point is in the free space. (The knots in between need not
    // be: with V = phi at the end only, the straight path from (0.4, 0.6)
    // to the goal crosses the obstacle; the tube feasibility check of Sec.
    // III-C is what rejects such plans.)
    EXPECT_GT(PaperWorld().Clearance(plan.states.back()).distance, 0.0);
    // The receding horizon: re-planning from the predicted state at delta
    // keeps decreasing phi.
    const NominalPlan next = policy.Plan(plan.StateAt(0.1), 1.0, &plan);
    ASSERT_TRUE(next.converged) << next.termination;
    EXPECT_LT(Phi(next.states.back()), Phi(plan.StateAt(0.1)));
  }
  // The radial residual of phi (smooth at the goal) against sqrt(2 phi)
  // (a cone there): see ocp.h.
  EXPECT_LT(3 * iterations[1], iterations[0])
      << "radial " << iterations[1] << " vs scalar " << iterations[0];
}

// A slow robot (|u_j| <= 0.1, as slow as the paper's K = 0.01 feedback
// is, for these gradients): the plan cannot reach the obstacle, one input
// component sits on its bound, and the active set needs its cycle guard.
TEST(OcpPolicy, PaperExampleWithActiveBoundsConverges) {
  const OcpPolicy policy = PaperPolicy(0.1);
  const Eigen::Vector2d x0(0.4, 0.6);
  OcpSummary s;
  const NominalPlan plan = policy.Solve(x0, 1.0, nullptr, &s);
  ASSERT_TRUE(plan.converged) << s.BriefReport() << "\n" << plan.termination;
  EXPECT_GT(s.active_bounds, 0) << s.BriefReport();
  EXPECT_LT(Phi(plan.states.back()), Phi(x0));
  const SphereWorld w = PaperWorld();
  for (const auto& x : plan.states) EXPECT_GT(w.Clearance(x).distance, 0.0) << x.transpose();
  for (const auto& u : plan.inputs) EXPECT_LE(u.cwiseAbs().maxCoeff(), 0.1);
  // No input on the bound can lower the cost by moving into the box, and
  // no free one can lower it at all (first order, finite differences of
  // the transcription's own cost along the rollout).
  const OcpTranscription t(policy.system(), policy.options(), 1.0);
  auto rollout_cost = [&](const std::vector<Eigen::VectorXd>& inputs) {
    std::vector<Eigen::VectorXd> xs{x0};
    for (const auto& u : inputs) xs.push_back(t.Step(xs.back(), u));
    return t.Cost(xs, inputs);
  };
  std::vector<Eigen::VectorXd> u(plan.inputs.begin(), plan.inputs.begin() + 10);
  const double base = rollout_cost(u);
  const double e = 1e-6;
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (int j = 0; j < 2; ++j) {
      const double v = u[i][j];
      auto at = [&](double value) {
        std::vector<Eigen::VectorXd> w2 = u;
        w2[i][j] = value;
        return rollout_cost(w2);
      };
      if (v >= 0.1) {
        EXPECT_GE(at(v - e), base - 1e-12) << "u[" << i << "][" << j << "] at the upper bound";
      } else if (v <= -0.1) {
        EXPECT_GE(at(v + e), base - 1e-12) << "u[" << i << "][" << j << "] at the lower bound";
      } else {
        EXPECT_NEAR((at(v + e) - at(v - e)) / (2 * e), 0.0, 1e-6)
            << "free u[" << i << "][" << j << "]";
      }
    }
  }
}

// The receding horizon on a nonlinear system, the pendulum of
// Rk4JacobiansMatchFiniteDifferences with the torque bounded by 2, from
// theta = 2.5 to the origin (T = 3 s, 30 intervals): each plan starts
// where the previous one is at delta = 0.1 s, once cold and once warm.
TEST(OcpPolicy, WarmStartReducesIterations) {
  InputBounds b;
  b.lower = Eigen::Vector2d(-2.0, 0.0);
  b.upper = Eigen::Vector2d(2.0, 0.0);
  const System sys = MakeFixedAutoDiffSystem<2, 2>("pendulum", Pendulum{}, 0.0, b);
  OcpOptions o;
  o.horizon = 3.0;
  o.intervals = 30;
  o.substeps = 2;
  o.state_weight = Eigen::Vector2d(1.0, 0.1);
  o.input_weight = Eigen::Vector2d(0.05, 0.05);
  DifferentiableMap tr;  // V = 9 |x|^2
  tr.in_dim = 2;
  tr.out_dim = 2;
  tr.eval = [](const double* x, double* out, double* jac) {
    out[0] = 3.0 * x[0];
    out[1] = 3.0 * x[1];
    if (jac) Eigen::Map<Eigen::Matrix2d>{jac} = 3.0 * Eigen::Matrix2d::Identity();
  };
  o.terminal_residual = tr;
  const OcpPolicy policy(sys, o);
  NominalPlan plan = policy.Plan(Eigen::Vector2d(2.5, 0.0), 3.0, nullptr);
  ASSERT_TRUE(plan.converged) << plan.termination;
  int cold_total = 0, warm_total = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd x = plan.StateAt(0.1);
    OcpSummary cold, warm;
    const NominalPlan p_cold = policy.Solve(x, 3.0, nullptr, &cold);
    const NominalPlan p_warm = policy.Solve(x, 3.0, &plan, &warm);
    ASSERT_TRUE(p_cold.converged) << cold.BriefReport();
    ASSERT_TRUE(p_warm.converged) << warm.BriefReport();
    EXPECT_TRUE(warm.warm_started);
    EXPECT_NEAR(warm.warm_shift, 0.1, 1e-9);
    EXPECT_LT(warm.initial_cost, cold.initial_cost);
    EXPECT_LT(warm.iterations, cold.iterations)
        << "warm: " << warm.BriefReport() << "\ncold: " << cold.BriefReport();
    EXPECT_NEAR(p_warm.cost, p_cold.cost, 1e-6 * p_cold.cost);
    cold_total += cold.iterations;
    warm_total += warm.iterations;
    plan = p_warm;
  }
  EXPECT_LT(2 * warm_total, cold_total) << "warm " << warm_total << " vs cold " << cold_total;
}

TEST(OcpPolicy, WarmStartFromTheSolutionAndExplicitShift) {
  const OcpPolicy policy = PaperPolicy();
  OcpSummary first, same, inferred;
  const NominalPlan plan = policy.Solve(Eigen::Vector2d(0.4, 0.6), 1.0, nullptr, &first);
  ASSERT_TRUE(plan.converged);
  // Re-solving from the same start with the solution as warm start needs
  // at most a couple of iterations and one round.
  policy.Solve(Eigen::Vector2d(0.4, 0.6), 1.0, &plan, &same);
  EXPECT_NEAR(same.warm_shift, 0.0, 1e-12);
  EXPECT_LE(same.iterations, 2) << same.BriefReport();
  EXPECT_EQ(same.outer_iterations, 1) << same.BriefReport();
  // An explicit shift gives the same guess as the inferred one.
  const Eigen::VectorXd x1 = plan.StateAt(0.1);
  policy.Solve(x1, 1.0, &plan, &inferred);
  EXPECT_NEAR(inferred.warm_shift, 0.1, 1e-9);
  OcpOptions o = policy.options();
  o.warm_shift = 0.1;
  OcpSummary explicit_shift;
  OcpPolicy(policy.system(), o).Solve(x1, 1.0, &plan, &explicit_shift);
  EXPECT_NEAR(explicit_shift.initial_cost, inferred.initial_cost, 1e-12);
}

TEST(OcpPolicy, ConcurrentPlansEqualSequentialOnes) {
  const OcpPolicy policy = PaperPolicy();
  const std::vector<Eigen::Vector2d> starts = {{0.4, 0.6}, {-0.5, 0.2}, {0.1, -0.7}, {0.6, 0.1}};
  std::vector<NominalPlan> sequential, parallel(starts.size());
  for (const auto& x0 : starts) sequential.push_back(policy.Plan(x0, 1.0, nullptr));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < starts.size(); ++i)
    threads.emplace_back([&, i] { parallel[i] = policy.Plan(starts[i], 1.0, nullptr); });
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < starts.size(); ++i) {
    EXPECT_TRUE(sequential[i].converged) << sequential[i].termination;
    ASSERT_EQ(parallel[i].states.size(), sequential[i].states.size());
    for (std::size_t j = 0; j < sequential[i].states.size(); ++j)
      EXPECT_EQ(parallel[i].states[j], sequential[i].states[j]);
  }
}

struct Decay {
  template <typename T>
  void operator()(const T* x, const T* /*u*/, T* xdot) const {
    xdot[0] = -x[0];
  }
};

TEST(OcpPolicy, ASystemWithoutInputsReturnsItsRollout) {
  OcpOptions o;
  o.state_weight = Eigen::VectorXd::Ones(1);
  const OcpPolicy policy(MakeAutoDiffSystem("decay", 1, 0, Decay{}, 0.0), o);
  OcpSummary s;
  const NominalPlan plan = policy.Solve(Eigen::VectorXd::Ones(1), 1.0, nullptr, &s);
  EXPECT_EQ(s.termination, OcpSummary::Termination::kNoInputs);
  EXPECT_TRUE(plan.converged);
  EXPECT_NEAR(plan.states.back()[0], std::exp(-1.0), 1e-6);
}

}  // namespace ocp_test
}  // namespace spherecover::mpc
