// Copyright 2026 The spherecover Authors.
//
// Bad input to every subcommand gets a clear error, and nothing is lost
// (issue 6; docs/reliability.md).
//
// One table row is: the arguments, the documented exit code (README.md:
// 2 a usage error, 3 a data file that cannot be read or fails validation,
// 1 a failed check) and a regular expression that the single line on
// stderr must match; it names the flag (or file and field) and the
// offending value. Every row also asserts: the program exits (no signal,
// no abort, no "terminate called"), within kFailFastSeconds (a huge
// request is refused with an estimate instead of allocating), stdout is
// empty, and stderr is exactly one line.
//
// To add a row, append {"<args>", code, R"(<regex>)"} to the table of the
// subcommand. Arguments are split at spaces; '' is an empty argument, and
// @DIR@ is replaced by this test's temporary directory, which holds the
// malformed files written by MalformedFiles() (named in the comments).
//
// The atomic-write tests at the end check --out and --force: an existing
// user file is never replaced without --force, a failed run leaves no
// partial or temporary file, and a run killed with SIGKILL while writing
// leaves the old file or a complete new one.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli_run.h"

extern char** environ;

namespace bad_input_test {

namespace fs = std::filesystem;
using nlohmann::json;
using spherecover::testing::Slurp;

// A bad request must be refused at once, not after allocating or computing
// (generous: the sanitizer builds are 3-5x slower, and the catalog loads in
// ~0.3 s in Release).
constexpr double kFailFastSeconds = 20.0;

struct Result {
  int code = -1;   // exit code, or -1 if killed by a signal
  int signal = 0;  // the signal that ended it, if any
  bool timed_out = false;
  double seconds = 0.0;
  std::string out, err;
};

// Runs the program with `args` (no shell), capturing stdout and stderr.
// With kill_after > 0 the child gets SIGKILL after that many seconds.
Result Spherecover(const std::vector<std::string>& args, double timeout = kFailFastSeconds,
                   double kill_after = 0) {
  std::vector<std::string> full{SPHERECOVER_BINARY};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out_pipe[2], err_pipe[2];
  Result r;
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) return r;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  posix_spawn_file_actions_addclose(&actions, err_pipe[0]);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    return r;
  }
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  bool killed = false;
  while (open_fds > 0) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double limit = kill_after > 0 ? kill_after : timeout;
    if (!killed && elapsed > limit) {
      kill(pid, SIGKILL);
      killed = true;
      r.timed_out = kill_after <= 0;
    }
    if (poll(fds, 2, 50) < 0) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

