// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/tube.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "mpc/check_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using internal::CheckFiniteNonNegative;
using internal::Fail;

void CheckPositive(const char* function, const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << name << " = " << value << " (must be finite and > 0)";
    Fail(function, os.str());
  }
}

void CheckFinite(const char* function, const char* name, double value, const char* what) {
  if (!std::isfinite(value)) {
    std::ostringstream os;
    os.precision(17);
    os << name << " = " << value << " (" << what << "; must be finite)";
    Fail(function, os.str());
  }
}

// The radius functions take a rate (L or the one-sided l, any sign).
void CheckRadiusArguments(const char* function, const char* eps_name, double eps, double mu,
                          double rate) {
  CheckFiniteNonNegative(function, eps_name, eps);
  CheckFiniteNonNegative(function, "mu", mu);
  CheckFinite(function, "L", rate, "the rate: L or a one-sided l");
}

// The feasibility check and the searches take the true Lipschitz constant
// (the between-knot bound needs it) and the rate separately in the options.
void CheckTubeArguments(const char* function, double eps, double mu, double L) {
  CheckFiniteNonNegative(function, "eps", eps);
  CheckFiniteNonNegative(function, "mu", mu);
  CheckFiniteNonNegative(function, "L", L);
}

// R(t) without validation, for a rate l of either sign. (e^{lt} - 1)/l =
// t expm1(lt)/(lt); for tiny |l t| (including subnormal l, where l t
// underflows) the series t (1 + lt/2 + (lt)^2/6 + (lt)^3/24) is exact to
// rounding (the next term is below 1e-22 relative for |lt| < 1e-5, and the
// terms are too small for cancellation when lt < 0). Elsewhere expm1 has no
// cancellation either: for lt <= -1e-5 it returns e^{lt} - 1 in (-1, 0) to
// full relative precision. A zero eps or mu contributes exactly 0, so an
// overflowing e^{lt} gives +inf rather than 0 * inf = NaN.
double Radius(double eps, double mu, double l, double t) {
  const double lt = l * t;
  double growth;  // (e^{lt} - 1) / l
  if (std::abs(lt) < 1e-5) {
    growth = t * (1.0 + lt * (0.5 + lt * (1.0 / 6.0 + lt / 24.0)));
  } else {
    growth = std::expm1(lt) / l;
  }
  const double start = eps == 0.0 ? 0.0 : eps * std::exp(lt);
  const double forced = mu == 0.0 ? 0.0 : mu * growth;
  return start + forced;
}

// The rate of R in a feasibility check: the option if set, else L.
// The smallest eigenvalue of the symmetric part of P.
double MinEigenvalue(const Eigen::MatrixXd& P) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (P + P.transpose()),
                                                           Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

double RateOf(const TubeFeasibilityOptions& options, double L) {
  return options.tube_rate.has_value() ? *options.tube_rate : L;
}

std::string BoundaryName(int nearest) {
  if (nearest == WorldClearance::kWorkspaceBoundary) return "workspace boundary";
  return "obstacle " + std::to_string(nearest);
}

void ValidateOrThrow(const char* function, bool valid, const std::string& why) {
  if (!valid) Fail(function, "options: " + why);
}

// The feasible end of [lower, upper] by bisection. `check` must be monotone:
// feasible at v implies feasible below v.
template <typename Check>
TubeSearchResult Bisect(const Check& check, double lower, double upper,
                        const TubeSearchOptions& options) {
  TubeSearchResult result;
  const TubeFeasibility at_upper = check(upper);
  if (at_upper.feasible) {
    result.found = true;
    result.value = upper;
    result.margin = at_upper.margin;
    result.at_value = at_upper;
    return result;
  }
  const TubeFeasibility at_lower = check(lower);
  if (!at_lower.feasible) {
    result.found = false;
    result.value = 0.0;
    result.margin = at_lower.margin;
    result.at_value = at_lower;
    return result;
  }
  result.found = true;
  result.at_value = at_lower;
  double lo = lower, hi = upper;
  const double width = options.tolerance * upper;
  while (hi - lo > width && result.iterations < options.max_iterations) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;  // the bracket is one ulp wide
    ++result.iterations;
    const TubeFeasibility f = check(mid);
    if (f.feasible) {
      lo = mid;
      result.at_value = f;
    } else {
      hi = mid;
    }
  }
  result.value = lo;
  result.margin = result.at_value.margin;
  return result;
}

}  // namespace

