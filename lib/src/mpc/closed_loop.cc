// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "spherecover/core/error.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace {

// ClosedLoopOptions::monitor_points_per_horizon's upper limit (closed_loop.h).
constexpr int kMaxMonitorPoints = 1000000;

}  // namespace

bool ClosedLoopOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string simulation_why;
  if (horizons < 1) {
    os << "horizons = " << horizons << " (must be >= 1)";
  } else if (monitor_points_per_horizon < 0 || monitor_points_per_horizon > kMaxMonitorPoints) {
    os << "monitor_points_per_horizon = " << monitor_points_per_horizon << " (must be in [0, "
       << kMaxMonitorPoints << "])";
  } else if (!simulation.IsValid(&simulation_why)) {
    os << "simulation: " << simulation_why;
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

ClosedLoopResult RunClosedLoop(RobustCoverMpc& mpc, const Perturbation& g,
                               const Eigen::VectorXd& x0, const ClosedLoopOptions& options,
                               const SphereWorld* world) {
  if (std::string why; !options.IsValid(&why)) throw InvalidArgumentError("closed loop: " + why);
  const RobustCoverMpcOptions& mo = mpc.options();
  const System& system = mpc.policy().system();
  ClosedLoopResult out;
  out.lipschitz = mo.lipschitz;
  out.lipschitz_kind = mo.lipschitz_kind;
  out.tube_rate = mo.TubeRate();
  out.eps = mo.eps;
  out.eps0 = mo.eps0;
  out.delta = mo.delta;
  out.mu = system.mu();
  out.cover = ToString(mo.cover);
  out.lattice = mo.lattice;
  // The norm of every tube the controller builds (RobustCoverMpc, "A
  // weighted norm").
  out.metric = mo.metric.size() > 0 ? "P" : "euclidean";
  out.metric_matrix = mo.metric;
  if (mo.rate_region) out.rate_region = mo.rate_region->Describe();
  out.steady_bound = mpc.steady_bound();
  out.first_bound = mpc.first_bound();  // with the tube rate (RobustCoverMpcOptions::TubeRate)
  out.min_clearance = std::numeric_limits<double>::infinity();
  mpc.Reset(x0, 0.0);
  out.setup_seconds = mpc.setup_seconds();
  Eigen::VectorXd x = x0;
  double compute_sum = 0.0;
  out.termination = "completed " + std::to_string(options.horizons) + " horizons";
  const auto control = [&mpc](double t, const Eigen::VectorXd& state) {
    return mpc.Control(t, state);
  };
  for (int k = 0; k < options.horizons; ++k) {
    HorizonLog log;
    log.t0 = mpc.horizon_start();
    const NominalPlan& plan = mpc.current_plan();
    for (std::size_t i = 0; i < plan.times.size() && plan.times[i] <= mo.delta * (1 + 1e-12); ++i) {
      log.nominal_times.push_back(log.t0 + plan.times[i]);
      log.nominal.push_back(plan.states[i]);
    }
    // Where delta is not a knot (a horizon longer than delta at a step that
    // does not divide it), the log ends at the mouth's centre, the plan
    // integrated to delta, so that it spans the whole horizon.
    if (log.nominal.empty() || plan.times[log.nominal.size() - 1] < mo.delta * (1 - 1e-12)) {
      log.nominal_times.push_back(log.t0 + mo.delta);
      log.nominal.push_back(mpc.predicted());
    }
    if (options.log_covers) log.cover_centers = mpc.next_cover().centers;
    const double t1 = log.t0 + mo.delta;
    SimulationOptions sim_options = options.simulation;
    // |g| in the tube's norm too, for tube_mu_exceeded: the controller's
    // metric replaces any other (ClosedLoopOptions::simulation).
    sim_options.metric = mo.metric;
    const int m = options.monitor_points_per_horizon;
    for (int j = 1; j <= m; ++j)
      sim_options.output_times.push_back(log.t0 + mo.delta * j / (m + 1));
    const SimulationResult sim = Simulate(system, control, g, x, log.t0, t1, sim_options);
    if (options.monitor) {
      // Strictly inside: the state at t_k is the boundary's measured state,
      // and the one at t_{k+1} is what Boundary tests.
      bool exceeded = false;
      for (std::size_t i = 0; i < sim.times.size(); ++i) {
        if (!(sim.times[i] > log.t0 && sim.times[i] < t1) || !sim.states[i].allFinite()) continue;
        exceeded = mpc.Monitor(sim.times[i], sim.states[i]).exceeded || exceeded;
        ++out.in_horizon_checks;
      }
      out.in_horizon_exceeded_horizons += exceeded ? 1 : 0;
    }
    out.max_perturbation = std::max(out.max_perturbation, sim.max_perturbation);
    out.perturbation_bound_exceeded = out.perturbation_bound_exceeded || sim.bound_exceeded;
    out.max_perturbation_tube_norm =
        std::max(out.max_perturbation_tube_norm, sim.max_perturbation_in_metric);
    if (world != nullptr) {
      bool hit = false;
      for (const Eigen::VectorXd& s : sim.states) {
        const double c = world->Clearance(s).distance;
        out.min_clearance = std::min(out.min_clearance, c);
        hit = hit || c < 0;
      }
      out.collisions += hit ? 1 : 0;
    }
    log.times = sim.times;
    log.states = sim.states;
    out.horizons.push_back(std::move(log));
    if (sim.termination != SimulationResult::Termination::kCompleted) {
      out.termination =
          "simulation stopped in horizon " + std::to_string(k + 1) + ": " + sim.message;
      out.ending = ClosedLoopResult::Ending::kSimulationFailed;
      break;
    }
    x = sim.states.back();
    const BoundaryRecord& rec = mpc.Boundary(x);
    out.max_boundary_deviation = std::max(out.max_boundary_deviation, rec.deviation);
    out.max_compute_seconds = std::max(out.max_compute_seconds, rec.compute_seconds);
    compute_sum += rec.compute_seconds;
    out.horizons_over_delta += rec.fits_in_delta ? 0 : 1;
    out.boundaries.push_back(rec);
    if (options.stop && options.stop(x)) {
      out.termination = "stopped after " + std::to_string(k + 1) + " horizons";
      out.ending = ClosedLoopResult::Ending::kStopped;
      break;
    }
  }
  out.violations = mpc.violations();
  out.in_horizon_exceedances = mpc.exceedances();
  out.in_horizon_exceedance_count = static_cast<int>(out.in_horizon_exceedances.size());
  out.region_exits = mpc.region_exits();
  for (const RegionExitRecord& e : out.region_exits) {
    (e.what == RegionExitRecord::What::kState ? out.region_state_exits : out.region_mouth_exits) +=
        1;
  }
  out.mean_compute_seconds =
      out.boundaries.empty() ? 0.0 : compute_sum / static_cast<double>(out.boundaries.size());
  out.final_state = x;
  // The tube was built for |g| <= mu in its norm; a rounding slack keeps a
  // field of norm exactly mu (an attained bound) within it.
  out.tube_mu_exceeded = out.max_perturbation_tube_norm > out.mu * (1.0 + 1e-12);
  if (world == nullptr) out.min_clearance = std::numeric_limits<double>::quiet_NaN();
  return out;
}

const char* ToString(ClosedLoopResult::Ending ending) {
  switch (ending) {
    case ClosedLoopResult::Ending::kCompleted:
      return "completed";
    case ClosedLoopResult::Ending::kStopped:
      return "stopped";
    case ClosedLoopResult::Ending::kSimulationFailed:
      return "simulation_failed";
  }
  return "unknown";
}

namespace {

void Header(std::ostream& os, const std::string& prefix, int n) {
  for (int i = 0; i < n; ++i) os << ',' << prefix << i;
}

void Row(std::ostream& os, const Eigen::VectorXd& v, int n) {
  for (int i = 0; i < n; ++i) os << ',' << (i < v.size() ? v[i] : std::nan(""));
}

int StateDim(const ClosedLoopResult& r) {
  if (r.final_state.size() > 0) return static_cast<int>(r.final_state.size());
  for (const HorizonLog& h : r.horizons)
    if (!h.states.empty()) return static_cast<int>(h.states.front().size());
  return 0;
}

nlohmann::json Vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// JSON has no infinity: an integration that left the domain is null.
nlohmann::json JsonNumber(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

}  // namespace

std::string ClosedLoopCsv(const ClosedLoopResult& r, ClosedLoopTable table) {
  std::ostringstream os;
  os << std::setprecision(12);
  const int n = StateDim(r);
  switch (table) {
    case ClosedLoopTable::kTrajectory:
    case ClosedLoopTable::kNominal: {
      const bool nominal = table == ClosedLoopTable::kNominal;
      os << "horizon,t";
      Header(os, "x", n);
      os << '\n';
      for (std::size_t k = 0; k < r.horizons.size(); ++k) {
        const HorizonLog& h = r.horizons[k];
        const auto& times = nominal ? h.nominal_times : h.times;
        const auto& states = nominal ? h.nominal : h.states;
        for (std::size_t i = 0; i < times.size(); ++i) {
          os << k << ',' << times[i];
          Row(os, states[i], n);
          os << '\n';
        }
      }
      break;
    }
    case ClosedLoopTable::kBoundaries:
      os << "k,t";
      Header(os, "predicted_x", n);
      os << ",tube_radius";
      Header(os, "measured_x", n);
      os << ",deviation,n_centers";
      Header(os, "chosen_x", n);
      os << ",chosen_distance,violation,cover_seconds,policy_seconds,compute_seconds,integration_"
            "error,"
            "tolerance\n";
      for (const BoundaryRecord& b : r.boundaries) {
        os << b.k << ',' << b.time;
        Row(os, b.predicted, n);
        os << ',' << b.tube_radius;
        Row(os, b.measured, n);
        os << ',' << b.deviation << ',' << b.n_centers;
        Row(os, b.chosen >= 0 ? b.chosen_center : Eigen::VectorXd(), n);
        os << ',' << b.chosen_distance << ',' << (b.violation ? 1 : 0) << ',' << b.cover_seconds
           << ',' << b.policy_seconds << ',' << b.compute_seconds << ',' << b.integration_error
           << ',' << b.tolerance << '\n';
      }
      break;
    case ClosedLoopTable::kExceedances:
      os << "horizon,t,elapsed,deviation,tube_radius,excess,integration_error,tolerance";
      Header(os, "measured_x", n);
      Header(os, "nominal_x", n);
      os << '\n';
      for (const InHorizonRecord& e : r.in_horizon_exceedances) {
        os << e.horizon << ',' << e.time << ',' << e.elapsed << ',' << e.deviation << ','
           << e.tube_radius << ',' << e.excess << ',' << e.integration_error << ',' << e.tolerance;
        Row(os, e.measured, n);
        Row(os, e.nominal, n);
        os << '\n';
      }
      break;
    case ClosedLoopTable::kCovers:
      os << "horizon";
      Header(os, "x", n);
      os << '\n';
      for (std::size_t k = 0; k < r.horizons.size(); ++k) {
        const Eigen::MatrixXd& c = r.horizons[k].cover_centers;
        for (Eigen::Index i = 0; i < c.cols(); ++i) {
          os << k;
          Row(os, c.col(i), n);
          os << '\n';
        }
      }
      break;
  }
  return os.str();
}

std::string ClosedLoopJson(const ClosedLoopResult& r, bool with_boundaries) {
  nlohmann::json j;
  j["horizons"] = r.boundaries.size();
  j["max_boundary_deviation"] = r.max_boundary_deviation;
  j["steady_bound"] = r.steady_bound;
  j["first_bound"] = r.first_bound;
  j["violations"] = r.violations;
  j["max_perturbation"] = r.max_perturbation;
  j["perturbation_bound_exceeded"] = r.perturbation_bound_exceeded;
  j["max_perturbation_tube_norm"] = r.max_perturbation_tube_norm;
  j["tube_mu_exceeded"] = r.tube_mu_exceeded;
  j["min_clearance"] =
      std::isfinite(r.min_clearance) ? nlohmann::json(r.min_clearance) : nlohmann::json(nullptr);
  j["collisions"] = r.collisions;
  j["setup_seconds"] = r.setup_seconds;
  j["compute_seconds_per_horizon"] = {{"mean", r.mean_compute_seconds},
                                      {"max", r.max_compute_seconds}};
  j["horizons_over_delta"] = r.horizons_over_delta;
  j["final_state"] = Vec(r.final_state);
  j["ending"] = ToString(r.ending);
  j["termination"] = r.termination;
  j["in_horizon_checks"] = r.in_horizon_checks;
  j["in_horizon_exceedance_count"] = r.in_horizon_exceedance_count;
  j["in_horizon_exceeded_horizons"] = r.in_horizon_exceeded_horizons;
  j["lipschitz"] = r.lipschitz;
  j["lipschitz_kind"] = r.lipschitz_kind;
  j["tube_rate"] = r.tube_rate;
  j["eps"] = r.eps;
  j["eps0"] = r.eps0;
  j["delta"] = r.delta;
  j["mu"] = r.mu;
  j["cover"] = r.cover;
  j["lattice"] = r.lattice;
  j["metric"] = r.metric;
  if (r.metric_matrix.size() > 0) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < r.metric_matrix.rows(); ++i)
      rows.push_back(Vec(r.metric_matrix.row(i).transpose()));
    j["metric_matrix"] = rows;
  } else {
    j["metric_matrix"] = nullptr;
  }
  j["rate_region"] =
      r.rate_region.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.rate_region);
  j["region_state_exits"] = r.region_state_exits;
  j["region_mouth_exits"] = r.region_mouth_exits;
  if (with_boundaries) {
    nlohmann::json rows = nlohmann::json::array();
    for (const BoundaryRecord& b : r.boundaries) {
      rows.push_back(
          {{"k", b.k},
           {"time", b.time},
           {"predicted", Vec(b.predicted)},
           {"tube_radius", b.tube_radius},
           {"measured", Vec(b.measured)},
           {"deviation", b.deviation},
           {"integration_error", JsonNumber(b.integration_error)},
           {"tolerance", JsonNumber(b.tolerance)},
           {"violation", b.violation},
           {"n_centers", b.n_centers},
           {"cover", b.cover_method},
           {"certificate", b.certificate},
           {"chosen", b.chosen},
           {"chosen_center", b.chosen >= 0 ? Vec(b.chosen_center) : nlohmann::json(nullptr)},
           {"chosen_distance", b.chosen_distance},
           {"decoded", b.decoded},
           {"cover_seconds", b.cover_seconds},
           {"policy_seconds", b.policy_seconds},
           {"compute_seconds", b.compute_seconds},
           {"fits_in_delta", b.fits_in_delta},
           {"plans_not_converged", b.plans_not_converged},
           {"region_excess", b.region_excess},
           {"outside_region", b.outside_region},
           {"next_mouth_outside_region", b.next_mouth_outside_region}});
    }
    j["boundaries"] = rows;
    nlohmann::json inside = nlohmann::json::array();
    for (const InHorizonRecord& e : r.in_horizon_exceedances) {
      inside.push_back({{"horizon", e.horizon},
                        {"time", e.time},
                        {"elapsed", e.elapsed},
                        {"measured", Vec(e.measured)},
                        {"nominal", Vec(e.nominal)},
                        {"deviation", JsonNumber(e.deviation)},
                        {"tube_radius", JsonNumber(e.tube_radius)},
                        {"excess", JsonNumber(e.excess)},
                        {"integration_error", JsonNumber(e.integration_error)},
                        {"tolerance", JsonNumber(e.tolerance)}});
    }
    j["in_horizon_exceedances"] = inside;
    nlohmann::json exits = nlohmann::json::array();
    for (const RegionExitRecord& e : r.region_exits) {
      exits.push_back({{"what", ToString(e.what)},
                       {"horizon", e.horizon},
                       {"time", e.time},
                       {"point", Vec(e.point)},
                       {"excess", JsonNumber(e.excess)},
                       {"radius", e.radius}});
    }
    j["region_exits"] = exits;
  }
  return j.dump(1);
}

}  // namespace spherecover::mpc
