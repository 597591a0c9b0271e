// Copyright 2026 The spherecover Authors.
// Lattice ball covers (paper Sec. III-B): scaling, placement, clipping.
#include "spherecover/cover/lattice_cover.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/format_internal.h"
#include "core/mpq_matrix_internal.h"
#include "cover/lattice_cover_internal.h"
#include "cover/placement_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {
namespace internal {
namespace {

// Relative margins of the clip test (see the header of lattice_cover.h).
constexpr double kDropMargin = 1e-11;  // drop only if lower bound > R (1 + this)
constexpr double kTieBand = 1e-9;      // exact check if the estimate is within this of R
constexpr int kMaxExactCellDim = 12;   // VoronoiRelevantVectors' limit
constexpr std::int64_t kMaxShortPairs = 4096;
constexpr std::size_t kMaxCachedCells = 64;  // CachedCellGeometry's entries (a few MB each at most)
// The near-point bound (see DecideWith): at most this many lattice points
// near the ball centre (FindNearPoints), and the rounding allowance of its
// test, relative to |c - p|^2 + |c - q|^2 (many times the error of the
// n-term dot products).
constexpr int kMaxNearPoints = 256;
constexpr double kNearRounding = 1e-13;
// Cutting planes per candidate (superset cells only; see CutsProveDrop);
// a candidate still undecided after this many is kept.
constexpr int kMaxCuts = 64;
// SampleClip lists the children of a level and weighs each up to this many;
// beyond, it draws one from the continuous form of the same weights.
constexpr std::int64_t kMaxListedChildren = 32;

mpq_class ToMpq(const Rational& r) {
  mpq_class q(mpz_class(static_cast<long>(r.num())), mpz_class(static_cast<long>(r.den())));
  q.canonicalize();
  return q;
}

// Relative margin of the early keep: a candidate is kept before the LDP
// solve has converged once a point of the cell is found within R (1 - this)
// of the centre (the band of the tie check, so the decision equals the
// converged solver's).
constexpr double kKeepMargin = kTieBand;

// NNLS subproblems have at most n + 1 rows and (in exact arithmetic) at most
// n + 1 passive columns; up to kSmall they live on the stack.
constexpr int kSmall = 25;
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

Early Nnls(const CellGeometry& cell, const Eigen::VectorXd& h, const EarlyExit& exit,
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
Distance SolveDistance(const CellGeometry& cell, double znorm, double maxh, const EarlyExit& exit,
                       Workspace* ws) {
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
double ComputeViolations(const CellGeometry& cell, Workspace* ws) {
  ws->az.noalias() = cell.normals * ws->z;
  ws->h = ws->az - cell.offsets;
  return ws->h.maxCoeff();
}

}  // namespace

CellGeometry MakeCellGeometry(const Lattice& lattice, int max_exact_dim) {
  CellGeometry cell;
  cell.n = lattice.dim();
  cell.basis = lattice.basis();
  cell.rho = std::sqrt(lattice.covering_radius()->squared);
  std::vector<IntVector> pairs;
  // Without the exact cell: the squared length of a shortest vector.
  double shortest = std::numeric_limits<double>::infinity();
  if (cell.n <= std::min(max_exact_dim, kMaxExactCellDim)) {
    pairs = VoronoiRelevantVectors(lattice);
    cell.exact_cell = true;
  } else {
    // Any lattice vectors give valid halfspaces containing V(0). The
    // minimum is computed, not taken from the lattice file: it also gives
    // r_in below, and a stored value too large would claim a larger inner
    // ball than the cell has (a lattice file's min_norm is only checked
    // against cheap bounds when it is read).
    shortest = FindShortestVector(lattice).norm;
    try {
      pairs = ShortVectors(lattice, shortest * (1 + 1e-9), {/*max_vectors=*/400'000, true});
    } catch (const InvalidArgumentError&) {
      pairs.clear();
    }
    if (static_cast<std::int64_t>(pairs.size()) > kMaxShortPairs) pairs.resize(kMaxShortPairs);
    cell.decoder = MakeDecoder(lattice);
  }
  double min_len = std::numeric_limits<double>::infinity();
  const int m = 2 * static_cast<int>(pairs.size());
  cell.normals.resize(m, cell.n);
  cell.offsets.resize(m);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::VectorXd a = cell.basis * pairs[i].cast<double>();
    const double len = a.norm();
    min_len = std::min(min_len, len);
    for (int sign = 0; sign < 2; ++sign) {
      const int row = 2 * static_cast<int>(i) + sign;
      const double sg = sign == 0 ? 1.0 : -1.0;
      cell.normals.row(row) = sg * a.transpose() / len;
      cell.offsets[row] = len / 2;
      cell.vectors.push_back(sign == 0 ? IntVector(pairs[i]) : IntVector(-pairs[i]));
    }
  }
  // The relevant vectors of the exact cell include the shortest ones.
  min_len = std::min(min_len, std::sqrt(shortest));
  cell.r_in = std::isfinite(min_len) ? min_len / 2 : 0.0;
  const auto& cr = *lattice.covering_radius();
  if (cell.exact_cell && lattice.exact_gram() && cr.squared_exact) {
    cell.has_exact = true;
    const RationalMatrix& g = *lattice.exact_gram();
    cell.gram.assign(cell.n, std::vector<mpq_class>(cell.n));
    for (int i = 0; i < cell.n; ++i) {
      for (int j = 0; j < cell.n; ++j) cell.gram[i][j] = ToMpq(g(i, j));
    }
    cell.rho_squared = ToMpq(*cr.squared_exact);
  }
  return cell;
}

std::shared_ptr<const CellGeometry> CachedCellGeometry(const Lattice& lattice) {
  // The key is what MakeCellGeometry reads: the name (it picks the
  // decoder), the basis, the covering radius, the minimal norm and whether
  // the exact data exist, so a user's lattice that reuses a name with other
  // data gets its own entry. Exact values enter as their doubles' bytes and
  // the exact Gram matrix's and radius's mpq strings.
  std::string key = lattice.name() + '\0' + std::to_string(lattice.dim()) + '\0';
  auto bytes = [&key](const double* d, std::size_t count) {
    key.append(reinterpret_cast<const char*>(d), count * sizeof(double));
  };
  bytes(lattice.basis().data(), static_cast<std::size_t>(lattice.basis().size()));
  const auto& cr = *lattice.covering_radius();
  bytes(&cr.squared, 1);
  if (lattice.min_norm()) bytes(&*lattice.min_norm(), 1);
  key += lattice.min_norm() ? 'm' : '-';
  if (cr.squared_exact) key += ToMpq(*cr.squared_exact).get_str();
  if (const auto& g = lattice.exact_gram()) {
    for (Eigen::Index i = 0; i < g->rows(); ++i) {
      for (Eigen::Index j = 0; j < g->cols(); ++j) key += ToMpq((*g)(i, j)).get_str() + ',';
    }
  }
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const CellGeometry>> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  // Computed outside the lock: two threads may build the same cell, and the
  // first one stored is kept (both are the same).
  auto cell = std::make_shared<const CellGeometry>(MakeCellGeometry(lattice));
  std::lock_guard<std::mutex> lock(mutex);
  // A bound on the memory: a cell holds at most 2 x 8191 rows (A12*'s
  // relevant vectors; superset cells keep kMaxShortPairs pairs), some 2 MB.
  if (cache.size() >= kMaxCachedCells) cache.clear();
  return cache.emplace(key, std::move(cell)).first->second;
}

CellDistance DistanceToCell(const CellGeometry& cell, const Eigen::VectorXd& z) {
  CellDistance out;
  const int m = static_cast<int>(cell.offsets.size());
  const double znorm = z.norm();
  out.lower_bound = std::max(0.0, znorm - cell.rho);
  out.estimate = znorm;
  if (m == 0) return out;
  Workspace ws(cell);
  ws.z = z;
  const double maxh = ComputeViolations(cell, &ws);
  if (maxh <= 0) {
    out.lower_bound = 0.0;
    out.estimate = 0.0;
    out.lambda = Eigen::VectorXd::Zero(m);
    return out;
  }
  const Distance d = SolveDistance(cell, znorm, maxh, EarlyExit{}, &ws);
  out.lower_bound = d.lower_bound;
  out.estimate = d.estimate;
  if (d.has_lambda) {
    out.lambda = ws.lambda;
  } else if (d.early == Early::kNone && ws.u.sum() > 0) {
    // 1 - h'u <= 0: the rows are infeasible (never for a lattice cell, which
    // contains 0; the n-D certificate asks about Voronoi faces, which may be
    // empty). u >= 0 still gives the valid inequality (A'u).x <= u'd, so
    // dist(z, polyhedron) >= u'h / |A'u| (infinite when A'u = 0).
    out.lambda = ws.u;
    const double gn = (cell.normals.transpose() * ws.u).norm();
    const double uh = ws.u.dot(ws.h);
    if (uh > 0) {
      out.lower_bound =
          std::max(out.lower_bound, gn > 0 ? uh / gn : std::numeric_limits<double>::infinity());
    }
  }
  return out;
}

namespace {

// Exact tie check: true iff dist(w-cell, 0)^2 >= T is PROVED in rationals.
// lambda: the LDP multipliers (has_lambda false if the solve gave none).
bool ProveOutside(const ClipProblem& problem, const IntVector& k, const Eigen::VectorXd& lambda,
                  bool has_lambda, ClipStats* stats) {
  const CellGeometry& cell = *problem.cell;
  if (!cell.has_exact || !problem.radius_exact || !has_lambda || lambda.size() == 0) return false;
  if (stats) ++stats->exact_checks;
  const int n = cell.n;
  const double lmax = lambda.maxCoeff();
  std::vector<int> active;
  for (Eigen::Index j = 0; j < lambda.size(); ++j) {
    if (lambda[j] > 1e-9 * lmax) active.push_back(static_cast<int>(j));
  }
  if (active.empty() || static_cast<int>(active.size()) > n) return false;
  std::vector<mpq_class> w(n);
  for (int i = 0; i < n; ++i) {
    w[i] = mpq_class(static_cast<long>(k[i])) - mpq_class(problem.offset[i]);
  }
  auto gdot = [&](const std::vector<mpq_class>& x, const IntVector& v) {
    mpq_class s = 0;
    for (int i = 0; i < n; ++i) {
      mpq_class gi = 0;
      for (int j = 0; j < n; ++j) gi += cell.gram[i][j] * static_cast<long>(v[j]);
      s += x[i] * gi;
    }
    return s;
  };
  auto to_q = [&](const IntVector& v) {
    std::vector<mpq_class> x(n);
    for (int i = 0; i < n; ++i) x[i] = static_cast<long>(v[i]);
    return x;
  };
  const int a = static_cast<int>(active.size());
  MpqMatrix mm(a, std::vector<mpq_class>(a));
  std::vector<mpq_class> r(a);
  for (int i = 0; i < a; ++i) {
    const IntVector& vi = cell.vectors[active[i]];
    const std::vector<mpq_class> qi = to_q(vi);
    for (int j = 0; j < a; ++j) mm[i][j] = gdot(qi, cell.vectors[active[j]]);
    r[i] = -gdot(w, vi) - mm[i][i] / 2;
  }
  MpqMatrix inv;
  try {
    inv = InverseMpq(mm);
  } catch (const InvalidArgumentError&) {
    return false;
  }
  std::vector<mpq_class> mu(a, 0);
  for (int i = 0; i < a; ++i) {
    for (int j = 0; j < a; ++j) mu[i] += inv[i][j] * r[j];
    if (mu[i] < 0) return false;
  }
  // u = -w - sum mu_j v_j must lie in the cell.
  std::vector<mpq_class> u(n);
  for (int i = 0; i < n; ++i) {
    u[i] = -w[i];
    for (int j = 0; j < a; ++j) u[i] -= mu[j] * static_cast<long>(cell.vectors[active[j]][i]);
  }
  for (std::size_t j = 0; j < cell.vectors.size(); j += 2) {
    const IntVector& v = cell.vectors[j];
    const mpq_class half = gdot(to_q(v), v) / 2;
    const mpq_class uv = gdot(u, v);
    if (uv > half || -uv > half) return false;
  }
  mpq_class dist2 = 0;
  for (int i = 0; i < a; ++i) {
    for (int j = 0; j < a; ++j) dist2 += mu[i] * mm[i][j] * mu[j];
  }
  if (dist2 >= problem.radius_squared_exact) {
    if (stats) ++stats->exact_drops;
    return true;
  }
  return false;
}

// The near-point bound. For any lattice point q other than p, V(p) lies in
// the halfspace {x : |x - p| <= |x - q|}, whose distance from c is
// (|c - p|^2 - |c - q|^2) / (2 |p - q|); so it is a lower bound on
// dist(c, V(p)), and it needs no list of the cell's facets. With q near c it
// is what drops the neighbours of a small ball above kMaxExactCellDim, where
// the cell is only a superset (with q = c, every p with |c - p| > 2R). True
// if it proves the drop, with z = c - p in ws and zn2 = |z|^2.
bool NearPointDrop(Workspace* ws, double zn2, double ru) {
  const Eigen::Index count = ws->near.cols();
  if (count == 0) return false;
  ws->near_dot.noalias() = ws->near.transpose() * ws->z;
  for (Eigen::Index j = 0; j < count; ++j) {
    const double q2 = ws->near_norm2[j];
    const double num = zn2 - q2;
    if (num <= 0) continue;
    const double pq2 = zn2 + q2 - 2 * ws->near_dot[j];  // |p - q|^2 = |z - (c - q)|^2
    if (!(pq2 > 0)) continue;
    if (num > 2 * ru * (1 + kDropMargin) * std::sqrt(pq2) + kNearRounding * (zn2 + q2)) {
      return true;
    }
  }
  return false;
}

// Cutting planes for a superset cell, with the lattice's exact decoder. The
// rows start from the superset LDP's active rows (lambda > 0) and the
// near-point bisectors. Each round solves the LDP over the rows, giving the
// point X of their polytope nearest c; if X's nearest lattice point is p,
// then X is in V(p) and p is kept; otherwise the bisector of p and that
// point q separates X from V(p) and becomes a row. Every row is a bisector
// of p and a lattice point, so it contains V(p), and the LDP's lower bound
// (the aggregated inequality, as in SolveDistance) is a lower bound on
// dist(c, V(p)): the drop is proved when it exceeds R (1 + kDropMargin).
// z = c - p is in ws; lambda in ws if has_lambda.
// first: where the first X comes from: the converged superset solve (its
// multipliers in ws->lambda and A' lambda in ws->g; its active rows start the
// row set), the early keep's point (z - ws->g, a point of the superset within
// R of c), or c itself.
enum class FirstPoint { kSolved, kEarlyKeep, kCentre };
bool CutsProveDrop(const ClipProblem& problem, Workspace* ws, FirstPoint first, ClipStats* stats) {
  const bool has_lambda = first == FirstPoint::kSolved;
  const CellGeometry& cell = *problem.cell;
  const int n = cell.n;
  const double ru = problem.radius;
  const Eigen::VectorXd z = ws->z;
  const double zn = z.norm();
  std::vector<Eigen::VectorXd> normals;
  std::vector<double> offsets;
  auto add = [&](const Eigen::VectorXd& v) {  // the bisector of p and p + v
    const double len = v.norm();
    normals.push_back(v / len);
    offsets.push_back(len / 2);
  };
  // The starting rows, built only once a cut is needed (most candidates
  // are decided by their first point).
  auto start_rows = [&]() {
    if (has_lambda && ws->lambda.size() > 0) {
      const double lmax = ws->lambda.maxCoeff();
      for (Eigen::Index j = 0; j < ws->lambda.size(); ++j) {
        if (ws->lambda[j] > 1e-9 * lmax) {
          normals.push_back(cell.normals.row(j).transpose());
          offsets.push_back(cell.offsets[j]);
        }
      }
    }
    for (Eigen::Index j = 0; j < ws->near.cols(); ++j) {
      const Eigen::VectorXd v = z - ws->near.col(j);  // q - p
      if (v.squaredNorm() > cell.r_in * cell.r_in) add(v);
    }
  };
  const Eigen::VectorXd& c = ws->centre;
  Eigen::VectorXd x(n), q(n);
  CellGeometry cuts;
  cuts.n = n;
  cuts.rho = cell.rho;
  // X - p: the first X is the superset solve's nearest point (c itself when
  // there is none), so that no solve is repeated.
  Eigen::VectorXd rel = first == FirstPoint::kCentre ? z : Eigen::VectorXd(z - ws->g);
  for (int round = 0; round <= kMaxCuts; ++round) {
    x = c - z + rel;  // X in the frame
    cell.decoder->ClosestUnchecked(x.data(), q.data());
    const Eigen::VectorXd v = q - (c - z);  // q - p
    // X is (up to rounding) no closer to q than to p: it is in V(p). It is
    // a witness when within R of c (it is the LDP's nearest point, so it is
    // unless the solve was inaccurate; then p is kept as undecided).
    if (!((x - q).squaredNorm() < rel.squaredNorm() * (1 - 1e-12)) ||
        v.squaredNorm() < cell.r_in * cell.r_in) {
      if ((rel - z).norm() <= ru * (1 + kTieBand)) return false;
      break;
    }
    if (round == kMaxCuts) break;
    if (round == 0) start_rows();
    add(v);
    if (stats) ++stats->cuts;
    const auto m = static_cast<Eigen::Index>(normals.size());
    cuts.normals.resize(m, n);
    cuts.offsets.resize(m);
    for (Eigen::Index j = 0; j < m; ++j) {
      cuts.normals.row(j) = normals[static_cast<std::size_t>(j)].transpose();
      cuts.offsets[j] = offsets[static_cast<std::size_t>(j)];
    }
    Workspace w(cuts);
    w.z = z;
    const double maxh = ComputeViolations(cuts, &w);
    if (maxh <= 0) {
      rel = z;
      continue;
    }
    EarlyExit exit;
    exit.drop_above = ru * (1 + kDropMargin);
    const Distance d = SolveDistance(cuts, zn, maxh, exit, &w);
    if (d.early == Early::kDrop || d.lower_bound > ru * (1 + kDropMargin)) {
      if (stats) ++stats->cut_drops;
      return true;
    }
    if (!d.has_lambda) break;
    rel = z - w.g;
  }
  if (stats) ++stats->undecided;
  return false;
}

// What the method lines say of a superset cell's clip.
std::string SupersetNote(const CellGeometry& cell, const ClipStats& stats) {
  if (cell.exact_cell) return "";
  std::ostringstream os;
  os << "; superset cell tightened by " << stats.cuts << " cutting planes: ";
  if (stats.undecided == 0) {
    os << "every kept cell has a witness point in the ball";
  } else {
    os << stats.undecided << " kept cells undecided (" << kMaxCuts
       << " cuts, or a witness farther than R by rounding; kept: the count may exceed the "
          "exact one by that many)";
  }
  return os.str();
}

// Decide on a workspace (see Decide). The cheap tests come first, each
// giving the decision the full test would give: keep when |z| - r_in < R
// (B(0, r_in) is in the cell), drop when a lower bound on dist(z, cell)
// exceeds R (1 + kDropMargin) (|z| - rho, the near-point bound, the most
// violated halfspace, then the multipliers of every NNLS iterate), keep when
// a point of the cell lies within R (1 - kKeepMargin) of z (the NNLS iterates
// pulled into the cell; only when the slack is not wanted: it needs the
// solver's estimate); the converged LDP solve and the tie check decide the
// rest.
ClipDecision DecideWith(const ClipProblem& problem, const IntVector& k, ClipStats* stats,
                        Workspace* ws) {
  const CellGeometry& cell = *problem.cell;
  const double ru = problem.radius;
  const int n = cell.n;
  // z = c - p = -B (k - t).
  for (int i = 0; i < n; ++i) ws->q[i] = static_cast<double>(k[i]) - problem.offset[i];
  ws->z.noalias() = -(cell.basis * ws->q);
  const double zn = ws->z.norm();
  if (zn - cell.r_in < ru) {
    if (stats) stats->slack += ru - std::max(0.0, zn - cell.r_in);
    return ClipDecision::kKeep;
  }
  if (zn - cell.rho > ru * (1 + kDropMargin)) return ClipDecision::kDrop;
  if (NearPointDrop(ws, zn * zn, ru)) {
    if (stats) ++stats->near_drops;
    return ClipDecision::kDrop;
  }
  Distance d;
  if (cell.offsets.size() == 0) {
    d.lower_bound = std::max(0.0, zn - cell.rho);
    d.estimate = zn;
  } else {
    const double maxh = ComputeViolations(cell, ws);
    if (maxh <= 0) {  // z is in the cell: distance 0
      if (cell.decoder && CutsProveDrop(problem, ws, FirstPoint::kCentre, stats)) {
        return ClipDecision::kDrop;
      }
      if (stats) stats->slack += ru;
      return ClipDecision::kKeep;
    }
    if (maxh > ru * (1 + kDropMargin)) return ClipDecision::kDrop;
    EarlyExit exit;
    exit.drop_above = ru * (1 + kDropMargin);
    if (!problem.want_slack) exit.keep_below = ru * (1 - kKeepMargin);
    if (stats) ++stats->solves;
    d = SolveDistance(cell, zn, maxh, exit, ws);
    if (d.early == Early::kDrop) return ClipDecision::kDrop;
    if (d.early == Early::kKeep) {
      // A superset cell's keep goes on to the cutting planes, from the
      // early keep's point.
      if (cell.decoder && CutsProveDrop(problem, ws, FirstPoint::kEarlyKeep, stats)) {
        return ClipDecision::kDrop;
      }
      return ClipDecision::kKeep;
    }
  }
  if (d.lower_bound > ru * (1 + kDropMargin)) return ClipDecision::kDrop;
  if (d.estimate >= ru * (1 - kTieBand) &&
      ProveOutside(problem, k, ws->lambda, d.has_lambda, stats)) {
    return ClipDecision::kDrop;
  }
  if (cell.decoder &&
      CutsProveDrop(problem, ws, d.has_lambda ? FirstPoint::kSolved : FirstPoint::kCentre, stats)) {
    return ClipDecision::kDrop;
  }
  if (stats) stats->slack += std::max(0.0, ru - d.estimate);
  return ClipDecision::kKeep;
}

// Depth-first enumeration over i = n-1 .. 0 on the upper-triangular basis of
// the lattice points B k with |B (k - t)|^2 <= bound2; leaf(k) is called for
// each and returns false to stop (over budget).
template <typename Leaf>
struct Enumerator {
  const Eigen::MatrixXd& b;
  const Eigen::VectorXd& t;
  int n;
  double bound2;
  Leaf& leaf;
  IntVector k;
  Eigen::VectorXd q;  // k - t
  bool stopped = false;

  void Recurse(int i, double used) {
    double partial = 0.0;
    for (int j = i + 1; j < n; ++j) partial += b(i, j) * q[j];
    const double rem = bound2 - used;
    if (rem < 0) return;
    const double half = std::sqrt(rem) / b(i, i);
    const double center = t[i] - partial / b(i, i);
    const auto lo = static_cast<std::int64_t>(std::ceil(center - half));
    const auto hi = static_cast<std::int64_t>(std::floor(center + half));
    for (std::int64_t ki = lo; ki <= hi && !stopped; ++ki) {
      k[i] = ki;
      q[i] = static_cast<double>(ki) - t[i];
      const double comp = b(i, i) * q[i] + partial;
      const double used2 = used + comp * comp;
      if (used2 > bound2) continue;
      if (i == 0) {
        stopped = !leaf(k);
      } else {
        Recurse(i - 1, used2);
      }
    }
  }
};

template <typename Leaf>
void Enumerate(const CellGeometry& cell, const Eigen::VectorXd& t, double bound, Leaf leaf) {
  Enumerator<Leaf> e{
      cell.basis, t, cell.n, bound * bound, leaf, IntVector(cell.n), Eigen::VectorXd(cell.n)};
  e.Recurse(cell.n - 1, 0.0);
}

// Lattice points near the ball centre c, kept as c - q, nearest first; any
// lattice points give valid bounds, so what is kept only decides how tight
// they are. First the nearest: the search radius grows from r_in (within
// which at most one lattice point lies) to rho (within which one always
// does). Then those within r_in of the nearest's distance d0 (the bisectors
// that matter next; at a lattice point, that point alone). Each enumeration
// stops after 4 kMaxNearPoints points, because thick lattices have millions
// within rho of a deep hole (Z^24: 2^24 at distance rho), and at most
// kMaxNearPoints are kept. Also sets ws->centre.
void FindNearPoints(const ClipProblem& problem, Workspace* ws) {
  const CellGeometry& cell = *problem.cell;
  const std::size_t cap = 4 * static_cast<std::size_t>(kMaxNearPoints);
  std::vector<Eigen::VectorXd> near;
  auto collect = [&](double radius) {
    near.clear();
    Enumerate(cell, problem.offset, radius * (1 + kCandidateWidening), [&](const IntVector& k) {
      near.push_back(-(cell.basis * (k.cast<double>() - problem.offset)));
      return near.size() < cap;
    });
    std::sort(near.begin(), near.end(), [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return a.squaredNorm() < b.squaredNorm();
    });
  };
  for (double r = std::max(cell.r_in, 1e-3 * cell.rho);; r = std::min(1.25 * r, cell.rho)) {
    collect(r);
    if (!near.empty() || r >= cell.rho) break;
  }
  if (!near.empty()) {
    const Eigen::VectorXd nearest = near.front();
    collect(std::min(cell.rho, nearest.norm() + cell.r_in));
    // The cap may have cut the nearest off; it leads again (and is not doubled).
    near.erase(std::remove_if(near.begin(), near.end(),
                              [&](const Eigen::VectorXd& v) {
                                return (v - nearest).squaredNorm() < 1e-18 * cell.rho * cell.rho;
                              }),
               near.end());
    near.insert(near.begin(), nearest);
  }
  if (static_cast<int>(near.size()) > kMaxNearPoints) near.resize(kMaxNearPoints);
  ws->centre = cell.basis * problem.offset;
  const auto count = static_cast<Eigen::Index>(near.size());
  ws->near.resize(cell.n, count);
  ws->near_norm2.resize(count);
  ws->near_dot.resize(count);
  for (Eigen::Index j = 0; j < count; ++j) {
    ws->near.col(j) = near[static_cast<std::size_t>(j)];
    ws->near_norm2[j] = near[static_cast<std::size_t>(j)].squaredNorm();
  }
}

}  // namespace

ClipDecision Decide(const ClipProblem& problem, const IntVector& k, ClipStats* stats) {
  Workspace ws(*problem.cell);
  FindNearPoints(problem, &ws);
  return DecideWith(problem, k, stats, &ws);
}

ClipStats Clip(const ClipProblem& problem, std::int64_t max_candidates,
               const std::function<void(const IntVector&)>& keep) {
  const CellGeometry& cell = *problem.cell;
  Workspace ws(cell);
  FindNearPoints(problem, &ws);
  ClipStats stats;
  Enumerate(cell, problem.offset, (problem.radius + cell.rho) * (1 + kCandidateWidening),
            [&](const IntVector& k) {
              if (++stats.candidates > max_candidates) {
                stats.over_budget = true;
                return false;
              }
              if (DecideWith(problem, k, &stats, &ws) == ClipDecision::kKeep) keep(k);
              return true;
            });
  return stats;
}

SampledClip SampleClip(const ClipProblem& problem, std::int64_t paths, std::uint64_t seed) {
  const CellGeometry& cell = *problem.cell;
  const int n = cell.n;
  const Eigen::MatrixXd& b = cell.basis;
  const Eigen::VectorXd& t = problem.offset;
  Workspace ws(cell);
  FindNearPoints(problem, &ws);
  const double bound = (problem.radius + cell.rho) * (1 + kCandidateWidening);
  const double bound2 = bound * bound;
  const double inside2 = problem.radius * problem.radius;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  IntVector k(n);
  Eigen::VectorXd q(n);
  std::vector<double> weight;
  double sum_kept = 0, sum_kept2 = 0, sum_cand = 0, sum_cand2 = 0;
  for (std::int64_t path = 0; path < paths; ++path) {
    double used = 0.0;
    double inv_prob = 1.0;
    bool dead = false;
    // Takes child ki of level i, drawn with probability 1 / inverse; false
    // (the path is dead) if it lies outside the candidates' ball.
    auto step = [&](int i, std::int64_t ki, double partial, double inverse) {
      const double comp = b(i, i) * (static_cast<double>(ki) - t[i]) + partial;
      const double used2 = used + comp * comp;
      if (used2 > bound2) return false;
      inv_prob *= inverse;
      k[i] = ki;
      q[i] = static_cast<double>(ki) - t[i];
      used = used2;
      return true;
    };
    for (int i = n - 1; i >= 0 && !dead; --i) {
      double partial = 0.0;
      for (int j = i + 1; j < n; ++j) partial += b(i, j) * q[j];
      const double rem = bound2 - used;
      const double half = std::sqrt(std::max(0.0, rem)) / b(i, i);
      const double center = t[i] - partial / b(i, i);
      // Converting a double beyond 2^63 to int64 is undefined: refused, and
      // CountLatticeCover falls back to the volume formula.
      if (!(std::abs(center) + half < 4e18)) {
        throw std::overflow_error("SampleClip: enumeration coordinates beyond 4e18");
      }
      const auto lo = static_cast<std::int64_t>(std::ceil(center - half));
      const auto hi = static_cast<std::int64_t>(std::floor(center + half));
      if (hi < lo) {
        dead = true;
        break;
      }
      if (i > 0 && hi - lo + 1 > kMaxListedChildren) {
        // Many children (a large R / eps): the same heuristic, continuous.
        // x = center + half (2u - 1) with u ~ Beta(i/2 + 1, i/2 + 1) has
        // density proportional to (1 - ((x - center) / half)^2)^(i/2); the
        // child is round(x), drawn with the probability of its unit interval
        // (the incomplete beta function), and a draw outside lo..hi ends the
        // path with weight 0. Every child keeps a positive probability, so
        // the estimate stays unbiased, at O(1) cost per level.
        const double a = 0.5 * i + 1.0;
        const double gx = std::gamma_distribution<double>(a)(rng);
        const double gy = std::gamma_distribution<double>(a)(rng);
        const double u = gx / (gx + gy);
        const auto ki = static_cast<std::int64_t>(std::floor(center + half * (2 * u - 1) + 0.5));
        if (ki < lo || ki > hi) {
          dead = true;
          break;
        }
        auto to_u = [&](double x) {
          return std::clamp(0.5 * ((x - center) / half + 1.0), 0.0, 1.0);
        };
        const double u0 = to_u(static_cast<double>(ki) - 0.5);
        const double u1 = to_u(static_cast<double>(ki) + 0.5);
        // The upper tail from its complement, so that no probability is lost
        // to cancellation.
        const double p = u0 >= 0.5 ? boost::math::ibetac(a, a, u0) - boost::math::ibetac(a, a, u1)
                                   : boost::math::ibeta(a, a, u1) - boost::math::ibeta(a, a, u0);
        if (!(p > 0) || !step(i, ki, partial, 1.0 / p)) {
          dead = true;
          break;
        }
        continue;
      }
      if (i == 0 && hi - lo + 1 > kMaxListedChildren) {
        // Leaves weigh the same: a uniform draw, also at O(1) cost.
        const std::int64_t count = hi - lo + 1;
        const std::int64_t ki =
            lo + std::min<std::int64_t>(count - 1, static_cast<std::int64_t>(unif(rng) * count));
        if (!step(i, ki, partial, static_cast<double>(count))) {
          dead = true;
          break;
        }
        continue;
      }
      weight.clear();
      double total = 0.0;
      for (std::int64_t ki = lo; ki <= hi; ++ki) {
        const double comp = b(i, i) * (static_cast<double>(ki) - t[i]) + partial;
        const double used2 = used + comp * comp;
        // The Gaussian heuristic: the subtree's leaves fill an i-ball of
        // squared radius bound2 - used2 (the same lattice for every child).
        const double w = used2 > bound2 ? 0.0
                         : i == 0       ? 1.0
                                        : std::pow((bound2 - used2) / bound2, 0.5 * i);
        weight.push_back(w);
        total += w;
      }
      if (!(total > 0)) {
        dead = true;
        break;
      }
      double pick = unif(rng) * total;
      std::size_t c = 0;
      for (; c + 1 < weight.size(); ++c) {
        if (weight[c] > 0 && pick < weight[c]) break;
        pick -= weight[c];
      }
      while (weight[c] == 0) --c;  // rounding ran past the last positive weight
      step(i, lo + static_cast<std::int64_t>(c), partial, total / weight[c]);  // weight > 0: inside
    }
    if (dead) continue;
    sum_cand += inv_prob;
    sum_cand2 += inv_prob * inv_prob;
    const bool keep =
        used <= inside2 || DecideWith(problem, k, nullptr, &ws) == ClipDecision::kKeep;
    if (keep) {
      sum_kept += inv_prob;
      sum_kept2 += inv_prob * inv_prob;
    }
  }
  SampledClip out;
  out.paths = paths;
  const double m = static_cast<double>(paths);
  out.kept = sum_kept / m;
  out.kept_se = std::sqrt(std::max(0.0, sum_kept2 / m - out.kept * out.kept) / m);
  out.candidates = sum_cand / m;
  out.candidates_se = std::sqrt(std::max(0.0, sum_cand2 / m - out.candidates * out.candidates) / m);
  return out;
}

}  // namespace internal

namespace {

using internal::CellGeometry;
using internal::ClipProblem;
using internal::ClipStats;

using spherecover::internal::RoundTrip;

// Before any work: the cost model's estimate against options.max_seconds
// (lattice_cover.h), so that a request of hours is refused at once.
void RefuseIfTooLong(const Ball& ball, double eps, const Lattice& lattice,
                     const LatticeCoverOptions& options, bool builds_cover) {
  if (std::isinf(options.max_seconds)) return;
  const double seconds = LatticeCoverSeconds(ball, eps, lattice, options, builds_cover);
  if (!(seconds > options.max_seconds)) return;
  std::ostringstream os;
  os.precision(2);
  os << "lattice cover: " << (builds_cover ? "MakeLatticeCover" : "CountLatticeCover")
     << " of a ball of radius " << RoundTrip(ball.radius) << " at eps = " << RoundTrip(eps)
     << " in dimension " << ball.dim() << " with lattice '" << lattice.name() << "', placement "
     << ToString(options.placement) << ", optimization_starts = " << options.optimization_starts
     << " and max_points = " << options.max_points << " would take about " << seconds
     << " s (estimate; options.max_seconds = " << options.max_seconds
     << " s): use a larger eps, fewer optimization_starts or the centred placement";
  throw InvalidArgumentError(os.str());
}

void ValidateInputs(const Ball& ball, double eps, const Lattice& lattice,
                    const LatticeCoverOptions& options) {
  if (!std::isfinite(eps) || !(eps > 0)) {
    throw InvalidArgumentError("lattice cover: eps = " + RoundTrip(eps) +
                               " must be finite and > 0");
  }
  ball.Validate();
  if (ball.dim() != lattice.dim()) {
    std::ostringstream os;
    os << "lattice cover: ball dimension " << ball.dim() << " != lattice '" << lattice.name()
       << "' dimension " << lattice.dim();
    throw InvalidArgumentError(os.str());
  }
  const auto& cr = lattice.covering_radius();
  if (!cr ||
      !(cr->certificate == RadiusCertificate::kComputed ||
        cr->certificate == RadiusCertificate::kLiterature ||
        cr->certificate == RadiusCertificate::kUpperBound) ||
      !(cr->squared > 0)) {
    throw InvalidArgumentError("lattice cover: lattice '" + lattice.name() +
                               "' has no certified covering radius (certificate " +
                               (cr ? ToString(cr->certificate) : "none") + ")");
  }
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError("lattice cover: " + why);
  if (options.anchor.size() != 0 && options.anchor.size() != ball.dim()) {
    std::ostringstream os;
    os << "lattice cover: options.anchor has " << options.anchor.size()
       << " entries, but the ball has dimension " << ball.dim();
    throw InvalidArgumentError(os.str());
  }
}

// The reduced problem in y = L'(x - c) coordinates, at the lattice's scale.
struct Setup {
  // Shared with the cache (CachedCellGeometry): the Voronoi-relevant vectors
  // of a 12-D lattice take up to a second to find, and the budget search and
  // the table's ranking count the same lattices dozens of times.
  std::shared_ptr<const CellGeometry> cell;
  double scale = 0.0;  // eps / rho: y = scale * B (k - t)
  double eps = 0.0;    // the placement's covering radius (PlacementEps)
  ClipProblem problem;
  Eigen::MatrixXd back;  // x = c + back * y (identity or L'^{-1})
};

Setup MakeSetup(const Ball& ball, double eps_in, const Lattice& lattice) {
  Setup s;
  const int n = lattice.dim();
  Eigen::MatrixXd lt;
  internal::NormFrame(ball, &lt, &s.back);
  const double eps = internal::PlacementEps(ball, eps_in, lt, "lattice cover");
  s.eps = eps;
  s.cell = internal::CachedCellGeometry(lattice);
  s.scale = eps / s.cell->rho;
  s.problem.cell = s.cell.get();
  s.problem.radius = ball.radius / eps * s.cell->rho;
  if (s.cell->has_exact) {
    const mpq_class ratio = mpq_class(ball.radius) / mpq_class(eps);
    s.problem.radius_squared_exact = ratio * ratio * s.cell->rho_squared;
    s.problem.radius_exact = true;
  }
  s.problem.offset = Eigen::VectorXd::Zero(n);
  return s;
}

double CandidateEstimate(const Setup& s, const Lattice& lattice, double t) {
  return UnitBallVolume(lattice.dim()) * std::pow(s.problem.radius + t, lattice.dim()) /
         std::sqrt(lattice.det());
}

double CountEstimate(const Setup& s, const Lattice& lattice) {
  return CandidateEstimate(s, lattice, (s.cell->r_in + s.cell->rho) / 2);
}

// Rounds a count to int64, saturating (an estimate may exceed 2^63).
std::int64_t SaturatingRound(double x) {
  if (!(x < 9.2e18)) return std::numeric_limits<std::int64_t>::max();
  return std::max<std::int64_t>(1, std::llround(x));
}

// Evaluates a placement: count (or -1 if over budget) and slack.
struct Eval {
  std::int64_t count = -1;
  double slack = 0.0;
  ClipStats stats;
};
Eval Evaluate(ClipProblem problem, const Eigen::VectorXd& t, std::int64_t budget) {
  for (Eigen::Index i = 0; i < t.size(); ++i) problem.offset[i] = t[i] - std::floor(t[i]);
  Eval e;
  std::int64_t count = 0;
  e.stats = internal::Clip(problem, budget, [&](const IntVector&) { ++count; });
  if (!e.stats.over_budget) e.count = count;
  e.slack = e.stats.slack;
  return e;
}
bool Better(const Eval& a, const Eval& b) {
  if (a.count < 0) return false;
  if (b.count < 0) return true;
  if (a.count != b.count) return a.count < b.count;
  return a.slack < b.slack - 1e-12;
}

// Offset search (see lattice_cover.h): centred, deep hole and random starts,
// each refined by a pattern search with halving steps.
Eigen::VectorXd OptimizeOffset(const Setup& s, const Lattice& lattice,
                               const LatticeCoverOptions& options, std::int64_t* evaluations) {
  const int n = lattice.dim();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  std::vector<Eigen::VectorXd> starts;
  starts.push_back(Eigen::VectorXd::Zero(n));
  const auto& cr = *lattice.covering_radius();
  if (cr.deep_hole.size() == n) starts.push_back(lattice.Coefficients(cr.deep_hole));
  for (int i = 0; i < options.optimization_starts; ++i) {
    Eigen::VectorXd t(n);
    for (int j = 0; j < n; ++j) t[j] = unif(rng);
    starts.push_back(t);
  }
  const bool capped = options.max_clips > 0;
  auto spent = [&]() { return capped && *evaluations >= options.max_clips; };
  Eigen::VectorXd best_t = Eigen::VectorXd::Zero(n);
  *evaluations = 0;
  Eval best;
  // Uncapped, every start is searched in turn. Capped, the starts are
  // evaluated first and searched best first, so that the clips go where they
  // help most (lattice_cover.h).
  std::vector<Eval> first(starts.size());
  std::vector<std::size_t> order(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) order[i] = i;
  if (capped) {
    std::size_t evaluated = 0;
    for (; evaluated < starts.size() && !spent(); ++evaluated) {
      first[evaluated] = Evaluate(s.problem, starts[evaluated], options.max_points);
      ++*evaluations;
      if (Better(first[evaluated], best)) {
        best = first[evaluated];
        best_t = starts[evaluated];
      }
    }
    order.resize(evaluated);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return Better(first[a], first[b]); });
  } else {
    best = Evaluate(s.problem, best_t, options.max_points);
    *evaluations = 1;
  }
  for (const std::size_t i : order) {
    if (spent()) break;
    Eigen::VectorXd t = starts[i];
    Eval cur;
    if (capped) {
      cur = first[i];
    } else {
      cur = Evaluate(s.problem, t, options.max_points);
      ++*evaluations;
    }
    for (double step = 0.25; step >= 1.0 / 256 && !spent(); step /= 2) {
      bool improved = true;
      for (int sweep = 0; improved && sweep < 8 && !spent(); ++sweep) {
        improved = false;
        for (int dir = 0; dir < 2 * n && !spent(); ++dir) {
          Eigen::VectorXd trial = t;
          trial[dir / 2] += (dir % 2 == 0 ? step : -step);
          const Eval e = Evaluate(s.problem, trial, options.max_points);
          ++*evaluations;
          if (Better(e, cur)) {
            cur = e;
            t = trial;
            improved = true;
          }
        }
      }
    }
    if (Better(cur, best)) {
      best = cur;
      best_t = t;
    }
  }
  for (int i = 0; i < n; ++i) best_t[i] -= std::floor(best_t[i]);
  return best_t;
}

}  // namespace

bool LatticeCoverOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (max_points < 1) {
    os << "max_points = " << max_points << " must be >= 1";
  } else if (optimization_starts < 0) {
    os << "optimization_starts = " << optimization_starts << " must be >= 0";
  } else if (estimate_paths < 0) {
    os << "estimate_paths = " << estimate_paths << " must be >= 0";
  } else if (max_clips < 0) {
    os << "max_clips = " << max_clips << " must be >= 0";
  } else if (!(max_seconds > 0)) {
    os << "max_seconds = " << RoundTrip(max_seconds) << " must be > 0";
  } else if (placement != Placement::kCentered && placement != Placement::kOptimized &&
             placement != Placement::kAnchored) {
    os << "placement = " << static_cast<int>(placement) << " is not a Placement";
  } else if (placement != Placement::kAnchored && anchor.size() != 0) {
    os << "anchor is set (" << anchor.size() << " entries) but placement = " << ToString(placement)
       << " does not use it (only anchored does)";
  } else if (!anchor.allFinite()) {
    Eigen::Index i = 0;
    while (std::isfinite(anchor[i])) ++i;
    os << "anchor[" << i << "] = " << RoundTrip(anchor[i]) << " is not finite";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

const char* ToString(LatticeCoverOptions::Placement placement) {
  switch (placement) {
    case LatticeCoverOptions::Placement::kCentered:
      return "centered";
    case LatticeCoverOptions::Placement::kOptimized:
      return "optimized";
    case LatticeCoverOptions::Placement::kAnchored:
      return "anchored";
  }
  return "?";
}

namespace {

struct Placed {
  Setup setup;
  std::int64_t evaluations = 0;
};

// The offset t in [0,1)^n that puts a lattice point at the anchor a: in the
// reduced coordinates y_a = back^-1 (a - c), and y = scale B (k - t) = y_a
// for an integer k exactly when t = -B^-1 y_a / scale mod 1.
Eigen::VectorXd AnchorOffset(const Setup& s, const Ball& ball, const Eigen::VectorXd& anchor) {
  const Eigen::VectorXd a = anchor.size() == 0 ? Eigen::VectorXd::Zero(ball.dim()) : anchor;
  const Eigen::VectorXd ya = s.back.partialPivLu().solve(a - ball.center);
  Eigen::VectorXd t = -s.cell->basis.partialPivLu().solve(ya) / s.scale;
  // Beyond 2^32 cells, the fractional part keeps fewer than 20 bits: the
  // centres would drift from the anchor's lattice by 1e-6 of a cell or more.
  constexpr double kMaxCells = 4294967296.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!(std::abs(t[i]) <= kMaxCells)) {
      std::ostringstream os;
      os << "lattice cover: options.anchor is too far from the ball's centre at eps = "
         << RoundTrip(s.scale * s.cell->rho) << ": its lattice coordinate " << i << " is "
         << RoundTrip(-t[i])
         << " cells away (at most 2^32, beyond which the offset loses its precision)";
      throw InvalidArgumentError(os.str());
    }
    t[i] -= std::floor(t[i]);
    if (t[i] >= 1.0) t[i] = 0.0;  // floor of a value just below an integer
  }
  return t;
}

void Place(Placed* placed, const Ball& ball, const Lattice& lattice,
           const LatticeCoverOptions& options) {
  if (options.placement == LatticeCoverOptions::Placement::kOptimized) {
    placed->setup.problem.offset =
        OptimizeOffset(placed->setup, lattice, options, &placed->evaluations);
  } else if (options.placement == LatticeCoverOptions::Placement::kAnchored) {
    placed->setup.problem.offset = AnchorOffset(placed->setup, ball, options.anchor);
  }
}

// How the placement was chosen, for the method line.
std::string PlacementNote(const Placed& placed, const LatticeCoverOptions& options) {
  std::ostringstream m;
  if (options.placement == LatticeCoverOptions::Placement::kOptimized) {
    m << " (offset search, " << placed.evaluations << " clips";
    if (options.max_clips > 0) m << " of at most " << options.max_clips;
    m << ", seed " << options.seed << ")";
  } else if (options.placement == LatticeCoverOptions::Placement::kAnchored) {
    m << " (a lattice point at the anchor ";
    if (options.anchor.size() == 0) {
      m << "0";
    } else {
      m << "(";
      for (Eigen::Index i = 0; i < options.anchor.size(); ++i) {
        m << (i ? ", " : "") << RoundTrip(options.anchor[i]);
      }
      m << ")";
    }
    m << ")";
  }
  return m.str();
}

std::string ClipRule(const CellGeometry& cell) {
  return cell.exact_cell
             ? "clip: Voronoi cell meets the open ball (exact cell from relevant vectors, "
               "separating-hyperplane drops, rational tie check)"
             : "clip: conservative (cell superset from shortest vectors and the "
               "circumradius, near-point bisectors, cutting planes from the exact decoder; "
               "never drops a cell meeting the ball, keeps one only with a witness point "
               "or after 64 cuts)";
}

}  // namespace

