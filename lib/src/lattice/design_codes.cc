// Copyright 2026 The spherecover Authors.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "design_codes_internal.h"
#include "lattice/decoders_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/constructions.h"

namespace spherecover {
namespace internal {
namespace {

// Every entry of these codes is below 32 in magnitude: bytes keep the
// 196560 vectors at 4.7 MB.
using LeechInt = std::array<std::int8_t, 24>;

// The 196560 minimal vectors of MakeLeech() times sqrt 8 (squared norm 32),
// in its coordinates (SPLAG ch. 4 sec. 11): (+-2)^8 on an octad with an even
// number of minus signs (759 x 128), (+-4, +-4, 0^22) (276 x 4), and
// (-3, 1^23) with the -3 anywhere and the signs of a Golay codeword changed
// (24 x 4096). Each shape is a subset of 0 + 2c + 4x (sum x even) or
// 1 + 2c + 4y (sum y odd); the counts add up to Leech's kissing number.
std::vector<LeechInt> LeechMinimal() {
  const std::vector<std::uint32_t>& golay = GolayCodewords();
  std::vector<LeechInt> out;
  out.reserve(196560);
  for (std::uint32_t c : golay) {
    if (__builtin_popcount(c) != 8) continue;
    std::array<int, 8> at{};
    int k = 0;
    for (int i = 0; i < 24; ++i)
      if (c >> i & 1U) at[static_cast<std::size_t>(k++)] = i;
    for (unsigned m = 0; m < 256; ++m) {
      if (__builtin_popcount(m) % 2 != 0) continue;
      LeechInt x{};
      for (int j = 0; j < 8; ++j)
        x[static_cast<std::size_t>(at[static_cast<std::size_t>(j)])] = (m >> j & 1U) ? -2 : 2;
      out.push_back(x);
    }
  }
  for (int i = 0; i < 24; ++i) {
    for (int j = i + 1; j < 24; ++j) {
      for (int si : {4, -4}) {
        for (int sj : {4, -4}) {
          LeechInt x{};
          x[static_cast<std::size_t>(i)] = si;
          x[static_cast<std::size_t>(j)] = sj;
          out.push_back(x);
        }
      }
    }
  }
  for (std::uint32_t c : golay) {
    for (int i = 0; i < 24; ++i) {
      LeechInt x;
      for (int j = 0; j < 24; ++j) {
        const int base = j == i ? -3 : 1;
        x[static_cast<std::size_t>(j)] = (c >> j & 1U) ? -base : base;
      }
      out.push_back(x);
    }
  }
  return out;
}

// v = (4, 4, 0^22) and w = (4, 0, 4, 0^21): minimal vectors at 60 degrees.
bool OnFirstPlane(const LeechInt& x) { return x[0] + x[1] == 4; }   // x.v = 16
bool OnSecondPlane(const LeechInt& x) { return x[0] + x[2] == 4; }  // x.w = 16

// The first octad of GolayCodewords() (sorted masks).
std::uint32_t FirstOctad() {
  for (std::uint32_t c : GolayCodewords())
    if (__builtin_popcount(c) == 8) return c;
  throw std::logic_error("FirstOctad: the Golay code has no octad");
}

// v = (5, 1^23), of squared norm 48 (norm 6 in MakeLeech()): 1 + 4 e_0,
// so a Leech vector (c = 0, sum y = 1 odd).
constexpr std::array<int, 24> kNormSix = {5, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
                                          1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};

// The 756 minimal vectors of K12 in its Eisenstein form (SPLAG ch. 4 sec.
// 9), each coordinate p + q omega as the A2 vector (p, q - p, -q) of Z^3:
// the Eisenstein integers' inner product Re(x conj(y)) doubled, so the
// points have squared norm 12. Units omega^k are (p, q) = (1, 0), (0, 1),
// (-1, -1); theta = omega - omega^2 = 1 + 2 omega.
std::vector<LeechInt> K12Minimal() {
  using Eis = std::array<int, 2>;  // p + q omega
  const std::array<Eis, 3> powers = {Eis{1, 0}, Eis{0, 1}, Eis{-1, -1}};
  auto times = [](const Eis& a, const Eis& b) {
    // omega^2 = -1 - omega.
    const int pp = a[0] * b[0], pq = a[0] * b[1] + a[1] * b[0], qq = a[1] * b[1];
    return Eis{pp - qq, pq - qq};
  };
  auto put = [](LeechInt* x, int i, const Eis& z) {
    (*x)[static_cast<std::size_t>(3 * i)] = static_cast<std::int8_t>(z[0]);
    (*x)[static_cast<std::size_t>(3 * i + 1)] = static_cast<std::int8_t>(z[1] - z[0]);
    (*x)[static_cast<std::size_t>(3 * i + 2)] = static_cast<std::int8_t>(-z[1]);
  };
  const Eis theta = {1, 2};
  std::vector<LeechInt> out;
  out.reserve(756);
  // theta (u e_i - u omega^k e_j) for the six units u: all coordinates
  // divisible by theta, and the sum theta u (1 - omega^k) by theta^2 = -3.
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      for (int sign : {1, -1}) {
        for (const Eis& a : powers) {
          for (const Eis& b : powers) {
            const Eis u = times(theta, Eis{sign * a[0], sign * a[1]});
            const Eis w = times(theta, Eis{-sign * b[0], -sign * b[1]});
            LeechInt x{};
            put(&x, i, u);
            put(&x, j, w);
            out.push_back(x);
          }
        }
      }
    }
  }
  // +-(omega^{a_1}, .., omega^{a_6}) whose sum p + q omega is divisible by
  // 3 (3 | p and 3 | q): 243 of the 729 exponent vectors.
  for (int code = 0; code < 729; ++code) {
    std::array<int, 6> a;
    Eis sum = {0, 0};
    for (int i = 0, c = code; i < 6; ++i, c /= 3) {
      a[static_cast<std::size_t>(i)] = c % 3;
      sum[0] += powers[static_cast<std::size_t>(c % 3)][0];
      sum[1] += powers[static_cast<std::size_t>(c % 3)][1];
    }
    if (sum[0] % 3 != 0 || sum[1] % 3 != 0) continue;
    for (int sign : {1, -1}) {
      LeechInt x{};
      for (int i = 0; i < 6; ++i) {
        const Eis& z = powers[static_cast<std::size_t>(a[static_cast<std::size_t>(i)])];
        put(&x, i, Eis{sign * z[0], sign * z[1]});
      }
      out.push_back(x);
    }
  }
  return out;
}

// k x - v for the Leech minimal vectors x that `keep` selects: v is k times
// the projection of those x onto the span of the vectors that select them,
// so k x - v is the projection onto its orthogonal complement, scaled to
// integers.
template <typename Keep>
std::vector<LeechInt> Projected(int k, const std::array<int, 24>& v, Keep keep) {
  std::vector<LeechInt> out;
  for (const LeechInt& x : LeechMinimal()) {
    if (!keep(x)) continue;
    LeechInt y;
    for (std::size_t i = 0; i < 24; ++i) y[i] = static_cast<std::int8_t>(k * x[i] - v[i]);
    out.push_back(y);
  }
  return out;
}

// 2x - v for the minimal vectors x at x.v = 16, v = (4, 4, 0^22) (squared
// norm 96).
std::vector<LeechInt> Leech4600() { return Projected(2, {4, 4}, OnFirstPlane); }

// 3x - v - w for x.v = x.w = 16 (squared norm 192), in the orthogonal
// complement of v and w = (4, 0, 4, 0^21).
std::vector<LeechInt> Leech891() {
  return Projected(3, {8, 4, 4},
                   [](const LeechInt& x) { return OnFirstPlane(x) && OnSecondPlane(x); });
}

// 2x - v for the minimal vectors x at x.v = 24 (v = kNormSix; then v - x is
// minimal too): squared norm 80, orthogonal to v.
std::vector<LeechInt> Leech552() {
  return Projected(2, kNormSix, [](const LeechInt& x) {
    int dot = 0;
    for (std::size_t i = 0; i < 24; ++i) dot += x[i] * kNormSix[i];
    return dot == 24;
  });
}

// The minimal vectors vanishing on an octad, the 16 coordinates off it
// first (the last 8 entries are zero).
std::vector<LeechInt> Bw16Minimal() {
  const std::uint32_t octad = FirstOctad();
  std::vector<LeechInt> out;
  for (const LeechInt& x : LeechMinimal()) {
    bool zero = true;
    for (int i = 0; i < 24; ++i)
      if ((octad >> i & 1U) && x[static_cast<std::size_t>(i)] != 0) zero = false;
    if (!zero) continue;
    LeechInt y{};
    int k = 0;
    for (int i = 0; i < 24; ++i)
      if (!(octad >> i & 1U)) y[static_cast<std::size_t>(k++)] = x[static_cast<std::size_t>(i)];
    out.push_back(y);
  }
  return out;
}

// The integer points, one column each, as doubles.
Eigen::MatrixXd AsColumns(const std::vector<LeechInt>& arrays, int length) {
  Eigen::MatrixXd z(length, static_cast<Eigen::Index>(arrays.size()));
  for (std::size_t k = 0; k < arrays.size(); ++k)
    for (int i = 0; i < length; ++i)
      z(i, static_cast<Eigen::Index>(k)) =
          static_cast<double>(arrays[k][static_cast<std::size_t>(i)]);
  return z;
}

// The integer points' coordinates in an orthonormal basis of their span
// (not yet normalised), one function per code.
Eigen::MatrixXd FirstCoordinates(const Eigen::MatrixXd& z, int dim) { return z.topRows(dim); }

Eigen::MatrixXd Leech4600Coordinates(const Eigen::MatrixXd& z, int /*dim*/) {
  // y_0 + y_1 = 0: the unit vector (e_0 - e_1)/sqrt 2, then e_2..e_23.
  Eigen::MatrixXd u(23, z.cols());
  u.row(0) = std::sqrt(2.0) * z.row(0);
  u.bottomRows(22) = z.bottomRows(22);
  return u;
}

Eigen::MatrixXd Leech891Coordinates(const Eigen::MatrixXd& z, int /*dim*/) {
  // y = (a, -a, -a, ...): the unit vector (1, -1, -1)/sqrt 3, then e_3..e_23.
  Eigen::MatrixXd u(22, z.cols());
  u.row(0) = std::sqrt(3.0) * z.row(0);
  u.bottomRows(21) = z.bottomRows(21);
  return u;
}

Eigen::MatrixXd Leech552Coordinates(const Eigen::MatrixXd& z, int /*dim*/) {
  Eigen::VectorXd v(24);
  for (int i = 0; i < 24; ++i) v[i] = kNormSix[static_cast<std::size_t>(i)];
  return HyperplaneCoordinates(v, z);
}

Eigen::MatrixXd K12Coordinates(const Eigen::MatrixXd& z, int /*dim*/) {
  // Each A2 triple (a, b, c), a + b + c = 0, in the orthonormal basis
  // (1, -1, 0)/sqrt 2, (1, 1, -2)/sqrt 6 of its plane.
  Eigen::MatrixXd u(12, z.cols());
  for (int i = 0; i < 6; ++i) {
    const auto a = z.row(3 * i).array(), b = z.row(3 * i + 1).array(), c = z.row(3 * i + 2).array();
    u.row(2 * i) = (a - b) / std::sqrt(2.0);
    u.row(2 * i + 1) = (a + b - 2 * c) / std::sqrt(6.0);
  }
  return u;
}

// One row per code: its description, how many integer coordinates its
// integer form has, its integer points and their orthonormal coordinates.
struct DesignCodeRow {
  DesignCodeSpec spec;
  int length;
  std::vector<LeechInt> (*integers)();
  Eigen::MatrixXd (*coordinates)(const Eigen::MatrixXd& z, int dim);
};

const std::vector<DesignCodeRow>& Rows() {
  static const std::vector<DesignCodeRow> rows = {
      {{"Leech-min", 24, 196560, 11, "the minimal vectors of Leech"},
       24,
       LeechMinimal,
       FirstCoordinates},
      {{"Leech-4600", 23, 4600, 7, "the Leech minimal vectors at 1/2 to one, projected"},
       24,
       Leech4600,
       Leech4600Coordinates},
      {{"Leech-891", 22, 891, 5,
        "the Leech minimal vectors at 1/2 to two at 60 degrees, projected"},
       24,
       Leech891,
       Leech891Coordinates},
      {{"Leech-552", 23, 552, 5,
        "the Leech minimal vectors at 3 to the norm-6 vector (5, 1^23)/sqrt 8, projected"},
       24,
       Leech552,
       Leech552Coordinates},
      {{"BW16-min", 16, 4320, 7, "the minimal vectors of BW16"}, 16, Bw16Minimal, FirstCoordinates},
      {{"K12-min", 12, 756, 5, "the minimal vectors of K12"}, 18, K12Minimal, K12Coordinates},
  };
  return rows;
}

const DesignCodeRow& RequireRow(const std::string& name) {
  std::string listed;
  for (const DesignCodeRow& row : Rows()) {
    if (name == row.spec.name) return row;
    listed += std::string(listed.empty() ? "" : ", ") + row.spec.name;
  }
  throw InvalidArgumentError("DesignCodeIntegerForm: name = \"" + name + "\" is none of " + listed);
}

}  // namespace

