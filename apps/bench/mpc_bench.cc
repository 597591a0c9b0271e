// Copyright 2026 The spherecover Authors.
//
// MPC benchmarks, named mpc/<what>: the finite-horizon OCP (3) of the
// paper's Sec. V example solved by OcpPolicy (ocp.h), and the same
// transcription solved by Ipopt for comparison.
//
// The OCP: the single integrator xdot = u in the plane, |u_j| <= 1,
// q = 0.1 |u|^2, V = phi (kappa = 2.3, the navigation function of
// sphere_world.h, as RadialResidual), T = 1 s in K = 10 intervals of the
// control horizon delta = 0.1 s, from x0 = (0.4, 0.6).
//   mpc/ocp_paper_cold   one solve from x0, cold start (u = 0)
//   mpc/ocp_paper_warm   one solve from x1 = xhat(delta; x0), warm-started
//                        from the plan from x0 shifted by delta: the solve
//                        the controller makes for the next horizon
//   mpc/ocp_paper_13     the 13 warm solves of one control horizon, from
//                        the centres of the paper's 13-ball hexagonal cover
//                        (R = 0.027404, eps = 0.011662, Fig. 4) around x1;
//                        counter delta_fraction = time / delta
//   mpc/ocp_paper_ipopt  the cold solve of mpc/ocp_paper_cold by Ipopt
//                        3.11 (Debian, MUMPS): the same OcpTranscription
//                        (variables x_1..x_K, u_0..u_{K-1}, the defects as
//                        equality constraints, the bounds as variable
//                        bounds, J_h as objective, exact first derivatives,
//                        the Gauss-Newton Hessian that Ceres uses too) from
//                        the same initial guess and to the same defect
//                        tolerance; counters ipopt_over_ceres (best time of
//                        each, OcpPolicy's cold solve timed here too) and
//                        both costs
//   mpc/ocp_paper_ipopt_lbfgs  the same with Ipopt's L-BFGS Hessian
//   mpc/horizon/<feedback|ocp>_4d/<sync|async>  one Boundary() of the
//                        robust cover MPC (robust_cover_mpc.h) on a 4-D
//                        system whose mouth needs 51 centres (R*/eps =
//                        1.63: L = 1, mu = 0.1, eps = 0.02, delta = 0.1;
//                        optimised lattice cover, 2 threads); the time is
//                        the call's latency (manual time), with the N
//                        plans of the next boundary inside it (sync) or
//                        started in the background (async,
//                        RobustCoverMpcOptions::asynchronous_plans; the
//                        horizon is then waited out untimed, as the plant
//                        would run it). feedback_4d: xdot = 0.5 x + u,
//                        u = -1.5 x, RK4 plans at step 0.01; ocp_4d: two
//                        double integrators, OcpPolicy with T = 0.5 s in 5
//                        intervals, Q = I, R = 0.1 I, |u_j| <= 2. Counters
//                        centers, plans_ms (the N plans' wall time, the
//                        whole horizon's compute), wait_ms and
//                        boundary_over_plans
//   mpc/mouth_plans/<double_integrators|cart_pole>/<full|sensitivity>  one
//                        Boundary() of the controller of mpc/horizon (sync)
//                        with the N = 51 plans of the next mouth made by
//                        OcpPolicy::PlanMany as OcpOptions::mouth_plans
//                        says: N full solves, or one solve at the mouth
//                        centre and the tangential predictor per centre.
//                        double_integrators: the ocp_4d problem;
//                        cart_pole: tests/mpc/test_maps.h's cart-pole from
//                        (0.4, -0.3, 0.2, 0.1), T = 1 s in 10 intervals,
//                        Q = diag(1, 10, 0.1, 0.1), R = 0.01, V = |x|_P^2,
//                        P = diag(10, 100, 1, 1). Counters as mpc/horizon,
//                        and applied_predicted (the fraction of boundaries
//                        whose applied plan came from the predictor)
//   mpc/ocp_solver/<dense|sparse>/<variables>  one cold solve of a chain
//                        of n/2 damped masses with m forces (Chain below)
//                        with K (n + m) variables; counter us_per_iteration,
//                        for OcpOptions::dense_max_variables
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "mpc/test_maps.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover {
namespace {

using mpc::NominalPlan;
using mpc::OcpOptions;
using mpc::OcpPolicy;
using mpc::OcpSummary;
using mpc::OcpTranscription;

struct SingleIntegrator {
  template <typename T>
  void operator()(const T* /*x*/, const T* u, T* xdot) const {
    xdot[0] = u[0];
    xdot[1] = u[1];
  }
};

// A chain of p = n/2 unit masses between walls, springs between
// neighbours, a small sine nonlinearity, forces on the first m masses.
struct Chain {
  int n;
  int m;
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    using std::sin;
    const int p = n / 2;
    for (int i = 0; i < p; ++i) {
      const T left = i > 0 ? x[i - 1] : T(0.0);
      const T right = i + 1 < p ? x[i + 1] : T(0.0);
      xdot[i] = x[p + i];
      xdot[p + i] = left - 2.0 * x[i] + right - 0.1 * sin(x[i]) + (i < m ? u[i] : T(0.0));
    }
  }
};