std::vector<std::string> Split(const std::string& line, const std::string& dir) {
  std::vector<std::string> args;
  std::istringstream in(line);
  std::string a;
  while (in >> a) {
    if (a == "''") a.clear();
    for (std::size_t at; (at = a.find("@DIR@")) != std::string::npos;) a.replace(at, 5, dir);
    args.push_back(a);
  }
  return args;
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// This process's scratch directory (removed at the end of each test).
std::string ScratchDir(const std::string& name) {
  const std::string dir =
      ::testing::TempDir() + "/bad_input_" + name + "_" + std::to_string(getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The malformed files of the table, written into dir. Valid files come from
// the program itself (export-lattice, cover --out) and are then broken.
void MalformedFiles(const std::string& dir) {
  const Result lattice = Spherecover({"export-lattice", "A2*", "--format", "json"});
  ASSERT_EQ(lattice.code, 0) << lattice.err;
  const json good_lattice = json::parse(lattice.out);
  Write(dir + "/lattice_good.json", lattice.out);
  Write(dir + "/empty.json", "");
  Write(dir + "/truncated.json", lattice.out.substr(0, lattice.out.size() / 2));
  Write(dir + "/binary.json", std::string("\x7f"
                                          "ELF\x02\x01\x01\0\0\0\xff\xfe",
                                          12));
  {
    json j = good_lattice;
    j["format"] = "spherecover-lattice/99";
    Write(dir + "/lattice_format.json", j.dump());
    j = good_lattice;
    // json::array: a braced list of pairs would become an object.
    j["gram"] = json::array({json::array({"2/3", "-1/3"}), json::array({"1/3", "2/3"})});
    Write(dir + "/lattice_nonsym.json", j.dump());
    j = good_lattice;
    j["gram"] = json::array({json::array({"1", "2"}), json::array({"2", "1"})});
    Write(dir + "/lattice_nonpd.json", j.dump());
    j = good_lattice;
    j["dim"] = 3;
    Write(dir + "/lattice_dim.json", j.dump());
    j = good_lattice;
    j["gram"] = json::array({json::array({"nan", "0"}), json::array({"0", "1"})});
    Write(dir + "/lattice_nan.json", j.dump());
    j = good_lattice;
    j["dim"] = 0;
    j["gram"] = json::array();
    Write(dir + "/lattice_dim0.json", j.dump());
  }
  Write(dir + "/ns_nonsym.gram", "%GRAM 2 2\n2 1\n0 2\n");
  Write(dir + "/ns_nonpd.gram", "%GRAM 2 0\n1\n2 1\n");
  Write(dir + "/ns_short.gram", "%GRAM 3 3\n1 0 0\n0 1 0\n");
  Write(dir + "/ns_nan.gram", "%GRAM 2 0\nnan\n0 1\n");
  Write(dir + "/ns_dim0.gram", "%GRAM 0 0\n");
  Write(dir + "/ns_huge.gram", "%GRAM 100000000 0\n1\n");
  Write(dir + "/ns_garbage.gram", "%GRAM two 0\n1\n");
  // strtod reads hexadecimal; a Gram entry is a decimal or a fraction.
  Write(dir + "/ns_hex.gram", "%GRAM 2 2\n0x10 0\n0 1\n");
  // Z^2 scaled by 1e-40 ran 22 s and 1.5 GB before an internal error.
  Write(dir + "/ns_tiny.gram", "%GRAM 2 2\n1e-40 0\n0 1e-40\n");
  {
    // Z^40: valid, but beyond what the generic decoder can check.
    std::ostringstream z;
    z << "%GRAM 40 0\n";
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < i; ++j) z << "0 ";
      z << "1\n";
    }
    Write(dir + "/z40.gram", z.str());
  }
  // A cover of B(0, 1) by balls of 0.6 in 2-D, then broken.
  const Result cover = Spherecover(
      {"cover", "--dim", "2", "--radius", "1", "--eps", "0.6", "--out", dir + "/cover_good.json"});
  ASSERT_EQ(cover.code, 0) << cover.err;
  const json good_cover = json::parse(Slurp(dir + "/cover_good.json"));
  Write(dir + "/cover_truncated.json", Slurp(dir + "/cover_good.json").substr(0, 40));
  {
    json j = good_cover;
    j["format"] = "spherecover-lattice/1";
    Write(dir + "/cover_format.json", j.dump());
    j = good_cover;
    j["eps"] = -1;
    Write(dir + "/cover_eps.json", j.dump());
    j = good_cover;
    j["eps"] = "nan";
    Write(dir + "/cover_eps_nan.json", j.dump());
    j = good_cover;
    j["centers"][0] = json::array({1.0, 2.0, 3.0});
    Write(dir + "/cover_center_dim.json", j.dump());
    j = good_cover;
    j["centers"] = json::array();
    Write(dir + "/cover_no_centers.json", j.dump());
    j = good_cover;
    j["dim"] = 3;
    Write(dir + "/cover_dim.json", j.dump());
  }
  {
    // Nesting 70,000 deep inside a field (under 1 MB) once overflowed the
    // stack while the error message was being built; a key given twice was
    // silently taken from its last occurrence.
    const std::string good = Slurp(dir + "/cover_good.json");
    const std::string deep = std::string(70000, '[') + std::string(70000, ']');
    std::string text = good;
    text.replace(text.find("\"eps\":"), 6, "\"eps\": " + deep + ", \"x_eps\":");
    Write(dir + "/cover_deep.json", text);
    text = good;
    text.replace(text.find("\"eps\":"), 6, "\"eps\": 0.7, \"eps\":");
    Write(dir + "/cover_dup_key.json", text);
    text = lattice.out;
    text.replace(text.find("\"name\":"), 7, "\"name\": " + deep + ", \"x_name\":");
    Write(dir + "/lattice_deep.json", text);
    text = lattice.out;
    text.replace(text.find("\"dim\":"), 6, "\"dim\": 3, \"dim\":");
    Write(dir + "/lattice_dup_key.json", text);
  }
  // Study output directories holding a file that is not a study.
  fs::create_directories(dir + "/study_truncated");
  Write(dir + "/study_truncated/study.json", "{\"format\": \"spherecover-stu");
  fs::create_directories(dir + "/study_format");
  Write(dir + "/study_format/study.json", "{\"format\": \"spherecover-table/1\"}");
  // Destinations that cannot be written.
  Write(dir + "/a_file", "not a directory\n");
  fs::create_directories(dir + "/a_dir");
}

struct Row {
  const char* args;
  int code;
  const char* error;  // regex the one stderr line must match
};

// The table. kUsage = 2, kData = 3, kFailure = 1 (README.md "Exit codes").
constexpr int kUsage = 2, kData = 3;

const Row kTopLevel[] = {
    {"", kUsage, R"(subcommand)"},
    {"frobnicate", kUsage, R"(unknown subcommand 'frobnicate')"},
    {"--bogus", kUsage, R"(unknown option '--bogus')"},
    {"covr --dim 2", kUsage, R"(unknown subcommand 'covr' \(did you mean cover\?\))"},
    {"help covr", kUsage, R"(unknown subcommand 'covr' \(did you mean cover\?\))"},
    // A mistyped flag is named, not reported as a missing required one.
    {"cover --dim 2 --esp 0.5 --radius 1", kUsage,
     R"(unknown option '--esp' for cover \(did you mean --eps\?\))"},
    {"lattice-check E8 --stars 5", kUsage,
     R"(unknown option '--stars' for lattice-check \(did you mean --starts\?\))"},
    {"verify x.json --frobnicate", kUsage,
     R"(unknown option '--frobnicate' for verify; see spherecover verify --help)"},
};

const Row kLattices[] = {
    {"lattices --dim 0", kUsage, R"(--dim.*0)"},
    {"lattices --dim 25", kUsage, R"(--dim.*25)"},
    {"lattices --dim -1", kUsage, R"(--dim.*-1)"},
    {"lattices --dim nan", kUsage, R"(--dim.*nan)"},
    {"lattices --dim 2.5", kUsage, R"(--dim.*2\.5)"},
    {"lattices --dim 99999999999999999999", kUsage, R"(--dim.*99999999999999999999)"},
    {"lattices --frobnicate", kUsage, R"(--frobnicate)"},
    {"lattices extra", kUsage, R"(extra)"},
};

const Row kLatticeCheck[] = {
    {"lattice-check", kUsage, R"(lattice)"},
    {"lattice-check NoSuchLattice", kUsage, R"(NoSuchLattice)"},
    {"lattice-check ''", kUsage, R"(lattice.*'')"},
    {"lattice-check E8 --starts 0", kUsage, R"(--starts.*0)"},
    {"lattice-check E8 --starts -5", kUsage, R"(--starts.*-5)"},
    {"lattice-check E8 --starts 1e12", kUsage, R"(--starts.*1e12)"},
    {"lattice-check E8 --seed -1", kUsage, R"(--seed.*-1)"},
    {"lattice-check E8 --seed abc", kUsage, R"(--seed.*abc)"},
    {"lattice-check E8 --exact fast", kUsage, R"(--exact.*fast)"},
    {"lattice-check @DIR@/empty.json", kData,
     R"(empty\.json.*(empty|no data|end of input|syntax))"},
    {"lattice-check @DIR@/truncated.json", kData, R"(truncated\.json)"},
    {"lattice-check @DIR@/binary.json", kData, R"(binary\.json)"},
    {"lattice-check @DIR@/lattice_deep.json", kData,
     R"(lattice_deep\.json.*'name\[\]\.\.\.\[\] \(63 arrays\)'.*nested deeper than 64)"},
    {"lattice-check @DIR@/lattice_dup_key.json", kData, R"(lattice_dup_key\.json.*'dim'.*twice)"},
    {"lattice-check /dev/zero", kData, R"(/dev/zero.*larger than the 16 MiB)"},
    {"lattice-check @DIR@/lattice_format.json", kData,
     R"(lattice_format\.json.*format.*spherecover-lattice/99)"},
    {"lattice-check @DIR@/lattice_nonsym.json", kData, R"(lattice_nonsym\.json.*gram.*symmetric)"},
    {"lattice-check @DIR@/lattice_nonpd.json", kData,
     R"(lattice_nonpd\.json.*gram.*positive definite)"},
    {"lattice-check @DIR@/lattice_dim.json", kData, R"(lattice_dim\.json.*(dim|gram).*3)"},
    {"lattice-check @DIR@/lattice_nan.json", kData, R"(lattice_nan\.json.*gram.*nan)"},
    {"lattice-check @DIR@/lattice_dim0.json", kData, R"(lattice_dim0\.json.*(dim|gram))"},
    {"lattice-check @DIR@/ns_nonsym.gram", kData, R"(ns_nonsym\.gram.*symmetric)"},
    {"lattice-check @DIR@/ns_nonpd.gram", kData, R"(ns_nonpd\.gram.*positive definite)"},
    {"lattice-check @DIR@/ns_short.gram", kData, R"(ns_short\.gram.*%GRAM)"},
    {"lattice-check @DIR@/ns_nan.gram", kData, R"(ns_nan\.gram.*nan)"},
    // The parser names the line but not the value read.
    {"lattice-check @DIR@/ns_dim0.gram", kData, R"(ns_dim0\.gram.*%GRAM.*line 1.*1 <= n <= 64)"},
    {"lattice-check @DIR@/ns_huge.gram", kData, R"(ns_huge\.gram.*%GRAM.*line 1.*1 <= n <= 64)"},
    {"lattice-check @DIR@/ns_garbage.gram", kData, R"(ns_garbage\.gram.*%GRAM.*line 1)"},
    {"lattice-check @DIR@/ns_hex.gram", kData, R"(ns_hex\.gram.*0x10)"},
    {"lattice-check @DIR@/ns_tiny.gram", kData,
     R"(ns_tiny\.gram: field '%GRAM': gram has scale det\^\(1/n\) = 1e-40, outside \[1e-12, 1e12\])"},
    // A valid lattice too thick to check: refused at once with an estimate.
    {"lattice-check @DIR@/z40.gram", kUsage,
     R"(z40\.gram.*dimension 40.*--starts 2000.*about [0-9.e+]+ s)"},
    {"lattice-check @DIR@/a_dir", kData, R"(a_dir)"},
    // A fast decoder, but far too many starts: refused at once with an estimate.
    {"lattice-check E8 --starts 100000000", kUsage,
     R"('E8' \(dimension 8\), decoder E8: the adversarial search with --starts 100000000 would take about [0-9.e+]+ s \(estimate; the limit is 3\.6e\+03 s\))"},
};

const Row kExportLattice[] = {
    {"export-lattice NoSuchLattice", kUsage, R"(NoSuchLattice)"},
    {"export-lattice E8 --format xml", kUsage, R"(--format.*xml)"},
    {"export-lattice E8 --format json --lower", kUsage, R"(--lower.*--format.*json)"},
    {"export-lattice @DIR@/ns_nonpd.gram", kData, R"(ns_nonpd\.gram.*positive definite)"},
};

const Row kGenerateLattices[] = {
    {"generate-lattices --only NoSuchLattice --out @DIR@/gen", kUsage, R"(--only.*NoSuchLattice)"},
    {"generate-lattices --only E8 --out @DIR@/a_file", kUsage, R"(--out.*a_file)"},
};

const Row kCover[] = {
    // Missing, unknown and conflicting flags.
    {"cover --dim 2 --radius 1", kUsage, R"(--eps)"},
    {"cover --radius 1 --eps 0.5", kUsage, R"(--dim)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --frobnicate", kUsage, R"(--frobnicate)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --refine --count-only", kUsage,
     R"(--refine.*--count-only)"},
    // Radii and eps: NaN, inf, negative, zero, not a number.
    {"cover --dim 2 --radius nan --eps 0.1", kUsage, R"(--radius.*nan)"},
    {"cover --dim 2 --radius inf --eps 0.1", kUsage, R"(--radius.*inf)"},
    {"cover --dim 2 --radius -1 --eps 0.1", kUsage, R"(--radius.*-1)"},
    {"cover --dim 2 --radius 0 --eps 0.1", kUsage, R"(--radius.*0)"},
    {"cover --dim 2 --radius abc --eps 0.1", kUsage, R"(--radius.*abc)"},
    {"cover --dim 2 --radius 1 --eps nan", kUsage, R"(--eps.*nan)"},
    {"cover --dim 2 --radius 1 --eps inf", kUsage, R"(--eps.*inf)"},
    {"cover --dim 2 --radius 1 --eps -1", kUsage, R"(--eps.*-1)"},
    {"cover --dim 2 --radius 1 --eps 0", kUsage, R"(--eps.*0)"},
    {"cover --dim 2 --radius 1 --eps -0", kUsage, R"(--eps.*-0)"},
    {"cover --dim 2 --radius 1e308 --eps 1e-300", kUsage,
     R"(--radius 1e\+308 --eps 1e-300: the ratio R/eps is not finite)"},
    {"cover --dim 2 --radius 1 --eps 1e-308", kUsage, R"(--eps.*1e-308)"},
    {"cover --dim 2 --radius 1 --eps 1e-320", kUsage, R"(--eps.*1e-320)"},
    {"cover --dim 2 --radius 1e300 --eps 1e-300 --count-only --out @DIR@/x.json", kUsage,
     R"(--out.*--count-only)"},
    // Dimensions.
    {"cover --dim 0 --radius 1 --eps 0.1", kUsage, R"(--dim.*0)"},
    {"cover --dim 25 --radius 1 --eps 0.1", kUsage, R"(--dim.*25)"},
    {"cover --dim -3 --radius 1 --eps 0.1", kUsage, R"(--dim.*-3)"},
    // Lattices and centre.
    {"cover --dim 2 --radius 1 --eps 0.1 --lattice NoSuchLattice", kUsage,
     R"(--lattice.*NoSuchLattice)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --lattice E8", kUsage, R"(--lattice.*E8.*(8|dim))"},
    {"cover --dim 2 --radius 1 --eps 0.1 --lattice ''", kUsage, R"(--lattice.*'')"},
    {"cover --dim 2 --radius 1 --eps 0.1 --center 1,2,3", kUsage, R"(--center.*3)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --center 1,nan", kUsage, R"(--center.*nan)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --center 1,inf", kUsage, R"(--center.*inf)"},
    {"cover --dim 3 --radius 1 --eps 0.5 --center 1,,2", kUsage,
     R"(--center: item 2 of '1,,2' is empty)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --center 1,2,", kUsage,
     R"(--center: item 3 of '1,2,' is empty)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --center 0x10,0", kUsage,
     R"(--center: item 1 of '0x10,0', '0x10', is not a decimal number)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --center 1e999,0", kUsage,
     R"(--center: item 1 of '1e999,0', '1e999', is not finite)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --placement diagonal", kUsage, R"(--placement.*diagonal)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --anchor 1,2", kUsage,
     R"(--anchor is used only with --placement anchored \(got --placement centered\))"},
    {"cover --dim 2 --radius 1 --eps 0.1 --placement anchored --anchor 1,2,3", kUsage,
     R"(--anchor: has 3 numbers, but --dim is 2)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --placement anchored --anchor 1,nan", kUsage,
     R"(--anchor: item 2 of '1,nan', 'nan', is not a decimal number)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --placement anchored --anchor 1e300,0", kUsage,
     R"(anchor is too far.*cells away)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --refine --placement optimized", kUsage,
     R"(--placement optimized does not apply to --refine)"},
    // Counts and seeds.
    {"cover --dim 2 --radius 1 --eps 0.1 --seed -1", kUsage, R"(--seed.*-1)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --seed 1.5", kUsage, R"(--seed.*1\.5)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --seed 3", kUsage,
     R"(--seed applies to --placement optimized, --refine and --method fewest \(got --placement centered\))"},
    {"cover --dim 2 --radius 1 --eps 0.1 --max-points 0", kUsage, R"(--max-points.*0)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --max-points 1e12", kUsage, R"(--max-points.*1e12)"},
    {"cover --dim 2 --radius 1 --eps 0.1 --refine --starts 0", kUsage, R"(--starts.*0)"},
    // Absurd sizes: refused at once with an estimate.
    {"cover --dim 24 --radius 1e3 --eps 1", kUsage,
     R"(--radius 1000 --eps 1: .*about [0-9.e+]+ centres.*--max-points)"},
    {"cover --dim 12 --radius 1e6 --eps 1e-6", kUsage,
     R"(--radius.*--eps.*about [0-9.e+]+ centres.*--max-points)"},
    {"cover --dim 3 --radius 1e9 --eps 1e-9", kUsage,
     R"(--radius.*--eps.*about [0-9.e+]+ centres.*--max-points)"},
    {"cover --dim 8 --radius 1e3 --eps 1 --placement optimized", kUsage,
     R"(about [0-9.e+]+ centres.*--max-points)"},
    {"cover --dim 24 --radius 1e3 --eps 1 --refine", kUsage,
     R"(--refine.*more than 9\.2e18 centres.*dimension 24.*limited to 30)"},
    {"cover --dim 3 --radius 10 --eps 1 --refine", kUsage,
     R"(--refine.*--radius 10 at --eps 1 has (about )?[0-9]+ centres.*limited to 60)"},
    {"cover --dim 2 --radius 1e4 --eps 1 --refine", kUsage, R"(--refine.*[0-9]+ centres)"},
    // Output paths.
    {"cover --dim 2 --radius 1 --eps 0.5 --out @DIR@/no/such/dir/c.json", kUsage,
     R"(--out.*no/such/dir)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --out @DIR@/a_dir", kUsage, R"(--out.*a_dir)"},
    {"cover --dim 2 --radius 1 --eps 0.5 --out ''", kUsage, R"(--out.*'')"},
    // Work that --starts, --hops or the offset search multiplies: refused at once.
    {"cover --dim 2 --radius 3 --eps 1 --refine --starts 100000 --hops 100000", kUsage,
     R"(--refine: refining .*--starts 100000 and --hops 100000 would take about [0-9.e+]+ s \(estimate)"},
    {"cover --dim 3 --radius 2 --eps 1 --refine --starts 100000", kUsage,
     R"(--refine: .*in --dim 3 with --starts 100000 and --hops 200 would take about [0-9.e+]+ s)"},
    {"cover --dim 8 --radius 4 --eps 1 --placement optimized", kUsage,
     R"(--dim 8 with --placement optimized.*would take about [0-9.e+]+ s \(estimate)"},
    {"cover --dim 8 --radius 4 --eps 1 --placement optimized --count-only", kUsage,
     R"(--dim 8 with --placement optimized.*would take about [0-9.e+]+ s)"},
    {"cover --dim 8 --radius 4 --eps 1 --lattice fewest --placement optimized --count-only", kUsage,
     R"(--lattice fewest.*would take about [0-9.e+]+ s)"},
    {"cover --dim 2 --radius 3 --eps 1 --method fewest --starts 100000 --hops 100000", kUsage,
     R"(--method fewest.*--starts 100000 and --hops 100000\) would take about [0-9.e+]+ s)"},
};

const Row kOptimizeLattice[] = {
    {"optimize-lattice", kUsage, R"(lattice)"},
    {"optimize-lattice NoSuchLattice", kUsage, R"(NoSuchLattice)"},
    {"optimize-lattice A9*", kUsage, R"('A9\*' has dimension 9.*up to 8)"},
    {"optimize-lattice Z3 --scale 0", kUsage, R"(--scale.*0)"},
    {"optimize-lattice Z3 --perturbation -1", kUsage, R"(--perturbation.*-1)"},
    {"optimize-lattice Z3 --perturbation nan", kUsage, R"(--perturbation.*nan)"},
    {"optimize-lattice Z3 --scale nan", kUsage, R"(--scale.*nan)"},
    {"optimize-lattice Z3 --starts 0", kUsage, R"(--starts.*0)"},
    {"optimize-lattice Z3 --format xml", kUsage, R"(--format.*xml)"},
    {"optimize-lattice Z3 --out @DIR@/no/such/dir/l.json", kUsage, R"(--out.*no/such/dir)"},
    {"optimize-lattice @DIR@", kData, R"(is a directory)"},
    {"optimize-lattice Z3 --exact fast", kUsage, R"(--exact.*fast)"},
    {"optimize-lattice Z3 --barrier-final 0", kUsage, R"(--barrier-final.*0)"},
    {"optimize-lattice Z3 --max-kkt -1", kUsage, R"(--max-kkt.*-1)"},
    // Too many starts for the dimension: refused at once with an estimate.
    {"optimize-lattice Z6 --starts 10000", kUsage,
     R"('Z6' \(dimension 6\) with --starts 10000 and --max-outer 60 would take about [0-9.e+]+ s \(estimate)"},
};

const Row kVerify[] = {
    {"verify", kUsage, R"(file)"},
    {"verify @DIR@/no_such_file.json", kData, R"(no_such_file\.json)"},
    {"verify @DIR@/empty.json", kData, R"(empty\.json)"},
    {"verify @DIR@/cover_truncated.json", kData, R"(cover_truncated\.json)"},
    {"verify @DIR@/binary.json", kData, R"(binary\.json)"},
    {"verify @DIR@/lattice_good.json", kData, R"(lattice_good\.json.*format)"},
    {"verify @DIR@/cover_format.json", kData,
     R"(cover_format\.json.*format.*spherecover-lattice/1)"},
    {"verify @DIR@/cover_eps.json", kData, R"(cover_eps\.json.*eps.*-1)"},
    {"verify @DIR@/cover_eps_nan.json", kData, R"(cover_eps_nan\.json.*eps)"},
    {"verify @DIR@/cover_center_dim.json", kData, R"(cover_center_dim\.json.*cent.*3)"},
    {"verify @DIR@/cover_no_centers.json", kData, R"(cover_no_centers\.json.*cent)"},
    {"verify @DIR@/cover_dim.json", kData, R"(cover_dim\.json.*(dim|cent))"},
    {"verify @DIR@/a_dir", kData, R"(a_dir)"},
    {"verify @DIR@/cover_deep.json", kData,
     R"(cover_deep\.json.*'eps\[\]\.\.\.\[\] \(63 arrays\)'.*nested deeper than 64)"},
    {"verify @DIR@/cover_dup_key.json", kData, R"(cover_dup_key\.json.*'eps'.*appears twice)"},
    {"verify @DIR@/cover_good.json --samples 0", kUsage, R"(--samples.*0)"},
    {"verify @DIR@/cover_good.json --seed -1", kUsage, R"(--seed.*-1)"},
    {"verify @DIR@/cover_good.json --samples 100", kUsage,
     R"(--samples applies to the empirical check of covers in n >= 4 .*cover_good\.json is 2-D and is checked exactly)"},
    {"verify @DIR@/cover_good.json --seed 3", kUsage, R"(--seed applies to the empirical check)"},
};

const Row kRefine[] = {
    {"refine --count 5", kUsage, R"(--dim)"},
    {"refine --dim 2", kUsage, R"(--count)"},
    {"refine --dim 0 --count 5", kUsage, R"(--dim.*0)"},
    {"refine --dim 25 --count 5", kUsage, R"(--dim.*25)"},
    {"refine --dim 2 --count 0", kUsage, R"(--count.*0)"},
    {"refine --dim 2 --count -3", kUsage, R"(--count.*-3)"},
    {"refine --dim 2 --count nan", kUsage, R"(--count.*nan)"},
    {"refine --dim 3 --count 1e12", kUsage, R"(--count.*1e12)"},
    {"refine --dim 3 --count 1000000000000", kUsage, R"(--count.*1000000000000)"},
    {"refine --dim 3 --count 100000", kUsage, R"(--count.*100000.*--dim.*3)"},
    {"refine --dim 2 --count 5 --seed -1", kUsage, R"(--seed.*-1)"},
    {"refine --dim 2 --count 5 --starts 0", kUsage, R"(--starts.*0)"},
    {"refine --dim 2 --count 5 --hops -1", kUsage, R"(--hops.*-1)"},
    {"refine --dim 2 --count 5 --chains 0", kUsage, R"(--chains.*0)"},
    {"refine --dim 2 --count 5 --out @DIR@/no/such/dir/r.json", kUsage, R"(--out.*no/such/dir)"},
    // Small counts with far too many starts or hops: refused at once with an estimate.
    {"refine --dim 2 --count 50 --starts 100000", kUsage,
     R"(--count 50 in --dim 2 with --starts 100000 and --hops 200 would take about [0-9.e+]+ s)"},
    {"refine --dim 3 --count 12 --starts 100000 --hops 100000", kUsage,
     R"(--count 12 in --dim 3 with --starts 100000 and --hops 100000 would take about [0-9.e+]+ s)"},
};

const Row kTable[] = {
    {"table --out @DIR@/t --dims 0", kUsage, R"(--dims.*0)"},
    {"table --out @DIR@/t --dims 1-25", kUsage, R"(--dims.*25)"},
    {"table --out @DIR@/t --ratios nan", kUsage, R"(--ratios.*nan)"},
    {"table --out @DIR@/t --ratios -2", kUsage, R"(--ratios.*-2)"},
    {"table --out @DIR@/t --ratios 0", kUsage, R"(--ratios.*0)"},
    {"table --out @DIR@/t --ratios 1e7", kUsage, R"(--ratios.*1e7)"},
    {"table --out @DIR@/t --seed -1", kUsage, R"(--seed.*-1)"},
    {"table --out @DIR@/t --threads 0", kUsage, R"(--threads.*0)"},
    {"table --out @DIR@/t --budget -1", kUsage, R"(--budget.*-1)"},
    {"table --out @DIR@/t --budget inf", kUsage, R"(--budget.*inf)"},
    {"table --out @DIR@/t --max-points 0", kUsage, R"(--max-points.*0)"},
    {"table --out @DIR@/t --refine-hops -1", kUsage, R"(--refine-hops.*-1)"},
    {"table --out @DIR@/t --estimate-paths -1", kUsage, R"(--estimate-paths.*-1)"},
    {"table --out @DIR@/a_file", kUsage, R"(--out.*a_file)"},
    {"table --out @DIR@/t --frobnicate", kUsage, R"(--frobnicate)"},
};

// Each study row also names --dims 2 and --no-plots so that a row the
// program wrongly accepted would end quickly instead of running the grid.
const Row kStudy[] = {
    {"study --no-plots --dims 0", kUsage, R"(--dims.*0)"},
    {"study --no-plots --dims 1-25", kUsage, R"(--dims.*25)"},
    {"study --no-plots --dims 3-2", kUsage, R"(--dims.*3-2)"},
    {"study --no-plots --dims x", kUsage, R"(--dims.*'x')"},
    {"study --no-plots --dims 2 --l-delta 0", kUsage, R"(--l-delta.*0)"},
    {"study --no-plots --dims 2 --estimate-paths -3", kUsage, R"(--estimate-paths.*-3)"},
    {"study --no-plots --dims 2 --l-delta nan", kUsage, R"(--l-delta.*nan)"},
    {"study --no-plots --dims 2 --l-delta inf", kUsage, R"(--l-delta.*inf)"},
    {"study --no-plots --dims 2 --l-delta 11", kUsage, R"(--l-delta.*11)"},
    {"study --no-plots --dims 2 --l-delta 1,,2", kUsage, R"(--l-delta.*'')"},
    {"study --no-plots --dims 2 --mu-ratio -1", kUsage, R"(--mu-ratio.*-1)"},
    {"study --no-plots --dims 2 --mu-ratio nan", kUsage, R"(--mu-ratio.*nan)"},
    {"study --no-plots --dims 2 --mu-ratio 1001", kUsage, R"(--mu-ratio.*1001)"},
    {"study --no-plots --dims 2 --one-sided-rate 0", kUsage, R"(--one-sided-rate.*0)"},
    {"study --no-plots --dims 2 --one-sided-rate 1.5", kUsage, R"(--one-sided-rate.*1.5)"},
    {"study --no-plots --dims 2 --one-sided-rate nan", kUsage, R"(--one-sided-rate.*nan)"},
    {"study --no-plots --dims 2 --one-sided-rate x", kUsage, R"(--one-sided-rate.*x)"},
    {"study --no-plots --dims 2 --mu-ratio 600", kUsage, R"(--one-sided-rate.*600)"},
    {"study --no-plots --dims 2 --k 0", kUsage, R"(--k.*0)"},
    {"study --no-plots --dims 2 --k 1001", kUsage, R"(--k.*1001)"},
    {"study --no-plots --dims 2 --budgets 0", kUsage, R"(--budgets.*'0')"},
    {"study --no-plots --dims 2 --budgets -5", kUsage, R"(--budgets.*'-5')"},
    {"study --no-plots --dims 2 --budgets 1.5", kUsage, R"(--budgets.*'1.5')"},
    {"study --no-plots --dims 2 --budgets 1e16", kUsage, R"(--budgets.*'1e16')"},
    {"study --no-plots --dims 2 --cores 0", kUsage, R"(--cores.*0)"},
    {"study --no-plots --dims 2 --threads 0", kUsage, R"(--threads.*0)"},
    {"study --no-plots --dims 2 --work-budget -1", kUsage, R"(--work-budget.*-1)"},
    {"study --no-plots --dims 2 --work-budget 0", kUsage, R"(--work-budget.*0)"},
    {"study --no-plots --dims 2 --work-budget nan", kUsage, R"(--work-budget.*nan)"},
    {"study --no-plots --dims 2 --timing-samples 0", kUsage, R"(--timing-samples.*0)"},
    {"study --no-plots --dims 2 --refine-max-count 0", kUsage, R"(--refine-max-count.*0)"},
    {"study --no-plots --dims 2 --refine-max-count x", kUsage, R"(--refine-max-count)"},
    {"study --no-plots --dims 2 --out @DIR@/a_file", kUsage, R"(--out.*a_file)"},
    {"study --no-plots --dims 2 --frobnicate", kUsage, R"(--frobnicate)"},
    // An existing study.json that is not one: refused (3), never replaced
    // without --force. (study_truncated/, study_format/: MalformedFiles.)
    {"study --no-plots --dims 2 --out @DIR@/study_truncated", kData,
     R"(study_truncated/study.json.*not valid JSON)"},
    {"study --no-plots --dims 2 --out @DIR@/study_format", kData,
     R"(study_format/study.json.*'format')"},
};

const Row kPaperExample[] = {
    {"paper-example --start nan,0.5", kUsage, R"(--start.*nan)"},
    {"paper-example --start 0.4", kUsage, R"(--start.*1)"},
    {"paper-example --start 0.4,,0.6", kUsage, R"(--start: item 2 of .0.4,,0.6. is empty)"},
    {"paper-example --start 2,0", kUsage, R"(--start.*2.*free space)"},
    {"paper-example --horizons 1", kUsage, R"(--horizons.*1)"},
    {"paper-example --horizons -5", kUsage, R"(--horizons.*-5)"},
    {"paper-example --variant-gain 0", kUsage, R"(--variant-gain.*0)"},
    {"paper-example --variant-gain nan", kUsage, R"(--variant-gain.*nan)"},
    {"paper-example --variant-gain inf", kUsage, R"(--variant-gain.*inf)"},
    {"paper-example --variant-margin -1", kUsage, R"(--variant-margin.*-1)"},
    {"paper-example --variant-margin nan", kUsage, R"(--variant-margin.*nan)"},
    {"paper-example --goal-radius -1", kUsage, R"(--goal-radius.*-1)"},
    {"paper-example --goal-radius nan", kUsage, R"(--goal-radius.*nan)"},
    {"paper-example --lipschitz-samples 0", kUsage, R"(--lipschitz-samples.*0)"},
    {"paper-example --variant-horizons 0", kUsage, R"(--variant-horizons.*0)"},
    {"paper-example --out @DIR@/a_file", kUsage, R"(--out.*a_file)"},
};

struct Table {
  const char* name;
  const Row* rows;
  std::size_t size;
};

#define SPHERECOVER_TABLE(name, rows) \
  Table { name, rows, sizeof(rows) / sizeof(rows[0]) }

const Table kTables[] = {
    SPHERECOVER_TABLE("top level", kTopLevel),
    SPHERECOVER_TABLE("lattices", kLattices),
    SPHERECOVER_TABLE("lattice-check", kLatticeCheck),
    SPHERECOVER_TABLE("export-lattice", kExportLattice),
    SPHERECOVER_TABLE("generate-lattices", kGenerateLattices),
    SPHERECOVER_TABLE("optimize-lattice", kOptimizeLattice),
    SPHERECOVER_TABLE("cover", kCover),
    SPHERECOVER_TABLE("verify", kVerify),
    SPHERECOVER_TABLE("refine", kRefine),
    SPHERECOVER_TABLE("table", kTable),
    SPHERECOVER_TABLE("paper-example", kPaperExample),
    SPHERECOVER_TABLE("study", kStudy),
};

// Words that mean the program crashed or leaked an internal error.
const char* const kCrashMarkers[] = {"terminate called", "Aborted",      "Assertion",
                                     "what():",          "Segmentation", "AddressSanitizer",
                                     "runtime error:",   "std::",        "basic_string"};

void CheckRow(const Row& row, const std::string& dir, const std::string& subcommand) {
  const std::vector<std::string> args = Split(row.args, dir);
  SCOPED_TRACE(std::string("spherecover ") + row.args);
  const Result r = Spherecover(args);
  EXPECT_FALSE(r.timed_out) << "did not fail fast (" << r.seconds << " s)";
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "; stderr: " << r.err;
  EXPECT_EQ(r.code, row.code) << "stderr: " << r.err;
  EXPECT_EQ(r.out, "") << "stdout should be empty on an error";
  // Exactly one line.
  ASSERT_FALSE(r.err.empty()) << "no error message";
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
  const std::string line = r.err.substr(0, r.err.find('\n'));
  EXPECT_TRUE(std::regex_search(line, std::regex(row.error)))
      << "'" << line << "' does not match /" << row.error << "/";
  EXPECT_EQ(line.rfind("spherecover: ", 0), 0u) << line;
  for (const char* marker : kCrashMarkers)
    EXPECT_EQ(line.find(marker), std::string::npos) << marker << ": " << line;
  (void)subcommand;
}

// One test per table (so that ctest runs them in parallel), named after
// the subcommand.
class BadInputTable : public ::testing::TestWithParam<std::size_t> {};

std::string TableTestName(const ::testing::TestParamInfo<std::size_t>& info) {
  std::string name;
  for (const char* c = kTables[info.param].name; *c; ++c)
    name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
  return name;
}

TEST_P(BadInputTable, OneLineErrorWithADocumentedExitCode) {
  const Table& t = kTables[GetParam()];
  const std::string dir =
      ScratchDir(TableTestName(::testing::TestParamInfo<std::size_t>(GetParam(), 0)));
  MalformedFiles(dir);
  if (HasFatalFailure()) return;
  // Every file there before the rows, with its content: a failed run may
  // neither change nor remove one (nothing a user wrote is overwritten).
  std::vector<std::pair<std::string, std::string>> before;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) before.emplace_back(e.path().string(), Slurp(e.path().string()));
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < t.size; ++i) CheckRow(t.rows[i], dir, t.name);
  std::printf("[bad input] %s: %zu rows in %.1f s\n", t.name, t.size,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  // Nothing was written by the failed runs (only the files made above).
  EXPECT_FALSE(fs::exists(dir + "/gen"));
  EXPECT_FALSE(fs::exists(dir + "/t/covering_table.json"));
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "left behind: " << e.path();
  }
  for (const auto& [path, content] : before) {
    EXPECT_TRUE(fs::exists(path)) << "removed: " << path;
    EXPECT_EQ(Slurp(path), content) << "changed: " << path;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BadInput, BadInputTable,
                         ::testing::Range<std::size_t>(0, std::size(kTables)), TableTestName);

