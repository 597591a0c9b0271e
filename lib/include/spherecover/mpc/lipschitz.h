// Copyright 2026 The spherecover Authors.
/// \file
/// The Lipschitz constant L of Assumption 1 and Theorem 1 of the paper:
/// either given by the user or estimated (docs/mpc.md, "Lipschitz
/// constants"). An estimate is never called certified.
///
/// The estimate is the largest spectral norm |J(x)|_2 of the Jacobian of the
/// nominal field found over admissible points. On a convex subset of the
/// free space sup |J|_2 is the Lipschitz constant; on the non-convex free
/// space it bounds |F(x) - F(y)| / |x - y| whenever the segment [x, y] stays
/// in it, which is what Theorem 1 uses when the tube ball (convex) is
/// admissible (tube.h). The sampled maximum is a LOWER bound on the true
/// supremum: sampling can miss the worst point, and the local ascent that
/// follows only narrows the gap. Inflate it (or use a proven bound with
/// Given()) when a guarantee is needed.
///
/// The paper's Sec. V example (u = -0.01 grad phi, kappa = 2.3, the world of
/// SphereWorld::PaperExample()) states "L = 3" on the free space. This
/// estimator gives (4000 samples, seed 1; a fine scan of the worst circle
/// agrees to 6 digits): margin 0 -> 32.96, 0.005 -> 17.43, 0.01 -> 10.62,
/// 0.02 -> 5.039, 0.03 -> 2.889, 0.05 -> 1.280, 0.1 -> 0.379. The maximum
/// sits on the obstacle's side facing the goal, and L = 3 is reached at
/// margin ~0.0292: the paper's value holds only at clearance >= ~0.029 from
/// the obstacle (tests/mpc/lipschitz_test.cc).
///
/// The one-sided Lipschitz constant l (tube.h, "One-sided rate") is
/// estimated the same way with the logarithmic norm
/// mu_2(J) = lambda_max((J + J^T)/2) in place of |J|_2 (Dahlquist 1958;
/// Soderlind, "The logarithmic norm. History and modern theory", BIT 46
/// (2006) 631-652): on a convex subset of the free space sup mu_2(J) is the
/// smallest l with <F(x) - F(y), x - y> <= l |x - y|^2, on the non-convex
/// free space it bounds that quotient whenever [x, y] stays in it, and the
/// sampled maximum is again a lower bound on the supremum. mu_2(J) <= |J|_2,
/// and mu_2 can be negative (a contracting field).
///
/// In a weighted norm. With LipschitzOptions::metric = P (symmetric positive
/// definite, P = U'U by Cholesky) both estimators measure in |x|_P =
/// sqrt(x' P x), i.e. in the coordinates y = U x, where the Jacobian is
/// U J U^{-1}: the one-sided estimate maximises the logarithmic norm
///   mu_P(J) = lambda_max((U J U^{-1} + (U J U^{-1})^T) / 2),
/// the largest generalised eigenvalue of ((P J + J^T P) / 2, P), which is
/// sup_{v != 0} <J v, v>_P / <v, v>_P (Soderlind 2006, above, on
/// weighted norms; the contraction metric of Lohmiller & Slotine, "On
/// contraction analysis for non-linear systems", Automatica 34(6) (1998)
/// 683-696), and the Lipschitz estimate the induced norm |U J U^{-1}|_2.
/// For a non-normal J the gain can be large: A = [[-1, 10], [0, -1]] has
/// mu_2(A) = 4 but mu_P(A) < 0 for P solving A'P + P A = -I. The rate of
/// a controller with RobustCoverMpcOptions::metric = P must be one in the
/// same P (docs/theory.md, "1b. Tubes in a weighted norm").
///
/// Every estimate holds on the set it sampled: the world's admissible
/// points at the margin, or any Region (region.h: a ball, a box, a tube
/// around a nominal trajectory); the result records that set (`region`,
/// `domain`), so that the controller can report when the state leaves it
/// (RobustCoverMpcOptions::rate_region).
///
/// Thread safety: the functions are reentrant; each call evaluates the map
/// from the calling thread only.
#ifndef SPHERECOVER_MPC_LIPSCHITZ_H_
#define SPHERECOVER_MPC_LIPSCHITZ_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "spherecover/mpc/region.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/system.h"

