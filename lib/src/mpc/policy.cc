// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/policy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "mpc/plan_rk4_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/core/thread_pool.h"

namespace spherecover::mpc {
namespace {

// Index i with times[i] <= t < times[i+1] (clamped).
std::size_t Segment(const std::vector<double>& times, double t) {
  if (times.size() < 2 || t <= times.front()) return 0;
  if (t >= times.back()) return times.size() - 2;
  auto it = std::upper_bound(times.begin(), times.end(), t);
  return static_cast<std::size_t>(it - times.begin()) - 1;
}

}  // namespace

namespace internal {

std::vector<double> PlanBreakpoints(const NominalPlan& plan, double from, double to, double merge) {
  std::vector<double> grid{from};
  for (double knot : plan.times)
    if (knot > grid.back() + merge && knot < to - merge) grid.push_back(knot);
  grid.push_back(to);
  return grid;
}

bool AdvanceRk4(const NominalPolicy& policy, const NominalPlan& plan,
                const std::vector<double>& grid, double longest, int split, Eigen::VectorXd* x,
                double* scale, int* steps) {
  const System& sys = policy.system();
  for (std::size_t j = 0; j + 1 < grid.size(); ++j) {
    const double a = grid[j], b = grid[j + 1];
    // An open-loop input switches at b: stages must see the piece's own
    // input, so their times stay below b (as Simulate's pieces do).
    const double below_b = std::nextafter(b, -std::numeric_limits<double>::infinity());
    const auto field = [&](double s, const Eigen::VectorXd& y) {
      return sys.Evaluate(y, sys.ClampInput(policy.Control(plan, std::min(s, below_b), y)));
    };
    // 1e-9: a piece of exactly `longest` is one step, not two after rounding.
    const int m = split * std::max(1, static_cast<int>(std::ceil((b - a) / longest - 1e-9)));
    for (int k = 0; k < m; ++k) {
      // Step ends from the piece's ends, not by accumulation, so the last
      // step ends at b exactly.
      const double s0 = a + (b - a) * k / m;
      const double s1 = k + 1 == m ? b : a + (b - a) * (k + 1) / m;
      const double h = s1 - s0;
      const Eigen::VectorXd k1 = field(s0, *x);
      const Eigen::VectorXd k2 = field(s0 + 0.5 * h, *x + 0.5 * h * k1);
      const Eigen::VectorXd k3 = field(s0 + 0.5 * h, *x + 0.5 * h * k2);
      const Eigen::VectorXd k4 = field(s1, *x + h * k3);
      if (scale != nullptr) *scale = std::max(*scale, x->norm() + h * k1.norm());
      if (steps != nullptr) ++*steps;
      *x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      if (!x->allFinite()) return false;
    }
  }
  return true;
}

}  // namespace internal

PlanState IntegratePlan(const NominalPolicy& policy, const NominalPlan& plan, double t) {
  const int n = policy.system().state_dim();
  std::ostringstream os;
  if (plan.start.size() != n || !plan.start.allFinite()) {
    os << "IntegratePlan: plan.start has size " << plan.start.size() << " (expected " << n
       << ") or is not finite";
    throw InvalidArgumentError(os.str());
  }
  if (!std::isfinite(t) || t < 0 || t > plan.horizon * (1.0 + 1e-12)) {
    os << "IntegratePlan: t = " << t
       << " (must be finite and in [0, plan.horizon = " << plan.horizon << "])";
    throw InvalidArgumentError(os.str());
  }
  PlanState out;
  out.time = t;
  out.state = plan.start;
  if (t == 0.0) return out;
  // Breakpoints: 0, the knots inside (0, t), t; steps of at most t / 4 and
  // their halves.
  const std::vector<double> grid =
      internal::PlanBreakpoints(plan, 0.0, t, internal::kMergeRelative * t);
  const double longest = t / internal::kMinIntegrationSteps;
  Eigen::VectorXd coarse = plan.start;
  double scale = 0.0;
  const bool coarse_finite =
      internal::AdvanceRk4(policy, plan, grid, longest, 1, &coarse, nullptr, nullptr);
  const bool fine_finite =
      internal::AdvanceRk4(policy, plan, grid, longest, 2, &out.state, &scale, &out.steps);
  if (!coarse_finite || !fine_finite) {
    out.error_bound = std::numeric_limits<double>::infinity();
    return out;
  }
  // If halving the step at least halves the error (|e_{h/2}| <= |e_h| / 2),
  // then |e_h| <= |x_h - x_{h/2}| + |e_{h/2}| gives |e_h| <= 2 |x_h -
  // x_{h/2}| and so |e_{h/2}| <= |x_h - x_{h/2}|. For RK4 the ratio is 16 on
  // a resolved smooth field, so this is the Richardson estimate
  // |x_h - x_{h/2}| / 15 with a safety factor of 15 (docs/theory.md, 5a).
  scale = std::max(scale, out.state.norm());
  out.error_bound = (coarse - out.state).norm() + internal::kRoundingUlpsPerStep *
                                                      std::numeric_limits<double>::epsilon() *
                                                      out.steps * scale;
  return out;
}

std::vector<NominalPlan> NominalPolicy::PlanMany(const Eigen::VectorXd& hub,
                                                 const Eigen::MatrixXd& starts, double horizon,
                                                 const NominalPlan* warm, ThreadPool& pool) const {
  const int n = system().state_dim();
  if (hub.size() != n || starts.rows() != n) {
    std::ostringstream os;
    os << name() << ": PlanMany: hub has size " << hub.size() << " and starts " << starts.rows()
       << " rows (expected the state dimension " << n << ")";
    throw InvalidArgumentError(os.str());
  }
  std::vector<NominalPlan> plans(static_cast<std::size_t>(starts.cols()));
  pool.ParallelFor(starts.cols(), [&](std::int64_t j) {
    plans[static_cast<std::size_t>(j)] =
        Plan(starts.col(static_cast<Eigen::Index>(j)), horizon, warm);
  });
  return plans;
}

Eigen::VectorXd NominalPlan::StateAt(double t) const {
  if (states.empty()) throw InvalidArgumentError("NominalPlan::StateAt: the plan has no states");
  if (states.size() == 1) return states.front();
  const std::size_t i = Segment(times, t);
  const double t0 = times[i], t1 = times[i + 1];
  const double s = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
  return (1.0 - s) * states[i] + s * states[i + 1];
}

Eigen::VectorXd NominalPlan::InputAt(double t) const {
  if (inputs.empty()) throw InvalidArgumentError("NominalPlan::InputAt: the plan has no inputs");
  return inputs[std::min(Segment(times, t), inputs.size() - 1)];
}

FeedbackPolicy::FeedbackPolicy(System system, DifferentiableMap law, double step, std::string name)
    : system_(std::move(system)), law_(std::move(law)), step_(step), name_(std::move(name)) {
  std::ostringstream os;
  if (!law_.eval || law_.in_dim != system_.state_dim() || law_.out_dim != system_.input_dim()) {
    os << "FeedbackPolicy: law maps R^" << law_.in_dim << " -> R^" << law_.out_dim
       << ", expected R^" << system_.state_dim() << " -> R^" << system_.input_dim();
    throw InvalidArgumentError(os.str());
  }
  if (!std::isfinite(step_) || step_ <= 0) {
    os << "FeedbackPolicy: step = " << step_ << " (must be finite and > 0)";
    throw InvalidArgumentError(os.str());
  }
}

Eigen::VectorXd FeedbackPolicy::Control(const NominalPlan& /*plan*/, double /*t*/,
                                        const Eigen::VectorXd& x) const {
  return system_.ClampInput(law_.Value(x));
}

DifferentiableMap FeedbackPolicy::ClosedLoop() const {
  const int n = system_.state_dim();
  const int m = system_.input_dim();
  DifferentiableMap map;
  map.in_dim = n;
  map.out_dim = n;
  // Captures copies, so the map outlives the policy.
  map.eval = [system = system_, law = law_, n, m](const double* x, double* out, double* jac) {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::VectorXd u(m);
    Eigen::MatrixXd K(m, n);
    law.eval(x, u.data(), jac ? K.data() : nullptr);
    // Clamping makes the closed loop piecewise smooth: where a bound is
    // active the input no longer depends on x, so that row of dk/dx is 0.
    const Eigen::VectorXd uc = system.ClampInput(u);
    if (jac == nullptr) {
      Eigen::Map<Eigen::VectorXd>(out, n) = system.Evaluate(xv, uc);
      return;
    }
    for (int i = 0; i < m; ++i)
      if (uc[i] != u[i]) K.row(i).setZero();
    Eigen::MatrixXd A, B;
    Eigen::Map<Eigen::VectorXd>(out, n) = system.Linearize(xv, uc, &A, &B);
    Eigen::Map<Eigen::MatrixXd>(jac, n, n) = A + B * K;
  };
  return map;
}

NominalPlan FeedbackPolicy::Plan(const Eigen::VectorXd& x0, double horizon,
                                 const NominalPlan* /*warm*/) const {
  const auto start = std::chrono::steady_clock::now();
  std::ostringstream os;
  if (x0.size() != system_.state_dim() || !x0.allFinite()) {
    os << "FeedbackPolicy::Plan: x0 has size " << x0.size() << " (expected " << system_.state_dim()
       << ") or is not finite";
    throw InvalidArgumentError(os.str());
  }
  if (!std::isfinite(horizon) || horizon <= 0) {
    os << "FeedbackPolicy::Plan: horizon = " << horizon << " (must be finite and > 0)";
    throw InvalidArgumentError(os.str());
  }
  NominalPlan plan;
  plan.start = x0;
  plan.horizon = horizon;
  plan.termination = "feedback law (RK4)";
  const int steps = std::max(1, static_cast<int>(std::ceil(horizon / step_ - 1e-9)));
  const double h = horizon / steps;
  auto field = [this](const Eigen::VectorXd& x) {
    return system_.Evaluate(x, Control(NominalPlan{}, 0.0, x));
  };
  Eigen::VectorXd x = x0;
  plan.times.reserve(static_cast<std::size_t>(steps) + 1);
  plan.states.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    plan.times.push_back(k * h);
    plan.states.push_back(x);
    plan.inputs.push_back(Control(plan, k * h, x));
    if (k == steps) break;
    const Eigen::VectorXd k1 = field(x);
    const Eigen::VectorXd k2 = field(x + 0.5 * h * k1);
    const Eigen::VectorXd k3 = field(x + 0.5 * h * k2);
    const Eigen::VectorXd k4 = field(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (!x.allFinite()) {
      plan.converged = false;
      plan.termination = "feedback law: the nominal trajectory left the domain (non-finite state)";
      break;
    }
  }
  plan.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace spherecover::mpc
