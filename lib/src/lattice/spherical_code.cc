// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/spherical_code.h"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/mpq_matrix_internal.h"
#include "design_codes_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/core/rational.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/spherical_design.h"
#include "voronoi_internal.h"

namespace spherecover {
namespace {

void CheckDim(const char* what, int dim, int min_dim) {
  if (dim < min_dim || dim > 24) {
    std::ostringstream os;
    os << what << ": dim = " << dim << " must be in " << min_dim << "..24";
    throw InvalidArgumentError(os.str());
  }
}

// cos theta of a closed form, lowered by 16 ulps of 1 so that it stays a
// lower bound for the points as stored (each rounded by about 1e-16).
double RoundedDown(double cos_angle) {
  return cos_angle - 16 * std::numeric_limits<double>::epsilon();
}

std::string ClosedForm(const char* which) {
  return std::string("closed form (docs/theory.md, \"Spherical codes\": ") + which + ")";
}

// True when every row's negation is also a row (a code closed under -x).
bool CentrallySymmetric(const std::vector<std::vector<mpz_class>>& a) {
  std::vector<std::vector<mpz_class>> sorted = a, negated = a;
  for (auto& row : negated)
    for (auto& v : row) v = -v;
  std::sort(sorted.begin(), sorted.end());
  std::sort(negated.begin(), negated.end());
  return sorted == negated;
}

mpq_class SquaredNorm(const std::vector<mpq_class>& y) {
  mpq_class s = 0;
  for (const mpq_class& v : y) s += v * v;
  return s;
}

// The descriptions of the codes, one function per family: the single
// source of a code's name, size, angle and certificate, so that a plan made
// from descriptions and a cover built from the points agree bit for bit.
SphericalCodeDescription Describe(const char* name, int dim, std::int64_t size, double cos_angle,
                                  std::string certificate) {
  SphericalCodeDescription d;
  d.name = name;
  d.dim = dim;
  d.size = size;
  d.cos_angle = cos_angle;
  d.certificate = std::move(certificate);
  return d;
}

SphericalCodeDescription SimplexDescription(int n) {
  return Describe("simplex", n, n + 1LL, RoundedDown(1.0 / n),
                  ClosedForm("the regular simplex, cos theta = 1/n"));
}

SphericalCodeDescription CrossPolytopeDescription(int n) {
  return Describe("cross-polytope", n, 2LL * n,
                  RoundedDown(1.0 / std::sqrt(static_cast<double>(n))),
                  ClosedForm("the cross-polytope, cos theta = 1/sqrt(n)"));
}

SphericalCodeDescription DnRootDescription(int n) {
  const double s = 1.0 / std::sqrt(2.0);
  SphericalCodeDescription d =
      Describe("", n, 2LL * n * (n - 1),
               RoundedDown(std::min(1.0, 2.0 / std::sqrt(static_cast<double>(n))) * s),
               ClosedForm("the roots of D_n, cos theta = min(1, 2/sqrt(n))/sqrt(2)"));
  d.name = "D" + std::to_string(n) + "-roots";
  return d;
}

SphericalCodeDescription E8RootDescription() {
  // The exact enumeration (ExactCoveringCosSquared(E8RootsDoubled()), 1.1 s)
  // gives 1/2 too; the tests run it.
  return Describe(
      "E8-roots", 8, 240, RoundedDown(1.0 / std::sqrt(2.0)),
      ClosedForm("the roots of E8, the facets of Gosset's 4_21, cos theta = 1/sqrt(2)"));
}

// A code whose cos^2 theta = num/den is exact: the enumeration of the
// `facets` facets of its hull in rational arithmetic (ExactCoveringCosSquared
// with the lattice's Gram matrix; the tests rerun it).
SphericalCodeDescription Enumerated(const char* name, int dim, std::int64_t size, int num, int den,
                                    int facets, const char* hull, const char* lattice) {
  std::ostringstream os;
  os << "exact: the " << facets << " facets of the hull of " << hull
     << " enumerated (rational arithmetic, " << lattice << "'s Gram matrix), cos^2 = " << num << "/"
     << den;
  return Describe(name, dim, size, RoundedDown(std::sqrt(static_cast<double>(num) / den)),
                  os.str());
}

// The roots of E6 and E7, and the minimal vectors of E6* and E7* (whose Gram
// matrices times 3 and 2 are integer).
SphericalCodeDescription E6RootDescription() {
  return Enumerated("E6-roots", 6, 72, 3, 8, 54, "E6's roots", "E6");
}
SphericalCodeDescription E7RootDescription() {
  return Enumerated("E7-roots", 7, 126, 1, 3, 632, "E7's roots", "E7");
}
SphericalCodeDescription E6StarDescription() {
  return Enumerated("E6*-min", 6, 54, 3, 8, 72, "E6*'s minimal vectors", "E6*");
}
SphericalCodeDescription E7StarDescription() {
  return Enumerated("E7*-min", 7, 56, 1, 3, 702, "E7*'s minimal vectors (Gosset's 3_21)", "E7*");
}

// The design codes (design_codes_internal.h): cos theta is the design bound
// of their dimension and strength (DesignCoveringCos; the strengths are
// rechecked exactly by the tests with SphericalDesignStrength).
SphericalCodeDescription DesignDescription(const internal::DesignCodeSpec& spec) {
  const DesignCoveringBound b = DesignCoveringCos(spec.dim, spec.strength);
  std::ostringstream os;
  os.precision(9);
  os << "design bound: " << spec.what << ", a spherical " << spec.strength
     << "-design, and every such design of S^" << spec.dim - 1
     << " has cos theta >= " << b.cos_angle
     << " (Fazekas-Levenshtein; the polynomial bound in rational arithmetic, docs/theory.md)";
  SphericalCodeDescription d =
      Describe(spec.name, spec.dim, spec.size, RoundedDown(b.cos_angle), os.str());
  d.angle_is_bound = true;
  return d;
}

SphericalCode Unbuilt(const SphericalCodeDescription& d);

SphericalCode DesignCode(const SphericalCodeDescription& description) {
  SphericalCode code = Unbuilt(description);
  code.points = internal::DesignCodePoints(description.name);
  code.deep_hole = internal::DesignCodeHole(description.name, code.points);
  return code;
}

// The minimal vectors (+-) of `lattice` as points of its basis()
// coordinates, normalised, and a deep hole: the direction of a minimal
// vector of `dual` (whose Gram matrix is the exact inverse of the
// lattice's, so a coefficient vector d of the dual is the vector
// basis()^{-T} d of the lattice's coordinates).
SphericalCode MinimalVectorCode(const SphericalCodeDescription& description, const Lattice& lattice,
                                const Lattice& dual);

// A code with the description's name, angle and certificate and no points
// yet.
SphericalCode Unbuilt(const SphericalCodeDescription& d) {
  SphericalCode code;
  code.name = d.name;
  code.cos_angle = d.cos_angle;
  code.certificate = d.certificate;
  code.angle_is_bound = d.angle_is_bound;
  return code;
}

// Builds a code that CertifiedCodeDescriptions(dim, ...) lists as `name`.
SphericalCode BuildListed(int dim, const std::string& name) {
  if (name == "simplex") return MakeSimplexCode(dim);
  if (name == "cross-polytope") return MakeCrossPolytopeCode(dim);
  if (name == "E8-roots") return MakeE8RootCode();
  if (name == "E7-roots") return MakeE7RootCode();
  if (name == "E6-roots") return MakeE6RootCode();
  if (name == "E6*-min") return MakeE6StarCode();
  if (name == "E7*-min") return MakeE7StarCode();
  if (const internal::DesignCodeSpec* spec = internal::FindDesignCodeSpec(name))
    return DesignCode(DesignDescription(*spec));
  return MakeDnRootCode(dim);  // the only other family listed, "D<n>-roots"
}

}  // namespace

double SphericalCode::angle() const { return std::acos(std::min(1.0, std::max(-1.0, cos_angle))); }

double SphericalCodeDescription::angle() const {
  return std::acos(std::min(1.0, std::max(-1.0, cos_angle)));
}

SphericalCode MakeSimplexCode(int dim) {
  CheckDim("MakeSimplexCode", dim, 1);
  const int n = dim;
  // e_1..e_{n+1} minus their centroid lie in the hyperplane sum x = 0 of
  // R^{n+1}, in n orthonormal coordinates of it.
  Eigen::MatrixXd v = Eigen::MatrixXd::Identity(n + 1, n + 1);
  v.array() -= 1.0 / (n + 1);
  SphericalCode code = Unbuilt(SimplexDescription(n));
  code.points = internal::HyperplaneCoordinates(Eigen::VectorXd::Ones(n + 1), v);
  code.points.colwise().normalize();
  code.deep_hole = -code.points.col(0);
  return code;
}

SphericalCode MakeCrossPolytopeCode(int dim) {
  CheckDim("MakeCrossPolytopeCode", dim, 1);
  SphericalCode code = Unbuilt(CrossPolytopeDescription(dim));
  code.points.resize(dim, 2 * dim);
  code.points << Eigen::MatrixXd::Identity(dim, dim), -Eigen::MatrixXd::Identity(dim, dim);
  code.deep_hole = Eigen::VectorXd::Constant(dim, 1.0 / std::sqrt(static_cast<double>(dim)));
  return code;
}

SphericalCode MakeDnRootCode(int dim) {
  CheckDim("MakeDnRootCode", dim, 2);
  const int n = dim;
  SphericalCode code = Unbuilt(DnRootDescription(n));
  code.points.resize(n, 2 * n * (n - 1));
  int k = 0;
  const double s = 1.0 / std::sqrt(2.0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int si : {1, -1}) {
        for (int sj : {1, -1}) {
          code.points.col(k).setZero();
          code.points(i, k) = si * s;
          code.points(j, k) = sj * s;
          ++k;
        }
      }
    }
  }
  // e_1 (top-two sum 1) for n <= 4, the diagonal (2/sqrt(n)) from n = 4.
  code.deep_hole =
      n <= 4
          ? Eigen::VectorXd(Eigen::VectorXd::Unit(n, 0))
          : Eigen::VectorXd(Eigen::VectorXd::Constant(n, 1.0 / std::sqrt(static_cast<double>(n))));
  return code;
}

