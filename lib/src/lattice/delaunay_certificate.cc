// Copyright 2026 The spherecover Authors.
// The covering radius certified from a set of lattice simplices; see
// covering_radius.h (CertifyCoveringRadius) for the proof that is checked.
#include <gmpxx.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "enumeration_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/covering_optimization.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {

bool DelaunayCertificateOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (max_dim < 1) {
    os << "options.max_dim must be >= 1, got " << max_dim;
  } else if (!(witness_perturbation >= 0 && witness_perturbation <= 1e-2)) {
    os << "options.witness_perturbation = " << witness_perturbation
       << " must be finite and in [0, 1e-2]";
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}
namespace {

using internal::Wide;
using MpqMatrix = std::vector<std::vector<mpq_class>>;

// Witness entries beyond this are refused: no triangulation of a reduced
// basis has them, and the bound keeps the coordinates in 64 bits. Orientation
// determinants use 128-bit integers when Hadamard's bound allows, else GMP
// (OrientationSign).
constexpr std::int64_t kMaxEntry = std::int64_t{1} << 20;

// Sign of det(a) (a is n x n, row-major) by fraction-free Gaussian
// elimination (Bareiss 1968): every intermediate is a minor of a, so when
// Hadamard's bound on the minors is below 2^62 every product fits in 128
// bits and every division is exact.
template <typename T>
int BareissSign(std::vector<T> a, int n) {
  int sign = 1;
  T prev = 1;
  for (int k = 0; k < n; ++k) {
    int pivot = -1;
    for (int r = k; r < n; ++r) {
      if (a[static_cast<std::size_t>(r * n + k)] != 0) {
        pivot = r;
        break;
      }
    }
    if (pivot < 0) return 0;
    if (pivot != k) {
      for (int c = 0; c < n; ++c) {
        std::swap(a[static_cast<std::size_t>(k * n + c)],
                  a[static_cast<std::size_t>(pivot * n + c)]);
      }
      sign = -sign;
    }
    const T akk = a[static_cast<std::size_t>(k * n + k)];
    for (int r = k + 1; r < n; ++r) {
      const T ark = a[static_cast<std::size_t>(r * n + k)];
      for (int c = k + 1; c < n; ++c) {
        T& x = a[static_cast<std::size_t>(r * n + c)];
        x = (x * akk - ark * a[static_cast<std::size_t>(k * n + c)]) / prev;
      }
      a[static_cast<std::size_t>(r * n + k)] = 0;
    }
    prev = akk;
  }
  const T& d = a[static_cast<std::size_t>(n * n - 1)];
  return d > 0 ? sign : (d < 0 ? -sign : 0);
}

// Sign of the determinant of the n x n integer matrix d (row-major), exactly.
int OrientationSign(const std::int64_t* d, int n) {
  double log2_bound = 0;  // Hadamard: |minor| <= product of row norms
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int j = 0; j < n; ++j)
      s += static_cast<double>(d[i * n + j]) * static_cast<double>(d[i * n + j]);
    log2_bound += 0.5 * std::log2(std::max(s, 1.0));
  }
  const std::size_t size = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  if (log2_bound < 60) return BareissSign(std::vector<Wide>(d, d + size), n);
  std::vector<mpz_class> a;
  a.reserve(size);
  for (std::size_t k = 0; k < size; ++k) a.emplace_back(static_cast<long>(d[k]));
  return BareissSign(std::move(a), n);
}

