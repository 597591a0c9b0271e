// Copyright 2026 The spherecover Authors.
// The least-distance solver of the clip test (private): the distance from a
// point z to a polyhedron {x : A x <= d} that contains 0 (a lattice's
// Voronoi cell or a superset of it), as Lawson and Hanson's least-distance
// programming through NNLS (Solving Least Squares Problems, 1974, ch. 23),
// with early exits once a bound decides the clip. Header-only: the clip
// calls it once per candidate, and its callers inline it.
#ifndef SPHERECOVER_COVER_LEAST_DISTANCE_INTERNAL_H_
#define SPHERECOVER_COVER_LEAST_DISTANCE_INTERNAL_H_

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cover/cell_geometry_internal.h"

namespace spherecover::internal {

// NNLS subproblems have at most n + 1 rows and (in exact arithmetic) at most
// n + 1 passive columns; up to kSmall they live on the stack.
inline constexpr int kSmall = 25;
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kSmall, kSmall>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kSmall, 1>;

// Scratch space of the clip test, sized once per Clip call (one per thread:
// nothing in it is shared), so that deciding a candidate allocates nothing.
struct Workspace {
  explicit Workspace(const CellGeometry& cell) {
    const int n = cell.n;
    const auto m = cell.offsets.size();
    q.resize(n);
    z.resize(n);
    az.resize(m);
    h.resize(m);
    u.resize(m);
    w.resize(m);
    lambda.resize(m);
    r.resize(n + 1);
    g.resize(n);
    u.setZero();
    passive.assign(static_cast<std::size_t>(m), 0);
    p.reserve(static_cast<std::size_t>(m));
    normals_max_abs = m > 0 ? cell.normals.cwiseAbs().maxCoeff() : 0.0;
  }
  Eigen::VectorXd q;       // k - t
  Eigen::VectorXd z;       // the centre relative to the lattice point
  Eigen::VectorXd az;      // A z
  Eigen::VectorXd h;       // A z - d
  Eigen::VectorXd u;       // NNLS solution
  Eigen::VectorXd w;       // NNLS dual vector
  Eigen::VectorXd lambda;  // LDP multipliers
  Eigen::VectorXd r;       // NNLS residual f - E u
  Eigen::VectorXd g;       // A' lambda
  // Lattice points q near the ball centre, as columns c - q (n x |Q|), their
  // squared norms, and z . (c - q) for the candidate being decided.
  Eigen::MatrixXd near;
  Eigen::VectorXd near_norm2;
  Eigen::VectorXd near_dot;
  Eigen::VectorXd centre;  // c = B t, the ball centre in the frame
  std::vector<char> passive;
  std::vector<int> p;
  double normals_max_abs = 0.0;
};

// Least-squares solution s of E_P s = f for the passive columns P of
// E = [-A'; h'], f = e_{n+1}.
template <typename Matrix, typename Vector>
void SolvePassive(const CellGeometry& cell, const Eigen::VectorXd& h, const std::vector<int>& p,
                  Vector* s) {
  const int n = cell.n;
  Matrix ep(n + 1, static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    ep.col(c).head(n) = -cell.normals.row(p[i]).transpose();
    ep(n, c) = h[p[i]];
  }
  Vector f = Vector::Zero(n + 1);
  f[n] = 1.0;
  *s = ep.colPivHouseholderQr().solve(f);
}

// Early decisions of the LDP solve: stop as soon as a bound proves the
// outcome. Any multipliers u >= 0 give the valid inequality (A'u).x <= u'd on
// the cell, so dist(z, cell) >= u'h / |A'u| (drop when > drop_above); any
// point of the cell gives an upper bound (keep when < keep_below).
struct EarlyExit {
  double drop_above = std::numeric_limits<double>::infinity();
  double keep_below = -std::numeric_limits<double>::infinity();
};
enum class Early { kNone, kDrop, kKeep };

// Lawson-Hanson NNLS: min |E u - f| over u >= 0 (Lawson & Hanson 1974,
// ch. 23, Algorithm NNLS) for the LDP matrix E = [-A'; h'] (n + 1 rows, m
// columns) and f = e_{n+1}; the result is left in ws->u. E is never formed:
// its columns are read from the cell's normals and h. At the top of every
// outer iteration, u >= 0 is checked against the early exits: the lower
// bound above, and the point x = z - A'u / (1 - h'u) (the LDP's primal
// iterate) pulled towards 0 into the cell (which is convex and contains 0).
// Its violations come with the dual vector w = E'(f - E u) for free:
// (A x - d)_j = w_j / (1 - h'u). Iteration 0 (u = 0, x = z) is the ray
// bound (1 - s)|z|.
template <typename Matrix, typename Vector>
Early NnlsImpl(const CellGeometry& cell, const Eigen::VectorXd& h, const EarlyExit& exit,
               Workspace* ws) {
  const int n = cell.n;
  const int m = static_cast<int>(h.size());
  Eigen::VectorXd& u = ws->u;
  std::vector<char>& passive = ws->passive;
  std::vector<int>& p = ws->p;
  // u and the flags vanish off the passive list p (left by the last call).
  for (const int j : p) {
    u[j] = 0.0;
    passive[j] = 0;
  }
  p.clear();
  const double tol = 1e-13 * (1.0 + std::max(ws->normals_max_abs, h.cwiseAbs().maxCoeff()));
  const bool early = exit.drop_above < std::numeric_limits<double>::infinity() ||
                     exit.keep_below > -std::numeric_limits<double>::infinity();
  Vector s;
  for (int outer = 0; outer < 3 * m + 10; ++outer) {
    // r = f - E u over the passive columns (u vanishes elsewhere), w = E' r.
    Eigen::VectorXd& r = ws->r;
    r.setZero();
    r[n] = 1.0;
    double hu = 0.0;
    for (const int j : p) {
      r.head(n) += u[j] * cell.normals.row(j).transpose();
      r[n] -= u[j] * h[j];
      hu += u[j] * h[j];
    }
    if (p.empty()) {
      ws->w.setZero();
    } else {
      ws->w.noalias() = cell.normals * r.head(n);
    }
    const double denom = r[n];
    const bool check = early && denom > 0;
    const double inv = check ? 1.0 / denom : 0.0;
    double pull = 1.0;  // x pulled to pull * x is in the cell
    int best = -1;
    double best_w = tol;
    for (int j = 0; j < m; ++j) {
      const double wj = h[j] * r[n] - ws->w[j];
      if (!passive[j] && wj > best_w) {
        best_w = wj;
        best = j;
      }
      if (check) {
        const double ax = ws->az[j] - ws->w[j] * inv;  // (A x)_j
        if (ax * pull > cell.offsets[j]) pull = cell.offsets[j] / ax;
      }
    }
    if (check) {
      const double rn = r.head(n).norm();
      if (rn > 0 && hu > 0 && hu / rn > exit.drop_above) return Early::kDrop;
      // |z - pull x| = |(1 - pull) z + pull g|, g = r_head / denom.
      ws->g = (1.0 - pull) * ws->z + (pull * inv) * r.head(n);
      if (ws->g.norm() < exit.keep_below) return Early::kKeep;
    }
    if (best < 0) break;
    passive[best] = 1;
    p.insert(std::lower_bound(p.begin(), p.end(), best), best);  // p stays ascending
    for (int inner = 0; inner < 3 * m + 10; ++inner) {
      if (static_cast<int>(p.size()) <= kSmall && n + 1 <= kSmall) {
        SolvePassive<Matrix>(cell, h, p, &s);
      } else {
        Eigen::VectorXd sd;
        SolvePassive<Eigen::MatrixXd>(cell, h, p, &sd);
        s = sd;
      }
      bool all_positive = true;
      for (Eigen::Index i = 0; i < s.size(); ++i) {
        if (s[i] <= 0) all_positive = false;
      }
      if (all_positive) {
        for (std::size_t i = 0; i < p.size(); ++i) u[p[i]] = s[static_cast<Eigen::Index>(i)];
        break;
      }
      double alpha = 1.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double si = s[static_cast<Eigen::Index>(i)];
        if (si <= 0) alpha = std::min(alpha, u[p[i]] / (u[p[i]] - si));
      }
      for (std::size_t i = 0; i < p.size(); ++i) {
        u[p[i]] += alpha * (s[static_cast<Eigen::Index>(i)] - u[p[i]]);
        if (u[p[i]] <= 1e-15) {
          u[p[i]] = 0.0;
          passive[p[i]] = 0;
        }
      }
      p.erase(std::remove_if(p.begin(), p.end(), [&](int j) { return !passive[j]; }), p.end());
    }
  }
  return Early::kNone;
}

