// Copyright 2026 The spherecover Authors.
//
// Each lattice is built from generators that transcribe its definition in
// SPLAG (Conway & Sloane, Sphere Packings, Lattices and Groups, 3rd ed.,
// ch. 4 and ch. 6); BasisOfSpan turns them into a basis exactly.
#include "spherecover/lattice/constructions.h"

#include <algorithm>
#include <sstream>

#include "core/mpq_matrix_internal.h"
#include "lattice/decoders_internal.h"
#include "lattice/exact_basis_internal.h"
#include "spherecover/core/error.h"

namespace spherecover {
namespace {

using internal::MpqMat;
using internal::NaturalBasis;

void RequireDim(const char* what, int n, int lo, int hi = 1 << 20) {
  if (n < lo || n > hi) {
    std::ostringstream os;
    os << what << ": dimension n = " << n << " is not supported (need " << lo << " <= n";
    if (hi < (1 << 20)) os << " <= " << hi;
    os << ")";
    throw InvalidArgumentError(os.str());
  }
}

MpqMat Zeros(int rows, int cols) { return MpqMat(rows, std::vector<mpq_class>(cols, 0)); }

// Generators as columns, from a list of vectors.
MpqMat Columns(const std::vector<std::vector<mpq_class>>& vectors) {
  const int m = static_cast<int>(vectors[0].size());
  MpqMat c = Zeros(m, static_cast<int>(vectors.size()));
  for (std::size_t j = 0; j < vectors.size(); ++j)
    for (int i = 0; i < m; ++i) c[i][j] = vectors[j][i];
  return c;
}

std::vector<mpq_class> Unit(int m, int i, int value = 1) {
  std::vector<mpq_class> v(m, 0);
  v[i] = value;
  return v;
}

NaturalBasis Natural(const std::vector<std::vector<mpq_class>>& generators, mpq_class scale = 1) {
  return NaturalBasis{internal::BasisOfSpan(Columns(generators)), scale};
}

// Z^n: the unit vectors.
NaturalBasis NaturalZn(int n) {
  std::vector<std::vector<mpq_class>> g;
  for (int i = 0; i < n; ++i) g.push_back(Unit(n, i));
  return Natural(g);
}

// A_n: the roots e_i - e_{i+1} of R^{n+1} span {x in Z^{n+1}: sum x = 0}.
NaturalBasis NaturalAn(int n) {
  std::vector<std::vector<mpq_class>> g;
  for (int i = 0; i < n; ++i) {
    auto v = Unit(n + 1, i);
    v[i + 1] = -1;
    g.push_back(v);
  }
  return Natural(g);
}

// D_n: the roots +-e_i +- e_j span {x in Z^n : sum x even}.
std::vector<std::vector<mpq_class>> DnGenerators(int n) {
  std::vector<std::vector<mpq_class>> g;
  for (int i = 0; i + 1 < n; ++i) {
    auto v = Unit(n, i);
    v[i + 1] = -1;
    g.push_back(v);
    auto w = Unit(n, i);
    w[i + 1] = 1;
    g.push_back(w);
  }
  return g;
}

std::vector<mpq_class> Halves(int n) { return std::vector<mpq_class>(n, mpq_class(1, 2)); }

// Gram matrix (scale * B'B) of a natural basis, exact.
MpqMat GramOf(const NaturalBasis& nb) {
  const int m = static_cast<int>(nb.basis.size()), n = static_cast<int>(nb.basis[0].size());
  MpqMat g = Zeros(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      for (int r = 0; r < m; ++r) g[i][j] += nb.basis[r][i] * nb.basis[r][j];
      g[i][j] *= nb.scale;
    }
  return g;
}

// The dual basis b*_j = sum_i (G^-1)_ij b_i, in the same coordinates.
NaturalBasis Dual(const NaturalBasis& nb) {
  const MpqMat ginv = internal::InverseMpq(GramOf(nb));
  const int m = static_cast<int>(nb.basis.size()), n = static_cast<int>(nb.basis[0].size());
  NaturalBasis d{Zeros(m, n), nb.scale};
  // Actual vectors are sqrt(s) X with G = s X'X; the dual basis sqrt(s) X G^-1
  // then has <b*_j, b_i> = (G^-1 s X'X)_ji = delta_ij.
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) d.basis[r][j] += nb.basis[r][i] * ginv[i][j];
  return d;
}

Lattice Finish(const std::string& name, const NaturalBasis& nb, LatticeFamily family,
               const std::string& construction, std::vector<std::string> aliases = {}) {
  Lattice l = internal::MakeLatticeFromBasis(name, nb.basis, nb.scale, family);
  l.set_construction(construction);
  l.set_aliases(std::move(aliases));
  return l;
}

NaturalBasis NaturalE8() {
  auto g = DnGenerators(8);
  g.push_back(Halves(8));
  return Natural(g);
}

std::vector<std::vector<mpq_class>> LeechGenerators() {
  std::vector<std::vector<mpq_class>> g;
  // 2c for an F2-basis c of the Golay code (x = 0 in 0 + 2c + 4x).
  for (std::uint32_t w : internal::GolayBasis()) {
    std::vector<mpq_class> v(24, 0);
    for (int i = 0; i < 24; ++i)
      if (w >> i & 1U) v[i] = 2;
    g.push_back(v);
  }
  // 4(e_0 +- e_j): the 4x part with sum x even.
  for (int j = 1; j < 24; ++j) {
    auto v = Unit(24, 0, 4);
    v[j] = 4;
    g.push_back(v);
    auto w = Unit(24, 0, 4);
    w[j] = -4;
    g.push_back(w);
  }
  // 1 + 2c + 4y with c = 0, y = -e_0 (sum y odd): (-3, 1^23).
  std::vector<mpq_class> odd(24, 1);
  odd[0] = -3;
  g.push_back(odd);
  return g;
}

NaturalBasis NaturalLeech() { return Natural(LeechGenerators(), mpq_class(1, 8)); }

// Minimal vectors of Leech in Z^24 coordinates (before the 1/sqrt 8):
// v = (4, 4, 0^22) and w = (-4, 0, 4, 0^21), with <v,w>/8 = -2: an A2 pair.
std::vector<mpq_class> LeechV() {
  auto v = Unit(24, 0, 4);
  v[1] = 4;
  return v;
}
std::vector<mpq_class> LeechW() {
  auto w = Unit(24, 0, -4);
  w[2] = 4;
  return w;
}

NaturalBasis NaturalOfSection(const NaturalBasis& nb,
                              const std::vector<std::vector<mpq_class>>& w) {
  return internal::SectionBasis(nb, w);
}

}  // namespace