// Solves m x = b exactly; false if m is singular.
bool SolveExact(MpqMatrix m, std::vector<mpq_class> b, std::vector<mpq_class>* x) {
  const int n = static_cast<int>(b.size());
  for (int k = 0; k < n; ++k) {
    int pivot = -1;
    for (int r = k; r < n; ++r) {
      if (sgn(m[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)]) != 0) {
        pivot = r;
        break;
      }
    }
    if (pivot < 0) return false;
    std::swap(m[static_cast<std::size_t>(k)], m[static_cast<std::size_t>(pivot)]);
    std::swap(b[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(pivot)]);
    auto& mk = m[static_cast<std::size_t>(k)];
    for (int r = k + 1; r < n; ++r) {
      auto& mr = m[static_cast<std::size_t>(r)];
      if (sgn(mr[static_cast<std::size_t>(k)]) == 0) continue;
      const mpq_class f = mr[static_cast<std::size_t>(k)] / mk[static_cast<std::size_t>(k)];
      for (int c = k; c < n; ++c)
        mr[static_cast<std::size_t>(c)] -= f * mk[static_cast<std::size_t>(c)];
      b[static_cast<std::size_t>(r)] -= f * b[static_cast<std::size_t>(k)];
    }
  }
  x->assign(static_cast<std::size_t>(n), mpq_class(0));
  for (int k = n - 1; k >= 0; --k) {
    mpq_class s = b[static_cast<std::size_t>(k)];
    for (int c = k + 1; c < n; ++c) {
      s -= m[static_cast<std::size_t>(k)][static_cast<std::size_t>(c)] *
           (*x)[static_cast<std::size_t>(c)];
    }
    (*x)[static_cast<std::size_t>(k)] =
        s / m[static_cast<std::size_t>(k)][static_cast<std::size_t>(k)];
  }
  return true;
}

mpq_class QuadraticForm(const MpqMatrix& g, const std::vector<std::int64_t>& u) {
  const std::size_t n = u.size();
  mpq_class s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (u[i] == 0) continue;
    mpq_class row = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (u[j] != 0) row += g[i][j] * static_cast<long>(u[j]);
    }
    s += row * static_cast<long>(u[i]);
  }
  return s;
}

// The circumsphere of one simplex, relative to its first vertex s_0: y = G c
// (dual coordinates of the centre c), and r^2 = y' G^{-1} y = c' G c.
struct Circumsphere {
  std::vector<mpq_class> y;  // G c
  std::vector<mpq_class> c;  // centre minus s_0, in coefficients
  mpq_class r2;
};

// Buffers of RecordFacet, reused from call to call: it runs twice per facet
// class (828085 classes for A9^5), and allocating them each time took a
// third of the certificate's time.
struct FacetWorkspace {
  std::vector<std::int64_t> rel, sorted, best, apex, best_apexes, d;
  std::vector<int> order;
};

// Canonical key of a facet modulo lattice translations and x -> -x, with the
// side of every image of the opposite vertex that realises the key
// (+1 / -1: sign of the orientation determinant in key coordinates). facet
// holds its n points as rows (n x n, row-major), apex the opposite vertex.
void RecordFacet(const std::int64_t* facet, const std::int64_t* apex, int n,
                 std::map<std::vector<std::int64_t>, unsigned>* sides, FacetWorkspace* w) {
  const std::size_t m = static_cast<std::size_t>(n);  // points of the facet
  const std::size_t nn = m * m;
  w->rel.resize(nn);
  w->sorted.resize(nn);
  w->apex.resize(m);
  w->order.resize(m);
  w->best.clear();
  w->best_apexes.clear();
  auto row_less = [&](int a, int b) {
    const std::int64_t* ra = &w->rel[static_cast<std::size_t>(a) * m];
    const std::int64_t* rb = &w->rel[static_cast<std::size_t>(b) * m];
    return std::lexicographical_compare(ra, ra + m, rb, rb + m);
  };
  for (std::size_t v = 0; v < m; ++v) {
    for (int sign = -1; sign <= 1; sign += 2) {
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j)
          w->rel[i * m + j] = sign * (facet[i * m + j] - facet[v * m + j]);
      for (std::size_t j = 0; j < m; ++j) w->apex[j] = sign * (apex[j] - facet[v * m + j]);
      for (std::size_t i = 0; i < m; ++i) w->order[i] = static_cast<int>(i);
      std::sort(w->order.begin(), w->order.end(), row_less);
      for (std::size_t i = 0; i < m; ++i) {
        std::copy_n(&w->rel[static_cast<std::size_t>(w->order[i]) * m], m, &w->sorted[i * m]);
      }
      const bool less =
          w->best.empty() || std::lexicographical_compare(w->sorted.begin(), w->sorted.end(),
                                                          w->best.begin(), w->best.end());
      if (less) {
        w->best = w->sorted;
        w->best_apexes.assign(w->apex.begin(), w->apex.end());
      } else if (w->sorted == w->best) {
        w->best_apexes.insert(w->best_apexes.end(), w->apex.begin(), w->apex.end());
      }
    }
  }
  unsigned bits = 0;
  w->d.resize(nn);
  for (std::size_t a = 0; a < w->best_apexes.size(); a += m) {
    for (std::size_t i = 1; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j) w->d[(i - 1) * m + j] = w->best[i * m + j] - w->best[j];
    for (std::size_t j = 0; j < m; ++j) w->d[(m - 1) * m + j] = w->best_apexes[a + j] - w->best[j];
    const int s = OrientationSign(w->d.data(), n);
    bits |= s > 0 ? 1u : (s < 0 ? 2u : 4u);
  }
  (*sides)[w->best] |= bits;
}

