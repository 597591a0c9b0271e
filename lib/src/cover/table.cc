// Copyright 2026 The spherecover Authors.
// Covering tables: one row per (dimension, R/eps); the Coxeter-Few-Rogers
// bound. See spherecover/cover/table.h.
#include "spherecover/cover/table.h"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <variant>

#include "core/clock_internal.h"
#include "core/data_file_internal.h"
#include "core/format_internal.h"
#include "core/json_internal.h"
#include "cover/cell_geometry_internal.h"
#include "cover/shell_start_internal.h"
#include "cover/table_internal.h"
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxSimplexDim = 32;
// Gauss-Legendre nodes per level and Chebyshev nodes per interpolant of the
// Schlaefli recursion. With 40 and 48 the result agrees with 24 and 24, and
// with 80 and 96, to ~1e-12 relatively for every n <= 32 (tests/cover/
// table_test.cc); beyond, S_k ~ (a - a0)^(k/2) needs more nodes (4e-8 at
// n = 64), hence the limit.
constexpr int kQuadratureNodes = 40;
constexpr int kChebyshevNodes = 48;
// Cost model of a clip (table.h, CoveringTableOptions::work_budget).
constexpr double kCandidateBaseWork = 100.0;
constexpr double kClipsPerStartPerDim = 40.0;
constexpr int kMaxTableDim = 24;
// The largest refine_max_dim (CoveringTableOptions): the refinement is
// certified exactly up to the dimension of the shell-start rule.
constexpr int kMaxRefineDim = internal::kMaxShellRefineDim;
constexpr double kMaxRatio = 1e6;  // keeps (R/eps)^n finite for n <= 24

using spherecover::internal::Brief;

// --- The Schlaefli recursion -------------------------------------------------

