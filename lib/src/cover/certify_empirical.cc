// Copyright 2026 The spherecover Authors.
// CertifyEmpirical (sampling plus adversarial ascent, any dim), VerifyCover
// and the helpers shared with certify_exact.cc. No CGAL here.
#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cover/certify_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"

namespace spherecover {

bool VerifyOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string empirical_why;
  if (std::isnan(exact_max_work)) {
    os << "VerifyOptions::exact_max_work = " << exact_max_work
       << " must not be NaN (0 or less: never exact above 3-D)";
  } else if (exact_max_centres < 0) {
    os << "VerifyOptions::exact_max_centres = " << exact_max_centres << " must be >= 0";
  } else if (!empirical.IsValid(&empirical_why)) {
    os << "VerifyOptions::empirical: " << empirical_why;
  } else {
    return true;
  }
  if (why != nullptr) *why = os.str();
  return false;
}
namespace internal {

void ValidateCoverForCheck(const BallCover& cover) {
  cover.ball.Validate();
  if (!std::isfinite(cover.eps) || !(cover.eps > 0)) {
    std::ostringstream os;
    os << "cover: eps = " << cover.eps << " must be finite and > 0";
    throw InvalidArgumentError(os.str());
  }
  if (cover.centers.cols() == 0) throw InvalidArgumentError("cover: centers is empty");
  if (cover.centers.rows() != cover.ball.dim()) {
    std::ostringstream os;
    os << "cover: centers have dimension " << cover.centers.rows() << ", ball has dimension "
       << cover.ball.dim();
    throw InvalidArgumentError(os.str());
  }
  if (!cover.centers.allFinite()) throw InvalidArgumentError("cover: a centre is not finite");
}

EuclideanCover ToEuclidean(const BallCover& cover) {
  EuclideanCover e;
  e.radius = cover.ball.radius;
  e.origin = cover.ball.center;
  // Relative to the ball's centre first: a centre x_i near c has
  // fl(x_i - c) = x_i - c exactly in every coordinate where x_i and c are
  // within a factor of 2 (Sterbenz), and to a relative 2^-53 of |x_i - c|
  // elsewhere, so the gap is computed to the rounding of R and eps and not
  // of |c| (which may be 1e15 times larger).
  e.centers = cover.centers.colwise() - cover.ball.center;
  e.center = Eigen::VectorXd::Zero(cover.ball.dim());
  if (!e.centers.allFinite()) {
    throw InvalidArgumentError(
        "cover: a centre's offset from the ball's centre overflows a double");
  }
  if (cover.ball.euclidean()) return e;
  // |x|_P^2 = x' L L' x = |L' x|^2.
  Eigen::LLT<Eigen::MatrixXd> llt(cover.ball.P);
  e.Lt = llt.matrixU();
  e.centers = e.Lt * e.centers;
  return e;
}

namespace {

// cond_2(P) from its eigenvalues; infinity when the smallest is not
// resolved from zero at double precision.
double Condition(const Eigen::MatrixXd& P) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().maxCoeff();
  const double resolved = 2.0 * P.rows() * std::numeric_limits<double>::epsilon() * hi;
  return lo > resolved ? hi / lo : std::numeric_limits<double>::infinity();
}

}  // namespace

double MetricAllowance(const Ball& ball) {
  if (ball.euclidean()) return 0.0;
  const double n = ball.dim(), u = std::numeric_limits<double>::epsilon() / 2;
  const double kappa = Condition(ball.P);
  const double alpha = 2.0 * (n * (n + 1.0) * u * kappa + n * u * std::sqrt(kappa));
  if (!(alpha <= kMaxMetricAllowance)) {
    std::ostringstream os;
    os << std::setprecision(3) << "ball: P has condition number " << kappa
       << ", so its norm is known in double precision only to a relative " << alpha
       << " (more than " << kMaxMetricAllowance
       << "), too coarse to certify a cover: rescale the coordinates so that P "
       << "is better conditioned";
    throw InvalidArgumentError(os.str());
  }
  return alpha;
}

