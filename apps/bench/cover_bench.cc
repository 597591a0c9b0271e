// Copyright 2026 The spherecover Authors.
//
// Cover benchmarks, named cover/<operation>/<lattice>/<n>:
//   cover/clip/best/<n>       lattice clipping of B(0, R) at a ratio R/eps
//                             chosen per dimension; items/s = kept points/s
//   cover/clip_offset/best/24 the clip of B(c, 0.4 eps) with c at a fixed
//                             random offset from the Leech lattice (the
//                             internal clip: the public placements put a
//                             lattice point at c or search the offset)
//   cover/certify_exact/random/2  exact 2-D certificate of a 10^4-centre cover
//   cover/shell/make/<n>/cross    MakeShellCover of B(0, R) at R/eps just
//                             below the cross-polytope's limit
//                             1/sqrt(1 - 1/n); items/s = centres/s
//   cover/shell/make/<n>/reach    the same at the largest ratio any design of
//                             ShellCoverDesigns(n) covers
//   cover/shell/plan/<n>          PlanShellCover alone, at the reach ratio
//   cover/fewest/count/<n>/<r>    CountFewestCover at R/eps = r (every
//                             certified lattice of the catalog counted, and
//                             the shell plan); 16-D with a lattice budget
//   cover/shell/exact_angle/<code>  ExactCoveringCosSquared of an integer code
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cover/lattice_cover_internal.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/fewest_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/spherical_code.h"

namespace spherecover {
namespace {

// The largest ratio R/eps that a shell design of dimension n covers (the
// design with the smallest gap factor among ShellCoverDesigns), lowered by
// 1e-9 relative so that rounding never tips it past the design.
double ShellReach(int n) {
  double gap = 1.0;
  for (const ShellCoverDesign& d : ShellCoverDesigns(n)) gap = std::min(gap, d.gap_factor);
  return (1.0 - 1e-9) / gap;
}

// Just below the cross-polytope's limit 1/sqrt(1 - 1/n).
double CrossRatio(int n) { return (1.0 - 1e-6) / std::sqrt(1.0 - 1.0 / n); }

Ball UnitBall(int n, double radius) {
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(n);
  ball.radius = radius;
  return ball;
}

// The 2n(n - 1) roots +-e_i +- e_j of D_n as integer vectors (squared norm 2).
std::vector<std::vector<std::int64_t>> DnRoots(int n) {
  std::vector<std::vector<std::int64_t>> roots;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int si : {1, -1}) {
        for (int sj : {1, -1}) {
          std::vector<std::int64_t> v(n, 0);
          v[i] = si;
          v[j] = sj;
          roots.push_back(std::move(v));
        }
      }
    }
  }
  return roots;
}

