// Copyright 2026 The spherecover Authors.
#include "spherecover/cover/shell_cover.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/lattice/spherical_code.h"

namespace spherecover {
namespace shell_cover_test {

Ball UnitBall(int n, double radius = 1.0) {
  Ball b;
  b.center = Eigen::VectorXd::Zero(n);
  b.radius = radius;
  return b;
}

// Distance from x to its nearest centre.
double NearestDistance(const BallCover& cover, const Eigen::VectorXd& x) {
  return (cover.centers.colwise() - x).colwise().norm().minCoeff();
}

// In 2-D and 3-D the exact checker (Voronoi diagram, CGAL) is an
// independent oracle: the construction's bound must be the exact gap.
TEST(ShellCoverTest, TheBoundIsTheExactGapIn2DAnd3D) {
  for (int n : {2, 3}) {
    for (double ratio : {1.01, 1.05, 1.1, 1.15, 1.2, 1.22, 1.4}) {
      const std::optional<ShellCoverDesign> plan = PlanShellCover(n, ratio);
      if (!plan) continue;
      const BallCover cover = MakeShellCover(UnitBall(n, ratio), 1.0);
      SCOPED_TRACE(std::to_string(n) + "-D, ratio " + std::to_string(ratio) + ": " + cover.method);
      EXPECT_EQ(cover.certificate.kind, CertificateKind::kShell);
      EXPECT_TRUE(cover.certificate.covered);
      EXPECT_EQ(cover.count(), plan->count());
      const Certificate exact = CertifyExact(cover);
      EXPECT_TRUE(exact.covered) << BriefReport(exact, 1.0);
      EXPECT_NEAR(exact.max_gap, cover.certificate.max_gap, 1e-9 * ratio);
    }
  }
}

// Literature values the constructions must meet, from their own proofs, not
// from the code: 4 balls cover the unit 3-ball at sqrt(8/9) (simplex) and 6
// at sqrt(2/3) (octahedron; both in the table of the best known
// 3-D coverings), and in n-D the simplex gives sqrt(1 - 1/n^2) (optimal for
// n + 1 balls) and the cross-polytope sqrt(1 - 1/n).
TEST(ShellCoverTest, SimplexAndCrossPolytopeReachTheKnownRadii) {
  EXPECT_EQ(PlanShellCover(3, 1.0 / std::sqrt(8.0 / 9.0))->count(), 4);
  EXPECT_EQ(PlanShellCover(3, 1.158)->count(), 6);  // 11 for the A3* clip
  EXPECT_EQ(PlanShellCover(3, 1.0 / std::sqrt(2.0 / 3.0))->count(), 6);
  EXPECT_EQ(PlanShellCover(24, 1.02)->count(), 48);  // ~1e8 for a lattice clip
  for (int n = 2; n <= 24; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const double simplex = std::sqrt(1.0 - 1.0 / (n * n)), cross = std::sqrt(1.0 - 1.0 / n);
    const std::optional<ShellCoverDesign> s = PlanShellCover(n, 1.0 / simplex);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->count(), n + 1);
    EXPECT_NEAR(s->gap_factor, simplex, 1e-14);
    // Just above the simplex's reach, the cross-polytope takes over.
    const std::optional<ShellCoverDesign> c = PlanShellCover(n, 1.0 / simplex * (1 + 1e-9));
    ASSERT_TRUE(c);
    EXPECT_GT(c->count(), n + 1);
    if (n >= 3) {
      const std::optional<ShellCoverDesign> x = PlanShellCover(n, 1.0 / cross);
      ASSERT_TRUE(x);
      EXPECT_EQ(x->count(), 2 * n);
      EXPECT_NEAR(x->gap_factor, cross, 1e-14);
    }
  }
}

// The minimal vectors of E6* and E7* (54 and 56, with the angles of the 72
// and 126 roots) reach past D6's and D7's roots: 1/sin theta = sqrt(8/5) and
// sqrt(3/2) (cos^2 theta = 3/8 and 1/3, docs/theory.md), without a ball at
// the centre (theta >= 45 degrees, shell_cover.h). Their covers are tight at
// the witness and pass the sampled verifier, an oracle independent of the
// angle.
TEST(ShellCoverTest, E6StarAndE7StarMinimaCoverBeyondTheDnRoots) {
  struct Case {
    int n;
    double ratio;
    const char* name;
    int count;
  };
#ifdef SPHERECOVER_INSTRUMENTED
  // The sampled verifier is some 40 times slower instrumented: one ratio per
  // code and fewer samples keep every code path (1.4 s).
  const std::vector<Case> cases = {Case{6, 1.25, "E6*-min", 54}, Case{7, 1.2, "E7*-min", 56}};
  const int samples = 1000, ascents = 10;
#else
  const std::vector<Case> cases = {Case{6, 1.25, "E6*-min", 54}, Case{6, 1.2649, "E6*-min", 54},
                                   Case{7, 1.2, "E7*-min", 56}, Case{7, 1.2247, "E7*-min", 56}};
  const int samples = 4000, ascents = 40;
#endif
  for (const Case& c : cases) {
    SCOPED_TRACE(std::to_string(c.n) + "-D, ratio " + std::to_string(c.ratio));
    const std::optional<ShellCoverDesign> plan = PlanShellCover(c.n, c.ratio);
    ASSERT_TRUE(plan);
    EXPECT_EQ(plan->name(), c.name);
    EXPECT_EQ(plan->count(), c.count);
    const BallCover cover = MakeShellCover(UnitBall(c.n, c.ratio), 1.0);
    EXPECT_EQ(cover.method, std::string("shell:") + c.name);
    EXPECT_NEAR(NearestDistance(cover, cover.certificate.witness), cover.certificate.max_gap,
                1e-12);
    EXPECT_LE(cover.certificate.max_gap, 1.0);
    VerifyOptions vo;
    vo.empirical.samples = samples;
    vo.empirical.ascent_starts = ascents;
    vo.exact_max_work = 0;  // the exact n-D check of 72 or 126 centres is beyond its budget
    const Certificate sampled = VerifyCover(cover, vo);
    EXPECT_LE(sampled.max_gap, cover.certificate.max_gap * (1 + 1e-12))
        << BriefReport(sampled, 1.0);
  }
  // Just beyond their reach no code of 6-D or 7-D covers.
  EXPECT_FALSE(PlanShellCover(6, std::sqrt(8.0 / 5.0) * (1 + 1e-9)));
  EXPECT_FALSE(PlanShellCover(7, std::sqrt(3.0 / 2.0) * (1 + 1e-9)));
}

// The codes of the Leech minimal vectors, whose angles the design bound
// certifies (lattice/spherical_design.h), reach 1/sin theta: 1.2245 in 24-D,
// 1.1180 (4600) and 1.0660 (552) in 23-D, 1.0690 in 22-D, 1.1696 in 16-D and
// 1.1282 in 12-D (docs/theory.md, "Spherical designs"), where before them
// only lattice clips of 1e4 to 4e8 centres covered. The bound is not
// attained (the witness is the deepest point known), and the sampled
// verifier finds no gap above it.
TEST(ShellCoverTest, LeechDesignCodesCoverTheHighDimensionalGap) {
  struct Reach {
    int n;
    const char* name;
    int count;
    double reach;  // 1/sqrt(1 - cos^2), cos the design bound
    double low;    // a ratio where this code is the fewest too
  };
  for (const Reach& r :
       {Reach{24, "Leech-min", 196560, 1.2244639, 1.05},
        Reach{23, "Leech-4600", 4600, 1.1180340, 1.1}, Reach{23, "Leech-552", 552, 1.0660036, 1.05},
        Reach{22, "Leech-891", 891, 1.0690450, 1.05}, Reach{16, "BW16-min", 4320, 1.1696297, 1.1},
        Reach{12, "K12-min", 756, 1.1281521, 1.1}}) {
    SCOPED_TRACE(r.name);
    for (double ratio : {r.low, r.reach * (1 - 1e-7)}) {
      const std::optional<ShellCoverDesign> plan = PlanShellCover(r.n, ratio);
      ASSERT_TRUE(plan) << ratio;
      EXPECT_EQ(plan->name(), r.name) << ratio;
      EXPECT_EQ(plan->count(), r.count);
      EXPECT_FALSE(plan->central_ball);
      EXPECT_TRUE(plan->code_angle_is_bound);
    }
    // Just beyond the reach: the next code of 23-D, nothing elsewhere.
    const std::optional<ShellCoverDesign> beyond = PlanShellCover(r.n, r.reach * (1 + 1e-7));
    if (std::string(r.name) == "Leech-552") {
      ASSERT_TRUE(beyond);
      EXPECT_EQ(beyond->name(), "Leech-4600");
    } else {
      EXPECT_FALSE(beyond);
    }
  }
  // Below them the smaller codes win: D16's 480 and D12's 264 roots reach
  // 1.069 and 1.095.
  EXPECT_EQ(PlanShellCover(16, 1.05)->name(), "D16-roots");
  EXPECT_EQ(PlanShellCover(12, 1.05)->name(), "D12-roots");
#ifdef SPHERECOVER_INSTRUMENTED
  const int samples = 500, ascents = 5;
#else
  const int samples = 4000, ascents = 40;
#endif
  for (const Reach& r :
       {Reach{22, "Leech-891", 891, 1.06, 0}, Reach{16, "BW16-min", 4320, 1.16, 0},
        Reach{23, "Leech-552", 552, 1.06, 0}, Reach{12, "K12-min", 756, 1.12, 0}}) {
    SCOPED_TRACE(r.name);
    const BallCover cover = MakeShellCover(UnitBall(r.n, r.reach), 1.0);
    EXPECT_EQ(cover.method, std::string("shell:") + r.name);
    EXPECT_EQ(cover.centers.cols(), r.count);
    EXPECT_LE(cover.certificate.max_gap, 1.0);
    EXPECT_TRUE(cover.certificate.covered);
    EXPECT_LE(NearestDistance(cover, cover.certificate.witness), cover.certificate.max_gap);
    // The report does not call the witness a point at the largest gap.
    EXPECT_FALSE(cover.certificate.witness_attains_gap);
    EXPECT_NE(BriefReport(cover.certificate, 1.0).find("the deepest point known ("),
              std::string::npos)
        << BriefReport(cover.certificate, 1.0);
    VerifyOptions vo;
    vo.empirical.samples = samples;
    vo.empirical.ascent_starts = ascents;
    vo.exact_max_work = 0;  // far beyond the exact n-D check
    const Certificate sampled = VerifyCover(cover, vo);
    EXPECT_LE(sampled.max_gap, cover.certificate.max_gap * (1 + 1e-12))
        << BriefReport(sampled, 1.0);
  }
}

// Above 3-D: the bound is attained at the witness (so it is tight), and
// the independent sampled verifier finds no larger gap.
TEST(ShellCoverTest, HigherDimensionsAreTightAndPassTheSampledVerifier) {
#ifdef SPHERECOVER_INSTRUMENTED
  // Under the sanitizers the sampled verifier is some 40 times slower (37 s
  // for the whole grid); two dimensions and two ratios keep every code path.
  const std::vector<int> dims = {4, 24};
  const std::vector<double> ratios = {1.02, 1.3};
#else
  const std::vector<int> dims = {4, 5, 8, 12, 24};
  const std::vector<double> ratios = {1.01, 1.02, 1.1, 1.3};
#endif
  for (int n : dims) {
    for (double ratio : ratios) {
      const std::optional<ShellCoverDesign> plan = PlanShellCover(n, ratio);
      // A code whose angle is a design bound is not tight at its witness
      // (LeechDesignCodesCoverTheHighDimensionalGap checks those).
      if (!plan || plan->code_angle_is_bound) continue;
      const BallCover cover = MakeShellCover(UnitBall(n, ratio), 1.0);
      SCOPED_TRACE(std::to_string(n) + "-D, ratio " + std::to_string(ratio) + ": " + cover.method);
      EXPECT_NEAR(cover.certificate.witness.norm(), ratio, 1e-12);
      EXPECT_NEAR(NearestDistance(cover, cover.certificate.witness), cover.certificate.max_gap,
                  1e-12);
      VerifyOptions vo;
      vo.empirical.samples = 4000;
      vo.empirical.ascent_starts = 40;
      const Certificate sampled = VerifyCover(cover, vo);
      EXPECT_LE(sampled.max_gap, cover.certificate.max_gap * (1 + 1e-12))
          << BriefReport(sampled, 1.0);
    }
  }
}

TEST(ShellCoverTest, EllipsoidsAndFarOffsetsStayCovered) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {  // |c| up to 1e8
    Ball ball = UnitBall(3, 1.2);
    Eigen::Matrix3d a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a(i, j) = u(rng);
    ball.P = a * a.transpose() + 0.3 * Eigen::Matrix3d::Identity();
    ball.center = Eigen::Vector3d(u(rng), u(rng), u(rng)) * std::pow(10.0, 2 * trial);
    const double eps = 1.0;
    const BallCover cover = MakeShellCover(ball, eps);
    const Certificate exact = CertifyExact(cover);
    EXPECT_TRUE(exact.covered) << "trial " << trial << ": " << BriefReport(exact, eps) << "; "
                               << cover.certificate.method;
    // The certificate's bound is never below the exact gap of the centres as stored.
    EXPECT_LE(exact.max_gap, cover.certificate.max_gap * (1 + 1e-12)) << "trial " << trial;
  }
  // Too far for eps to be resolved: refused, not certified.
  Ball far = UnitBall(3, 1e-9);
  far.center = Eigen::Vector3d(1e9, 0, 0);
  try {
    MakeShellCover(far, 0.9e-9);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("too far from the origin"), std::string::npos) << e.what();
  }
}