struct GaussLegendre {
  std::vector<double> x, w;  // on [-1, 1]
};
GaussLegendre MakeGaussLegendre(int m) {
  GaussLegendre g;
  for (int i = 1; i <= m; ++i) {
    double x = std::cos(kPi * (i - 0.25) / (m + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= m; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = m * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    g.x.push_back(x);
    g.w.push_back(2.0 / ((1.0 - x * x) * dp * dp));
  }
  return g;
}

// Chebyshev interpolant of f on [a, b] from m first-kind nodes.
class Chebyshev {
 public:
  template <typename F>
  Chebyshev(const F& f, double a, double b, int m) : a_(a), b_(b), c_(m, 0.0) {
    std::vector<double> v(m);
    for (int j = 0; j < m; ++j) {
      v[j] = f(0.5 * (a + b) + 0.5 * (b - a) * std::cos(kPi * (j + 0.5) / m));
    }
    for (int k = 0; k < m; ++k) {
      double s = 0.0;
      for (int j = 0; j < m; ++j) s += v[j] * std::cos(kPi * k * (j + 0.5) / m);
      c_[k] = 2.0 * s / m;
    }
    c_[0] /= 2.0;
  }
  double operator()(double x) const {
    const double t = std::clamp((2.0 * x - a_ - b_) / (b_ - a_), -1.0, 1.0);
    double b1 = 0.0, b2 = 0.0;
    for (std::size_t k = c_.size() - 1; k >= 1; --k) {
      const double b0 = 2.0 * t * b1 - b2 + c_[k];
      b2 = b1;
      b1 = b0;
    }
    return t * b1 - b2 + c_[0];
  }

 private:
  double a_, b_;
  std::vector<double> c_;
};

// |S^k|, the area of the unit k-sphere in R^(k+1).
double SphereArea(int k) {
  return 2.0 * std::exp(0.5 * (k + 1) * std::log(kPi) - std::lgamma(0.5 * (k + 1)));
}

// The dihedral angle b of the codimension-2 faces of a regular spherical
// simplex of dihedral angle a: sec b = sec a - 2.
double FaceAngle(double a) {
  const double c = std::cos(a);
  return std::acos(std::clamp(c / (1.0 - 2.0 * c), -1.0, 1.0));
}

// omega_n with the given quadrature and interpolation orders (table.h).
double VertexAngle(int n, int quadrature, int chebyshev) {
  if (n == 1) return 0.5;
  const int k = n - 1;  // the vertex figure is a spherical k-simplex
  const GaussLegendre gl = MakeGaussLegendre(quadrature);
  // hi[j]: the largest angle at which level j is needed.
  std::vector<double> hi(k + 1, 0.0);
  hi[k] = std::acos(1.0 / n);
  for (int j = k; j - 2 >= 1; j -= 2) hi[j - 2] = FaceAngle(hi[j]);
  int j = (k % 2 == 0) ? 2 : 1;
  // The level below, as a function of the angle.
  std::function<double(double)> lower =
      (j == 2) ? std::function<double(double)>([](double a) { return 3.0 * a - kPi; })
               : std::function<double(double)>([](double a) { return a; });
  if (j == k) return lower(hi[k]) / SphereArea(k);
  std::vector<Chebyshev> levels;
  levels.reserve(k);
  while (true) {
    j += 2;
    const double d = std::acos(1.0 / j);  // S_j(d) = 0
    const double factor = 0.5 * j * (j + 1) / (j - 1.0);
    // S_j(a) = factor * int_d^a S_{j-2}(b(u)) du, u = d + (a - d) t^2.
    auto level = [&](double a) {
      if (!(a > d)) return 0.0;
      double s = 0.0;
      for (int q = 0; q < quadrature; ++q) {
        const double t = 0.5 * (gl.x[q] + 1.0);
        const double u = d + (a - d) * t * t;
        s += 0.5 * gl.w[q] * lower(FaceAngle(u)) * 2.0 * (a - d) * t;
      }
      return factor * s;
    };
    if (j == k) return level(hi[k]) / SphereArea(k);
    // Interpolate in sqrt(a - d): S_j behaves like (a - d)^(j/2) there.
    levels.emplace_back([&](double s) { return level(d + s * s); }, 0.0, std::sqrt(hi[j] - d),
                        chebyshev);
    const Chebyshev* c = &levels.back();
    lower = [c, d](double a) { return (*c)(std::sqrt(std::max(0.0, a - d))); };
  }
}

const std::array<double, kMaxSimplexDim + 1>& VertexAngles() {
  static const std::array<double, kMaxSimplexDim + 1> table = [] {
    std::array<double, kMaxSimplexDim + 1> t{};
    for (int n = 1; n <= kMaxSimplexDim; ++n) {
      t[n] = VertexAngle(n, kQuadratureNodes, kChebyshevNodes);
    }
    return t;
  }();
  return table;
}

void CheckSimplexDim(int n) {
  if (n < 1 || n > kMaxSimplexDim) {
    throw InvalidArgumentError("simplex bound: n = " + std::to_string(n) + " must be in 1.." +
                               std::to_string(kMaxSimplexDim));
  }
}

// (n + 1) omega_n V_n r^n / vol(regular simplex of unit edge), in logs.
double SimplexBound(int n, double r) {
  CheckSimplexDim(n);
  const double log_simplex =
      0.5 * std::log(n + 1.0) - std::lgamma(n + 1.0) - 0.5 * n * std::log(2.0);
  return std::exp(std::log(n + 1.0) + std::log(VertexAngles()[n]) + std::log(UnitBallVolume(n)) +
                  n * std::log(r) - log_simplex);
}

// --- Rows ----------------------------------------------------------------------

// The cell the clip tests against: its facet pairs (the work model's unit).
struct CellInfo {
  int pairs = 0;
};
CellInfo ClipCell(const Lattice& lattice) {
  // The same cell the counts use (CachedCellGeometry), so it is built once.
  return CellInfo{static_cast<int>(internal::CachedCellGeometry(lattice)->normals.rows() / 2)};
}

// ceil(ratio^n) in exact rational arithmetic (the double ratio is a dyadic
// rational), so that rounding in pow can neither lift an exact integer nor
// drop below one; saturates at the largest int64.
std::int64_t VolumeLowerBound(double ratio, int n) {
  const mpq_class q(ratio);
  mpq_class p = 1;
  for (int i = 0; i < n; ++i) p *= q;
  mpz_class c;
  mpz_cdiv_q(c.get_mpz_t(), p.get_num_mpz_t(), p.get_den_mpz_t());
  if (!c.fits_slong_p()) return std::numeric_limits<std::int64_t>::max();
  return std::max<std::int64_t>(1, c.get_si());
}

TableCount FromLatticeCount(const LatticeCoverCount& c, double seconds) {
  TableCount t;
  t.kind = c.exact ? TableCount::Kind::kExact : TableCount::Kind::kEstimate;
  t.value = c.count;
  t.method = c.method;
  t.seconds = seconds;
  return t;
}

TableCount NotComputed(const std::string& why) {
  TableCount t;
  t.kind = TableCount::Kind::kNotComputed;
  t.method = why;
  return t;
}

}  // namespace

namespace internal {

// The row's lower_bound (table.h): the volume bound, and n + 1 once R > eps
// (at most n centres lie in an affine hyperplane H, and of the two points of
// the ball on H's normal through the ball's centre one is at least R from H,
// so from every centre: docs/theory.md, section 3).
std::int64_t CoveringLowerBound(double ratio, int n) {
  const std::int64_t volume = VolumeLowerBound(ratio, n);
  return ratio > 1.0 ? std::max<std::int64_t>(volume, n + 1) : volume;
}

}  // namespace internal

double RegularSimplexVertexAngle(int n) {
  CheckSimplexDim(n);
  return VertexAngles()[n];
}

double RogersPackingBound(int n) { return SimplexBound(n, 0.5); }

double CoxeterFewRogersThickness(int n) {
  CheckSimplexDim(n);
  return SimplexBound(n, std::sqrt(n / (2.0 * (n + 1))));
}

namespace internal {
double RegularSimplexVertexAngleAtOrder(int n, int quadrature, int chebyshev) {
  CheckSimplexDim(n);
  return VertexAngle(n, quadrature, chebyshev);
}
}  // namespace internal

bool CoveringTableOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!(work_budget > 0) || !std::isfinite(work_budget)) {
    os << "work_budget = " << work_budget << " must be finite and > 0";
  } else if (max_points < 1) {
    os << "max_points = " << max_points << " must be >= 1";
  } else if (optimization_starts < 0) {
    os << "optimization_starts = " << optimization_starts << " must be >= 0";
  } else if (refine_max_dim < 0 || refine_max_dim > kMaxRefineDim) {
    os << "refine_max_dim = " << refine_max_dim << " must be in 0.." << kMaxRefineDim
       << " (refined covers are certified exactly up to 4 dimensions: CGAL in 2-D and 3-D, the "
          "exact n-D"
          " check of their few centres in 4-D)";
  } else if (refine_max_count < 1) {
    os << "refine_max_count = " << refine_max_count << " must be >= 1";
  } else if (refine_starts < 1) {
    os << "refine_starts = " << refine_starts << " must be >= 1";
  } else if (refine_hops < 0) {
    os << "refine_hops = " << refine_hops << " must be >= 0";
  } else if (estimate_paths < 0) {
    os << "estimate_paths = " << estimate_paths << " must be >= 0";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

const char* ToString(TableCount::Kind kind) {
  switch (kind) {
    case TableCount::Kind::kExact:
      return "exact";
    case TableCount::Kind::kEstimate:
      return "estimate";
    case TableCount::Kind::kNotComputed:
      return "not_computed";
  }
  return "?";
}

const char* ToString(CoveringTableRow::RefinedReason reason) {
  using Reason = CoveringTableRow::RefinedReason;
  switch (reason) {
    case Reason::kRefined:
      return "refined";
    case Reason::kAlreadyFewest:
      return "already_fewest";
    case Reason::kAboveMaxDim:
      return "above_refine_max_dim";
    case Reason::kAboveMaxCount:
      return "above_refine_max_count";
    case Reason::kNoExactStart:
      return "no_exact_start";
    case Reason::kOverTimeLimit:
      return "over_time_limit";
    case Reason::kNotCertified:
      return "not_certified";
    case Reason::kNotRecorded:
      return "not_recorded";
  }
  return "?";
}

std::string CoveringTableRow::BriefReport() const {
  auto count = [](const TableCount& c) {
    if (!c.computed()) return std::string("-");
    return (c.kind == TableCount::Kind::kEstimate ? "~" : "") + std::to_string(c.value);
  };
  std::ostringstream os;
  os << "n = " << dim << ", R/eps = " << ratio << " (" << lattice << "): centered "
     << count(centered) << ", optimized " << count(optimized) << ", refined " << count(refined);
  if (fewest.computed()) os << ", fewest " << count(fewest) << " (" << fewest_lattice << ")";
  if (shell.computed()) os << ", shell " << count(shell) << " (" << shell_code << ")";
  if (best.computed()) os << ", best " << count(best) << " (" << best_method << ")";
  os << "; lower bound " << lower_bound << ", CFR " << Brief(cfr_bound) << " (" << Brief(seconds)
     << " s)";
  return os.str();
}

namespace {

// The shell cover the row's refinement starts from, or nullopt when it
// starts from the optimised lattice cover: in 4-D (PlanShellRefineStart)
// when the shell cover has fewer centres than the optimised lattice cover
// (whose clips have 20-31 centres there at the ratios a shell code
// reaches). A function of the row alone, so that a row read from a file
// names its start as the run that computed it did.
std::optional<ShellCoverDesign> RefineShellStart(const CoveringTableRow& row) {
  if (row.dim > row.options.refine_max_dim) return std::nullopt;
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(row.dim);
  ball.radius = row.ratio;
  std::optional<ShellCoverDesign> start = internal::PlanShellRefineStart(ball, 1.0);
  if (!start) return std::nullopt;
  if (row.optimized.kind == TableCount::Kind::kExact && start->count() >= row.optimized.value) {
    return std::nullopt;
  }
  return start;
}

}  // namespace

namespace internal {

void DeriveCertifiedCounts(CoveringTableRow* row, bool with_shell) {
  // What the refinement started from (table.h, refined_shell_start).
  row->refined_shell_start.clear();
  if (row->refined.computed()) {
    const std::optional<ShellCoverDesign> start = RefineShellStart(*row);
    if (start) row->refined_shell_start = start->name();
  }
  // The shell cover: a closed form of (dim, ratio) and the codes.
  row->shell = TableCount();
  row->shell_code.clear();
  const std::optional<ShellCoverDesign> d =
      with_shell ? PlanShellCover(row->dim, row->ratio) : std::nullopt;
  if (!with_shell) {
    row->shell.kind = TableCount::Kind::kNotComputed;
    row->shell.method = "not computed: shell covers left out";
  } else if (d) {
    row->shell.kind = TableCount::Kind::kExact;
    row->shell.value = d->count();
    row->shell_code = d->name();
    row->shell.method =
        d->code_size == 0
            ? "shell construction (shell_cover.h): the central ball alone (R/eps <= 1)"
            : "shell construction (shell_cover.h): " + std::to_string(d->code_size) +
                  " centres on the " + d->code + " code" +
                  (d->central_ball ? " and one at the centre" : "") +
                  ", largest gap <= " + Brief(d->gap_factor) + " R; " + d->code_certificate;
  } else {
    row->shell.kind = TableCount::Kind::kNotComputed;
    row->shell.method = "no certified spherical code (shell_cover.h) reaches this ratio";
  }
  // The fewest over the certified counts: an exact one before any estimate,
  // and on a tie the first of lattice, shell, refined (as FewestCover). The
  // table computes a refined count up to 4-D (kMaxRefineDim), and only with
  // an exact certificate; above, a refined count has no part in best.
  struct Source {
    const TableCount* count;
    std::string method;
  };
  const Source sources[] = {{&row->centered, "lattice:" + row->lattice + ":centered"},
                            {&row->optimized, "lattice:" + row->lattice + ":optimized"},
                            {&row->fewest, "lattice:" + row->fewest_lattice + ":centered"},
                            {&row->shell, "shell:" + row->shell_code},
                            {row->dim <= kMaxRefineDim ? &row->refined : nullptr, "refined"}};
  row->best = TableCount();
  row->best.kind = TableCount::Kind::kNotComputed;
  row->best.method = "no count computed";
  row->best_method.clear();
  for (const Source& c : sources) {
    if (!c.count || !c.count->computed()) continue;
    const bool exact = c.count->kind == TableCount::Kind::kExact;
    const bool have_exact = row->best.kind == TableCount::Kind::kExact;
    if (!row->best.computed() || (exact && !have_exact) ||
        (exact == have_exact && c.count->value < row->best.value)) {
      row->best.kind = c.count->kind;
      row->best.value = c.count->value;
      row->best_method = c.method;
    }
  }
  if (row->best.computed()) {
    row->best.method = "the fewest of the row's certified counts (" +
                       std::string(row->best.kind == TableCount::Kind::kExact
                                       ? "smallest exact count"
                                       : "no exact count: smallest estimate") +
                       "): " + row->best_method;
  }
}

}  // namespace internal

CoveringTableRow ComputeCoveringTableRow(int dim, double ratio,
                                         const CoveringTableOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dim < 1 || dim > kMaxTableDim) {
    throw InvalidArgumentError("covering table: dim = " + std::to_string(dim) + " must be in 1.." +
                               std::to_string(kMaxTableDim));
  }
  if (!std::isfinite(ratio) || !(ratio > 0) || ratio > kMaxRatio) {
    std::ostringstream os;
    os << "covering table: ratio = " << ratio << " must be finite, > 0 and <= " << kMaxRatio;
    throw InvalidArgumentError(os.str());
  }
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError("covering table: " + why);

  const Lattice& lattice = best_covering(dim);
  CoveringTableRow row;
  row.dim = dim;
  row.ratio = ratio;
  row.lattice = lattice.name();
  row.lattice_thickness = lattice.thickness().value_or(0.0);
  row.options = options;
  row.volume_bound = std::pow(ratio, dim);
  row.lower_bound = internal::CoveringLowerBound(ratio, dim);
  row.cfr_thickness = CoxeterFewRogersThickness(dim);
  row.cfr_bound = row.cfr_thickness * row.volume_bound;

  Ball ball;
  ball.center = Eigen::VectorXd::Zero(dim);
  ball.radius = ratio;
  const double eps = 1.0;

  // The work model (table.h), per lattice: the clip's unit cost depends on
  // the cell's facets, the candidates on the thickness.
  struct Work {
    double unit = 0.0;            // work of one candidate
    double candidates = 0.0;      // Theta (R/eps + 1)^n
    std::int64_t max_points = 1;  // the allowance of one clip
  };
  auto work_of = [&](const Lattice& l) {
    Work w;
    w.unit = ClipCell(l).pairs + kCandidateBaseWork;
    w.candidates = l.thickness().value_or(0.0) * std::pow(ratio + 1.0, dim);
    const double allowed =
        std::min(static_cast<double>(options.max_points), std::floor(options.work_budget / w.unit));
    w.max_points = std::max<std::int64_t>(1, static_cast<std::int64_t>(allowed));
    return w;
  };
  // Centred (paper Fig. 2). When the estimated candidates already exceed
  // the allowance, the clip is not even started: CountLatticeCover returns
  // its volume estimate at once when the candidates exceed 4 max_points,
  // and `candidates` is the very estimate it tests (Theta (R/eps + 1)^n).
  auto centered_count = [&](const Lattice& l) {
    const auto t = std::chrono::steady_clock::now();
    const Work w = work_of(l);
    const bool enumerate = w.candidates <= static_cast<double>(w.max_points);
    LatticeCoverOptions lo;
    lo.placement = LatticeCoverOptions::Placement::kCentered;
    lo.max_points = enumerate
                        ? w.max_points
                        : std::max<std::int64_t>(1, static_cast<std::int64_t>(w.candidates / 8.0));
    lo.seed = options.seed;
    lo.estimate_paths = options.estimate_paths;
    lo.max_seconds = std::numeric_limits<double>::infinity();  // the table's budget decides
                                                               // (CoveringTableOptions)
    const LatticeCoverCount c = CountLatticeCover(ball, eps, l, lo);
    TableCount count = FromLatticeCount(c, internal::SecondsSince(t));
    if (!c.exact) {
      // CountLatticeCover's own line up to its budget note, then the table's.
      std::ostringstream os;
      os << c.method.substr(0, c.method.find(" (candidates beyond")) << "; "
         << (enumerate ? "the clip ran out of"
                       : "not enumerated: about " + Brief(w.candidates) + " candidates exceed")
         << " the allowance of " << w.max_points
         << " candidates (work_budget = " << Brief(options.work_budget) << " / " << w.unit
         << " work each, max_points = " << options.max_points << ")";
      count.method = os.str();
    }
    return count;
  };
  const Work work = work_of(lattice);
  const double unit = work.unit;
  const double candidates = work.candidates;
  const std::int64_t max_points = work.max_points;
  row.centered = centered_count(lattice);

  // The fewest over the certified lattices of the dimension (table.h).
  if (!options.rank_lattices) {
    row.fewest = NotComputed("not computed: rank_lattices = false");
  } else {
    const auto t = std::chrono::steady_clock::now();
    struct Candidate {
      const Lattice* lattice;
      TableCount count;
    };
    std::vector<Candidate> all;
    for (const Lattice* l : CertifiedLattices(Catalog::Default(), dim)) {
      all.push_back({l, l == &lattice ? row.centered : centered_count(*l)});
    }
    // The order of table.h: exact before estimate, then the count, then
    // best_covering(n), the thickness and the name.
    std::stable_sort(all.begin(), all.end(), [&lattice](const Candidate& a, const Candidate& b) {
      const bool ea = a.count.kind == TableCount::Kind::kExact;
      const bool eb = b.count.kind == TableCount::Kind::kExact;
      if (ea != eb) return ea;
      if (a.count.value != b.count.value) return a.count.value < b.count.value;
      return PreferOnTie(*a.lattice, *b.lattice, lattice);
    });
    // `lattice` itself is always a candidate, so `all` is not empty.
    row.fewest_lattice = all.front().lattice->name();
    row.fewest = all.front().count;
    std::ostringstream os;
    os << "the centred cover of " << row.fewest_lattice << ", the fewest centres of the "
       << all.size() << " certified catalog lattices of dimension " << dim << " ("
       << (row.fewest.kind == TableCount::Kind::kExact ? "smallest exact count"
                                                       : "no exact count: smallest estimate")
       << "):";
    for (std::size_t i = 0; i < all.size(); ++i) {
      os << (i ? "," : "") << " " << all[i].lattice->name() << " "
         << (all[i].count.kind == TableCount::Kind::kExact ? "" : "~") << all[i].count.value;
    }
    os << "; " << row.fewest.method;
    row.fewest.method = os.str();
    row.fewest.seconds = internal::SecondsSince(t);
  }

  // Optimised offset.
  if (row.centered.kind != TableCount::Kind::kExact) {
    row.optimized = NotComputed("not computed: the centred clip alone exceeds the budget");
  } else {
    const double per_start = kClipsPerStartPerDim * dim * candidates * unit;
    const double affordable = std::floor(options.work_budget / per_start) - 2.0;
    // Short of two whole searches, the budget's clips still compare offsets
    // (LatticeCoverOptions::max_clips): the centred and deep-hole ones, then
    // random ones, then pattern searches from the best while clips remain.
    const double clips = std::floor(options.work_budget / (candidates * unit));
    if (affordable < 0 && clips < 3) {
      std::ostringstream os;
      os << "not computed: one clip of about " << Brief(candidates) << " candidates needs about "
         << Brief(candidates * unit)
         << " work, and the budget (work_budget = " << Brief(options.work_budget)
         << ") allows fewer than 3: the centred and deep-hole "
         << "offsets and the final count";
      row.optimized = NotComputed(os.str());
    } else {
      const auto t = std::chrono::steady_clock::now();
      LatticeCoverOptions lo;
      lo.placement = LatticeCoverOptions::Placement::kOptimized;
      lo.max_points = max_points;
      lo.seed = options.seed;
      lo.estimate_paths = options.estimate_paths;
      lo.max_seconds = std::numeric_limits<double>::infinity();
      if (affordable >= 0) {
        lo.optimization_starts =
            static_cast<int>(std::min<double>(options.optimization_starts, affordable));
      } else {
        lo.optimization_starts = options.optimization_starts;
        lo.max_clips = static_cast<std::int64_t>(clips) - 1;  // the final count is a clip too
      }
      const LatticeCoverCount c = CountLatticeCover(ball, eps, lattice, lo);
      if (!c.exact) {
        row.optimized = NotComputed(
            "not computed: a clip of the offset search exceeded "
            "max_points = " +
            std::to_string(max_points));
      } else {
        row.optimized = FromLatticeCount(c, internal::SecondsSince(t));
        if (lo.max_clips == 0) {
          row.optimized.method += "; offset search with the centred and deep-hole starts and " +
                                  std::to_string(lo.optimization_starts) + " random starts, seed " +
                                  std::to_string(options.seed);
        } else {
          row.optimized.method +=
              "; offset search capped at " + std::to_string(lo.max_clips) +
              " clips by the budget: the centred and deep-hole offsets and up to " +
              std::to_string(lo.optimization_starts) +
              " random ones first, then pattern searches from the best, seed " +
              std::to_string(options.seed) + " (two whole searches need about " +
              Brief(2 * kClipsPerStartPerDim * dim) + " clips)";
        }
      }
    }
  }

  // Refined (Ceres), where the result is certified exactly and affordable.
  // In 4-D it starts from the shell cover when that has fewer centres than
  // the optimised lattice cover (as FewestCover; the lattice clips have
  // 20-31 centres there at the ratios a shell code reaches).
  const std::optional<ShellCoverDesign> shell_start = RefineShellStart(row);
  using Reason = CoveringTableRow::RefinedReason;
  if (dim > options.refine_max_dim) {
    row.refined_reason = Reason::kAboveMaxDim;
    row.refined =
        NotComputed("not computed: n = " + std::to_string(dim) +
                    " > refine_max_dim = " + std::to_string(options.refine_max_dim) +
                    (dim > kMaxRefineDim ? " (above 4 dimensions the refinement is not run)" : ""));
  } else if (shell_start && internal::FewestPossible(shell_start->count(), dim)) {
    row.refined_reason = Reason::kAlreadyFewest;
    row.refined.kind = TableCount::Kind::kExact;
    row.refined.value = shell_start->count();
    row.refined.seconds = 0.0;
    row.refined.method = "the shell cover already has the fewest balls possible: " +
                         std::to_string(shell_start->count()) + " = n + 1 (" + shell_start->name() +
                         ")";
  } else if (shell_start && shell_start->count() > options.refine_max_count) {
    row.refined_reason = Reason::kAboveMaxCount;
    row.refined =
        NotComputed("not computed: the shell cover has " + std::to_string(shell_start->count()) +
                    " centres > refine_max_count = " + std::to_string(options.refine_max_count));
  } else if (!shell_start && row.optimized.kind != TableCount::Kind::kExact) {
    row.refined_reason = Reason::kNoExactStart;
    row.refined = NotComputed("not computed: no exact optimised count to start from");
  } else if (!shell_start && row.optimized.value <= row.lower_bound) {
    // No cover has fewer than lower_bound balls: nothing left to refine.
    row.refined_reason = Reason::kAlreadyFewest;
    row.refined = row.optimized;
    row.refined.seconds = 0.0;
    row.refined.method = "the optimised lattice cover already has the fewest balls possible: " +
                         std::to_string(row.optimized.value) + " = lower_bound (volume)";
  } else if (!shell_start && row.optimized.value > options.refine_max_count) {
    row.refined_reason = Reason::kAboveMaxCount;
    row.refined =
        NotComputed("not computed: the optimised cover has " + std::to_string(row.optimized.value) +
                    " centres > refine_max_count = " + std::to_string(options.refine_max_count));
  } else {
    const auto t = std::chrono::steady_clock::now();
    RefineOptions ro;
    ro.starts = options.refine_starts;
    ro.hops = options.refine_hops;
    ro.seed = options.seed;
    // TryFewerBalls, not FewerBalls: a row beyond the time limit is a count
    // not computed, with its estimate, not the end of the whole table or
    // study.
    const FewerBallsOutcome outcome = shell_start ? TryFewerBalls(MakeShellCover(ball, eps), ro)
                                                  : TryFewerBalls(ball, eps, lattice, ro);
    if (const auto* over = std::get_if<FewerBallsOverBudget>(&outcome)) {
      row.refined_reason = Reason::kOverTimeLimit;
      row.refined_over_budget = *over;
      std::ostringstream os;
      os << "not computed: the "
         << (over->stage == FewerBallsOverBudget::Stage::kOffsetSearch
                 ? "offset search of the lattice cover to refine (FewerBalls)"
                 : "refinement (FewerBalls) from " + std::to_string(over->centres) + " centres")
         << " would take about " << Brief(over->estimate_seconds)
         << " s (estimate) > max_seconds = " << Brief(over->max_seconds) << " s";
      row.refined = NotComputed(os.str());
    } else {
      const RefineSummary& s = std::get<RefineSummary>(outcome);
      const Certificate& cert = s.cover.certificate;
      const bool certified =
          cert.covered && cert.max_gap <= eps &&
          (cert.kind == CertificateKind::kExact || cert.kind == CertificateKind::kLattice);
      if (!certified) {
        row.refined_reason = Reason::kNotCertified;
        row.refined = NotComputed(std::string("not computed: the refined cover's certificate is ") +
                                  ToString(cert.kind) + (cert.covered ? "" : " and not covered"));
      } else {
        row.refined_reason = Reason::kRefined;
        row.refined.kind = TableCount::Kind::kExact;
        row.refined.value = s.cover.count();
        row.refined.seconds = internal::SecondsSince(t);
        // BriefReport() without its timing, so that the row is deterministic.
        std::ostringstream os;
        os << "refine (FewerBalls): " << s.cover.count() << " centres from " << s.initial_count
           << (shell_start ? " centres of the shell cover (" + shell_start->name() + ")"
                           : std::string(" optimised lattice centres"))
           << ", " << s.starts_run << " starts (seed " << options.seed << "), "
           << ToString(s.termination) << "; certificate " << ToString(cert.kind) << ", largest gap "
           << Brief(cert.max_gap) << " <= eps = 1";
        row.refined.method = os.str();
      }
    }
  }
  internal::DeriveCertifiedCounts(&row);
  row.seconds = internal::SecondsSince(t0);
  return row;
}

