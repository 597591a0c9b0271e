// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/robust_cover_mpc.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "core/clock_internal.h"
#include "core/data_file_internal.h"
#include "core/json_internal.h"
#include "cover/certify_internal.h"
#include "mpc/metric_internal.h"
#include "mpc/plan_rk4_internal.h"
#include "spherecover/core/atomic_file.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/cover_io.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/refine.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::mpc {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << "robust cover MPC: " << field << " = " << value << " (" << rule << ")";
  throw InvalidArgumentError(os.str());
}

// Refinement is run only where it is affordable and certifiable exactly
// (2-D, 3-D) or at least quickly (small N); see refine.h.
constexpr int kMaxRefinedDim = 3;
constexpr int kMaxRefinedCount = 64;

// Rounding of the boundary test, in units of DBL_EPSILON (|measured| +
// |predicted| + R): the subtraction and norm of the deviation (a few units
// of the deviation in any dimension the library handles), the few ulps of R
// (tube.h) and the translation of the cover's centres by the predicted
// centre (one rounding of each coordinate). 64 leaves a wide margin and is
// still some 1e-14 for states of order 1, far below any integration error.
constexpr double kBoundaryRoundingUlps = 64.0;

// A measurement time may lie outside [t_k, t_k + delta] by this much times
// (|t_k| + delta): t_k is a sum of k deltas and t_k + delta a further sum,
// so a caller's own t_k + delta can differ from the controller's by a few
// ulps of |t_k|; 1e-12 is thousands of them and still far below any step
// of an integrator.
constexpr double kHorizonTimeSlack = 1e-12;

// A bound on the relative excess of a cached cover's radius over the mouth's
// R: the ratio is rounded up to 12 significant digits (at most 1e-11
// relative, CoverCache) and multiplied back by eps' (an ulp); 1e-10 leaves
// a wide margin at no measurable cost in eps'.
constexpr double kCachedRadiusExcess = 1e-10;

// The ball {|y|_P <= 1} of a metric, for the cover module's P-norm
// allowance (certify_internal.h).
Ball MetricBall(const Eigen::MatrixXd& P) {
  Ball b;
  b.center = Eigen::VectorXd::Zero(P.rows());
  b.radius = 1.0;
  b.P = P;
  return b;
}

// Whether the cover module can certify covers in the metric's norm (its
// rounding allowance, certify_internal.h); *why gets its refusal if not.
bool MetricAllowanceFits(const Eigen::MatrixXd& metric, std::string* why) {
  try {
    spherecover::internal::MetricAllowance(MetricBall(0.5 * (metric + metric.transpose())));
  } catch (const InvalidArgumentError& e) {
    *why = e.what();
    return false;
  }
  return true;
}

}  // namespace

const char* ToString(RobustCoverMpcOptions::CoverKind kind) {
  switch (kind) {
    case RobustCoverMpcOptions::CoverKind::kCentered:
      return "centered";
    case RobustCoverMpcOptions::CoverKind::kOptimized:
      return "optimized";
    case RobustCoverMpcOptions::CoverKind::kRefined:
      return "refined";
    case RobustCoverMpcOptions::CoverKind::kBest:
      return "best";
  }
  return "?";
}

bool RobustCoverMpcOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  // "field = value (rule)", as the controller's other messages.
  auto bad = [&os](const char* field, double value, const char* rule) {
    os << field << " = " << value << " (" << rule << ")";
  };
  if (!std::isfinite(delta) || delta <= 0) {
    bad("delta", delta, "must be finite and > 0");
  } else if (!std::isfinite(horizon) || (horizon != 0 && horizon < delta)) {
    bad("horizon", horizon, "must be 0 (= delta) or >= delta");
  } else if (!std::isfinite(eps) || eps <= 0) {
    bad("eps", eps, "must be finite and > 0");
  } else if (!std::isfinite(eps0) || eps0 < 0) {
    bad("eps0", eps0, "must be finite and >= 0");
  } else if (!std::isfinite(lipschitz) || lipschitz < 0) {
    bad("lipschitz", lipschitz, "must be finite and >= 0");
  } else if (tube_rate.has_value() && !std::isfinite(*tube_rate)) {
    bad("tube_rate", *tube_rate, "must be finite when set; negative is allowed");
  } else if (lipschitz_kind != "given" && lipschitz_kind != "estimated") {
    os << "lipschitz_kind = '" << lipschitz_kind << "' (must be 'given' or 'estimated')";
  } else if (threads < 0) {
    bad("threads", threads, "must be >= 0");
  } else if (const std::string rule = internal::MetricViolation(metric); !rule.empty()) {
    os << "metric = " << internal::MetricText(metric) << "; " << rule << ")";
  } else if (std::string allowance; metric.size() > 0 && !MetricAllowanceFits(metric, &allowance)) {
    os << "metric = " << internal::MetricText(metric)
       << "; too ill-conditioned for a certified cover: " << allowance << ")";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

void RobustCoverMpcOptions::Validate() const {
  if (std::string why; !IsValid(&why)) throw InvalidArgumentError("robust cover MPC: " + why);
}

// The Euclidean cover of B(0, R) (at eps, or at CoverEps(R) in the y = U x
// coordinates of a metric) with its nearest-centre index, and the cover the
// controller exposes: the same, or with a metric the ellipsoid cover of
// {|x|_P <= R} at eps, its centres mapped by U^{-1}.
struct RobustCoverMpc::Mouth {
  BallCover cover;
  std::unique_ptr<NearestCenterIndex> index;
  BallCover exposed;
};

// One job at a time on a thread of its own: ThreadPool::ParallelFor blocks
// its caller, so the controller's background work needs a caller that is
// not the controlling thread. The thread waits on a condition variable
// between horizons and calls the pool, which does the parallel work; it is
// started once, like the pool's workers, so a horizon pays no start-up.
class RobustCoverMpc::Background {
 public:
  Background() {
    thread_ = std::thread([this] { Loop(); });
  }
  /// Finishes a pending job first (the job refers to the controller).
  ~Background() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  /// Starts job; the previous one must have been waited for.
  void Start(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = std::move(job);
      pending_ = true;
      error_ = nullptr;
    }
    wake_.notify_one();
  }
  /// Waits for the job started last, if any, and returns what it threw
  /// (null if nothing). The mutex orders its writes before the caller's
  /// reads.
  std::exception_ptr Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return !pending_; });
    std::exception_ptr e = error_;
    error_ = nullptr;
    return e;
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || job_; });
      if (job_) {
        std::function<void()> job = std::move(job_);
        job_ = nullptr;
        lock.unlock();
        std::exception_ptr e;
        try {
          job();
        } catch (...) {
          e = std::current_exception();
        }
        lock.lock();
        error_ = e;
        pending_ = false;
        idle_.notify_all();
        continue;
      }
      if (stop_) return;
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::function<void()> job_;
  bool pending_ = false;  ///< a job was started and has not finished
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  ///< last: started once the rest is constructed
};