TEST(ShellCoverTest, BadInputAndUnreachableRatiosAreNamed) {
  EXPECT_THROW(MakeShellCover(UnitBall(3), 0.0), InvalidArgumentError);
  EXPECT_THROW(MakeShellCover(UnitBall(3), std::nan("")), InvalidArgumentError);
  EXPECT_THROW(MakeShellCover(UnitBall(3, -1.0), 1.0), InvalidArgumentError);
  EXPECT_THROW(PlanShellCover(0, 1.1), InvalidArgumentError);
  EXPECT_THROW(PlanShellCover(3, std::nan("")), InvalidArgumentError);
  ShellCoverOptions bad;
  bad.max_centres = 0;
  EXPECT_THROW(PlanShellCover(3, 1.1, bad), InvalidArgumentError);
  EXPECT_THROW(ShellGapFactor(0.0, false, nullptr), InvalidArgumentError);
  EXPECT_FALSE(PlanShellCover(8, 2.0));
  // At R/eps <= 1 the central ball alone.
  EXPECT_EQ(PlanShellCover(5, 1.0)->count(), 1);
  const BallCover one = MakeShellCover(UnitBall(5, 0.5), 1.0);
  EXPECT_EQ(one.count(), 1);
  EXPECT_EQ(one.method, "shell:centre");
  EXPECT_NEAR(one.certificate.max_gap, 0.5, 1e-15);
  EXPECT_NEAR(NearestDistance(one, one.certificate.witness), 0.5, 1e-15);
  try {
    MakeShellCover(UnitBall(8, 2.0), 1.0);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgumentError& e) {
    // E8's 240 roots reach sqrt(2).
    EXPECT_NE(std::string(e.what()).find("the largest ratio covered is 1.41421356"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("E8-roots"), std::string::npos) << e.what();
  }
}

// Plans are made from the codes' descriptions, and MakeShellCover builds
// the chosen code alone. The path that builds every code's points
// (CertifiedCodes, lattice/spherical_code.h) is the oracle: the designs
// derived here from the built codes, and the centres placed here from the
// built code's points (x = c + t u, and c with the central ball; the
// Euclidean frame is the identity, so the product is exact), must be
// ShellCoverDesigns' and MakeShellCover's bit for bit. The counts are
// checked against closed forms separately (the simplex and cross-polytope
// test above; the codes' sizes in tests/lattice/spherical_code_test.cc).
TEST(ShellCoverTest, PlansFromDescriptionsMatchTheBuiltCodes) {
  for (int n = 1; n <= 24; ++n) {
    for (std::int64_t max_centres :
         {std::int64_t{1'000'000}, std::int64_t{100}, std::int64_t{20}}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", max_centres = " + std::to_string(max_centres));
      ShellCoverOptions options;
      options.max_centres = max_centres;
      const std::vector<SphericalCode> built = CertifiedCodes(n, max_centres);
      std::vector<ShellCoverDesign> expected(1);
      expected[0].code = "centre";
      expected[0].central_ball = true;
      expected[0].gap_factor = 1.0;
      for (const SphericalCode& code : built) {
        for (bool central : {false, true}) {
          if (central && code.size() + 1 > max_centres) continue;
          ShellCoverDesign d;
          d.code = code.name;
          d.code_certificate = code.certificate;
          d.code_size = code.size();
          d.central_ball = central;
          d.gap_factor = ShellGapFactor(code.cos_angle, central, &d.shell_factor);
          expected.push_back(d);
        }
      }
      const std::vector<ShellCoverDesign> designs = ShellCoverDesigns(n, options);
      ASSERT_EQ(designs.size(), expected.size());
      for (std::size_t k = 0; k < designs.size(); ++k) {
        SCOPED_TRACE(expected[k].name());
        EXPECT_EQ(designs[k].code, expected[k].code);
        if (k > 0) {  // the central ball alone has no code, and its own line
          EXPECT_EQ(designs[k].code_certificate, expected[k].code_certificate);
        }
        EXPECT_EQ(designs[k].code_size, expected[k].code_size);
        EXPECT_EQ(designs[k].central_ball, expected[k].central_ball);
        EXPECT_EQ(designs[k].gap_factor, expected[k].gap_factor);
        EXPECT_EQ(designs[k].shell_factor, expected[k].shell_factor);
      }
      for (double ratio : {0.8, 1.02, 1.05, 1.1, 1.2, 1.42}) {
        for (double offset : {0.0, 0.37}) {
          Ball ball = UnitBall(n, ratio);
          for (int i = 0; i < n; ++i) ball.center[i] = offset * (i + 1);
          const std::optional<ShellCoverDesign> plan = PlanShellCover(ball, 1.0, options);
          if (!plan) {
            EXPECT_THROW(MakeShellCover(ball, 1.0, options), InvalidArgumentError);
            continue;
          }
          SCOPED_TRACE("ratio " + std::to_string(ratio) + ", offset " + std::to_string(offset) +
                       ": " + plan->name());
          const SphericalCode* code = nullptr;
          for (const SphericalCode& c : built) {
            if (c.name == plan->code) code = &c;
          }
          ASSERT_EQ(code == nullptr, plan->code_size == 0);
          // The 196560 centres of Leech-min once (ratio 1.1 at the origin), not
          // at every ratio: the same code path, some 40 times slower
          // instrumented.
          if (plan->code_size > 100000 && (ratio != 1.1 || offset != 0.0)) continue;
          const BallCover cover = MakeShellCover(ball, 1.0, options);
          EXPECT_EQ(cover.method, "shell:" + plan->name());
          Eigen::MatrixXd centres(n, plan->count());
          const double t = plan->shell_factor * ball.radius;
          for (int k = 0; k < plan->code_size; ++k)
            centres.col(k) = ball.center + t * code->points.col(k);
          if (plan->central_ball) centres.col(plan->count() - 1) = ball.center;
          EXPECT_TRUE(cover.centers == centres);
          const Eigen::VectorXd hole =
              code ? code->deep_hole : Eigen::VectorXd(Eigen::VectorXd::Unit(n, 0));
          EXPECT_TRUE(cover.certificate.witness == ball.center + ball.radius * hole);
          EXPECT_TRUE(cover.certificate.covered);
        }
      }
    }
  }
}

// The gap factor against a direct minimisation over the shell radius of
// the convex bound (an independent check of the case analysis).
TEST(ShellCoverTest, GapFactorIsTheMinimumOverTheShellRadius) {
  for (double c = 0.02; c <= 1.0; c += 0.02) {
    for (bool central : {false, true}) {
      double best = 1e9;
      for (int k = 0; k <= 200000; ++k) {
        const double t = 1.5 * k / 200000.0;
        const double outer = std::sqrt(std::max(0.0, t * t - 2 * t * c + 1.0));
        best = std::min(best, std::max(central ? t / (2 * c) : t, outer));
      }
      double t;
      EXPECT_NEAR(ShellGapFactor(c, central, &t), best, 1e-5)
          << "c = " << c << (central ? " with centre" : "");
    }
  }
}

}  // namespace shell_cover_test
}  // namespace spherecover
