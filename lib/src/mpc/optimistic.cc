// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/optimistic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const char* ToString(OptimisticSet set) {
  switch (set) {
    case OptimisticSet::kInscribedBox:
      return "inscribed box";
    case OptimisticSet::kCircumscribedBox:
      return "circumscribed box";
    case OptimisticSet::kSmoothBall:
      return "smooth ball";
  }
  return "unknown";
}

Eigen::VectorXd OptimisticUncertainty(const Eigen::VectorXd& w, double mu, OptimisticSet set) {
  if (set != OptimisticSet::kSmoothBall) return w;
  return mu * w / std::sqrt(1.0 + w.squaredNorm());
}

System OptimisticSystem(const System& system, OptimisticSet set) {
  const int n = system.state_dim();
  const int m = system.input_dim();
  const double mu = system.mu();
  if (set != OptimisticSet::kSmoothBall && !(mu > 0.0)) {
    std::ostringstream os;
    os << "OptimisticSystem: system.mu() = " << mu << " (a box set needs mu > 0)";
    throw InvalidArgumentError(os.str());
  }
  DifferentiableMap f = system.map();
  DifferentiableMap aug;
  aug.in_dim = n + m + n;
  aug.out_dim = n;
  aug.eval = [f, n, m, mu, set](const double* in, double* out, double* jac) {
    std::vector<double> jf(jac ? static_cast<std::size_t>(n) * static_cast<std::size_t>(n + m) : 0);
    f.eval(in, out, jac ? jf.data() : nullptr);
    const Eigen::Map<const Eigen::VectorXd> w(in + n + m, n);
    Eigen::Map<Eigen::VectorXd> xdot(out, n);
    if (set == OptimisticSet::kSmoothBall) {
      const double s = std::sqrt(1.0 + w.squaredNorm());
      xdot += mu * w / s;
      if (jac) {
        Eigen::Map<Eigen::MatrixXd> J(jac, n, 2 * n + m);
        J.leftCols(n + m) = Eigen::Map<const Eigen::MatrixXd>(jf.data(), n, n + m);
        J.rightCols(n) =
            mu * (Eigen::MatrixXd::Identity(n, n) / s - w * w.transpose() / (s * s * s));
      }
    } else {
      xdot += w;
      if (jac) {
        Eigen::Map<Eigen::MatrixXd> J(jac, n, 2 * n + m);
        J.leftCols(n + m) = Eigen::Map<const Eigen::MatrixXd>(jf.data(), n, n + m);
        J.rightCols(n).setIdentity();
      }
    }
  };
  InputBounds bounds;
  const double b = set == OptimisticSet::kInscribedBox ? mu / std::sqrt(static_cast<double>(n))
                   : set == OptimisticSet::kCircumscribedBox ? mu
                                                             : kInf;
  const bool any = system.bounds().bounded() || std::isfinite(b);
  if (any) {
    bounds.lower.resize(m + n);
    bounds.upper.resize(m + n);
    if (system.bounds().bounded()) {
      bounds.lower.head(m) = system.bounds().lower;
      bounds.upper.head(m) = system.bounds().upper;
    } else {
      bounds.lower.head(m).setConstant(-kInf);
      bounds.upper.head(m).setConstant(kInf);
    }
    bounds.lower.tail(n).setConstant(-b);
    bounds.upper.tail(n).setConstant(b);
  }
  return System(system.name() + " + g (" + ToString(set) + ")", n, m + n, aug, 0.0, bounds);
}

OcpOptions OptimisticOcpOptions(const System& system, const OcpOptions& options) {
  std::string why;
  if (!options.IsValid(system, &why))
    throw InvalidArgumentError("OptimisticOcpOptions: options: " + why);
  const int n = system.state_dim();
  const int m = system.input_dim();
  OcpOptions o = options;
  if (o.input_weight.size() > 0) {
    o.input_weight.conservativeResize(m + n);
    o.input_weight.tail(n).setZero();
  }
  if (o.initial_input.size() > 0) {
    o.initial_input.conservativeResize(m + n);
    o.initial_input.tail(n).setZero();
  }
  if (options.running_residual.eval) {
    const DifferentiableMap r = options.running_residual;
    const int p = r.out_dim;
    DifferentiableMap ar;
    ar.in_dim = n + m + n;
    ar.out_dim = p;
    ar.eval = [r, n, m, p](const double* in, double* out, double* jac) {
      r.eval(in, out, jac);  // reads the first n + m entries; writes p x (n + m)
      if (jac)
        std::fill(jac + static_cast<std::size_t>(p) * static_cast<std::size_t>(n + m),
                  jac + static_cast<std::size_t>(p) * static_cast<std::size_t>(2 * n + m), 0.0);
    };
    o.running_residual = ar;
  }
  // The optimistic solve is warm-started from the nominal plan at the same
  // start, so there is nothing to shift.
  o.warm_shift = 0.0;
  return o;
}

std::string OptimisticComparison::BriefReport() const {
  std::ostringstream os;
  os.precision(5);
  os << "J~* = " << optimistic_cost << " (" << ToString(set) << ", max |g| " << max_uncertainty
     << ") <= J* = " << nominal_cost << ": " << (optimistic_cost <= nominal_cost ? "yes" : "NO")
     << "; true loop paid " << true_cost;
  if (has_world)
    os << "; optimistic trajectory "
       << (optimistic_feasibility.feasible ? "feasible" : "INFEASIBLE") << ", margin "
       << optimistic_feasibility.margin;
  return os.str();
}