const std::vector<DesignCodeSpec>& DesignCodeSpecs() {
  static const std::vector<DesignCodeSpec> specs = [] {
    std::vector<DesignCodeSpec> out;
    for (const DesignCodeRow& row : Rows()) out.push_back(row.spec);
    return out;
  }();
  return specs;
}

const DesignCodeSpec* FindDesignCodeSpec(const std::string& name) {
  for (const DesignCodeSpec& spec : DesignCodeSpecs())
    if (name == spec.name) return &spec;
  return nullptr;
}

IntegerDesignCode DesignCodeIntegers(const std::string& name) {
  const DesignCodeRow& row = RequireRow(name);
  IntegerDesignCode code;
  code.name = name;
  code.dim = row.spec.dim;
  code.strength = row.spec.strength;
  const std::vector<LeechInt> arrays = row.integers();
  code.points.reserve(arrays.size());
  for (const LeechInt& x : arrays) code.points.emplace_back(x.begin(), x.begin() + row.length);
  if (name == "Leech-min") {
    // Sign changes on a Golay codeword map Leech onto itself; twelve
    // independent codewords generate them all.
    for (std::uint32_t c : GolayBasis()) {
      std::vector<int> s(24);
      for (int i = 0; i < 24; ++i) s[static_cast<std::size_t>(i)] = (c >> i & 1U) ? -1 : 1;
      code.sign_symmetries.push_back(s);
    }
  }
  return code;
}

