// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/catalog.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/constructions.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice_io.h"

namespace spherecover {

bool CertifyOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (voronoi_max_dim < 0) {
    os << "options.voronoi_max_dim must be >= 0, got " << voronoi_max_dim;
  } else if (exact != ExactRadiusMethod::kAuto && exact != ExactRadiusMethod::kVoronoi &&
             exact != ExactRadiusMethod::kDelaunay) {
    os << "options.exact = " << static_cast<int>(exact) << " is not an ExactRadiusMethod";
  } else if (std::string a; !adversarial.IsValid(&a)) {
    os << "adversarial: " << a;
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}

CoveringRecord BestKnownCoveringRecord(int n) {
  if (n < 1 || n > 24) {
    throw InvalidArgumentError("BestKnownCoveringRecord: dimension n = " + std::to_string(n) +
                               " is not in 1..24");
  }
  // Schuermann & Vallentin, "Computational approaches to lattice packing and
  // covering problems", Discrete Comput. Geom. 35 (2006), Table 1, as
  // reprinted in Arman, Bondarenko & Prymak, "On Hadwiger's covering problem
  // in small dimensions", Canad. Math. Bull. 68 (2025), Table 3. The values
  // for 6-8 are also those of Dutour Sikiric, Schuermann & Vallentin, Duke
  // Math. J. 142 (2008), Table 2. Note: the 1.463505 printed there for A3*
  // is a misprint for 5 sqrt(5) pi / 24 = 1.4635031 (Bambah 1954).
  static const char* kSv06 =
      "Schuermann & Vallentin, Discrete Comput. Geom. 35 (2006), Table 1 (as reprinted in "
      "Arman, Bondarenko & Prymak, Canad. Math. Bull. 68 (2025), Table 3)";
  struct Row {
    int n;
    double theta;
    const char* lattice;
  };
  static const Row kRows[] = {
      {2, 1.209199, "A2* (Kershner 1939: optimal)"},
      {3, 1.4635031, "A3* (Bambah 1954: optimal lattice covering)"},
      {4, 1.765529, "A4* (Delone & Ryshkov 1963: optimal lattice covering)"},
      {5, 2.124286, "A5* (Ryshkov & Baranovskii 1975: optimal lattice covering)"},
      {6, 2.464801, "L6c"},
      {7, 2.900024, "L7c"},
      {8, 3.142202, "L8c"},
      {9, 4.340185, "a Schuermann-Vallentin lattice"},
      {10, 5.251713, "A10*"},
      {11, 5.598338, "a Schuermann-Vallentin lattice"},
      {12, 7.510113, "A12*"},
      {13, 7.864060, "a Schuermann-Vallentin lattice"},
  };
  CoveringRecord r;
  r.dim = n;
  if (n == 1) {
    r.thickness = 1.0;
    r.lattice = "Z";
    r.source = "trivial: Z tiles the line";
    return r;
  }
  for (const Row& row : kRows) {
    if (row.n == n) {
      r.thickness = row.theta;
      r.lattice = row.lattice;
      r.source = n == 3 ? std::string("Bambah 1954 (exact 5 sqrt(5) pi / 24)") : kSv06;
      return r;
    }
  }
  if (n == 24) {
    // Theta = V_24 (sqrt 2)^24 from the covering radius sqrt 2 at minimal
    // norm 4, det 1: Conway, Parker & Sloane, "The covering radius of the
    // Leech lattice", Proc. R. Soc. Lond. A 380 (1982) 261-290. Locally
    // optimal: Schuermann & Vallentin, "Local covering optimality of
    // lattices: Leech lattice versus root lattice E8" (2005).
    r.thickness = 7.903536;
    r.lattice = "Leech";
    r.source = "Conway, Parker & Sloane, Proc. R. Soc. Lond. A 380 (1982)";
    return r;
  }
  r.lattice = n == 22 ? "Lambda22*" : n == 23 ? "Lambda23*" : "";
  r.source =
      "Dutour Sikiric, Schuermann & Vallentin, Duke Math. J. 142 (2008), Table 2 (value not "
      "available to this project)";
  return r;
}

namespace {

Rational Q(std::int64_t p, std::int64_t q = 1) { return Rational(p, q); }

Eigen::VectorXd Constant(int m, double v) { return Eigen::VectorXd::Constant(m, v); }

// Deep holes in natural coordinates, mapped to the Cholesky frame.
std::function<Eigen::VectorXd(const Lattice&)> Natural(std::function<Eigen::VectorXd()> y) {
  return [y](const Lattice& l) { return l.FromNatural(y()); };
}

const char* kSplagZn = "Conway & Sloane, SPLAG 3rd ed., ch. 4 sec. 5: deep hole (1/2)^n";
const char* kSplagAn =
    "Conway & Sloane, SPLAG 3rd ed., ch. 4 sec. 6.1: deep hole the glue [a], a = floor((n+1)/2)";
const char* kSplagAnStar =
    "Conway & Sloane, SPLAG 3rd ed., ch. 4 sec. 6.6 (Gameckii 1962, Bleicher 1962): rho^2 = "
    "n(n+2)/(12(n+1)) at minimal norm n/(n+1)";
const char* kSplagDn = "Conway & Sloane, SPLAG 3rd ed., ch. 4 sec. 7.1: deep hole (1/2)^n, n >= 4";
const char* kSplagDnStar =
    "Conway & Sloane, SPLAG 3rd ed., ch. 4 sec. 7.4: rho = sqrt(2n)/4 (n even), sqrt(2n-1)/4 (n "
    "odd)";

// A lattice from an n x n integer Gram matrix (row-major), with its provenance.
Lattice IntegerGramLattice(std::string name, const std::int64_t* gram, int n,
                           std::string construction) {
  RationalMatrix g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = gram[i * n + j];
  Lattice l(std::move(name), g);
  l.set_construction(std::move(construction));
  return l;
}

// A six-dimensional lattice found by this project's local search over Gram
// matrices (an iso-Delaunay determinant-maximisation started from a
// perturbation of E6*, /work/research prototype, seed 1, hop 37), scaled by
// 10^5 and rounded to integers. It is not L6c: its thickness, computed exactly
// from its Voronoi cell, is about 2.5333 against L6c's 2.464801, but it is
// thinner than A6* (2.551134), so it is the best lattice covering of
// dimension 6 that the catalog can certify. Its Voronoi cell has the
// combinatorics of A6*'s (5040 vertices, 63 relevant pairs).
Lattice MakeSc6() {
  static const std::int64_t kGram[6][6] = {{172358, 81225, -46719, 44415, 38771, -78661},
                                           {81225, 194982, 52462, 98507, 94324, -37018},
                                           {-46719, 52462, 199308, 100128, 96174, -51923},
                                           {44415, 98507, 100128, 205838, 40621, -93567},
                                           {38771, 94324, 96174, 40621, 198561, -93181},
                                           {-78661, -37018, -51923, -93567, -93181, 192887}};
  return IntegerGramLattice(
      "SC6", &kGram[0][0], 6,
      "found by spherecover's local minimisation of covering density from a "
      "perturbed E6*; Gram scaled by 1e5 and rounded to integers (docs/lattices.md)");
}

// An eight-dimensional lattice found by `spherecover optimize-lattice E8
// --starts 1 --seed 1 --perturbation 0.01 --max-outer 20` with the first
// version of the Newton polish in the Gram parameters (commit 0e3a17c: a
// perturbed E8's first L-type, then ten wall crossings to a local optimum),
// its Gram matrix at covering radius 1 scaled by 10^5 and rounded to
// integers. The final polish (eigendecomposition steps) walks to another
// optimum from the same command, 3.372501, and the code before the polish
// to 3.393935 (the SC8 of commit b25ab82). Not L8c (3.142202): its thickness, exact
// from a Delaunay certificate (9619 simplex classes), is about 3.358288,
// thinner than A8* (3.665848), so it is the best lattice covering of
// dimension 8 that the catalog can certify.
Lattice MakeSc8() {
  static const std::int64_t kGram[8][8] = {
      {175018, 77943, -83951, 80138, -75883, 73783, 81205, 70233},
      {77943, 183454, -88235, -14494, -84789, -18491, 89339, -21277},
      {-83951, -88235, 194840, -85577, 82973, 19950, 10071, 21943},
      {80138, -14494, -85577, 191343, -80160, 84767, -12509, 81120},
      {-75883, -84789, 82973, -80160, 184854, -77299, -87074, -76249},
      {73783, -18491, 19950, 84767, -77299, 191105, 86098, 76109},
      {81205, 89339, 10071, -12509, -87074, 86098, 196524, 81490},
      {70233, -21277, 21943, 81120, -76249, 76109, 81490, 185326}};
  return IntegerGramLattice(
      "SC8", &kGram[0][0], 8,
      "found by spherecover optimize-lattice E8 --starts 1 --seed 1 --perturbation 0.01 "
      "--max-outer 20 with the first Newton polish (commit 0e3a17c; the final polish "
      "reaches 3.372501 from the same command); Gram at covering radius 1 scaled by 1e5 "
      "and rounded to integers (docs/lattices.md)");
}

// Seconds of ComputeVoronoiCellInWeylChamber for the Coxeter lattice A_n^r
// (Release, one core of a shared two-core machine), 0 where it was not run
// to the end. The cost grows with the 2^n classes of L/2L whose minima give
// the relevant vectors, and with the cut's vertices. From 17 dimensions on
// the 2 x 2^16 or more inequalities exceed the exact pivoting's 65535 rows
// (PolytopeVerticesByPivoting), and cddlib's double description of cells
// that size was not tried.
double WeylChamberCost(int n, int r) {
  struct Cost {
    int n, r;
    double seconds;
  };
  static const Cost kCosts[] = {
      {9, 2, 0.04},  {9, 5, 0.13},  {11, 2, 0.15}, {11, 3, 0.22}, {11, 4, 0.64},
      {11, 6, 1.1},  {13, 2, 1.3},  {13, 7, 20.5}, {14, 3, 3.5},  {14, 5, 19.2},
      {15, 2, 12.8}, {15, 4, 23.0}, {15, 8, 334},
  };
  for (const Cost& c : kCosts)
    if (c.n == n && c.r == r) return c.seconds;
  return 0;
}

std::vector<CatalogEntry> Define() {
  std::vector<CatalogEntry> e;
  auto voronoi_or = [](int n) {
    return n <= 8 ? RadiusMethod::kVoronoi : RadiusMethod::kLiterature;
  };
  for (int n = 1; n <= 24; ++n) {
    e.push_back({"Z" + std::to_string(n), [n] { return MakeZn(n); }, voronoi_or(n), Q(n, 4),
                 Natural([n] { return Constant(n, 0.5); }), kSplagZn});
    const int a = (n + 1) / 2;
    e.push_back({"A" + std::to_string(n) + "*", [n] { return MakeAnStar(n); }, voronoi_or(n),
                 Q(std::int64_t{n} * (n + 2), 12 * (n + 1)), Natural([n] {
                   // A vertex of the permutohedral Voronoi cell: all vertices
                   // are equivalent, so each is a deep hole.
                   Eigen::VectorXd y(n + 1);
                   for (int i = 0; i <= n; ++i) y(i) = (0.5 * n - i) / (n + 1);
                   return y;
                 }),
                 kSplagAnStar});
    e.push_back({"A" + std::to_string(n), [n] { return MakeAn(n); }, voronoi_or(n),
                 Q(std::int64_t{a} * (n + 1 - a), n + 1), Natural([n, a] {
                   Eigen::VectorXd y(n + 1);
                   for (int i = 0; i <= n; ++i)
                     y(i) = i < a ? double(n + 1 - a) / (n + 1) : -double(a) / (n + 1);
                   return y;
                 }),
                 kSplagAn});
    if (n >= 3) {
      e.push_back({"D" + std::to_string(n) + "*", [n] { return MakeDnStar(n); }, voronoi_or(n),
                   n % 2 == 0 ? Q(n, 8) : Q(2 * n - 1, 16), Natural([n] {
                     Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
                     for (int i = 0; i < n / 2; ++i) y(i) = 0.5;
                     if (n % 2) y(n / 2) = 0.25;
                     return y;
                   }),
                   kSplagDnStar});
      e.push_back({"D" + std::to_string(n), [n] { return MakeDn(n); }, voronoi_or(n), Q(n, 4),
                   Natural([n] { return Constant(n, 0.5); }), kSplagDn});
    }
  }
  e.push_back({"E6", MakeE6, RadiusMethod::kVoronoi, std::nullopt, nullptr, ""});
  e.push_back({"E6*", MakeE6Star, RadiusMethod::kVoronoi, std::nullopt, nullptr, ""});
  e.push_back({"E7", MakeE7, RadiusMethod::kVoronoi, std::nullopt, nullptr, ""});
  e.push_back({"E7*", MakeE7Star, RadiusMethod::kVoronoi, std::nullopt, nullptr, ""});
  e.push_back({"E8", MakeE8, RadiusMethod::kVoronoi, std::nullopt, nullptr, ""});
  // Coxeter lattices up to n = 21, the last dimension in which one is a
  // record holder (Dutour Sikiric, Schuermann & Vallentin 2008, Table 2);
  // MakeCoxeter builds any other on demand.
  for (int n = 2; n <= 21; ++n) {
    for (int r = 2; r <= n; ++r) {
      if ((n + 1) % r != 0) continue;
      CatalogEntry c{"A" + std::to_string(n) + "^" + std::to_string(r),
                     [n, r] { return MakeCoxeter(n, r); },
                     n <= 8 ? RadiusMethod::kVoronoi : RadiusMethod::kLowerBound,
                     std::nullopt,
                     nullptr,
                     ""};
      if (n >= 9 && WeylChamberCost(n, r) > 0) {
        // The Voronoi cell cut to the Weyl chamber: the symmetric group
        // S_(n+1) leaves about (n+1)! times fewer vertices
        // (ComputeVoronoiCellInWeylChamber). A9^5, A11^4 and A13^7 are the
        // records of 9, 11 and 13 dimensions (Schuermann & Vallentin 2006,
        // Table 1).
        c.method = RadiusMethod::kVoronoi;
        c.weyl_chamber = true;
        c.long_certificate = WeylChamberCost(n, r) > 5;
        // The rows of data/tables and data/study of 9 dimensions are
        // computed with A9^5; those of 11-15, whose recomputation takes
        // hours, with A_n*, so A11^4, A13^7, A14^5 and A15^8 (thinner than
        // A_n*) are not best_covering(n) yet (docs/lattices.md).
        c.best_covering_candidate = n == 9;
      }
      e.push_back(std::move(c));
    }
  }
  e.push_back({"SC6", MakeSc6, RadiusMethod::kVoronoi, std::nullopt, nullptr, ""});
  // Its cell is beyond the fast pivoting, and cddlib did not finish a
  // similar 8-D cell in 12 CPU minutes: a Delaunay certificate instead.
  e.push_back({"SC8", MakeSc8, RadiusMethod::kDelaunay, std::nullopt, nullptr, ""});
  e.push_back({"Lambda22", MakeLambda22, RadiusMethod::kLowerBound, std::nullopt, nullptr, ""});
  // The duals of the sections of Leech are the projections of Leech (Leech
  // is unimodular, and (L cap V)* = pi_V(L*) for a subspace V spanned by
  // lattice vectors), so rho(Lambda23*), rho(Lambda22*) <= rho(Leech) =
  // sqrt 2: every point of V is within sqrt 2 of a Leech point, and
  // projecting onto V moves neither closer to the other. Their exact radii
  // are not known to this project (the adversarial search finds 31/16 and
  // 11/6), but the bound is certified and, scaled to eps, gives valid covers
  // much thinner than A23*'s and A22*'s. tests/lattice/catalog_test.cc checks
  // pi(Leech) within each lattice independently of the construction.
  const std::string projection =
      "upper bound rho^2 <= 2 = rho(Leech)^2: the lattice is the orthogonal projection of "
      "Leech (unimodular) onto the span, and projection does not increase distances (Conway, "
      "Parker & Sloane 1982 for rho(Leech) = sqrt 2; SPLAG ch. 6 for the laminated lattices)";
  e.push_back(
      {"Lambda22*", MakeLambda22Star, RadiusMethod::kUpperBound, Q(2), nullptr, projection});
  e.push_back({"Lambda23", MakeLambda23, RadiusMethod::kLowerBound, std::nullopt, nullptr, ""});
  e.push_back(
      {"Lambda23*", MakeLambda23Star, RadiusMethod::kUpperBound, Q(2), nullptr, projection});
  e.push_back({"Leech", MakeLeech, RadiusMethod::kLiterature, Q(2),
               Natural([] { return Constant(24, 1.0 / std::sqrt(8.0)); }),
               "Conway, Parker & Sloane, \"The covering radius of the Leech lattice\", Proc. R. "
               "Soc. Lond. A 380 (1982): rho = sqrt 2 times the packing radius; deep hole "
               "(1^24)/sqrt 8 of type A1^24"});
  return e;
}

double DecoderDistanceSquared(const ClosestPointDecoder& decoder, const Eigen::VectorXd& x) {
  return (x - decoder.Closest(x)).squaredNorm();
}

}  // namespace

const std::vector<CatalogEntry>& CatalogDefinition() {
  static const std::vector<CatalogEntry> entries = Define();
  return entries;
}

LatticeCheckReport CheckLattice(const Lattice& lattice, const CertifyOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InvalidArgumentError("CheckLattice: " + why);
  LatticeCheckReport r;
  r.name = lattice.name();
  r.dim = lattice.dim();
  const auto decoder = MakeDecoder(lattice);
  std::ostringstream msg;
  std::optional<double> rho2;
  Eigen::VectorXd hole;
  const bool exact = lattice.dim() <= options.voronoi_max_dim;
  bool by_delaunay = false;
  if (exact) {
    const ExactRadiusResult e =
        ComputeCoveringRadiusExactly(lattice, options.exact, options.voronoi_max_dim);
    if (!e.certified) {
      r.method = "delaunay";
      r.consistent = false;
      r.message = "the Delaunay certificate failed: " + e.delaunay->failure;
      return r;
    }
    rho2 = e.radius.squared;
    hole = e.radius.deep_hole;
    by_delaunay = !e.cell.has_value();
    r.method = by_delaunay ? "delaunay" : "voronoi";
    if (e.cell) {
      r.voronoi_vertices = e.cell->num_vertices;
      r.relevant_vectors = e.cell->num_relevant_vectors;
    } else {
      r.delaunay_simplices = e.delaunay->num_simplex_classes;
    }
  }
  if (exact) {
    if (const auto& stored = lattice.covering_radius();
        stored && stored->certificate != RadiusCertificate::kUnknown) {
      if (std::abs(stored->squared - *rho2) > 1e-9 * std::max(1.0, *rho2) &&
          stored->certificate != RadiusCertificate::kLowerBound) {
        msg << "stored squared covering radius " << stored->squared << " disagrees with the "
            << (by_delaunay ? "Delaunay certificate's " : "Voronoi cell's ") << *rho2 << "; ";
      }
    }
  } else if (const auto& stored = lattice.covering_radius();
             stored && stored->certificate != RadiusCertificate::kUnknown) {
    rho2 = stored->squared;
    hole = stored->deep_hole;
    r.method = ToString(stored->certificate);
  } else {
    r.method = "adversarial_only";
  }
  AdversarialResult adv = AdversarialCoveringSearch(lattice, *decoder, options.adversarial);
  r.adversarial_max = std::sqrt(adv.max_distance_squared);
  r.samples = adv.samples;
  if (hole.size() == lattice.dim())
    r.deep_hole_distance = std::sqrt(DecoderDistanceSquared(*decoder, hole));
  bool ok = msg.str().empty();
  if (rho2) {
    r.covering_radius = std::sqrt(*rho2);
    const double tol = 1e-9 * std::max(1.0, r.covering_radius);
    const bool is_bound =
        lattice.covering_radius() &&
        lattice.covering_radius()->certificate == RadiusCertificate::kLowerBound &&
        r.method != "voronoi" && r.method != "delaunay";
    if (hole.size() == lattice.dim() && std::abs(r.deep_hole_distance - r.covering_radius) > tol) {
      msg << "the deep hole is at distance " << r.deep_hole_distance << ", not "
          << r.covering_radius << "; ";
      ok = false;
    }
    if (!is_bound && r.adversarial_max > r.covering_radius + tol) {
      msg << "adversarial search found distance " << r.adversarial_max
          << " beyond the covering radius " << r.covering_radius << "; ";
      ok = false;
    }
  } else {
    r.covering_radius = r.adversarial_max;
  }
  r.consistent = ok;
  r.message = ok ? "consistent" : msg.str();
  return r;
}

Lattice BuildCatalogLattice(const CatalogEntry& entry, const CertifyOptions& options) {
  if (std::string why; !options.IsValid(&why)) {
    throw InvalidArgumentError("BuildCatalogLattice: " + why);
  }
  Lattice l = entry.build();
  if (l.name() != entry.name) {
    throw std::logic_error("catalog entry '" + entry.name + "' built lattice '" + l.name() + "'");
  }
  const ShortestVector sv = FindShortestVector(l);
  l.set_min_norm(sv.norm, sv.exact_norm);
  CoveringRadius rho;
  const auto decoder = MakeDecoder(l);
  switch (entry.method) {
    case RadiusMethod::kVoronoi: {
      VoronoiOptions vo;
      vo.max_dim = options.voronoi_max_dim;
      if (entry.weyl_chamber) {
        vo.max_dim = 21;  // VoronoiRelevantVectors' limit
        rho = CoveringRadiusFromCell(ComputeVoronoiCellInWeylChamber(l, vo));
      } else {
        rho = CoveringRadiusFromCell(ComputeVoronoiCell(l, vo));
      }
      break;
    }
    case RadiusMethod::kDelaunay: {
      if (entry.witness_perturbation > 0) {
        DelaunayCertificateOptions dopt;
        dopt.max_dim = 10;  // ComputeDelaunayTriangulation's limit
        dopt.witness_perturbation = entry.witness_perturbation;
        const DelaunayCertificate d = CertifyCoveringRadiusByDelaunay(l, dopt);
        if (!d.certified)
          throw std::runtime_error(entry.name + ": the Delaunay certificate failed: " + d.failure);
        rho = CoveringRadiusFromDelaunay(d);
        break;
      }
      const ExactRadiusResult e =
          ComputeCoveringRadiusExactly(l, ExactRadiusMethod::kDelaunay, options.voronoi_max_dim);
      if (!e.certified) {
        throw std::runtime_error(entry.name +
                                 ": the Delaunay certificate failed: " + e.delaunay->failure);
      }
      rho = e.radius;
      break;
    }
    case RadiusMethod::kLiterature: {
      rho.squared_exact = entry.literature_radius_squared;
      rho.squared = entry.literature_radius_squared->ToDouble();
      rho.deep_hole = entry.literature_deep_hole(l);
      // Rescale the deep hole onto the exact radius: it was given in floating
      // natural coordinates, and the file validation compares its norm.
      rho.certificate = RadiusCertificate::kLiterature;
      rho.source = entry.source;
      const double d2 = DecoderDistanceSquared(*decoder, rho.deep_hole);
      if (std::abs(d2 - rho.squared) > 1e-9 * std::max(1.0, rho.squared)) {
        std::ostringstream os;
        os << entry.name << ": the literature deep hole is at squared distance " << d2
           << " from the lattice, not " << rho.squared;
        throw std::runtime_error(os.str());
      }
      // Translate the deep hole so that the origin is a nearest point: the
      // file stores it as a vector whose norm is the covering radius.
      rho.deep_hole -= decoder->Closest(rho.deep_hole);
      const AdversarialResult adv = AdversarialCoveringSearch(l, *decoder, options.adversarial);
      if (adv.max_distance_squared > rho.squared * (1 + 1e-9)) {
        std::ostringstream os;
        os << entry.name << ": adversarial search found squared distance "
           << adv.max_distance_squared << " beyond the literature value " << rho.squared;
        throw std::runtime_error(os.str());
      }
      break;
    }
    case RadiusMethod::kUpperBound: {
      // A proven bound; the adversarial search must stay below it (else the
      // proof or the construction is wrong), and its best point is reported
      // as a lower bound, so the reader sees the interval.
      rho.squared_exact = entry.literature_radius_squared;
      rho.squared = entry.literature_radius_squared->ToDouble();
      rho.certificate = RadiusCertificate::kUpperBound;
      AdversarialOptions ao = options.adversarial;
      if (l.dim() > 12) ao.random_starts = std::min<std::int64_t>(ao.random_starts, 16);
      const AdversarialResult adv = AdversarialCoveringSearch(l, *decoder, ao);
      if (adv.max_distance_squared > rho.squared * (1 + 1e-9)) {
        std::ostringstream os;
        os << entry.name << ": adversarial search found squared distance "
           << adv.max_distance_squared << " beyond the proven bound " << rho.squared;
        throw std::runtime_error(os.str());
      }
      std::ostringstream os;
      os << entry.source << "; the adversarial search (" << adv.samples << " decoder calls, seed "
         << adv.seed << ") reached rho^2 >= " << std::setprecision(9) << adv.max_distance_squared;
      rho.source = os.str();
      break;
    }
    case RadiusMethod::kLowerBound: {
      // Only a lower bound comes out, whatever the budget; in high dimension
      // the generic decoder costs up to a millisecond a call, so the search
      // is shortened there (the sample count is stored with the result).
      AdversarialOptions ao = options.adversarial;
      if (l.dim() > 12) ao.random_starts = std::min<std::int64_t>(ao.random_starts, 16);
      const AdversarialResult adv = AdversarialCoveringSearch(l, *decoder, ao);
      rho.squared = adv.max_distance_squared;
      rho.deep_hole = adv.point - decoder->Closest(adv.point);
      rho.squared = rho.deep_hole.squaredNorm();
      rho.certificate = RadiusCertificate::kLowerBound;
      std::ostringstream os;
      os << "lower bound only: neither computable here (n > 8) nor found in the literature; "
            "adversarial search, "
         << adv.samples << " decoder calls, seed " << adv.seed;
      rho.source = os.str();
      break;
    }
  }
  l.set_covering_radius(rho);
  return l;
}

Catalog Catalog::Load(const std::string& directory) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(directory)) throw DataFileError(directory, "", "not a directory");
  std::vector<std::string> files;
  for (const auto& p : fs::directory_iterator(directory))
    if (p.path().extension() == ".json") files.push_back(p.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw DataFileError(directory, "", "holds no *.json lattice files");
  Catalog c;
  // Every name and alias names one lattice: Find() would silently take the
  // first file's, whichever that is.
  std::map<std::string, std::string> owner;  // name or alias -> file
  for (const auto& f : files) {
    c.lattices_.push_back(ReadLatticeFile(f));
    const Lattice& l = c.lattices_.back();
    std::vector<std::pair<std::string, std::string>> names{{"name", l.name()}};
    for (const std::string& a : l.aliases()) names.emplace_back("aliases", a);
    for (const auto& [field, name] : names) {
      const auto [it, fresh] = owner.emplace(name, f);
      if (!fresh && it->second != f) {
        throw DataFileError(f, field, "'" + name + "' already names a lattice of " + it->second);
      }
    }
  }
  return c;
}

