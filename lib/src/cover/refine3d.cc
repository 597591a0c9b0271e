// Copyright 2026 The spherecover Authors.
// The 3-D search of MinimalCoveringRadius (spherecover/cover/refine.h): the
// exact largest gap of a configuration from its critical points, an
// epigraph polish on them with Ceres, shell starts and an iterated local
// search. Declared in refine.cc, which owns the public entry point.
#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "cover/refine_internal.h"
#include "spherecover/cover/refine.h"

namespace spherecover {
namespace internal {

// A critical point of the gap function g(x) = max_{|y| <= 1} min_i |y - x_i|
// of centres x (3 x N) for the current Voronoi structure. Every local
// maximum of min_i |y - x_i| over the ball is an extreme point of a Voronoi
// cell clipped to the ball at which the distance to the cell's centre is
// locally largest, so it is one of:
//   kVertex:   a Voronoi vertex inside the ball (the circumcentre of the
//              tetrahedron x_i, x_j, x_k, x_l);
//   kLine:     a point of the unit sphere on a Voronoi edge (the line of
//              points equidistant from x_i, x_j, x_k; `sign` picks the root);
//   kCircle:   the point of the circle (bisector plane of x_i, x_j) cut by
//              the sphere that is farthest from x_i (and x_j);
//   kAntipode: -x_i / |x_i|, the sphere point farthest from x_i.
// Each is kept only if no centre is nearer to it than its own ones.
struct CriticalPoint3D {
  enum class Type { kVertex, kLine, kCircle, kAntipode };
  Type type = Type::kVertex;
  int i = -1, j = -1, k = -1, l = -1;
  double sign = 1.0;
  double dist = 0.0;  // |p - x_i|
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

namespace {

Eigen::Vector3d UniformOnSphere(std::mt19937_64& rng) {
  Eigen::Vector3d v(Normal(rng), Normal(rng), Normal(rng));
  const double n = v.norm();
  return n > 0 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::UnitX();
}

Eigen::Vector3d UniformInBall(std::mt19937_64& rng) {
  return UniformOnSphere(rng) * std::cbrt(Uniform(rng));
}

// ---- Geometry, templated for the automatic derivatives -------------------

// Solves the 3 x 3 system A o = b by Cramer's rule; false if singular.
template <typename T>
bool Solve3(const T a[3][3], const T b[3], T o[3]) {
  const T det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  using ceres::abs;
  using std::abs;
  if (!(abs(det) > T(1e-18))) return false;
  o[0] =
      (b[0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
       a[0][1] * (b[1] * a[2][2] - a[1][2] * b[2]) + a[0][2] * (b[1] * a[2][1] - a[1][1] * b[2])) /
      det;
  o[1] = (a[0][0] * (b[1] * a[2][2] - a[1][2] * b[2]) -
          b[0] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
          a[0][2] * (a[1][0] * b[2] - b[1] * a[2][0])) /
         det;
  o[2] =
      (a[0][0] * (a[1][1] * b[2] - b[1] * a[2][1]) - a[0][1] * (a[1][0] * b[2] - b[1] * a[2][0]) +
       b[0] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])) /
      det;
  return true;
}

template <typename T>
T Dot(const T* a, const T* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// The circumcentre of x_i, x_j, x_k, x_l, relative to x_i.
template <typename T>
bool Circumcentre(const T* xi, const T* xj, const T* xk, const T* xl, T o[3]) {
  const T* q[3] = {xj, xk, xl};
  T a[3][3], b[3];
  for (int r = 0; r < 3; ++r) {
    T e[3];
    for (int d = 0; d < 3; ++d) e[d] = q[r][d] - xi[d];
    for (int d = 0; d < 3; ++d) a[r][d] = T(2) * e[d];
    b[r] = Dot(e, e);
  }
  return Solve3(a, b, o);
}

// The point of the unit sphere on the line equidistant from x_i, x_j, x_k
// (root `sign`), relative to x_i.
template <typename T>
bool LinePoint(const T* xi, const T* xj, const T* xk, double sign, T p[3]) {
  T e1[3], e2[3];
  for (int d = 0; d < 3; ++d) {
    e1[d] = xj[d] - xi[d];
    e2[d] = xk[d] - xi[d];
  }
  T w[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0]};
  T a[3][3], b[3] = {Dot(e1, e1), Dot(e2, e2), T(0)};
  for (int d = 0; d < 3; ++d) {
    a[0][d] = T(2) * e1[d];
    a[1][d] = T(2) * e2[d];
    a[2][d] = w[d];
  }
  T o[3];
  if (!Solve3(a, b, o)) return false;
  using std::sqrt;
  const T wn = sqrt(Dot(w, w));
  for (int d = 0; d < 3; ++d) {
    w[d] /= wn;
    o[d] += xi[d];  // absolute
  }
  const T bq = Dot(o, w);
  const T disc = bq * bq - (Dot(o, o) - T(1));
  if (disc < T(0)) return false;
  const T s = -bq + T(sign) * sqrt(disc + T(1e-300));
  for (int d = 0; d < 3; ++d) p[d] = o[d] + s * w[d] - xi[d];
  return true;
}

// The point of the circle where the bisector plane of x_i, x_j cuts the
// unit sphere that is farthest from x_i, relative to x_i.
template <typename T>
bool CirclePoint(const T* xi, const T* xj, T p[3]) {
  T n[3], m[3];
  for (int d = 0; d < 3; ++d) {
    n[d] = xj[d] - xi[d];
    m[d] = T(0.5) * (xi[d] + xj[d]);
  }
  using std::sqrt;
  const T nn = Dot(n, n);
  if (!(nn > T(1e-300))) return false;
  const T t = Dot(n, m) / nn;
  const T rc2 = T(1) - t * t * nn;
  if (!(rc2 > T(0))) return false;
  // u: the component of -x_i in the plane.
  T u[3];
  const T c = -Dot(xi, n) / nn;
  for (int d = 0; d < 3; ++d) u[d] = -xi[d] - c * n[d];
  const T un = sqrt(Dot(u, u) + T(1e-300));
  if (!(un > T(1e-12))) return false;
  const T rc = sqrt(rc2);
  for (int d = 0; d < 3; ++d) p[d] = t * n[d] + rc * u[d] / un - xi[d];
  return true;
}

template <typename T>
T Norm3(const T* v) {
  using std::sqrt;
  return sqrt(Dot(v, v) + T(1e-300));
}

// True if no centre is nearer to p than `own_d2` (squared), up to rounding.
bool Unbeaten(const Eigen::Matrix3Xd& x, const Eigen::Vector3d& p, double own_d2) {
  const double lim = own_d2 * (1.0 - 1e-11) - 1e-300;
  for (Eigen::Index k = 0; k < x.cols(); ++k) {
    if ((x.col(k) - p).squaredNorm() < lim) return false;
  }
  return true;
}

// False only if no point of the ball is equidistant from x_i, x_j, x_k
// with no centre nearer (by a margin far above rounding): then no Voronoi
// vertex of i, j, k and a fourth centre lies in the ball. The points
// equidistant from the three are a line o + s w; the ball and each further
// centre m cut it to an interval of s (|o + s w - x_m|^2 >= |o + s w - x_i|^2
// is linear in s).
bool EdgeMayMeetBall(const Eigen::Matrix3Xd& x, int i, int j, int k) {
  const Eigen::Vector3d xi = x.col(i);
  const Eigen::Vector3d e1 = x.col(j) - xi, e2 = x.col(k) - xi;
  const Eigen::Vector3d nrm = e1.cross(e2);
  double a[3][3], b[3] = {e1.squaredNorm(), e2.squaredNorm(), 0.0}, rel[3];
  for (int d = 0; d < 3; ++d) {
    a[0][d] = 2.0 * e1[d];
    a[1][d] = 2.0 * e2[d];
    a[2][d] = nrm[d];
  }
  if (!Solve3(a, b, rel)) return true;  // no pruning for a degenerate triple
  const Eigen::Vector3d o = xi + Eigen::Vector3d(rel[0], rel[1], rel[2]);
  const Eigen::Vector3d w = nrm.normalized();
  constexpr double kMargin = 1e-7;
  const double bq = o.dot(w), disc = bq * bq - (o.squaredNorm() - 1.0);
  if (disc < -kMargin) return false;
  const double sq = std::sqrt(std::max(0.0, disc));
  double lo = -bq - sq, hi = -bq + sq;
  const double own = (o - xi).squaredNorm();
  // Slack in the squared distances, far above the 1e-11 relative of Unbeaten.
  const double slack = 1e-9 * (own + 1.0);
  for (int m = 0; m < static_cast<int>(x.cols()); ++m) {
    if (m == i || m == j || m == k) continue;
    // a s + c >= 0, relaxed by the slack.
    const double am = 2.0 * w.dot(xi - x.col(m));
    const double cm = (o - x.col(m)).squaredNorm() - own + slack;
    if (am > 0.0) {
      lo = std::max(lo, -cm / am);
    } else if (am < 0.0) {
      hi = std::min(hi, -cm / am);
    } else if (cm < -kMargin) {
      return false;
    }
    if (lo > hi + kMargin) return false;
  }
  return true;
}

}  // namespace

std::vector<CriticalPoint3D> CriticalPoints3D(const Eigen::Matrix3Xd& x) {
  std::vector<CriticalPoint3D> cps;
  const int n = static_cast<int>(x.cols());
  auto col = [&](int i) { return x.col(i).data(); };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d xi = x.col(i);
    {  // antipode
      const double nx = xi.norm();
      const Eigen::Vector3d a = nx > 1e-300 ? Eigen::Vector3d(-xi / nx) : Eigen::Vector3d::UnitX();
      const double d2 = (a - xi).squaredNorm();
      if (Unbeaten(x, a, d2)) {
        CriticalPoint3D c;
        c.type = CriticalPoint3D::Type::kAntipode;
        c.i = i;
        c.p = a;
        c.dist = std::sqrt(d2);
        cps.push_back(c);
      }
    }
    for (int j = i + 1; j < n; ++j) {
      double rel[3];
      if (CirclePoint(col(i), col(j), rel)) {
        const Eigen::Vector3d p = xi + Eigen::Vector3d(rel[0], rel[1], rel[2]);
        const double d2 = (p - xi).squaredNorm();
        if (Unbeaten(x, p, d2)) {
          CriticalPoint3D c;
          c.type = CriticalPoint3D::Type::kCircle;
          c.i = i;
          c.j = j;
          c.p = p;
          c.dist = std::sqrt(d2);
          cps.push_back(c);
        }
      }
      // The bisector plane must meet the sphere for any j-k structure on it.
      const Eigen::Vector3d nij = x.col(j) - xi;
      if (!(nij.squaredNorm() > 0)) continue;
      const double tij = nij.dot(0.5 * (xi + x.col(j))) / nij.norm();
      if (std::abs(tij) > 1.0) continue;
      for (int k = j + 1; k < n; ++k) {
        for (double sign : {1.0, -1.0}) {
          if (LinePoint(col(i), col(j), col(k), sign, rel)) {
            const Eigen::Vector3d p = xi + Eigen::Vector3d(rel[0], rel[1], rel[2]);
            const double d2 = (p - xi).squaredNorm();
            if (Unbeaten(x, p, d2)) {
              CriticalPoint3D c;
              c.type = CriticalPoint3D::Type::kLine;
              c.i = i;
              c.j = j;
              c.k = k;
              c.sign = sign;
              c.p = p;
              c.dist = std::sqrt(d2);
              cps.push_back(c);
            }
          }
        }
        if (!EdgeMayMeetBall(x, i, j, k)) continue;
        for (int l = k + 1; l < n; ++l) {
          if (!Circumcentre(col(i), col(j), col(k), col(l), rel)) continue;
          const Eigen::Vector3d p = xi + Eigen::Vector3d(rel[0], rel[1], rel[2]);
          if (p.squaredNorm() > 1.0) continue;
          const double d2 = (p - xi).squaredNorm();
          if (Unbeaten(x, p, d2)) {
            CriticalPoint3D c;
            c.type = CriticalPoint3D::Type::kVertex;
            c.i = i;
            c.j = j;
            c.k = k;
            c.l = l;
            c.p = p;
            c.dist = std::sqrt(d2);
            cps.push_back(c);
          }
        }
      }
    }
  }
  return cps;
}

namespace {
const std::vector<Eigen::Vector3d>& SphereSamples();
}  // namespace

double Gap3D(const Eigen::Matrix3Xd& x) {
  double g = 0.0;
  for (const CriticalPoint3D& c : CriticalPoints3D(x)) g = std::max(g, c.dist);
  // A floor that holds whatever the enumeration misses: the nearest-centre
  // distance of any sphere point is at most the gap. Nearly coincident
  // centres (which the search reaches for N <= 3, where every configuration
  // has gap >= 1 and the iteration drifts to the origin) make the
  // circumcentres singular, so no critical point survives and the
  // enumeration alone would report a gap near 0. Where the enumeration is
  // complete the floor is below it and changes nothing.
  for (const Eigen::Vector3d& q : SphereSamples()) {
    g = std::max(g, std::sqrt((x.colwise() - q).colwise().squaredNorm().minCoeff()));
  }
  return g;
}

namespace {

struct Vertex3DCost {
  double sqrt_mu;
  template <typename T>
  bool operator()(const T* xi, const T* xj, const T* xk, const T* xl, const T* r, T* res) const {
    T o[3];
    res[0] = Circumcentre(xi, xj, xk, xl, o) ? Hinge(Norm3(o), r[0], sqrt_mu) : T(0);
    return true;
  }
};

struct Line3DCost {
  double sqrt_mu, sign;
  template <typename T>
  bool operator()(const T* xi, const T* xj, const T* xk, const T* r, T* res) const {
    T p[3];
    res[0] = LinePoint(xi, xj, xk, sign, p) ? Hinge(Norm3(p), r[0], sqrt_mu) : T(0);
    return true;
  }
};

struct Circle3DCost {
  double sqrt_mu;
  template <typename T>
  bool operator()(const T* xi, const T* xj, const T* r, T* res) const {
    T p[3];
    res[0] = CirclePoint(xi, xj, p) ? Hinge(Norm3(p), r[0], sqrt_mu) : T(0);
    return true;
  }
};

struct Antipode3DCost {
  double sqrt_mu;
  template <typename T>
  bool operator()(const T* xi, const T* r, T* res) const {
    res[0] = Hinge(T(1) + Norm3(xi), r[0], sqrt_mu);
    return true;
  }
};

}  // namespace

// The epigraph polish (as Polish2D in refine.cc): min r s.t. d_k(x) <= r
// over the critical points within 10 % of the largest, by an exterior
// penalty whose weight rises over the rounds, the structure recomputed
// between rounds. Returns the exact gap; the best iterate is kept.
double Polish3D(Eigen::Matrix3Xd* x, double* best_gap_io = nullptr) {
  const int n = static_cast<int>(x->cols());
  Eigen::Matrix3Xd best = *x;
  double best_gap = best_gap_io ? *best_gap_io : Gap3D(best);
  if (n < 2) return best_gap;
  for (double mu : {1e4, 1e6, 1e8, 1e10, 1e12}) {
    Eigen::Matrix3Xd cur = best;
    const std::vector<CriticalPoint3D> cps = CriticalPoints3D(cur);
    double r = 0.0;
    for (const CriticalPoint3D& c : cps) r = std::max(r, c.dist);
    ceres::Problem problem;
    const double sm = std::sqrt(mu);
    for (const CriticalPoint3D& c : cps) {
      if (c.dist < 0.9 * r) continue;
      double* xi = cur.col(c.i).data();
      switch (c.type) {
        case CriticalPoint3D::Type::kVertex:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<Vertex3DCost, 1, 3, 3, 3, 3, 1>(new Vertex3DCost{sm}),
              nullptr, xi, cur.col(c.j).data(), cur.col(c.k).data(), cur.col(c.l).data(), &r);
          break;
        case CriticalPoint3D::Type::kLine:
          problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Line3DCost, 1, 3, 3, 3, 1>(
                                       new Line3DCost{sm, c.sign}),
                                   nullptr, xi, cur.col(c.j).data(), cur.col(c.k).data(), &r);
          break;
        case CriticalPoint3D::Type::kCircle:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<Circle3DCost, 1, 3, 3, 1>(new Circle3DCost{sm}),
              nullptr, xi, cur.col(c.j).data(), &r);
          break;
        case CriticalPoint3D::Type::kAntipode:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<Antipode3DCost, 1, 3, 1>(new Antipode3DCost{sm}),
              nullptr, xi, &r);
          break;
      }
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RadiusCost, 1, 1>(new RadiusCost),
                             nullptr, &r);
    ceres::Solver::Options opts;
    opts.max_num_iterations = 100;
    opts.function_tolerance = 1e-15;
    opts.gradient_tolerance = 1e-16;
    opts.parameter_tolerance = 1e-15;
    opts.logging_type = ceres::SILENT;
    opts.num_threads = 1;
    opts.linear_solver_type = ceres::DENSE_QR;
    ceres::Solver::Summary summary;
    ceres::Solve(opts, &problem, &summary);
    const double g = Gap3D(cur);
    if (g < best_gap) {
      best_gap = g;
      best = cur;
    }
  }
  *x = best;
  if (best_gap_io) *best_gap_io = best_gap;
  return best_gap;
}

