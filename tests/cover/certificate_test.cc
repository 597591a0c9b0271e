// Copyright 2026 The spherecover Authors.
// The cover checkers against independent oracles (CONTRIBUTING.md,
// "Tests"): dense sampling with brute-force nearest centres, the
// all-subsets candidate method, lattice covers built here from first
// principles, deliberately broken covers that the verifier must reject, and
// the largest gap in 256-bit arithmetic (ExtendedGap) at any offset and scale.
#include "spherecover/cover/certificate.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "cover/certify_internal.h"
#include "property_seed.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/constructions.h"

namespace spherecover {
namespace certificate_test {

constexpr double kPi = 3.14159265358979323846;

Eigen::MatrixXd ToMatrix(const std::vector<Eigen::VectorXd>& cols, int dim) {
  Eigen::MatrixXd m(dim, static_cast<int>(cols.size()));
  for (std::size_t i = 0; i < cols.size(); ++i) m.col(static_cast<int>(i)) = cols[i];
  return m;
}

// Hexagonal (A2) points with covering radius eps (spacing sqrt(3) eps)
// around c, keeping those within R + eps of c.
BallCover HexCover(const Eigen::Vector2d& c, double R, double eps) {
  const double a = std::sqrt(3.0) * eps;
  const Eigen::Vector2d b1(a, 0), b2(a / 2, a * std::sqrt(3.0) / 2);
  const int m = static_cast<int>(std::ceil((R + eps) / (a * std::sqrt(3.0) / 2))) + 2;
  std::vector<Eigen::VectorXd> pts;
  for (int i = -2 * m; i <= 2 * m; ++i) {
    for (int j = -m; j <= m; ++j) {
      const Eigen::Vector2d p = c + i * b1 + j * b2;
      if ((p - c).norm() <= R + eps) pts.push_back(p);
    }
  }
  BallCover cover;
  cover.ball.center = c;
  cover.ball.radius = R;
  cover.eps = eps;
  cover.centers = ToMatrix(pts, 2);
  cover.method = "test:hexagonal";
  return cover;
}

// A_n* (n >= 2) scaled to covering radius eps, through c, clipped at R +
// eps. rho^2 = min_norm (n + 2) / 12 for A_n* at any scale (Conway & Sloane,
// SPLAG ch. 4, Sec. 6.6); the minimal norm is found here by brute force.
BallCover AnStarCover(int n, const Eigen::VectorXd& c, double R, double eps) {
  const Eigen::MatrixXd B0 = MakeAnStar(n).basis();
  double min_norm = std::numeric_limits<double>::infinity();
  {
    Eigen::VectorXi z = Eigen::VectorXi::Constant(n, -2);
    while (true) {
      if (z.cwiseAbs().sum() > 0)
        min_norm = std::min(min_norm, (B0 * z.cast<double>()).squaredNorm());
      int k = 0;
      while (k < n && z[k] == 2) z[k++] = -2;
      if (k == n) break;
      ++z[k];
    }
  }
  const double rho = std::sqrt(min_norm * (n + 2) / 12.0);
  const Eigen::MatrixXd B = B0 * (eps / rho);
  const Eigen::MatrixXd Binv = B.inverse();
  Eigen::VectorXi lim(n);
  for (int k = 0; k < n; ++k) {
    lim[k] = static_cast<int>(std::ceil((R + eps) * Binv.row(k).norm())) + 1;
  }
  std::vector<Eigen::VectorXd> pts;
  Eigen::VectorXi z = -lim;
  while (true) {
    const Eigen::VectorXd p = c + B * z.cast<double>();
    if ((p - c).norm() <= R + eps) pts.push_back(p);
    int k = 0;
    while (k < n && z[k] == lim[k]) {
      z[k] = -lim[k];
      ++k;
    }
    if (k == n) break;
    ++z[k];
  }
  BallCover cover;
  cover.ball.center = c;
  cover.ball.radius = R;
  cover.eps = eps;
  cover.centers = ToMatrix(pts, n);
  cover.method = "test:A" + std::to_string(n) + "*";
  return cover;
}

BallCover RandomCover(int dim, int N, double R, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BallCover cover;
  cover.ball.center = Eigen::VectorXd::Zero(dim);
  for (int k = 0; k < dim; ++k) cover.ball.center[k] = 0.1 * (k + 1);
  cover.ball.radius = R;
  cover.eps = 0.3 * R;
  cover.centers.resize(dim, N);
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < dim; ++k) cover.centers(k, i) = cover.ball.center[k] + 1.2 * R * u(rng);
  }
  return cover;
}

