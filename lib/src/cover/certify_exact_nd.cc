// Copyright 2026 The spherecover Authors.
// CertifyExactNd: the largest gap of a cover in any dimension from the faces
// of the Voronoi diagram of its centres that meet the ball, enumerated
// depth-first over subsets of centres. No CGAL (CONTRIBUTING.md, "Layout and
// dependencies"): the faces are tested with the least-distance (NNLS) solver
// of the lattice clip (lattice_cover_internal.h, DistanceToCell). The
// candidate set is derived in docs/theory.md, section 7a, and in
// certificate.h.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "cover/certify_internal.h"
#include "cover/lattice_cover_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"

namespace spherecover {
namespace internal {
namespace {

constexpr double kMachineEps = std::numeric_limits<double>::epsilon();
// A new centre x_j whose offset d = x_j - x_s0 keeps less than this fraction
// of its length off the span of the subset's offsets is taken as affinely
// dependent on the subset. Exactly dependent subsets (the cross-polytope's
// {e1, -e1, e2, -e2}) carry no candidate of their own: an equidistant set
// of centres has the flat of any affinely independent subset spanning it
// (docs/theory.md, 7a), and rounding leaves them ~1e-16 off the span.
constexpr double kDependent = 1e-10;
// A face is dropped only when its proved distance from the ball's centre
// exceeds R (1 + this): the bound is rigorous up to the row rounding
// allowance below, and this covers the rounding of the final comparison.
constexpr double kFaceMargin = 1e-10;
// The allowance of the cheap flat test (see Visit), relative to R + max |x_i|
// and scaled by the flat's conditioning.
constexpr double kFlatMargin = 1e-9;
// Candidates that rounding put just outside the sphere are projected back
// when within this relative distance; the projection is added to their
// rounding allowance.
constexpr double kOutside = 1e-9;

struct Abort {};

class FaceEnumerator {
 public:
  FaceEnumerator(const Eigen::MatrixXd& Y, double R, double max_work)
      : Y_(Y),
        n_(static_cast<int>(Y.rows())),
        N_(static_cast<int>(Y.cols())),
        R_(R),
        max_work_(max_work) {
    M_ = 0.0;
    for (int i = 0; i < N_; ++i) M_ = std::max(M_, Y_.col(i).norm());
    // Per-row allowance for the rounding of a face's rows (unit normal and
    // offset, each a few n-term dot products of numbers of size <= M), in
    // distance within |y| <= R: |dn| R + |dd| <= 32 (n + 2) eps (R + 2 M).
    delta_ = 32.0 * (n_ + 2) * kMachineEps * (R_ + 2.0 * M_);
    faces_by_size_.assign(static_cast<std::size_t>(n_ + 1), 0);
  }

  void Run() {
    for (int i = 0; i < N_; ++i) {
      std::vector<int> S = {i};
      if (!FaceMeetsBall(S)) continue;
      Visit(&S, Eigen::MatrixXd(n_, 0), Eigen::VectorXd(0), Eigen::VectorXd::Zero(n_), 1.0);
    }
  }

  double work() const { return work_; }
  double best() const { return best_; }
  double upper() const { return upper_; }
  const Eigen::VectorXd& witness() const { return witness_; }
  std::int64_t faces() const { return faces_; }
  std::int64_t face_tests() const { return face_tests_; }
  std::int64_t flat_misses() const { return flat_misses_; }
  std::int64_t candidates() const { return candidates_; }
  const std::vector<std::int64_t>& faces_by_size() const { return faces_by_size_; }

 private:
  // f(y) = min_i |y - x_i| at a candidate y (projected into the ball if
  // rounding put it outside); err is its rounding allowance.
  void Evaluate(Eigen::VectorXd y, double err) {
    const double r = y.norm();
    if (r > R_) {
      if (r > R_ * (1.0 + kOutside)) return;
      y *= R_ / r;
      err += r - R_;
    }
    double d2 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < N_; ++i) d2 = std::min(d2, (Y_.col(i) - y).squaredNorm());
    const double f = std::sqrt(d2);
    ++candidates_;
    if (f > best_ || witness_.size() == 0) {
      best_ = f;
      witness_ = y;
    }
    upper_ = std::max(upper_, f + err);
  }