// --- JSON -----------------------------------------------------------------------

namespace {

using nlohmann::json;

json OptionsJson(const CoveringTableOptions& o) {
  return json{{"work_budget", o.work_budget},
              {"max_points", o.max_points},
              {"optimization_starts", o.optimization_starts},
              {"seed", o.seed},
              {"refine_max_dim", o.refine_max_dim},
              {"refine_max_count", o.refine_max_count},
              {"refine_starts", o.refine_starts},
              {"refine_hops", o.refine_hops},
              {"rank_lattices", o.rank_lattices},
              {"estimate_paths", o.estimate_paths}};
}

json RowJson(const CoveringTableRow& r) {
  json j;
  j["dim"] = r.dim;
  j["ratio"] = r.ratio;
  j["lattice"] = r.lattice;
  j["lattice_thickness"] = r.lattice_thickness;
  internal::PutTableCount(&j, "n_centered", r.centered);
  internal::PutTableCount(&j, "n_optimized", r.optimized);
  internal::PutTableCount(&j, "n_refined", r.refined);
  j["fewest_lattice"] = r.fewest_lattice;
  internal::PutTableCount(&j, "n_fewest", r.fewest);
  j["shell_code"] = r.shell_code;
  internal::PutTableCount(&j, "n_shell", r.shell);
  j["refined_shell_start"] = r.refined_shell_start;
  j["best_method"] = r.best_method;
  internal::PutTableCount(&j, "n_best", r.best);
  j["lower_bound"] = r.lower_bound;
  j["volume_bound"] = r.volume_bound;
  j["cfr_thickness"] = r.cfr_thickness;
  j["cfr_bound"] = r.cfr_bound;
  j["options"] = OptionsJson(r.options);
  j["seconds"] = r.seconds;
  return j;
}

using internal::Field;
using internal::Integer;
using internal::Number;
using internal::String;

// An int field: out of int's range is an error, not a silent wrap-around
// (4294967297 must not become 1).
int IntField(const json& v, const std::string& field, const std::string& file) {
  const std::int64_t x = Integer(v, field, file);
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
    throw DataFileError(file, field, "integer out of range: " + internal::Shown(v));
  }
  return static_cast<int>(x);
}

