// Copyright 2026 The spherecover Authors.
// Local minimisation of the covering density; see covering_optimization.h.
#include "spherecover/lattice/covering_optimization.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <utility>

#include "spherecover/core/error.h"

namespace spherecover {
namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

constexpr int kMaxDim = 10;

// A wall of an L-type domain: <coefficients, G> >= 0, Frobenius-normalised.
struct Wall {
  Mat coefficients;
};

// Canonical representative of a simplex modulo translations and x -> -x:
// the lexicographically smallest row-sorted translate of +-S.
std::pair<std::vector<std::int64_t>, IntMatrix> Canonical(const IntMatrix& s) {
  const int rows = static_cast<int>(s.rows());
  const int n = static_cast<int>(s.cols());
  std::vector<std::int64_t> best;
  IntMatrix best_matrix;
  std::vector<std::vector<std::int64_t>> r(static_cast<std::size_t>(rows),
                                           std::vector<std::int64_t>(static_cast<std::size_t>(n)));
  for (int v = 0; v < rows; ++v) {
    for (int sign = -1; sign <= 1; sign += 2) {
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < n; ++j) {
          r[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = sign * (s(i, j) - s(v, j));
        }
      }
      std::sort(r.begin(), r.end());
      std::vector<std::int64_t> flat;
      flat.reserve(static_cast<std::size_t>(rows * n));
      for (const auto& row : r) flat.insert(flat.end(), row.begin(), row.end());
      if (best.empty() || flat < best) best = std::move(flat);
    }
  }
  best_matrix.resize(rows, n);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < n; ++j) best_matrix(i, j) = best[static_cast<std::size_t>(i * n + j)];
  }
  // Put the origin first (it is one of the rows).
  for (int i = 0; i < rows; ++i) {
    if (best_matrix.row(i).isZero()) {
      best_matrix.row(i).swap(best_matrix.row(0));
      break;
    }
  }
  return {std::move(best), std::move(best_matrix)};
}

Mat WallMatrix(const IntMatrix& simplex, const IntMatrix& q_row) {
  const int n = static_cast<int>(simplex.cols());
  Mat v(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) v(i, j) = static_cast<double>(simplex(i + 1, j) - simplex(0, j));
  }
  Vec w(n);
  for (int j = 0; j < n; ++j) w(j) = static_cast<double>(q_row(0, j) - simplex(0, j));
  const Vec lambda = v.transpose().partialPivLu().solve(w);
  Mat wall = w * w.transpose() - v.transpose() * lambda.asDiagonal() * v;
  wall = 0.5 * (wall + wall.transpose());
  const double norm = wall.norm();
  if (norm > 0) wall /= norm;
  return wall;
}

// Gift-wrapping Delaunay triangulation; optionally collects the walls.
DelaunayTriangulation Triangulate(const Mat& gram, double radius_squared_hint,
                                  std::vector<Wall>* walls) {
  const int n = static_cast<int>(gram.rows());
  const Lattice lattice("delaunay", gram);
  const Mat& basis = lattice.basis();  // x = basis * c
  double r2 =
      radius_squared_hint > 0 ? 4.0 * radius_squared_hint * 1.05 : 4.0 * gram.diagonal().maxCoeff();
  for (int attempt = 0; attempt < 40; ++attempt, r2 *= 1.5) {
    ShortVectorOptions sv_options;
    sv_options.modulo_sign = false;
    sv_options.max_vectors = 20'000'000;
    const std::vector<IntVector> sv = ShortVectors(lattice, r2, sv_options);
    const int m = static_cast<int>(sv.size());
    if (m == 0) continue;
    IntMatrix svc(n, m);
    for (int k = 0; k < m; ++k) svc.col(k) = sv[static_cast<std::size_t>(k)];
    const Mat sve = basis * svc.cast<double>();
    const Vec svn = sve.colwise().squaredNorm().transpose();

    // Minimises t over candidates y with d.y > 0, t = (|y|^2 - 2 e.y) / (2 d.y).
    auto next_point = [&](const Vec& d, const Vec& e, double* t_out) -> int {
      const Vec den = 2.0 * (sve.transpose() * d);
      const Vec num = svn - 2.0 * (sve.transpose() * e);
      const double tol = 1e-9 * d.norm();
      int best = -1;
      double best_t = std::numeric_limits<double>::infinity();
      for (int k = 0; k < m; ++k) {
        if (den(k) > tol) {
          const double t = num(k) / den(k);
          if (t < best_t) {
            best_t = t;
            best = k;
          }
        }
      }
      *t_out = best_t;
      return best;
    };

    // Initial empty sphere through 0, grown one point at a time.
    std::mt19937_64 rng(1);
    std::normal_distribution<double> normal;
    IntMatrix start(1, n);
    start.setZero();
    Vec centre = Vec::Zero(n);
    bool failed = false;
    while (start.rows() < n + 1) {
      Vec d(n);
      for (int j = 0; j < n; ++j) d(j) = normal(rng);
      const int k0 = static_cast<int>(start.rows());
      if (k0 > 1) {
        Mat a(n, k0 - 1);
        for (int i = 1; i < k0; ++i) a.col(i - 1) = basis * start.row(i).transpose().cast<double>();
        Eigen::HouseholderQR<Mat> qr(a);
        const Mat q = qr.householderQ() * Mat::Identity(n, k0 - 1);
        d -= q * (q.transpose() * d);
      }
      double t = 0;
      const int k = next_point(d, centre, &t);
      if (k < 0) {
        failed = true;
        break;
      }
      start.conservativeResize(k0 + 1, Eigen::NoChange);
      start.row(k0) = svc.col(k).transpose();
      centre += t * d;
    }
    if (failed) continue;

    std::map<std::vector<std::int64_t>, int> seen;
    std::vector<IntMatrix> simplices;
    std::vector<int> queue;
    std::map<std::vector<std::int64_t>, int> wall_index;
    std::vector<Wall> found_walls;
    {
      auto canon = Canonical(start);
      seen.emplace(std::move(canon.first), 0);
      simplices.push_back(std::move(canon.second));
      queue.push_back(0);
    }
    double max_r2 = 0;
    bool too_small = false;
    while (!queue.empty() && !too_small) {
      const int index = queue.back();
      queue.pop_back();
      const IntMatrix s = simplices[static_cast<std::size_t>(index)];
      Mat p(n + 1, n);
      for (int i = 0; i <= n; ++i)
        p.row(i) = (basis * s.row(i).transpose().cast<double>()).transpose();
      Mat a(n, n);
      Vec b(n);
      for (int i = 0; i < n; ++i) {
        a.row(i) = p.row(i + 1) - p.row(0);
        b(i) = 0.5 * (p.row(i + 1).squaredNorm() - p.row(0).squaredNorm());
      }
      Eigen::PartialPivLU<Mat> lu(a);
      const Vec c = lu.solve(b);
      const double rs2 = (c - p.row(0).transpose()).squaredNorm();
      max_r2 = std::max(max_r2, rs2);
      const Mat ainv = lu.inverse();
      for (int i = 0; i <= n; ++i) {
        const Vec d = i == 0 ? Vec(ainv.rowwise().sum()) : Vec(-ainv.col(i - 1));
        const int j0 = i == 0 ? 1 : 0;
        const Vec e = c - p.row(j0).transpose();
        double t = 0;
        const int k = next_point(d, e, &t);
        if (k < 0) {
          too_small = true;
          break;
        }
        const Vec new_centre = c + t * d;
        const double rn2 = (new_centre - p.row(j0).transpose()).squaredNorm();
        if (4.0 * std::max(rn2, rs2) > r2 * (1 - 1e-9)) {
          too_small = true;
          break;
        }
        IntMatrix q = s.row(j0) + svc.col(k).transpose();
        if (walls != nullptr) {
          Mat w = WallMatrix(s, q);
          std::vector<std::int64_t> key;
          for (int r = 0; r < n; ++r) {
            for (int cc = r; cc < n; ++cc) key.push_back(std::llround(w(r, cc) * 1e8));
          }
          if (wall_index.emplace(std::move(key), static_cast<int>(found_walls.size())).second) {
            found_walls.push_back(Wall{std::move(w)});
          }
        }
        IntMatrix next(n + 1, n);
        int row = 0;
        for (int r = 0; r <= n; ++r) {
          if (r != i) next.row(row++) = s.row(r);
        }
        next.row(n) = q;
        auto canon = Canonical(next);
        if (seen.emplace(std::move(canon.first), static_cast<int>(simplices.size())).second) {
          queue.push_back(static_cast<int>(simplices.size()));
          simplices.push_back(std::move(canon.second));
        }
      }
    }
    if (too_small) continue;
    DelaunayTriangulation result;
    result.dim = n;
    result.simplices = std::move(simplices);
    result.max_circumradius_squared = max_r2;
    if (walls != nullptr) *walls = std::move(found_walls);
    return result;
  }
  throw InvalidArgumentError("ComputeDelaunayTriangulation: candidate radius did not converge");
}

