// Copyright 2026 The spherecover Authors.
#include "example_common.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>

#include "commands.h"  // WriteFileSafely, CheckOutputDirectory (apps/spherecover)
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/fewest_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::examples {

using nlohmann::json;
using namespace spherecover::mpc;

Eigen::VectorXd PositionProjection::operator()(const Eigen::VectorXd& x) const {
  Eigen::VectorXd p(static_cast<Eigen::Index>(coords.size()));
  for (std::size_t i = 0; i < coords.size(); ++i) p[static_cast<Eigen::Index>(i)] = x[coords[i]];
  return p;
}

NominalPlan ProjectPlan(const NominalPlan& plan, const PositionProjection& projection) {
  NominalPlan out = plan;
  for (Eigen::VectorXd& s : out.states) s = projection(s);
  if (out.start.size() > 0) out.start = projection(out.start);
  return out;
}

MonteCarloResult RunMonteCarlo(MonteCarloProblem p, const MonteCarloOptions& o) {
  if (p.policy == nullptr || p.world == nullptr || !p.speed_bound)
    throw InvalidArgumentError("Monte Carlo: policy, world and speed_bound must be set");
  if (o.runs < 1)
    throw InvalidArgumentError("--runs = " + std::to_string(o.runs) + " (must be >= 1)");
  if (o.horizons < 1)
    throw InvalidArgumentError("--horizons = " + std::to_string(o.horizons) + " (must be >= 1)");
  const auto wall_start = std::chrono::steady_clock::now();
  if (!p.mpc.cover_cache) p.mpc.cover_cache = std::make_shared<CoverCache>();
  const System& system = p.policy->system();
  const int n = system.state_dim();
  const double mu = system.mu();
  const double L = p.mpc.lipschitz;
  const double delta = p.mpc.delta;
  RobustCoverMpc mpc(*p.policy, p.mpc);

  MonteCarloResult out;
  out.runs = o.runs;
  out.horizons_per_run = o.horizons;
  out.first_seed = o.seed;
  out.last_seed = o.seed + static_cast<std::uint64_t>(o.runs - 1);
  out.true_mu = o.true_mu;
  out.bound = mpc.steady_bound();
  out.first_bound = TubeRadius(p.mpc.eps0, mu, L, delta);
  out.min_feasibility_margin = std::numeric_limits<double>::infinity();
  out.min_clearance = std::numeric_limits<double>::infinity();

  ClosedLoopOptions lo;
  lo.horizons = o.horizons;
  lo.log_covers = false;
  lo.simulation.max_step = o.max_step;
  double compute_sum = 0.0;
  double final_sum = 0.0;
  for (int run = 0; run < o.runs; ++run) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(run);
    Perturbation g = RandomAdmissiblePerturbation(n, o.true_mu, o.g_lipschitz, seed, o.g_modes);
    // The bound (6) the controller was told; Simulate flags any |g| above it.
    g.bound = mu;
    // Run 0 keeps its covers for the figures; the others need only the
    // trajectories this loop reads.
    lo.log_covers = run == 0 && o.representative != nullptr;
    const ClosedLoopResult r = RunClosedLoop(mpc, g, p.x0, lo, nullptr);
    if (run == 0 && o.representative != nullptr) *o.representative = r;
    out.cover_setup_seconds += r.setup_seconds;
    out.max_perturbation = std::max(out.max_perturbation, r.max_perturbation);
    out.perturbation_bound_exceeded =
        out.perturbation_bound_exceeded || r.perturbation_bound_exceeded;
    out.violations += r.violations;
    out.runs_with_violations += r.violations > 0 ? 1 : 0;
    out.max_boundary_deviation = std::max(out.max_boundary_deviation, r.max_boundary_deviation);
    if (r.termination.rfind("completed", 0) != 0) {
      ++out.incomplete_runs;
      if (out.first_incomplete.empty())
        out.first_incomplete = "seed " + std::to_string(seed) + ": " + r.termination;
    }
    for (const BoundaryRecord& b : r.boundaries) {
      ++out.horizons_total;
      out.max_deviation_ratio = std::max(out.max_deviation_ratio, b.deviation / b.tube_radius);
      compute_sum += b.compute_seconds;
      if (b.compute_seconds > out.compute_max) {
        out.compute_max = b.compute_seconds;
        out.compute_max_seed = seed;
        out.compute_max_boundary = b.k;
      }
      out.horizons_over_delta += b.fits_in_delta ? 0 : 1;
      out.plans_total += b.n_centers;
      out.plans_not_converged += b.plans_not_converged;
      if (b.chosen >= 0) {
        out.max_chosen_distance = std::max(out.max_chosen_distance, b.chosen_distance);
        if (b.n_centers > 1) {
          ++out.covered_boundaries;
          out.off_center_choices +=
              (b.chosen_center - b.predicted).norm() > 1e-12 * (1.0 + b.tube_radius) ? 1 : 0;
        }
      }
    }
    for (std::size_t k = 0; k < r.horizons.size(); ++k) {
      const HorizonLog& h = r.horizons[k];
      // Collision: the projected true trajectory leaves the free space.
      double clearance = std::numeric_limits<double>::infinity();
      for (const Eigen::VectorXd& s : h.states)
        clearance = std::min(clearance, p.world->Clearance(p.projection(s)).distance);
      out.min_clearance = std::min(out.min_clearance, clearance);
      const bool collided = clearance < 0.0;
      out.collisions += collided ? 1 : 0;
      // Sec. III-C on the applied plan of this horizon: its start is within
      // eps of the true state, or eps0 on the first horizon and after a
      // violation (the controller then re-plans from the measured state).
      const bool from_measured =
          k == 0 || (k - 1 < r.boundaries.size() && r.boundaries[k - 1].violation);
      const double eps_k = from_measured ? p.mpc.eps0 : p.mpc.eps;
      NominalPlan plan;
      plan.horizon = delta;
      for (std::size_t i = 0; i < h.nominal.size(); ++i) {
        plan.times.push_back(h.nominal_times[i] - h.t0);
        plan.states.push_back(h.nominal[i]);
      }
      TubeFeasibilityOptions fo;
      fo.speed_bound = p.speed_bound(plan);
      const NominalPlan projected = ProjectPlan(plan, p.projection);
      const TubeFeasibility f = CheckTubeFeasibility(projected, delta, eps_k, mu, L, *p.world, fo);
      ++out.horizons_checked;
      out.min_feasibility_margin = std::min(out.min_feasibility_margin, f.margin);
      if (!f.feasible)
        ++out.infeasible_horizons;
      else if (collided)
        ++out.collisions_in_feasible_horizons;
    }
    const double d = (p.projection(r.final_state) - p.goal).norm();
    final_sum += d;
    out.max_final_distance_to_goal = std::max(out.max_final_distance_to_goal, d);
  }
  out.compute_mean = out.horizons_total > 0 ? compute_sum / out.horizons_total : 0.0;
  out.mean_final_distance_to_goal = final_sum / o.runs;

  // The covers the controller used (the cache returns them without
  // recomputing).
  const auto kind = p.mpc.cover;
  if (out.bound > p.mpc.eps) {
    const auto e =
        p.mpc.cover_cache->Get(n, out.bound / p.mpc.eps, kind, p.mpc.lattice, p.mpc.seed);
    out.n_centers = e->cover.count();
    out.cover_method = e->cover.method;
    std::ostringstream os;
    os << ToString(e->cover.certificate.kind) << ", gap " << e->cover.certificate.max_gap
       << " (at eps = 1)";
    out.certificate = os.str();
  } else {
    out.n_centers = 1;
    out.cover_method = "single ball";
  }
  out.n_centers_first =
      out.first_bound > p.mpc.eps
          ? p.mpc.cover_cache->Get(n, out.first_bound / p.mpc.eps, kind, p.mpc.lattice, p.mpc.seed)
                ->cover.count()
          : 1;
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

void AddCommonFlags(CLI::App& app, CommonArgs* a) {
  app.option_defaults()->always_capture_default();
  app.add_option("--runs", a->runs, "Monte Carlo runs, one random admissible g each")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--horizons", a->horizons, "Control horizons per run")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", a->seed, "Run i (0-based) draws g with seed + i");
  app.add_flag("--json", a->json, "Print the report as one JSON object");
  app.add_option("--threads", a->threads, "Threads of the controller's N plans (0: all cores)")
      ->check(CLI::Range(0, 1024));
  app.add_option(
         "--true-mu", a->true_mu,
         "Bound of the simulated g (default: the mu the controller is told); larger shows that a "
         "violated (6) is reported")
      ->check(CLI::NonNegativeNumber)
      ->default_str("the told mu");  // not the variable's -1 (Main captures the other defaults)
  app.add_option("--g-modes", a->g_modes,
                 "Modes of each random g (fewer: larger excursions toward mu)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--lipschitz-samples", a->lipschitz_samples, "Samples of the Lipschitz check")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--clf-samples", a->clf_samples,
                 "Samples of the robust CLF check (10) over the admissible set")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--out", a->out,
                 "Write the report, the logs of run 0 (CSV, JSON) and figures (PNG, SVG) into this "
                 "directory");
  app.add_flag("--force", a->force, "Replace files in --out that differ");
  app.add_flag("--no-plots", a->no_plots, "With --out: do not draw the figures");
}

