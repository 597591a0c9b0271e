// Copyright 2026 The spherecover Authors.
// The OCP transcription of ocp.h: options, RK4 with exact Jacobians, the
// discretised cost J_h, defects and the initial guess. No Ceres here; the
// solver is in ocp.cc.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mpc/ocp_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/ocp.h"

namespace spherecover::mpc {
namespace {

bool Finite(double v) { return std::isfinite(v); }

bool SetWhy(std::string* why, const std::string& text) {
  if (why != nullptr) *why = "OcpOptions: " + text;
  return false;
}

// Checks a vector option: empty or of size `dim`, finite, and >= 0 if
// nonnegative.
bool CheckVector(const Eigen::VectorXd& v, const char* field, int dim, bool nonnegative,
                 std::string* why) {
  std::ostringstream os;
  if (v.size() != 0 && v.size() != dim) {
    os << field << " has size " << v.size() << " (must be empty or " << dim << ")";
    return SetWhy(why, os.str());
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!Finite(v[i]) || (nonnegative && v[i] < 0)) {
      os << field << "[" << i << "] = " << v[i]
         << (nonnegative ? " (must be finite and >= 0)" : " (must be finite)");
      return SetWhy(why, os.str());
    }
  }
  return true;
}

bool CheckMap(const DifferentiableMap& map, const char* field, int in_dim, int out_dim,
              std::string* why) {
  if (!map.eval) return true;
  if (map.in_dim != in_dim || (out_dim > 0 ? map.out_dim != out_dim : map.out_dim < 1)) {
    std::ostringstream os;
    os << field << " maps R^" << map.in_dim << " -> R^" << map.out_dim << " (must be R^" << in_dim
       << " -> R^" << (out_dim > 0 ? std::to_string(out_dim) : std::string("p, p >= 1")) << ")";
    return SetWhy(why, os.str());
  }
  return true;
}

void CheckVectorArg(const Eigen::VectorXd& v, int dim, const char* what) {
  if (v.size() != dim || !v.allFinite()) {
    std::ostringstream os;
    os << what << " has size " << v.size() << " (expected " << dim << ") or is not finite";
    throw InvalidArgumentError(os.str());
  }
}

// The time at which the polyline through plan.states (at plan.times) comes
// closest to x; the first such time on ties.
double ClosestTime(const NominalPlan& plan, const Eigen::VectorXd& x) {
  const std::size_t count = plan.states.size();
  if (count == 1 || plan.times.size() != count)
    return plan.times.empty() ? 0.0 : plan.times.front();
  double best_t = plan.times.front();
  double best_d = (plan.states.front() - x).squaredNorm();
  for (std::size_t i = 0; i + 1 < count; ++i) {
    const Eigen::VectorXd seg = plan.states[i + 1] - plan.states[i];
    const double len2 = seg.squaredNorm();
    const double s = len2 > 0 ? std::clamp(seg.dot(x - plan.states[i]) / len2, 0.0, 1.0) : 0.0;
    const double d = (plan.states[i] + s * seg - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best_t = plan.times[i] + s * (plan.times[i + 1] - plan.times[i]);
    }
  }
  return best_t;
}

}  // namespace

const char* ToString(OcpLinearSolver solver) {
  switch (solver) {
    case OcpLinearSolver::kAuto:
      return "auto";
    case OcpLinearSolver::kDense:
      return "dense";
    case OcpLinearSolver::kSparse:
      return "sparse";
  }
  return "?";
}

const char* ToString(OcpBoundHandling handling) {
  switch (handling) {
    case OcpBoundHandling::kActiveSet:
      return "active set";
    case OcpBoundHandling::kCeresParameterBounds:
      return "Ceres parameter bounds";
  }
  return "?";
}

const char* ToString(OcpMouthPlans plans) {
  switch (plans) {
    case OcpMouthPlans::kFullSolves:
      return "full solves";
    case OcpMouthPlans::kSensitivity:
      return "sensitivity";
  }
  return "?";
}

const char* ToString(OcpSummary::Termination termination) {
  switch (termination) {
    case OcpSummary::Termination::kConverged:
      return "converged";
    case OcpSummary::Termination::kNoConvergence:
      return "no convergence";
    case OcpSummary::Termination::kDefectNotMet:
      return "defect tolerance not met";
    case OcpSummary::Termination::kFailure:
      return "failure";
    case OcpSummary::Termination::kNoInputs:
      return "no inputs (rollout)";
  }
  return "?";
}

std::string OcpSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "ocp: " << ToString(termination) << ", J = " << cost << ", max defect " << max_defect
     << ", " << outer_iterations << " rounds / " << iterations << " iterations, "
     << ToString(linear_solver) << ", " << (warm_started ? "warm" : "cold") << ", "
     << solve_seconds * 1e3 << " ms";
  return os.str();
}