namespace {

// The points as GMP rows, checked to be of one length n >= 1 and nonzero.
std::vector<std::vector<mpz_class>> IntegerRows(
    const std::vector<std::vector<std::int64_t>>& points) {
  if (points.empty()) throw InvalidArgumentError("ExactCoveringCosSquared: no points");
  const std::size_t n = points[0].size();
  if (n < 1) throw InvalidArgumentError("ExactCoveringCosSquared: points of dimension 0");
  std::vector<std::vector<mpz_class>> a;
  a.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (points[k].size() != n) {
      std::ostringstream os;
      os << "ExactCoveringCosSquared: point " << k << " has " << points[k].size()
         << " coordinates, point 0 has " << n;
      throw InvalidArgumentError(os.str());
    }
    std::vector<mpz_class> row(n);
    bool zero = true;
    for (std::size_t i = 0; i < n; ++i) {
      row[i] = mpz_class(std::to_string(points[k][i]));
      zero = zero && row[i] == 0;
    }
    if (zero)
      throw InvalidArgumentError("ExactCoveringCosSquared: point " + std::to_string(k) +
                                 " is zero");
    a.push_back(std::move(row));
  }
  return a;
}

// Checks that every row has the norm `norm_of(row)` of row 0 and returns it.
template <typename NormOf>
mpq_class CommonNorm(const std::vector<std::vector<mpz_class>>& a, NormOf norm_of) {
  const mpq_class norm = norm_of(a[0]);
  for (std::size_t k = 1; k < a.size(); ++k) {
    const mpq_class sq = norm_of(a[k]);
    if (sq != norm) {
      throw InvalidArgumentError("ExactCoveringCosSquared: point " + std::to_string(k) +
                                 " has squared norm " + sq.get_str() + ", point 0 has " +
                                 norm.get_str() + " (a code's points are of one norm)");
    }
  }
  return norm;
}

