// Copyright 2026 The spherecover Authors.
//
// The committed catalog (data/lattices) against the code: every entry is
// regenerated from its construction and compared with its file, so the data
// cannot drift. Then properties of the catalog as a whole, against
// literature oracles that the library does not compute.
#include "spherecover/lattice/catalog.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "file_util.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice_io.h"

namespace spherecover {
namespace catalog_test {

using nlohmann::json;

const std::string kDir = std::string(SPHERECOVER_TEST_DATA_DIR) + "/lattices";

std::string FileFor(const std::string& name) {
  std::string f;
  for (char c : name)
    f += c == '*' ? std::string("_dual") : c == '^' ? std::string("_r") : std::string(1, c);
  return kDir + "/" + f + ".json";
}

// Numbers compare to 1e-9 relative (floating search results may differ in
// the last bits between machines); everything else exactly.
void ExpectSameJson(const json& a, const json& b, const std::string& path) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), 1e-9 * std::max(1.0, std::abs(y)))
        << path << ": " << x << " vs " << y;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << path << ": " << a.dump() << " vs " << b.dump();
  if (a.is_object()) {
    for (auto it = b.begin(); it != b.end(); ++it) {
      ASSERT_TRUE(a.contains(it.key())) << path << "." << it.key() << " missing";
      ExpectSameJson(a.at(it.key()), it.value(), path + "." + it.key());
    }
    EXPECT_EQ(a.size(), b.size()) << path;
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i)
      ExpectSameJson(a[i], b[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

class RegenerateTest : public ::testing::TestWithParam<std::size_t> {};

TEST_P(RegenerateTest, FileMatchesConstruction) {
  const CatalogEntry& e = CatalogDefinition()[GetParam()];
  SCOPED_TRACE(e.name);
#ifdef SPHERECOVER_INSTRUMENTED
  // Lambda23 and Lambda22 took 128 s and 38 s under the sanitizers at commit
  // 11c7d71 (58 s and 20 s in Release, which runs them): their adversarial
  // lower-bound search
  // is the code that the Coxeter entries A_n^r of 9-21 dimensions run here.
  if (e.name == "Lambda22" || e.name == "Lambda23") {
    GTEST_SKIP() << e.name << ": sanitizer build; the Release suite regenerates it";
  }
#endif
  ASSERT_TRUE(std::ifstream(FileFor(e.name)))
      << "no file " << FileFor(e.name) << ": run `spherecover generate-lattices`";
  const std::string stored = testing::Slurp(FileFor(e.name));
  if (!e.long_certificate) {
    const Lattice l = BuildCatalogLattice(e);
    ExpectSameJson(json::parse(LatticeToJson(l)), json::parse(stored), e.name);
    return;
  }
  // A computation of more than a few seconds (A13^7's cell cut to the Weyl
  // chamber, 20 s) is rerun by `spherecover generate-lattices --only NAME`,
  // not here. Everything else is rebuilt and compared, and the
  // stored radius is checked both ways, independently of the certificate:
  // the stored deep hole is at exactly that distance from the lattice (an
  // exact decoder), so rho is at least it, and an adversarial search never
  // finds a point farther away.
  const Lattice file = ReadLatticeFile(FileFor(e.name));
  ASSERT_TRUE(file.covering_radius().has_value());
  const CoveringRadius& rho = *file.covering_radius();
  EXPECT_EQ(rho.certificate, RadiusCertificate::kComputed);
  EXPECT_EQ(rho.source.rfind("computed: ", 0), 0u) << rho.source;
  Lattice l = e.build();
  const ShortestVector sv = FindShortestVector(l);
  l.set_min_norm(sv.norm, sv.exact_norm);
  l.set_covering_radius(rho);
  ExpectSameJson(json::parse(LatticeToJson(l)), json::parse(stored), e.name);
  const auto decoder = MakeDecoder(l);
  ASSERT_EQ(rho.deep_hole.size(), l.dim());
  EXPECT_NEAR((rho.deep_hole - decoder->Closest(rho.deep_hole)).squaredNorm(), rho.squared,
              1e-9 * rho.squared);
  // The search of the lower-bound entries, 16 starts beyond 12 dimensions.
  AdversarialOptions ao = CertifyOptions{}.adversarial;
  if (l.dim() > 12) ao.random_starts = std::min<std::int64_t>(ao.random_starts, 16);
  const AdversarialResult adv = AdversarialCoveringSearch(l, *decoder, ao);
  EXPECT_LE(adv.max_distance_squared, rho.squared * (1 + 1e-9));
}

INSTANTIATE_TEST_SUITE_P(Catalog, RegenerateTest,
                         ::testing::Range<std::size_t>(0, CatalogDefinition().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& param_info) {
                           std::string s;
                           for (char c : CatalogDefinition()[param_info.param].name)
                             s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return s + "_" + std::to_string(param_info.param);
                         });

TEST(CatalogTest, EveryFileIsACatalogEntry) {
  const Catalog c = Catalog::Load(kDir);
  EXPECT_EQ(c.lattices().size(), CatalogDefinition().size());
}

TEST(CatalogTest, BestCoveringExistsForEveryDimensionAndIsCertified) {
  const Catalog c = Catalog::Load(kDir);
  for (int n = 1; n <= 24; ++n) {
    const Lattice& best = c.BestCovering(n);
    EXPECT_EQ(best.dim(), n);
    ASSERT_TRUE(best.covering_radius().has_value());
    EXPECT_NE(best.covering_radius()->certificate, RadiusCertificate::kLowerBound) << best.name();
    ASSERT_TRUE(best.thickness().has_value());
  }
  EXPECT_THROW(c.BestCovering(0), InvalidArgumentError);
  EXPECT_THROW(c.BestCovering(25), InvalidArgumentError);
}

// The upper-bound certificates of Lambda23* and Lambda22* rest on one fact:
// each contains the orthogonal projection of Leech onto its span, so it is a
// superlattice of pi(Leech) and its covering radius is at most pi(Leech)'s,
// which is at most Leech's, sqrt 2. This checks the containment directly:
// every Leech basis vector, projected (in natural coordinates, Z^24 / sqrt 8)
// off the minimal vectors v = (4, 4, 0^22) / sqrt 8 and w = (-4, 0, 4,
// 0^21) / sqrt 8 (SPLAG ch. 6), has integer coordinates in the lattice's
// basis. It is computed here from the natural bases alone, not from the
// construction. Then the consequence for best_covering.
TEST(CatalogTest, DualLaminatedLatticesContainTheProjectionOfLeech) {
  const Catalog c = Catalog::Load(kDir);
  const Lattice& leech = c.Get("Leech");
  ASSERT_EQ(leech.natural_basis().rows(), 24);
  ASSERT_EQ(leech.covering_radius()->certificate, RadiusCertificate::kLiterature);
  EXPECT_DOUBLE_EQ(leech.covering_radius()->squared, 2.0);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(24), w = Eigen::VectorXd::Zero(24);
  v(0) = v(1) = 4 / std::sqrt(8.0);
  w(0) = -4 / std::sqrt(8.0);
  w(2) = 4 / std::sqrt(8.0);
  struct Case {
    const char* name;
    int dim;
    Eigen::MatrixXd off;  // the vectors projected away, as columns
  };
  Eigen::MatrixXd vw(24, 2);
  vw << v, w;
  const Case cases[] = {{"Lambda23*", 23, v}, {"Lambda22*", 22, vw}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const Lattice& l = c.Get(k.name);
    ASSERT_EQ(l.dim(), k.dim);
    const Eigen::MatrixXd& m = l.natural_basis();  // 24 x dim
    ASSERT_EQ(m.rows(), 24);
    const Eigen::MatrixXd& a = k.off;
    const Eigen::MatrixXd proj =
        Eigen::MatrixXd::Identity(24, 24) - a * (a.transpose() * a).inverse() * a.transpose();
    // The lattice spans exactly the complement of the projected vectors.
    EXPECT_LT((a.transpose() * m).norm(), 1e-9);
    for (int i = 0; i < 24; ++i) {
      const Eigen::VectorXd p = proj * leech.natural_basis().col(i);
      const Eigen::VectorXd coeff = m.colPivHouseholderQr().solve(p);
      EXPECT_LT((m * coeff - p).norm(), 1e-9) << "column " << i << " not in the span";
      EXPECT_LT((coeff.array() - coeff.array().round()).abs().maxCoeff(), 1e-7)
          << "column " << i << " of pi(Leech) is not a lattice vector";
    }
    const auto& rho = l.covering_radius();
    ASSERT_TRUE(rho.has_value());
    EXPECT_EQ(rho->certificate, RadiusCertificate::kUpperBound);
    EXPECT_DOUBLE_EQ(rho->squared, 2.0);
    EXPECT_EQ(rho->deep_hole.size(), 0);  // a bound has no point attaining it
    // Certified thickness V_n 2^(n/2) / sqrt(det): det Lambda23* = 1/4 and
    // det Lambda22* = 1/12 (det Lambda23 = |v|^2 = 4, det Lambda22 = det of
    // the A2 Gram [[4, -2], [-2, 4]] = 12; SPLAG ch. 6 Table 6.1).
    const double det = k.dim == 23 ? 0.25 : 1.0 / 12;
    EXPECT_NEAR(l.det(), det, 1e-9);
    EXPECT_NEAR(*l.thickness(), UnitBallVolume(k.dim) * std::pow(2.0, k.dim / 2.0) / std::sqrt(det),
                1e-6 * *l.thickness());
    // In 23 dimensions the bound (22.07) is far below A23*'s 53.0, so
    // best_covering(23) is Lambda23*; in 22 it (52.3) is above A22*'s 44.4,
    // so A22* stays.
    const Lattice& an_star = c.Get("A" + std::to_string(k.dim) + "*");
    if (k.dim == 23) {
      EXPECT_LT(*l.thickness(), 0.6 * *an_star.thickness());
      EXPECT_EQ(c.BestCovering(k.dim).name(), k.name);
    } else {
      EXPECT_GT(*l.thickness(), *an_star.thickness());
      EXPECT_EQ(c.BestCovering(k.dim).name(), an_star.name());
    }
  }
}

// Where the literature's record holder is a lattice the catalog builds, the
// catalog's thickness must equal the record to 6 significant figures. The
// records are written here, independently of the library's table:
// Schuermann & Vallentin, Discrete Comput. Geom. 35 (2006), Table 1 (as
// reprinted in Arman, Bondarenko & Prymak, Canad. Math. Bull. 68 (2025),
// Table 3); A3* exactly 5 sqrt(5) pi / 24 (Bambah 1954); Leech V_24 2^12
// from the covering radius sqrt 2 (Conway, Parker & Sloane 1982).
TEST(CatalogTest, ThicknessEqualsTheRecordWhereTheCatalogHasTheRecordLattice) {
  const Catalog c = Catalog::Load(kDir);
  struct Record {
    int n;
    const char* holder;
    double theta;
  };
  // A9^5: its radius is certified here by a Delaunay certificate (rho^2 =
  // 24/25), and its thickness is the 9-D record to every printed digit.
  const Record records[] = {{2, "A2*", 1.209199},   {3, "A3*", 5 * std::sqrt(5.0) * M_PI / 24},
                            {4, "A4*", 1.765529},   {5, "A5*", 2.124286},
                            {9, "A9^5", 4.340185},  {10, "A10*", 5.251713},
                            {12, "A12*", 7.510113}, {24, "Leech", 7.903536}};
  for (const Record& r : records) {
    const Lattice& best = c.BestCovering(r.n);
    EXPECT_EQ(best.name(), r.holder) << r.n;
    EXPECT_NEAR(*best.thickness() / r.theta, 1.0, 5e-7) << r.holder;
    // The library's own literature table, printed by `lattices`, agrees.
    EXPECT_NEAR(*BestKnownCoveringRecord(r.n).thickness / r.theta, 1.0, 5e-7) << r.holder;
  }
}

// The Coxeter records of 11 and 13 dimensions (Schuermann & Vallentin 2006,
// Table 1: 5.598338 and 7.864060) are the thicknesses of A11^4 and A13^7,
// certified from their Voronoi cells cut to the Weyl chamber. They are not
// best_covering(n): the stored tables and study rows of those dimensions
// use A_n* (CatalogEntry::best_covering_candidate).
TEST(CatalogTest, TheCoxeterRecordsOf11And13DimensionsAreCertified) {
  const Catalog c = Catalog::Load(kDir);
  const struct {
    const char* name;
    double theta;
  } records[] = {{"A11^4", 5.598338}, {"A13^7", 7.864060}};
  for (const auto& r : records) {
    const Lattice& l = c.Get(r.name);
    ASSERT_TRUE(l.thickness().has_value()) << r.name;
    EXPECT_EQ(l.covering_radius()->certificate, RadiusCertificate::kComputed) << r.name;
    EXPECT_NEAR(*l.thickness() / r.theta, 1.0, 5e-7) << r.name;
    EXPECT_EQ(c.BestCovering(l.dim()).name(), "A" + std::to_string(l.dim()) + "*") << r.name;
  }
}

TEST(CatalogTest, ClosedFormsAgreeWithTheComputedVoronoiRadii) {
  // For n <= 8 the radii are computed from Voronoi cells; the closed forms
  // of SPLAG ch. 4 are independent oracles.
  const Catalog c = Catalog::Load(kDir);
  for (int n = 2; n <= 8; ++n) {
    const Lattice& a = c.Get("A" + std::to_string(n) + "*");
    EXPECT_EQ(a.covering_radius()->certificate, RadiusCertificate::kComputed);
    EXPECT_EQ(*a.covering_radius()->squared_exact, Rational(n * (n + 2), 12 * (n + 1))) << n;
  }
  EXPECT_EQ(*c.Get("E8").covering_radius()->squared_exact, Rational(1));
  EXPECT_EQ(*c.Get("D8").covering_radius()->squared_exact, Rational(2));
  EXPECT_EQ(*c.Get("D3").covering_radius()->squared_exact, Rational(1));
  EXPECT_EQ(*c.Get("D7*").covering_radius()->squared_exact, Rational(13, 16));
  EXPECT_EQ(*c.Get("E6*").covering_radius()->squared_exact, Rational(2, 3));
  EXPECT_EQ(*c.Get("E7*").covering_radius()->squared_exact, Rational(7, 8));
  // E6 and E7 (min norm 2): 4/3 and 3/2 (SPLAG ch. 4 sec. 8).
  EXPECT_EQ(*c.Get("E6").covering_radius()->squared_exact, Rational(4, 3));
  EXPECT_EQ(*c.Get("E7").covering_radius()->squared_exact, Rational(3, 2));
}

TEST(CatalogTest, NamesAndAliases) {
  const Catalog c = Catalog::Load(kDir);
  EXPECT_EQ(c.Get("hexagonal").name(), "A2*");
  EXPECT_EQ(c.Get("bcc").name(), "A3*");
  EXPECT_EQ(c.Get("Lambda24").name(), "Leech");
  EXPECT_EQ(c.Resolve("best", 2).name(), "A2*");
  EXPECT_THROW(c.Get("E9"), InvalidArgumentError);
  EXPECT_THROW(c.Resolve("E8", 7), InvalidArgumentError);
}

// A name or alias given by two files is refused with both files named: Find
// would otherwise return whichever file sorts first.
TEST(CatalogTest, ANameOfTwoLatticesIsRefused) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("catalog_names_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kDir + "/E8.json", dir / "E8.json");
  nlohmann::json d4 = nlohmann::json::parse(testing::Slurp(kDir + "/D4.json"));
  d4["aliases"] = nlohmann::json::array({"Gosset"});  // E8's alias
  std::ofstream(dir / "D4.json") << d4.dump();
  try {
    Catalog::Load(dir.string());
    ADD_FAILURE() << "two lattices named Gosset were accepted";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.field(), "aliases") << e.what();
    EXPECT_NE(std::string(e.what()).find("'Gosset' already names a lattice of"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(CertifyOptions, DefaultsAreValidAndABadFieldIsNamed) {
  std::string why;
  EXPECT_TRUE(CertifyOptions{}.IsValid(&why)) << why;
  CertifyOptions o;
  o.voronoi_max_dim = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("voronoi_max_dim must be >= 0, got -1"), std::string::npos) << why;
  o = CertifyOptions{};
  o.adversarial.random_starts = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("adversarial: options.random_starts"), std::string::npos) << why;
  EXPECT_THROW(CheckLattice(Catalog::Default().Get("E8"), o), InvalidArgumentError);
}

}  // namespace catalog_test
}  // namespace spherecover