double TubeRadius(double eps, double mu, double L, double t) {
  CheckRadiusArguments("TubeRadius", "eps", eps, mu, L);
  CheckFiniteNonNegative("TubeRadius", "t", t);
  return Radius(eps, mu, L, t);
}

double SteadyStateBound(double eps, double mu, double L, double delta) {
  CheckRadiusArguments("SteadyStateBound", "eps", eps, mu, L);
  CheckPositive("SteadyStateBound", "delta", delta);
  return Radius(eps, mu, L, delta);
}

double UncoveredRadius(double eps0, double mu, double L, double delta, int k) {
  CheckRadiusArguments("UncoveredRadius", "eps0", eps0, mu, L);
  CheckPositive("UncoveredRadius", "delta", delta);
  if (k < 0) Fail("UncoveredRadius", "k = " + std::to_string(k) + " (must be >= 0)");
  return Radius(eps0, mu, L, static_cast<double>(k) * delta);
}

bool TubeFeasibilityOptions::IsValid(std::string* why) const {
  if (std::isnan(speed_bound) || speed_bound < 0.0) {
    if (why != nullptr) {
      std::ostringstream os;
      os << "speed_bound = " << speed_bound << " (must be >= 0 or +inf)";
      *why = os.str();
    }
    return false;
  }
  if (tube_rate.has_value() && !std::isfinite(*tube_rate)) {
    if (why != nullptr) {
      std::ostringstream os;
      os << "tube_rate = " << *tube_rate << " (must be finite when set)";
      *why = os.str();
    }
    return false;
  }
  if (metric.size() > 0) {
    std::ostringstream os;
    if (metric.rows() != metric.cols() || !metric.allFinite()) {
      os << "metric is " << metric.rows() << " x " << metric.cols()
         << " (must be square and finite)";
    } else if (!(metric - metric.transpose())
                    .isZero(1e-12 * std::max(1.0, metric.cwiseAbs().maxCoeff()))) {
      os << "metric is not symmetric";
    } else if (!(MinEigenvalue(metric) > 0.0)) {
      os << "metric is not positive definite (smallest eigenvalue " << MinEigenvalue(metric) << ")";
    } else if (!tube_rate.has_value()) {
      os << "metric is set but tube_rate is not (the rate of a tube in |.|_P must be given: the "
            "Euclidean L is not one)";
    }
    if (!os.str().empty()) {
      if (why != nullptr) *why = os.str();
      return false;
    }
  }
  return true;
}

bool TubeSearchOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!std::isfinite(tolerance) || tolerance <= 0.0 || tolerance >= 1.0) {
    os << "tolerance = " << tolerance << " (must be in (0, 1))";
  } else if (max_iterations < 1) {
    os << "max_iterations = " << max_iterations << " (must be >= 1)";
  } else {
    std::string inner;
    if (feasibility.IsValid(&inner)) return true;
    os << "feasibility." << inner;
  }
  if (why != nullptr) *why = os.str();
  return false;
}

std::string TubeFeasibility::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << (feasible ? "tube feasible" : "tube infeasible") << ": margin " << margin
     << " at t = " << time << " (" << BoundaryName(nearest) << "), max R = " << max_radius
     << ", between-knot deviation <= " << deviation_bound;
  return os.str();
}

std::string TubeSearchResult::BriefReport(const std::string& what) const {
  std::ostringstream os;
  os.precision(6);
  if (found) {
    os << "largest feasible " << what << " = " << value << " (margin " << margin << ", "
       << iterations << " bisection steps)";
  } else {
    os << "no feasible " << what << ": margin " << margin << " at the smallest candidate ("
       << BoundaryName(at_value.nearest) << ")";
  }
  return os.str();
}