double MetricGapBound(const Ball& ball, double gap, double eps, double alpha) {
  return alpha == 0.0 ? gap : gap * (1.0 + alpha) + alpha * (ball.radius + 2.0 * eps);
}

double ApplyMetricAllowance(const BallCover& cover, Certificate* certificate) {
  if (cover.ball.euclidean()) return 0.0;
  const double alpha = MetricAllowance(cover.ball);
  const double computed = certificate->max_gap;
  certificate->max_gap = MetricGapBound(cover.ball, computed, cover.eps, alpha);
  certificate->covered = GapCovered(certificate->max_gap, cover.eps);
  std::ostringstream os;
  os << std::setprecision(17)
     << "; ellipsoid: the largest gap computed in the coordinates of P's Cholesky factor, "
     << computed << ", raised by the P-norm's rounding allowance alpha = " << std::setprecision(3)
     << alpha << " (cond(P) = " << Condition(cover.ball.P)
     << ") to the bound gap (1 + alpha) + alpha (R + 2 eps)";
  certificate->method += os.str();
  return alpha;
}

Eigen::VectorXd EuclideanCover::ToOriginal(const Eigen::VectorXd& y) const {
  if (y.size() == 0) return y;
  if (Lt.size() == 0) return origin + y;
  return origin + Lt.triangularView<Eigen::Upper>().solve(y);
}

double NearestDistanceBruteForce(const Eigen::MatrixXd& centers, const Eigen::VectorXd& x) {
  return std::sqrt((centers.colwise() - x).colwise().squaredNorm().minCoeff());
}

namespace {

// A static kd-tree over the columns of a d x N matrix, exact nearest and
// radius queries (Friedman, Bentley & Finkel 1977). Immutable after
// construction; queries are const and thread-safe.
class KdTree {
 public:
  explicit KdTree(const Eigen::MatrixXd& pts) : pts_(pts), idx_(pts.cols()) {
    std::iota(idx_.begin(), idx_.end(), 0);
    if (!idx_.empty()) Build(0, static_cast<int>(idx_.size()));
  }

  // Index of a nearest point and its squared distance.
  std::pair<int, double> Nearest(const Eigen::VectorXd& x) const {
    std::pair<int, double> best{-1, std::numeric_limits<double>::infinity()};
    Search(0, x, &best);
    return best;
  }

  // Indices of all points with |p - x| <= r.
  void Within(const Eigen::VectorXd& x, double r, std::vector<int>* out) const {
    out->clear();
    Collect(0, x, r * r, out);
  }

 private:
  struct Node {
    int begin = 0, end = 0;  // range of idx_
    int axis = -1;           // -1: leaf
    double split = 0.0;
    int left = -1, right = -1;
  };
  static constexpr int kLeafSize = 8;