namespace {

// ---- The Chebyshev-centre iteration -----------------------------------------

bool InBall(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& p) {
  return (p - c).squaredNorm() <= r * r * (1.0 + 1e-12) + 1e-30;
}

// The smallest ball with a, b, c on its boundary (their circumcircle).
void Ball3(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
           Eigen::Vector3d* o, double* r) {
  const Eigen::Vector3d u = b - a, v = c - a, w = u.cross(v);
  const double w2 = w.squaredNorm();
  if (!(w2 > 1e-30 * u.squaredNorm() * v.squaredNorm())) {  // collinear: the widest pair
    *o = 0.5 * (a + b);
    *r = 0.5 * u.norm();
    for (const auto& [p, q] : {std::pair{a, c}, std::pair{b, c}}) {
      if (0.5 * (p - q).norm() > *r) {
        *o = 0.5 * (p + q);
        *r = 0.5 * (p - q).norm();
      }
    }
    return;
  }
  const Eigen::Vector3d rel =
      (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u)) / (2.0 * w2);
  *o = a + rel;
  *r = rel.norm();
}

// The ball with a, b, c, d on its boundary (their circumsphere).
bool Ball4(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
           const Eigen::Vector3d& d, Eigen::Vector3d* o, double* r) {
  double rel[3];
  if (!Circumcentre(a.data(), b.data(), c.data(), d.data(), rel)) return false;
  const Eigen::Vector3d e(rel[0], rel[1], rel[2]);
  *o = a + e;
  *r = e.norm();
  return true;
}