// The largest gap of a cover of a ball (or an ellipsoid, mapped onto the
// Euclidean ball below) in any dimension d, in 256-bit floating point
// (GMP), from every subset of centres rather than the
// Delaunay ones (docs/theory.md, section 7, names the same candidate set).
// For a subset S = {i_0, ..., i_m} of affinely independent centres the
// points equidistant from S form the affine subspace o + V^perp, V spanned
// by y_j - y_{i_0} and o its point nearest the ball's centre. The candidates
// are, for m < d, the two critical points on the sphere of the distance to
// y_{i_0} over the (d - m - 1)-sphere (o + V^perp) cut by the sphere
// (o -/+ rho P y_{i_0} / |P y_{i_0}|, P the projection onto V^perp; any
// point where P y_{i_0} = 0 and the distance is constant), and for m = d
// the circumcentre o when it lies in the ball. Coordinates are taken
// relative to the ball's centre without rounding (at the tests' offsets,
// |c| / R <= 1e15, 256 bits hold the difference of two doubles exactly).
// V is orthonormalised by Gram-Schmidt, extended one centre at a time over
// a depth-first walk of the subsets, so o and P y_{i_0} are updated by one
// term per level: nothing is shared with the checkers' double arithmetic.
double ExtendedGap(const BallCover& cover) {
  constexpr int kBits = 256;
  using F = mpf_class;
  using V = std::vector<F>;
  const int d = cover.ball.dim(), n = cover.count();
  auto vec = [&]() { return V(d, F(0, kBits)); };
  std::vector<V> y(n, vec());
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < d; ++k) {
      y[i][k] = F(cover.centers(k, i), kBits) - F(cover.ball.center[k], kBits);
    }
  }
  if (!cover.ball.euclidean()) {
    // An ellipsoid maps onto the Euclidean ball by y = L'(x - c), P = L L',
    // here with the Cholesky factor of the stored P computed in 256 bits
    // (the checkers' is in doubles: that is what this oracle tests).
    std::vector<V> L(d, vec());
    for (int j = 0; j < d; ++j) {
      F diag(cover.ball.P(j, j), kBits);
      for (int k = 0; k < j; ++k) diag -= L[j][k] * L[j][k];
      L[j][j] = sqrt(diag);
      for (int i = j + 1; i < d; ++i) {
        F v(cover.ball.P(i, j), kBits);
        for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
        L[i][j] = v / L[j][j];
      }
    }
    for (int i = 0; i < n; ++i) {
      V t = vec();
      for (int r = 0; r < d; ++r) {
        for (int k = r; k < d; ++k) t[r] += L[k][r] * y[i][k];  // (L' y)_r
      }
      y[i] = t;
    }
  }
  const F R(cover.ball.radius, kBits);
  auto dot = [&](const V& a, const V& b) {
    F s(0, kBits);
    for (int k = 0; k < d; ++k) s += a[k] * b[k];
    return s;
  };
  // a + s b, in place.
  auto axpy = [&](V* a, const F& s, const V& b) {
    for (int k = 0; k < d; ++k) (*a)[k] += s * b[k];
  };
  const F zero(0, kBits);
  // A vector whose squared norm is below this fraction of what it was
  // before orthogonalisation is taken as dependent: 2^-256 relative rounding
  // leaves far larger residues only for genuinely independent centres.
  const F dependent(1e-60, kBits);
  // |x - y_i|^2 = |x|^2 - 2 x.y_i + |y_i|^2 loses about log2(R / gap)
  // of the 256 bits, and saves a temporary vector per centre.
  std::vector<F> yy(n, zero);
  for (int i = 0; i < n; ++i) yy[i] = dot(y[i], y[i]);
  F best2(0, kBits), xy(0, kBits), term(0, kBits);
  auto add = [&](const V& x) {
    const F xx = dot(x, x);
    if (xx > R * R * (1 + F(1e-40, kBits))) return;
    F g2(-1, kBits);
    for (int i = 0; i < n; ++i) {
      xy = 0;
      for (int k = 0; k < d; ++k) {
        term = x[k] * y[i][k];
        xy += term;
      }
      term = xx - 2 * xy + yy[i];
      if (g2 < 0 || term < g2) g2 = term;
    }
    if (g2 > best2) best2 = g2;
  };
  // A unit vector orthogonal to the orthonormal q (one exists when
  // q.size() < d): the first coordinate axis with a residue.
  auto orthogonal = [&](const std::vector<V>& q) {
    V u = vec();
    for (int axis = 0; axis < d; ++axis) {
      u = vec();
      u[axis] = 1;
      for (const V& b : q) axpy(&u, -dot(u, b), b);
      const F uu = dot(u, u);
      if (uu > F(0.25, kBits)) {
        for (int k = 0; k < d; ++k) u[k] /= sqrt(uu);
        return u;
      }
    }
    ADD_FAILURE() << "no orthogonal axis";
    return u;
  };
  std::vector<V> q;  // orthonormal basis of V
  // Visits the subset {i0} + chosen, with o and p = P y_i0 for it, then
  // extends it by every later centre.
  std::function<void(int, int, const V&, const V&)> visit = [&](int i0, int last, const V& o,
                                                                const V& p) {
    const int m = static_cast<int>(q.size());
    if (m == d) {
      add(o);
      return;
    }
    const F rho2 = R * R - dot(o, o);
    if (rho2 >= 0) {
      const F rho = sqrt(rho2), pp = dot(p, p);
      V u = pp > dependent * dot(y[i0], y[i0]) && pp > 0 ? p : orthogonal(q);
      const F nu = sqrt(dot(u, u));
      V a = o, b = o;
      axpy(&a, rho / nu, u);
      axpy(&b, -rho / nu, u);
      add(a);
      add(b);
    } else {
      return;  // o + V^perp misses the ball, and so does every refinement of it
    }
    for (int j = last + 1; j < n; ++j) {
      V v = y[j];
      axpy(&v, F(-1, kBits), y[i0]);
      const F vv0 = dot(v, v);
      // (y_j - y_i0).x = (|y_j|^2 - |y_i0|^2) / 2 on the bisector.
      const F rhs = (dot(y[j], y[j]) - dot(y[i0], y[i0])) / 2;
      F known = rhs - dot(v, o);  // what the new direction must add
      for (const V& b : q) axpy(&v, -dot(v, b), b);
      const F vv = dot(v, v);
      if (vv0 == 0 || vv <= dependent * vv0) continue;
      const F nv = sqrt(vv);
      for (int k = 0; k < d; ++k) v[k] /= nv;
      // o stays in V: o' = o + beta v with v'(o + beta v) = ... ; since o is
      // orthogonal to the new unit v, beta = known / (y_j - y_i0).v = known / nv.
      V o2 = o, p2 = p;
      axpy(&o2, known / nv, v);
      axpy(&p2, -dot(p, v), v);
      q.push_back(v);
      visit(i0, j, o2, p2);
      q.pop_back();
    }
  };
  for (int i0 = 0; i0 < n; ++i0) visit(i0, i0, vec(), y[i0]);
  return F(sqrt(best2)).get_d();
}