  int Build(int begin, int end) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{begin, end});
    if (end - begin <= kLeafSize) return id;
    // Split on the axis of largest spread at the median.
    const int d = static_cast<int>(pts_.rows());
    int axis = 0;
    double spread = -1;
    for (int a = 0; a < d; ++a) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int k = begin; k < end; ++k) {
        lo = std::min(lo, pts_(a, idx_[k]));
        hi = std::max(hi, pts_(a, idx_[k]));
      }
      if (hi - lo > spread) {
        spread = hi - lo;
        axis = a;
      }
    }
    if (!(spread > 0)) return id;  // all equal: leaf
    const int mid = (begin + end) / 2;
    std::nth_element(idx_.begin() + begin, idx_.begin() + mid, idx_.begin() + end,
                     [&](int a, int b) { return pts_(axis, a) < pts_(axis, b); });
    const double split = pts_(axis, idx_[mid]);
    const int left = Build(begin, mid);
    const int right = Build(mid, end);
    nodes_[id].axis = axis;
    nodes_[id].split = split;
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  void Search(int id, const Eigen::VectorXd& x, std::pair<int, double>* best) const {
    const Node& n = nodes_[id];
    if (n.axis < 0) {
      for (int k = n.begin; k < n.end; ++k) {
        const double d2 = (pts_.col(idx_[k]) - x).squaredNorm();
        if (d2 < best->second) *best = {idx_[k], d2};
      }
      return;
    }
    const double diff = x[n.axis] - n.split;
    const int near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    Search(near, x, best);
    if (diff * diff <= best->second) Search(far, x, best);
  }

  void Collect(int id, const Eigen::VectorXd& x, double r2, std::vector<int>* out) const {
    const Node& n = nodes_[id];
    if (n.axis < 0) {
      for (int k = n.begin; k < n.end; ++k) {
        if ((pts_.col(idx_[k]) - x).squaredNorm() <= r2) out->push_back(idx_[k]);
      }
      return;
    }
    const double diff = x[n.axis] - n.split;
    if (diff < 0 || diff * diff <= r2) Collect(n.left, x, r2, out);
    if (diff >= 0 || diff * diff <= r2) Collect(n.right, x, r2, out);
  }

  const Eigen::MatrixXd& pts_;
  std::vector<int> idx_;
  std::vector<Node> nodes_;
};

// Uniform double in [0, 1) from the top 53 bits (own mapping, so the stream
// is the same on every standard library).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Standard normal by Box-Muller.
double Normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

// Uniform in B(c, R): a uniform direction, radius R u^(1/n).
Eigen::VectorXd UniformInBall(const Eigen::VectorXd& c, double R, std::mt19937_64& rng) {
  const int n = static_cast<int>(c.size());
  Eigen::VectorXd g(n);
  double norm = 0;
  do {
    for (int k = 0; k < n; ++k) g[k] = Normal(rng);
    norm = g.norm();
  } while (!(norm > 0));
  return c + g * (R * std::pow(Uniform01(rng), 1.0 / n) / norm);
}

Eigen::VectorXd ProjectToBall(const Eigen::VectorXd& x, const Eigen::VectorXd& c, double R) {
  const double r = (x - c).norm();
  return r <= R ? x : Eigen::VectorXd(c + (x - c) * (R / r));
}

// Steepest ascent direction of f(x) = min_j |x - x_j| over the near-active
// centres: the minimum-norm point of the convex hull of their gradients
// (x - x_j)/|x - x_j| (Clarke subdifferential of a min of smooth functions),
// by Gilbert's algorithm.
Eigen::VectorXd AscentDirection(const Eigen::MatrixXd& Y, const Eigen::VectorXd& x,
                                const std::vector<int>& active, int nearest) {
  std::vector<Eigen::VectorXd> grads;
  grads.reserve(active.size() + 1);
  auto unit = [&](int j) {
    Eigen::VectorXd v = x - Y.col(j);
    const double nv = v.norm();
    return nv > 0 ? Eigen::VectorXd(v / nv) : Eigen::VectorXd(Eigen::VectorXd::Zero(x.size()));
  };
  grads.push_back(unit(nearest));
  for (int j : active) {
    if (j != nearest) grads.push_back(unit(j));
  }
  Eigen::VectorXd g = grads[0];
  for (int it = 0; it < 50; ++it) {
    int best = 0;
    double bd = grads[0].dot(g);
    for (std::size_t k = 1; k < grads.size(); ++k) {
      const double dk = grads[k].dot(g);
      if (dk < bd) {
        bd = dk;
        best = static_cast<int>(k);
      }
    }
    if (bd >= g.squaredNorm() - 1e-15) break;
    const Eigen::VectorXd diff = g - grads[best];
    const double t = std::clamp(g.dot(diff) / diff.squaredNorm(), 0.0, 1.0);
    g -= t * diff;
  }
  return g;
}

}  // namespace
}  // namespace internal

