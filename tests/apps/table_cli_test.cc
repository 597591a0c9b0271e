// Copyright 2026 The spherecover Authors.
//
// `spherecover table` as a user runs it: a tiny grid into a temporary
// directory, resume after an interrupted run (a table file holding only
// some of the rows), rows independent of the thread count, and one-line
// errors with exit code 2 naming the flag and the value.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/cli_run.h"

namespace table_cli_test {

namespace fs = std::filesystem;

using spherecover::testing::CliRun;
using spherecover::testing::Slurp;

CliRun Spherecover(const std::string& args) { return spherecover::testing::Spherecover(args); }

// Rows computed by a run: its stderr has one "table: [k/m]" line per row.
int RowsComputed(const CliRun& r) {
  int count = 0;
  for (std::size_t at = r.err.find("table: ["); at != std::string::npos;
       at = r.err.find("table: [", at + 1)) {
    ++count;
  }
  return count;
}

// The rows without their timings.
nlohmann::json Rows(const std::string& table_text) {
  nlohmann::json rows = nlohmann::json::parse(table_text)["rows"];
  for (auto& row : rows) {
    for (const char* f : {"seconds", "n_centered_seconds", "n_optimized_seconds",
                          "n_refined_seconds", "n_fewest_seconds"}) {
      row.erase(f);
    }
  }
  return rows;
}

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
  fs::remove_all(dir);
  return dir;
}

#ifdef SPHERECOVER_INSTRUMENTED
// The 2-D refinement's hops took most of these tests' 62 s and 42 s under
// the sanitizers (11c7d71); 20 run the same code.
const char* kGrid = "table --dims 1-2 --ratios 1.5,2.35 --refine-starts 10 --refine-hops 20";
#else
const char* kGrid = "table --dims 1-2 --ratios 1.5,2.35 --refine-starts 10";
#endif

TEST(TableCliTest, TinyGridResumesAnInterruptedRun) {
  const std::string dir = FreshDir("table_cli");
  const std::string file = dir + "/covering_table.json";
  const CliRun first = Spherecover(std::string(kGrid) + " --threads 2 --json --out " + dir);
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(RowsComputed(first), 4) << first.err;
  EXPECT_NE(first.err.find("computing 4"), std::string::npos) << first.err;
  // stdout: the requested rows, with the documented fields (data/tables/README.md).
  const auto printed = nlohmann::json::parse(first.out);
  ASSERT_EQ(printed.size(), 4u);
  for (const auto& row : printed) {
    for (const char* f : {"dim", "ratio", "lattice", "n_centered", "n_optimized", "n_refined",
                          "lower_bound", "cfr_bound", "n_centered_exact"}) {
      EXPECT_TRUE(row.contains(f)) << f;
    }
  }
  // The paper's example (Sec. V, Fig. 4): 13 centred hexagonal balls.
  EXPECT_EQ(printed[3]["dim"], 2);
  EXPECT_EQ(printed[3]["ratio"], 2.35);
  EXPECT_EQ(printed[3]["n_centered"], 13);
  EXPECT_EQ(printed[3]["n_centered_exact"], true);
  const std::string full = Slurp(file);
  ASSERT_EQ(Rows(full).size(), 4u);

  // Rerun: nothing to do, and the file is left as it is.
  const CliRun again = Spherecover(std::string(kGrid) + " --out " + dir);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(RowsComputed(again), 0) << again.err;
  EXPECT_NE(again.err.find("4 already in"), std::string::npos) << again.err;
  EXPECT_EQ(Slurp(file), full);
  EXPECT_NE(again.out.find("13"), std::string::npos) << again.out;  // the text table

  // An interrupted run leaves the rows finished so far: keep two of them.
  nlohmann::json partial = nlohmann::json::parse(full);
  partial["rows"].erase(partial["rows"].begin() + 3);
  partial["rows"].erase(partial["rows"].begin());
  std::ofstream(file) << partial.dump(2);
  const CliRun resumed = Spherecover(std::string(kGrid) + " --threads 2 --out " + dir);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(RowsComputed(resumed), 2) << resumed.err;
  EXPECT_EQ(Rows(Slurp(file)), Rows(full));

  // A larger grid adds only the new rows and keeps the others.
  const CliRun grown =
      Spherecover("table --dims 1-3 --ratios 1.5,2.35 --refine-starts 11 --out " + dir);
  EXPECT_EQ(grown.code, 2) << grown.err;  // other options than the stored rows
  EXPECT_NE(grown.err.find("--force"), std::string::npos) << grown.err;
  EXPECT_NE(grown.err.find("refine_starts 10 != 11"), std::string::npos) << grown.err;
  // refine_max_dim 2 against the stored 4 changes no row of n <= 2: reused.
  const CliRun same = Spherecover(std::string(kGrid) + " --refine-max-dim 2 --out " + dir);
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(RowsComputed(same), 0) << same.err;
  const CliRun wider = Spherecover(
      "table --dims 1,3 --ratios 1.25 --refine-starts 10 --refine-max-dim 2 --out " + dir);
  ASSERT_EQ(wider.code, 0) << wider.err;
  EXPECT_EQ(RowsComputed(wider), 2) << wider.err;
  EXPECT_EQ(Rows(Slurp(file)).size(), 6u);

  // --force recomputes the requested rows only.
  const CliRun forced = Spherecover(std::string(kGrid) + " --force --out " + dir);
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(RowsComputed(forced), 4) << forced.err;
  EXPECT_EQ(Rows(Slurp(file)).size(), 6u);
  fs::remove_all(dir);
}