CoveringTableOptions OptionsFromJson(const json& j, const std::string& field,
                                     const std::string& file) {
  CoveringTableOptions o;
  auto f = [&](const char* name) -> const json& {
    return Field(j, name, field + "." + name, file);
  };
  o.work_budget = Number(f("work_budget"), field + ".work_budget", file);
  o.max_points = Integer(f("max_points"), field + ".max_points", file);
  o.optimization_starts = IntField(f("optimization_starts"), field + ".optimization_starts", file);
  if (!f("seed").is_number_unsigned()) {
    throw DataFileError(file, field + ".seed",
                        "expected a non-negative integer, got " + internal::Shown(f("seed")));
  }
  o.seed = f("seed").get<std::uint64_t>();
  o.refine_max_dim = IntField(f("refine_max_dim"), field + ".refine_max_dim", file);
  o.refine_max_count = IntField(f("refine_max_count"), field + ".refine_max_count", file);
  o.refine_starts = IntField(f("refine_starts"), field + ".refine_starts", file);
  // Absent from files written before the hops existed: they ran none.
  o.refine_hops =
      j.contains("refine_hops") ? IntField(f("refine_hops"), field + ".refine_hops", file) : 0;
  // Absent from files written before the lattice ranking existed.
  if (j.contains("rank_lattices")) {
    if (!j["rank_lattices"].is_boolean()) {
      throw DataFileError(file, field + ".rank_lattices",
                          "expected true or false, got " + internal::Shown(j["rank_lattices"]));
    }
    o.rank_lattices = j["rank_lattices"].get<bool>();
  } else {
    o.rank_lattices = false;
  }
  // Absent from files written before the sampled estimate existed: their
  // estimates are the volume formula's.
  o.estimate_paths = j.contains("estimate_paths")
                         ? Integer(f("estimate_paths"), field + ".estimate_paths", file)
                         : 0;
  std::string why;
  if (!o.IsValid(&why)) throw DataFileError(file, field, why);
  return o;
}