// Every subcommand main.cc registers has a table.
TEST(BadInput, EveryRegisteredSubcommandHasRows) {
  const Result help = Spherecover({"--help"}, 60);
  ASSERT_EQ(help.code, 0) << help.err;
  const std::string text = help.out;
  const std::size_t at = text.find("Subcommands:");
  ASSERT_NE(at, std::string::npos) << text;
  std::istringstream in(text.substr(at));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string name;
    if (!(words >> name)) continue;
    bool found = false;
    for (const Table& t : kTables) found = found || name == t.name;
    EXPECT_TRUE(found) << "no bad-input rows for the subcommand '" << name << "'";
  }
}

// --- Atomic writes ---------------------------------------------------------

std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicWrite, AnExistingFileIsKeptWithoutForce) {
  const std::string dir = ScratchDir("keep");
  const std::string user = "my own notes\n";
  // cover, refine: --out FILE.
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"cover", "--dim", "2", "--radius", "1", "--eps", "0.6"},
        std::vector<std::string>{"refine", "--dim", "2", "--count", "3", "--starts", "2"}}) {
    const std::string file = dir + "/" + cmd[0] + ".json";
    Write(file, user);
    std::vector<std::string> args = cmd;
    args.insert(args.end(), {"--out", file});
    const Result r = Spherecover(args, 120);
    EXPECT_EQ(r.code, kUsage) << cmd[0] << ": " << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex("--out.*" + cmd[0] + R"(\.json.*--force)")))
        << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_EQ(Slurp(file), user) << cmd[0] << " changed the user's file";
    // With --force it is replaced by a complete, valid file.
    args.push_back("--force");
    const Result f = Spherecover(args, 120);
    EXPECT_EQ(f.code, 0) << f.err;
    EXPECT_NO_THROW(json::parse(Slurp(file))) << cmd[0];
  }
  // paper-example: --out DIR with a user's file in it; refused before the
  // (long) computation, and nothing in DIR changes.
  {
    const std::string out = dir + "/paper";
    fs::create_directories(out);
    Write(out + "/trajectory.csv", user);
    const Result r =
        Spherecover({"paper-example", "--no-plots", "--horizons", "2", "--out", out}, 120);
    EXPECT_EQ(r.code, kUsage) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(--out.*trajectory\.csv.*--force)")))
        << r.err;
    EXPECT_LT(r.seconds, kFailFastSeconds) << "refused only after computing";
    EXPECT_EQ(Slurp(out + "/trajectory.csv"), user);
    EXPECT_EQ(Listing(out), std::vector<std::string>{"trajectory.csv"});
  }
  // table: a user file where the table goes that is not a table.
  {
    const std::string out = dir + "/table";
    fs::create_directories(out);
    Write(out + "/covering_table.json", user);
    const Result r = Spherecover({"table", "--dims", "1", "--ratios", "2", "--out", out}, 120);
    EXPECT_EQ(r.code, kData) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(covering_table\.json)"))) << r.err;
    EXPECT_EQ(Slurp(out + "/covering_table.json"), user);
  }
  fs::remove_all(dir);
}