RobustCoverMpc::RobustCoverMpc(const NominalPolicy& policy, RobustCoverMpcOptions options)
    : policy_(policy),
      options_(std::move(options)),
      pool_((options_.Validate(), options_.threads)) {
  if (options_.horizon == 0) options_.horizon = options_.delta;
  if (options_.rate_region && options_.rate_region->dim() != policy_.system().state_dim()) {
    std::ostringstream os;
    os << "robust cover MPC: rate_region has dimension " << options_.rate_region->dim() << " ("
       << options_.rate_region->Describe() << "), but the system's state has dimension "
       << policy_.system().state_dim();
    throw InvalidArgumentError(os.str());
  }
  if (options_.metric.size() > 0) {
    if (options_.metric.rows() != policy_.system().state_dim()) {
      std::ostringstream os;
      os << "robust cover MPC: metric is " << options_.metric.rows() << "x"
         << options_.metric.cols() << ", but the system's state has dimension "
         << policy_.system().state_dim() << " (it must be n x n)";
      throw InvalidArgumentError(os.str());
    }
    metric_P_ = 0.5 * (options_.metric + options_.metric.transpose());
    const Eigen::LLT<Eigen::MatrixXd> llt(metric_P_);
    metric_U_ = llt.matrixU();
    metric_U_inv_ = metric_U_.triangularView<Eigen::Upper>().solve(
        Eigen::MatrixXd::Identity(metric_P_.rows(), metric_P_.cols()));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(metric_P_, Eigen::EigenvaluesOnly);
    metric_sqrt_max_ = std::sqrt(eig.eigenvalues().maxCoeff());
    metric_inv_sqrt_min_ = 1.0 / std::sqrt(eig.eigenvalues().minCoeff());
    metric_alpha_ = spherecover::internal::MetricAllowance(MetricBall(metric_P_));
  }
  if (options_.asynchronous_plans) background_ = std::make_unique<Background>();
}

double RobustCoverMpc::Norm(const Eigen::VectorXd& v) const {
  if (metric_U_.size() == 0) return v.norm();
  return (metric_U_.triangularView<Eigen::Upper>() * v).norm();
}

BallCover RobustCoverMpc::MappedToMetric(const BallCover& euclidean) const {
  // x = U^{-1} y maps B(0, R) onto {|x|_P <= R} and every Euclidean distance
  // in y to the P-distance in x, so the cover, its lattice frame (back =
  // U^{-1}, the cover module's frame of an ellipsoid, ball_cover.h) and its
  // witness map with it; the gap is raised by the P-norm's rounding
  // allowance as the exact checks raise it (ApplyMetricAllowance).
  BallCover x = euclidean;
  x.ball.P = metric_P_;
  x.eps = options_.eps;
  x.centers = metric_U_inv_ * euclidean.centers;
  if (x.frame.valid()) {
    x.frame.back =
        x.frame.back.size() == 0 ? metric_U_inv_ : Eigen::MatrixXd(metric_U_inv_ * x.frame.back);
  }
  if (x.certificate.witness.size() == x.ball.dim())
    x.certificate.witness = metric_U_inv_ * x.certificate.witness;
  const double computed = euclidean.certificate.max_gap;
  x.certificate.max_gap =
      spherecover::internal::MetricGapBound(x.ball, computed, x.eps, metric_alpha_);
  x.certificate.covered = euclidean.certificate.covered &&
                          spherecover::internal::GapCovered(x.certificate.max_gap, x.eps);
  std::ostringstream os;
  os << std::setprecision(17) << "; mapped to the metric P by x = U^{-1} y (P = U'U): the gap "
     << computed << " of the Euclidean cover at eps' = " << euclidean.eps
     << " raised by the P-norm's rounding allowance alpha = " << std::setprecision(3)
     << metric_alpha_ << " to gap (1 + alpha) + alpha (R + 2 eps)";
  x.certificate.method += os.str();
  x.method += ", metric P";
  return x;
}

double RobustCoverMpc::RoundingUnit() const {
  // The P-norm is known to a relative alpha only (docs/theory.md, 7b).
  return kBoundaryRoundingUlps * std::numeric_limits<double>::epsilon() + metric_alpha_;
}

double RobustCoverMpc::CoverEps(double radius) const {
  if (metric_U_.size() == 0) return options_.eps;
  // eps' (1 + alpha) + alpha (R' + 2 eps) = eps: the bound of the cover
  // module's exact checks (MetricGapBound, docs/theory.md, 7b) for a cover
  // whose computed gap is eps', on a cached ball of radius at most R'.
  const double a = metric_alpha_;
  return (options_.eps - a * (radius * (1.0 + kCachedRadiusExcess) + 2.0 * options_.eps)) /
         (1.0 + a);
}

const char* ToString(RegionExitRecord::What what) {
  switch (what) {
    case RegionExitRecord::What::kState:
      return "state";
    case RegionExitRecord::What::kMouth:
      return "mouth";
  }
  return "?";
}

