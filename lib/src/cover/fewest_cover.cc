// Copyright 2026 The spherecover Authors.
// The fewest certified cover over every method (fewest_cover.h).
#include "spherecover/cover/fewest_cover.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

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

// The ranking; *refined receives the refined cover when one competed.
FewestCoverRanking Rank(const Ball& ball, double eps, const Catalog& catalog, const FewestCoverOptions& options,
                        std::optional<BallCover>* refined) {
  Validate(ball, eps, options);
  const int n = ball.dim();
  FewestCoverRanking ranking;
  const std::vector<LatticeCandidate> lattices = RankLatticesByCount(ball, eps, catalog, options.lattice);
  for (const LatticeCandidate& c : lattices) {
    ranking.candidates.push_back({CoverCandidate::Kind::kLattice,
                                  "lattice:" + c.lattice->name() + ":" + ToString(options.lattice.placement),
                                  c.lattice, c.count.count, c.count.exact});
  }
  const Lattice& fewest_lattice = *lattices.front().lattice;
  if (const std::optional<ShellCoverDesign> shell = PlanShellCover(ball, eps, options.shell)) {
    ranking.candidates.push_back({CoverCandidate::Kind::kShell,
                                  "shell:" + shell->name(), nullptr,
                                  shell->count(), true});
  }
  if (options.refine && (n == 2 || n == 3)) {
    LatticeCoverOptions probe = options.lattice;
    probe.placement = LatticeCoverOptions::Placement::kCentered;
    probe.max_points = MaxRefineCentres(n);
    const LatticeCoverCount c = CountLatticeCover(ball, eps, fewest_lattice, probe);
    if (c.exact && c.count <= MaxRefineCentres(n)) {
      RefineSummary s = FewerBalls(ball, eps, fewest_lattice, options.refine_options);
      if (s.cover.certificate.kind == CertificateKind::kExact && s.cover.certificate.covered) {
        ranking.candidates.push_back({CoverCandidate::Kind::kRefined, "refined", nullptr, s.cover.count(), true});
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

std::int64_t MaxRefineCentres(int dim) { return dim <= 1 ? 10000 : dim == 2 ? 150 : dim == 3 ? 60 : 30; }

bool FewestCoverOptions::IsValid(std::string* why) const {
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

BallCover MakeFewestCover(const Ball& ball, double eps, const Catalog& catalog, const FewestCoverOptions& options,
                          FewestCoverRanking* ranking) {
  std::optional<BallCover> refined;
  FewestCoverRanking r = Rank(ball, eps, catalog, options, &refined);
  const CoverCandidate best = r.best();
  if (ranking) *ranking = std::move(r);
  switch (best.kind) {
    case CoverCandidate::Kind::kRefined: return *refined;
    case CoverCandidate::Kind::kShell: return MakeShellCover(ball, eps, options.shell);
    case CoverCandidate::Kind::kLattice: break;
  }
  return MakeLatticeCover(ball, eps, *best.lattice, options.lattice);
}

}  // namespace spherecover
