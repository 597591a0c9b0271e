// Copyright 2026 The spherecover Authors.
// The examples beyond two dimensions (apps/examples/): a Monte Carlo of
// random admissible g in which the boundary deviation never exceeds the
// bound R* of (8), no boundary is a violation, no horizon whose Sec. III-C
// check passed has a collision, and the given Lipschitz constant agrees
// with a sampled check. A controller told a mu smaller than the true |g|
// must report violations, so that these checks can fail.
//
// The Sec. IV quantities (issue 7) of the representative run 0 are checked
// against independent computations: the Definition 2 margins against the
// distances of the logged polylines (--out CSV) to the obstacles and the
// workspace boundary, computed here; the robust CLF value (10) at the
// reported worst state against its closed form; the optimistic cost (11)
// against the nominal cost it may not exceed.
//
// Cost: the double integrator runs its default 200-run Monte Carlo (7 s).
// The unicycle's 200 runs take about a minute (docs/examples.md), so its
// test runs seeds 1..50 of the same Monte Carlo with every per-run claim
// asserted, and checks separately that the default is 200 runs (a 200-run
// Monte Carlo of one horizon each). Each ctest runs one process, so one
// unicycle run serves the Monte Carlo, Sec. IV and --out checks.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_run.h"

namespace examples_test {

using Result = spherecover::testing::CliRun;
using spherecover::testing::Slurp;

// stdout only, or with stderr merged in.
Result RunExample(const std::string& binary, const std::string& args, bool merge = false) {
  return spherecover::testing::RunProgram(
      binary, args,
      merge ? spherecover::testing::Stderr::kMerged : spherecover::testing::Stderr::kDiscarded);
}

#if defined(SPHERECOVER_EXAMPLE_UNICYCLE) && defined(SPHERECOVER_EXAMPLE_DOUBLE_INTEGRATOR)
const char* kUnicycle = SPHERECOVER_EXAMPLE_UNICYCLE;
const char* kDoubleIntegrator = SPHERECOVER_EXAMPLE_DOUBLE_INTEGRATOR;
#else
const char* kUnicycle = "";
const char* kDoubleIntegrator = "";
#endif

#define SKIP_WITHOUT_EXAMPLES() \
  if (std::string(kUnicycle).empty()) GTEST_SKIP() << "examples not built"

// The claims every example makes about its default Monte Carlo.
void ExpectDefaultsHold(const nlohmann::json& j, int dim, const std::string& lattice, int runs) {
  const std::string seeds = j["seeds"].dump();
  EXPECT_EQ(j["runs"].get<int>(), runs) << seeds;
  EXPECT_EQ(j["dim"], dim);
  EXPECT_EQ(j["lattice"], lattice);
  EXPECT_EQ(j["horizons_total"].get<int>(),
            j["runs"].get<int>() * j["horizons_per_run"].get<int>());
  EXPECT_EQ(j["incomplete_runs"], 0);
  // N moderate: tens to a few hundred plans per horizon.
  EXPECT_GE(j["n_centers"].get<int>(), 10);
  EXPECT_LE(j["n_centers"].get<int>(), 500);
  // The bound holds on every boundary of every run.
  EXPECT_EQ(j["violations"], 0) << seeds;
  EXPECT_GT(j["max_boundary_deviation"].get<double>(), 0.0);
  EXPECT_LE(j["max_boundary_deviation"].get<double>(), j["bound"].get<double>()) << seeds;
  EXPECT_TRUE(j["deviation_within_bound"].get<bool>());
  EXPECT_FALSE(j["perturbation_bound_exceeded"].get<bool>());
  EXPECT_LE(j["max_perturbation"].get<double>(), j["mu"].get<double>());
  // Sec. III-C: a horizon whose tube passed the check has no collision.
  EXPECT_EQ(j["collisions_in_feasible_horizons"], 0) << seeds;
  EXPECT_EQ(j["horizons_checked"], j["horizons_total"]);
  if (j["infeasible_horizons"].get<int>() == 0) {
    EXPECT_EQ(j["collisions"], 0);
    EXPECT_GT(j["min_feasibility_margin"].get<double>(), 0.0);
  }
  // Open-loop OCP: L of f in x uniformly in u, given with its derivation,
  // confirmed by the sampled estimate (a lower bound on the supremum,
  // within 1% of the exact value).
  EXPECT_EQ(j["L_kind"], "given");
  EXPECT_EQ(j["L_check"]["kind"], "estimated");
  EXPECT_LE(j["L_check"]["value"].get<double>(), j["L"].get<double>() * (1 + 1e-9));
  EXPECT_GE(j["L_check"]["value"].get<double>(), 0.99 * j["L"].get<double>());
  EXPECT_TRUE(j["L_check"]["agrees"].get<bool>());
  // The one-sided rate beside L: its sampled estimate is a lower bound of
  // the closed form each example derives (within 1 %), l <= L (mu_2(J) <=
  // |J|_2), and the bound and the count at l are no larger than at L, whose
  // bound is the controller's (Theorem 1 at either rate).
  const auto& rates = j["rates"];
  const double l = rates["l"].get<double>(), l_exact = rates["l_exact"].get<double>();
  EXPECT_EQ(rates["l_kind"], "estimated");
  EXPECT_LE(l, l_exact * (1 + 1e-9));
  EXPECT_GE(l, 0.99 * l_exact);
  EXPECT_LE(l, j["L"].get<double>());
  EXPECT_NEAR(rates["bound_L"].get<double>(), j["bound"].get<double>(),
              1e-12 * j["bound"].get<double>());
  EXPECT_LE(rates["bound_l"].get<double>(), rates["bound_L"].get<double>());
  EXPECT_LE(rates["N_l"].get<std::int64_t>(), rates["N_L"].get<std::int64_t>());
  EXPECT_GE(rates["N_l"].get<std::int64_t>(), dim + 1);  // n or fewer balls never cover
  // Compute time is reported against delta (whether it fits is measured,
  // not asserted: it depends on the machine).
  EXPECT_GT(j["compute_seconds_per_horizon"]["mean"].get<double>(), 0.0);
  EXPECT_GE(j["compute_seconds_per_horizon"]["max"].get<double>(),
            j["compute_seconds_per_horizon"]["mean"].get<double>());
  EXPECT_TRUE(j["fits_in_delta"].is_boolean());
  EXPECT_EQ(j["fits_in_delta"].get<bool>(),
            j["compute_seconds_per_horizon"]["max"].get<double>() <= j["delta"].get<double>());
}

// A CSV of numbers with a header: column name -> values.
std::map<std::string, std::vector<double>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> out;
  if (!std::getline(in, line)) return out;
  std::stringstream header(line);
  for (std::string f; std::getline(header, f, ',');) names.push_back(f);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string f;
    for (std::size_t i = 0; i < names.size() && std::getline(row, f, ','); ++i)
      out[names[i]].push_back(f.empty() ? std::nan("") : std::stod(f));
  }
  return out;
}