bool EmpiricalOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (samples < 1) {
    os << "EmpiricalOptions::samples = " << samples << " must be >= 1";
  } else if (ascent_starts < 0) {
    os << "EmpiricalOptions::ascent_starts = " << ascent_starts << " must be >= 0";
  } else if (ascent_starts > samples) {
    os << "EmpiricalOptions::ascent_starts = " << ascent_starts << " must be <= samples ("
       << samples << ")";
  } else if (!(max_seconds > 0)) {
    os << "EmpiricalOptions::max_seconds = " << max_seconds << " must be > 0";
  } else {
    return true;
  }
  if (why != nullptr) *why = os.str();
  return false;
}

double CertifyEmpiricalSeconds(const BallCover& cover, const EmpiricalOptions& options) {
  const double n = cover.centers.rows(), N = static_cast<double>(cover.centers.cols());
  const double query = std::min(2e-9 * std::pow(2.3, n) * std::log2(N + 2.0), 2e-9 * N * n);
  return (static_cast<double>(options.samples) + 100.0 * options.ascent_starts + N) * query;
}

Certificate CertifyEmpirical(const BallCover& cover, const EmpiricalOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError(why);
  internal::ValidateCoverForCheck(cover);
  const double estimate = CertifyEmpiricalSeconds(cover, options);
  if (estimate > options.max_seconds) {
    std::ostringstream os;
    os << std::setprecision(2) << "empirical check: " << options.samples << " samples and "
       << options.ascent_starts << " ascents over " << cover.count() << " centres in dimension "
       << cover.ball.dim() << " would take about " << estimate
       << " s (estimate; max_seconds = " << options.max_seconds << " s): use fewer samples";
    throw InvalidArgumentError(os.str());
  }
  const internal::EuclideanCover e = internal::ToEuclidean(cover);
  const Eigen::MatrixXd& Y = e.centers;
  const Eigen::VectorXd& c = e.center;
  const double R = e.radius;
  const internal::KdTree tree(Y);
  auto gap = [&](const Eigen::VectorXd& x) { return std::sqrt(tree.Nearest(x).second); };

  double best = -1;
  Eigen::VectorXd witness;
  auto consider = [&](const Eigen::VectorXd& x, double g) {
    if (g > best) {
      best = g;
      witness = x;
    }
  };

  // Uniform samples; keep the ascent_starts largest gaps as starts.
  std::mt19937_64 rng(options.seed);
  using Start = std::pair<double, Eigen::VectorXd>;
  std::vector<Start> starts;
  auto keep = [&](const Eigen::VectorXd& x, double g) {
    consider(x, g);
    if (options.ascent_starts == 0) return;
    auto cmp = [](const Start& a, const Start& b) { return a.first > b.first; };  // min-heap
    if (static_cast<int>(starts.size()) < options.ascent_starts) {
      starts.emplace_back(g, x);
      std::push_heap(starts.begin(), starts.end(), cmp);
    } else if (g > starts.front().first) {
      std::pop_heap(starts.begin(), starts.end(), cmp);
      starts.back() = {g, x};
      std::push_heap(starts.begin(), starts.end(), cmp);
    }
  };
  for (std::int64_t s = 0; s < options.samples; ++s) {
    const Eigen::VectorXd x = internal::UniformInBall(c, R, rng);
    keep(x, gap(x));
  }
  // The boundary points farthest from each centre (its antipode on the
  // sphere), where gaps at the rim of the ball are largest.
  for (int i = 0; i < Y.cols(); ++i) {
    const Eigen::VectorXd v = Y.col(i) - c;
    if (v.norm() > 0) {
      const Eigen::VectorXd a = c - v * (R / v.norm());
      keep(a, gap(a));
    }
  }

  // Adversarial ascent: projected steepest ascent of the distance to the
  // nearest centre, with the near-active set within the step size.
  std::vector<int> active;
  const double eps_scale = cover.eps;
  for (const Start& st : starts) {
    Eigen::VectorXd x = st.second;
    auto [nearest, d2] = tree.Nearest(x);
    double f = std::sqrt(d2);
    double step = 0.25 * std::max(f, eps_scale);
    for (int it = 0; it < 400 && step > 1e-12 * eps_scale; ++it) {
      tree.Within(x, f + step, &active);
      const Eigen::VectorXd g = internal::AscentDirection(Y, x, active, nearest);
      const double gn = g.norm();
      if (!(gn > 1e-12)) {
        step *= 0.5;
        continue;
      }
      const Eigen::VectorXd y = internal::ProjectToBall(x + (step / gn) * g, c, R);
      const auto [ny, dy2] = tree.Nearest(y);
      const double fy = std::sqrt(dy2);
      if (fy > f) {
        x = y;
        f = fy;
        nearest = ny;
        // Capped so that the near-active set stays local.
        step = std::min(1.5 * step, std::max(f, eps_scale));
      } else {
        step *= 0.5;
      }
    }
    consider(x, f);
  }

  Certificate cert;
  cert.kind = CertificateKind::kEmpirical;
  cert.max_gap = best;
  cert.witness = e.ToOriginal(witness);
  cert.covered = internal::GapCovered(best, cover.eps);
  cert.samples = options.samples;
  cert.seed = options.seed;
  std::ostringstream os;
  os << "empirical: " << options.samples << " uniform samples + " << Y.cols() << " antipodes, "
     << starts.size() << " ascents (seed " << options.seed << "); max_gap is a lower bound";
  cert.method = os.str();
  return cert;
}

