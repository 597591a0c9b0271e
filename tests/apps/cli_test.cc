// Copyright 2026 The spherecover Authors.
//
// Drives the spherecover program as a user would: output fields, exit codes
// and one-line errors that name the argument and the value.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/cli_run.h"

namespace cli_test {

using spherecover::testing::CliRun;

// stdout and stderr together.
CliRun Spherecover(const std::string& args) {
  return spherecover::testing::Spherecover(args, spherecover::testing::Stderr::kMerged);
}

TEST(CliTest, LatticesJsonHasEveryDimensionWithTheDesignFields) {
  const CliRun r = Spherecover("lattices --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = nlohmann::json::parse(r.out);
  ASSERT_EQ(rows.size(), 24u);
  for (int n = 1; n <= 24; ++n) {
    const auto& row = rows[n - 1];
    EXPECT_EQ(row["dim"], n);
    for (const char* f :
         {"name", "det", "min_norm", "covering_radius", "thickness", "normalized_thickness",
          "best_known_thickness", "certificate", "source"}) {
      EXPECT_TRUE(row.contains(f)) << f << " missing for n = " << n;
    }
    EXPECT_NE(row["certificate"], "lower_bound");
  }
  EXPECT_EQ(rows[1]["name"], "A2*");
  EXPECT_EQ(rows[23]["name"], "Leech");
}

// `spherecover help` and `spherecover help <subcommand>` print the same
// text as --help.
TEST(CliTest, HelpSubcommandPrintsTheHelp) {
  const CliRun all = spherecover::testing::Spherecover("help");
  EXPECT_EQ(all.code, 0) << all.err;
  EXPECT_EQ(all.out, spherecover::testing::Spherecover("--help").out);
  const CliRun cover = spherecover::testing::Spherecover("help cover");
  EXPECT_EQ(cover.code, 0) << cover.err;
  EXPECT_EQ(cover.out, spherecover::testing::Spherecover("cover --help").out);
  EXPECT_NE(cover.out.find("--eps"), std::string::npos);
}

// Output that cannot be written is a failure, not exit 0: a full device
// (/dev/full) for a short table and for a long one that fills the stream's
// buffer mid-run (issue: "lattices --all --json > /dev/full exits 0").
TEST(CliTest, AFailedWriteToStandardOutputExitsOne) {
  for (const char* args : {"lattices > /dev/full", "lattices --all --json > /dev/full"}) {
    const CliRun r = spherecover::testing::Spherecover(args);  // stderr kept apart
    EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("spherecover: cannot write standard output"), std::string::npos)
        << args << "\n"
        << r.err;
  }
}

TEST(CliTest, LatticeCheckCertifiesE8FromItsVoronoiCell) {
  const CliRun r = Spherecover("lattice-check E8 --json --starts 50 --exact voronoi");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "voronoi");
  EXPECT_NEAR(j["covering_radius"].get<double>(), 1.0, 1e-12);  // SPLAG ch. 4 sec. 8.1
  EXPECT_NEAR(j["deep_hole_distance"].get<double>(), 1.0, 1e-9);
  EXPECT_LE(j["adversarial_max"].get<double>(), 1.0 + 1e-9);
  EXPECT_TRUE(j["consistent"].get<bool>());
}

TEST(CliTest, LatticeCheckReadsAUserNebeSloaneFile) {
  const std::string path = ::testing::TempDir() + "/hex.gram";
  std::ofstream(path) << "%GRAM 2 0\n2\n-1 2\n";  // A2 at min norm 2
  const CliRun r = Spherecover("lattice-check " + path + " --json --starts 50");
  ASSERT_EQ(r.code, 0) << r.out;
  // The covering radius of A2 at min norm 2 is sqrt(2/3) (SPLAG ch. 4 sec. 6.1).
  EXPECT_NEAR(nlohmann::json::parse(r.out)["covering_radius"].get<double>(), std::sqrt(2.0 / 3),
              1e-12);
}

TEST(CliTest, BadInputGetsAOneLineErrorAndADocumentedExitCode) {
  const std::string bad = ::testing::TempDir() + "/bad.json";
  std::ofstream(bad) << R"({"format": "spherecover-lattice/1", "name": "x", "dim": 2,
                           "gram": [["1", "2"], ["2", "1"]]})";
  const std::string wrong_dim = ::testing::TempDir() + "/short.gram";
  std::ofstream(wrong_dim) << "%GRAM 3 3\n1 0 0\n0 1 0\n";
  struct Case {
    std::string args;
    int code;
    std::string must_mention;
  };
  const Case cases[] = {
      {"lattices --dim 0", 2, "--dim"},    {"lattices --dim 25", 2, "--dim"},
      {"lattices --dim nan", 2, "--dim"},  {"lattice-check NoSuchLattice", 2, "NoSuchLattice"},
      {"lattice-check " + bad, 3, "gram"}, {"lattice-check " + wrong_dim, 3, "%GRAM"},
      {"frobnicate", 2, "frobnicate"},     {"", 2, "subcommand"},
  };
  for (const Case& c : cases) {
    const CliRun r = Spherecover(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << " -> " << r.out;
    EXPECT_NE(r.out.find(c.must_mention), std::string::npos) << c.args << " -> " << r.out;
    EXPECT_EQ(r.out.find("terminate"), std::string::npos) << "crash: " << r.out;
  }
}

