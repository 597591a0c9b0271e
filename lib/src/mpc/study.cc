// Copyright 2026 The spherecover Authors.
// The dimension / overhead study. See spherecover/mpc/study.h.
#include "spherecover/mpc/study.h"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/clock_internal.h"
#include "core/format_internal.h"
#include "cover/table_internal.h"
#include "mpc/check_internal.h"
#include "mpc/study_internal.h"
#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace {

constexpr int kMaxDim = 24;
constexpr double kMaxLDelta = 10.0;
constexpr double kMaxMuRatio = 1000.0;
constexpr double kMaxRatio = 1e6;  // as the covering table
constexpr double kMaxBudget = 1e15;
// The dimensions where MinimalCoveringRadius certifies its radius exactly
// (refine.h): above, it returns a shell construction or a sampled bound.
constexpr int kMaxExactRefineDim = 3;

using spherecover::internal::Brief;

using spherecover::internal::RoundTrip;

void CheckDim(const char* function, int dim) {
  if (dim < 1 || dim > kMaxDim) {
    internal::Fail(function, "dim = " + std::to_string(dim) + " (must be in 1..24, the catalog)");
  }
}

void CheckLDelta(const char* function, double a) {
  if (!std::isfinite(a) || !(a > 0) || a > kMaxLDelta) {
    internal::Fail(function, "l_delta = " + RoundTrip(a) + " (must be finite, > 0 and <= 10)");
  }
}

void CheckOptions(const char* function, const StudyOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) internal::Fail(function, why);
}

// --- The representative system -----------------------------------------------

// ceil(n/2) double integrators; an odd n ends with a single integrator.
struct PointMasses {
  int n;
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    for (int i = 0; 2 * i < n; ++i) {
      if (2 * i + 1 < n) {
        xdot[2 * i] = x[2 * i + 1];
        xdot[2 * i + 1] = u[i];
      } else {
        xdot[2 * i] = u[i];
      }
    }
  }
};

// The saturated PD law u_i = -k1 x_{2i} - k2 x_{2i+1} (u_i = -k1 x_{2i} for
// the trailing single integrator); System::ClampInput saturates it.
struct PdLaw {
  int n;
  double k1, k2;
  template <typename T>
  void operator()(const T* x, T* u) const {
    for (int i = 0; 2 * i < n; ++i) {
      u[i] = -k1 * x[2 * i];
      if (2 * i + 1 < n) u[i] -= k2 * x[2 * i + 1];
    }
  }
};

// V(x) = w |x|^2 as the residual sqrt(w) x (exact Gauss-Newton, ocp.h).
struct ScaledIdentity {
  double s;
  int n;
  template <typename T>
  void operator()(const T* x, T* r) const {
    for (int i = 0; i < n; ++i) r[i] = s * x[i];
  }
};

int InputDim(int n) { return (n + 1) / 2; }

// The nominal start: positions 0.8 cos(1.3 i), at rest.
Eigen::VectorXd StudyStart(int n) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int i = 0; 2 * i < n; ++i) x[2 * i] = 0.8 * std::cos(1.3 * i);
  return x;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 == 1 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// --- JSON --------------------------------------------------------------------

using nlohmann::json;

// The options objects of the three kinds of result (embedded in each).
json RowOptions(const StudyOptions& o) {
  return json{{"table", spherecover::internal::TableOptionsToJson(o.table)},
              {"horizons", o.horizons},
              {"shell_covers", o.shell_covers}};
}

json BudgetOptions(const StudyOptions& o) {
  return json{{"budget_max_points", o.budget_max_points},
              {"budget_tolerance", o.budget_tolerance},
              {"seed", o.table.seed},
              {"rank_lattices", o.table.rank_lattices},
              {"estimate_paths", o.table.estimate_paths},
              {"budget_screen_paths", o.budget_screen_paths},
              {"shell_covers", o.shell_covers},
              {"refine_max_dim", o.table.refine_max_dim},
              {"refine_max_count", o.table.refine_max_count},
              {"refine_starts", o.table.refine_starts},
              {"refine_hops", o.table.refine_hops}};
}

json TimingOptions(const StudyOptions& o) {
  return json{{"timing_samples", o.timing_samples},
              {"timing_horizon", o.timing_horizon},
              {"timing_intervals", o.timing_intervals},
              {"seed", o.table.seed}};
}

}  // namespace

