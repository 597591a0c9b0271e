// Copyright 2026 The spherecover Authors.
// The N plans of one mouth from one OCP solve (OcpPolicy::SolveMany,
// ocp.h): the Gauss-Newton linear-quadratic model around the hub solution,
// its Riccati recursion, and the checked rollouts of its feedback from every
// centre. No Ceres here; the full solves are OcpPolicy::Solve (ocp.cc).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mpc/ocp_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/core/thread_pool.h"
#include "spherecover/mpc/ocp.h"

namespace spherecover::mpc {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The neighbouring-extremal feedback of the Gauss-Newton LQ model around a
// hub solution (xbar_i, ubar_i): u_i = ubar_i + K_i (x_i - xbar_i) + k_i,
// and the model's optimal cost as a function of the start.
struct Predictor {
  std::vector<Eigen::VectorXd> xbar;         // K + 1
  std::vector<Eigen::VectorXd> ubar;         // K
  std::vector<Eigen::MatrixXd> gain;         // K_i, m x n (zero rows for held inputs)
  std::vector<Eigen::VectorXd> feedforward;  // k_i, m (zero for held inputs)
  std::vector<std::vector<char>> held;       // per interval and input: at a bound at the hub
  double hub_cost = 0.0;
  double dV = 0.0;     // the model's cost change at x0 = hub
  Eigen::VectorXd p0;  // the model's cost gradient in x0
  Eigen::MatrixXd P0;  // the model's cost Hessian in x0

