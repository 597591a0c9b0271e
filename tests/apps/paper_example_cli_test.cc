// Copyright 2026 The spherecover Authors.
// `spherecover paper-example`: the paper's Sec. V numbers (independent
// oracles: the paper's printed values, and the disk-covering records that
// bound the refined count), a closed loop within its bound, files written
// safely, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/cli_run.h"

namespace paper_example_cli_test {

using Result = spherecover::testing::CliRun;

// Runs the program; stdout only (stderr is merged when merge is true).
Result RunCli(const std::string& args, bool merge = false) {
  return spherecover::testing::Spherecover(args, merge ? spherecover::testing::Stderr::kMerged
                                                       : spherecover::testing::Stderr::kDiscarded);
}

const char* kQuick = "--horizons 20 --variant-horizons 400 --lipschitz-samples 400";

TEST(PaperExampleCli, ReproducesSectionV) {
  const Result r = RunCli(std::string("paper-example --json ") + kQuick);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  // The paper prints R1 = 0.0117 and R2 = 0.0275 (its R2 uses eps rounded
  // to 0.0117: 0.0117 (e^0.3 + 1) = 0.02749; with eps = R1 unrounded it is
  // 0.027404). Both agree with ours to the paper's three digits.
  EXPECT_NEAR(j["R1"].get<double>(), 0.0117, 5e-5);
  EXPECT_NEAR(j["R2"].get<double>(), 0.0275, 1e-4);
  EXPECT_EQ(j["N_paper_placement"], 13);  // the paper's Fig. 4
  EXPECT_LT(j["N_optimized"].get<int>(), 13);
  EXPECT_LT(j["N_refined"].get<int>(), j["N_optimized"].get<int>());
  // Fewest disks: eps / R2 = 0.4256 lies between the record radii for 9 and
  // 8 disks covering the unit disk, r9 = 0.414214 and r8 = 0.445042
  // (Fejes Toth 2005 / Nurmela and Ostergard 2000 tables), so 9 is the
  // fewest that any known covering allows and 8 is impossible by them.
  const double ratio = j["eps"].get<double>() / j["R2"].get<double>();
  ASSERT_GT(ratio, 0.414214);
  ASSERT_LT(ratio, 0.445042);
  EXPECT_EQ(j["N_refined"], 9);
  EXPECT_EQ(j["covers"]["refined"]["kind"], "exact");
  EXPECT_EQ(j["horizons"], 20);
  EXPECT_EQ(j["violations"], 0);
  EXPECT_LE(j["max_boundary_deviation"].get<double>(), j["bound"].get<double>());
  EXPECT_EQ(j["closed_loop_paper_placement"]["violations"], 0);
  EXPECT_EQ(j["closed_loop"]["collisions"], 0);
  // The first boundary needs no cover (R1 = eps), the second uses it.
  EXPECT_EQ(j["closed_loop"]["first_boundaries"][0]["n_centers"], 1);
  EXPECT_EQ(j["closed_loop"]["first_boundaries"][1]["n_centers"], 9);
  EXPECT_EQ(j["closed_loop_paper_placement"]["first_boundaries"][1]["n_centers"], 13);
  ASSERT_EQ(j["L_estimated"].size(), 4u);
  for (const auto& l : j["L_estimated"]) EXPECT_EQ(l["kind"], "estimated");
  // The Lipschitz estimate falls as the margin from the obstacles grows.
  EXPECT_GT(j["L_estimated"][0]["value"].get<double>(), j["L_estimated"][3]["value"].get<double>());
  // Both rates at each margin: l <= L (mu_2(J) <= |J|_2 at every point),
  // the bounds are (8) with each rate, written out here, and a smaller rate
  // never needs more centres.
  ASSERT_EQ(j["rates"].size(), 4u);
  const double eps = j["eps"].get<double>(), mu = 0.1, delta = 0.1;
  auto steady = [&](double rate) {
    const double e = std::exp(rate * delta);
    return (eps * e +
            mu * (e - 1.0) / rate);  // (8): R = eps e^{L delta} + mu (e^{L delta} - 1) / L
  };
  for (std::size_t i = 0; i < j["rates"].size(); ++i) {
    const auto& rate = j["rates"][i];
    SCOPED_TRACE("margin " + std::to_string(rate["margin"].get<double>()));
    EXPECT_EQ(rate["L"].get<double>(), j["L_estimated"][i]["value"].get<double>());
    EXPECT_LE(rate["l"].get<double>(), rate["L"].get<double>());
    EXPECT_NEAR(rate["bound_L"].get<double>(), steady(rate["L"].get<double>()), 1e-12);
    EXPECT_NEAR(rate["bound_l"].get<double>(), steady(rate["l"].get<double>()), 1e-12);
    EXPECT_LE(rate["N_l"].get<int>(), rate["N_L"].get<int>());
    EXPECT_GE(rate["N_l"].get<int>(), 1);
  }
  EXPECT_EQ(j["variant"]["violations"], 0);
  EXPECT_EQ(j["variant"]["L_kind"], "estimated");
}

// The smallest distance from the polyline through knots (the trajectory of
// the single integrator with piecewise-constant u + g) to the obstacles'
// surfaces and to the workspace boundary, from the world in the JSON.
double PolylineMargin(const nlohmann::json& knots, const nlohmann::json& world) {
  const double r0 = world["workspace_radius"].get<double>();
  const double c0x = world["workspace_center"][0].get<double>(),
               c0y = world["workspace_center"][1].get<double>();
  double margin = 1e300;
  for (std::size_t i = 0; i < knots.size(); ++i) {
    const double x = knots[i][0].get<double>(), y = knots[i][1].get<double>();
    margin = std::min(margin, r0 - std::hypot(x - c0x, y - c0y));
    if (i == 0) continue;
    const double ax = knots[i - 1][0].get<double>(), ay = knots[i - 1][1].get<double>();
    const double dx = x - ax, dy = y - ay;
    for (const auto& o : world["obstacles"]) {
      const double cx = o["center"][0].get<double>(), cy = o["center"][1].get<double>();
      const double d2 = dx * dx + dy * dy;
      const double t = d2 > 0 ? std::clamp(((cx - ax) * dx + (cy - ay) * dy) / d2, 0.0, 1.0) : 0.0;
      margin = std::min(margin,
                        std::hypot(ax + t * dx - cx, ay + t * dy - cy) - o["radius"].get<double>());
    }
  }
  return margin;
}

// Sec. IV: the keys of issue 7, and Lemma 1 with the obstacle-aware OCP
// from (0.4, 0.6): both plans clear of the obstacle by distances computed
// here from the knots, phi decreasing along the optimistic plan, J~* <= J*;
// and the terminal-only OCP's plans through the obstacle as the contrast.
TEST(PaperExampleCli, SectionIvLemma1WithTheObstacleAwareOcp) {
  const Result r = RunCli(std::string("paper-example --json ") + kQuick);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"clf_worst", "clf_samples", "feasibility_margin", "optimistic_cost"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["feasibility_margin"].get<double>(), 0.0);
  EXPECT_LE(j["clf_worst"].get<double>(), 1e-9);
  const auto& o = j["optimistic"];
  EXPECT_EQ(j["optimistic_cost"], o["optimistic_cost"]);
  EXPECT_TRUE(o["optimistic_converged"].get<bool>());
  EXPECT_TRUE(o["nominal_solve"]["converged"].get<bool>());
  EXPECT_TRUE(o["optimistic_solve"]["converged"].get<bool>());
  EXPECT_LT(o["nominal_solve"]["iterations"].get<int>(), 60);
  EXPECT_LT(o["optimistic_solve"]["iterations"].get<int>(), 120);
  EXPECT_LE(o["optimistic_cost"].get<double>(), o["nominal_cost"].get<double>() + 1e-9);
  EXPECT_TRUE(o["lemma1_optimistic_feasible"].get<bool>());
  EXPECT_TRUE(o["lemma1_premise_V_decreasing"].get<bool>());
  EXPECT_LT(o["V_along_optimistic"]["max_increase"].get<double>(), 0.0);
  EXPECT_LE(o["V_along_optimistic"]["max_above_start"].get<double>(), 0.0);
  ASSERT_EQ(o["optimistic_states"].size(), 11u);
  ASSERT_EQ(o["nominal_states"].size(), 11u);
  EXPECT_EQ(o["optimistic_states"][0], j["start"]);
  const double optimistic_margin = PolylineMargin(o["optimistic_states"], j["world"]);
  const double nominal_margin = PolylineMargin(o["nominal_states"], j["world"]);
  EXPECT_GT(optimistic_margin, 0.05);
  EXPECT_GT(nominal_margin, 0.05);
  EXPECT_NEAR(o["optimistic_margin"].get<double>(), optimistic_margin, 1e-9);
  EXPECT_NEAR(o["nominal_margin"].get<double>(), nominal_margin, 1e-9);
  // Both detours were solved (the start is on the ray through the obstacle).
  ASSERT_EQ(o["candidates"].size(), 2u);
  for (const auto& c : o["candidates"])
    EXPECT_GT(c["nominal_margin"].get<double>(), 0.0) << c.dump();
  const auto& t = j["optimistic_terminal_only"];
  EXPECT_FALSE(t["lemma1_optimistic_feasible"].get<bool>());
  EXPECT_LT(t["optimistic_margin"].get<double>(), -0.05);
  EXPECT_LE(t["optimistic_cost"].get<double>(), t["nominal_cost"].get<double>() + 1e-9);
}

