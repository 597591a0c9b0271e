// Copyright 2026 The spherecover Authors.
//
// `study`: the dimension / overhead trade-off that the paper's conclusion
// (Sec. VI) leaves open (issue 4; the library is spherecover/mpc/study.h,
// the results are in docs/study.md). For every dimension n and every grid
// point (L delta, mu/(L eps)) it reports the number N of cover centres of
// the tube mouth (8), the steady-state bound against the tube without
// covering after k horizons, and the measured time of N nominal policies
// against delta; for every n and budget B the largest ratio R*/eps whose
// cover has at most B centres, hence the smallest R* reachable.
//
// The grid runs through GridRunner (grid_runner.h): first one timing task
// per dimension (so that timings are not disturbed by the count tasks),
// then one task per grid point and per (n, budget). Tasks and results are
// JSON strings. Only the root reads the resume file, writes files and
// prints; other ranks return after the two runs. The file DIR/study.json is
// rewritten (WriteFileSafely) at most every two seconds while results
// arrive and at the end, so an interrupted run loses little, and a rerun
// reuses every stored result with the same options (--force recomputes).
// Rows are deterministic apart from the *_seconds fields; the "timings"
// section is measured as a whole.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "commands.h"
#include "core/data_file_internal.h"
#include "core/json_internal.h"
#include "grid_runner.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/study.h"

namespace spherecover::app {
namespace {

using nlohmann::json;
using namespace spherecover::mpc;

constexpr const char* kStudyFile = "study.json";

std::vector<std::int64_t> ParseBudgets(const std::string& text) {
  std::set<std::int64_t> values;
  for (const std::string& item : SplitCommas(text)) {
    char* end = nullptr;
    const double v = item.empty() ? 0.0 : std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v) ||
        v != std::floor(v) || v < 1 || v > 1e15) {
      throw InvalidArgumentError("--budgets: '" + item + "' must be an integer in 1..1e15");
    }
    values.insert(static_cast<std::int64_t>(v));
  }
  return {values.begin(), values.end()};
}

std::string CountCell(const json& value, const json& exact) {
  if (value.is_null()) return "-";
  const std::int64_t count = value.get<std::int64_t>();
  // An estimate beyond int64 is stored saturated (n_centers_saturated):
  // printing 2^63 - 1 would pass it off as a count.
  if (count == std::numeric_limits<std::int64_t>::max()) return "> 9.2e18";
  return (exact == false ? "~" : "") + std::to_string(count);
}

std::string CsvValue(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    std::string q = "\"";
    for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return v.dump();
}

// The lattice whose cover gives a row's n_centers; rows written before the
// lattice ranking have only best_covering's, under "lattice".
std::string CountLattice(const json& r) {
  if (r.contains("n_centers_lattice") && r["n_centers_lattice"].is_string() &&
      !r["n_centers_lattice"].get<std::string>().empty()) {
    return r["n_centers_lattice"].get<std::string>();
  }
  return r["lattice"].get<std::string>();
}

std::string Csv(const std::vector<json>& rows, const std::vector<std::string>& columns) {
  std::ostringstream os;
  for (std::size_t i = 0; i < columns.size(); ++i) os << (i ? "," : "") << columns[i];
  os << "\n";
  for (const json& r : rows) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      os << (i ? "," : "") << (r.contains(columns[i]) ? CsvValue(r[columns[i]]) : "");
    }
    os << "\n";
  }
  return os.str();
}

struct Args {
  std::string dims = "2-24";
  std::string l_delta, mu_ratio, budgets;  // empty: the quick or the full grid's
  int k = 10;
  int cores = 64;
  bool full = false;
  std::string out;
  bool json = false, force = false, no_plots = false;
  bool lattice_only = false;
  int threads = 0;                                // not given: all cores
  double work_budget = 0.0;                       // used only when --work-budget is given
  int refine_max_count = 0;                       // used only when --refine-max-count is given
  int timing_samples = 0;                         // used only when --timing-samples is given
  std::int64_t estimate_paths = 0;                // used only when --estimate-paths is given
  double one_sided_rate = kStudySystemRateRatio;  // l / L of the rows at the one-sided rate
};

// The two grids (docs/study.md says why each value).
struct Grid {
  std::string l_delta, mu_ratio, budgets;
  StudyOptions options;
};
Grid QuickGrid() {
  Grid g;
  g.l_delta = "0.1,0.3,1";
  g.mu_ratio = "0.5,2";
  g.budgets = "10,100,1000,10000";
  g.options.table.work_budget = 1e7;
  g.options.table.max_points = 200'000;
  g.options.table.optimization_starts = 4;
  // Refined up to 4-D from at most 30 centres (both the table's defaults,
  // so that the study's counts are the table's): in 3-D the optimised clips
  // up to R/eps of about 2, in 4-D the cross-polytope and the D4 roots (R/eps
  // up to sqrt 2).
  g.options.table.refine_max_dim = 4;
  g.options.table.refine_max_count = 30;
  g.options.table.refine_starts = 20;
  g.options.budget_max_points = 2'000;
  g.options.budget_tolerance = 3e-3;
  g.options.timing_samples = 3;
  return g;
}
Grid FullGrid() {
  Grid g;
  g.l_delta = "0.01,0.02,0.05,0.1,0.2,0.3,0.5,0.75,1";
  g.mu_ratio = "0,0.25,0.5,1,2,4";
  g.budgets = "10,100,1000,10000,100000";
  // The covering table's defaults (table.h).
  g.options.budget_max_points = 2'000'000;
  g.options.budget_tolerance = 1e-4;
  g.options.timing_samples = 9;
  return g;
}