TubeFeasibility CheckTubeFeasibility(const NominalPlan& plan, double delta, double eps, double mu,
                                     double L, const SphereWorld& world,
                                     const TubeFeasibilityOptions& options) {
  const char* kFn = "CheckTubeFeasibility";
  CheckTubeArguments(kFn, eps, mu, L);
  CheckPositive(kFn, "delta", delta);
  std::string why;
  ValidateOrThrow(kFn, options.IsValid(&why), why);
  std::ostringstream os;
  os.precision(17);
  const std::size_t knots = plan.times.size();
  if (knots < 2 || plan.states.size() != knots) {
    os << "plan has " << knots << " times and " << plan.states.size()
       << " states (needs equally many, at least 2)";
    Fail(kFn, os.str());
  }
  if (!(std::abs(plan.times[0]) <= 1e-12)) {
    os << "plan.times[0] = " << plan.times[0] << " (must be 0)";
    Fail(kFn, os.str());
  }
  for (std::size_t i = 0; i < knots; ++i) {
    if (i > 0 && !(plan.times[i] > plan.times[i - 1])) {
      os << "plan.times[" << i << "] = " << plan.times[i] << " is not greater than plan.times["
         << i - 1 << "] = " << plan.times[i - 1];
      Fail(kFn, os.str());
    }
    if (plan.states[i].size() != world.dim() || !plan.states[i].allFinite()) {
      os << "plan.states[" << i << "] has size " << plan.states[i].size()
         << " (expected the world's dimension " << world.dim() << ") or is not finite";
      Fail(kFn, os.str());
    }
  }
  if (plan.times.back() < delta * (1.0 - 1e-9)) {
    os << "delta = " << delta << " exceeds the plan's last knot time " << plan.times.back();
    Fail(kFn, os.str());
  }

  // With a metric, the P-ball of radius R lies in the Euclidean ball of
  // radius R / sqrt(lambda_min(P)); R is linear in (eps, mu), so scaling
  // both by that factor scales every radius.
  double to_euclidean = 1.0;
  if (options.metric.size() > 0) {
    if (options.metric.rows() != world.dim()) {
      os << "options.metric is " << options.metric.rows() << " x " << options.metric.cols()
         << " (expected the world's dimension " << world.dim() << ")";
      Fail(kFn, os.str());
    }
    to_euclidean = 1.0 / std::sqrt(MinEigenvalue(options.metric));
  }
  eps *= to_euclidean;
  mu *= to_euclidean;
  const Eigen::VectorXd& c0 = world.workspace_center();
  const double r0 = world.workspace_radius();
  const double rate = RateOf(options, L);
  TubeFeasibility result;
  result.margin = kInf;
  result.max_radius = std::max(eps, Radius(eps, mu, rate, delta));
  for (std::size_t i = 0; i + 1 < knots; ++i) {
    const double ta = plan.times[i], tb = plan.times[i + 1];
    if (i > 0 && ta >= delta) break;
    const double h = tb - ta;
    const Eigen::VectorXd& xa = plan.states[i];
    const Eigen::VectorXd& xb = plan.states[i + 1];
    const Eigen::VectorXd chord = xb - xa;
    const double c = chord.norm();
    const double mean_speed = c / h;
    if (options.speed_bound < mean_speed * (1.0 - 1e-12)) {
      os << "options.speed_bound = " << options.speed_bound << " is below the mean speed "
         << mean_speed << " of knot interval " << i << " (the plan moves faster)";
      Fail(kFn, os.str());
    }
    // Speed bound V on the interval: from L (V <= |a| / (1 - L h / 2)) or
    // the caller's, whichever is smaller.
    double speed = options.speed_bound;
    if (L * h < 2.0) speed = std::min(speed, mean_speed / (1.0 - 0.5 * L * h));
    if (!std::isfinite(speed)) {
      os << "knot interval " << i << " has L h = " << L * h
         << " >= 2, so the motion between knots cannot be bounded from L; give "
            "options.speed_bound or a plan with finer knots";
      Fail(kFn, os.str());
    }
    const double vh = speed * h;
    const double deviation =
        std::min(0.25 * L * speed * h * h, 0.5 * std::sqrt(std::max(0.0, vh * vh - c * c)));
    // R is monotone in t, so its largest value on the interval is at an end.
    const double radius = std::max(Radius(eps, mu, rate, std::max(ta, 0.0)),
                                   Radius(eps, mu, rate, std::min(tb, delta)));

    // Clearance of the chord segment: the workspace at the farther end,
    // each obstacle at its closest chord point.
    const double da = (xa - c0).norm(), db = (xb - c0).norm();
    double clearance = r0 - std::max(da, db);
    double s_best = da >= db ? 0.0 : 1.0;
    int nearest = WorldClearance::kWorkspaceBoundary;
    const auto& obstacles = world.obstacles();
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      const Eigen::VectorXd to_center = obstacles[j].center - xa;
      const double s = c > 0.0 ? std::clamp(to_center.dot(chord) / (c * c), 0.0, 1.0) : 0.0;
      const double d = (to_center - s * chord).norm() - obstacles[j].radius;
      if (d < clearance) {
        clearance = d;
        s_best = s;
        nearest = static_cast<int>(j);
      }
    }
    const double margin = clearance - deviation - radius;
    result.deviation_bound = std::max(result.deviation_bound, deviation);
    if (margin < result.margin) {
      result.margin = margin;
      result.time = std::min(ta + s_best * h, delta);
      result.nearest = nearest;
      result.interval = static_cast<int>(i);
    }
  }
  result.feasible = result.margin > 0.0;
  return result;
}