// Smallest enclosing ball (Welzl 1991, iterative form; deterministic order).
void MinEnclosingBall(std::vector<Eigen::Vector3d> p, Eigen::Vector3d* centre, double* radius) {
  std::mt19937_64 rng(12345);
  for (std::size_t t = p.size(); t > 1; --t) std::swap(p[t - 1], p[rng() % t]);
  Eigen::Vector3d c = p.empty() ? Eigen::Vector3d::Zero() : p[0];
  double r = 0.0;
  for (std::size_t a = 1; a < p.size(); ++a) {
    if (InBall(c, r, p[a])) continue;
    c = p[a];
    r = 0.0;
    for (std::size_t b = 0; b < a; ++b) {
      if (InBall(c, r, p[b])) continue;
      c = 0.5 * (p[a] + p[b]);
      r = 0.5 * (p[a] - p[b]).norm();
      for (std::size_t k = 0; k < b; ++k) {
        if (InBall(c, r, p[k])) continue;
        Ball3(p[a], p[b], p[k], &c, &r);
        for (std::size_t l = 0; l < k; ++l) {
          if (InBall(c, r, p[l])) continue;
          Eigen::Vector3d c4;
          double r4;
          if (Ball4(p[a], p[b], p[k], p[l], &c4, &r4)) {
            c = c4;
            r = r4;
          }
        }
      }
    }
  }
  *centre = c;
  *radius = r;
}