struct Ball {
  std::vector<double> c;
  double r;
};

// The world of a report: the workspace ball (centre 0) and the obstacles.
std::vector<Ball> Obstacles(const nlohmann::json& j) {
  std::vector<Ball> out;
  const auto& w = j["world"];
  if (w.contains("obstacles")) {
    for (const auto& o : w["obstacles"])
      out.push_back({o["center"].get<std::vector<double>>(), o["radius"].get<double>()});
  } else {
    out.push_back(
        {w["obstacle_center"].get<std::vector<double>>(), w["obstacle_radius"].get<double>()});
  }
  return out;
}

// Distance from c to the segment [a, b] (any dimension).
double SegmentDistance(const std::vector<double>& a, const std::vector<double>& b,
                       const std::vector<double>& c) {
  double ab2 = 0, t = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab2 += (b[i] - a[i]) * (b[i] - a[i]);
    t += (c[i] - a[i]) * (b[i] - a[i]);
  }
  t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double p = a[i] + t * (b[i] - a[i]) - c[i];
    d2 += p * p;
  }
  return std::sqrt(d2);
}

// Definition 2 margin of a polyline of positions, computed here: the
// smallest of dist(segment, c_i) - r_i and of R0 - |x| over its points.
double PolylineMargin(const std::vector<std::vector<double>>& pts,
                      const std::vector<Ball>& obstacles, double workspace_radius) {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    double n2 = 0;
    for (double v : pts[k]) n2 += v * v;
    m = std::min(m, workspace_radius - std::sqrt(n2));
    for (const Ball& o : obstacles) {
      const auto& b = k + 1 < pts.size() ? pts[k + 1] : pts[k];
      m = std::min(m, SegmentDistance(pts[k], b, o.c) - o.r);
    }
  }
  return m;
}

