// Copyright 2026 The spherecover Authors.
#include "section4.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <utility>

#include "spherecover/core/error.h"

namespace spherecover::examples {

using nlohmann::json;
using namespace spherecover::mpc;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

json Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

json MarginJson(const FeasibilityMargin& m) {
  return json{{"margin", m.margin},
              {"feasible", m.feasible},
              {"nearest", m.nearest < 0 ? std::string("workspace boundary")
                                        : "obstacle " + std::to_string(m.nearest)},
              {"where", Vec(m.where)},
              {"time", m.time},
              {"obstacle_margin", m.obstacle_margin},
              {"boundary_margin", m.boundary_margin},
              {"points", m.points}};
}

}  // namespace

ClosedLoopResult ProjectClosedLoop(const ClosedLoopResult& loop, const PositionProjection& p) {
  ClosedLoopResult out = loop;
  for (HorizonLog& h : out.horizons) {
    for (Eigen::VectorXd& s : h.states) s = p(s);
    for (Eigen::VectorXd& s : h.nominal) s = p(s);
    if (h.cover_centers.size() > 0) {
      Eigen::MatrixXd c(static_cast<Eigen::Index>(p.coords.size()), h.cover_centers.cols());
      for (Eigen::Index j = 0; j < c.cols(); ++j) c.col(j) = p(h.cover_centers.col(j));
      h.cover_centers = c;
    }
  }
  for (BoundaryRecord& b : out.boundaries) {
    b.predicted = p(b.predicted);
    b.measured = p(b.measured);
    if (b.chosen_center.size() > 0) b.chosen_center = p(b.chosen_center);
  }
  if (out.final_state.size() > 0) out.final_state = p(out.final_state);
  return out;
}

json FeasibilityJson(const ClosedLoopFeasibility& f) {
  return json{{"margin", std::min({f.nominal.margin, f.true_trajectory.margin, f.tube.margin})},
              {"feasible", f.feasible()},
              {"space", "position (the projection of the state onto the obstacles' coordinates)"},
              {"nominal", MarginJson(f.nominal)},
              {"true", MarginJson(f.true_trajectory)},
              {"tube",
               {{"margin", f.tube.margin},
                {"feasible", f.infeasible_tubes == 0},
                {"horizon", f.tube_horizon},
                {"time_in_horizon", f.tube.time},
                {"nearest", f.tube.nearest < 0 ? std::string("workspace boundary")
                                               : "obstacle " + std::to_string(f.tube.nearest)},
                {"infeasible_tubes", f.infeasible_tubes},
                {"horizons", f.horizons}}}};
}

ClosedLoopFeasibility CheckRepresentativeFeasibility(const MonteCarloProblem& p,
                                                     const ClosedLoopResult& loop) {
  const double delta = p.mpc.delta;
  double speed = 0.0;
  for (const HorizonLog& h : loop.horizons) {
    NominalPlan plan;
    plan.horizon = delta;
    for (std::size_t i = 0; i < h.nominal.size(); ++i) {
      const double t = h.nominal_times[i] - h.t0;
      if (t > delta * (1 + 1e-9)) break;
      plan.times.push_back(t);
      plan.states.push_back(h.nominal[i]);
    }
    speed = std::max(speed, p.speed_bound(plan));
  }
  TubeFeasibilityOptions fo;
  fo.speed_bound = speed;
  return CheckClosedLoopFeasibility(ProjectClosedLoop(loop, p.projection), *p.world, delta,
                                    p.mpc.eps, p.mpc.eps0, p.policy->system().mu(), p.mpc.lipschitz,
                                    fo);
}

bool ProductSet::Contains(const Eigen::VectorXd& x) const {
  if (world->Clearance(projection(x)).distance < margin) return false;
  for (std::size_t i = 0; i < free_coords.size(); ++i) {
    const double v = x[free_coords[i]];
    const auto k = static_cast<Eigen::Index>(i);
    if (!(v >= lower[k] && v <= upper[k])) return false;
  }
  return true;
}

ClfCheck CheckRobustClfOnProduct(const System& system, const DifferentiableMap& V,
                                 const DifferentiableMap& q, const ProductSet& set, int samples,
                                 std::uint64_t seed, int ascent_starts, int ascent_iterations,
                                 const std::function<void(const Eigen::VectorXd&, double)>& visit) {
  const int n = system.state_dim();
  if (set.world == nullptr) throw InvalidArgumentError("CLF check: the product set has no world");
  if (static_cast<int>(set.projection.coords.size() + set.free_coords.size()) != n ||
      static_cast<int>(set.projection.coords.size()) != set.world->dim() ||
      set.lower.size() != static_cast<Eigen::Index>(set.free_coords.size()) ||
      set.upper.size() != set.lower.size()) {
    std::ostringstream os;
    os << "CLF check: the product set's coordinates (" << set.projection.coords.size()
       << " positions, " << set.free_coords.size() << " free) do not make up the state dimension "
       << n << " or do not match the world (dimension " << set.world->dim() << ") and the box";
    throw InvalidArgumentError(os.str());
  }
  if (samples < 1)
    throw InvalidArgumentError("--clf-samples = " + std::to_string(samples) + " (must be >= 1)");
  ClfSampledSet sampled;
  sampled.contains = [&set](const Eigen::VectorXd& x) { return set.Contains(x); };
  sampled.sample = [&set, n](int count, std::uint64_t sample_seed) {
    const std::vector<Eigen::VectorXd> positions =
        set.world->SampleAdmissible(count, set.margin, sample_seed);
    // A generator of its own for the free coordinates (the positions' seed
    // xor a constant, so that both stay reproducible from one seed).
    std::mt19937_64 rng(sample_seed ^ 0xC2B2AE3D27D4EB4FULL);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Eigen::VectorXd> points;
    points.reserve(positions.size());
    for (const Eigen::VectorXd& p : positions) {
      Eigen::VectorXd x(n);
      for (std::size_t i = 0; i < set.projection.coords.size(); ++i)
        x[set.projection.coords[i]] = p[static_cast<Eigen::Index>(i)];
      for (std::size_t i = 0; i < set.free_coords.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        x[set.free_coords[i]] = set.lower[k] + (set.upper[k] - set.lower[k]) * unit(rng);
      }
      points.push_back(std::move(x));
    }
    return points;
  };
  sampled.scale = set.world->workspace_radius();
  ClfCheckOptions options;
  options.samples = samples;
  options.seed = seed;
  options.ascent_starts = ascent_starts;
  options.ascent_iterations = ascent_iterations;
  ClfCheck out = CheckRobustClf(system, V, q, sampled, options, visit);
  out.method =
      "c(x) by RobustClfValue (clf.h: max over |g| <= mu in closed form, min over the input box by "
      "projected gradient descent); positions from SampleAdmissible, the other coordinates uniform "
      "in "
      "their box; then a local ascent from the worst samples";
  return out;
}