std::string PointTask(int n, double a, double m) {
  return json{{"kind", "point"}, {"dim", n}, {"l_delta", a}, {"mu_ratio", m}}.dump();
}
std::string BudgetTask(int n, std::int64_t b) {
  return json{{"kind", "budget"}, {"dim", n}, {"budget", b}}.dump();
}
std::string TimingTask(int n) { return json{{"kind", "timing"}, {"dim", n}}.dump(); }

std::string Compute(const std::string& task, const StudyOptions& options) {
  const json t = json::parse(task);
  const std::string kind = t.at("kind");
  if (kind == "point") {
    StudyPoint p;
    p.dim = t.at("dim");
    p.l_delta = t.at("l_delta");
    p.mu_ratio = t.at("mu_ratio");
    return StudyRowJson(ComputeStudyRow(p, options));
  }
  if (kind == "budget") {
    return BudgetResultJson(LargestRatioWithinBudget(t.at("dim"), t.at("budget"), options));
  }
  if (kind == "timing") return PolicyTimingJson(TimeRepresentativePolicy(t.at("dim"), options));
  throw std::runtime_error("unknown task kind '" + kind + "'");
}

// Keys of stored results.
using PointKey = std::tuple<int, double, double>;
using BudgetKey = std::pair<int, std::int64_t>;
PointKey KeyOfPoint(const json& r) {
  return {r.at("dim").get<int>(), r.at("l_delta").get<double>(), r.at("mu_ratio").get<double>()};
}
BudgetKey KeyOfBudget(const json& r) {
  return {r.at("dim").get<int>(), r.at("budget").get<std::int64_t>()};
}

// The stored study: results by key, as the JSON objects computed.
struct Store {
  std::map<PointKey, json> rows;
  std::map<BudgetKey, json> budgets;
  std::map<int, json> timings;
};

Store ReadStore(const std::string& path) {
  Store s;
  const json j =
      internal::ParseJson(internal::ReadDataFile(path, internal::kMaxTableFileBytes), path);
  if (!j.is_object() || j.value("format", "") != kStudyFormat) {
    throw DataFileError(path, "format", std::string("must be \"") + kStudyFormat + "\"");
  }
  try {
    for (const json& r : j.at("rows")) s.rows[KeyOfPoint(r)] = r;
    for (const json& r : j.at("budgets")) s.budgets[KeyOfBudget(r)] = r;
    for (const json& r : j.at("timings")) s.timings[r.at("dim").get<int>()] = r;
  } catch (const std::exception& e) {
    throw DataFileError(path, "rows", e.what());
  }
  return s;
}

// The fields derived from the stored results: a row gets its dimension's
// policy timings and the horizon times; a timing gets the timed optimum
// per budget. All measured values end in _seconds; the "timings" section
// is measured as a whole.
void AddTimingToRow(json* row, const json* timing, int local_cores, int cores) {
  for (const char* f :
       {"policy_seconds", "feedback_policy_seconds", "horizon_seconds", "horizon_at_cores_seconds"})
    (*row)[f] = nullptr;
  const double L = timing ? timing->at("lipschitz").get<double>() : 1.0;
  (*row)["delta_seconds"] = row->at("l_delta").get<double>() / L;
  if (!timing) return;
  const double t = timing->at("ocp_seconds");
  (*row)["policy_seconds"] = t;
  (*row)["feedback_policy_seconds"] = timing->at("feedback_seconds");
  if (row->at("n_centers").is_null()) return;
  const double n = row->at("n_centers").get<double>();
  (*row)["horizon_seconds"] = HorizonSeconds(n, t, local_cores);
  (*row)["horizon_at_cores_seconds"] = HorizonSeconds(n, t, cores);
}

// The smallest steady bound per L delta, at the rate L and, for rho < 1, at
// the one-sided rate l = rho L ((S2') of study.h): the same r_B, since the
// count depends on R*/eps alone.
void AddLDeltaToBudget(json* b, const std::vector<double>& l_deltas, double rho) {
  json per = json::array();
  const double r = b->at("max_ratio");
  const auto or_null = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  for (double a : l_deltas) {
    json p = {{"l_delta", a},
              {"min_steady_bound_over_mu_L", or_null(SteadyBoundOverMuL(a, r))},
              {"eps_over_mu_L", or_null(EpsOverMuL(a, r))}};
    if (rho < 1) p["min_steady_bound_one_sided_over_mu_L"] = or_null(SteadyBoundOverMuL(a, r, rho));
    per.push_back(p);
  }
  (*b)["by_l_delta"] = per;
}