// --- The convex problem of one L-type ---------------------------------------

int SymSize(int n) { return n * (n + 1) / 2; }

Mat GramOf(const double* x, int n) {
  Mat g(n, n);
  int k = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      g(a, b) = x[k];
      g(b, a) = x[k];
      ++k;
    }
  }
  return g;
}

Vec VecOf(const Mat& g) {
  const int n = static_cast<int>(g.rows());
  Vec x(SymSize(n));
  int k = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) x(k++) = g(a, b);
  }
  return x;
}

// d f / d x for f with matrix gradient m (symmetric).
void AddMatrixGradient(const Mat& m, double scale, double* grad) {
  const int n = static_cast<int>(m.rows());
  int k = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) grad[k++] += scale * (a == b ? m(a, a) : 2.0 * m(a, b));
  }
}

// n <= kMaxDim (the header's limit): the per-simplex algebra lives on the
// stack. The barrier's cost is almost all here (one call per simplex per
// evaluation, thousands of simplices), and heap matrices made malloc and
// free a large part of it.
using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;

struct SimplexData {
  SmallMat v;      // rows v_1..v_n (vertex 0 at the origin)
  SmallMat v_inv;  // V^{-1} (V is an integer matrix of a non-degenerate simplex)
};

// G and G^{-1}, computed once per evaluation and shared by every simplex.
struct GramData {
  SmallMat g;
  SmallMat g_inv;
  bool ok = false;  // G positive definite
};
GramData MakeGramData(const Mat& gram) {
  GramData gd;
  gd.g = gram;
  const Eigen::LLT<SmallMat> llt(gd.g);
  gd.ok = llt.info() == Eigen::Success;
  if (gd.ok) gd.g_inv = llt.solve(SmallMat::Identity(gram.rows(), gram.rows()));
  return gd;
}

// Squared circumradius and, optionally, its matrix gradient. The
// circumcentre c (in coefficients) solves V G c = d / 2, d_i = v_i' G v_i,
// so c = G^{-1} V^{-1} d / 2 and R^2 = c' G c = w' G^{-1} w / 4 with
// w = V^{-1} d; the gradient is (1/2) V' diag(u) V - c c' with
// u = (V G V')^{-1} d = V^{-T} G^{-1} w. Only V G is a matrix product per
// simplex (V^{-1} is stored, G^{-1} shared); false if G is not positive
// definite.
bool CircumradiusSquared(const SimplexData& s, const GramData& gd, double* r2, Mat* gradient) {
  if (!gd.ok) return false;
  const SmallMat vg = s.v * gd.g;
  const SmallVec d = vg.cwiseProduct(s.v).rowwise().sum();
  const SmallVec w = s.v_inv * d;
  const SmallVec y = gd.g_inv * w;  // 2 c
  *r2 = 0.25 * w.dot(y);
  if (gradient != nullptr) {
    const SmallVec u = s.v_inv.transpose() * y;
    SmallMat grad = 0.5 * s.v.transpose() * u.asDiagonal() * s.v;
    grad -= 0.25 * y * y.transpose();
    *gradient = grad;  // reuses the caller's storage when the size is unchanged
  }
  return true;
}

class BarrierFunction final : public ceres::FirstOrderFunction {
 public:
  BarrierFunction(int n, const std::vector<const SimplexData*>& simplices,
                  const std::vector<const Wall*>& walls, double mu)
      : n_(n), simplices_(simplices), walls_(walls), mu_(mu) {}

  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    const Mat g = GramOf(x, n_);
    Eigen::LLT<Mat> llt(g);
    if (llt.info() != Eigen::Success) return false;
    double value = -2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    Mat grad_m = Mat::Zero(n_, n_);
    if (gradient != nullptr) grad_m -= llt.solve(Mat::Identity(n_, n_));
    const GramData gd = MakeGramData(g);
    Mat local;
    for (const SimplexData* s : simplices_) {
      double r2 = 0;
      if (!CircumradiusSquared(*s, gd, &r2, gradient != nullptr ? &local : nullptr)) return false;
      const double slack = 1.0 - r2;
      if (!(slack > 0)) return false;
      value -= mu_ * std::log(slack);
      if (gradient != nullptr) grad_m += (mu_ / slack) * local;
    }
    for (const Wall* w : walls_) {
      const double l = (w->coefficients.array() * g.array()).sum();
      if (!(l > 0)) return false;
      value -= mu_ * std::log(l);
      if (gradient != nullptr) grad_m -= (mu_ / l) * w->coefficients;
    }
    *cost = value;
    if (gradient != nullptr) {
      std::fill(gradient, gradient + NumParameters(), 0.0);
      AddMatrixGradient(grad_m, 1.0, gradient);
    }
    return std::isfinite(value);
  }
  int NumParameters() const override { return SymSize(n_); }

 private:
  int n_;
  std::vector<const SimplexData*> simplices_;
  std::vector<const Wall*> walls_;
  double mu_;
};