TEST(CliTest, ExportsNebeSloane) {
  const CliRun r = Spherecover("export-lattice E8");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("%GRAM 8 8"), std::string::npos);
  EXPECT_NE(r.out.find("%COVERING_NORM 1"), std::string::npos);
}

TEST(CliTest, CoverReproducesThePaperExampleAndVerifyChecksIt) {
  // Paper Sec. V: R2 = 0.0275 covered by N = 13 balls of radius 0.0117 with
  // the hexagonal lattice (Fig. 4); R and eps as in the issue.
  const std::string out = ::testing::TempDir() + "/paper_cover.json";
  std::remove(out.c_str());
  const CliRun centered = Spherecover(
      "cover --dim 2 --radius 0.027404 --eps 0.011662 --lattice hexagonal --json --out " + out);
  ASSERT_EQ(centered.code, 0) << centered.out;
  const auto j = nlohmann::json::parse(centered.out);
  EXPECT_EQ(j["count"], 13);
  EXPECT_EQ(j["centers"].size(), 13u);
  EXPECT_EQ(j["certificate"]["kind"], "lattice");
  const CliRun optimized = Spherecover(
      "cover --dim 2 --radius 0.027404 --eps 0.011662 --lattice hexagonal --placement optimized "
      "--json");
  ASSERT_EQ(optimized.code, 0) << optimized.out;
  EXPECT_LT(nlohmann::json::parse(optimized.out)["count"].get<int>(), 13);
  // The file verifies exactly; with eps shrunk by 10% it must not.
  const CliRun ok = Spherecover("verify --json " + out);
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(nlohmann::json::parse(ok.out)["kind"], "exact");
  auto broken = nlohmann::json::parse(centered.out);
  broken["eps"] = 0.9 * 0.011662;
  const std::string bad = ::testing::TempDir() + "/paper_cover_broken.json";
  std::ofstream(bad) << broken.dump();
  const CliRun caught = Spherecover("verify --json " + bad);
  EXPECT_EQ(caught.code, 1) << caught.out;
  EXPECT_FALSE(nlohmann::json::parse(caught.out)["covered"].get<bool>());
  // --out never overwrites a different file without --force.
  const CliRun again = Spherecover("cover --dim 2 --radius 0.03 --eps 0.011662 --out " + out);
  EXPECT_EQ(again.code, 2) << again.out;
  EXPECT_NE(again.out.find("--force"), std::string::npos);
}

TEST(CliTest, AnchoredCoversShareOneLatticeAndRecordTheirCommand) {
  // Two mouths of a tube at different centres, one fixed lattice through the
  // anchor: the provenance command reproduces each cover, and the centres of
  // both lie on the same hexagonal lattice (so centres in the overlap agree).
  const std::string base =
      "cover --dim 2 --radius 0.027404 --eps 0.011662 --lattice hexagonal "
      "--placement anchored --anchor 0.01,-0.02 --json";
  const CliRun a = Spherecover(base + " --center 0.3,-0.2");
  const CliRun b = Spherecover(base + " --center 0.31,-0.2");
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["certificate"]["kind"], "lattice");
  const std::string command = ja["provenance"]["command"];
  EXPECT_NE(command.find("--center 0.3,-0.2"), std::string::npos)
      << command;  // as given, no float noise
  EXPECT_NE(command.find("--anchor 0.01,-0.02"), std::string::npos) << command;
  EXPECT_NE(command.find("--radius 0.027404 --eps 0.011662 "), std::string::npos) << command;
  const CliRun again = Spherecover(command.substr(std::string("spherecover ").size()) + " --json");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(nlohmann::json::parse(again.out)["centers"], ja["centers"]);
  int shared = 0;
  for (const auto& p : ja["centers"]) {
    for (const auto& q : jb["centers"]) {
      if (std::hypot(p[0].get<double>() - q[0].get<double>(),
                     p[1].get<double>() - q[1].get<double>()) < 1e-12)
        ++shared;
    }
  }
  EXPECT_GE(shared, 5);
}

