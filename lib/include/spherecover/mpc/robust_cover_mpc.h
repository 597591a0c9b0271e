// Copyright 2026 The spherecover Authors.
/// \file
/// The paper's algorithm (Sec. III): robust receding-horizon control with a
/// constant worst-case bound, by covering the mouth of the tube.
///
/// Horizon k runs on [t_k, t_k + delta]. At its start the controller holds
/// the plan it applies (from the centre chosen at t_k) and the predicted
/// nominal end point p_{k+1} = xhat(delta). By Theorem 1 the true state at
/// t_{k+1} lies in B(p_{k+1}, R) with R = eps e^{L delta} + mu (e^{L delta}
/// - 1)/L (8), where eps bounds the distance between the true state and the
/// plan's start. During the horizon the controller covers that ball with N
/// balls of radius eps (cover module; the cover of B(0, R) is computed once
/// and translated, since R and eps repeat) and computes, in parallel, the
/// nominal plan from every centre. At t_{k+1} it takes the measured state,
/// picks the nearest centre (one lattice decode for a lattice cover), and
/// applies that centre's plan: the distance to the new plan's start is at
/// most eps again, so the bound R stays constant instead of growing.
///
/// If the measured state lies outside B(p_{k+1}, R), some assumption was
/// violated (|g| > mu, or L too small): the boundary is reported as a
/// violation, counted, and the controller recovers by planning from the
/// measured state itself (which costs one solve at the boundary, outside the
/// precomputed budget). It never continues silently.
///
/// The predicted centre p_{k+1} is the plan's nominal state integrated to
/// exactly delta (IntegratePlan, policy.h), never an interpolation between
/// knots. It carries an integration error that R does not contain, so the
/// test is deviation > R + tolerance, where the tolerance is the estimated
/// bound on that error plus rounding (BoundaryRecord::tolerance; tight
/// tubes such as an attained bound would otherwise be flagged at every
/// boundary; docs/theory.md, "5a. The integration error in the boundary
/// test").
///
/// Inside the horizon. Theorem 1 bounds the deviation at every t of the
/// horizon, |x(t) - xhat(t - t_k)| <= R(t - t_k), not only at its end, and
/// the feasibility of Sec. III-C (the union of the tube balls over [0,
/// delta] missing the obstacles) rests on that. Monitor() takes a
/// measurement at any t in [t_k, t_k + delta] and checks it against R(t -
/// t_k) with the same kind of slack as the boundary test; every exceedance
/// is kept in exceedances(). An exceedance is reported, not acted on: the
/// applied plan stays, and the boundary test at t_{k+1} decides as before
/// (an exceedance inside need not be one at the end, for a disturbance that
/// pushes out and then back in). RunClosedLoop (closed_loop.h) feeds every
/// point the simulator computes inside each horizon.
///
/// The rate of R. Theorem 1 holds with the one-sided Lipschitz constant l of
/// the closed loop (the supremum of its logarithmic norm, tube.h), which is
/// never above L and may be negative; RobustCoverMpcOptions::tube_rate gives
/// it, and R then reads eps e^{l delta} + mu (e^{l delta} - 1)/l. A smaller
/// rate means a smaller mouth and fewer centres N; with l eps + mu <= 0 the
/// mouth is no larger than eps and one centre suffices.
///
/// Regions. A rate holds on a set (an estimate on the set it was sampled
/// on, region.h). With RobustCoverMpcOptions::rate_region the controller
/// checks every measured state against that set (Region::Excess) and every
/// predicted mouth B(p_{k+1}, R) (inside when Region::Depth(p_{k+1}) >= R,
/// which is exact for balls, boxes and worlds and conservative for tubes),
/// and records each that leaves it (region_exits(); the boundary and
/// in-horizon records carry the flags). It reports and does not act: the
/// plan, the cover and R stay, since outside the set the rate is unknown
/// rather than known to be larger. From that point on the bound of Theorem
/// 1 is not guaranteed by the rate given; a user who must stop can do so
/// from the records (ClosedLoopOptions::stop).
///
/// Plans during the horizon. The N plans for the boundary t_{k+1} depend
/// only on the predicted mouth B(p_{k+1}, R) and on the applied plan (their
/// warm start), both fixed at t_k, so they can be computed while horizon k
/// runs, as the paper's scheme does. With
/// RobustCoverMpcOptions::asynchronous_plans, Reset() and Boundary() install
/// the applied plan, predict p_{k+1}, translate the mouth's cover (a cached
/// cover: the radii that occur, R1 and R*, are covered in Reset) and hand
/// the N plans to a background thread of the controller, which runs them
/// on the thread pool (with options.threads threads, itself included) and
/// returns. The next Boundary() first waits for them
/// (BoundaryRecord::wait_seconds) and then proceeds exactly as without
/// the option, so every record field other than the timings
/// (cover_seconds, policy_seconds, compute_seconds, fits_in_delta,
/// boundary_seconds, wait_seconds, asynchronous) and every plan are the
/// same as with synchronous plans for the same inputs. An exception thrown
/// by the policy in the background is kept and rethrown by the next
/// Boundary() or WaitForPlans(), which leave the controller as it was (the
/// current plan stays applied); every later call of either throws a
/// std::runtime_error with its what() until Reset(), since the next
/// boundary has no plans. (With synchronous plans the same exception leaves
/// the Boundary() or Reset() that computes the plans.)
///
/// A weighted norm (a "metric"). With RobustCoverMpcOptions::metric = P
/// (symmetric positive definite) every deviation is measured in |x|_P =
/// sqrt(x' P x): Theorem 1 holds verbatim in the inner product <x, y>_P =
/// x' P y (docs/theory.md, "1b. Tubes in a weighted norm"; Lohmiller &
/// Slotine, Automatica 34(6), 1998), with the one-sided rate l_P = sup
/// mu_P(J) (EstimateOneSidedLipschitz with LipschitzOptions::metric), |g|_P
/// <= mu, and eps, eps0 and R in the P-norm. The mouth is the ellipsoid
/// {|x - p|_P <= R}, covered by ellipsoids {|x - c|_P <= eps}. In the
/// coordinates y = U x of the Cholesky factor P = U'U it is the Euclidean
/// ball B(U p, R), so the controller uses the Euclidean cover of B(0, R)
/// (cached as without a metric) mapped by U^{-1}, and finds the nearest
/// centre as the Euclidean nearest of U (measured - predicted). The cover
/// is built at eps' slightly below eps, with eps' (1 + alpha) + alpha (R' +
/// 2 eps) = eps, where alpha is the relative rounding of the P-norm
/// (docs/theory.md, "7b. Ellipsoids"; about 2 n (n + 1) 2^-53 cond(P)) and
/// R' = R (1 + 1e-10) bounds the radius of the cached cover: so the
/// exposed cover (next_cover(), with ball.P = P) passes VerifyCover in the
/// P-norm. Its N is that of the Euclidean ball of the same R / eps, up to
/// that relative enlargement alpha (3 + R / eps) of the ratio, which
/// changes N only for an R / eps within it of a count's threshold. A mouth
/// with R <= eps is its own centre (exact in any norm: the distance to the
/// centre is the deviation itself); VerifyCover, which adds the rounding
/// allowance to every ellipsoid's gap, confirms that single ball when R
/// <= eps is not within about 3 alpha eps of eps. The boundary test and
/// Monitor compare the P-norm deviation with R plus a tolerance in the
/// P-norm: the integration error, a Euclidean bound, times
/// sqrt(lambda_max(P)) (|v|_P <= sqrt(lambda_max(P)) |v|), and the
/// rounding with alpha added. The rate region's mouth check uses the
/// Euclidean ball B(p, R / sqrt(lambda_min(P))), which contains the
/// ellipsoid.
///
/// What is certified: the cover (its certificate), and the bound R given
/// the rate and mu. What is assumed: |g| <= mu along the true trajectory and
/// the rate (L or l) valid over the region the tube sweeps. An estimated
/// rate (lipschitz.h) makes the bound an estimate too; the report says
/// which.
#ifndef SPHERECOVER_MPC_ROBUST_COVER_MPC_H_
#define SPHERECOVER_MPC_ROBUST_COVER_MPC_H_

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "spherecover/core/thread_pool.h"
#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/nearest_center.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/region.h"

