// Copyright 2026 The spherecover Authors.
// CertifyExact: the largest gap of a 2-D or 3-D cover from the Voronoi diagram
// of its centres. The only translation unit that includes CGAL
// (CONTRIBUTING.md, "Layout and dependencies"); CGAL supplies the Delaunay
// combinatorics (exact predicates) and nearest-vertex queries, the candidate
// points are constructed here in double. The candidate set is derived in
// certificate.h.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "cover/certify_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"

namespace spherecover {
namespace internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vb2>;
using Delaunay2 = CGAL::Delaunay_triangulation_2<K, Tds2>;
using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Cb3 = CGAL::Delaunay_triangulation_cell_base_3<K>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vb3, Cb3>;
using Delaunay3 = CGAL::Delaunay_triangulation_3<K, Tds3>;

// Candidate construction and bookkeeping, independent of where the
// combinatorics (which pairs, triples, quadruples) come from. `Nearest`
// returns the index of a nearest centre of a point of the ball.
class Candidates {
 public:
  // `neighbours` (optional): the Delaunay neighbours of each centre, which
  // define its Voronoi cell; a candidate that is clearly outside the cell of
  // the centre it was built from is not an extreme point of that cell and
  // is skipped without a nearest-centre query. Not owned.
  Candidates(const Eigen::MatrixXd& Y, const Eigen::VectorXd& c, double R,
             const std::vector<std::vector<int>>* neighbours = nullptr)
      : Y_(Y), c_(c), R_(R), d_(static_cast<int>(c.size())), neighbours_(neighbours) {}

  // Evaluates f(x) = min_i |x - x_i| at x if x lies in the ball (points on
  // the sphere that rounding put just outside are projected back) and in
  // (up to rounding) the Voronoi cell of centre `owner`.
  template <typename Nearest>
  void Add(Eigen::VectorXd x, int owner, Nearest&& nearest) {
    const double r = (x - c_).norm();
    if (r > R_) {
      if (r > R_ * (1.0 + 1e-9)) return;
      x = c_ + (x - c_) * (R_ / r);
    }
    if (neighbours_ != nullptr) {
      const double own = (x - Y_.col(owner)).squaredNorm();
      for (int k : (*neighbours_)[owner]) {
        if ((x - Y_.col(k)).squaredNorm() < own * (1.0 - 1e-9)) {
          ++skipped_;
          return;
        }
      }
    }
    const int i = nearest(x, owner);
    const double g = (x - Y_.col(i)).norm();
    ++evaluated_;
    if (g > best_ || witness_.size() == 0) {
      best_ = g;
      witness_ = x;
    }
  }

  // (c) The point of the sphere farthest from x_i: the antipode of x_i's
  // direction from c (any sphere point if x_i = c).
  template <typename Nearest>
  void AddAntipode(int i, Nearest&& nearest) {
    const Eigen::VectorXd v = Y_.col(i) - c_;
    const double nv = v.norm();
    if (nv > 0) {
      Add(c_ - v * (R_ / nv), i, nearest);
    } else {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(d_);
      e[0] = R_;
      Add(c_ + e, i, nearest);
    }
  }

  // (b) The bisector hyperplane of x_i, x_j meets the sphere in a
  // (d-2)-sphere S (centre q, radius r). On S the distance to x_i (= to x_j)
  // is extremal where (x - c).u is, u = c - x_i projected on the plane:
  // x = q +- r u/|u|. In 2-D these are the two points where the bisector
  // line crosses the circle; in 3-D the extreme points of the circle S.
  template <typename Nearest>
  void AddBisector(int i, int j, Nearest&& nearest) {
    const Eigen::VectorXd n = Y_.col(j) - Y_.col(i);
    const double nn = n.squaredNorm();
    if (!(nn > 0)) return;
    const Eigen::VectorXd m = 0.5 * (Y_.col(i) + Y_.col(j));
    const double t = n.dot(m - c_) / nn;
    const Eigen::VectorXd q = c_ + t * n;
    const double dist2 = t * t * nn;
    if (dist2 > R_ * R_) return;
    const double r = std::sqrt(std::max(0.0, R_ * R_ - dist2));
    Eigen::VectorXd u = c_ - Y_.col(i);
    u -= (u.dot(n) / nn) * n;
    if (!(u.norm() > 1e-14 * std::sqrt(nn))) {
      // |x - x_i| is constant on S: any unit vector in the plane will do.
      int k = 0;
      n.cwiseAbs().minCoeff(&k);
      u = Eigen::VectorXd::Zero(d_);
      u[k] = 1.0;
      u -= (u.dot(n) / nn) * n;
    }
    u.normalize();
    Add(q + r * u, i, nearest);
    Add(q - r * u, i, nearest);
  }

