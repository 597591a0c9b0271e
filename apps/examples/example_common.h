// Copyright 2026 The spherecover Authors.
// Shared glue of the examples beyond two dimensions (apps/examples/): a
// Monte Carlo of the robust cover MPC (Sec. III of the paper) over random
// admissible perturbations g with |g| <= mu (6), the Sec. III-C feasibility
// check of every applied plan, projected onto the position space where the
// obstacles live, and the JSON report. Private to apps/examples.
#ifndef SPHERECOVER_APPS_EXAMPLES_EXAMPLE_COMMON_H_
#define SPHERECOVER_APPS_EXAMPLES_EXAMPLE_COMMON_H_

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/lipschitz.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::examples {

// The projection of the state onto the position coordinates, where the
// obstacles of a SphereWorld live. It is 1-Lipschitz (a coordinate
// projection), so a tube ball B(xhat, R) of the full state projects into
// the ball B(P xhat, R) of the position space: a tube that is feasible in
// position space is feasible for the full state.
struct PositionProjection {
  std::vector<int> coords;  // indices into the state, in order
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const;
};

// The plan with its states replaced by their projections (times, inputs,
// horizon unchanged). This is the adapter that lets CheckTubeFeasibility
// (tube.h) check a plan of the full state against a world of positions.
//
// Why CheckTubeFeasibility's between-knot bounds stay valid for the
// projected knots: it bounds the motion between knots from the chord and a
// speed bound V with the Lipschitz constant L of the full nominal field F.
// With P the projection, |P F(x) - P F(y)| <= |F(x) - F(y)| <= L |x - y|,
// and |x - y| <= V |t - s| along the full trajectory, so the projected
// trajectory deviates from its chord by at most L V h^2 / 4 and moves at
// speed at most V, which are the two bounds the check uses, PROVIDED V
// bounds the speed of the FULL state. Callers therefore always pass an
// explicit TubeFeasibilityOptions::speed_bound for the full state (the
// chord-derived default would bound only the projected speed).
mpc::NominalPlan ProjectPlan(const mpc::NominalPlan& plan, const PositionProjection& projection);

// What the Monte Carlo runs: one controller, one start, one world.
struct MonteCarloProblem {
  std::string name;  // "unicycle", "double integrator"
  const mpc::NominalPolicy* policy = nullptr;
  mpc::RobustCoverMpcOptions mpc;  // cover_cache is set by RunMonteCarlo if null
  Eigen::VectorXd x0;
  const mpc::SphereWorld* world = nullptr;  // in position space
  PositionProjection projection;
  // A bound on the speed |xhat'| of the FULL nominal state on [0, delta],
  // given the applied plan's knots on [0, delta] (full state, times from 0).
  std::function<double(const mpc::NominalPlan& knots)> speed_bound;
  // Distance from the projected state to the goal, for the report.
  Eigen::VectorXd goal;  // in position space
};

struct MonteCarloOptions {
  int runs = 200;
  int horizons = 20;
  // Run i (0-based) uses RandomAdmissiblePerturbation(..., seed + i).
  std::uint64_t seed = 1;
  // The bound of the simulated g. Equal to the controller's mu for an
  // admissible Monte Carlo; larger to show that a violated assumption (6)
  // is reported.
  double true_mu = 0.0;
  // g's Lipschitz constant in x and its number of modes
  // (RandomAdmissiblePerturbation). Few modes give larger excursions of |g|
  // toward mu.
  double g_lipschitz = 1.0;
  int g_modes = 2;
  // Largest integrator step (s); the collision check looks at every step.
  double max_step = 0.01;
  // If set, receives the whole log of run 0 (seed `seed`), with its covers
  // (ClosedLoopOptions::log_covers), for --out and the Sec. IV checks.
  mpc::ClosedLoopResult* representative = nullptr;
};

struct MonteCarloResult {
  int runs = 0;
  int horizons_per_run = 0;
  int horizons_total = 0;  // boundaries reached over all runs
  std::uint64_t first_seed = 0, last_seed = 0;
  double true_mu = 0.0;
  int n_centers = 0;        // N of the steady-state mouth R*
  int n_centers_first = 0;  // N of the first mouth R1 (from eps0)
  std::string cover_method, certificate;
  double bound = 0.0;        // R* of (8)
  double first_bound = 0.0;  // R1
  double max_boundary_deviation = 0.0;
  double max_deviation_ratio = 0.0;  // max over boundaries of deviation / tube radius
  int violations = 0;
  int runs_with_violations = 0;
  // How much of the cover was used: the largest distance from the measured
  // state to its chosen centre (<= eps), and the boundaries (with a cover of
  // more than one ball) whose chosen centre is not the mouth's centre.
  double max_chosen_distance = 0.0;
  int off_center_choices = 0;
  int covered_boundaries = 0;
  // Horizons where the projected true trajectory left the free space.
  int collisions = 0;
  int collisions_in_feasible_horizons = 0;
  int infeasible_horizons = 0;  // Sec. III-C check failed on the applied plan
  int horizons_checked = 0;
  double min_feasibility_margin = 0.0;
  double min_clearance = 0.0;  // of the projected true trajectory
  double compute_mean = 0.0;   // per horizon, the N plans (wall, parallel)
  double compute_max = 0.0;
  std::uint64_t compute_max_seed = 0;  // where compute_max occurred
  int compute_max_boundary = 0;
  int horizons_over_delta = 0;
  int plans_total = 0;
  int plans_not_converged = 0;
  double cover_setup_seconds = 0.0;  // computing the covers (once, shared cache)
  double max_perturbation = 0.0;
  bool perturbation_bound_exceeded = false;
  double mean_final_distance_to_goal = 0.0;
  double max_final_distance_to_goal = 0.0;
  int incomplete_runs = 0;  // a simulation stopped early
  std::string first_incomplete;
  double wall_seconds = 0.0;
};

// Runs options.runs closed loops (RunClosedLoop, closed_loop.h) of one
// controller, sequentially; the controller's own thread pool solves the N
// plans of a horizon in parallel. Covers come from one CoverCache.
MonteCarloResult RunMonteCarlo(MonteCarloProblem problem, const MonteCarloOptions& options);

// The flags every example shares.
struct CommonArgs {
  int runs = 200;
  int horizons = 20;
  std::uint64_t seed = 1;
  bool json = false;
  int threads = 0;
  double true_mu = -1.0;  // < 0: the controller's mu
  int g_modes = 2;
  int lipschitz_samples = 2000;
  int clf_samples = 4000;  // of the robust CLF check (10)
  std::string out;         // --out DIR: logs of run 0 and figures
  bool force = false;      // replace files in --out that differ
  bool no_plots = false;   // --out without the figures
};
void AddCommonFlags(CLI::App& app, CommonArgs* args);

// --out DIR (as `spherecover paper-example --out`): the files an example
// writes there. `stem` names the report (<stem>.json) and the figures, which
// data/plots/examples.py draws (<stem>.{png,svg}, and for the unicycle
// <stem>_cover.{png,svg}).
std::vector<std::string> OutputFiles(const std::string& stem, bool plots);
// Before any work: refuses, naming --out and the file, an existing file of
// `files` in a.out without --force (so that a user's file is never replaced
// and nothing is written when the run would be refused). No-op without --out.
void CheckOutputs(const CommonArgs& a, const std::vector<std::string>& files);
// Writes the report and the logs of the representative run (CSV tables of
// closed_loop.h, closed_loop.json) atomically (WriteFileSafely: an existing
// file that differs is replaced only with --force), then draws the figures
// with Debian's /usr/bin/python3 (python3-matplotlib) unless --no-plots.
// Returns false if drawing failed (the logs are written regardless).
bool WriteOutputs(const CommonArgs& a, const std::string& stem, const nlohmann::json& report,
                  const mpc::ClosedLoopResult& representative);

// The report of the examples: the fields of docs/examples.md. `l` is the
// sampled one-sided rate of the same dynamics as L (lipschitz.h); the
// report's "rates" give the bound R* and the count N of its mouth at both
// rates (the controller runs at L), with l's closed form `l_exact` where
// the example derives one (NaN: none).
nlohmann::json ReportJson(const MonteCarloProblem& problem, const MonteCarloResult& r,
                          const mpc::LipschitzConstant& L, const mpc::LipschitzConstant& L_check,
                          const mpc::OneSidedLipschitzConstant& l, double l_exact,
                          const std::string& lattice, double eps);

// The readable report.
void PrintReport(const nlohmann::json& report);

// The Sec. IV lines of the readable report (feasibility, clf, optimistic
// of the report), with the optimistic comparison's brief report.
void PrintSection4(const nlohmann::json& report, const std::string& optimistic_brief);

// 0 when the run met its claims (no violation, deviation <= bound, no
// collision in a horizon whose feasibility check passed, the Lipschitz
// check agrees with the given L); 1 otherwise.
int ExitCode(const nlohmann::json& report);

// Runs `body` and maps exceptions to the exit codes of README.md.
int Main(const std::string& program, CLI::App& app, int argc, char** argv,
         const std::function<int()>& body);

}  // namespace spherecover::examples

#endif  // SPHERECOVER_APPS_EXAMPLES_EXAMPLE_COMMON_H_