namespace spherecover::mpc {

class CoverCache;

/// The parameters of the paper's controller (Sec. III, Theorem 1) and of
/// its covers; checked by Validate.
struct RobustCoverMpcOptions {
  double delta = 0.1;                    ///< control horizon (s), > 0
  double horizon = 0.0;                  ///< prediction horizon T >= delta; 0 means delta
  double eps = 0.0;                      ///< radius of the cover balls: the reset tube radius, > 0
  double eps0 = 0.0;                     ///< uncertainty of the initial state, >= 0
  double lipschitz = 0.0;                ///< L of Theorem 1 for the policy's closed loop, >= 0
  std::string lipschitz_kind = "given";  ///< "given" or "estimated" (reported)
  /// The rate of the tube radius R (tube.h): a one-sided Lipschitz constant
  /// l of the closed loop on the region the tubes sweep (for instance
  /// EstimateOneSidedLipschitz, lipschitz.h), any sign, finite. Unset: the
  /// rate is `lipschitz`, so R is the paper's (8). Only R uses it; l <= L
  /// always holds for the same field and set, so a value above `lipschitz`
  /// gives a looser tube than L would and usually means the two were mixed up.
  std::optional<double> tube_rate;
  /// The rate R uses: *tube_rate if set, else lipschitz.
  double TubeRate() const { return tube_rate.has_value() ? *tube_rate : lipschitz; }
  /// The set on which the rate (L, and l when given) was shown or estimated
  /// to hold (region.h), e.g. LipschitzConstant::domain of the estimate.
  /// Set: every state the controller is given (Reset's x0, Monitor,
  /// Boundary) and every tube mouth B(p, R) it predicts is checked against
  /// it, and each that leaves it is recorded (RobustCoverMpc::region_exits,
  /// header comment "Regions"). Its dimension must be the system's.
  std::optional<Region> rate_region;
  /// The cover of the tube mouth:
  ///  kCentered: the best lattice with a lattice point at the centre (Fig. 2);
  ///  kOptimized: the best lattice with the offset minimising N;
  ///  kRefined: FewerBalls (Ceres refinement; Euclidean 2-D and 3-D
  ///            exact-certified, empirical above) from the optimised cover;
  ///  kBest: the fewest centres of kOptimized and, where refinement is
  ///         feasible (dim <= 3, N <= 64), kRefined.
  enum class CoverKind { kCentered, kOptimized, kRefined, kBest };
  CoverKind cover = CoverKind::kBest;  ///< the fewest centres available
  std::string lattice = "best";        ///< a catalog name or "best" (best_covering(n))
  std::uint64_t seed = 1;              ///< cover search and refinement
  int threads = 0;                     ///< 0: all cores
  /// Compute the next horizon's N plans in the background (RobustCoverMpc
  /// header comment, "Plans during the horizon"): Boundary() and Reset()
  /// return once the applied plan, its predicted mouth and that mouth's
  /// cover are in place, and the plans from the cover's centres run on the
  /// thread pool while the horizon runs; the next Boundary() (or
  /// WaitForPlans()) joins them. Off by default, which is the paper's
  /// sequence as written (all plans before Boundary returns) and keeps the
  /// controller free of a thread of its own. Records, chosen centres, plans
  /// and violations are the same in both modes; only the timings differ.
  bool asynchronous_plans = false;
  /// Covers shared between controllers (may be null: each controller then
  /// keeps its own). See CoverCache.
  std::shared_ptr<CoverCache> cover_cache;
  /// The metric P of the tube's norm |x|_P = sqrt(x' P x) (header comment,
  /// "A weighted norm"): empty for the Euclidean norm (the paper's). Set, it
  /// must be n x n for the system's state dimension n, finite, symmetric to
  /// a relative 1e-12 (the symmetric part (P + P')/2 is used), positive
  /// definite (every pivot of its LDLT factorisation > 0), and conditioned
  /// well enough that doubles can certify a cover in its norm (the rounding
  /// allowance alpha <= 1e-4, docs/theory.md, "7b"). Then eps, eps0, mu (of
  /// the system), the rate (lipschitz, tube_rate) and every deviation and
  /// radius the controller records are in |.|_P; a rate estimated in the
  /// Euclidean norm is not one in |.|_P (EstimateOneSidedLipschitz takes
  /// the metric, lipschitz.h).
  Eigen::MatrixXd metric;
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range. The metric's size against the
  /// system is checked by the controller's constructor.
  bool IsValid(std::string* why) const;
  /// IsValid, throwing InvalidArgumentError ("robust cover MPC: " and the
  /// reason) instead of returning false.
  void Validate() const;
};
/// "centered", "optimized", "refined" or "best"; "?" for an invalid value.
const char* ToString(RobustCoverMpcOptions::CoverKind kind);

/// Covers of tube mouths, shared and reused. A cover of B(c, R) at eps is
/// the cover of B(0, R / eps) at 1, scaled by eps and translated by c, so the
/// cache keys on the dimension, the ratio, the cover kind, the lattice and
/// the seed. The ratio is rounded UP to 12 significant digits and the cover
/// is computed for that slightly larger ball, so a cached cover always
/// covers the mouth it is used for. Thread-safe.
class CoverCache {
 public:
  /// One cached cover, immutable once stored.
  struct Entry {
    BallCover cover;                   ///< of B(0, ratio) at eps = 1
    const Lattice* lattice = nullptr;  ///< when cover is a lattice cover
    double seconds = 0.0;              ///< time it took to compute
  };
  /// The cover for a mouth of R / eps = ratio > 1 in dimension dim; *computed
  /// says whether this call computed it (else it came from the cache).
  std::shared_ptr<const Entry> Get(int dim, double ratio, RobustCoverMpcOptions::CoverKind kind,
                                   const std::string& lattice, std::uint64_t seed,
                                   bool* computed = nullptr);
  /// Number of covers held.
  std::size_t size() const;
  /// Number of covers Get has computed (not found held or loaded): a cache
  /// filled by Load serves its keys without raising it.
  std::size_t computed() const;

