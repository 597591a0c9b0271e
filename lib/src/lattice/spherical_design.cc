// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/spherical_design.h"

#include <gmpxx.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "spherecover/core/error.h"

namespace spherecover {
namespace {

// E[u_1^j] for u uniform on S^{n-1}: 0 for odd j, and
// prod_{i < j/2} (2i + 1)/(n + 2i) for even j.
std::vector<mpq_class> SphereMoments(int n, int max_degree) {
  std::vector<mpq_class> m(static_cast<std::size_t>(max_degree) + 1, 0);
  mpq_class even = 1;
  for (int j = 0; j <= max_degree; ++j) {
    if (j % 2 == 0) {
      m[static_cast<std::size_t>(j)] = even;
      even *= mpq_class(j + 1, n + j);
    }
  }
  return m;
}

// The largest zero of the degree-k orthogonal polynomial of the weight
// (1 - t^2)^a on [-1, 1], a = (n - 3)/2, and the recurrence coefficients
// beta_j of its monic family: p_{j+1} = t p_j - beta_j p_{j-1}, beta_j =
// j (j + 2a) / ((2j + 2a - 1)(2j + 2a + 1)) (the Jacobi matrix of
// Golub-Welsch; the weight is even, so the diagonal is zero).
std::vector<double> GegenbauerBetas(int n, int k) {
  const double a = (n - 3) / 2.0;
  std::vector<double> beta(static_cast<std::size_t>(std::max(k, 1)), 0.0);
  for (int j = 1; j < k; ++j)
    beta[static_cast<std::size_t>(j)] =
        j * (j + 2 * a) / ((2 * j + 2 * a - 1) * (2 * j + 2 * a + 1));
  return beta;
}

double LargestZero(const std::vector<double>& beta, int k) {
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(k, k);
  for (int j = 1; j < k; ++j) {
    jac(j - 1, j) = jac(j, j - 1) = std::sqrt(beta[static_cast<std::size_t>(j)]);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(jac, Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

// Coefficients (constant first) of the monic p_k by the recurrence, then
// of p_k(t) / (t - z) by synthetic division (the remainder, p_k(z) ~ 0, is
// dropped: g only needs to be near the optimum, the bound is exact for
// whatever g it is).
std::vector<double> DeflatedPolynomial(const std::vector<double>& beta, int k, double z) {
  std::vector<double> prev{1.0}, cur{1.0};
  if (k == 0) return {};
  cur = {0.0, 1.0};  // p_1 = t
  for (int j = 1; j < k; ++j) {
    std::vector<double> next(cur.size() + 1, 0.0);
    for (std::size_t i = 0; i < cur.size(); ++i) next[i + 1] += cur[i];
    for (std::size_t i = 0; i < prev.size(); ++i)
      next[i] -= beta[static_cast<std::size_t>(j)] * prev[i];
    prev = std::move(cur);
    cur = std::move(next);
  }
  // cur has degree k; divide by (t - z).
  std::vector<double> g(static_cast<std::size_t>(k), 0.0);
  double carry = cur[static_cast<std::size_t>(k)];
  for (int i = k - 1; i >= 0; --i) {
    g[static_cast<std::size_t>(i)] = carry;
    carry = cur[static_cast<std::size_t>(i)] + z * carry;
  }
  return g;
}

void RequireRange(const char* what, const char* name, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    std::ostringstream os;
    os << what << ": " << name << " = " << value << " must be in " << lo << ".." << hi;
    throw InvalidArgumentError(os.str());
  }
}

// Exact rank of an integer matrix (rows x cols) by fraction-free Gaussian
// elimination in GMP integers.
int ExactRank(std::vector<std::vector<mpz_class>> a) {
  const std::size_t rows = a.size(), cols = rows == 0 ? 0 : a[0].size();
  int rank = 0;
  for (std::size_t c = 0; c < cols && static_cast<std::size_t>(rank) < rows; ++c) {
    std::size_t p = static_cast<std::size_t>(rank);
    while (p < rows && a[p][c] == 0) ++p;
    if (p == rows) continue;
    std::swap(a[p], a[static_cast<std::size_t>(rank)]);
    const std::vector<mpz_class>& pivot = a[static_cast<std::size_t>(rank)];
    for (std::size_t r = static_cast<std::size_t>(rank) + 1; r < rows; ++r) {
      if (a[r][c] == 0) continue;
      const mpz_class f = a[r][c];
      for (std::size_t j = c; j < cols; ++j) a[r][j] = a[r][j] * pivot[c] - f * pivot[j];
    }
    ++rank;
  }
  return rank;
}

// C_j^lambda(x), j = 0..max, by the three-term recurrence in exact rationals:
// j C_j = 2x (j + lambda - 1) C_{j-1} - (j + 2 lambda - 2) C_{j-2}.
std::vector<mpq_class> Gegenbauer(const mpq_class& lambda, const mpq_class& x, int max) {
  std::vector<mpq_class> c(static_cast<std::size_t>(max) + 1);
  c[0] = 1;
  if (max >= 1) c[1] = 2 * lambda * x;
  for (int j = 2; j <= max; ++j) {
    c[static_cast<std::size_t>(j)] =
        (2 * x * (j + lambda - 1) * c[static_cast<std::size_t>(j - 1)] -
         (j + 2 * lambda - 2) * c[static_cast<std::size_t>(j - 2)]) /
        j;
  }
  return c;
}

struct PointHash {
  std::size_t operator()(const std::vector<std::int64_t>& v) const {
    std::size_t h = 1469598103934665603ULL;
    for (std::int64_t x : v) h = (h ^ static_cast<std::size_t>(x)) * 1099511628211ULL;
    return h;
  }
};

}  // namespace

DesignCoveringBound DesignCoveringCos(int dim, int strength) {
  RequireRange("DesignCoveringCos", "dim", dim, 3, 64);
  RequireRange("DesignCoveringCos", "strength", strength, 1, 31);
  const int k = (strength + 1) / 2;
  DesignCoveringBound out;
  out.dim = dim;
  out.strength = strength;
  const std::vector<double> beta = GegenbauerBetas(dim, k);
  const double z = LargestZero(beta, k);
  const std::vector<double> g = DeflatedPolynomial(beta, k, z);
  // s(g) = E[t g^2] / E[g^2], exactly, with g's coefficients as the exact
  // rationals their doubles are.
  const std::vector<mpq_class> m = SphereMoments(dim, 2 * k);
  std::vector<mpq_class> gq;
  for (double c : g) gq.emplace_back(c);
  mpq_class num = 0, den = 0;
  for (std::size_t a = 0; a < gq.size(); ++a) {
    for (std::size_t b = 0; b < gq.size(); ++b) {
      den += gq[a] * gq[b] * m[a + b];
      num += gq[a] * gq[b] * m[a + b + 1];
    }
  }
  mpq_class s = num / den;
  s.canonicalize();
  if (sgn(den) <= 0 || sgn(s) < 0) s = 0;  // cannot happen for g != 0; the bound stays valid
  // mpq_get_d truncates towards zero: for s >= 0 a lower bound.
  out.cos_angle = s.get_d();
  out.exact = s.get_str();
  std::ostringstream os;
  os.precision(17);
  for (std::size_t i = 0; i < g.size(); ++i) os << (i ? " " : "") << g[i];
  out.polynomial = os.str();
  return out;
}

int SphericalDesignStrength(const std::vector<std::vector<std::int64_t>>& points, int dim,
                            int max_strength,
                            const std::vector<std::vector<int>>& sign_symmetries) {
  const char* what = "SphericalDesignStrength";
  RequireRange(what, "max_strength", max_strength, 1, 31);
  if (points.empty()) throw InvalidArgumentError(std::string(what) + ": points is empty");
  const std::size_t len = points[0].size();
  RequireRange(what, "dim", dim, 3, static_cast<int>(std::max<std::size_t>(len, 3)));
  std::int64_t norm = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != len) {
      throw InvalidArgumentError(std::string(what) + ": point " + std::to_string(i) + " has " +
                                 std::to_string(points[i].size()) + " entries, point 0 has " +
                                 std::to_string(len));
    }
    long double sq = 0;
    for (std::int64_t x : points[i])
      sq += static_cast<long double>(x) * static_cast<long double>(x);
    if (sq >= std::ldexp(1.0L, 50)) {
      throw InvalidArgumentError(std::string(what) + ": point " + std::to_string(i) +
                                 " has squared norm >= 2^50, beyond exact double inner products");
    }
    const auto sqi = static_cast<std::int64_t>(sq);
    if (i == 0) norm = sqi;
    if (sqi != norm || sqi == 0) {
      throw InvalidArgumentError(std::string(what) + ": point " + std::to_string(i) +
                                 " has squared norm " + std::to_string(sqi) + ", point 0 has " +
                                 std::to_string(norm));
    }
  }
  // The rank of sum x x' (an integer len x len matrix) is that of the set.
  std::vector<std::vector<mpz_class>> moment(len, std::vector<mpz_class>(len, 0));
  {
    std::vector<std::vector<std::int64_t>> acc(len, std::vector<std::int64_t>(len, 0));
    for (const auto& x : points)
      for (std::size_t a = 0; a < len; ++a)
        for (std::size_t b = 0; b < len; ++b) acc[a][b] += x[a] * x[b];
    for (std::size_t a = 0; a < len; ++a)
      for (std::size_t b = 0; b < len; ++b) moment[a][b] = mpz_class(std::to_string(acc[a][b]));
  }
  const int rank = ExactRank(std::move(moment));
  if (rank != dim) {
    throw InvalidArgumentError(std::string(what) + ": dim = " + std::to_string(dim) +
                               " but the points span a subspace of dimension " +
                               std::to_string(rank));
  }
  // Orbits of the group generated by the sign changes.
  std::unordered_map<std::vector<std::int64_t>, std::size_t, PointHash> index;
  index.reserve(points.size() * 2);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!index.emplace(points[i], i).second) {
      throw InvalidArgumentError(std::string(what) + ": point " + std::to_string(i) +
                                 " repeats an earlier one");
    }
  }
  for (std::size_t s = 0; s < sign_symmetries.size(); ++s) {
    const auto& e = sign_symmetries[s];
    bool ok = e.size() == len;
    for (int v : e) ok = ok && (v == 1 || v == -1);
    if (!ok) {
      throw InvalidArgumentError(std::string(what) + ": sign_symmetries[" + std::to_string(s) +
                                 "] is not a vector of " + std::to_string(len) + " entries +-1");
    }
  }
  std::vector<std::int64_t> orbit_of(points.size(), -1);
  std::vector<std::pair<std::size_t, std::int64_t>> orbits;  // (representative, size)
  std::vector<std::size_t> queue;
  std::vector<std::int64_t> image(len);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (orbit_of[i] >= 0) continue;
    const auto id = static_cast<std::int64_t>(orbits.size());
    orbit_of[i] = id;
    queue.assign(1, i);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const auto& x = points[queue[head]];
      for (std::size_t s = 0; s < sign_symmetries.size(); ++s) {
        for (std::size_t c = 0; c < len; ++c) image[c] = x[c] * sign_symmetries[s][c];
        const auto it = index.find(image);
        if (it == index.end()) {
          throw InvalidArgumentError(std::string(what) + ": sign_symmetries[" + std::to_string(s) +
                                     "] maps point " + std::to_string(queue[head]) +
                                     " out of the set");
        }
        if (orbit_of[it->second] < 0) {
          orbit_of[it->second] = id;
          queue.push_back(it->second);
        }
      }
    }
    orbits.emplace_back(i, static_cast<std::int64_t>(queue.size()));
  }
  // Inner products of each representative with every point: a double
  // matrix product, exact since every partial sum is an integer below 2^51.
  const auto cols = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd all(static_cast<Eigen::Index>(len), cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (std::size_t c = 0; c < len; ++c)
      all(static_cast<Eigen::Index>(c), j) =
          static_cast<double>(points[static_cast<std::size_t>(j)][c]);
  std::map<std::int64_t, mpz_class> distribution;
  // Inner products lie in [-N, N]: counted in an array when N is small
  // (every code here), else in a hash map.
  const bool dense = norm <= (std::int64_t{1} << 22);
  std::vector<std::int64_t> dense_counts(dense ? static_cast<std::size_t>(2 * norm + 1) : 0, 0);
  std::unordered_map<std::int64_t, std::int64_t> counts;
  constexpr std::size_t kBlock = 32;
  // One block of representatives at a time; ip's columns are contiguous.
  Eigen::MatrixXd reps(static_cast<Eigen::Index>(len), static_cast<Eigen::Index>(kBlock));
  Eigen::MatrixXd ip(cols, static_cast<Eigen::Index>(kBlock));
  for (std::size_t first = 0; first < orbits.size(); first += kBlock) {
    const std::size_t last = std::min(orbits.size(), first + kBlock);
    reps.setZero();
    for (std::size_t r = first; r < last; ++r)
      for (std::size_t c = 0; c < len; ++c)
        reps(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(r - first)) =
            static_cast<double>(points[orbits[r].first][c]);
    ip.noalias() = all.transpose() * reps;
    for (std::size_t r = first; r < last; ++r) {
      const mpz_class weight(std::to_string(orbits[r].second));
      const double* column = ip.col(static_cast<Eigen::Index>(r - first)).data();
      // Each entry is an integer computed exactly, so the conversion is exact.
      if (dense) {
        std::fill(dense_counts.begin(), dense_counts.end(), 0);
        for (Eigen::Index j = 0; j < cols; ++j)
          ++dense_counts[static_cast<std::size_t>(static_cast<std::int64_t>(column[j]) + norm)];
        for (std::size_t v = 0; v < dense_counts.size(); ++v) {
          if (dense_counts[v] == 0) continue;
          distribution[static_cast<std::int64_t>(v) - norm] +=
              mpz_class(std::to_string(dense_counts[v])) * weight;
        }
      } else {
        counts.clear();
        for (Eigen::Index j = 0; j < cols; ++j) ++counts[static_cast<std::int64_t>(column[j])];
        for (const auto& [value, count] : counts)
          distribution[value] += mpz_class(std::to_string(count)) * weight;
      }
    }
  }
  // sum_{x, x'} C_j(x.x'/N) for j = 1..max_strength.
  const mpq_class lambda(dim - 2, 2);
  std::vector<mpq_class> sums(static_cast<std::size_t>(max_strength) + 1, 0);
  for (const auto& [value, count] : distribution) {
    const mpq_class x(mpz_class(std::to_string(value)), mpz_class(std::to_string(norm)));
    const std::vector<mpq_class> c = Gegenbauer(lambda, x, max_strength);
    for (int j = 1; j <= max_strength; ++j)
      sums[static_cast<std::size_t>(j)] += mpq_class(count) * c[static_cast<std::size_t>(j)];
  }
  int strength = 0;
  while (strength < max_strength && sums[static_cast<std::size_t>(strength) + 1] == 0) ++strength;
  return strength;
}

}  // namespace spherecover