// The row's counterpart at the one-sided rate l = rho L: the stored row at
// OneSidedStudyPoint (study.h), when there is one.
void AddOneSidedToRow(json* row, const std::map<std::tuple<int, double, double>, json>& rows,
                      double rho) {
  if (!(rho < 1)) return;
  StudyPoint p{row->at("dim").get<int>(), row->at("l_delta").get<double>(),
               row->at("mu_ratio").get<double>()};
  if (!(p.mu_ratio / rho <= 1000)) return;
  const StudyPoint q = OneSidedStudyPoint(p, rho);
  const auto it = rows.find({q.dim, q.l_delta, q.mu_ratio});
  if (it == rows.end()) return;
  const json& r = it->second;
  (*row)["one_sided"] = {{"rate_ratio", rho},
                         {"l_delta", q.l_delta},
                         {"mu_ratio", q.mu_ratio},
                         {"ratio", r.at("ratio")},
                         {"n_centers", r.at("n_centers")},
                         {"exact", r.at("exact")},
                         {"n_centers_from", r.at("n_centers_from")},
                         {"uncovered_bound_after_k", r.at("uncovered_bound_after_k")}};
}

void AddTimedToTiming(json* t, const Store& store, const std::vector<std::int64_t>& budgets,
                      int local_cores, int cores) {
  json timed = json::array();
  const int n = t->at("dim");
  for (std::int64_t B : budgets) {
    const auto it = store.budgets.find({n, B});
    if (it == store.budgets.end()) continue;
    for (int c : {local_cores, cores}) {
      double a = 0.0;
      const double s = TimedMinSteadyBound(it->second.at("max_ratio"), B, t->at("ocp_seconds"), c,
                                           t->at("lipschitz"), &a);
      timed.push_back({{"budget", B},
                       {"cores", c},
                       {"l_delta", a},
                       {"delta_seconds", a / t->at("lipschitz").get<double>()},
                       {"min_steady_bound_over_mu_L", std::isfinite(s) ? json(s) : json(nullptr)},
                       {"exact", it->second.at("exact")}});
    }
  }
  (*t)["timed_budgets"] = timed;
}

void PrintReport(const std::vector<json>& rows, const std::vector<json>& budgets,
                 const std::vector<json>& timings, const std::vector<double>& l_deltas, double rho,
                 int local_cores, int cores, std::ostream& os) {
  os << "Grid (eps = 1, L = 1: R*/eps = steady_bound; delta = L delta / L with L = 1 of the "
        "timing system)\n";
  os << std::left << std::setw(4) << "n" << std::setw(8) << "Ldelta" << std::setw(8) << "mu/Leps"
     << std::setw(9) << "R*/eps" << std::setw(10) << "lattice" << std::right << std::setw(14) << "N"
     << std::setw(10) << "from" << std::setw(14) << "uncov(k)" << std::setw(11) << "t_pol[s]"
     << std::setw(13) << "hor@" + std::to_string(local_cores) + "[s]" << std::setw(5) << "fit"
     << std::setw(13) << "hor@" + std::to_string(cores) + "[s]" << std::setw(5) << "fit";
  if (rho < 1) os << std::setw(14) << "N(l)";
  os << "\n";
  auto fits = [](const json& r, const char* f) -> std::string {
    if (r[f].is_null()) return "-";
    return r[f].get<double>() <= r["delta_seconds"].get<double>() ? "yes" : "no";
  };
  for (const json& r : rows) {
    os << std::left << std::setw(4) << r["dim"].get<int>() << std::setw(8) << Fixed(r["l_delta"], 4)
       << std::setw(8) << Fixed(r["mu_ratio"], 4) << std::setw(9) << Fixed(r["ratio"], 5)
       << std::setw(10) << CountLattice(r) << std::right << std::setw(14)
       << CountCell(r["n_centers"], r["exact"]) << std::setw(10)
       << r["n_centers_from"].get<std::string>() << std::setw(14)
       << Fixed(r["uncovered_bound_after_k"], 5) << std::setw(11)
       << (r["policy_seconds"].is_null() ? "-" : Fixed(r["policy_seconds"], 3)) << std::setw(13)
       << (r["horizon_seconds"].is_null() ? "-" : Fixed(r["horizon_seconds"], 3)) << std::setw(5)
       << fits(r, "horizon_seconds") << std::setw(13)
       << (r["horizon_at_cores_seconds"].is_null() ? "-" : Fixed(r["horizon_at_cores_seconds"], 3))
       << std::setw(5) << fits(r, "horizon_at_cores_seconds");
    if (rho < 1) {
      os << std::setw(14)
         << (r.contains("one_sided")
                 ? CountCell(r["one_sided"]["n_centers"], r["one_sided"]["exact"])
                 : std::string("-"));
    }
    os << "\n";
  }
  os << "~ an estimate (CountLatticeCover beyond the work budget: sampled, or the volume formula "
        "where the options say estimate_paths = 0; the row's n_*_method says which and why); "
        "uncov(k) = the tube without covering after k "
        "horizons; t_pol = measured OCP time of one policy (median); hor@c = ceil(N/c) t_pol; "
        "fit = hor <= delta"
     << (rho < 1 ? "; N(l) = N at the one-sided rate l = " + Fixed(rho, 4) +
                       " L (the row at rho L delta, mu/(rho L eps); - not in the grid)"
                 : std::string())
     << ".\n\n";
  os << "Budgets: r_B = the largest R*/eps whose certified cover (centred lattice, shell, or in "
        "2-D and 3-D refined) has <= B centres; smallest R* in "
        "units of mu/L for each L delta ((S2) of study.h; - = unreachable)\n";
  os << std::left << std::setw(4) << "n" << std::setw(8) << "B" << std::right << std::setw(10)
     << "r_B" << std::setw(22) << "cover";
  for (double a : l_deltas) os << std::setw(12) << "a=" + Fixed(a, 3);
  os << "\n";
  for (const json& b : budgets) {
    os << std::left << std::setw(4) << b["dim"].get<int>() << std::setw(8)
       << b["budget"].get<std::int64_t>() << std::right << std::setw(10)
       << ((b["exact"] == true ? "" : "~") + Fixed(b["max_ratio"], 5)) << std::setw(22)
       << (b.value("from", "lattice") == "shell"     ? "shell " + b.value("shell_code", "")
           : b.value("from", "lattice") == "refined" ? std::string("refined")
                                                     : b["lattice"].get<std::string>());
    for (const json& p : b["by_l_delta"]) {
      os << std::setw(12)
         << (p["min_steady_bound_over_mu_L"].is_null() ? "-"
                                                       : Fixed(p["min_steady_bound_over_mu_L"], 4));
    }
    os << "\n";
  }
  if (rho < 1 && !budgets.empty()) {
    os << "\nThe same at the one-sided rate l = " << Fixed(rho, 4)
       << " L ((S2'): the same r_B, the tube growing at l)\n";
    os << std::left << std::setw(4) << "n" << std::setw(8) << "B" << std::right << std::setw(10)
       << "r_B";
    for (double a : l_deltas) os << std::setw(12) << "a=" + Fixed(a, 3);
    os << "\n";
    for (const json& b : budgets) {
      os << std::left << std::setw(4) << b["dim"].get<int>() << std::setw(8)
         << b["budget"].get<std::int64_t>() << std::right << std::setw(10)
         << ((b["exact"] == true ? "" : "~") + Fixed(b["max_ratio"], 5));
      for (const json& p : b["by_l_delta"]) {
        const json& v = p["min_steady_bound_one_sided_over_mu_L"];
        os << std::setw(12) << (v.is_null() ? "-" : Fixed(v, 4));
      }
      os << "\n";
    }
  }
  os << "\nMeasured policy times (this machine; timing-dependent), and the smallest R*/(mu/L) "
        "when delta must hold ceil(B/c) policies\n";
  for (const json& t : timings) {
    os << "n = " << t["dim"].get<int>() << ": OCP " << Fixed(t["ocp_seconds"], 3)
       << " s (median of " << t["samples"].get<int>() << "; " << t["ocp_converged"].get<int>()
       << " converged), feedback " << Fixed(t["feedback_seconds"], 3) << " s;";
    for (const json& p : t["timed_budgets"]) {
      os << " B=" << p["budget"].get<std::int64_t>() << "@" << p["cores"].get<int>() << ": "
         << (p["min_steady_bound_over_mu_L"].is_null() ? "-"
                                                       : Fixed(p["min_steady_bound_over_mu_L"], 3));
    }
    os << "\n";
  }
}

}  // namespace

void RegisterStudyCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners) {
  auto* sub = app.add_subcommand(
      "study",
      "The dimension / overhead trade-off: cover counts, bounds, budgets and measured "
      "policy times for n = 2..24 (docs/study.md)");
  auto a = std::make_shared<Args>();
  sub->add_option("--dims", a->dims, "Dimensions: a list and ranges within 1-24")
      ->capture_default_str();
  sub->add_option("--l-delta", a->l_delta,
                  "L delta values, comma-separated, each in (0, 10] (default: the grid's)");
  sub->add_option("--mu-ratio", a->mu_ratio,
                  "mu/(L eps) values, comma-separated, each in [0, 1000] (default: the grid's)");
  sub->add_option("--k", a->k, "Horizons of the uncovered tube compared with (1-1000)")
      ->capture_default_str();
  sub->add_option("--budgets", a->budgets,
                  "Budgets B of policies per horizon, comma-separated integers (default: the "
                  "grid's)");
  sub->add_option("--cores", a->cores, "Cores of the extrapolated machine (>= 1)")
      ->capture_default_str();
  sub->add_flag("--full", a->full, "The whole grid with the covering table's work budgets");
  sub->add_option("--out", a->out,
                  "Output directory: study.json (resumable), study*.csv and the figures");
  sub->add_flag("--json", a->json, "Print the requested results as one JSON object");
  sub->add_flag("--force", a->force,
                "Recompute requested results even if the file has them (and replace an "
                "unreadable file)");
  sub->add_flag("--no-plots", a->no_plots, "Do not draw the figures");
  sub->add_flag("--lattice-only", a->lattice_only,
                "Lattice covers only: the shell covers do not compete in N or the budgets "
                "(rows still report n_shell)");
  // Whether --work-budget and --timing-samples were given is CLI11's count,
  // not a sentinel value: an explicit 0 is refused, never read as "default".
  // The defaults these name are not values of their variables, so the help
  // shows none (main.cc captures every other default).
  sub->add_option("--threads", a->threads, "Worker threads (default: the hardware's cores)")
      ->check(CLI::Range(1, 1024))
      ->default_str("");
  CLI::Option* work_budget =
      sub->add_option("--work-budget", a->work_budget,
                      "Work allowed per count (table.h; default: the grid's)")
          ->default_str("");
  CLI::Option* timing_samples =
      sub->add_option("--timing-samples", a->timing_samples,
                      "Solves per policy timing (1-1000; default: the grid's)")
          ->default_str("");
  CLI::Option* estimate_paths =
      sub->add_option(
             "--estimate-paths", a->estimate_paths,
             "Random descents of the sampled estimate beyond the budget (0: the volume formula; "
             "default: the grid's, 4000)")
          ->default_str("");
  CLI::Option* refine_max_count =
      sub->add_option("--refine-max-count", a->refine_max_count,
                      "Refine 2-D to 4-D covers of at most this many centres (>= 1; default: "
                      "the grid's, 30, the covering table's)")
          ->default_str("");
  sub->add_option("--one-sided-rate", a->one_sided_rate,
                  "l / L of the plant for the rows at the one-sided rate, in (0, 1]: each grid "
                  "point (a, m) also gets the row at (l/L a, m L/l); 1: none (default: 0.5, the "
                  "representative system's)")
      ->default_str("0.5");
  runners->emplace_back(sub, [a, work_budget, timing_samples, estimate_paths, refine_max_count]() {
    // Parsed identically on every rank.
    if (a->cores < 1 || a->cores > 1'000'000) {
      throw InvalidArgumentError("--cores: " + std::to_string(a->cores) + " must be in 1..1000000");
    }
    if (a->k < 1 || a->k > 1000) {
      throw InvalidArgumentError("--k: " + std::to_string(a->k) + " must be in 1..1000");
    }
    if (!std::isfinite(a->one_sided_rate) || !(a->one_sided_rate > 0) || a->one_sided_rate > 1) {
      throw InvalidArgumentError("--one-sided-rate: " + Fixed(a->one_sided_rate, 6) +
                                 " must be in (0, 1]");
    }
    const double rho = a->one_sided_rate;
    Grid grid = a->full ? FullGrid() : QuickGrid();
    const std::vector<int> dims = ParseDims(a->dims);
    const std::vector<double> l_deltas = ParseNumberList(
        "--l-delta", a->l_delta.empty() ? grid.l_delta : a->l_delta, 0.0, false, 10.0);
    const std::vector<double> mu_ratios = ParseNumberList(
        "--mu-ratio", a->mu_ratio.empty() ? grid.mu_ratio : a->mu_ratio, 0.0, true, 1000.0);
    const std::vector<std::int64_t> budgets =
        ParseBudgets(a->budgets.empty() ? grid.budgets : a->budgets);
    StudyOptions options = grid.options;
    options.horizons = a->k;
    options.shell_covers = !a->lattice_only;
    if (work_budget->count() > 0) {
      if (!std::isfinite(a->work_budget) || !(a->work_budget > 0)) {
        throw InvalidArgumentError("--work-budget: " + Fixed(a->work_budget, 6) +
                                   " must be finite and > 0");
      }
      options.table.work_budget = a->work_budget;
    }
    if (estimate_paths->count() > 0) {
      if (a->estimate_paths < 0) {
        throw InvalidArgumentError("--estimate-paths: " + std::to_string(a->estimate_paths) +
                                   " must be >= 0");
      }
      options.table.estimate_paths = a->estimate_paths;
    }
    if (refine_max_count->count() > 0) {
      if (a->refine_max_count < 1) {
        throw InvalidArgumentError("--refine-max-count: " + std::to_string(a->refine_max_count) +
                                   " must be >= 1");
      }
      options.table.refine_max_count = a->refine_max_count;
    }
    if (timing_samples->count() > 0) {
      if (a->timing_samples < 1 || a->timing_samples > 1000) {
        throw InvalidArgumentError("--timing-samples: " + std::to_string(a->timing_samples) +
                                   " must be in 1..1000");
      }
      options.timing_samples = a->timing_samples;
    }
    for (double l : l_deltas) {
      for (double m : mu_ratios) {
        if (StudyRatio(l, m) > 1e6) {
          throw InvalidArgumentError("--mu-ratio: " + Fixed(m, 6) + " with --l-delta " +
                                     Fixed(l, 6) + " gives R*/eps > 1e6");
        }
      }
    }
    // The grid's (a, m) and, below rho = 1, each one's point at the
    // one-sided rate (OneSidedStudyPoint), computed as ordinary rows; a
    // point already in the grid is not repeated.
    std::vector<std::pair<double, double>> points;
    for (double l : l_deltas)
      for (double m : mu_ratios) points.emplace_back(l, m);
    if (rho < 1) {
      for (double l : l_deltas) {
        for (double m : mu_ratios) {
          if (!(m / rho <= 1000)) {
            throw InvalidArgumentError("--one-sided-rate: " + Fixed(rho, 6) + " with --mu-ratio " +
                                       Fixed(m, 6) + " gives mu/(L eps) > 1000");
          }
          const StudyPoint q = OneSidedStudyPoint(StudyPoint{1, l, m}, rho);
          points.emplace_back(q.l_delta, q.mu_ratio);
        }
      }
    }
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    std::string why;
    if (!options.IsValid(&why)) throw InvalidArgumentError(why);
    const int local_cores = std::max(1u, std::thread::hardware_concurrency());

    // On every rank, before the runner starts (refuses -, standard output).
    if (!a->out.empty()) CheckOutputDirectory(a->out, {}, /*force=*/true);
    std::unique_ptr<GridRunner> runner = MakeGridRunner(a->threads);
    const bool root = runner->is_root();
    namespace fs = std::filesystem;
    std::string path;
    Store store;
    std::vector<std::string> timing_tasks, tasks;
    int reused = 0;
    const json row_options = json::parse(StudyRowOptionsJson(options));
    const json budget_options = json::parse(BudgetOptionsJson(options));
    const json timing_options = json::parse(TimingOptionsJson(options));
    if (root) {
      if (!a->out.empty()) {
        std::error_code ec;
        fs::create_directories(a->out, ec);
        if (ec || !fs::is_directory(a->out)) {
          throw InvalidArgumentError("--out: cannot create directory '" + a->out + "'" +
                                     (ec ? ": " + ec.message() : ""));
        }
        path = (fs::path(a->out) / kStudyFile).string();
        if (fs::exists(path)) {
          try {
            store = ReadStore(path);
          } catch (const DataFileError& e) {
            if (!a->force) throw;
            std::cerr << "study: replacing an unreadable file (--force): " << e.what() << "\n";
            store = Store{};
          }
        }
      }
      // A row's options are compared with table.refine_max_dim reduced to
      // what it means for the row's dimension, whether the row is refined
      // (as SameTableOptions compares the covering table's rows): a 5-D row
      // is the same whether 2 or 4 dimensions are refined, and whatever the
      // refinement's own settings. Other results (dim 0) are compared whole.
      const auto for_dim = [](json o, int dim) {
        if (dim > 0 && o.contains("table") && o["table"].contains("refine_max_dim")) {
          json& t = o["table"];
          json& r = t["refine_max_dim"];
          const bool refined = r.is_number_integer() && dim <= r.get<int>();
          r = refined ? "refined" : "not refined";
          if (!refined) {
            for (const char* key : {"refine_max_count", "refine_starts", "refine_hops"})
              t.erase(key);
          }
        }
        return o;
      };
      // A budget row's refinement settings count only where its refined
      // part runs (BudgetRefinedPartRuns, study.h), and there only its
      // starts and hops: elsewhere the row is the same whatever they are,
      // and rows stored without them (before the refined part) are reused.
      const auto for_budget = [](json o, int dim, std::int64_t budget) {
        // A missing or non-integer limit (a row stored before the refined
        // part) reads as -1, which no dimension or budget is within. A limit
        // beyond int, which the program never writes, is clamped to it.
        const auto limit = [&o](const char* key) {
          const std::int64_t x =
              o.contains(key) && o[key].is_number_integer() ? o[key].get<std::int64_t>() : -1;
          return static_cast<int>(std::clamp<std::int64_t>(x, -1, std::numeric_limits<int>::max()));
        };
        StudyOptions stored;
        stored.table.refine_max_dim = limit("refine_max_dim");
        stored.table.refine_max_count = limit("refine_max_count");
        const bool refined = BudgetRefinedPartRuns(dim, budget, stored);
        for (const char* key : {"refine_max_dim", "refine_max_count"}) o.erase(key);
        if (!refined) {
          for (const char* key : {"refine_starts", "refine_hops"}) o.erase(key);
        }
        return o;
      };
      auto reuse = [&](const json* stored, const json& want, const std::string& what, int dim = 0,
                       std::int64_t budget = 0) {
        if (!stored || a->force) return false;
        const auto normal = [&](const json& o) {
          return budget > 0 ? for_budget(o, dim, budget) : for_dim(o, dim);
        };
        if (normal(stored->at("options")) != normal(want)) {
          throw InvalidArgumentError("the " + what + " in " + path +
                                     " was computed with other options (" +
                                     stored->at("options").dump() + " != " + want.dump() +
                                     "); pass --force to recompute it, or use another --out");
        }
        ++reused;
        return true;
      };
      for (int n : dims) {
        const auto it = store.timings.find(n);
        if (!reuse(it == store.timings.end() ? nullptr : &it->second, timing_options,
                   "timing of n = " + std::to_string(n)))
          timing_tasks.push_back(TimingTask(n));
      }
      // Largest dimensions and ratios first: the slowest tasks start early.
      for (auto n = dims.rbegin(); n != dims.rend(); ++n) {
        for (auto pt = points.rbegin(); pt != points.rend(); ++pt) {
          const auto [l, m] = *pt;
          const auto it = store.rows.find({*n, l, m});
          if (!reuse(it == store.rows.end() ? nullptr : &it->second, row_options,
                     "row n = " + std::to_string(*n) + ", L delta = " + Fixed(l, 17) +
                         ", mu/(L eps) = " + Fixed(m, 17),
                     *n))
            tasks.push_back(PointTask(*n, l, m));
        }
        for (auto b = budgets.rbegin(); b != budgets.rend(); ++b) {
          const auto it = store.budgets.find({*n, *b});
          if (!reuse(it == store.budgets.end() ? nullptr : &it->second, budget_options,
                     "budget row n = " + std::to_string(*n) + ", B = " + std::to_string(*b), *n,
                     *b))
            tasks.push_back(BudgetTask(*n, *b));
        }
      }
      const std::size_t requested = dims.size() * (1 + points.size() + budgets.size());
      std::cerr << "study: " << (a->full ? "full" : "quick") << " grid, " << requested
                << " results requested; " << reused << " already in "
                << (path.empty() ? "(no --out)" : path) << ", computing "
                << timing_tasks.size() + tasks.size() << " on " << runner->Describe() << "\n";
    }

    std::ostringstream command;
    command << "spherecover study --dims " << a->dims << " --l-delta "
            << (a->l_delta.empty() ? grid.l_delta : a->l_delta) << " --mu-ratio "
            << (a->mu_ratio.empty() ? grid.mu_ratio : a->mu_ratio) << " --k " << a->k
            << " --budgets " << (a->budgets.empty() ? grid.budgets : a->budgets) << " --cores "
            << a->cores << (a->full ? " --full" : "") << " --one-sided-rate " << rho;
    if (a->work_budget != 0.0) command << " --work-budget " << a->work_budget;
    if (a->timing_samples != 0) command << " --timing-samples " << a->timing_samples;
    if (estimate_paths->count() > 0) command << " --estimate-paths " << a->estimate_paths;
    if (refine_max_count->count() > 0) command << " --refine-max-count " << a->refine_max_count;

    auto assemble = [&](bool requested_only) {
      json out;
      out["format"] = kStudyFormat;
      out["provenance"] = {{"command", command.str()}, {"version", Version()}};
      out["local_cores"] = local_cores;
      out["cores"] = a->cores;
      out["timing_dependent"] = "every field ending in _seconds, and the whole 'timings' section";
      std::set<int> dim_set(dims.begin(), dims.end());
      json rows = json::array(), bud = json::array(), tim = json::array();
      for (const auto& [key, r] : store.rows) {
        if (requested_only &&
            (!dim_set.count(std::get<0>(key)) ||
             !std::binary_search(points.begin(), points.end(),
                                 std::make_pair(std::get<1>(key), std::get<2>(key)))))
          continue;
        json row = r;
        AddOneSidedToRow(&row, store.rows, rho);
        const auto t = store.timings.find(std::get<0>(key));
        AddTimingToRow(&row, t == store.timings.end() ? nullptr : &t->second, local_cores,
                       a->cores);
        rows.push_back(row);
      }
      for (const auto& [key, b] : store.budgets) {
        if (requested_only &&
            (!dim_set.count(key.first) || !std::count(budgets.begin(), budgets.end(), key.second)))
          continue;
        json row = b;
        AddLDeltaToBudget(&row, l_deltas, rho);
        bud.push_back(row);
      }
      for (const auto& [n, t] : store.timings) {
        if (requested_only && !dim_set.count(n)) continue;
        json row = t;
        AddTimedToTiming(&row, store, budgets, local_cores, a->cores);
        tim.push_back(row);
      }
      out["rows"] = rows;
      out["budgets"] = bud;
      out["timings"] = tim;
      return out;
    };
    auto last_save = std::chrono::steady_clock::now() - std::chrono::hours(1);
    auto save = [&](bool now) {
      if (path.empty()) return;
      const auto t = std::chrono::steady_clock::now();
      if (!now && t - last_save < std::chrono::seconds(2)) return;
      WriteFileSafely(path, assemble(false).dump(1) + "\n", /*force=*/true);
      last_save = t;
    };

    const auto t0 = std::chrono::steady_clock::now();
    std::size_t done = 0;
    const std::size_t total = timing_tasks.size() + tasks.size();
    auto on_result = [&](std::size_t, const std::string& result) {
      json r = json::parse(result);
      std::ostringstream line;
      if (r.contains("ocp_seconds")) {
        line << "timing n = " << r["dim"].get<int>() << ": OCP " << Fixed(r["ocp_seconds"], 3)
             << " s, feedback " << Fixed(r["feedback_seconds"], 3) << " s";
        store.timings[r["dim"].get<int>()] = r;
      } else if (r.contains("budget")) {
        line << "n = " << r["dim"].get<int>() << ", B = " << r["budget"].get<std::int64_t>()
             << ": r_B = " << (r["exact"] == true ? "" : "~") << Fixed(r["max_ratio"], 6) << " ("
             << r["evaluations"].get<int>() << " counts)";
        store.budgets[KeyOfBudget(r)] = r;
      } else {
        line << "n = " << r["dim"].get<int>() << ", L delta = " << Fixed(r["l_delta"], 6)
             << ", mu/(L eps) = " << Fixed(r["mu_ratio"], 6)
             << ": R*/eps = " << Fixed(r["ratio"], 6)
             << ", N = " << CountCell(r["n_centers"], r["exact"]) << " (" << CountLattice(r) << ")";
        store.rows[KeyOfPoint(r)] = r;
      }
      ++done;
      save(done == total);
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "study: [" << done << "/" << total << "] " << line.str() << "; "
                << Fixed(elapsed, 4) << " s elapsed\n";
    };
    auto compute = [options](const std::string& task) { return Compute(task, options); };
    // Timings first, on their own, then the counts.
    runner->Run(timing_tasks, compute, on_result);
    runner->Run(tasks, compute, on_result);
    if (!root) return 0;
    save(true);
    if (!path.empty()) {
      // The CSV files of everything the file holds.
      const json all = assemble(false);
      std::vector<json> rows(all["rows"].begin(), all["rows"].end());
      for (json& r : rows) {
        auto fit = [&](const char* f) -> json {
          if (r[f].is_null()) return nullptr;
          return r[f].get<double>() <= r["delta_seconds"].get<double>();
        };
        r["fits_in_delta"] = fit("horizon_seconds");
        r["fits_in_delta_at_cores"] = fit("horizon_at_cores_seconds");
        if (r.contains("one_sided")) {
          const json& o = r["one_sided"];
          r["one_sided_rate_ratio"] = o["rate_ratio"];
          r["ratio_one_sided"] = o["ratio"];
          r["n_centers_one_sided"] = o["n_centers"];
          r["exact_one_sided"] = o["exact"];
        }
      }
      WriteFileSafely((fs::path(a->out) / "study.csv").string(),
                      Csv(rows, {"dim",
                                 "l_delta",
                                 "mu_ratio",
                                 "ratio",
                                 "lattice",
                                 "n_centers",
                                 "exact",
                                 "n_centers_from",
                                 "n_centers_lattice",
                                 "n_centered",
                                 "n_centered_exact",
                                 "n_optimized",
                                 "n_optimized_exact",
                                 "n_refined",
                                 "n_refined_exact",
                                 "fewest_lattice",
                                 "n_fewest",
                                 "n_fewest_exact",
                                 "shell_code",
                                 "n_shell",
                                 "n_shell_exact",
                                 "lower_bound",
                                 "cfr_bound",
                                 "cfr_excess",
                                 "steady_bound",
                                 "horizons",
                                 "uncovered_bound_after_k",
                                 "delta_seconds",
                                 "policy_seconds",
                                 "feedback_policy_seconds",
                                 "horizon_seconds",
                                 "fits_in_delta",
                                 "horizon_at_cores_seconds",
                                 "fits_in_delta_at_cores",
                                 "one_sided_rate_ratio",
                                 "ratio_one_sided",
                                 "n_centers_one_sided",
                                 "exact_one_sided"}),
                      true);
      std::vector<json> brows;
      for (const json& b : all["budgets"]) {
        for (const json& p : b["by_l_delta"]) {
          json r = {
              {"dim", b["dim"]},
              {"budget", b["budget"]},
              {"from", b.value("from", "lattice")},
              {"lattice", b["lattice"]},
              {"lattice_max_ratio", b.value("lattice_max_ratio", b["max_ratio"].get<double>())},
              {"shell_code", b.value("shell_code", "")},
              {"shell_max_ratio", b.value("shell_max_ratio", 0.0)},
              {"refined_max_ratio", b.value("refined_max_ratio", 0.0)},
              {"max_ratio", b["max_ratio"]},
              {"count_at_max_ratio", b["count_at_max_ratio"]},
              {"exact", b["exact"]}};
          r.update(p);
          brows.push_back(r);
        }
      }
      WriteFileSafely(
          (fs::path(a->out) / "study_budgets.csv").string(),
          Csv(brows, {"dim", "budget", "from", "lattice", "lattice_max_ratio", "shell_code",
                      "shell_max_ratio", "refined_max_ratio", "max_ratio", "count_at_max_ratio",
                      "exact", "l_delta", "min_steady_bound_over_mu_L", "eps_over_mu_L",
                      "min_steady_bound_one_sided_over_mu_L"}),
          true);
      std::vector<json> trows;
      for (const json& t : all["timings"]) {
        for (const json& p : t["timed_budgets"]) {
          json r = {{"dim", t["dim"]},
                    {"ocp_seconds", t["ocp_seconds"]},
                    {"feedback_seconds", t["feedback_seconds"]}};
          r.update(p);
          trows.push_back(r);
        }
      }
      WriteFileSafely(
          (fs::path(a->out) / "study_timing.csv").string(),
          Csv(trows, {"dim", "ocp_seconds", "feedback_seconds", "budget", "cores", "l_delta",
                      "delta_seconds", "min_steady_bound_over_mu_L", "exact"}),
          true);
      if (!a->no_plots) {
        RunPlotScript("study", "study.py", {a->out});
      }
      std::cerr << "study: " << path << " holds " << store.rows.size() << " rows, "
                << store.budgets.size() << " budget rows, " << store.timings.size() << " timings\n";
    }
    const json requested = assemble(true);
    if (a->json) {
      std::cout << requested.dump(1) << "\n";
    } else {
      std::vector<json> rows(requested["rows"].begin(), requested["rows"].end());
      std::vector<json> bud(requested["budgets"].begin(), requested["budgets"].end());
      std::vector<json> tim(requested["timings"].begin(), requested["timings"].end());
      PrintReport(rows, bud, tim, l_deltas, rho, local_cores, a->cores, std::cout);
    }
    return 0;
  });
}

}  // namespace spherecover::app
