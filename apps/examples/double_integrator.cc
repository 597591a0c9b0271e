// Copyright 2026 The spherecover Authors.
//
// spherecover-example-double-integrator: the robust cover MPC (Sec. III of
// the paper) in dimension 6. A point mass in 3-D,
//   pdot = v,  vdot = a,  |a_j| <= a_max,
// state x = (p, v) in R^6, drives from rest at (-1, 0.05, -0.05) toward
// the goal (1, 0, 0) past three spherical obstacles inside a workspace ball
// of radius 2, under an unknown perturbation g of the full state with
// |g| <= mu (6). Each tube mouth, a ball in R^6, is covered by the best
// covering lattice of the catalog for n = 6 (best_covering(6)).
//
// Two nominal policies (--policy):
//  - feedback (default): the saturated PD law a = clamp(-k1 (p - p*) - k2 v)
//    (a FeedbackPolicy), whose closed loop is linear up to the saturation,
//    so its Lipschitz constant is known exactly (see LipschitzOfPd). The
//    obstacles flank its path; they are not avoided by the law, and the
//    Sec. III-C check says whether each tube clears them.
//  - ocp: the finite-horizon OCP (3) (ocp.h) with a quadratic cost and a
//    hinge penalty on a shell around each obstacle; open loop, so L = 1
//    exactly (f = (v, a)). About a millisecond per solve times N >= 127
//    plans per horizon makes the 200-run Monte Carlo take minutes, so use
//    it with a few --runs (docs/examples.md).
//
// The obstacles live in position space: a tube ball of radius R in R^6
// projects to a ball of radius <= R in R^3, so the Sec. III-C check runs on
// the projected plan (example_common.h). Monte Carlo and report as in
// unicycle.cc; docs/examples.md has the measured numbers.
#include <Eigen/SVD>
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

struct DoubleIntegrator3 {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    for (int i = 0; i < 3; ++i) {
      xdot[i] = x[3 + i];
      xdot[3 + i] = u[i];
    }
  }
};

// r(x, u) with q = |r|^2: sqrt(w_p) (p - p*), sqrt(w_v) v, sqrt(w_a) a, and
// per obstacle sqrt(w_o) max(0, r_i + s - |p - c_i|) (a hinge penalty on the
// shell of width s; its square is C^1).
struct RunningResidual {
  Eigen::Vector3d goal;
  std::vector<Sphere> obstacles;
  double w_p, w_v, w_a, w_o, shell;
  template <typename T>
  void operator()(const T* xu, T* r) const {
    using std::sqrt;
    for (int i = 0; i < 3; ++i) {
      r[i] = sqrt(w_p) * (xu[i] - goal[i]);
      r[3 + i] = sqrt(w_v) * xu[3 + i];
      r[6 + i] = sqrt(w_a) * xu[6 + i];
    }
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      T d2(0.0);
      for (int i = 0; i < 3; ++i) {
        const T d = xu[i] - obstacles[k].center[i];
        d2 += d * d;
      }
      const double safe = obstacles[k].radius + shell;
      r[9 + k] = d2 < T(safe * safe) ? sqrt(w_o) * (T(safe) - sqrt(d2 + T(1e-12))) : T(0.0);
    }
  }
};

// V(x) = w_p |p - p*|^2 + w_v |v|^2 as a residual.
struct TerminalResidual {
  Eigen::Vector3d goal;
  double w_p, w_v;
  template <typename T>
  void operator()(const T* x, T* r) const {
    using std::sqrt;
    for (int i = 0; i < 3; ++i) {
      r[i] = sqrt(w_p) * (x[i] - goal[i]);
      r[3 + i] = sqrt(w_v) * x[3 + i];
    }
  }
};

// The PD law a = -k1 (p - p*) - k2 v (System::ClampInput saturates it).
struct PdLaw {
  Eigen::Vector3d goal;
  double k1, k2;
  template <typename T>
  void operator()(const T* x, T* u) const {
    for (int i = 0; i < 3; ++i) u[i] = -k1 * (x[i] - goal[i]) - k2 * x[3 + i];
  }
};

