// Copyright 2026 The spherecover Authors.
//
// spherecover-example-unicycle: the robust cover MPC (Sec. III of the
// paper) beyond two dimensions, on the nonholonomic system its
// introduction names. A unicycle
//   xdot = v cos(theta),  ydot = v sin(theta),  thetadot = omega,
// n = 3, input (v, omega) with |v| <= v_max, |omega| <= omega_max, drives
// from (-0.8, -0.1, 0) toward the goal (0.8, 0) past a circular obstacle of
// radius 0.3 at the origin, inside a workspace disk of radius 1.5, under an
// unknown perturbation g of the full state with |g| <= mu (6). The nominal
// policy is the finite-horizon OCP (3) (ocp.h, multiple shooting): running
// cost |p - p*|^2 weighted, input effort and a hinge penalty that pushes
// the position out of a safety ring around the obstacle; terminal cost a
// quadratic in the position. Each tube mouth, a ball in R^3, is covered by
// the lattice A3* (body-centred cubic, the thinnest 3-D lattice covering).
//
// It runs a Monte Carlo over random admissible g (RandomAdmissiblePerturbation)
// and reports the largest boundary deviation against R* of (8), the
// violations, the collisions of the position with the obstacle, the Sec.
// III-C feasibility check of every applied plan (in position space, through
// the projection adapter of example_common.h) and the compute time of the N
// plans of a horizon against delta. docs/examples.md has the measured numbers.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "example_common.h"
#include "section4.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/ocp.h"

namespace spherecover::examples {
namespace {

using namespace spherecover::mpc;

struct Unicycle {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    using std::cos;
    using std::sin;
    xdot[0] = u[0] * cos(x[2]);
    xdot[1] = u[0] * sin(x[2]);
    xdot[2] = u[1];
  }
};

// r(x, u) with q = |r|^2:
//   sqrt(w_p) (p - p*), sqrt(w_v) v, sqrt(w_w) omega, and per obstacle
//   sqrt(w_o) max(0, r_i + s - |p - c_i|),
// a hinge penalty on entering the ring of width s around obstacle i (its
// square is C^1, which Levenberg-Marquardt handles).
struct RunningResidual {
  Eigen::Vector2d goal;
  std::vector<Sphere> obstacles;
  double w_p, w_v, w_w, w_o, ring;
  template <typename T>
  void operator()(const T* xu, T* r) const {
    using std::sqrt;
    r[0] = sqrt(w_p) * (xu[0] - goal[0]);
    r[1] = sqrt(w_p) * (xu[1] - goal[1]);
    r[2] = sqrt(w_v) * xu[3];
    r[3] = sqrt(w_w) * xu[4];
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const T dx = xu[0] - obstacles[i].center[0];
      const T dy = xu[1] - obstacles[i].center[1];
      const T d2 = dx * dx + dy * dy;
      const double safe = obstacles[i].radius + ring;
      r[4 + i] = d2 < T(safe * safe) ? sqrt(w_o) * (T(safe) - sqrt(d2 + T(1e-12))) : T(0.0);
    }
  }
};

// V(x) = w |p - p*|^2 as the residual sqrt(w) (p - p*).
struct TerminalResidual {
  Eigen::Vector2d goal;
  double w;
  template <typename T>
  void operator()(const T* x, T* r) const {
    using std::sqrt;
    r[0] = sqrt(w) * (x[0] - goal[0]);
    r[1] = sqrt(w) * (x[1] - goal[1]);
  }
};

constexpr double kPi = 3.14159265358979323846;

// V(x) = w |p - p*|^2 as a map R^3 -> R (the terminal cost, for the CLF
// check of (10)).
struct TerminalValue {
  Eigen::Vector2d goal;
  double w;
  template <typename T>
  void operator()(const T* x, T* v) const {
    const T dx = x[0] - goal[0], dy = x[1] - goal[1];
    v[0] = w * (dx * dx + dy * dy);
  }
};

