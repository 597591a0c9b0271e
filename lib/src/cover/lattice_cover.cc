// Copyright 2026 The spherecover Authors.
// Lattice ball covers (paper Sec. III-B): scaling, placing and clipping a
// lattice, the public entries of spherecover/cover/lattice_cover.h. The
// placement's offset (the offset search, the anchor) is in offset_search.cc,
// the clip test in clip.cc, its sampled estimate in clip_estimate.cc, the cell
// in cell_geometry.cc and its least-distance solver in
// least_distance_internal.h.
#include "spherecover/cover/lattice_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "core/format_internal.h"
#include "cover/lattice_cover_internal.h"
#include "cover/placement_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {

namespace {

using internal::CellGeometry;
using internal::ClipProblem;
using internal::ClipRule;
using internal::ClipStats;

using spherecover::internal::RoundTrip;

// Before any work: the cost model's estimate against options.max_seconds
// (lattice_cover.h), so that a request of hours is refused at once.
void RefuseIfTooLong(const Ball& ball, double eps, const Lattice& lattice,
                     const LatticeCoverOptions& options, bool builds_cover) {
  if (std::isinf(options.max_seconds)) return;
  const double seconds = LatticeCoverSeconds(ball, eps, lattice, options, builds_cover);
  if (!(seconds > options.max_seconds)) return;
  std::ostringstream os;
  os.precision(2);
  os << "lattice cover: " << (builds_cover ? "MakeLatticeCover" : "CountLatticeCover")
     << " of a ball of radius " << RoundTrip(ball.radius) << " at eps = " << RoundTrip(eps)
     << " in dimension " << ball.dim() << " with lattice '" << lattice.name() << "', placement "
     << ToString(options.placement) << ", optimization_starts = " << options.optimization_starts
     << " and max_points = " << options.max_points << " would take about " << seconds
     << " s (estimate; options.max_seconds = " << options.max_seconds
     << " s): use a larger eps, fewer optimization_starts or the centred placement";
  throw InvalidArgumentError(os.str());
}

void ValidateInputs(const Ball& ball, double eps, const Lattice& lattice,
                    const LatticeCoverOptions& options) {
  if (!std::isfinite(eps) || !(eps > 0)) {
    throw InvalidArgumentError("lattice cover: eps = " + RoundTrip(eps) +
                               " must be finite and > 0");
  }
  ball.Validate();
  if (ball.dim() != lattice.dim()) {
    std::ostringstream os;
    os << "lattice cover: ball dimension " << ball.dim() << " != lattice '" << lattice.name()
       << "' dimension " << lattice.dim();
    throw InvalidArgumentError(os.str());
  }
  const auto& cr = lattice.covering_radius();
  if (!cr ||
      !(cr->certificate == RadiusCertificate::kComputed ||
        cr->certificate == RadiusCertificate::kLiterature ||
        cr->certificate == RadiusCertificate::kUpperBound) ||
      !(cr->squared > 0)) {
    throw InvalidArgumentError("lattice cover: lattice '" + lattice.name() +
                               "' has no certified covering radius (certificate " +
                               (cr ? ToString(cr->certificate) : "none") + ")");
  }
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError("lattice cover: " + why);
  if (options.anchor.size() != 0 && options.anchor.size() != ball.dim()) {
    std::ostringstream os;
    os << "lattice cover: options.anchor has " << options.anchor.size()
       << " entries, but the ball has dimension " << ball.dim();
    throw InvalidArgumentError(os.str());
  }
}

// The reduced problem in y = L'(x - c) coordinates, at the lattice's scale.
struct Setup {
  // Shared with the cache (CachedCellGeometry): the Voronoi-relevant vectors
  // of a 12-D lattice take up to a second to find, and the budget search and
  // the table's ranking count the same lattices dozens of times.
  std::shared_ptr<const CellGeometry> cell;
  double scale = 0.0;  // eps / rho: y = scale * B (k - t)
  double eps = 0.0;    // the placement's covering radius (PlacementEps)
  ClipProblem problem;
  Eigen::MatrixXd back;  // x = c + back * y (identity or L'^{-1})
};

Setup MakeSetup(const Ball& ball, double eps_in, const Lattice& lattice) {
  Setup s;
  const int n = lattice.dim();
  Eigen::MatrixXd lt;
  internal::NormFrame(ball, &lt, &s.back);
  const double eps = internal::PlacementEps(ball, eps_in, lt, "lattice cover");
  s.eps = eps;
  s.cell = internal::CachedCellGeometry(lattice);
  s.scale = eps / s.cell->rho;
  s.problem.cell = s.cell.get();
  s.problem.radius = ball.radius / eps * s.cell->rho;
  if (s.cell->has_exact) {
    const mpq_class ratio = mpq_class(ball.radius) / mpq_class(eps);
    s.problem.radius_squared_exact = ratio * ratio * s.cell->rho_squared;
    s.problem.radius_exact = true;
  }
  s.problem.offset = Eigen::VectorXd::Zero(n);
  return s;
}

double CandidateEstimate(const Setup& s, const Lattice& lattice, double t) {
  return UnitBallVolume(lattice.dim()) * std::pow(s.problem.radius + t, lattice.dim()) /
         std::sqrt(lattice.det());
}

double CountEstimate(const Setup& s, const Lattice& lattice) {
  return CandidateEstimate(s, lattice, (s.cell->r_in + s.cell->rho) / 2);
}

// Rounds a count to int64, saturating (an estimate may exceed 2^63).
std::int64_t SaturatingRound(double x) {
  if (!(x < 9.2e18)) return std::numeric_limits<std::int64_t>::max();
  return std::max<std::int64_t>(1, std::llround(x));
}

}  // namespace

