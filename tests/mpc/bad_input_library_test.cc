// Copyright 2026 The spherecover Authors.
//
// Bad arguments to the public entry points (issue 6; docs/reliability.md): each
// row calls one function with one bad argument and expects the documented
// exception type (CONTRIBUTING.md, "Errors": InvalidArgumentError, derived from
// std::invalid_argument) with a message that matches a regular expression
// naming the argument and the value. Nothing may crash or abort, and a huge
// request must fail fast (each row is timed against kFailFastSeconds).
//
// To add a row: {"what", [] { call(); }, R"(regex)"} in the table of its
// module. This file lives in tests/mpc because mpc links every module.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/core/rational.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/nearest_center.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/table.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/system.h"
#include "spherecover/mpc/tube.h"

namespace spherecover {
namespace bad_input_library_test {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFailFastSeconds = 30.0;  // sanitizer builds are 3-5x slower

struct Row {
  const char* what;
  std::function<void()> call;
  const char* message;  // regex
};

Ball UnitBall(int n, double radius = 1.0) {
  Ball b;
  b.center = VectorXd::Zero(n);
  b.radius = radius;
  return b;
}

BallCover SmallCover() { return MakeLatticeCover(UnitBall(2), 0.6, Catalog::Default().Get("A2*")); }

MatrixXd Gram(std::initializer_list<std::initializer_list<double>> rows) {
  MatrixXd m(static_cast<Eigen::Index>(rows.size()),
             static_cast<Eigen::Index>(rows.begin()->size()));
  int i = 0;
  for (const auto& r : rows) {
    int j = 0;
    for (double v : r) m(i, j++) = v;
    ++i;
  }
  return m;
}

RationalMatrix ExactGram(std::initializer_list<std::initializer_list<long long>> rows) {
  RationalMatrix m(static_cast<int>(rows.size()), static_cast<int>(rows.begin()->size()));
  int i = 0;
  for (const auto& r : rows) {
    int j = 0;
    for (long long v : r) m(i, j++) = Rational(v);
    ++i;
  }
  return m;
}

const std::vector<Row>& LatticeRows() {
  static const std::vector<Row> rows = {
      {"Lattice: empty gram", [] { Lattice("x", MatrixXd(0, 0)); }, R"(lattice 'x'.*gram.*0x0)"},
      {"Lattice: non-square gram", [] { Lattice("x", MatrixXd::Identity(2, 3)); }, R"(gram.*2x3)"},
      {"Lattice: NaN entry",
       [] {
         Lattice("x", Gram({{1, kNaN}, {kNaN, 1}}));
       },
       R"(gram\[0\]\[1\].*nan)"},
      {"Lattice: inf entry",
       [] {
         Lattice("x", Gram({{kInf, 0}, {0, 1}}));
       },
       R"(gram\[0\]\[0\].*inf)"},
      {"Lattice: not symmetric",
       [] {
         Lattice("x", Gram({{2, 1}, {0, 2}}));
       },
       R"(gram is not symmetric.*gram\[0\]\[1\] = 1 but gram\[1\]\[0\] = 0)"},
      {"Lattice: not positive definite",
       [] {
         Lattice("x", Gram({{1, 2}, {2, 1}}));
       },
       R"(gram is not positive definite.*pivot 1.*-3)"},
      {"Lattice: negative diagonal",
       [] {
         Lattice("x", Gram({{-1, 0}, {0, 1}}));
       },
       R"(not positive definite.*pivot 0.*-1)"},
      {"Lattice: singular",
       [] {
         Lattice("x", Gram({{1, 1}, {1, 1}}));
       },
       R"(not positive definite.*pivot 1.*0)"},
      {"Lattice: exact, not symmetric",
       [] {
         Lattice("x", ExactGram({{2, 1}, {0, 2}}));
       },
       R"(not symmetric.*gram\[0\]\[1\] = 1 but gram\[1\]\[0\] = 0)"},
      {"Lattice: exact, not positive definite",
       [] {
         Lattice("x", ExactGram({{1, 2}, {2, 1}}));
       },
       R"(not positive definite.*pivot 1.*-3)"},
      {"Catalog::Get: unknown", [] { Catalog::Default().Get("NoSuchLattice"); },
       R"(NoSuchLattice)"},
      {"Catalog::Get: empty", [] { Catalog::Default().Get(""); }, R"('')"},
      {"Catalog::Resolve: wrong dim", [] { Catalog::Default().Resolve("E8", 2); },
       R"('E8'.*dimension 8.*2)"},
      {"Catalog::BestCovering: 0", [] { Catalog::Default().BestCovering(0); }, R"(n = 0)"},
      {"Catalog::BestCovering: 25", [] { Catalog::Default().BestCovering(25); }, R"(n = 25)"},
      {"BestKnownCoveringRecord: -1", [] { BestKnownCoveringRecord(-1); }, R"(n = -1)"},
      {"MakeZn(0)", [] { MakeZn(0); }, R"(0)"},
      {"MakeDn(1)", [] { MakeDn(1); }, R"(1)"},
      {"MakeCoxeter(5, 4)", [] { MakeCoxeter(5, 4); }, R"(4)"},
      {"MakeZnDecoder(0)", [] { MakeZnDecoder(0); }, R"(MakeZnDecoder.*n is 0)"},
      {"MakeDnDecoder(1)", [] { MakeDnDecoder(1); }, R"(MakeDnDecoder.*n is 1)"},
      {"Closest: wrong size", [] { MakeE8Decoder()->Closest(VectorXd::Zero(3)); }, R"(3)"},
      {"Closest: NaN", [] { MakeE8Decoder()->Closest(VectorXd::Constant(8, kNaN)); }, R"(nan)"},
      {"Closest: 2^47",
       [] { MakeZnDecoder(2)->Closest(VectorXd::Constant(2, std::ldexp(1.0, 47))); },
       R"(1\.40737e\+14|140737488355328)"},
      {"LllReduce: NaN",
       [] {
         LllReduce(Gram({{1, kNaN}, {kNaN, 1}}));
       },
       R"(nan|NaN)"},
      {"LllReduce: delta 0.1", [] { LllReduce(MatrixXd::Identity(2, 2), 0.1); }, R"(delta.*0\.1)"},
      {"ShortVectors: negative norm", [] { ShortVectors(MakeZn(2), -1.0); }, R"(-1)"},
      {"ShortVectors: too many",
       [] {
         ShortVectorOptions o;
         o.max_vectors = 10;
         ShortVectors(MakeZn(4), 3.0, o);
       },
       R"(max_vectors = 10|10)"},
  };
  return rows;
}

const std::vector<Row>& CoverRows() {
  static const std::vector<Row> rows = {
      {"Ball: NaN radius", [] { UnitBall(2, kNaN).Validate(); }, R"(radius = nan)"},
      {"Ball: zero radius", [] { UnitBall(2, 0.0).Validate(); }, R"(radius = 0)"},
      {"Ball: empty centre",
       [] {
         Ball b;
         b.radius = 1;
         b.Validate();
       },
       R"(center.*0)"},
      {"MakeLatticeCover: eps NaN", [] { MakeLatticeCover(UnitBall(2), kNaN, best_covering(2)); },
       R"(eps = nan)"},
      {"MakeLatticeCover: eps 0", [] { MakeLatticeCover(UnitBall(2), 0.0, best_covering(2)); },
       R"(eps = 0)"},
      {"MakeLatticeCover: eps -1", [] { MakeLatticeCover(UnitBall(2), -1.0, best_covering(2)); },
       R"(eps = -1)"},
      {"MakeLatticeCover: eps inf", [] { MakeLatticeCover(UnitBall(2), kInf, best_covering(2)); },
       R"(eps = inf)"},
      {"MakeLatticeCover: radius -1",
       [] { MakeLatticeCover(UnitBall(2, -1.0), 0.5, best_covering(2)); }, R"(radius = -1)"},
      {"MakeLatticeCover: centre inf",
       [] {
         Ball b = UnitBall(2);
         b.center[1] = kInf;
         MakeLatticeCover(b, 0.5, best_covering(2));
       },
       R"(center\[1\] = inf)"},
      {"MakeLatticeCover: dimension mismatch",
       [] { MakeLatticeCover(UnitBall(3), 0.5, best_covering(2)); },
       R"(ball dimension 3.*dimension 2)"},
      {"MakeLatticeCover: max_points 0",
       [] {
         LatticeCoverOptions o;
         o.max_points = 0;
         MakeLatticeCover(UnitBall(2), 0.5, best_covering(2), o);
       },
       R"(max_points = 0)"},
      {"MakeLatticeCover: optimization_starts -1",
       [] {
         LatticeCoverOptions o;
         o.optimization_starts = -1;
         MakeLatticeCover(UnitBall(2), 0.5, best_covering(2), o);
       },
       R"(optimization_starts = -1)"},
      {"MakeLatticeCover: 24-D, R/eps = 1000 (fails fast)",
       [] { MakeLatticeCover(UnitBall(24, 1000.0), 1.0, best_covering(24)); },
       R"(about [0-9.e+]+ centres.*max_points = 5000000)"},
      {"MakeLatticeCover: 12-D, R/eps = 1e12 (fails fast)",
       [] { MakeLatticeCover(UnitBall(12, 1e6), 1e-6, best_covering(12)); },
       R"(about [0-9.e+]+ centres.*max_points)"},
      {"CountLatticeCover: eps NaN", [] { CountLatticeCover(UnitBall(2), kNaN, best_covering(2)); },
       R"(eps = nan)"},
      {"NearestCenterIndex: no centres",
       [] {
         BallCover c = SmallCover();
         c.centers.resize(2, 0);
         NearestCenterIndex index(c);
       },
       R"(centres|centers)"},
      {"NearestCenterIndex::Nearest: NaN",
       [] {
         const BallCover c = SmallCover();
         NearestCenterIndex(c, &Catalog::Default().Get("A2*")).Nearest(VectorXd::Constant(2, kNaN));
       },
       R"(nan|finite)"},
      {"NearestCenterIndex::Nearest: wrong size",
       [] { NearestCenterIndex(SmallCover()).Nearest(VectorXd::Zero(3)); }, R"(3)"},
      {"VerifyCover: eps 0",
       [] {
         BallCover c = SmallCover();
         c.eps = 0;
         VerifyCover(c);
       },
       R"(eps = 0)"},
      {"VerifyCover: centres of another dimension",
       [] {
         BallCover c = SmallCover();
         c.centers = MatrixXd::Zero(3, 2);
         VerifyCover(c);
       },
       R"(3)"},
      {"CertifyEmpirical: samples 0",
       [] {
         EmpiricalOptions o;
         o.samples = 0;
         CertifyEmpirical(SmallCover(), o);
       },
       R"(samples = 0)"},
      {"MinimalCoveringRadius: dim 0", [] { MinimalCoveringRadius(0, 3); }, R"(dim = 0)"},
      {"MinimalCoveringRadius: count 0", [] { MinimalCoveringRadius(2, 0); }, R"(count = 0)"},
      {"MinimalCoveringRadius: starts 0",
       [] {
         RefineOptions o;
         o.starts = 0;
         MinimalCoveringRadius(2, 3, o);
       },
       R"(starts = 0)"},
      {"FewerBalls: eps NaN", [] { FewerBalls(UnitBall(2), kNaN, best_covering(2)); },
       R"(eps = nan)"},
      {"FewerBalls: wrong lattice dimension",
       [] { FewerBalls(UnitBall(2), 0.5, best_covering(3)); }, R"(dimension)"},
      {"ComputeCoveringTableRow: dim 0", [] { ComputeCoveringTableRow(0, 2.0); }, R"(dim = 0)"},
      {"ComputeCoveringTableRow: dim 25", [] { ComputeCoveringTableRow(25, 2.0); }, R"(dim = 25)"},
      {"ComputeCoveringTableRow: ratio NaN", [] { ComputeCoveringTableRow(2, kNaN); },
       R"(ratio.*nan)"},
      {"ComputeCoveringTableRow: ratio 1e7", [] { ComputeCoveringTableRow(2, 1e7); },
       R"(ratio.*1e\+07)"},
      {"ComputeCoveringTableRow: work_budget 0",
       [] {
         CoveringTableOptions o;
         o.work_budget = 0;
         ComputeCoveringTableRow(2, 2.0, o);
       },
       R"(work_budget = 0)"},
  };
  return rows;
}

// xdot = u in 2-D with u = -x.
struct Integrator {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    (void)x;
    for (int i = 0; i < 2; ++i) xdot[i] = u[i];
  }
};
struct Stabilise {
  template <typename T>
  void operator()(const T* x, T* u) const {
    for (int i = 0; i < 2; ++i) u[i] = -x[i];
  }
};

void MakeMpc(const std::function<void(mpc::RobustCoverMpcOptions&)>& edit) {
  const mpc::System sys = mpc::MakeFixedAutoDiffSystem<2, 2>("integrator", Integrator{}, 0.1);
  mpc::FeedbackPolicy policy(sys, mpc::MakeFixedAutoDiffMap<2, 2>(Stabilise{}), 0.01);
  mpc::RobustCoverMpcOptions o;
  o.delta = 0.1;
  o.eps = 0.05;
  o.lipschitz = 1.0;
  edit(o);
  mpc::RobustCoverMpc controller(policy, o);
}

const std::vector<Row>& MpcRows() {
  using namespace mpc;
  static const std::vector<Row> rows = {
      {"TubeRadius: eps NaN", [] { TubeRadius(kNaN, 0.1, 1, 1); }, R"(eps = nan)"},
      {"TubeRadius: mu -1", [] { TubeRadius(0.1, -1, 1, 1); }, R"(mu = -1)"},
      {"TubeRadius: L inf", [] { TubeRadius(0.1, 0.1, kInf, 1); }, R"(L = inf)"},
      {"TubeRadius: t -1", [] { TubeRadius(0.1, 0.1, 1, -1); }, R"(t = -1)"},
      {"SteadyStateBound: delta 0", [] { SteadyStateBound(0.1, 0.1, 1, 0); }, R"(delta = 0)"},
      {"UncoveredRadius: k -1", [] { UncoveredRadius(0.1, 0.1, 1, 0.1, -1); }, R"(k = -1)"},
      {"RobustCoverMpc: eps 0", [] { MakeMpc([](RobustCoverMpcOptions& o) { o.eps = 0; }); },
       R"(eps.*0)"},
      {"RobustCoverMpc: eps NaN", [] { MakeMpc([](RobustCoverMpcOptions& o) { o.eps = kNaN; }); },
       R"(eps.*nan)"},
      {"RobustCoverMpc: delta -1", [] { MakeMpc([](RobustCoverMpcOptions& o) { o.delta = -1; }); },
       R"(delta.*-1)"},
      {"RobustCoverMpc: lipschitz NaN",
       [] { MakeMpc([](RobustCoverMpcOptions& o) { o.lipschitz = kNaN; }); }, R"(lipschitz.*nan)"},
      {"RobustCoverMpc: horizon < delta",
       [] { MakeMpc([](RobustCoverMpcOptions& o) { o.horizon = 0.05; }); }, R"(horizon.*0\.05)"},
      {"RobustCoverMpc: threads -1",
       [] { MakeMpc([](RobustCoverMpcOptions& o) { o.threads = -1; }); }, R"(threads.*-1)"},
      {"RobustCoverMpc: lipschitz_kind",
       [] { MakeMpc([](RobustCoverMpcOptions& o) { o.lipschitz_kind = "x"; }); },
       R"(lipschitz_kind = 'x')"},
      {"System: state_dim 0",
       [] {
         System("s", 0, 1, DifferentiableMap{1, 0, nullptr}, 0.1);
       },
       R"(0)"},
      {"System: mu NaN", [] { MakeFixedAutoDiffSystem<2, 2>("s", Integrator{}, kNaN); },
       R"(mu.*nan)"},
      {"RandomAdmissiblePerturbation: dim 0", [] { RandomAdmissiblePerturbation(0, 0.1, 1, 1); },
       R"(dim.*0)"},
      {"RandomAdmissiblePerturbation: mu -1", [] { RandomAdmissiblePerturbation(2, -1, 1, 1); },
       R"(mu.*-1)"},
      {"PaperPerturbation: x0 NaN", [] { PaperPerturbation(VectorXd::Constant(2, kNaN)); },
       R"(x0|nan)"},
      {"FeedbackPolicy: step 0",
       [] {
         FeedbackPolicy p(MakeFixedAutoDiffSystem<2, 2>("s", Integrator{}, 0.1),
                          MakeFixedAutoDiffMap<2, 2>(Stabilise{}), 0.0);
       },
       R"(step.*0)"},
  };
  return rows;
}

void CheckRows(const char* module, const std::vector<Row>& rows, int* total) {
  for (const Row& row : rows) {
    SCOPED_TRACE(row.what);
    const auto t0 = std::chrono::steady_clock::now();
    std::string message;
    bool typed = false;
    try {
      row.call();
      ADD_FAILURE() << "no exception";
      continue;
    } catch (const InvalidArgumentError& e) {
      typed = true;
      message = e.what();
    } catch (const std::exception& e) {
      message = e.what();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(typed) << "not an InvalidArgumentError: " << message;
    EXPECT_TRUE(std::regex_search(message, std::regex(row.message)))
        << "'" << message << "' does not match /" << row.message << "/";
    EXPECT_EQ(message.find('\n'), std::string::npos) << "more than one line: " << message;
    EXPECT_LT(seconds, kFailFastSeconds) << "did not fail fast";
    ++*total;
  }
  std::printf("[bad input] library %-8s %zu rows\n", module, rows.size());
}

TEST(BadInputLibrary, PublicEntryPointsThrowTheDocumentedErrorNamingTheArgument) {
  int total = 0;
  CheckRows("lattice", LatticeRows(), &total);
  CheckRows("cover", CoverRows(), &total);
  CheckRows("mpc", MpcRows(), &total);
  std::printf("[bad input] library: %d rows\n", total);
}

}  // namespace bad_input_library_test
}  // namespace spherecover