TEST(TableCliTest, RowsDoNotDependOnTheThreadCount) {
  const std::string one = FreshDir("table_cli_one"), two = FreshDir("table_cli_two");
  const CliRun a = Spherecover(std::string(kGrid) + " --threads 1 --out " + one);
  const CliRun b = Spherecover(std::string(kGrid) + " --threads 2 --out " + two);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(Rows(Slurp(one + "/covering_table.json")), Rows(Slurp(two + "/covering_table.json")));
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST(TableCliTest, AnUnreadableTableIsReportedAndReplacedOnlyWithForce) {
  const std::string dir = FreshDir("table_cli_bad");
  fs::create_directories(dir);
  std::ofstream(dir + "/covering_table.json") << "{";
  const CliRun r = Spherecover("table --dims 1 --ratios 2 --out " + dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("covering_table.json"), std::string::npos) << r.err;
  const CliRun f = Spherecover("table --dims 1 --ratios 2 --force --out " + dir);
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(Rows(Slurp(dir + "/covering_table.json")).size(), 1u);
  fs::remove_all(dir);
}

// --no-rank-lattices: the rows skip n_fewest, say so in their options and
// the provenance, and a later run with the default (ranking) refuses to
// reuse them without --force.
TEST(TableCliTest, NoRankLatticesSkipsTheFewestAndIsNotReusedByDefault) {
  const std::string dir = FreshDir("table_cli_norank");
  const std::string file = dir + "/covering_table.json";
  const char* grid = "table --dims 4 --ratios 1.5 --starts 0 --out ";
  const CliRun off = Spherecover(std::string(grid) + dir + " --no-rank-lattices");
  ASSERT_EQ(off.code, 0) << off.err;
  const auto t = nlohmann::json::parse(Slurp(file));
  ASSERT_EQ(t["rows"].size(), 1u);
  const auto& row = t["rows"][0];
  EXPECT_EQ(row["options"]["rank_lattices"], false);
  EXPECT_TRUE(row["n_fewest"].is_null());
  EXPECT_EQ(row["fewest_lattice"], "");
  EXPECT_NE(t["provenance"]["command"].get<std::string>().find("--no-rank-lattices"),
            std::string::npos);
  const CliRun on = Spherecover(std::string(grid) + dir);
  EXPECT_EQ(on.code, 2) << on.err;
  EXPECT_NE(on.err.find("rank_lattices false != true"), std::string::npos) << on.err;
  // With --force the row is recomputed with the ranking: in 4-D at
  // R/eps = 1.5 D4's centred cover (49) beats A4*'s (51).
  const CliRun forced = Spherecover(std::string(grid) + dir + " --force");
  ASSERT_EQ(forced.code, 0) << forced.err;
  const auto again = nlohmann::json::parse(Slurp(file))["rows"][0];
  EXPECT_EQ(again["lattice"], "A4*");
  EXPECT_EQ(again["n_fewest_exact"], true);
  EXPECT_LT(again["n_fewest"].get<long long>(), again["n_centered"].get<long long>());
  EXPECT_NE(again["fewest_lattice"], "A4*");
  fs::remove_all(dir);
}

TEST(TableCliTest, BadInputExitsTwoNamingTheFlagAndTheValue) {
  const std::string dir = FreshDir("table_cli_usage");
  struct Case {
    std::string args;
    std::string flag, value;
  };
  const Case cases[] = {
      {"--ratios 0", "--ratios", "0"},
      {"--ratios nan", "--ratios", "nan"},
      {"--ratios 2,inf", "--ratios", "inf"},
      {"--ratios -1.5", "--ratios", "-1.5"},
      {"--ratios 2,abc", "--ratios", "abc"},
      {"--dims 0", "--dims", "0"},
      {"--dims 25", "--dims", "25"},
      {"--dims 1-25", "--dims", "25"},
      {"--dims 3-1", "--dims", "3-1"},
      {"--dims x", "--dims", "x"},
      {"--budget 0", "--budget", "0"},
      {"--budget nan", "--budget", "nan"},
      {"--refine-max-dim 5", "--refine-max-dim", "5"},
      {"--threads 0", "--threads", "0"},
      {"--seed -1", "--seed", "-1"},
      {"--max-points 0", "--max-points", "0"},
  };
  for (const Case& c : cases) {
    const CliRun r = Spherecover("table --out " + dir + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << " -> " << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_NE(r.err.find(c.value), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << "crash: " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/covering_table.json")) << c.args;
  }
  fs::remove_all(dir);
}

}  // namespace table_cli_test
