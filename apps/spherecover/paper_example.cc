// Copyright 2026 The spherecover Authors.
//
// `paper-example`: the paper's Sec. V end to end. A planar single
// integrator xdot = u + Delta in the unit disk with one obstacle of radius
// 0.1 at (0.2, 0.3), the navigation function of kappa = 2.3, u = -K grad
// phi with K = 0.01, Delta = 0.1 sin(x0 - x), mu = 0.1, L = 3 and
// delta = 0.1; eps = R1 so that the first tube mouth needs no cover.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/fewest_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/mpc/clf.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/feasibility.h"
#include "spherecover/mpc/lipschitz.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/optimistic.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::app {
namespace {

using nlohmann::json;
using namespace spherecover::mpc;

json Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

struct Config {
  std::string label;
  double K = 0.01;
  double kappa = 2.3;
  double mu = 0.1;
  double L = 3.0;
  std::string L_kind = "given";
  double delta = 0.1;
  int horizons = 100;
  RobustCoverMpcOptions::CoverKind cover = RobustCoverMpcOptions::CoverKind::kBest;
  double goal_radius = 0.0;  // stop when |x| < goal_radius (0: never)
  std::shared_ptr<CoverCache> cache;
};

struct Run {
  Config config;
  double eps = 0.0;
  double R1 = 0.0;
  double R2 = 0.0;
  ClosedLoopResult loop;
};

Run RunExample(const Config& c, const SphereWorld& world, const Eigen::VectorXd& x0) {
  Run run;
  run.config = c;
  run.R1 = TubeRadius(0.0, c.mu, c.L, c.delta);
  run.eps = run.R1;  // the paper: "Let eps = 0.0117, so that the first ball need not be covered"
  run.R2 = SteadyStateBound(run.eps, c.mu, c.L, c.delta);
  const System system = SingleIntegrator(2, c.mu);
  FeedbackPolicy policy(system, NavigationFeedbackLaw(world, c.kappa, c.K), c.delta / 20.0,
                        "u = -K grad phi");
  RobustCoverMpcOptions o;
  o.delta = c.delta;
  o.eps = run.eps;
  o.eps0 = 0.0;  // "the initial condition known exactly"
  o.lipschitz = c.L;
  o.lipschitz_kind = c.L_kind;
  o.cover = c.cover;
  o.lattice = "A2*";
  o.cover_cache = c.cache;
  RobustCoverMpc mpc(policy, o);
  ClosedLoopOptions lo;
  lo.horizons = c.horizons;
  if (c.goal_radius > 0)
    lo.stop = [r = c.goal_radius](const Eigen::VectorXd& x) { return x.norm() < r; };
  run.loop = RunClosedLoop(mpc, PaperPerturbation(x0, c.mu), x0, lo, &world);
  return run;
}

json RunJson(const Run& r) {
  const ClosedLoopResult& l = r.loop;
  json j;
  j["label"] = r.config.label;
  j["K"] = r.config.K;
  j["L"] = r.config.L;
  j["L_kind"] = r.config.L_kind;
  j["delta"] = r.config.delta;
  j["eps"] = r.eps;
  j["R1"] = r.R1;
  j["R2"] = r.R2;
  j["bound"] = l.steady_bound;
  j["cover"] = ToString(r.config.cover);
  j["horizons"] = static_cast<int>(l.boundaries.size());
  j["violations"] = l.violations;
  j["max_boundary_deviation"] = l.max_boundary_deviation;
  j["deviation_within_bound"] = l.max_boundary_deviation <= l.steady_bound && l.violations == 0;
  j["max_perturbation"] = l.max_perturbation;
  j["perturbation_bound_exceeded"] = l.perturbation_bound_exceeded;
  j["min_clearance"] = l.min_clearance;
  j["collisions"] = l.collisions;
  j["compute_seconds_per_horizon"] = {{"mean", l.mean_compute_seconds},
                                      {"max", l.max_compute_seconds}};
  j["horizons_over_delta"] = l.horizons_over_delta;
  j["cover_setup_seconds"] = l.setup_seconds;
  j["final_state"] = Vec(l.final_state);
  j["final_distance_to_goal"] = l.final_state.norm();
  j["termination"] = l.termination;
  json first = json::array();
  for (std::size_t k = 0; k < l.boundaries.size() && k < 2; ++k) {
    const BoundaryRecord& b = l.boundaries[k];
    first.push_back({{"k", b.k},
                     {"time", b.time},
                     {"predicted", Vec(b.predicted)},
                     {"measured", Vec(b.measured)},
                     {"tube_radius", b.tube_radius},
                     {"deviation", b.deviation},
                     {"n_centers", b.n_centers},
                     {"cover", b.cover_method},
                     {"chosen_center", b.chosen >= 0 ? Vec(b.chosen_center) : json(nullptr)},
                     {"chosen_distance", b.chosen_distance}});
  }
  j["first_boundaries"] = first;
  return j;
}

std::string Csv(const Run& r, const std::string& what) {
  const ClosedLoopTable table = what == "trajectory" ? ClosedLoopTable::kTrajectory
                                : what == "nominal"  ? ClosedLoopTable::kNominal
                                : what == "covers"   ? ClosedLoopTable::kCovers
                                                     : ClosedLoopTable::kBoundaries;
  return ClosedLoopCsv(r.loop, table);
}

// phi on a grid over the workspace, NaN outside the free space (for the
// contour plot of Fig. 3).
std::string PhiGrid(const SphereWorld& world, double kappa) {
  std::ostringstream os;
  os << std::setprecision(8) << "x,y,phi\n";
  const int n = 241;
  const double r = world.workspace_radius();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double p[2] = {world.workspace_center()[0] - r + 2 * r * j / (n - 1),
                           world.workspace_center()[1] - r + 2 * r * i / (n - 1)};
      const Eigen::Vector2d x(p[0], p[1]);
      os << p[0] << ',' << p[1] << ',';
      if (world.IsAdmissible(x, 1e-9))
        os << NavigationFunction(world, kappa, p);
      else
        os << "nan";
      os << '\n';
    }
  }
  return os.str();
}