// The oracle itself against closed forms (Euler's inequality for the
// simplex; the cross-polytope's facet centres): a unit ball covered by the
// n + 1 vertices of a regular simplex inscribed in a sphere of radius 1/n
// has largest gap sqrt(1 - 1/n^2), by the 2n vertices (+-e_i) / sqrt(n)
// sqrt(1 - 1/n), randomly rotated so that no coordinate axis is special.
TEST(ExtendedGapOracle, SimplexAndCrossPolytopeGiveTheirClosedForms) {
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int n = 2; n <= 5; ++n) {
    Eigen::MatrixXd gauss(n, n);
    for (int i = 0; i < n * n; ++i) gauss(i) = g(rng);
    const Eigen::MatrixXd rotation = Eigen::HouseholderQR<Eigen::MatrixXd>(gauss).householderQ();
    // The simplex: e_1..e_{n+1} less their centroid, in an orthonormal
    // basis of the hyperplane they span.
    const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n + 1, n + 1) -
                              Eigen::MatrixXd::Constant(n + 1, n + 1, 1.0 / (n + 1));
    const Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(m).householderQ();
    Eigen::MatrixXd simplex = basis.leftCols(n).transpose() * m;
    simplex.colwise().normalize();
    Eigen::MatrixXd cross(n, 2 * n);
    cross << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
    const std::vector<std::pair<Eigen::MatrixXd, double>> shells = {
        {rotation * simplex / n, std::sqrt(1.0 - 1.0 / (n * n))},
        {rotation * cross / std::sqrt(n), std::sqrt(1.0 - 1.0 / n)}};
    for (const auto& [centres, want] : shells) {
      BallCover cover;
      cover.ball.center = Eigen::VectorXd::Zero(n);
      cover.ball.radius = 1;
      cover.eps = 1;
      cover.centers = centres;
      EXPECT_NEAR(ExtendedGap(cover), want, 1e-14)
          << "n = " << n << ", " << centres.cols() << " centres";
    }
  }
}

// Nearest-centre distance in the cover's norm, brute force.
double GapAt(const BallCover& cover, const Eigen::VectorXd& x) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < cover.count(); ++i) {
    const Eigen::VectorXd d = x - cover.centers.col(i);
    const double v = cover.ball.euclidean() ? d.norm() : std::sqrt(d.dot(cover.ball.P * d));
    best = std::min(best, v);
  }
  return best;
}

// Dense sampling of the ball (Euclidean ball of cover.ball.center and
// radius, mapped through A for an ellipsoid: x = c + A u with A A' = P^-1):
// a grid of the given spacing (relative to R) plus boundary points.
struct Oracle {
  double max_gap = 0;
  double spacing = 0;  // in the Euclidean frame
};
Oracle DenseOracle(const BallCover& cover, int grid) {
  const int d = cover.ball.dim();
  const double R = cover.ball.radius;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(d, d);
  if (!cover.ball.euclidean()) {
    // x = c + A u, |u| <= R <=> (x-c)' P (x-c) <= R^2 with A = L'^-1.
    Eigen::LLT<Eigen::MatrixXd> llt(cover.ball.P);
    A = Eigen::MatrixXd(llt.matrixU()).inverse();
  }
  Oracle o;
  o.spacing = 2 * R / grid;
  auto eval = [&](const Eigen::VectorXd& u) {
    o.max_gap = std::max(o.max_gap, GapAt(cover, cover.ball.center + A * u));
  };
  Eigen::VectorXi z = Eigen::VectorXi::Zero(d);
  while (true) {
    Eigen::VectorXd u = (z.cast<double>() * o.spacing).array() - R;
    if (u.norm() <= R) eval(u);
    int k = 0;
    while (k < d && z[k] == grid) z[k++] = 0;
    if (k == d) break;
    ++z[k];
  }
  // Boundary: a circle (2-D) or a Fibonacci sphere (3-D).
  const int m = d == 2 ? 20000 : 40000;
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd u(d);
    if (d == 2) {
      u << std::cos(2 * kPi * i / m), std::sin(2 * kPi * i / m);
    } else {
      const double zc = 1 - 2 * (i + 0.5) / m, r = std::sqrt(1 - zc * zc);
      const double phi = i * kPi * (3 - std::sqrt(5.0));
      u << r * std::cos(phi), r * std::sin(phi), zc;
    }
    eval(R * u);
  }
  return o;
}