// cos^2 theta of the code of the rows `a` (coefficients, of one norm
// `norm`), where dual_norm(y) is the squared norm of the linear form
// x -> y.x. The facet of conv(U) polar to the vertex y of {y : u.y <= 1} is
// {x : y.x = 1}, at distance 1/|y|_dual from the origin; for points of norm
// rho^2, cos theta = min over facets of (1/|y|_dual)/rho, so cos^2 theta =
// 1 / (rho^2 max |y|_dual^2).
template <typename DualNorm>
ExactCosSquared CoveringCosSquaredOfRows(const std::vector<std::vector<mpz_class>>& a,
                                         const mpq_class& norm, DualNorm dual_norm) {
  mpq_class largest = 0;
  std::int64_t facets = 0;
  const std::vector<mpz_class> ones(a.size(), mpz_class(1));
  try {
    // The lexicographic pivoting enumerates the vertices of a centrally
    // symmetric polar (a code closed under negation) much faster than the
    // double description (E8's 19440 in 0.x s against 4.6 s); it declines
    // other data, which then goes to cddlib.
    std::optional<internal::IntegerPoints> pivoted;
    if (CentrallySymmetric(a)) pivoted = internal::PolytopeVerticesByPivoting(a, ones);
    if (pivoted) {
      facets = static_cast<std::int64_t>(pivoted->size());
      std::vector<mpq_class> y(static_cast<std::size_t>(pivoted->dim));
      for (std::size_t k = 0; k < pivoted->size(); ++k) {
        for (int i = 0; i < pivoted->dim; ++i) {
          mpq_class v(mpz_class(std::to_string(pivoted->numerators[k * pivoted->dim + i])),
                      mpz_class(std::to_string(pivoted->denominators[k])));
          v.canonicalize();
          y[i] = v;
        }
        largest = std::max(largest, dual_norm(y));
      }
    } else {
      const std::vector<std::vector<mpq_class>> vertices = internal::PolytopeVertices(a, ones);
      facets = static_cast<std::int64_t>(vertices.size());
      for (const auto& y : vertices) largest = std::max(largest, dual_norm(y));
    }
  } catch (const std::runtime_error& e) {
    // An unbounded polar: the origin is not interior to the hull, so some
    // closed hemisphere holds no code point in its interior.
    throw InvalidArgumentError(
        std::string("ExactCoveringCosSquared: the origin is not inside the hull of the "
                    "points (an open hemisphere holds none of them): ") +
        e.what());
  }
  mpq_class cos2 = 1 / (largest * norm);
  cos2.canonicalize();
  if (!cos2.get_num().fits_slong_p() || !cos2.get_den().fits_slong_p()) {
    throw OverflowError("ExactCoveringCosSquared: cos^2 theta = " + cos2.get_str() +
                        " does not fit 64 bits");
  }
  ExactCosSquared out;
  out.numerator = cos2.get_num().get_si();
  out.denominator = cos2.get_den().get_si();
  out.facets = facets;
  return out;
}

}  // namespace

