// Copyright 2026 The spherecover Authors.
#include <Eigen/Core>
#include <algorithm>
#include <sstream>

#include "lattice/exact_basis_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {
namespace internal {
namespace {

mpz_class CommonDenominator(const MpqMat& m) {
  mpz_class d = 1;
  for (const auto& row : m)
    for (const auto& q : row) mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), q.get_den().get_mpz_t());
  return d;
}

// Column operation on the pair (p, j) of y: replaces them by
// (u y_p + v y_j, -(b/g) y_p + (a/g) y_j), which has determinant 1, and
// leaves y(row, j) == 0.
void GcdColumns(MpzMat& y, int row, int p, int j, MpzMat* track) {
  const mpz_class a = y[row][p], b = y[row][j];
  mpz_class g, u, v;
  mpz_gcdext(g.get_mpz_t(), u.get_mpz_t(), v.get_mpz_t(), a.get_mpz_t(), b.get_mpz_t());
  const mpz_class ag = a / g, bg = b / g;
  auto apply = [&](MpzMat& m) {
    for (auto& r : m) {
      const mpz_class xp = r[p], xj = r[j];
      r[p] = u * xp + v * xj;
      r[j] = -bg * xp + ag * xj;
    }
  };
  apply(y);
  if (track) apply(*track);
}

}  // namespace

MpqMat BasisOfSpan(const MpqMat& columns) {
  const int m = static_cast<int>(columns.size());
  const int k = m ? static_cast<int>(columns[0].size()) : 0;
  const mpz_class d = CommonDenominator(columns);
  MpzMat y(m, std::vector<mpz_class>(k));
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < k; ++j) {
      const mpq_class q = columns[i][j] * d;
      y[i][j] = q.get_num();
    }
  int p = 0;
  for (int row = 0; row < m && p < k; ++row) {
    for (int j = p + 1; j < k; ++j)
      if (y[row][j] != 0) GcdColumns(y, row, p, j, nullptr);
    if (y[row][p] == 0) continue;
    if (y[row][p] < 0)
      for (auto& r : y) r[p] = -r[p];
    // Hermite reduction of earlier pivot columns keeps entries bounded.
    for (int j = 0; j < p; ++j) {
      mpz_class q;
      mpz_fdiv_q(q.get_mpz_t(), y[row][j].get_mpz_t(), y[row][p].get_mpz_t());
      if (q != 0)
        for (auto& r : y) r[j] -= q * r[p];
    }
    ++p;
  }
  MpqMat basis(m, std::vector<mpq_class>(p));
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < p; ++j) {
      basis[i][j] = mpq_class(y[i][j], d);
      basis[i][j].canonicalize();
    }
  return basis;
}

MpzMat IntegerKernel(const MpzMat& forms) {
  const int k = static_cast<int>(forms.size());
  const int n = k ? static_cast<int>(forms[0].size()) : 0;
  MpzMat a = forms;
  MpzMat u(n, std::vector<mpz_class>(n, 0));
  for (int i = 0; i < n; ++i) u[i][i] = 1;
  for (int row = 0; row < k; ++row) {
    for (int j = row + 1; j < n; ++j)
      if (a[row][j] != 0) GcdColumns(a, row, row, j, &u);
    if (a[row][row] == 0) throw InvalidArgumentError("IntegerKernel: forms are not independent");
  }
  MpzMat ker(n, std::vector<mpz_class>(n - k));
  for (int i = 0; i < n; ++i)
    for (int j = k; j < n; ++j) ker[i][j - k] = u[i][j];
  return ker;
}

Lattice MakeLatticeFromBasis(const std::string& name, const MpqMat& basis, const mpq_class& scale,
                             LatticeFamily family, bool reduce) {
  const int m = static_cast<int>(basis.size());
  const int n = static_cast<int>(basis[0].size());
  auto gram_of = [&](const MpqMat& b) {
    MpqMat g(n, std::vector<mpq_class>(n, 0));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        mpq_class s = 0;
        for (int r = 0; r < m; ++r) s += b[r][i] * b[r][j];
        g[i][j] = scale * s;
      }
    return g;
  };
  MpqMat b = basis;
  if (reduce) {
    const MpqMat g = gram_of(b);
    Eigen::MatrixXd gd(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) gd(i, j) = g[i][j].get_d();
    const IntMatrix u = LllReduce(gd);
    MpqMat nb(m, std::vector<mpq_class>(n, 0));
    for (int r = 0; r < m; ++r)
      for (int j = 0; j < n; ++j) {
        mpq_class s = 0;
        for (int i = 0; i < n; ++i)
          if (u(i, j) != 0) s += b[r][i] * mpq_class(static_cast<long>(u(i, j)));
        nb[r][j] = s;
      }
    b = std::move(nb);
  }
  const MpqMat g = gram_of(b);
  RationalMatrix gram(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (!g[i][j].get_num().fits_slong_p() || !g[i][j].get_den().fits_slong_p()) {
        throw OverflowError("lattice '" + name + "': Gram entry does not fit in 64 bits");
      }
      gram(i, j) = Rational(g[i][j].get_num().get_si(), g[i][j].get_den().get_si());
    }
  Lattice lattice(name, gram);
  Eigen::MatrixXd natural(m, n);
  const double root = std::sqrt(scale.get_d());
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < n; ++j) natural(r, j) = root * b[r][j].get_d();
  lattice.set_natural_embedding(family, natural);
  return lattice;
}

NaturalBasis SectionBasis(const NaturalBasis& lattice,
                          const std::vector<std::vector<mpq_class>>& w) {
  const int m = static_cast<int>(lattice.basis.size());
  const int n = static_cast<int>(lattice.basis[0].size());
  // The forms c -> <B c, w_j> on coefficient space, scaled to integers.
  MpqMat forms_q(w.size(), std::vector<mpq_class>(n, 0));
  for (std::size_t j = 0; j < w.size(); ++j)
    for (int c = 0; c < n; ++c)
      for (int r = 0; r < m; ++r) forms_q[j][c] += lattice.basis[r][c] * w[j][r];
  MpzMat forms(w.size(), std::vector<mpz_class>(n));
  for (std::size_t j = 0; j < w.size(); ++j) {
    mpz_class d = 1;
    for (const auto& q : forms_q[j]) mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), q.get_den().get_mpz_t());
    for (int c = 0; c < n; ++c) {
      const mpq_class q = forms_q[j][c] * d;
      forms[j][c] = q.get_num();
    }
  }
  const MpzMat ker = IntegerKernel(forms);
  const int nk = static_cast<int>(ker[0].size());
  MpqMat basis(m, std::vector<mpq_class>(nk, 0));
  for (int r = 0; r < m; ++r)
    for (int j = 0; j < nk; ++j)
      for (int c = 0; c < n; ++c)
        if (ker[c][j] != 0) basis[r][j] += lattice.basis[r][c] * mpq_class(ker[c][j]);
  return NaturalBasis{std::move(basis), lattice.scale};
}

}  // namespace internal
}  // namespace spherecover