const Catalog& Catalog::Default() {
  static const Catalog catalog = Load(DataDirectory() + "/lattices");
  return catalog;
}

const Lattice* Catalog::Find(const std::string& name) const {
  for (const auto& l : lattices_) {
    if (l.name() == name) return &l;
    for (const auto& a : l.aliases())
      if (a == name) return &l;
  }
  return nullptr;
}

const Lattice& Catalog::Get(const std::string& name) const {
  if (const Lattice* l = Find(name)) return *l;
  std::ostringstream os;
  os << "lattice: unknown name '" << name << "'";
  std::vector<std::string> close;
  for (const auto& l : lattices_)
    if (!name.empty() && l.name().rfind(name.substr(0, 1), 0) == 0 && close.size() < 8)
      close.push_back(l.name());
  if (!close.empty()) {
    os << " (known names include";
    for (const auto& s : close) os << ' ' << s;
    os << "; `spherecover lattices` lists all)";
  }
  throw InvalidArgumentError(os.str());
}

const Lattice& Catalog::BestCovering(int n) const {
  if (n < 1 || n > 24) {
    throw InvalidArgumentError("best_covering: dimension n = " + std::to_string(n) +
                               " is not in 1..24");
  }
  // Ties (A2 and A2* are the same lattice up to similarity) go to the entry
  // that comes first in CatalogDefinition(), which lists duals before the
  // root lattices so that the conventional name wins (A2*, "hexagonal").
  auto rank = [](const Lattice& l) {
    const auto& def = CatalogDefinition();
    for (std::size_t i = 0; i < def.size(); ++i)
      if (def[i].name == l.name()) return i;
    return def.size();
  };
  auto candidate = [](const Lattice& l) {
    for (const CatalogEntry& e : CatalogDefinition())
      if (e.name == l.name()) return e.best_covering_candidate;
    return true;
  };
  const Lattice* best = nullptr;
  for (const auto& l : lattices_) {
    if (l.dim() != n || !l.thickness() || !candidate(l)) continue;
    if (!best) {
      best = &l;
      continue;
    }
    const double a = *l.thickness(), b = *best->thickness();
    if (a < b * (1 - 1e-9) || (a <= b * (1 + 1e-9) && rank(l) < rank(*best))) best = &l;
  }
  if (!best) {
    throw InvalidArgumentError("best_covering: the catalog has no certified lattice of dimension " +
                               std::to_string(n));
  }
  return *best;
}