// The Definition 2 margins of the report against those of the logged
// trajectories of run 0 (DIR/trajectory.csv, DIR/nominal.csv), projected on
// the first `pos` coordinates: the true trajectory joined over all
// horizons, each applied plan on [t0, t0 + delta] on its own.
void ExpectFeasibilityAgrees(const nlohmann::json& j, const std::string& dir, int pos) {
  const std::vector<Ball> obstacles = Obstacles(j);
  const double R0 = j["world"]["workspace_radius"].get<double>();
  const double delta = j["delta"].get<double>();
  auto positions = [pos](const std::map<std::string, std::vector<double>>& t, std::size_t i) {
    std::vector<double> p;
    for (int c = 0; c < pos; ++c) p.push_back(t.at("x" + std::to_string(c))[i]);
    return p;
  };
  const auto traj = ReadCsv(dir + "/trajectory.csv");
  ASSERT_FALSE(traj.empty());
  std::vector<std::vector<double>> pts;
  for (std::size_t i = 0; i < traj.at("t").size(); ++i) pts.push_back(positions(traj, i));
  const double true_margin = PolylineMargin(pts, obstacles, R0);
  const auto nom = ReadCsv(dir + "/nominal.csv");
  ASSERT_FALSE(nom.empty());
  double nominal_margin = std::numeric_limits<double>::infinity();
  const auto& h = nom.at("horizon");
  const auto& t = nom.at("t");
  for (std::size_t i = 0; i < h.size();) {
    std::size_t e = i;
    std::vector<std::vector<double>> plan;
    for (; e < h.size() && h[e] == h[i]; ++e)
      if (t[e] - t[i] <= delta * (1 + 1e-9)) plan.push_back(positions(nom, e));
    nominal_margin = std::min(nominal_margin, PolylineMargin(plan, obstacles, R0));
    i = e;
  }
  const auto& f = j["feasibility"];
  EXPECT_NEAR(f["true"]["margin"].get<double>(), true_margin, 1e-9);
  EXPECT_NEAR(f["nominal"]["margin"].get<double>(), nominal_margin, 1e-9);
  EXPECT_EQ(f["true"]["feasible"].get<bool>(), true_margin >= 0);
  // The tube lies around the nominal trajectory (radius >= 0), so its
  // margin is at most the nominal one; and the true trajectory lies in the
  // tube (Theorem 1, no violation in run 0), so its margin is at least the
  // tube's.
  const double tube = f["tube"]["margin"].get<double>();
  EXPECT_LE(tube, nominal_margin + 1e-12);
  EXPECT_GE(true_margin, tube - 1e-9);
  EXPECT_NEAR(j["feasibility_margin"].get<double>(), std::min({true_margin, nominal_margin, tube}),
              1e-9);
}

