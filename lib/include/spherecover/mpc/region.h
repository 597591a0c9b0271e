// Copyright 2026 The spherecover Authors.
/// \file
/// The set a Lipschitz constant holds on (docs/mpc.md, "Regions").
///
/// Theorem 1 needs |F(x) - F(y)| <= L |x - y| (or the one-sided bound of
/// tube.h) only for the states the true and the nominal trajectories visit;
/// an estimate of L or l (lipschitz.h) is a statement about the set it was
/// sampled on and nothing beyond it. A Region names that set, so that an
/// estimate records it and the controller can say when the state leaves it
/// (RobustCoverMpcOptions::rate_region). Four kinds:
///  - a ball B(c, r);
///  - a box [lower, upper] (axis-aligned);
///  - a tube: the points within r of a polyline p_0, ..., p_m (the nominal
///    states of a plan, for instance), i.e. the union of the capsules
///    {x : dist(x, [p_j, p_{j+1}]) <= r};
///  - the admissible points of a SphereWorld at clearance >= margin (what
///    the SphereWorld overloads of the estimators sample).
/// Balls, boxes and capsules are convex, so on each of them sup |J| is the
/// Lipschitz constant (mean-value theorem); on a tube (a union of capsules)
/// and on a world's free space it bounds |F(x) - F(y)| / |x - y| for the
/// pairs whose segment stays inside, which is what Theorem 1 uses when each
/// tube ball lies in the region.
///
/// Thread safety: a Region is immutable after construction; all members are
/// const and reentrant.
#ifndef SPHERECOVER_MPC_REGION_H_
#define SPHERECOVER_MPC_REGION_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spherecover/mpc/sphere_world.h"

namespace spherecover::mpc {

/// A set of states (header comment).
class Region {
 public:
  /// What the set is.
  enum class Kind { kBall, kBox, kTube, kWorld };

  /// B(center, radius). Throws InvalidArgumentError, naming the argument and
  /// value, unless center is non-empty and finite and radius is finite and
  /// > 0.
  static Region Ball(Eigen::VectorXd center, double radius);
  /// The box lower <= x <= upper (componentwise). Throws
  /// InvalidArgumentError unless both are non-empty, finite, of one size,
  /// and lower[i] < upper[i] for every i.
  static Region Box(Eigen::VectorXd lower, Eigen::VectorXd upper);
  /// The points within `radius` of the polyline through the columns of
  /// `points` (dim x m, m >= 1; one column gives a ball). Throws
  /// InvalidArgumentError unless points has at least one row and one
  /// column, is finite, and radius is finite and > 0.
  static Region Tube(Eigen::MatrixXd points, double radius);
  /// The admissible points of `world` at clearance >= margin
  /// (SphereWorld::Clearance). Throws InvalidArgumentError unless margin is
  /// in [0, world.workspace_radius()).
  static Region Admissible(const SphereWorld& world, double margin);

  /// What the set is, and its dimension.
  ///@{
  Kind kind() const { return kind_; }
  int dim() const { return dim_; }
  ///@}

  /// How far x lies outside the set: 0 inside, else the distance to a ball,
  /// box or tube, and margin - clearance for a world (the clearance that is
  /// missing). Throws InvalidArgumentError if x.size() != dim(); NaN if x
  /// is not finite.
  double Excess(const Eigen::VectorXd& x) const;
  /// Excess(x) <= 0.
  bool Contains(const Eigen::VectorXd& x) const { return Excess(x) <= 0.0; }
  /// How deep x lies inside: when Depth(x) >= 0 the closed ball B(x,
  /// Depth(x)) lies in the set, so B(p, R) does when Depth(p) >= R (the
  /// controller's check of a tube mouth). Exact for a ball (r - |x - c|), a
  /// box (the distance to its nearest face) and a world (clearance -
  /// margin: the clearance is the distance to the free space's boundary);
  /// for a tube r - dist(x, polyline), a lower bound (the union of the
  /// capsules can reach farther). Negative outside. Throws
  /// InvalidArgumentError if x.size() != dim(); NaN if x is not finite.
  double Depth(const Eigen::VectorXd& x) const;
  /// A point of the set near x: the nearest one for a ball, box or tube;
  /// for a world the radial pushes out of the inflated obstacles and into
  /// the shrunken workspace that the estimators' ascent uses (not always
  /// admissible when inflated obstacles touch: check Contains). Throws
  /// InvalidArgumentError if x.size() != dim().
  Eigen::VectorXd Project(const Eigen::VectorXd& x) const;
  /// `count` points of the set, deterministic per seed (portable mappings
  /// of std::mt19937_64): uniform for a ball, a box and a world (as
  /// SphereWorld::SampleAdmissible, the same points for the same seed); for
  /// a tube a point uniform on the polyline by arc length plus a point
  /// uniform in B(0, radius), which covers the tube but weights the
  /// overlaps of its capsules (at a bend) more. Throws InvalidArgumentError
  /// if count < 0 (and as SampleAdmissible for a world).
  std::vector<Eigen::VectorXd> Sample(int count, std::uint64_t seed) const;
  /// A length of the set's size: the radius of a ball, the workspace radius
  /// of a world, half the largest side of a box, the radius plus half the
  /// polyline's extent for a tube (the estimators' step scale).
  double Scale() const;

  /// "ball B((0, 0), 1.5)", "box [(-1, -1), (1, 2)]", "tube of radius 0.2
  /// around 51 points from (0, 0) to (1, 0)", or the world's "the points at
  /// clearance >= 0.02 of the world (...)".
  std::string Describe() const;

  /// The world and margin of a kWorld region (nullopt and 0 otherwise).
  ///@{
  const std::optional<SphereWorld>& world() const { return world_; }
  double margin() const { return margin_; }
  ///@}

 private:
  Region() = default;
  void CheckDim(const Eigen::VectorXd& x, const char* function) const;
  // A tube's distance from x to its polyline.
  double PolylineDistance(const Eigen::VectorXd& x) const;

  Kind kind_ = Kind::kBall;
  int dim_ = 0;
  // Ball: centre a_, radius_. Box: lower a_, upper b_. Tube: points_,
  // radius_. World: world_, margin_.
  Eigen::VectorXd a_, b_;
  double radius_ = 0.0;
  Eigen::MatrixXd points_;
  std::optional<SphereWorld> world_;
  double margin_ = 0.0;
};

/// "ball", "box", "tube" or "world"; "?" for an invalid value.
const char* ToString(Region::Kind kind);

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_REGION_H_