void ExpectMatchesOracle(const BallCover& cover, int grid, double tol_factor) {
  const Certificate cert = CertifyExact(cover);
  const Oracle o = DenseOracle(cover, grid);
  SCOPED_TRACE(cert.method);
  EXPECT_EQ(cert.kind, CertificateKind::kExact);
  // The exact gap is a maximum: no sample may exceed it.
  EXPECT_GE(cert.max_gap, o.max_gap * (1 - 1e-12));
  // The gap is 1-Lipschitz (in the Euclidean frame), so dense sampling
  // comes within about one spacing of it.
  double lip = 1.0;
  if (!cover.ball.euclidean()) {
    lip = std::sqrt(
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(cover.ball.P).eigenvalues().maxCoeff() /
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(cover.ball.P).eigenvalues().minCoeff());
  }
  EXPECT_LE(cert.max_gap - o.max_gap, tol_factor * lip * o.spacing);
  // The witness is in the ball and attains the gap.
  ASSERT_EQ(cert.witness.size(), cover.ball.dim());
  const Eigen::VectorXd w = cert.witness - cover.ball.center;
  const double wn = cover.ball.euclidean() ? w.norm() : std::sqrt(w.dot(cover.ball.P * w));
  EXPECT_LE(wn, cover.ball.radius * (1 + 1e-9));
  EXPECT_NEAR(GapAt(cover, cert.witness), cert.max_gap, 1e-9 * cert.max_gap);
}

TEST(CertifyExact, MatchesDenseSampling2d) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ExpectMatchesOracle(RandomCover(2, 30, 1.0, seed), 400, 1.0);
  }
}

