// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/feasibility.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "mpc/check_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

[[noreturn]] void FailFeasibility(const std::string& what) {
  throw InvalidArgumentError("CheckTrajectoryFeasibility: " + what);
}

std::string BoundaryName(int nearest) {
  return nearest == WorldClearance::kWorkspaceBoundary ? "workspace boundary"
                                                       : "obstacle " + std::to_string(nearest);
}

// The parameter s in [0, 1] of the point of segment [a, b] closest to c.
double ClosestParameter(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& c) {
  const Eigen::VectorXd d = b - a;
  const double dd = d.squaredNorm();
  if (dd <= 0.0) return 0.0;
  return std::clamp((c - a).dot(d) / dd, 0.0, 1.0);
}

// Folds the margin of one piece into the margin of the whole.
void Merge(const FeasibilityMargin& piece, bool first, FeasibilityMargin* whole) {
  if (first) {
    *whole = piece;
    return;
  }
  const int points = whole->points + piece.points;
  if (piece.obstacle_margin < whole->obstacle_margin) {
    whole->obstacle_margin = piece.obstacle_margin;
    whole->obstacle = piece.obstacle;
    whole->obstacle_time = piece.obstacle_time;
  }
  if (piece.boundary_margin < whole->boundary_margin) {
    whole->boundary_margin = piece.boundary_margin;
    whole->boundary_time = piece.boundary_time;
  }
  if (piece.margin < whole->margin) {
    whole->margin = piece.margin;
    whole->nearest = piece.nearest;
    whole->where = piece.where;
    whole->time = piece.time;
    whole->segment = piece.segment;
  }
  whole->points = points;
  whole->feasible = whole->margin >= 0.0;
}

}  // namespace

std::string FeasibilityMargin::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << (feasible ? "feasible" : "INFEASIBLE") << ": margin " << margin << " ("
     << BoundaryName(nearest) << ") at t = " << time << ", x = " << internal::FormatPoint(where, 4)
     << "; workspace boundary " << boundary_margin << " at t = " << boundary_time;
  if (obstacle >= 0)
    os << ", obstacle " << obstacle << ' ' << obstacle_margin << " at t = " << obstacle_time;
  os << "; " << points << " points";
  return os.str();
}

FeasibilityMargin CheckTrajectoryFeasibility(const std::vector<double>& times,
                                             const std::vector<Eigen::VectorXd>& states,
                                             const SphereWorld& world, double t0, double t1) {
  if (times.size() != states.size()) {
    std::ostringstream os;
    os << "times.size() = " << times.size() << " != states.size() = " << states.size();
    FailFeasibility(os.str());
  }
  if (std::isnan(t0) || std::isnan(t1) || t0 > t1) {
    std::ostringstream os;
    os << "[t0, t1] = [" << t0 << ", " << t1 << "] (must be an interval, t0 <= t1)";
    FailFeasibility(os.str());
  }
  const int n = world.dim();
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || (i > 0 && times[i] < times[i - 1])) {
      std::ostringstream os;
      os.precision(17);
      os << "times[" << i << "] = " << times[i] << " (must be finite and non-decreasing)";
      FailFeasibility(os.str());
    }
    if (states[i].size() != n || !states[i].allFinite()) {
      std::ostringstream os;
      os << "states[" << i << "] has size " << states[i].size() << " (world dimension " << n
         << ") or is not finite";
      FailFeasibility(os.str());
    }
  }
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < times.size(); ++i)
    if (times[i] >= t0 && times[i] <= t1) idx.push_back(i);
  if (idx.empty()) {
    std::ostringstream os;
    os << "no recorded point in [t0, t1] = [" << t0 << ", " << t1 << "] (" << times.size()
       << " points)";
    FailFeasibility(os.str());
  }

  FeasibilityMargin out;
  out.points = static_cast<int>(idx.size());
  // The workspace boundary: at the points (convexity).
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t i = idx[k];
    const double m = world.workspace_radius() - (states[i] - world.workspace_center()).norm();
    if (m < out.boundary_margin) {
      out.boundary_margin = m;
      out.boundary_time = times[i];
      if (m < out.margin) {
        out.margin = m;
        out.nearest = WorldClearance::kWorkspaceBoundary;
        out.where = states[i];
        out.time = times[i];
        out.segment = static_cast<int>(k == 0 ? 0 : k - 1);
      }
    }
  }
  // The obstacles: on every segment (or the single point).
  const auto& obstacles = world.obstacles();
  const std::size_t segments = idx.size() == 1 ? 1 : idx.size() - 1;
  for (std::size_t k = 0; k < segments; ++k) {
    const std::size_t a = idx[k];
    const std::size_t b = idx.size() == 1 ? a : idx[k + 1];
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      const double s = ClosestParameter(states[a], states[b], obstacles[j].center);
      const Eigen::VectorXd p = states[a] + s * (states[b] - states[a]);
      const double m = (p - obstacles[j].center).norm() - obstacles[j].radius;
      const double t = times[a] + s * (times[b] - times[a]);
      if (m < out.obstacle_margin) {
        out.obstacle_margin = m;
        out.obstacle = static_cast<int>(j);
        out.obstacle_time = t;
      }
      // Ties go to the workspace boundary, then the lower index (as Clearance).
      if (m < out.margin) {
        out.margin = m;
        out.nearest = static_cast<int>(j);
        out.where = p;
        out.time = t;
        out.segment = static_cast<int>(k);
      }
    }
  }
  out.feasible = out.margin >= 0.0;
  return out;
}