bool StudyOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string table_why;
  if (!table.IsValid(&table_why)) {
    os << "table." << table_why;
  } else if (horizons < 1 || horizons > 1000) {
    os << "horizons = " << horizons << " must be in 1..1000";
  } else if (budget_max_points < 1) {
    os << "budget_max_points = " << budget_max_points << " must be >= 1";
  } else if (budget_screen_paths < 0) {
    os << "budget_screen_paths = " << budget_screen_paths << " must be >= 0";
  } else if (!std::isfinite(budget_tolerance) || budget_tolerance < 1e-12 ||
             budget_tolerance > 0.1) {
    os << "budget_tolerance = " << budget_tolerance << " must be in [1e-12, 0.1]";
  } else if (timing_samples < 1) {
    os << "timing_samples = " << timing_samples << " must be >= 1";
  } else if (!std::isfinite(timing_horizon) || !(timing_horizon > 0)) {
    os << "timing_horizon = " << timing_horizon << " must be finite and > 0";
  } else if (timing_intervals < 1) {
    os << "timing_intervals = " << timing_intervals << " must be >= 1";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

double StudyRatio(double l_delta, double mu_ratio) {
  CheckLDelta("StudyRatio", l_delta);
  if (!std::isfinite(mu_ratio) || mu_ratio < 0) {
    internal::Fail("StudyRatio",
                   "mu_ratio = " + RoundTrip(mu_ratio) + " (must be finite and >= 0)");
  }
  return std::exp(l_delta) + mu_ratio * std::expm1(l_delta);
}

double SteadyBoundOverMuL(double l_delta, double ratio) {
  CheckLDelta("SteadyBoundOverMuL", l_delta);
  if (!std::isfinite(ratio) || !(ratio > 0)) {
    internal::Fail("SteadyBoundOverMuL",
                   "ratio = " + RoundTrip(ratio) + " (must be finite and > 0)");
  }
  const double ea = std::exp(l_delta);
  if (!(ratio > ea)) return std::numeric_limits<double>::infinity();
  return std::expm1(l_delta) * ratio / (ratio - ea);
}

namespace {

// expm1(x) / x, with its limit 1 at x = 0 (no cancellation near 0).
double Expm1Over(double x) { return x == 0.0 ? 1.0 : std::expm1(x) / x; }

void CheckRateRatio(const char* who, double rate_ratio) {
  if (!std::isfinite(rate_ratio))
    internal::Fail(who, "rate_ratio = " + RoundTrip(rate_ratio) + " (must be finite)");
}

}  // namespace

double StudyRatio(double l_delta, double mu_ratio, double rate_ratio) {
  CheckRateRatio("StudyRatio", rate_ratio);
  CheckLDelta("StudyRatio", l_delta);
  if (!std::isfinite(mu_ratio) || mu_ratio < 0) {
    internal::Fail("StudyRatio",
                   "mu_ratio = " + RoundTrip(mu_ratio) + " (must be finite and >= 0)");
  }
  const double x = rate_ratio * l_delta;
  return std::exp(x) + mu_ratio * l_delta * Expm1Over(x);
}

double SteadyBoundOverMuL(double l_delta, double ratio, double rate_ratio) {
  CheckRateRatio("SteadyBoundOverMuL", rate_ratio);
  CheckLDelta("SteadyBoundOverMuL", l_delta);
  if (!std::isfinite(ratio) || !(ratio > 0)) {
    internal::Fail("SteadyBoundOverMuL",
                   "ratio = " + RoundTrip(ratio) + " (must be finite and > 0)");
  }
  const double x = rate_ratio * l_delta;
  const double ex = std::exp(x);
  if (!(ratio > ex)) return std::numeric_limits<double>::infinity();
  return ratio * l_delta * Expm1Over(x) / (ratio - ex);
}

StudyPoint OneSidedStudyPoint(const StudyPoint& point, double rate_ratio) {
  if (!std::isfinite(rate_ratio) || !(rate_ratio > 0) || rate_ratio > 1) {
    internal::Fail("OneSidedStudyPoint",
                   "rate_ratio = " + RoundTrip(rate_ratio) + " (must be in (0, 1])");
  }
  StudyPoint out = point;
  out.l_delta = rate_ratio * point.l_delta;
  out.mu_ratio = point.mu_ratio / rate_ratio;
  if (!std::isfinite(out.mu_ratio) || out.mu_ratio > 1000) {
    internal::Fail("OneSidedStudyPoint", "mu_ratio / rate_ratio = " + RoundTrip(out.mu_ratio) +
                                             " (must be <= 1000, the grid's limit)");
  }
  StudyRatio(out.l_delta, out.mu_ratio);  // checks the point's a and m
  return out;
}

double EpsOverMuL(double l_delta, double ratio) {
  CheckLDelta("EpsOverMuL", l_delta);
  if (!std::isfinite(ratio) || !(ratio > 0)) {
    internal::Fail("EpsOverMuL", "ratio = " + RoundTrip(ratio) + " (must be finite and > 0)");
  }
  const double ea = std::exp(l_delta);
  if (!(ratio > ea)) return std::numeric_limits<double>::infinity();
  return std::expm1(l_delta) / (ratio - ea);
}

std::string StudyRow::BriefReport() const {
  std::ostringstream os;
  os << "n = " << point.dim << ", L delta = " << point.l_delta
     << ", mu/(L eps) = " << point.mu_ratio << ": R*/eps = " << Brief(ratio) << ", N = ";
  if (n_centers_kind == TableCount::Kind::kNotComputed) {
    os << "-";
  } else {
    os << (n_centers_kind == TableCount::Kind::kEstimate ? "~" : "") << n_centers << " ("
       << n_centers_lattice << ", " << n_centers_from << ", " << ToString(n_centers_kind) << ")";
  }
  os << ", uncovered after " << horizons << " horizons " << Brief(uncovered_bound_after_k) << " ("
     << Brief(seconds) << " s)";
  return os.str();
}

namespace internal {

// n_centers is the covering-table row's best (CoveringTableRow::best: the
// order of the counts lives in the table alone); the study applies only its
// shell toggle. Without the shell covers, best is derived again for a copy
// of the row with the shell count left out, so it is the fewest of the
// row's other counts in the table's order.
void SetCenterCount(const CoveringTableRow& table_row, bool shell_covers, StudyRow* row) {
  CoveringTableRow without_shell;
  const CoveringTableRow* t = &table_row;
  if (!shell_covers) {
    without_shell = table_row;
    spherecover::internal::DeriveCertifiedCounts(&without_shell, /*with_shell=*/false);
    t = &without_shell;
  }
  if (!t->best.computed()) return;  // n_centers stays 0, not computed
  // best_method names the count as table.h spells it; n_centers_from and
  // n_centers_lattice say it the study's way (study.h). "fewest" with the
  // row's own lattice is the centred count itself, which comes first.
  struct Source {
    std::string method;
    const char* from;
    const std::string* lattice;
  };
  // A refined count names its start: the shell code in 4-D, else the lattice.
  const std::string& refined_from =
      t->refined_shell_start.empty() ? t->lattice : t->refined_shell_start;
  const Source sources[] = {
      {"lattice:" + t->lattice + ":centered", "centered", &t->lattice},
      {"lattice:" + t->lattice + ":optimized", "optimized", &t->lattice},
      {"lattice:" + t->fewest_lattice + ":centered", "fewest", &t->fewest_lattice},
      {"shell:" + t->shell_code, "shell", &t->shell_code},
      {"refined", "refined", &refined_from}};
  for (const Source& c : sources) {
    if (t->best_method != c.method) continue;
    row->n_centers = t->best.value;
    row->n_centers_kind = t->best.kind;
    row->n_centers_from = c.from;
    row->n_centers_lattice = *c.lattice;
    return;
  }
  throw std::logic_error("ComputeStudyRow: the table's best_method \"" + t->best_method +
                         "\" names none of the row's counts");
}

}  // namespace internal

StudyRow ComputeStudyRow(const StudyPoint& point, const StudyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckDim("ComputeStudyRow", point.dim);
  CheckLDelta("ComputeStudyRow", point.l_delta);
  if (!std::isfinite(point.mu_ratio) || point.mu_ratio < 0 || point.mu_ratio > kMaxMuRatio) {
    internal::Fail("ComputeStudyRow", "mu_ratio = " + RoundTrip(point.mu_ratio) +
                                          " (must be finite, >= 0 and <= 1000)");
  }
  CheckOptions("ComputeStudyRow", options);
  StudyRow row;
  row.point = point;
  row.options = options;
  row.ratio = StudyRatio(point.l_delta, point.mu_ratio);
  if (row.ratio > kMaxRatio) {
    internal::Fail("ComputeStudyRow",
                   "R/eps = " + RoundTrip(row.ratio) + " at l_delta = " + RoundTrip(point.l_delta) +
                       ", mu_ratio = " + RoundTrip(point.mu_ratio) + " exceeds 1e6");
  }
  // (8) with eps = 1, L = 1: delta = a, mu = m.
  row.steady_bound = SteadyStateBound(1.0, point.mu_ratio, 1.0, point.l_delta);
  row.horizons = options.horizons;
  row.uncovered_bound_after_k =
      UncoveredRadius(1.0, point.mu_ratio, 1.0, point.l_delta, options.horizons);

  const CoveringTableRow t = ComputeCoveringTableRow(point.dim, row.ratio, options.table);
  row.lattice = t.lattice;
  row.centered = t.centered;
  row.optimized = t.optimized;
  row.refined = t.refined;
  row.fewest = t.fewest;
  row.fewest_lattice = t.fewest_lattice;
  row.shell = t.shell;
  row.shell_code = t.shell_code;
  row.lower_bound = t.lower_bound;
  row.cfr_bound = t.cfr_bound;
  internal::SetCenterCount(t, options.shell_covers, &row);
  row.volume_bound = t.volume_bound;
  row.n_centers_saturated = row.n_centers == std::numeric_limits<std::int64_t>::max();
  row.cfr_excess = row.cfr_bound > 0 ? static_cast<double>(row.n_centers) / row.cfr_bound : 0.0;
  row.seconds = spherecover::internal::SecondsSince(t0);
  return row;
}

std::string BudgetResult::BriefReport() const {
  std::ostringstream os;
  os << "n = " << dim << ", budget " << budget << " ("
     << (from == "shell"     ? "shell " + shell_code
         : from == "refined" ? "refined"
                             : lattice)
     << "): r_B = " << Brief(max_ratio) << " (N = " << (exact ? "" : "~") << count_at_max_ratio
     << "; N(" << Brief(ratio_above) << ") = " << (exact ? "" : "~") << count_above << "), "
     << evaluations << " counts (" << Brief(seconds) << " s)";
  return os.str();
}

namespace {

// The count of the budget search: the centred clip with budget_max_points
// (the header comment says why centred).
LatticeCoverOptions BudgetCountOptions(const StudyOptions& options) {
  LatticeCoverOptions lo;
  lo.placement = LatticeCoverOptions::Placement::kCentered;
  lo.max_points = options.budget_max_points;
  lo.seed = options.table.seed;
  lo.estimate_paths = options.table.estimate_paths;
  // The study's budgets decide its work (StudyOptions), not the time limit
  // of a single call.
  lo.max_seconds = std::numeric_limits<double>::infinity();
  return lo;
}

// The bisection of LargestRatioWithinBudget for one lattice.
BudgetResult BudgetForLattice(const Lattice& lattice, int dim, std::int64_t budget,
                              const StudyOptions& options) {
  BudgetResult result;
  result.dim = dim;
  result.budget = budget;
  result.lattice = lattice.name();
  result.options = options;

  const LatticeCoverOptions lo = BudgetCountOptions(options);
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(dim);
  auto at = [&](double r, const LatticeCoverOptions& with) {
    ball.radius = r;
    ++result.evaluations;
    return CountLatticeCover(ball, 1.0, lattice, with);
  };
  auto full = [&](double r) { return at(r, lo); };
  // The screening (StudyOptions::budget_screen_paths): an estimate far from
  // the budget decides its comparison without the full precision. Whether a
  // count is enumerated does not depend on the paths, so an exact screening
  // count is the full one.
  const bool screening = options.budget_screen_paths > 0 && lo.estimate_paths > 0 &&
                         options.budget_screen_paths < lo.estimate_paths;
  LatticeCoverOptions screen = lo;
  screen.estimate_paths = options.budget_screen_paths;
  int screened = 0;
  struct Step {
    LatticeCoverCount count;
    bool screened = false;  // decided by the screening estimate
  };
  auto count = [&](double r) {
    if (screening) {
      const LatticeCoverCount c = at(r, screen);
      const double x = static_cast<double>(c.count), b = static_cast<double>(budget);
      if (c.exact) return Step{c, false};
      if ((x > 2.0 * b || x < 0.5 * b) && std::abs(x - b) > 4.0 * c.standard_error) {
        ++screened;
        return Step{c, true};
      }
    }
    return Step{full(r), false};
  };
  // N(r) = 1 for r <= 1: one ball at the centre (header).
  double lo_r = 1.0, hi_r = 2.0;
  Step lo_c{
      LatticeCoverCount{1, true, "one ball at the centre covers B(0, r) for r <= 1", 0.0, 1.0},
      false};
  Step hi_c = count(hi_r);
  while (hi_c.count.count <= budget) {
    lo_r = hi_r;
    lo_c = hi_c;
    hi_r *= 2.0;
    if (hi_r > kMaxRatio) {
      internal::Fail("LargestRatioWithinBudget",
                     "budget = " + std::to_string(budget) + " is not exceeded below R/eps = 1e6");
    }
    hi_c = count(hi_r);
  }
  while (hi_r - lo_r > options.budget_tolerance * hi_r) {
    const double mid = 0.5 * (lo_r + hi_r);
    if (!(mid > lo_r && mid < hi_r)) break;
    const Step c = count(mid);
    if (c.count.count <= budget) {
      lo_r = mid;
      lo_c = c;
    } else {
      hi_r = mid;
      hi_c = c;
    }
  }
  // The reported counts are the full estimates, even where the screening
  // decided; the bracket stays what the decisions made it.
  if (lo_c.screened) lo_c.count = full(lo_r);
  if (hi_c.screened) hi_c.count = full(hi_r);
  result.max_ratio = lo_r;
  result.count_at_max_ratio = lo_c.count.count;
  result.ratio_above = hi_r;
  result.count_above = hi_c.count.count;
  result.exact = lo_c.count.exact && hi_c.count.exact;
  std::ostringstream os;
  os << "bisection on R/eps of the centred lattice count (CountLatticeCover, max_points = "
     << options.budget_max_points << ", relative bracket " << Brief(options.budget_tolerance)
     << ")";
  if (screening) {
    os << ", " << screened << " of its steps decided by a " << options.budget_screen_paths
       << "-descent screening estimate outside [B/2, 2B] and 4 standard errors from B";
  }
  os << "; at r_B: " << lo_c.count.method << "; above: " << hi_c.count.method;
  // Possible only if a screening estimate was off by more than 4 of its
  // standard errors and a factor of 2: said, not hidden.
  if (lo_c.count.count > budget || hi_c.count.count <= budget) {
    os << " (the full estimates at the bracket's ends disagree with the screening that placed it)";
  }
  result.method = os.str();
  return result;
}

// The bracket's upper end of an r_B that a cover without a search reaches
// (the shell and the refined part): r_B (1 + budget_tolerance), with the
// fewest count known there, the lattice's centred count or a larger shell
// design. Sets ratio_above, count_above and exact; returns how.
std::string CountAbove(const Lattice& lattice, const StudyOptions& options, BudgetResult* result) {
  result->ratio_above = result->max_ratio * (1.0 + options.budget_tolerance);
  const LatticeCoverOptions lo = BudgetCountOptions(options);
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(result->dim);
  ball.radius = result->ratio_above;
  const LatticeCoverCount above = CountLatticeCover(ball, 1.0, lattice, lo);
  ++result->evaluations;
  result->count_above = above.count;
  result->exact = above.exact;
  std::string how = "the centred " + lattice.name() + " count, " + above.method;
  if (options.shell_covers) {
    if (const std::optional<ShellCoverDesign> d =
            PlanShellCover(result->dim, result->ratio_above)) {
      if (d->count() <= above.count || !above.exact) {
        result->count_above = d->count();
        result->exact = true;
        how = "shell " + d->name();
      }
    }
  }
  return how;
}

// The shell part of LargestRatioWithinBudget (study.h): the design of at
// most `budget` centres with the largest ratio 1 / gamma replaces the
// lattice part's r_B when it reaches further.
void ApplyShellCovers(const Lattice& lattice, std::int64_t budget, const StudyOptions& options,
                      BudgetResult* result) {
  result->lattice_max_ratio = result->max_ratio;
  if (!options.shell_covers) return;
  const int dim = result->dim;
  const std::vector<ShellCoverDesign> designs = ShellCoverDesigns(dim);
  const ShellCoverDesign* within = nullptr;
  for (const ShellCoverDesign& d : designs) {
    if (d.count() > budget) continue;
    if (!within || d.gap_factor < within->gap_factor ||
        (d.gap_factor == within->gap_factor && d.count() < within->count())) {
      within = &d;
    }
  }
  // The central ball alone (count 1) is always a design, and budget >= 1.
  if (!within) internal::Fail("LargestRatioWithinBudget", "no shell design of one centre");
  result->shell_code = within->name();
  result->shell_max_ratio = 1.0 / within->gap_factor;
  result->shell_count = within->count();
  std::ostringstream os;
  os << "; shell part: " << within->name() << " (" << within->count()
     << " centres) covers R/eps <= " << Brief(result->shell_max_ratio)
     << " (shell_cover.h, by construction)";
  if (!(result->shell_max_ratio > result->max_ratio)) {
    result->method += os.str() + ", not beyond the lattice r_B";
    return;
  }
  result->from = "shell";
  result->max_ratio = result->shell_max_ratio;
  result->count_at_max_ratio = within->count();
  result->method += os.str() + ", beyond the lattice r_B " + Brief(result->lattice_max_ratio) +
                    ": r_B is the shell's; above it: " + CountAbove(lattice, options, result);
}

// The refined part of LargestRatioWithinBudget (study.h): in 2-D and 3-D,
// where MinimalCoveringRadius certifies its radius exactly, the B balls of
// radius r that it finds cover the unit ball, so scaled by 1 / r they cover
// R/eps = 1 / r at eps = 1. It replaces r_B when it reaches further.
void ApplyRefinedCovers(const Lattice& lattice, std::int64_t budget, const StudyOptions& options,
                        BudgetResult* result) {
  const int dim = result->dim;
  const CoveringTableOptions& t = options.table;
  if (!BudgetRefinedPartRuns(dim, budget, options)) return;
  RefineOptions ro;
  ro.starts = t.refine_starts;
  ro.hops = t.refine_hops;
  ro.seed = t.seed;
  const int count = static_cast<int>(budget);
  std::ostringstream os;
  os << "; refined part: MinimalCoveringRadius(" << dim << ", " << count << ")";
  const double estimate = MinimalCoveringRadiusSeconds(dim, count, ro);
  if (estimate > ro.max_seconds) {
    os << " not run: about " << Brief(estimate)
       << " s (estimate) > max_seconds = " << Brief(ro.max_seconds) << " s";
    result->method += os.str();
    return;
  }
  const RefineSummary s = MinimalCoveringRadius(dim, count, ro);
  const Certificate& cert = s.cover.certificate;
  if (s.termination == RefineSummary::Termination::kConstruction) {
    // The shell part's designs, not a refined cover.
    os << ": a shell construction, radius " << Brief(s.radius);
    result->method += os.str();
    return;
  }
  if (cert.kind != CertificateKind::kExact || !cert.covered) {
    os << ": certificate " << ToString(cert.kind) << (cert.covered ? "" : ", not covered")
       << ", not used";
    result->method += os.str();
    return;
  }
  result->refined_max_ratio = 1.0 / s.radius;
  result->refined_count = s.cover.count();
  os << ": radius " << Brief(s.radius) << " (exact; " << s.starts_run << " starts, " << s.hops_run
     << " hops, seed " << t.seed << "), so " << result->refined_count
     << " balls cover R/eps <= " << Brief(result->refined_max_ratio);
  if (!(result->refined_max_ratio > result->max_ratio)) {
    result->method += os.str() + ", not beyond r_B " + Brief(result->max_ratio);
    return;
  }
  os << ", beyond r_B " << Brief(result->max_ratio) << " (" << result->from
     << "): r_B is the refined cover's";
  result->from = "refined";
  result->max_ratio = result->refined_max_ratio;
  result->count_at_max_ratio = result->refined_count;
  result->method += os.str() + "; above it: " + CountAbove(lattice, options, result);
}

}  // namespace

bool BudgetRefinedPartRuns(int dim, std::int64_t budget, const StudyOptions& options) {
  const CoveringTableOptions& t = options.table;
  return dim >= 2 && dim <= kMaxExactRefineDim && dim <= t.refine_max_dim &&
         budget <= t.refine_max_count;
}

BudgetResult LargestRatioWithinBudget(int dim, std::int64_t budget, const StudyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckDim("LargestRatioWithinBudget", dim);
  if (budget < 1 || static_cast<double>(budget) > kMaxBudget) {
    internal::Fail("LargestRatioWithinBudget",
                   "budget = " + std::to_string(budget) + " (must be in 1..1e15)");
  }
  CheckOptions("LargestRatioWithinBudget", options);
  const Lattice& best = best_covering(dim);
  if (!options.table.rank_lattices) {
    BudgetResult result = BudgetForLattice(best, dim, budget, options);
    ApplyShellCovers(best, budget, options, &result);
    ApplyRefinedCovers(best, budget, options, &result);
    result.seconds = spherecover::internal::SecondsSince(t0);
    return result;
  }
  // Every certified lattice of the dimension (as the table's n_fewest): the
  // largest r_B wins, an exact one before an estimate, ties to best.
  struct Candidate {
    const Lattice* lattice;
    BudgetResult result;
  };
  std::vector<Candidate> candidates;
  for (const Lattice* l : CertifiedLattices(Catalog::Default(), dim)) {
    candidates.push_back({l, BudgetForLattice(*l, dim, budget, options)});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&best](const Candidate& a, const Candidate& b) {
                     if (a.result.exact != b.result.exact) return a.result.exact;
                     if (a.result.max_ratio != b.result.max_ratio) {
                       return a.result.max_ratio > b.result.max_ratio;
                     }
                     return PreferOnTie(*a.lattice, *b.lattice, best);
                   });
  std::vector<BudgetResult> all;
  for (const Candidate& c : candidates) all.push_back(c.result);
  BudgetResult result = all.front();
  int evaluations = 0;
  std::ostringstream os;
  os << "the largest r_B of the " << all.size() << " certified catalog lattices of dimension "
     << dim << " (" << (result.exact ? "exact ones first" : "no exact result: largest estimate")
     << "):";
  for (std::size_t i = 0; i < all.size(); ++i) {
    os << (i ? "," : "") << " " << all[i].lattice << " " << (all[i].exact ? "" : "~")
       << Brief(all[i].max_ratio);
    evaluations += all[i].evaluations;
  }
  os << "; " << result.method;
  result.method = os.str();
  result.evaluations = evaluations;
  const Lattice* winner = candidates.front().lattice;
  ApplyShellCovers(*winner, budget, options, &result);
  ApplyRefinedCovers(*winner, budget, options, &result);
  result.seconds = spherecover::internal::SecondsSince(t0);
  return result;
}