  // (b, 3-D) The line of points equidistant from x_i, x_j, x_k (through the
  // triangle's circumcentre, along its normal) meets the sphere.
  template <typename Nearest>
  void AddEquidistantLine(int i, int j, int k, Nearest&& nearest) {
    const Eigen::Vector3d p = Y_.col(i), a = Eigen::Vector3d(Y_.col(j)) - p,
                          b = Eigen::Vector3d(Y_.col(k)) - p;
    const Eigen::Vector3d normal = a.cross(b);
    if (!(normal.norm() > 1e-14 * a.norm() * b.norm())) return;  // collinear
    // The circumcentre in closed form, p + (|a|^2 b - |b|^2 a) x (a x b) /
    // (2 |a x b|^2): every term scales with the centres, so its relative
    // error is that of the triangle's shape, whatever R is. A 3x3 solve with
    // rows 2a, 2b and a x b (scales R, R and R^2) lost a relative R of its
    // accuracy: at R = 1.9e10 the largest gap came out 1.0e-7 too small, and
    // that of CertifyExactBruteForce 1.7e-7 (tests/cover/certificate_test.cc,
    // VerifyCover.ScaleInvariance).
    const Eigen::Vector3d o = p + (a.squaredNorm() * b - b.squaredNorm() * a).cross(normal) /
                                      (2.0 * normal.squaredNorm());
    const Eigen::Vector3d w = normal.normalized();
    const Eigen::Vector3d oc = o - Eigen::Vector3d(c_);
    // |oc + s w|^2 = R^2.
    const double bq = oc.dot(w);
    const double disc = bq * bq - (oc.squaredNorm() - R_ * R_);
    if (disc < 0) return;
    const double sq = std::sqrt(disc);
    Add(Eigen::VectorXd(o + (-bq + sq) * w), i, nearest);
    Add(Eigen::VectorXd(o + (-bq - sq) * w), i, nearest);
  }