TEST(CertifyExact, MatchesDenseSampling3d) {
  for (std::uint64_t seed : {5u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ExpectMatchesOracle(RandomCover(3, 40, 1.0, seed), 60, 1.0);
  }
}

TEST(CertifyExact, EllipsoidMatchesDenseSampling) {
  BallCover c2 = RandomCover(2, 25, 1.0, 11);
  c2.ball.P.resize(2, 2);
  c2.ball.P << 2.0, 0.6, 0.6, 0.8;
  ExpectMatchesOracle(c2, 400, 1.0);
  BallCover c3 = RandomCover(3, 30, 1.0, 12);
  c3.ball.P.resize(3, 3);
  c3.ball.P << 1.5, 0.2, 0.1, 0.2, 0.7, -0.1, 0.1, -0.1, 1.1;
  ExpectMatchesOracle(c3, 50, 1.0);
}

TEST(CertifyExact, AgreesWithAllSubsetsCandidates) {
  for (int dim : {2, 3}) {
    for (std::uint64_t seed : {21u, 22u, 23u}) {
      const BallCover cover = RandomCover(dim, dim == 2 ? 40 : 25, 1.0, seed);
      const Certificate a = CertifyExact(cover);
      const Certificate b = internal::CertifyExactBruteForce(cover);
      EXPECT_NEAR(a.max_gap, b.max_gap, 1e-12) << "dim " << dim << " seed " << seed << "\n"
                                               << a.method << "\n"
                                               << b.method;
    }
  }
}

TEST(CertifyExact, DegenerateInputs) {
  // One centre: the gap is |c - x_1| + R.
  BallCover one;
  one.ball.center = Eigen::Vector2d(0.5, 0);
  one.ball.radius = 1;
  one.eps = 1;
  one.centers = Eigen::Vector2d(0, 0);
  EXPECT_NEAR(CertifyExact(one).max_gap, 1.5, 1e-14);
  one.centers = Eigen::Vector2d(0.5, 0);  // at the ball centre
  EXPECT_NEAR(CertifyExact(one).max_gap, 1.0, 1e-14);
  BallCover one3 = one;
  one3.ball.center = Eigen::Vector3d(0, 0, 0);
  one3.centers = Eigen::Vector3d(0, 0.3, 0);
  EXPECT_NEAR(CertifyExact(one3).max_gap, 1.3, 1e-14);

  // Collinear 2-D and coplanar / collinear 3-D, small (brute force) and
  // large (CGAL lower-dimensional triangulation).
  for (int N : {2, 5, 200}) {
    BallCover line;
    line.ball.center = Eigen::Vector2d(0.1, 0.2);
    line.ball.radius = 1;
    line.eps = 0.5;
    line.centers.resize(2, N);
    for (int i = 0; i < N; ++i) {
      const double t = -1.2 + 2.4 * i / std::max(1, N - 1) + 0.001 * std::sin(i);
      line.centers.col(i) = Eigen::Vector2d(t, 0.5 * t);
    }
    SCOPED_TRACE("collinear 2-D N = " + std::to_string(N));
    ExpectMatchesOracle(line, 400, 1.0);

    BallCover plane;
    plane.ball.center = Eigen::Vector3d(0.1, 0.2, 0.05);
    plane.ball.radius = 1;
    plane.eps = 0.5;
    plane.centers.resize(3, N);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    for (int i = 0; i < N; ++i) {
      const double s = u(rng), t = u(rng);
      plane.centers.col(i) = Eigen::Vector3d(s, t, 0.3 * s - 0.2 * t);
    }
    SCOPED_TRACE("coplanar 3-D");
    ExpectMatchesOracle(plane, 50, 1.0);

    BallCover line3 = plane;
    for (int i = 0; i < N; ++i) {
      const double t = -1.2 + 2.4 * i / std::max(1, N - 1);
      line3.centers.col(i) = Eigen::Vector3d(t, -0.5 * t, 0.25 * t);
    }
    SCOPED_TRACE("collinear 3-D");
    ExpectMatchesOracle(line3, 50, 1.0);
  }
}

TEST(CertifyExact, DuplicateCentres) {
  BallCover cover = RandomCover(2, 20, 1.0, 31);
  Eigen::MatrixXd dup(2, 40);
  dup << cover.centers, cover.centers;
  cover.centers = dup;
  ExpectMatchesOracle(cover, 300, 1.0);
}

TEST(CertifyExact, OneDimension) {
  BallCover cover;
  cover.ball.center = Eigen::VectorXd::Constant(1, 0.0);
  cover.ball.radius = 1;
  cover.eps = 0.3;
  cover.centers.resize(1, 4);
  cover.centers << -0.8, -0.2, 0.5, 0.7;
  const Certificate cert = CertifyExact(cover);
  // Gaps: -1 -> 0.2, midpoint(-0.2, 0.5) -> 0.35, 1 -> 0.3.
  EXPECT_NEAR(cert.max_gap, 0.35, 1e-14);
  EXPECT_FALSE(cert.covered);
}

TEST(CertifyExact, HexagonalCoverIsCovered) {
  const double eps = 0.0117;
  const BallCover cover = HexCover(Eigen::Vector2d(0.3, -0.2), 0.0275, eps);
  const Certificate cert = CertifyExact(cover);
  std::printf("hexagonal cover R = 0.0275, eps = 0.0117: N = %d, %s\n", cover.count(),
              BriefReport(cert, eps).c_str());
  EXPECT_TRUE(cert.covered) << BriefReport(cert, eps);
  EXPECT_EQ(cert.kind, CertificateKind::kExact);
  // A lattice clipped at R + eps has a Voronoi vertex (deep hole) inside
  // the ball at distance exactly eps.
  EXPECT_NEAR(cert.max_gap, eps, 1e-12);
}

TEST(CertifyExact, TenThousandCentres2dTiming) {
  const double eps = 1.0;
  const BallCover cover = HexCover(Eigen::Vector2d(0.1, 0.2), 91.0 * eps, eps);
  const auto t0 = std::chrono::steady_clock::now();
  const Certificate cert = CertifyExact(cover);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("CertifyExact 2-D, N = %d centres: %.3f s (%s)\n", cover.count(), s,
              cert.method.c_str());
  EXPECT_GE(cover.count(), 10000);
  EXPECT_TRUE(cert.covered) << BriefReport(cert, eps);
  EXPECT_NEAR(cert.max_gap, eps, 1e-12);
}

TEST(CertifyExact, TenThousandCentres3dTiming) {
  const double eps = 1.0;
  const BallCover cover = AnStarCover(3, Eigen::Vector3d(0.1, 0.2, 0.3), 18.0 * eps, eps);
  const auto t0 = std::chrono::steady_clock::now();
  const Certificate cert = CertifyExact(cover);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("CertifyExact 3-D, N = %d centres: %.3f s (%s)\n", cover.count(), s,
              cert.method.c_str());
  EXPECT_TRUE(cert.covered) << BriefReport(cert, eps);
  EXPECT_NEAR(cert.max_gap, eps, 1e-12);
}

TEST(CertifyEmpirical, LargeCoverTiming4d) {
  // N ~ 10^4 in 4-D through the kd-tree; the lattice cover holds, so the
  // lower bound stays at or below eps and is close to it.
  const double eps = 1.0;
  const BallCover cover = AnStarCover(4, Eigen::VectorXd::Zero(4), 6.0 * eps, eps);
  const auto t0 = std::chrono::steady_clock::now();
  const Certificate cert = CertifyEmpirical(cover);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("CertifyEmpirical 4-D, N = %d centres: %.3f s, %s\n", cover.count(), s,
              BriefReport(cert, eps).c_str());
  EXPECT_TRUE(cert.covered);
  EXPECT_GT(cert.max_gap, 0.9 * eps);
}

TEST(CertifyExact, RejectsBadInput) {
  BallCover cover = HexCover(Eigen::Vector2d(0, 0), 1, 0.3);
  BallCover bad = cover;
  bad.eps = 0;
  EXPECT_THROW(CertifyExact(bad), InvalidArgumentError);
  bad = cover;
  bad.centers = Eigen::MatrixXd(3, 4);
  EXPECT_THROW(CertifyExact(bad), InvalidArgumentError);
  bad = cover;
  bad.centers.resize(2, 0);
  EXPECT_THROW(CertifyExact(bad), InvalidArgumentError);
  bad = cover;
  bad.centers(0, 0) = std::nan("");
  EXPECT_THROW(CertifyExact(bad), InvalidArgumentError);
  BallCover five = AnStarCover(5, Eigen::VectorXd::Zero(5), 1, 0.5);
  EXPECT_THROW(CertifyExact(five), InvalidArgumentError);
}

TEST(CertifyEmpirical, LowerBoundOfExactAndDeterministic) {
  for (int dim : {2, 3}) {
    const BallCover cover = RandomCover(dim, 40, 1.0, 41 + dim);
    const Certificate exact = CertifyExact(cover);
    EmpiricalOptions opt;
    opt.seed = 17;
    const Certificate emp = CertifyEmpirical(cover, opt);
    EXPECT_EQ(emp.kind, CertificateKind::kEmpirical);
    EXPECT_EQ(emp.samples, opt.samples);
    EXPECT_EQ(emp.seed, 17u);
    EXPECT_LE(emp.max_gap, exact.max_gap * (1 + 1e-12));
    // The ascent reaches the true maximum in low dimension.
    EXPECT_GE(emp.max_gap, exact.max_gap * (1 - 1e-6)) << "dim " << dim;
    const Certificate again = CertifyEmpirical(cover, opt);
    EXPECT_EQ(again.max_gap, emp.max_gap);
    EXPECT_EQ(again.witness, emp.witness);
  }
}

TEST(CertifyEmpirical, EllipsoidLowerBoundOfExact) {
  BallCover cover = RandomCover(3, 30, 1.0, 51);
  cover.ball.P.resize(3, 3);
  cover.ball.P << 1.5, 0.2, 0.1, 0.2, 0.7, -0.1, 0.1, -0.1, 1.1;
  const Certificate exact = CertifyExact(cover);
  const Certificate emp = CertifyEmpirical(cover);
  EXPECT_LE(emp.max_gap, exact.max_gap * (1 + 1e-12));
  EXPECT_GE(emp.max_gap, exact.max_gap * (1 - 1e-6));
  EXPECT_NEAR(GapAt(cover, emp.witness), emp.max_gap, 1e-9);
}

TEST(CertifyEmpirical, OptionsValidate) {
  std::string why;
  EXPECT_TRUE(EmpiricalOptions{}.IsValid(&why));
  EmpiricalOptions o;
  o.samples = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("samples"), std::string::npos);
  o = EmpiricalOptions{};
  o.ascent_starts = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("ascent_starts"), std::string::npos);
  EXPECT_THROW(CertifyEmpirical(HexCover(Eigen::Vector2d(0, 0), 1, 0.3), o), InvalidArgumentError);
}