Certificate VerifyCover(const BallCover& cover, const VerifyOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InvalidArgumentError("VerifyCover: " + why);
  internal::ValidateCoverForCheck(cover);
  // A P whose norm doubles cannot resolve is refused by every path, the
  // sampled one included.
  internal::MetricAllowance(cover.ball);
  if (cover.ball.dim() <= 3) return CertifyExact(cover);
  if (!(options.exact_max_work > 0)) return CertifyEmpirical(cover, options.empirical);
  if (cover.count() > options.exact_max_centres) {
    Certificate cert = CertifyEmpirical(cover, options.empirical);
    cert.method += "; the exact n-D check was not affordable (" + std::to_string(cover.count()) +
                   " centres > exact_max_centres = " + std::to_string(options.exact_max_centres) +
                   ")";
    return cert;
  }
  const internal::ExactNdResult exact = internal::CertifyExactNd(cover, options.exact_max_work);
  if (exact.completed) return exact.certificate;
  Certificate cert = CertifyEmpirical(cover, options.empirical);
  std::ostringstream os;
  os << "; the exact n-D check was not affordable (stopped at exact_max_work = "
     << options.exact_max_work << " after " << exact.face_tests << " face tests, " << exact.faces
     << " faces visited)";
  cert.method += os.str();
  return cert;
}

std::string BriefReport(const Certificate& certificate, double eps) {
  std::ostringstream os;
  // Six digits, unless they would print a gap just above eps as eps itself.
  auto six = [](double v) {
    std::ostringstream o;
    o << std::setprecision(6) << v;
    return o.str();
  };
  const bool hidden = certificate.max_gap > eps && six(certificate.max_gap) == six(eps);
  std::ostringstream gap_eps;
  gap_eps << std::setprecision(hidden ? 17 : 6);
  gap_eps << "max_gap = " << certificate.max_gap << " (eps = " << eps;
  if (!certificate.covered && certificate.max_gap > eps) {
    gap_eps << std::setprecision(3) << ", exceeded by " << (certificate.max_gap - eps) / eps
            << " eps";
  }
  gap_eps << ")";
  os << std::setprecision(6) << ToString(certificate.kind) << ": "
     << (certificate.covered ? "covered" : "NOT covered") << ", " << gap_eps.str();
  if (certificate.witness.size() > 0) {
    os << (certificate.witness_attains_gap ? " at (" : ", the deepest point known (");
    for (int k = 0; k < certificate.witness.size(); ++k) {
      os << (k ? ", " : "") << certificate.witness[k];
    }
    os << ")";
  }
  return os.str();
}

}  // namespace spherecover