// KKT system of the active set: stationarity of -log det G with multipliers
// lambda_k (circumradii) and nu_j (walls), and the active constraints as
// equalities. Solved in the least-squares sense by Ceres (Levenberg-Marquardt
// with central numeric differences): rank deficiency of the multipliers (more
// active constraints than needed) is harmless there.
struct KktResidual {
  int n;
  std::vector<const SimplexData*> simplices;
  std::vector<const Wall*> walls;
  bool operator()(double const* const* p, double* residual) const {
    const Mat g = GramOf(p[0], n);
    Eigen::LLT<Mat> llt(g);
    if (llt.info() != Eigen::Success) return false;
    Mat stationarity = -llt.solve(Mat::Identity(n, n));
    const int as = static_cast<int>(simplices.size());
    const int aw = static_cast<int>(walls.size());
    const int nn = SymSize(n);
    const GramData gd = MakeGramData(g);
    Mat local;
    for (int k = 0; k < as; ++k) {
      double r2 = 0;
      if (!CircumradiusSquared(*simplices[static_cast<std::size_t>(k)], gd, &r2, &local))
        return false;
      stationarity += p[1][k] * local;
      residual[nn + k] = r2 - 1.0;
    }
    for (int j = 0; j < aw; ++j) {
      const Mat& w = walls[static_cast<std::size_t>(j)]->coefficients;
      stationarity -= p[1][as + j] * w;
      residual[nn + as + j] = (w.array() * g.array()).sum();
    }
    int k = 0;
    for (int a = 0; a < n; ++a) {
      for (int b = a; b < n; ++b)
        residual[k++] = (a == b ? 1.0 : std::sqrt(2.0)) * stationarity(a, b);
    }
    return true;
  }
};

struct LTypeResult {
  bool ok = false;
  Mat gram;  // scaled to max circumradius 1
  double thickness = std::numeric_limits<double>::infinity();
  std::vector<int> blocking_walls;  // by decreasing multiplier
  int active_simplices = 0;
  int active_walls = 0;
  bool polished = false;
};

double LogDet(const Mat& g) {
  Eigen::LLT<Mat> llt(g);
  return 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
}

// --- Newton polish in the Gram parameters ------------------------------------
//
// The barrier's BFGS stalls below mu ~ 1e-6 (the barrier Hessian's condition
// number grows like 1 / mu), and the KKT polish's unknowns are the constraints
// plus the parameters. This polish keeps the barrier but takes Newton steps
// with the exact Hessian, whose size is the n(n+1)/2 Gram parameters alone
// (36 for n = 8) however many constraints there are: forming it costs
// O(constraints * n * n(n+1)/2) per step, solving it O(n^6). Interior-point
// Newton steps stay accurate where BFGS stalls (the ill-conditioning is
// confined to the active constraints' normals, which Newton's step treats
// exactly), so mu can go down by orders of magnitude (in 8-D to about 1e-9,
// where the slacks' rounding stops it: see kNewtonMuMin); every iterate is
// strictly feasible for every simplex and wall of the L-type.

// Gradient (in the parameters x) of <m, G> for symmetric m.
Vec ParameterGradient(const SmallMat& m) {
  const int n = static_cast<int>(m.rows());
  Vec g(SymSize(n));
  int k = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) g(k++) = a == b ? m(a, a) : 2.0 * m(a, b);
  }
  return g;
}

// n x n(n+1)/2 on the stack (n <= kMaxDim), for the per-simplex Z below.
constexpr int kMaxSym = kMaxDim * (kMaxDim + 1) / 2;
using WideMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxSym>;

class NewtonBarrier {
 public:
  NewtonBarrier(int n, const std::vector<SimplexData>& simplices, const std::vector<Wall>& walls)
      : n_(n),
        np_(SymSize(n)),
        simplices_(simplices),
        wall_rows_(static_cast<Eigen::Index>(walls.size()), SymSize(n)) {
    for (std::size_t j = 0; j < walls.size(); ++j) {
      wall_rows_.row(static_cast<Eigen::Index>(j)) =
          ParameterGradient(walls[j].coefficients).transpose();
    }
    for (int a = 0; a < n; ++a) {
      for (int b = a; b < n; ++b) index_.emplace_back(a, b);
    }
  }