  /// Writes every held cover to the directory
  /// dir (created if missing) as a cover file (cover_io.h, format
  /// "spherecover-cover/1", which `spherecover verify` checks) named
  /// cover-000.json, cover-001.json, ... in key order, and the index
  /// cover_cache.json (format kCoverCacheFormat) that gives each file its
  /// key (dim, ratio, cover, lattice, seed), the seconds it took and, for a
  /// lattice cover, its LatticeFrame (which the cover file does not hold;
  /// the nearest-centre decoder needs it). Every file is written atomically,
  /// the index last. Without overwrite, DataFileError (the file, field "")
  /// before anything is written when the index or any of the cover files
  /// exists. Returns the number of covers written.
  std::size_t Store(const std::string& dir, bool overwrite = false) const;
  /// Reads a directory written by Store and adds its covers; a key already
  /// held keeps the held cover. Every cover is re-validated before any is
  /// added (all or nothing): DataFileError naming the file and the field
  /// for a malformed index or cover file, and for a cover that does not fit
  /// its key: its dim, radius (the key's ratio, which must be a rounded-up
  /// ratio Get would use), centre (the origin), eps (1) and norm
  /// (Euclidean); its method against the cover kind (centered: a centered
  /// lattice cover; optimized: an optimised one; refined and best: an
  /// optimised lattice cover or a refined one); a certificate that says
  /// covered with max_gap <= eps (1 + kCoverTolerance); and in 1-3 D the
  /// exact gap (CertifyExact) recomputed. A frame must be the key's
  /// lattice's (scale eps / covering radius, every centre an integer point
  /// of it). Returns the number of covers added.
  std::size_t Load(const std::string& dir);