BallCover MakeLatticeCover(const Ball& ball, double eps, const Lattice& lattice,
                           const LatticeCoverOptions& options) {
  ValidateInputs(ball, eps, lattice, options);
  RefuseIfTooLong(ball, eps, lattice, options, /*builds_cover=*/true);
  Placed placed{MakeSetup(ball, eps, lattice), 0};
  Setup& s = placed.setup;
  s.problem.cell = s.cell.get();
  const double candidates = CandidateEstimate(s, lattice, s.cell->rho);
  auto over = [&]() {
    std::ostringstream os;
    os << "lattice cover: about " << CountEstimate(s, lattice) << " centres (estimated; "
       << candidates << " candidates) exceed options.max_points = " << options.max_points
       << "; use CountLatticeCover or a larger eps = " << RoundTrip(eps);
    return InvalidArgumentError(os.str());
  };
  if (candidates > 4.0 * static_cast<double>(options.max_points)) throw over();
  Place(&placed, ball, lattice, options);
  s.problem.cell = s.cell.get();
  std::vector<IntVector> kept;
  s.problem.want_slack = false;  // the placement is fixed: no tie-break needed
  const ClipStats stats =
      internal::Clip(s.problem, options.max_points, [&](const IntVector& k) { kept.push_back(k); });
  if (stats.over_budget) throw over();
  const int n = lattice.dim();
  BallCover cover;
  cover.ball = ball;
  cover.eps = eps;
  cover.lattice = lattice.name();
  cover.method = "lattice:" + lattice.name() + ":" + ToString(options.placement);
  cover.frame.scale = s.scale;
  cover.frame.offset = s.problem.offset;
  cover.frame.back = s.back;
  cover.centers.resize(n, static_cast<Eigen::Index>(kept.size()));
  std::vector<Eigen::VectorXd> ys;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Eigen::VectorXd y =
        s.scale * (s.cell->basis * (kept[i].cast<double>() - s.problem.offset));
    ys.push_back(y);
    cover.centers.col(static_cast<Eigen::Index>(i)) = ball.center + s.back * y;
  }
  // Witness: a deep hole of the scaled lattice inside the ball (y-space).
  Certificate& cert = cover.certificate;
  cert.kind = CertificateKind::kLattice;
  cert.covered = true;
  cert.max_gap = eps;
  cert.witness = ball.center;
  const Eigen::VectorXd& hole = lattice.covering_radius()->deep_hole;
  bool found = false;
  if (hole.size() == n) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& y : ys) {
      for (int sign = -1; sign <= 1; sign += 2) {
        const Eigen::VectorXd h = y + sign * s.scale * hole;
        const double r = h.norm();
        if (r <= ball.radius && r < best) {
          best = r;
          cert.witness = ball.center + s.back * h;
          found = true;
        }
      }
    }
  }
  std::ostringstream m;
  m << "lattice " << lattice.name() << " (covering radius "
    << ToString(lattice.covering_radius()->certificate) << ") scaled to covering radius ";
  if (s.eps == eps) {
    m << "eps = " << RoundTrip(eps);
  } else {
    m << RoundTrip(s.eps) << " (eps = " << RoundTrip(eps)
      << " less the rounding of the stored centres)";
  }
  m << ", " << ToString(options.placement) << " placement";
  m << PlacementNote(placed, options);
  m << (ball.euclidean() ? "" : ", ellipsoid via y = L'(x - c), P = L L'") << "; "
    << ClipRule(*s.cell) << "; " << stats.candidates << " candidates, " << kept.size() << " kept"
    << internal::SupersetNote(*s.cell, stats) << "; witness "
    << (found ? "a deep hole in the ball" : "the centre");
  cert.method = m.str();
  cert.seed = options.seed;
  return cover;
}

