// Copyright 2026 The spherecover Authors.
//
// `cover` and `verify`: lattice covers of a ball (the mouth of an MPC tube,
// paper Sec. III-B) and the independent verifier of any cover file.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "commands.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/cover_io.h"
#include "spherecover/cover/fewest_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"

namespace spherecover::app {
namespace {

using nlohmann::json;

std::string Num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// x as the shortest text that reads back as x (std::to_chars): a flag
// given as 0.027404 is recorded as 0.027404, not 0.027404000000000001, and
// the recorded command still reproduces the cover exactly.
std::string Shortest(double x) {
  std::array<char, 32> buf{};
  const auto end = std::to_chars(buf.data(), buf.data() + buf.size(), x).ptr;
  return std::string(buf.data(), end);
}

// Writes a comma-separated vector flag, each value as Shortest.
void PutVector(std::ostream& os, const char* flag, const std::vector<double>& v) {
  if (v.empty()) return;
  os << " " << flag << " ";
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? "," : "") << Shortest(v[i]);
}

// The command that reproduces a cover, with every flag that shapes it.
std::string CommandLine(int dim, double radius, double eps, const std::string& method,
                        const std::string& lattice, const std::string& placement,
                        std::uint64_t seed, bool seeded, const std::vector<double>& center,
                        const std::vector<double>& anchor) {
  std::ostringstream os;
  os << "spherecover cover --dim " << dim << " --radius " << Shortest(radius) << " --eps "
     << Shortest(eps);
  if (method == "shell") {
    os << " --method shell";
  } else {
    if (method == "fewest") os << " --method fewest";
    if (method == "lattice") os << " --lattice " << lattice;
    // --seed only where it shapes the cover (cover refuses it elsewhere).
    os << " --placement " << placement;
    if (seeded) os << " --seed " << seed;
  }
  PutVector(os, "--center", center);
  PutVector(os, "--anchor", anchor);
  return os.str();
}

json WitnessJson(const Eigen::VectorXd& w) {
  return std::vector<double>(w.data(), w.data() + w.size());
}

// --plot, before any work: a 2-D or 3-D cover that is built (not only
// counted), drawn into a new .svg or .png file (an existing one only with
// --force: a figure is a file the user may have made).
void CheckPlotFile(const std::string& plot, int dim, bool count_only, bool force) {
  if (count_only)
    throw InvalidArgumentError(
        "--plot and --count-only cannot be combined (--count-only builds no cover)");
  if (dim != 2 && dim != 3) {
    throw InvalidArgumentError("--plot draws 2-D and 3-D covers; --dim is " + std::to_string(dim));
  }
  const std::string ext = std::filesystem::path(plot).extension().string();
  if (ext != ".svg" && ext != ".png") {
    throw InvalidArgumentError("--plot: '" + plot +
                               "' must end in .svg or .png (the figure's format)");
  }
  CheckOutputFile(plot, force, /*allow_existing=*/false, "--plot");
}

// Draws the cover file `cover_json` into `plot` with data/plots/cover.py:
// the cover goes to a temporary file, the figure to a temporary name in
// plot's directory (with plot's extension, which sets the format), renamed
// onto plot when the script succeeds. A failed drawing is exit 1 (the cover
// itself was already printed or written).
void DrawCover(const std::string& cover_json, const std::string& plot) {
  namespace fs = std::filesystem;
  const fs::path target(plot);
  const std::string tag = ".tmp." + std::to_string(::getpid());
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::path figure = dir / ("." + target.stem().string() + tag + target.extension().string());
  const fs::path data = dir / ("." + target.stem().string() + tag + ".cover.json");
  {
    std::ofstream f(data, std::ios::binary);
    f << cover_json;
    if (!f.flush()) {
      std::error_code ec;
      fs::remove(data, ec);
      throw std::runtime_error("--plot: cannot write the temporary file '" + data.string() + "'");
    }
  }
  const bool drawn =
      RunPlotScript("spherecover cover --plot", "cover.py", {data.string(), figure.string()});
  std::error_code ec;
  fs::remove(data, ec);
  if (drawn) fs::rename(figure, target, ec);
  if (!drawn || ec) {
    fs::remove(figure, ec);
    throw std::runtime_error(
        "--plot: the figure '" + plot + "' was not drawn (" +
        (drawn ? "cannot rename it: " + ec.message()
               : std::string("data/plots/cover.py failed; it needs python3-matplotlib")) +
        ")");
  }
}

// The library names its fields (options.max_points); the command names
// its flags. Rethrows a budget error with the flags and values.
[[noreturn]] void RethrowWithFlags(const InvalidArgumentError& e, double radius, double eps) {
  std::string what = e.what();
  const std::string field = "options.max_points";
  const auto at = what.find(field);
  if (at == std::string::npos) throw e;
  what.replace(at, field.size(), "the --max-points budget (max_points)");
  const auto advice = what.find("; use CountLatticeCover");
  if (advice != std::string::npos) what.erase(advice);
  throw InvalidArgumentError("--radius " + Num(radius) + " --eps " + Num(eps) + ": " + what +
                             "; use --count-only for the count, or a larger --eps");
}

}  // namespace

void RegisterCoverCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners) {
  // --- cover ---------------------------------------------------------------
  {
    auto* sub = app.add_subcommand(
        "cover", "Cover the ball B(c, R) with balls of radius eps from a lattice");
    struct Args {
      int dim = 0;
      double radius = 0, eps = 0;
      std::string method = "lattice", lattice = "best", placement = "centered", out, plot;
      std::vector<double> center, anchor;  // from center_text, anchor_text
      std::string center_text, anchor_text;
      std::uint64_t seed = 1;
      long long max_points = 5'000'000;
      bool json = false, force = false, count_only = false, refine = false;
      int starts = 120, hops = RefineOptions{}.hops;
    };
    auto a = std::make_shared<Args>();
    sub->add_option("--dim", a->dim, "Dimension n (1-24)")->required()->check(CLI::Range(1, 24));
    sub->add_option("--radius", a->radius, "Radius R of the ball to cover (> 0)")
        ->required()
        ->check(FinitePositive());
    sub->add_option("--eps", a->eps, "Radius eps of the covering balls (> 0)")
        ->required()
        ->check(FinitePositive());
    sub->add_option("--method", a->method,
                    "lattice (a clip of --lattice), shell (centres on a spherical code of "
                    "certified covering "
                    "angle), refined (the same as --refine) or fewest (the fewest certified cover "
                    "over every "
                    "lattice clip, the shell covers and, in 2-D and 3-D, the refinement)")
        ->transform(OneOf({"lattice", "shell", "refined", "fewest"}));
    CLI::Option* sub_lattice = sub->add_option(
        "--lattice", a->lattice,
        "Catalog lattice name, best (the thinnest) or fewest (the fewest centres for this ball)");
    CLI::Option* sub_placement =
        sub->add_option("--placement", a->placement,
                        "centered (a lattice point at c), optimized (the offset minimising N) or "
                        "anchored (a lattice point at --anchor: one fixed lattice for every ball); "
                        "centred and optimised are the same")
            ->transform(OneOf({"centered", "optimized", "anchored"},
                              {{"centred", "centered"}, {"optimised", "optimized"}}));
    // Read as text: CLI11's own splitting drops empty items ("1,,2").
    sub->add_option("--center", a->center_text,
                    "Ball centre c (n comma-separated numbers; default the origin)");
    sub->add_option(
        "--anchor", a->anchor_text,
        "With --placement anchored: a point of the lattice (n comma-separated numbers; default "
        "the origin)");
    CLI::Option* sub_seed = sub->add_option("--seed", a->seed, "Seed of the optimised placement")
                                ->check(UnsignedInteger());
    // 5e6 candidates take ~1 GB (lattice_cover.h); 5e7 is the most that a
    // workstation holds.
    CLI::Option* sub_max_points =
        sub->add_option("--max-points", a->max_points,
                        "Budget of candidate lattice points (at most 5e7, ~10 GB)")
            ->check(CLI::Range(1LL, 50'000'000LL));
    CLI::Option* sub_out =
        sub->add_option("--out", a->out,
                        "Write the cover file here (- for standard output, instead of the report)");
    CLI::Option* sub_plot = sub->add_option("--plot", a->plot,
                                            "Draw the cover into this .svg or .png file (2-D and "
                                            "3-D; 3-D as three coordinate projections)");
    sub->add_flag("--force", a->force,
                  "Replace an existing --out file that differs, or --plot file");
    sub->add_flag("--count-only", a->count_only,
                  "Only count (exactly within the budget, else estimate)");
    sub->add_flag("--refine", a->refine,
                  "Refine with Ceres: remove centres and re-optimise while the cover holds");
    CLI::Option* sub_starts =
        sub->add_option("--starts", a->starts, "Multi-starts of the refinement")
            ->check(CLI::Range(1, 100000));
    CLI::Option* sub_hops = sub->add_option("--hops", a->hops,
                                            "Moves of the refinement's iterated local search (2-D, "
                                            "and 3-D up to 40 centres; 0: none)")
                                ->check(CLI::Range(0, 100000));
    sub->add_flag("--json", a->json, "Print JSON");
    runners->emplace_back(sub, [a, sub_out, sub_plot, sub_lattice, sub_placement, sub_seed,
                                sub_max_points, sub_starts, sub_hops]() {
      if (a->method == "refined") {  // the same as --refine
        a->method = "lattice";
        a->refine = true;
      }
      // Flags that shape only some methods are refused where they do not
      // apply, rather than silently ignored.
      if (a->method != "lattice") {
        if (a->refine) {
          throw InvalidArgumentError(
              "--refine does not apply to --method " + a->method +
              (a->method == "fewest" ? " (which refines in 2-D and 3-D itself)" : ""));
        }
        if (sub_lattice->count() > 0) {
          throw InvalidArgumentError(
              "--lattice does not apply to --method " + a->method +
              (a->method == "fewest" ? " (which ranks every certified lattice)" : ""));
        }
        if (a->method == "shell") {
          for (const CLI::Option* o :
               {sub_placement, sub_seed, sub_max_points, sub_starts, sub_hops}) {
            if (o->count() > 0)
              throw InvalidArgumentError(o->get_name() + " does not apply to --method shell");
          }
          if (!a->anchor.empty())
            throw InvalidArgumentError("--anchor does not apply to --method shell");
        }
      } else if (!a->refine) {
        for (const CLI::Option* o : {sub_starts, sub_hops}) {
          if (o->count() > 0)
            throw InvalidArgumentError(o->get_name() + " applies to --refine and --method fewest");
        }
        // A lattice placed at c or at an anchor draws no random numbers.
        if (sub_seed->count() > 0 && a->placement != "optimized") {
          throw InvalidArgumentError(
              "--seed applies to --placement optimized, --refine and --method fewest "
              "(got --placement " +
              a->placement + ")");
        }
      }
      if (a->refine && a->count_only) {
        throw InvalidArgumentError("--refine and --count-only cannot be combined");
      }
      if (a->count_only && !a->out.empty()) {
        throw InvalidArgumentError(
            "--out and --count-only cannot be combined (--count-only writes no cover)");
      }
      // --out '' is an error, not "no output": CLI11 tells them apart.
      if (sub_out->count() > 0) CheckOutputFile(a->out, a->force, /*allow_existing=*/true);
      if (sub_plot->count() > 0) CheckPlotFile(a->plot, a->dim, a->count_only, a->force);
      if (!a->center_text.empty()) a->center = ParseVector("--center", a->center_text);
      if (!a->anchor_text.empty()) a->anchor = ParseVector("--anchor", a->anchor_text);
      if (!a->anchor.empty() && a->placement != "anchored") {
        throw InvalidArgumentError(
            "--anchor is used only with --placement anchored (got --placement " + a->placement +
            ")");
      }
      if (!a->anchor.empty() && a->anchor.size() != static_cast<std::size_t>(a->dim)) {
        throw InvalidArgumentError("--anchor: has " + std::to_string(a->anchor.size()) +
                                   " numbers, but --dim is " + std::to_string(a->dim));
      }
      if (a->refine && a->placement != "centered") {
        throw InvalidArgumentError(
            "--placement " + a->placement +
            " does not apply to --refine, which starts from its own optimised "
            "lattice cover (refine.h); drop --placement");
      }
      if (!std::isfinite(a->radius / a->eps)) {
        throw InvalidArgumentError("--radius " + Num(a->radius) + " --eps " + Num(a->eps) +
                                   ": the ratio R/eps is not finite");
      }
      Ball ball;
      if (a->center.empty()) {
        ball.center = Eigen::VectorXd::Zero(a->dim);
      } else {
        ball.center = Eigen::Map<const Eigen::VectorXd>(
            a->center.data(), static_cast<Eigen::Index>(a->center.size()));
      }
      if (ball.center.size() != a->dim) {
        throw InvalidArgumentError("--center: has " + std::to_string(ball.center.size()) +
                                   " numbers, but --dim is " + std::to_string(a->dim));
      }
      ball.radius = a->radius;
      LatticeCoverOptions options;
      options.placement = a->placement == "optimized"  ? LatticeCoverOptions::Placement::kOptimized
                          : a->placement == "anchored" ? LatticeCoverOptions::Placement::kAnchored
                                                       : LatticeCoverOptions::Placement::kCentered;
      if (!a->anchor.empty()) {
        options.anchor = Eigen::Map<const Eigen::VectorXd>(
            a->anchor.data(), static_cast<Eigen::Index>(a->anchor.size()));
      }
      options.seed = a->seed;
      options.max_points = a->max_points;
      // The cover as JSON (stdout and/or --out) or one line of text.
      const auto Emit = [a](const BallCover& cover, const std::string& report,
                            const std::string& extra_flags) {
        Provenance prov;
        const bool seeded = a->refine || a->method == "fewest" || a->placement == "optimized";
        prov.command = CommandLine(a->dim, a->radius, a->eps, a->method, a->lattice, a->placement,
                                   a->seed, seeded, a->center, a->anchor) +
                       extra_flags;
        prov.version = Version();
        prov.seed = a->seed;
        const std::string text = (a->json || !a->out.empty() || !a->plot.empty())
                                     ? CoverToJson(cover, prov)
                                     : std::string();
        if (!a->out.empty()) WriteFileSafely(a->out, text, a->force);
        if (!a->plot.empty()) DrawCover(text, a->plot);
        if (a->out == kStandardStream) return;  // the cover file is the whole output
        if (a->json) {
          std::cout << text;
        } else {
          std::cout << cover.count() << " balls of radius " << a->eps << " cover B(c, " << a->radius
                    << ") in dimension " << a->dim << " (" << cover.method << ")\n"
                    << BriefReport(cover.certificate, cover.eps) << "\n";
          if (!report.empty()) std::cout << report << "\n";
        }
      };
      if (a->method != "lattice") {
        FewestCoverOptions fo;
        fo.lattice = options;
        fo.refine_options.seed = a->seed;
        fo.refine_options.starts = a->starts;
        fo.refine_options.hops = a->hops;
        FewestCoverRanking ranking;
        if (a->method == "fewest") {
          double seconds = 0.0;
          try {
            seconds = FewestCoverSeconds(ball, a->eps, Catalog::Default(), fo);
          } catch (const InvalidArgumentError& e) {
            RethrowWithFlags(e, a->radius, a->eps);
          }
          const bool refining = a->dim == 2 || a->dim == 3;
          RefuseIfTooLong(
              seconds, fo.max_seconds,
              "cover: --method fewest of --radius " + Num(a->radius) + " at --eps " + Num(a->eps) +
                  " in --dim " + std::to_string(a->dim) + " with --placement " + a->placement +
                  (refining ? " (and the refinement with --starts " + std::to_string(a->starts) +
                                  (refining ? " and --hops " + std::to_string(a->hops) : "") + ")"
                            : ""),
              std::string("use a larger --eps") + (refining ? " or fewer --starts" : "") +
                  (a->placement == "optimized" ? ", or --placement centered" : ""));
        }
        if (a->method == "shell") {
          const ShellCoverDesign plan = RequireShellCoverPlan(ball, a->eps);
          ranking.candidates.push_back(
              {CoverCandidate::Kind::kShell, "shell:" + plan.name(), nullptr, plan.count(), true});
        }
        if (a->count_only) {
          try {
            if (a->method == "fewest")
              ranking = CountFewestCover(ball, a->eps, Catalog::Default(), fo);
          } catch (const InvalidArgumentError& e) {
            RethrowWithFlags(e, a->radius, a->eps);
          }
          const CoverCandidate& best = ranking.best();
          if (a->json) {
            const char* kind = best.kind == CoverCandidate::Kind::kLattice ? "lattice"
                               : best.kind == CoverCandidate::Kind::kShell ? "shell"
                                                                           : "exact";
            json out{{"dim", a->dim},
                     {"radius", a->radius},
                     {"eps", a->eps},
                     {"count", best.count},
                     {"exact", best.exact},
                     {"method", best.method},
                     {"certificate", {{"kind", kind}}}};
            if (best.lattice) out["lattice"] = best.lattice->name();
            json candidates = json::array();
            for (const CoverCandidate& c : ranking.candidates) {
              candidates.push_back({{"method", c.method}, {"count", c.count}, {"exact", c.exact}});
            }
            out["candidates"] = candidates;
            std::cout << out.dump(1) << "\n";
          } else {
            std::cout << best.method << ": " << (best.exact ? "" : "about ") << best.count
                      << " balls\n";
            if (ranking.candidates.size() > 1) {
              std::cerr << "fewest:";
              for (const CoverCandidate& c : ranking.candidates) {
                std::cerr << " " << c.method << " " << (c.exact ? "" : "~") << c.count;
              }
              std::cerr << "\n";
            }
          }
          return 0;
        }
        BallCover cover;
        try {
          cover = a->method == "shell"
                      ? MakeShellCover(ball, a->eps)
                      : MakeFewestCover(ball, a->eps, Catalog::Default(), fo, &ranking);
        } catch (const InvalidArgumentError& e) {
          RethrowWithFlags(e, a->radius, a->eps);
        }
        std::string report;
        if (a->method == "fewest") {
          std::ostringstream os;
          os << "fewest:";
          for (const CoverCandidate& c : ranking.candidates)
            os << " " << c.method << " " << (c.exact ? "" : "~") << c.count;
          report = os.str();
        }
        Emit(cover, report, "");
        return 0;
      }
      // "fewest": every certified catalog lattice of this dimension, counted
      // with the placement asked for (the optimised one under --refine, which
      // starts from it), and the one with the fewest centres taken.
      std::string ranking;
      std::vector<LatticeCandidate> ranked;
      const Lattice* resolved = nullptr;
      if (a->lattice == "fewest") {
        LatticeCoverOptions rank_options = options;
        if (a->refine) rank_options.placement = LatticeCoverOptions::Placement::kOptimized;
        try {
          RefuseIfTooLong(
              RankLatticesSeconds(ball, a->eps, Catalog::Default(), rank_options),
              kMaxLatticeCoverSeconds,
              "cover: --lattice fewest (a count of every certified lattice) of --radius " +
                  Num(a->radius) + " at --eps " + Num(a->eps) + " in --dim " +
                  std::to_string(a->dim) + " with --placement " + ToString(rank_options.placement),
              std::string("use a larger --eps") +
                  (rank_options.placement == LatticeCoverOptions::Placement::kOptimized
                       ? (a->refine ? "" : ", or --placement centered")
                       : ", or a smaller --max-points"));
          ranked = RankLatticesByCount(ball, a->eps, Catalog::Default(), rank_options);
        } catch (const InvalidArgumentError& e) {
          RethrowWithFlags(e, a->radius, a->eps);
        }
        resolved = ranked.front().lattice;
        std::ostringstream os;
        os << "fewest (" << ToString(rank_options.placement) << "):";
        for (const LatticeCandidate& c : ranked) {
          os << " " << c.lattice->name() << " " << (c.count.exact ? "" : "~") << c.count.count;
        }
        ranking = os.str();
      } else {
        try {
          resolved = &Catalog::Default().Resolve(a->lattice, a->dim);
        } catch (const InvalidArgumentError& e) {
          throw InvalidArgumentError("--lattice '" + a->lattice + "': " + e.what());
        }
      }
      const Lattice& lattice = *resolved;
      if (lattice.dim() != a->dim) {
        throw InvalidArgumentError("--lattice '" + a->lattice + "' has dimension " +
                                   std::to_string(lattice.dim()) + ", but --dim is " +
                                   std::to_string(a->dim));
      }
      if (a->refine) {
        // Fail fast: refinement of a large cover would run for hours.
        LatticeCoverOptions probe = options;
        probe.placement = LatticeCoverOptions::Placement::kCentered;
        const std::int64_t limit = MaxRefineCentres(a->dim);
        probe.max_points = limit;
        probe.estimate_paths = 200;  // an order of magnitude decides the probe
        const LatticeCoverCount c = CountLatticeCover(ball, a->eps, lattice, probe);
        if (c.count > limit) {
          const bool saturated = c.count == std::numeric_limits<std::int64_t>::max();
          throw InvalidArgumentError(
              "--refine: the lattice cover of --radius " + Num(a->radius) + " at --eps " +
              Num(a->eps) + " has " +
              (saturated ? std::string("more than 9.2e18")
                         : (c.exact ? "" : "about ") + std::to_string(c.count)) +
              " centres; in dimension " + std::to_string(a->dim) + " refinement is limited to " +
              std::to_string(limit) + " (drop --refine, or use a larger --eps)");
        }
        RefineOptions ro;
        ro.seed = a->seed;
        ro.starts = a->starts;
        ro.hops = a->hops;
        // The hops run in 2-D and in 3-D (FewerBalls, refine.h).
        const bool hopping = a->dim == 2 || a->dim == 3;
        RefuseIfTooLong(FewerBallsSeconds(ball, a->eps, lattice, ro), ro.max_seconds,
                        "--refine: refining the lattice cover of --radius " + Num(a->radius) +
                            " at --eps " + Num(a->eps) + " (" + (c.exact ? "" : "about ") +
                            std::to_string(c.count) + " centres) in --dim " +
                            std::to_string(a->dim) + " with --starts " + std::to_string(a->starts) +
                            (hopping ? " and --hops " + std::to_string(a->hops) : ""),
                        std::string("use fewer --starts") + (hopping ? " or --hops" : "") +
                            ", a larger --eps, or drop --refine");
      } else {
        RefuseIfTooLong(
            LatticeCoverSeconds(ball, a->eps, lattice, options, !a->count_only),
            kMaxLatticeCoverSeconds,
            "cover: the lattice cover of --radius " + Num(a->radius) + " at --eps " + Num(a->eps) +
                " in --dim " + std::to_string(a->dim) + " with --placement " + a->placement +
                " and --max-points " + std::to_string(a->max_points),
            a->placement == "optimized" ? "use a larger --eps, or --placement centered"
                                        : "use a larger --eps or a smaller --max-points");
      }
      if (!ranking.empty()) std::cerr << ranking << "\n";
      if (a->count_only) {
        const LatticeCoverCount c = CountLatticeCover(ball, a->eps, lattice, options);
        if (a->json) {
          // Beyond 2^63 - 1 the count is the estimate as a number, flagged.
          json out{{"dim", a->dim},
                   {"radius", a->radius},
                   {"eps", a->eps},
                   {"lattice", lattice.name()},
                   {"count", c.saturated() ? json(c.value) : json(c.count)},
                   {"exact", c.exact},
                   {"method", c.method}};
          if (c.saturated()) out["count_exceeds_int64"] = true;
          if (!ranked.empty()) {
            json candidates = json::array();
            for (const LatticeCandidate& r : ranked) {
              candidates.push_back({{"lattice", r.lattice->name()},
                                    {"count", r.count.count},
                                    {"exact", r.count.exact}});
            }
            out["candidates"] = candidates;
          }
          std::cout << out.dump(1) << "\n";
        } else {
          std::cout << lattice.name() << ": " << (c.exact ? "" : "about ");
          if (c.saturated()) {
            std::cout << std::setprecision(3) << c.value;
          } else {
            std::cout << c.count;
          }
          std::cout << " balls (" << c.method << ")\n";
        }
        return 0;
      }
      BallCover cover;
      std::string refine_report;
      try {
        if (a->refine) {
          RefineOptions ro;
          ro.seed = a->seed;
          ro.starts = a->starts;
          ro.hops = a->hops;
          const RefineSummary summary = FewerBalls(ball, a->eps, lattice, ro);
          cover = summary.cover;
          refine_report = summary.BriefReport();
        } else {
          cover = MakeLatticeCover(ball, a->eps, lattice, options);
        }
      } catch (const InvalidArgumentError& e) {
        RethrowWithFlags(e, a->radius, a->eps);
      }
      Emit(cover, refine_report,
           a->refine ? " --refine --starts " + std::to_string(a->starts) + " --hops " +
                           std::to_string(a->hops)
                     : "");
      return 0;
    });
  }
  // --- refine --------------------------------------------------------------
  {
    auto* sub = app.add_subcommand(
        "refine", "Smallest radius at which N equal balls cover the unit ball (Ceres)");
    struct Args {
      int dim = 2, count = 0, starts = 120, hops = RefineOptions{}.hops,
          chains = RefineOptions{}.chains;
      std::uint64_t seed = 1;
      std::string out;
      bool json = false, force = false;
    };
    auto a = std::make_shared<Args>();
    sub->add_option("--dim", a->dim, "Dimension n (1-24)")->required()->check(CLI::Range(1, 24));
    sub->add_option("--count", a->count, "Number N of balls")
        ->required()
        ->check(CLI::Range(1, 100000));
    sub->add_option("--seed", a->seed, "Seed of the multi-start")->check(UnsignedInteger());
    sub->add_option("--starts", a->starts, "Multi-starts")->check(CLI::Range(1, 100000));
    sub->add_option("--hops", a->hops,
                    "Moves of the iterated local search after the starts (2-D, and 3-D up to 40 "
                    "centres; 0: none)")
        ->check(CLI::Range(0, 100000));
    sub->add_option("--chains", a->chains, "Best distinct starts the hops are shared among")
        ->check(CLI::Range(1, 1000));
    sub->add_option("--out", a->out,
                    "Write the cover file here (- for standard output, instead of the report)");
    sub->add_flag("--force", a->force, "Replace an existing --out file that differs");
    sub->add_flag("--json", a->json, "Print JSON");
    runners->emplace_back(sub, [a]() {
      if (!a->out.empty()) CheckOutputFile(a->out, a->force, /*allow_existing=*/true);
      RefineOptions ro;
      ro.seed = a->seed;
      ro.starts = a->starts;
      ro.hops = a->hops;
      ro.chains = a->chains;
      // The hops run in 2-D and in the exact 3-D search.
      const bool hopping = a->dim == 2 || (a->dim == 3 && a->count <= kRefine3DExactMaxCount);
      RefuseIfTooLong(
          MinimalCoveringRadiusSeconds(a->dim, a->count, ro), ro.max_seconds,
          "refine: --count " + std::to_string(a->count) + " in --dim " + std::to_string(a->dim) +
              " with --starts " + std::to_string(a->starts) +
              (hopping ? " and --hops " + std::to_string(a->hops) : ""),
          std::string("use a smaller --count or fewer --starts") + (hopping ? " or --hops" : ""));
      const RefineSummary s = MinimalCoveringRadius(a->dim, a->count, ro);
      Provenance prov;
      prov.command = "spherecover refine --dim " + std::to_string(a->dim) + " --count " +
                     std::to_string(a->count) + " --seed " + std::to_string(a->seed) +
                     " --starts " + std::to_string(a->starts) + " --hops " +
                     std::to_string(a->hops) + " --chains " + std::to_string(a->chains);
      prov.version = Version();
      prov.seed = a->seed;
      if (!a->out.empty()) WriteFileSafely(a->out, CoverToJson(s.cover, prov), a->force);
      if (a->out == kStandardStream) return 0;  // the cover file is the whole output
      if (a->json) {
        json centers = json::array();
        for (int i = 0; i < s.cover.count(); ++i) {
          const Eigen::VectorXd c = s.cover.centers.col(i);
          centers.push_back(std::vector<double>(c.data(), c.data() + c.size()));
        }
        std::cout
            << json{{"format", kRefineFormat},
                    {"dim", a->dim},
                    {"count", a->count},
                    {"radius", s.radius},
                    {"centers", centers},
                    {"certificate",
                     {{"kind", ToString(s.cover.certificate.kind)},
                      {"covered", s.cover.certificate.covered},
                      {"max_gap", s.cover.certificate.max_gap},
                      {"witness", WitnessJson(s.cover.certificate.witness)},
                      {"samples", s.cover.certificate.samples},
                      {"seed", s.cover.certificate.seed}}},
                    {"method", s.cover.method},
                    {"provenance",
                     {{"command", prov.command}, {"version", prov.version}, {"seed", prov.seed}}},
                    {"termination", ToString(s.termination)},
                    {"starts", s.starts_run},
                    {"hops", s.hops_run},
                    {"seconds", s.seconds}}
                   .dump(1)
            << "\n";
      } else {
        std::cout << s.BriefReport() << "\n";
      }
      return 0;
    });
  }
  // --- verify --------------------------------------------------------------
  {
    auto* sub = app.add_subcommand(
        "verify", "Independently check a cover file (exact in 2-D/3-D, empirical above)");
    auto file = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    auto samples = std::make_shared<long long>(20000);
    auto seed = std::make_shared<std::uint64_t>(1);
    sub->add_option("file", *file, "Cover file (spherecover-cover/1 JSON; - for standard input)")
        ->required();
    sub->add_flag("--json", *as_json, "Print JSON");
    CLI::Option* sub_samples =
        sub->add_option("--samples", *samples, "Random samples for the empirical check (n >= 4)")
            ->check(CLI::Range(1LL, 1'000'000'000LL));
    CLI::Option* sub_seed = sub->add_option("--seed", *seed, "Seed of the empirical check (n >= 4)")
                                ->check(UnsignedInteger());
    runners->emplace_back(sub, [file, as_json, samples, seed, sub_samples, sub_seed]() {
      if (std::filesystem::is_directory(*file))
        throw DataFileError(*file, "", "is a directory, not a cover file");
      const BallCover cover = ReadCoverFile(InputPath(*file));
      // The exact check of 2-D and 3-D covers samples nothing.
      for (const CLI::Option* o : {sub_samples, sub_seed}) {
        if (o->count() > 0 && cover.ball.dim() <= 3) {
          throw InvalidArgumentError(
              o->get_name() + " applies to the empirical check of covers in n >= 4 (" + *file +
              " is " + std::to_string(cover.ball.dim()) + "-D and is checked exactly)");
        }
      }
      VerifyOptions vo;
      vo.empirical.samples = *samples;
      vo.empirical.seed = *seed;
      const Certificate c = VerifyCover(cover, vo);
      if (*as_json) {
        std::cout << json{{"covered", c.covered},
                          {"max_gap", c.max_gap},
                          {"eps", cover.eps},
                          {"kind", ToString(c.kind)},
                          {"witness", WitnessJson(c.witness)},
                          {"samples", c.samples},
                          {"seed", c.seed},
                          {"count", cover.count()},
                          {"method", c.method}}
                         .dump(1)
                  << "\n";
      } else {
        std::cout << *file << ": " << BriefReport(c, cover.eps) << "\n";
      }
      return c.covered ? 0 : kExitFailure;
    });
  }
}

}  // namespace spherecover::app