// V(x) = (x - x*)' P (x - x*) as a map R^6 -> R (the CLF check of (10)).
struct QuadraticValue {
  Eigen::MatrixXd P;
  Eigen::VectorXd center;
  template <typename T>
  void operator()(const T* x, T* v) const {
    v[0] = T(0.0);
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k < 6; ++k) v[0] += (x[i] - center[i]) * P(i, k) * (x[k] - center[k]);
  }
};

// The Lipschitz constant of the closed loop F(x) = (v, clamp(-k1 (p - p*) -
// k2 v)). Without saturation F(x) = A x + b with A = [0 I; -k1 I -k2 I] =
// M (x) I, M = [0 1; -k1 -k2], so |A|_2 = sigma_max(M). Saturation is
// componentwise and 1-Lipschitz, so |F(x1) - F(x2)| <= |A (x1 - x2)| <=
// sigma_max(M) |x1 - x2| for all x1, x2 in R^6: L = sigma_max(M) exactly
// (attained where no component saturates).
double LipschitzOfPd(double k1, double k2) {
  Eigen::Matrix2d M;
  M << 0.0, 1.0, -k1, -k2;
  return Eigen::JacobiSVD<Eigen::Matrix2d>(M).singularValues()[0];
}

int Run(const CommonArgs& a, const std::string& policy_kind, double a_max, double k1, double k2,
        double mu, double eps, double delta, int intervals, const std::string& lattice,
        spherecover::mpc::RobustCoverMpcOptions::CoverKind cover) {
  const SphereWorld world(Eigen::Vector3d::Zero(), 2.0,
                          {Sphere{Eigen::Vector3d(-0.35, 0.4, 0.0), 0.25},
                           Sphere{Eigen::Vector3d(0.1, -0.35, 0.1), 0.2},
                           Sphere{Eigen::Vector3d(0.45, 0.15, 0.35), 0.2}},
                          Eigen::Vector3d(1.0, 0.0, 0.0));
  Eigen::VectorXd x0(6);
  x0 << -1.0, 0.05, -0.05, 0.0, 0.0, 0.0;
  InputBounds bounds;
  bounds.lower = Eigen::VectorXd::Constant(3, -a_max);
  bounds.upper = Eigen::VectorXd::Constant(3, a_max);
  const System system =
      MakeFixedAutoDiffSystem<6, 3>("3-D double integrator", DoubleIntegrator3{}, mu, bounds);

  const bool ocp = policy_kind == "ocp";
  // The OCP (3) of --policy ocp; also the problem of the optimistic cost
  // (11) below, whichever policy runs.
  OcpOptions o;
  o.horizon = intervals * delta;  // one shooting interval per control horizon
  o.intervals = intervals;
  o.substeps = 1;  // RK4 is exact for the double integrator with u held
  RunningResidual rr{world.goal(), world.obstacles(), 1.0, 0.1, 0.05, 400.0, 0.1};
  o.running_residual =
      MakeDynamicAutoDiffMap(rr, 9, 9 + static_cast<int>(world.obstacles().size()));
  o.terminal_residual = MakeFixedAutoDiffMap<6, 6>(TerminalResidual{world.goal(), 5.0, 2.0});
  // As in unicycle.cc: defects of 1e-8, far below the tube radii, and a
  // first penalty of 1e6 save rounds on warm starts.
  o.defect_tolerance = 1e-8;
  o.function_tolerance = 1e-8;
  o.gradient_tolerance = 1e-8;
  o.parameter_tolerance = 1e-8;
  o.initial_penalty = 1e6;
  std::unique_ptr<NominalPolicy> policy;
  LipschitzConstant L;
  LipschitzConstant L_check;
  OneSidedLipschitzConstant l;  // the one-sided rate, reported beside L
  double l_exact = 0.5;
  std::string L_derivation;
  // The sampled checks range over a ball of R^6 (f and the PD closed loop
  // do not depend on where the obstacles are).
  const SphereWorld state_ball(Eigen::VectorXd::Zero(6), 3.0, {});
  if (ocp) {
    // Assumption 1 for the open-loop OCP input: f(x, u) = (v, u) is linear
    // in x with df/dx = [0 I; 0 0] for every u, whose singular values are 1
    // (three times) and 0, so |f(x1, u) - f(x2, u)| = |v1 - v2| <= |x1 - x2|:
    // L = 1 exactly, on all of R^6 and uniformly in u.
    L = LipschitzConstant::Given(1.0);
    L_derivation = "f = (v, a): df/dx = [0 I; 0 0], |df/dx|_2 = 1 for every u";
    L_check = EstimateLipschitz(system, state_ball, 0.0, a.lipschitz_samples, a.seed);
    // The symmetric part of [0 I; 0 0] has the eigenvalues +-1/2: l = 1/2.
    l = EstimateOneSidedLipschitz(system, state_ball, 0.0, a.lipschitz_samples, a.seed);
    policy = std::make_unique<OcpPolicy>(system, o, "OCP (3), multiple shooting");
  } else {
    L = LipschitzConstant::Given(LipschitzOfPd(k1, k2));
    L_derivation =
        "F = (v, clamp(-k1 (p - p*) - k2 v)): |F(x1) - F(x2)| <= |[0 I; -k1 I -k2 I] (x1 - x2)|, "
        "L = sigma_max([0 1; -k1 -k2])";
    auto feedback = std::make_unique<FeedbackPolicy>(
        system, MakeFixedAutoDiffMap<6, 3>(PdLaw{world.goal(), k1, k2}), delta / 10.0,
        "saturated PD feedback");
    L_check =
        EstimateLipschitz(feedback->ClosedLoop(), state_ball, 0.0, a.lipschitz_samples, a.seed);
    // Per axis the Jacobian is [0 1; -k1 s -k2 s], s = 1 where the axis's
    // input is not saturated and 0 where it is; the largest eigenvalue of
    // its symmetric part, (-k2 s + sqrt(k2^2 s^2 + (1 - k1 s)^2)) / 2, is
    // convex in s, so over s in [0, 1] its largest value is at s = 0 or 1.
    l_exact = std::max(0.5, (-k2 + std::sqrt(k2 * k2 + (1.0 - k1) * (1.0 - k1))) / 2.0);
    l = EstimateOneSidedLipschitz(feedback->ClosedLoop(), state_ball, 0.0, a.lipschitz_samples,
                                  a.seed);
    policy = std::move(feedback);
  }

  MonteCarloProblem p;
  p.name = "double integrator";
  p.policy = policy.get();
  p.mpc.delta = delta;
  p.mpc.horizon = ocp ? intervals * delta : delta;
  p.mpc.eps = eps;
  p.mpc.eps0 = 0.0;
  p.mpc.lipschitz = L.value;
  p.mpc.lipschitz_kind = "given";
  p.mpc.cover = cover;
  p.mpc.lattice = lattice;
  p.mpc.threads = a.threads;
  p.mpc.cover_cache = std::make_shared<CoverCache>();
  p.x0 = x0;
  p.world = &world;
  p.projection.coords = {0, 1, 2};
  // |xhat'|^2 = |v|^2 + |a|^2 with |a| <= sqrt(3) a_max, so |v| moves by at
  // most sqrt(3) a_max h / 2 from the nearer end of a knot interval of
  // length h: |v(t)| <= max_i |v_i| + sqrt(3) a_max h / 2.
  p.speed_bound = [a_max](const NominalPlan& plan) {
    double v = 0.0, h = 0.0;
    for (std::size_t i = 0; i < plan.states.size(); ++i) {
      v = std::max(v, plan.states[i].tail(3).norm());
      if (i > 0) h = std::max(h, plan.times[i] - plan.times[i - 1]);
    }
    const double a_norm = std::sqrt(3.0) * a_max;
    return std::hypot(v + a_norm * h / 2.0, a_norm);
  };
  p.goal = world.goal();

  MonteCarloOptions mo;
  mo.runs = a.runs;
  mo.horizons = a.horizons;
  mo.seed = a.seed;
  mo.true_mu = a.true_mu < 0 ? mu : a.true_mu;
  mo.g_modes = a.g_modes;
  mo.max_step = delta / 10.0;
  CheckOutputs(a, OutputFiles("double_integrator", !a.no_plots));
  mpc::ClosedLoopResult representative;
  mo.representative = &representative;
  const MonteCarloResult r = RunMonteCarlo(p, mo);
  nlohmann::json j = ReportJson(p, r, L, L_check, l, l_exact, lattice, eps);

  // Sec. IV (issue 7) on run 0 (seed a.seed). Definition 2: the margins of
  // its nominal, tube and true trajectories, in position space (R^3).
  const ClosedLoopFeasibility feas = CheckRepresentativeFeasibility(p, representative);
  j["feasibility_margin"] =
      std::min({feas.nominal.margin, feas.true_trajectory.margin, feas.tube.margin});
  j["feasibility"] = FeasibilityJson(feas);
  j["feasibility"]["run"] = {{"index", 0}, {"seed", a.seed}};
  // (10) with V = x~' (P (x) I3) x~, x~ = (p - p*, v), the Lyapunov function
  // of the unsaturated PD loop (M' P + P M = -I, M = [0 1; -k1 -k2]), and
  // q = 0.1 V, over positions in W \ O and velocities |v_j| <= v_box. With
  // P = [a b; b c], grad V = 2 ((a e + b v), (b e + c v)) and the input
  // enters only the velocity part, so in closed form
  //   c(x) = 2 (a e + b v) . v - 2 a_max |b e + c v|_1 + 2 mu |P x~| + 0.1 V.
  // g acts on the whole state, the position equation included, where no
  // input reaches: near the goal 2 mu |P x~| (linear in |x~|) beats the
  // decrease (quadratic in |x~|), so (10) must fail in a neighbourhood of
  // the goal whose size grows with mu. Measured, not excluded.
  {
    const double b = 1.0 / (2.0 * k1);
    const double c = (b + 0.5) / k2;
    const double aa = k1 * c + k2 * b;
    Eigen::Matrix2d P;
    P << aa, b, b, c;
    Eigen::MatrixXd P6 = Eigen::MatrixXd::Zero(6, 6);
    for (int i = 0; i < 3; ++i) {
      P6(i, i) = aa;
      P6(i, 3 + i) = P6(3 + i, i) = b;
      P6(3 + i, 3 + i) = c;
    }
    const Eigen::VectorXd goal6 =
        (Eigen::VectorXd(6) << world.goal(), Eigen::Vector3d::Zero()).finished();
    const DifferentiableMap V = MakeFixedAutoDiffMap<6, 1>(QuadraticValue{P6, goal6});
    const DifferentiableMap q = StateOnlyCost(V, 3, 0.1);
    const double v_box = 1.0;
    ProductSet set;
    set.world = &world;
    set.projection = p.projection;
    set.free_coords = {3, 4, 5};
    set.lower = Eigen::VectorXd::Constant(3, -v_box);
    set.upper = Eigen::VectorXd::Constant(3, v_box);
    double fail_max_d = 0.0, fail_min_d = std::numeric_limits<double>::infinity();
    double hold_min_d = std::numeric_limits<double>::infinity();
    std::int64_t fail_away = 0;
    const ClfCheck clf = CheckRobustClfOnProduct(
        system, V, q, set, a.clf_samples, a.seed, 8, 100, [&](const Eigen::VectorXd& x, double cx) {
          const double d = (x - goal6).norm();
          if (cx > 0.0) {
            fail_max_d = std::max(fail_max_d, d);
            fail_min_d = std::min(fail_min_d, d);
            // Moving away from the goal: (p - p*) . v > 0.
            fail_away += (x.head(3) - goal6.head(3)).dot(x.tail(3)) > 0.0 ? 1 : 0;
          } else {
            hold_min_d = std::min(hold_min_d, d);
          }
        });
    // The same condition on a small neighbourhood of the goal state, where
    // the uniform samples of the whole set seldom fall: positions within
    // 0.2 of p*, |v_j| <= 0.2. Along v = -(b / c) e the input has no effect
    // on V (b e + c v = 0) and c(x) = -2 (a - b^2 / c) (b / c) |e|^2 +
    // 2 mu (a - b^2 / c) |e| + 0.1 V, positive for |e| < mu c / b at least.
    const mpc::SphereWorld near_goal(world.goal(), 0.2, {}, world.goal());
    ProductSet near = set;
    near.world = &near_goal;
    near.lower = Eigen::VectorXd::Constant(3, -0.2);
    near.upper = Eigen::VectorXd::Constant(3, 0.2);
    double near_fail_max_d = 0.0;
    const ClfCheck clf_near =
        CheckRobustClfOnProduct(system, V, q, near, a.clf_samples, a.seed, 8, 100,
                                [&](const Eigen::VectorXd& x, double cx) {
                                  if (cx > 0.0)
                                    near_fail_max_d = std::max(near_fail_max_d, (x - goal6).norm());
                                });
    j["clf_worst"] = clf.worst;
    j["clf_samples"] = clf.samples;
    j["clf"] = ClfJson(clf);
    j["clf"]["along_run0"] = ClfAlongTrajectory(system, V, q, representative);
    j["clf"]["V"] = "x~' (P (x) I3) x~, x~ = (p - p*, v), M' P + P M = -I";
    j["clf"]["P"] = {{aa, b}, {b, c}};
    j["clf"]["q"] = "0.1 V(x)";
    j["clf"]["v_box"] = v_box;
    j["clf"]["set"] = "positions in W \\ O (margin 0), velocities |v_j| <= v_box";
    j["clf"]["closed_form"] =
        "c(x) = 2 (a e + b v) . v - 2 a_max |b e + c v|_1 + 2 mu |P x~| + 0.1 V, P = [a b; b c]";
    j["clf"]["failing_where"] = {{"max_distance_to_goal_state", fail_max_d},
                                 {"min_distance_to_goal_state", clf.failing > 0 ? fail_min_d : 0.0},
                                 {"moving_away_from_goal", fail_away},
                                 {"min_distance_of_holding_sample", hold_min_d}};
    j["clf"]["near_goal"] = ClfJson(clf_near);
    j["clf"]["near_goal"]["set"] = "|p - p*| <= 0.2, |v_j| <= 0.2";
    j["clf"]["near_goal"]["failing_max_distance_to_goal_state"] = near_fail_max_d;
    j["clf"]["near_goal"]["radius_bound"] = "mu c / b";
    j["clf"]["near_goal"]["mu_c_over_b"] = mu * c / b;
    // The failure the samples miss (it is a thin set around a 3-D subspace
    // of R^6, and c is not smooth there, so the ascent stalls at its kink):
    // the state on v = -(b / c) e at |e| = mu c / (2 b), evaluated by
    // RobustClfValue like every sample.
    {
      Eigen::VectorXd w = goal6;
      const double e = 0.5 * mu * c / b;
      w[0] += e;
      w[3] = -(b / c) * e;
      Eigen::VectorXd u;
      const double cw = RobustClfValue(system, V, q, w, &u);
      j["clf"]["near_goal"]["witness"] = {
          {"state", std::vector<double>(w.data(), w.data() + 6)},
          {"c", cw},
          {"rule", "v = -(b / c) e, |e| = mu c / (2 b): the input cannot change V"}};
    }
  }
  // (11): the OCP of --policy ocp from the start, g the perturbation of run 0.
  std::string optimistic_brief;
  {
    Perturbation g0 =
        RandomAdmissiblePerturbation(6, mo.true_mu, mo.g_lipschitz, a.seed, mo.g_modes);
    g0.bound = mu;
    j["optimistic"] = OptimisticJson(system, o, x0, g0, world, p.projection, &optimistic_brief);
    j["optimistic"]["problem"] = "the OCP (3) of --policy ocp";
    j["optimistic_cost"] = j["optimistic"]["optimistic_cost"];
  }
  j["L_derivation"] = L_derivation;
  j["a_max"] = a_max;
  if (ocp)
    j["ocp"] = {{"intervals", intervals}, {"substeps", 1}, {"horizon", intervals * delta}};
  else
    j["feedback"] = {{"k1", k1}, {"k2", k2}, {"rk4_step", delta / 10.0}};
  j["start"] = std::vector<double>(x0.data(), x0.data() + 6);
  nlohmann::json obstacles = nlohmann::json::array();
  for (const Sphere& s : world.obstacles())
    obstacles.push_back(
        {{"center", {s.center[0], s.center[1], s.center[2]}}, {"radius", s.radius}});
  j["world"] = {{"workspace_radius", world.workspace_radius()},
                {"obstacles", obstacles},
                {"goal", {world.goal()[0], world.goal()[1], world.goal()[2]}}};
  const bool drawn = WriteOutputs(a, "double_integrator", j, representative);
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
      "spherecover-example-double-integrator: robust cover MPC of a 3-D double integrator (n = 6, "
      "best lattice covers), Monte Carlo"};
  CommonArgs a;
  a.horizons = 30;
  AddCommonFlags(app, &a);
  double a_max = 1.0, k1 = 0.5, k2 = 0.8, mu = 0.03, eps = 0.03, delta = 0.1;
  int intervals = 6;
  std::string lattice = "best", policy = "feedback", cover = "centered";
  app.add_option("--policy", policy, "Nominal policy: feedback (saturated PD) or ocp")
      ->check(CLI::IsMember({"feedback", "ocp"}));
  app.add_option("--a-max", a_max, "Acceleration bound |a_j| <= a_max")->check(CLI::PositiveNumber);
  app.add_option("--k1", k1, "PD gain on the position error")->check(CLI::PositiveNumber);
  app.add_option("--k2", k2, "PD gain on the velocity")->check(CLI::PositiveNumber);
  app.add_option("--mu", mu, "Uncertainty bound mu of (6) the controller is told")
      ->check(CLI::PositiveNumber);
  app.add_option("--eps", eps, "Radius of the cover balls (the reset tube radius)")
      ->check(CLI::PositiveNumber);
  app.add_option("--delta", delta, "Control horizon (s)")->check(CLI::PositiveNumber);
  app.add_option("--intervals", intervals, "Shooting intervals of the OCP, one per delta")
      ->check(CLI::Range(1, 1000));
  app.add_option("--lattice", lattice, "Catalog lattice of dimension 6 for the covers, or best");
  // In R^6 the centred placement needs about as many centres as the
  // optimised one (127 vs 127 at R / eps = 1.15, 147 vs 143 at 1.25) and
  // costs 0.2 s instead of 5-9 s.
  app.add_option("--cover", cover, "Cover of the tube mouths: centered, optimized")
      ->transform(
          CLI::CheckedTransformer(std::map<std::string, std::string>{{"centered", "centered"},
                                                                     {"centred", "centered"},
                                                                     {"optimized", "optimized"},
                                                                     {"optimised", "optimized"}}));
  return Main("spherecover-example-double-integrator", app, argc, argv, [&] {
    using K = spherecover::mpc::RobustCoverMpcOptions::CoverKind;
    return Run(a, policy, a_max, k1, k2, mu, eps, delta, intervals, lattice,
               cover == "optimized" ? K::kOptimized : K::kCentered);
  });
}