  // Whether the face F_S = {y : |y - x_s| equal for s in S, <= |y - x_j|
  // for j not in S} may meet the ball B(0, R): false only when a rigorous
  // lower bound on dist(0, F_S) exceeds R. The equalities enter as pairs of
  // opposite halfspaces; any multipliers u >= 0 of the least-distance solve
  // combine the rows into one valid inequality (A'u).y <= u'd, so every y
  // of the face has |y| >= (u'(-d) - |u|_1 delta) / |A'u| whatever the
  // solver's accuracy, delta bounding the rounding of the rows.
  bool FaceMeetsBall(const std::vector<int>& S) {
    const int s0 = S[0];
    const int k = static_cast<int>(S.size()) - 1;
    const int m = 2 * k + (N_ - k - 1);
    const double work = static_cast<double>(m) * n_ * n_;
    if (work_ + work > max_work_) throw Abort{};
    work_ += work;
    ++face_tests_;
    std::vector<char> in(static_cast<std::size_t>(N_), 0);
    for (int s : S) in[static_cast<std::size_t>(s)] = 1;
    CellGeometry cell;
    cell.n = n_;
    cell.normals.resize(m, n_);
    cell.offsets.resize(m);
    int row = 0;
    double maxh = -std::numeric_limits<double>::infinity();
    auto add = [&](int j, double sign) {
      const Eigen::VectorXd d = Y_.col(j) - Y_.col(s0);
      const double len = d.norm();
      const Eigen::VectorXd unit = d / len;
      const double off = unit.dot(0.5 * (Y_.col(j) + Y_.col(s0)));
      cell.normals.row(row) = sign * unit.transpose();
      cell.offsets[row] = sign * off;
      maxh = std::max(maxh, -sign * off);
      ++row;
    };
    for (int i = 1; i <= k; ++i) {
      add(S[static_cast<std::size_t>(i)], 1.0);
      add(S[static_cast<std::size_t>(i)], -1.0);
    }
    for (int j = 0; j < N_; ++j) {
      if (!in[static_cast<std::size_t>(j)]) add(j, 1.0);
    }
    if (m == 0) return true;  // one centre: its cell is the whole space
    double lower = maxh - delta_;
    if (lower > R_ * (1.0 + kFaceMargin)) return false;
    const CellDistance cd = DistanceToCell(cell, Eigen::VectorXd::Zero(n_));
    if (cd.lambda.size() == m) {
      const Eigen::VectorXd& u = cd.lambda;
      const double gn = (cell.normals.transpose() * u).norm();
      const double uh = -u.dot(cell.offsets) - u.lpNorm<1>() * delta_;
      if (uh > 0) {
        lower = std::max(lower, gn > 0 ? uh / gn : std::numeric_limits<double>::infinity());
      }
    }
    return !(lower > R_ * (1.0 + kFaceMargin));
  }

  // S: a subset whose face meets the ball. Q (n x k): an orthonormal basis of
  // the span of x_s - x_s0 (s in S); a: p = Q a is the point of the flat A_S
  // of points equidistant from S nearest to the ball's centre 0; kappa: the
  // largest |d| / (its part off the span) met in building Q, which scales the
  // rounding of p.
  void Visit(std::vector<int>* S, const Eigen::MatrixXd& Q, const Eigen::VectorXd& a,
             const Eigen::VectorXd& p, double kappa) {
    const int k = static_cast<int>(S->size()) - 1;
    ++faces_;
    ++faces_by_size_[static_cast<std::size_t>(k)];
    const int s0 = (*S)[0];
    // The candidates' rounding allowance, a first-order estimate: p and w
    // are a few (n + 1)-term dot products of numbers of size <= R + M per
    // Gram-Schmidt step, amplified by at most kappa (docs/theory.md, 7a).
    const double err = 8.0 * (n_ + 1) * kMachineEps * kappa * (R_ + M_);
    if (k == n_) {
      Evaluate(p, err);  // a Voronoi vertex
      return;
    }
    // On the sub-sphere A_S n sphere (centre p, radius rho, in the directions
    // orthogonal to Q) |y - x_s0|^2 = R^2 + |x_s0|^2 - 2 y.x_s0 is linear in
    // y: its critical points are p +- rho w, w the unit part of x_s0 off the
    // span (any unit direction off the span when that part vanishes and the
    // distance is constant there).
    const double rho = std::sqrt(std::max(0.0, R_ * R_ - p.squaredNorm()));
    Eigen::VectorXd w = Y_.col(s0) - Q * (Q.transpose() * Y_.col(s0));
    if (!(w.norm() > 1e-12 * (R_ + M_))) {
      int best = 0;
      double best_norm = -1.0;
      for (int e = 0; e < n_; ++e) {
        Eigen::VectorXd v = Eigen::VectorXd::Unit(n_, e);
        v -= Q * (Q.transpose() * v);
        if (v.norm() > best_norm) {
          best_norm = v.norm();
          best = e;
        }
      }
      w = Eigen::VectorXd::Unit(n_, best);
      w -= Q * (Q.transpose() * w);
    }
    w.normalize();
    Evaluate(p - rho * w, err);
    Evaluate(p + rho * w, err);

    Eigen::MatrixXd Q2(n_, k + 1);
    Q2.leftCols(k) = Q;
    Eigen::VectorXd a2(k + 1);
    a2.head(k) = a;
    for (int j = S->back() + 1; j < N_; ++j) {
      const Eigen::VectorXd d = Y_.col(j) - Y_.col(s0);
      const double len = d.norm();
      Eigen::VectorXd r = Q.transpose() * d;
      Eigen::VectorXd v = d - Q * r;
      const Eigen::VectorXd r2 = Q.transpose() * v;  // one reorthogonalisation
      v -= Q * r2;
      r += r2;
      const double rkk = v.norm();
      if (!(rkk > kDependent * len)) continue;
      // D'p = b with b_j = d.(x_j + x_s0)/2 and D = Q R: the new coefficient
      // by forward substitution.
      const double b = d.dot(0.5 * (Y_.col(j) + Y_.col(s0)));
      const double anew = (b - r.dot(a)) / rkk;
      const Eigen::VectorXd q = v / rkk;
      const Eigen::VectorXd p2 = p + anew * q;
      const double kappa2 = std::max(kappa, len / rkk);
      // The flat misses the ball: so does the face. A cheap necessary test,
      // not a proved one, so its allowance is some 1e4 times p's rounding
      // (kappa 2^-52 (R + M) per step); flats within it go to the rigorous
      // least-distance test.
      if (p2.norm() > R_ + kFlatMargin * kappa2 * (R_ + M_)) {
        ++flat_misses_;
        continue;
      }
      S->push_back(j);
      if (FaceMeetsBall(*S)) {
        Q2.col(k) = q;
        a2[k] = anew;
        Visit(S, Q2, a2, p2, kappa2);
      }
      S->pop_back();
    }
  }

