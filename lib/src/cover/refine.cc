// Copyright 2026 The spherecover Authors.
// Non-lattice cover refinement: see spherecover/cover/refine.h.
#include "spherecover/cover/refine.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <utility>
#include <variant>
#include <vector>

#include "core/clock_internal.h"
#include "cover/placement_internal.h"
#include "cover/refine_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/shell_cover.h"

namespace spherecover {
namespace internal {

// The 3-D search (refine3d.cc, declared in refine_internal.h), for up to
// kExactSearch3DMaxCount centres (its critical points are enumerated over
// all quadruples of centres).
constexpr int kExactSearch3DMaxCount = kRefine3DExactMaxCount;

namespace {

Eigen::VectorXd UniformInBall(int dim, std::mt19937_64& rng) {
  Eigen::VectorXd v(dim);
  for (int d = 0; d < dim; ++d) v(d) = Normal(rng);
  const double n = v.norm();
  if (n == 0.0) return Eigen::VectorXd::Zero(dim);
  return v / n * std::pow(Uniform(rng), 1.0 / dim);
}

// A convex polygon with, for each vertex t, the label of the edge from
// vertex t to vertex t + 1 (a neighbour index, or -1 for the bounding box).
struct Polygon {
  std::vector<Eigen::Vector2d> v;
  std::vector<int> label;
};

// Clip by {y : a.y <= b}, the new edge labelled j (Sutherland-Hodgman).
void Clip(const Eigen::Vector2d& a, double b, int j, Polygon* poly) {
  Polygon out;
  const int m = static_cast<int>(poly->v.size());
  for (int t = 0; t < m; ++t) {
    const Eigen::Vector2d& cur = poly->v[t];
    const Eigen::Vector2d& nxt = poly->v[(t + 1) % m];
    const double fc = a.dot(cur) - b, fn = a.dot(nxt) - b;
    const bool in_c = fc <= 0.0, in_n = fn <= 0.0;
    if (in_c) {
      out.v.push_back(cur);
      out.label.push_back(poly->label[t]);
    }
    if (in_c != in_n) {
      const double s = fc / (fc - fn);
      const Eigen::Vector2d p = cur + s * (nxt - cur);
      out.v.push_back(p);
      out.label.push_back(in_c ? j : poly->label[t]);
    }
  }
  *poly = std::move(out);
}

Polygon Cell(const Eigen::Matrix2Xd& x, int i) {
  Polygon poly;
  const double B = 4.0;  // the box [-4, 4]^2 contains the disk with margin
  poly.v = {{-B, -B}, {B, -B}, {B, B}, {-B, B}};
  poly.label = {-1, -1, -1, -1};
  const Eigen::Vector2d xi = x.col(i);
  for (int j = 0; j < x.cols() && !poly.v.empty(); ++j) {
    if (j == i) continue;
    const Eigen::Vector2d xj = x.col(j);
    // |y - xi|^2 <= |y - xj|^2  <=>  (xj - xi).y <= (|xj|^2 - |xi|^2) / 2.
    Clip(xj - xi, 0.5 * (xj.squaredNorm() - xi.squaredNorm()), j, &poly);
  }
  return poly;
}

bool InPolygon(const Polygon& poly, const Eigen::Vector2d& p, double tol) {
  const int m = static_cast<int>(poly.v.size());
  if (m < 3) return false;
  for (int t = 0; t < m; ++t) {
    const Eigen::Vector2d e = poly.v[(t + 1) % m] - poly.v[t];
    const Eigen::Vector2d w = p - poly.v[t];
    if (e.x() * w.y() - e.y() * w.x() < -tol * e.norm()) return false;  // CCW
  }
  return true;
}

Eigen::Vector2d Antipode(const Eigen::Vector2d& xi) {
  const double n = xi.norm();
  if (n < 1e-300) return Eigen::Vector2d(1.0, 0.0);
  return -xi / n;
}

// Intersections of segment [p, q] with the unit circle.
void SegmentCircle(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                   std::vector<Eigen::Vector2d>* out) {
  const Eigen::Vector2d d = q - p;
  const double A = d.squaredNorm(), Bq = p.dot(d), C = p.squaredNorm() - 1.0;
  if (A == 0.0) return;
  const double disc = Bq * Bq - A * C;
  if (disc < 0.0) return;
  const double sq = std::sqrt(disc);
  for (double s : {(-Bq - sq) / A, (-Bq + sq) / A}) {
    if (s >= 0.0 && s <= 1.0) out->push_back(p + s * d);
  }
}

}  // namespace

std::vector<CriticalPoint2D> CriticalPoints2D(const Eigen::Matrix2Xd& x) {
  std::vector<CriticalPoint2D> cps;
  const int n = static_cast<int>(x.cols());
  for (int i = 0; i < n; ++i) {
    const Polygon poly = Cell(x, i);
    const int m = static_cast<int>(poly.v.size());
    if (m < 3) continue;
    const Eigen::Vector2d xi = x.col(i);
    for (int t = 0; t < m; ++t) {
      const int prev = poly.label[(t + m - 1) % m], cur = poly.label[t];
      const Eigen::Vector2d& v = poly.v[t];
      // Each Voronoi vertex once: from its smallest-index cell.
      if (prev >= 0 && cur >= 0 && v.squaredNorm() <= 1.0 && i < prev && i < cur) {
        CriticalPoint2D c;
        c.type = CriticalPoint2D::Type::kVertex;
        c.i = i;
        c.j = prev;
        c.k = cur;
        c.p = v;
        c.dist = (v - xi).norm();
        cps.push_back(c);
      }
      if (cur >= 0 && i < cur) {
        std::vector<Eigen::Vector2d> hits;
        SegmentCircle(v, poly.v[(t + 1) % m], &hits);
        const Eigen::Vector2d xj = x.col(cur);
        const Eigen::Vector2d mid = 0.5 * (xi + xj);
        Eigen::Vector2d tdir(-(xj - xi).y(), (xj - xi).x());
        tdir.normalize();
        for (const Eigen::Vector2d& h : hits) {
          CriticalPoint2D c;
          c.type = CriticalPoint2D::Type::kEdge;
          c.i = i;
          c.j = cur;
          c.p = h;
          c.sign = ((h - mid).dot(tdir) + mid.dot(tdir)) >= 0.0 ? 1.0 : -1.0;
          c.dist = (h - xi).norm();
          cps.push_back(c);
        }
      }
    }
    const Eigen::Vector2d a = Antipode(xi);
    if (InPolygon(poly, a, 1e-12)) {
      CriticalPoint2D c;
      c.type = CriticalPoint2D::Type::kAntipode;
      c.i = i;
      c.p = a;
      c.dist = (a - xi).norm();
      cps.push_back(c);
    }
  }
  return cps;
}

double Gap2D(const Eigen::Matrix2Xd& x) {
  double g = 0.0;
  for (const CriticalPoint2D& c : CriticalPoints2D(x)) g = std::max(g, c.dist);
  return g;
}

namespace {

bool InCircle(const Eigen::Vector2d& c, double r, const Eigen::Vector2d& p) {
  return (p - c).norm() <= r * (1.0 + 1e-12) + 1e-15;
}

void Circle2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Eigen::Vector2d* c, double* r) {
  *c = 0.5 * (a + b);
  *r = 0.5 * (a - b).norm();
}

void Circle3(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p,
             Eigen::Vector2d* c, double* r) {
  const Eigen::Vector2d u = b - a, w = p - a;
  const double d = 2.0 * (u.x() * w.y() - u.y() * w.x());
  if (std::abs(d) < 1e-300) {  // collinear: the widest pair
    Circle2(a, b, c, r);
    Eigen::Vector2d c2;
    double r2;
    Circle2(a, p, &c2, &r2);
    if (r2 > *r) {
      *c = c2;
      *r = r2;
    }
    Circle2(b, p, &c2, &r2);
    if (r2 > *r) {
      *c = c2;
      *r = r2;
    }
    return;
  }
  const Eigen::Vector2d o((w.y() * u.squaredNorm() - u.y() * w.squaredNorm()) / d,
                          (u.x() * w.squaredNorm() - w.x() * u.squaredNorm()) / d);
  *c = a + o;
  *r = o.norm();
}

}  // namespace

void MinEnclosingCircle(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d* center,
                        double* radius) {
  std::vector<Eigen::Vector2d> p = points;
  // Deterministic shuffle (expected linear time of Welzl's algorithm).
  std::mt19937_64 rng(12345);
  for (std::size_t t = p.size(); t > 1; --t) std::swap(p[t - 1], p[rng() % t]);
  Eigen::Vector2d c = p.empty() ? Eigen::Vector2d::Zero() : p[0];
  double r = 0.0;
  for (std::size_t a = 1; a < p.size(); ++a) {
    if (InCircle(c, r, p[a])) continue;
    c = p[a];
    r = 0.0;
    for (std::size_t b = 0; b < a; ++b) {
      if (InCircle(c, r, p[b])) continue;
      Circle2(p[a], p[b], &c, &r);
      for (std::size_t k = 0; k < b; ++k) {
        if (InCircle(c, r, p[k])) continue;
        Circle3(p[a], p[b], p[k], &c, &r);
      }
    }
  }
  *center = c;
  *radius = r;
}

double ChebyshevSweep2D(Eigen::Matrix2Xd* x, int arc_samples) {
  const int n = static_cast<int>(x->cols());
  Eigen::Matrix2Xd next = *x;
  double move = 0.0;
  for (int i = 0; i < n; ++i) {
    const Polygon poly = Cell(*x, i);
    const int m = static_cast<int>(poly.v.size());
    if (m < 3) continue;
    std::vector<Eigen::Vector2d> pts;
    for (int t = 0; t < m; ++t) {
      if (poly.v[t].squaredNorm() <= 1.0) pts.push_back(poly.v[t]);
      SegmentCircle(poly.v[t], poly.v[(t + 1) % m], &pts);
    }
    for (int s = 0; s < arc_samples; ++s) {
      const double th = 2.0 * kRefinePi * s / arc_samples;
      const Eigen::Vector2d q(std::cos(th), std::sin(th));
      if (InPolygon(poly, q, 0.0)) pts.push_back(q);
    }
    const Eigen::Vector2d a = Antipode(x->col(i));
    if (InPolygon(poly, a, 0.0)) pts.push_back(a);
    if (pts.empty()) continue;
    Eigen::Vector2d c;
    double r;
    MinEnclosingCircle(pts, &c, &r);
    move = std::max(move, (c - x->col(i)).norm());
    next.col(i) = c;
  }
  *x = next;
  return move;
}

namespace {

struct VertexCost {
  double sqrt_mu;
  template <typename T>
  bool operator()(const T* xi, const T* xj, const T* xk, const T* r, T* res) const {
    const T ux = xj[0] - xi[0], uy = xj[1] - xi[1], wx = xk[0] - xi[0], wy = xk[1] - xi[1];
    const T d = T(2) * (ux * wy - uy * wx);
    if (ceres::abs(d) < T(1e-14)) {
      res[0] = T(0);
      return true;
    }
    const T u2 = ux * ux + uy * uy, w2 = wx * wx + wy * wy;
    const T ox = (wy * u2 - uy * w2) / d, oy = (ux * w2 - wx * u2) / d;
    res[0] = Hinge(ceres::sqrt(ox * ox + oy * oy), r[0], sqrt_mu);
    return true;
  }
};

struct EdgeCost {
  double sqrt_mu, sign;
  template <typename T>
  bool operator()(const T* xi, const T* xj, const T* r, T* res) const {
    const T mx = T(0.5) * (xi[0] + xj[0]), my = T(0.5) * (xi[1] + xj[1]);
    T tx = -(xj[1] - xi[1]), ty = xj[0] - xi[0];
    const T tn = ceres::sqrt(tx * tx + ty * ty);
    tx /= tn;
    ty /= tn;
    const T mt = mx * tx + my * ty;
    T disc = mt * mt - (mx * mx + my * my) + T(1);
    if (disc < T(0)) disc = T(0);
    const T s = -mt + T(sign) * ceres::sqrt(disc + T(1e-300));
    const T px = mx + s * tx - xi[0], py = my + s * ty - xi[1];
    res[0] = Hinge(ceres::sqrt(px * px + py * py), r[0], sqrt_mu);
    return true;
  }
};

struct AntipodeCost {
  double sqrt_mu;
  template <typename T>
  bool operator()(const T* xi, const T* r, T* res) const {
    res[0] = Hinge(T(1) + ceres::sqrt(xi[0] * xi[0] + xi[1] * xi[1] + T(1e-300)), r[0], sqrt_mu);
    return true;
  }
};

void ConfigureSolver(int parameters, ceres::Solver::Options* opts) {
  opts->max_num_iterations = 100;
  opts->function_tolerance = 1e-15;
  opts->gradient_tolerance = 1e-16;
  opts->parameter_tolerance = 1e-15;
  opts->logging_type = ceres::SILENT;
  opts->num_threads = 1;
  // Above ~200 parameters the normal equations are sparse (each residual
  // touches at most three centres): SuiteSparse Cholesky. Dense QR below.
  if (parameters > 200) {
    opts->linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    opts->sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else {
    opts->linear_solver_type = ceres::DENSE_QR;
  }
}

}  // namespace

double Polish2D(Eigen::Matrix2Xd* x) {
  const int n = static_cast<int>(x->cols());
  Eigen::Matrix2Xd best = *x;
  double best_gap = Gap2D(best);
  if (n < 2) return best_gap;
  for (double mu : {1e4, 1e6, 1e8, 1e10, 1e12}) {
    Eigen::Matrix2Xd cur = best;
    const std::vector<CriticalPoint2D> cps = CriticalPoints2D(cur);
    double r = 0.0;
    for (const CriticalPoint2D& c : cps) r = std::max(r, c.dist);
    ceres::Problem::Options popts;
    ceres::Problem problem(popts);
    const double sm = std::sqrt(mu);
    for (const CriticalPoint2D& c : cps) {
      if (c.dist < 0.9 * r) continue;  // far from active: cannot become the max in one round
      double* xi = cur.col(c.i).data();
      switch (c.type) {
        case CriticalPoint2D::Type::kVertex:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<VertexCost, 1, 2, 2, 2, 1>(new VertexCost{sm}),
              nullptr, xi, cur.col(c.j).data(), cur.col(c.k).data(), &r);
          break;
        case CriticalPoint2D::Type::kEdge:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<EdgeCost, 1, 2, 2, 1>(new EdgeCost{sm, c.sign}),
              nullptr, xi, cur.col(c.j).data(), &r);
          break;
        case CriticalPoint2D::Type::kAntipode:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<AntipodeCost, 1, 2, 1>(new AntipodeCost{sm}), nullptr,
              xi, &r);
          break;
      }
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RadiusCost, 1, 1>(new RadiusCost),
                             nullptr, &r);
    ceres::Solver::Options opts;
    ConfigureSolver(2 * n + 1, &opts);
    ceres::Solver::Summary summary;
    ceres::Solve(opts, &problem, &summary);
    const double g = Gap2D(cur);
    if (g < best_gap) {
      best_gap = g;
      best = cur;
    }
  }
  *x = best;
  return best_gap;
}