 private:
  struct Slot {
    int dim = 0;
    double ratio = 0.0;  // rounded up (the class comment)
    RobustCoverMpcOptions::CoverKind kind = RobustCoverMpcOptions::CoverKind::kBest;
    std::string lattice;
    std::uint64_t seed = 0;
    std::shared_ptr<const Entry> entry;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Slot> entries_;
  std::size_t computed_ = 0;
};

/// The format tag of CoverCache::Store's index file, cover_cache.json.
inline constexpr const char* kCoverCacheFormat = "spherecover-cover-cache/1";

/// One horizon boundary t_k (k >= 1).
struct BoundaryRecord {
  int k = 0;                  ///< boundary index, >= 1
  double time = 0.0;          ///< t_k (s)
  Eigen::VectorXd predicted;  ///< p_k, the centre of the tube mouth
  double tube_radius = 0.0;   ///< R of the mouth
  Eigen::VectorXd measured;   ///< the true state
  /// |measured - predicted| (|.|_P with a metric); <= tube_radius + tolerance
  /// unless violated.
  double deviation = 0.0;
  /// The measured state was outside the mouth (deviation > tube_radius +
  /// tolerance) or farther than eps + tolerance from every centre: an
  /// assumption (|g| <= mu, L) failed and the controller replanned from the
  /// measured state.
  bool violation = false;
  int n_centers = 0;              ///< N of the cover of this mouth
  std::string cover_method;       ///< e.g. "lattice:A2*:optimized", "refined", "single ball"
  std::string certificate;        ///< kind and gap, e.g. "exact, gap 0.01135"
  int chosen = -1;                ///< index of the chosen centre (-1 on a violation)
  Eigen::VectorXd chosen_center;  ///< that centre (empty if deviation > tube_radius + tolerance)
  /// |measured - chosen centre| in the tube's norm (<= eps + tolerance when
  /// covered).
  double chosen_distance = 0.0;
  bool decoded = false;  ///< the lattice decoder found it
  /// Precomputation for this boundary, done during the previous horizon.
  double cover_seconds = 0.0;    ///< 0 when the cover came from the cache
  double policy_seconds = 0.0;   ///< wall time of the N plans (parallel)
  double compute_seconds = 0.0;  ///< cover + plans
  bool fits_in_delta = false;    ///< compute_seconds <= delta
  int plans_not_converged = 0;   ///< of the N precomputed plans (NominalPlan::converged)
  double plan_cost = 0.0;        ///< J_T of the applied plan (NaN if undefined)
  /// The slack of the boundary test (docs/theory.md, 5a), last so that the
  /// fields above keep their order. Estimated bound on |predicted - exact
  /// nominal state at t_k|, the error of the plan's integration to delta
  /// (PlanState::error_bound, policy.h), in the tube's norm: with a metric
  /// the Euclidean bound times sqrt(lambda_max(P)). +infinity if that
  /// integration left the domain, which is reported as a violation (the
  /// mouth cannot be placed).
  double integration_error = 0.0;
  /// The slack of the test: the boundary is a violation when deviation >
  /// tube_radius + tolerance, or when the chosen centre is farther than
  /// eps + tolerance. The sum of integration_error; (d - eps) e^{rate delta}
  /// when the previous boundary's chosen centre lay at d > eps (possible
  /// only within the previous tolerance; R is affine in the start
  /// uncertainty); and 64 DBL_EPSILON (|measured| + |predicted| + R) for
  /// the rounding of the deviation, of R and of the translated cover (with
  /// a metric, (64 DBL_EPSILON + alpha) times the same sum in |.|_P, alpha
  /// the P-norm's rounding allowance). Always >= integration_error and, for
  /// a finite integration_error, finite.
  double tolerance = 0.0;
  /// With a rate region (RobustCoverMpcOptions::rate_region): how far the
  /// measured state lay outside it (Region::Excess; 0 inside or without a
  /// region), whether it did, and whether the mouth B(p, R) predicted at
  /// this boundary for the next one is not shown inside it (Region::Depth(p)
  /// < R; region_exits() has both).
  ///@{
  double region_excess = 0.0;
  bool outside_region = false;
  bool next_mouth_outside_region = false;
  ///@}
  /// The latency of this Boundary() call, from entry to return (s): with
  /// synchronous plans it includes the N plans of the next boundary; with
  /// RobustCoverMpcOptions::asynchronous_plans it is the choice of the
  /// centre, the prediction of the next mouth, its cover and the start of
  /// the background plans, plus wait_seconds. The plans' own time,
  /// computed in the background for this boundary during the previous
  /// horizon, is policy_seconds.
  double boundary_seconds = 0.0;
  /// The part of boundary_seconds spent waiting for this boundary's plans
  /// to finish in the background (0 with synchronous plans, and when they
  /// finished within the horizon).
  double wait_seconds = 0.0;
  /// The plans of the next boundary were started in the background
  /// (RobustCoverMpcOptions::asynchronous_plans).
  bool asynchronous = false;
};

/// A state or a predicted tube mouth outside the rate region
/// (RobustCoverMpcOptions::rate_region; RobustCoverMpc header comment,
/// "Regions").
struct RegionExitRecord {
  /// A measured state (Reset's x0, Monitor, Boundary), or a predicted mouth
  /// B(p, R) not shown inside the region.
  enum class What { kState, kMouth };
  What what = What::kState;  ///< see What
  int horizon = 0;           ///< the horizon [t_k, t_k + delta] it belongs to (k = 0 first)
  /// The state's time, or for a mouth the boundary time t_k + delta it is
  /// predicted for.
  double time = 0.0;
  Eigen::VectorXd point;  ///< the state, or the mouth's centre p
  /// A state: Region::Excess (> 0). A mouth: R - Region::Depth(p) (> 0),
  /// by how much the ball's radius exceeds the depth of its centre; with a
  /// metric R / sqrt(lambda_min(P)), the Euclidean radius of the ball that
  /// contains the ellipsoid, in place of R.
  double excess = 0.0;
  double radius = 0.0;  ///< the mouth's R (0 for a state), in the tube's norm
};
/// "state" or "mouth"; "?" for an invalid value.
const char* ToString(RegionExitRecord::What what);

/// One measurement inside a horizon checked against the tube of Theorem 1
/// (RobustCoverMpc::Monitor): with s = t - t_k in [0, delta], the true state
/// x(t) should satisfy |x(t) - xhat(s)| <= R(s) = eps e^{l s} + mu (e^{l s}
/// - 1) / l (Theorem 1; l the tube rate, eps the start uncertainty of the
/// horizon).
struct InHorizonRecord {
  /// The horizon [t_k, t_k + delta]: k = 0 for the first, whose end is the
  /// boundary with BoundaryRecord::k = k + 1.
  int horizon = 0;
  double time = 0.0;         ///< t (s), absolute
  double elapsed = 0.0;      ///< s = t - t_k, in [0, delta]
  Eigen::VectorXd measured;  ///< x(t), the true state
  /// xhat(s): the applied plan integrated to s, never interpolated between
  /// knots; at s = delta the mouth's centre (predicted()). RK4 with step
  /// doubling as in IntegratePlan (policy.h), continued from the previous
  /// measurement of the horizon (RobustCoverMpc::Monitor).
  Eigen::VectorXd nominal;
  double deviation = 0.0;  ///< |measured - nominal| (|.|_P with a metric)
  /// R(s) of Theorem 1 at the controller's tube rate
  /// (RobustCoverMpcOptions::TubeRate) from the horizon's start uncertainty
  /// (eps, or eps0 after Reset and after a violation); R(delta) is the
  /// horizon's BoundaryRecord::tube_radius.
  double tube_radius = 0.0;
  double excess = 0.0;  ///< deviation - tube_radius; negative inside the tube
  /// Estimated bound on |nominal - exact xhat(s)|, as PlanState::error_bound
  /// (|x_h - x_{h/2}| plus rounding; with a metric times
  /// sqrt(lambda_max(P)), as BoundaryRecord::integration_error); +infinity
  /// if the integration left the domain.
  double integration_error = 0.0;
  /// The slack, as the boundary test's (BoundaryRecord::tolerance) at s:
  /// integration_error + (d - eps)+ e^{l s} (d the distance of the
  /// horizon's start to the plan's start, when it exceeded eps within the
  /// previous tolerance) + 64 DBL_EPSILON (|measured| + |nominal| + R(s))
  /// (with a metric as BoundaryRecord::tolerance).
  double tolerance = 0.0;
  /// excess > tolerance, or the nominal state could not be integrated (an
  /// infinite integration_error): an assumption (|g| <= mu, the rate) failed
  /// somewhere in [t_k, t].
  bool exceeded = false;
  /// With a rate region: as BoundaryRecord::region_excess and
  /// outside_region, for this measurement.
  ///@{
  double region_excess = 0.0;
  bool outside_region = false;
  ///@}
};

/// The paper's robust controller (Sec. III, header comment): Reset once,
/// then per horizon Control() during it and Boundary() at its end.
///
/// Owns a thread pool that runs the N plans of a horizon in parallel (with
/// options.threads threads, 0: all cores), so the policy is called from
/// several threads at once. Reset(), Monitor(), Boundary() and
/// WaitForPlans() modify the controller and must not run concurrently with
/// any other call on it.
///
/// With RobustCoverMpcOptions::asynchronous_plans the controller also owns
/// one background thread, which runs the next boundary's plans on the pool
/// between Boundary() (or Reset()) and the next Boundary(). That work reads
/// the applied plan, the next cover and the options, and writes only
/// private state that Boundary() reads after joining it. So during a
/// horizon every call of the controller is safe against it: Control(),
/// Monitor() and every accessor (current_plan(), predicted(), next_cover(),
/// records(), exceedances(), region_exits(), ...), under the rule above;
/// the policy is then called from the caller's thread (Control, Monitor)
/// and the pool's at once, which NominalPolicy requires anyway. Reset()
/// and the destructor wait for the background work (and discard its
/// result and any error).
class RobustCoverMpc {
 public:
  /// The policy must outlive the controller. Throws InvalidArgumentError
  /// if the options are invalid (RobustCoverMpcOptions::Validate), or if
  /// rate_region or metric does not have the system's state dimension.
  RobustCoverMpc(const NominalPolicy& policy, RobustCoverMpcOptions options);
  /// Joins the worker threads.
  ~RobustCoverMpc();