  // Barrier value at x (false if x is not strictly feasible); with gradient
  // and hessian non-null, also those (the Hessian's lower triangle is exact,
  // the upper one is filled in).
  bool Evaluate(const Vec& x, double mu, double* value, Vec* gradient, Mat* hessian) const {
    const Mat g = GramOf(x.data(), n_);
    const Eigen::LLT<Mat> llt(g);
    if (llt.info() != Eigen::Success) return false;
    const Mat l_factor = llt.matrixL();  // heap: once per evaluation
    double f = -2.0 * l_factor.diagonal().array().log().sum();
    const Vec lw = wall_rows_ * x;
    for (Eigen::Index j = 0; j < lw.size(); ++j) {
      if (!(lw(j) > 0)) return false;
      f -= mu * std::log(lw(j));
    }
    const GramData gd = MakeGramData(g);
    if (!gd.ok) return false;
    const bool derivs = gradient != nullptr && hessian != nullptr;
    if (derivs) {
      // -log det G: gradient -G^{-1}, Hessian tr(G^{-1} E_p G^{-1} E_q).
      *gradient = -ParameterGradient(gd.g_inv);
      hessian->setZero(np_, np_);
      std::vector<SmallMat> b(static_cast<std::size_t>(np_));
      for (int p = 0; p < np_; ++p) {
        const auto [a, c] = index_[static_cast<std::size_t>(p)];
        SmallMat e = SmallMat::Zero(n_, n_);
        e(a, c) = 1.0;
        e(c, a) = 1.0;
        b[static_cast<std::size_t>(p)] = gd.g_inv * e;
      }
      for (int p = 0; p < np_; ++p) {
        for (int q = 0; q <= p; ++q) {
          (*hessian)(p, q) = (b[static_cast<std::size_t>(p)].array() *
                              b[static_cast<std::size_t>(q)].transpose().array())
                                 .sum();
        }
      }
      for (Eigen::Index j = 0; j < lw.size(); ++j) {
        *gradient -= (mu / lw(j)) * wall_rows_.row(j).transpose();
      }
      // mu a a' / l^2 for every wall, as one rank update.
      Mat scaled = wall_rows_;
      for (Eigen::Index j = 0; j < lw.size(); ++j) scaled.row(j) *= std::sqrt(mu) / lw(j);
      hessian->selfadjointView<Eigen::Lower>().rankUpdate(scaled.transpose());
    }
    // Simplices: R^2 = w' G^{-1} w / 4 with w = V^{-1} diag(V G V') linear in
    // G, so along a direction D (the parameters' basis matrix E_p),
    // d^2 R^2 = z' G^{-1} z / 2 with z = V^{-1} diag(V D V') - D y, y =
    // G^{-1} w: the Hessian is (1/2) Z' G^{-1} Z with Z = [z_1 .. z_np], PSD
    // (R^2 is convex). The barrier term -mu log(1 - R^2) adds
    // (mu / s) hess R^2 + (mu / s^2) grad grad' (s = 1 - R^2): n + 1 rows of
    // a factor J with J'J the Hessian, accumulated in blocks.
    constexpr int kBlock = 256;
    Mat block;
    int used = 0;
    if (derivs) block.resize(np_, static_cast<Eigen::Index>(kBlock) * (n_ + 1));
    WideMat z(n_, np_);
    WideMat t(n_, np_);
    for (const SimplexData& s : simplices_) {
      const SmallMat vg = s.v * gd.g;
      const SmallVec d = vg.cwiseProduct(s.v).rowwise().sum();
      const SmallVec w = s.v_inv * d;
      const SmallVec y = gd.g_inv * w;
      const double r2 = 0.25 * w.dot(y);
      const double slack = 1.0 - r2;
      if (!(slack > 0)) return false;
      f -= mu * std::log(slack);
      if (!derivs) continue;
      const SmallVec u = s.v_inv.transpose() * y;
      const SmallMat grad_m =
          0.5 * s.v.transpose() * u.asDiagonal() * s.v - 0.25 * y * y.transpose();
      const Vec gv = ParameterGradient(grad_m);
      *gradient += (mu / slack) * gv;
      for (int p = 0; p < np_; ++p) {
        const auto [a, c] = index_[static_cast<std::size_t>(p)];
        t.col(p) = (a == c ? 1.0 : 2.0) * s.v.col(a).cwiseProduct(s.v.col(c));
      }
      z.noalias() = s.v_inv * t;
      for (int p = 0; p < np_; ++p) {
        const auto [a, c] = index_[static_cast<std::size_t>(p)];
        z(a, p) -= y(c);
        if (a != c) z(c, p) -= y(a);
      }
      // L^{-1} Z, so that Z' G^{-1} Z = (L^{-1} Z)' (L^{-1} Z).
      WideMat lz = z;
      l_factor.triangularView<Eigen::Lower>().solveInPlace(lz);
      const double c1 = std::sqrt(0.5 * mu / slack);
      const Eigen::Index col = static_cast<Eigen::Index>(used) * (n_ + 1);
      block.middleCols(col, n_) = c1 * lz.transpose();
      block.col(col + n_) = (std::sqrt(mu) / slack) * gv;
      if (++used == kBlock) {
        hessian->selfadjointView<Eigen::Lower>().rankUpdate(block);
        used = 0;
      }
    }
    if (derivs && used > 0) {
      hessian->selfadjointView<Eigen::Lower>().rankUpdate(
          block.leftCols(static_cast<Eigen::Index>(used) * (n_ + 1)));
    }
    if (derivs) {
      for (int p = 0; p < np_; ++p) {
        for (int q = p + 1; q < np_; ++q) (*hessian)(p, q) = (*hessian)(q, p);
      }
    }
    *value = f;
    return std::isfinite(f);
  }

 private:
  int n_;
  int np_;
  const std::vector<SimplexData>& simplices_;
  Mat wall_rows_;                           // row j: the gradient of wall j's value <W_j, G> in x
  std::vector<std::pair<int, int>> index_;  // parameter p -> (a, b), a <= b
};

// Scale-invariant objective log det G - n log max_k R_k^2(G): the log det of
// G scaled to covering radius 1 (when the walls hold), -infinity if G is not
// positive definite.
double ScaledLogDet(const Mat& g, const std::vector<SimplexData>& simplices) {
  const GramData gd = MakeGramData(g);
  if (!gd.ok) return -std::numeric_limits<double>::infinity();
  double max_r2 = 0;
  for (const SimplexData& s : simplices) {
    double v = 0;
    CircumradiusSquared(s, gd, &v, nullptr);
    max_r2 = std::max(max_r2, v);
  }
  return LogDet(g) - static_cast<double>(g.rows()) * std::log(max_r2);
}

// Where the Newton polish's central path ends. On the exact central path the
// log det is within (number of constraints) x mu of the L-type's optimum. In
// floating point the active slacks (about mu / multiplier) carry R^2's
// rounding, so below mu ~ 1e-9 the steps no longer centre the point and the
// scaled log det stops moving (from E8: 0.344355 from mu 1e-9 to 1e-13, the
// Newton decrement stuck near 1e-7); the best point is kept anyway.
constexpr double kNewtonMuMin = 1e-13;
// So the path stops early once it has stalled: after a stage at mu <=
// kNewtonStallMu that ended without centring (60 steps, or no decrease in
// floating point) and whose scaled log det exceeds the previous stage's by
// less than kNewtonStallGain. A stage that centres is cheap and is never a
// reason to stop (in 5-D the path then reaches the KKT polish's optimum to
// 1e-9, tests/lattice/covering_optimization_test.cc). In 8-D a stage costs up to 60 Newton steps
// (about 5 s) per L-type; from E8 (optimize-lattice --seed 1 --perturbation 0.01
// --max-outer 0) the stages from mu 1e-11 on moved the scaled log det by
// less than 1e-7 and the certified thickness not at all (3.416996 either
// way; 44.2 s instead of 53.8 s, measured back to back). 1e-7 in the scaled log
// det is far below what rounding the Gram matrix to integers moves.
constexpr double kNewtonStallMu = 1e-9;
constexpr double kNewtonStallGain = 1e-7;

struct NewtonPolishResult {
  bool improved = false;  // *x was replaced
  double mu = 0.0;        // barrier parameter of the returned point
  int newton_steps = 0;
};