namespace {

// ---- Generic dimension: discretised minimax -------------------------------

struct SampleCost {
  Eigen::VectorXd p;
  double sqrt_mu;
  template <typename T>
  bool operator()(T const* const* params, T* res) const {
    const T* xi = params[0];
    const T* r = params[1];
    T s(0);
    for (int d = 0; d < p.size(); ++d) {
      const T e = xi[d] - T(p(d));
      s += e * e;
    }
    res[0] = Hinge(ceres::sqrt(s + T(1e-300)), r[0], sqrt_mu);
    return true;
  }
};

double SampleGap(const Eigen::MatrixXd& x, const std::vector<Eigen::VectorXd>& pts,
                 std::vector<int>* owner) {
  double g = 0.0;
  owner->assign(pts.size(), 0);
  for (std::size_t s = 0; s < pts.size(); ++s) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < x.cols(); ++i) {
      const double d = (x.col(i) - pts[s]).squaredNorm();
      if (d < best) {
        best = d;
        (*owner)[s] = i;
      }
    }
    g = std::max(g, std::sqrt(best));
  }
  return g;
}

void OptimiseGeneric(Eigen::MatrixXd* x, int iterations, std::mt19937_64& rng) {
  const int dim = static_cast<int>(x->rows()), n = static_cast<int>(x->cols());
  // Samples: uniform in the ball and on the sphere, 400 per centre.
  const int m = std::min(400 * n, 40000);
  std::vector<Eigen::VectorXd> pts;
  for (int s = 0; s < m; ++s) {
    Eigen::VectorXd v = UniformInBall(dim, rng);
    if (s % 2 == 0 && v.norm() > 0) v.normalize();
    pts.push_back(v);
  }
  std::vector<int> owner;
  // Chebyshev-centre iteration on the samples: each centre to the
  // approximate minimal enclosing ball of the samples it owns
  // (Badoiu & Clarkson 2003: c += (farthest - c) / (t + 1)).
  for (int it = 0; it < std::min(iterations, 100); ++it) {
    SampleGap(*x, pts, &owner);
    std::vector<std::vector<int>> own(n);
    for (std::size_t s = 0; s < pts.size(); ++s) own[owner[s]].push_back(static_cast<int>(s));
    for (int i = 0; i < n; ++i) {
      if (own[i].empty()) continue;
      Eigen::VectorXd c = x->col(i);
      for (int t = 0; t < 30; ++t) {
        int far = own[i][0];
        double fd = -1.0;
        for (int s : own[i]) {
          const double d = (pts[s] - c).squaredNorm();
          if (d > fd) {
            fd = d;
            far = s;
          }
        }
        c += (pts[far] - c) / (t + 2.0);
      }
      x->col(i) = c;
    }
  }
  const int rounds = std::max(2, std::min(iterations / 50, 6));
  for (int round = 0; round < rounds; ++round) {
    const double g = SampleGap(*x, pts, &owner);
    const Eigen::MatrixXd before = *x;
    double r = g;
    ceres::Problem problem;
    const double sm = std::sqrt(std::pow(10.0, 4 + round));
    for (std::size_t s = 0; s < pts.size(); ++s) {
      const double d = (x->col(owner[s]) - pts[s]).norm();
      if (d < 0.7 * g) continue;
      auto* cost =
          new ceres::DynamicAutoDiffCostFunction<SampleCost, 8>(new SampleCost{pts[s], sm});
      cost->AddParameterBlock(dim);
      cost->AddParameterBlock(1);
      cost->SetNumResiduals(1);
      problem.AddResidualBlock(cost, nullptr, std::vector<double*>{x->col(owner[s]).data(), &r});
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RadiusCost, 1, 1>(new RadiusCost),
                             nullptr, &r);
    ceres::Solver::Options opts;
    ConfigureSolver(dim * n + 1, &opts);
    ceres::Solver::Summary summary;
    ceres::Solve(opts, &problem, &summary);
    if (!(SampleGap(*x, pts, &owner) < g)) *x = before;  // keep the best iterate
  }
}

}  // namespace
}  // namespace internal