TEST(AtomicWrite, AFailedRunLeavesNoPartialOrTemporaryFile) {
  const std::string dir = ScratchDir("failed");
  // Each run fails after parsing (the library refuses the value), so the
  // output path was known when it failed.
  const std::vector<std::vector<std::string>> runs = {
      {"cover", "--dim", "24", "--radius", "1e3", "--eps", "1", "--out", dir + "/huge.json"},
      {"cover", "--dim", "2", "--radius", "1", "--eps", "0.5", "--lattice", "E8", "--out",
       dir + "/e8.json"},
      {"cover", "--dim", "2", "--radius", "1", "--eps", "0.5", "--center", "1,2,3", "--out",
       dir + "/c.json"},
      {"refine", "--dim", "3", "--count", "100000", "--out", dir + "/r.json"},
      {"paper-example", "--start", "2,0", "--out", dir + "/paper"},
      {"table", "--dims", "1", "--ratios", "2", "--budget", "0", "--out", dir + "/table"},
      {"generate-lattices", "--only", "NoSuchLattice", "--out", dir + "/gen"},
  };
  for (const auto& args : runs) {
    const Result r = Spherecover(args);
    EXPECT_NE(r.code, 0) << args[0];
  }
  // Nothing at all (the directories are not even created).
  EXPECT_EQ(Listing(dir), std::vector<std::string>{}) << "a failed run left files";
  fs::remove_all(dir);
}