std::vector<std::string> OutputFiles(const std::string& stem, bool plots) {
  std::vector<std::string> f{stem + ".json", "closed_loop.json", "trajectory.csv",
                             "nominal.csv",  "boundaries.csv",   "covers.csv"};
  if (plots) {
    for (const char* ext : {".png", ".svg"}) {
      f.push_back(stem + ext);
      if (stem == "unicycle") f.push_back(stem + "_cover" + ext);
    }
  }
  return f;
}

void CheckOutputs(const CommonArgs& a, const std::vector<std::string>& files) {
  if (!a.out.empty()) app::CheckOutputDirectory(a.out, files, a.force);
}

bool WriteOutputs(const CommonArgs& a, const std::string& stem, const json& report,
                  const ClosedLoopResult& loop) {
  if (a.out.empty()) return true;
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec)
    throw InvalidArgumentError("--out: cannot create the directory '" + a.out +
                               "': " + ec.message());
  const std::string dir = a.out;
  app::WriteFileSafely(dir + "/" + stem + ".json", report.dump(1) + "\n", a.force);
  app::WriteFileSafely(dir + "/closed_loop.json", ClosedLoopJson(loop, true) + "\n", a.force);
  const std::pair<const char*, ClosedLoopTable> tables[] = {
      {"trajectory.csv", ClosedLoopTable::kTrajectory},
      {"nominal.csv", ClosedLoopTable::kNominal},
      {"boundaries.csv", ClosedLoopTable::kBoundaries},
      {"covers.csv", ClosedLoopTable::kCovers}};
  for (const auto& [name, table] : tables)
    app::WriteFileSafely(dir + "/" + name, ClosedLoopCsv(loop, table), a.force);
  if (a.no_plots) return true;
  return app::RunPlotScript(stem, "examples.py", {dir, stem});
}