LatticeCoverCount CountLatticeCover(const Ball& ball, double eps, const Lattice& lattice,
                                    const LatticeCoverOptions& options) {
  ValidateInputs(ball, eps, lattice, options);
  RefuseIfTooLong(ball, eps, lattice, options, /*builds_cover=*/false);
  Placed placed{MakeSetup(ball, eps, lattice), 0};
  Setup& s = placed.setup;
  s.problem.cell = s.cell.get();
  LatticeCoverCount result;
  // Beyond the budget (lattice_cover.h): a sampled estimate of the clip at
  // the placement's offset (the centred one for kOptimized, whose search
  // needs exact clips), or the volume formula.
  const double candidates = CandidateEstimate(s, lattice, s.cell->rho);
  auto estimate = [&]() {
    result.exact = false;
    std::ostringstream os;
    os.precision(3);
    bool sampled = false;
    if (options.estimate_paths > 0) {
      ClipProblem problem = s.problem;
      if (options.placement == LatticeCoverOptions::Placement::kAnchored) {
        problem.offset = AnchorOffset(s, ball, options.anchor);
      } else {
        problem.offset.setZero();
      }
      problem.want_slack = false;
      try {
        const internal::SampledClip sc =
            internal::SampleClip(problem, options.estimate_paths, options.seed);
        result.value = sc.kept;
        result.count = SaturatingRound(sc.kept);
        result.standard_error = sc.kept_se;
        os << "estimate: " << sc.paths
           << " random descents of the enumeration tree (Knuth 1975), standard error " << sc.kept_se
           << " (" << (sc.kept > 0 ? 100.0 * sc.kept_se / sc.kept : 0.0) << " %), about "
           << sc.candidates << " candidates, seed " << options.seed << ", "
           << (options.placement == LatticeCoverOptions::Placement::kOptimized
                   ? "centred placement (the offset search needs exact clips)"
                   : std::string(ToString(options.placement)) + " placement");
        sampled = true;
      } catch (const std::overflow_error&) {
        // The descents walk integer coordinates, which here exceed what an
        // int64 holds (a 1-D ball of R/eps = 1e19); the volume formula
        // needs none.
        os << "estimate: the enumeration's coordinates exceed 4e18, too wide to sample; ";
      }
    }
    if (!sampled) {
      result.value = CountEstimate(s, lattice);
      result.count = SaturatingRound(result.value);
      result.standard_error = 0.0;
      os << (options.estimate_paths > 0 ? "" : "estimate: ")
         << "vol(B(R + t)) / vol(cell) with t = (r_in + eps) / 2";
    }
    os << " (candidates beyond max_points = " << options.max_points << ")";
    if (result.saturated()) os << "; the estimate exceeds 2^63 - 1, which count holds";
    result.method = os.str();
    return result;
  };
  if (candidates > 4.0 * static_cast<double>(options.max_points)) return estimate();
  Place(&placed, ball, lattice, options);
  s.problem.cell = s.cell.get();
  std::int64_t count = 0;
  s.problem.want_slack = false;  // the placement is fixed: no tie-break needed
  const ClipStats stats =
      internal::Clip(s.problem, options.max_points, [&](const IntVector&) { ++count; });
  if (stats.over_budget) return estimate();
  result.count = count;
  result.value = static_cast<double>(count);
  result.exact = true;
  std::ostringstream os;
  os << "enumeration: " << stats.candidates << " candidates, " << ToString(options.placement)
     << " placement" << internal::SupersetNote(*s.cell, stats);
  result.method = os.str();
  return result;
}