System MakeStudySystem(int dim) {
  CheckDim("MakeStudySystem", dim);
  const int m = InputDim(dim);
  InputBounds bounds;
  bounds.lower = Eigen::VectorXd::Constant(m, -1.0);
  bounds.upper = Eigen::VectorXd::Constant(m, 1.0);
  return MakeAutoDiffSystem(std::to_string(m) + " point masses (n = " + std::to_string(dim) + ")",
                            dim, m, PointMasses{dim}, 0.01, bounds);
}

PolicyTiming TimeRepresentativePolicy(int dim, const StudyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckDim("TimeRepresentativePolicy", dim);
  CheckOptions("TimeRepresentativePolicy", options);
  const System system = MakeStudySystem(dim);
  const int m = system.input_dim();
  PolicyTiming timing;
  timing.dim = dim;
  timing.system = system.name();
  timing.lipschitz = 1.0;  // MakeStudySystem: |df/dx|_2 = 1 exactly
  timing.samples = options.timing_samples;
  timing.options = options;

  OcpOptions o;
  o.horizon = options.timing_horizon;
  o.intervals = options.timing_intervals;
  o.substeps = 1;  // RK4 is exact for f linear in x with u held
  o.state_weight = Eigen::VectorXd::Ones(dim);
  o.input_weight = Eigen::VectorXd::Constant(m, 0.1);
  o.terminal_residual = MakeDynamicAutoDiffMap(ScaledIdentity{std::sqrt(5.0), dim}, dim, dim);
  // As the examples (double_integrator.cc): defects far below any tube.
  o.defect_tolerance = 1e-8;
  o.function_tolerance = 1e-8;
  o.gradient_tolerance = 1e-8;
  o.parameter_tolerance = 1e-8;
  o.initial_penalty = 1e6;
  const OcpPolicy ocp(system, o, "OCP (3)");
  const FeedbackPolicy feedback(system, MakeDynamicAutoDiffMap(PdLaw{dim, 1.0, 1.5}, dim, m),
                                options.timing_horizon / (10.0 * options.timing_intervals),
                                "saturated PD");

  const Eigen::VectorXd x0 = StudyStart(dim);
  const NominalPlan first = ocp.Plan(x0, options.timing_horizon, nullptr);
  // The controller's solves: from cover centres around the predicted end
  // of the first control horizon (delta = T / K), warm-started from the
  // plan being applied.
  const double delta = options.timing_horizon / options.timing_intervals;
  const Eigen::VectorXd mouth = first.StateAt(delta);
  std::mt19937_64 rng(options.table.seed);
  std::normal_distribution<double> normal;
  std::vector<double> ocp_times, feedback_times;
  OcpSummary summary;
  for (int s = 0; s < options.timing_samples; ++s) {
    Eigen::VectorXd d(dim);
    for (int i = 0; i < dim; ++i) d[i] = normal(rng);
    const Eigen::VectorXd start = mouth + 0.01 * d / d.norm();
    auto t = std::chrono::steady_clock::now();
    const NominalPlan plan = ocp.Solve(start, options.timing_horizon, &first, &summary);
    ocp_times.push_back(spherecover::internal::SecondsSince(t));
    if (summary.termination == OcpSummary::Termination::kConverged) ++timing.ocp_converged;
    t = std::chrono::steady_clock::now();
    const NominalPlan fb = feedback.Plan(start, options.timing_horizon, nullptr);
    feedback_times.push_back(spherecover::internal::SecondsSince(t));
    (void)plan;
    (void)fb;
  }
  timing.ocp_seconds = Median(ocp_times);
  timing.ocp_min_seconds = *std::min_element(ocp_times.begin(), ocp_times.end());
  timing.ocp_max_seconds = *std::max_element(ocp_times.begin(), ocp_times.end());
  timing.feedback_seconds = Median(feedback_times);
  timing.ocp_variables = summary.variables;
  std::ostringstream os;
  os << "ocp: " << ToString(summary.termination) << ", " << summary.outer_iterations << " rounds / "
     << summary.iterations << " iterations, " << ToString(summary.linear_solver)
     << (summary.warm_started ? ", warm" : ", cold") << ", K = " << summary.intervals << ", "
     << summary.variables << " variables";
  timing.ocp_report = os.str();
  timing.seconds = spherecover::internal::SecondsSince(t0);
  return timing;
}

