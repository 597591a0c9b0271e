// Copyright 2026 The spherecover Authors.
//
// `spherecover study` as a user runs it: a small grid over every dimension
// 2..24 with the documented fields (docs/study.md, "Reproducing"), resume (a
// rerun computes nothing and leaves the file as it is; an interrupted file is
// completed), rows that do not depend on the thread count apart from the
// *_seconds fields, and one-line errors with exit code 2 naming the flag and
// the value.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/cli_run.h"

namespace study_cli_test {

namespace fs = std::filesystem;

using spherecover::testing::CliRun;
using spherecover::testing::Slurp;

CliRun Spherecover(const std::string& args) { return spherecover::testing::Spherecover(args); }

int ResultsComputed(const CliRun& r) {
  int count = 0;
  for (auto at = r.err.find("study: ["); at != std::string::npos;
       at = r.err.find("study: [", at + 1))
    ++count;
  return count;
}

// The deterministic part: rows and budgets without the *_seconds fields
// (the "timings" section is measured as a whole).
nlohmann::json Deterministic(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  nlohmann::json out;
  for (const char* section : {"rows", "budgets"}) {
    nlohmann::json rows = j[section];
    for (auto& row : rows) {
      for (auto it = row.begin(); it != row.end();) {
        const std::string k = it.key();
        if (k.size() >= 8 && k.compare(k.size() - 8, 8, "_seconds") == 0)
          it = row.erase(it);
        else
          ++it;
      }
    }
    out[section] = rows;
  }
  return out;
}

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
  fs::remove_all(dir);
  return dir;
}

// Small: one grid point and one budget per dimension, one timing sample, and
// estimates from 100 paths (what these tests check does not depend on their
// precision, and 4000 cost minutes under the sanitizers).
const char* kGrid =
    "study --l-delta 0.3 --mu-ratio 0.5 --budgets 10 --timing-samples 1 --work-budget 1e6 "
    "--estimate-paths 100 --one-sided-rate 1 --no-plots";

TEST(StudyCliTest, EveryDimensionHasARowAndTheRunResumes) {
  const std::string dir = FreshDir("study_cli");
  const std::string file = dir + "/study.json";
  const CliRun first = Spherecover(std::string(kGrid) + " --threads 2 --json --out " + dir);
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(ResultsComputed(first), 3 * 23) << first.err;
  const auto printed = nlohmann::json::parse(first.out);
  ASSERT_EQ(printed["rows"].size(), 23u);
  for (int n = 2; n <= 24; ++n) {
    const auto& row = printed["rows"][n - 2];
    EXPECT_EQ(row["dim"], n);
    for (const char* f : {"dim", "lattice", "ratio", "n_centers", "exact", "steady_bound",
                          "uncovered_bound_after_k", "policy_seconds", "horizon_seconds",
                          "delta_seconds", "n_centers_from", "cfr_bound"}) {
      EXPECT_TRUE(row.contains(f)) << "n = " << n << ": " << f;
    }
    EXPECT_FALSE(row["n_centers"].is_null()) << n;
    EXPECT_TRUE(row["policy_seconds"].is_number()) << n;
    EXPECT_EQ(row["steady_bound"], row["ratio"]);
    EXPECT_GT(row["uncovered_bound_after_k"].get<double>(), row["steady_bound"].get<double>());
  }
  EXPECT_EQ(printed["rows"][22]["exact"], false);  // n = 24: an estimate, marked
  EXPECT_EQ(printed["budgets"].size(), 23u);
  EXPECT_EQ(printed["timings"].size(), 23u);
  EXPECT_TRUE(fs::exists(dir + "/study.csv"));
  EXPECT_TRUE(fs::exists(dir + "/study_budgets.csv"));
  const std::string full = Slurp(file);

  // Rerun: everything reused, the file left exactly as it is.
  const CliRun again = Spherecover(std::string(kGrid) + " --out " + dir);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(ResultsComputed(again), 0) << again.err;
  EXPECT_NE(again.err.find("69 already in"), std::string::npos) << again.err;
  EXPECT_EQ(Slurp(file), full);
  EXPECT_NE(again.out.find("Budgets"), std::string::npos) << again.out;  // the text report

  // An interrupted run: drop some results and resume.
  nlohmann::json partial = nlohmann::json::parse(full);
  partial["rows"].erase(partial["rows"].begin() + 5);
  partial["rows"].erase(partial["rows"].begin());
  partial["budgets"].erase(partial["budgets"].begin() + 3);
  std::ofstream(file) << partial.dump(1);
  const CliRun resumed = Spherecover(std::string(kGrid) + " --threads 2 --out " + dir);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(ResultsComputed(resumed), 3) << resumed.err;
  EXPECT_EQ(Deterministic(Slurp(file)), Deterministic(full));

  // Other options for stored results: refused unless --force.
  const CliRun other = Spherecover(
      "study --dims 2 --l-delta 0.3 --mu-ratio 0.5 --budgets 10 --timing-samples 1 "
      "--work-budget 2e6 --estimate-paths 100 --no-plots --out " +
      dir);
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_NE(other.err.find("--force"), std::string::npos) << other.err;
  fs::remove_all(dir);
}