bool OcpOptions::IsValid(const System& system, std::string* why) const {
  const int n = system.state_dim();
  const int m = system.input_dim();
  std::ostringstream os;
  if (!Finite(horizon) || horizon <= 0) {
    os << "horizon = " << horizon << " (must be finite and > 0)";
    return SetWhy(why, os.str());
  }
  if (intervals < 1) {
    os << "intervals = " << intervals << " (must be >= 1)";
    return SetWhy(why, os.str());
  }
  if (substeps < 1) {
    os << "substeps = " << substeps << " (must be >= 1)";
    return SetWhy(why, os.str());
  }
  if (!CheckVector(state_weight, "state_weight", n, true, why)) return false;
  if (!CheckVector(state_reference, "state_reference", n, false, why)) return false;
  if (!CheckVector(input_weight, "input_weight", m, true, why)) return false;
  if (!CheckMap(running_residual, "running_residual", n + m, 0, why)) return false;
  if (running_residual.eval &&
      (state_weight.size() || input_weight.size() || state_reference.size()))
    return SetWhy(
        why,
        "running_residual is set together with state_weight, input_weight or state_reference "
        "(use one form of q)");
  if (!CheckMap(terminal_cost, "terminal_cost", n, 1, why)) return false;
  if (!CheckMap(terminal_residual, "terminal_residual", n, 0, why)) return false;
  if (terminal_cost.eval && terminal_residual.eval)
    return SetWhy(why, "terminal_cost and terminal_residual are both set (use one form of V)");
  if (!Finite(terminal_weight) || terminal_weight < 0) {
    os << "terminal_weight = " << terminal_weight << " (must be finite and >= 0)";
    return SetWhy(why, os.str());
  }
  if (!Finite(terminal_offset) || terminal_offset <= 0) {
    os << "terminal_offset = " << terminal_offset << " (must be finite and > 0)";
    return SetWhy(why, os.str());
  }
  if (max_iterations < 1) {
    os << "max_iterations = " << max_iterations << " (must be >= 1)";
    return SetWhy(why, os.str());
  }
  if (max_outer_iterations < 1) {
    os << "max_outer_iterations = " << max_outer_iterations << " (must be >= 1)";
    return SetWhy(why, os.str());
  }
  if (!Finite(defect_tolerance) || defect_tolerance <= 0) {
    os << "defect_tolerance = " << defect_tolerance << " (must be finite and > 0)";
    return SetWhy(why, os.str());
  }
  const std::pair<const char*, double> tolerances[] = {
      {"function_tolerance", function_tolerance},
      {"gradient_tolerance", gradient_tolerance},
      {"parameter_tolerance", parameter_tolerance}};
  for (const auto& [field, value] : tolerances) {
    if (!Finite(value) || value < 0) {
      os << field << " = " << value << " (must be finite and >= 0)";
      return SetWhy(why, os.str());
    }
  }
  if (!Finite(initial_penalty) || initial_penalty <= 0) {
    os << "initial_penalty = " << initial_penalty << " (must be finite and > 0)";
    return SetWhy(why, os.str());
  }
  if (!Finite(penalty_growth) || penalty_growth <= 1) {
    os << "penalty_growth = " << penalty_growth << " (must be finite and > 1)";
    return SetWhy(why, os.str());
  }
  if (!Finite(max_penalty) || max_penalty < initial_penalty) {
    os << "max_penalty = " << max_penalty
       << " (must be finite and >= initial_penalty = " << initial_penalty << ")";
    return SetWhy(why, os.str());
  }
  if (linear_solver != OcpLinearSolver::kAuto && linear_solver != OcpLinearSolver::kDense &&
      linear_solver != OcpLinearSolver::kSparse) {
    os << "linear_solver = " << static_cast<int>(linear_solver) << " (not an OcpLinearSolver)";
    return SetWhy(why, os.str());
  }
  if (!Finite(initial_trust_region_radius) || initial_trust_region_radius <= 0) {
    os << "initial_trust_region_radius = " << initial_trust_region_radius
       << " (must be finite and > 0)";
    return SetWhy(why, os.str());
  }
  if (bound_handling != OcpBoundHandling::kActiveSet &&
      bound_handling != OcpBoundHandling::kCeresParameterBounds) {
    os << "bound_handling = " << static_cast<int>(bound_handling) << " (not an OcpBoundHandling)";
    return SetWhy(why, os.str());
  }
  if (dense_max_variables < 0) {
    os << "dense_max_variables = " << dense_max_variables << " (must be >= 0)";
    return SetWhy(why, os.str());
  }
  if (!CheckVector(initial_input, "initial_input", m, false, why)) return false;
  if (std::isnan(warm_shift) || std::isinf(warm_shift)) {
    os << "warm_shift = " << warm_shift << " (must be finite; negative means inferred)";
    return SetWhy(why, os.str());
  }
  if (mouth_plans != OcpMouthPlans::kFullSolves && mouth_plans != OcpMouthPlans::kSensitivity) {
    os << "mouth_plans = " << static_cast<int>(mouth_plans) << " (not an OcpMouthPlans)";
    return SetWhy(why, os.str());
  }
  if (!Finite(predictor_tolerance) || predictor_tolerance <= 0) {
    os << "predictor_tolerance = " << predictor_tolerance << " (must be finite and > 0)";
    return SetWhy(why, os.str());
  }
  return true;
}

// ---------------------------------------------------------------------------
// OcpTranscription