  /// Starts at x0 (known within options.eps0) at time t0. Computes the
  /// covers of the first mouth and of the steady-state mouth R* once (a
  /// deployment would load them from a table; setup_seconds() says how long
  /// they took), plans from x0 and precomputes the plans for the first
  /// boundary.
  void Reset(const Eigen::VectorXd& x0, double t0 = 0.0);

  /// The input at time t in the current horizon [t_k, t_k + delta] when the
  /// true state is x.
  Eigen::VectorXd Control(double t, const Eigen::VectorXd& x) const;

  /// A measurement x(t) at time t inside the current horizon, t in [t_k, t_k
  /// + delta] (up to 1e-12 (|t_k| + delta) for rounding): compares
  /// |measured - xhat(t - t_k)| with R(t - t_k) plus the slack (InHorizonRecord)
  /// and returns the record. An exceedance is also appended to
  /// exceedances(); nothing else changes (the plan stays, see the header
  /// comment). The nominal state is integrated as IntegratePlan integrates
  /// it (two RK4 rollouts, steps h and h/2, never across a knot, at most
  /// delta / 4 long), continued from the previous call's time when t is
  /// later, so the measurements of a horizon in increasing time cost about
  /// one IntegratePlan to delta in all (an earlier t restarts from t_k); at
  /// t = t_k + delta it is predicted() with predicted_error(), so the check
  /// there is the boundary test. Throws InvalidArgumentError naming the
  /// argument before Reset, if t is not finite or outside the horizon, or
  /// if measured has the wrong size or is not finite.
  InHorizonRecord Monitor(double t, const Eigen::VectorXd& measured);