namespace {

using internal::Uniform;

// Random start in the disk, then the Chebyshev iteration and the polish.
double Optimise2D(Eigen::Matrix2Xd* x, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    if (internal::ChebyshevSweep2D(x) < 1e-10) break;
  }
  return internal::Polish2D(x);
}

BallCover UnitCover(const Eigen::MatrixXd& centers) {
  BallCover cover;
  cover.ball.center = Eigen::VectorXd::Zero(centers.rows());
  cover.ball.radius = 1.0;
  cover.centers = centers;
  cover.method = "refined";
  return cover;
}

// The final check of a refined cover above 3-D, where only the sampled
// check exists. The search is steered by 20,000-sample gaps, which a larger
// sample can find exceeded, so the returned cover is checked once more with
// up to kFinalSamples samples, fewer when count * dim makes that cost more
// than kFinalWork nearest-centre distance terms.
EmpiricalOptions FinalEmpiricalCheck(int dim, Eigen::Index count, std::uint64_t seed) {
  constexpr double kFinalSamples = 1e6, kFinalWork = 4e8;
  const double affordable = kFinalWork / (static_cast<double>(count) * dim);
  EmpiricalOptions eo;
  eo.samples = static_cast<std::int64_t>(std::clamp(affordable, 20000.0, kFinalSamples));
  eo.ascent_starts = 2000;
  eo.seed = seed;
  return eo;
}

// The cover at its own largest gap: eps = max_gap. In 1-3 D the gap is
// exact and the cover holds at it (covered = true). Above, the gap is a
// sampled LOWER bound of the configuration's true largest gap, so the cover
// is not claimed to hold at it (covered = false; kEmpirical never proves a
// cover, certificate.h).
Certificate CertifyAtGap(BallCover* cover, double estimate, std::uint64_t seed) {
  const int dim = static_cast<int>(cover->centers.rows());
  cover->eps = std::max(estimate, 1e-300) * (1.0 + 1e-9);
  VerifyOptions vo;
  if (dim >= 4) vo.empirical = FinalEmpiricalCheck(dim, cover->centers.cols(), seed);
  Certificate cert = VerifyCover(*cover, vo);
  cover->eps = cert.max_gap;
  cert.covered = cert.kind != CertificateKind::kEmpirical;
  if (!cert.covered) {
    cert.method +=
        "; the radius is this sampled lower bound of the configuration's largest gap,"
        " not a certificate";
  }
  cover->certificate = cert;
  return cert;
}

// N balls at the origin: the largest gap is the unit ball's radius, 1,
// exactly (every point of B(0, 1) is within 1 of the origin, and its sphere
// is at 1). A configuration whose gap is not below 1 is no better than this.
Certificate TrivialCover(BallCover* cover) {
  cover->centers.setZero();
  cover->eps = 1.0;
  Certificate cert;
  cert.kind = CertificateKind::kExact;
  cert.covered = true;
  cert.max_gap = 1.0;
  cert.witness = Eigen::VectorXd::Zero(cover->centers.rows());
  cert.witness[0] = 1.0;
  cert.method =
      "trivial: every centre at the origin, whose largest gap is the radius 1 exactly"
      " (the search found no configuration below 1)";
  cover->certificate = cert;
  return cert;
}