OcpTranscription::OcpTranscription(System system, OcpOptions options, double horizon)
    : system_(std::move(system)), options_(std::move(options)), horizon_(horizon) {
  std::string why;
  if (!options_.IsValid(system_, &why)) throw InvalidArgumentError(why);
  if (!Finite(horizon_) || horizon_ <= 0) {
    std::ostringstream os;
    os << "OCP: horizon = " << horizon_ << " (must be finite and > 0)";
    throw InvalidArgumentError(os.str());
  }
  const double h0 = options_.horizon / options_.intervals;
  // ceil with a relative slack, so that horizon = options.horizon gives
  // exactly options.intervals despite rounding.
  const double ratio = horizon_ / h0;
  const double k = std::ceil(ratio * (1.0 - 1e-12));
  if (!(k <= 1e7)) {
    std::ostringstream os;
    os << "OCP: horizon = " << horizon_ << " needs " << k << " intervals of " << h0
       << " s (more than 1e7)";
    throw InvalidArgumentError(os.str());
  }
  intervals_ = std::max(1, static_cast<int>(k));
  step_ = horizon_ / intervals_;
}

int OcpTranscription::running_residual_dim() const {
  return internal::OcpEvaluator(*this).running_dim();
}

Eigen::VectorXd OcpTranscription::Step(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                       Eigen::MatrixXd* J_x_out, Eigen::MatrixXd* J_u_out) const {
  const int n = system_.state_dim();
  const int m = system_.input_dim();
  CheckVectorArg(x, n, "OcpTranscription::Step: x");
  CheckVectorArg(u, m, "OcpTranscription::Step: u");
  internal::OcpEvaluator ev(*this);
  Eigen::VectorXd out(n);
  if (J_x_out) J_x_out->resize(n, n);
  if (J_u_out) J_u_out->resize(n, m);
  ev.Step(x.data(), u.data(), out.data(), J_x_out ? J_x_out->data() : nullptr,
          J_u_out ? J_u_out->data() : nullptr);
  return out;
}

Eigen::VectorXd OcpTranscription::RunningResidual(const Eigen::VectorXd& x,
                                                  const Eigen::VectorXd& u,
                                                  Eigen::MatrixXd* J_x_out,
                                                  Eigen::MatrixXd* J_u_out) const {
  const int n = system_.state_dim();
  const int m = system_.input_dim();
  CheckVectorArg(x, n, "OcpTranscription::RunningResidual: x");
  CheckVectorArg(u, m, "OcpTranscription::RunningResidual: u");
  internal::OcpEvaluator ev(*this);
  const int p = ev.running_dim();
  Eigen::VectorXd r(p);
  if (J_x_out) J_x_out->resize(p, n);
  if (J_u_out) J_u_out->resize(p, m);
  ev.Running(x.data(), u.data(), r.data(), J_x_out ? J_x_out->data() : nullptr,
             J_u_out ? J_u_out->data() : nullptr);
  return r;
}

double OcpTranscription::TerminalCost(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const {
  CheckVectorArg(x, system_.state_dim(), "OcpTranscription::TerminalCost: x");
  internal::OcpEvaluator ev(*this);
  if (gradient) gradient->resize(system_.state_dim());
  return ev.Terminal(x.data(), gradient ? gradient->data() : nullptr);
}

double OcpTranscription::StageCost(const Eigen::VectorXd& x_i, const Eigen::VectorXd& u_i,
                                   const Eigen::VectorXd& x_next, Eigen::VectorXd* grad_x_i,
                                   Eigen::VectorXd* grad_u_i, Eigen::VectorXd* grad_x_next) const {
  const int n = system_.state_dim();
  const int m = system_.input_dim();
  CheckVectorArg(x_i, n, "OcpTranscription::StageCost: x_i");
  CheckVectorArg(u_i, m, "OcpTranscription::StageCost: u_i");
  CheckVectorArg(x_next, n, "OcpTranscription::StageCost: x_next");
  if (grad_x_i) grad_x_i->resize(n);
  if (grad_u_i) grad_u_i->resize(m);
  if (grad_x_next) grad_x_next->resize(n);
  return internal::OcpEvaluator(*this).StageCost(
      x_i.data(), u_i.data(), x_next.data(), grad_x_i ? grad_x_i->data() : nullptr,
      grad_u_i ? grad_u_i->data() : nullptr, grad_x_next ? grad_x_next->data() : nullptr);
}

namespace {

void CheckKnots(const OcpTranscription& t, const std::vector<Eigen::VectorXd>& states,
                const std::vector<Eigen::VectorXd>& inputs, const char* who) {
  const std::size_t k = static_cast<std::size_t>(t.intervals());
  if (states.size() != k + 1 || inputs.size() < k) {
    std::ostringstream os;
    os << who << ": " << states.size() << " states and " << inputs.size() << " inputs (expected "
       << k + 1 << " and at least " << k << ")";
    throw InvalidArgumentError(os.str());
  }
}

}  // namespace

double OcpTranscription::Cost(const std::vector<Eigen::VectorXd>& states,
                              const std::vector<Eigen::VectorXd>& inputs) const {
  CheckKnots(*this, states, inputs, "OcpTranscription::Cost");
  return internal::OcpEvaluator(*this).Cost(states, inputs);
}

std::vector<Eigen::VectorXd> OcpTranscription::Defects(
    const std::vector<Eigen::VectorXd>& states, const std::vector<Eigen::VectorXd>& inputs) const {
  CheckKnots(*this, states, inputs, "OcpTranscription::Defects");
  std::vector<Eigen::VectorXd> d;
  internal::OcpEvaluator(*this).Defects(states, inputs, &d);
  return d;
}

double OcpTranscription::MaxDefect(const std::vector<Eigen::VectorXd>& states,
                                   const std::vector<Eigen::VectorXd>& inputs) const {
  CheckKnots(*this, states, inputs, "OcpTranscription::MaxDefect");
  return internal::OcpEvaluator(*this).MaxDefect(states, inputs);
}

void OcpTranscription::Linearize(const std::vector<Eigen::VectorXd>& states,
                                 const std::vector<Eigen::VectorXd>& inputs,
                                 Linearization* out) const {
  CheckKnots(*this, states, inputs, "OcpTranscription::Linearize");
  const int n = system_.state_dim();
  const int m = system_.input_dim();
  const auto k = static_cast<std::size_t>(intervals_);
  out->grad_states.resize(k + 1);
  out->grad_inputs.resize(k);
  out->defects.resize(k);
  out->A.resize(k);
  out->B.resize(k);
  for (auto& g : out->grad_states) g.setZero(n);
  internal::OcpEvaluator ev(*this);
  Eigen::VectorXd gi(n), gn(n), phi(n);
  double cost = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    out->grad_inputs[i].resize(m);
    cost += ev.StageCost(states[i].data(), inputs[i].data(), states[i + 1].data(), gi.data(),
                         out->grad_inputs[i].data(), gn.data());
    out->grad_states[i] += gi;
    out->grad_states[i + 1] += gn;
    out->A[i].resize(n, n);
    out->B[i].resize(n, m);
    ev.Step(states[i].data(), inputs[i].data(), phi.data(), out->A[i].data(), out->B[i].data());
    out->defects[i] = states[i + 1] - phi;
  }
  cost += ev.Terminal(states[k].data(), gi.data());
  out->grad_states[k] += gi;
  out->cost = cost;
}