namespace spherecover::mpc {

/// The Lipschitz constant L of Assumption 1 / Theorem 1 with how it is known:
/// given by the user (Given) or estimated by sampling (EstimateLipschitz).
struct LipschitzConstant {
  /// Where the value comes from.
  enum class Kind {
    kGiven,      ///< supplied by the user (a proof is the user's)
    kEstimated,  ///< a sampled lower bound on the supremum; never certified
  };
  double value = 0.0;  ///< L >= 0 (1/s for a vector field)
  /// The norm of Assumption 1: "euclidean", "P" for an estimate in a
  /// weighted norm (LipschitzOptions::metric, kept in `metric`), or "l1" or
  /// "linf" for user-given constants.
  std::string norm = "euclidean";
  /// The metric P of norm "P" (empty otherwise).
  Eigen::MatrixXd metric;
  Kind kind = Kind::kGiven;  ///< given or estimated
  /// Estimates: the number of random admissible samples (the local ascent's
  /// extra evaluations are counted in `method`) and the seed.
  ///@{
  std::int64_t samples = 0;
  std::uint64_t seed = 0;
  ///@}
  /// Estimates: the point attaining `value`: x for a field, (x, u) stacked
  /// for a System.
  Eigen::VectorXd argmax;
  /// Estimates on a world: the points considered have clearance >= margin
  /// from the obstacles and the workspace boundary (0 for other regions).
  double margin = 0.0;
  /// How the value was obtained, in words.
  std::string method;
  /// Estimates: the set the value holds on, in words (Region::Describe,
  /// and for a System ", u in the input bounds"); empty when given.
  std::string region;
  /// Estimates: that set (region.h), for the controller's check that the
  /// state stays in it (RobustCoverMpcOptions::rate_region); unset when
  /// given, unless the user sets it.
  std::optional<Region> domain;

  /// Throws InvalidArgumentError if value is not finite or negative, or norm
  /// is not one of "euclidean", "l1", "linf".
  static LipschitzConstant Given(double value, std::string norm = "euclidean");
  /// "L = 3.01 (estimated, euclidean, 4000 samples, seed 1, margin 0.02, at (0.31, 0.38))".
  std::string BriefReport() const;
};
/// "given" or "estimated" ("unknown" for an invalid value).
const char* ToString(LipschitzConstant::Kind kind);

/// The local ascent of EstimateLipschitz.
struct LipschitzOptions {
  /// Local ascent starts from this many of the best samples. The maximum of
  /// |J|_2 is usually on the margin boundary near an obstacle; a few starts
  /// catch the neighbouring local maxima that sampling ranks close together.
  int ascent_starts = 8;
  /// Iterations per ascent (each costs 2 dim + 1 Jacobian evaluations with
  /// central differences plus the line search).
  int ascent_iterations = 200;
  /// The metric P of the norm |x|_P = sqrt(x' P x) the estimate is in
  /// (header comment, "In a weighted norm"): empty for the Euclidean norm.
  /// Set, it must be n x n for the region's dimension n (checked by the
  /// estimators), finite, symmetric to a relative 1e-12 (its symmetric part
  /// is used) and positive definite (every pivot of its LDLT factorisation
  /// > 0), as RobustCoverMpcOptions::metric.
  Eigen::MatrixXd metric;
  /// True if ascent_starts >= 0, ascent_iterations >= 0 and metric is empty
  /// or square, finite, symmetric and positive definite; otherwise false,
  /// with the field, value and rule in *why (if not null).
  bool IsValid(std::string* why) const;
};

/// L of an autonomous field F : R^n -> R^n (n = world.dim()), e.g.
/// FeedbackPolicy::ClosedLoop() or NavigationFeedbackLaw(): the largest
/// |dF/dx(x)|_2 over `samples` points of world.SampleAdmissible(samples,
/// margin, seed), then projected gradient ascent of |dF/dx|_2 (central
/// finite-difference gradient, radial projection onto the set
/// {Clearance >= margin}, step halving) from the best
/// options.ascent_starts samples. Every point evaluated satisfies
/// Clearance >= margin, so value <= sup over that set of |dF/dx|_2.
/// Deterministic per seed. kind = kEstimated. With options.metric the norm
/// is |U J U^{-1}|_2 (header comment, "In a weighted norm").
/// Throws InvalidArgumentError if the field is not R^n -> R^n, samples < 1,
/// margin is invalid for SampleAdmissible, or the options are invalid
/// (options.metric not n x n included).
LipschitzConstant EstimateLipschitz(const DifferentiableMap& field, const SphereWorld& world,
                                    double margin, int samples, std::uint64_t seed,
                                    const LipschitzOptions& options = {});

/// L of f(x, u) in x, uniformly in u (Assumption 1): the largest
/// |df/dx(x, u)|_2 over admissible x (as above) and u uniform in the
/// system's input bounds, then ascent over (x, u) with u clamped to the
/// bounds. argmax stacks (x, u). Throws InvalidArgumentError as above, if
/// system.state_dim() != world.dim(), or if the system has inputs whose
/// bounds are missing or not finite (u cannot be sampled uniformly).
LipschitzConstant EstimateLipschitz(const System& system, const SphereWorld& world, double margin,
                                    int samples, std::uint64_t seed,
                                    const LipschitzOptions& options = {});

/// The one-sided Lipschitz constant l of a field on a set (tube.h, header
/// comment): the rate of the tube radius, <= L, any sign. Given by the user
/// (Given) or estimated by sampling (EstimateOneSidedLipschitz); an estimate
/// is never called certified. A separate type from LipschitzConstant because
/// the two are not interchangeable: only L bounds |F(x) - F(y)|.
struct OneSidedLipschitzConstant {
  /// l (1/s for a vector field); any sign, finite.
  double value = 0.0;
  /// The norm of the logarithmic norm: "euclidean" (mu_2), or "P" (mu_P)
  /// for an estimate with LipschitzOptions::metric, kept in `metric`.
  std::string norm = "euclidean";
  /// The metric P of norm "P" (empty otherwise).
  Eigen::MatrixXd metric;
  LipschitzConstant::Kind kind = LipschitzConstant::Kind::kGiven;  ///< given or estimated
  /// Estimates: as in LipschitzConstant.
  ///@{
  std::int64_t samples = 0;
  std::uint64_t seed = 0;
  ///@}
  /// Estimates: the point attaining `value`: x for a field, (x, u) stacked
  /// for a System.
  Eigen::VectorXd argmax;
  /// Estimates: the points considered have clearance >= margin from the
  /// obstacles and the workspace boundary (the set the estimate holds on).
  double margin = 0.0;
  /// The set the value holds on, in words: for estimates the region
  /// sampled (Region::Describe, e.g. the world's admissible points at
  /// clearance >= margin; for a System also ", u in its input bounds");
  /// "given by the user" otherwise.
  std::string region;
  /// How the value was obtained, in words.
  std::string method;
  /// Estimates: that set (region.h), as LipschitzConstant::domain.
  std::optional<Region> domain;