double HorizonSeconds(double n_policies, double policy_seconds, int cores) {
  if (!(n_policies >= 0) || std::isnan(n_policies)) {
    internal::Fail("HorizonSeconds", "n_policies = " + RoundTrip(n_policies) + " (must be >= 0)");
  }
  if (cores < 1)
    internal::Fail("HorizonSeconds", "cores = " + std::to_string(cores) + " (must be >= 1)");
  internal::CheckFiniteNonNegative("HorizonSeconds", "policy_seconds", policy_seconds);
  return std::ceil(n_policies / cores) * policy_seconds;
}

double TimedMinSteadyBound(double max_ratio, std::int64_t budget, double policy_seconds, int cores,
                           double lipschitz, double* l_delta_out) {
  if (!(lipschitz > 0) || !std::isfinite(lipschitz)) {
    internal::Fail("TimedMinSteadyBound",
                   "lipschitz = " + RoundTrip(lipschitz) + " (must be finite and > 0)");
  }
  if (budget < 1) {
    internal::Fail("TimedMinSteadyBound", "budget = " + std::to_string(budget) + " (must be >= 1)");
  }
  const double seconds = HorizonSeconds(static_cast<double>(budget), policy_seconds, cores);
  // A zero time would allow delta -> 0 and R* -> 0; take the smallest
  // positive a instead, which gives the same limit.
  const double a = std::max(lipschitz * seconds, std::numeric_limits<double>::min());
  if (l_delta_out) *l_delta_out = a;
  if (a > kMaxLDelta) return std::numeric_limits<double>::infinity();
  return SteadyBoundOverMuL(a, max_ratio);
}