ExactCosSquared ExactCoveringCosSquared(const std::vector<std::vector<std::int64_t>>& points) {
  const std::vector<std::vector<mpz_class>> a = IntegerRows(points);
  const mpq_class norm = CommonNorm(a, [](const std::vector<mpz_class>& u) {
    mpz_class sq = 0;
    for (const mpz_class& v : u) sq += v * v;
    return mpq_class(sq);
  });
  return CoveringCosSquaredOfRows(a, norm, SquaredNorm);
}

ExactCosSquared ExactCoveringCosSquared(const std::vector<std::vector<std::int64_t>>& coefficients,
                                        const std::vector<std::vector<std::int64_t>>& gram) {
  const std::vector<std::vector<mpz_class>> a = IntegerRows(coefficients);
  const std::size_t n = a[0].size();
  if (gram.size() != n) {
    throw InvalidArgumentError("ExactCoveringCosSquared: gram has " + std::to_string(gram.size()) +
                               " rows, the coefficient vectors " + std::to_string(n) + " entries");
  }
  RationalMatrix exact(static_cast<int>(n), static_cast<int>(n));
  internal::MpqMatrix g(n, std::vector<mpq_class>(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (gram[i].size() != n) {
      throw InvalidArgumentError("ExactCoveringCosSquared: gram row " + std::to_string(i) +
                                 " has " + std::to_string(gram[i].size()) + " entries, not " +
                                 std::to_string(n));
    }
    for (std::size_t j = 0; j < n; ++j) {
      exact(static_cast<int>(i), static_cast<int>(j)) = gram[i][j];
      g[i][j] = mpq_class(mpz_class(std::to_string(gram[i][j])));
    }
  }
  if (!exact.IsSymmetric() || !IsPositiveDefinite(exact)) {
    throw InvalidArgumentError(
        "ExactCoveringCosSquared: gram is not symmetric positive definite (exact check)");
  }
  const internal::MpqMatrix g_inv = internal::InverseMpq(g);
  // v' M v, for the points' norms (M = G) and the facets' distances.
  auto quadratic = [n](const internal::MpqMatrix& m, const auto& v) {
    mpq_class sq = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) sq += v[i] * m[i][j] * v[j];
    return sq;
  };
  const mpq_class norm =
      CommonNorm(a, [&](const std::vector<mpz_class>& u) { return quadratic(g, u); });
  // The linear form x -> y.x on coefficient vectors x is the vector G^{-1} y
  // of the lattice's space, of squared length y' G^{-1} y.
  return CoveringCosSquaredOfRows(
      a, norm, [&](const std::vector<mpq_class>& y) { return quadratic(g_inv, y); });
}