double OcpTranscription::InitialGuess(const Eigen::VectorXd& x0, const NominalPlan* warm,
                                      std::vector<Eigen::VectorXd>* states,
                                      std::vector<Eigen::VectorXd>* inputs) const {
  const int n = system_.state_dim();
  const int m = system_.input_dim();
  CheckVectorArg(x0, n, "OCP: x0");
  const auto k = static_cast<std::size_t>(intervals_);
  inputs->assign(k, Eigen::VectorXd::Zero(m));
  double shift = 0.0;
  if (warm == nullptr) {
    const Eigen::VectorXd u0 = system_.ClampInput(
        options_.initial_input.size() == m ? options_.initial_input : Eigen::VectorXd::Zero(m));
    for (auto& u : *inputs) u = u0;
  } else {
    std::ostringstream os;
    if (warm->states.empty() || warm->inputs.empty() || warm->times.size() != warm->states.size()) {
      os << "OCP: warm plan has " << warm->states.size() << " states, " << warm->times.size()
         << " times and " << warm->inputs.size()
         << " inputs (needs as many times as states, and at least one of each)";
      throw InvalidArgumentError(os.str());
    }
    for (const auto& s : warm->states) CheckVectorArg(s, n, "OCP: a warm plan state");
    for (const auto& u : warm->inputs) CheckVectorArg(u, m, "OCP: a warm plan input");
    shift = options_.warm_shift >= 0 ? options_.warm_shift : ClosestTime(*warm, x0);
    for (std::size_t i = 0; i < k; ++i)
      (*inputs)[i] =
          system_.ClampInput(warm->InputAt(shift + (static_cast<double>(i) + 0.5) * step_));
  }
  internal::OcpEvaluator ev(*this);
  states->assign(k + 1, x0);
  bool finite = true;
  for (std::size_t i = 0; i < k; ++i) {
    (*states)[i + 1].resize(n);
    ev.Step((*states)[i].data(), (*inputs)[i].data(), (*states)[i + 1].data(), nullptr, nullptr);
    finite = finite && (*states)[i + 1].allFinite();
  }
  if (!finite && warm != nullptr) {
    for (std::size_t i = 1; i <= k; ++i)
      (*states)[i] = warm->StateAt(shift + static_cast<double>(i) * step_);
  }
  return shift;
}

NominalPlan OcpTranscription::MakePlan(const std::vector<Eigen::VectorXd>& states,
                                       const std::vector<Eigen::VectorXd>& inputs) const {
  CheckKnots(*this, states, inputs, "OcpTranscription::MakePlan");
  NominalPlan plan;
  plan.start = states.front();
  plan.horizon = horizon_;
  const auto k = static_cast<std::size_t>(intervals_);
  plan.times.resize(k + 1);
  for (std::size_t i = 0; i <= k; ++i) plan.times[i] = static_cast<double>(i) * step_;
  plan.times.back() = horizon_;
  plan.states = states;
  plan.inputs.assign(inputs.begin(), inputs.begin() + static_cast<std::ptrdiff_t>(k));
  plan.inputs.push_back(plan.inputs.back());
  return plan;
}