// The thickness of A_n* from its closed form (Conway & Sloane, SPLAG ch. 4
// sec. 6.6: rho^2 = n(n+2)/(12(n+1)) at det 1/(n+1)); A3* and A4* are the
// thinnest lattice coverings of their dimensions (Bambah 1954; Delone &
// Ryshkov 1963), so a local search from Z^3 or Z^4 that finds the optimum
// must reach exactly these values.
double AnStarThickness(int n) {
  const double pi = 3.14159265358979323846;
  const double vn = std::pow(pi, n / 2.0) / std::tgamma(n / 2.0 + 1);
  return vn * std::sqrt(n + 1.0) * std::pow(n * (n + 2.0) / (12.0 * (n + 1.0)), n / 2.0);
}

TEST(CliTest, OptimizeLatticeFindsTheOptimaOfDimensionsThreeAndFour) {
  const CliRun z3 = Spherecover("optimize-lattice Z3 --starts 2 --json --exact voronoi");
  ASSERT_EQ(z3.code, 0) << z3.out << z3.err;
  const auto j = nlohmann::json::parse(z3.out);
  EXPECT_NEAR(j["thickness"].get<double>(), AnStarThickness(3), 1e-6 * AnStarThickness(3));
  EXPECT_EQ(j["voronoi_vertices"], 24);  // the truncated octahedron of A3*
  EXPECT_EQ(j["certificate"], "voronoi");
  EXPECT_LT(j["thickness"].get<double>(), j["start_thickness"].get<double>());
  EXPECT_FALSE(j["beats_catalog"].get<bool>());
  EXPECT_EQ(j["gram"].size(), 3u);

  const std::string out = ::testing::TempDir() + "/z4_opt.json";
  std::remove(out.c_str());
  const std::string command = "optimize-lattice Z4 --starts 2 --out " + out;
  const CliRun z4 = Spherecover(command);
  ASSERT_EQ(z4.code, 0) << z4.out << z4.err;
  EXPECT_NE(z4.out.find("Z4-opt: thickness 1.765529"), std::string::npos) << z4.out;
  // The file is a certified lattice: the loader validates its determinant,
  // radius and thickness, and lattice-check recomputes them.
  const CliRun check = Spherecover("lattice-check --json --exact voronoi " + out);
  ASSERT_EQ(check.code, 0) << check.out << check.err;
  const auto c = nlohmann::json::parse(check.out);
  EXPECT_TRUE(c["consistent"].get<bool>());
  EXPECT_EQ(c["voronoi_vertices"], 120);  // A4*'s cell, the permutohedron
  // Its integers (about 1e5) are beyond the fast pivoting, so by default the
  // radius comes from a Delaunay certificate, which must agree.
  const CliRun by_default = Spherecover("lattice-check --json " + out);
  ASSERT_EQ(by_default.code, 0) << by_default.out << by_default.err;
  const auto d = nlohmann::json::parse(by_default.out);
  EXPECT_EQ(d["method"], "delaunay");
  EXPECT_GT(d["delaunay_simplices"].get<int>(), 0);
  EXPECT_EQ(d["covering_radius"].get<double>(), c["covering_radius"].get<double>());
  // Rerunning writes the same bytes (accepted); another seed differs (refused).
  EXPECT_EQ(Spherecover(command).code, 0);
  const CliRun other = Spherecover(command + " --seed 2");
  EXPECT_EQ(other.code, 2) << other.out << other.err;
  EXPECT_NE((other.out + other.err).find("--force"), std::string::npos) << other.out << other.err;
}

TEST(CliTest, CoverRejectsBadValuesByName) {
  const std::pair<std::string, std::string> cases[] = {
      {"cover --dim 2 --radius 1 --eps -1", "eps"},
      {"cover --dim 2 --radius nan --eps 0.1", "radius"},
      {"cover --dim 2 --radius 1 --eps 0.1 --lattice E8", "E8"},
      {"cover --dim 2 --radius 1 --eps 0.1 --center 1,2,3", "--center"},
      {"cover --dim 0 --radius 1 --eps 0.1", "--dim"},
      {"cover --dim 24 --radius 100 --eps 1", "max_points"},
  };
  for (const auto& [args, mention] : cases) {
    const CliRun r = Spherecover(args);
    EXPECT_EQ(r.code, 2) << args << " -> " << r.out;
    EXPECT_NE(r.out.find(mention), std::string::npos) << args << " -> " << r.out;
  }
}