double RobustCoverMpc::CheckStateInRegion(double time, const Eigen::VectorXd& x) {
  if (!options_.rate_region) return 0.0;
  const double excess = options_.rate_region->Excess(x);
  // Written so that a NaN excess counts as an exit, never as inside.
  if (!(excess <= 0.0)) {
    RegionExitRecord e;
    e.what = RegionExitRecord::What::kState;
    e.horizon = k_;
    e.time = time;
    e.point = x;
    e.excess = excess;
    region_exits_.push_back(std::move(e));
  }
  return excess;
}

bool RobustCoverMpc::CheckMouthInRegion() {
  if (!options_.rate_region) return false;
  // B(p, R) lies in the region when p is at least R deep (Region::Depth);
  // with a metric the ellipsoid {|x - p|_P <= R} lies in B(p, R /
  // sqrt(lambda_min(P))).
  const double euclidean_radius = radius_ * metric_inv_sqrt_min_;
  const double depth = predicted_.allFinite() ? options_.rate_region->Depth(predicted_)
                                              : std::numeric_limits<double>::quiet_NaN();
  if (depth >= euclidean_radius) return false;
  RegionExitRecord e;
  e.what = RegionExitRecord::What::kMouth;
  e.horizon = k_;
  e.time = t_start_ + options_.delta;
  e.point = predicted_;
  e.excess = euclidean_radius - depth;
  e.radius = radius_;
  region_exits_.push_back(std::move(e));
  return true;
}

// The background work uses the pool and the members: joined before either
// goes.
RobustCoverMpc::~RobustCoverMpc() { background_.reset(); }

double RobustCoverMpc::WaitForPlans() {
  if (!background_) return 0.0;
  const auto start = std::chrono::steady_clock::now();
  const std::exception_ptr error = background_->Wait();
  const double waited = spherecover::internal::SecondsSince(start);
  if (error) {
    // The original once (an exception object from a binding, such as a
    // Python error, may be raised only once), then a runtime_error that
    // names it.
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      plans_error_ = e.what();
    } catch (...) {
      plans_error_ = "an exception that is not a std::exception";
    }
    std::rethrow_exception(error);
  }
  if (plans_error_) {
    throw std::runtime_error(
        "robust cover MPC: the policy threw while computing the plans for the next boundary (" +
        *plans_error_ + "); call Reset");
  }
  return waited;
}

double RobustCoverMpc::steady_bound() const {
  return SteadyStateBound(options_.eps, policy_.system().mu(), options_.TubeRate(), options_.delta);
}

double RobustCoverMpc::first_bound() const {
  return TubeRadius(options_.eps0, policy_.system().mu(), options_.TubeRate(), options_.delta);
}

const BallCover& RobustCoverMpc::next_cover() const {
  if (!mouth_) throw InvalidArgumentError("robust cover MPC: call Reset first");
  return next_cover_;
}

namespace {

// ratio rounded up to 12 significant digits (see CoverCache).
double RoundUpRatio(double ratio) {
  const double scale = std::pow(10.0, 11 - std::floor(std::log10(ratio)));
  double r = std::ceil(ratio * scale) / scale;
  while (r < ratio) r = std::nextafter(r, std::numeric_limits<double>::infinity());
  return r;
}

std::string CacheKey(int dim, double key_ratio, RobustCoverMpcOptions::CoverKind kind,
                     const std::string& lattice, std::uint64_t seed) {
  std::ostringstream key;
  key.precision(17);
  key << dim << '/' << key_ratio << '/' << ToString(kind) << '/' << lattice << '/' << seed;
  return key.str();
}

BallCover Scaled(const BallCover& unit, double eps, const Eigen::VectorXd& center) {
  BallCover c = unit;
  c.ball.radius *= eps;
  c.ball.center = center;
  c.eps = eps;
  c.centers *= eps;
  c.centers.colwise() += center;
  c.frame.scale *= eps;
  c.certificate.max_gap *= eps;
  if (c.certificate.witness.size() == center.size())
    c.certificate.witness = center + eps * c.certificate.witness;
  return c;
}

}  // namespace

std::shared_ptr<const CoverCache::Entry> CoverCache::Get(int dim, double ratio,
                                                         RobustCoverMpcOptions::CoverKind kind,
                                                         const std::string& lattice_name,
                                                         std::uint64_t seed, bool* computed) {
  if (!std::isfinite(ratio) || ratio <= 1.0)
    Fail("cover ratio R / eps", ratio, "must be finite and > 1");
  const double key_ratio = RoundUpRatio(ratio);
  const std::string key = CacheKey(dim, key_ratio, kind, lattice_name, seed);
  // Held while computing: concurrent requests for a new cover would only
  // compute it twice.
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = entries_.find(key); it != entries_.end()) {
    if (computed) *computed = false;
    return it->second.entry;
  }
  const auto start = std::chrono::steady_clock::now();
  auto entry = std::make_shared<Entry>();
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(dim);
  ball.radius = key_ratio;
  const Lattice* lattice = &Catalog::Default().Resolve(lattice_name, dim);
  using Kind = RobustCoverMpcOptions::CoverKind;
  LatticeCoverOptions lopt;
  lopt.seed = seed;
  lopt.placement = kind == Kind::kCentered ? LatticeCoverOptions::Placement::kCentered
                                           : LatticeCoverOptions::Placement::kOptimized;
  entry->cover = MakeLatticeCover(ball, 1.0, *lattice, lopt);
  const bool refine = kind == Kind::kRefined || (kind == Kind::kBest && dim <= kMaxRefinedDim &&
                                                 entry->cover.count() <= kMaxRefinedCount);
  if (refine) {
    RefineOptions ropt;
    ropt.seed = seed;
    RefineSummary summary = FewerBalls(ball, 1.0, *lattice, ropt);
    if (summary.cover.certificate.covered &&
        (kind == Kind::kRefined || summary.cover.count() < entry->cover.count())) {
      entry->cover = std::move(summary.cover);
      lattice = nullptr;
    }
  }
  entry->lattice = entry->cover.frame.valid() ? lattice : nullptr;
  entry->seconds = spherecover::internal::SecondsSince(start);
  if (computed) *computed = true;
  ++computed_;
  entries_.emplace(key, Slot{dim, key_ratio, kind, lattice_name, seed, entry});
  return entry;
}

