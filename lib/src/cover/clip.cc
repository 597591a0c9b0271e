// Copyright 2026 The spherecover Authors.
// The clip test of a lattice cover: which lattice points' Voronoi cells meet
// the ball (the rule is stated once, in spherecover/cover/lattice_cover.h;
// ClipRule() prints it into the covers' method lines).
#include <gmpxx.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/mpq_matrix_internal.h"
#include "cover/clip_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"

namespace spherecover::internal {
namespace {

// Relative margins of the clip test (see the header of lattice_cover.h).
constexpr double kDropMargin = 1e-11;  // drop only if lower bound > R (1 + this)
constexpr double kTieBand = 1e-9;      // exact check if the estimate is within this of R
// The near-point bound (see DecideWith): at most this many lattice points
// near the ball centre (FindNearPoints), and the rounding allowance of its
// test, relative to |c - p|^2 + |c - q|^2 (many times the error of the
// n-term dot products).
constexpr int kMaxNearPoints = 256;
constexpr double kNearRounding = 1e-13;
// Cutting planes per candidate (superset cells only; see CutsProveDrop);
// a candidate still undecided after this many is kept.
constexpr int kMaxCuts = 64;

// Relative margin of the early keep: a candidate is kept before the LDP
// solve has converged once a point of the cell is found within R (1 - this)
// of the centre (the band of the tie check, so the decision equals the
// converged solver's).
constexpr double kKeepMargin = kTieBand;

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

}  // namespace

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

namespace {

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

}  // namespace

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

std::string ClipRule(const CellGeometry& cell) {
  return cell.exact_cell
             ? "clip: Voronoi cell meets the open ball (exact cell from relevant vectors, "
               "separating-hyperplane drops, rational tie check)"
             : "clip: conservative (cell superset from shortest vectors and the "
               "circumradius, near-point bisectors, cutting planes from the exact decoder; "
               "never drops a cell meeting the ball, keeps one only with a witness point "
               "or after " +
                   std::to_string(kMaxCuts) + " cuts)";
}

}  // namespace spherecover::internal