TEST(CliTest, CoverLatticeFewestTakesTheSmallestCoverOfThisBall) {
  // At R/eps = 1.25 in 8-D the thinnest lattice (best) is not the fewest
  // (docs/covers.md); each candidate's count must equal what --lattice NAME
  // gives for it, and the chosen one is the first and the smallest.
  const CliRun fewest = spherecover::testing::Spherecover(
      "cover --dim 8 --radius 1.25 --eps 1 --lattice fewest --count-only --json",
      spherecover::testing::Stderr::kSeparate);
  ASSERT_EQ(fewest.code, 0) << fewest.out << fewest.err;
  EXPECT_NE(fewest.err.find("fewest (centered):"), std::string::npos) << fewest.err;
  const auto j = nlohmann::json::parse(fewest.out);
  ASSERT_TRUE(j.contains("candidates")) << fewest.out;
  const auto& candidates = j["candidates"];
  ASSERT_GE(candidates.size(), 2u);
  EXPECT_EQ(j["lattice"], candidates[0]["lattice"]);
  EXPECT_EQ(j["count"], candidates[0]["count"]);
  for (const auto& c : candidates) {
    EXPECT_LE(j["count"].get<long long>(), c["count"].get<long long>()) << c.dump();
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(candidates.size(), 3); ++i) {
    const std::string name = candidates[i]["lattice"];
    const CliRun one = Spherecover("cover --dim 8 --radius 1.25 --eps 1 --lattice '" + name +
                                   "' --count-only --json");
    ASSERT_EQ(one.code, 0) << one.out << one.err;
    EXPECT_EQ(nlohmann::json::parse(one.out)["count"], candidates[i]["count"]) << name;
  }
  const CliRun best = Spherecover("cover --dim 8 --radius 1.25 --eps 1 --count-only --json");
  ASSERT_EQ(best.code, 0) << best.out << best.err;
  EXPECT_LT(j["count"].get<long long>(), nlohmann::json::parse(best.out)["count"].get<long long>());
}

TEST(CliTest, MethodShellGivesACertifiedCoverThatVerifyAccepts) {
  // 3-D, R/eps = 1.158: the octahedron's 6 balls (they cover up to
  // 1/sqrt(2/3) = 1.2247), against 15 for the best lattice clip.
  const std::string out = ::testing::TempDir() + "/shell_cover.json";
  std::remove(out.c_str());
  const CliRun shell =
      Spherecover("cover --dim 3 --radius 1.158 --eps 1 --method shell --json --out " + out);
  ASSERT_EQ(shell.code, 0) << shell.out << shell.out;
  const auto j = nlohmann::json::parse(shell.out);
  EXPECT_EQ(j["count"], 6);
  EXPECT_EQ(j["method"], "shell:cross-polytope");
  EXPECT_EQ(j["certificate"]["kind"], "shell");
  EXPECT_TRUE(j["certificate"]["covered"].get<bool>());
  const CliRun exact = Spherecover("verify --json " + out);
  ASSERT_EQ(exact.code, 0) << exact.out;
  EXPECT_EQ(nlohmann::json::parse(exact.out)["kind"], "exact");
  EXPECT_NEAR(nlohmann::json::parse(exact.out)["max_gap"].get<double>(),
              j["certificate"]["max_gap"].get<double>(), 1e-9);
  // Beyond every certified code: an error naming the largest ratio covered.
  const CliRun far = Spherecover("cover --dim 3 --radius 3 --eps 1 --method shell");
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.out.find("the largest ratio covered is"), std::string::npos) << far.out;
  // Flags of other methods are refused by name.
  for (const char* flag :
       {"--lattice A3*", "--placement optimized", "--refine", "--max-points 10", "--seed 3"}) {
    const CliRun r =
        Spherecover(std::string("cover --dim 3 --radius 1.1 --eps 1 --method shell ") + flag);
    EXPECT_EQ(r.code, 2) << flag << ": " << r.out << r.out;
    EXPECT_NE(r.out.find("does not apply"), std::string::npos) << flag << ": " << r.out;
  }
}