namespace {

// The fewest certified count of a mouth of radius `bound` at `eps`: lattice
// clips (centred) and shells, no refinement (fewest_cover.h), which is
// cheap in every dimension of the examples (the paper example's rule).
std::int64_t FewestCount(int dim, double bound, double eps) {
  FewestCoverOptions counts;
  counts.refine = false;
  Ball mouth;
  mouth.center = Eigen::VectorXd::Zero(dim);
  mouth.radius = bound / eps;
  return CountFewestCover(mouth, 1.0, Catalog::Default(), counts).best().count;
}

}  // namespace

json ReportJson(const MonteCarloProblem& p, const MonteCarloResult& r, const LipschitzConstant& L,
                const LipschitzConstant& L_check, const OneSidedLipschitzConstant& l,
                double l_exact, const std::string& lattice, double eps) {
  json j;
  j["example"] = p.name;
  j["runs"] = r.runs;
  j["seeds"] = {
      {"first", r.first_seed}, {"last", r.last_seed}, {"rule", "run i (0-based) uses seed + i"}};
  j["horizons_per_run"] = r.horizons_per_run;
  j["horizons_total"] = r.horizons_total;
  j["dim"] = p.policy->system().state_dim();
  j["input_dim"] = p.policy->system().input_dim();
  j["position_dim"] = p.world->dim();
  j["lattice"] = lattice;
  j["cover"] = ToString(p.mpc.cover);
  j["cover_method"] = r.cover_method;
  j["cover_certificate"] = r.certificate;
  j["n_centers"] = r.n_centers;
  j["n_centers_first"] = r.n_centers_first;
  j["eps"] = eps;
  j["eps0"] = p.mpc.eps0;
  j["delta"] = p.mpc.delta;
  j["prediction_horizon"] = p.mpc.horizon == 0 ? p.mpc.delta : p.mpc.horizon;
  j["mu"] = p.policy->system().mu();
  j["true_mu"] = r.true_mu;
  j["L"] = L.value;
  j["L_kind"] = ToString(L.kind);
  j["L_check"] = {
      {"value", L_check.value},
      {"kind", ToString(L_check.kind)},
      {"samples", L_check.samples},
      {"seed", L_check.seed},
      {"agrees", L_check.value <= L.value * (1 + 1e-9) && L_check.value >= 0.99 * L.value}};
  // Theorem 1 holds with the one-sided rate l <= L too (docs/theory.md):
  // the bound and the count at each rate, side by side.
  {
    const int dim = p.policy->system().state_dim();
    const double mu = p.policy->system().mu();
    const double bound_L = SteadyStateBound(eps, mu, L.value, p.mpc.delta);
    const double bound_l = SteadyStateBound(eps, mu, l.value, p.mpc.delta);
    j["rates"] = {{"L", L.value},
                  {"l", l.value},
                  {"l_kind", ToString(l.kind)},
                  {"l_samples", l.samples},
                  {"l_exact", std::isfinite(l_exact) ? json(l_exact) : json(nullptr)},
                  {"bound_L", bound_L},
                  {"bound_l", bound_l},
                  {"N_L", FewestCount(dim, bound_L, eps)},
                  {"N_l", FewestCount(dim, bound_l, eps)},
                  {"counts", "fewest certified: centred lattice clips and shells, no refinement"}};
  }
  j["policy"] = p.policy->name();
  j["bound"] = r.bound;
  j["first_bound"] = r.first_bound;
  j["max_boundary_deviation"] = r.max_boundary_deviation;
  j["max_deviation_ratio"] = r.max_deviation_ratio;
  j["deviation_within_bound"] = r.max_boundary_deviation <= r.bound && r.violations == 0;
  j["max_chosen_distance"] = r.max_chosen_distance;
  j["covered_boundaries"] = r.covered_boundaries;
  j["off_center_choices"] = r.off_center_choices;
  j["violations"] = r.violations;
  j["runs_with_violations"] = r.runs_with_violations;
  j["collisions"] = r.collisions;
  j["collisions_in_feasible_horizons"] = r.collisions_in_feasible_horizons;
  j["infeasible_horizons"] = r.infeasible_horizons;
  j["horizons_checked"] = r.horizons_checked;
  j["min_feasibility_margin"] = r.min_feasibility_margin;
  j["min_clearance"] = r.min_clearance;
  j["compute_seconds_per_horizon"] = {{"mean", r.compute_mean}, {"max", r.compute_max}};
  j["compute_max_at"] = {{"seed", r.compute_max_seed}, {"boundary", r.compute_max_boundary}};
  j["horizons_over_delta"] = r.horizons_over_delta;
  j["fits_in_delta"] = r.compute_max <= p.mpc.delta;
  j["plans_total"] = r.plans_total;
  j["plans_not_converged"] = r.plans_not_converged;
  j["threads"] = p.mpc.threads;
  j["cover_setup_seconds"] = r.cover_setup_seconds;
  j["max_perturbation"] = r.max_perturbation;
  j["perturbation_bound_exceeded"] = r.perturbation_bound_exceeded;
  j["final_distance_to_goal"] = {{"mean", r.mean_final_distance_to_goal},
                                 {"max", r.max_final_distance_to_goal}};
  j["incomplete_runs"] = r.incomplete_runs;
  if (!r.first_incomplete.empty()) j["first_incomplete"] = r.first_incomplete;
  j["wall_seconds"] = r.wall_seconds;
  return j;
}