// A cover built in the test, then broken three ways; VerifyCover must
// accept the original and reject every broken one.
BallCover BuildCover(int dim) {
  const double eps = 0.1;
  Eigen::VectorXd c(dim);
  for (int k = 0; k < dim; ++k) c[k] = 0.05 * (k + 1);
  if (dim == 2) return HexCover(c, 0.35, eps);
  return AnStarCover(dim, c, dim == 3 ? 0.3 : 0.2, eps);
}

class BrokenCover : public ::testing::TestWithParam<int> {};

TEST_P(BrokenCover, VerifierCatchesIt) {
  const int dim = GetParam();
  const BallCover good = BuildCover(dim);
  const Certificate ok = VerifyCover(good);
  std::printf("dim %d, N = %d: %s\n", dim, good.count(), BriefReport(ok, good.eps).c_str());
  EXPECT_TRUE(ok.covered) << BriefReport(ok, good.eps);
  EXPECT_EQ(ok.kind, dim <= 3 ? CertificateKind::kExact : CertificateKind::kEmpirical);

  int nearest = 0;
  (good.centers.colwise() - good.ball.center).colwise().squaredNorm().minCoeff(&nearest);

  BallCover removed = good;
  removed.centers.resize(dim, good.count() - 1);
  for (int i = 0, k = 0; i < good.count(); ++i) {
    if (i != nearest) removed.centers.col(k++) = good.centers.col(i);
  }
  const Certificate r = VerifyCover(removed);
  EXPECT_FALSE(r.covered) << "centre removed: " << BriefReport(r, removed.eps);

  BallCover moved = good;
  moved.centers(0, nearest) += 1.5 * good.eps;
  const Certificate m = VerifyCover(moved);
  EXPECT_FALSE(m.covered) << "centre moved: " << BriefReport(m, moved.eps);

  BallCover shrunk = good;
  shrunk.eps *= 0.9;
  const Certificate s = VerifyCover(shrunk);
  EXPECT_FALSE(s.covered) << "eps shrunk: " << BriefReport(s, shrunk.eps);
  std::printf("  broken: removed %.4f, moved %.4f, shrunk %.4f (eps %.4f / %.4f)\n", r.max_gap,
              m.max_gap, s.max_gap, good.eps, shrunk.eps);
}

INSTANTIATE_TEST_SUITE_P(Dims, BrokenCover, ::testing::Values(2, 3, 5));

// A certificate does not depend on the scale: a cover scaled by s in
// 1e-12..1e12 gets the largest gap s times the unit cover's, to 1e-12
// relative (the gap is 1-Lipschitz in the centres, and scaling rounds them
// by 2^-53 relative), and the unit cover's gap is the 256-bit
// ExtendedGap's. The 3-D check once lost a relative R of accuracy in the
// triple points of the sphere (a solve mixing rows of scale R and R^2): at
// R = 1.9e10 a gap came out 1.0e-7 too small, in the direction that claims
// too much.
TEST(VerifyCover, ScaleInvariance) {
  const std::uint64_t seed = testing_support::PropertySeed("VerifyCover.ScaleInvariance");
  for (int trial = 0; trial < 36; ++trial) {
    const int dim = 2 + trial % 3;  // CGAL in 2-D and 3-D, the exact n-D check in 4-D
    const BallCover unit = RandomCover(dim, 6 + trial % 20, 1.0, seed + trial);
    const Certificate want = VerifyCover(unit);
    {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", dim " + std::to_string(dim) +
                   ", unit scale");
      EXPECT_NEAR(want.max_gap, ExtendedGap(unit), 1e-12 * want.max_gap);
    }
    for (const double s : {1e-12, 1e-6, 1e6, 1.9e10, 1e12}) {
      BallCover scaled = unit;
      scaled.ball.center *= s;
      scaled.ball.radius *= s;
      scaled.eps *= s;
      scaled.centers *= s;
      SCOPED_TRACE("trial " + std::to_string(trial) + ", dim " + std::to_string(dim) + ", scale " +
                   std::to_string(s) + ", seed " + std::to_string(seed));
      const Certificate got = VerifyCover(scaled);
      EXPECT_EQ(got.kind, want.kind);
      EXPECT_NEAR(got.max_gap / s, want.max_gap, 1e-12 * want.max_gap);
      EXPECT_EQ(got.covered, want.covered);
    }
  }
}