TableCount CountFromJson(const json& j, const std::string& name, const std::string& prefix,
                         const std::string& file) {
  TableCount c;
  const json& v = Field(j, name, prefix + name, file);
  const json& e = Field(j, name + "_exact", prefix + name + "_exact", file);
  c.method = String(Field(j, name + "_method", prefix + name + "_method", file),
                    prefix + name + "_method", file);
  c.seconds = Number(Field(j, name + "_seconds", prefix + name + "_seconds", file),
                     prefix + name + "_seconds", file);
  if (v.is_null()) {
    if (!e.is_null()) {
      throw DataFileError(file, prefix + name + "_exact", "must be null when " + name + " is null");
    }
    c.kind = TableCount::Kind::kNotComputed;
    return c;
  }
  c.value = Integer(v, prefix + name, file);
  if (c.value < 1) {
    throw DataFileError(file, prefix + name, "must be >= 1, got " + internal::Shown(v));
  }
  if (!e.is_boolean()) {
    throw DataFileError(file, prefix + name + "_exact",
                        "expected true or false, got " + internal::Shown(e));
  }
  c.kind = e.get<bool>() ? TableCount::Kind::kExact : TableCount::Kind::kEstimate;
  return c;
}

CoveringTableRow RowFromJson(const json& j, const std::string& prefix, const std::string& file) {
  if (!j.is_object())
    throw DataFileError(file, prefix, "expected an object, got " + internal::Shown(j));
  auto f = [&](const char* name) -> const json& { return Field(j, name, prefix + name, file); };
  CoveringTableRow r;
  const std::int64_t dim = Integer(f("dim"), prefix + "dim", file);
  if (dim < 1 || dim > kMaxTableDim) {
    throw DataFileError(file, prefix + "dim", "must be in 1..24, got " + internal::Shown(f("dim")));
  }
  r.dim = static_cast<int>(dim);
  r.ratio = Number(f("ratio"), prefix + "ratio", file);
  if (!(r.ratio > 0) || r.ratio > kMaxRatio) {
    throw DataFileError(file, prefix + "ratio",
                        "must be > 0 and <= 1e6, got " + internal::Shown(f("ratio")));
  }
  r.lattice = String(f("lattice"), prefix + "lattice", file);
  r.lattice_thickness = Number(f("lattice_thickness"), prefix + "lattice_thickness", file);
  r.centered = CountFromJson(j, "n_centered", prefix, file);
  r.optimized = CountFromJson(j, "n_optimized", prefix, file);
  r.refined = CountFromJson(j, "n_refined", prefix, file);
  r.options = OptionsFromJson(f("options"), prefix + "options", file);
  // A row written before the lattice ranking existed has no n_fewest.
  if (j.contains("n_fewest") || r.options.rank_lattices) {
    r.fewest = CountFromJson(j, "n_fewest", prefix, file);
    r.fewest_lattice = String(f("fewest_lattice"), prefix + "fewest_lattice", file);
    if (r.fewest.computed() == r.fewest_lattice.empty()) {
      throw DataFileError(file, prefix + "fewest_lattice",
                          r.fewest.computed() ? "must name a lattice when n_fewest is set"
                                              : "must be \"\" when n_fewest is null");
    }
  } else {
    r.fewest = NotComputed("not computed: the row was written before the lattice ranking");
  }
  r.lower_bound = Integer(f("lower_bound"), prefix + "lower_bound", file);
  // The bound is recomputed (exactly, table.h) and every exact count must
  // respect it: a count below it is no cover, whatever the file says.
  // A file written when the bound was the volume bound alone carries that
  // value; it is accepted and the row gets the bound of today's rule.
  if (const std::int64_t bound = internal::CoveringLowerBound(r.ratio, r.dim);
      r.lower_bound != bound && r.lower_bound != VolumeLowerBound(r.ratio, r.dim)) {
    throw DataFileError(file, prefix + "lower_bound",
                        "is " + std::to_string(r.lower_bound) +
                            ", but max(ceil((R/eps)^n), n + 1 when R/eps > 1) for R/eps = " +
                            internal::RoundTrip(r.ratio) + ", n = " + std::to_string(r.dim) +
                            " is " + std::to_string(bound));
  } else {
    r.lower_bound = bound;
  }
  for (const auto& [name, count] :
       {std::pair<const char*, const TableCount*>{"n_centered", &r.centered},
        {"n_optimized", &r.optimized},
        {"n_refined", &r.refined},
        {"n_fewest", &r.fewest}}) {
    if (count->kind == TableCount::Kind::kExact && count->value < r.lower_bound) {
      throw DataFileError(file, prefix + name,
                          "is " + std::to_string(count->value) + ", below the row's lower bound " +
                              std::to_string(r.lower_bound) + ": no cover has fewer balls");
    }
  }
  r.volume_bound = Number(f("volume_bound"), prefix + "volume_bound", file);
  r.cfr_thickness = Number(f("cfr_thickness"), prefix + "cfr_thickness", file);
  r.cfr_bound = Number(f("cfr_bound"), prefix + "cfr_bound", file);
  r.seconds = Number(f("seconds"), prefix + "seconds", file);
  // n_shell and n_best are derived from the fields above, so they are
  // recomputed rather than read (a file written before them gains them).
  internal::DeriveCertifiedCounts(&r);
  return r;
}

}  // namespace