// --- JSON ----------------------------------------------------------------------

std::string StudyRowOptionsJson(const StudyOptions& o) { return RowOptions(o).dump(); }

std::string BudgetOptionsJson(const StudyOptions& o) { return BudgetOptions(o).dump(); }

std::string TimingOptionsJson(const StudyOptions& o) { return TimingOptions(o).dump(); }

std::string StudyRowJson(const StudyRow& r) {
  json j;
  j["dim"] = r.point.dim;
  j["l_delta"] = r.point.l_delta;
  j["mu_ratio"] = r.point.mu_ratio;
  j["ratio"] = r.ratio;
  j["lattice"] = r.lattice;
  if (r.n_centers_kind == TableCount::Kind::kNotComputed) {
    j["n_centers"] = nullptr;
    j["exact"] = nullptr;
  } else {
    j["n_centers"] = r.n_centers;
    j["exact"] = r.n_centers_kind == TableCount::Kind::kExact;
  }
  j["n_centers_kind"] = ToString(r.n_centers_kind);
  j["n_centers_from"] = r.n_centers_from;
  j["n_centers_lattice"] = r.n_centers_lattice;
  spherecover::internal::PutTableCount(&j, "n_centered", r.centered);
  spherecover::internal::PutTableCount(&j, "n_optimized", r.optimized);
  spherecover::internal::PutTableCount(&j, "n_refined", r.refined);
  j["fewest_lattice"] = r.fewest_lattice;
  spherecover::internal::PutTableCount(&j, "n_fewest", r.fewest);
  j["shell_code"] = r.shell_code;
  spherecover::internal::PutTableCount(&j, "n_shell", r.shell);
  j["n_centers_saturated"] = r.n_centers_saturated;
  j["lower_bound"] = r.lower_bound;
  j["volume_bound"] = r.volume_bound;
  j["cfr_bound"] = r.cfr_bound;
  j["cfr_excess"] = r.cfr_excess;
  j["steady_bound"] = r.steady_bound;
  j["horizons"] = r.horizons;
  j["uncovered_bound_after_k"] = r.uncovered_bound_after_k;
  j["options"] = RowOptions(r.options);
  j["row_seconds"] = r.seconds;
  return j.dump();
}