FeasibilityMargin CheckTrajectoryFeasibility(const NominalPlan& plan, const SphereWorld& world) {
  return CheckTrajectoryFeasibility(plan.times, plan.states, world);
}

FeasibilityMargin CheckTrajectoryFeasibility(const SimulationResult& run,
                                             const SphereWorld& world) {
  return CheckTrajectoryFeasibility(run.times, run.states, world);
}

std::string ClosedLoopFeasibility::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "nominal: " << nominal.BriefReport() << "\ntrue: " << true_trajectory.BriefReport()
     << "\ntubes: " << (infeasible_tubes == 0 ? "all " : "") << horizons - infeasible_tubes
     << " of " << horizons << " feasible; worst in horizon " << tube_horizon << ": "
     << tube.BriefReport();
  return os.str();
}

ClosedLoopFeasibility CheckClosedLoopFeasibility(const ClosedLoopResult& result,
                                                 const SphereWorld& world, double delta, double eps,
                                                 double eps0, double mu, double L,
                                                 const TubeFeasibilityOptions& given) {
  if (result.horizons.empty())
    throw InvalidArgumentError("CheckClosedLoopFeasibility: result has no horizons");
  // A loop whose tubes were in a metric has eps, eps0 and mu in |.|_P: its
  // tubes are checked in that metric, at the loop's own rate unless the
  // caller gives one.
  TubeFeasibilityOptions options = given;
  if (options.metric.size() == 0 && result.metric_matrix.size() > 0) {
    options.metric = result.metric_matrix;
    if (!options.tube_rate) options.tube_rate = result.tube_rate;
  }
  ClosedLoopFeasibility out;
  out.horizons = static_cast<int>(result.horizons.size());
  std::vector<double> nominal_times, true_times;
  std::vector<Eigen::VectorXd> nominal_states, true_states;
  for (std::size_t k = 0; k < result.horizons.size(); ++k) {
    const HorizonLog& h = result.horizons[k];
    if (h.nominal.size() < 2 || h.nominal.size() != h.nominal_times.size()) {
      std::ostringstream os;
      os << "CheckClosedLoopFeasibility: horizon " << k << " has " << h.nominal.size()
         << " nominal knots (need >= 2, one per time)";
      throw InvalidArgumentError(os.str());
    }
    // The applied plan over [0, delta] (the knots beyond delta belong to
    // the prediction horizon, not to the applied part).
    NominalPlan plan;
    plan.start = h.nominal.front();
    for (std::size_t i = 0; i < h.nominal.size(); ++i) {
      const double t = h.nominal_times[i] - h.nominal_times.front();
      plan.times.push_back(t);
      plan.states.push_back(h.nominal[i]);
      if (t <= delta * (1 + 1e-9)) {
        nominal_times.push_back(h.nominal_times[i]);
        nominal_states.push_back(h.nominal[i]);
      }
    }
    plan.horizon = plan.times.back();
    plan.inputs.assign(plan.states.size(), Eigen::VectorXd());
    const bool reset = k > 0 && !result.boundaries.empty() && k - 1 < result.boundaries.size() &&
                       !result.boundaries[k - 1].violation;
    const double e = reset ? eps : eps0;
    const TubeFeasibility tube = CheckTubeFeasibility(plan, delta, e, mu, L, world, options);
    if (!tube.feasible) ++out.infeasible_tubes;
    if (out.tube_horizon < 0 || tube.margin < out.tube.margin) {
      out.tube = tube;
      out.tube_horizon = static_cast<int>(k);
    }
    // Each horizon's nominal trajectory separately: consecutive plans are
    // not joined (the next one starts at the chosen centre).
    Merge(CheckTrajectoryFeasibility(nominal_times, nominal_states, world), k == 0, &out.nominal);
    nominal_times.clear();
    nominal_states.clear();
    true_times.insert(true_times.end(), h.times.begin(), h.times.end());
    true_states.insert(true_states.end(), h.states.begin(), h.states.end());
  }
  out.true_trajectory = CheckTrajectoryFeasibility(true_times, true_states, world);
  return out;
}

}  // namespace spherecover::mpc