  /// The boundary t_{k+1}: takes the measured state, chooses the plan for
  /// the next horizon and precomputes the one after. Returns its record
  /// (also appended to records()).
  /// With asynchronous plans (RobustCoverMpcOptions::asynchronous_plans)
  /// it first waits for the plans computed during the horizon and rethrows
  /// what the policy threw there (header comment, "Plans during the
  /// horizon"), before any change to the controller.
  const BoundaryRecord& Boundary(const Eigen::VectorXd& measured);

  /// Waits until the next boundary's plans are computed (returns at once
  /// with synchronous plans, or when they are done) and rethrows what the
  /// policy threw while computing them (later calls: a std::runtime_error
  /// naming it, until Reset()). Boundary() calls it
  /// first; a caller may call it to measure, or to learn of an error
  /// before the boundary. Returns the seconds it waited.
  double WaitForPlans();

  /// The plan applied in the current horizon and that horizon's start t_k.
  ///@{
  const NominalPlan& current_plan() const { return plan_; }
  double horizon_start() const { return t_start_; }
  ///@}
  /// The predicted end point of the current horizon (the current plan
  /// integrated to delta, IntegratePlan), the estimated bound on its
  /// integration error (PlanState::error_bound, Euclidean; the next
  /// boundary's BoundaryRecord::integration_error, which with a metric is
  /// it times sqrt(lambda_max(P))) and the radius of the tube mouth around
  /// it (in the tube's norm).
  ///@{
  const Eigen::VectorXd& predicted() const { return predicted_; }
  double predicted_error() const { return predicted_error_; }
  double tube_radius() const { return radius_; }
  ///@}
  /// The steady-state bound R* of (8) with eps = options.eps, at the rate
  /// options.TubeRate().
  double steady_bound() const;
  /// The first mouth's radius R1 = TubeRadius(eps0, mu, rate, delta), at the
  /// rate options.TubeRate().
  double first_bound() const;
  /// Every boundary since Reset, in order, and how many were violations.
  ///@{
  const std::vector<BoundaryRecord>& records() const { return records_; }
  int violations() const { return violations_; }
  ///@}
  /// Every Monitor() measurement since Reset that exceeded the tube, in
  /// order, and how many measurements Monitor() checked.
  ///@{
  const std::vector<InHorizonRecord>& exceedances() const { return exceedances_; }
  int monitored() const { return monitored_; }
  ///@}
  /// Every state and predicted mouth since Reset that left the rate region
  /// (RobustCoverMpcOptions::rate_region), in order; empty without one.
  const std::vector<RegionExitRecord>& region_exits() const { return region_exits_; }
  /// Time Reset spent computing covers before the loop started.
  double setup_seconds() const { return setup_seconds_; }
  /// The cover of the next tube mouth (translated to predicted()). With a
  /// metric an ellipsoid cover: ball.P and the norm of eps and of the
  /// certificate are P's (header comment, "A weighted norm").
  const BallCover& next_cover() const;
  /// The options and the policy given to the constructor.
  ///@{
  const RobustCoverMpcOptions& options() const { return options_; }
  const NominalPolicy& policy() const { return policy_; }
  ///@}