// Above 4-D the exact n-D check against the 256-bit oracle: random covers
// of 7-14 centres in 5-D and 6-D (where VerifyCover is exact within its
// budget), each also moved to |c| / R = 1e9.
TEST(VerifyCover, FiveAndSixDimensionsAgreeWithTheExtendedOracle) {
  const std::uint64_t seed = testing_support::PropertySeed("VerifyCover.FiveAndSix");
  for (int trial = 0; trial < 8; ++trial) {
    const int dim = 5 + trial % 2;
    BallCover cover = RandomCover(dim, 7 + trial, 1.0, seed + trial);
    for (const double offset : {0.0, 1e9}) {
      BallCover moved = cover;
      moved.ball.center.array() += offset / std::sqrt(dim);
      moved.centers.colwise() += moved.ball.center - cover.ball.center;
      SCOPED_TRACE("trial " + std::to_string(trial) + ", dim " + std::to_string(dim) + ", offset " +
                   std::to_string(offset) + ", seed " + std::to_string(seed));
      const Certificate got = VerifyCover(moved);
      EXPECT_EQ(got.kind, CertificateKind::kExact);
      EXPECT_NEAR(got.max_gap, ExtendedGap(moved), 1e-12 * got.max_gap);
    }
  }
}

// Ellipsoids with an ill-conditioned P. The checkers and the placements work
// in the coordinates of P's Cholesky factor computed in doubles, where the
// P-norm is known only to a relative n (n + 1) u cond(P) or so: lattice
// covers built at eps without that allowance were certified `lattice` and
// `exact` while the true gap exceeded eps by 5e-10 relative at cond 1e8, and
// by 5.4e-4 at 1e14. Now a lattice cover is a cover in the true norm (the
// 256-bit oracle maps with its own Cholesky factor), VerifyCover's gap is an
// upper bound of the true one, and a P whose norm doubles cannot certify is
// refused, naming P.
TEST(VerifyCover, IllConditionedEllipsoidsCarryTheMetricAllowance) {
  const std::uint64_t seed = testing_support::PropertySeed("VerifyCover.IllConditioned");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  auto metric = [&](int n, double cond) {
    Eigen::MatrixXd gauss(n, n);
    for (int i = 0; i < n * n; ++i) gauss(i) = g(rng);
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(gauss).householderQ();
    Eigen::VectorXd diag(n);
    for (int i = 0; i < n; ++i)
      diag[i] = std::pow(cond, n == 1 ? 0.0 : static_cast<double>(i) / (n - 1));
    const Eigen::MatrixXd P = q * diag.asDiagonal() * q.transpose();
    return Eigen::MatrixXd((P + P.transpose()) / 2);
  };
  for (const int n : {2, 3, 4}) {
    for (const double cond : {1e4, 1e6, 1e8, 1e9}) {
      for (const auto placement : {LatticeCoverOptions::Placement::kCentered,
                                   LatticeCoverOptions::Placement::kOptimized}) {
        // 4-D: the optimised cover's 24 centres only (the oracle takes 2 s
        // on the centred one's 31).
        if (n == 4 && placement == LatticeCoverOptions::Placement::kCentered) continue;
        Ball ball;
        ball.center = Eigen::VectorXd::Zero(n);
        ball.radius = n == 4 ? 1.1 : 1.5;  // 4-D: 20-odd centres, that the oracle affords
        ball.P = metric(n, cond);
        LatticeCoverOptions lo;
        lo.placement = placement;
        lo.optimization_starts = 2;
        const BallCover cover = MakeLatticeCover(ball, 1.0, Catalog::Default().BestCovering(n), lo);
        SCOPED_TRACE("n " + std::to_string(n) + ", cond " + std::to_string(cond) + ", " +
                     ToString(placement) + ", seed " + std::to_string(seed));
        ASSERT_EQ(cover.certificate.kind, CertificateKind::kLattice);
        const auto t0 = std::chrono::steady_clock::now();
        const double truth = ExtendedGap(cover);
        const double oracle_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        EXPECT_LE(truth, 1.0 * (1 + 1e-13))
            << "the lattice certificate claims a cover that is not one";
        const Certificate v = VerifyCover(cover);
        std::printf(
            "n = %d, cond %.0e, %s: %d centres, true gap 1 - %.2e, VerifyCover (%s) 1 %+.2e, "
            "oracle %.2f s\n",
            n, cond, ToString(placement), cover.count(), 1.0 - truth, ToString(v.kind),
            v.max_gap - 1.0, oracle_seconds);
        if (v.kind == CertificateKind::kExact) {
          EXPECT_TRUE(v.covered) << BriefReport(v, 1.0);
          EXPECT_GE(v.max_gap, truth * (1 - 1e-13)) << "the exact gap must bound the true one";
          EXPECT_LE(v.max_gap, truth * (1 + 1e-4));
        }
      }
    }
  }
  // cond 1e13 in 3-D: the P-norm is known to 5e-3 only; refused by the
  // placement and by the checks alike.
  Ball ball;
  ball.center = Eigen::VectorXd::Zero(3);
  ball.radius = 1.5;
  ball.P = metric(3, 1e13);
  for (const auto& call : std::vector<std::function<void()>>{
           [&] { MakeLatticeCover(ball, 1.0, Catalog::Default().BestCovering(3)); },
           [&] {
             BallCover c;
             c.ball = ball;
             c.eps = 1.0;
             c.centers = Eigen::MatrixXd::Zero(3, 1);
             VerifyCover(c);
           }}) {
    try {
      call();
      ADD_FAILURE() << "an unusable P was accepted";
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find("P has condition number"), std::string::npos)
          << e.what();
    }
  }
}