  const Eigen::MatrixXd& Y_;
  int n_, N_;
  double R_;
  double max_work_, work_ = 0.0;
  double M_ = 0.0, delta_ = 0.0;
  double best_ = 0.0, upper_ = 0.0;
  Eigen::VectorXd witness_;
  std::int64_t faces_ = 0, face_tests_ = 0, flat_misses_ = 0, candidates_ = 0;
  std::vector<std::int64_t> faces_by_size_;
};

}  // namespace

ExactNdResult CertifyExactNd(const BallCover& cover, double max_work) {
  ValidateCoverForCheck(cover);
  MetricAllowance(cover.ball);  // refuses an unusable P before any work
  const auto t0 = std::chrono::steady_clock::now();
  const EuclideanCover e = ToEuclidean(cover);
  // Coincident centres have the same cell: keep one of each (their rows
  // would have no direction).
  std::vector<int> keep;
  for (int i = 0; i < e.centers.cols(); ++i) {
    bool dup = false;
    for (int j : keep) {
      if (e.centers.col(i) == e.centers.col(j)) {
        dup = true;
        break;
      }
    }
    if (!dup) keep.push_back(i);
  }
  // In units of R: the solver's and the tests' tolerances are then relative
  // ones whatever the scale of the ball.
  const double R = e.radius;
  Eigen::MatrixXd Y(e.centers.rows(), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t i = 0; i < keep.size(); ++i) {
    Y.col(static_cast<Eigen::Index>(i)) = e.centers.col(keep[i]) / R;
  }

  ExactNdResult out;
  FaceEnumerator en(Y, 1.0, max_work);
  try {
    en.Run();
    out.completed = true;
  } catch (const Abort&) {
    out.completed = false;
  }
  out.faces = en.faces();
  out.face_tests = en.face_tests();
  out.work = en.work();
  out.candidates = en.candidates();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Some cell meets the ball, so some candidate is evaluated; were none,
  // the caller falls back to the sampled check rather than report nothing.
  if (en.witness().size() == 0) out.completed = false;
  if (!out.completed) return out;
  out.upper = R * en.upper();
  Certificate& cert = out.certificate;
  cert.kind = CertificateKind::kExact;
  cert.max_gap = R * en.best();
  cert.witness = e.ToOriginal(R * en.witness());
  // The gap with its rounding allowance must be within eps.
  cert.covered = GapCovered(std::max(out.upper, cert.max_gap), cover.eps);
  std::ostringstream os;
  os.precision(17);
  os << "voronoi-nd (the faces of the centres' Voronoi diagram that meet the ball, enumerated"
     << " depth-first with least-distance pruning), N = " << cover.count() << ": " << en.faces()
     << " faces visited (by number of centres:";
  for (std::size_t s = 0; s < en.faces_by_size().size(); ++s) {
    os << (s ? ", " : " ") << en.faces_by_size()[s];
  }
  os << "), " << en.face_tests() << " face tests, " << en.flat_misses()
     << " flats outside the ball, " << en.candidates()
     << " candidates evaluated; largest gap + rounding allowance = " << out.upper;
  cert.method = os.str();
  if (!cover.ball.euclidean()) {
    const double alpha = ApplyMetricAllowance(cover, &cert);
    out.upper = MetricGapBound(cover.ball, out.upper, cover.eps, alpha);
    cert.covered = GapCovered(std::max(out.upper, cert.max_gap), cover.eps);
  }
  return out;
}

}  // namespace internal
}  // namespace spherecover