// (11): the optimistic cost is at most the nominal one, for the inscribed
// box (the reported optimistic_cost, an upper bound on J~*_T) and for the
// smooth ball (J~*_T itself): g = 0 is a point of each set and the
// optimistic solve starts from the nominal solution. The circumscribed box
// is reported but not asserted: with this OCP solver its local optimum
// came out ABOVE the nominal cost on the unicycle (docs/examples.md).
void ExpectOptimisticBelowNominal(const nlohmann::json& j) {
  const auto& o = j["optimistic"];
  for (const char* set : {"inscribed_box", "smooth_ball"}) {
    const auto& s = o[set];
    EXPECT_TRUE(s["nominal_converged"].get<bool>()) << set;
    EXPECT_TRUE(s["optimistic_converged"].get<bool>()) << set;
    const double nominal = s["nominal_cost"].get<double>();
    EXPECT_GT(nominal, 0.0) << set;
    EXPECT_LE(s["optimistic_cost"].get<double>(), nominal) << set;
    EXPECT_TRUE(s["below_nominal"].get<bool>()) << set;
    EXPECT_TRUE(std::isfinite(s["true_cost"].get<double>())) << set;
  }
  EXPECT_EQ(o["circumscribed_box"]["below_nominal"].get<bool>(),
            o["circumscribed_box"]["optimistic_cost"].get<double>() <=
                o["circumscribed_box"]["nominal_cost"].get<double>());
  // The inscribed box and the ball keep |g| <= mu (6).
  EXPECT_LE(o["inscribed_box"]["max_uncertainty"].get<double>(),
            j["mu"].get<double>() * (1 + 1e-12));
  EXPECT_LE(o["smooth_ball"]["max_uncertainty"].get<double>(), j["mu"].get<double>() * (1 + 1e-12));
  EXPECT_EQ(j["optimistic_cost"], o["inscribed_box"]["optimistic_cost"]);
}