TEST(CliTest, VerifyChecksFewCentresExactlyAboveThreeDimensions) {
  // 6-D, R/eps = 1.05: the cross-polytope's 12 balls, checked exactly by
  // verify (its Voronoi faces that meet the ball), at the closed-form gap
  // R sqrt(1 - 1/n) of docs/theory.md, section 4a; a hand-broken copy (one
  // centre moved to the ball's centre) is refused with exit 1.
  const std::string out = ::testing::TempDir() + "/shell_cover_6d.json";
  std::remove(out.c_str());
  const CliRun shell =
      Spherecover("cover --dim 6 --radius 1.05 --eps 1 --method shell --json --out " + out);
  ASSERT_EQ(shell.code, 0) << shell.out;
  auto j = nlohmann::json::parse(shell.out);
  ASSERT_EQ(j["count"], 12);
  const CliRun exact = Spherecover("verify --json " + out);
  ASSERT_EQ(exact.code, 0) << exact.out;
  const auto v = nlohmann::json::parse(exact.out);
  EXPECT_EQ(v["kind"], "exact");
  EXPECT_TRUE(v["covered"].get<bool>());
  EXPECT_NEAR(v["max_gap"].get<double>(), 1.05 * std::sqrt(1.0 - 1.0 / 6), 1e-12);
  EXPECT_NE(v["method"].get<std::string>().find("voronoi-nd"), std::string::npos) << v["method"];
  std::ifstream in(out);
  auto file = nlohmann::json::parse(in);
  file["centers"][0] = file["ball_center"];
  const std::string broken = ::testing::TempDir() + "/shell_cover_6d_broken.json";
  std::ofstream(broken) << file.dump();
  const CliRun refused = Spherecover("verify --json " + broken);
  EXPECT_EQ(refused.code, 1) << refused.out;
  const auto r = nlohmann::json::parse(refused.out);
  EXPECT_EQ(r["kind"], "exact");
  EXPECT_FALSE(r["covered"].get<bool>());
  EXPECT_GT(r["max_gap"].get<double>(), 1.0);
}

// 4-D, R/eps = 1.05: the refinement of the cross-polytope's 8 balls
// removes one (docs/covers.md, "Shell covers and the fewest cover"); the
// cover written is the one ranked first, and `verify` certifies the file
// exactly on its own.
TEST(CliTest, MethodFewestRefinesTheShellCoverInFourDimensions) {
  const std::string out = ::testing::TempDir() + "/fewest_4d.json";
  std::remove(out.c_str());
  const CliRun run = Spherecover(
      "cover --dim 4 --radius 1.05 --eps 1 --method fewest --starts 1 --json --out " + out);
  ASSERT_EQ(run.code, 0) << run.out << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["count"], 7);
  EXPECT_EQ(j["method"], "refined");
  EXPECT_EQ(j["certificate"]["kind"], "exact");
  EXPECT_EQ(j["centers"].size(), 7u);
  const CliRun ok = Spherecover("verify --json " + out);
  ASSERT_EQ(ok.code, 0) << ok.out;
  const auto v = nlohmann::json::parse(ok.out);
  EXPECT_EQ(v["kind"], "exact");
  EXPECT_EQ(v["covered"], true);
  EXPECT_LE(v["max_gap"].get<double>(), 1.0);
}

TEST(CliTest, MethodFewestRanksEveryCertifiedMethod) {
  // 24-D, R/eps = 1.02: the cross-polytope's 48 balls against an estimated
  // 1e8 for the best lattice clip (docs/covers.md).
  const CliRun count =
      Spherecover("cover --dim 24 --radius 1.02 --eps 1 --method fewest --count-only --json");
  ASSERT_EQ(count.code, 0) << count.out << count.out;
  const auto j = nlohmann::json::parse(count.out);
  EXPECT_EQ(j["count"], 48);
  EXPECT_EQ(j["method"], "shell:cross-polytope");
  EXPECT_EQ(j["certificate"]["kind"], "shell");
  const auto& candidates = j["candidates"];
  ASSERT_GE(candidates.size(), 2u);
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    EXPECT_LE(candidates[i - 1]["count"].get<long long>(), candidates[i]["count"].get<long long>());
  }
#ifndef SPHERECOVER_INSTRUMENTED
  // Each lattice candidate's count is what --method lattice gives for it
  // (not under the sanitizers: the 24-D estimates, 0.9 s in Release, are
  // what takes the time there).
  for (const auto& c : candidates) {
    const std::string m = c["method"];
    if (m.rfind("lattice:A24*", 0) != 0) continue;
    const CliRun one =
        Spherecover("cover --dim 24 --radius 1.02 --eps 1 --lattice 'A24*' --count-only --json");
    ASSERT_EQ(one.code, 0) << one.out;
    EXPECT_EQ(nlohmann::json::parse(one.out)["count"], c["count"]);
  }