mpc::System PaperSystem() {
  mpc::InputBounds b;
  b.lower = Eigen::Vector2d::Constant(-1.0);
  b.upper = Eigen::Vector2d::Constant(1.0);
  return mpc::MakeFixedAutoDiffSystem<2, 2>("single integrator", SingleIntegrator{}, 0.1, b);
}

OcpOptions PaperOptions() {
  const mpc::SphereWorld world = mpc::SphereWorld::PaperExample();
  OcpOptions o;
  o.horizon = 1.0;
  o.intervals = 10;
  o.input_weight = Eigen::Vector2d::Constant(0.1);
  o.terminal_residual = mpc::RadialResidual(mpc::NavigationFunctionMap(world, 2.3), world.goal());
  return o;
}

const Eigen::Vector2d kX0(0.4, 0.6);
constexpr double kDelta = 0.1;

// ---------------------------------------------------------------------------
// Ipopt on the same transcription.

class OcpNlp final : public Ipopt::TNLP {
 public:
  // gauss_newton: give Ipopt the Gauss-Newton Hessian of J_h (the
  // curvature Levenberg-Marquardt uses: h J_r' J_r per knot term of q,
  // 2 w J_V' J_V for V = w |r_V|^2) and no constraint curvature, which is
  // exact for dynamics linear in (x, u) such as the paper's integrator;
  // otherwise Ipopt's L-BFGS approximation.
  OcpNlp(const OcpTranscription& t, Eigen::VectorXd x0, std::vector<Eigen::VectorXd> states,
         std::vector<Eigen::VectorXd> inputs, bool gauss_newton)
      : t_(t),
        x0_(std::move(x0)),
        states_(std::move(states)),
        inputs_(std::move(inputs)),
        gn_(gauss_newton) {
    n_ = t.system().state_dim();
    m_ = t.system().input_dim();
    k_ = t.intervals();
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = k_ * (n_ + m_);
    m = k_ * n_;
    // Per defect block: I for x_{i+1}, -A_i for x_i (i >= 1), -B_i for u_i.
    nnz_jac_g = k_ * n_ + (k_ - 1) * n_ * n_ + k_ * n_ * m_;
    // Lower triangle: K state blocks, K input blocks, and u_i against x_i
    // (i >= 1) and x_{i+1}.
    nnz_h_lag = gn_ ? k_ * n_ * (n_ + 1) / 2 + k_ * m_ * (m_ + 1) / 2 + (2 * k_ - 1) * m_ * n_ : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    const mpc::InputBounds& b = t_.system().bounds();
    for (Ipopt::Index v = 0; v < n; ++v) {
      x_l[v] = -2e19;
      x_u[v] = 2e19;
    }
    for (int i = 0; i < k_; ++i)
      for (int j = 0; j < m_; ++j) {
        const int v = InputIndex(i, j);
        if (b.bounded()) {
          x_l[v] = std::isfinite(b.lower[j]) ? b.lower[j] : -2e19;
          x_u[v] = std::isfinite(b.upper[j]) ? b.upper[j] : 2e19;
        }
      }
    for (Ipopt::Index c = 0; c < m; ++c) g_l[c] = g_u[c] = 0.0;
    return true;
  }