// One Golay code for the whole library: the MOG/hexacode construction that
// the Leech decoder is written for, so that MakeLeech() decodes without a
// coordinate permutation.
const std::vector<std::uint32_t>& GolayCodewords() { return internal::GolayCodewords(); }

Lattice MakeZn(int n) {
  RequireDim("Z^n", n, 1);
  return Finish("Z" + std::to_string(n), NaturalZn(n), LatticeFamily::kZn,
                "Z^n: the unit vectors of R^n");
}

Lattice MakeAn(int n) {
  RequireDim("A_n", n, 1);
  return Finish(
      "A" + std::to_string(n), NaturalAn(n), LatticeFamily::kAn,
      "A_n: span of the roots e_i - e_{i+1} in R^{n+1} (SPLAG ch. 4 sec. 6.1)",
      n == 2 ? std::vector<std::string>{"hexagonal-packing"} : std::vector<std::string>{});
}

Lattice MakeAnStar(int n) {
  RequireDim("A_n*", n, 1);
  std::vector<std::string> aliases;
  if (n == 2) aliases = {"hexagonal"};
  if (n == 3) aliases = {"bcc"};
  return Finish("A" + std::to_string(n) + "*", Dual(NaturalAn(n)), LatticeFamily::kAnStar,
                "A_n*: exact dual of A_n in the hyperplane sum x = 0 (SPLAG ch. 4 sec. 6.6)",
                aliases);
}

Lattice MakeDn(int n) {
  RequireDim("D_n", n, 2);
  return Finish("D" + std::to_string(n), Natural(DnGenerators(n)), LatticeFamily::kDn,
                "D_n: span of the roots +-e_i +- e_j of Z^n (SPLAG ch. 4 sec. 7.1)",
                n == 3 ? std::vector<std::string>{"fcc"} : std::vector<std::string>{});
}

Lattice MakeDnStar(int n) {
  RequireDim("D_n*", n, 2);
  auto g = DnGenerators(n);
  for (int i = 0; i < n; ++i) g.push_back(Unit(n, i));
  g.push_back(Halves(n));
  return Finish("D" + std::to_string(n) + "*", Natural(g), LatticeFamily::kDnStar,
                "D_n*: Z^n together with (1/2)^n (SPLAG ch. 4 sec. 7.4)");
}

Lattice MakeE8() {
  return Finish("E8", NaturalE8(), LatticeFamily::kE8,
                "E8: D8 together with (1/2)^8 (SPLAG ch. 4 sec. 8.1)", {"Gosset"});
}