// Fixed points of the unit sphere (a spiral) that stand for the spherical
// part of the cells in the Chebyshev iteration.
const std::vector<Eigen::Vector3d>& SphereSamples() {
  static const std::vector<Eigen::Vector3d> pts = [] {
    std::vector<Eigen::Vector3d> v;
    const int k = 600;
    const double golden = kRefinePi * (3.0 - std::sqrt(5.0));
    for (int t = 0; t < k; ++t) {
      const double z = 1.0 - (2.0 * t + 1.0) / k;
      const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
      v.emplace_back(s * std::cos(golden * t), s * std::sin(golden * t), z);
    }
    return v;
  }();
  return pts;
}

// One sweep: every centre to the centre of the smallest ball enclosing its
// cell's extreme points (its Voronoi vertices in the ball, the points where
// its Voronoi edges and bisector circles meet the sphere, its antipode if
// in its cell and the sphere samples nearest to it). Returns the largest
// move.
double ChebyshevSweep3D(Eigen::Matrix3Xd* x, double* gap_before) {
  const int n = static_cast<int>(x->cols());
  std::vector<std::vector<Eigen::Vector3d>> pts(n);
  *gap_before = 0.0;
  for (const CriticalPoint3D& c : CriticalPoints3D(*x)) {
    *gap_before = std::max(*gap_before, c.dist);
    for (int o : {c.i, c.j, c.k, c.l}) {
      if (o >= 0) pts[o].push_back(c.p);
    }
  }
  for (const Eigen::Vector3d& q : SphereSamples()) {
    int best = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double d = (x->col(i) - q).squaredNorm();
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    pts[best].push_back(q);
  }
  double move = 0.0;
  Eigen::Matrix3Xd next = *x;
  for (int i = 0; i < n; ++i) {
    if (pts[i].empty()) continue;
    Eigen::Vector3d c;
    double r;
    MinEnclosingBall(pts[i], &c, &r);
    if (c.norm() > 1.0) c.normalize();
    move = std::max(move, (c - x->col(i)).norm());
    next.col(i) = c;
  }
  *x = next;
  return move;
}