bool LatticeCoverOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (max_points < 1) {
    os << "max_points = " << max_points << " must be >= 1";
  } else if (optimization_starts < 0) {
    os << "optimization_starts = " << optimization_starts << " must be >= 0";
  } else if (estimate_paths < 0) {
    os << "estimate_paths = " << estimate_paths << " must be >= 0";
  } else if (max_clips < 0) {
    os << "max_clips = " << max_clips << " must be >= 0";
  } else if (!(max_seconds > 0)) {
    os << "max_seconds = " << RoundTrip(max_seconds) << " must be > 0";
  } else if (placement != Placement::kCentered && placement != Placement::kOptimized &&
             placement != Placement::kAnchored) {
    os << "placement = " << static_cast<int>(placement) << " is not a Placement";
  } else if (placement != Placement::kAnchored && anchor.size() != 0) {
    os << "anchor is set (" << anchor.size() << " entries) but placement = " << ToString(placement)
       << " does not use it (only anchored does)";
  } else if (!anchor.allFinite()) {
    Eigen::Index i = 0;
    while (std::isfinite(anchor[i])) ++i;
    os << "anchor[" << i << "] = " << RoundTrip(anchor[i]) << " is not finite";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

const char* ToString(LatticeCoverOptions::Placement placement) {
  switch (placement) {
    case LatticeCoverOptions::Placement::kCentered:
      return "centered";
    case LatticeCoverOptions::Placement::kOptimized:
      return "optimized";
    case LatticeCoverOptions::Placement::kAnchored:
      return "anchored";
  }
  return "?";
}

namespace {

struct Placed {
  Setup setup;
  std::int64_t evaluations = 0;
};

void Place(Placed* placed, const Ball& ball, const Lattice& lattice,
           const LatticeCoverOptions& options) {
  if (options.placement == LatticeCoverOptions::Placement::kOptimized) {
    placed->setup.problem.offset =
        internal::OptimizeOffset(placed->setup.problem, lattice, options, &placed->evaluations);
  } else if (options.placement == LatticeCoverOptions::Placement::kAnchored) {
    const Setup& s = placed->setup;
    placed->setup.problem.offset =
        internal::AnchorOffset(*s.cell, s.scale, s.back, ball, options.anchor);
  }
}

// How the placement was chosen, for the method line.
std::string PlacementNote(const Placed& placed, const LatticeCoverOptions& options) {
  std::ostringstream m;
  if (options.placement == LatticeCoverOptions::Placement::kOptimized) {
    m << " (offset search, " << placed.evaluations << " clips";
    if (options.max_clips > 0) m << " of at most " << options.max_clips;
    m << ", seed " << options.seed << ")";
  } else if (options.placement == LatticeCoverOptions::Placement::kAnchored) {
    m << " (a lattice point at the anchor ";
    if (options.anchor.size() == 0) {
      m << "0";
    } else {
      m << "(";
      for (Eigen::Index i = 0; i < options.anchor.size(); ++i) {
        m << (i ? ", " : "") << RoundTrip(options.anchor[i]);
      }
      m << ")";
    }
    m << ")";
  }
  return m.str();
}

}  // namespace

BallCover MakeLatticeCover(const Ball& ball, double eps, const Lattice& lattice,
                           const LatticeCoverOptions& options) {
  ValidateInputs(ball, eps, lattice, options);
  RefuseIfTooLong(ball, eps, lattice, options, /*builds_cover=*/true);
  Placed placed{MakeSetup(ball, eps, lattice), 0};
  Setup& s = placed.setup;
  s.problem.cell = s.cell.get();
  const double candidates = CandidateEstimate(s, lattice, s.cell->rho);
  auto over = [&]() {
    std::ostringstream os;
    os << "lattice cover: about " << CountEstimate(s, lattice) << " centres (estimated; "
       << candidates << " candidates) exceed options.max_points = " << options.max_points
       << "; use CountLatticeCover or a larger eps = " << RoundTrip(eps);
    return InvalidArgumentError(os.str());
  };
  if (candidates > 4.0 * static_cast<double>(options.max_points)) throw over();
  Place(&placed, ball, lattice, options);
  s.problem.cell = s.cell.get();
  std::vector<IntVector> kept;
  s.problem.want_slack = false;  // the placement is fixed: no tie-break needed
  const ClipStats stats =
      internal::Clip(s.problem, options.max_points, [&](const IntVector& k) { kept.push_back(k); });
  if (stats.over_budget) throw over();
  const int n = lattice.dim();
  BallCover cover;
  cover.ball = ball;
  cover.eps = eps;
  cover.lattice = lattice.name();
  cover.method = "lattice:" + lattice.name() + ":" + ToString(options.placement);
  cover.frame.scale = s.scale;
  cover.frame.offset = s.problem.offset;
  cover.frame.back = s.back;
  cover.centers.resize(n, static_cast<Eigen::Index>(kept.size()));
  std::vector<Eigen::VectorXd> ys;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Eigen::VectorXd y =
        s.scale * (s.cell->basis * (kept[i].cast<double>() - s.problem.offset));
    ys.push_back(y);
    cover.centers.col(static_cast<Eigen::Index>(i)) = ball.center + s.back * y;
  }
  // Witness: a deep hole of the scaled lattice inside the ball (y-space).
  Certificate& cert = cover.certificate;
  cert.kind = CertificateKind::kLattice;
  cert.covered = true;
  cert.max_gap = eps;
  cert.witness = ball.center;
  const Eigen::VectorXd& hole = lattice.covering_radius()->deep_hole;
  bool found = false;
  if (hole.size() == n) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& y : ys) {
      for (int sign = -1; sign <= 1; sign += 2) {
        const Eigen::VectorXd h = y + sign * s.scale * hole;
        const double r = h.norm();
        if (r <= ball.radius && r < best) {
          best = r;
          cert.witness = ball.center + s.back * h;
          found = true;
        }
      }
    }
  }
  std::ostringstream m;
  m << "lattice " << lattice.name() << " (covering radius "
    << ToString(lattice.covering_radius()->certificate) << ") scaled to covering radius ";
  if (s.eps == eps) {
    m << "eps = " << RoundTrip(eps);
  } else {
    m << RoundTrip(s.eps) << " (eps = " << RoundTrip(eps)
      << " less the rounding of the stored centres)";
  }
  m << ", " << ToString(options.placement) << " placement";
  m << PlacementNote(placed, options);
  m << (ball.euclidean() ? "" : ", ellipsoid via y = L'(x - c), P = L L'") << "; "
    << ClipRule(*s.cell) << "; " << stats.candidates << " candidates, " << kept.size() << " kept"
    << internal::SupersetNote(*s.cell, stats) << "; witness "
    << (found ? "a deep hole in the ball" : "the centre");
  cert.method = m.str();
  cert.seed = options.seed;
  return cover;
}