// Concentric rings: a centre or not, then two to four rings whose counts
// are proportional to their radii (the shape of the records for N >= 19,
// e.g. Tan's N = 25), randomly rotated and jittered.
void MultiRingStart(std::mt19937_64& rng, Eigen::MatrixXd* x) {
  const int count = static_cast<int>(x->cols());
  const int rings = 2 + static_cast<int>(rng() % 3);
  const bool centre = rng() % 2 == 0;
  const int rest = count - (centre ? 1 : 0);
  std::vector<double> radius(rings);
  double total = 0.0;
  for (int k = 0; k < rings; ++k) {
    const double t = centre ? (k + 1.0) / rings : (k + 0.5) / (rings - 0.5);
    radius[k] = t * (0.8 + 0.12 * Uniform(rng));
    total += radius[k];
  }
  std::vector<int> on_ring(rings);
  int placed = 0;
  for (int k = 0; k < rings; ++k) {
    on_ring[k] = std::max(1, static_cast<int>(std::lround(rest * radius[k] / total)));
    placed += on_ring[k];
  }
  on_ring[rings - 1] = std::max(1, on_ring[rings - 1] + rest - placed);
  int i = 0;
  if (centre) x->col(i++).setZero();
  for (int k = 0; k < rings && i < count; ++k) {
    const double rot = 2.0 * internal::kRefinePi * Uniform(rng);
    for (int t = 0; t < on_ring[k] && i < count; ++t, ++i) {
      const double th = rot + 2.0 * internal::kRefinePi * t / on_ring[k];
      (*x)(0, i) = radius[k] * std::cos(th) + 0.01 * internal::Normal(rng);
      (*x)(1, i) = radius[k] * std::sin(th) + 0.01 * internal::Normal(rng);
    }
  }
  for (; i < count; ++i) x->col(i) = internal::UniformInBall(2, rng);  // rounding left over
}

// The iterated local search of refine.h from *x (exact gap *gap): up to
// `hops` moves, each kept only if it lowers the exact gap; stops once the
// gap is <= target. Returns the moves made.
int Hop2D(int hops, int iterations, double target, std::mt19937_64& rng, Eigen::MatrixXd* x,
          double* gap) {
  const int count = static_cast<int>(x->cols());
  Eigen::Matrix2Xd best = *x;
  int h = 0;
  for (; h < hops && !(*gap <= target); ++h) {
    Eigen::Matrix2Xd y = best;
    if (rng() % 2 == 0) {
      // A shake of every centre: escapes a basin whose structure is right
      // in most places but locked by a few contacts.
      const double sigma = *gap * (0.05 + 0.45 * Uniform(rng));
      for (int i = 0; i < count; ++i) {
        y(0, i) += sigma * internal::Normal(rng);
        y(1, i) += sigma * internal::Normal(rng);
      }
    } else {
      // A centre moved into the deepest hole: changes the topology.
      double far = -1.0;
      Eigen::Vector2d hole = Eigen::Vector2d::Zero();
      for (const internal::CriticalPoint2D& c : internal::CriticalPoints2D(y)) {
        if (c.dist > far) {
          far = c.dist;
          hole = c.p;
        }
      }
      y.col(static_cast<int>(rng() % count)) = hole;
    }
    const double g = Optimise2D(&y, iterations);
    if (g < *gap) {
      *gap = g;
      best = y;
    }
  }
  *x = best;
  return h;
}