TEST(PaperExampleCli, WritesLogsAndRefusesToOverwrite) {
  const std::string dir = ::testing::TempDir() + "/paper_example_out";
  std::filesystem::remove_all(dir);
  const Result r = RunCli(std::string("paper-example --no-plots --out ") + dir + " " + kQuick);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f :
       {"paper_example.json", "trajectory.csv", "nominal.csv", "boundaries.csv", "covers.csv",
        "phi_grid.csv", "paper_placement_boundaries.csv", "variant_boundaries.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  // Timings differ between runs, so the second run's files differ: refused.
  const Result again =
      RunCli(std::string("paper-example --no-plots --out ") + dir + " " + kQuick, true);
  EXPECT_EQ(again.code, 2) << again.out;
  EXPECT_NE(again.out.find("--force"), std::string::npos) << again.out;
}

TEST(PaperExampleCli, BadInput) {
  struct Case {
    const char* args;
    const char* message;
  } cases[] = {{"paper-example --start 0.2,0.3", "--start"},
               {"paper-example --start 2,0", "--start"},
               {"paper-example --start 0.4", "--start"},
               {"paper-example --start nan,0.5", "--start"},
               {"paper-example --horizons 1", "--horizons"},
               {"paper-example --variant-gain -1", "--variant-gain"},
               {"paper-example --obstacle-ring 0", "--obstacle-ring"},
               {"paper-example --obstacle-weight nan", "--obstacle-weight"}};
  for (const Case& c : cases) {
    const Result r = RunCli(c.args, true);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << ": " << r.out;
  }
}

}  // namespace paper_example_cli_test
