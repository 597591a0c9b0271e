// Copyright 2026 The spherecover Authors.
// The general form of CheckRobustClf (clf.h, ClfSampledSet): the robust CLF
// condition (10) over a set given by a membership predicate and a sampler.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "mpc/test_maps.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/clf.h"
#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {
namespace clf_sampled_set_test {

using test_maps::BoxedIntegrator;  // xdot = u, |u_j| <= 1, mu = 0.1
using test_maps::SquaredNorm;      // V = |x|^2

// q(x, u) = 0.1, a map of (x, u).
DifferentiableMap ConstantCost() {
  DifferentiableMap q;
  q.in_dim = 4;
  q.out_dim = 1;
  q.eval = [](const double* /*in*/, double* out, double* jac) {
    out[0] = 0.1;
    if (jac)
      for (int i = 0; i < 4; ++i) jac[i] = 0.0;
  };
  return q;
}

// With V = |x|^2, q = 0.1, |u_j| <= 1 and mu = 0.1,
//   c(x) = -2 |x|_1 + 0.2 |x| + 0.1 <= 0.1 - 1.8 |x|   (|x|_1 >= |x|),
// with equality at x = 0: (10) fails at the origin (c = 0.1) and holds
// wherever |x| > 1 / 18.
//
// The set: the disk B((0.3, 0), 1) without the ball B((0.8, 0), 0.2) and,
// if `hole` > 0, without B(0, hole). Not a box; the origin is inside unless
// it is cut out.
ClfSampledSet DiskWithHoles(double hole) {
  ClfSampledSet set;
  set.contains = [hole](const Eigen::VectorXd& x) {
    return (x - Eigen::Vector2d(0.3, 0.0)).norm() <= 1.0 &&
           (x - Eigen::Vector2d(0.8, 0.0)).norm() > 0.2 && x.norm() > hole;
  };
  set.sample = [contains = set.contains](int count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<Eigen::VectorXd> points;
    while (static_cast<int>(points.size()) < count) {
      Eigen::VectorXd x = Eigen::Vector2d(0.3 + unit(rng), unit(rng));
      if (contains(x)) points.push_back(x);
    }
    return points;
  };
  set.scale = 1.0;
  return set;
}

TEST(RobustClfSampledSet, HoldsWhereTheOriginIsCutOut) {
  const System sys = BoxedIntegrator();
  const ClfSampledSet set = DiskWithHoles(0.1);  // 0.1 > 1/18
  ClfCheckOptions o;
  o.samples = 2000;
  o.seed = 7;
  o.margin = 123.0;  // ignored by the general form
  std::vector<Eigen::VectorXd> visited;
  std::vector<double> values;
  const ClfCheck r = CheckRobustClf(sys, SquaredNorm(), ConstantCost(), set, o,
                                    [&](const Eigen::VectorXd& x, double c) {
                                      visited.push_back(x);
                                      values.push_back(c);
                                    });
  EXPECT_EQ(r.kind, "empirical");
  EXPECT_TRUE(r.holds) << r.BriefReport();
  EXPECT_EQ(r.failing, 0);
  EXPECT_EQ(r.samples, 2000);
  EXPECT_EQ(r.seed, 7u);
  EXPECT_EQ(r.rejected_excluded, 0);
  EXPECT_GT(r.ascent_evaluations, 0);
  // The bound 0.1 - 1.8 |x| at the worst state, and the ascent stayed in
  // the set, climbing to the hole's rim: the sup over the set is
  // -0.2 + 0.02 + 0.1 = -0.08, at |x| = 0.1 on an axis (|x|_1 = |x|).
  ASSERT_EQ(r.worst_state.size(), 2);
  EXPECT_TRUE(set.contains(r.worst_state)) << r.worst_state.transpose();
  EXPECT_LE(r.worst, 0.1 - 1.8 * r.worst_state.norm() + 1e-12);
  EXPECT_LE(r.worst, -0.08 + 1e-12) << r.BriefReport();
  EXPECT_GT(r.worst, -0.08 - 1e-3) << r.BriefReport();
  EXPECT_NEAR(r.worst_state.norm(), 0.1, 1e-3) << r.BriefReport();
  // visit saw the samples, in order, with their c(x).
  ASSERT_EQ(visited.size(), 2000u);
  EXPECT_EQ(visited, set.sample(2000, 7));
  for (std::size_t i = 0; i < visited.size(); i += 97)
    EXPECT_EQ(values[i], RobustClfValue(sys, SquaredNorm(), ConstantCost(), visited[i]));
}

TEST(RobustClfSampledSet, FailsAtTheOriginInsideTheSet) {
  const System sys = BoxedIntegrator();
  const ClfSampledSet set = DiskWithHoles(0.0);
  ClfCheckOptions o;
  o.samples = 2000;
  o.seed = 7;
  const ClfCheck r = CheckRobustClf(sys, SquaredNorm(), ConstantCost(), set, o);
  EXPECT_EQ(r.kind, "empirical");
  EXPECT_FALSE(r.holds) << r.BriefReport();
  // The ascent climbs to the origin, where c = 0.1 is the supremum.
  EXPECT_LE(r.worst, 0.1 + 1e-15);
  EXPECT_GT(r.worst, 0.1 - 1e-4) << r.BriefReport();
  EXPECT_LT(r.worst_state.norm(), 1e-4) << r.BriefReport();
  // Every failing sample has |x| < 1/18.
  ASSERT_GT(r.failing, 0);
  EXPECT_LT(r.failing_centroid.norm() + r.failing_radius, 2.0 / 18) << r.BriefReport();
  EXPECT_LE(r.failing_upper.cwiseAbs().maxCoeff(), 1.0 / 18);
  EXPECT_LE(r.failing_lower.cwiseAbs().maxCoeff(), 1.0 / 18);
  // Without the ascent only the samples count: a lower value, not above
  // the one with it.
  o.ascent_starts = 0;
  const ClfCheck sampled = CheckRobustClf(sys, SquaredNorm(), ConstantCost(), set, o);
  EXPECT_EQ(sampled.ascent_evaluations, 0);
  EXPECT_EQ(sampled.failing, r.failing);
  EXPECT_LT(sampled.worst, r.worst);
}

TEST(RobustClfSampledSet, TheSphereWorldFormIsTheGeneralOne) {
  // The SphereWorld form equals the general one given its set and sampler.
  const SphereWorld w(Eigen::Vector2d::Zero(), 1.0, {Sphere{Eigen::Vector2d(0.5, 0.0), 0.2}});
  const System sys = BoxedIntegrator();
  ClfCheckOptions o;
  o.samples = 500;
  o.seed = 3;
  o.margin = 0.05;
  const ClfCheck a = CheckRobustClf(sys, SquaredNorm(), ConstantCost(), w, o);
  ClfSampledSet set;
  set.contains = [&](const Eigen::VectorXd& x) { return w.Clearance(x).distance >= o.margin; };
  set.sample = [&](int count, std::uint64_t seed) {
    return w.SampleAdmissible(count, o.margin, seed);
  };
  set.scale = w.workspace_radius();
  const ClfCheck b = CheckRobustClf(sys, SquaredNorm(), ConstantCost(), set, o);
  EXPECT_EQ(a.worst, b.worst);
  EXPECT_EQ(a.worst_state, b.worst_state);
  EXPECT_EQ(a.failing, b.failing);
  EXPECT_EQ(a.ascent_evaluations, b.ascent_evaluations);
  EXPECT_FALSE(a.holds);
}

TEST(RobustClfSampledSet, RejectsBadSets) {
  const System sys = BoxedIntegrator();
  ClfCheckOptions o;
  o.samples = 10;
  auto message = [&](const ClfSampledSet& set) {
    try {
      CheckRobustClf(sys, SquaredNorm(), ConstantCost(), set, o);
    } catch (const InvalidArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  ClfSampledSet set = DiskWithHoles(0.0);
  set.contains = nullptr;
  EXPECT_NE(message(set).find("contains empty"), std::string::npos) << message(set);
  set = DiskWithHoles(0.0);
  set.scale = 0.0;
  EXPECT_NE(message(set).find("scale 0"), std::string::npos) << message(set);
  set = DiskWithHoles(0.0);
  set.sample = [](int count, std::uint64_t) {
    return std::vector<Eigen::VectorXd>(static_cast<std::size_t>(count - 1),
                                        Eigen::Vector2d::Zero());
  };
  EXPECT_NE(message(set).find("gave 9 points"), std::string::npos) << message(set);
  set.sample = [](int count, std::uint64_t) {
    return std::vector<Eigen::VectorXd>(static_cast<std::size_t>(count), Eigen::Vector2d(5.0, 5.0));
  };
  EXPECT_NE(message(set).find("sample 0"), std::string::npos) << message(set);
  set = DiskWithHoles(0.0);
  o.samples = 0;
  EXPECT_NE(message(set).find("samples = 0"), std::string::npos) << message(set);
}

}  // namespace clf_sampled_set_test
}  // namespace spherecover::mpc