inline Early Nnls(const CellGeometry& cell, const Eigen::VectorXd& h, const EarlyExit& exit,
                  Workspace* ws) {
  if (cell.n + 1 <= kSmall) return NnlsImpl<SmallMatrix, SmallVector>(cell, h, exit, ws);
  return NnlsImpl<Eigen::MatrixXd, Eigen::VectorXd>(cell, h, exit, ws);
}

// The distance evaluation of DistanceToCell on ws (z, A z and h = A z - d in
// ws, |z| given, max h = maxh > 0); the multipliers are left in ws->lambda
// when has_lambda. With early exits, early says whether one was taken (and
// then the rest is not computed).
struct Distance {
  double lower_bound = 0.0;
  double estimate = 0.0;
  bool has_lambda = false;
  Early early = Early::kNone;
};
inline Distance SolveDistance(const CellGeometry& cell, double znorm, double maxh,
                              const EarlyExit& exit, Workspace* ws) {
  Distance out;
  out.lower_bound = std::max({0.0, znorm - cell.rho, maxh});
  out.estimate = znorm;
  // Least-distance problem min |y| s.t. -A y >= h (x = z + y in V(0)), via
  // NNLS on E = [-A'; h'], f = e_{n+1} (Lawson & Hanson, ch. 23).
  const Eigen::VectorXd& h = ws->h;
  out.early = Nnls(cell, h, exit, ws);
  if (out.early != Early::kNone) return out;
  const Eigen::VectorXd& u = ws->u;
  const double denom = 1.0 - h.dot(u);
  if (!(denom > 0)) return out;
  ws->lambda = u / denom;
  out.has_lambda = true;
  ws->g.noalias() = cell.normals.transpose() * ws->lambda;  // y = -g
  const double gn = ws->g.norm();
  out.estimate = gn;
  const double lh = ws->lambda.dot(h);
  // The aggregated inequality (A' lambda).x <= lambda' d holds on V(0); the
  // distance of z beyond it is lambda'h / |A' lambda|.
  if (gn > 0 && lh > 0) out.lower_bound = std::max(out.lower_bound, lh / gn);
  return out;
}

// h = A z - d into ws (and A z); returns max h.
inline double ComputeViolations(const CellGeometry& cell, Workspace* ws) {
  ws->az.noalias() = cell.normals * ws->z;
  ws->h = ws->az - cell.offsets;
  return ws->h.maxCoeff();
}

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_LEAST_DISTANCE_INTERNAL_H_