std::string CoveringTableOptionsJson(const CoveringTableOptions& options) {
  return OptionsJson(options).dump();
}

namespace internal {

nlohmann::json TableOptionsToJson(const CoveringTableOptions& options) {
  return OptionsJson(options);
}

void PutTableCount(nlohmann::json* j, const std::string& name, const TableCount& c) {
  if (c.computed()) {
    (*j)[name] = c.value;
    (*j)[name + "_exact"] = c.kind == TableCount::Kind::kExact;
  } else {
    (*j)[name] = nullptr;
    (*j)[name + "_exact"] = nullptr;
  }
  (*j)[name + "_method"] = c.method;
  (*j)[name + "_seconds"] = c.seconds;
}

}  // namespace internal

std::string CoveringTableRowJson(const CoveringTableRow& row) {
  return RowJson(row).dump(2) + "\n";
}

std::string CoveringTableRowsJson(const std::vector<CoveringTableRow>& rows) {
  json a = json::array();
  for (const CoveringTableRow& r : rows) a.push_back(RowJson(r));
  return a.dump(2) + "\n";
}

std::string CoveringTableToJson(const std::vector<CoveringTableRow>& rows,
                                const TableProvenance& provenance) {
  std::vector<CoveringTableRow> sorted = rows;
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return std::make_pair(a.dim, a.ratio) < std::make_pair(b.dim, b.ratio);
  });
  json j;
  j["format"] = kTableFormat;
  j["provenance"] =
      json{{"command", provenance.command},
           {"version", provenance.version.empty() ? std::string(Version()) : provenance.version}};
  json a = json::array();
  for (const CoveringTableRow& r : sorted) a.push_back(RowJson(r));
  j["rows"] = a;
  return j.dump(2) + "\n";
}