// Best of `starts` runs for `count` centres in the unit ball of dim; the
// first start may be a warm start. In 2-D, `hops` moves of the iterated
// local search follow, shared among the `chains` best distinct starts; they
// stop once a gap <= target is found (FewerBalls' goal).
Eigen::MatrixXd BestConfiguration(int dim, int count, const RefineOptions& options,
                                  std::mt19937_64& rng, const Eigen::MatrixXd* warm, int starts,
                                  double* gap, int* starts_run, int hops = 0,
                                  int* hops_run = nullptr,
                                  double target = -std::numeric_limits<double>::infinity()) {
  Eigen::MatrixXd best;
  double best_gap = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, Eigen::MatrixXd>> leaders;  // by gap, distinct
  for (int s = 0; s < starts; ++s) {
    Eigen::MatrixXd x(dim, count);
    if (warm && s == 0) {
      x = *warm;
    } else if (dim == 2 && s % 3 == 2 && count >= 5) {
      MultiRingStart(rng, &x);
    } else if (dim == 2 && s % 3 == 1 && count >= 5) {
      // Ring start: k centres on an outer ring, the rest on an inner ring
      // (or one at the origin), randomly rotated and jittered. The known
      // optima for N = 7..12 have this shape (Zahn 1962; Fejes Toth).
      const int k =
          std::min(count - 1, static_cast<int>(std::lround(count * (0.55 + 0.3 * Uniform(rng)))));
      const int inner = count - k;
      const double rot = 2.0 * internal::kRefinePi * Uniform(rng);
      for (int i = 0; i < count; ++i) {
        const bool outer = i < k;
        const int m = outer ? k : inner, t = outer ? i : i - k;
        const double rho = outer ? 0.72 : (inner == 1 ? 0.0 : 0.3);
        const double th = rot * (outer ? 1.0 : 0.5) + 2.0 * internal::kRefinePi * t / m;
        x(0, i) = rho * std::cos(th) + 0.02 * (Uniform(rng) - 0.5);
        x(1, i) = rho * std::sin(th) + 0.02 * (Uniform(rng) - 0.5);
      }
    } else {
      for (int i = 0; i < count; ++i) x.col(i) = internal::UniformInBall(dim, rng);
    }
    double g;
    if (dim == 2) {
      Eigen::Matrix2Xd x2 = x;
      g = Optimise2D(&x2, options.max_iterations);
      x = x2;
    } else {
      internal::OptimiseGeneric(&x, options.max_iterations, rng);
      std::vector<Eigen::VectorXd> probe;
      std::mt19937_64 prng(options.seed + 7);
      for (int t = 0; t < 20000; ++t) {
        Eigen::VectorXd v = internal::UniformInBall(dim, prng);
        if (t % 2 == 0 && v.norm() > 0) v.normalize();
        probe.push_back(v);
      }
      std::vector<int> owner;
      g = internal::SampleGap(x, probe, &owner);
    }
    ++*starts_run;
    if (g < best_gap) {
      best_gap = g;
      best = x;
    }
    if (hops > 0) {
      // Starts that converge to the same optimum would waste a chain.
      bool same = false;
      for (const auto& l : leaders) same = same || std::abs(l.first - g) <= 1e-9 * g;
      if (!same) {
        leaders.emplace_back(g, x);
        std::sort(leaders.begin(), leaders.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        if (static_cast<int>(leaders.size()) > options.chains) leaders.pop_back();
      }
    }
  }
  if (hops > 0 && dim == 2) {
    const int chains = static_cast<int>(leaders.size());
    for (int c = 0; c < chains && !(best_gap <= target); ++c) {
      Eigen::MatrixXd x = leaders[c].second;
      double g = leaders[c].first;
      const int share = hops / chains + (c < hops % chains ? 1 : 0);
      const int made = Hop2D(share, options.max_iterations, target, rng, &x, &g);
      if (hops_run) *hops_run += made;
      if (g < best_gap) {
        best_gap = g;
        best = x;
      }
    }
  }
  *gap = best_gap;
  return best;
}

void CheckOptions(const RefineOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError("refine: " + why);
}

// ---- Cost model (MinimalCoveringRadiusSeconds, FewerBallsSeconds) ---------
//
// Seconds of one start (or one hop, which costs about the same) with n
// centres, fitted to runs on one core of the project's machine (Release,
// commit 4fcf53b), marginal times of 1 to 40 starts:
//
// 2-D: Chebyshev sweeps of O(n^2) each, at most max_iterations of them (the
// sweeps stop when no centre moves by 1e-10, so beyond ~1000 they rarely all
// run), then the polish, about linear in n:
//   4e-7 n^2 min(max_iterations, 1000) + 3e-4 n.
// Measured at 300 iterations: 1.2, 3.8, 6, 19, 40, 144, 376, 679 and 1383
// ms for n = 3, 5, 8, 12, 20, 30, 50, 100 and 150 (model: 0.5-2.4 times);
// n = 12 at 1, 30 and 3000 iterations: 7.7, 16 and 208 ms; n = 30 at 3000:
// 185 ms (model 6 times: converged early); a hop 4.4-35 ms for n = 5 to 50.
double Start2DSeconds(double n, int iterations) {
  return 4e-7 * n * n * std::min(iterations, 1000) + 3e-4 * n;
}

// The exact 3-D search (n <= kExactSearch3DMaxCount): the critical points of
// all quadruples, and a polish that takes longer from a less converged
// start, so fewer than 300 sweeps cost more (up to 8 times, measured 6.7
// times at n = 12 with 30 sweeps, 3.9 at n = 20 with 1):
//   (3e-3 + 1e-5 n^3.3) clamp(300 / max_iterations, 1, 8).
// Measured at 300 iterations: 3-10 ms for n = 4 to 8, 58 ms (n = 12), 110
// (16), 196 (20), 440-1500 (30: 106 s for the 120 starts and 200 hops of
// the defaults, 0.33 s each) and 2300 (40) ms (model: 0.5-2.3 times).
double Start3DExactSeconds(double n, int iterations) {
  return (3e-3 + 1e-5 * std::pow(n, 3.3)) * std::clamp(300.0 / iterations, 1.0, 8.0);
}

// The sampled minimax of the other cases (OptimiseGeneric plus the 20,000
// probe gaps of a start): m = min(400 n, 40000) samples, min(it, 100)
// assignment sweeps of m n dim distances, then max(2, min(it / 50, 6))
// Ceres rounds over the samples near the gap, whose dense QR (at most 200
// parameters, p = dim n + 1) costs about residuals x p^2 and dominates:
//   0.02 + 1e-9 sweeps m n dim + 2e-5 n dim + rounds / 6 (4e-7 m dim^2
//   + [p <= 200] 2e-5 dim^2 n^3).
// Measured, one start at 300 iterations (model in brackets): dim 3, n = 5,
// 10, 20, 41: 0.08, 0.25, 1.28, 5.6 s [0.04, 0.23, 1.5, 12.5]; n = 70, 100,
// 200, 400 (sparse): 1.16, 2.27, 1.9, 3.2 s [0.7, 1.4, 2.6, 4.9]; dim 4, n
// = 5, 10, 20, 30: 0.19, 0.30, 2.2, 3.8 s [0.08, 0.38, 2.7, 8.8]; dim 6, n
// = 8, 16, 30: 0.64, 4.0, 13.9 s [0.4, 2.4, 19.6]; dim 8, n = 10, 20: 1.8,
// 12.6 s [1.3, 10.3]; (8, 30), (12, 20), (24, 30), sparse: 1.1, 1.0, 5.0 s
// [0.6, 0.7, 3.6].
double StartGenericSeconds(int dim, double n, int iterations) {
  const double m = std::min(400.0 * n, 40000.0);
  const double sweeps = std::min(iterations, 100);
  const double rounds = std::max(2, std::min(iterations / 50, 6));
  const double d = dim, p = d * n + 1.0;
  double ceres = 4e-7 * m * d * d;
  if (p <= 200.0) ceres += 2e-5 * d * d * n * n * n;
  return 0.02 + 1e-9 * sweeps * m * n * d + 2e-5 * n * d + rounds / 6.0 * ceres;
}

// The hops the exact 3-D search makes: hops / chains after each start that
// lowers the best gap, at most `hops` (refine3d.cc), so at most this.
double Hops3D(const RefineOptions& options) {
  const double share = std::max(1, options.hops / options.chains);
  return std::min<double>(options.hops, share * options.starts);
}

// L. Fejes Toth's lower bound on the smallest radius r_N at which N balls
// cover the unit 3-ball (docs/covers.md, "Refinement in 3-D": the caps they
// cut from the sphere cover it, so r_N >= sin theta_N >= this).
double FejesTothRadius(int n) {
  const double c = 1.0 / std::tan(n * internal::kRefinePi / (6.0 * (n - 2))) / std::sqrt(3.0);
  return std::sqrt(std::max(0.0, 1.0 - c * c));
}

// FewerBalls' warm starts per removal in the exact 3-D search: the
// removals whose holes are smallest (RemovalOrder3D). Most removals succeed
// at the first (R/eps = 1.02..2: every one did but the last round's), and
// the last round, which fails, goes on to the multi-start, which costs some
// 30 times more, so more warm starts buy little.
constexpr int kWarmStarts3D = 4;

// The exact 3-D refinement of FewerBalls from `top` centres at target
// eps / R: removals, each the ranking of the centres and (mostly) one warm
// start of about a start's cost, down to the count where the rigorous
// Fejes Toth bound allows a cover (an estimate of the final count from
// below: 19, 10, 6 and 4 at R/eps = 2, 1.5, 1.2 and 1.06, where 21, 11, 6
// and 4 are reached), then the round that fails there: its warm starts and
// the whole multi-start with its hops at that count. Unless the final count
// is n + 1 = 4, where no round is tried below (refine.cc, FewerBalls).
double Refinement3DExactSeconds(int top, double target, const RefineOptions& options) {
  int last = 4;
  while (last < top && FejesTothRadius(last) > target) ++last;
  double seconds = 0.0;
  for (int n = top - 1; n >= last; --n)
    seconds += 2.0 * Start3DExactSeconds(n, options.max_iterations);
  if (last > 4 || FejesTothRadius(4) > target) {
    seconds += (kWarmStarts3D + options.starts + Hops3D(options)) *
               Start3DExactSeconds(last, options.max_iterations);
  }
  return seconds;
}

// The refinement of FewerBalls from a lattice cover of `count` centres at
// target eps / R (= `target`).
//
// 2-D, and above 3-D: every removal tries warm starts (one start each, most
// removals need one or two), and the last round, which fails, runs all its
// warm starts and then the fresh multi-start (with the hops in 2-D), at
// about 0.8 count centres (measured: 6 -> 5, 12 -> 9, 17 -> 14, 28 -> 23 in
// 2-D, 22 -> 8 in 4-D). So about 2 count + starts + hops starts at 0.8
// count centres, and above 3-D a final sampled check of up to 10^6 samples
// (~1 s). Measured against the covering table's rows (data/tables: 120
// starts and 200 hops, n = 2, 4 to 28 centres: 0.16-28 s), the model gives
// 0.9-4.4 times the time; 4-D, 2 starts, 22 and 31 centres: 17.7 and 66 s
// measured, 4.8 times that estimated.
//
// 3-D: the exact search (Refinement3DExactSeconds) for the removals with at
// most kExactSearch3DMaxCount centres; above, the sampled minimax's warm
// starts, about two starts per removal, whose multi-start is not reached
// (from 48 centres at R/eps = 2.35 every removal down to 41 took one warm
// start). Measured, CPU time on one core, defaults, seed 1 (model in
// brackets): R/eps = 1.02, 1.1, 1.25, 1.5, 2 and 2.35, from 8, 10, 12, 15, 27
// and 48 lattice centres down to 4, 5, 7, 11, 21 and 32: 0.04, 0.33, 0.53,
// 6.2, 17 and 144 s [0.05, 1.7, 3.2, 7.9, 60, 470], 1.3 to 5.9 times; the
// model counts every hop, and the failing round spends a quarter to a half
// of them.
double RefinementSeconds(int dim, std::int64_t count, double target, const RefineOptions& options) {
  if (count <= 1) return 0.0;
  if (dim == 3) {
    double seconds = 0.0;
    std::int64_t top = count;
    if (count - 1 > internal::kExactSearch3DMaxCount) {
      const double n = static_cast<double>(count);
      seconds += 2.0 * static_cast<double>(count - 1 - internal::kExactSearch3DMaxCount) *
                 StartGenericSeconds(3, n, options.max_iterations);
      top = internal::kExactSearch3DMaxCount + 1;
    }
    return seconds + Refinement3DExactSeconds(static_cast<int>(top), target, options);
  }
  const double n = std::max(1.0, 0.8 * static_cast<double>(count));
  const double starts =
      2.0 * static_cast<double>(count) + options.starts + (dim == 2 ? options.hops : 0);
  const double start = dim == 2 ? Start2DSeconds(n, options.max_iterations)
                                : StartGenericSeconds(dim, n, options.max_iterations);
  return starts * start + (dim >= 4 ? 1.0 : 0.0);
}

// "about 1.2e+05 s" with two significant figures, as the program prints it.
std::string BriefSeconds(double seconds) {
  std::ostringstream os;
  os.precision(2);
  os << seconds;
  return os.str();
}

}  // namespace

