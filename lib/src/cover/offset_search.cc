// Copyright 2026 The spherecover Authors.
// The offset t of a lattice cover's placement: the offset search of
// kOptimized, which minimises the clip's count over offsets from the centred,
// deep-hole and random starts, and the anchored offset of kAnchored. Apart
// from lattice_cover.cc, which builds and counts the covers at this offset:
// the search is a concept of its own, a client of the clip (clip.cc) run
// before the cover's one clip. See cover/lattice_cover_internal.h.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <sstream>
#include <vector>

#include "core/format_internal.h"
#include "cover/lattice_cover_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover::internal {
namespace {

// Evaluates a placement: count (or -1 if over budget) and slack.
struct Eval {
  std::int64_t count = -1;
  double slack = 0.0;
  ClipStats stats;
};
Eval Evaluate(ClipProblem problem, const Eigen::VectorXd& t, std::int64_t budget) {
  for (Eigen::Index i = 0; i < t.size(); ++i) problem.offset[i] = t[i] - std::floor(t[i]);
  Eval e;
  std::int64_t count = 0;
  e.stats = Clip(problem, budget, [&](const IntVector&) { ++count; });
  if (!e.stats.over_budget) e.count = count;
  e.slack = e.stats.slack;
  return e;
}
bool Better(const Eval& a, const Eval& b) {
  if (a.count < 0) return false;
  if (b.count < 0) return true;
  if (a.count != b.count) return a.count < b.count;
  return a.slack < b.slack - 1e-12;
}

}  // namespace

Eigen::VectorXd OptimizeOffset(const ClipProblem& problem, const Lattice& lattice,
                               const LatticeCoverOptions& options, std::int64_t* evaluations) {
  const int n = lattice.dim();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  std::vector<Eigen::VectorXd> starts;
  starts.push_back(Eigen::VectorXd::Zero(n));
  const auto& cr = *lattice.covering_radius();
  if (cr.deep_hole.size() == n) starts.push_back(lattice.Coefficients(cr.deep_hole));
  for (int i = 0; i < options.optimization_starts; ++i) {
    Eigen::VectorXd t(n);
    for (int j = 0; j < n; ++j) t[j] = unif(rng);
    starts.push_back(t);
  }
  const bool capped = options.max_clips > 0;
  auto spent = [&]() { return capped && *evaluations >= options.max_clips; };
  Eigen::VectorXd best_t = Eigen::VectorXd::Zero(n);
  *evaluations = 0;
  Eval best;
  // Uncapped, every start is searched in turn. Capped, the starts are
  // evaluated first and searched best first, so that the clips go where they
  // help most (lattice_cover.h).
  std::vector<Eval> first(starts.size());
  std::vector<std::size_t> order(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) order[i] = i;
  if (capped) {
    std::size_t evaluated = 0;
    for (; evaluated < starts.size() && !spent(); ++evaluated) {
      first[evaluated] = Evaluate(problem, starts[evaluated], options.max_points);
      ++*evaluations;
      if (Better(first[evaluated], best)) {
        best = first[evaluated];
        best_t = starts[evaluated];
      }
    }
    order.resize(evaluated);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return Better(first[a], first[b]); });
  } else {
    best = Evaluate(problem, best_t, options.max_points);
    *evaluations = 1;
  }
  for (const std::size_t i : order) {
    if (spent()) break;
    Eigen::VectorXd t = starts[i];
    Eval cur;
    if (capped) {
      cur = first[i];
    } else {
      cur = Evaluate(problem, t, options.max_points);
      ++*evaluations;
    }
    for (double step = 0.25; step >= 1.0 / 256 && !spent(); step /= 2) {
      bool improved = true;
      for (int sweep = 0; improved && sweep < 8 && !spent(); ++sweep) {
        improved = false;
        for (int dir = 0; dir < 2 * n && !spent(); ++dir) {
          Eigen::VectorXd trial = t;
          trial[dir / 2] += (dir % 2 == 0 ? step : -step);
          const Eval e = Evaluate(problem, trial, options.max_points);
          ++*evaluations;
          if (Better(e, cur)) {
            cur = e;
            t = trial;
            improved = true;
          }
        }
      }
    }
    if (Better(cur, best)) {
      best = cur;
      best_t = t;
    }
  }
  for (int i = 0; i < n; ++i) best_t[i] -= std::floor(best_t[i]);
  return best_t;
}

// The offset t in [0,1)^n that puts a lattice point at the anchor a: in the
// reduced coordinates y_a = back^-1 (a - c), and y = scale B (k - t) = y_a
// for an integer k exactly when t = -B^-1 y_a / scale mod 1.
Eigen::VectorXd AnchorOffset(const CellGeometry& cell, double scale, const Eigen::MatrixXd& back,
                             const Ball& ball, const Eigen::VectorXd& anchor) {
  const Eigen::VectorXd a = anchor.size() == 0 ? Eigen::VectorXd::Zero(ball.dim()) : anchor;
  const Eigen::VectorXd ya = back.partialPivLu().solve(a - ball.center);
  Eigen::VectorXd t = -cell.basis.partialPivLu().solve(ya) / scale;
  // Beyond 2^32 cells, the fractional part keeps fewer than 20 bits: the
  // centres would drift from the anchor's lattice by 1e-6 of a cell or more.
  constexpr double kMaxCells = 4294967296.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!(std::abs(t[i]) <= kMaxCells)) {
      std::ostringstream os;
      os << "lattice cover: options.anchor is too far from the ball's centre at eps = "
         << RoundTrip(scale * cell.rho) << ": its lattice coordinate " << i << " is "
         << RoundTrip(-t[i])
         << " cells away (at most 2^32, beyond which the offset loses its precision)";
      throw InvalidArgumentError(os.str());
    }
    t[i] -= std::floor(t[i]);
    if (t[i] >= 1.0) t[i] = 0.0;  // floor of a value just below an integer
  }
  return t;
}

}  // namespace spherecover::internal