// The Chebyshev iteration (at most `iterations` sweeps), then polish rounds
// until a round gains less than `tol` relative (at most `rounds`).
// A configuration whose gap after the sweeps is above `screen` is not
// polished (it would not become the best).
double Optimise3D(Eigen::Matrix3Xd* x, int iterations, int rounds = 12, double tol = 1e-4,
                  double screen = std::numeric_limits<double>::infinity()) {
  // The sweeps stop when the centres stop moving or the gap has not
  // improved by 1e-5 relative over 15 sweeps; the best sweep is kept.
  Eigen::Matrix3Xd best = *x;
  double best_gap = std::numeric_limits<double>::infinity(), mark = best_gap;
  int since = 0;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Matrix3Xd before = *x;
    double g0;
    const double move = ChebyshevSweep3D(x, &g0);
    if (g0 < best_gap) {
      best_gap = g0;
      best = before;
    }
    if (best_gap < mark * (1.0 - 1e-5)) {
      mark = best_gap;
      since = 0;
    } else if (++since >= 15) {
      break;
    }
    if (move < 1e-7) break;
  }
  if (iterations > 0) *x = best;
  double g = Gap3D(*x);
  if (g > screen) return g;
  for (int round = 0; round < rounds; ++round) {
    const double before = g;
    Polish3D(x, &g);
    if (!(g < before * (1.0 - tol))) break;
  }
  return g;
}