// A certificate does not depend on where the ball is: a cover translated far
// from the origin (|c| / R up to 1e15, R from 1e-12 to 1e12) gets the
// certificate of the same stored centres taken relative to c. The oracle
// forms x_i - c in exact rational arithmetic (GMP: no rounding of |c|) and
// checks that cover at the origin; it shares none of the checker's
// floating subtraction. The translated centres are rounded to doubles near
// c, so the oracle's cover is the stored one, not the one before rounding.
TEST(VerifyCover, AnyOffsetAndScaleGivesTheCertificateOfTheCentresRelativeToTheBall) {
  const std::uint64_t seed = testing_support::PropertySeed("VerifyCover.AnyOffset");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  int far = 0;
  for (int trial = 0; trial < 48; ++trial) {
    const int dim = 2 + trial % 3;  // CGAL in 2-D and 3-D, the exact n-D check in 4-D
    const double R = std::pow(10.0, -12.0 + 24.0 * u(rng));
    const double offset = R * std::pow(10.0, 15.0 * u(rng));
    const BallCover local = RandomCover(dim, 6 + static_cast<int>(20 * u(rng)), R, seed + trial);
    Eigen::VectorXd c(dim);
    for (int k = 0; k < dim; ++k) c[k] = g(rng);
    c *= offset / c.norm();
    BallCover moved = local;
    moved.ball.center = c;
    for (int i = 0; i < local.count(); ++i) {
      moved.centers.col(i) = c + (local.centers.col(i) - local.ball.center);
    }
    BallCover oracle = moved;
    oracle.ball.center = Eigen::VectorXd::Zero(dim);
    for (int i = 0; i < moved.count(); ++i) {
      for (int k = 0; k < dim; ++k) {
        const mpq_class exact = mpq_class(moved.centers(k, i)) - mpq_class(c[k]);
        oracle.centers(k, i) = exact.get_d();
      }
    }
    if (offset > 1e6 * R) ++far;
    SCOPED_TRACE("trial " + std::to_string(trial) + ", dim " + std::to_string(dim) + ", R " +
                 std::to_string(R) + ", |c|/R " + std::to_string(offset / R) + ", seed " +
                 std::to_string(seed));
    const Certificate got = VerifyCover(moved);
    const Certificate want = VerifyCover(oracle);
    EXPECT_EQ(got.kind, want.kind);
    EXPECT_NEAR(got.max_gap, want.max_gap, 1e-9 * want.max_gap);
    EXPECT_EQ(got.covered, want.covered);
    EXPECT_NEAR(got.max_gap, ExtendedGap(moved), 1e-12 * got.max_gap);
    // Gaps only: the oracle's largest gap is attained at its witness.
    EXPECT_NEAR(GapAt(oracle, want.witness), want.max_gap, 1e-9 * want.max_gap);
  }
  EXPECT_GE(far, 10);  // most trials are far from the origin relative to R
}

TEST(VerifyCover, LatticeKindIsReplacedByTheCheck) {
  BallCover cover = BuildCover(2);
  cover.certificate.kind = CertificateKind::kLattice;
  cover.certificate.covered = true;
  EXPECT_EQ(VerifyCover(cover).kind, CertificateKind::kExact);
  BallCover five = BuildCover(5);
  five.certificate.kind = CertificateKind::kLattice;
  EXPECT_EQ(VerifyCover(five).kind, CertificateKind::kEmpirical);
}

TEST(VerifyOptions, DefaultsAreValidAndABadFieldIsNamed) {
  std::string why;
  EXPECT_TRUE(VerifyOptions{}.IsValid(&why)) << why;
  VerifyOptions o;
  o.exact_max_work = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("exact_max_work"), std::string::npos) << why;
  o = VerifyOptions{};
  o.exact_max_centres = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("exact_max_centres = -1"), std::string::npos) << why;
  o = VerifyOptions{};
  o.empirical.samples = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("empirical: EmpiricalOptions::samples = 0"), std::string::npos) << why;
  // 0 or less is allowed: it turns the exact n-D check off.
  o = VerifyOptions{};
  o.exact_max_work = -1.0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

}  // namespace certificate_test
}  // namespace spherecover
