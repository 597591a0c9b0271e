// Copyright 2026 The spherecover Authors.
// Subcommand registration for the spherecover program (private to apps/).
#ifndef SPHERECOVER_APPS_COMMANDS_H_
#define SPHERECOVER_APPS_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace spherecover::app {

// Each Register* adds its subcommand to `app` and stores in `*run` the
// function main calls when that subcommand was chosen. The function returns
// the process exit code.
using Runner = std::function<int()>;
void RegisterLatticeCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners);
void RegisterCoverCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners);
void RegisterMpcCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners);
void RegisterTableCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners);
void RegisterStudyCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners);

// The list arguments of the grid commands (table, study), in one place so
// that both accept and refuse the same things:
// - SplitCommas: items between commas, trimmed; "" and a trailing comma
//   give an empty item (which the parsers below refuse by name);
// - ParseDims: "1-24", "2,3,8", "1-4,8,10-12", sorted and without repeats,
//   each dimension in 1-24;
// - ParseNumberList: finite numbers in (lo, hi] ([lo, hi] if lo_included),
//   sorted and without repeats;
// - ParseVector: the coordinates of a point, "1,-2.5,3e-2", in order, each
//   a finite decimal number (no empty item, no "0x10", "inf" or "nan").
// Errors are InvalidArgumentError naming `flag` and the item at fault.
std::vector<std::string> SplitCommas(const std::string& s);
std::vector<int> ParseDims(const std::string& text, const std::string& flag = "--dims");
std::vector<double> ParseNumberList(const std::string& flag, const std::string& text, double lo,
                                    bool lo_included, double hi);
std::vector<double> ParseVector(const std::string& flag, const std::string& text);

// Writes `text` to `path` atomically: into a temporary file in the same
// directory (".<name>.tmp.<pid>.<random>", created exclusively, so two
// concurrent runs never share one), flushed to disk, then renamed over
// `path` (or, when `path` did not exist, hard-linked to it, which fails
// instead of replacing a file another process created meanwhile). An
// interrupted or killed run therefore leaves the old file or the complete
// new one, never a truncated file; a failed write removes its temporary
// file. Temporary files left by killed runs (their pid is gone) are
// removed. An existing file that differs is replaced only with force.
// Returns false when the file already holds exactly `text`.
// Throws InvalidArgumentError naming --out (`flag`) and the path when the
// path is empty, is a directory, its directory does not exist, it exists
// and differs without force, or it cannot be written.
// A `path` of "-" is standard output: the text is written there, whole, and
// nothing is compared or replaced (force is ignored).
bool WriteFileSafely(const std::string& path, const std::string& text, bool force,
                     const std::string& flag = "--out");

// "-", as a file to read or write, is standard input or output (the usual
// command-line habit). InputPath maps a file argument to the path to open:
// "-" to /dev/stdin (read until the kind's size cap, like any pipe), any
// other argument unchanged. A file literally named "-" is spelled ./-.
inline constexpr const char* kStandardStream = "-";
std::string InputPath(const std::string& argument);

// x with `digits` significant digits, for the columns of printed tables.
std::string Fixed(double x, int digits);

// Checks, before any work, that `path` could be written by WriteFileSafely
// (not empty, not a directory, its directory exists) and, without force,
// that it does not exist yet. Throws InvalidArgumentError naming `flag`.
// A file that exists with exactly the output's content is accepted by
// WriteFileSafely later, so `allow_existing` skips the existence check
// for callers whose output is reproducible.
void CheckOutputFile(const std::string& path, bool force, bool allow_existing,
                     const std::string& flag = "--out");

// Checks an output directory before any work: if it exists it must be a
// directory, and without force none of `names` may exist in it; "-" is
// refused (standard output holds one file, not a directory's). The
// directory is not created here.
void CheckOutputDirectory(const std::string& dir, const std::vector<std::string>& names, bool force,
                          const std::string& flag = "--out");

// Runs the figure script data/plots/<script> (under DataDirectory()) with
// `args` through Debian's /usr/bin/python3 (it has python3-matplotlib; a
// python3 earlier on PATH, a virtualenv, may lack it), else python3 from
// PATH. The arguments are passed as they are, with no shell in between, so
// any path (quotes, spaces, `$`) reaches the script unchanged; the script's
// standard output goes to standard error, so that `--json` output stays
// clean. Returns true if the script ran and exited with 0; otherwise prints
// "<who>: drawing the figures failed (...)" on stderr and returns false.
bool RunPlotScript(const std::string& who, const std::string& script,
                   const std::vector<std::string>& args);

// CLI11 validators with one-line messages that give the value:
// a non-negative integer that fits in 64 bits (CLI11 wraps "-1" for an
// unsigned option), a finite number > 0, a finite number >= 0.
CLI::Validator UnsignedInteger();
CLI::Validator FinitePositive();
CLI::Validator FiniteNonNegative();

// Exit codes (documented in README.md): 0 success, 1 a failed check or an
// internal error, 2 a usage error (bad flag, bad value), 3 a data file that
// cannot be read or fails validation.
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitData = 3;

// Refuses a request whose estimated time (one of the library's cost models:
// refine.h, fewest_cover.h, covering_radius.h, covering_optimization.h,
// lib/src/cover/placement.cc) exceeds `limit`, before any work:
// InvalidArgumentError "<what> would take about <seconds> s (estimate; the
// limit is <limit> s): <advice>".
void RefuseIfTooLong(double seconds, double limit, const std::string& what,
                     const std::string& advice);

// Mistyped names (names.cc). NearestName: the name of `names` nearest to
// `word` in edit distance, or "" when none is near enough to suggest.
// UnknownFlag: for the arguments after the subcommand's name, a message for
// the first "--flag" that `sub` does not have (with a suggestion), or "";
// CLI11 alone would report a required flag as missing instead ("--esp 0.5"
// gave "--eps is required").
std::string NearestName(const std::string& word, const std::vector<std::string>& names);
std::string UnknownFlag(const CLI::App& sub, const std::vector<std::string>& args);

// A value of an enumerated flag: one of `values`, or an alias in `aliases`
// (alias -> value), which the validator replaces by its value, so the
// command sees one spelling ("optimised" -> "optimized"). Anything else gets
// "must be one of a, b or c, got 'x'" with the nearest value or alias as a
// suggestion. Give it with ->transform(), not ->check(): CLI11 discards
// what a check writes into the value.
CLI::Validator OneOf(std::vector<std::string> values,
                     std::vector<std::pair<std::string, std::string>> aliases = {});

// The exit code after the output: `code`, or kExitFailure (with a line on
// stderr) when standard output could not be written (a full disk, a closed
// pipe, /dev/full), so that a truncated result never exits 0.
int FlushStandardOutput(int code);

}  // namespace spherecover::app

#endif  // SPHERECOVER_APPS_COMMANDS_H_