 private:
  struct Mouth;
  /// The background thread of asynchronous plans (defined in the .cc).
  class Background;
  /// The applied plan's nominal state at time s of the horizon from two RK4
  /// rollouts (steps h and h/2), for Monitor.
  struct Track {
    double s = 0.0;  ///< time reached, from the horizon's start
    Eigen::VectorXd coarse, fine;
    int fine_steps = 0;
    double scale = 0.0;  ///< max over the fine steps of |x| + h |xhat'|
    bool finite = true;
  };
  /// Advances track_ to s in [0, delta] (from 0 if s < track_.s); leaves it
  /// unchanged if the policy throws.
  void AdvanceTrack(double s);
  void Predict();
  /// The next mouth's cover, translated to predicted_, then its N plans:
  /// at once, or started in the background (asynchronous_plans).
  void Precompute();
  /// The N plans from the centres of next_cover_ into next_plans_ (on the
  /// pool), with their wall time in next_policy_seconds_.
  void ComputePlans();
  /// start_excess_ e^{rate s}: the widening of R(s) by a start beyond eps.
  double StartExcessAt(double s) const;
  std::shared_ptr<const Mouth> MouthFor(double radius, double* seconds);
  /// |v| in the tube's norm: |U v| with a metric, else Euclidean.
  double Norm(const Eigen::VectorXd& v) const;
  /// The radius eps' < eps at which a mouth of radius R is covered in the
  /// y = U x coordinates (header comment, "A weighted norm"); eps without
  /// a metric.
  double CoverEps(double radius) const;
  /// The Euclidean cover of B(0, R) in the y coordinates as the ellipsoid
  /// cover of {|x|_P <= R} at eps (centres, frame, witness mapped by
  /// U^{-1}; the gap raised by the P-norm's rounding allowance).
  BallCover MappedToMetric(const BallCover& euclidean) const;
  /// The relative rounding of the tests' norms: 64 DBL_EPSILON, plus the
  /// P-norm's allowance alpha with a metric.
  double RoundingUnit() const;
  /// The rate region's checks (RobustCoverMpcOptions::rate_region): of a
  /// measured state (returns Region::Excess, 0 without a region) and of the
  /// mouth B(predicted(), tube_radius()) (returns whether it is not shown
  /// inside); each exit is appended to region_exits_.
  double CheckStateInRegion(double time, const Eigen::VectorXd& x);
  bool CheckMouthInRegion();

