// Copyright 2026 The spherecover Authors.
// Concurrency: many threads query shared decoders, nearest-centre indexes,
// cover construction and certificate verification at once, and every
// result is identical (bit for bit) to the single-threaded one.
//
// The contracts under test (closest_point.h, nearest_center.h,
// lattice_cover.h, certificate.h, catalog.h): a decoder is immutable and
// Closest() is thread-safe; NearestCenterIndex::Nearest() is thread-safe;
// MakeLatticeCover and the certifiers are reentrant and only read the
// lattice; Catalog::Default() loads once, thread-safely.
//
// This executable carries the ctest label `concurrency`, which CI runs under
// ThreadSanitizer. It uses no Ceres (no refinement, no OCP), so that TSan
// sees only instrumented code. Its size is set by kThreads and
// kQueriesPerThread.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "spherecover/cover/certificate.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/nearest_center.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"

namespace spherecover {
namespace concurrency_test {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr int kThreads = 8;
constexpr int kQueriesPerThread = 400;
constexpr std::uint64_t kSeed = 4242;

// Runs body(thread_index) on kThreads threads released together.
template <typename Body>
void RunConcurrently(Body body) {
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t]() {
      ready.fetch_add(1);
      while (!go.load()) std::this_thread::yield();
      body(t);
    });
  }
  while (ready.load() < kThreads) std::this_thread::yield();
  go.store(true);
  for (std::thread& th : threads) th.join();
}

std::vector<VectorXd> Queries(int n, double scale, std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<VectorXd> q;
  for (int i = 0; i < count; ++i) {
    VectorXd x(n);
    for (int j = 0; j < n; ++j) x[j] = u(rng);
    q.push_back(x);
  }
  return q;
}

// Bitwise equal, sizes included.
bool Same(const MatrixXd& a, const MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

TEST(Concurrency, FirstUseOfTheCatalogFromManyThreads) {
  std::vector<const Catalog*> seen(kThreads, nullptr);
  std::vector<std::string> best(kThreads);
  RunConcurrently([&](int t) {
    seen[static_cast<std::size_t>(t)] = &Catalog::Default();
    best[static_cast<std::size_t>(t)] = best_covering(2 + t % 6).name();
  });
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(seen[static_cast<std::size_t>(t)], seen[0]);
    EXPECT_EQ(best[static_cast<std::size_t>(t)], best_covering(2 + t % 6).name());
  }
}

TEST(Concurrency, DecodersGiveTheSingleThreadedAnswers) {
  for (const char* name : {"Z5", "D4", "D6*", "A3", "A3*", "E6", "E8", "Leech"}) {
    SCOPED_TRACE(name);
    const Lattice& lattice = Catalog::Default().Get(name);
    const std::unique_ptr<ClosestPointDecoder> fast = MakeDecoder(lattice);
    const std::unique_ptr<ClosestPointDecoder> generic = MakeGenericDecoder(lattice);
    const int count = std::string(name) == "Leech" ? kQueriesPerThread / 20 : kQueriesPerThread;
    // Every thread decodes the same queries; the reference first.
    const std::vector<VectorXd> q = Queries(lattice.dim(), 5.0, kSeed, count);
    std::vector<VectorXd> ref_fast, ref_generic;
    for (const VectorXd& x : q) {
      ref_fast.push_back(fast->Closest(x));
      ref_generic.push_back(generic->Closest(x));
    }
    std::vector<int> mismatches(kThreads, 0);
    RunConcurrently([&](int t) {
      // Each thread walks the queries from a different start.
      for (int i = 0; i < count; ++i) {
        const std::size_t j = static_cast<std::size_t>((i + t * 37) % count);
        if (fast->Closest(q[j]) != ref_fast[j]) ++mismatches[static_cast<std::size_t>(t)];
        VectorXd y = q[j];
        fast->ClosestUnchecked(y.data(), y.data());
        if (y != ref_fast[j]) ++mismatches[static_cast<std::size_t>(t)];
        if (t % 2 == 0 && generic->Closest(q[j]) != ref_generic[j])
          ++mismatches[static_cast<std::size_t>(t)];
      }
    });
    for (int t = 0; t < kThreads; ++t)
      EXPECT_EQ(mismatches[static_cast<std::size_t>(t)], 0) << "thread " << t;
  }
}