  // (a) A Voronoi vertex: the circumcentre of d + 1 centres, if inside.
  template <typename Nearest>
  void AddCircumcentre(const std::vector<int>& idx, Nearest&& nearest) {
    Eigen::MatrixXd A(d_, d_);
    Eigen::VectorXd rhs(d_);
    const Eigen::VectorXd p = Y_.col(idx[0]);
    for (int r = 0; r < d_; ++r) {
      const Eigen::VectorXd e = Y_.col(idx[r + 1]) - p;
      A.row(r) = 2.0 * e.transpose();
      rhs[r] = e.squaredNorm();
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (lu.rank() < d_) return;  // degenerate simplex
    const Eigen::VectorXd o = p + lu.solve(rhs);
    if (!o.allFinite() || (o - c_).norm() > R_) return;
    Add(o, idx[0], nearest);
  }

  double best() const { return best_; }
  const Eigen::VectorXd& witness() const { return witness_; }
  long long evaluated() const { return evaluated_; }
  long long skipped() const { return skipped_; }

 private:
  const Eigen::MatrixXd& Y_;
  const Eigen::VectorXd& c_;
  double R_;
  int d_;
  const std::vector<std::vector<int>>* neighbours_;
  double best_ = 0.0;
  Eigen::VectorXd witness_;
  long long evaluated_ = 0;
  long long skipped_ = 0;
};

Certificate Finish(const BallCover& cover, const EuclideanCover& e, const Candidates& cand,
                   const std::string& method) {
  Certificate cert;
  cert.kind = CertificateKind::kExact;
  cert.max_gap = cand.best();
  cert.witness = e.ToOriginal(cand.witness());
  cert.covered = GapCovered(cert.max_gap, cover.eps);
  std::ostringstream os;
  os << method << ", N = " << cover.count() << ", " << cand.evaluated() << " candidates evaluated, "
     << cand.skipped() << " outside their cell";
  cert.method = os.str();
  return cert;
}

// 1-D: the gap is attained at an end of the interval or at a midpoint of
// two consecutive centres.
Certificate Exact1d(const BallCover& cover, const EuclideanCover& e) {
  std::vector<double> xs(e.centers.data(), e.centers.data() + e.centers.cols());
  std::sort(xs.begin(), xs.end());
  const double lo = e.center[0] - e.radius, hi = e.center[0] + e.radius;
  const Eigen::MatrixXd Y = Eigen::Map<const Eigen::MatrixXd>(xs.data(), 1, xs.size());
  Candidates cand(Y, e.center, e.radius);
  auto nearest = [&](const Eigen::VectorXd& x, int) {
    const auto it = std::lower_bound(xs.begin(), xs.end(), x[0]);
    int k = static_cast<int>(it - xs.begin());
    if (k == static_cast<int>(xs.size())) return k - 1;
    if (k > 0 && x[0] - xs[k - 1] < xs[k] - x[0]) return k - 1;
    return k;
  };
  cand.Add(Eigen::VectorXd::Constant(1, lo), 0, nearest);
  cand.Add(Eigen::VectorXd::Constant(1, hi), 0, nearest);
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    cand.Add(Eigen::VectorXd::Constant(1, 0.5 * (xs[k] + xs[k + 1])), 0, nearest);
  }
  return Finish(cover, e, cand, "interval-1d");
}

Certificate Exact2d(const BallCover& cover, const EuclideanCover& e) {
  const Eigen::MatrixXd& Y = e.centers;
  const int N = static_cast<int>(Y.cols());
  std::vector<std::pair<K::Point_2, int>> pts;
  pts.reserve(N);
  for (int i = 0; i < N; ++i) pts.emplace_back(K::Point_2(Y(0, i), Y(1, i)), i);
  Delaunay2 dt(pts.begin(), pts.end());
  if (dt.dimension() < 2 && N <= 64) return CertifyExactBruteForce(cover);

  // Centre index -> vertex (duplicates are merged: only survivors appear)
  // and the Delaunay neighbours of each centre.
  std::vector<Delaunay2::Vertex_handle> vertex_of(N);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    vertex_of[v->info()] = v;
  }
  std::vector<std::vector<int>> neighbours(N);
  for (auto ed = dt.finite_edges_begin(); ed != dt.finite_edges_end(); ++ed) {
    const int a = ed->first->vertex(Delaunay2::cw(ed->second))->info();
    const int b = ed->first->vertex(Delaunay2::ccw(ed->second))->info();
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  }
  Candidates cand(Y, e.center, e.radius, &neighbours);
  // The candidate lies in (or at the boundary of) its owner's cell, so the
  // walk from the owner's incident face is short.
  auto nearest = [&](const Eigen::VectorXd& x, int owner) {
    return dt.nearest_vertex(K::Point_2(x[0], x[1]), vertex_of[owner]->face())->info();
  };
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    cand.AddCircumcentre({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()},
                         nearest);
  }
  for (auto ed = dt.finite_edges_begin(); ed != dt.finite_edges_end(); ++ed) {
    const Delaunay2::Face_handle f = ed->first;
    cand.AddBisector(f->vertex(Delaunay2::cw(ed->second))->info(),
                     f->vertex(Delaunay2::ccw(ed->second))->info(), nearest);
  }
  // The antipodes of the surviving vertices suffice (a duplicate has the
  // same antipode).
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    cand.AddAntipode(v->info(), nearest);
  }
  return Finish(cover, e, cand,
                dt.dimension() == 2 ? "voronoi-2d (CGAL Delaunay_triangulation_2)"
                                    : "voronoi-2d collinear (CGAL Delaunay_triangulation_2)");
}