  const NominalPolicy& policy_;
  RobustCoverMpcOptions options_;
  /// The metric's parts (empty and 1, 1, 0 without one): the symmetric part
  /// P of options_.metric, its Cholesky factor U (P = U'U, upper
  /// triangular) and U^{-1}, sqrt(lambda_max(P)) (a Euclidean length to a
  /// P-norm bound), 1 / sqrt(lambda_min(P)) (a P-norm radius to a
  /// Euclidean one) and the P-norm's rounding allowance alpha.
  ///@{
  Eigen::MatrixXd metric_P_, metric_U_, metric_U_inv_;
  double metric_sqrt_max_ = 1.0;
  double metric_inv_sqrt_min_ = 1.0;
  double metric_alpha_ = 0.0;
  ///@}
  ThreadPool pool_;
  NominalPlan plan_;  ///< applied in the current horizon
  double t_start_ = 0.0;
  int k_ = 0;
  Eigen::VectorXd predicted_;
  double predicted_error_ = 0.0;  ///< IntegratePlan's bound for predicted_
  /// (d - eps) when the chosen centre lay at d > eps, else 0; the tolerance
  /// at s adds it times e^{rate s} (BoundaryRecord::tolerance).
  double start_excess_ = 0.0;
  /// The start uncertainty of the current horizon: eps, or eps0 after Reset
  /// and after a violation. R(s) of the horizon grows from it.
  double start_uncertainty_ = 0.0;
  double radius_ = 0.0;
  /// Precomputed for the next boundary.
  std::shared_ptr<const Mouth> mouth_;
  BallCover next_cover_;
  std::vector<NominalPlan> next_plans_;
  double next_cover_seconds_ = 0.0;
  double next_policy_seconds_ = 0.0;
  std::map<double, std::shared_ptr<const Mouth>> mouths_;  ///< by R
  std::vector<BoundaryRecord> records_;
  int violations_ = 0;
  std::vector<InHorizonRecord> exceedances_;
  int monitored_ = 0;
  std::vector<RegionExitRecord> region_exits_;
  Track track_;  ///< restarted at each new plan (Predict)
  double setup_seconds_ = 0.0;
  /// The what() of an exception the policy threw while computing the plans
  /// in the background, once it was rethrown; until Reset().
  std::optional<std::string> plans_error_;
  /// Last, so that it is destroyed (and its work joined) first.
  std::unique_ptr<Background> background_;
};

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_ROBUST_COVER_MPC_H_
