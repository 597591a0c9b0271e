// Copyright 2026 The spherecover Authors.
#include "spherecover/cover/cover_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"

namespace spherecover {
namespace cover_io_test {

using nlohmann::json;

BallCover SampleCover(bool ellipsoid) {
  BallCover cover;
  cover.ball.center = Eigen::Vector2d(0.25, -1.0 / 3.0);
  cover.ball.radius = 0.0275;
  if (ellipsoid) {
    cover.ball.P.resize(2, 2);
    cover.ball.P << 2.0, 0.1, 0.1, 1.0 / 7.0;
  }
  cover.eps = 0.0117;
  cover.centers.resize(2, 3);
  cover.centers << 0.1, 0.2, 0.3, -0.1, 1e-300, 0.123456789012345678;
  cover.method = "lattice:A2*:centered";
  cover.lattice = "A2*";
  cover.certificate.kind = CertificateKind::kEmpirical;
  cover.certificate.covered = true;
  cover.certificate.max_gap = 0.011699999;
  cover.certificate.witness = Eigen::Vector2d(0.26, -0.33);
  cover.certificate.samples = 20000;
  cover.certificate.seed = 18446744073709551615ull;
  cover.certificate.method = "empirical: test";
  return cover;
}

TEST(CoverIo, RoundTrip) {
  for (bool ellipsoid : {false, true}) {
    const BallCover a = SampleCover(ellipsoid);
    const Provenance p{"spherecover cover --dim 2", "9.9.9", 42};
    const std::string text = CoverToJson(a, p);
    EXPECT_EQ(text, CoverToJson(a, p));  // deterministic
    EXPECT_EQ(json::parse(text).at("format"), kCoverFormat);
    Provenance q;
    const BallCover b = CoverFromJson(text, "mem.json", &q);
    EXPECT_EQ(b.ball.center, a.ball.center);
    EXPECT_EQ(b.ball.radius, a.ball.radius);
    EXPECT_EQ(b.ball.P, a.ball.P);
    EXPECT_EQ(b.eps, a.eps);
    EXPECT_EQ(b.centers, a.centers);  // bit-exact doubles
    EXPECT_EQ(b.method, a.method);
    EXPECT_EQ(b.lattice, a.lattice);
    EXPECT_EQ(b.certificate.kind, a.certificate.kind);
    EXPECT_EQ(b.certificate.covered, a.certificate.covered);
    EXPECT_EQ(b.certificate.max_gap, a.certificate.max_gap);
    EXPECT_EQ(b.certificate.witness, a.certificate.witness);
    EXPECT_EQ(b.certificate.samples, a.certificate.samples);
    EXPECT_EQ(b.certificate.seed, a.certificate.seed);
    EXPECT_EQ(b.certificate.method, a.certificate.method);
    EXPECT_EQ(q.command, p.command);
    EXPECT_EQ(q.version, p.version);
    EXPECT_EQ(q.seed, p.seed);
    EXPECT_EQ(CoverToJson(b, q), text);
    EXPECT_TRUE(b.certificate.witness_attains_gap);
    EXPECT_FALSE(json::parse(text).at("certificate").contains("witness_attains_gap"));
  }
  // A witness that is only the deepest point known says so in the file, and
  // the flag survives the round trip; a flag that is not a boolean is named.
  BallCover deep = SampleCover(false);
  deep.certificate.witness_attains_gap = false;
  const std::string text = CoverToJson(deep, {});
  EXPECT_EQ(json::parse(text).at("certificate").at("witness_attains_gap"), false);
  EXPECT_FALSE(CoverFromJson(text, "mem.json").certificate.witness_attains_gap);
  json bad = json::parse(text);
  bad["certificate"]["witness_attains_gap"] = "no";
  try {
    CoverFromJson(bad.dump(), "bad.json");
    ADD_FAILURE() << "no throw";
  } catch (const DataFileError& e) {
    EXPECT_NE(std::string(e.what()).find("certificate.witness_attains_gap"), std::string::npos)
        << e.what();
  }
}

TEST(CoverIo, FileRoundTripAndVerify) {
  const std::string path = ::testing::TempDir() + "/spherecover_cover_io_test.json";
  BallCover a = SampleCover(false);
  WriteCoverFile(path, a, Provenance{"test", "", 1});
  const BallCover b = ReadCoverFile(path);
  EXPECT_EQ(b.centers, a.centers);
  // The verifier works on what was read.
  EXPECT_EQ(VerifyCover(b).kind, CertificateKind::kExact);
  std::remove(path.c_str());
  EXPECT_THROW(ReadCoverFile(path), DataFileError);
}

// WriteCoverFile replaces a file whole (it writes atomically) and reports
// an unwritable path as a DataFileError naming it.
TEST(CoverIo, WriteCoverFileIsAtomicAndNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/spherecover_cover_io_replace.json";
  { std::ofstream(path) << "not a cover, written by the user"; }
  const BallCover a = SampleCover(false);
  WriteCoverFile(path, a, Provenance{"test", "", 1});
  EXPECT_EQ(ReadCoverFile(path).centers, a.centers);
  std::remove(path.c_str());
  const std::string bad = ::testing::TempDir() + "/no-such-dir-spherecover/c.json";
  try {
    WriteCoverFile(bad, a, Provenance{"test", "", 1});
    ADD_FAILURE() << "no error";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_NE(std::string(e.what()).find("cannot write"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteCoverFile(::testing::TempDir(), a, Provenance{"test", "", 1}), DataFileError);
}

TEST(CoverIo, HandWrittenMinimalFileIsAccepted) {
  const std::string text = R"({
    "format": "spherecover-cover/1",
    "dim": 2,
    "ball_center": [0, 0],
    "radius": 1,
    "eps": 0.6,
    "centers": [[0.5, 0], [-0.5, 0], [0, 0.5], [0, -0.5]]
  })";
  const BallCover cover = CoverFromJson(text, "hand.json");
  EXPECT_EQ(cover.count(), 4);
  EXPECT_TRUE(cover.ball.euclidean());
  EXPECT_EQ(cover.method, "file");
  EXPECT_EQ(cover.certificate.kind, CertificateKind::kNone);
  // With "count", "norm" and a partial certificate.
  json j = json::parse(text);
  j["count"] = 4;
  j["norm"] = "euclidean";
  j["certificate"] = json{{"kind", "exact"}};
  EXPECT_EQ(CoverFromJson(j.dump(), "hand.json").certificate.kind, CertificateKind::kExact);
  j["norm"] = json{{"P", {{2, 0}, {0, 1}}}};
  EXPECT_FALSE(CoverFromJson(j.dump(), "hand.json").ball.euclidean());
}

// Each malformed file must throw DataFileError naming the field.
struct Malformed {
  std::string field;
  std::function<void(json&)> edit;
};

TEST(CoverIo, MalformedFieldsAreNamed) {
  const json good = json::parse(CoverToJson(SampleCover(true), Provenance{}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Malformed> cases = {
      {"format", [](json& j) { j["format"] = "spherecover-cover/2"; }},
      {"format", [](json& j) { j.erase("format"); }},
      {"dim", [](json& j) { j.erase("dim"); }},
      {"dim", [](json& j) { j["dim"] = 0; }},
      {"ball_center", [](json& j) { j.erase("ball_center"); }},
      {"ball_center",
       [](json& j) {
         j["ball_center"] = {0, 0, 0};
       }},
      {"ball_center[1]", [&](json& j) { j["ball_center"][1] = nan; }},  // dumped as null
      {"radius", [](json& j) { j.erase("radius"); }},
      {"radius", [](json& j) { j["radius"] = 0; }},
      {"radius", [](json& j) { j["radius"] = -1; }},
      {"radius", [&](json& j) { j["radius"] = nan; }},
      {"radius", [](json& j) { j["radius"] = "0.1"; }},
      {"eps", [](json& j) { j.erase("eps"); }},
      {"eps", [](json& j) { j["eps"] = 0; }},
      {"eps", [](json& j) { j["eps"] = -0.5; }},
      {"eps", [](json& j) { j["eps"] = std::numeric_limits<double>::infinity(); }},
      {"norm", [](json& j) { j["norm"] = "manhattan"; }},
      {"norm.P",
       [](json& j) {
         j["norm"] = json{{"P", {{1, 2}, {2, 1}}}};
       }},  // indefinite
      {"norm.P",
       [](json& j) {
         j["norm"] = json{{"P", {{1, 0.5}, {0, 1}}}};
       }},  // asymmetric
      {"norm.P",
       [](json& j) {
         j["norm"] = json{{"P", {{1, 0}, {0, 1e15}}}};
       }},  // cond 1e15: too ill-conditioned to certify
      {"norm.P",
       [](json& j) {
         j["norm"] = json{{"P", {{1, 0}}}};
       }},
      {"norm.P[1]",
       [](json& j) {
         j["norm"] = json{{"P", {{1, 0}, {0}}}};
       }},
      {"centers", [](json& j) { j.erase("centers"); }},
      {"centers", [](json& j) { j["centers"] = json::array(); }},
      {"centers", [](json& j) { j["centers"] = 3; }},
      {"centers[1]",
       [](json& j) {
         j["centers"][1] = {1, 2, 3};
       }},
      {"centers[2][0]", [&](json& j) { j["centers"][2][0] = nan; }},
      {"centers[0][1]", [](json& j) { j["centers"][0][1] = "x"; }},
      {"count", [](json& j) { j["count"] = 4; }},
      {"count", [](json& j) { j["count"] = "3"; }},
      {"method", [](json& j) { j["method"] = 7; }},
      {"certificate", [](json& j) { j["certificate"] = "exact"; }},
      {"certificate.kind", [](json& j) { j["certificate"]["kind"] = "proved"; }},
      {"certificate.covered", [](json& j) { j["certificate"]["covered"] = "yes"; }},
      {"certificate.max_gap", [&](json& j) { j["certificate"]["max_gap"] = nan; }},
      {"certificate.witness", [](json& j) { j["certificate"]["witness"] = {1}; }},
      {"certificate.seed", [](json& j) { j["certificate"]["seed"] = -1; }},
      {"provenance", [](json& j) { j["provenance"] = 1; }},
  };
  for (const Malformed& m : cases) {
    json j = good;
    m.edit(j);
    const std::string text = j.dump();
    try {
      Provenance p;
      CoverFromJson(text, "bad.json", &p);
      ADD_FAILURE() << "accepted a file with a bad '" << m.field << "': " << text;
    } catch (const DataFileError& e) {
      EXPECT_EQ(e.field(), m.field) << e.what();
      EXPECT_EQ(e.file(), "bad.json");
      EXPECT_NE(std::string(e.what()).find("'" + m.field + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(CoverIo, NotJsonAndOverflow) {
  try {
    CoverFromJson("{ not json", "x.json");
    ADD_FAILURE() << "expected DataFileError";
  } catch (const DataFileError& e) {
    // The position, without nlohmann's exception id.
    const std::string what = e.what();
    EXPECT_NE(what.find("x.json: not valid JSON: parse error at line 1, column 4"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("[json.exception"), std::string::npos) << what;
  }
  EXPECT_THROW(CoverFromJson("[1, 2]", "x.json"), DataFileError);
  // A literal too large for a double must not be accepted as a radius.
  const std::string big = R"({"format": "spherecover-cover/1", "dim": 1, "ball_center": [0],
    "radius": 1e999, "eps": 0.5, "centers": [[0]]})";
  EXPECT_THROW(CoverFromJson(big, "x.json"), DataFileError);
}

// Found with the fuzzing work (tests/fuzz): a short file with a large dim
// and empty rows used to allocate the dim x dim P (and the dim x count
// centres) before a row was checked -- quadratic memory from linear input.
// The rows are now checked first. Also: a norm object without P names
// "norm.P".
TEST(CoverIo, FuzzerFindingsAreRejectedBeforeAllocating) {
  const int dim = 20000;
  std::string zeros, empties;
  for (int k = 0; k < dim; ++k) {
    zeros += k ? ",0" : "0";
    empties += k ? ",[]" : "[]";
  }
  const std::string head = R"({"format": "spherecover-cover/1", "dim": )" + std::to_string(dim) +
                           R"(, "ball_center": [)" + zeros + R"(], "radius": 1, "eps": 1)";
  // Before the fix: 20000^2 doubles (3.2 GB) for P, and again for centres.
  for (const auto& [text, field] :
       {std::pair{head + R"(, "norm": {"P": [)" + empties + R"(]}, "centers": [[0]]})",
                  std::string("norm.P[0]")},
        std::pair{head + R"(, "centers": [)" + empties + "]}", std::string("centers[0]")},
        std::pair{std::string(R"({"format": "spherecover-cover/1", "dim": 1, "ball_center": [0],
              "radius": 1, "eps": 1, "norm": {}, "centers": [[0]]})"),
                  std::string("norm.P")}}) {
    try {
      CoverFromJson(text, "x.json");
      ADD_FAILURE() << "no error for field " << field;
    } catch (const DataFileError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  }
}

// Nesting and repeated keys (docs/reliability.md, "Bad input"): 64 levels of
// arrays and objects are read, 65 are refused with the field's path, and a
// key given twice in one object is refused instead of silently taking its
// last value.
TEST(CoverIo, NestingIsCappedAndRepeatedKeysAreRefused) {
  const std::string head = R"({"format": "spherecover-cover/1", "dim": 1, "ball_center": [0],
    "radius": 1, "eps": 1, "centers": [[0]], "extra": )";
  // The outer object is level 1, so 63 arrays reach the limit of 64.
  for (int arrays : {63, 64}) {
    const std::string text = head + std::string(arrays, '[') + std::string(arrays, ']') + "}";
    if (arrays == 63) {
      EXPECT_NO_THROW(CoverFromJson(text, "x.json"));
      continue;
    }
    try {
      CoverFromJson(text, "x.json");
      ADD_FAILURE() << "no error at " << arrays << " nested arrays";
    } catch (const DataFileError& e) {
      EXPECT_EQ(e.field(), "extra[]...[] (63 arrays)") << e.what();
      EXPECT_NE(std::string(e.what()).find("nested deeper than 64"), std::string::npos);
    }
  }
  const std::string twice = R"({"format": "spherecover-cover/1", "dim": 1, "ball_center": [0],
    "radius": 1, "eps": 1, "centers": [[0]], "certificate": {"kind": "none", "kind": "none"}})";
  try {
    CoverFromJson(twice, "x.json");
    ADD_FAILURE() << "a repeated key was accepted";
  } catch (const DataFileError& e) {
    EXPECT_EQ(e.field(), "certificate.kind") << e.what();
  }
  // Equal keys in different objects are not repeats.
  EXPECT_NO_THROW(CoverFromJson(R"({"format": "spherecover-cover/1", "dim": 1, "ball_center": [0],
    "radius": 1, "eps": 1, "centers": [[0]], "a": {"x": 1}, "b": {"x": 1}})",
                                "x.json"));
}

}  // namespace cover_io_test
}  // namespace spherecover