#endif
  // 8-D, R/eps = 1.4: the 240 roots of E8 (docs/covers.md quotes both
  // numbers), against 2095 centres for the best lattice clip.
  const CliRun e8 =
      Spherecover("cover --dim 8 --radius 1.4 --eps 1 --method fewest --count-only --json");
  ASSERT_EQ(e8.code, 0) << e8.out;
  const auto k = nlohmann::json::parse(e8.out);
  EXPECT_EQ(k["count"], 240);
  EXPECT_EQ(k["method"], "shell:E8-roots");
  EXPECT_EQ(k["candidates"][1]["method"], "lattice:A8*:centered");
  EXPECT_EQ(k["candidates"][1]["count"], 2095);
  // 2-D at the paper's ratio: a lattice or the refinement wins, never a
  // shell (two disks' worth of codes reach only sqrt(2)), and the cover
  // written is the one counted.
  const CliRun paper = Spherecover(
      "cover --dim 2 --radius 0.027404 --eps 0.011662 --method fewest --json --starts 8 --hops 20");
  ASSERT_EQ(paper.code, 0) << paper.out;
  const auto p = nlohmann::json::parse(paper.out);
  EXPECT_LE(p["count"].get<int>(), 13);
  EXPECT_EQ(p["centers"].size(), p["count"].get<std::size_t>());
  EXPECT_NE(p["certificate"]["kind"], "empirical");
  const CliRun refused =
      Spherecover("cover --dim 3 --radius 1.1 --eps 1 --method fewest --lattice A3");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.out.find("--lattice does not apply to --method fewest"), std::string::npos)
      << refused.out;
}

TEST(CliTest, RefineReachesTheDiskCoveringRecordsAndFewerBallsForThePaper) {
  // Seven equal disks cover the unit disk at radius exactly 1/2 (the
  // hexagonal flower; Fejes Toth), and no fewer radius is possible.
  const CliRun seven = Spherecover("refine --dim 2 --count 7 --json");
  ASSERT_EQ(seven.code, 0) << seven.out;
  const auto j = nlohmann::json::parse(seven.out);
  EXPECT_NEAR(j["radius"].get<double>(), 0.5, 1e-7);
  EXPECT_EQ(j["certificate"]["kind"], "exact");
  // Paper example: the best known disk coverings give r_9 = 0.414214 <= eps/R
  // = 0.42556 < r_8 = 0.445042 (Wikipedia, "Disk covering problem", after
  // Nurmela & Ostergard), so 9 balls are the fewest they allow.
  const std::string out = ::testing::TempDir() + "/paper_refined.json";
  std::remove(out.c_str());
  const CliRun refined =
      Spherecover("cover --dim 2 --radius 0.027404 --eps 0.011662 --refine --json --out " + out);
  ASSERT_EQ(refined.code, 0) << refined.out;
  EXPECT_EQ(nlohmann::json::parse(refined.out)["count"], 9);
  const CliRun ok = Spherecover("verify --json " + out);
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_LE(nlohmann::json::parse(ok.out)["max_gap"].get<double>(), 0.011662);
  EXPECT_EQ(Spherecover("cover --dim 2 --radius 1 --eps 0.5 --refine --count-only").code, 2);
}

// --out never opens a FIFO (reading it to compare would block for ever) and
// never replaces a device node or a FIFO, with or without --force: refused
// at once, exit 2. Each run gets 20 s (timeout(1)): a hang fails with 124.
TEST(CliTest, OutRefusesFifosAndDevicesBeforeAnyWork) {
  const std::string fifo = ::testing::TempDir() + "/spherecover_out_fifo";
  std::remove(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& target : {fifo, std::string("/dev/null")}) {
    for (const char* force : {"", " --force"}) {
      const CliRun r = spherecover::testing::RunProgram(
          std::string("timeout 20 ") + SPHERECOVER_BINARY,
          "cover --dim 2 --radius 1 --eps 0.5 --out " + target + force);
      EXPECT_EQ(r.code, 2) << target << force << ": " << r.err;
      EXPECT_NE(r.err.find("is not a regular file"), std::string::npos) << r.err;
    }
  }
  struct stat st {};
  ASSERT_EQ(stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));  // still the FIFO
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));  // still the device
  std::remove(fifo.c_str());
}

