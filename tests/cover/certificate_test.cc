// Copyright 2026 The spherecover Authors.
// The cover checkers against independent oracles (CONTRIBUTING.md,
// "Tests"): dense sampling with brute-force nearest centres, the
// all-subsets candidate method, lattice covers built here from first
// principles, deliberately broken covers that the verifier must reject, and
// the largest gap in 256-bit arithmetic (ExtendedGap) at any offset and scale.
#include "spherecover/cover/certificate.h"

#include <gtest/gtest.h>

#include <gmpxx.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "cover/certify_internal.h"
#include "property_seed.h"
#include "spherecover/core/error.h"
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
      if (z.cwiseAbs().sum() > 0) min_norm = std::min(min_norm, (B0 * z.cast<double>()).squaredNorm());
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
    while (k < n && z[k] == lim[k]) { z[k] = -lim[k]; ++k; }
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

// The largest gap of a 2-D or 3-D cover in 256-bit floating point (GMP),
// from every subset of centres rather than the Delaunay ones: the antipodes
// of the centres, the extreme points of each pair's bisector on the sphere,
// the points of the sphere equidistant from each triple (3-D), and the
// circumcentres of each triple (2-D) or quadruple (3-D) inside the ball
// (docs/theory.md, section 7, names the same candidate set). Coordinates are
// taken relative to the ball's centre without rounding (at the tests'
// offsets, |c| / R <= 1e15, 256 bits hold the difference of two doubles
// exactly), and systems are solved by Cramer's rule: nothing is shared with
// the checkers' double arithmetic.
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
  const F R(cover.ball.radius, kBits);
  auto dot = [&](const V& a, const V& b) {
    F s(0, kBits);
    for (int k = 0; k < d; ++k) s += a[k] * b[k];
    return s;
  };
  auto comb = [&](const F& ca, const V& a, const F& cb, const V& b) {
    V r = vec();
    for (int k = 0; k < d; ++k) r[k] = ca * a[k] + cb * b[k];
    return r;
  };
  const F one(1, kBits), zero(0, kBits);
  F best(0, kBits);
  auto add = [&](const V& x) {
    if (dot(x, x) > R * R * (one + F(1e-40, kBits))) return;
    F g2(-1, kBits);
    for (int i = 0; i < n; ++i) {
      const V e = comb(one, x, -one, y[i]);
      const F q = dot(e, e);
      if (g2 < 0 || q < g2) g2 = q;
    }
    const F g = sqrt(g2);
    if (g > best) best = g;
  };
  auto det3 = [](const F m[3][3]) {
    return F(m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]));
  };
  // Solves the d x d system rows * x = rhs by Cramer's rule; false if singular.
  auto solve = [&](const std::vector<V>& rows, const V& rhs, V* x) {
    if (d == 2) {
      const F det = rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0];
      if (det == 0) return false;
      (*x)[0] = (rhs[0] * rows[1][1] - rows[0][1] * rhs[1]) / det;
      (*x)[1] = (rows[0][0] * rhs[1] - rhs[0] * rows[1][0]) / det;
      return true;
    }
    F m[3][3];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m[r][c] = rows[r][c];
    }
    const F det = det3(m);
    if (det == 0) return false;
    for (int c = 0; c < 3; ++c) {
      F mc[3][3];
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) mc[r][k] = k == c ? rhs[r] : m[r][k];
      }
      (*x)[c] = det3(mc) / det;
    }
    return true;
  };
  // The circumcentre of d + 1 centres (a Voronoi vertex).
  auto circumcentre = [&](const std::vector<int>& idx) {
    std::vector<V> rows;
    V rhs = vec(), x = vec();
    for (int r = 0; r < d; ++r) {
      const V e = comb(one, y[idx[r + 1]], -one, y[idx[0]]);
      rows.push_back(comb(F(2, kBits), e, zero, e));
      rhs[r] = dot(e, e);
    }
    if (solve(rows, rhs, &x)) add(comb(one, y[idx[0]], one, x));
  };
  for (int i = 0; i < n; ++i) {
    const F r = sqrt(dot(y[i], y[i]));
    if (r > 0) add(comb(-R / r, y[i], zero, y[i]));
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      // The bisector plane {x : x.v = t |v|^2}, v = y_j - y_i, meets the
      // sphere in a circle (3-D) or two points (2-D) around q = t v.
      const V v = comb(one, y[j], -one, y[i]);
      const F vv = dot(v, v);
      if (vv == 0) continue;
      const F t = dot(v, comb(F(0.5, kBits), y[i], F(0.5, kBits), y[j])) / vv;
      const F rho2 = R * R - t * t * vv;
      if (rho2 < 0) continue;
      const F rho = sqrt(rho2);
      V u = vec();
      if (d == 2) {
        u[0] = -v[1];
        u[1] = v[0];
      } else {
        u = comb(-one, y[i], dot(y[i], v) / vv, v);  // -y_i off the normal
        if (dot(u, u) == 0) continue;  // the distance is constant on the circle
      }
      const F nu = sqrt(dot(u, u));
      add(comb(t, v, rho / nu, u));
      add(comb(t, v, -rho / nu, u));
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        if (d == 2) {
          circumcentre({i, j, k});
          continue;
        }
        // The line o + s w of points equidistant from y_i, y_j, y_k: o is
        // the triangle's circumcentre, w its normal.
        const V a = comb(one, y[j], -one, y[i]), b = comb(one, y[k], -one, y[i]);
        V w = vec();
        w[0] = a[1] * b[2] - a[2] * b[1];
        w[1] = a[2] * b[0] - a[0] * b[2];
        w[2] = a[0] * b[1] - a[1] * b[0];
        V o = vec();
        if (!solve({comb(F(2, kBits), a, zero, a), comb(F(2, kBits), b, zero, b), w},
                   V{dot(a, a), dot(b, b), zero}, &o)) {
          continue;
        }
        o = comb(one, y[i], one, o);
        const F ww = dot(w, w), ow = dot(o, w);
        const F disc = ow * ow - ww * (dot(o, o) - R * R);  // |o + s w|^2 = R^2
        if (disc < 0) continue;
        const F sq = sqrt(disc);
        add(comb(one, o, (-ow + sq) / ww, w));
        add(comb(one, o, (-ow - sq) / ww, w));
      }
    }
  }
  if (d == 3) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        for (int k = j + 1; k < n; ++k) {
          for (int l = k + 1; l < n; ++l) circumcentre({i, j, k, l});
        }
      }
    }
  }
  return best.get_d();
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
    lip = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(cover.ball.P)
                        .eigenvalues()
                        .maxCoeff() /
                    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(cover.ball.P)
                        .eigenvalues()
                        .minCoeff());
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
                                               << a.method << "\n" << b.method;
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
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  EXPECT_THROW(CertifyEmpirical(HexCover(Eigen::Vector2d(0, 0), 1, 0.3), o),
               InvalidArgumentError);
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
// by 2^-53 relative), and in 2-D and 3-D the unit cover's gap is the 256-bit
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
    if (dim <= 3) {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", dim " + std::to_string(dim) + ", unit scale");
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
    const int dim = 2 + trial % 3;  // exact in 2-D and 3-D, sampled in 4-D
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
    if (dim <= 3) {
      EXPECT_NEAR(got.max_gap, ExtendedGap(moved), 1e-12 * got.max_gap);
    }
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

}  // namespace certificate_test
}  // namespace spherecover