std::vector<CoveringTableRow> CoveringTableFromJson(const std::string& text,
                                                    const std::string& file,
                                                    TableProvenance* provenance) {
  const json j = internal::ParseJson(text, file);
  if (!j.is_object()) throw DataFileError(file, "", "expected a JSON object");
  const std::string format = String(Field(j, "format", "format", file), "format", file);
  if (format != kTableFormat) {
    throw DataFileError(file, "format", "'" + format + "' is not " + kTableFormat);
  }
  if (provenance) {
    *provenance = TableProvenance{};
    if (j.contains("provenance") && j["provenance"].is_object()) {
      const json& p = j["provenance"];
      if (p.contains("command"))
        provenance->command = String(p["command"], "provenance.command", file);
      if (p.contains("version"))
        provenance->version = String(p["version"], "provenance.version", file);
    }
  }
  const json& rows = Field(j, "rows", "rows", file);
  if (!rows.is_array())
    throw DataFileError(file, "rows", "expected an array, got " + internal::Shown(rows));
  std::vector<CoveringTableRow> out;
  std::set<std::pair<int, double>> seen;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string prefix = "rows[" + std::to_string(i) + "].";
    out.push_back(RowFromJson(rows[i], prefix, file));
    if (!seen.insert({out.back().dim, out.back().ratio}).second) {
      throw DataFileError(file, prefix + "ratio",
                          "a second row for dim " + std::to_string(out.back().dim) + " and ratio " +
                              internal::Shown(rows[i]["ratio"]));
    }
  }
  return out;
}