int Run(const CommonArgs& a, double v_max, double omega_max, double mu, double eps, double delta,
        int intervals, RobustCoverMpcOptions::CoverKind cover) {
  const SphereWorld world(Eigen::Vector2d::Zero(), 1.5, {Sphere{Eigen::Vector2d(0.0, 0.0), 0.3}},
                          Eigen::Vector2d(0.8, 0.0));
  const Eigen::Vector3d x0(-0.8, -0.1, 0.0);
  InputBounds bounds;
  bounds.lower = Eigen::Vector2d(-v_max, -omega_max);
  bounds.upper = Eigen::Vector2d(v_max, omega_max);
  const System system = MakeFixedAutoDiffSystem<3, 2>("unicycle", Unicycle{}, mu, bounds);

  // Assumption 1 for the open-loop OCP input: df/dx = [0 0 -v sin(theta);
  // 0 0 v cos(theta); 0 0 0], whose only non-zero column has norm |v|, so
  // |df/dx|_2 = |v| <= v_max for every admissible u and the mean value
  // theorem gives |f(x1, u) - f(x2, u)| <= v_max |x1 - x2| on all of R^3:
  // L = v_max exactly (attained at any theta with v = +-v_max).
  const LipschitzConstant L = LipschitzConstant::Given(v_max);
  // The sampled check: the largest |df/dx|_2 over (x, u) with x in a ball
  // of R^3 that contains every heading in [-pi, pi] and u in the bounds.
  const SphereWorld state_ball(Eigen::Vector3d::Zero(), 4.0, {});
  const LipschitzConstant L_check =
      EstimateLipschitz(system, state_ball, 0.0, a.lipschitz_samples, a.seed);
  // The one-sided rate of the same f (reported beside L, lipschitz.h): the
  // symmetric part of df/dx has the eigenvalues 0 and +-|v|/2, so
  // l = v_max / 2 exactly, half of L.
  const OneSidedLipschitzConstant l =
      EstimateOneSidedLipschitz(system, state_ball, 0.0, a.lipschitz_samples, a.seed);
  const double l_exact = v_max / 2.0;

  OcpOptions o;
  o.horizon = intervals * delta;  // one shooting interval per control horizon
  o.intervals = intervals;
  o.substeps = 2;
  // Weights: position 1, speed 1, turn rate 0.1, obstacle 400 on a ring of
  // 0.12 (about 4 R*) around the obstacle. With input weights 0.05 and 0.02
  // instead of 1 and 0.1 a warm solve took twice the iterations (21 against
  // 10 on average, measured).
  RunningResidual rr{world.goal(), world.obstacles(), 1.0, 1.0, 0.1, 400.0, 0.12};
  o.running_residual =
      MakeDynamicAutoDiffMap(rr, 5, 4 + static_cast<int>(world.obstacles().size()));
  o.terminal_residual = MakeFixedAutoDiffMap<3, 2>(TerminalResidual{world.goal(), 5.0});
  o.initial_input = Eigen::Vector2d(0.5 * v_max, 0.0);
  // Each plan is warm-started from the applied plan shifted by delta (its
  // start is within R* of the prediction). Defects of 1e-8 are far below
  // the tube radii (R* ~ 3e-2). Ceres tolerances of 1e-8 instead of the
  // library's 1e-12 and a first penalty of 1e6 instead of 1e4 halve the
  // Levenberg-Marquardt iterations of a warm solve (10.1 against 21.4 on
  // average over 200 warm solves along this example's path, measured).
  o.defect_tolerance = 1e-8;
  o.function_tolerance = 1e-8;
  o.gradient_tolerance = 1e-8;
  o.parameter_tolerance = 1e-8;
  o.initial_penalty = 1e6;
  const OcpPolicy policy(system, o, "OCP (3), multiple shooting");

  MonteCarloProblem p;
  p.name = "unicycle";
  p.policy = &policy;
  p.mpc.delta = delta;
  p.mpc.horizon = o.horizon;
  p.mpc.eps = eps;
  p.mpc.eps0 = 0.0;
  p.mpc.lipschitz = L.value;
  p.mpc.lipschitz_kind = "given";
  p.mpc.cover = cover;
  p.mpc.lattice = "A3*";
  p.mpc.threads = a.threads;
  p.mpc.cover_cache = std::make_shared<CoverCache>();
  p.x0 = x0;
  p.world = &world;
  p.projection.coords = {0, 1};
  // |xhat'|^2 = v^2 + omega^2 for the full state.
  p.speed_bound = [s = std::hypot(v_max, omega_max)](const NominalPlan&) { return s; };
  p.goal = world.goal();

  MonteCarloOptions mo;
  mo.runs = a.runs;
  mo.horizons = a.horizons;
  mo.seed = a.seed;
  mo.true_mu = a.true_mu < 0 ? mu : a.true_mu;
  mo.g_modes = a.g_modes;
  mo.max_step = delta / 10.0;
  CheckOutputs(a, OutputFiles("unicycle", !a.no_plots));
  mpc::ClosedLoopResult representative;
  mo.representative = &representative;
  const MonteCarloResult r = RunMonteCarlo(p, mo);
  nlohmann::json j = ReportJson(p, r, L, L_check, l, l_exact, "A3*", eps);

  // Sec. IV (issue 7) on run 0 (seed a.seed). Definition 2: the margins of
  // its nominal, tube and true trajectories, in the x-y plane.
  const ClosedLoopFeasibility feas = CheckRepresentativeFeasibility(p, representative);
  j["feasibility_margin"] =
      std::min({feas.nominal.margin, feas.true_trajectory.margin, feas.tube.margin});
  j["feasibility"] = FeasibilityJson(feas);
  j["feasibility"]["run"] = {{"index", 0}, {"seed", a.seed}};
  // (10) with V = the OCP's terminal cost 5 |p - p*|^2 and q = 0.1 V (as the
  // paper example takes q = 0.1 phi), over positions in W \ O and every
  // heading. grad V = (10 e, 0) with e = p - p*, so the inner minimum is
  // attained at v = -v_max sign(e . h) (h the heading) and, in closed form,
  //   c(x) = -10 v_max |e . h| + 10 mu |e| + 0.5 |e|^2.
  // It is positive wherever |cos a| < (mu + 0.05 |e|) / v_max, a the angle
  // between the heading and e: a robot facing nearly sideways cannot
  // decrease V, whatever it does, against a g that pushes it away. This is
  // the nonholonomic constraint (a smooth V of the position alone has no
  // input direction at those headings), and it is measured, not excluded.
  {
    const DifferentiableMap V = MakeFixedAutoDiffMap<3, 1>(TerminalValue{world.goal(), 5.0});
    const DifferentiableMap q = StateOnlyCost(V, 2, 0.1);
    ProductSet set;
    set.world = &world;
    set.projection = p.projection;
    set.free_coords = {2};
    set.lower = Eigen::VectorXd::Constant(1, -kPi);
    set.upper = Eigen::VectorXd::Constant(1, kPi);
    double fail_max_cos = 0.0, fail_max_e = 0.0,
           fail_min_e = std::numeric_limits<double>::infinity();
    std::int64_t fail_near_goal = 0;
    const ClfCheck clf = CheckRobustClfOnProduct(
        system, V, q, set, a.clf_samples, a.seed, 8, 100, [&](const Eigen::VectorXd& x, double c) {
          if (c <= 0.0) return;
          const Eigen::Vector2d e = x.head<2>() - world.goal();
          const double cosa =
              std::abs(e.dot(Eigen::Vector2d(std::cos(x[2]), std::sin(x[2])))) / e.norm();
          fail_max_cos = std::max(fail_max_cos, cosa);
          fail_max_e = std::max(fail_max_e, e.norm());
          fail_min_e = std::min(fail_min_e, e.norm());
          fail_near_goal += e.norm() < 0.1 ? 1 : 0;
        });
    j["clf_worst"] = clf.worst;
    j["clf_samples"] = clf.samples;
    j["clf"] = ClfJson(clf);
    j["clf"]["along_run0"] = ClfAlongTrajectory(system, V, q, representative);
    j["clf"]["V"] = "5 |p - p*|^2 (the OCP's terminal cost)";
    j["clf"]["q"] = "0.1 V(x)";
    j["clf"]["set"] = "positions in W \\ O (margin 0), heading in [-pi, pi]";
    j["clf"]["closed_form"] = "c(x) = -10 v_max |e . h| + 10 mu |e| + 0.5 |e|^2, e = p - p*";
    j["clf"]["failing_where"] = {
        {"rule", "|cos a| < (mu + 0.05 |e|) / v_max, a = angle(heading, p - p*)"},
        {"max_abs_cos", fail_max_cos},
        {"goal_distance_min", clf.failing > 0 ? fail_min_e : 0.0},
        {"goal_distance_max", fail_max_e},
        {"within_0.1_of_goal", fail_near_goal}};
  }
  // (11): the example's OCP from the start, g the perturbation of run 0.
  std::string optimistic_brief;
  {
    Perturbation g0 =
        RandomAdmissiblePerturbation(3, mo.true_mu, mo.g_lipschitz, a.seed, mo.g_modes);
    g0.bound = mu;
    j["optimistic"] = OptimisticJson(system, o, x0, g0, world, p.projection, &optimistic_brief);
    j["optimistic_cost"] = j["optimistic"]["optimistic_cost"];
  }
  j["L_derivation"] = "|df/dx|_2 = |v| <= v_max (f = (v cos th, v sin th, omega)), uniformly in u";
  j["v_max"] = v_max;
  j["omega_max"] = omega_max;
  j["ocp"] = {{"intervals", intervals}, {"substeps", o.substeps}, {"horizon", o.horizon}};
  j["start"] = {x0[0], x0[1], x0[2]};
  j["world"] = {{"workspace_radius", world.workspace_radius()},
                {"obstacle_center", {0.0, 0.0}},
                {"obstacle_radius", 0.3},
                {"goal", {world.goal()[0], world.goal()[1]}}};
  const bool drawn = WriteOutputs(a, "unicycle", j, representative);
  if (a.json) {
    std::cout << j.dump(1) << "\n";
  } else {
    PrintReport(j);
    PrintSection4(j, optimistic_brief);
  }
  const int code = ExitCode(j);
  return code != 0 ? code : (drawn ? 0 : 1);
}

}  // namespace
}  // namespace spherecover::examples