// The files of --out: the report (the same as stdout), the logs and, with
// plots, PNG and SVG figures.
void ExpectOutputs(const nlohmann::json& j, const std::string& dir, const std::string& stem,
                   const std::vector<std::string>& figures) {
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir + "/" + stem + ".json")), j);
  for (const char* f :
       {"closed_loop.json", "trajectory.csv", "nominal.csv", "boundaries.csv", "covers.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  const auto b = ReadCsv(dir + "/boundaries.csv");
  EXPECT_EQ(static_cast<int>(b.at("k").size()), j["horizons_per_run"].get<int>());
  for (const std::string& fig : figures) {
    const std::string png = Slurp(dir + "/" + fig + ".png");
    EXPECT_GT(png.size(), 10000u) << fig;
    EXPECT_EQ(png.substr(1, 3), "PNG") << fig;
    EXPECT_NE(Slurp(dir + "/" + fig + ".svg").find("<svg"), std::string::npos) << fig;
  }
}

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/examples_test_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// Under the sanitizers the two Monte Carlo tests below take fewer runs: the
// runs differ only in their seeds, so memory and UB errors show in the first
// few, and 50 and 200 runs took 129 s and 177 s under ASan
// (tests/CMakeLists.txt). The Release suite runs them all.
#ifdef SPHERECOVER_INSTRUMENTED
constexpr int kUnicycleRuns = 10, kDoubleIntegratorRuns = 20;
#else
constexpr int kUnicycleRuns = 50, kDoubleIntegratorRuns = 200;  // the latter: the default
#endif

TEST(ExamplesCli, UnicycleMonteCarloSectionIvAndFiles) {
  SKIP_WITHOUT_EXAMPLES();
  const std::string dir = FreshDir("unicycle");
  const Result r =
      RunExample(kUnicycle, "--json --runs " + std::to_string(kUnicycleRuns) + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ExpectDefaultsHold(j, 3, "A3*", kUnicycleRuns);
  // L = v_max exactly (|df/dx|_2 = |v|), and l = v_max / 2 (the symmetric
  // part of df/dx has the eigenvalues 0 and +-|v|/2).
  EXPECT_EQ(j["L"].get<double>(), j["v_max"].get<double>());
  EXPECT_DOUBLE_EQ(j["rates"]["l_exact"].get<double>(), j["v_max"].get<double>() / 2);
  EXPECT_EQ(j["position_dim"], 2);
  ExpectOutputs(j, dir, "unicycle", {"unicycle", "unicycle_cover"});
  ExpectFeasibilityAgrees(j, dir, 2);
  ExpectOptimisticBelowNominal(j);

  // (10) with V = 5 |p - p*|^2, q = 0.1 V: in closed form c(x) = -10 v_max
  // |e . h| + 10 mu |e| + 0.5 |e|^2 (e = p - p*, h the heading).
  const auto& c = j["clf"];
  EXPECT_EQ(c["kind"], "empirical");
  EXPECT_EQ(j["clf_samples"].get<int>(), 4000);
  const double mu = j["mu"].get<double>(), vmax = j["v_max"].get<double>();
  const std::vector<double> gl = j["world"]["goal"].get<std::vector<double>>();
  auto closed_form = [&](const std::vector<double>& x) {
    const double ex = x[0] - gl[0], ey = x[1] - gl[1], e = std::hypot(ex, ey);
    return -10 * vmax * std::abs(ex * std::cos(x[2]) + ey * std::sin(x[2])) + 10 * mu * e +
           0.5 * e * e;
  };
  const auto worst_state = c["worst_state"].get<std::vector<double>>();
  EXPECT_NEAR(c["worst"].get<double>(), closed_form(worst_state), 1e-9);
  // A nonholonomic robot facing sideways cannot decrease V: (10) fails, and
  // only where |cos a| < (mu + 0.05 |e|) / v_max.
  EXPECT_FALSE(c["holds"].get<bool>());
  EXPECT_GT(c["worst"].get<double>(), 0.0);
  EXPECT_GT(c["failing"].get<int>(), 0);
  const auto& fw = c["failing_where"];
  EXPECT_LE(fw["max_abs_cos"].get<double>(),
            (mu + 0.05 * fw["goal_distance_max"].get<double>()) / vmax + 1e-12);
  // The supremum of the closed form over the set is at cos a = 0, |e| as
  // large as the workspace allows (R0 + |p*|): the ascent must come close.
  const double emax = j["world"]["workspace_radius"].get<double>() + std::hypot(gl[0], gl[1]);
  const double sup = 10 * mu * emax + 0.5 * emax * emax;
  EXPECT_LE(c["worst"].get<double>(), sup + 1e-9);
  EXPECT_GE(c["worst"].get<double>(), 0.95 * sup);
}

// The default Monte Carlo is 200 runs (seeds 1..200), here of one horizon
// each: the 200 x 12 default is measured in docs/examples.md.
TEST(ExamplesCli, UnicycleDefaultIs200Runs) {
  SKIP_WITHOUT_EXAMPLES();
  const Result r = RunExample(kUnicycle, "--json --horizons 1 --clf-samples 10");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 200);
  EXPECT_EQ(j["seeds"]["first"], 1);
  EXPECT_EQ(j["seeds"]["last"], 200);
  EXPECT_EQ(j["horizons_total"], 200);
  EXPECT_EQ(j["violations"], 0);
  EXPECT_LE(j["max_boundary_deviation"].get<double>(), j["first_bound"].get<double>());
}

TEST(ExamplesCli, DoubleIntegratorMonteCarloSectionIvAndFiles) {
  SKIP_WITHOUT_EXAMPLES();
  const std::string dir = FreshDir("double_integrator");
#ifdef SPHERECOVER_INSTRUMENTED
  const std::string runs = " --runs " + std::to_string(kDoubleIntegratorRuns);
#else
  const std::string runs;                                       // the default, 200
#endif
  const Result r = RunExample(kDoubleIntegrator, "--json" + runs + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ExpectDefaultsHold(j, 6, "best", kDoubleIntegratorRuns);
  EXPECT_EQ(j["position_dim"], 3);
  // The saturated PD closed loop: L = sigma_max([0 1; -k1 -k2]), here from
  // the closed form sigma^2 = (s + sqrt(s^2 - 4 k1^2)) / 2, s = 1 + k1^2 +
  // k2^2 (M'M has trace s and determinant k1^2).
  ASSERT_TRUE(j.contains("feedback")) << "the default policy is the PD feedback";
  const double k1 = j["feedback"]["k1"].get<double>(), k2 = j["feedback"]["k2"].get<double>();
  const double s = 1 + k1 * k1 + k2 * k2;
  EXPECT_NEAR(j["L"].get<double>(), std::sqrt((s + std::sqrt(s * s - 4 * k1 * k1)) / 2), 1e-12);
  // l: the larger of 1/2 (an axis whose input saturates: [0 1; 0 0]) and
  // the largest eigenvalue of the symmetric part of [0 1; -k1 -k2].
  const Eigen::Matrix2d m = (Eigen::Matrix2d() << 0, (1 - k1) / 2, (1 - k1) / 2, -k2).finished();
  EXPECT_NEAR(j["rates"]["l_exact"].get<double>(),
              std::max(0.5, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues()[1]),
              1e-12);
  // Every plan of every horizon was computed: N of the steady mouth per
  // horizon after the first (whose mouth R1 < eps is one ball).
  EXPECT_EQ(j["n_centers_first"], 1);
  EXPECT_EQ(j["plans_total"].get<int>(),
            j["runs"].get<int>() *
                (1 + (j["horizons_per_run"].get<int>() - 1) * j["n_centers"].get<int>()));
  ExpectOutputs(j, dir, "double_integrator", {"double_integrator"});
  ExpectFeasibilityAgrees(j, dir, 3);
  ExpectOptimisticBelowNominal(j);

  // (10) with V = x~' (P (x) I3) x~: P solves M' P + P M = -I, checked
  // here; c at the worst state recomputed from the closed form
  //   c = 2 (a e + b v) . v - 2 a_max |b e + c v|_1 + 2 mu |P x~| + 0.1 V.
  const auto& c = j["clf"];
  EXPECT_EQ(c["kind"], "empirical");
  EXPECT_EQ(j["clf_samples"].get<int>(), 4000);
  const double a = c["P"][0][0].get<double>(), b = c["P"][0][1].get<double>(),
               cc = c["P"][1][1].get<double>();
  EXPECT_EQ(c["P"][1][0].get<double>(), b);
  // M' P + P M with M = [0 1; -k1 -k2].
  EXPECT_NEAR(-2 * k1 * b, -1.0, 1e-12);
  EXPECT_NEAR(a - k1 * cc - k2 * b, 0.0, 1e-12);
  EXPECT_NEAR(2 * (b - k2 * cc), -1.0, 1e-12);
  const double mu = j["mu"].get<double>(), amax = j["a_max"].get<double>();
  const std::vector<double> gl = j["world"]["goal"].get<std::vector<double>>();
  auto closed_form = [&](const std::vector<double>& x) {
    double gp_v = 0, l1 = 0, n2 = 0, V = 0;
    for (int i = 0; i < 3; ++i) {
      const double e = x[i] - gl[i], v = x[3 + i];
      const double gp = 2 * (a * e + b * v), gv = 2 * (b * e + cc * v);
      gp_v += gp * v;
      l1 += std::abs(gv);
      n2 += gp * gp + gv * gv;
      V += a * e * e + 2 * b * e * v + cc * v * v;
    }
    return gp_v - amax * l1 + mu * std::sqrt(n2) + 0.1 * V;
  };
  EXPECT_NEAR(c["worst"].get<double>(), closed_form(c["worst_state"].get<std::vector<double>>()),
              1e-9);
  EXPECT_EQ(c["holds"].get<bool>(), c["worst"].get<double>() <= 0.0);
  // Where the samples fail: far from the goal, moving away from it faster
  // than a_max can brake for V to fall at the rate q demands.
  const auto& fw = c["failing_where"];
  EXPECT_EQ(fw["moving_away_from_goal"], c["failing"]);
  // Near the goal (10) must fail for the g of the position equation, which
  // no input reaches: the witness on v = -(b / c) e has c > 0, by the
  // closed form too.
  const auto& w = c["near_goal"]["witness"];
  EXPECT_GT(w["c"].get<double>(), 0.0);
  EXPECT_NEAR(w["c"].get<double>(), closed_form(w["state"].get<std::vector<double>>()), 1e-12);
  EXPECT_EQ(c["near_goal"]["kind"], "empirical");
}

// --out refuses to replace a user's file that differs without --force,
// leaving it alone, and replaces it with --force.
TEST(ExamplesCli, OutRefusesToOverwriteWithoutForce) {
  SKIP_WITHOUT_EXAMPLES();
  const std::vector<std::pair<std::string, std::string>> examples{
      {kUnicycle, "unicycle"}, {kDoubleIntegrator, "double_integrator"}};
  for (const auto& [binary, stem] : examples) {
    const std::string dir = FreshDir("overwrite_" + stem);
    std::filesystem::create_directories(dir);
    const std::string mine = dir + "/trajectory.csv";
    { std::ofstream(mine) << "my own file\n"; }
    const std::string quick = " --runs 1 --horizons 2 --clf-samples 10 --no-plots --out " + dir;
    const Result refused = RunExample(binary, quick, true);
    EXPECT_EQ(refused.code, 2) << stem << ": " << refused.out;
    EXPECT_NE(refused.out.find("--force"), std::string::npos) << refused.out;
    EXPECT_NE(refused.out.find("trajectory.csv"), std::string::npos) << refused.out;
    EXPECT_EQ(Slurp(mine), "my own file\n");
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + stem + ".json"))
        << "nothing is written when refused";
    const Result forced = RunExample(binary, quick + " --force", true);
    EXPECT_EQ(forced.code, 0) << stem << ": " << forced.out;
    EXPECT_EQ(Slurp(mine).rfind("horizon,t,x0", 0), 0u) << stem;
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + stem + ".json"));
  }
}