namespace {

// Calls emit(r) for each E8 root r in doubled coordinates, so that every
// root is an integer vector of squared norm 8: 2 (+-e_i +- e_j) and (+-1)^8
// with an even number of minus signs. One order for the integer code and
// the unit code; the unit code fills its matrix directly, because
// allocating 240 integer vectors first would cost more than the rest of an
// 8-D shell cover (about 15 us against 2 us for the matrix).
template <typename Emit>
void ForEachE8RootDoubled(Emit emit) {
  std::array<int, 8> r;
  for (int i = 0; i < 8; ++i) {
    for (int j = i + 1; j < 8; ++j) {
      for (int si : {2, -2}) {
        for (int sj : {2, -2}) {
          r.fill(0);
          r[i] = si;
          r[j] = sj;
          emit(r);
        }
      }
    }
  }
  for (int mask = 0; mask < 256; ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) % 2 != 0) continue;
    for (int i = 0; i < 8; ++i) r[i] = (mask >> i & 1) ? -1 : 1;
    emit(r);
  }
}

}  // namespace

std::vector<std::vector<std::int64_t>> E8RootsDoubled() {
  std::vector<std::vector<std::int64_t>> roots;
  roots.reserve(240);
  ForEachE8RootDoubled(
      [&](const std::array<int, 8>& r) { roots.emplace_back(r.begin(), r.end()); });
  return roots;
}

SphericalCode MakeE8RootCode() {
  SphericalCode code = Unbuilt(E8RootDescription());
  code.points.resize(8, 240);
  Eigen::Index k = 0;
  ForEachE8RootDoubled([&](const std::array<int, 8>& r) {
    for (int i = 0; i < 8; ++i) code.points(i, k) = r[i] / std::sqrt(8.0);
    ++k;
  });
  code.deep_hole = Eigen::VectorXd::Unit(8, 0);  // a deep hole of E8 at norm 1
  return code;
}