int main(int argc, char** argv) {
  using namespace spherecover::examples;
  CLI::App app{
      "spherecover-example-unicycle: robust cover MPC of a unicycle (n = 3, A3* covers), Monte "
      "Carlo"};
  CommonArgs a;
  a.horizons = 12;
  AddCommonFlags(app, &a);
  double v_max = 1.0, omega_max = 2.0, mu = 0.1, eps = 0.02, delta = 0.1;
  int intervals = 8;
  std::string cover = "optimized";
  app.add_option("--v-max", v_max, "Speed bound |v| <= v_max (= L)")->check(CLI::PositiveNumber);
  app.add_option("--omega-max", omega_max, "Turn-rate bound")->check(CLI::PositiveNumber);
  app.add_option("--mu", mu, "Uncertainty bound mu of (6) the controller is told")
      ->check(CLI::PositiveNumber);
  app.add_option("--eps", eps, "Radius of the cover balls (the reset tube radius)")
      ->check(CLI::PositiveNumber);
  app.add_option("--delta", delta, "Control horizon (s)")->check(CLI::PositiveNumber);
  app.add_option("--intervals", intervals, "Shooting intervals of the OCP, one per delta")
      ->check(CLI::Range(1, 1000));
  // centred and optimised: the spellings of the program's own output.
  app.add_option("--cover", cover, "Cover of the tube mouths: centered, optimized, refined, best")
      ->transform(
          CLI::CheckedTransformer(std::map<std::string, std::string>{{"centered", "centered"},
                                                                     {"centred", "centered"},
                                                                     {"optimized", "optimized"},
                                                                     {"optimised", "optimized"},
                                                                     {"refined", "refined"},
                                                                     {"best", "best"}}));
  return Main("spherecover-example-unicycle", app, argc, argv, [&] {
    using K = spherecover::mpc::RobustCoverMpcOptions::CoverKind;
    const K kind = cover == "centered"  ? K::kCentered
                   : cover == "refined" ? K::kRefined
                   : cover == "best"    ? K::kBest
                                        : K::kOptimized;
    return Run(a, v_max, omega_max, mu, eps, delta, intervals, kind);
  });
}