// "-" is standard input or output wherever a file is read or written, and
// the placements take both spellings that the program's own output uses.
TEST(CliTest, DashIsStandardInputOrOutputAndPlacementsTakeBothSpellings) {
  using spherecover::testing::RunProgram;
  using spherecover::testing::Spherecover;
  // --out - prints the cover file, and nothing else, on stdout: the same
  // text as --json, and what verify then reads from stdin.
  const std::string args = "cover --dim 3 --radius 1.5 --eps 0.7";
  const CliRun json = Spherecover(args + " --json");
  const CliRun dash = Spherecover(args + " --out -");
  ASSERT_EQ(json.code, 0) << json.err;
  ASSERT_EQ(dash.code, 0) << dash.err;
  EXPECT_EQ(dash.out, json.out);
  EXPECT_FALSE(std::ifstream("-").good()) << "a file named '-' was written";
  EXPECT_EQ(Spherecover(args + " --out - --json").out, json.out);  // once, not twice
  const std::string file = ::testing::TempDir() + "/dash_cover.json";
  std::ofstream(file) << dash.out;
  const CliRun verified = Spherecover("verify --json - < " + file);
  ASSERT_EQ(verified.code, 0) << verified.err;
  const auto v = nlohmann::json::parse(verified.out);
  EXPECT_TRUE(v["covered"].get<bool>());
  EXPECT_EQ(v["kind"], "exact");
  EXPECT_EQ(v["count"], nlohmann::json::parse(json.out)["count"]);
  const CliRun piped =
      RunProgram(std::string(SPHERECOVER_BINARY) + " " + args + " --out - | " + SPHERECOVER_BINARY,
                 "verify -");
  EXPECT_EQ(piped.code, 0) << piped.err;
  EXPECT_NE(piped.out.find("covered"), std::string::npos) << piped.out;
  // A lattice file from stdin, named after the stream (A2 at min norm 2,
  // covering radius sqrt(2/3): SPLAG ch. 4 sec. 6.1).
  const CliRun lattice =
      RunProgram("printf '%%GRAM 2 0\\n2\\n-1 2\\n' |",
                 std::string(SPHERECOVER_BINARY) + " lattice-check - --json --starts 50");
  ASSERT_EQ(lattice.code, 0) << lattice.err;
  EXPECT_NEAR(nlohmann::json::parse(lattice.out)["covering_radius"].get<double>(),
              std::sqrt(2.0 / 3), 1e-12);
  // Directories cannot be standard output.
  for (const std::string& cmd : {std::string("table --dims 1 --ratios 2 --out -"),
                                 std::string("study --dims 2 --no-plots --out -")}) {
    const CliRun r = Spherecover(cmd);
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("standard output"), std::string::npos) << cmd << ": " << r.err;
  }
  // centred / optimised are centered / optimized; the file records one
  // spelling, so the outputs are identical.
  EXPECT_EQ(Spherecover(args + " --placement centred --json").out, json.out);
  const CliRun optimised = Spherecover(args + " --placement optimised --seed 3 --json");
  ASSERT_EQ(optimised.code, 0) << optimised.err;
  EXPECT_EQ(optimised.out, Spherecover(args + " --placement optimized --seed 3 --json").out);
  // Any other value is named, with the nearest one.
  const CliRun typo = Spherecover(args + " --placement optimzed");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("'optimzed'"), std::string::npos) << typo.err;
  EXPECT_NE(typo.err.find("did you mean optimized?"), std::string::npos) << typo.err;
  const CliRun method = Spherecover(args + " --method fewst");
  EXPECT_EQ(method.code, 2);
  EXPECT_NE(method.err.find("did you mean fewest?"), std::string::npos) << method.err;
  std::remove(file.c_str());
}

// `refine --json` is read by verify (format spherecover-refine/1: the unit
// ball covered at `radius`), as the command-line contract says; so are its
// edits, checked like a cover file's.
TEST(CliTest, VerifyAcceptsRefineJsonAsTheCoverOfTheUnitBall) {
  using spherecover::testing::RunProgram;
  for (const char* dim : {"2", "3", "4"}) {
    const CliRun r = RunProgram(std::string(SPHERECOVER_BINARY) + " refine --dim " + dim +
                                    " --count 6 --starts 4 --hops 0 --json | " + SPHERECOVER_BINARY,
                                "verify --json -");
    ASSERT_EQ(r.code, 0) << dim << ": " << r.err;
    const auto v = nlohmann::json::parse(r.out);
    EXPECT_TRUE(v["covered"].get<bool>()) << dim;
    EXPECT_EQ(v["kind"], "exact") << dim;
    EXPECT_EQ(v["count"], 6) << dim;
  }
  // 3-D, 6 balls: the octahedron's sqrt(2/3) (docs/covers.md's 3-D table).
  const CliRun refine =
      spherecover::testing::Spherecover("refine --dim 3 --count 6 --starts 4 --hops 0 --json");
  ASSERT_EQ(refine.code, 0) << refine.err;
  auto j = nlohmann::json::parse(refine.out);
  EXPECT_NEAR(j["radius"].get<double>(), std::sqrt(2.0 / 3.0), 1e-6);
  const std::string file = ::testing::TempDir() + "/refine_edit.json";
  j["radius"] = j["radius"].get<double>() * 0.99;  // too small: not a cover
  std::ofstream(file) << j.dump();
  const CliRun shrunk = spherecover::testing::Spherecover("verify " + file);
  EXPECT_EQ(shrunk.code, 1) << shrunk.out << shrunk.err;
  EXPECT_NE(shrunk.out.find("NOT covered"), std::string::npos) << shrunk.out;
  j["eps"] = 1.0;  // not a field of a refine result
  std::ofstream(file) << j.dump();
  const CliRun bad = spherecover::testing::Spherecover("verify " + file);
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("eps"), std::string::npos) << bad.err;
  std::remove(file.c_str());
}