  double ModelCost(const Eigen::VectorXd& dx0) const {
    return hub_cost + dV + p0.dot(dx0) + 0.5 * dx0.dot(P0 * dx0);
  }
};

// Builds the predictor from the hub's knots, or returns why it cannot.
//
// The model. Each interval's cost (h/2) (|r(x_i, u_i)|^2 + |r(x_{i+1},
// u_i)|^2) has its residuals linearised, with x_{i+1} = A_i x_i + B_i u_i
// substituted in the second, so it is (h/2) |e + E_x dx_i + E_u du_i|^2
// with e = [r_a; r_b], E_x = [R_ax; R_bx A_i], E_u = [R_au; R_bx B_i +
// R_bu]: gradient h E'e and Gauss-Newton Hessian h E'E. The terminal
// residual rho_T (|rho_T|^2 / 2 = w V) gives J_T'rho_T and J_T'J_T. The
// recursion is the standard one of the LQ regulator with linear terms
// (iLQR, DDP without second derivatives of f), restricted to the inputs
// that are free at the hub.
std::string BuildPredictor(const OcpTranscription& t, const NominalPlan& hub, Predictor* pr) {
  const int n = t.system().state_dim();
  const int m = t.system().input_dim();
  const auto k = static_cast<std::size_t>(t.intervals());
  const double h = t.step();
  internal::OcpEvaluator ev(t);
  const int p = ev.running_dim();
  const int pt = ev.terminal_dim();
  pr->xbar.assign(hub.states.begin(), hub.states.begin() + static_cast<std::ptrdiff_t>(k + 1));
  pr->ubar.assign(hub.inputs.begin(), hub.inputs.begin() + static_cast<std::ptrdiff_t>(k));
  pr->hub_cost = ev.Cost(pr->xbar, pr->ubar);
  const InputBounds& b = t.system().bounds();
  pr->held.assign(k, std::vector<char>(static_cast<std::size_t>(m), 0));
  for (std::size_t i = 0; i < k && b.bounded(); ++i)
    for (int j = 0; j < m; ++j)
      pr->held[i][static_cast<std::size_t>(j)] =
          pr->ubar[i][j] <= b.lower[j] || pr->ubar[i][j] >= b.upper[j];

  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd pv = Eigen::VectorXd::Zero(n);
  if (pt > 0) {
    Eigen::VectorXd rho(pt);
    Eigen::MatrixXd JT(pt, n);
    ev.TerminalResidual(pr->xbar[k].data(), rho.data(), JT.data());
    P.noalias() = JT.transpose() * JT;
    pv.noalias() = JT.transpose() * rho;
  }
  pr->gain.assign(k, Eigen::MatrixXd::Zero(m, n));
  pr->feedforward.assign(k, Eigen::VectorXd::Zero(m));
  pr->dV = 0.0;
  Eigen::MatrixXd A(n, n), B(n, m), Rax(p, n), Rau(p, m), Rbx(p, n), Rbu(p, m);
  Eigen::MatrixXd Ex(2 * p, n), Eu(2 * p, m);
  Eigen::VectorXd e(2 * p), phi(n);
  for (std::size_t r = k; r-- > 0;) {
    ev.Step(pr->xbar[r].data(), pr->ubar[r].data(), phi.data(), A.data(), B.data());
    Eigen::MatrixXd Qxx = A.transpose() * P * A;
    Eigen::MatrixXd Qux = B.transpose() * P * A;
    Eigen::MatrixXd Quu = B.transpose() * P * B;
    Eigen::VectorXd qx = A.transpose() * pv;
    Eigen::VectorXd qu = B.transpose() * pv;
    if (p > 0) {
      ev.Running(pr->xbar[r].data(), pr->ubar[r].data(), e.data(), Rax.data(), Rau.data());
      ev.Running(pr->xbar[r + 1].data(), pr->ubar[r].data(), e.data() + p, Rbx.data(), Rbu.data());
      Ex.topRows(p) = Rax;
      Ex.bottomRows(p).noalias() = Rbx * A;
      Eu.topRows(p) = Rau;
      Eu.bottomRows(p).noalias() = Rbx * B;
      Eu.bottomRows(p) += Rbu;
      Qxx.noalias() += h * Ex.transpose() * Ex;
      Qux.noalias() += h * Eu.transpose() * Ex;
      Quu.noalias() += h * Eu.transpose() * Eu;
      qx.noalias() += h * Ex.transpose() * e;
      qu.noalias() += h * Eu.transpose() * e;
    }
    std::vector<int> free;
    for (int j = 0; j < m; ++j)
      if (!pr->held[r][static_cast<std::size_t>(j)]) free.push_back(j);
    const int f = static_cast<int>(free.size());
    if (f > 0) {
      Eigen::MatrixXd Qff(f, f), Qfx(f, n);
      Eigen::VectorXd qf(f);
      for (int a = 0; a < f; ++a) {
        qf[a] = qu[free[static_cast<std::size_t>(a)]];
        Qfx.row(a) = Qux.row(free[static_cast<std::size_t>(a)]);
        for (int c = 0; c < f; ++c)
          Qff(a, c) = Quu(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(c)]);
      }
      const Eigen::LLT<Eigen::MatrixXd> llt(Qff);
      // Positive definite with a margin: a pivot below 1e-12 of the largest
      // diagonal entry makes the gains meaningless, not merely inaccurate.
      const double scale = std::max(Qff.diagonal().cwiseAbs().maxCoeff(), 1e-300);
      if (llt.info() != Eigen::Success ||
          llt.matrixLLT().diagonal().array().square().minCoeff() < 1e-12 * scale) {
        std::ostringstream os;
        os << "the input Hessian of interval " << r
           << " is not positive definite on the free inputs (q has no input term and B'PB is "
              "singular there)";
        return os.str();
      }
      const Eigen::MatrixXd Kf = -llt.solve(Qfx);
      const Eigen::VectorXd kf = -llt.solve(qf);
      for (int a = 0; a < f; ++a) {
        pr->gain[r].row(free[static_cast<std::size_t>(a)]) = Kf.row(a);
        pr->feedforward[r][free[static_cast<std::size_t>(a)]] = kf[a];
      }
      Qxx.noalias() += Qfx.transpose() * Kf;
      qx.noalias() += Qfx.transpose() * kf;
      pr->dV += 0.5 * qf.dot(kf);
    }
    P = 0.5 * (Qxx + Qxx.transpose());
    pv = qx;
  }
  pr->P0 = P;
  pr->p0 = pv;
  return std::string();
}