Eigen::MatrixXd DesignCodePoints(const std::string& name) {
  const DesignCodeRow& row = RequireRow(name);
  Eigen::MatrixXd p = row.coordinates(AsColumns(row.integers(), row.length), row.spec.dim);
  p.colwise().normalize();
  return p;
}

Eigen::MatrixXd HyperplaneCoordinates(const Eigen::VectorXd& normal,
                                      const Eigen::MatrixXd& points) {
  const Eigen::Index m = normal.size();
  Eigen::VectorXd w = normal / normal.norm();
  w[m - 1] -= 1.0;
  // normal along e_m already: the hyperplane is the first m - 1 coordinates.
  if (w.squaredNorm() == 0.0) return points.topRows(m - 1);
  const Eigen::MatrixXd h =
      Eigen::MatrixXd::Identity(m, m) - 2.0 * w * w.transpose() / w.squaredNorm();
  return (h * points).topRows(m - 1);
}

Eigen::VectorXd DesignCodeHole(const std::string& name, const Eigen::MatrixXd& points) {
  const auto n = points.rows();
  if (name == "Leech-min") {
    for (std::uint32_t c : GolayCodewords()) {
      if (__builtin_popcount(c) != 12) continue;
      Eigen::VectorXd d(24);
      for (int i = 0; i < 24; ++i) d[i] = (c >> i & 1U) ? 1.0 : 0.0;
      return d.normalized();
    }
  }
  // The best of 256 fixed pseudo-random directions, then a subgradient
  // descent of h(w) = max_u u.w on the sphere with geometrically shrinking
  // steps; the best point seen.
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> normal;
  auto h_of = [&](const Eigen::VectorXd& w, Eigen::Index* arg) {
    return (points.transpose() * w).maxCoeff(arg);
  };
  Eigen::VectorXd best(n);
  double best_h = 2.0;
  Eigen::Index arg = 0;
  for (int s = 0; s < 256; ++s) {
    Eigen::VectorXd w(n);
    for (Eigen::Index i = 0; i < n; ++i) w[i] = normal(rng);
    w.normalize();
    const double h = h_of(w, &arg);
    if (h < best_h) {
      best_h = h;
      best = w;
    }
  }
  Eigen::VectorXd w = best;
  double step = 0.05;
  for (int it = 0; it < 400; ++it) {
    const double h = h_of(w, &arg);
    if (h < best_h) {
      best_h = h;
      best = w;
    }
    w = (w - step * points.col(arg)).normalized();
    step *= 0.99;
  }
  return best;
}

}  // namespace internal
}  // namespace spherecover