// The initial guesses of the obstacle-aware OCP from x0: the straight
// segment to the goal if no obstacle's ring blocks it, else the two detours
// around the first obstacle that does (in order along the segment), through
// a waypoint beside its centre at (radius + ring + 0.05) on either side. The
// clearance penalty's Jacobian vanishes on a path through an obstacle's
// centre (ClearancePenaltyResidual, sphere_world.h), and from the paper's
// start x0 = (0.4, 0.6) = 2 c_1 the straight path passes through it
// exactly, so a local solver has to be told a side; each guess fixes one
// homotopy class, and the lower optimistic cost is kept. One blocking obstacle is
// all the paper's world has; with several, later ones are left to the
// penalty.
std::vector<std::pair<std::string, NominalPlan>> DetourGuesses(const SphereWorld& world,
                                                               const Eigen::VectorXd& x0,
                                                               double ring, double horizon,
                                                               int intervals,
                                                               const InputBounds& bounds) {
  const Eigen::VectorXd goal = world.goal();
  const Eigen::VectorXd d = goal - x0;
  const double len = d.norm();
  int blocking = -1;
  double first = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < world.obstacles().size() && len > 0; ++i) {
    const Sphere& o = world.obstacles()[i];
    const double a = std::clamp((o.center - x0).dot(d) / (len * len), 0.0, 1.0);
    if ((x0 + a * d - o.center).norm() < o.radius + ring && a < first) {
      first = a;
      blocking = static_cast<int>(i);
    }
  }
  std::vector<std::pair<std::string, NominalPlan>> out;
  if (blocking < 0 || x0.size() != 2) {
    out.emplace_back("straight", VelocityPolylineGuess(x0, {goal}, horizon, intervals, bounds));
    return out;
  }
  const Sphere& o = world.obstacles()[static_cast<std::size_t>(blocking)];
  const Eigen::Vector2d left(-d[1] / len, d[0] / len);  // d turned by +90 degrees
  for (const auto& [name, side] : {std::pair<const char*, double>{"left", 1.0}, {"right", -1.0}}) {
    const Eigen::VectorXd via = o.center + side * (o.radius + ring + 0.05) * Eigen::VectorXd(left);
    out.emplace_back(name, VelocityPolylineGuess(x0, {via, goal}, horizon, intervals, bounds));
  }
  return out;
}

json SummaryJson(const OcpSummary& s) {
  return json{{"termination", ToString(s.termination)},
              {"converged", s.termination == OcpSummary::Termination::kConverged},
              {"rounds", s.outer_iterations},
              {"iterations", s.iterations},
              {"max_defect", s.max_defect},
              {"seconds", s.solve_seconds},
              {"warm_started", s.warm_started}};
}

json DecreaseJson(const DecreaseCheck& c) {
  return json{{"decreasing", c.decreasing},
              {"max_increase", c.max_increase},
              {"max_increase_time", c.max_increase_time},
              {"max_above_start", c.max_above_start},
              {"start", c.start_value},
              {"end", c.end_value},
              {"points", c.points}};
}

}  // namespace

void RegisterMpcCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners) {
  auto* sub = app.add_subcommand(
      "paper-example", "The paper's Sec. V end to end: tubes, covers, closed loop, figures");
  struct Args {
    std::string out;
    bool json = false, force = false, no_plots = false;
    int horizons = 100;
    int lipschitz_samples = 4000;
    double variant_gain = 0.5, variant_margin = 0.02, goal_radius = 0.05;
    double obstacle_ring = 0.1, obstacle_weight = 10.0;
    int variant_horizons = 20000;
    std::vector<double> start{0.4, 0.6};  // from start_text when given
    std::string start_text;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--out", a->out,
                  "Write JSON, CSV logs and figures (PNG, SVG) into this directory");
  sub->add_flag("--force", a->force, "Replace files in --out that differ");
  sub->add_flag("--json", a->json, "Print JSON");
  sub->add_flag("--no-plots", a->no_plots, "Do not draw the figures");
  sub->add_option("--horizons", a->horizons, "Control horizons to run (>= 2)")
      ->check(CLI::Range(2, 100000));
  // Read as text: CLI11's own splitting drops empty items ("0.4,,0.6").
  sub->add_option("--start", a->start_text,
                  "Start state x0 (2 comma-separated numbers; default 0.4,0.6)");
  sub->add_option("--lipschitz-samples", a->lipschitz_samples, "Samples of the Lipschitz estimate")
      ->check(CLI::Range(1, 10'000'000));
  sub->add_option("--variant-gain", a->variant_gain, "Gain K of the variant that reaches the goal")
      ->check(FinitePositive());
  sub->add_option("--variant-margin", a->variant_margin,
                  "Clearance from the obstacles assumed by the variant's Lipschitz estimate")
      ->check(FiniteNonNegative());
  sub->add_option("--variant-horizons", a->variant_horizons, "Most horizons of the variant")
      ->check(CLI::Range(1, 10'000'000));
  sub->add_option("--goal-radius", a->goal_radius,
                  "The variant stops inside this distance of the goal")
      ->check(FinitePositive());
  sub->add_option("--obstacle-ring", a->obstacle_ring,
                  "Clearance s below which the Sec. IV obstacle-aware OCP pays its penalty")
      ->check(FinitePositive());
  sub->add_option("--obstacle-weight", a->obstacle_weight,
                  "Weight w of the Sec. IV obstacle-aware OCP's clearance penalty")
      ->check(FinitePositive());
  runners->emplace_back(sub, [a]() {
    if (!a->start_text.empty()) a->start = ParseVector("--start", a->start_text);
    if (a->start.size() != 2) {
      std::ostringstream os;
      os << "--start: need 2 numbers, got " << a->start.size();
      throw InvalidArgumentError(os.str());
    }
    // The files --out DIR receives, checked before the computation so that
    // a user's file is never replaced without --force and nothing is
    // written when the run would be refused.
    std::vector<std::string> outputs;
    for (const std::string what : {"trajectory", "nominal", "boundaries", "covers"}) {
      outputs.push_back(what + ".csv");
      outputs.push_back("paper_placement_" + what + ".csv");
    }
    for (const char* f :
         {"variant_boundaries.csv", "phi_grid.csv", "paper_example.json", "closed_loop.json"})
      outputs.push_back(f);
    if (!a->no_plots) {
      for (const char* f : {"fig3.png", "fig3.svg", "fig4.png", "fig4.svg"}) outputs.push_back(f);
    }
    if (!a->out.empty()) CheckOutputDirectory(a->out, outputs, a->force);
    const SphereWorld world = SphereWorld::PaperExample();
    const Eigen::Vector2d x0(a->start[0], a->start[1]);
    if (!world.IsAdmissible(x0)) {
      std::ostringstream os;
      os << "--start: (" << x0[0] << ", " << x0[1] << ") is not in the free space";
      throw InvalidArgumentError(os.str());
    }
    json out;
    // The paper's numbers (Sec. V): R1 = 0.0117, R2 = 0.0275, N = 13.
    Config paper;
    paper.label = "paper: K = 0.01, L = 3 (the paper's), delta = 0.1";
    paper.cover = RobustCoverMpcOptions::CoverKind::kRefined;  // in 2-D the fewest
    paper.horizons = a->horizons;
    const double R1 = TubeRadius(0.0, paper.mu, paper.L, paper.delta);
    const double eps = R1;
    const double R2 = SteadyStateBound(eps, paper.mu, paper.L, paper.delta);
    out["R1"] = R1;
    out["R2"] = R2;
    out["eps"] = eps;
    out["bound"] = R2;
    out["paper"] = {{"R1", 0.0117}, {"R2", 0.0275}, {"N", 13},  {"L", 3.0},
                    {"K", 0.01},    {"delta", 0.1}, {"mu", 0.1}};
    out["start"] = Vec(x0);
    {
      json obstacles = json::array();
      for (const Sphere& o : world.obstacles())
        obstacles.push_back({{"center", Vec(o.center)}, {"radius", o.radius}});
      out["world"] = {{"workspace_center", Vec(world.workspace_center())},
                      {"workspace_radius", world.workspace_radius()},
                      {"obstacles", obstacles},
                      {"goal", Vec(world.goal())},
                      {"kappa", paper.kappa}};
    }

    // The three covers of the second mouth B(0, R2) at eps (computed at
    // R2 / eps and shared with the controllers below).
    paper.cache = std::make_shared<CoverCache>();
    using Kind = RobustCoverMpcOptions::CoverKind;
    const BallCover c_centered = paper.cache->Get(2, R2 / eps, Kind::kCentered, "A2*", 1)->cover;
    const BallCover c_optimized = paper.cache->Get(2, R2 / eps, Kind::kOptimized, "A2*", 1)->cover;
    const BallCover c_refined = paper.cache->Get(2, R2 / eps, Kind::kRefined, "A2*", 1)->cover;
    out["N_paper_placement"] = c_centered.count();
    out["N_optimized"] = c_optimized.count();
    out["N_refined"] = c_refined.count();
    // The cached covers are of B(0, R2 / eps) at 1; the gap scales by eps.
    auto cert = [eps](const BallCover& c) {
      return json{{"kind", ToString(c.certificate.kind)},
                  {"covered", c.certificate.covered},
                  {"max_gap", c.certificate.max_gap * eps},
                  {"n_centers", c.count()}};
    };
    out["covers"] = {{"paper_placement", cert(c_centered)},
                     {"optimized", cert(c_optimized)},
                     {"refined", cert(c_refined)}};

    // Our own Lipschitz estimate of u = -K grad phi, at several margins
    // from the obstacles: grad phi's Hessian blows up at the boundary, so L
    // is a property of how close the tubes may come.
    const System system = SingleIntegrator(2, paper.mu);
    FeedbackPolicy law(system, NavigationFeedbackLaw(world, paper.kappa, paper.K), 1e-3);
    json lips = json::array();
    // For the same margins, the one-sided rate l of the same closed loop
    // (tube.h): the tube of Theorem 1 may grow at l <= L, and the bound R*
    // and the count N of its mouth follow from either rate. N is the
    // fewest certified count without the refinement (lattice clips and
    // shells, fewest_cover.h), which is cheap for both.
    json rates = json::array();
    FewestCoverOptions counts;
    counts.refine = false;
    counts.lattice.placement = LatticeCoverOptions::Placement::kOptimized;
    auto n_for = [&](double bound) {
      Ball mouth;
      mouth.center = Eigen::VectorXd::Zero(2);
      mouth.radius = bound / eps;
      return CountFewestCover(mouth, 1.0, Catalog::Default(), counts).best().count;
    };
    for (double margin : {0.0, 0.01, 0.02, 0.05}) {
      const LipschitzConstant l =
          EstimateLipschitz(law.ClosedLoop(), world, margin, a->lipschitz_samples, 1);
      lips.push_back({{"margin", margin},
                      {"value", l.value},
                      {"kind", ToString(l.kind)},
                      {"samples", l.samples},
                      {"argmax", Vec(l.argmax)}});
      const OneSidedLipschitzConstant o =
          EstimateOneSidedLipschitz(law.ClosedLoop(), world, margin, a->lipschitz_samples, 1);
      const double bound_L = SteadyStateBound(eps, paper.mu, l.value, paper.delta);
      const double bound_l = SteadyStateBound(eps, paper.mu, o.value, paper.delta);
      rates.push_back({{"margin", margin},
                       {"L", l.value},
                       {"l", o.value},
                       {"bound_L", bound_L},
                       {"bound_l", bound_l},
                       {"N_L", n_for(bound_L)},
                       {"N_l", n_for(bound_l)}});
    }
    out["L_estimated"] = lips;
    out["rates"] = rates;

    // The closed loop with the best cover (fewest policies a horizon) and
    // with the paper's own placement.
    const Run best = RunExample(paper, world, x0);
    Config paper_placement = paper;
    paper_placement.cover = RobustCoverMpcOptions::CoverKind::kCentered;
    paper_placement.label = "paper, centred hexagonal cover (Fig. 4)";
    const Run centred = RunExample(paper_placement, world, x0);
    out["closed_loop"] = RunJson(best);
    out["closed_loop_paper_placement"] = RunJson(centred);
    out["horizons"] = static_cast<int>(best.loop.boundaries.size());
    out["violations"] = best.loop.violations;
    out["max_boundary_deviation"] = best.loop.max_boundary_deviation;
    out["compute_seconds_per_horizon"] = best.loop.mean_compute_seconds;
    out["compute_seconds_per_horizon_max"] = best.loop.max_compute_seconds;
    out["N_used"] = best.loop.boundaries.size() > 1 ? best.loop.boundaries[1].n_centers : 0;
    out["L_paper"] = paper.L;

    // The variant that reaches the goal. With K = 0.01 the drift -K grad phi
    // is slower than the perturbation's pull back to x0, so the robot
    // settles near its start. A gain a times larger moves a times faster;
    // its closed loop has its own Lipschitz constant (estimated here at a
    // stated margin from the obstacles, since the Hessian of phi grows
    // without bound at the boundary), and delta is chosen so that L delta
    // equals the paper's 0.3: the tubes then have the same R2 / eps = 2.35
    // and the same covers, at a shorter horizon.
    Config fast;
    fast.K = a->variant_gain;
    fast.kappa = paper.kappa;
    fast.mu = paper.mu;
    fast.cache = paper.cache;
    fast.cover = paper.cover;
    {
      FeedbackPolicy flaw(system, NavigationFeedbackLaw(world, fast.kappa, fast.K), 1e-3);
      const LipschitzConstant l =
          EstimateLipschitz(flaw.ClosedLoop(), world, a->variant_margin, a->lipschitz_samples, 1);
      fast.L = l.value;
      fast.L_kind = "estimated";
    }
    fast.delta = paper.L * paper.delta / fast.L;
    fast.horizons = a->variant_horizons;
    fast.goal_radius = a->goal_radius;
    {
      std::ostringstream label;
      label << "variant: K = " << fast.K << ", L estimated at margin " << a->variant_margin
            << ", delta = 0.3 / L";
      fast.label = label.str();
    }
    const Run variant = RunExample(fast, world, x0);
    json vj = RunJson(variant);
    vj["L_margin"] = a->variant_margin;
    vj["goal_radius"] = a->goal_radius;
    vj["reached_goal_neighbourhood"] = variant.loop.final_state.norm() < a->goal_radius;
    vj["min_clearance_respects_L_margin"] = variant.loop.min_clearance >= a->variant_margin;
    out["variant"] = vj;

    // Sec. IV (issue 7): feasibility (Definition 2), the robust CLF
    // condition (10) and the optimistic cost (11), by the library's checks.
    {
      // Definition 2 for the closed loop with the best cover: the applied
      // nominal plans, every tube ball (Sec. III-C) and the true trajectory.
      const ClosedLoopFeasibility f =
          CheckClosedLoopFeasibility(best.loop, world, paper.delta, eps, 0.0, paper.mu, paper.L);
      auto margin = [](const FeasibilityMargin& m) {
        return json{{"margin", m.margin},
                    {"feasible", m.feasible},
                    {"nearest", m.nearest < 0 ? std::string("workspace boundary")
                                              : "obstacle " + std::to_string(m.nearest)},
                    {"where", Vec(m.where)},
                    {"time", m.time},
                    {"obstacle_margin", m.obstacle_margin},
                    {"boundary_margin", m.boundary_margin},
                    {"points", m.points}};
      };
      out["feasibility_margin"] =
          std::min({f.nominal.margin, f.true_trajectory.margin, f.tube.margin});
      out["feasibility"] = {{"nominal", margin(f.nominal)},
                            {"true", margin(f.true_trajectory)},
                            {"tube",
                             {{"margin", f.tube.margin},
                              {"horizon", f.tube_horizon},
                              {"time_in_horizon", f.tube.time},
                              {"infeasible_tubes", f.infeasible_tubes},
                              {"horizons", f.horizons}}}};
      // (10) with V = phi, f = u in the box |u_j| <= 1, mu = 0.1 and
      // q = 0.1 phi(x), over the free space; the saddle of phi found
      // numerically, then excluded (Sec. II-A).
      InputBounds box;
      box.lower = Eigen::VectorXd::Constant(2, -1.0);
      box.upper = Eigen::VectorXd::Constant(2, 1.0);
      const System boxed("single integrator, |u_j| <= 1", 2, 2, system.map(), paper.mu, box);
      const DifferentiableMap V = NavigationFunctionMap(world, paper.kappa);
      const DifferentiableMap q = StateOnlyCost(V, 2, 0.1);
      const std::vector<CriticalPoint> saddles =
          FindCriticalPoints(V, NavigationGradientMap(world, paper.kappa), world);
      ClfCheckOptions co;
      const ClfCheck whole = CheckRobustClf(boxed, V, q, world, co);
      const double excluded_radius = 0.05;
      for (const CriticalPoint& c : saddles) co.excluded.push_back(Sphere{c.x, excluded_radius});
      const ClfCheck clf = CheckRobustClf(boxed, V, q, world, co);
      out["clf_worst"] = clf.worst;
      out["clf_samples"] = clf.samples;
      json crit = json::array();
      for (const CriticalPoint& c : saddles)
        crit.push_back(
            {{"x", Vec(c.x)}, {"phi", c.value}, {"negative_eigenvalues", c.negative_eigenvalues}});
      out["clf"] = {{"kind", clf.kind},
                    {"V", "phi"},
                    {"q", "0.1 phi(x)"},
                    {"input_box", 1.0},
                    {"mu", paper.mu},
                    {"critical_points", crit},
                    {"excluded_radius", excluded_radius},
                    {"holds", clf.holds},
                    {"worst_state", Vec(clf.worst_state)},
                    {"seed", clf.seed},
                    {"without_exclusion",
                     {{"worst", whole.worst},
                      {"worst_state", Vec(whole.worst_state)},
                      {"holds", whole.holds},
                      {"failing", whole.failing},
                      {"failing_lower", Vec(whole.failing_lower)},
                      {"failing_upper", Vec(whole.failing_upper)},
                      {"failing_centroid", Vec(whole.failing_centroid)},
                      {"failing_radius", whole.failing_radius}}}};
      // (11) with the OCP of docs/mpc.md (T = 1 s, ten intervals, q = 0.1
      // |u|^2, V = phi only as terminal cost, |u_j| <= 1), g a second input in
      // the inscribed box. Kept as the contrast: its plans run through the
      // obstacle, so Lemma 1's premise is not met.
      OcpOptions oo;
      oo.horizon = 1.0;
      oo.intervals = 10;
      oo.input_weight = Eigen::Vector2d::Constant(0.1);
      oo.terminal_cost = V;
      const OptimisticComparison terminal_only =
          CompareOptimisticCost(boxed, oo, x0, oo.horizon, PaperPerturbation(x0, paper.mu),
                                OptimisticSet::kInscribedBox, &world);
      out["optimistic_terminal_only"] = {
          {"ocp",
           "q = 0.1 |u|^2, V = phi terminal only (the obstacles are not in the running cost)"},
          {"set", ToString(terminal_only.set)},
          {"optimistic_cost", terminal_only.optimistic_cost},
          {"nominal_cost", terminal_only.nominal_cost},
          {"true_cost", terminal_only.true_cost},
          {"optimistic_converged", terminal_only.optimistic_plan.converged},
          {"lemma1_optimistic_feasible", terminal_only.optimistic_feasibility.feasible},
          {"optimistic_margin", terminal_only.optimistic_feasibility.margin},
          {"nominal_margin", terminal_only.nominal_feasibility.margin},
          {"true_margin", terminal_only.true_feasibility.margin}};

      // The obstacle-aware OCP: the same horizon, bounds and q = 0.1 |u|^2,
      // plus the clearance penalty w sum_i max(0, s - d_i)^2 in the running
      // cost (ClearancePenaltyResidual) and phi as terminal cost through the
      // full-rank radial residual (ocp.h). s = 0.1 and w = 10 were chosen by
      // a sweep (docs/mpc.md, Sec. IV): with s = 0.1 phi decreases along the
      // whole plan; with s = 0.05 the plan is feasible but phi rises briefly
      // beside the obstacle, and phi in the running cost as well made the
      // optimistic plan cut into the obstacle. Each detour guess is solved and
      // the lower optimistic cost is kept; the cold start (u = 0) is reported
      // beside it.
      OcpOptions ao;
      ao.horizon = 1.0;
      ao.intervals = 10;
      ao.running_residual = StackedRunningResidual(
          {ClearancePenaltyResidual(world, a->obstacle_ring, a->obstacle_weight)}, 2,
          Eigen::Vector2d::Constant(0.1));
      ao.terminal_residual = RadialResidual(V, world.goal());
      ao.warm_shift = 0.0;  // the guesses start at x0
      // Ceres tolerances of 1e-10 instead of the library's 1e-12 (still far
      // below Ceres' defaults): the optimistic solve from the right detour
      // took 255 iterations at 1e-12 and 48 at 1e-10, the left one 51 and
      // 38, at the same costs (measured; the nominal solves 24 and 19).
      ao.function_tolerance = ao.gradient_tolerance = ao.parameter_tolerance = 1e-10;
      const auto guesses =
          DetourGuesses(world, x0, a->obstacle_ring, ao.horizon, ao.intervals, box);
      json candidates = json::array();
      std::size_t best_index = 0;
      std::vector<OptimisticComparison> solved;
      for (std::size_t i = 0; i < guesses.size(); ++i) {
        solved.push_back(
            CompareOptimisticCost(boxed, ao, x0, ao.horizon, PaperPerturbation(x0, paper.mu),
                                  OptimisticSet::kInscribedBox, &world, &guesses[i].second));
        const OptimisticComparison& c = solved.back();
        candidates.push_back({{"guess", guesses[i].first},
                              {"nominal_cost", c.nominal_cost},
                              {"nominal_converged", c.nominal_plan.converged},
                              {"nominal_margin", c.nominal_feasibility.margin},
                              {"optimistic_cost", c.optimistic_cost},
                              {"optimistic_converged", c.optimistic_plan.converged},
                              {"optimistic_margin", c.optimistic_feasibility.margin},
                              {"nominal_iterations", c.nominal_summary.iterations},
                              {"optimistic_iterations", c.optimistic_summary.iterations}});
        // J~*_T of (11) is an infimum, so of the local optima the lowest
        // converged optimistic cost is kept (each candidate's own nominal cost
        // is reported beside it; the optimistic solve starts from it).
        const OptimisticComparison& b = solved[best_index];
        const auto ok = [](const OptimisticComparison& x) {
          return x.nominal_plan.converged && x.optimistic_plan.converged;
        };
        if (i > 0 && ok(c) && (!ok(b) || c.optimistic_cost < b.optimistic_cost)) best_index = i;
      }
      const OptimisticComparison& oc = solved[best_index];
      OcpSummary cold;
      const NominalPlan cold_plan = OcpPolicy(boxed, ao).Solve(x0, ao.horizon, nullptr, &cold);
      const DecreaseCheck v_nominal = CheckDecreaseAlong(oc.nominal_plan, V);
      const DecreaseCheck v_optimistic = CheckDecreaseAlong(oc.optimistic_plan, V);
      out["optimistic_cost"] = oc.optimistic_cost;
      out["optimistic"] = {
          {"ocp",
           {{"running_cost",
             "0.1 |u|^2 + w sum_i max(0, s - d_i(x))^2 (d_i: clearance to obstacle i / the "
             "workspace boundary)"},
            {"terminal_cost", "phi (radial residual)"},
            {"ring", a->obstacle_ring},
            {"weight", a->obstacle_weight},
            {"horizon", ao.horizon},
            {"intervals", ao.intervals},
            {"input_box", 1.0}}},
          {"guess", guesses[best_index].first},
          {"candidates", candidates},
          {"set", ToString(oc.set)},
          {"optimistic_cost", oc.optimistic_cost},
          {"nominal_cost", oc.nominal_cost},
          {"true_cost", oc.true_cost},
          {"optimistic_not_above_nominal", oc.optimistic_cost <= oc.nominal_cost},
          {"max_uncertainty", oc.max_uncertainty},
          {"optimistic_converged", oc.optimistic_plan.converged},
          {"nominal_solve", SummaryJson(oc.nominal_summary)},
          {"optimistic_solve", SummaryJson(oc.optimistic_summary)},
          {"cold_start",
           {{"solve", SummaryJson(cold)},
            {"cost", cold.cost},
            {"margin", CheckTrajectoryFeasibility(cold_plan, world).margin}}},
          {"lemma1_optimistic_feasible", oc.optimistic_feasibility.feasible},
          {"optimistic_margin", oc.optimistic_feasibility.margin},
          {"nominal_margin", oc.nominal_feasibility.margin},
          {"true_margin", oc.true_feasibility.margin},
          {"true_feasible", oc.true_feasibility.feasible},
          {"lemma1_premise_V_decreasing", v_optimistic.decreasing},
          {"V_along_optimistic", DecreaseJson(v_optimistic)},
          {"V_along_nominal", DecreaseJson(v_nominal)},
          {"optimistic_states",
           [&] {
             json st = json::array();
             for (const Eigen::VectorXd& x : oc.optimistic_plan.states) st.push_back(Vec(x));
             return st;
           }()},
          {"nominal_states", [&] {
             json st = json::array();
             for (const Eigen::VectorXd& x : oc.nominal_plan.states) st.push_back(Vec(x));
             return st;
           }()}};
      if (!a->json)
        std::cout << "paper-example Sec. IV:\n  " << f.BriefReport() << "\n  "
                  << whole.BriefReport() << "\n  saddle excluded: " << clf.BriefReport()
                  << "\n  terminal-only OCP: " << terminal_only.BriefReport()
                  << "\n  obstacle-aware OCP (" << guesses[best_index].first
                  << " detour): " << oc.BriefReport() << "\n    nominal "
                  << oc.nominal_summary.BriefReport() << "\n    optimistic "
                  << oc.optimistic_summary.BriefReport()
                  << "\n    along the optimistic plan: " << v_optimistic.BriefReport() << "\n";
    }

    std::cout.precision(6);
    if (!a->json) {
      std::cout << "paper-example (Sec. V): start (" << x0[0] << ", " << x0[1] << ")\n"
                << "  R1 = " << R1 << " (paper 0.0117), eps = R1, R2 = " << R2
                << " (paper 0.0275)\n"
                << "  covers of the mouth B(p, R2) by balls of radius eps:\n"
                << "    centred hexagonal (paper's Fig. 4): " << c_centered.count()
                << " (paper 13), " << ToString(c_centered.certificate.kind) << "\n"
                << "    optimised hexagonal placement:      " << c_optimized.count() << ", "
                << ToString(c_optimized.certificate.kind) << "\n"
                << "    refined (Ceres):                    " << c_refined.count() << ", "
                << ToString(c_refined.certificate.kind) << ", gap "
                << c_refined.certificate.max_gap * eps << " <= eps\n";
      for (const auto& l : lips)
        std::cout << "  L estimated at margin " << l["margin"].get<double>() << ": "
                  << l["value"].get<double>() << " (" << l["samples"].get<long long>()
                  << " samples; paper L = 3)\n";
      std::cout << "  the bound R* and N (lattice or shell, no refinement) at the rate L and at "
                   "the one-sided l:\n";
      for (const auto& r : rates)
        std::cout << "    margin " << r["margin"].get<double>() << ": L = " << r["L"].get<double>()
                  << " -> R* = " << r["bound_L"].get<double>()
                  << ", N = " << r["N_L"].get<long long>() << "; l = " << r["l"].get<double>()
                  << " -> R* = " << r["bound_l"].get<double>()
                  << ", N = " << r["N_l"].get<long long>() << "\n";
      for (const Run* r : {&best, &centred, &variant}) {
        const ClosedLoopResult& l = r->loop;
        std::cout << "  closed loop, " << r->config.label << ", cover " << ToString(r->config.cover)
                  << ":\n"
                  << "    " << l.boundaries.size() << " horizons, max boundary deviation "
                  << l.max_boundary_deviation << " <= bound " << l.steady_bound << ": "
                  << (l.max_boundary_deviation <= l.steady_bound ? "yes" : "NO") << ", violations "
                  << l.violations << ", collisions " << l.collisions << "\n"
                  << "    final state (" << l.final_state[0] << ", " << l.final_state[1]
                  << "), |x| = " << l.final_state.norm() << "; compute per horizon mean "
                  << l.mean_compute_seconds << " s, max " << l.max_compute_seconds << " s (delta "
                  << r->config.delta << ")\n";
      }
    }
    if (!a->out.empty()) {
      namespace fs = std::filesystem;
      std::error_code ec;
      fs::create_directories(a->out, ec);
      if (ec)
        throw InvalidArgumentError("--out: cannot create the directory '" + a->out +
                                   "': " + ec.message());
      const std::string dir = a->out;
      for (const std::string what : {"trajectory", "nominal", "boundaries", "covers"}) {
        WriteFileSafely(dir + "/" + what + ".csv", Csv(best, what), a->force);
        WriteFileSafely(dir + "/paper_placement_" + what + ".csv", Csv(centred, what), a->force);
      }
      WriteFileSafely(dir + "/variant_boundaries.csv", Csv(variant, "boundaries"), a->force);
      WriteFileSafely(dir + "/phi_grid.csv", PhiGrid(world, paper.kappa), a->force);
      WriteFileSafely(dir + "/paper_example.json", out.dump(1) + "\n", a->force);
      WriteFileSafely(dir + "/closed_loop.json", ClosedLoopJson(best.loop, true) + "\n", a->force);
      if (!a->no_plots) {
        RunPlotScript("spherecover: paper-example", "paper_example.py", {dir});
      }
    }
    if (a->json) std::cout << out.dump(1) << "\n";
    const bool ok = best.loop.violations == 0 &&
                    best.loop.max_boundary_deviation <= best.loop.steady_bound &&
                    centred.loop.violations == 0;
    return ok ? 0 : kExitFailure;
  });
}

}  // namespace spherecover::app