// Starting from x (strictly feasible for every simplex and wall, at barrier
// parameter about mu_start), follows the central path down to mu_min by
// damped Newton steps, and replaces x by the best iterate (by ScaledLogDet,
// each one strictly feasible) if that is better than x. Any failure (a
// singular Hessian, a line search that cannot decrease) ends the path there;
// the best point so far stands.
NewtonPolishResult NewtonPolish(int n, const std::vector<SimplexData>& simplices,
                                const std::vector<Wall>& walls, double mu_start, double mu_min,
                                Vec* x) {
  NewtonPolishResult result;
  result.mu = mu_start;
  const NewtonBarrier barrier(n, simplices, walls);
  const bool debug = std::getenv("SPHERECOVER_DEBUG_BARRIER") != nullptr;
  Vec xc = *x;
  double value = 0;
  if (!barrier.Evaluate(xc, mu_start, &value, nullptr, nullptr)) return result;
  double best = ScaledLogDet(GramOf(x->data(), n), simplices);
  Vec grad;
  Mat hess;
  bool failed = false;
  double previous_stage = best;
  for (double mu = mu_start; mu >= mu_min * 0.999 && !failed; mu *= 0.1) {
    if (!barrier.Evaluate(xc, mu, &value, nullptr, nullptr)) break;
    int steps = 0;
    bool centred = false;  // the decrement test ended the stage
    for (; steps < 60; ++steps) {
      if (!barrier.Evaluate(xc, mu, &value, &grad, &hess)) {
        failed = true;
        break;
      }
      // The Hessian is positive definite in exact arithmetic, but its
      // eigenvalues span ~1/mu (active normals) down to ~1 (the tangent
      // space), and LDLT's pivots can lose their sign in rounding. The
      // eigendecomposition (n(n+1)/2 = 36: cheap) floors the spectrum at
      // 1e-14 of its top instead, so the step is a descent direction.
      const Eigen::SelfAdjointEigenSolver<Mat> eig(hess);
      if (eig.info() != Eigen::Success) {
        failed = true;
        break;
      }
      const Vec& lambda = eig.eigenvalues();
      const double lambda_floor = 1e-14 * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
      const Vec coeffs = eig.eigenvectors().transpose() * grad;
      const Vec dx = -eig.eigenvectors() * coeffs.cwiseQuotient(lambda.cwiseMax(lambda_floor));
      const double decrement = -grad.dot(dx);  // Newton decrement squared
      if (!std::isfinite(decrement) || decrement < 0) {
        failed = true;
        break;
      }
      // Centred enough: the barrier value is within decrement / 2 of the
      // centre's (self-concordance heuristics); rounding limits it anyway.
      if (decrement < 1e-11) {
        centred = true;
        break;
      }
      double step = 1.0;
      double trial = 0;
      bool accepted = false;
      for (int back = 0; back < 60; ++back, step *= 0.5) {
        const Vec xt = xc + step * dx;
        if (barrier.Evaluate(xt, mu, &trial, nullptr, nullptr) &&
            trial <= value - 1e-4 * step * decrement) {
          xc = xt;
          accepted = true;
          break;
        }
      }
      ++result.newton_steps;
      if (debug && std::getenv("SPHERECOVER_DEBUG_NEWTON") != nullptr) {
        std::cerr << "    step " << steps << ": decrement " << decrement << ", step "
                  << (accepted ? step : 0.0) << "\n";
      }
      if (!accepted) {
        // No decrease in floating point: as centred as this mu allows.
        break;
      }
    }
    if (debug) {
      std::cerr << "  Newton polish mu " << mu << ": " << steps << " steps, scaled log det "
                << ScaledLogDet(GramOf(xc.data(), n), simplices) << "\n";
    }
    // Every accepted iterate is strictly feasible, also after a failure.
    const double v = ScaledLogDet(GramOf(xc.data(), n), simplices);
    if (v > best) {
      best = v;
      *x = xc;
      result.improved = true;
      result.mu = mu;
    }
    if (failed && debug) std::cerr << "  Newton polish: failed at mu " << mu << "\n";
    if (!centred && mu <= kNewtonStallMu * 1.001 && v - previous_stage < kNewtonStallGain) {
      if (debug) std::cerr << "  Newton polish: stalled at mu " << mu << "\n";
      break;
    }
    previous_stage = v;
  }
  return result;
}