TEST(Concurrency, NearestCentreIndexGivesTheSingleThreadedAnswers) {
  struct Case {
    const char* lattice;
    int dim;
    double ratio;
    bool with_lattice;  // decoder path, else the linear scan
  };
  for (const Case& c : {Case{"A2*", 2, 2.35, true}, Case{"A3*", 3, 2.0, true},
                        Case{"D4*", 4, 1.8, true}, Case{"A2*", 2, 3.0, false}}) {
    SCOPED_TRACE(std::string(c.lattice) + (c.with_lattice ? " (decoder)" : " (scan)"));
    const Lattice& lattice = Catalog::Default().Get(c.lattice);
    Ball ball;
    ball.center = VectorXd::Constant(c.dim, 0.3);
    ball.radius = c.ratio * 0.1;
    const BallCover cover = MakeLatticeCover(ball, 0.1, lattice);
    const NearestCenterIndex index(cover, c.with_lattice ? &lattice : nullptr);
    EXPECT_EQ(index.uses_decoder(), c.with_lattice);
    std::vector<VectorXd> q = Queries(c.dim, ball.radius, kSeed + 1, kQueriesPerThread);
    for (VectorXd& x : q) x += ball.center;
    std::vector<NearestCenterResult> ref;
    for (const VectorXd& x : q) ref.push_back(index.Nearest(x));
    std::vector<int> mismatches(kThreads, 0);
    RunConcurrently([&](int t) {
      for (int i = 0; i < kQueriesPerThread; ++i) {
        const std::size_t j = static_cast<std::size_t>((i * 7 + t) % kQueriesPerThread);
        const NearestCenterResult r = index.Nearest(q[j]);
        if (r.index != ref[j].index || r.distance != ref[j].distance || r.decoded != ref[j].decoded)
          ++mismatches[static_cast<std::size_t>(t)];
      }
    });
    for (int t = 0; t < kThreads; ++t)
      EXPECT_EQ(mismatches[static_cast<std::size_t>(t)], 0) << "thread " << t;
  }
}

TEST(Concurrency, CoverConstructionAndVerificationGiveTheSingleThreadedAnswers) {
  // Each thread builds covers of a few shared lattices (centred and
  // optimised placement) and verifies one (exact in 2-D/3-D with CGAL, and
  // in 4-D, the 49 centres of D4*, by the n-D check) while the others do the
  // same.
  struct Job {
    const char* lattice;
    int dim;
    double ratio;
    LatticeCoverOptions::Placement placement;
  };
  using P = LatticeCoverOptions::Placement;
  const std::vector<Job> jobs = {{"A2*", 2, 2.35, P::kCentered},
                                 {"A2*", 2, 2.35, P::kOptimized},
                                 {"A3*", 3, 1.9, P::kOptimized},
                                 {"D4*", 4, 1.5, P::kCentered},
                                 {"E8", 8, 1.1, P::kCentered}};
  auto build = [&](const Job& j) {
    Ball ball;
    ball.center = VectorXd::Zero(j.dim);
    ball.radius = j.ratio;
    LatticeCoverOptions o;
    o.placement = j.placement;
    o.optimization_starts = 4;
    return MakeLatticeCover(ball, 1.0, Catalog::Default().Get(j.lattice), o);
  };
  auto verify = [](const BallCover& cover) {
    VerifyOptions vo;
    vo.empirical.samples = 2000;
    vo.empirical.ascent_starts = 20;
    return cover.ball.dim() <= 4 ? VerifyCover(cover, vo) : Certificate{};
  };
  std::vector<BallCover> ref_cover;
  std::vector<Certificate> ref_cert;
  for (const Job& j : jobs) {
    ref_cover.push_back(build(j));
    ref_cert.push_back(verify(ref_cover.back()));
    EXPECT_TRUE(j.dim <= 4 ? ref_cert.back().covered : true) << j.lattice;
  }
  std::vector<int> mismatches(kThreads, 0);
  RunConcurrently([&](int t) {
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      const std::size_t j = (k + static_cast<std::size_t>(t)) % jobs.size();
      const BallCover c = build(jobs[j]);
      if (!Same(c.centers, ref_cover[j].centers) ||
          !Same(c.frame.offset, ref_cover[j].frame.offset))
        ++mismatches[static_cast<std::size_t>(t)];
      if (t % 2 == 0) {
        const Certificate cert = verify(c);
        if (cert.max_gap != ref_cert[j].max_gap || cert.covered != ref_cert[j].covered ||
            !Same(cert.witness, ref_cert[j].witness))
          ++mismatches[static_cast<std::size_t>(t)];
      }
    }
  });
  for (int t = 0; t < kThreads; ++t)
    EXPECT_EQ(mismatches[static_cast<std::size_t>(t)], 0) << "thread " << t;
}

}  // namespace concurrency_test
}  // namespace spherecover