DifferentiableMap RadialResidual(DifferentiableMap V, Eigen::VectorXd goal) {
  if (!V.eval || V.out_dim != 1 || V.in_dim < 1 || goal.size() != V.in_dim || !goal.allFinite()) {
    std::ostringstream os;
    os << "RadialResidual: V maps R^" << V.in_dim << " -> R^" << V.out_dim
       << " (must be R^n -> R) and goal has size " << goal.size() << " (must be n and finite)";
    throw InvalidArgumentError(os.str());
  }
  const int n = V.in_dim;
  DifferentiableMap r;
  r.in_dim = n;
  r.out_dim = n;
  r.eval = [V = std::move(V), goal = std::move(goal), n](const double* x, double* out,
                                                         double* jac) {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    const Eigen::VectorXd dx = xv - goal;
    const double gamma = dx.squaredNorm();
    double v = 0.0;
    if (gamma < 1e-24) {
      // r = 0 at the goal; sigma (for the Jacobian sigma I) from 1e-6 away.
      Eigen::VectorXd p = xv;
      p[0] += 1e-6;
      V.eval(p.data(), &v, nullptr);
      const double sigma = std::sqrt(std::max(v, 0.0) / ((p - goal).squaredNorm()));
      Eigen::Map<Eigen::VectorXd>(out, n) = sigma * dx;
      if (jac) {
        Eigen::Map<Eigen::MatrixXd> J(jac, n, n);
        J.setZero();
        J.diagonal().setConstant(sigma);
      }
      return;
    }
    Eigen::RowVectorXd grad(n);
    V.eval(x, &v, jac ? grad.data() : nullptr);
    v = std::max(v, 0.0);
    const double sigma = std::sqrt(v / gamma);
    Eigen::Map<Eigen::VectorXd>(out, n) = sigma * dx;
    if (jac) {
      // (grad V - 2 sigma^2 dx)' / (2 sigma gamma); sigma = 0 (V = 0 away
      // from the goal) is guarded, leaving a finite large slope.
      const Eigen::RowVectorXd gs =
          (grad - 2.0 * sigma * sigma * dx.transpose()) / (2.0 * std::max(sigma, 1e-150) * gamma);
      Eigen::Map<Eigen::MatrixXd> J(jac, n, n);
      J.noalias() = dx * gs;
      J.diagonal().array() += sigma;
    }
  };
  return r;
}

DifferentiableMap StackedRunningResidual(const std::vector<DifferentiableMap>& state_residuals,
                                         int input_dim, const Eigen::VectorXd& input_weight) {
  const auto fail = [](const std::string& what) {
    throw InvalidArgumentError("StackedRunningResidual: " + what);
  };
  if (input_dim < 0) fail("input_dim = " + std::to_string(input_dim) + " (must be >= 0)");
  int n = -1;
  int p = 0;
  for (std::size_t j = 0; j < state_residuals.size(); ++j) {
    const DifferentiableMap& r = state_residuals[j];
    std::ostringstream os;
    os << "state_residuals[" << j << "]";
    if (!r.eval) fail(os.str() + " is not set");
    if (r.in_dim < 1 || r.out_dim < 1 || (n >= 0 && r.in_dim != n)) {
      os << " maps R^" << r.in_dim << " -> R^" << r.out_dim
         << " (need R^n -> R^p, p >= 1, the same n >= 1 for all";
      if (n >= 0) os << "; the first has n = " << n;
      os << ")";
      fail(os.str());
    }
    n = r.in_dim;
    p += r.out_dim;
  }
  if (n < 0) fail("state_residuals is empty (need at least one, for the state dimension)");
  if (input_weight.size() != 0 && input_weight.size() != input_dim) {
    std::ostringstream os;
    os << "input_weight has size " << input_weight.size()
       << " (must be empty or input_dim = " << input_dim << ")";
    fail(os.str());
  }
  for (Eigen::Index j = 0; j < input_weight.size(); ++j) {
    if (!std::isfinite(input_weight[j]) || input_weight[j] < 0) {
      std::ostringstream os;
      os << "input_weight[" << j << "] = " << input_weight[j] << " (must be finite and >= 0)";
      fail(os.str());
    }
  }
  const int m = input_dim;
  const int pu = static_cast<int>(input_weight.size());
  const Eigen::VectorXd sqrt_r = input_weight.array().sqrt();
  DifferentiableMap out;
  out.in_dim = n + m;
  out.out_dim = p + pu;
  out.eval = [state_residuals, sqrt_r, n, m, p, pu](const double* in, double* r, double* jac) {
    const int rows = p + pu;
    Eigen::MatrixXd block;
    if (jac) Eigen::Map<Eigen::MatrixXd>(jac, rows, n + m).setZero();
    int row = 0;
    for (const DifferentiableMap& s : state_residuals) {
      if (jac) block.resize(s.out_dim, n);
      s.eval(in, r + row, jac ? block.data() : nullptr);
      if (jac) Eigen::Map<Eigen::MatrixXd>(jac, rows, n + m).block(row, 0, s.out_dim, n) = block;
      row += s.out_dim;
    }
    for (int j = 0; j < pu; ++j) {
      r[p + j] = sqrt_r[j] * in[n + j];
      if (jac) jac[(p + j) + static_cast<std::ptrdiff_t>(n + j) * rows] = sqrt_r[j];
    }
  };
  return out;
}