LatticeCoverCount CountLatticeCover(const Ball& ball, double eps, const Lattice& lattice,
                                    const LatticeCoverOptions& options) {
  ValidateInputs(ball, eps, lattice, options);
  RefuseIfTooLong(ball, eps, lattice, options, /*builds_cover=*/false);
  Placed placed{MakeSetup(ball, eps, lattice), 0};
  Setup& s = placed.setup;
  s.problem.cell = s.cell.get();
  LatticeCoverCount result;
  // Beyond the budget (lattice_cover.h): a sampled estimate of the clip at
  // the placement's offset (the centred one for kOptimized, whose search
  // needs exact clips), or the volume formula.
  const double candidates = CandidateEstimate(s, lattice, s.cell->rho);
  auto estimate = [&]() {
    result.exact = false;
    std::ostringstream os;
    os.precision(3);
    bool sampled = false;
    if (options.estimate_paths > 0) {
      ClipProblem problem = s.problem;
      if (options.placement == LatticeCoverOptions::Placement::kAnchored) {
        problem.offset = internal::AnchorOffset(*s.cell, s.scale, s.back, ball, options.anchor);
      } else {
        problem.offset.setZero();
      }
      problem.want_slack = false;
      try {
        const internal::SampledClip sc =
            internal::SampleClip(problem, options.estimate_paths, options.seed);
        result.value = sc.kept;
        result.count = SaturatingRound(sc.kept);
        result.standard_error = sc.kept_se;
        os << "estimate: " << sc.paths
           << " random descents of the enumeration tree (Knuth 1975), standard error " << sc.kept_se
           << " (" << (sc.kept > 0 ? 100.0 * sc.kept_se / sc.kept : 0.0) << " %), about "
           << sc.candidates << " candidates, seed " << options.seed << ", "
           << (options.placement == LatticeCoverOptions::Placement::kOptimized
                   ? "centred placement (the offset search needs exact clips)"
                   : std::string(ToString(options.placement)) + " placement");
        sampled = true;
      } catch (const std::overflow_error&) {
        // The descents walk integer coordinates, which here exceed what an
        // int64 holds (a 1-D ball of R/eps = 1e19); the volume formula
        // needs none.
        os << "estimate: the enumeration's coordinates exceed 4e18, too wide to sample; ";
      }
    }
    if (!sampled) {
      result.value = CountEstimate(s, lattice);
      result.count = SaturatingRound(result.value);
      result.standard_error = 0.0;
      os << (options.estimate_paths > 0 ? "" : "estimate: ")
         << "vol(B(R + t)) / vol(cell) with t = (r_in + eps) / 2";
    }
    os << " (candidates beyond max_points = " << options.max_points << ")";
    if (result.saturated()) os << "; the estimate exceeds 2^63 - 1, which count holds";
    result.method = os.str();
    return result;
  };
  if (candidates > 4.0 * static_cast<double>(options.max_points)) return estimate();
  Place(&placed, ball, lattice, options);
  s.problem.cell = s.cell.get();
  std::int64_t count = 0;
  s.problem.want_slack = false;  // the placement is fixed: no tie-break needed
  const ClipStats stats =
      internal::Clip(s.problem, options.max_points, [&](const IntVector&) { ++count; });
  if (stats.over_budget) return estimate();
  result.count = count;
  result.value = static_cast<double>(count);
  result.exact = true;
  std::ostringstream os;
  os << "enumeration: " << stats.candidates << " candidates, " << ToString(options.placement)
     << " placement" << internal::SupersetNote(*s.cell, stats);
  result.method = os.str();
  return result;
}