enum class Refusal { kNone, kModelError, kBounds, kNotFinite };

// The rollout of the predictor's feedback from `start`, or the reason it is
// refused.
struct Prediction {
  NominalPlan plan;
  Refusal refusal = Refusal::kNone;
  double model_error = 0.0;
  std::string why;
};

Prediction Predict(const OcpTranscription& t, const Predictor& pr, const Eigen::VectorXd& start,
                   double tolerance) {
  const int n = t.system().state_dim();
  const int m = t.system().input_dim();
  const auto k = static_cast<std::size_t>(t.intervals());
  const InputBounds& b = t.system().bounds();
  internal::OcpEvaluator ev(t);
  Prediction out;
  std::vector<Eigen::VectorXd> states(k + 1, start), inputs(k, Eigen::VectorXd::Zero(m));
  for (std::size_t i = 0; i < k; ++i) {
    Eigen::VectorXd u = pr.ubar[i] + pr.gain[i] * (states[i] - pr.xbar[i]) + pr.feedforward[i];
    for (int j = 0; j < m && b.bounded(); ++j) {
      if (pr.held[i][static_cast<std::size_t>(j)]) continue;
      if (u[j] < b.lower[j] || u[j] > b.upper[j]) {
        std::ostringstream os;
        os << "the predicted input " << j << " of interval " << i << " is " << u[j]
           << ", outside its bounds [" << b.lower[j] << ", " << b.upper[j]
           << "] (the active set changed)";
        out.refusal = Refusal::kBounds;
        out.why = os.str();
        return out;
      }
    }
    inputs[i] = u;
    states[i + 1].resize(n);
    ev.Step(states[i].data(), u.data(), states[i + 1].data(), nullptr, nullptr);
    if (!states[i + 1].allFinite() || !u.allFinite()) {
      out.refusal = Refusal::kNotFinite;
      out.why = "the predicted rollout is not finite at interval " + std::to_string(i);
      return out;
    }
  }
  const double cost = ev.Cost(states, inputs);
  const double model = pr.ModelCost(start - pr.xbar[0]);
  const double scale = std::max(std::abs(cost), std::abs(model));
  out.model_error = scale > 0 ? std::abs(cost - model) / scale : 0.0;
  std::ostringstream os;
  os.precision(3);
  if (!std::isfinite(cost) || std::abs(cost - model) > tolerance * scale + 1e-12) {
    os << "the predicted plan costs " << cost << " against the model's " << model
       << " (relative error " << out.model_error << " > predictor_tolerance " << tolerance << ")";
    out.refusal = std::isfinite(cost) ? Refusal::kModelError : Refusal::kNotFinite;
    out.why = os.str();
    return out;
  }
  out.plan = t.MakePlan(states, inputs);
  out.plan.cost = cost;
  out.plan.converged = true;
  os << "tangential predictor (Gauss-Newton) from the solve at the mouth centre; cost-model "
        "error "
     << out.model_error << " (predictor_tolerance " << tolerance << ")";
  out.plan.termination = os.str();
  return out;
}

void CheckStarts(const System& system, const Eigen::VectorXd& hub, const Eigen::MatrixXd& starts,
                 const std::string& who) {
  const int n = system.state_dim();
  if (hub.size() != n || starts.rows() != n || !hub.allFinite() || !starts.allFinite()) {
    std::ostringstream os;
    os << who << ": SolveMany: hub has size " << hub.size() << " and starts " << starts.rows()
       << " rows (expected the state dimension " << n << "), or one is not finite";
    throw InvalidArgumentError(os.str());
  }
}

}  // namespace

