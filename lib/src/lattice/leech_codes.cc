// Copyright 2026 The spherecover Authors.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "lattice/decoders_internal.h"
#include "leech_codes_internal.h"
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

constexpr std::array<const char*, 6> kDesignCodeNames = {"Leech-min", "Leech-4600", "Leech-891",
                                                         "Leech-552", "BW16-min",   "K12-min"};

void RequireName(const std::string& name) {
  std::string listed;
  for (const char* known : kDesignCodeNames) {
    if (name == known) return;
    listed += std::string(listed.empty() ? "" : ", ") + known;
  }
  throw InvalidArgumentError("DesignCodeIntegerForm: name = \"" + name + "\" is none of " + listed);
}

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

// The integer points of the code `name` as arrays of 24 (for BW16-min the
// last 8 entries are zero: the 16 coordinates off the octad come first),
// with the dimension of their span and the strength the library uses.
std::vector<LeechInt> LeechCodeArrays(const std::string& name, int* dim, int* strength) {
  RequireName(name);
  if (name == "K12-min") {
    *dim = 12;
    *strength = 5;
    return K12Minimal();
  }
  std::vector<LeechInt> all = LeechMinimal();
  if (name == "Leech-min") {
    *dim = 24;
    *strength = 11;
    return all;
  }
  std::vector<LeechInt> out;
  if (name == "Leech-4600") {
    // 2x - v for the minimal vectors x at x.v = 16: the projection onto v's
    // orthogonal complement, doubled to integers (squared norm 96).
    *dim = 23;
    *strength = 7;
    for (const LeechInt& x : all) {
      if (!OnFirstPlane(x)) continue;
      LeechInt y = x;
      for (auto& e : y) e *= 2;
      y[0] -= 4;
      y[1] -= 4;
      out.push_back(y);
    }
  } else if (name == "Leech-891") {
    // 3x - v - w for x.v = x.w = 16 (squared norm 192), in the orthogonal
    // complement of v and w.
    *dim = 22;
    *strength = 5;
    for (const LeechInt& x : all) {
      if (!OnFirstPlane(x) || !OnSecondPlane(x)) continue;
      LeechInt y = x;
      for (auto& e : y) e *= 3;
      y[0] -= 8;
      y[1] -= 4;
      y[2] -= 4;
      out.push_back(y);
    }
  } else if (name == "Leech-552") {
    // 2x - v for the minimal vectors x at x.v = 24 (v = kNormSix; then v - x
    // is minimal too): squared norm 80, orthogonal to v.
    *dim = 23;
    *strength = 5;
    for (const LeechInt& x : all) {
      int dot = 0;
      for (std::size_t i = 0; i < 24; ++i) dot += x[i] * kNormSix[i];
      if (dot != 24) continue;
      LeechInt y;
      for (std::size_t i = 0; i < 24; ++i) y[i] = static_cast<std::int8_t>(2 * x[i] - kNormSix[i]);
      out.push_back(y);
    }
  } else {  // "BW16-min": the minimal vectors vanishing on an octad
    *dim = 16;
    *strength = 7;
    const std::uint32_t octad = FirstOctad();
    for (const LeechInt& x : all) {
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
  }
  return out;
}

}  // namespace

IntegerDesignCode LeechDesignCode(const std::string& name) {
  IntegerDesignCode code;
  code.name = name;
  const std::vector<LeechInt> arrays = LeechCodeArrays(name, &code.dim, &code.strength);
  const std::size_t length = name == "BW16-min" ? 16 : name == "K12-min" ? 18 : 24;
  code.points.reserve(arrays.size());
  for (const LeechInt& x : arrays) code.points.emplace_back(x.begin(), x.begin() + length);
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

Eigen::MatrixXd LeechDesignCodePoints(const std::string& name) {
  int dim = 0, strength = 0;
  const std::vector<LeechInt> arrays = LeechCodeArrays(name, &dim, &strength);
  Eigen::MatrixXd p(dim, static_cast<Eigen::Index>(arrays.size()));
  // For Leech-552: the Householder reflection taking v/|v| to e_23 maps v's
  // orthogonal complement onto the first 23 coordinates.
  Eigen::VectorXd h(24);
  for (int i = 0; i < 24; ++i) h[i] = kNormSix[static_cast<std::size_t>(i)];
  h /= h.norm();
  h[23] -= 1.0;
  h /= h.norm();
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    const LeechInt& y = arrays[k];
    auto u = p.col(static_cast<Eigen::Index>(k));
    if (name == "Leech-4600") {
      // y_0 + y_1 = 0: the unit vector (e_0 - e_1)/sqrt 2, then e_2..e_23.
      u[0] = std::sqrt(2.0) * static_cast<double>(y[0]);
      for (int i = 2; i < 24; ++i) u[i - 1] = static_cast<double>(y[static_cast<std::size_t>(i)]);
    } else if (name == "Leech-891") {
      // y = (a, -a, -a, ...): the unit vector (1, -1, -1)/sqrt 3, then e_3..e_23.
      u[0] = std::sqrt(3.0) * static_cast<double>(y[0]);
      for (int i = 3; i < 24; ++i) u[i - 2] = static_cast<double>(y[static_cast<std::size_t>(i)]);
    } else if (name == "Leech-552") {
      Eigen::VectorXd z(24);
      for (int i = 0; i < 24; ++i) z[i] = static_cast<double>(y[static_cast<std::size_t>(i)]);
      z -= 2.0 * h.dot(z) * h;
      u = z.head(23);
    } else if (name == "K12-min") {
      // Each A2 triple (a, b, c), a + b + c = 0, in the orthonormal basis
      // (1, -1, 0)/sqrt 2, (1, 1, -2)/sqrt 6 of its plane.
      for (int i = 0; i < 6; ++i) {
        const double a = y[static_cast<std::size_t>(3 * i)];
        const double b = y[static_cast<std::size_t>(3 * i + 1)];
        const double c = y[static_cast<std::size_t>(3 * i + 2)];
        u[2 * i] = (a - b) / std::sqrt(2.0);
        u[2 * i + 1] = (a + b - 2 * c) / std::sqrt(6.0);
      }
    } else {
      for (int i = 0; i < dim; ++i) u[i] = static_cast<double>(y[static_cast<std::size_t>(i)]);
    }
    u.normalize();
  }
  return p;
}

Eigen::VectorXd LeechDesignCodeHole(const std::string& name, const Eigen::MatrixXd& points) {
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
