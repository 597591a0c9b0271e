// Copyright 2026 The spherecover Authors.
//
// `table`: covering tables, generated offline into data/tables/ (docs/covers.md,
// "Tables"; data/tables/README.md). For every dimension n and ratio R/eps it
// writes one row of ComputeCoveringTableRow (spherecover/cover/table.h): the
// centred, optimised and refined counts, the rigorous volume bound
// (R/eps)^n and the paper's bound (9) generalised with the Coxeter-Few-
// Rogers thickness.
//
// Rows are computed on --threads threads (a work queue: each thread takes
// the next row when it finishes one), or on MPI ranks under spherecover-mpi
// (grid_runner.h). After every row the whole table is
// rewritten through WriteFileSafely (temporary file and rename), so an
// interrupted run loses only the rows in flight, and a rerun computes only
// the rows the file lacks (resume). Progress goes to stderr, one line per
// row. The rows do not depend on the number of threads.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "commands.h"
#include "grid_runner.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/table.h"

namespace spherecover::app {
namespace {

constexpr const char* kTableFile = "covering_table.json";

std::vector<double> ParseRatios(const std::string& text) {
  return ParseNumberList("--ratios", text, 0.0, /*lo_included=*/false, 1e6);
}

std::string CountText(const TableCount& c) {
  if (!c.computed()) return "-";
  return (c.kind == TableCount::Kind::kEstimate ? "~" : "") + std::to_string(c.value);
}

void PrintTable(const std::vector<CoveringTableRow>& rows, std::ostream& os) {
  os << std::left << std::setw(4) << "n" << std::setw(8) << "R/eps" << std::setw(8) << "lattice"
     << std::right << std::setw(14) << "centered" << std::setw(14) << "optimized" << std::setw(10)
     << "refined" << std::setw(14) << "fewest" << std::setw(9) << "shell" << std::setw(14) << "best"
     << "  " << std::left << std::setw(24) << "best from" << std::right << std::setw(16)
     << "lower bound" << std::setw(14) << "CFR (9)"
     << "\n";
  for (const CoveringTableRow& r : rows) {
    os << std::left << std::setw(4) << r.dim << std::setw(8) << Fixed(r.ratio, 6) << std::setw(8)
       << r.lattice << std::right << std::setw(14) << CountText(r.centered) << std::setw(14)
       << CountText(r.optimized) << std::setw(10) << CountText(r.refined) << std::setw(14)
       << CountText(r.fewest) << std::setw(9) << CountText(r.shell) << std::setw(14)
       << CountText(r.best) << "  " << std::left << std::setw(24)
       << (r.best_method.empty() ? "-" : r.best_method) << std::right << std::setw(16)
       << r.lower_bound << std::setw(14) << Fixed(r.cfr_bound, 6) << "\n";
  }
  os << "~ an estimate (sampled beyond the budget, its standard error in the file's n_*_method; "
        "the volume formula in rows with estimate_paths = 0); - not computed (the method says "
        "why).\n"
        "fewest = the fewest centred count of any certified lattice; shell = a shell cover "
        "(docs/covers.md); best = the fewest certified count of the row, from the method named.\n"
        "lower bound = ceil((R/eps)^n), rigorous; CFR = tau_n (R/eps)^n, the paper's (9) "
        "generalised: a heuristic, not a bound for finite R/eps.\n";
}

}  // namespace

void RegisterTableCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners) {
  auto* sub = app.add_subcommand(
      "table", "Generate covering tables (centred, optimised, refined counts and bounds) offline");
  struct Args {
    std::string dims = "1-24";
    std::string ratios = "1.02,1.05,1.1,1.158,1.25,1.5,2,2.35,3,4";
    std::string out = "data/tables";
    int threads = 0;
    CoveringTableOptions options;
    bool json = false, force = false;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--dims", a->dims, "Dimensions: a list and ranges within 1-24, e.g. 1-8,12")
      ->capture_default_str();
  sub->add_option("--ratios", a->ratios, "Ratios R/eps (comma-separated, each > 0)")
      ->capture_default_str();
  sub->add_option("--out", a->out, "Output directory (the table is <DIR>/covering_table.json)")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "Worker threads (default: the hardware's cores)")
      ->check(CLI::Range(1, 1024))
      ->default_str("");  // not the variable's 0 (main.cc captures the other defaults)
  sub->add_option("--budget", a->options.work_budget,
                  "Work allowed per count (candidates x (cell facet pairs + 100); table.h)")
      ->capture_default_str();
  sub->add_option("--max-points", a->options.max_points, "Hard cap on the candidates of one clip")
      ->capture_default_str();
  sub->add_option("--starts", a->options.optimization_starts,
                  "Random starts of the offset search (fewer when the budget says so)")
      ->capture_default_str();
  sub->add_option("--seed", a->options.seed, "Seed of the offset search and the refinement")
      ->check(CLI::Validator(
          [](std::string& s) {
            return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos
                       ? std::string()
                       : "must be a non-negative integer, got '" + s + "'";
          },
          "UINT"))
      ->capture_default_str();
  sub->add_option("--refine-max-dim", a->options.refine_max_dim,
                  "Refine only up to this dimension (0-4; 4-D from the shell cover)")
      ->capture_default_str();
  sub->add_option("--refine-max-count", a->options.refine_max_count,
                  "Refine only optimised covers of at most this many centres")
      ->capture_default_str();
  sub->add_option("--refine-starts", a->options.refine_starts, "Multi-starts of the refinement")
      ->capture_default_str();
  sub->add_option("--refine-hops", a->options.refine_hops,
                  "Moves of the refinement's iterated local search (2-D rows)")
      ->capture_default_str();
  sub->add_flag("!--no-rank-lattices", a->options.rank_lattices,
                "Skip n_fewest, the centred count of every certified lattice of the dimension");
  sub->add_option("--estimate-paths", a->options.estimate_paths,
                  "Random descents of the sampled estimate beyond the budget (0: the volume "
                  "formula)")
      ->capture_default_str();
  sub->add_flag("--json", a->json, "Print the requested rows as a JSON array");
  sub->add_flag("--force", a->force,
                "Recompute the requested rows even if the file has them (and replace an "
                "unreadable file)");
  runners->emplace_back(sub, [a]() {
    const std::vector<int> dims = ParseDims(a->dims);
    const std::vector<double> ratios = ParseRatios(a->ratios);
    const CoveringTableOptions& options = a->options;
    std::string why;
    if (!options.IsValid(&why)) {
      // Name the flag rather than the field.
      static const std::pair<const char*, const char*> kFlags[] = {
          {"work_budget", "--budget"},
          {"max_points", "--max-points"},
          {"optimization_starts", "--starts"},
          {"refine_max_dim", "--refine-max-dim"},
          {"refine_max_count", "--refine-max-count"},
          {"refine_starts", "--refine-starts"},
          {"refine_hops", "--refine-hops"},
          {"estimate_paths", "--estimate-paths"}};
      for (const auto& [field, flag] : kFlags) {
        if (why.rfind(field, 0) == 0) {
          throw InvalidArgumentError(std::string(flag) + ": " + why.substr(why.find('=') + 2));
        }
      }
      throw InvalidArgumentError(why);
    }
    // On every rank, before the runner starts: a root that failed alone would
    // leave the other MPI ranks waiting.
    CheckOutputDirectory(a->out, {}, /*force=*/true);  // refuses - (standard output)
    const std::unique_ptr<GridRunner> runner_owner = MakeGridRunner(a->threads);
    GridRunner& runner = *runner_owner;
    const GridRunner::Compute compute = [&options](const std::string& task) {
      const nlohmann::json t = nlohmann::json::parse(task);
      return CoveringTableRowJson(
          ComputeCoveringTableRow(t.at("dim").get<int>(), t.at("ratio").get<double>(), options));
    };
    // Only the root reads and writes the table; other MPI ranks just work.
    if (!runner.is_root()) {
      runner.Run({}, compute, {});
      return 0;
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec || !fs::is_directory(a->out)) {
      throw InvalidArgumentError("--out: cannot create directory '" + a->out + "'" +
                                 (ec ? ": " + ec.message() : ""));
    }
    const std::string path = (fs::path(a->out) / kTableFile).string();

    // Existing rows (resume).
    std::map<std::pair<int, double>, CoveringTableRow> table;
    if (fs::exists(path)) {
      try {
        for (CoveringTableRow& r : ReadCoveringTableFile(path)) {
          const auto key = std::make_pair(r.dim, r.ratio);
          table.emplace(key, std::move(r));
        }
      } catch (const DataFileError& e) {
        if (!a->force) throw;
        std::cerr << "table: replacing an unreadable table (--force): " << e.what() << "\n";
        table.clear();
      }
    }
    std::vector<std::pair<int, double>> tasks;
    int reused = 0;
    for (int n : dims) {
      for (auto it = ratios.rbegin(); it != ratios.rend(); ++it) {
        const auto key = std::make_pair(n, *it);
        const auto found = table.find(key);
        if (found != table.end() && !a->force) {
          std::string diff;
          if (!SameTableOptions(found->second.options, options, &diff, n)) {
            std::ostringstream os;
            os << "the row n = " << n << ", R/eps = " << *it << " in " << path
               << " was computed with other options (" << diff
               << "); pass --force to recompute it, or use another --out";
            throw InvalidArgumentError(os.str());
          }
          ++reused;
          continue;
        }
        tasks.push_back(key);
      }
    }
    std::ostringstream command;
    command << "spherecover table --dims " << a->dims << " --ratios " << a->ratios << " --budget "
            << options.work_budget << " --max-points " << options.max_points << " --starts "
            << options.optimization_starts << " --seed " << options.seed << " --refine-max-dim "
            << options.refine_max_dim << " --refine-max-count " << options.refine_max_count
            << " --refine-starts " << options.refine_starts << " --refine-hops "
            << options.refine_hops << " --estimate-paths " << options.estimate_paths
            << (options.rank_lattices ? "" : " --no-rank-lattices");
    const TableProvenance provenance{command.str(), Version()};

    // The rows go through the grid runner (grid_runner.h): the threads of
    // this process, or MPI ranks under spherecover-mpi. A task is the pair
    // as JSON, a result the row as JSON (round-trip precision, so a row
    // read back serialises identically wherever it was computed).
    std::vector<std::string> task_text;
    for (const auto& [n, ratio] : tasks) {
      std::ostringstream t;
      t << std::setprecision(17) << "{\"dim\": " << n << ", \"ratio\": " << ratio << "}";
      task_text.push_back(t.str());
    }
    std::cerr << "table: " << dims.size() * ratios.size() << " rows requested; " << reused
              << " already in " << path << ", computing " << tasks.size() << " on "
              << runner.Describe() << "\n";
    std::size_t done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto save = [&]() {
      std::vector<CoveringTableRow> rows;
      for (const auto& [key, row] : table) rows.push_back(row);
      WriteFileSafely(path, CoveringTableToJson(rows, provenance), /*force=*/true);
    };
    runner.Run(task_text, compute, [&](std::size_t i, const std::string& result) {
      std::vector<CoveringTableRow> parsed = CoveringTableFromJson(
          std::string("{\"format\": \"") + kTableFormat + "\", \"rows\": [" + result + "]}",
          "result of " + task_text[i]);
      CoveringTableRow& row = parsed.at(0);
      table[{row.dim, row.ratio}] = row;
      save();  // an interruption loses only the rows in flight
      ++done;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "table: [" << done << "/" << tasks.size() << "] " << row.BriefReport() << "; "
                << Fixed(elapsed, 4) << " s elapsed\n";
    });
    if (tasks.empty() && !fs::exists(path)) save();
    std::cerr << "table: " << path << " holds " << table.size() << " rows\n";

    std::vector<CoveringTableRow> requested;
    for (int n : dims) {
      for (double r : ratios) requested.push_back(table.at({n, r}));
    }
    if (a->json) {
      std::cout << CoveringTableRowsJson(requested);
    } else {
      PrintTable(requested, std::cout);
    }
    return 0;
  });
}

}  // namespace spherecover::app
