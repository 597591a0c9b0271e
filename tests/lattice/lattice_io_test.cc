// Copyright 2026 The spherecover Authors.
//
// Lattice files: every malformed input gets a DataFileError naming the file
// and the field; valid files round-trip in both formats.
#include "spherecover/lattice/lattice_io.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "spherecover/core/error.h"
#include "spherecover/lattice/constructions.h"

namespace spherecover {
namespace lattice_io_test {

using nlohmann::json;

json A2File() {
  Lattice l = MakeAnStar(2);
  l.set_min_norm(2.0 / 3, Rational(2, 3));
  CoveringRadius rho;
  rho.squared = 2.0 / 9;
  rho.squared_exact = Rational(2, 9);
  rho.certificate = RadiusCertificate::kLiterature;
  // A vertex of the hexagonal Voronoi cell, as in the catalog.
  rho.deep_hole = l.FromNatural(Eigen::Vector3d(1.0 / 3, 0, -1.0 / 3));
  rho.source = "test";
  l.set_covering_radius(rho);
  return json::parse(LatticeToJson(l));
}

// Expects a DataFileError whose message names `field` and the file.
void ExpectFieldError(const json& j, const std::string& field) {
  try {
    LatticeFromJson(j.dump(), "bad.json");
    ADD_FAILURE() << "no error for field " << field << " in " << j.dump();
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
}

TEST(LatticeIoTest, RoundTripIsExact) {
  const json j = A2File();
  const Lattice l = LatticeFromJson(j.dump(), "a2.json");
  EXPECT_EQ(l.name(), "A2*");
  EXPECT_EQ(*l.exact_det(), Rational(1, 3));
  EXPECT_EQ(LatticeToJson(l), j.dump(1) + "\n");
  EXPECT_NEAR(*l.thickness(), 1.2091995761561452, 1e-12);  // 2 pi / (3 sqrt 3)
}

TEST(LatticeIoTest, EveryMalformedFieldIsNamed) {
  {
    json j = A2File();
    j["format"] = "spherecover-lattice/9";
    ExpectFieldError(j, "format");
  }
  {
    json j = A2File();
    j["gram"][0][1] = "1/7";  // not symmetric
    ExpectFieldError(j, "gram");
  }
  {
    json j = A2File();
    j["gram"] = json::array({json::array({"1", "2"}), json::array({"2", "1"})});  // indefinite
    ExpectFieldError(j, "gram");
  }
  {
    json j = A2File();
    j["gram"] = json::array({json::array({"1"})});  // wrong size for dim 2
    ExpectFieldError(j, "gram");
  }
  {
    json j = A2File();
    j["gram"][1][1] = "nan";
    ExpectFieldError(j, "gram[1][1]");
  }
  {
    json j = A2File();
    j["det"] = "1/2";
    ExpectFieldError(j, "det");
  }
  {
    json j = A2File();
    j["thickness"] = 1.3;
    ExpectFieldError(j, "thickness");
  }
  {
    // A consistent but false radius: 3/4 of A2*'s 2/9 gives thickness
    // pi sqrt(3) / 6 = 0.907 < 1, which no covering has.
    json j = A2File();
    j["covering_radius_squared"] = "1/6";
    j.erase("deep_hole_coefficients");
    j.erase("thickness");
    j.erase("normalized_thickness");
    ExpectFieldError(j, "covering_radius_squared");
  }
  {
    // A2*'s minimum is 2/3; 1 exceeds the norm of a basis vector (the Gram
    // diagonal, 2/3), and 1/10 is below its shortest Gram-Schmidt length
    // (1/2 = (2/3) (3/4)).
    for (const char* wrong : {"1", "1/10"}) {
      json j = A2File();
      j["min_norm"] = wrong;
      ExpectFieldError(j, "min_norm");
    }
  }
  {
    json j = A2File();
    j["dim"] = 0;
    ExpectFieldError(j, "dim");
  }
  {
    json j = A2File();
    j["certificate"] = "trust-me";
    ExpectFieldError(j, "certificate");
  }
  {
    json j = A2File();
    j.erase("name");
    ExpectFieldError(j, "name");
  }
  EXPECT_THROW(LatticeFromJson("{\"format\": ", "t.json"), DataFileError);
  EXPECT_THROW(LatticeFromJson("", "t.json"), DataFileError);
}

TEST(LatticeIoTest, NebeSloaneFullAndLowerTriangle) {
  const Lattice e8 = MakeE8();
  for (bool lower : {false, true}) {
    const std::string text = LatticeToNebeSloane(e8, lower);
    EXPECT_NE(text.find(lower ? "%GRAM 8 0" : "%GRAM 8 8"), std::string::npos);
    const Lattice back = LatticeFromNebeSloane(text, "E8", "e8.gram");
    EXPECT_EQ(*back.exact_gram(), *e8.exact_gram());
  }
  // The catalogue's own layout: a %GRAM header, entries across lines, other
  // % lines ignored, decimals allowed.
  const Lattice d = LatticeFromNebeSloane(
      "%NAME hex\n%GRAM 2 0\n1\n0.5 1\n%COVERING_NORM 1/3\n%END\n", "hex", "hex.gram");
  EXPECT_EQ((*d.exact_gram())(1, 0), Rational(1, 2));
  EXPECT_NEAR(d.covering_radius()->squared, 1.0 / 3, 1e-15);
}

TEST(LatticeIoTest, NebeSloaneErrorsNameTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"1 0\n0 1\n", "%GRAM"},                    // no header
      {"%GRAM 2 2\n1 0 0\n", "%GRAM"},            // truncated
      {"%GRAM 2 5\n1 0 0 1\n", "%GRAM"},          // bad header
      {"%GRAM 2 2\n1 0 1 1\n", "%GRAM"},          // not symmetric
      {"%GRAM 2 2\n1 x 0 1\n", "%GRAM entry 2"},  // not a number
      {"%GRAM 2 0\n1\n2 1\n", "%GRAM"},           // not positive definite
      {"%GRAM 1 1\n1\n%COVERING_NORM -1\n", "%COVERING_NORM"},
  };
  for (const auto& [text, field] : cases) {
    try {
      LatticeFromNebeSloane(text, "x", "x.gram");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const DataFileError& e) {
      EXPECT_EQ(e.field(), field) << text << " -> " << e.what();
    }
  }
}

// A bad header names the line and echoes what was read, so the user can see
// the value at fault (issue 6: errors name the field and the value).
TEST(LatticeIoTest, NebeSloaneBadHeaderEchoesTheValue) {
  const std::pair<const char*, const char*> cases[] = {
      {"%GRAM 2 5\n1 0 0 1\n", "line 1: got '%GRAM 2 5'"},
      {"%NAME q\n%GRAM 99 99\n", "line 2: got '%GRAM 99 99'"},
      {"%GRAM\n1\n", "line 1: got '%GRAM',"},
      {"%GRAM two 2\n", "got '%GRAM two 2'"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      LatticeFromNebeSloane(text, "x", "x.gram");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const DataFileError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

// Found with the fuzzing work (tests/fuzz, tools/run.sh fuzz): each used to
// escape as a json::exception or abort inside GMP instead of being rejected
// with a DataFileError. The same inputs are in tests/fuzz/corpus.
TEST(LatticeIoTest, FuzzerFindingsAreDataFileErrors) {
  const std::string head =
      R"({"format": "spherecover-lattice/1", "name": "x", "dim": 1, "gram": [["1"]])";
  const std::pair<std::string, const char*> json_cases[] = {
      {head + R"(, "det": 1e400})", ""},  // number overflow (json out_of_range)
      {head + R"(, "gram_exact": "yes"})", "gram_exact"},
      {head + R"(, "aliases": 3})", "aliases"},
      {head + R"(, "aliases": ["a", 2]})", "aliases"},
      {head + R"(, "construction": 3})", "construction"},
      {head + R"(, "covering_radius_squared": "1/4", "certificate": "computed", "source": 1})",
       "source"},
      {head + R"(, "natural_basis": [[1]], "family": 1})", "family"},
  };
  for (const auto& [text, field] : json_cases) {
    try {
      LatticeFromJson(text, "bad.json");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const DataFileError& e) {
      EXPECT_EQ(e.field(), field) << text << " -> " << e.what();
    }
  }
  // A decimal exponent of LONG_MIN made Rational::Parse hand GMP a negative
  // power and abort; such a number is now read as a double (here 0: the
  // Gram is then not positive definite) or as a finite decimal.
  EXPECT_THROW(LatticeFromNebeSloane("%GRAM 1 1\n1e-9223372036854775808\n", "x", "x.gram"),
               DataFileError);
  EXPECT_THROW(LatticeFromNebeSloane("%GRAM 1 1\n1.5e-9223372036854775808\n", "x", "x.gram"),
               DataFileError);
  // Finite entries whose symmetrisation (G + G') / 2 overflows used to give
  // a lattice with an infinite Gram (tests/fuzz/nebe_sloane_fuzzer.cc).
  try {
    LatticeFromNebeSloane("%GRAM 2 2\n1.41e308 0.3\n0.3 2.7182\n", "x", "x.gram");
    ADD_FAILURE() << "accepted an entry of 1.41e308";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.field(), "%GRAM") << e.what();
  }
  // A token that is not UTF-8 used to make the error message itself throw
  // json::type_error 316 (tests/fuzz/nebe_sloane_fuzzer.cc).
  const std::string not_utf8("%GRAM 1 1\n1e999\0\xff\n", 18);
  try {
    LatticeFromNebeSloane(not_utf8, "x", "x.gram");
    ADD_FAILURE() << "accepted an infinite entry";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.field(), "%GRAM entry 1") << e.what();
  }
  // A singular Gram given in floating point passed the Cholesky test on
  // rounding (pivot ~1e-16), while the same integers written exactly were
  // rejected; and "1\0\0" was read as 1 (tests/fuzz/nebe_sloane_fuzzer.cc).
  try {
    LatticeFromJson(R"({"format": "spherecover-lattice/1", "name": "x", "dim": 4,
        "gram": [[2, 1, 1, 1], [1, 1, 1, 0], [1, 1, 2, 1], [1, 0, 1, 2]]})",
                    "bad.json");
    ADD_FAILURE() << "accepted a singular floating Gram";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.field(), "gram") << e.what();
  }
  try {
    LatticeFromNebeSloane(std::string("%GRAM 1 1\n1\0\0\n", 14), "x", "x.gram");
    ADD_FAILURE() << "accepted 1\\0\\0 as a number";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.field(), "%GRAM entry 1") << e.what();
  }
  // Seven exponent digits: read by strtod, not as an exact rational.
  const Lattice small = LatticeFromNebeSloane("%GRAM 1 1\n1e-0000003\n", "x", "x.gram");
  EXPECT_DOUBLE_EQ(small.gram()(0, 0), 1e-3);
  EXPECT_FALSE(small.exact_gram().has_value());
}

