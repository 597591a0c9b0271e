// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/spherical_code.h"

#include <gmpxx.h>

#include <Eigen/Householder>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "spherecover/core/error.h"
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

// A code with the description's name, angle and certificate and no points
// yet.
SphericalCode Unbuilt(const SphericalCodeDescription& d) {
  SphericalCode code;
  code.name = d.name;
  code.cos_angle = d.cos_angle;
  code.certificate = d.certificate;
  return code;
}

// Builds a code that CertifiedCodeDescriptions(dim, ...) lists as `name`.
SphericalCode BuildListed(int dim, const std::string& name) {
  if (name == "simplex") return MakeSimplexCode(dim);
  if (name == "cross-polytope") return MakeCrossPolytopeCode(dim);
  if (name == "E8-roots") return MakeE8RootCode();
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
  // R^{n+1}; the Householder reflection taking (1,..,1)/sqrt(n+1) to e_{n+1}
  // maps that hyperplane onto the first n coordinates.
  Eigen::MatrixXd v = Eigen::MatrixXd::Identity(n + 1, n + 1);
  v.array() -= 1.0 / (n + 1);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(n + 1, 1.0 / std::sqrt(n + 1.0));
  w[n] -= 1.0;
  const Eigen::MatrixXd h =
      Eigen::MatrixXd::Identity(n + 1, n + 1) - 2.0 * w * w.transpose() / w.squaredNorm();
  const Eigen::MatrixXd mapped = h * v;
  SphericalCode code = Unbuilt(SimplexDescription(n));
  code.points = mapped.topRows(n);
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

ExactCosSquared ExactCoveringCosSquared(const std::vector<std::vector<std::int64_t>>& points) {
  if (points.empty()) throw InvalidArgumentError("ExactCoveringCosSquared: no points");
  const std::size_t n = points[0].size();
  if (n < 1) throw InvalidArgumentError("ExactCoveringCosSquared: points of dimension 0");
  mpz_class norm = -1;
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
    mpz_class sq = 0;
    for (std::size_t i = 0; i < n; ++i) {
      row[i] = mpz_class(std::to_string(points[k][i]));
      sq += row[i] * row[i];
    }
    if (sq == 0)
      throw InvalidArgumentError("ExactCoveringCosSquared: point " + std::to_string(k) +
                                 " is zero");
    if (norm >= 0 && sq != norm) {
      throw InvalidArgumentError("ExactCoveringCosSquared: point " + std::to_string(k) +
                                 " has squared norm " + sq.get_str() + ", point 0 has " +
                                 norm.get_str() + " (a code's points are of one norm)");
    }
    norm = sq;
    a.push_back(std::move(row));
  }
  // The facet of conv(U) polar to the vertex y is {x : y.x = 1}, at distance
  // 1/|y|; for points of norm rho, cos theta = min over facets of
  // (1/|y|)/rho, so cos^2 theta = 1 / (rho^2 max |y|^2).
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
      for (std::size_t k = 0; k < pivoted->size(); ++k) {
        mpq_class sq = 0;
        for (int i = 0; i < pivoted->dim; ++i) {
          mpq_class v(mpz_class(std::to_string(pivoted->numerators[k * pivoted->dim + i])),
                      mpz_class(std::to_string(pivoted->denominators[k])));
          v.canonicalize();
          sq += v * v;
        }
        largest = std::max(largest, sq);
      }
    } else {
      const std::vector<std::vector<mpq_class>> vertices = internal::PolytopeVertices(a, ones);
      facets = static_cast<std::int64_t>(vertices.size());
      for (const auto& y : vertices) largest = std::max(largest, SquaredNorm(y));
    }
  } catch (const std::runtime_error& e) {
    // An unbounded polar: the origin is not interior to the hull, so some
    // closed hemisphere holds no code point in its interior.
    throw InvalidArgumentError(
        std::string("ExactCoveringCosSquared: the origin is not inside the hull of the "
                    "points (an open hemisphere holds none of them): ") +
        e.what());
  }
  mpq_class cos2 = 1 / (largest * mpq_class(norm));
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
  if (dim == 8) add(E8RootDescription());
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