void RegisterShellBenchmarks() {
  for (int n : {4, 8, 12, 16, 24}) {
    const std::pair<const char*, double> ratios[] = {{"cross", CrossRatio(n)},
                                                     {"reach", ShellReach(n)}};
    for (const auto& [which, ratio] : ratios) {
      const std::string name = "cover/shell/make/" + std::to_string(n) + "/" + which;
      benchmark::RegisterBenchmark(name.c_str(), [n, ratio = ratio](benchmark::State& state) {
        const Ball ball = UnitBall(n, ratio);
        std::int64_t centres = 0;
        std::string method;
        for (auto _ : state) {
          const BallCover cover = MakeShellCover(ball, 1.0, {});
          centres += cover.count();
          benchmark::DoNotOptimize(cover.centers.data());
          if (method.empty()) method = cover.method;
        }
        state.SetItemsProcessed(centres);
        state.SetLabel(method + " R/eps=" + std::to_string(ratio));
        state.counters["centres"] =
            static_cast<double>(centres) / static_cast<double>(state.iterations());
      })->Unit(benchmark::kMicrosecond);
    }
    const std::string plan = "cover/shell/plan/" + std::to_string(n);
    benchmark::RegisterBenchmark(plan.c_str(), [n](benchmark::State& state) {
      const double ratio = ShellReach(n);
      std::int64_t count = 0;
      for (auto _ : state) {
        const std::optional<ShellCoverDesign> d = PlanShellCover(n, ratio);
        count = d ? d->count() : 0;
        benchmark::DoNotOptimize(count);
      }
      state.counters["centres"] = static_cast<double>(count);
    })->Unit(benchmark::kMicrosecond);
  }
  // The fewest count ranks every certified lattice of the dimension by
  // CountLatticeCover as well: exact clips within the budget, estimates
  // beyond it. In 16-D the default budget (5e6 candidates) enumerates A16*
  // (230,623 kept) in 10 to 15 s, so that case runs with a budget of 1e5
  // candidates, which makes every 16-D lattice count an estimate
  // (counter "estimates": the lattice counts that are estimates).
  struct FewestCase {
    int n;
    double ratio;
    const char* tag;
    std::int64_t lattice_budget;  // 0: the default
  };
  const FewestCase fewest[] = {{8, 1.02, "1.02", 0},
                               {8, 1.05, "1.05", 0},
                               {16, 1.02, "1.02/budget:1e5", 100'000},
                               {16, 1.05, "1.05/budget:1e5", 100'000},
                               {24, 1.02, "1.02", 0},
                               {24, 1.05, "1.05", 0}};
  for (const FewestCase& c : fewest) {
    const std::string name = "cover/fewest/count/" + std::to_string(c.n) + "/" + c.tag;
    auto* b = benchmark::RegisterBenchmark(name.c_str(), [c](benchmark::State& state) {
      const Catalog& catalog = Catalog::Default();  // loaded outside the timing
      FewestCoverOptions options;
      if (c.lattice_budget > 0) options.lattice.max_points = c.lattice_budget;
      const Ball ball = UnitBall(c.n, c.ratio);
      std::int64_t fewest_count = 0, candidates = 0, estimates = 0;
      std::string method;
      for (auto _ : state) {
        const FewestCoverRanking r = CountFewestCover(ball, 1.0, catalog, options);
        fewest_count = r.best().count;
        candidates = static_cast<std::int64_t>(r.candidates.size());
        estimates = std::count_if(r.candidates.begin(), r.candidates.end(),
                                  [](const CoverCandidate& k) { return !k.exact; });
        method = r.best().method;
      }
      state.SetLabel(method);
      state.counters["fewest"] = static_cast<double>(fewest_count);
      state.counters["methods"] = static_cast<double>(candidates);
      state.counters["estimates"] = static_cast<double>(estimates);
    });
    b->Unit(benchmark::kMillisecond);
    // About a second per count in 24-D: one iteration, one repetition.
    if (c.n == 24) b->Iterations(1)->Repetitions(1);
  }
  // The exact covering angle by facet enumeration: the 240 roots of E8
  // (19,440 facets), the largest certified code whose enumeration takes
  // seconds, and the 112 roots of D8 (2^8 + 16 facets). The D_n roots grow
  // steeply harder (D10, 180 points: about 5 s of CPU; D12, 264 points:
  // about 160 s; the vertices (+-1/2)^n of their polar lie on n(n - 1)/2 facet
  // planes each), so they are not timed beyond D8.
  const std::pair<const char*, bool> exact[] = {{"E8-roots", true}, {"D8-roots", false}};
  for (const auto& [code, e8] : exact) {
    const std::string name = std::string("cover/shell/exact_angle/") + code;
    benchmark::RegisterBenchmark(name.c_str(),
                                 [e8 = e8](benchmark::State& state) {
                                   const std::vector<std::vector<std::int64_t>> points =
                                       e8 ? E8RootsDoubled() : DnRoots(8);
                                   ExactCosSquared e;
                                   for (auto _ : state) e = ExactCoveringCosSquared(points);
                                   state.SetLabel("cos^2 = " + std::to_string(e.numerator) + "/" +
                                                  std::to_string(e.denominator));
                                   state.counters["points"] = static_cast<double>(points.size());
                                   state.counters["facets"] = static_cast<double>(e.facets);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->Repetitions(1);
  }
}

}  // namespace

void RegisterCoverBenchmarks() {
  // R/eps per dimension, so that each clip keeps 10^3..10^5 points. n = 24
  // is benchmarked at an offset (below): centred, Leech keeps 1 point below
  // R/eps = 1/sqrt 2 and 196,561 just above, and the next shell is beyond
  // the candidate budget.
  const std::pair<int, double> cases[] = {{2, 60.0}, {4, 10.0}, {8, 3.0}, {16, 0.7}};
  for (const auto& [n, ratio] : cases) {
    const std::string name = "cover/clip/best/" + std::to_string(n);
    benchmark::RegisterBenchmark(name.c_str(),
                                 [n = n, ratio = ratio](benchmark::State& state) {
                                   const Lattice& lattice = best_covering(n);
                                   Ball ball;
                                   ball.center = Eigen::VectorXd::Zero(n);
                                   ball.radius = ratio;
                                   std::int64_t kept = 0;
                                   for (auto _ : state) {
                                     const BallCover cover = MakeLatticeCover(ball, 1.0, lattice);
                                     kept += cover.count();
                                     benchmark::DoNotOptimize(cover.centers.data());
                                   }
                                   state.SetItemsProcessed(kept);
                                   state.counters["kept"] = static_cast<double>(kept) /
                                                            static_cast<double>(state.iterations());
                                 })
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  }
  benchmark::RegisterBenchmark(
      "cover/clip_offset/best/24",
      [](benchmark::State& state) {
        const Lattice& lattice = best_covering(24);
        const internal::CellGeometry cell = internal::MakeCellGeometry(lattice);
        internal::ClipProblem problem;
        problem.cell = &cell;
        problem.radius = 0.4 * cell.rho;
        problem.want_slack = false;
        std::mt19937_64 rng(24);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        problem.offset.resize(24);
        for (int i = 0; i < 24; ++i) problem.offset[i] = u(rng);
        std::int64_t kept = 0, candidates = 0;
        for (auto _ : state) {
          const internal::ClipStats stats =
              internal::Clip(problem, 10'000'000, [&](const IntVector&) { ++kept; });
          candidates += stats.candidates;
        }
        state.SetItemsProcessed(kept);
        const auto iters = static_cast<double>(state.iterations());
        state.counters["kept"] = static_cast<double>(kept) / iters;
        state.counters["candidates"] = static_cast<double>(candidates) / iters;
      })
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.5);
  benchmark::RegisterBenchmark("cover/certify_exact/random/2", [](benchmark::State& state) {
    // 10^4 centres: a hexagonal cover of B(0, 50) at eps = 1 is ~1.2 * 50^2
    // ~ 3000 points; use a finer one for 10^4.
    Ball ball;
    ball.center = Eigen::VectorXd::Zero(2);
    ball.radius = 90.0;
    BallCover cover = MakeLatticeCover(ball, 1.0, best_covering(2));
    for (auto _ : state) {
      const Certificate c = CertifyExact(cover);
      benchmark::DoNotOptimize(c.max_gap);
    }
    state.counters["centers"] = cover.count();
  })->Unit(benchmark::kMillisecond);
  RegisterShellBenchmarks();
}

}  // namespace spherecover
