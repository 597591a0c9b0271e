// Copyright 2026 The spherecover Authors.
// The fewest certified cover over every method (fewest_cover.h).
#include "spherecover/cover/fewest_cover.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "cover/placement_internal.h"
#include "cover/shell_start_internal.h"
#include "spherecover/core/error.h"

namespace spherecover {
namespace {

void Validate(const Ball& ball, double eps, const FewestCoverOptions& options) {
  ball.Validate();
  if (!std::isfinite(eps) || !(eps > 0)) {
    std::ostringstream os;
    os << "fewest cover: eps = " << eps << " must be finite and > 0";
    throw InvalidArgumentError(os.str());
  }
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError("fewest cover: options." + why);
}

// The shell cover FewerBalls starts from in 4-D (internal::
// PlanShellRefineStart), when it has more than the fewest possible centres
// and at most MaxRefineCentres(n).
std::optional<BallCover> ShellStart(const Ball& ball, double eps,
                                    const FewestCoverOptions& options) {
  if (!options.refine) return std::nullopt;
  const int n = ball.dim();
  const std::optional<ShellCoverDesign> shell =
      internal::PlanShellRefineStart(ball, eps, options.shell);
  if (!shell || internal::FewestPossible(shell->count(), n) ||
      shell->count() > MaxRefineCentres(n)) {
    return std::nullopt;
  }
  return MakeShellCover(ball, eps, options.shell);
}

// FewestCoverSeconds for a shell start already built (or none).
double Seconds(const Ball& ball, double eps, const Catalog& catalog,
               const FewestCoverOptions& options, const std::optional<BallCover>& start) {
  const int n = ball.dim();
  double seconds = internal::RankLatticesSeconds(ball, eps, catalog, options.lattice);
  if (start) seconds += FewerBallsSeconds(*start, options.refine_options);
  if (options.refine && (n == 2 || n == 3)) {
    // As Rank: the refinement runs only on a cover of at most
    // MaxRefineCentres(n) centres (of the fewest lattice; best_covering(n)
    // stands in for it, whose cover is within a few centres of it).
    const Lattice& lattice = catalog.BestCovering(n);
    LatticeCoverOptions probe = options.lattice;
    probe.placement = LatticeCoverOptions::Placement::kCentered;
    probe.anchor.resize(0);
    probe.max_points = MaxRefineCentres(n);
    const LatticeCoverCount c = CountLatticeCover(ball, eps, lattice, probe);
    if (c.exact && c.count <= MaxRefineCentres(n)) {
      seconds += FewerBallsSeconds(ball, eps, lattice, options.refine_options);
    }
  }
  return seconds;
}

// The ranking; *refined receives the refined cover when one competed.
FewestCoverRanking Rank(const Ball& ball, double eps, const Catalog& catalog,
                        const FewestCoverOptions& options, std::optional<BallCover>* refined) {
  Validate(ball, eps, options);
  const std::optional<BallCover> start = ShellStart(ball, eps, options);
  const double estimate = Seconds(ball, eps, catalog, options, start);
  if (estimate > options.max_seconds) {
    std::ostringstream os;
    os.precision(2);
    os << "fewest cover: the lattice counts (placement " << ToString(options.lattice.placement)
       << ", optimization_starts = " << options.lattice.optimization_starts << ")";
    if (options.refine && ball.dim() >= 2 && ball.dim() <= internal::kMaxShellRefineDim) {
      os << " and the refinement (refine_options.starts = " << options.refine_options.starts
         << (ball.dim() == 2
                 ? ", refine_options.hops = " + std::to_string(options.refine_options.hops)
                 : "")
         << ")";
    }
    os << " would take about " << estimate
       << " s (estimate; options.max_seconds = " << options.max_seconds
       << " s): use a larger eps, fewer starts, or refine = false";
    throw InvalidArgumentError(os.str());
  }
  const int n = ball.dim();
  FewestCoverRanking ranking;
  const std::vector<LatticeCandidate> lattices =
      RankLatticesByCount(ball, eps, catalog, options.lattice);
  for (const LatticeCandidate& c : lattices) {
    ranking.candidates.push_back(
        {CoverCandidate::Kind::kLattice,
         "lattice:" + c.lattice->name() + ":" + ToString(options.lattice.placement), c.lattice,
         c.count.count, c.count.exact});
  }
  const Lattice& fewest_lattice = *lattices.front().lattice;
  if (const std::optional<ShellCoverDesign> shell = PlanShellCover(ball, eps, options.shell)) {
    ranking.candidates.push_back(
        {CoverCandidate::Kind::kShell, "shell:" + shell->name(), nullptr, shell->count(), true});
  }
  if (start) {
    RefineSummary s = FewerBalls(*start, options.refine_options);
    if (s.cover.count() < start->count() && s.cover.certificate.kind == CertificateKind::kExact &&
        s.cover.certificate.covered) {
      ranking.candidates.push_back(
          {CoverCandidate::Kind::kRefined, "refined", nullptr, s.cover.count(), true});
      *refined = std::move(s.cover);
    }
  }
  if (options.refine && (n == 2 || n == 3)) {
    LatticeCoverOptions probe = options.lattice;
    probe.placement = LatticeCoverOptions::Placement::kCentered;
    probe.max_points = MaxRefineCentres(n);
    const LatticeCoverCount c = CountLatticeCover(ball, eps, fewest_lattice, probe);
    if (c.exact && c.count <= MaxRefineCentres(n)) {
      RefineSummary s = FewerBalls(ball, eps, fewest_lattice, options.refine_options);
      if (s.cover.certificate.kind == CertificateKind::kExact && s.cover.certificate.covered) {
        ranking.candidates.push_back(
            {CoverCandidate::Kind::kRefined, "refined", nullptr, s.cover.count(), true});
        *refined = std::move(s.cover);
      }
    }
  }
  std::stable_sort(ranking.candidates.begin(), ranking.candidates.end(),
                   [](const CoverCandidate& a, const CoverCandidate& b) {
                     if (a.count != b.count) return a.count < b.count;
                     if (a.exact != b.exact) return a.exact;
                     return a.kind < b.kind;  // lattice, shell, refined
                   });
  return ranking;
}

}  // namespace

namespace internal {

std::optional<ShellCoverDesign> PlanShellRefineStart(const Ball& ball, double eps,
                                                     const ShellCoverOptions& options) {
  if (ball.dim() < 4 || ball.dim() > kMaxShellRefineDim) return std::nullopt;
  return PlanShellCover(ball, eps, options);
}

}  // namespace internal

std::int64_t MaxRefineCentres(int dim) {
  return dim <= 1 ? 10000 : dim == 2 ? 150 : dim == 3 ? 60 : 30;
}

double FewestCoverSeconds(const Ball& ball, double eps, const Catalog& catalog,
                          const FewestCoverOptions& options) {
  Validate(ball, eps, options);
  return Seconds(ball, eps, catalog, options, ShellStart(ball, eps, options));
}

bool FewestCoverOptions::IsValid(std::string* why) const {
  if (!(max_seconds > 0)) {
    if (why) {
      std::ostringstream os;
      os << "max_seconds = " << max_seconds << " must be > 0";
      *why = os.str();
    }
    return false;
  }
  std::string inner;
  if (!shell.IsValid(&inner)) {
    if (why) *why = "shell." + inner;
    return false;
  }
  if (!refine_options.IsValid(&inner)) {
    if (why) *why = "refine_options." + inner;
    return false;
  }
  return true;
}

FewestCoverRanking CountFewestCover(const Ball& ball, double eps, const Catalog& catalog,
                                    const FewestCoverOptions& options) {
  std::optional<BallCover> refined;
  return Rank(ball, eps, catalog, options, &refined);
}

BallCover MakeFewestCover(const Ball& ball, double eps, const Catalog& catalog,
                          const FewestCoverOptions& options, FewestCoverRanking* ranking) {
  std::optional<BallCover> refined;
  FewestCoverRanking r = Rank(ball, eps, catalog, options, &refined);
  const CoverCandidate best = r.best();
  if (ranking) *ranking = std::move(r);
  switch (best.kind) {
    case CoverCandidate::Kind::kRefined:
      return *refined;
    case CoverCandidate::Kind::kShell:
      return MakeShellCover(ball, eps, options.shell);
    case CoverCandidate::Kind::kLattice:
      break;
  }
  return MakeLatticeCover(ball, eps, *best.lattice, options.lattice);
}

}  // namespace spherecover