std::string BudgetResultJson(const BudgetResult& b) {
  json j;
  j["dim"] = b.dim;
  j["budget"] = b.budget;
  j["from"] = b.from;
  j["lattice"] = b.lattice;
  j["lattice_max_ratio"] = b.lattice_max_ratio;
  j["shell_code"] = b.shell_code;
  j["shell_max_ratio"] = b.shell_max_ratio;
  j["shell_count"] = b.shell_count;
  j["refined_max_ratio"] = b.refined_max_ratio;
  j["refined_count"] = b.refined_count;
  j["max_ratio"] = b.max_ratio;
  j["count_at_max_ratio"] = b.count_at_max_ratio;
  j["ratio_above"] = b.ratio_above;
  j["count_above"] = b.count_above;
  j["exact"] = b.exact;
  j["method"] = b.method;
  j["evaluations"] = b.evaluations;
  j["options"] = BudgetOptions(b.options);
  j["search_seconds"] = b.seconds;
  return j.dump();
}

std::string PolicyTimingJson(const PolicyTiming& t) {
  json j;
  j["dim"] = t.dim;
  j["system"] = t.system;
  j["lipschitz"] = t.lipschitz;
  j["samples"] = t.samples;
  j["ocp_variables"] = t.ocp_variables;
  j["ocp_converged"] = t.ocp_converged;
  j["ocp_report"] = t.ocp_report;
  // Measured: the *_seconds fields vary between runs.
  j["ocp_seconds"] = t.ocp_seconds;
  j["ocp_min_seconds"] = t.ocp_min_seconds;
  j["ocp_max_seconds"] = t.ocp_max_seconds;
  j["feedback_seconds"] = t.feedback_seconds;
  j["options"] = TimingOptions(t.options);
  j["timing_seconds"] = t.seconds;
  return j.dump();
}

}  // namespace spherecover::mpc