// k points spread over the unit sphere (a Fibonacci spiral), randomly
// rotated.
std::vector<Eigen::Vector3d> SpiralPoints(int k, std::mt19937_64& rng) {
  const Eigen::Quaterniond q(Normal(rng), Normal(rng), Normal(rng), Normal(rng));
  const Eigen::Matrix3d rot = q.normalized().toRotationMatrix();
  std::vector<Eigen::Vector3d> pts;
  const double golden = kRefinePi * (3.0 - std::sqrt(5.0));
  for (int t = 0; t < k; ++t) {
    const double z = 1.0 - (2.0 * t + 1.0) / k;
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    pts.push_back(rot * Eigen::Vector3d(s * std::cos(golden * t), s * std::sin(golden * t), z));
  }
  return pts;
}

// A start: random in the ball, or an outer shell of k centres (a spiral,
// jittered, at the radius where k caps of the estimated covering angle
// leave room) around m inner ones (the origin, or a small inner shell).
Eigen::Matrix3Xd Start3D(int count, int s, std::mt19937_64& rng) {
  Eigen::Matrix3Xd x(3, count);
  if (s % 4 == 3) {
    for (int i = 0; i < count; ++i) x.col(i) = UniformInBall(rng);
    return x;
  }
  const int max_inner = count / 7;
  const int m = s == 0 ? 0 : static_cast<int>(rng() % (max_inner + 1));
  const int k = count - m;
  // k caps of angle theta cover the sphere at a density of ~1.2:
  // k (1 - cos theta) / 2 ~ 1.2.
  const double cos_theta = std::clamp(1.0 - 2.4 / k, 0.2, 0.95);
  const double rho = std::clamp(cos_theta * (0.95 + 0.1 * Uniform(rng)), 0.1, 0.97);
  const std::vector<Eigen::Vector3d> outer = SpiralPoints(k, rng);
  const double jitter = s == 0 ? 0.0 : 0.05 * Uniform(rng);
  for (int i = 0; i < k; ++i) {
    Eigen::Vector3d v = outer[i] + jitter * Eigen::Vector3d(Normal(rng), Normal(rng), Normal(rng));
    x.col(i) = rho * v.normalized();
  }
  if (m == 1) {
    x.col(k) = 0.05 * Uniform(rng) * UniformOnSphere(rng);
  } else if (m > 1) {
    const std::vector<Eigen::Vector3d> inner = SpiralPoints(m, rng);
    const double rin = 0.25 + 0.2 * Uniform(rng);
    for (int i = 0; i < m; ++i) x.col(k + i) = rin * inner[i];
  }
  return x;
}