// t (trace G / n) Q for a seeded random symmetric Q with entries uniform in
// [-1, 1]: scaled to G, so that t is a relative size whatever the lattice's
// normalisation. The entries come from the top 53 bits of each draw, not
// std::uniform_real_distribution, whose mapping the standard leaves open: the
// witness is then the same on every standard library.
Eigen::MatrixXd PerturbationOf(const Eigen::MatrixXd& gram, double t, std::uint64_t seed) {
  const Eigen::Index n = gram.rows();
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd q(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i; j < n; ++j) {
      q(i, j) = q(j, i) = 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0;
    }
  }
  return (t * gram.trace() / static_cast<double>(n)) * q;
}

void Elapsed(std::chrono::steady_clock::time_point start, double* seconds) {
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

DelaunayCertificate CertifyCoveringRadius(const Lattice& lattice,
                                          const std::vector<IntMatrix>& simplices,
                                          const DelaunayCertificateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int n = lattice.dim();
  if (std::string why; !options.IsValid(&why)) {
    throw InvalidArgumentError("CertifyCoveringRadius: " + why);
  }
  if (n > options.max_dim) {
    std::ostringstream os;
    os << "CertifyCoveringRadius: lattice '" << lattice.name() << "' has dimension " << n
       << ", beyond options.max_dim = " << options.max_dim;
    throw InvalidArgumentError(os.str());
  }
  for (std::size_t k = 0; k < simplices.size(); ++k) {
    const IntMatrix& s = simplices[k];
    if (s.rows() != n + 1 || s.cols() != n) {
      std::ostringstream os;
      os << "CertifyCoveringRadius: simplices[" << k << "] is " << s.rows() << " x " << s.cols()
         << ", not " << n + 1 << " x " << n << " (one row per vertex)";
      throw InvalidArgumentError(os.str());
    }
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      if (s.data()[i] > kMaxEntry || s.data()[i] < -kMaxEntry) {
        std::ostringstream os;
        os << "CertifyCoveringRadius: simplices[" << k << "] has the coefficient " << s.data()[i]
           << ", beyond 2^20 in magnitude";
        throw InvalidArgumentError(os.str());
      }
    }
  }
  DelaunayCertificate cert;
  cert.dim = n;
  cert.num_simplex_classes = static_cast<std::int64_t>(simplices.size());
  auto fail = [&](const std::string& why) {
    cert.certified = false;
    cert.failure = why;
    Elapsed(start, &cert.seconds);
    return cert;
  };
  if (simplices.empty()) return fail("the witness holds no simplex");

  const MpqMatrix g = internal::ExactGramOf(lattice);
  // (a) Facet closure: both sides of every facet class are covered.
  std::map<std::vector<std::int64_t>, unsigned> sides;
  FacetWorkspace workspace;
  std::vector<std::int64_t> facet(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  std::vector<std::int64_t> apex(static_cast<std::size_t>(n));
  for (const IntMatrix& s : simplices) {
    for (int i = 0; i <= n; ++i) {
      std::size_t k = 0;
      for (int r = 0; r <= n; ++r) {
        if (r == i) continue;
        for (int j = 0; j < n; ++j) facet[k++] = s(r, j);
      }
      for (int j = 0; j < n; ++j) apex[static_cast<std::size_t>(j)] = s(i, j);
      RecordFacet(facet.data(), apex.data(), n, &sides, &workspace);
    }
  }
  cert.num_facet_classes = static_cast<std::int64_t>(sides.size());
  for (const auto& [key, bits] : sides) {
    if (bits & 4u)
      return fail("a simplex of the witness is degenerate (its vertices lie in a hyperplane)");
    if (bits != 3u) {
      std::ostringstream os;
      os << "a facet class has a simplex on one side only (facet vertices";
      for (std::size_t i = 0; i < key.size(); i += static_cast<std::size_t>(n)) {
        os << " (";
        for (int j = 0; j < n; ++j) os << (j ? "," : "") << key[i + static_cast<std::size_t>(j)];
        os << ")";
      }
      os << "), so the simplices are not shown to cover space";
      return fail(os.str());
    }
  }

  // Circumspheres, exactly.
  MpqMatrix g_inv(static_cast<std::size_t>(n), std::vector<mpq_class>(static_cast<std::size_t>(n)));
  for (int j = 0; j < n; ++j) {
    std::vector<mpq_class> e(static_cast<std::size_t>(n), mpq_class(0)), col;
    e[static_cast<std::size_t>(j)] = 1;
    if (!SolveExact(g, e, &col))
      throw std::logic_error("CertifyCoveringRadius: singular Gram matrix");
    for (int i = 0; i < n; ++i)
      g_inv[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
          col[static_cast<std::size_t>(i)];
  }
  std::vector<Circumsphere> spheres(simplices.size());
  std::size_t best = 0;
  for (std::size_t k = 0; k < simplices.size(); ++k) {
    const IntMatrix& s = simplices[k];
    MpqMatrix v(static_cast<std::size_t>(n), std::vector<mpq_class>(static_cast<std::size_t>(n)));
    std::vector<mpq_class> half_d(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      std::vector<std::int64_t> u(static_cast<std::size_t>(n));
      for (int j = 0; j < n; ++j) {
        u[static_cast<std::size_t>(j)] = s(i + 1, j) - s(0, j);
        v[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
            static_cast<long>(u[static_cast<std::size_t>(j)]);
      }
      half_d[static_cast<std::size_t>(i)] = QuadraticForm(g, u) / 2;
    }
    Circumsphere& cs = spheres[k];
    // |c - u_i|^2 = |c|^2 for every vertex u_i (relative to s_0): u_i' G c = d_i / 2.
    if (!SolveExact(v, half_d, &cs.y)) return fail("a simplex of the witness is degenerate");
    cs.c.assign(static_cast<std::size_t>(n), mpq_class(0));
    cs.r2 = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        cs.c[static_cast<std::size_t>(i)] +=
            g_inv[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] *
            cs.y[static_cast<std::size_t>(j)];
      }
      cs.r2 += cs.c[static_cast<std::size_t>(i)] * cs.y[static_cast<std::size_t>(i)];
    }
    if (cs.r2 > spheres[best].r2) best = k;
  }
  const mpq_class max_r2 = spheres[best].r2;
  std::vector<std::size_t> to_check;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const bool largest = spheres[k].r2 == max_r2;
    if (largest) ++cert.num_deep_hole_classes;
    if (largest || options.check_every_simplex) to_check.push_back(k);
  }

  // (b) Empty circumballs. A lattice point x strictly inside the ball of
  // simplex s has |x - s_0| < 2 r, so the candidates x - s_0 are the lattice
  // vectors of norm < 4 max r^2 (Fincke-Pohst, widened in floating point).
  // Relative to s_0, |x - c|^2 - r^2 = x' G x - 2 x' y, so the exact test
  // needs no inverse.
  const double max_r2_d = internal::NearestDouble(max_r2);
  ShortVectorOptions sv_options;
  sv_options.modulo_sign = false;
  sv_options.max_vectors = 20'000'000;
  const std::vector<IntVector> sv = ShortVectors(lattice, 4.0 * max_r2_d * (1 + 1e-9), sv_options);
  const Eigen::MatrixXd& basis = lattice.basis();
  Eigen::MatrixXd points(n, static_cast<Eigen::Index>(sv.size()));
  for (std::size_t k = 0; k < sv.size(); ++k)
    points.col(static_cast<Eigen::Index>(k)) = basis * sv[k].cast<double>();
  const Eigen::VectorXd norms = points.colwise().squaredNorm().transpose();
  for (std::size_t k : to_check) {
    const Circumsphere& cs = spheres[k];
    Eigen::VectorXd y(n);
    for (int j = 0; j < n; ++j) y(j) = internal::NearestDouble(cs.y[static_cast<std::size_t>(j)]);
    // x' G x - 2 x' y in floating point is x-norm - 2 (coefficients . y).
    Eigen::VectorXd xy(static_cast<Eigen::Index>(sv.size()));
    for (std::size_t p = 0; p < sv.size(); ++p)
      xy(static_cast<Eigen::Index>(p)) = sv[p].cast<double>().dot(y);
    for (std::size_t p = 0; p < sv.size(); ++p) {
      const double f = norms(static_cast<Eigen::Index>(p)) - 2.0 * xy(static_cast<Eigen::Index>(p));
      // Rounding is ~1e-15 of the terms; the margin is 1e-7 of 4 r^2.
      if (f > 4e-7 * std::max(max_r2_d, norms(static_cast<Eigen::Index>(p)))) continue;
      ++cert.num_points_decided;
      std::vector<std::int64_t> x(sv[p].data(), sv[p].data() + n);
      mpq_class exact = QuadraticForm(g, x);
      for (int j = 0; j < n; ++j)
        exact -= 2 * cs.y[static_cast<std::size_t>(j)] *
                 static_cast<long>(x[static_cast<std::size_t>(j)]);
      if (sgn(exact) < 0) {
        std::ostringstream os;
        os << "the circumball of simplices[" << k << "] contains the lattice point "
           << sv[p].transpose()
           << " (relative to its first vertex) in its interior, so the witness is not Delaunay "
              "there";
        return fail(os.str());
      }
    }
    ++cert.num_checked_empty;
  }

  cert.certified = true;
  cert.covering_radius_squared = max_r2_d;
  cert.covering_radius_squared_text = max_r2.get_str();
  Eigen::VectorXd c(n);
  for (int j = 0; j < n; ++j)
    c(j) = internal::NearestDouble(spheres[best].c[static_cast<std::size_t>(j)]);
  cert.deep_hole = basis * c;
  std::ostringstream method;
  method << "Delaunay certificate (exact GMP arithmetic): " << cert.num_simplex_classes
         << " lattice simplex classes whose " << cert.num_facet_classes
         << " facet classes each have a simplex on both sides (so they cover space and rho <= the "
            "largest circumradius), and the circumballs of the "
         << cert.num_deep_hole_classes << " largest empty of lattice points (rho >= it)";
  if (options.check_every_simplex)
    method << "; every circumball checked empty (a Delaunay triangulation)";
  if (lattice.exact_gram()) {
    try {
      cert.covering_radius_squared_exact = internal::FromMpq(max_r2);
    } catch (const OverflowError&) {
      method << "; exact covering radius " << cert.covering_radius_squared_text
             << " does not fit a 64-bit Rational";
    }
  } else {
    method << "; floating Gram matrix taken as the exact rationals of its double entries";
  }
  cert.method = method.str();
  Elapsed(start, &cert.seconds);
  return cert;
}