std::vector<NominalPlan> OcpPolicy::PlanMany(const Eigen::VectorXd& hub,
                                             const Eigen::MatrixXd& starts, double horizon,
                                             const NominalPlan* warm, ThreadPool& pool) const {
  return SolveMany(hub, starts, horizon, warm, pool, options_.mouth_plans, nullptr);
}

std::vector<NominalPlan> OcpPolicy::SolveMany(const Eigen::VectorXd& hub,
                                              const Eigen::MatrixXd& starts, double horizon,
                                              const NominalPlan* warm, ThreadPool& pool,
                                              OcpMouthPlans how,
                                              OcpMouthSummary* summary_out) const {
  const auto start = std::chrono::steady_clock::now();
  CheckStarts(system_, hub, starts, name_);
  if (how != OcpMouthPlans::kFullSolves && how != OcpMouthPlans::kSensitivity) {
    std::ostringstream os;
    os << name_ << ": SolveMany: how = " << static_cast<int>(how) << " (not an OcpMouthPlans)";
    throw InvalidArgumentError(os.str());
  }
  const auto count = static_cast<std::size_t>(starts.cols());
  OcpMouthSummary summary;
  summary.mouth_plans = how;
  std::vector<NominalPlan> plans(count);

  const OcpTranscription t(system_, options_, horizon);
  std::optional<Predictor> predictor;
  NominalPlan hub_plan;
  if (how == OcpMouthPlans::kSensitivity) {
    hub_plan = Solve(hub, horizon, warm, &summary.hub);
    if (summary.hub.termination == OcpSummary::Termination::kNoInputs) {
      summary.predictor_unavailable =
          "the system has no inputs: every plan is the rollout of its start";
    } else if (summary.hub.termination != OcpSummary::Termination::kConverged) {
      summary.predictor_unavailable =
          std::string("the solve at the hub did not converge: ") + hub_plan.termination;
    } else {
      predictor.emplace();
      summary.predictor_unavailable = BuildPredictor(t, hub_plan, &*predictor);
      if (!summary.predictor_unavailable.empty()) predictor.reset();
    }
    summary.hub_seconds = SecondsSince(start);
  }

  std::vector<Refusal> refusals(count, Refusal::kNone);
  std::vector<char> predicted(count, 0);
  std::vector<double> model_errors(count, 0.0);
  pool.ParallelFor(starts.cols(), [&](std::int64_t jj) {
    const auto j = static_cast<std::size_t>(jj);
    const Eigen::VectorXd s = starts.col(static_cast<Eigen::Index>(jj));
    if (predictor) {
      if (s == hub) {
        plans[j] = hub_plan;
        predicted[j] = 1;
        return;
      }
      const auto begin = std::chrono::steady_clock::now();
      Prediction p = Predict(t, *predictor, s, options_.predictor_tolerance);
      if (p.refusal == Refusal::kNone) {
        plans[j] = std::move(p.plan);
        plans[j].solve_seconds = SecondsSince(begin);
        predicted[j] = 1;
        model_errors[j] = p.model_error;
        return;
      }
      refusals[j] = p.refusal;
      plans[j] = Solve(s, horizon, warm, nullptr);
      plans[j].termination =
          "full solve (the prediction was refused: " + p.why + "): " + plans[j].termination;
      return;
    }
    plans[j] = Solve(s, horizon, warm, nullptr);
  });
  for (std::size_t j = 0; j < count; ++j) {
    summary.predicted += predicted[j];
    summary.refused_model_error += refusals[j] == Refusal::kModelError;
    summary.refused_bounds += refusals[j] == Refusal::kBounds;
    summary.refused_not_finite += refusals[j] == Refusal::kNotFinite;
    summary.max_model_error = std::max(summary.max_model_error, model_errors[j]);
  }
  summary.full_solves = static_cast<int>(count) - summary.predicted;
  summary.seconds = SecondsSince(start);
  if (summary_out) *summary_out = summary;
  return plans;
}

}  // namespace spherecover::mpc