  /// Throws InvalidArgumentError if value is not finite (negative is
  /// allowed).
  static OneSidedLipschitzConstant Given(double value);
  /// "l = -0.5 (one-sided, estimated, euclidean, 400 samples, seed 1,
  /// margin 0.02, at (0.31, 0.38))".
  std::string BriefReport() const;
};

/// l of an autonomous field F : R^n -> R^n (n = world.dim()), e.g.
/// FeedbackPolicy::ClosedLoop(): the largest lambda_max((J + J^T)/2)
/// (mu_P(J) with options.metric),
/// J = dF/dx(x), over `samples` points of world.SampleAdmissible(samples,
/// margin, seed), then the projected gradient ascent of EstimateLipschitz
/// (same options, same sample points for the same seed) on that objective.
/// Every point evaluated satisfies Clearance >= margin, so
/// value <= sup over that set of mu_2(dF/dx). May be negative.
/// Deterministic per seed. kind = kEstimated. Throws InvalidArgumentError
/// (message "EstimateOneSidedLipschitz: <name> = <value> ...") as
/// EstimateLipschitz, and if options.metric is not n x n.
OneSidedLipschitzConstant EstimateOneSidedLipschitz(const DifferentiableMap& field,
                                                    const SphereWorld& world, double margin,
                                                    int samples, std::uint64_t seed,
                                                    const LipschitzOptions& options = {});

/// l of f(x, u) in x, uniformly in u: the largest mu_2(df/dx(x, u)) over
/// admissible x and u uniform in the system's input bounds, then ascent over
/// (x, u) with u clamped to the bounds, as the System overload of
/// EstimateLipschitz (the rate for plans whose input is held, policy.h).
/// argmax stacks (x, u). Throws as that overload.
OneSidedLipschitzConstant EstimateOneSidedLipschitz(const System& system, const SphereWorld& world,
                                                    double margin, int samples, std::uint64_t seed,
                                                    const LipschitzOptions& options = {});

/// The estimators on any region (region.h): a ball, a box, a tube around a
/// nominal trajectory, or a world's admissible points (the SphereWorld
/// overloads above are these with Region::Admissible(world, margin), and
/// give the same values). The samples are region.Sample(samples, seed), the
/// ascent is projected with region.Project and takes region.Scale() as its
/// length scale; every point evaluated lies in the region, so the value is
/// a lower bound on the supremum over it. The result records the region
/// (`region`, `domain`). Throws InvalidArgumentError (message
/// "<function>: ...") if the field or system does not have the region's
/// dimension, samples < 1, or the options are invalid, and as the overloads
/// above for a System without finite input bounds.
///@{
LipschitzConstant EstimateLipschitz(const DifferentiableMap& field, const Region& region,
                                    int samples, std::uint64_t seed,
                                    const LipschitzOptions& options = {});
LipschitzConstant EstimateLipschitz(const System& system, const Region& region, int samples,
                                    std::uint64_t seed, const LipschitzOptions& options = {});
OneSidedLipschitzConstant EstimateOneSidedLipschitz(const DifferentiableMap& field,
                                                    const Region& region, int samples,
                                                    std::uint64_t seed,
                                                    const LipschitzOptions& options = {});
OneSidedLipschitzConstant EstimateOneSidedLipschitz(const System& system, const Region& region,
                                                    int samples, std::uint64_t seed,
                                                    const LipschitzOptions& options = {});
///@}

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_LIPSCHITZ_H_