json ClfAlongTrajectory(const System& system, const DifferentiableMap& V,
                        const DifferentiableMap& q, const ClosedLoopResult& loop) {
  double worst = -kInf, worst_t = 0.0, first = -1.0, last = -1.0;
  Eigen::VectorXd worst_x;
  std::int64_t points = 0, failing = 0;
  for (const HorizonLog& h : loop.horizons) {
    for (std::size_t i = 0; i < h.states.size(); ++i) {
      const double c = RobustClfValue(system, V, q, h.states[i]);
      ++points;
      if (c > worst || worst_x.size() == 0) {
        worst = c;
        worst_t = h.times[i];
        worst_x = h.states[i];
      }
      if (c > 0.0) {
        ++failing;
        if (first < 0) first = h.times[i];
        last = h.times[i];
      }
    }
  }
  json j{{"worst", worst},
         {"time", worst_t},
         {"state", Vec(worst_x)},
         {"points", points},
         {"failing", failing}};
  if (failing > 0) j["failing_times"] = {first, last};
  return j;
}

json ClfJson(const ClfCheck& c) {
  json j{{"kind", c.kind},
         {"holds", c.holds},
         {"worst", c.worst},
         {"worst_state", Vec(c.worst_state)},
         {"worst_input", Vec(c.worst_input)},
         {"samples", c.samples},
         {"seed", c.seed},
         {"ascent_evaluations", c.ascent_evaluations},
         {"failing", c.failing},
         {"failing_fraction", c.samples > 0 ? static_cast<double>(c.failing) / c.samples : 0.0},
         {"method", c.method}};
  if (c.failing > 0) {
    j["failing_lower"] = Vec(c.failing_lower);
    j["failing_upper"] = Vec(c.failing_upper);
    j["failing_centroid"] = Vec(c.failing_centroid);
    j["failing_radius"] = c.failing_radius;
  }
  return j;
}

json OptimisticJson(const System& system, const OcpOptions& options, const Eigen::VectorXd& x0,
                    const Perturbation& g, const SphereWorld& world, const PositionProjection& proj,
                    std::string* brief) {
  json out = json::object();
  std::ostringstream os;
  auto positions = [&proj](const std::vector<Eigen::VectorXd>& states) {
    std::vector<Eigen::VectorXd> p;
    for (const Eigen::VectorXd& s : states) p.push_back(proj(s));
    return p;
  };
  for (const OptimisticSet set : {OptimisticSet::kInscribedBox, OptimisticSet::kSmoothBall,
                                  OptimisticSet::kCircumscribedBox}) {
    const OptimisticComparison c =
        CompareOptimisticCost(system, options, x0, options.horizon, g, set, nullptr);
    // Definition 2 along the three trajectories, in position space (the
    // library's world argument must have the state's dimension).
    const FeasibilityMargin nominal =
        CheckTrajectoryFeasibility(c.nominal_plan.times, positions(c.nominal_plan.states), world);
    const FeasibilityMargin optimistic = CheckTrajectoryFeasibility(
        c.optimistic_plan.times, positions(c.optimistic_plan.states), world);
    const FeasibilityMargin truth =
        CheckTrajectoryFeasibility(c.nominal_plan.times, positions(c.true_states), world);
    const std::string key = set == OptimisticSet::kInscribedBox ? "inscribed_box"
                            : set == OptimisticSet::kSmoothBall ? "smooth_ball"
                                                                : "circumscribed_box";
    out[key] = {{"set", ToString(set)},
                {"optimistic_cost", c.optimistic_cost},
                {"nominal_cost", c.nominal_cost},
                {"true_cost", c.true_cost},
                {"max_uncertainty", c.max_uncertainty},
                {"nominal_converged", c.nominal_plan.converged},
                {"optimistic_converged", c.optimistic_plan.converged},
                {"nominal_margin", nominal.margin},
                {"optimistic_margin", optimistic.margin},
                {"optimistic_feasible", optimistic.feasible},
                {"true_margin", truth.margin},
                {"below_nominal", c.optimistic_cost <= c.nominal_cost}};
    if (set == OptimisticSet::kInscribedBox) {
      out["optimistic_cost"] = c.optimistic_cost;
      out["nominal_cost"] = c.nominal_cost;
      out["true_cost"] = c.true_cost;
      out["horizon"] = options.horizon;
      out["intervals"] = options.intervals;
      out["perturbation"] = g.name;
      os << c.BriefReport();
    } else {
      os << "; " << ToString(set) << ": J~ = " << c.optimistic_cost;
    }
  }
  if (brief != nullptr) *brief = os.str();
  return out;
}

}  // namespace spherecover::examples