std::size_t CoverCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

std::size_t CoverCache::computed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return computed_;
}

namespace {

constexpr const char* kCacheIndexName = "cover_cache.json";

std::string CoverFileName(std::size_t i) {
  std::ostringstream os;
  os << "cover-" << std::setw(3) << std::setfill('0') << i << ".json";
  return os.str();
}

RobustCoverMpcOptions::CoverKind KindFromName(const std::string& name, const std::string& file,
                                              const std::string& field) {
  using Kind = RobustCoverMpcOptions::CoverKind;
  for (Kind k : {Kind::kCentered, Kind::kOptimized, Kind::kRefined, Kind::kBest}) {
    if (name == ToString(k)) return k;
  }
  throw DataFileError(file, field,
                      "'" + name + "' is not one of centered, optimized, refined, best");
}

std::uint64_t UnsignedField(const nlohmann::json& v, const std::string& field,
                            const std::string& file) {
  if (!v.is_number_unsigned()) {
    throw DataFileError(file, field,
                        "expected a non-negative integer, got " + spherecover::internal::Shown(v));
  }
  return v.get<std::uint64_t>();
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The checks of CoverCache::Load on one cover against its key (the header
// comment): a stored cover is used for every mouth of its key without a
// further look, so a file that does not fit is refused here.
void CheckStoredCover(const BallCover& c, int dim, double ratio,
                      RobustCoverMpcOptions::CoverKind kind, const std::string& file) {
  auto fail = [&](const std::string& field, const std::string& why) {
    throw DataFileError(file, field, why);
  };
  auto shown = [](double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
  };
  if (c.ball.dim() != dim) {
    fail("dim", "is " + std::to_string(c.ball.dim()) + " but the index's key has dim " +
                    std::to_string(dim));
  }
  if (c.ball.radius != ratio) {
    fail("radius", "is " + shown(c.ball.radius) + " but the index's key has ratio " + shown(ratio));
  }
  if (!c.ball.center.isZero(0.0)) fail("ball_center", "must be the origin (a cache cover)");
  if (c.eps != 1.0) fail("eps", "is " + shown(c.eps) + ", a cache cover has eps = 1");
  if (!c.ball.euclidean()) fail("norm", "must be \"euclidean\" (a cache cover)");
  using Kind = RobustCoverMpcOptions::CoverKind;
  const bool lattice_method = c.method.rfind("lattice:", 0) == 0;
  const bool centered = lattice_method && EndsWith(c.method, ":centered");
  const bool optimized = lattice_method && EndsWith(c.method, ":optimized");
  const bool fits = kind == Kind::kCentered    ? centered
                    : kind == Kind::kOptimized ? optimized
                                               : optimized || !lattice_method;
  if (!fits) {
    fail("method",
         "'" + c.method + "' is not a cover of kind '" + ToString(kind) + "' (the index's key)");
  }
  const Certificate& cert = c.certificate;
  if (!cert.covered || !(cert.max_gap <= c.eps * (1.0 + kCoverTolerance))) {
    fail("certificate", "does not say covered with max_gap <= eps (covered " +
                            std::string(cert.covered ? "true" : "false") + ", max_gap " +
                            shown(cert.max_gap) + ")");
  }
  if (dim <= 3) {
    // Cheap next to computing the cover (CertifyExact: 1e4 centres in
    // 0.7 s in 3-D), and independent of what the file claims.
    const Certificate exact = CertifyExact(c);
    if (!exact.covered) {
      fail("centers", "do not cover the ball: the exact largest gap is " + shown(exact.max_gap) +
                          " > eps = 1");
    }
  }
}

}  // namespace

std::size_t CoverCache::Store(const std::string& dir, bool overwrite) const {
  namespace fs = std::filesystem;
  std::vector<Slot> slots;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& kv : entries_) slots.push_back(kv.second);
  }
  if (dir.empty())
    throw DataFileError(dir, "", "cannot store the cover cache: empty directory name");
  const fs::path root(dir);
  std::error_code ec;
  if (fs::exists(root, ec) && !fs::is_directory(root, ec))
    throw DataFileError(dir, "", "cannot store the cover cache: not a directory");
  fs::create_directories(root, ec);
  if (ec) throw DataFileError(dir, "", "cannot create the directory: " + ec.message());
  const std::string index_path = (root / kCacheIndexName).string();
  if (!overwrite) {
    // Checked for every file before any is written, so a refused store
    // leaves the directory as it was.
    std::vector<std::string> paths{index_path};
    for (std::size_t i = 0; i < slots.size(); ++i)
      paths.push_back((root / CoverFileName(i)).string());
    for (const std::string& p : paths) {
      if (fs::exists(p, ec)) throw DataFileError(p, "", "exists; pass overwrite to replace it");
    }
  }
  nlohmann::json covers = nlohmann::json::array();
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Slot& s = slots[i];
    const std::string name = CoverFileName(i);
    Provenance provenance;
    std::ostringstream command;
    command.precision(17);
    command << "CoverCache::Store: the cover of B(0, " << s.ratio << ") at eps 1, dim " << s.dim
            << ", cover " << ToString(s.kind) << ", lattice " << s.lattice << ", seed " << s.seed;
    provenance.command = command.str();
    provenance.seed = s.seed;
    WriteCoverFile((root / name).string(), s.entry->cover, provenance);
    nlohmann::json j = {{"file", name},
                        {"dim", s.dim},
                        {"ratio", s.ratio},
                        {"cover", ToString(s.kind)},
                        {"lattice", s.lattice},
                        {"seed", s.seed},
                        {"seconds", s.entry->seconds}};
    const LatticeFrame& f = s.entry->cover.frame;
    if (s.entry->lattice != nullptr && f.valid()) {
      nlohmann::json offset = nlohmann::json::array();
      for (Eigen::Index k = 0; k < f.offset.size(); ++k) offset.push_back(f.offset[k]);
      j["frame"] = {{"lattice", s.entry->lattice->name()}, {"scale", f.scale}, {"offset", offset}};
    }
    covers.push_back(j);
  }
  const nlohmann::json index = {{"format", kCoverCacheFormat}, {"covers", covers}};
  try {
    WriteFileAtomically(index_path, index.dump(2) + "\n", /*replace=*/overwrite);
  } catch (const std::system_error& e) {
    throw DataFileError(index_path, "", std::string("cannot write: ") + e.what());
  }
  return slots.size();
}