NominalPlan VelocityPolylineGuess(const Eigen::VectorXd& x0,
                                  const std::vector<Eigen::VectorXd>& waypoints, double horizon,
                                  int intervals, const InputBounds& bounds) {
  const auto fail = [](const std::string& what) {
    throw InvalidArgumentError("VelocityPolylineGuess: " + what);
  };
  const Eigen::Index n = x0.size();
  if (n == 0 || !x0.allFinite()) fail("x0 must be non-empty and finite");
  if (waypoints.empty()) fail("waypoints is empty (need at least the end point)");
  for (std::size_t j = 0; j < waypoints.size(); ++j) {
    if (waypoints[j].size() != n || !waypoints[j].allFinite()) {
      std::ostringstream os;
      os << "waypoints[" << j << "] has size " << waypoints[j].size() << " (must be " << n
         << " and finite)";
      fail(os.str());
    }
  }
  if (!std::isfinite(horizon) || !(horizon > 0)) {
    std::ostringstream os;
    os << "horizon = " << horizon << " (must be finite and > 0)";
    fail(os.str());
  }
  if (intervals < 1) fail("intervals = " + std::to_string(intervals) + " (must be >= 1)");
  if (bounds.bounded() && (bounds.lower.size() != n || bounds.upper.size() != n)) {
    std::ostringstream os;
    os << "bounds have sizes " << bounds.lower.size() << " and " << bounds.upper.size()
       << " (must be " << n << ")";
    fail(os.str());
  }
  // The polyline and its cumulative arc length.
  std::vector<Eigen::VectorXd> pts{x0};
  pts.insert(pts.end(), waypoints.begin(), waypoints.end());
  std::vector<double> arc{0.0};
  for (std::size_t j = 1; j < pts.size(); ++j)
    arc.push_back(arc.back() + (pts[j] - pts[j - 1]).norm());
  const double total = arc.back();
  const auto point_at = [&](double s) -> Eigen::VectorXd {
    if (!(total > 0)) return pts.back();
    for (std::size_t j = 1; j < pts.size(); ++j) {
      if (s <= arc[j] || j + 1 == pts.size()) {
        const double len = arc[j] - arc[j - 1];
        const double a = len > 0 ? std::clamp((s - arc[j - 1]) / len, 0.0, 1.0) : 1.0;
        return pts[j - 1] + a * (pts[j] - pts[j - 1]);
      }
    }
    return pts.back();
  };
  NominalPlan plan;
  plan.start = x0;
  plan.horizon = horizon;
  const double h = horizon / intervals;
  plan.states.push_back(x0);
  plan.times.push_back(0.0);
  for (int i = 0; i < intervals; ++i) {
    const Eigen::VectorXd target_now = point_at(total * i / intervals);
    const Eigen::VectorXd target_next = point_at(total * (i + 1) / intervals);
    Eigen::VectorXd u = (target_next - target_now) / h;
    if (bounds.bounded()) u = u.cwiseMax(bounds.lower).cwiseMin(bounds.upper);
    plan.inputs.push_back(u);
    plan.states.push_back(plan.states.back() + h * u);
    plan.times.push_back(i + 1 == intervals ? horizon : h * (i + 1));
  }
  plan.converged = true;
  plan.termination = "polyline guess";
  return plan;
}

}  // namespace spherecover::mpc

// ---------------------------------------------------------------------------
// OcpEvaluator

