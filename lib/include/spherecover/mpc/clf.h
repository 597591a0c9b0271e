// Copyright 2026 The spherecover Authors.
/// \file
/// The robust control-Lyapunov condition, Assumption 2 and (10) of the
/// paper (Sec. IV), checked numerically.
///
/// (10) asks that for every state x of the set considered there is an input
/// u (here: in the System's input box) such that for every uncertainty
/// |g| <= mu (6)
///   dV/dx(x) (f(x, u) + g) + q(x, u) <= 0.
/// The inner maximum over the Euclidean ball |g| <= mu has the closed form
/// mu |grad V(x)| (attained at g = mu grad V / |grad V|), so (10) holds at x
/// iff
///   c(x) = min_{u in box} [ grad V(x)' f(x, u) + q(x, u) ] + mu |grad V(x)| <= 0.
/// The check estimates sup_x c(x) over the sampled set.
///
/// The minimum over u (the general case). h(u) = grad V' f(x, u) + q(x, u)
/// is minimised over the box by projected gradient descent with Armijo
/// backtracking, its gradient B' grad V + dq/du from the exact Jacobian
/// B = df/du of the System and of q. Two starts: the box point that
/// minimises the linearisation of h at u = 0 (each component at the bound
/// opposite to the sign of its coefficient, 0 where the coefficient is 0 or
/// the bound is infinite) and the box point nearest 0. When f is affine in u
/// and q does not depend on u, h is linear and the first start is its exact
/// minimiser (the projected gradient is then 0 and no step is taken). For
/// the paper's single integrator f = u with the box |u_j| <= u_max this is
/// the closed form c = -u_max |grad V|_1 + mu |grad V| + q(x); without
/// bounds c = -inf wherever grad V != 0 (and q(x) where grad V = 0). When h is
/// convex in u (f affine, q convex in u) the descent converges to the global
/// minimum; otherwise it finds a local one, so the reported c(x) is an
/// upper estimate of the true minimum (conservative for the check). If an
/// unbounded input component lets h decrease without bound (|u| > 1e12 or
/// h < -1e300), c(x) = -inf: the condition holds there.
///
/// The set. Points of world.SampleAdmissible(samples, margin, seed) outside
/// the excluded balls (the paper's Sec. II-A excludes neighbourhoods of the
/// isolated points where grad V = 0, x != goal: the saddles of a navigation
/// function). Then a local ascent of c from the `ascent_starts` worst
/// samples (projected by rejection: a step that leaves the set is halved)
/// searches adversarially for the worst state. The general form of
/// CheckRobustClf takes any set as a membership predicate and a sampler
/// (ClfSampledSet), e.g. a product of positions in a SphereWorld and a box
/// of headings or velocities when the state has more coordinates than the
/// obstacles constrain; the SphereWorld form is that one with the set above.
///
/// What the result means. `worst` is the largest c found: a LOWER bound on
/// sup c over the set (sampling and ascent can miss the worst point). The
/// result is therefore labelled "empirical": worst <= 0 is evidence, not a
/// proof, that (10) holds; worst > 0 is a proof (up to rounding) that it
/// fails at `worst_state`. The failing samples' extent (their bounding box,
/// centroid and radius) shows where.
///
/// Thread safety: the functions are reentrant; each call evaluates the maps
/// from the calling thread only.
#ifndef SPHERECOVER_MPC_CLF_H_
#define SPHERECOVER_MPC_CLF_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/system.h"