const Lattice& Catalog::Resolve(const std::string& name, int dim) const {
  if (name == "best") return BestCovering(dim);
  const Lattice& l = Get(name);
  if (dim > 0 && l.dim() != dim) {
    throw InvalidArgumentError("lattice '" + name + "' has dimension " + std::to_string(l.dim()) +
                               ", but --dim is " + std::to_string(dim));
  }
  return l;
}

const Lattice& best_covering(int n) { return Catalog::Default().BestCovering(n); }

std::vector<const Lattice*> CertifiedLattices(const Catalog& catalog, int dim) {
  std::vector<const Lattice*> out;
  for (const Lattice& lattice : catalog.lattices()) {
    if (lattice.dim() != dim || !lattice.covering_radius()) continue;
    const RadiusCertificate c = lattice.covering_radius()->certificate;
    if (c == RadiusCertificate::kComputed || c == RadiusCertificate::kLiterature ||
        c == RadiusCertificate::kUpperBound) {
      out.push_back(&lattice);
    }
  }
  return out;
}

bool PreferOnTie(const Lattice& a, const Lattice& b, const Lattice& best) {
  if ((&a == &best) != (&b == &best)) return &a == &best;
  const double inf = std::numeric_limits<double>::infinity();
  const double ta = a.thickness().value_or(inf);
  const double tb = b.thickness().value_or(inf);
  if (ta != tb) return ta < tb;
  return a.name() < b.name();
}

}  // namespace spherecover