// SIGKILL while a long table run rewrites its file after every row: the
// file is always the old one or a complete new one, never truncated, and
// no temporary file is left behind except the one in flight (named
// .<file>.tmp.<pid>.<random>, removed by the next run).
TEST(AtomicWrite, KillNineLeavesTheOldOrACompleteNewFile) {
  const std::string dir = ScratchDir("kill");
  const std::string path = dir + "/covering_table.json";
  // A first, complete table of one row.
  const Result first = Spherecover({"table", "--dims", "1", "--ratios", "2", "--out", dir}, 120);
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string old_text = Slurp(path);
  ASSERT_NO_THROW(json::parse(old_text));
  // Then grow it row by row and kill the run at several moments.
  int complete_new = 0, old = 0;
  // 30 rows on one thread, recomputed (--force) each time, without
  // refinement and with a small budget: the file is rewritten every few
  // tens of milliseconds, so the kills land during writes.
  for (double kill_after : {0.05, 0.5, 1.0, 1.5, 2.0}) {
    const Result r =
        Spherecover({"table", "--dims", "1-6", "--ratios", "1.25,1.5,2,2.35,3", "--threads", "1",
                     "--refine-max-dim", "0", "--budget", "1e7", "--force", "--out", dir},
                    120, kill_after);
    const std::string text = Slurp(path);
    json j;
    ASSERT_NO_THROW(j = json::parse(text))
        << "after SIGKILL at " << kill_after << " s the table is truncated:\n"
        << text.substr(0, 200);
    ASSERT_TRUE(j.contains("rows"));
    (text == old_text ? old : complete_new) += 1;
    (void)r;
  }
  std::printf("[atomic write] 5 kills: %d left the old file, %d a complete new one\n", old,
              complete_new);
  // No stray files: only the table (a temp file in flight at the kill may
  // remain, but never under the table's own name).
  for (const std::string& name : Listing(dir)) {
    EXPECT_TRUE(name == "covering_table.json" || name.rfind(".covering_table.json.tmp.", 0) == 0)
        << name;
  }
  fs::remove_all(dir);
}

// Two runs writing the same --out at once do not clobber each other's
// temporary file: each result is complete, and one of them wins.
TEST(AtomicWrite, ConcurrentRunsDoNotShareATemporaryFile) {
  const std::string dir = ScratchDir("concurrent");
  const std::string out = dir + "/cover.json";
  std::vector<std::thread> threads;
  std::vector<Result> runs(4);
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i]() {
      runs[static_cast<std::size_t>(i)] = Spherecover(
          {"cover", "--dim", "3", "--radius", "2", "--eps", "0.3", "--out", out, "--force"}, 120);
    });
  }
  for (std::thread& t : threads) t.join();
  for (const Result& r : runs) EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NO_THROW(json::parse(Slurp(out)));
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"cover.json"});
  fs::remove_all(dir);
}

}  // namespace bad_input_test