// One move of the iterated local search: a shake of every centre, or the
// relocation of a random centre into the deepest hole.
void Move3D(std::mt19937_64& rng, double gap, Eigen::Matrix3Xd* y) {
  const int count = static_cast<int>(y->cols());
  if (rng() % 2 == 0) {
    const double sigma = gap * (0.05 + 0.45 * Uniform(rng));
    for (int i = 0; i < count; ++i) {
      y->col(i) += sigma * Eigen::Vector3d(Normal(rng), Normal(rng), Normal(rng));
      const double r = y->col(i).norm();
      if (r > 1.0) y->col(i) /= r;
    }
  } else {
    double far = -1.0;
    Eigen::Vector3d hole = Eigen::Vector3d::Zero();
    for (const CriticalPoint3D& c : CriticalPoints3D(*y)) {
      if (c.dist > far) {
        far = c.dist;
        hole = c.p;
      }
    }
    y->col(static_cast<int>(rng() % count)) = hole;
  }
}

}  // namespace

// FewerBalls' warm start (refine.cc): the Chebyshev iteration from *x (a
// cover with one centre removed) and the polish rounds; when that ends
// within 3 % of the target, the polish is run to convergence, as for a new
// best start of the search, since the last fraction of a percent decides
// whether the cover holds. Returns the exact gap.
double WarmStart3D(Eigen::Matrix3Xd* x, int iterations, double target) {
  double g = Optimise3D(x, iterations, 12, 1e-4);
  if (g > target && g <= target * 1.03) g = Optimise3D(x, 0, 60, 1e-12);
  return g;
}

