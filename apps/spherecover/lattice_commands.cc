// Copyright 2026 The spherecover Authors.
//
// `lattices`, `lattice-check`, `generate-lattices`, `export-lattice` and
// `optimize-lattice`: the lattice catalog (docs/lattices.md), and
// the local search for thinner coverings (issue 2's rediscovery).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/covering_optimization.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice_io.h"

namespace spherecover::app {
namespace {

using nlohmann::json;

json LatticeRow(const Lattice& l) {
  json j;
  j["name"] = l.name();
  j["dim"] = l.dim();
  j["det"] = l.det();
  j["min_norm"] = l.min_norm() ? json(*l.min_norm()) : json(nullptr);
  const auto& rho = l.covering_radius();
  const bool certified = l.thickness().has_value();
  j["covering_radius"] = rho ? json(std::sqrt(rho->squared)) : json(nullptr);
  j["certificate"] = rho ? ToString(rho->certificate) : "unknown";
  j["thickness"] = certified ? json(*l.thickness()) : json(nullptr);
  j["normalized_thickness"] = certified ? json(*l.normalized_thickness()) : json(nullptr);
  // With an upper-bound certificate the radius and thickness are what the
  // lattice is certified to achieve, not necessarily its true values.
  j["bound"] = !rho                                                 ? "none"
               : rho->certificate == RadiusCertificate::kUpperBound ? "upper"
               : rho->certificate == RadiusCertificate::kLowerBound ? "lower"
                                                                    : "exact";
  if (rho && rho->certificate == RadiusCertificate::kLowerBound) {
    j["covering_radius_lower_bound"] = std::sqrt(rho->squared);
    j["thickness_lower_bound"] = Thickness(l.dim(), rho->squared, l.det());
  }
  const CoveringRecord rec = BestKnownCoveringRecord(l.dim());
  j["best_known_thickness"] = rec.thickness ? json(*rec.thickness) : json(nullptr);
  j["best_known_lattice"] = rec.lattice;
  j["best_known_source"] = rec.source;
  j["ratio"] = (certified && rec.thickness) ? json(*l.thickness() / *rec.thickness) : json(nullptr);
  // "record" (equal to 6 significant figures), "gap" (thicker than the
  // record: the catalog lacks the record lattice), or "unknown".
  j["record_status"] = !(certified && rec.thickness)                          ? "unknown"
                       : std::abs(*l.thickness() / *rec.thickness - 1) < 5e-7 ? "record"
                                                                              : "gap";
  j["source"] = rho ? rho->source : "";
  j["construction"] = l.construction();
  j["aliases"] = l.aliases();
  return j;
}

std::string FileName(const std::string& lattice_name) {
  std::string f;
  for (char c : lattice_name)
    f += c == '*' ? std::string("_dual") : c == '^' ? std::string("_r") : std::string(1, c);
  return f + ".json";
}

// --exact of lattice-check and optimize-lattice (ComputeCoveringRadiusExactly).
void AddExactOption(CLI::App* sub, std::string* exact, const std::string& what) {
  sub->add_option(
         "--exact", *exact,
         what +
             ": voronoi (the cell), delaunay (a Delaunay certificate), or auto (the cell by fast "
             "pivoting; a Delaunay certificate when the entries are too large for it)")
      ->transform(OneOf({"auto", "voronoi", "delaunay"}));
}

// --exact, already checked by OneOf.
ExactRadiusMethod ParseExact(const std::string& s) {
  return s == "voronoi"    ? ExactRadiusMethod::kVoronoi
         : s == "delaunay" ? ExactRadiusMethod::kDelaunay
                           : ExactRadiusMethod::kAuto;
}

}  // namespace

void RegisterLatticeCommands(CLI::App& app, std::vector<std::pair<CLI::App*, Runner>>* runners) {
  // --- lattices ---------------------------------------------------------
  {
    auto* sub = app.add_subcommand("lattices",
                                   "List the lattice catalog and the best covering per dimension");
    auto dim = std::make_shared<int>(0);
    auto as_json = std::make_shared<bool>(false);
    auto all = std::make_shared<bool>(false);
    sub->add_option("--dim", *dim, "Only this dimension (1-24; default: every dimension)")
        ->check(CLI::Range(1, 24))
        ->default_str("");  // not the variable's 0 (main.cc captures the other defaults)
    sub->add_flag("--json", *as_json, "Print a JSON array");
    sub->add_flag("--all", *all, "List every catalog lattice, not only the best per dimension");
    runners->emplace_back(sub, [dim, as_json, all]() {
      const Catalog& catalog = Catalog::Default();
      json rows = json::array();
      for (int n = 1; n <= 24; ++n) {
        if (*dim && n != *dim) continue;
        const Lattice& best = catalog.BestCovering(n);
        if (*all || *dim) {
          for (const auto& l : catalog.lattices()) {
            if (l.dim() != n) continue;
            json row = LatticeRow(l);
            row["best"] = &l == &best;
            rows.push_back(row);
          }
        } else {
          json row = LatticeRow(best);
          row["best"] = true;
          rows.push_back(row);
        }
      }
      if (*as_json) {
        std::cout << rows.dump(1) << "\n";
        return 0;
      }
      std::cout << std::left << std::setw(11) << "lattice" << std::setw(4) << "n" << std::setw(13)
                << "cov.radius" << std::setw(12) << "thickness" << std::setw(12) << "record"
                << std::setw(9) << "ratio"
                << "certificate\n";
      for (const auto& r : rows) {
        auto num = [](const json& v, int prec) {
          if (v.is_null()) return std::string("-");
          std::ostringstream os;
          os << std::setprecision(prec) << v.get<double>();
          return os.str();
        };
        std::cout << std::setw(11)
                  << (r["name"].get<std::string>() +
                      (r["best"].get<bool>() && (*all || *dim) ? " <" : ""))
                  << std::setw(4) << r["dim"].get<int>() << std::setw(13)
                  << (r["bound"] == "upper" ? "<=" : "") + num(r["covering_radius"], 7)
                  << std::setw(12) << (r["bound"] == "upper" ? "<=" : "") + num(r["thickness"], 7)
                  << std::setw(12) << num(r["best_known_thickness"], 7) << std::setw(9)
                  << num(r["ratio"], 5) << r["certificate"].get<std::string>() << "\n";
      }
      std::cout << "ratio = thickness / best known lattice covering thickness (literature); "
                   "'<' marks best_covering(n); '<=' a proven upper bound.\n";
      for (const auto& r : rows) {
        if (r["best"].get<bool>() && r["record_status"] == "gap") {
          // A certified catalog lattice at the record that is not
          // best_covering(n) (CatalogEntry::best_covering_candidate).
          const int n = r["dim"].get<int>();
          std::string at_record;
          for (const auto& l : catalog.lattices()) {
            const CoveringRecord rec = BestKnownCoveringRecord(n);
            if (l.dim() == n && l.thickness() && rec.thickness &&
                std::abs(*l.thickness() / *rec.thickness - 1) < 5e-7) {
              at_record = l.name();
            }
          }
          if (!at_record.empty()) {
            std::cout << "n = " << n << ": the catalog's " << at_record
                      << " attains the record, but best_covering(" << n
                      << ") is not yet it (docs/lattices.md); the gap is the ratio above.\n";
            continue;
          }
          std::cout << "n = " << n << ": the record lattice ("
                    << r["best_known_lattice"].get<std::string>()
                    << ") is not in the catalog; the gap is the ratio above.\n";
        }
      }
      return 0;
    });
  }
  // --- lattice-check ------------------------------------------------------
  {
    auto* sub =
        app.add_subcommand("lattice-check", "Recompute and certify a lattice's covering radius");
    auto target = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    auto starts = std::make_shared<long long>(2000);
    auto seed = std::make_shared<unsigned long long>(1);
    auto exact = std::make_shared<std::string>("auto");
    sub->add_option("lattice", *target,
                    "Catalog name, or a lattice file (JSON or Nebe-Sloane; - for standard input)")
        ->required();
    AddExactOption(sub, exact.get(), "Exact method for n <= 8");
    sub->add_flag("--json", *as_json, "Print a JSON object");
    sub->add_option("--starts", *starts, "Random starts of the adversarial search")
        ->check(CLI::Range(1LL, 100000000LL));
    sub->add_option("--seed", *seed, "Seed of the adversarial search")->check(UnsignedInteger());
    runners->emplace_back(sub, [target, as_json, starts, seed, exact]() {
      std::optional<Lattice> owned;
      const Lattice* l = nullptr;
      if (std::filesystem::is_directory(*target)) {
        throw DataFileError(*target, "", "is a directory, not a lattice file");
      }
      if (*target == kStandardStream || std::filesystem::exists(*target)) {
        owned.emplace(ReadLatticeFile(InputPath(*target)));
        l = &*owned;
      } else {
        l = &Catalog::Default().Get(*target);
      }
      CertifyOptions options;
      options.adversarial.random_starts = *starts;
      options.adversarial.seed = *seed;
      {
        const std::unique_ptr<ClosestPointDecoder> decoder = MakeDecoder(*l);
        const std::string where =
            "lattice-check: '" + *target + "' (dimension " + std::to_string(l->dim()) + ")" +
            (decoder->name() == "generic" ? " has no fast decoder;"
                                          : ", decoder " + decoder->name() + ":");
        RefuseIfTooLong(AdversarialSearchSeconds(*l, *decoder, options.adversarial),
                        kMaxAdversarialSeconds,
                        where + " the adversarial search with --starts " + std::to_string(*starts),
                        "use fewer --starts");
      }
      options.exact = ParseExact(*exact);
      const LatticeCheckReport r = CheckLattice(*l, options);
      if (*as_json) {
        json j = {{"name", r.name},
                  {"dim", r.dim},
                  {"covering_radius", r.covering_radius},
                  {"method", r.method},
                  {"deep_hole_distance", r.deep_hole_distance},
                  {"adversarial_max", r.adversarial_max},
                  {"samples", r.samples},
                  {"seed", *seed},
                  {"voronoi_vertices", r.voronoi_vertices},
                  {"relevant_vectors", r.relevant_vectors},
                  {"delaunay_simplices", r.delaunay_simplices},
                  {"consistent", r.consistent},
                  {"message", r.message}};
        std::cout << j.dump(1) << "\n";
      } else {
        std::cout << std::setprecision(12) << r.name << " (n = " << r.dim << "): covering radius "
                  << r.covering_radius << " by " << r.method << "; deep hole at "
                  << r.deep_hole_distance << "; adversarial max " << r.adversarial_max << " over "
                  << r.samples << " decoder calls (seed " << *seed << "): " << r.message << "\n";
      }
      return r.consistent ? 0 : kExitFailure;
    });
  }
  // --- generate-lattices ----------------------------------------------------
  {
    auto* sub = app.add_subcommand(
        "generate-lattices",
        "Build every catalog lattice from its construction and write data/lattices");
    auto out = std::make_shared<std::string>();
    auto force = std::make_shared<bool>(false);
    auto only = std::make_shared<std::string>();
    sub->add_option("--out", *out, "Output directory (default: the data directory's lattices/)");
    sub->add_flag("--force", *force, "Replace existing files that differ");
    sub->add_option("--only", *only, "Only the catalog entry of this name");
    runners->emplace_back(sub, [out, force, only]() {
      if (!only->empty()) {
        bool known = false;
        for (const CatalogEntry& e : CatalogDefinition()) known = known || e.name == *only;
        if (!known) throw InvalidArgumentError("--only: '" + *only + "' is not a catalog entry");
      }
      const std::string dir = out->empty() ? DataDirectory() + "/lattices" : *out;
      CheckOutputDirectory(dir, {}, /*force=*/true);
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec)
        throw InvalidArgumentError("--out: cannot create the directory '" + dir +
                                   "': " + ec.message());
      int written = 0, same = 0;
      for (const CatalogEntry& e : CatalogDefinition()) {
        if (!only->empty() && e.name != *only) continue;
        std::cerr << "generate-lattices: " << e.name << "...\n";
        const Lattice l = BuildCatalogLattice(e);
        if (WriteFileSafely(dir + "/" + FileName(l.name()), LatticeToJson(l), *force)) {
          ++written;
        } else {
          ++same;
        }
      }
      std::cerr << "generate-lattices: " << written << " written, " << same << " unchanged in "
                << dir << "\n";
      return 0;
    });
  }
  // --- optimize-lattice -----------------------------------------------------
  {
    auto* sub = app.add_subcommand(
        "optimize-lattice",
        "Locally minimise the covering density from a lattice, then certify the result exactly");
    struct Args {
      std::string start, name, out, format = "json", exact = "auto";
      int starts = 4, max_outer = 60, max_kkt = 1000;
      unsigned long long seed = 1;
      double perturbation = 1e-3, scale = 1e5, barrier_final = 1e-7;
      bool json = false, force = false;
    };
    auto a = std::make_shared<Args>();
    sub->add_option(
           "lattice", a->start,
           "Start: a catalog name, or a lattice file (JSON or Nebe-Sloane; - for standard input)")
        ->required();
    sub->add_option("--starts", a->starts, "Starts, each a seeded perturbation of the start")
        ->check(CLI::Range(1, 10000));
    sub->add_option("--seed", a->seed, "Seed of the perturbations")->check(UnsignedInteger());
    sub->add_option(
           "--perturbation", a->perturbation,
           "Size of the random symmetric perturbation of each start (trace-n Gram matrix), >= 0")
        ->check(CLI::Range(0.0, 1.0));
    sub->add_option("--max-outer", a->max_outer, "L-type moves (wall crossings) per start")
        ->check(CLI::Range(0, 100000));
    sub->add_option("--barrier-final", a->barrier_final,
                    "Final barrier parameter of the BFGS barrier, in (0, 1e-3]; its active set is "
                    "then polished "
                    "(--max-kkt)")
        ->check(CLI::Range(1e-15, 1e-3));
    sub->add_option("--max-kkt", a->max_kkt,
                    "Active sets of at most this many constraints get the exact KKT polish, larger "
                    "ones Newton "
                    "steps in the Gram parameters (0: always Newton)")
        ->check(CLI::Range(0, 100000000));
    sub->add_option("--scale", a->scale,
                    "The Gram matrix at covering radius 1 is scaled by this and rounded to "
                    "integers (1e2..1e12)")
        ->check(CLI::Range(1e2, 1e12));
    sub->add_option("--name", a->name, "Name of the result (default: the start's name + '-opt')");
    CLI::Option* out_opt = sub->add_option("--out", a->out,
                                           "Write the certified result to this lattice file (- for "
                                           "standard output, instead of the report)");
    sub->add_option("--format", a->format, "File format of --out: json or nebe-sloane")
        ->transform(OneOf({"json", "nebe-sloane"}));
    AddExactOption(sub, &a->exact, "How the result is certified");
    sub->add_flag("--force", a->force, "Replace an existing --out file that differs");
    sub->add_flag("--json", a->json, "Print a JSON object");
    runners->emplace_back(sub, [a, out_opt]() {
      if (!std::isfinite(a->perturbation)) {
        throw InvalidArgumentError("--perturbation " + std::to_string(a->perturbation) +
                                   " must be finite and >= 0");
      }
      if (!std::isfinite(a->scale)) {
        throw InvalidArgumentError("--scale " + std::to_string(a->scale) +
                                   " must be finite, in [1e2, 1e12]");
      }
      if (out_opt->count() > 0) CheckOutputFile(a->out, a->force, /*allow_existing=*/true);
      if (std::filesystem::is_directory(a->start)) {
        throw DataFileError(a->start, "", "is a directory, not a lattice file");
      }
      const Lattice start = a->start == kStandardStream || std::filesystem::exists(a->start)
                                ? ReadLatticeFile(InputPath(a->start))
                                : Catalog::Default().Get(a->start);
      const int n = start.dim();
      // The result is certified exactly (VoronoiOptions' default limit), as
      // the catalog's computed entries are.
      constexpr int kMaxCertifiedDim = 8;
      if (n > kMaxCertifiedDim) {
        throw InvalidArgumentError(
            "optimize-lattice: '" + a->start + "' has dimension " + std::to_string(n) +
            "; the result is certified exactly (Voronoi cell or Delaunay certificate), "
            "which is done for dimensions up to " +
            std::to_string(kMaxCertifiedDim));
      }
      CoveringOptimizationOptions o;
      o.starts = a->starts;
      o.seed = a->seed;
      o.perturbation = a->perturbation;
      o.max_outer_iterations = a->max_outer;
      o.barrier_final = a->barrier_final;
      o.max_kkt_polish_constraints = a->max_kkt;
      RefuseIfTooLong(MinimizeCoveringDensitySeconds(start, o), o.max_seconds,
                      "optimize-lattice: '" + a->start + "' (dimension " + std::to_string(n) +
                          ") with --starts " + std::to_string(a->starts) + " and --max-outer " +
                          std::to_string(a->max_outer),
                      "use fewer --starts");
      const CoveringOptimizationSummary s = MinimizeCoveringDensity(start, o);
      if (!std::isfinite(s.thickness)) {
        throw InvalidArgumentError(
            "optimize-lattice: no start of '" + a->start +
            "' gave a positive definite Gram matrix with a Delaunay triangulation "
            "(a degenerate start needs --perturbation > 0)");
      }
      // Integer Gram matrix (exact arithmetic for the certificate), as the
      // catalog stores SC6.
      RationalMatrix gi(n, n);
      for (int i = 0; i < n; ++i) {
        for (int j = i; j < n; ++j) {
          const double v = std::round(a->scale * s.gram(i, j));
          if (!(std::abs(v) < 9e15)) {
            throw InvalidArgumentError("optimize-lattice: --scale " + std::to_string(a->scale) +
                                       " makes a Gram entry too large for exact integers");
          }
          gi(i, j) = static_cast<std::int64_t>(v);
          gi(j, i) = gi(i, j);
        }
      }
      const std::string name = a->name.empty() ? start.name() + "-opt" : a->name;
      std::optional<Lattice> made;
      try {
        made.emplace(name, gi);  // checks positive definiteness exactly
      } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError("optimize-lattice: rounding at --scale " +
                                   std::to_string(a->scale) + ": " + e.what() +
                                   "; use a larger --scale");
      }
      Lattice& result = *made;
      std::ostringstream construction;
      construction << "spherecover optimize-lattice " << a->start << " --starts " << a->starts
                   << " --seed " << a->seed << " --perturbation " << a->perturbation
                   << " --max-outer " << a->max_outer << " --barrier-final " << a->barrier_final;
      if (a->max_kkt != 1000) construction << " --max-kkt " << a->max_kkt;
      construction << " --scale " << a->scale
                   << ": the local optimum's Gram matrix at covering radius 1, "
                   << "scaled and rounded to integers";
      result.set_construction(construction.str());
      const ShortestVector sv = FindShortestVector(result);
      result.set_min_norm(sv.norm, sv.exact_norm);
      const ExactRadiusResult exact = ComputeCoveringRadiusExactly(result, ParseExact(a->exact));
      if (!exact.certified) {
        throw InvalidArgumentError(
            "optimize-lattice: the Delaunay certificate of the result failed (" +
            exact.delaunay->failure + "); use --exact voronoi or auto");
      }
      const std::optional<VoronoiCellSummary>& cell = exact.cell;
      const std::optional<DelaunayCertificate> cert =
          cell ? std::optional<DelaunayCertificate>() : exact.delaunay;
      const CoveringRadius& rho = exact.radius;
      result.set_covering_radius(rho);
      const double thickness = *result.thickness();
      const Lattice& best = best_covering(n);
      const double best_thickness =
          best.thickness().value_or(std::numeric_limits<double>::infinity());
      const CoveringRecord rec = BestKnownCoveringRecord(n);
      if (!a->out.empty()) {
        WriteFileSafely(a->out,
                        a->format == "json" ? LatticeToJson(result) : LatticeToNebeSloane(result),
                        a->force);
        if (a->out == kStandardStream) return 0;  // the lattice file is the whole output
      }
      if (a->json) {
        json gram = json::array();
        for (int i = 0; i < n; ++i) {
          json row = json::array();
          for (int j = 0; j < n; ++j) row.push_back(gi(i, j).ToString());
          gram.push_back(row);
        }
        json j = {{"start", a->start},
                  {"start_thickness", start.thickness() ? json(*start.thickness()) : json(nullptr)},
                  {"name", name},
                  {"dim", n},
                  {"optimizer_thickness", s.thickness},
                  {"termination", ToString(s.termination)},
                  {"outer_iterations", s.outer_iterations},
                  {"best_start", s.best_start},
                  {"start_results", s.start_results},
                  {"starts", a->starts},
                  {"seed", a->seed},
                  {"perturbation", a->perturbation},
                  {"scale", a->scale},
                  {"gram", gram},
                  {"thickness", thickness},
                  {"covering_radius_squared", rho.squared},
                  {"certificate", cert ? "delaunay" : "voronoi"},
                  {"covering_radius_squared_exact",
                   cert ? cert->covering_radius_squared_text
                        : (cell->covering_radius_squared_exact
                               ? cell->covering_radius_squared_exact->ToString()
                               : std::string())},
                  {"voronoi_vertices", cell ? cell->num_vertices : 0},
                  {"relevant_vectors", cell ? cell->num_relevant_vectors : 0},
                  {"delaunay_simplices", cert ? cert->num_simplex_classes : 0},
                  {"catalog_best", best.name()},
                  {"catalog_best_thickness", best_thickness},
                  {"beats_catalog", thickness < best_thickness * (1 - 1e-9)},
                  {"record_thickness", rec.thickness ? json(*rec.thickness) : json(nullptr)},
                  {"record_lattice", rec.lattice},
                  {"seconds", s.seconds}};
        std::cout << j.dump(1) << "\n";
      } else {
        std::cout << std::setprecision(7) << s.BriefReport() << "\n"
                  << name << ": thickness " << thickness << ", exact ";
        if (cert) {
          std::cout << "from a Delaunay certificate of the integer Gram matrix (scale " << a->scale
                    << "; " << cert->num_simplex_classes
                    << " simplex classes, rho^2 = " << cert->covering_radius_squared_text << ")\n";
        } else {
          std::cout << "from the Voronoi cell of the integer Gram matrix (scale " << a->scale
                    << "; " << cell->num_vertices << " vertices, " << cell->num_relevant_vectors
                    << " relevant vector pairs)\n";
        }
        std::cout << "start " << start.name() << ": "
                  << (start.thickness() ? std::to_string(*start.thickness())
                                        : std::string("uncertified"))
                  << "; best_covering(" << n << ") = " << best.name() << ": " << best_thickness;
        if (rec.thickness) std::cout << "; record " << *rec.thickness << ", " << rec.lattice;
        std::cout << "\n";
      }
      return 0;
    });
  }
  // --- export-lattice -------------------------------------------------------
  {
    auto* sub = app.add_subcommand("export-lattice",
                                   "Print a catalog lattice in Nebe-Sloane or JSON format");
    auto name = std::make_shared<std::string>();
    auto format = std::make_shared<std::string>("nebe-sloane");
    auto lower = std::make_shared<bool>(false);
    sub->add_option("lattice", *name, "Catalog name or lattice file (- for standard input)")
        ->required();
    sub->add_option("--format", *format, "nebe-sloane or json")
        ->transform(OneOf({"nebe-sloane", "json"}));
    sub->add_flag("--lower", *lower, "Nebe-Sloane lower triangle (%GRAM n 0)");
    runners->emplace_back(sub, [name, format, lower]() {
      if (*lower && *format != "nebe-sloane") {
        throw InvalidArgumentError("--lower applies to --format nebe-sloane only, not --format " +
                                   *format);
      }
      const Lattice l = *name == kStandardStream || std::filesystem::exists(*name)
                            ? ReadLatticeFile(InputPath(*name))
                            : Catalog::Default().Get(*name);
      std::cout << (*format == "json" ? LatticeToJson(l) : LatticeToNebeSloane(l, *lower));
      return 0;
    });
  }
}

}  // namespace spherecover::app