namespace spherecover::mpc::internal {

OcpEvaluator::OcpEvaluator(const mpc::OcpTranscription& transcription) : t_(transcription) {
  const mpc::System& sys = t_.system();
  const mpc::OcpOptions& o = t_.options();
  n_ = sys.state_dim();
  m_ = sys.input_dim();
  user_running_ = static_cast<bool>(o.running_residual.eval);
  if (user_running_) {
    p_ = o.running_residual.out_dim;
  } else {
    sqrt_q_ = o.state_weight.cwiseSqrt();
    sqrt_r_ = o.input_weight.cwiseSqrt();
    x_ref_ = o.state_reference.size() == n_ ? o.state_reference : Eigen::VectorXd::Zero(n_);
    p_ = static_cast<int>(sqrt_q_.size() + sqrt_r_.size());
  }
  pt_ = o.terminal_cost.eval ? 1 : (o.terminal_residual.eval ? o.terminal_residual.out_dim : 0);
  xu_.resize(n_ + m_);
  jac_.resize(n_, n_ + m_);
  jac_r_.resize(p_, n_ + m_);
  for (Eigen::VectorXd* v : {&xs_, &xt_, &k1_, &k2_, &k3_, &k4_}) v->resize(n_);
  for (Eigen::MatrixXd* a : {&d1x_, &d2x_, &d3x_, &d4x_, &dx_, &sx_, &tx_}) a->resize(n_, n_);
  for (Eigen::MatrixXd* a : {&d1u_, &d2u_, &d3u_, &d4u_, &du_, &su_, &tu_}) a->resize(n_, m_);
  for (Eigen::VectorXd* v : {&ra_, &rb_}) v->resize(p_);
  for (Eigen::MatrixXd* a : {&rax_, &rbx_}) a->resize(p_, n_);
  for (Eigen::MatrixXd* a : {&rau_, &rbu_}) a->resize(p_, m_);
  phi_.resize(n_);
  vt_.resize(std::max(pt_, 1));
  jt_.resize(o.terminal_cost.eval ? 1 : std::max(pt_, 1), n_);
}

void OcpEvaluator::Stage(const Eigen::VectorXd& point, const double* u, Eigen::VectorXd* k,
                         bool want_jac) {
  xu_.head(n_) = point;
  for (int j = 0; j < m_; ++j) xu_[n_ + j] = u[j];
  t_.system().map().eval(xu_.data(), k->data(), want_jac ? jac_.data() : nullptr);
}

void OcpEvaluator::Step(const double* x, const double* u, double* x_next, double* J_x,
                        double* J_u) {
  const bool want_jac = J_x != nullptr || J_u != nullptr;
  const int substeps = t_.options().substeps;
  const double tau = t_.step() / substeps;
  xs_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
  if (want_jac) {
    sx_.setIdentity();
    su_.setZero();
  }
  for (int s = 0; s < substeps; ++s) {
    // Classical RK4 with u held: k1 = f(x), k2 = f(x + tau/2 k1),
    // k3 = f(x + tau/2 k2), k4 = f(x + tau k3),
    // x+ = x + tau/6 (k1 + 2 k2 + 2 k3 + k4); the stage Jacobians follow by
    // the chain rule, dk2/dx = A2 (I + tau/2 dk1/dx),
    // dk2/du = A2 tau/2 dk1/du + B2, and so on (A, B = df/dx, df/du at the
    // stage point).
    Stage(xs_, u, &k1_, want_jac);
    if (want_jac) {
      d1x_ = jac_.leftCols(n_);
      d1u_ = jac_.rightCols(m_);
    }
    xt_ = xs_ + (0.5 * tau) * k1_;
    Stage(xt_, u, &k2_, want_jac);
    if (want_jac) {
      d2x_.noalias() = jac_.leftCols(n_) * d1x_;
      d2x_ *= 0.5 * tau;
      d2x_ += jac_.leftCols(n_);
      d2u_.noalias() = jac_.leftCols(n_) * d1u_;
      d2u_ *= 0.5 * tau;
      d2u_ += jac_.rightCols(m_);
    }
    xt_ = xs_ + (0.5 * tau) * k2_;
    Stage(xt_, u, &k3_, want_jac);
    if (want_jac) {
      d3x_.noalias() = jac_.leftCols(n_) * d2x_;
      d3x_ *= 0.5 * tau;
      d3x_ += jac_.leftCols(n_);
      d3u_.noalias() = jac_.leftCols(n_) * d2u_;
      d3u_ *= 0.5 * tau;
      d3u_ += jac_.rightCols(m_);
    }
    xt_ = xs_ + tau * k3_;
    Stage(xt_, u, &k4_, want_jac);
    if (want_jac) {
      d4x_.noalias() = jac_.leftCols(n_) * d3x_;
      d4x_ *= tau;
      d4x_ += jac_.leftCols(n_);
      d4u_.noalias() = jac_.leftCols(n_) * d3u_;
      d4u_ *= tau;
      d4u_ += jac_.rightCols(m_);
    }
    xs_ += (tau / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    if (want_jac) {
      dx_ = (tau / 6.0) * (d1x_ + 2.0 * d2x_ + 2.0 * d3x_ + d4x_);
      dx_.diagonal().array() += 1.0;
      du_ = (tau / 6.0) * (d1u_ + 2.0 * d2u_ + 2.0 * d3u_ + d4u_);
      if (substeps == 1) {
        sx_.swap(dx_);
        su_.swap(du_);
      } else {
        // S_{s+1} = Dx S_s (states), Su_{s+1} = Dx Su_s + Du (inputs).
        tx_.noalias() = dx_ * sx_;
        sx_.swap(tx_);
        tu_.noalias() = dx_ * su_;
        tu_ += du_;
        su_.swap(tu_);
      }
    }
  }
  Eigen::Map<Eigen::VectorXd>(x_next, n_) = xs_;
  if (J_x) Eigen::Map<Eigen::MatrixXd>(J_x, n_, n_) = sx_;
  if (J_u) Eigen::Map<Eigen::MatrixXd>(J_u, n_, m_) = su_;
}

void OcpEvaluator::Running(const double* x, const double* u, double* r, double* J_x, double* J_u) {
  if (p_ == 0) return;
  const bool want_jac = J_x != nullptr || J_u != nullptr;
  if (user_running_) {
    for (int j = 0; j < n_; ++j) xu_[j] = x[j];
    for (int j = 0; j < m_; ++j) xu_[n_ + j] = u[j];
    t_.options().running_residual.eval(xu_.data(), r, want_jac ? jac_r_.data() : nullptr);
    if (J_x) Eigen::Map<Eigen::MatrixXd>(J_x, p_, n_) = jac_r_.leftCols(n_);
    if (J_u) Eigen::Map<Eigen::MatrixXd>(J_u, p_, m_) = jac_r_.rightCols(m_);
    return;
  }
  // r = (sqrt(Q) (x - x_ref), sqrt(R) u), each part present only if its
  // weight is given.
  const int nq = static_cast<int>(sqrt_q_.size());
  for (int j = 0; j < nq; ++j) r[j] = sqrt_q_[j] * (x[j] - x_ref_[j]);
  for (int j = 0; j < static_cast<int>(sqrt_r_.size()); ++j) r[nq + j] = sqrt_r_[j] * u[j];
  if (J_x) {
    Eigen::Map<Eigen::MatrixXd> jx(J_x, p_, n_);
    jx.setZero();
    for (int j = 0; j < nq; ++j) jx(j, j) = sqrt_q_[j];
  }
  if (J_u) {
    Eigen::Map<Eigen::MatrixXd> ju(J_u, p_, m_);
    ju.setZero();
    for (int j = 0; j < static_cast<int>(sqrt_r_.size()); ++j) ju(nq + j, j) = sqrt_r_[j];
  }
}

void OcpEvaluator::TerminalResidual(const double* x, double* r, double* J) {
  const mpc::OcpOptions& o = t_.options();
  const double w = o.terminal_weight;
  if (pt_ == 0) return;
  if (o.terminal_cost.eval) {
    // rho_T = sqrt(2 w (V + offset)), d rho_T / dx = w grad V / rho_T.
    double v = 0.0;
    o.terminal_cost.eval(x, &v, J ? jt_.data() : nullptr);
    const double rt = std::sqrt(2.0 * w * (std::max(v, 0.0) + o.terminal_offset));
    r[0] = rt;
    if (J) {
      const double scale = rt > 0 ? w / rt : 0.0;
      for (int j = 0; j < n_; ++j) J[j] = scale * jt_(0, j);
    }
    return;
  }
  // rho_T = sqrt(2 w) r_V(x).
  const double s = std::sqrt(2.0 * w);
  o.terminal_residual.eval(x, r, J);
  for (int j = 0; j < pt_; ++j) r[j] *= s;
  if (J)
    for (int j = 0; j < pt_ * n_; ++j) J[j] *= s;
}

double OcpEvaluator::Terminal(const double* x, double* gradient) {
  const mpc::OcpOptions& o = t_.options();
  const double w = o.terminal_weight;
  if (pt_ == 0) {
    if (gradient)
      for (int j = 0; j < n_; ++j) gradient[j] = 0.0;
    return 0.0;
  }
  if (o.terminal_cost.eval) {
    double v = 0.0;
    o.terminal_cost.eval(x, &v, gradient ? jt_.data() : nullptr);
    if (gradient)
      for (int j = 0; j < n_; ++j) gradient[j] = w * jt_(0, j);
    return w * v;
  }
  o.terminal_residual.eval(x, vt_.data(), gradient ? jt_.data() : nullptr);
  if (gradient) Eigen::Map<Eigen::VectorXd>(gradient, n_) = 2.0 * w * jt_.transpose() * vt_;
  return w * vt_.squaredNorm();
}

double OcpEvaluator::StageCost(const double* x_i, const double* u_i, const double* x_next,
                               double* g_x_i, double* g_u_i, double* g_x_next) {
  if (p_ == 0) {
    for (double* g : {g_x_i, g_x_next})
      if (g) std::fill(g, g + n_, 0.0);
    if (g_u_i) std::fill(g_u_i, g_u_i + m_, 0.0);
    return 0.0;
  }
  const bool grad = g_x_i || g_u_i || g_x_next;
  Running(x_i, u_i, ra_.data(), grad ? rax_.data() : nullptr, grad ? rau_.data() : nullptr);
  Running(x_next, u_i, rb_.data(), grad ? rbx_.data() : nullptr, grad ? rbu_.data() : nullptr);
  const double h = t_.step();
  if (g_x_i) Eigen::Map<Eigen::VectorXd>(g_x_i, n_).noalias() = h * rax_.transpose() * ra_;
  if (g_u_i) {
    Eigen::Map<Eigen::VectorXd> gu(g_u_i, m_);
    gu.noalias() = h * rau_.transpose() * ra_;
    gu.noalias() += h * rbu_.transpose() * rb_;
  }
  if (g_x_next) Eigen::Map<Eigen::VectorXd>(g_x_next, n_).noalias() = h * rbx_.transpose() * rb_;
  return 0.5 * h * (ra_.squaredNorm() + rb_.squaredNorm());
}

double OcpEvaluator::Cost(const std::vector<Eigen::VectorXd>& states,
                          const std::vector<Eigen::VectorXd>& inputs) {
  double cost = 0.0;
  const auto k = static_cast<std::size_t>(t_.intervals());
  for (std::size_t i = 0; i < k; ++i)
    cost += StageCost(states[i].data(), inputs[i].data(), states[i + 1].data(), nullptr, nullptr,
                      nullptr);
  return cost + Terminal(states[k].data(), nullptr);
}

void OcpEvaluator::Defects(const std::vector<Eigen::VectorXd>& states,
                           const std::vector<Eigen::VectorXd>& inputs,
                           std::vector<Eigen::VectorXd>* defects) {
  const auto k = static_cast<std::size_t>(t_.intervals());
  defects->resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    Step(states[i].data(), inputs[i].data(), phi_.data(), nullptr, nullptr);
    (*defects)[i] = states[i + 1] - phi_;
  }
}

double OcpEvaluator::MaxDefect(const std::vector<Eigen::VectorXd>& states,
                               const std::vector<Eigen::VectorXd>& inputs) {
  const auto k = static_cast<std::size_t>(t_.intervals());
  double worst = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    Step(states[i].data(), inputs[i].data(), phi_.data(), nullptr, nullptr);
    const double v = (states[i + 1] - phi_).lpNorm<Eigen::Infinity>();
    if (!(v <= worst)) worst = v;  // NaN propagates
  }
  return worst;
}

}  // namespace spherecover::mpc::internal