// Maximises log det G over the closure of the L-type of `simplices`/`walls`,
// starting from the strictly feasible g0 (any scale). Active sets of at most
// max_kkt constraints get the exact KKT polish, larger ones NewtonPolish.
LTypeResult SolveLType(const Mat& g0, const std::vector<SimplexData>& simplices,
                       const std::vector<Wall>& walls, double mu_final, int max_kkt) {
  const int n = static_cast<int>(g0.rows());
  LTypeResult result;
  std::vector<double> r2(simplices.size());
  double max_r2 = 0;
  const GramData gd0 = MakeGramData(g0);
  for (std::size_t k = 0; k < simplices.size(); ++k) {
    if (!CircumradiusSquared(simplices[k], gd0, &r2[k], nullptr)) return result;
    max_r2 = std::max(max_r2, r2[k]);
  }
  const Mat start = g0 / (max_r2 * 1.01);
  std::vector<double> lw(walls.size());
  for (std::size_t j = 0; j < walls.size(); ++j) {
    lw[j] = (walls[j].coefficients.array() * start.array()).sum();
    if (!(lw[j] > 0)) return result;
  }
  std::vector<double> sorted_l = lw;
  std::sort(sorted_l.begin(), sorted_l.end());
  const double l_median = sorted_l.empty() ? 0.0 : sorted_l[sorted_l.size() / 2];
  std::vector<char> use_s(simplices.size()), use_w(walls.size());
  for (std::size_t k = 0; k < simplices.size(); ++k) use_s[k] = r2[k] > 0.6 * max_r2;
  for (std::size_t j = 0; j < walls.size(); ++j) use_w[j] = lw[j] < 0.3 * l_median + 1e-300;

  Vec x;
  for (int round = 0; round < 20; ++round) {
    std::vector<const SimplexData*> ps;
    std::vector<const Wall*> pw;
    for (std::size_t k = 0; k < simplices.size(); ++k)
      if (use_s[k]) ps.push_back(&simplices[k]);
    for (std::size_t j = 0; j < walls.size(); ++j)
      if (use_w[j]) pw.push_back(&walls[j]);
    x = VecOf(start);
    for (double mu = 1e-2; mu >= mu_final * 0.999; mu *= 0.1) {
      ceres::GradientProblem problem(new BarrierFunction(n, ps, pw, mu));
      ceres::GradientProblemSolver::Options options;
      options.line_search_direction_type = ceres::BFGS;
      options.max_num_iterations = 4000;
      options.function_tolerance = 1e-16;
      options.gradient_tolerance = 1e-16;
      options.parameter_tolerance = 1e-16;
      options.logging_type = ceres::SILENT;
      options.min_line_search_step_size = 1e-30;
      ceres::GradientProblemSolver::Summary summary;
      ceres::Solve(options, problem, x.data(), &summary);
      if (std::getenv("SPHERECOVER_DEBUG_BARRIER") != nullptr) {
        std::cerr << "  mu " << mu << ": " << summary.BriefReport() << " | " << summary.message
                  << "\n";
      }
    }
    const Mat g = GramOf(x.data(), n);
    const GramData gd = MakeGramData(g);
    bool added = false;
    for (std::size_t k = 0; k < simplices.size(); ++k) {
      double v = 0;
      CircumradiusSquared(simplices[k], gd, &v, nullptr);
      r2[k] = v;
      if (!use_s[k] && v > 1.0 - 1e-9) {
        use_s[k] = 1;
        added = true;
      }
    }
    for (std::size_t j = 0; j < walls.size(); ++j) {
      lw[j] = (walls[j].coefficients.array() * g.array()).sum();
      if (!use_w[j] && lw[j] < 1e-9) {
        use_w[j] = 1;
        added = true;
      }
    }
    if (!added) break;
    // Also widen the simplex set around the new point.
    for (std::size_t k = 0; k < simplices.size(); ++k)
      if (r2[k] > 0.9) use_s[k] = 1;
  }
  // Active set from the barrier multipliers mu / slack, then KKT polish.
  const double mu_reached = mu_final;
  std::vector<int> act_s, act_w;
  bool newton = false;  // the active set is beyond the KKT polish
  {
    const Mat gb = GramOf(x.data(), n);
    double lmax = 0;
    std::vector<double> lam(simplices.size(), 0.0), nuw(walls.size(), 0.0);
    for (std::size_t k = 0; k < simplices.size(); ++k)
      if (use_s[k]) lmax = std::max(lmax, lam[k] = mu_reached / std::max(1e-300, 1.0 - r2[k]));
    for (std::size_t j = 0; j < walls.size(); ++j)
      if (use_w[j]) nuw[j] = mu_reached / std::max(1e-300, lw[j]);
    for (std::size_t k = 0; k < simplices.size(); ++k)
      if (use_s[k] && lam[k] > 1e-4 * lmax) act_s.push_back(static_cast<int>(k));
    for (std::size_t j = 0; j < walls.size(); ++j)
      if (use_w[j] && nuw[j] > 1e-4 * lmax) act_w.push_back(static_cast<int>(j));
    for (int round = 0; round < 8; ++round) {
      KktResidual* functor = new KktResidual;
      functor->n = n;
      for (int k : act_s) functor->simplices.push_back(&simplices[static_cast<std::size_t>(k)]);
      for (int j : act_w) functor->walls.push_back(&walls[static_cast<std::size_t>(j)]);
      const int na = static_cast<int>(act_s.size() + act_w.size());
      std::vector<double> mult(static_cast<std::size_t>(std::max(na, 1)), 0.0);
      for (std::size_t i = 0; i < act_s.size(); ++i)
        mult[i] = lam[static_cast<std::size_t>(act_s[i])];
      for (std::size_t i = 0; i < act_w.size(); ++i)
        mult[act_s.size() + i] = nuw[static_cast<std::size_t>(act_w[i])];
      Vec xp = x;
      // The polish's dense QR costs (na + n(n+1)/2)^3 per Levenberg-Marquardt
      // iteration: seconds at a thousand active constraints, hours at the
      // several thousand of an 8-dimensional L-type (E8's neighbours). Beyond
      // the limit NewtonPolish (below) works in the Gram parameters alone.
      if (na == 0 || na > max_kkt) {
        newton = na > max_kkt;
        delete functor;
        break;
      }
      {
        auto* cost =
            new ceres::DynamicNumericDiffCostFunction<KktResidual, ceres::CENTRAL>(functor);
        cost->AddParameterBlock(SymSize(n));
        cost->AddParameterBlock(na);
        cost->SetNumResiduals(SymSize(n) + na);
        ceres::Problem problem;
        problem.AddResidualBlock(cost, nullptr, xp.data(), mult.data());
        ceres::Solver::Options so;
        so.linear_solver_type = ceres::DENSE_QR;
        so.max_num_iterations = 200;
        so.function_tolerance = 1e-30;
        so.gradient_tolerance = 1e-30;
        so.parameter_tolerance = 1e-16;
        so.logging_type = ceres::SILENT;
        ceres::Solver::Summary summary;
        ceres::Solve(so, &problem, &summary);
        if (std::getenv("SPHERECOVER_DEBUG_BARRIER") != nullptr) {
          std::cerr << "  KKT polish (" << act_s.size() << " simplices, " << act_w.size()
                    << " walls): " << summary.BriefReport() << "\n";
        }
        const Mat gp = GramOf(xp.data(), n);
        bool ok = Eigen::LLT<Mat>(gp).info() == Eigen::Success && summary.final_cost < 1e-18;
        // Drop constraints with negative multipliers, add violated ones.
        std::vector<int> ns, nw;
        bool changed = false;
        for (std::size_t i = 0; i < act_s.size(); ++i) {
          if (mult[i] > -1e-9)
            ns.push_back(act_s[i]);
          else
            changed = true;
        }
        for (std::size_t i = 0; i < act_w.size(); ++i) {
          if (mult[act_s.size() + i] > -1e-9)
            nw.push_back(act_w[i]);
          else
            changed = true;
        }
        double mr2 = 0;
        const GramData gdp = MakeGramData(gp);
        for (std::size_t k = 0; ok && k < simplices.size(); ++k) {
          double v = 0;
          ok = CircumradiusSquared(simplices[k], gdp, &v, nullptr);
          mr2 = std::max(mr2, v);
          if (v > 1.0 + 1e-10 && std::find(ns.begin(), ns.end(), static_cast<int>(k)) == ns.end()) {
            ns.push_back(static_cast<int>(k));
            changed = true;
          }
        }
        for (std::size_t j = 0; ok && j < walls.size(); ++j) {
          if ((walls[j].coefficients.array() * gp.array()).sum() < -1e-10 &&
              std::find(nw.begin(), nw.end(), static_cast<int>(j)) == nw.end()) {
            nw.push_back(static_cast<int>(j));
            changed = true;
          }
        }
        if (!ok) break;
        if (changed) {
          act_s = ns;
          act_w = nw;
          continue;
        }
        const Mat gbs = gb / *std::max_element(r2.begin(), r2.end());
        const Mat gps = gp / mr2;
        if (LogDet(gps) < LogDet(gbs) - 1e-12) break;
        x = xp;
        for (std::size_t k = 0; k < simplices.size(); ++k)
          CircumradiusSquared(simplices[k], gdp, &r2[k], nullptr);
        for (std::size_t j = 0; j < walls.size(); ++j)
          lw[j] = (walls[j].coefficients.array() * gp.array()).sum();
        std::vector<std::pair<double, int>> blocking;
        for (std::size_t i = 0; i < act_w.size(); ++i)
          if (mult[act_s.size() + i] > 1e-6)
            blocking.emplace_back(-mult[act_s.size() + i], act_w[i]);
        std::sort(blocking.begin(), blocking.end());
        for (const auto& e : blocking) result.blocking_walls.push_back(e.second);
        result.polished = true;
        break;
      }
    }
  }
  // Newton polish of a large active set. It needs a start strictly inside
  // every constraint, not only the barrier's subset: the circumradii are
  // homogeneous of degree 1 in G, so a slight shrink fixes an outside
  // simplex; a violated wall (possible only if the barrier's rounds ran
  // out) leaves the barrier solution standing.
  double mu_multipliers = mu_final;
  bool newton_polished = false;
  if (newton) {
    Vec xn = x;
    const double top = *std::max_element(r2.begin(), r2.end());
    if (top >= 1.0) xn /= top * (1.0 + 1e-9);
    const bool walls_ok = std::all_of(lw.begin(), lw.end(), [](double l) { return l > 0; });
    if (walls_ok) {
      const NewtonPolishResult np = NewtonPolish(n, simplices, walls, mu_final, kNewtonMuMin, &xn);
      if (std::getenv("SPHERECOVER_DEBUG_BARRIER") != nullptr) {
        std::cerr << "  Newton polish (" << act_s.size() << " simplices, " << act_w.size()
                  << " walls active): " << np.newton_steps << " steps, "
                  << (np.improved ? "improved" : "no improvement") << "\n";
      }
      if (np.improved) {
        x = xn;
        const Mat gn = GramOf(x.data(), n);
        const GramData gdn = MakeGramData(gn);
        for (std::size_t k = 0; k < simplices.size(); ++k)
          CircumradiusSquared(simplices[k], gdn, &r2[k], nullptr);
        for (std::size_t j = 0; j < walls.size(); ++j)
          lw[j] = (walls[j].coefficients.array() * gn.array()).sum();
        mu_multipliers = np.mu;
        newton_polished = true;
      }
    }
  }
  Mat g = GramOf(x.data(), n);
  max_r2 = *std::max_element(r2.begin(), r2.end());
  g /= max_r2;
  result.ok = true;
  result.gram = g;
  result.thickness = UnitBallVolume(n) / std::exp(0.5 * LogDet(g));
  // Barrier multipliers mu / slack; after the Newton polish every wall was in
  // its barrier.
  const double mu = mu_multipliers;
  if (result.polished) {
    for (double v : r2)
      if (v / max_r2 > 1.0 - 1e-9) ++result.active_simplices;
    for (double l : lw)
      if (l < 1e-9) ++result.active_walls;
    return result;
  }
  std::vector<std::pair<double, int>> nu;
  const Mat gx = GramOf(x.data(), n);
  for (std::size_t j = 0; j < walls.size(); ++j) {
    const double l = (walls[j].coefficients.array() * gx.array()).sum();
    if (l < 1e-7) ++result.active_walls;
    if ((use_w[j] || newton_polished) && l > 0) {
      const double multiplier = mu / l;
      if (multiplier > 1e-6) nu.emplace_back(-multiplier, static_cast<int>(j));
    }
  }
  std::sort(nu.begin(), nu.end());
  for (const auto& e : nu) result.blocking_walls.push_back(e.second);
  for (double v : r2)
    if (v / max_r2 > 1.0 - 1e-7) ++result.active_simplices;
  return result;
}