Certificate Exact3d(const BallCover& cover, const EuclideanCover& e) {
  const Eigen::MatrixXd& Y = e.centers;
  const int N = static_cast<int>(Y.cols());
  std::vector<std::pair<K::Point_3, int>> pts;
  pts.reserve(N);
  for (int i = 0; i < N; ++i) pts.emplace_back(K::Point_3(Y(0, i), Y(1, i), Y(2, i)), i);
  Delaunay3 dt(pts.begin(), pts.end());
  if (dt.dimension() < 3 && N <= 64) return CertifyExactBruteForce(cover);

  std::vector<Delaunay3::Vertex_handle> vertex_of(N);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    vertex_of[v->info()] = v;
  }
  std::vector<std::vector<int>> neighbours(N);
  if (dt.dimension() >= 1) {
    for (auto ed = dt.finite_edges_begin(); ed != dt.finite_edges_end(); ++ed) {
      const int a = ed->first->vertex(ed->second)->info();
      const int b = ed->first->vertex(ed->third)->info();
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  }
  Candidates cand(Y, e.center, e.radius, &neighbours);
  auto nearest = [&](const Eigen::VectorXd& x, int owner) {
    return dt.nearest_vertex(K::Point_3(x[0], x[1], x[2]), vertex_of[owner]->cell())->info();
  };
  // In dimension 3 the cells are tetrahedra (Voronoi vertices); in
  // dimension 2 (coplanar centres) the triangulation's facets are the
  // triangles, whose equidistant lines are the Voronoi edges, and there are
  // no Voronoi vertices.
  if (dt.dimension() == 3) {
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
      cand.AddCircumcentre(
          {c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()},
          nearest);
    }
  }
  if (dt.dimension() >= 2) {
    for (auto f = dt.finite_facets_begin(); f != dt.finite_facets_end(); ++f) {
      const Delaunay3::Cell_handle c = f->first;
      const int i = f->second;
      cand.AddEquidistantLine(c->vertex((i + 1) & 3)->info(), c->vertex((i + 2) & 3)->info(),
                              c->vertex((i + 3) & 3)->info(), nearest);
    }
  }
  for (int a = 0; a < N; ++a) {
    for (int b : neighbours[a]) {
      if (a < b) cand.AddBisector(a, b, nearest);
    }
  }
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    cand.AddAntipode(v->info(), nearest);
  }
  std::ostringstream os;
  os << "voronoi-3d (CGAL Delaunay_triangulation_3, dimension " << dt.dimension() << ")";
  return Finish(cover, e, cand, os.str());
}

}  // namespace

Certificate CertifyExactBruteForce(const BallCover& cover) {
  ValidateCoverForCheck(cover);
  const int d = cover.ball.dim();
  if (d != 2 && d != 3) {
    throw InvalidArgumentError("CertifyExactBruteForce: dim = " + std::to_string(d) +
                               " (supported: 2, 3)");
  }
  const EuclideanCover e = ToEuclidean(cover);
  const Eigen::MatrixXd& Y = e.centers;
  const int N = static_cast<int>(Y.cols());
  Candidates cand(Y, e.center, e.radius);
  auto nearest = [&](const Eigen::VectorXd& x, int) {
    int best = 0;
    double bd = (Y.col(0) - x).squaredNorm();
    for (int i = 1; i < N; ++i) {
      const double di = (Y.col(i) - x).squaredNorm();
      if (di < bd) {
        bd = di;
        best = i;
      }
    }
    return best;
  };
  for (int i = 0; i < N; ++i) {
    cand.AddAntipode(i, nearest);
    for (int j = i + 1; j < N; ++j) {
      cand.AddBisector(i, j, nearest);
      for (int k = j + 1; k < N; ++k) {
        if (d == 2) {
          cand.AddCircumcentre({i, j, k}, nearest);
          continue;
        }
        cand.AddEquidistantLine(i, j, k, nearest);
        for (int l = k + 1; l < N; ++l) cand.AddCircumcentre({i, j, k, l}, nearest);
      }
    }
  }
  return Finish(cover, e, cand, "candidates-brute-force (all pairs, triples, quadruples)");
}

}  // namespace internal

Certificate CertifyExact(const BallCover& cover) {
  internal::ValidateCoverForCheck(cover);
  const int d = cover.ball.dim();
  if (d < 1 || d > 3) {
    throw InvalidArgumentError("CertifyExact: dim = " + std::to_string(d) +
                               " (supported: 1, 2, 3; use CertifyEmpirical above 3)");
  }
  internal::MetricAllowance(cover.ball);  // refuses an unusable P before any work
  const internal::EuclideanCover e = internal::ToEuclidean(cover);
  Certificate cert = d == 1               ? internal::Exact1d(cover, e)
                     : cover.count() <= d ? internal::CertifyExactBruteForce(cover)
                     : d == 2             ? internal::Exact2d(cover, e)
                                          : internal::Exact3d(cover, e);
  internal::ApplyMetricAllowance(cover, &cert);
  return cert;
}

}  // namespace spherecover