DelaunayCertificate CertifyCoveringRadiusByDelaunay(const Lattice& lattice,
                                                    const DelaunayCertificateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (std::string why; !options.IsValid(&why)) {
    throw InvalidArgumentError("CertifyCoveringRadiusByDelaunay: " + why);
  }
  if (lattice.dim() > options.max_dim) {
    std::ostringstream os;
    os << "CertifyCoveringRadiusByDelaunay: lattice '" << lattice.name() << "' has dimension "
       << lattice.dim() << ", beyond options.max_dim = " << options.max_dim;
    throw InvalidArgumentError(os.str());
  }
  const double t = options.witness_perturbation;
  Eigen::MatrixXd gram = lattice.gram();
  double hint = 0;
  if (t > 0) {
    gram += PerturbationOf(gram, t, options.witness_seed);
    // The perturbed path serves the larger lattices (9-D and 10-D), where
    // the candidates' scan dominates; a short adversarial search (16 starts,
    // some milliseconds) puts the candidate radius near 2 rho instead of
    // twice the longest basis vector. A low estimate costs a retry, never
    // the result (ComputeDelaunayTriangulation).
    AdversarialOptions ao;
    ao.random_starts = 16;
    ao.seed = options.witness_seed;
    hint = AdversarialCoveringSearch(lattice, *MakeDecoder(lattice), ao).max_distance_squared;
  }
  const DelaunayTriangulation witness = ComputeDelaunayTriangulation(gram, hint);
  DelaunayCertificate cert = CertifyCoveringRadius(lattice, witness.simplices, options);
  if (cert.certified) {
    std::ostringstream os;
    os << "; witness: a gift-wrapping Delaunay triangulation in floating point";
    if (t > 0) {
      os << " of the perturbed Gram matrix G + t (tr G / n) Q (t = " << t << ", Q seeded with "
         << options.witness_seed << ")";
    }
    cert.method += os.str();
  }
  Elapsed(start, &cert.seconds);
  return cert;
}