MeanLatticeCoverCount EstimateMeanLatticeCoverCount(const Ball& ball, double eps,
                                                    const Lattice& lattice, std::int64_t samples,
                                                    std::uint64_t seed) {
  ValidateInputs(ball, eps, lattice, LatticeCoverOptions{});
  if (samples < 1) {
    throw InvalidArgumentError(
        "EstimateMeanLatticeCoverCount: samples = " + std::to_string(samples) + " must be >= 1");
  }
  Setup s = MakeSetup(ball, eps, lattice);
  s.problem.cell = s.cell.get();
  s.problem.want_slack = false;
  const int n = lattice.dim();
  const double r = s.problem.radius;
  // The clip's own candidate radius, so that no kept point lies outside the
  // sampled shell.
  const double outer = (r + s.cell->rho) * (1 + internal::kCandidateWidening);
  // (outer / r)^n - 1, the shell's volume relative to the ball's.
  const double shell = std::expm1(n * std::log1p((outer - r) / r));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const auto upper = s.cell->basis.triangularView<Eigen::Upper>();
  std::int64_t kept = 0;
  Eigen::VectorXd y(n);
  IntVector k(n);
  for (std::int64_t i = 0; i < samples; ++i) {
    double norm = 0.0;
    do {
      for (int j = 0; j < n; ++j) y[j] = gauss(rng);
      norm = y.norm();
    } while (!(norm > 0));
    // |y| with density proportional to |y|^(n-1) on (r, outer].
    const double radius = r * std::pow(1.0 + unif(rng) * shell, 1.0 / n);
    y *= radius / norm;
    // The lattice point B (k - t) = y: k = ceil(u), t = k - u in [0, 1).
    const Eigen::VectorXd u = upper.solve(y);
    for (int j = 0; j < n; ++j) {
      k[j] = static_cast<std::int64_t>(std::ceil(u[j]));
      s.problem.offset[j] = static_cast<double>(k[j]) - u[j];
    }
    if (internal::Decide(s.problem, k, nullptr) == internal::ClipDecision::kKeep) ++kept;
  }
  const double p = static_cast<double>(kept) / static_cast<double>(samples);
  const double scale = UnitBallVolume(n) * std::pow(r, n) / std::sqrt(lattice.det());
  MeanLatticeCoverCount result;
  result.samples = samples;
  result.kept = kept;
  result.mean = scale * (1.0 + shell * p);
  result.standard_error = scale * shell * std::sqrt(p * (1.0 - p) / static_cast<double>(samples));
  std::ostringstream os;
  os.precision(6);
  os << "estimate: mean over uniform offsets, E N = (V_n / vol(cell)) (R^n + ((R + rho)^n - R^n) "
        "p), p from "
     << samples << " points in the shell (" << kept << " kept by the clip), standard error "
     << result.standard_error << ", seed " << seed << "; some offset has N <= E N";
  result.method = os.str();
  return result;
}

std::vector<LatticeCandidate> RankLatticesByCount(const Ball& ball, double eps,
                                                  const Catalog& catalog,
                                                  const LatticeCoverOptions& options) {
  ball.Validate();
  std::vector<LatticeCandidate> ranked;
  for (const Lattice* lattice : CertifiedLattices(catalog, ball.dim())) {
    ranked.push_back({lattice, CountLatticeCover(ball, eps, *lattice, options)});
  }
  if (ranked.empty()) {
    throw InvalidArgumentError("RankLatticesByCount: the catalog has no lattice of dimension " +
                               std::to_string(ball.dim()) + " with a certified covering radius");
  }
  const Lattice* thinnest = &catalog.BestCovering(ball.dim());
  std::stable_sort(ranked.begin(), ranked.end(),
                   [thinnest](const LatticeCandidate& a, const LatticeCandidate& b) {
                     if (a.count.count != b.count.count) return a.count.count < b.count.count;
                     if (a.count.exact != b.count.exact) return a.count.exact;
                     // A tie goes to best_covering(n) (A2 and A2* tie in 2-D).
                     return PreferOnTie(*a.lattice, *b.lattice, *thinnest);
                   });
  return ranked;
}

}  // namespace spherecover