std::size_t CoverCache::Load(const std::string& dir) {
  namespace fs = std::filesystem;
  using spherecover::internal::Field;
  using spherecover::internal::Number;
  using spherecover::internal::String;
  const fs::path root(dir);
  const std::string index_path = (root / kCacheIndexName).string();
  const nlohmann::json index = spherecover::internal::ParseJson(
      spherecover::internal::ReadDataFile(index_path, spherecover::internal::kMaxCoverFileBytes),
      index_path);
  if (!index.is_object()) throw DataFileError(index_path, "", "expected a JSON object");
  const std::string format = String(Field(index, "format", index_path), "format", index_path);
  if (format != kCoverCacheFormat) {
    throw DataFileError(index_path, "format",
                        "'" + format + "' is not supported (expected " + kCoverCacheFormat + ")");
  }
  const nlohmann::json& covers = Field(index, "covers", index_path);
  if (!covers.is_array()) {
    throw DataFileError(index_path, "covers",
                        "expected an array, got " + spherecover::internal::Shown(covers));
  }
  std::map<std::string, Slot> loaded;
  for (std::size_t i = 0; i < covers.size(); ++i) {
    const nlohmann::json& e = covers[i];
    const std::string at = "covers[" + std::to_string(i) + "]";
    if (!e.is_object()) throw DataFileError(index_path, at, "expected an object");
    const std::string name =
        String(Field(e, "file", at + ".file", index_path), at + ".file", index_path);
    // A bare file name: the index names files of its own directory only.
    if (name.empty() || fs::path(name).filename().string() != name || name == "." || name == "..")
      throw DataFileError(index_path, at + ".file", "'" + name + "' is not a file name");
    const nlohmann::json& jdim = Field(e, "dim", at + ".dim", index_path);
    if (!jdim.is_number_integer() || jdim.get<std::int64_t>() < 1 ||
        jdim.get<std::int64_t>() > 1000000) {
      throw DataFileError(index_path, at + ".dim",
                          "expected an integer >= 1, got " + spherecover::internal::Shown(jdim));
    }
    Slot slot;
    slot.dim = jdim.get<int>();
    slot.ratio = Number(Field(e, "ratio", at + ".ratio", index_path), at + ".ratio", index_path);
    if (!(slot.ratio > 1.0) || RoundUpRatio(slot.ratio) != slot.ratio) {
      std::ostringstream os;
      os.precision(17);
      os << slot.ratio << " is not a ratio > 1 rounded up to 12 significant digits (CoverCache)";
      throw DataFileError(index_path, at + ".ratio", os.str());
    }
    slot.kind = KindFromName(
        String(Field(e, "cover", at + ".cover", index_path), at + ".cover", index_path), index_path,
        at + ".cover");
    slot.lattice =
        String(Field(e, "lattice", at + ".lattice", index_path), at + ".lattice", index_path);
    slot.seed = UnsignedField(Field(e, "seed", at + ".seed", index_path), at + ".seed", index_path);
    auto entry = std::make_shared<Entry>();
    if (e.contains("seconds")) {
      entry->seconds = Number(e.at("seconds"), at + ".seconds", index_path);
    }
    const std::string file = (root / name).string();
    entry->cover = ReadCoverFile(file);
    CheckStoredCover(entry->cover, slot.dim, slot.ratio, slot.kind, file);
    if (e.contains("frame")) {
      const std::string fat = at + ".frame";
      const nlohmann::json& f = e.at("frame");
      if (!f.is_object()) throw DataFileError(index_path, fat, "expected an object");
      const std::string lname =
          String(Field(f, "lattice", fat + ".lattice", index_path), fat + ".lattice", index_path);
      if (lname != entry->cover.lattice) {
        throw DataFileError(
            index_path, fat + ".lattice",
            "'" + lname + "' but the cover file says '" + entry->cover.lattice + "'");
      }
      const Lattice* lattice = nullptr;
      try {
        lattice = &Catalog::Default().Resolve(lname, slot.dim);
      } catch (const InvalidArgumentError& ex) {
        throw DataFileError(index_path, fat + ".lattice", ex.what());
      }
      if (slot.lattice != "best" && slot.lattice != lname) {
        throw DataFileError(index_path, fat + ".lattice",
                            "'" + lname + "' is not the key's lattice '" + slot.lattice + "'");
      }
      if (!lattice->covering_radius().has_value() || !(lattice->covering_radius()->squared > 0))
        throw DataFileError(index_path, fat + ".lattice", "'" + lname + "' has no covering radius");
      LatticeFrame frame;
      frame.scale =
          Number(Field(f, "scale", fat + ".scale", index_path), fat + ".scale", index_path);
      const double want = entry->cover.eps / std::sqrt(lattice->covering_radius()->squared);
      if (!(std::abs(frame.scale - want) <= 1e-9 * want)) {
        std::ostringstream os;
        os.precision(17);
        os << frame.scale << " is not eps / covering radius of " << lname << " = " << want;
        throw DataFileError(index_path, fat + ".scale", os.str());
      }
      const nlohmann::json& off = Field(f, "offset", fat + ".offset", index_path);
      if (!off.is_array() || static_cast<int>(off.size()) != slot.dim)
        throw DataFileError(index_path, fat + ".offset", "expected an array of dim numbers");
      frame.offset.resize(slot.dim);
      for (int k = 0; k < slot.dim; ++k)
        frame.offset[k] = Number(off[k], fat + ".offset[" + std::to_string(k) + "]", index_path);
      frame.back = Eigen::MatrixXd::Identity(slot.dim, slot.dim);
      // Every centre must be a point of the frame's lattice: the decoder
      // answers with lattice points, and one not among the centres would
      // not be found (nearest_center.h).
      const Eigen::MatrixXd basis_inv = lattice->basis().inverse();
      for (int j = 0; j < entry->cover.count(); ++j) {
        const Eigen::VectorXd k =
            basis_inv * (entry->cover.centers.col(j) / frame.scale) + frame.offset;
        if (!((k - k.array().round().matrix()).cwiseAbs().maxCoeff() <= 1e-6)) {
          throw DataFileError(file, "centers[" + std::to_string(j) + "]",
                              "is not a point of lattice " + lname + " in the index's frame");
        }
      }
      entry->cover.frame = std::move(frame);
      entry->lattice = lattice;
    } else if (entry->cover.method.rfind("lattice:", 0) == 0) {
      throw DataFileError(index_path, at + ".frame", "missing for the lattice cover " + name);
    }
    slot.entry = std::move(entry);
    loaded.emplace(CacheKey(slot.dim, slot.ratio, slot.kind, slot.lattice, slot.seed),
                   std::move(slot));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t added = 0;
  for (auto& kv : loaded) added += entries_.emplace(kv.first, std::move(kv.second)).second ? 1 : 0;
  return added;
}

std::shared_ptr<const RobustCoverMpc::Mouth> RobustCoverMpc::MouthFor(double radius,
                                                                      double* seconds) {
  if (auto it = mouths_.find(radius); it != mouths_.end()) {
    *seconds = 0.0;
    return it->second;
  }
  const auto start = std::chrono::steady_clock::now();
  const int n = policy_.system().state_dim();
  auto mouth = std::make_shared<Mouth>();
  const Lattice* lattice = nullptr;
  const bool metric = metric_U_.size() > 0;
  if (radius <= options_.eps) {
    // The mouth fits in one ball: its centre covers it (the paper's first
    // horizon, where R1 = eps). The gap is exactly R, in any norm: the
    // distance to the one centre is the deviation itself.
    BallCover& c = mouth->cover;
    c.ball.center = Eigen::VectorXd::Zero(n);
    c.ball.radius = radius;
    c.eps = options_.eps;
    c.centers = Eigen::MatrixXd::Zero(n, 1);
    c.method = "single ball";
    c.certificate.kind = CertificateKind::kExact;
    c.certificate.covered = true;
    c.certificate.max_gap = radius;
    c.certificate.witness = Eigen::VectorXd::Zero(n);
    c.certificate.witness[0] = radius;
    c.certificate.method = "R <= eps: the ball of radius eps at the centre contains the mouth";
    mouth->exposed = c;
    if (metric) {
      BallCover& x = mouth->exposed;
      x.ball.P = metric_P_;
      // A point at P-distance R from the centre: U^{-1} (R e_1).
      x.certificate.witness = metric_U_inv_.col(0) * radius;
      x.certificate.method =
          "R <= eps: the ellipsoid |x - c|_P <= eps at the centre contains the mouth";
    }
  } else {
    if (!options_.cover_cache) options_.cover_cache = std::make_shared<CoverCache>();
    const double eps_cover = CoverEps(radius);
    const auto entry = options_.cover_cache->Get(n, radius / eps_cover, options_.cover,
                                                 options_.lattice, options_.seed);
    mouth->cover = Scaled(entry->cover, eps_cover, Eigen::VectorXd::Zero(n));
    lattice = entry->lattice;
    mouth->exposed = metric ? MappedToMetric(mouth->cover) : mouth->cover;
  }
  mouth->index = std::make_unique<NearestCenterIndex>(mouth->cover, lattice);
  *seconds = spherecover::internal::SecondsSince(start);
  mouths_.emplace(radius, mouth);
  return mouth;
}

void RobustCoverMpc::Precompute() {
  // The cover stays on the calling thread in both modes: it is a cached
  // cover translated to predicted_ (microseconds), and next_cover() must be
  // readable during the horizon without waiting for the plans.
  mouth_ = MouthFor(radius_, &next_cover_seconds_);
  next_cover_ = mouth_->exposed;
  next_cover_.ball.center = predicted_;
  next_cover_.centers.colwise() += predicted_;
  if (next_cover_.certificate.witness.size() == predicted_.size())
    next_cover_.certificate.witness += predicted_;
  next_plans_.assign(static_cast<std::size_t>(next_cover_.count()), NominalPlan{});
  next_policy_seconds_ = 0.0;
  if (background_) {
    // Reads plan_, next_cover_ and options_, which nothing writes until the
    // next Boundary or Reset has joined it; writes next_plans_ and
    // next_policy_seconds_, which nothing reads before that.
    background_->Start([this] { ComputePlans(); });
  } else {
    ComputePlans();
  }
}

void RobustCoverMpc::ComputePlans() {
  const auto start = std::chrono::steady_clock::now();
  // The centres share the hub (the predicted mouth centre), from which a
  // policy may predict all N plans (NominalPolicy::PlanMany).
  std::vector<NominalPlan> plans = policy_.PlanMany(next_cover_.ball.center, next_cover_.centers,
                                                    options_.horizon, &plan_, pool_);
  if (plans.size() != next_plans_.size()) {
    std::ostringstream os;
    os << "robust cover MPC: policy '" << policy_.name() << "' returned " << plans.size()
       << " plans from PlanMany for " << next_plans_.size() << " centres";
    throw InvalidArgumentError(os.str());
  }
  next_plans_ = std::move(plans);
  next_policy_seconds_ = spherecover::internal::SecondsSince(start);
}

void RobustCoverMpc::AdvanceTrack(double s) {
  // Advanced on a copy: if the policy throws, the track stays where it was.
  Track next = track_;
  if (s < next.s || next.coarse.size() == 0) {
    next = Track{};
    next.coarse = plan_.start;
    next.fine = plan_.start;
  }
  if (s == next.s || !next.finite) {
    track_ = std::move(next);
    return;
  }
  // IntegratePlan's rules (mpc/plan_rk4_internal.h), from the last
  // measurement on: pieces never cross a knot, coarse steps of at most
  // delta / 4 and their halves.
  const std::vector<double> grid = internal::PlanBreakpoints(
      plan_, next.s, s, internal::kMergeRelative * std::max(s, options_.delta));
  const double longest = options_.delta / internal::kMinIntegrationSteps;
  next.finite =
      internal::AdvanceRk4(policy_, plan_, grid, longest, 1, &next.coarse, nullptr, nullptr) &&
      internal::AdvanceRk4(policy_, plan_, grid, longest, 2, &next.fine, &next.scale,
                           &next.fine_steps);
  next.s = s;
  track_ = std::move(next);
}

void RobustCoverMpc::Predict() {
  track_ = Track{};
  const PlanState p = IntegratePlan(policy_, plan_, options_.delta);
  if (p.state.allFinite() && std::isfinite(p.error_bound)) {
    predicted_ = p.state;
    predicted_error_ = p.error_bound;
  } else {
    // The nominal trajectory left the domain before delta. Its last finite
    // knot keeps the mouth and the plans finite; the infinite error makes
    // the next boundary a violation, so the controller re-plans there.
    predicted_ = plan_.StateAt(options_.delta);
    predicted_error_ = std::numeric_limits<double>::infinity();
  }
}

void RobustCoverMpc::Reset(const Eigen::VectorXd& x0, double t0) {
  const int n = policy_.system().state_dim();
  if (x0.size() != n || !x0.allFinite()) {
    std::ostringstream os;
    os << "robust cover MPC: x0 has size " << x0.size() << " (expected " << n
       << ") or is not finite";
    throw InvalidArgumentError(os.str());
  }
  if (!std::isfinite(t0)) Fail("t0", t0, "must be finite");
  // A restart: the plans still running for the old trajectory, and what
  // they threw, belong to it.
  if (background_) background_->Wait();
  plans_error_.reset();
  records_.clear();
  violations_ = 0;
  exceedances_.clear();
  monitored_ = 0;
  region_exits_.clear();
  k_ = 0;
  t_start_ = t0;
  start_uncertainty_ = options_.eps0;
  radius_ = first_bound();
  double first = 0.0, steady = 0.0;
  MouthFor(radius_, &first);
  MouthFor(steady_bound(), &steady);
  setup_seconds_ = first + steady;
  CheckStateInRegion(t0, x0);
  plan_ = policy_.Plan(x0, options_.horizon, nullptr);
  start_excess_ = 0.0;
  Predict();
  CheckMouthInRegion();
  Precompute();
}

Eigen::VectorXd RobustCoverMpc::Control(double t, const Eigen::VectorXd& x) const {
  return policy_.Control(plan_, t - t_start_, x);
}

double RobustCoverMpc::StartExcessAt(double s) const {
  // Only when there is an excess: 0 times an overflowing e^{rate s} is NaN.
  return start_excess_ > 0 ? start_excess_ * std::exp(options_.TubeRate() * s) : 0.0;
}

InHorizonRecord RobustCoverMpc::Monitor(double t, const Eigen::VectorXd& measured) {
  if (!mouth_) throw InvalidArgumentError("robust cover MPC: call Reset before Monitor");
  const double slack = kHorizonTimeSlack * (std::fabs(t_start_) + options_.delta);
  const double t_end = t_start_ + options_.delta;
  if (!(t >= t_start_ - slack && t <= t_end + slack)) {
    std::ostringstream os;
    os.precision(17);
    os << "robust cover MPC: Monitor: t = " << t << " (must be finite and in the current horizon ["
       << t_start_ << ", " << t_end << "])";
    throw InvalidArgumentError(os.str());
  }
  if (measured.size() != predicted_.size() || !measured.allFinite()) {
    std::ostringstream os;
    os << "robust cover MPC: Monitor: measured has size " << measured.size() << " (expected "
       << predicted_.size() << ") or is not finite";
    throw InvalidArgumentError(os.str());
  }
  InHorizonRecord rec;
  rec.horizon = k_;
  rec.time = t;
  // At or beyond the controller's own t_k + delta the elapsed time is delta
  // itself, not (t_k + delta) - t_k, which may differ from it by an ulp: the
  // check at the end of the horizon is then exactly the boundary's.
  rec.elapsed = t >= t_end ? options_.delta : std::clamp(t - t_start_, 0.0, options_.delta);
  rec.measured = measured;
  if (rec.elapsed == options_.delta) {
    // The mouth's centre and its bound: the check is the boundary test.
    rec.nominal = predicted_;
    rec.integration_error = predicted_error_;
  } else {
    // Continued from the previous measurement instead of IntegratePlan from
    // 0 each time: a horizon's measurements then cost about one
    // integration to delta, not one each. The estimate is IntegratePlan's
    // (docs/theory.md, 5a); the measurement times are merely further
    // breakpoints of the same two rollouts.
    AdvanceTrack(rec.elapsed);
    rec.nominal = track_.fine;
    const double rounding = internal::kRoundingUlpsPerStep *
                            std::numeric_limits<double>::epsilon() * track_.fine_steps *
                            std::max(track_.scale, track_.fine.norm());
    rec.integration_error = track_.finite ? (track_.coarse - track_.fine).norm() + rounding
                                          : std::numeric_limits<double>::infinity();
  }
  // A Euclidean bound, in the tube's norm: |v|_P <= sqrt(lambda_max(P)) |v|.
  rec.integration_error *= metric_sqrt_max_;
  rec.deviation = Norm(measured - rec.nominal);
  const double rate = options_.TubeRate();
  rec.tube_radius = TubeRadius(start_uncertainty_, policy_.system().mu(), rate, rec.elapsed);
  rec.excess = rec.deviation - rec.tube_radius;
  // The boundary test's slack at s (docs/theory.md, 5a): Theorem 1 bounds
  // the distance to the exact nominal state, which rec.nominal misses by its
  // integration error; a start beyond eps widens R(s) by its excess times
  // e^{rate s} (R is affine in the start uncertainty); and rounding.
  rec.tolerance =
      rec.integration_error + StartExcessAt(rec.elapsed) +
      RoundingUnit() *
          (Norm(measured) + (rec.nominal.allFinite() ? Norm(rec.nominal) : 0.0) + rec.tube_radius);
  // Written so that a NaN deviation or an infinite tolerance is an
  // exceedance, never a pass (as the boundary test).
  rec.exceeded =
      !(std::isfinite(rec.tolerance) && rec.deviation <= rec.tube_radius + rec.tolerance);
  rec.region_excess = CheckStateInRegion(t, measured);
  rec.outside_region = !(rec.region_excess <= 0.0);
  ++monitored_;
  if (rec.exceeded) exceedances_.push_back(rec);
  return rec;
}

const BoundaryRecord& RobustCoverMpc::Boundary(const Eigen::VectorXd& measured) {
  const auto entry = std::chrono::steady_clock::now();
  if (!mouth_) throw InvalidArgumentError("robust cover MPC: call Reset before Boundary");
  // Before anything changes: the plans of this boundary, and their error.
  const double waited = WaitForPlans();
  if (measured.size() != predicted_.size() || !measured.allFinite()) {
    std::ostringstream os;
    os << "robust cover MPC: measured state has size " << measured.size() << " (expected "
       << predicted_.size() << ") or is not finite";
    throw InvalidArgumentError(os.str());
  }
  BoundaryRecord rec;
  // The state ends the current horizon k_ (its exit record says so).
  rec.region_excess = CheckStateInRegion(t_start_ + options_.delta, measured);
  rec.outside_region = !(rec.region_excess <= 0.0);
  rec.k = ++k_;
  rec.time = t_start_ + options_.delta;
  rec.predicted = predicted_;
  rec.tube_radius = radius_;
  rec.measured = measured;
  rec.deviation = Norm(measured - predicted_);
  rec.n_centers = next_cover_.count();
  rec.cover_method = next_cover_.method;
  {
    std::ostringstream os;
    os << ToString(next_cover_.certificate.kind) << ", gap " << next_cover_.certificate.max_gap;
    rec.certificate = os.str();
  }
  rec.cover_seconds = next_cover_seconds_;
  rec.policy_seconds = next_policy_seconds_;
  rec.compute_seconds = next_cover_seconds_ + next_policy_seconds_;
  rec.fits_in_delta = rec.compute_seconds <= options_.delta;
  for (const NominalPlan& p : next_plans_) rec.plans_not_converged += p.converged ? 0 : 1;

  // Theorem 1 bounds the distance to the exact nominal state; predicted_ is
  // that state up to its integration error, which R does not contain. So
  // the deviation may exceed R by that error (and by rounding) without any
  // assumption failing: an attained bound would otherwise be flagged at
  // every boundary (docs/theory.md, 5a). A start farther than eps from the
  // plan's start (only within the previous tolerance) widens R by its excess
  // times e^{rate delta}.
  // With a metric the Euclidean integration error is converted to the
  // P-norm, |v|_P <= sqrt(lambda_max(P)) |v|.
  rec.integration_error = predicted_error_ * metric_sqrt_max_;
  rec.tolerance = rec.integration_error + StartExcessAt(options_.delta) +
                  RoundingUnit() * (Norm(measured) + Norm(predicted_) + radius_);
  const double tol = rec.tolerance;
  // Written so that a NaN deviation or an infinite tolerance (a prediction
  // that left the domain) is a violation, never a pass.
  rec.violation = !(std::isfinite(tol) && rec.deviation <= radius_ + tol);
  if (!rec.violation) {
    // The index holds the Euclidean cover; with a metric it is queried in
    // the coordinates y = U x, where its distances are the P-distances.
    const Eigen::VectorXd offset = measured - predicted_;
    const NearestCenterResult r = mouth_->index->Nearest(
        metric_U_.size() > 0 ? Eigen::VectorXd(metric_U_.triangularView<Eigen::Upper>() * offset)
                             : offset);
    rec.chosen = r.index;
    rec.chosen_center = next_cover_.centers.col(r.index);
    rec.chosen_distance = r.distance;
    rec.decoded = r.decoded;
    // The distance to the nearest centre is 1-Lipschitz in the state, so a
    // state within R + tol of the centre is within eps + tol of a centre of
    // a cover of B(p, R). Beyond that cannot happen for a certified cover; if
    // it does, do not pretend.
    if (!(r.distance <= options_.eps + tol)) rec.violation = true;
  }
  start_excess_ = 0.0;
  start_uncertainty_ = options_.eps;
  if (rec.violation) {
    ++violations_;
    rec.chosen = -1;
    // Recover: plan from the measured state itself (known within eps0).
    plan_ = policy_.Plan(measured, options_.horizon, &plan_);
    start_uncertainty_ = options_.eps0;
  } else {
    plan_ = std::move(next_plans_[static_cast<std::size_t>(rec.chosen)]);
    // R(s) is affine in the start uncertainty with slope e^{rate s}
    // (Theorem 1), so a start beyond eps adds its excess, scaled, to the
    // tolerances of the next horizon instead of changing R (and the cover).
    if (rec.chosen_distance > options_.eps) start_excess_ = rec.chosen_distance - options_.eps;
  }
  rec.plan_cost = plan_.cost;
  t_start_ += options_.delta;
  Predict();
  radius_ =
      TubeRadius(start_uncertainty_, policy_.system().mu(), options_.TubeRate(), options_.delta);
  rec.next_mouth_outside_region = CheckMouthInRegion();
  Precompute();
  rec.wait_seconds = waited;
  rec.asynchronous = background_ != nullptr;
  rec.boundary_seconds = spherecover::internal::SecondsSince(entry);
  records_.push_back(std::move(rec));
  return records_.back();
}

}  // namespace spherecover::mpc