CoveringRadius CoveringRadiusFromDelaunay(const DelaunayCertificate& certificate) {
  if (!certificate.certified) {
    throw InvalidArgumentError("CoveringRadiusFromDelaunay: the certificate failed: " +
                               certificate.failure);
  }
  CoveringRadius rho;
  rho.squared = certificate.covering_radius_squared;
  rho.squared_exact = certificate.covering_radius_squared_exact;
  rho.deep_hole = certificate.deep_hole;
  rho.certificate = RadiusCertificate::kComputed;
  rho.source = "computed: " + certificate.method;
  return rho;
}

ExactRadiusResult ComputeCoveringRadiusExactly(const Lattice& lattice, ExactRadiusMethod method,
                                               int max_dim) {
  if (max_dim < 1 || lattice.dim() > max_dim) {
    std::ostringstream os;
    os << "ComputeCoveringRadiusExactly: lattice '" << lattice.name() << "' has dimension "
       << lattice.dim() << ", beyond max_dim = " << max_dim;
    throw InvalidArgumentError(os.str());
  }
  ExactRadiusResult r;
  VoronoiOptions vo;
  vo.max_dim = max_dim;
  DelaunayCertificateOptions dopt;
  dopt.max_dim = max_dim;
  if (method == ExactRadiusMethod::kAuto) {
    vo.allow_cddlib = false;
    try {
      r.cell = ComputeVoronoiCell(lattice, vo);
    } catch (const OverflowError&) {
      // Too large for the pivoting: the certificate is the fast way here.
    }
    vo.allow_cddlib = true;
  }
  if (!r.cell && method != ExactRadiusMethod::kVoronoi) {
    r.delaunay = CertifyCoveringRadiusByDelaunay(lattice, dopt);
    if (r.delaunay->certified) {
      r.certified = true;
      r.radius = CoveringRadiusFromDelaunay(*r.delaunay);
      return r;
    }
    if (method == ExactRadiusMethod::kDelaunay) return r;
  }
  if (!r.cell) r.cell = ComputeVoronoiCell(lattice, vo);
  r.certified = true;
  r.radius = CoveringRadiusFromCell(*r.cell);
  return r;
}

}  // namespace spherecover