std::vector<CoveringTableRow> ReadCoveringTableFile(const std::string& path,
                                                    TableProvenance* provenance) {
  return CoveringTableFromJson(internal::ReadDataFile(path, internal::kMaxTableFileBytes), path,
                               provenance);
}

bool SameTableOptions(const CoveringTableOptions& a, const CoveringTableOptions& b,
                      std::string* why, int dim) {
  std::ostringstream os;
  const bool refined_by_both = dim == 0 || dim <= std::min(a.refine_max_dim, b.refine_max_dim);
  if (a.work_budget != b.work_budget) {
    os << "work_budget " << a.work_budget << " != " << b.work_budget;
  } else if (a.max_points != b.max_points) {
    os << "max_points " << a.max_points << " != " << b.max_points;
  } else if (a.optimization_starts != b.optimization_starts) {
    os << "optimization_starts " << a.optimization_starts << " != " << b.optimization_starts;
  } else if (a.seed != b.seed) {
    os << "seed " << a.seed << " != " << b.seed;
  } else if (a.refine_max_dim != b.refine_max_dim &&
             (dim == 0 || (dim > std::min(a.refine_max_dim, b.refine_max_dim) &&
                           dim <= std::max(a.refine_max_dim, b.refine_max_dim)))) {
    // Only a row of a dimension that one value refines and the other not
    // differs.
    os << "refine_max_dim " << a.refine_max_dim << " != " << b.refine_max_dim;
  } else if (a.refine_max_count != b.refine_max_count && refined_by_both) {
    // The refinement's own settings matter only where both refine.
    os << "refine_max_count " << a.refine_max_count << " != " << b.refine_max_count;
  } else if (a.refine_starts != b.refine_starts && refined_by_both) {
    os << "refine_starts " << a.refine_starts << " != " << b.refine_starts;
  } else if (a.refine_hops != b.refine_hops && refined_by_both &&
             (dim == 0 || dim == 2 || dim == 3)) {
    os << "refine_hops " << a.refine_hops << " != " << b.refine_hops;
  } else if (a.rank_lattices != b.rank_lattices) {
    os << "rank_lattices " << std::boolalpha << a.rank_lattices << " != " << b.rank_lattices;
  } else if (a.estimate_paths != b.estimate_paths) {
    os << "estimate_paths " << a.estimate_paths << " != " << b.estimate_paths;
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

}  // namespace spherecover