// Scales far from 1 defeat the library's absolute tolerances (Z^3 scaled by
// 1e-40 ran 22 s and 1.5 GB in the enumeration before failing, by 1e40 the
// decoder refused its own queries): refused when read, naming the file.
TEST(LatticeIoTest, ExtremeScalesAreRefusedWhenRead) {
  for (const char* entry : {"1e-300", "1e-40", "1e-13", "1e13", "1e40"}) {
    const std::string text =
        std::string("%GRAM 3 0\n") + entry + "\n0 " + entry + "\n0 0 " + entry + "\n";
    try {
      LatticeFromNebeSloane(text, "x", "x.gram");
      ADD_FAILURE() << "accepted scale " << entry;
    } catch (const DataFileError& e) {
      EXPECT_EQ(e.field(), "%GRAM") << e.what();
      EXPECT_NE(std::string(e.what()).find("outside [1e-12, 1e12]"), std::string::npos) << e.what();
    }
  }
  for (const char* entry : {"1e-12", "1e12"}) {  // the ends of the range
    const std::string text =
        std::string("%GRAM 3 0\n") + entry + "\n0 " + entry + "\n0 0 " + entry + "\n";
    EXPECT_NO_THROW(LatticeFromNebeSloane(text, "x", "x.gram")) << entry;
  }
}

}  // namespace lattice_io_test
}  // namespace spherecover