// The centres of x in the order FewerBalls tries to remove them: by the
// exact gap the other centres leave before any re-optimisation, smallest
// first (ties by index), since the warm start is a local search and a
// smaller hole is nearer to a cover. One Gap3D per centre: about a sweep of
// the Chebyshev iteration each.
std::vector<int> RemovalOrder3D(const Eigen::Matrix3Xd& x) {
  const int n = static_cast<int>(x.cols());
  std::vector<std::pair<double, int>> by_gap;
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix3Xd y(3, n - 1);
    for (int i = 0, c = 0; i < n; ++i) {
      if (i != k) y.col(c++) = x.col(i);
    }
    by_gap.emplace_back(Gap3D(y), k);
  }
  std::sort(by_gap.begin(), by_gap.end());
  std::vector<int> order;
  for (const auto& [g, k] : by_gap) order.push_back(k);
  return order;
}

// The 3-D search (refine.h). Starts are processed in order, each from the
// same random stream, and a start that lowers the best gap found so far is
// followed at once by up to hops / chains moves of the iterated local search
// from it (a move kept only if it lowers the exact gap), until `hops` moves
// have been made in all. What start s does depends only on the seed and on
// starts 0..s-1, so more starts never give a larger gap. The search stops as
// soon as the best gap is <= target (FewerBalls' goal; -infinity for
// MinimalCoveringRadius): up to that point it is the same search, so
// FewerBalls reaches `count` centres whenever MinimalCoveringRadius with the
// same options and seed finds a radius <= target.
Eigen::MatrixXd BestConfiguration3D(int count, int starts, int hops, int chains, int iterations,
                                    std::uint64_t seed, double* gap, int* starts_run, int* hops_run,
                                    double target) {
  std::mt19937_64 rng(seed);
  Eigen::Matrix3Xd best;
  double best_gap = std::numeric_limits<double>::infinity();
  int hops_left = hops;
  const int share = std::max(1, hops / std::max(1, chains));
  for (int s = 0; s < starts && !(best_gap <= target); ++s) {
    Eigen::Matrix3Xd x = Start3D(count, s, rng);
    double g = Optimise3D(&x, iterations, 12, 1e-4, best_gap * 1.03);
    ++*starts_run;
    if (g < best_gap * (1.0 - 1e-9)) g = Optimise3D(&x, 0, 60, 1e-12);  // a new best: finish it
    if (!(g < best_gap * (1.0 - 1e-9))) {
      if (g < best_gap) {
        best_gap = g;
        best = x;
      }
      continue;
    }
    const int budget = std::min(share, hops_left);
    int h = 0;
    for (; h < budget && !(g <= target); ++h) {
      Eigen::Matrix3Xd y = x;
      Move3D(rng, g, &y);
      double gy = Optimise3D(&y, iterations, 12, 1e-4, g * 1.03);
      if (gy < g * (1.0 - 1e-9)) gy = Optimise3D(&y, 0, 60, 1e-12);
      if (gy < g) {
        g = gy;
        x = y;
      }
    }
    hops_left -= budget;  // a chain stopped at the target ends the search
    *hops_run += h;
    if (g < best_gap) {
      best_gap = g;
      best = x;
    }
  }
  *gap = best_gap;
  return best;
}

}  // namespace internal
}  // namespace spherecover