MeanLatticeCoverCount EstimateMeanLatticeCoverCount(const Ball& ball, double eps,
                                                    const Lattice& lattice, std::int64_t samples,
                                                    std::uint64_t seed) {
  ValidateInputs(ball, eps, lattice, LatticeCoverOptions{});
  if (samples < 1) {
    throw InvalidArgumentError(
        "EstimateMeanLatticeCoverCount: samples = " + std::to_string(samples) + " must be >= 1");
  }
  Setup s = MakeSetup(ball, eps, lattice);
  s.problem.cell = s.cell.get();
  s.problem.want_slack = false;
  const int n = lattice.dim();
  const double r = s.problem.radius;
  // The clip's own candidate radius, so that no kept point lies outside the
  // sampled shell.
  const double outer = (r + s.cell->rho) * (1 + internal::kCandidateWidening);
  // (outer / r)^n - 1, the shell's volume relative to the ball's.
  const double shell = std::expm1(n * std::log1p((outer - r) / r));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const auto upper = s.cell->basis.triangularView<Eigen::Upper>();
  std::int64_t kept = 0;
  Eigen::VectorXd y(n);
  IntVector k(n);
  for (std::int64_t i = 0; i < samples; ++i) {
    double norm = 0.0;
    do {
      for (int j = 0; j < n; ++j) y[j] = gauss(rng);
      norm = y.norm();
    } while (!(norm > 0));
    // |y| with density proportional to |y|^(n-1) on (r, outer].
    const double radius = r * std::pow(1.0 + unif(rng) * shell, 1.0 / n);
    y *= radius / norm;
    // The lattice point B (k - t) = y: k = ceil(u), t = k - u in [0, 1).
    const Eigen::VectorXd u = upper.solve(y);
    for (int j = 0; j < n; ++j) {
      k[j] = static_cast<std::int64_t>(std::ceil(u[j]));
      s.problem.offset[j] = static_cast<double>(k[j]) - u[j];
    }
    if (internal::Decide(s.problem, k, nullptr) == internal::ClipDecision::kKeep) ++kept;
  }
  const double p = static_cast<double>(kept) / static_cast<double>(samples);
  const double scale = UnitBallVolume(n) * std::pow(r, n) / std::sqrt(lattice.det());
  MeanLatticeCoverCount result;
  result.samples = samples;
  result.kept = kept;
  result.mean = scale * (1.0 + shell * p);
  result.standard_error = scale * shell * std::sqrt(p * (1.0 - p) / static_cast<double>(samples));
  std::ostringstream os;
  os.precision(6);
  os << "estimate: mean over uniform offsets, E N = (V_n / vol(cell)) (R^n + ((R + rho)^n - R^n) "
        "p), p from "
     << samples << " points in the shell (" << kept << " kept by the clip), standard error "
     << result.standard_error << ", seed " << seed << "; some offset has N <= E N";
  result.method = os.str();
  return result;
}