Mat Reduce(const Mat& g) {
  const IntMatrix u = LllReduce(g);
  const Mat ud = u.cast<double>();
  Mat r = ud.transpose() * g * ud;
  return 0.5 * (r + r.transpose());
}

struct LTypeState {
  DelaunayTriangulation triangulation;
  std::vector<SimplexData> simplices;
  std::vector<Wall> walls;
  LTypeResult solution;
};

LTypeState SolveAt(const Mat& g, double hint, double mu_final, int max_kkt) {
  LTypeState state;
  state.triangulation = Triangulate(g, hint, &state.walls);
  const int n = static_cast<int>(g.rows());
  for (const IntMatrix& s : state.triangulation.simplices) {
    SimplexData d;
    d.v.resize(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) d.v(i, j) = static_cast<double>(s(i + 1, j) - s(0, j));
    }
    d.v_inv = d.v.inverse();
    state.simplices.push_back(std::move(d));
  }
  state.solution = SolveLType(g, state.simplices, state.walls, mu_final, max_kkt);
  return state;
}

}  // namespace

DelaunayTriangulation ComputeDelaunayTriangulation(const Eigen::MatrixXd& gram,
                                                   double radius_squared_hint) {
  const int n = static_cast<int>(gram.rows());
  if (n < 1 || n > kMaxDim || gram.cols() != gram.rows()) {
    throw InvalidArgumentError(
        "ComputeDelaunayTriangulation: need a square Gram matrix of dimension 1..10");
  }
  if (!(radius_squared_hint >= 0) || !std::isfinite(radius_squared_hint)) {
    throw InvalidArgumentError(
        "ComputeDelaunayTriangulation: radius_squared_hint must be finite and >= 0");
  }
  DelaunayTriangulation t = Triangulate(gram, radius_squared_hint, nullptr);
  for (IntMatrix& s : t.simplices) {
    const IntMatrix origin = s.row(0);
    for (int i = 0; i < s.rows(); ++i) s.row(i) -= origin;
  }
  return t;
}

bool CoveringOptimizationOptions::IsValid(std::string* why) const {
  std::string reason;
  if (max_outer_iterations < 0)
    reason = "max_outer_iterations must be >= 0";
  else if (starts < 1)
    reason = "starts must be >= 1";
  else if (!(perturbation >= 0) || !std::isfinite(perturbation))
    reason = "perturbation must be finite and >= 0";
  else if (!(wall_step > 0 && wall_step < 0.1))
    reason = "wall_step must be in (0, 0.1)";
  else if (max_wall_trials < 0)
    reason = "max_wall_trials must be >= 0";
  else if (!(barrier_final > 0 && barrier_final <= 1e-3))
    reason = "barrier_final must be in (0, 1e-3]";
  else if (max_kkt_polish_constraints < 0)
    reason = "max_kkt_polish_constraints must be >= 0";
  else if (!(max_seconds > 0))
    reason = "max_seconds must be > 0";
  if (reason.empty()) return true;
  if (why != nullptr) *why = reason;
  return false;
}

const char* ToString(CoveringOptimizationSummary::Termination termination) {
  switch (termination) {
    case CoveringOptimizationSummary::Termination::kLocalOptimum:
      return "local optimum";
    case CoveringOptimizationSummary::Termination::kMaxIterations:
      return "max outer iterations";
  }
  return "?";
}