  bool get_starting_point(Ipopt::Index /*n*/, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* /*z_L*/, Ipopt::Number* /*z_U*/, Ipopt::Index /*m*/,
                          bool init_lambda, Ipopt::Number* /*lambda*/) override {
    if (!init_x || init_z || init_lambda) return false;
    for (int i = 1; i <= k_; ++i)
      for (int j = 0; j < n_; ++j) x[StateIndex(i, j)] = states_[static_cast<std::size_t>(i)][j];
    for (int i = 0; i < k_; ++i)
      for (int j = 0; j < m_; ++j) x[InputIndex(i, j)] = inputs_[static_cast<std::size_t>(i)][j];
    return true;
  }

  bool eval_f(Ipopt::Index /*n*/, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override {
    Update(x, new_x);
    obj_value = lin_.cost;
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Ipopt::Index /*n*/, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override {
    Update(x, new_x);
    for (int i = 1; i <= k_; ++i)
      for (int j = 0; j < n_; ++j)
        grad_f[StateIndex(i, j)] = lin_.grad_states[static_cast<std::size_t>(i)][j];
    for (int i = 0; i < k_; ++i)
      for (int j = 0; j < m_; ++j)
        grad_f[InputIndex(i, j)] = lin_.grad_inputs[static_cast<std::size_t>(i)][j];
    return true;
  }

  bool eval_g(Ipopt::Index /*n*/, const Ipopt::Number* x, bool new_x, Ipopt::Index /*m*/,
              Ipopt::Number* g) override {
    Update(x, new_x);
    for (int i = 0; i < k_; ++i)
      for (int j = 0; j < n_; ++j) g[i * n_ + j] = lin_.defects[static_cast<std::size_t>(i)][j];
    return true;
  }

  bool eval_jac_g(Ipopt::Index /*n*/, const Ipopt::Number* x, bool new_x, Ipopt::Index /*m*/,
                  Ipopt::Index /*nele_jac*/, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override {
    if (values == nullptr) {
      int e = 0;
      for (int i = 0; i < k_; ++i) {
        for (int r = 0; r < n_; ++r) {
          iRow[e] = i * n_ + r;
          jCol[e++] = StateIndex(i + 1, r);
        }
        if (i >= 1)
          for (int r = 0; r < n_; ++r)
            for (int c = 0; c < n_; ++c) {
              iRow[e] = i * n_ + r;
              jCol[e++] = StateIndex(i, c);
            }
        for (int r = 0; r < n_; ++r)
          for (int c = 0; c < m_; ++c) {
            iRow[e] = i * n_ + r;
            jCol[e++] = InputIndex(i, c);
          }
      }
      return true;
    }
    Update(x, new_x);
    int e = 0;
    for (int i = 0; i < k_; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      for (int r = 0; r < n_; ++r) values[e++] = 1.0;
      if (i >= 1)
        for (int r = 0; r < n_; ++r)
          for (int c = 0; c < n_; ++c) values[e++] = -lin_.A[ui](r, c);
      for (int r = 0; r < n_; ++r)
        for (int c = 0; c < m_; ++c) values[e++] = -lin_.B[ui](r, c);
    }
    return true;
  }

  bool eval_h(Ipopt::Index /*n*/, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index /*m*/, const Ipopt::Number* /*lambda*/, bool /*new_lambda*/,
              Ipopt::Index /*nele_hess*/, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (!gn_) return false;
    int e = 0;
    if (values == nullptr) {
      for (int i = 1; i <= k_; ++i)
        for (int r = 0; r < n_; ++r)
          for (int c = 0; c <= r; ++c) {
            iRow[e] = StateIndex(i, r);
            jCol[e++] = StateIndex(i, c);
          }
      for (int i = 0; i < k_; ++i)
        for (int r = 0; r < m_; ++r)
          for (int c = 0; c <= r; ++c) {
            iRow[e] = InputIndex(i, r);
            jCol[e++] = InputIndex(i, c);
          }
      for (int i = 0; i < k_; ++i)
        for (int s = i == 0 ? 1 : 0; s < 2; ++s)  // x_i (i >= 1), then x_{i+1}
          for (int r = 0; r < m_; ++r)
            for (int c = 0; c < n_; ++c) {
              iRow[e] = InputIndex(i, r);
              jCol[e++] = StateIndex(i + s, c);
            }
      return true;
    }
    Update(x, new_x);
    const double h = t_.step();
    std::vector<Eigen::MatrixXd> hxx(static_cast<std::size_t>(k_) + 1,
                                     Eigen::MatrixXd::Zero(n_, n_));
    std::vector<Eigen::MatrixXd> huu(static_cast<std::size_t>(k_), Eigen::MatrixXd::Zero(m_, m_));
    std::vector<Eigen::MatrixXd> hux0(static_cast<std::size_t>(k_)),
        hux1(static_cast<std::size_t>(k_));
    Eigen::MatrixXd ax, au, bx, bu;
    for (int i = 0; i < k_; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      t_.RunningResidual(states_[ui], inputs_[ui], &ax, &au);
      t_.RunningResidual(states_[ui + 1], inputs_[ui], &bx, &bu);
      hxx[ui] += h * ax.transpose() * ax;
      hxx[ui + 1] += h * bx.transpose() * bx;
      huu[ui] = h * (au.transpose() * au + bu.transpose() * bu);
      hux0[ui] = h * au.transpose() * ax;
      hux1[ui] = h * bu.transpose() * bx;
    }
    const mpc::DifferentiableMap& rv = t_.options().terminal_residual;
    if (rv.eval) {
      Eigen::MatrixXd jv;
      rv.Linearize(states_.back(), &jv);
      hxx.back() += 2.0 * t_.options().terminal_weight * jv.transpose() * jv;
    }
    for (int i = 1; i <= k_; ++i)
      for (int r = 0; r < n_; ++r)
        for (int c = 0; c <= r; ++c)
          values[e++] = obj_factor * hxx[static_cast<std::size_t>(i)](r, c);
    for (int i = 0; i < k_; ++i)
      for (int r = 0; r < m_; ++r)
        for (int c = 0; c <= r; ++c)
          values[e++] = obj_factor * huu[static_cast<std::size_t>(i)](r, c);
    for (int i = 0; i < k_; ++i)
      for (int s = i == 0 ? 1 : 0; s < 2; ++s)
        for (int r = 0; r < m_; ++r)
          for (int c = 0; c < n_; ++c)
            values[e++] = obj_factor * (s == 0 ? hux0 : hux1)[static_cast<std::size_t>(i)](r, c);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index /*n*/, const Ipopt::Number* x,
                         const Ipopt::Number* /*z_L*/, const Ipopt::Number* /*z_U*/,
                         Ipopt::Index /*m*/, const Ipopt::Number* /*g*/,
                         const Ipopt::Number* /*lambda*/, Ipopt::Number obj_value,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    status_ = status;
    cost_ = obj_value;
    Update(x, true);
    max_defect_ = 0.0;
    for (const auto& d : lin_.defects)
      max_defect_ = std::max(max_defect_, d.lpNorm<Eigen::Infinity>());
  }

  Ipopt::SolverReturn status() const { return status_; }
  double cost() const { return cost_; }
  double max_defect() const { return max_defect_; }

 private:
  int StateIndex(int i, int j) const { return (i - 1) * n_ + j; }  // x_1..x_K
  int InputIndex(int i, int j) const { return k_ * n_ + i * m_ + j; }

  void Update(const Ipopt::Number* x, bool new_x) {
    if (!new_x && have_) return;
    states_[0] = x0_;
    for (int i = 1; i <= k_; ++i)
      for (int j = 0; j < n_; ++j) states_[static_cast<std::size_t>(i)][j] = x[StateIndex(i, j)];
    for (int i = 0; i < k_; ++i)
      for (int j = 0; j < m_; ++j) inputs_[static_cast<std::size_t>(i)][j] = x[InputIndex(i, j)];
    t_.Linearize(states_, inputs_, &lin_);
    have_ = true;
  }

  const OcpTranscription& t_;
  Eigen::VectorXd x0_;
  std::vector<Eigen::VectorXd> states_, inputs_;
  OcpTranscription::Linearization lin_;
  bool have_ = false;
  bool gn_ = false;
  int n_ = 0, m_ = 0, k_ = 0;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  double cost_ = 0.0, max_defect_ = 0.0;
};

Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeIpopt(double defect_tolerance, bool gauss_newton) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation",
                                 gauss_newton ? "exact" : "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-8);
  app->Options()->SetNumericValue("constr_viol_tol", defect_tolerance);
  app->Options()->SetIntegerValue("max_iter", 1000);
  app->Initialize();
  return app;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Boundaries per mpc/horizon run, fixed: the manual time counts only the
// Boundary calls, so a time-based run of the asynchronous rows would wait
// out thousands of untimed horizons; 100 is two restarts of 50 horizons.
constexpr int kHorizonIterations = 100;

// The 4-D systems of mpc/horizon (file header).
struct Linear4 {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    for (int i = 0; i < 4; ++i) xdot[i] = 0.5 * x[i] + u[i];
  }
};
struct Gain4 {
  template <typename T>
  void operator()(const T* x, T* u) const {
    for (int i = 0; i < 4; ++i) u[i] = -1.5 * x[i];
  }
};
using mpc::test_maps::DoubleIntegrators;

// Boundaries of one controller, each timed alone: the measured state is
// the predicted centre moved by a fixed offset inside the mouth.
void HorizonBenchmark(benchmark::State& state, const mpc::NominalPolicy& policy, bool asynchronous,
                      double horizon = 0.5) {
  mpc::RobustCoverMpcOptions o;
  o.delta = 0.1;
  o.eps = 0.02;
  o.lipschitz = 1.0;
  o.horizon = horizon;
  o.cover = mpc::RobustCoverMpcOptions::CoverKind::kOptimized;
  o.threads = 2;
  o.asynchronous_plans = asynchronous;
  mpc::RobustCoverMpc controller(policy, o);
  const Eigen::Vector4d x0(0.4, -0.3, 0.2, 0.1), offset(0.004, -0.003, 0.002, 0.001);
  controller.Reset(x0);
  controller.WaitForPlans();
  double plans = 0.0, wait = 0.0, latency = 0.0;
  int centers = 0;
  std::int64_t predicted = 0;
  for (auto _ : state) {
    const Eigen::VectorXd measured = controller.predicted() + offset;
    const auto t0 = std::chrono::steady_clock::now();
    const mpc::BoundaryRecord& rec = controller.Boundary(measured);
    const double seconds = Seconds(t0);
    state.SetIterationTime(seconds);
    latency += seconds;
    plans += rec.policy_seconds;
    wait += rec.wait_seconds;
    centers = controller.next_cover().count();
    predicted += controller.current_plan().termination.rfind("tangential predictor", 0) == 0;
    // The rest of the horizon, untimed: the background plans finish.
    controller.WaitForPlans();
    // A long run drifts towards the origin; start again where the plans
    // are alike.
    if (rec.k >= 50) {
      controller.Reset(x0);
      controller.WaitForPlans();
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["centers"] = centers;
  state.counters["plans_ms"] = plans / n * 1e3;
  state.counters["wait_ms"] = wait / n * 1e3;
  state.counters["boundary_over_plans"] = plans > 0 ? latency / plans : 0.0;
  state.counters["applied_predicted"] = static_cast<double>(predicted) / n;
}

}  // namespace

void RegisterMpcBenchmarks() {
  benchmark::RegisterBenchmark("mpc/ocp_paper_cold", [](benchmark::State& state) {
    const OcpPolicy policy(PaperSystem(), PaperOptions());
    OcpSummary s;
    for (auto _ : state) {
      const NominalPlan plan = policy.Solve(kX0, 1.0, nullptr, &s);
      benchmark::DoNotOptimize(plan.cost);
    }
    state.counters["iterations"] = s.iterations;
    state.counters["rounds"] = s.outer_iterations;
    state.counters["cost"] = s.cost;
    state.counters["max_defect"] = s.max_defect;
    state.counters["converged"] = s.termination == OcpSummary::Termination::kConverged;
  })->Unit(benchmark::kMicrosecond);

  benchmark::RegisterBenchmark("mpc/ocp_paper_warm", [](benchmark::State& state) {
    const OcpPolicy policy(PaperSystem(), PaperOptions());
    const NominalPlan previous = policy.Plan(kX0, 1.0, nullptr);
    const Eigen::VectorXd x1 = previous.StateAt(kDelta);
    OcpSummary s;
    for (auto _ : state) {
      const NominalPlan plan = policy.Solve(x1, 1.0, &previous, &s);
      benchmark::DoNotOptimize(plan.cost);
    }
    state.counters["iterations"] = s.iterations;
    state.counters["rounds"] = s.outer_iterations;
    state.counters["cost"] = s.cost;
    state.counters["max_defect"] = s.max_defect;
    state.counters["converged"] = s.termination == OcpSummary::Termination::kConverged;
  })->Unit(benchmark::kMicrosecond);

  benchmark::RegisterBenchmark("mpc/ocp_paper_13", [](benchmark::State& state) {
    const OcpPolicy policy(PaperSystem(), PaperOptions());
    const NominalPlan previous = policy.Plan(kX0, 1.0, nullptr);
    Ball ball;
    ball.center = previous.StateAt(kDelta);
    ball.radius = 0.027404;  // R of (8) in Sec. V
    const BallCover cover = MakeLatticeCover(ball, 0.011662, Catalog::Default().Get("hexagonal"));
    const int count = cover.count();
    int converged = 0, iterations = 0;
    for (auto _ : state) {
      converged = iterations = 0;
      for (int c = 0; c < count; ++c) {
        OcpSummary s;
        const NominalPlan plan = policy.Solve(cover.centers.col(c), 1.0, &previous, &s);
        benchmark::DoNotOptimize(plan.cost);
        converged += s.termination == OcpSummary::Termination::kConverged;
        iterations += s.iterations;
      }
    }
    state.counters["centers"] = count;
    state.counters["converged"] = converged;
    state.counters["iterations"] = iterations;
    state.counters["delta_fraction"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * kDelta,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  })->Unit(benchmark::kMillisecond);

  for (const bool asynchronous : {false, true}) {
    const std::string mode = asynchronous ? "async" : "sync";
    benchmark::RegisterBenchmark(
        ("mpc/horizon/feedback_4d/" + mode).c_str(),
        [asynchronous](benchmark::State& state) {
          const mpc::System system = mpc::MakeFixedAutoDiffSystem<4, 4>("linear", Linear4{}, 0.1);
          const mpc::FeedbackPolicy policy(system, mpc::MakeFixedAutoDiffMap<4, 4>(Gain4{}), 0.01);
          HorizonBenchmark(state, policy, asynchronous);
        })
        ->UseManualTime()
        ->Iterations(kHorizonIterations)
        ->Unit(benchmark::kMicrosecond);
  }
  for (const bool asynchronous : {false, true}) {
    const std::string mode = asynchronous ? "async" : "sync";
    benchmark::RegisterBenchmark(("mpc/horizon/ocp_4d/" + mode).c_str(),
                                 [asynchronous](benchmark::State& state) {
                                   mpc::InputBounds b;
                                   b.lower = Eigen::VectorXd::Constant(2, -2.0);
                                   b.upper = Eigen::VectorXd::Constant(2, 2.0);
                                   const mpc::System system = mpc::MakeFixedAutoDiffSystem<4, 2>(
                                       "double integrators", DoubleIntegrators{}, 0.1, b);
                                   OcpOptions oo;
                                   oo.horizon = 0.5;
                                   oo.intervals = 5;
                                   oo.state_weight = Eigen::VectorXd::Ones(4);
                                   oo.input_weight = Eigen::VectorXd::Constant(2, 0.1);
                                   const OcpPolicy policy(system, oo);
                                   HorizonBenchmark(state, policy, asynchronous);
                                 })
        ->UseManualTime()
        ->Iterations(kHorizonIterations)
        ->Unit(benchmark::kMicrosecond);
  }

  for (const bool cart_pole : {false, true}) {
    for (const mpc::OcpMouthPlans how :
         {mpc::OcpMouthPlans::kFullSolves, mpc::OcpMouthPlans::kSensitivity}) {
      const std::string name = std::string("mpc/mouth_plans/") +
                               (cart_pole ? "cart_pole/" : "double_integrators/") +
                               (how == mpc::OcpMouthPlans::kFullSolves ? "full" : "sensitivity");
      benchmark::RegisterBenchmark(
          name.c_str(),
          [cart_pole, how](benchmark::State& state) {
            mpc::InputBounds b;
            b.lower = Eigen::VectorXd::Constant(2, -2.0);
            b.upper = Eigen::VectorXd::Constant(2, 2.0);
            OcpOptions oo;
            if (cart_pole) {
              oo.horizon = 1.0;
              oo.intervals = 10;
              oo.substeps = 2;
              oo.state_weight = Eigen::Vector4d(1.0, 10.0, 0.1, 0.1);
              oo.input_weight = Eigen::VectorXd::Constant(1, 0.01);
              oo.terminal_residual =
                  mpc::test_maps::DiagonalRootResidual(Eigen::Vector4d(10.0, 100.0, 1.0, 1.0));
            } else {
              oo.horizon = 0.5;
              oo.intervals = 5;
              oo.state_weight = Eigen::VectorXd::Ones(4);
              oo.input_weight = Eigen::VectorXd::Constant(2, 0.1);
            }
            oo.mouth_plans = how;
            const mpc::System system = cart_pole
                                           ? mpc::test_maps::CartPoleSystem()
                                           : mpc::MakeFixedAutoDiffSystem<4, 2>(
                                                 "double integrators", DoubleIntegrators{}, 0.1, b);
            const OcpPolicy policy(system, oo);
            HorizonBenchmark(state, policy, false, oo.horizon);
          })
          ->UseManualTime()
          ->Iterations(kHorizonIterations)
          ->Unit(benchmark::kMicrosecond);
    }
  }

  struct Size {
    int n, m, k;
  };
  for (const Size& z : {Size{2, 1, 5}, Size{2, 2, 10}, Size{4, 2, 10}, Size{4, 2, 20}}) {
    for (const mpc::OcpLinearSolver solver :
         {mpc::OcpLinearSolver::kDense, mpc::OcpLinearSolver::kSparse}) {
      const std::string name = std::string("mpc/ocp_solver/") + mpc::ToString(solver) + "/" +
                               std::to_string(z.k * (z.n + z.m));
      benchmark::RegisterBenchmark(name.c_str(), [z, solver](benchmark::State& state) {
        const mpc::System system = mpc::MakeAutoDiffSystem("chain", z.n, z.m, Chain{z.n, z.m}, 0.0);
        OcpOptions o;
        o.horizon = 0.05 * z.k;
        o.intervals = z.k;
        o.state_weight = Eigen::VectorXd::Ones(z.n);
        o.input_weight = Eigen::VectorXd::Constant(z.m, 0.1);
        o.linear_solver = solver;
        const OcpPolicy policy(system, o);
        const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(z.n, 0.5, -0.5);
        OcpSummary s;
        std::int64_t iterations = 0;
        for (auto _ : state) {
          const NominalPlan plan = policy.Solve(x0, o.horizon, nullptr, &s);
          benchmark::DoNotOptimize(plan.cost);
          iterations += s.iterations;
        }
        state.counters["iterations"] = s.iterations;
        state.counters["us_per_iteration"] =
            benchmark::Counter(static_cast<double>(iterations) * 1e-6,
                               benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
      })->Unit(benchmark::kMicrosecond);
    }
  }

  for (const bool gauss_newton : {true, false}) {
    const std::string name = gauss_newton ? "mpc/ocp_paper_ipopt" : "mpc/ocp_paper_ipopt_lbfgs";
    benchmark::RegisterBenchmark(name.c_str(), [gauss_newton](benchmark::State& state) {
      const mpc::System system = PaperSystem();
      const OcpOptions options = PaperOptions();
      const OcpTranscription t(system, options, 1.0);
      std::vector<Eigen::VectorXd> states, inputs;
      t.InitialGuess(kX0, nullptr, &states, &inputs);
      const Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
          MakeIpopt(options.defect_tolerance, gauss_newton);
      // OcpPolicy's cold solve from the same guess, timed here for the ratio.
      const OcpPolicy policy(system, options);
      OcpSummary cs;
      double ceres_seconds = 1e300;
      for (int r = 0; r < 20; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        policy.Solve(kX0, 1.0, nullptr, &cs);
        ceres_seconds = std::min(ceres_seconds, Seconds(t0));
      }
      double ipopt_seconds = 1e300, cost = 0.0, defect = 0.0;
      int status = 0;
      for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        Ipopt::SmartPtr<OcpNlp> nlp = new OcpNlp(t, kX0, states, inputs, gauss_newton);
        status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
        ipopt_seconds = std::min(ipopt_seconds, Seconds(t0));
        cost = nlp->cost();
        defect = nlp->max_defect();
      }
      state.counters["ipopt_status"] = status;  // 0: Solve_Succeeded
      state.counters["ipopt_iterations"] =
          IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : -1;
      state.counters["cost_ipopt"] = cost;
      state.counters["cost_ceres"] = cs.cost;
      state.counters["max_defect_ipopt"] = defect;
      state.counters["ceres_cold_us"] = ceres_seconds * 1e6;
      state.counters["ipopt_over_ceres"] = ipopt_seconds / ceres_seconds;  // best of each
    })->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace spherecover