void PrintReport(const json& j) {
  std::cout.precision(6);
  const auto d = [&j](const char* k) { return j[k].get<double>(); };
  std::cout << j["example"].get<std::string>() << ": n = " << j["dim"] << " (obstacles in R^"
            << j["position_dim"] << "), policy " << j["policy"].get<std::string>() << "\n"
            << "  " << j["runs"] << " runs x " << j["horizons_per_run"]
            << " horizons, g random admissible with |g| <= " << d("true_mu")
            << " (controller told mu = " << d("mu") << "), seeds " << j["seeds"]["first"] << ".."
            << j["seeds"]["last"] << "\n"
            << "  eps = " << d("eps") << ", delta = " << d("delta")
            << ", T = " << d("prediction_horizon") << ", L = " << d("L") << " ("
            << j["L_kind"].get<std::string>() << "; sampled check "
            << j["L_check"]["value"].get<double>() << ", " << j["L_check"]["samples"]
            << " samples)\n"
            << "  one-sided rate l = " << j["rates"]["l"].get<double>() << " ("
            << j["rates"]["l_kind"].get<std::string>()
            << "): R* = " << j["rates"]["bound_l"].get<double>() << " and N = " << j["rates"]["N_l"]
            << ", against R* = " << j["rates"]["bound_L"].get<double>()
            << " and N = " << j["rates"]["N_L"]
            << " at L (fewest certified counts, no refinement)\n"
            << "  cover of the mouth: " << j["lattice"].get<std::string>() << " "
            << j["cover"].get<std::string>() << " (" << j["cover_method"].get<std::string>()
            << "), N = " << j["n_centers"] << " (first mouth " << j["n_centers_first"] << "), "
            << j["cover_certificate"].get<std::string>() << "\n"
            << "  chosen centre at most " << d("max_chosen_distance") << " from the state (eps "
            << d("eps") << "); off the mouth's centre on " << j["off_center_choices"] << " of "
            << j["covered_boundaries"] << " covered boundaries\n"
            << "  max boundary deviation " << d("max_boundary_deviation")
            << " <= bound R* = " << d("bound") << ": "
            << (j["deviation_within_bound"].get<bool>() ? "yes" : "NO") << "; violations "
            << j["violations"] << "\n"
            << "  collisions " << j["collisions"]
            << " (in horizons that passed the Sec. III-C check: "
            << j["collisions_in_feasible_horizons"] << "); infeasible horizons "
            << j["infeasible_horizons"] << " of " << j["horizons_checked"] << "; min margin "
            << d("min_feasibility_margin") << ", min clearance " << d("min_clearance") << "\n"
            << "  compute of the N plans per horizon: mean "
            << j["compute_seconds_per_horizon"]["mean"].get<double>() << " s, max "
            << j["compute_seconds_per_horizon"]["max"].get<double>() << " s against delta "
            << d("delta") << ": " << (j["fits_in_delta"].get<bool>() ? "fits" : "does NOT fit")
            << " (" << j["horizons_over_delta"] << " horizons over); plans not converged "
            << j["plans_not_converged"] << " of " << j["plans_total"] << "\n"
            << "  final distance to the goal: mean "
            << j["final_distance_to_goal"]["mean"].get<double>() << ", max "
            << j["final_distance_to_goal"]["max"].get<double>() << "; wall " << d("wall_seconds")
            << " s\n";
}

