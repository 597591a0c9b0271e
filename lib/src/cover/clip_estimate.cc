// Copyright 2026 The spherecover Authors.
// SampleClip: Knuth's estimate of a clip's counts from random descents of
// its enumeration tree. See cover/lattice_cover_internal.h.
#include <Eigen/Core>
#include <algorithm>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "cover/clip_internal.h"

namespace spherecover::internal {
namespace {

// SampleClip lists the children of a level and weighs each up to this many;
// beyond, it draws one from the continuous form of the same weights.
constexpr std::int64_t kMaxListedChildren = 32;

}  // namespace

SampledClip SampleClip(const ClipProblem& problem, std::int64_t paths, std::uint64_t seed) {
  const CellGeometry& cell = *problem.cell;
  const int n = cell.n;
  const Eigen::MatrixXd& b = cell.basis;
  const Eigen::VectorXd& t = problem.offset;
  Workspace ws(cell);
  FindNearPoints(problem, &ws);
  const double bound = (problem.radius + cell.rho) * (1 + kCandidateWidening);
  const double bound2 = bound * bound;
  const double inside2 = problem.radius * problem.radius;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  IntVector k(n);
  Eigen::VectorXd q(n);
  std::vector<double> weight;
  double sum_kept = 0, sum_kept2 = 0, sum_cand = 0, sum_cand2 = 0;
  for (std::int64_t path = 0; path < paths; ++path) {
    double used = 0.0;
    double inv_prob = 1.0;
    bool dead = false;
    // Takes child ki of level i, drawn with probability 1 / inverse; false
    // (the path is dead) if it lies outside the candidates' ball.
    auto step = [&](int i, std::int64_t ki, double partial, double inverse) {
      const double comp = b(i, i) * (static_cast<double>(ki) - t[i]) + partial;
      const double used2 = used + comp * comp;
      if (used2 > bound2) return false;
      inv_prob *= inverse;
      k[i] = ki;
      q[i] = static_cast<double>(ki) - t[i];
      used = used2;
      return true;
    };
    for (int i = n - 1; i >= 0 && !dead; --i) {
      double partial = 0.0;
      for (int j = i + 1; j < n; ++j) partial += b(i, j) * q[j];
      const double rem = bound2 - used;
      const double half = std::sqrt(std::max(0.0, rem)) / b(i, i);
      const double center = t[i] - partial / b(i, i);
      // Converting a double beyond 2^63 to int64 is undefined: refused, and
      // CountLatticeCover falls back to the volume formula.
      if (!(std::abs(center) + half < 4e18)) {
        throw std::overflow_error("SampleClip: enumeration coordinates beyond 4e18");
      }
      const auto lo = static_cast<std::int64_t>(std::ceil(center - half));
      const auto hi = static_cast<std::int64_t>(std::floor(center + half));
      if (hi < lo) {
        dead = true;
        break;
      }
      if (i > 0 && hi - lo + 1 > kMaxListedChildren) {
        // Many children (a large R / eps): the same heuristic, continuous.
        // x = center + half (2u - 1) with u ~ Beta(i/2 + 1, i/2 + 1) has
        // density proportional to (1 - ((x - center) / half)^2)^(i/2); the
        // child is round(x), drawn with the probability of its unit interval
        // (the incomplete beta function), and a draw outside lo..hi ends the
        // path with weight 0. Every child keeps a positive probability, so
        // the estimate stays unbiased, at O(1) cost per level.
        const double a = 0.5 * i + 1.0;
        const double gx = std::gamma_distribution<double>(a)(rng);
        const double gy = std::gamma_distribution<double>(a)(rng);
        const double u = gx / (gx + gy);
        const auto ki = static_cast<std::int64_t>(std::floor(center + half * (2 * u - 1) + 0.5));
        if (ki < lo || ki > hi) {
          dead = true;
          break;
        }
        auto to_u = [&](double x) {
          return std::clamp(0.5 * ((x - center) / half + 1.0), 0.0, 1.0);
        };
        const double u0 = to_u(static_cast<double>(ki) - 0.5);
        const double u1 = to_u(static_cast<double>(ki) + 0.5);
        // The upper tail from its complement, so that no probability is lost
        // to cancellation.
        const double p = u0 >= 0.5 ? boost::math::ibetac(a, a, u0) - boost::math::ibetac(a, a, u1)
                                   : boost::math::ibeta(a, a, u1) - boost::math::ibeta(a, a, u0);
        if (!(p > 0) || !step(i, ki, partial, 1.0 / p)) {
          dead = true;
          break;
        }
        continue;
      }
      if (i == 0 && hi - lo + 1 > kMaxListedChildren) {
        // Leaves weigh the same: a uniform draw, also at O(1) cost.
        const std::int64_t count = hi - lo + 1;
        const std::int64_t ki =
            lo + std::min<std::int64_t>(count - 1, static_cast<std::int64_t>(unif(rng) * count));
        if (!step(i, ki, partial, static_cast<double>(count))) {
          dead = true;
          break;
        }
        continue;
      }
      weight.clear();
      double total = 0.0;
      for (std::int64_t ki = lo; ki <= hi; ++ki) {
        const double comp = b(i, i) * (static_cast<double>(ki) - t[i]) + partial;
        const double used2 = used + comp * comp;
        // The Gaussian heuristic: the subtree's leaves fill an i-ball of
        // squared radius bound2 - used2 (the same lattice for every child).
        const double w = used2 > bound2 ? 0.0
                         : i == 0       ? 1.0
                                        : std::pow((bound2 - used2) / bound2, 0.5 * i);
        weight.push_back(w);
        total += w;
      }
      if (!(total > 0)) {
        dead = true;
        break;
      }
      double pick = unif(rng) * total;
      std::size_t c = 0;
      for (; c + 1 < weight.size(); ++c) {
        if (weight[c] > 0 && pick < weight[c]) break;
        pick -= weight[c];
      }
      while (weight[c] == 0) --c;  // rounding ran past the last positive weight
      step(i, lo + static_cast<std::int64_t>(c), partial, total / weight[c]);  // weight > 0: inside
    }
    if (dead) continue;
    sum_cand += inv_prob;
    sum_cand2 += inv_prob * inv_prob;
    const bool keep =
        used <= inside2 || DecideWith(problem, k, nullptr, &ws) == ClipDecision::kKeep;
    if (keep) {
      sum_kept += inv_prob;
      sum_kept2 += inv_prob * inv_prob;
    }
  }
  SampledClip out;
  out.paths = paths;
  const double m = static_cast<double>(paths);
  out.kept = sum_kept / m;
  out.kept_se = std::sqrt(std::max(0.0, sum_kept2 / m - out.kept * out.kept) / m);
  out.candidates = sum_cand / m;
  out.candidates_se = std::sqrt(std::max(0.0, sum_cand2 / m - out.candidates * out.candidates) / m);
  return out;
}

}  // namespace spherecover::internal