bool RefineOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (starts < 1) {
    os << "starts = " << starts << " must be >= 1";
  } else if (hops < 0) {
    os << "hops = " << hops << " must be >= 0";
  } else if (chains < 1) {
    os << "chains = " << chains << " must be >= 1";
  } else if (max_iterations < 1) {
    os << "max_iterations = " << max_iterations << " must be >= 1";
  } else if (!(max_seconds > 0)) {
    os << "max_seconds = " << max_seconds << " must be > 0";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

const char* ToString(RefineSummary::Termination termination) {
  switch (termination) {
    case RefineSummary::Termination::kConverged:
      return "converged";
    case RefineSummary::Termination::kNoImprovement:
      return "no-improvement";
    case RefineSummary::Termination::kReachedBudget:
      return "reached-budget";
    case RefineSummary::Termination::kConstruction:
      return "construction";
  }
  return "unknown";
}

std::string RefineSummary::BriefReport() const {
  std::ostringstream os;
  os << "refine: N = " << cover.count() << ", radius = " << radius << " ("
     << ToString(cover.certificate.kind)
     << (cover.certificate.covered ? "" : " lower bound, not certified") << ")";
  if (initial_count > 0) os << ", from " << initial_count << " lattice centres";
  os << ", " << starts_run << " starts";
  if (hops_run > 0) os << ", " << hops_run << " hops";
  os << ", " << seconds << " s, " << ToString(termination);
  return os.str();
}

// The best certified shell construction (shell_cover.h) with at most
// `count` centres for the unit ball, padded to `count` with copies of its
// first centre (a copy changes no gap); nullopt if no code fits.
std::optional<BallCover> ShellConstruction(int dim, int count) {
  ShellCoverOptions so;
  so.max_centres = count;
  std::optional<ShellCoverDesign> best;
  for (const ShellCoverDesign& d : ShellCoverDesigns(dim, so)) {
    if (!best || d.gap_factor < best->gap_factor) best = d;
  }
  if (!best || !(best->gap_factor < 1.0)) return std::nullopt;
  // The cover of B(0, 1) at eps = gamma: the design is the plan at ratio
  // 1/gamma, the fewest centres that reach it.
  BallCover cover =
      MakeShellCover(UnitCover(Eigen::MatrixXd::Zero(dim, 1)).ball, best->gap_factor, so);
  const Eigen::Index have = cover.centers.cols();
  cover.centers.conservativeResize(Eigen::NoChange, count);
  for (Eigen::Index k = have; k < count; ++k) cover.centers.col(k) = cover.centers.col(0);
  cover.eps = cover.certificate.max_gap;
  return cover;
}

double MinimalCoveringRadiusSeconds(int dim, int count, const RefineOptions& options) {
  if (dim < 1) throw InvalidArgumentError("refine: dim = " + std::to_string(dim) + " must be >= 1");
  if (count < 1) {
    throw InvalidArgumentError("refine: count = " + std::to_string(count) + " must be >= 1");
  }
  CheckOptions(options);
  // The closed forms and the constructions: 0.02-0.09 s measured for
  // 10^5 centres (1-D, 8-D, 24-D), the shell designs and the padding.
  const double n = count;
  if (dim == 1 || count == 1 || count <= dim || dim >= 4) return 1e-6 * n;
  // The certificate of the result and the competing construction (CGAL's
  // exact gap): small beside the search.
  const double certify = 1e-5 * n;
  if (dim == 2)
    return (options.starts + options.hops) * Start2DSeconds(n, options.max_iterations) + certify;
  if (count <= internal::kExactSearch3DMaxCount) {
    return (options.starts + Hops3D(options)) * Start3DExactSeconds(n, options.max_iterations) +
           certify;
  }
  return options.starts * StartGenericSeconds(dim, n, options.max_iterations) + certify;
}

namespace {

// FewerBalls' checks of its arguments and the optimised placement it
// starts from, shared with its cost model.
LatticeCoverOptions FewerBallsPlacement(const Ball& ball, double eps,
                                        const RefineOptions& options) {
  ball.Validate();
  if (!std::isfinite(eps) || eps <= 0.0) {
    std::ostringstream os;
    os << "refine: eps = " << eps << " must be finite and > 0";
    throw InvalidArgumentError(os.str());
  }
  CheckOptions(options);
  LatticeCoverOptions lo;
  lo.placement = LatticeCoverOptions::Placement::kOptimized;
  lo.seed = options.seed;
  lo.max_seconds = options.max_seconds;  // one limit for the whole call
  return lo;
}

}  // namespace

double FewerBallsSeconds(const Ball& ball, double eps, const Lattice& lattice,
                         const RefineOptions& options) {
  const LatticeCoverOptions lo = FewerBallsPlacement(ball, eps, options);
  const double place = internal::LatticeCoverSeconds(ball, eps, lattice, lo, /*builds_cover=*/true);
  // The size of the cover to refine: counted with the optimised placement
  // when its offset search is estimated below a second, since at small
  // ratios the placement changes the count most (3-D, R/eps = 0.9: 6
  // centres optimised, 15 centred, and the generic refinement's cost grows
  // like N^3); otherwise the centred count, which errs high. Exact up to
  // 10^5 centres, sampled beyond, where the refinement is far beyond any
  // limit anyway.
  constexpr double kCheapPlacement = 1.0;
  LatticeCoverOptions probe = place <= kCheapPlacement ? lo : LatticeCoverOptions();
  probe.max_points = 100000;
  probe.estimate_paths = 200;
  const LatticeCoverCount c = CountLatticeCover(ball, eps, lattice, probe);  // checks the dimension
  return place + RefinementSeconds(ball.dim(), c.count, eps / ball.radius, options);
}

RefineSummary MinimalCoveringRadius(int dim, int count, const RefineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const double estimate =
      MinimalCoveringRadiusSeconds(dim, count, options);  // checks the arguments
  if (estimate > options.max_seconds) {
    std::ostringstream os;
    os << "refine: MinimalCoveringRadius(dim = " << dim << ", count = " << count
       << ") with starts = " << options.starts;
    const bool hopping = dim == 2 || (dim == 3 && count <= internal::kExactSearch3DMaxCount);
    if (hopping) os << ", hops = " << options.hops;
    os << ", max_iterations = " << options.max_iterations << " would take about "
       << BriefSeconds(estimate)
       << " s (estimate; options.max_seconds = " << BriefSeconds(options.max_seconds)
       << " s): use a smaller count or fewer starts" << (hopping ? " or hops" : "");
    throw InvalidArgumentError(os.str());
  }
  RefineSummary summary;
  const auto finish = [&](const Certificate& cert) {
    summary.radius = cert.max_gap;
    summary.seconds = internal::SecondsSince(t0);
    summary.message = BriefReport(cert, summary.cover.eps);
    return summary;
  };
  if (dim >= 2 && count <= dim) {
    // Proven: N <= n centres lie in an affine hyperplane {v.x = d}, d <= 0
    // for the right sign of the unit normal v, and the point v of the
    // sphere is at distance^2 1 - 2d + |x_i|^2 >= 1 from each (docs/theory.md).
    summary.cover = UnitCover(Eigen::MatrixXd::Zero(dim, count));
    Certificate cert = TrivialCover(&summary.cover);
    cert.method =
        "optimal: at most n balls of radius below 1 never cover the unit n-ball (their centres lie "
        "in a "
        "hyperplane; docs/theory.md), and the origin's ball covers it at 1";
    summary.cover.certificate = cert;
    summary.termination = RefineSummary::Termination::kConverged;
    return finish(cert);
  }
  // Above 3-D a certified construction is preferred to the search, whose
  // radius is only a sampled lower bound there (refine.h).
  std::optional<BallCover> shell = dim >= 2 ? ShellConstruction(dim, count) : std::nullopt;
  if (dim >= 4 && shell) {
    summary.cover = std::move(*shell);
    summary.cover.method = "refined";
    summary.termination = RefineSummary::Termination::kConstruction;
    return finish(summary.cover.certificate);
  }
  Eigen::MatrixXd x(dim, count);
  double gap;
  if (dim == 1) {  // closed form: equal intervals
    for (int i = 0; i < count; ++i) x(0, i) = -1.0 + (2.0 * i + 1.0) / count;
    gap = 1.0 / count;
  } else if (count == 1) {  // one centre: the origin is optimal (gap 1)
    x.setZero();
    gap = 1.0;
  } else if (dim == 3 && count <= internal::kExactSearch3DMaxCount) {
    x = internal::BestConfiguration3D(count, options.starts, options.hops, options.chains,
                                      options.max_iterations, options.seed, &gap,
                                      &summary.starts_run, &summary.hops_run);
  } else {
    std::mt19937_64 rng(options.seed);
    x = BestConfiguration(dim, count, options, rng, nullptr, options.starts, &gap,
                          &summary.starts_run, dim == 2 ? options.hops : 0, &summary.hops_run);
  }
  summary.cover = UnitCover(x);
  Certificate cert = CertifyAtGap(&summary.cover, gap, options.seed);
  summary.termination = RefineSummary::Termination::kConverged;
  // In 2-D and 3-D the construction is checked exactly too, and replaces
  // the search's result only when clearly smaller (ties, to rounding, keep
  // the search's).
  if (shell) {
    BallCover candidate = std::move(*shell);
    candidate.method = "refined";
    const Certificate exact = CertifyAtGap(&candidate, candidate.certificate.max_gap, options.seed);
    if (exact.max_gap < cert.max_gap * (1.0 - 1e-12)) {
      summary.cover = std::move(candidate);
      summary.termination = RefineSummary::Termination::kConstruction;
      cert = exact;
    }
  }
  if (!(cert.max_gap < 1.0)) {
    cert = TrivialCover(&summary.cover);
    if (count > 1) summary.termination = RefineSummary::Termination::kReachedBudget;
  }
  return finish(cert);
}

namespace {

// FewerBalls' removal search from the certified cover `start` (the
// optimised lattice cover, or any certified cover), timed from t0.
RefineSummary RemoveCentres(const BallCover& start, const RefineOptions& options,
                            std::chrono::steady_clock::time_point t0) {
  const Ball& ball = start.ball;
  const double eps = start.eps;
  const int dim = ball.dim();
  const double R = ball.radius, target = eps / R;
  RefineSummary summary;
  summary.initial_count = start.count();
  summary.cover = start;
  summary.radius = start.certificate.max_gap;
  summary.termination = RefineSummary::Termination::kNoImprovement;
  // Unit coordinates y = L'(x - c) / R, with P = L L' (identity for a
  // Euclidean ball): they map the ellipsoid onto the unit ball and |.|_P onto
  // R |.|, so the refinement is the Euclidean one there (as in
  // lattice_cover.h).
  Eigen::MatrixXd lt = Eigen::MatrixXd::Identity(dim, dim);
  if (!ball.euclidean()) lt = Eigen::LLT<Eigen::MatrixXd>(ball.P).matrixL().transpose();
  const Eigen::MatrixXd back = lt.inverse();

  // Try a candidate in unit coordinates; on success (certified in the
  // original coordinates and norm) it becomes the summary's cover.
  std::vector<BallCover> accepted;  // every cover accepted, fewest last
  auto accept = [&](const Eigen::MatrixXd& y, double unit_gap) {
    if (!(unit_gap <= target)) return false;
    BallCover cover;
    cover.ball = ball;
    cover.eps = eps;
    cover.centers = (back * (R * y)).colwise() + ball.center;
    cover.method = "refined";
    VerifyOptions vo;
    vo.empirical.seed = options.seed;
    cover.certificate = VerifyCover(cover, vo);
    if (!cover.certificate.covered) return false;
    accepted.push_back(cover);
    summary.cover = cover;
    summary.radius = cover.certificate.max_gap;
    summary.termination = RefineSummary::Termination::kConverged;
    return true;
  };

  Eigen::MatrixXd current = lt * (start.centers.colwise() - ball.center) / R;
  std::mt19937_64 rng(options.seed);
  while (current.cols() > 1) {
    const int n = static_cast<int>(current.cols());
    bool removed = false;
    // At most n balls of radius below 1 never cover the unit n-ball
    // (MinimalCoveringRadius, docs/theory.md): no search is needed to know
    // that n - 1 <= dim centres fail when eps < R, in any dimension.
    if (dim >= 2 && n - 1 <= dim && target < 1.0) break;
    if (dim == 3 && n - 1 <= internal::kExactSearch3DMaxCount) {
      // The exact 3-D search (refine3d.cc). Warm starts: the removals in
      // RemovalOrder3D's order, at most kWarmStarts3D of them, each
      // re-optimised with the exact-gap polish.
      const std::vector<int> order = internal::RemovalOrder3D(current);
      for (int t = 0; t < std::min(n, kWarmStarts3D) && !removed; ++t) {
        Eigen::Matrix3Xd y(3, n - 1);
        for (int i = 0, c = 0; i < n; ++i) {
          if (i != order[t]) y.col(c++) = current.col(i);
        }
        const double g = internal::WarmStart3D(&y, options.max_iterations, target);
        ++summary.starts_run;
        if (accept(y, g)) {
          current = y;
          removed = true;
        }
      }
      if (!removed) {
        // The multi-start of MinimalCoveringRadius with n - 1 centres, its
        // hops included, stopped once the gap is <= eps / R. It does not
        // depend on the current centres: it is the same search for every
        // ball and lattice, seeded by options.seed.
        double g;
        const Eigen::MatrixXd z = internal::BestConfiguration3D(
            n - 1, options.starts, options.hops, options.chains, options.max_iterations,
            options.seed, &g, &summary.starts_run, &summary.hops_run, target);
        if (accept(z, g)) {
          current = z;
          removed = true;
        }
      }
      if (!removed) break;
      continue;
    }
    // Above 3-D each attempt draws from a generator of its own, seeded by
    // the seed, the count it tries and the attempt, and the fresh starts
    // stop at the first that holds: what an attempt does then depends on
    // none of the randomness the attempts before it drew, so a run with
    // more starts repeats a run with fewer up to the first removal the
    // fewer starts miss, and never ends with more centres.
    const auto attempt_rng = [&](std::uint64_t attempt) {
      return std::mt19937_64(options.seed ^
                             (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(n - 1)) ^
                             (0xC2B2AE3D27D4EB4FULL * (attempt + 1)));
    };
    // Warm starts: drop centre k, re-optimise the rest.
    for (int k = 0; k < n && !removed; ++k) {
      Eigen::MatrixXd y(dim, n - 1);
      for (int i = 0, c = 0; i < n; ++i) {
        if (i != k) y.col(c++) = current.col(i);
      }
      double g;
      std::mt19937_64 warm_rng = dim >= 4 ? attempt_rng(k) : std::mt19937_64();
      Eigen::MatrixXd z = BestConfiguration(dim, n - 1, options, dim >= 4 ? warm_rng : rng, &y, 1,
                                            &g, &summary.starts_run);
      if (accept(z, g)) {
        current = z;
        removed = true;
      }
    }
    if (!removed && dim >= 4) {  // fresh starts with n - 1 centres, until one holds
      std::mt19937_64 fresh_rng = attempt_rng(static_cast<std::uint64_t>(n));
      for (int s = 0; s < options.starts && !removed; ++s) {
        double g;
        Eigen::MatrixXd z =
            BestConfiguration(dim, n - 1, options, fresh_rng, nullptr, 1, &g, &summary.starts_run);
        if (accept(z, g)) {
          current = z;
          removed = true;
        }
      }
    }
    if (!removed && dim < 4) {  // fresh multi-start with n - 1 centres
      double g;
      // In 2-D the hops follow, until the cover holds at eps.
      Eigen::MatrixXd z = BestConfiguration(dim, n - 1, options, rng, nullptr, options.starts, &g,
                                            &summary.starts_run, dim == 2 ? options.hops : 0,
                                            &summary.hops_run, target);
      if (accept(z, g)) {
        current = z;
        removed = true;
      }
    }
    if (!removed) break;
  }
  // Above 3-D an acceptance may rest on a 20,000-sample check (when the
  // exact n-D check was not affordable): the fewest cover that also passes
  // the final, larger check is returned, else the start (certified).
  if (dim >= 4 && !accepted.empty()) {
    summary.cover = start;
    summary.radius = start.certificate.max_gap;
    summary.termination = RefineSummary::Termination::kNoImprovement;
    while (!accepted.empty()) {
      BallCover& cover = accepted.back();
      VerifyOptions vo;
      vo.empirical = FinalEmpiricalCheck(dim, cover.centers.cols(), options.seed);
      cover.certificate = VerifyCover(cover, vo);
      if (cover.certificate.covered) {
        summary.cover = cover;
        summary.radius = cover.certificate.max_gap;
        summary.termination = RefineSummary::Termination::kConverged;
        break;
      }
      accepted.pop_back();
    }
  }
  summary.seconds = internal::SecondsSince(t0);
  summary.message = BriefReport(summary.cover.certificate, eps);
  return summary;
}

}  // namespace

FewerBallsOutcome TryFewerBalls(const Ball& ball, double eps, const Lattice& lattice,
                                const RefineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const LatticeCoverOptions lo = FewerBallsPlacement(ball, eps, options);
  const int dim = ball.dim();
  // Before the offset search, its own estimate; before the refinement, the
  // estimate from the lattice cover's actual size.
  const auto refusal = [&](FewerBallsOverBudget::Stage stage, const std::string& what,
                           double estimate, std::int64_t centres, const std::string& advice) {
    FewerBallsOverBudget over;
    over.stage = stage;
    over.estimate_seconds = estimate;
    over.max_seconds = options.max_seconds;
    over.centres = centres;
    std::ostringstream os;
    os << "refine: " << what << " would take about " << BriefSeconds(estimate)
       << " s (estimate; options.max_seconds = " << BriefSeconds(options.max_seconds)
       << " s): " << advice;
    over.message = os.str();
    return over;
  };
  const double place = internal::LatticeCoverSeconds(ball, eps, lattice, lo, /*builds_cover=*/true);
  if (place > options.max_seconds) {
    std::ostringstream what;
    what << "the optimised lattice cover of a ball of radius " << ball.radius << " at eps = " << eps
         << " in dimension " << dim << " (its offset search)";
    return refusal(FewerBallsOverBudget::Stage::kOffsetSearch, what.str(), place, 0,
                   "use a larger eps");
  }
  const BallCover lat = MakeLatticeCover(ball, eps, lattice, lo);  // checks the dimension
  const double refinement = RefinementSeconds(dim, lat.count(), eps / ball.radius, options);
  if (refinement > options.max_seconds) {
    std::ostringstream what;
    what << "FewerBalls from " << lat.count() << " lattice centres in dimension " << dim
         << " with starts = " << options.starts;
    // The hops run in 2-D and in the exact 3-D search (at most
    // kExactSearch3DMaxCount centres, which every 3-D refinement reaches).
    const bool hopping = dim == 2 || dim == 3;
    if (hopping) what << ", hops = " << options.hops;
    what << ", max_iterations = " << options.max_iterations;
    return refusal(FewerBallsOverBudget::Stage::kRefinement, what.str(), refinement, lat.count(),
                   std::string("use a larger eps or fewer starts") + (hopping ? " or hops" : ""));
  }
  return RemoveCentres(lat, options, t0);
}

namespace {

// The throwing form of both FewerBalls: the refusal's text is the message.
RefineSummary SummaryOrThrow(FewerBallsOutcome outcome) {
  if (const auto* over = std::get_if<FewerBallsOverBudget>(&outcome)) {
    throw InvalidArgumentError(over->message);
  }
  return std::get<RefineSummary>(std::move(outcome));
}

}  // namespace

RefineSummary FewerBalls(const Ball& ball, double eps, const Lattice& lattice,
                         const RefineOptions& options) {
  return SummaryOrThrow(TryFewerBalls(ball, eps, lattice, options));
}

namespace {

// FewerBalls(start)'s checks: a valid cover, valid options, and a
// certificate of its own (VerifyCover, which is exact in 1-3 D and for few
// centres above) that proves it covers: a start certified only by sampling
// could hand its gaps on to the result.
Certificate CheckStart(const BallCover& start, const RefineOptions& options) {
  start.ball.Validate();
  if (!std::isfinite(start.eps) || start.eps <= 0.0) {
    std::ostringstream os;
    os << "refine: the start cover's eps = " << start.eps << " must be finite and > 0";
    throw InvalidArgumentError(os.str());
  }
  CheckOptions(options);
  if (start.centers.rows() != start.ball.dim() || start.centers.cols() < 1 ||
      !start.centers.allFinite()) {
    std::ostringstream os;
    os << "refine: the start cover's centres must be a " << start.ball.dim()
       << " x N matrix (N >= 1) of finite numbers; got " << start.centers.rows() << " x "
       << start.centers.cols();
    throw InvalidArgumentError(os.str());
  }
  return VerifyCover(start);
}

std::string StartRefusal(const BallCover& start, const Certificate& cert) {
  std::ostringstream os;
  os << "refine: the start cover (" << start.count()
     << " centres) is not certified: " << ToString(cert.kind)
     << (cert.covered ? "" : ", not covered") << ", largest gap " << cert.max_gap
     << " (eps = " << start.eps << "); FewerBalls starts only from a cover proved to cover";
  return os.str();
}

}  // namespace

double FewerBallsSeconds(const BallCover& start, const RefineOptions& options) {
  start.ball.Validate();
  CheckOptions(options);
  return RefinementSeconds(start.ball.dim(), start.count(), start.eps / start.ball.radius, options);
}

FewerBallsOutcome TryFewerBalls(const BallCover& start, const RefineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const Certificate cert = CheckStart(start, options);
  if (!cert.covered || cert.kind == CertificateKind::kEmpirical) {
    throw InvalidArgumentError(StartRefusal(start, cert));
  }
  const double refinement = FewerBallsSeconds(start, options);
  if (refinement > options.max_seconds) {
    FewerBallsOverBudget over;
    over.stage = FewerBallsOverBudget::Stage::kRefinement;
    over.estimate_seconds = refinement;
    over.max_seconds = options.max_seconds;
    over.centres = start.count();
    std::ostringstream os;
    os << "refine: FewerBalls from " << start.count() << " centres in dimension "
       << start.ball.dim() << " with starts = " << options.starts << " would take about "
       << BriefSeconds(refinement)
       << " s (estimate; options.max_seconds = " << BriefSeconds(options.max_seconds)
       << " s): use a larger eps or fewer starts";
    over.message = os.str();
    return over;
  }
  BallCover first = start;
  first.certificate = cert;
  return RemoveCentres(first, options, t0);
}

RefineSummary FewerBalls(const BallCover& start, const RefineOptions& options) {
  return SummaryOrThrow(TryFewerBalls(start, options));
}

}  // namespace spherecover