void PrintSection4(const json& j, const std::string& optimistic_brief) {
  const json& f = j["feasibility"];
  const json& c = j["clf"];
  const json& o = j["optimistic"];
  std::cout << "  Sec. IV, run 0 (seed " << f["run"]["seed"] << "), in position space:\n"
            << "    Definition 2 margins: nominal " << f["nominal"]["margin"].get<double>() << " ("
            << f["nominal"]["nearest"].get<std::string>() << "), tube "
            << f["tube"]["margin"].get<double>() << " (horizon " << f["tube"]["horizon"]
            << "), true " << f["true"]["margin"].get<double>() << " ("
            << f["true"]["nearest"].get<std::string>() << ")\n"
            << "    robust CLF (10), " << c["kind"].get<std::string>()
            << ", V = " << c["V"].get<std::string>() << ", q = " << c["q"].get<std::string>()
            << ": " << (c["holds"].get<bool>() ? "holds" : "fails")
            << "; worst c = " << c["worst"].get<double>() << " at " << c["worst_state"].dump()
            << ", " << c["samples"] << " samples (seed " << c["seed"] << "), " << c["failing"]
            << " failing (" << 100.0 * c["failing_fraction"].get<double>() << " %)\n"
            << (c.contains("near_goal")
                    ? "      near the goal (" + c["near_goal"]["set"].get<std::string>() +
                          "): worst c = " + std::to_string(c["near_goal"]["worst"].get<double>()) +
                          ", " + std::to_string(c["near_goal"]["failing"].get<long long>()) +
                          " of " + std::to_string(c["near_goal"]["samples"].get<long long>()) +
                          " failing\n"
                    : std::string())
            << "      along the true trajectory of run 0: worst c = "
            << c["along_run0"]["worst"].get<double>()
            << " at t = " << c["along_run0"]["time"].get<double>() << ", "
            << c["along_run0"]["failing"] << " of " << c["along_run0"]["points"]
            << " states with c > 0\n"
            << "    optimistic cost (11) over T = " << o["horizon"].get<double>()
            << " s: " << optimistic_brief << "\n";
}

int ExitCode(const json& j) {
  const bool ok = j["violations"].get<int>() == 0 && j["deviation_within_bound"].get<bool>() &&
                  j["collisions_in_feasible_horizons"].get<int>() == 0 &&
                  j["L_check"]["agrees"].get<bool>() && j["incomplete_runs"].get<int>() == 0;
  return ok ? 0 : 1;
}

int Main(const std::string& program, CLI::App& app, int argc, char** argv,
         const std::function<int()>& body) {
  // Help shows every option's default: the value its variable holds now,
  // before parsing (a required option has none to show).
  for (CLI::Option* o : app.get_options()) {
    if (!o->get_required() && o->get_default_str().empty()) o->capture_default_str();
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }
  try {
    const int code = body();
    // A result that could not be written (a full disk, a closed pipe) must
    // not exit 0.
    errno = 0;
    std::cout.flush();
    if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
      const int err = errno;
      std::cerr << program << ": cannot write standard output"
                << (err != 0 ? std::string(": ") + std::strerror(err) : std::string()) << "\n";
      return code != 0 ? code : 1;
    }
    return code;
  } catch (const InvalidArgumentError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  } catch (const DataFileError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace spherecover::examples