TubeSearchResult LargestFeasibleDelta(const NominalPlan& plan, double eps, double mu, double L,
                                      const SphereWorld& world, const TubeSearchOptions& options) {
  const char* kFn = "LargestFeasibleDelta";
  CheckTubeArguments(kFn, eps, mu, L);
  std::string why;
  ValidateOrThrow(kFn, options.IsValid(&why), why);
  if (plan.times.size() < 2) Fail(kFn, "plan has fewer than 2 knots");
  const double upper = plan.times.back();
  CheckPositive(kFn, "plan's last knot time", upper);
  auto check = [&](double delta) {
    return CheckTubeFeasibility(plan, delta, eps, mu, L, world, options.feasibility);
  };
  return Bisect(check, options.tolerance * upper, upper, options);
}

TubeSearchResult LargestFeasibleDelta(const NominalPolicy& policy, const Eigen::VectorXd& x0,
                                      double delta_max, double eps, double mu, double L,
                                      const SphereWorld& world, const TubeSearchOptions& options) {
  const char* kFn = "LargestFeasibleDelta";
  CheckTubeArguments(kFn, eps, mu, L);
  CheckPositive(kFn, "delta_max", delta_max);
  std::string why;
  ValidateOrThrow(kFn, options.IsValid(&why), why);
  const NominalPlan plan = policy.Plan(x0, delta_max, nullptr);
  auto check = [&](double delta) {
    return CheckTubeFeasibility(plan, delta, eps, mu, L, world, options.feasibility);
  };
  return Bisect(check, options.tolerance * delta_max, delta_max, options);
}

TubeSearchResult LargestFeasibleDelta(const std::function<NominalPlan(double delta)>& plan_for,
                                      double delta_max, double eps, double mu, double L,
                                      const SphereWorld& world, const TubeSearchOptions& options) {
  const char* kFn = "LargestFeasibleDelta";
  CheckTubeArguments(kFn, eps, mu, L);
  CheckPositive(kFn, "delta_max", delta_max);
  std::string why;
  ValidateOrThrow(kFn, options.IsValid(&why), why);
  if (!plan_for) Fail(kFn, "plan_for is empty");
  auto check = [&](double delta) {
    return CheckTubeFeasibility(plan_for(delta), delta, eps, mu, L, world, options.feasibility);
  };
  return Bisect(check, options.tolerance * delta_max, delta_max, options);
}

TubeSearchResult LargestFeasibleEps(const NominalPlan& plan, double delta, double mu, double L,
                                    const SphereWorld& world, const TubeSearchOptions& options) {
  const char* kFn = "LargestFeasibleEps";
  CheckFiniteNonNegative(kFn, "mu", mu);
  CheckFiniteNonNegative(kFn, "L", L);
  CheckPositive(kFn, "delta", delta);
  std::string why;
  ValidateOrThrow(kFn, options.IsValid(&why), why);
  if (plan.states.empty() || plan.states[0].size() != world.dim()) {
    Fail(kFn, "plan.states[0] is missing or has the wrong dimension");
  }
  // At eps = Clearance(x0) the ball at t = 0 already touches a boundary, so
  // the feasible eps lie below it.
  const double upper = world.Clearance(plan.states[0]).distance;
  auto check = [&](double eps) {
    return CheckTubeFeasibility(plan, delta, eps, mu, L, world, options.feasibility);
  };
  if (!(upper > 0.0)) {
    TubeSearchResult result;
    result.at_value = check(0.0);
    result.margin = result.at_value.margin;
    return result;
  }
  return Bisect(check, 0.0, upper, options);
}

}  // namespace spherecover::mpc