// The quick grid refines up to 4-D (in 4-D from the shell cover), and the
// refined count names what it started from. Both rows checked are optimal,
// by independent results:
//   3-D, r = e^0.05 + (e^0.05 - 1) = 1.1025: four balls cover at most
//   r = 1/sqrt(8/9) = 1.0607 (the regular simplex is the optimal 4-ball
//   cover), five cover up to sqrt(5)/2 = 1.118 (r_5(B^3) = sin theta_5,
//   theta_5 = arctan 2, Schuette's optimal 5-cap covering of S^2), so 5;
//   4-D, r = e^0.02 + (e^0.02 - 1) = 1.0404: n + 1 = 5 balls cover at most
//   1/sqrt(1 - 1/n^2) = 1.0328 (Euler's inequality for the simplex), so at
//   least 6, which is what the refinement of the cross-polytope (8) finds.
// A third row is refined from more than 10 centres (the grid's limit is the
// covering table's 30): 3-D at r = 2 e^0.2 - 1 = 1.4428, from the 15 of
// optimised A3*.
TEST(StudyCliTest, RowsUpToFourDimensionsAreRefinedAndNameTheirStart) {
  const std::string dir = FreshDir("study_cli_refined");
  const CliRun r = Spherecover(
      "study --dims 3,4 --l-delta 0.02,0.05,0.2 --mu-ratio 1 --budgets 10 --timing-samples 1 "
      "--estimate-paths 100 --one-sided-rate 1 --no-plots --out " +
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = nlohmann::json::parse(Slurp(dir + "/study.json"))["rows"];
  auto row = [&](int n, double a) {
    for (const auto& x : rows) {
      if (x["dim"] == n && x["l_delta"] == a) return x;
    }
    ADD_FAILURE() << "no row n = " << n << ", L delta = " << a;
    return nlohmann::json();
  };
  const auto three = row(3, 0.05), four = row(4, 0.02);
  EXPECT_NEAR(three["ratio"].get<double>(), 1.1025, 1e-4);
  EXPECT_EQ(three["n_centers"], 5) << three.dump(1);
  EXPECT_EQ(three["n_centers_from"], "refined");
  EXPECT_EQ(three["n_centers_lattice"], "A3*");  // from the optimised lattice cover
  EXPECT_EQ(three["n_shell"], 6);                // the octahedron, beaten
  EXPECT_NEAR(four["ratio"].get<double>(), 1.0404, 1e-4);
  EXPECT_EQ(four["n_centers"], 6) << four.dump(1);
  EXPECT_EQ(four["n_centers_from"], "refined");
  EXPECT_EQ(four["n_centers_lattice"], "cross-polytope");  // the shell it started from
  EXPECT_EQ(four["n_shell"], 8);
  const auto wide = row(3, 0.2);
  EXPECT_NEAR(wide["ratio"].get<double>(), 1.4428, 1e-4);
  EXPECT_GT(wide["n_optimized"].get<int>(), 10) << wide.dump(1);
  EXPECT_EQ(wide["n_centers_from"], "refined") << wide.dump(1);
  EXPECT_LT(wide["n_centers"].get<int>(), wide["n_optimized"].get<int>());
  EXPECT_TRUE(wide["n_refined_exact"].get<bool>());
  EXPECT_NE(wide["n_refined_method"].get<std::string>().find("certificate exact"),
            std::string::npos)
      << wide["n_refined_method"];
  fs::remove_all(dir);
}

// A stored row computed with refinement in 2-D only is still reused where
// that makes no difference: the file of data/study (2-D and 5-D rows of
// refine_max_dim 2, 3-D rows of 4) is rerun with nothing to compute.
TEST(StudyCliTest, StoredRowsAreReusedWhereTheRefinedDimensionsMakeNoDifference) {
  const std::string stored = FreshDir("study_cli_stored");
  fs::create_directories(stored);
  fs::copy_file(std::string(SPHERECOVER_TEST_DATA_DIR) + "/study/study.json",
                stored + "/study.json");
  const CliRun again = Spherecover(
      "study --dims 2,3,5 --l-delta 0.01,0.02,0.05,0.1,0.2,0.3,0.5,1 --mu-ratio 0.25,0.5,1,2 "
      "--budgets 10,100,1000,10000,100000 --work-budget 3e7 --timing-samples 5 --no-plots --out " +
      stored);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(ResultsComputed(again), 0) << again.err;
  fs::remove_all(stored);
}

TEST(StudyCliTest, RowsDoNotDependOnTheThreadCount) {
  const std::string one = FreshDir("study_cli_one"), two = FreshDir("study_cli_two");
  const std::string grid =
      "study --dims 2-4,23 --l-delta 0.1,1 --mu-ratio 2 --budgets 10,100 --timing-samples 1 "
      "--work-budget 1e6 --estimate-paths 100 --refine-max-count 10 --one-sided-rate 1 --no-plots";
  const CliRun a = Spherecover(grid + " --threads 1 --out " + one);
  const CliRun b = Spherecover(grid + " --threads 2 --out " + two);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(Deterministic(Slurp(one + "/study.json")), Deterministic(Slurp(two + "/study.json")));
  // 23-D at L delta = 1, mu/(L eps) = 2 (R*/eps = 6.15) needs more than
  // 2^63 balls: the stored count saturates (n_centers_saturated), and what
  // is printed says so instead of passing 2^63 - 1 off as a count.
  EXPECT_NE(a.err.find("N = > 9.2e18"), std::string::npos) << a.err;
  EXPECT_EQ(a.err.find("9223372036854775807"), std::string::npos) << a.err;
  EXPECT_EQ(a.out.find("9223372036854775807"), std::string::npos) << a.out;
  fs::remove_all(one);
  fs::remove_all(two);
}

// The figures are drawn by a script that receives --out as one argument,
// with no shell in between: a directory name with a quote, a space and a `$`
// reaches it unchanged (a shell command line with the path in single quotes
// broke on the quote). Needs python3-matplotlib, which tools/run.sh installs.
// The one-sided rate (study.h, OneSidedStudyPoint): with the default
// --one-sided-rate 0.5 each grid point (a, m) also gets the row at
// (a / 2, 2 m), and its "one_sided" field is that row. The oracles: Theorem
// 1 at the rate l = L / 2 written out here (R*/eps = e^(l delta) + (mu /
// (l eps)) (e^(l delta) - 1) with L = eps = 1), and the eps substituted
// into it for the budget's smallest R*.
TEST(StudyCliTest, RowsAtTheOneSidedRateAreTheRowsAtTheScaledPoint) {
  const std::string dir = FreshDir("study_cli_one_sided");
  const CliRun r = Spherecover(
      "study --dims 2,5 --l-delta 0.2 --mu-ratio 0.5 --budgets 10 --timing-samples 1 "
      "--work-budget 1e6 --estimate-paths 100 --refine-max-count 9 --no-plots --json --out " +
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 4u);  // (0.1, 1) and (0.2, 0.5) in each dimension
  const double l = 0.5, delta = 0.2, m = 0.5;
  const double ratio_l = std::exp(l * delta) + (m / l) * std::expm1(l * delta);
  int checked = 0;
  for (const auto& row : j["rows"]) {
    if (row["l_delta"] != 0.2) {
      EXPECT_EQ(row["l_delta"], 0.1);
      EXPECT_EQ(row["mu_ratio"], 1.0);
      EXPECT_NEAR(row["ratio"].get<double>(), ratio_l, 1e-14);
      continue;
    }
    ASSERT_TRUE(row.contains("one_sided")) << row.dump();
    const auto& o = row["one_sided"];
    EXPECT_EQ(o["rate_ratio"], 0.5);
    EXPECT_NEAR(o["ratio"].get<double>(), ratio_l, 1e-14);
    // The same dimension's row at (0.1, 1).
    for (const auto& other : j["rows"]) {
      if (other["dim"] == row["dim"] && other["l_delta"] == 0.1) {
        EXPECT_EQ(o["n_centers"], other["n_centers"]);
        EXPECT_EQ(o["uncovered_bound_after_k"], other["uncovered_bound_after_k"]);
        ++checked;
      }
    }
    // No more balls at the one-sided rate, whose mouth is smaller; in 5-D
    // fewer (40 D5 roots at 1.21 against 83 balls at 1.33).
    EXPECT_LE(o["n_centers"].get<double>(), row["n_centers"].get<double>()) << row.dump();
    if (row["dim"] == 5) {
      EXPECT_LT(o["n_centers"].get<double>(), row["n_centers"].get<double>());
    }
  }
  EXPECT_EQ(checked, 2);
  for (const auto& b : j["budgets"]) {
    const double rb = b["max_ratio"];
    for (const auto& p : b["by_l_delta"]) {
      const double a = p["l_delta"];
      const double eps = std::expm1(l * a) / l / (rb - std::exp(l * a));  // mu = L = 1
      const double bound = rb * eps;
      ASSERT_TRUE(p.contains("min_steady_bound_one_sided_over_mu_L")) << b.dump();
      if (rb > std::exp(l * a)) {
        EXPECT_NEAR(p["min_steady_bound_one_sided_over_mu_L"].get<double>(), bound, 1e-12 * bound);
        // The tube at l is never worse than at L.
        if (!p["min_steady_bound_over_mu_L"].is_null()) {
          EXPECT_LT(bound, p["min_steady_bound_over_mu_L"].get<double>());
        }
      }
    }
  }
  // The CSV columns.
  const std::string csv = Slurp(dir + "/study.csv");
  EXPECT_NE(csv.find("n_centers_one_sided"), std::string::npos);
  EXPECT_NE(Slurp(dir + "/study_budgets.csv").find("min_steady_bound_one_sided_over_mu_L"),
            std::string::npos);
  // --one-sided-rate 1: no rows at the scaled point, no one_sided fields.
  const CliRun none = Spherecover(
      "study --dims 2 --l-delta 0.2 --mu-ratio 0.5 --budgets 10 --timing-samples 1 "
      "--refine-max-count 9 --one-sided-rate 1 --no-plots --json");
  ASSERT_EQ(none.code, 0) << none.err;
  const nlohmann::json n = nlohmann::json::parse(none.out);
  ASSERT_EQ(n["rows"].size(), 1u);
  EXPECT_FALSE(n["rows"][0].contains("one_sided"));
  fs::remove_all(dir);
}

TEST(StudyCliTest, FiguresAreDrawnWhateverTheOutputDirectoryIsCalled) {
  const std::string dir = FreshDir("study it's $HOME");
  fs::create_directories(dir);
  std::string quoted = "'";
  for (char c : dir) quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  // At most 9 centres refined: the figures do not depend on it, and the
  // refined part of the B = 10 budget row takes seconds under the sanitizers.
  const CliRun r = Spherecover(
      "study --dims 2 --l-delta 0.1 --mu-ratio 0.5 --budgets 10 --refine-max-count 9 "
      "--timing-samples 1 --one-sided-rate 1 --out " +
      quoted);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("drawing the figures failed"), std::string::npos) << r.err;
  for (const char* f : {"study_counts.svg", "study_budget.png", "study_timing.svg"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f << "\n" << r.err;
  }
  fs::remove_all(dir);
}

TEST(StudyCliTest, BadInputExitsTwoNamingTheFlagAndTheValue) {
  struct Case {
    std::string args, flag, value;
  };
  const Case cases[] = {
      {"--dims 1-25", "--dims", "25"},
      {"--dims x", "--dims", "x"},
      {"--l-delta 0", "--l-delta", "0"},
      {"--l-delta nan", "--l-delta", "nan"},
      {"--l-delta 11", "--l-delta", "11"},
      {"--mu-ratio -1", "--mu-ratio", "-1"},
      {"--mu-ratio abc", "--mu-ratio", "abc"},
      {"--budgets 0", "--budgets", "0"},
      {"--budgets 1.5", "--budgets", "1.5"},
      {"--k 0", "--k", "0"},
      {"--cores 0", "--cores", "0"},
      {"--threads -1", "--threads", "-1"},
      {"--work-budget -5", "--work-budget", "-5"},
      {"--timing-samples -2", "--timing-samples", "-2"},
  };
  for (const Case& c : cases) {
    const CliRun r = Spherecover("study --no-plots " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << " -> " << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_NE(r.err.find(c.value), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << " -> " << r.err;
  }
}

}  // namespace study_cli_test