std::vector<const Lattice*> CertifiedLattices(const Catalog& catalog, int dim) {
  std::vector<const Lattice*> out;
  for (const Lattice& lattice : catalog.lattices()) {
    if (lattice.dim() != dim || !lattice.covering_radius()) continue;
    const RadiusCertificate c = lattice.covering_radius()->certificate;
    if (c == RadiusCertificate::kComputed || c == RadiusCertificate::kLiterature ||
        c == RadiusCertificate::kUpperBound) {
      out.push_back(&lattice);
    }
  }
  return out;
}

bool PreferOnTie(const Lattice& a, const Lattice& b, const Lattice& best) {
  if ((&a == &best) != (&b == &best)) return &a == &best;
  const double inf = std::numeric_limits<double>::infinity();
  const double ta = a.thickness().value_or(inf);
  const double tb = b.thickness().value_or(inf);
  if (ta != tb) return ta < tb;
  return a.name() < b.name();
}

std::vector<LatticeCandidate> RankLatticesByCount(const Ball& ball, double eps,
                                                  const Catalog& catalog,
                                                  const LatticeCoverOptions& options) {
  ball.Validate();
  std::vector<LatticeCandidate> ranked;
  for (const Lattice* lattice : CertifiedLattices(catalog, ball.dim())) {
    ranked.push_back({lattice, CountLatticeCover(ball, eps, *lattice, options)});
  }
  if (ranked.empty()) {
    throw InvalidArgumentError("RankLatticesByCount: the catalog has no lattice of dimension " +
                               std::to_string(ball.dim()) + " with a certified covering radius");
  }
  const Lattice* thinnest = &catalog.BestCovering(ball.dim());
  std::stable_sort(ranked.begin(), ranked.end(),
                   [thinnest](const LatticeCandidate& a, const LatticeCandidate& b) {
                     if (a.count.count != b.count.count) return a.count.count < b.count.count;
                     if (a.count.exact != b.count.exact) return a.count.exact;
                     // A tie goes to best_covering(n) (A2 and A2* tie in 2-D).
                     return PreferOnTie(*a.lattice, *b.lattice, *thinnest);
                   });
  return ranked;
}

}  // namespace spherecover