// cover --plot draws 2-D and 3-D covers (data/plots/cover.py, with Debian's
// python3-matplotlib, which tools/run.sh installs), refuses what it cannot
// draw before any work, and never replaces a figure without --force.
TEST(CliTest, CoverPlotDrawsTwoAndThreeDimensionalCovers) {
  using spherecover::testing::Slurp;
  const std::string dir = ::testing::TempDir() + "/cover_plot_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::pair<std::string, std::string> cases[] = {
      {"cover --dim 2 --radius 0.027404 --eps 0.011662 --lattice hexagonal", dir + "/fig4.svg"},
      {"cover --dim 3 --radius 1.2 --eps 1 --method shell", dir + "/octahedron.png"},
  };
  for (const auto& [args, plot] : cases) {
    const CliRun r = spherecover::testing::Spherecover(args + " --plot " + plot);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
    ASSERT_TRUE(std::filesystem::exists(plot)) << plot;
    const std::string figure = Slurp(plot);
    if (plot.size() > 4 && plot.compare(plot.size() - 4, 4, ".svg") == 0) {
      EXPECT_NE(figure.find("<svg"), std::string::npos);
      EXPECT_NE(figure.find("13 balls"), std::string::npos) << "the title names the count";
    } else {
      EXPECT_EQ(figure.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0) << "not a PNG";
    }
    // Again: the figure exists, so it is refused before any work, and kept.
    const CliRun again = spherecover::testing::Spherecover(args + " --plot " + plot);
    EXPECT_EQ(again.code, 2) << again.err;
    EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
    EXPECT_EQ(Slurp(plot), figure);
    EXPECT_EQ(spherecover::testing::Spherecover(args + " --plot " + plot + " --force").code, 0);
  }
  const std::pair<std::string, std::string> refused[] = {
      {"cover --dim 4 --radius 1.2 --eps 1 --plot " + dir + "/x.svg", "--dim is 4"},
      {"cover --dim 2 --radius 1.2 --eps 1 --plot " + dir + "/x.pdf", "must end in .svg or .png"},
      {"cover --dim 2 --radius 1.2 --eps 1 --count-only --plot " + dir + "/x.svg", "--count-only"},
  };
  for (const auto& [args, mention] : refused) {
    const CliRun r = spherecover::testing::Spherecover(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << args << ": " << r.err;
  }
  // Only the figures are left in the directory: no temporary file.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_TRUE(e.path().filename() == "fig4.svg" || e.path().filename() == "octahedron.png")
        << e.path();
  }
  EXPECT_EQ(files, 2);
  std::filesystem::remove_all(dir);
}

// Help shows every default (the value a flag has when it is not given), and
// none for a required flag or one whose default is not a value (--threads:
// the hardware's cores).
TEST(CliTest, HelpShowsEveryDefault) {
  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {"cover",
       {"--method TEXT:{lattice, shell, refined or fewest}=lattice", "--lattice TEXT=best",
        "=centered", "--seed UINT:UINT=1", "=5000000", "=120", "=200"}},
      {"refine", {"=120", "=200", "--chains INT:INT in [1 - 1000]=4"}},
      {"verify", {"=20000", "--seed UINT:UINT=1"}},
      {"lattice-check", {"=2000", "=auto"}},
      {"table", {"--dims TEXT=1-24", "--refine-max-dim INT=4"}},
  };
  for (const auto& [sub, shown] : cases) {
    const CliRun r = spherecover::testing::Spherecover(sub + " --help");
    ASSERT_EQ(r.code, 0) << sub;
    for (const std::string& s : shown)
      EXPECT_NE(r.out.find(s), std::string::npos) << sub << ": " << s << "\n" << r.out;
  }
  for (const char* sub : {"lattices", "cover", "refine", "verify", "table", "study",
                          "paper-example", "optimize-lattice"}) {
    const std::string help = spherecover::testing::Spherecover(std::string(sub) + " --help").out;
    std::istringstream lines(help);
    for (std::string line; std::getline(lines, line);) {
      if (line.find("REQUIRED") != std::string::npos) {
        EXPECT_EQ(line.find('='), std::string::npos) << sub << ": " << line;
      }
      if (line.find("--threads") != std::string::npos) {
        EXPECT_EQ(line.find("=0"), std::string::npos) << sub << ": " << line;
      }
    }
  }
}

}  // namespace cli_test