namespace {

SphericalCode MinimalVectorCode(const SphericalCodeDescription& description, const Lattice& lattice,
                                const Lattice& dual) {
  ShortVectorOptions all;
  all.modulo_sign = false;
  const std::vector<IntVector> roots = ShortVectors(lattice, FindShortestVector(lattice).norm, all);
  const int n = lattice.dim();
  SphericalCode code = Unbuilt(description);
  code.points.resize(n, static_cast<Eigen::Index>(roots.size()));
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const Eigen::VectorXd x = lattice.basis() * roots[k].cast<double>();
    code.points.col(static_cast<Eigen::Index>(k)) = x / x.norm();
  }
  const Eigen::VectorXd hole = lattice.basis().transpose().triangularView<Eigen::Lower>().solve(
      FindShortestVector(dual).coefficients.cast<double>().eval());
  code.deep_hole = hole / hole.norm();
  return code;
}

}  // namespace

SphericalCode MakeE6RootCode() {
  return MinimalVectorCode(E6RootDescription(), MakeE6(), MakeE6Star());
}

SphericalCode MakeE7RootCode() {
  return MinimalVectorCode(E7RootDescription(), MakeE7(), MakeE7Star());
}

SphericalCode MakeE6StarCode() {
  return MinimalVectorCode(E6StarDescription(), MakeE6Star(), MakeE6());
}

SphericalCode MakeE7StarCode() {
  return MinimalVectorCode(E7StarDescription(), MakeE7Star(), MakeE7());
}

IntegerDesignCode DesignCodeIntegerForm(const std::string& name) {
  return internal::DesignCodeIntegers(name);
}

std::vector<SphericalCodeDescription> CertifiedCodeDescriptions(int dim, std::int64_t max_points) {
  CheckDim("CertifiedCodeDescriptions", dim, 1);
  std::vector<SphericalCodeDescription> codes;
  auto add = [&](SphericalCodeDescription d) {
    if (d.size <= max_points) codes.push_back(std::move(d));
  };
  add(SimplexDescription(dim));
  // In 1-D the cross-polytope {+1, -1} is the simplex: listed once.
  if (dim >= 2) add(CrossPolytopeDescription(dim));
  if (dim >= 3) add(DnRootDescription(dim));
  if (dim == 6) add(E6RootDescription());
  if (dim == 7) add(E7RootDescription());
  if (dim == 8) add(E8RootDescription());
  if (dim == 6) add(E6StarDescription());
  if (dim == 7) add(E7StarDescription());
  for (const internal::DesignCodeSpec& spec : internal::DesignCodeSpecs())
    if (spec.dim == dim) add(DesignDescription(spec));
  std::stable_sort(codes.begin(), codes.end(),
                   [](const SphericalCodeDescription& x, const SphericalCodeDescription& y) {
                     return x.size < y.size;
                   });
  return codes;
}

SphericalCode MakeCertifiedCode(int dim, const std::string& name) {
  CheckDim("MakeCertifiedCode", dim, 1);
  std::string listed;
  for (const SphericalCodeDescription& d :
       CertifiedCodeDescriptions(dim, std::numeric_limits<std::int64_t>::max())) {
    if (d.name == name) return BuildListed(dim, name);
    listed += (listed.empty() ? "" : ", ") + d.name;
  }
  throw InvalidArgumentError("MakeCertifiedCode: name = \"" + name +
                             "\" is not a certified code of dimension " + std::to_string(dim) +
                             " (those are: " + listed + ")");
}

std::vector<SphericalCode> CertifiedCodes(int dim, std::int64_t max_points) {
  CheckDim("CertifiedCodes", dim, 1);
  std::vector<SphericalCode> codes;
  for (const SphericalCodeDescription& d : CertifiedCodeDescriptions(dim, max_points)) {
    codes.push_back(BuildListed(dim, d.name));
  }
  return codes;
}

}  // namespace spherecover