Lattice MakeE7() {
  // E7 = the vectors of E8 orthogonal to one root (SPLAG ch. 4 sec. 8.3).
  return Finish("E7", NaturalOfSection(NaturalE8(), {Halves(8)}), LatticeFamily::kGeneric,
                "E7: the vectors of E8 orthogonal to the root (1/2)^8 (SPLAG ch. 4 sec. 8.3)");
}

Lattice MakeE7Star() {
  return Finish("E7*", Dual(NaturalOfSection(NaturalE8(), {Halves(8)})), LatticeFamily::kGeneric,
                "E7*: exact dual of E7");
}

NaturalBasis NaturalE6() {
  // Orthogonal to the A2 spanned by two roots with inner product -1:
  // r1 = (1/2)^8 and r2 = -e_0 - e_1.
  std::vector<mpq_class> r2(8, 0);
  r2[0] = -1;
  r2[1] = -1;
  return NaturalOfSection(NaturalE8(), {Halves(8), r2});
}

Lattice MakeE6() {
  return Finish("E6", NaturalE6(), LatticeFamily::kGeneric,
                "E6: the vectors of E8 orthogonal to an A2 of roots (SPLAG ch. 4 sec. 8.2)");
}

Lattice MakeE6Star() {
  return Finish("E6*", Dual(NaturalE6()), LatticeFamily::kGeneric, "E6*: exact dual of E6");
}

Lattice MakeLeech() {
  return Finish("Leech", NaturalLeech(), LatticeFamily::kLeech,
                "Leech: (1/sqrt 8)(0 + 2c + 4x) and (1/sqrt 8)(1 + 2c + 4y), c in the extended "
                "Golay code, sum x even, sum y odd (SPLAG ch. 4 sec. 11)",
                {"Lambda24"});
}

Lattice MakeLambda23() {
  return Finish("Lambda23", NaturalOfSection(NaturalLeech(), {LeechV()}), LatticeFamily::kGeneric,
                "Lambda23: Leech vectors orthogonal to the minimal vector (4,4,0^22)/sqrt8 "
                "(SPLAG ch. 6 sec. 4)");
}

Lattice MakeLambda22() {
  return Finish("Lambda22", NaturalOfSection(NaturalLeech(), {LeechV(), LeechW()}),
                LatticeFamily::kGeneric,
                "Lambda22: Leech vectors orthogonal to the A2 pair (4,4,0^22)/sqrt8, "
                "(-4,0,4,0^21)/sqrt8 (SPLAG ch. 6 sec. 4)");
}

Lattice MakeLambda23Star() {
  return Finish("Lambda23*", Dual(NaturalOfSection(NaturalLeech(), {LeechV()})),
                LatticeFamily::kGeneric, "Lambda23*: exact dual of Lambda23");
}

Lattice MakeLambda22Star() {
  return Finish("Lambda22*", Dual(NaturalOfSection(NaturalLeech(), {LeechV(), LeechW()})),
                LatticeFamily::kGeneric, "Lambda22*: exact dual of Lambda22");
}

Lattice MakeCoxeter(int n, int r) {
  RequireDim("A_n^r", n, 1);
  if (r < 1 || (n + 1) % r != 0) {
    std::ostringstream os;
    os << "A_n^r: r = " << r << " must divide n + 1 = " << n + 1;
    throw InvalidArgumentError(os.str());
  }
  const int s = (n + 1) / r;
  // Glue vector [s] of A_n*: s coordinates (n+1-s)/(n+1), then n+1-s
  // coordinates -s/(n+1) (SPLAG ch. 4 eq. (52)).
  std::vector<std::vector<mpq_class>> g;
  for (int i = 0; i < n; ++i) {
    auto v = Unit(n + 1, i);
    v[i + 1] = -1;
    g.push_back(v);
  }
  std::vector<mpq_class> glue(n + 1);
  for (int i = 0; i <= n; ++i) glue[i] = i < s ? mpq_class(n + 1 - s, n + 1) : mpq_class(-s, n + 1);
  for (auto& q : glue) q.canonicalize();
  g.push_back(glue);
  const LatticeFamily family =
      r == 1 ? LatticeFamily::kAn : (r == n + 1 ? LatticeFamily::kAnStar : LatticeFamily::kGeneric);
  std::ostringstream c;
  c << "Coxeter A_n^r: A_" << n << " with the glue vector [" << s << "], " << r
    << " cosets (SPLAG ch. 4 sec. 6.6)";
  return Finish("A" + std::to_string(n) + "^" + std::to_string(r), Natural(g), family, c.str());
}

}  // namespace spherecover