std::string CoveringOptimizationSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(10);
  os << "MinimizeCoveringDensity: n=" << gram.rows() << " thickness " << thickness << " (start "
     << start_thickness << "), " << ToString(termination) << ", best start " << best_start << " of "
     << start_results.size() << ", " << outer_iterations << " L-type moves, " << num_simplices
     << " simplex classes (" << num_active_simplices << " at radius 1), " << num_active_walls
     << " walls active, " << seconds << " s";
  return os.str();
}

// The cost model, fitted on one core of the project's machine (Release,
// commit 4fcf53b, the default options). Seconds of one start by dimension,
// with the default max_outer_iterations and max_wall_trials, from the
// measured catalog starts: 2-D 0.2-0.7 ms (Z2, A2, A2*), 3-D 0.4-0.6 ms (Z3,
// A3, A3*, D3), 4-D 1.4-3.5 ms (Z4, A4, A4*, D4, D4*), 5-D 0.02-1.6 s
// (A5* 0.02, D5 0.27, Z5 0.38, A5 0.85, D5* 1.6), 6-D 0.6-48 s (A6* 0.63,
// E6* 23, SC6 25, D6 27 with 10 crossings, Z6 48), 7-D about 140 s (A7*,
// docs/lattices.md), 8-D 44 s for E8's first L-type alone and 122 s with a
// crossing (docs/lattices.md, "SC8"); 9-D and 10-D are extrapolated by the
// growth of the simplex classes, (n+1)!/2. A start solves its first
// L-type, and for each crossing up to max_wall_trials neighbours; most
// starts make 0-2 crossings, so the table, for the default 8 trials, scales
// by (1 + max_wall_trials) / 9 when max_outer_iterations > 0. Without
// crossings a start costs about a third (E8: 44 s against 122 s with one
// crossing; from Z4 the same 1.8 ms, its optimum needing none).
double MinimizeCoveringDensitySeconds(const Lattice& start,
                                      const CoveringOptimizationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError("MinimizeCoveringDensity: " + why);
  const int n = start.dim();
  if (n < 1 || n > kMaxDim)
    throw InvalidArgumentError("MinimizeCoveringDensity: dimension must be 1..10");
  static constexpr double kStartSeconds[kMaxDim + 1] = {0.0, 1e-4,  3e-4,  6e-4, 2.5e-3, 0.2,
                                                        6.0, 100.0, 200.0, 5e3,  1e5};
  const double scale =
      options.max_outer_iterations > 0 ? (1.0 + options.max_wall_trials) / 9.0 : 1.0 / 3.0;
  return static_cast<double>(options.starts) * kStartSeconds[n] * scale;
}

CoveringOptimizationSummary MinimizeCoveringDensity(const Lattice& start,
                                                    const CoveringOptimizationOptions& options) {
  const double estimate = MinimizeCoveringDensitySeconds(start, options);  // checks the arguments
  if (estimate > options.max_seconds) {
    std::ostringstream os;
    os.precision(2);
    os << "MinimizeCoveringDensity: starts = " << options.starts << " from '" << start.name()
       << "' (dimension " << start.dim()
       << ") with max_outer_iterations = " << options.max_outer_iterations
       << ", max_wall_trials = " << options.max_wall_trials << " would take about " << estimate
       << " s (estimate; options.max_seconds = " << options.max_seconds << " s): use fewer starts";
    throw InvalidArgumentError(os.str());
  }
  const int n = start.dim();
  const auto t0 = std::chrono::steady_clock::now();
  CoveringOptimizationSummary summary;
  summary.thickness = std::numeric_limits<double>::infinity();
  const Mat base = start.gram() * (n / start.gram().trace());
  auto log = [&](const std::string& s) {
    if (options.verbose) std::cerr << s << std::endl;
  };
  for (int s = 0; s < options.starts; ++s) {
    std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(s) * 0x9E3779B97F4A7C15ULL);
    std::normal_distribution<double> normal;
    Mat e(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) e(i, j) = normal(rng);
    Mat g = base + options.perturbation * 0.5 * (e + e.transpose());
    if (Eigen::LLT<Mat>(g).info() != Eigen::Success) {
      summary.start_results.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    g = Reduce(g);
    LTypeState state = SolveAt(g, 0.0, options.barrier_final, options.max_kkt_polish_constraints);
    if (s == 0) {
      const double mu2 = state.triangulation.max_circumradius_squared;
      summary.start_thickness = Thickness(n, mu2, g.determinant());
    }
    if (!state.solution.ok) {
      summary.start_results.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    int outer = 0;
    auto termination = CoveringOptimizationSummary::Termination::kLocalOptimum;
    for (;; ++outer) {
      std::ostringstream os;
      os.precision(12);
      os << " start " << s << " move " << outer << ": thickness " << state.solution.thickness
         << ", " << state.triangulation.simplices.size() << " simplices, " << state.walls.size()
         << " walls, " << state.solution.blocking_walls.size() << " blocking";
      log(os.str());
      if (state.solution.blocking_walls.empty()) break;
      if (outer >= options.max_outer_iterations) {
        termination = CoveringOptimizationSummary::Termination::kMaxIterations;
        break;
      }
      bool moved = false;
      const Mat& gs = state.solution.gram;
      const int trials = std::min<int>(options.max_wall_trials,
                                       static_cast<int>(state.solution.blocking_walls.size()));
      for (int t = 0; t < trials && !moved; ++t) {
        const Mat& w = state
                           .walls[static_cast<std::size_t>(
                               state.solution.blocking_walls[static_cast<std::size_t>(t)])]
                           .coefficients;
        Mat gp = gs - options.wall_step * gs.norm() * w;
        if (Eigen::LLT<Mat>(gp).info() != Eigen::Success) continue;
        gp = Reduce(gp);
        LTypeState next =
            SolveAt(gp, 1.0, options.barrier_final, options.max_kkt_polish_constraints);
        if (next.solution.ok && next.solution.thickness < state.solution.thickness * (1 - 1e-11)) {
          state = std::move(next);
          moved = true;
        }
      }
      if (!moved) break;
    }
    summary.start_results.push_back(state.solution.thickness);
    if (state.solution.thickness < summary.thickness) {
      summary.thickness = state.solution.thickness;
      summary.gram = state.solution.gram;
      summary.termination = termination;
      summary.outer_iterations = outer;
      summary.best_start = s;
      summary.num_simplices = static_cast<int>(state.triangulation.simplices.size());
      summary.num_active_simplices = state.solution.active_simplices;
      summary.num_active_walls = state.solution.active_walls;
    }
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace spherecover