// The controller is told mu, the true g is ten times larger: the deviation
// leaves the tube mouth and each such boundary must be reported.
TEST(ExamplesCli, ATooSmallMuIsReportedAsViolations) {
  SKIP_WITHOUT_EXAMPLES();
  for (const char* binary : {kUnicycle, kDoubleIntegrator}) {
    const Result told = RunExample(binary, "--json --runs 1 --horizons 1");
    ASSERT_EQ(told.code, 0) << binary << ": " << told.out;
    const double mu = nlohmann::json::parse(told.out)["mu"].get<double>();
    const Result r =
        RunExample(binary, "--json --runs 4 --horizons 10 --true-mu " + std::to_string(10 * mu));
    EXPECT_EQ(r.code, 1) << binary << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["violations"].get<int>(), 0) << binary;
    EXPECT_FALSE(j["deviation_within_bound"].get<bool>()) << binary;
    // A violation leaves its tube mouth (after one, the controller re-plans
    // from the measured state, so the next mouth is the smaller R1).
    EXPECT_GT(j["max_deviation_ratio"].get<double>(), 1.0) << binary;
    EXPECT_TRUE(j["perturbation_bound_exceeded"].get<bool>()) << binary;
  }
}

TEST(ExamplesCli, BadFlagsAreUsageErrors) {
  SKIP_WITHOUT_EXAMPLES();
  for (const char* binary : {kUnicycle, kDoubleIntegrator}) {
    for (const char* args :
         {"--runs 0", "--horizons -1", "--mu -1", "--no-such-flag", "--clf-samples 0"}) {
      const Result r = RunExample(binary, args, true);
      EXPECT_EQ(r.code, 2) << binary << " " << args << ": " << r.out;
    }
  }
  const Result r = RunExample(kDoubleIntegrator, "--lattice A3*", true);
  EXPECT_EQ(r.code, 2) << r.out;  // a 3-D lattice for a 6-D mouth
  // --out naming a file, not a directory: refused before any work, naming
  // the flag and the path.
  const std::string file = ::testing::TempDir() + "/examples_test_not_a_directory";
  { std::ofstream(file) << "x\n"; }
  const Result f = RunExample(kUnicycle, "--runs 1 --horizons 1 --out " + file, true);
  EXPECT_EQ(f.code, 2) << f.out;
  EXPECT_NE(f.out.find("--out"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("not a directory"), std::string::npos) << f.out;
}

}  // namespace examples_test