OptimisticComparison CompareOptimisticCost(const System& system, const OcpOptions& options,
                                           const Eigen::VectorXd& x0, double horizon,
                                           const Perturbation& g, OptimisticSet set,
                                           const SphereWorld* world,
                                           const NominalPlan* nominal_warm) {
  if (world != nullptr && world->dim() != system.state_dim()) {
    std::ostringstream os;
    os << "CompareOptimisticCost: world dimension " << world->dim() << " != state dimension "
       << system.state_dim();
    throw InvalidArgumentError(os.str());
  }
  const int n = system.state_dim();
  const int m = system.input_dim();
  OptimisticComparison out;
  out.set = set;

  const OcpPolicy nominal(system, options, "nominal");
  out.nominal_plan = nominal.Solve(x0, horizon, nominal_warm, &out.nominal_summary);
  out.nominal_cost = out.nominal_summary.cost;

  const System aug = OptimisticSystem(system, set);
  const OcpPolicy optimistic(aug, OptimisticOcpOptions(system, options), "optimistic");
  NominalPlan warm = out.nominal_plan;
  for (Eigen::VectorXd& u : warm.inputs) {
    Eigen::VectorXd uw = Eigen::VectorXd::Zero(m + n);
    uw.head(m) = u;
    u = uw;
  }
  out.optimistic_plan = optimistic.Solve(x0, horizon, &warm, &out.optimistic_summary);
  out.optimistic_cost = out.optimistic_summary.cost;
  const double mu = system.mu();
  for (const Eigen::VectorXd& uw : out.optimistic_plan.inputs) {
    out.uncertainty.push_back(OptimisticUncertainty(uw.tail(n), mu, set));
    out.max_uncertainty = std::max(out.max_uncertainty, out.uncertainty.back().norm());
  }

  // The true plant under the nominal open-loop input, stopped at the knots.
  const NominalPlan& plan = out.nominal_plan;
  SimulationOptions so;
  so.output_times = plan.times;
  out.true_run = Simulate(
      system, [&plan](double t, const Eigen::VectorXd&) { return plan.InputAt(t); }, g, x0, 0.0,
      plan.times.back(), so);
  bool complete = true;
  for (int idx : out.true_run.output_indices) {
    if (idx < 0) {
      complete = false;
      break;
    }
    out.true_states.push_back(out.true_run.states[static_cast<std::size_t>(idx)]);
  }
  if (complete) {
    const OcpTranscription transcription(system, options, horizon);
    out.true_cost = transcription.Cost(out.true_states, plan.inputs);
  }
  if (world != nullptr) {
    out.has_world = true;
    out.nominal_feasibility = CheckTrajectoryFeasibility(out.nominal_plan, *world);
    out.optimistic_feasibility = CheckTrajectoryFeasibility(out.optimistic_plan, *world);
    out.true_feasibility = CheckTrajectoryFeasibility(out.true_run, *world);
  }
  return out;
}

std::string DecreaseCheck::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "V decreasing along " << points << " points: " << (decreasing ? "yes" : "NO")
     << ", largest step " << max_increase << " at t = " << max_increase_time << " s, max V - V(x0) "
     << max_above_start << ", V from " << start_value << " to " << end_value;
  return os.str();
}

DecreaseCheck CheckDecreaseAlong(const NominalPlan& plan, const DifferentiableMap& V,
                                 int points_per_interval, double tolerance) {
  const auto fail = [](const std::string& what) {
    throw InvalidArgumentError("CheckDecreaseAlong: " + what);
  };
  if (plan.states.empty()) fail("the plan has no states");
  const int n = static_cast<int>(plan.states.front().size());
  if (!V.eval || V.in_dim != n || V.out_dim != 1) {
    std::ostringstream os;
    os << "V maps R^" << V.in_dim << " -> R^" << V.out_dim << " (need R^" << n
       << " -> R for the plan's states)";
    fail(os.str());
  }
  if (plan.times.size() != plan.states.size()) {
    std::ostringstream os;
    os << "the plan has " << plan.times.size() << " times for " << plan.states.size() << " states";
    fail(os.str());
  }
  for (std::size_t i = 0; i < plan.states.size(); ++i) {
    if (plan.states[i].size() != n) {
      std::ostringstream os;
      os << "plan.states[" << i << "] has size " << plan.states[i].size() << " (the first has " << n
         << ")";
      fail(os.str());
    }
  }
  if (points_per_interval < 1)
    fail("points_per_interval = " + std::to_string(points_per_interval) + " (must be >= 1)");
  if (std::isnan(tolerance)) fail("tolerance is NaN");
  DecreaseCheck out;
  const auto value = [&V](const Eigen::VectorXd& x) {
    double v = 0.0;
    V.eval(x.data(), &v, nullptr);
    return v;
  };
  double previous = value(plan.states.front());
  out.start_value = previous;
  out.points = 1;
  bool all_finite = std::isfinite(previous);
  double largest = previous;
  for (std::size_t i = 1; i < plan.states.size(); ++i) {
    for (int k = 1; k <= points_per_interval; ++k) {
      const double a = static_cast<double>(k) / points_per_interval;
      const Eigen::VectorXd x = plan.states[i - 1] + a * (plan.states[i] - plan.states[i - 1]);
      const double v = value(x);
      ++out.points;
      const double step = std::isfinite(v) && std::isfinite(previous) ? v - previous : kInf;
      if (!std::isfinite(v)) all_finite = false;
      if (step > out.max_increase) {
        out.max_increase = step;
        out.max_increase_time = plan.times[i - 1] + a * (plan.times[i] - plan.times[i - 1]);
      }
      largest = std::isfinite(v) ? std::max(largest, v) : kInf;
      previous = v;
    }
  }
  out.end_value = previous;
  out.max_above_start = std::isfinite(out.start_value) ? largest - out.start_value : kInf;
  out.decreasing = all_finite && out.max_increase <= tolerance;
  return out;
}

}  // namespace spherecover::mpc