namespace spherecover::mpc {

/// The sampled set and the effort of CheckRobustClf. The general form
/// (ClfSampledSet) uses samples, seed, ascent_*, input_iterations and
/// tolerance; margin and excluded belong to the SphereWorld form (the
/// general form's set.contains stands for them) and are ignored there.
struct ClfCheckOptions {
  /// Random admissible samples (world.SampleAdmissible). 4000 resolve the
  /// saddle neighbourhood of the paper's world (a few hundred failing
  /// samples) in about a millisecond per thousand.
  int samples = 4000;
  /// Seed of the sampling (SampleAdmissible); the same seed gives the same
  /// result.
  std::uint64_t seed = 1;
  /// Clearance from the free-space boundary of the sampled set, >= 0 and
  /// < the workspace radius. grad phi is finite up to the boundary, so 0
  /// works for the navigation function.
  double margin = 0.0;
  /// Balls removed from the set (the neighbourhoods of the critical points
  /// that Sec. II-A excludes). Each of the world's dimension, radius > 0.
  std::vector<Sphere> excluded;
  /// Local ascent of c from this many of the worst samples (>= 0), each with
  /// at most ascent_iterations steps (>= 0) of central-difference gradient
  /// ascent (2 n + 1 evaluations of c per step).
  ///@{
  int ascent_starts = 8;
  int ascent_iterations = 100;
  ///@}
  /// Projected-gradient iterations of the inner minimisation over u (>= 1).
  int input_iterations = 200;
  /// c(x) > tolerance counts as a failure (>= 0). 0: strict (10).
  double tolerance = 0.0;
  /// True if every field is in the range its comment states, for this world
  /// (margin below its workspace radius, excluded balls of its dimension);
  /// otherwise false, with the field, value and rule in *why (if not null).
  bool IsValid(const SphereWorld& world, std::string* why) const;
};

/// The result of CheckRobustClf: the largest c(x) found, where, and the
/// extent of the failing samples (an empirical check; header comment).
struct ClfCheck {
  /// Always "empirical" (see the header comment).
  std::string kind = "empirical";
  /// The largest c(x) found and where; the input attaining the inner
  /// minimum there.
  ///@{
  double worst = 0.0;
  Eigen::VectorXd worst_state;
  Eigen::VectorXd worst_input;
  ///@}
  /// worst <= tolerance.
  bool holds = false;
  /// Random samples evaluated (after exclusion), their seed, and the extra
  /// evaluations of c made by the ascent.
  std::int64_t samples = 0;
  std::int64_t rejected_excluded = 0;   ///< draws that fell in an excluded ball
  std::uint64_t seed = 0;               ///< options.seed
  std::int64_t ascent_evaluations = 0;  ///< evaluations of c by the ascent
  /// Samples with c > tolerance, their bounding box (componentwise min and
  /// max), centroid and largest distance from the centroid. Empty vectors
  /// and radius 0 when no sample fails.
  ///@{
  std::int64_t failing = 0;
  Eigen::VectorXd failing_lower;
  Eigen::VectorXd failing_upper;
  Eigen::VectorXd failing_centroid;
  double failing_radius = 0.0;
  ///@}
  /// How the inner minimum was computed, in words.
  std::string method;
  /// "robust CLF (10) fails (empirical): worst 0.123 at (0.32, 0.48), 4000
  ///  samples (seed 1), 212 failing within 0.05 of (0.31, 0.47)".
  std::string BriefReport() const;
};

/// c(x) of the header comment at one state, with the minimising input in
/// *u_out (if not null). V: R^n -> R (its 1 x n Jacobian is grad V'), e.g.
/// NavigationFunctionMap; q: R^(n+m) -> R of (x, u) concatenated, q >= 0;
/// an empty q (no eval) means q = 0. Throws InvalidArgumentError if V is
/// not R^n -> R with n = system.state_dim(), q is set and not
/// R^(n+m) -> R, x has the wrong size, or input_iterations < 1.
double RobustClfValue(const System& system, const DifferentiableMap& V, const DifferentiableMap& q,
                      const Eigen::VectorXd& x, Eigen::VectorXd* u_out = nullptr,
                      int input_iterations = 200);

/// q(x, u) = weight * W(x) as a map R^(n+m) -> R of (x, u), for a state
/// cost W: R^n -> R (e.g. NavigationFunctionMap): the running cost of (10)
/// when the input is not penalised. Throws InvalidArgumentError if W is not
/// R^n -> R, input_dim < 0, or weight is not finite and >= 0.
DifferentiableMap StateOnlyCost(DifferentiableMap W, int input_dim, double weight);

/// The empirical check of (10) over the sampled set (header comment), with
/// mu = system.mu(): the general form above with the set
/// {x : world.Clearance(x).distance >= options.margin, outside
/// options.excluded}, sampled by SampleAdmissible in batches (seeds
/// options.seed + b * 0x9E3779B97F4A7C15, excluded draws counted in
/// rejected_excluded), and scale = world.workspace_radius(). Throws InvalidArgumentError as
/// RobustClfValue, if world.dim() != system.state_dim(), or if the options are invalid. If every
/// draw falls in an excluded ball SampleAdmissible's own limit applies (1000 * samples + 10^6 draws
/// per batch).
ClfCheck CheckRobustClf(const System& system, const DifferentiableMap& V,
                        const DifferentiableMap& q, const SphereWorld& world,
                        const ClfCheckOptions& options = {});

/// The set of the general form of CheckRobustClf: the states over which
/// (10) is checked, as a membership predicate and a sampler.
struct ClfSampledSet {
  /// True iff x (of the state dimension) is in the set. The ascent never
  /// leaves it: a central difference needs x +- h e_k inside (otherwise
  /// that start stops), and a step to a point outside is halved.
  std::function<bool(const Eigen::VectorXd& x)> contains;
  /// Exactly `count` points of the set (contains true for each), from the
  /// given seed; deterministic per (count, seed) for a reproducible check.
  /// Called once, with options.samples and options.seed. It may throw (the
  /// exception propagates).
  std::function<std::vector<Eigen::VectorXd>(int count, std::uint64_t seed)> sample;
  /// The length scale of the ascent (finite, > 0): first step 0.01 scale,
  /// difference step 1e-7 scale, stop below 1e-12 scale. The SphereWorld
  /// form uses the workspace radius.
  double scale = 1.0;
};

/// Sees every random sample x of the general CheckRobustClf and its c(x),
/// in the order sampled (not the ascent's points).
using ClfSampleVisitor = std::function<void(const Eigen::VectorXd& x, double c)>;

/// The empirical check of (10), the paper's robust CLF condition
/// (Assumption 2, Sec. IV), over any set (header comment), with
/// mu = system.mu():
///  1. the points set.sample(options.samples, options.seed), each evaluated
///     with RobustClfValue(system, V, q, x, &u, options.input_iterations)
///     and passed to `visit` (if set); c > options.tolerance counts as
///     failing (the failing_* fields);
///  2. a local ascent of c from the options.ascent_starts worst samples
///     with finite c, each at most options.ascent_iterations steps: the
///     central-difference gradient of c (step 1e-7 set.scale, inside the
///     set), a step along its direction from 0.01 set.scale, grown by 1.5
///     after an improvement and halved while the candidate leaves the set
///     or does not increase c (a start ends when no step of at least
///     1e-12 set.scale improves).
/// `worst` is the largest c met in 1 and 2 (a lower bound on sup c), and
/// the result is `kind = "empirical"`, with `samples` = options.samples and
/// `seed` = options.seed: evidence, not proof, that (10) holds when
/// worst <= tolerance; a proof that it fails at worst_state otherwise.
/// rejected_excluded is 0 (options.margin and options.excluded are not
/// used). Throws InvalidArgumentError as RobustClfValue, if set.contains or
/// set.sample is empty or set.scale is not finite and > 0, if samples,
/// ascent_*, input_iterations or tolerance are out of range
/// (ClfCheckOptions), or if set.sample gives other than options.samples
/// points or a point of the wrong size or outside the set.
ClfCheck CheckRobustClf(const System& system, const DifferentiableMap& V,
                        const DifferentiableMap& q, const ClfSampledSet& set,
                        const ClfCheckOptions& options = {}, const ClfSampleVisitor& visit = {});

/// A critical point of V: grad V = 0.
struct CriticalPoint {
  Eigen::VectorXd x;           ///< the point, of the world's dimension
  double value = 0.0;          ///< V(x)
  double gradient_norm = 0.0;  ///< |grad V(x)| at the returned point
  /// The number of negative eigenvalues of the Hessian (0: a minimum, n: a
  /// maximum, otherwise a saddle of that index).
  int negative_eigenvalues = 0;
  Eigen::VectorXd hessian_eigenvalues;  ///< ascending
};

/// The starts and tolerances of FindCriticalPoints.
struct CriticalPointOptions {
  int starts = 400;                   ///< Newton starts from SampleAdmissible (>= 1)
  std::uint64_t seed = 1;             ///< seed of the starts (reproducible results)
  double margin = 0.0;                ///< clearance of the starts and of the results (>= 0)
  int iterations = 100;               ///< damped Newton iterations per start (>= 1)
  double gradient_tolerance = 1e-10;  ///< |grad V| accepted as 0 (> 0)
  /// Points within this distance of each other are one (> 0); also the
  /// distance from the world's goal below which a point is the goal and
  /// left out.
  double merge_distance = 1e-6;
  /// True if every field is in the range its comment states, for this world;
  /// otherwise false, with the field, value and rule in *why (if not null).
  bool IsValid(const SphereWorld& world, std::string* why) const;
};

/// The critical points of V other than the goal in the free space, found by
/// damped Newton iteration on grad V = 0 (Gauss-Newton on |grad V|^2 with
/// the Hessian from `gradient`'s Jacobian, steps halved until |grad V|
/// decreases and the iterate stays at clearance >= margin) from random
/// admissible starts, merged and sorted by V. `gradient` is grad V:
/// R^n -> R^n with the Hessian as its Jacobian (NavigationGradientMap), and
/// `V` gives the values. Like any multistart search it can miss a critical
/// point; the paper's world has one saddle, behind the obstacle as seen from
/// the goal. Throws InvalidArgumentError if the maps have the wrong
/// dimensions or the options are invalid.
std::vector<CriticalPoint> FindCriticalPoints(const DifferentiableMap& V,
                                              const DifferentiableMap& gradient,
                                              const SphereWorld& world,
                                              const CriticalPointOptions& options = {});

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_CLF_H_
